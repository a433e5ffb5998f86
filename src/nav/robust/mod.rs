//! The robust navigator: the paper's controller (eq 20, Table I) still drives, with strategies
//! beyond the paper around it, each its own switchable part measured on and off on every suite
//! (README, "The robust navigator"):
//! - [`route`]: a short-term map of sonar echoes by dead reckoning ([`crate::nav::echo_map`])
//!   and the way to the target through it; the controller steers for a point on that way;
//!   `narrow`: a second plan with the echoes inflated by less, taken where going round
//!   costs much more;
//! - [`stall`]: leaving places where the robot makes no headway;
//! - [`approach`]: yielding to echoes that close in (movers);
//! - [`retreat`]: backing out of a mover's way along the trail just driven, when it keeps
//!   closing in on the standing robot;
//! - [`graze`]: backing away on an arc from a mover closing in on the still robot from the
//!   side, where the trail and the map vouch for the way;
//! - [`pursuit`]: driving along the route by pure pursuit where Table I's avoidance would
//!   turn away from it;
//! - [`guard`]: moving only where the sonars vouch for the way (no blind backing up, no
//!   driving into the strip ahead);
//! - [`dropout`]: holding a sonar's last echo over readings that missed it (real sonars'
//!   missed echoes; inert with exact sensors);
//! - the paper's state memory, off by default (the route takes its place).
//!
//! It uses only what the paper's robot has: the nine sonars, the target's distance and
//! bearing, and the wheel odometry. Each strategy is a [`Strategy`] in one ordered list
//! ([`strategies`], [`pipeline`]); which one wins is the list's order, read top to bottom.

pub mod approach;
pub mod dropout;
pub mod goal_distances;
pub mod graze;
pub mod guard;
pub mod pipeline;
pub mod pursuit;
pub mod retreat;
pub mod route;
pub mod stall;

use serde::{Deserialize, Serialize};

use self::approach::{Approach, ApproachConfig, EchoPlaces, Yield};
use self::dropout::{Dropout, DropoutConfig};
use self::graze::{Graze, GrazeConfig};
use self::guard::{Guard, GuardConfig};
pub use self::pipeline::{Period, Strategy};
use self::pursuit::{Pursuit, PursuitConfig};
use self::retreat::{Retreat, RetreatConfig, Trail};
use self::route::{Route, RouteConfig};
use self::stall::{Escape, Stall, StallConfig};
use super::channels;
use super::dead_reckoning::{OdomPose, Odometer};
use super::echo_map::{EchoMap, EchoMapConfig};
use super::memory::{MemoryConfig, StateMemory};
use super::navigator::{publish_io, raw_inputs};
use super::wheel_model::WheelSpeedModel;
use crate::fuzzy::{Controller, Inputs};
use crate::geometry::Point;
use crate::robot::sonar::{COUNT, MAX_RANGE};
use crate::robot::{Datasheet, Driver, MAX_WHEEL_SPEED, RobotContext};
use crate::telemetry::Mode;

/// The robust navigator's settings: the paper's controller and wheel model, and each strategy
/// (`None` switches it off).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RobustConfig {
    /// How accelerations become wheel speeds (the paper navigator's default).
    pub wheel_model: WheelSpeedModel,
    /// Lowest wheel-speed command, m/s.
    pub min_wheel_speed: f64,
    /// The echo map the route plans on.
    pub map: EchoMapConfig,
    /// The way through the echo map.
    pub route: Option<RouteConfig>,
    /// Driving along the route by pure pursuit (needs `route`).
    pub pursuit: Option<PursuitConfig>,
    /// Leaving stalls.
    pub stall: Option<StallConfig>,
    /// Yielding to approaching echoes.
    pub approach: Option<ApproachConfig>,
    /// Backing out of a mover's way (needs `approach`, whose sightings it answers).
    pub retreat: Option<RetreatConfig>,
    /// Backing away on an arc from a mover grazing the still robot (needs `retreat`, whose
    /// trail vouches for the way back).
    pub graze: Option<GrazeConfig>,
    /// The paper's state memory (when there is no route).
    pub memory: Option<MemoryConfig>,
    /// Moving only where the sonars vouch for the way.
    pub guard: Option<GuardConfig>,
    /// Bridging missed echoes (inert with exact sensors).
    pub dropout: Option<DropoutConfig>,
}

