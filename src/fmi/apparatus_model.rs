//! Any [`Apparatus`] as an FMU model: its settings map onto its configuration, its outputs onto
//! its run's observation, both through the apparatus's tables. The FMI layers know nothing of
//! SPH; this adapter knows nothing of C, and nothing of which apparatus it serves.
//!
//! Inputs set between communication points are validated at once and take effect at the next
//! `doStep`, so outputs read at t(k+1) reflect inputs set at t(k).

use super::model::{ArrayVariable, CoSimModel, StepFailure, Value, Variable};
use crate::apparatus::table::Causality;
use crate::apparatus::{Apparatus, Run, RunControl};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

/// The FMU model of apparatus `A`.
pub struct ApparatusFmu<A: Apparatus> {
    config: A::Config,
    run: Option<Run<A>>,
    time: f64,
    inputs_changed: bool,
    /// What the host may stop a step with (cancel flag, early-return request).
    control: RunControl,
}

impl<A: Apparatus> Clone for ApparatusFmu<A> {
    fn clone(&self) -> Self {
        ApparatusFmu {
            config: self.config.clone(),
            run: self.run.clone(),
            time: self.time,
            inputs_changed: self.inputs_changed,
            control: self.control.clone(),
        }
    }
}

/// What a saved model holds (inside the FMU state envelope of [`super::instance`], which
/// carries the format version and the checksum).
#[derive(Serialize, Deserialize)]
#[serde(bound = "")]
struct SavedModel<A: Apparatus> {
    time: f64,
    inputs_changed: bool,
    config: A::Config,
    run: Option<crate::apparatus::run::RunState<A>>,
}

/// The FMI variables and arrays of an apparatus, derived once from its tables.
pub struct FmiTables {
    /// Scalars, by value reference.
    pub variables: Vec<Variable>,
    /// FMI 3 arrays.
    pub arrays: Vec<ArrayVariable>,
}

/// The FMI tables of `A`: the time, its settings and outputs by value reference, and its arrays.
pub fn tables<A: Apparatus>() -> &'static FmiTables {
    // One table per apparatus, made on first use and kept for the process (the FMI layer
    // hands out `&'static` variable tables).
    static TABLES: OnceLock<Mutex<HashMap<&'static str, &'static FmiTables>>> = OnceLock::new();
    let mut all = TABLES.get_or_init(Default::default).lock().unwrap_or_else(|e| e.into_inner());
    all.entry(A::NAME).or_insert_with(|| {
        let mut variables: Vec<Variable> = A::settings()
            .iter()
            .map(|s| Variable {
                name: s.name,
                vr: s.id,
                var_type: s.var_type,
                causality: s.causality,
                variability: match s.causality {
                    Causality::Input => crate::apparatus::table::Variability::Continuous,
                    _ => crate::apparatus::table::Variability::Fixed,
                },
                unit: s.unit,
                description: s.description,
            })
            .chain(A::outputs().iter().map(|o| Variable {
                name: o.name,
                vr: o.id,
                var_type: o.var_type,
                causality: o.causality,
                variability: o.variability,
                unit: o.unit,
                description: o.description,
            }))
            .collect();
        variables.sort_by_key(|v| v.vr);
        let arrays = A::output_arrays()
            .iter()
            .map(|a| ArrayVariable {
                name: a.name,
                vr: a.id,
                elements: a.elements,
                description: a.description,
            })
            .collect();
        Box::leak(Box::new(FmiTables { variables, arrays }))
    })
}

impl<A: Apparatus> ApparatusFmu<A> {
    /// A fresh model with the start values of modelDescription.xml (the default
    /// configuration).
    pub fn factory() -> Box<dyn CoSimModel> {
        Box::new(ApparatusFmu::<A> {
            config: A::Config::default(),
            run: None,
            time: 0.0,
            inputs_changed: false,
            control: RunControl::default(),
        })
    }

    /// Applies one value to the configuration, checking what it can alone (type, sign);
    /// [`CoSimModel::set_all`] validates the whole configuration after.
    fn apply(&mut self, reference: u32, value: Value) -> Result<()> {
        if apply_to::<A>(&mut self.config, reference, value)?.causality == Causality::Input {
            self.inputs_changed = true;
        }
        Ok(())
    }

