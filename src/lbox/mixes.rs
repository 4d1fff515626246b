//! The six C mixes of the thesis with their L-box data (thesis Tables 5.1, 5.3, 5.4, 7.1,
//! 7.4; `data/lbox_c_mixes.csv`), compiled in so that `scc lbox run --mix 60C` needs no
//! data file.
//!
//! The yield stress of a run comes from one of two sources ([`YieldSource`]): the mix's
//! measured slump-flow spread through the spread-regime formula of Roussel & Coussot
//! ([`crate::mix::slump`], Abrams cone 5.50 l), which is what a user with a slump test has, or
//! Table 7.1's 175-190 Pa, which the thesis obtained by an inverse SPH fit.

use crate::mix::slump::{ABRAMS_CONE_VOLUME, yield_stress_from_spread};
use crate::{Error, Result};

/// The C-mix table as shipped with the project.
const C_MIXES_CSV: &str =
    include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/data/lbox_c_mixes.csv"));

/// One C mix: proportions (kg/m^3), rheology, and the measured and simulated L-box results.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CMix {
    /// Name, e.g. `60C`.
    pub name: String,
    /// Cement, kg/m^3.
    pub cement: f64,
    /// GGBS, kg/m^3.
    pub ggbs: f64,
    /// Water, kg/m^3.
    pub water: f64,
    /// Superplasticiser, kg/m^3.
    pub sp: f64,
    /// Water to cementitious mass ratio.
    pub w_cm: f64,
    /// Limestone powder, kg/m^3.
    pub lp: f64,
    /// Coarser limestone fraction (125 um - 2 mm), kg/m^3.
    pub fa_lp_coarse: f64,
    /// River sand, kg/m^3.
    pub fa_sand: f64,
    /// Coarse aggregate, kg/m^3.
    pub ca: f64,
    /// Plastic viscosity eta, Pa s (Table 7.1).
    pub plastic_viscosity: f64,
    /// Yield stress of Table 7.1 (inverse SPH fit), Pa.
    pub yield_stress_table: f64,
    /// Density, kg/m^3.
    pub density: f64,
    /// Slump-flow spread, m (Table 5.3).
    pub slump_spread: f64,
    /// Slump-flow t500, s.
    pub t500: f64,
    /// V-funnel time, s.
    pub tv_funnel: f64,
    /// J-ring spread, m.
    pub jring_spread: f64,
    /// J-ring t500, s.
    pub t500j: f64,
    /// Measured L-box t200, s (Table 5.4).
    pub t200_measured: f64,
    /// Measured L-box t400, s (Table 5.4).
    pub t400_measured: f64,
    /// Measured passing ratio H2/H1 (Table 5.4).
    pub h2_h1_measured: f64,
    /// The thesis's simulated t200, s (Table 7.4).
    pub t200_thesis_sph: f64,
    /// The thesis's simulated t400, s (Table 7.4).
    pub t400_thesis_sph: f64,
}

/// Where the rheology of a named mix comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum YieldSource {
    /// Both from the mix's own slump test (`slump::fit`): the yield stress from the spread
    /// (Roussel & Coussot), the plastic viscosity from t500 by the simulated slump. The
    /// default: it predicts the L-box best of the three (docs/VALIDATION.md).
    Fit,
    /// The yield stress from the slump-flow spread (Roussel & Coussot's spread-regime
    /// formula), the plastic viscosity of Table 7.1 (Eq. 4.7).
    Slump,
    /// Both from Table 7.1 of the thesis (175-190 Pa from an inverse SPH fit; Eq. 4.7).
    Table,
}

impl YieldSource {
    /// Lower-case name as the CLI spells it.
    pub fn name(self) -> &'static str {
        match self {
            YieldSource::Fit => "fit",
            YieldSource::Slump => "slump",
            YieldSource::Table => "table",
        }
    }
}

impl CMix {
    /// The rheology fitted to the mix's slump test (spread, t500, density; `slump::fit`).
    pub fn slump_fit(&self) -> Result<crate::slump::fit::RheologyFit> {
        crate::slump::fit::rheology_from_slump_flow(self.slump_spread, self.t500, self.density)
    }

    /// The plastic viscosity from `source`, Pa s: fitted to t500, or Table 7.1's.
    pub fn plastic_viscosity(&self, source: YieldSource) -> Result<f64> {
        match source {
            YieldSource::Fit => Ok(self.slump_fit()?.plastic_viscosity),
            YieldSource::Slump | YieldSource::Table => Ok(self.plastic_viscosity),
        }
    }

    /// The yield stress from `source`, Pa. The slump estimate uses the Abrams cone (5.50 l)
    /// and the mix's own density.
    pub fn yield_stress(&self, source: YieldSource) -> Result<f64> {
        match source {
            YieldSource::Table => Ok(self.yield_stress_table),
            YieldSource::Fit => Ok(self.slump_fit()?.yield_stress),
            YieldSource::Slump => Ok(yield_stress_from_spread(
                self.slump_spread,
                self.density,
                ABRAMS_CONE_VOLUME,
                0.0,
            )?
            .tau_y),
        }
    }
}