impl Default for RobustConfig {
    fn default() -> Self {
        RobustConfig {
            wheel_model: WheelSpeedModel::default(),
            min_wheel_speed: -MAX_WHEEL_SPEED,
            map: EchoMapConfig::default(),
            route: Some(RouteConfig::default()),
            pursuit: Some(PursuitConfig::default()),
            stall: Some(StallConfig::default()),
            approach: Some(ApproachConfig::default()),
            retreat: Some(RetreatConfig::default()),
            graze: Some(GrazeConfig::default()),
            memory: None,
            guard: Some(GuardConfig::default()),
            dropout: Some(DropoutConfig::default()),
        }
    }
}

/// Strategies that need another to do anything: (the strategy, the one it needs, why).
/// Switching off the one needed switches these off too.
pub const NEEDS: [(&str, &str, &str); 3] = [
    ("pursuit", "route", "it drives along the route's way"),
    ("retreat", "approach", "it backs away from what the approach sees closing in"),
    ("graze", "retreat", "it backs along the trail the retreat keeps"),
];

/// Settings the robust navigator cannot run with.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// Strategies that do not fit together.
    #[error(
        "the robust navigator's `{strategy}` needs `{needs}` ({why}): switch `{needs}` on or `{strategy}` off"
    )]
    Needs {
        /// The strategy switched on.
        strategy: &'static str,
        /// The strategy it needs, switched off.
        needs: &'static str,
        /// What it needs it for.
        why: &'static str,
    },
    /// A setting out of its range.
    #[error("the robust navigator's `{setting}` is {value}: it must {must}")]
    OutOfRange {
        /// The setting, as a path in the settings file.
        setting: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        must: &'static str,
    },
}

impl RobustConfig {
    /// The strategies by name, as the ablation switches them off.
    pub const STRATEGIES: [&'static str; 10] =
        ["route", "narrow", "pursuit", "stall", "approach", "retreat", "graze", "guard", "dropout", "memory"];

    fn is_on(&self, strategy: &str) -> bool {
        match strategy {
            "route" => self.route.is_some(),
            "pursuit" => self.pursuit.is_some(),
            "approach" => self.approach.is_some(),
            "retreat" => self.retreat.is_some(),
            "graze" => self.graze.is_some(),
            _ => unreachable!("NEEDS names only these"),
        }
    }

    /// Whether every strategy switched on has what it needs ([`NEEDS`]), and the settings
    /// checked for range are in theirs.
    pub fn check(&self) -> Result<(), ConfigError> {
        if let Some(&(strategy, needs, why)) =
            NEEDS.iter().find(|(s, needs, _)| self.is_on(s) && !self.is_on(needs))
        {
            return Err(ConfigError::Needs { strategy, needs, why });
        }
        // A weight of 0 or less, or not a number, would order the search's open list by nothing
        // that leads to the target.
        let mut ranges = Vec::new();
        if let Some(route) = self.route {
            let (weight, keep_for) = (route.heuristic_weight, route.goal_distances_for);
            ranges.push((
                "route.heuristic_weight",
                weight,
                crate::ron_file::Positive::check(weight).is_ok(),
                "be a finite number above 0 (1: the unweighted search)",
            ));
            ranges.push((
                "route.goal_distances_for",
                keep_for,
                crate::ron_file::Finite::check(keep_for).is_ok(),
                "be a finite number of seconds (0: not kept)",
            ));
        }
        if let Some(t) = self.graze.and_then(|g| g.heard_before) {
            ranges.push((
                "graze.heard_before",
                t,
                crate::robot::noise::check_non_negative(t).is_ok(),
                "be a finite number of seconds, at least 0",
            ));
        }
        match ranges.into_iter().find(|&(_, _, ok, _)| !ok) {
            Some((setting, value, _, must)) => Err(ConfigError::OutOfRange { setting, value, must }),
            None => Ok(()),
        }
    }

    /// These settings with one strategy switched off (or on, for `memory`), and with it every
    /// strategy that needs it ([`NEEDS`]).
    pub fn without(mut self, strategy: &str) -> Option<Self> {
        match strategy {
            "route" => self.route = None,
            "narrow" => {
                if let Some(r) = &mut self.route {
                    r.narrow_margin = None;
                }
            }
            "pursuit" => self.pursuit = None,
            "stall" => self.stall = None,
            "approach" => self.approach = None,
            "retreat" => self.retreat = None,
            "graze" => self.graze = None,
            "guard" => self.guard = None,
            "dropout" => self.dropout = None,
            "memory" => self.memory = self.memory.is_none().then(MemoryConfig::default),
            _ => return None,
        }
        for (dependent, needs, _) in NEEDS {
            if needs == strategy {
                self = self.without(dependent)?;
            }
        }
        Some(self)
    }
}

/// How the robot gives way this period (the `route/yielding` channel).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GivingWay {
    /// It does not.
    None,
    /// Stops for an echo closing in, still turning (`approach`).
    Yield,
    /// Backs straight out of a mover's way along its trail (`retreat`).
    Retreat,
    /// Backs on an arc away from a mover grazing it (`graze`).
    Graze,
}

