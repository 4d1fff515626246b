//! Coarse aggregates >= 8 mm as discrete particles (thesis §7.4.2, Table 7.3).
//!
//! Each size range is represented by one diameter (the mean of its limits) and a count
//! `N_p = round(phi_k V / (pi d_k^3 / 6))` from its volume fraction `phi_k` in the concrete
//! volume `V`. Each aggregate particle gets the "assigned volume" `V_a` = its real mass over
//! the continuum density, `V_a = (pi d_k^3 / 6) rho_agg / rho_mix`, and the mortar (< 8 mm) the
//! density that keeps the mix density by the rule of mixtures,
//! `rho_mix = sum_k phi_k rho_agg + (1 - sum_k phi_k) rho_mortar`.
//!
//! Cross-check against Table 7.3 (`data/aggregate_classes_40c.csv`, V = 12.9 l,
//! rho_mix = 2302): the mortar density 2173 kg/m^3 and all four assigned volumes follow to
//! 0.1 %. The thesis writes V_a as `(phi_k V rho_agg / rho_mix) / N_p`, which is the same thing
//! only with the unrounded N_p — and that is what its numbers use (5097 mm^3 = that expression
//! over 39.4, not 39). Its printed counts slip: 305 for 16-20 mm where 0.072 V / 3054 mm^3 =
//! 304.0, 373 for 12-16 mm where 0.042 V / 1437 = 377.1, 1953 for 8-12 mm where
//! 0.079 V / 524 = 1946.3 (and the sum line writes 3045 for 305). This module uses the
//! formulas; the tests record each row.

use crate::error::check;
use crate::{Error, Result};

/// The classes of Table 7.3, read from the thesis data file at build time.
const CLASSES_CSV: &str =
    include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/data/aggregate_classes_40c.csv"));

/// One size range of coarse aggregate tracked as discrete particles.
#[derive(Debug, Clone, PartialEq)]
pub struct AggregateClass {
    /// Class label as in the thesis data (`g_ge_20`, `g_16_20`, `g_12_16`, `g_8_12`).
    pub name: String,
    /// Representative diameter, m.
    pub diameter: f64,
    /// Particle density, kg/m^3.
    pub density: f64,
    /// Volume fraction of this class in the concrete.
    pub volume_fraction: f64,
}

impl AggregateClass {
    /// Volume of one representative sphere, m^3.
    pub fn sphere_volume(&self) -> f64 {
        std::f64::consts::PI / 6.0 * self.diameter.powi(3)
    }
}

/// The four >= 8 mm classes of the C mixes (Table 7.3). All six C mixes have the same coarse
/// aggregate content (756 kg/m^3) and grading, so the same volume fractions apply to each.
pub fn thesis_classes() -> Vec<AggregateClass> {
    parse_classes(CLASSES_CSV).expect("aggregate_classes_40c.csv is well formed")
}

fn parse_classes(csv_text: &str) -> Result<Vec<AggregateClass>> {
    let mut reader = csv::Reader::from_reader(csv_text.as_bytes());
    let headers = reader.headers().map_err(|e| Error::InvalidArgument(e.to_string()))?.clone();
    let col = |name: &str| {
        headers
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| Error::InvalidArgument(format!("column {name} missing")))
    };
    let (c_name, c_d, c_rho, c_phi) = (
        col("class")?,
        col("representative_diameter_mm")?,
        col("density_kg_m3")?,
        col("volume_fraction")?,
    );
    let mut classes = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| Error::InvalidArgument(e.to_string()))?;
        let name = record[c_name].to_string();
        if name == "mortar" {
            continue;
        }
        let num = |i: usize| -> Result<f64> {
            record[i]
                .parse()
                .map_err(|_| Error::InvalidArgument(format!("bad number {}", &record[i])))
        };
        classes.push(AggregateClass {
            name,
            diameter: num(c_d)? * 1e-3,
            density: num(c_rho)?,
            volume_fraction: num(c_phi)?,
        });
    }
    Ok(classes)
}

