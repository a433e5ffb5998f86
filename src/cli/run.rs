//! `nfnav run WORLD.ron`: one headless episode and its summary.

use std::path::PathBuf;

use neurofuzzy_nav::rerun_log::{self, RerunLogger};
use neurofuzzy_nav::robot::Driver;
use neurofuzzy_nav::sim::{Outcome, Plugin, Recorder};

use super::CliResult;
use super::episode::{Episode, EpisodeArgs};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    episode: EpisodeArgs,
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
    let mut recorder = Recorder::new();
    let mut logger = match &args.rrd {
        Some(path) => Some(RerunLogger::new(rerun_log::save_to(path, "nfnav")?)),
        None => None,
    };
    let mut extra: Vec<&mut dyn Plugin> = vec![&mut recorder];
    if let Some(l) = logger.as_mut() {
        extra.push(l);
    }
    let Episode { outcome, driver, .. } = args.episode.run(&mut extra)?;
    drop(extra);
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
        print_summary(&outcome, driver.as_ref());
    }
    Ok(())
}

pub fn print_summary(o: &Outcome, driver: &dyn Driver) {
    println!("world            {}", o.world);
    println!("reached          {}", if o.reached { "yes" } else { "no" });
    println!("time             {:.1} s", o.time_s);
    println!("path length      {:.2} m", o.path_length_m);
    println!("collisions       {}", o.collisions);
    println!("min clearance    {:.3} m", o.min_clearance_m);
    println!("final distance   {:.3} m", o.final_distance_m);
    println!("dead cycle       {}", if o.dead_cycle { "yes" } else { "no" });
    for (what, value) in driver.report() {
        println!("{what:<16} {value}");
    }
}
