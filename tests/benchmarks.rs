//! The benchmark instrument: BARN's worlds imported exactly, seeded generators, the optimal
//! path, and `nfnav bench` giving the same records however it is split up.

mod support;

use std::path::Path;

use neurofuzzy_nav::bench::barn;
use neurofuzzy_nav::bench::generate::{self, Kind};
use neurofuzzy_nav::bench::{Record, Status, Summary};
use neurofuzzy_nav::geometry::{Point, polyline_length};
use neurofuzzy_nav::planner::{self, PlanError, PlannerConfig};
use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::world::{Motion, Obstacle, World};
use support::{nfnav, repo, world_from};

fn fixture(name: &str) -> std::path::PathBuf {
    repo(&format!("tests/fixtures/barn/{name}"))
}

fn circles(w: &World) -> Vec<(f64, f64, f64)> {
    w.obstacles
        .iter()
        .map(|o| match o {
            Obstacle::Circle { center, radius } => (center.x, center.y, *radius),
            other => panic!("not a cylinder: {other:?}"),
        })
        .collect()
}

#[test]
fn barn_worlds_are_imported_exactly() {
    let w = barn::import(&fixture("world_0.world"), Some(&fixture("path_files/path_0.npy"))).unwrap();
    let c = circles(&w);
    // Counted in the SDF with an XML parser of another language (Python's ElementTree).
    assert_eq!(c.len(), 209);
    assert!(c.iter().all(|&(_, _, r)| r == 0.075));
    assert_eq!(c[0], (-0.075, 0.075, 0.075));
    assert_eq!(c[100], (-4.425, 5.775, 0.075));
    assert_eq!(c[208], (-0.075, 9.525, 0.075));
    assert_eq!((w.robot.position, w.robot.heading_deg), (Point::new(-2.25, 3.0), 90.0));
    assert_eq!(w.target, Motion::Fixed(Point::new(-2.25, 13.0)));
    assert_eq!(w.reach_radius, 1.0);
    assert_eq!(w.time_limit, 1333.3, "100 s × 2 m/s / 0.15 m/s");
    // run.py's path length for world 0: start, 43 cells (one repeated), goal.
    assert_eq!(w.reference_path.len(), 44);
    assert_eq!(w.reference_path[1], Point::new(-0.675, 5.075));
    assert!((polyline_length(&w.reference_path) - 13.592297899509818).abs() < 1e-6);

    let w7 = barn::import(&fixture("world_7.world"), None).unwrap();
    assert_eq!(circles(&w7).len(), 207);
    assert!(w7.reference_path.is_empty());
    assert_eq!(barn::path_file_for(&fixture("world_7.world")), None);
    assert_eq!(barn::path_file_for(&fixture("world_0.world")), Some(fixture("path_files/path_0.npy")));

    // Our robot's disc is half a Jackal: its optimal path into the 1 m disc is shorter than
    // BARN's (grid path to the goal point), and longer than the straight 9 m.
    let plan = planner::shortest_path(&w, &PlannerConfig::default()).unwrap();
    assert!(plan.length > 9.0 && plan.length < polyline_length(&w.reference_path), "{}", plan.length);
}

#[test]
fn nfnav_import_barn_writes_valid_world_files() {
    let dir = tempfile::tempdir().unwrap();
    let fixtures = fixture("");
    let (ok, out, err) =
        nfnav(&["import", "barn", fixtures.to_str().unwrap(), "-o", dir.path().to_str().unwrap()], "");
    assert!(ok, "{err}");
    assert!(out.contains("2 BARN worlds (1 with an optimal path)"), "{out}");
    let w0 = World::load(&dir.path().join("world_0.ron")).unwrap();
    let direct = barn::import(&fixture("world_0.world"), Some(&fixture("path_files/path_0.npy"))).unwrap();
    assert_eq!(w0, direct, "the file holds exactly the imported world");
    let (ok, out, err) = nfnav(&["check", dir.path().join("world_7.ron").to_str().unwrap()], "");
    assert!(ok && out.contains("207 obstacles (207 Circle)"), "{out}{err}");
}

