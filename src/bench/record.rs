//! One episode's record: one JSON line of a benchmark's output.

use serde::{Deserialize, Serialize};

use super::{BenchConfig, Episode, barn_score};
use crate::sim::{ContactWith, Outcome};

/// How an episode ended, BARN's way: a contact is a failure whatever came after.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Reached the success disc without touching anything.
    Success,
    /// Touched an obstacle, a mover or another robot.
    Collision,
    /// Neither, when the time ran out.
    Timeout,
    /// The episode could not run (unreadable, invalid or unsolvable world).
    Error,
}

/// Why an episode failed, told from its outcome (the last `dead_cycle_window` s of it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Failure {
    /// Touched an obstacle.
    Collision,
    /// A mover ran into the robot (or it into a mover).
    HitByMover,
    /// Two robots of a world of several touched.
    RobotContact,
    /// Trapped, hardly moving: under 1 m driven in the last stretch.
    Stall,
    /// Trapped, going round: at least two full turns in the last stretch.
    Circling,
    /// Trapped, rocking back and forth in a small area (at a gap).
    Oscillation,
    /// Out of time while still getting nearer the target.
    TimeoutProgressing,
}

impl Failure {
    /// The failure of an episode that ended with `o` (none if it succeeded).
    pub fn of(o: &Outcome) -> Option<Failure> {
        if let Some(first) = o.contacts.first() {
            return Some(match first.with {
                ContactWith::Mover(_) => Failure::HitByMover,
                ContactWith::Robot(_) => Failure::RobotContact,
                ContactWith::Obstacle(_) => Failure::Collision,
            });
        }
        if o.reached {
            return None;
        }
        Some(if !o.dead_cycle {
            Failure::TimeoutProgressing
        } else if o.window_path_m < 1.0 {
            Failure::Stall
        } else if o.window_turn_rad >= 4.0 * std::f64::consts::PI {
            Failure::Circling
        } else {
            Failure::Oscillation
        })
    }

    /// Every kind, in the order of the tables.
    pub const ALL: [Failure; 7] = [
        Failure::Stall,
        Failure::Circling,
        Failure::Oscillation,
        Failure::HitByMover,
        Failure::RobotContact,
        Failure::Collision,
        Failure::TimeoutProgressing,
    ];

    /// The kind's name in tables.
    pub fn name(self) -> &'static str {
        match self {
            Failure::Collision => "collision",
            Failure::HitByMover => "hit by a mover",
            Failure::RobotContact => "robot contact",
            Failure::Stall => "stall",
            Failure::Circling => "circling",
            Failure::Oscillation => "oscillation",
            Failure::TimeoutProgressing => "timeout while progressing",
        }
    }
}

/// One episode: every field of `nfnav run --json` (when it ran) and the benchmark's own.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// The suite's name.
    pub suite: String,
    /// The world's file, or none for a generated world.
    pub world_file: Option<String>,
    /// The world's name in the suite (its file, or the generated world's name).
    pub world_id: String,
    /// Position in the unsharded list of episodes, and that list's length.
    pub episode: usize,
    /// Episodes in the unsharded list.
    pub episodes_total: usize,
    /// The shard that ran it, `I/N`.
    pub shard: String,
    /// Which of the world's runs this is (0 to seeds − 1).
    pub replicate: u32,
    /// The episode's seed.
    pub seed: u64,
    /// The navigator's short name, for summaries, and its settings in full.
    pub label: String,
    /// The navigator's settings in full.
    pub settings: serde_json::Value,
    /// How the episode ended.
    pub status: Status,
    /// Why the episode could not run (status `error`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Whether the robot was hit by a mover (its first contact was with one).
    #[serde(default)]
    pub hit_by_mover: bool,
    /// Why it failed, when it did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<Failure>,
    #[serde(flatten)]
    /// The episode's outcome, as `nfnav run --json` prints it (none for an error).
    pub outcome: Option<Outcome>,
    /// The planner's shortest path into the success disc, m.
    pub optimal_length_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    /// Why there is no optimal path, or what it leaves out.
    pub optimal_note: Option<String>,
    /// The world's published shortest path (BARN's), m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_length_m: Option<f64>,
    /// Travelled / optimal, for successes.
    pub path_ratio: Option<f64>,
    /// BARN's score (0 for a failure), where there is an optimal path.
    pub barn_score: Option<f64>,
    /// Wall-clock time of the episode, s (the only field that depends on the machine).
    pub wall_time_s: f64,
}

impl Record {
    pub(super) fn new(ep: &Episode<'_>, config: &BenchConfig) -> Record {
        Record {
            suite: ep.suite.to_string(),
            world_file: ep.world.file.as_ref().map(|f| f.display().to_string()),
            world_id: ep.world.id.clone(),
            episode: ep.index,
            episodes_total: config.episodes_total,
            shard: config.shard.to_string(),
            replicate: ep.replicate,
            seed: ep.seed,
            label: config.label.clone(),
            settings: config.settings.clone(),
            status: Status::Error,
            error: None,
            hit_by_mover: false,
            failure: None,
            outcome: None,
            optimal_length_m: None,
            optimal_note: None,
            reference_length_m: None,
            path_ratio: None,
            barn_score: None,
            wall_time_s: 0.0,
        }
    }

    pub(super) fn set_outcome(&mut self, o: Outcome) {
        self.status = if o.collisions > 0 {
            Status::Collision
        } else if o.reached {
            Status::Success
        } else {
            Status::Timeout
        };
        self.hit_by_mover = matches!(o.contacts.first(), Some(c) if matches!(c.with, ContactWith::Mover(_)));
        self.failure = Failure::of(&o);
        let success = self.status == Status::Success;
        if let Some(opt) = self.optimal_length_m {
            self.barn_score = Some(barn_score(success, opt, o.time_s));
            if success && opt > 0.0 {
                self.path_ratio = Some(o.path_length_m / opt);
            }
        }
        self.outcome = Some(o);
    }

    pub(super) fn set_error(&mut self, why: String) {
        self.status = Status::Error;
        self.error = Some(why);
        (self.optimal_length_m, self.path_ratio, self.barn_score) = (None, None, None);
    }

    /// The record as one JSON line (no newline).
    pub fn to_json_line(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string(self)
    }

    /// The same record without its wall time: what must not depend on threads or shards.
    pub fn without_timing(&self) -> Record {
        Record { wall_time_s: 0.0, shard: String::new(), ..self.clone() }
    }

    /// Whether the episode ended trapped (see [`Outcome::dead_cycle`]).
    pub fn dead_cycle(&self) -> bool {
        self.outcome.as_ref().is_some_and(|o| o.dead_cycle)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::Contact;

    #[test]
    fn the_first_contact_names_the_failure() {
        let touch =
            |with| Contact { time_s: 1.0, with, robot_position: (0.0, 0.0), mover: None, robot: None };
        let mut o = Outcome::of_fleet("w", 10.0, Vec::new());
        o.fleet = None;
        for (with, failure) in [
            (ContactWith::Obstacle(0), Failure::Collision),
            (ContactWith::Mover(1), Failure::HitByMover),
            (ContactWith::Robot(2), Failure::RobotContact),
        ] {
            o.contacts = vec![touch(with), touch(ContactWith::Obstacle(3))];
            assert_eq!(Failure::of(&o), Some(failure));
        }
        assert_eq!(Failure::RobotContact.name(), "robot contact");
    }
}
