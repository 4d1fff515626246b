//! Test apparatus over the SPH engine: an apparatus is its geometry and walls, its moving
//! parts, its measurements, its rest rule and its tables of settings and outputs. The L-box
//! ([`crate::lbox`]) is one; the generic run ([`Run`]), the C ABI, the FMI layer and the CLI
//! serve any [`Apparatus`] through these tables without knowing which one it is.
//!
//! - [`Dimension`]: 2 or 3, checked once where a number becomes one;
//! - [`engine`]: the 2D/3D dispatch, written once;
//! - [`table`]: outputs and settings declared once (FMU variables, CSV/JSON columns);
//! - [`run`]: sampling, rest, all-or-nothing advance, host control, saved state;
//! - [`control`]: cancel flag, budgets and early-return request of a host.
//!
//! Adding an apparatus: a folder with its configuration, scene ([`engine::SceneSource`]),
//! measurements and tables, an `impl Apparatus`, and one line in [`REGISTRY`].

pub mod batch;
pub mod control;
mod dimension;
pub mod engine;
pub mod run;
pub mod table;

pub use control::{EarlyReturnPoll, RunControl};
pub use dimension::Dimension;
pub use engine::{Engine, EngineState, ParticleState};
pub use run::Run;
pub use table::{Output, OutputArray, Setting, Value, VarType};

use crate::Result;
use serde::Serialize;
use serde::de::DeserializeOwned;

/// A test apparatus simulated on the SPH engine.
///
/// The generic [`Run`] drives it: it builds the apparatus and its engine from a
/// configuration, steps the engine one sampling interval at a time, lets the apparatus move
/// its own parts ([`Apparatus::between_samples`]) and measure ([`Apparatus::measure`]), and
/// skips ahead once the apparatus says the flow is at rest.
pub trait Apparatus: Clone + Send + Sized + 'static {
    /// Name in saved states, messages and the CLI ("lbox").
    const NAME: &'static str;
    /// Simulated time between two measurements, s.
    const SAMPLE_INTERVAL: f64;
    /// Everything that defines one run.
    type Config: Clone + PartialEq + std::fmt::Debug + Default + Serialize + DeserializeOwned;
    /// What a run reports at one moment.
    type Observation: Clone + PartialEq + std::fmt::Debug + Serialize + DeserializeOwned;
    /// What a saved run keeps of the apparatus beyond its configuration and the particles.
    type Dynamic: Serialize + DeserializeOwned;

    /// The settings (parameters and inputs), declared once.
    fn settings() -> &'static [Setting<Self::Config>];
    /// The outputs (the time first), declared once.
    fn outputs() -> &'static [Output<Self::Observation>];
    /// Groups of outputs served as arrays (FMI 3).
    fn output_arrays() -> &'static [OutputArray] {
        &[]
    }

    /// Checks a whole configuration; the message names the setting to fix. Every interface
    /// calls this one check before anything is built.
    fn validate(config: &Self::Config) -> Result<()>;
    /// Simulated time after which a run ends even if the flow has not stopped, s.
    fn end_time(config: &Self::Config) -> f64;
    /// The apparatus and its engine at t = 0.
    fn build(config: Self::Config) -> Result<(Self, Engine)>;
    /// Its configuration (with the inputs of the latest change).
    fn config(&self) -> &Self::Config;
    /// What is read before any run exists (an FMU's outputs before initialisation).
    fn unstarted(time: f64) -> Self::Observation;

    /// Moves what the apparatus itself moves (coarse aggregates) over the interval of `dt`
    /// that ended at `time`, after the engine has stepped it.
    fn between_samples(&mut self, _engine: &Engine, _time: f64, _dt: f64) -> Result<()> {
        Ok(())
    }
    /// Measures at `time`; `previous` is the last observation (for what only grows).
    fn measure(
        &mut self,
        engine: &Engine,
        time: f64,
        previous: &Self::Observation,
    ) -> Result<Self::Observation>;
    /// Whether the flow is at rest and the run may skip to its end.
    fn at_rest(&self, observation: &Self::Observation) -> bool;
    /// `observation` held unchanged until `time` (the flow is at rest).
    fn hold(observation: &mut Self::Observation, time: f64);
    /// Applies the inputs of `config` (validated) to a running apparatus at `time`.
    fn apply_inputs(
        &mut self,
        engine: &mut Engine,
        config: Self::Config,
        time: f64,
        observation: &mut Self::Observation,
    ) -> Result<()>;

    /// The state to save.
    fn dynamic(&self) -> Self::Dynamic;
    /// Puts back a saved state into an apparatus freshly built from the same configuration.
    fn restore(&mut self, dynamic: Self::Dynamic, engine: &mut Engine) -> Result<()>;
    /// Refuses a restored run whose fields no run could have reached.
    fn check_restored(
        &self,
        engine: &Engine,
        time: f64,
        observation: &Self::Observation,
    ) -> Result<()>;
}

/// One row of an apparatus's tables, as a person or a script reads it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TableRow {
    /// Name.
    pub name: &'static str,
    /// FMU value reference.
    pub id: u32,
    /// "parameter", "input", "output" or "independent".
    pub causality: &'static str,
    /// "real", "integer" or "boolean".
    pub kind: &'static str,
    /// Unit ("" for none).
    pub unit: &'static str,
    /// One line for a person.
    pub description: &'static str,
    /// The default of a setting.
    pub default: Option<String>,
}

fn kind_name(t: VarType) -> &'static str {
    match t {
        VarType::Real => "real",
        VarType::Integer => "integer",
        VarType::Boolean => "boolean",
    }
}

/// The settings of `A` with their defaults, then its outputs.
pub fn table_rows<A: Apparatus>() -> Vec<TableRow> {
    let defaults = A::Config::default();
    let settings = A::settings().iter().map(|s| TableRow {
        name: s.name,
        id: s.id,
        causality: s.causality.name(),
        kind: kind_name(s.var_type),
        unit: s.unit,
        description: s.description,
        default: Some(table::Value::csv((s.get)(&defaults))),
    });
    let outputs = A::outputs().iter().map(|o| TableRow {
        name: o.name,
        id: o.id,
        causality: o.causality.name(),
        kind: kind_name(o.var_type),
        unit: o.unit,
        description: o.description,
        default: None,
    });
    settings.chain(outputs).collect()
}

/// An apparatus the library serves, by name (the CLI's `scc apparatus` lists them; the FMI
/// layer's registry is `fmi::served`).
pub struct Registered {
    /// Name ([`Apparatus::NAME`]).
    pub name: &'static str,
    /// One line for a person.
    pub description: &'static str,
    /// Its settings and outputs ([`table_rows`]).
    pub table: fn() -> Vec<TableRow>,
}

/// Every apparatus served. Adding one is one line here.
pub const REGISTRY: &[Registered] = &[
    Registered {
        name: crate::lbox::LboxApparatus::NAME,
        description: "L-box test of EN 12350-10 / EFNARC (thesis Ch. 7)",
        table: table_rows::<crate::lbox::LboxApparatus>,
    },
    Registered {
        name: crate::slump::SlumpApparatus::NAME,
        description: "Slump-flow test of EN 12350-8 and J-ring of EN 12350-12 (thesis §2.10)",
        table: table_rows::<crate::slump::SlumpApparatus>,
    },
    Registered {
        name: crate::dam_break::DamBreak::NAME,
        description: "Dam break of a fluid column (Martin & Moyce 1952), the verification surge",
        table: table_rows::<crate::dam_break::DamBreak>,
    },
];
