//! A short-term map of sonar echoes in the odometry frame: what the robot has sensed, kept by
//! dead reckoning.
//!
//! A sonar reads the distance to the nearest obstacle point anywhere in its 25° cone. So every
//! cell of the cone nearer than the reading is free (evidence against an obstacle), and the
//! obstacle lies somewhere on the arc at the reading (evidence for one). The arc's middle part
//! ([`EchoMapConfig::arc_share`] of the cone) is marked: where exactly on the arc the echo came
//! from is not known, and marking the whole arc would close every gap narrower than the cone
//! at that range. Evidence is a score per cell, clamped, and forgotten after
//! [`EchoMapConfig::forget_after`] s without new evidence (movers move on; dead reckoning
//! drifts). Unknown cells count as free.

use super::dead_reckoning::OdomPose;
use crate::geometry::{Point, wrap_angle};
use crate::planner::OccupancyGrid;
use crate::robot::Odometry;
use crate::robot::sonar::{self, CONE_DEG, COUNT, MAX_RANGE, MIN_RANGE};

/// How the map keeps evidence.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EchoMapConfig {
    /// Cell size, m.
    pub cell: f64,
    /// The map covers a square of twice this around the start, m.
    pub half_extent: f64,
    /// Share of the cone's width, about its axis, marked as the echo.
    pub arc_share: f64,
    /// Evidence added by an echo, and removed by a pass of the cone through a cell.
    pub hit: f32,
    /// Evidence removed when a cone's reading shows a cell free.
    pub miss: f32,
    /// Evidence is clamped to ±this.
    pub clamp: f32,
    /// A cell is an obstacle when its evidence is above this.
    pub occupied_above: f32,
    /// Evidence older than this is forgotten, s.
    pub forget_after: f64,
    /// Free space is carved only this far, m (farther readings are the least precise).
    pub carve_range: f64,
    /// Where the sonars may not hear walls met at a glancing angle (their datasheet's specular
    /// misses), keep a settled wall cell against readings that meet its wall too obliquely to
    /// have heard it, and let one read through squarely go ([`EchoMap::walls_may_go_unheard`]).
    /// On by default; `false` lets every settled cell take a share of each free reading
    /// (measured both ways in docs/noise.md). Exact sensors' maps are the same either way.
    pub keep_glancing_walls: bool,
}

impl Default for EchoMapConfig {
    fn default() -> Self {
        EchoMapConfig {
            cell: 0.05,
            half_extent: 30.0,
            arc_share: 0.5,
            hit: 1.0,
            miss: 0.5,
            clamp: 4.0,
            occupied_above: 0.5,
            forget_after: 300.0,
            carve_range: MAX_RANGE,
            keep_glancing_walls: true,
        }
    }
}

/// The map.
#[derive(Clone, Debug)]
pub struct EchoMap {
    config: EchoMapConfig,
    origin: Point,
    n: usize,
    evidence: Vec<f32>,
    /// When each cell last got evidence, s.
    stamp: Vec<f32>,
    /// When each cell was last shown free, s.
    freed: Vec<f32>,
    /// When each cell last came to hold more evidence of echoes than against (the echo that
    /// took it above 0), s; infinite if it never echoed.
    heard_since: Vec<f32>,
    /// Cells that ever held an echo (the only ones that can be occupied), for planning.
    touched: Vec<usize>,
    /// Whether each cell is in `touched`.
    listed: Vec<bool>,
    now: f64,
    /// Share of `miss` a free reading takes from a cell holding at least `SETTLED` evidence (with
    /// glancing walls kept: whose wall's direction is unknown); 1 unless the sonars may not hear
    /// walls (see [`EchoMap::walls_may_go_unheard`]).
    settled_miss_share: f32,
    /// The cosine of the incidence (from a wall's normal) beyond which a reading may not hear
    /// the wall; `None` unless the sonars may not hear walls and the map keeps glancing walls.
    unheard_beyond_cos: Option<f64>,
    /// Cells that echoed a ray no flat wall along their line returns (met beyond
    /// [`NOT_FLAT_BEYOND_DEG`] from its normal): a cylinder's echoes, which glancing readings may
    /// carve (a mover's arcs, met squarely, are not flagged). Allocated only where glancing walls
    /// are kept.
    not_flat: Vec<bool>,
    /// A sweep's evidence while glancing walls are kept, held back to the sweep's end, so that
    /// every cell's wall is read from the map as it was before the sweep.
    pending: Vec<(usize, f32)>,
}

/// Evidence of a few echoes (each adds `hit`, 1 by default): a cell heard this often is taken
/// for a wall.
pub const SETTLED: f32 = 2.0;

/// A cell that echoed a ray meeting its line more than this from the line's normal holds no flat
/// wall (degrees): the sonars' datasheet hears a flat wall only within 40° of its normal, and
/// half a cone (12.5°) may lie between the ray to a cell and the ray that echoed; the rest is a
/// margin for a line read from 7 × 7 cells.
const NOT_FLAT_BEYOND_DEG: f64 = 70.0;

/// A turn that moves a cone's edge sideways slower than this (m/s, at the reading) is the
/// wheels' jitter on a standing robot, not a turn: [`EchoMap::moved_in`] asks no cell outside
/// its leading edge. complex_static's slow turn onto a wall swept its edge at 2.4 cm/s.
pub const TURN_SWEEP_FLOOR: f64 = 0.01;

impl EchoMap {
    /// An empty map around the odometry frame's origin.
    pub fn new(config: EchoMapConfig) -> Self {
        let n = (2.0 * config.half_extent / config.cell).ceil().max(1.0) as usize;
        let h = config.half_extent;
        EchoMap {
            config,
            origin: Point::new(-h, -h),
            n,
            evidence: vec![0.0; n * n],
            stamp: vec![f32::NEG_INFINITY; n * n],
            freed: vec![f32::NEG_INFINITY; n * n],
            heard_since: vec![f32::INFINITY; n * n],
            touched: Vec::new(),
            listed: vec![false; n * n],
            now: 0.0,
            settled_miss_share: 1.0,
            unheard_beyond_cos: None,
            not_flat: Vec::new(),
            pending: Vec::new(),
        }
    }

    /// Tells the map that its sonars do not hear flat surfaces met beyond `incidence_deg` from
    /// their normal (their datasheet's specular misses): a cone then reads past a wall it
    /// crosses, and its free evidence erased the walls of maze corridors the robot drove along
    /// (with the typical noise profile, 84 % of a quarter of the maze suite against 100 % without
    /// specular misses). Cells holding at least [`SETTLED`] evidence then lose only `share` of
    /// the free evidence a reading gives. (Tried: only cells settled for 5 s, to let a passing
    /// mover's echoes go as fast as before; on the whole suites with the typical profile the
    /// mazes and the paper's worlds lost more than the mover fields gained.)
    ///
    /// With [`EchoMapConfig::keep_glancing_walls`], a settled cell on a wall whose direction its
    /// neighbours show (the principal axis of the obstacle cells among the 7 × 7 around it)
    /// instead loses nothing to a reading whose ray meets that wall more than `incidence_deg`
    /// less half a cone from its normal, and the whole of it to a reading meeting it more
    /// squarely, which the wall would have echoed; `share` where the direction is unknown (a
    /// lone cell, a corner) and where the cell once echoed a ray no flat wall along its line
    /// returns (met more than 70° from the normal: a cylinder, which echoes at any angle). The
    /// margin is a heuristic that errs on keeping walls: a flat wall goes unheard for certain
    /// only where every ray of the cone meets it beyond `incidence_deg` (the cell's ray beyond
    /// `incidence_deg` and a whole cone), so some of the readings it leaves out could have
    /// heard the wall. Every cell's line is read from the map as it was before the sweep, the
    /// sweep's evidence taken in at its end.
    pub fn walls_may_go_unheard(&mut self, share: f32, incidence_deg: f64) {
        self.settled_miss_share = share.clamp(0.0, 1.0);
        self.unheard_beyond_cos = self.config.keep_glancing_walls.then(|| {
            let beyond = (incidence_deg - CONE_DEG / 2.0).clamp(0.0, 90.0);
            beyond.to_radians().cos()
        });
        if self.unheard_beyond_cos.is_some() && self.not_flat.is_empty() {
            self.not_flat = vec![false; self.n * self.n];
        }
    }

