//! FMI 3.0 Co-Simulation entry points: every function of the standard's C API, so that an
//! importer that resolves them all (fmpy does) loads the binary.
//!
//! Co-Simulation is served; Model Exchange and Scheduled Execution instantiation return NULL
//! with a logged reason. Functions of capabilities declared absent in modelDescription.xml
//! (event mode, clocks, configuration mode, derivatives, dependencies) return fmi3Error with a
//! logged reason. Getters and setters of types the model does not use accept empty requests.

use std::ffi::{CString, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use super::cabi::{self, CStatus, array, boolean, integer, real, string, with_instance};
use super::instance::{Instance, Status};
use super::model::{Value, VarType};
use super::served;

type Fmi3Instance = *mut c_void;
type Fmi3FmuState = *mut c_void;
type Fmi3String = *const c_char;

/// `fmi3LogMessageCallback`.
pub type Fmi3LogMessageCallback =
    unsafe extern "C" fn(*mut c_void, CStatus, Fmi3String, Fmi3String);

/// fmi3GetVersion: "3.0".
#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// Switches logging and selects categories (none given: all).
///
/// # Safety
/// `categories` must hold `n` C strings.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: Fmi3Instance,
    logging_on: bool,
    n: usize,
    categories: *const Fmi3String,
) -> CStatus {
    with_instance("fmi3SetDebugLogging", instance, |inst| {
        // SAFETY: the importer passes n strings.
        let Some(list) = (unsafe { array(categories, n) }) else {
            return inst.error("categories is NULL");
        };
        // SAFETY: each element is a C string or NULL.
        let names: Option<Vec<String>> = list.iter().map(|&s| unsafe { string(s) }).collect();
        match names {
            Some(names) => inst.set_debug_logging(logging_on, &names),
            None => inst.error("a category is NULL"),
        }
    })
}

/// Logs a refusal of an instantiation through the importer's callback (or stderr).
fn refuse_instantiation(
    env: *mut c_void,
    log: Option<Fmi3LogMessageCallback>,
    why: &str,
) -> Fmi3Instance {
    let message = CString::new(why.replace('\0', " ")).unwrap_or_default();
    match log {
        // SAFETY: the importer's callback takes these arguments.
        Some(f) => unsafe {
            f(env, Status::Error as CStatus, c"logStatusError".as_ptr(), message.as_ptr())
        },
        None => eprintln!("libscc: {why}"),
    }
    std::ptr::null_mut()
}

/// FMI 3.0's fmi3IntermediateUpdateCallback.
pub type Fmi3IntermediateUpdateCallback = unsafe extern "C" fn(
    instance_environment: *mut c_void,
    intermediate_update_time: f64,
    intermediate_variable_set_requested: bool,
    intermediate_variable_get_allowed: bool,
    intermediate_step_finished: bool,
    can_return_early: bool,
    early_return_requested: *mut bool,
    early_return_time: *mut f64,
) -> ();

/// The importer's intermediate update as the model's early-return request: asked at every
/// measurement of a step (5 ms of simulated time), with no variable access allowed during the
/// callback (the step holds the instance). A requested early return ends the step with the
/// state as before it, so `lastSuccessfulTime` is the step's start whatever time was asked.
fn early_return_poll(
    update: Fmi3IntermediateUpdateCallback,
    env: *mut c_void,
) -> crate::lbox::simulation::EarlyReturnPoll {
    // The environment is the importer's opaque pointer, handed back unchanged on the thread
    // that runs the step; it is never dereferenced here.
    let env = env as usize;
    crate::lbox::simulation::EarlyReturnPoll(std::sync::Arc::new(move |time: f64| {
        let (mut requested, mut at) = (false, time);
        // SAFETY: the importer's callback takes these arguments; the out-pointers are ours.
        unsafe {
            update(env as *mut c_void, time, false, false, true, true, &mut requested, &mut at)
        };
        requested
    }))
}

