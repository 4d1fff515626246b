//! C entry points of the mix-design module (c-api.md, "Mix design").

use super::{SccStatus, checked, finite_fields, guard, input, output, write_checked};
use crate::Error;
use crate::mix::{self, chart, design, slump};

/// Ingredient masses, kg per m^3 of concrete.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SccMix {
    pub cement: f64,
    pub ggbs: f64,
    pub water: f64,
    pub superplasticizer: f64,
    /// Limestone powder filler < 125 um.
    pub limestone_powder: f64,
    /// Coarser limestone fraction 125 um - 2 mm, counted as fine aggregate.
    pub fine_limestone: f64,
    /// Natural river sand < 2 mm.
    pub sand: f64,
    pub coarse_aggregate: f64,
}

/// Ingredient densities, kg/m^3; `scc_densities_default` gives
/// 2950 2400 1000 1070 2400 2400 2650 2800 (thesis §4.4.1, §5.2).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SccDensities {
    pub cement: f64,
    pub ggbs: f64,
    pub water: f64,
    pub superplasticizer: f64,
    pub limestone_powder: f64,
    pub fine_limestone: f64,
    pub sand: f64,
    pub coarse_aggregate: f64,
}

/// What a mix yields (thesis Eq. 4.3, Eq. 4.7, Fig. 4.2, Table 5.2).
///
/// Paste = cement + ggbs + water + SP + air + limestone powder (the paste of Table 5.2);
/// solids = fine aggregate (sand + coarser limestone) + coarse aggregate. Fractions (Eq. 4.3,
/// each over its own matrix): phi_filler = V_lp / (V_binder+SP+water+air + V_lp),
/// phi_fine = V_fine / (that + V_fine), phi_coarse = V_coarse / volume.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SccMixProperties {
    /// m^3 yielded by the masses, entrapped air included.
    pub volume: f64,
    pub phi_filler: f64,
    pub phi_fine: f64,
    pub phi_coarse: f64,
    /// Pa s, Eq. 4.7.
    pub plastic_viscosity: f64,
    /// m^3 (see above).
    pub paste_volume: f64,
    /// m^3.
    pub solids_volume: f64,
    /// Paste to solids by volume.
    pub paste_to_solids: f64,
    /// Water to powder (cement + ggbs + limestone powder) by volume.
    pub water_to_powder: f64,
    /// Water to cementitious (cement + ggbs) by mass.
    pub w_cm: f64,
    /// kg/m^3: total mass over volume.
    pub density: f64,
}

/// Which form of Eq. 4.1 turns a target strength into w/cm (field `strength_law`).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SccStrengthLaw {
    /// Eq. 4.1 as fitted.
    SCC_STRENGTH_ABRAMS = 0,
    /// Eq. 4.1 with w/cm lowered 14 % at 30 MPa and 8 % at 40 MPa, linear between, zero from
    /// 53.3 MPa (thesis §4.2).
    SCC_STRENGTH_LOW_CORRECTED = 1,
}

/// How step 6 of §4.4 chooses the solid phases (field `solids`).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SccSolids {
    /// Volume fractions phi_i = phi_m,i - t_i x with t1 t2 t3 = 1 (§4.4.1).
    SCC_SOLIDS_SPLIT = 0,
    /// Starting masses cementitious, limestone_powder, fine, coarse (§4.5.1); water = w/cm cm.
    SCC_SOLIDS_AMOUNTS = 1,
    /// Masses read off the best-fit lines of the grade's design chart (§4.5.1).
    SCC_SOLIDS_CHART = 2,
    /// Even split; if it fails, the split nearest to even that passes ±5 % and EFNARC.
    SCC_SOLIDS_AUTO = 3,
}

/// EFNARC (2005) limits of thesis Table 4.1, as bits of `SccMixDesign.efnarc_violations`.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SccEfnarcFlag {
    /// Powder (cement + ggbs + limestone powder) outside 380-600 kg/m^3.
    SCC_EFNARC_POWDER = 1,
    /// Water outside 150-210 kg/m^3.
    SCC_EFNARC_WATER = 2,
    /// Coarse aggregate outside 750-1000 kg/m^3.
    SCC_EFNARC_COARSE_MASS = 4,
    /// Coarse aggregate outside 270-360 l/m^3.
    SCC_EFNARC_COARSE_VOLUME = 8,
    /// Water/powder by volume outside 0.85-1.10.
    SCC_EFNARC_WATER_TO_POWDER = 16,
    /// Fine aggregate outside 48-55 % of the aggregate volume (advisory: "typically").
    SCC_EFNARC_FINE_SHARE = 32,
}

