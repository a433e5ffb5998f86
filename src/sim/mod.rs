//! The simulator: the paper's robot as a Rapier rigid body in a world built from a [`World`]
//! file, advanced with a fixed physics step, with plugins that run every control period.
//!
//! ```no_run
//! use neurofuzzy_nav::sim::{ConstantSpeeds, SimConfig, Simulation, WheelCommand};
//! use neurofuzzy_nav::ron_file::RonFile;
//! use neurofuzzy_nav::world::World;
//! let world = World::load("worlds/u_trap.ron".as_ref())?;
//! let mut sim = Simulation::new(&world, SimConfig::default())?;
//! let mut drive = ConstantSpeeds(WheelCommand { left: 0.1, right: 0.1 });
//! let outcome = sim.run(&mut [&mut drive]);
//! println!("{outcome:?}");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod drive;
pub mod metrics;
pub mod plugin;
pub mod recorder;
pub mod sonar;

use std::sync::Mutex;

use rapier2d::parry::bounding_volume::{Aabb, BoundingVolume};
use rapier2d::prelude::*;

pub use crate::telemetry::{Channel, Telemetry};
pub use metrics::{Contact, ContactWith, Outcome};
pub use plugin::{ConstantSpeeds, ControlContext, Plugin, Scripted};
pub use recorder::{Recorder, Snapshot};
// The robot's inputs and outputs, which plugins read and write.
pub use crate::robot::io::{Odometry, Sensors, SonarGroups, TargetReading, WheelCommand};

use crate::robot::{ROBOT_RADIUS, RobotSpec, WHEEL_BASE};
use crate::world::geometry::{self, GeometryError, vector};
use crate::world::{Motion, Point, World, wrap_angle};
use drive::Drive;
use metrics::MetricsRecorder;

/// Collision groups: what sonars see (obstacles and movers), the robot, the target marker.
const OBSTACLES: Group = Group::GROUP_1;
const ROBOT: Group = Group::GROUP_2;
const TARGET: Group = Group::GROUP_3;

/// Tags in colliders' `user_data`: which world element a collider belongs to.
const TAG_OBSTACLE: u128 = 1 << 64;
const TAG_MOVER: u128 = 2 << 64;

/// Simulation settings. The paper gives neither a control period nor a physics step.
#[derive(Clone, Debug, PartialEq)]
pub struct SimConfig {
    /// Physics step, s. Default 0.01 (100 Hz).
    pub physics_dt: f64,
    /// Control period, s; rounded to a whole number of physics steps. Default 0.1 (10 Hz).
    pub control_period: f64,
    /// The robot's physical parameters.
    pub robot: RobotSpec,
    /// End the episode when the target is reached. Default true.
    pub stop_at_target: bool,
    /// End the episode at the robot's first contact (as BARN does). Default false: the paper's
    /// worlds are run to the end and every contact is counted.
    pub stop_at_contact: bool,
    /// Trapped ("dead cycle") when the best distance to the target has not improved during this
    /// long at the end of an unsuccessful episode, s. Default 120.
    pub dead_cycle_window: f64,
    /// Overrides the world's time limit, s.
    pub time_limit: Option<f64>,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            physics_dt: 0.01,
            control_period: 0.1,
            robot: RobotSpec::default(),
            stop_at_target: true,
            stop_at_contact: false,
            dead_cycle_window: 120.0,
            time_limit: None,
        }
    }
}

/// Why a simulation cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error("invalid world: {0}")]
    World(#[from] crate::world::WorldError),
    #[error("obstacle geometry: {0}")]
    Geometry(#[from] GeometryError),
    #[error(
        "physics step must be finite and > 0 and the control period at least one step, got dt {dt} s, period {period} s"
    )]
    Timing { dt: f64, period: f64 },
}

