//! Goal distances: what the route's earlier searches found of each place's distance to the goal
//! disc, kept to inform the next search (Adaptive A*, Koenig & Likhachev 2005).
//!
//! Why: in a room whose door lies behind the robot a plan searches the whole room before it
//! finds the door, and the route plans again every second and whenever an echo lands on its way
//! (in offices the searches were about three quarters of a robust run's instructions). A
//! search's expanded cells learn the way's cost less their own from the start: a lower bound of
//! their distance to the goal while the goal stays and the map's obstacles only grow, since the
//! robot's moving start does not enter it. The next search takes the larger of that and the
//! straight line as its heuristic and goes to the door without flooding the room again.
//!
//! The map is not monotone: echoes fade, free readings carve cells, and a mover's echoes pass.
//! A learned distance is therefore kept for `keep_for` seconds and then falls back to the
//! straight line; a disc of another size or a cleared map forgets everything. The goal is where
//! the odometry puts the target, which moves a little from period to period (and a moving target
//! more): a distance learned is lowered by how far the goal has moved since, which keeps it a
//! bound (a point's distance to the disc changes by no more than the disc's centre moved). The
//! values are held on the echo map's lattice (a planning grid's cells are offset from it by up to
//! a cell), less a cell's diagonal, so a value is a bound anywhere in its cell.

use crate::geometry::Point;

/// Learned distances to one goal disc, for one inflation of the map.
#[derive(Clone, Debug, Default)]
pub struct GoalDistances {
    /// How long a learned distance is used, s.
    keep_for: f64,
    /// The lattice: lower-left corner, cell size, cells a side.
    origin: Point,
    cell: f64,
    side: usize,
    /// The goal disc the distances lead into, and how far its centre has moved in all, m.
    goal: Option<(Point, f64)>,
    moved: f64,
    /// Each cell's learned distance plus how far the goal had moved when it was learned, m
    /// (0: none), and when it was learned, s.
    distance: Vec<f64>,
    learned_at: Vec<f64>,
}

impl GoalDistances {
    /// Distances on the lattice of `side` × `side` cells of `cell` m from `origin`, each used for
    /// `keep_for` s after it was learned.
    pub fn new(keep_for: f64, origin: Point, cell: f64, side: usize) -> Self {
        GoalDistances { keep_for, origin, cell, side, ..Default::default() }
    }

    /// Whether the lattice is this one.
    pub fn is_on(&self, origin: Point, cell: f64, side: usize) -> bool {
        (self.origin, self.cell, self.side) == (origin, cell, side)
    }

    /// Readies the distances for a search into the disc of `radius` round `target`: those
    /// learned for a disc of another radius are forgotten, and those for a disc that has moved
    /// lowered by how far it moved.
    pub fn aim(&mut self, target: Point, radius: f64) {
        match self.goal {
            Some((at, r)) if r == radius => self.moved += at.distance(target),
            _ => self.forget(),
        }
        self.goal = Some((target, radius));
    }

    /// Forgets every learned distance.
    pub fn forget(&mut self) {
        // Zeroed allocations are the system's zero pages: only the cells a search touches cost.
        self.distance = Vec::new();
        self.learned_at = Vec::new();
        self.moved = 0.0;
    }

    fn index(&self, p: Point) -> Option<usize> {
        let (i, j) = ((p.x - self.origin.x) / self.cell, (p.y - self.origin.y) / self.cell);
        let inside = i >= 0.0 && j >= 0.0 && (i as usize) < self.side && (j as usize) < self.side;
        inside.then(|| j as usize * self.side + i as usize)
    }

    /// The distance learned for `p` and still in use at `now`, m (0 if none).
    pub fn at(&self, p: Point, now: f64) -> f64 {
        match self.index(p) {
            Some(k) if k < self.distance.len() && now - self.learned_at[k] <= self.keep_for => {
                (self.distance[k] - self.moved).max(0.0)
            }
            _ => 0.0,
        }
    }

    /// Takes what a search found at `now`: each place with its distance to the disc along the
    /// way found (a larger one than a value still in use replaces it).
    pub fn learn(&mut self, found: impl IntoIterator<Item = (Point, f64)>, now: f64) {
        if self.distance.is_empty() {
            self.distance = vec![0.0; self.side * self.side];
            self.learned_at = vec![0.0; self.side * self.side];
        }
        let slack = self.cell * std::f64::consts::SQRT_2;
        for (p, d) in found {
            let Some(k) = self.index(p) else { continue };
            let d = d - slack + self.moved;
            if d > self.moved && (d > self.distance[k] || now - self.learned_at[k] > self.keep_for) {
                (self.distance[k], self.learned_at[k]) = (d, now);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_distance_is_used_until_it_expires_or_the_goal_changes() {
        let mut d = GoalDistances::new(5.0, Point::new(-10.0, -10.0), 0.05, 400);
        let (target, p) = (Point::new(3.0, 0.0), Point::new(1.02, 0.51));
        d.aim(target, 0.1);
        assert_eq!(d.at(p, 0.0), 0.0, "nothing learned yet");
        d.learn([(p, 4.0)], 1.0);
        let kept = 4.0 - 0.05 * std::f64::consts::SQRT_2;
        assert_eq!(d.at(p, 1.0), kept);
        // Anywhere in the same cell of the lattice, less its diagonal: a bound in the whole cell.
        assert_eq!(d.at(Point::new(1.049, 0.501), 3.0), kept);
        assert_eq!(d.at(Point::new(1.051, 0.51), 3.0), 0.0, "the next cell learned nothing");
        // A smaller value does not replace a larger one in use; a larger one does.
        d.learn([(p, 3.0)], 2.0);
        assert_eq!(d.at(p, 2.0), kept);
        d.learn([(p, 5.0)], 2.0);
        assert!(d.at(p, 2.0) > kept);
        // Exit: 5 s after it was learned it is the straight line's again, and a value learned
        // then replaces it even if smaller.
        assert!(d.at(p, 7.0) > 0.0);
        assert_eq!(d.at(p, 7.01), 0.0);
        d.learn([(p, 3.0)], 8.0);
        assert_eq!(d.at(p, 8.0), 3.0 - 0.05 * std::f64::consts::SQRT_2);
        // The same disc keeps it; a disc moved 0.5 m lowers it by as much (and what is learned
        // then is not lowered by the move before it); another radius forgets it, and off the
        // lattice nothing is kept.
        let was = d.at(p, 8.0);
        d.aim(target, 0.1);
        assert_eq!(d.at(p, 8.0), was);
        d.aim(Point::new(3.0, 0.5), 0.1);
        assert!((d.at(p, 8.0) - (was - 0.5)).abs() < 1e-12);
        let q = Point::new(0.0, 1.0);
        d.learn([(q, 4.0)], 8.0);
        assert!((d.at(q, 8.0) - kept).abs() < 1e-12);
        d.aim(Point::new(3.0, 5.0), 0.1);
        assert_eq!(d.at(p, 8.0), 0.0, "moved farther than the distance");
        d.learn([(p, 4.0), (Point::new(20.0, 0.0), 4.0)], 9.0);
        d.aim(Point::new(3.0, 5.0), 0.2);
        assert_eq!(d.at(p, 9.0), 0.0);
        assert_eq!(d.at(Point::new(20.0, 0.0), 9.0), 0.0);
    }
}
