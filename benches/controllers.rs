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
//! A second group, `scaling`, runs `robust` and the idle plugin the same way in open fields of
//! 5 × 5 m to 40 × 40 m with the same density of cylinders (one every 2 m on a lattice, none near
//! the start or the target), the robot at one corner and the target at the other: how the
//! navigator's own time per period, (robust − idle) / 300, grows with the world
//! (`cargo bench --bench controllers -- scaling`; docs/speed.md has the figures).
//!
//! `cargo bench --bench controllers`

use std::hint::black_box;
use std::time::Instant;

use criterion::measurement::WallTime;
use criterion::{BatchSize, BenchmarkGroup, Criterion, criterion_group};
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

/// The idle plugin and each controller of `names` on `w`, as `idle{suffix}` and `NAME{suffix}`.
fn bench_on<'a>(
    g: &mut BenchmarkGroup<'_, WallTime>,
    w: &World,
    suffix: &str,
    names: impl IntoIterator<Item = &'a str>,
) {
    g.bench_function(format!("idle{suffix}"), |b| {
        b.iter_batched(
            || Simulation::new(w, SimConfig::default()).unwrap(),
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
    for name in names {
        g.bench_function(format!("{name}{suffix}"), |b| {
            b.iter_batched(
                || {
                    (
                        Simulation::new(w, SimConfig::default()).unwrap(),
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
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("controllers");
    g.sample_size(20);
    bench_on(&mut g, &world(), "", controllers::names());
    g.finish();
    // How robust's cost per period grows with the world: `scaling/robust/SIDE` against
    // `scaling/idle/SIDE` in fields of 5 to 40 m a side.
    let mut g = c.benchmark_group("scaling");
    g.sample_size(10);
    for side in [5.0, 10.0, 20.0, 40.0] {
        bench_on(&mut g, &field(side), &format!("/{side}"), ["robust"]);
    }
    g.finish();
}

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
