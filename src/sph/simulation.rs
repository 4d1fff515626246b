//! The simulation: its state, its construction from a scene, and what can be measured on it.
//! The step itself, a list of named stages, is in [`super::step`]; saving and restoring in
//! `state`.

use super::boundary::BodyState;
use super::correction::{self, LocalGeometry};
use super::free_surface;
use super::kernel::Wendland;
use super::linear_solver::sum_over;
use super::neighbours::{CellGrid, NeighbourList};
use super::particles::{FluidParticles, Particles, WallParticles};
use super::scene::{Scene, WallParticle};
use super::{Params, StepInfo, Vector, Work};
use crate::error::check;
use crate::{Error, Result};
use rayon::prelude::*;

/// What a particle is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParticleKind {
    /// A fluid particle.
    Fluid,
    /// A wall particle of body `n`.
    Wall(usize),
}

mod state;

pub use state::SphState;

/// An incompressible SPH simulation in `D` = 2 or 3 dimensions.
#[derive(Clone)]
pub struct Simulation<const D: usize> {
    pub(super) scene: Scene<D>,
    pub(super) params: Params<D>,
    pub(super) kernel: Wendland<D>,
    /// Particle volume `V0 = r0^D`.
    pub(super) volume: f64,
    pub(super) reference_number_density: f64,
    pub(super) time: f64,
    pub(super) steps: u64,
    pub(super) particles: Particles<D>,
    pub(super) fixed_grid: Option<CellGrid<D>>,
    pub(super) initial_volume: f64,
    pub(super) domain: (Vector<D>, Vector<D>),
    pub(super) last: StepInfo,
    /// The work of the steps so far (wall-clock, not state).
    pub(super) work: Work,
    /// The last step's neighbour list, kept for its storage only.
    pub(super) spare: Spare<D>,
}

/// Storage reused from step to step; never state (a clone starts empty, so a copy of a
/// simulation does not copy hundreds of MB of buffers).
///
/// Behind a mutex so that the measurements that take `&self` and need a neighbour list of
/// their own ([`Simulation::volume_error`]) build it in this storage too: a second list
/// beside the spare one was the process's peak at the end of a run (about 1 KB per fluid
/// particle of the reference scene).
#[derive(Default)]
pub(super) struct Spare<const D: usize>(std::sync::Mutex<NeighbourList<D>>);

impl<const D: usize> Clone for Spare<D> {
    fn clone(&self) -> Self {
        Spare::default()
    }
}

impl<const D: usize> Spare<D> {
    /// The stored list, for a step to rebuild (the storage is empty until it comes back).
    pub(super) fn take(&mut self) -> NeighbourList<D> {
        std::mem::take(self.0.get_mut().unwrap_or_else(|poisoned| poisoned.into_inner()))
    }

    /// Gives a list's storage back for the next step.
    pub(super) fn put(&mut self, list: NeighbourList<D>) {
        *self.0.get_mut().unwrap_or_else(|poisoned| poisoned.into_inner()) = list;
    }

    /// Runs `f` on the stored list from a shared reference, or on a fresh one when another
    /// thread holds the storage.
    fn with<R>(&self, f: impl FnOnce(&mut NeighbourList<D>) -> R) -> R {
        match self.0.try_lock() {
            Ok(mut list) => f(&mut list),
            Err(std::sync::TryLockError::Poisoned(poisoned)) => f(&mut poisoned.into_inner()),
            Err(std::sync::TryLockError::WouldBlock) => f(&mut NeighbourList::default()),
        }
    }
}

/// Refuses an empty scene or one with a non-finite position.
fn check_scene<const D: usize>(scene: &Scene<D>) -> Result<()> {
    if scene.fluid_positions.is_empty() {
        return Err(Error::InvalidArgument("the scene holds no fluid particle".into()));
    }
    for x in scene.fluid_positions.iter().chain(scene.walls.iter().map(|w| &w.position)) {
        if !x.iter().all(|v| v.is_finite()) {
            return Err(Error::InvalidArgument("a particle position is not finite".into()));
        }
    }
    Ok(())
}

