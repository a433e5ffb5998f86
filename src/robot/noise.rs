//! How the robot's sensors err: sonar range noise, missed echoes, specular misses and short
//! spurious readings; odometer noise and wheel slip; sensors that fail during an episode.
//!
//! This is data only (what a `noise:` section of a world file or a `--noise FILE.ron` holds);
//! the simulator draws from it with the episode's seed. Every level defaults to zero: a
//! [`NoiseModel::default()`] is exact sensing, the paper's assumption.
//!
//! ```
//! use neurofuzzy_nav::robot::noise::NoiseModel;
//! let typical = NoiseModel::typical();
//! assert_eq!(typical.sonar.sigma_m, 0.02);
//! assert_eq!(typical.scaled(2.0).sonar.missed_echo_probability, 0.10);
//! assert!(NoiseModel::default().is_exact());
//! ```

use serde::{Deserialize, Deserializer, Serialize};

use super::sonar::{COUNT, MAX_RANGE, MIN_RANGE};
use crate::ron_file::RonFile;

/// Every imperfection of the robot's sensors in one episode.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NoiseModel {
    /// The sonars' errors.
    pub sonar: SonarNoise,
    /// The odometer's errors.
    pub odometry: OdometryNoise,
    /// Sonars that fail during the episode.
    pub faults: Vec<SonarFault>,
}

/// Errors of every sonar reading.
///
/// A reading with an echo gets Gaussian noise of standard deviation `sigma_m + range_fraction ·
/// range` (Stage's ranger model; ultrasonic rangers are good to about 1 % of the reading). With
/// probability `missed_echo_probability` the echo is lost and the sonar reads its maximum range;
/// with probability `short_reading_probability` it reads a spurious short distance instead
/// (crosstalk, dust: the beam model's exponential "short" term, rate `short_rate_per_m`). A flat
/// surface met at more than `specular_incidence_deg` from its normal reflects the pulse away
/// (specular miss): the sonar does not hear it at all.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SonarNoise {
    /// Constant part of the range noise's standard deviation, m.
    #[serde(deserialize_with = "non_negative")]
    pub sigma_m: f64,
    /// Part of the standard deviation proportional to the range (0.01 = 1 % of the reading).
    #[serde(deserialize_with = "non_negative")]
    pub range_fraction: f64,
    /// Chance that a reading misses its echo and reads the maximum range.
    #[serde(deserialize_with = "probability")]
    pub missed_echo_probability: f64,
    /// Chance of a spurious short reading.
    #[serde(deserialize_with = "probability")]
    pub short_reading_probability: f64,
    /// Rate of the short readings' exponential distribution, 1/m (higher: shorter readings).
    #[serde(deserialize_with = "non_negative")]
    pub short_rate_per_m: f64,
    /// Flat surfaces met at a larger incidence (from their normal) are not heard, degrees in
    /// (0, 90]; none: every surface echoes.
    #[serde(deserialize_with = "incidence")]
    pub specular_incidence_deg: Option<f64>,
}

/// Errors of the odometer's wheel speeds.
///
/// Each wheel's reading is its true ground speed times `1 + s + k`: `s`, the same for both
/// wheels, drawn once per episode uniformly in [0, `slip`] (the wheels turn more than the floor
/// moves: the distance is over-read), and `k`, each wheel's own, uniformly in ±`wheel_mismatch`
/// (unequal wheel diameters, the systematic error that bends a dead-reckoned straight line);
/// plus Gaussian noise of standard deviation `sigma_m_s + speed_fraction · |speed|` drawn every
/// control period.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OdometryNoise {
    /// Largest slip, as a fraction of the speed (0.03 = 3 %), below 1.
    #[serde(deserialize_with = "non_negative")]
    pub slip: f64,
    /// Largest scale error of one wheel against the other, as a fraction (0.005 = 0.5 %).
    #[serde(deserialize_with = "non_negative")]
    pub wheel_mismatch: f64,
    /// Constant part of the per-reading noise's standard deviation, m/s.
    #[serde(deserialize_with = "non_negative")]
    pub sigma_m_s: f64,
    /// Part of the per-reading standard deviation proportional to the wheel speed.
    #[serde(deserialize_with = "non_negative")]
    pub speed_fraction: f64,
}

