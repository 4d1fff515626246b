//! C entry points of the fracture module (c-api.md, "Fracture"; thesis Ch. 6, App. C-E).
#![allow(non_snake_case)] // `g_F`: the size-independent G_F, spelled as in c-api.md and the thesis.

use super::{
    Finite, SccStatus, checked, finite_fields, guard, input, output, slice, write_checked,
    write_checked_slice,
};
use crate::Error;
use crate::fracture::{self, Beam, BilinearLaw, HingeModel};

/// A notched three-point bend beam, m. `hinge_width` 0 selects `0.5 * (depth - notch)`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SccBeam {
    /// Beam depth W, m.
    pub depth: f64,
    /// Beam width (thickness) B, m.
    pub width: f64,
    /// Span between the supports, m.
    pub span: f64,
    /// Notch depth a0, m (`0 <= notch < depth`).
    pub notch: f64,
    /// Width s of the non-linear hinge, m; 0 for the default `0.5 * (depth - notch)`.
    pub hinge_width: f64,
}

/// Bilinear softening law `sigma = f_t * g(w)`, `g = 1 - a1 w` then `b2 - a2 w` (Eq. D.2).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SccBilinear {
    /// Tensile strength f_t, Pa.
    pub f_t: f64,
    /// Slope of the first branch, 1/m.
    pub a1: f64,
    /// Slope of the second branch, 1/m (`a2 < a1`).
    pub a2: f64,
    /// Intercept of the second branch, dimensionless (`0 < b2 < 1`).
    pub b2: f64,
}

/// Result of the inverse analysis `scc_hinge_fit` (Eq. D.21).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SccHingeFit {
    /// The fitted softening law.
    pub law: SccBilinear,
    /// The fitted Young's modulus, Pa.
    pub e_modulus: f64,
    /// Knee opening w1, m.
    pub w1: f64,
    /// Critical opening w2 = w_c, m.
    pub w2: f64,
    /// Knee stress ratio sigma1/f_t.
    pub sigma1_over_ft: f64,
    /// Area under the fitted law (size-dependent G_f of that notch), N/m.
    pub g_f: f64,
    /// Root-mean-square load error of the fit, N.
    pub rms_error: f64,
}

/// One-sigma standard errors of an `scc_hinge_fit` result (Gauss-Newton covariance);
/// INFINITY where the data do not determine a parameter.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SccHingeFitUncertainty {
    /// Of f_t, Pa.
    pub f_t: f64,
    /// Of E, Pa.
    pub e_modulus: f64,
    /// Of w1, m.
    pub w1: f64,
    /// Of w2 = w_c, m.
    pub w2: f64,
    /// Of sigma1/f_t.
    pub sigma1_over_ft: f64,
}

/// A softening law scaled to the size-independent G_F (`scc_fracture_scale`, Eqs. D.22-D.27).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SccScaledLaw {
    /// The scaled law.
    pub law: SccBilinear,
    /// Knee opening w1, m.
    pub w1: f64,
    /// Critical opening w2 = w_c, m.
    pub w2: f64,
    /// Knee stress ratio sigma1/f_t (kept from the fitted law, Eq. D.26).
    pub sigma1_over_ft: f64,
    /// Area under the scaled law (= the requested G_F), N/m.
    pub g_f: f64,
}

/// Mean, sample standard deviation and coefficient of variation (Appendix C statistics).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SccStatistics {
    /// Arithmetic mean.
    pub mean: f64,
    /// Sample standard deviation (n - 1 denominator).
    pub standard_deviation: f64,
    /// Coefficient of variation, SD/mean (a fraction).
    pub cov: f64,
}

finite_fields!(SccBilinear { f_t, a1, a2, b2 });
finite_fields!(SccHingeFit { law, e_modulus, w1, w2, sigma1_over_ft, g_f, rms_error });
finite_fields!(SccScaledLaw { law, w1, w2, sigma1_over_ft, g_f });
finite_fields!(SccStatistics { mean, standard_deviation, cov });

/// A standard error may be +INFINITY by contract (the data do not determine that parameter);
/// NaN, or a negative infinity, is never a standard error and is refused.
impl Finite for SccHingeFitUncertainty {
    fn non_finite(&self) -> Option<(String, f64)> {
        [
            ("f_t", self.f_t),
            ("e_modulus", self.e_modulus),
            ("w1", self.w1),
            ("w2", self.w2),
            ("sigma1_over_ft", self.sigma1_over_ft),
        ]
        .into_iter()
        .find(|&(_, v)| !(v.is_finite() || v == f64::INFINITY))
        .map(|(name, v)| (name.to_string(), v))
    }
}

