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
//!
//! The search finds the arc that rolling every arc against every echo finds, bit for bit, with
//! far less work ([`Dwa::choose`]).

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
    /// Buffers reused from one period to the next.
    scratch: Scratch,
    /// Periods spent turning on the spot because nothing else was admissible.
    pub recoveries: u64,
}

/// Steps of each simulated arc.
const ARC_STEPS: usize = 10;

/// The side of the echo grid's buckets, m (larger when the echoes are spread so wide that
/// there would be many more buckets than echoes).
const GRID_CELL: f64 = 0.2;

/// Room for rounding in the pruning tests, m: an echo or cell is passed over only when it is
/// farther than the nearest distance so far by more than this, so it could not have lowered
/// the minimum by a bit.
const PRUNE_MARGIN: f64 = 1e-9;

/// One velocity of the window: what is known of it before the echoes are looked at.
#[derive(Clone, Copy, Debug)]
struct Candidate {
    /// Heading and speed terms of the cost, a lower bound of the whole cost.
    bound: f64,
    /// Position in the window's sampling order (speed-major), which breaks ties.
    index: u32,
    v: f64,
    omega: f64,
}

/// What a period's search works in, kept to spare allocations.
#[derive(Clone, Debug, Default)]
struct Scratch {
    echoes: Vec<Point>,
    grid: EchoGrid,
    candidates: Vec<Candidate>,
    /// Each candidate's arc points, `ARC_STEPS` per candidate in `index` order.
    arcs: Vec<Point>,
    /// Per turn-rate sample, the unit vectors of the arc's headings after each step.
    directions: Vec<Point>,
}

/// The echoes in square buckets, so that a point's nearest echo is found among the buckets
/// near it.
#[derive(Clone, Debug, Default)]
struct EchoGrid {
    origin: Point,
    cell: f64,
    cols: i64,
    rows: i64,
    /// Where each bucket's points begin in `points` (`cols · rows + 1` entries).
    starts: Vec<u32>,
    points: Vec<Point>,
    bucket_of: Vec<u32>,
    next: Vec<u32>,
}

impl EchoGrid {
    fn cell_of(&self, p: Point) -> (i64, i64) {
        (
            ((p.x - self.origin.x) / self.cell).floor() as i64,
            ((p.y - self.origin.y) / self.cell).floor() as i64,
        )
    }

    /// Buckets `echoes` (finite points) over their bounding box.
    fn build(&mut self, echoes: &[Point]) {
        self.points.clear();
        self.starts.clear();
        self.bucket_of.clear();
        if echoes.is_empty() {
            (self.cols, self.rows) = (0, 0);
            return;
        }
        let (mut lo, mut hi) = (echoes[0], echoes[0]);
        for e in echoes {
            lo = Point::new(lo.x.min(e.x), lo.y.min(e.y));
            hi = Point::new(hi.x.max(e.x), hi.y.max(e.y));
        }
        self.origin = lo;
        let area = (hi.x - lo.x + GRID_CELL) * (hi.y - lo.y + GRID_CELL);
        self.cell = GRID_CELL.max((area / (4 * echoes.len() + 256) as f64).sqrt());
        let (c, r) = self.cell_of(hi);
        // The same expression puts `hi` in the last bucket and every echo in between.
        (self.cols, self.rows) = (c + 1, r + 1);
        let buckets = (self.cols * self.rows) as usize;
        self.starts.resize(buckets + 1, 0);
        for e in echoes {
            let (i, j) = self.cell_of(*e);
            let b = (j * self.cols + i) as usize;
            self.bucket_of.push(b as u32);
            self.starts[b + 1] += 1;
        }
        for b in 0..buckets {
            self.starts[b + 1] += self.starts[b];
        }
        self.points.resize(echoes.len(), Point::default());
        self.next.clear();
        self.next.extend_from_slice(&self.starts[..buckets]);
        for (e, &b) in echoes.iter().zip(&self.bucket_of) {
            self.points[self.next[b as usize] as usize] = *e;
            self.next[b as usize] += 1;
        }
    }

