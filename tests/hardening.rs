//! The twelve ways a hostile host broke the FMU and the C ABI (issue "Hardening"), each as a
//! named regression test, driven through the exported entry points exactly as a C host or an
//! FMI importer calls them. Runs are 2D at 25 mm, a fraction of a second each.

use std::ffi::{CStr, CString, c_char};
use std::ptr::{null, null_mut};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use scc::ffi::SccStatus::{self, *};
use scc::ffi::lbox::*;
use scc::ffi::scc_last_error;
use scc::fmi::fmi2::*;

type Fmi2Component = *mut std::ffi::c_void;
use scc::fmi::served::lbox_token;
use scc::lbox::config::LboxConfig;
use scc::lbox::simulation::{Lbox, RunControl};

/// The value reference of an L-box FMU variable, by name.
fn vr(name: &str) -> u32 {
    scc::fmi::served::value_reference("SccLBox", name).expect(name)
}

const FMI2_OK: i32 = 0;
const FMI2_DISCARD: i32 = 2;
const FMI2_ERROR: i32 = 3;

fn last_error() -> String {
    // SAFETY: scc_last_error returns a valid C string.
    unsafe { CStr::from_ptr(scc_last_error()) }.to_string_lossy().into_owned()
}

/// A coarse, quick C configuration: the 2D slice at 25 mm, released at once.
fn quick_config() -> SccLboxConfig {
    let mut c = std::mem::MaybeUninit::<SccLboxConfig>::uninit();
    scc_lbox_config_default(c.as_mut_ptr());
    // SAFETY: filled by scc_lbox_config_default.
    let mut c = unsafe { c.assume_init() };
    c.dimension = 2;
    c.particle_spacing = 0.025;
    c.gate_lift_time = 0.0;
    c
}

fn new_lbox(config: &SccLboxConfig) -> Result<*mut SccLbox, (SccStatus, String)> {
    let mut h = null_mut();
    // SAFETY: valid pointers.
    match unsafe { scc_lbox_new(config, &mut h) } {
        SCC_OK => Ok(h),
        status => Err((status, last_error())),
    }
}

fn observe(h: *const SccLbox) -> SccLboxObservation {
    let mut o = SccLboxObservation::default();
    // SAFETY: valid pointers.
    assert_eq!(unsafe { scc_lbox_observe(h, &mut o) }, SCC_OK, "{}", last_error());
    o
}

/// Bits of an observation, for exact comparison (NaN-safe).
fn bits(o: &SccLboxObservation) -> Vec<u64> {
    let mut v: Vec<u64> = [o.time, o.flow_front, o.h1, o.h2, o.h2_h1, o.t200, o.t400]
        .iter()
        .chain(&o.agg_section)
        .chain(&[o.kinetic_energy, o.volume_error])
        .map(|x| x.to_bits())
        .collect();
    v.push(o.stopped as u64);
    v
}

/// An FMI 2 instance of the L-box FMU, coarse and quick, not yet initialised.
fn fmu() -> Fmi2Component {
    let token = CString::new(lbox_token()).unwrap();
    // SAFETY: valid strings; NULL callbacks are allowed (messages go to stderr).
    let c = unsafe { fmi2Instantiate(c"h".as_ptr(), 1, token.as_ptr(), null(), null(), 0, 0) };
    assert!(!c.is_null());
    set_int(c, vr("dimension"), 2);
    assert_eq!(
        set_real(c, &[vr("particle_spacing"), vr("gate_lift_time")], &[0.025, 0.0]),
        FMI2_OK
    );
    c
}

fn set_real(c: Fmi2Component, vrs: &[u32], values: &[f64]) -> i32 {
    // SAFETY: matching lengths.
    unsafe { fmi2SetReal(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
}

fn set_int(c: Fmi2Component, reference: u32, value: i32) {
    // SAFETY: one value.
    assert_eq!(unsafe { fmi2SetInteger(c, &reference, 1, &value) }, FMI2_OK);
}

fn real(c: Fmi2Component, reference: u32) -> f64 {
    let mut v = f64::NAN;
    // SAFETY: one value.
    assert_eq!(unsafe { fmi2GetReal(c, &reference, 1, &mut v) }, FMI2_OK);
    v
}

fn initialise(c: Fmi2Component, stop: Option<f64>) {
    let (defined, t) = (stop.is_some() as i32, stop.unwrap_or(0.0));
    assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, defined, t), FMI2_OK);
    assert_eq!(fmi2EnterInitializationMode(c), FMI2_OK);
    assert_eq!(fmi2ExitInitializationMode(c), FMI2_OK);
}

