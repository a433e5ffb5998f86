//! `nfnav plot WORLD.ron -o OUT.svg`: a picture like the paper's figures: the world, the
//! trajectory, the points the sonars detected and the target's path; `--speeds` adds the wheel
//! speed profile (Figs 15, 17).

use std::path::PathBuf;

use neurofuzzy_nav::geometry::Point;
use neurofuzzy_nav::sim::{ControlContext, Plugin, Recorder};
use neurofuzzy_nav::world::World;
use plotters::prelude::*;

use super::CliResult;
use super::episode::{Episode, EpisodeArgs};

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    episode: EpisodeArgs,
    /// Add the wheel-speed profile below the map.
    #[arg(long)]
    speeds: bool,
    /// Output SVG file.
    #[arg(short, long, value_name = "OUT.svg")]
    output: PathBuf,
}

/// In a world of several robots, every robot's path and target each period (the recorder keeps
/// the first robot's sensors and commands).
#[derive(Default)]
struct FleetPaths {
    paths: Vec<Vec<Point>>,
    targets: Vec<Point>,
}

impl Plugin for FleetPaths {
    fn on_control(&mut self, ctx: &mut ControlContext<'_>) {
        let (sim, i) = (ctx.sim, ctx.robot);
        self.paths.resize_with(sim.robot_count(), Vec::new);
        self.targets.resize(sim.robot_count(), Point::default());
        self.paths[i].push(sim.robot_of(i).position);
        self.targets[i] = sim.target_of(i);
    }
    fn on_finish(&mut self, sim: &neurofuzzy_nav::sim::Simulation, _: &neurofuzzy_nav::sim::Outcome) {
        for (i, path) in self.paths.iter_mut().enumerate() {
            path.push(sim.robot_of(i).position);
        }
    }
}

pub fn run(args: Args) -> CliResult {
    let mut recorder = Recorder::new();
    let mut fleet = FleetPaths::default();
    let Episode { world, outcome, .. } = args.episode.run(&mut [&mut recorder, &mut fleet])?;
    let size = if args.speeds { (800, 1100) } else { (800, 800) };
    let root = SVGBackend::new(&args.output, size).into_drawing_area();
    let draw = || -> Result<(), Box<dyn std::error::Error>> {
        root.fill(&WHITE)?;
        let (map, speeds) =
            if args.speeds { root.split_vertically(800) } else { (root.clone(), root.clone()) };
        draw_map(&map, &world, &recorder, &fleet, &outcome)?;
        if args.speeds {
            draw_speeds(&speeds, &recorder)?;
        }
        root.present()?;
        Ok(())
    };
    draw().map_err(|e| format!("{}: cannot draw: {e}", args.output.display()))?;
    println!("{}; picture written to {}", outcome.summary(), args.output.display());
    Ok(())
}

