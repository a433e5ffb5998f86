//! The cost of recording a run to an `.rrd` file, against the same run unlogged.
//!
//! `cargo bench --bench logging`. Each round runs the episode unlogged and recorded, in
//! alternating order, so both see the same machine; the overhead is the median of the per-round
//! ratios ([`paired`]). Episodes: the README's main job (the Fig 14 run to the target,
//! 240 s simulated), 30 s of the moving-obstacle world (where the recording's fixed cost
//! dominates), then every other shipped one-robot world run whole, all with the paper's
//! navigator; then the robust navigator in the worlds it is shown in, recorded with its beliefs
//! drawn (the logger's default) and without them. `open_close` is the fixed cost of one
//! recording (stream, blueprint, file, final flush) with nothing logged in it.

use std::time::{Duration, Instant};

use neurofuzzy_nav::controllers::{self, Choice};
use neurofuzzy_nav::rerun_log::{self, RerunLogger};
use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::sim::{DriverPlugin, Plugin, SimConfig, Simulation};
use neurofuzzy_nav::world::World;

mod paired;

use paired::{median, paired};

const ROUNDS: usize = 21;

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

fn main() {
    // `cargo bench` passes `--bench`; `cargo test --benches` would pass nothing and run it once.
    let rounds = if std::env::args().any(|a| a == "--bench") { ROUNDS } else { 1 };
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("bench.rrd");
    println!(
        "{:<24} {:>12} {:>12} {:>9} (median of {rounds} rounds)",
        "episode", "unlogged", "rrd file", "ratio"
    );
    for (name, file, time_limit, controller, beliefs) in [
        ("target_line (full)", "target_line.ron", None, "paper", true),
        ("moving_obstacles 30 s", "moving_obstacles.ron", Some(30.0), "paper", true),
        ("moving_obstacles (full)", "moving_obstacles.ron", None, "paper", true),
        ("target_circle (full)", "target_circle.ron", None, "paper", true),
        ("training (full)", "training.ron", None, "paper", true),
        ("u_trap (full)", "u_trap.ron", None, "paper", true),
        ("complex_static (full)", "complex_static.ron", None, "paper", true),
        ("robust u_trap, beliefs", "u_trap.ron", None, "robust", true),
        ("robust u_trap, none", "u_trap.ron", None, "robust", false),
        ("robust complex, beliefs", "complex_static.ron", None, "robust", true),
        ("robust complex, none", "complex_static.ron", None, "robust", false),
        ("robust movers, beliefs", "moving_obstacles.ron", None, "robust", true),
    ] {
        let world = World::load(format!("{}/worlds/{file}", env!("CARGO_MANIFEST_DIR")).as_ref()).unwrap();
        let config = SimConfig { time_limit, ..SimConfig::default() };
        let choice = Choice::named(controller);
        let unlogged = || {
            let t = Instant::now();
            let mut nav = controllers::build(&choice).unwrap();
            std::hint::black_box(
                Simulation::new(&world, config.clone())
                    .unwrap()
                    .run(&mut [&mut DriverPlugin(nav.as_mut()) as &mut dyn Plugin]),
            );
            t.elapsed()
        };
        let logged = || {
            let t = Instant::now();
            let mut nav = controllers::build(&choice).unwrap();
            let mut log = RerunLogger::new(rerun_log::save_to(&rrd, "bench").unwrap()).with_beliefs(beliefs);
            Simulation::new(&world, config.clone())
                .unwrap()
                .run(&mut [&mut DriverPlugin(nav.as_mut()) as &mut dyn Plugin, &mut log]);
            log.finish().unwrap();
            t.elapsed()
        };
        unlogged();
        logged();
        let p = paired(rounds, || (), |_| ms(logged()), |_| ms(unlogged()));
        println!("{name:<24} {:>9.2} ms {:>9.2} ms {:>8.3}×", p.b, p.a, p.ratio);
    }
    let open_close: Vec<f64> = (0..rounds)
        .map(|_| {
            let t = Instant::now();
            let rec = rerun_log::save_to(&rrd, "bench").unwrap();
            rec.flush_blocking().unwrap();
            drop(rec);
            ms(t.elapsed())
        })
        .collect();
    println!("{:<24} {:>9.2} ms", "open_close (fixed)", median(open_close));
}
