//! FMI 2.0 Co-Simulation entry points: all 34 functions an importer resolves for a CS FMU
//! (25 common + 9 co-simulation), with the standard's C signatures.
//!
//! Each function is a thin adapter over [`Instance`]: it checks its pointers, catches panics
//! (an importer must never be unwound into), and maps the result to an `fmi2Status`. Functions
//! whose capability flag is false in modelDescription.xml (directional derivatives, input
//! derivatives, asynchronous steps) return fmi2Error with a logged reason.

use std::ffi::{CString, c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use super::cabi::{self, array, integer, real, string, with_instance};
use super::instance::{Instance, Status};
use super::model::{Value, VarType};
use super::served;

type Fmi2Status = c_int;
type Fmi2Component = *mut c_void;
type Fmi2FmuState = *mut c_void;
type Fmi2Boolean = c_int;
type Fmi2String = *const c_char;

#[cfg(test)]
const FMI2_ERROR: Fmi2Status = cabi::ERROR;
const FMI2_CO_SIMULATION: c_int = 1;

/// `fmi2CallbackLogger`: variadic, printf-style.
pub type Fmi2CallbackLogger =
    unsafe extern "C" fn(*mut c_void, Fmi2String, Fmi2Status, Fmi2String, Fmi2String, ...);

/// `fmi2CallbackFunctions`.
#[repr(C)]
pub struct Fmi2CallbackFunctions {
    /// Logger.
    pub logger: Option<Fmi2CallbackLogger>,
    /// Allocator (unused: Rust owns its memory).
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    /// Deallocator (unused).
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    /// Asynchronous step callback (unused: steps are synchronous).
    pub step_finished: Option<unsafe extern "C" fn(*mut c_void, Fmi2Status)>,
    /// Importer's environment pointer, passed back to the logger.
    pub component_environment: *mut c_void,
}

/// Version string of the standard's types ("default").
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// FMI version implemented ("2.0").
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// Creates an instance; NULL (with a log line) for a wrong GUID, Model Exchange, or bad input.
///
/// # Safety
/// Pointer arguments must be NULL or valid as the FMI 2.0 standard describes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: Fmi2String,
    fmu_type: c_int,
    fmu_guid: Fmi2String,
    fmu_resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: FMI arguments are NULL or valid C strings / struct pointers.
        let name = unsafe { string(instance_name) }.unwrap_or_else(|| "SccLBox".to_string());
        let (logger, env) = match unsafe { functions.as_ref() } {
            Some(f) => (f.logger, f.component_environment),
            None => (None, std::ptr::null_mut()),
        };
        let c_name = CString::new(name.replace('\0', " ")).unwrap_or_default();
        let log = move |status: Status, category: &str, message: &str| {
            let category = CString::new(category).unwrap_or_default();
            let message = CString::new(message.replace('\0', " ")).unwrap_or_default();
            match logger {
                // SAFETY: the importer's logger takes these arguments; "%s" keeps any '%' in
                // the message from being read as a format directive.
                Some(f) => unsafe {
                    f(
                        env,
                        c_name.as_ptr(),
                        status as Fmi2Status,
                        category.as_ptr(),
                        c"%s".as_ptr(),
                        message.as_ptr(),
                    )
                },
                None => eprintln!(
                    "[{}] {category:?}: {}",
                    c_name.to_string_lossy(),
                    message.to_string_lossy()
                ),
            }
        };
        let refuse = |why: String| {
            log(Status::Error, "logStatusError", &why);
            std::ptr::null_mut()
        };
        if fmu_type != FMI2_CO_SIMULATION {
            return refuse(format!(
                "fmi2Instantiate: only Co-Simulation is supported (fmuType {fmu_type})"
            ));
        }
        // SAFETY: as above.
        let Some(guid) = (unsafe { string(fmu_guid) }) else {
            return refuse("fmi2Instantiate: fmuGUID is NULL".to_string());
        };
        let Some(factory) = served::find(&guid) else {
            return refuse(format!("fmi2Instantiate: GUID {guid} does not match this binary"));
        };
        // The L-box needs no resources; any location (a file URI, a missing folder, NULL) is fine.
        // SAFETY: as above.
        let resources = unsafe { string(fmu_resource_location) };
        let inst = Instance::new(&name, factory, Box::new(log), logging_on != 0);
        inst.log(Status::Ok, "logEvents", &format!("instantiated; resources at {resources:?}"));
        cabi::into_handle(inst)
    }))
    .unwrap_or_else(|_| {
        eprintln!("libscc fmi2Instantiate: internal error caught; returning NULL");
        std::ptr::null_mut()
    })
}

