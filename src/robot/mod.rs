//! The paper's robot (Section III): geometry, sonar ring and the physical parameters of its drive,
//! and its inputs and outputs ([`Sensors`], [`WheelCommand`]); a controller is a [`Driver`], which sees only what the
//! robot has ([`RobotContext`]), so the navigation algorithms build without the simulator.

mod driver;
mod io;
pub mod noise;

pub use driver::{Datasheet, Driver, RobotContext};
pub use io::{Odometry, Sensors, SonarGroups, TargetReading, WheelCommand};

/// Plate diameter 0.25 m.
pub const ROBOT_RADIUS: f64 = 0.125;
/// Distance between the two driven wheels, m.
pub const WHEEL_BASE: f64 = 0.18;
/// Wheel diameter 0.07 m.
pub const WHEEL_RADIUS: f64 = 0.035;
/// Wheel width, m.
pub const WHEEL_WIDTH: f64 = 0.02;
/// Upper bound of each wheel's speed, m/s.
pub const MAX_WHEEL_SPEED: f64 = 0.15;

/// The sonar ring: nine ultrasonic sensors 20° apart over the front half.
pub mod sonar {
    /// Radius of the ring the sensors sit on, m.
    pub const RING_RADIUS: f64 = 0.1;
    /// Sensor directions from the heading, degrees counter-clockwise (index 0 is the rightmost).
    pub const ANGLES_DEG: [f64; COUNT] = [-80.0, -60.0, -40.0, -20.0, 0.0, 20.0, 40.0, 60.0, 80.0];
    /// Number of sonars.
    pub const COUNT: usize = 9;
    /// Full radiation cone, degrees.
    pub const CONE_DEG: f64 = 25.0;
    /// Shortest distance a sonar measures, m.
    pub const MIN_RANGE: f64 = 0.04;
    /// Longest distance a sonar measures; also the reading when nothing is in range, m.
    pub const MAX_RANGE: f64 = 2.55;
    /// Sensor indices of the three groups: right (−80°, −60°, −40°), front (−20°, 0°, 20°),
    /// left (40°, 60°, 80°).
    pub const RIGHT_GROUP: [usize; 3] = [0, 1, 2];
    /// The front group's sensors.
    pub const FRONT_GROUP: [usize; 3] = [3, 4, 5];
    /// The left group's sensors.
    pub const LEFT_GROUP: [usize; 3] = [6, 7, 8];

    use crate::geometry::Point;

    /// One sweep of the ring: a reading per sensor, m, in [`ANGLES_DEG`]'s order.
    pub type Readings = [f64; COUNT];

    /// Sensor `i`'s axis from the heading, rad.
    pub fn axis(i: usize) -> f64 {
        ANGLES_DEG[i].to_radians()
    }

    /// Where sensor `i` sits, robot frame, m.
    pub fn mount(i: usize) -> Point {
        Point::from_angle(axis(i)) * RING_RADIUS
    }

    /// Where sensor `i`'s echo at `range` m lies on its cone's axis, robot frame, m.
    pub fn echo(i: usize, range: f64) -> Point {
        mount(i) + Point::from_angle(axis(i)) * range
    }
}

/// Physical parameters of the simulated robot. The paper gives the geometry; mass, torque and grip
/// are ours (a small lab robot), documented defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotSpec {
    /// Total mass, kg.
    pub mass: f64,
    /// Torque limit of each wheel motor, N·m. The traction force limit is torque / wheel radius.
    pub wheel_torque: f64,
    /// Tyre–floor friction coefficient; the lateral grip force limit of each wheel is
    /// μ × its share of the weight.
    pub friction: f64,
    /// Share of the weight carried by each driven wheel (the caster carries the rest).
    pub wheel_load_share: f64,
}

impl Default for RobotSpec {
    fn default() -> Self {
        RobotSpec { mass: 1.5, wheel_torque: 0.05, friction: 0.8, wheel_load_share: 0.4 }
    }
}

impl RobotSpec {
    /// Traction force limit of one wheel, N.
    pub fn traction_force(&self) -> f64 {
        self.wheel_torque / WHEEL_RADIUS
    }
    /// Lateral grip force limit of one wheel, N.
    pub fn grip_force(&self) -> f64 {
        self.friction * self.mass * 9.81 * self.wheel_load_share
    }
}
