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

    /// Whether `p` lies on the grid.
    pub fn contains(&self, p: Point) -> bool {
        let (fx, fy) = ((p.x - self.origin.x) / self.res, (p.y - self.origin.y) / self.res);
        fx >= 0.0 && fy >= 0.0 && fx < self.nx as f64 && fy < self.ny as f64
    }

    /// Whether cell `k` is on the grid's edge.
    fn on_edge(&self, k: usize) -> bool {
        let (i, j) = (k % self.nx, k / self.nx);
        i == 0 || j == 0 || i + 1 == self.nx || j + 1 == self.ny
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
        // Amanatides–Woo traversal in cell units. The cell's index is carried along rather than
        // recomputed (this runs once per expansion of every search: half of a plan's time).
        let Traversal { mut i, mut j, ie, je, si, sj, mut t_max_x, mut t_max_y, t_dx, t_dy, limit } =
            Traversal::new(self, a, b);
        let (nx, ny) = (self.nx as i64, self.ny as i64);
        let inside = |i: i64, j: i64| i >= 0 && j >= 0 && i < nx && j < ny;
        let mut k = j * nx + i;
        for _ in 0..=limit {
            if !inside(i, j) || self.blocked[k as usize] {
                return false;
            }
            if i == ie && j == je {
                return true;
            }
            // Through a corner exactly: both neighbours are touched, step both.
            if (t_max_x - t_max_y).abs() < 1e-12 {
                if (inside(i + si, j) && self.blocked[(k + si) as usize])
                    || (inside(i, j + sj) && self.blocked[(k + sj * nx) as usize])
                {
                    return false;
                }
                (i, j, k) = (i + si, j + sj, k + si + sj * nx);
                t_max_x += t_dx;
                t_max_y += t_dy;
            } else if t_max_x < t_max_y {
                (i, k) = (i + si, k + si);
                t_max_x += t_dx;
            } else {
                (j, k) = (j + sj, k + sj * nx);
                t_max_y += t_dy;
            }
        }
        true
    }

    /// [`OccupancyGrid::line_of_sight`] against `walls` (this grid's cells in a blocked border),
    /// the same answer for every segment: a traversal stops at the first blocked cell, so it
    /// meets the border before it could leave the grid, and no step needs the bounds test that
    /// was a sixth of the search's instructions. The corner case (rare) asks the grid itself,
    /// where outside counts as free, as the plain traversal does.
    fn line_of_sight_in(&self, walls: &Walls, a: Point, b: Point) -> bool {
        let Traversal { i, j, ie, je, si, sj, mut t_max_x, mut t_max_y, t_dx, t_dy, limit } =
            Traversal::new(self, a, b);
        let (nx, ny) = (self.nx as i64, self.ny as i64);
        let inside = |i: i64, j: i64| i >= 0 && j >= 0 && i < nx && j < ny;
        if !inside(i, j) {
            return false;
        }
        let w = walls.nxp as i64;
        let mut k = (j + 1) * w + i + 1;
        // An end off the grid is never reached (the border stops the traversal first); its
        // index could alias a cell on the grid.
        let end = if inside(ie, je) { (je + 1) * w + ie + 1 } else { -1 };
        // (An exclusive range: the inclusive one's end test cost more than a step's own work.)
        for _ in 0..limit + 1 {
            if walls.cells[k as usize] {
                return false;
            }
            if k == end {
                return true;
            }
            let d = t_max_x - t_max_y;
            // `|d| < 1e-12` is the corner case, as in the plain traversal; a step along a row
            // (the commonest) takes one comparison.
            if d <= -1e-12 {
                k += si;
                t_max_x += t_dx;
            } else if d < 1e-12 {
                let (i, j) = (k % w - 1, k / w - 1);
                if (inside(i + si, j) && self.blocked[(j * nx + i + si) as usize])
                    || (inside(i, j + sj) && self.blocked[((j + sj) * nx + i) as usize])
                {
                    return false;
                }
                k += si + sj * w;
                t_max_x += t_dx;
                t_max_y += t_dy;
            } else {
                // d ≥ 1e-12, or NaN (both infinite): a step to the next row, as in the plain traversal.
                k += sj * w;
                t_max_y += t_dy;
            }
        }
        true
    }

    /// Lazy Theta* from `start` (any point) to the first cell whose centre lies in the disc of
    /// `radius` around `target`. A target off the grid is searched for through the grid's edge:
    /// the way ends at the edge cell whose way plus the straight line from it to the disc is
    /// shortest (space beyond the grid counts as free), and the plan's length includes that
    /// line.
    pub fn search(mut self, start: Point, target: Point, radius: f64) -> Result<Plan, PlanError> {
        self.search_with(&mut SearchScratch::default(), start, target, radius, 1.0)
    }

    /// [`OccupancyGrid::search`] on this grid (left as it was), with the search's bookkeeping in
    /// `scratch`: a navigator that plans every second reuses it instead of allocating and
    /// clearing four arrays of the grid's size for each plan (most of a plan's cost when the
    /// way is short and the grid large). The heuristic is multiplied by `weight` (weighted A*):
    /// above 1 the search expands far fewer cells and may return a way longer than the shortest,
    /// by up to about that factor; 1 is Lazy Theta*'s own search, bit for bit.
    pub fn search_with(
        &mut self,
        scratch: &mut SearchScratch,
        start: Point,
        target: Point,
        radius: f64,
        weight: f64,
    ) -> Result<Plan, PlanError> {
        self.search_informed(scratch, start, target, radius, weight, None)
    }

    /// [`OccupancyGrid::search_with`] with `prior`, a lower bound of a point's distance to the
    /// disc known from elsewhere (what earlier searches to the same goal found: Adaptive A*),
    /// taken where it exceeds the straight line. Without one, or where it is 0, the search is
    /// `search_with`'s bit for bit. After a search that reached the disc on the grid,
    /// [`SearchScratch::learned`] gives what it found of the distances. (The prior is a trait
    /// object, so both callers share one copy of the search: a copy per prior split the
    /// compiler's inlining of its inner loops, 3 % more instructions in an office run.)
    pub fn search_informed(
        &mut self,
        scratch: &mut SearchScratch,
        start: Point,
        target: Point,
        radius: f64,
        weight: f64,
        prior: Option<&dyn Fn(Point) -> f64>,
    ) -> Result<Plan, PlanError> {
        let (si, sj) = self.cell_floor(start.x, start.y);
        let start_cell = sj * self.nx + si;
        // The robot's start is valid (clear of obstacles by its radius); its cell's centre may
        // still be a little too close. The start itself is where the path begins.
        let was_blocked = std::mem::replace(&mut self.blocked[start_cell], false);
        scratch.walls.fill(self);
        let plan = self.lazy_theta(scratch, start_cell, start, target, radius, weight, prior);
        self.blocked[start_cell] = was_blocked;
        plan
    }

    #[allow(clippy::too_many_arguments)]
    fn lazy_theta(
        &self,
        scratch: &mut SearchScratch,
        start_cell: usize,
        start: Point,
        target: Point,
        radius: f64,
        weight: f64,
        prior: Option<&dyn Fn(Point) -> f64>,
    ) -> Result<Plan, PlanError> {
        let n = self.nx * self.ny;
        scratch.reset(n + 1);
        let (xs, ys) = (&mut scratch.xs, &mut scratch.ys);
        xs.clear();
        xs.extend((0..self.nx).map(|x| self.origin.x + (x as f64 + 0.5) * self.res));
        ys.clear();
        ys.extend((0..self.ny).map(|y| self.origin.y + (y as f64 + 0.5) * self.res));
        // Node n is the start point itself; nodes below n are cells.
        let pos = |k: usize| if k == n { start } else { self.centre(k) };
        // (A weight of 1 multiplies exactly, and a prior not above the straight line leaves it
        // as it is: the plain keys to the last bit.)
        let h = |p: Point| {
            let line = (p.distance(target) - radius).max(0.0);
            match prior.map(|f| f(p)) {
                Some(known) if known > line => weight * known,
                _ => weight * line,
            }
        };
        let s = scratch;
        s.set(n, 0.0, usize::MAX);
        s.set(start_cell, start.distance(self.centre(start_cell)), n);
        s.open.push(Open::new(s.g(start_cell) + h(self.centre(start_cell)), start_cell));
        let in_goal = |p: Point| p.distance(target) <= radius;
        if in_goal(start) {
            return Ok(Plan { points: vec![start], length: 0.0, resolution: self.res });
        }
        // Off the grid: an edge cell ends the search, its key (g + the straight line on, which
        // `h` is) being the whole way's. Never the start's own cell: the way would be empty.
        let beyond = !self.contains(target);
        let at_goal = |c: usize, here: Point| {
            if beyond { c != start_cell && self.on_edge(c) } else { in_goal(here) }
        };
        while let Some(c) = s.open.pop().map(Open::node) {
            if s.closed(c) {
                continue;
            }
            let here = self.centre(c);
            let around = self.neighbours(&s.xs, &s.ys, c);
            // Lazy Theta*: the parent was assumed visible; if not, take the best closed
            // neighbour instead.
            if !self.line_of_sight_in(&s.walls, pos(s.parent(c)), here) {
                let (mut best, mut best_g) = (s.parent(c), f64::INFINITY);
                for &(t, centre) in around.iter().flatten() {
                    if s.closed(t) {
                        let cand = s.g(t) + centre.distance(here);
                        if cand < best_g {
                            (best, best_g) = (t, cand);
                        }
                    }
                }
                s.set(c, best_g, best);
            }
            s.close(c);
            s.expanded += 1;
            if at_goal(c, here) {
                s.goal = (!beyond).then(|| s.g(c));
                return Ok(self.trace(c, |k| s.parent(k), n, start, target, radius, beyond));
            }
            let p = s.parent(c);
            let (gp, from) = (s.g(p), pos(p));
            for &(t, centre) in around.iter().flatten() {
                // A cell whose parent is already `p` has exactly the cost this would give it
                // (a parent's cost is final once it has children): no distance to compute.
                if s.closed(t) || self.blocked[t] || s.parent(t) == p {
                    continue;
                }
                let cand = gp + from.distance(centre);
                if cand < s.g(t) {
                    // A cell's heuristic is the same at each of its (up to eight) relaxations.
                    let ht = if s.fresh(t) { s.h[t] } else { h(centre) };
                    s.set(t, cand, p);
                    s.h[t] = ht;
                    s.open.push(Open::new(cand + ht, t));
                }
            }
        }
        Err(PlanError::NoPath)
    }

    /// The eight cells round cell `k` with their centres, row by row from below (`None` off the
    /// grid); the centres from `xs` and `ys`, the columns' and rows' centre coordinates as
    /// [`OccupancyGrid::centre`] computes them (the same values, computed once a search).
    fn neighbours(&self, xs: &[f64], ys: &[f64], k: usize) -> [Option<(usize, Point)>; 8] {
        let (i, j) = ((k % self.nx) as i64, (k / self.nx) as i64);
        let mut out = [None; 8];
        let mut n = 0;
        for dj in -1..=1i64 {
            for di in -1..=1i64 {
                if (di, dj) == (0, 0) {
                    continue;
                }
                let (x, y) = (i + di, j + dj);
                if x >= 0 && y >= 0 && x < self.nx as i64 && y < self.ny as i64 {
                    let (x, y) = (x as usize, y as usize);
                    out[n] = Some((y * self.nx + x, Point::new(xs[x], ys[y])));
                }
                n += 1;
            }
        }
        out
    }

    /// The path back from the goal cell, its last segment cut where it enters the disc (or, for
    /// a target off the grid, ending at the edge cell, the straight line on counted in the
    /// length).
    #[allow(clippy::too_many_arguments)]
    fn trace(
        &self,
        goal: usize,
        parent: impl Fn(usize) -> usize,
        start_node: usize,
        start: Point,
        target: Point,
        radius: f64,
        beyond: bool,
    ) -> Plan {
        let mut points = vec![self.centre(goal)];
        let mut k = goal;
        while k != start_node {
            k = parent(k);
            points.push(if k == start_node { start } else { self.centre(k) });
        }
        points.reverse();
        if beyond {
            let on = (points[points.len() - 1].distance(target) - radius).max(0.0);
            let length = crate::geometry::polyline_length(&points) + on;
            return Plan { points, length, resolution: self.res };
        }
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

/// The start of an Amanatides–Woo traversal of the segment `a`→`b` in cell units: the first
/// and last cells, the step directions, the parameters along the segment of the next column and
/// row boundaries and between them, and a bound on the steps.
struct Traversal {
    i: i64,
    j: i64,
    ie: i64,
    je: i64,
    si: i64,
    sj: i64,
    t_max_x: f64,
    t_max_y: f64,
    t_dx: f64,
    t_dy: f64,
    limit: i64,
}

impl Traversal {
    fn new(grid: &OccupancyGrid, a: Point, b: Point) -> Self {
        let to_grid = |p: Point| ((p.x - grid.origin.x) / grid.res, (p.y - grid.origin.y) / grid.res);
        let ((ax, ay), (bx, by)) = (to_grid(a), to_grid(b));
        let (fx, fy) = (ax.floor(), ay.floor());
        let (i, j) = (fx as i64, fy as i64);
        let (ie, je) = (bx.floor() as i64, by.floor() as i64);
        let (dx, dy) = (bx - ax, by - ay);
        let (si, sj) = (dx.signum() as i64, dy.signum() as i64);
        let next = |floor: f64, s: i64| if s > 0 { floor + 1.0 } else { floor };
        Traversal {
            i,
            j,
            ie,
            je,
            si,
            sj,
            t_max_x: if dx != 0.0 { (next(fx, si) - ax) / dx } else { f64::INFINITY },
            t_max_y: if dy != 0.0 { (next(fy, sj) - ay) / dy } else { f64::INFINITY },
            t_dx: if dx != 0.0 { (1.0 / dx).abs() } else { f64::INFINITY },
            t_dy: if dy != 0.0 { (1.0 / dy).abs() } else { f64::INFINITY },
            limit: (ie - i).abs() + (je - j).abs() + 2,
        }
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

/// The bookkeeping of a search, kept between searches: a node's cost, parent and closed flag hold
/// only when its stamp is the current search's, so a new search starts in O(1), not O(cells).
#[derive(Clone, Debug, Default)]
pub(crate) struct SearchScratch {
    g: Vec<f64>,
    /// The heuristic of each cell this search has set (valid while `g` is).
    h: Vec<f64>,
    parent: Vec<usize>,
    /// The search that last set the node's cost (closed: the negated search).
    stamp: Vec<i64>,
    search: i64,
    /// Cells the latest search expanded, in the order it closed them.
    closed_cells: Vec<usize>,
    /// The cost of the latest search's goal cell, when it reached the disc on the grid.
    goal: Option<f64>,
    /// Cells the latest search expanded.
    expanded: usize,
    open: BinaryHeap<Open>,
    /// The searched grid in its blocked border, for the line-of-sight tests.
    walls: Walls,
    /// The searched grid's column and row centre coordinates.
    xs: Vec<f64>,
    ys: Vec<f64>,
}

/// A grid's cells with a border of blocked cells round them ([`OccupancyGrid::line_of_sight_in`]).
#[derive(Clone, Debug, Default)]
struct Walls {
    /// Cells per row, border included.
    nxp: usize,
    cells: Vec<bool>,
}

impl Walls {
    fn fill(&mut self, grid: &OccupancyGrid) {
        let (nxp, nyp) = (grid.nx + 2, grid.ny + 2);
        self.nxp = nxp;
        // Every cell is written below: no need to clear the buffer first.
        self.cells.resize(nxp * nyp, true);
        self.cells[..nxp].fill(true);
        self.cells[(nyp - 1) * nxp..].fill(true);
        for (j, row) in grid.blocked.chunks(grid.nx).enumerate() {
            let at = (j + 1) * nxp;
            self.cells[at] = true;
            self.cells[at + 1..at + 1 + grid.nx].copy_from_slice(row);
            self.cells[at + 1 + grid.nx] = true;
        }
    }
}

impl SearchScratch {
    fn reset(&mut self, nodes: usize) {
        if self.stamp.len() < nodes {
            self.g.resize(nodes, f64::INFINITY);
            self.h.resize(nodes, 0.0);
            self.parent.resize(nodes, usize::MAX);
            self.stamp.resize(nodes, 0);
        }
        self.search += 1;
        self.expanded = 0;
        self.open.clear();
        self.closed_cells.clear();
        self.goal = None;
    }
    /// What the latest search found of its cells' distances to the disc, if it reached the disc
    /// on the grid: each expanded cell with the way's cost less the cell's own from the start.
    /// A lower bound of the cell's distance wherever the way found is the shortest and the
    /// cell's cost is its shortest (A*'s: both hold for an exact search, up to the any-angle
    /// costs' few per cent): a later search to the same disc, from anywhere, on a grid whose
    /// obstacles only grew, may take it as its `prior`.
    pub(crate) fn learned(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        let goal = self.goal;
        goal.into_iter().flat_map(move |f| self.closed_cells.iter().map(move |&k| (k, f - self.g[k])))
    }
    /// How many cells the latest search expanded.
    pub(crate) fn expanded(&self) -> usize {
        self.expanded
    }
    fn fresh(&self, k: usize) -> bool {
        self.stamp[k] == self.search || self.stamp[k] == -self.search
    }
    fn g(&self, k: usize) -> f64 {
        if self.fresh(k) { self.g[k] } else { f64::INFINITY }
    }
    fn parent(&self, k: usize) -> usize {
        if self.fresh(k) { self.parent[k] } else { usize::MAX }
    }
    fn closed(&self, k: usize) -> bool {
        self.stamp[k] == -self.search
    }
    fn set(&mut self, k: usize, g: f64, parent: usize) {
        (self.g[k], self.parent[k]) = (g, parent);
        if !self.fresh(k) {
            self.stamp[k] = self.search;
        }
    }
    /// Closes a node of this search (every node closed was set first: it came off the open list).
    fn close(&mut self, k: usize) {
        self.stamp[k] = -self.search;
        self.closed_cells.push(k);
    }
}

/// An open-list entry: its `f` and node packed in one integer whose order is theirs (`f` as
/// `f64::total_cmp` orders it, then the node), reversed so the heap pops the smallest `f`
/// first. One integer comparison instead of a float's total order and a tie-break: a pop was
/// an eighth of a search's instructions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Open(u128);

impl Open {
    fn new(f: f64, node: usize) -> Self {
        // `total_cmp`'s own mapping of a float to an integer of the same order, then unsigned.
        let bits = f.to_bits() as i64;
        let ordered = (bits ^ (((bits >> 63) as u64) >> 1) as i64) as u64 ^ (1 << 63);
        Open(((ordered as u128) << 64) | node as u128)
    }
    fn node(self) -> usize {
        self.0 as u64 as usize
    }
}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> CmpOrdering {
        other.0.cmp(&self.0)
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<CmpOrdering> {
        Some(self.cmp(other))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A grid with a wall across the middle and a gap at one end.
    fn walled(gap_at_top: bool) -> OccupancyGrid {
        let mut g = OccupancyGrid::new(Point::new(0.0, 0.0), 0.1, 40, 30);
        for j in 0..30 {
            let gap = if gap_at_top { j >= 26 } else { j < 4 };
            if !gap {
                g.blocked[j * 40 + 20] = true;
            }
        }
        g
    }

    /// The traversal's steps as first written, the cell index recomputed at each: the reference.
    fn line_of_sight_reference(g: &OccupancyGrid, a: Point, b: Point) -> bool {
        let Traversal { mut i, mut j, ie, je, si, sj, mut t_max_x, mut t_max_y, t_dx, t_dy, limit } =
            Traversal::new(g, a, b);
        for _ in 0..=limit {
            if i < 0 || j < 0 || i >= g.nx as i64 || j >= g.ny as i64 {
                return false;
            }
            if g.blocked[j as usize * g.nx + i as usize] {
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
                        && x < g.nx as i64
                        && y < g.ny as i64
                        && g.blocked[y as usize * g.nx + x as usize]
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

    #[test]
    fn the_line_of_sight_is_the_reference_traversal_bit_for_bit() {
        // Random grids and segments, ends on and off the grid, on cell corners and edges, and
        // along rows, columns and diagonals (the corner case).
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let (mut seen, mut clear) = (0, 0);
        for _ in 0..200 {
            let mut g = OccupancyGrid::new(Point::new(-1.3, 0.7), 0.05, 60, 45);
            let fill = rng.random_range(0.0..0.3);
            g.blocked.iter_mut().for_each(|b| *b = rng.random_bool(fill));
            let mut walls = Walls::default();
            walls.fill(&g);
            let point = |rng: &mut rand_chacha::ChaCha8Rng| match rng.random_range(0..4) {
                0 => Point::new(rng.random_range(-1.6..1.9), rng.random_range(0.4..3.3)),
                1 => Point::new(
                    -1.3 + 0.05 * rng.random_range(0..60) as f64,
                    0.7 + 0.05 * rng.random_range(0..45) as f64,
                ),
                _ => g.centre(rng.random_range(0..60 * 45)),
            };
            for _ in 0..200 {
                let a = point(&mut rng);
                let b = match rng.random_range(0..4) {
                    0 => Point::new(a.x + 0.05 * rng.random_range(-20..20) as f64, a.y),
                    1 => Point::new(a.x, a.y + 0.05 * rng.random_range(-20..20) as f64),
                    2 => {
                        let d = 0.05 * rng.random_range(-20..20) as f64;
                        Point::new(a.x + d, a.y + d)
                    }
                    _ => point(&mut rng),
                };
                let los = g.line_of_sight(a, b);
                assert_eq!(los, line_of_sight_reference(&g, a, b), "{a:?} -> {b:?}");
                assert_eq!(g.line_of_sight_in(&walls, a, b), los, "in its walls: {a:?} -> {b:?}");
                seen += 1;
                clear += los as usize;
            }
        }
        assert!(clear > seen / 10 && clear < seen * 9 / 10, "{clear} of {seen} clear");
    }

    #[test]
    fn the_open_list_orders_as_the_float_order_then_the_node() {
        let fs = [0.0, -0.0, 1e-310, 0.5, 0.5000000000000001, 3.0, 1e300, f64::INFINITY, -2.0];
        let entries: Vec<(f64, usize)> =
            fs.iter().flat_map(|&f| [(f, 0usize), (f, 7), (f, usize::MAX >> 1)]).collect();
        for &(f, n) in &entries {
            for &(g, m) in &entries {
                // The heap's order: the smaller key is the greater entry.
                let expected = g.total_cmp(&f).then_with(|| m.cmp(&n));
                assert_eq!(Open::new(f, n).cmp(&Open::new(g, m)), expected, "{f} {n} against {g} {m}");
            }
        }
        assert_eq!(Open::new(2.5, 1234).node(), 1234);
    }

    #[test]
    fn walls_refilled_for_a_smaller_grid_are_those_of_a_fresh_fill() {
        let (mut big, mut small) = (walled(true), OccupancyGrid::new(Point::new(0.0, 0.0), 0.1, 7, 5));
        big.blocked[0] = true;
        small.blocked[3 * 7 + 2] = true;
        let mut reused = Walls::default();
        reused.fill(&big);
        reused.fill(&small);
        let mut fresh = Walls::default();
        fresh.fill(&small);
        assert_eq!((reused.nxp, &reused.cells), (fresh.nxp, &fresh.cells));
        let free: Vec<usize> = (0..fresh.cells.len()).filter(|&k| !fresh.cells[k]).collect();
        assert_eq!(free.len(), 7 * 5 - 1, "the grid's free cells inside a blocked border");
        assert!(fresh.cells[(3 + 1) * 9 + 2 + 1], "the grid's blocked cell, one row and column in");
    }

    #[test]
    fn a_reused_scratch_finds_the_plans_of_fresh_searches_and_leaves_the_grid_as_it_was() {
        let (a, b) = (Point::new(0.5, 1.5), Point::new(3.5, 1.5));
        let mut scratch = SearchScratch::default();
        for gap_at_top in [true, false, true] {
            let fresh = walled(gap_at_top).search(a, b, 0.2).unwrap();
            let mut grid = walled(gap_at_top);
            // The start's cell blocked: the search frees it for itself, and only for itself.
            let start_cell = 15 * 40 + 5;
            grid.blocked[start_cell] = true;
            let reused = grid.search_with(&mut scratch, a, b, 0.2, 1.0).unwrap();
            assert_eq!(reused, fresh);
            assert!(grid.blocked[start_cell]);
            // Round the wall's end: up for the gap at the top, down for the one at the bottom.
            let turn = reused.points[1];
            assert!(if gap_at_top { turn.y > 2.5 } else { turn.y < 0.5 }, "{turn:?}");
        }
        let mut closed = walled(true);
        (26..30).for_each(|j| closed.blocked[j * 40 + 20] = true);
        assert_eq!(closed.search_with(&mut scratch, a, b, 0.2, 1.0), Err(PlanError::NoPath));
    }

    #[test]
    fn a_target_off_the_grid_is_searched_for_through_the_grid_edge() {
        // The wall with its gap at the top; the target 20 m beyond the grid's right edge (x = 4),
        // level with the start. The way leaves through the gap and ends on the edge cell whose
        // way plus the straight line on is shortest.
        let (a, far) = (Point::new(0.5, 1.5), Point::new(24.0, 1.5));
        let plan = walled(true).search(a, far, 0.2).unwrap();
        let end = *plan.points.last().unwrap();
        assert!(end.x > 3.9, "ends on the right edge: {end:?}");
        assert!(plan.points.iter().any(|p| p.y > 2.5), "through the gap: {:?}", plan.points);
        let on = end.distance(far) - 0.2;
        assert!((plan.length - (crate::geometry::polyline_length(&plan.points) + on)).abs() < 1e-12);
        // The way back down to the target's level after the gap is left to the straight line:
        // it ends above the middle, where going on costs no more than turning down inside.
        assert!(end.y > 1.5, "{end:?}");
        // Walled in on the grid (a ring of cells round the start): no way to the edge either.
        let mut closed = walled(true);
        for k in 0..=10 {
            for (i, j) in [(k, 10), (k, 20), (0, k + 10), (10, k + 10)] {
                closed.blocked[j * 40 + i] = true;
            }
        }
        assert_eq!(closed.search(a, far, 0.2), Err(PlanError::NoPath));
        // A target on the grid is still reached inside it.
        let inside = walled(true).search(a, Point::new(3.5, 1.5), 0.2).unwrap();
        assert!(inside.points.last().unwrap().distance(Point::new(3.5, 1.5)) <= 0.2 + 1e-9);
    }

    #[test]
    fn a_weighted_heuristic_expands_fewer_cells_for_a_way_within_its_weight() {
        // A 10 × 8 m grid of 5 cm cells with scattered blocks (a fixed LCG) and a wall across
        // the straight line: as the route meets a wall the sonars found on its way; then the same
        // with the wall run across the whole grid but for a door at its far end.
        let field = |door_only: bool| {
            let mut g = OccupancyGrid::new(Point::new(0.0, 0.0), 0.05, 200, 160);
            for j in 0..160 {
                let wall = if door_only { !(140..150).contains(&j) } else { (10..90).contains(&j) };
                if wall {
                    g.blocked[j * 200 + 100] = true;
                }
            }
            let mut x = 12345u64;
            for _ in 0..400 {
                x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                let (i, j) = ((x >> 33) as usize % 198 + 1, (x >> 13) as usize % 158 + 1);
                if i.abs_diff(100) > 3 && !(i < 30 && j.abs_diff(40) < 5) {
                    g.blocked[j * 200 + i] = true;
                }
            }
            g
        };
        let (a, b) = (Point::new(0.5, 2.0), Point::new(9.5, 2.0));
        let mut scratch = SearchScratch::default();
        for door_only in [false, true] {
            let mut g = field(door_only);
            let plain = g.search_with(&mut scratch, a, b, 0.1, 1.0).unwrap();
            let plain_expanded = scratch.expanded();
            // Weight 1 is the unweighted search, bit for bit.
            assert_eq!(plain, g.clone().search(a, b, 0.1).unwrap());
            for w in [1.2, 1.5] {
                let weighted = g.search_with(&mut scratch, a, b, 0.1, w).unwrap();
                assert!(weighted.length <= w * plain.length, "{} against {}", weighted.length, plain.length);
                // Round the wall, or through the door, on free cells only.
                let round = |p: &Point| if door_only { p.y > 7.0 } else { p.y < 0.55 || p.y > 4.45 };
                assert!(weighted.points.iter().any(round), "{:?}", weighted.points);
                assert!(weighted.points.iter().all(|&p| !g.blocked_at(p)), "{:?}", weighted.points);
                // Fewer cells expanded: less than half where a wall is met on the way; where the
                // only door is far off the line, the room before it is searched either way.
                let bound = if door_only { plain_expanded } else { plain_expanded / 2 };
                assert!(
                    scratch.expanded() < bound,
                    "weight {w}: {} cells against {plain_expanded}",
                    scratch.expanded()
                );
            }
        }
    }

    #[test]
    fn distances_learned_by_a_search_send_the_next_one_from_nearby_straight_to_the_door() {
        // A room whose only door is behind the robot: 6 × 4 m of 5 cm cells, walled on its four
        // sides, the target beyond the right wall, the door in the left wall's upper end.
        let mut g = OccupancyGrid::new(Point::new(0.0, 0.0), 0.05, 200, 100);
        for j in 5..=95 {
            g.blocked[j * 200 + 150] = true;
            if !(80..90).contains(&j) {
                g.blocked[j * 200 + 30] = true;
            }
        }
        for i in 30..=150 {
            g.blocked[5 * 200 + i] = true;
            g.blocked[95 * 200 + i] = true;
        }
        let (a, b) = (Point::new(6.0, 2.5), Point::new(8.5, 2.5));
        let mut scratch = SearchScratch::default();
        let first = g.search_with(&mut scratch, a, b, 0.1, 1.0).unwrap();
        let first_expanded = scratch.expanded();
        let learned: Vec<(Point, f64)> = scratch.learned().map(|(k, d)| (g.centre(k), d)).collect();
        assert_eq!(learned.len(), first_expanded);
        // Each learned distance is about the straight line's or more (a cell is expanded when
        // its way plus the straight line on is no longer than the way found), and at most the
        // way's.
        for &(p, d) in &learned {
            assert!(d >= (p.distance(b) - 0.1).max(0.0) - 0.05, "{p:?}: {d}");
            assert!(d <= first.length + 1e-9);
        }
        // No prior: the plain search, bit for bit.
        assert_eq!(g.search_informed(&mut scratch, a, b, 0.1, 1.0, Some(&|_| 0.0)).unwrap(), first);
        // From 0.3 m further along, with what the first search learned: the same way round
        // through the door, expanding about 60 % of the cells. Not fewer: the learned values
        // are exact from the first start, so every cell the start moved towards ties with the
        // way found (Adaptive A* with a moving start; a tie-break on the larger cost would cut
        // them, and would change the plain search's plans).
        let nearest = |p: Point| {
            learned.iter().filter(|(q, _)| q.distance(p) < 0.026).map(|&(_, d)| d).fold(0.0, f64::max)
        };
        let a2 = Point::new(5.7, 2.6);
        let plain = g.search_with(&mut scratch, a2, b, 0.1, 1.0).unwrap();
        let plain_expanded = scratch.expanded();
        let informed = g.search_informed(&mut scratch, a2, b, 0.1, 1.0, Some(&nearest)).unwrap();
        assert!(
            informed.points.iter().any(|p| p.y > 4.0 && p.x < 1.6),
            "through the door: {:?}",
            informed.points
        );
        assert!(
            (informed.length - plain.length).abs() < 0.02 * plain.length,
            "{} against {}",
            informed.length,
            plain.length
        );
        assert!(
            scratch.expanded() * 3 < plain_expanded * 2,
            "{} cells against {plain_expanded}",
            scratch.expanded()
        );
        // A search through the grid's edge learns nothing (its goal is another each time).
        g.search_with(&mut scratch, a, Point::new(30.0, 2.5), 0.1, 1.0).unwrap();
        assert_eq!(scratch.learned().count(), 0);
    }
}