impl From<&SccBeam> for Beam {
    fn from(b: &SccBeam) -> Self {
        Beam {
            depth: b.depth,
            width: b.width,
            span: b.span,
            notch: b.notch,
            hinge_width: b.hinge_width,
        }
    }
}

impl From<&SccBilinear> for BilinearLaw {
    fn from(l: &SccBilinear) -> Self {
        BilinearLaw { f_t: l.f_t, a1: l.a1, a2: l.a2, b2: l.b2 }
    }
}

impl From<&BilinearLaw> for SccBilinear {
    fn from(l: &BilinearLaw) -> Self {
        SccBilinear { f_t: l.f_t, a1: l.a1, a2: l.a2, b2: l.b2 }
    }
}

fn validated_law(law: &SccBilinear) -> crate::Result<BilinearLaw> {
    BilinearLaw::new(law.f_t, law.a1, law.a2, law.b2)
}

/// Specific fracture energy G_f (N/m) by the RILEM work-of-fracture method (Eq. 6.1) from `n`
/// load (N) - deflection (m) points, beam `depth`, `width` and `notch` in m; self weight
/// neglected. SCC_INVALID_ARGUMENT for NULL, n < 3, NaN, a decreasing deflection,
/// `notch >= depth` or a non-positive work.
///
/// # Safety
/// Every pointer must be NULL or point to valid memory: `n` doubles for arrays, one struct or
/// double otherwise.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn scc_work_of_fracture(
    deflection: *const f64,
    load: *const f64,
    n: usize,
    depth: f64,
    width: f64,
    notch: f64,
    g_f: *mut f64,
) -> SccStatus {
    guard("scc_work_of_fracture", || {
        // SAFETY: same contract as this function's.
        unsafe { work_of_fracture_into(deflection, load, n, [depth, width, notch, 0.0], g_f) }
    })
}

/// Shared body of the two work-of-fracture entry points; `geometry` is depth, width, notch and
/// self weight.
///
/// # Safety
/// As `scc_work_of_fracture_self_weight`.
unsafe fn work_of_fracture_into(
    deflection: *const f64,
    load: *const f64,
    n: usize,
    geometry: [f64; 4],
    g_f: *mut f64,
) -> crate::Result<()> {
    let out = output(g_f, "g_f")?;
    // SAFETY: the caller provides n readable doubles behind each non-NULL pointer.
    let (d, p) = unsafe { (slice(deflection, n, "deflection")?, slice(load, n, "load")?) };
    let [depth, width, notch, self_weight] = geometry;
    let value = fracture::work_of_fracture(d, p, depth, width, notch, self_weight)?;
    let value = checked("g_f", value, || {
        format!(
            "depth = {depth:e} m, width = {width:e} m, notch = {notch:e} m, \
             self_weight = {self_weight:e} N and the {n}-point curve"
        )
    })?;
    // SAFETY: `out` is non-NULL; the caller provides a writable double.
    unsafe { write_checked(out, value) };
    Ok(())
}

/// As `scc_work_of_fracture`, adding the RILEM self-weight work `self_weight * delta_0`:
/// `self_weight` is `m g` (N) of the beam between the supports plus twice the unattached
/// loading fixture, `delta_0` the last deflection. 0 neglects it.
///
/// # Safety
/// Every pointer must be NULL or point to valid memory: `n` doubles for arrays, one struct or
/// double otherwise.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn scc_work_of_fracture_self_weight(
    deflection: *const f64,
    load: *const f64,
    n: usize,
    depth: f64,
    width: f64,
    notch: f64,
    self_weight: f64,
    g_f: *mut f64,
) -> SccStatus {
    guard("scc_work_of_fracture_self_weight", || {
        // SAFETY: same contract as this function's.
        unsafe {
            work_of_fracture_into(deflection, load, n, [depth, width, notch, self_weight], g_f)
        }
    })
}