/// A design request (thesis §4.4 steps 1-5). Fill with `scc_mix_design_request_default`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SccMixDesignRequest {
    /// Target 28-day cube strength, Pa.
    pub target_strength: f64,
    /// Target mix plastic viscosity, Pa s.
    pub target_viscosity: f64,
    /// Water before scaling, kg/m^3 (split and auto modes).
    pub water: f64,
    /// SP mass / cementitious mass (0.0065).
    pub sp_fraction: f64,
    /// ggbs share of the cementitious mass (0.25).
    pub ggbs_fraction: f64,
    /// Entrapped air, m^3 per m^3 (0.02).
    pub air_volume: f64,
    /// 0: Table 4.2 w/cm at its six grades, else Eq. 4.1 rounded to 0.01.
    pub w_cm: f64,
    /// Paste (+ air) viscosity, Pa s; 0: Table 4.2 at w/cm.
    pub paste_viscosity: f64,
    /// Split factors for SCC_SOLIDS_SPLIT, t1 t2 t3 = 1.
    pub t1: f64,
    pub t2: f64,
    pub t3: f64,
    /// Starting masses for SCC_SOLIDS_AMOUNTS, kg/m^3.
    pub cementitious: f64,
    pub limestone_powder: f64,
    pub fine: f64,
    pub coarse: f64,
    /// An `SccStrengthLaw` value.
    pub strength_law: u32,
    /// An `SccSolids` value.
    pub solids: u32,
}

/// A designed mix (thesis §4.4 steps 6-8).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SccMixDesign {
    /// Masses of step 6, before scaling.
    pub before_scaling: SccMix,
    /// m^3 those masses yield (step 7).
    pub volume_before_scaling: f64,
    /// Masses scaled to 1 m^3 (each divided by the volume; the air stays).
    pub mix: SccMix,
    /// Properties of the scaled mix.
    pub properties: SccMixProperties,
    pub w_cm: f64,
    /// Pa s.
    pub paste_viscosity: f64,
    /// The split used; 0 0 0 for the amounts and chart modes.
    pub t1: f64,
    pub t2: f64,
    pub t3: f64,
    /// (eta_mix - target) / target.
    pub viscosity_deviation: f64,
    /// Fine aggregate share of the aggregate volume (EFNARC), fraction.
    pub fine_share: f64,
    /// Coarse aggregate volume, m^3.
    pub coarse_volume: f64,
    /// 1 when |viscosity_deviation| <= 0.05 (step 8), else 0.
    pub viscosity_accepted: i32,
    /// `SccEfnarcFlag` bits of the limits the scaled mix is outside.
    pub efnarc_violations: u32,
    /// 1 when the viscosity is accepted and no EFNARC limit but the advisory
    /// SCC_EFNARC_FINE_SHARE is violated, else 0.
    pub accepted: i32,
    pub reserved: u32,
}

/// Settings and best-fit lines of a design chart (thesis §4.5, Figs. 4.3-4.9).
///
/// Curve i (0: cm, 1: cm+LP, 2: cm+LP+FA, 3: cm+LP+FA+CA) is mass / eta = a[i] eta^b[i]
/// (kg/m^3 per Pa s), a least-squares power law through the accepted mixes.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SccChartFit {
    pub grade: f64,
    pub w_cm: f64,
    /// Pa s.
    pub paste_viscosity: f64,
    /// Smallest and largest mix viscosity with an accepted mix, Pa s.
    pub viscosity_min: f64,
    pub viscosity_max: f64,
    pub a: [f64; 4],
    pub b: [f64; 4],
    pub r_squared: [f64; 4],
    /// Lower bound of the w/p (by volume) filter used: 0.85, or lower where that is infeasible.
    pub water_to_powder_min: f64,
    /// Number of accepted mixes.
    pub points: u32,
    /// 1 when `water_to_powder_min` was lowered below Appendix A's 0.85.
    pub water_to_powder_relaxed: u32,
}