#[test]
fn a_damaged_barn_file_is_an_error_with_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(fixture("world_0.world")).unwrap();
    let bad = dir.path().join("world_3.world");
    // A radius that is not a number, in the first cylinder's collision (line 101 of the file).
    let line = text.lines().position(|l| l.contains("<radius>0.075000</radius>")).unwrap() + 1;
    std::fs::write(&bad, text.replacen("<radius>0.075000</radius>", "<radius>abc</radius>", 1)).unwrap();
    let e = barn::import(&bad, None).unwrap_err();
    assert_eq!(e.line, line, "{e}");
    assert!(e.message.contains("unit_cylinder_0") && e.message.contains("`abc` is not a number"), "{e}");
    std::fs::write(&bad, &text[..20_000]).unwrap();
    let e = barn::import(&bad, None).unwrap_err();
    assert!(e.line > 0 && e.message.contains("not an SDF (XML) file"), "{e}");
    let npy = dir.path().join("path_3.npy");
    std::fs::write(&npy, b"\x93NUMPY\x01\x00garbage").unwrap();
    let e = barn::import(&fixture("world_0.world"), Some(&npy)).unwrap_err();
    assert!(e.to_string().starts_with(npy.to_str().unwrap()) && e.message.contains("NumPy"), "{e}");
}

#[test]
fn generators_are_seeded_valid_and_solvable() {
    for name in Kind::NAMES {
        let kind = Kind::default_named(name).unwrap();
        for i in 0..3 {
            let a = generate::generate(&kind, 11, i).unwrap();
            let b = generate::generate(&kind, 11, i).unwrap();
            assert_eq!(a.to_ron().unwrap(), b.to_ron().unwrap(), "{name} {i}: same seed, same world");
            // What a file of it holds is a valid world (as `nfnav check` sees it)...
            let back = World::from_ron(&a.to_ron().unwrap(), "g.ron".as_ref()).unwrap();
            assert_eq!(back, a);
            // ...and solvable for the robot's disc.
            let plan = planner::shortest_path(&a, &PlannerConfig::default()).unwrap();
            assert!(plan.length > 1.0, "{name} {i}: {}", plan.length);
            assert!(a.time_limit >= 17.5 * plan.length / 0.15 - 1e-6, "{name} {i}: the time-limit rule");
        }
        let other = generate::generate(&kind, 12, 0).unwrap();
        assert_ne!(other, generate::generate(&kind, 11, 0).unwrap(), "{name}: another seed, another world");
    }
    // The kinds are what they say.
    let crossing = generate::generate(&Kind::default_named("crossing").unwrap(), 11, 0).unwrap();
    assert!(!crossing.movers.is_empty());
    for m in &crossing.movers {
        let Motion::Path { speed, .. } = m.motion else { panic!("a mover on a path") };
        assert!((0.03..=0.12).contains(&speed), "{speed}");
    }
    let maze = generate::generate(&Kind::default_named("maze").unwrap(), 11, 0).unwrap();
    assert!(maze.obstacles.iter().all(|o| matches!(o, Obstacle::Rect { .. })));
}

#[test]
fn nfnav_generate_writes_the_same_bytes_for_a_seed() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    for dir in [&a, &b] {
        let (ok, _, err) = nfnav(
            &["generate", "traps", "--seed", "3", "--count", "3", "-o", dir.path().to_str().unwrap()],
            "",
        );
        assert!(ok, "{err}");
    }
    let mut names: Vec<_> = std::fs::read_dir(a.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    names.sort();
    assert_eq!(names.len(), 3);
    for n in names {
        let (x, y) = (std::fs::read(a.path().join(&n)).unwrap(), std::fs::read(b.path().join(&n)).unwrap());
        assert_eq!(x, y, "{n:?}");
        let (ok, _, err) = nfnav(&["check", a.path().join(&n).to_str().unwrap()], "");
        assert!(ok, "{err}");
    }
    // Parameters from RON text.
    let (ok, _, err) = nfnav(
        &[
            "generate",
            "clutter",
            "--seed",
            "1",
            "--count",
            "1",
            "--params",
            "Clutter((fill: (0.2, 0.2)))",
            "-o",
            a.path().to_str().unwrap(),
        ],
        "",
    );
    assert!(ok, "{err}");
    let (ok, _, err) = nfnav(
        &[
            "generate",
            "maze",
            "--seed",
            "1",
            "--params",
            "Maze((cell: 0.4))",
            "-o",
            a.path().to_str().unwrap(),
        ],
        "",
    );
    assert!(!ok && err.contains("twice the robot's diameter"), "{err}");
}

