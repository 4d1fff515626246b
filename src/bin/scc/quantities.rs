//! Quantities on the command line: a number with an optional unit (`655mm`, `1.4s`,
//! `30Pa`), checked for its sign, shared by the subcommands.

use crate::output::parse_quantity;
use scc::apparatus::Dimension;
use scc::lbox::geometry::BarLayout;

pub const LENGTH: &[(&str, f64)] = &[("m", 1.0), ("cm", 1e-2), ("mm", 1e-3)];
pub const TIME: &[(&str, f64)] = &[("s", 1.0), ("ms", 1e-3)];
pub const STRESS: &[(&str, f64)] = &[("Pa", 1.0), ("kPa", 1e3)];
pub const VISCOSITY: &[(&str, f64)] = &[("Pa.s", 1.0), ("Pas", 1.0), ("Pa s", 1.0)];
pub const DENSITY: &[(&str, f64)] = &[("kg/m3", 1.0), ("kg/m^3", 1.0)];
pub const FRICTION: &[(&str, f64)] = &[("N.s/m", 1.0), ("Ns/m", 1.0)];

/// A quantity that must be finite and > 0.
pub fn positive(s: &str, units: &[(&str, f64)]) -> Result<f64, String> {
    let v = parse_quantity(s, units)?;
    if v.is_finite() && v > 0.0 { Ok(v) } else { Err(format!("must be positive, got {s}")) }
}
/// A quantity that must be finite and >= 0.
pub fn non_negative(s: &str, units: &[(&str, f64)]) -> Result<f64, String> {
    let v = parse_quantity(s, units)?;
    if v.is_finite() && v >= 0.0 { Ok(v) } else { Err(format!("must not be negative, got {s}")) }
}
pub fn spacing(s: &str) -> Result<f64, String> {
    positive(s, LENGTH)
}
pub fn time_positive(s: &str) -> Result<f64, String> {
    positive(s, TIME)
}
pub fn time_non_negative(s: &str) -> Result<f64, String> {
    non_negative(s, TIME)
}
pub fn stress(s: &str) -> Result<f64, String> {
    non_negative(s, STRESS)
}
pub fn viscosity(s: &str) -> Result<f64, String> {
    positive(s, VISCOSITY)
}
pub fn density(s: &str) -> Result<f64, String> {
    positive(s, DENSITY)
}
pub fn friction(s: &str) -> Result<f64, String> {
    non_negative(s, FRICTION)
}
/// A CFL number in [0.01, 1].
pub fn cfl(s: &str) -> Result<f64, String> {
    let v: f64 = s.trim().parse().map_err(|_| format!("'{s}' is not a number"))?;
    if (0.01..=1.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("the CFL number must lie in [0.01, 1], got {s}"))
    }
}
pub fn regularisation(s: &str) -> Result<f64, String> {
    positive(s, TIME)
}
pub fn bars(s: &str) -> Result<BarLayout, String> {
    let n: i64 = s.trim().parse().map_err(|_| format!("'{s}' is not 0, 2 or 3"))?;
    BarLayout::from_count(n).map_err(|e| e.message().to_string())
}
pub fn dimension(s: &str) -> Result<Dimension, String> {
    let n: i64 = s.trim().parse().map_err(|_| format!("must be 2 or 3, got {s}"))?;
    Dimension::from_count(n).map_err(|e| e.message().to_string())
}
