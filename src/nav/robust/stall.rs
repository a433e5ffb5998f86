//! Stall: leaving the places where the robot stops making headway.
//!
//! Why: the rule base has equilibria where its outputs cancel (facing a cluster with the target
//! beyond it, rules 45 and 47 balance; between close obstacles on both sides the braking and
//! turning rules leave both accelerations at zero), and then the robot stands still with its
//! way free. The robot is stalled when its dead-reckoned position has stayed within
//! `min_progress` m of where it was `window` s ago (standing, rocking or turning on the spot
//! alike). It then escapes as recovery behaviours of mobile-robot stacks do: the spot it was
//! facing (`block_ahead` m ahead; 0 for none) becomes an obstacle on the map, so the route is
//! planned round it; the robot turns on the spot towards that way (at most `turn_for` s); if the
//! way is not open there (the strip ahead clear for less than `open` m: the map's way may run
//! through a wall it has not seen), it goes on turning the same way until the strip is open
//! (at most `seek_for` s); it then drives straight on slowly for
//! `forward_for` s while the strip ahead is clear for `front_clear` m; then the controller has
//! the robot again, out of the equilibrium.

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use super::pipeline::{Period, Strategy};
use crate::geometry::Point;
use crate::nav::dead_reckoning::OdomPose;
use crate::robot::WheelCommand;

/// Settings of the stall strategy.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StallConfig {
    /// How long the robot may stay within `min_progress` before it counts as stalled, s.
    pub window: f64,
    /// Headway that counts, m.
    pub min_progress: f64,
    /// Longest turn towards the way, s.
    pub turn_for: f64,
    /// The turn ends when the way is within this angle of the heading, rad.
    pub aligned: f64,
    /// The strip ahead counts as open when clear for this, m.
    pub open: f64,
    /// Longest turn looking for an open strip, s.
    pub seek_for: f64,
    /// Time driven straight on after the turn, s.
    pub forward_for: f64,
    /// Speed of that drive, m/s.
    pub forward_speed: f64,
    /// The drive stops when the strip ahead of the robot is clear for less than this, m.
    pub front_clear: f64,
    /// Where an obstacle is put, ahead of the stalled robot, m (0: none).
    pub block_ahead: f64,
}

impl Default for StallConfig {
    fn default() -> Self {
        StallConfig {
            window: 8.0,
            min_progress: 0.15,
            turn_for: 5.0,
            aligned: 0.2,
            open: 0.3,
            seek_for: 12.0,
            forward_for: 3.0,
            forward_speed: 0.06,
            front_clear: 0.1,
            block_ahead: 0.4,
        }
    }
}

/// Wheel speed of the escape's turn on the spot, m/s.
const ESCAPE_TURN_SPEED: f64 = 0.05;

/// What the stall strategy asks for this period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Escape {
    /// Nothing: the controller drives.
    None,
    /// Turn on the spot, counter-clockwise if positive.
    Turn(f64),
    /// Drive straight on at this speed, m/s.
    Forward(f64),
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Phase {
    Watching,
    Turning { until: f64 },
    Seeking { until: f64, side: f64 },
    Forward { until: f64 },
}

/// The stall strategy's state.
#[derive(Clone, Debug)]
pub struct Stall {
    config: StallConfig,
    history: VecDeque<(f64, Point)>,
    phase: Phase,
    /// Stalls detected so far.
    pub stalls: u64,
}

impl Stall {
    /// A detector with no history.
    pub fn new(config: StallConfig) -> Self {
        Stall { config, history: VecDeque::new(), phase: Phase::Watching, stalls: 0 }
    }

    fn stalled(&mut self, pose: OdomPose, now: f64) -> bool {
        self.history.push_back((now, pose.position));
        while self.history.front().is_some_and(|(t, _)| now - t > self.config.window) {
            self.history.pop_front();
        }
        let Some(&(t0, p0)) = self.history.front() else { return false };
        now - t0 >= self.config.window - 1e-9
            && self.history.iter().all(|(_, p)| p.distance(p0) < self.config.min_progress)
    }

