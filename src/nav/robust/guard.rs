//! Guard: the robot moves only where its sonars vouch for the way.
//!
//! Why: the paper's rules command both wheels backwards at low speed, and no sonar looks
//! behind, so in clutter the robot backed into cylinders it had never seen; and the rules
//! react to the three group minima, not to what lies in the strip the robot's disc will sweep,
//! so near a cylinder at the front-side the robot still drove into it. The guard caps the
//! forward speed by the clearance of that strip (the robot's width plus `margin`, straight
//! ahead): full speed from `slow` m, nothing below `stop` m; and it lets the robot back up no
//! faster than `max_reverse`. The strip's clearance is taken from the echo map, where sweeps from
//! many poses have told which part of each arc holds the echo (one sweep alone closes every gap
//! narrower than a cone at that range), less what the current sweep shows free (a cone's
//! reading clears everything nearer in it); within `near` m, from the current sweep's echoes,
//! each anywhere on its arc. Turning on the spot is always allowed: a
//! disc that turns in place touches nothing new.

use serde::{Deserialize, Serialize};

use super::pipeline::{Period, Strategy};
use crate::geometry::Point;
use crate::nav::dead_reckoning::OdomPose;
use crate::nav::echo_map::EchoMap;
use crate::robot::WheelCommand;
use crate::robot::sonar::{self, CONE_DEG, COUNT, MAX_RANGE};
use crate::robot::{MAX_WHEEL_SPEED, ROBOT_RADIUS};

/// Settings of the guard.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GuardConfig {
    /// Half the strip's width beyond the robot's radius, m.
    pub margin: f64,
    /// No forward motion when the strip is clear for less than this ahead of the disc, m.
    pub stop: f64,
    /// Full speed when it is clear for this, m.
    pub slow: f64,
    /// Fastest backing up (mean wheel speed), m/s.
    pub max_reverse: f64,
    /// Within this of the disc, the current sweep decides, m.
    pub near: f64,
    /// Where the sonars may miss echoes (a flat wall met at a glancing angle is not heard, and
    /// the cone reads past it), map cells within this of the disc's front whose evidence is at
    /// least `settled` stay obstacles although the current sweep shows them free, m.
    pub settled_within: f64,
    /// See `settled_within`: evidence of a few echoes (the echo map's own `SETTLED`, two).
    pub settled: f32,
}

impl Default for GuardConfig {
    fn default() -> Self {
        GuardConfig {
            margin: 0.03,
            stop: 0.05,
            slow: 0.4,
            max_reverse: 0.0,
            near: 0.1,
            settled_within: 0.2,
            settled: crate::nav::echo_map::SETTLED,
        }
    }
}

/// How far ahead of the robot's disc the strip it would sweep driving straight on is clear of
/// the current sweep's echoes, m (up to `look`): each echo may be anywhere on its cone's arc.
pub fn corridor_clearance(sonar: &[f64; COUNT], margin: f64, look: f64) -> f64 {
    let half = (CONE_DEG / 2.0).to_radians();
    let width = ROBOT_RADIUS + margin;
    let mut clear = look;
    for (i, &d) in sonar.iter().enumerate() {
        if d >= MAX_RANGE {
            continue;
        }
        let (axis, origin) = (sonar::axis(i), sonar::mount(i));
        for k in 0..=8 {
            let p = origin + Point::from_angle(axis - half + 2.0 * half * k as f64 / 8.0) * d;
            if p.y.abs() < width && p.x > 0.0 {
                // Ahead of the disc's front edge at this lateral offset.
                let edge = (ROBOT_RADIUS * ROBOT_RADIUS - p.y.abs().min(ROBOT_RADIUS).powi(2)).sqrt();
                clear = clear.min(p.x - edge);
            }
        }
    }
    clear.max(0.0)
}

/// How far ahead the guard looks, m.
pub const LOOK_AHEAD: f64 = 1.0;

/// Whether the current sweep shows `p` (robot frame) free: inside some cone, nearer than that
/// cone's reading.
fn shown_free(sonar: &[f64; COUNT], p: Point) -> bool {
    let half = (CONE_DEG / 2.0).to_radians();
    sonar.iter().enumerate().any(|(i, &d)| {
        let axis = sonar::axis(i);
        let v = p - sonar::mount(i);
        v.norm() < d - 0.02 && crate::geometry::wrap_angle(v.angle() - axis).abs() <= half
    })
}

