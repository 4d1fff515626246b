//! The dam break as an apparatus: a column of fluid `a` wide and `2a` tall released at t = 0
//! against the end wall of a tank `8a` long (Martin & Moyce 1952; the water surge of
//! `tests/sph_dam_break.rs`), measured for its front. The smallest apparatus, and the example
//! of what one takes: a configuration with its `validate`, a scene, a measurement, its tables
//! and an `impl Apparatus` — no C, FMI or CLI code; it is listed by `scc apparatus`.

use crate::apparatus::engine::SceneSource;
use crate::apparatus::table::{Causality, Output, Setting, Value, VarType, Variability};
use crate::apparatus::{Apparatus, Dimension, Engine};
use crate::error::check;
use crate::sph::rheology::Rheology;
use crate::sph::scene::{Fluid, Scene, cases};
use crate::sph::{Params, Simulation};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// A dam break: the column width, the fluid and the resolution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DamBreakConfig {
    /// Column width a, m (the column is 2a tall, the tank 8a long and 3a tall).
    pub column_width: f64,
    /// Fluid density, kg/m^3.
    pub density: f64,
    /// Newtonian viscosity, Pa s.
    pub viscosity: f64,
    /// Particle spacing, m.
    pub spacing: f64,
    /// 2D slice or 3D (a 3D tank is a wide as the column).
    pub dimension: Dimension,
    /// Simulated time after which the run ends, s.
    pub end_time: f64,
}

impl Default for DamBreakConfig {
    /// Martin & Moyce's water column, a = 57 mm, at 5.7 mm.
    fn default() -> Self {
        DamBreakConfig {
            column_width: 0.057,
            density: 1000.0,
            viscosity: 1e-3,
            spacing: 0.0057,
            dimension: Dimension::Two,
            end_time: 0.5,
        }
    }
}

impl DamBreakConfig {
    /// Checks every field; the message names the one to fix.
    pub fn validate(&self) -> Result<()> {
        check::positive("column_width", self.column_width)?;
        check::positive("density", self.density)?;
        check::positive("viscosity", self.viscosity)?;
        check::positive("spacing", self.spacing)?;
        check::positive("end_time", self.end_time)?;
        if self.spacing > self.column_width / 4.0 {
            return Err(Error::OutOfRange(format!(
                "spacing {} m leaves fewer than 4 particles across the column",
                self.spacing
            )));
        }
        let across = self.column_width / self.spacing;
        let particles =
            2.0 * across * across * if self.dimension == Dimension::Three { across } else { 1.0 };
        if particles > 2e6 {
            return Err(Error::OutOfRange(format!(
                "spacing {} m makes {particles:.2e} particles",
                self.spacing
            )));
        }
        Ok(())
    }
}

/// What a dam break reports.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct DamBreakObservation {
    /// Simulated time, s.
    pub time: f64,
    /// Surge front from the column's back wall, m.
    pub front: f64,
    /// Kinetic energy of the fluid, J (J/m in 2D).
    pub kinetic_energy: f64,
}

/// The dam-break apparatus of one run.
#[derive(Clone)]
pub struct DamBreak {
    config: DamBreakConfig,
}

impl SceneSource for DamBreakConfig {
    fn scene<const D: usize>(&self) -> Result<(Scene<D>, Params<D>)> {
        let a = self.column_width;
        let fluid = Fluid {
            density: self.density,
            rheology: Rheology::Newtonian { viscosity: self.viscosity },
        };
        // The extents are (x, z) in 2D and (x, y, z) in 3D, where the tank is as wide as the column.
        let (column, tank) = if D == 2 {
            (vec![a, 2.0 * a], vec![8.0 * a, 3.0 * a])
        } else {
            (vec![a, a, 2.0 * a], vec![8.0 * a, a, 3.0 * a])
        };
        let scene = cases::dam_break::<D>(&column, &tank, self.spacing, fluid)?;
        Ok((scene, Params::default()))
    }
}

fn front<const D: usize>(sim: &Simulation<D>) -> Result<f64> {
    sim.front_position(0)
}

/// Settings.
pub const SETTINGS: &[Setting<DamBreakConfig>] = &[
    Setting {
        name: "column_width",
        id: 1,
        var_type: VarType::Real,
        causality: Causality::Parameter,
        unit: "m",
        description: "Column width a (2a tall, in a tank 8a long)",
        get: |c| Value::Real(c.column_width),
        set: |c, v| {
            c.column_width = v.real("column_width")?;
            Ok(())
        },
    },
    Setting {
        name: "particle_spacing",
        id: 2,
        var_type: VarType::Real,
        causality: Causality::Parameter,
        unit: "m",
        description: "SPH initial spacing r0",
        get: |c| Value::Real(c.spacing),
        set: |c, v| {
            c.spacing = v.real("particle_spacing")?;
            Ok(())
        },
    },
];

