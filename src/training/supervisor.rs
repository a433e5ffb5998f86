//! The supervisor of the training phase (Fig 10): drives the robot along a world's expert path
//! by pure pursuit and records, every control period, what the controller would have been given
//! and the accelerations that reproduce the supervisor's wheel commands (the desired `ŷ`).

use crate::fuzzy::Inputs;
use crate::geometry::{Point, wrap_angle};
use crate::learn::{Dataset, TrainingSample};
use crate::robot::WheelCommand;
use crate::robot::{MAX_WHEEL_SPEED, WHEEL_BASE};
use crate::sim::{ControlContext, Outcome, Plugin, SimConfig, SimError, Simulation};
use crate::world::World;

use crate::nav::{WheelSpeedModel, publish_io, raw_inputs};

/// How the supervisor follows the path.
#[derive(Clone, Debug, PartialEq)]
pub struct SupervisorConfig {
    /// Pure-pursuit look-ahead distance along the path, m.
    pub lookahead: f64,
    /// Speed on straight stretches, m/s.
    pub cruise_speed: f64,
    /// Largest wheel-speed difference from the mean, m/s: keeps the desired accelerations within
    /// what the controller's outputs can express (±10 cm/s² with a 1 s gain).
    pub max_differential: f64,
    /// The reading of accelerations as wheel speeds that `ŷ` is computed for: the one the trained
    /// controller will run with.
    pub wheel_model: WheelSpeedModel,
}

impl Default for SupervisorConfig {
    fn default() -> Self {
        SupervisorConfig {
            lookahead: 0.6,
            cruise_speed: 0.1,
            max_differential: 0.08,
            wheel_model: WheelSpeedModel::default(),
        }
    }
}

/// The path-following plugin; its recording is [`Supervisor::dataset`].
pub struct Supervisor {
    path: Vec<Point>,
    config: SupervisorConfig,
    /// Segment the robot was last projected onto (progress only moves forward).
    segment: usize,
    data: Dataset,
}

impl Supervisor {
    /// Follows `path` (at least two points), e.g. a world's `expert_path`.
    pub fn new(path: Vec<Point>, config: SupervisorConfig) -> Self {
        Supervisor { path, config, segment: 0, data: Dataset::default() }
    }

    /// What has been recorded so far.
    pub fn dataset(&self) -> &Dataset {
        &self.data
    }

    /// The recording.
    pub fn into_dataset(self) -> Dataset {
        self.data
    }

    /// The point `lookahead` metres along the path beyond the robot's projection on it.
    fn lookahead_point(&mut self, at: Point) -> Point {
        let n = self.path.len();
        if n < 2 {
            return self.path.first().copied().unwrap_or(at);
        }
        // Nearest point on the path from the current segment on (a few segments ahead only, so a
        // path passing near itself does not make progress jump).
        let (mut best, mut best_d, mut best_t) = (self.segment, f64::INFINITY, 0.0);
        for s in self.segment..(self.segment + 3).min(n - 1) {
            let (p, t) = at.project_on_segment(self.path[s], self.path[s + 1]);
            let d = p.distance(at);
            if d < best_d {
                (best, best_d, best_t) = (s, d, t);
            }
        }
        self.segment = best;
        // Walk `lookahead` along the path from the projection.
        let mut left = self.config.lookahead;
        let (mut s, mut t) = (best, best_t);
        loop {
            let (a, b) = (self.path[s], self.path[s + 1]);
            let len = a.distance(b);
            let remaining = (1.0 - t) * len;
            if remaining >= left || s + 2 >= n {
                let f = if len > 0.0 { (t + left / len).min(1.0) } else { 1.0 };
                return Point::new(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y));
            }
            left -= remaining;
            s += 1;
            t = 0.0;
        }
    }
}

impl Plugin for Supervisor {
    fn on_control(&mut self, ctx: &mut ControlContext<'_>) {
        // The first robot's (the only one of a one-robot world).
        if ctx.robot != 0 {
            return;
        }
        let sim = ctx.sim;
        let s = *sim.sensors();
        let robot = sim.robot();
        let goal = self.lookahead_point(robot.position);
        let (dx, dy) = (goal.x - robot.position.x, goal.y - robot.position.y);
        let distance = dx.hypot(dy).max(1e-6);
        let alpha = wrap_angle(dy.atan2(dx) - robot.heading);
        // Pure pursuit: curvature 2 sin α / L; slower when the goal is off to the side.
        let speed = self.config.cruise_speed * (0.35 + 0.65 * alpha.cos().max(0.0));
        let omega = speed * 2.0 * alpha.sin() / distance;
        let half_difference =
            (0.5 * omega * WHEEL_BASE).clamp(-self.config.max_differential, self.config.max_differential);
        let wanted = WheelCommand {
            left: (speed - half_difference).clamp(-MAX_WHEEL_SPEED, MAX_WHEEL_SPEED),
            right: (speed + half_difference).clamp(-MAX_WHEEL_SPEED, MAX_WHEEL_SPEED),
        };
        let desired =
            self.config.wheel_model.accelerations_for(wanted, *ctx.command, s.odometry, sim.control_dt());
        let inputs: Inputs = raw_inputs(&s);
        self.data.samples.push(TrainingSample {
            time: sim.time(),
            position: robot.position,
            heading: robot.heading,
            inputs,
            desired,
        });
        *ctx.command = wanted;

        publish_io(ctx.telemetry, &inputs, &desired);
    }
}

/// Why a demonstration could not be recorded.
#[derive(Debug, thiserror::Error)]
pub enum DemonstrationError {
    #[error("world `{0}` has no `expert_path` (at least two points) to demonstrate")]
    /// The world has no expert path.
    NoExpertPath(String),
    #[error(transparent)]
    /// The simulation could not be built.
    Sim(#[from] SimError),
}

/// Runs the supervisor along `world`'s expert path (until the target is reached or the time
/// limit) and returns the recording with the episode's outcome. `extra` plugins (a logger, a
/// recorder) run after the supervisor.
pub fn demonstrate(
    world: &World,
    config: SupervisorConfig,
    sim: SimConfig,
    extra: &mut [&mut dyn Plugin],
) -> Result<(Dataset, Outcome), DemonstrationError> {
    if world.expert_path.len() < 2 {
        return Err(DemonstrationError::NoExpertPath(world.name.clone()));
    }
    let mut supervisor = Supervisor::new(world.expert_path.clone(), config);
    let mut sim = Simulation::new(world, sim)?;
    let mut plugins: Vec<&mut dyn Plugin> = vec![&mut supervisor];
    plugins.extend(extra.iter_mut().map(|p| &mut **p as &mut dyn Plugin));
    let outcome = sim.run(&mut plugins);
    Ok((supervisor.into_dataset(), outcome))
}
