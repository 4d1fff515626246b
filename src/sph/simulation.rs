//! The time integration: one projection step (thesis §3.8) and its bookkeeping.
//!
//! A step from `t_n` to `t_n+1`:
//! 1. neighbour search on `x_n` (fluid cell grid rebuilt; fixed walls binned once; moving
//!    walls rebinned), fluid arrays reordered by cell every `reorder_interval` steps;
//! 2. kernel sums: number density, Bonet-Lok matrices, free-surface flags;
//! 3. `dt` from the CFL and body-force limits;
//! 4. predictor: effective viscosity from the strain rate of `v_n` (Picard), implicit viscous
//!    solve for `v*` (Eq. 3.19 made implicit);
//! 5. pressure Poisson equation (Eq. 3.23) with p = 0 on the free surface;
//! 6. corrector `v_n+1 = v* - dt grad p / rho` (Eq. 3.24), `x_n+1 = x_n + dt v_n+1` (Eq. 3.25)
//!    plus the shifting displacement; walls moved to their prescribed positions at `t_n+1`;
//! 7. validity checks: finite state, particles inside the domain, solvers converged. A
//!    failure is an `Err` and the simulation keeps the last valid state.

use super::boundary::{BodyState, Walls};
use super::correction::{self, LocalGeometry};
use super::free_surface;
use super::kernel::Wendland;
use super::linear_solver::{SolveReport, sum_over};
use super::neighbours::{CellGrid, NeighbourList};
use super::scene::Scene;
use super::{
    DensityCorrection, Params, StepInfo, Timings, Vector, pressure, shifting, timestep, viscosity,
};
use crate::error::check;
use crate::{Error, Result};
use rayon::prelude::*;
use std::time::Instant;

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
    scene: Scene<D>,
    params: Params<D>,
    kernel: Wendland<D>,
    volume: f64,
    reference_number_density: f64,
    time: f64,
    steps: u64,
    fluid_count: usize,
    moving_first: usize,
    /// Fluid then fixed walls then moving walls.
    positions: Vec<Vector<D>>,
    velocities: Vec<Vector<D>>,
    pressure: Vec<f64>,
    pressure_gradient: Vec<Vector<D>>,
    viscosity: Vec<f64>,
    surface: Vec<bool>,
    ids: Vec<u32>,
    wall_rest: Vec<Vector<D>>,
    wall_body: Vec<u16>,
    wall_normal: Vec<Vector<D>>,
    wall_depth: Vec<f64>,
    fixed_grid: Option<CellGrid<D>>,
    initial_volume: f64,
    domain: (Vector<D>, Vector<D>),
    last: StepInfo,
    /// The last step's neighbour list, kept for its storage only.
    spare: Spare<D>,
}

/// Storage reused from step to step; never state (a clone starts empty, so a copy of a
/// simulation does not copy hundreds of MB of buffers).
#[derive(Default)]
struct Spare<const D: usize>(NeighbourList<D>);

impl<const D: usize> Clone for Spare<D> {
    fn clone(&self) -> Self {
        Spare(NeighbourList::default())
    }
}

