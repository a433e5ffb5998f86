//! VFH+ (Ulrich & Borenstein, 1998) on a certainty grid of sonar echoes.
//!
//! - Certainty grid (odometry frame, `cell` m): each echo adds `increment` to the cell on the
//!   cone's axis at the reading (clamped at `max_certainty`); cells on the axis before it lose
//!   `decrement` (HIMM's update).
//! - Polar histogram over the active window (cells within `window` m): sector k (α = `sector_deg`)
//!   sums `m = c² (a − b·d²)` (a − b·d_max² = 1) of every cell whose enlarged angle
//!   `[β − γ, β + γ]`, `γ = asin((r_robot + d_safety)/d)`, covers it.
//! - Binary histogram with hysteresis (`tau_high`, `tau_low`), masked by the sectors the robot
//!   cannot reach past an obstacle along its tightest turning arcs (`turn_radius`).
//! - Candidates: a valley narrower than `s_max` sectors gives its centre; a wider one its two
//!   borders moved `s_max/2` inwards, and the target's direction if inside it.
//! - Cost `g = μ₁ Δ(c, k_target) + μ₂ Δ(c, heading) + μ₃ Δ(c, k_previous)`, μ = (5, 2, 2),
//!   s_max = 16 (the references' implementation values); speed falls with the obstacle density
//!   ahead, as in Player's `vfh` driver.

use serde::{Deserialize, Serialize};

use super::MAX_TURN_RATE;
use crate::geometry::{Point, wrap_angle};
use crate::nav::dead_reckoning::OdomPose;
use crate::nav::dead_reckoning::Odometer;
use crate::robot::sonar::{self, MAX_RANGE, MIN_RANGE, Readings};
use crate::robot::{Driver, RobotContext, WheelCommand};
use crate::robot::{MAX_WHEEL_SPEED, ROBOT_RADIUS};

/// Settings of VFH+.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VfhConfig {
    /// Grid cell size, m (Player: 0.1).
    pub cell: f64,
    /// Radius of the active window, m (Player: 61 cells of 0.1 m, so about 3 m).
    pub window: f64,
    /// Sector width α, degrees (5).
    pub sector_deg: f64,
    /// Safety distance d_s added to the robot's radius, m (Player: 0.1).
    pub safety: f64,
    /// Certainty added by an echo, and its cap (HIMM: 3 and 15).
    pub increment: f64,
    /// Certainty cap.
    pub max_certainty: f64,
    /// Certainty removed from cells the cone passes through before the echo (HIMM: 1).
    pub decrement: f64,
    /// Hysteresis thresholds of the binary histogram.
    pub tau_high: f64,
    /// Below this a sector is free again.
    pub tau_low: f64,
    /// Valleys wider than this many sectors are wide (16).
    pub s_max: usize,
    /// Cost weights μ₁ (target), μ₂ (heading), μ₃ (previous direction): 5, 2, 2.
    pub mu: [f64; 3],
    /// Tightest turning radius for the masked histogram, m.
    pub turn_radius: f64,
    /// Turn-rate gain on the chosen direction's error, 1/s.
    pub turn_gain: f64,
}

impl Default for VfhConfig {
    fn default() -> Self {
        VfhConfig {
            cell: 0.1,
            window: 3.0,
            sector_deg: 5.0,
            safety: 0.1,
            increment: 3.0,
            max_certainty: 15.0,
            decrement: 1.0,
            tau_high: 40.0,
            tau_low: 20.0,
            s_max: 16,
            mu: [5.0, 2.0, 2.0],
            turn_radius: 0.05,
            turn_gain: 1.5,
        }
    }
}

/// The certainty grid: a sparse map of cell → certainty, odometry frame.
#[derive(Clone, Debug, Default)]
struct CertaintyGrid {
    // Ordered, so that sums over it (and so the runs) are the same every time.
    cells: std::collections::BTreeMap<(i64, i64), f64>,
}

/// The VFH+ controller.
pub struct Vfh {
    config: VfhConfig,
    odometer: Odometer,
    grid: CertaintyGrid,
    blocked: Vec<bool>,
    previous: Option<f64>,
    /// Periods with every direction blocked (the robot turned on the spot).
    pub blocked_periods: u64,
}