    /// The share of a free reading's evidence cell `k` loses, the reading's ray from its sonar
    /// to the cell along `ray`.
    fn miss_share(&self, k: usize, ray: Point) -> f32 {
        // Exact sensors' maps (share 1) skip the look-up: this runs for every cell a cone carves.
        if self.settled_miss_share >= 1.0 || self.current(k) < SETTLED {
            return 1.0;
        }
        let Some(unheard_beyond) = self.unheard_beyond_cos else { return self.settled_miss_share };
        if self.not_flat[k] {
            return self.settled_miss_share;
        }
        match self.wall_normal(k) {
            Some(n) if cos_from_normal(ray, n) < unheard_beyond => 0.0,
            Some(_) => 1.0,
            None => self.settled_miss_share,
        }
    }

    /// Flags cell `k`, echoing along `ray`, as no flat wall if the ray meets its line beyond
    /// [`NOT_FLAT_BEYOND_DEG`] from the normal.
    fn note_echo(&mut self, k: usize, ray: Point) {
        if let Some(n) = self.wall_normal(k)
            && cos_from_normal(ray, n) < NOT_FLAT_BEYOND_DEG.to_radians().cos()
        {
            self.not_flat[k] = true;
        }
    }

    /// The unit normal of the wall cell `k` lies on: across the principal axis of the obstacle
    /// cells among the 7 × 7 around it (the cell itself included), if there are at least 3 and
    /// they lie along a line (their variance across the axis under a quarter of that along it).
    fn wall_normal(&self, k: usize) -> Option<Point> {
        const REACH: i64 = 3;
        let n = self.n as i64;
        let (ci, cj) = ((k % self.n) as i64, (k / self.n) as i64);
        let (mut m, mut sx, mut sy, mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for j in (cj - REACH).max(0)..=(cj + REACH).min(n - 1) {
            for i in (ci - REACH).max(0)..=(ci + REACH).min(n - 1) {
                if self.current((j * n + i) as usize) > self.config.occupied_above {
                    let (x, y) = ((i - ci) as f64, (j - cj) as f64);
                    m += 1.0;
                    (sx, sy) = (sx + x, sy + y);
                    (sxx, syy, sxy) = (sxx + x * x, syy + y * y, sxy + x * y);
                }
            }
        }
        if m < 3.0 {
            return None;
        }
        let (vx, vy) = (sxx / m - (sx / m).powi(2), syy / m - (sy / m).powi(2));
        let cxy = sxy / m - sx * sy / (m * m);
        // The covariance's eigenvalues: along the axis and across it.
        let (mid, half) = (0.5 * (vx + vy), (0.25 * (vx - vy).powi(2) + cxy * cxy).sqrt());
        let (along, across) = (mid + half, mid - half);
        if along <= 0.0 || across > 0.25 * along {
            return None;
        }
        let axis = 0.5 * (2.0 * cxy).atan2(vx - vy);
        Some(Point::from_angle(axis + std::f64::consts::FRAC_PI_2))
    }

    /// The settings.
    pub fn config(&self) -> &EchoMapConfig {
        &self.config
    }

    /// The map's lattice: its lower-left corner, cell size and cells a side.
    pub(crate) fn lattice(&self) -> (Point, f64, usize) {
        (self.origin, self.config.cell, self.n)
    }

    fn index(&self, p: Point) -> Option<usize> {
        Some(self.row(p.y)? + self.column(p.x)?)
    }

    /// The column of the cells holding `x`, if on the map. No floor needed: a coordinate is at
    /// least 0 exactly when its floor is, and from there the cast's truncation is the floor.
    fn column(&self, x: f64) -> Option<usize> {
        let i = (x - self.origin.x) / self.config.cell;
        (i >= 0.0 && (i as usize) < self.n).then_some(i as usize)
    }

    /// The index of the first cell of the row holding `y`, if on the map (the sweep takes it
    /// once per row).
    fn row(&self, y: f64) -> Option<usize> {
        let j = (y - self.origin.y) / self.config.cell;
        (j >= 0.0 && (j as usize) < self.n).then(|| j as usize * self.n)
    }

    fn centre(&self, k: usize) -> Point {
        let c = self.config.cell;
        Point::new(
            self.origin.x + ((k % self.n) as f64 + 0.5) * c,
            self.origin.y + ((k / self.n) as f64 + 0.5) * c,
        )
    }

    /// Whether cell `k` holds no evidence: none ever, or none for `forget_after`.
    fn forgotten(&self, k: usize) -> bool {
        self.now - self.stamp[k] as f64 > self.config.forget_after
    }

    fn current(&self, k: usize) -> f32 {
        if self.forgotten(k) { 0.0 } else { self.evidence[k] }
    }

    fn add(&mut self, k: usize, delta: f32) {
        let c = self.config.clamp;
        let before = self.current(k);
        let e = (before + delta).clamp(-c, c);
        if delta > 0.0 && before <= 0.0 {
            self.heard_since[k] = self.now as f32;
        }
        // Listed at its first echo, whatever evidence came before (a cell first shown free and
        // later echoing must still reach the planner).
        if delta > 0.0 && !self.listed[k] {
            self.listed[k] = true;
            self.touched.push(k);
        }
        self.evidence[k] = e;
        self.stamp[k] = self.now as f32;
        if delta < 0.0 {
            self.freed[k] = self.now as f32;
        }
    }

    /// Whether the map holds an obstacle at `p`.
    pub fn occupied(&self, p: Point) -> bool {
        self.index(p).is_some_and(|k| self.current(k) > self.config.occupied_above)
    }

    /// Whether the sonars have seen `p`'s cell free (more evidence against an obstacle than
    /// for one, not yet forgotten); unknown cells are not.
    pub fn seen_free(&self, p: Point) -> bool {
        self.index(p).is_some_and(|k| self.current(k) < 0.0)
    }

    /// Whether an echo of sensor `i` at `range` m, taken at `pose`, lies where the sonars saw
    /// free space at or after `since` (s) at every point of its arc and a cell beyond (the cone's
    /// whole width, 5 rays) and, while the robot turns (as its `wheels` say) faster than it
    /// drives, a cell outside the cone's edge it turns towards: something moved in. A still
    /// obstacle's echo cannot: wherever along the arc it lies, its surface and the space behind
    /// it were never seen free (a cone that saw through them would have read the obstacle
    /// instead). All three are asked because cells are coarse: a cell straddling a wall met
    /// obliquely can be carved from in front, a cell beyond a wall's end or a cylinder's flank
    /// is free space, and a wall met at a grazing angle by a turning cone's leading edge runs
    /// nearly parallel to the ray beyond the echo, its inside only beside it. `unseen_behind`:
    /// a point behind the robot's flanks (robot-frame bearing beyond ±90°) of which the map has
    /// no evidence counts as free too: no cone looks there while the robot drives forward, so
    /// a mover from behind is first heard there, where a still obstacle comes into a cone only
    /// if the robot backs or turns. Ask before this sweep is taken into the map (the sweep's
    /// own echo marks the arc).
    pub fn moved_in(
        &self,
        pose: OdomPose,
        i: usize,
        range: f64,
        since: f64,
        unseen_behind: bool,
        wheels: Odometry,
    ) -> bool {
        self.arc(pose, i, range).chain(self.leading_flank(pose, i, range, wheels)).all(|(local, k)| {
            let Some(k) = k else { return false };
            self.freed[k] as f64 >= since || (unseen_behind && self.forgotten(k) && local.x < 0.0)
        })
    }

    /// Whether an echo of sensor `i` at `range` m, taken at `pose`, lies where the map believes
    /// free space that the sonars saw free at or after `since` (s), at every point of the arc
    /// and the cell beyond that [`EchoMap::moved_in`] asks: something came into space the map
    /// holds free. Stricter than `moved_in`: a cell a cone once carved but that holds more
    /// evidence of echoes than against (a wall a noisy sonar's specular miss read through) does
    /// not count, nor a cell of which the map has no evidence. Ask before this sweep is taken
    /// into the map.
    pub fn moved_into_free(&self, pose: OdomPose, i: usize, range: f64, since: f64) -> bool {
        self.arc(pose, i, range)
            .all(|(_, k)| k.is_some_and(|k| self.freed[k] as f64 >= since && self.current(k) < 0.0))
    }

    /// Whether an echo of sensor `i` at `range` m, taken at `pose`, lies at some point of its
    /// arc (five rays across the cone, at the reading) on an obstacle the map has held since
    /// `before` (s) or earlier: a still obstacle the sonars had already heard there, not
    /// something that came since.
    pub fn heard_before(&self, pose: OdomPose, i: usize, range: f64, before: f64) -> bool {
        let occupied = self.config.occupied_above;
        self.arc(pose, i, range).step_by(2).any(|(_, k)| {
            k.is_some_and(|k| self.current(k) > occupied && self.heard_since[k] as f64 <= before)
        })
    }

    /// The points of an echo's arc the moved-in tests ask (five rays across the cone, at the
    /// reading and a cell beyond), robot frame, with their cells (`None` off the map).
    fn arc(&self, pose: OdomPose, i: usize, range: f64) -> impl Iterator<Item = (Point, Option<usize>)> + '_ {
        let half = (CONE_DEG / 2.0).to_radians();
        let mount = sonar::mount(i);
        let beyond = [range, range + self.config.cell];
        [-1.0, -0.5, 0.0, 0.5, 1.0].into_iter().flat_map(move |f| beyond.map(|r| (f, r))).map(
            move |(f, r)| {
                let local = mount + Point::from_angle(sonar::axis(i) + f * half) * r;
                (local, self.index(pose.to_odom(local)))
            },
        )
    }

