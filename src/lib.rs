//! # neurofuzzy-nav
//!
//! The neurofuzzy mobile-robot navigation controller of Zhu & Yang ("Neurofuzzy-Based Approach
//! to Mobile Robot Navigation in Unknown Environments"), with the pieces around it.
//!
//! - [`fuzzy`]: the pure controller core (membership functions, Table I, eq 15/20 parameters,
//!   inference, FLL export). No physics; usable on a real robot.
//! - [`learn`]: LMS tuning of the membership centres from a demonstration and redundant-rule
//!   suppression (Sections II-D/E), pure like the core.
//! - [`world`]: worlds as RON files (obstacles, movers, targets), validated with located errors.
//! - [`sim`]: the simulator on Rapier 2D: the robot on two wheel joints, sonar cone queries,
//!   plugins, episode metrics.
//! - [`nav`]: the controller as a per-control-period plugin, the wheel-speed models and the
//!   state memory strategy (Section II-F), and the supervisor that demonstrates a path (Fig 10).
//! - [`rerun_log`]: a logging plugin that records runs for the Rerun viewer, with a dashboard.
//! - [`trajectory`]: measures on recorded paths (smoothness, Hausdorff distance).
//! - [`robot`]: the paper's robot geometry and our physical parameters.
//! - [`ron_file`]: RON files with errors that name the file, line and column.
//!
//! Conventions: SI units (m, s, rad) at every API; angles counter-clockwise positive; robot frame
//! x forward, y left (ROS REP-103). The paper's units (cm, degrees with negative = left) exist only
//! inside the controller's input/output layer ([`fuzzy::units`]) and in parameter files, where the
//! paper's numbers read as printed.

pub mod barn;
pub mod bench;
pub mod fuzzy;
pub mod generate;
pub mod learn;
pub mod nav;
pub mod planner;
pub mod rerun_log;
pub mod robot;
pub mod ron_file;
pub mod sim;
pub mod suite;
pub mod telemetry;
pub mod trajectory;
pub mod world;