/// Size-independent G_F (N/m) and transition ligament a_l (m) by the simplified boundary
/// effect method (Eqs. 6.6-6.7) from the mean G_f (N/m) of a shallow and a deep notch with
/// relative depths `alpha_*` = a/W on beams of `depth` W (m). The deep notch switches to the
/// second line of Eq. 6.7 when the first gives a_l longer than its ligament.
/// SCC_OUT_OF_RANGE when G_f rises with the notch depth (no solution).
#[unsafe(no_mangle)]
pub extern "C" fn scc_fracture_sbe(
    g_f_shallow: f64,
    alpha_shallow: f64,
    g_f_deep: f64,
    alpha_deep: f64,
    depth: f64,
    g_F: *mut f64,
    a_l: *mut f64,
) -> SccStatus {
    guard("scc_fracture_sbe", || {
        let out_g = output(g_F, "g_F")?;
        let out_a = output(a_l, "a_l")?;
        let r = fracture::simplified_boundary_effect(
            g_f_shallow,
            alpha_shallow,
            g_f_deep,
            alpha_deep,
            depth,
        )?;
        let inputs = || {
            format!(
                "g_f_shallow = {g_f_shallow:e} N/m, alpha_shallow = {alpha_shallow:e}, \
                 g_f_deep = {g_f_deep:e} N/m, alpha_deep = {alpha_deep:e}, depth = {depth:e} m"
            )
        };
        let g = checked("g_F", r.g_f_size_independent, inputs)?;
        let a = checked("a_l", r.transition_length, inputs)?;
        // SAFETY: both checked non-NULL.
        unsafe {
            write_checked(out_g, g);
            write_checked(out_a, a);
        }
        Ok(())
    })
}

/// Hu-Duan least squares of Eq. 6.7 over `n >= 2` pairs (relative notch depth a/W, mean G_f
/// in N/m) on beams of `depth` m: G_F (N/m), a_l (m) and the rms misfit (N/m; NULL to skip).
///
/// # Safety
/// Every pointer must be NULL or point to valid memory: `n` doubles for arrays, one struct or
/// double otherwise.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn scc_fracture_sbe_least_squares(
    alphas: *const f64,
    g_fs: *const f64,
    n: usize,
    depth: f64,
    g_F: *mut f64,
    a_l: *mut f64,
    rms_residual: *mut f64,
) -> SccStatus {
    guard("scc_fracture_sbe_least_squares", || {
        let out_g = output(g_F, "g_F")?;
        let out_a = output(a_l, "a_l")?;
        // SAFETY: the caller provides n readable doubles behind each pointer.
        let (alphas, g_fs) = unsafe { (slice(alphas, n, "alphas")?, slice(g_fs, n, "g_fs")?) };
        let r = fracture::sbe_least_squares(alphas, g_fs, depth)?;
        let inputs = || format!("depth = {depth:e} m, alphas {alphas:?}, g_fs {g_fs:?} N/m");
        let g = checked("g_F", r.g_f_size_independent, inputs)?;
        let a = checked("a_l", r.transition_length, inputs)?;
        let rms = checked("rms_residual", r.rms_residual, inputs)?;
        // SAFETY: checked non-NULL; the optional one is tested here.
        unsafe {
            write_checked(out_g, g);
            write_checked(out_a, a);
            if !rms_residual.is_null() {
                write_checked(rms_residual, rms);
            }
        }
        Ok(())
    })
}

/// Mean, sample SD and COV of `n >= 2` values (e.g. the G_f of one notch depth).
///
/// # Safety
/// Every pointer must be NULL or point to valid memory: `n` doubles for arrays, one struct or
/// double otherwise.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn scc_fracture_statistics(
    values: *const f64,
    n: usize,
    out: *mut SccStatistics,
) -> SccStatus {
    guard("scc_fracture_statistics", || {
        let out = output(out, "out")?;
        // SAFETY: the caller provides n readable doubles.
        let values = unsafe { slice(values, n, "values")? };
        let s = fracture::statistics(values)?;
        let value =
            SccStatistics { mean: s.mean, standard_deviation: s.standard_deviation, cov: s.cov };
        let value = checked("out", value, || format!("values {values:?}"))?;
        // SAFETY: checked non-NULL.
        unsafe { write_checked(out, value) };
        Ok(())
    })
}

