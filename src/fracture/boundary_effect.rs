//! Size-independent fracture energy G_F and transition ligament length a_l by the boundary
//! effect model (thesis Eqs. 6.6-6.7, Appendix C; Hu and Wittmann 2000, Abdalla and
//! Karihaloo 2003, Hu and Duan 2004).
//!
//! The local fracture energy is G_F along the ligament and falls linearly to zero over the
//! last a_l before the back face (Eq. 6.6). Averaging over a ligament `z = W - a` (Eq. 6.4):
//! `G_f = G_F (1 - a_l/(2z))` when `z > a_l`, and `G_f = G_F z/(2 a_l)` when `z <= a_l`
//! (Eq. 6.7; both lines agree at `z = a_l`).
//!
//! Two notch depths (the simplified method): if the first line for both notches gives an
//! a_l shorter than the deep ligament it is the answer (the Appendix C `x`,
//! `a_l = 2 z1 z2 (G2 - G1)/(G2 z2 - G1 z1)`); otherwise the deep notch takes the second line,
//! as §6.4 explains, and `G2 a_l^2 - 2 G2 z1 a_l + G1 z1 z2 = 0` gives
//! `a_l = z1 - sqrt(z1^2 - z1 z2 G1/G2)`, the root with `z2 <= a_l < z1` (Appendix C's `x2`).
//!
//! More than two depths (Hu and Duan): least squares of Eq. 6.7 with the branch chosen per
//! point for each trial a_l. For fixed a_l the model is linear in G_F, so G_F is eliminated
//! exactly and a_l found by a 1-D scan refined by golden sections.

use serde::Serialize;

use crate::error::check;
use crate::{Error, Result};

/// Which line of Eq. 6.7 a notch depth falls on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum SoftBranch {
    /// Ligament longer than a_l: `G_f = G_F (1 - a_l/(2(W-a)))`.
    LongLigament,
    /// Ligament not longer than a_l: `G_f = G_F (W-a)/(2 a_l)`.
    ShortLigament,
}

/// G_F, a_l and the branch used for each notch depth.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SbeResult {
    /// Size-independent specific fracture energy G_F, N/m.
    pub g_f_size_independent: f64,
    /// Transition ligament length a_l, m.
    pub transition_length: f64,
    /// The line of Eq. 6.7 of each notch depth, in input order.
    pub branches: Vec<SoftBranch>,
    /// Root-mean-square misfit of Eq. 6.7 to the G_f values, N/m (0 for two depths).
    pub rms_residual: f64,
}

/// Ratio G_f/G_F of Eq. 6.7 for ligament `z` and transition length `a_l` (m).
pub fn size_effect_ratio(z: f64, a_l: f64) -> (f64, SoftBranch) {
    if z > a_l {
        (1.0 - a_l / (2.0 * z), SoftBranch::LongLigament)
    } else {
        (z / (2.0 * a_l), SoftBranch::ShortLigament)
    }
}

fn check_point(name: &str, g_f: f64, alpha: f64) -> Result<()> {
    check::positive(&format!("G_f of the {name} notch"), g_f)?;
    check::finite(&format!("a/W of the {name} notch"), alpha)?;
    if !(alpha > 0.0 && alpha < 1.0) {
        return Err(Error::InvalidArgument(format!(
            "a/W of the {name} notch must lie in (0, 1), got {alpha}"
        )));
    }
    Ok(())
}

/// The simplified boundary effect method from the mean G_f (N/m) of a shallow and a deep
/// notch (relative depths a/W) on beams of `depth` W (m).
pub fn simplified_boundary_effect(
    g_f_shallow: f64,
    alpha_shallow: f64,
    g_f_deep: f64,
    alpha_deep: f64,
    depth: f64,
) -> Result<SbeResult> {
    check_point("shallow", g_f_shallow, alpha_shallow)?;
    check_point("deep", g_f_deep, alpha_deep)?;
    check::positive("beam depth", depth)?;
    if alpha_deep <= alpha_shallow {
        return Err(Error::InvalidArgument(format!(
            "the deep notch (a/W = {alpha_deep}) must be deeper than the shallow one ({alpha_shallow})"
        )));
    }
    if g_f_deep > g_f_shallow {
        return Err(Error::OutOfRange(format!(
            "G_f rises with notch depth ({g_f_shallow} -> {g_f_deep} N/m): no boundary-effect solution"
        )));
    }
    let (g1, g2) = (g_f_shallow, g_f_deep);
    let z1 = depth * (1.0 - alpha_shallow);
    let z2 = depth * (1.0 - alpha_deep);
    let both_long = 2.0 * z1 * z2 * (g2 - g1) / (g2 * z2 - g1 * z1);
    let (a_l, deep_branch) = if both_long < z2 {
        (both_long, SoftBranch::LongLigament)
    } else {
        let disc = z1 * z1 - z1 * z2 * g1 / g2;
        let root = z1 - disc.max(0.0).sqrt();
        if disc < 0.0 || root < z2 * (1.0 - 1e-12) || root >= z1 {
            return Err(Error::OutOfRange(format!(
                "no consistent transition length for G_f = {g1} and {g2} N/m on these notches"
            )));
        }
        (root, SoftBranch::ShortLigament)
    };
    let g_f_size_independent = g1 / (1.0 - a_l / (2.0 * z1));
    Ok(SbeResult {
        g_f_size_independent,
        transition_length: a_l,
        branches: vec![SoftBranch::LongLigament, deep_branch],
        rms_residual: 0.0,
    })
}