#[test]
fn the_optimal_path_is_straight_in_the_open_and_hugs_a_wall_around_it() {
    let open = world_from(
        "World(name: \"o\", robot: (position: (0.0, 0.0)), target: Fixed((10.0, 0.0)), reach_radius: 0.2)",
    );
    let plan = planner::shortest_path(&open, &PlannerConfig::default()).unwrap();
    assert!((plan.length - 9.8).abs() < 1e-9, "straight into the disc: {}", plan.length);
    assert_eq!(plan.points.len(), 2);

    // A wall from y = −2 to 2 at x = 5 (0.2 m thick) between the start and the target. The robot's
    // centre keeps 0.125 m from it: tangent to the rounded corner at (4.9, 2), along the top, and
    // tangent from the corner at (5.1, 2) to the target's disc.
    let wall = world_from(
        "World(name: \"w\", robot: (position: (0.0, 0.0)), target: Fixed((10.0, 0.0)), reach_radius: 0.2, obstacles: [Rect(center: (5.0, 0.0), size: (0.2, 4.0))])",
    );
    let plan = planner::shortest_path(&wall, &PlannerConfig::default()).unwrap();
    let r = 0.125;
    let tangent = |p: Point, c: Point| (p.distance(c).powi(2) - r * r).sqrt();
    let (c1, c2) = (Point::new(4.9, 2.0), Point::new(5.1, 2.0));
    let (s, t) = (Point::new(0.0, 0.0), Point::new(10.0, 0.0));
    // Arc on each corner circle between the tangent from the end point and the top (+y).
    let arc = |p: Point, c: Point| {
        let d = p.distance(c);
        let to_p = (p.y - c.y).atan2(p.x - c.x);
        let tangent_dir = to_p + if p.x < c.x { -(r / d).acos() } else { (r / d).acos() };
        let turn = (tangent_dir - std::f64::consts::FRAC_PI_2).rem_euclid(std::f64::consts::TAU);
        r * turn.min(std::f64::consts::TAU - turn)
    };
    let exact = tangent(s, c1) + arc(s, c1) + 0.2 + arc(t, c2) + tangent(t, c2) - 0.2;
    let err = (plan.length - exact).abs() / exact;
    assert!(err < 0.01, "planned {} vs exact {exact} ({:.3} %)", plan.length, 100.0 * err);

    let walled_in = world_from(
        "World(name: \"x\", robot: (position: (0.0, 0.0)), target: Fixed((5.0, 0.0)), obstacles: [Polyline(points: [(4.0, -1.0), (6.0, -1.0), (6.0, 1.0), (4.0, 1.0), (4.0, -1.0)], thickness: 0.1)])",
    );
    assert_eq!(planner::shortest_path(&walled_in, &PlannerConfig::default()), Err(PlanError::NoPath));
}

/// A small suite: two reachable worlds, one whose target is walled in, one malformed file.
fn small_suite(dir: &Path) {
    let world = |name: &str, extra: &str| {
        format!(
            "World(name: \"{name}\", robot: (position: (0.0, 0.0)), target: Fixed((2.5, 0.0)), time_limit: 120.0, {extra})"
        )
    };
    std::fs::write(dir.join("a_open.ron"), world("open", "")).unwrap();
    std::fs::write(
        dir.join("b_post.ron"),
        world("post", "obstacles: [Circle(center: (1.3, 0.05), radius: 0.1)]"),
    )
    .unwrap();
    std::fs::write(
        dir.join("c_walled.ron"),
        world("walled", "obstacles: [Polyline(points: [(2.0, -0.6), (3.0, -0.6), (3.0, 0.6), (2.0, 0.6), (2.0, -0.6)], thickness: 0.1)]"),
    )
    .unwrap();
    std::fs::write(dir.join("d_broken.ron"), "World(name: \"broken\", robot: (position: (0.0, 0.0),\n")
        .unwrap();
}

fn records(path: &Path) -> Vec<Record> {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.ends_with('\n'), "whole lines only");
    text.lines().map(|l| serde_json::from_str(l).unwrap()).collect()
}

fn comparable(mut rs: Vec<Record>) -> Vec<Record> {
    rs.sort_by_key(|r| r.episode);
    rs.iter().map(Record::without_timing).collect()
}