/// Frees an instance (NULL-safe).
///
/// # Safety
/// `c` must be NULL or an instance from [`fmi2Instantiate`], not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    // SAFETY: forwarded contract.
    unsafe { cabi::free_handle(c) }
}

/// Switches logging and selects categories (none given: all).
///
/// # Safety
/// `categories` must hold `n` C strings.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    with_instance("fmi2SetDebugLogging", c, |inst| {
        // SAFETY: the importer passes n strings.
        let Some(list) = (unsafe { array(categories, n) }) else {
            return inst.error("categories is NULL");
        };
        // SAFETY: each element is a C string or NULL.
        let names: Option<Vec<String>> = list.iter().map(|&s| unsafe { string(s) }).collect();
        match names {
            Some(names) => inst.set_debug_logging(logging_on != 0, &names),
            None => inst.error("a category is NULL"),
        }
    })
}

/// Start and stop time of the experiment (tolerance is not used by the SPH solver).
#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetupExperiment(
    c: Fmi2Component,
    _tolerance_defined: Fmi2Boolean,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: Fmi2Boolean,
    stop_time: f64,
) -> Fmi2Status {
    with_instance("fmi2SetupExperiment", c, |inst| {
        inst.setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time))
    })
}

/// Enters initialisation mode.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
    with_instance("fmi2EnterInitializationMode", c, Instance::enter_initialization)
}

/// Leaves initialisation mode: the simulation is built from the parameters.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
    with_instance("fmi2ExitInitializationMode", c, Instance::exit_initialization)
}

/// Ends the simulation.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
    with_instance("fmi2Terminate", c, Instance::terminate)
}

/// Back to the state after instantiation: start values, time 0.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
    with_instance("fmi2Reset", c, Instance::reset)
}

fn boolean(v: Value) -> Fmi2Boolean {
    cabi::boolean(v) as Fmi2Boolean
}

/// Reads Real variables.
///
/// # Safety
/// Arrays of `nvr` elements, as the standard requires.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: Fmi2Component,
    vr: *const u32,
    nvr: usize,
    value: *mut f64,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { cabi::get_values("fmi2GetReal", c, vr, nvr, value, nvr, VarType::Real, real) }
}

/// Reads Integer variables.
///
/// # Safety
/// Arrays of `nvr` elements, as the standard requires.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: Fmi2Component,
    vr: *const u32,
    nvr: usize,
    value: *mut c_int,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { cabi::get_values("fmi2GetInteger", c, vr, nvr, value, nvr, VarType::Integer, integer) }
}

/// Reads Boolean variables.
///
/// # Safety
/// Arrays of `nvr` elements, as the standard requires.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: Fmi2Component,
    vr: *const u32,
    nvr: usize,
    value: *mut c_int,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { cabi::get_values("fmi2GetBoolean", c, vr, nvr, value, nvr, VarType::Boolean, boolean) }
}

/// The FMU has no String variables: any reference is unknown.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetString(
    c: Fmi2Component,
    _vr: *const u32,
    nvr: usize,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    with_instance("fmi2GetString", c, |inst| {
        if nvr == 0 { Status::Ok } else { inst.error("the model has no String variables") }
    })
}

/// Writes Real parameters and inputs.
///
/// # Safety
/// Arrays of `nvr` elements, as the standard requires.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: Fmi2Component,
    vr: *const u32,
    nvr: usize,
    value: *const f64,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { cabi::set_values("fmi2SetReal", c, vr, nvr, value, nvr, Value::Real) }
}

/// Writes Integer parameters.
///
/// # Safety
/// Arrays of `nvr` elements, as the standard requires.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: Fmi2Component,
    vr: *const u32,
    nvr: usize,
    value: *const c_int,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { cabi::set_values("fmi2SetInteger", c, vr, nvr, value, nvr, Value::Integer) }
}

/// Writes Boolean parameters.
///
/// # Safety
/// Arrays of `nvr` elements, as the standard requires.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: Fmi2Component,
    vr: *const u32,
    nvr: usize,
    value: *const c_int,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        cabi::set_values("fmi2SetBoolean", c, vr, nvr, value, nvr, |b| Value::Boolean(b != 0))
    }
}

/// The FMU has no String variables.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetString(
    c: Fmi2Component,
    _vr: *const u32,
    nvr: usize,
    _value: *const Fmi2String,
) -> Fmi2Status {
    with_instance("fmi2SetString", c, |inst| {
        if nvr == 0 { Status::Ok } else { inst.error("the model has no String variables") }
    })
}

