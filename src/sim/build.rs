//! Building the Rapier world of a [`World`]: static obstacles, kinematic movers and target, the
//! robot on its two wheel joints. One builder per kind of body.

use rapier2d::prelude::*;

use super::contacts::{EventLog, NearPairs};
use super::drive::Drive;
use super::metrics::MetricsRecorder;
use super::robots::{SimRobot, noise_seed};
use super::{
    OBSTACLES, ROBOT, SimConfig, SimError, Simulation, TAG_MOVER, TAG_OBSTACLE, TAG_ROBOT, TARGET, sonar,
};
use crate::robot::noise::{self, NoiseError};
use crate::robot::{ROBOT_RADIUS, RobotSpec};
use crate::robot::{Sensors, WheelCommand};
use crate::telemetry::Telemetry;
use crate::world::shapes::{self, GeometryError, vector};
use crate::world::{Motion, Obstacle, RobotEntry, World};

/// What the sonars see and the robot bumps into, tagged with the world element it belongs to.
fn solid(part: shapes::ConvexPart, tag: u128) -> ColliderBuilder {
    ColliderBuilder::new(part.shape)
        .position(part.pose)
        .collision_groups(InteractionGroups::new(OBSTACLES, ROBOT, InteractionTestMode::And))
        .friction(0.3)
        .user_data(tag)
}

/// One fixed body per obstacle, a collider per convex part.
fn add_obstacles(physics: &mut PhysicsWorld, obstacles: &[Obstacle]) -> Result<(), GeometryError> {
    for (i, o) in obstacles.iter().enumerate() {
        let body = physics.insert_body(RigidBodyBuilder::fixed());
        for part in shapes::convex_parts(o)? {
            physics.insert_collider(solid(part, TAG_OBSTACLE | i as u128), Some(body));
        }
    }
    Ok(())
}

/// One kinematic body per mover, at its position at t = 0.
fn add_movers(physics: &mut PhysicsWorld, world: &World) -> Result<Vec<RigidBodyHandle>, GeometryError> {
    world
        .movers
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let start = vector(m.motion.position(0.0));
            // Soft CCD keeps a fast mover from passing through the robot between two steps.
            let body = physics.insert_body(
                RigidBodyBuilder::kinematic_position_based().translation(start).soft_ccd_prediction(0.5),
            );
            for part in shapes::convex_parts(&m.shape)? {
                physics.insert_collider(solid(part, TAG_MOVER | i as u128), Some(body));
            }
            Ok(body)
        })
        .collect()
}

/// A target: a kinematic marker that nothing collides with.
fn add_target(physics: &mut PhysicsWorld, target: &Motion) -> RigidBodyHandle {
    let body = physics
        .insert_body(RigidBodyBuilder::kinematic_position_based().translation(vector(target.position(0.0))));
    let marker = ColliderBuilder::ball(0.05).sensor(true).collision_groups(InteractionGroups::new(
        TARGET,
        Group::NONE,
        InteractionTestMode::And,
    ));
    physics.insert_collider(marker, Some(body));
    body
}

/// A robot: a dynamic disc that never sleeps (a slow robot would), on its two wheel joints.
/// Among several robots each is also an obstacle to the others: their sonars see it and they
/// bump into it (robot `index`'s tag).
fn add_robot(
    physics: &mut PhysicsWorld,
    start: &RobotEntry,
    spec: &RobotSpec,
    axes_tolerance: Option<f64>,
    fleet: Option<usize>,
) -> (RigidBodyHandle, ColliderHandle, Drive) {
    let ground = physics.insert_body(RigidBodyBuilder::fixed());
    let chassis = physics.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(vector(start.position))
            .rotation(crate::geometry::physics_angle(start.heading_deg.to_radians()) as Real)
            .can_sleep(false)
            .ccd_enabled(true),
    );
    let groups = match fleet {
        None => InteractionGroups::new(ROBOT, OBSTACLES, InteractionTestMode::And),
        Some(_) => InteractionGroups::new(ROBOT | OBSTACLES, ROBOT | OBSTACLES, InteractionTestMode::And),
    };
    let collider = physics.insert_collider(
        ColliderBuilder::ball(ROBOT_RADIUS as Real)
            .mass(spec.mass as Real)
            .friction(0.3)
            .collision_groups(groups)
            .active_events(ActiveEvents::COLLISION_EVENTS)
            .user_data(fleet.map_or(0, |i| TAG_ROBOT | i as u128)),
        Some(chassis),
    );
    let drive = Drive::new(physics, ground, chassis, spec, axes_tolerance);
    (chassis, collider, drive)
}

