//! Points and vectors of the plane, and the small geometry everything shares: segment
//! projection, polyline length, angle wrapping. Pure: the fuzzy core's learning, the robot, the
//! navigators and the worlds all build on it, and it on nothing of theirs.

use std::fmt;
use std::ops::{Add, Mul, Neg, Sub};

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::ron_file::Finite;

/// A point or vector in the world frame, m. Written `(x, y)` in files; NaN and infinities are
/// rejected where they are parsed.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Point {
    /// m
    pub x: f64,
    /// m
    pub y: f64,
}

impl Point {
    /// The point (x, y).
    pub const fn new(x: f64, y: f64) -> Self {
        Point { x, y }
    }
    /// The unit vector at `angle` rad from +x.
    pub fn from_angle(angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        Point::new(c, s)
    }
    /// Distance to `o`.
    pub fn distance(self, o: Point) -> f64 {
        (self.x - o.x).hypot(self.y - o.y)
    }
    /// Length as a vector.
    pub fn norm(self) -> f64 {
        self.x.hypot(self.y)
    }
    /// The dot product.
    pub fn dot(self, o: Point) -> f64 {
        self.x * o.x + self.y * o.y
    }
    /// The z component of the cross product: positive when `o` is counter-clockwise of `self`.
    pub fn cross(self, o: Point) -> f64 {
        self.x * o.y - self.y * o.x
    }
    /// Direction from +x, rad.
    pub fn angle(self) -> f64 {
        self.y.atan2(self.x)
    }
    /// The point `t` of the way to `o` (0 here, 1 at `o`).
    pub fn lerp(self, o: Point, t: f64) -> Point {
        self + (o - self) * t
    }
    /// Rotated counter-clockwise by `angle` rad.
    pub fn rotated(self, angle: f64) -> Point {
        let (s, c) = angle.sin_cos();
        Point::new(c * self.x - s * self.y, s * self.x + c * self.y)
    }
    /// The point of the segment `a`–`b` nearest to this one, and its parameter `t` in [0, 1]
    /// (0 at `a`).
    pub fn project_on_segment(self, a: Point, b: Point) -> (Point, f64) {
        let ab = b - a;
        let len2 = ab.dot(ab);
        let t = if len2 > 0.0 { ((self - a).dot(ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
        (a + ab * t, t)
    }
    /// Distance to the segment `a`–`b`.
    pub fn distance_to_segment(self, a: Point, b: Point) -> f64 {
        self.distance(self.project_on_segment(a, b).0)
    }
}

impl Add for Point {
    type Output = Point;
    fn add(self, o: Point) -> Point {
        Point::new(self.x + o.x, self.y + o.y)
    }
}

impl Sub for Point {
    type Output = Point;
    fn sub(self, o: Point) -> Point {
        Point::new(self.x - o.x, self.y - o.y)
    }
}

impl Mul<f64> for Point {
    type Output = Point;
    fn mul(self, k: f64) -> Point {
        Point::new(self.x * k, self.y * k)
    }
}

impl Neg for Point {
    type Output = Point;
    fn neg(self) -> Point {
        Point::new(-self.x, -self.y)
    }
}

impl fmt::Display for Point {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}, {})", self.x, self.y)
    }
}

impl Serialize for Point {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        (self.x, self.y).serialize(s)
    }
}

impl<'de> Deserialize<'de> for Point {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let (x, y) = <(Finite, Finite)>::deserialize(d)?;
        Ok(Point { x: x.0, y: y.0 })
    }
}

/// Length of the polyline through `points`, m.
pub fn polyline_length(points: &[Point]) -> f64 {
    points.windows(2).map(|w| w[0].distance(w[1])).sum()
}

/// An angle for single-precision physics: unchanged within one turn either way, wrapped beyond
/// (a huge heading would round to infinity in f32 and rotate by NaN).
pub(crate) fn physics_angle(a: f64) -> f64 {
    if a.abs() <= std::f64::consts::TAU { a } else { wrap_angle(a) }
}

/// An angle wrapped into (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let w = (a + PI).rem_euclid(TAU) - PI;
    if w <= -PI { w + TAU } else { w }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_projection_and_wrapping() {
        let (a, b) = (Point::new(0.0, 0.0), Point::new(2.0, 0.0));
        assert_eq!(Point::new(1.0, 1.0).project_on_segment(a, b), (Point::new(1.0, 0.0), 0.5));
        assert_eq!(Point::new(-1.0, 1.0).project_on_segment(a, b).1, 0.0);
        assert!((Point::new(3.0, 1.0).distance_to_segment(a, b) - 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(Point::new(5.0, 5.0).project_on_segment(a, a), (a, 0.0), "a point segment");
        assert_eq!(polyline_length(&[a, b, Point::new(2.0, 3.0)]), 5.0);
        assert_eq!(wrap_angle(std::f64::consts::PI), std::f64::consts::PI);
        assert_eq!(wrap_angle(-std::f64::consts::PI), std::f64::consts::PI);
        assert!((wrap_angle(7.0) - (7.0 - std::f64::consts::TAU)).abs() < 1e-15);
        assert!(
            (Point::new(1.0, 0.0).rotated(std::f64::consts::FRAC_PI_2) - Point::new(0.0, 1.0)).norm() < 1e-15
        );
    }
}
