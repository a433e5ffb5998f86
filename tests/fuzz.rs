//! Fuzzing the files users write: world files (text → parse → validate → build the simulation →
//! a short episode with noisy sensors) and parameter and rule files (text → parse → controller →
//! inference). Nothing may panic; every rejection names a line and column inside the text.
//!
//! The texts come from proptest strategies that write RON the way users do: well-formed worlds
//! whose numbers are drawn from ordinary values, the simulator's limits and the corners of `f64`
//! (NaN, ±∞, subnormals, 1e300), and the same texts with a few characters inserted, deleted or
//! truncated. Each run here is a short sample (proptest's 256 cases per target); the full runs
//! (10⁵ cases per target) are `PROPTEST_CASES=100000 cargo test --release --test fuzz`.

mod support;

use std::path::Path;

use neurofuzzy_nav::controllers::{self, Choice};
use neurofuzzy_nav::fuzzy::{Controller, Inputs, Params, RuleBase};
use neurofuzzy_nav::robot::noise::NoiseModel;
use neurofuzzy_nav::ron_file::{FileError, RonFile};
use neurofuzzy_nav::sim::{DriverPlugin, Plugin, SimConfig, Simulation};
use neurofuzzy_nav::world::World;
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence};

fn config() -> Config {
    // PROPTEST_CASES sets the count; failures are kept beside this file for replay.
    Config {
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource("regressions"))),
        ..Config::default()
    }
}

/// Values at the corners: the simulator's limits and those of `f64` (NaN, ±∞, subnormals…).
const SPECIAL: [&str; 25] = [
    "0.0",
    "-0.0",
    "1",
    "-3",
    "1e12",
    "-1e12",
    "1e-9",
    "1e300",
    "-1e300",
    "1e-320",
    "5e-324",
    "NaN",
    "inf",
    "-inf",
    "1e400",
    "1000.0",
    "1000.001",
    "-999.99",
    "2000.1",
    "100.0",
    "100.5",
    "1e6",
    "1000001.0",
    "0.125",
    "0.1249",
];

/// A number as a user (or a careless script) might write it: mostly a sensible value drawn from
/// `lo..hi`, sometimes one from the corners, sometimes any `f64` at all.
fn value(lo: f64, hi: f64) -> impl Strategy<Value = String> {
    prop_oneof![
        150 => (lo..hi).prop_map(|v| format!("{v:.3}")),
        1 => prop::sample::select(SPECIAL.to_vec()).prop_map(String::from),
        1 => any::<f64>().prop_map(|v| format!("{v:?}")),
    ]
}

/// Any number: a coordinate, an angle.
fn number() -> impl Strategy<Value = String> {
    value(-25.0, 25.0)
}

/// A length, radius, speed or time.
fn positive() -> impl Strategy<Value = String> {
    value(0.01, 3.0)
}

/// A probability or a small noise level.
fn level() -> impl Strategy<Value = String> {
    value(0.0, 0.3)
}

fn point() -> impl Strategy<Value = String> {
    (number(), number()).prop_map(|(x, y)| format!("({x}, {y})"))
}

/// Usually `usual` points, sometimes too few.
fn points(usual: std::ops::Range<usize>) -> impl Strategy<Value = String> {
    prop_oneof![39 => prop::collection::vec(point(), usual), 1 => prop::collection::vec(point(), 0..2)]
        .prop_map(|p| p.join(", "))
}

