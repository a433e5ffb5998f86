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
//!
//! With noisy ranges the difference of two readings is noisier than the rate itself (σ = 3 cm
//! over 0.1 s is ±0.4 m/s), so the rate is the least-squares slope of the last `window` readings
//! instead: as many as make its standard error at 1 m at most `min_closing`, for the
//! sonar's stated range noise (its datasheet; two readings, the plain difference, for exact
//! sensors).
//!
//! That fit needs a second of readings all taken while the robot turns slowly, and a robot that
//! turns is blind to what closes in meanwhile: with the typical noise profile most of the
//! crossing suite's hits came while it turned. On request (`intrusion_periods`, off by default)
//! an echo heard where the echo map believes free space (an intrusion:
//! [`EchoMap::moved_into_free`], asked in the odometry frame, so turning does not matter), and
//! after that where the sonars saw free space lately, for `intrusion_periods` running and
//! nearer than `intrusion_range`, is yielded to as well, whatever its rate. Off by default
//! because a wall the noisy sonars first hear late (after specular misses carved it) lies in
//! space the map believed free too: offices yield for minutes. Exact sensors give a rate from
//! two readings and keep to it.
//!
//! [`EchoMap::moved_into_free`]: crate::nav::echo_map::EchoMap::moved_into_free

use serde::{Deserialize, Serialize};

use super::GivingWay;
use super::pipeline::{Period, Strategy};
use crate::nav::dead_reckoning::OdomPose;
use crate::robot::WheelCommand;
use crate::robot::sonar::{self, ANGLES_DEG, COUNT, MAX_RANGE};
use crate::telemetry::Beliefs;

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
    /// Readings the closing rate is fitted over; `None`: as many as the sonar's stated range
    /// noise needs (see the module's notes; 2 for exact sensors).
    pub window: Option<usize>,
    /// An echo counts only where its whole arc lies in space the sonars saw free within this
    /// many seconds ([`EchoMap::moved_in`](crate::nav::echo_map::EchoMap::moved_in)): a still
    /// obstacle's echo never does, however a cone's edge sweeps along it; `None`: every echo.
    pub moved_in_within: Option<f64>,
    /// With noisy sonars (a fitted rate), an echo heard this many periods running where the map
    /// believes free space seen within `moved_in_within` s (or, once begun, where it saw free
    /// space lately), nearer than `intrusion_range`, is yielded to whatever its rate, turning or
    /// not (see the module's notes); `None` (the default): only closing rates count. It pays
    /// among movers in the open and costs false yields among walls (docs/noise.md,
    /// "Intrusions"): `Some(3)` is the measured setting.
    pub intrusion_periods: Option<u32>,
    /// How near an intrusion is yielded to, m.
    pub intrusion_range: f64,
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
            window: None,
            moved_in_within: Some(3.0),
            intrusion_periods: None,
            intrusion_range: 1.0,
        }
    }
}

impl ApproachConfig {
    /// Readings to fit the closing rate over for a range noise of σ = `sigma_m` + `fraction` ×
    /// range, at control period `dt`: the fewest N ≥ 2 whose slope's standard error at 1 m,
    /// σ · √(12 / (N (N² − 1))) / dt, is at most `min_closing` (at most 100; three periods in a
    /// row must still see the approach).
    pub fn window_for(&self, sigma_m: f64, fraction: f64, dt: f64) -> usize {
        let sigma = sigma_m + fraction;
        if let Some(n) = self.window {
            return n.clamp(2, 100);
        }
        if !(sigma > 0.0 && dt > 0.0) {
            return 2;
        }
        (2..100)
            .find(|&n| {
                let n = n as f64;
                sigma * (12.0 / (n * (n * n - 1.0))).sqrt() / dt <= self.min_closing
            })
            .unwrap_or(100)
    }
}

