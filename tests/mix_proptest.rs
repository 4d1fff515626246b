//! No input at all makes an exported mix function panic (SCC_INTERNAL_ERROR).

use proptest::prelude::*;

mod ffi_common;
use ffi_common::{edge, request_of};
use scc::ffi::SccStatus;
use scc::ffi::mix::*;

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![edge(), -1e6..1e6f64, 0.0..2.0f64]
}

fn mix() -> impl Strategy<Value = SccMix> {
    proptest::array::uniform8(any_f64()).prop_map(|m| SccMix {
        cement: m[0],
        ggbs: m[1],
        water: m[2],
        superplasticizer: m[3],
        limestone_powder: m[4],
        fine_limestone: m[5],
        sand: m[6],
        coarse_aggregate: m[7],
    })
}

fn request() -> impl Strategy<Value = SccMixDesignRequest> {
    (proptest::array::uniform15(any_f64()), 0u32..6, 0u32..6).prop_map(|(v, law, solids)| {
        // The chart mode computes a whole chart: keep it to a few cases below.
        request_of(&v, law, if solids == 2 { 0 } else { solids })
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn scalar_functions_never_panic(a in any_f64(), b in any_f64(), c in any_f64(), law in any::<u32>()) {
        let mut out = 0.0;
        prop_assert_ne!(scc_strength_from_wcm(a, &mut out), SccStatus::SCC_INTERNAL_ERROR);
        prop_assert_ne!(scc_wcm_for_strength(a, &mut out), SccStatus::SCC_INTERNAL_ERROR);
        prop_assert_ne!(scc_wcm_for_strength_law(a, law, &mut out), SccStatus::SCC_INTERNAL_ERROR);
        prop_assert_ne!(scc_paste_viscosity(a, &mut out), SccStatus::SCC_INTERNAL_ERROR);
        prop_assert_ne!(scc_yield_stress_from_slump(a, b, c, &mut out), SccStatus::SCC_INTERNAL_ERROR);
    }

    #[test]
    fn mix_properties_never_panics(m in mix(), rho in mix(), eta in any_f64(), air in any_f64(), defaults in any::<bool>()) {
        let densities = SccDensities {
            cement: rho.cement, ggbs: rho.ggbs, water: rho.water,
            superplasticizer: rho.superplasticizer, limestone_powder: rho.limestone_powder,
            fine_limestone: rho.fine_limestone, sand: rho.sand, coarse_aggregate: rho.coarse_aggregate,
        };
        let ptr = if defaults { std::ptr::null() } else { &densities as *const _ };
        let mut out = SccMixProperties::default();
        // SAFETY: valid pointers or NULL for the densities.
        let status = unsafe { scc_mix_properties(&m, ptr, eta, air, &mut out) };
        prop_assert_ne!(status, SccStatus::SCC_INTERNAL_ERROR);
    }

    #[test]
    fn mix_design_never_panics(r in request()) {
        let mut out = SccMixDesign::default();
        // SAFETY: valid pointers; NULL densities mean the defaults.
        let status = unsafe { scc_mix_design(&r, std::ptr::null(), &mut out) };
        prop_assert_ne!(status, SccStatus::SCC_INTERNAL_ERROR);
    }
}

#[test]
fn chart_modes_never_panic_on_edge_inputs() {
    // SAFETY: a struct of plain numbers; zero is a valid bit pattern.
    let mut r = unsafe { std::mem::zeroed::<SccMixDesignRequest>() };
    scc_mix_design_request_default(&mut r);
    r.solids = 2;
    let mut out = SccMixDesign::default();
    let mut fit = SccChartFit::default();
    for (strength, viscosity) in [
        (70e6, 8.0),
        (70e6, f64::NAN),
        (f64::INFINITY, 8.0),
        (30e6, 100.0),
        (55e6, 9.0),
        (-1.0, 8.0),
    ] {
        r.target_strength = strength;
        r.target_viscosity = viscosity;
        // SAFETY: valid pointers; NULL densities mean the defaults.
        let status = unsafe { scc_mix_design(&r, std::ptr::null(), &mut out) };
        assert_ne!(status, SccStatus::SCC_INTERNAL_ERROR);
    }
    for grade in [f64::NAN, 0.0, 29e6, 30e6, 55e6, 80e6, 1e300] {
        assert_ne!(scc_mix_chart_fit(grade, &mut fit), SccStatus::SCC_INTERNAL_ERROR);
    }
    let mut points = vec![SccChartPoint::default(); 8];
    let mut count = 0usize;
    for (grade, step) in
        [(70e6, 2.0), (70e6, f64::NAN), (70e6, -1.0), (70e6, 1e-300), (f64::NAN, 1.0)]
    {
        // SAFETY: `points` holds 8 writable points.
        let status = unsafe {
            scc_mix_chart_points(grade, step, points.as_mut_ptr(), points.len(), &mut count)
        };
        assert_ne!(status, SccStatus::SCC_INTERNAL_ERROR);
    }
}
