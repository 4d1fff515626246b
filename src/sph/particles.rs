//! The per-particle arrays of a [`super::Simulation`], each list of fields written once: the
//! reordering by cell, the removal of escaped particles and the sorting of the walls all go
//! through [`Particles::permute_fluid`], [`Particles::retain_fluid`] and
//! [`Particles::permute_walls`], which gather every array by one index list.

use super::Vector;
use rayon::prelude::*;

/// Fluid arrays other than the positions (which live in [`Particles::positions`], the
/// combined layout the neighbour search reads), one entry per fluid particle.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FluidParticles<const D: usize> {
    /// Velocities (m/s).
    pub velocities: Vec<Vector<D>>,
    /// Pressures of the last step (Pa), the warm start of the next solve.
    pub pressure: Vec<f64>,
    /// Effective viscosities of the last step (Pa s), the Picard iterate of the next.
    pub viscosity: Vec<f64>,
    /// Free-surface flags of the last step.
    pub surface: Vec<bool>,
    /// Original (scene) index of each particle, which survives the reordering.
    pub ids: Vec<u32>,
}

impl<const D: usize> FluidParticles<D> {
    /// Number of fluid particles.
    pub fn len(&self) -> usize {
        self.ids.len()
    }

    /// The particles `indices`, in that order.
    fn select(&self, indices: &[usize]) -> Self {
        FluidParticles {
            velocities: indices.iter().map(|&i| self.velocities[i]).collect(),
            pressure: indices.iter().map(|&i| self.pressure[i]).collect(),
            viscosity: indices.iter().map(|&i| self.viscosity[i]).collect(),
            surface: indices.iter().map(|&i| self.surface[i]).collect(),
            ids: indices.iter().map(|&i| self.ids[i]).collect(),
        }
    }
}

/// Wall arrays other than the positions, one entry per wall particle, fixed walls first.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct WallParticles<const D: usize> {
    /// Position at rest, to which the body's displacement is added.
    pub rest: Vec<Vector<D>>,
    /// Body of each wall particle.
    pub body: Vec<u16>,
    /// Outward unit normal of the wall surface.
    pub normal: Vec<Vector<D>>,
    /// Depth below the wall surface (m).
    pub depth: Vec<f64>,
}

impl<const D: usize> WallParticles<D> {
    /// The particles `indices`, in that order.
    fn select(&self, indices: &[usize]) -> Self {
        WallParticles {
            rest: indices.iter().map(|&w| self.rest[w]).collect(),
            body: indices.iter().map(|&w| self.body[w]).collect(),
            normal: indices.iter().map(|&w| self.normal[w]).collect(),
            depth: indices.iter().map(|&w| self.depth[w]).collect(),
        }
    }
}

/// Every particle array of a simulation.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Particles<const D: usize> {
    /// Fluid, then fixed walls, then moving walls: the layout `NeighbourList::rebuild` reads
    /// (fluid first, each wall group a contiguous range binned on its own grid).
    pub positions: Vec<Vector<D>>,
    /// The fluid's other arrays.
    pub fluid: FluidParticles<D>,
    /// The walls' other arrays.
    pub walls: WallParticles<D>,
    /// Number of fixed wall particles.
    fixed_count: usize,
}

impl<const D: usize> Particles<D> {
    /// Particles from their arrays; `positions` holds the fluid then the walls, of which the
    /// first `fixed_count` are fixed.
    pub fn new(
        positions: Vec<Vector<D>>,
        fluid: FluidParticles<D>,
        walls: WallParticles<D>,
        fixed_count: usize,
    ) -> Self {
        debug_assert_eq!(positions.len(), fluid.len() + walls.body.len());
        Particles { positions, fluid, walls, fixed_count }
    }

    /// The same walls with other fluid particles: `positions` holds the fluid then the
    /// walls (where they are now), `fluid` the fluid's other arrays.
    pub fn with_fluid(&self, positions: Vec<Vector<D>>, fluid: FluidParticles<D>) -> Self {
        Particles::new(positions, fluid, self.walls.clone(), self.fixed_count)
    }

    /// Number of fluid particles.
    pub fn fluid_count(&self) -> usize {
        self.fluid.len()
    }

    /// Index of the first moving wall particle in [`Self::positions`].
    pub fn moving_first(&self) -> usize {
        self.fluid_count() + self.fixed_count
    }

