//! One run of an apparatus: its engine stepped one sampling interval at a time, measured after
//! each, skipped ahead once at rest, under the host's control, and saved as self-contained
//! bytes.

use super::engine::{Engine, EngineState};
use super::{Apparatus, RunControl};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Version of the saved-run format ([`crate::persist`]); bumped with any change of a saved
/// type. 5: the first serde format (versions up to 4 were hand-written byte layouts).
pub const RUN_STATE_VERSION: u32 = 5;

/// One simulation of the apparatus `A`.
#[derive(Clone)]
pub struct Run<A: Apparatus> {
    pub(crate) apparatus: A,
    pub(crate) engine: Engine,
    observation: A::Observation,
    time: f64,
    control: RunControl,
}

/// What a saved run holds.
#[derive(Serialize, Deserialize)]
#[serde(bound = "")]
pub struct RunState<A: Apparatus> {
    /// The configuration the scene is rebuilt from.
    pub config: A::Config,
    /// Simulated time, s.
    pub time: f64,
    /// The latest measurements.
    pub observation: A::Observation,
    /// The apparatus's own state (moving parts, measurement history).
    pub apparatus: A::Dynamic,
    /// The particles.
    pub engine: EngineState,
}

impl<A: Apparatus> Run<A> {
    /// Builds the run and measures it at t = 0.
    pub fn new(config: A::Config) -> Result<Self> {
        let (apparatus, engine) = A::build(config)?;
        Self::from_parts(apparatus, engine)
    }

    /// A run of an apparatus already built (an apparatus with a choice [`Apparatus::build`]
    /// does not offer, such as the L-box's domain, builds itself and comes here).
    pub fn from_parts(mut apparatus: A, engine: Engine) -> Result<Self> {
        let observation = apparatus.measure(&engine, 0.0, &A::unstarted(0.0))?;
        Ok(Run { apparatus, engine, observation, time: 0.0, control: RunControl::default() })
    }

    /// The configuration.
    pub fn config(&self) -> &A::Config {
        self.apparatus.config()
    }

    /// The apparatus.
    pub fn apparatus(&self) -> &A {
        &self.apparatus
    }

    /// The engine.
    pub fn engine(&self) -> &Engine {
        &self.engine
    }

    /// The latest measurements.
    pub fn observe(&self) -> &A::Observation {
        &self.observation
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Fluid particles simulated.
    pub fn fluid_count(&self) -> usize {
        self.engine.fluid_count()
    }

    /// The fluid particles now, in 3D coordinates (engine order, which changes between steps).
    pub fn particles(&self) -> Vec<super::ParticleState> {
        self.engine.particles()
    }

    /// The limits put on each call of [`Run::advance`].
    pub fn set_control(&mut self, control: RunControl) {
        self.control = control;
    }

    /// Advances to `t_end` (s), measuring every [`Apparatus::SAMPLE_INTERVAL`] and calling
    /// `progress` with each measurement. Once the flow is at rest time advances without
    /// stepping the particles.
    ///
    /// A call is all or nothing: one that fails (a blow-up, NotConverged), is cancelled or
    /// runs out of its budget ([`RunControl`], Cancelled) leaves the run exactly as it was
    /// before the call. That costs one copy of the run per call, small against the steps of a
    /// call (0.01-0.03 % measured). `t_end` before the current time is refused; equal to it,
    /// nothing happens.
    pub fn advance(&mut self, t_end: f64, progress: impl FnMut(&A::Observation)) -> Result<()> {
        crate::error::check::finite("t_end", t_end)?;
        if t_end < self.time - 1e-12 {
            return Err(Error::InvalidArgument(format!(
                "t_end {t_end} s is before the current time {} s: a run cannot go backwards",
                self.time
            )));
        }
        if t_end <= self.time + 1e-12 {
            return Ok(());
        }
        let before = self.clone();
        let result = self.advance_uncommitted(t_end, progress);
        if result.is_err() {
            *self = before;
        }
        result
    }

    fn advance_uncommitted(
        &mut self,
        t_end: f64,
        mut progress: impl FnMut(&A::Observation),
    ) -> Result<()> {
        let start = Instant::now();
        let mut steps = 0u64;
        let mut refusal = None;
        while self.time < t_end - 1e-12 {
            if self.apparatus.at_rest(&self.observation) {
                self.time = t_end;
                A::hold(&mut self.observation, t_end);
                break;
            }
            let next = (self.time + A::SAMPLE_INTERVAL).min(t_end);
            self.control.check(start, steps)?;
            let control = &self.control;
            let reached = self.engine.advance_while(next, |_| {
                steps += 1;
                refusal = control.check(start, steps).err();
                refusal.is_none()
            })?;
            if let Some(why) = refusal.take() {
                return Err(why);
            }
            debug_assert!(reached, "the engine stops short only when refused");
            let dt = next - self.time;
            self.time = next;
            self.apparatus.between_samples(&self.engine, next, dt)?;
            self.observation =
                self.apparatus.measure(&self.engine, self.time, &self.observation)?;
            progress(&self.observation);
            if self.time < t_end - 1e-12 && self.control.wants_early_return(self.time) {
                return Err(Error::Cancelled(format!(
                    "the host asked for an early return at t = {} s",
                    self.time
                )));
            }
        }
        Ok(())
    }

    /// Runs until the flow stops or the configuration's end time passes.
    pub fn run(&mut self, progress: impl FnMut(&A::Observation)) -> Result<()> {
        let end = A::end_time(self.config());
        self.advance(end, progress)
    }

    /// Changes the inputs of the running simulation to those of `config` (its other
    /// settings must be the run's); all or nothing.
    pub fn set_config(&mut self, config: A::Config) -> Result<()> {
        A::validate(&config)?;
        let (apparatus, engine, observation) =
            (self.apparatus.clone(), self.engine.clone(), self.observation.clone());
        let result =
            self.apparatus.apply_inputs(&mut self.engine, config, self.time, &mut self.observation);
        if result.is_err() {
            (self.apparatus, self.engine, self.observation) = (apparatus, engine, observation);
        }
        result
    }

    /// The saved state of the run.
    pub fn state(&self) -> RunState<A> {
        RunState {
            config: self.config().clone(),
            time: self.time,
            observation: self.observation.clone(),
            apparatus: self.apparatus.dynamic(),
            engine: self.engine.state(),
        }
    }

    /// A run restored from a saved state: the scene is rebuilt from the saved configuration
    /// and the particles, moving parts and measurements are put back, then checked.
    pub fn from_state(state: RunState<A>) -> Result<Self> {
        A::validate(&state.config)?;
        let mut run = Run::<A>::new(state.config)?;
        run.engine.restore(state.engine)?;
        run.apparatus.restore(state.apparatus, &mut run.engine)?;
        run.time = state.time;
        run.observation = state.observation;
        run.apparatus.check_restored(&run.engine, run.time, &run.observation)?;
        Ok(run)
    }

    /// The whole run as self-contained bytes ([`crate::persist`]), restorable by
    /// [`Run::load`] in another process.
    pub fn save(&self) -> Vec<u8> {
        crate::persist::encode(A::NAME, RUN_STATE_VERSION, &self.state())
    }

    /// A run restored from [`Run::save`] bytes; corrupted bytes, another apparatus's or an
    /// older version's are refused with a message.
    pub fn load(bytes: &[u8]) -> Result<Self> {
        Self::from_state(crate::persist::decode(A::NAME, RUN_STATE_VERSION, bytes)?)
    }
}
