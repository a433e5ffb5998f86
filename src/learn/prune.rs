//! Suppressing redundant rules: the paper's selection algorithm on the weight vectors (Fig 6,
//! eq 14), and a behavioural criterion one can check on recorded data.
//!
//! Normalization (the paper says only "normalize the values of weights to [0, 1]"): each of the
//! seven coordinates of `W_k = (w_1k, …, w_5k, v_k1, v_k2)` is mapped to [0, 1] by its minimum and
//! maximum over the rule base (per-dimension min–max), so every input and both outputs weigh the
//! same whatever their units. Distances are Euclidean in that space.

use crate::fuzzy::{Accelerations, Controller, Inputs, Params, RuleBase, RuleError};

use super::dataset::Dataset;

/// The paper's tolerances of Table III and the rule counts it reports for them.
pub const TABLE_III: [(f64, usize); 6] =
    [(0.0, 48), (0.0005, 48), (0.001, 47), (0.005, 38), (0.01, 26), (0.05, 18)];

/// Per-dimension min–max normalization of weight vectors (see the module docs).
pub fn normalize(weights: &[[f64; 7]]) -> Vec<[f64; 7]> {
    let mut lo = [f64::INFINITY; 7];
    let mut hi = [f64::NEG_INFINITY; 7];
    for w in weights {
        for c in 0..7 {
            lo[c] = lo[c].min(w[c]);
            hi[c] = hi[c].max(w[c]);
        }
    }
    weights
        .iter()
        .map(|w| std::array::from_fn(|c| if hi[c] > lo[c] { (w[c] - lo[c]) / (hi[c] - lo[c]) } else { 0.0 }))
        .collect()
}

/// Fig 6 as printed: for each vector `N1` in turn, every later vector `N2` closer than `delta` is
/// removed (the later one of the pair is the one dropped). As printed, the index `N2` advances
/// after a removal too, so the vector shifted into the removed one's place is not compared with
/// `N1` in that pass. Returns the indices (into `vectors`) of the rules kept, in order.
pub fn select_fig6(vectors: &[[f64; 7]], delta: f64) -> Vec<usize> {
    let mut kept: Vec<usize> = (0..vectors.len()).collect();
    let dist = |a: &[f64; 7], b: &[f64; 7]| a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt();
    let mut n1 = 0;
    while n1 < kept.len() {
        let mut n2 = n1 + 1;
        while n2 < kept.len() {
            if dist(&vectors[kept[n1]], &vectors[kept[n2]]) < delta {
                kept.remove(n2);
            }
            n2 += 1;
        }
        n1 += 1;
    }
    kept
}

/// Fig 6 on a controller's rule base with its parameters (Table II's weights for eq 20).
pub fn prune_fig6(params: &Params, rules: &RuleBase, delta: f64) -> Result<RuleBase, RuleError> {
    let weights = Controller::new(params.clone(), rules.clone()).weight_vectors();
    let kept = select_fig6(&normalize(&weights), delta);
    RuleBase::new(kept.iter().map(|&i| rules.rules()[i]).collect())
}

/// The smallest tolerance (to 1e-6) at which Fig 6 keeps at most `count` rules, if any does
/// (searched up to the largest possible distance, √7).
pub fn fig6_delta_for(params: &Params, rules: &RuleBase, count: usize) -> Option<f64> {
    let weights = normalize(&Controller::new(params.clone(), rules.clone()).weight_vectors());
    let kept = |d: f64| select_fig6(&weights, d).len();
    let (mut lo, mut hi) = (0.0, 7f64.sqrt() + 1e-9);
    if kept(hi) > count {
        return None;
    }
    while hi - lo > 1e-6 {
        let mid = 0.5 * (lo + hi);
        if kept(mid) <= count { hi = mid } else { lo = mid }
    }
    Some(hi)
}

/// One removal of the behavioural pruning.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Removal {
    /// The rule's number.
    pub rule: u16,
    /// RMS difference (cm/s², over both wheels) between the full rule base's outputs and the
    /// remaining rules' after this removal, over the samples where the removed rule fires.
    pub rms: f64,
    /// Samples where the removed rule fires (in the full rule base).
    pub support: usize,
}

/// RMS difference in cm/s² (over samples and both wheels) between two controllers' outputs on
/// the inputs of `data` (all samples, or those listed in `only`).
pub fn output_rms(a: &Controller, b: &Controller, data: &Dataset, only: Option<&[usize]>) -> f64 {
    let inputs: Vec<Inputs> = match only {
        Some(idx) => idx.iter().map(|&i| data.samples[i].inputs).collect(),
        None => data.samples.iter().map(|s| s.inputs).collect(),
    };
    let (ya, yb) = (outputs(a, &inputs), outputs(b, &inputs));
    let sum: f64 = ya.iter().zip(&yb).map(|(ya, yb)| (ya[0] - yb[0]).powi(2) + (ya[1] - yb[1]).powi(2)).sum();
    (sum / (2 * inputs.len().max(1)) as f64).sqrt()
}

