//! # neurofuzzy-nav
//!
//! The neurofuzzy mobile-robot navigation controller of Zhu & Yang ("Neurofuzzy-Based Approach
//! to Mobile Robot Navigation in Unknown Environments"), with the pieces around it.
//!
//! The controller maps the three sonar groups' distances, the target's bearing and the robot's
//! speed (SI units) to the two wheels' accelerations:
//!
//! ```
//! use neurofuzzy_nav::fuzzy::{Controller, Inputs};
//! let controller = Controller::default(); // paper_tuned, all 48 rules
//! let a = controller.infer(&Inputs { d_left: 2.55, d_front: 0.3, d_right: 2.55, target_bearing: 0.0, speed: 0.0 });
//! assert!(a.right > a.left); // a wall ahead: the mandatory left turn
//! ```
//!
//! The same controller as a navigator in the simulator, on the paper's U-trap (Fig 12):
//!
//! ```
//! use std::path::Path;
//! use neurofuzzy_nav::controllers::{self, Choice};
//! use neurofuzzy_nav::ron_file::RonFile;
//! use neurofuzzy_nav::sim::{DriverPlugin, Plugin, SimConfig, Simulation};
//! use neurofuzzy_nav::world::World;
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let world = World::load(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/u_trap.ron")))?;
//! let mut navigator = controllers::build(&Choice::named("paper"))?;
//! let mut sim = Simulation::new(&world, SimConfig::default())?;
//! let outcome = sim.run(&mut [&mut DriverPlugin(navigator.as_mut()) as &mut dyn Plugin]);
//! assert!(outcome.reached && outcome.collisions == 0);
//! # Ok(())
//! # }
//! ```
//!
//! The README and `docs/` of the repository say what each part is for and what it measured;
//! `nfnav`, the crate's binary, runs worlds, benchmarks and the learning tools from the command
//! line.
//!
//! The pure core (no physics; usable on a real robot):
//! - [`geometry`]: points, angles and polylines of the plane, which everything else shares.
//! - [`fuzzy`]: the controller (membership functions, Table I, eq 15/20 parameters, inference,
//!   FLL export).
//! - [`learn`]: LMS tuning of the membership centres from a demonstration and redundant-rule
//!   suppression (Sections II-D/E).
//! - [`robot`]: the paper's robot geometry, its sonar ring, our physical parameters, its inputs
//!   and outputs as navigation algorithms see them ([`robot::Sensors`], [`robot::WheelCommand`]),
//!   and the [`robot::Driver`] seam: all a controller sees each period is a
//!   [`robot::RobotContext`], and before the first a [`robot::Datasheet`].
//!
//! Navigation, on the robot's inputs and outputs only (none of it imports the simulator; a test
//! checks the imports):
//! - [`nav`]: the controller as a per-control-period driver, the wheel-speed models, the state
//!   memory (Section II-F), dead reckoning and the echo map, the robust navigator
//!   ([`nav::robust`], an ordered list of strategies) and the telemetry channels they publish.
//! - [`baselines`]: the classical navigators (Bug2, VFH+, DWA, APF) on the same robot and sensors.
//! - [`controllers`]: every controller by name (`--controller`).
//! - [`telemetry`]: named values and modes on typed channels, from controllers to loggers.
//!
//! Simulation and its data:
//! - [`world`]: worlds as RON files (obstacles, movers, targets), validated with located errors.
//! - [`sim`]: the simulator on Rapier 2D: the robot on two wheel joints, sonar cone queries,
//!   plugins (a driver is one through [`sim::DriverPlugin`]), episode metrics, measures on
//!   recorded paths ([`sim::trajectory`]).
//! - [`training`]: the supervisor that demonstrates a path (Fig 10) and the recorder of a
//!   controller's inputs: training data, made with the simulation's ground truth.
//! - `rerun_log`: a logging plugin that records runs for the Rerun viewer, with its layouts
//!   (with the `rerun` feature, on by default).
//! - [`ron_file`]: RON files with errors that name the file, line and column.
//! - [`prelude`]: the common imports of a program that runs the simulator.
//!
//! Benchmarks:
//! - [`bench`](mod@bench): episodes in parallel, records, summaries, shards, and where their
//!   worlds come from: suite manifests ([`bench::suite`]), seeded generators
//!   ([`bench::generate`]) and BARN's imported worlds ([`bench::barn`]).
//! - [`planner`]: the shortest path of the robot's disc, the benchmarks' yardstick.
//!
//! Conventions: SI units (m, s, rad) at every API; angles counter-clockwise positive; robot frame
//! x forward, y left (ROS REP-103). The paper's units (cm, degrees with negative = left) exist only
//! inside the controller's input/output layer ([`fuzzy::Inputs`]) and in parameter files, where the
//! paper's numbers read as printed.
//!
//! Field names: SI values have no unit suffix in the API and in world files (`radius`, `speed`,
//! `time_limit`); a non-SI unit is always in the name (`heading_deg`, `distance_cm`); and values
//! written out for other programs (JSON records, CSV columns) carry their unit (`time_s`,
//! `path_length_m`).

#![deny(missing_docs)]

pub mod baselines;
pub mod bench;
pub mod controllers;
pub mod fuzzy;
pub mod geometry;
pub mod learn;
pub mod nav;
pub mod planner;
pub mod prelude;
#[cfg(feature = "rerun")]
pub mod rerun_log;
pub mod robot;
pub mod ron_file;
pub mod sim;
pub mod telemetry;
pub mod training;
pub mod world;
