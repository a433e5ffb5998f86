//! Office floor plans: a grid of rooms 3–4.5 m a side, joined by 0.6–1.0 m doorways on a
//! spanning tree of the rooms (a random depth-first walk, so every room can be reached) plus
//! some loops (each other wall between two rooms has a door with probability `loops`), with
//! desks and chairs in the rooms. The robot starts in a room of the plan's left column and the
//! target is in one of the right column, so the way runs through several doors; a desk or chair
//! never stands in a doorway or on the start or the target.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::{Count, GenerateError, Span};
use crate::geometry::Point;
use crate::robot::ROBOT_RADIUS;
use crate::world::{Obstacle, World};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
/// Parameters of the office generator.
pub struct OfficeParams {
    /// Rooms along x.
    pub cols: Count,
    /// Rooms along y.
    pub rows: Count,
    /// A room's side (each column's width, each row's height), m.
    pub room: Span,
    /// A doorway's width, m.
    pub door: Span,
    /// The chance that a wall between two rooms off the spanning tree has a door too.
    pub loops: f64,
    /// Desks per room (boxes of 1.2–1.6 × 0.6–0.8 m).
    pub desks: Count,
    /// Chairs per room (discs of 0.2–0.25 m radius).
    pub chairs: Count,
    /// Wall thickness, m.
    pub wall: f64,
    /// The success radius around the target, m.
    pub reach_radius: f64,
}

impl Default for OfficeParams {
    fn default() -> Self {
        OfficeParams {
            cols: Count(3, 4),
            rows: Count(2, 3),
            room: Span(3.0, 4.5),
            door: Span(0.6, 1.0),
            loops: 0.25,
            desks: Count(0, 2),
            chairs: Count(0, 3),
            wall: 0.1,
            reach_radius: 0.2,
        }
    }
}

/// Furniture stays this far from a doorway's centre and from the start and the target, m.
const KEEP_CLEAR: f64 = 0.8;

/// A door stays this far from the ends of its wall, m.
const DOOR_MARGIN: f64 = 0.3;

impl OfficeParams {
    fn check(&self) -> Result<(), GenerateError> {
        let bad = |what, why: String| Err(GenerateError::BadParameter { what, why });
        self.cols.check("cols")?;
        self.rows.check("rows")?;
        if self.cols.0 < 2 || self.rows.0 < 1 || self.cols.1 > 20 || self.rows.1 > 20 {
            return bad("cols/rows", "cols between 2 and 20, rows between 1 and 20".into());
        }
        self.room.check("room")?;
        self.door.check("door")?;
        self.desks.check("desks")?;
        self.chairs.check("chairs")?;
        let min_door = 2.0 * ROBOT_RADIUS + 0.1;
        if self.door.0 < min_door {
            return bad("door", format!("a doorway must be at least {min_door} m wide"));
        }
        if self.room.0 < 2.0 * DOOR_MARGIN + self.door.1 + 1.0 {
            return bad("room", "a room must be at least 1 m wider than a door and its margins".into());
        }
        if !(self.loops.is_finite() && (0.0..=1.0).contains(&self.loops)) {
            return bad("loops", "must be a probability, 0 to 1".into());
        }
        if !(self.wall.is_finite() && self.wall > 0.0 && self.wall < 0.5) {
            return bad("wall", "must be between 0 and 0.5 m".into());
        }
        super::check_reach_radius(self.reach_radius)
    }

