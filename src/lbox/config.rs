//! Configuration of an L-box simulation and what it reports (c-api.md "L-box simulation").

use crate::Result;
use crate::apparatus::Dimension;
use crate::error::check;
use crate::lbox::gate::LiftProfile;
use crate::lbox::geometry::LboxGeometry;
use crate::lbox::scene::{WALL_LAYERS, effective_spacing};

/// The shortest gate lift other than 0 (instantaneous), s. The 150 mm opening's free-fall
/// time is sqrt(2 * 0.15 / 9.81) = 0.17 s: a gate much faster than that outruns the concrete,
/// and the release is instantaneous in all but name. Measured (2D, 25 and 12.5 mm): lifts of
/// 0.1-3 ms fling a particle out of the top of the hopper within 0.03-0.06 s, 10-20 ms lifts
/// run but drive the front ahead of the instantaneous release (the plate pushes the concrete),
/// and 0.05 s is the shortest lift tried that ran clean at both spacings.
pub const MIN_GATE_LIFT_TIME: f64 = 0.05;

/// Default [`LboxConfig::max_particles`]: about 9 GB of memory in 3D, twice the finest
/// validation run (3D, 5 mm, full width). Raise it deliberately for a finer run.
pub const DEFAULT_MAX_PARTICLES: usize = 2_000_000;

/// Fewest particle spacings across any dimension of the apparatus (width, lengths, heights).
pub const MIN_PARTICLES_ACROSS: f64 = 4.0;

/// Memory per fluid and per wall particle, bytes, in 2D and 3D: [`Simulation::memory_bytes`]
/// (crate::sph::Simulation::memory_bytes) of the reference L-box runs, rounded up; used only to
/// say in a refusal how much memory a configuration would have needed.
const BYTES_PER_FLUID: [f64; 2] = [2_500.0, 4_600.0];
const BYTES_PER_WALL: f64 = 200.0;

/// How many particles a configuration will make, and the memory they take, estimated from the
/// geometry alone before anything is allocated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SizeEstimate {
    /// Fluid particles (the whole width; the half-width domain holds half).
    pub fluid: f64,
    /// Wall particles.
    pub walls: f64,
    /// Bytes of the simulation's arrays and neighbour lists.
    pub bytes: f64,
}

impl SizeEstimate {
    /// Fluid and wall particles together.
    pub fn particles(&self) -> f64 {
        self.fluid + self.walls
    }
}

/// Yield stress of the defaults, Pa: mix 60C's, from its slump spread (655 mm, Roussel &
/// Coussot), rounded to 0.1 Pa; a test keeps it equal to the fit.
pub const DEFAULT_YIELD_STRESS: f64 = 32.4;
/// Plastic viscosity of the defaults, Pa s: mix 60C's, fitted to its slump test's t500
/// (1.40 s) by `slump::fit`, rounded to 0.1 Pa s. Table 7.1's 9.00 Pa s (Eq. 4.7) makes the
/// L-box 2-3x too fast; this one predicts it best of the sources measured (docs/VALIDATION.md).
pub const DEFAULT_PLASTIC_VISCOSITY: f64 = 34.0;