/// One accepted mix of a design chart (Appendix A's output columns), after scaling to 1 m^3.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SccChartPoint {
    /// Pa s.
    pub target_viscosity: f64,
    pub t1: f64,
    pub t2: f64,
    pub t3: f64,
    /// kg/m^3.
    pub cementitious: f64,
    pub limestone_powder: f64,
    pub sand: f64,
    pub coarse_aggregate: f64,
    pub water: f64,
    pub superplasticizer: f64,
    /// m^3.
    pub total_volume: f64,
    pub w_cm: f64,
    /// By volume.
    pub water_to_powder: f64,
    /// Sand share of the aggregate volume, fraction.
    pub sand_share: f64,
    pub paste_to_solids: f64,
    /// (viscosity - target) / target.
    pub deviation: f64,
    /// Eq. 4.7 of the scaled mix, Pa s.
    pub viscosity: f64,
}

impl From<&chart::ChartPoint> for SccChartPoint {
    fn from(p: &chart::ChartPoint) -> Self {
        SccChartPoint {
            target_viscosity: p.target_viscosity,
            t1: p.t1,
            t2: p.t2,
            t3: p.t3,
            cementitious: p.cementitious,
            limestone_powder: p.limestone_powder,
            sand: p.sand,
            coarse_aggregate: p.coarse_aggregate,
            water: p.water,
            superplasticizer: p.superplasticizer,
            total_volume: p.total_volume,
            w_cm: p.w_cm,
            water_to_powder: p.water_to_powder,
            sand_share: p.sand_share / 100.0,
            paste_to_solids: p.paste_to_solids,
            deviation: p.error_pct / 100.0,
            viscosity: p.viscosity,
        }
    }
}

impl From<&SccMix> for mix::Mix {
    fn from(m: &SccMix) -> Self {
        mix::Mix {
            cement: m.cement,
            ggbs: m.ggbs,
            water: m.water,
            superplasticizer: m.superplasticizer,
            limestone_powder: m.limestone_powder,
            fine_limestone: m.fine_limestone,
            sand: m.sand,
            coarse_aggregate: m.coarse_aggregate,
        }
    }
}

impl From<&mix::Mix> for SccMix {
    fn from(m: &mix::Mix) -> Self {
        SccMix {
            cement: m.cement,
            ggbs: m.ggbs,
            water: m.water,
            superplasticizer: m.superplasticizer,
            limestone_powder: m.limestone_powder,
            fine_limestone: m.fine_limestone,
            sand: m.sand,
            coarse_aggregate: m.coarse_aggregate,
        }
    }
}

impl From<&SccDensities> for mix::Densities {
    fn from(d: &SccDensities) -> Self {
        mix::Densities {
            cement: d.cement,
            ggbs: d.ggbs,
            water: d.water,
            superplasticizer: d.superplasticizer,
            limestone_powder: d.limestone_powder,
            fine_limestone: d.fine_limestone,
            sand: d.sand,
            coarse_aggregate: d.coarse_aggregate,
        }
    }
}

impl From<&mix::Densities> for SccDensities {
    fn from(d: &mix::Densities) -> Self {
        SccDensities {
            cement: d.cement,
            ggbs: d.ggbs,
            water: d.water,
            superplasticizer: d.superplasticizer,
            limestone_powder: d.limestone_powder,
            fine_limestone: d.fine_limestone,
            sand: d.sand,
            coarse_aggregate: d.coarse_aggregate,
        }
    }
}

impl From<&mix::MixProperties> for SccMixProperties {
    fn from(p: &mix::MixProperties) -> Self {
        SccMixProperties {
            volume: p.volume,
            phi_filler: p.phi_filler,
            phi_fine: p.phi_fine,
            phi_coarse: p.phi_coarse,
            plastic_viscosity: p.plastic_viscosity,
            paste_volume: p.paste_volume,
            solids_volume: p.solids_volume,
            paste_to_solids: p.paste_to_solids,
            water_to_powder: p.water_to_powder,
            w_cm: p.w_cm,
            density: p.density,
        }
    }
}

