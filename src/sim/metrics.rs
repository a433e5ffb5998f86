//! Episode outcome and metrics, computed from the simulated world (not from what the controller
//! believes).

use serde::{Deserialize, Serialize};

use crate::geometry::Point;
use crate::robot::WheelCommand;

/// What the robot touched.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ContactWith {
    /// A static obstacle, by its index in the world file.
    Obstacle(usize),
    /// A moving obstacle, by its index in the world file.
    Mover(usize),
    /// Another robot, by its index in the world's `robots` list (its name is in
    /// [`Contact::robot`]).
    Robot(usize),
}

/// One distinct contact: the robot's disc touched an obstacle, a mover or another robot (their
/// gap was at most 1 mm), counted once until they part.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Contact {
    /// When the contact began, s.
    pub time_s: f64,
    /// What the robot touched.
    pub with: ContactWith,
    /// Where the robot's centre was, m.
    pub robot_position: (f64, f64),
    /// For a mover's hit, how it came about.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mover: Option<MoverHit>,
    /// For another robot, its name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<String>,
}

/// What the robot did when a mover hit it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum RobotMotion {
    /// Below 2 cm/s and 0.1 rad/s.
    Standing,
    /// Turning on the spot (below 2 cm/s, at least 0.1 rad/s).
    Turning,
    /// Backing up (at least 2 cm/s backwards).
    Backing,
    /// Driving forwards (at least 2 cm/s).
    Driving,
}

impl RobotMotion {
    /// The motion of a robot at `speed` m/s along its heading, turning at `yaw_rate` rad/s.
    pub fn of(speed: f64, yaw_rate: f64) -> Self {
        match speed {
            v if v >= 0.02 => RobotMotion::Driving,
            v if v <= -0.02 => RobotMotion::Backing,
            _ if yaw_rate.abs() >= 0.1 => RobotMotion::Turning,
            _ => RobotMotion::Standing,
        }
    }
}

/// How a mover's hit came about, from the simulated world: where the mover was as the robot's
/// sonars would see it, at the contact and 2 s before, what the robot was doing, and how fast
/// the mover went. The sonar ring sees the front half (±92.5°: the outer sensors at ±80° with
/// their 12.5° half cones); a mover outside it at both times came unseen.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MoverHit {
    /// The mover centre's bearing from the robot's heading at the contact, degrees.
    pub bearing_deg: f64,
    /// The same 2 s before the contact (from the robot's pose then), degrees.
    pub bearing_before_deg: f64,
    /// What the robot was doing at the contact.
    pub robot_motion: RobotMotion,
    /// The mover's speed at the contact, m/s.
    pub mover_speed: f64,
}

/// Half the angle the sonar ring sees, degrees.
pub const RING_VIEW_DEG: f64 = 92.5;

/// What a mover's hit is counted as, in this order: unseen (outside the ring at the contact and
/// 2 s before), by a mover faster than the robot's top speed, or by what the robot was doing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum HitCategory {
    /// From outside the sonar ring at the contact and 2 s before (behind or the flank).
    Unseen,
    /// Seen, but faster than the robot can drive.
    Faster,
    /// Seen and slower, the robot standing, turning, backing or driving.
    While(RobotMotion),
}

impl MoverHit {
    /// What the hit counts as.
    pub fn category(&self) -> HitCategory {
        let seen = |b: f64| b.abs() <= RING_VIEW_DEG;
        if !seen(self.bearing_deg) && !seen(self.bearing_before_deg) {
            HitCategory::Unseen
        } else if self.mover_speed > crate::robot::MAX_WHEEL_SPEED {
            HitCategory::Faster
        } else {
            HitCategory::While(self.robot_motion)
        }
    }
}