impl Vfh {
    /// A controller with these settings.
    pub fn new(config: VfhConfig) -> Self {
        let n = (360.0 / config.sector_deg).round() as usize;
        Vfh {
            config,
            odometer: Odometer::default(),
            grid: CertaintyGrid::default(),
            blocked: vec![false; n],
            previous: None,
            blocked_periods: 0,
        }
    }

    fn sectors(&self) -> usize {
        self.blocked.len()
    }

    fn key(&self, p: Point) -> (i64, i64) {
        ((p.x / self.config.cell).floor() as i64, (p.y / self.config.cell).floor() as i64)
    }

    /// HIMM's update along each sonar's axis.
    fn sense(&mut self, pose: OdomPose, sonar: &Readings) {
        let c = self.config;
        for (i, &d) in sonar.iter().enumerate() {
            let dir = Point::from_angle(pose.heading + sonar::axis(i));
            let origin = pose.to_odom(sonar::mount(i));
            let echo = (MIN_RANGE..MAX_RANGE).contains(&d);
            let steps = (d / c.cell).floor() as usize;
            for k in 0..steps.saturating_sub(1) {
                let key = self.key(origin + dir * (k as f64 * c.cell));
                if let Some(v) = self.grid.cells.get_mut(&key) {
                    *v = (*v - c.decrement).max(0.0);
                }
            }
            if echo {
                let v = self.grid.cells.entry(self.key(origin + dir * d)).or_insert(0.0);
                *v = (*v + c.increment).min(c.max_certainty);
            }
        }
        self.grid.cells.retain(|_, v| *v > 0.0);
    }

    /// The polar histogram at `pose`, sector 0 at the odometry frame's +x.
    fn histogram(&self, pose: OdomPose) -> Vec<f64> {
        let c = self.config;
        let n = self.sectors();
        let alpha = c.sector_deg.to_radians();
        let (a, b) = (1.0 + c.window * c.window, 1.0);
        let enlarge = ROBOT_RADIUS + c.safety;
        let mut h = vec![0.0; n];
        for (&(i, j), &cert) in &self.grid.cells {
            let centre = Point::new((i as f64 + 0.5) * c.cell, (j as f64 + 0.5) * c.cell);
            let v = centre - pose.position;
            let d = v.norm();
            if d > c.window || d < 1e-6 {
                continue;
            }
            let m = cert * cert * (a - b * d * d);
            let beta = v.angle();
            let gamma = if d <= enlarge { std::f64::consts::FRAC_PI_2 } else { (enlarge / d).asin() };
            for (k, hk) in h.iter_mut().enumerate() {
                if wrap_angle(k as f64 * alpha - beta).abs() <= gamma {
                    *hk += m;
                }
            }
        }
        h
    }

    /// Free (true) or blocked sectors after hysteresis and masking.
    fn free_sectors(&mut self, pose: OdomPose) -> Vec<bool> {
        let c = self.config;
        let h = self.histogram(pose);
        for (b, &v) in self.blocked.iter_mut().zip(&h) {
            if v > c.tau_high {
                *b = true;
            } else if v < c.tau_low {
                *b = false;
            }
        }
        // Masking: an obstacle cell within reach of the left (right) turning circle blocks every
        // direction to the left (right) of it up to the back.
        let alpha = c.sector_deg.to_radians();
        let n = self.sectors();
        let r = c.turn_radius;
        let enlarge = ROBOT_RADIUS + c.safety;
        let (mut left_limit, mut right_limit) = (std::f64::consts::PI, -std::f64::consts::PI);
        let left_centre = pose.to_odom(Point::new(0.0, r));
        let right_centre = pose.to_odom(Point::new(0.0, -r));
        for (&(i, j), &cert) in &self.grid.cells {
            if cert < c.increment {
                continue;
            }
            let p = Point::new((i as f64 + 0.5) * c.cell, (j as f64 + 0.5) * c.cell);
            let rel = wrap_angle((p - pose.position).angle() - pose.heading);
            if p.distance(pose.position) > c.window {
                continue;
            }
            if rel > 0.0 && p.distance(left_centre) < r + enlarge {
                left_limit = left_limit.min(rel);
            }
            if rel < 0.0 && p.distance(right_centre) < r + enlarge {
                right_limit = right_limit.max(rel);
            }
        }
        (0..n)
            .map(|k| {
                let rel = wrap_angle(k as f64 * alpha - pose.heading);
                !self.blocked[k] && rel <= left_limit && rel >= right_limit
            })
            .collect()
    }

