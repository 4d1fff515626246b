//! A fuzz of the C ABI of the mix and fracture modules (all 23 exported functions), called
//! through their `extern "C"` entry points exactly as C does, with edge values (NaN, ±inf,
//! ±0, 5e-324, f64::MIN_POSITIVE, 1e300, f64::MAX, negatives) spliced into ordinary ones,
//! arrays of 0 to 8 points and NULL pointers. Every call must keep the contract of
//! docs/contracts/c-api.md:
//!
//! - no panic (never SCC_INTERNAL_ERROR);
//! - SCC_OK only with every `double` written finite (the standard errors of
//!   `scc_hinge_fit_uncertainty` may be +INFINITY, as documented), and never with a required
//!   out-pointer NULL;
//! - on failure every out-pointer untouched (each is filled with a sentinel bit pattern first
//!   and compared bit for bit) and `scc_last_error()` non-empty.
//!
//! The finiteness check reads the structs' words itself rather than trusting the library's
//! `Finite` lists. Cases per property: 256 for the cheap functions, fewer for the fits and
//! design charts (seconds each); `PROPTEST_CASES=N` scales all of them by N/256.

use std::ffi::CStr;

mod ffi_common;
use ffi_common::{edge, request_of};

use proptest::prelude::*;
use proptest::strategy::BoxedStrategy;
use scc::ffi::SccStatus::{self, *};
use scc::ffi::fracture::*;
use scc::ffi::mix::*;
use scc::ffi::scc_last_error;

/// A signalling-NaN payload no computation produces: a word still holding it was not written.
const PATTERN: u64 = 0x7FF4_5CC0_DEAD_BEEF;

/// Cases for a property whose default is `default` (256 for the cheap ones).
fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse::<u64>().ok())
        .map(|n| ((n * u64::from(default)) / 256).max(1) as u32)
        .unwrap_or(default)
}

fn config(default: u32) -> ProptestConfig {
    ProptestConfig { cases: cases(default), failure_persistence: None, ..ProptestConfig::default() }
}

/// One value per range, ordinary (uniform in the range; `(x, x)` is x itself), with up to three
/// replaced by edges.
fn values(ranges: &[(f64, f64)]) -> BoxedStrategy<Vec<f64>> {
    let k = ranges.len();
    let base: Vec<BoxedStrategy<f64>> = ranges
        .iter()
        .map(|&(lo, hi)| if lo < hi { (lo..hi).boxed() } else { Just(lo).boxed() })
        .collect();
    (base, proptest::collection::vec((0..k, edge()), 0..=3))
        .prop_map(|(mut v, edits)| {
            for (i, e) in edits {
                v[i] = e;
            }
            v
        })
        .boxed()
}

/// An array of 0..=8 points in [lo, hi), sorted ascending or not, with edges spliced in.
fn array(lo: f64, hi: f64) -> BoxedStrategy<Vec<f64>> {
    (0usize..=8, any::<bool>())
        .prop_flat_map(move |(n, sorted)| {
            values(&vec![(lo, hi); n.max(1)]).prop_map(move |mut v| {
                v.truncate(n);
                if sorted {
                    v.sort_by(f64::total_cmp);
                }
                v
            })
        })
        .boxed()
}

/// Which pointers are NULL: each with probability 1/16.
fn nulls(k: usize) -> BoxedStrategy<Vec<bool>> {
    proptest::collection::vec(prop::bool::weighted(1.0 / 16.0), k).boxed()
}

fn last_error() -> String {
    unsafe { CStr::from_ptr(scc_last_error()) }.to_string_lossy().into_owned()
}

fn sentinel<T>() -> T {
    let raw = vec![PATTERN; std::mem::size_of::<T>().div_ceil(8)];
    // SAFETY: `raw` covers a T; every T here is a repr(C) struct of doubles and 32-bit
    // integers (or a double, or a size_t), for which any bit pattern is valid.
    unsafe { std::ptr::read_unaligned(raw.as_ptr().cast::<T>()) }
}

fn bytes<T>(v: &T) -> &[u8] {
    // SAFETY: reading the initialised bytes of a plain struct without padding.
    unsafe { std::slice::from_raw_parts((v as *const T).cast::<u8>(), std::mem::size_of::<T>()) }
}