/// The result of an episode.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// The world's name.
    pub world: String,
    /// The robot's centre came within `reach_radius` of the target.
    pub reached: bool,
    /// Simulated time when the episode ended, s.
    pub time_s: f64,
    /// Distance driven by the robot's centre, m.
    pub path_length_m: f64,
    /// Number of distinct contacts with obstacles.
    pub collisions: usize,
    /// Every contact, with the time of the first.
    pub contacts: Vec<Contact>,
    /// Smallest distance between the robot's disc and any obstacle over the episode, m
    /// (infinite when nothing came within sonar range; JSON writes that as `null`).
    #[serde(deserialize_with = "null_as_infinity")]
    pub min_clearance_m: f64,
    /// Distance from the robot's centre to the target at the end, m.
    pub final_distance_m: f64,
    /// The robot was trapped: it ended without reaching the target and its best distance to
    /// the target had not improved by `progress_epsilon` during the last `dead_cycle_window`
    /// seconds (whether it circled or stalled).
    pub dead_cycle: bool,
    /// Longest stretch without improving the best distance to the target, s.
    pub longest_no_progress_s: f64,
    /// How the episode's last `dead_cycle_window` s went: the path driven, m…
    #[serde(default)]
    pub window_path_m: f64,
    /// …the farthest the robot got from where that stretch began, m…
    #[serde(default)]
    pub window_span_m: f64,
    /// …and how much it turned in all, rad (telling a stall, circling and rocking apart).
    #[serde(default)]
    pub window_turn_rad: f64,
    /// Smoothness: the mean absolute change of the wheel commands from one control period to
    /// the next (both wheels' mean), m/s.
    #[serde(default)]
    pub command_change_mps: f64,
    /// Smoothness: sign reversals of the wheel commands (either wheel, forwards to backwards
    /// or back, ignoring commands within 1 mm/s of zero) per minute.
    #[serde(default)]
    pub reversals_per_min: f64,
    /// In a world of several robots, each robot's outcome and the episode's counts; the fields
    /// above are then the episode's (see [`Outcome::of_fleet`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fleet: Option<Fleet>,
}

/// The robots of an episode with several.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Fleet {
    /// Each robot's outcome, in the world's order.
    pub robots: Vec<RobotOutcome>,
    /// How many reached their targets.
    pub reached: usize,
    /// How many reached their targets without any contact.
    pub reached_without_contact: usize,
    /// When the last robot reached its target, s (none unless every robot did).
    pub makespan_s: Option<f64>,
}

/// One robot's part of an episode with several.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotOutcome {
    /// The robot's name.
    pub name: String,
    /// Its contacts with static obstacles, movers and other robots.
    pub contacts_static: usize,
    /// See `contacts_static`.
    pub contacts_mover: usize,
    /// See `contacts_static`.
    pub contacts_robot: usize,
    /// Its outcome (`time_s`: when it reached its target or stopped, or the episode's end).
    pub outcome: Outcome,
}

impl RobotOutcome {
    /// Whether it reached its target without touching anything.
    pub fn success(&self) -> bool {
        self.outcome.reached && self.outcome.collisions == 0
    }
}

impl Outcome {
    /// The episode of several robots that ended at `time`: every robot reached (`reached`), the
    /// episode's time, the sum of their paths and contacts (a contact between two robots counts
    /// for both), every contact in time order, the smallest clearance, the largest final
    /// distance, any robot's dead cycle among those that did not reach, the longest stretch
    /// without progress, and the mean smoothness.
    pub fn of_fleet(world: &str, time: f64, robots: Vec<(String, Outcome)>) -> Outcome {
        let n = robots.len().max(1) as f64;
        let all = || robots.iter().map(|(_, o)| o);
        let mut contacts: Vec<Contact> = all().flat_map(|o| o.contacts.iter().cloned()).collect();
        contacts.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
        let reached = all().filter(|o| o.reached).count();
        let makespan_s = (reached == robots.len()).then(|| all().map(|o| o.time_s).fold(0.0, f64::max));
        let max = |f: fn(&Outcome) -> f64| all().map(f).fold(0.0, f64::max);
        Outcome {
            world: world.to_string(),
            reached: reached == robots.len(),
            time_s: time,
            path_length_m: all().map(|o| o.path_length_m).sum(),
            collisions: contacts.len(),
            contacts,
            min_clearance_m: all().map(|o| o.min_clearance_m).fold(f64::INFINITY, f64::min),
            final_distance_m: max(|o| o.final_distance_m),
            dead_cycle: all().any(|o| o.dead_cycle),
            longest_no_progress_s: max(|o| o.longest_no_progress_s),
            window_path_m: max(|o| o.window_path_m),
            window_span_m: max(|o| o.window_span_m),
            window_turn_rad: max(|o| o.window_turn_rad),
            command_change_mps: all().map(|o| o.command_change_mps).sum::<f64>() / n,
            reversals_per_min: all().map(|o| o.reversals_per_min).sum::<f64>() / n,
            fleet: Some(Fleet {
                reached,
                reached_without_contact: all().filter(|o| o.reached && o.collisions == 0).count(),
                makespan_s,
                robots: robots
                    .into_iter()
                    .map(|(name, outcome)| {
                        let count = |f: fn(&ContactWith) -> bool| {
                            outcome.contacts.iter().filter(|c| f(&c.with)).count()
                        };
                        RobotOutcome {
                            name,
                            contacts_static: count(|w| matches!(w, ContactWith::Obstacle(_))),
                            contacts_mover: count(|w| matches!(w, ContactWith::Mover(_))),
                            contacts_robot: count(|w| matches!(w, ContactWith::Robot(_))),
                            outcome,
                        }
                    })
                    .collect(),
            }),
        }
    }