    /// Fluid positions.
    pub fn fluid_positions(&self) -> &[Vector<D>] {
        &self.positions[..self.fluid_count()]
    }

    /// Wall positions.
    pub fn wall_positions(&self) -> &[Vector<D>] {
        &self.positions[self.fluid_count()..]
    }

    /// Reorders the fluid: particle `k` becomes the one that was `order[k]`.
    pub fn permute_fluid(&mut self, order: &[usize]) {
        let positions: Vec<Vector<D>> = order.iter().map(|&i| self.positions[i]).collect();
        self.positions[..order.len()].copy_from_slice(&positions);
        self.fluid = self.fluid.select(order);
    }

    /// Keeps the fluid particles whose `keep` flag is set, in their order; the walls move
    /// down behind them.
    pub fn retain_fluid(&mut self, keep: &[bool]) {
        let n = self.fluid_count();
        let kept: Vec<usize> = (0..n).filter(|&i| keep[i]).collect();
        let mut positions: Vec<Vector<D>> = kept.iter().map(|&i| self.positions[i]).collect();
        positions.extend_from_slice(&self.positions[n..]);
        self.positions = positions;
        self.fluid = self.fluid.select(&kept);
    }

    /// Reorders the walls: wall particle `k` becomes the one that was `order[k]` (indices
    /// counted from the first wall particle; `order` covers every wall).
    pub fn permute_walls(&mut self, order: &[usize]) {
        let n = self.fluid_count();
        let positions: Vec<Vector<D>> = order.iter().map(|&w| self.positions[n + w]).collect();
        self.positions[n..].copy_from_slice(&positions);
        self.walls = self.walls.select(order);
    }

    /// Puts the moving walls where their bodies' displacements `displacement` (by body) take
    /// their rest positions.
    pub fn move_walls(&mut self, displacement: &[Vector<D>]) {
        let first = self.moving_first();
        let w0 = first - self.fluid_count();
        let rest = &self.walls.rest[w0..];
        let body = &self.walls.body[w0..];
        self.positions[first..]
            .par_iter_mut()
            .zip(rest)
            .zip(body)
            .for_each(|((x, r), &b)| *x = r + displacement[b as usize]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn particles() -> Particles<2> {
        let v = |a: f64| Vector::<2>::new(a, -a);
        let fluid = FluidParticles {
            velocities: (0..3).map(|i| v(10.0 + i as f64)).collect(),
            pressure: vec![1.0, 2.0, 3.0],
            viscosity: vec![0.1, 0.2, 0.3],
            surface: vec![true, false, true],
            ids: vec![7, 8, 9],
        };
        let walls = WallParticles {
            rest: vec![v(100.0), v(101.0)],
            body: vec![0, 1],
            normal: vec![v(0.0), v(1.0)],
            depth: vec![0.5, 1.5],
        };
        let positions = vec![v(0.0), v(1.0), v(2.0), v(100.0), v(101.0)];
        Particles::new(positions, fluid, walls, 1)
    }

    #[test]
    fn a_permutation_moves_every_array_together() {
        let mut p = particles();
        p.permute_fluid(&[2, 0, 1]);
        assert_eq!(p.fluid.ids, [9, 7, 8]);
        assert_eq!(p.fluid.pressure, [3.0, 1.0, 2.0]);
        assert_eq!(p.positions[0][0], 2.0);
        assert_eq!(p.fluid.velocities[0][0], 12.0);
        assert_eq!(p.positions[3][0], 100.0, "the walls stay");
        p.permute_walls(&[1, 0]);
        assert_eq!(p.walls.body, [1, 0]);
        assert_eq!(p.walls.depth, [1.5, 0.5]);
        assert_eq!(p.wall_positions()[0][0], 101.0);
    }

    #[test]
    fn retaining_drops_fluid_and_keeps_the_walls_behind_it() {
        let mut p = particles();
        p.retain_fluid(&[true, false, true]);
        assert_eq!(p.fluid_count(), 2);
        assert_eq!(p.fluid.ids, [7, 9]);
        assert_eq!(p.fluid.surface, [true, true]);
        assert_eq!(p.positions.len(), 4);
        assert_eq!(p.wall_positions()[0][0], 100.0);
        assert_eq!(p.moving_first(), 3);
    }
}
