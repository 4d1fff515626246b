//! The neighbour phase of a step: everything that depends on the positions `x_n` alone.

use crate::Result;
use crate::sph::correction::LocalGeometry;
use crate::sph::neighbours::{CellGrid, NeighbourList};
use crate::sph::{Matrix, Simulation, free_surface};
use rayon::prelude::*;

/// The neighbourhoods of a step and what the kernel sums over them give.
pub(super) struct Neighbourhood<const D: usize> {
    /// Neighbour list on `x_n`.
    pub list: NeighbourList<D>,
    /// Kernel sums: number densities, Bonet-Lok matrices (limited at the surface), ...
    pub geometry: LocalGeometry<D>,
    /// Free-surface flags (Dirichlet rows of the pressure solve).
    pub surface: Vec<bool>,
    /// Free-surface region: surface particles and their neighbours.
    pub region: Vec<bool>,
    /// Fluid volume at the start of the step ([`Simulation::volume_from`]).
    pub volume: f64,
}

impl<const D: usize> Simulation<D> {
    /// Reorders the fluid by cell when due, builds the neighbour list (reusing the last
    /// step's storage), the kernel sums and the free-surface flags, limits the surface
    /// correction, and measures the volume.
    pub(super) fn neighbour_phase(&mut self) -> Result<Neighbourhood<D>> {
        let interval = self.params.reorder_interval;
        if interval > 0 && self.steps.is_multiple_of(interval as u64) {
            self.reorder_fluid()?;
        }
        let mut list = self.spare.take();
        self.build_neighbours_into(&mut list)?;
        let mut geometry = self.geometry(&list);
        let (surface, region) = free_surface::classify_with_density(
            &list,
            &geometry.position_divergence,
            self.params.free_surface_threshold,
            &geometry.number_density,
            self.reference_number_density,
        );
        self.limit_surface_correction(&mut geometry, &surface);
        let volume = self.volume_from(&geometry, &region);
        Ok(Neighbourhood { list, geometry, surface, region, volume })
    }

    /// Sorts the fluid arrays by cell, so that neighbours are close in memory.
    fn reorder_fluid(&mut self) -> Result<()> {
        let grid = CellGrid::build_aligned(
            &self.particles.positions,
            0..self.particles.fluid_count(),
            self.kernel.support(),
            &self.scene.periodicity,
            self.grid_anchor().as_ref(),
        )?;
        let order: Vec<usize> = grid.cell_order().iter().map(|&j| j as usize).collect();
        self.particles.permute_fluid(&order);
        Ok(())
    }

    /// A surface particle is corrected only where its neighbourhood is at least as complete
    /// as a flat surface's; in a spray of a few particles B would amplify the gradient of the
    /// bulk pressure behind it and eject the particle.
    fn limit_surface_correction(&self, geometry: &mut LocalGeometry<D>, surface: &[bool]) {
        let surface_limit = self.params.surface_correction_min_determinant;
        geometry.correction.par_iter_mut().zip(surface).zip(&geometry.determinant).for_each(
            |((b, &s), &det)| {
                if s && det < surface_limit {
                    *b = Matrix::<D>::identity();
                }
            },
        );
    }
}
