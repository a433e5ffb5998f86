//! What each layer of the crate may use. The controllers (the paper's navigator, the robust
//! navigator, the baselines, their registry) and what they are built from see only what a robot
//! has: they must build without the simulator, the training tools, the loggers or the benchmark
//! runner, which see ground truth. The compiler does not keep a module from importing a sibling,
//! so this test reads the code: no line of these modules, outside comments, names those paths.

use std::path::{Path, PathBuf};

/// The modules a controller is built from, and the controllers themselves.
const ROBOT_SIDE: [&str; 11] = [
    "src/fuzzy",
    "src/learn",
    "src/robot",
    "src/nav",
    "src/baselines",
    "src/planner",
    "src/world",
    "src/geometry.rs",
    "src/controllers.rs",
    "src/telemetry.rs",
    "src/ron_file",
];

/// What sees the simulation's ground truth.
const SIMULATOR_SIDE: [&str; 5] =
    ["crate::sim", "super::sim", "crate::training", "crate::rerun_log", "crate::bench"];

/// The physics engine, which only the simulator and the world's collider shapes
/// (`world::shapes`) use.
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

/// The crate's top-level modules from the bottom up: each may use only those on a lower line
/// (never one on its own line or above), so there is no cycle between folders and no arrow
/// upwards. `prelude` and the binary's `cli` stand above everything.
const LAYERS: &[&[&str]] = &[
    &["ron_file"],
    &["geometry"],
    &["telemetry"],
    &["fuzzy", "robot"],
    &["learn", "world"],
    &["planner"],
    &["nav"],
    &["baselines", "sim"],
    &["controllers", "training"],
    &["rerun_log", "bench"],
];

/// The top-level modules a module's files name with `crate::…`, outside comments.
fn imports_of(module: &str) -> Vec<(String, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    for place in [root.join(module), root.join(format!("{module}.rs"))] {
        if place.exists() {
            rust_files(&place, &mut files);
        }
    }
    assert!(!files.is_empty(), "no module `{module}`");
    let mut found = Vec::new();
    for file in &files {
        for line in std::fs::read_to_string(file).unwrap().lines() {
            let code = line.trim_start();
            if code.starts_with("//") {
                continue;
            }
            for (i, _) in code.match_indices("crate::") {
                let name: String =
                    code[i + 7..].chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                if name != module && !name.is_empty() {
                    found.push((name, format!("{}: {code}", file.strip_prefix(&root).unwrap().display())));
                }
            }
        }
    }
    found
}

#[test]
fn every_module_uses_only_the_layers_below_it() {
    let rank = |m: &str| LAYERS.iter().position(|l| l.contains(&m));
    let mut wrong = Vec::new();
    for (r, layer) in LAYERS.iter().enumerate() {
        for module in *layer {
            for (used, line) in imports_of(module) {
                match rank(&used) {
                    Some(u) if u < r => {}
                    Some(_) => wrong.push(format!("`{module}` uses `{used}` (not below it): {line}")),
                    None => wrong.push(format!("`{module}` uses `{used}`, which has no layer: {line}")),
                }
            }
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    // Every module of the crate has its layer.
    let lib = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("src/lib.rs")).unwrap();
    for line in lib.lines().filter_map(|l| l.strip_prefix("pub mod ")) {
        let m = line.trim_end_matches(';');
        assert!(m == "prelude" || rank(m).is_some(), "module `{m}` has no layer");
    }
}

/// The checks are not blind: they find the uses where they are allowed.
#[test]
fn the_layer_check_finds_the_simulators_own_uses() {
    let found = uses(&["src/sim"], &PHYSICS);
    assert!(found.iter().any(|l| l.contains("use rapier2d")), "{found:?}");
    let found = uses(&["src/training", "src/bench"], &SIMULATOR_SIDE);
    assert!(
        found.iter().any(|l| l.starts_with("src/training/") && l.contains("use crate::sim")),
        "{found:?}"
    );
    let nav = imports_of("nav");
    assert!(nav.iter().any(|(m, _)| m == "fuzzy") && nav.iter().any(|(m, _)| m == "robot"), "{nav:?}");
}
