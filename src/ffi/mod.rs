//! The C ABI of libscc (contract: `docs/contracts/c-api.md`).
//!
//! A thin layer: every entry point validates its pointers, converts to Rust types, calls a
//! physics module and maps [`crate::Error`] onto an [`SccStatus`]. Panics are caught at every
//! entry point by [`guard`] and reported as `SCC_INTERNAL_ERROR`; nothing unwinds into C.
//! The message of the last failure on the calling thread is kept for [`scc_last_error`].

use std::cell::RefCell;
use std::ffi::{CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::Error;

pub mod fracture;
pub mod lbox;
pub mod mix;

/// Status returned by every fallible libscc function.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SccStatus {
    /// Success.
    SCC_OK = 0,
    /// NULL pointer, NaN, negative or non-physical input.
    SCC_INVALID_ARGUMENT = 1,
    /// A valid number outside the model's range of validity.
    SCC_OUT_OF_RANGE = 2,
    /// An iterative method did not converge.
    SCC_NOT_CONVERGED = 3,
    /// A caught internal failure (a bug in libscc); never unwinds into C.
    SCC_INTERNAL_ERROR = 4,
    /// A long call stopped by its caller (`scc_lbox_cancel`, or a budget of
    /// `scc_lbox_set_budget`); the state is as it was before the call.
    SCC_CANCELLED = 5,
}

impl From<&Error> for SccStatus {
    fn from(e: &Error) -> Self {
        match e {
            Error::InvalidArgument(_) => SccStatus::SCC_INVALID_ARGUMENT,
            Error::OutOfRange(_) => SccStatus::SCC_OUT_OF_RANGE,
            Error::NotConverged(_) => SccStatus::SCC_NOT_CONVERGED,
            Error::Cancelled(_) => SccStatus::SCC_CANCELLED,
        }
    }
}

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

pub(crate) fn set_last_error(message: &str) {
    // An interior NUL would truncate the message in C; replace it rather than lose the text.
    let clean = CString::new(message.replace('\0', " ")).unwrap_or_default();
    LAST_ERROR.with(|cell| *cell.borrow_mut() = clean);
}

fn clear_last_error() {
    LAST_ERROR.with(|cell| *cell.borrow_mut() = CString::default());
}

/// Runs one C entry point: catches panics, records the error message, returns the status.
///
/// `function` is the exported name, prefixed to every message so a C caller's log says where
/// the failure came from.
pub(crate) fn guard(function: &str, body: impl FnOnce() -> crate::Result<()>) -> SccStatus {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => {
            clear_last_error();
            SccStatus::SCC_OK
        }
        Ok(Err(e)) => {
            set_last_error(&format!("{function}: {e}"));
            SccStatus::from(&e)
        }
        Err(payload) => {
            let what = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".to_string());
            let message = format!("{function}: internal error: {what}");
            eprintln!("libscc: {message}");
            set_last_error(&message);
            SccStatus::SCC_INTERNAL_ERROR
        }
    }
}

/// Borrows a caller's input struct; NULL is an invalid argument named `name`.
///
/// # Safety
/// `ptr` must be NULL or point to a valid, initialised `T` for the duration of the call.
#[allow(dead_code)] // used by the struct-taking entry points (mix properties, fracture)
pub(crate) unsafe fn input<'a, T>(ptr: *const T, name: &str) -> crate::Result<&'a T> {
    // SAFETY: the caller promises `ptr` is NULL or valid; NULL is handled here.
    unsafe { ptr.as_ref() }.ok_or_else(|| Error::InvalidArgument(format!("{name} is NULL")))
}

/// Checks an out-pointer is not NULL. The value is written only after the computation has
/// succeeded, so on failure the caller's memory is left untouched (c-api.md).
pub(crate) fn output<T>(ptr: *mut T, name: &str) -> crate::Result<*mut T> {
    if ptr.is_null() { Err(Error::InvalidArgument(format!("{name} is NULL"))) } else { Ok(ptr) }
}

/// Writes a result through a checked out-pointer.
///
/// # Safety
/// `ptr` must have passed [`output`] and point to writable memory for a `T`.
pub(crate) unsafe fn write<T>(ptr: *mut T, value: T) {
    // SAFETY: checked non-NULL by `output`; validity is the caller's promise.
    unsafe { ptr.write(value) }
}

/// Borrows a caller's array of `n` doubles; NULL (with `n > 0`) is an invalid argument.
///
/// # Safety
/// `ptr` must be NULL or point to `n` readable, initialised values.
#[allow(dead_code)] // used by the array-taking entry points (fracture curves)
pub(crate) unsafe fn slice<'a>(ptr: *const f64, n: usize, name: &str) -> crate::Result<&'a [f64]> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(Error::InvalidArgument(format!("{name} is NULL")));
    }
    if n > isize::MAX as usize / std::mem::size_of::<f64>() {
        return Err(Error::InvalidArgument(format!("{name}: length {n} is too large")));
    }
    // SAFETY: non-NULL, length bounded; validity of the n elements is the caller's promise.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// The version of libscc (the crate version), a static NUL-terminated string.
#[unsafe(no_mangle)]
pub extern "C" fn scc_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast()
}

/// The message of the last failed libscc call on this thread ("" after a success).
///
/// The pointer stays valid until the next libscc call on the same thread; copy it to keep it.
#[unsafe(no_mangle)]
pub extern "C" fn scc_last_error() -> *const c_char {
    LAST_ERROR.with(|cell| cell.borrow().as_ptr())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::CStr;

    fn last_error() -> String {
        unsafe { CStr::from_ptr(scc_last_error()) }.to_string_lossy().into_owned()
    }

    #[test]
    fn guard_maps_errors_and_catches_panics() {
        assert_eq!(guard("f", || Ok(())), SccStatus::SCC_OK);
        assert_eq!(last_error(), "");
        let s = guard("f", || Err(Error::OutOfRange("w/cm".into())));
        assert_eq!(s, SccStatus::SCC_OUT_OF_RANGE);
        assert!(last_error().starts_with("f: out of range: w/cm"));
        let s = guard("g", || panic!("boom"));
        assert_eq!(s, SccStatus::SCC_INTERNAL_ERROR);
        assert!(last_error().contains("boom"));
    }

    #[test]
    fn version_is_the_crate_version() {
        let v = unsafe { CStr::from_ptr(scc_version()) }.to_str().unwrap();
        assert_eq!(v, env!("CARGO_PKG_VERSION"));
    }
}
