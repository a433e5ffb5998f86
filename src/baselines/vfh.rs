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
    /// The cells an update changed, the only ones it can have emptied.
    touched: Vec<(i64, i64)>,
}

impl CertaintyGrid {
    /// Every cell whose centre `(i + ½, j + ½)·cell` can lie within `radius` of `centre`, in
    /// the map's order: the columns the disc spans, each through a range of its rows. (The
    /// whole map when the disc is not finite, its radius negative, or it spans more columns
    /// than the map has cells.)
    fn near(
        &self,
        centre: Point,
        radius: f64,
        cell: f64,
    ) -> Box<dyn Iterator<Item = (&(i64, i64), &f64)> + '_> {
        // A cell of room on each side for rounding.
        let span = |x: f64| ((x - radius) / cell - 1.5).floor()..=((x + radius) / cell + 0.5).ceil();
        let (xs, ys) = (span(centre.x), span(centre.y));
        let finite = [*xs.start(), *xs.end(), *ys.start(), *ys.end()].iter().all(|v| v.is_finite());
        if !finite || radius.is_nan() || radius < 0.0 || xs.end() - xs.start() > self.cells.len() as f64 {
            return Box::new(self.cells.iter());
        }
        let (j_lo, j_hi) = (*ys.start() as i64, *ys.end() as i64);
        Box::new(
            (*xs.start() as i64..=*xs.end() as i64)
                .flat_map(move |i| self.cells.range((i, j_lo)..=(i, j_hi))),
        )
    }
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
                    self.grid.touched.push(key);
                }
            }
            if echo {
                let key = self.key(origin + dir * d);
                let v = self.grid.cells.entry(key).or_insert(0.0);
                *v = (*v + c.increment).min(c.max_certainty);
                self.grid.touched.push(key);
            }
        }
        // Every other cell kept its certainty, above 0 since the last update.
        for key in self.grid.touched.drain(..) {
            if self.grid.cells.get(&key).is_some_and(|v| v.is_nan() || *v <= 0.0) {
                self.grid.cells.remove(&key);
            }
        }
    }

    /// The polar histogram at `pose`, sector 0 at the odometry frame's +x.
    fn histogram(&self, pose: OdomPose) -> Vec<f64> {
        let c = self.config;
        let n = self.sectors();
        let alpha = c.sector_deg.to_radians();
        let (a, b) = (1.0 + c.window * c.window, 1.0);
        let enlarge = ROBOT_RADIUS + c.safety;
        let mut h = vec![0.0; n];
        for (&(i, j), &cert) in self.grid.near(pose.position, c.window, c.cell) {
            let centre = Point::new((i as f64 + 0.5) * c.cell, (j as f64 + 0.5) * c.cell);
            let v = centre - pose.position;
            let d = v.norm();
            if d > c.window || d < 1e-6 {
                continue;
            }
            let m = cert * cert * (a - b * d * d);
            let beta = v.angle();
            let gamma = if d <= enlarge { std::f64::consts::FRAC_PI_2 } else { (enlarge / d).asin() };
            for k in sectors_near(beta, gamma, alpha, n) {
                if wrap_angle(k as f64 * alpha - beta).abs() <= gamma {
                    h[k] += m;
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
        for (&(i, j), &cert) in self.grid.near(pose.position, c.window, c.cell) {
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

/// The sectors `k` (of `n`, `k·alpha` rad each) that can be within `gamma` of `beta` (rad,
/// at most π/2 either side), each once: those of the arc `[β − γ, β + γ]` and its copy a turn
/// up, with a sector of room on each side for rounding, or all of them when that is no fewer.
fn sectors_near(beta: f64, gamma: f64, alpha: f64, n: usize) -> impl Iterator<Item = usize> {
    let span = |lo: f64, hi: f64| {
        let (lo, hi) = ((lo / alpha).floor() - 1.0, (hi / alpha).ceil() + 1.0);
        (lo.max(0.0), hi.min(n as f64 - 1.0))
    };
    let tau = std::f64::consts::TAU;
    let (a, b) = (span(beta - gamma, beta + gamma), span(beta - gamma + tau, beta + gamma + tau));
    let usable = [a.0, a.1, b.0, b.1].iter().all(|v| v.is_finite()) && gamma <= std::f64::consts::FRAC_PI_2;
    let (first, second) = if !usable || (a.1 - a.0) + (b.1 - b.0) + 2.0 >= n as f64 {
        ((0.0, n as f64 - 1.0), (1.0, 0.0))
    } else if b.0 <= a.1 + 1.0 {
        // The two overlap or touch: one range.
        ((a.0.min(b.0), a.1.max(b.1)), (1.0, 0.0))
    } else {
        (a, b)
    };
    let range = |(lo, hi): (f64, f64)| if lo <= hi { lo as usize..hi as usize + 1 } else { 0..0 };
    range(first).chain(range(second))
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

    #[test]
    fn the_windowed_grid_gives_the_histogram_and_masks_of_the_whole_grid_bit_for_bit() {
        let mut seed = 0x7f4_u64;
        let mut rnd = move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..300 {
            let mut config = VfhConfig::default();
            match case % 6 {
                4 => config.sector_deg = 7.0,
                5 => (config.window, config.cell, config.turn_radius) = (1.2, 0.07, 0.4),
                _ => {}
            }
            let (mut vfh, mut whole) = (Vfh::new(config), Vfh::new(config));
            let mut pose = OdomPose {
                position: Point::new(10.0 * rnd() - 5.0, 10.0 * rnd() - 5.0),
                heading: 7.0 * rnd(),
            };
            for _ in 0..(rnd() * 80.0) as usize {
                pose.position = pose.position + Point::new(0.4 * rnd() - 0.2, 0.4 * rnd() - 0.2);
                pose.heading += rnd() - 0.5;
                let s: Readings =
                    std::array::from_fn(|_| if rnd() < 0.3 { MAX_RANGE } else { 0.05 + 2.5 * rnd() });
                vfh.sense(pose, &s);
                // The update as first written: every cell of the grid looked at afterwards.
                let c = whole.config;
                for (i, &d) in s.iter().enumerate() {
                    let dir = Point::from_angle(pose.heading + sonar::axis(i));
                    let origin = pose.to_odom(sonar::mount(i));
                    for k in 0..((d / c.cell).floor() as usize).saturating_sub(1) {
                        let key = whole.key(origin + dir * (k as f64 * c.cell));
                        if let Some(v) = whole.grid.cells.get_mut(&key) {
                            *v = (*v - c.decrement).max(0.0);
                        }
                    }
                    if (MIN_RANGE..MAX_RANGE).contains(&d) {
                        let v = whole.grid.cells.entry(whole.key(origin + dir * d)).or_insert(0.0);
                        *v = (*v + c.increment).min(c.max_certainty);
                    }
                }
                whole.grid.cells.retain(|_, v| *v > 0.0);
                assert_eq!(vfh.grid.cells, whole.grid.cells, "case {case}");
            }
            // The histogram over every cell and every sector.
            let c = config;
            let alpha = c.sector_deg.to_radians();
            let enlarge = ROBOT_RADIUS + c.safety;
            let mut want = vec![0.0; vfh.sectors()];
            for (&(i, j), &cert) in &whole.grid.cells {
                let v = Point::new((i as f64 + 0.5) * c.cell, (j as f64 + 0.5) * c.cell) - pose.position;
                let d = v.norm();
                if d > c.window || d < 1e-6 {
                    continue;
                }
                let m = cert * cert * (1.0 + c.window * c.window - d * d);
                let gamma = if d <= enlarge { std::f64::consts::FRAC_PI_2 } else { (enlarge / d).asin() };
                for (k, hk) in want.iter_mut().enumerate() {
                    if wrap_angle(k as f64 * alpha - v.angle()).abs() <= gamma {
                        *hk += m;
                    }
                }
            }
            let got = vfh.histogram(pose);
            assert_eq!(
                got.iter().map(|h| h.to_bits()).collect::<Vec<_>>(),
                want.iter().map(|h| h.to_bits()).collect::<Vec<_>>(),
                "case {case}"
            );
            // Hysteresis on that histogram and the masks from every cell of the grid.
            let mut blocked = vfh.blocked.clone();
            for (b, &v) in blocked.iter_mut().zip(&want) {
                if v > c.tau_high {
                    *b = true;
                } else if v < c.tau_low {
                    *b = false;
                }
            }
            let (mut left_limit, mut right_limit) = (std::f64::consts::PI, -std::f64::consts::PI);
            let left_centre = pose.to_odom(Point::new(0.0, c.turn_radius));
            let right_centre = pose.to_odom(Point::new(0.0, -c.turn_radius));
            for (&(i, j), &cert) in &whole.grid.cells {
                let p = Point::new((i as f64 + 0.5) * c.cell, (j as f64 + 0.5) * c.cell);
                if cert < c.increment || p.distance(pose.position) > c.window {
                    continue;
                }
                let rel = wrap_angle((p - pose.position).angle() - pose.heading);
                if rel > 0.0 && p.distance(left_centre) < c.turn_radius + enlarge {
                    left_limit = left_limit.min(rel);
                }
                if rel < 0.0 && p.distance(right_centre) < c.turn_radius + enlarge {
                    right_limit = right_limit.max(rel);
                }
            }
            let want_free: Vec<bool> = (0..blocked.len())
                .map(|k| {
                    let rel = wrap_angle(k as f64 * alpha - pose.heading);
                    !blocked[k] && rel <= left_limit && rel >= right_limit
                })
                .collect();
            assert_eq!(vfh.free_sectors(pose), want_free, "case {case}");
        }
    }
}