fn free(c: Fmi2Component) {
    // SAFETY: a live instance, not used afterwards.
    unsafe { fmi2FreeInstance(c) };
}

fn serialized(c: Fmi2Component) -> Vec<u8> {
    let mut state = null_mut();
    let mut size = 0usize;
    // SAFETY: valid pointers; the buffer has `size` bytes.
    unsafe {
        assert_eq!(fmi2GetFMUstate(c, &mut state), FMI2_OK);
        assert_eq!(fmi2SerializedFMUstateSize(c, state, &mut size), FMI2_OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr().cast(), size), FMI2_OK);
        assert_eq!(fmi2FreeFMUstate(c, &mut state), FMI2_OK);
        bytes
    }
}

fn deserialize(c: Fmi2Component, bytes: &[u8]) -> i32 {
    let mut state = null_mut();
    // SAFETY: `bytes` holds its length; a state made is freed.
    unsafe {
        let status =
            fmi2DeSerializeFMUstate(c, bytes.as_ptr().cast::<c_char>(), bytes.len(), &mut state);
        if !state.is_null() {
            assert_eq!(fmi2FreeFMUstate(c, &mut state), FMI2_OK);
        }
        status
    }
}

// 1
#[test]
fn a_fine_spacing_is_refused_with_its_estimate_before_anything_is_allocated() {
    let c = fmu();
    assert_eq!(set_real(c, &[vr("particle_spacing")], &[1e-6]), FMI2_ERROR, "refused at once");
    assert_eq!(real(c, vr("particle_spacing")), 0.025, "and not applied");
    free(c);

    let mut config = quick_config();
    config.particle_spacing = 1e-6;
    let (status, message) = new_lbox(&config).unwrap_err();
    assert_eq!(status, SCC_OUT_OF_RANGE);
    assert!(message.contains("particles") && message.contains("bytes"), "{message}");

    let mut huge = quick_config();
    huge.channel_length = 1e300;
    let (status, message) = new_lbox(&huge).unwrap_err();
    assert_eq!(status, SCC_OUT_OF_RANGE, "no caught capacity-overflow panic: {message}");

    // The limit is the caller's to set: a run of ~500 particles refused under a limit of 100.
    let mut limited = quick_config();
    limited.max_particles = 100;
    let (status, message) = new_lbox(&limited).unwrap_err();
    assert_eq!(status, SCC_OUT_OF_RANGE);
    assert!(message.contains("max_particles"), "{message}");
}

#[test]
fn the_size_estimate_is_within_a_factor_of_the_scenes_built() {
    for (dimension, spacing) in [(2, 0.025), (2, 0.0125), (3, 0.025), (3, 1.0 / 60.0)] {
        let dimension = scc::apparatus::Dimension::from_count(dimension).unwrap();
        let config = LboxConfig { dimension, spacing, ..Default::default() };
        let estimate = config.size_estimate();
        let run = Lbox::with_domain(config, Some(false)).unwrap();
        let fluid = run.fluid_count() as f64;
        let ratio = estimate.fluid / fluid;
        assert!((0.9..1.1).contains(&ratio), "{dimension}D {spacing}: fluid {ratio}");
    }
}

// 2
#[test]
fn a_communication_step_below_the_solvers_minimum_is_carried_not_refused() {
    let c = fmu();
    initialise(c, None);
    let mut t = 0.0;
    for h in [1e-9, 1e-12, 5e-9, 0.05, 5e-9, 0.05 - 5e-9] {
        assert_eq!(fmi2DoStep(c, t, h, 1), FMI2_OK, "doStep({t}, {h})");
        t += h;
    }
    assert!((real(c, vr("time")) - t).abs() < 1e-15);
    assert!(real(c, vr("flow_front")) > 0.0, "the concrete moved");
    free(c);
}

