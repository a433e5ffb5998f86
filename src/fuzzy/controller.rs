//! Inference exactly as eqs 4–6: fuzzify the five inputs, fire each rule with the minimum of its
//! five memberships, and take the weighted average of the rules' output singletons.

use super::params::Params;
use super::rules::RuleBase;
use super::terms::{INPUT_TERM_TABLE, INPUT_TERMS, term_index};
use super::units::{Accelerations, Inputs, sanitize_paper};

/// Every antecedent is one of 8 obstacle patterns (d_l, d_f, d_r) × 6 target/speed patterns
/// (θ_d, r_s); a rule's firing strength is the minimum of the two pattern minima. Computing the
/// 14 pattern minima once per inference instead of 5 memberships per rule is what makes
/// inference cheap, and it gives bit-identical q_k (min is associative).
///
/// A rule whose pattern minimum is 0 has q_k = 0 and adds exactly nothing to eq 6's sums
/// (x + 0 = x and x + (−0) = x for the non-negative Σ q_k and for Σ q_k·v_k, which never becomes
/// −0), so inference visits only the rules whose two patterns are both live, in rule-base order:
/// usually 1–8 of 48, the same sums bit for bit, and a chain of additions a sixth as long.
#[derive(Clone, Copy, Debug)]
struct CompiledRule {
    obstacle_pattern: u8,
    motion_pattern: u8,
    /// v_k1, v_k2 in cm/s².
    v: [f64; 2],
}

/// `min` for values known not to be NaN (memberships are always in [0, 1]): one instruction,
/// where `f64::min` spends several on NaN handling in the hot loop.
#[inline(always)]
fn min(a: f64, b: f64) -> f64 {
    if a < b { a } else { b }
}

/// `max` for values known not to be NaN, as [`min`].
#[inline(always)]
fn max(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}

/// The neurofuzzy controller: a parameter set and a rule base, ready to infer.
///
/// Inference is total: any input, NaN and infinities included, gives finite accelerations within
/// the range of the output centres (see [`sanitize_paper`] for how odd inputs are read). When no
/// rule fires (Σ q_k = 0, possible with a partial rule base or user parameters), both
/// accelerations are 0 (or the output centre nearest 0 if all centres have one sign): the
/// controller has no opinion and the robot keeps its speed.
#[derive(Clone, Debug)]
pub struct Controller {
    params: Params,
    rules: RuleBase,
    compiled: Vec<CompiledRule>,
    /// For each obstacle pattern (rows 0..8) and each motion pattern (rows 8..16), the rules that
    /// have it, as a bit set over rule-base order of `words` u64 per row.
    pattern_rules: Vec<u64>,
    words: usize,
    /// Smallest and largest output centre: the range every output lies in.
    bounds: (f64, f64),
}

impl Default for Controller {
    /// `paper_tuned` parameters (eq 20) with all 48 rules of Table I.
    fn default() -> Self {
        Controller::new(Params::default(), RuleBase::default())
    }
}

impl Controller {
    /// A controller for a parameter set and a rule base.
    pub fn new(params: Params, rules: RuleBase) -> Self {
        let n = params.n();
        let compiled = rules
            .rules()
            .iter()
            .map(|r| {
                let w = &r.when;
                let obstacle = (w.d_l.offset() << 2) | (w.d_f.offset() << 1) | w.d_r.offset();
                let motion = w.theta_d.offset() * 2 + w.r_s.offset();
                CompiledRule {
                    obstacle_pattern: obstacle as u8,
                    motion_pattern: motion as u8,
                    v: [n[0][r.then.a_l.index()], n[1][r.then.a_r.index()]],
                }
            })
            .collect::<Vec<CompiledRule>>();
        let words = compiled.len().div_ceil(64);
        let mut pattern_rules = vec![0u64; 16 * words];
        for (k, c) in compiled.iter().enumerate() {
            let bit = 1u64 << (k % 64);
            pattern_rules[c.obstacle_pattern as usize * words + k / 64] |= bit;
            pattern_rules[(8 + c.motion_pattern as usize) * words + k / 64] |= bit;
        }
        let bounds = params.output_bounds();
        Controller { params, rules, compiled, pattern_rules, words, bounds }
    }

    /// The parameter set.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The rule base.
    pub fn rules(&self) -> &RuleBase {
        &self.rules
    }

