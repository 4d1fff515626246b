//! C entry points of the rheology identification (c-api.md, "Rheology from the slump-flow
//! test").

use super::{SccStatus, checked, finite_fields, guard, output, write_checked};
use crate::slump::fit;

/// A Bingham rheology: yield stress (Pa) and plastic viscosity (Pa s).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SccRheology {
    pub yield_stress: f64,
    pub plastic_viscosity: f64,
}

finite_fields!(SccRheology { yield_stress, plastic_viscosity });

/// Fits the yield stress and plastic viscosity so that the simulated slump-flow test
/// (EN 12350-8, the library's defaults: 10 mm quarter domain, cone lifted in 2 s, the steel
/// wall law) gives the measured final `spread` (m, mean of two diameters) and `t500` (s) for
/// a mix of `density` (kg/m^3). Interpolates the library's response surface
/// (`slump::fit`): milliseconds. SCC_INVALID_ARGUMENT for a non-finite or non-positive input
/// or a NULL `out`; SCC_OUT_OF_RANGE for a spread of 500 mm or less (no t500) or a test no
/// rheology of the surface reproduces (the message says what it spans). `out` is written
/// only on success.
#[unsafe(no_mangle)]
pub extern "C" fn scc_rheology_from_slump_flow(
    spread: f64,
    t500: f64,
    density: f64,
    out: *mut SccRheology,
) -> SccStatus {
    guard("scc_rheology_from_slump_flow", || {
        let out = output(out, "out")?;
        let fit = fit::rheology_from_slump_flow(spread, t500, density)?;
        let value = checked(
            "out",
            SccRheology {
                yield_stress: fit.yield_stress,
                plastic_viscosity: fit.plastic_viscosity,
            },
            || format!("spread = {spread:e} m, t500 = {t500:e} s, density = {density:e} kg/m^3"),
        )?;
        // SAFETY: `out` is non-NULL; the caller provides a writable SccRheology.
        unsafe { write_checked(out, value) };
        Ok(())
    })
}
