//! Dead reckoning: the robot's pose in its own odometry frame (the start at the origin, facing
//! +x), from the wheel speeds alone, as a real robot of the paper would have it. Where the
//! target is in that frame follows from the target sensor's distance and bearing.

use crate::geometry::{Point, wrap_angle};
use crate::robot::{Odometry, Sensors, TargetReading};

/// A pose in the odometry frame.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct OdomPose {
    /// Position, m.
    pub position: Point,
    /// Heading, rad, counter-clockwise.
    pub heading: f64,
}

impl OdomPose {
    /// A point given in the robot frame (x forward, y left), in the odometry frame.
    pub fn to_odom(&self, local: Point) -> Point {
        self.position + local.rotated(self.heading)
    }

    /// An odometry-frame point in the robot frame (x forward, y left): the inverse of
    /// [`OdomPose::to_odom`].
    pub fn to_local(&self, p: Point) -> Point {
        (p - self.position).rotated(-self.heading)
    }

    /// The bearing of an odometry-frame point from the robot, rad, counter-clockwise from the
    /// heading.
    pub fn bearing_to(&self, p: Point) -> f64 {
        wrap_angle((p - self.position).angle() - self.heading)
    }

    /// The pose after `dt` s at forward speed `v` (m/s) and turn rate `omega` (rad/s), exactly
    /// along the arc they describe.
    pub fn along_arc(&self, v: f64, omega: f64, dt: f64) -> OdomPose {
        let turn = omega * dt;
        let (dx, dy) = if turn.abs() < 1e-9 {
            (v * dt, 0.0)
        } else {
            let r = v / omega;
            (r * turn.sin(), r * (1.0 - turn.cos()))
        };
        OdomPose {
            position: self.position + Point::new(dx, dy).rotated(self.heading),
            heading: wrap_angle(self.heading + turn),
        }
    }
}

/// Integrates the odometer's wheel speeds into a pose.
#[derive(Clone, Debug, Default)]
pub struct DeadReckoning {
    pose: OdomPose,
}

impl DeadReckoning {
    /// At the origin, facing +x.
    pub fn new() -> Self {
        DeadReckoning::default()
    }

    /// The pose so far.
    pub fn pose(&self) -> OdomPose {
        self.pose
    }

    /// Moves the pose on by `dt` s at the measured wheel speeds (exactly along the arc they
    /// describe).
    pub fn update(&mut self, odometry: Odometry, dt: f64) {
        self.pose = self.pose.along_arc(odometry.speed(), odometry.turn_rate(), dt);
    }

    /// Where the target sensor's reading puts the target in the odometry frame.
    pub fn target(&self, reading: TargetReading) -> Point {
        self.pose.to_odom(Point::from_angle(reading.bearing) * reading.distance)
    }
}

/// The pose by dead reckoning, updated every control period from the odometer (at the mean of
/// the period's two readings), and where the target is in that frame: every navigator's one
/// odometer.
#[derive(Clone, Debug, Default)]
pub struct Odometer {
    reckoning: DeadReckoning,
    last: Option<Odometry>,
}

impl Odometer {
    /// Takes the period's readings; returns the pose and the target's position.
    pub fn update(&mut self, s: &Sensors, dt: f64) -> (OdomPose, Point) {
        if let Some(prev) = self.last.replace(s.odometry) {
            let mean = Odometry {
                left: 0.5 * (prev.left + s.odometry.left),
                right: 0.5 * (prev.right + s.odometry.right),
            };
            self.reckoning.update(mean, dt);
        }
        (self.reckoning.pose(), self.reckoning.target(s.target))
    }

    /// The pose so far.
    pub fn pose(&self) -> OdomPose {
        self.reckoning.pose()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::WHEEL_BASE;

    #[test]
    fn straight_turn_and_arc() {
        let mut dr = DeadReckoning::new();
        dr.update(Odometry { left: 0.1, right: 0.1 }, 10.0);
        assert!((dr.pose().position - Point::new(1.0, 0.0)).norm() < 1e-12);
        // A quarter turn on the spot.
        let omega = 0.2 / WHEEL_BASE;
        dr.update(Odometry { left: -0.1, right: 0.1 }, std::f64::consts::FRAC_PI_2 / omega);
        assert!((dr.pose().heading - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!((dr.pose().position - Point::new(1.0, 0.0)).norm() < 1e-12);
        // Half a circle of radius 1 to the left ends 2 m to the left of where it began.
        let mut dr = DeadReckoning::new();
        let (v, w) = (0.1, 0.1);
        dr.update(
            Odometry { left: v - w * WHEEL_BASE / 2.0, right: v + w * WHEEL_BASE / 2.0 },
            std::f64::consts::PI / w,
        );
        assert!((dr.pose().position - Point::new(0.0, 2.0)).norm() < 1e-9, "{:?}", dr.pose());
        // Facing −x now, so a target 1 m to its left lies towards −y.
        let t = dr.target(TargetReading { distance: 1.0, bearing: std::f64::consts::FRAC_PI_2 });
        assert!((t - Point::new(0.0, 1.0)).norm() < 1e-9, "{t:?}");
        assert!((dr.pose().bearing_to(t) - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
    }
}
