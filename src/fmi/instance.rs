//! One FMU instance, version-independent: the calling-sequence state machine, argument checks,
//! logging, FMU states and their serialisation. `fmi2` and `fmi3` are thin C adapters over it.
//!
//! Everything a master can get wrong is checked here once, for both FMI versions: the phase a
//! call is allowed in, value references, variable types and causalities, step times, and the
//! bytes of a serialised state. Each refusal returns [`Status::Error`] and logs why.

use std::collections::{HashMap, HashSet};
use std::sync::atomic::{AtomicUsize, Ordering};

use super::model::{Causality, CoSimModel, StepFailure, Value, VarType, Variable};
use crate::lbox::simulation::RunControl;

/// Status of an FMI call; the numeric values are those of fmi2Status and fmi3Status.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    /// fmi2OK / fmi3OK.
    Ok = 0,
    /// fmi2Warning / fmi3Warning.
    Warning = 1,
    /// fmi2Discard / fmi3Discard.
    Discard = 2,
    /// fmi2Error / fmi3Error.
    Error = 3,
    /// fmi2Fatal / fmi3Fatal.
    Fatal = 4,
}

/// Log categories declared in modelDescription.xml.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logEvents", "Progress of the simulation: initialisation, steps, flow milestones"),
    ("logStatusWarning", "Calls that returned a warning"),
    ("logStatusDiscard", "Steps the model could not complete"),
    ("logStatusError", "Refused calls and failures, with the reason"),
];

/// Where an instance is in the FMI calling sequence.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// After instantiation (and FMI 2 setup experiment): parameters may be set.
    Instantiated,
    /// Between enter and exit of initialisation mode.
    Initialization,
    /// Stepping.
    StepMode,
    /// After terminate: only getters, reset and free.
    Terminated,
    /// After an error: only getters, reset and free.
    Failed,
}

/// The logger the importer gave, wrapped: `(status, category, message)`.
pub type LogFn = Box<dyn Fn(Status, &str, &str)>;

/// A saved state of an instance (FMI's FMUstate).
pub struct SavedState {
    model: Box<dyn CoSimModel>,
    phase: Phase,
    start_time: f64,
    stop_time: Option<f64>,
    terminated: bool,
}

/// The FMU states an instance has handed out and the importer has not yet freed, behind the
/// importer's opaque pointers. fmi2FreeInstance "frees all the allocated memory ... that
/// [has] been allocated by the functions of the FMU interface" (FMI 2.0.4 §2.1.5; FMI 3.0
/// fmi3FreeInstance alike), so the states still live are freed with the instance.
///
/// The pointer an importer holds is a number, not an address: numbers come from one counter
/// for the whole library and are never reused, so a freed state's pointer stays refused even
/// when the allocator hands its memory to a new state, and a state of another instance is
/// refused too. Nothing the importer passes is ever dereferenced.
#[derive(Default)]
pub struct StateRegistry {
    live: HashMap<usize, SavedState>,
}

static NEXT_STATE: AtomicUsize = AtomicUsize::new(1);

impl StateRegistry {
    /// Keeps `saved` and returns the opaque pointer the importer holds.
    pub fn adopt(&mut self, saved: SavedState) -> *mut std::ffi::c_void {
        // A tag in the low bits keeps the numbers apart from small integers and aligned
        // addresses an importer might pass by mistake.
        let id = (NEXT_STATE.fetch_add(1, Ordering::Relaxed) << 12) | 0x5CC;
        self.live.insert(id, saved);
        id as *mut std::ffi::c_void
    }

    /// The state behind `pointer` if this registry handed it out and it is not yet freed.
    pub fn lookup(&mut self, pointer: *mut std::ffi::c_void) -> Option<&mut SavedState> {
        self.live.get_mut(&(pointer as usize))
    }

    /// Whether `pointer` is a live state of this registry.
    pub fn contains(&self, pointer: *mut std::ffi::c_void) -> bool {
        !pointer.is_null() && self.live.contains_key(&(pointer as usize))
    }

