//! Sensor noise in the simulated world: range noise and missed echoes, specular misses on flat
//! walls, failing sonars, odometer drift; seeded, so the same seed gives the same trajectory.

mod support;

use neurofuzzy_nav::controllers::{self, Choice};
use neurofuzzy_nav::nav::dead_reckoning::DeadReckoning;
use neurofuzzy_nav::robot::WheelCommand;
use neurofuzzy_nav::robot::noise::{FaultKind, NoiseModel, OdometryNoise, SonarFault, SonarNoise};
use neurofuzzy_nav::robot::sonar::MAX_RANGE;
use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::sim::{ControlContext, DriverPlugin, Plugin, Recorder, SimConfig, Simulation};
use neurofuzzy_nav::world::World;

/// The robot at the origin facing +x, the target far away, and `obstacles`.
fn open_world(obstacles: &str, extra: &str) -> World {
    support::world_from(&format!(
        "World(name: \"open\", robot: (position: (0.0, 0.0), heading_deg: 0.0), target: Fixed((50.0, 50.0)), obstacles: [{obstacles}], time_limit: 60.0, {extra})"
    ))
}

fn with_noise(noise: NoiseModel, seed: u64) -> SimConfig {
    SimConfig { noise: Some(noise), seed, ..SimConfig::default() }
}

/// The front sonar's reading (index 4, straight ahead) at the start, with errors drawn from `seed`.
fn front_seeded(world: &World, noise: NoiseModel, seed: u64) -> f64 {
    Simulation::new(world, with_noise(noise, seed)).unwrap().sensors().sonar[4]
}

fn front(world: &World, noise: NoiseModel) -> f64 {
    front_seeded(world, noise, 0)
}

fn paper_run(world: &World, config: SimConfig) -> (Vec<(f64, f64, f64)>, bool) {
    let mut driver = controllers::build(&Choice::named("paper")).unwrap();
    let mut recorder = Recorder::new();
    let mut sim = Simulation::new(world, config).unwrap();
    let outcome = sim.run(&mut [&mut DriverPlugin(driver.as_mut()) as &mut dyn Plugin, &mut recorder]);
    let poses = recorder.poses().iter().map(|p| (p.position.x, p.position.y, p.heading)).collect();
    (poses, outcome.reached)
}

#[test]
fn the_same_seed_gives_the_same_noisy_trajectory_bit_for_bit() {
    let world = support::world("u_trap");
    let config = |seed| SimConfig { time_limit: Some(120.0), ..with_noise(NoiseModel::typical(), seed) };
    let (a, _) = paper_run(&world, config(7));
    let (b, _) = paper_run(&world, config(7));
    let (c, _) = paper_run(&world, config(8));
    let (exact, _) = paper_run(&world, SimConfig { time_limit: Some(120.0), ..SimConfig::default() });
    assert_eq!(a.len(), 1200);
    assert!(a == b, "same seed, different trajectories");
    let apart = |p: &[(f64, f64, f64)], q: &[(f64, f64, f64)]| {
        p.iter().zip(q).map(|(u, v)| (u.0 - v.0).hypot(u.1 - v.1)).fold(0.0, f64::max)
    };
    assert!(apart(&a, &c) > 0.01, "another seed should change the path: {}", apart(&a, &c));
    assert!(apart(&a, &exact) > 0.01, "the noise should change the path: {}", apart(&a, &exact));
    // Off means off: exact sensors drive exactly as without any noise setting.
    let (off, _) =
        paper_run(&world, SimConfig { time_limit: Some(120.0), ..with_noise(NoiseModel::default(), 99) });
    assert!(off == exact);
}

