//! C entry points of the L-box simulation (c-api.md "L-box simulation").
//!
//! An opaque `SccLbox` handle is made from an `SccLboxConfig` filled by
//! `scc_lbox_config_default` and edited by the caller, advanced with `scc_lbox_advance` and
//! read with `scc_lbox_observe`. Distinct handles are independent. `scc_lbox_free` is
//! NULL-safe.
//!
//! **Handles are not addresses.** An `SccLbox *` is a number from a table of live runs, never
//! reused: a handle already freed, or any pointer this library did not hand out, is refused
//! with SCC_INVALID_ARGUMENT instead of being dereferenced (an allocator that reuses a freed
//! run's address cannot make a stale handle valid again). Each run has its own lock, so
//! concurrent calls on one handle are serialised rather than racing, and
//! `scc_lbox_cancel` reaches a run while another thread is advancing it.

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, LazyLock, Mutex, MutexGuard};
use std::time::Duration;

use super::{SccStatus, guard, input, output, write};
use crate::apparatus::{Dimension, RunControl};
use crate::lbox::Lbox;
use crate::lbox::config::{DEFAULT_MAX_PARTICLES, LboxConfig, LboxObservation, StepRule};
use crate::lbox::gate::LiftProfile;
use crate::lbox::geometry::{BarLayout, LboxGeometry};
use crate::{Error, Result};

/// Configuration of an L-box run. SI units. Fill with `scc_lbox_config_default`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct SccLboxConfig {
    /// Hopper length along the channel, m (0.100).
    pub hopper_length: f64,
    /// Inner width, m (0.200).
    pub width: f64,
    /// Hopper height, m (0.600).
    pub hopper_height: f64,
    /// Channel length from the gate to the end wall, m (0.600).
    pub channel_length: f64,
    /// Channel height = gate opening, m (0.150).
    pub channel_height: f64,
    /// Concrete height in the hopper before release, m (0.600: 12.0 litres).
    pub fill_height: f64,
    /// Bingham yield stress tau_y, Pa.
    pub yield_stress: f64,
    /// Bingham plastic viscosity eta, Pa s.
    pub plastic_viscosity: f64,
    /// Mix density, kg/m^3 (2310).
    pub density: f64,
    /// Time the gate takes to rise fully, s: 0 (instantaneous) or at least 0.05 s.
    pub gate_lift_time: f64,
    /// Number of 12 mm bars: 0, 2 (59 mm gaps) or 3 (41 mm gaps).
    pub bars: i32,
    /// Bar diameter, m (0.012).
    pub bar_diameter: f64,
    /// Distance of the bar centres behind the gate, m (0.025).
    pub bar_x: f64,
    /// Initial particle spacing r0, m (0.010); snapped to 50 mm / n.
    pub particle_spacing: f64,
    /// 3: full 3D; 2: vertical mid-plane slice without bars.
    pub dimension: i32,
    /// 1: track coarse aggregates >= 8 mm (3D only); 0: off.
    pub aggregates: i32,
    /// Seed of the random aggregate placement.
    pub seed: u32,
    /// Papanastasiou regularisation exponent m of Eq. 3.5, s (1000).
    pub regularisation: f64,
    /// Kinematic friction coefficient mix/steel c_f, N s/m (0.55, thesis §7.3).
    pub wall_friction: f64,
    /// Simulated time after which a run ends, s (10).
    pub end_time: f64,
    /// Gate lift profile: 0 linear, 1 smooth (smoothstep).
    pub gate_profile: i32,
    /// 1: stop stepping once the flow is at rest (time still advances); 0: step to the end.
    pub stop_when_at_rest: i32,
    /// Most particles (fluid and walls) the run may make (2,000,000, about 9 GB in 3D; 0: that
    /// default). A spacing that needs more is refused by `scc_lbox_new` with
    /// SCC_OUT_OF_RANGE and the estimate, before anything is allocated.
    pub max_particles: u32,
}

/// What an L-box run reports (lbox.md "Outputs").
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct SccLboxObservation {
    /// Simulated time since the gate started to rise, s.
    pub time: f64,
    /// Flow front from the gate, m: the furthest the body of concrete has advanced so far.
    pub flow_front: f64,
    /// Mean depth at the gate end, m.
    pub h1: f64,
    /// Mean depth at the far end of the channel, m.
    pub h2: f64,
    /// Passing ratio H2/H1.
    pub h2_h1: f64,
    /// Time the front reached 200 mm, s; -1 until then.
    pub t200: f64,
    /// Time the front reached 400 mm, s; -1 until then.
    pub t400: f64,
    /// 1 once the flow has come to rest.
    pub stopped: i32,
    /// Aggregates per class (>= 20, 16-20, 12-16, 8-12 mm) downstream of the bars.
    pub agg_passed: [u32; 4],
    /// Mean count per class cut by the sections A-A and B-B.
    pub agg_section: [f64; 4],
    /// Kinetic energy of the fluid, J (J/m in 2D).
    pub kinetic_energy: f64,
    /// Relative change of fluid volume since release.
    pub volume_error: f64,
}

