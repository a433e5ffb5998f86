//! Drawing the sensors' errors of a [`NoiseModel`] from the episode's seeded generator: the
//! exact readings of a control period in, what the robot's sensors report out.
//!
//! Every reading draws the same random numbers whatever it turns out to be, so two runs with the
//! same seed that differ in one reading still share the draws of all the others.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use crate::robot::noise::{FaultKind, NoiseModel};
use crate::robot::sonar::{COUNT, MAX_RANGE, MIN_RANGE};
use crate::robot::{Odometry, Sensors, SonarGroups};

/// A noise model with its generator and what it holds between periods.
#[derive(Clone, Debug)]
pub(super) struct SensorNoise {
    model: NoiseModel,
    rng: ChaCha8Rng,
    /// Each wheel's odometer scale (1 + slip + mismatch), drawn at the start.
    wheel_scale: [f64; 2],
    /// The last reading each sonar reported (what a frozen sonar repeats).
    last: [f64; COUNT],
    /// A frozen sonar's reading, once it has failed.
    frozen: [Option<f64>; COUNT],
}

impl SensorNoise {
    pub fn new(model: NoiseModel, seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let o = &model.odometry;
        let mut uniform = |lo: f64, hi: f64| if hi > lo { rng.random_range(lo..=hi) } else { lo };
        let slip = uniform(0.0, o.slip);
        let wheel_scale = [(); 2].map(|_| 1.0 + slip + uniform(-o.wheel_mismatch, o.wheel_mismatch));
        SensorNoise { model, rng, wheel_scale, last: [MAX_RANGE; COUNT], frozen: [None; COUNT] }
    }

    /// The model the errors are drawn from.
    pub fn model(&self) -> &NoiseModel {
        &self.model
    }

    /// The cosine of the largest incidence at which a flat surface still echoes, if any.
    pub fn specular_cos(&self) -> Option<f32> {
        self.model.sonar.specular_incidence_deg.map(|a| (a.to_radians() as f32).cos())
    }

    /// What the sensors report at `time` when they would read `exact`.
    pub fn corrupt(&mut self, exact: Sensors, time: f64) -> Sensors {
        if self.model.is_exact() {
            return exact;
        }
        let mut out = exact;
        for reading in out.sonar.iter_mut() {
            *reading = self.sonar(*reading);
        }
        for f in &self.model.faults {
            if time + 1e-9 >= f.from_s {
                out.sonar[f.sonar] = match f.kind {
                    FaultKind::Dead => MAX_RANGE,
                    FaultKind::StuckAt(d) => d,
                    FaultKind::Frozen => *self.frozen[f.sonar].get_or_insert(self.last[f.sonar]),
                };
            }
        }
        self.last = out.sonar;
        out.groups = SonarGroups::from_readings(&out.sonar);
        out.odometry =
            Odometry { left: self.wheel(exact.odometry.left, 0), right: self.wheel(exact.odometry.right, 1) };
        out
    }

    /// One sonar reading: a missed echo, a short spurious reading, or the echo with range noise.
    fn sonar(&mut self, exact: f64) -> f64 {
        let s = &self.model.sonar;
        let (miss, short, n): (f64, f64, f64) =
            (self.rng.random(), self.rng.random(), self.rng.sample(StandardNormal));
        let echo = exact < MAX_RANGE;
        let reading = if echo && miss < s.missed_echo_probability {
            MAX_RANGE
        } else if short < s.short_reading_probability && s.short_rate_per_m > 0.0 {
            // The beam model's short term: exponential, truncated to [0, exact]. `short` is
            // uniform in [0, p); rescaled it is the quantile.
            let u = short / s.short_reading_probability;
            let l = s.short_rate_per_m;
            -(1.0 - u * (1.0 - (-l * exact).exp())).ln() / l
        } else if echo {
            exact + n * (s.sigma_m + s.range_fraction * exact)
        } else {
            exact
        };
        reading.clamp(MIN_RANGE, MAX_RANGE)
    }

