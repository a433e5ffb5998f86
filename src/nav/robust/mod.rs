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
//! bearing, and the wheel odometry.

pub mod approach;
pub mod dropout;
pub mod graze;
pub mod guard;
pub mod pursuit;
pub mod retreat;
pub mod route;
pub mod stall;

use serde::{Deserialize, Serialize};

use self::approach::{Approach, ApproachConfig};
use self::dropout::{Dropout, DropoutConfig};
use self::graze::{Graze, GrazeConfig};
use self::guard::GuardConfig;
use self::pursuit::PursuitConfig;
use self::retreat::{Retreat, RetreatConfig};
use self::route::{Route, RouteConfig};
use self::stall::{Escape, Stall, StallConfig};
use super::channels;
use super::dead_reckoning::DeadReckoning;
use super::echo_map::{EchoMap, EchoMapConfig};
use super::memory::{MemoryConfig, StateMemory};
use super::navigator::{publish_io, raw_inputs};
use super::wheel_model::WheelSpeedModel;
use crate::fuzzy::{Controller, Inputs};
use crate::robot::io::{Odometry, WheelCommand};
use crate::robot::{Driver, MAX_WHEEL_SPEED, RobotContext, WHEEL_BASE};

/// Wheel speed of the escape's turn on the spot, m/s.
const ESCAPE_TURN_SPEED: f64 = 0.05;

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
    /// Driving along the route by pure pursuit.
    pub pursuit: Option<PursuitConfig>,
    /// Leaving stalls.
    pub stall: Option<StallConfig>,
    /// Yielding to approaching echoes.
    pub approach: Option<ApproachConfig>,
    /// Backing out of a mover's way (needs `approach`).
    pub retreat: Option<RetreatConfig>,
    /// Backing away on an arc from a mover grazing the still robot (needs `retreat`'s trail).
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

impl RobustConfig {
    /// The strategies by name, as the ablation switches them off.
    pub const STRATEGIES: [&'static str; 10] =
        ["route", "narrow", "pursuit", "stall", "approach", "retreat", "graze", "guard", "dropout", "memory"];

    /// These settings with one strategy switched off (or on, for `memory`).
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
        Some(self)
    }
}

/// The robust navigator plugin.
pub struct RobustNavigator {
    controller: Controller,
    config: RobustConfig,
    odometry: DeadReckoning,
    map: EchoMap,
    route: Option<Route>,
    stall: Option<Stall>,
    approach: Option<Approach>,
    retreat: Option<Retreat>,
    /// Built at the first period, from the sonar's stated range noise.
    graze: Option<Graze>,
    memory: Option<StateMemory>,
    /// Built at the first period, from the sensors' stated missed-echo rate.
    dropout: Option<Dropout>,
    /// Whether the sensors' stated model has been taken in (at the first period).
    sensors_known: bool,
    strengths: Vec<f64>,
    last_odometry: Option<Odometry>,
}

impl RobustNavigator {
    /// A navigator driving with `controller` (the paper's, eq 20 and all 48 rules, by default).
    pub fn new(controller: Controller, config: RobustConfig) -> Self {
        RobustNavigator {
            strengths: vec![0.0; controller.rules().len()],
            controller,
            odometry: DeadReckoning::new(),
            map: EchoMap::new(config.map),
            route: config.route.map(Route::new),
            stall: config.stall.map(Stall::new),
            approach: None,
            retreat: config.retreat.map(Retreat::new),
            graze: None,
            memory: config.memory.map(StateMemory::new),
            dropout: None,
            sensors_known: false,
            last_odometry: None,
            config,
        }
    }

    /// The settings.
    pub fn config(&self) -> &RobustConfig {
        &self.config
    }

    /// The pose by dead reckoning.
    pub fn pose(&self) -> super::dead_reckoning::OdomPose {
        self.odometry.pose()
    }

    /// The echo map so far.
    pub fn map(&self) -> &EchoMap {
        &self.map
    }

    /// The route's planned way (odometry frame), if the route strategy is on.
    pub fn route_path(&self) -> &[crate::world::Point] {
        self.route.as_ref().map_or(&[], |r| r.path())
    }

    /// What each strategy did: route plans and plans without a way, stalls, periods yielded.
    pub fn report(&self) -> Vec<(&'static str, String)> {
        let mut out = Vec::new();
        if let Some(r) = &self.route {
            out.push((
                "route plans",
                format!("{} ({} without a way, {} narrow)", r.plans, r.failures, r.narrow),
            ));
        }
        if let Some(s) = &self.stall {
            out.push(("stalls left", s.stalls.to_string()));
        }
        if let Some(a) = &self.approach {
            out.push(("periods yielded", a.yields.to_string()));
        }
        if let Some(r) = &self.retreat {
            out.push(("retreats", r.retreats.to_string()));
        }
        if let Some(g) = &self.graze {
            out.push(("graze arcs", g.arcs.to_string()));
        }
        if let Some(d) = self.dropout.as_ref().filter(|d| d.periods() > 0) {
            out.push((
                "missed echoes bridged",
                format!("{} (held up to {} periods)", d.bridged, d.periods()),
            ));
        }
        out
    }
}

impl Driver for RobustNavigator {
    fn report(&self) -> Vec<(&'static str, String)> {
        RobustNavigator::report(self)
    }

