//! Artificial potential field (Khatib, 1986): the target attracts, echoes repel.
//!
//! `U_att = ½ ζ ρ_g²` (conic beyond `attract_cap` m, so a far target does not swamp the
//! repulsion), `U_rep = ½ η (1/ρ − 1/ρ₀)²` for every echo within `influence` (ρ₀) m, zero
//! beyond; the robot heads along `F = −∇U` with a speed that falls as `F` turns away from the
//! heading. Echo points are the sonars' axis points of the last `keep_for` s, by dead
//! reckoning. Its known failure, a local minimum where the forces cancel (U-shaped traps), is
//! kept: that is the comparison.

use serde::{Deserialize, Serialize};

use super::{EchoMemory, MAX_TURN_RATE};
use crate::geometry::{Point, wrap_angle};
use crate::nav::dead_reckoning::Odometer;
use crate::robot::{Driver, RobotContext, WheelCommand};
use crate::robot::{MAX_WHEEL_SPEED, ROBOT_RADIUS};

/// Settings of the potential field.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ApfConfig {
    /// Attraction gain ζ, 1/s² (force per metre to the target).
    pub attract: f64,
    /// Beyond this distance the attraction stops growing, m.
    pub attract_cap: f64,
    /// Repulsion gain η, m³/s².
    pub repulse: f64,
    /// Influence distance ρ₀ of an echo (from the robot's disc), m.
    pub influence: f64,
    /// Echoes are kept this long, s.
    pub keep_for: f64,
    /// Turn-rate gain on the heading error, 1/s.
    pub turn_gain: f64,
}

impl Default for ApfConfig {
    fn default() -> Self {
        ApfConfig {
            attract: 1.0,
            attract_cap: 1.0,
            repulse: 0.02,
            influence: 0.8,
            keep_for: 2.0,
            turn_gain: 1.5,
        }
    }
}

/// The potential-field controller.
pub struct Apf {
    config: ApfConfig,
    odometer: Odometer,
    echoes: EchoMemory,
}

impl Apf {
    /// A controller with these settings.
    pub fn new(config: ApfConfig) -> Self {
        Apf { config, odometer: Odometer::default(), echoes: EchoMemory::new(config.keep_for) }
    }

    /// The force at `at` with the target at `target`.
    pub fn force(&self, at: Point, target: Point) -> Point {
        let c = &self.config;
        let to_goal = target - at;
        let d = to_goal.norm();
        let attract =
            if d <= c.attract_cap { to_goal * c.attract } else { to_goal * (c.attract * c.attract_cap / d) };
        let mut repel = Point::default();
        // Each obstacle point counts once, however many sweeps saw it: the echoes of the last
        // `keep_for` s, one per 5 cm cell (else the repulsion grows with the time spent facing
        // an obstacle, not with the obstacle).
        let mut seen = std::collections::HashSet::new();
        for e in self.echoes.points() {
            if !seen.insert(((e.x / 0.05).floor() as i64, (e.y / 0.05).floor() as i64)) {
                continue;
            }
            let away = at - e;
            let rho = (away.norm() - ROBOT_RADIUS).max(0.01);
            if rho < c.influence {
                let k = c.repulse * (1.0 / rho - 1.0 / c.influence) / (rho * rho);
                repel = repel + away * (k / away.norm().max(1e-9));
            }
        }
        attract + repel
    }
}

impl Driver for Apf {
    fn on_control(&mut self, ctx: &mut RobotContext<'_>) {
        let s = *ctx.sensors;
        let (pose, target) = self.odometer.update(&s, ctx.control_period);
        self.echoes.update(pose, &s.sonar, ctx.time);
        let f = self.force(pose.position, target);
        let error = wrap_angle(f.angle() - pose.heading);
        let v = MAX_WHEEL_SPEED * error.cos().max(0.0) * (f.norm() / self.config.attract_cap).min(1.0);
        let omega = (self.config.turn_gain * error).clamp(-MAX_TURN_RATE, MAX_TURN_RATE);
        *ctx.command = WheelCommand::from_motion(v, omega);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nav::dead_reckoning::OdomPose;
    use crate::robot::sonar::MAX_RANGE;

    #[test]
    fn the_target_attracts_and_an_echo_ahead_repels() {
        let mut apf = Apf::new(ApfConfig::default());
        let f = apf.force(Point::new(0.0, 0.0), Point::new(5.0, 0.0));
        assert!((f - Point::new(1.0, 0.0)).norm() < 1e-12, "conic attraction: {f:?}");
        let mut s = [MAX_RANGE; 9];
        s[4] = 0.3; // an echo 0.4 m ahead, 0.275 m from the robot's disc
        apf.echoes.update(OdomPose::default(), &s, 0.0);
        let f = apf.force(Point::new(0.0, 0.0), Point::new(5.0, 0.0));
        assert!(f.x < 1.0, "pushed back: {f:?}");
        // Beyond the influence distance, no repulsion.
        let far = apf.force(Point::new(-1.0, 0.0), Point::new(5.0, 0.0));
        assert!((far - Point::new(1.0, 0.0)).norm() < 1e-12);
    }
}