/// The scene's walls, fixed first, then moving (a stable sort: the scene's order within each).
fn sorted_walls<const D: usize>(scene: &Scene<D>) -> Vec<WallParticle<D>> {
    let mut walls = scene.walls.clone();
    walls.sort_by_key(|w| !scene.bodies[w.body as usize].motion.is_fixed());
    walls
}

/// The scene's fluid particles (position, velocity) less those closer than 0.75 r0 to a wall.
fn fluid_clear_of<const D: usize>(
    scene: &Scene<D>,
    walls: &[WallParticle<D>],
) -> Result<Vec<(Vector<D>, Vector<D>)>> {
    let spacing = scene.spacing;
    let mut fluid: Vec<(Vector<D>, Vector<D>)> =
        scene.fluid_positions.iter().copied().zip(scene.fluid_velocities.iter().copied()).collect();
    if !walls.is_empty() {
        let wall_positions: Vec<Vector<D>> = walls.iter().map(|w| w.position).collect();
        let grid = CellGrid::build(&wall_positions, 0..walls.len(), spacing, &scene.periodicity)?;
        let limit2 = (0.75 * spacing).powi(2);
        fluid.retain(|(x, _)| {
            let mut clear = true;
            grid.for_each_candidate(x, |j| {
                if scene.periodicity.difference(x, &wall_positions[j]).norm_squared() < limit2 {
                    clear = false;
                }
            });
            clear
        });
    }
    if fluid.is_empty() {
        return Err(Error::InvalidArgument("every fluid particle lies inside a wall".into()));
    }
    Ok(fluid)
}

/// The domain of a scene that sets none: the particles' bounding box grown by half its size
/// on every side, by its whole height on top (room for a splash).
fn default_domain<const D: usize>(positions: &[Vector<D>], spacing: f64) -> (Vector<D>, Vector<D>) {
    let mut low = positions[0];
    let mut high = positions[0];
    for x in positions {
        low = low.inf(x);
        high = high.sup(x);
    }
    let size = high - low + Vector::<D>::repeat(spacing);
    let mut grow = size * 0.5;
    let mut top = high + grow;
    top[D - 1] += size[D - 1] * 0.5;
    grow[D - 1] = size[D - 1] * 0.5;
    (low - grow, top)
}

impl<const D: usize> Simulation<D> {
    /// Builds a simulation from a scene; fails on invalid parameters or an empty scene.
    pub fn new(scene: Scene<D>, params: Params<D>) -> Result<Self> {
        params.validate()?;
        check_scene(&scene)?;
        let spacing = scene.spacing;
        let kernel = Wendland::<D>::new(params.smoothing_ratio * spacing);
        let walls = sorted_walls(&scene);
        let fluid = fluid_clear_of(&scene, &walls)?;
        let n = fluid.len();
        let fixed_count =
            walls.iter().filter(|w| scene.bodies[w.body as usize].motion.is_fixed()).count();
        let mut positions: Vec<Vector<D>> = fluid.iter().map(|f| f.0).collect();
        positions.extend(walls.iter().map(|w| w.position));
        let domain = scene.domain.unwrap_or_else(|| default_domain(&positions, spacing));
        let fluid = FluidParticles {
            velocities: fluid.iter().map(|f| f.1).collect(),
            pressure: vec![0.0; n],
            viscosity: vec![scene.fluid.rheology.max_viscosity().min(params.max_viscosity); n],
            surface: vec![false; n],
            ids: (0..n as u32).collect(),
        };
        let walls = WallParticles {
            rest: walls.iter().map(|w| w.position).collect(),
            body: walls.iter().map(|w| w.body).collect(),
            normal: walls.iter().map(|w| w.normal).collect(),
            depth: walls.iter().map(|w| w.depth).collect(),
        };
        let mut simulation = Simulation {
            reference_number_density: kernel.lattice_number_density(spacing),
            kernel,
            volume: spacing.powi(D as i32),
            time: 0.0,
            steps: 0,
            particles: Particles::new(positions, fluid, walls, fixed_count),
            fixed_grid: None,
            initial_volume: 0.0,
            domain,
            last: StepInfo::default(),
            work: Work::default(),
            spare: Spare::default(),
            scene,
            params,
        };
        simulation.check_inside_domain()?;
        simulation.sort_fixed_walls()?;
        simulation.initial_volume = simulation.measure_volume()?;
        Ok(simulation)
    }

