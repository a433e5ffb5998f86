//! Open or lightly cluttered arenas with movers crossing the robot's way: each mover goes back
//! and forth across the line from the start to the target, at 0.03–0.12 m/s by default.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::{Count, GenerateError, Span};
use crate::geometry::Point;
use crate::world::{Motion, Mover, Obstacle, Repeat, World};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
/// Parameters of the crossing generator.
pub struct CrossingParams {
    /// Side of the square arena, m.
    pub arena: f64,
    /// Movers per world.
    pub movers: Count,
    /// A mover's speed, m/s.
    pub speed: Span,
    /// A mover's size (radius of a disc, half side of a box), m.
    pub mover_size: Span,
    /// Length of a mover's back-and-forth path, m.
    pub sweep: Span,
    /// Static obstacles scattered in the arena.
    pub clutter: Count,
    /// The success radius around the target, m.
    pub reach_radius: f64,
}

impl Default for CrossingParams {
    fn default() -> Self {
        CrossingParams {
            arena: 20.0,
            movers: Count(2, 5),
            speed: Span(0.03, 0.12),
            mover_size: Span(0.2, 0.4),
            sweep: Span(6.0, 10.0),
            clutter: Count(0, 8),
            reach_radius: 0.2,
        }
    }
}

/// Clear space kept around the start and the target, m.
const KEEP_CLEAR: f64 = 1.5;

impl CrossingParams {
    fn check(&self) -> Result<(), GenerateError> {
        let bad = |what, why: &str| Err(GenerateError::BadParameter { what, why: why.into() });
        if !(self.arena.is_finite() && (8.0..=200.0).contains(&self.arena)) {
            return bad("arena", "must be between 8 and 200 m");
        }
        for (span, what) in [(self.speed, "speed"), (self.mover_size, "mover_size"), (self.sweep, "sweep")] {
            span.check(what)?;
            if span.0 <= 0.0 {
                return bad(what, "must be greater than 0");
            }
        }
        self.movers.check("movers")?;
        self.clutter.check("clutter")?;
        super::check_reach_radius(self.reach_radius)
    }

    pub(super) fn draw(&self, rng: &mut ChaCha8Rng) -> Result<World, GenerateError> {
        self.check()?;
        let l = self.arena;
        let (mut w, start, target) = super::across_arena(rng, l, 2.0, (0.35, 0.65), self.reach_radius);
        let (dx, dy) = (target.x - start.x, target.y - start.y);
        let len = dx.hypot(dy);
        let (ux, uy) = (dx / len, dy / len);
        let clamp = |p: Point| Point::new(p.x.clamp(1.0, l - 1.0), p.y.clamp(1.0, l - 1.0));
        let mut sweeps: Vec<(Point, Point)> = Vec::new();
        for _ in 0..self.movers.draw(rng) {
            // Where it crosses the way, at what angle to the way's normal, how far each side.
            let f = rng.random_range(0.2..0.8);
            let cross = Point::new(start.x + dx * f, start.y + dy * f);
            let tilt = rng.random_range(-0.35f64..0.35);
            let (nx, ny) = (-uy * tilt.cos() + ux * tilt.sin(), ux * tilt.cos() + uy * tilt.sin());
            let half = self.sweep.draw(rng) / 2.0;
            let (a, b) = (
                clamp(Point::new(cross.x - nx * half, cross.y - ny * half)),
                clamp(Point::new(cross.x + nx * half, cross.y + ny * half)),
            );
            let size = self.mover_size.draw(rng);
            if [start, target].iter().any(|&p| p.distance_to_segment(a, b) < KEEP_CLEAR + size) {
                continue;
            }
            let (from, to) = if rng.random::<bool>() { (a, b) } else { (b, a) };
            let shape = if rng.random::<bool>() {
                Obstacle::Circle { center: Point::default(), radius: size }
            } else {
                Obstacle::Rect { center: Point::default(), size: (2.0 * size, 2.0 * size), angle_deg: 0.0 }
            };
            let speed = self.speed.draw(rng);
            w.movers.push(Mover {
                shape,
                motion: Motion::Path { points: vec![from, to], speed, repeat: Repeat::PingPong },
            });
            sweeps.push((a, b));
        }
        for _ in 0..self.clutter.draw(rng) {
            let at = Point::new(rng.random_range(1.0..l - 1.0), rng.random_range(1.0..l - 1.0));
            let r = rng.random_range(0.2..0.5);
            let away = start.distance(at) > KEEP_CLEAR + r
                && target.distance(at) > KEEP_CLEAR + r
                && sweeps.iter().all(|(a, b)| at.distance_to_segment(*a, *b) > r + 0.9);
            if !away {
                continue;
            }
            w.obstacles.push(if rng.random::<bool>() {
                Obstacle::Circle { center: at, radius: r }
            } else {
                Obstacle::Rect {
                    center: at,
                    size: (2.0 * r, rng.random_range(0.4..1.0) * 2.0 * r),
                    angle_deg: rng.random_range(0.0..90.0),
                }
            });
        }
        Ok(w)
    }
}
