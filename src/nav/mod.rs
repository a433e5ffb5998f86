//! Navigation: the neurofuzzy controller driving the simulated robot, with the paper's state
//! memory strategy and a choice of how accelerations become wheel speeds.

pub mod memory;
pub mod navigator;
pub mod wheel_model;

pub use memory::{MemoryConfig, MemoryDecision, MemoryState, StateMemory};
pub use navigator::{Navigator, NavigatorConfig, NavigatorStep};
pub use wheel_model::WheelSpeedModel;