/// Central load (N) of the non-linear hinge model (Eqs. D.4-D.20) at each of `n` CMODs (m,
/// finite, >= 0, sorted ascending), written to `load[0..n]` only on success.
/// SCC_INVALID_ARGUMENT for NULL, NaN, an unsorted CMOD, a bad beam or law;
/// SCC_OUT_OF_RANGE when `s a1 f_t / E >= 1` (snap-back, outside the model).
///
/// # Safety
/// Every pointer must be NULL or point to valid memory: `n` doubles for arrays, one struct or
/// double otherwise.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn scc_hinge_load(
    beam: *const SccBeam,
    law: *const SccBilinear,
    e_modulus: f64,
    cmod: *const f64,
    n: usize,
    load: *mut f64,
) -> SccStatus {
    guard("scc_hinge_load", || {
        // SAFETY: NULL or valid structs, n readable doubles (caller's contract).
        let (beam, law, cmod) =
            unsafe { (input(beam, "beam")?, input(law, "law")?, slice(cmod, n, "cmod")?) };
        if n > 0 && load.is_null() {
            return Err(Error::InvalidArgument("load is NULL".into()));
        }
        let model = HingeModel::new(&Beam::from(beam), &validated_law(law)?, e_modulus)?;
        let loads = model.loads_at_cmods(cmod)?;
        // One load per CMOD, or the copy below would overrun `load` (a bug: SCC_INTERNAL_ERROR).
        assert_eq!(loads.len(), n, "loads_at_cmods returned a load per CMOD");
        let loads = checked("load", loads, || {
            format!("{beam:?}, {law:?}, e_modulus = {e_modulus:e} Pa, cmod {cmod:?}")
        })?;
        // SAFETY: non-NULL when n > 0 (checked above), the caller provides n writable doubles.
        unsafe { write_checked_slice(load, loads) };
        Ok(())
    })
}

fn hinge_fit_outputs(fit: &fracture::HingeFit) -> (SccHingeFit, SccHingeFitUncertainty) {
    let u = &fit.uncertainty;
    (
        SccHingeFit {
            law: SccBilinear::from(&fit.law),
            e_modulus: fit.e_modulus,
            w1: fit.w1,
            w2: fit.w2,
            sigma1_over_ft: fit.sigma1_over_ft,
            g_f: fit.g_f,
            rms_error: fit.rms_error,
        },
        SccHingeFitUncertainty {
            f_t: u.f_t,
            e_modulus: u.e_modulus,
            w1: u.w1,
            w2: u.w2,
            sigma1_over_ft: u.sigma1_over_ft,
        },
    )
}

/// Inverse analysis (Eq. D.21): the law and E whose hinge load best fits `n >= 6` measured
/// (CMOD m sorted ascending, load N) points of `beam`, by Levenberg-Marquardt from a
/// physics-based start. SCC_NOT_CONVERGED if no admissible law fits.
///
/// # Safety
/// Every pointer must be NULL or point to valid memory: `n` doubles for arrays, one struct or
/// double otherwise.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn scc_hinge_fit(
    beam: *const SccBeam,
    cmod: *const f64,
    load: *const f64,
    n: usize,
    out: *mut SccHingeFit,
) -> SccStatus {
    guard("scc_hinge_fit", || {
        let out = output(out, "out")?;
        // SAFETY: NULL or valid struct, n readable doubles behind each pointer.
        let (beam, cmod, load) =
            unsafe { (input(beam, "beam")?, slice(cmod, n, "cmod")?, slice(load, n, "load")?) };
        let fit = fracture::fit_hinge(&Beam::from(beam), cmod, load)?;
        let inputs = || format!("{beam:?} and the {n}-point curve");
        let value = checked("out", hinge_fit_outputs(&fit).0, inputs)?;
        // SAFETY: checked non-NULL.
        unsafe { write_checked(out, value) };
        Ok(())
    })
}

/// As `scc_hinge_fit`, also writing the standard errors of the fitted parameters.
///
/// # Safety
/// Every pointer must be NULL or point to valid memory: `n` doubles for arrays, one struct or
/// double otherwise.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn scc_hinge_fit_uncertainty(
    beam: *const SccBeam,
    cmod: *const f64,
    load: *const f64,
    n: usize,
    out: *mut SccHingeFit,
    uncertainty: *mut SccHingeFitUncertainty,
) -> SccStatus {
    guard("scc_hinge_fit_uncertainty", || {
        let out = output(out, "out")?;
        let out_u = output(uncertainty, "uncertainty")?;
        // SAFETY: NULL or valid struct, n readable doubles behind each pointer.
        let (beam, cmod, load) =
            unsafe { (input(beam, "beam")?, slice(cmod, n, "cmod")?, slice(load, n, "load")?) };
        let fit = fracture::fit_hinge(&Beam::from(beam), cmod, load)?;
        let (f, u) = hinge_fit_outputs(&fit);
        let inputs = || format!("{beam:?} and the {n}-point curve");
        let (f, u) = (checked("out", f, inputs)?, checked("uncertainty", u, inputs)?);
        // SAFETY: checked non-NULL.
        unsafe {
            write_checked(out, f);
            write_checked(out_u, u);
        }
        Ok(())
    })
}

