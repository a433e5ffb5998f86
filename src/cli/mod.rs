//! Command-line interface. Each subcommand lives in its own module; they share the parameter and
//! rule-set choices of [`choice`].

mod bench;
mod check;
mod choice;
mod episode;
mod export_fll;
mod generate;
mod import;
mod infer;
mod plot;
mod prune;
mod run;
mod train;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Errors reach the user as one line on stderr; library errors already name file, line and column.
pub type CliResult = Result<(), Box<dyn std::error::Error>>;

#[derive(Parser)]
#[command(
    name = "nfnav",
    version,
    about = "Zhu & Yang's neurofuzzy robot navigation: controller, simulator, tools"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Validate a world file and say what it contains.
    Check(check::Args),
    /// Write the controller in the FuzzyLite Language (paper units) to stdout or a file.
    ExportFll(export_fll::Args),
    /// Run one headless episode in a world and print a summary.
    Run(run::Args),
    /// Run an episode and draw the world, the trajectory, the sonar echoes and the target's path
    /// to an SVG file (`--speeds` adds the wheel-speed profile).
    Plot(plot::Args),
    /// Read CSV rows `d_left,d_front,d_right,theta,speed` (m, m, m, rad CCW, m/s) on stdin and
    /// print `a_left,a_right` (m/s²) per row.
    Infer(infer::Args),
    /// Demonstrate a world's expert path, tune the 21 membership centres by LMS (eqs 8–13) and
    /// write the parameters.
    Train(train::Args),
    /// Suppress redundant rules: Fig 6 on the weight vectors, or by their effect on recorded
    /// inputs; `--table` compares with Table III.
    Prune(prune::Args),
    /// Run every world of some suites (in parallel), one JSON line per episode, and summarize;
    /// `bench summarize FILE…` summarizes saved lines.
    Bench(bench::Args),
    /// Write seeded worlds of a kind (clutter, traps, maze, crossing, dynamic, office) for benchmark suites.
    Generate(generate::Args),
    /// Convert other benchmarks' worlds to world files (`import barn`).
    Import(import::Args),
}

pub fn main() -> ExitCode {
    // Like other Unix filters, end quietly when the reader of our output goes away
    // (`nfnav prune --table | head`) instead of panicking in `println!`.
    #[cfg(unix)]
    // SAFETY: restoring the default action of one signal before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Check(args) => check::run(args),
        Command::ExportFll(args) => export_fll::run(args),
        Command::Infer(args) => infer::run(args),
        Command::Run(args) => run::run(args),
        Command::Plot(args) => plot::run(args),
        Command::Train(args) => train::run(args),
        Command::Prune(args) => prune::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Generate(args) => generate::run(args),
        Command::Import(args) => import::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("nfnav: error: {e}");
            ExitCode::FAILURE
        }
    }
}