    /// The point a cell outside the edge a turning cone sweeps on, at the reading, robot
    /// frame, with its cell: while the turn moves that edge sideways faster than the robot
    /// drives (and than [`TURN_SWEEP_FLOOR`]), a still wall comes into the cone there. Met at a
    /// grazing angle, the wall has its surface at the edge and its inside just beyond it, where
    /// the arc's own points (in the cells in front of the surface, and a cell further along the
    /// nearly parallel ray) do not reach. A driving robot's edge sweeping along a wall is the
    /// arc's case.
    fn leading_flank(
        &self,
        pose: OdomPose,
        i: usize,
        range: f64,
        wheels: Odometry,
    ) -> Option<(Point, Option<usize>)> {
        let turn_rate = wheels.turn_rate();
        if range * turn_rate.abs() <= wheels.speed().abs().max(TURN_SWEEP_FLOOR) {
            return None;
        }
        let f = turn_rate.signum();
        let edge = sonar::axis(i) + f * (CONE_DEG / 2.0).to_radians();
        let outward = Point::from_angle(edge + f * std::f64::consts::FRAC_PI_2);
        let local = sonar::mount(i) + Point::from_angle(edge) * range + outward * self.config.cell;
        Some((local, self.index(pose.to_odom(local))))
    }

    /// Whether an obstacle of the map lies within `r` m of `p`: [`EchoMap::obstacles_near`]
    /// has one, as plain loops over the square's rows (the route asks this for every 5 cm of
    /// its next 3 m each period, and the iterator's chain cost half again as much).
    pub fn near_obstacle(&self, p: Point, r: f64) -> bool {
        let Some(k) = self.index(p) else { return false };
        let reach = (r / self.config.cell).ceil() as i64;
        let n = self.n as i64;
        let (ci, cj) = ((k % self.n) as i64, (k / self.n) as i64);
        let (i0, i1) = ((ci - reach).max(0), (ci + reach).min(n - 1));
        for j in (cj - reach).max(0)..=(cj + reach).min(n - 1) {
            for i in i0..=i1 {
                let k = (j * n + i) as usize;
                if self.current(k) > self.config.occupied_above && self.centre(k).distance(p) <= r {
                    return true;
                }
            }
        }
        false
    }

    /// The evidence for an obstacle at `p` (0 outside the map or once forgotten).
    pub fn evidence_at(&self, p: Point) -> f32 {
        self.index(p).map_or(0.0, |k| self.current(k))
    }

