//! How the controller's two wheel accelerations become wheel-speed commands.
//!
//! The paper says the outputs are accelerations and the wheel speeds are bounded by 0.15 m/s, but
//! not how the accelerations are applied. Two readings, selectable:
//! - [`WheelSpeedModel::Integrate`]: literal integration, `v ← v + a·Δt` per wheel. The heading
//!   loop is then a double integrator driven only by the heading error (no rule sees the yaw rate),
//!   i.e. undamped: the robot weaves.
//! - [`WheelSpeedModel::RelativeToCommonSpeed`]: `v_l = r_s + a_l·g`, `v_r = r_s + a_r·g` with
//!   `r_s` the measured mean wheel speed and a gain `g` in seconds. The turn rate is then
//!   proportional to `a_r − a_l` (a first-order heading loop) while the mean speed still follows
//!   the mean acceleration.

use serde::{Deserialize, Serialize};

use crate::fuzzy::Accelerations;
use crate::robot::MAX_WHEEL_SPEED;
use crate::robot::{Odometry, WheelCommand};

/// A reading of the paper's accelerations as wheel speeds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum WheelSpeedModel {
    /// `v ← v_prev + a·Δt` on each wheel's previous command.
    Integrate,
    /// `v = r_s + a·gain` on each wheel, `r_s` measured; `gain` in s.
    RelativeToCommonSpeed {
        /// The gain g, s.
        gain: f64,
    },
}

impl Default for WheelSpeedModel {
    /// Chosen from the measurements in the README: the relative reading with a 1 s gain.
    fn default() -> Self {
        WheelSpeedModel::RelativeToCommonSpeed { gain: 1.0 }
    }
}

impl WheelSpeedModel {
    /// The next wheel-speed command, bounded to `[min_speed, 0.15]` m/s.
    pub fn command(
        &self,
        accel: Accelerations,
        previous: WheelCommand,
        odometry: Odometry,
        dt: f64,
        min_speed: f64,
    ) -> WheelCommand {
        let (l, r) = match *self {
            WheelSpeedModel::Integrate => {
                (previous.left + accel.left * dt, previous.right + accel.right * dt)
            }
            WheelSpeedModel::RelativeToCommonSpeed { gain } => {
                let rs = odometry.speed();
                (rs + accel.left * gain, rs + accel.right * gain)
            }
        };
        let bound = |v: f64| v.clamp(min_speed, MAX_WHEEL_SPEED);
        WheelCommand { left: bound(l), right: bound(r) }
    }

    /// The accelerations that, given the same previous command and odometry, make
    /// [`WheelSpeedModel::command`] ask for `wanted` (before its bounds): how a demonstrated
    /// wheel-speed command becomes the desired outputs `ŷ` for training.
    pub fn accelerations_for(
        &self,
        wanted: WheelCommand,
        previous: WheelCommand,
        odometry: Odometry,
        dt: f64,
    ) -> Accelerations {
        match *self {
            WheelSpeedModel::Integrate => Accelerations {
                left: (wanted.left - previous.left) / dt,
                right: (wanted.right - previous.right) / dt,
            },
            WheelSpeedModel::RelativeToCommonSpeed { gain } => {
                let rs = odometry.speed();
                Accelerations { left: (wanted.left - rs) / gain, right: (wanted.right - rs) / gain }
            }
        }
    }

    /// A short name for tables, e.g. `relative(g=1s)`.
    pub fn name(&self) -> String {
        match self {
            WheelSpeedModel::Integrate => "integrate".into(),
            WheelSpeedModel::RelativeToCommonSpeed { gain } => format!("relative(g={gain}s)"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accelerations_for_inverts_command() {
        let prev = WheelCommand { left: 0.05, right: 0.08 };
        let odo = Odometry { left: 0.06, right: 0.07 };
        let wanted = WheelCommand { left: 0.1, right: 0.02 };
        for model in [WheelSpeedModel::Integrate, WheelSpeedModel::RelativeToCommonSpeed { gain: 0.7 }] {
            let a = model.accelerations_for(wanted, prev, odo, 0.1);
            let c = model.command(a, prev, odo, 0.1, -0.15);
            assert!(
                (c.left - wanted.left).abs() < 1e-12 && (c.right - wanted.right).abs() < 1e-12,
                "{model:?}"
            );
        }
    }

    #[test]
    fn both_models_bound_the_speeds() {
        let a = Accelerations { left: 0.095, right: -0.093 };
        let prev = WheelCommand { left: 0.149, right: -0.149 };
        let odo = Odometry { left: 0.1, right: 0.1 };
        let c = WheelSpeedModel::Integrate.command(a, prev, odo, 0.1, -0.15);
        assert!((c.left - 0.15).abs() < 1e-12 && (c.right + 0.15).abs() < 1e-12, "{c:?}");
        let c = WheelSpeedModel::default().command(a, prev, odo, 0.1, 0.0);
        assert!((c.left - 0.15).abs() < 1e-12 && (c.right - 0.007).abs() < 1e-12, "{c:?}");
    }

    #[test]
    fn relative_model_turns_by_the_acceleration_difference() {
        let a = Accelerations { left: -0.02, right: 0.03 };
        let odo = Odometry { left: 0.08, right: 0.1 };
        let c = WheelSpeedModel::RelativeToCommonSpeed { gain: 1.0 }.command(
            a,
            WheelCommand::default(),
            odo,
            0.1,
            -0.15,
        );
        assert!((c.left - 0.07).abs() < 1e-12 && (c.right - 0.12).abs() < 1e-12, "{c:?}");
    }
}
