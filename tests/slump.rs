//! The slump-flow and J-ring apparatus (src/slump): the quarter domain's mirror planes, the
//! conservation of the sample, saved runs, the J-ring's blocking, and the rheology fit through
//! its C entry point. Coarse (20 and 12.5 mm) so that the file runs in well under a minute; the
//! verification against Huppert and Roussel & Coussot and the spacing study are the commands
//! of docs/VALIDATION.md ("Slump flow").

use scc::apparatus::Run;
use scc::ffi::rheology::{SccRheology, scc_rheology_from_slump_flow};
use scc::ffi::{SccStatus, scc_last_error};
use scc::slump::fit::rheology_from_slump_flow;
use scc::slump::geometry::cone_volume;
use scc::slump::{SlumpApparatus, SlumpConfig, SlumpFlow};

fn coarse(symmetric: bool) -> SlumpConfig {
    SlumpConfig {
        yield_stress: 30.0,
        plastic_viscosity: 20.0,
        spacing: 0.02,
        cone_lift_time: 1.0,
        symmetric,
        ..SlumpConfig::default()
    }
}

/// The quarter with its two mirror planes computes the whole plate's flow. Both start from
/// the same symmetric lattice and run the same pressure preconditioner (the whole plate would
/// otherwise have enough aggregates for the two-level one, and the quarter would run Jacobi,
/// docs/SPH.md). Measured at 20 mm, cone lifted in 1 s: the diameters agree to 2e-6 m (x) and
/// 5e-4 m (y) at 0.2 s, to 4e-4 m at 0.4 s and 2.1e-3 m (0.4 %) at 0.6 s, the kinetic energies
/// to 3e-4, 6e-3 and 1e-2; the test allows 0.6 % and 2 %. The agreement is not to round-off: the whole plate is not
/// exactly symmetric itself (its +x and -x fronts differ by 2.4e-4 m at 0.2 s, where a 1e-9
/// change of the density moves them by 1e-11 m), which points at decisions on the lattice
/// (thresholds met exactly by a symmetric configuration) that round-off tips differently in
/// mirrored places. The centre height, read over a 40 mm column that holds a few particles,
/// differs by up to 12.6 mm at 0.4 s (8 particles' worth) and is not compared; docs/SPH.md
/// keeps this as an open point.
#[test]
fn the_quarter_domain_computes_the_whole_plate() {
    use scc::slump::measure::Reading;
    let engine = |symmetric: bool| {
        let config = coarse(symmetric);
        let r0 = scc::slump::scene::effective_spacing(&config);
        let (scene, mut params) = scc::slump::scene::build::<3>(&config, r0).unwrap();
        params.pressure_coarse_min_aggregates = usize::MAX;
        let reading =
            Reading { spacing: r0, particle_volume: r0.powi(3), three_d: true, symmetric };
        (scc::sph::Simulation::new(scene, params).unwrap(), reading)
    };
    let (mut quarter, q_reading) = engine(true);
    let (mut whole, w_reading) = engine(false);
    assert_eq!(4 * quarter.fluid_count(), whole.fluid_count());
    let positions = |s: &scc::sph::Simulation<3>| -> Vec<[f64; 3]> {
        s.positions().iter().map(|x| [x[0], x[1], x[2]]).collect()
    };
    for t in [0.2, 0.4, 0.6] {
        quarter.advance_to(t, |_| {}).unwrap();
        whole.advance_to(t, |_| {}).unwrap();
        let (qp, wp) = (positions(&quarter), positions(&whole));
        let (qd, wd) = (q_reading.diameters(&qp), w_reading.diameters(&wp));
        let (qh, wh) = (q_reading.blocking_step(&qp).1, w_reading.blocking_step(&wp).1);
        eprintln!("centre height at {t} s: {:.2e}", qh - wh);
        for (a, b, what) in [(qd.0, wd.0, "diameter x"), (qd.1, wd.1, "diameter y")] {
            eprintln!("{what} at {t} s: {:.2e}", a - b);
            assert!((a - b).abs() < 6e-3 * b, "{what} at {t} s: quarter {a}, whole {b}");
        }
        let energy = 4.0 * quarter.kinetic_energy() / whole.kinetic_energy() - 1.0;
        eprintln!("energy at {t} s: {energy:.2e}");
        assert!(energy.abs() < 0.02, "kinetic energy at {t} s: {energy:e}");
    }
    assert!(q_reading.diameters(&positions(&quarter)).0 > 0.3, "the concrete has spread");
    // No particle of the quarter crossed a plane.
    assert!(quarter.positions().iter().all(|p| p[0] <= 0.0 && p[1] <= 0.0));
}

/// The sample keeps its particles and its volume: the snapped fill holds the cone's 5.50 l
/// within 0.3 %, nothing runs off the plate, and the measured volume changes by under 2 %.
#[test]
fn the_sample_is_conserved_and_a_saved_run_replays_bit_for_bit() {
    let mut run = SlumpFlow::new(coarse(true)).unwrap();
    let r0 = run.spacing();
    let volume = 4.0 * run.fluid_count() as f64 * r0.powi(3);
    assert!((volume / cone_volume() - 1.0).abs() < 3e-3, "{volume} m^3 at {r0} m");
    run.advance(0.5, |_| {}).unwrap();
    let saved = run.save();
    run.advance(1.0, |_| {}).unwrap();
    let o = run.observe().clone();
    assert_eq!(o.spilled_fraction, 0.0);
    assert!(o.volume_error.abs() < 0.02, "{o:?}");
    assert!(o.cone_lift_fraction == 1.0 && o.t500 > 0.0, "{o:?}");
    let mut replay = SlumpFlow::load(&saved).unwrap();
    replay.advance(1.0, |_| {}).unwrap();
    assert_eq!(replay.observe(), &o);
    assert!(Run::<scc::lbox::LboxApparatus>::load(&saved).is_err(), "not an L-box state");
}