/// Direct tensile strength `0.65 * f_st` (Pa) from the split-cylinder strength (Eq. D.24).
#[unsafe(no_mangle)]
pub extern "C" fn scc_fracture_tensile_from_split(f_st: f64, f_t: *mut f64) -> SccStatus {
    guard("scc_fracture_tensile_from_split", || {
        let out = output(f_t, "f_t")?;
        let value = fracture::scaling::tensile_strength_from_split(f_st)?;
        let value = checked("f_t", value, || format!("f_st = {f_st:e} Pa"))?;
        // SAFETY: checked non-NULL.
        unsafe { write_checked(out, value) };
        Ok(())
    })
}

/// Scales a law fitted on one notch depth (its area is that notch's G_f) to the
/// size-independent `g_F` (N/m) with direct tensile strength `f_t` (Pa; measured f_ct or
/// `scc_fracture_tensile_from_split`), keeping the knee ratio sigma1/f_t and the slope a2
/// (Eqs. D.22-D.27). SCC_OUT_OF_RANGE when no positive knee opening carries g_F.
///
/// # Safety
/// Every pointer must be NULL or point to valid memory: `n` doubles for arrays, one struct or
/// double otherwise.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn scc_fracture_scale(
    fitted: *const SccBilinear,
    g_F: f64,
    f_t: f64,
    out: *mut SccScaledLaw,
) -> SccStatus {
    guard("scc_fracture_scale", || {
        let out = output(out, "out")?;
        // SAFETY: NULL or a valid struct.
        let fitted = unsafe { input(fitted, "fitted")? };
        let s = fracture::scale_to_size_independent(&BilinearLaw::from(fitted), g_F, f_t)?;
        let value = checked("out", scaled_out(&s), || {
            format!("fitted {fitted:?}, g_F = {g_F:e} N/m, f_t = {f_t:e} Pa")
        })?;
        // SAFETY: checked non-NULL.
        unsafe { write_checked(out, value) };
        Ok(())
    })
}

/// Scales the fits of a shallow and a deep notch of one mix together to `g_F` (N/m) with
/// direct tensile strength `f_t` (Pa): the mean knee ratio and mean slope a2 of the two fits
/// are kept (Eqs. D.22-D.27). Statuses as `scc_fracture_scale`.
///
/// # Safety
/// Every pointer must be NULL or point to one valid struct.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn scc_fracture_scale_pair(
    shallow: *const SccBilinear,
    deep: *const SccBilinear,
    g_F: f64,
    f_t: f64,
    out: *mut SccScaledLaw,
) -> SccStatus {
    guard("scc_fracture_scale_pair", || {
        let out = output(out, "out")?;
        // SAFETY: NULL or valid structs.
        let (shallow, deep) = unsafe { (input(shallow, "shallow")?, input(deep, "deep")?) };
        let s = fracture::scale_shallow_and_deep(
            &BilinearLaw::from(shallow),
            &BilinearLaw::from(deep),
            g_F,
            f_t,
        )?;
        let value = checked("out", scaled_out(&s), || {
            format!("shallow {shallow:?}, deep {deep:?}, g_F = {g_F:e} N/m, f_t = {f_t:e} Pa")
        })?;
        // SAFETY: checked non-NULL.
        unsafe { write_checked(out, value) };
        Ok(())
    })
}

fn scaled_out(s: &fracture::ScaledLaw) -> SccScaledLaw {
    SccScaledLaw {
        law: SccBilinear::from(&s.law),
        w1: s.w1,
        w2: s.w2,
        sigma1_over_ft: s.sigma1_over_ft,
        g_f: s.g_f,
    }
}

/// Characteristic length `l_ch = E G_F / f_t^2` in m (Eq. 6.9).
///
/// Returns a double rather than a status, so failure is NaN (never an infinity, never 0):
/// NaN for a non-positive or non-finite input, and NaN when the inputs, each finite, make
/// l_ch overflow a double (e.g. f_t = 5e-324); `scc_last_error()` then says which (and is
/// cleared on success). Test the result with `isnan`.
#[unsafe(no_mangle)]
pub extern "C" fn scc_characteristic_length(e_modulus: f64, g_F: f64, f_t: f64) -> f64 {
    let mut value = f64::NAN;
    guard("scc_characteristic_length", || {
        let l = fracture::characteristic_length(e_modulus, g_F, f_t)?;
        value = checked("l_ch", l, || {
            format!("e_modulus = {e_modulus:e} Pa, g_F = {g_F:e} N/m, f_t = {f_t:e} Pa")
        })?
        .into_inner();
        Ok(())
    });
    value
}
