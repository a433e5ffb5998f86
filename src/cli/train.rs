//! `nfnav train WORLD.ron`: demonstrate the world's expert path, tune the 21 centres by LMS,
//! write the parameters.

use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressStyle};
use neurofuzzy_nav::fuzzy::Params;
use neurofuzzy_nav::learn::{self, Dataset, TrainConfig};
use neurofuzzy_nav::rerun_log::{self, RerunLogger};
use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::sim::{Plugin, SimConfig};
use neurofuzzy_nav::training::{SupervisorConfig, demonstrate};
use neurofuzzy_nav::world::World;

use super::CliResult;
use super::choice::ControllerArgs;

#[derive(clap::Args)]
pub struct Args {
    /// World with an `expert_path` to demonstrate (not needed with `--data`).
    #[arg(required_unless_present = "data")]
    world: Option<PathBuf>,
    /// Train on a saved demonstration instead of simulating one.
    #[arg(long, value_name = "DEMO.csv", conflicts_with = "world")]
    data: Option<PathBuf>,
    /// Save the demonstration (CSV, SI units) for later `--data`.
    #[arg(long, value_name = "DEMO.csv")]
    save_data: Option<PathBuf>,
    /// Parameters to start from: `paper-initial` (eq 15, default), `paper-tuned` or a RON file.
    #[arg(long, default_value = "paper-initial", value_name = "paper-initial|paper-tuned|FILE.ron")]
    from: String,
    /// Rule set trained: `all` (default), `paper38` or a RON file.
    #[arg(long, default_value = "all", value_name = "all|paper38|FILE.ron")]
    rules: String,
    /// Epoch limit.
    #[arg(long, default_value_t = TrainConfig::default().max_epochs)]
    epochs: usize,
    /// Learning rate of the input centres ε_m.
    #[arg(long, default_value_t = 0.01)]
    eps_m: f64,
    /// Learning rate of the output centres ε_n.
    #[arg(long, default_value_t = 0.01)]
    eps_n: f64,
    /// Stop once the mean E per sample is below this, (cm/s²)².
    #[arg(long, default_value_t = 0.0)]
    tolerance: f64,
    /// Where to write the trained parameters (RON, paper units).
    #[arg(short, long, value_name = "TUNED.ron")]
    output: PathBuf,
    /// Record the demonstration and the error curve for the Rerun viewer.
    #[arg(long, value_name = "OUT.rrd")]
    rrd: Option<PathBuf>,
}

pub fn run(args: Args) -> CliResult {
    let choice = ControllerArgs { params: args.from.clone(), rules: args.rules.clone() };
    let (start, rules) = (choice.params()?, choice.rules()?);
    for (name, v) in [("--eps-m", args.eps_m), ("--eps-n", args.eps_n), ("--tolerance", args.tolerance)] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(format!("{name} must be a finite number ≥ 0, got {v}").into());
        }
    }
    let rec = match &args.rrd {
        Some(path) => Some(rerun_log::save_with(path, "nfnav_train", &rerun_log::blueprint::training())?),
        None => None,
    };
    let data = match (&args.data, &args.world) {
        (Some(file), _) => Dataset::load(file)?,
        (None, Some(file)) => {
            let world = World::load(file)?;
            let mut logger = rec.clone().map(RerunLogger::new);
            let mut extra: Vec<&mut dyn Plugin> = Vec::new();
            if let Some(l) = logger.as_mut() {
                extra.push(l);
            }
            let (data, outcome) =
                demonstrate(&world, SupervisorConfig::default(), SimConfig::default(), &mut extra)
                    .map_err(|e| format!("{}: {e}", file.display()))?;
            if let Some(l) = logger {
                l.finish()?;
            }
            println!("demonstration  {}, {} samples", outcome.summary(), data.len());
            data
        }
        (None, None) => unreachable!("clap requires WORLD or --data"),
    };
    if let Some(path) = &args.save_data {
        data.save(path)?;
        println!("demonstration saved to {}", path.display());
    }

    let config = TrainConfig {
        eps_m: args.eps_m,
        eps_n: args.eps_n,
        max_epochs: args.epochs,
        tolerance: args.tolerance,
        ..TrainConfig::default()
    };
    let bar = ProgressBar::new(args.epochs as u64).with_style(
        ProgressStyle::with_template("training {bar:30} epoch {pos}/{len}  {msg}").expect("valid template"),
    );
    let result = learn::train(&start, &rules, &data, &config, |epoch, e| {
        bar.set_position(epoch as u64);
        bar.set_message(format!("mean E {e:.4}"));
        let line = format!("epoch {epoch:>3}  mean E {e:.4} (cm/s²)²");
        // A hidden bar (output not a terminal) prints nothing, not even its lines.
        if bar.is_hidden() { println!("{line}") } else { bar.println(line) }
    })?;
    bar.finish_and_clear();
    let (first, last) = (result.errors[0], *result.errors.last().expect("at least the initial error"));
    println!(
        "mean E per sample: {first:.4} → {last:.4} (cm/s²)² after {} epochs ({:.1} % of the start)",
        result.errors.len() - 1,
        100.0 * last / first.max(f64::MIN_POSITIVE)
    );
    print_params(&start, &result.params);
    result.params.save(&args.output)?;
    println!("parameters written to {}", args.output.display());
    if let Some(rec) = rec {
        rerun_log::log_training_errors(&rec, &result.errors)?;
        rec.flush_blocking()?;
        println!("recording written to {}", args.rrd.as_ref().expect("rrd given").display());
    }
    Ok(())
}

/// The 21 centres: start, trained, and the paper's eq 20 for comparison.
fn print_params(start: &Params, trained: &Params) {
    let names = neurofuzzy_nav::fuzzy::terms::tunable_names();
    let (a, b, p) = (start.tunable(), trained.tunable(), Params::paper_tuned().tunable());
    println!("{:<18} {:>9} {:>9} {:>9}", "centre", "start", "trained", "eq 20");
    for i in 0..21 {
        println!("{:<18} {:>9.2} {:>9.2} {:>9.2}", names[i], a[i], b[i], p[i]);
    }
}
