//! The simulator's costs, each against a baseline measured in the same run:
//! - `step/*/bare_rapier`: Rapier's own step of the same world (the baseline);
//! - `step/*/full`: a whole simulated step (drive, movers, physics, metrics, and every tenth
//!   step the sensors and the controller plugin), amortised per physics step;
//! - `sonar_sweep/*`: one 9-sonar sweep;
//!
//! The logging overhead is measured by `benches/logging.rs`; after criterion's groups this bench
//! also measures the step's overhead in paired rounds (the reliable ratio on a noisy machine),
//! and what a world of several robots costs per robot against the same world with one
//! (`fleet/N`: N robots' step / N × one robot's step).
//!
//! Worlds: `dense` has 400 small obstacles in a 20 m × 20 m room; `small` is `u_trap.ron`.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group};
use neurofuzzy_nav::fuzzy::Controller;
use neurofuzzy_nav::geometry::Point;
use neurofuzzy_nav::nav::{Navigator, NavigatorConfig};
use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::sim::{DriverPlugin, Plugin, SimConfig, Simulation};
use neurofuzzy_nav::world::{Motion, Obstacle, RobotStart, World};
use paired::paired;

mod paired;

fn dense_world() -> World {
    // 20 × 20 grid of small discs and boxes, jittered deterministically, clear of the start.
    let mut seed = 0x5eed_u64;
    let mut rnd = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut obstacles = Vec::new();
    for i in 0..20 {
        for j in 0..20 {
            let c = Point::new(0.5 + i as f64 + 0.4 * (rnd() - 0.5), 0.5 + j as f64 + 0.4 * (rnd() - 0.5));
            if c.distance(Point::new(1.0, 10.0)) < 0.8 || c.distance(Point::new(19.0, 10.0)) < 0.5 {
                obstacles.push(Obstacle::Circle { center: Point::new(c.x, c.y + 0.45), radius: 0.02 });
                continue;
            }
            obstacles.push(if (i + j) % 2 == 0 {
                Obstacle::Circle { center: c, radius: 0.05 + 0.1 * rnd() }
            } else {
                Obstacle::Rect {
                    center: c,
                    size: (0.1 + 0.1 * rnd(), 0.1 + 0.1 * rnd()),
                    angle_deg: 90.0 * rnd(),
                }
            });
        }
    }
    World {
        name: "dense".into(),
        robot: RobotStart { position: Point::new(1.0, 10.0), heading_deg: 0.0 },
        target: Motion::Fixed(Point::new(19.0, 10.0)),
        robots: Vec::new(),
        obstacles,
        movers: vec![],
        time_limit: 1e6,
        reach_radius: 0.2,
        expert_path: vec![],
        reference_path: vec![],
        noise: None,
    }
}

