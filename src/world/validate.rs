//! Checks on a parsed world that the parser cannot make.

use super::geometry::{self, ConvexPart, GeometryError};
use super::{Obstacle, World, locate};
use crate::robot::ROBOT_RADIUS;

/// What is wrong with a world, and where.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WorldError {
    #[error("obstacle {index} ({kind}): {source}")]
    BadObstacle { index: usize, kind: &'static str, source: GeometryError },
    #[error("mover {index}'s shape ({kind}): {source}")]
    BadMover { index: usize, kind: &'static str, source: GeometryError },
    #[error(
        "the robot starts inside obstacle {index} ({kind}): its disc of radius {ROBOT_RADIUS} m around {at} overlaps it (distance {distance:.3} m from the centre)"
    )]
    RobotInsideObstacle { index: usize, kind: &'static str, at: super::Point, distance: f64 },
    #[error("the robot starts inside mover {index} ({kind}) at its position at t = 0")]
    RobotInsideMover { index: usize, kind: &'static str },
    #[error("the target is inside obstacle {index} ({kind}) at {at}: it can never be reached")]
    TargetInsideObstacle { index: usize, kind: &'static str, at: super::Point },
    #[error("the expert path needs at least 2 points, found {0}")]
    ShortExpertPath(usize),
}

impl WorldError {
    /// Where in the world file's text the problem is written.
    pub fn locate(&self, text: &str) -> (usize, usize) {
        match self {
            WorldError::BadObstacle { index, .. } => locate::locate(text, "obstacles", Some(*index)),
            WorldError::BadMover { index, .. } => locate::locate(text, "movers", Some(*index)),
            WorldError::RobotInsideObstacle { .. } | WorldError::RobotInsideMover { .. } => {
                locate::locate(text, "robot", None)
            }
            WorldError::TargetInsideObstacle { .. } => locate::locate(text, "target", None),
            WorldError::ShortExpertPath(_) => locate::locate(text, "expert_path", None),
        }
    }
}

pub(super) fn validate(world: &World) -> Result<(), WorldError> {
    let parts: Vec<(Vec<ConvexPart>, &Obstacle)> = world
        .obstacles
        .iter()
        .enumerate()
        .map(|(index, o)| {
            geometry::convex_parts(o).map(|p| (p, o)).map_err(|source| WorldError::BadObstacle {
                index,
                kind: o.kind(),
                source,
            })
        })
        .collect::<Result<_, _>>()?;
    let start = world.robot.position;
    for (index, (p, o)) in parts.iter().enumerate() {
        let distance = geometry::distance_to(p, Default::default(), start);
        if distance < ROBOT_RADIUS {
            return Err(WorldError::RobotInsideObstacle { index, kind: o.kind(), at: start, distance });
        }
    }
    for (index, m) in world.movers.iter().enumerate() {
        let p = geometry::convex_parts(&m.shape).map_err(|source| WorldError::BadMover {
            index,
            kind: m.shape.kind(),
            source,
        })?;
        if geometry::distance_to(&p, m.motion.position(0.0), start) < ROBOT_RADIUS {
            return Err(WorldError::RobotInsideMover { index, kind: m.shape.kind() });
        }
    }
    for at in world.target.trace(0.05) {
        for (index, (p, o)) in parts.iter().enumerate() {
            if geometry::distance_to(p, Default::default(), at) == 0.0 {
                return Err(WorldError::TargetInsideObstacle { index, kind: o.kind(), at });
            }
        }
    }
    if !world.expert_path.is_empty() && world.expert_path.len() < 2 {
        return Err(WorldError::ShortExpertPath(world.expert_path.len()));
    }
    Ok(())
}
