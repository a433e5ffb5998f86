//! Open fields crossed by many movers on smooth random paths: DynaBARN's recipe (its 60 worlds
//! of moving cylinders on random polynomial paths, in easy, medium and hard thirds) scaled to
//! the paper's robot. The robot crosses a 10 × 10 m field to a goal 10 m ahead; each mover is a
//! disc of 0.2–0.3 m radius going back and forth along a smooth curve through 3–5 random
//! points of the field (a Catmull–Rom spline, sampled every 0.1 m), at a constant speed drawn
//! from the level's range. The levels follow DynaBARN's thirds, with speeds relative to the
//! robot's 0.15 m/s: easy 3–6 movers at 0.03–0.08 m/s, medium 6–10 at 0.05–0.12, hard 10–15 at
//! 0.08–0.20 (faster than the robot). No walls: BARN's dynamic worlds have none either.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::{Count, GenerateError, Span};
use crate::geometry::Point;
use crate::world::{Motion, Mover, Obstacle, Repeat, World};

/// How crowded and fast the field is (DynaBARN's thirds).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Level {
    /// 3–6 movers at 0.03–0.08 m/s.
    #[default]
    Easy,
    /// 6–10 movers at 0.05–0.12 m/s.
    Medium,
    /// 10–15 movers at 0.08–0.20 m/s, faster than the robot.
    Hard,
}

impl Level {
    /// The levels' names, as `nfnav generate dynamic --level` takes them.
    pub const NAMES: [&'static str; 3] = ["easy", "medium", "hard"];

    /// The level of that name.
    pub fn named(name: &str) -> Option<Level> {
        Some(match name {
            "easy" => Level::Easy,
            "medium" => Level::Medium,
            "hard" => Level::Hard,
            _ => return None,
        })
    }

    /// The level's name.
    pub fn name(self) -> &'static str {
        Level::NAMES[self as usize]
    }

    fn movers(self) -> Count {
        [Count(3, 6), Count(6, 10), Count(10, 15)][self as usize]
    }

