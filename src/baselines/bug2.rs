//! Bug2 (Lumelsky & Stepanov): along the M-line from the start to the target until an
//! obstacle is hit (the hit point H), then round the obstacle's boundary in a fixed direction
//! (here with the obstacle on the robot's right) until the M-line is met again nearer the target
//! than H with the way to the target free (leave, back to the M-line), or H comes back (the
//! target is unreachable: the robot stops and says so).
//!
//! Everything is by dead reckoning: the M-line runs from the start (the odometry origin) to
//! where the target sensor put the target in the first period. Boundary following is a
//! proportional controller on the right sonars' perpendicular distance to the wall, turning
//! left on the spot when something is ahead and arcing right round a corner when the wall
//! ends. The references leave the on-the-line tolerance and the wall distance open; ours are in
//! [`Bug2Config`].

use serde::{Deserialize, Serialize};

use super::{MAX_TURN_RATE, Odometer};
use crate::robot::MAX_WHEEL_SPEED;
use crate::robot::WheelCommand;
use crate::robot::sonar::{ANGLES_DEG, MAX_RANGE, RING_RADIUS};
use crate::sim::{ControlContext, Driver, Plugin};
use crate::world::{Point, wrap_angle};

/// Settings of Bug2.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Bug2Config {
    /// An obstacle this near ahead (front sonars) is a hit, m.
    pub hit_distance: f64,
    /// The wall is followed this far from the robot's centre, m.
    pub wall_distance: f64,
    /// Speed along the boundary, m/s.
    pub follow_speed: f64,
    /// Turn-rate gain on the wall-distance error, rad/s per m.
    pub wall_gain: f64,
    /// Radius of the arc round a corner where the wall ends, m.
    pub corner_radius: f64,
    /// The robot is on the M-line within this distance, m.
    pub line_tolerance: f64,
    /// Leaving needs the robot this much nearer the target than the hit point, m.
    pub leave_margin: f64,
    /// H has come back when the robot is this near it, after `loop_length` m round the boundary.
    pub return_tolerance: f64,
    /// Boundary travelled before H can count as come back, m.
    pub loop_length: f64,
    /// Turn-rate gain towards the target, 1/s.
    pub goal_gain: f64,
}

impl Default for Bug2Config {
    fn default() -> Self {
        Bug2Config {
            hit_distance: 0.35,
            wall_distance: 0.4,
            follow_speed: 0.1,
            wall_gain: 1.5,
            corner_radius: 0.4,
            line_tolerance: 0.1,
            leave_margin: 0.2,
            return_tolerance: 0.3,
            loop_length: 2.0,
            goal_gain: 1.5,
        }
    }
}

/// What Bug2 is doing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mode {
    /// Heading along the M-line for the target.
    ToGoal,
    /// Round an obstacle from the hit point.
    Follow {
        /// Where the obstacle was hit.
        hit: Point,
        /// The hit point's distance to the target.
        hit_distance: f64,
        /// Path travelled since the hit, m.
        travelled: f64,
    },
    /// The hit point came back: the target cannot be reached.
    Unreachable,
}

/// The Bug2 controller.
pub struct Bug2 {
    config: Bug2Config,
    odometer: Odometer,
    line: Option<(Point, Point)>,
    mode: Mode,
    last_position: Option<Point>,
    /// Obstacles hit (boundaries followed).
    pub hits: u64,
}

impl Bug2 {
    /// A controller with these settings.
    pub fn new(config: Bug2Config) -> Self {
        Bug2 {
            config,
            odometer: Odometer::default(),
            line: None,
            mode: Mode::ToGoal,
            last_position: None,
            hits: 0,
        }
    }

    /// What it is doing.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// Whether it has found the target unreachable.
    pub fn unreachable(&self) -> bool {
        self.mode == Mode::Unreachable
    }

    /// The perpendicular distance to a wall on the right from the robot's centre (sonars at
    /// −80°, −60°, −40°), m; infinite when none is in range.
    fn right_wall(sonar: &[f64; 9]) -> f64 {
        (0..3)
            .filter(|&i| sonar[i] < MAX_RANGE)
            .map(|i| (RING_RADIUS + sonar[i]) * ANGLES_DEG[i].to_radians().sin().abs())
            .fold(f64::INFINITY, f64::min)
    }

    /// The sonar reading nearest the direction `bearing` (robot frame, rad).
    fn reading_towards(sonar: &[f64; 9], bearing: f64) -> f64 {
        let i = ANGLES_DEG
            .iter()
            .enumerate()
            .min_by(|a, b| (a.1.to_radians() - bearing).abs().total_cmp(&(b.1.to_radians() - bearing).abs()))
            .map_or(4, |(i, _)| i);
        if bearing.abs() > 90f64.to_radians() { 0.0 } else { sonar[i] }
    }

