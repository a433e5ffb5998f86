//! Benchmarks: every world of some suites, run by a navigator, in parallel, one record per
//! episode; summaries of records; shards for cluster job arrays.
//!
//! An episode is one world run once with one seed. The episodes of a benchmark are listed in a
//! stable order (suites as given, each suite's worlds in order, then the seeds), so a shard
//! `I/N` (every N-th episode from the I-th) is the same set wherever and however it runs, and
//! every result but the wall time is the same whatever the number of threads. Each episode's
//! seed is derived from the base seed and the episode's identity (suite, world, replicate), so
//! a rerun of one shard reproduces it exactly.
//!
//! Rules of an episode (BARN's): the episode ends at the robot's first contact, which counts as
//! a failure; the optimal path is the planner's shortest path of the robot's disc into the
//! success disc ([`crate::planner`]); path ratio = travelled / optimal over successes; BARN
//! score = success · OT / clip(AT, 2·OT, 8·OT) with OT = optimal / 0.15 m/s.

pub mod barn;
pub mod generate;
mod lines;
mod record;
mod resume;
pub mod suite;
mod summary;

use std::panic::AssertUnwindSafe;
use std::sync::OnceLock;
use std::time::Instant;

pub use lines::{LinesError, RecordLines, read_record_lines};
pub use record::{Failure, Record, Status};
pub use resume::{ResumeError, recorded};
pub use summary::{MergeError, Summary, SummaryRow, check_complete, wilson_interval};

use crate::bench::suite::{Suite, SuiteWorld};
use crate::planner::{self, PlanError, PlannerConfig};
use crate::robot::MAX_WHEEL_SPEED;
use crate::sim::{Plugin, SimConfig, Simulation};

/// Which share of the episodes this process runs: every `count`-th from `index` on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// This shard's index, 0-based.
    pub index: u32,
    /// Number of shards.
    pub count: u32,
}

impl Default for Shard {
    fn default() -> Self {
        Shard { index: 0, count: 1 }
    }
}

impl Shard {
    /// Whether the episode at `index` of the unsharded list is this shard's.
    pub fn holds(self, index: usize) -> bool {
        index % self.count as usize == self.index as usize
    }

    /// How many of `total` episodes are this shard's.
    pub fn len_of(self, total: usize) -> usize {
        (0..total).filter(|&i| self.holds(i)).count()
    }
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let (i, n) = s.split_once('/').ok_or_else(|| format!("`{s}` is not a shard I/N (e.g. 0/4)"))?;
        let (index, count): (u32, u32) = (
            i.trim().parse().map_err(|_| format!("`{i}` is not a shard index"))?,
            n.trim().parse().map_err(|_| format!("`{n}` is not a shard count"))?,
        );
        if count == 0 || index >= count {
            return Err(format!(
                "shard {index}/{count}: the index must be at least 0 and less than the count"
            ));
        }
        Ok(Shard { index, count })
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// One episode to run: a world of a suite, a replicate, its seed.
#[derive(Clone, Copy, Debug)]
pub struct Episode<'a> {
    /// Position in the unsharded list.
    pub index: usize,
    /// The suite's name.
    pub suite: &'a str,
    /// The world.
    pub world: &'a SuiteWorld,
    /// Which of the world's `seeds` runs this is.
    pub replicate: u32,
    /// The episode's seed, derived from the base seed and its identity.
    pub seed: u64,
    /// Where the world's optimal path length is kept once computed (shared by its replicates).
    optimal: &'a OnceLock<Result<f64, PlanError>>,
}

/// The world-level state the episodes of a benchmark share: each world's optimal path length,
/// computed once by whichever episode needs it first.
pub struct Plans {
    plans: Vec<Vec<OnceLock<Result<f64, PlanError>>>>,
}

impl Plans {
    /// One empty slot per world of the suites.
    pub fn for_suites(suites: &[Suite]) -> Plans {
        Plans { plans: suites.iter().map(|s| s.worlds.iter().map(|_| OnceLock::new()).collect()).collect() }
    }
}

/// Every episode of `suites` with `seeds` replicates each, in the stable order.
pub fn episodes<'a>(suites: &'a [Suite], plans: &'a Plans, seeds: u32, base_seed: u64) -> Vec<Episode<'a>> {
    let mut out = Vec::new();
    for (suite, plans) in suites.iter().zip(&plans.plans) {
        for (world, optimal) in suite.worlds.iter().zip(plans) {
            for replicate in 0..seeds.max(1) {
                let seed = episode_seed(base_seed, &suite.name, &world.id, replicate);
                out.push(Episode { index: out.len(), suite: &suite.name, world, replicate, seed, optimal });
            }
        }
    }
    out
}

/// This shard's episodes.
pub fn shard<'a>(episodes: Vec<Episode<'a>>, shard: Shard) -> Vec<Episode<'a>> {
    episodes.into_iter().filter(|e| shard.holds(e.index)).collect()
}

