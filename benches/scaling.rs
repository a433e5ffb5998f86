//! How the robust navigator's cost per control period grows with the world: open square fields
//! of 5 × 5 m to 40 × 40 m with the same density of cylinders (one every 2 m on a lattice, none
//! near the start or the target), the robot at one corner, the target at the other. Each row is
//! 300 control periods (30 s) from a fresh simulation, with `robust` choosing the wheel commands
//! (`scaling/robust/SIDE`) and with a plugin that only sets a constant gentle curve
//! (`scaling/idle/SIDE`: physics, sensing and metrics of the same world). The navigator's own
//! time per period is (robust − idle) / 300; docs/speed.md has the figures.
//!
//! `cargo bench --bench scaling`

use std::hint::black_box;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use neurofuzzy_nav::controllers::{self, Choice};
use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::sim::{ControlContext, DriverPlugin, Plugin, SimConfig, Simulation};
use neurofuzzy_nav::world::World;

const PERIODS: u64 = 300;
const SIDES: [f64; 4] = [5.0, 10.0, 20.0, 40.0];

/// A square field of `side` m: cylinders of 0.15 m radius every 2 m, kept 1.5 m clear of the
/// start (1, 1) and the target (side − 1, side − 1).
fn field(side: f64) -> World {
    let (start, target) = ((1.0, 1.0), (side - 1.0, side - 1.0));
    let clear = |p: (f64, f64), q: (f64, f64)| ((p.0 - q.0).powi(2) + (p.1 - q.1).powi(2)).sqrt() > 1.5;
    let mut obstacles = Vec::new();
    let n = (side / 2.0) as usize;
    for i in 0..n {
        for j in 0..n {
            let c = (1.0 + 2.0 * i as f64 + if j % 2 == 0 { 0.0 } else { 1.0 }, 2.0 + 2.0 * j as f64);
            if c.0 < side - 0.5 && c.1 < side - 0.5 && clear(c, start) && clear(c, target) {
                obstacles.push(format!("Circle(center: ({:.2}, {:.2}), radius: 0.15)", c.0, c.1));
            }
        }
    }
    let text = format!(
        "World(name: \"field_{side}\", robot: (position: (1.0, 1.0), heading_deg: 45.0), \
         target: Fixed(({t:.1}, {t:.1})), obstacles: [{}], time_limit: 10000.0, reach_radius: 0.2)",
        obstacles.join(", "),
        t = target.0,
    );
    World::from_ron(&text, "field.ron".as_ref()).unwrap()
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
    let mut g = c.benchmark_group("scaling");
    g.sample_size(10);
    for side in SIDES {
        let w = field(side);
        g.bench_function(format!("idle/{side}"), |b| {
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
        g.bench_function(format!("robust/{side}"), |b| {
            b.iter_batched(
                || {
                    (
                        Simulation::new(&w, SimConfig::default()).unwrap(),
                        controllers::build(&Choice::named("robust")).unwrap(),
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
