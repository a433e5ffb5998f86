//! Seeded world generators for the benchmark suites: cellular-automaton clutter like BARN's,
//! U/V/spiral traps, perfect mazes, fields crossed by movers, DynaBARN-like fields of movers on
//! smooth random paths, and office floor plans.
//!
//! A world is a pure function of the generator's parameters, the seed and the world's index:
//! the random numbers come from ChaCha8 (seeded from the seed, one stream per index), which gives
//! the same sequence on every machine, so a suite of generated worlds is identical everywhere.
//! Every world returned is valid ([`World::validate`]) and solvable: the planner finds a path
//! for the robot's disc from the start into the success disc (the movers aside). A draw that is
//! not solvable is discarded and the generator draws again from the same stream.
//!
//! The time limit follows BARN's: its 100 s are about 17.5 times the optimal time of its mean
//! optimal path (11.4 m at the Jackal's 2 m/s), so a generated world allows 17.5 times the
//! optimal path's time at our top speed (0.15 m/s), rounded up to 10 s.

mod clutter;
mod crossing;
mod dynamic;
mod fleet;
mod maze;
mod office;
mod traps;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

pub use clutter::ClutterParams;
pub use crossing::CrossingParams;
pub use dynamic::{DynamicParams, Level};
pub use fleet::{CorridorParams, SwapParams, WarehouseParams};
pub use maze::MazeParams;
pub use office::OfficeParams;
pub use traps::TrapParams;

use crate::geometry::Point;
use crate::planner::{self, PlanError, PlannerConfig};
use crate::robot::MAX_WHEEL_SPEED;
use crate::world::World;

/// A kind of generated world with its parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Kind {
    /// Cellular-automaton clutter like BARN's.
    Clutter(ClutterParams),
    /// U-, V- and spiral-shaped traps.
    Traps(TrapParams),
    /// Perfect mazes.
    Maze(MazeParams),
    /// Fields crossed by movers.
    Crossing(CrossingParams),
    /// Open fields of movers on smooth random paths (DynaBARN's recipe), at a level.
    Dynamic(DynamicParams),
    /// Office floor plans: rooms, doors, furniture.
    Office(OfficeParams),
    /// Robots on a circle swapping to the antipodal points.
    Swap(SwapParams),
    /// Two groups of robots passing each other in a corridor.
    Corridor(CorridorParams),
    /// Robots with random goals among warehouse shelving.
    Warehouse(WarehouseParams),
}

impl Kind {
    /// The kind's name, as on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            Kind::Clutter(_) => "clutter",
            Kind::Traps(_) => "traps",
            Kind::Maze(_) => "maze",
            Kind::Crossing(_) => "crossing",
            Kind::Dynamic(_) => "dynamic",
            Kind::Office(_) => "office",
            Kind::Swap(_) => "swap",
            Kind::Corridor(_) => "corridor",
            Kind::Warehouse(_) => "warehouse",
        }
    }

    /// The number of robots of a kind of several (`swap`, `warehouse`: all; `corridor`: each
    /// group), none for the others.
    pub fn robots_mut(&mut self) -> Option<&mut u32> {
        match self {
            Kind::Swap(p) => Some(&mut p.robots),
            Kind::Corridor(p) => Some(&mut p.per_side),
            Kind::Warehouse(p) => Some(&mut p.robots),
            _ => None,
        }
    }

    /// The generated worlds' names begin with this: the kind's name, with the level for
    /// dynamic fields (`dynamic_hard_1_007`).
    pub fn stem(&self) -> String {
        match self {
            Kind::Dynamic(p) => format!("dynamic_{}", p.level.name()),
            Kind::Swap(p) => format!("swap{}", p.robots),
            Kind::Corridor(p) => format!("corridor{}x2", p.per_side),
            Kind::Warehouse(p) => format!("warehouse{}", p.robots),
            _ => self.name().to_string(),
        }
    }

    /// The kind with its default parameters, by name.
    pub fn default_named(name: &str) -> Option<Kind> {
        Some(match name {
            "clutter" => Kind::Clutter(ClutterParams::default()),
            "traps" => Kind::Traps(TrapParams::default()),
            "maze" => Kind::Maze(MazeParams::default()),
            "crossing" => Kind::Crossing(CrossingParams::default()),
            "dynamic" => Kind::Dynamic(DynamicParams::default()),
            "office" => Kind::Office(OfficeParams::default()),
            "swap" => Kind::Swap(SwapParams::default()),
            "corridor" => Kind::Corridor(CorridorParams::default()),
            "warehouse" => Kind::Warehouse(WarehouseParams::default()),
            _ => return None,
        })
    }

    /// The kinds' names, as on the command line.
    pub const NAMES: [&'static str; 9] =
        ["clutter", "traps", "maze", "crossing", "dynamic", "office", "swap", "corridor", "warehouse"];
}

