//! Incompressible SPH for Bingham free-surface flow (thesis Chapter 3, §3.8, §7.3).
//!
//! A projection ISPH (Cummins & Rudman 1999, Shao & Lo 2003) in 2D and 3D, generic over the
//! dimension `D`:
//! - [`kernel`]: Wendland C2 (no pairing instability), [`correction`]: Bonet-Lok gradients;
//! - [`neighbours`]: uniform cell grid, counting sort, periodic reordering by cell;
//! - [`rheology`]: Newtonian, Bingham-Papanastasiou (Eq. 3.5), Herschel-Bulkley (Eq. 3.3);
//! - [`viscosity`]: implicit viscous predictor (CG, Picard viscosity) so that the plug
//!   viscosity `eta + m tau_y` does not limit the time step;
//! - [`pressure`]: pressure Poisson equation (Eq. 3.23) with p = 0 on the free surface
//!   ([`free_surface`]) and density-invariance feedback;
//! - [`boundary`]: dummy wall particles, moving bodies, Adami pressure, no-slip/slip/friction;
//! - [`shifting`], [`timestep`], [`linear_solver`], and [`scene`] builders;
//! - [`analytic`]: the closed-form answers the verification cases are measured against;
//! - [`simulation`]: the [`Simulation`] and its saved state ([`SphState`]); `particles`: its
//!   per-particle arrays, permuted and filtered as one; `step`: the step as a list of named
//!   stages (`neighbour_phase`, `time_step`, `predictor`, `projection`, `density_correction`,
//!   `advection`), each with its timer ([`Timings`]).
//!
//! ```
//! use scc::sph::{Params, Simulation, Vector, scene::{Fluid, cases}};
//! let scene = cases::hydrostatic_tank::<2>(0.2, 0.1, 0.02, Fluid::water()).unwrap();
//! let mut simulation = Simulation::new(scene, Params::default()).unwrap();
//! let info = simulation.advance_to(0.05, |_| {}).unwrap();
//! assert!(info.time > 0.049 && simulation.max_speed() < 0.05);
//! ```

pub mod analytic;
pub mod boundary;
pub mod coarse;
pub mod correction;
pub mod free_surface;
pub mod kernel;
pub mod linear_solver;
pub mod neighbours;
mod particles;
pub mod pressure;
pub mod rheology;
pub mod scene;
pub mod shifting;
pub mod simulation;
mod step;
pub mod timestep;
pub mod viscosity;

pub use boundary::{Body, Motion, WallCondition};
pub use linear_solver::SolveReport;
pub use rheology::Rheology;
pub use scene::{Fluid, Scene};
pub use simulation::{ParticleKind, Simulation, SphState};

use crate::error::check;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// A point or vector in `D` dimensions (m, m/s, ...).
pub type Vector<const D: usize> = nalgebra::SVector<f64, D>;
/// A `D x D` matrix.
pub type Matrix<const D: usize> = nalgebra::SMatrix<f64, D, D>;

