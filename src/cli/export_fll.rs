//! `nfnav export-fll`.

use std::path::PathBuf;

use neurofuzzy_nav::fuzzy::fll;

use super::CliResult;
use super::choice::ControllerArgs;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    controller: ControllerArgs,
    /// Write to this file instead of stdout.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Engine name in the FLL.
    #[arg(long, default_value = "NeurofuzzyNav")]
    name: String,
}

pub fn run(args: Args) -> CliResult {
    let text = fll::to_fll(&args.controller.params()?, &args.controller.rules()?, &args.name);
    match args.output {
        Some(path) => {
            std::fs::write(&path, text).map_err(|e| format!("{}: cannot write: {e}", path.display()))?
        }
        None => print!("{text}"),
    }
    Ok(())
}