/// Everything that defines one L-box run. Defaults: the standard apparatus with two bars,
/// filled to 12.0 litres, mix 60C of the thesis with the rheology fitted to its slump test
/// ([`DEFAULT_YIELD_STRESS`], [`DEFAULT_PLASTIC_VISCOSITY`]; density 2310 kg/m^3 as fmu.md sets).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LboxConfig {
    /// Apparatus geometry, bar layout and fill height.
    pub geometry: LboxGeometry,
    /// Bingham yield stress tau_y, Pa.
    pub yield_stress: f64,
    /// Bingham plastic viscosity eta, Pa s.
    pub plastic_viscosity: f64,
    /// Mix density, kg/m^3.
    pub density: f64,
    /// Papanastasiou regularisation exponent m of Eq. 3.5, s.
    pub regularisation: f64,
    /// Time for the gate to rise fully, s: 0 (instantaneous release) or at least
    /// [`MIN_GATE_LIFT_TIME`].
    pub gate_lift_time: f64,
    /// Shape of the lift.
    pub gate_profile: LiftProfile,
    /// Kinematic friction coefficient between mix and steel, N s/m (§7.3: 0.55).
    pub wall_friction: f64,
    /// Slip yield stress tau_s of the mix on steel, Pa: below it the walls hold (no slip),
    /// above it they carry `tau_s + k u_s` (`sph::boundary::bingham_slip_factor`). `None`:
    /// the mix's own yield stress, the strongest an interface layer of the mix can be.
    pub wall_slip_yield_stress: Option<f64>,
    /// Initial particle spacing r0, m: the accuracy/speed knob.
    pub spacing: f64,
    /// Full 3D, or the vertical mid-plane slice without bars.
    pub dimension: Dimension,
    /// Track coarse aggregates >= 8 mm as discrete particles.
    pub aggregates: bool,
    /// Seed of the random placement.
    pub seed: u64,
    /// Simulated time after which the run ends even if the flow has not stopped, s.
    pub end_time: f64,
    /// Stop as soon as the flow has come to rest (lbox::stop) instead of at `end_time`.
    pub stop_when_at_rest: bool,
    /// Most particles (fluid and walls) a run may make: a finer spacing is refused before
    /// anything is allocated ([`LboxConfig::size_estimate`]).
    pub max_particles: usize,
    /// The time-step rule. Not in the C struct or the FMU (their layouts are the
    /// contract): those runs take the default.
    #[serde(default)]
    pub step: StepRule,
}

/// The step rule of an L-box run: the SPH engine's CFL number and largest step. The steps
/// are also cut at every 5 ms sample of the measurement.
///
/// The default (the engine's: CFL 0.25, at most 10 ms) is the one the validation tables were
/// made with. At their 12.5 mm it is converged: a 4-8x finer step moves t200 by 2.5 %, t400
/// by 1.6 % and H2/H1 by 0.006 (3D, eta 70 Pa s, tau_y 30 Pa, to 4 s). At 16.7 mm no rule
/// is: t200 and H2/H1 scatter with the step (0.51-0.77 s, 0.34-0.66), t400 moves by 3-5 %
/// (docs/BENCHMARKS.md, "The L-box's step"). A smaller step is how a run is checked.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepRule {
    /// CFL number `dt <= cfl r0 / v_max`, in `[0.01, 1]`.
    pub cfl: f64,
    /// Largest step, s, in `(0, 0.1]`.
    pub max_dt: f64,
}

impl Default for StepRule {
    fn default() -> Self {
        let engine = crate::sph::Params::<3>::default();
        StepRule { cfl: engine.cfl, max_dt: engine.max_dt }
    }
}

impl StepRule {
    /// Checks both fields.
    pub fn validate(&self) -> Result<()> {
        check::in_range("cfl", self.cfl, 0.01, 1.0)?;
        check::in_range("max_dt", self.max_dt, 0.0, 0.1)?;
        check::positive("max_dt", self.max_dt)?;
        Ok(())
    }
}

impl Default for LboxConfig {
    fn default() -> Self {
        LboxConfig {
            geometry: LboxGeometry::default(),
            yield_stress: DEFAULT_YIELD_STRESS,
            plastic_viscosity: DEFAULT_PLASTIC_VISCOSITY,
            density: 2310.0,
            regularisation: 1000.0,
            gate_lift_time: 1.0,
            gate_profile: LiftProfile::Linear,
            wall_friction: 0.55,
            wall_slip_yield_stress: None,
            spacing: 0.010,
            dimension: Dimension::Three,
            aggregates: false,
            seed: 1,
            end_time: 10.0,
            stop_when_at_rest: true,
            max_particles: DEFAULT_MAX_PARTICLES,
            step: StepRule::default(),
        }
    }
}

