//! What `run`, `plot` and `bench` share: the navigator's options, and one episode of a world.

use std::path::PathBuf;

use neurofuzzy_nav::controllers::{self, Choice};
use neurofuzzy_nav::nav::{MemoryConfig, NavigatorConfig, WheelSpeedModel};
use neurofuzzy_nav::robot::Driver;
use neurofuzzy_nav::robot::noise::NoiseModel;
use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::sim::{
    DEFAULT_WHEEL_AXES_TOLERANCE, FleetPlugin, Outcome, Plugin, SimConfig, Simulation,
};
use neurofuzzy_nav::world::World;

use super::choice::ControllerArgs;

#[derive(clap::Args, Clone)]
pub struct NavArgs {
    /// The controller: `paper` (default), `robust`, or a baseline: `bug2`, `vfh`, `dwa`, `apf`.
    #[arg(long, default_value = "paper", value_parser = controllers::names().collect::<Vec<_>>())]
    pub controller: String,
    /// The controller's settings as RON (robust and the baselines; their defaults otherwise).
    #[arg(long, value_name = "FILE.ron")]
    pub controller_config: Option<PathBuf>,
    /// Switch one of the robust navigator's strategies off (route, narrow, pursuit, stall,
    /// approach, retreat, graze, guard, dropout), or the paper's state memory on (memory);
    /// repeatable.
    #[arg(long, value_name = "STRATEGY", value_parser = neurofuzzy_nav::nav::RobustConfig::STRATEGIES)]
    pub without: Vec<String>,
    #[command(flatten)]
    pub fuzzy: ControllerArgs,
    /// Switch the state memory strategy off.
    #[arg(long)]
    pub no_memory: bool,
    /// How accelerations become wheel speeds: `relative` (v = r_s + a·gain, default) or
    /// `integrate` (v += a·dt).
    #[arg(long, default_value = "relative", value_parser = ["relative", "integrate"])]
    pub wheel_model: String,
    /// Gain of the relative model, s.
    #[arg(long, default_value_t = 1.0)]
    pub gain: f64,
    /// Assumed target direction in memory states 1/2, degrees.
    #[arg(long, default_value_t = MemoryConfig::default().virtual_bearing_deg)]
    pub virtual_bearing_deg: f64,
    /// Lowest wheel-speed command, m/s (negative: wheels may reverse).
    #[arg(long, default_value_t = NavigatorConfig::default().min_wheel_speed, allow_negative_numbers = true)]
    pub min_wheel_speed: f64,
    /// Control period, s.
    #[arg(long, default_value_t = SimConfig::default().control_period)]
    pub control_period: f64,
    /// Override the world's time limit, s.
    #[arg(long)]
    pub time_limit: Option<f64>,
    /// Sensor noise: `off` (exact sensors, even where the world has a `noise:` section),
    /// `typical` (the documented ultrasonic profile) or a noise RON file. Default: the world's
    /// `noise:` section, exact sensors if it has none.
    #[arg(long, value_name = "off|typical|FILE.ron")]
    pub noise: Option<String>,
    /// Multiply the noise levels by K (2: twice the typical profile).
    #[arg(long, value_name = "K", default_value_t = 1.0)]
    pub noise_scale: f64,
    /// Re-anchor the wheel joints only when the wheel targets change or the heading has turned
    /// more than this since (rad): the axes lag the heading by at most this. `0`: re-anchored
    /// every step (exact axes, a slower step, slightly different trajectories).
    #[arg(long, value_name = "RAD", allow_negative_numbers = true, default_value_t = DEFAULT_WHEEL_AXES_TOLERANCE)]
    pub wheel_axes_tolerance: f64,
}

impl NavArgs {
    /// What to build: the controller, its settings, the fuzzy controller and the paper
    /// navigator's options.
    pub fn choice(&self) -> Result<Choice, Box<dyn std::error::Error>> {
        let wheel_model = match self.wheel_model.as_str() {
            "integrate" => WheelSpeedModel::Integrate,
            _ => WheelSpeedModel::RelativeToCommonSpeed { gain: self.gain },
        };
        let memory = (!self.no_memory).then_some(MemoryConfig {
            virtual_bearing_deg: self.virtual_bearing_deg,
            ..MemoryConfig::default()
        });
        let paper = NavigatorConfig { wheel_model, memory, min_wheel_speed: self.min_wheel_speed };
        let choice = Choice {
            name: self.controller.clone(),
            fuzzy: self.fuzzy.controller()?,
            paper,
            without: self.without.clone(),
            config_file: self.controller_config.clone(),
        };
        // Built once here, so that a bad setting is reported before anything runs.
        controllers::build(&choice)?;
        Ok(choice)
    }