    /// The least of `nearest` and the distances from `p` (finite) to the echoes, as
    /// `min(nearest, p.distance(e))` over every echo would give it, bit for bit: buckets and
    /// echoes farther than the running minimum are passed over. Stops early, returning `None`,
    /// when `lost` says the minimum so far already decides the arc.
    fn nearest(&self, p: Point, mut nearest: f64, lost: &impl Fn(f64) -> bool) -> Option<f64> {
        if self.points.is_empty() {
            return Some(nearest);
        }
        let (pi, pj) = self.cell_of(p);
        let mut limit = (nearest + PRUNE_MARGIN) * (nearest + PRUNE_MARGIN);
        // Rings of buckets around `p`'s (which may lie outside the grid), outwards until no
        // bucket of the ring can be nearer than the minimum so far.
        let last_ring = (pi.abs_diff(0).max(pi.abs_diff(self.cols - 1)))
            .max(pj.abs_diff(0).max(pj.abs_diff(self.rows - 1))) as i64;
        for ring in 0..=last_ring {
            if ring >= 1 {
                let gap = (ring - 1) as f64 * self.cell;
                if gap * gap > limit {
                    break;
                }
            }
            let (j_lo, j_hi) = ((pj - ring).max(0), (pj + ring).min(self.rows - 1));
            for j in j_lo..=j_hi {
                let edge_row = j == pj - ring || j == pj + ring;
                let i_step = if edge_row || ring == 0 { 1 } else { 2 * ring };
                let mut i = pi - ring;
                while i <= pi + ring {
                    if (0..self.cols).contains(&i) {
                        // The bucket's nearest point to `p`.
                        let x0 = self.origin.x + i as f64 * self.cell;
                        let y0 = self.origin.y + j as f64 * self.cell;
                        let dx = (x0 - p.x).max(p.x - (x0 + self.cell)).max(0.0);
                        let dy = (y0 - p.y).max(p.y - (y0 + self.cell)).max(0.0);
                        // A bucket holds points up to a rounding beyond its sides: room for it.
                        let (dx, dy) = ((dx - PRUNE_MARGIN).max(0.0), (dy - PRUNE_MARGIN).max(0.0));
                        if dx * dx + dy * dy <= limit {
                            let b = (j * self.cols + i) as usize;
                            for e in &self.points[self.starts[b] as usize..self.starts[b + 1] as usize] {
                                let (ex, ey) = (p.x - e.x, p.y - e.y);
                                if ex * ex + ey * ey > limit {
                                    continue;
                                }
                                let d = p.distance(*e);
                                if d < nearest {
                                    nearest = d;
                                    if lost(nearest) {
                                        return None;
                                    }
                                    limit = (nearest + PRUNE_MARGIN) * (nearest + PRUNE_MARGIN);
                                }
                            }
                        }
                    }
                    i += i_step;
                }
            }
        }
        Some(nearest)
    }
}

impl Dwa {
    /// A controller with these settings.
    pub fn new(config: DwaConfig) -> Self {
        Dwa {
            config,
            odometer: Odometer::default(),
            echoes: EchoMemory::new(config.keep_for),
            scratch: Scratch::default(),
            recoveries: 0,
        }
    }

    /// The heading and speed terms of the cost of an arc ending at `end` with heading `h`.
    fn bound(&self, end: Point, h: f64, v: f64, target: Point) -> f64 {
        let c = &self.config;
        let heading_error = wrap_angle((target - end).angle() - h).abs();
        c.heading_weight * heading_error + c.speed_weight * (MAX_WHEEL_SPEED - v) / MAX_WHEEL_SPEED
    }

    /// The cost of driving `(v, ω)` along `arc` (its points after each step) given its heading
    /// and speed terms `bound`: infinite when the arc meets an echo or the robot could not stop
    /// before the nearest one. `None` when `lost` says the arc cannot be chosen.
    fn cost(
        &self,
        arc: &[Point],
        bound: f64,
        v: f64,
        grid: &EchoGrid,
        lost: &impl Fn(f64) -> bool,
    ) -> Option<f64> {
        let c = &self.config;
        let mut nearest = f64::INFINITY;
        // The far end first: where an arc meets an echo it usually does so there, and the
        // minimum does not depend on the order.
        for &p in arc.iter().rev() {
            if p.x.is_finite() && p.y.is_finite() {
                nearest = grid.nearest(p, nearest, lost)?;
            } else {
                for e in &grid.points {
                    nearest = nearest.min(p.distance(*e));
                }
            }
        }
        if nearest <= ROBOT_RADIUS {
            return Some(f64::INFINITY);
        }
        // Admissible: able to stop before the nearest echo on the way.
        if v > (2.0 * (nearest - ROBOT_RADIUS) * c.brake).sqrt() {
            return Some(f64::INFINITY);
        }
        Some(bound + c.clearance_weight * ROBOT_RADIUS / nearest)
    }