    /// Reorders the fixed walls by cell once (they never move) and bins them.
    fn sort_fixed_walls(&mut self) -> Result<()> {
        let n = self.particles.fluid_count();
        let total = self.particles.moving_first();
        if total == n {
            return Ok(());
        }
        let grid = CellGrid::build(
            &self.particles.positions,
            n..total,
            self.kernel.support(),
            &self.scene.periodicity,
        )?;
        let walls = self.particles.positions.len() - n;
        let order: Vec<usize> =
            grid.cell_order().iter().map(|&j| j as usize - n).chain(total - n..walls).collect();
        self.particles.permute_walls(&order);
        self.fixed_grid = self.fixed_wall_grid(&self.particles)?;
        Ok(())
    }

    /// The grid of the fixed walls of `particles` (whose global indices move with the fluid
    /// count), or none in a scene without fixed walls.
    pub(super) fn fixed_wall_grid(&self, particles: &Particles<D>) -> Result<Option<CellGrid<D>>> {
        let range = particles.fluid_count()..particles.moving_first();
        if range.is_empty() {
            return Ok(None);
        }
        CellGrid::build(&particles.positions, range, self.kernel.support(), &self.scene.periodicity)
            .map(Some)
    }

    /// The hydrostatic pressure gradient `rho g` (Pa/m), the gradient `G_i` of the deferred
    /// correction of the pressure Laplacian (`pressure`).
    pub(super) fn hydrostatic_gradient(&self) -> Vector<D> {
        self.params.gravity * self.scene.fluid.density
    }

    pub(super) fn is_outside(&self, x: &Vector<D>) -> bool {
        let (low, high) = self.domain;
        (0..D).any(|d| {
            !x[d].is_finite()
                || (self.scene.periodicity.axes[d].is_none() && (x[d] < low[d] || x[d] > high[d]))
        })
    }

    /// Fluid particles removed because they splashed out of the container (`Params::escape`).
    pub fn escaped(&self) -> usize {
        self.scene.fluid_count() - self.particles.fluid_count()
    }

    fn check_inside_domain(&self) -> Result<()> {
        let (low, high) = self.domain;
        let positions = self.particles.fluid_positions();
        let outside = positions.par_iter().position_first(|x| self.is_outside(x));
        if let Some(i) = outside {
            return Err(Error::NotConverged(format!(
                "fluid particle {} is at {:?}, outside the domain {:?} - {:?} at t = {:.6} s: the \
                 state is invalid (unstable run or an open domain too small)",
                self.particles.fluid.ids[i],
                positions[i].as_slice(),
                low.as_slice(),
                high.as_slice(),
                self.time
            )));
        }
        Ok(())
    }

    /// The lattice every per-step grid is cut on: the fixed walls' grid, which depends on
    /// the scene alone (so a restored state bins exactly as the original run), or none
    /// (each grid from its particles' lower bound) in a scene without fixed walls.
    pub(super) fn grid_anchor(&self) -> Option<[f64; D]> {
        self.fixed_grid.as_ref().map(|g| *g.origin())
    }

