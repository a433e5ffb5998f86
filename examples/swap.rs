//! Eight robots on a circle, each bound for the opposite point: the swap that multi-robot
//! navigation is measured on. No robot knows of the others except by what its sonars hear.
//! Writes `swap.rrd` for the Rerun viewer and prints a line per robot and the episode's.
//!
//! `cargo run --release --example swap [OUT.rrd] [--controller NAME] [--world FILE.ron]`
//! (NAME as for `nfnav --controller`; default `robust`; the world defaults to `worlds/swap8.ron`)

use std::path::{Path, PathBuf};

use neurofuzzy_nav::controllers::{self, Choice};
use neurofuzzy_nav::rerun_log::{self, RerunLogger};
use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::sim::{FleetPlugin, Outcome, Plugin, SimConfig, Simulation};
use neurofuzzy_nav::world::World;

/// Runs `world_file` with every robot on controller `name`, recorded into `out`.
pub fn record(out: &Path, world_file: &Path, name: &str) -> Result<Outcome, Box<dyn std::error::Error>> {
    let world = World::load(world_file)?;
    let dir = world_file.parent().unwrap_or(Path::new("."));
    let mut fleet = FleetPlugin(controllers::build_fleet(&Choice::named(name), &world, dir)?);
    let mut logger = RerunLogger::new(rerun_log::save_with(out, "swap", &rerun_log::layout_for(&world))?);
    let mut sim = Simulation::new(&world, SimConfig::default())?;
    let outcome = sim.run(&mut [&mut fleet as &mut dyn Plugin, &mut logger]);
    logger.finish()?;
    Ok(outcome)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let mut out = PathBuf::from("swap.rrd");
    let mut name = "robust".to_string();
    let mut world = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/swap8.ron"));
    while let Some(a) = args.next() {
        match a.as_str() {
            "--controller" => name = args.next().ok_or("--controller needs a name")?,
            "--world" => world = PathBuf::from(args.next().ok_or("--world needs a file")?),
            _ => out = PathBuf::from(a),
        }
    }
    let outcome = record(&out, &world, &name)?;
    let fleet = outcome.fleet.as_ref().ok_or("the world has one robot: run it with `nfnav run`")?;
    println!(
        "{}: {} robots swapping across the circle, controller `{name}`",
        outcome.world,
        fleet.robots.len()
    );
    for r in &fleet.robots {
        let o = &r.outcome;
        println!(
            "  {:<4} {} in {:>6.1} s, path {:>5.2} m, contacts {} static / {} mover / {} robot, min clearance {:.3} m",
            r.name,
            if o.reached { "reached    " } else { "not reached" },
            o.time_s,
            o.path_length_m,
            r.contacts_static,
            r.contacts_mover,
            r.contacts_robot,
            o.min_clearance_m
        );
    }
    let makespan = fleet.makespan_s.map_or("none".to_string(), |t| format!("{t:.1} s"));
    println!(
        "  episode: {} of {} reached, {} without contact, makespan {makespan}",
        fleet.reached,
        fleet.robots.len(),
        fleet.reached_without_contact
    );
    println!("Recording written to {}. Open it with:", out.display());
    println!("  rerun {}", out.display());
    Ok(())
}
