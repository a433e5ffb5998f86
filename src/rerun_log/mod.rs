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

fn robot_color() -> Color {
    color(BLUE)
}

fn target_color() -> Color {
    color(RED)
}
