//! A world as its file writes it: either one robot (`robot` and `target`) or a list of them
//! (`robots`), read into a [`World`] whose `robot` and `target` are always its first robot's.

use serde::{Deserialize, Serialize};

use super::checked::positive;
use super::{Motion, Mover, Obstacle, RobotEntry, RobotStart, World};
use crate::geometry::Point;

/// The fields of a world file, in the file's order.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "World")]
pub(super) struct WorldFile {
    name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    robot: Option<RobotStart>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    target: Option<Motion>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    robots: Vec<RobotEntry>,
    #[serde(default)]
    obstacles: Vec<Obstacle>,
    #[serde(default)]
    movers: Vec<Mover>,
    #[serde(default = "default_time_limit", deserialize_with = "positive")]
    time_limit: f64,
    #[serde(default = "default_reach_radius", deserialize_with = "positive")]
    reach_radius: f64,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    expert_path: Vec<Point>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    reference_path: Vec<Point>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    noise: Option<crate::robot::noise::NoiseModel>,
}

fn default_time_limit() -> f64 {
    900.0
}

fn default_reach_radius() -> f64 {
    0.2
}

impl TryFrom<WorldFile> for World {
    type Error = String;

    fn try_from(f: WorldFile) -> Result<World, String> {
        let (robot, target) = match (f.robot, f.target, f.robots.first()) {
            (Some(robot), Some(target), None) => (robot, target),
            (None, None, Some(first)) => (first.start(), first.target.clone()),
            (_, _, Some(_)) => {
                return Err("a world with a `robots` list gives each robot's start and target there: \
                     leave out `robot` and `target`"
                    .into());
            }
            (None, _, None) => return Err("missing field `robot` (or a `robots` list)".into()),
            (_, None, None) => return Err("missing field `target`".into()),
        };
        Ok(World {
            name: f.name,
            robot,
            target,
            robots: f.robots,
            obstacles: f.obstacles,
            movers: f.movers,
            time_limit: f.time_limit,
            reach_radius: f.reach_radius,
            expert_path: f.expert_path,
            reference_path: f.reference_path,
            noise: f.noise,
        })
    }
}

impl From<World> for WorldFile {
    fn from(w: World) -> WorldFile {
        let one = w.robots.is_empty();
        WorldFile {
            name: w.name,
            robot: one.then_some(w.robot),
            target: one.then_some(w.target),
            robots: w.robots,
            obstacles: w.obstacles,
            movers: w.movers,
            time_limit: w.time_limit,
            reach_radius: w.reach_radius,
            expert_path: w.expert_path,
            reference_path: w.reference_path,
            noise: w.noise,
        }
    }
}