    /// The best `(v, ω)` in the dynamic window around the current `(v0, ω0)`.
    ///
    /// The lowest cost of the window, ties to the first in sampling order, found without
    /// rolling every arc against every echo, and the same choice bit for bit: each arc's
    /// heading and speed terms come first (the headings after each step are the same for every
    /// speed of a turn rate, so their sines and cosines are taken once per turn rate); the
    /// clearance term `clearance_weight · r/ρ` is never negative, so they bound its cost from
    /// below, and the arcs are tried in the order of that bound until it cannot beat the best
    /// so far. An arc's points are taken far end first, each one's nearest echo searched for in
    /// a grid of buckets ring by ring outwards, and the search stops as soon as the distance so
    /// far makes the arc collide, inadmissible or no better than the best (each of the three
    /// only gets worse as the distance falls, and a minimum does not depend on its order). With a negative or NaN
    /// clearance weight or braking deceleration, where those bounds do not hold, every arc is
    /// tried in full.
    pub fn choose(
        &self,
        from: Point,
        heading: f64,
        v0: f64,
        omega0: f64,
        target: Point,
        dt: f64,
    ) -> Option<(f64, f64)> {
        self.choose_in(&mut Scratch::default(), from, heading, v0, omega0, target, dt)
    }

    /// [`Dwa::choose`] in `s`'s buffers.
    #[allow(clippy::too_many_arguments)]
    fn choose_in(
        &self,
        s: &mut Scratch,
        from: Point,
        heading: f64,
        v0: f64,
        omega0: f64,
        target: Point,
        dt: f64,
    ) -> Option<(f64, f64)> {
        let c = &self.config;
        s.echoes.clear();
        s.echoes
            .extend(self.echoes.points().filter(|e| e.distance(from) < c.horizon * MAX_WHEEL_SPEED + 1.0));
        s.grid.build(&s.echoes);
        let (v_lo, v_hi) = ((v0 - c.accel * dt).max(0.0), (v0 + c.accel * dt).min(MAX_WHEEL_SPEED));
        let (w_lo, w_hi) = (
            (omega0 - c.turn_accel * dt).max(-MAX_TURN_RATE),
            (omega0 + c.turn_accel * dt).min(MAX_TURN_RATE),
        );
        let (nv, nw) = (c.v_samples.max(1), c.omega_samples.max(1));
        let arc_dt = c.horizon / ARC_STEPS as f64;
        // The headings along each turn rate's arcs.
        s.directions.clear();
        for j in 0..nw {
            let w = w_lo + (w_hi - w_lo) * j as f64 / (c.omega_samples.max(2) - 1) as f64;
            let mut h = heading;
            for _ in 0..ARC_STEPS {
                h += w * arc_dt;
                s.directions.push(Point::from_angle(h));
            }
        }
        s.candidates.clear();
        s.arcs.clear();
        for i in 0..nv {
            let v = v_lo + (v_hi - v_lo) * i as f64 / (c.v_samples.max(2) - 1) as f64;
            for j in 0..nw {
                let w = w_lo + (w_hi - w_lo) * j as f64 / (c.omega_samples.max(2) - 1) as f64;
                // The drive: both wheels within their bound.
                if v + w.abs() * WHEEL_BASE / 2.0 > MAX_WHEEL_SPEED + 1e-9 {
                    continue;
                }
                let mut p = from;
                let mut h = heading;
                for &dir in &s.directions[j * ARC_STEPS..(j + 1) * ARC_STEPS] {
                    h += w * arc_dt;
                    p = p + dir * (v * arc_dt);
                    s.arcs.push(p);
                }
                let index = (s.arcs.len() / ARC_STEPS - 1) as u32;
                let bound = self.bound(p, h, v, target);
                // A candidate whose heading and speed terms are not finite has no finite cost.
                if bound.is_finite() {
                    s.candidates.push(Candidate { bound, index, v, omega: w });
                }
            }
        }
        let pruned = c.clearance_weight >= 0.0 && c.brake >= 0.0;
        if pruned {
            // Finite bounds: `partial_cmp` is total on them (and takes −0 and +0 as equal, as
            // the costs' comparisons do).
            s.candidates.sort_unstable_by(|a, b| {
                a.bound.partial_cmp(&b.bound).unwrap_or(std::cmp::Ordering::Equal).then(a.index.cmp(&b.index))
            });
        }
        let mut best: Option<(f64, u32, f64, f64)> = None;
        for cand in &s.candidates {
            let beats = |cost: f64| best.is_none_or(|b| cost < b.0 || (cost == b.0 && cand.index < b.1));
            if pruned && !beats(cand.bound) {
                // Neither this arc nor any after it (their bounds are no lower) can win.
                break;
            }
            let lost = |nearest: f64| {
                pruned
                    && (nearest <= ROBOT_RADIUS
                        || cand.v > (2.0 * (nearest - ROBOT_RADIUS) * c.brake).sqrt()
                        || !beats(cand.bound + c.clearance_weight * ROBOT_RADIUS / nearest))
            };
            let at = cand.index as usize * ARC_STEPS;
            let Some(cost) = self.cost(&s.arcs[at..at + ARC_STEPS], cand.bound, cand.v, &s.grid, &lost)
            else {
                continue;
            };
            if cost.is_finite() && beats(cost) {
                best = Some((cost, cand.index, cand.v, cand.omega));
            }
        }
        best.map(|(_, _, v, w)| (v, w))
    }
}