/// Creates a Co-Simulation instance; NULL (with a log line) for a wrong instantiation token.
///
/// # Safety
/// Pointer arguments must be NULL or valid as the FMI 3.0 standard describes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: Fmi3String,
    instantiation_token: Fmi3String,
    resource_path: Fmi3String,
    _visible: bool,
    logging_on: bool,
    event_mode_used: bool,
    early_return_allowed: bool,
    _required_intermediate_variables: *const u32,
    _n_required_intermediate_variables: usize,
    instance_environment: *mut c_void,
    log_message: Option<Fmi3LogMessageCallback>,
    intermediate_update: Option<Fmi3IntermediateUpdateCallback>,
) -> Fmi3Instance {
    catch_unwind(AssertUnwindSafe(|| {
        let env = instance_environment;
        if event_mode_used {
            return refuse_instantiation(env, log_message, "fmi3InstantiateCoSimulation: event mode is not supported (hasEventMode=false)");
        }
        // SAFETY: FMI arguments are NULL or valid C strings.
        let Some(token) = (unsafe { string(instantiation_token) }) else {
            return refuse_instantiation(env, log_message, "fmi3InstantiateCoSimulation: instantiationToken is NULL");
        };
        let Some(factory) = served::find(&token) else {
            return refuse_instantiation(
                env,
                log_message,
                &format!("fmi3InstantiateCoSimulation: instantiationToken {token} does not match this binary"),
            );
        };
        // SAFETY: as above.
        let name = unsafe { string(instance_name) }.unwrap_or_else(|| served::MODEL_IDENTIFIER.to_string());
        let resources = unsafe { string(resource_path) };
        let log = move |status: Status, category: &str, message: &str| {
            let category = CString::new(category).unwrap_or_default();
            let message = CString::new(message.replace('\0', " ")).unwrap_or_default();
            match log_message {
                // SAFETY: the importer's callback takes these arguments.
                Some(f) => unsafe { f(env, status as CStatus, category.as_ptr(), message.as_ptr()) },
                None => eprintln!("{category:?}: {}", message.to_string_lossy()),
            }
        };
        let mut inst = Instance::new(&name, factory, Box::new(log), logging_on);
        inst.log(Status::Ok, "logEvents", &format!("instantiated; resources at {resources:?}"));
        if early_return_allowed && let Some(update) = intermediate_update {
            inst.attach_early_return(early_return_poll(update, env));
        }
        cabi::into_handle(inst)
    }))
    .unwrap_or_else(|_| {
        eprintln!("libscc fmi3InstantiateCoSimulation: internal error caught; returning NULL");
        std::ptr::null_mut()
    })
}

/// Model Exchange is not provided: NULL with a logged reason.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3InstantiateModelExchange(
    _instance_name: Fmi3String,
    _instantiation_token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: bool,
    _logging_on: bool,
    instance_environment: *mut c_void,
    log_message: Option<Fmi3LogMessageCallback>,
) -> Fmi3Instance {
    catch_unwind(AssertUnwindSafe(|| {
        refuse_instantiation(
            instance_environment,
            log_message,
            "this FMU provides Co-Simulation only",
        )
    }))
    .unwrap_or(std::ptr::null_mut())
}

/// Scheduled Execution is not provided: NULL with a logged reason.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3InstantiateScheduledExecution(
    _instance_name: Fmi3String,
    _instantiation_token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: bool,
    _logging_on: bool,
    instance_environment: *mut c_void,
    log_message: Option<Fmi3LogMessageCallback>,
    _clock_update: *const c_void,
    _lock_preemption: *const c_void,
    _unlock_preemption: *const c_void,
) -> Fmi3Instance {
    catch_unwind(AssertUnwindSafe(|| {
        refuse_instantiation(
            instance_environment,
            log_message,
            "this FMU provides Co-Simulation only",
        )
    }))
    .unwrap_or(std::ptr::null_mut())
}

/// Frees an instance (NULL-safe).
///
/// # Safety
/// `instance` must be NULL or from fmi3InstantiateCoSimulation, not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(instance: Fmi3Instance) {
    // SAFETY: forwarded contract.
    unsafe { cabi::free_handle(instance) }
}

/// Enters initialisation mode with the experiment's start and stop time.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3EnterInitializationMode(
    instance: Fmi3Instance,
    _tolerance_defined: bool,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: bool,
    stop_time: f64,
) -> CStatus {
    with_instance("fmi3EnterInitializationMode", instance, |inst| {
        match inst.setup_experiment(start_time, stop_time_defined.then_some(stop_time)) {
            Status::Ok => inst.enter_initialization(),
            refused => refused,
        }
    })
}

