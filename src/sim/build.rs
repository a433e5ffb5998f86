//! Building the Rapier world of a [`World`]: static obstacles, kinematic movers and target, the
//! robot on its two wheel joints. One builder per kind of body.

use rapier2d::prelude::*;

use super::contacts::{EventLog, NearPairs};
use super::drive::Drive;
use super::metrics::MetricsRecorder;
use super::{OBSTACLES, ROBOT, SimConfig, SimError, Simulation, TAG_MOVER, TAG_OBSTACLE, TARGET, sonar};
use crate::robot::noise::{self, NoiseError};
use crate::robot::{ROBOT_RADIUS, RobotSpec};
use crate::robot::{Sensors, WheelCommand};
use crate::telemetry::Telemetry;
use crate::world::shapes::{self, GeometryError, vector};
use crate::world::{Obstacle, World};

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

/// The target: a kinematic marker that nothing collides with.
fn add_target(physics: &mut PhysicsWorld, world: &World) -> RigidBodyHandle {
    let body = physics.insert_body(
        RigidBodyBuilder::kinematic_position_based().translation(vector(world.target.position(0.0))),
    );
    let marker = ColliderBuilder::ball(0.05).sensor(true).collision_groups(InteractionGroups::new(
        TARGET,
        Group::NONE,
        InteractionTestMode::And,
    ));
    physics.insert_collider(marker, Some(body));
    body
}

/// The robot: a dynamic disc that never sleeps (a slow robot would), on its two wheel joints.
fn add_robot(
    physics: &mut PhysicsWorld,
    world: &World,
    spec: &RobotSpec,
    axes_tolerance: Option<f64>,
) -> (RigidBodyHandle, ColliderHandle, Drive) {
    let ground = physics.insert_body(RigidBodyBuilder::fixed());
    let chassis = physics.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(vector(world.robot.position))
            .rotation(crate::geometry::physics_angle(world.robot.heading_deg.to_radians()) as Real)
            .can_sleep(false)
            .ccd_enabled(true),
    );
    let collider = physics.insert_collider(
        ColliderBuilder::ball(ROBOT_RADIUS as Real)
            .mass(spec.mass as Real)
            .friction(0.3)
            .collision_groups(InteractionGroups::new(ROBOT, OBSTACLES, InteractionTestMode::And))
            .active_events(ActiveEvents::COLLISION_EVENTS),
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
        let target_body = add_target(&mut physics, world);
        let (chassis, robot_collider, drive) =
            add_robot(&mut physics, world, &config.robot, (tolerance > 0.0).then_some(tolerance));

        // The scale is checked as the levels it multiplies are.
        let scale = noise::check_non_negative(config.noise_scale).map_err(|message| NoiseError {
            field: "scale".into(),
            fault: None,
            message,
        })?;
        let noise = config.noise.clone().or_else(|| world.noise.clone()).unwrap_or_default().scaled(scale);
        noise.validate()?;
        let noise = super::noise::SensorNoise::new(noise, config.seed);
        let start = world.robot.position;
        let mut sim = Simulation {
            world: world.clone(),
            steps_per_control: ((period / dt).round() as u64).max(1),
            config,
            physics,
            chassis,
            robot_collider,
            drive,
            movers,
            target_body,
            events: EventLog::default(),
            near: NearPairs::default(),
            step: 0,
            time: 0.0,
            command: WheelCommand::default(),
            telemetry: Telemetry::default(),
            sensors: Sensors::default(),
            noise,
            metrics: MetricsRecorder::new(start, 0.0, 0.0, 0.0, 0.0),
            finished: None,
            stop_requested: false,
            started: false,
            sensed_at: None,
        };
        let d = sim.target_position().distance(start);
        let obstacle_speed = world.movers.iter().map(|m| m.motion.speed_bound()).fold(0.0, f64::max);
        sim.metrics = MetricsRecorder::new(start, d, sim.clearance(), obstacle_speed, sonar::MAX_RANGE);
        sim.sensors = sim.read_sensors();
        Ok(sim)
    }
}
