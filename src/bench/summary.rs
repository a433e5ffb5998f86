//! Summaries of benchmark records: per navigator and suite, the rates of success, collision,
//! timeout and dead cycle (with 95 % Wilson intervals when worlds were run with several seeds),
//! the mean time and path ratio over successes, the mean BARN score, the failures by category,
//! and how smoothly the wheels were commanded (Arena-rosnav and MRPB report smoothness beside
//! success).

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

use super::{Failure, Record, Shard, Status};
use crate::sim::{HitCategory, RobotMotion};

/// One line of the summary table.
#[derive(Clone, Debug, PartialEq)]
pub struct SummaryRow {
    /// The navigator's short name.
    pub label: String,
    /// The suite.
    pub suite: String,
    /// Episodes in the row, errors included.
    pub episodes: usize,
    /// Episodes that could not run.
    pub errors: usize,
    /// Episodes that reached the target without contact.
    pub successes: usize,
    /// Episodes that ended in a contact.
    pub collisions: usize,
    /// Episodes that ran out of time without contact.
    pub timeouts: usize,
    /// Timeouts trapped in a dead cycle.
    pub dead_cycles: usize,
    /// Mean time to the target over successes, s.
    pub mean_time_s: Option<f64>,
    /// Mean path ratio over successes.
    pub mean_path_ratio: Option<f64>,
    /// Mean BARN score over the episodes that ran and have an optimal path.
    pub mean_barn_score: Option<f64>,
    /// Whether any world ran with more than one seed (intervals are then shown).
    pub replicated: bool,
    /// Failed episodes by category, in [`Failure::ALL`]'s order.
    pub failures: [usize; 7],
    /// Smoothness: the mean over the episodes that ran of the wheel commands' mean absolute
    /// change per control period, m/s.
    pub mean_command_change_mps: Option<f64>,
    /// Smoothness: the mean over the episodes that ran of the wheel commands' sign reversals
    /// per minute.
    pub mean_reversals_per_min: Option<f64>,
    /// Movers' hits by category: unseen, faster, while standing, turning, backing, driving.
    pub hits: [usize; 6],
    /// Worlds of several robots: the robots of the episodes that ran (0 for one-robot suites)…
    pub robots: usize,
    /// …those that reached their targets without contact…
    pub robot_successes: usize,
    /// …those that reached their targets at all…
    pub robots_reached: usize,
    /// …and their contacts with another robot (a contact between two counts for both).
    pub robot_robot_contacts: usize,
    /// Mean makespan over the episodes in which every robot reached its target, s.
    pub mean_makespan_s: Option<f64>,
}

/// The categories mover hits are counted in, with their column names.
pub const HIT_CATEGORIES: [(HitCategory, &str); 6] = [
    (HitCategory::Unseen, "unseen"),
    (HitCategory::Faster, "faster"),
    (HitCategory::While(RobotMotion::Standing), "standing"),
    (HitCategory::While(RobotMotion::Turning), "turning"),
    (HitCategory::While(RobotMotion::Backing), "backing"),
    (HitCategory::While(RobotMotion::Driving), "driving"),
];

impl SummaryRow {
    /// Episodes that ran (the denominator of every rate).
    pub fn ran(&self) -> usize {
        self.episodes - self.errors
    }
    fn rate(&self, n: usize) -> f64 {
        if self.ran() == 0 { 0.0 } else { n as f64 / self.ran() as f64 }
    }
    /// Share of the episodes that ran which succeeded.
    pub fn success_rate(&self) -> f64 {
        self.rate(self.successes)
    }
    /// Share of the episodes that ran which ended in a contact.
    pub fn collision_rate(&self) -> f64 {
        self.rate(self.collisions)
    }
    /// Share of the episodes that ran which timed out.
    pub fn timeout_rate(&self) -> f64 {
        self.rate(self.timeouts)
    }
    /// Share of the episodes that ran which ended in a dead cycle.
    pub fn dead_cycle_rate(&self) -> f64 {
        self.rate(self.dead_cycles)
    }
}

/// The summary of some records: one row per navigator label and suite, in first-seen order.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// One row per navigator and suite.
    pub rows: Vec<SummaryRow>,
}

fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

impl Summary {
    /// The summary of `records`.
    pub fn of(records: &[Record]) -> Summary {
        let mut order: Vec<(String, String)> = Vec::new();
        let mut groups: BTreeMap<(String, String), Vec<&Record>> = BTreeMap::new();
        for r in records {
            let key = (r.label.clone(), r.suite.clone());
            if !groups.contains_key(&key) {
                order.push(key.clone());
            }
            groups.entry(key).or_default().push(r);
        }
        let rows = order
            .into_iter()
            .map(|key| {
                let g = &groups[&key];
                let count = |s: Status| g.iter().filter(|r| r.status == s).count();
                let successes: Vec<&&Record> = g.iter().filter(|r| r.status == Status::Success).collect();
                let times: Vec<f64> =
                    successes.iter().filter_map(|r| r.outcome.as_ref().map(|o| o.time_s)).collect();
                let ratios: Vec<f64> = successes.iter().filter_map(|r| r.path_ratio).collect();
                let scores: Vec<f64> = g.iter().filter_map(|r| r.barn_score).collect();
                let ran: Vec<_> = g.iter().filter_map(|r| r.outcome.as_ref()).collect();
                let changes: Vec<f64> = ran.iter().map(|o| o.command_change_mps).collect();
                let reversals: Vec<f64> = ran.iter().map(|o| o.reversals_per_min).collect();
                let fleets: Vec<&crate::sim::Fleet> = ran.iter().filter_map(|o| o.fleet.as_ref()).collect();
                let hits: Vec<HitCategory> = ran
                    .iter()
                    .flat_map(|o| o.contacts.iter().filter_map(|c| c.mover.map(|m| m.category())))
                    .collect();
                SummaryRow {
                    label: key.0,
                    suite: key.1,
                    episodes: g.len(),
                    errors: count(Status::Error),
                    successes: count(Status::Success),
                    collisions: count(Status::Collision),
                    timeouts: count(Status::Timeout),
                    dead_cycles: g.iter().filter(|r| r.dead_cycle()).count(),
                    mean_time_s: mean(&times),
                    mean_path_ratio: mean(&ratios),
                    mean_barn_score: mean(&scores),
                    replicated: g.iter().any(|r| r.replicate > 0),
                    failures: Failure::ALL.map(|c| g.iter().filter(|r| r.failure == Some(c)).count()),
                    mean_command_change_mps: mean(&changes),
                    mean_reversals_per_min: mean(&reversals),
                    hits: HIT_CATEGORIES.map(|(c, _)| hits.iter().filter(|h| **h == c).count()),
                    robots: fleets.iter().map(|f| f.robots.len()).sum(),
                    robot_successes: fleets.iter().flat_map(|f| &f.robots).filter(|r| r.success()).count(),
                    robots_reached: fleets.iter().map(|f| f.reached).sum(),
                    robot_robot_contacts: fleets
                        .iter()
                        .flat_map(|f| &f.robots)
                        .map(|r| r.contacts_robot)
                        .sum(),
                    mean_makespan_s: mean(&fleets.iter().filter_map(|f| f.makespan_s).collect::<Vec<_>>()),
                }
            })
            .collect();
        Summary { rows }
    }
}

