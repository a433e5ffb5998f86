//! Obstacles as convex parts (parry shapes): what the simulator turns into colliders and what the
//! sonar's exact cone query needs (it is exact for convex shapes only).
//!
//! A circle is a ball, a rectangle a cuboid, a convex polygon a convex polygon; a non-convex
//! simple polygon is split into triangles by ear clipping (exact, unlike a voxel decomposition); a
//! polyline is one capsule per segment, so joints are seamless.

use rapier2d::prelude::{Pose, Real, SharedShape, Vector};

use super::Obstacle;
use crate::geometry::Point;

/// One convex piece of an obstacle, posed in the obstacle's frame (world frame for static ones).
#[derive(Clone)]
pub struct ConvexPart {
    pub pose: Pose,
    pub shape: SharedShape,
}

impl std::fmt::Debug for ConvexPart {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ConvexPart").field("pose", &self.pose).finish_non_exhaustive()
    }
}

/// Why an obstacle has no usable geometry.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum GeometryError {
    #[error("the polygon has no area (its points are on one line or repeated)")]
    /// The polygon has no area.
    Degenerate,
    #[error("the polygon's edges {0} and {1} cross: it is not a simple polygon")]
    /// Two of the polygon's edges cross.
    SelfIntersecting(usize, usize),
}

pub fn vector(p: Point) -> Vector {
    Vector::new(p.x as Real, p.y as Real)
}

/// The convex parts of an obstacle.
pub fn convex_parts(o: &Obstacle) -> Result<Vec<ConvexPart>, GeometryError> {
    Ok(match o {
        Obstacle::Circle { center, radius } => {
            vec![ConvexPart {
                pose: Pose::from_translation(vector(*center)),
                shape: SharedShape::ball(*radius as Real),
            }]
        }
        Obstacle::Rect { center, size, angle_deg } => vec![ConvexPart {
            pose: Pose::new(vector(*center), crate::geometry::physics_angle(angle_deg.to_radians()) as Real),
            shape: SharedShape::cuboid((size.0 / 2.0) as Real, (size.1 / 2.0) as Real),
        }],
        Obstacle::Polygon { points } => polygon_parts(points)?,
        Obstacle::Polyline { points, thickness } => points
            .windows(2)
            .filter(|w| w[0] != w[1])
            .map(|w| ConvexPart {
                pose: Pose::IDENTITY,
                shape: SharedShape::capsule(vector(w[0]), vector(w[1]), (thickness / 2.0) as Real),
            })
            .collect(),
    })
}

fn cross(o: Point, a: Point, b: Point) -> f64 {
    (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
}

fn signed_area(p: &[Point]) -> f64 {
    (0..p.len()).map(|i| cross(Point::default(), p[i], p[(i + 1) % p.len()])).sum::<f64>() / 2.0
}

fn segments_cross(a: Point, b: Point, c: Point, d: Point) -> bool {
    let (d1, d2) = (cross(a, b, c), cross(a, b, d));
    let (d3, d4) = (cross(c, d, a), cross(c, d, b));
    (d1 > 0.0) != (d2 > 0.0) && (d3 > 0.0) != (d4 > 0.0) && d1 != 0.0 && d2 != 0.0 && d3 != 0.0 && d4 != 0.0
}

fn polygon_parts(points: &[Point]) -> Result<Vec<ConvexPart>, GeometryError> {
    let mut p: Vec<Point> = points.to_vec();
    p.dedup();
    if p.len() > 1 && p.first() == p.last() {
        p.pop();
    }
    if p.len() < 3 {
        return Err(GeometryError::Degenerate);
    }
    let n = p.len();
    for i in 0..n {
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue; // adjacent through the closing edge
            }
            if segments_cross(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]) {
                return Err(GeometryError::SelfIntersecting(i + 1, j + 1));
            }
        }
    }
    let area = signed_area(&p);
    if area.abs() < 1e-9 {
        return Err(GeometryError::Degenerate);
    }
    if area < 0.0 {
        p.reverse(); // counter-clockwise from here on
    }
    let convex = (0..n).all(|i| cross(p[i], p[(i + 1) % n], p[(i + 2) % n]) >= 0.0);
    let pieces = if convex { vec![p] } else { ear_clip(p) };
    Ok(pieces
        .into_iter()
        .filter_map(|piece| SharedShape::convex_polyline(piece.into_iter().map(vector).collect()))
        .map(|shape| ConvexPart { pose: Pose::IDENTITY, shape })
        .collect())
}

