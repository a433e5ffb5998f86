//! Worlds as data: the RON world file format, its validation, and the motions of targets and
//! moving obstacles. SI units throughout (m, s, m/s); angles in degrees in fields named `…_deg`,
//! counter-clockwise; points are `(x, y)` in the world frame.
//!
//! ```ron
//! World(
//!     name: "u_trap",
//!     robot: (position: (3.0, 10.0), heading_deg: 0.0),
//!     target: Fixed((17.0, 10.0)),
//!     obstacles: [
//!         Circle(center: (6.0, 4.0), radius: 0.5),
//!         Rect(center: (10.0, 10.0), size: (0.3, 6.0), angle_deg: 0.0),
//!         Polygon(points: [(1.0, 1.0), (2.0, 1.0), (1.5, 2.0)]),
//!         Polyline(points: [(8.0, 7.0), (12.0, 7.0), (12.0, 13.0)], thickness: 0.2),
//!     ],
//!     movers: [
//!         (shape: Circle(center: (0.0, 0.0), radius: 0.3),
//!          motion: Path(points: [(5.0, 2.0), (5.0, 8.0)], speed: 0.1, repeat: PingPong)),
//!     ],
//!     time_limit: 900.0,
//!     reach_radius: 0.2,
//! )
//! ```

mod checked;
mod file;
mod motion;
pub(crate) mod shapes;
mod validate;

use serde::{Deserialize, Serialize};

pub use motion::{Motion, Repeat};
pub use shapes::GeometryError;
pub use validate::{Place, WorldError};

use crate::geometry::Point;
use crate::ron_file::RonFile;
use checked::{at_least_three, at_least_two, finite, positive, positive_pair};

/// A static obstacle, or a mover's shape in the mover's own frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Obstacle {
    /// A disc.
    Circle {
        /// Centre, m.
        center: Point,
        #[serde(deserialize_with = "positive")]
        /// Radius, m.
        radius: f64,
    },
    /// A rectangle of `size` (width along its x, height along its y) rotated by `angle_deg`.
    Rect {
        /// Centre, m.
        center: Point,
        #[serde(deserialize_with = "positive_pair")]
        /// Width and height, m.
        size: (f64, f64),
        #[serde(default, deserialize_with = "finite")]
        /// Rotation, degrees counter-clockwise.
        angle_deg: f64,
    },
    /// A simple polygon (convex or not; non-convex ones are decomposed into convex parts).
    Polygon {
        #[serde(deserialize_with = "at_least_three")]
        /// The corners, in order, m.
        points: Vec<Point>,
    },
    /// A wall along the points, `thickness` wide, with rounded joints and ends.
    Polyline {
        #[serde(deserialize_with = "at_least_two")]
        /// The wall's centre line, m.
        points: Vec<Point>,
        #[serde(deserialize_with = "positive")]
        /// The wall's thickness, m.
        thickness: f64,
    },
}

impl Obstacle {
    /// The kind's name, as in world files.
    pub fn kind(&self) -> &'static str {
        match self {
            Obstacle::Circle { .. } => "Circle",
            Obstacle::Rect { .. } => "Rect",
            Obstacle::Polygon { .. } => "Polygon",
            Obstacle::Polyline { .. } => "Polyline",
        }
    }
}

/// A moving obstacle: a shape (in its own frame) carried along a motion, without rotating.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mover {
    /// The shape, in the mover's own frame.
    pub shape: Obstacle,
    /// How the mover's frame moves.
    pub motion: Motion,
}

/// Where the robot starts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotStart {
    /// The robot's centre, m.
    pub position: Point,
    /// Heading, degrees counter-clockwise from +x.
    #[serde(default, deserialize_with = "finite")]
    pub heading_deg: f64,
}

/// One robot of a world with several (`robots: [...]`): its name, start, target and, if it does
/// not use the run's, its own controller.
///
/// ```ron
/// (name: "north", position: (0.0, 3.0), heading_deg: -90.0, target: Fixed((0.0, -3.0)),
///  controller: Some("robust")),
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Robot", deny_unknown_fields)]
pub struct RobotEntry {
    /// The robot's name: its entity path in recordings, its line in summaries.
    pub name: String,
    /// The robot's centre at the start, m.
    pub position: Point,
    /// Heading at the start, degrees counter-clockwise from +x.
    #[serde(default, deserialize_with = "finite")]
    pub heading_deg: f64,
    /// Where its target is, and how it moves.
    pub target: Motion,
    /// Its controller by name (as `--controller` takes it); the run's when none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<String>,
    /// A RON file of its controller's settings, relative to the world file's folder.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller_config: Option<std::path::PathBuf>,
}

impl RobotEntry {
    /// Where it starts, as a one-robot world writes it.
    pub fn start(&self) -> RobotStart {
        RobotStart { position: self.position, heading_deg: self.heading_deg }
    }
}

