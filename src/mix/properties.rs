//! Volumes, volume fractions and plastic viscosity of a given mix (thesis §4.3-4.4, Eq. 4.3,
//! Eq. 4.7, Fig. 4.2; §5.2 and Table 5.2 for the paste and solid fractions).
//!
//! The definitions, worked out from §4.4.1 step 6 and checked on Tables 4.3-4.4 and 5.2:
//! - the *binder paste* is cement + ggbs + water + superplasticizer + entrapped air: the SP is
//!   part of the liquid matrix (its volume is in every denominator of step 6) and so is the air
//!   (the `+ 0.02` of step 6);
//! - Eq. 4.3 at each level of Fig. 4.2 takes the previous suspension as the matrix:
//!   `phi_filler = V_lp / (V_binder_paste + V_lp)`,
//!   `phi_fine = V_fa / (V_binder_paste + V_lp + V_fa)`,
//!   `phi_coarse = V_ca / V_total`;
//! - the fine aggregate is river sand plus the coarser limestone fraction (125 um - 2 mm, its
//!   own density 2400), which replaced an equal *volume* of sand (§5.2); with that the six C
//!   mixes of Table 5.1 yield 1.000 m^3;
//! - the *paste* of Table 5.2 ("paste vol. fraction" 0.42-0.44) and of the p/s ratio is the
//!   binder paste plus the limestone powder, everything finer than 125 um with the liquids and
//!   air; the *solids* are the fine and coarse aggregates (Appendix A: `PSRATIO = (VPS + VLP) /
//!   (VS + VG)`);
//! - w/p is by volume, water over powder (cement + ggbs + limestone powder), as EFNARC Table 4.1
//!   and Fig. 5.7 define it; w/cm is by mass.

use serde::Serialize;

use super::materials::{Densities, Mix};
use super::viscosity::mix_viscosity;
use crate::error::check;
use crate::{Error, Result};

/// Entrapped air the thesis assumes, m^3 per m^3 (§4.3: "around 2 %"; the `+ 0.02` of §4.4.1).
pub const DEFAULT_AIR_VOLUME: f64 = 0.02;

/// Volumes (m^3) occupied by the ingredients of a mix.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Volumes {
    /// Cement + ggbs + water + SP + air.
    pub binder_paste: f64,
    pub water: f64,
    /// Cement + ggbs + limestone powder.
    pub powder: f64,
    pub filler: f64,
    /// Sand + coarser limestone fraction.
    pub fine: f64,
    pub coarse: f64,
}

/// Adds the solid phases to a binder-only `mix` so that each takes the volume fraction
/// `phi[i]` of its suspension in the hierarchy of Fig. 4.2 (Eq. 4.3 inverted:
/// `v_i = phi_i v_matrix / (1 - phi_i)`, the matrix being the paste plus the phases before it).
/// Returns the absolute volumes (binder paste, filler, fine, coarse), m^3.
pub fn add_solids(mix: &mut Mix, rho: &Densities, air: f64, phi: [f64; 3]) -> [f64; 4] {
    let paste = Volumes::of(mix, rho, air).binder_paste;
    let filler = phi[0] * paste / (1.0 - phi[0]);
    let fine = phi[1] * (paste + filler) / (1.0 - phi[1]);
    let coarse = phi[2] * (paste + filler + fine) / (1.0 - phi[2]);
    mix.limestone_powder = filler * rho.limestone_powder;
    mix.sand = fine * rho.sand;
    mix.coarse_aggregate = coarse * rho.coarse_aggregate;
    [paste, filler, fine, coarse]
}

impl Volumes {
    /// Volumes of `mix` with `air` m^3 of entrapped air.
    pub fn of(mix: &Mix, rho: &Densities, air: f64) -> Volumes {
        let cementitious = mix.cement / rho.cement + mix.ggbs / rho.ggbs;
        let water = mix.water / rho.water;
        let filler = mix.limestone_powder / rho.limestone_powder;
        Volumes {
            binder_paste: cementitious + water + mix.superplasticizer / rho.superplasticizer + air,
            water,
            powder: cementitious + filler,
            filler,
            fine: mix.fine_limestone / rho.fine_limestone + mix.sand / rho.sand,
            coarse: mix.coarse_aggregate / rho.coarse_aggregate,
        }
    }

    /// Total volume yielded, air included (step 7 of §4.4).
    pub fn total(&self) -> f64 {
        self.binder_paste + self.filler + self.fine + self.coarse
    }

    /// The Eq. 4.3 fractions of filler, fine and coarse aggregate in the Fig. 4.2 hierarchy.
    pub fn fractions(&self) -> [f64; 3] {
        let with_filler = self.binder_paste + self.filler;
        let with_fine = with_filler + self.fine;
        [self.filler / with_filler, self.fine / with_fine, self.coarse / (with_fine + self.coarse)]
    }
}