// 3
#[test]
fn a_gate_lift_faster_than_the_minimum_is_refused_and_every_accepted_one_runs() {
    let c = fmu();
    for lift in [1e-13, 1e-6, 1e-3, 0.049] {
        assert_eq!(set_real(c, &[vr("gate_lift_time")], &[lift]), FMI2_ERROR, "{lift}");
    }
    assert_eq!(set_real(c, &[vr("gate_lift_time")], &[0.05]), FMI2_OK);
    initialise(c, None);
    assert_eq!(fmi2DoStep(c, 0.0, 0.2, 1), FMI2_OK, "the shortest lift accepted runs");
    // A new lift time that has already passed opens the gate no faster than that.
    assert_eq!(set_real(c, &[vr("gate_lift_time")], &[0.06]), FMI2_OK);
    assert_eq!(fmi2DoStep(c, 0.2, 0.1, 1), FMI2_OK);
    free(c);
}

// 4
#[test]
fn a_refused_advance_leaves_the_run_exactly_as_before_it() {
    let h = new_lbox(&quick_config()).unwrap();
    // SAFETY: a live handle.
    unsafe {
        assert_eq!(scc_lbox_advance(h, 0.1), SCC_OK);
        let before = bits(&observe(h));
        assert_eq!(scc_lbox_set_budget(h, 0.0, 3), SCC_OK);
        assert_eq!(scc_lbox_advance(h, 0.2), SCC_CANCELLED);
        assert!(last_error().contains("step budget"), "{}", last_error());
        assert_eq!(bits(&observe(h)), before, "observation unchanged");
        assert_eq!(scc_lbox_advance(h, 0.2), SCC_CANCELLED, "a retry is refused alike");
        assert_eq!(bits(&observe(h)), before);
        assert_eq!(scc_lbox_set_budget(h, 0.0, 0), SCC_OK);
        assert_eq!(scc_lbox_advance(h, 0.2), SCC_OK, "and goes on once the budget is lifted");
        scc_lbox_free(h);
    }
    // The saved state, every byte of it, is unchanged by a refused call too.
    let mut run = Lbox::new(LboxConfig {
        dimension: scc::apparatus::Dimension::Two,
        spacing: 0.025,
        gate_lift_time: 0.0,
        ..Default::default()
    })
    .unwrap();
    run.advance(0.1, |_| {}).unwrap();
    let saved = run.save();
    run.set_control(RunControl { max_steps: Some(2), ..RunControl::default() });
    assert!(matches!(run.advance(0.3, |_| {}), Err(scc::Error::Cancelled(_))));
    assert_eq!(run.save(), saved);
}

// 5
#[test]
fn a_refused_set_applies_none_of_its_values() {
    let c = fmu();
    let before = real(c, vr("yield_stress"));
    assert_eq!(
        set_real(c, &[vr("yield_stress"), vr("plastic_viscosity")], &[77.0, -1.0]),
        FMI2_ERROR
    );
    assert_eq!(real(c, vr("yield_stress")), before, "yield_stress not half applied");
    initialise(c, None);
    assert_eq!(set_real(c, &[vr("yield_stress"), vr("gate_lift_time")], &[77.0, 1e-4]), FMI2_ERROR);
    assert_eq!(real(c, vr("yield_stress")), before, "in step mode too");
    free(c);
}

// 6
#[test]
fn a_step_past_the_stop_time_is_an_error() {
    let c = fmu();
    initialise(c, Some(0.1));
    assert_eq!(fmi2DoStep(c, 0.0, 0.05, 1), FMI2_OK);
    assert_eq!(fmi2DoStep(c, 0.05, 0.1, 1), FMI2_ERROR, "ends at 0.15 > 0.1");
    assert_eq!(fmi2DoStep(c, 0.05, 0.05, 1), FMI2_OK, "refused, nothing changed: up to the stop");
    free(c);
}

