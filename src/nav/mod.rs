//! Navigation: the neurofuzzy controller driving the robot, with the paper's state memory
//! strategy and a choice of how accelerations become wheel speeds; dead reckoning, the echo map
//! and the `robust` navigator. Every navigator is a [`crate::robot::Driver`]: it sees only what
//! the robot has, and this module does not use the simulator.

pub mod channels;
pub mod dead_reckoning;
pub mod echo_map;
mod memory;
mod navigator;
pub mod robust;
mod wheel_model;

pub use memory::{MemoryConfig, MemoryDecision, MemoryState, StateMemory};
pub use navigator::{Navigator, NavigatorConfig, NavigatorStep, publish_io, raw_inputs};
pub use robust::{RobustConfig, RobustNavigator};
pub use wheel_model::WheelSpeedModel;