/// A sonar that fails at a time and stays failed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SonarFault {
    /// Which sonar: 0 (at −80°, rightmost) to 8 (at +80°).
    pub sonar: usize,
    /// When it fails, s from the episode's start.
    #[serde(deserialize_with = "non_negative")]
    pub from_s: f64,
    /// How it fails.
    pub kind: FaultKind,
}

/// How a sonar fails.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum FaultKind {
    /// Hears nothing: reads the maximum range.
    Dead,
    /// Repeats the last reading it made before failing.
    Frozen,
    /// Reads this distance, m.
    StuckAt(f64),
}

/// A value of a noise model that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("noise: {field}: {message}")]
pub struct NoiseError {
    /// The field, e.g. `sonar.sigma_m` or `faults[2].sonar`.
    pub field: String,
    /// The fault it belongs to, if it is one of a fault's.
    pub fault: Option<usize>,
    /// What is wrong.
    pub message: String,
}

impl NoiseModel {
    /// A documented ultrasonic profile: σ = 2 cm + 1 % of the range (Polaroid-class accuracy,
    /// Stage's two-term model), 5 % missed echoes (the beam model's max-range weight), no echo
    /// from flat surfaces met beyond 40° (side-lobe echoes were seen out to about 42°); up to 3 %
    /// wheel slip, wheels mismatched by up to ±0.5 % (an uncalibrated robot's few degrees of
    /// heading error per metre) and 2 % + 2 mm/s odometer noise. No short readings, no faults.
    pub fn typical() -> Self {
        NoiseModel {
            sonar: SonarNoise {
                sigma_m: 0.02,
                range_fraction: 0.01,
                missed_echo_probability: 0.05,
                short_reading_probability: 0.0,
                short_rate_per_m: 0.0,
                specular_incidence_deg: Some(40.0),
            },
            odometry: OdometryNoise {
                slip: 0.03,
                wheel_mismatch: 0.005,
                sigma_m_s: 0.002,
                speed_fraction: 0.02,
            },
            faults: Vec::new(),
        }
    }

    /// Every level times `k`: standard deviations, probabilities (capped at 1), slip and wheel
    /// mismatch. The
    /// specular angle, the short readings' rate and the faults are properties of the surfaces
    /// and the hardware, not levels, and stay.
    pub fn scaled(&self, k: f64) -> Self {
        let p = |v: f64| (v * k).min(1.0);
        let s = &self.sonar;
        let o = &self.odometry;
        NoiseModel {
            sonar: SonarNoise {
                sigma_m: s.sigma_m * k,
                range_fraction: s.range_fraction * k,
                missed_echo_probability: p(s.missed_echo_probability),
                short_reading_probability: p(s.short_reading_probability),
                ..s.clone()
            },
            odometry: OdometryNoise {
                slip: o.slip * k,
                wheel_mismatch: o.wheel_mismatch * k,
                sigma_m_s: o.sigma_m_s * k,
                speed_fraction: o.speed_fraction * k,
            },
            faults: self.faults.clone(),
        }
    }

    /// The model a command line names: `off` (exact sensing), `typical` ([`NoiseModel::typical`])
    /// or the path of a RON file holding one.
    pub fn named(spec: &str) -> Result<Self, crate::ron_file::FileError> {
        match spec {
            "off" => Ok(NoiseModel::default()),
            "typical" => Ok(NoiseModel::typical()),
            path => NoiseModel::load(std::path::Path::new(path)),
        }
    }

    /// Whether the sensors read exactly (all levels zero, no specular misses, no faults).
    pub fn is_exact(&self) -> bool {
        *self == NoiseModel::default()
    }

