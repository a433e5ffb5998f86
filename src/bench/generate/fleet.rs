//! Worlds of several robots, each with its own target, that see one another only by sonar:
//! - `swap`: N robots on a circle, each bound for the antipodal point (the test ORCA and CrowdNav
//!   are measured on), in an open walled field;
//! - `corridor`: two groups starting in rooms at either end of a 1.5 m corridor, each bound for
//!   the other room, so they pass each other in it;
//! - `warehouse`: N robots with random starts and goals in the aisles between rows of shelving.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::{GenerateError, Span};
use crate::geometry::Point;
use crate::world::{Motion, Obstacle, RobotEntry, World};

/// Robots' centres stay at least this far apart at the start and at their targets, m.
const SPACING: f64 = 0.8;

fn bad(what: &'static str, why: &str) -> GenerateError {
    GenerateError::BadParameter { what, why: why.into() }
}

fn check_robots(n: u32, low: u32, high: u32) -> Result<(), GenerateError> {
    if (low..=high).contains(&n) {
        Ok(())
    } else {
        Err(GenerateError::BadParameter { what: "robots", why: format!("must be between {low} and {high}") })
    }
}

/// A world of `robots` (their names `r0`, `r1`…), each facing its target.
fn fleet_world(robots: Vec<(Point, Point)>, reach_radius: f64) -> World {
    let entries: Vec<RobotEntry> = robots
        .into_iter()
        .enumerate()
        .map(|(i, (start, target))| RobotEntry {
            name: format!("r{i}"),
            position: start,
            heading_deg: (target - start).angle().to_degrees(),
            target: Motion::Fixed(target),
            controller: None,
            controller_config: None,
        })
        .collect();
    let first = &entries[0];
    let mut w = super::world(first.position, first.heading_deg, first.position, reach_radius);
    w.target = first.target.clone();
    w.robots = entries;
    w
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
/// Parameters of the swap generator.
pub struct SwapParams {
    /// Robots on the circle (2 to 12).
    pub robots: u32,
    /// The circle's radius, m.
    pub radius: Span,
    /// How far each robot's place on the circle is turned at random from even spacing, degrees.
    pub jitter_deg: f64,
    /// The success radius around each target, m.
    pub reach_radius: f64,
}

impl Default for SwapParams {
    fn default() -> Self {
        SwapParams { robots: 4, radius: Span(3.0, 3.5), jitter_deg: 5.0, reach_radius: 0.2 }
    }
}

impl SwapParams {
    pub(super) fn draw(&self, rng: &mut ChaCha8Rng) -> Result<World, GenerateError> {
        check_robots(self.robots, 2, 12)?;
        self.radius.check("radius")?;
        if self.radius.0 < 1.0 || self.radius.1 > 50.0 {
            return Err(bad("radius", "must be between 1 and 50 m"));
        }
        if !(self.jitter_deg.is_finite() && (0.0..=30.0).contains(&self.jitter_deg)) {
            return Err(bad("jitter_deg", "must be between 0 and 30 degrees"));
        }
        super::check_reach_radius(self.reach_radius)?;
        let r = self.radius.draw(rng);
        let n = self.robots as usize;
        let turn = rng.random_range(0.0..std::f64::consts::TAU);
        let centre = Point::new(r + 1.5, r + 1.5);
        let robots = (0..n)
            .map(|i| {
                let jitter = rng.random_range(-self.jitter_deg..=self.jitter_deg).to_radians();
                let a = turn + std::f64::consts::TAU * i as f64 / n as f64 + jitter;
                let at = |a: f64| centre + Point::from_angle(a) * r;
                (at(a), at(a + std::f64::consts::PI))
            })
            .collect();
        let mut w = fleet_world(robots, self.reach_radius);
        let side = 2.0 * r + 3.0;
        w.obstacles.push(super::arena(side, side, 0.2));
        Ok(w)
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
/// Parameters of the corridor generator.
pub struct CorridorParams {
    /// Robots in each group (1 to 6).
    pub per_side: u32,
    /// The corridor's width, m.
    pub width: Span,
    /// The corridor's length, m.
    pub length: Span,
    /// The side of the square room at each end, m.
    pub room: f64,
    /// The success radius around each target, m.
    pub reach_radius: f64,
}

impl Default for CorridorParams {
    fn default() -> Self {
        CorridorParams {
            per_side: 3,
            width: Span(1.5, 1.5),
            length: Span(6.0, 8.0),
            room: 3.5,
            reach_radius: 0.2,
        }
    }
}

impl CorridorParams {
    pub(super) fn draw(&self, rng: &mut ChaCha8Rng) -> Result<World, GenerateError> {
        check_robots(self.per_side, 1, 6)?;
        self.width.check("width")?;
        self.length.check("length")?;
        if self.width.0 < 0.6 {
            return Err(bad("width", "must be at least 0.6 m"));
        }
        if !(self.room.is_finite() && (2.5..=20.0).contains(&self.room)) {
            return Err(bad("room", "must be between 2.5 and 20 m"));
        }
        if self.width.1 > self.room - 0.5 {
            return Err(bad("width", "must be at least 0.5 m narrower than the rooms"));
        }
        if self.length.0 < 1.0 || self.length.1 > 100.0 {
            return Err(bad("length", "must be between 1 and 100 m"));
        }
        super::check_reach_radius(self.reach_radius)?;
        let (width, length, room) = (self.width.draw(rng), self.length.draw(rng), self.room);
        let total = 2.0 * room + length;
        let (y0, y1) = (room / 2.0 - width / 2.0, room / 2.0 + width / 2.0);
        // The outline: the left room, the corridor along its top and bottom walls, the right room.
        let outline = vec![
            Point::new(0.0, 0.0),
            Point::new(room, 0.0),
            Point::new(room, y0),
            Point::new(room + length, y0),
            Point::new(room + length, 0.0),
            Point::new(total, 0.0),
            Point::new(total, room),
            Point::new(room + length, room),
            Point::new(room + length, y1),
            Point::new(room, y1),
            Point::new(room, room),
            Point::new(0.0, room),
            Point::new(0.0, 0.0),
        ];
        // Each group on a grid in its room (columns 0.9 m apart, rows across the room), bound for
        // the mirror place in the other room.
        let spots = |n: u32, rng: &mut ChaCha8Rng| -> Vec<Point> {
            let rows = (room - 1.0) / SPACING;
            let rows = (rows.floor() as u32).clamp(1, 4);
            (0..n)
                .map(|k| {
                    let (col, row) = (k / rows, k % rows);
                    let y =
                        0.5 + (room - 1.0) * (row as f64 + 0.5) / rows as f64 + rng.random_range(-0.05..0.05);
                    Point::new(room - 0.6 - col as f64 * 0.9, y)
                })
                .collect()
        };
        let mirror = |p: Point| Point::new(total - p.x, p.y);
        let left = spots(self.per_side, rng);
        let right = spots(self.per_side, rng);
        if left.iter().any(|p| p.x < 0.5) {
            return Err(bad("per_side", "more robots than the rooms hold"));
        }
        let robots =
            left.iter().map(|&p| (p, mirror(p))).chain(right.iter().map(|&p| (mirror(p), p))).collect();
        let mut w = fleet_world(robots, self.reach_radius);
        w.obstacles.push(Obstacle::Polyline { points: outline, thickness: 0.1 });
        Ok(w)
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
/// Parameters of the warehouse generator.
pub struct WarehouseParams {
    /// Robots (2 to 16).
    pub robots: u32,
    /// Rows of shelving.
    pub shelf_rows: u32,
    /// Shelf blocks per row.
    pub shelf_blocks: u32,
    /// A shelf block's length, m.
    pub shelf_length: Span,
    /// A shelf's depth, m.
    pub shelf_depth: f64,
    /// Aisle width between rows and between blocks, m.
    pub aisle: Span,
    /// The success radius around each target, m.
    pub reach_radius: f64,
}

impl Default for WarehouseParams {
    fn default() -> Self {
        WarehouseParams {
            robots: 10,
            shelf_rows: 4,
            shelf_blocks: 3,
            shelf_length: Span(2.5, 4.0),
            shelf_depth: 0.8,
            aisle: Span(1.2, 2.0),
            reach_radius: 0.2,
        }
    }
}

impl WarehouseParams {
    pub(super) fn draw(&self, rng: &mut ChaCha8Rng) -> Result<World, GenerateError> {
        check_robots(self.robots, 2, 16)?;
        if !(1..=10).contains(&self.shelf_rows) || !(1..=10).contains(&self.shelf_blocks) {
            return Err(bad("shelf_rows", "rows and blocks must be between 1 and 10"));
        }
        self.shelf_length.check("shelf_length")?;
        self.aisle.check("aisle")?;
        if self.aisle.0 < 0.6 {
            return Err(bad("aisle", "must be at least 0.6 m"));
        }
        if self.shelf_length.0 <= 0.0 || !(self.shelf_depth > 0.0 && self.shelf_depth <= 5.0) {
            return Err(bad("shelf_length", "shelves need a positive length and a depth up to 5 m"));
        }
        super::check_reach_radius(self.reach_radius)?;
        // Rows along x, each of blocks with cross aisles between them; an aisle all round.
        let aisles_y: Vec<f64> = (0..=self.shelf_rows).map(|_| self.aisle.draw(rng)).collect();
        let aisles_x: Vec<f64> = (0..=self.shelf_blocks).map(|_| self.aisle.draw(rng)).collect();
        let lengths: Vec<f64> = (0..self.shelf_blocks).map(|_| self.shelf_length.draw(rng)).collect();
        let width = aisles_x.iter().sum::<f64>() + lengths.iter().sum::<f64>();
        let height = aisles_y.iter().sum::<f64>() + self.shelf_rows as f64 * self.shelf_depth;
        let mut shelves = Vec::new();
        let mut y = aisles_y[0];
        for row in 0..self.shelf_rows as usize {
            let mut x = aisles_x[0];
            for (block, len) in lengths.iter().enumerate() {
                shelves.push(Obstacle::Rect {
                    center: Point::new(x + len / 2.0, y + self.shelf_depth / 2.0),
                    size: (*len, self.shelf_depth),
                    angle_deg: 0.0,
                });
                x += len + aisles_x[block + 1];
            }
            y += self.shelf_depth + aisles_y[row + 1];
        }
        // Starts and goals: random points in the aisles, 0.3 m clear of the shelves and apart.
        let clear_of_shelves = |p: Point| {
            shelves.iter().all(|o| match o {
                Obstacle::Rect { center, size: (w, h), .. } => {
                    (p.x - center.x).abs() >= w / 2.0 + 0.3 || (p.y - center.y).abs() >= h / 2.0 + 0.3
                }
                _ => true,
            })
        };
        let mut points: Vec<Point> = Vec::new();
        let pick = |rng: &mut ChaCha8Rng, taken: &[Point]| -> Option<Point> {
            (0..500).find_map(|_| {
                let p = Point::new(rng.random_range(0.4..width - 0.4), rng.random_range(0.4..height - 0.4));
                (clear_of_shelves(p) && taken.iter().all(|q| q.distance(p) >= SPACING)).then_some(p)
            })
        };
        let n = self.robots as usize;
        for _ in 0..n {
            let p =
                pick(rng, &points).ok_or_else(|| bad("robots", "the aisles do not hold this many robots"))?;
            points.push(p);
        }
        let mut goals: Vec<Point> = Vec::new();
        for start in points.clone() {
            // Goals at least a third of the floor's diagonal from the start, so every robot
            // crosses the warehouse.
            let far = width.hypot(height) / 3.0;
            let goal = (0..50)
                .find_map(|_| pick(rng, &goals).filter(|g| g.distance(start) >= far))
                .ok_or_else(|| bad("robots", "no goal far enough in the aisles"))?;
            goals.push(goal);
        }
        let mut w = fleet_world(points.into_iter().zip(goals).collect(), self.reach_radius);
        w.obstacles.push(super::arena(width, height, 0.2));
        w.obstacles.extend(shelves);
        Ok(w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn a_swap_puts_each_target_opposite_its_start() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let p = SwapParams { robots: 8, ..SwapParams::default() };
        let w = p.draw(&mut rng).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(w.robots.len(), 8);
        for e in &w.robots {
            let Motion::Fixed(t) = e.target else { panic!("a swap's targets are fixed") };
            let d = e.position.distance(t);
            assert!((6.0..=7.0).contains(&d), "{}: start and target {d} m apart, not a diameter", e.name);
        }
        assert!(w.validate().is_ok());
        assert!(SwapParams { robots: 13, ..SwapParams::default() }.draw(&mut rng).is_err());
    }

    #[test]
    fn corridor_groups_start_in_opposite_rooms() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let w = CorridorParams::default().draw(&mut rng).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(w.robots.len(), 6);
        let room = CorridorParams::default().room;
        for (i, e) in w.robots.iter().enumerate() {
            let Motion::Fixed(t) = e.target else { panic!("fixed targets") };
            let (from_left, to_right) = (e.position.x < room, t.x > room);
            assert_eq!(from_left, i < 3, "{}: group by start", e.name);
            assert_eq!(from_left, to_right, "{}: bound for the other room", e.name);
        }
        assert!(w.validate().is_ok());
    }

    #[test]
    fn warehouse_robots_start_and_end_apart_in_the_aisles() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let w = WarehouseParams::default().draw(&mut rng).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(w.robots.len(), 10);
        assert_eq!(w.obstacles.len(), 1 + 4 * 3);
        for (i, a) in w.robots.iter().enumerate() {
            for b in &w.robots[..i] {
                assert!(a.position.distance(b.position) >= SPACING);
            }
        }
        assert!(w.validate().is_ok());
    }
}