/// Numerical parameters, with the defaults of [`Params::default`].
///
/// Deserialising fills the fields a source leaves out from the defaults, so a partial object
/// (`{"cfl": 0.4}`) is an override; a field it does not know is an error, so that a misspelt
/// name is not silently ignored. (`default = "..."`, not the bare `default`: serde's derive
/// cannot bound `Self: Default` on a const-generic type.)
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default = "Params::default", deny_unknown_fields)]
pub struct Params<const D: usize> {
    /// Body force per unit mass (m/s^2). Default: 9.81 down the last axis.
    pub gravity: Vector<D>,
    /// Smoothing length over spacing, `h / r0`. Default 1.5 in 2D (28 neighbours), 1.3 in 3D
    /// (74 neighbours): enough for the Wendland kernel's accuracy, small enough for speed.
    pub smoothing_ratio: f64,
    /// CFL number alpha_1 of Eq. 3.26. Default 0.25.
    pub cfl: f64,
    /// Body-force number: `dt <= c sqrt(h / |g|)`. Default 0.25.
    pub force_number: f64,
    /// Largest step (s). Default 0.01.
    pub max_dt: f64,
    /// A step below this (s) is a hard error. Default 1e-8.
    pub min_dt: f64,
    /// Relative residual of the pressure CG. Default 1e-6.
    pub pressure_tolerance: f64,
    /// Iteration cap of the pressure CG. Default 2000.
    pub pressure_max_iterations: usize,
    /// Relative residual of the viscous CG. Default 1e-6.
    pub viscosity_tolerance: f64,
    /// Iteration cap of the viscous CG. Default 2000.
    pub viscosity_max_iterations: usize,
    /// A solve that stops above its tolerance is accepted up to this residual, else the step
    /// fails. Default 1e-3.
    pub accept_residual: f64,
    /// Weight gamma of the density-invariance term of the pressure source. Default 0.05.
    pub density_invariance: f64,
    /// Where the density-invariance correction acts. Default [`DensityCorrection::Velocity`].
    pub density_correction: DensityCorrection,
    /// Relative residual of the density-correction CG ([`DensityCorrection::Displacement`]).
    /// Default 1e-2: the correction is a small displacement, and 1e-6 changed the fronts
    /// by < 0.1 % at four times the iterations (measured on 2D/3D water and Bingham dam
    /// breaks).
    pub density_correction_tolerance: f64,
    /// Divergence-of-position threshold of the free surface. Default 1.5 (2D), 2.4 (3D).
    pub free_surface_threshold: f64,
    /// Bonet-Lok correction is skipped where `det M` is below this. Default 0.3 (2D), 0.1
    /// (3D; a flat free surface has `det M` of about 0.5 in 2D, 0.2 in 3D).
    pub correction_min_determinant: f64,
    /// The same for free-surface particles (may be stricter). Default: as
    /// `correction_min_determinant` (a flat surface, `det M` about 0.25 in 2D, must stay
    /// corrected or its top layer rises).
    pub surface_correction_min_determinant: f64,
    /// Shifting coefficient A in `dr = -A h |v| dt grad C`. Default 2 (Skillen et al. 2013).
    pub shifting_coefficient: f64,
    /// Cap of one step's shift, in units of r0. Default 0.1.
    pub max_shift: f64,
    /// Steps between reorderings of the particle arrays by cell (0: never). Default 20.
    pub reorder_interval: usize,
    /// Cap of the effective viscosity (Pa s). Default: none (infinity).
    pub max_viscosity: f64,
    /// Width of the aggregates of the pressure solve's two-level preconditioner
    /// ([`coarse`]), in units of r0; 0 is Jacobi only. Default 4 (64 particles an aggregate
    /// in 3D, 16 in 2D): it cuts the reference scene's iterations from 86 to 26 per step
    /// (docs/BENCHMARKS.md).
    pub pressure_coarse_cells: f64,
    /// Fewest aggregates for which the two-level preconditioner is used; below, Jacobi alone.
    /// Jacobi CG needs about as many iterations as the fluid is particles deep, so the coarse
    /// solve pays only on a deep fluid. Default 100, from the break-even measured side by
    /// side (docs/BENCHMARKS.md): a 2D column 20 particles wide (50 aggregates) runs in the
    /// same time either way, one 40 wide (200) 3.5x faster with the coarse level; the 3D
    /// L-box at 12.5 mm (48) 0.85x, at 16.7 mm (20) 1.0x, the 2D one at 12.5 mm (24) 1.35x.
    pub pressure_coarse_min_aggregates: usize,
    /// Incremental projection: the viscous predictor includes the lagged pressure gradient
    /// `-grad p_n / rho`, which the projection then takes back out. Default true; false is
    /// the thesis's non-incremental scheme (§3.8), kept for comparison.
    pub incremental_pressure: bool,
    /// A water-like fluid particle (viscous number below 1e-3 at its CFL step) with no
    /// neighbour within the support, or with only wall particles (on one flat wall, or in
    /// the edge of two), is in free flight: its speed along the walls is limited by how far
    /// it may fly without landing closer than r0 to another particle, not by the CFL
    /// condition, which takes its speed across them ([`timestep`]). Default
    /// true: 0.89-0.94x the steps of the DFSPH reference scene (0.77x at h/r0 = 1.0) on one
    /// flat wall, and 773 against 890 steps under DFSPH's rule once the edge of two walls
    /// counts too, at an unchanged front, and the L-box (yield-stress) outputs bit-identical
    /// (docs/BENCHMARKS.md); false applies the CFL condition to every particle.
    pub free_flight_step: bool,
    /// An open container the fluid may splash out of: a fluid particle outside its footprint
    /// and above its wall tops is removed and counted ([`Simulation::escaped`]). A particle
    /// that leaves the domain otherwise, or at all when `None` (the default), is an error:
    /// it went through a wall.
    pub escape: Option<Escape<D>>,
}

