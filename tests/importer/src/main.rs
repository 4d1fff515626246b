//! A second importer of the L-box FMUs, independent of fmpy: the `fmi` crate (the import side
//! of rust-fmi) unpacks each archive, parses its modelDescription.xml with its own schema,
//! loads the binary from the standard platform folder and resolves every function it binds
//! (an archive lacking one would fail here), exactly as a foreign tool would.
//!
//! For each of `fmu/SccLBox.fmu` (FMI 2.0 CS) and `fmu/SccLBox-fmi3.fmu` (FMI 3.0 CS) it
//! instantiates, sets the parameters and inputs by the names the XML declares, initialises,
//! steps to `END_TIME` at `STEP`, reads the outputs, refuses a NaN input, and frees. It then
//! checks the two runs agree bit for bit and that the flow is physical. Exit status 0 when all
//! checks pass, 1 otherwise, with one line per check.
//!
//!     cargo run --release -- [FMU2 [FMU3]]   (defaults: $SCC_FMU2, $SCC_FMU3, ../../fmu/...)

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation as _, Common as _};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation as _, Common as _, Fmi3Model as _, GetSet as _};
use fmi::traits::FmiImport;

/// A coarse, fast case: the 2D mid-plane slice at 25 mm (about a second of wall time).
const SPACING: f64 = 0.025;
const DIMENSION: i32 = 2;
/// Mix 60C (Table 7.1 viscosity), a yield stress of the slump-spread order, the default 1.0 s
/// lift (a 0.5 s lift at this spacing splashes a particle over the end wall at ~1 s).
const PLASTIC_VISCOSITY: f64 = 9.0;
const YIELD_STRESS: f64 = 32.4;
const GATE_LIFT_TIME: f64 = 1.0;
/// Long enough for the front to pass 400 mm in this case (t400 about 0.7 s).
const END_TIME: f64 = 1.5;
const STEP: f64 = 0.05;

/// The real outputs compared between the two standards, by their XML names.
const REAL_OUTPUTS: [&str; 7] = ["flow_front", "H1", "H2", "H2_H1", "t200", "t400", "volume_error"];

#[derive(Debug, Clone, PartialEq)]
struct Run {
    reals: Vec<f64>,
    stopped: bool,
    nan_refused: bool,
    wall_s: f64,
}

impl Run {
    fn get(&self, name: &str) -> f64 {
        self.reals[REAL_OUTPUTS.iter().position(|n| *n == name).expect("a compared output")]
    }
}

type Failure = String;

fn fail<E: std::fmt::Debug>(what: &str) -> impl FnOnce(E) -> Failure + '_ {
    move |e| format!("{what}: {e:?}")
}

/// Drives the FMI 2.0 archive through `fmi::fmi2`.
fn run_fmi2(path: &PathBuf) -> Result<Run, Failure> {
    let start = Instant::now();
    let import: Fmi2Import = fmi::import::from_path(path).map_err(fail("import"))?;
    let md = import.model_description();
    let vr = |name: &str| {
        md.model_variable_by_name(name).map(|v| v.value_reference).map_err(fail("variable"))
    };
    let (spacing, dimension) = (vr("particle_spacing")?, vr("dimension")?);
    let inputs = [vr("plastic_viscosity")?, vr("yield_stress")?, vr("gate_lift_time")?];
    let outputs = REAL_OUTPUTS.iter().map(|n| vr(n)).collect::<Result<Vec<_>, _>>()?;
    let stopped_vr = vr("flow_stopped")?;

    let mut instance =
        import.instantiate_cs("importer", false, false).map_err(fail("instantiate"))?;
    instance.set_real(&[spacing], &[SPACING]).map_err(fail("set particle_spacing"))?;
    instance.set_integer(&[dimension], &[DIMENSION]).map_err(fail("set dimension"))?;
    instance
        .set_real(&inputs, &[PLASTIC_VISCOSITY, YIELD_STRESS, GATE_LIFT_TIME])
        .map_err(fail("set inputs"))?;
    instance.setup_experiment(None, 0.0, None).map_err(fail("setupExperiment"))?;
    instance.enter_initialization_mode().map_err(fail("enterInitializationMode"))?;
    instance.exit_initialization_mode().map_err(fail("exitInitializationMode"))?;
    let steps = (END_TIME / STEP).round() as usize;
    let mut time = 0.0;
    for _ in 0..steps {
        instance.do_step(time, STEP, true).map_err(fail("doStep"))?;
        time += STEP;
    }
    let mut reals = vec![0.0; outputs.len()];
    instance.get_real(&outputs, &mut reals).map_err(fail("getReal"))?;
    let mut stopped = [0];
    instance.get_boolean(&[stopped_vr], &mut stopped).map_err(fail("getBoolean"))?;
    let nan_refused = instance.set_real(&inputs[..1], &[f64::NAN]).is_err();
    instance.terminate().map_err(fail("terminate"))?;
    drop(instance); // fmi2FreeInstance
    Ok(Run { reals, stopped: stopped[0] != 0, nan_refused, wall_s: start.elapsed().as_secs_f64() })
}

