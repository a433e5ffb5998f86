//! The one place where SI quantities become the paper's units and sign convention, and back.
//!
//! | quantity | API (SI, REP-103) | inside the controller (paper) |
//! |---|---|---|
//! | obstacle distances | m | cm |
//! | target direction | bearing, rad, counter-clockwise positive (target on the left > 0) | θ_d, degrees, negative = target on the LEFT |
//! | speed | m/s | cm/s |
//! | wheel accelerations | m/s² | cm/s² |

/// Controller inputs in SI units.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inputs {
    /// Obstacle distance of the left sonar group, m.
    pub d_left: f64,
    /// Obstacle distance of the front sonar group, m.
    pub d_front: f64,
    /// Obstacle distance of the right sonar group, m.
    pub d_right: f64,
    /// Bearing of the target relative to the heading, rad, counter-clockwise positive
    /// (positive = target on the robot's left).
    pub target_bearing: f64,
    /// Robot speed (mean of the two wheel speeds), m/s.
    pub speed: f64,
}

/// Controller outputs in SI units.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Accelerations {
    /// Left wheel acceleration, m/s².
    pub left: f64,
    /// Right wheel acceleration, m/s².
    pub right: f64,
}

const CM_PER_M: f64 = 100.0;

impl Inputs {
    /// The paper's input vector `u = (d_l, d_f, d_r, θ_d, r_s)` in cm, degrees (negative = left)
    /// and cm/s.
    pub fn to_paper(&self) -> [f64; 5] {
        [
            self.d_left * CM_PER_M,
            self.d_front * CM_PER_M,
            self.d_right * CM_PER_M,
            -self.target_bearing.to_degrees(),
            self.speed * CM_PER_M,
        ]
    }

    /// The inverse of [`Inputs::to_paper`].
    pub fn from_paper(u: [f64; 5]) -> Self {
        Inputs {
            d_left: u[0] / CM_PER_M,
            d_front: u[1] / CM_PER_M,
            d_right: u[2] / CM_PER_M,
            target_bearing: -u[3].to_radians(),
            speed: u[4] / CM_PER_M,
        }
    }
}

impl Accelerations {
    /// From the paper's `(a_l, a_r)` in cm/s².
    pub fn from_paper(a: [f64; 2]) -> Self {
        Accelerations { left: a[0] / CM_PER_M, right: a[1] / CM_PER_M }
    }

    /// To the paper's `(a_l, a_r)` in cm/s².
    pub fn to_paper(&self) -> [f64; 2] {
        [self.left * CM_PER_M, self.right * CM_PER_M]
    }
}

/// Makes any paper-unit input vector one the controller has a defined answer for:
/// - a NaN distance reads as 0 (an unknown echo is taken as an obstacle at contact, the safe side),
///   a negative one as 0; +∞ is kept (it saturates FAR);
/// - θ_d is wrapped into [−180°, 180°); a non-finite θ_d reads as 0 (target straight ahead);
/// - a NaN speed reads as 0; ±∞ is kept (it saturates SLOW or FAST).
#[inline]
pub fn sanitize_paper(u: [f64; 5]) -> [f64; 5] {
    let dist = |d: f64| if d > 0.0 { d } else { 0.0 }; // NaN and negatives fail `d > 0`
    let theta = if u[3].is_finite() {
        if (-180.0..180.0).contains(&u[3]) { u[3] } else { (u[3] + 180.0).rem_euclid(360.0) - 180.0 }
    } else {
        0.0
    };
    let speed = if u[4].is_nan() { 0.0 } else { u[4] };
    [dist(u[0]), dist(u[1]), dist(u[2]), theta, speed]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn target_on_the_left_is_negative_theta() {
        let u = Inputs {
            d_left: 1.0,
            d_front: 2.55,
            d_right: 0.2,
            target_bearing: 0.5f64.to_radians() * 90.0,
            speed: 0.1,
        }
        .to_paper();
        assert_eq!(u[0], 100.0);
        assert!((u[1] - 255.0).abs() < 1e-12);
        assert!((u[2] - 20.0).abs() < 1e-12);
        assert!((u[3] + 45.0).abs() < 1e-12, "45° to the left is θ_d = −45");
        assert!((u[4] - 10.0).abs() < 1e-12);
        let back = Inputs::from_paper(u);
        assert!((back.target_bearing - 45f64.to_radians()).abs() < 1e-15);
    }

    #[test]
    fn sanitize_is_total() {
        let s = sanitize_paper([f64::NAN, -5.0, f64::INFINITY, f64::NAN, f64::NAN]);
        assert_eq!(s, [0.0, 0.0, f64::INFINITY, 0.0, 0.0]);
        assert_eq!(sanitize_paper([1.0, 1.0, 1.0, 190.0, 3.0])[3], -170.0);
        assert_eq!(sanitize_paper([1.0, 1.0, 1.0, -190.0, 3.0])[3], 170.0);
        assert_eq!(sanitize_paper([1.0, 1.0, 1.0, 180.0, 3.0])[3], -180.0);
        assert_eq!(sanitize_paper([1.0, 1.0, 1.0, f64::INFINITY, 3.0])[3], 0.0);
        let a = Accelerations::from_paper([9.5, -9.3]);
        assert!((a.left - 0.095).abs() < 1e-15 && (a.right + 0.093).abs() < 1e-15);
    }
}
