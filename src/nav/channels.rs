//! The navigator's telemetry: what it gives the controller, what the controller answers, the
//! state memory and the rules' firing strengths. Loggers plot these by group (`inputs`, `accel`,
//! `memory`); [`crate::training::InputRecorder`] reads the inputs and accelerations back as a dataset.

use crate::telemetry::Channel;

const BLUE: [u8; 3] = [40, 110, 230];
const RED: [u8; 3] = [230, 60, 40];
const GREEN: [u8; 3] = [40, 160, 60];
const PURPLE: [u8; 3] = [150, 60, 200];
const ORANGE: [u8; 3] = [230, 150, 20];
const BLACK: [u8; 3] = [20, 20, 20];

/// The controller's inputs (SI; the bearing is the assumed one in memory states 1 and 2).
pub const D_LEFT: Channel = Channel { name: "inputs/d_left", label: "d_l", unit: "m", color: BLUE };
/// The front group's distance d_f.
pub const D_FRONT: Channel = Channel { name: "inputs/d_front", label: "d_f", unit: "m", color: GREEN };
/// The right group's distance d_r.
pub const D_RIGHT: Channel = Channel { name: "inputs/d_right", label: "d_r", unit: "m", color: RED };
/// The target bearing, or the assumed one in memory states 1 and 2.
pub const TARGET_BEARING: Channel =
    Channel { name: "inputs/target_bearing", label: "bearing", unit: "rad", color: PURPLE };
/// The robot's speed r_s.
pub const SPEED: Channel = Channel { name: "inputs/speed", label: "r_s", unit: "m/s", color: ORANGE };
/// The five inputs in the controller's order.
pub const INPUTS: [&Channel; 5] = [&D_LEFT, &D_FRONT, &D_RIGHT, &TARGET_BEARING, &SPEED];

/// The controller's outputs (or, from the supervisor, the desired ones).
pub const ACCEL_LEFT: Channel = Channel { name: "accel/left", label: "a_l", unit: "m/s²", color: BLUE };
/// The right wheel's acceleration a_r.
pub const ACCEL_RIGHT: Channel = Channel { name: "accel/right", label: "a_r", unit: "m/s²", color: RED };

/// The state memory: the paper's state number (0, 1, 2), D_m and D_c.
pub const MEMORY_STATE: Channel = Channel { name: "memory/state", label: "state", unit: "", color: BLACK };
/// The memorised distance D_m (NaN in state 0).
pub const MEMORY_D_M: Channel = Channel { name: "memory/d_m", label: "D_m", unit: "m", color: BLUE };
/// The current distance to the target D_c.
pub const MEMORY_D_C: Channel = Channel { name: "memory/d_c", label: "D_c", unit: "m", color: RED };

/// The robust navigator: the target's bearing as sensed (the controller gets the route's).
pub const TARGET_BEARING_SENSED: Channel =
    Channel { name: "route/target_bearing", label: "target bearing", unit: "rad", color: RED };
/// The robust navigator's stall escape, a mode ([`crate::nav::robust::Escaping`]).
pub const ESCAPE: Channel = Channel { name: "route/escape", label: "escape", unit: "", color: PURPLE };
/// How the robust navigator gives way, a mode ([`crate::nav::robust::GivingWay`]).
pub const YIELDING: Channel = Channel { name: "route/yielding", label: "yielding", unit: "", color: ORANGE };

/// The firing strength q_k of every rule, in rule-base order (an array).
pub const RULE_STRENGTHS: Channel = Channel { name: "rules/strength", label: "q_k", unit: "", color: BLUE };
