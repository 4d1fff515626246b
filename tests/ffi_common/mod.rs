//! What the C-ABI property tests share: C structs built from arrays of generated numbers.

use proptest::prelude::*;
use scc::ffi::mix::SccMixDesignRequest;

/// The numbers a hostile caller passes: NaN, the infinities, both zeros, the smallest
/// subnormal and normal, the largest, negatives, and any bit pattern at all.
pub fn edge() -> BoxedStrategy<f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(5e-324),
        Just(f64::MIN_POSITIVE),
        Just(1e300),
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(-1.0),
        Just(-1e-3),
        any::<f64>(),
    ]
    .boxed()
}

/// A design request from 15 numbers in the field order of `SccMixDesignRequest`.
pub fn request_of(v: &[f64], law: u32, solids: u32) -> SccMixDesignRequest {
    SccMixDesignRequest {
        target_strength: v[0],
        target_viscosity: v[1],
        water: v[2],
        sp_fraction: v[3],
        ggbs_fraction: v[4],
        air_volume: v[5],
        w_cm: v[6],
        paste_viscosity: v[7],
        t1: v[8],
        t2: v[9],
        t3: v[10],
        cementitious: v[11],
        limestone_powder: v[12],
        fine: v[13],
        coarse: v[14],
        strength_law: law,
        solids,
    }
}
