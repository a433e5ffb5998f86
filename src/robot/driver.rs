//! The robot side of the control seam: what a controller gets each control period is what the
//! robot's own computer would have, and nothing of the simulator.
//!
//! A [`Driver`] reads this period's sensor readings, the sensors' stated characteristics (their
//! ranges and cone in [`super::sonar`], the noise model's stated σ and miss rates, never which
//! readings were corrupted or which sonar will fail), the time and the control period, and sets
//! the wheel command. It cannot see the true pose, the world or any body: a controller that runs
//! here runs as well on the paper's real robot. The simulator hands a driver its robot's view
//! through `sim::Drive`; loggers, recorders and metrics, which may see ground truth, are the
//! simulator's plugins instead.
//!
//! A real robot's loop, driving the paper's navigator from hand-made readings:
//!
//! ```
//! use neurofuzzy_nav::fuzzy::Controller;
//! use neurofuzzy_nav::nav::{Navigator, NavigatorConfig};
//! use neurofuzzy_nav::robot::noise::SonarNoise;
//! use neurofuzzy_nav::robot::sonar::MAX_RANGE;
//! use neurofuzzy_nav::robot::{Driver, Odometry, RobotContext, Sensors, SonarGroups, TargetReading, WheelCommand};
//! use neurofuzzy_nav::telemetry::Telemetry;
//!
//! let mut navigator = Navigator::new(Controller::default(), NavigatorConfig::default());
//! let (mut command, mut telemetry, mut stop) = (WheelCommand::default(), Telemetry::default(), false);
//! // A wall 0.3 m ahead, the target straight on behind it, the robot standing.
//! let mut sonar = [MAX_RANGE; 9];
//! sonar[3..6].fill(0.3);
//! let sensors = Sensors {
//!     sonar,
//!     groups: SonarGroups::from_readings(&sonar),
//!     target: TargetReading { distance: 3.0, bearing: 0.0 },
//!     odometry: Odometry { left: 0.0, right: 0.0 },
//! };
//! for period in 0..10 {
//!     let mut ctx = RobotContext {
//!         sensors: &sensors,
//!         sonar_noise: &SonarNoise::default(),
//!         time: period as f64 * 0.1,
//!         control_period: 0.1,
//!         command: &mut command,
//!         telemetry: &mut telemetry,
//!         stop: &mut stop,
//!     };
//!     navigator.on_control(&mut ctx);
//! }
//! // The mandatory left turn: the right wheel is commanded faster.
//! assert!(command.right > command.left, "{command:?}");
//! ```

use super::io::{Sensors, WheelCommand};
use super::noise::SonarNoise;
use crate::telemetry::Telemetry;

/// What a controller sees and sets in one control period.
pub struct RobotContext<'a> {
    /// This period's readings: sonars, their groups, the target sensor, the odometer.
    pub sensors: &'a Sensors,
    /// The sonars' stated errors (σ, miss and short-reading rates); all zero for exact sensors.
    pub sonar_noise: &'a SonarNoise,
    /// Time since the start, s.
    pub time: f64,
    /// The control period, s.
    pub control_period: f64,
    /// The wheel command to apply until the next period; starts as the previous one.
    pub command: &'a mut WheelCommand,
    /// Values for loggers; cleared at the start of each period.
    pub telemetry: &'a mut Telemetry,
    /// Set to end the episode after this period (e.g. a controller that considers itself done).
    pub stop: &'a mut bool,
}

/// What the robot's datasheet says, known before the first period: the sonars' stated errors
/// and the control period. A driver sizes what depends on them (windows, noise margins) from it
/// in [`Driver::on_start`].
#[derive(Clone, Debug, PartialEq)]
pub struct Datasheet {
    /// The sonars' stated errors (σ, miss and short-reading rates); all zero for exact sensors.
    pub sonar_noise: SonarNoise,
    /// The control period, s.
    pub control_period: f64,
    /// How many other robots share the world: what the deployment tells each robot, as a fleet
    /// operator would. Where they are the robot learns only from its sonars (no communication).
    pub other_robots: usize,
}

impl Default for Datasheet {
    /// Exact sensors, the paper's 0.1 s control period, a robot alone.
    fn default() -> Self {
        Datasheet { sonar_noise: SonarNoise::default(), control_period: 0.1, other_robots: 0 }
    }
}

/// A controller of the robot: it commands the wheels every control period from what the robot
/// has, and says what it did (for a run's summary). Every controller `nfnav --controller` can
/// choose is one.
pub trait Driver {
    /// Once, before the first period (a driver that is never started assumes
    /// [`Datasheet::default`]: exact sensors, 0.1 s).
    fn on_start(&mut self, _spec: &Datasheet) {}
    /// Every control period.
    fn on_control(&mut self, ctx: &mut RobotContext<'_>);
    /// Lines for a run's summary (e.g. the time spent in each memory state).
    fn report(&self) -> Vec<(&'static str, String)> {
        Vec::new()
    }
}

impl<D: Driver + ?Sized> Driver for &mut D {
    fn on_start(&mut self, spec: &Datasheet) {
        (**self).on_start(spec)
    }
    fn on_control(&mut self, ctx: &mut RobotContext<'_>) {
        (**self).on_control(ctx)
    }
    fn report(&self) -> Vec<(&'static str, String)> {
        (**self).report()
    }
}

impl<D: Driver + ?Sized> Driver for Box<D> {
    fn on_start(&mut self, spec: &Datasheet) {
        (**self).on_start(spec)
    }
    fn on_control(&mut self, ctx: &mut RobotContext<'_>) {
        (**self).on_control(ctx)
    }
    fn report(&self) -> Vec<(&'static str, String)> {
        (**self).report()
    }
}
