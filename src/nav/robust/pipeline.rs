//! The robust navigator as an ordered list of strategies.
//!
//! Every period runs the same five phases, and in each phase the strategies of
//! [`super::strategies`]' list take part in list order, so the list reads top to bottom as the navigator's
//! priorities:
//! 1. **sense**: correct the period's readings before anything reads them (`dropout`);
//! 2. **perceive**: beliefs from the readings, on the [`Period`] for later strategies (the
//!    route's subgoal and the bearing to steer for, an approaching echo seen);
//! 3. **propose**: the first strategy with a command of its own drives (the stall's escape,
//!    pursuit along the route); if none has one, the paper's controller drives through the
//!    wheel model;
//! 4. **constrain**: limits on whatever was proposed (the guard's cap);
//! 5. **take over**: the first strategy that takes over from the command replaces it
//!    (backing up, the graze arc, yielding); those after it are not asked this period.
//!
//! Adding a strategy is its file, an `impl Strategy`, and one line in the list
//! ([`super::strategies`]).

use super::GivingWay;
use super::approach::EchoPlaces;
use super::guard::{Clearance, GuardConfig};
use super::retreat::Trail;
use super::stall::Escape;
use crate::geometry::Point;
use crate::nav::dead_reckoning::OdomPose;
use crate::nav::echo_map::EchoMap;
use crate::nav::memory::StateMemory;
use crate::robot::{Sensors, WheelCommand};
use crate::telemetry::Beliefs;

