//! Measures both wheel-speed models (how accelerations become wheel speeds) on every world in
//! `worlds/`, with all 48 rules and the state memory on, and prints the README's table.
//!
//! `cargo run --release --example wheel_models`

use neurofuzzy_nav::fuzzy::Controller;
use neurofuzzy_nav::nav::{Navigator, NavigatorConfig, WheelSpeedModel};
use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::sim::{DriverPlugin, Plugin, SimConfig, Simulation};
use neurofuzzy_nav::world::World;

const WORLDS: [&str; 6] =
    ["training", "u_trap", "complex_static", "target_line", "target_circle", "moving_obstacles"];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!(
        "| world | wheel-speed model | reached | time (s) | path (m) | contacts | min clearance (m) | final distance (m) |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for name in WORLDS {
        let world = World::load(format!("{}/worlds/{name}.ron", env!("CARGO_MANIFEST_DIR")).as_ref())?;
        for model in [WheelSpeedModel::default(), WheelSpeedModel::Integrate] {
            let config = NavigatorConfig { wheel_model: model, ..NavigatorConfig::default() };
            let mut nav = Navigator::new(Controller::default(), config);
            let mut sim = Simulation::new(&world, SimConfig::default())?;
            let o = sim.run(&mut [&mut DriverPlugin(&mut nav) as &mut dyn Plugin]);
            println!(
                "| {name} | {} | {} | {:.0} | {:.1} | {} | {:.2} | {:.2} |",
                model.name(),
                if o.reached { "yes" } else { "**no**" },
                o.time_s,
                o.path_length_m,
                o.collisions,
                o.min_clearance_m,
                o.final_distance_m
            );
        }
    }
    Ok(())
}
