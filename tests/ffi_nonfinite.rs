//! Regression tests: inputs that are each finite but drove a mix or fracture entry point to
//! return SCC_OK with an infinite or NaN output (the hardening issue's six reproductions).
//! Each now either gets a finite answer (where the physics has one) or SCC_OUT_OF_RANGE with
//! a message naming the output and the inputs, its out-pointers untouched.

use std::ffi::CStr;

use scc::ffi::SccStatus::{self, *};
use scc::ffi::fracture::*;
use scc::ffi::mix::*;
use scc::ffi::scc_last_error;

const SMALLEST: f64 = 5e-324;
/// A bit pattern no computation returns, to see whether an out-pointer was written.
const SENTINEL: f64 = -1234.5678;

fn last_error() -> String {
    unsafe { CStr::from_ptr(scc_last_error()) }.to_string_lossy().into_owned()
}

fn assert_out_of_range(s: SccStatus, words: &[&str]) {
    let e = last_error();
    assert_eq!(s, SCC_OUT_OF_RANGE, "{e}");
    for w in words {
        assert!(e.contains(w), "{e:?} lacks {w:?}");
    }
}

fn sentinel_stats() -> SccStatistics {
    SccStatistics { mean: SENTINEL, standard_deviation: SENTINEL, cov: SENTINEL }
}

/// Values near the largest double overflowed the plain sum (mean inf, SD NaN); the scaled
/// computation gives their statistics exactly.
#[test]
fn statistics_of_values_near_the_largest_double_are_finite() {
    let v = [1e308, 1e308, 1e308];
    let mut out = sentinel_stats();
    let s = unsafe { scc_fracture_statistics(v.as_ptr(), v.len(), &mut out) };
    assert_eq!(s, SCC_OK, "{}", last_error());
    assert_eq!((out.mean, out.standard_deviation, out.cov), (1e308, 0.0, 0.0));
    // Spread over more than a double can hold: the SD itself overflows.
    let v = [f64::MAX, -f64::MAX];
    let mut out = sentinel_stats();
    let s = unsafe { scc_fracture_statistics(v.as_ptr(), v.len(), &mut out) };
    assert_out_of_range(s, &["scc_fracture_statistics", "standard deviation"]);
    assert_eq!(out, sentinel_stats());
}

/// A zero mean makes the coefficient of variation SD/mean undefined (was NaN with SCC_OK).
#[test]
fn statistics_of_zeros_refuse_the_coefficient_of_variation() {
    let v = [0.0, 0.0, 0.0];
    let mut out = sentinel_stats();
    let s = unsafe { scc_fracture_statistics(v.as_ptr(), v.len(), &mut out) };
    assert_out_of_range(s, &["coefficient of variation", "mean of the values is 0"]);
    assert_eq!(out, sentinel_stats());
}

/// G_f of 1e300 N/m squared to +inf in the misfit; Eq. 6.7 is linear in G, so the fit is now
/// done on G_f / max G_f and gives 1e300 times the answer for G_f of 1.
#[test]
fn sbe_least_squares_with_huge_g_f_scales() {
    let alphas = [0.1, 0.3, 0.5, 0.8];
    let unit: Vec<f64> = alphas
        .iter()
        .map(|a| scc::fracture::boundary_effect::size_effect_ratio(0.1 * (1.0 - a), 0.03).0)
        .collect();
    let huge: Vec<f64> = unit.iter().map(|g| g * 1e300).collect();
    let (mut g1, mut a1, mut r1) = (SENTINEL, SENTINEL, SENTINEL);
    let (mut g, mut a, mut r) = (SENTINEL, SENTINEL, SENTINEL);
    let s1 = unsafe {
        scc_fracture_sbe_least_squares(
            alphas.as_ptr(),
            unit.as_ptr(),
            4,
            0.1,
            &mut g1,
            &mut a1,
            &mut r1,
        )
    };
    let s = unsafe {
        scc_fracture_sbe_least_squares(
            alphas.as_ptr(),
            huge.as_ptr(),
            4,
            0.1,
            &mut g,
            &mut a,
            &mut r,
        )
    };
    assert_eq!((s1, s), (SCC_OK, SCC_OK), "{}", last_error());
    assert!(g.is_finite() && a.is_finite() && r.is_finite(), "{g} {a} {r}");
    assert!((g / 1e300 - g1).abs() < 1e-9 * g1 && (a - a1).abs() < 1e-12, "{g} {a}");
    assert!((g / 1e300 - 1.0).abs() < 1e-6 && (a - 0.03).abs() < 1e-9, "{g} {a}");
    // G_f at the largest double: G_F = G_f / (1 - a_l / 2z) > G_f cannot be held.
    let at_max = [f64::MAX, f64::MAX * 0.5];
    let (mut g, mut a, mut r) = (SENTINEL, SENTINEL, SENTINEL);
    let s = unsafe {
        scc_fracture_sbe_least_squares(
            [0.1, 0.6].as_ptr(),
            at_max.as_ptr(),
            2,
            0.1,
            &mut g,
            &mut a,
            &mut r,
        )
    };
    assert_out_of_range(s, &["scc_fracture_sbe_least_squares", "g_F = inf", "g_fs"]);
    assert_eq!((g, a, r), (SENTINEL, SENTINEL, SENTINEL));
}