/// An inclusive range `(low, high)` a parameter is drawn from (uniformly); `(v, v)` fixes it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Span(pub f64, pub f64);

impl Span {
    pub(crate) fn draw(self, rng: &mut ChaCha8Rng) -> f64 {
        if self.1 > self.0 { rng.random_range(self.0..=self.1) } else { self.0 }
    }
    fn check(self, what: &'static str) -> Result<(), GenerateError> {
        if self.0.is_finite() && self.1.is_finite() && self.0 <= self.1 {
            Ok(())
        } else {
            Err(GenerateError::BadParameter {
                what,
                why: format!("({}, {}) is not a range low ≤ high", self.0, self.1),
            })
        }
    }
}

/// An inclusive range of whole numbers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Count(pub u32, pub u32);

impl Count {
    pub(crate) fn draw(self, rng: &mut ChaCha8Rng) -> u32 {
        if self.1 > self.0 { rng.random_range(self.0..=self.1) } else { self.0 }
    }
    fn check(self, what: &'static str) -> Result<(), GenerateError> {
        if self.0 <= self.1 {
            Ok(())
        } else {
            Err(GenerateError::BadParameter {
                what,
                why: format!("({}, {}) is not a range low ≤ high", self.0, self.1),
            })
        }
    }
}

/// Why no world could be generated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GenerateError {
    /// A parameter is out of its range.
    #[error("parameter `{what}`: {why}")]
    BadParameter {
        /// The parameter.
        what: &'static str,
        /// What is wrong with it.
        why: String,
    },
    #[error("no solvable world in {0} draws: the parameters leave no way through")]
    /// No draw gave a solvable world.
    Unsolvable(u32),
}

/// Draws per world before giving up.
const MAX_DRAWS: u32 = 200;

/// Planner resolution used for the solvability check and the time limit, m.
const PLAN_RESOLUTION: f64 = 0.05;

/// The `index`-th world of the suite of `kind` seeded with `seed`.
pub fn generate(kind: &Kind, seed: u64, index: u32) -> Result<World, GenerateError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index as u64);
    let name = format!("{}_{seed}_{index:03}", kind.stem());
    let planner = PlannerConfig { resolution: PLAN_RESOLUTION, ..PlannerConfig::default() };
    for _ in 0..MAX_DRAWS {
        let mut world = match kind {
            Kind::Clutter(p) => p.draw(&mut rng)?,
            Kind::Traps(p) => p.draw(&mut rng)?,
            Kind::Maze(p) => p.draw(&mut rng)?,
            Kind::Crossing(p) => p.draw(&mut rng)?,
            Kind::Dynamic(p) => p.draw(&mut rng)?,
            Kind::Office(p) => p.draw(&mut rng)?,
            Kind::Swap(p) => p.draw(&mut rng)?,
            Kind::Corridor(p) => p.draw(&mut rng)?,
            Kind::Warehouse(p) => p.draw(&mut rng)?,
        };
        world.name = name.clone();
        round_world(&mut world);
        if world.validate().is_err() {
            continue;
        }
        // Every robot's way must exist (the others aside); the time limit follows the longest.
        match planner::robots_shortest_lengths(&world, &planner) {
            Ok(lengths) => {
                world.time_limit = time_limit_for(lengths.into_iter().fold(0.0, f64::max));
                return Ok(world);
            }
            Err(PlanError::NoPath) | Err(PlanError::Geometry(_)) => continue,
            Err(PlanError::MovingTarget) => return Ok(world),
        }
    }
    Err(GenerateError::Unsolvable(MAX_DRAWS))
}

/// The time limit for a world whose optimal path is `optimal` m long (the module's rule).
pub fn time_limit_for(optimal: f64) -> f64 {
    let t = 17.5 * optimal / MAX_WHEEL_SPEED;
    ((t / 10.0).ceil() * 10.0).max(60.0)
}

/// Millimetres are plenty and keep the files short and readable.
fn round(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}

fn round_point(p: &mut Point) {
    (p.x, p.y) = (round(p.x), round(p.y));
}