fn shape() -> impl Strategy<Value = String> {
    prop_oneof![
        (point(), positive()).prop_map(|(c, r)| format!("Circle(center: {c}, radius: {r})")),
        (point(), positive(), positive(), number())
            .prop_map(|(c, w, h, a)| format!("Rect(center: {c}, size: ({w}, {h}), angle_deg: {a})")),
        points(3..6).prop_map(|p| format!("Polygon(points: [{p}])")),
        // Convex polygons, which random points seldom make.
        (-20.0..20.0f64, -20.0..20.0f64, 0.05..3.0f64, 3usize..8, 0.0..6.3f64).prop_map(|(x, y, r, n, a)| {
            let p: Vec<String> = (0..n)
                .map(|k| a + k as f64 * std::f64::consts::TAU / n as f64)
                .map(|t| format!("({:.4}, {:.4})", x + r * t.cos(), y + r * t.sin()))
                .collect();
            format!("Polygon(points: [{}])", p.join(", "))
        }),
        (points(2..5), positive()).prop_map(|(p, t)| format!("Polyline(points: [{p}], thickness: {t})")),
    ]
}

fn motion() -> impl Strategy<Value = String> {
    prop_oneof![
        point().prop_map(|p| format!("Fixed({p})")),
        (points(2..4), positive(), prop::sample::select(vec!["Loop", "PingPong", "Once"]))
            .prop_map(|(p, s, r)| format!("Path(points: [{p}], speed: {s}, repeat: {r})")),
        (point(), positive(), number(), number())
            .prop_map(|(c, r, s, a)| format!("Circle(center: {c}, radius: {r}, speed: {s}, start_deg: {a})")),
    ]
}

fn noise() -> impl Strategy<Value = String> {
    let kind = prop_oneof![
        Just("Dead".to_string()),
        Just("Frozen".to_string()),
        positive().prop_map(|d| format!("StuckAt({d})"))
    ];
    let fault =
        (0usize..10, positive(), kind).prop_map(|(s, t, k)| format!("(sonar: {s}, from_s: {t}, kind: {k})"));
    let specular = prop::option::of(value(1.0, 90.0));
    (level(), level(), level(), level(), specular, level(), prop::collection::vec(fault, 0..3)).prop_map(
        |(sigma, frac, miss, short, spec, slip, faults)| {
            let spec = spec.map_or(String::new(), |a| format!("specular_incidence_deg: {a}, "));
            format!(
                "noise: (sonar: (sigma_m: {sigma}, range_fraction: {frac}, missed_echo_probability: {miss}, short_reading_probability: {short}, short_rate_per_m: 2.0, {spec}), odometry: (slip: {slip}), faults: [{}]),",
                faults.join(", ")
            )
        },
    )
}

/// A world file: mostly well-formed, with values from everywhere.
fn world_text() -> impl Strategy<Value = String> {
    (
        point(),
        number(),
        motion(),
        prop::collection::vec(shape(), 0..10),
        prop::collection::vec((shape(), motion()), 0..3),
        prop::option::of(positive()),
        prop::option::of(positive()),
        prop::option::of(noise()),
    )
        .prop_map(|(robot, heading, target, obstacles, movers, time_limit, reach, noise)| {
            let movers: Vec<String> = movers.iter().map(|(s, m)| format!("(shape: {s}, motion: {m})")).collect();
            let mut text = format!(
                "World(\n  name: \"fuzz\",\n  robot: (position: {robot}, heading_deg: {heading}),\n  target: {target},\n  obstacles: [\n    {}\n  ],\n  movers: [{}],\n",
                obstacles.join(",\n    "),
                movers.join(", ")
            );
            if let Some(t) = time_limit {
                text += &format!("  time_limit: {t},\n");
            }
            if let Some(r) = reach {
                text += &format!("  reach_radius: {r},\n");
            }
            if let Some(n) = noise {
                text += &format!("  {n}\n");
            }
            text + ")\n"
        })
}

/// A few edits at random places: inserted characters, deleted runs, a truncation.
fn mutated(text: impl Strategy<Value = String>) -> impl Strategy<Value = String> {
    let edit = (
        0.0..1.0f64,
        0u8..3,
        prop::sample::select(vec![
            '(', ')', '[', ']', ',', ':', '"', '-', '.', 'e', '9', 'x', '\n', '/', 'é', '\0',
        ]),
    );
    (text, prop::collection::vec(edit, 0..3)).prop_map(|(text, edits)| {
        let mut chars: Vec<char> = text.chars().collect();
        for (at, kind, c) in edits {
            let i = ((chars.len() as f64) * at) as usize;
            match kind {
                0 => chars.insert(i.min(chars.len()), c),
                1 => {
                    let end = (i + 1 + (c as usize % 7)).min(chars.len());
                    chars.drain(i.min(end)..end);
                }
                _ => chars.truncate(i),
            }
        }
        chars.into_iter().collect()
    })
}

