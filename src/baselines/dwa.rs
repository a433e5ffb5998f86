//! The Dynamic Window Approach (Fox, Burgard & Thrun, 1997) on sonar echo points.
//!
//! Each control period it searches the velocities `(v, ω)` the drive can reach within the
//! period (the dynamic window, from our drive's limits), keeps the admissible ones (the robot
//! can stop before the nearest echo on that arc: `v ≤ √(2·dist·v̇_b)`), simulates each arc for
//! `horizon` s and picks the one with the lowest cost, PythonRobotics' mapless formulation and
//! weights (0.15, 1, 1): `heading_weight · |heading error at the arc's end| + speed_weight ·
//! (v_max − v)/v_max + clearance_weight · r/ρ`, with ρ the arc's nearest distance to an echo and
//! r the robot's radius, infinite when ρ ≤ r. (That implementation is for a 1 m/s robot of 1 m
//! radius; dividing by v_max and multiplying by r makes the terms the same size for ours.) When both the best and the current speed are about zero it turns on the spot, as that
//! implementation does. Echoes are the sonars' axis points of the last `keep_for` s.

use serde::{Deserialize, Serialize};

use super::{EchoMemory, MAX_TURN_RATE};
use crate::geometry::{Point, wrap_angle};
use crate::nav::dead_reckoning::Odometer;
use crate::robot::{Driver, RobotContext, WheelCommand};
use crate::robot::{MAX_WHEEL_SPEED, ROBOT_RADIUS, WHEEL_BASE};

/// Settings of the dynamic window.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DwaConfig {
    /// Linear acceleration limit, m/s² (our drive reaches 0.15 m/s in about 0.13 s; kept lower,
    /// as a real controller would).
    pub accel: f64,
    /// Angular acceleration limit, rad/s².
    pub turn_accel: f64,
    /// Braking deceleration for the admissibility test, m/s².
    pub brake: f64,
    /// Speed samples across the window.
    pub v_samples: usize,
    /// Turn-rate samples across the window.
    pub omega_samples: usize,
    /// How far ahead each arc is simulated, s (PythonRobotics: 3.0).
    pub horizon: f64,
    /// Weight of the heading error at the arc's end, 1/rad (PythonRobotics: 0.15).
    pub heading_weight: f64,
    /// Weight of the speed given up, as a share of the top speed (PythonRobotics: 1).
    pub speed_weight: f64,
    /// Weight of the nearness to echoes, r/ρ (PythonRobotics: 1).
    pub clearance_weight: f64,
    /// Echoes are kept this long, s.
    pub keep_for: f64,
}

impl Default for DwaConfig {
    fn default() -> Self {
        DwaConfig {
            accel: 0.5,
            turn_accel: 3.0,
            brake: 0.5,
            v_samples: 8,
            omega_samples: 21,
            horizon: 3.0,
            heading_weight: 0.15,
            speed_weight: 1.0,
            clearance_weight: 1.0,
            keep_for: 3.0,
        }
    }
}

/// The DWA controller.
pub struct Dwa {
    config: DwaConfig,
    odometer: Odometer,
    echoes: EchoMemory,
    /// Periods spent turning on the spot because nothing else was admissible.
    pub recoveries: u64,
}

impl Dwa {
    /// A controller with these settings.
    pub fn new(config: DwaConfig) -> Self {
        Dwa { config, odometer: Odometer::default(), echoes: EchoMemory::new(config.keep_for), recoveries: 0 }
    }

    /// The cost of driving `(v, ω)` from `from` for the horizon with the target at `target`:
    /// infinite when the arc meets an echo or the robot could not stop before the nearest one.
    fn cost(&self, from: Point, heading: f64, v: f64, omega: f64, target: Point, echoes: &[Point]) -> f64 {
        let c = &self.config;
        let steps = 10;
        let dt = c.horizon / steps as f64;
        let (mut p, mut h) = (from, heading);
        let mut nearest = f64::INFINITY;
        for _ in 0..steps {
            h += omega * dt;
            p = p + Point::from_angle(h) * (v * dt);
            for e in echoes {
                nearest = nearest.min(p.distance(*e));
            }
        }
        if nearest <= ROBOT_RADIUS {
            return f64::INFINITY;
        }
        // Admissible: able to stop before the nearest echo on the way.
        if v > (2.0 * (nearest - ROBOT_RADIUS) * c.brake).sqrt() {
            return f64::INFINITY;
        }
        let heading_error = wrap_angle((target - p).angle() - h).abs();
        c.heading_weight * heading_error
            + c.speed_weight * (MAX_WHEEL_SPEED - v) / MAX_WHEEL_SPEED
            + c.clearance_weight * ROBOT_RADIUS / nearest
    }

