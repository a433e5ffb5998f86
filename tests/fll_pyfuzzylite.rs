//! The FLL export loads in pyfuzzylite 8 and gives the same outputs as our inference, to 1e-6, on
//! random inputs, for both parameter sets and both named rule sets.
//!
//! Needs Python 3 with pyfuzzylite 8. It uses `$NFNAV_PYTHON` if set, else `python3` if it can
//! import fuzzylite, else it makes a virtual environment under the target directory and installs
//! `pyfuzzylite==8.0.6` from PyPI into it (once).

use std::path::PathBuf;
use std::process::Command;

use neurofuzzy_nav::fuzzy::{Controller, Params, RuleBase, fll};

const PYFUZZYLITE: &str = "pyfuzzylite==8.0.6";

fn has_fuzzylite(python: &str) -> bool {
    Command::new(python).args(["-c", "import fuzzylite"]).output().is_ok_and(|o| o.status.success())
}

fn python_with_fuzzylite() -> String {
    if let Ok(p) = std::env::var("NFNAV_PYTHON") {
        assert!(has_fuzzylite(&p), "NFNAV_PYTHON={p} cannot import fuzzylite");
        return p;
    }
    if has_fuzzylite("python3") {
        return "python3".into();
    }
    let venv = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("pyfuzzylite-venv");
    let python = venv.join("bin/python").to_string_lossy().into_owned();
    if !has_fuzzylite(&python) {
        let ok = Command::new("python3").arg("-m").arg("venv").arg(&venv).status().is_ok_and(|s| s.success());
        assert!(ok, "cannot create a virtual environment at {} (python3 -m venv)", venv.display());
        let ok = Command::new(&python)
            .args(["-m", "pip", "install", "-q", PYFUZZYLITE])
            .status()
            .is_ok_and(|s| s.success());
        assert!(ok, "cannot install {PYFUZZYLITE}; install it yourself or set NFNAV_PYTHON");
    }
    python
}

/// splitmix64: reproducible inputs without another dependency.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

#[test]
fn pyfuzzylite_gives_the_same_outputs() {
    let python = python_with_fuzzylite();
    let dir = tempfile::tempdir().unwrap();
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/support/pyfuzzylite_eval.py");
    let mut rng = Rng(20240613);
    // Paper units: d in cm up to beyond the sonar range, θ_d in degrees, r_s in cm/s.
    let inputs: Vec<[f64; 5]> = (0..1200)
        .map(|_| {
            [
                rng.range(0.0, 300.0),
                rng.range(0.0, 300.0),
                rng.range(0.0, 300.0),
                rng.range(-180.0, 180.0),
                rng.range(0.0, 16.0),
            ]
        })
        .collect();
    let csv: String =
        inputs.iter().map(|u| format!("{},{},{},{},{}\n", u[0], u[1], u[2], u[3], u[4])).collect();
    let csv_path = dir.path().join("inputs.csv");
    std::fs::write(&csv_path, csv).unwrap();

    for (pname, params) in
        [("paper_initial", Params::paper_initial()), ("paper_tuned", Params::paper_tuned())]
    {
        for (rname, rules) in [("all", RuleBase::paper_all()), ("paper38", RuleBase::paper38())] {
            let fll_path = dir.path().join(format!("{pname}_{rname}.fll"));
            std::fs::write(&fll_path, fll::to_fll(&params, &rules, "NeurofuzzyNav")).unwrap();
            let out = Command::new(&python).arg(script).arg(&fll_path).arg(&csv_path).output().unwrap();
            assert!(out.status.success(), "pyfuzzylite failed: {}", String::from_utf8_lossy(&out.stderr));
            let text = String::from_utf8(out.stdout).unwrap();
            let controller = Controller::new(params.clone(), rules.clone());
            let mut compared = 0;
            for (u, line) in inputs.iter().zip(text.lines()) {
                let theirs: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
                let ours = controller.infer_paper(*u);
                for l in 0..2 {
                    assert!(
                        (theirs[l] - ours[l]).abs() < 1e-6,
                        "{pname}/{rname} input {u:?}: pyfuzzylite {theirs:?}, ours {ours:?}"
                    );
                }
                compared += 1;
            }
            assert_eq!(compared, inputs.len(), "{pname}/{rname}: pyfuzzylite answered every row");
        }
    }
}
