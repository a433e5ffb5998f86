//! The pure neurofuzzy core of Zhu & Yang (Section II-B/C): membership functions, rule base,
//! parameters and inference. No physics here: it runs as well in a robot's firmware loop as in the
//! simulator.
//!
//! ```
//! use neurofuzzy_nav::fuzzy::{Controller, Inputs};
//! let controller = Controller::default(); // paper_tuned parameters, all 48 rules
//! // Free space, target 30° to the left, robot at 5 cm/s:
//! let a = controller.infer(&Inputs {
//!     d_left: 2.55, d_front: 2.55, d_right: 2.55,
//!     target_bearing: 30f64.to_radians(), speed: 0.05,
//! });
//! assert!(a.right > a.left, "turns left");
//! ```

mod controller;
pub mod fll;
mod membership;
mod params;
mod rules;
pub mod terms;
mod units;

pub use controller::Controller;
pub use membership::Shape;
pub use params::{Params, ParamsError};
pub use rules::{Antecedent, Consequent, MANDATORY_TURNS, PAPER_REDUNDANT, Rule, RuleBase, RuleError};
pub use terms::{Accel, Direction, Distance, Speed, TUNABLE};
pub use units::{Accelerations, Inputs, sanitize_paper};