/// The controller's outputs (cm/s²) for many inputs, in one batch.
fn outputs(c: &Controller, inputs: &[Inputs]) -> Vec<[f64; 2]> {
    let mut out = vec![Accelerations::default(); inputs.len()];
    c.infer_batch(inputs, &mut out);
    out.iter().map(Accelerations::to_paper).collect()
}

/// Beyond the paper: removes rules one at a time, each time the one whose removal changes the
/// outputs least, while the change stays below `delta` (cm/s², RMS over both wheels).
///
/// A rule's change is measured where it matters: over the samples of `data` on which the rule
/// fires (its support), comparing the remaining rules' outputs with the full rule base's. A
/// removal is accepted only if, afterwards, the outputs stay within `delta` on the support of
/// every rule removed so far, so removals cannot add up unnoticed. A rule that never fires on the
/// data is kept: the data says nothing about it. Use data that exercises the situations the robot
/// meets, e.g. the navigator's own runs ([`crate::training::record_inputs`]), not only free space.
pub fn prune_behavioural(
    params: &Params,
    rules: &RuleBase,
    data: &Dataset,
    delta: f64,
) -> Result<(RuleBase, Vec<Removal>), RuleError> {
    let full = Controller::new(params.clone(), rules.clone());
    let inputs: Vec<Inputs> = data.samples.iter().map(|s| s.inputs).collect();
    let reference = outputs(&full, &inputs);
    // Each rule's support: the samples on which it fires in the full rule base.
    let mut strengths = vec![0.0; rules.len()];
    let mut support: Vec<Vec<usize>> = vec![Vec::new(); rules.len()];
    for (i, s) in data.samples.iter().enumerate() {
        full.infer_explained(&s.inputs, &mut strengths);
        for (k, &q) in strengths.iter().enumerate() {
            if q > 0.0 {
                support[k].push(i);
            }
        }
    }
    let position = |id: u16| rules.rules().iter().position(|r| r.id == id).expect("rule from this base");
    let mut current = rules.clone();
    let mut removed: Vec<usize> = Vec::new();
    let mut removals = Vec::new();
    while current.len() > 1 {
        // (rms on its own support, rule id) of the best acceptable candidate.
        let mut best: Option<(f64, u16)> = None;
        for r in current.rules() {
            let k = position(r.id);
            if support[k].is_empty() {
                continue;
            }
            let candidate = Controller::new(params.clone(), current.without(&[r.id])?);
            // Squared output change per sample, computed once per sample of any support involved.
            let mut sq = std::collections::HashMap::new();
            let mut rms_on = |rule: usize| {
                let sum: f64 = support[rule]
                    .iter()
                    .map(|&i| {
                        *sq.entry(i).or_insert_with(|| {
                            let y = candidate.infer(&data.samples[i].inputs).to_paper();
                            (y[0] - reference[i][0]).powi(2) + (y[1] - reference[i][1]).powi(2)
                        })
                    })
                    .sum();
                (sum / (2 * support[rule].len()) as f64).sqrt()
            };
            let own = rms_on(k);
            if own >= delta || best.is_some_and(|(b, _)| own >= b) {
                continue;
            }
            if removed.iter().all(|&earlier| rms_on(earlier) < delta) {
                best = Some((own, r.id));
            }
        }
        match best {
            Some((rms, id)) => {
                current = current.without(&[id])?;
                removed.push(position(id));
                removals.push(Removal { rule: id, rms, support: support[position(id)].len() });
            }
            None => break,
        }
    }
    Ok((current, removals))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fig6_removes_the_later_of_a_close_pair_and_skips_as_printed() {
        let v = |x: f64| [x, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        // 0 and 1 are close, 1 and 2 are close, 0 and 2 are not.
        let vectors = [v(0.0), v(0.1), v(0.2), v(1.0)];
        assert_eq!(select_fig6(&vectors, 0.15), vec![0, 2, 3]);
        // Three identical vectors after the first: as printed, the one shifted into a removed
        // slot is skipped in that pass, and caught when its predecessor becomes N1.
        let same = [v(0.0), v(0.0), v(0.0), v(0.0)];
        assert_eq!(select_fig6(&same, 0.01), vec![0, 2]);
        assert_eq!(select_fig6(&vectors, 0.0), vec![0, 1, 2, 3]);
    }

    #[test]
    fn normalization_maps_each_coordinate_onto_the_unit_interval() {
        let w = Controller::default().weight_vectors();
        let n = normalize(&w);
        for c in 0..7 {
            let lo = n.iter().map(|x| x[c]).fold(f64::INFINITY, f64::min);
            let hi = n.iter().map(|x| x[c]).fold(f64::NEG_INFINITY, f64::max);
            assert_eq!((lo, hi), (0.0, 1.0), "coordinate {c}");
        }
    }
}