/// An L-box simulation (opaque: a handle, never dereferenced by the caller).
pub struct SccLbox {
    _private: [u8; 0],
}

/// One live run behind a handle.
struct Run {
    lbox: Mutex<Lbox>,
    cancel: Arc<AtomicBool>,
}

/// The live runs by handle number. Numbers are never reused.
static RUNS: LazyLock<Mutex<HashMap<usize, Arc<Run>>>> = LazyLock::new(Mutex::default);
static NEXT_HANDLE: AtomicUsize = AtomicUsize::new(1);

fn runs() -> MutexGuard<'static, HashMap<usize, Arc<Run>>> {
    // The table is only ever inserted into and removed from; a panic elsewhere cannot leave
    // it half changed, so a poisoned lock is still a sound table.
    RUNS.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// The run behind `handle`, if it is live.
fn run_of(handle: *const SccLbox) -> Result<Arc<Run>> {
    if handle.is_null() {
        return Err(Error::InvalidArgument("lbox is NULL".into()));
    }
    runs().get(&(handle as usize)).cloned().ok_or_else(|| {
        Error::InvalidArgument(format!(
            "lbox {handle:p} is not a live handle of this library (freed, or never made by \
             scc_lbox_new)"
        ))
    })
}

/// Locks a run. A run whose lock was poisoned was interrupted by an internal error halfway
/// through a call and is refused from then on: free it.
fn lock(run: &Run) -> Result<MutexGuard<'_, Lbox>> {
    run.lbox.lock().map_err(|_| {
        Error::NotConverged(
            "this run was interrupted by an internal error and its state is unknown: free it"
                .into(),
        )
    })
}

impl From<&LboxConfig> for SccLboxConfig {
    fn from(c: &LboxConfig) -> Self {
        let g = &c.geometry;
        SccLboxConfig {
            hopper_length: g.hopper_length,
            width: g.width,
            hopper_height: g.hopper_height,
            channel_length: g.channel_length,
            channel_height: g.channel_height,
            fill_height: g.fill_height,
            yield_stress: c.yield_stress,
            plastic_viscosity: c.plastic_viscosity,
            density: c.density,
            gate_lift_time: c.gate_lift_time,
            bars: g.bars.count() as i32,
            bar_diameter: g.bar_diameter,
            bar_x: g.bar_x,
            particle_spacing: c.spacing,
            dimension: c.dimension.count() as i32,
            aggregates: c.aggregates as i32,
            seed: c.seed as u32,
            regularisation: c.regularisation,
            wall_friction: c.wall_friction,
            end_time: c.end_time,
            gate_profile: match c.gate_profile {
                LiftProfile::Linear => 0,
                LiftProfile::Smooth => 1,
            },
            stop_when_at_rest: c.stop_when_at_rest as i32,
            max_particles: u32::try_from(c.max_particles).unwrap_or(u32::MAX),
        }
    }
}

fn flag(name: &str, value: i32) -> Result<bool> {
    match value {
        0 => Ok(false),
        1 => Ok(true),
        _ => Err(Error::InvalidArgument(format!("{name} must be 0 or 1, got {value}"))),
    }
}

impl TryFrom<&SccLboxConfig> for LboxConfig {
    type Error = Error;
    fn try_from(c: &SccLboxConfig) -> Result<Self> {
        let bars = BarLayout::from_count(c.bars as i64)?;
        let config = LboxConfig {
            geometry: LboxGeometry {
                hopper_length: c.hopper_length,
                width: c.width,
                hopper_height: c.hopper_height,
                channel_length: c.channel_length,
                channel_height: c.channel_height,
                fill_height: c.fill_height,
                bars,
                bar_diameter: c.bar_diameter,
                bar_x: c.bar_x,
                bar_clear_gap: bars.standard_clear_gap(),
            },
            yield_stress: c.yield_stress,
            plastic_viscosity: c.plastic_viscosity,
            density: c.density,
            regularisation: c.regularisation,
            gate_lift_time: c.gate_lift_time,
            gate_profile: match c.gate_profile {
                0 => LiftProfile::Linear,
                1 => LiftProfile::Smooth,
                p => {
                    return Err(Error::InvalidArgument(format!(
                        "gate_profile must be 0 or 1, got {p}"
                    )));
                }
            },
            wall_friction: c.wall_friction,
            // The C struct's layout is the contract (c-api.md): C callers get the default,
            // the mix's own yield stress.
            wall_slip_yield_stress: None,
            step: StepRule::default(),
            spacing: c.particle_spacing,
            dimension: Dimension::from_count(c.dimension as i64)?,
            aggregates: flag("aggregates", c.aggregates)?,
            seed: c.seed as u64,
            end_time: c.end_time,
            stop_when_at_rest: flag("stop_when_at_rest", c.stop_when_at_rest)?,
            max_particles: match c.max_particles {
                0 => DEFAULT_MAX_PARTICLES,
                n => n as usize,
            },
        };
        config.validate()?;
        Ok(config)
    }
}

