//! How targets and moving obstacles move: a position as a pure function of time, so runs are
//! deterministic and a kinematic body can be driven exactly.

use serde::{Deserialize, Serialize};

use super::checked::{at_least_two, finite, positive};
use crate::geometry::Point;

/// What a path does at its end.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Repeat {
    /// Back to the first point along a closing segment, and round again.
    #[default]
    Loop,
    /// Back along the same points, and forth again.
    PingPong,
    /// Stop at the last point.
    Once,
}

/// The motion of a target or a mover.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Motion {
    /// Standing still at a point.
    Fixed(Point),
    /// Along a polyline at constant speed (m/s), starting at its first point.
    Path {
        #[serde(deserialize_with = "at_least_two")]
        /// The polyline, m.
        points: Vec<Point>,
        #[serde(deserialize_with = "positive")]
        /// Speed along it, m/s.
        speed: f64,
        #[serde(default)]
        /// What happens at its end.
        repeat: Repeat,
    },
    /// Counter-clockwise on a circle at `speed` m/s along it (negative: clockwise), starting at
    /// `start_deg` (0 = +x).
    Circle {
        /// Centre, m.
        center: Point,
        #[serde(deserialize_with = "positive")]
        /// Radius, m.
        radius: f64,
        #[serde(deserialize_with = "finite")]
        /// Speed along the circle, m/s (negative: clockwise).
        speed: f64,
        #[serde(default, deserialize_with = "finite")]
        /// Where on the circle it starts, degrees from +x.
        start_deg: f64,
    },
}

impl Motion {
    /// Position at time `t` (s, from the start of the episode).
    pub fn position(&self, t: f64) -> Point {
        match self {
            Motion::Fixed(p) => *p,
            Motion::Path { points, speed, repeat } => path_position(points, speed * t.max(0.0), *repeat),
            Motion::Circle { center, radius, speed, start_deg } => {
                let a = start_deg.to_radians() + speed * t / radius;
                Point::new(center.x + radius * a.cos(), center.y + radius * a.sin())
            }
        }
    }

    /// The largest speed it ever moves at, m/s: how far it can travel in a time, at most.
    pub fn speed_bound(&self) -> f64 {
        match self {
            Motion::Fixed(_) => 0.0,
            Motion::Path { speed, .. } | Motion::Circle { speed, .. } => speed.abs(),
        }
    }

    /// Velocity at time `t` (m/s), by central difference of [`Motion::position`] over 1 ms.
    pub fn velocity(&self, t: f64) -> Point {
        let h = 5e-4;
        let (a, b) = (self.position((t - h).max(0.0)), self.position(t + h));
        let dt = t + h - (t - h).max(0.0);
        Point::new((b.x - a.x) / dt, (b.y - a.y) / dt)
    }

    /// Points along the motion spaced at most `step` m apart, covering everywhere it can be
    /// (for validation and pictures).
    pub fn trace(&self, step: f64) -> Vec<Point> {
        match self {
            Motion::Fixed(p) => vec![*p],
            Motion::Path { points, repeat, .. } => {
                let mut pts = points.clone();
                if let (Repeat::Loop, Some(&first)) = (repeat, points.first()) {
                    pts.push(first);
                }
                densify(&pts, step)
            }
            Motion::Circle { center, radius, .. } => {
                let n = ((std::f64::consts::TAU * radius / step).ceil() as usize).clamp(8, 100_000);
                (0..=n)
                    .map(|i| {
                        let a = std::f64::consts::TAU * i as f64 / n as f64;
                        Point::new(center.x + radius * a.cos(), center.y + radius * a.sin())
                    })
                    .collect()
            }
        }
    }
}

fn densify(points: &[Point], step: f64) -> Vec<Point> {
    let Some(&first) = points.first() else { return Vec::new() };
    let mut out = vec![first];
    for w in points.windows(2) {
        let n = ((w[0].distance(w[1]) / step).ceil() as usize).clamp(1, 100_000);
        for i in 1..=n {
            out.push(w[0].lerp(w[1], i as f64 / n as f64));
        }
    }
    out
}

fn path_position(points: &[Point], s: f64, repeat: Repeat) -> Point {
    // A path is validated to have two points; one built in code may not, and still has an answer.
    if points.len() < 2 {
        return points.first().copied().unwrap_or_default();
    }
    let seg_len = |i: usize, pts: &[Point]| pts[i].distance(pts[(i + 1) % pts.len()]);
    let open_len: f64 = (0..points.len() - 1).map(|i| seg_len(i, points)).sum();
    if open_len <= 0.0 {
        return points[0];
    }
    // Reduce arc length `s` to a position along the open polyline, walking forwards or backwards.
    let (s, closed) = match repeat {
        Repeat::Once => (s.min(open_len), false),
        Repeat::PingPong => {
            let r = s.rem_euclid(2.0 * open_len);
            (if r <= open_len { r } else { 2.0 * open_len - r }, false)
        }
        Repeat::Loop => {
            let total = open_len + seg_len(points.len() - 1, points);
            (s.rem_euclid(total), true)
        }
    };
    let n = if closed { points.len() } else { points.len() - 1 };
    let mut left = s;
    for i in 0..n {
        let l = seg_len(i, points);
        if left <= l || i == n - 1 {
            let t = if l > 0.0 { (left / l).min(1.0) } else { 0.0 };
            return points[i].lerp(points[(i + 1) % points.len()], t);
        }
        left -= l;
    }
    points[0]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line() -> Vec<Point> {
        vec![Point::new(5.0, 3.0), Point::new(15.0, 3.0)]
    }

    #[test]
    fn ping_pong_goes_there_and_back() {
        let m = Motion::Path { points: line(), speed: 0.1, repeat: Repeat::PingPong };
        assert_eq!(m.position(0.0), Point::new(5.0, 3.0));
        assert_eq!(m.position(50.0), Point::new(10.0, 3.0));
        assert_eq!(m.position(100.0), Point::new(15.0, 3.0));
        assert_eq!(m.position(150.0), Point::new(10.0, 3.0));
        assert_eq!(m.position(200.0), Point::new(5.0, 3.0));
        let v = m.velocity(120.0);
        assert!((v.x + 0.1).abs() < 1e-9 && v.y.abs() < 1e-9, "{v:?}");
    }

    #[test]
    fn once_stops_and_loop_closes() {
        let m = Motion::Path { points: line(), speed: 0.1, repeat: Repeat::Once };
        assert_eq!(m.position(500.0), Point::new(15.0, 3.0));
        let sq = vec![Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(1.0, 1.0), Point::new(0.0, 1.0)];
        let m = Motion::Path { points: sq, speed: 1.0, repeat: Repeat::Loop };
        let p = m.position(3.5);
        assert!((p.x - 0.0).abs() < 1e-12 && (p.y - 0.5).abs() < 1e-12, "{p:?}");
        assert!(m.position(4.0).distance(Point::new(0.0, 0.0)) < 1e-12);
    }

    #[test]
    fn circle_is_counter_clockwise_at_its_speed() {
        let m = Motion::Circle { center: Point::new(10.0, 10.0), radius: 2.0, speed: 0.1, start_deg: 0.0 };
        assert_eq!(m.position(0.0), Point::new(12.0, 10.0));
        let quarter = std::f64::consts::FRAC_PI_2 * 2.0 / 0.1;
        let p = m.position(quarter);
        assert!((p.x - 10.0).abs() < 1e-9 && (p.y - 12.0).abs() < 1e-9, "{p:?}");
        let v = m.velocity(3.0);
        assert!((v.norm() - 0.1).abs() < 1e-6);
    }
}