#[test]
fn readings_spread_by_the_profile_and_miss_echoes() {
    // A wall 1.5 m ahead, across the robot's path: every front reading echoes at normal incidence.
    let world = open_world("Rect(center: (1.7, 0.0), size: (0.2, 6.0))", "");
    // The sonar sits on a 0.1 m ring: the wall face at x = 1.6 is 1.5 m from it.
    assert!((front(&world, NoiseModel::default()) - 1.5).abs() < 1e-6);
    let (mut errors, mut missed) = (Vec::new(), 0usize);
    let samples = 400;
    for seed in 0..samples {
        let r = front_seeded(&world, NoiseModel::typical().scaled(2.0), seed);
        if r == MAX_RANGE {
            missed += 1;
        } else {
            errors.push(r - 1.5);
        }
    }
    let n = errors.len() as f64;
    let sd = (errors.iter().map(|e| e * e).sum::<f64>() / n).sqrt();
    // Twice the profile: σ = 2 · (0.02 + 0.01 · 1.5) = 0.07 m, 10 % missed echoes.
    assert!((sd - 0.07).abs() < 0.01, "σ {sd}");
    assert!((20..=65).contains(&missed), "{missed} of {samples} missed");
}

#[test]
fn flat_walls_met_obliquely_are_not_heard_cylinders_are() {
    let specular = NoiseModel {
        sonar: neurofuzzy_nav::robot::noise::SonarNoise {
            specular_incidence_deg: Some(40.0),
            ..Default::default()
        },
        ..Default::default()
    };
    // A wall through (1.5, 0) turned 60° from facing the robot: the front cone's nearest point is
    // on its edge at 60° − 12.5° = 47.5° incidence, beyond 40°.
    let oblique = open_world("Rect(center: (1.6, 0.0), size: (0.1, 8.0), angle_deg: 60.0)", "");
    let exact = front(&oblique, NoiseModel::default());
    assert!(exact < 1.6, "the exact sonar sees the wall at {exact}");
    assert_eq!(front(&oblique, specular.clone()), MAX_RANGE);
    // Turned only 20°: incidence ≤ 20°, heard.
    let facing = open_world("Rect(center: (1.6, 0.0), size: (0.1, 8.0), angle_deg: 20.0)", "");
    assert_eq!(front(&facing, specular.clone()), front(&facing, NoiseModel::default()));
    // A cylinder off the cone's axis is met on the cone's edge too, but it is not flat.
    let cylinder = open_world("Circle(center: (1.0, 0.3), radius: 0.15)", "");
    let seen = front(&cylinder, NoiseModel::default());
    assert!(seen < 1.1);
    assert_eq!(front(&cylinder, specular), seen);
}

#[test]
fn sonars_fail_when_the_world_file_says() {
    // Faults and levels from the world's own `noise:` section.
    let world = open_world(
        "Rect(center: (1.7, 0.0), size: (0.2, 6.0))",
        "noise: (faults: [(sonar: 4, from_s: 2.0, kind: Dead), (sonar: 3, from_s: 0.0, kind: StuckAt(0.5))]),",
    );
    let mut sim = Simulation::new(&world, SimConfig::default()).unwrap();
    let mut stand = |ctx: &mut ControlContext| *ctx.command = WheelCommand::default();
    let mut front = Vec::new();
    while sim.time() < 3.0 {
        sim.step(&mut [&mut stand as &mut dyn Plugin]);
        front.push((sim.time(), sim.sensors().sonar[4], sim.sensors().sonar[3]));
    }
    for (t, s4, s3) in front {
        assert_eq!(s3, 0.5, "stuck from the start");
        assert!(s3 == sim.sensors().groups.front.min(0.5));
        if t < 1.95 {
            assert!((s4 - 1.5).abs() < 1e-3, "{t}: {s4}");
        } else if t > 2.1 {
            assert_eq!(s4, MAX_RANGE, "{t}: dead");
        }
    }
    // `--noise off` (an exact model in the settings) overrides the world's section.
    let sim = Simulation::new(&world, with_noise(NoiseModel::default(), 0)).unwrap();
    assert!((sim.sensors().sonar[3] - 1.52).abs() < 0.05);
}

