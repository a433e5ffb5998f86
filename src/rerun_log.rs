//! Replays in the Rerun viewer: a plugin that logs a run to a Rerun `RecordingStream` on a
//! `sim_time` timeline (seconds) and a `step` sequence, with a blueprint that opens as a
//! dashboard (the world beside the wheel speeds, the controller's inputs and its rules).
//!
//! What it logs, per control period unless said otherwise:
//! - `world/map/obstacles`: static geometry, once (`world/map` flips y so it points up);
//! - `world/map/movers/N`: each mover's outline once, statically, and its position each period;
//! - `world/map/target`, `world/map/robot/footprint`, `world/map/robot/heading`,
//!   `world/map/robot/sonar` (each cone clipped at its reading);
//! - `world/map/robot/trail/NNN` and `world/map/target/trail/NNN`: the paths so far, in pieces
//!   of [`TRAIL_PIECE`] samples so the data stays linear in the run's length; the whole path once
//!   more, statically, at the end (`world/map/robot/path`);
//! - `plots/wheel_speed/{left,right}_{cmd,measured}` (Figs 15, 17), `plots/accel/*`,
//!   `plots/inputs/*`, `plots/memory/*` (state, D_m, D_c): every scalar the controller publishes;
//! - `rules/strength`: the firing strength of every rule (a bar chart).
//!
//! Cost: the simulation thread only copies each period's numbers into a buffer; every
//! [`FLUSH_EVERY`] periods the buffer goes to an encoder thread that builds the geometry and sends
//! it as columns (`send_columns`). Building and sending on the simulation thread cost it about a
//! fifth more time per period, mostly in the allocator.

use std::path::Path;
use std::sync::mpsc;
use std::thread::JoinHandle;

use rerun::blueprint::{
    BarChartView, Blueprint, Horizontal, Spatial2DView, TimePanel, TimeSeriesView, Vertical,
};
use rerun::{Color, RecordingStream, RecordingStreamBuilder};

use crate::robot::ROBOT_RADIUS;
use crate::robot::sonar::{ANGLES_DEG, CONE_DEG, COUNT, MAX_RANGE, RING_RADIUS};
use crate::sim::{ControlContext, Outcome, Plugin, Simulation};
use crate::world::Point;

/// Samples (control periods) per trail piece; each piece is one entity.
pub const TRAIL_PIECE: usize = 100;
/// The growing piece is re-logged every this many samples (the footprint every sample).
pub const TRAIL_EVERY: usize = 10;

/// Errors from the Rerun SDK.
pub type RerunError = rerun::RecordingStreamError;

/// The dashboard the recording opens with.
pub fn blueprint() -> Blueprint {
    Blueprint::new(
        Horizontal::new([
            Spatial2DView::new("World").with_origin("world").into(),
            Vertical::new([
                TimeSeriesView::new("Wheel speeds (m/s)").with_origin("plots/wheel_speed").into(),
                TimeSeriesView::new("Controller inputs (m, rad, m/s)").with_origin("plots/inputs").into(),
                TimeSeriesView::new("Accelerations (m/s²)").with_origin("plots/accel").into(),
                TimeSeriesView::new("State memory (state, D_m, D_c in m)").with_origin("plots/memory").into(),
                BarChartView::new("Rule firing strengths q_k").with_origin("rules").into(),
            ])
            .with_row_shares([0.28, 0.2, 0.16, 0.16, 0.2])
            .into(),
        ])
        .with_column_shares([0.55, 0.45]),
    )
    .with_time_panel(
        TimePanel::new()
            .with_timeline("sim_time")
            .with_play_state(rerun::blueprint::components::PlayState::Following),
    )
}

/// The dashboard of a training recording: the demonstration run beside the criterion's curve.
pub fn training_blueprint() -> Blueprint {
    Blueprint::new(
        Horizontal::new([
            Spatial2DView::new("Demonstration").with_origin("world").into(),
            Vertical::new([
                BarChartView::new("Training: mean E per sample ((cm/s²)²), epoch 0 = before")
                    .with_origin("training/error_per_epoch")
                    .into(),
                TimeSeriesView::new("Desired accelerations ŷ (m/s²)").with_origin("plots/accel").into(),
                TimeSeriesView::new("Wheel speeds (m/s)").with_origin("plots/wheel_speed").into(),
            ])
            .into(),
        ])
        .with_column_shares([0.55, 0.45]),
    )
}