    /// Takes the state behind `pointer` out for a moment (to use it with the instance
    /// borrowed); [`StateRegistry::put_back`] returns it under the same pointer.
    pub fn take(&mut self, pointer: *mut std::ffi::c_void) -> Option<SavedState> {
        self.live.remove(&(pointer as usize))
    }

    /// Returns a state taken by [`StateRegistry::take`].
    pub fn put_back(&mut self, pointer: *mut std::ffi::c_void, state: SavedState) {
        self.live.insert(pointer as usize, state);
    }

    /// Frees the state behind `pointer`; false when it is not one of ours.
    pub fn release(&mut self, pointer: *mut std::ffi::c_void) -> bool {
        self.live.remove(&(pointer as usize)).is_some()
    }

    /// Number of states not yet freed.
    pub fn len(&self) -> usize {
        self.live.len()
    }

    /// Whether every state handed out has been freed.
    pub fn is_empty(&self) -> bool {
        self.live.is_empty()
    }
}

/// Kind and version of the serialised state format ([`crate::persist`]). 3: the serde format
/// (1 and 2 were hand-written byte layouts).
const STATE_KIND: &str = "fmu-state";
const STATE_FORMAT_VERSION: u32 = 3;

/// The build a serialised state must come from: a state is refused by a library of another
/// version, whose model layouts may differ even where the bytes happen to decode.
const BUILD: &str = concat!("libscc ", env!("CARGO_PKG_VERSION"));

/// A serialised FMU state: the model and build that wrote it, phase and flags, and the
/// model's own bytes last.
#[derive(serde::Serialize, serde::Deserialize)]
struct Envelope {
    identity: String,
    build: String,
    phase: u8,
    terminated: bool,
    start_time: f64,
    /// NaN: none.
    stop_time: f64,
    model: Vec<u8>,
}

/// One instance of the FMU.
pub struct Instance {
    /// Instance name given by the importer.
    pub name: String,
    model: Box<dyn CoSimModel>,
    factory: fn() -> Box<dyn CoSimModel>,
    phase: Phase,
    log: LogFn,
    logging_on: bool,
    categories: HashSet<String>,
    start_time: f64,
    stop_time: Option<f64>,
    terminated: bool,
    /// FMU states handed out by fmi2GetFMUstate / fmi2DeSerializeFMUstate (and FMI 3's).
    pub states: StateRegistry,
    /// The host's cancel flag and early-return request, given to every model this instance
    /// holds.
    control: RunControl,
    /// Whether the last step was cancelled or returned early (state as before it).
    returned_early: bool,
}

impl Instance {
    /// A fresh instance of the model made by `factory`.
    pub fn new(
        name: &str,
        factory: fn() -> Box<dyn CoSimModel>,
        log: LogFn,
        logging_on: bool,
    ) -> Self {
        Instance {
            name: name.to_string(),
            model: factory(),
            factory,
            phase: Phase::Instantiated,
            log,
            logging_on,
            categories: LOG_CATEGORIES.iter().map(|(c, _)| c.to_string()).collect(),
            start_time: 0.0,
            stop_time: None,
            terminated: false,
            states: StateRegistry::default(),
            control: RunControl::default(),
            returned_early: false,
        }
    }

    /// Gives the model (and every model it is replaced by) the host's early-return request.
    pub fn attach_early_return(&mut self, poll: crate::lbox::simulation::EarlyReturnPoll) {
        self.control.poll = Some(poll);
        self.model.attach_control(self.control.clone());
    }

    /// Whether the last `do_step` was cancelled or returned early, its state unchanged.
    pub fn returned_early(&self) -> bool {
        self.returned_early
    }

    /// Gives the model (and every model it is replaced by: reset, restored states) the flag
    /// a host raises to cancel a running step.
    pub fn attach_cancel(&mut self, flag: std::sync::Arc<std::sync::atomic::AtomicBool>) {
        self.control.cancel = Some(flag);
        self.model.attach_control(self.control.clone());
    }