/// Outputs.
pub const OUTPUTS: &[Output<DamBreakObservation>] = &[
    Output::time(|o| Value::Real(o.time)),
    Output {
        name: "front",
        id: 10,
        var_type: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: "m",
        description: "Surge front from the column's back wall",
        read: |o| Value::Real(o.front),
        legacy: None,
    },
    Output {
        name: "kinetic_energy",
        id: 11,
        var_type: VarType::Real,
        causality: Causality::Output,
        variability: Variability::Continuous,
        unit: "J",
        description: "Kinetic energy of the fluid",
        read: |o| Value::Real(o.kinetic_energy),
        legacy: None,
    },
];

impl Apparatus for DamBreak {
    const NAME: &'static str = "dam-break";
    const SAMPLE_INTERVAL: f64 = 0.005;
    type Config = DamBreakConfig;
    type Observation = DamBreakObservation;
    type Dynamic = ();

    fn settings() -> &'static [Setting<DamBreakConfig>] {
        SETTINGS
    }
    fn outputs() -> &'static [Output<DamBreakObservation>] {
        OUTPUTS
    }
    fn validate(config: &DamBreakConfig) -> Result<()> {
        config.validate()
    }
    fn end_time(config: &DamBreakConfig) -> f64 {
        config.end_time
    }
    fn build(config: DamBreakConfig) -> Result<(Self, Engine)> {
        config.validate()?;
        let engine = Engine::build(config.dimension, &config)?;
        Ok((DamBreak { config }, engine))
    }
    fn config(&self) -> &DamBreakConfig {
        &self.config
    }
    fn unstarted(time: f64) -> DamBreakObservation {
        DamBreakObservation { time, ..Default::default() }
    }
    fn measure(
        &mut self,
        engine: &Engine,
        time: f64,
        _previous: &DamBreakObservation,
    ) -> Result<DamBreakObservation> {
        let front = match engine {
            Engine::Two(s) => front(s)?,
            Engine::Three(s) => front(s)?,
        };
        Ok(DamBreakObservation { time, front, kinetic_energy: engine.kinetic_energy() })
    }
    /// A surge never comes to rest within its run.
    fn at_rest(&self, _observation: &DamBreakObservation) -> bool {
        false
    }
    fn hold(observation: &mut DamBreakObservation, time: f64) {
        observation.time = time;
    }
    fn apply_inputs(
        &mut self,
        _engine: &mut Engine,
        config: DamBreakConfig,
        _time: f64,
        _observation: &mut DamBreakObservation,
    ) -> Result<()> {
        if config != self.config {
            return Err(Error::InvalidArgument("a dam break has no inputs to change".into()));
        }
        Ok(())
    }
    fn dynamic(&self) {}
    fn restore(&mut self, _dynamic: (), _engine: &mut Engine) -> Result<()> {
        Ok(())
    }
    fn check_restored(&self, engine: &Engine, time: f64, o: &DamBreakObservation) -> Result<()> {
        if !((engine.time() - time).abs() <= 1e-6 && o.front.is_finite() && o.front >= 0.0) {
            return Err(Error::InvalidArgument("dam-break state: not a state of a run".into()));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::apparatus::Run;
    use crate::sph::analytic::{ritter_front, surge_time_scale};

    /// The generic run serves it: the water surge at a coarse 2D spacing advances between
    /// the Ritter bound and the column's width, and a saved run replays bit for bit.
    #[test]
    fn the_water_surge_runs_through_the_generic_run_and_saves() {
        let config = DamBreakConfig { spacing: 0.057 / 8.0, end_time: 0.1, ..Default::default() };
        let mut run = Run::<DamBreak>::new(config).unwrap();
        run.advance(0.05, |_| {}).unwrap();
        let bytes = run.save();
        run.advance(0.1, |_| {}).unwrap();
        let front = run.observe().front;
        let a = 0.057;
        // Martin & Moyce at T = t sqrt(2g/a) = 1.86: Z = x/a of about 2.2; Ritter's bound.
        assert!(surge_time_scale(9.81, a) * 0.1 > 1.8);
        let ritter = ritter_front(9.81, 2.0 * a, a, 0.1);
        assert!(front > 1.2 * a && front < ritter, "front {front}, Ritter {ritter}");
        let mut restored = Run::<DamBreak>::load(&bytes).unwrap();
        restored.advance(0.1, |_| {}).unwrap();
        assert_eq!(restored.observe(), run.observe());
        assert!(Run::<crate::lbox::LboxApparatus>::load(&bytes).is_err(), "not an L-box state");
    }
}
