//! What the simulation thread hands the encoder: a buffer of control periods as plain numbers.

use crate::robot::sonar::COUNT;
use crate::telemetry::Channel;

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