// 7
#[test]
fn a_state_saved_before_a_failed_initialisation_can_be_restored() {
    let c = fmu();
    // The L-box starts at t = 0: a start time of 1 s makes the exit from initialisation fail.
    assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 1.0, 0, 0.0), FMI2_OK);
    assert_eq!(fmi2EnterInitializationMode(c), FMI2_OK);
    let mut saved = null_mut();
    // SAFETY: valid pointers.
    unsafe {
        assert_eq!(fmi2GetFMUstate(c, &mut saved), FMI2_OK);
        assert_eq!(fmi2ExitInitializationMode(c), FMI2_ERROR);
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 1), FMI2_ERROR, "failed");
        assert_eq!(fmi2SetFMUstate(c, saved), FMI2_OK, "the rollback FMI 2.0.4 allows");
        assert_eq!(fmi2FreeFMUstate(c, &mut saved), FMI2_OK);
    }
    free(c);
}

// 8
#[test]
fn corrupted_serialized_states_are_refused_and_a_good_one_round_trips() {
    let c = fmu();
    initialise(c, Some(10.0));
    assert_eq!(fmi2DoStep(c, 0.0, 0.1, 1), FMI2_OK);
    let good = serialized(c);
    let other = fmu();
    assert_eq!(deserialize(other, &good), FMI2_OK);
    // Every bit of the first and last 64 bytes, and one in every 97 between.
    let positions: Vec<usize> =
        (0..good.len()).filter(|&i| i < 64 || i + 64 >= good.len() || i % 97 == 0).collect();
    let mut refused = 0;
    for &i in &positions {
        for bit in 0..8 {
            let mut bad = good.clone();
            bad[i] ^= 1 << bit;
            assert_eq!(deserialize(other, &bad), FMI2_ERROR, "bit {bit} of byte {i} accepted");
            refused += 1;
        }
    }
    assert!(refused > 1000, "{refused} flips");
    for cut in [0, 1, 8, 12, good.len() / 2, good.len() - 1] {
        assert_eq!(deserialize(other, &good[..cut]), FMI2_ERROR, "truncated to {cut}");
    }
    let mut longer = good.clone();
    longer.push(0);
    assert_eq!(deserialize(other, &longer), FMI2_ERROR, "trailing byte");
    free(other);
    free(c);
}

// 10
#[test]
fn nonsense_geometry_is_refused_against_the_spacing() {
    let mut short = quick_config();
    short.bars = 0;
    short.channel_length = 1e-6;
    let (status, message) = new_lbox(&short).unwrap_err();
    assert_eq!(status, SCC_OUT_OF_RANGE);
    assert!(message.contains("channel_length"), "{message}");
    for edit in [
        |c: &mut SccLboxConfig| c.hopper_length = 0.05,
        |c: &mut SccLboxConfig| c.fill_height = 0.05,
        |c: &mut SccLboxConfig| c.channel_height = 0.9,
        |c: &mut SccLboxConfig| c.bar_x = 0.7,
    ] {
        let mut config = quick_config();
        config.dimension = 3;
        edit(&mut config);
        assert!(new_lbox(&config).is_err(), "{config:?}");
    }
}

// 11
#[test]
fn advancing_backwards_is_refused_and_a_long_call_can_be_cancelled() {
    let mut config = quick_config();
    config.stop_when_at_rest = 0;
    let h = new_lbox(&config).unwrap();
    // SAFETY: a live handle; scc_lbox_cancel is the one call made from another thread.
    unsafe {
        assert_eq!(scc_lbox_advance(h, 0.05), SCC_OK);
        assert_eq!(scc_lbox_advance(h, -1.0), SCC_INVALID_ARGUMENT);
        assert_eq!(scc_lbox_advance(h, 0.01), SCC_INVALID_ARGUMENT, "backwards");
        assert_eq!(scc_lbox_advance(h, 0.05), SCC_OK, "to the current time: nothing to do");
        let before = bits(&observe(h));
        let handle = h as usize;
        let done = std::sync::Arc::new(AtomicBool::new(false));
        let watcher = {
            let done = done.clone();
            std::thread::spawn(move || {
                std::thread::sleep(Duration::from_millis(300));
                assert_eq!(scc_lbox_cancel(handle as *const SccLbox), SCC_OK);
                done.store(true, Ordering::Release);
            })
        };
        let start = Instant::now();
        assert_eq!(scc_lbox_advance(h, 1e300), SCC_CANCELLED, "{}", last_error());
        assert!(done.load(Ordering::Acquire) && start.elapsed() < Duration::from_secs(20));
        watcher.join().unwrap();
        assert_eq!(bits(&observe(h)), before, "a cancelled call leaves the run as it was");
        assert_eq!(scc_lbox_set_budget(h, 0.2, 0), SCC_OK);
        let start = Instant::now();
        assert_eq!(scc_lbox_advance(h, 1e300), SCC_CANCELLED);
        assert!(start.elapsed() < Duration::from_secs(5), "the wall budget holds");
        assert_eq!(scc_lbox_set_budget(h, f64::NAN, 0), SCC_INVALID_ARGUMENT);
        scc_lbox_free(h);
    }
}