/// Saves the state into a new FMU state, or overwrites the one `*state` points to.
///
/// # Safety
/// `state` must point to NULL or to a state from this function or fmi2DeSerializeFMUstate.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { cabi::state::get("fmi2GetFMUstate", c, state) }
}

/// Restores a saved FMU state.
///
/// # Safety
/// `state` must be a state from fmi2GetFMUstate / fmi2DeSerializeFMUstate.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { cabi::state::set("fmi2SetFMUstate", c, state) }
}

/// Frees a saved FMU state and sets `*state` to NULL.
///
/// # Safety
/// `state` must point to NULL or to a state of this library.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: Fmi2Component,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { cabi::state::free("fmi2FreeFMUstate", c, state) }
}

/// Size of the serialised FMU state, bytes.
///
/// # Safety
/// `state` must be a state of this library; `size` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { cabi::state::size("fmi2SerializedFMUstateSize", c, state, size) }
}

/// Serialises an FMU state into `size` bytes at `serialized`.
///
/// # Safety
/// `serialized` must have room for `size` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Fmi2Component,
    state: Fmi2FmuState,
    serialized: *mut c_char,
    size: usize,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { cabi::state::serialize("fmi2SerializeFMUstate", c, state, serialized.cast(), size) }
}

/// Restores an FMU state from bytes, possibly written by another process.
///
/// # Safety
/// `serialized` must hold `size` bytes; `state` must point to NULL or a state of this library.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Fmi2Component,
    serialized: *const c_char,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        cabi::state::deserialize("fmi2DeSerializeFMUstate", c, serialized.cast(), size, state)
    }
}

/// Not provided (providesDirectionalDerivative="false").
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetDirectionalDerivative(
    c: Fmi2Component,
    _unknown: *const u32,
    _n_unknown: usize,
    _known: *const u32,
    _n_known: usize,
    _dv_known: *const f64,
    _dv_unknown: *mut f64,
) -> Fmi2Status {
    with_instance("fmi2GetDirectionalDerivative", c, |inst| {
        inst.error("directional derivatives are not provided by this FMU")
    })
}

/// Not supported (canInterpolateInputs="false").
#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetRealInputDerivatives(
    c: Fmi2Component,
    _vr: *const u32,
    _nvr: usize,
    _order: *const c_int,
    _value: *const f64,
) -> Fmi2Status {
    with_instance("fmi2SetRealInputDerivatives", c, |inst| {
        inst.error("input derivatives are not supported (canInterpolateInputs=false)")
    })
}

/// Not supported (maxOutputDerivativeOrder="0").
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetRealOutputDerivatives(
    c: Fmi2Component,
    _vr: *const u32,
    _nvr: usize,
    _order: *const c_int,
    _value: *mut f64,
) -> Fmi2Status {
    with_instance("fmi2GetRealOutputDerivatives", c, |inst| {
        inst.error("output derivatives are not provided (maxOutputDerivativeOrder=0)")
    })
}

/// Advances one communication step. Discard (with fmi2Terminated true) when the simulation
/// cannot continue; Error when its state is broken.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2DoStep(
    c: Fmi2Component,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: Fmi2Boolean,
) -> Fmi2Status {
    with_instance("fmi2DoStep", c, |inst| {
        inst.do_step(current_communication_point, communication_step_size)
    })
}

/// Cancels the `fmi2DoStep` another thread is running on this instance (or the next one, if
/// none is running): it returns fmi2Discard within one solver step with the state as before
/// it (fmi2LastSuccessfulTime is the step's start), and the master may step again. Steps are
/// synchronous (canRunAsynchronuously="false"), so FMI 2 names no other use of this call.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
    cabi::cancel("fmi2CancelStep", c)
}

const FMI2_DO_STEP_STATUS: c_int = 0;
const FMI2_LAST_SUCCESSFUL_TIME: c_int = 2;
const FMI2_TERMINATED: c_int = 3;

/// Asynchronous status: never pending, so this is an error.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetStatus(
    c: Fmi2Component,
    kind: c_int,
    _value: *mut Fmi2Status,
) -> Fmi2Status {
    with_instance("fmi2GetStatus", c, |inst| {
        let what =
            if kind == FMI2_DO_STEP_STATUS { "fmi2DoStepStatus" } else { "this status kind" };
        inst.error(&format!(
            "fmi2GetStatus: {what} is not available: steps never return fmi2Pending"
        ))
    })
}