/// Triangulates a simple counter-clockwise polygon.
fn ear_clip(mut p: Vec<Point>) -> Vec<Vec<Point>> {
    let mut triangles = Vec::with_capacity(p.len().saturating_sub(2));
    while p.len() > 3 {
        let n = p.len();
        let ear = (0..n).find(|&i| {
            let (a, b, c) = (p[(i + n - 1) % n], p[i], p[(i + 1) % n]);
            cross(a, b, c) > 0.0
                && p.iter().all(|&q| {
                    q == a
                        || q == b
                        || q == c
                        || !(cross(a, b, q) >= 0.0 && cross(b, c, q) >= 0.0 && cross(c, a, q) >= 0.0)
                })
        });
        // A simple polygon always has an ear; `None` only happens through rounding on nearly
        // collinear points, where dropping the flattest vertex loses no area worth keeping.
        let i = ear.unwrap_or_else(|| {
            (0..n)
                .min_by(|&x, &y| {
                    let ax = cross(p[(x + n - 1) % n], p[x], p[(x + 1) % n]).abs();
                    let ay = cross(p[(y + n - 1) % n], p[y], p[(y + 1) % n]).abs();
                    ax.total_cmp(&ay)
                })
                .unwrap_or(0)
        });
        if ear.is_some() {
            triangles.push(vec![p[(i + n - 1) % n], p[i], p[(i + 1) % n]]);
        }
        p.remove(i);
    }
    triangles.push(p);
    triangles
}

/// Distance from a point to an obstacle (0 inside it).
pub fn distance_to(parts: &[ConvexPart], offset: Point, p: Point) -> f64 {
    let pt = vector(Point::new(p.x - offset.x, p.y - offset.y));
    parts.iter().map(|c| c.shape.distance_to_point(&c.pose, pt, true) as f64).fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn l_shape_is_triangulated_exactly() {
        let l = [(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (1.0, 1.0), (1.0, 2.0), (0.0, 2.0)]
            .map(|(x, y)| Point::new(x, y));
        let parts = convex_parts(&Obstacle::Polygon { points: l.to_vec() }).unwrap();
        assert_eq!(parts.len(), 4);
        let area: f64 = parts.iter().map(|c| c.shape.mass_properties(1.0).mass() as f64).sum();
        assert!((area - 3.0).abs() < 1e-5, "area {area}");
        // The notch is empty: (1.5, 1.5) is 0.5 above the lower arm.
        assert!((distance_to(&parts, Point::default(), Point::new(1.5, 1.5)) - 0.5).abs() < 1e-5);
        assert_eq!(distance_to(&parts, Point::default(), Point::new(0.5, 1.5)), 0.0);
    }

    #[test]
    fn bad_polygons_are_rejected() {
        let line = [(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)].map(|(x, y)| Point::new(x, y)).to_vec();
        assert_eq!(convex_parts(&Obstacle::Polygon { points: line }).unwrap_err(), GeometryError::Degenerate);
        let bow = [(0.0, 0.0), (2.0, 2.0), (2.0, 0.0), (0.0, 1.0)].map(|(x, y)| Point::new(x, y)).to_vec();
        assert!(matches!(
            convex_parts(&Obstacle::Polygon { points: bow }),
            Err(GeometryError::SelfIntersecting(..))
        ));
    }
}