    /// The rule weights `(v_k1, v_k2)` (cm/s²) in rule-base order.
    pub fn rule_outputs(&self) -> impl Iterator<Item = [f64; 2]> + '_ {
        self.compiled.iter().map(|c| c.v)
    }

    /// The weight vector `W_k = (w_1k, …, w_5k, v_k1, v_k2)` of every rule (eq 14, Table II): the
    /// centres of its five antecedent terms and of its two consequents, in paper units.
    pub fn weight_vectors(&self) -> Vec<[f64; 7]> {
        let m = self.params.m();
        self.rules
            .rules()
            .iter()
            .zip(&self.compiled)
            .map(|(r, c)| {
                let t = r.term_indices();
                [m[t[0]], m[t[1]], m[t[2]], m[t[3]], m[t[4]], c.v[0], c.v[1]]
            })
            .collect()
    }

    /// The 11 degrees of membership `p_ij` (eqs 1–3) of a paper-unit input, after sanitising.
    #[inline]
    pub fn fuzzify(&self, u: [f64; 5]) -> [f64; INPUT_TERMS] {
        self.params.memberships(sanitize_paper(u))
    }

    /// Wheel accelerations for SI inputs.
    #[inline]
    pub fn infer(&self, inputs: &Inputs) -> Accelerations {
        Accelerations::from_paper(self.infer_paper(inputs.to_paper()))
    }

    /// Wheel accelerations for SI inputs, writing each rule's firing strength `q_k` (in rule-base
    /// order) into `strengths`, which must hold at least [`RuleBase::len`] values.
    #[inline]
    pub fn infer_explained(&self, inputs: &Inputs, strengths: &mut [f64]) -> Accelerations {
        Accelerations::from_paper(self.infer_paper_explained(inputs.to_paper(), strengths))
    }

    /// Eqs 4–6 in the paper's units: `u = (d_l, d_f, d_r, θ_d, r_s)` in cm, degrees
    /// (negative = left), cm/s; returns `(a_l, a_r)` in cm/s².
    #[inline]
    pub fn infer_paper(&self, u: [f64; 5]) -> [f64; 2] {
        self.infer_inner(u, |_, _| {})
    }

    /// As [`Controller::infer_paper`], also writing the firing strengths.
    ///
    /// # Panics
    /// If `strengths` is shorter than the rule base.
    #[inline]
    pub fn infer_paper_explained(&self, u: [f64; 5], strengths: &mut [f64]) -> [f64; 2] {
        assert!(strengths.len() >= self.compiled.len(), "strength buffer shorter than the rule base");
        // Rules that cannot fire are not visited: their strength is written here.
        strengths[..self.compiled.len()].fill(0.0);
        self.infer_inner(u, |k, q| strengths[k] = q)
    }

    /// Many inferences at once (SI), each bit-identical to [`Controller::infer`]. `out` must be
    /// as long as `inputs`.
    ///
    /// Inputs go in blocks of four (`LANES`): every rule is fired for the whole block, each input in
    /// its own lane summing over the rules in the same order as one inference does. The lanes
    /// are independent, so their sums run side by side (vector instructions) instead of waiting
    /// on one chain of 48 additions.
    pub fn infer_batch(&self, inputs: &[Inputs], out: &mut [Accelerations]) {
        assert_eq!(inputs.len(), out.len(), "one output slot per input");
        let mut blocks = inputs.chunks_exact(LANES);
        let mut slots = out.chunks_exact_mut(LANES);
        for (block, slot) in (&mut blocks).zip(&mut slots) {
            self.infer_block(block, slot);
        }
        for (i, o) in blocks.remainder().iter().zip(slots.into_remainder()) {
            *o = self.infer(i);
        }
    }

    /// One block of [`LANES`] inputs: the same operations as [`Controller::infer`], term by term
    /// and rule by rule over the block's lanes.
    fn infer_block(&self, inputs: &[Inputs], out: &mut [Accelerations]) {
        let mut u = [[0.0f64; LANES]; 5];
        for (lane, input) in inputs.iter().enumerate() {
            for (column, v) in u.iter_mut().zip(sanitize_paper(input.to_paper())) {
                column[lane] = v;
            }
        }
        let (m, sigma) = (self.params.m(), self.params.sigma());
        let p: [[f64; LANES]; INPUT_TERMS] = std::array::from_fn(|j| {
            let t = &INPUT_TERM_TABLE[j];
            t.shape.eval_lanes(&u[t.input], m[j], sigma[j])
        });
        let (sum_q, sum_l, sum_r) = self.fire(&p, |_, _| {});
        for (lane, o) in out.iter_mut().enumerate() {
            *o = Accelerations::from_paper(self.average(sum_q[lane], sum_l[lane], sum_r[lane]));
        }
    }

    #[inline(always)]
    fn infer_inner(&self, u: [f64; 5], mut record: impl FnMut(usize, f64)) -> [f64; 2] {
        let (sum_q, sum_l, sum_r) = self.fire(&self.fuzzify(u).map(|v| [v]), |k, q| record(k, q[0]));
        self.average(sum_q[0], sum_l[0], sum_r[0])
    }

    /// Eqs 5–6's sums for `N` inputs side by side, one per lane (memberships `p[term][lane]`):
    /// Σ q_k, Σ q_k·v_k1, Σ q_k·v_k2, each lane summing in rule order, so that a lane of a batch
    /// is bit-identical to a single inference (`N` = 1). `record` sees the strengths of every
    /// rule that fires in some lane; the others have q_k = 0 in every lane and are skipped.
    ///
    /// Every antecedent is one of 8 obstacle patterns (d_l, d_f, d_r) × 6 target/speed patterns;
    /// the pattern minima are taken once, and a rule's strength is the minimum of its two.
    #[inline(always)]
    fn fire<const N: usize>(
        &self,
        p: &[[f64; N]; INPUT_TERMS],
        mut record: impl FnMut(usize, &[f64; N]),
    ) -> ([f64; N], [f64; N], [f64; N]) {
        // Plain loops over fixed-size lanes: what the compiler turns into vector instructions.
        // Obstacle patterns: bit 2 = d_l NEAR, bit 1 = d_f NEAR, bit 0 = d_r NEAR.
        let mut obstacle = [[0.0f64; N]; 8];
        for (bits, row) in obstacle.iter_mut().enumerate() {
            let l = &p[term_index(0, (bits >> 2) & 1)];
            let f = &p[term_index(1, (bits >> 1) & 1)];
            let r = &p[term_index(2, bits & 1)];
            for lane in 0..N {
                row[lane] = min(min(l[lane], f[lane]), r[lane]);
            }
        }
        // Motion patterns: θ_d term × 2 + r_s term. Eight rows (two unused, never live) so that
        // a pattern index masked to 0..8 needs no bounds check.
        let mut motion = [[0.0f64; N]; 8];
        for (idx, row) in motion.iter_mut().take(6).enumerate() {
            let (d, v) = (&p[term_index(3, idx / 2)], &p[term_index(4, idx % 2)]);
            for lane in 0..N {
                row[lane] = min(d[lane], v[lane]);
            }
        }
        // A pattern is live if its minimum is above 0 in some lane (memberships are never NaN).
        let live = |rows: &[[f64; N]; 8]| -> [u64; 8] {
            // The largest lane, not `any`: a vector max instead of a branch per lane.
            std::array::from_fn(
                |i| if rows[i].iter().fold(0.0, |a, &v| max(a, v)) > 0.0 { u64::MAX } else { 0 },
            )
        };
        let (live_obstacle, live_motion) = (live(&obstacle), live(&motion));
        let (mut sum_q, mut sum_l, mut sum_r) = ([0.0f64; N], [0.0f64; N], [0.0f64; N]);
        let words = self.words;
        for w in 0..words {
            let (mut by_obstacle, mut by_motion) = (0u64, 0u64);
            for i in 0..8 {
                by_obstacle |= self.pattern_rules[i * words + w] & live_obstacle[i];
                by_motion |= self.pattern_rules[(8 + i) * words + w] & live_motion[i];
            }
            // The rules with both patterns live, lowest bit (earliest rule) first.
            let mut firing = by_obstacle & by_motion;
            while firing != 0 {
                let k = w * 64 + firing.trailing_zeros() as usize;
                firing &= firing - 1;
                let c = &self.compiled[k];
                let (o, m) =
                    (&obstacle[c.obstacle_pattern as usize & 7], &motion[c.motion_pattern as usize & 7]);
                let q: [f64; N] = std::array::from_fn(|lane| min(o[lane], m[lane]));
                record(k, &q);
                for lane in 0..N {
                    sum_q[lane] += q[lane];
                    sum_l[lane] += q[lane] * c.v[0];
                    sum_r[lane] += q[lane] * c.v[1];
                }
            }
        }
        (sum_q, sum_l, sum_r)
    }

    /// Eq 6's weighted average from the sums of q_k, q_k·v_k1 and q_k·v_k2.
    #[inline(always)]
    fn average(&self, sum_q: f64, sum_l: f64, sum_r: f64) -> [f64; 2] {
        let (lo, hi) = self.bounds;
        if sum_q > 0.0 {
            // Clamp against rounding: a weighted average lies within its values' range.
            [(sum_l / sum_q).clamp(lo, hi), (sum_r / sum_q).clamp(lo, hi)]
        } else {
            // No rule fired: no opinion, keep the speed (0 pulled into the output range for
            // user parameters whose centres do not straddle 0).
            let zero = 0.0f64.clamp(lo, hi);
            [zero, zero]
        }
    }
}

/// Inputs per block of [`Controller::infer_batch`].
pub const LANES: usize = 4;