    /// Checks the values the parser checks field by field (for a model built in code), and the
    /// faults' sonars and distances.
    pub fn validate(&self) -> Result<(), NoiseError> {
        let s = &self.sonar;
        let o = &self.odometry;
        let fields = [
            ("sonar.sigma_m", check_non_negative(s.sigma_m)),
            ("sonar.range_fraction", check_non_negative(s.range_fraction)),
            ("sonar.missed_echo_probability", check_probability(s.missed_echo_probability)),
            ("sonar.short_reading_probability", check_probability(s.short_reading_probability)),
            ("sonar.short_rate_per_m", check_non_negative(s.short_rate_per_m)),
            ("sonar.specular_incidence_deg", s.specular_incidence_deg.map_or(Ok(0.0), check_incidence)),
            ("odometry.slip", check_non_negative(o.slip)),
            ("odometry.wheel_mismatch", check_non_negative(o.wheel_mismatch)),
            ("odometry.sigma_m_s", check_non_negative(o.sigma_m_s)),
            ("odometry.speed_fraction", check_non_negative(o.speed_fraction)),
        ];
        for (field, check) in fields {
            check.map_err(|message| NoiseError { field: field.into(), fault: None, message })?;
        }
        for (field, v) in [("odometry.slip", o.slip), ("odometry.wheel_mismatch", o.wheel_mismatch)] {
            if v >= 1.0 {
                let message = format!("must be below 1, found {v}");
                return Err(NoiseError { field: field.into(), fault: None, message });
            }
        }
        for (i, f) in self.faults.iter().enumerate() {
            let err = |field: &str, message: String| NoiseError {
                field: format!("faults[{i}].{field}"),
                fault: Some(i),
                message,
            };
            if f.sonar >= COUNT {
                return Err(err("sonar", format!("no sonar {} (they are 0 to {})", f.sonar, COUNT - 1)));
            }
            check_non_negative(f.from_s).map_err(|m| err("from_s", m))?;
            if let FaultKind::StuckAt(d) = f.kind
                && !(d.is_finite() && (MIN_RANGE..=MAX_RANGE).contains(&d))
            {
                return Err(err("kind", format!("StuckAt({d}): a sonar reads {MIN_RANGE} to {MAX_RANGE} m")));
            }
        }
        Ok(())
    }
}

impl RonFile for NoiseModel {
    fn check_parsed(&self, text: &str) -> Result<(), (usize, usize, String)> {
        self.validate().map_err(|e| {
            // The parser checks every other value itself; what is left is in a fault.
            let (line, column) = crate::ron_file::locate::locate(text, "faults", e.fault);
            (line, column, e.to_string())
        })
    }
}

pub(crate) fn check_non_negative(v: f64) -> Result<f64, String> {
    if v.is_finite() && v >= 0.0 { Ok(v) } else { Err(format!("expected a finite number ≥ 0, found {v}")) }
}

fn check_probability(v: f64) -> Result<f64, String> {
    if (0.0..=1.0).contains(&v) { Ok(v) } else { Err(format!("expected a probability in [0, 1], found {v}")) }
}

fn check_incidence(v: f64) -> Result<f64, String> {
    if v > 0.0 && v <= 90.0 { Ok(v) } else { Err(format!("expected an angle in (0, 90] degrees, found {v}")) }
}

fn non_negative<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    check_non_negative(f64::deserialize(d)?).map_err(serde::de::Error::custom)
}

fn probability<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    check_probability(f64::deserialize(d)?).map_err(serde::de::Error::custom)
}

fn incidence<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    Option::<f64>::deserialize(d)?.map(check_incidence).transpose().map_err(serde::de::Error::custom)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn typical_is_valid_and_scales() {
        let t = NoiseModel::typical();
        t.validate().unwrap();
        let d = t.scaled(2.0);
        d.validate().unwrap();
        assert_eq!(d.sonar.range_fraction, 0.02);
        assert_eq!(d.odometry.slip, 0.06);
        assert_eq!(d.sonar.specular_incidence_deg, Some(40.0));
        assert_eq!(t.scaled(100.0).sonar.missed_echo_probability, 1.0);
        assert!(!t.is_exact());
    }

    #[test]
    fn bad_values_are_named_with_their_line() {
        let text = "(\n  sonar: (\n    missed_echo_probability: 1.5,\n  ),\n)";
        let e = NoiseModel::from_ron(text, Path::new("n.ron")).unwrap_err();
        assert_eq!((e.line, e.column), (3, 30), "{e}");
        assert!(e.message.contains("probability"), "{e}");
        let text = "(\n  faults: [\n    (sonar: 9, from_s: 1.0, kind: Dead),\n  ],\n)";
        let e = NoiseModel::from_ron(text, Path::new("n.ron")).unwrap_err();
        assert_eq!((e.line, e.column), (3, 5), "{e}");
        assert!(e.message.contains("faults[0].sonar"), "{e}");
        let text = "(sonar: (specular_incidence_deg: Some(0.0)))";
        assert!(NoiseModel::from_ron(text, Path::new("n.ron")).is_err());
        let text = "(sonar: (sigma: 0.1))";
        let e = NoiseModel::from_ron(text, Path::new("n.ron")).unwrap_err();
        assert!(e.message.contains("sigma"), "{e}");
    }
}
