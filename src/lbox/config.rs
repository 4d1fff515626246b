//! Configuration of an L-box simulation and what it reports (c-api.md "L-box simulation").

use crate::Result;
use crate::error::check;
use crate::lbox::gate::LiftProfile;
use crate::lbox::geometry::LboxGeometry;

/// Everything that defines one L-box run. Defaults: the standard apparatus with two bars,
/// filled to 12.0 litres, mix 60C of the thesis (eta 9.00 Pa s, Table 7.1; density 2310 kg/m^3 as fmu.md sets).
#[derive(Debug, Clone, PartialEq)]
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
    /// Time for the gate to rise fully, s (0: instantaneous release).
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
    /// 3: full 3D; 2: the vertical mid-plane slice, without bars.
    pub dimension: u32,
    /// Track coarse aggregates >= 8 mm as discrete particles.
    pub aggregates: bool,
    /// Seed of the random placement.
    pub seed: u64,
    /// Simulated time after which the run ends even if the flow has not stopped, s.
    pub end_time: f64,
    /// Stop as soon as the flow has come to rest (lbox::stop) instead of at `end_time`.
    pub stop_when_at_rest: bool,
}

impl Default for LboxConfig {
    fn default() -> Self {
        LboxConfig {
            geometry: LboxGeometry::default(),
            yield_stress: 30.0,
            plastic_viscosity: 9.0,
            density: 2310.0,
            regularisation: 1000.0,
            gate_lift_time: 1.0,
            gate_profile: LiftProfile::Linear,
            wall_friction: 0.55,
            wall_slip_yield_stress: None,
            spacing: 0.010,
            dimension: 3,
            aggregates: false,
            seed: 1,
            end_time: 10.0,
            stop_when_at_rest: true,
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
        check::non_negative("wall_friction", self.wall_friction)?;
        if let Some(tau_s) = self.wall_slip_yield_stress {
            check::non_negative("wall_slip_yield_stress", tau_s)?;
        }
        check::positive("particle_spacing", self.spacing)?;
        check::positive("end_time", self.end_time)?;
        if self.dimension != 2 && self.dimension != 3 {
            return Err(crate::Error::InvalidArgument(format!(
                "dimension must be 2 or 3, got {}",
                self.dimension
            )));
        }
        let thinnest = self.geometry.width.min(self.geometry.channel_height);
        if self.spacing > thinnest / 4.0 {
            return Err(crate::Error::OutOfRange(format!(
                "particle_spacing {} m leaves fewer than 4 particles across {} m",
                self.spacing, thinnest
            )));
        }
        Ok(())
    }
}

/// What a run reports at any moment (lbox.md "Outputs"; c-api.md `SccLboxObservation`).
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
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
    /// Relative change of fluid volume since release.
    pub volume_error: f64,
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
        bad(LboxConfig { dimension: 1, ..Default::default() }, "dimension");
        bad(LboxConfig { gate_lift_time: -0.1, ..Default::default() }, "gate_lift_time");
    }
}