#[test]
fn odometer_slip_makes_dead_reckoning_drift() {
    // Driving straight for 40 s: dead reckoning from the odometer against the body's true pose.
    let drift = |noise: NoiseModel, seed: u64| {
        let world = open_world("", "");
        let mut sim = Simulation::new(&world, with_noise(noise, seed)).unwrap();
        let mut reckoning = DeadReckoning::new();
        let dt = sim.control_dt();
        let mut drive = |ctx: &mut ControlContext| {
            reckoning.update(ctx.sim.sensors().odometry, dt);
            *ctx.command = WheelCommand { left: 0.1, right: 0.1 };
        };
        while sim.time() < 40.0 {
            sim.step(&mut [&mut drive as &mut dyn Plugin]);
        }
        let truth = sim.robot().position;
        (reckoning.pose().position.distance(truth), truth)
    };
    let (exact, truth) = drift(NoiseModel::default(), 0);
    assert!(exact < 0.02, "exact odometry: {exact} m after {:?}", truth);
    let noisy: Vec<f64> = (0..5).map(|seed| drift(NoiseModel::typical(), seed).0).collect();
    let mean = noisy.iter().sum::<f64>() / noisy.len() as f64;
    // 4 m driven with up to 3 % slip (distance over-read, up to 12 cm) and wheels mismatched by
    // up to ±0.5 % (a bent line): centimetres to decimetres of drift.
    assert!(mean > 0.02 && mean < 0.5, "drift {noisy:?}");
    assert!(noisy.iter().all(|&d| d > exact), "every noisy seed drifts more than exact odometry: {noisy:?}");
}

#[test]
fn unusable_noise_is_named_with_its_line() {
    let text = "World(name: \"n\", robot: (position: (0.0, 0.0)), target: Fixed((5.0, 0.0)),\n  noise: (\n    sonar: (sigma_m: -0.1),\n  ),\n)";
    let e = World::from_ron(text, "bad.ron".as_ref()).unwrap_err();
    assert_eq!((e.line, e.column), (3, 22), "{e}");
    assert!(e.to_string().starts_with("bad.ron:3:22: ") && e.message.contains("≥ 0"), "{e}");
    let text = "World(name: \"n\", robot: (position: (0.0, 0.0)), target: Fixed((5.0, 0.0)),\n  noise: (faults: [(sonar: 12, from_s: 0.0, kind: Dead)]),\n)";
    let e = World::from_ron(text, "bad.ron".as_ref()).unwrap_err();
    assert_eq!(e.line, 2, "{e}");
    assert!(e.message.contains("no sonar 12"), "{e}");
    let bad = SonarFault { sonar: 1, from_s: 0.0, kind: FaultKind::StuckAt(f64::NAN) };
    let model = NoiseModel { faults: vec![bad], ..Default::default() };
    let world = open_world("", "");
    assert!(Simulation::new(&world, with_noise(model, 0)).is_err());
    let e = Simulation::new(&world, SimConfig { noise_scale: -1.0, ..SimConfig::default() }).err().unwrap();
    assert!(e.to_string().contains("scale"), "{e}");
}

#[test]
fn the_command_line_takes_the_same_options() {
    let world = support::repo("worlds/u_trap.ron");
    let w = world.to_str().unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec!["run", w, "--time-limit", "60", "--json"];
        args.extend_from_slice(extra);
        let (ok, out, err) = support::nfnav(&args, "");
        assert!(ok, "{err}");
        out
    };
    let a = run(&["--noise", "typical", "--seed", "4"]);
    assert_eq!(a, run(&["--noise", "typical", "--seed", "4"]));
    assert_ne!(a, run(&["--noise", "typical", "--seed", "5"]));
    assert_eq!(run(&[]), run(&["--noise", "off", "--seed", "5"]));
    assert_ne!(a, run(&["--noise", "typical", "--noise-scale", "2", "--seed", "4"]));
    let (ok, _, err) = support::nfnav(&["run", w, "--noise", "missing.ron"], "");
    assert!(!ok && err.contains("missing.ron: cannot read file"), "{err}");
}

#[test]
fn the_shipped_noise_files_load() {
    let typical = NoiseModel::load(&support::repo("worlds/noise/typical.ron")).unwrap();
    assert_eq!(typical, NoiseModel::typical(), "worlds/noise/typical.ron should be --noise typical");
    let failing = NoiseModel::load(&support::repo("worlds/noise/failing_sonars.ron")).unwrap();
    assert_eq!(failing.faults.len(), 2);
    assert_eq!(NoiseModel { faults: vec![], ..failing }, NoiseModel::typical());
}

