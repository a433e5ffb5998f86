//! Replays in the Rerun viewer: a plugin that logs a run to a Rerun `RecordingStream` on a
//! `sim_time` timeline (seconds) and a `step` sequence, with a blueprint that opens as a
//! dashboard (the world beside the wheel speeds, the controller's inputs and its rules).
//!
//! What it logs, per control period unless said otherwise:
//! - `world/map/obstacles`: static geometry, once (`world/map` flips y so it points up);
//! - `world/map/movers`, `world/map/target`, `world/map/robot/footprint`,
//!   `world/map/robot/heading`, `world/map/robot/sonar` (each cone clipped at its reading);
//! - `world/map/robot/trail/NNN` and `world/map/target/trail/NNN`: the paths so far, in pieces
//!   of [`TRAIL_PIECE`] samples so the data stays linear in the run's length; the whole path once
//!   more, statically, at the end (`world/map/robot/path`);
//! - `plots/wheel_speed/{left,right}_{cmd,measured}` (Figs 15, 17), `plots/accel/*`,
//!   `plots/inputs/*`, `plots/memory/*` (state, D_m, D_c);
//! - `rules/strength`: the firing strength of every rule (a bar chart).

use std::path::Path;

use rerun::blueprint::{
    BarChartView, Blueprint, Horizontal, Spatial2DView, TimePanel, TimeSeriesView, Vertical,
};
use rerun::{Color, RecordingStream, RecordingStreamBuilder};

use crate::robot::ROBOT_RADIUS;
use crate::robot::sonar::{ANGLES_DEG, CONE_DEG, MAX_RANGE, RING_RADIUS};
use crate::sim::{ControlContext, Outcome, Plugin, Simulation};
use crate::world::Point;

/// Samples (control periods) per trail piece; each piece is one entity.
pub const TRAIL_PIECE: usize = 300;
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
    robot_trail: Vec<[f32; 2]>,
    target_trail: Vec<[f32; 2]>,
    trail_pieces: usize,
    full_path: Vec<[f32; 2]>,
    columns: Columns,
    error: Option<RerunError>,
}

/// Per-period data buffered and sent as columns (`send_columns`): one call per entity every
/// [`FLUSH_EVERY`] periods instead of one `log` call per entity per period, which is what makes
/// logging cheap.
#[derive(Default)]
struct Columns {
    times: Vec<f64>,
    steps: Vec<i64>,
    footprint: Vec<[f32; 2]>,
    heading_vectors: Vec<[f32; 2]>,
    heading_origins: Vec<[f32; 2]>,
    sonar: Vec<Vec<[f32; 2]>>,
    sonar_colors: Vec<Color>,
    target: Vec<[f32; 2]>,
    movers: Vec<Vec<[f32; 2]>>,
    movers_per_row: usize,
    strengths: Vec<Vec<f64>>,
    /// Each time series with its own sample times (non-finite values are skipped).
    series: Vec<(String, Vec<f64>, Vec<f64>)>,
}

/// Periods buffered before the columns are sent.
pub const FLUSH_EVERY: usize = 100;

