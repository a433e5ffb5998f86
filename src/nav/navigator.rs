//! The neurofuzzy controller as a per-control-period plugin: sonar groups, target sensor and
//! odometer in; wheel-speed commands out.

use crate::fuzzy::{Accelerations, Controller, Inputs};
use crate::robot::{Driver, MAX_WHEEL_SPEED, RobotContext, Sensors};
use crate::telemetry::Telemetry;

use super::channels;
use super::memory::{MemoryConfig, MemoryState, StateMemory};
use super::wheel_model::WheelSpeedModel;

/// How the navigator turns controller outputs into motion.
#[derive(Clone, Debug, PartialEq)]
pub struct NavigatorConfig {
    /// How accelerations become wheel speeds.
    pub wheel_model: WheelSpeedModel,
    /// The state memory strategy, or `None` to switch it off (the ablation).
    pub memory: Option<MemoryConfig>,
    /// Lowest wheel-speed command, m/s: negative lets a wheel reverse (the rule base commands NB
    /// at low speed, which turns the robot on the spot only if a wheel may go backwards).
    pub min_wheel_speed: f64,
}

impl Default for NavigatorConfig {
    fn default() -> Self {
        NavigatorConfig {
            wheel_model: WheelSpeedModel::default(),
            memory: Some(MemoryConfig::default()),
            min_wheel_speed: -MAX_WHEEL_SPEED,
        }
    }
}

/// What the navigator did in the latest control period.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct NavigatorStep {
    /// Inputs given to the controller (SI; the bearing is the assumed one in states 1/2).
    pub inputs: Inputs,
    /// What the controller answered.
    pub accel: Accelerations,
    /// The memory state.
    pub state: MemoryState,
    /// D_m, the memorised distance (NaN in state 0), m.
    pub d_m: f64,
    /// D_c, the current distance to the target, m.
    pub d_c: f64,
}

/// The controller's inputs straight from the sensors: the three sonar-group distances, the
/// target's bearing and the odometer's speed (what the navigator uses in memory state 0).
pub fn raw_inputs(s: &Sensors) -> Inputs {
    Inputs {
        d_left: s.groups.left,
        d_front: s.groups.front,
        d_right: s.groups.right,
        target_bearing: s.target.bearing,
        speed: s.odometry.speed(),
    }
}

/// The controller plugin.
pub struct Navigator {
    controller: Controller,
    config: NavigatorConfig,
    memory: Option<StateMemory>,
    strengths: Vec<f64>,
    last: NavigatorStep,
    /// Control periods spent in each memory state (0, 1, 2).
    pub state_periods: [u64; 3],
}

impl Navigator {
    /// A navigator driving with `controller`.
    pub fn new(controller: Controller, config: NavigatorConfig) -> Self {
        let n = controller.rules().len();
        Navigator {
            memory: config.memory.map(StateMemory::new),
            controller,
            config,
            strengths: vec![0.0; n],
            last: NavigatorStep::default(),
            state_periods: [0; 3],
        }
    }

    /// A navigator with the same controller and settings, in its initial state (for the next
    /// episode).
    pub fn fresh(&self) -> Navigator {
        Navigator::new(self.controller.clone(), self.config.clone())
    }

    /// The fuzzy controller.
    pub fn controller(&self) -> &Controller {
        &self.controller
    }
    /// The settings.
    pub fn config(&self) -> &NavigatorConfig {
        &self.config
    }
    /// What happened in the latest control period.
    pub fn last(&self) -> &NavigatorStep {
        &self.last
    }
    /// Firing strength of each rule in the latest period (rule-base order).
    pub fn strengths(&self) -> &[f64] {
        &self.strengths
    }
}

impl Driver for Navigator {
    fn on_control(&mut self, ctx: &mut RobotContext<'_>) {
        let s = *ctx.sensors;
        let (state, bearing, d_m) = match &mut self.memory {
            Some(m) => {
                let d = m.update(s.groups, s.target);
                (d.state, d.bearing, d.d_m)
            }
            None => (MemoryState::Normal, s.target.bearing, f64::NAN),
        };
        let inputs = Inputs { target_bearing: bearing, ..raw_inputs(&s) };
        let accel = self.controller.infer_explained(&inputs, &mut self.strengths);
        *ctx.command = self.config.wheel_model.command(
            accel,
            *ctx.command,
            s.odometry,
            ctx.control_period,
            self.config.min_wheel_speed,
        );
        self.state_periods[state.number() as usize] += 1;
        self.last = NavigatorStep { inputs, accel, state, d_m, d_c: s.target.distance };

        let t = &mut *ctx.telemetry;
        publish_io(t, &inputs, &accel);
        t.set(&channels::MEMORY_STATE, state.number() as f64);
        t.set(&channels::MEMORY_D_M, d_m);
        t.set(&channels::MEMORY_D_C, s.target.distance);
        t.set_array(&channels::RULE_STRENGTHS, &self.strengths);
    }

    fn report(&self) -> Vec<(&'static str, String)> {
        let p = self.state_periods;
        let total = (p[0] + p[1] + p[2]).max(1) as f64;
        let pct = |n: u64| 100.0 * n as f64 / total;
        vec![("memory states", format!("0: {:.0}%  1: {:.0}%  2: {:.0}%", pct(p[0]), pct(p[1]), pct(p[2])))]
    }
}

/// Publishes a controller's inputs (SI) and accelerations as telemetry, for loggers and
/// [`crate::training::InputRecorder`].
pub fn publish_io(t: &mut Telemetry, inputs: &Inputs, accel: &Accelerations) {
    let values = [inputs.d_left, inputs.d_front, inputs.d_right, inputs.target_bearing, inputs.speed];
    for (channel, v) in channels::INPUTS.into_iter().zip(values) {
        t.set(channel, v);
    }
    t.set(&channels::ACCEL_LEFT, accel.left);
    t.set(&channels::ACCEL_RIGHT, accel.right);
}