/// Drives the FMI 3.0 archive through `fmi::fmi3`.
fn run_fmi3(path: &PathBuf) -> Result<Run, Failure> {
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
    let (spacing, dimension) = (vr("particle_spacing")?, vr("dimension")?);
    let inputs = [vr("plastic_viscosity")?, vr("yield_stress")?, vr("gate_lift_time")?];
    let outputs = REAL_OUTPUTS.iter().map(|n| vr(n)).collect::<Result<Vec<_>, _>>()?;
    let stopped_vr = vr("flow_stopped")?;

    let mut instance = import
        .instantiate_cs("importer", false, false, false, false, &[])
        .map_err(fail("instantiate"))?;
    instance.set_float64(&[spacing], &[SPACING]).map_err(fail("set particle_spacing"))?;
    instance.set_int32(&[dimension], &[DIMENSION]).map_err(fail("set dimension"))?;
    instance
        .set_float64(&inputs, &[PLASTIC_VISCOSITY, YIELD_STRESS, GATE_LIFT_TIME])
        .map_err(fail("set inputs"))?;
    instance.enter_initialization_mode(None, 0.0, None).map_err(fail("enterInitializationMode"))?;
    instance.exit_initialization_mode().map_err(fail("exitInitializationMode"))?;
    let steps = (END_TIME / STEP).round() as usize;
    let mut time = 0.0;
    for _ in 0..steps {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        instance
            .do_step(time, STEP, true, &mut event, &mut terminate, &mut early, &mut last)
            .map_err(fail("doStep"))?;
        if terminate || early {
            return Err(format!(
                "doStep at t = {time}: terminate {terminate}, early return {early}"
            ));
        }
        time += STEP;
    }
    let mut reals = vec![0.0; outputs.len()];
    instance.get_float64(&outputs, &mut reals).map_err(fail("getFloat64"))?;
    let mut stopped = [false];
    instance.get_boolean(&[stopped_vr], &mut stopped).map_err(fail("getBoolean"))?;
    let nan_refused = instance.set_float64(&inputs[..1], &[f64::NAN]).is_err();
    instance.terminate().map_err(fail("terminate"))?;
    drop(instance); // fmi3FreeInstance
    Ok(Run { reals, stopped: stopped[0], nan_refused, wall_s: start.elapsed().as_secs_f64() })
}

fn archive(arg: Option<String>, env: &str, default: &str) -> PathBuf {
    arg.or_else(|| std::env::var(env).ok()).map(PathBuf::from).unwrap_or_else(|| {
        PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fmu")).join(default)
    })
}

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let fmu2 = archive(args.next(), "SCC_FMU2", "SccLBox.fmu");
    let fmu3 = archive(args.next(), "SCC_FMU3", "SccLBox-fmi3.fmu");
    let mut failures = 0;
    let mut check = |ok: bool, what: String| {
        println!("{} {what}", if ok { "ok  " } else { "FAIL" });
        failures += usize::from(!ok);
    };
    let runs = [("FMI 2.0", run_fmi2(&fmu2)), ("FMI 3.0", run_fmi3(&fmu3))];
    let mut done = Vec::new();
    for (standard, run) in runs {
        match run {
            Err(e) => check(false, format!("{standard}: {e}")),
            Ok(run) => {
                let (t200, t400, ratio) = (run.get("t200"), run.get("t400"), run.get("H2_H1"));
                check(
                    true,
                    format!(
                        "{standard}: instantiated, initialised, {:.0} steps of {STEP} s, freed ({:.1} s wall): \
                     front {:.3} m, t200 {t200:.3} s, t400 {t400:.3} s, H1 {:.4} m, H2 {:.4} m, H2/H1 {ratio:.3}, \
                     volume error {:.2e}, stopped {}",
                        END_TIME / STEP,
                        run.wall_s,
                        run.get("flow_front"),
                        run.get("H1"),
                        run.get("H2"),
                        run.get("volume_error"),
                        run.stopped
                    ),
                );
                check(
                    t200 > 0.0 && t400 > t200,
                    format!("{standard}: 0 < t200 < t400 ({t200}, {t400})"),
                );
                check(run.get("flow_front") >= 0.4, format!("{standard}: front past 400 mm"));
                // Mid-surge the concrete piles up against the end wall, so H2/H1 may pass 1;
                // it is the ratio of two depths in the box and equals H2 / H1.
                let (h1, h2) = (run.get("H1"), run.get("H2"));
                check(
                    h1 > 0.0 && (ratio - h2 / h1).abs() <= 1e-12 * ratio.abs().max(1.0),
                    format!("{standard}: H2/H1 = H2 / H1 ({ratio})"),
                );
                check(
                    run.get("volume_error").abs() < 0.05,
                    format!("{standard}: |volume error| < 5 %"),
                );
                check(
                    run.nan_refused,
                    format!("{standard}: a NaN viscosity is refused with an error"),
                );
                done.push(run);
            }
        }
    }
    if let [a, b] = done.as_slice() {
        check(
            a.reals == b.reals && a.stopped == b.stopped,
            "FMI 2.0 and FMI 3.0 outputs are identical".into(),
        );
    }
    if failures == 0 {
        println!("fmi crate importer: all checks passed");
        ExitCode::SUCCESS
    } else {
        println!("fmi crate importer: {failures} check(s) failed");
        ExitCode::FAILURE
    }
}
