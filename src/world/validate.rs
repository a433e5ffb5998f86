//! Checks on a world: the values the parser checks field by field (for a world built in code,
//! which no parser saw), and what the parser cannot check (geometry, the robot and the target
//! clear of obstacles).

use super::shapes::{self, ConvexPart, GeometryError};
use super::{Motion, Obstacle, World};
use crate::geometry::Point;
use crate::robot::ROBOT_RADIUS;
use crate::ron_file::locate;
use crate::ron_file::{Finite, Positive};

/// Where in a world a value is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Place {
    /// The robot's start.
    Robot,
    /// The target.
    Target,
    /// An obstacle, by index.
    Obstacle(usize),
    /// A mover, by index.
    Mover(usize),
    /// The time limit.
    TimeLimit,
    /// The reach radius.
    ReachRadius,
    /// The expert path.
    ExpertPath,
    /// The reference path.
    ReferencePath,
    /// A robot of the `robots` list, by index.
    Robots(usize),
}

impl std::fmt::Display for Place {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Place::Robot => write!(f, "robot"),
            Place::Target => write!(f, "target"),
            Place::Obstacle(i) => write!(f, "obstacle {i}"),
            Place::Mover(i) => write!(f, "mover {i}"),
            Place::TimeLimit => write!(f, "time_limit"),
            Place::ReachRadius => write!(f, "reach_radius"),
            Place::ExpertPath => write!(f, "expert_path"),
            Place::ReferencePath => write!(f, "reference_path"),
            Place::Robots(i) => write!(f, "robots {i}"),
        }
    }
}

/// What is wrong with a world, and where.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WorldError {
    /// A value the parser would have rejected.
    #[error("{place}: {field}: {message}")]
    BadValue {
        /// Where the value is.
        place: Place,
        /// The field.
        field: &'static str,
        /// What is wrong.
        message: String,
    },
    /// An obstacle has no usable geometry.
    #[error("obstacle {index} ({kind}): {source}")]
    BadObstacle {
        /// Its index in the world file.
        index: usize,
        /// Its kind (Circle, Rect, Polygon, Polyline).
        kind: &'static str,
        /// What is wrong with its geometry.
        source: GeometryError,
    },
    /// A mover's shape has no usable geometry.
    #[error("mover {index}'s shape ({kind}): {source}")]
    BadMover {
        /// Its index in the world file.
        index: usize,
        /// Its kind (Circle, Rect, Polygon, Polyline).
        kind: &'static str,
        /// What is wrong with its geometry.
        source: GeometryError,
    },
    /// The robot starts overlapping an obstacle.
    #[error(
        "the robot starts inside obstacle {index} ({kind}): its disc of radius {ROBOT_RADIUS} m around {at} overlaps it (distance {distance:.3} m from the centre)"
    )]
    RobotInsideObstacle {
        /// Its index in the world file.
        index: usize,
        /// Its kind (Circle, Rect, Polygon, Polyline).
        kind: &'static str,
        /// The point, m.
        at: super::Point,
        /// The obstacle's distance from the robot's centre, m.
        distance: f64,
    },
    /// The robot starts overlapping a mover.
    #[error("the robot starts inside mover {index} ({kind}) at its position at t = 0")]
    RobotInsideMover {
        /// Its index in the world file.
        index: usize,
        /// Its kind (Circle, Rect, Polygon, Polyline).
        kind: &'static str,
    },
    /// The target lies inside an obstacle.
    #[error("the target is inside obstacle {index} ({kind}) at {at}: it can never be reached")]
    TargetInsideObstacle {
        /// Its index in the world file.
        index: usize,
        /// Its kind (Circle, Rect, Polygon, Polyline).
        kind: &'static str,
        /// The point, m.
        at: super::Point,
    },
    /// The sensor noise section has an unusable value.
    #[error(transparent)]
    BadNoise(crate::robot::noise::NoiseError),
    #[error("the expert path needs at least 2 points, found {0}")]
    /// An expert path of one point.
    ShortExpertPath(usize),
    /// What is wrong with one robot of the `robots` list (its start or target).
    #[error("robot {index} (`{name}`): {source}")]
    InRobot {
        /// Its index in the list.
        index: usize,
        /// Its name.
        name: String,
        /// What is wrong.
        source: Box<WorldError>,
    },
    /// Two robots of the list share a name.
    #[error("robot {index}: the name `{name}` is taken by robot {first}")]
    DuplicateRobotName {
        /// The second robot's index.
        index: usize,
        /// The first one's.
        first: usize,
        /// The name.
        name: String,
    },
    /// Two robots start overlapping.
    #[error(
        "robot {index} (`{name}`) starts {distance:.3} m from robot {other} (`{other_name}`): their discs (radius {ROBOT_RADIUS} m) overlap"
    )]
    RobotsOverlap {
        /// The later robot's index.
        index: usize,
        /// Its name.
        name: String,
        /// The earlier robot's index.
        other: usize,
        /// Its name.
        other_name: String,
        /// The distance between their centres, m.
        distance: f64,
    },
    /// A world built in code whose `robot` or `target` is not its first robot's.
    #[error(
        "a world with a `robots` list must have the first robot's start and target as `robot` and `target`"
    )]
    FirstRobotMismatch,
}