#[test]
fn fmi2_cancel_step_from_another_thread_discards_the_step_and_stepping_goes_on() {
    let c = fmu();
    // At 25 mm this 2D flow comes to rest within 0.2 s of wall time, so the step would end
    // before the cancel; at 12.5 mm it takes seconds.
    assert_eq!(set_real(c, &[vr("particle_spacing")], &[0.0125]), FMI2_OK);
    initialise(c, None);
    let handle = c as usize;
    let canceller = std::thread::spawn(move || {
        std::thread::sleep(Duration::from_millis(100));
        assert_eq!(fmi2CancelStep(handle as Fmi2Component), FMI2_OK);
    });
    assert_eq!(fmi2DoStep(c, 0.0, 1e6, 1), FMI2_DISCARD, "a step of a million seconds");
    canceller.join().unwrap();
    assert_eq!(real(c, vr("time")), 0.0, "nothing of it was committed");
    assert_eq!(fmi2DoStep(c, 0.0, 0.05, 1), FMI2_OK, "the master may step again");
    free(c);
}

// 12
#[test]
fn a_freed_handle_or_state_is_refused_even_where_its_memory_is_reused() {
    let h = new_lbox(&quick_config()).unwrap();
    // SAFETY: handles from scc_lbox_new; freed ones are passed on purpose.
    unsafe {
        scc_lbox_free(h);
        let mut o = SccLboxObservation::default();
        assert_eq!(scc_lbox_observe(h, &mut o), SCC_INVALID_ARGUMENT);
        assert_eq!(scc_lbox_advance(h, 0.1), SCC_INVALID_ARGUMENT);
        let again = new_lbox(&quick_config()).unwrap();
        assert_ne!(again, h, "handles are never reused");
        assert_eq!(scc_lbox_observe(h, &mut o), SCC_INVALID_ARGUMENT);
        scc_lbox_free(h);
        assert!(last_error().contains("not a live handle"));
        assert_eq!(scc_lbox_observe(again, &mut o), SCC_OK, "a double free freed nothing else");
        let foreign = std::ptr::dangling_mut::<u64>().cast::<SccLbox>();
        assert_eq!(scc_lbox_observe(foreign, &mut o), SCC_INVALID_ARGUMENT);
        scc_lbox_free(again);
    }
    let c = fmu();
    // SAFETY: states from this instance; freed ones are passed on purpose.
    unsafe {
        for _ in 0..200 {
            let mut state = null_mut();
            assert_eq!(fmi2GetFMUstate(c, &mut state), FMI2_OK);
            let stale = state;
            assert_eq!(fmi2FreeFMUstate(c, &mut state), FMI2_OK);
            let mut fresh = null_mut();
            assert_eq!(fmi2GetFMUstate(c, &mut fresh), FMI2_OK);
            assert_ne!(fresh, stale);
            assert_eq!(fmi2SetFMUstate(c, stale), FMI2_ERROR, "stale state accepted");
            assert_eq!(fmi2FreeFMUstate(c, &mut fresh), FMI2_OK);
        }
    }
    free(c);
}

/// Recomputes the checksum of a patched state, as a forger would: what is left to refuse it
/// is the validation of every field.
fn resealed(mut bytes: Vec<u8>) -> Vec<u8> {
    let n = bytes.len() - 4;
    let crc = crc32fast::hash(&bytes[..n]);
    bytes[n..].copy_from_slice(&crc.to_le_bytes());
    bytes
}