/// Logs a training run's error curve (`errors[0]` before training, then one per epoch): as a
/// static bar chart `training/error_per_epoch` (visible whatever the timeline) and as scalars
/// `training_curve/error` on an `epoch` sequence.
pub fn log_training_errors(rec: &RecordingStream, errors: &[f64]) -> Result<(), RerunError> {
    rec.log_static("training/error_per_epoch", &rerun::BarChart::new(errors.to_vec()))?;
    rec.log_static("training_curve/error", &rerun::SeriesLines::new().with_names(["mean E"]))?;
    rec.send_columns(
        "training_curve/error",
        [rerun::TimeColumn::new_sequence("epoch", 0..errors.len() as i64)],
        rerun::Scalars::new(errors.iter().copied()).columns_of_unit_batches()?,
    )?;
    Ok(())
}

/// Opens a recording saved to an `.rrd` file, with the dashboard blueprint.
pub fn save_to(path: &Path, app_id: &'static str) -> Result<RecordingStream, RerunError> {
    RecordingStreamBuilder::new(app_id).with_blueprint(blueprint()).save(path)
}

/// The logging plugin. Attach it after the controller so it sees this period's command and
/// telemetry. Logging errors are kept (the first one) rather than stopping the simulation.
pub struct RerunLogger {
    rec: RecordingStream,
    /// Prefix of every entity path ("" for one robot; e.g. "no_memory/" to put two runs in one
    /// recording side by side).
    prefix: String,
    batch: Batch,
    encoder: Option<EncoderThread>,
    full_path: Vec<[f32; 2]>,
    error: Option<RerunError>,
}

/// The channel to the encoder thread and the thread itself (which returns its first error).
type EncoderThread = (mpsc::Sender<Batch>, JoinHandle<Result<(), RerunError>>);

/// Periods buffered before they are handed to the encoder thread.
pub const FLUSH_EVERY: usize = 100;

/// One buffer of periods, as plain numbers.
#[derive(Default)]
struct Batch {
    times: Vec<f64>,
    steps: Vec<i64>,
    /// x, y, heading.
    poses: Vec<[f64; 3]>,
    sonar: Vec<[f64; COUNT]>,
    targets: Vec<[f32; 2]>,
    /// Per period, every mover's position, row-major.
    movers: Vec<[f32; 3]>,
    mover_count: usize,
    /// Each time series (path without the prefix), with its own sample times: non-finite values
    /// are left out.
    series: Vec<(&'static str, Vec<f64>, Vec<f64>)>,
    strengths: Vec<f32>,
    rules: usize,
}

impl Batch {
    fn len(&self) -> usize {
        self.times.len()
    }

    fn push_series(&mut self, name: &'static str, t: f64, v: f64) {
        if !v.is_finite() {
            return;
        }
        // The same names arrive in the same order every period, so the search is short.
        match self.series.iter_mut().find(|(n, _, _)| *n == name) {
            Some((_, ts, vs)) => {
                ts.push(t);
                vs.push(v);
            }
            None => self.series.push((name, vec![t], vec![v])),
        }
    }
}

fn xy(p: Point) -> [f32; 2] {
    [p.x as f32, p.y as f32]
}

fn robot_color() -> Color {
    Color::from_rgb(40, 110, 230)
}

fn target_color() -> Color {
    Color::from_rgb(230, 60, 40)
}

fn prefixed(prefix: &str, p: &str) -> String {
    format!("{prefix}{p}")
}

impl RerunLogger {
    pub fn new(rec: RecordingStream) -> Self {
        Self::with_prefix(rec, "")
    }

    /// Logs under `prefix` (e.g. `"memory_off/"`), so several runs share one recording.
    pub fn with_prefix(rec: RecordingStream, prefix: &str) -> Self {
        RerunLogger {
            rec,
            prefix: prefix.to_string(),
            batch: Batch::default(),
            encoder: None,
            full_path: Vec::new(),
            error: None,
        }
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
        prefixed(&self.prefix, p)
    }

    fn keep(&mut self, r: Result<(), RerunError>) {
        if let (Err(e), None) = (r, &self.error) {
            self.error = Some(e);
        }
    }

