//! Guard: the robot moves only where its sonars vouch for the way.
//!
//! Why: the paper's rules command both wheels backwards at low speed, and no sonar looks
//! behind, so in clutter the robot backed into cylinders it had never seen; and the rules
//! react to the three group minima, not to what lies in the strip the robot's disc will sweep,
//! so near a cylinder at the front-side the robot still drove into it. The guard caps the
//! forward speed by the clearance of that strip (the robot's width plus `margin`, straight ahead,
//! from each cone's whole arc): full speed from `slow` m, nothing below `stop` m; and it lets the
//! robot back up no faster than `max_reverse`. Turning on the spot is always allowed: a disc that
//! turns in place touches nothing new.

use serde::{Deserialize, Serialize};

use crate::robot::io::WheelCommand;
use crate::robot::sonar::{ANGLES_DEG, CONE_DEG, COUNT, MAX_RANGE, RING_RADIUS};
use crate::robot::{MAX_WHEEL_SPEED, ROBOT_RADIUS};
use crate::world::Point;

/// Settings of the guard.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GuardConfig {
    /// Half the strip's width beyond the robot's radius, m.
    pub margin: f64,
    /// No forward motion when the strip is clear for less than this ahead of the disc, m.
    pub stop: f64,
    /// Full speed when it is clear for this, m.
    pub slow: f64,
    /// Fastest backing up (mean wheel speed), m/s.
    pub max_reverse: f64,
}

impl Default for GuardConfig {
    fn default() -> Self {
        GuardConfig { margin: 0.03, stop: 0.05, slow: 0.4, max_reverse: 0.0 }
    }
}

/// How far ahead of the robot's disc the strip it would sweep driving straight on is known
/// clear, m (up to [`LOOK_AHEAD`]). A cone's reading `d` shows its part of the strip free up to
/// `d` from the sensor; beyond it the echo may be anywhere on the arc, so that part counts as
/// taken.
pub fn corridor_clearance(sonar: &[f64; COUNT], margin: f64) -> f64 {
    let half = (CONE_DEG / 2.0).to_radians();
    let width = ROBOT_RADIUS + margin;
    let cones: Vec<(Point, f64, f64)> = ANGLES_DEG
        .iter()
        .zip(sonar)
        .filter(|(_, d)| **d < MAX_RANGE)
        .map(|(a, &d)| (Point::from_angle(a.to_radians()) * RING_RADIUS, a.to_radians(), d))
        .collect();
    let mut clear = LOOK_AHEAD;
    for k in 0..=6 {
        let y = -width + 2.0 * width * k as f64 / 6.0;
        let edge = (ROBOT_RADIUS * ROBOT_RADIUS - y.abs().min(ROBOT_RADIUS).powi(2)).sqrt();
        let mut x = edge;
        while x - edge < clear {
            let p = Point::new(x, y);
            let taken = cones.iter().any(|&(o, axis, d)| {
                let v = p - o;
                v.norm() >= d && crate::world::wrap_angle(v.angle() - axis).abs() <= half
            });
            if taken {
                clear = clear.min(x - edge);
                break;
            }
            x += 0.01;
        }
    }
    clear
}

/// How far ahead the guard looks, m.
pub const LOOK_AHEAD: f64 = 1.0;

/// The command with its forward speed capped by the clearance and its backing up limited.
pub fn guard(command: WheelCommand, sonar: &[f64; COUNT], c: &GuardConfig) -> WheelCommand {
    let (mean, half_diff) = (0.5 * (command.left + command.right), 0.5 * (command.right - command.left));
    let clear = corridor_clearance(sonar, c.margin);
    let cap = MAX_WHEEL_SPEED * ((clear - c.stop) / (c.slow - c.stop)).clamp(0.0, 1.0);
    let mean = mean.min(cap).max(-c.max_reverse);
    WheelCommand { left: mean - half_diff, right: mean + half_diff }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_strip_ahead_caps_the_speed_and_reversing_is_stopped() {
        let free = [MAX_RANGE; COUNT];
        assert_eq!(corridor_clearance(&free, 0.03), LOOK_AHEAD);
        // An echo 0.3 m ahead of the front sensor: the strip is known free for 0.275 m.
        let mut ahead = free;
        ahead[4] = 0.3;
        assert!(
            (corridor_clearance(&ahead, 0.03) - 0.275).abs() < 0.011,
            "{}",
            corridor_clearance(&ahead, 0.03)
        );
        // An echo at 80° on the left, 0.3 m out: its cone does not reach the strip.
        let mut beside = free;
        beside[8] = 0.3;
        assert_eq!(corridor_clearance(&beside, 0.03), LOOK_AHEAD);
        // Close at 40° on the left: in the strip.
        let mut front_side = free;
        front_side[6] = 0.04;
        assert!(corridor_clearance(&front_side, 0.03) < 0.05);
        let c = GuardConfig::default();
        let full = WheelCommand { left: 0.15, right: 0.15 };
        assert_eq!(guard(full, &free, &c), full);
        let capped = guard(full, &ahead, &c);
        assert!(capped.left < 0.15 && capped.left > 0.0 && capped.left == capped.right, "{capped:?}");
        let stopped = guard(WheelCommand { left: 0.1, right: 0.14 }, &front_side, &c);
        assert!(
            (stopped.left + 0.02).abs() < 1e-12 && (stopped.right - 0.02).abs() < 1e-12,
            "turns on the spot: {stopped:?}"
        );
        let back = guard(WheelCommand { left: -0.15, right: -0.1 }, &free, &c);
        assert!((back.left + back.right).abs() < 1e-12, "no backing up: {back:?}");
    }
}
