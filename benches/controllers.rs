//! What each controller costs per control period, against a controller that does nothing
//! measured in the same run: 300 control periods (30 s) of `complex_static.ron` from a fresh
//! simulation, with the controller choosing the wheel commands (`controllers/NAME`) and with
//! a plugin that only sets a constant gentle curve (`controllers/idle`, the baseline: physics
//! of a moving robot, sensing and metrics alone; a robot left standing would let Rapier put it
//! to sleep and flatter the baseline). A controller's own time per period is (its time − idle's) / 300.
//!
//! `cargo bench --bench controllers`

use std::hint::black_box;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use neurofuzzy_nav::controllers::{self, Choice};
use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::sim::{ControlContext, DriverPlugin, Plugin, SimConfig, Simulation};
use neurofuzzy_nav::world::World;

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

criterion_group!(benches, bench);
criterion_main!(benches);