    fn observation(&self) -> A::Observation {
        match &self.run {
            Some(run) => run.observe().clone(),
            None => A::unstarted(self.time),
        }
    }
}

/// Writes one value into `config` and returns its setting. Every real setting is a physical
/// quantity: a NaN or infinity is refused here, value by value.
fn apply_to<A: Apparatus>(
    config: &mut A::Config,
    reference: u32,
    value: Value,
) -> Result<&'static crate::apparatus::Setting<A::Config>> {
    let setting = A::settings().iter().find(|s| s.id == reference).ok_or_else(|| {
        Error::InvalidArgument(format!("value reference {reference} cannot be set"))
    })?;
    if let Value::Real(x) = value
        && !x.is_finite()
    {
        return Err(Error::InvalidArgument(format!(
            "{} = {x} is not a finite number",
            setting.name
        )));
    }
    (setting.set)(config, value)?;
    Ok(setting)
}

impl<A: Apparatus> CoSimModel for ApparatusFmu<A> {
    fn identity(&self) -> &'static str {
        A::NAME
    }

    fn variables(&self) -> &'static [Variable] {
        &tables::<A>().variables
    }

    fn arrays(&self) -> &'static [ArrayVariable] {
        &tables::<A>().arrays
    }

    fn set(&mut self, reference: u32, value: Value) -> Result<()> {
        self.set_all(&[(reference, value)])
    }

    fn set_all(&mut self, values: &[(u32, Value)]) -> Result<()> {
        // A set touches only the configuration and the inputs flag, so those are what a
        // refusal puts back; the running simulation is not copied. The values are applied
        // together and the configuration validated once, by the same check every interface
        // uses, so no value is accepted here that the run would refuse later, and the order
        // of the values in one call does not matter.
        // Each value must also be acceptable on its own: a call naming one variable twice
        // would otherwise let a valid later value hide an invalid earlier one (found by the
        // fmpy state machine: setReal([vr, vr], [0.0, 9.0]) for the plastic viscosity). On
        // its own means against the configuration before the call or, where that refuses it,
        // against the apparatus's default one: a value refused only by a rule across
        // variables (aggregates need 3D, and the instance is in 2D) is the joint check's to
        // judge on the final configuration, so setBoolean([aggregates, aggregates],
        // [true, false]) in 2D is accepted, as setting the two in turn would be (also found
        // by the state machine).
        let before = (self.config.clone(), self.inputs_changed);
        let acceptable_alone = |reference: u32, value: Value| -> Result<()> {
            let alone_in = |mut config: A::Config| -> Result<()> {
                apply_to::<A>(&mut config, reference, value)?;
                A::validate(&config)
            };
            alone_in(before.0.clone()).or_else(|e| alone_in(A::Config::default()).map_err(|_| e))
        };
        let result = values
            .iter()
            .try_for_each(|&(reference, value)| {
                acceptable_alone(reference, value)?;
                self.apply(reference, value)
            })
            .and_then(|()| A::validate(&self.config));
        if result.is_err() {
            (self.config, self.inputs_changed) = before;
        }
        result
    }

    fn get(&self, reference: u32) -> Value {
        if let Some(s) = A::settings().iter().find(|s| s.id == reference) {
            return (s.get)(&self.config);
        }
        match A::outputs().iter().find(|o| o.id == reference) {
            // The model time is the last communication point, which a step shorter than the
            // sampling tolerance moves without a measurement.
            Some(o) if o.causality == Causality::Independent => Value::Real(self.time),
            Some(o) => (o.read)(&self.observation()),
            None => Value::Real(f64::NAN),
        }
    }

    fn initialize(&mut self, start_time: f64) -> Result<()> {
        if start_time != 0.0 {
            return Err(Error::InvalidArgument(format!(
                "the {} starts when its gate starts to rise: start time must be 0, got \
                 {start_time}",
                A::NAME
            )));
        }
        let mut run = Run::<A>::new(self.config.clone())?;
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
            run.set_config(self.config.clone())
                .map_err(|e| StepFailure::Error(format!("inputs refused: {e}")))?;
            self.inputs_changed = false;
        }
        match run.advance(t + h, |_| {}) {
            Ok(()) => {
                self.time = t + h;
                Ok(())
            }
            Err(Error::Cancelled(why)) => Err(StepFailure::Cancelled(format!(
                "the step from t = {t} s was cancelled ({why}); the state is as before it"
            ))),
            Err(e) => {
                self.time = run.time();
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
        let saved = SavedModel::<A> {
            time: self.time,
            inputs_changed: self.inputs_changed,
            config: self.config.clone(),
            run: self.run.as_ref().map(Run::state),
        };
        postcard::to_stdvec(&saved).expect("model states encode to postcard")
    }

    fn load(&self, bytes: &[u8]) -> Result<Box<dyn CoSimModel>> {
        let bad = |why: &str| Error::InvalidArgument(format!("{} state: {why}", A::NAME));
        let saved = match postcard::take_from_bytes::<SavedModel<A>>(bytes) {
            Ok((saved, [])) => saved,
            Ok(_) => return Err(bad("trailing bytes after the model")),
            Err(e) => return Err(bad(&format!("the model does not decode ({e})"))),
        };
        A::validate(&saved.config)?;
        let run = saved.run.map(Run::from_state).transpose()?;
        let time = saved.time;
        let run_time = run.as_ref().map_or(0.0, Run::time);
        // The run measures at its own sampling points; a communication step shorter than
        // 1e-12 s moves the model time alone, within the tolerance `do_step` accepts.
        if !(time.is_finite() && (time - run_time).abs() <= 1e-9 * (1.0 + run_time.abs())) {
            return Err(bad(&format!("model time {time} s is not the run's time {run_time} s")));
        }
        // The configuration is the run's but for inputs set since the last step, and those
        // are checked as the next step will apply them (on a copy: nothing changes yet). A
        // configuration equal to the run's needs no check, and no copy of the particles.
        if let Some(run) = &run
            && saved.config != *run.config()
        {
            run.clone().set_config(saved.config.clone())?;
        }
        Ok(Box::new(ApparatusFmu::<A> {
            config: saved.config,
            run,
            time,
            inputs_changed: saved.inputs_changed,
            control: RunControl::default(),
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lbox::LboxApparatus;

    /// A set naming one variable twice, a bad value first, is refused whole (found by the
    /// hypothesis state machine of tests/python: the valid last value used to hide it).
    #[test]
    fn a_bad_value_hidden_behind_a_later_value_of_the_same_variable_is_refused() {
        let mut model = ApparatusFmu::<LboxApparatus>::factory();
        let vr = crate::fmi::served::value_reference("SccLBox", "yield_stress").unwrap();
        let before = model.get(vr);
        let refused = model.set_all(&[(vr, Value::Real(f64::NAN)), (vr, Value::Real(10.0))]);
        assert!(refused.unwrap_err().message().contains("not a finite number"));
        assert_eq!(model.get(vr), before, "nothing of a refused set is applied");
        let eta = crate::fmi::served::value_reference("SccLBox", "plastic_viscosity").unwrap();
        let refused = model.set_all(&[(eta, Value::Real(0.0)), (eta, Value::Real(9.0))]);
        assert!(refused.unwrap_err().message().contains("plastic_viscosity"));
        model.set_all(&[(vr, Value::Real(1.0)), (vr, Value::Real(10.0))]).unwrap();
        assert_eq!(model.get(vr), Value::Real(10.0), "the last of two valid values wins");
    }

    /// A value refused only by a rule across variables is judged on the final configuration:
    /// aggregates on then off in a 2D instance is accepted, aggregates on alone is not (found
    /// by the state machine of tests/python).
    #[test]
    fn a_value_refused_only_with_another_variable_is_judged_on_the_final_configuration() {
        let mut model = ApparatusFmu::<LboxApparatus>::factory();
        let dimension = crate::fmi::served::value_reference("SccLBox", "dimension").unwrap();
        let aggregates = crate::fmi::served::value_reference("SccLBox", "aggregates").unwrap();
        model.set_all(&[(dimension, Value::Integer(2))]).unwrap();
        let on_off = [(aggregates, Value::Boolean(true)), (aggregates, Value::Boolean(false))];
        model.set_all(&on_off).unwrap();
        assert_eq!(model.get(aggregates), Value::Boolean(false));
        let refused = model.set_all(&[(aggregates, Value::Boolean(true))]);
        assert!(refused.unwrap_err().message().contains("3D"));
        assert_eq!(model.get(aggregates), Value::Boolean(false), "nothing of it is applied");
    }
}