/// The `double` words in the first `float_bytes` of `v`.
fn doubles<T>(v: &T, float_bytes: usize) -> Vec<f64> {
    bytes(v)[..float_bytes]
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

/// An out-argument of type `T` (or an array of them): filled with the sentinel, possibly NULL.
struct Out<T> {
    values: Vec<T>,
    null: bool,
    /// Bytes of the floating part of one T.
    float_bytes: usize,
    /// +INFINITY is a documented value (standard errors).
    allow_inf: bool,
}

impl<T> Out<T> {
    fn new(len: usize, null: bool, float_bytes: usize) -> Self {
        Out { values: (0..len).map(|_| sentinel()).collect(), null, float_bytes, allow_inf: false }
    }

    fn one(null: bool, float_bytes: usize) -> Self {
        Self::new(1, null, float_bytes)
    }

    fn ptr(&mut self) -> *mut T {
        if self.null { std::ptr::null_mut() } else { self.values.as_mut_ptr() }
    }

    fn untouched(&self) -> bool {
        let s = sentinel::<T>();
        self.values.iter().all(|v| bytes(v) == bytes(&s))
    }

    fn finite(&self) -> Result<(), String> {
        for (i, v) in self.values.iter().enumerate() {
            for (k, x) in doubles(v, self.float_bytes).into_iter().enumerate() {
                if !(x.is_finite() || (self.allow_inf && x == f64::INFINITY)) {
                    return Err(format!("element {i}, word {k} = {x}"));
                }
            }
        }
        Ok(())
    }
}

/// Checks one call's status against its out-arguments; `required` says which must not be NULL
/// for SCC_OK (optional ones may be).
fn verify<T>(
    what: &str,
    status: SccStatus,
    outs: &[(&Out<T>, bool)],
    required_inputs_null: bool,
) -> Result<(), TestCaseError> {
    let message = last_error();
    prop_assert_ne!(status, SCC_INTERNAL_ERROR, "{}: {}", what, message);
    if status == SCC_OK {
        prop_assert!(!required_inputs_null, "{}: SCC_OK with a required input NULL", what);
        for (out, required) in outs {
            prop_assert!(!(out.null && *required), "{}: SCC_OK with a required output NULL", what);
            if !out.null {
                let r = out.finite();
                prop_assert!(r.is_ok(), "{}: SCC_OK with a non-finite output: {:?}", what, r);
            }
        }
    } else {
        prop_assert!(!message.is_empty(), "{}: {:?} with an empty scc_last_error", what, status);
        prop_assert!(message.starts_with(what), "{}: message {:?}", what, message);
        for (out, _) in outs {
            prop_assert!(out.untouched(), "{}: {:?} wrote an output ({})", what, status, message);
        }
    }
    Ok(())
}

const F64: usize = 8;

fn ptr_or_null<T>(v: &[T], null: bool) -> *const T {
    if null { std::ptr::null() } else { v.as_ptr() }
}

fn mix_of(v: &[f64]) -> SccMix {
    SccMix {
        cement: v[0],
        ggbs: v[1],
        water: v[2],
        superplasticizer: v[3],
        limestone_powder: v[4],
        fine_limestone: v[5],
        sand: v[6],
        coarse_aggregate: v[7],
    }
}

fn densities_of(v: &[f64]) -> SccDensities {
    SccDensities {
        cement: v[0],
        ggbs: v[1],
        water: v[2],
        superplasticizer: v[3],
        limestone_powder: v[4],
        fine_limestone: v[5],
        sand: v[6],
        coarse_aggregate: v[7],
    }
}

fn beam_of(v: &[f64]) -> SccBeam {
    SccBeam { depth: v[0], width: v[1], span: v[2], notch: v[3], hinge_width: v[4] }
}

fn law_of(v: &[f64]) -> SccBilinear {
    SccBilinear { f_t: v[0], a1: v[1], a2: v[2], b2: v[3] }
}

/// Ordinary ranges of a design request: strength, viscosity, water, SP, ggbs, air, w/cm (0:
/// from the grade), paste viscosity (0: Table 4.2), t1 t2 t3 near 1, starting masses.
const REQUEST: [(f64, f64); 15] = [
    (30e6, 85e6),
    (4.0, 15.0),
    (150.0, 210.0),
    (0.0, 0.01),
    (0.0, 0.5),
    (0.0, 0.05),
    (0.0, 0.0),
    (0.0, 0.0),
    (0.8, 1.25),
    (0.8, 1.25),
    (0.8, 1.25),
    (300.0, 600.0),
    (0.0, 200.0),
    (600.0, 900.0),
    (600.0, 900.0),
];

const BEAM: [(f64, f64); 5] = [(0.05, 0.2), (0.05, 0.2), (0.3, 0.8), (0.0, 0.05), (0.0, 0.0)];
const LAW: [(f64, f64); 4] = [(1e6, 5e6), (5e3, 40e3), (200.0, 3e3), (0.1, 0.5)];

proptest! {
    #![proptest_config(config(256))]

    /// scc_strength_from_wcm, scc_wcm_for_strength, scc_wcm_for_strength_law,
    /// scc_paste_viscosity, scc_yield_stress_from_slump, scc_fracture_tensile_from_split,
    /// scc_fracture_sbe, scc_characteristic_length: 8 calls a case.
    #[test]
    fn scalar_functions(
        v in values(&[
            (0.2, 1.0), (10e6, 200e6), (0.3, 0.7), (0.5, 0.8), (2000.0, 2500.0), (0.0, 6e-3),
            (1e6, 6e6), (40.0, 120.0), (0.05, 0.3), (20.0, 80.0), (0.4, 0.8), (0.05, 0.3),
            (10e9, 50e9), (50.0, 150.0), (1e6, 5e6),
        ]),
        law in prop_oneof![0u32..2, any::<u32>()],
        null in nulls(2),
    ) {
        let mut out = Out::<f64>::one(null[0], F64);
        let s = scc_strength_from_wcm(v[0], out.ptr());
        verify("scc_strength_from_wcm", s, &[(&out, true)], false)?;
        let mut out = Out::<f64>::one(null[0], F64);
        let s = scc_wcm_for_strength(v[1], out.ptr());
        verify("scc_wcm_for_strength", s, &[(&out, true)], false)?;
        let mut out = Out::<f64>::one(null[0], F64);
        let s = scc_wcm_for_strength_law(v[1], law, out.ptr());
        verify("scc_wcm_for_strength_law", s, &[(&out, true)], false)?;
        let mut out = Out::<f64>::one(null[0], F64);
        let s = scc_paste_viscosity(v[2], out.ptr());
        verify("scc_paste_viscosity", s, &[(&out, true)], false)?;
        let mut out = Out::<f64>::one(null[0], F64);
        let s = scc_yield_stress_from_slump(v[3], v[4], v[5], out.ptr());
        verify("scc_yield_stress_from_slump", s, &[(&out, true)], false)?;
        let mut out = Out::<f64>::one(null[0], F64);
        let s = scc_fracture_tensile_from_split(v[6], out.ptr());
        verify("scc_fracture_tensile_from_split", s, &[(&out, true)], false)?;
        let (mut g, mut a) = (Out::<f64>::one(null[0], F64), Out::<f64>::one(null[1], F64));
        let s = scc_fracture_sbe(v[9], v[8], v[7].min(v[9]), v[10], v[11], g.ptr(), a.ptr());
        verify("scc_fracture_sbe", s, &[(&g, true), (&a, true)], false)?;
        let l = scc_characteristic_length(v[12], v[13], v[14]);
        let message = last_error();
        prop_assert!(l.is_finite() || l.is_nan(), "scc_characteristic_length returned {}", l);
        prop_assert_eq!(l.is_nan(), !message.is_empty(), "{} with message {:?}", l, message);
    }

    /// scc_densities_default and scc_mix_design_request_default (void; NULL does nothing),
    /// then scc_mix_properties: 3 calls a case.
    #[test]
    fn mix_properties(
        m in values(&[(0.0, 500.0), (0.0, 200.0), (120.0, 220.0), (0.0, 8.0), (0.0, 250.0),
                      (0.0, 300.0), (0.0, 900.0), (0.0, 1000.0)]),
        rho in values(&[(2800.0, 3100.0), (2200.0, 2600.0), (990.0, 1010.0), (1000.0, 1200.0),
                        (2300.0, 2700.0), (2300.0, 2700.0), (2500.0, 2700.0), (2600.0, 2900.0)]),
        eta_air in values(&[(0.1, 2.0), (0.0, 0.06)]),
        null in nulls(4),
    ) {
        let mut d = Out::<SccDensities>::one(null[0], std::mem::size_of::<SccDensities>());
        scc_densities_default(d.ptr());
        prop_assert!(d.null || d.finite().is_ok());
        let mut r = Out::<SccMixDesignRequest>::one(null[0], std::mem::offset_of!(SccMixDesignRequest, strength_law));
        scc_mix_design_request_default(r.ptr());
        prop_assert!(r.null || r.finite().is_ok());

        let (mix, densities) = (mix_of(&m), densities_of(&rho));
        let mix_ptr = if null[1] { std::ptr::null() } else { &mix as *const SccMix };
        // NULL densities mean the defaults: allowed.
        let rho_ptr = if null[2] { std::ptr::null() } else { &densities as *const SccDensities };
        let mut out = Out::<SccMixProperties>::one(null[3], std::mem::size_of::<SccMixProperties>());
        let s = unsafe { scc_mix_properties(mix_ptr, rho_ptr, eta_air[0], eta_air[1], out.ptr()) };
        verify("scc_mix_properties", s, &[(&out, true)], null[1])?;
    }

    /// scc_work_of_fracture, scc_work_of_fracture_self_weight, scc_fracture_sbe_least_squares,
    /// scc_fracture_statistics: 4 calls a case.
    #[test]
    fn curves(
        d in array(0.0, 2e-3),
        p in proptest::collection::vec(prop_oneof![4 => 0.0..5e3f64, 1 => edge()], 8),
        alphas in proptest::collection::vec(prop_oneof![4 => 0.05..0.9f64, 1 => edge()], 8),
        geometry in values(&[(0.05, 0.2), (0.05, 0.2), (0.0, 0.05), (0.0, 50.0)]),
        null in nulls(5),
    ) {
        let n = d.len();
        let p = &p[..n];
        let mut g = Out::<f64>::one(null[0], F64);
        let s = unsafe {
            scc_work_of_fracture(ptr_or_null(&d, null[1]), ptr_or_null(p, null[2]), n,
                geometry[0], geometry[1], geometry[2], g.ptr())
        };
        verify("scc_work_of_fracture", s, &[(&g, true)], n > 0 && (null[1] || null[2]))?;
        let mut g = Out::<f64>::one(null[0], F64);
        let s = unsafe {
            scc_work_of_fracture_self_weight(ptr_or_null(&d, null[1]), ptr_or_null(p, null[2]),
                n, geometry[0], geometry[1], geometry[2], geometry[3], g.ptr())
        };
        verify("scc_work_of_fracture_self_weight", s, &[(&g, true)], n > 0 && (null[1] || null[2]))?;

        // Least squares over (a/W, G_f): the loads serve as G_f values.
        let g_fs: Vec<f64> = p.iter().map(|x| x * 0.05).collect();
        let alphas = &alphas[..n];
        let (mut g, mut a, mut rms) =
            (Out::<f64>::one(null[0], F64), Out::<f64>::one(null[3], F64), Out::<f64>::one(null[4], F64));
        let s = unsafe {
            scc_fracture_sbe_least_squares(ptr_or_null(alphas, null[1]), ptr_or_null(&g_fs, null[2]),
                n, geometry[0], g.ptr(), a.ptr(), rms.ptr())
        };
        verify("scc_fracture_sbe_least_squares", s, &[(&g, true), (&a, true), (&rms, false)],
            n > 0 && (null[1] || null[2]))?;

        let mut stats = Out::<SccStatistics>::one(null[0], std::mem::size_of::<SccStatistics>());
        let s = unsafe { scc_fracture_statistics(ptr_or_null(&g_fs, null[1]), n, stats.ptr()) };
        verify("scc_fracture_statistics", s, &[(&stats, true)], n > 0 && null[1])?;
    }

    /// scc_hinge_load, scc_fracture_scale, scc_fracture_scale_pair: 3 calls a case.
    #[test]
    fn hinge_load_and_scaling(
        beam in values(&BEAM),
        law in values(&LAW),
        other in values(&LAW),
        e_g_ft in values(&[(10e9, 50e9), (50.0, 200.0), (1e6, 5e6)]),
        cmod in array(0.0, 0.5e-3),
        null in nulls(4),
    ) {
        let (beam, law_c, other_c) = (beam_of(&beam), law_of(&law), law_of(&other));
        let beam_ptr = if null[0] { std::ptr::null() } else { &beam as *const SccBeam };
        let law_ptr = if null[1] { std::ptr::null() } else { &law_c as *const SccBilinear };
        let n = cmod.len();
        let mut load = Out::<f64>::new(n, null[3], F64);
        let s = unsafe { scc_hinge_load(beam_ptr, law_ptr, e_g_ft[0], ptr_or_null(&cmod, null[2]), n, load.ptr()) };
        verify("scc_hinge_load", s, &[(&load, n > 0)], null[0] || null[1] || (n > 0 && null[2]))?;

        let size = std::mem::size_of::<SccScaledLaw>();
        let mut out = Out::<SccScaledLaw>::one(null[3], size);
        let s = unsafe { scc_fracture_scale(law_ptr, e_g_ft[1], e_g_ft[2], out.ptr()) };
        verify("scc_fracture_scale", s, &[(&out, true)], null[1])?;
        let other_ptr = if null[2] { std::ptr::null() } else { &other_c as *const SccBilinear };
        let mut out = Out::<SccScaledLaw>::one(null[3], size);
        let s = unsafe { scc_fracture_scale_pair(law_ptr, other_ptr, e_g_ft[1], e_g_ft[2], out.ptr()) };
        verify("scc_fracture_scale_pair", s, &[(&out, true)], null[1] || null[2])?;
    }

    /// scc_mix_design in the split, amounts and auto modes (and unknown ones): 1 call a case.
    #[test]
    fn mix_design(
        v in values(&REQUEST),
        law in prop_oneof![4 => 0u32..2, 1 => any::<u32>()],
        solids in prop_oneof![4 => prop_oneof![Just(0u32), Just(1), Just(3)], 1 => 4u32..100],
        rho in values(&[(2800.0, 3100.0), (2200.0, 2600.0), (990.0, 1010.0), (1000.0, 1200.0),
                        (2300.0, 2700.0), (2300.0, 2700.0), (2500.0, 2700.0), (2600.0, 2900.0)]),
        null in nulls(3),
    ) {
        let request = request_of(&v, law, solids);
        let densities = densities_of(&rho);
        let request_ptr = if null[0] { std::ptr::null() } else { &request as *const _ };
        let rho_ptr = if null[1] { std::ptr::null() } else { &densities as *const _ };
        let mut out = Out::<SccMixDesign>::one(null[2], std::mem::offset_of!(SccMixDesign, viscosity_accepted));
        let s = unsafe { scc_mix_design(request_ptr, rho_ptr, out.ptr()) };
        verify("scc_mix_design", s, &[(&out, true)], null[0])?;
    }
}

proptest! {
    #![proptest_config(config(16))]

    /// scc_hinge_fit and scc_hinge_fit_uncertainty (a Levenberg-Marquardt fit each, up to
    /// tens of ms): 2 calls a case.
    #[test]
    fn hinge_fits(
        beam in values(&BEAM),
        law in values(&LAW),
        e in 10e9..50e9f64,
        points in 0usize..40,
        noise in proptest::collection::vec(prop_oneof![8 => -0.05..0.05f64, 1 => edge()], 40),
        null in nulls(5),
    ) {
        // A curve from the model itself (so that fits can succeed), with noise and edges.
        let cmod: Vec<f64> = (0..points).map(|i| 0.4e-3 * (i as f64 / 39.0).powi(2)).collect();
        let mut load = vec![0.0; points];
        let truth = unsafe {
            scc_hinge_load(&beam_of(&beam), &law_of(&law), e, cmod.as_ptr(), points, load.as_mut_ptr())
        };
        if truth != SCC_OK {
            load = (0..points).map(|i| 1e3 * i as f64).collect();
        }
        for (l, x) in load.iter_mut().zip(&noise) {
            *l = if x.abs() < 0.05 { *l * (1.0 + x) } else { *x };
        }
        let beam = beam_of(&beam);
        let beam_ptr = if null[0] { std::ptr::null() } else { &beam as *const SccBeam };
        let inputs_null = null[0] || (points > 0 && (null[1] || null[2]));
        let fit_bytes = std::mem::size_of::<SccHingeFit>();
        let mut out = Out::<SccHingeFit>::one(null[3], fit_bytes);
        let s = unsafe {
            scc_hinge_fit(beam_ptr, ptr_or_null(&cmod, null[1]), ptr_or_null(&load, null[2]), points, out.ptr())
        };
        verify("scc_hinge_fit", s, &[(&out, true)], inputs_null)?;
        let mut out = Out::<SccHingeFit>::one(null[3], fit_bytes);
        let mut sd = Out::<SccHingeFitUncertainty>::one(null[4], std::mem::size_of::<SccHingeFitUncertainty>());
        sd.allow_inf = true;
        let s = unsafe {
            scc_hinge_fit_uncertainty(beam_ptr, ptr_or_null(&cmod, null[1]), ptr_or_null(&load, null[2]),
                points, out.ptr(), sd.ptr())
        };
        let message = last_error();
        verify("scc_hinge_fit_uncertainty", s, &[(&out, true)], inputs_null)?;
        prop_assert!(s != SCC_OK || !sd.null, "SCC_OK with uncertainty NULL ({})", message);
        if s == SCC_OK {
            prop_assert!(sd.finite().is_ok(), "uncertainty {:?}", sd.finite());
        } else {
            prop_assert!(sd.untouched());
        }
    }
}

proptest! {
    #![proptest_config(config(6))]

    /// scc_mix_chart_fit, scc_mix_chart_points and scc_mix_design in the chart mode (a design
    /// chart each, about 0.5 s when the grade is valid): 3 calls a case.
    #[test]
    fn design_charts(
        grade in prop_oneof![1 => 30e6..80e6f64, 2 => edge()],
        step in prop_oneof![1 => 0.5..3.0f64, 1 => edge()],
        capacity in 0usize..4,
        viscosity in prop_oneof![2 => 4.0..15.0f64, 1 => edge()],
        null in nulls(3),
    ) {
        let mut fit = Out::<SccChartFit>::one(null[0], std::mem::offset_of!(SccChartFit, points));
        let s = scc_mix_chart_fit(grade, fit.ptr());
        verify("scc_mix_chart_fit", s, &[(&fit, true)], false)?;

        let mut points = Out::<SccChartPoint>::new(capacity, null[1], std::mem::size_of::<SccChartPoint>());
        let mut count = Out::<usize>::one(null[2], 0);
        let s = unsafe { scc_mix_chart_points(grade, step, points.ptr(), capacity, count.ptr()) };
        verify("scc_mix_chart_points", s, &[(&count, true)], false)?;
        if s == SCC_OK {
            // Only the first min(count, capacity) points are written; the rest keep the sentinel.
            let written = count.values[0].min(capacity);
            let (head, tail) = points.values.split_at(written);
            let head = Out { values: head.to_vec(), ..Out::<SccChartPoint>::new(0, false, points.float_bytes) };
            let tail = Out { values: tail.to_vec(), ..Out::<SccChartPoint>::new(0, false, 0) };
            prop_assert!(head.finite().is_ok(), "scc_mix_chart_points: {:?}", head.finite());
            prop_assert!(tail.untouched(), "scc_mix_chart_points wrote past count");
        } else {
            verify("scc_mix_chart_points", s, &[(&points, capacity > 0)], false)?;
        }

        let mut request: SccMixDesignRequest = sentinel();
        scc_mix_design_request_default(&mut request);
        request.solids = 2;
        request.target_strength = grade;
        request.target_viscosity = viscosity;
        let mut out = Out::<SccMixDesign>::one(false, std::mem::offset_of!(SccMixDesign, viscosity_accepted));
        let s = unsafe { scc_mix_design(&request, std::ptr::null(), out.ptr()) };
        verify("scc_mix_design", s, &[(&out, true)], false)?;
    }
}