/// How far ahead of the robot's disc the strip is clear of the map's obstacles that the current
/// sweep does not show free, m (up to [`LOOK_AHEAD`]); `settled`: (within, evidence): cells that
/// near the disc with at least that evidence count whatever the sweep shows.
pub fn map_clearance(
    map: &EchoMap,
    pose: OdomPose,
    sonar: &[f64; COUNT],
    margin: f64,
    settled: Option<(f64, f32)>,
) -> f64 {
    let width = ROBOT_RADIUS + margin;
    let mut clear = LOOK_AHEAD;
    for q in map.obstacles_near(pose.position, LOOK_AHEAD + width + ROBOT_RADIUS) {
        // The cell's centre in the robot frame.
        let p = pose.to_local(q);
        if p.x > 0.0 && p.y.abs() < width {
            let edge = (ROBOT_RADIUS * ROBOT_RADIUS - p.y.abs().min(ROBOT_RADIUS).powi(2)).sqrt();
            let ahead = (p.x - edge).max(0.0);
            let kept = settled.is_some_and(|(within, level)| ahead <= within && map.evidence_at(q) >= level);
            if kept || !shown_free(sonar, p) {
                clear = clear.min(ahead);
            }
        }
    }
    clear
}

/// How far the strip ahead is clear, m: by the current sweep (within `near`) and by the map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clearance {
    /// The current sweep's echoes, each anywhere on its arc, up to `near`.
    pub sweep: f64,
    /// The map's obstacles the current sweep does not show free, up to [`LOOK_AHEAD`].
    pub map: f64,
}

impl Clearance {
    /// Both clearances for this period, with the guard's margin and near range; `may_miss`:
    /// whether the sonars may miss echoes (then the map's settled cells near the disc count).
    pub fn of(sonar: &[f64; COUNT], map: &EchoMap, pose: OdomPose, c: &GuardConfig, may_miss: bool) -> Self {
        let settled = may_miss.then_some((c.settled_within, c.settled));
        Clearance {
            sweep: corridor_clearance(sonar, c.margin, c.near),
            map: map_clearance(map, pose, sonar, c.margin, settled),
        }
    }

    /// What the guard goes by: the sweep where it sees something nearer than `near`, else the map.
    pub fn ahead(&self, near: f64) -> f64 {
        if self.sweep < near { self.sweep } else { self.map }
    }
}

/// The command with its forward speed capped by the clearance ahead (the map's, and within
/// `near` the sweep's own) and its backing up limited.
pub fn guard(
    command: WheelCommand,
    sonar: &[f64; COUNT],
    map: &EchoMap,
    pose: OdomPose,
    c: &GuardConfig,
) -> WheelCommand {
    cap(command, Clearance::of(sonar, map, pose, c, false).ahead(c.near), c)
}

/// The command with its forward speed capped for a strip clear for `clear` m: full speed from
/// `slow`, nothing below `stop`; backing up limited to `max_reverse`. Turning is kept.
pub fn cap(command: WheelCommand, clear: f64, c: &GuardConfig) -> WheelCommand {
    let (mean, half_diff) = (0.5 * (command.left + command.right), 0.5 * (command.right - command.left));
    let cap = MAX_WHEEL_SPEED * ((clear - c.stop) / (c.slow - c.stop)).clamp(0.0, 1.0);
    let mean = mean.min(cap).max(-c.max_reverse);
    WheelCommand { left: mean - half_diff, right: mean + half_diff }
}

/// The guard as a strategy: it caps whatever command was proposed.
pub struct Guard(pub GuardConfig);