/// Parses a table with the columns of `lbox_c_mixes.csv` (lengths in mm become m).
pub fn parse_c_mixes(csv_text: &str) -> Result<Vec<CMix>> {
    let bad = |e: csv::Error| Error::InvalidArgument(format!("C-mix table: {e}"));
    let mut reader =
        csv::ReaderBuilder::new().trim(csv::Trim::All).from_reader(csv_text.as_bytes());
    let headers = reader.headers().map_err(bad)?.clone();
    let col = |name: &str| {
        headers
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| Error::InvalidArgument(format!("C-mix table: column {name} missing")))
    };
    let names = [
        "cement",
        "ggbs",
        "water",
        "sp",
        "w_cm",
        "lp",
        "fa_lp_coarse",
        "fa_sand",
        "ca",
        "plastic_viscosity_pa_s",
        "yield_stress_pa",
        "density_kg_m3",
        "slump_spread_mm",
        "t500_s",
        "tv_funnel_s",
        "jring_spread_mm",
        "t500j_s",
        "t200_exp_s",
        "t400_exp_s",
        "h2_h1_exp",
        "t200_thesis_sph_s",
        "t400_thesis_sph_s",
    ];
    let name_col = col("mix")?;
    let cols: Vec<usize> = names.iter().map(|n| col(n)).collect::<Result<_>>()?;
    let mut mixes = Vec::new();
    for record in reader.records() {
        let record = record.map_err(bad)?;
        let mut v = [0.0; 22];
        for (k, (&c, n)) in cols.iter().zip(names).enumerate() {
            let field = record.get(c).unwrap_or("");
            v[k] = field.parse().map_err(|_| {
                Error::InvalidArgument(format!("C-mix table: {n} '{field}' is not a number"))
            })?;
        }
        mixes.push(CMix {
            name: record.get(name_col).unwrap_or("").to_string(),
            cement: v[0],
            ggbs: v[1],
            water: v[2],
            sp: v[3],
            w_cm: v[4],
            lp: v[5],
            fa_lp_coarse: v[6],
            fa_sand: v[7],
            ca: v[8],
            plastic_viscosity: v[9],
            yield_stress_table: v[10],
            density: v[11],
            slump_spread: v[12] * 1e-3,
            t500: v[13],
            tv_funnel: v[14],
            jring_spread: v[15] * 1e-3,
            t500j: v[16],
            t200_measured: v[17],
            t400_measured: v[18],
            h2_h1_measured: v[19],
            t200_thesis_sph: v[20],
            t400_thesis_sph: v[21],
        });
    }
    Ok(mixes)
}

/// The six C mixes 30C-80C as compiled in.
pub fn c_mixes() -> Vec<CMix> {
    parse_c_mixes(C_MIXES_CSV).expect("lbox_c_mixes.csv is well formed")
}

/// The C mix called `name` (case-insensitive, e.g. `60C` or `60c`).
pub fn c_mix(name: &str) -> Result<CMix> {
    let mixes = c_mixes();
    mixes.iter().find(|m| m.name.eq_ignore_ascii_case(name.trim())).cloned().ok_or_else(|| {
        let known: Vec<&str> = mixes.iter().map(|m| m.name.as_str()).collect();
        Error::InvalidArgument(format!(
            "unknown mix '{name}'; the C mixes are {}",
            known.join(", ")
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The library's default rheology is mix 60C's fit to its slump test (rounded to 0.1).
    #[test]
    fn the_default_rheology_is_mix_60c_fitted_to_its_slump_test() {
        let fit = c_mix("60C").unwrap().slump_fit().unwrap();
        let d = crate::lbox::config::LboxConfig::default();
        assert!((fit.yield_stress - d.yield_stress).abs() <= 0.05, "{fit:?}");
        assert!((fit.plastic_viscosity - d.plastic_viscosity).abs() <= 0.05, "{fit:?}");
        assert_eq!(d.plastic_viscosity, crate::slump::SlumpConfig::default().plastic_viscosity);
    }

    #[test]
    fn six_c_mixes_are_built_in_with_every_column() {
        let mixes = c_mixes();
        let names: Vec<&str> = mixes.iter().map(|m| m.name.as_str()).collect();
        assert_eq!(names, ["30C", "40C", "50C", "60C", "70C", "80C"]);
        for m in &mixes {
            // Table 5.4: the front reaches 200 mm before 400 mm, and H2/H1 is a ratio.
            assert!(m.t200_measured < m.t400_measured, "{}", m.name);
            assert!(m.t200_thesis_sph < m.t400_thesis_sph, "{}", m.name);
            assert!((0.0..=1.0).contains(&m.h2_h1_measured), "{}", m.name);
            assert!((0.6..0.8).contains(&m.slump_spread), "{}: {}", m.name, m.slump_spread);
        }
    }

    #[test]
    fn slump_yield_stress_is_the_roussel_coussot_magnitude() {
        // The 16-34 Pa for spreads 650-750 mm, against Table 7.1's 175-190 Pa.
        for m in c_mixes() {
            let slump = m.yield_stress(YieldSource::Slump).unwrap();
            let table = m.yield_stress(YieldSource::Table).unwrap();
            assert!((14.0..36.0).contains(&slump), "{}: {slump}", m.name);
            assert!((175.0..=190.0).contains(&table), "{}: {table}", m.name);
        }
    }

    #[test]
    fn mixes_are_found_by_name_and_unknown_names_are_refused() {
        assert_eq!(c_mix("60c").unwrap(), c_mixes()[3]);
        let e = c_mix("99Z").unwrap_err();
        assert!(e.message().contains("99Z") && e.message().contains("30C"), "{e}");
    }
}
