//! What each layer of the crate may use. The controllers (the paper's navigator, the robust
//! navigator, the baselines, their registry) and what they are built from see only what a robot
//! has: they must build without the simulator, the training tools, the loggers or the benchmark
//! runner, which see ground truth. The compiler does not keep a module from importing a sibling,
//! so this test reads the code: no line of these modules, outside comments, names those paths.

use std::path::{Path, PathBuf};

/// The modules a controller is built from, and the controllers themselves.
const ROBOT_SIDE: [&str; 10] = [
    "src/fuzzy",
    "src/learn",
    "src/robot",
    "src/nav",
    "src/baselines",
    "src/planner",
    "src/world",
    "src/controllers.rs",
    "src/telemetry.rs",
    "src/ron_file.rs",
];

/// What sees the simulation's ground truth.
const SIMULATOR_SIDE: [&str; 5] =
    ["crate::sim", "super::sim", "crate::training", "crate::rerun_log", "crate::bench"];

/// The physics engine, which only the simulator and the world's collider shapes
/// (`world::geometry`) use.
const PHYSICS: [&str; 2] = ["rapier2d", "parry2d"];

fn rust_files(path: &Path, out: &mut Vec<PathBuf>) {
    if path.is_dir() {
        for entry in std::fs::read_dir(path).unwrap() {
            rust_files(&entry.unwrap().path(), out);
        }
    } else if path.extension().is_some_and(|e| e == "rs") {
        out.push(path.to_path_buf());
    }
}

/// Every line, outside comments, of the files under `places` that names one of `paths`.
fn uses(places: &[&str], paths: &[&str]) -> Vec<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for place in places {
        rust_files(&root.join(place), &mut files);
    }
    assert!(!files.is_empty(), "no files under {places:?}");
    let mut found = Vec::new();
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap();
        for (i, line) in text.lines().enumerate() {
            let code = line.trim_start();
            if code.starts_with("//") {
                continue;
            }
            for path in paths {
                if code.contains(path) {
                    found.push(format!("{}:{}: {}", file.strip_prefix(root).unwrap().display(), i + 1, code));
                }
            }
        }
    }
    found
}

#[test]
fn the_controllers_build_without_the_simulator() {
    let found = uses(&ROBOT_SIDE, &SIMULATOR_SIDE);
    assert!(found.is_empty(), "the robot side uses the simulator's side:\n{}", found.join("\n"));
    let controllers =
        ["src/fuzzy", "src/learn", "src/robot", "src/nav", "src/baselines", "src/controllers.rs"];
    let found = uses(&controllers, &PHYSICS);
    assert!(found.is_empty(), "a controller uses the physics engine:\n{}", found.join("\n"));
}

/// The check is not blind: it finds the uses where they are allowed.
#[test]
fn the_layer_check_finds_the_simulators_own_uses() {
    let found = uses(&["src/sim"], &PHYSICS);
    assert!(found.iter().any(|l| l.contains("use rapier2d")), "{found:?}");
    let found = uses(&["src/training", "src/bench"], &SIMULATOR_SIDE);
    assert!(
        found.iter().any(|l| l.starts_with("src/training/") && l.contains("use crate::sim")),
        "{found:?}"
    );
}
