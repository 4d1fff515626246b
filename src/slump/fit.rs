//! The yield stress and plastic viscosity of a mix from its slump-flow test.
//!
//! **Yield stress from the final spread** (Roussel & Coussot 2005, [`crate::mix::slump`]):
//! the stopped layer's lubrication balance `rho g h dh/dr = -tau_y`, exact in the thin-layer
//! regime that every SCC spread above ~520 mm is in. The simulated final spread is not used
//! for it: at the spacings a fit can afford the stopped layer (12-17 mm at 650-750 mm) is one
//! or two particles thick, and the simulated spread stops where the layer can no longer shear
//! (measured: tau_y 5 and 10 Pa both stop at 650-750 mm at 10 mm, where the closed form says
//! 950 and 830 mm; docs/VALIDATION.md, "Slump flow").
//!
//! **Plastic viscosity from t500**, by simulation: t500 is reached while the layer is still
//! 28 mm thick on average, which the engine resolves, and it is what the viscosity controls.
//! Simulating the slump inside a fit costs tens of seconds a run, so the library carries the
//! simulated t500 on a grid of (tau_y, eta) (`data/computed/slump_surface.csv`, written by
//! `scc slump surface`, whose command line and settings head the file), and a fit
//! interpolates it: bilinear in (ln tau_y, ln eta) of ln t500, then a bisection in ln eta at
//! the fitted tau_y. Milliseconds.
//!
//! **Density.** In the slump of a Bingham fluid under gravity the density enters only through
//! tau_y / rho and eta / rho (divide the momentum equation by rho), so the surface computed at
//! its reference density serves any density by scaling both stresses by rho / rho_ref. The
//! wall friction coefficient does not scale so; across the C mixes' 2299-2355 kg/m^3 that
//! leaves the wall law 2 % off its reference.

use crate::error::check;
use crate::slump::geometry::T500_DIAMETER;
use crate::{Error, Result};

/// The committed response surface.
pub const SURFACE_CSV: &str = include_str!("../../data/computed/slump_surface.csv");

/// Simulated spread and t500 on a grid of yield stress and plastic viscosity.
#[derive(Debug, Clone, PartialEq)]
pub struct ResponseSurface {
    /// Density the surface was computed at, kg/m^3.
    pub density: f64,
    /// The settings line of the file (spacing, cone lift, wall law), for reports.
    pub settings: String,
    /// Grid of yield stresses, Pa (increasing).
    pub yield_stress: Vec<f64>,
    /// Grid of plastic viscosities, Pa s (increasing).
    pub viscosity: Vec<f64>,
    /// Final spread, m, `[i_tau][j_eta]`.
    pub spread: Vec<Vec<f64>>,
    /// t500, s, `[i_tau][j_eta]`; NaN where the spread never reached 500 mm.
    pub t500: Vec<Vec<f64>>,
}

/// A fitted rheology and what the surface says it gives.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RheologyFit {
    /// Yield stress, Pa.
    pub yield_stress: f64,
    /// Plastic viscosity, Pa s.
    pub plastic_viscosity: f64,
    /// The final spread the closed form gives for the yield stress (the target), m.
    pub spread: f64,
    /// The t500 the surface gives for them, s.
    pub t500: f64,
}

fn parse_error(line: usize, what: &str) -> Error {
    Error::InvalidArgument(format!("slump surface, line {line}: {what}"))
}

impl ResponseSurface {
    /// The surface the library carries.
    pub fn builtin() -> Result<Self> {
        Self::parse(SURFACE_CSV)
    }