fn worlds() -> [(&'static str, World); 2] {
    let small = World::load(concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/u_trap.ron").as_ref()).unwrap();
    [("dense", dense_world()), ("small", small)]
}

fn endless() -> SimConfig {
    SimConfig { time_limit: Some(1e9), stop_at_target: false, ..SimConfig::default() }
}

fn bench(c: &mut Criterion) {
    for (name, world) in worlds() {
        assert!(world.obstacles.len() >= if name == "dense" { 400 } else { 1 });
        let mut g = c.benchmark_group(format!("step/{name}"));
        let mut sim = Simulation::new(&world, endless()).unwrap();
        let mut nav = Navigator::new(Controller::default(), NavigatorConfig::default());
        // Warm up so both measurements start from a moving robot.
        for _ in 0..100 {
            sim.step(&mut [&mut DriverPlugin(&mut nav) as &mut dyn Plugin]);
        }
        g.bench_function("full", |b| {
            b.iter(|| sim.step(&mut [&mut DriverPlugin(&mut nav) as &mut dyn Plugin]))
        });
        g.bench_function("bare_rapier", |b| b.iter(|| sim.physics_mut().step()));
        g.finish();

        let sim = Simulation::new(&world, endless()).unwrap();
        let mut sim2 = sim;
        sim2.step(&mut []);
        c.bench_with_input(BenchmarkId::new("sonar_sweep", name), &sim2, |b, s| {
            b.iter(|| black_box(s.sense()))
        });
    }
}

/// The step's overhead over Rapier's in paired rounds ([`paired`]), as `benches/logging.rs` does
/// for logging: each round builds two identical simulations, warms both up the same way
/// (deterministic, so their states are identical), then times 500 full steps on one and 500 bare
/// Rapier steps on the other. Criterion's two groups above are measured a minute apart and this
/// machine's speed drifts more than the difference.
fn paired_step_overhead() {
    const ROUNDS: usize = 21;
    const STEPS: usize = 500;
    println!("\npaired rounds (median of {ROUNDS}, {STEPS} steps each): full step / bare Rapier step");
    for (name, world) in worlds() {
        // The default leaves the wheel joints alone while they lag the heading by at most 1 mrad
        // (`SimConfig::wheel_axes_tolerance`); the second row re-anchors them every step.
        for (label, tolerance) in [("", 1e-3), (", exact wheel axes (re-anchored every step)", 0.0)] {
            let config = SimConfig { wheel_axes_tolerance: tolerance, ..endless() };
            let warm = || {
                let mut sim = Simulation::new(&world, config.clone()).unwrap();
                let mut nav = Navigator::new(Controller::default(), NavigatorConfig::default());
                for _ in 0..100 {
                    sim.step(&mut [&mut DriverPlugin(&mut nav) as &mut dyn Plugin]);
                }
                (sim, nav)
            };
            let us_per_step = |t: std::time::Instant| t.elapsed().as_secs_f64() * 1e6 / STEPS as f64;
            let p = paired(
                ROUNDS,
                || (warm(), warm().0),
                |((a, nav), _)| {
                    let t = std::time::Instant::now();
                    for _ in 0..STEPS {
                        a.step(&mut [&mut DriverPlugin(&mut *nav) as &mut dyn Plugin]);
                    }
                    us_per_step(t)
                },
                |(_, b)| {
                    let t = std::time::Instant::now();
                    for _ in 0..STEPS {
                        b.physics_mut().step();
                    }
                    us_per_step(t)
                },
            );
            println!("step/{name}{label}: full {:.2} µs, bare {:.2} µs, ratio {:.3}×", p.a, p.b, p.ratio);
        }
    }
}

/// A 20 m × 20 m room of 100 posts with `n` robots (up to 16) on a 4 × 4 grid, each bound for
/// the far side, so all keep driving through the measured steps.
fn fleet_world(n: usize) -> World {
    let mut text = String::from("World(name: \"fleet\", robots: [");
    for k in 0..n {
        let (i, j) = ((k % 4) as f64, (k / 4) as f64);
        let (x, y) = (2.0 + 1.5 * i, 3.0 + 4.0 * j);
        text += &format!("(name: \"r{k}\", position: ({x}, {y}), target: Fixed(({}, {y}))),", x + 12.0);
    }
    text += "], obstacles: [Polyline(points: [(0.0, 0.0), (20.0, 0.0), (20.0, 20.0), (0.0, 20.0), (0.0, 0.0)], thickness: 0.2)";
    for i in 0..10 {
        for j in 0..10 {
            text += &format!(
                ", Circle(center: ({}, {}), radius: 0.1)",
                1.0 + 2.0 * i as f64,
                2.0 + 2.0 * j as f64
            );
        }
    }
    World::from_ron(&(text + "])"), "fleet.ron".as_ref()).unwrap()
}

/// Per robot, a world of N robots against the same world with its first robot alone, in paired
/// rounds: each round times 200 steps of the N-robot world (every robot on the paper's
/// navigator) and 200 of the one-robot world. The ratio is N robots' step over N one-robot
/// steps: 1 when each robot costs what a robot alone does.
fn paired_fleet_cost() {
    const ROUNDS: usize = 11;
    const STEPS: usize = 200;
    println!("\npaired rounds (median of {ROUNDS}, {STEPS} steps each): N robots' step / (N × one robot's)");
    let navigators = |n: usize| {
        (0..n)
            .map(|_| Box::new(Navigator::new(Controller::default(), NavigatorConfig::default())) as _)
            .collect::<Vec<Box<dyn neurofuzzy_nav::robot::Driver + Send>>>()
    };
    for n in [2, 4, 8, 16] {
        let fleet = fleet_world(n);
        let alone = fleet.robot_alone(0);
        let warm = |w: &World, drivers: usize| {
            let mut sim = Simulation::new(w, endless()).unwrap();
            let mut plugin = neurofuzzy_nav::sim::FleetPlugin(navigators(drivers));
            for _ in 0..100 {
                sim.step(&mut [&mut plugin as &mut dyn Plugin]);
            }
            (sim, plugin)
        };
        let us_per_step = |t: std::time::Instant| t.elapsed().as_secs_f64() * 1e6 / STEPS as f64;
        let run = |(sim, plugin): &mut (Simulation, neurofuzzy_nav::sim::FleetPlugin)| {
            let t = std::time::Instant::now();
            for _ in 0..STEPS {
                sim.step(&mut [plugin as &mut dyn Plugin]);
            }
            us_per_step(t)
        };
        let p = paired(
            ROUNDS,
            || (warm(&fleet, n), warm(&alone, 1)),
            |(a, _)| run(a),
            |(_, b)| run(b) * n as f64,
        );
        println!(
            "fleet/{n}: {n} robots {:.1} µs per step, one robot {:.1} µs × {n}, ratio {:.3}×",
            p.a,
            p.b / n as f64,
            p.ratio
        );
    }
}

criterion_group!(benches, bench);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    // `cargo bench` passes `--bench`; `cargo test --benches` runs each benchmark once, briefly.
    if std::env::args().any(|a| a == "--bench") {
        paired_step_overhead();
        paired_fleet_cost();
    }
}
