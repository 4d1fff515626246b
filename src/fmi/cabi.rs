//! Helpers shared by the FMI 2 and FMI 3 entry points: panic guards, instance pointers,
//! C strings and arrays, and the getters/setters common to both versions. Both standards
//! number their statuses alike (OK 0 ... Fatal 4), so one `c_int` status serves both.

use std::cell::UnsafeCell;
use std::ffi::{CStr, c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use super::instance::{Instance, Status};
use super::model::{Value, VarType};

/// An fmi2Status / fmi3Status.
pub type CStatus = c_int;

/// Error status.
pub const ERROR: CStatus = Status::Error as CStatus;

/// Runs `body`, turning a panic into an error status (logged to stderr: the instance may be
/// unusable, and no importer may be unwound into).
pub fn guarded(call: &str, body: impl FnOnce() -> CStatus) -> CStatus {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or_else(|_| {
        eprintln!("libscc {call}: internal error caught; returning an error status");
        ERROR
    })
}

/// What the importer's instance pointer points to: the instance, and its cancel flag apart
/// from it, so that `fmi2CancelStep` from another thread can raise the flag while `fmi2DoStep`
/// holds the instance (the only call FMI allows to overlap another on one instance).
pub struct Handle {
    cancel: Arc<AtomicBool>,
    instance: UnsafeCell<Instance>,
}

/// Runs `body` on the instance behind `c`; NULL is an error.
pub fn with_instance(
    call: &str,
    c: *mut c_void,
    body: impl FnOnce(&mut Instance) -> Status,
) -> CStatus {
    guarded(call, || {
        // SAFETY: FMI requires `c` to be NULL or an instance this library created and has not
        // freed, and calls on one instance not to overlap (but for the cancel flag, which is
        // outside the cell); NULL is handled.
        match unsafe { c.cast::<Handle>().as_ref() } {
            Some(handle) => body(unsafe { &mut *handle.instance.get() }) as CStatus,
            None => {
                eprintln!("libscc {call}: NULL instance");
                ERROR
            }
        }
    })
}

/// Raises the cancel flag of the instance behind `c` without touching the instance.
pub fn cancel(call: &str, c: *mut c_void) -> CStatus {
    guarded(call, || {
        // SAFETY: as in `with_instance`; only the flag, an atomic, is accessed.
        match unsafe { c.cast::<Handle>().as_ref() } {
            Some(handle) => {
                handle.cancel.store(true, Ordering::Release);
                Status::Ok as CStatus
            }
            None => {
                eprintln!("libscc {call}: NULL instance");
                ERROR
            }
        }
    })
}

/// Boxes an instance for the importer.
pub fn into_handle(mut inst: Instance) -> *mut c_void {
    let cancel = Arc::new(AtomicBool::new(false));
    inst.attach_cancel(cancel.clone());
    Box::into_raw(Box::new(Handle { cancel, instance: UnsafeCell::new(inst) })).cast()
}

/// Frees a handle from [`into_handle`] (NULL-safe).
///
/// # Safety
/// `c` must be NULL or a handle from [`into_handle`], not used afterwards.
pub unsafe fn free_handle(c: *mut c_void) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        if !c.is_null() {
            // SAFETY: created by Box::into_raw in into_handle.
            drop(unsafe { Box::from_raw(c.cast::<Handle>()) });
        }
    }));
}

/// Reads a C string argument, None for NULL.
///
/// # Safety
/// `s` must be NULL or a NUL-terminated string.
pub unsafe fn string(s: *const c_char) -> Option<String> {
    // SAFETY: per the function contract.
    (!s.is_null()).then(|| unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
}

/// Borrows `n` elements at `p`; NULL with n > 0 gives None.
///
/// # Safety
/// `p` must be NULL or point to `n` readable elements.
pub unsafe fn array<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        return Some(&[]);
    }
    // SAFETY: non-NULL and the caller promises n elements.
    (!p.is_null()).then(|| unsafe { std::slice::from_raw_parts(p, n) })
}