/// Leaves initialisation mode into step mode.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3ExitInitializationMode(instance: Fmi3Instance) -> CStatus {
    with_instance("fmi3ExitInitializationMode", instance, Instance::exit_initialization)
}

/// Ends the simulation.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3Terminate(instance: Fmi3Instance) -> CStatus {
    with_instance("fmi3Terminate", instance, Instance::terminate)
}

/// Back to the state after instantiation: start values, time 0.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3Reset(instance: Fmi3Instance) -> CStatus {
    with_instance("fmi3Reset", instance, Instance::reset)
}

/// Reads Float64 variables (arrays expanded).
///
/// # Safety
/// `vr` holds `nvr` references, `values` room for `n_values`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: Fmi3Instance,
    vr: *const u32,
    nvr: usize,
    values: *mut f64,
    n_values: usize,
) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe {
        cabi::get_values("fmi3GetFloat64", instance, vr, nvr, values, n_values, VarType::Real, real)
    }
}

/// Reads Int32 variables (arrays expanded).
///
/// # Safety
/// `vr` holds `nvr` references, `values` room for `n_values`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetInt32(
    instance: Fmi3Instance,
    vr: *const u32,
    nvr: usize,
    values: *mut i32,
    n_values: usize,
) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe {
        cabi::get_values(
            "fmi3GetInt32",
            instance,
            vr,
            nvr,
            values,
            n_values,
            VarType::Integer,
            integer,
        )
    }
}

/// Reads Boolean variables.
///
/// # Safety
/// `vr` holds `nvr` references, `values` room for `n_values`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetBoolean(
    instance: Fmi3Instance,
    vr: *const u32,
    nvr: usize,
    values: *mut bool,
    n_values: usize,
) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe {
        cabi::get_values(
            "fmi3GetBoolean",
            instance,
            vr,
            nvr,
            values,
            n_values,
            VarType::Boolean,
            boolean,
        )
    }
}

/// Writes Float64 parameters and inputs.
///
/// # Safety
/// `vr` holds `nvr` references, `values` `n_values` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: Fmi3Instance,
    vr: *const u32,
    nvr: usize,
    values: *const f64,
    n_values: usize,
) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe { cabi::set_values("fmi3SetFloat64", instance, vr, nvr, values, n_values, Value::Real) }
}

/// Writes Int32 parameters.
///
/// # Safety
/// `vr` holds `nvr` references, `values` `n_values` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetInt32(
    instance: Fmi3Instance,
    vr: *const u32,
    nvr: usize,
    values: *const i32,
    n_values: usize,
) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe { cabi::set_values("fmi3SetInt32", instance, vr, nvr, values, n_values, Value::Integer) }
}

/// Writes Boolean parameters.
///
/// # Safety
/// `vr` holds `nvr` references, `values` `n_values` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetBoolean(
    instance: Fmi3Instance,
    vr: *const u32,
    nvr: usize,
    values: *const bool,
    n_values: usize,
) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe {
        cabi::set_values("fmi3SetBoolean", instance, vr, nvr, values, n_values, Value::Boolean)
    }
}

/// Getters and setters of the types the model has no variables of: an empty request is fine,
/// any value reference is unknown.
macro_rules! no_variables_of_type {
    ($($name:ident($values:ty) $what:literal;)*) => {$(
        #[doc = concat!("The model has no ", $what, " variables: only empty requests succeed.")]
        #[unsafe(no_mangle)]
        pub extern "C" fn $name(instance: Fmi3Instance, _vr: *const u32, nvr: usize, _values: $values, _n_values: usize) -> CStatus {
            with_instance(stringify!($name), instance, |inst| {
                if nvr == 0 { Status::Ok } else { inst.error(concat!("the model has no ", $what, " variables")) }
            })
        }
    )*};
}

no_variables_of_type! {
    fmi3GetFloat32(*mut f32) "Float32";
    fmi3GetInt8(*mut i8) "Int8";
    fmi3GetUInt8(*mut u8) "UInt8";
    fmi3GetInt16(*mut i16) "Int16";
    fmi3GetUInt16(*mut u16) "UInt16";
    fmi3GetUInt32(*mut u32) "UInt32";
    fmi3GetInt64(*mut i64) "Int64";
    fmi3GetUInt64(*mut u64) "UInt64";
    fmi3GetString(*mut Fmi3String) "String";
    fmi3SetFloat32(*const f32) "Float32";
    fmi3SetInt8(*const i8) "Int8";
    fmi3SetUInt8(*const u8) "UInt8";
    fmi3SetInt16(*const i16) "Int16";
    fmi3SetUInt16(*const u16) "UInt16";
    fmi3SetUInt32(*const u32) "UInt32";
    fmi3SetInt64(*const i64) "Int64";
    fmi3SetUInt64(*const u64) "UInt64";
    fmi3SetString(*const Fmi3String) "String";
}

