//! `nfnav run WORLD.ron`: one headless episode and its summary.

use std::path::PathBuf;

use neurofuzzy_nav::nav::{MemoryConfig, Navigator, NavigatorConfig, WheelSpeedModel};
use neurofuzzy_nav::rerun_log::{self, RerunLogger};
use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::sim::{Outcome, Plugin, Recorder, SimConfig, Simulation};
use neurofuzzy_nav::world::World;

use super::CliResult;
use super::choice::ControllerArgs;

#[derive(clap::Args, Clone)]
pub struct NavArgs {
    #[command(flatten)]
    pub controller: ControllerArgs,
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
}

impl NavArgs {
    pub fn navigator(&self) -> Result<Navigator, Box<dyn std::error::Error>> {
        let wheel_model = match self.wheel_model.as_str() {
            "integrate" => WheelSpeedModel::Integrate,
            _ => WheelSpeedModel::RelativeToCommonSpeed { gain: self.gain },
        };
        let memory = (!self.no_memory).then_some(MemoryConfig {
            virtual_bearing_deg: self.virtual_bearing_deg,
            ..MemoryConfig::default()
        });
        let config = NavigatorConfig { wheel_model, memory, min_wheel_speed: self.min_wheel_speed };
        Ok(Navigator::new(self.controller.controller()?, config))
    }

    /// A short name of these settings for benchmark summaries, e.g. `paper-tuned, all rules`.
    pub fn label(&self) -> String {
        let stem =
            |s: &str| std::path::Path::new(s).file_stem().and_then(|x| x.to_str()).unwrap_or(s).to_string();
        let mut label = format!("{}, {} rules", stem(&self.controller.params), stem(&self.controller.rules));
        if self.no_memory {
            label += ", no memory";
        }
        if self.wheel_model != "relative" {
            label += &format!(", {}", self.wheel_model);
        }
        label
    }

    /// Every setting, for the records of a benchmark.
    pub fn settings(&self) -> serde_json::Value {
        serde_json::json!({
            "params": self.controller.params,
            "rules": self.controller.rules,
            "memory": !self.no_memory,
            "wheel_model": self.wheel_model,
            "gain": self.gain,
            "virtual_bearing_deg": self.virtual_bearing_deg,
            "min_wheel_speed": self.min_wheel_speed,
            "control_period": self.control_period,
            "time_limit": self.time_limit,
        })
    }

    pub fn sim_config(&self) -> SimConfig {
        SimConfig { control_period: self.control_period, time_limit: self.time_limit, ..SimConfig::default() }
    }
}

#[derive(clap::Args)]
pub struct Args {
    /// The world file.
    world: PathBuf,
    #[command(flatten)]
    nav: NavArgs,
    /// Print one JSON object instead of the summary.
    #[arg(long)]
    json: bool,
    /// Record the run for the Rerun viewer into this `.rrd` file.
    #[arg(long, value_name = "OUT.rrd")]
    rrd: Option<PathBuf>,
    /// Write the trajectory (one row per control period) to this CSV file.
    #[arg(long, value_name = "FILE.csv")]
    trace: Option<PathBuf>,
}

pub fn run(args: Args) -> CliResult {
    let world = World::load(&args.world)?;
    let mut navigator = args.nav.navigator()?;
    let mut sim = Simulation::new(&world, args.nav.sim_config())?;
    let mut recorder = Recorder::new();
    let mut logger = match &args.rrd {
        Some(path) => Some(RerunLogger::new(rerun_log::save_to(path, "nfnav")?)),
        None => None,
    };
    let mut plugins: Vec<&mut dyn Plugin> = vec![&mut navigator, &mut recorder];
    if let Some(l) = logger.as_mut() {
        plugins.push(l);
    }
    let outcome = sim.run(&mut plugins);
    if let Some(l) = logger {
        l.finish()?;
    }
    if let Some(path) = &args.trace {
        std::fs::write(path, recorder.to_csv())
            .map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
    }
    if args.json {
        println!("{}", serde_json::to_string(&outcome)?);
    } else {
        print_summary(&outcome, &navigator);
    }
    Ok(())
}

pub fn print_summary(o: &Outcome, nav: &Navigator) {
    println!("world            {}", o.world);
    println!("reached          {}", if o.reached { "yes" } else { "no" });
    println!("time             {:.1} s", o.time_s);
    println!("path length      {:.2} m", o.path_length_m);
    println!("collisions       {}", o.collisions);
    println!("min clearance    {:.3} m", o.min_clearance_m);
    println!("final distance   {:.3} m", o.final_distance_m);
    println!("dead cycle       {}", if o.dead_cycle { "yes" } else { "no" });
    let p = nav.state_periods;
    let total = (p[0] + p[1] + p[2]).max(1) as f64;
    println!(
        "memory states    0: {:.0}%  1: {:.0}%  2: {:.0}%",
        100.0 * p[0] as f64 / total,
        100.0 * p[1] as f64 / total,
        100.0 * p[2] as f64 / total
    );
}