impl Columns {
    fn push_series(&mut self, name: String, t: f64, v: f64) {
        if !v.is_finite() {
            return;
        }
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

impl RerunLogger {
    pub fn new(rec: RecordingStream) -> Self {
        Self::with_prefix(rec, "")
    }

    /// Logs under `prefix` (e.g. `"memory_off/"`), so several runs share one recording.
    pub fn with_prefix(rec: RecordingStream, prefix: &str) -> Self {
        RerunLogger {
            rec,
            prefix: prefix.to_string(),
            robot_trail: Vec::new(),
            target_trail: Vec::new(),
            trail_pieces: 0,
            full_path: Vec::new(),
            columns: Columns::default(),
            error: None,
        }
    }

    /// The first logging error, if any happened.
    pub fn error(&self) -> Option<&RerunError> {
        self.error.as_ref()
    }

    /// Flushes everything to the sink and reports the first error.
    pub fn finish(mut self) -> Result<(), Box<dyn std::error::Error>> {
        let r = self.flush_columns();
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
        self.rec.log_static(
            self.path("world/map/movers"),
            &rerun::LineStrips2D::update_fields().with_colors([Color::from_rgb(150, 60, 200)]),
        )?;
        if !world.expert_path.is_empty() {
            let pts: Vec<[f32; 2]> = world.expert_path.iter().map(|&p| xy(p)).collect();
            self.rec.log_static(
                self.path("world/map/expert_path"),
                &rerun::LineStrips2D::new([pts]).with_colors([Color::from_rgb(40, 170, 80)]),
            )?;
        }
        Ok(())
    }

    fn log_period(&mut self, ctx: &ControlContext<'_>) -> Result<(), RerunError> {
        let sim = ctx.sim;
        let t = sim.time();
        let robot = sim.robot();
        let p = xy(robot.position);
        let (s, c) = robot.heading.sin_cos();
        let cols = &mut self.columns;
        cols.times.push(t);
        cols.steps.push(sim.step_count() as i64);

        cols.footprint.push(p);
        cols.heading_vectors.push([(0.3 * c) as f32, (0.3 * s) as f32]);
        cols.heading_origins.push(p);

        // Sonar cones clipped at their readings.
        let sonar = sim.sensors().sonar;
        let half = (CONE_DEG / 2.0).to_radians();
        for (a, d) in ANGLES_DEG.iter().zip(sonar) {
            let axis = robot.heading + a.to_radians();
            let o =
                [robot.position.x + RING_RADIUS * axis.cos(), robot.position.y + RING_RADIUS * axis.sin()];
            let mut pts = vec![[o[0] as f32, o[1] as f32]];
            for k in 0..=2 {
                let b = axis - half + half * k as f64;
                pts.push([(o[0] + d * b.cos()) as f32, (o[1] + d * b.sin()) as f32]);
            }
            pts.push(pts[0]);
            cols.sonar.push(pts);
            cols.sonar_colors.push(if d < MAX_RANGE {
                Color::from_rgb(240, 150, 0)
            } else {
                Color::from_rgb(80, 80, 80)
            });
        }

        let target = sim.target_position();
        cols.target.push(xy(target));
        let world = sim.world();
        cols.movers_per_row = world.movers.len();
        for (m, at) in world.movers.iter().zip(sim.mover_positions()) {
            cols.movers.push(m.shape.outline(at).points.into_iter().map(xy).collect());
        }

        let cmd = *ctx.command;
        let odo = sim.sensors().odometry;
        for (name, v) in [
            ("plots/wheel_speed/left_cmd", cmd.left),
            ("plots/wheel_speed/right_cmd", cmd.right),
            ("plots/wheel_speed/left_measured", odo.left),
            ("plots/wheel_speed/right_measured", odo.right),
        ] {
            cols.push_series(format!("{}{name}", self.prefix), t, v);
        }
        for (name, v) in ctx.telemetry.scalars() {
            cols.push_series(format!("{}plots/{name}", self.prefix), t, v);
        }

        cols.strengths.push(ctx.telemetry.array("rules/strength").map(<[f64]>::to_vec).unwrap_or_default());

        self.rec.set_duration_secs("sim_time", t);
        self.rec.set_time_sequence("step", sim.step_count() as i64);

        // Trails: the current piece grows; finished pieces stay as they were last logged.
        self.robot_trail.push(p);
        self.target_trail.push(xy(target));
        self.full_path.push(p);
        let piece = self.trail_pieces;
        let full = self.robot_trail.len() > TRAIL_PIECE;
        if full || self.robot_trail.len() % TRAIL_EVERY == 1 {
            self.rec.log(
                self.path(&format!("world/map/robot/trail/{piece:03}")),
                &rerun::LineStrips2D::new([self.robot_trail.clone()]).with_colors([robot_color()]),
            )?;
            self.rec.log(
                self.path(&format!("world/map/target/trail/{piece:03}")),
                &rerun::LineStrips2D::new([self.target_trail.clone()])
                    .with_colors([target_color()])
                    .with_radii([0.01]),
            )?;
        }
        if full {
            // Start the next piece where this one ends, so the trail has no gaps.
            self.robot_trail = vec![p];
            self.target_trail = vec![xy(target)];
            self.trail_pieces += 1;
        }
        if self.columns.times.len() >= FLUSH_EVERY {
            self.flush_columns()?;
        }
        Ok(())
    }

    /// Sends the buffered periods as columns.
    fn flush_columns(&mut self) -> Result<(), RerunError> {
        let cols = std::mem::take(&mut self.columns);
        let n = cols.times.len();
        if n == 0 {
            return Ok(());
        }
        let index = || {
            [
                rerun::TimeColumn::new_duration_secs("sim_time", cols.times.iter().copied()),
                rerun::TimeColumn::new_sequence("step", cols.steps.iter().copied()),
            ]
        };
        let ones = std::iter::repeat_n(1, n);
        self.rec.send_columns(
            self.path("world/map/robot/footprint"),
            index(),
            rerun::Ellipses2D::update_fields().with_centers(cols.footprint).columns(ones.clone())?,
        )?;
        self.rec.send_columns(
            self.path("world/map/robot/heading"),
            index(),
            rerun::Arrows2D::update_fields()
                .with_vectors(cols.heading_vectors)
                .with_origins(cols.heading_origins)
                .columns(ones.clone())?,
        )?;
        self.rec.send_columns(
            self.path("world/map/robot/sonar"),
            index(),
            rerun::LineStrips2D::update_fields()
                .with_strips(cols.sonar)
                .with_colors(cols.sonar_colors)
                .columns(std::iter::repeat_n(ANGLES_DEG.len(), n))?,
        )?;
        self.rec.send_columns(
            self.path("world/map/target"),
            index(),
            rerun::Points2D::update_fields().with_positions(cols.target).columns(ones.clone())?,
        )?;
        if cols.movers_per_row > 0 {
            self.rec.send_columns(
                self.path("world/map/movers"),
                index(),
                rerun::LineStrips2D::update_fields()
                    .with_strips(cols.movers)
                    .columns(std::iter::repeat_n(cols.movers_per_row, n))?,
            )?;
        }
        if cols.strengths.iter().all(|q| !q.is_empty()) {
            let tensors: Vec<rerun::components::TensorData> =
                cols.strengths.into_iter().map(Into::into).collect();
            self.rec.send_columns(
                self.path("rules/strength"),
                index(),
                rerun::BarChart::update_fields().with_many_values(tensors).columns(ones.clone())?,
            )?;
        }
        for (name, times, values) in cols.series {
            self.rec.send_columns(
                name,
                [rerun::TimeColumn::new_duration_secs("sim_time", times)],
                rerun::Scalars::new(values).columns_of_unit_batches()?,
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
        let r = self.log_period(ctx);
        self.keep(r);
    }

    fn on_finish(&mut self, sim: &Simulation, outcome: &Outcome) {
        let r = self.flush_columns();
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
                let verdict = format!(
                    "{}: {} in {:.1} s, path {:.2} m, {} contacts, min clearance {:.3} m{}",
                    outcome.world,
                    if outcome.reached { "reached" } else { "not reached" },
                    outcome.time_s,
                    outcome.path_length_m,
                    outcome.collisions,
                    outcome.min_clearance_m,
                    if outcome.dead_cycle { ", dead cycle" } else { "" }
                );
                self.rec.log(self.path("outcome"), &rerun::TextLog::new(verdict))
            });
        self.keep(r);
    }
}
