//! The logging plugin: the static world once, then each period's numbers into a batch for the
//! encoder thread.

use std::sync::mpsc;
use std::thread::JoinHandle;

use rerun::{Color, RecordingStream};

use super::batch::Batch;
use super::encoder::Encoder;
use super::{
    FLUSH_EVERY, RerunError, RobotPaths, TIMELINE, WHEEL_LEFT_CMD, WHEEL_LEFT_MEASURED, WHEEL_RIGHT_CMD,
    WHEEL_RIGHT_MEASURED,
};
use crate::geometry::Point;
use crate::nav::channels::RULE_STRENGTHS;
use crate::robot::ROBOT_RADIUS;
use crate::sim::{ControlContext, Outcome, Plugin, Simulation};

/// The logging plugin. Attach it after the controller so it sees this period's command and
/// telemetry. Logging errors are kept (the first one) rather than stopping the simulation. In a
/// world of several robots each robot has its own entities (`world/map/robots/NAME`,
/// `plots/NAME`; see [`blueprint::fleet`](super::blueprint::fleet)).
pub struct RerunLogger {
    rec: RecordingStream,
    /// Prefix of every entity path ("" for one robot; e.g. "no_memory/" to put two runs in one
    /// recording side by side).
    prefix: String,
    /// Per robot, where its entities go, its buffered periods and its whole path.
    robots: Vec<RobotLog>,
    encoder: Option<EncoderThread>,
    error: Option<RerunError>,
    /// Whether the navigator's beliefs are asked for and drawn (`…/beliefs`).
    beliefs: bool,
}

struct RobotLog {
    paths: RobotPaths,
    batch: Batch,
    full_path: Vec<[f32; 2]>,
    /// Where the robot started (its odometry frame's origin) and heading (rad).
    start: (Point, f64),
    /// Whether its beliefs' frame and looks are logged (at the first beliefs it publishes, so
    /// a navigator that keeps none leaves no `…/beliefs` entity).
    belief_looks: bool,
}

/// The channel to the encoder thread (batches by robot) and the thread itself (which returns its
/// first error).
type EncoderThread = (mpsc::Sender<(usize, Batch)>, JoinHandle<Result<(), RerunError>>);

fn xy(p: Point) -> [f32; 2] {
    [p.x as f32, p.y as f32]
}

impl RerunLogger {
    /// Logs to `rec`, with no prefix.
    pub fn new(rec: RecordingStream) -> Self {
        Self::with_prefix(rec, "")
    }

    /// Logs under `prefix` (e.g. `"memory_off/"`), so several runs share one recording.
    pub fn with_prefix(rec: RecordingStream, prefix: &str) -> Self {
        RerunLogger {
            rec,
            prefix: prefix.to_string(),
            robots: Vec::new(),
            encoder: None,
            error: None,
            beliefs: true,
        }
    }

    /// Whether to ask the navigator for its beliefs and draw them under each robot's
    /// `…/beliefs` (on by default; a navigator that publishes none leaves no `…/beliefs` entity).
    pub fn with_beliefs(mut self, drawn: bool) -> Self {
        self.beliefs = drawn;
        self
    }

    /// The first logging error, if any happened.
    pub fn error(&self) -> Option<&RerunError> {
        self.error.as_ref()
    }

    /// Sends what is buffered, waits for the encoder thread, flushes everything to the sink and
    /// reports the first error.
    pub fn finish(mut self) -> Result<(), Box<dyn std::error::Error>> {
        let r = self.stop_encoder();
        self.keep(r);
        if let Some(e) = self.error.take() {
            return Err(e.into());
        }
        self.rec.flush_blocking()?;
        Ok(())
    }

    fn path(&self, p: &str) -> String {
        format!("{}{p}", self.prefix)
    }

    fn keep(&mut self, r: Result<(), RerunError>) {
        if let (Err(e), None) = (r, &self.error) {
            self.error = Some(e);
        }
    }

    /// Hands robot `i`'s buffered periods to the encoder thread (started on first use).
    fn hand_over(&mut self, i: usize) {
        if self.robots[i].batch.len() == 0 {
            return;
        }
        let batch = std::mem::take(&mut self.robots[i].batch);
        if self.encoder.is_none() {
            let (tx, rx) = mpsc::channel::<(usize, Batch)>();
            let mut encoders: Vec<Encoder> = self
                .robots
                .iter()
                .map(|r| Encoder::new(self.rec.clone(), self.prefix.clone(), r.paths.clone()))
                .collect();
            let spawned = std::thread::Builder::new().name("rerun_log encoder".into()).spawn(move || {
                for (i, batch) in rx {
                    encoders[i].send(batch)?;
                }
                Ok::<(), RerunError>(())
            });
            match spawned {
                Ok(handle) => self.encoder = Some((tx, handle)),
                Err(err) => {
                    let name = "rerun_log encoder".into();
                    return self.keep(Err(rerun::RecordingStreamError::SpawnThread { name, err }.into()));
                }
            }
        }
        if let Some((tx, _)) = &self.encoder {
            // A send fails only if the thread has ended, i.e. with an error that join reports.
            let _ = tx.send((i, batch));
        }
    }

