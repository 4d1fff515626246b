//! The pressure projection of a step: the pressure Poisson equation (Eq. 3.23, `sph::pressure`)
//! on `v*`, incremental or not.

use super::density_correction::DensityFeedback;
use super::neighbour_phase::Neighbourhood;
use crate::Result;
use crate::sph::boundary::Walls;
use crate::sph::linear_solver::SolveReport;
use crate::sph::{Params, Simulation, Timings, Vector, pressure};
use std::time::Instant;

/// The pressure-projection scheme (`Params::incremental_pressure`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Projection {
    /// Incremental projection: the predictor already feels the pressure of step n, so the
    /// implicit viscosity resists the pressure-driven motion in the same step. Without it
    /// the pressure gradient is added after the viscous solve, undamped, and where
    /// `mu dt / (rho r0^2)` is not small (a viscous current, a Bingham plug) the wall
    /// layer slips and the fluid above a floor is lifted off it (docs/SPH.md, Projection).
    Incremental,
    /// The thesis's non-incremental scheme (§3.8): the predictor sees gravity only.
    NonIncremental,
}

impl Projection {
    fn of<const D: usize>(params: &Params<D>) -> Self {
        if params.incremental_pressure {
            Projection::Incremental
        } else {
            Projection::NonIncremental
        }
    }

    /// Passes of predictor and projection this step. The first incremental step has no
    /// pressure of its own yet: it is projected once without the lagged gradient, and again
    /// with the pressure that gives.
    fn passes(self, steps: u64, pressure: &[f64]) -> usize {
        let bootstrap =
            self == Projection::Incremental && steps == 0 && pressure.iter().all(|&p| p == 0.0);
        if bootstrap { 2 } else { 1 }
    }
}

/// What the projection gives.
pub(super) struct Projected<const D: usize> {
    /// Intermediate velocity of the last pass, with the lagged gradient taken back out.
    pub velocity_star: Vec<Vector<D>>,
    /// Pressure of step n+1 (Pa).
    pub pressure: Vec<f64>,
    /// The last pass's viscous solve.
    pub viscous_report: SolveReport,
    /// The last pass's pressure solve.
    pub pressure_report: SolveReport,
}

impl<const D: usize> Simulation<D> {
    /// Predictor and projection, twice in the bootstrap of the first incremental step; the
    /// predictor's time goes to `timings.viscosity`, the solve's to `timings.pressure`.
    pub(super) fn project(
        &self,
        near: &Neighbourhood<D>,
        mu: &[f64],
        walls: Walls<'_, D>,
        dt: f64,
        timings: &mut Timings,
    ) -> Result<Projected<D>> {
        let scheme = Projection::of(&self.params);
        let mut passes = scheme.passes(self.steps, &self.particles.fluid.pressure);
        let mut lagged_pressure = self.particles.fluid.pressure.clone();
        loop {
            let clock = Instant::now();
            let lagged_gradient = match scheme {
                Projection::Incremental => pressure::gradient(
                    &near.list,
                    &near.geometry.correction,
                    &lagged_pressure,
                    &walls,
                    self.scene.fluid.density,
                    self.volume,
                ),
                Projection::NonIncremental => {
                    vec![Vector::<D>::zeros(); self.particles.fluid_count()]
                }
            };
            let (velocity_star, viscous_report) =
                self.predict(near, mu, &lagged_gradient, walls, dt)?;
            timings.viscosity += clock.elapsed().as_secs_f64();

            let clock = Instant::now();
            let mut pressure = lagged_pressure.clone();
            let pressure_report =
                self.solve_pressure(near, &velocity_star, walls, dt, &mut pressure)?;
            timings.pressure += clock.elapsed().as_secs_f64();
            passes -= 1;
            if passes == 0 {
                return Ok(Projected { velocity_star, pressure, viscous_report, pressure_report });
            }
            lagged_pressure = pressure;
        }
    }

    /// Solves the projection's Poisson equation in place (`pressure` holds the warm start).
    fn solve_pressure(
        &self,
        near: &Neighbourhood<D>,
        velocity_star: &[Vector<D>],
        walls: Walls<'_, D>,
        dt: f64,
        pressure: &mut [f64],
    ) -> Result<SolveReport> {
        let gamma = DensityFeedback::of(&self.params).source_weight();
        let problem = self.pressure_problem(
            near,
            velocity_star,
            walls,
            dt,
            gamma,
            pressure::PressureMode::Projection,
        );
        let tolerance = self.params.pressure_tolerance;
        let report =
            pressure::solve(&problem, pressure, tolerance, self.params.pressure_max_iterations);
        self.check_solver("pressure", &report, tolerance)?;
        Ok(report)
    }

    /// A Poisson problem of this step: the projection's, or the density correction's.
    pub(super) fn pressure_problem<'a>(
        &'a self,
        near: &'a Neighbourhood<D>,
        velocity_star: &'a [Vector<D>],
        walls: Walls<'a, D>,
        dt: f64,
        density_invariance: f64,
        mode: pressure::PressureMode,
    ) -> pressure::PressureProblem<'a, D> {
        pressure::PressureProblem {
            list: &near.list,
            number_density: &near.geometry.number_density,
            reference_number_density: self.reference_number_density,
            surface: &near.surface,
            surface_region: &near.region,
            velocity: velocity_star,
            walls,
            density: self.scene.fluid.density,
            volume: self.volume,
            dt,
            density_invariance,
            relaxation_time: dt,
            deferred_gradient: self.hydrostatic_gradient(),
            mode,
            positions: self.particles.fluid_positions(),
            coarse_width: (self.params.pressure_coarse_cells > 0.0)
                .then_some(self.params.pressure_coarse_cells * self.scene.spacing),
            coarse_min_aggregates: self.params.pressure_coarse_min_aggregates,
        }
    }
}
