//! What a controller published each period, recorded as a training dataset: the inputs and
//! accelerations of the paper's navigator or of the supervisor, with the true pose beside them.

use crate::fuzzy::{Accelerations, Inputs};
use crate::learn::{Dataset, TrainingSample};
use crate::nav::{Navigator, channels};
use crate::sim::{ControlContext, DriverPlugin, Outcome, Plugin, SimConfig, SimError, Simulation};
use crate::telemetry::Channel;
use crate::world::World;

/// Records what a controller plugin published this period (`inputs/*` and `accel/*`, as the
/// [`Navigator`] and the supervisor do) as a [`Dataset`]: attach it after that plugin. With the
/// navigator, the desired outputs are the controller's own.
#[derive(Clone, Debug, Default)]
pub struct InputRecorder {
    /// The samples recorded so far.
    pub data: Dataset,
}

impl Plugin for InputRecorder {
    fn on_control(&mut self, ctx: &mut ControlContext<'_>) {
        // The first robot's (the only one of a one-robot world).
        if ctx.robot != 0 {
            return;
        }
        let t = &*ctx.telemetry;
        let get = |channel: &Channel| t.get(channel).unwrap_or(f64::NAN);
        let u = channels::INPUTS.map(get);
        if u.iter().any(|v| v.is_nan()) {
            return;
        }
        let inputs = Inputs { d_left: u[0], d_front: u[1], d_right: u[2], target_bearing: u[3], speed: u[4] };
        let robot = ctx.sim.robot();
        self.data.samples.push(TrainingSample {
            time: ctx.sim.time(),
            position: robot.position,
            heading: robot.heading,
            inputs,
            desired: Accelerations { left: get(&channels::ACCEL_LEFT), right: get(&channels::ACCEL_RIGHT) },
        });
    }
}

/// The inputs `navigator` meets driving through `world` (one episode), as a dataset for
/// [`crate::learn::prune::prune_behavioural`].
pub fn record_inputs(
    world: &World,
    navigator: &mut Navigator,
    sim: SimConfig,
) -> Result<(Dataset, Outcome), SimError> {
    let mut recorder = InputRecorder::default();
    let outcome = Simulation::new(world, sim)?
        .run(&mut [&mut DriverPlugin(navigator) as &mut dyn Plugin, &mut recorder]);
    Ok((recorder.data, outcome))
}
