//! `nfnav import barn SRC… -o DIR`: BARN's Gazebo worlds as our world files.

use std::path::{Path, PathBuf};

use clap::Subcommand;
use neurofuzzy_nav::bench::barn;
use neurofuzzy_nav::bench::suite::natural_cmp;
use neurofuzzy_nav::ron_file::RonFile;

use super::CliResult;

#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    source: Source,
}

#[derive(Subcommand)]
enum Source {
    /// BARN's `world_N.world` files (or folders holding them), each with its optimal path
    /// `path_files/path_N.npy` where there is one.
    Barn {
        /// World files or folders of them.
        #[arg(required = true, value_name = "SRC")]
        sources: Vec<PathBuf>,
        /// Output directory (created if missing).
        #[arg(short, long, value_name = "DIR")]
        output: PathBuf,
    },
}

pub fn run(args: Args) -> CliResult {
    let Source::Barn { sources, output } = args.source;
    let mut files = Vec::new();
    for s in &sources {
        if s.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(s)
                .map_err(|e| format!("{}: cannot read the directory: {e}", s.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "world"))
                .collect();
            found.sort_by(|a, b| natural_cmp(&a.to_string_lossy(), &b.to_string_lossy()));
            if found.is_empty() {
                return Err(format!("{}: no .world files", s.display()).into());
            }
            files.extend(found);
        } else {
            files.push(s.clone());
        }
    }
    std::fs::create_dir_all(&output).map_err(|e| format!("{}: cannot create: {e}", output.display()))?;
    let mut with_path = 0;
    for f in &files {
        let path_file = barn::path_file_for(f);
        let world = barn::import(f, path_file.as_deref())?;
        with_path += path_file.is_some() as usize;
        let stem = f.file_stem().and_then(|s| s.to_str()).unwrap_or("world");
        let out = output.join(format!("{stem}.ron"));
        let text = format!("{}{}\n", header(f, path_file.as_deref()), world.to_ron()?);
        std::fs::write(&out, text).map_err(|e| format!("{}: cannot write: {e}", out.display()))?;
    }
    println!(
        "{} BARN worlds ({with_path} with an optimal path) written to {}",
        files.len(),
        output.display()
    );
    Ok(())
}

fn header(world: &Path, path: Option<&Path>) -> String {
    let name = |p: &Path| p.file_name().map_or(String::new(), |n| n.to_string_lossy().into_owned());
    format!(
        "// BARN (github.com/Daffan/the-barn-challenge, MIT licence) {}{}, converted by `nfnav import barn`.\n\
         // Start, goal and 1 m success radius as BARN's run.py; time limit 100 s × 2 m/s / 0.15 m/s.\n",
        name(world),
        path.map_or(String::new(), |p| format!(" with {}", name(p)))
    )
}