/// A world: the robot's start, the target, obstacles, movers and the episode's limits. A world
/// of several robots lists them in `robots` and writes neither `robot` nor `target`; `robot` and
/// `target` are then its first robot's (so everything that looks at one robot sees that one).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "file::WorldFile", into = "file::WorldFile")]
pub struct World {
    /// The world's name.
    pub name: String,
    /// Where the robot starts (the first robot's start in a world of several).
    pub robot: RobotStart,
    /// Where the target is, and how it moves (the first robot's).
    pub target: Motion,
    /// The robots of a world of several, each with its start and target; empty for a world of
    /// one (`robot` and `target`).
    pub robots: Vec<RobotEntry>,
    /// Static obstacles.
    pub obstacles: Vec<Obstacle>,
    /// Moving obstacles.
    pub movers: Vec<Mover>,
    /// Episode length limit, s.
    pub time_limit: f64,
    /// The target counts as reached when the robot's centre is this close to it, m.
    pub reach_radius: f64,
    /// A demonstration path for supervised learning (Fig 10), if the world has one.
    pub expert_path: Vec<Point>,
    /// A published shortest path from the start to the target, if the world comes with one
    /// (BARN's `path_N.npy`): reported beside our planner's, never used to drive.
    pub reference_path: Vec<Point>,
    /// How the robot's sensors err in this world (none: exact sensing). A `--noise` option or
    /// [`crate::sim::SimConfig::noise`] overrides it.
    pub noise: Option<crate::robot::noise::NoiseModel>,
}

impl RonFile for World {
    /// One obstacle, mover or point list per line: worlds can have hundreds of obstacles.
    const LINE_DEPTH: usize = 2;

    /// A parsed world is validated, and a problem found is located in the text.
    fn check_parsed(&self, text: &str) -> Result<(), (usize, usize, String)> {
        self.validate().map_err(|e| {
            let (line, column) = e.locate(text);
            (line, column, e.to_string())
        })
    }
}

impl World {
    /// Every robot of the world, in order: the `robots` list, or the one robot of `robot` and
    /// `target` (named `robot`).
    pub fn robot_entries(&self) -> Vec<RobotEntry> {
        if !self.robots.is_empty() {
            return self.robots.clone();
        }
        vec![RobotEntry {
            name: "robot".into(),
            position: self.robot.position,
            heading_deg: self.robot.heading_deg,
            target: self.target.clone(),
            controller: None,
            controller_config: None,
        }]
    }

    /// How many robots the world has.
    pub fn robot_count(&self) -> usize {
        self.robots.len().max(1)
    }

    /// The world with robot `i` alone in it (its start and target as `robot` and `target`):
    /// what its own optimal path is planned on.
    pub fn robot_alone(&self, i: usize) -> World {
        let mut w = self.clone();
        if let Some(r) = self.robots.get(i) {
            (w.robot, w.target, w.robots) = (r.start(), r.target.clone(), Vec::new());
        }
        w
    }

    /// Checks what the parser cannot: shapes that make sense, a robot and a target that are not
    /// inside obstacles, movers that do not start on the robot.
    pub fn validate(&self) -> Result<(), WorldError> {
        validate::validate(self)
    }
}

/// A drawable outline of an obstacle: a line through `points` drawn `half_width` m either side
/// (0 for a hairline), closed for area shapes. Used by the Rerun logger and the SVG plots.
#[derive(Clone, Debug, PartialEq)]
pub struct Outline {
    /// The outline's points, m.
    pub points: Vec<Point>,
    /// Half the line's width, m.
    pub half_width: f64,
}

impl Obstacle {
    /// Outline in the obstacle's own frame, offset by `origin` (a mover's position).
    pub fn outline(&self, origin: Point) -> Outline {
        let at = |x: f64, y: f64| Point::new(origin.x + x, origin.y + y);
        match self {
            Obstacle::Circle { center, radius } => Outline {
                points: (0..=48)
                    .map(|i| {
                        let a = std::f64::consts::TAU * i as f64 / 48.0;
                        at(center.x + radius * a.cos(), center.y + radius * a.sin())
                    })
                    .collect(),
                half_width: 0.0,
            },
            Obstacle::Rect { center, size, angle_deg } => {
                let (s, c) = angle_deg.to_radians().sin_cos();
                let (hx, hy) = (size.0 / 2.0, size.1 / 2.0);
                let corner = |x: f64, y: f64| at(center.x + c * x - s * y, center.y + s * x + c * y);
                Outline {
                    points: vec![
                        corner(-hx, -hy),
                        corner(hx, -hy),
                        corner(hx, hy),
                        corner(-hx, hy),
                        corner(-hx, -hy),
                    ],
                    half_width: 0.0,
                }
            }
            Obstacle::Polygon { points } => {
                let mut p: Vec<Point> = points.iter().map(|p| at(p.x, p.y)).collect();
                p.push(p[0]);
                Outline { points: p, half_width: 0.0 }
            }
            Obstacle::Polyline { points, thickness } => {
                Outline { points: points.iter().map(|p| at(p.x, p.y)).collect(), half_width: thickness / 2.0 }
            }
        }
    }
}