/// Hu-Duan least squares of Eq. 6.7 over several (a/W, G_f) pairs on beams of `depth` W.
pub fn sbe_least_squares(alphas: &[f64], g_fs: &[f64], depth: f64) -> Result<SbeResult> {
    check::positive("beam depth", depth)?;
    if alphas.len() != g_fs.len() {
        return Err(Error::InvalidArgument(format!(
            "{} notch ratios but {} G_f values",
            alphas.len(),
            g_fs.len()
        )));
    }
    if alphas.len() < 2 {
        return Err(Error::InvalidArgument("need G_f of at least 2 notch depths".into()));
    }
    for (i, (&a, &g)) in alphas.iter().zip(g_fs).enumerate() {
        check_point(&format!("#{i}"), g, a)?;
    }
    let ligaments: Vec<f64> = alphas.iter().map(|a| depth * (1.0 - a)).collect();
    // Eq. 6.7 is linear in G: fit G_f / max G_f and scale G_F and the misfit back, so that
    // G_f near the largest double (whose squares overflow) give the same a_l as any other.
    let g_max = g_fs.iter().fold(0.0, |m: f64, &g| m.max(g));
    let g_fs: Vec<f64> = g_fs.iter().map(|g| g / g_max).collect();
    let g_fs = g_fs.as_slice();
    // For fixed a_l: G_F = sum(G h)/sum(h^2), misfit = sum(G^2) - (sum G h)^2/sum h^2.
    let fit = |a_l: f64| {
        let (mut gh, mut hh) = (0.0, 0.0);
        for (&z, &g) in ligaments.iter().zip(g_fs) {
            let h = size_effect_ratio(z, a_l).0;
            gh += g * h;
            hh += h * h;
        }
        let g_f = gh / hh;
        let sse: f64 = ligaments
            .iter()
            .zip(g_fs)
            .map(|(&z, &g)| (g - g_f * size_effect_ratio(z, a_l).0).powi(2))
            .sum();
        (g_f, sse)
    };
    let a_max = 4.0 * depth;
    let n_scan = 4000;
    let mut best = (0.0, f64::INFINITY);
    for k in 0..=n_scan {
        let a_l = a_max * k as f64 / n_scan as f64;
        let sse = fit(a_l).1;
        if sse < best.1 {
            best = (a_l, sse);
        }
    }
    let step = a_max / n_scan as f64;
    let (mut lo, mut hi) = ((best.0 - step).max(0.0), (best.0 + step).min(a_max));
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..200 {
        let x1 = hi - ratio * (hi - lo);
        let x2 = lo + ratio * (hi - lo);
        if fit(x1).1 <= fit(x2).1 {
            hi = x2
        } else {
            lo = x1
        }
        if hi - lo < 1e-15 * depth {
            break;
        }
    }
    let a_l = 0.5 * (lo + hi);
    let (g_f, sse) = fit(a_l);
    Ok(SbeResult {
        g_f_size_independent: g_f * g_max,
        transition_length: a_l,
        branches: ligaments.iter().map(|&z| size_effect_ratio(z, a_l).1).collect(),
        rms_residual: (sse / alphas.len() as f64).sqrt() * g_max,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn synthetic_g_f_from_eq_6_7_is_inverted_on_both_branches() {
        let depth = 0.1;
        for (g_big, a_l) in [(100.0, 0.02), (120.0, 0.05)] {
            let g1 = g_big * size_effect_ratio(0.09, a_l).0;
            let g2 = g_big * size_effect_ratio(0.04, a_l).0;
            let r = simplified_boundary_effect(g1, 0.1, g2, 0.6, depth).unwrap();
            assert!((r.g_f_size_independent / g_big - 1.0).abs() < 1e-10);
            assert!((r.transition_length / a_l - 1.0).abs() < 1e-10);
            let ls = sbe_least_squares(&[0.1, 0.6], &[g1, g2], depth).unwrap();
            assert!((ls.g_f_size_independent / g_big - 1.0).abs() < 1e-8);
            assert!((ls.transition_length / a_l - 1.0).abs() < 1e-8);
            assert_eq!(ls.branches, r.branches);
        }
    }

    #[test]
    fn rising_g_f_has_no_solution() {
        let e = simplified_boundary_effect(50.0, 0.1, 60.0, 0.6, 0.1).unwrap_err();
        assert!(matches!(e, Error::OutOfRange(_)));
        assert!(simplified_boundary_effect(50.0, 0.6, 40.0, 0.1, 0.1).is_err());
    }
}