impl Mode for GivingWay {
    const STATES: &'static [Self] =
        &[GivingWay::None, GivingWay::Yield, GivingWay::Retreat, GivingWay::Graze];
    fn name(self) -> &'static str {
        match self {
            GivingWay::None => "none",
            GivingWay::Yield => "yield",
            GivingWay::Retreat => "retreat",
            GivingWay::Graze => "graze",
        }
    }
}

/// The stall escape's phase this period (the `route/escape` channel).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Escaping {
    /// None: the controller or pursuit drives.
    None,
    /// Turning on the spot.
    Turning,
    /// Driving straight on.
    DrivingOn,
}

impl Escaping {
    fn of(escape: Escape) -> Self {
        match escape {
            Escape::None => Escaping::None,
            Escape::Turn(_) => Escaping::Turning,
            Escape::Forward(_) => Escaping::DrivingOn,
        }
    }
}

impl Mode for Escaping {
    const STATES: &'static [Self] = &[Escaping::None, Escaping::Turning, Escaping::DrivingOn];
    fn name(self) -> &'static str {
        match self {
            Escaping::None => "none",
            Escaping::Turning => "turning",
            Escaping::DrivingOn => "driving on",
        }
    }
}

/// The strategies `config` switches on, sized for the robot `spec` describes, in their order
/// of priority: the one list of the robust navigator.
pub fn strategies(config: &RobustConfig, spec: &Datasheet) -> Vec<Box<dyn Strategy>> {
    let (sonar, dt) = (&spec.sonar_noise, spec.control_period);
    let c = config;
    let alone = spec.other_robots == 0;
    // Readings the approach fits its closing rate over, for these sonars.
    let window = |a: &ApproachConfig| a.window_for(sonar.sigma_m, sonar.range_fraction, dt);
    let list: [Option<Box<dyn Strategy>>; 10] = [
        // sense
        c.dropout.map(|d| {
            let p = d.missed_echo_probability.unwrap_or(sonar.missed_echo_probability);
            Box::new(Dropout::new(d.periods(p))) as _
        }),
        // perceive
        c.route.map(|r| Box::new(Route::new(r)) as _),
        c.memory.map(|m| Box::new(StateMemory::new(m)) as _),
        c.approach
            .map(|a| Box::new(Approach::with_noise(a, window(&a), sonar.sigma_m, sonar.range_fraction)) as _),
        // propose
        c.stall.map(|s| Box::new(Stall::new(s)) as _),
        c.pursuit.map(|p| Box::new(Pursuit(p)) as _),
        // constrain
        c.guard.map(|g| Box::new(Guard(g)) as _),
        // take over; no backing up among other robots: retreat and graze back up where the robot
        // has driven, which its trail vouches free of static obstacles only, and other robots
        // drive the same ways (in the swap, corridor and warehouse suites every robot-robot
        // contact of robust came while both backed up, into each other or into a follower)
        c.retreat.filter(|_| alone).map(|r| Box::new(Retreat::new(r)) as _),
        c.graze.filter(|_| alone).map(|g| Box::new(Graze::new(g, sonar.sigma_m, sonar.range_fraction)) as _),
        // (approach's yield comes last: it is the weakest take-over)
        c.approach.map(|a| Box::new(Yield { still: window(&a) > 2 }) as _),
    ];
    list.into_iter().flatten().collect()
}

