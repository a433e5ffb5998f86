//! BARN (the Benchmark for Autonomous Robot Navigation): its Gazebo world files turned into our
//! worlds, with its start, goal, success radius and optimal path.
//!
//! A BARN world (`world_N.world`, SDF) is 300-odd static models `unit_cylinder_K`, each a
//! cylinder of radius 0.075 m at the model's pose (the `<state>` block's pose when the file has
//! one, as Gazebo loads it). The episode of the challenge's `run.py`: start (−2.25, 3) heading
//! +y, goal (−2.25, 13), success within 1 m. Its time limit, 100 s for a Jackal at up to 2 m/s,
//! is scaled by the speed ratio to our robot's 0.15 m/s: 100 × 2 / 0.15 ≈ 1333.3 s. The optimal
//! path `path_N.npy` (NumPy int64, shape (k, 2), grid cells of 0.15 m) becomes the world's
//! `reference_path` as `run.py` builds it: the start, the cells at (x·0.15 − 4.575,
//! y·0.15 + 5.075), the goal.

use std::path::{Path, PathBuf};

use crate::geometry::Point;
use crate::ron_file::FileError;
use crate::world::{Motion, Obstacle, RobotStart, World};

/// BARN's start, heading and goal (`run.py`).
pub const START: Point = Point::new(-2.25, 3.0);
/// BARN's start heading (+y), degrees.
pub const START_HEADING_DEG: f64 = 90.0;
/// BARN's goal, 10 m ahead of the start.
pub const GOAL: Point = Point::new(-2.25, 13.0);
/// BARN's success radius, m.
pub const SUCCESS_RADIUS: f64 = 1.0;
/// BARN's time limit scaled from the Jackal's 2 m/s to our 0.15 m/s (100 × 2 / 0.15), to 0.1 s.
pub const TIME_LIMIT: f64 = 1333.3;
/// The grid of the path files: cell size and the world position of cell (0, 0), m.
const CELL: f64 = 0.15;
const GRID_ORIGIN: Point = Point::new(-4.575, 5.075);

/// Reads one BARN world file, and its optimal path if `path_file` is given.
pub fn import(world_file: &Path, path_file: Option<&Path>) -> Result<World, FileError> {
    let text = crate::ron_file::read_text(world_file)?;
    let mut world = from_sdf(&text, world_file)?;
    if let Some(p) = path_file {
        let bytes =
            std::fs::read(p).map_err(|e| FileError::new(p, 0, 0, format!("cannot read file: {e}")))?;
        world.reference_path = reference_path(&read_path_cells(&bytes, p)?);
    }
    Ok(world)
}

/// The optimal-path file that goes with a world file, where BARN keeps it:
/// `path_files/path_N.npy` beside `world_N.world` (or `path_N.npy` in the same folder).
pub fn path_file_for(world_file: &Path) -> Option<PathBuf> {
    let index = world_index(world_file)?;
    let dir = world_file.parent().unwrap_or(Path::new("."));
    let name = format!("path_{index}.npy");
    [dir.join("path_files").join(&name), dir.join(&name)].into_iter().find(|p| p.is_file())
}

/// N of `world_N.world`.
pub fn world_index(world_file: &Path) -> Option<u32> {
    world_file.file_stem()?.to_str()?.strip_prefix("world_")?.parse().ok()
}

