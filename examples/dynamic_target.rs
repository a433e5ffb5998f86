//! The paper's Fig 14 experiment, the first thing to run: a target moving on a line from (5, 3)
//! to (15, 3) and back, the robot starting at (10, 18) heading along +x. Writes
//! `dynamic_target.rrd` for the Rerun viewer and prints the outcome.
//!
//! `cargo run --release --example dynamic_target`

use std::path::Path;

use neurofuzzy_nav::fuzzy::Controller;
use neurofuzzy_nav::nav::{Navigator, NavigatorConfig};
use neurofuzzy_nav::rerun_log::{self, RerunLogger};
use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::sim::{Plugin, SimConfig, Simulation};
use neurofuzzy_nav::world::World;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let world = World::load(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/target_line.ron")))?;
    let out = Path::new("dynamic_target.rrd");
    // paper_tuned parameters (eq 20), all 48 rules, state memory on, relative wheel-speed model.
    let mut navigator = Navigator::new(Controller::default(), NavigatorConfig::default());
    let mut logger = RerunLogger::new(rerun_log::save_to(out, "dynamic_target")?);
    let mut sim = Simulation::new(&world, SimConfig::default())?;
    let outcome = sim.run(&mut [&mut navigator as &mut dyn Plugin, &mut logger]);
    logger.finish()?;

    println!("Fig 14: target moving on a line (5, 3) ↔ (15, 3), robot from (10, 18)");
    println!(
        "  {} the target in {:.1} s of simulated time ({} physics steps)",
        if outcome.reached { "caught" } else { "did NOT catch" },
        outcome.time_s,
        sim.step_count()
    );
    println!("  path length      {:.2} m", outcome.path_length_m);
    println!("  collisions       {}", outcome.collisions);
    println!("  min clearance    {:.3} m", outcome.min_clearance_m);
    println!("  final distance   {:.3} m", outcome.final_distance_m);
    println!("Recording written to {}. Open it with:", out.display());
    println!("  rerun {}", out.display());
    Ok(())
}
