//! The controller core against the paper: Table II, hand-computed outputs, totality, symmetry.

use neurofuzzy_nav::fuzzy::{Accelerations, Controller, Inputs, Params};
use neurofuzzy_nav::fuzzy::{MANDATORY_TURNS, RuleBase};
use proptest::prelude::*;

/// Table II of the paper as printed: W_k = (w_1k..w_5k, v_k1, v_k2) with eq 20's parameters.
#[rustfmt::skip]
const TABLE_II: [[f64; 7]; 48] = [
    [94., 105., 95., -48., 1.2, 5.4, 9.4], [94., 105., 95., -48., 9.4, -5.5, 0.],
    [94., 105., 95., 0., 1.2, 9.5, 9.4],   [94., 105., 95., 0., 9.4, 0., 0.],
    [94., 105., 95., 47., 1.2, 9.5, 5.6],  [94., 105., 95., 47., 9.4, 0., -5.3],
    [94., 105., 19., -48., 1.2, 0., 5.6],  [94., 105., 19., -48., 9.4, -5.5, 0.],
    [94., 105., 19., 0., 1.2, 0., 5.6],    [94., 105., 19., 0., 9.4, -5.5, 0.],
    [94., 105., 19., 47., 1.2, -5.5, 0.],  [94., 105., 19., 47., 9.4, -9.3, -5.3],
    [94., 22., 19., -48., 1.2, -5.5, 0.],  [94., 22., 19., -48., 9.4, -9.3, -5.3],
    [94., 22., 19., 0., 1.2, -5.5, 0.],    [94., 22., 19., 0., 9.4, -9.3, -5.3],
    [94., 22., 19., 47., 1.2, -5.5, 0.],   [94., 22., 19., 47., 9.4, -9.3, -5.3],
    [18., 22., 19., -48., 1.2, -5.5, 0.],  [18., 22., 19., -48., 9.4, -9.3, -5.3],
    [18., 22., 19., 0., 1.2, -5.5, 0.],    [18., 22., 19., 0., 9.4, -9.3, -5.3],
    [18., 22., 19., 47., 1.2, 0., -5.3],   [18., 22., 19., 47., 9.4, -5.5, -9.4],
    [18., 105., 19., -48., 1.2, 0., 0.],   [18., 105., 19., -48., 9.4, -5.5, -5.3],
    [18., 105., 19., 0., 1.2, 5.4, 5.6],   [18., 105., 19., 0., 9.4, -5.5, -5.3],
    [18., 105., 19., 47., 1.2, 0., 0.],    [18., 105., 19., 47., 9.4, -5.5, -5.3],
    [18., 105., 95., -48., 1.2, 0., -5.3], [18., 105., 95., -48., 9.4, -5.5, -9.4],
    [18., 105., 95., 0., 1.2, 5.4, 0.],    [18., 105., 95., 0., 9.4, 0., -5.3],
    [18., 105., 95., 47., 1.2, 5.4, 0.],   [18., 105., 95., 47., 9.4, 0., -5.3],
    [18., 22., 95., -48., 1.2, 0., -5.3],  [18., 22., 95., -48., 9.4, -5.5, -9.4],
    [18., 22., 95., 0., 1.2, 0., -9.4],    [18., 22., 95., 0., 9.4, -5.5, -9.4],
    [18., 22., 95., 47., 1.2, 0., -5.3],   [18., 22., 95., 47., 9.4, -5.5, -9.4],
    [94., 22., 95., -48., 1.2, -5.5, 0.],  [94., 22., 95., -48., 9.4, -9.3, -5.3],
    [94., 22., 95., 0., 1.2, -5.5, 0.],    [94., 22., 95., 0., 9.4, -9.3, -5.3],
    [94., 22., 95., 47., 1.2, 0., -5.3],   [94., 22., 95., 47., 9.4, -5.5, -9.4],
];