    /// The best `(v, ω)` in the dynamic window around the current `(v0, ω0)`.
    pub fn choose(
        &self,
        from: Point,
        heading: f64,
        v0: f64,
        omega0: f64,
        target: Point,
        dt: f64,
    ) -> Option<(f64, f64)> {
        let c = &self.config;
        let echoes: Vec<Point> =
            self.echoes.points().filter(|e| e.distance(from) < c.horizon * MAX_WHEEL_SPEED + 1.0).collect();
        let (v_lo, v_hi) = ((v0 - c.accel * dt).max(0.0), (v0 + c.accel * dt).min(MAX_WHEEL_SPEED));
        let (w_lo, w_hi) = (
            (omega0 - c.turn_accel * dt).max(-MAX_TURN_RATE),
            (omega0 + c.turn_accel * dt).min(MAX_TURN_RATE),
        );
        let mut best: Option<(f64, f64, f64)> = None;
        for i in 0..c.v_samples.max(1) {
            let v = v_lo + (v_hi - v_lo) * i as f64 / (c.v_samples.max(2) - 1) as f64;
            for j in 0..c.omega_samples.max(1) {
                let w = w_lo + (w_hi - w_lo) * j as f64 / (c.omega_samples.max(2) - 1) as f64;
                // The drive: both wheels within their bound.
                if v + w.abs() * WHEEL_BASE / 2.0 > MAX_WHEEL_SPEED + 1e-9 {
                    continue;
                }
                let cost = self.cost(from, heading, v, w, target, &echoes);
                if cost.is_finite() && best.is_none_or(|b| cost < b.0) {
                    best = Some((cost, v, w));
                }
            }
        }
        best.map(|(_, v, w)| (v, w))
    }
}

impl Driver for Dwa {
    fn on_control(&mut self, ctx: &mut RobotContext<'_>) {
        let s = *ctx.sensors;
        let dt = ctx.control_period;
        let (pose, target) = self.odometer.update(&s, dt);
        self.echoes.update(pose, &s.sonar, ctx.time);
        let (v0, w0) = (s.odometry.speed(), s.odometry.turn_rate());
        let chosen = self.choose(pose.position, pose.heading, v0, w0, target, dt);
        let (v, w) = match chosen {
            Some((v, w)) if !(v.abs() < 1e-3 && v0.abs() < 1e-3) => (v, w),
            // Stuck (nothing admissible, or standing): turn on the spot towards the target.
            _ => {
                self.recoveries += 1;
                let side = wrap_angle((target - pose.position).angle() - pose.heading).signum();
                (0.0, side * MAX_TURN_RATE * 0.5)
            }
        };
        *ctx.command = WheelCommand::from_motion(v, w);
    }

    fn report(&self) -> Vec<(&'static str, String)> {
        vec![("recoveries", format!("{} periods turning on the spot", self.recoveries))]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nav::dead_reckoning::OdomPose;
    use crate::robot::sonar::MAX_RANGE;

    #[test]
    fn the_window_avoids_an_echo_ahead_and_heads_for_the_target_in_the_open() {
        let mut dwa = Dwa::new(DwaConfig::default());
        let target = Point::new(5.0, 0.0);
        let (v, w) = dwa.choose(Point::default(), 0.0, 0.1, 0.0, target, 0.1).unwrap();
        assert!(v > 0.1 && w.abs() < 0.2, "straight on: {v} {w}");
        // An echo 0.35 m ahead: straight on is not admissible; it turns or slows.
        let mut s = [MAX_RANGE; 9];
        s[4] = 0.25;
        dwa.echoes.update(OdomPose::default(), &s, 0.0);
        let chosen = dwa.choose(Point::default(), 0.0, 0.1, 0.0, target, 0.1);
        assert!(chosen.is_none_or(|(v, w)| w.abs() > 0.2 || v < 0.06), "{chosen:?}");
    }
}
