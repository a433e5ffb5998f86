//! Classical reactive navigators in the same simulator, with the same robot, sensors and
//! drive as the neurofuzzy ones, for comparison: Bug2, VFH+, the Dynamic Window Approach and an
//! artificial potential field. Each uses only the nine sonars, the target's distance and
//! bearing, and the wheel odometry (poses by dead reckoning); each has its settings in a RON
//! file (`--controller-config`), with defaults from its reference (`../shared/notes` of the
//! project, quoted in each module).

pub mod apf;
pub mod bug2;
pub mod dwa;
pub mod vfh;

use std::collections::VecDeque;

use crate::geometry::Point;
use crate::nav::dead_reckoning::OdomPose;
use crate::robot::sonar::{self, MAX_RANGE, MIN_RANGE, Readings};
use crate::robot::{MAX_WHEEL_SPEED, WHEEL_BASE};

/// The largest turn rate of the drive (one wheel forwards, one backwards at full speed), rad/s.
pub const MAX_TURN_RATE: f64 = 2.0 * MAX_WHEEL_SPEED / WHEEL_BASE;

/// Where each sonar's echo is, odometry frame: on the cone's axis at the reading (the one
/// point a single reading gives). Readings at the maximum range (no echo) give none.
pub fn echo_points(pose: OdomPose, sonar: &Readings) -> impl Iterator<Item = Point> + '_ {
    sonar
        .iter()
        .enumerate()
        .filter(|(_, d)| **d < MAX_RANGE && **d >= MIN_RANGE)
        .map(move |(i, &d)| pose.to_odom(sonar::echo(i, d)))
}

/// Echo points kept for a while, by dead reckoning.
#[derive(Clone, Debug, Default)]
pub struct EchoMemory {
    points: VecDeque<(f64, Point)>,
    keep_for: f64,
}

impl EchoMemory {
    /// Keeps echoes for `keep_for` s.
    pub fn new(keep_for: f64) -> Self {
        EchoMemory { points: VecDeque::new(), keep_for }
    }

    /// Adds the sweep's echoes at time `now` and forgets the old ones.
    pub fn update(&mut self, pose: OdomPose, sonar: &Readings, now: f64) {
        self.points.extend(echo_points(pose, sonar).map(|p| (now, p)));
        while self.points.front().is_some_and(|(t, _)| now - t > self.keep_for) {
            self.points.pop_front();
        }
    }

    /// The points kept.
    pub fn points(&self) -> impl Iterator<Item = Point> + '_ {
        self.points.iter().map(|(_, p)| *p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn echoes_are_on_the_axis_at_the_reading() {
        let mut s = [MAX_RANGE; 9];
        s[4] = 1.0;
        let pts: Vec<Point> = echo_points(OdomPose::default(), &s).collect();
        assert_eq!(pts.len(), 1);
        assert!((pts[0] - Point::new(1.1, 0.0)).norm() < 1e-12);
        let mut m = EchoMemory::new(2.0);
        m.update(OdomPose::default(), &s, 0.0);
        m.update(OdomPose::default(), &[MAX_RANGE; 9], 3.0);
        assert_eq!(m.points().count(), 0, "forgotten after 2 s");
    }
}
