//! What the robot senses each control period: nine sonars (and their three groups), the target
//! sensor and the odometer. All readings come from the simulated world.

use crate::robot::sonar::{FRONT_GROUP, LEFT_GROUP, RIGHT_GROUP};

/// The three sonar groups of the paper, each the minimum of its three sensors, m.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SonarGroups {
    pub left: f64,
    pub front: f64,
    pub right: f64,
}

impl SonarGroups {
    /// Reduces nine sonar readings (index 0 = −80°, rightmost) to the three groups.
    pub fn from_readings(r: &[f64; 9]) -> Self {
        let min = |g: [usize; 3]| g.iter().map(|&i| r[i]).fold(f64::INFINITY, f64::min);
        SonarGroups { left: min(LEFT_GROUP), front: min(FRONT_GROUP), right: min(RIGHT_GROUP) }
    }
}

/// Distance and bearing to the target.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct TargetReading {
    /// Distance from the robot's centre to the target, m.
    pub distance: f64,
    /// Bearing relative to the heading, rad, counter-clockwise positive, in (−π, π].
    pub bearing: f64,
}

/// Wheel speeds measured on the simulated body (ground speed at each wheel's contact point along
/// the heading), m/s.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Odometry {
    pub left: f64,
    pub right: f64,
}

impl Odometry {
    /// Robot speed r_s = (v_l + v_r) / 2, m/s.
    pub fn speed(&self) -> f64 {
        0.5 * (self.left + self.right)
    }
}

/// One control period's sensor readings.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Sensors {
    /// Sonar distances, m, index 0 at −80° (right) to index 8 at +80° (left).
    pub sonar: [f64; 9],
    pub groups: SonarGroups,
    pub target: TargetReading,
    pub odometry: Odometry,
}
