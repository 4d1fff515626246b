//! A second importer of the L-box and slump-flow FMUs, independent of fmpy: the `fmi` crate (the import side
//! of rust-fmi) unpacks each archive, parses its modelDescription.xml with its own schema,
//! loads the binary from the standard platform folder and resolves every function it binds
//! (an archive lacking one would fail here), exactly as a foreign tool would.
//!
//! For each of `fmu/SccLBox.fmu` (FMI 2.0 CS), `fmu/SccLBox-fmi3.fmu` (FMI 3.0 CS) and the
//! two slump-flow archives it instantiates, sets the parameters and inputs by the names the
//! XML declares, initialises, steps to the case's end time, reads the outputs, refuses a NaN
//! input, and frees. It then checks the two standards agree bit for bit and that the flow is
//! physical. Exit status 0 when all checks pass, 1 otherwise, with one line per check.
//!
//!     cargo run --release -- [FMU2 [FMU3 [SLUMP_FMU2 [SLUMP_FMU3]]]]
//!     (defaults: $SCC_FMU2, $SCC_FMU3, $SCC_SLUMP_FMU2, $SCC_SLUMP_FMU3, ../../fmu/...)

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation as _, Common as _};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation as _, Common as _, Fmi3Model as _, GetSet as _};
use fmi::traits::FmiImport;

/// What one importer run sets, steps and reads.
struct Case {
    /// Real parameters and inputs, by name.
    reals: &'static [(&'static str, f64)],
    /// Integer parameters, by name.
    integers: &'static [(&'static str, i32)],
    /// The input a NaN is tried on.
    nan_input: &'static str,
    /// The real outputs compared between the two standards.
    outputs: &'static [&'static str],
    end_time: f64,
    step: f64,
}

/// The L-box: the 2D mid-plane slice at 25 mm (about a second of wall time), mix 60C (Table
/// 7.1 viscosity), a yield stress of the slump-spread order, the default 1.0 s lift (a 0.5 s
/// lift at this spacing splashes a particle over the end wall at ~1 s), to 1.5 s: long enough
/// for the front to pass 400 mm (t400 about 0.7 s).
const LBOX: Case = Case {
    reals: &[
        ("particle_spacing", 0.025),
        ("plastic_viscosity", 9.0),
        ("yield_stress", 32.4),
        ("gate_lift_time", 1.0),
    ],
    integers: &[("dimension", 2)],
    nan_input: "plastic_viscosity",
    outputs: &["flow_front", "H1", "H2", "H2_H1", "t200", "t400", "volume_error"],
    end_time: 1.5,
    step: 0.05,
};

/// The slump flow: the 3D quarter domain at 25 mm (a few seconds of wall time), mix 60C's
/// fitted rheology, the cone lifted in 1 s, to 2 s: the spread passes 500 mm.
const SLUMP: Case = Case {
    reals: &[
        ("particle_spacing", 0.025),
        ("plastic_viscosity", 20.0),
        ("yield_stress", 20.0),
        ("cone_lift_time", 1.0),
    ],
    integers: &[("dimension", 3)],
    nan_input: "yield_stress",
    outputs: &["spread", "t500", "blocking_step", "volume_error"],
    end_time: 2.0,
    step: 0.1,
};

#[derive(Debug, Clone, PartialEq)]
struct Run {
    reals: Vec<f64>,
    stopped: bool,
    nan_refused: bool,
    wall_s: f64,
}

impl Run {
    fn get(&self, case: &Case, name: &str) -> f64 {
        self.reals[case.outputs.iter().position(|n| *n == name).expect("a compared output")]
    }
}

type Failure = String;

fn fail<E: std::fmt::Debug>(what: &str) -> impl FnOnce(E) -> Failure + '_ {
    move |e| format!("{what}: {e:?}")
}