impl Strategy for Guard {
    fn name(&self) -> &'static str {
        "guard"
    }
    fn constrain(&mut self, p: &mut Period<'_>, command: WheelCommand) -> WheelCommand {
        cap(command, p.clearance().ahead(self.0.near), &self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_strip_ahead_caps_the_speed_and_reversing_is_stopped() {
        let free = [MAX_RANGE; COUNT];
        assert_eq!(corridor_clearance(&free, 0.03, LOOK_AHEAD), LOOK_AHEAD);
        // An echo 0.3 m ahead of the front sensor: the strip is clear for 0.275 m.
        let mut ahead = free;
        ahead[4] = 0.3;
        assert!(
            (corridor_clearance(&ahead, 0.03, LOOK_AHEAD) - 0.275).abs() < 1e-9,
            "{}",
            corridor_clearance(&ahead, 0.03, LOOK_AHEAD)
        );
        // An echo at 80° on the left, 0.3 m out: beside the strip, not in it.
        let mut beside = free;
        beside[8] = 0.3;
        assert_eq!(corridor_clearance(&beside, 0.03, LOOK_AHEAD), LOOK_AHEAD);
        // Close at 40° on the left: in the strip.
        let mut front_side = free;
        front_side[6] = 0.04;
        assert!(corridor_clearance(&front_side, 0.03, LOOK_AHEAD) < 0.05);
        let c = GuardConfig::default();
        let pose = OdomPose::default();
        let mut map = EchoMap::new(crate::nav::echo_map::EchoMapConfig::default());
        let full = WheelCommand { left: 0.15, right: 0.15 };
        assert_eq!(guard(full, &free, &map, pose, &c), full);
        // The echo ahead, on the map: the same 0.275 m, to within half a cell's diagonal.
        map.update(pose, &ahead, 0.0);
        let on_map = map_clearance(&map, pose, &ahead, 0.03, None);
        let half_diagonal = map.config().cell * std::f64::consts::FRAC_1_SQRT_2;
        assert!((on_map - 0.275).abs() <= half_diagonal, "{on_map}");
        let capped = guard(full, &ahead, &map, pose, &c);
        assert!(capped.left < 0.15 && capped.left > 0.0 && capped.left == capped.right, "{capped:?}");
        let stopped = guard(WheelCommand { left: 0.1, right: 0.14 }, &front_side, &map, pose, &c);
        assert!(
            (stopped.left + 0.02).abs() < 1e-12 && (stopped.right - 0.02).abs() < 1e-12,
            "turns on the spot: {stopped:?}"
        );
        let back = guard(WheelCommand { left: -0.15, right: -0.1 }, &free, &map, pose, &c);
        assert!((back.left + back.right).abs() < 1e-12, "no backing up: {back:?}");
    }

    #[test]
    fn a_settled_wall_near_the_disc_outlasts_a_sweep_that_reads_past_it_if_echoes_may_miss() {
        let c = GuardConfig::default();
        let pose = OdomPose::default();
        let mut map = EchoMap::new(crate::nav::echo_map::EchoMapConfig::default());
        // A wall 0.15 m ahead of the front sonar, heard in three sweeps: evidence 3 on its arc.
        let mut wall = [MAX_RANGE; COUNT];
        wall[4] = 0.15;
        for k in 0..3 {
            map.update(pose, &wall, 0.1 * k as f64);
        }
        let settled = Clearance::of(&wall, &map, pose, &c, true);
        assert!(settled.map < 0.15, "{settled:?}");
        // The next sweep does not hear it (met at a glancing angle) and reads a wall beyond.
        let mut past = wall;
        past[4] = 1.5;
        let exact = Clearance::of(&past, &map, pose, &c, false);
        assert_eq!(exact.map, LOOK_AHEAD, "exact sensors: the sweep shows the way free");
        let noisy = Clearance::of(&past, &map, pose, &c, true);
        assert!((noisy.map - settled.map).abs() < 1e-12, "{noisy:?} against {settled:?}");
        // Heard once only, it is not settled: the sweep decides.
        let mut once = EchoMap::new(crate::nav::echo_map::EchoMapConfig::default());
        once.update(pose, &wall, 0.0);
        assert_eq!(Clearance::of(&past, &once, pose, &c, true).map, LOOK_AHEAD);
        // Beyond `settled_within` of the disc even a settled wall yields to the sweep.
        let mut far = EchoMap::new(crate::nav::echo_map::EchoMapConfig::default());
        wall[4] = 0.5;
        for k in 0..3 {
            far.update(pose, &wall, 0.1 * k as f64);
        }
        assert_eq!(Clearance::of(&past, &far, pose, &c, true).map, LOOK_AHEAD);
    }
}