    /// The centres of the obstacle cells within `r` m of `p`.
    pub fn obstacles_near(&self, p: Point, r: f64) -> impl Iterator<Item = Point> + '_ {
        let c = self.config.cell;
        let reach = (r / c).ceil() as i64;
        let n = self.n as i64;
        // The square's rows and columns clipped to the map (none when `p` is off it), row by row
        // from below: the order of the offsets −reach..=reach.
        let (rows, cols) = match self.index(p) {
            Some(k) => {
                let (ci, cj) = ((k % self.n) as i64, (k / self.n) as i64);
                (
                    (cj - reach).max(0)..(cj + reach).min(n - 1) + 1,
                    (ci - reach).max(0)..(ci + reach).min(n - 1) + 1,
                )
            }
            None => (0..0, 0..0),
        };
        let occupied = self.config.occupied_above;
        rows.flat_map(move |j| cols.clone().map(move |i| (j * n + i) as usize))
            // The raw evidence first: a cell at or below the level is no obstacle unless a
            // forgotten cell's 0 counts as one (a level below 0), so most cells skip the clock.
            .filter(move |&k| (self.evidence[k] > occupied || 0.0 > occupied) && self.current(k) > occupied)
            .map(move |k| self.centre(k))
            .filter(move |q| q.distance(p) <= r)
    }

    /// Forgets everything.
    pub fn clear(&mut self) {
        for &k in &self.touched {
            self.listed[k] = false;
        }
        self.touched.clear();
        self.evidence.iter_mut().for_each(|e| *e = 0.0);
        self.not_flat.iter_mut().for_each(|f| *f = false);
    }

    /// Puts an obstacle (full evidence) on every cell within `r` m of `p`.
    pub fn mark_obstacle(&mut self, p: Point, r: f64) {
        let c = self.config.cell;
        let steps = (r / c).ceil() as i64;
        for dj in -steps..=steps {
            for di in -steps..=steps {
                let q = p + Point::new(di as f64 * c, dj as f64 * c);
                if let Some(k) = self.index(q)
                    && self.centre(k).distance(p) <= r.max(c / 2.0)
                {
                    let full = self.config.clamp;
                    self.add(k, 2.0 * full);
                }
            }
        }
    }

    /// The centres of the cells that hold an obstacle now.
    pub fn obstacles(&self) -> impl Iterator<Item = Point> + '_ {
        self.touched
            .iter()
            .filter(|&&k| self.current(k) > self.config.occupied_above)
            .map(|&k| self.centre(k))
    }

    /// Takes one sweep of the nine sonars at `pose` (time `now`, s) into the map.
    pub fn update(&mut self, pose: OdomPose, sonar: &[f64; COUNT], now: f64) {
        self.take(pose, sonar, now, false);
    }

    /// [`EchoMap::update`]; `exact`: every cell by the exact test (the reference the cheap
    /// tests are checked against).
    fn take(&mut self, pose: OdomPose, sonar: &[f64; COUNT], now: f64, exact: bool) {
        self.now = now;
        let half = (CONE_DEG / 2.0).to_radians();
        let tan2 = half.tan().powi(2);
        let c = self.config.cell;
        // Kept glancing walls read each cell's line before the sweep: read as the sweep marks
        // cells, an echo arc crossing a row end-on hid the row's direction from the cells marked
        // after its first ones, and a cell's fate hung on the order the sweep visits cells.
        let deferred = self.unheard_beyond_cos.is_some();
        let mut pending = std::mem::take(&mut self.pending);
        for (i, &d) in sonar.iter().enumerate() {
            let cone = Cone::of(pose, i, d, &self.config);
            let (ux, uy) = (cone.axis.cos(), cone.axis.sin());
            // Squared radii bounding the echo's band and the carved part, widened by `SLACK`: a
            // cell clearly inside or outside is decided on squares and products alone; only
            // cells near a boundary (and the band's few) take the exact test's atan2 and hypot.
            let band = (d - c * 0.75 - SLACK).max(0.0).powi(2)..=(d + c * 0.75 + SLACK).powi(2);
            let carve = cone.carve_below.min(self.config.carve_range);
            let (carve_in, carve_out) = ((carve - SLACK).max(0.0).powi(2), (carve + SLACK).powi(2));
            // The cone's bounding box, cell by cell.
            let corners = [0.0, -half, half, -half / 2.0, half / 2.0]
                .map(|o| cone.origin + Point::from_angle(cone.axis + o) * cone.reach);
            let (mut lo, mut hi) = (cone.origin, cone.origin);
            for p in corners {
                (lo.x, lo.y, hi.x, hi.y) = (lo.x.min(p.x), lo.y.min(p.y), hi.x.max(p.x), hi.y.max(p.y));
            }
            let span = (!exact).then(|| RowSpan::of(&cone, d, c)).flatten();
            let mut y = lo.y.div_euclid(c) * c + c / 2.0;
            while y <= hi.y {
                let (skip_below, skip_above) =
                    span.as_ref().map_or((f64::NEG_INFINITY, f64::INFINITY), |s| s.row(y - cone.origin.y));
                let row = self.row(y);
                let mut x = lo.x.div_euclid(c) * c + c / 2.0;
                while x <= hi.x {
                    // Outside the row's span no test can find evidence; `x` still steps through
                    // every cell, so the cells tested have the same centres, to the last bit.
                    if x < skip_below || x > skip_above {
                        x += c;
                        continue;
                    }
                    let p = Point::new(x, y);
                    let (vx, vy) = (p.x - cone.origin.x, p.y - cone.origin.y);
                    let r2 = vx * vx + vy * vy;
                    let (along, across) = (vx * ux + vy * uy, vy * ux - vx * uy);
                    let evidence = if exact || (cone.echo && band.contains(&r2)) {
                        cone.evidence(p, c)
                    } else if r2 < carve_in
                        && along > 0.0
                        && across * across < tan2 * along * along * (1.0 - SLACK)
                    {
                        Some(Evidence::Free)
                    } else if r2 <= carve_out
                        && along > -SLACK
                        && across * across <= tan2 * along * along * (1.0 + SLACK) + SLACK
                    {
                        cone.evidence(p, c)
                    } else {
                        None
                    };
                    if let Some(e) = evidence
                        && let Some(k) = row.and_then(|r| Some(r + self.column(x)?))
                    {
                        let delta = match e {
                            Evidence::Echo => {
                                if deferred {
                                    self.note_echo(k, p - cone.origin);
                                }
                                self.config.hit
                            }
                            Evidence::Free => -self.config.miss * self.miss_share(k, p - cone.origin),
                        };
                        if deferred {
                            pending.push((k, delta));
                        } else {
                            self.add(k, delta);
                        }
                    }
                    x += c;
                }
                y += c;
            }
        }
        for &(k, delta) in &pending {
            self.add(k, delta);
        }
        pending.clear();
        self.pending = pending;
    }

    /// The map's obstacles inflated by `inflate` m, as a grid over the rectangle holding `a`
    /// and `b` with `margin` m around, clipped to the map and to `window` m from `a` along
    /// each axis.
    pub(crate) fn planning_grid(
        &self,
        a: Point,
        b: Point,
        inflate: f64,
        margin: f64,
        window: f64,
    ) -> OccupancyGrid {
        let c = self.config.cell;
        // The map is square: one range clips both axes.
        let clip = |v: f64| v.clamp(self.origin.x, self.origin.x + self.n as f64 * c);
        let (wx, wy) =
            (|v: f64| v.clamp(a.x - window, a.x + window), |v: f64| v.clamp(a.y - window, a.y + window));
        let lo = Point::new(clip(wx(a.x.min(b.x) - margin)), clip(wy(a.y.min(b.y) - margin)));
        let hi = Point::new(clip(wx(a.x.max(b.x) + margin)), clip(wy(a.y.max(b.y) + margin)));
        let (nx, ny) =
            (((hi.x - lo.x) / c).ceil().max(1.0) as usize, ((hi.y - lo.y) / c).ceil().max(1.0) as usize);
        let mut grid = OccupancyGrid::new(lo, c, nx, ny);
        let reach = (inflate / c).ceil() as i64;
        // Blocked round an obstacle cell: the cells whose centre is within `inflate` of its
        // centre, the same disc for every obstacle.
        let disc: Vec<(i64, i64)> = (-reach..=reach)
            .flat_map(|dj| (-reach..=reach).map(move |di| (di, dj)))
            .filter(|&(di, dj)| ((di * di + dj * dj) as f64).sqrt() * c <= inflate)
            .collect();
        let (nx_i, ny_i) = (nx as i64, ny as i64);
        for p in self.obstacles() {
            let (ci, cj) = (((p.x - lo.x) / c).floor() as i64, ((p.y - lo.y) / c).floor() as i64);
            if ci < -reach || cj < -reach || ci >= nx_i + reach || cj >= ny_i + reach {
                continue;
            }
            for &(di, dj) in &disc {
                let (i, j) = (ci + di, cj + dj);
                if i >= 0 && j >= 0 && i < nx_i && j < ny_i {
                    grid.blocked[j as usize * nx + i as usize] = true;
                }
            }
        }
        grid
    }
}