/// The inverse of Eq. 4.1 at f_cu = 5e-324 Pa: ln(A / f_cu) = ln(inf).
#[test]
fn wcm_for_the_smallest_strength_is_out_of_range() {
    let mut w = SENTINEL;
    assert_out_of_range(
        scc_wcm_for_strength(SMALLEST, &mut w),
        &["scc_wcm_for_strength", "w_cm = inf", "f_cu = 5e-324"],
    );
    assert_eq!(w, SENTINEL);
    assert_out_of_range(scc_wcm_for_strength_law(SMALLEST, 1, &mut w), &["w_cm = inf"]);
    assert_eq!(w, SENTINEL);
}

/// A density of 5e-324 kg/m^3 made the volume of that ingredient +inf; mix_properties now
/// names the ingredient.
#[test]
fn mix_properties_with_the_smallest_density_are_out_of_range() {
    let mix = SccMix {
        cement: 400.0,
        ggbs: 100.0,
        water: 180.0,
        superplasticizer: 3.0,
        limestone_powder: 100.0,
        fine_limestone: 0.0,
        sand: 800.0,
        coarse_aggregate: 800.0,
    };
    let mut rho = SccDensities {
        cement: 0.0,
        ggbs: 0.0,
        water: 0.0,
        superplasticizer: 0.0,
        limestone_powder: 0.0,
        fine_limestone: 0.0,
        sand: 0.0,
        coarse_aggregate: 0.0,
    };
    scc_densities_default(&mut rho);
    let mut ok = SccMixProperties::default();
    assert_eq!(unsafe { scc_mix_properties(&mix, &rho, 0.6, 0.02, &mut ok) }, SCC_OK);
    rho.sand = SMALLEST;
    let untouched = SccMixProperties { volume: SENTINEL, ..ok };
    let mut out = untouched;
    let s = unsafe { scc_mix_properties(&mix, &rho, 0.6, 0.02, &mut out) };
    assert_out_of_range(s, &["scc_mix_properties", "volume of sand", "5e-324 kg/m^3"]);
    assert_eq!(out, untouched);
}

/// A width of 5e-324 m put the work of fracture over a ligament area that rounds to 0.
#[test]
fn work_of_fracture_with_the_smallest_width_is_out_of_range() {
    let d = [0.0, 0.1e-3, 1.0e-3];
    let p = [0.0, 1000.0, 0.0];
    let mut g = SENTINEL;
    let s = unsafe { scc_work_of_fracture(d.as_ptr(), p.as_ptr(), 3, 0.1, SMALLEST, 0.01, &mut g) };
    assert_out_of_range(s, &["scc_work_of_fracture", "g_f = inf", "width = 5e-324"]);
    assert_eq!(g, SENTINEL);
}

/// `scc_characteristic_length` returns a double: its failure value is NaN, for an overflow as
/// for a bad input, with the reason in `scc_last_error`.
#[test]
fn characteristic_length_overflow_is_nan_with_a_message() {
    assert!(scc_characteristic_length(32e9, 90.4, SMALLEST).is_nan());
    assert!(last_error().contains("l_ch = inf"), "{}", last_error());
    assert!(scc_characteristic_length(32e9, 90.4, -1.0).is_nan());
    assert!(last_error().contains("f_t must be positive"), "{}", last_error());
    assert!(scc_characteristic_length(32e9, 90.4, 2.38e6).is_finite());
    assert_eq!(last_error(), "");
}
