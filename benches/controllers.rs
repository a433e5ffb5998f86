//! What each controller costs per control period, against a controller that does nothing
//! measured in the same run: 300 control periods (30 s) of `complex_static.ron` from a fresh
//! simulation, with the controller choosing the wheel commands (`controllers/NAME`) and with
//! a plugin that only sets a constant gentle curve (`controllers/idle`, the baseline: physics
//! of a moving robot, sensing and metrics alone; a robot left standing would let Rapier put it
//! to sleep and flatter the baseline). A controller's own time per period is (its time − idle's) / 300.
//!
//! After criterion's group, `cargo bench --bench controllers` times each controller against
//! `paper` in paired rounds (the reliable ratio on this noisy machine, as in `--bench
//! simulation`): the same 300 periods with the controller and with `paper`, alternated, on
//! three worlds: `complex_static.ron`, a BARN-like cylinder field (`clutter_1_000` of
//! `worlds/suites/clutter.ron`) and an office floor plan of about 15 × 12 m (`office_1_000` of
//! `worlds/suites/office.ron`). It prints the median ratio of each, the whole simulation's cost
//! with the controller over the same with `paper`.
//!
//! `cargo bench --bench controllers`

use std::hint::black_box;
use std::time::Instant;

use criterion::{BatchSize, Criterion, criterion_group};
use neurofuzzy_nav::bench::generate::{self, Kind};
use neurofuzzy_nav::controllers::{self, Choice};
use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::sim::{ControlContext, DriverPlugin, Plugin, SimConfig, Simulation};
use neurofuzzy_nav::world::World;
use paired::paired;

mod paired;

const PERIODS: u64 = 300;

fn world() -> World {
    World::load(concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/complex_static.ron").as_ref()).unwrap()
}

fn run(sim: &mut Simulation, plugin: &mut dyn Plugin) {
    let steps = PERIODS * sim.steps_per_control();
    for _ in 0..steps {
        if !sim.step(&mut [&mut *plugin]) {
            break;
        }
    }
}

fn bench(c: &mut Criterion) {
    let w = world();
    let mut g = c.benchmark_group("controllers");
    g.sample_size(20);
    g.bench_function("idle", |b| {
        b.iter_batched(
            || Simulation::new(&w, SimConfig::default()).unwrap(),
            |mut sim| {
                let mut idle = |ctx: &mut ControlContext<'_>| {
                    ctx.command.left = 0.10;
                    ctx.command.right = 0.12;
                };
                run(&mut sim, &mut idle);
                black_box(sim.time())
            },
            BatchSize::LargeInput,
        )
    });
    for name in controllers::names() {
        g.bench_function(name, |b| {
            b.iter_batched(
                || {
                    (
                        Simulation::new(&w, SimConfig::default()).unwrap(),
                        controllers::build(&Choice::named(name)).unwrap(),
                    )
                },
                |(mut sim, mut driver)| {
                    run(&mut sim, &mut DriverPlugin(driver.as_mut()));
                    black_box(sim.time())
                },
                BatchSize::LargeInput,
            )
        });
    }
    g.finish();
}

/// The 300 periods of `world` with controller `name`, in seconds.
fn time_periods(world: &World, name: &str) -> f64 {
    let mut sim = Simulation::new(world, SimConfig::default()).unwrap();
    let mut driver = controllers::build(&Choice::named(name)).unwrap();
    let t = Instant::now();
    run(&mut sim, &mut DriverPlugin(driver.as_mut()));
    black_box(sim.time());
    t.elapsed().as_secs_f64()
}

/// Each controller against `paper` in paired rounds ([`paired`]) on the three worlds.
fn paired_against_paper() {
    const ROUNDS: usize = 11;
    let generated = |kind: &str| generate::generate(&Kind::default_named(kind).unwrap(), 1, 0).unwrap();
    let worlds = [
        ("complex_static", world()),
        ("clutter_1_000", generated("clutter")),
        ("office_1_000", generated("office")),
    ];
    println!("\npaired rounds (median of {ROUNDS}, {PERIODS} periods each): the controller's run / paper's");
    for (world_name, w) in &worlds {
        for name in controllers::names().filter(|n| *n != "paper") {
            let p = paired(ROUNDS, || (), |_| time_periods(w, name), |_| time_periods(w, "paper"));
            println!(
                "controllers/{name}/{world_name}: {:.1} ms, paper {:.1} ms, ratio {:.2}×",
                p.a * 1e3,
                p.b * 1e3,
                p.ratio
            );
        }
    }
}

criterion_group!(benches, bench);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    // `cargo bench` passes `--bench`; `cargo test --benches` runs each benchmark once, briefly.
    if std::env::args().any(|a| a == "--bench") {
        paired_against_paper();
    }
}