/// The robust navigator: the paper's controller, the odometer and echo map every strategy
/// reads, and the strategies in their order.
pub struct RobustNavigator {
    controller: Controller,
    config: RobustConfig,
    odometer: Odometer,
    map: EchoMap,
    /// Whether the map has been sized for the target (in the first period).
    map_sized: bool,
    trail: Trail,
    strategies: Vec<Box<dyn Strategy>>,
    strengths: Vec<f64>,
    /// Whether the sonars may miss echoes, by their datasheet.
    echoes_may_miss: bool,
    /// Beyond which incidence they may not hear flat walls, by their datasheet (degrees).
    walls_unheard_beyond_deg: Option<f64>,
    /// When the echo map was last published as a belief, s.
    map_published_at: f64,
}

/// How often the echo map is published as a belief, s.
const MAP_BELIEF_EVERY: f64 = 1.0;

/// Share of a free reading's evidence that a settled cell of the echo map, of a wall whose
/// direction it cannot tell, loses when the sonars may not hear walls (a quarter: a cell heard
/// four times outlasts sixteen readings past it).
const UNHEARD_WALL_MISS_SHARE: f32 = 0.25;

/// The echo map's half extent for a target at `target` (odometry frame: from the start): the
/// configured one, or enough to hold the target and the route's planning margin round it. A way
/// planned towards a target beyond the map's edge finds no goal, and every plan then searched
/// the whole map in vain (a 40 m field took a third of a second per period).
fn map_extent(config: &RobustConfig, target: Point) -> f64 {
    let margin = config.route.map_or(0.0, |r| r.plan_margin) + 1.0;
    config.map.half_extent.max(target.x.abs().max(target.y.abs()) + margin)
}

impl RobustNavigator {
    /// A navigator driving with `controller` (the paper's, eq 20 and all 48 rules, by default),
    /// its strategies sized for exact sensors at 0.1 s until [`Driver::on_start`] says otherwise.
    pub fn new(controller: Controller, config: RobustConfig) -> Result<Self, ConfigError> {
        config.check()?;
        Ok(RobustNavigator {
            strengths: vec![0.0; controller.rules().len()],
            controller,
            odometer: Odometer::default(),
            map: EchoMap::new(config.map),
            map_sized: false,
            trail: Trail::default(),
            strategies: strategies(&config, &Datasheet::default()),
            echoes_may_miss: false,
            walls_unheard_beyond_deg: None,
            map_published_at: f64::NEG_INFINITY,
            config,
        })
    }

    /// The settings.
    pub fn config(&self) -> &RobustConfig {
        &self.config
    }

    /// The pose by dead reckoning.
    pub fn pose(&self) -> OdomPose {
        self.odometer.pose()
    }

    /// The echo map so far.
    pub fn map(&self) -> &EchoMap {
        &self.map
    }

    /// The strategies in their order (their names: [`Strategy::name`]).
    pub fn strategies(&self) -> impl Iterator<Item = &dyn Strategy> {
        self.strategies.iter().map(|s| s.as_ref())
    }

    /// What each strategy did: route plans and plans without a way, stalls, periods yielded.
    pub fn report(&self) -> Vec<(&'static str, String)> {
        let mut out = Vec::new();
        self.strategies.iter().for_each(|s| s.report(&mut out));
        out
    }
}

impl Driver for RobustNavigator {
    fn report(&self) -> Vec<(&'static str, String)> {
        RobustNavigator::report(self)
    }