impl<const D: usize> Default for Params<D> {
    fn default() -> Self {
        let mut gravity = Vector::<D>::zeros();
        gravity[D - 1] = -9.81;
        Params {
            gravity,
            smoothing_ratio: if D == 2 { 1.5 } else { 1.3 },
            cfl: 0.25,
            force_number: 0.25,
            max_dt: 0.01,
            min_dt: 1e-8,
            pressure_tolerance: 1e-6,
            pressure_max_iterations: 2000,
            viscosity_tolerance: 1e-6,
            viscosity_max_iterations: 2000,
            accept_residual: 1e-3,
            density_invariance: 0.05,
            density_correction: DensityCorrection::Velocity,
            density_correction_tolerance: 1e-2,
            free_surface_threshold: free_surface::default_threshold(D),
            correction_min_determinant: if D == 2 { 0.3 } else { 0.1 },
            surface_correction_min_determinant: if D == 2 { 0.3 } else { 0.1 },
            shifting_coefficient: 2.0,
            max_shift: 0.1,
            reorder_interval: 20,
            max_viscosity: f64::INFINITY,
            pressure_coarse_cells: 4.0,
            pressure_coarse_min_aggregates: 100,
            incremental_pressure: true,
            free_flight_step: true,
            escape: None,
        }
    }
}

impl<const D: usize> Params<D> {
    /// Checks every parameter.
    pub fn validate(&self) -> Result<()> {
        if D != 2 && D != 3 {
            return Err(Error::InvalidArgument(format!("dimension {D}: only 2 and 3 exist")));
        }
        for g in self.gravity.iter() {
            check::finite("gravity", *g)?;
        }
        check::in_range("smoothing ratio h/r0", self.smoothing_ratio, 1.0, 3.0)?;
        check::in_range("CFL number", self.cfl, 1e-3, 1.0)?;
        check::in_range("body-force number", self.force_number, 1e-3, 1.0)?;
        check::positive("maximum time step", self.max_dt)?;
        check::positive("minimum time step", self.min_dt)?;
        check::in_range("pressure tolerance", self.pressure_tolerance, 1e-14, 0.1)?;
        check::in_range("viscosity tolerance", self.viscosity_tolerance, 1e-14, 0.1)?;
        check::in_range("coarse aggregate width", self.pressure_coarse_cells, 0.0, 100.0)?;
        check::in_range("accepted residual", self.accept_residual, 0.0, 1.0)?;
        check::in_range("density invariance weight", self.density_invariance, 0.0, 1.0)?;
        check::in_range(
            "density-correction tolerance",
            self.density_correction_tolerance,
            1e-14,
            0.5,
        )?;
        check::in_range("free-surface threshold", self.free_surface_threshold, 0.0, D as f64)?;
        check::in_range("correction determinant", self.correction_min_determinant, 0.0, 1.0)?;
        check::in_range(
            "surface correction determinant",
            self.surface_correction_min_determinant,
            0.0,
            1.0,
        )?;
        check::non_negative("shifting coefficient", self.shifting_coefficient)?;
        check::in_range("maximum shift", self.max_shift, 0.0, 0.5)?;
        if self.max_viscosity.is_nan() || self.max_viscosity <= 0.0 {
            return Err(Error::InvalidArgument("maximum viscosity must be positive".into()));
        }
        if let Some(e) = &self.escape {
            check::finite("escape wall top", e.wall_top)?;
            if !(e.footprint_min.iter().chain(e.footprint_max.iter()).all(|v| v.is_finite())) {
                return Err(Error::InvalidArgument("escape footprint must be finite".into()));
            }
        }
        if self.pressure_max_iterations == 0 || self.viscosity_max_iterations == 0 {
            return Err(Error::InvalidArgument("solver iteration caps must be positive".into()));
        }
        Ok(())
    }
}

