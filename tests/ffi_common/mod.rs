//! What the C-ABI property tests share: C structs built from arrays of generated numbers.

use scc::ffi::mix::SccMixDesignRequest;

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
