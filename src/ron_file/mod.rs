//! Reading and writing the crate's RON files (worlds, parameters, rule bases) with errors that name
//! the file, the line and the column, and checked number types that let the parser itself report
//! where a value is wrong.

pub(crate) mod locate;

use std::fmt;
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::{Deserialize, Deserializer, Serialize};

/// Where in a file something is wrong, and what.
/// Printed `FILE:LINE:COLUMN: message`, or `FILE: message` when there is no line.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub struct FileError {
    /// The file (or a placeholder such as `<stdin>`).
    pub path: PathBuf,
    /// 1-based line; 0 when the problem has no single place (e.g. the file cannot be read).
    pub line: usize,
    /// 1-based column; 0 when unknown.
    pub column: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let path = self.path.display();
        match (self.line, self.column) {
            (0, _) => write!(f, "{path}: {}", self.message),
            (line, 0) => write!(f, "{path}:{line}: {}", self.message),
            (line, column) => write!(f, "{path}:{line}:{column}: {}", self.message),
        }
    }
}

impl FileError {
    /// An error at `line`, `column` of `path`.
    pub fn new(path: impl Into<PathBuf>, line: usize, column: usize, message: impl Into<String>) -> Self {
        FileError { path: path.into(), line, column, message: message.into() }
    }
}

/// Parses RON text. `path` only labels errors (use a placeholder such as `<stdin>` for text that
/// did not come from a file).
/// Optional values may be written without `Some(…)` (`noise: (…)`).
pub fn from_str<T: DeserializeOwned>(text: &str, path: &Path) -> Result<T, FileError> {
    ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str(text)
        .map_err(|e: ron::error::SpannedError| {
            FileError::new(path, e.span.start.line, e.span.start.col, e.code.to_string())
        })
}

/// Reads a text file; a file that is not UTF-8 is named with the offset of its first bad byte.
pub fn read_text(path: &Path) -> Result<String, FileError> {
    let bytes =
        std::fs::read(path).map_err(|e| FileError::new(path, 0, 0, format!("cannot read file: {e}")))?;
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let text = String::from_utf8_lossy(&e.as_bytes()[..at]);
        let line = text.matches('\n').count() + 1;
        let column = text.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        FileError::new(path, line, column, format!("not UTF-8 text: invalid byte at offset {at}"))
    })
}

/// Reads and parses a RON file.
pub fn load<T: DeserializeOwned>(path: &Path) -> Result<T, FileError> {
    from_str(&read_text(path)?, path)
}

/// Serialises a value as pretty RON, breaking lines down to 4 levels of nesting.
pub fn to_string<T: Serialize>(value: &T) -> Result<String, ron::Error> {
    to_string_with_depth(value, 4)
}

/// Serialises a value as pretty RON, breaking lines down to `depth` levels of nesting (deeper
/// values stay on one line).
pub fn to_string_with_depth<T: Serialize>(value: &T, depth: usize) -> Result<String, ron::Error> {
    let config = ron::ser::PrettyConfig::new().depth_limit(depth).struct_names(true);
    ron::ser::to_string_pretty(value, config)
}

/// Writes a value as pretty RON.
pub fn save<T: Serialize>(value: &T, path: &Path) -> Result<(), FileError> {
    save_text(to_string(value), path)
}

fn save_text(text: Result<String, ron::Error>, path: &Path) -> Result<(), FileError> {
    let text = text.map_err(|e| FileError::new(path, 0, 0, format!("cannot write RON: {e}")))?;
    std::fs::write(path, text + "\n")
        .map_err(|e| FileError::new(path, 0, 0, format!("cannot write file: {e}")))
}

/// A type kept in RON files (worlds, parameter sets, rule bases): one way to load, parse, print
/// and save them, with errors that name the file, the line and the column.
pub trait RonFile: Serialize + DeserializeOwned {
    /// Levels of nesting the pretty printer puts on lines of their own.
    const LINE_DEPTH: usize = 4;

    /// Checks that the parser cannot make (a world's geometry): on failure, the message and the
    /// line and column of `text` it concerns.
    fn check_parsed(&self, _text: &str) -> Result<(), (usize, usize, String)> {
        Ok(())
    }

    /// Loads and checks a file.
    fn load(path: &Path) -> Result<Self, FileError> {
        Self::from_ron(&read_text(path)?, path)
    }

    /// Parses and checks RON text; `path` labels errors.
    fn from_ron(text: &str, path: &Path) -> Result<Self, FileError> {
        let value: Self = from_str(text, path)?;
        value
            .check_parsed(text)
            .map_err(|(line, column, message)| FileError::new(path, line, column, message))?;
        Ok(value)
    }

    /// The value as pretty RON.
    fn to_ron(&self) -> Result<String, ron::Error> {
        to_string_with_depth(self, Self::LINE_DEPTH)
    }

    /// Writes the value as pretty RON.
    fn save(&self, path: &Path) -> Result<(), FileError> {
        save_text(self.to_ron(), path)
    }
}

/// A finite `f64` (no NaN, no infinity); rejected where it is parsed.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd, Default, Serialize)]
#[serde(transparent)]
pub struct Finite(pub f64);

/// A finite `f64` strictly greater than zero; rejected where it is parsed.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd, Serialize)]
#[serde(transparent)]
pub struct Positive(pub f64);

impl Finite {
    /// The check, also for values built in code: `v`, or what is wrong with it.
    pub fn check(v: f64) -> Result<f64, String> {
        if v.is_finite() { Ok(v) } else { Err(format!("expected a finite number, found {v}")) }
    }
}

impl Positive {
    /// The check, also for values built in code: `v`, or what is wrong with it.
    pub fn check(v: f64) -> Result<f64, String> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(format!("expected a finite number greater than 0, found {v}"))
        }
    }
}

impl<'de> Deserialize<'de> for Finite {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Finite::check(f64::deserialize(d)?).map(Finite).map_err(serde::de::Error::custom)
    }
}

impl<'de> Deserialize<'de> for Positive {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Positive::check(f64::deserialize(d)?).map(Positive).map_err(serde::de::Error::custom)
    }
}

impl fmt::Display for Finite {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt(f)
    }
}
