//! Field-level checks run by the parser itself, so the RON error names the exact line and column.
//! The checks are those of [`crate::ron_file::Finite`] and [`crate::ron_file::Positive`]; these
//! adapt them to plain `f64` fields.

use serde::{Deserialize, Deserializer};

use crate::geometry::Point;
use crate::ron_file::{Finite, Positive};

pub fn finite<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Finite::deserialize(d).map(|v| v.0)
}

pub fn positive<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Positive::deserialize(d).map(|v| v.0)
}

pub fn positive_pair<'de, D: Deserializer<'de>>(d: D) -> Result<(f64, f64), D::Error> {
    <(Positive, Positive)>::deserialize(d).map(|(a, b)| (a.0, b.0))
}

fn at_least<'de, D: Deserializer<'de>>(n: usize, d: D) -> Result<Vec<Point>, D::Error> {
    let v = Vec::<Point>::deserialize(d)?;
    if v.len() >= n {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!("expected at least {n} points, found {}", v.len())))
    }
}

pub fn at_least_two<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Point>, D::Error> {
    at_least(2, d)
}

pub fn at_least_three<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Point>, D::Error> {
    at_least(3, d)
}