/// The model has no Binary variables: only empty requests succeed.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetBinary(
    instance: Fmi3Instance,
    _vr: *const u32,
    nvr: usize,
    _sizes: *mut usize,
    _values: *mut *const u8,
    _n_values: usize,
) -> CStatus {
    with_instance("fmi3GetBinary", instance, |inst| {
        if nvr == 0 { Status::Ok } else { inst.error("the model has no Binary variables") }
    })
}

/// The model has no Binary variables: only empty requests succeed.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetBinary(
    instance: Fmi3Instance,
    _vr: *const u32,
    nvr: usize,
    _sizes: *const usize,
    _values: *const *const u8,
    _n_values: usize,
) -> CStatus {
    with_instance("fmi3SetBinary", instance, |inst| {
        if nvr == 0 { Status::Ok } else { inst.error("the model has no Binary variables") }
    })
}

/// Functions of capabilities this FMU does not declare: fmi3Error with a logged reason.
macro_rules! unsupported {
    ($($name:ident($($arg:ident: $ty:ty),*) $why:literal;)*) => {$(
        #[doc = concat!("Not supported: ", $why, ". Returns fmi3Error with a logged reason.")]
        #[unsafe(no_mangle)]
        pub extern "C" fn $name(instance: Fmi3Instance, $($arg: $ty),*) -> CStatus {
            $(let _ = $arg;)*
            with_instance(stringify!($name), instance, |inst| inst.error(concat!(stringify!($name), ": ", $why)))
        }
    )*};
}

unsupported! {
    fmi3EnterEventMode() "the FMU has no event mode";
    fmi3GetClock(vr: *const u32, nvr: usize, values: *mut bool) "the model has no clocks";
    fmi3SetClock(vr: *const u32, nvr: usize, values: *const bool) "the model has no clocks";
    fmi3GetNumberOfVariableDependencies(vr: u32, n: *mut usize) "dependencies are not provided";
    fmi3GetVariableDependencies(dependent: u32, element_indices_of_dependent: *mut usize, independents: *mut u32, element_indices_of_independents: *mut usize, dependency_kinds: *mut i32, n: usize) "dependencies are not provided";
    fmi3GetDirectionalDerivative(unknowns: *const u32, n_unknowns: usize, knowns: *const u32, n_knowns: usize, seed: *const f64, n_seed: usize, sensitivity: *mut f64, n_sensitivity: usize) "directional derivatives are not provided";
    fmi3GetAdjointDerivative(unknowns: *const u32, n_unknowns: usize, knowns: *const u32, n_knowns: usize, seed: *const f64, n_seed: usize, sensitivity: *mut f64, n_sensitivity: usize) "adjoint derivatives are not provided";
    fmi3EnterConfigurationMode() "the model has no structural parameters";
    fmi3ExitConfigurationMode() "the model has no structural parameters";
    fmi3GetIntervalDecimal(vr: *const u32, nvr: usize, intervals: *mut f64, qualifiers: *mut i32) "the model has no clocks";
    fmi3GetIntervalFraction(vr: *const u32, nvr: usize, counters: *mut u64, resolutions: *mut u64, qualifiers: *mut i32) "the model has no clocks";
    fmi3GetShiftDecimal(vr: *const u32, nvr: usize, shifts: *mut f64) "the model has no clocks";
    fmi3GetShiftFraction(vr: *const u32, nvr: usize, counters: *mut u64, resolutions: *mut u64) "the model has no clocks";
    fmi3SetIntervalDecimal(vr: *const u32, nvr: usize, intervals: *const f64) "the model has no clocks";
    fmi3SetIntervalFraction(vr: *const u32, nvr: usize, counters: *const u64, resolutions: *const u64) "the model has no clocks";
    fmi3SetShiftDecimal(vr: *const u32, nvr: usize, shifts: *const f64) "the model has no clocks";
    fmi3SetShiftFraction(vr: *const u32, nvr: usize, counters: *const u64, resolutions: *const u64) "the model has no clocks";
    fmi3EvaluateDiscreteStates() "the FMU has no event mode";
    fmi3UpdateDiscreteStates(discrete_states_need_update: *mut bool, terminate_simulation: *mut bool, nominals_changed: *mut bool, values_changed: *mut bool, next_event_time_defined: *mut bool, next_event_time: *mut f64) "the FMU has no event mode";
    fmi3EnterContinuousTimeMode() "Model Exchange is not provided";
    fmi3CompletedIntegratorStep(no_set_fmu_state_prior: bool, enter_event_mode: *mut bool, terminate_simulation: *mut bool) "Model Exchange is not provided";
    fmi3SetTime(time: f64) "Model Exchange is not provided";
    fmi3SetContinuousStates(states: *const f64, n: usize) "Model Exchange is not provided";
    fmi3GetContinuousStateDerivatives(derivatives: *mut f64, n: usize) "Model Exchange is not provided";
    fmi3GetEventIndicators(indicators: *mut f64, n: usize) "Model Exchange is not provided";
    fmi3GetContinuousStates(states: *mut f64, n: usize) "Model Exchange is not provided";
    fmi3GetNominalsOfContinuousStates(nominals: *mut f64, n: usize) "Model Exchange is not provided";
    fmi3GetNumberOfEventIndicators(n: *mut usize) "Model Exchange is not provided";
    fmi3GetNumberOfContinuousStates(n: *mut usize) "Model Exchange is not provided";
    fmi3EnterStepMode() "the FMU has no event mode, so it is in step mode after initialisation";
    fmi3GetOutputDerivatives(vr: *const u32, nvr: usize, orders: *const i32, values: *mut f64, n_values: usize) "output derivatives are not provided";
    fmi3ActivateModelPartition(clock: u32, activation_time: f64) "Scheduled Execution is not provided";
}