/// A rejection must point inside the text.
fn check_located(e: &FileError, text: &str) -> Result<(), TestCaseError> {
    let lines = text.split('\n').count();
    prop_assert!(e.line >= 1 && e.line <= lines, "line {} of {lines}: {e}", e.line);
    prop_assert!(e.column >= 1, "{e}");
    prop_assert!(!e.message.is_empty());
    Ok(())
}

/// Text → world → simulation → one simulated second with the paper navigator and noisy sensors.
fn world_pipeline(text: &str, seed: u64) -> Result<(), TestCaseError> {
    let world = match World::from_ron(text, Path::new("fuzz.ron")) {
        Ok(w) => w,
        Err(e) => return check_located(&e, text),
    };
    let noise = world.noise.clone().or(Some(NoiseModel::typical()));
    let config = SimConfig { time_limit: Some(1.0), noise, seed, ..SimConfig::default() };
    let Ok(mut sim) = Simulation::new(&world, config) else { return Ok(()) };
    let mut driver = controllers::build(&Choice::named("paper")).unwrap();
    let outcome = sim.run(&mut [&mut DriverPlugin(driver.as_mut()) as &mut dyn Plugin]);
    prop_assert!(outcome.time_s > 0.0 && outcome.time_s <= 1.0 + 1e-9, "{outcome:?}");
    let r = sim.robot();
    prop_assert!(r.position.x.is_finite() && r.position.y.is_finite() && r.heading.is_finite(), "{r:?}");
    prop_assert!(sim.sensors().sonar.iter().all(|d| d.is_finite()));
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn world_files_never_panic(text in prop_oneof![3 => world_text(), 2 => mutated(world_text())], seed in any::<u64>()) {
        world_pipeline(&text, seed)?;
    }

    #[test]
    fn shipped_world_files_edited_never_panic(
        text in mutated(prop::sample::select(shipped_worlds())),
        seed in any::<u64>(),
    ) {
        world_pipeline(&text, seed)?;
    }

    #[test]
    fn parameter_and_rule_files_never_panic(
        params in mutated(numbers_replaced(Params::paper_tuned().to_ron().unwrap())),
        rules in mutated(terms_replaced(RuleBase::paper_all().to_ron().unwrap())),
        u in prop::array::uniform5(prop_oneof![any::<f64>(), -500.0..500.0f64]),
    ) {
        let p = Params::from_ron(&params, Path::new("params.ron"));
        let r = RuleBase::from_ron(&rules, Path::new("rules.ron"));
        if let Err(e) = &p { check_located(e, &params)?; }
        if let Err(e) = &r { check_located(e, &rules)?; }
        if let (Ok(p), Ok(r)) = (p, r) {
            let c = Controller::new(p, r);
            let (lo, hi) = c.params().output_bounds();
            let a = c.infer(&Inputs { d_left: u[0], d_front: u[1], d_right: u[2], target_bearing: u[3], speed: u[4] });
            for v in [a.left, a.right] {
                // Outputs in m/s²; the bounds are the output centres', in cm/s².
                prop_assert!(v.is_finite() && v * 100.0 >= lo - 1e-9 && v * 100.0 <= hi + 1e-9, "{v} not in [{lo}, {hi}] cm/s²");
            }
        }
    }
}

/// The shipped worlds' texts (the small ones: BARN's 300 add nothing new to parse).
fn shipped_worlds() -> Vec<String> {
    let dir = support::repo("worlds");
    let mut texts: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .map(|p| std::fs::read_to_string(p).unwrap())
        .collect();
    texts.sort();
    texts
}