    /// The chosen direction (odometry frame, rad), or `None` when every sector is blocked.
    pub fn direction(&mut self, pose: OdomPose, target: Point) -> Option<f64> {
        let c = self.config;
        let free = self.free_sectors(pose);
        let n = free.len();
        let alpha = c.sector_deg.to_radians();
        let sector_of = |angle: f64| ((angle.rem_euclid(std::f64::consts::TAU) / alpha).round() as usize) % n;
        let k_target = sector_of((target - pose.position).angle());
        let k_heading = sector_of(pose.heading);
        let k_previous = self.previous.map_or(k_target, sector_of);
        let diff = |a: usize, b: usize| {
            let d = a.abs_diff(b);
            d.min(n - d) as f64
        };
        // Valleys: runs of free sectors, found from a blocked one (all free: one valley).
        let mut candidates = Vec::new();
        if free.iter().all(|&f| f) {
            candidates.push(k_target);
        } else {
            let start = free.iter().position(|&f| !f)?;
            let mut k = 0;
            while k < n {
                let i = (start + k) % n;
                if !free[i] {
                    k += 1;
                    continue;
                }
                let first = i;
                let mut len = 0;
                while k < n && free[(start + k) % n] {
                    len += 1;
                    k += 1;
                }
                let last = (first + len - 1) % n;
                if len <= c.s_max {
                    candidates.push((first + len / 2) % n);
                } else {
                    candidates.push((first + c.s_max / 2) % n);
                    candidates.push((last + n - c.s_max / 2) % n);
                    let inside = (k_target + n - first) % n < len;
                    if inside {
                        candidates.push(k_target);
                    }
                }
            }
        }
        let [m1, m2, m3] = c.mu;
        let best = candidates.into_iter().min_by(|&a, &b| {
            let g = |k| m1 * diff(k, k_target) + m2 * diff(k, k_heading) + m3 * diff(k, k_previous);
            g(a).total_cmp(&g(b))
        })?;
        let angle = best as f64 * alpha;
        self.previous = Some(angle);
        Some(angle)
    }
}

impl Driver for Vfh {
    fn on_control(&mut self, ctx: &mut RobotContext<'_>) {
        let s = *ctx.sensors;
        let (pose, target) = self.odometer.update(&s, ctx.control_period);
        self.sense(pose, &s.sonar);
        let (v, w) = match self.direction(pose, target) {
            Some(dir) => {
                let error = wrap_angle(dir - pose.heading);
                // Slower when turning, and near obstacles ahead (the front sonars).
                let ahead = s.groups.front.min(MAX_RANGE) / MAX_RANGE;
                let v = MAX_WHEEL_SPEED * error.cos().max(0.0) * ahead.max(0.2);
                (v, (self.config.turn_gain * error).clamp(-MAX_TURN_RATE, MAX_TURN_RATE))
            }
            None => {
                self.blocked_periods += 1;
                (0.0, MAX_TURN_RATE * 0.5)
            }
        };
        *ctx.command = WheelCommand::from_motion(v, w);
    }

    fn report(&self) -> Vec<(&'static str, String)> {
        vec![("blocked", format!("{} periods with every direction blocked", self.blocked_periods))]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wall_ahead_blocks_the_sectors_in_front_and_the_choice_goes_round_it() {
        let mut vfh = Vfh::new(VfhConfig::default());
        let pose = OdomPose::default();
        let target = Point::new(5.0, 0.0);
        // Nothing seen: the target's direction.
        assert_eq!(vfh.direction(pose, target), Some(0.0));
        // A wall 0.5 m ahead seen by the three front sonars, a few times.
        let mut s = [MAX_RANGE; 9];
        s[3] = 0.45;
        s[4] = 0.4;
        s[5] = 0.45;
        for _ in 0..5 {
            vfh.sense(pose, &s);
        }
        let free = vfh.free_sectors(pose);
        assert!(!free[0], "straight ahead is blocked");
        let dir = vfh.direction(pose, target).unwrap();
        assert!(wrap_angle(dir).abs() > 20f64.to_radians(), "goes round: {}", dir.to_degrees());
    }
}
