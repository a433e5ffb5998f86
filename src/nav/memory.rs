//! The state memory strategy of Section II-F (Figs 7–9), which frees the robot from U-shaped
//! traps ("dead cycles") without changing the rule base.
//!
//! - State 0: normal; the controller sees the real target direction.
//! - State 1 (2): the target and the obstacles are both on the left (right) and the target
//!   direction |θ_d| keeps growing. On entering, the distance to the target D_m is memorised;
//!   while in the state the robot assumes the target just in front on that side, behind the
//!   obstacle, so it keeps following the obstacle instead of turning back into the trap.
//! - Back to state 0 when the current distance D_c is shorter than D_m: the robot has passed round
//!   the obstacle.
//!
//! The paper leaves the thresholds open; ours are in [`MemoryConfig`], with defaults chosen from
//! measurements on the U-trap and complex worlds.

use serde::{Deserialize, Serialize};

use crate::robot::sonar::MAX_RANGE;
use crate::robot::{SonarGroups, TargetReading};

/// The robot's memory state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum MemoryState {
    /// State 0: follow the real target.
    #[default]
    Normal,
    /// State 1: target and obstacles on the left.
    Left,
    /// State 2: target and obstacles on the right.
    Right,
}

impl MemoryState {
    /// The paper's state number.
    pub fn number(self) -> u8 {
        match self {
            MemoryState::Normal => 0,
            MemoryState::Left => 1,
            MemoryState::Right => 2,
        }
    }
}

/// Thresholds the paper does not give.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MemoryConfig {
    /// Direction of the assumed target in states 1/2, from the heading towards the obstacle's
    /// side, degrees.
    pub virtual_bearing_deg: f64,
    /// |θ_d| counts as "increasing" after this many consecutive control periods in which it grew.
    pub increasing_periods: u32,
    /// Smallest growth of |θ_d| in one period that counts, degrees.
    pub min_increase_deg: f64,
    /// An obstacle is "on that side" when that side's sonar group reads less than this and no
    /// more than the other side's, m.
    pub obstacle_range: f64,
    /// Leave states 1/2 when D_c < D_m − this margin, m.
    pub exit_margin: f64,
}

impl Default for MemoryConfig {
    fn default() -> Self {
        MemoryConfig {
            virtual_bearing_deg: 20.0,
            increasing_periods: 3,
            min_increase_deg: 0.05,
            obstacle_range: MAX_RANGE - 1e-6,
            exit_margin: 0.0,
        }
    }
}

/// The state machine of Fig 9.
#[derive(Clone, Debug, Default)]
pub struct StateMemory {
    config: MemoryConfig,
    state: MemoryState,
    memorised: f64,
    previous_abs_bearing: Option<f64>,
    growing_for: u32,
}

/// What the memory decided this period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MemoryDecision {
    /// The state after this period.
    pub state: MemoryState,
    /// The bearing the controller should use, rad (real or assumed).
    pub bearing: f64,
    /// Memorised distance D_m (NaN in state 0), m.
    pub d_m: f64,
    /// Current distance D_c, m.
    pub d_c: f64,
}

impl StateMemory {
    /// A state memory in state 0.
    pub fn new(config: MemoryConfig) -> Self {
        StateMemory { config, ..Default::default() }
    }

    /// The current state.
    pub fn state(&self) -> MemoryState {
        self.state
    }

    /// One control period: update the state from the sonar groups and the target sensor, and
    /// return the bearing the controller should see.
    pub fn update(&mut self, groups: SonarGroups, target: TargetReading) -> MemoryDecision {
        let c = self.config;
        let abs_bearing = target.bearing.abs();
        let grew =
            self.previous_abs_bearing.is_some_and(|p| abs_bearing - p > c.min_increase_deg.to_radians());
        self.growing_for = if grew { self.growing_for + 1 } else { 0 };
        self.previous_abs_bearing = Some(abs_bearing);
        let d_c = target.distance;

        match self.state {
            MemoryState::Normal => {
                // "Obstacles on that side": that side's group sees something and sees it nearer
                // than the other side (the front may be nearer still, as at a wall).
                let on_left = groups.left < c.obstacle_range && groups.left <= groups.right;
                let on_right = groups.right < c.obstacle_range && groups.right <= groups.left;
                if self.growing_for >= c.increasing_periods {
                    if target.bearing > 0.0 && on_left {
                        self.enter(MemoryState::Left, d_c);
                    } else if target.bearing < 0.0 && on_right {
                        self.enter(MemoryState::Right, d_c);
                    }
                }
            }
            MemoryState::Left | MemoryState::Right => {
                if d_c < self.memorised - c.exit_margin {
                    self.state = MemoryState::Normal;
                    self.growing_for = 0;
                }
            }
        }
        let virtual_bearing = c.virtual_bearing_deg.to_radians();
        let (bearing, d_m) = match self.state {
            MemoryState::Normal => (target.bearing, f64::NAN),
            MemoryState::Left => (virtual_bearing, self.memorised),
            MemoryState::Right => (-virtual_bearing, self.memorised),
        };
        MemoryDecision { state: self.state, bearing, d_m, d_c }
    }

    fn enter(&mut self, state: MemoryState, distance: f64) {
        self.state = state;
        self.memorised = distance;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn groups(left: f64, front: f64, right: f64) -> SonarGroups {
        SonarGroups { left, front, right }
    }

    #[test]
    fn enters_state_2_when_target_and_obstacle_are_right_and_theta_grows() {
        let mut m = StateMemory::new(MemoryConfig::default());
        let mut d = None;
        for k in 0..5 {
            let t = TargetReading { distance: 5.0 + 0.01 * k as f64, bearing: -(0.3 + 0.05 * k as f64) };
            d = Some(m.update(groups(2.55, 1.5, 0.6), t));
        }
        let d = d.unwrap();
        assert_eq!(d.state, MemoryState::Right);
        assert_eq!(d.state.number(), 2);
        assert!((d.bearing + 20f64.to_radians()).abs() < 1e-12, "assumes the target front-right");
        assert!((d.d_m - 5.03).abs() < 1e-12, "memorised on entering: {}", d.d_m);
        // Still farther than D_m: stays; nearer: back to state 0 with the real bearing.
        let stay = m.update(groups(2.55, 2.55, 0.5), TargetReading { distance: 6.0, bearing: 2.5 });
        assert_eq!(stay.state, MemoryState::Right);
        let back = m.update(groups(2.55, 2.55, 2.55), TargetReading { distance: 5.0, bearing: 0.4 });
        assert_eq!(back.state, MemoryState::Normal);
        assert_eq!(back.bearing, 0.4);
    }

    #[test]
    fn no_state_change_without_an_obstacle_on_the_target_side() {
        let mut m = StateMemory::new(MemoryConfig::default());
        for k in 0..10 {
            let t = TargetReading { distance: 5.0, bearing: 0.3 + 0.05 * k as f64 };
            // Target left, obstacle nearest on the right.
            assert_eq!(m.update(groups(2.0, 1.5, 0.6), t).state, MemoryState::Normal);
        }
        let mut m = StateMemory::new(MemoryConfig::default());
        for k in 0..10 {
            // Target left, obstacle left, but θ_d shrinking.
            let t = TargetReading { distance: 5.0, bearing: 1.0 - 0.05 * k as f64 };
            assert_eq!(m.update(groups(0.6, 1.5, 2.0), t).state, MemoryState::Normal);
        }
    }
}
