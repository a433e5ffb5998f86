//! Route: the way to the target through the echo map, as a bearing for the controller.
//!
//! Why: in clutter the paper's controller heads straight for the target and stalls where the
//! rules balance in front of a cluster (BARN's most common failure); in traps and mazes it turns
//! back into the same dead end, which the state memory escapes only for one obstacle. Every
//! `replan_every` seconds, or as soon as an echo lands on the planned way, the route is planned
//! anew (Lazy Theta*, the benchmarks' planner) on the map's obstacles inflated by the robot's
//! radius and a margin, unknown cells counting as free; the controller is then given the
//! bearing of the point `lookahead` m along the route instead of the target's. With no route
//! (the map closes the way, e.g. after drift), the map is cleared and the target's own bearing
//! used until the next plan.
//!
//! Narrow ways: an echo cell's centre may lie up to 3.75 cm in front of the surface that
//! echoed (the echo band is 1.5 cells deep), so inflating echo cells by the robot's radius
//! closes ways the robot's disc fits through with 5–11 cm a side, and the plan then leads
//! round through unknown space, often into a dead end and back (the circling failures of
//! clutter). Each plan is therefore also made on the echoes inflated by less
//! ([`RouteConfig::narrow_margin`]), and that way is taken when the usual one is missing or
//! longer by more than [`RouteConfig::narrow_detour`]: a narrow way is worth trying when
//! going round costs much more, and otherwise not (the guard may refuse it).

use serde::{Deserialize, Serialize};

use super::goal_distances::GoalDistances;
use super::pipeline::{Period, Strategy};
use crate::geometry::Point;
use crate::nav::dead_reckoning::OdomPose;
use crate::nav::echo_map::EchoMap;
use crate::robot::ROBOT_RADIUS;
use crate::telemetry::Beliefs;

/// Settings of the route strategy.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RouteConfig {
    /// Plan anew at least this often, s.
    pub replan_every: f64,
    /// The controller heads for the route's point this far ahead, m.
    pub lookahead: f64,
    /// Clearance kept from echoes on top of the robot's radius, m.
    pub margin: f64,
    /// Free space around the robot and the target the planner may use, m.
    pub plan_margin: f64,
    /// The planner's grid reaches at most this far from the robot along each axis, m: a
    /// farther target is planned for through the grid's edge, the rest of the way counted as
    /// the straight line (unknown space is free), so that a plan's cost stops growing with the
    /// distance to the target. The grid's axes are the odometry frame's (the robot's start
    /// heading), so the default holds every shipped world's plan whole: their targets lie
    /// within 22 m of the start, which leaves the margin and some wandering away.
    pub plan_window: f64,
    /// The success disc the route leads into, m (the target's reach radius is not sensed).
    pub goal_radius: f64,
    /// Clearance beyond the robot's radius of the narrow plan, m (negative: nearer than the
    /// radius to an echo cell's centre); `None`: no narrow plan.
    pub narrow_margin: Option<f64>,
    /// The narrow way is taken when the usual one is longer by more than this, m, or missing.
    pub narrow_detour: f64,
    /// The weight of the search's heuristic (weighted A*): above 1 a plan expands far fewer
    /// cells, for a way up to about that factor longer than the shortest on the map; 1 is
    /// Lazy Theta*'s own search. The map is optimistic (unknown space is free) and the way is
    /// planned anew as echoes land on it, so a way a little longer than the map's shortest costs
    /// little of the path driven (docs/speed.md). A finite number above 0.
    #[serde(deserialize_with = "positive")]
    pub heuristic_weight: f64,
    /// Each plan's search learns its cells' distances to the goal and the next plans use them
    /// for this long, s (Adaptive A*: [`super::goal_distances`]); 0 plans each time from the
    /// straight line alone (as does any value below 0). A finite number.
    #[serde(deserialize_with = "finite")]
    pub goal_distances_for: f64,
}

impl Default for RouteConfig {
    fn default() -> Self {
        RouteConfig {
            replan_every: 1.0,
            lookahead: 0.8,
            margin: 0.0,
            plan_margin: 4.0,
            plan_window: 30.0,
            goal_radius: 0.1,
            narrow_margin: Some(-0.02),
            narrow_detour: 1.0,
            heuristic_weight: 1.0,
            goal_distances_for: 0.0,
        }
    }
}

