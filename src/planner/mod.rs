//! The shortest collision-free path of the robot's disc through a world's static obstacles: the
//! yardstick of the benchmarks (path ratio, BARN score) and the generators' solvability check.
//!
//! Lazy Theta* (an any-angle A*) on an occupancy grid: a cell is blocked when its centre is
//! closer than the robot's radius to an obstacle, so the grid is the obstacles inflated by the
//! robot, and a path through free cells is one the robot's centre can follow. Any-angle moves are
//! checked cell by cell along the segment, so the path is not bent to the grid's eight
//! directions. The goal is the success disc (the target's reach radius), not the target point:
//! a robot has succeeded once its centre is in the disc, so that is what the shortest path
//! reaches. Movers are ignored (the static part of a world).

mod grid;

pub(crate) use grid::{OccupancyGrid, SearchScratch};

use crate::geometry::Point;
use crate::robot::ROBOT_RADIUS;
use crate::world::shapes::{self, vector};
use crate::world::{Motion, World};

/// How the planner discretises a world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlannerConfig {
    /// Grid cell size, m (at most 5 cm for the benchmarks' figures).
    pub resolution: f64,
    /// Clearance kept on top of the robot's radius, m.
    pub clearance: f64,
    /// Free space around the world's obstacles, start and target that paths may use, m.
    pub margin: f64,
    /// Largest grid; a larger world is planned on coarser cells (the plan says which).
    pub max_cells: usize,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        PlannerConfig { resolution: 0.05, clearance: 0.0, margin: 1.0, max_cells: 8_000_000 }
    }
}

/// A shortest path from the robot's start into the target's success disc.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Start, corners, and the point where the path enters the success disc.
    pub points: Vec<Point>,
    /// Length of the path, m (a search towards a target off its grid adds the straight line
    /// from the path's end at the grid's edge to the success disc).
    pub length: f64,
    /// The cell size it was planned on, m.
    pub resolution: f64,
}

/// Why there is no optimal path.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum PlanError {
    #[error("the target moves: there is no single optimal path")]
    /// The target moves.
    MovingTarget,
    #[error("no collision-free path for the robot's disc from the start to the target")]
    /// No path for the robot's disc.
    NoPath,
    #[error("obstacle geometry: {0}")]
    /// An obstacle has no usable geometry.
    Geometry(#[from] shapes::GeometryError),
}

/// Each robot's shortest path length, m, in the world's order: the robot of a one-robot world,
/// or each of a `robots` list planned alone (the others left out). The first robot without a
/// path (or with a moving target) ends the search with its error.
pub fn robots_shortest_lengths(world: &World, config: &PlannerConfig) -> Result<Vec<f64>, PlanError> {
    if world.robot_count() == 1 {
        return shortest_path(world, config).map(|p| vec![p.length]);
    }
    (0..world.robot_count()).map(|i| shortest_path(&world.robot_alone(i), config).map(|p| p.length)).collect()
}

/// The shortest path of the robot's disc from `world`'s start into its success disc.
pub fn shortest_path(world: &World, config: &PlannerConfig) -> Result<Plan, PlanError> {
    let Motion::Fixed(target) = world.target else { return Err(PlanError::MovingTarget) };
    let grid = inflated_obstacles(world, target, config)?;
    grid.search(world.robot.position, target, world.reach_radius)
}

/// The occupancy grid of a world's obstacles inflated by the robot's radius (and the clearance).
fn inflated_obstacles(
    world: &World,
    target: Point,
    config: &PlannerConfig,
) -> Result<OccupancyGrid, PlanError> {
    let inflate = ROBOT_RADIUS + config.clearance;
    let parts: Vec<_> = world
        .obstacles
        .iter()
        .map(shapes::convex_parts)
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .flatten()
        .collect();
    let (mut lo, mut hi) = (world.robot.position, world.robot.position);
    let mut grow = |p: Point| {
        (lo.x, lo.y, hi.x, hi.y) = (lo.x.min(p.x), lo.y.min(p.y), hi.x.max(p.x), hi.y.max(p.y));
    };
    grow(target);
    let boxes: Vec<_> = parts.iter().map(|p| p.shape.compute_aabb(&p.pose)).collect();
    for b in &boxes {
        grow(Point::new(b.mins.x as f64, b.mins.y as f64));
        grow(Point::new(b.maxs.x as f64, b.maxs.y as f64));
    }
    let m = config.margin.max(inflate);
    let (origin, size) =
        (Point::new(lo.x - m, lo.y - m), Point::new(hi.x - lo.x + 2.0 * m, hi.y - lo.y + 2.0 * m));
    let mut res = config.resolution;
    while (size.x / res).ceil() * (size.y / res).ceil() > config.max_cells as f64 {
        res *= 2.0;
    }
    let (nx, ny) = ((size.x / res).ceil() as usize, (size.y / res).ceil() as usize);
    let mut grid = OccupancyGrid::new(origin, res, nx, ny);
    for (part, b) in parts.iter().zip(&boxes) {
        let (i0, j0) = grid.cell_floor(b.mins.x as f64 - inflate, b.mins.y as f64 - inflate);
        let (i1, j1) = grid.cell_floor(b.maxs.x as f64 + inflate, b.maxs.y as f64 + inflate);
        for j in j0..=j1 {
            for i in i0..=i1 {
                let k = j * nx + i;
                if !grid.blocked[k] {
                    let c = vector(grid.centre(k));
                    grid.blocked[k] = (part.shape.distance_to_point(&part.pose, c, true) as f64) < inflate;
                }
            }
        }
    }
    Ok(grid)
}
