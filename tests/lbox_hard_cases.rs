//! Stability of the L-box on hard cases (issue 5), at the coarse 25 mm spacing so each runs in
//! seconds: a yield stress too high for the front to reach 400 mm, a thin mix released at
//! once, a thick mix under a slow gate, and three bars with the coarse aggregates.
//!
//! Tolerances, measured at this spacing (3D, half width unless aggregates are on):
//! - the front, once past 100 mm, never retreats by more than one spacing without bars in the
//!   way (measured: at most 21 mm; it is quantised by the particle cells of the front bins, and
//!   a thin film that breaks into bins of fewer than three particles moves it back by a cell);
//!   behind three bars the jets through the 41 mm gaps leave such gaps for longer: there up to
//!   four spacings (measured: 87 mm, 0.30-0.45 s, front 298 -> 211 mm);
//! - |volume_error| stays below 2 % during a run and 1 % at its end (measured: peaks 0.6-1.5 %
//!   during the surge, 0.1-0.6 % at the end; the 12.5 mm 2D regression test sees 0.67 %).

use scc::lbox::config::{LboxConfig, LboxObservation};
use scc::lbox::geometry::{BarLayout, LboxGeometry};
use scc::lbox::mixes::{YieldSource, c_mix};
use scc::lbox::simulation::Lbox;
use scc::lbox::validation::{aggregate_report, mix_config};

const SPACING: f64 = 0.025;

/// Runs `config` to its end and returns every observation (the initial one first). A fast
/// surge runs up the 150 mm end wall and can splash over it or over the side walls, as it
/// would in the lab; that concrete is lost from the box and counted (`Lbox::spilled`), and
/// the run goes on. A particle leaving below the wall tops would still be an error.
fn run(config: LboxConfig) -> (Lbox, Vec<LboxObservation>) {
    let mut lbox = Lbox::new(config).expect("a valid configuration");
    let mut series = vec![lbox.observe().clone()];
    if let Err(e) = lbox.run(|o| series.push(o.clone())) {
        panic!("the run must finish without an error: {e}");
    }
    (lbox, series)
}

/// The physical facts every run must satisfy; `peak_volume` bounds |volume_error| during it,
/// beyond the fraction `spilled` that splashed out of the box.
fn check_run(series: &[LboxObservation], retreat: f64, peak_volume: f64, spilled: f64) {
    let mut furthest: f64 = 0.0;
    for o in series {
        assert!(o.flow_front.is_finite() && o.kinetic_energy.is_finite(), "{o:?}");
        if furthest > 0.1 {
            assert!(o.flow_front > furthest - retreat, "front retreated: {o:?} after {furthest}");
        }
        furthest = furthest.max(o.flow_front);
        // H2/H1 may pass 1 while a surge piles up against the end wall; the depths
        // themselves stay inside the box.
        assert!(o.h2_h1.is_finite() && o.h2_h1 >= 0.0, "H2/H1 = {}", o.h2_h1);
        let in_box = 0.0..=0.6 + 1e-9;
        assert!(in_box.contains(&o.h1) && in_box.contains(&o.h2), "{o:?}");
        let e = o.volume_error;
        assert!(e.abs() < peak_volume + spilled, "volume error {e} at t = {}", o.time);
    }
    let last = series.last().unwrap();
    // Concrete that splashed out is missing from the volume, and only that.
    let e = last.volume_error + spilled;
    assert!(e.abs() < 0.01, "final volume error {} with {spilled} spilled", last.volume_error);
    if last.t400 >= 0.0 {
        assert!(last.t200 > 0.0 && last.t200 < last.t400, "{last:?}");
    }
    // Arrival times never change once set.
    for pair in series.windows(2) {
        for (a, b) in [(pair[0].t200, pair[1].t200), (pair[0].t400, pair[1].t400)] {
            assert!(a < 0.0 || a == b, "arrival time changed from {a} to {b}");
        }
    }
}

fn coarse(yield_stress: f64, plastic_viscosity: f64, gate_lift_time: f64) -> LboxConfig {
    LboxConfig {
        spacing: SPACING,
        yield_stress,
        plastic_viscosity,
        gate_lift_time,
        ..Default::default()
    }
}

/// A yield stress of 6 kPa, where rho g H = 13.6 kPa of the full column could not even yield
/// a cube of it: the flow comes to rest with the front short of 400 mm. The steel walls hold
/// the mix once the stress on them falls below the slip yield stress (the mix's own,
/// `lbox::scene`); here they hold the column itself (the weight of the hopper's
/// 0.1 x 0.2 m section per unit wall area, rho g A / P = 0.76 kPa, is below tau_y), and only
/// the foot of the column bulges through the opening. Measured at this spacing: rest
/// declared at 0.75 s, front 53 mm, H1 579 mm. With the pure Navier law of the thesis the
/// plug slid along the steel at several cm/s and was still moving at 6 s, whatever the
/// regularisation m or the solver tolerance. (At 2 kPa the foot creeps out at 1-2 mm/s for
/// longer: rest at 3.1 s, front 56 mm, H1 563 mm.)
#[test]
fn stiff_mix_comes_to_rest_short_of_400_mm() {
    let end_time = 6.0;
    let (lbox, series) = run(LboxConfig { end_time, ..coarse(6000.0, 9.0, 0.5) });
    check_run(&series, SPACING, 0.02, lbox.spilled().1);
    let last = series.last().unwrap();
    assert!(last.stopped && last.t200 == -1.0 && last.t400 == -1.0, "{last:?}");
    let rest = lbox.rest_time().expect("a declared rest");
    assert!(rest < end_time - 1.0, "rest only at {rest} s");
    // The gate opened and the concrete came out of the hopper, but the column held.
    assert!(last.flow_front > 0.0 && last.flow_front < 0.2, "{last:?}");
    assert!(last.h1 > 0.5, "{last:?}");
    // Nothing moves after the declared rest: the levels are frozen.
    let at_rest = series.iter().find(|o| o.time >= rest).unwrap();
    assert_eq!(at_rest.flow_front, last.flow_front);
}

