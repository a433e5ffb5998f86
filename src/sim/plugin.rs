//! The plugin interface: code that runs every control period (read sensors, command the wheels)
//! and every physics step (observe). Control, logging and recording are all plugins; a
//! controller ([`Driver`]) is one through [`DriverPlugin`], which shows it only its robot's view,
//! while loggers, recorders and metrics see the whole simulation.

use super::Simulation;
use super::metrics::Outcome;
use crate::robot::{Datasheet, Driver, RobotContext, WheelCommand};
use crate::telemetry::Telemetry;

/// What a plugin sees and may change in a control period.
pub struct ControlContext<'a> {
    /// The simulation, read-only: time, this period's sensors, ground truth, the world.
    pub sim: &'a Simulation,
    /// Which robot this call is for: in a world of several robots the plugins run once per
    /// robot still driving each period, in the world's order (always 0 in a world of one).
    pub robot: usize,
    /// The wheel command to apply until the next period; starts as the previous one. Plugins run
    /// in the order given, so a later plugin sees (and may override) an earlier one's command.
    pub command: &'a mut WheelCommand,
    /// Values for loggers; cleared at the start of each period.
    pub telemetry: &'a mut Telemetry,
    /// Set to end the episode after this period (e.g. a controller that considers itself done).
    pub stop: &'a mut bool,
}

/// Code attached to a simulation. Every method has an empty default.
pub trait Plugin {
    /// Once, before the first step.
    fn on_start(&mut self, _sim: &Simulation) {}
    /// Every control period, before the physics steps of that period.
    fn on_control(&mut self, _ctx: &mut ControlContext<'_>) {}
    /// After every physics step.
    fn on_step(&mut self, _sim: &Simulation) {}
    /// Once, when the episode ends.
    fn on_finish(&mut self, _sim: &Simulation, _outcome: &Outcome) {}
    /// Whether it wants the controllers' [`Beliefs`](crate::telemetry::Beliefs) in the
    /// telemetry (asked once, after every plugin's `on_start`): controllers publish them only
    /// then.
    fn wants_beliefs(&self) -> bool {
        false
    }
}

impl ControlContext<'_> {
    /// What the robot itself has this period: its readings, its sensors' stated errors, the
    /// time and the control period, and the command, telemetry and stop it may set.
    pub fn robot_view(&mut self) -> RobotContext<'_> {
        RobotContext {
            sensors: self.sim.sensors_of(self.robot),
            sonar_noise: &self.sim.sensor_model().sonar,
            time: self.sim.time(),
            control_period: self.sim.control_dt(),
            command: &mut *self.command,
            telemetry: &mut *self.telemetry,
            stop: &mut *self.stop,
        }
    }
}

/// A [`Driver`] on the simulated robot: the plugin that hands it its robot's view each control
/// period and nothing else. `DriverPlugin(&mut navigator)` lends one, `DriverPlugin(boxed)`
/// owns one. It drives the first robot (the only one of a one-robot world); [`FleetPlugin`]
/// drives several.
pub struct DriverPlugin<D>(pub D);

impl Simulation {
    /// What every robot's controller is told at the start: its sonars' stated errors, the
    /// control period and how many other robots share the world.
    pub fn datasheet(&self) -> Datasheet {
        Datasheet {
            sonar_noise: self.sensor_model().sonar.clone(),
            control_period: self.control_dt(),
            other_robots: self.robot_count() - 1,
        }
    }
}

impl<D: Driver> Plugin for DriverPlugin<D> {
    fn on_start(&mut self, sim: &Simulation) {
        self.0.on_start(&sim.datasheet());
    }
    fn on_control(&mut self, ctx: &mut ControlContext<'_>) {
        if ctx.robot == 0 {
            self.0.on_control(&mut ctx.robot_view());
        }
    }
}

/// One [`Driver`] per robot, in the world's order: each sees only its own robot's view (the
/// others only through its sonars). A robot beyond the list is not driven.
pub struct FleetPlugin(pub Vec<Box<dyn Driver + Send>>);

impl Plugin for FleetPlugin {
    fn on_start(&mut self, sim: &Simulation) {
        let sheet = sim.datasheet();
        for d in &mut self.0 {
            d.on_start(&sheet);
        }
    }
    fn on_control(&mut self, ctx: &mut ControlContext<'_>) {
        if let Some(d) = self.0.get_mut(ctx.robot) {
            d.on_control(&mut ctx.robot_view());
        }
    }
}

/// A closure is a plugin that acts every control period, as bevy's `Fn(&mut App)` is a plugin:
/// `|ctx: &mut ControlContext| *ctx.command = WheelCommand { left: 0.1, right: 0.1 }` drives
/// straight on.
impl<F: FnMut(&mut ControlContext<'_>)> Plugin for F {
    fn on_control(&mut self, ctx: &mut ControlContext<'_>) {
        self(ctx)
    }
}