/// Getter body: reads the variables of `var_type` behind `vrs` (FMI 3 arrays expanded) into
/// `n_values` slots at `out`, converting each with `put`. The count must match exactly.
///
/// # Safety
/// `vr` must hold `nvr` references, `out` room for `n_values` values.
#[allow(clippy::too_many_arguments)] // mirrors the FMI getter signature plus the conversion
pub unsafe fn get_values<T>(
    call: &str,
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    out: *mut T,
    n_values: usize,
    var_type: VarType,
    put: fn(Value) -> T,
) -> CStatus {
    with_instance(call, c, |inst| {
        // SAFETY: the importer passes nvr references.
        let Some(vrs) = (unsafe { array(vr, nvr) }) else { return inst.error("vr is NULL") };
        let scalars = inst.expand(vrs);
        if scalars.len() != n_values {
            return inst.error(&format!(
                "{} values are referenced but room for {n_values} given",
                scalars.len()
            ));
        }
        if n_values > 0 && out.is_null() {
            return inst.error("values is NULL");
        }
        match inst.get(&scalars, var_type) {
            Ok(values) => {
                for (i, v) in values.into_iter().enumerate() {
                    // SAFETY: room for n_values values, checked non-NULL.
                    unsafe { out.add(i).write(put(v)) };
                }
                Status::Ok
            }
            Err(status) => status,
        }
    })
}

/// Setter body: writes `n_values` values at `values` to the variables behind `vrs`.
///
/// # Safety
/// `vr` must hold `nvr` references and `values` `n_values` values.
pub unsafe fn set_values<T: Copy>(
    call: &str,
    c: *mut c_void,
    vr: *const u32,
    nvr: usize,
    values: *const T,
    n_values: usize,
    wrap: fn(T) -> Value,
) -> CStatus {
    with_instance(call, c, |inst| {
        // SAFETY: the importer passes nvr references and n_values values.
        let (Some(vrs), Some(vals)) =
            (unsafe { array(vr, nvr) }, unsafe { array(values, n_values) })
        else {
            return inst.error("vr or values is NULL");
        };
        let scalars = inst.expand(vrs);
        if scalars.len() != vals.len() {
            return inst.error(&format!(
                "{} values are referenced but {} given",
                scalars.len(),
                vals.len()
            ));
        }
        let wrapped: Vec<Value> = vals.iter().map(|&v| wrap(v)).collect();
        inst.set(&scalars, &wrapped)
    })
}

/// The f64 of a Real value.
pub fn real(v: Value) -> f64 {
    if let Value::Real(x) = v { x } else { f64::NAN }
}

/// The i32 of an Integer value.
pub fn integer(v: Value) -> i32 {
    if let Value::Integer(x) = v { x } else { 0 }
}

/// The bool of a Boolean value.
pub fn boolean(v: Value) -> bool {
    matches!(v, Value::Boolean(true))
}

/// The FMU-state functions, identical in FMI 2 and FMI 3 but for their names. A state is a
/// [`SavedState`] behind the importer's opaque pointer, a number registered with the instance
/// that made it ([`StateRegistry`](crate::fmi::instance::StateRegistry)): a pointer the
/// instance did not hand out, or has freed, is refused, and states the importer never frees
/// are freed with the instance.
pub mod state {
    use super::*;
    use crate::fmi::instance::SavedState;

    const FOREIGN: &str = "FMUstate was not made by this instance (or was already freed)";

    /// Puts the state `make` produces into `*state`: over the state it points to, or as a new
    /// registered one when it is NULL. A pointer this instance did not hand out is refused
    /// before `make` runs.
    ///
    /// # Safety
    /// `state` must be NULL or point to a writable pointer.
    unsafe fn store(
        inst: &mut Instance,
        state: *mut *mut c_void,
        make: impl FnOnce(&Instance) -> Result<SavedState, Status>,
    ) -> Status {
        if state.is_null() {
            return inst.error("FMUstate is NULL");
        }
        // SAFETY: `state` is non-NULL and writable per the contract.
        let current = unsafe { *state };
        if !current.is_null() && !inst.states.contains(current) {
            return inst.error(FOREIGN);
        }
        match make(inst) {
            Ok(saved) => {
                match inst.states.lookup(current) {
                    Some(existing) => *existing = saved,
                    // SAFETY: `state` is non-NULL and writable per the contract.
                    None => unsafe { *state = inst.states.adopt(saved) },
                }
                Status::Ok
            }
            Err(status) => status,
        }
    }

