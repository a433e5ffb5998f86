//! Pursuit: driving along the route by pure pursuit, where the paper's controller would steer.
//!
//! Why: the route gives the controller a bearing, but Table I gives obstacle avoidance the last
//! word: with a wall on the right and the way round its end to the right, the rules turn left
//! (rule 11: obstacle NEAR right, target RIGHT, SLOW → NS Z), and the robot stands where the
//! two balance; in mazes most corners are like that. With pursuit on, while there is a route the
//! robot steers for the route's point ahead with the curvature `2 sin α / L` (α its bearing,
//! L its distance), turning on the spot first when it is more than `turn_first` off, at up to
//! `speed`; the route already keeps the robot's radius and a margin from every echo, and the
//! guard still caps the speed by the strip ahead. Without a route, the paper's controller drives.

use serde::{Deserialize, Serialize};

use super::pipeline::{Period, Strategy};
use crate::geometry::Point;
use crate::robot::MAX_WHEEL_SPEED;
use crate::robot::WheelCommand;

/// Settings of pursuit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PursuitConfig {
    /// Top speed along the route, m/s.
    pub speed: f64,
    /// Turn on the spot first when the route's point is more than this off the heading, rad.
    pub turn_first: f64,
    /// Wheel speed of that turn, m/s.
    pub turn_speed: f64,
}

impl Default for PursuitConfig {
    fn default() -> Self {
        PursuitConfig { speed: 0.12, turn_first: 0.8, turn_speed: 0.06 }
    }
}

/// The wheel command that steers for `goal`, given in the robot frame (x ahead, y left).
pub fn command(goal: Point, c: &PursuitConfig) -> WheelCommand {
    let alpha = goal.angle();
    let l = goal.norm().max(1e-6);
    if alpha.abs() > c.turn_first {
        let s = alpha.signum() * c.turn_speed;
        return WheelCommand { left: -s, right: s };
    }
    let v = c.speed.min(MAX_WHEEL_SPEED) * alpha.cos();
    WheelCommand::from_motion(v, v * 2.0 * alpha.sin() / l)
}

/// Pure pursuit along the route, as a strategy: it proposes whenever the route has a point to
/// steer for.
pub struct Pursuit(pub PursuitConfig);

impl Strategy for Pursuit {
    fn name(&self) -> &'static str {
        "pursuit"
    }
    fn propose(&mut self, p: &mut Period<'_>) -> Option<WheelCommand> {
        p.route_goal.map(|goal| command(p.pose.to_local(goal), &self.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ahead_it_drives_and_curves_behind_it_turns_first() {
        let c = PursuitConfig::default();
        let straight = command(Point::new(1.0, 0.0), &c);
        assert!((straight.left - 0.12).abs() < 1e-12 && straight.left == straight.right);
        let left = command(Point::new(0.8, 0.3), &c);
        assert!(left.right > left.left && left.left > 0.0, "curves left: {left:?}");
        let behind = command(Point::new(-0.5, -0.2), &c);
        assert!(
            behind.left > 0.0 && behind.right < 0.0 && behind.left == -behind.right,
            "turns right first: {behind:?}"
        );
    }
}