    fn speed(self) -> Span {
        [Span(0.03, 0.08), Span(0.05, 0.12), Span(0.08, 0.20)][self as usize]
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
/// Parameters of the dynamic-field generator.
pub struct DynamicParams {
    /// The level: the movers' count and speeds unless given here.
    pub level: Level,
    /// Movers per world (default: the level's).
    pub movers: Option<Count>,
    /// A mover's speed, m/s (default: the level's).
    pub speed: Option<Span>,
    /// A mover's radius, m.
    pub radius: Span,
    /// Side of the square field the movers roam, m; the goal is this far ahead of the start.
    pub field: f64,
    /// Points each mover's curve passes through.
    pub waypoints: Count,
    /// The success radius around the target, m.
    pub reach_radius: f64,
}

impl Default for DynamicParams {
    fn default() -> Self {
        DynamicParams::at(Level::Easy)
    }
}

/// No mover's curve comes nearer than this to the start or the goal (beyond its radius), m: a
/// robot is not hit before it moved, nor while it stands on the goal.
const KEEP_CLEAR: f64 = 0.6;

/// Spacing of the sampled curve, m.
const STEP: f64 = 0.1;

impl DynamicParams {
    /// The parameters of `level`.
    pub fn at(level: Level) -> Self {
        DynamicParams {
            level,
            movers: None,
            speed: None,
            radius: Span(0.2, 0.3),
            field: 10.0,
            waypoints: Count(3, 5),
            reach_radius: 0.2,
        }
    }

    fn check(&self) -> Result<(), GenerateError> {
        let bad = |what, why: &str| Err(GenerateError::BadParameter { what, why: why.into() });
        if !(self.field.is_finite() && (4.0..=200.0).contains(&self.field)) {
            return bad("field", "must be between 4 and 200 m");
        }
        let speed = self.speed.unwrap_or(self.level.speed());
        for (span, what) in [(speed, "speed"), (self.radius, "radius")] {
            span.check(what)?;
            if span.0 <= 0.0 {
                return bad(what, "must be greater than 0");
            }
        }
        self.movers.unwrap_or(self.level.movers()).check("movers")?;
        self.waypoints.check("waypoints")?;
        if self.waypoints.0 < 2 {
            return bad("waypoints", "a curve needs at least 2 points");
        }
        super::check_reach_radius(self.reach_radius)
    }

    pub(super) fn draw(&self, rng: &mut ChaCha8Rng) -> Result<World, GenerateError> {
        self.check()?;
        let l = self.field;
        // The field is [1, 1 + l]²; the robot starts on its left edge, the goal l m ahead.
        let y = 1.0 + l / 2.0;
        let (start, target) = (Point::new(1.0, y), Point::new(1.0 + l, y));
        let mut w = super::world(start, 0.0, target, self.reach_radius);
        let speed = self.speed.unwrap_or(self.level.speed());
        let mut tries = 0;
        let wanted = self.movers.unwrap_or(self.level.movers()).draw(rng);
        while w.movers.len() < wanted as usize && tries < 100 * wanted.max(1) {
            tries += 1;
            let radius = self.radius.draw(rng);
            let knots: Vec<Point> = (0..self.waypoints.draw(rng))
                .map(|_| Point::new(1.0 + rng.random_range(0.0..l), 1.0 + rng.random_range(0.0..l)))
                .collect();
            let curve = catmull_rom(&knots, STEP);
            let clear =
                |p: Point| curve.windows(2).all(|s| p.distance_to_segment(s[0], s[1]) > KEEP_CLEAR + radius);
            if curve.len() < 2 || !clear(start) || !clear(target) {
                continue;
            }
            w.movers.push(Mover {
                shape: Obstacle::Circle { center: Point::default(), radius },
                motion: Motion::Path { points: curve, speed: speed.draw(rng), repeat: Repeat::PingPong },
            });
        }
        Ok(w)
    }
}

/// The centripetal-free (uniform) Catmull–Rom curve through `knots`, sampled about every `step`
/// m: smooth through every knot, the ends' tangents mirrored.
fn catmull_rom(knots: &[Point], step: f64) -> Vec<Point> {
    let n = knots.len();
    let at = |i: isize| -> Point {
        match i {
            i if i < 0 => knots[0] * 2.0 - knots[1],
            i if i as usize >= n => knots[n - 1] * 2.0 - knots[n - 2],
            i => knots[i as usize],
        }
    };
    let mut out = vec![knots[0]];
    for i in 0..n as isize - 1 {
        let (p0, p1, p2, p3) = (at(i - 1), at(i), at(i + 1), at(i + 2));
        let pieces = (p1.distance(p2) / step).ceil().max(1.0) as usize;
        for k in 1..=pieces {
            let t = k as f64 / pieces as f64;
            let (t2, t3) = (t * t, t * t * t);
            let p = (p1 * 2.0
                + (p2 - p0) * t
                + (p0 * 2.0 - p1 * 5.0 + p2 * 4.0 - p3) * t2
                + (p1 * 3.0 - p0 - p2 * 3.0 + p3) * t3)
                * 0.5;
            out.push(p);
        }
    }
    out.dedup_by(|a, b| a.distance(*b) < 1e-9);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench::generate::{Kind, generate};

    #[test]
    fn the_curve_passes_through_its_knots_smoothly() {
        let knots = [Point::new(0.0, 0.0), Point::new(2.0, 1.0), Point::new(4.0, 0.0)];
        let c = catmull_rom(&knots, 0.1);
        for k in knots {
            assert!(c.iter().any(|p| p.distance(k) < 1e-9), "{k:?} not on the curve");
        }
        // Samples about a step apart, and no corner: consecutive segments turn by little.
        for s in c.windows(3) {
            let (a, b) = (s[1] - s[0], s[2] - s[1]);
            assert!(a.norm() < 0.2 && a.norm() > 0.01);
            assert!(a.cross(b).atan2(a.dot(b)).abs() < 0.2, "a corner at {:?}", s[1]);
        }
    }

    #[test]
    fn each_level_has_its_movers_and_speeds_and_keeps_start_and_goal_clear() {
        for (level, (lo, hi), (vlo, vhi)) in [
            (Level::Easy, (3, 6), (0.03, 0.08)),
            (Level::Medium, (6, 10), (0.05, 0.12)),
            (Level::Hard, (10, 15), (0.08, 0.2)),
        ] {
            for i in 0..5 {
                let w = generate(&Kind::Dynamic(DynamicParams::at(level)), 1, i).unwrap();
                assert!(w.movers.len() >= lo && w.movers.len() <= hi, "{level:?}: {} movers", w.movers.len());
                assert!((w.robot.position.distance(w.target.position(0.0)) - 10.0).abs() < 1e-9);
                for m in &w.movers {
                    let Motion::Path { points, speed, .. } = &m.motion else { panic!("not a path") };
                    assert!(*speed >= vlo - 1e-9 && *speed <= vhi + 1e-9, "{speed}");
                    let Obstacle::Circle { radius, .. } = m.shape else { panic!("not a disc") };
                    for p in [w.robot.position, w.target.position(0.0)] {
                        let near = points
                            .windows(2)
                            .map(|s| p.distance_to_segment(s[0], s[1]))
                            .fold(f64::MAX, f64::min);
                        // Rounded to millimetres in the file.
                        assert!(
                            near > KEEP_CLEAR + radius - 0.002,
                            "{level:?} {i}: a mover passes {near:.3} m from {p:?}"
                        );
                    }
                }
            }
        }
    }
}