/// Ground truth of the robot.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct RobotState {
    pub position: Point,
    /// Heading, rad, counter-clockwise from +x.
    pub heading: f64,
    /// Linear velocity, world frame, m/s.
    pub velocity: Point,
    /// Yaw rate, rad/s.
    pub yaw_rate: f64,
}

/// Collects Rapier's collision events during a step.
#[derive(Default)]
struct EventLog(Mutex<Vec<CollisionEvent>>);

impl EventHandler for EventLog {
    fn handle_collision_event(
        &self,
        _: &RigidBodySet,
        _: &ColliderSet,
        event: CollisionEvent,
        _: Option<&ContactPair>,
    ) {
        if let Ok(mut v) = self.0.lock() {
            v.push(event);
        }
    }
    fn handle_contact_force_event(
        &self,
        _: Real,
        _: &RigidBodySet,
        _: &ColliderSet,
        _: &ContactPair,
        _: Real,
    ) {
    }
    fn handle_soft_body_tear_event(&self, _: &SoftBodySet, _: &SoftBodyTearEvent) {}
}

/// A running episode.
pub struct Simulation {
    world: World,
    config: SimConfig,
    physics: PhysicsWorld,
    chassis: RigidBodyHandle,
    robot_collider: ColliderHandle,
    drive: Drive,
    movers: Vec<RigidBodyHandle>,
    target_body: RigidBodyHandle,
    events: EventLog,
    steps_per_control: u64,
    step: u64,
    time: f64,
    command: WheelCommand,
    telemetry: Telemetry,
    sensors: Sensors,
    metrics: MetricsRecorder,
    finished: Option<Outcome>,
    stop_requested: bool,
    started: bool,
}

impl Simulation {
    /// Builds the Rapier world: static obstacles, kinematic movers and target, the robot with its
    /// two wheel joints.
    pub fn new(world: &World, config: SimConfig) -> Result<Self, SimError> {
        world.validate()?;
        let (dt, period) = (config.physics_dt, config.control_period);
        if !(dt.is_finite() && dt > 0.0 && period.is_finite() && period >= dt * 0.999) {
            return Err(SimError::Timing { dt, period });
        }
        let mut physics = PhysicsWorld::new();
        physics.gravity = Vector::ZERO;
        physics.integration_parameters.dt = dt as Real;

        let solid = |tag: u128| {
            move |c: ColliderBuilder| {
                c.collision_groups(InteractionGroups::new(OBSTACLES, ROBOT, InteractionTestMode::And))
                    .friction(0.3)
                    .user_data(tag)
            }
        };
        for (i, o) in world.obstacles.iter().enumerate() {
            let body = physics.insert_body(RigidBodyBuilder::fixed());
            for part in geometry::convex_parts(o)? {
                let c = solid(TAG_OBSTACLE | i as u128)(ColliderBuilder::new(part.shape).position(part.pose));
                physics.insert_collider(c, Some(body));
            }
        }
        let mut movers = Vec::new();
        for (i, m) in world.movers.iter().enumerate() {
            let start = vector(m.motion.position(0.0));
            let body = physics.insert_body(
                RigidBodyBuilder::kinematic_position_based().translation(start).soft_ccd_prediction(0.5),
            );
            for part in geometry::convex_parts(&m.shape)? {
                let c = solid(TAG_MOVER | i as u128)(ColliderBuilder::new(part.shape).position(part.pose));
                physics.insert_collider(c, Some(body));
            }
            movers.push(body);
        }
        let target_body = physics.insert_body(
            RigidBodyBuilder::kinematic_position_based().translation(vector(world.target.position(0.0))),
        );
        physics.insert_collider(
            ColliderBuilder::ball(0.05).sensor(true).collision_groups(InteractionGroups::new(
                TARGET,
                Group::NONE,
                InteractionTestMode::And,
            )),
            Some(target_body),
        );

        let ground = physics.insert_body(RigidBodyBuilder::fixed());
        let start = world.robot.position;
        let chassis = physics.insert_body(
            RigidBodyBuilder::dynamic()
                .translation(vector(start))
                .rotation(world.robot.heading_deg.to_radians() as Real)
                .can_sleep(false)
                .ccd_enabled(true),
        );
        let robot_collider = physics.insert_collider(
            ColliderBuilder::ball(ROBOT_RADIUS as Real)
                .mass(config.robot.mass as Real)
                .friction(0.3)
                .collision_groups(InteractionGroups::new(ROBOT, OBSTACLES, InteractionTestMode::And))
                .active_events(ActiveEvents::COLLISION_EVENTS),
            Some(chassis),
        );
        let drive = Drive::new(&mut physics, ground, chassis, &config.robot);

        let steps_per_control = ((period / dt).round() as u64).max(1);
        let mut sim = Simulation {
            world: world.clone(),
            config,
            physics,
            chassis,
            robot_collider,
            drive,
            movers,
            target_body,
            events: EventLog::default(),
            steps_per_control,
            step: 0,
            time: 0.0,
            command: WheelCommand::default(),
            telemetry: Telemetry::default(),
            sensors: Sensors::default(),
            metrics: MetricsRecorder::new(start, 0.0, 0.0),
            finished: None,
            stop_requested: false,
            started: false,
        };
        let d = sim.target_position().distance(start);
        sim.metrics = MetricsRecorder::new(start, d, sim.clearance());
        sim.sensors = sim.sense();
        Ok(sim)
    }