    fn replace_model(&mut self, model: Box<dyn CoSimModel>) {
        self.model = model;
        self.model.attach_control(self.control.clone());
    }

    /// Current phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// Logs under `category` if logging is on and the category enabled. Errors are always
    /// reported: a master that switched logging off still deserves to know why a call failed.
    pub fn log(&self, status: Status, category: &str, message: &str) {
        let always = status >= Status::Error;
        if always || (self.logging_on && self.categories.contains(category)) {
            (self.log)(status, category, message);
        }
    }

    /// Logs `message` as an error and returns [`Status::Error`].
    pub fn error(&self, message: &str) -> Status {
        self.log(Status::Error, "logStatusError", message);
        Status::Error
    }

    fn require(&self, call: &str, allowed: &[Phase]) -> Result<(), Status> {
        if allowed.contains(&self.phase) {
            Ok(())
        } else {
            Err(self.error(&format!("{call} is not allowed in phase {:?}", self.phase)))
        }
    }

    /// FMI SetDebugLogging: `categories` empty means all.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Status {
        for c in categories {
            if !LOG_CATEGORIES.iter().any(|(known, _)| known == c) {
                return self.error(&format!("unknown log category '{c}'"));
            }
        }
        self.logging_on = on;
        self.categories = if categories.is_empty() {
            LOG_CATEGORIES.iter().map(|(c, _)| c.to_string()).collect()
        } else {
            categories.iter().cloned().collect()
        };
        Status::Ok
    }

    /// FMI 2 SetupExperiment (FMI 3 passes the same in EnterInitializationMode).
    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Status {
        if let Err(s) = self.require("setup experiment", &[Phase::Instantiated]) {
            return s;
        }
        if !start_time.is_finite() {
            return self.error(&format!("start time {start_time} is not finite"));
        }
        if let Some(stop) = stop_time
            && !(stop.is_finite() && stop >= start_time)
        {
            return self.error(&format!("stop time {stop} is before the start time {start_time}"));
        }
        self.start_time = start_time;
        self.stop_time = stop_time;
        Status::Ok
    }

    /// Enter initialisation mode.
    pub fn enter_initialization(&mut self) -> Status {
        if let Err(s) = self.require("enter initialization mode", &[Phase::Instantiated]) {
            return s;
        }
        self.phase = Phase::Initialization;
        Status::Ok
    }

    /// Exit initialisation mode: the model builds its simulation from the parameters.
    pub fn exit_initialization(&mut self) -> Status {
        if let Err(s) = self.require("exit initialization mode", &[Phase::Initialization]) {
            return s;
        }
        match self.model.initialize(self.start_time) {
            Ok(()) => {
                self.phase = Phase::StepMode;
                self.log(
                    Status::Ok,
                    "logEvents",
                    &format!("initialised at t = {}", self.start_time),
                );
                Status::Ok
            }
            Err(e) => {
                self.phase = Phase::Failed;
                self.error(&format!("initialization failed: {e}"))
            }
        }
    }

    /// Terminate.
    pub fn terminate(&mut self) -> Status {
        if let Err(s) = self.require("terminate", &[Phase::StepMode]) {
            return s;
        }
        self.phase = Phase::Terminated;
        Status::Ok
    }

    /// Reset to the state right after instantiation: start values, time and flags.
    pub fn reset(&mut self) -> Status {
        self.replace_model((self.factory)());
        self.phase = Phase::Instantiated;
        self.start_time = 0.0;
        self.stop_time = None;
        self.terminated = false;
        Status::Ok
    }

    fn variable(&self, vr: u32) -> Option<&'static Variable> {
        self.model.variables().iter().find(|v| v.vr == vr)
    }

    /// Reads variables of type `var_type`.
    pub fn get(&self, vrs: &[u32], var_type: VarType) -> Result<Vec<Value>, Status> {
        let mut out = Vec::with_capacity(vrs.len());
        for &vr in vrs {
            let var = self
                .variable(vr)
                .ok_or_else(|| self.error(&format!("unknown value reference {vr}")))?;
            if var.var_type != var_type {
                return Err(self.error(&format!(
                    "variable '{}' (vr {vr}) is {:?}, not {var_type:?}",
                    var.name, var.var_type
                )));
            }
            out.push(self.model.get(vr));
        }
        Ok(out)
    }

    /// Expands FMI 3 array references into their scalar elements (scalars pass through).
    pub fn expand(&self, vrs: &[u32]) -> Vec<u32> {
        let arrays = self.model.arrays();
        vrs.iter()
            .flat_map(|vr| match arrays.iter().find(|a| a.vr == *vr) {
                Some(a) => a.elements.to_vec(),
                None => vec![*vr],
            })
            .collect()
    }

    /// Writes variables; all are checked (known, type, causality, phase) before any is set, and
    /// the model refuses non-physical values. All or nothing: on error no value of the call is
    /// applied, including those before the refused one.
    pub fn set(&mut self, vrs: &[u32], values: &[Value]) -> Status {
        if vrs.len() != values.len() {
            return self.error("number of values differs from number of value references");
        }
        for (&vr, value) in vrs.iter().zip(values) {
            let Some(var) = self.variable(vr) else {
                return self.error(&format!("unknown value reference {vr}"));
            };
            if var.var_type != value.var_type() {
                return self.error(&format!(
                    "variable '{}' (vr {vr}) is {:?}, not {:?}",
                    var.name,
                    var.var_type,
                    value.var_type()
                ));
            }
            let allowed: &[Phase] = match var.causality {
                Causality::Parameter => &[Phase::Instantiated, Phase::Initialization],
                Causality::Input => &[Phase::Instantiated, Phase::Initialization, Phase::StepMode],
                Causality::Output | Causality::Independent => &[],
            };
            if !allowed.contains(&self.phase) {
                return self.error(&format!(
                    "variable '{}' ({:?}) cannot be set in phase {:?}",
                    var.name, var.causality, self.phase
                ));
            }
        }
        let pairs: Vec<(u32, Value)> = vrs.iter().copied().zip(values.iter().copied()).collect();
        match self.model.set_all(&pairs) {
            Ok(()) => Status::Ok,
            Err(e) => self.error(&format!("refused, nothing set: {e}")),
        }
    }

    /// One communication step from `t` by `h`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        if let Err(s) = self.require("do step", &[Phase::StepMode]) {
            return s;
        }
        if self.terminated {
            return self.error("the model has terminated; no further steps are possible");
        }
        if !(h.is_finite() && h > 0.0) {
            return self.error(&format!("communication step size must be positive, got {h}"));
        }
        let now = self.model.time();
        if !t.is_finite() || (t - now).abs() > 1e-9 * (1.0 + now.abs()) {
            return self
                .error(&format!("communication point {t} differs from the model time {now}"));
        }
        // FMI 2.0.4 §4.2.1: stepping past a defined stop time is an error (FMI 3 alike).
        if let Some(stop) = self.stop_time
            && now + h > stop + 1e-9 * (1.0 + stop.abs())
        {
            return self.error(&format!(
                "a step from {now} s by {h} s ends past the stop time {stop} s set by the \
                 experiment"
            ));
        }
        self.returned_early = false;
        match self.model.do_step(now, h) {
            Ok(()) => Status::Ok,
            Err(StepFailure::Discard(why)) => {
                self.terminated = true;
                self.log(Status::Discard, "logStatusDiscard", &why);
                Status::Discard
            }
            Err(StepFailure::Error(why)) => {
                self.phase = Phase::Failed;
                self.error(&why)
            }
            Err(StepFailure::Cancelled(why)) => {
                self.returned_early = true;
                self.log(Status::Discard, "logStatusDiscard", &why);
                Status::Discard
            }
        }
    }

    /// Model time (the last successful communication point).
    pub fn time(&self) -> f64 {
        self.model.time()
    }

    /// Whether the model asked to end the simulation (FMI 2 fmi2Terminated status).
    pub fn terminated(&self) -> bool {
        self.terminated
    }

    fn check_state_allowed(&self, call: &str) -> Result<(), Status> {
        self.require(
            call,
            &[Phase::Instantiated, Phase::Initialization, Phase::StepMode, Phase::Terminated],
        )
    }

    /// Where a saved state may be restored: everywhere a state may be taken, and after an
    /// error too, since rolling back to a state saved before the failure is what FMI 2.0.4
    /// allows in its Error state (and FMI 3 likewise).
    fn check_restore_allowed(&self, call: &str) -> Result<(), Status> {
        self.require(
            call,
            &[
                Phase::Instantiated,
                Phase::Initialization,
                Phase::StepMode,
                Phase::Terminated,
                Phase::Failed,
            ],
        )
    }

    /// A copy of the current state.
    pub fn get_state(&self) -> Result<SavedState, Status> {
        self.check_state_allowed("get FMU state")?;
        Ok(SavedState {
            model: self.model.clone_box(),
            phase: self.phase,
            start_time: self.start_time,
            stop_time: self.stop_time,
            terminated: self.terminated,
        })
    }

    /// Restores a state taken by [`Instance::get_state`] or deserialised.
    pub fn set_state(&mut self, state: &SavedState) -> Status {
        if let Err(s) = self.check_restore_allowed("set FMU state") {
            return s;
        }
        self.replace_model(state.model.clone_box());
        self.phase = state.phase;
        self.start_time = state.start_time;
        self.stop_time = state.stop_time;
        self.terminated = state.terminated;
        Status::Ok
    }

    /// Self-contained bytes of a saved state ([`crate::persist`]: kind, format version, the
    /// model and build that wrote it, phase and flags, the model's bytes, and a CRC-32).
    pub fn serialize(&self, state: &SavedState) -> Vec<u8> {
        let envelope = Envelope {
            identity: state.model.identity().to_string(),
            build: BUILD.to_string(),
            phase: state.phase as u8,
            terminated: state.terminated,
            start_time: state.start_time,
            stop_time: state.stop_time.unwrap_or(f64::NAN),
            model: state.model.save(),
        };
        crate::persist::encode(STATE_KIND, STATE_FORMAT_VERSION, &envelope)
    }

    /// A saved state from [`Instance::serialize`] bytes. The checksum comes first (a single
    /// flipped bit anywhere is refused), then the format version, the model and build by
    /// name, then every field (the model checks its own).
    pub fn deserialize(&self, bytes: &[u8]) -> Result<SavedState, Status> {
        let fail = |why: &str| self.error(&format!("cannot deserialize FMU state: {why}"));
        let envelope: Envelope = crate::persist::decode(STATE_KIND, STATE_FORMAT_VERSION, bytes)
            .map_err(|e| fail(e.message()))?;
        let Envelope { identity, build, phase, terminated, start_time, stop_time: stop, model } =
            envelope;
        let ours = self.model.identity();
        if identity != ours || build != BUILD {
            return Err(fail(&format!(
                "it was saved by model '{identity}' of {build}; this is model '{ours}' of {BUILD}"
            )));
        }
        let phase = match phase {
            0 => Phase::Instantiated,
            1 => Phase::Initialization,
            2 => Phase::StepMode,
            3 => Phase::Terminated,
            _ => return Err(fail("invalid phase")),
        };
        if !start_time.is_finite() {
            return Err(fail(&format!("start time {start_time} is not finite")));
        }
        if !(stop.is_nan() || (stop.is_finite() && stop >= start_time)) {
            return Err(fail(&format!("stop time {stop} is not a stop time after {start_time}")));
        }
        let model = self.model.load(&model).map_err(|e| fail(&e.to_string()))?;
        let now = model.time();
        // Before initialisation the model's clock has not been set to the start time yet.
        let running = matches!(phase, Phase::StepMode | Phase::Terminated);
        if running
            && !(now >= start_time && (stop.is_nan() || now <= stop + 1e-9 * (1.0 + stop.abs())))
        {
            return Err(fail(&format!(
                "model time {now} s lies outside the experiment [{start_time}, {stop}] s"
            )));
        }
        Ok(SavedState {
            model,
            phase,
            start_time,
            stop_time: (!stop.is_nan()).then_some(stop),
            terminated,
        })
    }
}

