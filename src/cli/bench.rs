//! `nfnav bench SUITE…`: every episode of some suites in parallel, one JSON line each, and a
//! summary; `nfnav bench summarize FILE…`: the summary of saved lines, merging shards.

use std::collections::HashSet;
use std::fs::{File, OpenOptions};
use std::io::{IsTerminal, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use clap::Subcommand;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use neurofuzzy_nav::bench::suite::Suite;
use neurofuzzy_nav::bench::{self, BenchConfig, Record, RecordLines, Shard, Status, Summary};
use neurofuzzy_nav::planner::PlannerConfig;
use neurofuzzy_nav::sim::Plugin;
use neurofuzzy_nav::world::World;

use super::CliResult;
use super::episode::{NavArgs, drivers_plugin};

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
    /// Suites: directories of world files, world files, or suite manifests (`worlds/suites/`).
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
    /// Continue the run that wrote `--out`: keep its records, run only the episodes it lacks and
    /// append them (an unfinished last line is cut off and its episode run again).
    #[arg(long, requires = "out")]
    resume: bool,
    /// Load and check every suite and world, say how many episodes the run and the shard have
    /// (and, with `--resume`, how many are already recorded), and run none.
    #[arg(long)]
    dry_run: bool,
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
    let plans = bench::Plans::for_suites(&suites);
    let all = bench::episodes(&suites, &plans, args.seeds, args.seed);
    let episodes_total = all.len();
    let episodes = bench::shard(all, args.shard);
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
    // What an interrupted run of the same shard already wrote.
    let resumed = match &args.out {
        Some(path) if args.resume && path.exists() => {
            let lines = bench::read_record_lines(path)?;
            let done = bench::recorded(path, &lines, &episodes, &config)?;
            Some((lines, done))
        }
        _ => None,
    };
    let done = resumed.as_ref().map_or(&[][..], |(_, done)| done.as_slice());
    if let (Some(path), Some(_)) = (&args.out, &resumed) {
        eprintln!(
            "nfnav bench: {}: {} of shard {}'s {} episodes recorded already, running the rest",
            path.display(),
            done.len(),
            args.shard,
            episodes.len()
        );
    }
    let todo: Vec<_> = {
        let recorded: HashSet<usize> = done.iter().map(|r| r.episode).collect();
        episodes.iter().filter(|e| !recorded.contains(&e.index)).copied().collect()
    };
    if args.dry_run {
        print_plan(&args, &suites, &config, &episodes, done.len(), todo.len());
        return Ok(());
    }
    if episodes.is_empty() {
        // A job array may have more tasks than the benchmark has episodes: those have nothing
        // to do, which is not a failure (the merge checks that every episode is there).
        eprintln!(
            "nfnav bench: shard {} of {episodes_total} episodes has none to run; nothing written",
            args.shard
        );
        return Ok(());
    }
    let mut out = match (&args.out, &resumed) {
        (Some(path), Some((lines, _))) => Some(append_after(path, lines)?),
        (Some(path), None) => {
            Some(File::create(path).map_err(|e| format!("{}: cannot write: {e}", path.display()))?)
        }
        (None, _) => None,
    };
    let factory = |world: &World, dir: &Path, _seed: u64| -> Result<Vec<Box<dyn Plugin>>, String> {
        let drivers: Box<dyn Plugin> = drivers_plugin(&choice, world, dir).map_err(|e| e.to_string())?;
        Ok(vec![drivers])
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
    for r in done {
        counts[r.status as usize] += 1;
    }
    bar.inc(done.len() as u64);
    let mut write_error: Option<String> = None;
    let new = bench::run(&todo, &config, jobs, &factory, |r| {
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
    let mut records: Vec<Record> = done.iter().cloned().chain(new).collect();
    records.sort_by_key(|r| r.episode);
    for r in records.iter().filter(|r| r.status == Status::Error) {
        let place = r.world_file.as_deref().unwrap_or(&r.world_id);
        eprintln!("nfnav bench: {place}: {}", r.error.as_deref().unwrap_or("error"));
    }
    print!("{}", Summary::of(&records));
    Ok(())
}

/// Opens a resumed run's file for appending after its last whole record, cutting off an
/// unfinished last line (its episode runs again).
fn append_after(path: &Path, lines: &RecordLines) -> Result<File, String> {
    let fail = |e: std::io::Error| format!("{}: cannot resume: {e}", path.display());
    let mut file = OpenOptions::new().read(true).write(true).open(path).map_err(fail)?;
    if let Some(line) = lines.unfinished_line {
        eprintln!(
            "nfnav bench: {}:{line}: an unfinished last line (interrupted run) is run again",
            path.display()
        );
        file.set_len(lines.whole_len).map_err(fail)?;
    }
    file.seek(SeekFrom::End(0)).map_err(fail)?;
    if !lines.ends_with_newline {
        file.write_all(b"\n").map_err(fail)?;
    }
    Ok(file)
}

/// `--dry-run`'s report: the episodes of the run and of the shard, and the worlds that could
/// not run (on stderr, as the run would report them).
fn print_plan(
    args: &RunArgs,
    suites: &[Suite],
    config: &BenchConfig,
    episodes: &[bench::Episode<'_>],
    done: usize,
    todo: usize,
) {
    let total = config.episodes_total;
    let each: Vec<String> =
        suites.iter().map(|s| format!("{} ({} worlds)", s.name, s.worlds.len())).collect();
    let seeds = if args.seeds == 1 { "1 seed".to_string() } else { format!("{} seeds", args.seeds) };
    println!("{total} episodes: {}, {seeds} each", each.join(", "));
    match (&args.out, args.resume) {
        (Some(path), true) => println!(
            "shard {}: {} episodes, {done} recorded in {}, {todo} to run",
            args.shard,
            episodes.len(),
            path.display()
        ),
        _ => println!("shard {}: {} episodes to run", args.shard, episodes.len()),
    }
    for s in suites {
        for w in &s.worlds {
            if let Err(e) = &w.world {
                let place = w.file.as_ref().map_or_else(|| w.id.clone(), |f| f.display().to_string());
                eprintln!("nfnav bench: {place}: {e} (this world's episodes would end in an error)");
            }
        }
    }
}

fn summarize(files: &[PathBuf], allow_partial: bool) -> CliResult {
    let mut records = Vec::new();
    for path in files {
        let lines = bench::read_record_lines(path)?;
        if let Some(line) = lines.unfinished_line {
            eprintln!(
                "nfnav: {}:{line}: an incomplete last line (interrupted run?) is left out",
                path.display()
            );
        }
        records.extend(lines.records.into_iter().map(|(_, r)| r));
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
