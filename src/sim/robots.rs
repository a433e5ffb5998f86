//! One simulated robot of a world: its bodies and drive, what its sensors read, the command in
//! force, its noise stream and its metrics. A world of one robot has one; the step loop runs the
//! same phases for each in the world's order.

use rapier2d::prelude::*;

use super::contacts::NearPairs;
use super::drive::Drive;
use super::metrics::MetricsRecorder;
use super::noise::SensorNoise;
use crate::robot::{Sensors, WheelCommand};
use crate::telemetry::Telemetry;
use crate::world::Motion;

pub(super) struct SimRobot {
    pub name: String,
    pub chassis: RigidBodyHandle,
    pub collider: ColliderHandle,
    pub drive: Drive,
    pub target_body: RigidBodyHandle,
    pub target: Motion,
    pub near: NearPairs,
    pub command: WheelCommand,
    pub telemetry: Telemetry,
    pub sensors: Sensors,
    pub noise: SensorNoise,
    pub metrics: MetricsRecorder,
    /// A controller asked to stop after this period.
    pub stop_requested: bool,
    /// The physics step at which the sensors were last read (once per control period).
    pub sensed_at: Option<u64>,
    /// When the robot finished, whether it had reached its target, and its distance to it then.
    pub finish: Option<Finish>,
}

/// How a robot's part of the episode ended (the episode goes on while others drive).
#[derive(Clone, Copy, Debug)]
pub(super) struct Finish {
    pub time: f64,
    pub reached: bool,
    pub distance: f64,
}

/// Robot `i`'s noise seed: the episode's for the first robot (so a one-robot world draws what it
/// always has), a stream of its own for each other one.
pub(super) fn noise_seed(seed: u64, i: usize) -> u64 {
    if i == 0 {
        return seed;
    }
    let mut z = seed ^ (i as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}