#[test]
fn table_ii_is_regenerated_exactly_from_eq_20() {
    let c = Controller::new(Params::paper_tuned(), RuleBase::paper_all());
    let w = c.weight_vectors();
    assert_eq!(w.len(), 48);
    for (k, (got, want)) in w.iter().zip(TABLE_II.iter()).enumerate() {
        assert_eq!(got, want, "rule {}", k + 1);
    }
}

fn si(d_l_cm: f64, d_f_cm: f64, d_r_cm: f64, theta_d_deg: f64, r_s_cms: f64) -> Inputs {
    Inputs::from_paper([d_l_cm, d_f_cm, d_r_cm, theta_d_deg, r_s_cms])
}

fn assert_paper(a: Accelerations, want: [f64; 2]) {
    let got = a.to_paper();
    assert!((got[0] - want[0]).abs() < 1e-9 && (got[1] - want[1]).abs() < 1e-9, "got {got:?}, want {want:?}");
}

#[test]
fn free_space_target_ahead_fires_rule_3_only() {
    let c = Controller::default();
    let mut q = [0.0; 48];
    let a = c.infer_explained(&si(255.0, 255.0, 255.0, 0.0, 0.0), &mut q);
    assert_paper(a, [9.5, 9.4]);
    let fired: Vec<usize> = (0..48).filter(|&k| q[k] > 0.0).map(|k| k + 1).collect();
    assert_eq!(fired, vec![3]);
}

#[test]
fn free_space_target_left() {
    // θ_d = −30°: LEFT = 1 − 18/45 = 0.6, CENTER = 1 − 30/45; r_s = 5: SLOW = 1 − 3.8/8, FAST = 1 − 4.4/8.
    let (left, center, slow, fast) = (0.6, 1.0 - 30.0 / 45.0, 1.0 - 3.8 / 8.0, 1.0 - 4.4 / 8.0);
    let q = [f64::min(left, slow), f64::min(left, fast), f64::min(center, slow), f64::min(center, fast)];
    // Rules 1–4: PS PB, NS Z, PB PB, Z Z.
    let sum: f64 = q.iter().sum();
    let a_l = (q[0] * 5.4 + q[1] * -5.5 + q[2] * 9.5) / sum;
    let a_r = (q[0] * 9.4 + q[2] * 9.4) / sum;
    let a = Controller::default().infer(&si(255.0, 255.0, 255.0, -30.0, 5.0));
    assert_paper(a, [a_l, a_r]);
    assert!(a.right > a.left, "a target on the left turns the robot left");
    // The same in SI: 30° to the left is a bearing of +30° (counter-clockwise).
    let b = Controller::default().infer(&Inputs {
        d_left: 2.55,
        d_front: 2.55,
        d_right: 2.55,
        target_bearing: 30f64.to_radians(),
        speed: 0.05,
    });
    assert!((b.left - a.left).abs() < 1e-12 && (b.right - a.right).abs() < 1e-12);
}

#[test]
fn free_space_target_right_mirrors_target_left_with_paper_initial() {
    let c = Controller::new(Params::paper_initial(), RuleBase::paper_all());
    let l = c.infer(&si(255.0, 255.0, 255.0, -30.0, 5.0)).to_paper();
    let r = c.infer(&si(255.0, 255.0, 255.0, 30.0, 5.0)).to_paper();
    assert!((l[0] - r[1]).abs() < 1e-12 && (l[1] - r[0]).abs() < 1e-12, "{l:?} vs {r:?}");
    assert!(r[0] > r[1], "a target on the right turns the robot right");
    // By hand with eq 15: LEFT/RIGHT = 1 − 15/45, CENTER = 1 − 30/45, SLOW = 1 − 3/8, FAST = 1 − 5/8.
    let (side, center, slow, fast): (f64, f64, f64, f64) =
        (1.0 - 15.0 / 45.0, 1.0 - 30.0 / 45.0, 1.0 - 3.0 / 8.0, 1.0 - 5.0 / 8.0);
    // Rules 3–6: PB PB, Z Z, PB PS, Z NS.
    let q = [center.min(slow), center.min(fast), side.min(slow), side.min(fast)];
    let sum: f64 = q.iter().sum();
    let want = [(q[0] * 10.0 + q[2] * 10.0) / sum, (q[0] * 10.0 + q[2] * 5.0 - q[3] * 5.0) / sum];
    assert!((r[0] - want[0]).abs() < 1e-9 && (r[1] - want[1]).abs() < 1e-9, "{r:?} vs {want:?}");
}

