//! Plastic viscosity of the cement paste from its w/cm (thesis §4.3-4.4, Table 4.2).
//!
//! Table 4.2 (after Sun et al., 2006) lists the paste viscosity at the six w/cm of the design
//! grades 30-80 MPa, once for the paste alone and once with the ~2 % entrapped air included
//! (Einstein's Eq. 4.5 with `[eta] = 1`). Eq. 4.7 uses the paste + air column, so that is what
//! [`paste_viscosity`] returns; [`paste_viscosity_without_air`] gives the other column.
//!
//! The numbers are read from `data/paste_viscosity.csv` at compile time and parsed once,
//! so they cannot drift from the transcribed table.
//!
//! Between table points the viscosity is interpolated **piecewise linearly in w/cm**. The table
//! is strictly decreasing in w/cm and has two significant digits; a linear interpolant keeps that
//! monotonicity exactly, reproduces every table point, and invents no curvature the data do not
//! show (a cubic spline would overshoot between 0.40 and 0.47 where the slope changes; a PCHIP
//! would be monotone too but differs from linear by less than the table's rounding, 0.005 Pa s).
//! Outside the table, `[0.35, 0.63]`, the paste model is not extrapolated: `OutOfRange`.

use std::sync::OnceLock;

use crate::error::check;
use crate::{Error, Result};

/// Table 4.2 as transcribed, compiled into the library.
const TABLE_4_2_CSV: &str =
    include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/data/paste_viscosity.csv"));

/// One row of Table 4.2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PasteRow {
    /// Design grade, Pa (the "mix designation" column, MPa in the thesis).
    pub grade: f64,
    /// Water to cementitious mass ratio.
    pub w_cm: f64,
    /// Paste plastic viscosity without air, Pa s.
    pub eta_paste: f64,
    /// Paste plastic viscosity with the entrapped air, Pa s (used by Eq. 4.7).
    pub eta_paste_with_air: f64,
}

/// The rows of Table 4.2, sorted by increasing w/cm.
pub fn table_4_2() -> &'static [PasteRow] {
    static TABLE: OnceLock<Vec<PasteRow>> = OnceLock::new();
    TABLE.get_or_init(|| parse_table(TABLE_4_2_CSV).expect("paste_viscosity.csv is malformed"))
}

fn parse_table(text: &str) -> std::result::Result<Vec<PasteRow>, String> {
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let headers = reader.headers().map_err(|e| e.to_string())?.clone();
    let column = |name: &str| {
        headers.iter().position(|h| h == name).ok_or_else(|| format!("no column {name}"))
    };
    let (grade, w_cm, eta, eta_air) = (
        column("grade_mpa")?,
        column("w_cm")?,
        column("eta_paste_pa_s")?,
        column("eta_paste_plus_air_pa_s")?,
    );
    let mut rows = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| e.to_string())?;
        let number = |i: usize| -> std::result::Result<f64, String> {
            record[i].trim().parse::<f64>().map_err(|e| format!("{}: {e}", &record[i]))
        };
        rows.push(PasteRow {
            grade: number(grade)? * 1e6,
            w_cm: number(w_cm)?,
            eta_paste: number(eta)?,
            eta_paste_with_air: number(eta_air)?,
        });
    }
    rows.sort_by(|a, b| a.w_cm.total_cmp(&b.w_cm));
    if rows.len() < 2 {
        return Err("Table 4.2 needs at least two rows".into());
    }
    Ok(rows)
}

/// The w/cm range `[min, max]` covered by Table 4.2.
pub fn wcm_range() -> (f64, f64) {
    let t = table_4_2();
    (t[0].w_cm, t[t.len() - 1].w_cm)
}

fn interpolate(w_cm: f64, column: impl Fn(&PasteRow) -> f64) -> Result<f64> {
    let (lo, hi) = wcm_range();
    check::finite("w/cm", w_cm)?;
    if !(lo..=hi).contains(&w_cm) {
        return Err(Error::OutOfRange(format!(
            "w/cm = {w_cm} is outside Table 4.2 (paste viscosity known for w/cm in [{lo}, {hi}])"
        )));
    }
    let table = table_4_2();
    let upper = table.iter().position(|r| r.w_cm >= w_cm).unwrap_or(table.len() - 1).max(1);
    let (a, b) = (&table[upper - 1], &table[upper]);
    let s = (w_cm - a.w_cm) / (b.w_cm - a.w_cm);
    Ok(column(a) + s * (column(b) - column(a)))
}

/// Plastic viscosity (Pa s) of the paste including its entrapped air, Table 4.2, for `w_cm`
/// in `[0.35, 0.63]` (piecewise linear between the table points).
pub fn paste_viscosity(w_cm: f64) -> Result<f64> {
    interpolate(w_cm, |r| r.eta_paste_with_air)
}

/// Plastic viscosity (Pa s) of the paste without air (Table 4.2, first viscosity column).
pub fn paste_viscosity_without_air(w_cm: f64) -> Result<f64> {
    interpolate(w_cm, |r| r.eta_paste)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_points_are_reproduced_exactly() {
        for row in table_4_2() {
            assert_eq!(paste_viscosity(row.w_cm).unwrap(), row.eta_paste_with_air);
            assert_eq!(paste_viscosity_without_air(row.w_cm).unwrap(), row.eta_paste);
        }
    }

    #[test]
    fn interpolant_is_monotone_decreasing_and_between_neighbours() {
        let (lo, hi) = wcm_range();
        let mut previous = f64::INFINITY;
        for i in 0..=560 {
            let w = lo + (hi - lo) * i as f64 / 560.0;
            let eta = paste_viscosity(w).unwrap();
            assert!(eta <= previous + 1e-15, "not monotone at w/cm {w}");
            previous = eta;
        }
    }

    #[test]
    fn midpoint_is_the_mean_of_its_neighbours() {
        let t = table_4_2();
        let mid = 0.5 * (t[0].w_cm + t[1].w_cm);
        let expect = 0.5 * (t[0].eta_paste_with_air + t[1].eta_paste_with_air);
        assert!((paste_viscosity(mid).unwrap() - expect).abs() < 1e-12);
    }

    #[test]
    fn outside_the_table_is_out_of_range_and_nan_is_invalid() {
        assert!(
            matches!(paste_viscosity(0.30), Err(Error::OutOfRange(m)) if m.contains("Table 4.2"))
        );
        assert!(matches!(paste_viscosity(0.64), Err(Error::OutOfRange(_))));
        assert!(matches!(paste_viscosity(f64::NAN), Err(Error::InvalidArgument(_))));
    }
}
