//! The environment itself, without Python: a suite's worlds, one episode at a time, stepped one
//! control period per action. The Python classes in `lib.rs` wrap it; the vector environment
//! steps many of them in parallel.

use std::path::Path;
use std::sync::Arc;

use neurofuzzy_nav::bench::suite::{Suite, SuiteError};
use neurofuzzy_nav::controllers::{self, Choice, ControllerError};
use neurofuzzy_nav::geometry::Point;
use neurofuzzy_nav::robot::noise::NoiseModel;
use neurofuzzy_nav::robot::{Driver, MAX_WHEEL_SPEED, RobotContext, WheelCommand};
use neurofuzzy_nav::ron_file::FileError;
use neurofuzzy_nav::sim::{Outcome, Plugin, SimConfig, SimError, Simulation};
use neurofuzzy_nav::telemetry::Telemetry;
use neurofuzzy_nav::world::World;

/// Length of an observation: nine sonar ranges, the target's distance and bearing, the speed and
/// the two wheel speeds.
pub const OBS_LEN: usize = 14;

/// Bound of an acceleration action, m/s²: from standstill to full speed (0.15 m/s) in one 0.1 s
/// period.
pub const MAX_ACCELERATION: f64 = 1.5;

/// Why an environment cannot be made or stepped. The Python classes raise these as `ValueError`
/// (or `FileNotFoundError` for a missing file) with this text.
#[derive(Debug, thiserror::Error)]
pub enum EnvError {
    /// A world or suite file cannot be read or is wrong (the text names file, line and column).
    #[error(transparent)]
    Suite(#[from] SuiteError),
    /// A world of the suite could not be read or generated.
    #[error("{}", located(id, message))]
    World {
        /// The world's file or name.
        id: String,
        /// Why.
        message: String,
    },
    /// The noise file cannot be read.
    #[error(transparent)]
    Noise(#[from] FileError),
    /// The simulation cannot be built from the world.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The expert or policy controller cannot be built.
    #[error(transparent)]
    Controller(#[from] ControllerError),
    /// The world or suite file does not exist.
    #[error("{}: no such file or directory", .0.display())]
    NotFound(std::path::PathBuf),
    /// An option has a value it cannot take.
    #[error("{0}")]
    Option(String),
    /// An action is not two finite numbers.
    #[error("{0}")]
    Action(String),
    /// `step` before `reset`, or after the episode ended.
    #[error("{0}")]
    State(&'static str),
}

/// A world's error, prefixed with the world unless it names it already (a file's error does).
fn located(id: &str, message: &str) -> String {
    if message.starts_with(id) { message.to_string() } else { format!("{id}: {message}") }
}

/// What an action is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ActionMode {
    /// The paper's two wheel accelerations, m/s², within ±[`MAX_ACCELERATION`]: the wheel-speed
    /// command becomes the previous one plus the acceleration times the period, within
    /// ±0.15 m/s.
    Accelerations,
    /// The two wheel-speed commands, m/s; the motors hold them within ±0.15 m/s.
    WheelSpeeds,
}

impl ActionMode {
    /// The mode a name gives.
    pub fn named(name: &str) -> Result<Self, EnvError> {
        match name {
            "accelerations" => Ok(ActionMode::Accelerations),
            "wheel_speeds" => Ok(ActionMode::WheelSpeeds),
            other => Err(EnvError::Option(format!(
                "action must be \"accelerations\" or \"wheel_speeds\", got {other:?}"
            ))),
        }
    }

    /// The bound of each component of an action.
    pub fn bound(self) -> f64 {
        match self {
            ActionMode::Accelerations => MAX_ACCELERATION,
            ActionMode::WheelSpeeds => MAX_WHEEL_SPEED,
        }
    }

    /// The command an action gives after `previous`, over a period of `dt` s.
    pub fn command(self, action: [f64; 2], previous: WheelCommand, dt: f64) -> WheelCommand {
        match self {
            ActionMode::WheelSpeeds => WheelCommand { left: action[0], right: action[1] },
            ActionMode::Accelerations => {
                let a = action.map(|a| a.clamp(-MAX_ACCELERATION, MAX_ACCELERATION));
                let v = |prev: f64, a: f64| (prev + a * dt).clamp(-MAX_WHEEL_SPEED, MAX_WHEEL_SPEED);
                WheelCommand { left: v(previous.left, a[0]), right: v(previous.right, a[1]) }
            }
        }
    }

    /// The action that gives `command` after `previous`: the command itself, or the
    /// accelerations that reach it in `dt`.
    pub fn action(self, command: WheelCommand, previous: WheelCommand, dt: f64) -> [f64; 2] {
        match self {
            ActionMode::WheelSpeeds => [command.left, command.right],
            ActionMode::Accelerations => {
                [(command.left - previous.left) / dt, (command.right - previous.right) / dt]
            }
        }
    }
}

/// The reward's weights (see `docs/python.md`).
#[derive(Clone, Debug, PartialEq)]
pub struct Reward {
    /// Per metre of progress towards the target (true distance).
    pub progress: f64,
    /// Once, at a contact (which ends the episode).
    pub contact: f64,
    /// Once, on reaching the target.
    pub reach: f64,
    /// Per second of simulated time.
    pub time: f64,
}

impl Default for Reward {
    fn default() -> Self {
        Reward { progress: 10.0, contact: 10.0, reach: 10.0, time: 0.1 }
    }
}

/// What every environment of a kind shares: the worlds, the simulator's settings, the action
/// mode, the reward, the expert.
pub struct Config {
    /// The suite's worlds, with their names.
    pub worlds: Vec<(String, World)>,
    /// The simulator's settings (the seed is each episode's).
    pub sim: SimConfig,
    /// What an action is.
    pub action: ActionMode,
    /// The reward's weights.
    pub reward: Reward,
    /// The controller whose action `info["expert_action"]` gives, if any.
    pub expert: Option<Choice>,
    /// Keep the robot's path for the raster.
    pub keep_trail: bool,
}

impl Config {
    /// The worlds of a world file or a suite (directory, manifest), with the noise model
    /// (`"off"`, `"typical"`, a RON file, or `None` for each world's own `noise:` section).
    pub fn load(path: &Path, noise: Option<&str>) -> Result<(Vec<(String, World)>, SimConfig), EnvError> {
        if !path.exists() {
            return Err(EnvError::NotFound(path.to_path_buf()));
        }
        let suite = Suite::load(path)?;
        let mut worlds = Vec::with_capacity(suite.worlds.len());
        for w in suite.worlds {
            let world = w.world.map_err(|message| EnvError::World { id: w.id.clone(), message })?;
            if world.robot_count() > 1 {
                let message = format!(
                    "has {} robots; the environment drives one (run worlds of several robots with `nfnav run` or `nfnav bench`)",
                    world.robot_count()
                );
                return Err(EnvError::World { id: w.id, message });
            }
            worlds.push((w.id, world));
        }
        let noise = noise.map(NoiseModel::named).transpose()?;
        // Gymnasium's episodes end at the first contact (terminated).
        let sim = SimConfig { noise, stop_at_contact: true, ..SimConfig::default() };
        // Each world is built once here, so that a bad one fails now, not at some reset.
        for (id, world) in &worlds {
            Simulation::new(world, sim.clone())
                .map_err(|e| EnvError::World { id: id.clone(), message: e.to_string() })?;
        }
        Ok((worlds, sim))
    }
}

/// One step's result.
#[derive(Clone, Debug, Default)]
pub struct StepResult {
    /// The reward.
    pub reward: f64,
    /// Reached the target or touched something.
    pub terminated: bool,
    /// The time limit ended the episode.
    pub truncated: bool,
}

/// An environment: one episode at a time of one of the config's worlds.
pub struct Env {
    /// The shared settings.
    pub cfg: Arc<Config>,
    sim: Option<Simulation>,
    /// The world index of the episode.
    pub world: usize,
    /// The episode's seed.
    pub seed: u64,
    /// Episodes begun (a policy rebuilds its controller when this changes).
    pub episode: u64,
    /// An identity, for policies bound to an environment.
    pub uid: u64,
    distance: f64,
    expert: Option<(Box<dyn Driver + Send>, Telemetry)>,
    /// The expert's action of this period (NaN without an expert).
    pub expert_action: [f64; 2],
    /// The robot's path this episode (with `keep_trail`).
    pub trail: Vec<Point>,
}

/// A fresh identity for an environment.
pub fn next_uid() -> u64 {
    use std::sync::atomic::{AtomicU64, Ordering};
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

/// The seed of the episode after one seeded `seed` (SplitMix64): an environment reset without a
/// seed, or reset automatically in a vector environment, continues this chain.
pub fn next_seed(seed: u64) -> u64 {
    let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Starts `driver` for an episode of `sim` as [`DriverPlugin`](neurofuzzy_nav::sim::DriverPlugin)
/// does: with the robot's datasheet (the sonars' stated errors, the control period).
pub fn start(driver: &mut dyn Driver, sim: &Simulation) {
    driver.on_start(&sim.datasheet());
}

/// Runs `driver` for this period on what the simulated robot has: what
/// [`DriverPlugin`](neurofuzzy_nav::sim::DriverPlugin) hands it (this period's readings, the
/// sonars' stated errors, the time, the period, the previous command). Returns the command it set.
pub fn drive(driver: &mut dyn Driver, telemetry: &mut Telemetry, sim: &Simulation) -> WheelCommand {
    let mut command = sim.command();
    let mut stop = false;
    telemetry.clear();
    driver.on_control(&mut RobotContext {
        sensors: sim.sensors(),
        sonar_noise: &sim.sensor_model().sonar,
        time: sim.time(),
        control_period: sim.control_dt(),
        command: &mut command,
        telemetry,
        stop: &mut stop,
    });
    command
}

impl Env {
    /// An environment with no episode yet.
    pub fn new(cfg: Arc<Config>) -> Self {
        Env {
            cfg,
            sim: None,
            world: 0,
            seed: 0,
            episode: 0,
            uid: next_uid(),
            distance: 0.0,
            expert: None,
            expert_action: [f64::NAN; 2],
            trail: Vec::new(),
        }
    }

    /// The running episode's simulation.
    pub fn sim(&self) -> Option<&Simulation> {
        self.sim.as_ref()
    }

    /// Starts an episode: the world `seed` picks (seed modulo the number of worlds), its sensor
    /// noise drawn from `seed`.
    pub fn reset(&mut self, seed: u64) -> Result<(), EnvError> {
        self.reset_in(seed, None)
    }

    /// Starts an episode in world `world` (the one `seed` picks when `None`), its sensor noise
    /// drawn from `seed`.
    pub fn reset_in(&mut self, seed: u64, world: Option<usize>) -> Result<(), EnvError> {
        let n = self.cfg.worlds.len();
        let world = match world {
            Some(w) if w < n => w,
            Some(w) => return Err(EnvError::Option(format!("world {w} of a suite of {n}"))),
            None => (seed % n as u64) as usize,
        };
        let config = SimConfig { seed, ..self.cfg.sim.clone() };
        let mut sim = Simulation::new(&self.cfg.worlds[world].1, config)?;
        sim.sense_period();
        self.distance = true_distance(&sim);
        self.expert = match &self.cfg.expert {
            Some(choice) => Some((controllers::build_send(choice)?, Telemetry::default())),
            None => None,
        };
        if let Some((driver, _)) = self.expert.as_mut() {
            start(driver.as_mut(), &sim);
        }
        self.trail.clear();
        if self.cfg.keep_trail {
            self.trail.push(sim.robot().position);
        }
        self.sim = Some(sim);
        self.world = world;
        self.seed = seed;
        self.episode += 1;
        self.update_expert();
        Ok(())
    }

    /// One control period under `action`.
    pub fn step(
        &mut self,
        action: [f64; 2],
        plugins: &mut [&mut dyn Plugin],
    ) -> Result<StepResult, EnvError> {
        if action.iter().any(|a| !a.is_finite()) {
            return Err(EnvError::Action(format!("the action must be finite, got {action:?}")));
        }
        let sim = self.sim.as_mut().ok_or(EnvError::State("step() before reset()"))?;
        if sim.outcome().is_some() {
            return Err(EnvError::State("the episode has ended: call reset()"));
        }
        let command = self.cfg.action.command(action, sim.command(), sim.control_dt());
        let t0 = sim.time();
        let running = sim.advance_period(command, plugins);
        let distance = true_distance(sim);
        sim.sense_period();
        if self.cfg.keep_trail {
            self.trail.push(sim.robot().position);
        }
        let w = &self.cfg.reward;
        let mut result = StepResult {
            reward: w.progress * (self.distance - distance) - w.time * (sim.time() - t0),
            ..StepResult::default()
        };
        self.distance = distance;
        if !running {
            let o = sim.outcome().expect("an ended episode has its outcome");
            let contact = o.collisions > 0;
            if o.reached {
                result.reward += w.reach;
            }
            if contact {
                result.reward -= w.contact;
            }
            result.terminated = o.reached || contact;
            result.truncated = !result.terminated;
        }
        self.update_expert();
        Ok(result)
    }

    /// The expert's action for this period, if there is an expert.
    fn update_expert(&mut self) {
        let (Some((driver, telemetry)), Some(sim)) = (self.expert.as_mut(), self.sim.as_ref()) else {
            return;
        };
        let previous = sim.command();
        let command = drive(driver.as_mut(), telemetry, sim);
        self.expert_action = self.cfg.action.action(command, previous, sim.control_dt());
    }

    /// The observation: this period's readings.
    pub fn observe(&self, out: &mut [f32]) {
        let Some(sim) = &self.sim else {
            out.fill(0.0);
            return;
        };
        let s = sim.sensors();
        for (o, r) in out.iter_mut().zip(s.sonar) {
            *o = r as f32;
        }
        out[9] = s.target.distance as f32;
        out[10] = s.target.bearing as f32;
        out[11] = s.odometry.speed() as f32;
        out[12] = s.odometry.left as f32;
        out[13] = s.odometry.right as f32;
    }

    /// The outcome, once the episode has ended.
    pub fn outcome(&self) -> Option<&Outcome> {
        self.sim.as_ref().and_then(|s| s.outcome())
    }

    /// The true distance to the target, m.
    pub fn distance(&self) -> f64 {
        self.distance
    }
}

fn true_distance(sim: &Simulation) -> f64 {
    sim.target_position().distance(sim.robot().position)
}
