//! LMS tuning of the 21 centres (eqs 9–11, Fig 5): a gradient step after every sample, epochs
//! over a recorded dataset until the criterion falls below a tolerance or an epoch limit.
//!
//! The centres keep their physical meaning: after every step they are projected back onto the
//! orderings NEAR < FAR (each distance), LEFT < CENTER < RIGHT, SLOW < FAST and, per wheel,
//! NB < NS < Z < PS < PB, with a minimum gap between neighbours ([`CentreOrder`]).

use crate::fuzzy::Accel;
use crate::fuzzy::terms::{INPUT_QUANTITY, INPUT_TERMS, Quantity, TUNABLE, ascending_terms, output_index};
use crate::fuzzy::{Params, ParamsError, RuleBase};

use super::dataset::Dataset;
use super::gradient::{RuleIndex, sample_gradient};

/// Settings of the training.
#[derive(Clone, Debug, PartialEq)]
pub struct TrainConfig {
    /// Learning rate of the input centres `ε_m` (the paper: 0.01).
    pub eps_m: f64,
    /// Learning rate of the output centres `ε_n` (the paper: 0.01).
    pub eps_n: f64,
    /// Epoch limit.
    pub max_epochs: usize,
    /// Stop once the epoch's mean criterion is below this, (cm/s²)² (Fig 5's δ).
    pub tolerance: f64,
    /// The order the centres keep (NEAR < FAR and so on), with its gaps.
    pub order: CentreOrder,
}

impl Default for TrainConfig {
    fn default() -> Self {
        TrainConfig {
            eps_m: 0.01,
            eps_n: 0.01,
            max_epochs: 20,
            tolerance: 0.0,
            order: CentreOrder::default(),
        }
    }
}

/// Minimum gaps kept between neighbouring centres, in paper units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CentreOrder {
    /// NEAR below FAR, cm.
    pub distance_cm: f64,
    /// LEFT below CENTER below RIGHT, degrees.
    pub direction_deg: f64,
    /// SLOW below FAST, cm/s.
    pub speed_cm_s: f64,
    /// NB below NS below Z below PS below PB, cm/s².
    pub accel_cm_s2: f64,
}

impl Default for CentreOrder {
    fn default() -> Self {
        CentreOrder { distance_cm: 5.0, direction_deg: 5.0, speed_cm_s: 0.5, accel_cm_s2: 0.5 }
    }
}

impl CentreOrder {
    /// The chains of eq 7 indices that must increase, each with its gap: every input's terms
    /// from the smallest centre up, and each wheel's outputs from NB up to PB.
    fn chains(&self) -> impl Iterator<Item = (&'static [usize], f64)> + '_ {
        // The indices follow from eq 7's layout alone: worked out once.
        static CHAINS: std::sync::LazyLock<Vec<(Vec<usize>, Option<Quantity>)>> =
            std::sync::LazyLock::new(|| {
                let inputs =
                    INPUT_QUANTITY.iter().enumerate().map(|(input, &q)| (ascending_terms(input), Some(q)));
                let outputs = (0..2).map(|wheel| {
                    (Accel::ALL.iter().rev().map(|a| output_index(wheel, a.index())).collect(), None)
                });
                inputs.chain(outputs).collect()
            });
        CHAINS.iter().map(|(chain, quantity)| {
            let gap = match quantity {
                Some(Quantity::Distance) => self.distance_cm,
                Some(Quantity::Direction) => self.direction_deg,
                Some(Quantity::Speed) => self.speed_cm_s,
                None => self.accel_cm_s2,
            };
            (chain.as_slice(), gap)
        })
    }

    /// Whether `z` keeps every ordering with its gap (to rounding).
    pub fn holds(&self, z: &[f64; TUNABLE]) -> bool {
        self.chains().all(|(c, gap)| c.windows(2).all(|w| z[w[1]] - z[w[0]] >= gap - 1e-9))
    }

    /// Moves the fewest centres needed to restore every ordering: a violating pair is spread
    /// symmetrically about its midpoint to the gap, repeated until the chain is in order.
    pub fn project(&self, z: &mut [f64; TUNABLE]) {
        for (chain, gap) in self.chains() {
            for _ in 0..chain.len() * chain.len() {
                let mut changed = false;
                for w in chain.windows(2) {
                    let (a, b) = (w[0], w[1]);
                    if z[b] - z[a] < gap {
                        let mid = 0.5 * (z[a] + z[b]);
                        z[a] = mid - 0.5 * gap;
                        z[b] = mid + 0.5 * gap;
                        changed = true;
                    }
                }
                if !changed {
                    break;
                }
            }
        }
    }
}

/// The outcome of a training run.
#[derive(Clone, Debug)]
pub struct TrainResult {
    /// The trained parameters.
    pub params: Params,
    /// Mean criterion `E` (eq 8) per sample over the dataset, (cm/s²)²: before training, then
    /// after each epoch.
    pub errors: Vec<f64>,
    /// Samples whose gradient was taken at a tied minimum (a one-sided derivative), over all
    /// epochs.
    pub tied_samples: usize,
    /// Steps after which the ordering projection had to move a centre.
    pub constrained_steps: usize,
}

/// Mean of eq 8's `E` over the dataset, (cm/s²)².
pub fn mean_error(params: &Params, rules: &RuleBase, data: &Dataset) -> f64 {
    let index = RuleIndex::new(rules);
    let total: f64 = data
        .samples
        .iter()
        .map(|s| sample_gradient(params, &index, s.inputs.to_paper(), s.desired.to_paper()).error)
        .sum();
    total / data.samples.len().max(1) as f64
}

/// Trains from `start` on `data` (samples in recorded order, an update after each, eqs 10–11).
/// `on_epoch(epoch, mean_error)` is called after every epoch (for progress display).
pub fn train(
    start: &Params,
    rules: &RuleBase,
    data: &Dataset,
    config: &TrainConfig,
    mut on_epoch: impl FnMut(usize, f64),
) -> Result<TrainResult, ParamsError> {
    let index = RuleIndex::new(rules);
    let mut params = start.clone();
    let mut z = params.tunable();
    let mut errors = vec![mean_error(&params, rules, data)];
    let (mut tied_samples, mut constrained_steps) = (0, 0);
    for epoch in 1..=config.max_epochs {
        if errors.last().is_some_and(|&e| e < config.tolerance) {
            break;
        }
        for s in &data.samples {
            let g = sample_gradient(&params, &index, s.inputs.to_paper(), s.desired.to_paper());
            tied_samples += g.tied as usize;
            for (i, (zi, gi)) in z.iter_mut().zip(g.gradient).enumerate() {
                *zi -= if i < INPUT_TERMS { config.eps_m } else { config.eps_n } * gi;
            }
            let before = z;
            config.order.project(&mut z);
            constrained_steps += (before != z) as usize;
            params = params.with_tunable(&z)?;
        }
        let e = mean_error(&params, rules, data);
        errors.push(e);
        on_epoch(epoch, e);
    }
    Ok(TrainResult { params, errors, tied_samples, constrained_steps })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn projection_restores_every_ordering() {
        let ordering = CentreOrder::default();
        let mut z = Params::paper_initial().tunable();
        assert!(ordering.holds(&z));
        z[1] = 120.0; // NEAR beyond FAR
        z[7] = -60.0; // CENTER left of LEFT
        z[12] = 20.0; // PS above PB
        z[20] = 0.0; // right NB above Z
        ordering.project(&mut z);
        assert!(ordering.holds(&z), "{z:?}");
        // Only the offending neighbours moved.
        assert_eq!(z[2], 100.0);
        assert_eq!(z[9], 2.0);
    }
}
