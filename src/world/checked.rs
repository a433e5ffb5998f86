//! Field-level checks run by the parser itself, so the RON error names the exact line and column.

use serde::{Deserialize, Deserializer};

use super::Point;

fn check<'de, D: Deserializer<'de>>(ok: impl Fn(f64) -> bool, what: &str, d: D) -> Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    if ok(v) { Ok(v) } else { Err(serde::de::Error::custom(format!("expected {what}, found {v}"))) }
}

pub fn finite<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    check(f64::is_finite, "a finite number", d)
}

pub fn positive<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    check(|v| v.is_finite() && v > 0.0, "a finite number greater than 0", d)
}

pub fn positive_pair<'de, D: Deserializer<'de>>(d: D) -> Result<(f64, f64), D::Error> {
    let (a, b) = <(f64, f64)>::deserialize(d)?;
    if [a, b].iter().all(|v| v.is_finite() && *v > 0.0) {
        Ok((a, b))
    } else {
        Err(serde::de::Error::custom(format!("expected two finite numbers greater than 0, found ({a}, {b})")))
    }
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