impl Simulation {
    /// Builds the Rapier world: static obstacles, kinematic movers and target, the robot with its
    /// two wheel joints. The world is validated first, whether it was parsed or built in code.
    pub fn new(world: &World, config: SimConfig) -> Result<Self, SimError> {
        world.validate()?;
        let (dt, period) = (config.physics_dt, config.control_period);
        if !(dt.is_finite() && dt > 0.0 && period.is_finite() && period >= dt * 0.999) {
            return Err(SimError::Timing { dt, period });
        }
        let tolerance = config.wheel_axes_tolerance;
        if !(tolerance.is_finite() && tolerance >= 0.0) {
            return Err(SimError::WheelAxesTolerance(tolerance));
        }
        let mut physics = PhysicsWorld::new();
        physics.gravity = Vector::ZERO;
        physics.integration_parameters.dt = dt as Real;
        add_obstacles(&mut physics, &world.obstacles)?;
        let movers = add_movers(&mut physics, world)?;

        // The scale is checked as the levels it multiplies are.
        let scale = noise::check_non_negative(config.noise_scale).map_err(|message| NoiseError {
            field: "scale".into(),
            fault: None,
            message,
        })?;
        let noise = config.noise.clone().or_else(|| world.noise.clone()).unwrap_or_default().scaled(scale);
        noise.validate()?;
        let entries = world.robot_entries();
        let fleet = entries.len() > 1;
        let axes = (tolerance > 0.0).then_some(tolerance);
        let robots = entries
            .iter()
            .enumerate()
            .map(|(i, entry)| {
                // Each robot's target, then its body: a one-robot world builds what it always has.
                let target_body = add_target(&mut physics, &entry.target);
                let (chassis, collider, drive) =
                    add_robot(&mut physics, entry, &config.robot, axes, fleet.then_some(i));
                SimRobot {
                    name: entry.name.clone(),
                    chassis,
                    collider,
                    drive,
                    target_body,
                    target: entry.target.clone(),
                    near: NearPairs::default(),
                    command: WheelCommand::default(),
                    telemetry: Telemetry::default(),
                    sensors: Sensors::default(),
                    noise: super::noise::SensorNoise::new(noise.clone(), noise_seed(config.seed, i)),
                    metrics: MetricsRecorder::new(entry.position, 0.0, 0.0, 0.0, 0.0),
                    stop_requested: false,
                    sensed_at: None,
                    finish: None,
                }
            })
            .collect();
        let mut sim = Simulation {
            world: world.clone(),
            steps_per_control: ((period / dt).round() as u64).max(1),
            config,
            physics,
            robots,
            movers,
            events: EventLog::default(),
            step: 0,
            time: 0.0,
            finished: None,
            started: false,
        };
        // Other robots are obstacles that move; their speed bounds how fast a clearance shrinks.
        let mut obstacle_speed = world.movers.iter().map(|m| m.motion.speed_bound()).fold(0.0, f64::max);
        if fleet {
            obstacle_speed = obstacle_speed.max(FLEET_SPEED_BOUND);
        }
        for (i, entry) in entries.iter().enumerate() {
            let d = sim.target_of(i).distance(entry.position);
            let clearance = sim.clearance_of(i);
            sim.robots[i].metrics =
                MetricsRecorder::new(entry.position, d, clearance, obstacle_speed, sonar::MAX_RANGE);
            sim.robots[i].sensors = sim.read_sensors(i);
        }
        Ok(sim)
    }
}

/// How fast another robot may move, m/s, for the clearance's bound: twice the top wheel speed,
/// which a robot pushed by another does not reach.
const FLEET_SPEED_BOUND: f64 = 2.0 * crate::robot::MAX_WHEEL_SPEED;