    fn on_start(&mut self, spec: &Datasheet) {
        // What the sensors' datasheet says (their stated error model), never their errors.
        self.strategies = strategies(&self.config, spec);
        let sonar = &spec.sonar_noise;
        self.echoes_may_miss = sonar.missed_echo_probability > 0.0 || sonar.specular_incidence_deg.is_some();
        self.walls_unheard_beyond_deg = sonar.specular_incidence_deg;
    }

    fn on_control(&mut self, ctx: &mut RobotContext<'_>) {
        let mut sensors = *ctx.sensors;
        for s in &mut self.strategies {
            s.sense(&mut sensors);
        }
        let (dt, now) = (ctx.control_period, ctx.time);
        let (pose, target) = self.odometer.update(&sensors, dt);
        if !self.map_sized {
            self.map_sized = true;
            let half_extent = map_extent(&self.config, target);
            if half_extent > self.config.map.half_extent {
                self.map = EchoMap::new(EchoMapConfig { half_extent, ..self.config.map });
            }
            if let Some(incidence) = self.walls_unheard_beyond_deg {
                self.map.walls_may_go_unheard(UNHEARD_WALL_MISS_SHARE, incidence);
            }
        }
        // Which echoes lie where the sonars saw free space lately, asked before this sweep
        // marks its own arcs.
        let echo_places = match self.config.approach.and_then(|a| Some((a.moved_in_within?, a))) {
            Some((within, a)) => {
                // Driving forward, turning no faster than the approach compares readings at.
                let odometry = &sensors.odometry;
                let forward = odometry.speed() >= 0.0 && odometry.turn_rate().abs() <= a.max_turn_rate;
                let since = now - within;
                let moved_in: [bool; COUNT] = std::array::from_fn(|i| {
                    let d = sensors.sonar[i];
                    d < MAX_RANGE && self.map.moved_in(pose, i, d, since, forward, *odometry)
                });
                // Only echoes that moved in can lie in space still believed free.
                let into_free = std::array::from_fn(|i| {
                    let d = sensors.sonar[i];
                    a.intrusion_periods.is_some()
                        && moved_in[i]
                        && self.map.moved_into_free(pose, i, d, since)
                });
                EchoPlaces { moved_in, into_free }
            }
            None => EchoPlaces::default(),
        };
        self.map.update(pose, &sensors.sonar, now);
        // The strip ahead, for the stall and the guard: the guard's margins, its defaults when it is off.
        let strip = self.config.guard.unwrap_or_default();
        let mut p = Period::new(sensors, pose, target, now, dt, &mut self.map, &mut self.trail, strip);
        p.echoes_may_miss = self.echoes_may_miss;
        p.echo_places = echo_places;
        for s in &mut self.strategies {
            s.perceive(&mut p);
        }
        let inputs = Inputs { target_bearing: p.bearing, ..raw_inputs(&p.sensors) };
        let accel = self.controller.infer_explained(&inputs, &mut self.strengths);
        // Who drives: the first proposer, else the paper's rules; a take-over replaces both.
        let proposed = self.strategies.iter_mut().find_map(|s| Some((s.name(), s.propose(&mut p)?)));
        let (mut doing, mut command) = proposed.unwrap_or_else(|| {
            let command = self.config.wheel_model.command(
                accel,
                *ctx.command,
                p.sensors.odometry,
                dt,
                self.config.min_wheel_speed,
            );
            ("rules", command)
        });
        for s in &mut self.strategies {
            command = s.constrain(&mut p, command);
        }
        if let Some(taken) =
            self.strategies.iter_mut().find_map(|s| Some((s.name(), s.take_over(&mut p, command)?)))
        {
            (doing, command) = taken;
        }
        *ctx.command = command;
        let (giving_way, escape) = (p.giving_way, p.escape);

        let t = &mut *ctx.telemetry;
        publish_io(t, &inputs, &accel);
        t.set(&channels::TARGET_BEARING_SENSED, sensors.target.bearing);
        t.set_mode(&channels::YIELDING, giving_way);
        t.set_mode(&channels::ESCAPE, Escaping::of(escape));
        t.set_array(&channels::RULE_STRENGTHS, &self.strengths);
        if let Some(b) = t.beliefs_mut() {
            b.pose = Some((pose.position, pose.heading));
            b.target = Some(target);
            b.doing = doing;
            // The map once a second: it changes slowly and is the largest belief.
            if now >= self.map_published_at + MAP_BELIEF_EVERY {
                self.map_published_at = now;
                b.map = Some((self.map.config().cell, self.map.obstacles().collect()));
            }
            self.strategies.iter().for_each(|s| s.beliefs(b));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::noise::SonarNoise;
    use crate::robot::sonar::MAX_RANGE;
    use crate::robot::{Odometry, Sensors, SonarGroups, TargetReading, WheelCommand};
    use crate::telemetry::Telemetry;

    #[test]
    fn a_heuristic_weight_of_0_or_below_is_refused_in_the_file_and_in_code() {
        // In a file: at its line and column.
        let path = std::path::Path::new("robust.ron");
        let e =
            crate::ron_file::from_str::<RobustConfig>("(\n  route: Some((heuristic_weight: -1.0)),\n)", path)
                .unwrap_err();
        assert_eq!((e.line, e.column), (2, 34), "{e}");
        assert!(e.message.contains("greater than 0"), "{e}");
        let ok: RobustConfig =
            crate::ron_file::from_str("(route: Some((heuristic_weight: 1.5)))", path).unwrap();
        assert_eq!(ok.route.unwrap().heuristic_weight, 1.5);
        // Built in code: by the check the navigator runs.
        for w in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let config = RobustConfig {
                route: Some(RouteConfig { heuristic_weight: w, ..RouteConfig::default() }),
                ..RobustConfig::default()
            };
            assert!(
                matches!(
                    config.check(),
                    Err(ConfigError::OutOfRange { setting: "route.heuristic_weight", .. })
                ),
                "{w}"
            );
        }
        assert_eq!(RobustConfig::default().check(), Ok(()));
    }

    #[test]
    fn a_goal_distances_time_that_is_not_a_number_is_refused_in_the_file_and_in_code() {
        let path = std::path::Path::new("robust.ron");
        let e = crate::ron_file::from_str::<RobustConfig>("(route: Some((goal_distances_for: inf)))", path)
            .unwrap_err();
        assert!(e.message.contains("finite"), "{e}");
        let ok: RobustConfig =
            crate::ron_file::from_str("(route: Some((goal_distances_for: 10.0)))", path).unwrap();
        assert_eq!(ok.route.unwrap().goal_distances_for, 10.0);
        let config = RobustConfig {
            route: Some(RouteConfig { goal_distances_for: f64::NAN, ..RouteConfig::default() }),
            ..RobustConfig::default()
        };
        assert!(matches!(
            config.check(),
            Err(ConfigError::OutOfRange { setting: "route.goal_distances_for", .. })
        ));
    }

    #[test]
    fn a_graze_heard_before_time_below_0_or_not_a_number_is_refused_in_the_file_and_in_code() {
        let path = std::path::Path::new("robust.ron");
        for bad in ["-1.0", "inf", "NaN"] {
            let text = format!("(graze: Some((heard_before: Some({bad}))))");
            let e = crate::ron_file::from_str::<RobustConfig>(&text, path).unwrap_err();
            assert!(e.message.contains("finite number ≥ 0"), "{bad}: {e}");
        }
        let ok: RobustConfig =
            crate::ron_file::from_str("(graze: Some((heard_before: Some(5.0))))", path).unwrap();
        assert_eq!(ok.graze.unwrap().heard_before, Some(5.0));
        let config = RobustConfig {
            graze: Some(GrazeConfig { heard_before: Some(-0.5), ..GrazeConfig::default() }),
            ..RobustConfig::default()
        };
        assert!(matches!(config.check(), Err(ConfigError::OutOfRange { setting: "graze.heard_before", .. })));
    }

    fn names(n: &RobustNavigator) -> Vec<&'static str> {
        n.strategies().map(|s| s.name()).collect()
    }