    /// Hands the buffered periods to the encoder thread (started on first use).
    fn hand_over(&mut self) {
        if self.batch.len() == 0 {
            return;
        }
        let batch = std::mem::take(&mut self.batch);
        let (tx, _) = self.encoder.get_or_insert_with(|| {
            let (tx, rx) = mpsc::channel::<Batch>();
            let mut encoder = Encoder::new(self.rec.clone(), self.prefix.clone());
            let handle = std::thread::Builder::new()
                .name("rerun_log encoder".into())
                .spawn(move || {
                    for batch in rx {
                        encoder.send(batch)?;
                    }
                    Ok(())
                })
                .expect("cannot spawn the Rerun encoder thread");
            (tx, handle)
        });
        // A send fails only if the thread has ended, i.e. with an error that join reports.
        let _ = tx.send(batch);
    }

    /// Sends the rest and waits for the encoder thread; returns its first error.
    fn stop_encoder(&mut self) -> Result<(), RerunError> {
        self.hand_over();
        match self.encoder.take() {
            Some((tx, handle)) => {
                drop(tx);
                handle.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic))
            }
            None => Ok(()),
        }
    }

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
        let (blue, red) = (robot_color(), target_color());
        let (light_blue, light_red) = (Color::from_rgb(130, 180, 255), Color::from_rgb(255, 150, 130));
        for (name, label, color) in [
            ("plots/wheel_speed/left_cmd", "left commanded", light_blue),
            ("plots/wheel_speed/left_measured", "left measured", blue),
            ("plots/wheel_speed/right_cmd", "right commanded", light_red),
            ("plots/wheel_speed/right_measured", "right measured", red),
            ("plots/accel/left", "a_l", blue),
            ("plots/accel/right", "a_r", red),
            ("plots/inputs/d_left", "d_l", blue),
            ("plots/inputs/d_front", "d_f", Color::from_rgb(40, 160, 60)),
            ("plots/inputs/d_right", "d_r", red),
            ("plots/inputs/target_bearing", "bearing", Color::from_rgb(150, 60, 200)),
            ("plots/inputs/speed", "r_s", Color::from_rgb(230, 150, 20)),
            ("plots/memory/state", "state", Color::from_rgb(20, 20, 20)),
            ("plots/memory/d_m", "D_m", blue),
            ("plots/memory/d_c", "D_c", red),
        ] {
            self.rec.log_static(
                self.path(name),
                &rerun::SeriesLines::new().with_names([label]).with_colors([color]),
            )?;
        }
        // Colours of the entities sent as columns, once.
        let r = ROBOT_RADIUS as f32;
        self.rec.log_static(
            self.path("world/map/robot/footprint"),
            &rerun::Ellipses2D::update_fields().with_half_sizes([[r, r]]).with_colors([robot_color()]),
        )?;
        self.rec.log_static(
            self.path("world/map/robot/heading"),
            &rerun::Arrows2D::update_fields().with_colors([robot_color()]),
        )?;
        self.rec.log_static(
            self.path("world/map/target"),
            &rerun::Points2D::update_fields().with_colors([target_color()]).with_radii([0.12]),
        )?;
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
        Ok(())
    }

    /// Copies this period's numbers; nothing is built or sent here.
    fn record_period(&mut self, ctx: &ControlContext<'_>) {
        let sim = ctx.sim;
        let t = sim.time();
        let robot = sim.robot();
        let b = &mut self.batch;
        b.times.push(t);
        b.steps.push(sim.step_count() as i64);
        b.poses.push([robot.position.x, robot.position.y, robot.heading]);
        b.sonar.push(sim.sensors().sonar);
        let target = sim.target_position();
        b.targets.push(xy(target));
        b.mover_count = sim.world().movers.len();
        b.movers.extend(sim.mover_positions().map(|at| [at.x as f32, at.y as f32, 0.0]));

        let cmd = *ctx.command;
        let odo = sim.sensors().odometry;
        for (name, v) in [
            ("plots/wheel_speed/left_cmd", cmd.left),
            ("plots/wheel_speed/right_cmd", cmd.right),
            ("plots/wheel_speed/left_measured", odo.left),
            ("plots/wheel_speed/right_measured", odo.right),
        ] {
            b.push_series(name, t, v);
        }
        for (name, v) in ctx.telemetry.scalars() {
            b.push_series(name, t, v);
        }
        match ctx.telemetry.array("rules/strength") {
            // f32 is plenty for a bar chart and halves the data.
            Some(q) if b.rules == 0 || q.len() == b.rules => {
                b.rules = q.len();
                b.strengths.extend(q.iter().map(|&v| v as f32));
            }
            // A controller without strengths (not the Navigator), or a changing rule count:
            // the chart is left out of this batch.
            _ => b.rules = usize::MAX,
        }
        self.full_path.push(xy(robot.position));
        if b.len() >= FLUSH_EVERY {
            self.hand_over();
        }
    }
}