    pub(super) fn draw(&self, rng: &mut ChaCha8Rng) -> Result<World, GenerateError> {
        self.check()?;
        let (nx, ny) = (self.cols.draw(rng) as usize, self.rows.draw(rng) as usize);
        let edges = |n: usize, rng: &mut ChaCha8Rng| {
            let mut e = vec![0.0];
            for _ in 0..n {
                let last = *e.last().unwrap();
                e.push(last + self.room.draw(rng));
            }
            e
        };
        let (xs, ys) = (edges(nx, rng), edges(ny, rng));
        let room_centre =
            |i: usize, j: usize| Point::new(0.5 * (xs[i] + xs[i + 1]), 0.5 * (ys[j] + ys[j + 1]));
        let (sj, tj) = (rng.random_range(0..ny), rng.random_range(0..ny));
        let jitter =
            |rng: &mut ChaCha8Rng| Point::new(rng.random_range(-0.5..0.5), rng.random_range(-0.5..0.5));
        let start = room_centre(0, sj) + jitter(rng);
        let target = room_centre(nx - 1, tj) + jitter(rng);
        let heading = (target.y - start.y).atan2(target.x - start.x).to_degrees();
        let mut w = super::world(start, heading, target, self.reach_radius);
        w.obstacles.push(super::arena(xs[nx], ys[ny], 2.0 * self.wall));

        // Doors: the spanning tree's walls, then loops. A wall is (cell, cell), east or north.
        let open = spanning_tree(nx, ny, rng);
        let mut doors = Vec::new();
        let t = self.wall;
        for i in 0..nx {
            for j in 0..ny {
                // The wall east of (i, j), and the one north of it.
                for (east, exists) in [(true, i + 1 < nx), (false, j + 1 < ny)] {
                    if !exists {
                        continue;
                    }
                    let other = if east { (i + 1, j) } else { (i, j + 1) };
                    let door = open.contains(&((i, j), other)) || rng.random::<f64>() < self.loops;
                    let (a, b) = if east {
                        (Point::new(xs[i + 1], ys[j]), Point::new(xs[i + 1], ys[j + 1]))
                    } else {
                        (Point::new(xs[i], ys[j + 1]), Point::new(xs[i + 1], ys[j + 1]))
                    };
                    let len = a.distance(b);
                    let pieces = if door {
                        let width = self.door.draw(rng);
                        let c = rng.random_range(DOOR_MARGIN + width / 2.0..len - DOOR_MARGIN - width / 2.0);
                        doors.push(a.lerp(b, c / len));
                        vec![(0.0, c - width / 2.0), (c + width / 2.0, len)]
                    } else {
                        vec![(0.0, len)]
                    };
                    for (s, e) in pieces {
                        let (p, q) = (a.lerp(b, s / len), a.lerp(b, e / len));
                        let centre = p.lerp(q, 0.5);
                        let size = if east { (t, e - s + t) } else { (e - s + t, t) };
                        w.obstacles.push(Obstacle::Rect { center: centre, size, angle_deg: 0.0 });
                    }
                }
            }
        }

        // Furniture, kept out of the doorways and off the start and the target.
        let keep = |p: Point, r: f64| {
            p.distance(start) > KEEP_CLEAR + r
                && p.distance(target) > KEEP_CLEAR + r
                && doors.iter().all(|d| p.distance(*d) > KEEP_CLEAR + r)
        };
        for i in 0..nx {
            for j in 0..ny {
                let inside = |rng: &mut ChaCha8Rng, margin: f64| {
                    Point::new(
                        rng.random_range(xs[i] + margin..xs[i + 1] - margin),
                        rng.random_range(ys[j] + margin..ys[j + 1] - margin),
                    )
                };
                for _ in 0..self.desks.draw(rng) {
                    let size = (rng.random_range(1.2..1.6), rng.random_range(0.6..0.8));
                    let at = inside(rng, 0.6 + size.0 / 2.0);
                    let angle_deg = if rng.random::<bool>() { 0.0 } else { 90.0 };
                    if keep(at, 0.5 * size.0.hypot(size.1)) {
                        w.obstacles.push(Obstacle::Rect { center: at, size, angle_deg });
                    }
                }
                for _ in 0..self.chairs.draw(rng) {
                    let radius = rng.random_range(0.2..0.25);
                    let at = inside(rng, 0.4 + radius);
                    if keep(at, radius) {
                        w.obstacles.push(Obstacle::Circle { center: at, radius });
                    }
                }
            }
        }
        Ok(w)
    }
}

/// The walls a random depth-first walk over the `nx` × `ny` rooms opens, each as
/// (room, its east or north neighbour).
fn spanning_tree(nx: usize, ny: usize, rng: &mut ChaCha8Rng) -> Vec<((usize, usize), (usize, usize))> {
    let mut seen = vec![vec![false; ny]; nx];
    let mut stack = vec![(0usize, 0usize)];
    seen[0][0] = true;
    let mut open = Vec::new();
    while let Some(&(i, j)) = stack.last() {
        let mut next: Vec<(usize, usize)> =
            [(i.wrapping_sub(1), j), (i + 1, j), (i, j.wrapping_sub(1)), (i, j + 1)]
                .into_iter()
                .filter(|&(a, b)| a < nx && b < ny && !seen[a][b])
                .collect();
        if next.is_empty() {
            stack.pop();
            continue;
        }
        let (a, b) = next.swap_remove(rng.random_range(0..next.len()));
        seen[a][b] = true;
        open.push(if (a, b) > (i, j) { ((i, j), (a, b)) } else { ((a, b), (i, j)) });
        stack.push((a, b));
    }
    open
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench::generate::{Kind, generate};

    #[test]
    fn the_doors_span_every_room() {
        let mut rng = <ChaCha8Rng as rand::SeedableRng>::seed_from_u64(3);
        for (nx, ny) in [(2, 1), (3, 2), (4, 3)] {
            let open = spanning_tree(nx, ny, &mut rng);
            assert_eq!(open.len(), nx * ny - 1, "a tree over the rooms");
            // Every wall joins neighbours, east or north.
            assert!(open.iter().all(|((i, j), (a, b))| (a - i) + (b - j) == 1));
        }
    }

    #[test]
    fn start_and_target_are_rooms_apart_and_the_world_is_solvable() {
        for i in 0..5 {
            let w = generate(&Kind::Office(OfficeParams::default()), 1, i).unwrap();
            // At least three rooms of at least 3 m lie between the left and the right column's.
            let gap = w.target.position(0.0).x - w.robot.position.x;
            assert!(gap > 2.0 * 3.0 - 1.0, "world {i}: {gap:.2} m apart");
            // Solvable, and with a time limit from its optimal path (the generator's rule).
            assert!(w.time_limit >= 60.0);
            assert!(w.obstacles.len() > 4, "walls and doors");
        }
    }
}