fn round_world(w: &mut World) {
    use crate::world::{Motion, Obstacle};
    let round_obstacle = |o: &mut Obstacle| match o {
        Obstacle::Circle { center, radius } => {
            round_point(center);
            *radius = round(*radius);
        }
        Obstacle::Rect { center, size, angle_deg } => {
            round_point(center);
            *size = (round(size.0), round(size.1));
            *angle_deg = round(*angle_deg);
        }
        Obstacle::Polygon { points } | Obstacle::Polyline { points, .. } => {
            points.iter_mut().for_each(round_point)
        }
    };
    let round_motion = |m: &mut Motion| match m {
        Motion::Fixed(p) => round_point(p),
        Motion::Path { points, speed, .. } => {
            points.iter_mut().for_each(round_point);
            *speed = round(*speed);
        }
        Motion::Circle { center, .. } => round_point(center),
    };
    round_point(&mut w.robot.position);
    w.robot.heading_deg = round(w.robot.heading_deg);
    round_motion(&mut w.target);
    for r in &mut w.robots {
        round_point(&mut r.position);
        r.heading_deg = round(r.heading_deg);
        round_motion(&mut r.target);
    }
    w.obstacles.iter_mut().for_each(round_obstacle);
    for m in &mut w.movers {
        round_obstacle(&mut m.shape);
        round_motion(&mut m.motion);
    }
}

/// A closed rectangular arena of `width` × `height` with its lower-left corner at the origin,
/// walls `thickness` thick centred on the border.
pub(crate) fn arena(width: f64, height: f64, thickness: f64) -> crate::world::Obstacle {
    crate::world::Obstacle::Polyline {
        points: vec![
            Point::new(0.0, 0.0),
            Point::new(width, 0.0),
            Point::new(width, height),
            Point::new(0.0, height),
            Point::new(0.0, 0.0),
        ],
        thickness,
    }
}

/// A world with the defaults every generator shares (time limit set later).
pub(crate) fn world(start: Point, heading_deg: f64, target: Point, reach_radius: f64) -> World {
    World {
        name: String::new(),
        robot: crate::world::RobotStart { position: start, heading_deg },
        target: crate::world::Motion::Fixed(target),
        robots: Vec::new(),
        obstacles: Vec::new(),
        movers: Vec::new(),
        time_limit: 900.0,
        reach_radius,
        expert_path: Vec::new(),
        reference_path: Vec::new(),
        noise: None,
    }
}

/// The check every kind makes of its `reach_radius`.
pub(crate) fn check_reach_radius(r: f64) -> Result<(), GenerateError> {
    if r.is_finite() && r > 0.0 {
        Ok(())
    } else {
        Err(GenerateError::BadParameter {
            what: "reach_radius",
            why: "must be a finite number greater than 0".into(),
        })
    }
}

/// A square arena of side `l` walled in, with the start `margin` m from its left wall and the
/// target as far from its right one, each at a random height within `band` (shares of `l`), the
/// robot facing the target: the frame of the traps and crossing worlds. Returns the world, the
/// start and the target.
pub(crate) fn across_arena(
    rng: &mut ChaCha8Rng,
    l: f64,
    margin: f64,
    band: (f64, f64),
    reach_radius: f64,
) -> (World, Point, Point) {
    let start = Point::new(margin, rng.random_range(band.0 * l..band.1 * l));
    let target = Point::new(l - margin, rng.random_range(band.0 * l..band.1 * l));
    let heading = (target.y - start.y).atan2(target.x - start.x).to_degrees();
    let mut w = world(start, heading, target, reach_radius);
    w.obstacles.push(arena(l, l, 0.2));
    (w, start, target)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spans_and_counts_draw_within_their_bounds() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for _ in 0..1000 {
            let v = Span(0.5, 1.5).draw(&mut rng);
            assert!((0.5..=1.5).contains(&v));
            let n = Count(2, 4).draw(&mut rng);
            assert!((2..=4).contains(&n));
        }
        assert_eq!(Span(0.7, 0.7).draw(&mut rng), 0.7);
        assert!(Span(2.0, 1.0).check("x").is_err());
    }

    #[test]
    fn time_limit_rule() {
        // BARN's mean optimal path, 11.4 m: 1330.0 s (BARN's own 100 s at 2 m/s scale to 1333 s).
        assert_eq!(time_limit_for(11.4), 1330.0);
        assert_eq!(time_limit_for(0.1), 60.0);
    }
}