impl Driver for Dwa {
    fn on_control(&mut self, ctx: &mut RobotContext<'_>) {
        let s = *ctx.sensors;
        let dt = ctx.control_period;
        let (pose, target) = self.odometer.update(&s, dt);
        self.echoes.update(pose, &s.sonar, ctx.time);
        let (v0, w0) = (s.odometry.speed(), s.odometry.turn_rate());
        let mut scratch = std::mem::take(&mut self.scratch);
        let chosen = self.choose_in(&mut scratch, pose.position, pose.heading, v0, w0, target, dt);
        self.scratch = scratch;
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

    /// Every arc rolled out against every echo, as the references describe it: what
    /// [`Dwa::choose`] must choose, bit for bit.
    fn choose_by_rolling_every_arc(
        dwa: &Dwa,
        from: Point,
        heading: f64,
        (v0, omega0): (f64, f64),
        target: Point,
        dt: f64,
    ) -> Option<(f64, f64)> {
        let c = &dwa.config;
        let echoes: Vec<Point> =
            dwa.echoes.points().filter(|e| e.distance(from) < c.horizon * MAX_WHEEL_SPEED + 1.0).collect();
        let cost = |v: f64, omega: f64| {
            let steps = 10;
            let dt = c.horizon / steps as f64;
            let (mut p, mut h) = (from, heading);
            let mut nearest = f64::INFINITY;
            for _ in 0..steps {
                h += omega * dt;
                p = p + Point::from_angle(h) * (v * dt);
                for e in &echoes {
                    nearest = nearest.min(p.distance(*e));
                }
            }
            if nearest <= ROBOT_RADIUS || v > (2.0 * (nearest - ROBOT_RADIUS) * c.brake).sqrt() {
                return f64::INFINITY;
            }
            let heading_error = wrap_angle((target - p).angle() - h).abs();
            c.heading_weight * heading_error
                + c.speed_weight * (MAX_WHEEL_SPEED - v) / MAX_WHEEL_SPEED
                + c.clearance_weight * ROBOT_RADIUS / nearest
        };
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
                if v + w.abs() * WHEEL_BASE / 2.0 > MAX_WHEEL_SPEED + 1e-9 {
                    continue;
                }
                let cost = cost(v, w);
                if cost.is_finite() && best.is_none_or(|b| cost < b.0) {
                    best = Some((cost, v, w));
                }
            }
        }
        best.map(|(_, v, w)| (v, w))
    }

    #[test]
    fn the_pruned_search_chooses_what_rolling_every_arc_against_every_echo_chooses() {
        let mut seed = 0x0d3a_u64;
        let mut rnd = move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut scratch = Scratch::default();
        let mut chosen = 0;
        for case in 0..3000 {
            let mut config = DwaConfig::default();
            match case % 10 {
                // Settings where the bounds do not hold, and ties (no heading or clearance term).
                7 => config.clearance_weight = -0.5,
                8 => (config.heading_weight, config.clearance_weight) = (0.0, 0.0),
                9 => config.brake = 0.0,
                _ => {}
            }
            let mut dwa = Dwa::new(config);
            let from = Point::new(4.0 * rnd() - 2.0, 4.0 * rnd() - 2.0);
            let heading = 7.0 * rnd() - 3.5;
            // Echoes in a few clusters (obstacles) and scattered, some repeated exactly.
            let mut s = [MAX_RANGE; 9];
            let clusters = (rnd() * 4.0) as usize;
            for step in 0..(rnd() * 30.0) as usize {
                let pose = OdomPose {
                    position: from + Point::new(0.3 * rnd() - 0.15, 0.3 * rnd() - 0.15),
                    heading: heading + rnd() - 0.5,
                };
                for (k, d) in s.iter_mut().enumerate() {
                    *d = if k % 4 < clusters { 0.15 + 1.6 * rnd() } else { MAX_RANGE };
                }
                dwa.echoes.update(pose, &s, step as f64 * 0.1);
            }
            let target = from + Point::from_angle(7.0 * rnd()) * (0.5 + 5.0 * rnd());
            let (v0, w0) = (0.16 * rnd() - 0.005, 2.0 * rnd() - 1.0);
            let want = choose_by_rolling_every_arc(&dwa, from, heading, (v0, w0), target, 0.1);
            let got = dwa.choose_in(&mut scratch, from, heading, v0, w0, target, 0.1);
            assert_eq!(
                got.map(|(v, w)| (v.to_bits(), w.to_bits())),
                want.map(|(v, w)| (v.to_bits(), w.to_bits())),
                "case {case}"
            );
            if want.is_some() {
                chosen += 1;
            }
        }
        assert!(chosen > 1000, "{chosen} cases with a choice");
    }
}