    /// Sends the rest and waits for the encoder thread; returns its first error.
    fn stop_encoder(&mut self) -> Result<(), RerunError> {
        for i in 0..self.robots.len() {
            self.hand_over(i);
        }
        match self.encoder.take() {
            Some((tx, handle)) => {
                drop(tx);
                handle.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic))
            }
            None => Ok(()),
        }
    }

    /// The world's static geometry and the entities' fixed looks, flushed to the sink before any
    /// per-period data: a viewer reading the file draws the obstacles from the first period on
    /// (left in the SDK's batcher, they reached the file after the whole run's data, and a
    /// viewer still loading a long recording showed none). The flush is asynchronous: the SDK
    /// hands the batcher's chunks to the sink before it returns, so they still come first, and
    /// the simulation does not wait for the file writer.
    fn log_static_world(&mut self, sim: &Simulation) -> Result<(), RerunError> {
        let world = sim.world();
        // Rerun's 2D views draw y downwards (image convention); flip the map so that the world's
        // y axis (counter-clockwise angles) points up on screen.
        self.rec.log_static(self.path("world/map"), &rerun::Transform3D::from_scale([1.0, -1.0, 1.0]))?;
        let outlines: Vec<_> = world.obstacles.iter().map(|o| o.outline(Point::default())).collect();
        let strips: Vec<Vec<[f32; 2]>> =
            outlines.iter().map(|o| o.points.iter().map(|&p| xy(p)).collect()).collect();
        let radii: Vec<f32> = outlines.iter().map(|o| (o.half_width as f32).max(0.02)).collect();
        self.rec.log_static(
            self.path("world/map/obstacles"),
            &rerun::LineStrips2D::new(strips).with_radii(radii).with_colors([Color::from_rgb(210, 210, 210)]),
        )?;
        let r = ROBOT_RADIUS as f32;
        for robot in &self.robots {
            let p = &robot.paths;
            self.rec.log_static(
                self.path(&format!("{}/footprint", p.robot)),
                &rerun::Ellipses2D::update_fields().with_half_sizes([[r, r]]).with_colors([p.robot_color]),
            )?;
            self.rec.log_static(
                self.path(&format!("{}/heading", p.robot)),
                &rerun::Arrows2D::update_fields().with_colors([p.robot_color]),
            )?;
            self.rec.log_static(
                self.path(&p.target),
                &rerun::Points2D::update_fields().with_colors([p.target_color]).with_radii([0.12]),
            )?;
        }
        // Movers only translate: each outline is logged once in its own frame, and each period
        // only moves that frame.
        for (i, m) in world.movers.iter().enumerate() {
            let outline = m.shape.outline(Point::default());
            self.rec.log_static(
                self.path(&format!("world/map/movers/{i}")),
                &rerun::LineStrips2D::new([outline.points.into_iter().map(xy).collect::<Vec<_>>()])
                    .with_colors([Color::from_rgb(150, 60, 200)]),
            )?;
        }
        if !world.expert_path.is_empty() {
            let pts: Vec<[f32; 2]> = world.expert_path.iter().map(|&p| xy(p)).collect();
            self.rec.log_static(
                self.path("world/map/expert_path"),
                &rerun::LineStrips2D::new([pts]).with_colors([Color::from_rgb(40, 170, 80)]),
            )?;
        }
        Ok(self.rec.flush_async()?)
    }

    /// Where robot `i`'s beliefs are drawn (its odometry frame: the start pose, facing +x) and
    /// how they look, once.
    fn log_belief_looks(&self, i: usize) -> Result<(), RerunError> {
        let at = |p: &str| self.path(&format!("{}/beliefs{p}", self.robots[i].paths.robot));
        let (position, heading) = self.robots[i].start;
        let turn = rerun::RotationAxisAngle::new([0.0, 0.0, 1.0], rerun::Angle::from_radians(heading as f32));
        let origin = [position.x as f32, position.y as f32, 0.0];
        self.rec.log_static(at(""), &rerun::Transform3D::from_translation_rotation(origin, turn))?;
        let (belief, way) = (Color::from_rgb(200, 0, 160), Color::from_rgb(0, 150, 140));
        self.rec.log_static(
            at("/pose"),
            &rerun::Points2D::update_fields().with_colors([belief]).with_radii([0.03]).with_show_labels(true),
        )?;
        self.rec.log_static(
            at("/route"),
            &rerun::LineStrips2D::update_fields().with_colors([way]).with_radii([0.015]),
        )?;
        self.rec.log_static(
            at("/target"),
            &rerun::Points2D::update_fields().with_colors([belief]).with_radii([0.06]),
        )?;
        self.rec.log_static(
            at("/subgoal"),
            &rerun::Points2D::update_fields().with_colors([way]).with_radii([0.05]),
        )?;
        self.rec.log_static(
            at("/movers"),
            &rerun::Arrows2D::update_fields().with_colors([Color::from_rgb(230, 0, 60)]),
        )?;
        self.rec.log_static(
            at("/map"),
            &rerun::Points2D::update_fields().with_colors([Color::from_rgb(120, 90, 170)]),
        )?;
        Ok(())
    }

    /// Copies this period's numbers; nothing is built or sent here.
    fn record_period(&mut self, ctx: &ControlContext<'_>) {
        let (sim, i) = (ctx.sim, ctx.robot);
        let Some(log) = self.robots.get_mut(i) else { return };
        let t = sim.time();
        let robot = sim.robot_of(i);
        let b = &mut log.batch;
        b.times.push(t);
        b.steps.push(sim.step_count() as i64);
        b.poses.push([robot.position.x, robot.position.y, robot.heading]);
        b.sonar.push(sim.sensors_of(i).sonar);
        b.targets.push(xy(sim.target_of(i)));
        // The movers go with the first robot's batches (one robot drives every period).
        if i == 0 {
            b.mover_count = sim.world().movers.len();
            b.movers.extend(sim.mover_positions().map(|at| [at.x as f32, at.y as f32, 0.0]));
        }
        let (cmd, odo) = (*ctx.command, sim.sensors_of(i).odometry);
        for (channel, v) in [
            (&WHEEL_LEFT_CMD, cmd.left),
            (&WHEEL_RIGHT_CMD, cmd.right),
            (&WHEEL_LEFT_MEASURED, odo.left),
            (&WHEEL_RIGHT_MEASURED, odo.right),
        ] {
            b.push_series(channel, t, v);
        }
        for (channel, v) in ctx.telemetry.scalars() {
            b.push_series(channel, t, v);
        }
        b.push_strengths(ctx.telemetry.array(&RULE_STRENGTHS));
        let mut first_beliefs = false;
        if let Some(beliefs) = ctx.telemetry.beliefs()
            && b.beliefs.push(b.times.len() - 1, beliefs)
        {
            first_beliefs = !std::mem::replace(&mut log.belief_looks, true);
        }
        log.full_path.push(xy(robot.position));
        if first_beliefs {
            let r = self.log_belief_looks(i);
            self.keep(r);
        }
        if self.robots[i].batch.len() >= FLUSH_EVERY {
            self.hand_over(i);
        }
    }
}