#[test]
fn shards_and_threads_give_the_same_records_and_summaries() {
    let dir = tempfile::tempdir().unwrap();
    let suite = dir.path().join("suite");
    std::fs::create_dir(&suite).unwrap();
    small_suite(&suite);
    let out = |name: &str| dir.path().join(name);
    let run = |extra: &[&str], file: &str| {
        let o = out(file);
        let mut args = vec!["bench", suite.to_str().unwrap(), "--seeds", "2", "--out", o.to_str().unwrap()];
        args.extend_from_slice(extra);
        let (ok, stdout, err) = nfnav(&args, "");
        assert!(ok, "{err}");
        stdout
    };
    let one = run(&["--jobs", "1"], "one.jsonl");
    let two = run(&["--jobs", "2"], "two.jsonl");
    run(&["--shard", "0/3"], "s0.jsonl");
    run(&["--shard", "1/3"], "s1.jsonl");
    run(&["--shard", "2/3"], "s2.jsonl");
    let (a, b) = (records(&out("one.jsonl")), records(&out("two.jsonl")));
    assert_eq!(a.len(), 8, "4 worlds × 2 seeds");
    assert_eq!(comparable(a.clone()), comparable(b));
    let mut shards: Vec<Record> =
        ["s0.jsonl", "s1.jsonl", "s2.jsonl"].iter().flat_map(|f| records(&out(f))).collect();
    assert_eq!(shards.len(), 8);
    shards.sort_by_key(|r| r.episode);
    assert_eq!(comparable(a.clone()), comparable(shards));
    assert_eq!(one, two, "the printed summary too");

    // What each world did, from the records.
    let by_world = |id: &str| a.iter().filter(|r| r.world_id.ends_with(id)).collect::<Vec<_>>();
    for r in by_world("a_open.ron").into_iter().chain(by_world("b_post.ron")) {
        assert_eq!(r.status, Status::Success, "{r:?}");
        // At least the optimal path, but for the planner's grid (its corners are up to a few
        // millimetres off).
        let ratio = r.path_ratio.unwrap();
        assert!((0.99..1.5).contains(&ratio), "{ratio}");
        assert!(r.barn_score.unwrap() > 0.1);
    }
    for r in by_world("c_walled.ron") {
        assert_eq!(r.status, Status::Error);
        assert!(r.error.as_deref().unwrap().contains("unsolvable"), "{r:?}");
    }
    for r in by_world("d_broken.ron") {
        assert_eq!(r.status, Status::Error);
        assert!(r.error.as_deref().unwrap().contains("d_broken.ron:1:"), "{r:?}");
    }
    assert_ne!(a[0].seed, a[1].seed, "each replicate its own seed");

    // Summaries of the saved lines: the shards merge into the whole run's table.
    let summarize = |files: &[&str]| {
        let mut args = vec!["bench", "summarize"];
        let paths: Vec<String> = files.iter().map(|f| out(f).display().to_string()).collect();
        args.extend(paths.iter().map(|s| s.as_str()));
        nfnav(&args, "")
    };
    let (ok, whole, _) = summarize(&["one.jsonl"]);
    assert!(ok);
    assert_eq!(whole, one);
    let (ok, merged, err) = summarize(&["s0.jsonl", "s1.jsonl", "s2.jsonl"]);
    assert!(ok, "{err}");
    assert_eq!(merged, one);
    let (ok, _, err) = summarize(&["s0.jsonl", "s1.jsonl"]);
    assert!(!ok && err.contains("2 of 8 episodes are missing"), "{err}");
    assert!(err.contains("from shard 2/3 (all 2 of its episodes)"), "which shard: {err}");
    let (ok, _, err) = summarize(&["s0.jsonl", "s0.jsonl", "s1.jsonl", "s2.jsonl"]);
    assert!(!ok && err.contains("more than once"), "{err}");
    // An interrupted run's partial last line is left out, not an error.
    let mut text = std::fs::read_to_string(out("one.jsonl")).unwrap();
    text.push_str("{\"suite\": \"suite\", \"wor");
    std::fs::write(out("cut.jsonl"), text).unwrap();
    let (ok, cut, err) = summarize(&["cut.jsonl"]);
    assert!(ok && cut == one && err.contains("incomplete last line"), "{err}");
}