/// The approach detector's state.
#[derive(Clone, Debug, Default)]
pub struct Approach {
    config: ApproachConfig,
    /// Readings the rate is fitted over (2: the difference of the last two).
    window: usize,
    /// The sonars' stated range noise, σ = `noise.0` + `noise.1` × range (m), for telling a
    /// jump of a reading from noise; `None`: not known, no reading counts as a jump.
    noise: Option<(f64, f64)>,
    previous: Option<[f64; COUNT]>,
    /// The last `window` periods' readings, speeds and whether they were comparable (window > 2).
    history: std::collections::VecDeque<([f64; COUNT], f64, bool)>,
    /// Per sonar, periods in a row its echo has closed in.
    closing_for: [u32; COUNT],
    /// Per sonar, periods its echo's intrusion has lasted (0: none).
    intruding_for: [u32; COUNT],
    until: f64,
    /// Whether the last update saw an approach (not only held the yield).
    seen: bool,
    /// The robot's fastest speed over the readings the last update's rates rest on, m/s (the
    /// current speed for the difference of two readings).
    rated_speed: f64,
    /// Per sonar, the closing speed (m/s) of an echo seen closing in this period.
    closing: [Option<f64>; COUNT],
    /// This period's readings and pose, to place what closes in.
    sighted_from: ([f64; COUNT], OdomPose),
    /// Periods in which the robot yielded.
    pub yields: u64,
}

impl Approach {
    /// A detector with no previous readings, comparing the last two.
    pub fn new(config: ApproachConfig) -> Self {
        Approach::with_window(config, 2)
    }

    /// A detector fitting the closing rate over the last `window` readings (at least 2).
    pub fn with_window(config: ApproachConfig, window: usize) -> Self {
        Approach { config, window: window.max(2), ..Default::default() }
    }

    /// [`Approach::with_window`] for sonars whose range noise is σ = `sigma_m` + `fraction` ×
    /// range: a window in which a reading jumps by more than a mover and that noise explain
    /// (the cone's nearest point passing to another obstacle) fits no rate.
    pub fn with_noise(config: ApproachConfig, window: usize, sigma_m: f64, fraction: f64) -> Self {
        Approach { noise: Some((sigma_m, fraction)), ..Approach::with_window(config, window) }
    }

    /// Per sonar, the closing rate fitted over the window (m/s, positive when the reading
    /// grows) and the mean speed over it, once the window is full and every period in it was
    /// comparable, and the fastest speed over it.
    fn fitted_rates(
        &mut self,
        sonar: &[f64; COUNT],
        speed: f64,
        comparable: bool,
        dt: f64,
    ) -> Option<([f64; COUNT], f64, f64)> {
        self.history.push_back((*sonar, speed, comparable));
        if self.history.len() > self.window {
            self.history.pop_front();
        }
        if self.history.len() < self.window || !self.history.iter().all(|h| h.2) {
            return None;
        }
        let n = self.window as f64;
        let mean_t = 0.5 * (n - 1.0);
        let sxx: f64 = (0..self.window).map(|k| (k as f64 - mean_t).powi(2)).sum();
        let mut rates = [0.0; COUNT];
        // A step between two readings beyond what the fastest closing counted plus four
        // standard deviations of the difference of two noisy readings is a jump, not a mover: a
        // slope fitted across it would read the step as a steady closing.
        let (sigma_m, fraction) = self.noise.unwrap_or((f64::INFINITY, 0.0));
        let jump =
            |d: f64| self.config.max_closing * dt + 4.0 * std::f64::consts::SQRT_2 * (sigma_m + fraction * d);
        let jumps = |i: usize| {
            let readings = self.history.iter().map(|h| h.0[i]);
            readings.clone().zip(readings.skip(1)).any(|(last, d)| (d - last).abs() > jump(d))
        };
        for (i, rate) in rates.iter_mut().enumerate() {
            if self.history.iter().any(|h| h.0[i] >= MAX_RANGE) || jumps(i) {
                *rate = f64::NAN;
                continue;
            }
            let mean_d = self.history.iter().map(|h| h.0[i]).sum::<f64>() / n;
            let sxy: f64 =
                self.history.iter().enumerate().map(|(k, h)| (k as f64 - mean_t) * (h.0[i] - mean_d)).sum();
            *rate = sxy / sxx / dt;
        }
        let mean_speed = self.history.iter().map(|h| h.1).sum::<f64>() / n;
        let fastest = self.history.iter().map(|h| h.1.abs()).fold(0.0, f64::max);
        Some((rates, mean_speed, fastest))
    }

    /// Takes the period's readings and the robot's speed and turn rate; returns whether the
    /// robot should yield now.
    pub fn update(&mut self, sonar: &[f64; COUNT], speed: f64, turn_rate: f64, dt: f64, now: f64) -> bool {
        self.update_placed(sonar, &EchoPlaces::default(), speed, turn_rate, dt, now)
    }