impl LboxConfig {
    /// The slip yield stress in use, Pa.
    pub fn slip_yield_stress(&self) -> f64 {
        self.wall_slip_yield_stress.unwrap_or(self.yield_stress)
    }

    /// Checks every field; the message names the one to fix.
    pub fn validate(&self) -> Result<()> {
        self.geometry.validate()?;
        check::non_negative("yield_stress", self.yield_stress)?;
        check::positive("plastic_viscosity", self.plastic_viscosity)?;
        check::positive("density", self.density)?;
        check::positive("regularisation m", self.regularisation)?;
        check::non_negative("gate_lift_time", self.gate_lift_time)?;
        if self.gate_lift_time > 0.0 && self.gate_lift_time < MIN_GATE_LIFT_TIME {
            return Err(crate::Error::OutOfRange(format!(
                "gate_lift_time {} s is shorter than {MIN_GATE_LIFT_TIME} s: a gate that fast \
                 outruns the concrete (the opening's free-fall time is 0.17 s) and flings it; \
                 give 0 for an instantaneous release",
                self.gate_lift_time
            )));
        }
        check::non_negative("wall_friction", self.wall_friction)?;
        if let Some(tau_s) = self.wall_slip_yield_stress {
            check::non_negative("wall_slip_yield_stress", tau_s)?;
        }
        check::positive("particle_spacing", self.spacing)?;
        check::positive("end_time", self.end_time)?;
        self.step.validate()?;
        let g = &self.geometry;
        let r0 = effective_spacing(self.spacing);
        for (name, length) in [
            ("width", g.width),
            ("channel_height", g.channel_height),
            ("hopper_length", g.hopper_length),
            ("channel_length", g.channel_length),
            ("fill_height", g.fill_height),
        ] {
            if self.dimension == Dimension::Two && name == "width" {
                continue;
            }
            if self.spacing > length / MIN_PARTICLES_ACROSS || r0 > length / MIN_PARTICLES_ACROSS {
                return Err(crate::Error::OutOfRange(format!(
                    "particle_spacing {} m leaves fewer than {MIN_PARTICLES_ACROSS} particles \
                     across the {name} of {length} m",
                    self.spacing
                )));
            }
        }
        if self.aggregates {
            self.validate_aggregates()?;
        }
        if self.max_particles == 0 {
            return Err(crate::Error::InvalidArgument("max_particles must be positive".into()));
        }
        let size = self.size_estimate();
        // NaN (an overflowing geometry) is refused with the rest.
        if size.particles().is_nan() || size.particles() > self.max_particles as f64 {
            return Err(crate::Error::OutOfRange(format!(
                "particle_spacing {} m would make about {:.3e} particles ({:.3e} fluid, {:.3e} \
                 wall) and need about {:.3e} bytes of memory, over the limit of {} particles \
                 (max_particles)",
                self.spacing,
                size.particles(),
                size.fluid,
                size.walls,
                size.bytes,
                self.max_particles
            )));
        }
        Ok(())
    }

    /// What tracking coarse aggregates needs, checked with the rest of the configuration so
    /// that a set accepted now cannot fail at initialisation: the 3D model (the sections cut
    /// the width), a mix dense enough to hold the thesis's aggregate classes with a mortar of
    /// positive density, and a filled hopper at least two of the largest stones across in
    /// each direction (random placement jams in a narrower one).
    fn validate_aggregates(&self) -> Result<()> {
        if self.dimension != Dimension::Three {
            return Err(crate::Error::InvalidArgument(
                "aggregates need the 3D model (dimension 3): the sections cut the width".into(),
            ));
        }
        let classes = crate::lbox::aggregates::thesis_classes();
        crate::lbox::aggregates::population(&classes, self.geometry.fill_volume(), self.density)?;
        let largest = classes.iter().map(|c| c.diameter).fold(0.0, f64::max);
        let g = &self.geometry;
        for (name, length) in
            [("hopper_length", g.hopper_length), ("width", g.width), ("fill_height", g.fill_height)]
        {
            if length < 2.0 * largest {
                return Err(crate::Error::OutOfRange(format!(
                    "aggregates of {} mm do not fit a hopper {name} of {length} m",
                    largest * 1e3
                )));
            }
        }
        Ok(())
    }