/// Drives the FMI 2.0 archive through `fmi::fmi2`.
fn run_fmi2(path: &PathBuf, case: &Case) -> Result<Run, Failure> {
    let start = Instant::now();
    let import: Fmi2Import = fmi::import::from_path(path).map_err(fail("import"))?;
    let md = import.model_description();
    let vr = |name: &str| {
        md.model_variable_by_name(name).map(|v| v.value_reference).map_err(fail("variable"))
    };
    let outputs = case.outputs.iter().map(|n| vr(n)).collect::<Result<Vec<_>, _>>()?;
    let stopped_vr = vr("flow_stopped")?;

    let mut instance =
        import.instantiate_cs("importer", false, false).map_err(fail("instantiate"))?;
    for &(name, value) in case.reals {
        instance.set_real(&[vr(name)?], &[value]).map_err(fail(name))?;
    }
    for &(name, value) in case.integers {
        instance.set_integer(&[vr(name)?], &[value]).map_err(fail(name))?;
    }
    instance.setup_experiment(None, 0.0, None).map_err(fail("setupExperiment"))?;
    instance.enter_initialization_mode().map_err(fail("enterInitializationMode"))?;
    instance.exit_initialization_mode().map_err(fail("exitInitializationMode"))?;
    let steps = (case.end_time / case.step).round() as usize;
    let mut time = 0.0;
    for _ in 0..steps {
        instance.do_step(time, case.step, true).map_err(fail("doStep"))?;
        time += case.step;
    }
    let mut reals = vec![0.0; outputs.len()];
    instance.get_real(&outputs, &mut reals).map_err(fail("getReal"))?;
    let mut stopped = [0];
    instance.get_boolean(&[stopped_vr], &mut stopped).map_err(fail("getBoolean"))?;
    let nan_refused = instance.set_real(&[vr(case.nan_input)?], &[f64::NAN]).is_err();
    instance.terminate().map_err(fail("terminate"))?;
    drop(instance); // fmi2FreeInstance
    Ok(Run { reals, stopped: stopped[0] != 0, nan_refused, wall_s: start.elapsed().as_secs_f64() })
}

/// Drives the FMI 3.0 archive through `fmi::fmi3`.
fn run_fmi3(path: &PathBuf, case: &Case) -> Result<Run, Failure> {
    let start = Instant::now();
    let import: Fmi3Import = fmi::import::from_path(path).map_err(fail("import"))?;
    let md = import.model_description();
    let vr = |name: &str| {
        md.model_variables
            .iter_abstract()
            .find(|v| v.name() == name)
            .map(|v| v.value_reference())
            .ok_or_else(|| format!("variable {name} not in modelDescription.xml"))
    };
    let outputs = case.outputs.iter().map(|n| vr(n)).collect::<Result<Vec<_>, _>>()?;
    let stopped_vr = vr("flow_stopped")?;

    let mut instance = import
        .instantiate_cs("importer", false, false, false, false, &[])
        .map_err(fail("instantiate"))?;
    for &(name, value) in case.reals {
        instance.set_float64(&[vr(name)?], &[value]).map_err(fail(name))?;
    }
    for &(name, value) in case.integers {
        instance.set_int32(&[vr(name)?], &[value]).map_err(fail(name))?;
    }
    instance.enter_initialization_mode(None, 0.0, None).map_err(fail("enterInitializationMode"))?;
    instance.exit_initialization_mode().map_err(fail("exitInitializationMode"))?;
    let steps = (case.end_time / case.step).round() as usize;
    let mut time = 0.0;
    for _ in 0..steps {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        instance
            .do_step(time, case.step, true, &mut event, &mut terminate, &mut early, &mut last)
            .map_err(fail("doStep"))?;
        if terminate || early {
            return Err(format!(
                "doStep at t = {time}: terminate {terminate}, early return {early}"
            ));
        }
        time += case.step;
    }
    let mut reals = vec![0.0; outputs.len()];
    instance.get_float64(&outputs, &mut reals).map_err(fail("getFloat64"))?;
    let mut stopped = [false];
    instance.get_boolean(&[stopped_vr], &mut stopped).map_err(fail("getBoolean"))?;
    let nan_refused = instance.set_float64(&[vr(case.nan_input)?], &[f64::NAN]).is_err();
    instance.terminate().map_err(fail("terminate"))?;
    drop(instance); // fmi3FreeInstance
    Ok(Run { reals, stopped: stopped[0], nan_refused, wall_s: start.elapsed().as_secs_f64() })
}

fn archive(arg: Option<String>, env: &str, default: &str) -> PathBuf {
    arg.or_else(|| std::env::var(env).ok()).map(PathBuf::from).unwrap_or_else(|| {
        PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fmu")).join(default)
    })
}

