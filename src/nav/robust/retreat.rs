//! Retreat: backing out of a mover's way along the trail the robot has just driven.
//!
//! Why: [`super::approach`] stops the robot for an echo that closes in, which lets a mover pass
//! in front, but a mover whose way runs through where the robot stands hits it all the same: in
//! the crossing suite most contacts came while the robot stood yielding. When the approach is
//! seen again although the robot stands (less than `standing` m/s), the robot's own motion
//! explains none of the closing: the mover is coming at it. With noisy sonars the closing rate
//! is fitted over a second or so of readings, and the robot must have stood through all of
//! them: a window partly driven can hold a cone's edge sweeping along a still obstacle, which
//! reads faster than the robot drives (in BARN's `world_29` with the typical noise profile, 26
//! retreats, each backing away from a cylinder it then drove up to again). The robot then backs straight up at
//! `speed` for `hold` s after each such sighting, at most `max_distance` m in one retreat. No
//! sonar looks behind, so it backs up only where its disc has been: the point `check` m behind
//! it must lie within `tolerance` m of the trail of its own dead-reckoned positions (kept at
//! least 2 cm apart, `trail_length` / 2 cm of them: at least the last `trail_length` m driven),
//! which the robot's own body has swept free of static obstacles.

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use super::GivingWay;
use super::pipeline::{Period, Strategy};
use crate::geometry::Point;
use crate::nav::dead_reckoning::OdomPose;
use crate::robot::WheelCommand;

/// Settings of the retreat strategy.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RetreatConfig {
    /// The robot counts as standing below this speed, m/s.
    pub standing: f64,
    /// Backing-up speed, m/s.
    pub speed: f64,
    /// Keep backing up this long after the approach was last seen, s.
    pub hold: f64,
    /// Longest retreat, m.
    pub max_distance: f64,
    /// How far behind the robot the trail must vouch for the way, m.
    pub check: f64,
    /// How near the trail that point must be, m.
    pub tolerance: f64,
    /// How much of the trail is kept at the least, m (as a count of points at the least spacing).
    pub trail_length: f64,
}

impl Default for RetreatConfig {
    fn default() -> Self {
        RetreatConfig {
            standing: 0.02,
            speed: 0.1,
            hold: 3.0,
            max_distance: 2.5,
            check: 0.1,
            tolerance: 0.04,
            trail_length: 4.0,
        }
    }
}

/// Trail points are kept this far apart, m.
const TRAIL_STEP: f64 = 0.02;

/// The positions the robot has just driven, newest last, `TRAIL_STEP` apart: ground its own
/// disc has swept free of static obstacles. Kept by the retreat, read by the graze.
#[derive(Clone, Debug, Default)]
pub struct Trail {
    points: VecDeque<Point>,
}

impl Trail {
    /// Adds `here` if it is a step from the newest point, keeping at least `length` m.
    fn extend(&mut self, here: Point, length: f64) {
        if self.points.back().is_none_or(|q| q.distance(here) >= TRAIL_STEP) {
            self.points.push_back(here);
            while self.points.len() as f64 * TRAIL_STEP > length {
                self.points.pop_front();
            }
        }
    }

    /// Whether the trail driven passes within `tolerance` m of `p`.
    pub fn passes_near(&self, p: Point, tolerance: f64) -> bool {
        self.points.iter().any(|q| q.distance(p) <= tolerance)
    }
}

/// The retreat's state.
#[derive(Clone, Debug)]
pub struct Retreat {
    config: RetreatConfig,
    /// Backing up until this time, s.
    until: f64,
    /// Where the current retreat began.
    from: Option<Point>,
    /// Retreats begun so far.
    pub retreats: u64,
}

impl Retreat {
    /// A retreat that has not begun.
    pub fn new(config: RetreatConfig) -> Self {
        Retreat { config, until: f64::NEG_INFINITY, from: None, retreats: 0 }
    }

    /// Takes the period's pose and speed (m/s), whether the approach was seen this period and
    /// the robot's fastest speed over the readings it was seen in (m/s), and extends `trail`;
    /// returns the backing-up speed (m/s, positive) to drive at, if the robot should retreat.
    pub fn update(
        &mut self,
        pose: OdomPose,
        speed: f64,
        approach_seen: bool,
        seen_at: f64,
        now: f64,
        trail: &mut Trail,
    ) -> Option<f64> {
        let c = self.config;
        let here = pose.position;
        let backing = now < self.until;
        // The trail grows only while driving forward: backing up retraces it.
        if !backing {
            trail.extend(here, c.trail_length);
        }
        let standing = speed.abs() < c.standing && seen_at < c.standing;
        if approach_seen && (backing || standing) {
            if !backing {
                self.retreats += 1;
                self.from = Some(here);
            }
            self.until = now + c.hold;
        }
        if now >= self.until {
            self.from = None;
            return None;
        }
        let far = self.from.is_some_and(|f| f.distance(here) >= c.max_distance);
        let behind = pose.to_odom(Point::new(-c.check, 0.0));
        if far || !trail.passes_near(behind, c.tolerance) {
            self.until = f64::NEG_INFINITY;
            self.from = None;
            return None;
        }
        Some(c.speed)
    }
}