#[cfg(test)]
pub(crate) mod test_model {
    //! A small exact model to test the wrapper: x' = -k x, stepped exactly, with a Discard
    //! once x falls below a floor (as the L-box refuses to go on after a blow-up).
    use super::super::model::*;
    use crate::{Error, Result};

    pub const VARS: &[Variable] = &[
        Variable {
            name: "time",
            vr: 0,
            var_type: VarType::Real,
            causality: Causality::Independent,
            variability: Variability::Continuous,
            unit: "s",
            description: "",
        },
        Variable {
            name: "k",
            vr: 1,
            var_type: VarType::Real,
            causality: Causality::Input,
            variability: Variability::Continuous,
            unit: "1/s",
            description: "",
        },
        Variable {
            name: "x0",
            vr: 2,
            var_type: VarType::Real,
            causality: Causality::Parameter,
            variability: Variability::Continuous,
            unit: "",
            description: "",
        },
        Variable {
            name: "x",
            vr: 3,
            var_type: VarType::Real,
            causality: Causality::Output,
            variability: Variability::Continuous,
            unit: "",
            description: "",
        },
        Variable {
            name: "steps",
            vr: 4,
            var_type: VarType::Integer,
            causality: Causality::Output,
            variability: Variability::Continuous,
            unit: "",
            description: "",
        },
        Variable {
            name: "low",
            vr: 5,
            var_type: VarType::Boolean,
            causality: Causality::Output,
            variability: Variability::Continuous,
            unit: "",
            description: "",
        },
    ];

