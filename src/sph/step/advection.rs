//! Advection and commit of a step: the corrector (Eq. 3.24), the new positions (Eq. 3.25)
//! with shifting and the density-correction displacement, the guards against close pairs and
//! wall penetration, the validity checks, and only then the commit, the walls' motion and the
//! removal of escaped particles.

use super::density_correction::DensityDisplacement;
use super::neighbour_phase::Neighbourhood;
use super::projection::Projected;
use crate::sph::boundary::{self, Walls};
use crate::sph::{Simulation, Vector, shifting};
use crate::{Error, Result};
use rayon::prelude::*;

/// The fluid's candidate state at `t_n+1`, checked but not yet committed.
pub(super) struct Advected<const D: usize> {
    /// Positions (m).
    pub positions: Vec<Vector<D>>,
    /// Velocities (m/s).
    pub velocities: Vec<Vector<D>>,
    /// Fluid particles stopped by the wall-penetration guard.
    pub contacts: usize,
}

impl<const D: usize> Simulation<D> {
    /// The candidate state at `t_n+1` from the projected pressure's gradient `gradient`;
    /// refused (an `Err`, nothing changed) if it is not valid.
    pub(super) fn advect(
        &self,
        near: &Neighbourhood<D>,
        projected: &Projected<D>,
        gradient: &[Vector<D>],
        density: Option<&DensityDisplacement<D>>,
        walls: Walls<'_, D>,
        dt: f64,
    ) -> Result<Advected<D>> {
        let (mut positions, mut velocities) =
            self.correct_and_shift(near, projected, gradient, density, dt);
        let contacts = self.guard(near, walls, dt, &mut positions, &mut velocities);
        let ids = &self.particles.fluid.ids;
        if let Some(bad) = velocities.iter().position(|v| !v.iter().all(|c| c.is_finite())) {
            return Err(Error::NotConverged(format!(
                "fluid particle {} has a non-finite velocity at t = {:.6} s: the state is invalid",
                ids[bad], self.time
            )));
        }
        // Everything that can refuse the step is decided before anything is committed, so that
        // a refused step leaves the state exactly as it was (a retry, or a master rolling back,
        // sees the same particles).
        self.check_candidates(&positions, dt)?;
        Ok(Advected { positions, velocities, contacts })
    }

    /// Corrector `v_n+1 = v* - dt grad p / rho` (Eq. 3.24) and `x_n+1 = x_n + dt v_n+1`
    /// (Eq. 3.25) plus the shifting and density-correction displacements, wrapped into the
    /// periodic domain.
    fn correct_and_shift(
        &self,
        near: &Neighbourhood<D>,
        projected: &Projected<D>,
        gradient: &[Vector<D>],
        density: Option<&DensityDisplacement<D>>,
        dt: f64,
    ) -> (Vec<Vector<D>>, Vec<Vector<D>>) {
        let rho = self.scene.fluid.density;
        let velocities: Vec<Vector<D>> = projected
            .velocity_star
            .par_iter()
            .zip(gradient)
            .map(|(v, g)| v - g * (dt / rho))
            .collect();
        let shifts = shifting::displacements(
            &near.geometry.concentration_gradient,
            &velocities,
            &near.region,
            self.params.shifting_coefficient,
            self.kernel.h,
            dt,
            self.scene.spacing,
            self.params.max_shift,
        );
        let positions: Vec<Vector<D>> = self
            .particles
            .fluid_positions()
            .par_iter()
            .zip(&velocities)
            .zip(&shifts)
            .enumerate()
            .map(|(i, ((x, v), s))| {
                let mut x = x + v * dt + s;
                if let Some(d) = density {
                    x += d.displacement[i];
                }
                self.scene.periodicity.wrap(&mut x);
                x
            })
            .collect();
        (positions, velocities)
    }

