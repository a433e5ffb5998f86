//! The step loop, in its phases: the plugins' start, a control period (sense, then every
//! plugin), the physics step (drive, movers, Rapier), the measures, the end of the episode.

use rapier2d::prelude::*;

use super::plugin::{ControlContext, Plugin};
use super::{Outcome, Simulation, WheelCommand};
use crate::world::Motion;
use crate::world::shapes::vector;

impl Simulation {
    fn time_limit(&self) -> f64 {
        self.config.time_limit.unwrap_or(self.world.time_limit)
    }

    /// Advances one physics step (running the control plugins first when a control period
    /// begins). Returns `false` once the episode has ended.
    pub fn step(&mut self, plugins: &mut [&mut dyn Plugin]) -> bool {
        if !self.begin(plugins) {
            return false;
        }
        if self.step.is_multiple_of(self.steps_per_control) {
            self.control_period(plugins);
        }
        self.advance_physics();
        let distance = self.measure(plugins);
        !self.end_if_over(plugins, distance)
    }

    /// Runs the episode to its end and returns the outcome.
    pub fn run(&mut self, plugins: &mut [&mut dyn Plugin]) -> Outcome {
        while self.step(plugins) {}
        self.finished.clone().expect("the loop ends only when the episode has")
    }

    /// Reads the sensors of the control period that begins now and returns them, for a caller
    /// that decides the period's command itself between the readings and the physics (a
    /// Gymnasium environment, a policy outside the plugins): then
    /// [`advance_period`](Self::advance_period) applies it. The readings are those a
    /// [`DriverPlugin`](super::DriverPlugin) would get in [`step`](Self::step): the same noise
    /// draws, once per period (calling this again in the same period returns the same readings).
    pub fn sense_period(&mut self) -> &super::Sensors {
        if self.sensed_at != Some(self.step) {
            self.sensors = self.read_sensors();
            self.sensed_at = Some(self.step);
        }
        &self.sensors
    }

    /// One whole control period under `command`: this period's readings (read now unless
    /// [`sense_period`](Self::sense_period) already has), the plugins' control with `command` as
    /// the command so far (a later plugin may still override it, as in [`step`](Self::step)), then
    /// the physics steps up to the next period or the end of the episode. With the command a
    /// driver would have set, the episode is the one [`step`](Self::step) runs with that driver,
    /// bit for bit. Returns `false` once the episode has ended.
    pub fn advance_period(&mut self, command: WheelCommand, plugins: &mut [&mut dyn Plugin]) -> bool {
        if !self.begin(plugins) {
            return false;
        }
        self.sense_period();
        self.run_control_plugins(command, plugins);
        loop {
            self.advance_physics();
            let distance = self.measure(plugins);
            if self.end_if_over(plugins, distance) {
                return false;
            }
            if self.step.is_multiple_of(self.steps_per_control) {
                return true;
            }
        }
    }

    /// Starts the plugins before the first step; `false` once the episode has ended.
    fn begin(&mut self, plugins: &mut [&mut dyn Plugin]) -> bool {
        if self.finished.is_some() {
            return false;
        }
        if !self.started {
            self.started = true;
            for p in plugins.iter_mut() {
                p.on_start(self);
            }
        }
        true
    }

    /// Fresh sensor readings, then each plugin in turn with the command so far.
    fn control_period(&mut self, plugins: &mut [&mut dyn Plugin]) {
        self.sense_period();
        self.run_control_plugins(self.command, plugins);
    }

    /// Each plugin in turn, starting from `command`, with this period's readings.
    fn run_control_plugins(&mut self, mut command: WheelCommand, plugins: &mut [&mut dyn Plugin]) {
        let mut telemetry = std::mem::take(&mut self.telemetry);
        telemetry.clear();
        let mut stop = false;
        for p in plugins.iter_mut() {
            p.on_control(&mut ControlContext {
                sim: self,
                command: &mut command,
                telemetry: &mut telemetry,
                stop: &mut stop,
            });
        }
        self.command = command;
        self.metrics.command(command);
        self.telemetry = telemetry;
        self.stop_requested |= stop;
    }

    /// The wheels, the movers and the target towards the next step's time, and Rapier's step.
    fn advance_physics(&mut self) {
        let dt = self.config.physics_dt;
        self.drive.apply(&mut self.physics, self.command, dt as Real);
        let next = self.time + dt;
        for (body, m) in self.movers.iter().zip(&self.world.movers) {
            set_kinematic(&mut self.physics, *body, &m.motion, next);
        }
        set_kinematic(&mut self.physics, self.target_body, &self.world.target, next);
        self.physics.step_with_events(&(), &self.events);
        self.step += 1;
        self.time = self.step as f64 * dt;
        self.record_contacts();
    }

    /// The episode's measures after the step; returns the distance to the target.
    fn measure(&mut self, plugins: &mut [&mut dyn Plugin]) -> f64 {
        let r = self.robot();
        let distance = self.target_position().distance(r.position);
        let clearance = self
            .metrics
            .clearance_may_set_minimum(r.position, self.time)
            .then(|| self.clearance_near(self.metrics.last_clearance()));
        self.metrics.update(self.time, r.position, r.heading, distance, clearance);
        for p in plugins.iter_mut() {
            p.on_step(self);
        }
        distance
    }

    /// Ends the episode if the target is reached, the time is up, a plugin asked, or (when so
    /// configured) the robot touched something. Returns whether it ended.
    fn end_if_over(&mut self, plugins: &mut [&mut dyn Plugin], distance: f64) -> bool {
        let reached = distance <= self.world.reach_radius;
        let over = (reached && self.config.stop_at_target)
            || self.time >= self.time_limit() - 1e-9
            || self.stop_requested
            || (self.config.stop_at_contact && !self.metrics.contacts.is_empty());
        if over {
            let outcome = self.metrics.outcome(
                &self.world.name,
                reached,
                self.time,
                distance,
                self.config.dead_cycle_window,
            );
            for p in plugins.iter_mut() {
                p.on_finish(self, &outcome);
            }
            self.finished = Some(outcome);
        }
        over
    }
}

/// Moves a kinematic body to where its motion puts it at `t`. A body standing still is left
/// alone: touching any body, even with its own position, makes Rapier treat the set of active
/// bodies as changed and rebuild its solver layout for the next step.
fn set_kinematic(physics: &mut PhysicsWorld, body: RigidBodyHandle, motion: &Motion, t: f64) {
    if matches!(motion, Motion::Fixed(_)) {
        return;
    }
    if let Some(b) = physics.bodies.get_mut(body) {
        b.set_next_kinematic_translation(vector(motion.position(t)));
    }
}
