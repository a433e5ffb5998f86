//! The "neuro" half of the paper (Sections II-D, II-E, III-A, III-B), pure like the fuzzy core:
//! demonstration datasets, LMS tuning of the 21 membership centres (eqs 7–13, Fig 5) and the
//! suppression of redundant rules (eq 14, Fig 6, Table III). The supervisor that records a
//! demonstration in the simulator is [`crate::training::Supervisor`].

mod dataset;
pub mod gradient;
mod lms;
pub mod prune;

pub use dataset::{Dataset, DatasetError, TrainingSample};
pub use lms::{CentreOrder, TrainConfig, TrainResult, mean_error, train};