/// A setting that must be finite and above 0, rejected where the file gives it.
fn positive<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    crate::ron_file::Positive::deserialize(d).map(|p| p.0)
}

/// A setting that must be finite, rejected where the file gives it.
fn finite<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    crate::ron_file::Finite::deserialize(d).map(|p| p.0)
}

/// The learned distances for plans with `margin` (kept `keep_for` s), when they are kept and the
/// target is on the planning grid (a way through the grid's edge leads to another goal each plan).
fn goal_distances<'a>(
    distances: &'a mut Vec<(f64, GoalDistances)>,
    keep_for: f64,
    map: &EchoMap,
    margin: f64,
    on_grid: bool,
) -> Option<&'a mut GoalDistances> {
    if keep_for <= 0.0 || !on_grid {
        return None;
    }
    let (origin, cell, side) = map.lattice();
    let at = match distances.iter().position(|(m, _)| *m == margin) {
        Some(at) => at,
        None => {
            distances.push((margin, GoalDistances::new(keep_for, origin, cell, side)));
            distances.len() - 1
        }
    };
    let d = &mut distances[at].1;
    if !d.is_on(origin, cell, side) {
        *d = GoalDistances::new(keep_for, origin, cell, side);
    }
    Some(d)
}

/// A planned way: from the robot's position into the goal disc, odometry frame.
#[derive(Clone, Debug)]
struct Way {
    points: Vec<Point>,
    /// Its length, m.
    length: f64,
}

/// The route's state.
#[derive(Clone, Debug, Default)]
pub struct Route {
    config: RouteConfig,
    path: Vec<Point>,
    /// The grid of the latest plan, to keep the point ahead in sight.
    grid: Option<crate::planner::OccupancyGrid>,
    /// The searches' bookkeeping, reused from plan to plan.
    scratch: crate::planner::SearchScratch,
    /// What earlier searches learned of the distances to the goal, per plan margin.
    distances: Vec<(f64, GoalDistances)>,
    planned_at: f64,
    /// The margin the way in `path` was planned with.
    path_margin: f64,
    /// Plans made, and plans that found no way.
    pub plans: u64,
    /// Plans that found no way (the map was cleared).
    pub failures: u64,
    /// Plans that took the narrow way.
    pub narrow: u64,
    /// Cells the searches expanded, over every plan (usual and narrow): what planning costs.
    pub expanded: u64,
    /// The point steered for this period.
    goal: Option<Point>,
}

impl Route {
    /// A route that plans on the first call.
    pub fn new(config: RouteConfig) -> Self {
        Route { config, planned_at: f64::NEG_INFINITY, path_margin: config.margin, ..Default::default() }
    }

    /// The planned way, odometry frame.
    pub fn path(&self) -> &[Point] {
        &self.path
    }

    /// Whether an echo now lies on the way ahead: its next `CHECK_AHEAD` m, beyond the robot's
    /// own surroundings (which planning takes as free).
    fn blocked(&self, map: &EchoMap, from: Point) -> bool {
        const CHECK_AHEAD: f64 = 3.0;
        // Half the plan's margin (its own echoes never block it), or all of a negative one:
        // the narrow way passes nearer than the radius to the echoes it was planned among.
        let clear = ROBOT_RADIUS + self.path_margin.min(self.path_margin * 0.5);
        let skip = ROBOT_RADIUS + self.path_margin;
        let mut a = from;
        let mut along = 0.0;
        for &b in &self.path[1..] {
            let len = a.distance(b);
            let steps = (len / 0.05).ceil().max(1.0) as usize;
            for s in 0..=steps {
                let p = a.lerp(b, s as f64 / steps as f64);
                let at = along + len * s as f64 / steps as f64;
                if at > CHECK_AHEAD {
                    return false;
                }
                if p.distance(from) > skip && map.near_obstacle(p, clear) {
                    return true;
                }
            }
            along += len;
            a = b;
        }
        false
    }

