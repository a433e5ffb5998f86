//! Reading and writing the crate's RON files (worlds, parameters, rule bases) with errors that name
//! the file, the line and the column, and checked number types that let the parser itself report
//! where a value is wrong.

use std::fmt;
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::{Deserialize, Deserializer, Serialize};

/// Where in a file something is wrong, and what.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}:{line}:{column}: {message}", path.display())]
pub struct FileError {
    pub path: PathBuf,
    /// 1-based line; 0 when the problem has no single place (e.g. the file cannot be read).
    pub line: usize,
    /// 1-based column; 0 when unknown.
    pub column: usize,
    pub message: String,
}

impl FileError {
    pub fn new(path: impl Into<PathBuf>, line: usize, column: usize, message: impl Into<String>) -> Self {
        FileError { path: path.into(), line, column, message: message.into() }
    }
}

/// Parses RON text. `path` only labels errors (use a placeholder such as `<stdin>` for text that
/// did not come from a file).
pub fn from_str<T: DeserializeOwned>(text: &str, path: &Path) -> Result<T, FileError> {
    ron::Options::default().from_str(text).map_err(|e: ron::error::SpannedError| {
        FileError::new(path, e.span.start.line, e.span.start.col, e.code.to_string())
    })
}

/// Reads and parses a RON file.
pub fn load<T: DeserializeOwned>(path: &Path) -> Result<T, FileError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| FileError::new(path, 0, 0, format!("cannot read file: {e}")))?;
    from_str(&text, path)
}

/// Serialises a value as pretty RON.
pub fn to_string<T: Serialize>(value: &T) -> String {
    let config = ron::ser::PrettyConfig::new().depth_limit(4).struct_names(true);
    // Serialising the crate's own plain data types cannot fail (no maps with non-string keys,
    // no non-serialisable values).
    ron::ser::to_string_pretty(value, config).expect("crate types always serialise to RON")
}

/// Writes a value as pretty RON.
pub fn save<T: Serialize>(value: &T, path: &Path) -> Result<(), FileError> {
    std::fs::write(path, to_string(value) + "\n")
        .map_err(|e| FileError::new(path, 0, 0, format!("cannot write file: {e}")))
}

/// A finite `f64` (no NaN, no infinity); rejected where it is parsed.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd, Default, Serialize)]
#[serde(transparent)]
pub struct Finite(pub f64);

impl<'de> Deserialize<'de> for Finite {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = f64::deserialize(d)?;
        if v.is_finite() {
            Ok(Finite(v))
        } else {
            Err(serde::de::Error::custom(format!("expected a finite number, found {v}")))
        }
    }
}

/// A finite `f64` strictly greater than zero; rejected where it is parsed.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd, Serialize)]
#[serde(transparent)]
pub struct Positive(pub f64);

impl<'de> Deserialize<'de> for Positive {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = f64::deserialize(d)?;
        if v.is_finite() && v > 0.0 {
            Ok(Positive(v))
        } else {
            Err(serde::de::Error::custom(format!("expected a finite number greater than 0, found {v}")))
        }
    }
}

impl fmt::Display for Finite {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt(f)
    }
}
