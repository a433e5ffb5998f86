//! The encoder thread's side of the logger: turns batches of periods into geometry and sends
//! them as columns, one sender per entity.

use std::collections::HashSet;

use rerun::{Color, RecordingStream, TimeColumn};

use super::batch::{Batch, Strengths};
use super::trail::{Row, Trail};
use super::{RobotPaths, TIMELINE, color};

/// What the SDK's senders return (the logger wraps it in its [`super::RerunError`]).
type StreamResult = Result<(), rerun::RecordingStreamError>;
use crate::robot::sonar::{ANGLES_DEG, CONE_DEG, COUNT, MAX_RANGE, RING_RADIUS};

pub(super) struct Encoder {
    rec: RecordingStream,
    prefix: String,
    /// Where this robot's entities go.
    paths: RobotPaths,
    /// Per sonar, the robot-frame unit vectors of its cone's right edge, axis and left edge.
    cone_directions: [[[f64; 2]; 3]; COUNT],
    robot_trail: Trail,
    target_trail: Trail,
    /// Series whose label and colour have been logged.
    labelled: HashSet<&'static str>,
}

/// The two time columns of the rows of a batch at the given sample indices.
fn index(b: &Batch, rows: impl Iterator<Item = usize> + Clone) -> [TimeColumn; 2] {
    [
        TimeColumn::new_duration_secs(TIMELINE, rows.clone().map(|i| b.times[i])),
        TimeColumn::new_sequence("step", rows.map(|i| b.steps[i])),
    ]
}

