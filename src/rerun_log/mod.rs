//! Replays in the Rerun viewer: a plugin that logs a run to a Rerun `RecordingStream` on a
//! `sim_time` timeline (seconds) and a `step` sequence, with a layout that opens as a dashboard
//! (the world beside the wheel speeds, the controller's inputs and its rules).
//!
//! What it logs, per control period unless said otherwise:
//! - `world/map/obstacles`: static geometry, once, before anything else (`world/map` flips y so
//!   it points up);
//! - `world/map/movers/N`: each mover's outline once, statically, and its position each period;
//! - `world/map/target`, `world/map/robot/footprint`, `world/map/robot/heading`,
//!   `world/map/robot/sonar` (each cone clipped at its reading);
//! - `world/map/robot/trail/{recent,past}` and `world/map/target/trail/{recent,past}`: the paths
//!   so far, in four entities however long the run (see [`TRAIL_PIECE`]); the whole path once more,
//!   statically, at the end (`world/map/robot/path`);
//! - `plots/wheel_speed/{left,right}_{cmd,measured}` (Figs 15, 17) and `plots/<channel>` for
//!   every scalar the controller publishes ([`crate::telemetry`]), labelled by its channel;
//! - `rules/strength`: the firing strength of every rule (a bar chart).
//!
//! Cost: the simulation thread only copies each period's numbers into a buffer; every
//! [`FLUSH_EVERY`] periods the buffer goes to an encoder thread that builds the geometry and sends
//! it as columns (`send_columns`). Building and sending on the simulation thread cost it about a
//! fifth more time per period, mostly in the allocator.

mod batch;
pub mod blueprint;
mod encoder;
mod logger;
mod trail;
mod training;

use std::path::Path;

use rerun::{Color, RecordingStream, RecordingStreamBuilder};

pub use blueprint::{Layout, View, ViewKind};
pub use logger::RerunLogger;
pub use trail::{TRAIL_EVERY, TRAIL_PIECE};
pub use training::log_training_errors;

use crate::telemetry::Channel;