    /// One wheel's odometer reading: biased, plus per-reading noise.
    fn wheel(&mut self, exact: f64, wheel: usize) -> f64 {
        let o = &self.model.odometry;
        let n: f64 = self.rng.sample(StandardNormal);
        exact * self.wheel_scale[wheel] + n * (o.sigma_m_s + o.speed_fraction * exact.abs())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::TargetReading;
    use crate::robot::noise::SonarFault;

    fn at(distance: f64) -> Sensors {
        let sonar = [distance; COUNT];
        Sensors {
            sonar,
            groups: SonarGroups::from_readings(&sonar),
            target: TargetReading { distance: 3.0, bearing: 0.5 },
            odometry: Odometry { left: 0.1, right: 0.1 },
        }
    }

    #[test]
    fn exact_model_changes_nothing() {
        let mut n = SensorNoise::new(NoiseModel::default(), 7);
        assert_eq!(n.corrupt(at(1.0), 0.0), at(1.0));
        assert_eq!(n.specular_cos(), None);
    }

    #[test]
    fn typical_levels_show_in_the_readings() {
        let mut n = SensorNoise::new(NoiseModel::typical(), 1);
        let (mut errors, mut missed) = (Vec::new(), 0);
        for k in 0..20_000 {
            for r in n.corrupt(at(1.5), k as f64 * 0.1).sonar {
                if r == MAX_RANGE {
                    missed += 1;
                } else {
                    errors.push(r - 1.5);
                }
            }
        }
        let total = 20_000.0 * COUNT as f64;
        let mean = errors.iter().sum::<f64>() / errors.len() as f64;
        let sd = (errors.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / errors.len() as f64).sqrt();
        // σ = 0.02 + 0.01 · 1.5 = 0.035 m; 5 % missed.
        assert!(mean.abs() < 0.001, "mean {mean}");
        assert!((sd - 0.035).abs() < 0.001, "sd {sd}");
        assert!((missed as f64 / total - 0.05).abs() < 0.003, "missed {}", missed as f64 / total);
        // The target sensor is exact.
        assert_eq!(n.corrupt(at(1.5), 0.0).target, at(1.5).target);
    }

    #[test]
    fn odometer_bias_is_fixed_per_episode_and_bounded() {
        let mut n = SensorNoise::new(NoiseModel::typical(), 3);
        let [l, r] = n.wheel_scale;
        // Slip over-reads both wheels alike (0 to 3 %), the mismatch splits them by up to ±0.5 %.
        assert!((0.995..=1.035).contains(&l) && (0.995..=1.035).contains(&r) && l != r);
        assert!((l - r).abs() <= 0.01);
        let mean = (0..5000).map(|_| n.corrupt(at(1.0), 0.0).odometry.left).sum::<f64>() / 5000.0;
        assert!((mean - 0.1 * l).abs() < 2e-4, "mean {mean} vs bias {}", 0.1 * l);
    }

    #[test]
    fn short_readings_fall_below_the_echo() {
        let mut model = NoiseModel::default();
        model.sonar.short_reading_probability = 1.0;
        model.sonar.short_rate_per_m = 2.0;
        let mut n = SensorNoise::new(model, 5);
        let readings: Vec<f64> = (0..2000).flat_map(|_| n.corrupt(at(1.2), 0.0).sonar).collect();
        assert!(readings.iter().all(|&r| (MIN_RANGE..=1.2).contains(&r)));
        let mean = readings.iter().sum::<f64>() / readings.len() as f64;
        // Exponential of rate 2 truncated at 1.2 m: mean 1/λ − z·e^{−λz}/(1 − e^{−λz}) ≈ 0.37 m.
        assert!((mean - 0.372).abs() < 0.02, "mean {mean}");
    }

    #[test]
    fn faults_start_on_time() {
        let model = NoiseModel {
            faults: vec![
                SonarFault { sonar: 0, from_s: 1.0, kind: FaultKind::Dead },
                SonarFault { sonar: 4, from_s: 1.0, kind: FaultKind::Frozen },
                SonarFault { sonar: 8, from_s: 0.0, kind: FaultKind::StuckAt(0.3) },
            ],
            ..NoiseModel::default()
        };
        let mut n = SensorNoise::new(model, 0);
        let s = n.corrupt(at(1.0), 0.5);
        assert_eq!((s.sonar[0], s.sonar[4], s.sonar[8]), (1.0, 1.0, 0.3));
        assert_eq!(s.groups.left, 0.3);
        let s = n.corrupt(at(0.5), 1.0);
        assert_eq!((s.sonar[0], s.sonar[4], s.sonar[3]), (MAX_RANGE, 1.0, 0.5));
        let s = n.corrupt(at(0.2), 5.0);
        assert_eq!(s.sonar[4], 1.0, "a frozen sonar keeps its last reading");
    }
}