impl Strategy for Retreat {
    fn name(&self) -> &'static str {
        "retreat"
    }
    fn take_over(&mut self, p: &mut Period<'_>, _command: WheelCommand) -> Option<WheelCommand> {
        let v = self.update(p.pose, p.speed(), p.mover_seen, p.mover_seen_at, p.now, p.trail)?;
        p.giving_way = GivingWay::Retreat;
        // Straight back along the trail: the sonars do not look behind, the trail vouches.
        Some(WheelCommand { left: -v, right: -v })
    }
    fn report(&self, out: &mut Vec<(&'static str, String)>) {
        out.push(("retreats", self.retreats.to_string()));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(x: f64) -> OdomPose {
        OdomPose { position: Point::new(x, 0.0), heading: 0.0 }
    }

    #[test]
    fn a_standing_robot_backs_up_along_its_trail_while_the_approach_lasts() {
        let c = RetreatConfig::default();
        let (mut r, mut trail) = (Retreat::new(c), Trail::default());
        // Drive 3.5 m along +x at 0.1 m/s: no approach, no retreat.
        for k in 0..350 {
            assert_eq!(r.update(at(0.01 * k as f64), 0.1, false, 0.1, 0.1 * k as f64, &mut trail), None);
        }
        // Seen while still driving: the stop is the approach's business, not a retreat.
        assert_eq!(r.update(at(3.5), 0.1, true, 0.1, 35.0, &mut trail), None);
        // Seen again while standing: back up, and keep on for the hold after the last sighting.
        assert_eq!(r.update(at(3.5), 0.0, true, 0.0, 35.1, &mut trail), Some(c.speed));
        assert_eq!(r.retreats, 1);
        assert_eq!(
            r.update(at(3.49), -0.1, false, 0.1, 35.1 + c.hold - 0.1, &mut trail),
            Some(c.speed),
            "within the hold"
        );
        assert_eq!(
            r.update(at(3.48), -0.1, false, 0.1, 35.1 + c.hold + 0.1, &mut trail),
            None,
            "the hold is over"
        );
        // The longest retreat ends it, however long the approach lasts.
        let (mut x, mut t) = (3.48, 40.0);
        assert_eq!(r.update(at(x), 0.0, true, 0.0, t, &mut trail), Some(c.speed));
        while r.update(at(x), -0.1, true, 0.1, t, &mut trail).is_some() {
            x -= 0.01;
            t += 0.1;
            assert!(x > 0.0, "never stopped");
        }
        assert!((3.48 - x - c.max_distance).abs() < 0.011, "backed {:.3} m", 3.48 - x);
        assert_eq!(r.retreats, 2);
    }

    #[test]
    fn no_retreat_where_the_robot_has_not_been() {
        let (mut r, mut trail) = (Retreat::new(RetreatConfig::default()), Trail::default());
        // Just started: nothing behind is vouched for.
        assert_eq!(r.update(at(0.0), 0.0, true, 0.0, 0.0, &mut trail), None);
        // Turned half round after driving: what lies behind now is the way ahead, never driven.
        for k in 0..50 {
            r.update(at(0.01 * k as f64), 0.1, false, 0.1, 0.1 * k as f64, &mut trail);
        }
        let turned = OdomPose { position: Point::new(0.5, 0.0), heading: std::f64::consts::PI };
        assert_eq!(r.update(turned, 0.0, true, 0.0, 6.0, &mut trail), None);
        assert_eq!(
            r.update(at(0.5), 0.0, true, 0.0, 6.1, &mut trail),
            Some(0.1),
            "facing the way it came from"
        );
        // Backing up to the trail's first point: beyond it nothing is vouched for.
        let mut x = 0.5;
        while r.update(at(x), -0.1, true, 0.1, 6.2 + (0.5 - x), &mut trail).is_some() {
            x -= 0.01;
        }
        // The trail begins at 0: the point 0.1 m behind stays within 4 cm of it down to 0.06.
        assert!((x - 0.06).abs() < 0.011, "stopped at {x:.3}");
    }

    #[test]
    fn a_sighting_from_readings_partly_driven_begins_no_retreat() {
        let c = RetreatConfig::default();
        let (mut r, mut trail) = (Retreat::new(c), Trail::default());
        for k in 0..100 {
            r.update(at(0.01 * k as f64), 0.1, false, 0.1, 0.1 * k as f64, &mut trail);
        }
        // Stopped now, but the closing was fitted over readings taken while still driving at
        // up to 0.1 m/s: what it saw may be a cone's edge sweeping along a still obstacle.
        for k in 0..10 {
            let t = 10.0 + 0.1 * k as f64;
            assert_eq!(
                r.update(at(1.0), 0.0, true, 0.1 - 0.008 * k as f64, t, &mut trail),
                None,
                "period {k}"
            );
        }
        assert_eq!(r.retreats, 0);
        // Seen again once every reading it rests on was taken standing: back up.
        assert_eq!(r.update(at(1.0), 0.0, true, 0.01, 11.0, &mut trail), Some(c.speed));
        assert_eq!(r.retreats, 1);
        // Backing up, a sighting keeps the retreat on whatever the speed it was fitted over.
        assert_eq!(r.update(at(0.99), -0.1, true, 0.1, 11.0 + c.hold - 0.1, &mut trail), Some(c.speed));
    }
}