/// `text` with some of its numbers replaced by others from [`number`].
fn numbers_replaced(text: String) -> impl Strategy<Value = String> {
    let count =
        text.split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-')).filter(|w| !w.is_empty()).count();
    prop::collection::vec((0..count.max(1), number()), 0..4).prop_map(move |swaps| {
        let mut words: Vec<String> = Vec::new();
        let mut current = String::new();
        for c in text.chars() {
            if c.is_ascii_digit() || c == '.' || c == '-' {
                current.push(c);
            } else {
                if !current.is_empty() {
                    words.push(std::mem::take(&mut current));
                }
                words.push(c.to_string());
            }
        }
        words.push(current);
        let numeric: Vec<usize> = (0..words.len())
            .filter(|&i| words[i].chars().next().is_some_and(|c| c.is_ascii_digit() || c == '-'))
            .collect();
        for (k, v) in swaps {
            if let Some(&i) = numeric.get(k % numeric.len().max(1)) {
                words[i] = v;
            }
        }
        words.concat()
    })
}

/// `text` with some term names swapped for other names (valid or not) and rule ids changed.
fn terms_replaced(text: String) -> impl Strategy<Value = String> {
    let names = vec![
        "Near", "Far", "Left", "Center", "Right", "Slow", "Fast", "PB", "PS", "Z", "NS", "NB", "Middle",
        "near",
    ];
    let words = ["Near", "Far", "Left", "Center", "Right", "Slow", "Fast", "PB", "PS", "NS", "NB"];
    prop::collection::vec((0usize..200, prop::sample::select(names), 0u16..60), 0..4).prop_map(move |swaps| {
        let mut out = text.clone();
        for (k, name, id) in swaps {
            let hits: Vec<(usize, &str)> =
                words.iter().flat_map(|w| out.match_indices(w).collect::<Vec<_>>()).collect();
            if let Some(&(at, w)) = hits.get(k % hits.len().max(1)) {
                out.replace_range(at..at + w.len(), name);
            }
            if let Some(at) = out.match_indices("id: ").map(|(i, _)| i).nth(k % 48) {
                let end = at + 4 + out[at + 4..].find(',').unwrap_or(0);
                out.replace_range(at + 4..end, &id.to_string());
            }
        }
        out
    })
}

// Valid-but-extreme worlds: each either runs to a sane end or is refused with its line.

fn run_extreme(text: &str, seconds: f64) -> (neurofuzzy_nav::sim::Outcome, Simulation) {
    let world = World::from_ron(text, Path::new("extreme.ron")).unwrap_or_else(|e| panic!("{e}"));
    let mut sim =
        Simulation::new(&world, SimConfig { time_limit: Some(seconds), ..SimConfig::default() }).unwrap();
    let mut driver = controllers::build(&Choice::named("paper")).unwrap();
    let outcome = sim.run(&mut [&mut DriverPlugin(driver.as_mut()) as &mut dyn Plugin]);
    let r = sim.robot();
    assert!(r.position.x.is_finite() && r.position.y.is_finite() && r.heading.is_finite(), "{r:?}");
    (outcome, sim)
}

fn refused(text: &str) -> FileError {
    World::from_ron(text, Path::new("extreme.ron")).expect_err("should be refused")
}

#[test]
fn coordinates_beyond_the_physics_are_refused_with_their_line() {
    let e =
        refused("World(name: \"far\",\n  robot: (position: (1e12, 0.0)),\n  target: Fixed((1e12, 5.0)),\n)");
    assert_eq!((e.line, e.column), (2, 3), "{e}");
    assert!(e.message.contains("1000000000000.0 is beyond the simulator's limit of 1000 m"), "{e}");
    // At the limit the robot still drives: 1000 m out, a 3 m trip.
    let (o, _) = run_extreme(
        "World(name: \"edge\", robot: (position: (997.0, -1000.0)), target: Fixed((1000.0, -1000.0)))",
        60.0,
    );
    assert!(o.reached && o.path_length_m > 2.7, "{o:?}");
}

