//! RILEM TC-50 FMC work of fracture: the size-dependent specific fracture energy
//! `G_f = (W_0 + m g delta_0) / ((W - a) B)` of a notched beam (thesis Eq. 6.1), and the
//! statistics the Appendix C program prints per notch depth.
//!
//! `W_0 = int P d(delta)` is the area under the recorded load-deflection curve (trapezoidal
//! rule). For large beams RILEM adds the work of the self weight, `m g delta_0`, with
//! `m g` the weight of the beam between the supports plus twice the weight of any loading
//! fixture not attached to the machine and `delta_0` the final deflection; the thesis's
//! 100 mm beams neglect it (§6.3.1), so it is optional.

use serde::Serialize;

use crate::error::check;
use crate::{Error, Result};

/// Specific fracture energy `G_f` (N/m) from a load (N) - deflection (m) curve of a beam of
/// `depth` W, `width` B and `notch` a (m); `self_weight` is `m g` in N (0 to neglect it).
///
/// Errors: fewer than 3 points, lengths that differ, a non-finite value, a deflection that
/// decreases, a non-physical beam, or a non-positive area.
pub fn work_of_fracture(
    deflection: &[f64],
    load: &[f64],
    depth: f64,
    width: f64,
    notch: f64,
    self_weight: f64,
) -> Result<f64> {
    check::positive("beam depth", depth)?;
    check::positive("beam width", width)?;
    check::non_negative("notch depth", notch)?;
    check::non_negative("self weight", self_weight)?;
    if notch >= depth {
        return Err(Error::InvalidArgument(format!(
            "notch depth {notch} m must be smaller than the beam depth {depth} m"
        )));
    }
    if deflection.len() != load.len() {
        return Err(Error::InvalidArgument(format!(
            "deflection has {} points but load has {}",
            deflection.len(),
            load.len()
        )));
    }
    if deflection.len() < 3 {
        return Err(Error::InvalidArgument(format!(
            "a load-deflection curve needs at least 3 points, got {}",
            deflection.len()
        )));
    }
    for (i, (&d, &p)) in deflection.iter().zip(load).enumerate() {
        check::finite(&format!("deflection[{i}]"), d)?;
        check::finite(&format!("load[{i}]"), p)?;
        if i > 0 && d < deflection[i - 1] {
            return Err(Error::InvalidArgument(format!(
                "deflection must not decrease: deflection[{i}] = {d} < deflection[{}] = {}",
                i - 1,
                deflection[i - 1]
            )));
        }
    }
    let area: f64 = deflection
        .windows(2)
        .zip(load.windows(2))
        .map(|(d, p)| 0.5 * (p[0] + p[1]) * (d[1] - d[0]))
        .sum();
    let delta_0 = deflection[deflection.len() - 1] - deflection[0];
    let work = area + self_weight * delta_0;
    if work <= 0.0 {
        return Err(Error::InvalidArgument(format!(
            "the work of fracture must be positive, got {work} J"
        )));
    }
    Ok(work / ((depth - notch) * width))
}

/// Mean, sample standard deviation and coefficient of variation (as Appendix C prints them).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Statistics {
    /// Number of values.
    pub count: usize,
    /// Arithmetic mean.
    pub mean: f64,
    /// Sample standard deviation (n - 1 in the denominator, as MATLAB's `std`).
    pub standard_deviation: f64,
    /// Coefficient of variation SD/mean (a fraction, not %).
    pub cov: f64,
}