#[test]
fn the_summary_is_the_count_of_its_lines() {
    let dir = tempfile::tempdir().unwrap();
    small_suite(dir.path());
    let file = dir.path().join("r.jsonl");
    let (ok, table, err) =
        nfnav(&["bench", dir.path().to_str().unwrap(), "--out", file.to_str().unwrap()], "");
    assert!(ok, "{err}");
    let rs = records(&file);
    let summary = Summary::of(&rs);
    assert_eq!(summary.rows.len(), 1);
    let row = &summary.rows[0];
    assert_eq!((row.episodes, row.errors, row.successes, row.collisions, row.timeouts), (4, 2, 2, 0, 0));
    assert_eq!(row.success_rate(), 1.0, "rates are over the episodes that ran");
    let mean_ratio = rs.iter().filter_map(|r| r.path_ratio).sum::<f64>() / 2.0;
    assert!((row.mean_path_ratio.unwrap() - mean_ratio).abs() < 1e-12);
    // The printed table says the same.
    let line = table.lines().nth(1).unwrap();
    let cells: Vec<&str> = line.split_whitespace().collect();
    assert!(cells.contains(&"100.0") && cells.contains(&format!("{mean_ratio:.3}").as_str()), "{table}");
    // Then the failures by category: none failed (the two errors did not run).
    assert_eq!(row.failures, [0; 7]);
    let failures = table.lines().skip_while(|l| !l.contains("failed")).nth(1).unwrap();
    assert!(failures.split_whitespace().rev().take(8).all(|c| c == "0"), "{table}");
    // The errors are reported with their files on stderr too.
    assert!(err.contains("c_walled.ron: unsolvable") && err.contains("d_broken.ron:1:"), "{err}");
}

#[test]
fn bad_benchmark_arguments_fail_before_any_episode() {
    let dir = tempfile::tempdir().unwrap();
    small_suite(dir.path());
    let suite = dir.path().to_str().unwrap();
    let (ok, _, err) = nfnav(&["bench", suite, "--shard", "3/2"], "");
    assert!(!ok && err.contains("shard 3/2"), "{err}");
    let empty = tempfile::tempdir().unwrap();
    let (ok, _, err) = nfnav(&["bench", empty.path().to_str().unwrap()], "");
    assert!(!ok && err.contains("has no worlds"), "{err}");
    let (ok, _, err) = nfnav(&["bench", suite, "--out", "/no/such/dir/r.jsonl"], "");
    assert!(!ok && err.contains("/no/such/dir/r.jsonl: cannot write"), "{err}");
    let (ok, _, err) = nfnav(&["bench", "no/such/suite"], "");
    assert!(!ok && err.contains("no/such/suite"), "{err}");
}

#[test]
fn the_shipped_suites_load() {
    for (name, worlds) in [("paper", 6), ("barn", 300)] {
        let s =
            neurofuzzy_nav::bench::suite::Suite::load(&repo(&format!("worlds/suites/{name}.ron"))).unwrap();
        assert_eq!(s.worlds.len(), worlds, "{name}");
        assert!(s.worlds.iter().all(|w| w.world.is_ok()), "{name}");
    }
}