    /// [`Approach::update`], where only the echoes marked in `places.moved_in` can be movers
    /// (their arcs lie in space seen free: see [`ApproachConfig::moved_in_within`]), and those
    /// in `places.into_free` are intrusions (see [`ApproachConfig::intrusion_periods`]).
    pub fn update_placed(
        &mut self,
        sonar: &[f64; COUNT],
        places: &EchoPlaces,
        speed: f64,
        turn_rate: f64,
        dt: f64,
        now: f64,
    ) -> bool {
        let moved_in = &places.moved_in;
        let comparable = turn_rate.abs() <= self.config.max_turn_rate && dt > 0.0;
        // The speed now, unless a fitted window says otherwise.
        self.rated_speed = speed.abs();
        // Each sonar's rate of change, m/s, where there is one, and the robot's speed over it.
        let (rates, speed): ([Option<f64>; COUNT], f64) = if self.window > 2 {
            match self.fitted_rates(sonar, speed, comparable, dt) {
                Some((rates, mean_speed, fastest)) => {
                    self.rated_speed = fastest;
                    (rates.map(|r| r.is_finite().then_some(r)), mean_speed)
                }
                None => ([None; COUNT], speed),
            }
        } else {
            let previous = self.previous.replace(*sonar);
            let rates = std::array::from_fn(|i| {
                let (d, p) = (sonar[i], previous.map_or(MAX_RANGE, |p| p[i]));
                (comparable && d < MAX_RANGE && p < MAX_RANGE).then(|| (d - p) / dt)
            });
            (rates, speed)
        };
        self.seen = false;
        for (i, a) in ANGLES_DEG.iter().enumerate() {
            let closing = rates[i].map(|rate| (-speed * a.to_radians().cos() - rate, rate));
            let closes = moved_in[i]
                && closing.is_some_and(|(closing, rate)| {
                    (self.config.min_closing..=self.config.max_closing).contains(&closing)
                        && -rate > 0.0
                        && sonar[i] / -rate < self.config.horizon
                });
            self.closing_for[i] = if closes { self.closing_for[i] + 1 } else { 0 };
            // An intrusion begins where the map believed the space free and goes on while the
            // echo keeps to space seen free lately (its own echoes soon mark the cells it is in).
            let intrudes = places.into_free[i] || (self.intruding_for[i] > 0 && moved_in[i]);
            self.intruding_for[i] = if intrudes { self.intruding_for[i] + 1 } else { 0 };
            self.closing[i] = None;
            if self.closing_for[i] >= self.config.periods {
                self.until = now + self.config.hold;
                self.seen = true;
                self.closing[i] = closing.map(|(_, rate)| -rate);
            } else if self.window > 2
                && sonar[i] < self.config.intrusion_range
                && self.config.intrusion_periods.is_some_and(|n| self.intruding_for[i] >= n)
            {
                // Yielded to, but not `seen`: the retreat answers only closing rates measured
                // standing, and an intrusion has no rate (its arrow is drawn with none).
                self.until = now + self.config.hold;
                self.closing[i] = Some(0.0);
            }
        }
        let yielding = now < self.until;
        self.yields += yielding as u64;
        yielding
    }

    /// Whether the last update saw an echo closing in (rather than only holding the yield).
    pub fn seen(&self) -> bool {
        self.seen
    }

    /// The robot's fastest speed over the readings the last update's rates were taken from,
    /// m/s: whether they say what moves round a robot that stood, or were partly taken while it
    /// drove (when a cone's edge sweeping along an obstacle can read as a closing).
    pub fn rated_speed(&self) -> f64 {
        self.rated_speed
    }
}

impl Strategy for Approach {
    fn name(&self) -> &'static str {
        "approach"
    }
    fn perceive(&mut self, p: &mut Period<'_>) {
        p.approaching =
            self.update_placed(&p.sensors.sonar, &p.echo_places, p.speed(), p.turn_rate(), p.dt, p.now);
        p.mover_seen = self.seen();
        p.mover_seen_at = self.rated_speed();
        self.sighted_from = (p.sensors.sonar, p.pose);
    }
    fn report(&self, out: &mut Vec<(&'static str, String)>) {
        out.push(("periods yielded", self.yields.to_string()));
    }
    /// Each echo seen closing in: on its sonar's axis at its reading, and where its closing
    /// rate puts it a second on (no nearer than the sonar).
    fn beliefs(&self, b: &mut Beliefs) {
        let (readings, pose) = &self.sighted_from;
        for (i, closing) in self.closing.iter().enumerate() {
            let Some(rate) = closing else { continue };
            let at = |d: f64| pose.to_odom(sonar::echo(i, d.max(0.0)));
            b.movers.push((at(readings[i]), at(readings[i] - rate)));
        }
    }
}

