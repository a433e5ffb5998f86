//! A recorded demonstration: per control period the controller's inputs and the desired wheel
//! accelerations `ŷ`, in SI units, saved as CSV so training can be repeated without simulating.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::fuzzy::{Accelerations, Inputs};
use crate::geometry::Point;

/// One control period of a demonstration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrainingSample {
    /// Simulated time, s.
    pub time: f64,
    /// Where the robot was (for plots; not used in training).
    pub position: Point,
    /// The robot's heading when the sample was taken, rad.
    pub heading: f64,
    /// What the controller would have been given (SI).
    pub inputs: Inputs,
    /// The accelerations that reproduce the demonstrated wheel speeds (SI, m/s²).
    pub desired: Accelerations,
}

/// A demonstration, in recorded order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Dataset {
    /// The samples, in recorded order.
    pub samples: Vec<TrainingSample>,
}

/// A dataset file that cannot be read or written.
#[derive(Debug, thiserror::Error)]
#[error("{}{}: {message}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct DatasetError {
    /// The dataset's file.
    pub path: PathBuf,
    /// The line of the file, when the problem is on one.
    pub line: Option<u64>,
    /// What is wrong.
    pub message: String,
}

/// The CSV header, in order.
const COLUMNS: [&str; 11] = [
    "t_s",
    "x_m",
    "y_m",
    "heading_rad",
    "d_left_m",
    "d_front_m",
    "d_right_m",
    "target_bearing_rad",
    "speed_m_s",
    "a_left_m_s2",
    "a_right_m_s2",
];

/// One CSV row, with units in the column names.
#[derive(Serialize, Deserialize)]
struct Row {
    t_s: f64,
    x_m: f64,
    y_m: f64,
    heading_rad: f64,
    d_left_m: f64,
    d_front_m: f64,
    d_right_m: f64,
    target_bearing_rad: f64,
    speed_m_s: f64,
    a_left_m_s2: f64,
    a_right_m_s2: f64,
}

impl Dataset {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Writes the CSV form (a header with units, one row per sample).
    pub fn save(&self, path: &Path) -> Result<(), DatasetError> {
        let err = |message: String| DatasetError { path: path.to_path_buf(), line: None, message };
        let mut w = csv::Writer::from_path(path).map_err(|e| err(e.to_string()))?;
        for s in &self.samples {
            w.serialize(Row {
                t_s: s.time,
                x_m: s.position.x,
                y_m: s.position.y,
                heading_rad: s.heading,
                d_left_m: s.inputs.d_left,
                d_front_m: s.inputs.d_front,
                d_right_m: s.inputs.d_right,
                target_bearing_rad: s.inputs.target_bearing,
                speed_m_s: s.inputs.speed,
                a_left_m_s2: s.desired.left,
                a_right_m_s2: s.desired.right,
            })
            .map_err(|e| err(e.to_string()))?;
        }
        w.flush().map_err(|e| err(e.to_string()))
    }

    /// Reads the CSV form; a malformed or non-finite value is reported with its line.
    pub fn load(path: &Path) -> Result<Self, DatasetError> {
        let mut r = csv::Reader::from_path(path).map_err(|e| DatasetError {
            path: path.to_path_buf(),
            line: None,
            message: e.to_string(),
        })?;
        let mut samples = Vec::new();
        for row in r.deserialize::<Row>() {
            let row = row.map_err(|e| DatasetError {
                path: path.to_path_buf(),
                line: e.position().map(|p| p.line()),
                message: match e.kind() {
                    csv::ErrorKind::Deserialize { err, .. } => match err.field() {
                        Some(f) => format!(
                            "column {} ({}): {}",
                            f + 1,
                            COLUMNS.get(f as usize).unwrap_or(&"?"),
                            err.kind()
                        ),
                        None => err.to_string(),
                    },
                    _ => e.to_string(),
                },
            })?;
            let line = samples.len() as u64 + 2;
            let values = [
                row.t_s,
                row.x_m,
                row.y_m,
                row.heading_rad,
                row.d_left_m,
                row.d_front_m,
                row.d_right_m,
                row.target_bearing_rad,
                row.speed_m_s,
                row.a_left_m_s2,
                row.a_right_m_s2,
            ];
            if let Some(i) = values.iter().position(|v| v.is_nan()) {
                return Err(DatasetError {
                    path: path.to_path_buf(),
                    line: Some(line),
                    message: format!("column {} ({}): NaN is not a measurement", i + 1, COLUMNS[i]),
                });
            }
            samples.push(TrainingSample {
                time: row.t_s,
                position: Point::new(row.x_m, row.y_m),
                heading: row.heading_rad,
                inputs: Inputs {
                    d_left: row.d_left_m,
                    d_front: row.d_front_m,
                    d_right: row.d_right_m,
                    target_bearing: row.target_bearing_rad,
                    speed: row.speed_m_s,
                },
                desired: Accelerations { left: row.a_left_m_s2, right: row.a_right_m_s2 },
            });
        }
        if samples.is_empty() {
            return Err(DatasetError { path: path.to_path_buf(), line: None, message: "no samples".into() });
        }
        Ok(Dataset { samples })
    }
}