    /// A short name of these settings for benchmark summaries, e.g. `paper-tuned, all rules`.
    pub fn label(&self) -> String {
        let stem =
            |s: &str| std::path::Path::new(s).file_stem().and_then(|x| x.to_str()).unwrap_or(s).to_string();
        let fuzzy = format!("{}, {} rules", stem(&self.fuzzy.params), stem(&self.fuzzy.rules));
        let mut label = match self.controller.as_str() {
            "paper" => {
                let mut l = format!("paper ({fuzzy}");
                if self.no_memory {
                    l += ", no memory";
                }
                if self.wheel_model != "relative" {
                    l += &format!(", {}", self.wheel_model);
                }
                l + ")"
            }
            "robust" if self.without.is_empty() => format!("robust ({fuzzy})"),
            "robust" => format!("robust without {} ({fuzzy})", self.without.join(", ")),
            other => other.to_string(),
        };
        if let Some(f) = &self.controller_config {
            label += &format!(" [{}]", stem(&f.to_string_lossy()));
        }
        match (self.noise.as_deref(), self.noise_scale) {
            (None | Some("off"), _) => {}
            (Some(n), 1.0) => label += &format!(", noise {}", stem(n)),
            (Some(n), k) => label += &format!(", noise {} x{k}", stem(n)),
        }
        match self.wheel_axes_tolerance {
            t if t == DEFAULT_WHEEL_AXES_TOLERANCE => {}
            0.0 => label += ", exact wheel axes",
            t => label += &format!(", wheel axes within {t} rad"),
        }
        label
    }

    /// Every setting, for the records of a benchmark.
    pub fn settings(&self) -> serde_json::Value {
        serde_json::json!({
            "controller": self.controller,
            "controller_config": self.controller_config,
            "without": self.without,
            "params": self.fuzzy.params,
            "rules": self.fuzzy.rules,
            "memory": !self.no_memory,
            "wheel_model": self.wheel_model,
            "gain": self.gain,
            "virtual_bearing_deg": self.virtual_bearing_deg,
            "min_wheel_speed": self.min_wheel_speed,
            "control_period": self.control_period,
            "time_limit": self.time_limit,
            "noise": self.noise,
            "noise_scale": self.noise_scale,
            "wheel_axes_tolerance": self.wheel_axes_tolerance,
        })
    }

    /// The simulation's settings (the seed left at its default).
    pub fn sim_config(&self) -> Result<SimConfig, Box<dyn std::error::Error>> {
        let noise = self.noise.as_deref().map(NoiseModel::named).transpose()?;
        Ok(SimConfig {
            control_period: self.control_period,
            time_limit: self.time_limit,
            noise,
            noise_scale: self.noise_scale,
            wheel_axes_tolerance: self.wheel_axes_tolerance,
            ..SimConfig::default()
        })
    }
}

/// A world and a navigator: one episode.
#[derive(clap::Args, Clone)]
pub struct EpisodeArgs {
    /// The world file.
    pub world: PathBuf,
    /// Seed of the sensors' random errors (with `--noise` or a world's `noise:` section).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    #[command(flatten)]
    pub nav: NavArgs,
}

/// An episode that ran.
pub struct Episode {
    pub world: World,
    /// Each robot's controller, in the world's order.
    pub drivers: Vec<Box<dyn Driver + Send>>,
    pub outcome: Outcome,
}

/// The folder a world file's relative paths start from.
pub fn folder_of(path: &std::path::Path) -> &std::path::Path {
    path.parent().unwrap_or(std::path::Path::new("."))
}

/// The plugin that drives every robot of `world` (its controller, or each robot's own): a
/// [`FleetPlugin`], which for one robot is what a `DriverPlugin` of its controller is.
pub fn drivers_plugin(
    choice: &Choice,
    world: &World,
    world_dir: &std::path::Path,
) -> Result<Box<dyn Plugin + Send>, controllers::ControllerError> {
    Ok(Box::new(FleetPlugin(controllers::build_fleet(choice, world, world_dir)?)))
}

impl EpisodeArgs {
    /// The world file, loaded.
    pub fn load_world(&self) -> Result<World, Box<dyn std::error::Error>> {
        Ok(World::load(&self.world)?)
    }

    /// Runs the episode, with `extra` plugins (recorders, loggers) after the navigators.
    pub fn run(&self, extra: &mut [&mut dyn Plugin]) -> Result<Episode, Box<dyn std::error::Error>> {
        let world = self.load_world()?;
        let mut fleet =
            FleetPlugin(controllers::build_fleet(&self.nav.choice()?, &world, folder_of(&self.world))?);
        let config = SimConfig { seed: self.seed, ..self.nav.sim_config()? };
        let mut sim = Simulation::new(&world, config)?;
        let mut plugins: Vec<&mut dyn Plugin> = vec![&mut fleet];
        plugins.extend(extra.iter_mut().map(|p| &mut **p as &mut dyn Plugin));
        let outcome = sim.run(&mut plugins);
        drop(plugins);
        let drivers = fleet.0;
        Ok(Episode { world, drivers, outcome })
    }
}