    /// The point to head for, planning anew when due; `None` when there is no way.
    pub fn subgoal(&mut self, map: &mut EchoMap, pose: OdomPose, target: Point, now: f64) -> Option<Point> {
        let here = pose.position;
        let due = now - self.planned_at >= self.config.replan_every
            || self.path.len() < 2
            || self.blocked(map, here);
        if due {
            self.planned_at = now;
            self.plans += 1;
            let usual = self.plan(map, here, target, self.config.margin, now);
            let length = |w: &Option<Way>| w.as_ref().map_or(f64::INFINITY, |w| w.length);
            // No way into the goal disc is shorter than the straight line: a usual way within the
            // detour of that leaves the narrow one no chance, so it is not planned (the slack
            // covers the rounding of a way's summed length).
            let shortest = here.distance(target) - self.goal_radius(map) - 1e-9;
            let narrow = self
                .config
                .narrow_margin
                .filter(|_| length(&usual.0) >= shortest + self.config.narrow_detour)
                .map(|m| (m, self.plan(map, here, target, m, now)));
            let (margin, way, grid) = match narrow {
                Some((m, (way, grid)))
                    if way.is_some() && length(&way) + self.config.narrow_detour < length(&usual.0) =>
                {
                    self.narrow += 1;
                    (m, way, grid)
                }
                _ => (self.config.margin, usual.0, usual.1),
            };
            self.grid = Some(grid);
            self.path_margin = margin;
            match way {
                Some(way) => self.path = way.points,
                None => {
                    self.failures += 1;
                    self.path.clear();
                    map.clear();
                    self.distances.iter_mut().for_each(|(_, d)| d.forget());
                    return None;
                }
            }
        }
        // The point ahead, brought nearer until the way to it is clear: pursuing a point beyond a
        // corner would cut the corner into the obstacle.
        let mut look = self.config.lookahead;
        loop {
            let p = self.ahead(here, look);
            let visible = self.grid.as_ref().is_none_or(|g| g.line_of_sight_from(here, p));
            if visible || look <= 0.2 {
                return Some(p);
            }
            look -= 0.1;
        }
    }

    /// The radius of the disc round the target the way leads into: no finer than a map cell.
    fn goal_radius(&self, map: &EchoMap) -> f64 {
        self.config.goal_radius.max(map.config().cell)
    }

    /// A way from `here` on the map's echoes inflated by the robot's radius and `margin`, and
    /// its length (`None`: no way), with the grid it was planned on.
    fn plan(
        &mut self,
        map: &EchoMap,
        here: Point,
        target: Point,
        margin: f64,
        now: f64,
    ) -> (Option<Way>, crate::planner::OccupancyGrid) {
        let inflate = ROBOT_RADIUS + margin;
        let mut grid =
            map.planning_grid(here, target, inflate, self.config.plan_margin, self.config.plan_window);
        // The robot may stand within the inflation of an echo: the way starts by leaving it
        // for the nearest free cell (away from the echo), not through it.
        let start = if grid.blocked_at(here) { grid.nearest_free(here, 2.0 * inflate) } else { Some(here) };
        let radius = self.goal_radius(map);
        let weight = self.config.heuristic_weight;
        let keep_for = self.config.goal_distances_for;
        let distances = goal_distances(&mut self.distances, keep_for, map, margin, grid.contains(target));
        let way = start.and_then(|s| {
            let scratch = &mut self.scratch;
            let plan = match distances {
                Some(d) => {
                    d.aim(target, radius);
                    let plan =
                        grid.search_informed(scratch, s, target, radius, weight, Some(&|p| d.at(p, now)));
                    d.learn(scratch.learned().map(|(k, g)| (grid.centre(k), g)), now);
                    plan
                }
                None => grid.search_with(scratch, s, target, radius, weight),
            };
            self.expanded += self.scratch.expanded() as u64;
            let plan = plan.ok()?;
            Some(if s == here {
                Way { points: plan.points, length: plan.length }
            } else {
                let points = std::iter::once(here).chain(plan.points).collect();
                Way { points, length: plan.length + here.distance(s) }
            })
        });
        (way, grid)
    }

    /// The point `lookahead` m along the path beyond the robot's projection on it.
    fn ahead(&self, at: Point, lookahead: f64) -> Point {
        let path = &self.path;
        // The segment nearest the robot.
        let (mut seg, mut best) = (0, f64::INFINITY);
        for (i, w) in path.windows(2).enumerate() {
            let d = at.distance_to_segment(w[0], w[1]);
            if d < best {
                (seg, best) = (i, d);
            }
        }
        let (mut p, _) = at.project_on_segment(path[seg], path[seg + 1]);
        let mut left = lookahead;
        for &next in &path[seg + 1..] {
            let len = p.distance(next);
            if len >= left {
                return p.lerp(next, left / len);
            }
            left -= len;
            p = next;
        }
        *path.last().unwrap_or(&at)
    }
}

