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

use serde::{Deserialize, Serialize};

use crate::nav::dead_reckoning::OdomPose;
use crate::nav::echo_map::EchoMap;
use crate::robot::ROBOT_RADIUS;
use crate::world::Point;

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
    /// The success disc the route leads into, m (the target's reach radius is not sensed).
    pub goal_radius: f64,
}

impl Default for RouteConfig {
    fn default() -> Self {
        RouteConfig { replan_every: 1.0, lookahead: 0.8, margin: 0.0, plan_margin: 4.0, goal_radius: 0.1 }
    }
}

/// The route's state.
#[derive(Clone, Debug, Default)]
pub struct Route {
    config: RouteConfig,
    path: Vec<Point>,
    /// The grid of the latest plan, to keep the point ahead in sight.
    grid: Option<crate::planner::OccupancyGrid>,
    planned_at: f64,
    /// Plans made, and plans that found no way.
    pub plans: u64,
    /// Plans that found no way (the map was cleared).
    pub failures: u64,
}

impl Route {
    /// A route that plans on the first call.
    pub fn new(config: RouteConfig) -> Self {
        Route { config, planned_at: f64::NEG_INFINITY, ..Default::default() }
    }

    /// The planned way, odometry frame.
    pub fn path(&self) -> &[Point] {
        &self.path
    }

    /// Whether an echo now lies on the way ahead: its next `CHECK_AHEAD` m, beyond the robot's
    /// own surroundings (which planning takes as free).
    fn blocked(&self, map: &EchoMap, from: Point) -> bool {
        const CHECK_AHEAD: f64 = 3.0;
        let clear = ROBOT_RADIUS + self.config.margin * 0.5;
        let skip = ROBOT_RADIUS + self.config.margin;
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
            let inflate = ROBOT_RADIUS + self.config.margin;
            let grid = map.planning_grid(here, target, inflate, self.config.plan_margin);
            // The robot may stand within the inflation of an echo: the way starts by leaving it
            // for the nearest free cell (away from the echo), not through it.
            let start =
                if grid.blocked_at(here) { grid.nearest_free(here, 2.0 * inflate) } else { Some(here) };
            let plan = start
                .map(|s| (s, grid.clone().search(s, target, self.config.goal_radius.max(map.config().cell))));
            self.grid = Some(grid);
            match plan {
                Some((s, Ok(plan))) => {
                    self.path = if s == here {
                        plan.points
                    } else {
                        std::iter::once(here).chain(plan.points).collect()
                    };
                }
                _ => {
                    self.failures += 1;
                    self.path.clear();
                    map.clear();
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

#[cfg(test)]
mod tests {
    use super::*;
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
}
