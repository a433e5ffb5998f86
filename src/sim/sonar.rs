//! Nine ultrasonic sonars as exact cone queries on Rapier's scene-query structures.
//!
//! A sonar reports the distance to the nearest obstacle point anywhere inside its cone (an echo),
//! not only along its axis. For each convex candidate from the broad phase: if the point of the
//! shape nearest the sensor lies inside the cone, that is the answer; otherwise the nearest
//! in-cone point lies on one of the cone's two edges (the distance is convex and the cone is
//! convex), found by casting the two edge rays. Exact for the convex parts every obstacle is made
//! of.

use rapier2d::parry::bounding_volume::{Aabb, BoundingVolume};
use rapier2d::parry::query::Ray;
use rapier2d::prelude::{Collider, Real, Vector};

pub use crate::robot::sonar::{ANGLES_DEG, CONE_DEG, MAX_RANGE, MIN_RANGE, RING_RADIUS};

/// The geometry of one sensor in the world frame.
#[derive(Clone, Copy, Debug)]
pub struct SonarRay {
    pub origin: Vector,
    /// Unit vectors along the axis and the cone's two edges, and the cosine of the half cone:
    /// taken once per sweep instead of once per candidate obstacle.
    axis: Vector,
    edges: [Vector; 2],
    cos_half: Real,
}

/// The sensors' poses for a robot at `position` with `heading` (rad).
pub fn sonar_rays(position: Vector, heading: Real) -> [SonarRay; 9] {
    let half = half_cone();
    ANGLES_DEG.map(|a| {
        let angle = heading + (a as Real).to_radians();
        let axis = dir(angle);
        SonarRay {
            origin: position + axis * RING_RADIUS as Real,
            axis,
            edges: [dir(angle - half), dir(angle + half)],
            cos_half: half.cos(),
        }
    })
}

fn dir(angle: Real) -> Vector {
    Vector::new(angle.cos(), angle.sin())
}

fn half_cone() -> Real {
    (CONE_DEG as Real / 2.0).to_radians()
}

/// How far outside a cone's edge a box must lie to be passed over: room for the f32 rounding of
/// the boxes and of the cone test in [`Reading::add`] (which work to about a µm), m.
const CONE_MARGIN: Real = 1e-4;

impl SonarRay {
    /// Whether the cone might see anything inside `aabb`. A box wholly beyond one of the cone's
    /// edges holds no point the sonar can hear, neither one facing it nor one on an edge ray, so
    /// passing over it leaves the reading as it was (and saves the edge rays' casts).
    pub fn may_see(&self, aabb: &Aabb) -> bool {
        let [right, left] = self.edges;
        let corners = [
            aabb.mins,
            aabb.maxs,
            Vector::new(aabb.mins.x, aabb.maxs.y),
            Vector::new(aabb.maxs.x, aabb.mins.y),
        ];
        // For a cone narrower than 180°, inside means counter-clockwise of the right edge and
        // clockwise of the left one.
        let beyond =
            |side: &dyn Fn(Vector) -> Real| corners.iter().all(|c| side(*c - self.origin) < -CONE_MARGIN);
        !(beyond(&|v| right.perp_dot(v)) || beyond(&|v| v.perp_dot(left)))
    }
}

/// Bounding box of a sensor's cone out to the maximum range: the broad-phase query of a sweep.
/// A box a little too large only admits a candidate that cannot echo (the cone's points, its edge
/// rays included, all lie within the exact box), so the box is taken generously: the arc's
/// bulges are tested against the axis with room to spare, and the box is loosened by 1 mm, which
/// also covers the f32 rounding of the points.
pub fn sector_aabb(s: &SonarRay) -> Aabb {
    let range = MAX_RANGE as Real;
    let mut lo = s.origin;
    let mut hi = s.origin;
    let mut add = |p: Vector| {
        lo = lo.min(p);
        hi = hi.max(p);
    };
    add(s.origin + s.edges[0] * range);
    add(s.origin + s.edges[1] * range);
    // The arc bulges past its end points where it crosses a coordinate axis direction.
    for d in [Vector::X, Vector::Y, Vector::NEG_X, Vector::NEG_Y] {
        if s.axis.dot(d) >= s.cos_half - ARC_MARGIN {
            add(s.origin + d * range);
        }
    }
    Aabb::new(lo, hi).loosened(BOX_MARGIN)
}

/// Room in the cosine test of an axis direction against the half cone (about 0.5 mrad for the
/// 25° cone), far more than the test's f32 rounding.
const ARC_MARGIN: Real = 1e-4;

/// How much a sector's box is loosened, m.
const BOX_MARGIN: Real = 1e-3;

/// The reading of one sonar, accumulated over candidate colliders: the nearest obstacle point
/// in its cone, clamped to [`MIN_RANGE`, `MAX_RANGE`]; `MAX_RANGE` when nothing is in range.
#[derive(Clone, Copy, Debug)]
pub struct Reading {
    best: Real,
    /// With a specular model: the cosine of the largest incidence a flat surface still echoes at.
    specular_cos: Option<Real>,
}

impl Default for Reading {
    fn default() -> Self {
        Reading::new(None)
    }
}

impl Reading {
    /// No echo yet; with `specular_cos`, flat surfaces met beyond that incidence are not heard.
    pub fn new(specular_cos: Option<Real>) -> Self {
        Reading { best: MAX_RANGE as Real, specular_cos }
    }

