//! The U-shaped trap of Fig 12 run twice into one recording, with and without the state memory
//! strategy, so the difference is visible side by side in the Rerun viewer: entities under
//! `with_memory/` and `without_memory/`.
//!
//! `cargo run --release --example u_trap [OUT.rrd]`

use std::path::{Path, PathBuf};

use neurofuzzy_nav::fuzzy::Controller;
use neurofuzzy_nav::nav::{Navigator, NavigatorConfig};
use neurofuzzy_nav::rerun_log::{self, Layout, RerunLogger};
use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::sim::{DriverPlugin, Outcome, Plugin, SimConfig, Simulation};
use neurofuzzy_nav::world::World;

/// The two runs side by side: each one's world above its memory state.
pub fn layout() -> Layout {
    let run = |prefix: &str, label: &str| {
        Layout::vertical([
            Layout::map(label, format!("{prefix}world")),
            Layout::plot(format!("{label}: memory state, D_m, D_c"), format!("{prefix}plots/memory")),
        ])
        .shares([0.75, 0.25])
    };
    Layout::horizontal([
        run("with_memory/", "With state memory"),
        run("without_memory/", "Without state memory"),
    ])
}

/// Runs both episodes into `out`; returns their outcomes (with memory first).
pub fn record(out: &Path) -> Result<Vec<Outcome>, Box<dyn std::error::Error>> {
    let world = World::load(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/u_trap.ron")))?;
    let rec = rerun_log::save_with(out, "u_trap", &layout())?;
    let mut outcomes = Vec::new();
    for (prefix, memory) in [("with_memory/", true), ("without_memory/", false)] {
        let mut config = NavigatorConfig::default();
        if !memory {
            config.memory = None;
        }
        let mut navigator = Navigator::new(Controller::default(), config);
        let mut logger = RerunLogger::with_prefix(rec.clone(), prefix);
        let mut sim = Simulation::new(&world, SimConfig::default())?;
        outcomes.push(sim.run(&mut [&mut DriverPlugin(&mut navigator) as &mut dyn Plugin, &mut logger]));
        logger.finish()?;
    }
    Ok(outcomes)
}

#[allow(dead_code)] // a test includes this file for `record` and `layout`
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args().nth(1).map_or_else(|| PathBuf::from("u_trap.rrd"), PathBuf::from);
    for (o, name) in record(&out)?.iter().zip(["with_memory", "without_memory"]) {
        println!(
            "{name:<15} reached: {:<3}  time {:>6.1} s  path {:>5.1} m  contacts {}  dead cycle: {}",
            if o.reached { "yes" } else { "no" },
            o.time_s,
            o.path_length_m,
            o.collisions,
            if o.dead_cycle { "yes" } else { "no" }
        );
    }
    println!("Recording written to {}. Open it with:\n  rerun {}", out.display(), out.display());
    Ok(())
}
