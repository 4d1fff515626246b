//! The density correction of a step: where the density-invariance feedback (Asai et al. 2012,
//! `sph::pressure`) acts, and, for [`DensityCorrection::Displacement`], its own Poisson solve.

use super::neighbour_phase::Neighbourhood;
use crate::Result;
use crate::sph::boundary::Walls;
use crate::sph::linear_solver::SolveReport;
use crate::sph::{DensityCorrection, Params, Simulation, Vector, pressure};

/// Where the density-invariance term of a step acts, with its weight gamma.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum DensityFeedback {
    /// In the projection's source ([`DensityCorrection::Velocity`], or no feedback at all
    /// when gamma is 0).
    InSource(f64),
    /// As a displacement from a second Poisson solve ([`DensityCorrection::Displacement`]
    /// with gamma > 0); the projection's source then has none.
    Displacement(f64),
}

impl DensityFeedback {
    pub fn of<const D: usize>(params: &Params<D>) -> Self {
        let gamma = params.density_invariance;
        if params.density_correction == DensityCorrection::Displacement && gamma > 0.0 {
            DensityFeedback::Displacement(gamma)
        } else {
            DensityFeedback::InSource(gamma)
        }
    }

    /// The weight of the density-invariance term in the projection's source.
    pub fn source_weight(self) -> f64 {
        match self {
            DensityFeedback::InSource(gamma) => gamma,
            DensityFeedback::Displacement(_) => 0.0,
        }
    }
}

/// The displacement of a [`DensityFeedback::Displacement`] step.
pub(super) struct DensityDisplacement<const D: usize> {
    /// `-(dt^2 / rho) grad q` of each fluid particle (m), capped at `Params::max_shift` r0.
    pub displacement: Vec<Vector<D>>,
    /// The potential's solve.
    pub report: SolveReport,
}

impl<const D: usize> Simulation<D> {
    /// The density-invariance displacement, or `None` where the feedback is in the
    /// projection's source.
    pub(super) fn density_correction(
        &self,
        near: &Neighbourhood<D>,
        velocity_star: &[Vector<D>],
        walls: Walls<'_, D>,
        dt: f64,
    ) -> Result<Option<DensityDisplacement<D>>> {
        let DensityFeedback::Displacement(gamma) = DensityFeedback::of(&self.params) else {
            return Ok(None);
        };
        // Cold start: the potential is not part of the saved state, and a warm start
        // from it would make a restored run differ from the original in the last bits.
        let mut potential = vec![0.0; self.particles.fluid_count()];
        let problem = self.pressure_problem(
            near,
            velocity_star,
            walls,
            dt,
            gamma,
            pressure::PressureMode::DensityCorrection,
        );
        let tolerance = self.params.density_correction_tolerance;
        let report = pressure::solve(
            &problem,
            &mut potential,
            tolerance,
            self.params.pressure_max_iterations,
        );
        self.check_solver("density-correction", &report, tolerance)?;
        let displacement = pressure::displacement(
            &near.list,
            &near.geometry.correction,
            &potential,
            self.scene.fluid.density,
            self.volume,
            dt,
            self.params.max_shift * self.scene.spacing,
        );
        Ok(Some(DensityDisplacement { displacement, report }))
    }
}
