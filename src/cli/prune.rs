//! `nfnav prune`: suppress redundant rules, by the paper's Fig 6 on the weight vectors or by
//! their effect on the outputs over recorded inputs.

use std::path::PathBuf;

use neurofuzzy_nav::fuzzy::{Params, RuleBase};
use neurofuzzy_nav::learn::Dataset;
use neurofuzzy_nav::learn::prune::{self, TABLE_III};
use neurofuzzy_nav::nav::{Navigator, NavigatorConfig};
use neurofuzzy_nav::ron_file::RonFile;
use neurofuzzy_nav::sim::SimConfig;
use neurofuzzy_nav::training::record_inputs;
use neurofuzzy_nav::world::World;

use super::CliResult;
use super::choice::ControllerArgs;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    controller: ControllerArgs,
    /// Tolerance δ: a distance between normalized weight vectors (Fig 6), or with
    /// `--behavioural`/`--data` an RMS output change in cm/s².
    #[arg(long, required_unless_present = "table")]
    delta: Option<f64>,
    /// Print the rules kept at Table III's tolerances beside the paper's counts.
    #[arg(long, conflicts_with_all = ["behavioural", "data", "output"])]
    table: bool,
    /// Prune by behaviour on the inputs the navigator meets driving through this world.
    #[arg(long, value_name = "WORLD.ron", conflicts_with = "data")]
    behavioural: Option<PathBuf>,
    /// Prune by behaviour on the inputs of a saved dataset (CSV, as written by `train --save-data`).
    #[arg(long, value_name = "DATA.csv")]
    data: Option<PathBuf>,
    /// Write the kept rule set (RON).
    #[arg(short, long, value_name = "RULES.ron")]
    output: Option<PathBuf>,
}

pub fn run(args: Args) -> CliResult {
    let (params, rules) = (args.controller.params()?, args.controller.rules()?);
    if args.table {
        print_table(&params, &rules, &args.controller.params)?;
        return Ok(());
    }
    let delta = args.delta.expect("clap requires --delta without --table");
    if !(delta.is_finite() && delta >= 0.0) {
        return Err(format!("--delta must be a finite number ≥ 0, got {delta}").into());
    }
    let data = match (&args.behavioural, &args.data) {
        (Some(world), _) => {
            let world = World::load(world)?;
            let mut navigator = Navigator::new(args.controller.controller()?, NavigatorConfig::default());
            let (data, outcome) = record_inputs(&world, &mut navigator, SimConfig::default())?;
            println!(
                "recorded {} control periods in {} ({:.1} s)",
                data.len(),
                outcome.world,
                outcome.time_s
            );
            Some(data)
        }
        (None, Some(file)) => Some(Dataset::load(file)?),
        (None, None) => None,
    };
    let kept = match data {
        Some(data) => {
            let (kept, removals) = prune::prune_behavioural(&params, &rules, &data, delta)?;
            println!("removed (in order), with the RMS output change on the rule's support:");
            for r in &removals {
                println!("  rule {:>3}: {:.4} cm/s² over {} samples", r.rule, r.rms, r.support);
            }
            kept
        }
        None => prune::prune_fig6(&params, &rules, delta)?,
    };
    let removed: Vec<u16> = rules.rules().iter().map(|r| r.id).filter(|id| kept.get(*id).is_none()).collect();
    println!("{} of {} rules kept; removed: {removed:?}", kept.len(), rules.len());
    if let Some(path) = &args.output {
        kept.save(path)?;
        println!("rule set written to {}", path.display());
    }
    Ok(())
}

fn print_table(params: &Params, rules: &RuleBase, params_name: &str) -> CliResult {
    println!(
        "Fig 6 with per-dimension min–max normalization ({} rules, --params {params_name}):",
        rules.len()
    );
    println!("{:>8} {:>6} {:>16}", "δ", "ours", "Table III");
    for (delta, paper) in TABLE_III {
        println!("{delta:>8} {:>6} {paper:>16}", prune::prune_fig6(params, rules, delta)?.len());
    }
    println!("smallest δ at which ours keeps at most as many rules as Table III:");
    for (_, paper) in TABLE_III.iter().filter(|(_, n)| *n < rules.len()) {
        match prune::fig6_delta_for(params, rules, *paper) {
            Some(d) => println!(
                "  ≤ {paper:>2} rules: δ = {d:.4} → {} rules",
                prune::prune_fig6(params, rules, d)?.len()
            ),
            None => println!("  ≤ {paper:>2} rules: no δ"),
        }
    }
    Ok(())
}