/// How many particles of each class a scene holds, and the mortar they leave.
#[derive(Debug, Clone, PartialEq)]
pub struct AggregatePopulation {
    /// Particle count per class, in the order of the classes given.
    pub counts: Vec<usize>,
    /// Assigned volume per particle of each class, m^3 (mass over continuum density).
    pub assigned_volumes: Vec<f64>,
    /// Density of the mortar (< 8 mm) that keeps the mix density, kg/m^3.
    pub mortar_density: f64,
    /// Volume fraction of the mortar.
    pub mortar_fraction: f64,
}

/// The aggregate population of a concrete volume `volume` (m^3) of density `mix_density`.
pub fn population(
    classes: &[AggregateClass],
    volume: f64,
    mix_density: f64,
) -> Result<AggregatePopulation> {
    check::positive("volume", volume)?;
    check::positive("mix_density", mix_density)?;
    let aggregate_fraction: f64 = classes.iter().map(|c| c.volume_fraction).sum();
    if !(0.0..1.0).contains(&aggregate_fraction) {
        return Err(Error::InvalidArgument(format!(
            "aggregate volume fractions sum to {aggregate_fraction}, not within [0, 1)"
        )));
    }
    let aggregate_mass_fraction: f64 = classes.iter().map(|c| c.volume_fraction * c.density).sum();
    let mortar_fraction = 1.0 - aggregate_fraction;
    let mortar_density = (mix_density - aggregate_mass_fraction) / mortar_fraction;
    if mortar_density <= 0.0 {
        return Err(Error::InvalidArgument(format!(
            "mix density {mix_density} kg/m^3 is too low for these aggregates"
        )));
    }
    let counts: Vec<usize> = classes
        .iter()
        .map(|c| (c.volume_fraction * volume / c.sphere_volume()).round() as usize)
        .collect();
    let assigned_volumes =
        classes.iter().map(|c| c.sphere_volume() * c.density / mix_density).collect();
    Ok(AggregatePopulation { counts, assigned_volumes, mortar_density, mortar_fraction })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Table 7.3 rows as the data file gives them: (class, N_p, V_a in mm^3).
    fn table_7_3() -> Vec<(String, f64, f64)> {
        let mut reader = csv::Reader::from_reader(CLASSES_CSV.as_bytes());
        reader
            .records()
            .map(|r| {
                let r = r.unwrap();
                (r[0].to_string(), r[5].parse().unwrap(), r[6].parse().unwrap())
            })
            .collect()
    }

    #[test]
    fn mortar_density_of_40c_matches_table_7_3() {
        let pop = population(&thesis_classes(), 12.9e-3, 2302.0).unwrap();
        assert!((pop.mortar_density - 2173.0).abs() < 0.5, "{}", pop.mortar_density);
    }

    #[test]
    fn counts_and_assigned_volumes_follow_the_section_7_4_2_rule() {
        let classes = thesis_classes();
        assert_eq!(classes.len(), 4);
        let pop = population(&classes, 12.9e-3, 2302.0).unwrap();
        let table = table_7_3();
        for (i, class) in classes.iter().enumerate() {
            let (_, n_thesis, va_thesis) = table.iter().find(|r| r.0 == class.name).unwrap();
            let n = pop.counts[i] as f64;
            let va_mm3 = pop.assigned_volumes[i] * 1e9;
            // The assigned volume is one sphere's mass over the continuum density: the thesis's
            // values agree to its rounding of the sphere volumes (4190, 3055, 1437, 524 mm^3).
            assert!((va_mm3 - va_thesis).abs() / va_thesis < 0.001, "{}: {va_mm3}", class.name);
            // Counts: the thesis's printed N_p deviate by its own arithmetic (see module doc);
            // the largest slip is 12-16 mm: 373 printed, 377 computed.
            assert!((n - n_thesis).abs() / n_thesis < 0.011, "{}: {n} vs {n_thesis}", class.name);
        }
        assert_eq!(pop.counts, vec![39, 304, 377, 1946]);
    }

    #[test]
    fn too_low_density_is_refused() {
        assert!(population(&thesis_classes(), 0.012, 500.0).is_err());
        assert!(population(&thesis_classes(), -1.0, 2300.0).is_err());
    }
}
