//! Cost of the FMI layer: the same L-box run stepped directly through `Lbox::advance` and
//! through the exported `fmi2DoStep`, alternated A B A B ... in one process so that machine
//! noise hits both alike. Reproduce with `cargo bench --bench fmu`.

use std::ffi::CString;
use std::time::Instant;

use scc::fmi::fmi2::*;
use scc::fmi::served::lbox_token;
use scc::lbox::config::LboxConfig;
use scc::lbox::simulation::Lbox;

/// The value reference of an L-box FMU variable, by name.
fn vr(name: &str) -> u32 {
    scc::fmi::served::value_reference("SccLBox", name).expect(name)
}

const STEP: f64 = 0.05;
const STEPS: usize = 10;

fn config() -> LboxConfig {
    LboxConfig {
        dimension: scc::apparatus::Dimension::Two,
        spacing: 0.0125,
        gate_lift_time: 0.1,
        ..Default::default()
    }
}

fn direct() -> (f64, f64) {
    let start = Instant::now();
    let mut run = Lbox::new(config()).expect("valid configuration");
    // Communication points accumulate t += h, as a master's do: the same end times as the FMU.
    let mut t = 0.0;
    for _ in 0..STEPS {
        t += STEP;
        run.advance(t, |_| {}).expect("stable run");
    }
    (start.elapsed().as_secs_f64(), run.observe().flow_front)
}

fn through_fmi() -> (f64, f64) {
    let start = Instant::now();
    let token = CString::new(lbox_token()).unwrap();
    // SAFETY: valid strings; NULL callbacks are allowed.
    let c = unsafe {
        fmi2Instantiate(
            c"bench".as_ptr(),
            1,
            token.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        )
    };
    assert!(!c.is_null());
    let c0 = config();
    unsafe {
        fmi2SetInteger(c, [vr("dimension")].as_ptr(), 1, &2);
        fmi2SetReal(c, [vr("particle_spacing")].as_ptr(), 1, &c0.spacing);
        fmi2SetReal(c, [vr("gate_lift_time")].as_ptr(), 1, &c0.gate_lift_time);
    }
    fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0);
    fmi2EnterInitializationMode(c);
    fmi2ExitInitializationMode(c);
    let mut t = 0.0;
    for _ in 0..STEPS {
        assert_eq!(fmi2DoStep(c, t, STEP, 1), 0);
        t += STEP;
    }
    let mut front = 0.0;
    unsafe {
        fmi2GetReal(c, [vr("flow_front")].as_ptr(), 1, &mut front);
        fmi2FreeInstance(c);
    }
    (start.elapsed().as_secs_f64(), front)
}

fn main() {
    let rounds = 5;
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for _ in 0..rounds {
        let (ta, fa) = direct();
        let (tb, fb) = through_fmi();
        assert_eq!(fa, fb, "the FMU must give the direct run's numbers");
        a.push(ta);
        b.push(tb);
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (ma, mb) = (median(&mut a), median(&mut b));
    println!("L-box 2D, 12.5 mm, 0.5 s in {STEPS} communication steps, {rounds} alternated rounds");
    println!("| run | median wall s |");
    println!("|---|---|");
    println!("| direct Lbox::advance | {ma:.3} |");
    println!("| through fmi2DoStep | {mb:.3} |");
    println!("FMI layer cost: ratio {:.4}", mb / ma);
}