/// One part of the robust navigator: what it senses, believes, proposes, constrains and takes
/// over, each with an empty default. It keeps its own state between periods.
pub trait Strategy: Send {
    /// Its name, as `--without` takes it.
    fn name(&self) -> &'static str;
    /// Corrects this period's readings before anything reads them.
    fn sense(&mut self, _sensors: &mut Sensors) {}
    /// Takes in the period: beliefs for the strategies after it.
    fn perceive(&mut self, _period: &mut Period<'_>) {}
    /// A command of its own, if it has one this period.
    fn propose(&mut self, _period: &mut Period<'_>) -> Option<WheelCommand> {
        None
    }
    /// The proposed command, limited.
    fn constrain(&mut self, _period: &mut Period<'_>, command: WheelCommand) -> WheelCommand {
        command
    }
    /// A command that replaces the constrained one, if it takes over this period.
    fn take_over(&mut self, _period: &mut Period<'_>, _command: WheelCommand) -> Option<WheelCommand> {
        None
    }
    /// Lines for a run's summary.
    fn report(&self, _out: &mut Vec<(&'static str, String)>) {}
    /// What it believes this period, for a viewer (asked only when a plugin wants beliefs).
    fn beliefs(&self, _beliefs: &mut Beliefs) {}
}

/// What the strategies of one period share: the readings, the beliefs about the robot and its
/// surroundings, and what earlier strategies decided.
pub struct Period<'a> {
    /// This period's readings, as sensed (missed echoes bridged).
    pub sensors: Sensors,
    /// The pose by dead reckoning.
    pub pose: OdomPose,
    /// The target, odometry frame.
    pub target: Point,
    /// Time since the start, s.
    pub now: f64,
    /// The control period, s.
    pub dt: f64,
    map: &'a mut EchoMap,
    /// The trail of positions just driven (kept by `retreat`).
    pub trail: &'a mut Trail,
    /// The route's point to steer for, if it has one.
    pub route_goal: Option<Point>,
    /// The bearing the controller steers for, rad: the target's unless a strategy sets another.
    pub bearing: f64,
    /// Whether an echo was seen closing in this period (by `approach`).
    pub mover_seen: bool,
    /// The robot's fastest speed over the readings that sighting rests on, m/s.
    pub mover_seen_at: f64,
    /// Whether `approach` asks the robot to stop for a closing echo this period.
    pub approaching: bool,
    /// The stall's escape this period.
    pub escape: Escape,
    /// How the robot gives way this period.
    pub giving_way: GivingWay,
    /// Per sonar, where its echo lies in the map: where the sonars saw free space lately
    /// (something moved in: [`EchoMap::moved_in`]; every one when `approach` does not ask),
    /// and where the map still believes free space (an intrusion; none unless asked).
    pub echo_places: EchoPlaces,
    /// Whether the sonars may miss an echo (missed or specular, by their datasheet): then one
    /// sweep showing a cell free does not outweigh the map's settled evidence near the robot.
    pub echoes_may_miss: bool,
    strip: GuardConfig,
    clearance: Option<Clearance>,
}

impl<'a> Period<'a> {
    /// A period with no decisions yet; `strip` sizes the strip ahead that
    /// [`Period::clearance`] measures.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        sensors: Sensors,
        pose: OdomPose,
        target: Point,
        now: f64,
        dt: f64,
        map: &'a mut EchoMap,
        trail: &'a mut Trail,
        strip: GuardConfig,
    ) -> Self {
        Period {
            bearing: sensors.target.bearing,
            sensors,
            pose,
            target,
            now,
            dt,
            map,
            trail,
            route_goal: None,
            mover_seen: false,
            mover_seen_at: 0.0,
            approaching: false,
            escape: Escape::None,
            giving_way: GivingWay::None,
            echo_places: EchoPlaces::default(),
            echoes_may_miss: false,
            strip,
            clearance: None,
        }
    }

    /// How far the strip ahead is clear (by this sweep and the map), measured once and again
    /// only after the map changed.
    pub fn clearance(&mut self) -> Clearance {
        *self.clearance.get_or_insert_with(|| {
            Clearance::of(&self.sensors.sonar, self.map, self.pose, &self.strip, self.echoes_may_miss)
        })
    }

    /// The strip's settings (the guard's, or its defaults when it is off).
    pub fn strip(&self) -> &GuardConfig {
        &self.strip
    }

    /// The echo map, updated with this period's sweep.
    pub fn map(&self) -> &EchoMap {
        self.map
    }

    /// The echo map, to change (the clearance is measured again after).
    pub fn map_mut(&mut self) -> &mut EchoMap {
        self.clearance = None;
        self.map
    }

    /// The robot's speed by its odometer, m/s.
    pub fn speed(&self) -> f64 {
        self.sensors.odometry.speed()
    }

    /// The robot's turn rate by its odometer, rad/s.
    pub fn turn_rate(&self) -> f64 {
        self.sensors.odometry.turn_rate()
    }
}

/// The paper's state memory, where the route has no way (off in the robust navigator's
/// defaults: the route takes its place).
impl Strategy for StateMemory {
    fn name(&self) -> &'static str {
        "memory"
    }
    fn perceive(&mut self, p: &mut Period<'_>) {
        if p.route_goal.is_none() {
            p.bearing = self.update(p.sensors.groups, p.sensors.target).bearing;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nav::echo_map::EchoMapConfig;
    use crate::nav::robust::approach::Yield;
    use crate::nav::robust::guard::Guard;
    use crate::nav::robust::pursuit::Pursuit;
    use crate::robot::sonar::MAX_RANGE;
    use crate::robot::{MAX_WHEEL_SPEED, Odometry, SonarGroups, TargetReading};

    fn sensors(front: f64) -> Sensors {
        let mut sonar = [MAX_RANGE; 9];
        sonar[3..6].fill(front);
        Sensors {
            sonar,
            groups: SonarGroups::from_readings(&sonar),
            target: TargetReading { distance: 3.0, bearing: 0.5 },
            odometry: Odometry::default(),
        }
    }

    /// Runs `f` on a period at the origin with `front` m ahead, the sweep on the map.
    fn with_period<T>(front: f64, f: impl FnOnce(&mut Period<'_>) -> T) -> T {
        let (mut map, mut trail) = (EchoMap::new(EchoMapConfig::default()), Trail::default());
        let s = sensors(front);
        map.update(OdomPose::default(), &s.sonar, 0.0);
        let mut p = Period::new(
            s,
            OdomPose::default(),
            Point::new(3.0, 0.0),
            0.0,
            0.1,
            &mut map,
            &mut trail,
            GuardConfig::default(),
        );
        f(&mut p)
    }

    const FULL: WheelCommand = WheelCommand { left: MAX_WHEEL_SPEED, right: MAX_WHEEL_SPEED };

    #[test]
    fn a_period_starts_with_the_targets_bearing_and_no_decision() {
        with_period(0.3, |p| {
            assert_eq!((p.bearing, p.route_goal, p.mover_seen, p.approaching), (0.5, None, false, false));
            assert_eq!((p.escape, p.giving_way), (Escape::None, GivingWay::None));
        });
    }

    #[test]
    fn the_guard_caps_only_where_the_strip_ahead_is_short() {
        let mut guard = Guard(GuardConfig::default());
        let capped = with_period(0.3, |p| guard.constrain(p, FULL));
        // The strip is clear for 0.275 m (to within a map cell): about 0.1 m/s of the 0.15.
        assert!(capped.left == capped.right && (capped.left - 0.1).abs() < 0.02, "{capped:?}");
        assert_eq!(with_period(MAX_RANGE, |p| guard.constrain(p, FULL)), FULL, "nothing ahead");
    }

    #[test]
    fn pursuit_proposes_only_along_a_route_and_yield_takes_over_only_when_asked() {
        let mut pursuit = Pursuit(Default::default());
        assert_eq!(with_period(MAX_RANGE, |p| pursuit.propose(p)), None, "no route, no proposal");
        let ahead = with_period(MAX_RANGE, |p| {
            p.route_goal = Some(Point::new(1.0, 0.0));
            pursuit.propose(p)
        });
        assert!(ahead.is_some_and(|c| c.left > 0.0 && c.left == c.right), "{ahead:?}");
        let turning = WheelCommand { left: 0.05, right: 0.15 };
        assert_eq!(with_period(MAX_RANGE, |p| Yield { still: false }.take_over(p, turning)), None);
        let (taken, mode) = with_period(MAX_RANGE, |p| {
            p.approaching = true;
            (Yield { still: false }.take_over(p, turning), p.giving_way)
        });
        let taken = taken.expect("takes over");
        assert!(
            (taken.left + 0.05).abs() < 1e-12 && (taken.right - 0.05).abs() < 1e-12,
            "stops, keeps turning: {taken:?}"
        );
        assert_eq!(mode, GivingWay::Yield);
        // With noisy sonars (whose closing rates need a second of slowly turning readings) the
        // robot stops turning too.
        let still = with_period(MAX_RANGE, |p| {
            p.approaching = true;
            Yield { still: true }.take_over(p, turning)
        });
        assert_eq!(still, Some(WheelCommand { left: 0.0, right: 0.0 }));
    }
}
