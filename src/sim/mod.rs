//! The simulator: the paper's robot as a Rapier rigid body in a world built from a [`World`]
//! file, advanced with a fixed physics step, with plugins that run every control period.
//!
//! ```no_run
//! use neurofuzzy_nav::robot::WheelCommand;
//! use neurofuzzy_nav::sim::{ControlContext, SimConfig, Simulation};
//! use neurofuzzy_nav::ron_file::RonFile;
//! use neurofuzzy_nav::world::World;
//! let world = World::load("worlds/u_trap.ron".as_ref())?;
//! let mut sim = Simulation::new(&world, SimConfig::default())?;
//! // Any closure over the control context is a plugin: this one drives straight on.
//! let mut drive = |ctx: &mut ControlContext| *ctx.command = WheelCommand { left: 0.1, right: 0.1 };
//! let outcome = sim.run(&mut [&mut drive]);
//! println!("{outcome:?}");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod build;
mod contacts;
mod drive;
mod metrics;
mod noise;
mod plugin;
mod recorder;
mod robots;
mod sensing;
pub(crate) mod sonar;
mod step;
pub mod trajectory;

use rapier2d::prelude::*;

pub use metrics::{
    Contact, ContactWith, Fleet, HitCategory, MoverHit, Outcome, RING_VIEW_DEG, RobotMotion, RobotOutcome,
};
pub use plugin::{ControlContext, DriverPlugin, FleetPlugin, Plugin};
pub use recorder::{Recorder, Snapshot};

use crate::geometry::Point;
use crate::robot::noise::NoiseModel;
use crate::robot::{Odometry, RobotSpec, Sensors, WHEEL_BASE, WheelCommand};
use crate::telemetry::Telemetry;
use crate::world::World;
use crate::world::shapes::GeometryError;
use contacts::EventLog;

/// Collision groups: what sonars see (obstacles and movers), the robot, the target marker.
const OBSTACLES: Group = Group::GROUP_1;
const ROBOT: Group = Group::GROUP_2;
const TARGET: Group = Group::GROUP_3;

/// Tags in colliders' `user_data`: which world element a collider belongs to.
const TAG_OBSTACLE: u128 = 1 << 64;
const TAG_MOVER: u128 = 2 << 64;
const TAG_ROBOT: u128 = 4 << 64;

/// How far the wheel axes may lag the heading by default, rad ([`SimConfig::wheel_axes_tolerance`]).
pub const DEFAULT_WHEEL_AXES_TOLERANCE: f64 = 1e-3;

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
    /// How the sensors err; `None` takes the world's `noise:` section (exact sensing when it has
    /// none), `Some(NoiseModel::default())` is exact sensing whatever the world says.
    pub noise: Option<NoiseModel>,
    /// The noise model's levels times this (see [`NoiseModel::scaled`]). Default 1.
    pub noise_scale: f64,
    /// Seed of the sensors' random errors. The same world, settings and seed give the same
    /// trajectory, bit for bit. Default 0.
    pub seed: u64,
    /// How far the wheel joints' axes may lag the chassis heading, rad. Default
    /// [`DEFAULT_WHEEL_AXES_TOLERANCE`] (1 mrad): the joints are re-anchored only when the wheel
    /// targets change or the heading has turned more than this since they were anchored, which
    /// spares Rapier most of its per-step joint rebuild (the step's cost over Rapier's bare step
    /// falls from about 1.3 × to about 1.1–1.2 × in the benchmark worlds). `0`: re-anchored at
    /// the mid-step heading every step, the axes exact (docs/speed.md says what each costs and
    /// how far trajectories move between the two).
    pub wheel_axes_tolerance: f64,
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
            noise: None,
            noise_scale: 1.0,
            seed: 0,
            wheel_axes_tolerance: DEFAULT_WHEEL_AXES_TOLERANCE,
        }
    }
}

/// Why a simulation cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error("invalid world: {0}")]
    /// The world is not valid.
    World(#[from] crate::world::WorldError),
    #[error("obstacle geometry: {0}")]
    /// An obstacle has no usable geometry.
    Geometry(#[from] GeometryError),
    /// The sensor noise model has an unusable value.
    #[error(transparent)]
    Noise(#[from] crate::robot::noise::NoiseError),
    /// The physics step or the control period is unusable.
    #[error(
        "physics step must be finite and > 0 and the control period at least one step, got dt {dt} s, period {period} s"
    )]
    Timing {
        /// The physics step, s.
        dt: f64,
        /// The control period, s.
        period: f64,
    },
    /// The wheel axes' tolerance is negative or not finite.
    #[error("the wheel axes' tolerance must be finite and >= 0 rad, got {0}")]
    WheelAxesTolerance(f64),
}

