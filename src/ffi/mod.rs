//! The C ABI of libscc (contract: `docs/contracts/c-api.md`).
//!
//! A thin layer: every entry point validates its pointers, converts to Rust types, calls a
//! physics module and maps [`crate::Error`] onto an [`SccStatus`]. Panics are caught at every
//! entry point by [`guard`] and reported as `SCC_INTERNAL_ERROR`; nothing unwinds into C.
//! The message of the last failure on the calling thread is kept for [`scc_last_error`].
//! Every result a mix or fracture entry point computes passes [`checked`] before it is written
//! ([`write_checked`]): SCC_OK never comes with an infinite or NaN output.

use std::cell::RefCell;
use std::ffi::{CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::Error;

pub mod fracture;
pub mod lbox;
pub mod mix;
pub mod rheology;

/// Status returned by every fallible libscc function.
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SccStatus {
    /// Success.
    SCC_OK = 0,
    /// NULL pointer, NaN, negative or non-physical input.
    SCC_INVALID_ARGUMENT = 1,
    /// A valid number outside the model's range of validity, or inputs, each valid, whose
    /// result is not a finite double (overflow, 0/0): SCC_OK never comes with inf or NaN.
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

/// Writes a result through a checked out-pointer, unchecked: for outputs that are not numbers
/// computed from the caller's input (handles, default configs). Computed results go through
/// [`checked`] and [`write_checked`].
///
/// # Safety
/// `ptr` must have passed [`output`] and point to writable memory for a `T`.
pub(crate) unsafe fn write<T>(ptr: *mut T, value: T) {
    // SAFETY: checked non-NULL by `output`; validity is the caller's promise.
    unsafe { ptr.write(value) }
}

/// An output the C caller receives, listing its floating fields by name so that the checked
/// write ([`checked`], then [`write_checked`]) can refuse a result that is not a finite double.
///
/// Why: c-api.md promises that SCC_OK means a usable result. Inputs that are each finite can
/// still overflow (a density of 5e-324 gives a volume of +inf) or meet 0/0, and every physics
/// function cannot be trusted to notice; the one place every result passes is here. Every
/// `#[repr(C)]` out struct of the mix and fracture entry points implements this trait (with
/// [`finite_fields!`]); a unit test checks that no `double` field is left out.
pub(crate) trait Finite {
    /// The first floating field that is not finite: its path below the value (e.g.
    /// `properties.volume`, `a[2]`, or "" for a bare double) and its value; `None` if all are.
    fn non_finite(&self) -> Option<(String, f64)>;
}

impl Finite for f64 {
    fn non_finite(&self) -> Option<(String, f64)> {
        (!self.is_finite()).then(|| (String::new(), *self))
    }
}

impl Finite for usize {
    fn non_finite(&self) -> Option<(String, f64)> {
        None
    }
}

impl<T: Finite> Finite for [T] {
    fn non_finite(&self) -> Option<(String, f64)> {
        self.iter()
            .enumerate()
            .find_map(|(i, x)| x.non_finite().map(|(path, v)| (join(&format!("[{i}]"), &path), v)))
    }
}

impl<T: Finite, const N: usize> Finite for [T; N] {
    fn non_finite(&self) -> Option<(String, f64)> {
        self.as_slice().non_finite()
    }
}

impl<T: Finite> Finite for Vec<T> {
    fn non_finite(&self) -> Option<(String, f64)> {
        self.as_slice().non_finite()
    }
}

/// `name` then `path` (`name.path`, `name[i]`, or `name` alone).
fn join(name: &str, path: &str) -> String {
    if path.is_empty() || path.starts_with('[') {
        format!("{name}{path}")
    } else {
        format!("{name}.{path}")
    }
}

/// Implements [`Finite`] for a struct from the names of its floating fields (each an `f64`, an
/// array of them or another [`Finite`] struct); integer fields are left out.
macro_rules! finite_fields {
    ($t:ty { $($field:ident),+ $(,)? }) => {
        impl $crate::ffi::Finite for $t {
            fn non_finite(&self) -> Option<(String, f64)> {
                $(
                    if let Some((path, v)) = $crate::ffi::Finite::non_finite(&self.$field) {
                        return Some(($crate::ffi::join(stringify!($field), &path), v));
                    }
                )+
                None
            }
        }
    };
}
pub(crate) use finite_fields;

/// A result that [`checked`] found finite: the only thing [`write_checked`] and
/// [`write_checked_slice`] accept, so a mix or fracture entry point cannot write an unchecked
/// number.
pub(crate) struct Checked<T>(T);

impl<T> Checked<T> {
    /// The checked value (for the one entry point that returns it, `scc_characteristic_length`).
    pub(crate) fn into_inner(self) -> T {
        self.0
    }
}

/// Checks that every floating field of `value`, the output `name`, is finite.
///
/// Otherwise SCC_OUT_OF_RANGE: the inputs were accepted one by one but together have no finite
/// answer (an overflow beyond the largest double, or an undefined ratio such as 0/0). The message names the output field, its value, and the inputs
/// (`inputs` is called only then, so formatting costs nothing on success).
pub(crate) fn checked<T: Finite>(
    name: &str,
    value: T,
    inputs: impl FnOnce() -> String,
) -> crate::Result<Checked<T>> {
    match value.non_finite() {
        None => Ok(Checked(value)),
        Some((path, v)) => Err(Error::OutOfRange(format!(
            "{} = {v} is not a finite number: no finite result (overflow or 0/0) for {}",
            join(name, &path),
            inputs()
        ))),
    }
}

/// Writes a checked result through a checked out-pointer. Check every output of a call with
/// [`checked`] before writing the first, so a failure leaves all of them untouched.
///
/// # Safety
/// `ptr` must have passed [`output`] and point to writable memory for a `T`.
pub(crate) unsafe fn write_checked<T>(ptr: *mut T, value: Checked<T>) {
    // SAFETY: the caller's promise, as for `write`.
    unsafe { write(ptr, value.0) }
}

/// Copies a checked array of results to `ptr[0..len]`.
///
/// # Safety
/// `ptr` must be non-NULL (when `len > 0`) and point to `len` writable `T`s.
pub(crate) unsafe fn write_checked_slice<T: Copy>(ptr: *mut T, value: Checked<Vec<T>>) {
    if !value.0.is_empty() {
        // SAFETY: the caller's promise; the source is a separate Vec, so no overlap.
        unsafe { std::ptr::copy_nonoverlapping(value.0.as_ptr(), ptr, value.0.len()) }
    }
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

    /// Puts a NaN in each 8-byte word of the first `float_bytes` of a `T` (the rest 1.0) and
    /// asserts the `Finite` impl finds it: no `double` field of an out struct goes unchecked.
    fn every_double_is_checked<T: Finite>(float_bytes: usize) {
        let words = std::mem::size_of::<T>().div_ceil(8);
        for k in 0..float_bytes / 8 {
            let mut raw = vec![1.0f64; words];
            raw[k] = f64::NAN;
            // SAFETY: `raw` covers a T; T is a repr(C) struct of doubles and 32-bit integers,
            // for which every bit pattern is valid.
            let value: T = unsafe { std::ptr::read_unaligned(raw.as_ptr().cast::<T>()) };
            let found = value.non_finite();
            assert!(found.is_some(), "{} word {k} unchecked", std::any::type_name::<T>());
            raw[k] = 1.0;
            // SAFETY: as above.
            let value: T = unsafe { std::ptr::read_unaligned(raw.as_ptr().cast::<T>()) };
            assert_eq!(value.non_finite(), None, "{}", std::any::type_name::<T>());
        }
    }

    #[test]
    fn every_out_struct_lists_every_double() {
        use super::fracture::*;
        use super::mix::*;
        use std::mem::{offset_of, size_of};
        every_double_is_checked::<SccMix>(size_of::<SccMix>());
        every_double_is_checked::<SccDensities>(size_of::<SccDensities>());
        every_double_is_checked::<SccMixProperties>(size_of::<SccMixProperties>());
        every_double_is_checked::<SccMixDesignRequest>(offset_of!(
            SccMixDesignRequest,
            strength_law
        ));
        every_double_is_checked::<SccMixDesign>(offset_of!(SccMixDesign, viscosity_accepted));
        every_double_is_checked::<SccChartFit>(offset_of!(SccChartFit, points));
        every_double_is_checked::<SccChartPoint>(size_of::<SccChartPoint>());
        every_double_is_checked::<SccBilinear>(size_of::<SccBilinear>());
        every_double_is_checked::<SccHingeFit>(size_of::<SccHingeFit>());
        every_double_is_checked::<SccHingeFitUncertainty>(size_of::<SccHingeFitUncertainty>());
        every_double_is_checked::<SccScaledLaw>(size_of::<SccScaledLaw>());
        every_double_is_checked::<SccStatistics>(size_of::<SccStatistics>());
    }

    #[test]
    fn checked_names_the_field_and_the_inputs() {
        use super::mix::{SccChartFit, SccMixProperties};
        let p = SccMixProperties { density: f64::INFINITY, ..Default::default() };
        let Err(e) = checked("out", p, || "density 5e-324".into()) else { panic!() };
        assert!(matches!(e, Error::OutOfRange(_)));
        assert!(e.message().starts_with("out.density = inf is not a finite"), "{e}");
        assert!(e.message().ends_with("for density 5e-324"), "{e}");
        let mut fit = SccChartFit::default();
        fit.b[2] = f64::NAN;
        let Err(e) = checked("out", fit, String::new) else { panic!() };
        assert!(e.message().starts_with("out.b[2] = NaN"), "{e}");
        let Err(e) = checked("load", vec![1.0, f64::NEG_INFINITY], String::new) else { panic!() };
        assert!(e.message().starts_with("load[1] = -inf"), "{e}");
        assert_eq!(checked("x", 2.5, String::new).map(Checked::into_inner), Ok(2.5));
    }

    #[test]
    fn version_is_the_crate_version() {
        let v = unsafe { CStr::from_ptr(scc_version()) }.to_str().unwrap();
        assert_eq!(v, env!("CARGO_PKG_VERSION"));
    }
}
