//! An occupancy grid and the Lazy Theta* search on it: any-angle shortest paths through free
//! cells, into a disc around the goal.

use std::cmp::Ordering as CmpOrdering;
use std::collections::BinaryHeap;

use super::{Plan, PlanError};
use crate::geometry::Point;

/// Cells of a rectangle, each free or blocked (the obstacles already inflated by the robot).
#[derive(Clone, Debug)]
pub(crate) struct OccupancyGrid {
    pub origin: Point,
    pub res: f64,
    pub nx: usize,
    pub ny: usize,
    pub blocked: Vec<bool>,
}

impl OccupancyGrid {
    /// A free grid of `nx` × `ny` cells of `res` m from `origin` (its lower-left corner).
    pub fn new(origin: Point, res: f64, nx: usize, ny: usize) -> Self {
        OccupancyGrid { origin, res, nx, ny, blocked: vec![false; nx * ny] }
    }

    /// Whether the segment from `a` to `b` crosses only free cells, not counting those within
    /// one cell of `a` (where the robot may stand inside an inflated echo).
    pub fn line_of_sight_from(&self, a: Point, b: Point) -> bool {
        let len = a.distance(b);
        let steps = (len / (self.res / 2.0)).ceil().max(1.0) as usize;
        (0..=steps)
            .map(|k| a.lerp(b, k as f64 / steps as f64))
            .filter(|p| p.distance(a) > self.res)
            .all(|p| !self.blocked_at(p))
    }

    /// Whether the cell holding `p` is blocked (outside the grid counts as blocked).
    pub fn blocked_at(&self, p: Point) -> bool {
        let (fx, fy) = ((p.x - self.origin.x) / self.res, (p.y - self.origin.y) / self.res);
        if fx < 0.0 || fy < 0.0 || fx >= self.nx as f64 || fy >= self.ny as f64 {
            return true;
        }
        self.blocked[fy as usize * self.nx + fx as usize]
    }

    /// The centre of the free cell nearest to `p`, within `reach` m.
    pub fn nearest_free(&self, p: Point, reach: f64) -> Option<Point> {
        let steps = (reach / self.res).ceil() as i64;
        let (ci, cj) = self.cell_floor(p.x, p.y);
        let mut best: Option<(f64, Point)> = None;
        for dj in -steps..=steps {
            for di in -steps..=steps {
                let (i, j) = (ci as i64 + di, cj as i64 + dj);
                if i < 0 || j < 0 || i >= self.nx as i64 || j >= self.ny as i64 {
                    continue;
                }
                let k = j as usize * self.nx + i as usize;
                let c = self.centre(k);
                let d = c.distance(p);
                if !self.blocked[k] && d <= reach && best.is_none_or(|(bd, _)| d < bd) {
                    best = Some((d, c));
                }
            }
        }
        best.map(|(_, c)| c)
    }

    /// The cell containing a point, clamped to the grid.
    pub fn cell_floor(&self, x: f64, y: f64) -> (usize, usize) {
        let i = ((x - self.origin.x) / self.res).floor().clamp(0.0, (self.nx - 1) as f64);
        let j = ((y - self.origin.y) / self.res).floor().clamp(0.0, (self.ny - 1) as f64);
        (i as usize, j as usize)
    }

    pub fn centre(&self, k: usize) -> Point {
        let (i, j) = (k % self.nx, k / self.nx);
        Point::new(self.origin.x + (i as f64 + 0.5) * self.res, self.origin.y + (j as f64 + 0.5) * self.res)
    }

    /// Whether the segment from `a` to `b` crosses only free cells (every cell it touches).
    pub fn line_of_sight(&self, a: Point, b: Point) -> bool {
        // Amanatides–Woo traversal in cell units.
        let to_grid = |p: Point| ((p.x - self.origin.x) / self.res, (p.y - self.origin.y) / self.res);
        let ((ax, ay), (bx, by)) = (to_grid(a), to_grid(b));
        let (mut i, mut j) = (ax.floor() as i64, ay.floor() as i64);
        let (ie, je) = (bx.floor() as i64, by.floor() as i64);
        let (dx, dy) = (bx - ax, by - ay);
        let (si, sj) = (dx.signum() as i64, dy.signum() as i64);
        let next = |v: f64, s: i64| if s > 0 { v.floor() + 1.0 } else { v.floor() };
        let mut t_max_x = if dx != 0.0 { (next(ax, si) - ax) / dx } else { f64::INFINITY };
        let mut t_max_y = if dy != 0.0 { (next(ay, sj) - ay) / dy } else { f64::INFINITY };
        let t_dx = if dx != 0.0 { (1.0 / dx).abs() } else { f64::INFINITY };
        let t_dy = if dy != 0.0 { (1.0 / dy).abs() } else { f64::INFINITY };
        let limit = (ie - i).abs() + (je - j).abs() + 2;
        for _ in 0..=limit {
            if i < 0 || j < 0 || i >= self.nx as i64 || j >= self.ny as i64 {
                return false;
            }
            if self.blocked[j as usize * self.nx + i as usize] {
                return false;
            }
            if i == ie && j == je {
                return true;
            }
            // Through a corner exactly: both neighbours are touched, step both.
            if (t_max_x - t_max_y).abs() < 1e-12 {
                let (ci, cj) = (i + si, j + sj);
                for (x, y) in [(ci, j), (i, cj)] {
                    if x >= 0
                        && y >= 0
                        && x < self.nx as i64
                        && y < self.ny as i64
                        && self.blocked[y as usize * self.nx + x as usize]
                    {
                        return false;
                    }
                }
                (i, j) = (ci, cj);
                t_max_x += t_dx;
                t_max_y += t_dy;
            } else if t_max_x < t_max_y {
                i += si;
                t_max_x += t_dx;
            } else {
                j += sj;
                t_max_y += t_dy;
            }
        }
        true
    }