/// The ring holds concrete back: with the same rheology the J-ring's spread is below the
/// slump flow's and the concrete stands higher inside the ring than outside (PJ > 0).
#[test]
fn the_j_ring_blocks() {
    let base = SlumpConfig { spacing: 0.0125, end_time: 1.6, ..coarse(true) };
    let mut free = SlumpFlow::new(base.clone()).unwrap();
    let mut ring = SlumpFlow::new(SlumpConfig { j_ring: true, ..base }).unwrap();
    free.run(|_| {}).unwrap();
    ring.run(|_| {}).unwrap();
    let (f, r) = (free.observe(), ring.observe());
    eprintln!(
        "SF {} SF_J {} PJ {} t500 {} t500J {}",
        f.spread, r.spread, r.blocking_step, f.t500, r.t500
    );
    assert!(r.blocking_step > 0.0 && f.blocking_step == 0.0, "{r:?}");
}

/// Out-of-range configurations are refused before anything is built, naming the setting.
#[test]
fn bad_configurations_are_refused_with_the_setting_named() {
    let d = SlumpConfig::default();
    for (config, word) in [
        (SlumpConfig { cone_lift_time: 0.01, ..d.clone() }, "cone_lift_time"),
        (SlumpConfig { spacing: 0.04, ..d.clone() }, "particle_spacing"),
        (SlumpConfig { plastic_viscosity: f64::NAN, ..d.clone() }, "plastic_viscosity"),
        (
            SlumpConfig { j_ring: true, dimension: scc::apparatus::Dimension::Two, ..d.clone() },
            "J-ring",
        ),
        (SlumpConfig { spacing: 1e-4, ..d.clone() }, "max_particles"),
    ] {
        let e = SlumpFlow::new(config).err().expect("refused");
        assert!(e.message().contains(word), "{word}: {}", e.message());
    }
    // The tables list every contract name of fmu.md's slump-flow FMU.
    let names: Vec<&str> =
        scc::apparatus::table_rows::<SlumpApparatus>().iter().map(|r| r.name).collect();
    for n in [
        "yield_stress",
        "plastic_viscosity",
        "cone_lift_time",
        "density",
        "particle_spacing",
        "j_ring",
        "seed",
        "spread",
        "t500",
        "flow_stopped",
        "blocking_step",
        "volume_error",
    ] {
        assert!(names.contains(&n), "{n} missing");
    }
}

fn last_error() -> String {
    // SAFETY: scc_last_error returns a valid NUL-terminated string owned by the library.
    unsafe { std::ffi::CStr::from_ptr(scc_last_error()) }.to_string_lossy().into_owned()
}

/// `scc_rheology_from_slump_flow` gives the library's fit, and refuses bad input with a
/// status and a message, leaving `out` untouched.
#[test]
fn the_c_fit_equals_the_library_fit_and_refuses_bad_input() {
    let mut out = SccRheology::default();
    let status = scc_rheology_from_slump_flow(0.655, 1.40, 2310.3, &mut out);
    assert_eq!(status, SccStatus::SCC_OK, "{}", last_error());
    let fit = rheology_from_slump_flow(0.655, 1.40, 2310.3).unwrap();
    assert_eq!(
        (out.yield_stress, out.plastic_viscosity),
        (fit.yield_stress, fit.plastic_viscosity)
    );
    // 60C: the closed form's 32.4 Pa, and a viscosity of the order Huppert's law gives.
    assert!((out.yield_stress - 32.4).abs() < 0.1, "{out:?}");
    assert!(out.plastic_viscosity > 10.0 && out.plastic_viscosity < 100.0, "{out:?}");
    let sentinel = SccRheology { yield_stress: -7.0, plastic_viscosity: -7.0 };
    for (spread, t500, density, status, word) in [
        (f64::NAN, 1.4, 2310.0, SccStatus::SCC_INVALID_ARGUMENT, "spread"),
        (0.655, 0.0, 2310.0, SccStatus::SCC_INVALID_ARGUMENT, "t500"),
        (0.655, 1.4, f64::INFINITY, SccStatus::SCC_INVALID_ARGUMENT, "density"),
        (0.45, 1.4, 2310.0, SccStatus::SCC_OUT_OF_RANGE, "500 mm"),
        (0.655, 60.0, 2310.0, SccStatus::SCC_OUT_OF_RANGE, "t500"),
        (1.5, 1.0, 2310.0, SccStatus::SCC_OUT_OF_RANGE, "surface"),
    ] {
        let mut out = sentinel;
        assert_eq!(scc_rheology_from_slump_flow(spread, t500, density, &mut out), status);
        assert_eq!(out, sentinel, "out must stay untouched");
        assert!(last_error().contains(word), "{word}: {}", last_error());
    }
    let null = scc_rheology_from_slump_flow(0.655, 1.4, 2310.0, std::ptr::null_mut());
    assert_eq!(null, SccStatus::SCC_INVALID_ARGUMENT);
}
