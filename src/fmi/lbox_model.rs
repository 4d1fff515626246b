//! The L-box as an FMU model: parameters and inputs map onto an [`LboxConfig`], outputs onto
//! the run's [`LboxObservation`]. The FMI layers know nothing of SPH; this adapter knows
//! nothing of C.
//!
//! Inputs set between communication points are validated at once and take effect at the next
//! `doStep`, so outputs read at t(k+1) reflect inputs set at t(k).

use super::lbox_variables::{ARRAYS, VARIABLES, vr};
use super::model::{ArrayVariable, CoSimModel, StepFailure, Value, Variable};
use crate::error::check;
use crate::lbox::config::{LboxConfig, LboxObservation};
use crate::lbox::geometry::{BarLayout, LboxGeometry};
use crate::lbox::simulation::{Lbox, RunControl};
use crate::{Error, Result};

/// Version of the serialised model state (bumped with any change of its layout).
const STATE_VERSION: u32 = 2;

/// The L-box FMU model.
#[derive(Clone)]
pub struct LboxFmu {
    config: LboxConfig,
    run: Option<Lbox>,
    time: f64,
    inputs_changed: bool,
    /// What the host may stop a step with (cancel flag, early-return request).
    control: RunControl,
}

/// A fresh model with the start values of modelDescription.xml.
pub fn factory() -> Box<dyn CoSimModel> {
    Box::new(LboxFmu {
        config: LboxConfig::default(),
        run: None,
        time: 0.0,
        inputs_changed: false,
        control: RunControl::default(),
    })
}

impl LboxFmu {
    /// Applies one value to the configuration, checking what it can alone (type, sign);
    /// [`CoSimModel::set_all`] validates the whole configuration after.
    fn apply(&mut self, reference: u32, value: Value) -> Result<()> {
        let c = &mut self.config;
        match reference {
            vr::GATE_LIFT_TIME => {
                c.gate_lift_time =
                    check::non_negative("gate_lift_time", real(value, "gate_lift_time")?)?
            }
            vr::YIELD_STRESS => {
                c.yield_stress = check::non_negative("yield_stress", real(value, "yield_stress")?)?
            }
            vr::PLASTIC_VISCOSITY => {
                c.plastic_viscosity =
                    check::positive("plastic_viscosity", real(value, "plastic_viscosity")?)?
            }
            vr::DENSITY => c.density = check::positive("density", real(value, "density")?)?,
            vr::PARTICLE_SPACING => {
                c.spacing = check::positive("particle_spacing", real(value, "particle_spacing")?)?;
            }
            vr::DIMENSION => {
                c.dimension = match integer(value, "dimension")? {
                    2 => 2,
                    3 => 3,
                    d => {
                        return Err(Error::InvalidArgument(format!(
                            "dimension must be 2 or 3, got {d}"
                        )));
                    }
                }
            }
            vr::BARS => {
                let bars = BarLayout::from_count(integer(value, "bars")? as i64)?;
                c.geometry = LboxGeometry {
                    bars,
                    bar_clear_gap: bars.standard_clear_gap(),
                    ..c.geometry.clone()
                };
            }
            vr::AGGREGATES => {
                c.aggregates = matches!(value, Value::Boolean(true));
            }
            vr::SEED => {
                let seed = integer(value, "seed")?;
                if seed < 0 {
                    return Err(Error::InvalidArgument(format!(
                        "seed must not be negative, got {seed}"
                    )));
                }
                c.seed = seed as u64;
            }
            vr::WALL_FRICTION => {
                c.wall_friction =
                    check::non_negative("wall_friction", real(value, "wall_friction")?)?
            }
            vr::REGULARISATION => {
                c.regularisation =
                    check::positive("regularisation", real(value, "regularisation")?)?
            }
            other => {
                return Err(Error::InvalidArgument(format!(
                    "value reference {other} cannot be set"
                )));
            }
        }
        if matches!(reference, vr::GATE_LIFT_TIME | vr::YIELD_STRESS | vr::PLASTIC_VISCOSITY) {
            self.inputs_changed = true;
        }
        Ok(())
    }

    fn observation(&self) -> LboxObservation {
        match &self.run {
            Some(run) => run.observe().clone(),
            None => {
                LboxObservation { t200: -1.0, t400: -1.0, time: self.time, ..Default::default() }
            }
        }
    }
}

fn real(value: Value, name: &str) -> Result<f64> {
    match value {
        Value::Real(v) => Ok(v),
        _ => Err(Error::InvalidArgument(format!("{name} is a Real"))),
    }
}

fn integer(value: Value, name: &str) -> Result<i32> {
    match value {
        Value::Integer(v) => Ok(v),
        _ => Err(Error::InvalidArgument(format!("{name} is an Integer"))),
    }
}