/// The cosine of the angle at which `ray` meets a line of unit normal `n`, taken from the normal
/// (1 head-on, 0 along the line).
fn cos_from_normal(ray: Point, n: Point) -> f64 {
    ray.dot(n).abs() / ray.norm().max(1e-12)
}

/// The part of each row of a cone's bounding box where a cell can take evidence: a wedge round
/// the cone's axis, as wide as the widest test (the free half cone, or the echo's arc widened by
/// the angle half a cell spans at the band's nearest range) and a degree more, within the
/// sweep's reach and a cell; rows within a cell of the sensor are taken whole. Diagonal cones
/// fill half their box or less, and each cell outside the wedge cost the cheap tests.
struct RowSpan {
    origin_x: f64,
    /// The wedge's edges, clockwise and counter-clockwise of the axis.
    edges: [Point; 2],
    reach: f64,
    cell: f64,
}

impl RowSpan {
    fn of(cone: &Cone, d: f64, c: f64) -> Option<Self> {
        let half = (CONE_DEG / 2.0).to_radians();
        // `Cone::evidence`'s echo test: the arc and the angle of half a cell at range r, for r
        // no nearer than the band's inner edge and no less than a cell.
        let widen = if cone.echo { (0.5 * c / (d - c * 0.75).max(c)).atan() } else { 0.0 };
        let a = half.max(cone.arc + widen) + 1f64.to_radians();
        // Two half-planes make the wedge only while it is narrower than a half-turn.
        (a < 80f64.to_radians()).then(|| RowSpan {
            origin_x: cone.origin.x,
            edges: [Point::from_angle(cone.axis - a), Point::from_angle(cone.axis + a)],
            reach: cone.reach + c,
            cell: c,
        })
    }

    /// The x range of the row `vy` m above the sensor outside which no cell takes evidence.
    fn row(&self, vy: f64) -> (f64, f64) {
        if vy.abs() <= self.cell {
            return (f64::NEG_INFINITY, f64::INFINITY);
        }
        let w2 = self.reach * self.reach - vy * vy;
        if w2 < 0.0 {
            return (f64::INFINITY, f64::NEG_INFINITY);
        }
        let (mut lo, mut hi) = (-w2.sqrt(), w2.sqrt());
        // Left of the clockwise edge, right of the counter-clockwise one: s·(e × v) ≥ 0.
        for (e, s) in [(self.edges[0], 1.0), (self.edges[1], -1.0)] {
            let (k, bound) = (s * e.y, s * e.x * vy);
            if k > 0.0 {
                hi = hi.min(bound / k);
            } else if k < 0.0 {
                lo = lo.max(bound / k);
            } else if bound < 0.0 {
                return (f64::INFINITY, f64::NEG_INFINITY);
            }
        }
        // Half a cell of room for rounding.
        let room = self.cell / 2.0;
        (self.origin_x + lo - room, self.origin_x + hi + room)
    }
}

/// Relative and absolute slack of the cheap tests in [`EchoMap::update`], far above their
/// rounding error.
const SLACK: f64 = 1e-9;

/// What a sweep says of a cell.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Evidence {
    /// The echo may have come from it.
    Echo,
    /// Nothing in the cone is nearer than the reading: shown free.
    Free,
}

/// One sonar's cone in the odometry frame, for one reading.
struct Cone {
    origin: Point,
    axis: f64,
    /// The reading, m.
    range: f64,
    echo: bool,
    /// How far the sweep reaches, m.
    reach: f64,
    /// Cells nearer than this are shown free, m (before the map's carve range).
    carve_below: f64,
    /// Half-width of the marked arc, rad.
    arc: f64,
    carve_range: f64,
}

impl Cone {
    fn of(pose: OdomPose, sensor: usize, d: f64, config: &EchoMapConfig) -> Self {
        let c = config.cell;
        let echo = (MIN_RANGE..MAX_RANGE).contains(&d);
        let reach = if echo { d + c } else { config.carve_range.min(MAX_RANGE) };
        Cone {
            origin: pose.to_odom(sonar::mount(sensor)),
            axis: pose.heading + sonar::axis(sensor),
            range: d,
            echo,
            reach,
            carve_below: if echo { d - c * 0.75 } else { reach },
            arc: (CONE_DEG / 2.0).to_radians() * config.arc_share,
            carve_range: config.carve_range,
        }
    }