#[test]
fn the_noise_term_files_are_the_typical_profile_with_terms_zeroed() {
    // worlds/noise/terms/: the README's "which part of the noise" tables run these. Each field
    // is either the typical profile's or zero (None), and the names say which are kept.
    let t = NoiseModel::typical();
    // Which of the typical profile's terms each file keeps: range noise, missed echoes,
    // specular misses, the odometer's terms.
    let keeps = |name: &str| {
        let sonar = matches!(name, "sonar_only" | "all_but_missed" | "no_specular");
        let range = sonar || name == "range_only";
        let missed = matches!(name, "sonar_only" | "missed_only" | "no_specular");
        let specular = matches!(name, "sonar_only" | "all_but_missed" | "specular_only");
        let odo = matches!(name, "odometer_only" | "all_but_missed" | "no_specular");
        (range, missed, specular, odo)
    };
    let mut names = Vec::new();
    for entry in std::fs::read_dir(support::repo("worlds/noise/terms")).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_stem().unwrap().to_str().unwrap().to_owned();
        let m = NoiseModel::load(&path).unwrap();
        let (range, missed, specular, odo) = keeps(&name);
        let pick = |keep: bool, v: f64| if keep { v } else { 0.0 };
        let expected = NoiseModel {
            sonar: SonarNoise {
                sigma_m: pick(range, t.sonar.sigma_m),
                range_fraction: pick(range, t.sonar.range_fraction),
                missed_echo_probability: pick(missed, t.sonar.missed_echo_probability),
                specular_incidence_deg: t.sonar.specular_incidence_deg.filter(|_| specular),
                ..t.sonar
            },
            odometry: OdometryNoise {
                slip: pick(odo, t.odometry.slip),
                wheel_mismatch: pick(odo, t.odometry.wheel_mismatch),
                sigma_m_s: pick(odo, t.odometry.sigma_m_s),
                speed_fraction: pick(odo, t.odometry.speed_fraction),
            },
            faults: vec![],
        };
        assert_eq!(m, expected, "{name}");
        names.push(name);
    }
    names.sort();
    assert_eq!(
        names,
        [
            "all_but_missed",
            "missed_only",
            "no_specular",
            "odometer_only",
            "range_only",
            "sonar_only",
            "specular_only"
        ]
    );
}

#[test]
fn the_paper_navigator_still_leaves_the_u_trap_with_typical_noise() {
    // A small honest sample of the Monte Carlo in the README: three seeds of the Fig 12 world.
    let world = support::world("u_trap");
    for seed in 0..3 {
        let mut driver = controllers::build(&Choice::named("paper")).unwrap();
        let mut sim = Simulation::new(&world, with_noise(NoiseModel::typical(), seed)).unwrap();
        let outcome = sim.run(&mut [&mut DriverPlugin(driver.as_mut()) as &mut dyn Plugin]);
        let end = sim.robot().position;
        assert!(outcome.reached && outcome.collisions == 0, "seed {seed}: {outcome:?}");
        assert!(end.distance(neurofuzzy_nav::geometry::Point::new(17.0, 10.0)) <= 0.2 + 1e-9, "{end:?}");
    }
}

#[test]
fn bench_draws_a_seed_per_episode() {
    let suite = support::repo("worlds/u_trap.ron");
    let out = tempfile::tempdir().unwrap();
    let lines = out.path().join("mc.jsonl");
    let (ok, stdout, err) = support::nfnav(
        &[
            "bench",
            suite.to_str().unwrap(),
            "--seeds",
            "3",
            "--noise",
            "typical",
            "--time-limit",
            "100",
            "--out",
            lines.to_str().unwrap(),
        ],
        "",
    );
    assert!(ok, "{err}");
    assert!(stdout.contains("noise typical"), "{stdout}");
    let records: Vec<serde_json::Value> =
        std::fs::read_to_string(&lines).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(records.len(), 3);
    let seeds: std::collections::BTreeSet<u64> =
        records.iter().map(|r| r["seed"].as_u64().unwrap()).collect();
    assert_eq!(seeds.len(), 3, "one seed per replicate");
    let paths: std::collections::BTreeSet<String> =
        records.iter().map(|r| r["path_length_m"].to_string()).collect();
    assert_eq!(paths.len(), 3, "each seed its own noisy run: {paths:?}");
    assert_eq!(records[0]["settings"]["noise"], "typical");
}
