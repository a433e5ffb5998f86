//! The controller's parameters: 11 input centres `m_ij`, 11 widths `σ_ij` and 10 output centres
//! `n_ls`, in the paper's units (cm, degrees with negative = left, cm/s, cm/s²), so that eq 15 and
//! eq 20 read here exactly as printed.

use serde::{Deserialize, Serialize};

pub use super::terms::TUNABLE;
use super::terms::{INPUT_TERM_TABLE, INPUT_TERMS, OUTPUT_TERMS, output_index, term_index};
use crate::ron_file::{Finite, Positive, RonFile};

/// Why a parameter set is unusable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamsError {
    /// A width is not a finite number above 0.
    #[error("width σ[{index}] must be a finite number greater than 0, found {value}")]
    BadWidth {
        /// Position in eq 7's order.
        index: usize,
        /// The value found.
        value: f64,
    },
    /// A centre is not finite.
    #[error("{what}[{index}] must be a finite number, found {value}")]
    NotFinite {
        /// Which vector (`m` or `n`).
        what: &'static str,
        /// Position in eq 7's order.
        index: usize,
        /// The value found.
        value: f64,
    },
}

/// A validated parameter set. Build one with [`Params::new`], a preset, or [`Params::load`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ParamsFile", into = "ParamsFile")]
pub struct Params {
    m: [f64; INPUT_TERMS],
    sigma: [f64; INPUT_TERMS],
    n: [[f64; OUTPUT_TERMS]; 2],
}

impl Default for Params {
    /// The library's default is the paper's tuned set, eq 20.
    fn default() -> Self {
        Params::paper_tuned()
    }
}

const PAPER_SIGMA: [f64; INPUT_TERMS] =
    [160.0, 160.0, 160.0, 160.0, 160.0, 160.0, 90.0, 90.0, 90.0, 16.0, 16.0];

impl Params {
    /// Validates and builds a parameter set. `m` and `sigma` are in the order of eq 7
    /// (`m_11, m_12, m_21, …, m_52`); `n[0]` are the left wheel's `n_11..n_15` (PB, PS, Z, NS, NB),
    /// `n[1]` the right wheel's.
    pub fn new(
        m: [f64; INPUT_TERMS],
        sigma: [f64; INPUT_TERMS],
        n: [[f64; OUTPUT_TERMS]; 2],
    ) -> Result<Self, ParamsError> {
        for (index, &value) in m.iter().enumerate() {
            if !value.is_finite() {
                return Err(ParamsError::NotFinite { what: "m", index, value });
            }
        }
        for (index, &value) in sigma.iter().enumerate() {
            if !(value.is_finite() && value > 0.0) {
                return Err(ParamsError::BadWidth { index, value });
            }
        }
        for (index, &value) in n.iter().flatten().enumerate() {
            if !value.is_finite() {
                return Err(ParamsError::NotFinite { what: "n", index, value });
            }
        }
        Ok(Params { m, sigma, n })
    }

    /// The experience-based initial parameters, eq 15.
    pub fn paper_initial() -> Self {
        let n = [10.0, 5.0, 0.0, -5.0, -10.0];
        Params {
            m: [100.0, 20.0, 100.0, 20.0, 100.0, 20.0, -45.0, 0.0, 45.0, 2.0, 10.0],
            sigma: PAPER_SIGMA,
            n: [n, n],
        }
    }

    /// The parameters after the paper's LMS training, eq 20 (the library default).
    pub fn paper_tuned() -> Self {
        Params {
            m: [94.0, 18.0, 105.0, 22.0, 95.0, 19.0, -48.0, 0.0, 47.0, 1.2, 9.4],
            sigma: PAPER_SIGMA,
            n: [[9.5, 5.4, 0.0, -5.5, -9.3], [9.4, 5.6, 0.0, -5.3, -9.4]],
        }
    }

    /// Input centres `m_ij` in eq 7's order (paper units).
    pub fn m(&self) -> &[f64; INPUT_TERMS] {
        &self.m
    }
    /// Input widths `σ_ij` in eq 7's order (paper units).
    pub fn sigma(&self) -> &[f64; INPUT_TERMS] {
        &self.sigma
    }
    /// Output centres: `n()[l][s]`, `l` = 0 left / 1 right wheel, `s` = PB, PS, Z, NS, NB.
    pub fn n(&self) -> &[[f64; OUTPUT_TERMS]; 2] {
        &self.n
    }

