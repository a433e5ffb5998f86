//! The step loop, in its phases: the plugins' start, a control period (sense, then every
//! plugin), the physics step (drive, movers, Rapier), the measures, the end of the episode.

use rapier2d::prelude::*;

use super::plugin::{ControlContext, Plugin};
use super::robots::Finish;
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
        self.measure(plugins);
        !self.end_if_over(plugins)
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
    /// In a world of several robots these are the first robot's (every robot reads its sensors).
    pub fn sense_period(&mut self) -> &super::Sensors {
        for i in 0..self.robots.len() {
            self.sense_robot(i);
        }
        &self.robots[0].sensors
    }

    /// Robot `i`'s readings of this period, read once.
    fn sense_robot(&mut self, i: usize) {
        if self.robots[i].sensed_at != Some(self.step) && self.robots[i].finish.is_none() {
            self.robots[i].sensors = self.read_sensors(i);
            self.robots[i].sensed_at = Some(self.step);
        }
    }

    /// One whole control period under `command` (the first robot's): this period's readings
    /// (read now unless [`sense_period`](Self::sense_period) already has), the plugins' control
    /// with `command` as the command so far (a later plugin may still override it, as in
    /// [`step`](Self::step)), then the physics steps up to the next period or the end of the
    /// episode. With the command a driver would have set, the episode is the one
    /// [`step`](Self::step) runs with that driver, bit for bit. Returns `false` once the episode
    /// has ended.
    pub fn advance_period(&mut self, command: WheelCommand, plugins: &mut [&mut dyn Plugin]) -> bool {
        if !self.begin(plugins) {
            return false;
        }
        self.sense_period();
        self.run_control_plugins(Some(command), plugins);
        loop {
            self.advance_physics();
            self.measure(plugins);
            if self.end_if_over(plugins) {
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
            let wanted = plugins.iter().any(|p| p.wants_beliefs());
            for r in &mut self.robots {
                r.telemetry.want_beliefs(wanted);
            }
        }
        true
    }

    /// Fresh sensor readings, then each plugin in turn with the command so far.
    fn control_period(&mut self, plugins: &mut [&mut dyn Plugin]) {
        self.sense_period();
        self.run_control_plugins(None, plugins);
    }

    /// For each robot still driving, each plugin in turn, starting from its command in force
    /// (the first robot's from `first`, when given), with this period's readings.
    fn run_control_plugins(&mut self, first: Option<WheelCommand>, plugins: &mut [&mut dyn Plugin]) {
        for robot in 0..self.robots.len() {
            if self.robots[robot].finish.is_some() {
                continue;
            }
            let mut command = match (robot, first) {
                (0, Some(c)) => c,
                _ => self.robots[robot].command,
            };
            let mut telemetry = std::mem::take(&mut self.robots[robot].telemetry);
            telemetry.clear();
            let mut stop = false;
            for p in plugins.iter_mut() {
                p.on_control(&mut ControlContext {
                    sim: self,
                    robot,
                    command: &mut command,
                    telemetry: &mut telemetry,
                    stop: &mut stop,
                });
            }
            let r = &mut self.robots[robot];
            r.command = command;
            r.metrics.command(command);
            r.telemetry = telemetry;
            r.stop_requested |= stop;
        }
    }

    /// The wheels, the movers and the targets towards the next step's time, and Rapier's step.
    fn advance_physics(&mut self) {
        let dt = self.config.physics_dt;
        for r in &mut self.robots {
            r.drive.apply(&mut self.physics, r.command, dt as Real);
        }
        let next = self.time + dt;
        for (body, m) in self.movers.iter().zip(&self.world.movers) {
            set_kinematic(&mut self.physics, *body, &m.motion, next);
        }
        for r in &self.robots {
            set_kinematic(&mut self.physics, r.target_body, &r.target, next);
        }
        self.physics.step_with_events(&(), &self.events);
        self.step += 1;
        self.time = self.step as f64 * dt;
        self.record_contacts();
    }

    /// The episode's measures after the step, for each robot still driving.
    fn measure(&mut self, plugins: &mut [&mut dyn Plugin]) {
        for i in 0..self.robots.len() {
            if self.robots[i].finish.is_some() {
                continue;
            }
            let r = self.robot_of(i);
            let distance = self.target_of(i).distance(r.position);
            let metrics = &self.robots[i].metrics;
            let clearance = metrics
                .clearance_may_set_minimum(r.position, self.time)
                .then(|| self.clearance_near(i, metrics.last_clearance()));
            self.robots[i].metrics.update(self.time, r.position, r.heading, distance, clearance);
        }
        for p in plugins.iter_mut() {
            p.on_step(self);
        }
    }

    /// Ends each robot's part that is over (its target reached, a plugin asked it to stop, or
    /// when so configured it touched something), and the episode once every robot's is or the
    /// time is up. Returns whether the episode ended.
    fn end_if_over(&mut self, plugins: &mut [&mut dyn Plugin]) -> bool {
        let time_up = self.time >= self.time_limit() - 1e-9;
        let fleet = self.robots.len() > 1;
        for i in 0..self.robots.len() {
            if self.robots[i].finish.is_some() {
                continue;
            }
            let distance = self.target_of(i).distance(self.robot_of(i).position);
            let r = &mut self.robots[i];
            let reached = distance <= self.world.reach_radius;
            let over = (reached && self.config.stop_at_target)
                || time_up
                || r.stop_requested
                || (self.config.stop_at_contact && !r.metrics.contacts.is_empty());
            if over {
                r.finish = Some(Finish { time: self.time, reached, distance });
                if fleet {
                    // It stands where it is from now on, an obstacle to the others.
                    r.command = WheelCommand::default();
                }
            }
        }
        let over = self.robots.iter().all(|r| r.finish.is_some());
        if over {
            let outcome = self.outcome_now();
            for p in plugins.iter_mut() {
                p.on_finish(self, &outcome);
            }
            self.finished = Some(outcome);
        }
        over
    }

    /// The episode's outcome: the robot's, or for several robots each one's and the episode's.
    fn outcome_now(&self) -> Outcome {
        let window = self.config.dead_cycle_window;
        let outcomes: Vec<Outcome> = self
            .robots
            .iter()
            .map(|r| {
                let f = r.finish.unwrap_or(Finish { time: self.time, reached: false, distance: f64::NAN });
                r.metrics.outcome(&self.world.name, f.reached, f.time, f.distance, window)
            })
            .collect();
        if outcomes.len() == 1 {
            return outcomes.into_iter().next().unwrap_or_else(|| unreachable!());
        }
        let names = self.robots.iter().map(|r| r.name.clone());
        Outcome::of_fleet(&self.world.name, self.time, names.zip(outcomes).collect())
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