    /// The exact test of the cell centred at `p` (cells of `c` m).
    fn evidence(&self, p: Point, c: f64) -> Option<Evidence> {
        let v = p - self.origin;
        let r = v.norm();
        let off = wrap_angle(v.angle() - self.axis).abs();
        // A cell holds the echo if any of it is on the marked arc: near the sensor a cell spans
        // more angle than the arc, and its centre may not.
        if self.echo && (r - self.range).abs() <= c * 0.75 && off <= self.arc + (0.5 * c / r.max(c)).atan() {
            Some(Evidence::Echo)
        } else if off <= (CONE_DEG / 2.0).to_radians() && r < self.carve_below && r <= self.carve_range {
            Some(Evidence::Free)
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sweep(front: f64) -> [f64; COUNT] {
        let mut s = [MAX_RANGE; COUNT];
        s[4] = front;
        s
    }

    /// Sensor `i`'s reading at `pose` of the wall from `a` to `b`: the nearest of 41 rays across
    /// its cone (exact sensors).
    fn reading(pose: OdomPose, i: usize, a: Point, b: Point) -> f64 {
        let o = pose.to_odom(sonar::mount(i));
        let half = (CONE_DEG / 2.0).to_radians();
        let e = b - a;
        (0..=40)
            .filter_map(|k| {
                let dir = Point::from_angle(pose.heading + sonar::axis(i) + half * (k as f64 / 20.0 - 1.0));
                let den = dir.x * e.y - dir.y * e.x;
                let w = a - o;
                let (t, s) = ((w.x * e.y - w.y * e.x) / den, (w.x * dir.y - w.y * dir.x) / den);
                (den.abs() > 1e-12 && t > 0.0 && (0.0..=1.0).contains(&s)).then_some(t)
            })
            .fold(MAX_RANGE, f64::min)
    }

    #[test]
    fn near_an_obstacle_is_having_an_obstacle_near() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let config = EchoMapConfig { half_extent: 2.0, ..EchoMapConfig::default() };
        let (mut near, mut seen) = (0, 0);
        for _ in 0..20 {
            let mut m = EchoMap::new(config);
            for _ in 0..rng.random_range(1..30) {
                let at = Point::new(rng.random_range(-2.2..2.2), rng.random_range(-2.2..2.2));
                m.mark_obstacle(at, rng.random_range(0.0..0.1));
            }
            for _ in 0..500 {
                // Points on, near the edge of and off the map, radii up to 0.5 m.
                let p = Point::new(rng.random_range(-2.5..2.5), rng.random_range(-2.5..2.5));
                let r = rng.random_range(0.0..0.5);
                let expected = m.obstacles_near(p, r).next().is_some();
                assert_eq!(m.near_obstacle(p, r), expected, "{p:?} within {r}");
                (near, seen) = (near + expected as usize, seen + 1);
            }
        }
        assert!(near > seen / 10 && near < seen * 9 / 10, "{near} of {seen}");
    }

    #[test]
    fn a_still_walls_echo_never_moved_in_though_a_cone_edge_sweeping_along_it_reads_as_closing() {
        // Driving at 0.12 m/s towards a wall met at 55° (its normal 35° to the left): the left
        // sonar's nearest ray is its cone's front edge, whose reading falls at 0.116 m/s where
        // the robot's own motion explains 0.021 along the sonar's axis: the approach test alone
        // takes the wall for a mover (the office false alarms).
        let n = Point::from_angle(35f64.to_radians());
        let t = Point::new(-n.y, n.x);
        let (a, b) = (n * 0.6 - t * 3.0, n * 0.6 + t * 3.0);
        let mut m = EchoMap::new(EchoMapConfig::default());
        let mut approach = crate::nav::robust::approach::Approach::new(Default::default());
        let mut fooled = false;
        for k in 0..45 {
            let (now, pose) =
                (0.1 * k as f64, OdomPose { position: Point::new(0.012 * k as f64, 0.0), heading: 0.0 });
            let s: [f64; COUNT] = std::array::from_fn(|i| reading(pose, i, a, b));
            for (i, &d) in s.iter().enumerate() {
                assert!(
                    d >= MAX_RANGE || !m.moved_in(pose, i, d, now - 3.0, true, Odometry::default()),
                    "period {k}, sonar {i} at {d}"
                );
            }
            fooled |= approach.update(&s, 0.12, 0.0, 0.1, now);
            m.update(pose, &s, now);
        }
        assert!(fooled, "the closing rate alone yields to the wall");
    }

    #[test]
    fn a_wall_met_at_a_grazing_angle_by_a_turning_cones_edge_never_moved_in() {
        // complex_static.ron at 371 s: the robot came along a wall's top face, stands just
        // beyond its corner, 0.1 m off its side face, and turns slowly towards it (0.03 rad/s,
        // under the approach's max_turn_rate). The right sonar's (−40°) cone edge meets the side
        // face 5° off parallel, so its reading falls as the edge sweeps on (0.3 m/s at 0.9 m):
        // the approach test alone takes the face for a mover. The edge's echo lies in the cells
        // in front of the face, which the cone carved free a moment before (the face lies 5 mm
        // into a cell, as odometry's drift puts it); the cell just outside the edge is the
        // wall's inside, never seen free.
        let face = [Point::new(-0.095, -0.15), Point::new(-0.095, -4.0)];
        let top = [Point::new(-2.7, -0.15), Point::new(-0.095, -0.15)];
        let mut m = EchoMap::new(EchoMapConfig::default());
        let mut approach = crate::nav::robust::approach::Approach::new(Default::default());
        let (mut fooled, mut arc_alone_moved_in) = (false, false);
        // Wheels at ∓2.7 mm/s: turning right at 0.03 rad/s, standing.
        let turning = Odometry { left: 0.0027, right: -0.0027 };
        // Along the top face (4 s), then turning towards the side face (7 s).
        for k in 0..110 {
            let now = 0.1 * k as f64;
            let pose = match k {
                0..40 => OdomPose { position: Point::new(-1.2 + 0.03 * k as f64, 0.0), heading: 0.0 },
                _ => OdomPose { position: Point::new(0.0, 0.0), heading: -0.6 - 0.003 * (k - 40) as f64 },
            };
            let s: [f64; COUNT] = std::array::from_fn(|i| {
                reading(pose, i, face[0], face[1]).min(reading(pose, i, top[0], top[1]))
            });
            for (i, &d) in s.iter().enumerate() {
                let wheels = if k >= 40 { turning } else { Odometry::default() };
                assert!(
                    d >= MAX_RANGE || !m.moved_in(pose, i, d, now - 3.0, true, wheels),
                    "period {k}, sonar {i} at {d}"
                );
                // The arc alone lies in cells seen free: the leading edge's cell refuses it. A
                // standing robot's wheel jitter asks no such cell, nor the same turn while
                // driving at 0.1 m/s (the edge then sweeps along walls the drive's way).
                let standing = m.moved_in(pose, i, d, now - 3.0, true, Odometry::default());
                arc_alone_moved_in |= d < MAX_RANGE && standing;
                let jitter = Odometry { left: 1e-6, right: -1e-6 };
                assert_eq!(m.moved_in(pose, i, d, now - 3.0, true, jitter), standing);
                let driving = Odometry { left: 0.1027, right: 0.0973 };
                assert_eq!(m.moved_in(pose, i, d, now - 3.0, true, driving), standing);
            }
            if k >= 40 {
                fooled |= approach.update(&s, 0.0, -0.03, 0.1, now);
            }
            m.update(pose, &s, now);
        }
        assert!(fooled, "the closing rate alone yields to the face");
        assert!(arc_alone_moved_in, "the arc's own cells were carved free");
    }

    #[test]
    fn a_wall_heard_long_ago_is_heard_before_and_a_new_echo_or_one_after_free_space_is_not() {
        // The robot stands 0.3 m from a wall ahead: the front sonar hears it from t = 0.
        let mut m = EchoMap::new(EchoMapConfig::default());
        let pose = OdomPose::default();
        for k in 0..60 {
            m.update(pose, &sweep(0.3), 0.1 * k as f64);
        }
        assert!(m.heard_before(pose, 4, 0.3, 5.0), "heard from 0 s");
        assert!(!m.heard_before(pose, 4, 0.3, -0.5), "not before it was first heard");
        // Nearer than the wall, where the sonar saw free space: something new.
        assert!(!m.heard_before(pose, 4, 0.15, 5.0));
        // The cells carved free and then heard again: their run of echoes starts anew.
        for k in 60..80 {
            m.update(pose, &[MAX_RANGE; COUNT], 0.1 * k as f64);
        }
        for k in 80..90 {
            m.update(pose, &sweep(0.3), 0.1 * k as f64);
        }
        // (The first echoes only pay off the free evidence: the run begins once they outweigh it.)
        assert!(!m.heard_before(pose, 4, 0.3, 8.0), "heard again only after 8 s");
        assert!(m.heard_before(pose, 4, 0.3, 9.0));
    }

    #[test]
    fn an_echo_closing_in_through_space_seen_free_moved_in() {
        // The robot stands; something comes at it head-on at 0.1 m/s from 1.5 m.
        let mut m = EchoMap::new(EchoMapConfig::default());
        let pose = OdomPose::default();
        let mut first = None;
        for k in 0..100 {
            let now = 0.1 * k as f64;
            let d = 1.5 - 0.01 * k as f64;
            let moved = m.moved_in(pose, 4, d, now - 3.0, false, Odometry::default());
            if moved && first.is_none() {
                first = Some(k);
            }
            assert!(first.is_none() || moved, "period {k}: once in seen free space, it stays so");
            m.update(pose, &sweep(d), now);
        }
        // A cell beyond its echo was seen free once the echo has come a cell and the band its
        // earlier echoes marked (0.75 cell) nearer: after about a second.
        let first = first.expect("seen moving in");
        assert!((5..=12).contains(&first), "first at period {first}");
        // Stopped at 0.5 m, it is what moved in until the space behind it was seen free 3 s
        // before, and then no longer.
        let mut was = true;
        for k in 100..140 {
            let now = 0.1 * k as f64;
            let moved = m.moved_in(pose, 4, 0.5, now - 3.0, false, Odometry::default());
            assert!(!moved || was, "period {k}: moved in again");
            assert!(moved || k > 100, "period {k}: it has just come in");
            was = moved;
            m.update(pose, &sweep(0.5), now);
        }
        assert!(!was, "standing 4 s, it no longer moved in");
    }

    #[test]
    fn a_wall_read_through_once_moved_in_but_not_into_space_the_map_believes_free() {
        // A wall heard four times at 1 m, then read through once (a noisy sonar's specular
        // miss), then heard again: its cells were carved within the last 3 s, so `moved_in`
        // takes the echo for something that came in, but they still hold more evidence of
        // echoes than against, so `moved_into_free` does not.
        let mut m = EchoMap::new(EchoMapConfig::default());
        m.walls_may_go_unheard(0.25, 40.0);
        let pose = OdomPose::default();
        for k in 0..4 {
            m.update(pose, &sweep(1.0), 0.1 * k as f64);
        }
        m.update(pose, &sweep(MAX_RANGE), 0.4);
        let now = 0.5;
        assert!(m.moved_in(pose, 4, 1.0, now - 3.0, false, Odometry::default()));
        assert!(!m.moved_into_free(pose, 4, 1.0, now - 3.0));
        // Something that steps into the cone where the map holds the space free (30 empty
        // sweeps first), then closes in at 0.1 m/s: it is in space believed free for its first
        // periods (the cells' free evidence outweighs a few echoes), and only moved in once its
        // own echoes have marked the cells it comes through.
        let mut m = EchoMap::new(EchoMapConfig::default());
        m.walls_may_go_unheard(0.25, 40.0);
        for k in 0..30 {
            m.update(pose, &sweep(MAX_RANGE), 0.1 * k as f64);
        }
        let mut seq = String::new();
        for k in 30..60 {
            let now = 0.1 * k as f64;
            let d = 0.8 - 0.01 * (k - 30) as f64;
            let (moved, into_free) = (
                m.moved_in(pose, 4, d, now - 3.0, false, Odometry::default()),
                m.moved_into_free(pose, 4, d, now - 3.0),
            );
            seq.push(match (moved, into_free) {
                (true, true) => 'F',
                (true, false) => 'M',
                (false, false) => '-',
                _ => '?',
            });
            m.update(pose, &sweep(d), now);
        }
        assert!(seq.starts_with("FFF"), "{seq}");
        assert!(seq[10..].chars().all(|c| c == 'M'), "{seq}");
    }

    #[test]
    fn an_echo_marks_its_arc_and_the_cone_before_it_stays_free() {
        let mut m = EchoMap::new(EchoMapConfig::default());
        let pose = OdomPose::default();
        m.update(pose, &sweep(1.0), 0.0);
        // The front sensor sits at (0.1, 0): its echo at 1 m is at x ≈ 1.1.
        assert!(m.occupied(Point::new(1.1, 0.0)));
        assert!(!m.occupied(Point::new(0.6, 0.0)), "nearer than the echo: free");
        assert!(!m.occupied(Point::new(1.1, 0.21)), "off the marked middle of the arc");
        // Seen again from closer with nothing there (the obstacle moved): carved free.
        for t in 1..4 {
            m.update(pose, &sweep(MAX_RANGE), t as f64);
        }
        assert!(!m.occupied(Point::new(1.1, 0.0)));
        // A cell seen free takes more than one echo to hold an obstacle again (a phantom part of
        // an arc seldom gets two).
        m.update(pose, &sweep(1.0), 10.0);
        assert!(!m.occupied(Point::new(1.1, 0.0)));
        m.update(pose, &sweep(1.0), 10.1);
        assert!(m.occupied(Point::new(1.1, 0.0)));
        // Forgotten after five minutes without evidence.
        m.update(OdomPose { heading: std::f64::consts::PI, ..pose }, &sweep(MAX_RANGE), 320.0);
        assert!(!m.occupied(Point::new(1.1, 0.0)), "forgotten");
    }

    #[test]
    fn the_cheap_cell_tests_decide_as_the_exact_cone_geometry_does() {
        // Random poses and readings (echoes, none, and readings near the cell size) over many
        // sweeps: the map built with the cheap tests is the exact one, bit for bit.
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let (mut fast, mut exact) =
            (EchoMap::new(EchoMapConfig::default()), EchoMap::new(EchoMapConfig::default()));
        for t in 0..400 {
            let pose = OdomPose {
                position: Point::new(rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0)),
                heading: rng.random_range(-4.0..4.0),
            };
            let mut s = [MAX_RANGE; COUNT];
            for d in &mut s {
                *d = match rng.random_range(0.0..1.0) {
                    u if u < 0.2 => MAX_RANGE,
                    u if u < 0.3 => rng.random_range(MIN_RANGE..0.12),
                    _ => rng.random_range(MIN_RANGE..MAX_RANGE),
                };
            }
            fast.take(pose, &s, 0.1 * t as f64, false);
            exact.take(pose, &s, 0.1 * t as f64, true);
        }
        assert!(fast.evidence.iter().zip(&exact.evidence).all(|(a, b)| a.to_bits() == b.to_bits()));
        assert_eq!(
            fast.stamp.iter().map(|s| s.to_bits()).collect::<Vec<_>>(),
            exact.stamp.iter().map(|s| s.to_bits()).collect::<Vec<_>>()
        );
        assert!(fast.touched.len() > 1000, "the sweeps marked echoes: {}", fast.touched.len());
    }

