//! What the simulation thread hands the encoder: a buffer of control periods as plain numbers.

use crate::geometry::Point;
use crate::robot::sonar::COUNT;
use crate::telemetry::{Beliefs, Channel};

/// The rule strengths of a batch: a fixed count per period, or none to chart.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(super) enum Strengths {
    /// Nothing published yet.
    #[default]
    Unset,
    /// This many per period, every period.
    PerPeriod(usize),
    /// A controller without strengths, or a changing rule count: no chart for this batch.
    Unusable,
}

/// One buffer of periods.
#[derive(Default)]
pub(super) struct Batch {
    pub times: Vec<f64>,
    pub steps: Vec<i64>,
    /// x, y, heading.
    pub poses: Vec<[f64; 3]>,
    pub sonar: Vec<[f64; COUNT]>,
    pub targets: Vec<[f32; 2]>,
    /// Per period, every mover's position, row-major.
    pub movers: Vec<[f32; 3]>,
    pub mover_count: usize,
    /// Each time series with its own sample times: non-finite values are left out.
    pub series: Vec<(&'static Channel, Vec<f64>, Vec<f64>)>,
    /// Row-major, `Strengths::PerPeriod(n)` values per period.
    pub strengths: Vec<f32>,
    pub rule_count: Strengths,
    /// The navigator's beliefs, in the periods it published them.
    pub beliefs: BeliefRows,
}

/// The beliefs of a batch's periods as flat columns (odometry frame): each list of points is
/// flattened, with its count per row.
#[derive(Default)]
pub(super) struct BeliefRows {
    /// The batch rows that have beliefs.
    pub rows: Vec<usize>,
    /// The believed positions, each labelled with what drives the wheels.
    pub poses: Vec<[f32; 2]>,
    pub doing: Vec<&'static str>,
    pub pose_len: Vec<usize>,
    pub route: Vec<[f32; 2]>,
    pub route_len: Vec<usize>,
    pub targets: Vec<[f32; 2]>,
    pub target_len: Vec<usize>,
    pub subgoals: Vec<[f32; 2]>,
    pub subgoal_len: Vec<usize>,
    /// Each mover's echo and the vector to where it is expected.
    pub movers: Vec<([f32; 2], [f32; 2])>,
    pub mover_len: Vec<usize>,
    /// The rows with a map, the map's cell side, and its obstacle cells.
    pub maps: Vec<(usize, f32, Vec<[f32; 2]>)>,
}

fn f32s(p: Point) -> [f32; 2] {
    [p.x as f32, p.y as f32]
}

impl BeliefRows {
    /// Adds batch row `row`'s beliefs, unless nothing was published; whether it did.
    pub fn push(&mut self, row: usize, b: &Beliefs) -> bool {
        if b.is_empty() {
            return false;
        }
        self.rows.push(row);
        if let Some((at, _)) = b.pose {
            self.poses.push(f32s(at));
            self.doing.push(b.doing);
        }
        self.pose_len.push(b.pose.is_some() as usize);
        self.route.extend(b.route.iter().map(|&p| f32s(p)));
        self.route_len.push(b.route.len());
        self.targets.extend(b.target.map(f32s));
        self.target_len.push(b.target.is_some() as usize);
        self.subgoals.extend(b.subgoal.map(f32s));
        self.subgoal_len.push(b.subgoal.is_some() as usize);
        self.movers.extend(b.movers.iter().map(|&(now, then)| (f32s(now), f32s(then - now))));
        self.mover_len.push(b.movers.len());
        if let Some((cell, cells)) = &b.map {
            self.maps.push((row, *cell as f32, cells.iter().map(|&p| f32s(p)).collect()));
        }
        true
    }
}

impl Batch {
    pub fn len(&self) -> usize {
        self.times.len()
    }

    pub fn push_series(&mut self, channel: &'static Channel, t: f64, v: f64) {
        if !v.is_finite() {
            return;
        }
        // The same channels arrive in the same order every period, so the search is short.
        match self.series.iter_mut().find(|(c, _, _)| c.name == channel.name) {
            Some((_, ts, vs)) => {
                ts.push(t);
                vs.push(v);
            }
            None => self.series.push((channel, vec![t], vec![v])),
        }
    }

    /// Adds one period's strengths (none if the controller published none).
    pub fn push_strengths(&mut self, q: Option<&[f64]>) {
        self.rule_count = match (self.rule_count, q) {
            (Strengths::Unusable, _) | (_, None) => Strengths::Unusable,
            (Strengths::PerPeriod(n), Some(q)) if q.len() != n => Strengths::Unusable,
            (_, Some(q)) => {
                // f32 is plenty for a bar chart and halves the data.
                self.strengths.extend(q.iter().map(|&v| v as f32));
                Strengths::PerPeriod(q.len())
            }
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn beliefs_are_flattened_with_their_counts_per_row() {
        let mut rows = BeliefRows::default();
        let mut b = Beliefs {
            pose: Some((Point::new(1.0, 2.0), 0.5)),
            target: Some(Point::new(5.0, 2.0)),
            doing: "pursuit",
            route: vec![Point::new(1.0, 2.0), Point::new(3.0, 2.0)],
            subgoal: Some(Point::new(1.8, 2.0)),
            map: Some((0.05, vec![Point::new(4.0, 4.0)])),
            movers: vec![(Point::new(2.0, 2.0), Point::new(1.5, 2.0))],
        };
        assert!(rows.push(0, &b));
        b = Beliefs { target: Some(Point::new(6.0, 2.0)), ..Beliefs::default() };
        assert!(rows.push(3, &b));
        assert!(!rows.push(4, &Beliefs::default()));
        assert_eq!(rows.rows, [0, 3], "a period with nothing published is no row");
        assert_eq!((rows.poses.as_slice(), rows.doing.as_slice()), (&[[1.0, 2.0]][..], &["pursuit"][..]));
        assert_eq!(rows.pose_len, [1, 0]);
        assert_eq!(rows.targets, [[5.0, 2.0], [6.0, 2.0]]);
        assert_eq!(rows.target_len, [1, 1]);
        assert_eq!((rows.route.len(), rows.route_len.as_slice()), (2, &[2, 0][..]));
        assert_eq!((rows.subgoals.as_slice(), rows.subgoal_len.as_slice()), (&[[1.8, 2.0]][..], &[1, 0][..]));
        assert_eq!(rows.movers, [([2.0, 2.0], [-0.5, 0.0])], "an arrow from the echo to where it goes");
        assert_eq!(rows.mover_len, [1, 0]);
        assert_eq!(rows.maps, [(0, 0.05, vec![[4.0, 4.0]])], "the map only where published");
    }

    #[test]
    fn strengths_are_charted_only_when_every_period_has_the_same_count() {
        let mut b = Batch::default();
        b.push_strengths(Some(&[0.5, 0.25]));
        b.push_strengths(Some(&[1.0, 0.0]));
        assert_eq!(b.rule_count, Strengths::PerPeriod(2));
        assert_eq!(b.strengths, [0.5, 0.25, 1.0, 0.0]);
        b.push_strengths(Some(&[1.0]));
        assert_eq!(b.rule_count, Strengths::Unusable);
        b.push_strengths(Some(&[1.0, 0.0]));
        assert_eq!(b.rule_count, Strengths::Unusable, "stays unusable for the batch");
        let mut none = Batch::default();
        none.push_strengths(None);
        assert_eq!(none.rule_count, Strengths::Unusable);
    }
}