finite_fields!(SccMix {
    cement,
    ggbs,
    water,
    superplasticizer,
    limestone_powder,
    fine_limestone,
    sand,
    coarse_aggregate,
});
finite_fields!(SccDensities {
    cement,
    ggbs,
    water,
    superplasticizer,
    limestone_powder,
    fine_limestone,
    sand,
    coarse_aggregate,
});
finite_fields!(SccMixProperties {
    volume,
    phi_filler,
    phi_fine,
    phi_coarse,
    plastic_viscosity,
    paste_volume,
    solids_volume,
    paste_to_solids,
    water_to_powder,
    w_cm,
    density,
});
finite_fields!(SccMixDesignRequest {
    target_strength,
    target_viscosity,
    water,
    sp_fraction,
    ggbs_fraction,
    air_volume,
    w_cm,
    paste_viscosity,
    t1,
    t2,
    t3,
    cementitious,
    limestone_powder,
    fine,
    coarse,
});
finite_fields!(SccMixDesign {
    before_scaling,
    volume_before_scaling,
    mix,
    properties,
    w_cm,
    paste_viscosity,
    t1,
    t2,
    t3,
    viscosity_deviation,
    fine_share,
    coarse_volume,
});
finite_fields!(SccChartFit {
    grade,
    w_cm,
    paste_viscosity,
    viscosity_min,
    viscosity_max,
    a,
    b,
    r_squared,
    water_to_powder_min,
});
finite_fields!(SccChartPoint {
    target_viscosity,
    t1,
    t2,
    t3,
    cementitious,
    limestone_powder,
    sand,
    coarse_aggregate,
    water,
    superplasticizer,
    total_volume,
    w_cm,
    water_to_powder,
    sand_share,
    paste_to_solids,
    deviation,
    viscosity,
});

/// The densities argument: NULL means the defaults.
///
/// # Safety
/// `densities` must be NULL or point to a valid `SccDensities`.
unsafe fn densities_or_default(densities: *const SccDensities) -> mix::Densities {
    // SAFETY: the caller's promise; NULL is handled.
    match unsafe { densities.as_ref() } {
        Some(d) => d.into(),
        None => mix::Densities::default(),
    }
}

/// 28-day cube strength `f_cu` (Pa) from the water/cementitious ratio (thesis Eq. 4.1).
///
/// Returns SCC_INVALID_ARGUMENT for NULL `f_cu` or a non-positive or NaN `w_cm`.
#[unsafe(no_mangle)]
pub extern "C" fn scc_strength_from_wcm(w_cm: f64, f_cu: *mut f64) -> SccStatus {
    guard("scc_strength_from_wcm", || {
        let out = output(f_cu, "f_cu")?;
        let value = checked("f_cu", mix::strength_from_wcm(w_cm)?, || format!("w_cm = {w_cm:e}"))?;
        // SAFETY: `out` is non-NULL; the caller provides a writable double.
        unsafe { write_checked(out, value) };
        Ok(())
    })
}

/// The water/cementitious ratio that gives cube strength `f_cu` (Pa): inverse of Eq. 4.1.
///
/// SCC_OUT_OF_RANGE when `f_cu` >= 195 MPa (unreachable by Eq. 4.1).
#[unsafe(no_mangle)]
pub extern "C" fn scc_wcm_for_strength(f_cu: f64, w_cm: *mut f64) -> SccStatus {
    guard("scc_wcm_for_strength", || {
        let out = output(w_cm, "w_cm")?;
        let value =
            checked("w_cm", mix::wcm_for_strength(f_cu)?, || format!("f_cu = {f_cu:e} Pa"))?;
        // SAFETY: `out` is non-NULL; the caller provides a writable double.
        unsafe { write_checked(out, value) };
        Ok(())
    })
}

