//! Configuration of a slump-flow or J-ring run and what it reports (fmu.md "The slump-flow
//! FMU").

use crate::apparatus::Dimension;
use crate::error::check;
use crate::lbox::config::{DEFAULT_MAX_PARTICLES, MIN_GATE_LIFT_TIME};
use crate::slump::geometry::{CONE_TOP_RADIUS, PLATE_HALF_SIZE, ROD_DIAMETER, cone_volume};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// Default cone lift time, s: the middle of the 1-3 s that EN 12350-8 allows for raising the
/// cone vertically in one movement (as the Concrete Society's summary of the standard,
/// "Testing self compacting concrete: Slump-flow test", states it). docs/VALIDATION.md
/// measures how t500 and the fitted viscosity move across that range.
pub const DEFAULT_CONE_LIFT_TIME: f64 = 2.0;

/// Largest particle spacing, m: four spacings across the cone's 100 mm top diameter.
pub const MAX_SPACING: f64 = 2.0 * CONE_TOP_RADIUS / 4.0;

/// Everything that defines one slump-flow (or J-ring) run. Defaults: the standard test of a
/// mix of density 2310 kg/m^3 with the rheology fitted to mix 60C's slump test
/// (docs/VALIDATION.md), on the quarter domain at 10 mm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SlumpConfig {
    /// Bingham yield stress tau_y, Pa.
    pub yield_stress: f64,
    /// Bingham plastic viscosity eta, Pa s.
    pub plastic_viscosity: f64,
    /// Mix density, kg/m^3.
    pub density: f64,
    /// Papanastasiou regularisation exponent m of Eq. 3.5, s.
    pub regularisation: f64,
    /// Time the cone takes to rise by its own height at constant speed, s (0: removed at
    /// once): after it the cone is clear of the concrete.
    pub cone_lift_time: f64,
    /// Kinematic friction coefficient between mix and steel, N s/m (§7.3: 0.55), on the plate,
    /// the cone and the rods: the L-box's wall law (`lbox::scene`).
    pub wall_friction: f64,
    /// Slip yield stress of the mix on steel, Pa; `None`: the mix's yield stress.
    pub wall_slip_yield_stress: Option<f64>,
    /// Initial particle spacing r0 (requested; the cone's fill snaps it, [`super::scene`]), m.
    pub spacing: f64,
    /// 3D, or the planar 2D analogue (a vertical slice through the axis: a plane flow, not
    /// the axisymmetric test; for quick checks only).
    pub dimension: Dimension,
    /// The J-ring test (EN 12350-12): the ring of rods around the cone (3D only).
    pub j_ring: bool,
    /// Simulate the quarter (half in 2D) with its mirror planes; false: the whole plate.
    pub symmetric: bool,
    /// Seed of any random placement (none is used yet; kept for the contract).
    pub seed: u64,
    /// Simulated time after which the run ends even if the flow has not stopped, s.
    pub end_time: f64,
    /// Stop as soon as the flow has come to rest instead of at `end_time`.
    pub stop_when_at_rest: bool,
    /// Most particles (fluid and walls) a run may make.
    pub max_particles: usize,
}

impl Default for SlumpConfig {
    fn default() -> Self {
        SlumpConfig {
            yield_stress: crate::lbox::config::DEFAULT_YIELD_STRESS,
            plastic_viscosity: crate::lbox::config::DEFAULT_PLASTIC_VISCOSITY,
            density: 2310.0,
            regularisation: 1000.0,
            cone_lift_time: DEFAULT_CONE_LIFT_TIME,
            wall_friction: 0.55,
            wall_slip_yield_stress: None,
            spacing: 0.010,
            dimension: Dimension::Three,
            j_ring: false,
            symmetric: true,
            seed: 1,
            end_time: 15.0,
            stop_when_at_rest: true,
            max_particles: DEFAULT_MAX_PARTICLES,
        }
    }
}

impl SlumpConfig {
    /// The slip yield stress in use, Pa.
    pub fn slip_yield_stress(&self) -> f64 {
        self.wall_slip_yield_stress.unwrap_or(self.yield_stress)
    }