/// Saves the state into a new FMU state, or overwrites the one `*state` points to.
///
/// # Safety
/// `state` must point to NULL or to a state of this library.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: Fmi3Instance,
    state: *mut Fmi3FmuState,
) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe { cabi::state::get("fmi3GetFMUState", instance, state) }
}

/// Restores a saved FMU state.
///
/// # Safety
/// `state` must be a state of this library.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFMUState(instance: Fmi3Instance, state: Fmi3FmuState) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe { cabi::state::set("fmi3SetFMUState", instance, state) }
}

/// Frees a saved FMU state and sets `*state` to NULL.
///
/// # Safety
/// `state` must point to NULL or to a state of this library.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: Fmi3Instance,
    state: *mut Fmi3FmuState,
) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe { cabi::state::free("fmi3FreeFMUState", instance, state) }
}

/// Size of the serialised FMU state, bytes.
///
/// # Safety
/// `state` must be a state of this library; `size` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: Fmi3Instance,
    state: Fmi3FmuState,
    size: *mut usize,
) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe { cabi::state::size("fmi3SerializedFMUStateSize", instance, state, size) }
}

/// Serialises an FMU state into `size` bytes.
///
/// # Safety
/// `serialized` must have room for `size` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: Fmi3Instance,
    state: Fmi3FmuState,
    serialized: *mut u8,
    size: usize,
) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe { cabi::state::serialize("fmi3SerializeFMUState", instance, state, serialized, size) }
}

/// Restores an FMU state from bytes, possibly written by another process.
///
/// # Safety
/// `serialized` must hold `size` bytes; `state` must point to NULL or a state of this library.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: Fmi3Instance,
    serialized: *const u8,
    size: usize,
    state: *mut Fmi3FmuState,
) -> CStatus {
    // SAFETY: forwarded contract.
    unsafe {
        cabi::state::deserialize("fmi3DeserializeFMUState", instance, serialized, size, state)
    }
}