/// Like `scc_wcm_for_strength` with a choice of law (an `SccStrengthLaw` value): with
/// SCC_STRENGTH_LOW_CORRECTED the w/cm is lowered 14 % at 30 MPa, 8 % at 40 MPa (§4.2).
#[unsafe(no_mangle)]
pub extern "C" fn scc_wcm_for_strength_law(f_cu: f64, law: u32, w_cm: *mut f64) -> SccStatus {
    guard("scc_wcm_for_strength_law", || {
        let out = output(w_cm, "w_cm")?;
        let value = mix::wcm_for_strength_with(f_cu, strength_law(law)?)?;
        let value = checked("w_cm", value, || format!("f_cu = {f_cu:e} Pa, law {law}"))?;
        // SAFETY: `out` is non-NULL; the caller provides a writable double.
        unsafe { write_checked(out, value) };
        Ok(())
    })
}

fn strength_law(law: u32) -> crate::Result<mix::StrengthLaw> {
    match law {
        0 => Ok(mix::StrengthLaw::Abrams),
        1 => Ok(mix::StrengthLaw::LowStrengthCorrected),
        other => {
            Err(Error::InvalidArgument(format!("strength_law {other} is not an SccStrengthLaw")))
        }
    }
}

/// Plastic viscosity (Pa s) of the paste with its entrapped air, thesis Table 4.2, linear
/// between the table's w/cm; SCC_OUT_OF_RANGE outside [0.35, 0.63].
#[unsafe(no_mangle)]
pub extern "C" fn scc_paste_viscosity(w_cm: f64, eta_paste: *mut f64) -> SccStatus {
    guard("scc_paste_viscosity", || {
        let out = output(eta_paste, "eta_paste")?;
        let value =
            checked("eta_paste", mix::paste_viscosity(w_cm)?, || format!("w_cm = {w_cm:e}"))?;
        // SAFETY: `out` is non-NULL; the caller provides a writable double.
        unsafe { write_checked(out, value) };
        Ok(())
    })
}

/// Fills `out` with the default densities (NULL: does nothing).
#[unsafe(no_mangle)]
pub extern "C" fn scc_densities_default(out: *mut SccDensities) {
    let _ = guard("scc_densities_default", || {
        let out = output(out, "out")?;
        let value = SccDensities::from(&mix::Densities::default());
        let value = checked("out", value, || "the default densities".into())?;
        // SAFETY: non-NULL; the caller provides a writable SccDensities.
        unsafe { write_checked(out, value) };
        Ok(())
    });
}

/// Volumes, Eq. 4.3 fractions, Eq. 4.7 plastic viscosity, p/s, w/p, w/cm and density of `mix`.
///
/// `densities` NULL means the defaults; `paste_viscosity` (Pa s) is the paste + air value
/// (see `scc_paste_viscosity`); `air_volume` in m^3 per m^3 (the thesis uses 0.02).
/// SCC_INVALID_ARGUMENT: NULL mix/out, NaN or negative mass, no cement + ggbs, non-positive
/// density or paste viscosity, negative air. SCC_OUT_OF_RANGE: air above 0.5, a volume
/// fraction at or beyond its packing limit (Eq. 4.7 infinite), an ingredient volume beyond the
/// largest double (a density such as 5e-324), or any other property that is not finite (a mix
/// with no aggregate has no finite paste-to-solids ratio).
///
/// # Safety
/// `mix` and `densities` must each be NULL or point to a valid struct; `out` must be NULL or
/// point to writable memory for an `SccMixProperties`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn scc_mix_properties(
    mix: *const SccMix,
    densities: *const SccDensities,
    paste_viscosity: f64,
    air_volume: f64,
    out: *mut SccMixProperties,
) -> SccStatus {
    guard("scc_mix_properties", || {
        // SAFETY: the caller passes NULL or a valid SccMix.
        let m: mix::Mix = unsafe { input(mix, "mix") }?.into();
        let out = output(out, "out")?;
        // SAFETY: the caller passes NULL or a valid SccDensities.
        let rho = unsafe { densities_or_default(densities) };
        let p = mix::mix_properties(&m, &rho, paste_viscosity, air_volume)?;
        let value = checked("out", SccMixProperties::from(&p), || {
            format!(
                "{m:?}, {rho:?}, paste_viscosity = {paste_viscosity:e} Pa s, \
                 air_volume = {air_volume:e}"
            )
        })?;
        // SAFETY: `out` is non-NULL; the caller provides a writable struct.
        unsafe { write_checked(out, value) };
        Ok(())
    })
}