    /// Reads a surface file: `#` lines (one `# density = <kg/m3>`, one `# settings: ...`), a
    /// header, then one row per grid point: `yield_stress_pa,plastic_viscosity_pa_s,spread_m,
    /// t500_s,...` (t500 -1 where not reached); every grid point must be present.
    pub fn parse(text: &str) -> Result<Self> {
        let mut density = None;
        let mut settings = String::new();
        let mut rows: Vec<[f64; 4]> = Vec::new();
        let mut header_seen = false;
        for (n, line) in text.lines().enumerate() {
            let line = line.trim();
            if let Some(comment) = line.strip_prefix('#') {
                let comment = comment.trim();
                if let Some(v) = comment.strip_prefix("density =") {
                    density =
                        Some(v.trim().parse::<f64>().map_err(|_| parse_error(n + 1, "density"))?);
                } else if let Some(v) = comment.strip_prefix("settings:") {
                    settings = v.trim().to_string();
                }
                continue;
            }
            if line.is_empty() {
                continue;
            }
            if !header_seen {
                header_seen = true;
                if !line.starts_with("yield_stress_pa,plastic_viscosity_pa_s,spread_m,t500_s") {
                    return Err(parse_error(n + 1, "unexpected header"));
                }
                continue;
            }
            let fields: Vec<f64> = line
                .split(',')
                .take(4)
                .map(|f| f.trim().parse::<f64>())
                .collect::<std::result::Result<_, _>>()
                .map_err(|_| parse_error(n + 1, "a field is not a number"))?;
            if fields.len() < 4 {
                return Err(parse_error(n + 1, "fewer than 4 fields"));
            }
            rows.push([fields[0], fields[1], fields[2], fields[3]]);
        }
        let density = density.ok_or_else(|| parse_error(0, "no '# density =' line"))?;
        let mut taus: Vec<f64> = rows.iter().map(|r| r[0]).collect();
        let mut etas: Vec<f64> = rows.iter().map(|r| r[1]).collect();
        for v in [&mut taus, &mut etas] {
            v.sort_by(f64::total_cmp);
            v.dedup();
        }
        if taus.len() < 2 || etas.len() < 2 || rows.len() != taus.len() * etas.len() {
            return Err(parse_error(0, "the rows are not a full grid of at least 2 x 2"));
        }
        if taus[0] <= 0.0 || etas[0] <= 0.0 {
            return Err(parse_error(0, "grid values must be positive (the grid is logarithmic)"));
        }
        let mut spread = vec![vec![f64::NAN; etas.len()]; taus.len()];
        let mut t500 = spread.clone();
        for r in &rows {
            let i = taus.iter().position(|&t| t == r[0]).expect("listed");
            let j = etas.iter().position(|&e| e == r[1]).expect("listed");
            spread[i][j] = r[2];
            t500[i][j] = if r[3] > 0.0 { r[3] } else { f64::NAN };
        }
        Ok(ResponseSurface { density, settings, yield_stress: taus, viscosity: etas, spread, t500 })
    }

    /// Cell and weight of `x` on a logarithmic axis (clamped to the grid).
    fn locate(axis: &[f64], x: f64) -> (usize, f64) {
        let lx = x.ln();
        let k = axis.windows(2).position(|w| lx <= w[1].ln()).unwrap_or(axis.len() - 2);
        let (a, b) = (axis[k].ln(), axis[k + 1].ln());
        (k, ((lx - a) / (b - a)).clamp(0.0, 1.0))
    }

    /// Interpolated (spread m, t500 s) at the surface's own density; t500 NaN where a corner
    /// of the cell never reached 500 mm.
    pub fn evaluate(&self, yield_stress: f64, viscosity: f64) -> (f64, f64) {
        let (i, u) = Self::locate(&self.yield_stress, yield_stress);
        let (j, v) = Self::locate(&self.viscosity, viscosity);
        let blend = |f: &dyn Fn(usize, usize) -> f64| {
            (1.0 - u) * ((1.0 - v) * f(i, j) + v * f(i, j + 1))
                + u * ((1.0 - v) * f(i + 1, j) + v * f(i + 1, j + 1))
        };
        let spread = blend(&|a, b| self.spread[a][b]);
        let t500 = blend(&|a, b| self.t500[a][b].ln()).exp();
        (spread, t500)
    }

    /// The simulated t500 at (tau_y, eta), s, at the surface's density; NaN where a corner of
    /// the cell never reached 500 mm.
    pub fn t500_at(&self, yield_stress: f64, viscosity: f64) -> f64 {
        self.evaluate(yield_stress, viscosity).1
    }

    /// The (tau_y, eta) of a slump test: final `spread` (m), `t500` (s), `density` (kg/m^3).
    pub fn fit(&self, spread: f64, t500: f64, density: f64) -> Result<RheologyFit> {
        check::positive("spread", spread)?;
        check::positive("t500", t500)?;
        check::positive("density", density)?;
        if spread <= T500_DIAMETER {
            return Err(Error::OutOfRange(format!(
                "spread {:.0} mm: a slump that stops short of 500 mm has no t500 to fit the \
                 viscosity to",
                spread * 1e3
            )));
        }
        let estimate = crate::mix::slump::yield_stress_from_spread(spread, density, 0.0, 0.0)?;
        let scale = density / self.density;
        let tau = estimate.tau_y / scale;
        let (tau_lo, tau_hi) = (self.yield_stress[0], *self.yield_stress.last().expect("2+"));
        if !(tau_lo..=tau_hi).contains(&tau) {
            return Err(Error::OutOfRange(format!(
                "spread {:.0} mm gives tau_y {:.1} Pa (Roussel & Coussot), outside the slump \
                 surface's {:.0}-{:.0} Pa",
                spread * 1e3,
                estimate.tau_y,
                tau_lo * scale,
                tau_hi * scale
            )));
        }
        let (eta_lo, eta_hi) = (self.viscosity[0], *self.viscosity.last().expect("2+"));
        let (t_lo, t_hi) = (self.t500_at(tau, eta_lo), self.t500_at(tau, eta_hi));
        if !(t_lo <= t500 && t500 <= t_hi) {
            return Err(Error::OutOfRange(format!(
                "t500 {t500:.2} s: at tau_y {:.1} Pa the slump surface reaches t500 {:.2}-{:.2} s \
                 (eta {:.0}-{:.0} Pa s at density {density:.0})",
                estimate.tau_y,
                t_lo,
                t_hi,
                eta_lo * scale,
                eta_hi * scale
            )));
        }
        // t500 rises with eta: bisection in ln eta on the interpolant.
        let (mut a, mut b) = (eta_lo.ln(), eta_hi.ln());
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if self.t500_at(tau, m.exp()) < t500 {
                a = m;
            } else {
                b = m;
            }
            if b - a < 1e-12 {
                break;
            }
        }
        let eta = (0.5 * (a + b)).exp();
        Ok(RheologyFit {
            yield_stress: estimate.tau_y,
            plastic_viscosity: eta * scale,
            spread,
            t500: self.t500_at(tau, eta),
        })
    }
}

