//! "Model only what the scene needs" (issue 5), measured side by side in one run: the 60C mix
//! (eta 9.00 Pa s, tau_y from its slump spread) in 3D at 16.7 mm, each saving against the run
//! it replaces:
//! - the half-width domain with its mirror plane against the full width (both to the end time);
//! - aggregates off against on (both full width to the end time: the stones are advected by
//!   the mortar and do not act back on it, so the flow outputs must agree exactly; the saving
//!   is the bookkeeping);
//! - stopping once the flow is at rest against running to the fixed end time (half width).
//!
//! `cargo bench --bench lbox` (end time 10 s); `SCC_BENCH_QUICK=1 cargo bench --bench lbox`
//! runs the same table at 25 mm to 3 s, to check that it works. `SCC_BENCH_REPEAT=n` runs each
//! case n times and keeps the shortest wall time.

use std::time::Instant;

use scc::lbox::config::{LboxConfig, LboxObservation};
use scc::lbox::mixes::{YieldSource, c_mix};
use scc::lbox::simulation::Lbox;
use scc::lbox::validation::mix_config;

struct Measured {
    label: &'static str,
    wall: f64,
    particles: usize,
    result: LboxObservation,
    /// Simulated time at which the flow was first declared at rest.
    stopped_at: Option<f64>,
}

/// Runs `config` `repeat` times and keeps the shortest wall time (the machine is shared; the
/// outputs of the repeats are identical, the runs being deterministic).
fn measure(label: &'static str, config: LboxConfig, half_width: Option<bool>) -> Measured {
    let repeat: usize =
        std::env::var("SCC_BENCH_REPEAT").ok().and_then(|v| v.parse().ok()).unwrap_or(1).max(1);
    (0..repeat)
        .map(|_| measure_once(label, config.clone(), half_width))
        .min_by(|a, b| a.wall.total_cmp(&b.wall))
        .unwrap()
}

fn measure_once(label: &'static str, config: LboxConfig, half_width: Option<bool>) -> Measured {
    let clock = Instant::now();
    let mut lbox = Lbox::with_domain(config, half_width).expect("a valid L-box");
    let mut stopped_at = None;
    lbox.run(|o| {
        if o.stopped && stopped_at.is_none() {
            stopped_at = Some(o.time);
        }
    })
    .expect("the run finishes");
    let m = Measured {
        label,
        wall: clock.elapsed().as_secs_f64(),
        particles: lbox.fluid_count(),
        result: lbox.observe().clone(),
        stopped_at,
    };
    eprintln!(
        "{label}: {} particles, {:.1} s wall, t200 {:.3} s, t400 {:.3} s, H2/H1 {:.3}, at rest \
         from {:?} s",
        m.particles, m.wall, m.result.t200, m.result.t400, m.result.h2_h1, m.stopped_at
    );
    m
}

fn row(saving: &str, fast: &Measured, reference: &Measured) -> String {
    let (a, b) = (&fast.result, &reference.result);
    let ms = |x: f64, y: f64| {
        if x < 0.0 || y < 0.0 { "n/a".to_string() } else { format!("{:+.1}", 1e3 * (x - y)) }
    };
    format!(
        "| {saving} | {} ({}) | {:.1} | {} ({}) | {:.1} | {:.2} | {} | {} | {:+.4} |",
        fast.label,
        fast.particles,
        fast.wall,
        reference.label,
        reference.particles,
        reference.wall,
        reference.wall / fast.wall,
        ms(a.t200, b.t200),
        ms(a.t400, b.t400),
        a.h2_h1 - b.h2_h1
    )
}

fn main() {
    let quick = std::env::var("SCC_BENCH_QUICK").is_ok_and(|v| !v.is_empty() && v != "0");
    let (spacing, end_time) = if quick { (0.025, 3.0) } else { (0.05 / 3.0, 10.0) };
    let mix = c_mix("60C").unwrap();
    let base = LboxConfig { spacing, end_time, ..Default::default() };
    let config = mix_config(&mix, YieldSource::Slump, &base).unwrap();
    println!(
        "L-box 60C, tau_y {:.1} Pa (slump), eta {:.2} Pa s, 3D, {:.2} mm, gate {:.2} s, end time \
         {end_time} s, {} rayon threads",
        config.yield_stress,
        config.plastic_viscosity,
        spacing * 1e3,
        config.gate_lift_time,
        rayon::current_num_threads()
    );
    // Each pair differs in the one saving only: the symmetry pair and the aggregates pair both
    // run to the end time, so that a rest declared in one run and not in the other does not
    // pass for a saving of the domain.
    let to_end = LboxConfig { stop_when_at_rest: false, ..config.clone() };
    let half_to_end = measure("half width, to the end time", to_end.clone(), Some(true));
    let full_to_end = measure("full width, to the end time", to_end.clone(), Some(false));
    let stones = measure(
        "full width + aggregates, to the end time",
        LboxConfig { aggregates: true, ..to_end.clone() },
        Some(false),
    );
    let half = measure("half width, stop at rest", config.clone(), Some(true));
    println!();
    println!(
        "| saving | fast run (particles) | wall s | reference run (particles) | wall s | time \
         ratio | dt200 ms | dt400 ms | dH2/H1 |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    println!("{}", row("symmetry plane", &half_to_end, &full_to_end));
    println!("{}", row("aggregates off", &full_to_end, &stones));
    println!("{}", row("stop at rest", &half, &half_to_end));
    println!();
    match half.stopped_at {
        Some(t) => println!(
            "stop at rest: the flow was declared at rest at {t:.2} s of the {end_time} s end time."
        ),
        None => println!(
            "stop at rest: the flow was not declared at rest before the {end_time} s end time, so \
             both runs simulated the same span."
        ),
    }
}