#[test]
fn wall_in_front_makes_the_mandatory_left_turn() {
    // d_f = 30 cm: FAR = 1 − 75/80, NEAR = 1 − 8/80. Rules 3 (PB PB) and 45 (NS Z) fire.
    let (far, near) = (1.0 - 75.0 / 80.0, 1.0 - 8.0 / 80.0);
    let sum = far + near;
    let want = [(far * 9.5 + near * -5.5) / sum, (far * 9.4) / sum];
    let mut q = [0.0; 48];
    let a = Controller::default().infer_explained(&si(255.0, 30.0, 255.0, 0.0, 0.0), &mut q);
    assert_paper(a, want);
    assert!(a.right > a.left);
    assert!(q[44] > 0.0 && MANDATORY_TURNS.contains(&45));
}

#[test]
fn corridor_slows_down_and_keeps_straight() {
    // d_l = d_r = 40 cm, front free, target ahead, r_s = 10 cm/s (FAST = 1, SLOW = 0).
    let (l_far, l_near): (f64, f64) = (1.0 - 54.0 / 80.0, 1.0 - 22.0 / 80.0);
    let (r_far, r_near): (f64, f64) = (1.0 - 55.0 / 80.0, 1.0 - 21.0 / 80.0);
    // Rules 4 (Z Z), 10 (NS Z), 28 (NS NS), 34 (Z NS).
    let q = [l_far.min(r_far), l_far.min(r_near), l_near.min(r_near), l_near.min(r_far)];
    let sum: f64 = q.iter().sum();
    let want = [(q[1] * -5.5 + q[2] * -5.5) / sum, (q[2] * -5.3 + q[3] * -5.3) / sum];
    let a = Controller::default().infer(&si(40.0, 255.0, 40.0, 0.0, 10.0));
    assert_paper(a, want);
    assert!(a.left < 0.0 && a.right < 0.0, "too fast between walls: brake");
}

#[test]
fn no_rule_fired_gives_zero() {
    // With the 38 rules, all NEAR + target LEFT + FAST only matches the removed rule 20.
    let c = Controller::new(Params::paper_tuned(), RuleBase::paper38());
    let mut q = [1.0; 38];
    let a = c.infer_explained(&si(5.0, 5.0, 5.0, -90.0, 14.0), &mut q);
    assert_eq!(q.iter().sum::<f64>(), 0.0);
    assert_eq!(a, Accelerations { left: 0.0, right: 0.0 });
}

#[test]
fn batch_equals_single() {
    // 103 inputs: whole blocks and a remainder; odd values among them; both rule sets.
    let odd = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.0, 5e-324, 1e300];
    let inputs: Vec<Inputs> = (0..103)
        .map(|i| si(i as f64 * 3.0, 255.0 - i as f64, 50.0, i as f64 - 50.0, i as f64 / 10.0))
        .chain((0..36).map(|k| si(odd[k % 6], 40.0, odd[(k / 6) % 6], odd[(k + 1) % 6], odd[(k + 2) % 6])))
        .collect();
    for c in [Controller::default(), Controller::new(Params::paper_initial(), RuleBase::paper38())] {
        let mut out = vec![Accelerations::default(); inputs.len()];
        c.infer_batch(&inputs, &mut out);
        for (i, o) in inputs.iter().zip(&out) {
            assert_eq!(c.infer(i), *o, "bit-identical to one inference: {i:?}");
        }
    }
}

