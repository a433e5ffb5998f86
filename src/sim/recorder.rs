//! A plugin that records the episode every control period (ground truth, sensors, commands and
//! the controller's telemetry), for tests, pictures and CSV export.

use std::fmt::Write;

use super::plugin::{ControlContext, Plugin};
use super::{RobotState, Simulation};
use crate::geometry::Point;
use crate::robot::Odometry;
use crate::robot::WheelCommand;
use crate::robot::sonar::Readings;
use crate::telemetry::Channel;

/// The episode in one control period.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    /// Simulated time, s.
    pub time: f64,
    /// Ground truth of the robot.
    pub robot: RobotState,
    /// Where the target was.
    pub target: Point,
    /// The wheel command of this period.
    pub command: WheelCommand,
    /// The odometer's reading.
    pub odometry: Odometry,
    /// The nine sonar readings, m.
    pub sonar: Readings,
    /// Every scalar the controller published this period.
    pub telemetry: Vec<(&'static Channel, f64)>,
}

impl Snapshot {
    /// The value published on `channel` this period.
    pub fn value(&self, channel: &Channel) -> Option<f64> {
        self.telemetry.iter().find(|(c, _)| c.name == channel.name).map(|(_, v)| *v)
    }
}

/// Records a [`Snapshot`] every control period, after the plugins before it in the list have
/// commanded the wheels: the first robot's in a world of several.
#[derive(Clone, Debug, Default)]
pub struct Recorder {
    /// One snapshot per control period.
    pub snapshots: Vec<Snapshot>,
}

impl Recorder {
    /// An empty recorder.
    pub fn new() -> Self {
        Recorder::default()
    }

    /// The robot's path, one point per control period.
    pub fn path(&self) -> Vec<Point> {
        self.snapshots.iter().map(|s| s.robot.position).collect()
    }

    /// The robot's pose each control period (for [`crate::sim::trajectory`]'s measures).
    pub fn poses(&self) -> Vec<crate::sim::trajectory::RobotPose> {
        self.snapshots
            .iter()
            .map(|s| crate::sim::trajectory::RobotPose {
                position: s.robot.position,
                heading: s.robot.heading,
            })
            .collect()
    }

    /// Points where the sonars saw an obstacle (reading below the maximum range), world frame.
    pub fn echo_points(&self) -> Vec<Point> {
        use crate::robot::sonar::{self, MAX_RANGE};
        let mut out = Vec::new();
        for s in &self.snapshots {
            for (i, &d) in s.sonar.iter().enumerate() {
                if d < MAX_RANGE {
                    out.push(s.robot.position + sonar::echo(i, d).rotated(s.robot.heading));
                }
            }
        }
        out
    }

    /// CSV with a header: time, pose, target, commanded and measured wheel speeds, then every
    /// telemetry channel (named `group_name_unit`).
    pub fn to_csv(&self) -> String {
        let mut s = String::from(
            "time_s,x_m,y_m,heading_rad,target_x_m,target_y_m,cmd_left_mps,cmd_right_mps,odo_left_mps,odo_right_mps",
        );
        let channels: Vec<&Channel> =
            self.snapshots.first().map_or(Vec::new(), |f| f.telemetry.iter().map(|(c, _)| *c).collect());
        for c in &channels {
            let _ = write!(s, ",{}", column_name(c));
        }
        s.push('\n');
        for r in &self.snapshots {
            let _ = write!(
                s,
                "{},{},{},{},{},{},{},{},{},{}",
                r.time,
                r.robot.position.x,
                r.robot.position.y,
                r.robot.heading,
                r.target.x,
                r.target.y,
                r.command.left,
                r.command.right,
                r.odometry.left,
                r.odometry.right,
            );
            for c in &channels {
                s.push(',');
                if let Some(v) = r.value(c) {
                    let _ = write!(s, "{v}");
                }
            }
            s.push('\n');
        }
        s
    }
}

/// `memory/state` → `memory_state`; `inputs/d_left` (m) → `inputs_d_left_m`.
fn column_name(c: &Channel) -> String {
    let unit = match c.unit {
        "" => String::new(),
        "m/s" => "_mps".into(),
        "m/s²" => "_mps2".into(),
        u => format!("_{u}"),
    };
    format!("{}{unit}", c.name.replace('/', "_"))
}

impl Plugin for Recorder {
    fn on_control(&mut self, ctx: &mut ControlContext<'_>) {
        // The first robot's (the only one of a one-robot world).
        if ctx.robot != 0 {
            return;
        }
        let sim: &Simulation = ctx.sim;
        self.snapshots.push(Snapshot {
            time: sim.time(),
            robot: sim.robot(),
            target: sim.target_position(),
            command: *ctx.command,
            odometry: sim.sensors().odometry,
            sonar: sim.sensors().sonar,
            telemetry: ctx.telemetry.scalars().collect(),
        });
    }
}