    /// One line for people: `world: reached in 238.4 s, path 22.04 m, 0 contacts, min clearance
    /// 0.455 m` (and `, dead cycle` when trapped).
    pub fn summary(&self) -> String {
        format!(
            "{}: {} in {:.1} s, path {:.2} m, {} contacts, min clearance {:.3} m{}",
            self.world,
            if self.reached { "reached" } else { "not reached" },
            self.time_s,
            self.path_length_m,
            self.collisions,
            self.min_clearance_m,
            if self.dead_cycle { ", dead cycle" } else { "" }
        )
    }
}

/// Reads back what JSON wrote for an infinite distance (`null`).
fn null_as_infinity<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
}

/// Accumulates the metrics step by step.
#[derive(Clone, Debug)]
pub(crate) struct MetricsRecorder {
    /// A pose every [`TRACE_EVERY`] s, to describe the episode's last stretch.
    trace: std::collections::VecDeque<(f64, Point, f64)>,
    pub path_length: f64,
    pub min_clearance: f64,
    pub best_distance: f64,
    pub last_progress_time: f64,
    pub longest_no_progress: f64,
    pub contacts: Vec<Contact>,
    last_position: Point,
    last_clearance: f64,
    /// Where and when `last_clearance` was computed.
    last_clearance_at: (Point, f64),
    /// How fast any obstacle moves at most (the fastest mover), m/s.
    obstacle_speed: f64,
    /// How far the clearance query looks: a clearance beyond it reads infinity.
    clearance_range: f64,
    smoothness: Smoothness,
}

/// Commands within this of zero have no sign, m/s.
const SIGN_DEADBAND: f64 = 1e-3;

/// The wheel commands' changes and sign reversals, period by period.
#[derive(Clone, Debug, Default)]
struct Smoothness {
    last: Option<WheelCommand>,
    changes: u64,
    change_sum: f64,
    signs: [f64; 2],
    reversals: u64,
}

impl Smoothness {
    fn take(&mut self, c: WheelCommand) {
        if let Some(p) = self.last.replace(c) {
            self.changes += 1;
            self.change_sum += 0.5 * ((c.left - p.left).abs() + (c.right - p.right).abs());
        }
        for (v, last) in [c.left, c.right].into_iter().zip(&mut self.signs) {
            if v.abs() > SIGN_DEADBAND {
                let s = v.signum();
                self.reversals += (*last != 0.0 && s != *last) as u64;
                *last = s;
            }
        }
    }
}

/// Room left for the f32 rounding of computed clearances (µm) when deciding a query cannot lower
/// the minimum, m.
const CLEARANCE_MARGIN: f64 = 1e-4;

/// Improvement of the best distance to the target that counts as progress, m.
pub const PROGRESS_EPSILON: f64 = 0.05;

/// Spacing of the poses kept for the last stretch's description, s.
const TRACE_EVERY: f64 = 0.5;