impl<const D: usize> Simulation<D> {
    /// Builds a simulation from a scene; fails on invalid parameters or an empty scene.
    pub fn new(scene: Scene<D>, params: Params<D>) -> Result<Self> {
        params.validate()?;
        if scene.fluid_positions.is_empty() {
            return Err(Error::InvalidArgument("the scene holds no fluid particle".into()));
        }
        for x in scene.fluid_positions.iter().chain(scene.walls.iter().map(|w| &w.position)) {
            if !x.iter().all(|v| v.is_finite()) {
                return Err(Error::InvalidArgument("a particle position is not finite".into()));
            }
        }
        let spacing = scene.spacing;
        let kernel = Wendland::<D>::new(params.smoothing_ratio * spacing);
        let volume = spacing.powi(D as i32);
        // Walls sorted fixed first, then moving; fluid overlapping walls removed.
        let mut walls = scene.walls.clone();
        walls.sort_by_key(|w| !scene.bodies[w.body as usize].motion.is_fixed());
        let wall_positions: Vec<Vector<D>> = walls.iter().map(|w| w.position).collect();
        let mut fluid: Vec<(Vector<D>, Vector<D>)> = scene
            .fluid_positions
            .iter()
            .copied()
            .zip(scene.fluid_velocities.iter().copied())
            .collect();
        if !walls.is_empty() {
            let grid =
                CellGrid::build(&wall_positions, 0..walls.len(), spacing, &scene.periodicity)?;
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
        let fluid_count = fluid.len();
        let moving_first = fluid_count
            + walls.iter().filter(|w| scene.bodies[w.body as usize].motion.is_fixed()).count();
        let mut positions: Vec<Vector<D>> = fluid.iter().map(|f| f.0).collect();
        positions.extend(walls.iter().map(|w| w.position));
        let domain = match scene.domain {
            Some(d) => d,
            None => {
                let mut low = positions[0];
                let mut high = positions[0];
                for x in &positions {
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
        };
        let mut simulation = Simulation {
            reference_number_density: kernel.lattice_number_density(spacing),
            kernel,
            volume,
            time: 0.0,
            steps: 0,
            fluid_count,
            moving_first,
            velocities: fluid.iter().map(|f| f.1).collect(),
            pressure: vec![0.0; fluid_count],
            pressure_gradient: vec![params.gravity * scene.fluid.density; fluid_count],
            viscosity: vec![
                scene.fluid.rheology.max_viscosity().min(params.max_viscosity);
                fluid_count
            ],
            surface: vec![false; fluid_count],
            ids: (0..fluid_count as u32).collect(),
            wall_rest: walls.iter().map(|w| w.position).collect(),
            wall_body: walls.iter().map(|w| w.body).collect(),
            wall_normal: walls.iter().map(|w| w.normal).collect(),
            wall_depth: walls.iter().map(|w| w.depth).collect(),
            positions,
            fixed_grid: None,
            initial_volume: 0.0,
            domain,
            last: StepInfo::default(),
            spare: Spare::default(),
            scene,
            params,
        };
        simulation.check_inside_domain()?;
        if simulation.moving_first > fluid_count {
            let total = simulation.moving_first;
            // Reorder the fixed walls by cell once; they never move.
            let grid = CellGrid::build(
                &simulation.positions,
                fluid_count..total,
                simulation.kernel.support(),
                &simulation.scene.periodicity,
            )?;
            let order: Vec<usize> =
                grid.cell_order().iter().map(|&j| j as usize - fluid_count).collect();
            simulation.permute_walls(&order, fluid_count);
            simulation.fixed_grid = Some(CellGrid::build(
                &simulation.positions,
                fluid_count..total,
                simulation.kernel.support(),
                &simulation.scene.periodicity,
            )?);
        }
        simulation.initial_volume = simulation.measure_volume()?;
        Ok(simulation)
    }

    fn permute_walls(&mut self, order: &[usize], first: usize) {
        let w0 = first - self.fluid_count;
        let rest: Vec<Vector<D>> = order.iter().map(|&w| self.wall_rest[w0 + w]).collect();
        let body: Vec<u16> = order.iter().map(|&w| self.wall_body[w0 + w]).collect();
        let normal: Vec<Vector<D>> = order.iter().map(|&w| self.wall_normal[w0 + w]).collect();
        let depth: Vec<f64> = order.iter().map(|&w| self.wall_depth[w0 + w]).collect();
        let pos: Vec<Vector<D>> = order.iter().map(|&w| self.positions[first + w]).collect();
        for (k, _) in order.iter().enumerate() {
            self.wall_rest[w0 + k] = rest[k];
            self.wall_body[w0 + k] = body[k];
            self.wall_normal[w0 + k] = normal[k];
            self.wall_depth[w0 + k] = depth[k];
            self.positions[first + k] = pos[k];
        }
    }

    fn is_outside(&self, x: &Vector<D>) -> bool {
        let (low, high) = self.domain;
        (0..D).any(|d| {
            !x[d].is_finite()
                || (self.scene.periodicity.axes[d].is_none() && (x[d] < low[d] || x[d] > high[d]))
        })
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
                self.ids[i],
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

    /// Removes the fluid particles that splashed out over the top of the container
    /// (`Params::escape`); returns how many.
    fn remove_escaped(&mut self) -> Result<usize> {
        let Some(escape) = self.params.escape else {
            return Ok(0);
        };
        let keep: Vec<bool> =
            self.positions[..self.fluid_count].par_iter().map(|x| !escape.has_escaped(x)).collect();
        let removed = keep.iter().filter(|&&k| !k).count();
        if removed == 0 {
            return Ok(0);
        }
        if removed == self.fluid_count {
            return Err(Error::OutOfRange(format!(
                "every fluid particle has left the domain by t = {:.6} s",
                self.time
            )));
        }
        let n = self.fluid_count;
        let kept: Vec<usize> = (0..n).filter(|&i| keep[i]).collect();
        let mut positions: Vec<Vector<D>> = kept.iter().map(|&i| self.positions[i]).collect();
        positions.extend_from_slice(&self.positions[n..]);
        self.positions = positions;
        self.velocities = kept.iter().map(|&i| self.velocities[i]).collect();
        self.pressure = kept.iter().map(|&i| self.pressure[i]).collect();
        self.pressure_gradient = kept.iter().map(|&i| self.pressure_gradient[i]).collect();
        self.viscosity = kept.iter().map(|&i| self.viscosity[i]).collect();
        self.surface = kept.iter().map(|&i| self.surface[i]).collect();
        self.ids = kept.iter().map(|&i| self.ids[i]).collect();
        self.set_fluid_count(kept.len())?;
        Ok(removed)
    }

    /// Moves the fluid/wall boundary of the particle arrays to `count` fluid particles (the
    /// arrays already hold them) and rebins the fixed walls, whose global indices moved.
    pub(crate) fn set_fluid_count(&mut self, count: usize) -> Result<()> {
        let fixed = self.moving_first - self.fluid_count;
        self.fluid_count = count;
        self.moving_first = count + fixed;
        if self.fixed_grid.is_some() {
            self.fixed_grid = Some(CellGrid::build(
                &self.positions,
                count..self.moving_first,
                self.kernel.support(),
                &self.scene.periodicity,
            )?);
        }
        Ok(())
    }

    /// Fluid particles removed because they splashed out of the container (`Params::escape`).
    pub fn escaped(&self) -> usize {
        self.scene.fluid_count() - self.fluid_count
    }

    fn check_inside_domain(&self) -> Result<()> {
        let (low, high) = self.domain;
        let outside =
            self.positions[..self.fluid_count].par_iter().position_first(|x| self.is_outside(x));
        if let Some(i) = outside {
            return Err(Error::NotConverged(format!(
                "fluid particle {} is at {:?}, outside the domain {:?} - {:?} at t = {:.6} s: the \
                 state is invalid (unstable run or an open domain too small)",
                self.ids[i],
                self.positions[i].as_slice(),
                low.as_slice(),
                high.as_slice(),
                self.time
            )));
        }
        Ok(())
    }

    fn build_neighbours(&self) -> Result<(NeighbourList<D>, CellGrid<D>)> {
        let mut list = NeighbourList::default();
        let grid = self.build_neighbours_into(&mut list)?;
        Ok((list, grid))
    }

    /// The lattice every per-step grid is cut on: the fixed walls' grid, which depends on
    /// the scene alone (so a restored state bins exactly as the original run), or none
    /// (each grid from its particles' lower bound) in a scene without fixed walls.
    fn grid_anchor(&self) -> Option<[f64; D]> {
        self.fixed_grid.as_ref().map(|g| *g.origin())
    }

    fn build_neighbours_into(&self, list: &mut NeighbourList<D>) -> Result<CellGrid<D>> {
        let support = self.kernel.support();
        let periodicity = &self.scene.periodicity;
        let anchor = self.grid_anchor();
        let fluid = CellGrid::build_aligned(
            &self.positions,
            0..self.fluid_count,
            support,
            periodicity,
            anchor.as_ref(),
        )?;
        let moving = if self.moving_first < self.positions.len() {
            Some(CellGrid::build_aligned(
                &self.positions,
                self.moving_first..self.positions.len(),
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
        list.rebuild(
            &self.positions,
            self.fluid_count,
            &grids,
            &self.kernel,
            self.volume,
            periodicity,
        );
        Ok(fluid)
    }

    fn geometry(&self, list: &NeighbourList<D>) -> LocalGeometry<D> {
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
    fn volume_from(&self, geometry: &LocalGeometry<D>, region: &[bool]) -> f64 {
        let theta0 = self.reference_number_density;
        self.volume
            * sum_over(self.fluid_count, |i| {
                if region[i] { 1.0 } else { theta0 / geometry.number_density[i] }
            })
    }

    fn measure_volume(&self) -> Result<f64> {
        let (list, _) = self.build_neighbours()?;
        let geometry = self.geometry(&list);
        let (_, region) = free_surface::classify_with_density(
            &list,
            &geometry.position_divergence,
            self.params.free_surface_threshold,
            &geometry.number_density,
            self.reference_number_density,
        );
        Ok(self.volume_from(&geometry, &region))
    }

    fn reorder_fluid(&mut self, grid: &CellGrid<D>) {
        let order: Vec<usize> = grid.cell_order().iter().map(|&j| j as usize).collect();
        let n = self.fluid_count;
        let positions: Vec<Vector<D>> = order.iter().map(|&i| self.positions[i]).collect();
        self.positions[..n].copy_from_slice(&positions);
        self.velocities = order.iter().map(|&i| self.velocities[i]).collect();
        self.pressure = order.iter().map(|&i| self.pressure[i]).collect();
        self.pressure_gradient = order.iter().map(|&i| self.pressure_gradient[i]).collect();
        self.viscosity = order.iter().map(|&i| self.viscosity[i]).collect();
        self.surface = order.iter().map(|&i| self.surface[i]).collect();
        self.ids = order.iter().map(|&i| self.ids[i]).collect();
    }

    fn body_states(&self, dt: f64) -> Vec<BodyState<D>> {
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

    /// The fastest interacting and free-flying fluid particles ([`timestep::Speeds`]).
    ///
    /// Free flight: no neighbour within the support. A particle whose only neighbours are
    /// the particles of one flat wall (every normal the same) also flies freely along it:
    /// the wall's kernel sums do not change as it slides, so the CFL condition applies to its
    /// speed across the wall only, and its speed along it to the free-flight distance. This
    /// is the spray that skates up a wall after a corner jet (docs/BENCHMARKS.md).
    fn step_speeds(&self, list: &NeighbourList<D>) -> timestep::Speeds {
        if !self.params.free_flight_step {
            let max = self.velocities.par_iter().map(|v| v.norm()).reduce(|| 0.0, f64::max);
            return timestep::Speeds { interacting: max, free: 0.0 };
        }
        // Only a water-like particle qualifies: its viscous number at its own CFL step,
        // `mu dt / (rho r0^2)`, below 1e-3. A viscous or yield-stress particle alone on a
        // floor (the tip of an L-box flow) is braked by the wall, and that braking needs the
        // CFL step: without this restriction the 3D L-box's t400 at 16.7 mm moved by 4 %
        // (docs/BENCHMARKS.md).
        let spacing = self.scene.spacing;
        let rho_r0 = self.scene.fluid.density * spacing;
        let cfl = self.params.cfl;
        let inviscid = |i: usize, speed: f64| self.viscosity[i] * cfl < 1e-3 * rho_r0 * speed;
        let first = self.fluid_count;
        let body_velocity: Vec<Vector<D>> =
            self.scene.bodies.iter().map(|b| b.motion.velocity(self.time)).collect();
        let (interacting, free) = self
            .velocities
            .par_iter()
            .enumerate()
            .map(|(i, v)| {
                let speed = v.norm();
                if !list.fluid_pairs(i).is_empty() || !inviscid(i, speed) {
                    return (speed, 0.0);
                }
                let walls = list.wall_pairs(i);
                if walls.is_empty() {
                    return (0.0, speed);
                }
                let w0 = list.index[walls.start] as usize - first;
                let (normal, body) = (self.wall_normal[w0], self.wall_body[w0]);
                let flat = list.index[walls].iter().all(|&j| {
                    let w = j as usize - first;
                    self.wall_body[w] == body && self.wall_normal[w].dot(&normal) > 1.0 - 1e-9
                });
                if flat {
                    let across = (v - body_velocity[body as usize]).dot(&normal).abs();
                    (across, speed)
                } else {
                    (speed, 0.0)
                }
            })
            .reduce(|| (0.0, 0.0), |a, b| (a.0.max(b.0), a.1.max(b.1)));
        timestep::Speeds { interacting, free }
    }

    /// Advances one step of at most `max_dt` seconds.
    fn step_limited(&mut self, max_dt: f64) -> Result<StepInfo> {
        let start = Instant::now();
        let mut timings = Timings::default();
        if self.params.reorder_interval > 0
            && self.steps.is_multiple_of(self.params.reorder_interval as u64)
        {
            let grid = CellGrid::build_aligned(
                &self.positions,
                0..self.fluid_count,
                self.kernel.support(),
                &self.scene.periodicity,
                self.grid_anchor().as_ref(),
            )?;
            self.reorder_fluid(&grid);
        }
        let mut list = std::mem::take(&mut self.spare.0);
        self.build_neighbours_into(&mut list)?;
        let mut geometry = self.geometry(&list);
        let (surface, region) = free_surface::classify_with_density(
            &list,
            &geometry.position_divergence,
            self.params.free_surface_threshold,
            &geometry.number_density,
            self.reference_number_density,
        );
        // A surface particle is corrected only where its neighbourhood is at least as
        // complete as a flat surface's; in a spray of a few particles B would amplify the
        // gradient of the bulk pressure behind it and eject the particle.
        let surface_limit = self.params.surface_correction_min_determinant;
        geometry.correction.par_iter_mut().zip(&surface).zip(&geometry.determinant).for_each(
            |((b, &s), &det)| {
                if s && det < surface_limit {
                    *b = super::Matrix::<D>::identity();
                }
            },
        );
        let volume_now = self.volume_from(&geometry, &region);
        timings.neighbours = start.elapsed().as_secs_f64();

        // Time step.
        let mut speeds = self.step_speeds(&list);
        let max_fluid_speed = speeds.interacting.max(speeds.free);
        let max_wall_speed = self
            .scene
            .bodies
            .iter()
            .map(|b| {
                b.motion.velocity(self.time).norm().max(b.motion.velocity(self.time + 1e-9).norm())
            })
            .fold(0.0, f64::max);
        let limits = timestep::Limits {
            cfl: self.params.cfl,
            force_number: self.params.force_number,
            max_dt: self.params.max_dt,
        };
        speeds.interacting = speeds.interacting.max(max_wall_speed);
        let mut dt = timestep::choose(
            &limits,
            self.scene.spacing,
            self.kernel.h,
            self.kernel.support(),
            speeds,
            self.params.gravity.norm(),
        );
        // Land on the requested end time by splitting the remainder evenly, never with a
        // sliver of a step (the pressure source scales with 1/dt).
        if max_dt < 2.0 * dt {
            dt = max_dt / (max_dt / dt - 1e-9).ceil().max(1.0);
        }
        if dt.is_nan() || dt < self.params.min_dt {
            return Err(Error::NotConverged(format!(
                "time step {dt:e} s fell below the minimum {:e} s at t = {:.6} s (maximum speed \
                 {max_fluid_speed:.3e} m/s): the flow is unstable",
                self.params.min_dt, self.time
            )));
        }
        let bodies = self.body_states(dt);
        let walls = Walls {
            first: self.fluid_count,
            body: &self.wall_body,
            normal: &self.wall_normal,
            depth: &self.wall_depth,
            bodies: &bodies,
        };
        let density = self.scene.fluid.density;

        // Predictor: implicit viscosity.
        let clock = Instant::now();
        let mu = match self.scene.fluid.rheology.constant_viscosity() {
            Some(mu) => vec![mu.min(self.params.max_viscosity); self.fluid_count],
            None => {
                let shear = viscosity::shear_rates(
                    &list,
                    &geometry.correction,
                    &self.velocities,
                    &walls,
                    self.volume,
                    self.scene.spacing,
                    &self.viscosity,
                );
                viscosity::effective_viscosities(
                    &self.scene.fluid.rheology,
                    &shear,
                    self.params.max_viscosity,
                )
            }
        };
        // Incremental projection: the predictor already feels the pressure of step n, so the
        // implicit viscosity resists the pressure-driven motion in the same step. Without it
        // the pressure gradient is added after the viscous solve, undamped, and where
        // `mu dt / (rho r0^2)` is not small (a viscous current, a Bingham plug) the wall
        // layer slips and the fluid above a floor is lifted off it (docs/SPH.md, Projection).
        // The first step has no pressure of its own yet: it is projected once without the
        // lagged gradient, and again with the pressure that gives.
        let incremental = self.params.incremental_pressure;
        let split_density = self.params.density_correction == DensityCorrection::Displacement
            && self.params.density_invariance > 0.0;
        let coarse_width = (self.params.pressure_coarse_cells > 0.0)
            .then_some(self.params.pressure_coarse_cells * self.scene.spacing);
        let bootstrap = incremental && self.steps == 0 && self.pressure.iter().all(|&p| p == 0.0);
        let mut lagged_pressure = self.pressure.clone();
        let mut passes = if bootstrap { 2 } else { 1 };
        timings.viscosity = clock.elapsed().as_secs_f64();
        let (velocity_star, pressure, viscous_report, pressure_report) = loop {
            let clock = Instant::now();
            let lagged_pressure_gradient = if incremental {
                pressure::gradient(
                    &list,
                    &geometry.correction,
                    &lagged_pressure,
                    &walls,
                    density,
                    self.volume,
                )
            } else {
                vec![Vector::<D>::zeros(); self.fluid_count]
            };
            let acceleration: Vec<Vector<D>> = lagged_pressure_gradient
                .par_iter()
                .map(|g| self.params.gravity - g / density)
                .collect();
            let mut velocity_star: Vec<Vector<D>> =
                self.velocities.par_iter().zip(&acceleration).map(|(v, a)| v + a * dt).collect();
            let viscous_report = viscosity::solve(
                &viscosity::ViscousProblem {
                    list: &list,
                    viscosity: &mu,
                    velocity: &self.velocities,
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
            self.check_solver("viscous", &viscous_report)?;
            // The projection below solves for the whole pressure of step n+1, so the lagged
            // gradient is taken back out of v* (v_{n+1} = v* - dt/rho grad(p_{n+1} - p_n)).
            velocity_star
                .par_iter_mut()
                .zip(&lagged_pressure_gradient)
                .for_each(|(v, g)| *v += g * (dt / density));
            timings.viscosity += clock.elapsed().as_secs_f64();

            // Pressure.
            let clock = Instant::now();
            let mut pressure = lagged_pressure.clone();
            let problem = pressure::PressureProblem {
                list: &list,
                correction: &geometry.correction,
                number_density: &geometry.number_density,
                reference_number_density: self.reference_number_density,
                surface: &surface,
                surface_region: &region,
                velocity: &velocity_star,
                walls,
                density,
                volume: self.volume,
                dt,
                density_invariance: if split_density {
                    0.0
                } else {
                    self.params.density_invariance
                },
                relaxation_time: dt,
                previous_gradient: &self.pressure_gradient,
                mode: pressure::PressureMode::Projection,
                positions: &self.positions[..self.fluid_count],
                coarse_width,
                coarse_min_aggregates: self.params.pressure_coarse_min_aggregates,
            };
            let pressure_report = pressure::solve(
                &problem,
                &mut pressure,
                self.params.pressure_tolerance,
                self.params.pressure_max_iterations,
            );
            self.check_solver("pressure", &pressure_report)?;
            timings.pressure += clock.elapsed().as_secs_f64();
            passes -= 1;
            if passes == 0 {
                break (velocity_star, pressure, viscous_report, pressure_report);
            }
            lagged_pressure = pressure;
        };
        let clock = Instant::now();
        let gradient = pressure::gradient(
            &list,
            &geometry.correction,
            &pressure,
            &walls,
            density,
            self.volume,
        );
        let (density_displacement, density_report) = if split_density {
            // Cold start: the potential is not part of the saved state, and a warm start
            // from it would make a restored run differ from the original in the last bits.
            let mut potential = vec![0.0; self.fluid_count];
            let problem = pressure::PressureProblem {
                list: &list,
                correction: &geometry.correction,
                number_density: &geometry.number_density,
                reference_number_density: self.reference_number_density,
                surface: &surface,
                surface_region: &region,
                velocity: &velocity_star,
                walls,
                density,
                volume: self.volume,
                dt,
                density_invariance: self.params.density_invariance,
                relaxation_time: dt,
                previous_gradient: &self.pressure_gradient,
                mode: pressure::PressureMode::DensityCorrection,
                positions: &self.positions[..self.fluid_count],
                coarse_width,
                coarse_min_aggregates: self.params.pressure_coarse_min_aggregates,
            };
            let report = pressure::solve(
                &problem,
                &mut potential,
                self.params.density_correction_tolerance,
                self.params.pressure_max_iterations,
            );
            self.check_solver("density-correction", &report)?;
            let displacement = pressure::displacement(
                &list,
                &geometry.correction,
                &potential,
                density,
                self.volume,
                dt,
                self.params.max_shift * self.scene.spacing,
            );
            (Some(displacement), Some(report))
        } else {
            (None, None)
        };
        timings.pressure += clock.elapsed().as_secs_f64();

        // Corrector, shifting, move.
        let clock = Instant::now();
        let mut velocities: Vec<Vector<D>> =
            velocity_star.par_iter().zip(&gradient).map(|(v, g)| v - g * (dt / density)).collect();
        let shifts = shifting::displacements(
            &geometry.concentration_gradient,
            &velocities,
            &region,
            self.params.shifting_coefficient,
            self.kernel.h,
            dt,
            self.scene.spacing,
            self.params.max_shift,
        );
        let mut positions: Vec<Vector<D>> = self.positions[..self.fluid_count]
            .par_iter()
            .zip(&velocities)
            .zip(&shifts)
            .enumerate()
            .map(|(i, ((x, v), s))| {
                let mut x = x + v * dt + s;
                if let Some(d) = &density_displacement {
                    x += d[i];
                }
                self.scene.periodicity.wrap(&mut x);
                x
            })
            .collect();
        shifting::separate_close_pairs(
            &list,
            &self.scene.periodicity,
            &mut positions,
            &mut velocities,
            self.scene.spacing,
        );
        let contacts = super::boundary::prevent_penetration(
            &list,
            &self.positions[..self.fluid_count],
            &mut positions,
            &mut velocities,
            &walls,
            &self.positions[self.fluid_count..],
            dt,
            self.scene.spacing,
        );
        if self.scene.periodicity.mirror.is_some() {
            positions.par_iter_mut().zip(velocities.par_iter_mut()).for_each(|(x, v)| {
                self.scene.periodicity.reflect_back(x, v);
            });
        }
        if let Some(bad) = velocities.iter().position(|v| !v.iter().all(|c| c.is_finite())) {
            return Err(Error::NotConverged(format!(
                "fluid particle {} has a non-finite velocity at t = {:.6} s: the state is invalid",
                self.ids[bad], self.time
            )));
        }
        // Everything that can refuse the step is decided before anything is committed, so that
        // a refused step leaves the state exactly as it was (a retry, or a master rolling back,
        // sees the same particles).
        self.check_candidates(&positions, dt)?;
        // Commit.
        self.spare.0 = list;
        self.positions[..self.fluid_count].copy_from_slice(&positions);
        self.velocities = velocities;
        self.pressure = pressure;
        self.viscosity = mu;
        self.surface = surface;
        self.time += dt;
        self.steps += 1;
        self.move_walls();
        self.remove_escaped()?;
        timings.other = clock.elapsed().as_secs_f64();
        timings.total = start.elapsed().as_secs_f64();
        let info = StepInfo {
            step: self.steps,
            time: self.time,
            dt,
            max_speed: max_fluid_speed,
            viscosity: viscous_report,
            pressure: pressure_report,
            density_correction: density_report.unwrap_or_default(),
            surface_particles: self.surface.iter().filter(|&&s| s).count(),
            wall_contacts: contacts,
            volume_error: volume_now / self.initial_volume - 1.0,
            timings,
        };
        self.last = info;
        Ok(info)
    }

    fn check_solver(&self, name: &str, report: &SolveReport) -> Result<()> {
        if report.converged || report.relative_residual <= self.params.accept_residual {
            Ok(())
        } else {
            Err(Error::NotConverged(format!(
                "the {name} solve stopped at relative residual {:.3e} after {} iterations at t = \
                 {:.6} s (tolerance {:.1e}, accepted up to {:.1e})",
                report.relative_residual,
                report.iterations,
                self.time,
                if name == "pressure" {
                    self.params.pressure_tolerance
                } else {
                    self.params.viscosity_tolerance
                },
                self.params.accept_residual
            )))
        }
    }

    fn move_walls(&mut self) {
        let first = self.moving_first;
        let n = self.fluid_count;
        let time = self.time;
        let bodies = &self.scene.bodies;
        let displacements: Vec<Vector<D>> =
            bodies.iter().map(|b| b.motion.displacement(time)).collect();
        let rest = &self.wall_rest[first - n..];
        let body = &self.wall_body[first - n..];
        self.positions[first..]
            .par_iter_mut()
            .zip(rest)
            .zip(body)
            .for_each(|((x, r), &b)| *x = r + displacements[b as usize]);
    }

    /// Advances one adaptive step.
    pub fn step(&mut self) -> Result<StepInfo> {
        self.step_limited(f64::INFINITY)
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
            let info = self.step_limited(limit)?;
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

    /// The last step's report.
    pub fn last_step(&self) -> &StepInfo {
        &self.last
    }

    /// Number of fluid particles.
    pub fn fluid_count(&self) -> usize {
        self.fluid_count
    }

    /// Number of wall particles.
    pub fn wall_count(&self) -> usize {
        self.positions.len() - self.fluid_count
    }

    /// Fluid positions (m), in the current (cell-sorted) order; see [`Self::ids`].
    pub fn positions(&self) -> &[Vector<D>] {
        &self.positions[..self.fluid_count]
    }

    /// Wall positions (m) at the current time.
    pub fn wall_positions(&self) -> &[Vector<D>] {
        &self.positions[self.fluid_count..]
    }

    /// Body of each wall particle (same order as [`Self::wall_positions`]).
    pub fn wall_bodies(&self) -> impl Iterator<Item = usize> + '_ {
        self.wall_body.iter().map(|&b| b as usize)
    }

    /// Kind of each particle, fluid first.
    pub fn kinds(&self) -> impl Iterator<Item = ParticleKind> + '_ {
        std::iter::repeat_n(ParticleKind::Fluid, self.fluid_count)
            .chain(self.wall_body.iter().map(|&b| ParticleKind::Wall(b as usize)))
    }

    /// Fluid velocities (m/s).
    pub fn velocities(&self) -> &[Vector<D>] {
        &self.velocities
    }

    /// Fluid pressures (Pa) of the last step.
    pub fn pressures(&self) -> &[f64] {
        &self.pressure
    }

    /// Effective viscosities (Pa s) used in the last step.
    pub fn viscosities(&self) -> &[f64] {
        &self.viscosity
    }

    /// Free-surface flags of the last step.
    pub fn free_surface(&self) -> &[bool] {
        &self.surface
    }

    /// Original (scene) index of each fluid particle, which survives the reordering.
    pub fn ids(&self) -> &[u32] {
        &self.ids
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

    /// Kinetic energy of the fluid (J, or J/m in 2D).
    pub fn kinetic_energy(&self) -> f64 {
        let mass = self.scene.fluid.density * self.volume;
        0.5 * mass * sum_over(self.fluid_count, |i| self.velocities[i].norm_squared())
    }

    /// Largest fluid speed (m/s).
    pub fn max_speed(&self) -> f64 {
        self.velocities.par_iter().map(|v| v.norm()).reduce(|| 0.0, f64::max)
    }

    /// Position of the flow front along `axis`: the largest coordinate reached by a fluid
    /// particle that belongs to the body of fluid (at least 40 % of a complete neighbourhood
    /// of fluid within its support, so isolated splashes do not count), plus r0/2 (the edge of
    /// the particle's volume).
    pub fn front_position(&self, axis: usize) -> Result<f64> {
        let (list, _) = self.build_neighbours()?;
        let geometry = self.geometry(&list);
        let limit = 0.4 * self.reference_number_density;
        let front = (0..self.fluid_count)
            .filter(|&i| geometry.fluid_number_density[i] >= limit)
            .map(|i| self.positions[i][axis])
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
            &self.positions,
            0..self.fluid_count,
            support,
            &self.scene.periodicity,
        )?;
        let n = self.fluid_count;
        let pairs: Vec<Vec<(f64, Vector<D>, f64)>> = self.positions[n..]
            .par_iter()
            .map(|xw| {
                let mut found = Vec::new();
                grid.for_each_candidate(xw, |f| {
                    let r = self.scene.periodicity.difference(xw, &self.positions[f]);
                    let distance = r.norm();
                    if distance < support {
                        found.push((self.pressure[f], r, self.kernel.value(distance)));
                    }
                });
                found
            })
            .collect();
        let dt = self.last.dt.max(1e-6);
        let bodies = self.body_states(dt);
        let g: Vec<Vector<D>> =
            self.wall_body.iter().map(|&b| bodies[b as usize].gravity_minus_acceleration).collect();
        Ok(super::boundary::adami_wall_pressures(&pairs, self.scene.fluid.density, &g))
    }

    /// Bytes of particle state and per-step neighbour data (an estimate of the working set).
    pub fn memory_bytes(&self) -> Result<usize> {
        let (list, grid) = self.build_neighbours()?;
        let n = self.fluid_count;
        let per_fluid = 8 * (3 * D + 4) + 8 * (D * D + 2 * D + 4);
        let walls = self.positions.len() - n;
        Ok(list.memory_bytes()
            + grid.memory_bytes()
            + n * per_fluid
            + walls * (8 * (2 * D + 1) + 2))
    }
}