    #[derive(Clone, Debug, PartialEq)]
    pub struct Decay {
        pub t: f64,
        pub k: f64,
        pub x0: f64,
        pub x: f64,
        pub steps: i32,
    }

    pub fn factory() -> Box<dyn CoSimModel> {
        Box::new(Decay { t: 0.0, k: 1.0, x0: 1.0, x: 1.0, steps: 0 })
    }

    impl CoSimModel for Decay {
        fn identity(&self) -> &'static str {
            "Decay"
        }
        fn variables(&self) -> &'static [Variable] {
            VARS
        }
        fn set_all(&mut self, values: &[(u32, Value)]) -> Result<()> {
            let before = self.clone();
            for &(vr, value) in values {
                if let Err(e) = self.set(vr, value) {
                    *self = before;
                    return Err(e);
                }
            }
            Ok(())
        }
        fn get(&self, vr: u32) -> Value {
            match vr {
                0 => Value::Real(self.t),
                1 => Value::Real(self.k),
                2 => Value::Real(self.x0),
                3 => Value::Real(self.x),
                4 => Value::Integer(self.steps),
                _ => Value::Boolean(self.x < 1e-3),
            }
        }
        fn set(&mut self, vr: u32, value: Value) -> Result<()> {
            let Value::Real(v) = value else { unreachable!("wrapper checks types") };
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::InvalidArgument(format!("vr {vr} must be finite and >= 0")));
            }
            match vr {
                1 => self.k = v,
                _ => self.x0 = v,
            }
            Ok(())
        }
        fn initialize(&mut self, start_time: f64) -> Result<()> {
            self.t = start_time;
            self.x = self.x0;
            Ok(())
        }
        fn do_step(&mut self, t: f64, h: f64) -> std::result::Result<(), StepFailure> {
            if self.x < 1e-3 {
                return Err(StepFailure::Discard("x fell below 1e-3".into()));
            }
            self.x *= (-self.k * h).exp();
            self.t = t + h;
            self.steps += 1;
            Ok(())
        }
        fn time(&self) -> f64 {
            self.t
        }
        fn clone_box(&self) -> Box<dyn CoSimModel> {
            Box::new(self.clone())
        }
        fn save(&self) -> Vec<u8> {
            [self.t, self.k, self.x0, self.x, self.steps as f64]
                .iter()
                .flat_map(|v| v.to_le_bytes())
                .collect()
        }
        fn load(&self, bytes: &[u8]) -> Result<Box<dyn CoSimModel>> {
            if bytes.len() != 40 {
                return Err(Error::InvalidArgument("state must be 40 bytes".into()));
            }
            let f = |i: usize| f64::from_le_bytes(bytes[8 * i..8 * i + 8].try_into().unwrap());
            Ok(Box::new(Decay { t: f(0), k: f(1), x0: f(2), x: f(3), steps: f(4) as i32 }))
        }
    }
}

