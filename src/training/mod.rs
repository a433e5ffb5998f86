//! Training data from the simulator: the supervisor that drives a world's expert path and
//! records the desired outputs (Fig 10), and the recorder of what a controller was given. Both
//! see the simulation's ground truth (the true pose, the world's path), which is why they live
//! here and not with the controllers in [`crate::nav`].

mod recorder;
mod supervisor;

pub use recorder::{InputRecorder, record_inputs};
pub use supervisor::{DemonstrationError, Supervisor, SupervisorConfig, demonstrate};