    /// Lazy Theta* from `start` (any point) to the first cell whose centre lies in the disc of
    /// `radius` around `target`.
    pub fn search(mut self, start: Point, target: Point, radius: f64) -> Result<Plan, PlanError> {
        let n = self.nx * self.ny;
        let (si, sj) = self.cell_floor(start.x, start.y);
        let start_cell = sj * self.nx + si;
        // The robot's start is valid (clear of obstacles by its radius); its cell's centre may
        // still be a little too close. The start itself is where the path begins.
        self.blocked[start_cell] = false;
        // Node n is the start point itself; nodes below n are cells.
        let pos = |k: usize, g: &OccupancyGrid| if k == n { start } else { g.centre(k) };
        let h = |p: Point| (p.distance(target) - radius).max(0.0);
        let mut g = vec![f64::INFINITY; n + 1];
        let mut parent = vec![usize::MAX; n + 1];
        let mut closed = vec![false; n];
        g[n] = 0.0;
        g[start_cell] = start.distance(self.centre(start_cell));
        parent[start_cell] = n;
        let mut open = BinaryHeap::new();
        open.push(Open { f: g[start_cell] + h(self.centre(start_cell)), node: start_cell });
        let in_goal = |p: Point| p.distance(target) <= radius;
        if in_goal(start) {
            return Ok(Plan { points: vec![start], length: 0.0, resolution: self.res });
        }
        while let Some(Open { node: s, .. }) = open.pop() {
            if closed[s] {
                continue;
            }
            let here = self.centre(s);
            // Lazy Theta*: the parent was assumed visible; if not, take the best closed
            // neighbour instead.
            if !self.line_of_sight(pos(parent[s], &self), here) {
                let (mut best, mut best_g) = (parent[s], f64::INFINITY);
                for t in self.neighbours(s) {
                    if closed[t] {
                        let cand = g[t] + self.centre(t).distance(here);
                        if cand < best_g {
                            (best, best_g) = (t, cand);
                        }
                    }
                }
                (parent[s], g[s]) = (best, best_g);
            }
            closed[s] = true;
            if in_goal(here) {
                return Ok(self.trace(s, &parent, n, start, target, radius));
            }
            let (p, gp) = (parent[s], g[parent[s]]);
            let from = pos(p, &self);
            for t in self.neighbours(s) {
                if closed[t] || self.blocked[t] {
                    continue;
                }
                let c = self.centre(t);
                let cand = gp + from.distance(c);
                if cand < g[t] {
                    (g[t], parent[t]) = (cand, p);
                    open.push(Open { f: cand + h(c), node: t });
                }
            }
        }
        Err(PlanError::NoPath)
    }

    fn neighbours(&self, k: usize) -> impl Iterator<Item = usize> + '_ {
        let (i, j) = ((k % self.nx) as i64, (k / self.nx) as i64);
        (-1..=1i64).flat_map(move |dj| (-1..=1i64).map(move |di| (i + di, j + dj))).filter_map(
            move |(x, y)| {
                let inside = x >= 0 && y >= 0 && x < self.nx as i64 && y < self.ny as i64 && (x, y) != (i, j);
                inside.then(|| y as usize * self.nx + x as usize)
            },
        )
    }

    /// The path back from the goal cell, its last segment cut where it enters the disc.
    fn trace(
        &self,
        goal: usize,
        parent: &[usize],
        start_node: usize,
        start: Point,
        target: Point,
        radius: f64,
    ) -> Plan {
        let mut points = vec![self.centre(goal)];
        let mut k = goal;
        while k != start_node {
            k = parent[k];
            points.push(if k == start_node { start } else { self.centre(k) });
        }
        points.reverse();
        // From the last vertex before the disc, straight for the disc's nearest point if it is in
        // sight, else to where the segment to the goal cell crosses the disc's boundary.
        if let [.., a, b] = points[..] {
            let d = a.distance(target);
            if d > radius {
                let nearest = target.lerp(a, radius / d);
                points.pop();
                points.push(if self.line_of_sight(a, nearest) {
                    nearest
                } else {
                    enter_disc(a, b, target, radius)
                });
            }
        }
        let length = crate::geometry::polyline_length(&points);
        Plan { points, length, resolution: self.res }
    }
}

/// The first point of the segment `a`→`b` (with `a` outside, `b` inside) on the circle.
fn enter_disc(a: Point, b: Point, c: Point, r: f64) -> Point {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let (fx, fy) = (a.x - c.x, a.y - c.y);
    let qa = dx * dx + dy * dy;
    let qb = 2.0 * (fx * dx + fy * dy);
    let qc = fx * fx + fy * fy - r * r;
    let disc = (qb * qb - 4.0 * qa * qc).max(0.0);
    let t = ((-qb - disc.sqrt()) / (2.0 * qa)).clamp(0.0, 1.0);
    a.lerp(b, t)
}

/// An open-list entry, ordered so the heap pops the smallest `f` first.
#[derive(PartialEq)]
struct Open {
    f: f64,
    node: usize,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> CmpOrdering {
        other.f.total_cmp(&self.f).then_with(|| other.node.cmp(&self.node))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<CmpOrdering> {
        Some(self.cmp(other))
    }
}