/// Fills `out` with the §4.4.1 defaults: C70, 11 Pa s, water 180 kg, SP 0.65 %, ggbs 25 %,
/// air 0.02, w/cm and paste viscosity from the grade (0), even split 1 1 1,
/// SCC_STRENGTH_LOW_CORRECTED, SCC_SOLIDS_SPLIT (NULL: does nothing).
#[unsafe(no_mangle)]
pub extern "C" fn scc_mix_design_request_default(out: *mut SccMixDesignRequest) {
    let _ = guard("scc_mix_design_request_default", || {
        let out = output(out, "out")?;
        let r = design::DesignRequest::new(70e6, 11.0);
        let value = SccMixDesignRequest {
            target_strength: r.target_strength,
            target_viscosity: r.target_viscosity,
            water: r.water,
            sp_fraction: r.sp_fraction,
            ggbs_fraction: r.ggbs_fraction,
            air_volume: r.air_volume,
            w_cm: 0.0,
            paste_viscosity: 0.0,
            t1: 1.0,
            t2: 1.0,
            t3: 1.0,
            cementitious: 0.0,
            limestone_powder: 0.0,
            fine: 0.0,
            coarse: 0.0,
            strength_law: SccStrengthLaw::SCC_STRENGTH_LOW_CORRECTED as u32,
            solids: SccSolids::SCC_SOLIDS_SPLIT as u32,
        };
        let value = checked("out", value, || "the default request".into())?;
        // SAFETY: non-NULL; the caller provides a writable struct.
        unsafe { write_checked(out, value) };
        Ok(())
    });
}

fn optional(name: &str, value: f64) -> crate::Result<Option<f64>> {
    crate::error::check::non_negative(name, value)?;
    Ok((value > 0.0).then_some(value))
}

fn design_request(
    r: &SccMixDesignRequest,
    rho: mix::Densities,
) -> crate::Result<design::DesignRequest> {
    let solids = match r.solids {
        0 => design::SolidPhases::Split([r.t1, r.t2, r.t3]),
        1 => design::SolidPhases::Amounts {
            cementitious: r.cementitious,
            limestone_powder: r.limestone_powder,
            fine: r.fine,
            coarse: r.coarse,
        },
        2 => design::SolidPhases::Chart,
        3 => design::SolidPhases::Auto,
        other => return Err(Error::InvalidArgument(format!("solids {other} is not an SccSolids"))),
    };
    Ok(design::DesignRequest {
        target_strength: r.target_strength,
        target_viscosity: r.target_viscosity,
        water: r.water,
        sp_fraction: r.sp_fraction,
        ggbs_fraction: r.ggbs_fraction,
        air_volume: r.air_volume,
        w_cm: optional("w_cm", r.w_cm)?,
        paste_viscosity: optional("paste_viscosity", r.paste_viscosity)?,
        strength_law: strength_law(r.strength_law)?,
        solids,
        densities: rho,
    })
}

