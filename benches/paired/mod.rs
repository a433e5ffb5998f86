//! Paired rounds: two measurements alternated on the same machine, compared by the median of
//! their per-round ratios. This machine's speed drifts more between minutes than the differences
//! measured, which separate criterion groups cannot see; both runs of a round share the drift.

/// Medians over the rounds.
pub struct Paired {
    pub a: f64,
    pub b: f64,
    /// Median of the per-round `a / b`.
    pub ratio: f64,
}

pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// `rounds` rounds; each builds fresh state with `setup`, then times `a` and `b` on it (each
/// returns its own measurement), `a` first in even rounds and `b` first in odd ones.
pub fn paired<S>(
    rounds: usize,
    mut setup: impl FnMut() -> S,
    mut a: impl FnMut(&mut S) -> f64,
    mut b: impl FnMut(&mut S) -> f64,
) -> Paired {
    let (mut xs, mut ys, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
    for round in 0..rounds {
        let mut state = setup();
        let (x, y) = if round % 2 == 0 {
            let x = a(&mut state);
            (x, b(&mut state))
        } else {
            let y = b(&mut state);
            (a(&mut state), y)
        };
        xs.push(x);
        ys.push(y);
        ratios.push(x / y);
    }
    Paired { a: median(xs), b: median(ys), ratio: median(ratios) }
}