/// The world described by BARN SDF text; `path` labels errors and names the world.
pub fn from_sdf(text: &str, path: &Path) -> Result<World, FileError> {
    let doc = roxmltree::Document::parse(text).map_err(|e| {
        let p = e.pos();
        FileError::new(path, p.row as usize, p.col as usize, format!("not an SDF (XML) file: {e}"))
    })?;
    let at = |node: roxmltree::Node<'_, '_>| {
        let p = doc.text_pos_at(node.range().start);
        (p.row as usize, p.col as usize)
    };
    let fail = |node: roxmltree::Node<'_, '_>, message: String| {
        let (line, column) = at(node);
        FileError::new(path, line, column, message)
    };
    let world = doc
        .root_element()
        .children()
        .find(|n| n.has_tag_name("world"))
        .ok_or_else(|| FileError::new(path, 1, 1, "no <world> element in the SDF file"))?;
    // Gazebo places models where the <state> block says, when there is one.
    let state_pose = |name: &str| {
        world
            .children()
            .filter(|n| n.has_tag_name("state"))
            .flat_map(|s| s.children())
            .find(|m| m.has_tag_name("model") && m.attribute("name") == Some(name))
            .and_then(|m| child(m, "pose"))
    };
    let mut obstacles = Vec::new();
    for model in world.children().filter(|n| n.has_tag_name("model")) {
        let name = model.attribute("name").unwrap_or("");
        let Some(geometry) = model
            .descendants()
            .find(|n| n.has_tag_name("collision"))
            .and_then(|c| child(c, "geometry"))
            .and_then(|g| g.children().find(|n| n.is_element()))
        else {
            continue; // a model without collision geometry (lights, markers)
        };
        if geometry.has_tag_name("plane") {
            continue; // the ground
        }
        let pose_node = state_pose(name).or_else(|| child(model, "pose"));
        let pose = match pose_node {
            Some(p) => numbers(p, 6).map_err(|m| fail(p, format!("model `{name}`: <pose> {m}")))?,
            None => vec![0.0; 6],
        };
        let center = Point::new(pose[0], pose[1]);
        let obstacle = match geometry.tag_name().name() {
            "cylinder" => {
                let r = child(geometry, "radius")
                    .ok_or_else(|| fail(geometry, format!("model `{name}`: cylinder without <radius>")))?;
                let radius = numbers(r, 1).map_err(|m| fail(r, format!("model `{name}`: <radius> {m}")))?[0];
                if radius <= 0.0 {
                    return Err(fail(
                        r,
                        format!("model `{name}`: radius must be greater than 0, found {radius}"),
                    ));
                }
                Obstacle::Circle { center, radius }
            }
            "box" => {
                let s = child(geometry, "size")
                    .ok_or_else(|| fail(geometry, format!("model `{name}`: box without <size>")))?;
                let size = numbers(s, 3).map_err(|m| fail(s, format!("model `{name}`: <size> {m}")))?;
                if size[0] <= 0.0 || size[1] <= 0.0 {
                    return Err(fail(s, format!("model `{name}`: box sides must be greater than 0")));
                }
                Obstacle::Rect { center, size: (size[0], size[1]), angle_deg: pose[5].to_degrees() }
            }
            other => {
                return Err(fail(
                    geometry,
                    format!(
                        "model `{name}`: unsupported collision geometry <{other}> (cylinders and boxes are)"
                    ),
                ));
            }
        };
        obstacles.push(obstacle);
    }
    if obstacles.is_empty() {
        return Err(FileError::new(path, 1, 1, "no cylinder or box models: not a BARN world"));
    }
    let name = match world_index(path) {
        Some(i) => format!("barn_{i}"),
        None => path.file_stem().and_then(|s| s.to_str()).unwrap_or("barn").to_string(),
    };
    Ok(World {
        name,
        robot: RobotStart { position: START, heading_deg: START_HEADING_DEG },
        target: Motion::Fixed(GOAL),
        robots: Vec::new(),
        obstacles,
        movers: Vec::new(),
        time_limit: TIME_LIMIT,
        reach_radius: SUCCESS_RADIUS,
        expert_path: Vec::new(),
        reference_path: Vec::new(),
        noise: None,
    })
}

fn child<'a, 'i>(node: roxmltree::Node<'a, 'i>, tag: &str) -> Option<roxmltree::Node<'a, 'i>> {
    node.children().find(|n| n.has_tag_name(tag))
}

/// The first `n` whitespace-separated finite numbers of an element's text.
fn numbers(node: roxmltree::Node<'_, '_>, n: usize) -> Result<Vec<f64>, String> {
    let text = node.text().unwrap_or("");
    let v: Vec<f64> = text
        .split_whitespace()
        .map(|w| w.parse::<f64>().map_err(|_| format!("`{w}` is not a number")))
        .collect::<Result<_, _>>()?;
    if v.len() < n {
        return Err(format!("needs {n} numbers, found {}", v.len()));
    }
    if let Some(bad) = v.iter().find(|x| !x.is_finite()) {
        return Err(format!("{bad} is not a finite number"));
    }
    Ok(v)
}

/// The grid cells of a BARN path file: a NumPy array of integers of shape (k, 2).
pub fn read_path_cells(bytes: &[u8], path: &Path) -> Result<Vec<(i64, i64)>, FileError> {
    let err = |m: String| FileError::new(path, 0, 0, m);
    let file = npyz::NpyFile::new(bytes).map_err(|e| err(format!("not a NumPy .npy file: {e}")))?;
    let shape = file.shape().to_vec();
    if shape.len() != 2 || shape[1] != 2 {
        return Err(err(format!("expected an array of shape (k, 2), found {shape:?}")));
    }
    let strides = file.strides().to_vec();
    let dtype = file.dtype();
    let flat: Vec<i64> =
        file.into_vec::<i64>().map_err(|e| err(format!("expected 64-bit integers ({dtype:?}): {e}")))?;
    let at = |r: u64, c: u64| flat[(r * strides[0] + c * strides[1]) as usize];
    Ok((0..shape[0]).map(|r| (at(r, 0), at(r, 1))).collect())
}

/// `run.py`'s path: the start, each cell's centre in the world, the goal (repeated points
/// dropped: they add nothing to the length).
pub fn reference_path(cells: &[(i64, i64)]) -> Vec<Point> {
    let mut points = vec![START];
    // Rounded to µm: the cells lie on a 0.075 m lattice, and files then read 4.575, not 4.5750000000000002.
    let um = |v: f64| (v * 1e6).round() / 1e6;
    points.extend(
        cells.iter().map(|&(x, y)| {
            Point::new(um(x as f64 * CELL + GRID_ORIGIN.x), um(y as f64 * CELL + GRID_ORIGIN.y))
        }),
    );
    points.push(GOAL);
    points.dedup();
    points
}
