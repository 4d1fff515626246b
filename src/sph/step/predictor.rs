//! The viscous predictor of a step: the effective viscosity (Picard, from the strain rate of
//! `v_n`) and the implicit viscous solve for `v*` (Eq. 3.19 made implicit), which lets the
//! plug viscosity `eta + m tau_y` of a Bingham fluid not limit the time step.

use super::neighbour_phase::Neighbourhood;
use crate::Result;
use crate::sph::boundary::Walls;
use crate::sph::linear_solver::SolveReport;
use crate::sph::rheology::Rheology;
use crate::sph::{Simulation, Vector, viscosity};
use rayon::prelude::*;

/// How the effective viscosity of a step is found.
#[derive(Debug, Clone, Copy, PartialEq)]
enum ViscosityModel {
    /// A Newtonian fluid: one viscosity everywhere (Pa s), already capped.
    Constant(f64),
    /// A generalised Newtonian fluid (Bingham, Herschel-Bulkley): from each particle's shear
    /// rate.
    ShearRate,
}

impl ViscosityModel {
    fn of(rheology: &Rheology, max_viscosity: f64) -> Self {
        match rheology.constant_viscosity() {
            Some(mu) => ViscosityModel::Constant(mu.min(max_viscosity)),
            None => ViscosityModel::ShearRate,
        }
    }
}

impl<const D: usize> Simulation<D> {
    /// The effective viscosity (Pa s) of every fluid particle for this step, from the strain
    /// rate of `v_n` and the last step's viscosity (the Picard iterate).
    pub(super) fn effective_viscosity(
        &self,
        near: &Neighbourhood<D>,
        walls: Walls<'_, D>,
    ) -> Vec<f64> {
        let n = self.particles.fluid_count();
        let rheology = &self.scene.fluid.rheology;
        match ViscosityModel::of(rheology, self.params.max_viscosity) {
            ViscosityModel::Constant(mu) => vec![mu; n],
            ViscosityModel::ShearRate => {
                let shear = viscosity::shear_rates(
                    &near.list,
                    &near.geometry.correction,
                    &self.particles.fluid.velocities,
                    &walls,
                    self.volume,
                    self.scene.spacing,
                    &self.particles.fluid.viscosity,
                );
                viscosity::effective_viscosities(rheology, &shear, self.params.max_viscosity)
            }
        }
    }

    /// The intermediate velocity `v*` of the implicit viscous solve under gravity and the
    /// lagged pressure gradient `lagged_gradient` (zero in the non-incremental projection),
    /// which is then taken back out of `v*`: the projection solves for the whole pressure of
    /// step n+1 (`v_{n+1} = v* - dt/rho grad(p_{n+1} - p_n)`).
    pub(super) fn predict(
        &self,
        near: &Neighbourhood<D>,
        mu: &[f64],
        lagged_gradient: &[Vector<D>],
        walls: Walls<'_, D>,
        dt: f64,
    ) -> Result<(Vec<Vector<D>>, SolveReport)> {
        let density = self.scene.fluid.density;
        let velocities = &self.particles.fluid.velocities;
        let acceleration: Vec<Vector<D>> =
            lagged_gradient.par_iter().map(|g| self.params.gravity - g / density).collect();
        let mut velocity_star: Vec<Vector<D>> =
            velocities.par_iter().zip(&acceleration).map(|(v, a)| v + a * dt).collect();
        let report = viscosity::solve(
            &viscosity::ViscousProblem {
                list: &near.list,
                viscosity: mu,
                velocity: velocities,
                walls,
                acceleration: &acceleration,
                density,
                volume: self.volume,
                spacing: self.scene.spacing,
                dt,
            },
            &mut velocity_star,
            self.params.viscosity_tolerance,
            self.params.viscosity_max_iterations,
        );
        self.check_solver("viscous", &report, self.params.viscosity_tolerance)?;
        velocity_star
            .par_iter_mut()
            .zip(lagged_gradient)
            .for_each(|(v, g)| *v += g * (dt / density));
        Ok((velocity_star, report))
    }
}