    pub(super) fn build_neighbours_into(&self, list: &mut NeighbourList<D>) -> Result<CellGrid<D>> {
        let support = self.kernel.support();
        let periodicity = &self.scene.periodicity;
        let anchor = self.grid_anchor();
        let positions = &self.particles.positions;
        let n = self.particles.fluid_count();
        let moving_first = self.particles.moving_first();
        let fluid =
            CellGrid::build_aligned(positions, 0..n, support, periodicity, anchor.as_ref())?;
        let moving = if moving_first < positions.len() {
            Some(CellGrid::build_aligned(
                positions,
                moving_first..positions.len(),
                support,
                periodicity,
                anchor.as_ref(),
            )?)
        } else {
            None
        };
        let mut grids = vec![&fluid];
        if let Some(g) = &self.fixed_grid {
            grids.push(g);
        }
        if let Some(g) = &moving {
            grids.push(g);
        }
        list.rebuild(positions, n, &grids, &self.kernel, self.volume, periodicity);
        Ok(fluid)
    }

    pub(super) fn geometry(&self, list: &NeighbourList<D>) -> LocalGeometry<D> {
        correction::compute(
            list,
            self.volume,
            self.kernel.value(0.0),
            self.kernel.value(self.scene.spacing),
            self.params.correction_min_determinant,
        )
    }

    /// Volume of the fluid: `V0 theta0 / theta_i` summed over particles outside the
    /// free-surface region, plus `V0` for each particle in it (whose truncated support makes
    /// the kernel estimate meaningless).
    pub(super) fn volume_from(&self, geometry: &LocalGeometry<D>, region: &[bool]) -> f64 {
        let theta0 = self.reference_number_density;
        self.volume
            * sum_over(self.particles.fluid_count(), |i| {
                if region[i] { 1.0 } else { theta0 / geometry.number_density[i] }
            })
    }

    fn measure_volume(&self) -> Result<f64> {
        self.spare.with(|list| {
            self.build_neighbours_into(list)?;
            let geometry = self.geometry(list);
            let (_, region) = free_surface::classify_with_density(
                list,
                &geometry.position_divergence,
                self.params.free_surface_threshold,
                &geometry.number_density,
                self.reference_number_density,
            );
            Ok(self.volume_from(&geometry, &region))
        })
    }

    pub(super) fn body_states(&self, dt: f64) -> Vec<BodyState<D>> {
        let g = self.params.gravity;
        self.scene
            .bodies
            .iter()
            .map(|b| {
                let now = b.motion.velocity(self.time);
                let next = b.motion.velocity(self.time + dt);
                BodyState {
                    velocity_now: now,
                    velocity_next: next,
                    gravity_minus_acceleration: g - (next - now) / dt,
                    condition: b.condition,
                }
            })
            .collect()
    }

    /// Advances one adaptive step.
    pub fn step(&mut self) -> Result<StepInfo> {
        rayon::scope(|_| self.step_limited(f64::INFINITY))
    }

    /// Advances to time `end` (s), landing on it exactly, calling `progress` after each step.
    /// A remainder shorter than the minimum step (`Params::min_dt`) is not stepped but carried
    /// to the next call: the time then lags `end` by less than `min_dt`, where a step of that
    /// size would be refused (the pressure source scales with 1/dt).
    pub fn advance_to(
        &mut self,
        end: f64,
        mut progress: impl FnMut(&StepInfo),
    ) -> Result<StepInfo> {
        self.advance_while(end, |info| {
            progress(info);
            true
        })?;
        Ok(self.last)
    }