    /// The particles this configuration makes and their memory, from the geometry alone
    /// (nothing is allocated): the fill volume over the cell of one particle, and the walls as
    /// `WALL_LAYERS` layers behind every inner face (floor, back, end and side walls, the gate
    /// plate, bars). Tested against the scenes actually built (within a factor 0.7-1.5).
    pub fn size_estimate(&self) -> SizeEstimate {
        let g = &self.geometry;
        let r0 = effective_spacing(self.spacing);
        let layers = WALL_LAYERS as f64;
        let length = g.hopper_length + g.channel_length;
        let d3 = self.dimension == Dimension::Three;
        let (fluid, walls) = if d3 {
            let area = length * g.width
                + 2.0 * g.width * g.hopper_height
                + g.width * g.channel_height
                + 2.0 * (g.hopper_length * g.hopper_height + g.channel_length * g.channel_height)
                + g.bars.count() as f64 * std::f64::consts::PI * g.bar_diameter * g.channel_height;
            (g.fill_volume() / r0.powi(3), layers * area / (r0 * r0))
        } else {
            let perimeter = length + 2.0 * g.hopper_height + g.channel_height;
            (g.hopper_length * g.fill_height / (r0 * r0), layers * perimeter / r0)
        };
        let bytes = fluid * BYTES_PER_FLUID[d3 as usize] + walls * BYTES_PER_WALL;
        SizeEstimate { fluid, walls, bytes }
    }
}

/// What a run reports at any moment (lbox.md "Outputs"; c-api.md `SccLboxObservation`).
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct LboxObservation {
    /// Simulated time since the gate started to rise, s.
    pub time: f64,
    /// Flow front from the gate, m: the furthest the body of concrete has advanced so far.
    pub flow_front: f64,
    /// Mean depth at the gate end (hopper), m.
    pub h1: f64,
    /// Mean depth at the far end of the channel, m.
    pub h2: f64,
    /// Passing ratio H2/H1 (0 while H1 is 0).
    pub h2_h1: f64,
    /// Time the front reached 200 mm, s; -1 until then.
    pub t200: f64,
    /// Time the front reached 400 mm, s; -1 until then.
    pub t400: f64,
    /// Whether the flow has come to rest.
    pub stopped: bool,
    /// Aggregates per class (>= 20, 16-20, 12-16, 8-12 mm) downstream of the bars.
    pub agg_passed: [u32; 4],
    /// Mean count per class cut by sections A-A and B-B.
    pub agg_section: [f64; 4],
    /// Kinetic energy of the fluid, J (J/m in a 2D slice).
    pub kinetic_energy: f64,
    /// Relative change of fluid volume since release, as the last step measured it (one
    /// step behind the sample; measuring it afresh cost a fifth of a run).
    pub volume_error: f64,
    /// Fraction of the opening the gate's lower edge has cleared: 0 closed, 1 fully open.
    pub gate_open_fraction: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_are_named() {
        assert!(LboxConfig::default().validate().is_ok());
        let bad = |c: LboxConfig, name: &str| {
            let e = c.validate().unwrap_err();
            assert!(e.message().contains(name), "{e} should name {name}");
        };
        bad(LboxConfig { yield_stress: -1.0, ..Default::default() }, "yield_stress");
        bad(LboxConfig { plastic_viscosity: f64::NAN, ..Default::default() }, "plastic_viscosity");
        bad(LboxConfig { spacing: 0.0, ..Default::default() }, "particle_spacing");
        bad(LboxConfig { spacing: 0.05, ..Default::default() }, "particle_spacing");
        bad(LboxConfig { gate_lift_time: -0.1, ..Default::default() }, "gate_lift_time");
    }
}