/// The re-sent strips of one trail piece: (piece number, sample indices, robot strips, target
/// strips).
type TrailRows = (usize, Vec<usize>, Vec<Vec<[f32; 2]>>, Vec<Vec<[f32; 2]>>);

/// The encoder thread's side: turns batches into geometry and columns.
struct Encoder {
    rec: RecordingStream,
    prefix: String,
    /// Per sonar, the robot-frame unit vectors of its cone's right edge, axis and left edge.
    cone_directions: [[[f64; 2]; 3]; COUNT],
    robot_trail: Vec<[f32; 2]>,
    target_trail: Vec<[f32; 2]>,
    trail_pieces: usize,
}

impl Encoder {
    fn new(rec: RecordingStream, prefix: String) -> Self {
        let half = CONE_DEG / 2.0;
        let cone_directions = ANGLES_DEG.map(|a| {
            [-half, 0.0, half].map(|off| {
                let (s, c) = (a + off).to_radians().sin_cos();
                [c, s]
            })
        });
        Encoder {
            rec,
            prefix,
            cone_directions,
            robot_trail: Vec::new(),
            target_trail: Vec::new(),
            trail_pieces: 0,
        }
    }

    fn path(&self, p: &str) -> String {
        prefixed(&self.prefix, p)
    }

    fn send(&mut self, b: Batch) -> Result<(), RerunError> {
        let n = b.len();
        let index = |rows: &[usize]| {
            [
                rerun::TimeColumn::new_duration_secs("sim_time", rows.iter().map(|&i| b.times[i])),
                rerun::TimeColumn::new_sequence("step", rows.iter().map(|&i| b.steps[i])),
            ]
        };
        let all: Vec<usize> = (0..n).collect();
        let ones = || std::iter::repeat_n(1, n);

        let centres: Vec<[f32; 2]> = b.poses.iter().map(|p| [p[0] as f32, p[1] as f32]).collect();
        let headings: Vec<[f32; 2]> =
            b.poses.iter().map(|p| [(0.3 * p[2].cos()) as f32, (0.3 * p[2].sin()) as f32]).collect();
        self.rec.send_columns(
            self.path("world/map/robot/footprint"),
            index(&all),
            rerun::Ellipses2D::update_fields().with_centers(centres.clone()).columns(ones())?,
        )?;
        self.rec.send_columns(
            self.path("world/map/robot/heading"),
            index(&all),
            rerun::Arrows2D::update_fields()
                .with_vectors(headings)
                .with_origins(centres.clone())
                .columns(ones())?,
        )?;

        // Sonar cones clipped at their readings: fixed robot-frame directions, rotated by the
        // heading.
        let mut strips = Vec::with_capacity(n * COUNT);
        let mut colors = Vec::with_capacity(n * COUNT);
        for (pose, readings) in b.poses.iter().zip(&b.sonar) {
            let (s, c) = pose[2].sin_cos();
            let rotate = |[x, y]: [f64; 2]| [c * x - s * y, s * x + c * y];
            for (dirs, &d) in self.cone_directions.iter().zip(readings) {
                let axis = rotate(dirs[1]);
                let o = [pose[0] + RING_RADIUS * axis[0], pose[1] + RING_RADIUS * axis[1]];
                let apex = [o[0] as f32, o[1] as f32];
                let mut pts = Vec::with_capacity(5);
                pts.push(apex);
                for &dir in dirs {
                    let [x, y] = rotate(dir);
                    pts.push([(o[0] + d * x) as f32, (o[1] + d * y) as f32]);
                }
                pts.push(apex);
                strips.push(pts);
                colors.push(if d < MAX_RANGE {
                    Color::from_rgb(240, 150, 0)
                } else {
                    Color::from_rgb(80, 80, 80)
                });
            }
        }
        self.rec.send_columns(
            self.path("world/map/robot/sonar"),
            index(&all),
            rerun::LineStrips2D::update_fields()
                .with_strips(strips)
                .with_colors(colors)
                .columns(std::iter::repeat_n(COUNT, n))?,
        )?;
        self.rec.send_columns(
            self.path("world/map/target"),
            index(&all),
            rerun::Points2D::update_fields().with_positions(b.targets.clone()).columns(ones())?,
        )?;
        for i in 0..b.mover_count {
            let translations = b.movers.iter().skip(i).step_by(b.mover_count).copied();
            self.rec.send_columns(
                self.path(&format!("world/map/movers/{i}")),
                index(&all),
                rerun::Transform3D::update_fields().with_many_translation(translations).columns(ones())?,
            )?;
        }
        if b.rules > 0 && b.rules != usize::MAX {
            let tensors: Vec<rerun::components::TensorData> =
                b.strengths.chunks(b.rules).map(|q| q.to_vec().into()).collect();
            self.rec.send_columns(
                self.path("rules/strength"),
                index(&all),
                rerun::BarChart::update_fields().with_many_values(tensors).columns(ones())?,
            )?;
        }
        for (name, times, values) in b.series {
            // Telemetry names ("inputs/d_left") go under plots/; ours already start with it.
            let path = if name.starts_with("plots/") {
                self.path(name)
            } else {
                self.path(&format!("plots/{name}"))
            };
            self.rec.send_columns(
                path,
                [rerun::TimeColumn::new_duration_secs("sim_time", times)],
                rerun::Scalars::new(values).columns_of_unit_batches()?,
            )?;
        }
        self.send_trails(&b.times, &b.steps, &centres, &b.targets)
    }