impl MetricsRecorder {
    /// Starts at `start` with the clearance there; obstacles move at most `obstacle_speed` (m/s)
    /// and clearances beyond `clearance_range` (m) read infinity.
    pub fn new(
        start: Point,
        distance: f64,
        clearance: f64,
        obstacle_speed: f64,
        clearance_range: f64,
    ) -> Self {
        MetricsRecorder {
            trace: std::collections::VecDeque::new(),
            path_length: 0.0,
            min_clearance: clearance,
            best_distance: distance,
            last_progress_time: 0.0,
            longest_no_progress: 0.0,
            contacts: Vec::new(),
            last_position: start,
            last_clearance: clearance,
            last_clearance_at: (start, 0.0),
            obstacle_speed,
            clearance_range,
            smoothness: Smoothness::default(),
        }
    }

    /// Whether the clearance at `position` and `time` could be at or below the episode's minimum.
    /// Since it was last computed it can have shrunk by at most the robot's displacement plus the
    /// fastest obstacle's travel; while that bound stays above the minimum, the minimum cannot
    /// change, and the query (a tenth of a step among many obstacles) can be skipped with every
    /// metric bit for bit the same.
    pub fn clearance_may_set_minimum(&self, position: Point, time: f64) -> bool {
        let (at, then) = self.last_clearance_at;
        let shrink = at.distance(position) + self.obstacle_speed * (time - then);
        self.last_clearance.min(self.clearance_range) - shrink <= self.min_clearance + CLEARANCE_MARGIN
    }

    /// The clearance of the latest step (where to look first in the next one).
    pub fn last_clearance(&self) -> f64 {
        self.last_clearance
    }

    /// One step's measures; `clearance` when it was computed (see
    /// [`MetricsRecorder::clearance_may_set_minimum`]).
    pub fn update(
        &mut self,
        time: f64,
        position: Point,
        heading: f64,
        target_distance: f64,
        clearance: Option<f64>,
    ) {
        if self.trace.back().is_none_or(|(t, _, _)| time - t >= TRACE_EVERY - 1e-9) {
            self.trace.push_back((time, position, heading));
        }
        self.path_length += self.last_position.distance(position);
        self.last_position = position;
        if let Some(clearance) = clearance {
            self.min_clearance = self.min_clearance.min(clearance);
            self.last_clearance = clearance;
            self.last_clearance_at = (position, time);
        }
        if target_distance < self.best_distance - PROGRESS_EPSILON {
            self.best_distance = target_distance;
            self.last_progress_time = time;
        }
        self.longest_no_progress = self.longest_no_progress.max(time - self.last_progress_time);
    }

    /// The robot's pose in the trace at or before `time` (position, heading), if kept.
    pub fn pose_at(&self, time: f64) -> Option<(Point, f64)> {
        self.trace.iter().rev().find(|(t, _, _)| *t <= time + 1e-9).map(|(_, p, h)| (*p, *h))
    }

    /// Takes the wheel command a control period decided.
    pub fn command(&mut self, command: WheelCommand) {
        self.smoothness.take(command);
    }

