//! Perfect mazes (exactly one way between any two cells) by recursive backtracking: a random
//! depth-first walk that knocks down the wall to each unvisited neighbour. The robot starts in
//! one corner cell and the target is in the opposite one. Corridors are at least twice the
//! robot's diameter wide.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::{Count, GenerateError};
use crate::geometry::Point;
use crate::robot::ROBOT_RADIUS;
use crate::world::{Obstacle, World};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
/// Parameters of the maze generator.
pub struct MazeParams {
    /// Cells along x.
    pub cols: Count,
    /// Cells along y.
    pub rows: Count,
    /// Cell pitch, m: a corridor is `cell − wall` wide.
    pub cell: f64,
    /// Wall thickness, m.
    pub wall: f64,
    /// The success radius around the target, m.
    pub reach_radius: f64,
}

impl Default for MazeParams {
    fn default() -> Self {
        MazeParams { cols: Count(5, 8), rows: Count(5, 8), cell: 1.2, wall: 0.1, reach_radius: 0.2 }
    }
}

impl MazeParams {
    fn check(&self) -> Result<(), GenerateError> {
        let bad = |what, why: String| Err(GenerateError::BadParameter { what, why });
        self.cols.check("cols")?;
        self.rows.check("rows")?;
        if self.cols.0 < 2 || self.rows.0 < 2 || self.cols.1 > 100 || self.rows.1 > 100 {
            return bad("cols/rows", "must be between 2 and 100".into());
        }
        let min = 4.0 * ROBOT_RADIUS;
        if !(self.wall.is_finite()
            && self.wall > 0.0
            && self.cell.is_finite()
            && self.cell - self.wall >= min)
        {
            return bad(
                "cell",
                format!("a corridor (cell − wall) must be at least twice the robot's diameter, {min} m"),
            );
        }
        super::check_reach_radius(self.reach_radius)
    }

    pub(super) fn draw(&self, rng: &mut ChaCha8Rng) -> Result<World, GenerateError> {
        self.check()?;
        let (nx, ny) = (self.cols.draw(rng) as usize, self.rows.draw(rng) as usize);
        let walls = carve(nx, ny, rng);
        let c = self.cell;
        let centre = |i: usize, j: usize| Point::new((i as f64 + 0.5) * c, (j as f64 + 0.5) * c);
        // Face the open side of the first cell.
        let heading = if walls.east[0] { 90.0 } else { 0.0 };
        let mut w = super::world(centre(0, 0), heading, centre(nx - 1, ny - 1), self.reach_radius);
        w.obstacles = wall_runs(&walls, nx, ny, c, self.wall);
        Ok(w)
    }
}

/// Which inner walls stand: `east[j * nx + i]` between cell (i, j) and (i + 1, j), `north[…]`
/// between (i, j) and (i, j + 1).
struct Walls {
    east: Vec<bool>,
    north: Vec<bool>,
}

/// Recursive backtracking, with an explicit stack.
fn carve(nx: usize, ny: usize, rng: &mut ChaCha8Rng) -> Walls {
    let mut walls = Walls { east: vec![true; nx * ny], north: vec![true; nx * ny] };
    let mut visited = vec![false; nx * ny];
    let mut stack = vec![0usize];
    visited[0] = true;
    while let Some(&k) = stack.last() {
        let (i, j) = (k % nx, k / nx);
        let mut options: Vec<(usize, char)> = Vec::with_capacity(4);
        if i + 1 < nx && !visited[k + 1] {
            options.push((k + 1, 'e'));
        }
        if i > 0 && !visited[k - 1] {
            options.push((k - 1, 'w'));
        }
        if j + 1 < ny && !visited[k + nx] {
            options.push((k + nx, 'n'));
        }
        if j > 0 && !visited[k - nx] {
            options.push((k - nx, 's'));
        }
        if options.is_empty() {
            stack.pop();
            continue;
        }
        let (next, dir) = options[rng.random_range(0..options.len())];
        match dir {
            'e' => walls.east[k] = false,
            'w' => walls.east[next] = false,
            'n' => walls.north[k] = false,
            _ => walls.north[next] = false,
        }
        visited[next] = true;
        stack.push(next);
    }
    walls
}

/// The standing walls, the outer boundary included, merged into straight runs (one rectangle
/// each), so a maze is tens of obstacles rather than hundreds.
fn wall_runs(walls: &Walls, nx: usize, ny: usize, c: f64, t: f64) -> Vec<Obstacle> {
    let mut out = Vec::new();
    let mut push = |x0: f64, y0: f64, x1: f64, y1: f64| {
        // Each run reaches half a wall past its ends, so corners close.
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        let size = ((x1 - x0).abs() + t, (y1 - y0).abs() + t);
        out.push(Obstacle::Rect { center: Point::new(cx, cy), size, angle_deg: 0.0 });
    };
    // Horizontal lines y = j·c, j = 0..=ny: a segment under cell (i, j) stands when it is the
    // boundary or the north wall of (i, j − 1).
    for j in 0..=ny {
        let stands = |i: usize| j == 0 || j == ny || walls.north[(j - 1) * nx + i];
        let mut i = 0;
        while i < nx {
            if !stands(i) {
                i += 1;
                continue;
            }
            let from = i;
            while i < nx && stands(i) {
                i += 1;
            }
            push(from as f64 * c, j as f64 * c, i as f64 * c, j as f64 * c);
        }
    }
    // Vertical lines x = i·c.
    for i in 0..=nx {
        let stands = |j: usize| i == 0 || i == nx || walls.east[j * nx + i - 1];
        let mut j = 0;
        while j < ny {
            if !stands(j) {
                j += 1;
                continue;
            }
            let from = j;
            while j < ny && stands(j) {
                j += 1;
            }
            push(i as f64 * c, from as f64 * c, i as f64 * c, j as f64 * c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn a_perfect_maze_is_a_spanning_tree() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let (nx, ny) = (9, 6);
        let w = carve(nx, ny, &mut rng);
        // A tree on nx·ny cells has nx·ny − 1 passages.
        let inner_east = (0..nx * ny).filter(|&k| k % nx + 1 < nx && !w.east[k]).count();
        let inner_north = (0..nx * ny).filter(|&k| k / nx + 1 < ny && !w.north[k]).count();
        assert_eq!(inner_east + inner_north, nx * ny - 1);
    }
}