impl From<&LboxObservation> for SccLboxObservation {
    fn from(o: &LboxObservation) -> Self {
        SccLboxObservation {
            time: o.time,
            flow_front: o.flow_front,
            h1: o.h1,
            h2: o.h2,
            h2_h1: o.h2_h1,
            t200: o.t200,
            t400: o.t400,
            stopped: o.stopped as i32,
            agg_passed: o.agg_passed,
            agg_section: o.agg_section,
            kinetic_energy: o.kinetic_energy,
            volume_error: o.volume_error,
        }
    }
}

/// Fills `out` with the defaults: the standard apparatus with two bars, 12.0 litres of mix
/// 60C as its slump test fits it (tau_y 32.4 Pa, eta 34.0 Pa s, density 2310 kg/m^3), 10 mm
/// particles, 3D, no aggregates. NULL is ignored.
#[unsafe(no_mangle)]
pub extern "C" fn scc_lbox_config_default(out: *mut SccLboxConfig) {
    let _ = guard("scc_lbox_config_default", || {
        let out = output(out, "out")?;
        // SAFETY: non-NULL; the caller provides a writable struct.
        unsafe { write(out, SccLboxConfig::from(&LboxConfig::default())) };
        Ok(())
    });
}

/// Creates a simulation from `config` (validated field by field) into `*out`.
/// Returns SCC_INVALID_ARGUMENT for NULL or non-physical values, SCC_OUT_OF_RANGE for a
/// particle spacing too coarse for the apparatus, or so fine that the run would make more than
/// `max_particles` particles (the message gives the estimate of particles and memory), or for a
/// gate lift time in (0, 0.05) s. Nothing is allocated for a refused configuration.
///
/// # Safety
/// `config` must be NULL or point to an `SccLboxConfig`; `out` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn scc_lbox_new(
    config: *const SccLboxConfig,
    out: *mut *mut SccLbox,
) -> SccStatus {
    guard("scc_lbox_new", || {
        // SAFETY: NULL or valid per the contract.
        let config = LboxConfig::try_from(unsafe { input(config, "config") }?)?;
        let out = output(out, "out")?;
        let mut lbox = Lbox::new(config)?;
        let cancel = Arc::new(AtomicBool::new(false));
        lbox.set_control(RunControl { cancel: Some(cancel.clone()), ..RunControl::default() });
        // The tag in the low bits keeps handles apart from small integers, aligned addresses
        // and the FMU's state numbers.
        let handle = (NEXT_HANDLE.fetch_add(1, Ordering::Relaxed) << 12) | 0x1B0;
        runs().insert(handle, Arc::new(Run { lbox: Mutex::new(lbox), cancel }));
        // SAFETY: non-NULL, writable per the contract.
        unsafe { write(out, handle as *mut SccLbox) };
        Ok(())
    })
}

/// Frees a simulation. NULL is ignored; a handle that is not live (already freed, or not
/// made by `scc_lbox_new`) is ignored too and described by `scc_last_error`. A run another
/// thread is advancing is freed when that call returns.
///
/// # Safety
/// Any value may be passed; only live handles are acted on.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn scc_lbox_free(lbox: *mut SccLbox) {
    let _ = guard("scc_lbox_free", || {
        if lbox.is_null() {
            return Ok(());
        }
        match runs().remove(&(lbox as usize)) {
            Some(_) => Ok(()),
            None => Err(Error::InvalidArgument(format!(
                "lbox {lbox:p} is not a live handle (already freed?): nothing freed"
            ))),
        }
    });
}

/// Advances the simulation to time `t_end` (s). All or nothing: on any failure the run is
/// exactly as it was before the call (observation and saved state alike). A blow-up returns
/// SCC_NOT_CONVERGED; `t_end` before the current time SCC_INVALID_ARGUMENT (equal to it does
/// nothing); a call stopped by `scc_lbox_cancel` or by a budget of `scc_lbox_set_budget`
/// returns SCC_CANCELLED. A communication step shorter than the solver's minimum step (1e-8 s)
/// is not an error: the particles catch up in the next call.
///
/// # Safety
/// Any value may be passed as `lbox`; only live handles are acted on.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn scc_lbox_advance(lbox: *mut SccLbox, t_end: f64) -> SccStatus {
    guard("scc_lbox_advance", || {
        let run = run_of(lbox)?;
        let mut lbox = lock(&run)?;
        lbox.advance(t_end, |_| {})
    })
}