fn bounds(world: &World, rec: &Recorder, fleet: &FleetPaths) -> (f64, f64, f64, f64) {
    let mut pts: Vec<Point> =
        world.obstacles.iter().flat_map(|o| o.outline(Point::default()).points).collect();
    pts.extend(rec.path());
    pts.extend(fleet.paths.iter().flatten().copied().chain(fleet.targets.iter().copied()));
    pts.extend(rec.snapshots.iter().map(|s| s.target));
    let (mut x0, mut y0, mut x1, mut y1) =
        (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    for p in pts {
        (x0, y0, x1, y1) = (x0.min(p.x), y0.min(p.y), x1.max(p.x), y1.max(p.y));
    }
    // Square, with a margin.
    let side = (x1 - x0).max(y1 - y0) + 1.0;
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    (cx - side / 2.0, cy - side / 2.0, cx + side / 2.0, cy + side / 2.0)
}

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

fn draw_map(
    area: &Area<'_>,
    world: &World,
    rec: &Recorder,
    fleet: &FleetPaths,
    outcome: &neurofuzzy_nav::sim::Outcome,
) -> Result<(), Box<dyn std::error::Error>> {
    let (x0, y0, x1, y1) = bounds(world, rec, fleet);
    let caption = format!(
        "{}: {} in {:.0} s, {:.1} m, {} contacts",
        world.name,
        if outcome.reached { "reached" } else { "not reached" },
        outcome.time_s,
        outcome.path_length_m,
        outcome.collisions
    );
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(35)
        .y_label_area_size(40)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart.configure_mesh().x_desc("x (m)").y_desc("y (m)").light_line_style(WHITE).draw()?;
    let grey = RGBColor(120, 120, 120);
    for o in &world.obstacles {
        let outline = o.outline(Point::default());
        let pts: Vec<(f64, f64)> = outline.points.iter().map(|p| (p.x, p.y)).collect();
        if outline.half_width > 0.0 {
            // Thickness in pixels from metres.
            let px = (outline.half_width * 2.0 * 800.0 / (x1 - x0)).max(1.0) as u32;
            chart.draw_series(std::iter::once(PathElement::new(pts, grey.stroke_width(px))))?;
        } else {
            chart.draw_series(std::iter::once(Polygon::new(pts, grey.filled())))?;
        }
    }
    if !world.expert_path.is_empty() {
        let pts: Vec<(f64, f64)> = world.expert_path.iter().map(|p| (p.x, p.y)).collect();
        chart
            .draw_series(std::iter::once(PathElement::new(pts, GREEN.stroke_width(1))))?
            .label("expert path")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], GREEN));
    }
    // One dot per 5 cm cell, so long runs do not make huge pictures.
    let cells: std::collections::BTreeSet<(i64, i64)> = rec
        .echo_points()
        .iter()
        .map(|p| ((p.x / 0.05).round() as i64, (p.y / 0.05).round() as i64))
        .collect();
    chart
        .draw_series(cells.iter().map(|&(i, j)| {
            Circle::new((i as f64 * 0.05, j as f64 * 0.05), 1, RGBColor(240, 150, 0).filled())
        }))?
        .label("sonar echoes")
        .legend(|(x, y)| Circle::new((x + 10, y), 3, RGBColor(240, 150, 0).filled()));
    let target: Vec<(f64, f64)> = rec.snapshots.iter().map(|s| (s.target.x, s.target.y)).collect();
    chart
        .draw_series(std::iter::once(PathElement::new(target, RED.stroke_width(2))))?
        .label("target")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
    let path: Vec<(f64, f64)> = rec.path().iter().map(|p| (p.x, p.y)).collect();
    chart
        .draw_series(std::iter::once(PathElement::new(path, BLUE.stroke_width(2))))?
        .label("robot")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
    let s = world.robot.position;
    chart.draw_series(std::iter::once(Circle::new((s.x, s.y), 5, BLUE.filled())))?;
    // The other robots of a fleet: each its path from its start to its target, in a colour of
    // its own.
    if fleet.paths.len() > 1 {
        let others = fleet.paths.iter().zip(&fleet.targets).skip(1);
        for (k, (path, target)) in others.enumerate() {
            let color = Palette99::pick(k + 1).to_rgba();
            let pts: Vec<(f64, f64)> = path.iter().map(|p| (p.x, p.y)).collect();
            let first = pts.first().copied().unwrap_or((target.x, target.y));
            let line = chart.draw_series(std::iter::once(PathElement::new(pts, color.stroke_width(2))))?;
            if k == 0 {
                line.label("other robots")
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
            }
            chart.draw_series([
                Circle::new(first, 4, color.filled()),
                Circle::new((target.x, target.y), 5, color),
            ])?;
        }
    }
    if let Some(last) = rec.snapshots.last() {
        chart.draw_series(std::iter::once(Circle::new((last.target.x, last.target.y), 6, RED.filled())))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

fn draw_speeds(area: &Area<'_>, rec: &Recorder) -> Result<(), Box<dyn std::error::Error>> {
    let t1 = rec.snapshots.last().map_or(1.0, |s| s.time.max(1.0));
    let mut chart = ChartBuilder::on(area)
        .caption("wheel speeds", ("sans-serif", 18))
        .margin(15)
        .x_label_area_size(35)
        .y_label_area_size(50)
        .build_cartesian_2d(0.0..t1, -0.16..0.16)?;
    chart.configure_mesh().x_desc("time (s)").y_desc("m/s").draw()?;
    let series = |f: fn(&neurofuzzy_nav::sim::Snapshot) -> f64| -> Vec<(f64, f64)> {
        rec.snapshots.iter().map(|s| (s.time, f(s))).collect()
    };
    chart
        .draw_series(LineSeries::new(series(|s| s.odometry.left), BLUE.stroke_width(2)))?
        .label("left wheel")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
    chart
        .draw_series(LineSeries::new(series(|s| s.odometry.right), RED.stroke_width(2)))?
        .label("right wheel")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw()?;
    Ok(())
}
