//! Export to the FuzzyLite Language (FLL), so the controller loads in fuzzylite 7, QtFuzzyLite
//! and pyfuzzylite 8 and gives the same outputs.
//!
//! The FLL speaks the paper's units and sign convention (cm, degrees with negative = left, cm/s,
//! cm/s²). The paper's S- and Z-types are FLL `Ramp`s, its triangle a `Triangle`; the outputs are
//! `Constant` singletons with a `WeightedAverage` defuzzifier and no aggregation, which is exactly
//! eqs 4–5. `default: 0` is the no-rule-fired answer of [`Controller`](super::Controller).

use std::fmt::Write;

use super::membership::Shape;
use super::params::Params;
use super::rules::RuleBase;
use super::terms::{Accel, INPUT_NAMES, INPUT_TERM_TABLE, INPUT_TERMS, OUTPUT_NAMES};

/// Ranges of the input variables in FLL (informative: `lock-range: false`, nothing is clipped).
const INPUT_RANGES: [(f64, f64); 5] =
    [(0.0, 255.0), (0.0, 255.0), (0.0, 255.0), (-180.0, 180.0), (0.0, 15.0)];

/// Writes the controller as an FLL engine.
pub fn to_fll(params: &Params, rules: &RuleBase, name: &str) -> String {
    let mut s = String::new();
    let (m, sigma, n) = (params.m(), params.sigma(), params.n());
    // `writeln!` into a String cannot fail.
    let mut line = |text: String| {
        s.push_str(&text);
        s.push('\n');
    };
    line(format!("Engine: {name}"));
    line("description: Zhu & Yang neurofuzzy navigation controller (paper units: cm, deg with negative = left, cm/s, cm/s^2)".into());
    for (input, var) in INPUT_NAMES.iter().enumerate() {
        line(format!("InputVariable: {var}"));
        line("  enabled: true".into());
        let (lo, hi) = INPUT_RANGES[input];
        line(format!("  range: {} {}", num(lo), num(hi)));
        line("  lock-range: false".into());
        for j in (0..INPUT_TERMS).filter(|&j| INPUT_TERM_TABLE[j].input == input) {
            let t = INPUT_TERM_TABLE[j];
            let (c, half) = (m[j], 0.5 * sigma[j]);
            let term = match t.shape {
                Shape::S => format!("Ramp {} {}", num(c - half), num(c)),
                Shape::Z => format!("Ramp {} {}", num(c + half), num(c)),
                Shape::Triangle => format!("Triangle {} {} {}", num(c - half), num(c), num(c + half)),
            };
            line(format!("  term: {} {term}", t.name));
        }
    }
    for (l, var) in OUTPUT_NAMES.iter().enumerate() {
        let lo = n[l].iter().copied().fold(f64::INFINITY, f64::min);
        let hi = n[l].iter().copied().fold(f64::NEG_INFINITY, f64::max);
        line(format!("OutputVariable: {var}"));
        line("  enabled: true".into());
        line(format!("  range: {} {}", num(lo), num(hi)));
        line("  lock-range: false".into());
        line("  aggregation: none".into());
        line("  defuzzifier: WeightedAverage TakagiSugeno".into());
        line(format!("  default: {}", num(0.0f64.clamp(params.output_bounds().0, params.output_bounds().1))));
        line("  lock-previous: false".into());
        for a in Accel::ALL {
            line(format!("  term: {} Constant {}", a.name(), num(n[l][a.index()])));
        }
    }
    line("RuleBlock: rules".into());
    line("  enabled: true".into());
    line("  conjunction: Minimum".into());
    line("  disjunction: none".into());
    line("  implication: none".into());
    line("  activation: General".into());
    for r in rules.rules() {
        let w = &r.when;
        let mut rule = String::new();
        let _ = write!(
            rule,
            "  rule: if d_l is {} and d_f is {} and d_r is {} and theta_d is {} and r_s is {} then a_l is {} and a_r is {}",
            w.d_l.name(),
            w.d_f.name(),
            w.d_r.name(),
            w.theta_d.name(),
            w.r_s.name(),
            r.then.a_l.name(),
            r.then.a_r.name()
        );
        line(rule);
    }
    s
}

/// Shortest text that parses back to the same `f64`, always with a decimal point.
fn num(v: f64) -> String {
    let t = format!("{v:?}");
    if t == "-0.0" { "0.0".into() } else { t }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_numbers_appear_as_printed() {
        let fll = to_fll(&Params::paper_tuned(), &RuleBase::paper_all(), "nf");
        assert!(fll.contains("  term: FAR Ramp 14.0 94.0\n"), "{fll}");
        assert!(fll.contains("  term: NEAR Ramp 98.0 18.0\n"));
        assert!(fll.contains("  term: LEFT Ramp -3.0 -48.0\n"));
        assert!(fll.contains("  term: CENTER Triangle -45.0 0.0 45.0\n"));
        assert!(fll.contains("  term: RIGHT Ramp 2.0 47.0\n"));
        assert!(fll.contains("  term: SLOW Ramp 9.2 1.2\n"));
        assert!(fll.contains("  term: PB Constant 9.5\n"));
        assert_eq!(fll.matches("  rule: ").count(), 48);
        assert!(fll.contains(
            "rule: if d_l is NEAR and d_f is NEAR and d_r is FAR and theta_d is CENTER and r_s is SLOW then a_l is Z and a_r is NB"
        ));
        let names: Vec<_> = fll.lines().filter_map(|l| l.strip_prefix("InputVariable: ")).collect();
        assert_eq!(names, ["d_l", "d_f", "d_r", "theta_d", "r_s"]);
    }
}