    /// Takes one (convex) candidate collider into account.
    pub fn add(&mut self, s: &SonarRay, co: &Collider) {
        if self.best <= 0.0 {
            return;
        }
        let (shape, pose) = (co.shape(), co.position());
        let proj = shape.project_point(pose, s.origin, true);
        if proj.is_inside {
            self.best = 0.0;
            return;
        }
        let d = proj.point - s.origin;
        let len = d.length();
        if len >= self.best {
            return; // nothing of this shape is nearer than its nearest point
        }
        if d.dot(s.axis) >= s.cos_half * len {
            // The nearest point faces the sensor (normal incidence): it always echoes.
            self.best = len;
            return;
        }
        // Only a flat surface reflects the pulse away; a cylinder always has a part facing the
        // sensor, and the nearest in-cone point is where its incidence is least.
        let specular = self.specular_cos.filter(|_| shape.as_ball().is_none());
        for edge in s.edges {
            let ray = Ray::new(s.origin, edge);
            match specular {
                None => {
                    if let Some(toi) = shape.cast_ray(pose, &ray, self.best, true) {
                        self.best = self.best.min(toi);
                    }
                }
                Some(min_cos) => {
                    if let Some(hit) = shape.cast_ray_and_get_normal(pose, &ray, self.best, true)
                        && hit.normal.dot(ray.dir).abs() >= min_cos
                    {
                        self.best = self.best.min(hit.time_of_impact);
                    }
                }
            }
        }
    }

    /// The distance the sonar reports, m.
    pub fn distance(&self) -> f64 {
        // Compare in f32 so that "no echo" reads exactly MAX_RANGE, not its f32 rounding.
        if self.best >= MAX_RANGE as Real {
            MAX_RANGE
        } else {
            (self.best as f64).clamp(MIN_RANGE, MAX_RANGE)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn boxed(x0: Real, y0: Real, x1: Real, y1: Real) -> Aabb {
        Aabb::new(Vector::new(x0, y0), Vector::new(x1, y1))
    }

    #[test]
    fn a_box_is_passed_over_only_when_wholly_beyond_an_edge() {
        // The front sonar of a robot at the origin heading +x: its cone spans ±12.5°.
        let front = sonar_rays(Vector::ZERO, 0.0)[4];
        assert_eq!(ANGLES_DEG[4], 0.0);
        let o = front.origin;
        assert!(front.may_see(&boxed(o.x + 1.0, -0.1, o.x + 1.2, 0.1)), "straight ahead");
        assert!(
            front.may_see(&boxed(o.x + 1.0, 0.2, o.x + 1.2, 0.4)),
            "across the left edge (tan 12.5° ≈ 0.22)"
        );
        assert!(front.may_see(&boxed(o.x - 0.1, -0.1, o.x + 0.1, 0.1)), "around the sensor itself");
        assert!(!front.may_see(&boxed(o.x + 1.0, 0.3, o.x + 1.2, 0.5)), "left of the cone");
        assert!(!front.may_see(&boxed(o.x + 1.0, -0.5, o.x + 1.2, -0.3)), "right of the cone");
        assert!(!front.may_see(&boxed(o.x - 1.2, -0.1, o.x - 1.0, 0.1)), "behind the sensor");
        // Within the margin of an edge counts as seen: the test must never miss an echo.
        let edge_y: Real = 12.5f32.to_radians().tan(); // the left edge, 1 m ahead of the sensor
        assert!(front.may_see(&boxed(o.x + 1.0, edge_y + 0.5 * CONE_MARGIN, o.x + 1.0, edge_y + 0.1)));
    }

    #[test]
    fn a_sector_box_holds_its_whole_cone_and_little_more() {
        // Headings every 0.1°, so that cones' edges fall on and near the coordinate axes too.
        let position = Vector::new(3.0, -2.0);
        for h in 0..3600 {
            let heading = (h as f64 / 10.0).to_radians();
            for (ray, a) in sonar_rays(position, heading as Real).iter().zip(ANGLES_DEG) {
                let b = sector_aabb(ray);
                let axis = heading + a.to_radians();
                let half = (CONE_DEG / 2.0).to_radians();
                // The exact box of the cone, in f64: the sensor, the arc's ends and its bulges.
                let (o, r) = ((ray.origin.x as f64, ray.origin.y as f64), MAX_RANGE);
                let (mut lo, mut hi) = (o, o);
                for k in 0..=1000 {
                    let t = axis - half + 2.0 * half * k as f64 / 1000.0;
                    let p = (o.0 + r * t.cos(), o.1 + r * t.sin());
                    assert!(
                        b.contains_local_point(Vector::new(p.0 as Real, p.1 as Real)),
                        "heading {heading}, sonar {a}°: {p:?} outside {b:?}"
                    );
                    (lo, hi) = ((lo.0.min(p.0), lo.1.min(p.1)), (hi.0.max(p.0), hi.1.max(p.1)));
                }
                let slack = [
                    b.mins.x as f64 - lo.0,
                    b.mins.y as f64 - lo.1,
                    hi.0 - b.maxs.x as f64,
                    hi.1 - b.maxs.y as f64,
                ];
                // 1 mm loosening, and at most the bulge of an arc 0.5 mrad wider than the cone.
                assert!(slack.iter().all(|s| *s > -2.5e-3), "heading {heading}, sonar {a}°: {slack:?}");
            }
        }
    }
}