    fn on_control(&mut self, ctx: &mut RobotContext<'_>) {
        if !self.sensors_known {
            // What the sensors' datasheet says (their stated error model), never their errors.
            let (sonar, dt) = (ctx.sonar_noise, ctx.control_period);
            self.approach = self
                .config
                .approach
                .map(|c| Approach::with_window(c, c.window_for(sonar.sigma_m, sonar.range_fraction, dt)));
            self.graze = self.config.graze.map(|c| Graze::new(c, sonar.sigma_m, sonar.range_fraction));
            self.dropout = self.config.dropout.map(|c| {
                Dropout::new(c.periods(c.missed_echo_probability.unwrap_or(sonar.missed_echo_probability)))
            });
            self.sensors_known = true;
        }
        let s = match &mut self.dropout {
            Some(d) => d.bridge(ctx.sensors),
            None => *ctx.sensors,
        };
        let (dt, now) = (ctx.control_period, ctx.time);
        // Dead reckoning over the period just ended, at the mean of its two wheel readings.
        if let Some(prev) = self.last_odometry.replace(s.odometry) {
            let mean = Odometry {
                left: 0.5 * (prev.left + s.odometry.left),
                right: 0.5 * (prev.right + s.odometry.right),
            };
            self.odometry.update(mean, dt);
        }
        let pose = self.odometry.pose();
        self.map.update(pose, &s.sonar, now);
        let target = self.odometry.target(s.target);

        let route_goal = self.route.as_mut().and_then(|r| r.subgoal(&mut self.map, pose, target, now));
        let route_bearing = route_goal.map(|goal| pose.bearing_to(goal));
        let bearing = match (route_bearing, &mut self.memory) {
            (Some(b), _) => b,
            (None, Some(m)) => m.update(s.groups, s.target).bearing,
            (None, None) => s.target.bearing,
        };
        // The strip ahead, once for the stall and the guard (with the guard's margins, its
        // defaults when it is off); measured again only if the stall marks the map. Both go by
        // the same figure, what the guard lets the robot drive: the sweep's within `near`, the
        // map's beyond (not the nearer of the two: the sweep looks only `near` out, so the
        // escape's "open" and "clear" would never be met).
        let strip = self.config.guard.unwrap_or_default();
        let mut clearance = (self.stall.is_some() || self.config.guard.is_some())
            .then(|| guard::Clearance::of(&s.sonar, &self.map, pose, &strip));
        let escape = match (&mut self.stall, clearance) {
            (Some(stall), Some(ahead)) => {
                let (escape, mark) = stall.update(pose, bearing, ahead.ahead(strip.near), now);
                if let Some(spot) = mark {
                    self.map.mark_obstacle(spot, 0.12);
                    clearance = Some(guard::Clearance::of(&s.sonar, &self.map, pose, &strip));
                }
                escape
            }
            _ => Escape::None,
        };
        let inputs = Inputs { target_bearing: bearing, ..raw_inputs(&s) };
        let accel = self.controller.infer_explained(&inputs, &mut self.strengths);
        let mut command = match (escape, route_goal, &self.config.pursuit) {
            (Escape::None, Some(goal), Some(p)) => pursuit::command(pose.to_local(goal), p),
            (Escape::None, ..) => self.config.wheel_model.command(
                accel,
                *ctx.command,
                s.odometry,
                dt,
                self.config.min_wheel_speed,
            ),
            (Escape::Turn(side), ..) => {
                WheelCommand { left: -side * ESCAPE_TURN_SPEED, right: side * ESCAPE_TURN_SPEED }
            }
            (Escape::Forward(v), ..) => WheelCommand { left: v, right: v },
        };
        if let (Some(g), Some(clear)) = (&self.config.guard, clearance) {
            command = guard::cap(command, clear.ahead(g.near), g);
        }
        let turn_rate = (s.odometry.right - s.odometry.left) / WHEEL_BASE;
        let yielding = self
            .approach
            .as_mut()
            .is_some_and(|a| a.update(&s.sonar, s.odometry.speed(), turn_rate, dt, now));
        let seen = self.approach.as_ref().is_some_and(Approach::seen);
        let retreat = self.retreat.as_mut().and_then(|r| r.update(pose, s.odometry.speed(), seen, now));
        let arc = match (&mut self.graze, &self.retreat) {
            (Some(g), Some(r)) if retreat.is_none() => {
                g.update(&s.sonar, pose, dt, now, &self.map, |p, tol| r.passes_near(p, tol))
            }
            _ => None,
        };
        if let Some(v) = retreat {
            // Straight back along the trail: the sonars do not look behind, the trail vouches.
            command = WheelCommand { left: -v, right: -v };
        } else if let Some(arc) = arc {
            command = arc;
        } else if yielding {
            // Stop, but keep turning as the controller asks.
            let mean = 0.5 * (command.left + command.right);
            (command.left, command.right) = (command.left - mean, command.right - mean);
        }
        *ctx.command = command;

        let t = &mut *ctx.telemetry;
        publish_io(t, &inputs, &accel);
        t.set(&channels::TARGET_BEARING_SENSED, s.target.bearing);
        let giving_way = match (retreat, arc) {
            (Some(_), _) => 2.0,
            (None, Some(_)) => 3.0,
            (None, None) => yielding as u8 as f64,
        };
        t.set(&channels::YIELDING, giving_way);
        let escaping = match escape {
            Escape::None => 0.0,
            Escape::Turn(_) => 1.0,
            Escape::Forward(_) => 2.0,
        };
        t.set(&channels::ESCAPE, escaping);
        t.set_array(&channels::RULE_STRENGTHS, &self.strengths);
    }
}
