//! The criterion of eq 8 and its exact gradient with respect to the 21 centres of eq 7.
//!
//! The printed eq 12 drops the sum over the rules that use a term and ignores the `min` of eq 6.
//! Derived properly, with `S = Σ_k q_k` and `y_l = Σ_k v_kl q_k / S` (eqs 4–5):
//!
//! - `∂E/∂y_l = y_l − ŷ_l`, `∂y_l/∂q_k = (v_kl − y_l) / S`;
//! - `q_k = min_i p_{i,j_k(i)}` (eq 6) depends only on the term that attains the minimum, so
//!   `∂q_k/∂p_ij = 1` for that term and 0 for the others (where the minimum is tied the gradient
//!   is a one-sided derivative: the first minimal term is taken and the sample is reported as
//!   tied);
//! - `∂p_ij/∂m_ij` is the slope of eqs 1–3 with respect to the centre: `±2/σ` on the ramps (S-type
//!   `−2/σ`, Z-type `+2/σ`, triangle `2·sign(u − m)/σ`), 0 where the membership is saturated or 0.
//!
//! Hence `∂E/∂m_ij = Σ_l (y_l − ŷ_l) Σ_{k: term (i,j) is rule k's minimum} (v_kl − y_l)/S ·
//! ∂p_ij/∂m_ij` and `∂E/∂n_ls = (y_l − ŷ_l) Σ_{k: rule k's l-th consequent is s} q_k / S`
//! (eq 13, with its sum over rules made explicit).

use crate::fuzzy::Shape;
use crate::fuzzy::TUNABLE;
use crate::fuzzy::sanitize_paper;
use crate::fuzzy::terms::{INPUT_TERM_TABLE, INPUT_TERMS, output_index};
use crate::fuzzy::{Params, RuleBase};

/// Slope of a membership function with respect to its centre `m`, at input `u`.
pub fn centre_slope(shape: Shape, u: f64, m: f64, sigma: f64) -> f64 {
    let half = 0.5 * sigma;
    let inside = (u - m).abs() < half;
    match shape {
        Shape::Triangle if inside && u != m => (u - m).signum() / half,
        Shape::S if inside && u <= m => -1.0 / half,
        Shape::Z if inside && u >= m => 1.0 / half,
        _ => 0.0,
    }
}

/// A rule base in the index form the gradient needs.
#[derive(Clone, Debug)]
pub struct RuleIndex {
    /// Per rule, its five antecedent terms (indices into the 11 input terms).
    terms: Vec<[usize; 5]>,
    /// Per rule, its consequent term index (0 = PB … 4 = NB) for the left and right wheel.
    outputs: Vec<[usize; 2]>,
}

impl RuleIndex {
    /// The term indices and output terms of every rule of `rules`.
    pub fn new(rules: &RuleBase) -> Self {
        RuleIndex {
            terms: rules.rules().iter().map(|r| r.term_indices()).collect(),
            outputs: rules.rules().iter().map(|r| [r.then.a_l.index(), r.then.a_r.index()]).collect(),
        }
    }
}

/// One sample's criterion and gradient.
#[derive(Clone, Copy, Debug)]
pub struct SampleGradient {
    /// The controller's outputs `y` (cm/s²).
    pub y: [f64; 2],
    /// `E = ½ Σ_l (y_l − ŷ_l)²` (eq 8), (cm/s²)².
    pub error: f64,
    /// `∂E/∂Z` in eq 7's order.
    pub gradient: [f64; TUNABLE],
    /// Whether some firing rule's minimum was attained by two terms with different slopes, where
    /// `E` is not differentiable.
    pub tied: bool,
}