/// fmi2LastSuccessfulTime: the model time.
///
/// # Safety
/// `value` must be writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut f64,
) -> Fmi2Status {
    with_instance("fmi2GetRealStatus", c, |inst| {
        if kind != FMI2_LAST_SUCCESSFUL_TIME || value.is_null() {
            return inst
                .error("fmi2GetRealStatus supports fmi2LastSuccessfulTime with a non-NULL value");
        }
        // SAFETY: non-NULL, writable per the contract.
        unsafe { value.write(inst.time()) };
        Status::Ok
    })
}

/// No Integer status kinds exist in FMI 2.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetIntegerStatus(
    c: Fmi2Component,
    _kind: c_int,
    _value: *mut c_int,
) -> Fmi2Status {
    with_instance("fmi2GetIntegerStatus", c, |inst| inst.error("no Integer status is defined"))
}

/// fmi2Terminated: whether the model asked to end the simulation.
///
/// # Safety
/// `value` must be writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    with_instance("fmi2GetBooleanStatus", c, |inst| {
        if kind != FMI2_TERMINATED || value.is_null() {
            return inst
                .error("fmi2GetBooleanStatus supports fmi2Terminated with a non-NULL value");
        }
        // SAFETY: non-NULL, writable per the contract.
        unsafe { value.write(inst.terminated() as Fmi2Boolean) };
        Status::Ok
    })
}