    /// As [`Simulation::advance_to`], but stops early, after a completed step, once
    /// `keep_going` returns false; returns whether `end` was reached. The state is always that
    /// of a completed step.
    pub fn advance_while(
        &mut self,
        end: f64,
        mut keep_going: impl FnMut(&StepInfo) -> bool,
    ) -> Result<bool> {
        check::finite("end time", end)?;
        while end - self.time >= self.params.min_dt {
            let limit = end - self.time;
            // The step runs on a worker thread of the pool, so that each of its ~300 parallel
            // loops is forked from a worker (a push onto its own deque) instead of being
            // injected from outside and waited for on a latch, a sleep and a wake-up of the
            // calling thread each (on the 16.7 mm L-box, 1,296 particles, that hand-off was
            // a fifth of the step).
            let info = rayon::scope(|_| self.step_limited(limit))?;
            if !keep_going(&info) {
                return Ok(end - self.time < self.params.min_dt);
            }
        }
        Ok(true)
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The work of the steps so far: steps, particle-steps, CG iterations, stage times.
    pub fn work(&self) -> &Work {
        &self.work
    }

    /// The last step's report.
    pub fn last_step(&self) -> &StepInfo {
        &self.last
    }

    /// Number of fluid particles.
    pub fn fluid_count(&self) -> usize {
        self.particles.fluid_count()
    }

    /// Number of wall particles.
    pub fn wall_count(&self) -> usize {
        self.particles.positions.len() - self.particles.fluid_count()
    }

    /// Fluid positions (m), in the current (cell-sorted) order; see [`Self::ids`].
    pub fn positions(&self) -> &[Vector<D>] {
        self.particles.fluid_positions()
    }

    /// Wall positions (m) at the current time.
    pub fn wall_positions(&self) -> &[Vector<D>] {
        self.particles.wall_positions()
    }

    /// Body of each wall particle (same order as [`Self::wall_positions`]).
    pub fn wall_bodies(&self) -> impl Iterator<Item = usize> + '_ {
        self.particles.walls.body.iter().map(|&b| b as usize)
    }