    /// The period's `(v, ω)`.
    fn decide(&mut self, position: Point, heading: f64, target: Point, sonar: &[f64; 9]) -> (f64, f64) {
        let c = self.config;
        let (start, goal) = *self.line.get_or_insert((position, target));
        let step = self.last_position.replace(position).map_or(0.0, |p| p.distance(position));
        let bearing = wrap_angle((target - position).angle() - heading);
        let front = sonar[3].min(sonar[4]).min(sonar[5]);
        match self.mode {
            Mode::Unreachable => (0.0, 0.0),
            Mode::ToGoal => {
                if front < c.hit_distance {
                    self.hits += 1;
                    self.mode =
                        Mode::Follow { hit: position, hit_distance: position.distance(goal), travelled: 0.0 };
                    return (0.0, MAX_TURN_RATE * 0.5);
                }
                let v = MAX_WHEEL_SPEED * bearing.cos().max(0.0) * (front / (2.0 * c.hit_distance)).min(1.0);
                (v, (c.goal_gain * bearing).clamp(-MAX_TURN_RATE, MAX_TURN_RATE))
            }
            Mode::Follow { hit, hit_distance, travelled } => {
                let travelled = travelled + step;
                self.mode = Mode::Follow { hit, hit_distance, travelled };
                let on_line = position.distance_to_segment(start, goal) < c.line_tolerance;
                let nearer = position.distance(goal) < hit_distance - c.leave_margin;
                let free = Self::reading_towards(sonar, bearing) > c.hit_distance * 1.5
                    || position.distance(goal) < c.hit_distance;
                if on_line && nearer && free && travelled > c.leave_margin {
                    self.mode = Mode::ToGoal;
                    return (0.0, (c.goal_gain * bearing).clamp(-MAX_TURN_RATE, MAX_TURN_RATE));
                }
                if travelled > c.loop_length && position.distance(hit) < c.return_tolerance {
                    self.mode = Mode::Unreachable;
                    return (0.0, 0.0);
                }
                if front < c.hit_distance {
                    // Something ahead: turn left on the spot, keeping it on the right.
                    return (0.0, MAX_TURN_RATE * 0.5);
                }
                let wall = Self::right_wall(sonar);
                if wall.is_infinite() || wall > 2.0 * c.wall_distance {
                    // The wall ends: round the corner to the right.
                    return (c.follow_speed, -c.follow_speed / c.corner_radius);
                }
                let omega = (-c.wall_gain * (wall - c.wall_distance))
                    .clamp(-MAX_TURN_RATE * 0.5, MAX_TURN_RATE * 0.5);
                (c.follow_speed * (1.0 - omega.abs() / MAX_TURN_RATE), omega)
            }
        }
    }
}

impl Plugin for Bug2 {
    fn on_control(&mut self, ctx: &mut ControlContext<'_>) {
        let s = *ctx.sim.sensors();
        let (pose, target) = self.odometer.update(&s, ctx.sim.control_dt());
        let (v, w) = self.decide(pose.position, pose.heading, target, &s.sonar);
        *ctx.command = WheelCommand::from_motion(v, w);
        if self.unreachable() {
            // It has given up: the episode ends here.
            *ctx.stop = true;
        }
    }
}

impl Driver for Bug2 {
    fn report(&self) -> Vec<(&'static str, String)> {
        let mut out = vec![("obstacles hit", self.hits.to_string())];
        if self.unreachable() {
            out.push(("verdict", "the target is unreachable (the hit point came back)".into()));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hit_follow_leave_and_give_up() {
        let mut bug = Bug2::new(Bug2Config::default());
        let goal = Point::new(5.0, 0.0);
        let clear = [MAX_RANGE; 9];
        // The open way: along the M-line.
        let (v, w) = bug.decide(Point::new(0.0, 0.0), 0.0, goal, &clear);
        assert!(v > 0.1 && w.abs() < 1e-9);
        // A wall ahead: a hit, turning left.
        let mut wall = clear;
        wall[4] = 0.3;
        bug.decide(Point::new(1.0, 0.0), 0.0, goal, &wall);
        assert!(matches!(bug.mode(), Mode::Follow { hit_distance, .. } if (hit_distance - 4.0).abs() < 1e-9));
        // Round the boundary and back on the M-line 1 m nearer than H, the way free: leave.
        let mut side = clear;
        side[0] = 0.3;
        bug.decide(Point::new(1.0, 0.5), 1.0, goal, &side);
        bug.decide(Point::new(2.0, 0.5), 0.0, goal, &side);
        bug.decide(Point::new(2.0, 0.02), -1.0, goal, &clear);
        assert_eq!(bug.mode(), Mode::ToGoal);
        // Round an obstacle and back at the hit point: unreachable.
        let mut bug = Bug2::new(Bug2Config::default());
        bug.decide(Point::new(0.0, 0.0), 0.0, goal, &clear);
        bug.decide(Point::new(1.0, 0.0), 0.0, goal, &wall);
        for p in [(1.0, 1.0), (2.5, 1.0), (2.5, -1.0), (1.0, -1.0), (1.0, -0.1)] {
            bug.decide(Point::new(p.0, p.1), 0.0, goal, &side);
        }
        assert!(bug.unreachable());
    }
}