/// The cluster recipes' command lines, run here with the index variables a scheduler would set.
#[test]
fn the_slurm_and_kubernetes_scripts_shard_and_merge() {
    let dir = tempfile::tempdir().unwrap();
    let suite = dir.path().join("suite");
    std::fs::create_dir(&suite).unwrap();
    small_suite(&suite);
    let script = |path: &str, env: &[(&str, String)], results: &Path, args: &[&str]| {
        let mut cmd = std::process::Command::new(if path.ends_with(".sbatch") { "bash" } else { "sh" });
        cmd.arg(repo(path)).args(args).env("NFNAV", env!("CARGO_BIN_EXE_nfnav")).env("RESULTS", results);
        for (k, v) in env {
            cmd.env(k, v);
        }
        let out = cmd.output().unwrap();
        assert!(out.status.success(), "{path}: {}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8(out.stdout).unwrap()
    };
    let (_, whole, _) = nfnav(&["bench", suite.to_str().unwrap()], "");
    let slurm = dir.path().join("slurm");
    for i in 0..3 {
        let env = [("SLURM_ARRAY_TASK_ID", i.to_string()), ("SLURM_ARRAY_TASK_COUNT", "3".to_string())];
        script("deploy/slurm/bench.sbatch", &env, &slurm, &[suite.to_str().unwrap()]);
    }
    assert_eq!(script("deploy/slurm/summarize.sbatch", &[], &slurm, &[]), whole);
    let k8s = dir.path().join("k8s");
    for i in 0..2 {
        let env = [("JOB_COMPLETION_INDEX", i.to_string()), ("SHARDS", "2".to_string())];
        script("deploy/k8s/shard.sh", &env, &k8s, &[suite.to_str().unwrap()]);
    }
    // A pod retried for index 0 (its predecessor killed after one record) continues the file.
    let file = k8s.join("shard_0.jsonl");
    let first = std::fs::read_to_string(&file).unwrap().lines().next().unwrap().to_string();
    std::fs::write(&file, format!("{first}\n")).unwrap();
    let env = [("JOB_COMPLETION_INDEX", "0".to_string()), ("SHARDS", "2".to_string())];
    script("deploy/k8s/shard.sh", &env, &k8s, &[suite.to_str().unwrap()]);
    let again = std::fs::read_to_string(&file).unwrap();
    assert!(again.starts_with(&format!("{first}\n")) && again.lines().count() > 1, "kept, wall time and all");
    assert_eq!(script("deploy/k8s/summarize.sh", &[], &k8s, &[]), whole);
}

/// The open and post worlds of [`small_suite`] only: every episode runs (none is an error).
fn runnable_suite(dir: &Path) -> String {
    small_suite(dir);
    std::fs::remove_file(dir.join("c_walled.ron")).unwrap();
    std::fs::remove_file(dir.join("d_broken.ron")).unwrap();
    dir.to_str().unwrap().to_string()
}

/// A bench killed mid-run (and mid-line) and resumed ends with the records and summary of an
/// uninterrupted run, keeping what was written and running only the rest.
#[test]
fn a_killed_bench_resumes_to_the_uninterrupted_result() {
    let dir = tempfile::tempdir().unwrap();
    let suite_dir = dir.path().join("suite");
    std::fs::create_dir(&suite_dir).unwrap();
    let suite = runnable_suite(&suite_dir);
    let args = |out: &Path| -> Vec<String> {
        ["bench", &suite, "--seeds", "10", "--jobs", "1", "--out", out.to_str().unwrap()]
            .iter()
            .map(|s| s.to_string())
            .collect()
    };
    let whole_file = dir.path().join("whole.jsonl");
    let whole_args = args(&whole_file);
    let (ok, whole, err) = nfnav(&whole_args.iter().map(String::as_str).collect::<Vec<_>>(), "");
    assert!(ok, "{err}");
    let whole_records = records(&whole_file);
    assert_eq!(whole_records.len(), 20, "2 worlds × 10 seeds");

    // Killed once some, but not all, episodes are written.
    let file = dir.path().join("cut.jsonl");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_nfnav"))
        .args(args(&file))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let lines = |f: &Path| std::fs::read_to_string(f).map_or(0, |t| t.lines().count());
    while lines(&file) < 3 {
        assert!(child.try_wait().unwrap().is_none(), "the run ended before it could be killed");
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let kept = std::fs::read_to_string(&file).unwrap();
    let written = kept.lines().count();
    assert!((3..20).contains(&written), "killed mid-run: {written} of 20 written");
    // As if killed in the middle of writing the next line.
    let unfinished = &whole_records[written].to_json_line().unwrap()[..40];
    std::fs::write(&file, format!("{kept}{unfinished}")).unwrap();

    let mut resumed_args = args(&file);
    resumed_args.push("--resume".into());
    let (ok, resumed, err) = nfnav(&resumed_args.iter().map(String::as_str).collect::<Vec<_>>(), "");
    assert!(ok, "{err}");
    assert!(err.contains(&format!("cut.jsonl:{}: an unfinished last line", written + 1)), "{err}");
    assert_eq!(resumed, whole, "the printed summary covers every episode");
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.starts_with(&kept), "what was written is kept as it was");
    assert_eq!(text.lines().count(), 20);
    assert_eq!(comparable(records(&file)), comparable(whole_records));
    let (ok, summary, err) = nfnav(&["bench", "summarize", file.to_str().unwrap()], "");
    assert!(ok && summary == whole, "{err}");

    // Resuming a finished run runs nothing and changes nothing.
    let (ok, again, err) = nfnav(&resumed_args.iter().map(String::as_str).collect::<Vec<_>>(), "");
    assert!(ok && again == whole, "{err}");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), text);
}