#[cfg(test)]
mod tests {
    use std::cell::RefCell;
    use std::rc::Rc;

    use super::*;

    type Messages = Rc<RefCell<Vec<(Status, String)>>>;

    fn instance() -> (Instance, Messages) {
        let log = Rc::new(RefCell::new(Vec::new()));
        let sink = log.clone();
        let inst = Instance::new(
            "test",
            test_model::factory,
            Box::new(move |s, _c, m| sink.borrow_mut().push((s, m.to_string()))),
            false,
        );
        (inst, log)
    }

    fn x(inst: &Instance) -> f64 {
        match inst.get(&[3], VarType::Real).unwrap()[0] {
            Value::Real(v) => v,
            _ => unreachable!(),
        }
    }

    fn initialised() -> Instance {
        let (mut inst, _) = instance();
        assert_eq!(inst.setup_experiment(0.0, Some(10.0)), Status::Ok);
        assert_eq!(inst.enter_initialization(), Status::Ok);
        assert_eq!(inst.exit_initialization(), Status::Ok);
        inst
    }

    #[test]
    fn calls_out_of_sequence_are_errors_with_a_logged_reason() {
        let (mut inst, log) = instance();
        assert_eq!(inst.do_step(0.0, 0.1), Status::Error);
        assert!(log.borrow().last().unwrap().1.contains("not allowed in phase Instantiated"));
        assert_eq!(inst.exit_initialization(), Status::Error);
        assert_eq!(inst.terminate(), Status::Error);
        assert_eq!(inst.phase(), Phase::Instantiated, "refused calls change nothing");
    }