impl Plugin for RerunLogger {
    fn on_start(&mut self, sim: &Simulation) {
        let count = sim.robot_count();
        self.robots = (0..count)
            .map(|i| RobotLog {
                paths: RobotPaths::of(i, count, sim.robot_name(i)),
                batch: Batch::default(),
                full_path: Vec::new(),
                start: (sim.robot_of(i).position, sim.robot_of(i).heading),
                belief_looks: false,
            })
            .collect();
        let r = self.log_static_world(sim);
        self.keep(r);
    }

    fn wants_beliefs(&self) -> bool {
        self.beliefs
    }

    fn on_control(&mut self, ctx: &mut ControlContext<'_>) {
        self.record_period(ctx);
    }

    fn on_finish(&mut self, sim: &Simulation, outcome: &Outcome) {
        let r = self.stop_encoder();
        self.keep(r);
        self.rec.set_duration_secs(TIMELINE, sim.time());
        for i in 0..self.robots.len() {
            self.robots[i].full_path.push(xy(sim.robot_of(i).position));
            let path = std::mem::take(&mut self.robots[i].full_path);
            let p = &self.robots[i].paths;
            let r = self.rec.log_static(
                self.path(&format!("{}/path", p.robot)),
                &rerun::LineStrips2D::new([path]).with_colors([p.robot_color]),
            );
            self.keep(r.map_err(RerunError::from));
        }
        let mut lines = vec![outcome.summary()];
        if let Some(fleet) = &outcome.fleet {
            lines.extend(fleet.robots.iter().map(|r| format!("{}: {}", r.name, r.outcome.summary())));
        }
        for line in lines {
            let r = self.rec.log(self.path("outcome"), &rerun::TextLog::new(line));
            self.keep(r.map_err(RerunError::from));
        }
    }
}
