//! Membership functions of the paper's eqs 1–3.
//!
//! All three are piecewise linear with a centre `m` and a width `σ`; the paper's S- and Z-types are
//! half-open ramps that saturate at 1 beyond the centre. Evaluation is branch-light and total: a
//! NaN input yields 0 membership (the comparisons all fail), never NaN.

use serde::{Deserialize, Serialize};

/// The shape of one linguistic term.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Shape {
    /// Eq 1: `1 − 2|u − m|/σ` on the open interval `(m − σ/2, m + σ/2)`, 0 elsewhere.
    Triangle,
    /// Eq 2: 0 below `m − σ/2`, 1 above `m`, linear between (a rising ramp).
    S,
    /// Eq 3: 1 below `m`, 0 above `m + σ/2`, linear between (a falling ramp).
    Z,
}

impl Shape {
    /// Degree of membership of `u` in the term with centre `m` and width `sigma` (σ > 0).
    ///
    /// Returns a value in `[0, 1]`; NaN inputs give 0.
    #[inline]
    pub fn eval(self, u: f64, m: f64, sigma: f64) -> f64 {
        self.eval_lanes(&[u], m, sigma)[0]
    }

    /// [`Shape::eval`] of `N` inputs side by side (the one definition of eqs 1–3; `eval` is
    /// `N` = 1). The shape is chosen once for all lanes, so each step is a straight loop over
    /// the lanes that the compiler vectorises.
    #[inline(always)]
    pub fn eval_lanes<const N: usize>(self, u: &[f64; N], m: f64, sigma: f64) -> [f64; N] {
        let half = 0.5 * sigma;
        let mut p = [0.0f64; N];
        for i in 0..N {
            p[i] = 1.0 - (u[i] - m).abs() / half;
        }
        match self {
            Shape::Triangle => {}
            Shape::S => {
                for i in 0..N {
                    p[i] = if u[i] > m { 1.0 } else { p[i] };
                }
            }
            Shape::Z => {
                for i in 0..N {
                    p[i] = if u[i] < m { 1.0 } else { p[i] };
                }
            }
        }
        // Clip the outside of the support; NaN in `p` (from a NaN `u`) fails the comparison and
        // becomes 0 too.
        for v in &mut p {
            *v = if *v > 0.0 { *v } else { 0.0 };
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use super::Shape::*;

    #[test]
    fn triangle_breakpoints() {
        // CENTER of eq 15: m = 0, σ = 90 → support (−45, 45).
        assert_eq!(Triangle.eval(0.0, 0.0, 90.0), 1.0);
        assert_eq!(Triangle.eval(-45.0, 0.0, 90.0), 0.0);
        assert_eq!(Triangle.eval(45.0, 0.0, 90.0), 0.0);
        assert_eq!(Triangle.eval(22.5, 0.0, 90.0), 0.5);
        assert_eq!(Triangle.eval(-22.5, 0.0, 90.0), 0.5);
        assert_eq!(Triangle.eval(100.0, 0.0, 90.0), 0.0);
    }

    #[test]
    fn s_type_breakpoints() {
        // FAR of eq 15: m = 100, σ = 160 → rises from 20 to 100.
        assert_eq!(S.eval(20.0, 100.0, 160.0), 0.0);
        assert_eq!(S.eval(10.0, 100.0, 160.0), 0.0);
        assert_eq!(S.eval(60.0, 100.0, 160.0), 0.5);
        assert_eq!(S.eval(100.0, 100.0, 160.0), 1.0);
        assert_eq!(S.eval(255.0, 100.0, 160.0), 1.0);
    }

    #[test]
    fn z_type_breakpoints() {
        // NEAR of eq 15: m = 20, σ = 160 → falls from 20 to 100.
        assert_eq!(Z.eval(0.0, 20.0, 160.0), 1.0);
        assert_eq!(Z.eval(20.0, 20.0, 160.0), 1.0);
        assert_eq!(Z.eval(60.0, 20.0, 160.0), 0.5);
        assert_eq!(Z.eval(100.0, 20.0, 160.0), 0.0);
        assert_eq!(Z.eval(200.0, 20.0, 160.0), 0.0);
    }

    #[test]
    fn lanes_equal_single_evaluations() {
        let u = [-50.0, 0.0, 19.9, 20.0, 60.0, 100.0, f64::NAN, f64::INFINITY];
        for shape in [Triangle, S, Z] {
            let lanes = shape.eval_lanes(&u, 20.0, 160.0);
            for (x, p) in u.iter().zip(lanes) {
                assert_eq!(p.to_bits(), shape.eval(*x, 20.0, 160.0).to_bits(), "{shape:?} at {x}");
            }
        }
    }

    #[test]
    fn non_finite_inputs_are_defined() {
        for shape in [Triangle, S, Z] {
            assert_eq!(shape.eval(f64::NAN, 0.0, 10.0), 0.0);
        }
        assert_eq!(S.eval(f64::INFINITY, 0.0, 10.0), 1.0);
        assert_eq!(Z.eval(f64::NEG_INFINITY, 0.0, 10.0), 1.0);
        assert_eq!(Triangle.eval(f64::INFINITY, 0.0, 10.0), 0.0);
    }
}