    /// Kind of each particle, fluid first.
    pub fn kinds(&self) -> impl Iterator<Item = ParticleKind> + '_ {
        std::iter::repeat_n(ParticleKind::Fluid, self.particles.fluid_count())
            .chain(self.particles.walls.body.iter().map(|&b| ParticleKind::Wall(b as usize)))
    }

    /// Fluid velocities (m/s).
    pub fn velocities(&self) -> &[Vector<D>] {
        &self.particles.fluid.velocities
    }

    /// Fluid pressures (Pa) of the last step.
    pub fn pressures(&self) -> &[f64] {
        &self.particles.fluid.pressure
    }

    /// Effective viscosities (Pa s) used in the last step.
    pub fn viscosities(&self) -> &[f64] {
        &self.particles.fluid.viscosity
    }

    /// Free-surface flags of the last step.
    pub fn free_surface(&self) -> &[bool] {
        &self.particles.fluid.surface
    }

    /// Original (scene) index of each fluid particle, which survives the reordering.
    pub fn ids(&self) -> &[u32] {
        &self.particles.fluid.ids
    }

    /// The parameters.
    pub fn params(&self) -> &Params<D> {
        &self.params
    }

    /// The scene (geometry, bodies, fluid).
    pub fn scene(&self) -> &Scene<D> {
        &self.scene
    }

    /// The kernel.
    pub fn kernel(&self) -> &Wendland<D> {
        &self.kernel
    }

    /// Relative change of the fluid volume since t = 0, measured now (see
    /// `Simulation::volume_from`: kernel volumes of the bulk, nominal volumes at the surface).
    pub fn volume_error(&self) -> Result<f64> {
        Ok(self.measure_volume()? / self.initial_volume - 1.0)
    }

    /// The volume error at the start of the last step (0 before the first), which the step
    /// measured on its own neighbourhoods: free, where [`Simulation::volume_error`] builds a
    /// neighbour list of its own (on the 16.7 mm L-box, measured every 5 ms, that was a fifth
    /// of the run's wall time). It lags the state by one step.
    pub fn last_volume_error(&self) -> f64 {
        self.last.volume_error
    }

    /// Kinetic energy of the fluid (J, or J/m in 2D).
    pub fn kinetic_energy(&self) -> f64 {
        let mass = self.scene.fluid.density * self.volume;
        0.5 * mass
            * sum_over(self.particles.fluid_count(), |i| {
                self.particles.fluid.velocities[i].norm_squared()
            })
    }

    /// Largest fluid speed (m/s).
    pub fn max_speed(&self) -> f64 {
        self.particles.fluid.velocities.par_iter().map(|v| v.norm()).reduce(|| 0.0, f64::max)
    }

    /// Position of the flow front along `axis`: the largest coordinate reached by a fluid
    /// particle that belongs to the body of fluid (at least 40 % of a complete neighbourhood
    /// of fluid within its support, so isolated splashes do not count), plus r0/2 (the edge of
    /// the particle's volume).
    pub fn front_position(&self, axis: usize) -> Result<f64> {
        let geometry = self.spare.with(|list| -> Result<_> {
            self.build_neighbours_into(list)?;
            Ok(self.geometry(list))
        })?;
        let limit = 0.4 * self.reference_number_density;
        let front = (0..self.particles.fluid_count())
            .filter(|&i| geometry.fluid_number_density[i] >= limit)
            .map(|i| self.particles.positions[i][axis])
            .fold(f64::NEG_INFINITY, f64::max);
        Ok(front + 0.5 * self.scene.spacing)
    }

    /// Height of the fluid above the point `x` of axis `along`: the largest coordinate along
    /// `up` of the fluid particles within `band` of `x` (measured along `along`), plus r0/2
    /// (the top of the particle's volume); `None` where no particle is in the band. Used to
    /// measure a slump's profile against the lubrication solution.
    pub fn surface_height(&self, along: usize, up: usize, x: f64, band: f64) -> Option<f64> {
        self.positions()
            .iter()
            .filter(|p| (p[along] - x).abs() < band)
            .map(|p| p[up])
            .reduce(f64::max)
            .map(|top| top + 0.5 * self.scene.spacing)
    }

    /// Wall pressures (Pa) by the kernel-averaged Adami extrapolation, for output.
    pub fn wall_pressures(&self) -> Result<Vec<f64>> {
        let support = self.kernel.support();
        let grid = CellGrid::build(
            &self.particles.positions,
            0..self.particles.fluid_count(),
            support,
            &self.scene.periodicity,
        )?;
        let n = self.particles.fluid_count();
        let pairs: Vec<Vec<(f64, Vector<D>, f64)>> = self.particles.positions[n..]
            .par_iter()
            .map(|xw| {
                let mut found = Vec::new();
                grid.for_each_candidate(xw, |f| {
                    let r = self.scene.periodicity.difference(xw, &self.particles.positions[f]);
                    let distance = r.norm();
                    if distance < support {
                        found.push((
                            self.particles.fluid.pressure[f],
                            r,
                            self.kernel.value(distance),
                        ));
                    }
                });
                found
            })
            .collect();
        let dt = self.last.dt.max(1e-6);
        let bodies = self.body_states(dt);
        let g: Vec<Vector<D>> = self
            .particles
            .walls
            .body
            .iter()
            .map(|&b| bodies[b as usize].gravity_minus_acceleration)
            .collect();
        Ok(super::boundary::adami_wall_pressures(&pairs, self.scene.fluid.density, &g))
    }

    /// Bytes of particle state and per-step neighbour data (an estimate of the working set).
    pub fn memory_bytes(&self) -> Result<usize> {
        let (list_bytes, grid_bytes) = self.spare.with(|list| -> Result<_> {
            let grid = self.build_neighbours_into(list)?;
            Ok((list.memory_bytes(), grid.memory_bytes()))
        })?;
        let n = self.particles.fluid_count();
        let per_fluid = 8 * (2 * D + 4) + 8 * (D * D + 2 * D + 4);
        let walls = self.particles.positions.len() - n;
        Ok(list_bytes + grid_bytes + n * per_fluid + walls * (8 * (2 * D + 1) + 2))
    }
}