/// A postcard varint at `at`: its value and its length in bytes.
fn varint(bytes: &[u8], at: usize) -> (usize, usize) {
    let (mut value, mut n) = (0usize, 0);
    while bytes[at + n] & 0x80 != 0 {
        value |= ((bytes[at + n] & 0x7f) as usize) << (7 * n);
        n += 1;
    }
    value |= (bytes[at + n] as usize) << (7 * n);
    (value, n + 1)
}

/// Offsets of the fields of a serialised FMU state (`scc::persist`: "SCCSTATE", the kind as a
/// length-prefixed string, the version as a varint, then the envelope): (identity, build,
/// phase, start, stop, model), where each string offset points at its one-byte length and
/// `model` at the model's first byte.
fn layout(bytes: &[u8]) -> (usize, usize, usize, usize, usize, usize) {
    let kind = 8;
    let version = kind + 1 + bytes[kind] as usize;
    let identity = version + varint(bytes, version).1;
    let build = identity + 1 + bytes[identity] as usize;
    let phase = build + 1 + bytes[build] as usize;
    let start = phase + 2;
    let stop = start + 8;
    let model = stop + 8 + varint(bytes, stop + 8).1;
    (identity, build, phase, start, stop, model)
}

// 8, patched fields
#[test]
fn patched_fields_with_a_valid_checksum_are_refused_by_their_validation() {
    let c = fmu();
    initialise(c, Some(10.0));
    assert_eq!(fmi2DoStep(c, 0.0, 0.1, 1), FMI2_OK);
    let good = serialized(c);
    assert_eq!(deserialize(c, &resealed(good.clone())), FMI2_OK, "resealing alone is harmless");
    let (identity, build, phase, start, stop, model) = layout(&good);
    let patch = |at: usize, with: &[u8]| {
        let mut bad = good.clone();
        bad[at..at + with.len()].copy_from_slice(with);
        resealed(bad)
    };
    // The model's own time is its first field.
    let model_time = model;
    let cases: Vec<(&str, Vec<u8>)> = vec![
        ("model time NaN", patch(model_time, &f64::NAN.to_le_bytes())),
        ("model time -5", patch(model_time, &(-5.0f64).to_le_bytes())),
        ("model time 1e300", patch(model_time, &1e300f64.to_le_bytes())),
        ("stop time -1", patch(stop, &(-1.0f64).to_le_bytes())),
        ("start time NaN", patch(start, &f64::NAN.to_le_bytes())),
        ("phase 9", patch(phase, &[9])),
        ("terminated 7", patch(phase + 1, &[7])),
        ("another model", patch(identity + 1, b"X")),
        ("another build", patch(build + 1 + 7, b"9")),
    ];
    for (what, bytes) in cases {
        assert_eq!(deserialize(c, &bytes), FMI2_ERROR, "{what} accepted");
    }
    free(c);
}

#[test]
fn a_restored_run_with_a_stone_outside_the_box_is_refused() {
    let config =
        LboxConfig { spacing: 0.025, aggregates: true, gate_lift_time: 0.0, ..Default::default() };
    let mut run = Lbox::new(config).unwrap();
    run.advance(0.01, |_| {}).unwrap();
    let good = run.save();
    assert!(Lbox::load(&good).is_ok());
    for value in [f64::NAN, 5.0, -1e300] {
        // A forged state: well formed, checksum right, one stone's height impossible.
        let mut state = run.state();
        state.apparatus.aggregates.last_mut().expect("stones")[2] = value;
        let bad = scc::persist::encode("lbox", scc::apparatus::run::RUN_STATE_VERSION, &state);
        let e = Lbox::load(&bad).err().expect("refused");
        assert!(e.message().contains("aggregate"), "{e}");
    }
}

/// Intermediate updates seen by the FMI 3 callback below, and after how many it asks to
/// return early.
static UPDATES: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
const EARLY_AFTER: usize = 20;

