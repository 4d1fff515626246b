//! Stability of a slow Bingham free-surface flow over seconds: the 2D mid-plane L-box with
//! the thesis's 60C mix (eta 9 Pa s, here tau_y 30 Pa, the slump-flow magnitude), gate lifted
//! in 0.5 s, run to 3 s (the surge reflects from the end wall and sloshes back until ~2.4 s). Before the free-surface fix (a crowded particle taken for surface
//! got p = 0 and the film on the floor collapsed into clusters) this run ended with a
//! particle ejected next to the gate plate at t ~ 0.75-0.9 s.

use scc::lbox::config::LboxConfig;
use scc::lbox::scene::effective_spacing;
use scc::lbox::simulation::Lbox;

#[test]
fn two_dimensional_lbox_settles_without_ejections_and_keeps_its_volume() {
    let config = LboxConfig {
        dimension: scc::apparatus::Dimension::Two,
        spacing: 0.0125,
        yield_stress: 30.0,
        plastic_viscosity: 9.0,
        gate_lift_time: 0.5,
        end_time: 3.0,
        stop_when_at_rest: false,
        ..Default::default()
    };
    let density = config.density;
    let mut lbox = Lbox::new(config).unwrap();
    let mass = density * lbox.fluid_count() as f64 * effective_spacing(0.0125).powi(2);
    let mut peak_rms: f64 = 0.0;
    let mut worst_volume: f64 = 0.0;
    lbox.run(|o| {
        peak_rms = peak_rms.max((2.0 * o.kinetic_energy / mass).sqrt());
        worst_volume = worst_volume.max(o.volume_error.abs());
    })
    .expect("the run must reach t = 3 s without an error");
    let last = lbox.observe();
    let final_rms = (2.0 * last.kinetic_energy / mass).sqrt();
    assert!((last.time - 3.0).abs() < 1e-6, "stopped at t = {}", last.time);
    // The surge peaks near 1 m/s; by 3 s the concrete has nearly stopped.
    assert!(peak_rms > 0.3, "peak rms speed {peak_rms} m/s: the concrete did not flow");
    assert!(final_rms < 0.05 * peak_rms, "rms speed {final_rms} m/s at 3 s (peak {peak_rms})");
    // The surge runs up the end wall and some of it goes over the top: measured, 13 of 384
    // particles (3.4 %) cross the wall's outer face above its top at 0.96-1.2 s, sliding
    // over the edge at 0.4-0.5 m/s, and are removed as spilled. (Before removal existed they
    // stayed perched on the outer corner of the wall top, held by the wall pressure.)
    let (spilled, fraction) = lbox.spilled();
    assert!(fraction < 0.06, "{spilled} particles ({fraction}) spilled");
    // The goal (issue 4) is 0.5 % at the end of a run, beyond the spill; during the surge the
    // measure itself (nominal volumes in the surface region, kernel volumes in the bulk)
    // swings by more (measured 0.67 % peak at this coarse spacing, 0.44 % at 10 mm).
    let kept = last.volume_error + fraction;
    assert!(kept.abs() < 5e-3, "final volume error {} with {fraction} spilled", last.volume_error);
    assert!(worst_volume < 1e-2 + fraction, "volume error reached {worst_volume}");
    // The concrete went through the gate and reached the end of the channel.
    assert!(last.t400 > 0.0 && last.h2 > 0.0, "{last:?}");
}