    /// The 21 tunable centres of eq 7 as one vector `Z`.
    pub fn tunable(&self) -> [f64; TUNABLE] {
        std::array::from_fn(|k| {
            if k < INPUT_TERMS {
                self.m[k]
            } else {
                self.n[(k - INPUT_TERMS) / OUTPUT_TERMS][(k - INPUT_TERMS) % OUTPUT_TERMS]
            }
        })
    }

    /// The same widths with new centres `Z` (eq 7's order).
    pub fn with_tunable(&self, z: &[f64; TUNABLE]) -> Result<Self, ParamsError> {
        let m = std::array::from_fn(|j| z[j]);
        let n = std::array::from_fn(|wheel| std::array::from_fn(|s| z[output_index(wheel, s)]));
        Params::new(m, self.sigma, n)
    }

    /// The 11 degrees of membership `p_ij` (eqs 1–3) of a paper-unit input that is already
    /// sanitised ([`super::units::sanitize_paper`]).
    #[inline]
    pub fn memberships(&self, u: [f64; 5]) -> [f64; INPUT_TERMS] {
        std::array::from_fn(|j| {
            let t = &INPUT_TERM_TABLE[j];
            t.shape.eval(u[t.input], self.m[j], self.sigma[j])
        })
    }

    /// Smallest and largest output centre over both wheels: every output lies in this range.
    pub fn output_bounds(&self) -> (f64, f64) {
        let all = self.n.iter().flatten();
        let lo = all.clone().copied().fold(f64::INFINITY, f64::min);
        let hi = all.copied().fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    }
}

/// Parameter sets are RON files in the paper's units, one table per input and output.
impl RonFile for Params {}

