//! The time integration: one projection step (thesis §3.8) as a list of named stages, each
//! with its timer ([`Timings`]).
//!
//! A step from `t_n` to `t_n+1`:
//! 1. [`neighbour_phase`]: fluid arrays reordered by cell every `reorder_interval` steps,
//!    neighbour search on `x_n` (fluid cell grid rebuilt; fixed walls binned once; moving
//!    walls rebinned), kernel sums (number density, Bonet-Lok matrices), free-surface flags,
//!    the surface-correction limit, the fluid volume;
//! 2. [`time_step`]: `dt` from the CFL and body-force limits;
//! 3. [`predictor`]: effective viscosity from the strain rate of `v_n` (Picard), implicit
//!    viscous solve for `v*` (Eq. 3.19 made implicit);
//! 4. [`projection`]: pressure Poisson equation (Eq. 3.23) with p = 0 on the free surface,
//!    incremental or not, with the bootstrap second pass of the first incremental step;
//! 5. [`density_correction`]: the density-invariance displacement, where it is not part of
//!    the projection's source;
//! 6. [`advection`]: corrector `v_n+1 = v* - dt grad p / rho` (Eq. 3.24),
//!    `x_n+1 = x_n + dt v_n+1` (Eq. 3.25) plus the shifting displacement, the close-pair and
//!    wall-penetration guards, validity checks (finite state, particles inside the domain);
//!    then the commit, walls moved to their prescribed positions at `t_n+1`, escaped particles
//!    removed. A failure is an `Err` and the simulation keeps the last valid state: nothing
//!    is committed before every check has passed.

mod advection;
mod density_correction;
mod neighbour_phase;
mod predictor;
mod projection;
mod time_step;

use super::boundary::Walls;
use super::linear_solver::SolveReport;
use super::{Simulation, StepInfo, Timings, pressure};
use crate::{Error, Result};
use std::time::Instant;

impl<const D: usize> Simulation<D> {
    /// Advances one step of at most `max_dt` seconds.
    pub(super) fn step_limited(&mut self, max_dt: f64) -> Result<StepInfo> {
        let start = Instant::now();
        let mut timings = Timings::default();
        let near = self.neighbour_phase()?;
        timings.neighbours = start.elapsed().as_secs_f64();

        let clock = Instant::now();
        let size = self.time_step(&near.list, max_dt)?;
        let dt = size.dt;
        let walls = self.walls(&size.bodies);
        timings.time_step = clock.elapsed().as_secs_f64();

        let clock = Instant::now();
        let viscosity = self.effective_viscosity(&near, walls);
        timings.viscosity = clock.elapsed().as_secs_f64();
        let projected = self.project(&near, &viscosity, walls, dt, &mut timings)?;

        let clock = Instant::now();
        let gradient = pressure::gradient(
            &near.list,
            &near.geometry.correction,
            &projected.pressure,
            &walls,
            self.scene.fluid.density,
            self.volume,
        );
        let density_correction =
            self.density_correction(&near, &projected.velocity_star, walls, dt)?;
        timings.pressure += clock.elapsed().as_secs_f64();

        let clock = Instant::now();
        let moved =
            self.advect(&near, &projected, &gradient, density_correction.as_ref(), walls, dt)?;
        let contacts = moved.contacts;
        let volume_error = near.volume / self.initial_volume - 1.0;
        self.commit(near, moved, projected.pressure, viscosity, dt)?;
        timings.other = clock.elapsed().as_secs_f64();
        timings.total = start.elapsed().as_secs_f64();

        let info = StepInfo {
            step: self.steps,
            time: self.time,
            dt,
            max_speed: size.max_fluid_speed,
            viscosity: projected.viscous_report,
            pressure: projected.pressure_report,
            density_correction: density_correction.map(|d| d.report).unwrap_or_default(),
            // Counted after the escape removal, on the particles that are left.
            surface_particles: self.particles.fluid.surface.iter().filter(|&&s| s).count(),
            wall_contacts: contacts,
            volume_error,
            timings,
        };
        self.last = info;
        self.work.record(&info, self.particles.fluid_count());
        Ok(info)
    }

    /// The wall particles as the solves see them, with the bodies' states over the step.
    fn walls<'a>(&'a self, bodies: &'a [super::boundary::BodyState<D>]) -> Walls<'a, D> {
        let walls = &self.particles.walls;
        Walls {
            first: self.particles.fluid_count(),
            body: &walls.body,
            normal: &walls.normal,
            depth: &walls.depth,
            bodies,
        }
    }

    /// Accepts a solve that converged, or stopped within `Params::accept_residual`; `tolerance`
    /// is the one it was asked for (for the message).
    fn check_solver(&self, name: &str, report: &SolveReport, tolerance: f64) -> Result<()> {
        if report.converged || report.relative_residual <= self.params.accept_residual {
            Ok(())
        } else {
            Err(Error::NotConverged(format!(
                "the {name} solve stopped at relative residual {:.3e} after {} iterations at t = \
                 {:.6} s (tolerance {tolerance:.1e}, accepted up to {:.1e})",
                report.relative_residual, report.iterations, self.time, self.params.accept_residual
            )))
        }
    }
}