impl WorldError {
    /// Where in the world file's text the problem is written.
    pub fn locate(&self, text: &str) -> (usize, usize) {
        match self {
            WorldError::BadValue { place, .. } => match place {
                Place::Robot => locate::locate(text, "robot", None),
                Place::Target => locate::locate(text, "target", None),
                Place::Obstacle(i) => locate::locate(text, "obstacles", Some(*i)),
                Place::Mover(i) => locate::locate(text, "movers", Some(*i)),
                Place::TimeLimit => locate::locate(text, "time_limit", None),
                Place::ReachRadius => locate::locate(text, "reach_radius", None),
                Place::ExpertPath => locate::locate(text, "expert_path", None),
                Place::ReferencePath => locate::locate(text, "reference_path", None),
                Place::Robots(i) => locate::locate(text, "robots", Some(*i)),
            },
            WorldError::BadObstacle { index, .. } => locate::locate(text, "obstacles", Some(*index)),
            WorldError::BadMover { index, .. } => locate::locate(text, "movers", Some(*index)),
            WorldError::RobotInsideObstacle { .. } | WorldError::RobotInsideMover { .. } => {
                locate::locate(text, "robot", None)
            }
            WorldError::TargetInsideObstacle { .. } => locate::locate(text, "target", None),
            WorldError::ShortExpertPath(_) => locate::locate(text, "expert_path", None),
            WorldError::BadNoise(_) => locate::locate(text, "noise", None),
            WorldError::InRobot { index, .. }
            | WorldError::DuplicateRobotName { index, .. }
            | WorldError::RobotsOverlap { index, .. } => locate::locate(text, "robots", Some(*index)),
            WorldError::FirstRobotMismatch => locate::locate(text, "robots", Some(0)),
        }
    }
}

/// How far from the origin a world may reach, m. Rapier computes in single precision (f32): a
/// kilometre out it still resolves 0.06 mm, but about 10 km out a slow robot's step rounds away and
/// it cannot move at all.
pub const MAX_COORDINATE: f64 = 1000.0;
/// Fastest mover or target, m/s: 1 m per physics step at 100 Hz, beyond which contacts with it
/// are not resolved.
pub const MAX_SPEED: f64 = 100.0;
/// Longest episode a world may ask for, s (about 11.6 days of simulated time).
pub const MAX_TIME_LIMIT: f64 = 1e6;

/// `v` within `limit` (inclusive), or what is wrong.
fn within(v: f64, limit: f64, what: &str) -> Result<f64, String> {
    if v.abs() <= limit {
        Ok(v)
    } else {
        Err(format!("{v:?} is beyond the simulator's limit of {limit} {what}"))
    }
}

/// The checks the parser makes on each field, for a world that may not have been parsed, and
/// the simulator's limits.
fn check_values(world: &World) -> Result<(), WorldError> {
    let bad = |place: Place, field: &'static str| {
        move |message: String| WorldError::BadValue { place, field, message }
    };
    let points = |place: Place, field: &'static str, pts: &[Point], min: usize| -> Result<(), WorldError> {
        if pts.len() < min {
            return Err(bad(place, field)(format!("expected at least {min} points, found {}", pts.len())));
        }
        for p in pts {
            Finite::check(p.x).and(Finite::check(p.y)).map_err(bad(place, field))?;
            let far = "m from the origin (single-precision physics: move the world towards (0, 0))";
            within(p.x, MAX_COORDINATE, far)
                .and(within(p.y, MAX_COORDINATE, far))
                .map_err(bad(place, field))?;
        }
        Ok(())
    };
    let size = |v: f64| Positive::check(v).and_then(|v| within(v, 2.0 * MAX_COORDINATE, "m"));
    let speed = |v: f64| within(v, MAX_SPEED, "m/s");
    let shape = |place: Place, o: &Obstacle| -> Result<(), WorldError> {
        match o {
            Obstacle::Circle { center, radius } => {
                points(place, "center", &[*center], 1)?;
                size(*radius).map(drop).map_err(bad(place, "radius"))
            }
            Obstacle::Rect { center, size: (w, h), angle_deg } => {
                points(place, "center", &[*center], 1)?;
                size(*w).and(size(*h)).map_err(bad(place, "size"))?;
                Finite::check(*angle_deg).map(drop).map_err(bad(place, "angle_deg"))
            }
            Obstacle::Polygon { points: p } => points(place, "points", p, 3),
            Obstacle::Polyline { points: p, thickness } => {
                points(place, "points", p, 2)?;
                size(*thickness).map(drop).map_err(bad(place, "thickness"))
            }
        }
    };
    let motion = |place: Place, m: &Motion| -> Result<(), WorldError> {
        match m {
            Motion::Fixed(p) => points(place, "position", &[*p], 1),
            Motion::Path { points: p, speed: v, .. } => {
                points(place, "points", p, 2)?;
                Positive::check(*v).and_then(speed).map(drop).map_err(bad(place, "speed"))
            }
            Motion::Circle { center, radius, speed: v, start_deg } => {
                points(place, "center", &[*center], 1)?;
                size(*radius).map_err(bad(place, "radius"))?;
                Finite::check(*v).and_then(speed).map_err(bad(place, "speed"))?;
                Finite::check(*start_deg).map(drop).map_err(bad(place, "start_deg"))
            }
        }
    };
    points(Place::Robot, "position", &[world.robot.position], 1)?;
    Finite::check(world.robot.heading_deg).map_err(bad(Place::Robot, "heading_deg"))?;
    motion(Place::Target, &world.target)?;
    for (i, r) in world.robots.iter().enumerate() {
        points(Place::Robots(i), "position", &[r.position], 1)?;
        Finite::check(r.heading_deg).map_err(bad(Place::Robots(i), "heading_deg"))?;
        motion(Place::Robots(i), &r.target)?;
        if r.name.trim().is_empty() {
            return Err(bad(Place::Robots(i), "name")("a robot needs a name".into()));
        }
    }
    for (i, o) in world.obstacles.iter().enumerate() {
        shape(Place::Obstacle(i), o)?;
    }
    for (i, m) in world.movers.iter().enumerate() {
        shape(Place::Mover(i), &m.shape)?;
        motion(Place::Mover(i), &m.motion)?;
    }
    Positive::check(world.time_limit)
        .and_then(|t| within(t, MAX_TIME_LIMIT, "s"))
        .map_err(bad(Place::TimeLimit, "time_limit"))?;
    Positive::check(world.reach_radius).map_err(bad(Place::ReachRadius, "reach_radius"))?;
    points(Place::ExpertPath, "expert_path", &world.expert_path, 0)?;
    points(Place::ReferencePath, "reference_path", &world.reference_path, 0)?;
    world.noise.as_ref().map_or(Ok(()), |n| n.validate().map_err(WorldError::BadNoise))
}

