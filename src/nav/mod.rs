//! Navigation: the neurofuzzy controller driving the simulated robot, with the paper's state
//! memory strategy and a choice of how accelerations become wheel speeds; and the supervisor
//! that demonstrates a path for training.

pub mod channels;
pub mod dead_reckoning;
pub mod echo_map;
mod memory;
mod navigator;
pub mod robust;
mod supervisor;
mod wheel_model;

pub use memory::{MemoryConfig, MemoryDecision, MemoryState, StateMemory};
pub use navigator::{InputRecorder, Navigator, NavigatorConfig, NavigatorStep, raw_inputs, record_inputs};
pub use robust::{RobustConfig, RobustNavigator};
pub use supervisor::{DemonstrationError, Supervisor, SupervisorConfig, demonstrate};
pub use wheel_model::WheelSpeedModel;