#[test]
fn vanishing_obstacles_and_zero_length_paths_run() {
    let (o, sim) = run_extreme(
        "World(name: \"tiny\", robot: (position: (0.0, 0.0)), target: Path(points: [(3.0, 0.0), (3.0, 0.0)], speed: 0.1),
          obstacles: [Circle(center: (1.0, 2.0), radius: 1e-9), Rect(center: (2.0, -1.0), size: (1e-9, 1e-9)),
                      Polyline(points: [(1.5, 1.0), (1.5, 1.0)], thickness: 1e-9)],
          movers: [(shape: Circle(center: (0.0, 0.0), radius: 1e-9), motion: Path(points: [(2.0, 2.0), (2.0, 2.0)], speed: 100.0))])",
        60.0,
    );
    assert!(o.reached, "{o:?}");
    assert_eq!(sim.target_position(), neurofuzzy_nav::geometry::Point::new(3.0, 0.0));
}

#[test]
fn thousands_of_overlapping_obstacles_run() {
    // 2 000 discs heaped on the same 4 m × 4 m: one blob the robot has to go round.
    let discs: Vec<String> = (0..2000)
        .map(|k| {
            format!(
                "Circle(center: ({:.3}, {:.3}), radius: 0.5)",
                5.0 + (k % 40) as f64 * 0.1,
                -2.0 + (k / 40) as f64 * 0.08
            )
        })
        .collect();
    let text = format!(
        "World(name: \"heap\", robot: (position: (0.0, 0.0)), target: Fixed((12.0, 0.0)), obstacles: [{}])",
        discs.join(", ")
    );
    let (o, sim) = run_extreme(&text, 30.0);
    assert_eq!(o.collisions, 0, "{o:?}");
    assert!(sim.robot().position.x > 1.0, "the robot drives: {:?}", sim.robot().position);
}

#[test]
fn absurd_speeds_and_time_limits_are_refused_huge_angles_are_wrapped() {
    let e = refused(
        "World(name: \"fast\", robot: (position: (0.0, 0.0)),\n  target: Circle(center: (3.0, 0.0), radius: 1.0, speed: 1e300),\n)",
    );
    assert_eq!(e.line, 2, "{e}");
    assert!(e.message.contains("1e300 is beyond the simulator's limit of 100 m/s"), "{e}");
    let e = refused(
        "World(name: \"long\", robot: (position: (0.0, 0.0)), target: Fixed((3.0, 0.0)),\n  time_limit: 1e300)",
    );
    assert_eq!((e.line, e.column), (2, 3), "{e}");
    // A heading of 1e300 degrees is some heading: the episode runs with a finite pose.
    let (o, _) = run_extreme(
        "World(name: \"spin\", robot: (position: (0.0, 0.0), heading_deg: 1e300), target: Fixed((3.0, 0.0)), obstacles: [Rect(center: (0.0, 5.0), size: (1.0, 1.0), angle_deg: -1e300)])",
        60.0,
    );
    assert!(o.reached, "{o:?}");
}

#[test]
fn files_that_are_not_utf8_name_the_first_bad_byte() {
    let dir = tempfile::tempdir().unwrap();
    let bytes = b"// a comment\nSuite(name: \"caf\xe9\", worlds: [])\n";
    for name in ["world.ron", "suite.ron", "params.ron"] {
        let path = dir.path().join(name);
        std::fs::write(&path, bytes).unwrap();
        let e = match name {
            "world.ron" => World::load(&path).err().map(|e| e.to_string()),
            "suite.ron" => neurofuzzy_nav::bench::suite::Suite::load(&path).err().map(|e| e.to_string()),
            _ => Params::load(&path).err().map(|e| e.to_string()),
        }
        .expect("not UTF-8: refused");
        assert!(e.contains(&format!("{name}:2:17: not UTF-8 text: invalid byte at offset 29")), "{e}");
    }
}