/// Ground truth of the robot.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct RobotState {
    /// Position of the robot's centre, m.
    pub position: Point,
    /// Heading, rad, counter-clockwise from +x.
    pub heading: f64,
    /// Linear velocity, world frame, m/s.
    pub velocity: Point,
    /// Yaw rate, rad/s.
    pub yaw_rate: f64,
}

/// A running episode.
pub struct Simulation {
    world: World,
    config: SimConfig,
    physics: PhysicsWorld,
    /// The world's robots, in its order (one for a world of one).
    robots: Vec<robots::SimRobot>,
    movers: Vec<RigidBodyHandle>,
    events: EventLog,
    steps_per_control: u64,
    step: u64,
    time: f64,
    finished: Option<Outcome>,
    started: bool,
}

/// What the simulation lets plugins and loggers read. The accessors without an index read the
/// first robot (the only one of a one-robot world); those ending in `_of` read robot `i`.
impl Simulation {
    /// The world being simulated.
    pub fn world(&self) -> &World {
        &self.world
    }
    /// The settings.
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
    /// How many robots the world has.
    pub fn robot_count(&self) -> usize {
        self.robots.len()
    }
    /// Robot `i`'s name (`robot` in a one-robot world).
    pub fn robot_name(&self, i: usize) -> &str {
        &self.robots[i].name
    }
    /// Whether robot `i` has finished (reached its target, or stopped): it is no longer
    /// controlled and stands where it is, still an obstacle to the others.
    pub fn robot_finished(&self, i: usize) -> bool {
        self.robots[i].finish.is_some()
    }
    /// The sensor readings of the latest control period, as the robot's sensors reported them
    /// (with their noise, if any).
    pub fn sensors(&self) -> &Sensors {
        self.sensors_of(0)
    }
    /// Robot `i`'s readings of the latest control period.
    pub fn sensors_of(&self, i: usize) -> &Sensors {
        &self.robots[i].sensors
    }
    /// The sensors' stated error model, as a datasheet gives it (scaled by the noise scale),
    /// not the errors drawn: exact sensors have the default (all zero) model. Every robot's
    /// sensors share it (each draws its own errors).
    pub fn sensor_model(&self) -> &crate::robot::noise::NoiseModel {
        self.robots[0].noise.model()
    }
    /// The wheel command in force.
    pub fn command(&self) -> WheelCommand {
        self.command_of(0)
    }
    /// Robot `i`'s wheel command in force.
    pub fn command_of(&self, i: usize) -> WheelCommand {
        self.robots[i].command
    }
    /// What the controller published in the latest control period.
    pub fn telemetry(&self) -> &Telemetry {
        self.telemetry_of(0)
    }
    /// What robot `i`'s controller published in the latest control period.
    pub fn telemetry_of(&self, i: usize) -> &Telemetry {
        &self.robots[i].telemetry
    }
    /// The Rapier world, read-only (for loggers and tests that inspect the physics).
    pub fn physics(&self) -> &PhysicsWorld {
        &self.physics
    }
    /// The Rapier world, mutable: for benchmarks and experiments that need the bare physics
    /// (stepping it directly bypasses the drive, the movers and the metrics). The minimum
    /// clearance assumes obstacles move only as the world file says: one added or moved here
    /// may come closer unmeasured until the robot or a mover has moved enough to look again.
    pub fn physics_mut(&mut self) -> &mut PhysicsWorld {
        &mut self.physics
    }
    /// The outcome, once the episode has ended.
    pub fn outcome(&self) -> Option<&Outcome> {
        self.finished.as_ref()
    }

    /// Ground truth of the robot, from the rigid body.
    pub fn robot(&self) -> RobotState {
        self.robot_of(0)
    }

    /// Ground truth of robot `i`, from its rigid body.
    pub fn robot_of(&self, i: usize) -> RobotState {
        let b = &self.physics.bodies[self.robots[i].chassis];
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
        self.target_of(0)
    }

    /// Where robot `i`'s target is now.
    pub fn target_of(&self, i: usize) -> Point {
        let p = self.physics.bodies[self.robots[i].target_body].translation();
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
        self.odometry_of(0)
    }

    /// Robot `i`'s wheel speeds measured on its body.
    pub fn odometry_of(&self, i: usize) -> Odometry {
        let r = self.robot_of(i);
        let forward = r.velocity.x * r.heading.cos() + r.velocity.y * r.heading.sin();
        let spin = r.yaw_rate * WHEEL_BASE / 2.0;
        Odometry { left: forward - spin, right: forward + spin }
    }
}