/// Designs a mix to a target strength and plastic viscosity (thesis §4.4 steps 1-8).
///
/// `densities` NULL means the defaults. The result reports the ±5 % viscosity verdict and
/// every EFNARC Table 4.1 limit violated (`efnarc_violations`); it is written even when the
/// verdict is a rejection (that is a result, not an error). SCC_INVALID_ARGUMENT: NULL
/// request/out, NaN or negative inputs, t1 t2 t3 != 1, an unknown mode.
/// SCC_OUT_OF_RANGE: w/cm outside Table 4.2, a split giving a fraction outside (0, phi_m),
/// a target viscosity outside the grade's chart (chart mode). SCC_NOT_CONVERGED: the auto
/// mode found no split meeting ±5 % and EFNARC.
///
/// # Safety
/// `request` and `densities` must each be NULL or point to a valid struct; `out` must be NULL
/// or point to writable memory for an `SccMixDesign`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn scc_mix_design(
    request: *const SccMixDesignRequest,
    densities: *const SccDensities,
    out: *mut SccMixDesign,
) -> SccStatus {
    guard("scc_mix_design", || {
        // SAFETY: the caller passes NULL or a valid request.
        let r = unsafe { input(request, "request") }?;
        let out = output(out, "out")?;
        // SAFETY: the caller passes NULL or a valid SccDensities.
        let rho = unsafe { densities_or_default(densities) };
        let d = design::design(&design_request(r, rho)?)?;
        let [t1, t2, t3] = d.split.unwrap_or([0.0; 3]);
        let volumes = mix::properties::Volumes::of(&d.mix, &rho, r.air_volume);
        let value = SccMixDesign {
            before_scaling: (&d.before_scaling).into(),
            volume_before_scaling: d.volume_before_scaling,
            mix: (&d.mix).into(),
            properties: (&d.properties).into(),
            w_cm: d.w_cm,
            paste_viscosity: d.paste_viscosity,
            t1,
            t2,
            t3,
            viscosity_deviation: d.viscosity_deviation,
            fine_share: volumes.fine / (volumes.fine + volumes.coarse),
            coarse_volume: volumes.coarse,
            viscosity_accepted: d.viscosity_accepted as i32,
            efnarc_violations: d.efnarc_violations,
            accepted: d.accepted as i32,
            reserved: 0,
        };
        let value = checked("out", value, || format!("{r:?}, {rho:?}"))?;
        // SAFETY: `out` is non-NULL; the caller provides a writable struct.
        unsafe { write_checked(out, value) };
        Ok(())
    })
}

/// Computes the design chart of a grade (Pa, 30-80 MPa) with the Appendix A settings
/// (about 0.5 s) and returns its best-fit lines. Where the w/p >= 0.85 filter admits no mix (grade 80) it is
/// lowered and `water_to_powder_min` says to what. SCC_OUT_OF_RANGE outside 30-80 MPa or
/// when no mix meets the filters.
#[unsafe(no_mangle)]
pub extern "C" fn scc_mix_chart_fit(grade: f64, out: *mut SccChartFit) -> SccStatus {
    guard("scc_mix_chart_fit", || {
        let out = output(out, "out")?;
        let config = chart::ChartConfig::for_grade(grade)?;
        let c = chart::design_chart(&config)?;
        let (Some(fits), Some((lo, hi))) = (c.fits, c.viscosity_range) else {
            return Err(Error::OutOfRange(format!(
                "no mix of the {:.0} MPa chart meets the Appendix A filters: the largest w/p \
                 by volume possible is {:.2}, below the 0.85 bound",
                grade / 1e6,
                chart::max_water_to_powder(&config)
            )));
        };
        let value = SccChartFit {
            grade,
            w_cm: config.w_cm,
            paste_viscosity: config.paste_viscosity,
            viscosity_min: lo,
            viscosity_max: hi,
            a: fits.map(|f| f.a),
            b: fits.map(|f| f.b),
            r_squared: fits.map(|f| f.r_squared),
            water_to_powder_min: config.water_to_powder_min,
            points: u32::try_from(c.points.len()).unwrap_or(u32::MAX),
            water_to_powder_relaxed: config.water_to_powder_relaxed as u32,
        };
        let value = checked("out", value, || format!("grade = {grade:e} Pa"))?;
        // SAFETY: `out` is non-NULL; the caller provides a writable struct.
        unsafe { write_checked(out, value) };
        Ok(())
    })
}