    /// Takes the period's pose, the bearing of the way (rad, robot frame) and how far the strip
    /// ahead is clear (m); returns what to do, and where to put an obstacle when a stall begins.
    pub fn update(&mut self, pose: OdomPose, way: f64, front: f64, now: f64) -> (Escape, Option<Point>) {
        let c = self.config;
        match self.phase {
            Phase::Watching => {
                if !self.stalled(pose, now) {
                    return (Escape::None, None);
                }
                self.stalls += 1;
                self.history.clear();
                self.phase = Phase::Turning { until: now + c.turn_for };
                let mark = (c.block_ahead > 0.0).then(|| pose.to_odom(Point::new(c.block_ahead, 0.0)));
                (Escape::Turn(way.signum()), mark)
            }
            Phase::Turning { until } => {
                if way.abs() > c.aligned && now < until {
                    return (Escape::Turn(way.signum()), None);
                }
                self.phase = if front >= c.open {
                    Phase::Forward { until: now + c.forward_for }
                } else {
                    Phase::Seeking {
                        until: now + c.seek_for,
                        side: if way == 0.0 { 1.0 } else { way.signum() },
                    }
                };
                self.update(pose, way, front, now)
            }
            Phase::Seeking { until, side } => {
                if front < c.open && now < until {
                    return (Escape::Turn(side), None);
                }
                self.phase = Phase::Forward { until: now + c.forward_for };
                self.update(pose, way, front, now)
            }
            Phase::Forward { until } => {
                if front > c.front_clear && now < until {
                    return (Escape::Forward(c.forward_speed), None);
                }
                self.phase = Phase::Watching;
                self.history.clear();
                (Escape::None, None)
            }
        }
    }
}

impl Strategy for Stall {
    fn name(&self) -> &'static str {
        "stall"
    }
    fn propose(&mut self, p: &mut Period<'_>) -> Option<WheelCommand> {
        let ahead = p.clearance().ahead(p.strip().near);
        let (escape, mark) = self.update(p.pose, p.bearing, ahead, p.now);
        if let Some(spot) = mark {
            p.map_mut().mark_obstacle(spot, 0.12);
        }
        p.escape = escape;
        match escape {
            Escape::None => None,
            Escape::Turn(side) => {
                Some(WheelCommand { left: -side * ESCAPE_TURN_SPEED, right: side * ESCAPE_TURN_SPEED })
            }
            Escape::Forward(v) => Some(WheelCommand { left: v, right: v }),
        }
    }
    fn report(&self, out: &mut Vec<(&'static str, String)>) {
        out.push(("stalls left", self.stalls.to_string()));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stalled_robot_turns_to_its_way_drives_on_and_is_left_to_the_controller() {
        let c = StallConfig::default();
        let mut s = Stall::new(c);
        let pose = |x: f64| OdomPose { position: Point::new(x, 0.0), heading: 0.0 };
        // Rocking back and forth by 5 cm: stalled once the window is full.
        let mut k = 0;
        let started = loop {
            let t = k as f64 * 0.1;
            let (e, _) = s.update(pose(0.05 * (t * 2.0).sin()), 1.0, 2.0, t);
            if e != Escape::None {
                break t;
            }
            k += 1;
            assert!(k < 200, "never stalled");
        };
        assert!((started - c.window).abs() < 0.11, "{started}");
        assert_eq!(s.stalls, 1);
        // Turning left towards the way (bearing +1 rad) until it is within the alignment...
        assert_eq!(s.update(pose(0.0), 0.5, 2.0, started + 0.1).0, Escape::Turn(1.0));
        // ...then straight on while the front is clear, for `forward_for` s.
        assert_eq!(s.update(pose(0.0), 0.1, 2.0, started + 0.2).0, Escape::Forward(c.forward_speed));
        assert_eq!(s.update(pose(0.0), 0.1, 0.05, started + 0.3).0, Escape::None, "something ahead ends it");
        // Stalled facing a wall the way runs through: aligned, but the strip is not open, so it
        // turns on (the same side) until it is, then drives.
        let mut k = 0;
        let t0 = started + 0.3;
        let started = loop {
            let t = t0 + k as f64 * 0.1;
            if s.update(pose(0.0), -0.05, 0.1, t).0 != Escape::None {
                break t;
            }
            k += 1;
            assert!(k < 200, "never stalled again");
        };
        assert_eq!(s.stalls, 2);
        assert_eq!(
            s.update(pose(0.0), -0.05, 0.1, started + 0.1).0,
            Escape::Turn(-1.0),
            "seeks to the way's side"
        );
        assert_eq!(s.update(pose(0.0), -0.5, 0.2, started + 5.0).0, Escape::Turn(-1.0), "still closed");
        assert_eq!(s.update(pose(0.0), -0.9, 0.5, started + 5.1).0, Escape::Forward(c.forward_speed), "open");
        // Driving at 5 cm/s: never stalled.
        let mut s = Stall::new(c);
        assert!(
            (0..600).all(|k| s.update(pose(0.005 * k as f64), 0.0, 2.0, k as f64 * 0.1).0 == Escape::None)
        );
    }
}