pub(super) fn validate(world: &World) -> Result<(), WorldError> {
    check_values(world)?;
    let parts: Vec<(Vec<ConvexPart>, &Obstacle)> = world
        .obstacles
        .iter()
        .enumerate()
        .map(|(index, o)| {
            shapes::convex_parts(o).map(|p| (p, o)).map_err(|source| WorldError::BadObstacle {
                index,
                kind: o.kind(),
                source,
            })
        })
        .collect::<Result<_, _>>()?;
    if world.robots.is_empty() {
        check_robot(world, &parts, world.robot.position, &world.target)?;
    } else {
        let first = &world.robots[0];
        if world.robot != first.start() || world.target != first.target {
            return Err(WorldError::FirstRobotMismatch);
        }
        check_fleet(world, &parts)?;
    }
    if !world.expert_path.is_empty() && world.expert_path.len() < 2 {
        return Err(WorldError::ShortExpertPath(world.expert_path.len()));
    }
    Ok(())
}

/// The checks of one robot's start and target against the obstacles and movers.
fn check_robot(
    world: &World,
    parts: &[(Vec<ConvexPart>, &Obstacle)],
    start: Point,
    target: &Motion,
) -> Result<(), WorldError> {
    for (index, (p, o)) in parts.iter().enumerate() {
        let distance = shapes::distance_to(p, Default::default(), start);
        if distance < ROBOT_RADIUS {
            return Err(WorldError::RobotInsideObstacle { index, kind: o.kind(), at: start, distance });
        }
    }
    for (index, m) in world.movers.iter().enumerate() {
        let p = shapes::convex_parts(&m.shape).map_err(|source| WorldError::BadMover {
            index,
            kind: m.shape.kind(),
            source,
        })?;
        if shapes::distance_to(&p, m.motion.position(0.0), start) < ROBOT_RADIUS {
            return Err(WorldError::RobotInsideMover { index, kind: m.shape.kind() });
        }
    }
    for at in target.trace(0.05) {
        for (index, (p, o)) in parts.iter().enumerate() {
            if shapes::distance_to(p, Default::default(), at) == 0.0 {
                return Err(WorldError::TargetInsideObstacle { index, kind: o.kind(), at });
            }
        }
    }
    Ok(())
}

/// Every robot of a `robots` list: its own checks, then names and starts among each other.
fn check_fleet(world: &World, parts: &[(Vec<ConvexPart>, &Obstacle)]) -> Result<(), WorldError> {
    for (index, r) in world.robots.iter().enumerate() {
        check_robot(world, parts, r.position, &r.target).map_err(|e| WorldError::InRobot {
            index,
            name: r.name.clone(),
            source: Box::new(e),
        })?;
        for (other, o) in world.robots[..index].iter().enumerate() {
            if o.name == r.name {
                return Err(WorldError::DuplicateRobotName { index, first: other, name: r.name.clone() });
            }
            let distance = o.position.distance(r.position);
            if distance < 2.0 * ROBOT_RADIUS {
                return Err(WorldError::RobotsOverlap {
                    index,
                    name: r.name.clone(),
                    other,
                    other_name: o.name.clone(),
                    distance,
                });
            }
        }
    }
    Ok(())
}