/// Statistics of at least two finite values.
///
/// Values near the largest double (1e308) overflow the plain sum and squares; they are then
/// computed over `value / max|value|` and scaled back, so the mean of finite values is always
/// finite. SCC_OUT_OF_RANGE (`Error::OutOfRange`) when the COV = SD/|mean| is undefined (a
/// zero mean: every value 0, or values cancelling) or overflows (a mean tiny against the SD),
/// or when the SD itself exceeds a double (values spread over more than ~1.8e308).
pub fn statistics(values: &[f64]) -> Result<Statistics> {
    if values.len() < 2 {
        return Err(Error::InvalidArgument(format!(
            "statistics need at least 2 values, got {}",
            values.len()
        )));
    }
    for (i, &v) in values.iter().enumerate() {
        check::finite(&format!("value[{i}]"), v)?;
    }
    // Mean and SD of `values / scale`, scaled back by `scale`.
    let moments = |scale: f64| {
        let n = values.len() as f64;
        let mean = values.iter().map(|v| v / scale).sum::<f64>() / n;
        let var = values.iter().map(|v| (v / scale - mean).powi(2)).sum::<f64>() / (n - 1.0);
        (mean * scale, var.sqrt() * scale)
    };
    let (mut mean, mut sd) = moments(1.0);
    if !(mean.is_finite() && sd.is_finite()) {
        (mean, sd) = moments(values.iter().fold(0.0, |m: f64, v| m.max(v.abs())));
    }
    if !sd.is_finite() {
        return Err(Error::OutOfRange(format!(
            "the standard deviation of the values exceeds the largest double (mean {mean:e})"
        )));
    }
    if mean == 0.0 {
        return Err(Error::OutOfRange(format!(
            "the coefficient of variation SD/mean is undefined: the mean of the values is 0 \
             (SD {sd:e})"
        )));
    }
    let cov = sd / mean.abs();
    if !cov.is_finite() {
        return Err(Error::OutOfRange(format!(
            "the coefficient of variation SD/|mean| = {sd:e}/{:e} exceeds the largest double",
            mean.abs()
        )));
    }
    Ok(Statistics { count: values.len(), mean, standard_deviation: sd, cov })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangle_gives_its_area_over_the_ligament() {
        // P rises to 1 kN at 0.1 mm and falls to 0 at 1 mm: W0 = 0.5 J.
        let d = [0.0, 0.1e-3, 1.0e-3];
        let p = [0.0, 1000.0, 0.0];
        let g = work_of_fracture(&d, &p, 0.1, 0.1, 0.01, 0.0).unwrap();
        assert!((g - 0.5 / (0.09 * 0.1)).abs() < 1e-9);
        let with_weight = work_of_fracture(&d, &p, 0.1, 0.1, 0.01, 100.0).unwrap();
        assert!((with_weight - (0.5 + 100.0 * 1e-3) / 0.009).abs() < 1e-9);
    }

    #[test]
    fn appendix_c_example_areas_give_its_statistics() {
        // The Appendix C program's sample areas (kN mm = J) for the shallow notch.
        let areas = [0.80, 0.85, 0.86, 0.82, 0.79];
        let wof: Vec<f64> = areas.iter().map(|a| a / 0.09 / 0.1).collect();
        let s = statistics(&wof).unwrap();
        assert!((s.mean - 0.824 / 0.009).abs() < 1e-9);
        // MATLAB std([0.80 0.85 0.86 0.82 0.79]) = 0.030496
        assert!((s.standard_deviation * 0.009 - 0.030_496).abs() < 1e-6);
    }

    #[test]
    fn bad_curves_are_refused_with_a_reason() {
        let e = work_of_fracture(&[0.0, 1.0], &[1.0, 0.0], 0.1, 0.1, 0.01, 0.0).unwrap_err();
        assert!(e.message().contains("at least 3"));
        let e =
            work_of_fracture(&[0.0, 2.0, 1.0], &[0.0, 1.0, 0.0], 0.1, 0.1, 0.01, 0.0).unwrap_err();
        assert!(e.message().contains("must not decrease"));
        let e =
            work_of_fracture(&[0.0, 1.0, 2.0], &[0.0, 1.0, 0.0], 0.1, 0.1, 0.2, 0.0).unwrap_err();
        assert!(e.message().contains("smaller than the beam depth"));
        assert!(work_of_fracture(&[0.0, 1.0, f64::NAN], &[0.0; 3], 0.1, 0.1, 0.0, 0.0).is_err());
    }
}