// The file form: named fields per input, so a file reads like the paper's Fig 3.
#[derive(Serialize, Deserialize)]
#[serde(rename = "Params", deny_unknown_fields)]
struct ParamsFile {
    /// Centres m_ij (cm, degrees with negative = left, cm/s).
    centers: InputTable<Finite>,
    /// Widths σ_ij, same units.
    widths: InputTable<Positive>,
    /// Output centres n_1s of the left wheel's acceleration (cm/s²).
    a_l: OutputTable,
    /// Output centres n_2s of the right wheel's acceleration (cm/s²).
    a_r: OutputTable,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct InputTable<T> {
    d_l: DistanceTerms<T>,
    d_f: DistanceTerms<T>,
    d_r: DistanceTerms<T>,
    theta_d: DirectionTerms<T>,
    r_s: SpeedTerms<T>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct DistanceTerms<T> {
    far: T,
    near: T,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct DirectionTerms<T> {
    left: T,
    center: T,
    right: T,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SpeedTerms<T> {
    slow: T,
    fast: T,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct OutputTable {
    pb: Finite,
    ps: Finite,
    z: Finite,
    ns: Finite,
    nb: Finite,
}

/// The file's inputs by name, at their places in eq 7's order.
const D_L: usize = 0;
const D_F: usize = 1;
const D_R: usize = 2;
const THETA_D: usize = 3;
const R_S: usize = 4;

impl<T: Copy> InputTable<T> {
    fn to_array(&self, f: impl Fn(T) -> f64) -> [f64; INPUT_TERMS] {
        use super::terms::{Direction, Distance, Speed};
        let t = self;
        let mut a = [0.0; INPUT_TERMS];
        for (input, d) in [(D_L, &t.d_l), (D_F, &t.d_f), (D_R, &t.d_r)] {
            a[term_index(input, Distance::Far.offset())] = f(d.far);
            a[term_index(input, Distance::Near.offset())] = f(d.near);
        }
        a[term_index(THETA_D, Direction::Left.offset())] = f(t.theta_d.left);
        a[term_index(THETA_D, Direction::Center.offset())] = f(t.theta_d.center);
        a[term_index(THETA_D, Direction::Right.offset())] = f(t.theta_d.right);
        a[term_index(R_S, Speed::Slow.offset())] = f(t.r_s.slow);
        a[term_index(R_S, Speed::Fast.offset())] = f(t.r_s.fast);
        a
    }

    fn from_array(a: &[f64; INPUT_TERMS], f: impl Fn(f64) -> T) -> Self {
        use super::terms::{Direction, Distance, Speed};
        let distance = |input| DistanceTerms {
            far: f(a[term_index(input, Distance::Far.offset())]),
            near: f(a[term_index(input, Distance::Near.offset())]),
        };
        InputTable {
            d_l: distance(D_L),
            d_f: distance(D_F),
            d_r: distance(D_R),
            theta_d: DirectionTerms {
                left: f(a[term_index(THETA_D, Direction::Left.offset())]),
                center: f(a[term_index(THETA_D, Direction::Center.offset())]),
                right: f(a[term_index(THETA_D, Direction::Right.offset())]),
            },
            r_s: SpeedTerms {
                slow: f(a[term_index(R_S, Speed::Slow.offset())]),
                fast: f(a[term_index(R_S, Speed::Fast.offset())]),
            },
        }
    }
}

impl OutputTable {
    fn to_array(&self) -> [f64; OUTPUT_TERMS] {
        [self.pb.0, self.ps.0, self.z.0, self.ns.0, self.nb.0]
    }
    fn from_array(a: &[f64; OUTPUT_TERMS]) -> Self {
        OutputTable {
            pb: Finite(a[0]),
            ps: Finite(a[1]),
            z: Finite(a[2]),
            ns: Finite(a[3]),
            nb: Finite(a[4]),
        }
    }
}

impl TryFrom<ParamsFile> for Params {
    type Error = ParamsError;
    fn try_from(f: ParamsFile) -> Result<Self, ParamsError> {
        Params::new(
            f.centers.to_array(|v| v.0),
            f.widths.to_array(|v| v.0),
            [f.a_l.to_array(), f.a_r.to_array()],
        )
    }
}

impl From<Params> for ParamsFile {
    fn from(p: Params) -> Self {
        ParamsFile {
            centers: InputTable::from_array(&p.m, Finite),
            widths: InputTable::from_array(&p.sigma, Positive),
            a_l: OutputTable::from_array(&p.n[0]),
            a_r: OutputTable::from_array(&p.n[1]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn ron_round_trip_keeps_every_number() {
        for p in [Params::paper_initial(), Params::paper_tuned()] {
            let text = p.to_ron().unwrap();
            let back = Params::from_ron(&text, Path::new("mem.ron")).unwrap();
            assert_eq!(back, p);
        }
    }

    #[test]
    fn zero_width_is_rejected_with_its_line() {
        let text = Params::paper_tuned().to_ron().unwrap().replacen("160.0", "0.0", 7);
        let err = Params::from_ron(&text, Path::new("bad.ron")).unwrap_err();
        assert!(err.message.contains("greater than 0"), "{err}");
        let line = text.lines().position(|l| l.contains("0.0") && l.contains("far")).unwrap();
        assert!(err.line > 0 && err.line >= line, "{err}");
        assert!(err.to_string().starts_with("bad.ron:"), "{err}");
    }

    #[test]
    fn invalid_values_are_rejected() {
        let p = Params::paper_tuned();
        let mut sigma = *p.sigma();
        sigma[3] = -1.0;
        assert_eq!(Params::new(*p.m(), sigma, *p.n()), Err(ParamsError::BadWidth { index: 3, value: -1.0 }));
        let mut m = *p.m();
        m[7] = f64::NAN;
        assert!(matches!(
            Params::new(m, *p.sigma(), *p.n()),
            Err(ParamsError::NotFinite { what: "m", index: 7, .. })
        ));
        let mut z = p.tunable();
        z[20] = f64::INFINITY;
        assert!(p.with_tunable(&z).is_err());
    }

    #[test]
    fn tunable_vector_follows_eq_7() {
        let z = Params::paper_tuned().tunable();
        assert_eq!(&z[..11], &[94.0, 18.0, 105.0, 22.0, 95.0, 19.0, -48.0, 0.0, 47.0, 1.2, 9.4]);
        assert_eq!(&z[11..16], &[9.5, 5.4, 0.0, -5.5, -9.3]);
        assert_eq!(&z[16..], &[9.4, 5.6, 0.0, -5.3, -9.4]);
        assert_eq!(Params::paper_tuned().with_tunable(&z).unwrap(), Params::paper_tuned());
    }
}
