//! Approach: yielding to echoes that come closer faster than the robot's own motion explains.
//!
//! Why: movers crossing the robot's way hit it (the paper's controller only reacts to distance,
//! and a mover is NEAR too late to get out of its way). For each sonar, the reading's change
//! over a period is compared with what the robot's own speed would make of a still obstacle
//! (−v·cos of the sensor's angle). When something closes in at least `min_closing` m/s faster
//! than that, for `periods` periods running, and would arrive within `horizon` s, the robot stops
//! and lets it pass (its speed is capped at 0; the controller may still turn). Readings taken
//! while the robot turns faster than `max_turn_rate` are not compared (a turning cone sweeps
//! over obstacles), nor jumps faster than `max_closing` (an obstacle entering a cone's edge).

use serde::{Deserialize, Serialize};

use crate::robot::sonar::{ANGLES_DEG, COUNT, MAX_RANGE};

/// Settings of the approach strategy.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ApproachConfig {
    /// Yield to what would arrive within this time, s.
    pub horizon: f64,
    /// Closing speed beyond the robot's own that counts as an approach, m/s.
    pub min_closing: f64,
    /// Readings are compared only while the robot turns slower than this, rad/s.
    pub max_turn_rate: f64,
    /// Keep yielding this long after the last approach seen, s.
    pub hold: f64,
    /// Periods in a row the approach must be seen.
    pub periods: u32,
    /// Faster closing than this is a jump of the reading, not a mover, m/s.
    pub max_closing: f64,
}

impl Default for ApproachConfig {
    fn default() -> Self {
        ApproachConfig {
            horizon: 4.0,
            min_closing: 0.03,
            max_turn_rate: 0.1,
            hold: 1.0,
            periods: 3,
            max_closing: 0.35,
        }
    }
}

/// The approach detector's state.
#[derive(Clone, Debug, Default)]
pub struct Approach {
    config: ApproachConfig,
    previous: Option<[f64; COUNT]>,
    /// Per sonar, periods in a row its echo has closed in.
    closing_for: [u32; COUNT],
    until: f64,
    /// Periods in which the robot yielded.
    pub yields: u64,
}

impl Approach {
    /// A detector with no previous readings.
    pub fn new(config: ApproachConfig) -> Self {
        Approach { config, ..Default::default() }
    }

    /// Takes the period's readings and the robot's speed and turn rate; returns whether the
    /// robot should yield now.
    pub fn update(&mut self, sonar: &[f64; COUNT], speed: f64, turn_rate: f64, dt: f64, now: f64) -> bool {
        let previous = self.previous.replace(*sonar);
        let comparable = turn_rate.abs() <= self.config.max_turn_rate && dt > 0.0;
        for (i, a) in ANGLES_DEG.iter().enumerate() {
            let (d, p) = (sonar[i], previous.map_or(MAX_RANGE, |p| p[i]));
            let closes = comparable && d < MAX_RANGE && p < MAX_RANGE && {
                let rate = (d - p) / dt;
                let closing = -speed * a.to_radians().cos() - rate;
                (self.config.min_closing..=self.config.max_closing).contains(&closing)
                    && -rate > 0.0
                    && d / -rate < self.config.horizon
            };
            self.closing_for[i] = if closes { self.closing_for[i] + 1 } else { 0 };
            if self.closing_for[i] >= self.config.periods {
                self.until = now + self.config.hold;
            }
        }
        let yielding = now < self.until;
        self.yields += yielding as u64;
        yielding
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mover_closing_in_makes_the_robot_yield_a_still_wall_does_not() {
        let mut a = Approach::new(ApproachConfig::default());
        // Driving at 0.1 m/s towards a wall ahead: the front reading falls by 0.01 m a period,
        // as the robot's own motion explains.
        for k in 0..20 {
            let mut s = [MAX_RANGE; COUNT];
            s[4] = 2.0 - 0.01 * k as f64;
            assert!(!a.update(&s, 0.1, 0.0, 0.1, k as f64 * 0.1), "period {k}");
        }
        // Standing, with something coming from the right at 0.2 m/s, 0.6 m away (3 s): yield, and
        // keep yielding for the hold time after it stops closing.
        let mut a = Approach::new(ApproachConfig::default());
        let mut s = [MAX_RANGE; COUNT];
        s[1] = 0.6;
        assert!(!a.update(&s, 0.0, 0.0, 0.1, 0.0), "nothing to compare with yet");
        for k in 1..=3 {
            s[1] = 0.6 - 0.02 * k as f64;
            assert_eq!(a.update(&s, 0.0, 0.0, 0.1, 0.1 * k as f64), k == 3, "seen {k} periods in a row");
        }
        assert!(a.update(&s, 0.0, 0.0, 0.1, 0.4), "still within the hold");
        assert!(!a.update(&s, 0.0, 0.0, 0.1, 1.4), "the hold is over");
        // A reading that jumps (an obstacle entering the cone) is no mover.
        let mut a = Approach::new(ApproachConfig::default());
        for k in 0..5 {
            s[1] = 2.0 - 0.5 * k as f64;
            assert!(!a.update(&s, 0.0, 0.0, 0.1, 0.1 * k as f64));
        }
        // While turning fast, readings are not compared.
        let mut a = Approach::new(ApproachConfig::default());
        a.update(&[1.0; COUNT], 0.0, 1.0, 0.1, 0.0);
        assert!(!a.update(&[0.9; COUNT], 0.0, 1.0, 0.1, 0.1));
    }
}