impl Encoder {
    pub fn new(rec: RecordingStream, prefix: String, paths: RobotPaths) -> Self {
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
            paths,
            cone_directions,
            robot_trail: Trail::default(),
            target_trail: Trail::default(),
            labelled: HashSet::new(),
        }
    }

    fn path(&self, p: &str) -> String {
        format!("{}{p}", self.prefix)
    }

    pub fn send(&mut self, b: Batch) -> StreamResult {
        let centres: Vec<[f32; 2]> = b.poses.iter().map(|p| [p[0] as f32, p[1] as f32]).collect();
        self.send_robot(&b, &centres)?;
        self.send_sonar(&b)?;
        self.send_target(&b)?;
        self.send_movers(&b)?;
        self.send_strengths(&b)?;
        self.send_series(&b)?;
        self.send_beliefs(&b)?;
        let rows = self.robot_trail.extend(&centres);
        let (robot, color) = (format!("{}/trail", self.paths.robot), self.paths.robot_color);
        self.send_trail(&b, &robot, rows.recent, rows.past, color, None)?;
        let rows = self.target_trail.extend(&b.targets);
        let (target, color) = (format!("{}/trail", self.paths.target), self.paths.target_color);
        self.send_trail(&b, &target, rows.recent, rows.past, color, Some(0.01))
    }

    fn send_robot(&self, b: &Batch, centres: &[[f32; 2]]) -> StreamResult {
        let n = b.len();
        let ones = || std::iter::repeat_n(1, n);
        let headings: Vec<[f32; 2]> =
            b.poses.iter().map(|p| [(0.3 * p[2].cos()) as f32, (0.3 * p[2].sin()) as f32]).collect();
        self.rec.send_columns(
            self.path(&format!("{}/footprint", self.paths.robot)),
            index(b, 0..n),
            rerun::Ellipses2D::update_fields().with_centers(centres.to_vec()).columns(ones())?,
        )?;
        self.rec.send_columns(
            self.path(&format!("{}/heading", self.paths.robot)),
            index(b, 0..n),
            rerun::Arrows2D::update_fields()
                .with_vectors(headings)
                .with_origins(centres.to_vec())
                .columns(ones())?,
        )
    }

    /// Sonar cones clipped at their readings: fixed robot-frame directions, rotated by the
    /// heading; orange when they echo.
    fn send_sonar(&self, b: &Batch) -> StreamResult {
        let n = b.len();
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
            self.path(&format!("{}/sonar", self.paths.robot)),
            index(b, 0..n),
            rerun::LineStrips2D::update_fields()
                .with_strips(strips)
                .with_colors(colors)
                .columns(std::iter::repeat_n(COUNT, n))?,
        )
    }

    fn send_target(&self, b: &Batch) -> StreamResult {
        let n = b.len();
        self.rec.send_columns(
            self.path(&self.paths.target),
            index(b, 0..n),
            rerun::Points2D::update_fields()
                .with_positions(b.targets.clone())
                .columns(std::iter::repeat_n(1, n))?,
        )
    }

    /// Each mover's frame moves; its outline was logged once, statically.
    fn send_movers(&self, b: &Batch) -> StreamResult {
        let n = b.len();
        for i in 0..b.mover_count {
            let translations = b.movers.iter().skip(i).step_by(b.mover_count).copied();
            self.rec.send_columns(
                self.path(&format!("world/map/movers/{i}")),
                index(b, 0..n),
                rerun::Transform3D::update_fields()
                    .with_many_translation(translations)
                    .columns(std::iter::repeat_n(1, n))?,
            )?;
        }
        Ok(())
    }

    fn send_strengths(&self, b: &Batch) -> StreamResult {
        let Strengths::PerPeriod(rules) = b.rule_count else { return Ok(()) };
        if rules == 0 {
            return Ok(());
        }
        let n = b.len();
        let tensors: Vec<rerun::components::TensorData> =
            b.strengths.chunks(rules).map(|q| q.to_vec().into()).collect();
        self.rec.send_columns(
            self.path(&self.paths.rules),
            index(b, 0..n),
            rerun::BarChart::update_fields().with_many_values(tensors).columns(std::iter::repeat_n(1, n))?,
        )
    }

    /// Every series under `plots/`, labelled (once) by its channel.
    fn send_series(&mut self, b: &Batch) -> StreamResult {
        for (channel, times, values) in &b.series {
            let path = self.path(&format!("{}/{}", self.paths.plots, channel.name));
            if self.labelled.insert(channel.name) {
                let label = if channel.unit.is_empty() {
                    channel.label.to_string()
                } else {
                    format!("{} ({})", channel.label, channel.unit)
                };
                self.rec.log_static(
                    path.as_str(),
                    &rerun::SeriesLines::new().with_names([label]).with_colors([color(channel.color)]),
                )?;
            }
            self.rec.send_columns(
                path,
                [TimeColumn::new_duration_secs(TIMELINE, times.iter().copied())],
                rerun::Scalars::new(values.iter().copied()).columns_of_unit_batches()?,
            )?;
        }
        Ok(())
    }

    /// The navigator's beliefs under `…/beliefs` (its odometry frame, placed at the start pose):
    /// where it thinks it is, labelled with what drives, and where the target; its route and subgoal; the echoes it
    /// takes for movers; its map's obstacle cells, in the periods it published them.
    fn send_beliefs(&self, b: &Batch) -> StreamResult {
        let r = &b.beliefs;
        if r.rows.is_empty() {
            return Ok(());
        }
        let at = |p: &str| self.path(&format!("{}/beliefs/{p}", self.paths.robot));
        let rows = || r.rows.iter().copied();
        // Colours and sizes were logged once, statically (the logger's `log_belief_looks`).
        self.rec.send_columns(
            at("pose"),
            index(b, rows()),
            rerun::Points2D::update_fields()
                .with_positions(r.poses.clone())
                .with_labels(r.doing.iter().copied())
                .columns(r.pose_len.iter().copied())?,
        )?;
        let mut strips = Vec::with_capacity(r.rows.len());
        let mut from = 0;
        for &n in &r.route_len {
            if n > 0 {
                strips.push(r.route[from..from + n].to_vec());
            }
            from += n;
        }
        let with_way: Vec<usize> = r.route_len.iter().map(|&n| (n > 0) as usize).collect();
        self.rec.send_columns(
            at("route"),
            index(b, rows()),
            rerun::LineStrips2D::update_fields().with_strips(strips).columns(with_way)?,
        )?;
        // At most one point per row: the subgoal and the believed target.
        for (part, points, lengths) in
            [("subgoal", &r.subgoals, &r.subgoal_len), ("target", &r.targets, &r.target_len)]
        {
            self.rec.send_columns(
                at(part),
                index(b, rows()),
                rerun::Points2D::update_fields()
                    .with_positions(points.clone())
                    .columns(lengths.iter().copied())?,
            )?;
        }
        self.rec.send_columns(
            at("movers"),
            index(b, rows()),
            rerun::Arrows2D::update_fields()
                .with_origins(r.movers.iter().map(|m| m.0))
                .with_vectors(r.movers.iter().map(|m| m.1))
                .columns(r.mover_len.iter().copied())?,
        )?;
        if !r.maps.is_empty() {
            let cells: Vec<[f32; 2]> = r.maps.iter().flat_map(|m| m.2.iter().copied()).collect();
            let radii: Vec<f32> =
                r.maps.iter().flat_map(|m| std::iter::repeat_n(0.5 * m.1, m.2.len())).collect();
            self.rec.send_columns(
                at("map"),
                index(b, r.maps.iter().map(|m| m.0)),
                rerun::Points2D::update_fields()
                    .with_positions(cells)
                    .with_radii(radii)
                    .columns(r.maps.iter().map(|m| m.2.len()))?,
            )?;
        }
        Ok(())
    }

    fn send_trail(
        &self,
        b: &Batch,
        entity: &str,
        recent: Vec<Row>,
        past: Vec<Row>,
        color: Color,
        radius: Option<f32>,
    ) -> StreamResult {
        for (part, rows) in [("recent", recent), ("past", past)] {
            if rows.is_empty() {
                continue;
            }
            let count = rows.len();
            let at = rows.iter().map(|(i, _)| *i).collect::<Vec<_>>();
            let mut strips =
                rerun::LineStrips2D::new(rows.into_iter().map(|(_, s)| s)).with_colors(vec![color; count]);
            if let Some(r) = radius {
                strips = strips.with_radii(vec![r; count]);
            }
            // One strip per row, so one colour (and radius) per row.
            self.rec.send_columns(
                self.path(&format!("{entity}/{part}")),
                index(b, at.into_iter()),
                strips.columns(std::iter::repeat_n(1, count))?,
            )?;
        }
        Ok(())
    }
}