/// eta = 2 Pa s released at once (gate_lift_time 0): a fast surge, run to 2 s. The surge
/// reaches the end wall at ~3 m/s and runs up it to ~0.45 m, three times the wall height
/// (measured at 16.7 and 25 mm), and some concrete splashes out over the walls: it is
/// removed and counted, and the run goes on to its end. Measured: 28 of 384 particles
/// (7.3 %) lost; the bound is twice that.
#[test]
fn thin_mix_with_an_instantaneous_gate_stays_stable() {
    let config = LboxConfig { end_time: 2.0, stop_when_at_rest: false, ..coarse(30.0, 2.0, 0.0) };
    let (lbox, series) = run(config);
    let (spilled, fraction) = lbox.spilled();
    println!("thin mix: {spilled} particles ({:.2} %) splashed out", 100.0 * fraction);
    check_run(&series, SPACING, 0.02, fraction);
    let last = series.last().unwrap();
    assert!((last.time - 2.0).abs() < 1e-9, "{last:?}");
    assert!(last.t400 > 0.0 && last.h2 > 0.0, "the thin mix reaches the end wall: {last:?}");
    // A splash, not a drain: most of the concrete stays in the box.
    assert!(fraction < 0.15, "{spilled} particles ({fraction}) lost");
}

/// eta = 30 Pa s under a 2 s gate: the front passes 200 mm only once the opening has grown,
/// and the run is stable to 3 s.
#[test]
fn thick_mix_under_a_slow_gate_stays_stable() {
    let (lbox, series) = run(LboxConfig { end_time: 3.0, ..coarse(30.0, 30.0, 2.0) });
    check_run(&series, SPACING, 0.02, lbox.spilled().1);
    let last = series.last().unwrap();
    assert!(last.t200 > 0.0, "{last:?}");
    // Nothing can flow faster than the opening allows: at 10 % of the lift (15 mm of opening,
    // under one particle layer at this spacing) the front is still near the gate.
    let early = series.iter().find(|o| o.time >= 0.2).unwrap();
    assert!(early.flow_front < 0.1, "{early:?}");
}

/// Three bars with the aggregates on (full width, 3D): stones may block behind the bars; the
/// run must report the counts, not fail.
#[test]
fn three_bars_with_aggregates_report_their_counts() {
    let mix = c_mix("60C").unwrap();
    let base = LboxConfig {
        geometry: LboxGeometry::with_bars(BarLayout::Three),
        aggregates: true,
        spacing: SPACING,
        end_time: 1.5,
        ..Default::default()
    };
    let config = mix_config(&mix, YieldSource::Slump, &base).unwrap();
    // At this spacing the surge can splash over the end wall (before removal was added: one
    // particle at z = 0.19 m, t = 0.56 s, which ended the run).
    let (lbox, series) = run(config);
    let (spilled, fraction) = lbox.spilled();
    println!("three bars: {spilled} particles ({:.2} %) splashed out", 100.0 * fraction);
    assert!(!lbox.is_half_width(), "aggregates need the full width");
    // The 75 mm thick gate plate (three layers at 25 mm) covers the bars' axes at x = 25 mm
    // until it has risen past them, so the hopper's front face sees both: the pressure
    // mirror pushes a transient -2.1 % volume error at t = 0.05 s (measured; 2 bars, whose
    // axes lie further from the hopper's centre, see +0.1 %). It is gone by 0.08 s.
    check_run(&series, 4.0 * SPACING, 0.025, fraction);
    let report = aggregate_report(&lbox, "60C").unwrap();
    let last = lbox.observe();
    for (k, class) in report.iter().enumerate() {
        assert!(class.count > 0, "{class:?}");
        assert!(class.passed as usize <= class.count, "{class:?}");
        assert_eq!(class.passed, last.agg_passed[k]);
        assert!(class.section_simulated >= 0.0 && class.section_simulated <= class.count as f64);
        assert!(class.mean_height_after.is_finite() && class.mean_height_after > 0.0);
    }
    // The concrete went through the bars, and stones with it.
    assert!(last.flow_front > 0.2, "{last:?}");
    assert!(last.agg_passed.iter().sum::<u32>() > 0, "{last:?}");
    // Stones stay inside the apparatus.
    for a in lbox.aggregates() {
        let [x, y, z] = a.position;
        assert!((-0.1..=0.6).contains(&x) && (0.0..=0.2).contains(&y) && z >= 0.0, "{a:?}");
    }
}