/// Fits (tau_y, eta) to a slump test with the library's surface: spread (m), t500 (s) and
/// density (kg/m^3).
pub fn rheology_from_slump_flow(spread: f64, t500: f64, density: f64) -> Result<RheologyFit> {
    ResponseSurface::builtin()?.fit(spread, t500, density)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A synthetic surface of known closed form, t500 = 0.05 eta^0.8 tau^0.3, exact on its
    /// grid: the fit must invert it between nodes.
    fn synthetic() -> ResponseSurface {
        let taus = [5.0, 10.0, 20.0, 40.0, 80.0];
        let etas = [10.0, 20.0, 40.0, 80.0];
        let mut text = String::from("# density = 2300\n# settings: synthetic\n");
        text.push_str("yield_stress_pa,plastic_viscosity_pa_s,spread_m,t500_s\n");
        for &t in &taus {
            for &e in &etas {
                let t5 = 0.05 * f64::powf(e, 0.8) * f64::powf(t, 0.3);
                text.push_str(&format!("{t},{e},0.6,{t5}\n"));
            }
        }
        ResponseSurface::parse(&text).unwrap()
    }

    #[test]
    fn the_fit_takes_tau_from_the_spread_and_inverts_t500_for_eta() {
        let surface = synthetic();
        let fit = surface.fit(0.655, 1.1, 2300.0).unwrap();
        let rc = crate::mix::slump::yield_stress_from_spread(0.655, 2300.0, 0.0, 0.0).unwrap();
        assert_eq!(fit.yield_stress, rc.tau_y);
        // The interpolant's root: t500 reproduced, and the closed form's power law recovered
        // to the accuracy of bilinear interpolation in logs (exact for a power law).
        assert!((fit.t500 / 1.1 - 1.0).abs() < 1e-9, "{fit:?}");
        let exact = (1.1 / (0.05 * rc.tau_y.powf(0.3))).powf(1.0 / 0.8);
        assert!((fit.plastic_viscosity / exact - 1.0).abs() < 1e-9, "{fit:?} vs {exact}");
        // A denser mix needs proportionally larger stresses for the same test.
        let heavy = surface.fit(0.655, 1.1, 2300.0 * 1.02).unwrap();
        let rc_heavy =
            crate::mix::slump::yield_stress_from_spread(0.655, 2346.0, 0.0, 0.0).unwrap();
        assert!((heavy.yield_stress / rc_heavy.tau_y - 1.0).abs() < 1e-12);
        assert!((heavy.plastic_viscosity / fit.plastic_viscosity - 1.02).abs() < 1e-9);
    }

    #[test]
    fn tests_the_surface_cannot_reach_are_refused_with_the_reason() {
        let surface = synthetic();
        for (spread, t500, density, word) in [
            (0.45, 1.0, 2300.0, "500 mm"),
            (1.5, 1.0, 2300.0, "outside the slump surface"),
            (0.655, 1e3, 2300.0, "reaches t500"),
            (0.655, 1e-3, 2300.0, "reaches t500"),
            (f64::NAN, 1.0, 2300.0, "spread"),
            (0.6, 0.0, 2300.0, "t500"),
            (0.6, 1.0, -1.0, "density"),
        ] {
            let e = surface.fit(spread, t500, density).unwrap_err();
            assert!(e.message().contains(word), "{spread} {t500}: {}", e.message());
        }
    }

    #[test]
    fn the_builtin_surface_parses_and_t500_rises_with_the_viscosity() {
        let s = ResponseSurface::builtin().unwrap();
        for i in 0..s.yield_stress.len() {
            for j in 1..s.viscosity.len() {
                let (a, b) = (s.t500[i][j - 1], s.t500[i][j]);
                assert!(
                    a.is_nan() || b.is_nan() || b > a,
                    "tau {}: {a} then {b}",
                    s.yield_stress[i]
                );
            }
        }
    }
}
