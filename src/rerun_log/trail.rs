//! A growing path drawn with two entities however long the run: `…/recent`, the last
//! [`TRAIL_PIECE`] samples at most, re-sent every [`TRAIL_EVERY`] samples; and `…/past`, the path
//! before it, re-sent each time `recent` fills up and starts again where it ended. `past` keeps
//! a point every [`PAST_SPACING`] m and is thinned to at most [`PAST_POINTS`] when sent, so the
//! data stays linear in the run's length and the entity count does not grow with it.

/// Samples (control periods) in the recent piece.
pub const TRAIL_PIECE: usize = 100;
/// The recent piece is re-sent every this many samples.
pub const TRAIL_EVERY: usize = 10;
/// Spacing of the points kept for the past piece, m.
pub const PAST_SPACING: f32 = 0.01;
/// Most points sent for the past piece.
pub const PAST_POINTS: usize = 4000;

/// One row to send: the sample index it belongs to and the strip.
pub(super) type Row = (usize, Vec<[f32; 2]>);

#[derive(Default)]
pub(super) struct Trail {
    recent: Vec<[f32; 2]>,
    past: Vec<[f32; 2]>,
}

/// What a batch of samples makes a trail send.
#[derive(Default)]
pub(super) struct TrailRows {
    pub recent: Vec<Row>,
    pub past: Vec<Row>,
}

impl Trail {
    /// Adds a batch's samples; each row is tagged with the index of its sample in `points`.
    pub fn extend(&mut self, points: &[[f32; 2]]) -> TrailRows {
        let mut rows = TrailRows::default();
        for (i, &p) in points.iter().enumerate() {
            if self.recent.len() == TRAIL_PIECE {
                // Roll over: the full piece joins the past, and the new one starts at its end.
                let full = std::mem::take(&mut self.recent);
                for &q in &full {
                    self.keep_past(q);
                }
                self.recent = vec![*full.last().unwrap_or(&p)];
                rows.past.push((i, thinned(&self.past)));
            }
            self.recent.push(p);
            if self.recent.len() % TRAIL_EVERY == 1 || self.recent.len() == TRAIL_PIECE {
                rows.recent.push((i, self.recent.clone()));
            }
        }
        rows
    }

    fn keep_past(&mut self, p: [f32; 2]) {
        let far = |q: &[f32; 2]| (q[0] - p[0]).hypot(q[1] - p[1]) >= PAST_SPACING;
        if self.past.last().is_none_or(far) {
            self.past.push(p);
        }
    }
}

/// At most [`PAST_POINTS`] of `points`, evenly, with the last one.
fn thinned(points: &[[f32; 2]]) -> Vec<[f32; 2]> {
    if points.len() <= PAST_POINTS {
        return points.to_vec();
    }
    let step = points.len().div_ceil(PAST_POINTS);
    let mut out: Vec<[f32; 2]> = points.iter().step_by(step).copied().collect();
    if let Some(&last) = points.last() {
        out.push(last);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_pieces_cover_the_whole_path_however_long() {
        let mut t = Trail::default();
        let path: Vec<[f32; 2]> = (0..1000).map(|i| [i as f32 * 0.02, 0.0]).collect();
        let rows = t.extend(&path);
        // The recent piece is re-sent every 10th sample of a piece, and when full.
        assert!((100..=120).contains(&rows.recent.len()), "{}", rows.recent.len());
        assert!(rows.recent.iter().all(|(_, strip)| strip.len() <= TRAIL_PIECE));
        // Each roll-over re-sends the past: the whole path before the sample that rolled it,
        // every point kept (2 cm apart).
        assert_eq!(rows.past.len(), 10);
        for (i, strip) in &rows.past {
            assert_eq!(strip.first(), Some(&path[0]));
            assert_eq!(strip.last(), Some(&path[i - 1]), "the past ends where the recent piece begins");
            assert_eq!(strip.len(), *i);
        }
        assert!(thinned(&vec![[0.0, 0.0]; 10_000]).len() <= PAST_POINTS + 1);
    }
}