#[test]
fn resuming_refuses_another_runs_file() {
    let dir = tempfile::tempdir().unwrap();
    let suite = runnable_suite(dir.path());
    let file = dir.path().join("r.jsonl");
    let f = file.to_str().unwrap();
    // One thread, so that the lines are in episode order (a_open first).
    let (ok, _, err) = nfnav(&["bench", &suite, "--jobs", "1", "--out", f], "");
    assert!(ok, "{err}");
    let before = std::fs::read_to_string(&file).unwrap();
    for (extra, why) in [
        (&["--controller", "vfh"][..], "a record of navigator `paper"),
        (&["--seeds", "2"][..], "a record of a benchmark of 2 episodes, this one has 4"),
        (&["--seed", "7"][..], "episode 0 was "),
        (&["--shard", "1/2"][..], "a record of shard 0/1, this run is shard 1/2"),
    ] {
        let mut args = vec!["bench", &suite, "--out", f, "--resume"];
        args.extend_from_slice(extra);
        let (ok, _, err) = nfnav(&args, "");
        assert!(!ok && err.contains(&format!("{f}:1: ")) && err.contains(why), "{extra:?}: {err}");
        assert_eq!(std::fs::read_to_string(&file).unwrap(), before, "left as it was");
    }
    // A damaged line that is not the last is not an interrupted run.
    std::fs::write(&file, format!("{{\"suite\": 1}}\n{before}")).unwrap();
    let (ok, _, err) = nfnav(&["bench", &suite, "--out", f, "--resume"], "");
    assert!(!ok && err.contains(&format!("{f}:1:")) && err.contains("not a benchmark record"), "{err}");
    let (ok, _, err) = nfnav(&["bench", &suite, "--resume"], "");
    assert!(!ok && err.contains("--out"), "--resume needs a file: {err}");
}

/// A job array with more tasks than episodes: the extra tasks succeed and write nothing, and
/// the files that were written still merge into the whole run.
#[test]
fn a_shard_without_episodes_succeeds_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let suite_dir = dir.path().join("suite");
    std::fs::create_dir(&suite_dir).unwrap();
    let suite = runnable_suite(&suite_dir);
    let (_, whole, _) = nfnav(&["bench", &suite], "");
    let mut files = Vec::new();
    for i in 0..4 {
        let file = dir.path().join(format!("shard_{i}.jsonl"));
        let shard = format!("{i}/4");
        let (ok, _, err) = nfnav(&["bench", &suite, "--shard", &shard, "--out", file.to_str().unwrap()], "");
        assert!(ok, "{shard}: {err}");
        if i < 2 {
            files.push(file.to_str().unwrap().to_string());
        } else {
            assert!(err.contains(&format!("shard {shard} of 2 episodes has none to run")), "{err}");
            assert!(!file.exists(), "{shard} wrote a file");
        }
    }
    let mut args = vec!["bench", "summarize"];
    args.extend(files.iter().map(String::as_str));
    let (ok, merged, err) = nfnav(&args, "");
    assert!(ok && merged == whole, "{err}");
}

#[test]
fn a_dry_run_counts_the_episodes_and_runs_none() {
    let dir = tempfile::tempdir().unwrap();
    small_suite(dir.path());
    let suite = dir.path().to_str().unwrap();
    let file = dir.path().join("r.jsonl");
    let f = file.to_str().unwrap();
    let (ok, out, err) =
        nfnav(&["bench", suite, "--seeds", "3", "--shard", "1/2", "--out", f, "--dry-run"], "");
    assert!(ok, "{err}");
    let name = dir.path().file_name().unwrap().to_str().unwrap();
    assert_eq!(out, format!("12 episodes: {name} (4 worlds), 3 seeds each\nshard 1/2: 6 episodes to run\n"));
    assert!(err.contains("d_broken.ron: ") && err.contains("would end in an error"), "{err}");
    assert!(!file.exists(), "a dry run writes nothing");
    // With --resume it counts what is recorded.
    let (ok, _, err) = nfnav(&["bench", suite, "--shard", "0/2", "--out", f], "");
    assert!(ok, "{err}");
    let (ok, out, err) = nfnav(&["bench", suite, "--shard", "0/2", "--out", f, "--resume", "--dry-run"], "");
    assert!(ok, "{err}");
    assert_eq!(
        out.lines().nth(1),
        Some(format!("shard 0/2: 2 episodes, 2 recorded in {f}, 0 to run").as_str())
    );
    let (ok, _, err) = nfnav(&["bench", "no/such/suite", "--dry-run"], "");
    assert!(!ok && err.contains("no/such/suite"), "a dry run checks the suites: {err}");
}