    pub fn world(&self) -> &World {
        &self.world
    }
    pub fn config(&self) -> &SimConfig {
        &self.config
    }
    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Physics steps taken.
    pub fn step_count(&self) -> u64 {
        self.step
    }
    /// Physics steps per control period.
    pub fn steps_per_control(&self) -> u64 {
        self.steps_per_control
    }
    /// The actual control period, s: a whole number of physics steps.
    pub fn control_dt(&self) -> f64 {
        self.steps_per_control as f64 * self.config.physics_dt
    }
    /// The sensor readings of the latest control period.
    pub fn sensors(&self) -> &Sensors {
        &self.sensors
    }
    /// The wheel command in force.
    pub fn command(&self) -> WheelCommand {
        self.command
    }
    /// What the controller published in the latest control period.
    pub fn telemetry(&self) -> &Telemetry {
        &self.telemetry
    }
    /// The Rapier world, read-only (for loggers and tests that inspect the physics).
    pub fn physics(&self) -> &PhysicsWorld {
        &self.physics
    }
    /// The Rapier world, mutable: for benchmarks and experiments that need the bare physics
    /// (stepping it directly bypasses the drive, the movers and the metrics).
    pub fn physics_mut(&mut self) -> &mut PhysicsWorld {
        &mut self.physics
    }
    /// The outcome, once the episode has ended.
    pub fn outcome(&self) -> Option<&Outcome> {
        self.finished.as_ref()
    }

    /// Ground truth of the robot, from the rigid body.
    pub fn robot(&self) -> RobotState {
        let b = &self.physics.bodies[self.chassis];
        let (p, v) = (b.translation(), b.linvel());
        RobotState {
            position: Point::new(p.x as f64, p.y as f64),
            heading: b.rotation().angle() as f64,
            velocity: Point::new(v.x as f64, v.y as f64),
            yaw_rate: b.angvel() as f64,
        }
    }

    /// Where the target is now.
    pub fn target_position(&self) -> Point {
        let p = self.physics.bodies[self.target_body].translation();
        Point::new(p.x as f64, p.y as f64)
    }