    /// Saves the state into a new FMU state, or overwrites the one `*state` points to.
    ///
    /// # Safety
    /// `state` must be NULL or point to a writable pointer.
    pub unsafe fn get(call: &str, c: *mut c_void, state: *mut *mut c_void) -> CStatus {
        with_instance(call, c, |inst| {
            // SAFETY: `state` is NULL or writable per the contract.
            unsafe { store(inst, state, Instance::get_state) }
        })
    }

    /// Restores a saved FMU state.
    ///
    /// # Safety
    /// `state` may be any pointer: only the instance's own states are dereferenced.
    pub unsafe fn set(call: &str, c: *mut c_void, state: *mut c_void) -> CStatus {
        with_instance(call, c, |inst| {
            if state.is_null() {
                return inst.error("FMUstate is NULL");
            }
            match inst.states.take(state) {
                Some(saved) => {
                    let status = inst.set_state(&saved);
                    inst.states.put_back(state, saved);
                    status
                }
                None => inst.error(FOREIGN),
            }
        })
    }

    /// Frees a saved FMU state and sets `*state` to NULL.
    ///
    /// # Safety
    /// `state` must be NULL or point to a writable pointer.
    pub unsafe fn free(call: &str, c: *mut c_void, state: *mut *mut c_void) -> CStatus {
        with_instance(call, c, |inst| {
            if state.is_null() {
                return inst.error("FMUstate is NULL");
            }
            // SAFETY: `state` is non-NULL and writable per the contract.
            let current = unsafe { *state };
            if current.is_null() {
                return Status::Ok;
            }
            if !inst.states.release(current) {
                return inst.error(FOREIGN);
            }
            // SAFETY: as above.
            unsafe { *state = std::ptr::null_mut() };
            Status::Ok
        })
    }

    /// Size of the serialised FMU state, bytes.
    ///
    /// # Safety
    /// `size` must be NULL or writable; `state` may be any pointer.
    pub unsafe fn size(
        call: &str,
        c: *mut c_void,
        state: *mut c_void,
        size: *mut usize,
    ) -> CStatus {
        with_instance(call, c, |inst| {
            if state.is_null() || size.is_null() {
                return inst.error("FMUstate or size is NULL");
            }
            match inst.states.take(state) {
                Some(saved) => {
                    let bytes = inst.serialize(&saved).len();
                    inst.states.put_back(state, saved);
                    // SAFETY: `size` is non-NULL and writable per the contract.
                    unsafe { size.write(bytes) };
                    Status::Ok
                }
                None => inst.error(FOREIGN),
            }
        })
    }

    /// Serialises an FMU state into `size` bytes at `out`.
    ///
    /// # Safety
    /// `out` must be NULL or have room for `size` bytes; `state` may be any pointer.
    pub unsafe fn serialize(
        call: &str,
        c: *mut c_void,
        state: *mut c_void,
        out: *mut u8,
        size: usize,
    ) -> CStatus {
        with_instance(call, c, |inst| {
            if state.is_null() {
                return inst.error("FMUstate is NULL");
            }
            let Some(saved) = inst.states.take(state) else {
                return inst.error(FOREIGN);
            };
            let bytes = inst.serialize(&saved);
            inst.states.put_back(state, saved);
            if out.is_null() || size < bytes.len() {
                return inst.error(&format!(
                    "buffer of {size} bytes is too small for {} bytes",
                    bytes.len()
                ));
            }
            // SAFETY: room for `size >= bytes.len()` bytes.
            unsafe { std::ptr::copy_nonoverlapping(bytes.as_ptr(), out, bytes.len()) };
            Status::Ok
        })
    }

    /// Restores an FMU state from bytes, possibly written by another process.
    ///
    /// # Safety
    /// `bytes` must be NULL or hold `size` bytes; `state` NULL or point to a writable pointer.
    pub unsafe fn deserialize(
        call: &str,
        c: *mut c_void,
        bytes: *const u8,
        size: usize,
        state: *mut *mut c_void,
    ) -> CStatus {
        with_instance(call, c, |inst| {
            // SAFETY: the importer passes `size` bytes.
            let Some(bytes) = (unsafe { array(bytes, size) }) else {
                return inst.error("serializedState is NULL");
            };
            // SAFETY: `state` is NULL or writable per the contract.
            unsafe { store(inst, state, |inst| inst.deserialize(bytes)) }
        })
    }
}
