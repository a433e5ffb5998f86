//! `nfnav run WORLD.ron`: one headless episode and its summary.

use std::path::PathBuf;

use neurofuzzy_nav::rerun_log::{self, RerunLogger};
use neurofuzzy_nav::robot::Driver;
use neurofuzzy_nav::sim::{Fleet, Outcome, Plugin, Recorder};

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
    /// Leave the navigator's beliefs (its map, route, what it takes for movers, what drives)
    /// out of the recording.
    #[arg(long, requires = "rrd")]
    no_beliefs: bool,
    /// Write the trajectory (one row per control period) to this CSV file.
    #[arg(long, value_name = "FILE.csv")]
    trace: Option<PathBuf>,
}

pub fn run(args: Args) -> CliResult {
    let mut recorder = Recorder::new();
    let mut logger = match &args.rrd {
        Some(path) => {
            let layout = rerun_log::layout_for(&args.episode.load_world()?);
            let rec = rerun_log::save_with(path, "nfnav", &layout)?;
            Some(RerunLogger::new(rec).with_beliefs(!args.no_beliefs))
        }
        None => None,
    };
    let mut extra: Vec<&mut dyn Plugin> = vec![&mut recorder];
    if let Some(l) = logger.as_mut() {
        extra.push(l);
    }
    let Episode { outcome, drivers, .. } = args.episode.run(&mut extra)?;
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
        match &outcome.fleet {
            None => print_summary(&outcome, drivers[0].as_ref()),
            Some(fleet) => print_fleet(&outcome, fleet, &drivers),
        }
    }
    Ok(())
}

/// A line per robot, then the episode's.
fn print_fleet(o: &Outcome, fleet: &Fleet, drivers: &[Box<dyn Driver + Send>]) {
    let width = fleet.robots.iter().map(|r| r.name.len()).max().unwrap_or(5).max(5);
    println!("world {}: {} robots", o.world, fleet.robots.len());
    for (r, driver) in fleet.robots.iter().zip(drivers) {
        let x = &r.outcome;
        let with: Vec<String> = x
            .contacts
            .iter()
            .filter_map(|c| c.robot.as_ref().map(|n| format!("{n} at {:.1} s", c.time_s)))
            .collect();
        println!(
            "{:<width$}  {} in {:.1} s, path {:.2} m, contacts {} static / {} mover / {} robot{}, min clearance {:.3} m{}",
            r.name,
            if x.reached { "reached" } else { "not reached" },
            x.time_s,
            x.path_length_m,
            r.contacts_static,
            r.contacts_mover,
            r.contacts_robot,
            if with.is_empty() { String::new() } else { format!(" ({})", with.join(", ")) },
            x.min_clearance_m,
            driver.report().iter().map(|(k, v)| format!(", {k} {v}")).collect::<String>(),
        );
    }
    let makespan =
        fleet.makespan_s.map_or_else(|| "none (not every robot reached)".into(), |t| format!("{t:.1} s"));
    println!(
        "episode: {} of {} reached ({} without contact), {}, makespan {makespan}, {} contacts",
        fleet.reached,
        fleet.robots.len(),
        fleet.reached_without_contact,
        if o.reached && o.collisions == 0 {
            "all reached without contact"
        } else {
            "not all reached without contact"
        },
        o.collisions,
    );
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