/// Errors from the Rerun SDK.
#[derive(Debug, thiserror::Error)]
pub enum RerunError {
    #[error(transparent)]
    /// The SDK's stream failed.
    Stream(#[from] rerun::RecordingStreamError),
    #[error("cannot flush the recording: {0}")]
    /// Writing the recording out failed.
    Flush(#[from] rerun::sink::SinkFlushError),
}

/// Periods buffered before they are handed to the encoder thread (100 s of a 0.1-s period). Each
/// hand-over becomes one chunk per entity, and the file writer's cost is mostly per chunk: at 100
/// periods it spent about 50 ms of CPU on the main example's recording, at 1000 about 15 ms,
/// time taken from the simulation thread on a two-core machine.
pub const FLUSH_EVERY: usize = 1000;

/// The timeline the recordings are played on.
pub const TIMELINE: &str = "sim_time";

/// Opens a recording saved to an `.rrd` file, laid out as `layout` (e.g.
/// [`blueprint::dashboard`]).
pub fn save_with(path: &Path, app_id: &'static str, layout: &Layout) -> Result<RecordingStream, RerunError> {
    let rec = RecordingStreamBuilder::new(app_id).save(path)?;
    layout.send(&rec, TIMELINE)?;
    Ok(rec)
}

/// Opens a recording saved to an `.rrd` file, with the dashboard layout.
pub fn save_to(path: &Path, app_id: &'static str) -> Result<RecordingStream, RerunError> {
    save_with(path, app_id, &blueprint::dashboard(""))
}

const LIGHT_BLUE: [u8; 3] = [130, 180, 255];
const BLUE: [u8; 3] = [40, 110, 230];
const LIGHT_RED: [u8; 3] = [255, 150, 130];
const RED: [u8; 3] = [230, 60, 40];

/// The logger's own series: the wheel speeds, commanded and measured.
pub const WHEEL_LEFT_CMD: Channel =
    Channel { name: "wheel_speed/left_cmd", label: "left commanded", unit: "m/s", color: LIGHT_BLUE };
/// The left wheel's measured speed.
pub const WHEEL_LEFT_MEASURED: Channel =
    Channel { name: "wheel_speed/left_measured", label: "left measured", unit: "m/s", color: BLUE };
/// The right wheel's commanded speed.
pub const WHEEL_RIGHT_CMD: Channel =
    Channel { name: "wheel_speed/right_cmd", label: "right commanded", unit: "m/s", color: LIGHT_RED };
/// The right wheel's measured speed.
pub const WHEEL_RIGHT_MEASURED: Channel =
    Channel { name: "wheel_speed/right_measured", label: "right measured", unit: "m/s", color: RED };

fn color([r, g, b]: [u8; 3]) -> Color {
    Color::from_rgb(r, g, b)
}

/// Where one robot's entities go, and its colours.
#[derive(Clone, Debug)]
pub(crate) struct RobotPaths {
    /// Footprint, heading, sonar cones, trail and path under it.
    pub robot: String,
    /// Its target (and the target's trail).
    pub target: String,
    /// Its series under it.
    pub plots: String,
    /// Its rules' firing strengths.
    pub rules: String,
    pub robot_color: Color,
    pub target_color: Color,
}

/// Distinct colours for the robots of a fleet (Tableau's palette, then a lighter round).
const FLEET_COLORS: [[u8; 3]; 10] = [
    [31, 119, 180],
    [255, 127, 14],
    [44, 160, 44],
    [214, 39, 40],
    [148, 103, 189],
    [140, 86, 75],
    [227, 119, 194],
    [127, 127, 127],
    [188, 189, 34],
    [23, 190, 207],
];

impl RobotPaths {
    /// The one robot of a one-robot world: `world/map/robot`, `world/map/target`, `plots`,
    /// `rules/strength`.
    pub fn single() -> Self {
        RobotPaths {
            robot: "world/map/robot".into(),
            target: "world/map/target".into(),
            plots: "plots".into(),
            rules: "rules/strength".into(),
            robot_color: color(BLUE),
            target_color: color(RED),
        }
    }

    /// Robot `index` of a fleet, named `name`: `world/map/robots/NAME` (its target under it as
    /// `…/target`), `plots/NAME`, `rules/NAME/strength`, in a colour of its own.
    pub fn fleet(index: usize, name: &str) -> Self {
        let name = entity_name(name);
        let [r, g, b] = FLEET_COLORS[index % FLEET_COLORS.len()];
        let lighten = |c: u8| if index >= FLEET_COLORS.len() { c / 2 + 128 } else { c };
        let robot_color = Color::from_rgb(lighten(r), lighten(g), lighten(b));
        RobotPaths {
            robot: format!("world/map/robots/{name}"),
            target: format!("world/map/robots/{name}/target"),
            plots: format!("plots/{name}"),
            rules: format!("rules/{name}/strength"),
            robot_color,
            target_color: robot_color,
        }
    }

    /// Robot `i`'s paths in a world of `count` robots.
    pub fn of(i: usize, count: usize, name: &str) -> Self {
        if count > 1 { Self::fleet(i, name) } else { Self::single() }
    }
}

/// A robot's name as one part of an entity path: letters, digits, `_` and `-` kept, anything
/// else `_`.
pub fn entity_name(name: &str) -> String {
    name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c } else { '_' }).collect()
}

/// The layout a world's recording opens with: [`blueprint::dashboard`] for one robot,
/// [`blueprint::fleet`] for several.
pub fn layout_for(world: &crate::world::World) -> Layout {
    match world.robot_count() {
        1 => blueprint::dashboard(""),
        _ => blueprint::fleet(&world.robot_entries().iter().map(|r| r.name.clone()).collect::<Vec<_>>()),
    }
}
