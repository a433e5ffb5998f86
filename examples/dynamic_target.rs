//! The paper's Fig 14 experiment, the first thing to run: a target moving on a line from (5, 3)
//! to (15, 3) and back, the robot starting at (10, 18) heading along +x. Writes
//! `dynamic_target.rrd` for the Rerun viewer and prints the outcome.
//!
//! `cargo run --release --example dynamic_target [OUT.rrd] [--controller NAME] [--noise SPEC]
//! [--seed N]` (NAME as for `nfnav --controller`: `paper`, the default, `robust`, `bug2`, `vfh`,
//! `dwa`, `apf`; SPEC as for `nfnav --noise`: `off`, the default, `typical` or a noise RON file)

use std::path::{Path, PathBuf};

use neurofuzzy_nav::controllers::{self, Choice};
use neurofuzzy_nav::rerun_log::{self, RerunLogger};
use neurofuzzy_nav::robot::noise::NoiseModel;
use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::sim::{DriverPlugin, Outcome, Plugin, SimConfig, Simulation};
use neurofuzzy_nav::world::World;

/// The layout of the recording.
#[allow(dead_code)] // used by the test that includes this file
pub fn layout() -> rerun_log::Layout {
    rerun_log::blueprint::dashboard("")
}

/// Runs the episode with the paper's navigator into `out`; returns its outcome and the number of
/// physics steps.
#[allow(dead_code)] // used by the test that includes this file
pub fn record(out: &Path) -> Result<(Outcome, u64), Box<dyn std::error::Error>> {
    record_with(out, "paper", SimConfig::default())
}

/// Runs the episode with the controller `name` and the simulation settings `config` into `out`.
pub fn record_with(
    out: &Path,
    name: &str,
    config: SimConfig,
) -> Result<(Outcome, u64), Box<dyn std::error::Error>> {
    let world = World::load(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/target_line.ron")))?;
    // `paper`: paper_tuned parameters (eq 20), all 48 rules, state memory on, relative wheel-speed model.
    let mut driver = controllers::build(&Choice::named(name)).map_err(|e| e.to_string())?;
    let mut logger = RerunLogger::new(rerun_log::save_to(out, "dynamic_target")?);
    let mut sim = Simulation::new(&world, config)?;
    let outcome = sim.run(&mut [&mut DriverPlugin(driver.as_mut()) as &mut dyn Plugin, &mut logger]);
    logger.finish()?;
    Ok((outcome, sim.step_count()))
}

#[allow(dead_code)] // a test includes this file for `record` and `layout`
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let (mut out, mut name) = (PathBuf::from("dynamic_target.rrd"), "paper".to_string());
    let (mut config, mut noise) = (SimConfig::default(), "off".to_string());
    while let Some(a) = args.next() {
        match a.as_str() {
            "--controller" => name = args.next().ok_or("--controller needs a name")?,
            "--noise" => noise = args.next().ok_or("--noise needs off, typical or a file")?,
            "--seed" => {
                let n = args.next().ok_or("--seed needs a number")?;
                config.seed = n.parse().map_err(|e| format!("--seed {n}: {e}"))?;
            }
            _ => out = PathBuf::from(a),
        }
    }
    config.noise = Some(NoiseModel::named(&noise)?);
    let (outcome, steps) = record_with(&out, &name, config)?;
    println!(
        "Fig 14: target moving on a line (5, 3) ↔ (15, 3), robot from (10, 18); controller `{name}`, noise {noise}"
    );
    println!(
        "  {} the target in {:.1} s of simulated time ({steps} physics steps)",
        if outcome.reached { "caught" } else { "did NOT catch" },
        outcome.time_s,
    );
    println!("  path length      {:.2} m", outcome.path_length_m);
    println!("  collisions       {}", outcome.collisions);
    println!("  min clearance    {:.3} m", outcome.min_clearance_m);
    println!("  final distance   {:.3} m", outcome.final_distance_m);
    println!("Recording written to {}. Open it with:", out.display());
    println!("  rerun {}", out.display());
    Ok(())
}
