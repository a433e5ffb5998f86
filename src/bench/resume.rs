//! Resuming an interrupted run: which of a shard's episodes its output file already holds.
//!
//! A scheduler that preempts or times out an array task runs it again from the start
//! (Slurm `--requeue`, Kubernetes `backoffLimit`); with `nfnav bench --resume` the task keeps the
//! records it already wrote and runs only the rest. A record counts as done only if it is the
//! same episode of the same benchmark: the same world, replicate and seed at the same place in
//! the episode list, the same navigator and settings. Anything else in the file means it belongs
//! to another run, and resuming into it would mix two benchmarks: that is refused.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::{BenchConfig, Episode, Record, RecordLines};

/// Why a file cannot be resumed into.
#[derive(Debug, thiserror::Error)]
pub enum ResumeError {
    /// A record of another benchmark or configuration.
    #[error("{}:{line}: {what}; --resume continues the run that wrote the file (or write to a new file)", path.display())]
    Foreign {
        /// The file.
        path: PathBuf,
        /// 1-based line of the record.
        line: usize,
        /// How it differs.
        what: String,
    },
    /// The same episode twice.
    #[error("{}:{line}: episode {episode} is recorded twice (lines {first} and {line})", path.display())]
    Duplicate {
        /// The file.
        path: PathBuf,
        /// The later line.
        line: usize,
        /// Its first line.
        first: usize,
        /// The episode.
        episode: usize,
    },
}

/// The records of `lines` (read from `path`) that are episodes of `episodes` run with `config`,
/// in file order; an error for any record that is not.
pub fn recorded(
    path: &Path,
    lines: &RecordLines,
    episodes: &[Episode<'_>],
    config: &BenchConfig,
) -> Result<Vec<Record>, ResumeError> {
    let by_index: HashMap<usize, &Episode<'_>> = episodes.iter().map(|e| (e.index, e)).collect();
    let mut first_line: HashMap<usize, usize> = HashMap::new();
    let mut done = Vec::with_capacity(lines.records.len());
    for (line, r) in &lines.records {
        let foreign = |what: String| ResumeError::Foreign { path: path.to_path_buf(), line: *line, what };
        if r.label != config.label || r.settings != config.settings {
            return Err(foreign(format!(
                "a record of navigator `{}` with other settings than this run's `{}`",
                r.label, config.label
            )));
        }
        if r.episodes_total != config.episodes_total {
            return Err(foreign(format!(
                "a record of a benchmark of {} episodes, this one has {}",
                r.episodes_total, config.episodes_total
            )));
        }
        if r.shard != config.shard.to_string() {
            return Err(foreign(format!(
                "a record of shard {}, this run is shard {}",
                r.shard, config.shard
            )));
        }
        let Some(ep) = by_index.get(&r.episode) else {
            return Err(foreign(format!("episode {} is not one of shard {}'s", r.episode, config.shard)));
        };
        if (r.suite.as_str(), r.world_id.as_str(), r.replicate, r.seed)
            != (ep.suite, ep.world.id.as_str(), ep.replicate, ep.seed)
        {
            return Err(foreign(format!(
                "episode {} was {} of suite {} (replicate {}, seed {}), now it is {} of {} (replicate {}, seed {})",
                r.episode,
                r.world_id,
                r.suite,
                r.replicate,
                r.seed,
                ep.world.id,
                ep.suite,
                ep.replicate,
                ep.seed
            )));
        }
        if let Some(&first) = first_line.get(&r.episode) {
            return Err(ResumeError::Duplicate {
                path: path.to_path_buf(),
                line: *line,
                first,
                episode: r.episode,
            });
        }
        first_line.insert(r.episode, *line);
        done.push(r.clone());
    }
    Ok(done)
}