    #[test]
    fn the_echo_map_holds_a_far_target_and_the_planning_margin_round_it() {
        let c = RobustConfig::default();
        // The shipped worlds' targets (at most about 25 m away): the configured 30 m.
        assert_eq!(map_extent(&c, Point::new(17.0, -24.0)), 30.0);
        // A 40 m field's far corner: 38 m on each axis, plus the route's 4 m margin and a metre.
        assert_eq!(map_extent(&c, Point::new(38.0, 38.0)), 43.0);
        assert_eq!(map_extent(&RobustConfig { route: None, ..c.clone() }, Point::new(-38.0, 2.0)), 39.0);
    }

    #[test]
    fn the_list_reads_in_the_order_of_the_phases_and_priorities() {
        let n = RobustNavigator::new(Controller::default(), RobustConfig::default()).unwrap();
        assert_eq!(
            names(&n),
            ["dropout", "route", "approach", "stall", "pursuit", "guard", "retreat", "graze", "yield"]
        );
        let with_memory = RobustConfig::default().without("memory").unwrap();
        let n = RobustNavigator::new(Controller::default(), with_memory).unwrap();
        assert_eq!(names(&n)[..3], ["dropout", "route", "memory"]);
    }

    #[test]
    fn a_strategy_without_what_it_needs_is_refused_and_without_switches_off_what_needs_it() {
        let c = RobustConfig { approach: None, ..RobustConfig::default() };
        let e = RobustNavigator::new(Controller::default(), c).err().expect("refused");
        assert!(matches!(e, ConfigError::Needs { strategy: "retreat", needs: "approach", .. }), "{e}");
        assert_eq!(
            e.to_string(),
            "the robust navigator's `retreat` needs `approach` (it backs away from what the approach sees \
             closing in): switch `approach` on or `retreat` off"
        );
        let c = RobustConfig { retreat: None, ..RobustConfig::default() };
        assert!(matches!(c.check(), Err(ConfigError::Needs { strategy: "graze", .. })));
        let c = RobustConfig { route: None, ..RobustConfig::default() };
        assert!(matches!(c.check(), Err(ConfigError::Needs { strategy: "pursuit", .. })));
        // Switching off what another needs switches that off too, down the chain.
        let c = RobustConfig::default().without("approach").unwrap();
        assert!(c.approach.is_none() && c.retreat.is_none() && c.graze.is_none() && c.guard.is_some());
        let c = RobustConfig::default().without("retreat").unwrap();
        assert!(c.approach.is_some() && c.retreat.is_none() && c.graze.is_none());
        let c = RobustConfig::default().without("route").unwrap();
        assert!(c.route.is_none() && c.pursuit.is_none() && c.stall.is_some());
        for s in RobustConfig::STRATEGIES {
            RobustConfig::default()
                .without(s)
                .unwrap()
                .check()
                .unwrap_or_else(|e| panic!("without {s}: {e}"));
        }
        assert!(RobustConfig::default().without("nothing").is_none());
    }

    #[test]
    fn a_period_from_hand_made_readings_publishes_its_modes() {
        let mut n = RobustNavigator::new(Controller::default(), RobustConfig::default()).unwrap();
        n.on_start(&Datasheet::default());
        let mut sonar = [MAX_RANGE; 9];
        sonar[3..6].fill(0.3);
        let sensors = Sensors {
            sonar,
            groups: SonarGroups::from_readings(&sonar),
            target: TargetReading { distance: 3.0, bearing: 0.0 },
            odometry: Odometry::default(),
        };
        let (mut telemetry, mut stop, mut command) = (Telemetry::default(), false, WheelCommand::default());
        n.on_control(&mut RobotContext {
            sensors: &sensors,
            sonar_noise: &SonarNoise::default(),
            time: 0.0,
            control_period: 0.1,
            command: &mut command,
            telemetry: &mut telemetry,
            stop: &mut stop,
        });
        assert_eq!(telemetry.mode(&channels::ESCAPE), Some(Escaping::None));
        assert_eq!(telemetry.mode(&channels::YIELDING), Some(GivingWay::None));
        assert!(
            n.map().obstacles_near(crate::geometry::Point::new(0.4, 0.0), 0.1).next().is_some(),
            "the echo is on the map"
        );
    }
}