/// The accepted mixes of a grade's design chart (Appendix A settings, as `scc_mix_chart_fit`)
/// with target viscosities 3.5, 3.5 + step, ... 15 Pa s (`viscosity_step` 0: 0.05, as the
/// thesis). `*count` receives the number of mixes; the first min(count, capacity) are written
/// to `points` (NULL with capacity 0: count only). SCC_INVALID_ARGUMENT: NULL count, NULL
/// points with capacity > 0, negative or NaN step. SCC_OUT_OF_RANGE: grade outside 30-80 MPa,
/// a step outside [0.01, 11.5] Pa s.
///
/// # Safety
/// `points` must be NULL or point to `capacity` writable `SccChartPoint`s; `count` must be NULL
/// or point to a writable size_t.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn scc_mix_chart_points(
    grade: f64,
    viscosity_step: f64,
    points: *mut SccChartPoint,
    capacity: usize,
    count: *mut usize,
) -> SccStatus {
    guard("scc_mix_chart_points", || {
        let count = output(count, "count")?;
        if points.is_null() && capacity > 0 {
            return Err(Error::InvalidArgument("points is NULL with capacity > 0".into()));
        }
        crate::error::check::non_negative("viscosity_step", viscosity_step)?;
        let mut config = chart::ChartConfig::for_grade(grade)?;
        if viscosity_step > 0.0 {
            // Finer than 0.01 Pa s adds nothing a user can see and costs seconds per chart.
            config.viscosity_step =
                crate::error::check::in_range("viscosity_step", viscosity_step, 0.01, 11.5)?;
        }
        let c = chart::design_chart(&config)?;
        let inputs = || format!("grade = {grade:e} Pa, viscosity_step = {viscosity_step:e} Pa s");
        let written: Vec<SccChartPoint> = c.points.iter().take(capacity).map(Into::into).collect();
        let written = checked("points", written, inputs)?;
        let n = checked("count", c.points.len(), inputs)?;
        // SAFETY: at most `capacity` points; the caller provides `capacity` writable points
        // (and `points` is non-NULL whenever capacity > 0, checked above).
        unsafe { super::write_checked_slice(points, written) };
        // SAFETY: `count` is non-NULL; the caller provides a writable size_t.
        unsafe { write_checked(count, n) };
        Ok(())
    })
}

/// Yield stress (Pa) from the final slump-flow spread (Roussel & Coussot 2005):
/// tau_y = 225 rho g V^2 / (128 pi^2 R^5), R = spread / 2.
///
/// `spread` in m, `density` in kg/m^3, `cone_volume` in m^3 (0: Abrams cone, 5.50 l).
/// SCC_OUT_OF_RANGE when the layer is not thin (mean thickness above 0.1 R: the slump
/// regime). The C call returns no warnings; a layer thinner than a few aggregates (true of
/// every 650-750 mm SCC spread with 20 mm aggregate) makes the value an order-of-magnitude
/// estimate (the CLI prints the warnings).
#[unsafe(no_mangle)]
pub extern "C" fn scc_yield_stress_from_slump(
    spread: f64,
    density: f64,
    cone_volume: f64,
    tau_y: *mut f64,
) -> SccStatus {
    guard("scc_yield_stress_from_slump", || {
        let out = output(tau_y, "tau_y")?;
        let e = slump::yield_stress_from_spread(spread, density, cone_volume, 0.0)?;
        let value = checked("tau_y", e.tau_y, || {
            format!(
                "spread = {spread:e} m, density = {density:e} kg/m^3, \
                 cone_volume = {cone_volume:e} m^3"
            )
        })?;
        // SAFETY: `out` is non-NULL; the caller provides a writable double.
        unsafe { write_checked(out, value) };
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mix::efnarc;

    #[test]
    fn c_flag_values_are_the_rust_ones() {
        assert_eq!(SccEfnarcFlag::SCC_EFNARC_POWDER as u32, efnarc::EFNARC_POWDER);
        assert_eq!(SccEfnarcFlag::SCC_EFNARC_WATER as u32, efnarc::EFNARC_WATER);
        assert_eq!(SccEfnarcFlag::SCC_EFNARC_COARSE_MASS as u32, efnarc::EFNARC_COARSE_MASS);
        assert_eq!(SccEfnarcFlag::SCC_EFNARC_COARSE_VOLUME as u32, efnarc::EFNARC_COARSE_VOLUME);
        assert_eq!(
            SccEfnarcFlag::SCC_EFNARC_WATER_TO_POWDER as u32,
            efnarc::EFNARC_WATER_TO_POWDER
        );
        assert_eq!(SccEfnarcFlag::SCC_EFNARC_FINE_SHARE as u32, efnarc::EFNARC_FINE_SHARE);
    }

    #[test]
    fn default_densities_match_the_rust_defaults() {
        let mut d =
            SccDensities::from(&mix::Densities { cement: 0.0, ..mix::Densities::default() });
        scc_densities_default(&mut d);
        assert_eq!(mix::Densities::from(&d), mix::Densities::default());
    }
}