impl CoSimModel for LboxFmu {
    fn identity(&self) -> &'static str {
        super::served::MODEL_IDENTIFIER
    }

    fn variables(&self) -> &'static [Variable] {
        VARIABLES
    }

    fn set(&mut self, reference: u32, value: Value) -> Result<()> {
        self.set_all(&[(reference, value)])
    }

    fn set_all(&mut self, values: &[(u32, Value)]) -> Result<()> {
        // A set touches only the configuration and the inputs flag, so those are what a
        // refusal puts back; the running simulation is not copied. The values are applied
        // together and the configuration validated once, as `scc_lbox_new` validates it, so
        // no value is accepted here that the run would refuse later, and the order of the
        // values in one call does not matter.
        let before = (self.config.clone(), self.inputs_changed);
        let result = values
            .iter()
            .try_for_each(|&(reference, value)| self.apply(reference, value))
            .and_then(|()| self.config.validate());
        if result.is_err() {
            (self.config, self.inputs_changed) = before;
        }
        result
    }

    fn arrays(&self) -> &'static [ArrayVariable] {
        ARRAYS
    }

    fn get(&self, reference: u32) -> Value {
        let c = &self.config;
        let o = self.observation();
        match reference {
            vr::TIME => Value::Real(self.time),
            vr::GATE_LIFT_TIME => Value::Real(c.gate_lift_time),
            vr::YIELD_STRESS => Value::Real(c.yield_stress),
            vr::PLASTIC_VISCOSITY => Value::Real(c.plastic_viscosity),
            vr::DENSITY => Value::Real(c.density),
            vr::PARTICLE_SPACING => Value::Real(c.spacing),
            vr::DIMENSION => Value::Integer(c.dimension as i32),
            vr::BARS => Value::Integer(c.geometry.bars.count() as i32),
            vr::AGGREGATES => Value::Boolean(c.aggregates),
            vr::SEED => Value::Integer(c.seed as i32),
            vr::WALL_FRICTION => Value::Real(c.wall_friction),
            vr::REGULARISATION => Value::Real(c.regularisation),
            vr::FLOW_FRONT => Value::Real(o.flow_front),
            vr::H1 => Value::Real(o.h1),
            vr::H2 => Value::Real(o.h2),
            vr::H2_H1 => Value::Real(o.h2_h1),
            vr::T200 => Value::Real(o.t200),
            vr::T400 => Value::Real(o.t400),
            vr::FLOW_STOPPED => Value::Boolean(o.stopped),
            vr::VOLUME_ERROR => Value::Real(o.volume_error),
            vr::KINETIC_ENERGY => Value::Real(o.kinetic_energy),
            r if vr::AGG_PASSED.contains(&r) => {
                Value::Integer(o.agg_passed[(r - vr::AGG_PASSED[0]) as usize] as i32)
            }
            r if vr::AGG_SECTION.contains(&r) => {
                Value::Real(o.agg_section[(r - vr::AGG_SECTION[0]) as usize])
            }
            _ => Value::Real(f64::NAN),
        }
    }

    fn initialize(&mut self, start_time: f64) -> Result<()> {
        if start_time != 0.0 {
            return Err(Error::InvalidArgument(format!(
                "the L-box starts when the gate starts to rise: start time must be 0, got {start_time}"
            )));
        }
        let mut run = Lbox::new(self.config.clone())?;
        run.set_control(self.control.clone());
        self.run = Some(run);
        self.time = 0.0;
        self.inputs_changed = false;
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> std::result::Result<(), StepFailure> {
        let Some(run) = self.run.as_mut() else {
            return Err(StepFailure::Error("the model is not initialised".into()));
        };
        if self.inputs_changed {
            let c = &self.config;
            run.set_inputs(c.gate_lift_time, c.yield_stress, c.plastic_viscosity)
                .map_err(|e| StepFailure::Error(format!("inputs refused: {e}")))?;
            self.inputs_changed = false;
        }
        match run.advance(t + h, |_| {}) {
            Ok(()) => {
                self.time = t + h;
                Ok(())
            }
            Err(crate::Error::Cancelled(why)) => Err(StepFailure::Cancelled(format!(
                "the step from t = {t} s was cancelled ({why}); the state is as before it"
            ))),
            Err(e) => {
                self.time = run.observe().time;
                Err(StepFailure::Discard(format!(
                    "the simulation cannot continue at t = {:.4} s: {e}",
                    self.time
                )))
            }
        }
    }

    fn time(&self) -> f64 {
        self.time
    }

    fn clone_box(&self) -> Box<dyn CoSimModel> {
        Box::new(self.clone())
    }

    fn attach_control(&mut self, control: RunControl) {
        if let Some(run) = self.run.as_mut() {
            run.set_control(control.clone());
        }
        self.control = control;
    }

    fn save(&self) -> Vec<u8> {
        let mut out = Vec::new();
        out.extend_from_slice(&STATE_VERSION.to_le_bytes());
        out.extend_from_slice(&self.time.to_le_bytes());
        out.push(self.inputs_changed as u8);
        let config = crate::lbox::persist::config_to_bytes(&self.config);
        out.extend_from_slice(&(config.len() as u64).to_le_bytes());
        out.extend_from_slice(&config);
        match &self.run {
            Some(run) => {
                out.push(1);
                out.extend_from_slice(&run.save());
            }
            None => out.push(0),
        }
        out
    }

    fn load(&self, bytes: &[u8]) -> Result<Box<dyn CoSimModel>> {
        let bad = |why: &str| Error::InvalidArgument(format!("L-box state: {why}"));
        let mut r = crate::persist::Reader::new(bytes);
        if r.u32()? != STATE_VERSION {
            return Err(bad("unknown state version"));
        }
        let time = r.f64()?;
        let inputs_changed = r.u8()?;
        let len = r.u64()? as usize;
        let config = crate::lbox::persist::config_from_bytes(r.take(len)?)?;
        let inputs_changed = match inputs_changed {
            0 => false,
            1 => true,
            _ => return Err(bad("invalid flag")),
        };
        let run = match r.u8()? {
            0 => None,
            1 => Some(Lbox::load(r.rest())?),
            _ => return Err(bad("invalid flag")),
        };
        let run_time = run.as_ref().map_or(0.0, |run| run.observe().time);
        // The run measures at its own sampling points; a communication step shorter than
        // 1e-12 s moves the model time alone, within the tolerance `do_step` accepts.
        if !(time.is_finite() && (time - run_time).abs() <= 1e-9 * (1.0 + run_time.abs())) {
            return Err(bad(&format!("model time {time} s is not the run's time {run_time} s")));
        }
        // Inputs set since the last step are validated against the run's configuration, as a
        // set would have been.
        if let Some(run) = &run {
            let c = &config;
            LboxConfig {
                gate_lift_time: c.gate_lift_time,
                yield_stress: c.yield_stress,
                plastic_viscosity: c.plastic_viscosity,
                ..run.config().clone()
            }
            .validate()?;
        }
        Ok(Box::new(LboxFmu { config, run, time, inputs_changed, control: RunControl::default() }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fast model: the 2D slice at 12.5 mm, released at once.
    fn quick() -> Box<dyn CoSimModel> {
        let mut m = factory();
        m.set(vr::DIMENSION, Value::Integer(2)).unwrap();
        m.set(vr::PARTICLE_SPACING, Value::Real(0.0125)).unwrap();
        m.set(vr::GATE_LIFT_TIME, Value::Real(0.0)).unwrap();
        m.initialize(0.0).unwrap();
        m
    }

    fn outputs(m: &dyn CoSimModel) -> Vec<Value> {
        VARIABLES.iter().map(|v| m.get(v.vr)).collect()
    }

    #[test]
    fn restored_and_deserialised_states_replay_identically() {
        let mut m = quick();
        m.do_step(0.0, 0.05).unwrap();
        let saved = m.clone_box();
        let bytes = m.save();
        m.do_step(0.05, 0.05).unwrap();
        let reference = outputs(m.as_ref());
        assert!(matches!(m.get(vr::FLOW_FRONT), Value::Real(x) if x > 0.0), "the concrete moved");

        let mut rolled_back = saved;
        rolled_back.do_step(0.05, 0.05).unwrap();
        assert_eq!(outputs(rolled_back.as_ref()), reference);

        let mut restored = factory().load(&bytes).unwrap();
        restored.do_step(0.05, 0.05).unwrap();
        assert_eq!(outputs(restored.as_ref()), reference);

        assert!(factory().load(&bytes[..bytes.len() / 2]).is_err());
        assert!(factory().load(b"nonsense").is_err());
    }

    #[test]
    fn bad_values_are_refused_and_leave_the_model_unchanged() {
        let mut m = factory();
        for (reference, value) in [
            (vr::PLASTIC_VISCOSITY, Value::Real(-1.0)),
            (vr::YIELD_STRESS, Value::Real(f64::NAN)),
            (vr::PARTICLE_SPACING, Value::Real(0.0)),
            (vr::DIMENSION, Value::Integer(4)),
            (vr::BARS, Value::Integer(1)),
            (vr::SEED, Value::Integer(-3)),
        ] {
            let before = m.get(reference);
            assert!(m.set(reference, value).is_err());
            assert_eq!(m.get(reference), before);
        }
        assert!(m.initialize(1.0).is_err(), "the L-box starts at t = 0");
    }

    #[test]
    fn an_input_change_between_steps_takes_effect_at_the_next_step() {
        let mut m = quick();
        m.do_step(0.0, 0.05).unwrap();
        let mut stiff = m.clone_box();
        stiff.set(vr::YIELD_STRESS, Value::Real(2000.0)).unwrap();
        stiff.do_step(0.05, 0.1).unwrap();
        m.do_step(0.05, 0.1).unwrap();
        let front = |m: &dyn CoSimModel| match m.get(vr::FLOW_FRONT) {
            Value::Real(x) => x,
            _ => unreachable!(),
        };
        assert!(front(stiff.as_ref()) < front(m.as_ref()), "a stiffer mix flows less");
    }
}