/// How the density-invariance term (the feedback of accumulated compression, `pressure`)
/// acts on the particles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum DensityCorrection {
    /// In the pressure source of the projection (Asai et al. 2012): its correction becomes
    /// part of the velocity. The viscous solve never sees it, so in a Bingham plug, where
    /// any velocity is resisted by `eta + m tau_y`, it drives a creep of 1-3 mm/s that keeps a
    /// stopped slump moving (measured: docs/SPH.md, Projection).
    Velocity,
    /// A second Poisson solve for the density-invariance potential alone, whose gradient
    /// displaces the particles (`-(dt^2/rho) grad q`, the same displacement per step)
    /// without entering their velocity, like shifting. One more CG solve per step, cold
    /// started (not part of the saved state): measured 0.5-0.6 times the pressure solve's
    /// iterations at `density_correction_tolerance` 1e-2.
    Displacement,
}

/// The open container of [`Params::escape`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Escape<const D: usize> {
    /// Lower corner of the container's outer faces (the last coordinate is ignored).
    pub footprint_min: Vector<D>,
    /// Upper corner of the container's outer faces (the last coordinate is ignored).
    pub footprint_max: Vector<D>,
    /// Height of the lowest wall top, m: a particle beyond the footprint above it has gone
    /// over a wall, below it through one.
    pub wall_top: f64,
}

impl<const D: usize> Escape<D> {
    /// Whether `x` has splashed out.
    #[inline]
    pub fn has_escaped(&self, x: &Vector<D>) -> bool {
        x[D - 1] > self.wall_top
            && (0..D - 1).any(|d| x[d] < self.footprint_min[d] || x[d] > self.footprint_max[d])
    }
}

/// Wall-clock seconds spent in the parts of a step.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Timings {
    /// Cell grid, neighbour lists, kernel sums, free-surface flags.
    pub neighbours: f64,
    /// The choice of the time step (speeds, limits).
    pub time_step: f64,
    /// Strain rates, effective viscosity, implicit viscous solve.
    pub viscosity: f64,
    /// Pressure Poisson solve and gradient.
    pub pressure: f64,
    /// Corrector, shifting, wall motion, checks.
    pub other: f64,
    /// The whole step.
    pub total: f64,
}

impl Timings {
    /// Adds another step's times.
    pub fn add(&mut self, other: &Timings) {
        self.neighbours += other.neighbours;
        self.time_step += other.time_step;
        self.viscosity += other.viscosity;
        self.pressure += other.pressure;
        self.other += other.other;
        self.total += other.total;
    }
}

/// The work of every step since the simulation was built (or restored): what the speed
/// tables and the CLI's `--json` report. Wall-clock, so not part of a saved state.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Work {
    /// Steps taken.
    pub steps: u64,
    /// Fluid particle-steps (the sum over steps of the fluid count).
    pub particle_steps: u64,
    /// Pressure CG iterations.
    pub pressure_iterations: u64,
    /// Viscous CG iterations.
    pub viscous_iterations: u64,
    /// Wall-clock seconds per stage, summed.
    pub timings: Timings,
}

impl Work {
    fn record(&mut self, info: &StepInfo, fluid: usize) {
        self.steps += 1;
        self.particle_steps += fluid as u64;
        self.pressure_iterations += info.pressure.iterations as u64;
        self.viscous_iterations += info.viscosity.iterations as u64;
        self.timings.add(&info.timings);
    }
}

/// Report of one step.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct StepInfo {
    /// Steps taken so far.
    pub step: u64,
    /// Time after the step (s).
    pub time: f64,
    /// The step (s).
    pub dt: f64,
    /// Largest fluid speed at the start of the step (m/s).
    pub max_speed: f64,
    /// Viscous solve.
    pub viscosity: SolveReport,
    /// Pressure solve.
    pub pressure: SolveReport,
    /// Density-correction solve ([`DensityCorrection::Displacement`]; default report otherwise).
    pub density_correction: SolveReport,
    /// Particles flagged free surface.
    pub surface_particles: usize,
    /// Fluid particles stopped by the wall-penetration safeguard in this step.
    pub wall_contacts: usize,
    /// Relative fluid volume change since t = 0, at the start of the step.
    pub volume_error: f64,
    /// Where the time went; wall-clock, so never serialised (a saved report reads zeros).
    #[serde(skip)]
    pub timings: Timings,
}
