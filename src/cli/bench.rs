//! `nfnav bench SUITE…`: every episode of some suites in parallel, one JSON line each, and a
//! summary; `nfnav bench summarize FILE…`: the summary of saved lines, merging shards.

use std::fs::File;
use std::io::{BufRead, IsTerminal, Write};
use std::path::PathBuf;

use clap::Subcommand;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use neurofuzzy_nav::bench::{self, BenchConfig, Record, Shard, Status, Summary};
use neurofuzzy_nav::controllers;
use neurofuzzy_nav::planner::PlannerConfig;
use neurofuzzy_nav::sim::Plugin;
use neurofuzzy_nav::suite::Suite;

use super::CliResult;
use super::episode::NavArgs;

#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct Args {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    run: RunArgs,
}

#[derive(Subcommand)]
enum Command {
    /// Print the summary of saved JSON lines; the files of all shards of a benchmark merge into
    /// one (overlapping or missing shards are refused).
    Summarize {
        /// JSON-lines files written by `nfnav bench --out`.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Summarize whatever episodes are there, even if some are missing.
        #[arg(long)]
        allow_partial: bool,
    },
}

#[derive(clap::Args)]
struct RunArgs {
    /// Suites: directories of world files, world files, or suite manifests (`benches/suites/`).
    #[arg(required = true, value_name = "SUITE")]
    suites: Vec<PathBuf>,
    /// Worker threads (default: one per core).
    #[arg(long)]
    jobs: Option<usize>,
    /// Run only every N-th episode from the I-th (0-based), for cluster job arrays.
    #[arg(long, default_value = "0/1", value_name = "I/N")]
    shard: Shard,
    /// Runs of every world, each with its own seed.
    #[arg(long, default_value_t = 1)]
    seeds: u32,
    /// Base seed the episodes' seeds are derived from.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Write one JSON line per episode here, each flushed as it is written.
    #[arg(long, value_name = "FILE.jsonl")]
    out: Option<PathBuf>,
    /// Name of this navigator configuration in summaries (default: made from the settings).
    #[arg(long)]
    label: Option<String>,
    #[command(flatten)]
    nav: NavArgs,
}

pub fn run(args: Args) -> CliResult {
    match args.command {
        Some(Command::Summarize { files, allow_partial }) => summarize(&files, allow_partial),
        None => bench(args.run),
    }
}

fn bench(args: RunArgs) -> CliResult {
    if args.seeds == 0 {
        return Err("--seeds must be at least 1".into());
    }
    if args.jobs == Some(0) {
        return Err("--jobs must be at least 1".into());
    }
    // Everything that can be wrong is found before the first episode runs.
    let choice = args.nav.choice()?;
    let suites = args.suites.iter().map(|p| Suite::load(p)).collect::<Result<Vec<_>, _>>()?;
    let mut out = match &args.out {
        Some(path) => Some(File::create(path).map_err(|e| format!("{}: cannot write: {e}", path.display()))?),
        None => None,
    };
    let plans = bench::Plans::for_suites(&suites);
    let all = bench::episodes(&suites, &plans, args.seeds, args.seed);
    let episodes_total = all.len();
    let episodes = bench::shard(all, args.shard);
    if episodes.is_empty() {
        return Err(format!("shard {} of {episodes_total} episodes has none to run", args.shard).into());
    }
    let mut sim = args.nav.sim_config()?;
    sim.stop_at_contact = true;
    let config = BenchConfig {
        sim,
        planner: PlannerConfig::default(),
        label: args.label.clone().unwrap_or_else(|| args.nav.label()),
        settings: args.nav.settings(),
        episodes_total,
        shard: args.shard,
    };
    let factory = |_seed: u64| -> Result<Vec<Box<dyn Plugin>>, String> {
        let driver: Box<dyn Plugin> = controllers::build(&choice).map_err(|e| e.to_string())?;
        Ok(vec![driver])
    };
    let jobs = args.jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));

    let bar = if std::io::stdout().is_terminal() {
        ProgressBar::with_draw_target(Some(episodes.len() as u64), ProgressDrawTarget::stderr())
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} {msg} (eta {eta})")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    let mut counts = [0usize; 4];
    let mut write_error: Option<String> = None;
    let records = bench::run(&episodes, &config, jobs, &factory, |r| {
        counts[r.status as usize] += 1;
        bar.inc(1);
        bar.set_message(format!(
            "success {} · collision {} · timeout {} · error {}",
            counts[Status::Success as usize],
            counts[Status::Collision as usize],
            counts[Status::Timeout as usize],
            counts[Status::Error as usize]
        ));
        if let (Some(f), None) = (out.as_mut(), &write_error) {
            // One write per line: an interrupted run leaves only whole lines.
            let line = r.to_json_line().map(|l| l + "\n").map_err(|e| e.to_string());
            if let Err(e) = line.and_then(|l| f.write_all(l.as_bytes()).map_err(|e| e.to_string())) {
                write_error = Some(e);
            }
        }
    })?;
    bar.finish_and_clear();
    if let Some(e) = write_error {
        return Err(format!(
            "{}: writing failed: {e}",
            args.out.as_ref().map_or(String::new(), |p| p.display().to_string())
        )
        .into());
    }
    for r in records.iter().filter(|r| r.status == Status::Error) {
        eprintln!("nfnav bench: {}: {}", r.world_id, r.error.as_deref().unwrap_or("error"));
    }
    print!("{}", Summary::of(&records));
    Ok(())
}

fn summarize(files: &[PathBuf], allow_partial: bool) -> CliResult {
    let mut records = Vec::new();
    for path in files {
        let file = File::open(path).map_err(|e| format!("{}: cannot read file: {e}", path.display()))?;
        let lines: Vec<String> = std::io::BufReader::new(file)
            .lines()
            .collect::<Result<_, _>>()
            .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
        for (i, line) in lines.iter().enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            match serde_json::from_str::<Record>(line) {
                Ok(r) => records.push(r),
                // An interrupted run may end in a partial line; anything else is damage.
                Err(e) if i + 1 == lines.len() && e.is_eof() => {
                    eprintln!(
                        "nfnav: {}:{}: an incomplete last line (interrupted run?) is left out",
                        path.display(),
                        i + 1
                    )
                }
                Err(e) => return Err(format!("{}:{}:{}: {e}", path.display(), i + 1, e.column()).into()),
            }
        }
    }
    if records.is_empty() {
        return Err("no records in the files".into());
    }
    if let Err(e) = bench::check_complete(&records) {
        if !allow_partial {
            return Err(format!("{e} (--allow-partial summarizes what is there)").into());
        }
        eprintln!("nfnav: {e}");
    }
    records.sort_by_key(|r| (r.label.clone(), r.episode));
    print!("{}", Summary::of(&records));
    Ok(())
}
