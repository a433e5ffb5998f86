//! The command line: `infer` as a CSV filter, `export-fll`, and errors that name what is wrong.

mod support;

use neurofuzzy_nav::ron_file::RonFile;
use support::{nfnav, repo};

#[test]
fn infer_reads_si_rows_and_prints_accelerations() {
    let (ok, out, _) =
        nfnav(&["infer"], "d_left,d_front,d_right,theta,speed\n2.55,2.55,2.55,0,0\n2.55,0.3,2.55,0.0,0.0\n");
    assert!(ok);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "a_left,a_right");
    // Free space, target ahead, standing: rule 3 alone, PB PB = (9.5, 9.4) cm/s².
    let a: Vec<f64> = lines[1].split(',').map(|v| v.parse().unwrap()).collect();
    assert!((a[0] - 0.095).abs() < 1e-12 && (a[1] - 0.094).abs() < 1e-12, "{a:?}");
    let b: Vec<f64> = lines[2].split(',').map(|v| v.parse().unwrap()).collect();
    assert!(b[1] > b[0], "a wall ahead turns the robot left: {b:?}");
    // The initial parameters and the 38 rules are selectable.
    let (ok, out, _) =
        nfnav(&["infer", "--params", "paper-initial", "--rules", "paper38"], "2.55,2.55,2.55,0,0\n");
    assert!(ok);
    assert_eq!(out.trim(), "0.1,0.1");
}

#[test]
fn a_bad_row_is_an_error_naming_its_line() {
    let (ok, _, err) = nfnav(&["infer"], "2.55,2.55,2.55,0,0\n1,2,x,0,0\n");
    assert!(!ok);
    assert!(err.contains("<stdin>:2:") && err.contains("d_right"), "{err}");
    let (ok, _, err) = nfnav(&["infer"], "1,2,3\n");
    assert!(!ok && err.contains("<stdin>:1:") && err.contains("expected 5"), "{err}");
}

#[test]
fn bad_parameter_files_are_errors_with_a_place() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("p.ron");
    let text = neurofuzzy_nav::fuzzy::Params::paper_tuned().to_ron().unwrap().replacen("160.0", "-1.0", 1);
    std::fs::write(&p, text).unwrap();
    let (ok, _, err) = nfnav(&["infer", "--params", p.to_str().unwrap()], "1,1,1,0,0\n");
    assert!(!ok);
    assert!(err.contains("p.ron:") && err.contains("greater than 0"), "{err}");
}

#[test]
fn export_fll_writes_the_engine_in_paper_units() {
    let (ok, out, _) = nfnav(&["export-fll", "--params", "paper-initial", "--rules", "paper38"], "");
    assert!(ok);
    assert!(out.starts_with("Engine: "));
    assert!(out.contains("term: FAR Ramp 20.0 100.0"));
    assert!(out.contains("term: LEFT Ramp 0.0 -45.0"));
    assert_eq!(out.matches("  rule: ").count(), 38);
}

#[test]
fn train_and_prune_write_files_that_load_back() {
    let dir = tempfile::tempdir().unwrap();
    let world = repo("worlds/training.ron");
    let world = world.to_str().unwrap();
    let (demo, tuned) = (dir.path().join("demo.csv"), dir.path().join("tuned.ron"));
    let (ok, out, err) = nfnav(
        &[
            "train",
            world,
            "--epochs",
            "2",
            "--save-data",
            demo.to_str().unwrap(),
            "-o",
            tuned.to_str().unwrap(),
        ],
        "",
    );
    assert!(ok, "{err}");
    assert!(out.contains("epoch   2  mean E") && out.contains("eq 20"), "{out}");
    let trained = neurofuzzy_nav::fuzzy::Params::load(&tuned).unwrap();
    assert_ne!(trained, neurofuzzy_nav::fuzzy::Params::paper_initial());
    // Training again from the saved demonstration gives the same parameters, bit for bit.
    let again = dir.path().join("again.ron");
    let (ok, _, err) = nfnav(
        &["train", "--data", demo.to_str().unwrap(), "--epochs", "2", "-o", again.to_str().unwrap()],
        "",
    );
    assert!(ok, "{err}");
    assert_eq!(neurofuzzy_nav::fuzzy::Params::load(&again).unwrap(), trained);

    let rules = dir.path().join("rules.ron");
    let (ok, out, err) = nfnav(&["prune", "--delta", "0.6", "-o", rules.to_str().unwrap()], "");
    assert!(ok, "{err}");
    let kept = neurofuzzy_nav::fuzzy::RuleBase::load(&rules).unwrap();
    assert!(out.contains(&format!("{} of 48 rules kept", kept.len())), "{out}");
    let (ok, out, _) = nfnav(&["prune", "--table"], "");
    assert!(ok && out.contains("Table III") && out.contains("0.005     48               38"), "{out}");

    // A damaged dataset is reported with its file and line.
    let bad = dir.path().join("bad.csv");
    let text = std::fs::read_to_string(&demo).unwrap();
    let mut lines: Vec<String> = text.lines().take(4).map(String::from).collect();
    lines[3] = {
        let mut cols: Vec<&str> = lines[3].split(',').collect();
        cols[4] = "near";
        cols.join(",")
    };
    std::fs::write(&bad, lines.join("\n")).unwrap();
    let (ok, _, err) = nfnav(&["train", "--data", bad.to_str().unwrap(), "-o", tuned.to_str().unwrap()], "");
    assert!(!ok && err.contains("bad.csv:4") && err.contains("d_left_m"), "{err}");
}

#[test]
fn the_wheel_axes_tolerance_reaches_the_simulation_and_a_bad_one_is_refused() {
    // Fig 14's moving target: the robot turns from the start.
    let world = repo("worlds/target_line.ron");
    let run = |extra: &[&str]| {
        let mut args = vec!["run", world.to_str().unwrap(), "--time-limit", "30", "--json"];
        args.extend_from_slice(extra);
        let (ok, out, err) = nfnav(&args, "");
        assert!(ok, "{err}");
        let json: serde_json::Value = serde_json::from_str(&out).unwrap();
        json["path_length_m"].as_f64().unwrap()
    };
    let (exact, lazy) = (run(&["--wheel-axes-tolerance", "0"]), run(&[]));
    // 30 s of driving: the same path within 1 mm a metre, but not the same to the bit.
    assert!(exact > 2.0 && (lazy / exact - 1.0).abs() < 1e-3 && lazy != exact, "{exact} vs {lazy}");
    let (ok, _, err) = nfnav(&["run", world.to_str().unwrap(), "--wheel-axes-tolerance", "-0.1"], "");
    assert!(!ok && err.contains("wheel axes' tolerance") && err.contains("-0.1"), "{err}");
}