    #[test]
    fn steps_follow_the_exact_solution_and_check_their_time() {
        let mut inst = initialised();
        for i in 0..10 {
            assert_eq!(inst.do_step(i as f64 * 0.1, 0.1), Status::Ok);
        }
        assert!((x(&inst) - (-1.0f64).exp()).abs() < 1e-12);
        assert_eq!(inst.do_step(0.5, 0.1), Status::Error, "wrong communication point");
        assert_eq!(inst.phase(), Phase::StepMode);
        assert_eq!(inst.do_step(inst.time(), 0.0), Status::Error, "zero step size");
        assert_eq!(inst.do_step(inst.time(), f64::NAN), Status::Error);
    }

    #[test]
    fn variables_are_checked_for_type_causality_and_value() {
        let mut inst = initialised();
        assert_eq!(inst.set(&[1], &[Value::Real(2.0)]), Status::Ok, "input in step mode");
        assert_eq!(inst.set(&[2], &[Value::Real(2.0)]), Status::Error, "parameter after init");
        assert_eq!(inst.set(&[3], &[Value::Real(2.0)]), Status::Error, "output");
        assert_eq!(inst.set(&[1], &[Value::Integer(2)]), Status::Error, "wrong type");
        assert_eq!(inst.set(&[99], &[Value::Real(2.0)]), Status::Error, "unknown vr");
        assert_eq!(inst.set(&[1], &[Value::Real(f64::NAN)]), Status::Error, "NaN refused");
        assert_eq!(inst.set(&[1], &[Value::Real(-1.0)]), Status::Error, "negative refused");
        assert!(inst.get(&[4], VarType::Real).is_err());
        assert!(inst.get(&[1234], VarType::Real).is_err());
        assert_eq!(inst.get(&[1], VarType::Real).unwrap(), vec![Value::Real(2.0)]);
    }