/// Outputs, eq 8's `E` and its gradient for one paper-unit input `u` and desired outputs `ŷ`.
pub fn sample_gradient(params: &Params, rules: &RuleIndex, u: [f64; 5], desired: [f64; 2]) -> SampleGradient {
    let u = sanitize_paper(u);
    let (m, sigma, n) = (params.m(), params.sigma(), params.n());
    let p = params.memberships(u);
    let slope: [f64; INPUT_TERMS] = std::array::from_fn(|j| {
        let t = &INPUT_TERM_TABLE[j];
        centre_slope(t.shape, u[t.input], m[j], sigma[j])
    });
    // Firing strengths, the term attaining each minimum, and the weighted sums.
    let k_rules = rules.terms.len();
    let mut q = Vec::with_capacity(k_rules);
    let mut arg = Vec::with_capacity(k_rules);
    let mut tied = false;
    let (mut sum_q, mut sum_v) = (0.0, [0.0; 2]);
    for (terms, outs) in rules.terms.iter().zip(&rules.outputs) {
        let mut best = terms[0];
        for &t in &terms[1..] {
            if p[t] < p[best] {
                best = t;
            }
        }
        let qk = p[best];
        if qk > 0.0 && terms.iter().any(|&t| t != best && p[t] == qk && slope[t] != slope[best]) {
            tied = true;
        }
        q.push(qk);
        arg.push(best);
        sum_q += qk;
        for l in 0..2 {
            sum_v[l] += qk * n[l][outs[l]];
        }
    }
    let mut gradient = [0.0; TUNABLE];
    if sum_q <= 0.0 {
        // No rule fired: the controller answers 0 whatever the centres (locally constant).
        let y = [0.0, 0.0];
        let error = 0.5 * ((y[0] - desired[0]).powi(2) + (y[1] - desired[1]).powi(2));
        return SampleGradient { y, error, gradient, tied };
    }
    let y = [sum_v[0] / sum_q, sum_v[1] / sum_q];
    let e = [y[0] - desired[0], y[1] - desired[1]];
    for (k, outs) in rules.outputs.iter().enumerate() {
        if q[k] <= 0.0 {
            continue;
        }
        // ∂E/∂q_k, then through the minimum to its term's centre.
        let de_dq: f64 = (0..2).map(|l| e[l] * (n[l][outs[l]] - y[l]) / sum_q).sum();
        gradient[arg[k]] += de_dq * slope[arg[k]];
        for l in 0..2 {
            gradient[output_index(l, outs[l])] += e[l] * q[k] / sum_q;
        }
    }
    let error = 0.5 * (e[0] * e[0] + e[1] * e[1]);
    SampleGradient { y, error, gradient, tied }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fuzzy::Controller;

    #[test]
    fn outputs_match_the_controller() {
        let params = Params::paper_initial();
        let rules = RuleBase::paper_all();
        let controller = Controller::new(params.clone(), rules.clone());
        let index = RuleIndex::new(&rules);
        for u in
            [[50.0, 30.0, 200.0, -20.0, 5.0], [10.0, 255.0, 15.0, 70.0, 12.0], [90.0, 90.0, 90.0, 0.0, 0.0]]
        {
            let g = sample_gradient(&params, &index, u, [0.0, 0.0]);
            let y = controller.infer_paper(u);
            assert!((g.y[0] - y[0]).abs() < 1e-12 && (g.y[1] - y[1]).abs() < 1e-12, "{u:?}: {g:?} vs {y:?}");
        }
    }

    #[test]
    fn slopes_of_each_shape() {
        // FAR-like S ramp on (20, 100): moving the centre right lowers the membership.
        assert_eq!(centre_slope(Shape::S, 60.0, 100.0, 160.0), -1.0 / 80.0);
        assert_eq!(centre_slope(Shape::S, 120.0, 100.0, 160.0), 0.0);
        assert_eq!(centre_slope(Shape::Z, 30.0, 20.0, 160.0), 1.0 / 80.0);
        assert_eq!(centre_slope(Shape::Z, 10.0, 20.0, 160.0), 0.0);
        assert_eq!(centre_slope(Shape::Triangle, 10.0, 0.0, 90.0), 1.0 / 45.0);
        assert_eq!(centre_slope(Shape::Triangle, -10.0, 0.0, 90.0), -1.0 / 45.0);
        assert_eq!(centre_slope(Shape::Triangle, 50.0, 0.0, 90.0), 0.0);
    }
}
