//! Traps of the kind that make a reactive robot circle: U-shapes, V-shapes and spirals of random
//! size, several per world, placed along the way from the start to the target in a walled arena.
//!
//! Each trap's opening points back along the way towards the start, turned by up to
//! `opening_spread_deg` (so most traps face the robot and stand between it and the target, the
//! paper's "dead cycle"); a share `random_orientation` of the traps are turned at random instead.

use std::f64::consts::{PI, TAU};

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::{Count, GenerateError, Span};
use crate::geometry::Point;
use crate::world::{Obstacle, World};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
/// Parameters of the trap generator.
pub struct TrapParams {
    /// Side of the square arena, m.
    pub arena: f64,
    /// Traps per world.
    pub count: Count,
    /// A trap's size (a U's width, a V's arm length, a spiral's outer diameter), m.
    pub size: Span,
    /// A U's depth as a share of its width.
    pub depth: Span,
    /// Largest turn of an opening away from facing the start, degrees.
    pub opening_spread_deg: f64,
    /// Share of traps turned at random instead.
    pub random_orientation: f64,
    /// Wall thickness, m.
    pub thickness: f64,
    /// The success radius around the target, m.
    pub reach_radius: f64,
}

impl Default for TrapParams {
    fn default() -> Self {
        TrapParams {
            arena: 20.0,
            count: Count(2, 4),
            size: Span(2.0, 4.0),
            depth: Span(0.6, 1.2),
            opening_spread_deg: 45.0,
            random_orientation: 0.25,
            thickness: 0.15,
            reach_radius: 0.2,
        }
    }
}

/// The shapes, as polylines in a frame whose +x is the opening's direction, with the radius of
/// the circle (about the frame's origin) that holds them.
#[derive(Clone, Copy, Debug)]
enum Shape {
    U,
    V,
    Spiral,
}

/// Clear space kept between traps, and around the start and the target, m.
const GAP: f64 = 1.0;

impl TrapParams {
    fn check(&self) -> Result<(), GenerateError> {
        let bad = |what, why: &str| Err(GenerateError::BadParameter { what, why: why.into() });
        if !(self.arena.is_finite() && (8.0..=200.0).contains(&self.arena)) {
            return bad("arena", "must be between 8 and 200 m");
        }
        self.count.check("count")?;
        self.size.check("size")?;
        self.depth.check("depth")?;
        if self.size.0 < 1.0 || self.size.1 > self.arena / 3.0 {
            return bad("size", "must lie between 1 m and a third of the arena");
        }
        if !(self.thickness.is_finite() && self.thickness > 0.0 && self.thickness < 0.5) {
            return bad("thickness", "must be between 0 and 0.5 m");
        }
        if !(0.0..=1.0).contains(&self.random_orientation) || !self.opening_spread_deg.is_finite() {
            return bad("random_orientation", "must lie between 0 and 1 (and the spread be finite)");
        }
        super::check_reach_radius(self.reach_radius)
    }

    pub(super) fn draw(&self, rng: &mut ChaCha8Rng) -> Result<World, GenerateError> {
        self.check()?;
        let l = self.arena;
        let (mut w, start, target) = super::across_arena(rng, l, 1.5, (0.3, 0.7), self.reach_radius);
        let mut placed: Vec<(Point, f64)> = Vec::new();
        for _ in 0..self.count.draw(rng) {
            // A few tries to find a free place for this trap; skipped if there is none.
            for _ in 0..20 {
                let shape = [Shape::U, Shape::V, Shape::Spiral][rng.random_range(0..3)];
                let size = self.size.draw(rng);
                let (points, reach) = self.outline(shape, size, rng);
                let along = rng.random_range(0.25..0.75);
                let side = rng.random_range(-0.15 * l..0.15 * l);
                let (dx, dy) = (target.x - start.x, target.y - start.y);
                let len = dx.hypot(dy);
                let (ux, uy) = (dx / len, dy / len);
                let at = Point::new(start.x + along * dx - uy * side, start.y + along * dy + ux * side);
                let inside = at.x - reach > 0.5
                    && at.y - reach > 0.5
                    && at.x + reach < l - 0.5
                    && at.y + reach < l - 0.5;
                let clear = placed.iter().all(|(c, r)| c.distance(at) > r + reach + GAP)
                    && start.distance(at) > reach + GAP
                    && target.distance(at) > reach + GAP;
                if !(inside && clear) {
                    continue;
                }
                // Opening towards the start, turned by up to the spread; or anywhere.
                let towards_start = (start.y - at.y).atan2(start.x - at.x);
                let spread = self.opening_spread_deg.to_radians();
                let facing = if rng.random::<f64>() < self.random_orientation {
                    rng.random_range(-PI..PI)
                } else {
                    towards_start + if spread > 0.0 { rng.random_range(-spread..=spread) } else { 0.0 }
                };
                let (s, c) = facing.sin_cos();
                let points = points
                    .iter()
                    .map(|p| Point::new(at.x + c * p.x - s * p.y, at.y + s * p.x + c * p.y))
                    .collect();
                w.obstacles.push(Obstacle::Polyline { points, thickness: self.thickness });
                placed.push((at, reach));
                break;
            }
        }
        Ok(w)
    }

    /// The trap's polyline in its own frame (opening along +x, centred on the origin) and the
    /// radius of a circle about the origin that holds it.
    fn outline(&self, shape: Shape, size: f64, rng: &mut ChaCha8Rng) -> (Vec<Point>, f64) {
        let p = Point::new;
        let pts = match shape {
            Shape::U => {
                let (half, depth) = (size / 2.0, size * self.depth.draw(rng));
                // Bottom at x = −depth/2, arms reaching to +depth/2.
                let (back, front) = (-depth / 2.0, depth / 2.0);
                vec![p(front, -half), p(back, -half), p(back, half), p(front, half)]
            }
            Shape::V => {
                let half_angle = rng.random_range(20f64..45.0).to_radians();
                let arm = size;
                let (x, y) = (arm * half_angle.cos(), arm * half_angle.sin());
                // Apex at −x/2, arms open towards +x.
                vec![p(x / 2.0, -y), p(-x / 2.0, 0.0), p(x / 2.0, y)]
            }
            Shape::Spiral => {
                // An Archimedean spiral from the centre outwards, its outer end the opening.
                let outer = size / 2.0;
                let inner = 0.45;
                // At least 0.7 m between turns, so the robot can follow the channel in.
                let turns = rng.random_range(1.25f64..1.75).min((outer - inner) / 0.7).max(0.75);
                let total = turns * TAU;
                let steps = (turns * 24.0).ceil() as usize;
                // Ending at −90°, the channel between the last two turns is entered from +x.
                (0..=steps)
                    .map(|k| {
                        let f = k as f64 / steps as f64;
                        let (r, a) = (inner + (outer - inner) * f, -total + total * f - PI / 2.0);
                        p(r * a.cos(), r * a.sin())
                    })
                    .collect()
            }
        };
        let reach = pts.iter().map(|q| q.norm()).fold(0.0, f64::max) + self.thickness;
        (pts, reach)
    }
}