unsafe extern "C" fn ask_early_return(
    _env: *mut std::ffi::c_void,
    _time: f64,
    _set_requested: bool,
    get_allowed: bool,
    _step_finished: bool,
    can_return_early: bool,
    early_return_requested: *mut bool,
    _early_return_time: *mut f64,
) {
    assert!(!get_allowed && can_return_early);
    let n = UPDATES.fetch_add(1, Ordering::SeqCst) + 1;
    // SAFETY: the FMU passes a writable flag.
    unsafe { *early_return_requested = n == EARLY_AFTER };
}

// 11, FMI 3: its equivalent of cancelling a step is the importer's early-return request
#[test]
fn fmi3_early_return_requested_by_the_importer_ends_a_long_step_with_nothing_committed() {
    use scc::fmi::fmi3::*;
    let token = CString::new(lbox_token()).unwrap();
    // SAFETY: valid strings and callback; early return allowed.
    let c = unsafe {
        fmi3InstantiateCoSimulation(
            c"h".as_ptr(),
            token.as_ptr(),
            null(),
            false,
            false,
            false,
            true,
            null(),
            0,
            null_mut(),
            None,
            Some(ask_early_return),
        )
    };
    assert!(!c.is_null());
    // SAFETY: a live instance and matching lengths.
    unsafe {
        assert_eq!(fmi3SetInt32(c, &vr("dimension"), 1, &2, 1), 0);
        let (refs, values) = ([vr("particle_spacing"), vr("gate_lift_time")], [0.025, 0.0]);
        assert_eq!(fmi3SetFloat64(c, refs.as_ptr(), 2, values.as_ptr(), 2), 0);
        assert_eq!(fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0), 0);
        assert_eq!(fmi3ExitInitializationMode(c), 0);
        let (mut event, mut terminate, mut early, mut last) = (true, true, false, -1.0);
        let status =
            fmi3DoStep(c, 0.0, 1e6, true, &mut event, &mut terminate, &mut early, &mut last);
        assert_eq!(status, 0, "an early return is not a failure");
        assert!(early && !terminate && last == 0.0, "early {early}, last {last}");
        assert_eq!(UPDATES.load(Ordering::SeqCst), EARLY_AFTER);
        let status =
            fmi3DoStep(c, 0.0, 0.01, true, &mut event, &mut terminate, &mut early, &mut last);
        assert_eq!(status, 0);
        assert!(!early && (last - 0.01).abs() < 1e-15, "a short step completes");
        fmi3FreeInstance(c);
    }
}

/// Found by the FMI state machine (tests/python/test_fmu_state_machine.py): aggregates and a
/// 2D slice were each accepted when set, and the pair refused only at initialisation.
#[test]
fn aggregates_in_the_2d_slice_are_refused_when_set_not_at_initialisation() {
    let token = CString::new(lbox_token()).unwrap();
    // SAFETY: valid strings; NULL callbacks.
    let c = unsafe { fmi2Instantiate(c"h".as_ptr(), 1, token.as_ptr(), null(), null(), 0, 0) };
    let on = 1;
    // SAFETY: one value each.
    unsafe {
        assert_eq!(fmi2SetBoolean(c, &vr("aggregates"), 1, &on), FMI2_OK, "3D by default");
        assert_eq!(fmi2SetInteger(c, &vr("dimension"), 1, &2), FMI2_ERROR);
        let mut dimension = 0;
        assert_eq!(fmi2GetInteger(c, &vr("dimension"), 1, &mut dimension), FMI2_OK);
        assert_eq!(dimension, 3);
    }
    free(c);
    let low = LboxConfig { aggregates: true, density: 300.0, ..Default::default() };
    assert!(low.validate().is_err(), "too light a mix for the aggregate classes");
}

/// Found by the FMI state machine: a state taken before initialisation with a start time
/// other than 0 was refused by the library's own deserialiser.
#[test]
fn a_state_taken_before_initialisation_round_trips_whatever_the_start_time() {
    let c = fmu();
    assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 1.0, 0, 0.0), FMI2_OK);
    let bytes = serialized(c);
    assert_eq!(deserialize(c, &bytes), FMI2_OK);
    assert_eq!(fmi2EnterInitializationMode(c), FMI2_OK);
    let bytes = serialized(c);
    assert_eq!(deserialize(c, &bytes), FMI2_OK);
    free(c);
}
