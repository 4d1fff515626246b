//! What an FMU serves, independent of the FMI version: a table of variables and a model that
//! can be read, written, stepped and saved. `fmi2` and `fmi3` translate their C calls into
//! calls on this interface, in the way Reference-FMUs share one wrapper among all models.

use crate::Result;

pub use crate::apparatus::table::{Causality, Value, VarType, Variability};

/// One scalar variable of the FMU.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    /// Name, as in modelDescription.xml.
    pub name: &'static str,
    /// Value reference.
    pub vr: u32,
    /// Type.
    pub var_type: VarType,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// Unit name as declared in the XML's unit definitions ("" for none).
    pub unit: &'static str,
    /// Description.
    pub description: &'static str,
}

/// An FMI 3 array variable: a named view of scalar variables (FMI 2 sees only the scalars).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArrayVariable {
    /// Name, as in the FMI 3 modelDescription.xml.
    pub name: &'static str,
    /// Value reference of the array.
    pub vr: u32,
    /// The scalar variables that are its elements, in order.
    pub elements: &'static [u32],
    /// Description.
    pub description: &'static str,
}

/// Why a step could not be completed.
#[derive(Debug, Clone, PartialEq)]
pub enum StepFailure {
    /// The model cannot continue (e.g. the flow has become invalid) but its state up to the
    /// last successful time is sound: FMI's Discard, with "terminated" reported.
    Discard(String),
    /// The state is broken: FMI's Error.
    Error(String),
    /// The host cancelled the step; the state is as before it and stepping may go on: FMI's
    /// Discard, without "terminated".
    Cancelled(String),
}

/// A co-simulation model served by the FMI layers.
pub trait CoSimModel {
    /// The model's name, written into serialised states so that a state of another model is
    /// refused by name.
    fn identity(&self) -> &'static str;
    /// The variable table (value references are unique).
    fn variables(&self) -> &'static [Variable];
    /// FMI 3 array views of scalar variables (none by default).
    fn arrays(&self) -> &'static [ArrayVariable] {
        &[]
    }
    /// Current value of a variable listed in [`CoSimModel::variables`].
    fn get(&self, vr: u32) -> Value;
    /// Sets a parameter or input listed in the table; refuses non-physical values with an
    /// error naming the variable, leaving the model unchanged.
    fn set(&mut self, vr: u32, value: Value) -> Result<()>;
    /// Sets several variables in order, all or nothing: when one is refused the model is left
    /// as it was before the call (the wrapper has checked types and causalities).
    fn set_all(&mut self, values: &[(u32, Value)]) -> Result<()>;
    /// Builds the simulation from the parameters (FMI's exit from initialisation mode).
    fn initialize(&mut self, start_time: f64) -> Result<()>;
    /// Advances from `t` by `h` (the wrapper has checked `t` is the model time).
    fn do_step(&mut self, t: f64, h: f64) -> std::result::Result<(), StepFailure>;
    /// Current model time.
    fn time(&self) -> f64;
    /// A deep copy, for FMU states a master can roll back to.
    fn clone_box(&self) -> Box<dyn CoSimModel>;
    /// The whole state as self-contained bytes (no pointers), versioned by the model.
    fn save(&self) -> Vec<u8>;
    /// A model restored from [`CoSimModel::save`] bytes, possibly of another process.
    fn load(&self, bytes: &[u8]) -> Result<Box<dyn CoSimModel>>;
    /// What the host may stop a running step with: the flag `fmi2CancelStep` raises and FMI 3's
    /// early-return request (its intermediate update callback). A model whose steps are short
    /// may ignore it.
    fn attach_control(&mut self, _control: crate::apparatus::RunControl) {}
}
