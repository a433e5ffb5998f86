//! `render_mode="rgb_array"`: a raster of the world as it is now, from the simulation's own
//! colliders (so movers are where they are), with the robot, its heading, its path and the target.

use neurofuzzy_nav::geometry::Point;
use neurofuzzy_nav::robot::ROBOT_RADIUS;
use neurofuzzy_nav::sim::Simulation;
use rapier2d::prelude::*;

const BACKGROUND: [u8; 3] = [255, 255, 255];
const OBSTACLE: [u8; 3] = [90, 90, 90];
const ROBOT: [u8; 3] = [31, 119, 180];
const HEADING: [u8; 3] = [255, 255, 255];
const TARGET: [u8; 3] = [44, 160, 44];
const TRAIL: [u8; 3] = [255, 127, 14];

/// An image `size` pixels on its longer side, rows top (largest y) first, RGB.
pub struct Raster {
    /// Height, pixels.
    pub height: usize,
    /// Width, pixels.
    pub width: usize,
    /// `height × width × 3` bytes.
    pub pixels: Vec<u8>,
}

struct Frame {
    min: Point,
    scale: f64,
    width: usize,
    height: usize,
}

impl Frame {
    /// The world point at a pixel's centre.
    fn point(&self, col: usize, row: usize) -> Point {
        Point::new(
            self.min.x + (col as f64 + 0.5) / self.scale,
            self.min.y + (self.height as f64 - row as f64 - 0.5) / self.scale,
        )
    }
    /// The pixel range covering the box `[lo, hi]`.
    fn cols_rows(&self, lo: Point, hi: Point) -> (std::ops::Range<usize>, std::ops::Range<usize>) {
        let col = |x: f64| (((x - self.min.x) * self.scale).floor().max(0.0) as usize).min(self.width);
        let row = |y: f64| {
            ((self.height as f64 - (y - self.min.y) * self.scale).floor().max(0.0) as usize).min(self.height)
        };
        (col(lo.x)..(col(hi.x) + 1).min(self.width), row(hi.y)..(row(lo.y) + 1).min(self.height))
    }
}

/// Draws the simulation's world, the robot and `trail`.
pub fn render(sim: &Simulation, trail: &[Point], size: usize) -> Raster {
    let physics = sim.physics();
    let robot = sim.robot();
    let target = sim.target_position();
    // The frame: every collider, the robot and the target, with a margin.
    let (mut lo, mut hi) = (robot.position, robot.position);
    let mut grow = |p: Point| {
        lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
    };
    grow(target);
    for (_, c) in physics.colliders.iter() {
        let b = c.compute_aabb();
        grow(Point::new(b.mins.x as f64, b.mins.y as f64));
        grow(Point::new(b.maxs.x as f64, b.maxs.y as f64));
    }
    let margin = 0.3;
    let (lo, hi) = (Point::new(lo.x - margin, lo.y - margin), Point::new(hi.x + margin, hi.y + margin));
    let span = (hi.x - lo.x).max(hi.y - lo.y);
    let scale = size.max(16) as f64 / span;
    let width = (((hi.x - lo.x) * scale).round() as usize).max(1);
    let height = (((hi.y - lo.y) * scale).round() as usize).max(1);
    let frame = Frame { min: lo, scale, width, height };
    let mut pixels = BACKGROUND.repeat(width * height);
    let mut put = |col: usize, row: usize, colour: [u8; 3]| {
        let i = 3 * (row * width + col);
        pixels[i..i + 3].copy_from_slice(&colour);
    };
    for (_, c) in physics.colliders.iter() {
        if c.is_sensor() {
            continue;
        }
        let b = c.compute_aabb();
        let (cols, rows) = frame.cols_rows(
            Point::new(b.mins.x as f64, b.mins.y as f64),
            Point::new(b.maxs.x as f64, b.maxs.y as f64),
        );
        for row in rows {
            for col in cols.clone() {
                let p = frame.point(col, row);
                if c.shape().contains_point(c.position(), Vector::new(p.x as Real, p.y as Real)) {
                    put(col, row, OBSTACLE);
                }
            }
        }
    }
    let mut disc = |centre: Point, radius: f64, colour: [u8; 3], least: f64| {
        let r = radius.max(least / scale);
        let (cols, rows) =
            frame.cols_rows(Point::new(centre.x - r, centre.y - r), Point::new(centre.x + r, centre.y + r));
        for row in rows {
            for col in cols.clone() {
                if frame.point(col, row).distance(centre) <= r {
                    put(col, row, colour);
                }
            }
        }
    };
    for p in trail {
        disc(*p, 0.0, TRAIL, 1.0);
    }
    disc(target, sim.world().reach_radius, TARGET, 1.5);
    disc(robot.position, ROBOT_RADIUS, ROBOT, 2.5);
    let mut dot = |p: Point, colour: [u8; 3]| disc(p, 0.0, colour, 0.5);
    for k in 1..=4 {
        let d = ROBOT_RADIUS * k as f64 / 5.0;
        let (s, c) = robot.heading.sin_cos();
        dot(Point::new(robot.position.x + d * c, robot.position.y + d * s), HEADING);
    }
    Raster { height, width, pixels }
}