    pub fn outcome(
        &self,
        world: &str,
        reached: bool,
        time: f64,
        final_distance: f64,
        window: f64,
    ) -> Outcome {
        // The last stretch: the poses of its window, and the final one.
        let from = time - window;
        let poses: Vec<(Point, f64)> = self
            .trace
            .iter()
            .filter(|(t, _, _)| *t >= from - 1e-9)
            .map(|(_, p, h)| (*p, *h))
            .chain([(self.last_position, f64::NAN)])
            .collect();
        let window_path_m = poses.windows(2).map(|w| w[0].0.distance(w[1].0)).sum();
        let window_span_m = poses
            .first()
            .map_or(0.0, |(p0, _)| poses.iter().map(|(p, _)| p.distance(*p0)).fold(0.0, f64::max));
        let window_turn_rad = poses
            .windows(2)
            .filter(|w| w[1].1.is_finite())
            .map(|w| crate::geometry::wrap_angle(w[1].1 - w[0].1).abs())
            .sum();
        let m = &self.smoothness;
        Outcome {
            command_change_mps: if m.changes > 0 { m.change_sum / m.changes as f64 } else { 0.0 },
            reversals_per_min: if time > 0.0 { m.reversals as f64 * 60.0 / time } else { 0.0 },
            window_path_m,
            window_span_m,
            window_turn_rad,
            world: world.to_string(),
            reached,
            time_s: time,
            path_length_m: self.path_length,
            collisions: self.contacts.len(),
            contacts: self.contacts.clone(),
            min_clearance_m: self.min_clearance,
            final_distance_m: final_distance,
            dead_cycle: !reached && time - self.last_progress_time >= window,
            longest_no_progress_s: self.longest_no_progress,
            fleet: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_clearance_query_is_skipped_only_while_it_cannot_reach_the_minimum() {
        let at = |x: f64| Point::new(x, 0.0);
        // 0.5 m at the start; then 0.2 m, then back to 0.5 m at x = 1, t = 10 s.
        let mut m = MetricsRecorder::new(at(0.0), 5.0, 0.5, 0.0, 2.55);
        assert!(m.clearance_may_set_minimum(at(0.0), 0.0), "at the minimum itself");
        m.update(5.0, at(0.5), 0.0, 5.0, Some(0.2));
        m.update(10.0, at(1.0), 0.0, 5.0, Some(0.5));
        // Static world: the robot must have moved 0.3 m closer before the minimum is in reach.
        assert!(!m.clearance_may_set_minimum(at(1.2), 11.0));
        assert!(!m.clearance_may_set_minimum(at(1.0 - 0.299), 20.0));
        assert!(m.clearance_may_set_minimum(at(1.0 - 0.3), 20.0));
        // A skipped step changes nothing; the next computed one is the new reference.
        m.update(11.0, at(1.1), 0.0, 5.0, None);
        assert_eq!((m.min_clearance, m.last_clearance()), (0.2, 0.5));
        m.update(12.0, at(1.1), 0.0, 5.0, Some(0.25));
        assert!(m.clearance_may_set_minimum(at(1.1 + 0.05), 12.0));
        // Movers at 0.1 m/s: waiting long enough brings one within reach, without the robot moving.
        let mut m = MetricsRecorder::new(at(0.0), 5.0, 0.2, 0.1, 2.55);
        m.update(1.0, at(0.0), 0.0, 5.0, Some(0.5));
        assert!(!m.clearance_may_set_minimum(at(0.0), 3.9));
        assert!(m.clearance_may_set_minimum(at(0.0), 4.0));
        // Nothing in range reads infinity, which only says "beyond the range".
        let mut m = MetricsRecorder::new(at(0.0), 5.0, 0.3, 0.0, 2.55);
        m.update(1.0, at(0.0), 0.0, 5.0, Some(f64::INFINITY));
        assert!(!m.clearance_may_set_minimum(at(2.0), 1.0));
        assert!(m.clearance_may_set_minimum(at(2.3), 1.0));
    }

    #[test]
    fn a_hit_is_unseen_from_behind_faster_or_by_the_robots_motion() {
        let hit = |bearing_deg, bearing_before_deg, robot_motion, mover_speed| {
            MoverHit { bearing_deg, bearing_before_deg, robot_motion, mover_speed }.category()
        };
        assert_eq!(hit(170.0, -120.0, RobotMotion::Driving, 0.05), HitCategory::Unseen);
        assert_eq!(hit(170.0, 60.0, RobotMotion::Driving, 0.05), HitCategory::While(RobotMotion::Driving));
        assert_eq!(hit(92.0, 100.0, RobotMotion::Standing, 0.05), HitCategory::While(RobotMotion::Standing));
        assert_eq!(hit(10.0, 5.0, RobotMotion::Turning, 0.2), HitCategory::Faster);
        assert_eq!(RobotMotion::of(0.01, 0.5), RobotMotion::Turning);
        assert_eq!(RobotMotion::of(-0.05, 0.5), RobotMotion::Backing);
        assert_eq!(RobotMotion::of(0.0, 0.05), RobotMotion::Standing);
        assert_eq!(RobotMotion::of(0.1, 1.0), RobotMotion::Driving);
    }

    #[test]
    fn smoothness_counts_the_commands_changes_and_sign_reversals() {
        let mut m = Smoothness::default();
        let c = |l, r| WheelCommand { left: l, right: r };
        // Chattering between −0.1 and +0.1 on the left wheel, the right one steady; a command
        // within the deadband of zero has no sign and reverses nothing.
        for cmd in [c(0.1, 0.1), c(-0.1, 0.1), c(0.0005, 0.1), c(0.1, 0.1), c(-0.1, 0.1)] {
            m.take(cmd);
        }
        assert_eq!((m.changes, m.reversals), (4, 3));
        // Mean of 0.5·(|Δl| + |Δr|): (0.2 + 0.1005 + 0.0995 + 0.2) / 2 / 4.
        assert!((m.change_sum / m.changes as f64 - 0.075).abs() < 1e-12);
    }

    #[test]
    fn a_fleets_outcome_counts_each_robot_and_the_episode() {
        let robot = |reached: bool, time_s: f64, with: Vec<ContactWith>| Outcome {
            world: "w".into(),
            reached,
            time_s,
            path_length_m: 2.0,
            collisions: with.len(),
            contacts: with
                .into_iter()
                .map(|with| Contact {
                    time_s: 3.0,
                    with,
                    robot_position: (0.0, 0.0),
                    mover: None,
                    robot: None,
                })
                .collect(),
            min_clearance_m: time_s / 100.0,
            final_distance_m: if reached { 0.1 } else { 4.0 },
            dead_cycle: false,
            longest_no_progress_s: 1.0,
            window_path_m: 0.0,
            window_span_m: 0.0,
            window_turn_rad: 0.0,
            command_change_mps: 0.002,
            reversals_per_min: 3.0,
            fleet: None,
        };
        let o = Outcome::of_fleet(
            "w",
            90.0,
            vec![
                ("a".into(), robot(true, 40.0, vec![])),
                ("b".into(), robot(true, 60.0, vec![ContactWith::Robot(2), ContactWith::Obstacle(0)])),
                ("c".into(), robot(false, 90.0, vec![ContactWith::Robot(1)])),
            ],
        );
        let f = o.fleet.as_ref().unwrap();
        assert_eq!((f.reached, f.reached_without_contact, f.makespan_s), (2, 1, None));
        assert_eq!(
            f.robots
                .iter()
                .map(|r| (r.contacts_static, r.contacts_mover, r.contacts_robot))
                .collect::<Vec<_>>(),
            [(0, 0, 0), (1, 0, 1), (0, 0, 1)]
        );
        assert_eq!((o.reached, o.collisions, o.time_s, o.path_length_m), (false, 3, 90.0, 6.0));
        assert_eq!((o.min_clearance_m, o.final_distance_m), (0.4, 4.0));
        assert!(f.robots[0].success() && !f.robots[1].success());
        let all = Outcome::of_fleet(
            "w",
            70.0,
            vec![("a".into(), robot(true, 40.0, vec![])), ("b".into(), robot(true, 65.0, vec![]))],
        );
        assert_eq!(all.fleet.as_ref().unwrap().makespan_s, Some(65.0));
        assert!(all.reached && all.collisions == 0);
    }

    #[test]
    fn summary_reads_as_one_line() {
        let mut o = Outcome {
            world: "u_trap".into(),
            reached: false,
            time_s: 900.0,
            path_length_m: 10.844,
            collisions: 0,
            contacts: vec![],
            min_clearance_m: 0.4904,
            final_distance_m: 3.0,
            dead_cycle: true,
            longest_no_progress_s: 500.0,
            window_path_m: 0.0,
            window_span_m: 0.0,
            window_turn_rad: 0.0,
            command_change_mps: 0.0,
            reversals_per_min: 0.0,
            fleet: None,
        };
        assert_eq!(
            o.summary(),
            "u_trap: not reached in 900.0 s, path 10.84 m, 0 contacts, min clearance 0.490 m, dead cycle"
        );
        (o.reached, o.dead_cycle, o.time_s) = (true, false, 398.14);
        assert_eq!(
            o.summary(),
            "u_trap: reached in 398.1 s, path 10.84 m, 0 contacts, min clearance 0.490 m"
        );
    }
}