    /// Separates pairs closer than the shifting allows, stops particles that would cross a
    /// wall, and reflects them back at a mirror plane; returns the wall contacts.
    fn guard(
        &self,
        near: &Neighbourhood<D>,
        walls: Walls<'_, D>,
        dt: f64,
        positions: &mut [Vector<D>],
        velocities: &mut [Vector<D>],
    ) -> usize {
        let periodicity = &self.scene.periodicity;
        let max_displacement = positions
            .par_iter()
            .zip(self.particles.fluid_positions())
            .map(|(new, old)| periodicity.difference(new, old).norm())
            .reduce(|| 0.0, f64::max);
        shifting::separate_close_pairs(
            &near.list,
            periodicity,
            positions,
            velocities,
            self.scene.spacing,
            max_displacement,
        );
        let contacts = boundary::prevent_penetration(
            &near.list,
            self.particles.fluid_positions(),
            positions,
            velocities,
            &walls,
            self.particles.wall_positions(),
            dt,
            self.scene.spacing,
        );
        if !periodicity.mirrors.is_empty() {
            positions.par_iter_mut().zip(velocities.par_iter_mut()).for_each(|(x, v)| {
                periodicity.reflect_back(x, v);
            });
        }
        contacts
    }

    /// Refuses the new fluid positions of a step of `dt` before they are committed: a particle
    /// outside the domain that has not splashed out over a wall top went through a wall (the
    /// run is unstable: NotConverged, as a blow-up), and a step may not empty the container.
    fn check_candidates(&self, positions: &[Vector<D>], dt: f64) -> Result<()> {
        let escape = self.params.escape;
        let escaped = |x: &Vector<D>| escape.is_some_and(|e| e.has_escaped(x));
        if let Some(i) = positions.par_iter().position_first(|x| !escaped(x) && self.is_outside(x))
        {
            let (low, high) = self.domain;
            return Err(Error::NotConverged(format!(
                "fluid particle {} would be at {:?}, outside the domain {:?} - {:?} at t = {:.6} \
                 s: the step is refused (unstable run or an open domain too small)",
                self.particles.fluid.ids[i],
                positions[i].as_slice(),
                low.as_slice(),
                high.as_slice(),
                self.time + dt
            )));
        }
        if escape.is_some() && positions.par_iter().all(escaped) {
            return Err(Error::OutOfRange(format!(
                "every fluid particle would have left the domain by t = {:.6} s",
                self.time + dt
            )));
        }
        Ok(())
    }

    /// Commits the step: the candidate state, the projected pressure, the step's viscosity
    /// and free-surface flags; then moves the walls to `t_n+1` and removes the particles that
    /// splashed out. The neighbour list goes back to the spare storage.
    pub(super) fn commit(
        &mut self,
        near: Neighbourhood<D>,
        moved: Advected<D>,
        pressure: Vec<f64>,
        viscosity: Vec<f64>,
        dt: f64,
    ) -> Result<()> {
        self.spare.put(near.list);
        let n = self.particles.fluid_count();
        self.particles.positions[..n].copy_from_slice(&moved.positions);
        let fluid = &mut self.particles.fluid;
        fluid.velocities = moved.velocities;
        fluid.pressure = pressure;
        fluid.viscosity = viscosity;
        fluid.surface = near.surface;
        self.time += dt;
        self.steps += 1;
        self.move_walls();
        self.remove_escaped()?;
        Ok(())
    }

    /// Puts the moving walls at their prescribed positions at the current time.
    fn move_walls(&mut self) {
        let time = self.time;
        let displacements: Vec<Vector<D>> =
            self.scene.bodies.iter().map(|b| b.motion.displacement(time)).collect();
        self.particles.move_walls(&displacements);
    }

    /// Removes the fluid particles that splashed out over the top of the container
    /// (`Params::escape`); returns how many.
    fn remove_escaped(&mut self) -> Result<usize> {
        let Some(escape) = self.params.escape else {
            return Ok(0);
        };
        let positions = self.particles.fluid_positions();
        let keep: Vec<bool> = positions.par_iter().map(|x| !escape.has_escaped(x)).collect();
        let removed = keep.iter().filter(|&&k| !k).count();
        if removed == 0 {
            return Ok(0);
        }
        if removed == keep.len() {
            return Err(Error::OutOfRange(format!(
                "every fluid particle has left the domain by t = {:.6} s",
                self.time
            )));
        }
        self.particles.retain_fluid(&keep);
        // The fixed walls' global indices moved with the fluid count.
        self.fixed_grid = self.fixed_wall_grid(&self.particles)?;
        Ok(removed)
    }
}