/// The 95 % Wilson score interval of a rate of `k` in `n`.
pub fn wilson_interval(k: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (n, p, z) = (n as f64, k as f64 / n as f64, 1.959_963_984_540_054);
    let centre = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
    let half = z / (1.0 + z * z / n) * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

impl Summary {
    /// One table: a line per row, its navigator and suite, then `cells` of it.
    fn table(
        &self,
        f: &mut fmt::Formatter<'_>,
        columns: &[&str],
        cells: impl Fn(&SummaryRow) -> Vec<String>,
    ) -> fmt::Result {
        let header: Vec<String> =
            ["navigator", "suite"].iter().chain(columns).map(|c| c.to_string()).collect();
        let rows: Vec<Vec<String>> = self
            .rows
            .iter()
            .map(|r| [r.label.clone(), r.suite.clone()].into_iter().chain(cells(r)).collect())
            .collect();
        write_table(f, &header, &rows)
    }
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let pct = |row: &SummaryRow, k: usize| {
            let v = format!("{:.1}", 100.0 * row.rate(k));
            if row.replicated {
                let (lo, hi) = wilson_interval(k, row.ran());
                format!("{v} [{:.1}, {:.1}]", 100.0 * lo, 100.0 * hi)
            } else {
                v
            }
        };
        let opt = |v: Option<f64>, digits: usize| v.map_or("–".to_string(), |v| format!("{v:.digits$}"));
        let columns = [
            "episodes",
            "errors",
            "success %",
            "collision %",
            "timeout %",
            "dead cycle %",
            "mean time s",
            "path ratio",
            "BARN score",
        ];
        self.table(f, &columns, |r| {
            vec![
                r.episodes.to_string(),
                r.errors.to_string(),
                pct(r, r.successes),
                pct(r, r.collisions),
                pct(r, r.timeouts),
                pct(r, r.dead_cycles),
                opt(r.mean_time_s, 1),
                opt(r.mean_path_ratio, 3),
                opt(r.mean_barn_score, 4),
            ]
        })?;
        // Why the failed episodes failed, in counts.
        let columns: Vec<&str> = ["failed"].into_iter().chain(Failure::ALL.map(|c| c.name())).collect();
        writeln!(f)?;
        self.table(f, &columns, |r| {
            [(r.ran() - r.successes).to_string()]
                .into_iter()
                .chain(r.failures.map(|n| n.to_string()))
                .collect()
        })?;
        // How smoothly the wheels were commanded.
        writeln!(f)?;
        self.table(f, &["command change mm/s", "reversals /min"], |r| {
            vec![opt(r.mean_command_change_mps.map(|v| 1000.0 * v), 2), opt(r.mean_reversals_per_min, 1)]
        })?;
        // Worlds of several robots: robot-level beside the episode-level success above.
        if self.rows.iter().any(|r| r.robots > 0) {
            let columns =
                ["robots", "robot success %", "robots reached %", "robot-robot contacts", "mean makespan s"];
            writeln!(f)?;
            self.table(f, &columns, |r| {
                let share = |k: usize| {
                    if r.robots == 0 {
                        "–".to_string()
                    } else {
                        format!("{:.1}", 100.0 * k as f64 / r.robots as f64)
                    }
                };
                vec![
                    r.robots.to_string(),
                    share(r.robot_successes),
                    share(r.robots_reached),
                    r.robot_robot_contacts.to_string(),
                    opt(r.mean_makespan_s, 1),
                ]
            })?;
        }
        // How the movers' hits came about, where there were any.
        if self.rows.iter().any(|r| r.hits.iter().sum::<usize>() > 0) {
            let columns: Vec<&str> =
                ["mover hits"].into_iter().chain(HIT_CATEGORIES.map(|(_, name)| name)).collect();
            writeln!(f)?;
            self.table(f, &columns, |r| {
                [r.hits.iter().sum::<usize>().to_string()]
                    .into_iter()
                    .chain(r.hits.map(|n| n.to_string()))
                    .collect()
            })?;
        }
        Ok(())
    }
}

/// Writes `header` and `rows` as aligned columns: the first two (names) left, the rest (numbers)
/// right, two spaces apart.
fn write_table(f: &mut fmt::Formatter<'_>, header: &[String], rows: &[Vec<String>]) -> fmt::Result {
    let mut widths: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for row in rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    for cells in std::iter::once(header).chain(rows.iter().map(Vec::as_slice)) {
        for (i, (cell, w)) in cells.iter().zip(&widths).enumerate() {
            let pad = " ".repeat(w - cell.chars().count());
            if i < 2 {
                write!(f, "{cell}{pad}")?;
            } else {
                write!(f, "{pad}{cell}")?;
            }
            write!(f, "{}", if i + 1 < cells.len() { "  " } else { "\n" })?;
        }
    }
    Ok(())
}

