//! The paper's Fig 14 experiment, the first thing to run: a target moving on a line from (5, 3)
//! to (15, 3) and back, the robot starting at (10, 18) heading along +x. Writes
//! `dynamic_target.rrd` for the Rerun viewer and prints the outcome.
//!
//! `cargo run --release --example dynamic_target [OUT.rrd]`

use std::path::{Path, PathBuf};

use neurofuzzy_nav::fuzzy::Controller;
use neurofuzzy_nav::nav::{Navigator, NavigatorConfig};
use neurofuzzy_nav::rerun_log::{self, RerunLogger};
use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::sim::{Outcome, Plugin, SimConfig, Simulation};
use neurofuzzy_nav::world::World;

/// The layout of the recording.
#[allow(dead_code)] // used by the test that includes this file
pub fn layout() -> rerun_log::Layout {
    rerun_log::blueprint::dashboard("")
}

/// Runs the episode into `out`; returns its outcome and the number of physics steps.
pub fn record(out: &Path) -> Result<(Outcome, u64), Box<dyn std::error::Error>> {
    let world = World::load(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/target_line.ron")))?;
    // paper_tuned parameters (eq 20), all 48 rules, state memory on, relative wheel-speed model.
    let mut navigator = Navigator::new(Controller::default(), NavigatorConfig::default());
    let mut logger = RerunLogger::new(rerun_log::save_to(out, "dynamic_target")?);
    let mut sim = Simulation::new(&world, SimConfig::default())?;
    let outcome = sim.run(&mut [&mut navigator as &mut dyn Plugin, &mut logger]);
    logger.finish()?;
    Ok((outcome, sim.step_count()))
}

#[allow(dead_code)] // a test includes this file for `record` and `layout`
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args().nth(1).map_or_else(|| PathBuf::from("dynamic_target.rrd"), PathBuf::from);
    let (outcome, steps) = record(&out)?;
    println!("Fig 14: target moving on a line (5, 3) ↔ (15, 3), robot from (10, 18)");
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
