//! Cellular-automaton clutter like BARN's: a field of `cols` × `rows` cells in a walled corridor,
//! each cell filled at random with probability `fill`, then smoothed `passes` times (a cell
//! becomes filled when at least 5 of its 8 neighbours are, empty when at most 1 is; cells
//! outside the field count as empty). Every filled cell is a cylinder of the cell's diameter.
//!
//! Layout (BARN's, turned so the robot drives along +x): the robot starts at the origin facing
//! the field, which begins 2 m ahead; the target is 3.5 m beyond the field; walls run along
//! both sides of the corridor and close it 3 m behind the start.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use super::{Count, GenerateError, Span};
use crate::geometry::Point;
use crate::world::{Obstacle, World};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
/// Parameters of the clutter generator (BARN's by default).
pub struct ClutterParams {
    /// Cells across the corridor.
    pub cols: u32,
    /// Cells along the corridor.
    pub rows: u32,
    /// Cell size, m (BARN: 0.15).
    pub cell: f64,
    /// Probability that a cell starts filled (BARN: 0.15 to 0.30).
    pub fill: Span,
    /// Smoothing passes (BARN: 2 to 4).
    pub passes: Count,
    /// The success radius around the target, m (BARN: 1).
    pub reach_radius: f64,
}

impl Default for ClutterParams {
    fn default() -> Self {
        ClutterParams {
            cols: 30,
            rows: 30,
            cell: 0.15,
            fill: Span(0.15, 0.30),
            passes: Count(2, 4),
            reach_radius: 1.0,
        }
    }
}

/// Distance from the start to the field, and from the field to the target, m (BARN's).
const FIELD_AHEAD: f64 = 2.0;
const TARGET_BEYOND: f64 = 3.5;
const WALL_BEHIND: f64 = 3.0;

impl ClutterParams {
    fn check(&self) -> Result<(), GenerateError> {
        let bad = |what, why: &str| Err(GenerateError::BadParameter { what, why: why.into() });
        if !(1..=200).contains(&self.cols) || !(1..=200).contains(&self.rows) {
            return bad("cols/rows", "must be between 1 and 200");
        }
        if !(self.cell.is_finite() && (0.02..=2.0).contains(&self.cell)) {
            return bad("cell", "must be between 0.02 and 2 m");
        }
        super::check_reach_radius(self.reach_radius)?;
        self.fill.check("fill")?;
        if !(0.0..=1.0).contains(&self.fill.0) || !(0.0..=1.0).contains(&self.fill.1) {
            return bad("fill", "must lie between 0 and 1");
        }
        self.passes.check("passes")
    }

    pub(super) fn draw(&self, rng: &mut ChaCha8Rng) -> Result<World, GenerateError> {
        self.check()?;
        let (cols, rows) = (self.cols as usize, self.rows as usize);
        let fill = self.fill.draw(rng);
        let mut cells: Vec<bool> = (0..cols * rows).map(|_| rng.random::<f64>() < fill).collect();
        for _ in 0..self.passes.draw(rng) {
            cells = smooth(&cells, cols, rows);
        }
        let (c, width, length) = (self.cell, cols as f64 * self.cell, rows as f64 * self.cell);
        let target = Point::new(FIELD_AHEAD + length + TARGET_BEYOND, 0.0);
        let mut w = super::world(Point::new(0.0, 0.0), 0.0, target, self.reach_radius);
        for (k, _) in cells.iter().enumerate().filter(|(_, f)| **f) {
            let (i, j) = (k % cols, k / cols);
            let center = Point::new(FIELD_AHEAD + (j as f64 + 0.5) * c, -width / 2.0 + (i as f64 + 0.5) * c);
            w.obstacles.push(Obstacle::Circle { center, radius: c / 2.0 });
        }
        // Side walls from behind the start to the end of the field, and the back wall.
        let (x0, x1) = (-WALL_BEHIND, FIELD_AHEAD + length);
        for side in [-1.0, 1.0] {
            w.obstacles.push(Obstacle::Rect {
                center: Point::new((x0 + x1) / 2.0, side * (width / 2.0 + c / 2.0)),
                size: (x1 - x0, c),
                angle_deg: 0.0,
            });
        }
        w.obstacles.push(Obstacle::Rect {
            center: Point::new(x0 - c / 2.0, 0.0),
            size: (c, width + 2.0 * c),
            angle_deg: 0.0,
        });
        Ok(w)
    }
}

/// One pass of the 5-of-8 / 1-of-8 rule.
fn smooth(cells: &[bool], cols: usize, rows: usize) -> Vec<bool> {
    let filled = |i: i64, j: i64| {
        i >= 0
            && j >= 0
            && (i as usize) < cols
            && (j as usize) < rows
            && cells[j as usize * cols + i as usize]
    };
    (0..cols * rows)
        .map(|k| {
            let (i, j) = ((k % cols) as i64, (k / cols) as i64);
            let n = (-1..=1)
                .flat_map(|dj| (-1..=1).map(move |di| (di, dj)))
                .filter(|&(di, dj)| (di, dj) != (0, 0) && filled(i + di, j + dj))
                .count();
            if n >= 5 {
                true
            } else if n <= 1 {
                false
            } else {
                cells[k]
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smoothing_follows_the_five_and_one_rule() {
        // A lone cell empties (0 neighbours); a cell with 5 filled neighbours fills.
        #[rustfmt::skip]
        let cells = [
            true,  true,  true,  false, false,
            true,  false, false, false, false,
            true,  false, false, false, true,
        ].to_vec();
        let s = smooth(&cells, 5, 3);
        assert!(!s[14], "isolated cell emptied");
        assert!(s[6], "cell (1, 1) has 5 filled neighbours");
        assert!(s[0], "corner (0, 0) has 2 neighbours: unchanged");
        assert!(!s[7], "cell (2, 1) has 2 neighbours: unchanged (empty)");
    }
}