impl Strategy for Route {
    fn name(&self) -> &'static str {
        "route"
    }
    fn perceive(&mut self, p: &mut Period<'_>) {
        let (pose, target, now) = (p.pose, p.target, p.now);
        p.route_goal = self.subgoal(p.map_mut(), pose, target, now);
        self.goal = p.route_goal;
        if let Some(goal) = p.route_goal {
            p.bearing = pose.bearing_to(goal);
        }
    }
    fn report(&self, out: &mut Vec<(&'static str, String)>) {
        out.push((
            "route plans",
            format!(
                "{} ({} without a way, {} narrow; {} cells expanded)",
                self.plans, self.failures, self.narrow, self.expanded
            ),
        ));
    }
    fn beliefs(&self, b: &mut Beliefs) {
        b.route.extend_from_slice(&self.path);
        b.subgoal = self.goal;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::polyline_length;
    use crate::nav::echo_map::EchoMapConfig;
    use crate::robot::sonar::{COUNT, MAX_RANGE};

    #[test]
    fn the_route_goes_round_an_echo_and_replans_when_one_lands_on_it() {
        let mut map = EchoMap::new(EchoMapConfig::default());
        let mut route = Route::new(RouteConfig::default());
        let pose = OdomPose::default();
        let target = Point::new(5.0, 0.0);
        // Nothing sensed: straight at the target.
        let g = route.subgoal(&mut map, pose, target, 0.0).unwrap();
        assert!((g - Point::new(0.8, 0.0)).norm() < 0.06, "{g:?}");
        assert_eq!(route.plans, 1);
        // An echo dead ahead at 1.5 m: the way is blocked, so it is planned anew at once and
        // passes beside it.
        let mut s = [MAX_RANGE; COUNT];
        s[4] = 1.5;
        for k in 0..3 {
            map.update(pose, &s, 0.1 * k as f64);
        }
        let g = route.subgoal(&mut map, pose, target, 0.3).unwrap();
        assert_eq!(route.plans, 2, "replanned before the period was up");
        assert!(g.y.abs() > 0.05, "heads beside the echo: {g:?}");
        assert!(route.path().iter().all(|p| !map.near_obstacle(*p, ROBOT_RADIUS)));
    }

    #[test]
    fn a_far_target_is_planned_for_through_the_window_and_a_near_one_as_before() {
        // A target 60 m ahead, a wall of echoes 2 m ahead across the way from y = -3 to 1.
        let target = Point::new(60.0, 0.0);
        let mut map = EchoMap::new(EchoMapConfig { half_extent: 65.0, ..EchoMapConfig::default() });
        for j in -60..=20 {
            map.mark_obstacle(cell(40, j), 0.0);
        }
        let pose = OdomPose::default();
        let mut route = Route::new(RouteConfig::default());
        route.subgoal(&mut map, pose, target, 0.0).unwrap();
        let end = *route.path().last().unwrap();
        // Round the wall's upper end, ending on the window's edge 30 m ahead, not at the target.
        assert!(route.path().iter().any(|p| p.y > 1.0), "{:?}", route.path());
        assert!((end.x - 30.0).abs() < 0.1, "ends at the window's edge: {end:?}");
        assert!(route.path().iter().all(|p| p.x.abs() <= 30.0 + 1e-9 && p.y.abs() <= 30.0 + 1e-9));
        // The grid was clipped to the window: 30 m ahead and the margin behind.
        let g = route.grid.as_ref().unwrap();
        assert!((g.nx as f64 * g.res - 34.0).abs() < 0.1, "{} cells", g.nx);
        // A window holding the whole plan changes nothing: the same way as with no window.
        let near = Point::new(8.0, 0.0);
        let way = |window: f64| {
            let mut route = Route::new(RouteConfig { plan_window: window, ..RouteConfig::default() });
            route.subgoal(&mut map.clone(), pose, near, 0.0).unwrap();
            route.path().to_vec()
        };
        assert_eq!(way(30.0), way(f64::INFINITY));
        assert_eq!(*way(30.0).last().unwrap(), *way(12.0).last().unwrap(), "12 m holds 8 m + 4 m");
    }

    /// A map holding a wall of echo cells across the way from (0, 0.1) to (2, 0.1), in two
    /// parts offset like a chicane: cells of column 20 (x = 1.025 m) up to row 0 (y = 0.025 m),
    /// and of column 23 (x = 1.175 m) from row 4 (y = 0.225 m) on, each 3 m long. Between the
    /// two ends the robot's disc fits with 4–6 cm to spare, but every cell there lies within
    /// 2.24 cells (0.112 m, under the robot's radius) of an end: the usual plan must go round a
    /// wall (about 6 m further), the narrow one passes.
    fn chicane() -> EchoMap {
        let mut map = EchoMap::new(EchoMapConfig::default());
        for j in -60..=0 {
            map.mark_obstacle(cell(20, j), 0.0);
        }
        for j in 4..=64 {
            map.mark_obstacle(cell(23, j), 0.0);
        }
        map
    }

    /// The centre of the echo map's cell (i, j) counted from the one at the origin.
    fn cell(i: i32, j: i32) -> Point {
        Point::new(0.025 + 0.05 * i as f64, 0.025 + 0.05 * j as f64)
    }

    #[test]
    fn the_narrow_way_is_taken_only_when_going_round_costs_more_than_the_detour() {
        let (pose, target) =
            (OdomPose { position: Point::new(0.0, 0.1), ..Default::default() }, Point::new(2.0, 0.1));
        let clear_of_echoes = |route: &Route, map: &EchoMap, r: f64| {
            route
                .path()
                .windows(2)
                .all(|w| (0..=20).all(|s| !map.near_obstacle(w[0].lerp(w[1], s as f64 / 20.0), r)))
        };
        // The default: the chicane is passed, nearer than the robot's radius to an echo cell's
        // centre but farther than the narrow margin allows.
        let mut map = chicane();
        let mut route = Route::new(RouteConfig::default());
        route.subgoal(&mut map, pose, target, 0.0).unwrap();
        assert_eq!((route.plans, route.narrow, route.failures), (1, 1, 0));
        assert!(polyline_length(route.path()) < 2.3, "through the chicane: {:?}", route.path());
        assert!(!clear_of_echoes(&route, &map, ROBOT_RADIUS), "the usual plan could not pass here");
        assert!(clear_of_echoes(&route, &map, ROBOT_RADIUS - 0.02 - 0.005));
        // Its own margin decides when the way counts as blocked: not replanned before its time.
        route.subgoal(&mut map, pose, target, 0.5).unwrap();
        assert_eq!(route.plans, 1);

        // Without the narrow plan: round the end of a wall, beyond its 3 m.
        let mut map = chicane();
        let mut route = Route::new(RouteConfig { narrow_margin: None, ..RouteConfig::default() });
        route.subgoal(&mut map, pose, target, 0.0).unwrap();
        assert_eq!(route.narrow, 0);
        assert!(route.path().iter().any(|p| p.y.abs() > 3.0), "round a wall: {:?}", route.path());
        assert!(clear_of_echoes(&route, &map, ROBOT_RADIUS - 0.005));

        // Going round costs less than the detour allowed: the usual way, though longer.
        let mut map = chicane();
        let mut route = Route::new(RouteConfig { narrow_detour: 20.0, ..RouteConfig::default() });
        route.subgoal(&mut map, pose, target, 0.0).unwrap();
        assert_eq!(route.narrow, 0);
        assert!(polyline_length(route.path()) > 6.0);

        // The usual plan finds no way at all (a wall across the whole plan, but for the
        // chicane): the narrow one is taken.
        let mut map = chicane();
        for j in -200..=-60 {
            map.mark_obstacle(cell(20, j), 0.0);
        }
        for j in 64..=200 {
            map.mark_obstacle(cell(23, j), 0.0);
        }
        let mut route = Route::new(RouteConfig { narrow_detour: 20.0, ..RouteConfig::default() });
        route.subgoal(&mut map, pose, target, 0.0).unwrap();
        assert_eq!((route.narrow, route.failures), (1, 0));
    }
}