    /// Where each mover is now (its frame's origin).
    pub fn mover_positions(&self) -> impl Iterator<Item = Point> + '_ {
        self.movers.iter().map(|h| {
            let p = self.physics.bodies[*h].translation();
            Point::new(p.x as f64, p.y as f64)
        })
    }

    /// Wheel speeds measured on the body: the ground velocity at each wheel along the heading.
    pub fn odometry(&self) -> Odometry {
        let r = self.robot();
        let forward = r.velocity.x * r.heading.cos() + r.velocity.y * r.heading.sin();
        let spin = r.yaw_rate * WHEEL_BASE / 2.0;
        Odometry { left: forward - spin, right: forward + spin }
    }

    fn sonar_filter(&self) -> QueryFilter<'_> {
        QueryFilter::default()
            .groups(InteractionGroups::new(ROBOT, OBSTACLES, InteractionTestMode::And))
            .exclude_rigid_body(self.chassis)
    }

    /// Calls `f` with every collider the sonars can see whose bounding box meets `aabb`.
    /// Rapier's scene-query tree is built by the first physics step; before it, every collider is
    /// tested directly (same answers, only slower).
    fn for_each_visible(&self, aabb: Aabb, mut f: impl FnMut(&Collider)) {
        if self.step > 0 {
            let query = self.physics.query_pipeline_with_filter(self.sonar_filter());
            query.intersect_aabb_conservative(aabb).for_each(|(_, c)| f(c));
        } else {
            let filter = self.sonar_filter();
            for (h, c) in self.physics.colliders.iter() {
                if filter.test(&self.physics.bodies, h, c) && c.compute_aabb().intersects(&aabb) {
                    f(c);
                }
            }
        }
    }

    /// A fresh reading of every sensor.
    pub fn sense(&self) -> Sensors {
        let body = &self.physics.bodies[self.chassis];
        let rays = sonar::sonar_rays(body.translation(), body.rotation().angle());
        let sonar = rays.map(|ray| {
            let mut reading = sonar::Reading::default();
            self.for_each_visible(sonar::sector_aabb(&ray), |c| reading.add(&ray, c));
            reading.distance()
        });
        let r = self.robot();
        let t = self.target_position();
        let (dx, dy) = (t.x - r.position.x, t.y - r.position.y);
        let bearing = wrap_angle(dy.atan2(dx) - r.heading);
        Sensors {
            sonar,
            groups: SonarGroups::from_readings(&sonar),
            target: TargetReading { distance: dx.hypot(dy), bearing },
            odometry: self.odometry(),
        }
    }

    /// Distance between the robot's disc and the nearest obstacle or mover, m (negative when
    /// overlapping). Looks as far as the sonar range around the robot, and reports infinity when
    /// nothing is that close.
    pub fn clearance(&self) -> f64 {
        self.clearance_near(sonar::MAX_RANGE)
    }

    /// The clearance, looking first only as far as `guess` (a clearance expected nearby, e.g.
    /// last step's): exact all the same, and much cheaper among many obstacles.
    fn clearance_near(&self, guess: f64) -> f64 {
        let full = sonar::MAX_RANGE + ROBOT_RADIUS;
        let reach = (guess + ROBOT_RADIUS + 0.05).clamp(ROBOT_RADIUS, full);
        let nearest = self.nearest_within(reach);
        // Anything within `reach` of the centre overlaps the query box, so a nearest one found
        // within `reach` is the nearest of all; otherwise look as far as the sonars do.
        let nearest = if nearest <= reach || reach >= full { nearest } else { self.nearest_within(full) };
        nearest - ROBOT_RADIUS
    }

    /// Distance from the robot's centre to the nearest obstacle or mover whose bounding box
    /// overlaps the square of half-side `reach` around it (infinity if none).
    fn nearest_within(&self, reach: f64) -> f64 {
        let c = self.physics.bodies[self.chassis].translation();
        let r = reach as Real;
        let aabb = Aabb::new(c - Vector::splat(r), c + Vector::splat(r));
        let mut nearest = f64::INFINITY;
        self.for_each_visible(aabb, |co| {
            let d = co.shape().distance_to_point(co.position(), c, true) as f64;
            nearest = nearest.min(d);
        });
        nearest
    }

    fn time_limit(&self) -> f64 {
        self.config.time_limit.unwrap_or(self.world.time_limit)
    }

    /// Advances one physics step (running the control plugins first when a control period
    /// begins). Returns `false` once the episode has ended.
    pub fn step(&mut self, plugins: &mut [&mut dyn Plugin]) -> bool {
        if self.finished.is_some() {
            return false;
        }
        if !self.started {
            self.started = true;
            for p in plugins.iter_mut() {
                p.on_start(self);
            }
        }
        let dt = self.config.physics_dt;
        if self.step.is_multiple_of(self.steps_per_control) {
            self.sensors = self.sense();
            let mut command = self.command;
            let mut telemetry = std::mem::take(&mut self.telemetry);
            telemetry.clear();
            let mut stop = false;
            for p in plugins.iter_mut() {
                p.on_control(&mut ControlContext {
                    sim: self,
                    command: &mut command,
                    telemetry: &mut telemetry,
                    stop: &mut stop,
                });
            }
            self.command = command;
            self.telemetry = telemetry;
            self.stop_requested |= stop;
        }

        self.drive.apply(&mut self.physics, self.command, dt as Real);
        let next = self.time + dt;
        for (body, m) in self.movers.iter().zip(&self.world.movers) {
            set_kinematic(&mut self.physics, *body, &m.motion, next);
        }
        set_kinematic(&mut self.physics, self.target_body, &self.world.target, next);
        self.physics.step_with_events(&(), &self.events);
        self.step += 1;
        self.time = self.step as f64 * dt;
        self.record_contacts();

        let r = self.robot();
        let distance = self.target_position().distance(r.position);
        let clearance = self.clearance_near(self.metrics.last_clearance());
        self.metrics.update(self.time, r.position, distance, clearance);
        for p in plugins.iter_mut() {
            p.on_step(self);
        }

        let reached = distance <= self.world.reach_radius;
        if (reached && self.config.stop_at_target)
            || self.time >= self.time_limit() - 1e-9
            || self.stop_requested
            || (self.config.stop_at_contact && !self.metrics.contacts.is_empty())
        {
            let outcome = self.metrics.outcome(
                &self.world.name,
                reached,
                self.time,
                distance,
                self.config.dead_cycle_window,
            );
            for p in plugins.iter_mut() {
                p.on_finish(self, &outcome);
            }
            self.finished = Some(outcome);
            return false;
        }
        true
    }

    /// Runs the episode to its end and returns the outcome.
    pub fn run(&mut self, plugins: &mut [&mut dyn Plugin]) -> Outcome {
        while self.step(plugins) {}
        self.finished.clone().expect("the loop ends only when the episode has")
    }

    fn record_contacts(&mut self) {
        let events = match self.events.0.lock() {
            Ok(mut v) => std::mem::take(&mut *v),
            Err(_) => return,
        };
        for e in events {
            if let CollisionEvent::Started(a, b, _) = e {
                let other = if a == self.robot_collider {
                    b
                } else if b == self.robot_collider {
                    a
                } else {
                    continue;
                };
                let Some(co) = self.physics.colliders.get(other) else { continue };
                let tag = co.user_data;
                let index = (tag & u64::MAX as u128) as usize;
                let with = if tag & TAG_MOVER != 0 {
                    ContactWith::Mover(index)
                } else {
                    ContactWith::Obstacle(index)
                };
                let p = self.robot().position;
                self.metrics.contacts.push(Contact { time_s: self.time, with, robot_position: (p.x, p.y) });
            }
        }
    }
}

fn set_kinematic(physics: &mut PhysicsWorld, body: RigidBodyHandle, motion: &Motion, t: f64) {
    if let Some(b) = physics.bodies.get_mut(body) {
        b.set_next_kinematic_translation(vector(motion.position(t)));
    }
}