/// Eqs 4–6 as the paper writes them, with nothing skipped: every rule's q_k is the minimum of
/// its five memberships, and the sums run over all rules in rule-base order.
fn dense_reference(c: &Controller, input: &Inputs) -> (Accelerations, Vec<f64>) {
    let p = c.fuzzify(input.to_paper());
    let q: Vec<f64> = c
        .rules()
        .rules()
        .iter()
        .map(|r| r.term_indices().map(|t| p[t]).into_iter().fold(1.0, f64::min))
        .collect();
    let (mut sum_q, mut sum_l, mut sum_r) = (0.0, 0.0, 0.0);
    for (q, v) in q.iter().zip(c.rule_outputs()) {
        sum_q += q;
        sum_l += q * v[0];
        sum_r += q * v[1];
    }
    let (lo, hi) = c.params().output_bounds();
    let a = if sum_q > 0.0 {
        [(sum_l / sum_q).clamp(lo, hi), (sum_r / sum_q).clamp(lo, hi)]
    } else {
        [0.0f64.clamp(lo, hi); 2]
    };
    (Accelerations::from_paper(a), q)
}

fn bits(a: Accelerations) -> [u64; 2] {
    [a.left.to_bits(), a.right.to_bits()]
}

/// 96 rules: Table I, then Table I again under new numbers with other consequents, so that the
/// rule sets span two 64-bit words.
fn two_word_rule_base() -> RuleBase {
    let paper = RuleBase::paper_all();
    let again = paper.rules().iter().map(|r| {
        let mut r = r.mirrored();
        r.id += 100;
        r
    });
    RuleBase::new(paper.rules().iter().cloned().chain(again).collect()).expect("distinct numbers")
}