/// Cancels the `scc_lbox_advance` running on `lbox` in another thread (or, if none is
/// running, the next one): it returns SCC_CANCELLED within one solver step and leaves the run
/// as it was before that call. The one call that may be made while another thread uses the
/// handle.
///
/// # Safety
/// Any value may be passed; only live handles are acted on.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn scc_lbox_cancel(lbox: *const SccLbox) -> SccStatus {
    guard("scc_lbox_cancel", || {
        run_of(lbox)?.cancel.store(true, Ordering::Release);
        Ok(())
    })
}

/// Limits every later `scc_lbox_advance` call on `lbox`: at most `max_wall_time` seconds of
/// wall-clock time and `max_steps` solver steps per call (0 for either: no limit, the
/// default). A call over budget returns SCC_CANCELLED and leaves the run as before it.
///
/// # Safety
/// Any value may be passed as `lbox`; only live handles are acted on.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn scc_lbox_set_budget(
    lbox: *mut SccLbox,
    max_wall_time: f64,
    max_steps: u64,
) -> SccStatus {
    guard("scc_lbox_set_budget", || {
        crate::error::check::non_negative("max_wall_time", max_wall_time)?;
        let wall = Duration::try_from_secs_f64(max_wall_time)
            .map_err(|e| Error::OutOfRange(format!("max_wall_time {max_wall_time} s: {e}")))?;
        let run = run_of(lbox)?;
        let mut lbox = lock(&run)?;
        lbox.set_control(RunControl {
            cancel: Some(run.cancel.clone()),
            max_wall_time: (max_wall_time > 0.0).then_some(wall),
            max_steps: (max_steps > 0).then_some(max_steps),
            poll: None,
        });
        Ok(())
    })
}

/// Writes the latest measurements to `*out`.
///
/// # Safety
/// Any value may be passed as `lbox`; only live handles are acted on. `out` NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn scc_lbox_observe(
    lbox: *const SccLbox,
    out: *mut SccLboxObservation,
) -> SccStatus {
    guard("scc_lbox_observe", || {
        let run = run_of(lbox)?;
        let out = output(out, "out")?;
        let observation = SccLboxObservation::from(lock(&run)?.observe());
        // SAFETY: non-NULL, writable per the contract.
        unsafe { write(out, observation) };
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use crate::apparatus::Apparatus;
    use crate::lbox::LboxApparatus;

    /// The fields of a struct in the committed header, in order, with arrays named once.
    fn header_fields(name: &str) -> Vec<String> {
        let header = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/include/scc.h"));
        let body = header
            .split(&format!("typedef struct {name} {{"))
            .nth(1)
            .and_then(|rest| rest.split(&format!("}} {name};")).next())
            .unwrap_or_else(|| panic!("{name} is not in scc.h"));
        body.lines()
            .map(str::trim)
            .filter(|l| l.ends_with(';') && !l.starts_with("//") && !l.starts_with('*'))
            .map(|l| {
                let field = l.trim_end_matches(';').split_whitespace().last().unwrap();
                field.split('[').next().unwrap().to_string()
            })
            .collect()
    }

    /// Every field of `SccLboxObservation` is an output of the L-box's table, under the
    /// table's name in lower case (the classes of `agg_*_<class>` as the elements of one
    /// array), so the C names cannot drift from the FMU's. An output C does not see (one
    /// added after the struct's layout was fixed) is allowed; the outputs the struct was made
    /// with are all there.
    #[test]
    fn the_c_observation_fields_are_outputs_of_the_table() {
        let fields = header_fields("SccLboxObservation");
        // `stopped` predates the table (`flow_stopped`); the C name stays for source
        // compatibility, since C has no aliases.
        let c_name = |name: &str| match name {
            "flow_stopped" => "stopped".to_string(),
            n if n.starts_with("agg_passed_") => "agg_passed".to_string(),
            n if n.starts_with("agg_section_") => "agg_section".to_string(),
            n => n.to_lowercase(),
        };
        let outputs: Vec<String> =
            LboxApparatus::outputs().iter().map(|o| c_name(o.name)).collect();
        for f in &fields {
            assert!(outputs.contains(f), "scc.h field {f} is no output of the table");
        }
        assert_eq!(fields.len(), 12, "{fields:?}: the struct's layout is fixed (c-api.md)");
    }
}
