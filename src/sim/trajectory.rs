//! Measures on recorded trajectories: how smooth a path is, and how far apart two paths are.

use crate::geometry::{Point, wrap_angle as wrap};

/// A pose sampled once per control period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotPose {
    /// Position of the robot's centre, m.
    pub position: Point,
    /// rad, counter-clockwise.
    pub heading: f64,
}

/// Smoothness as the total variation of the heading rate per metre travelled:
/// `Σ_k |ω_{k+1} − ω_k| / L`, with `ω_k` the heading change over period `k` divided by `dt`
/// (rad/s per m). A straight line or a constant-rate arc scores 0; every wiggle adds its swing.
/// Per metre so that paths of different lengths compare.
pub fn heading_rate_variation(poses: &[RobotPose], dt: f64) -> f64 {
    let rates: Vec<f64> = poses.windows(2).map(|w| wrap(w[1].heading - w[0].heading) / dt).collect();
    let variation: f64 = rates.windows(2).map(|w| (w[1] - w[0]).abs()).sum();
    variation / path_length(poses).max(1e-9)
}

/// Integrated squared curvature `∫ κ² ds ≈ Σ Δθ² / Δs` over periods that moved (1/m).
pub fn squared_curvature(poses: &[RobotPose]) -> f64 {
    poses
        .windows(2)
        .filter_map(|w| {
            let ds = w[0].position.distance(w[1].position);
            (ds > 1e-6).then(|| wrap(w[1].heading - w[0].heading).powi(2) / ds)
        })
        .sum()
}

/// Length of the path through the poses, m.
pub fn path_length(poses: &[RobotPose]) -> f64 {
    poses.windows(2).map(|w| w[0].position.distance(w[1].position)).sum()
}

/// Distance from `p` to the polyline `path` (its segments, not only its vertices).
fn distance_to_polyline(p: Point, path: &[Point]) -> f64 {
    match path {
        [] => f64::INFINITY,
        [only] => p.distance(*only),
        _ => path.windows(2).map(|w| p.distance_to_segment(w[0], w[1])).fold(f64::INFINITY, f64::min),
    }
}

/// The Hausdorff distance between two paths taken as polylines, m: the farthest any point of
/// one is from the other.
pub fn hausdorff(a: &[Point], b: &[Point]) -> f64 {
    let one_way =
        |x: &[Point], y: &[Point]| x.iter().map(|&p| distance_to_polyline(p, y)).fold(0.0, f64::max);
    one_way(a, b).max(one_way(b, a))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(n: usize, wiggle: f64) -> Vec<RobotPose> {
        (0..n)
            .map(|i| RobotPose {
                position: Point::new(0.01 * i as f64, 0.0),
                heading: if i % 2 == 0 { wiggle } else { -wiggle },
            })
            .collect()
    }

    #[test]
    fn a_straight_path_is_perfectly_smooth_and_a_wiggle_is_not() {
        assert_eq!(heading_rate_variation(&line(101, 0.0), 0.1), 0.0);
        assert_eq!(squared_curvature(&line(101, 0.0)), 0.0);
        // ±0.01 rad each period: rates ±0.2 rad/s alternating, swings of 0.4 rad/s, 99 of them
        // over 1 m.
        let v = heading_rate_variation(&line(101, 0.01), 0.1);
        assert!((v - 99.0 * 0.4).abs() < 1e-9, "{v}");
    }

    #[test]
    fn hausdorff_of_offset_lines_is_the_offset() {
        let a = [Point::new(0.0, 0.0), Point::new(10.0, 0.0)];
        let b = [Point::new(0.0, 0.3), Point::new(5.0, 0.3), Point::new(10.0, 0.3)];
        assert!((hausdorff(&a, &b) - 0.3).abs() < 1e-12);
        let c = [Point::new(0.0, 0.0), Point::new(5.0, 1.0), Point::new(10.0, 0.0)];
        assert!((hausdorff(&a, &c) - 1.0).abs() < 1e-12);
    }
}