/// Per sonar, where this period's echo lies in the echo map (asked before the sweep marks it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EchoPlaces {
    /// Its whole arc lies where the sonars saw free space lately (something moved in:
    /// [`EchoMap::moved_in`](crate::nav::echo_map::EchoMap::moved_in)).
    pub moved_in: [bool; COUNT],
    /// Its whole arc lies where the map still believes free space seen lately (an intrusion:
    /// [`EchoMap::moved_into_free`](crate::nav::echo_map::EchoMap::moved_into_free)).
    pub into_free: [bool; COUNT],
}

impl Default for EchoPlaces {
    /// Every echo may be a mover; none is an intrusion (no map was asked).
    fn default() -> Self {
        EchoPlaces { moved_in: [true; COUNT], into_free: [false; COUNT] }
    }
}

/// Yielding to what [`Approach`] sees closing in: stop, but keep turning as the command asks;
/// `still`: stop turning too. With noisy sonars the closing rate is fitted over a second of
/// readings that must all be taken while the robot turns slowly, so a robot that kept turning
/// while it yielded was blind to the mover it yielded to (most of the crossing suite's hits with
/// the typical noise profile came so). The weakest take-over, last in the list.
pub struct Yield {
    /// Stop turning too.
    pub still: bool,
}

impl Strategy for Yield {
    fn name(&self) -> &'static str {
        "yield"
    }
    fn take_over(&mut self, p: &mut Period<'_>, command: WheelCommand) -> Option<WheelCommand> {
        if !p.approaching {
            return None;
        }
        p.giving_way = GivingWay::Yield;
        if self.still {
            return Some(WheelCommand { left: 0.0, right: 0.0 });
        }
        let mean = 0.5 * (command.left + command.right);
        Some(WheelCommand { left: command.left - mean, right: command.right - mean })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_window_is_as_long_as_the_stated_range_noise_needs() {
        let c = ApproachConfig::default();
        assert_eq!(c.window_for(0.0, 0.0, 0.1), 2, "exact sensors: the difference of two readings");
        // σ(1 m) = 3 cm: 0.03 · √(12 / (11 · 120)) / 0.1 = 0.0286 ≤ 0.03 < 0.0347 for 10 readings.
        assert_eq!(c.window_for(0.02, 0.01, 0.1), 11);
        assert_eq!(ApproachConfig { window: Some(5), ..c }.window_for(0.02, 0.01, 0.1), 5);
        assert_eq!(ApproachConfig { window: Some(0), ..c }.window_for(0.0, 0.0, 0.1), 2);
    }

    #[test]
    fn a_fitted_rate_sees_a_mover_through_range_noise_that_the_difference_does_not() {
        // Standing; something 0.45 m away on the right closes in at 0.1 m/s, read with ±3 cm of
        // noise (a fixed pattern of deviations, no generator).
        let noise = [0.03, -0.03, 0.0, 0.02, -0.02, 0.03, -0.01, -0.03, 0.01, 0.02, -0.02, 0.0];
        let reading = |k: usize| 0.45 - 0.01 * k as f64 + noise[k % noise.len()];
        let run = |mut a: Approach, periods: usize| {
            let mut first = None;
            for k in 0..periods {
                let mut s = [MAX_RANGE; COUNT];
                s[1] = reading(k);
                if a.update(&s, 0.0, 0.0, 0.1, 0.1 * k as f64) && first.is_none() {
                    first = Some(k);
                }
            }
            first
        };
        let c = ApproachConfig::default();
        assert_eq!(run(Approach::new(c), 30), None, "period-to-period jumps of ±0.6 m/s hide it");
        let first = run(Approach::with_window(c, 11), 30).expect("the fitted slope sees it");
        // The window fills at period 10 and three periods in a row must agree.
        assert!((12..20).contains(&first), "yielded from period {first}");
        // A wall, still, with the same noise: never.
        let mut a = Approach::with_window(c, 11);
        for k in 0..60 {
            let mut s = [MAX_RANGE; COUNT];
            s[1] = 1.2 + noise[k % noise.len()];
            assert!(!a.update(&s, 0.0, 0.0, 0.1, 0.1 * k as f64), "period {k}");
        }
        // A reading without an echo every 8 periods: no window of 11 is ever whole.
        let mut a = Approach::with_window(c, 11);
        for k in 0..30 {
            let mut s = [MAX_RANGE; COUNT];
            s[1] = if k % 8 == 7 { MAX_RANGE } else { reading(k) };
            assert!(!a.update(&s, 0.0, 0.0, 0.1, 0.1 * k as f64), "period {k}");
        }
    }

    #[test]
    fn a_reading_that_steps_to_a_nearer_obstacle_is_no_mover_a_steady_closing_is() {
        // Driving at 0.1 m/s past obstacles on the right (sonar 1, 67.5° off the heading): the
        // reading holds at 0.8 m, then the cone's nearest point passes to an obstacle 0.25 m
        // nearer (σ = 2 cm + 1 % of the range: a jump is a step over 0.035 m + 4 √2 σ, 0.18 m
        // here; no noise drawn, the step is what matters).
        let c = ApproachConfig::default();
        let window = c.window_for(0.02, 0.01, 0.1);
        let run = |mut a: Approach, reading: &dyn Fn(usize) -> f64| {
            (0..40).find(|&k| {
                let mut s = [MAX_RANGE; COUNT];
                s[1] = reading(k);
                a.update(&s, 0.1, 0.0, 0.1, 0.1 * k as f64)
            })
        };
        let step = |k: usize| if k < 15 { 0.8 } else { 0.55 };
        // Fitted across the step, the slope reads as a closing: without the stated noise the
        // detector cannot tell the step from a mover and yields.
        assert!(run(Approach::with_window(c, window), &step).is_some());
        assert_eq!(run(Approach::with_noise(c, window, 0.02, 0.01), &step), None);
        // The same obstacle closing in steadily at 0.2 m/s beyond the robot's own motion.
        let closing = |k: usize| 0.9 - (0.2 + 0.1 * 67.5_f64.to_radians().cos()) * 0.1 * k as f64;
        let seen = run(Approach::with_noise(c, window, 0.02, 0.01), &closing).expect("a mover");
        assert!((window..window + 4).contains(&seen), "yielded from period {seen}");
    }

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
            assert_eq!(a.seen(), k == 3);
        }
        assert!(a.update(&s, 0.0, 0.0, 0.1, 0.4), "still within the hold");
        assert!(!a.seen(), "held, not seen: the reading stopped closing");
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

    #[test]
    fn only_an_echo_that_moved_in_is_taken_for_a_mover() {
        // The same closing echo on the right, 0.02 m a period: yielded to only while its sonar's
        // echo lies in space seen free (the echo map's `moved_in`); a sonar whose echo did not
        // may close as fast as it likes.
        let run = |moved: [bool; COUNT]| {
            let mut a = Approach::new(ApproachConfig::default());
            let mut s = [MAX_RANGE; COUNT];
            (0..=3).any(|k| {
                s[1] = 0.6 - 0.02 * k as f64;
                a.update_placed(
                    &s,
                    &EchoPlaces { moved_in: moved, ..Default::default() },
                    0.0,
                    0.0,
                    0.1,
                    0.1 * k as f64,
                )
            })
        };
        assert!(run([true; COUNT]));
        assert!(!run([false; COUNT]));
        let mut only_the_right = [false; COUNT];
        only_the_right[1] = true;
        assert!(run(only_the_right));
        // One period of the three not moved in resets the count.
        let mut a = Approach::new(ApproachConfig::default());
        let mut s = [MAX_RANGE; COUNT];
        let yielded: Vec<bool> = (0..=5)
            .map(|k| {
                s[1] = 0.6 - 0.02 * k as f64;
                a.update_placed(
                    &s,
                    &EchoPlaces { moved_in: [k != 2; COUNT], ..Default::default() },
                    0.0,
                    0.0,
                    0.1,
                    0.1 * k as f64,
                )
            })
            .collect();
        assert_eq!(yielded, [false, false, false, false, false, true]);
    }

    #[test]
    fn with_noisy_sonars_an_intrusion_is_yielded_to_while_turning_and_the_yield_ends_after_the_hold() {
        // Noisy sonars (an 11-reading fit), the robot turning at 0.5 rad/s: no reading is
        // compared, so no closing rate is fitted. An echo on the right at 0.8 m whose arc lies
        // where the map believes free space: yielded to in the third period running, not seen
        // (no rate: the retreat does not answer it), held for `hold` after it stops.
        let c = ApproachConfig { intrusion_periods: Some(3), ..ApproachConfig::default() };
        let intruding = |on: bool| {
            let mut into_free = [false; COUNT];
            into_free[1] = on;
            EchoPlaces { moved_in: into_free, into_free }
        };
        let mut s = [MAX_RANGE; COUNT];
        s[1] = 0.8;
        let mut a = Approach::with_noise(c, 11, 0.02, 0.01);
        for k in 0..3 {
            let yielded = a.update_placed(&s, &intruding(true), 0.0, 0.5, 0.1, 0.1 * k as f64);
            assert_eq!(yielded, k == 2, "period {k}");
            assert!(!a.seen());
        }
        assert!(a.update_placed(&s, &intruding(false), 0.0, 0.5, 0.1, 1.1), "within the hold");
        assert!(!a.update_placed(&s, &intruding(false), 0.0, 0.5, 0.1, 1.3), "the hold is over");
        // One period out of free space resets the count.
        let mut a = Approach::with_noise(c, 11, 0.02, 0.01);
        let yielded: Vec<bool> =
            (0..5).map(|k| a.update_placed(&s, &intruding(k != 1), 0.0, 0.5, 0.1, 0.1 * k as f64)).collect();
        assert_eq!(yielded, [false, false, false, false, true]);
        // It begins only in space believed free, and goes on while the echo keeps to space
        // seen free lately (`moved_in`), as a mover's does once its own echoes mark its cells.
        let moved_only = {
            let mut moved_in = [false; COUNT];
            moved_in[1] = true;
            EchoPlaces { moved_in, into_free: [false; COUNT] }
        };
        let mut a = Approach::with_noise(c, 11, 0.02, 0.01);
        let yielded: Vec<bool> =
            (0..4).map(|k| a.update_placed(&s, &moved_only, 0.0, 0.5, 0.1, 0.1 * k as f64)).collect();
        assert_eq!(yielded, [false; 4], "moved in, never into space believed free");
        let mut a = Approach::with_noise(c, 11, 0.02, 0.01);
        let places = |k: usize| if k == 0 { intruding(true) } else { moved_only };
        let yielded: Vec<bool> =
            (0..4).map(|k| a.update_placed(&s, &places(k), 0.0, 0.5, 0.1, 0.1 * k as f64)).collect();
        assert_eq!(yielded, [false, false, true, true]);
        // Beyond the range, or with the intrusions off: nothing.
        let run = |mut a: Approach, d: f64| {
            let mut s = [MAX_RANGE; COUNT];
            s[1] = d;
            (0..10).any(|k| a.update_placed(&s, &intruding(true), 0.0, 0.5, 0.1, 0.1 * k as f64))
        };
        assert!(run(Approach::with_noise(c, 11, 0.02, 0.01), 0.99));
        assert!(!run(Approach::with_noise(c, 11, 0.02, 0.01), 1.01));
        let off = ApproachConfig { intrusion_periods: None, ..c };
        assert!(!run(Approach::with_noise(off, 11, 0.02, 0.01), 0.8));
        // Exact sensors keep to the rate of two readings: an intrusion alone is not yielded to.
        assert!(!run(Approach::new(c), 0.8));
    }

    #[test]
    fn the_rated_speed_is_the_fastest_over_the_readings_a_rate_rests_on() {
        let c = ApproachConfig::default();
        // Exact sensors (the difference of two readings): the speed now.
        let mut a = Approach::new(c);
        a.update(&[1.0; COUNT], 0.1, 0.0, 0.1, 0.0);
        a.update(&[1.0; COUNT], 0.0, 0.0, 0.1, 0.1);
        assert_eq!(a.rated_speed(), 0.0);
        // A window of 5: driving at 0.1 m/s, then stopped; the window forgets the driving only
        // when its last driven reading has left it.
        let mut a = Approach::with_window(c, 5);
        for k in 0..10 {
            let speed = if k < 4 { 0.1 } else { 0.0 };
            a.update(&[1.0; COUNT], speed, 0.0, 0.1, 0.1 * k as f64);
            let want = if k < 8 { 0.1 } else { 0.0 };
            assert_eq!(a.rated_speed(), want, "period {k}");
        }
    }
}
