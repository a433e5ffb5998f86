//! Dropout: bridging a sonar's missed echoes.
//!
//! Why: a real sonar now and then hears no echo from an obstacle in its cone (a missed echo;
//! about 5 % of readings for the typical profile) and reports its maximum range. Taken at its
//! word, such a reading says the whole cone is empty: the echo map carves it free and the guard
//! lets the robot drive into what the map held there (with missed echoes alone the robust
//! navigator fell from 93 % to 38 % of a BARN sample). So a reading without an echo that follows
//! an echo is taken as missed, and the sonar's last echo is held in its place, for as many
//! periods as it takes before so many misses in a row become unlikely: `n` periods, the fewest
//! with p^(n+1) ≤ [`DropoutConfig::all_missed_below`] for a missed-echo probability p. An
//! obstacle that really left the cone is believed gone `n` periods late.
//!
//! p is the sonar's stated rate (its datasheet, the `missed_echo_probability` of the noise
//! model it is fitted with), not which readings were missed. With exact sensors p = 0, nothing
//! is held, and the navigator is the one without this strategy, bit for bit.

use serde::{Deserialize, Serialize};

use super::pipeline::Strategy;
use crate::robot::sonar::{COUNT, MAX_RANGE};
use crate::robot::{Sensors, SonarGroups};

/// Settings of the dropout bridge.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DropoutConfig {
    /// The sonar's probability of missing an echo per reading; `None` takes the rate the
    /// simulated sensors state (their noise model).
    pub missed_echo_probability: Option<f64>,
    /// Hold the last echo until this many misses in a row would be less likely than this.
    pub all_missed_below: f64,
}

impl Default for DropoutConfig {
    fn default() -> Self {
        DropoutConfig { missed_echo_probability: None, all_missed_below: 1e-3 }
    }
}

impl DropoutConfig {
    /// Periods to hold an echo for a missed-echo probability `p`: the fewest `n` with
    /// p^(n+1) ≤ `all_missed_below` (0 for p = 0; at most 100).
    pub fn periods(&self, p: f64) -> u32 {
        if p.is_nan() || p <= 0.0 {
            return 0;
        }
        let (mut n, mut chance) = (0, p);
        while chance > self.all_missed_below && n < 100 {
            (n, chance) = (n + 1, chance * p);
        }
        n
    }
}

/// The bridge's state: each sonar's last echo and how long it has been held.
#[derive(Clone, Debug)]
pub struct Dropout {
    periods: u32,
    last: [f64; COUNT],
    held: [u32; COUNT],
    /// Readings replaced by a held echo.
    pub bridged: u64,
}

impl Dropout {
    /// A bridge holding echoes for `periods` control periods.
    pub fn new(periods: u32) -> Self {
        Dropout { periods, last: [MAX_RANGE; COUNT], held: [0; COUNT], bridged: 0 }
    }

    /// How many periods an echo is held.
    pub fn periods(&self) -> u32 {
        self.periods
    }

    /// The sweep with each reading that lost its echo replaced by the sonar's last echo, while
    /// it has been held for no more than the bridge's periods.
    pub fn bridge(&mut self, s: &Sensors) -> Sensors {
        if self.periods == 0 {
            return *s;
        }
        let mut out = *s;
        for ((d, last), held) in out.sonar.iter_mut().zip(&mut self.last).zip(&mut self.held) {
            if *d < MAX_RANGE {
                (*last, *held) = (*d, 0);
            } else if *last < MAX_RANGE && *held < self.periods {
                *held += 1;
                *d = *last;
                self.bridged += 1;
            } else {
                *last = MAX_RANGE;
            }
        }
        out.groups = SonarGroups::from_readings(&out.sonar);
        out
    }
}

impl Strategy for Dropout {
    fn name(&self) -> &'static str {
        "dropout"
    }
    fn sense(&mut self, sensors: &mut Sensors) {
        *sensors = self.bridge(sensors);
    }
    fn report(&self, out: &mut Vec<(&'static str, String)>) {
        if self.periods > 0 {
            out.push((
                "missed echoes bridged",
                format!("{} (held up to {} periods)", self.bridged, self.periods),
            ));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hold_is_the_fewest_periods_that_make_all_misses_unlikely() {
        let c = DropoutConfig::default();
        assert_eq!(c.periods(0.0), 0, "exact sensors: nothing held");
        // 0.05² = 2.5e-3 > 1e-3 ≥ 0.05³: three misses in a row are needed, so two are held.
        assert_eq!(c.periods(0.05), 2);
        assert_eq!(c.periods(0.09), 2, "0.09³ = 7.3e-4");
        assert_eq!(c.periods(0.2), 4, "0.2⁵ = 3.2e-4 < 1e-3 < 0.2⁴");
        assert_eq!(c.periods(0.5), 9, "0.5¹⁰ < 1e-3 < 0.5⁹");
        assert_eq!(c.periods(1.0), 100, "a sonar that never echoes: capped");
        assert_eq!(c.periods(f64::NAN), 0);
    }

    #[test]
    fn a_missed_echo_is_bridged_and_an_echo_gone_for_longer_is_let_go() {
        let mut d = Dropout::new(2);
        let mut s = Sensors::default();
        let sweep = |front: f64| {
            let mut r = [MAX_RANGE; COUNT];
            r[4] = front;
            r
        };
        let mut run = |front: f64| {
            s.sonar = sweep(front);
            d.bridge(&s)
        };
        assert_eq!(run(1.0).sonar[4], 1.0);
        // Two readings without an echo: the echo at 1 m is held (and the front group with it).
        let held = run(MAX_RANGE);
        assert_eq!((held.sonar[4], held.groups.front), (1.0, 1.0));
        assert_eq!(run(MAX_RANGE).sonar[4], 1.0);
        // The third: gone, and it stays gone.
        assert_eq!(run(MAX_RANGE).sonar[4], MAX_RANGE);
        assert_eq!(run(MAX_RANGE).sonar[4], MAX_RANGE);
        // A new echo restarts the count; sonars that never echoed are never filled in.
        assert_eq!(run(0.7).sonar[4], 0.7);
        let r = run(MAX_RANGE);
        assert_eq!((r.sonar[4], r.sonar[0]), (0.7, MAX_RANGE));
    }

    #[test]
    fn with_no_periods_the_sweep_passes_unchanged() {
        let mut d = Dropout::new(0);
        let mut s = Sensors::default();
        s.sonar[3] = 0.5;
        assert_eq!(d.bridge(&s), s);
        s.sonar[3] = MAX_RANGE;
        assert_eq!(d.bridge(&s).sonar[3], MAX_RANGE);
    }
}