/// A seed from the base seed and the episode's identity: FNV-1a over the names, then
/// SplitMix64's finaliser, so neighbouring episodes get unrelated seeds. Stable across machines
/// and versions.
pub fn episode_seed(base: u64, suite: &str, world: &str, replicate: u32) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in suite.bytes().chain([0]).chain(world.bytes()).chain([0]).chain(replicate.to_le_bytes()) {
        h = (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3);
    }
    let mut z = h ^ base.wrapping_mul(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// What every episode of a benchmark shares.
pub struct BenchConfig {
    /// The simulator's settings (the benchmark stops an episode at the first contact).
    pub sim: SimConfig,
    /// How optimal paths are planned.
    pub planner: PlannerConfig,
    /// A short name of the navigator and its settings, for summaries.
    pub label: String,
    /// The settings in full, copied into every record.
    pub settings: serde_json::Value,
    /// Episodes in the unsharded list, and this run's shard.
    pub episodes_total: usize,
    /// This run's shard.
    pub shard: Shard,
}

/// Makes the plugins that drive one episode (the navigators first) of a world (with the folder
/// its relative paths start from), for that episode's seed, or says why it cannot.
pub type PluginFactory<'a> =
    dyn Fn(&crate::world::World, &std::path::Path, u64) -> Result<Vec<Box<dyn Plugin>>, String> + Sync + 'a;

/// Runs one episode and makes its record. Never panics on a bad world: a world that cannot be
/// read, built or solved gives a record with status `error` and the reason.
pub fn run_episode(ep: &Episode<'_>, config: &BenchConfig, plugins: &PluginFactory<'_>) -> Record {
    let started = Instant::now();
    let mut record = Record::new(ep, config);
    let outcome = std::panic::catch_unwind(AssertUnwindSafe(|| -> Result<_, String> {
        let world = ep.world.world.as_ref().map_err(|e| e.clone())?;
        // A world of several robots: the sum of each robot's own, so that the episode's path
        // ratio compares the robots' summed paths with it.
        let optimal = ep
            .optimal
            .get_or_init(|| planner::robots_shortest_lengths(world, &config.planner).map(|l| l.iter().sum()));
        match optimal {
            Ok(length) => record.optimal_length_m = Some(*length),
            Err(PlanError::MovingTarget) => {
                record.optimal_note = Some("no optimal path: the target moves".into())
            }
            Err(e) => return Err(format!("unsolvable: {e}")),
        }
        if !world.reference_path.is_empty() {
            record.reference_length_m = Some(crate::geometry::polyline_length(&world.reference_path));
        }
        if !world.movers.is_empty() && record.optimal_length_m.is_some() {
            record.optimal_note = Some("optimal path among the static obstacles (movers ignored)".into());
        }
        let settings = SimConfig { seed: ep.seed, ..config.sim.clone() };
        let mut sim = Simulation::new(world, settings).map_err(|e| e.to_string())?;
        let dir =
            ep.world.file.as_deref().and_then(std::path::Path::parent).unwrap_or(std::path::Path::new("."));
        let mut owned = plugins(world, dir, ep.seed)?;
        let mut list: Vec<&mut dyn Plugin> = owned.iter_mut().map(|p| &mut **p as &mut dyn Plugin).collect();
        Ok(sim.run(&mut list))
    }));
    match outcome {
        Ok(Ok(outcome)) => record.set_outcome(outcome),
        Ok(Err(e)) => record.set_error(e),
        Err(panic) => {
            let why = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            record.set_error(format!("the episode panicked (a bug, please report it): {why}"));
        }
    }
    record.wall_time_s = started.elapsed().as_secs_f64();
    record
}

/// BARN's score of an episode: success · OT / clip(AT, 2·OT, 8·OT), OT the optimal time at our
/// top speed.
pub fn barn_score(success: bool, optimal_length: f64, time: f64) -> f64 {
    if !success || optimal_length <= 0.0 {
        return 0.0;
    }
    let ot = optimal_length / MAX_WHEEL_SPEED;
    ot / time.clamp(2.0 * ot, 8.0 * ot)
}

/// Runs `episodes` on `jobs` threads, handing each record to `sink` (on the calling thread) as
/// soon as it is done; returns the records in episode order.
pub fn run(
    episodes: &[Episode<'_>],
    config: &BenchConfig,
    jobs: usize,
    plugins: &PluginFactory<'_>,
    mut sink: impl FnMut(&Record),
) -> Result<Vec<Record>, rayon::ThreadPoolBuildError> {
    use rayon::prelude::*;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs.max(1)).build()?;
    let (tx, rx) = std::sync::mpsc::channel::<Record>();
    let mut records = Vec::with_capacity(episodes.len());
    std::thread::scope(|scope| {
        scope.spawn(move || {
            pool.install(|| {
                episodes.par_iter().for_each_with(tx, |tx, ep| {
                    // The receiver lives until every record is in.
                    let _ = tx.send(run_episode(ep, config, plugins));
                });
            });
        });
        for record in rx {
            sink(&record);
            records.push(record);
        }
    });
    records.sort_by_key(|r| r.episode);
    Ok(records)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_reject() {
        assert_eq!("1/4".parse::<Shard>(), Ok(Shard { index: 1, count: 4 }));
        assert!("3/2".parse::<Shard>().is_err());
        assert!("0/0".parse::<Shard>().is_err());
        assert!("x".parse::<Shard>().is_err());
    }

    #[test]
    fn barn_score_is_clipped() {
        let ot = 10.0 / MAX_WHEEL_SPEED;
        assert_eq!(barn_score(true, 10.0, ot), 0.5, "faster than 2·OT scores 1/2");
        assert_eq!(barn_score(true, 10.0, 100.0 * ot), 0.125, "slower than 8·OT scores 1/8");
        assert!((barn_score(true, 10.0, 4.0 * ot) - 0.25).abs() < 1e-12);
        assert_eq!(barn_score(false, 10.0, 4.0 * ot), 0.0);
    }

    #[test]
    fn seeds_differ_by_identity_and_are_stable() {
        let a = episode_seed(0, "barn", "w1", 0);
        assert_ne!(a, episode_seed(0, "barn", "w1", 1));
        assert_ne!(a, episode_seed(0, "barn", "w2", 0));
        assert_ne!(a, episode_seed(1, "barn", "w1", 0));
        assert_eq!(a, episode_seed(0, "barn", "w1", 0));
    }
}