/// Advances one communication step; `terminate_simulation` reports a model that cannot go
/// on (status fmi3Discard), `last_successful_time` the time reached.
///
/// # Safety
/// The out-pointers must be NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    instance: Fmi3Instance,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: bool,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> CStatus {
    with_instance("fmi3DoStep", instance, |inst| {
        let mut status = inst.do_step(current_communication_point, communication_step_size);
        // A step the importer asked to end early is an early return, not a failure.
        let returned_early = status == Status::Discard && inst.returned_early();
        if returned_early {
            status = Status::Ok;
        }
        // SAFETY: each out-pointer is NULL or writable per the contract.
        unsafe {
            if let Some(p) = event_handling_needed.as_mut() {
                *p = false;
            }
            if let Some(p) = terminate_simulation.as_mut() {
                *p = inst.terminated();
            }
            if let Some(p) = early_return.as_mut() {
                *p = returned_early;
            }
            if let Some(p) = last_successful_time.as_mut() {
                *p = inst.time();
            }
        }
        status
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::served::TEST_TOKEN;

    fn instantiate() -> Fmi3Instance {
        let token = CString::new(TEST_TOKEN).unwrap();
        // SAFETY: valid strings; NULL callbacks are allowed.
        unsafe {
            fmi3InstantiateCoSimulation(
                c"t".as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                false,
                false,
                false,
                false,
                std::ptr::null(),
                0,
                std::ptr::null_mut(),
                None,
                None,
            )
        }
    }

    #[test]
    fn steps_states_and_refusals_through_the_c_entry_points() {
        let c = instantiate();
        assert!(!c.is_null());
        assert_eq!(fmi3EnterInitializationMode(c, false, 0.0, 0.0, true, 2.0), 0);
        assert_eq!(fmi3ExitInitializationMode(c), 0);
        let (mut ev, mut term, mut early, mut t) = (true, true, true, -1.0);
        let mut step = |c, t0, h, t: &mut f64, term: &mut bool| unsafe {
            fmi3DoStep(c, t0, h, false, &mut ev, term, &mut early, t)
        };
        assert_eq!(step(c, 0.0, 0.5, &mut t, &mut term), 0);
        assert_eq!(t, 0.5);
        assert!(!term);
        let mut state: Fmi3FmuState = std::ptr::null_mut();
        assert_eq!(unsafe { fmi3GetFMUState(c, &mut state) }, 0);
        assert_eq!(step(c, 0.5, 0.5, &mut t, &mut term), 0);
        let mut x = [0.0];
        assert_eq!(unsafe { fmi3GetFloat64(c, [3u32].as_ptr(), 1, x.as_mut_ptr(), 1) }, 0);
        assert!((x[0] - (-1.0f64).exp()).abs() < 1e-12);
        assert_eq!(
            unsafe { fmi3GetFloat64(c, [3u32].as_ptr(), 1, x.as_mut_ptr(), 2) },
            cabi::ERROR,
            "count mismatch"
        );
        assert_eq!(unsafe { fmi3SetFMUState(c, state) }, 0);
        let mut back = [0.0];
        unsafe { fmi3GetFloat64(c, [0u32].as_ptr(), 1, back.as_mut_ptr(), 1) };
        assert_eq!(back[0], 0.5, "time rolled back");
        assert_eq!(unsafe { fmi3FreeFMUState(c, &mut state) }, 0);
        assert_eq!(fmi3EnterEventMode(c), cabi::ERROR);
        assert_eq!(fmi3GetInt8(c, std::ptr::null(), 0, std::ptr::null_mut(), 0), 0);
        assert_eq!(fmi3GetInt8(c, [1u32].as_ptr(), 1, std::ptr::null_mut(), 1), cabi::ERROR);
        assert_eq!(fmi3Terminate(c), 0);
        unsafe { fmi3FreeInstance(c) };
    }

    #[test]
    fn wrong_token_and_other_interface_types_give_null() {
        let null = unsafe {
            fmi3InstantiateCoSimulation(
                c"t".as_ptr(),
                c"{nope}".as_ptr(),
                std::ptr::null(),
                false,
                false,
                false,
                false,
                std::ptr::null(),
                0,
                std::ptr::null_mut(),
                None,
                None,
            )
        };
        assert!(null.is_null());
        let me = fmi3InstantiateModelExchange(
            std::ptr::null(),
            std::ptr::null(),
            std::ptr::null(),
            false,
            false,
            std::ptr::null_mut(),
            None,
        );
        assert!(me.is_null());
        assert_eq!(do_step_on_null(), cabi::ERROR);
    }

    fn do_step_on_null() -> CStatus {
        unsafe {
            fmi3DoStep(
                std::ptr::null_mut(),
                0.0,
                0.1,
                false,
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                std::ptr::null_mut(),
            )
        }
    }
}