    #[test]
    fn the_planning_grid_inflates_the_echoes() {
        let mut m = EchoMap::new(EchoMapConfig::default());
        m.update(OdomPose::default(), &sweep(1.0), 0.0);
        let g = m.planning_grid(Point::new(0.0, 0.0), Point::new(3.0, 0.0), 0.2, 1.0, f64::INFINITY);
        let (i, j) = g.cell_floor(1.1, 0.0);
        assert!(g.blocked[j * g.nx + i]);
        let (i, j) = g.cell_floor(1.1, 0.28);
        assert!(g.blocked[j * g.nx + i], "within 0.2 m of the marked arc");
        let (i, j) = g.cell_floor(0.5, 0.0);
        assert!(!g.blocked[j * g.nx + i]);
    }

    #[test]
    fn every_echoing_cell_reaches_the_planner_whatever_came_before() {
        // (On a cell corner: the four cells round it are within 0.08 m.)
        let wall = Point::new(1.1, 0.0);
        let planned = |m: &EchoMap| m.obstacles().any(|q| q.distance(wall) < 0.08);
        // First shown free (a reading beyond it), then echoing: an obstacle for the guard and
        // for the planner alike.
        let mut m = EchoMap::new(EchoMapConfig::default());
        m.update(OdomPose::default(), &sweep(2.0), 0.0);
        assert!(!m.occupied(wall));
        for k in 1..=3 {
            m.update(OdomPose::default(), &sweep(1.0), 0.1 * k as f64);
        }
        assert!(m.occupied(wall) && m.near_obstacle(wall, 0.08));
        assert!(planned(&m), "shown free before it echoed, and not planned round");
        // After the map is cleared, a new echo is planned round again.
        m.clear();
        assert!(!planned(&m));
        for k in 4..=6 {
            m.update(OdomPose::default(), &sweep(1.0), 0.1 * k as f64);
        }
        assert!(planned(&m), "echoing after a clear, and not planned round");
        // The planner's obstacles are the guard's: every occupied cell near the robot, listed.
        let near = |m: &EchoMap| m.obstacles_near(Point::default(), 2.0).count();
        assert_eq!(m.obstacles().filter(|q| q.norm() <= 2.0).count(), near(&m));
    }