    /// Fluid and wall particles the configuration makes, estimated before anything is built.
    pub fn particle_estimate(&self) -> f64 {
        let r0 = self.spacing;
        let layers = crate::sph::scene::cases::WALL_LAYERS as f64;
        let share = if self.symmetric { 0.25 } else { 1.0 };
        match self.dimension {
            Dimension::Three => {
                let fluid = share * cone_volume() / r0.powi(3);
                let plate = share * (2.0 * PLATE_HALF_SIZE / r0).powi(2) * layers;
                fluid + 1.2 * plate
            }
            Dimension::Two => {
                let half = if self.symmetric { 0.5 } else { 1.0 };
                let fluid = half * crate::slump::geometry::cone_section_area() / (r0 * r0);
                fluid + 1.2 * half * 2.0 * PLATE_HALF_SIZE / r0 * layers
            }
        }
    }

    /// Checks every field; the message names the one to fix.
    pub fn validate(&self) -> Result<()> {
        check::non_negative("yield_stress", self.yield_stress)?;
        check::positive("plastic_viscosity", self.plastic_viscosity)?;
        check::positive("density", self.density)?;
        check::positive("regularisation m", self.regularisation)?;
        check::non_negative("cone_lift_time", self.cone_lift_time)?;
        if self.cone_lift_time > 0.0 && self.cone_lift_time < MIN_GATE_LIFT_TIME {
            return Err(Error::OutOfRange(format!(
                "cone_lift_time {} s is shorter than {MIN_GATE_LIFT_TIME} s: a cone that fast \
                 outruns the concrete and drags it up; give 0 for a cone removed at once",
                self.cone_lift_time
            )));
        }
        check::non_negative("wall_friction", self.wall_friction)?;
        if let Some(tau_s) = self.wall_slip_yield_stress {
            check::non_negative("wall_slip_yield_stress", tau_s)?;
        }
        check::positive("particle_spacing", self.spacing)?;
        if self.spacing > MAX_SPACING {
            return Err(Error::OutOfRange(format!(
                "particle_spacing {} m leaves fewer than 4 particles across the cone's 100 mm \
                 top (at most {MAX_SPACING} m)",
                self.spacing
            )));
        }
        if self.j_ring && self.dimension == Dimension::Two {
            return Err(Error::InvalidArgument(
                "the J-ring needs the 3D model (dimension 3): in a plane slice its rods would \
                 be walls"
                    .into(),
            ));
        }
        if self.j_ring && self.spacing > ROD_DIAMETER {
            return Err(Error::OutOfRange(format!(
                "particle_spacing {} m is coarser than the J-ring's 16 mm rods",
                self.spacing
            )));
        }
        check::positive("end_time", self.end_time)?;
        if self.max_particles == 0 {
            return Err(Error::InvalidArgument("max_particles must be positive".into()));
        }
        let estimate = self.particle_estimate();
        if estimate.is_nan() || estimate > self.max_particles as f64 {
            return Err(Error::OutOfRange(format!(
                "particle_spacing {} m would make about {estimate:.3e} particles, over the limit \
                 of {} (max_particles)",
                self.spacing, self.max_particles
            )));
        }
        Ok(())
    }
}

/// What a slump-flow or J-ring run reports at one moment.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SlumpObservation {
    /// Simulated time since the start of the lift, s.
    pub time: f64,
    /// Mean of the two perpendicular spread diameters (SF, or SF_J with the ring), m.
    pub spread: f64,
    /// Spread diameter along x, m.
    pub diameter_x: f64,
    /// Spread diameter along y (along x again in 2D), m.
    pub diameter_y: f64,
    /// Time from the start of the lift to a 500 mm spread (t500 or t500J), s; -1 until then.
    pub t500: f64,
    /// Whether the flow has come to rest.
    pub flow_stopped: bool,
    /// J-ring blocking step PJ (Eq. 2.3), m; 0 without the ring.
    pub blocking_step: f64,
    /// Height of the concrete at the centre, m.
    pub centre_height: f64,
    /// Kinetic energy of the whole sample (the simulated part scaled up), J.
    pub kinetic_energy: f64,
    /// Relative change of fluid volume since release, as the last step measured it (one
    /// step behind the sample).
    pub volume_error: f64,
    /// Concrete run off the plate, as a fraction of the sample.
    pub spilled_fraction: f64,
    /// How far the cone has risen, as a fraction of its height (1: clear).
    pub cone_lift_fraction: f64,
}