/// No String status kinds apply (fmi2PendingStatus needs asynchronous steps).
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetStringStatus(
    c: Fmi2Component,
    _kind: c_int,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    with_instance("fmi2GetStringStatus", c, |inst| inst.error("no String status is available"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::served::TEST_TOKEN;
    use std::ffi::CString;

    fn instantiate() -> Fmi2Component {
        let token = CString::new(TEST_TOKEN).unwrap();
        // SAFETY: valid strings; NULL callbacks are allowed (messages go to stderr).
        unsafe {
            fmi2Instantiate(
                c"t".as_ptr(),
                FMI2_CO_SIMULATION,
                token.as_ptr(),
                std::ptr::null(),
                std::ptr::null(),
                0,
                0,
            )
        }
    }

    fn x(c: Fmi2Component) -> f64 {
        let mut v = 0.0;
        assert_eq!(unsafe { fmi2GetReal(c, [3u32].as_ptr(), 1, &mut v) }, 0);
        v
    }

    #[test]
    fn wrong_guid_model_exchange_and_null_give_null_or_error() {
        let c = unsafe {
            fmi2Instantiate(
                c"t".as_ptr(),
                FMI2_CO_SIMULATION,
                c"{bad}".as_ptr(),
                std::ptr::null(),
                std::ptr::null(),
                0,
                0,
            )
        };
        assert!(c.is_null());
        let token = CString::new(TEST_TOKEN).unwrap();
        let me = unsafe {
            fmi2Instantiate(
                std::ptr::null(),
                0,
                token.as_ptr(),
                std::ptr::null(),
                std::ptr::null(),
                0,
                0,
            )
        };
        assert!(me.is_null());
        let null = std::ptr::null_mut();
        assert_eq!(fmi2DoStep(null, 0.0, 0.1, 0), FMI2_ERROR);
        assert_eq!(fmi2EnterInitializationMode(null), FMI2_ERROR);
        assert_eq!(
            unsafe { fmi2GetReal(null, std::ptr::null(), 0, std::ptr::null_mut()) },
            FMI2_ERROR
        );
        unsafe { fmi2FreeInstance(null) };
    }

    #[test]
    fn a_full_calling_sequence_with_state_round_trip() {
        let c = instantiate();
        assert!(!c.is_null());
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 0), FMI2_ERROR, "doStep before initialization");
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 5.0), 0);
        assert_eq!(fmi2EnterInitializationMode(c), 0);
        assert_eq!(fmi2ExitInitializationMode(c), 0);
        assert_eq!(fmi2DoStep(c, 0.0, 0.5, 0), 0);

        let mut state: Fmi2FmuState = std::ptr::null_mut();
        assert_eq!(unsafe { fmi2GetFMUstate(c, &mut state) }, 0);
        let mut size = 0usize;
        assert_eq!(unsafe { fmi2SerializedFMUstateSize(c, state, &mut size) }, 0);
        let mut bytes = vec![0 as c_char; size];
        assert_eq!(unsafe { fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size) }, 0);
        assert_eq!(
            unsafe { fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size - 1) },
            FMI2_ERROR
        );

        assert_eq!(fmi2DoStep(c, 0.5, 0.5, 0), 0);
        let reference = x(c);
        assert_eq!(unsafe { fmi2SetFMUstate(c, state) }, 0);
        assert_eq!(fmi2DoStep(c, 0.5, 0.5, 0), 0);
        assert_eq!(x(c), reference, "rolled back and replayed");

        let other = instantiate();
        let mut restored: Fmi2FmuState = std::ptr::null_mut();
        assert_eq!(
            unsafe { fmi2DeSerializeFMUstate(other, bytes.as_ptr(), size, &mut restored) },
            0
        );
        assert_eq!(unsafe { fmi2SetFMUstate(other, restored) }, 0);
        assert_eq!(fmi2DoStep(other, 0.5, 0.5, 0), 0);
        assert_eq!(x(other), reference, "restored in another instance");

        let mut t = 0.0;
        assert_eq!(unsafe { fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, &mut t) }, 0);
        assert_eq!(t, 1.0);
        let mut terminated = 1;
        assert_eq!(unsafe { fmi2GetBooleanStatus(c, FMI2_TERMINATED, &mut terminated) }, 0);
        assert_eq!(terminated, 0);
        assert_eq!(fmi2CancelStep(c), 0, "raises the flag (the exact model's steps are short)");
        assert_eq!(fmi2CancelStep(std::ptr::null_mut()), FMI2_ERROR);

        unsafe {
            assert_eq!(fmi2FreeFMUstate(c, &mut state), 0);
            assert!(state.is_null());
            assert_eq!(fmi2FreeFMUstate(other, &mut restored), 0);
        }
        assert_eq!(fmi2Terminate(c), 0);
        assert_eq!(fmi2Reset(c), 0);
        assert_eq!(x(c), 1.0, "reset restores start values");
        unsafe {
            fmi2FreeInstance(c);
            fmi2FreeInstance(other);
        }
    }

    #[test]
    fn a_state_of_another_instance_or_a_freed_one_is_refused_and_leftovers_go_with_the_instance() {
        let (c, other) = (instantiate(), instantiate());
        let mut state: Fmi2FmuState = std::ptr::null_mut();
        let mut kept: Fmi2FmuState = std::ptr::null_mut();
        unsafe {
            assert_eq!(fmi2GetFMUstate(c, &mut state), 0);
            assert_eq!(fmi2GetFMUstate(c, &mut kept), 0);
            assert_eq!(fmi2SetFMUstate(other, state), FMI2_ERROR, "not other's state");
            let mut size = 0usize;
            assert_eq!(fmi2SerializedFMUstateSize(other, state, &mut size), FMI2_ERROR);
            let mut alias = state;
            assert_eq!(fmi2FreeFMUstate(other, &mut alias), FMI2_ERROR);
            assert_eq!(alias, state, "a refused free leaves the pointer");
            let mut bogus: Fmi2FmuState = std::ptr::dangling_mut::<u64>().cast();
            assert_eq!(fmi2GetFMUstate(c, &mut bogus), FMI2_ERROR, "never dereferenced");
            assert_eq!(fmi2FreeFMUstate(c, &mut alias), 0);
            assert_eq!(fmi2SetFMUstate(c, state), FMI2_ERROR, "already freed");
            let mut live = 0;
            cabi::with_instance("test", c, |inst| {
                live = inst.states.len();
                Status::Ok
            });
            assert_eq!(live, 1, "`kept` is still live");
            // fmi2FreeInstance frees `kept` too (valgrind runs of the C and Python suites
            // would report it as lost otherwise).
            fmi2FreeInstance(c);
            fmi2FreeInstance(other);
        }
    }

    #[test]
    fn bad_values_and_references_are_refused() {
        let c = instantiate();
        let nan = f64::NAN;
        assert_eq!(unsafe { fmi2SetReal(c, [1u32].as_ptr(), 1, &nan) }, FMI2_ERROR);
        assert_eq!(unsafe { fmi2SetReal(c, [77u32].as_ptr(), 1, &1.0) }, FMI2_ERROR);
        let one: c_int = 1;
        assert_eq!(
            unsafe { fmi2SetInteger(c, [1u32].as_ptr(), 1, &one) },
            FMI2_ERROR,
            "wrong type"
        );
        assert_eq!(unsafe { fmi2SetReal(c, std::ptr::null(), 1, &1.0) }, FMI2_ERROR);
        assert_eq!(unsafe { fmi2GetReal(c, [3u32].as_ptr(), 1, std::ptr::null_mut()) }, FMI2_ERROR);
        assert_eq!(fmi2GetString(c, std::ptr::null(), 0, std::ptr::null_mut()), 0);
        unsafe { fmi2FreeInstance(c) };
    }
}