/// Why saved records cannot be merged into one summary.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MergeError {
    /// An episode appears twice.
    #[error(
        "navigator `{label}`: episode {episode} appears more than once (overlapping shards, or the same file twice)"
    )]
    Duplicate {
        /// The navigator's name.
        label: String,
        /// The episode's index.
        episode: usize,
    },
    /// Episodes are missing.
    #[error(
        "navigator `{label}`: {missing} of {total} episodes are missing (the first: {first:?}){}: a shard is missing or was interrupted",
        shards_missing(shards, *shard_count)
    )]
    Missing {
        /// The navigator's name.
        label: String,
        /// How many are missing.
        missing: usize,
        /// Episodes in the benchmark.
        total: usize,
        /// The first missing indices.
        first: Vec<usize>,
        /// The shard count the records were run with, when they agree on one.
        shard_count: Option<u32>,
        /// The shards with missing episodes: (index, missing, episodes of that shard).
        shards: Vec<(u32, usize, usize)>,
    },
    /// The records come from different benchmarks.
    #[error(
        "navigator `{label}`: records disagree on the number of episodes ({a} and {b}): they come from different benchmarks"
    )]
    Mismatch {
        /// The navigator's name.
        label: String,
        /// One count.
        a: usize,
        /// The other.
        b: usize,
    },
}

/// Checks that the records of each navigator cover their benchmark's episodes exactly once: the
/// merge of complete, non-overlapping shards.
pub fn check_complete(records: &[Record]) -> Result<(), MergeError> {
    let mut seen: BTreeMap<&str, (usize, BTreeSet<usize>)> = BTreeMap::new();
    for r in records {
        let (total, set) = seen.entry(&r.label).or_insert((r.episodes_total, BTreeSet::new()));
        if *total != r.episodes_total {
            return Err(MergeError::Mismatch { label: r.label.clone(), a: *total, b: r.episodes_total });
        }
        if !set.insert(r.episode) {
            return Err(MergeError::Duplicate { label: r.label.clone(), episode: r.episode });
        }
    }
    for (label, (total, set)) in seen {
        if set.len() != total {
            let missing: Vec<usize> = (0..total).filter(|i| !set.contains(i)).collect();
            // Which shards they belong to, when the records agree on how the run was split.
            let mut counts = records
                .iter()
                .filter(|r| r.label == label)
                .map(|r| r.shard.parse::<Shard>().map(|s| s.count).ok());
            let first_count = counts.next().flatten();
            let shard_count = first_count.filter(|&n| counts.all(|c| c == Some(n)));
            let shards = shard_count.map_or_else(Vec::new, |count| {
                (0..count)
                    .map(|index| Shard { index, count })
                    .filter_map(|s| {
                        let lost = missing.iter().filter(|&&e| s.holds(e)).count();
                        (lost > 0).then_some((s.index, lost, s.len_of(total)))
                    })
                    .collect()
            });
            return Err(MergeError::Missing {
                label: label.to_string(),
                missing: missing.len(),
                total,
                first: missing.into_iter().take(5).collect(),
                shard_count,
                shards,
            });
        }
    }
    Ok(())
}

/// ", from shards 1/3 (all 2 of its episodes), 2/3 (1 of 2)" for the missing-episodes message.
fn shards_missing(shards: &[(u32, usize, usize)], count: Option<u32>) -> String {
    let Some(n) = count else { return String::new() };
    let each: Vec<String> = shards
        .iter()
        .map(|&(i, lost, of)| {
            if lost == of {
                format!("{i}/{n} (all {of} of its episodes)")
            } else {
                format!("{i}/{n} ({lost} of {of})")
            }
        })
        .collect();
    format!(", from shard{} {}", if each.len() == 1 { "" } else { "s" }, each.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_interval_known_values() {
        // 50 of 100: 0.5 ± 0.0962 (standard tables: [0.404, 0.596]).
        let (lo, hi) = wilson_interval(50, 100);
        assert!((lo - 0.4038).abs() < 1e-3 && (hi - 0.5962).abs() < 1e-3, "{lo} {hi}");
        let (lo, hi) = wilson_interval(0, 10);
        assert_eq!(lo, 0.0);
        assert!((hi - 0.2775).abs() < 1e-3, "{hi}");
    }
}
