//! The common imports of a program that loads a world, builds a controller and runs it in the
//! simulator: `use neurofuzzy_nav::prelude::*;`.
//!
//! ```
//! use neurofuzzy_nav::prelude::*;
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let world = World::load(concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/target_line.ron").as_ref())?;
//! let mut navigator = controllers::build(&Choice::named("robust"))?;
//! let mut sim = Simulation::new(&world, SimConfig { time_limit: Some(5.0), ..SimConfig::default() })?;
//! let outcome = sim.run(&mut [&mut DriverPlugin(navigator.as_mut()) as &mut dyn Plugin]);
//! assert_eq!(outcome.collisions, 0);
//! # Ok(())
//! # }
//! ```

pub use crate::controllers::{self, Choice};
pub use crate::fuzzy::{Controller, Inputs};
pub use crate::geometry::Point;
pub use crate::nav::{Navigator, NavigatorConfig, RobustConfig, RobustNavigator};
pub use crate::robot::{Datasheet, Driver, RobotContext, Sensors, WheelCommand};
pub use crate::ron_file::RonFile;
pub use crate::sim::{ControlContext, DriverPlugin, Outcome, Plugin, SimConfig, Simulation};
pub use crate::world::World;
