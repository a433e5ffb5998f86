//! The U-shaped trap of Fig 12 run twice into one recording, with and without the state memory
//! strategy, so the difference is visible side by side in the Rerun viewer: entities under
//! `with_memory/` and `without_memory/`.
//!
//! `cargo run --release --example u_trap`

use std::path::Path;

use neurofuzzy_nav::fuzzy::Controller;
use neurofuzzy_nav::nav::{Navigator, NavigatorConfig};
use neurofuzzy_nav::rerun_log::RerunLogger;
use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::sim::{Plugin, SimConfig, Simulation};
use neurofuzzy_nav::world::World;
use rerun::blueprint::{Blueprint, Horizontal, Spatial2DView, TimePanel, TimeSeriesView, Vertical};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let world = World::load(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/u_trap.ron")))?;
    let out = Path::new("u_trap.rrd");
    let view = |name: &str, label: &str| -> Vertical {
        Vertical::new([
            Spatial2DView::new(label).with_origin(format!("{name}/world")).into(),
            TimeSeriesView::new(format!("{label}: memory state, D_m, D_c"))
                .with_origin(format!("{name}/plots/memory"))
                .into(),
        ])
        .with_row_shares([0.75, 0.25])
    };
    let blueprint = Blueprint::new(Horizontal::new([
        view("with_memory", "With state memory").into(),
        view("without_memory", "Without state memory").into(),
    ]))
    .with_time_panel(
        TimePanel::new()
            .with_timeline("sim_time")
            .with_play_state(rerun::blueprint::components::PlayState::Following),
    );
    let rec = rerun::RecordingStreamBuilder::new("u_trap").with_blueprint(blueprint).save(out)?;

    for (prefix, memory) in [("with_memory/", true), ("without_memory/", false)] {
        let mut config = NavigatorConfig::default();
        if !memory {
            config.memory = None;
        }
        let mut navigator = Navigator::new(Controller::default(), config);
        let mut logger = RerunLogger::with_prefix(rec.clone(), prefix);
        let mut sim = Simulation::new(&world, SimConfig::default())?;
        let o = sim.run(&mut [&mut navigator as &mut dyn Plugin, &mut logger]);
        logger.finish()?;
        println!(
            "{:<15} reached: {:<3}  time {:>6.1} s  path {:>5.1} m  contacts {}  dead cycle: {}",
            prefix.trim_end_matches('/'),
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
