//! The robot's inputs and outputs as a navigation algorithm sees them, on a real robot or in the
//! simulator: each control period nine sonar readings (and their three groups), the target
//! sensor and the odometer in; wheel-speed commands out.

use super::sonar::{FRONT_GROUP, LEFT_GROUP, RIGHT_GROUP, Readings};

/// Target wheel speeds, m/s (positive = forward). The drive clamps them to ±0.15 m/s.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct WheelCommand {
    /// Left wheel, m/s.
    pub left: f64,
    /// Right wheel, m/s.
    pub right: f64,
}

impl WheelCommand {
    /// The wheel speeds for a forward speed `v` (m/s) and a turn rate `omega` (rad/s); when a
    /// wheel would exceed the bound, both are scaled down together, so the path's curvature is
    /// kept.
    pub fn from_motion(v: f64, omega: f64) -> Self {
        use super::{MAX_WHEEL_SPEED, WHEEL_BASE};
        let (l, r) = (v - omega * WHEEL_BASE / 2.0, v + omega * WHEEL_BASE / 2.0);
        let over = l.abs().max(r.abs()) / MAX_WHEEL_SPEED;
        let k = if over > 1.0 { 1.0 / over } else { 1.0 };
        WheelCommand { left: l * k, right: r * k }
    }
}

/// The three sonar groups of the paper, each the minimum of its three sensors, m.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SonarGroups {
    /// Left group (sensors at 40°, 60°, 80°), m.
    pub left: f64,
    /// Front group (−20°, 0°, 20°), m.
    pub front: f64,
    /// Right group (−80°, −60°, −40°), m.
    pub right: f64,
}

impl SonarGroups {
    /// Reduces nine sonar readings (index 0 = −80°, rightmost) to the three groups.
    pub fn from_readings(r: &Readings) -> Self {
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

/// Wheel speeds from the odometer (in the simulator: the ground speed at each wheel's contact
/// point along the heading), m/s.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Odometry {
    /// Left wheel, m/s.
    pub left: f64,
    /// Right wheel, m/s.
    pub right: f64,
}

impl Odometry {
    /// Robot speed r_s = (v_l + v_r) / 2, m/s.
    pub fn speed(&self) -> f64 {
        0.5 * (self.left + self.right)
    }

    /// Robot turn rate (v_r − v_l) / wheel base, rad/s, counter-clockwise positive.
    pub fn turn_rate(&self) -> f64 {
        (self.right - self.left) / super::WHEEL_BASE
    }
}

/// One control period's sensor readings.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Sensors {
    /// Sonar distances, m, index 0 at −80° (right) to index 8 at +80° (left).
    pub sonar: Readings,
    /// The three groups of the nine readings.
    pub groups: SonarGroups,
    /// The target sensor.
    pub target: TargetReading,
    /// The odometer.
    pub odometry: Odometry,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::{MAX_WHEEL_SPEED, WHEEL_BASE};

    #[test]
    fn wheels_keep_the_curvature_within_the_bound() {
        let c = WheelCommand::from_motion(0.1, 0.0);
        assert_eq!((c.left, c.right), (0.1, 0.1));
        let c = WheelCommand::from_motion(0.15, 1.0);
        assert!(c.right <= MAX_WHEEL_SPEED + 1e-12 && c.left > 0.0);
        let (v, w) = (0.5 * (c.left + c.right), (c.right - c.left) / WHEEL_BASE);
        assert!((w / v - 1.0 / 0.15).abs() < 1e-9, "same curvature");
        let c = WheelCommand::from_motion(0.0, 10.0);
        assert!((c.right - MAX_WHEEL_SPEED).abs() < 1e-12 && (c.left + MAX_WHEEL_SPEED).abs() < 1e-12);
    }
}
