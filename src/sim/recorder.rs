//! A plugin that records the episode every control period (ground truth, sensors, commands and
//! the controller's telemetry), for tests, pictures and CSV export.

use std::fmt::Write;

use super::plugin::{ControlContext, Plugin, WheelCommand};
use super::{Odometry, RobotState, Simulation};
use crate::world::Point;

/// One control period.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    pub time: f64,
    pub robot: RobotState,
    pub target: Point,
    pub command: WheelCommand,
    pub odometry: Odometry,
    pub sonar: [f64; 9],
    /// Memory state published by the navigator (0 when there is none).
    pub memory_state: u8,
}

/// Records a [`Sample`] every control period, after the plugins before it in the list have
/// commanded the wheels.
#[derive(Clone, Debug, Default)]
pub struct Recorder {
    pub samples: Vec<Sample>,
}

impl Recorder {
    pub fn new() -> Self {
        Recorder::default()
    }

    /// The robot's path, one point per control period.
    pub fn path(&self) -> Vec<Point> {
        self.samples.iter().map(|s| s.robot.position).collect()
    }

    /// The robot's pose each control period (for [`crate::trajectory`]'s measures).
    pub fn poses(&self) -> Vec<crate::trajectory::Pose> {
        self.samples
            .iter()
            .map(|s| crate::trajectory::Pose { position: s.robot.position, heading: s.robot.heading })
            .collect()
    }

    /// Points where the sonars saw an obstacle (reading below the maximum range), world frame.
    pub fn echo_points(&self) -> Vec<Point> {
        use crate::robot::sonar::{ANGLES_DEG, MAX_RANGE, RING_RADIUS};
        let mut out = Vec::new();
        for s in &self.samples {
            for (i, &d) in s.sonar.iter().enumerate() {
                if d < MAX_RANGE {
                    let a = s.robot.heading + ANGLES_DEG[i].to_radians();
                    let r = RING_RADIUS + d;
                    out.push(Point::new(s.robot.position.x + r * a.cos(), s.robot.position.y + r * a.sin()));
                }
            }
        }
        out
    }

    /// CSV with a header: time, pose, target, commanded and measured wheel speeds, memory state.
    pub fn to_csv(&self) -> String {
        let mut s = String::from(
            "time_s,x_m,y_m,heading_rad,target_x_m,target_y_m,cmd_left_mps,cmd_right_mps,odo_left_mps,odo_right_mps,memory_state\n",
        );
        for r in &self.samples {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{},{},{}",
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
                r.memory_state
            );
        }
        s
    }
}

impl Plugin for Recorder {
    fn on_control(&mut self, ctx: &mut ControlContext<'_>) {
        let sim: &Simulation = ctx.sim;
        self.samples.push(Sample {
            time: sim.time(),
            robot: sim.robot(),
            target: sim.target_position(),
            command: *ctx.command,
            odometry: sim.sensors().odometry,
            sonar: sim.sensors().sonar,
            memory_state: ctx.telemetry.get("memory/state").unwrap_or(0.0) as u8,
        });
    }
}