    #[test]
    fn a_restored_state_replays_identically() {
        let mut inst = initialised();
        inst.do_step(0.0, 0.3);
        let saved = inst.get_state().unwrap();
        inst.do_step(0.3, 0.2);
        let after = x(&inst);
        assert_eq!(inst.set_state(&saved), Status::Ok);
        assert!((inst.time() - 0.3).abs() < 1e-15);
        inst.do_step(0.3, 0.2);
        assert_eq!(x(&inst), after);
    }

    #[test]
    fn serialized_state_restores_in_a_new_instance_and_bad_bytes_are_refused() {
        let mut a = initialised();
        a.do_step(0.0, 0.4);
        let bytes = a.serialize(&a.get_state().unwrap());
        let (mut b, _) = instance();
        let state = b.deserialize(&bytes).unwrap();
        assert_eq!(b.set_state(&state), Status::Ok);
        assert_eq!(b.phase(), Phase::StepMode);
        a.do_step(0.4, 0.1);
        b.do_step(0.4, 0.1);
        assert_eq!(x(&a), x(&b));
        assert!(b.deserialize(&bytes[..bytes.len() - 1]).is_err());
        assert!(b.deserialize(b"garbage").is_err());
        // The format version (after "SCCSTATE" and the kind "fmu-state") set to 2, the
        // hand-written layout, and the checksum recomputed: refused by its version.
        let mut wrong_version = bytes[..bytes.len() - 4].to_vec();
        assert_eq!((wrong_version[8], wrong_version[18]), (9, STATE_FORMAT_VERSION as u8));
        wrong_version[18] = 2;
        let crc = crc32fast::hash(&wrong_version);
        wrong_version.extend_from_slice(&crc.to_le_bytes());
        assert!(b.deserialize(&wrong_version).is_err());
    }

    #[test]
    fn reset_restores_start_values_and_time() {
        let mut inst = initialised();
        inst.set(&[1], &[Value::Real(3.0)]);
        inst.do_step(0.0, 1.0);
        assert_eq!(inst.reset(), Status::Ok);
        assert_eq!(inst.phase(), Phase::Instantiated);
        assert_eq!(inst.time(), 0.0);
        assert_eq!(inst.get(&[1], VarType::Real).unwrap(), vec![Value::Real(1.0)]);
    }

    #[test]
    fn discard_reports_termination_and_refuses_further_steps() {
        let mut inst = initialised();
        inst.set(&[1], &[Value::Real(100.0)]);
        assert_eq!(inst.do_step(0.0, 1.0), Status::Ok);
        assert_eq!(inst.do_step(1.0, 1.0), Status::Discard);
        assert!(inst.terminated());
        assert_eq!(inst.do_step(1.0, 1.0), Status::Error);
    }

    #[test]
    fn logging_honours_switch_and_categories_but_always_reports_errors() {
        let (mut inst, log) = instance();
        inst.log(Status::Ok, "logEvents", "quiet");
        assert!(log.borrow().is_empty());
        inst.set_debug_logging(true, &["logEvents".to_string()]);
        inst.log(Status::Ok, "logEvents", "heard");
        inst.log(Status::Warning, "logStatusWarning", "not enabled");
        assert_eq!(log.borrow().len(), 1);
        assert_eq!(inst.set_debug_logging(true, &["nonsense".to_string()]), Status::Error);
        inst.set_debug_logging(false, &[]);
        inst.error("always");
        assert_eq!(log.borrow().last().unwrap().1, "always");
    }
}