    /// The trails: the current piece grows and is re-sent every [`TRAIL_EVERY`] samples; a full
    /// piece stays as it was last sent and the next one starts where it ends.
    fn send_trails(
        &mut self,
        times: &[f64],
        steps: &[i64],
        robot: &[[f32; 2]],
        target: &[[f32; 2]],
    ) -> Result<(), RerunError> {
        let mut rows: Vec<TrailRows> = Vec::new();
        for i in 0..times.len() {
            self.robot_trail.push(robot[i]);
            self.target_trail.push(target[i]);
            let full = self.robot_trail.len() > TRAIL_PIECE;
            if full || self.robot_trail.len() % TRAIL_EVERY == 1 {
                if rows.last().is_none_or(|r| r.0 != self.trail_pieces) {
                    rows.push((self.trail_pieces, Vec::new(), Vec::new(), Vec::new()));
                }
                let row = rows.last_mut().expect("just pushed");
                row.1.push(i);
                row.2.push(self.robot_trail.clone());
                row.3.push(self.target_trail.clone());
            }
            if full {
                self.robot_trail = vec![robot[i]];
                self.target_trail = vec![target[i]];
                self.trail_pieces += 1;
            }
        }
        for (piece, at, robot_strips, target_strips) in rows {
            let index = || {
                [
                    rerun::TimeColumn::new_duration_secs("sim_time", at.iter().map(|&i| times[i])),
                    rerun::TimeColumn::new_sequence("step", at.iter().map(|&i| steps[i])),
                ]
            };
            // One strip per row, so one colour (and radius) per row.
            let rows = at.len();
            let ones = std::iter::repeat_n(1, rows);
            self.rec.send_columns(
                self.path(&format!("world/map/robot/trail/{piece:03}")),
                index(),
                rerun::LineStrips2D::new(robot_strips)
                    .with_colors(vec![robot_color(); rows])
                    .columns(ones.clone())?,
            )?;
            self.rec.send_columns(
                self.path(&format!("world/map/target/trail/{piece:03}")),
                index(),
                rerun::LineStrips2D::new(target_strips)
                    .with_colors(vec![target_color(); rows])
                    .with_radii(vec![0.01; rows])
                    .columns(ones)?,
            )?;
        }
        Ok(())
    }
}

impl Plugin for RerunLogger {
    fn on_start(&mut self, sim: &Simulation) {
        let r = self.log_static_world(sim);
        self.keep(r);
    }

    fn on_control(&mut self, ctx: &mut ControlContext<'_>) {
        self.record_period(ctx);
    }

    fn on_finish(&mut self, sim: &Simulation, outcome: &Outcome) {
        let r = self.stop_encoder();
        self.keep(r);
        self.rec.set_duration_secs("sim_time", sim.time());
        self.full_path.push(xy(sim.robot().position));
        let path = std::mem::take(&mut self.full_path);
        let r = self
            .rec
            .log_static(
                self.path("world/map/robot/path"),
                &rerun::LineStrips2D::new([path]).with_colors([robot_color()]),
            )
            .and_then(|()| {
                let verdict = outcome.summary();
                self.rec.log(self.path("outcome"), &rerun::TextLog::new(verdict))
            });
        self.keep(r);
    }
}