/// The L-box's physical checks of one run.
fn lbox_checks(run: &Run, standard: &str, check: &mut dyn FnMut(bool, String)) {
    let c = &LBOX;
    let (t200, t400, ratio) = (run.get(c, "t200"), run.get(c, "t400"), run.get(c, "H2_H1"));
    check(
        true,
        format!(
            "L-box {standard}: instantiated, initialised, {:.0} steps of {} s, freed ({:.1} s wall): \
             front {:.3} m, t200 {t200:.3} s, t400 {t400:.3} s, H1 {:.4} m, H2 {:.4} m, H2/H1 {ratio:.3}, \
             volume error {:.2e}, stopped {}",
            c.end_time / c.step,
            c.step,
            run.wall_s,
            run.get(c, "flow_front"),
            run.get(c, "H1"),
            run.get(c, "H2"),
            run.get(c, "volume_error"),
            run.stopped
        ),
    );
    check(t200 > 0.0 && t400 > t200, format!("L-box {standard}: 0 < t200 < t400 ({t200}, {t400})"));
    check(run.get(c, "flow_front") >= 0.4, format!("L-box {standard}: front past 400 mm"));
    // Mid-surge the concrete piles up against the end wall, so H2/H1 may pass 1; it is the
    // ratio of two depths in the box and equals H2 / H1.
    let (h1, h2) = (run.get(c, "H1"), run.get(c, "H2"));
    check(
        h1 > 0.0 && (ratio - h2 / h1).abs() <= 1e-12 * ratio.abs().max(1.0),
        format!("L-box {standard}: H2/H1 = H2 / H1 ({ratio})"),
    );
}

/// The slump flow's physical checks of one run.
fn slump_checks(run: &Run, standard: &str, check: &mut dyn FnMut(bool, String)) {
    let c = &SLUMP;
    let (spread, t500) = (run.get(c, "spread"), run.get(c, "t500"));
    check(
        true,
        format!(
            "slump flow {standard}: instantiated, initialised, {:.0} steps of {} s, freed \
             ({:.1} s wall): spread {spread:.3} m, t500 {t500:.3} s, volume error {:.2e}",
            c.end_time / c.step,
            c.step,
            run.wall_s,
            run.get(c, "volume_error"),
        ),
    );
    check(
        spread > 0.5 && spread < 1.0 && t500 > 0.0 && t500 < c.end_time,
        format!("slump flow {standard}: past 500 mm within the run, on the plate"),
    );
    check(run.get(c, "blocking_step") == 0.0, format!("slump flow {standard}: no ring, no step"));
}

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let fmu2 = archive(args.next(), "SCC_FMU2", "SccLBox.fmu");
    let fmu3 = archive(args.next(), "SCC_FMU3", "SccLBox-fmi3.fmu");
    let slump2 = archive(args.next(), "SCC_SLUMP_FMU2", "SccSlumpFlow.fmu");
    let slump3 = archive(args.next(), "SCC_SLUMP_FMU3", "SccSlumpFlow-fmi3.fmu");
    let mut failures = 0;
    let mut check = |ok: bool, what: String| {
        println!("{} {what}", if ok { "ok  " } else { "FAIL" });
        failures += usize::from(!ok);
    };
    type Checks = fn(&Run, &str, &mut dyn FnMut(bool, String));
    let models: [(&str, &Case, [&PathBuf; 2], Checks); 2] = [
        ("L-box", &LBOX, [&fmu2, &fmu3], lbox_checks),
        ("slump flow", &SLUMP, [&slump2, &slump3], slump_checks),
    ];
    for (model, case, [two, three], checks) in models {
        let runs = [("FMI 2.0", run_fmi2(two, case)), ("FMI 3.0", run_fmi3(three, case))];
        let mut done = Vec::new();
        for (standard, run) in runs {
            match run {
                Err(e) => check(false, format!("{model} {standard}: {e}")),
                Ok(run) => {
                    checks(&run, standard, &mut check);
                    check(
                        run.get(case, "volume_error").abs() < 0.05,
                        format!("{model} {standard}: |volume error| < 5 %"),
                    );
                    check(
                        run.nan_refused,
                        format!(
                            "{model} {standard}: a NaN {} is refused with an error",
                            case.nan_input
                        ),
                    );
                    done.push(run);
                }
            }
        }
        if let [a, b] = done.as_slice() {
            check(
                a.reals == b.reals && a.stopped == b.stopped,
                format!("{model}: FMI 2.0 and FMI 3.0 outputs are identical"),
            );
        }
    }
    if failures == 0 {
        println!("fmi crate importer: all checks passed");
        ExitCode::SUCCESS
    } else {
        println!("fmi crate importer: {failures} check(s) failed");
        ExitCode::FAILURE
    }
}