/// What a mix yields and how viscous it is.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MixProperties {
    /// m^3 yielded by the masses, entrapped air included.
    pub volume: f64,
    pub phi_filler: f64,
    pub phi_fine: f64,
    pub phi_coarse: f64,
    /// Pa s, Eq. 4.7.
    pub plastic_viscosity: f64,
    /// Binder paste + air + limestone powder, m^3 (the "paste" of Table 5.2).
    pub paste_volume: f64,
    /// Fine + coarse aggregate, m^3.
    pub solids_volume: f64,
    /// Paste to solids by volume.
    pub paste_to_solids: f64,
    /// Water to powder by volume.
    pub water_to_powder: f64,
    /// Water to cementitious by mass.
    pub w_cm: f64,
    /// kg/m^3: total mass over the volume yielded.
    pub density: f64,
}

/// Properties of `mix` with paste viscosity `eta_paste` (Pa s, paste + air as in Table 4.2) and
/// `air_volume` m^3 of entrapped air.
pub fn mix_properties(
    mix: &Mix,
    densities: &Densities,
    eta_paste: f64,
    air_volume: f64,
) -> Result<MixProperties> {
    mix.validate()?;
    densities.validate()?;
    check::positive("paste viscosity", eta_paste)?;
    check::non_negative("air volume", air_volume)?;
    check::in_range("air volume", air_volume, 0.0, 0.5)?;
    // Densities valid one by one (5e-324 kg/m^3) can still give an ingredient more volume than
    // a double holds; name it rather than let inf and NaN through the Eq. 4.3 fractions.
    for ((name, mass), (_, rho)) in mix.named().into_iter().zip(densities.named()) {
        if !(mass / rho).is_finite() {
            return Err(Error::OutOfRange(format!(
                "the volume of {name}, {mass} kg / {rho:e} kg/m^3, exceeds the largest double: \
                 its density is too small"
            )));
        }
    }
    let v = Volumes::of(mix, densities, air_volume);
    let [phi_filler, phi_fine, phi_coarse] = v.fractions();
    let plastic_viscosity = mix_viscosity(eta_paste, [phi_filler, phi_fine, phi_coarse])?;
    let paste_volume = v.binder_paste + v.filler;
    let solids_volume = v.fine + v.coarse;
    let volume = v.total();
    Ok(MixProperties {
        volume,
        phi_filler,
        phi_fine,
        phi_coarse,
        plastic_viscosity,
        paste_volume,
        solids_volume,
        paste_to_solids: if solids_volume > 0.0 {
            paste_volume / solids_volume
        } else {
            f64::INFINITY
        },
        water_to_powder: v.water / v.powder,
        w_cm: mix.water / mix.cementitious(),
        density: mix.mass() / volume,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Error;

    fn example_mix() -> Mix {
        // A plausible SCC mix to exercise the arithmetic; the comparisons with the thesis
        // live in tests/mix_validation.rs, read from the shared CSVs.
        Mix {
            cement: 330.0,
            ggbs: 110.0,
            water: 180.0,
            superplasticizer: 3.0,
            limestone_powder: 100.0,
            fine_limestone: 0.0,
            sand: 750.0,
            coarse_aggregate: 880.0,
        }
    }

    #[test]
    fn volumes_add_up_and_fractions_follow_the_hierarchy() {
        let rho = Densities::default();
        let p = mix_properties(&example_mix(), &rho, 0.34, 0.02).unwrap();
        assert!((p.paste_volume + p.solids_volume - p.volume).abs() < 1e-12);
        // Coarse fraction is over the whole volume; each lower level has a smaller matrix.
        assert!((p.phi_coarse - 880.0 / 2800.0 / p.volume).abs() < 1e-12);
        assert!((p.density * p.volume - example_mix().mass()).abs() < 1e-9);
    }

    #[test]
    fn replacing_sand_by_an_equal_volume_of_fine_limestone_changes_nothing_but_density() {
        let rho = Densities::default();
        let base = example_mix();
        let mut replaced = base;
        replaced.sand -= 265.0;
        replaced.fine_limestone = 265.0 / rho.sand * rho.fine_limestone;
        let a = mix_properties(&base, &rho, 0.34, 0.02).unwrap();
        let b = mix_properties(&replaced, &rho, 0.34, 0.02).unwrap();
        assert!((a.plastic_viscosity - b.plastic_viscosity).abs() < 1e-12);
        assert!((a.volume - b.volume).abs() < 1e-12);
        assert!(b.density < a.density);
    }

    #[test]
    fn negative_mass_nan_and_no_binder_are_invalid() {
        let rho = Densities::default();
        let mut m = example_mix();
        m.sand = -1.0;
        assert!(
            matches!(mix_properties(&m, &rho, 0.34, 0.02), Err(Error::InvalidArgument(s)) if s.contains("sand"))
        );
        m.sand = f64::NAN;
        assert!(matches!(mix_properties(&m, &rho, 0.34, 0.02), Err(Error::InvalidArgument(_))));
        let none = Mix { water: 100.0, ..Mix::default() };
        assert!(matches!(mix_properties(&none, &rho, 0.34, 0.02), Err(Error::InvalidArgument(_))));
        assert!(matches!(
            mix_properties(&example_mix(), &rho, 0.34, 0.7),
            Err(Error::OutOfRange(_))
        ));
    }
}