    /// The centre of the cell holding `p` (a small map's cells line up with the default map's:
    /// both start a whole number of cells from the origin).
    fn centre_of(p: Point) -> Point {
        let m = EchoMap::new(EchoMapConfig { half_extent: 3.0, ..EchoMapConfig::default() });
        m.centre(m.index(p).unwrap())
    }

    #[test]
    fn a_settled_wall_read_through_squarely_goes_and_one_of_unknown_direction_outlasts_it() {
        // The cell on the front cone's axis 0.5 m ahead, made an obstacle (evidence 4), then
        // read past (1.5 m) until the map no longer holds it.
        let at = centre_of(sonar::mount(4) + Point::from_angle(sonar::axis(4)) * 0.5);
        let readings_past = |unheard: Option<f32>, heard: fn(&mut EchoMap, Point)| {
            let mut m = EchoMap::new(EchoMapConfig::default());
            if let Some(s) = unheard {
                m.walls_may_go_unheard(s, 40.0);
            }
            heard(&mut m, at);
            assert!(m.evidence_at(at) >= SETTLED);
            (1..100).find(|&k| {
                m.update(OdomPose::default(), &sweep(1.5), 0.1 * k as f64);
                !m.occupied(at)
            })
        };
        // A wall across the axis (its echo's arc, heard four times): read through squarely, it
        // would have echoed, so every reading takes `miss` (0.5) from 4: gone after 7, as with
        // exact sensors.
        let wall: fn(&mut EchoMap, Point) = |m, _| {
            for k in 0..4 {
                m.update(OdomPose::default(), &sweep(0.5), -1.0 + 0.1 * k as f64);
            }
        };
        assert_eq!(readings_past(None, wall), Some(7));
        assert_eq!(readings_past(Some(0.25), wall), Some(7));
        // A lone cell (no wall direction): a quarter of it down to the settled level (2), then
        // the whole: 16 + 4.
        let lone: fn(&mut EchoMap, Point) = |m, p| m.mark_obstacle(p, 0.0);
        assert_eq!(readings_past(None, lone), Some(7));
        assert_eq!(readings_past(Some(0.25), lone), Some(20));
        // With glancing walls not kept, every settled cell takes the quarter.
        let mut m = EchoMap::new(EchoMapConfig { keep_glancing_walls: false, ..EchoMapConfig::default() });
        m.walls_may_go_unheard(0.25, 40.0);
        wall(&mut m, at);
        let gone = (1..100).find(|&k| {
            m.update(OdomPose::default(), &sweep(1.5), 0.1 * k as f64);
            !m.occupied(at)
        });
        assert_eq!(gone, Some(20));
    }

    #[test]
    fn a_wall_along_the_cones_is_kept_where_the_sonars_may_not_hear_it() {
        // A wall along the robot's way, 0.3 m to its left from 0.2 to 1.6 m ahead, then read
        // past: the front sonar at 2 m, the others at their maximum range (which carve their
        // cones to 2.55 m). The front and left-front cones' rays meet the wall more than 27.5°
        // (40° less half a cone) from its normal, where a sonar with specular misses may not
        // hear it.
        let wall_cells = |unheard: bool| {
            let mut m = EchoMap::new(EchoMapConfig::default());
            if unheard {
                m.walls_may_go_unheard(0.25, 40.0);
            }
            for k in 0..=28 {
                m.mark_obstacle(centre_of(Point::new(0.2 + 0.05 * k as f64, 0.3)), 0.0);
            }
            let before = m.obstacles().count();
            for k in 0..40 {
                let mut s = [MAX_RANGE; COUNT];
                s[4] = 2.0;
                m.update(OdomPose::default(), &s, 0.1 * k as f64);
            }
            // (The reading's own arc, 2 m ahead, is no part of the wall.)
            (before, m.obstacles().filter(|p| p.x < 1.7).count())
        };
        let (before, kept) = wall_cells(true);
        assert_eq!(kept, before, "no cell of the wall lost");
        let (before, kept) = wall_cells(false);
        assert!(kept < before, "exact sensors' readings carve it: {kept} of {before} left");
        // The wall's direction as its cells give it: the normal across it.
        let mut m = EchoMap::new(EchoMapConfig::default());
        for k in 0..10 {
            m.mark_obstacle(centre_of(Point::new(0.05 * k as f64, 0.05 * k as f64)), 0.0);
        }
        let n = m.wall_normal(m.index(Point::new(0.2, 0.2)).unwrap()).unwrap();
        assert!((n.x + n.y).abs() < 1e-9 && (n.norm() - 1.0).abs() < 1e-9, "{n:?}");
        // A blob has none.
        let mut m = EchoMap::new(EchoMapConfig::default());
        m.mark_obstacle(Point::new(1.0, 1.0), 0.1);
        assert_eq!(m.wall_normal(m.index(Point::new(1.0, 1.0)).unwrap()), None);
    }

    #[test]
    fn a_row_that_echoes_a_ray_no_flat_wall_returns_is_not_kept_against_glancing_readings() {
        // A row of settled cells 0.3 m to the left, 0.2 to 1.6 m ahead (a row of cylinders
        // looks so in the map), and one sweep from a pose behind the row's end whose front cone,
        // along the row, hears it 0.9 m ahead: its ray meets the row 87° from the row's normal,
        // where no flat wall the sonars hear echoes (40° and half a cone). The echo's arc
        // crosses the row end-on; its own cells must not hide the row's direction from the
        // row's cells it marks (read as the sweep marks cells, the arc's cells below the row,
        // marked first, did): the line is read from the map before the sweep.
        let mut m = EchoMap::new(EchoMapConfig::default());
        m.walls_may_go_unheard(0.25, 40.0);
        let row: Vec<Point> = (0..=28).map(|k| centre_of(Point::new(0.2 + 0.05 * k as f64, 0.3))).collect();
        for &p in &row {
            m.mark_obstacle(p, 0.0);
        }
        let pose = OdomPose { position: Point::new(-0.5, 0.25), heading: 0.0 };
        let d = 0.9;
        let mut s = [MAX_RANGE; COUNT];
        s[4] = d;
        m.update(pose, &s, 0.0);
        let cone = Cone::of(pose, 4, d, m.config());
        let heard: Vec<Point> = row
            .iter()
            .copied()
            .filter(|&p| cone.evidence(p, m.config.cell) == Some(Evidence::Echo))
            .collect();
        assert!(heard.len() >= 2, "the arc crosses the row: {heard:?}");
        for &p in &row {
            let flagged = m.not_flat[m.index(p).unwrap()];
            assert_eq!(flagged, heard.contains(&p), "{p:?}");
        }
        // Then read past along the row, from where it lies ahead at a glancing angle: the cells
        // it heard go at the quarter share (evidence 4 and the echo's 1 clamped to 4: 16 + 4
        // readings), the rest of the row stays.
        for k in 1..=40 {
            let mut s = [MAX_RANGE; COUNT];
            s[4] = 2.0;
            m.update(OdomPose::default(), &s, 0.1 * k as f64);
        }
        for &p in &row {
            assert_eq!(m.occupied(p), !heard.contains(&p), "{p:?}");
        }
    }
}