#[test]
fn skipping_unfired_rules_is_bit_identical_to_the_dense_sums() {
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(15);
    let controllers = [
        Controller::default(),
        Controller::new(Params::paper_initial(), RuleBase::paper38()),
        Controller::new(Params::paper_tuned(), two_word_rule_base()),
    ];
    let (mut fired, mut fired_beyond_64) = ([0usize; 3], 0);
    for k in 0..200_000 {
        let input = odd_inputs(&mut rng, (-0.1, 3.0), 4.0, (-0.05, 0.2));
        let (i, c) = (k % 3, &controllers[k % 3]);
        let (want, want_q) = dense_reference(c, &input);
        assert_eq!(bits(c.infer(&input)), bits(want), "{input:?}, controller {i}");
        let mut q = vec![f64::NAN; c.rules().len()];
        assert_eq!(bits(c.infer_explained(&input, &mut q)), bits(want), "{input:?}, controller {i}");
        assert_eq!(
            q.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            want_q.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
        fired[i] += want_q.iter().filter(|&&v| v > 0.0).count();
        fired_beyond_64 += want_q.iter().skip(64).filter(|&&v| v > 0.0).count();
    }
    // The inputs reach many rules, also in the second word of the 96-rule base.
    assert!(fired.iter().all(|&n| n > 100_000) && fired_beyond_64 > 50_000, "{fired:?}, {fired_beyond_64}");
}

fn distance() -> impl Strategy<Value = f64> {
    prop_oneof![8 => 0.0..3.0f64, 1 => Just(f64::NAN), 1 => Just(f64::INFINITY), 1 => -1.0..0.0f64]
}

fn any_input() -> impl Strategy<Value = Inputs> {
    (
        distance(),
        distance(),
        distance(),
        prop_oneof![8 => -7.0..7.0f64, 1 => Just(f64::NAN)],
        prop_oneof![8 => -0.05..0.2f64, 1 => Just(f64::NAN), 1 => Just(f64::INFINITY)],
    )
        .prop_map(|(d_left, d_front, d_right, target_bearing, speed)| Inputs {
            d_left,
            d_front,
            d_right,
            target_bearing,
            speed,
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn outputs_are_finite_and_within_the_output_centres(inputs in any_input(), tuned in any::<bool>(), paper38 in any::<bool>()) {
        let params = if tuned { Params::paper_tuned() } else { Params::paper_initial() };
        let rules = if paper38 { RuleBase::paper38() } else { RuleBase::paper_all() };
        let (lo, hi) = params.output_bounds();
        let a = Controller::new(params, rules).infer(&inputs).to_paper();
        for v in a {
            prop_assert!(v.is_finite());
            prop_assert!((lo - 1e-12..=hi + 1e-12).contains(&v), "{v} outside [{lo}, {hi}]");
        }
    }

    #[test]
    fn mirror_symmetry_with_paper_initial(d_l in 0.0..3.0f64, d_f in 0.0..3.0f64, d_r in 0.0..3.0f64, bearing in -3.1..3.1f64, speed in 0.0..0.16f64) {
        let c = Controller::new(Params::paper_initial(), RuleBase::paper_all());
        let input = Inputs { d_left: d_l, d_front: d_f, d_right: d_r, target_bearing: bearing, speed };
        let mut q = [0.0; 48];
        let a = c.infer_explained(&input, &mut q);
        let asymmetric = [15usize, 21, 22, 39, 45, 46];
        prop_assume!(asymmetric.iter().all(|&id| q[id - 1] == 0.0));
        let mirror = Inputs { d_left: d_r, d_right: d_l, target_bearing: -bearing, ..input };
        let b = c.infer(&mirror);
        prop_assert!((a.left - b.right).abs() < 1e-12 && (a.right - b.left).abs() < 1e-12, "{a:?} vs mirrored {b:?}");
    }
}

/// Five odd values as controller inputs: the three distances in `distance`, the bearing within
/// ±`bearing`, the speed in `speed` (drawn in field order).
fn odd_inputs(
    rng: &mut rand_chacha::ChaCha8Rng,
    distance: (f64, f64),
    bearing: f64,
    speed: (f64, f64),
) -> Inputs {
    Inputs {
        d_left: odd_value(rng, distance.0, distance.1),
        d_front: odd_value(rng, distance.0, distance.1),
        d_right: odd_value(rng, distance.0, distance.1),
        target_bearing: odd_value(rng, -bearing, bearing),
        speed: odd_value(rng, speed.0, speed.1),
    }
}

/// One input value: in the working range mostly, else one of the values that break arithmetic
/// (NaN, ±∞, ±0, subnormals, ±1e300, the extremes of f64).
fn odd_value(rng: &mut rand_chacha::ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    use rand::Rng;
    match rng.random_range(0..24) {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => f64::NEG_INFINITY,
        3 => f64::MIN_POSITIVE * rng.random::<f64>(), // subnormal
        4 => -f64::MIN_POSITIVE * rng.random::<f64>(),
        5 => {
            if rng.random() {
                0.0
            } else {
                -0.0
            }
        }
        6 => {
            if rng.random() {
                1e300
            } else {
                -1e300
            }
        }
        7 => {
            if rng.random() {
                f64::MAX
            } else {
                f64::MIN
            }
        }
        _ => rng.random_range(lo..hi),
    }
}

#[test]
fn a_million_odd_inputs_give_finite_outputs_within_the_output_centres() {
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(14);
    let controllers: Vec<(Controller, (f64, f64))> = [Params::paper_tuned(), Params::paper_initial()]
        .into_iter()
        .flat_map(|p| [RuleBase::paper_all(), RuleBase::paper38()].map(|r| (p.clone(), r)))
        .map(|(p, r)| {
            let bounds = p.output_bounds();
            (Controller::new(p, r), bounds)
        })
        .collect();
    for k in 0..1_000_000 {
        let inputs = odd_inputs(&mut rng, (-1.0, 4.0), 10.0, (-0.3, 0.3));
        let (c, (lo, hi)) = &controllers[k % controllers.len()];
        for v in c.infer(&inputs).to_paper() {
            assert!(v.is_finite() && (lo - 1e-12..=hi + 1e-12).contains(&v), "{inputs:?} gave {v}");
        }
    }
}
