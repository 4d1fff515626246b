//! SPH engine benchmark: throughput, time shares, memory, thread scaling, and the DFSPH
//! reference scene (a 1 m water cube released in a 4 x 1.5 x 3 m box at 25 mm spacing).
//!
//! `cargo bench --bench sph -- [no-table] [MODE ...]`: the throughput table unless
//! `no-table`, then each mode named, in the order of `MODES`; `-- --help` lists them and
//! checks the file. Every scene, spacing, variant and `Params` override the modes run comes
//! from `benches/sph.json`, so that a documented table is reproduced by a file, not by a
//! command line of environment variables. `SCC_BENCH_SPH=path/to/other.json` reads another
//! file as well: each top-level section it has replaces that section of `benches/sph.json`
//! whole, the sections it leaves out stay (a relative path is from the repository root,
//! where cargo runs benches).
//!
//! The file: one object, one section per mode, named as the mode, and `reference_scene`:
//! - `table`: `cases`, each `{dim, particles, steps}` (a water column of about that many
//!   particles, timed over `steps` on 1 and 2 threads).
//! - `reference_scene`: `{time, spacing, layers, centred, threads}`: simulated seconds of the
//!   modes that run the reference scene to its end (all but `reference-sweep` and `jet`), its
//!   spacing (m), the cube's edge in particles, whether the cube stands where DFSPH's scene
//!   file puts it (centred across the width, 5 cm up) instead of on the floor against the
//!   side wall y = 0, and the threads.
//! - `reference`: `runs` (`{label, params}`, each run in turn) and `baseline`, the label the
//!   others are compared with (`null`: none).
//! - `reference-sweep`: `time`, `fine` (the refined run the fronts are measured against) and
//!   `runs`, all three as `params`.
//! - `free-flight`, `dfsph-rule`, `dfsph-tolerance`, `dfsph-fluid`: a pair run side by side,
//!   `{what, params, base, run, run_first}`; `base` and `run` are `{label, params,
//!   viscosity, free_slip}` (`params` over the pair's, `viscosity` a Newtonian fluid of that
//!   viscosity in Pa s at 1000 kg/m^3 instead of water, `free_slip` the box's walls), the
//!   latter three optional; `run_first` runs `run` before `base` (the second run of a pair
//!   tends to be slower on these machines, so a comparison is run in both orders).
//! - `rule-variants`, `jet`: `params` and `variants` (`{name, params}`, `params` optional,
//!   over the mode's); `jet` also the `times` it reports at. `rule-variants` compares each
//!   variant with the first.
//! - `front`: `layers` (a / r0 of each run) and `params`; `huppert`: `spacings_mm`, `params`;
//!   `bingham`: `spacings_mm`, `runs` (`{eta, times}`: one run per eta, reported at each
//!   time), `band_r0`, `params` and `profile` (`null`, or a prefix: the surface is written to
//!   `PREFIX-<r0>mm-eta<eta>-t<t>.csv` for `tools/lubrication.py --profile`).
//!
//! A `params` is a partial `scc::sph::Params` in its serde form (`{"cfl": 0.4}`; the fields
//! left out are `Params::default()`'s, dimension by dimension), layered over the enclosing
//! one's. Every key of the file must be known, every override must deserialise: the whole
//! file is checked before anything runs, so that a misspelt key fails at once instead of
//! after an hour of the modes before it.

use scc::sph::analytic;
use scc::sph::scene::{Fluid, Scene, cases};
use scc::sph::{Params, Simulation, StepInfo, Timings};
use serde::Deserialize;
use serde_json::{Map, Value};
use std::time::Instant;

/// The modes, in the order they run.
const MODES: [&str; 11] = [
    "front",
    "reference",
    "free-flight",
    "dfsph-rule",
    "rule-variants",
    "jet",
    "dfsph-tolerance",
    "dfsph-fluid",
    "bingham",
    "huppert",
    "reference-sweep",
];

/// A partial `Params` object.
type Overrides = Map<String, Value>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
struct Config {
    table: Table,
    #[serde(rename = "reference_scene")]
    reference_scene: ReferenceScene,
    reference: Reference,
    reference_sweep: Sweep,
    free_flight: Pair,
    dfsph_rule: Pair,
    dfsph_tolerance: Pair,
    dfsph_fluid: Pair,
    rule_variants: Variants,
    jet: Jet,
    front: Front,
    huppert: Huppert,
    bingham: Bingham,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Table {
    cases: Vec<Case>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    dim: usize,
    particles: usize,
    steps: u64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ReferenceScene {
    time: f64,
    spacing: f64,
    layers: usize,
    centred: bool,
    threads: usize,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Reference {
    runs: Vec<Labelled>,
    baseline: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Labelled {
    label: String,
    params: Overrides,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Sweep {
    time: f64,
    fine: Overrides,
    runs: Vec<Overrides>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Pair {
    what: String,
    params: Overrides,
    base: PairRun,
    run: PairRun,
    run_first: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PairRun {
    label: String,
    #[serde(default)]
    params: Overrides,
    /// A Newtonian fluid of this viscosity (Pa s) at 1000 kg/m^3 instead of water.
    viscosity: Option<f64>,
    #[serde(default)]
    free_slip: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Variants {
    params: Overrides,
    variants: Vec<Variant>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Variant {
    name: String,
    #[serde(default)]
    params: Overrides,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Jet {
    params: Overrides,
    times: Vec<f64>,
    variants: Vec<Variant>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Front {
    layers: Vec<usize>,
    params: Overrides,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Huppert {
    spacings_mm: Vec<f64>,
    params: Overrides,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Bingham {
    spacings_mm: Vec<f64>,
    runs: Vec<BinghamRun>,
    band_r0: f64,
    params: Overrides,
    profile: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BinghamRun {
    eta: f64,
    times: Vec<f64>,
}

/// `Params::default()` under `layers`, the later over the earlier; `what` names them in the
/// message of a key `Params` does not have.
fn params<const D: usize>(what: &str, layers: &[&Overrides]) -> Params<D> {
    let mut merged = Map::new();
    for layer in layers {
        merged.extend(layer.iter().map(|(k, v)| (k.clone(), v.clone())));
    }
    serde_json::from_value(Value::Object(merged))
        .unwrap_or_else(|e| panic!("benches/sph.json, {what}: params: {e}"))
}

/// An override as the bench prints it beside a variant's name.
fn shown(overrides: &Overrides) -> String {
    if overrides.is_empty() { String::new() } else { Value::Object(overrides.clone()).to_string() }
}

/// `benches/sph.json`, with the sections of `SCC_BENCH_SPH`'s file over it.
fn load() -> Config {
    let read = |path: &str| -> Map<String, Value> {
        let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
    };
    let mut sections = read(concat!(env!("CARGO_MANIFEST_DIR"), "/benches/sph.json"));
    if let Ok(path) = std::env::var("SCC_BENCH_SPH") {
        sections.extend(read(&path));
    }
    let config: Config = serde_json::from_value(Value::Object(sections))
        .unwrap_or_else(|e| panic!("benches/sph.json (SCC_BENCH_SPH over it): {e}"));
    config.check();
    config
}

impl Config {
    /// Builds every `Params` the modes would, so that a bad override fails before any run.
    fn check(&self) {
        let _: Params<3> = params("reference-sweep fine", &[&self.reference_sweep.fine]);
        for run in &self.reference_sweep.runs {
            let _: Params<3> = params("reference-sweep", &[run]);
        }
        for run in &self.reference.runs {
            let _: Params<3> = params(&run.label, &[&run.params]);
        }
        if let Some(baseline) = &self.reference.baseline {
            assert!(
                self.reference.runs.iter().any(|r| &r.label == baseline),
                "benches/sph.json, reference: baseline {baseline:?} is not the label of a run"
            );
        }
        for pair in [&self.free_flight, &self.dfsph_rule, &self.dfsph_tolerance, &self.dfsph_fluid]
        {
            for side in [&pair.base, &pair.run] {
                let _: Params<3> = params(&side.label, &[&pair.params, &side.params]);
            }
        }
        for (mode, variants) in [
            (&self.rule_variants.params, &self.rule_variants.variants),
            (&self.jet.params, &self.jet.variants),
        ] {
            for v in variants {
                let _: Params<3> = params(&v.name, &[mode, &v.params]);
            }
        }
        let _: Params<2> = params("front", &[&self.front.params]);
        let _: Params<2> = params("huppert", &[&self.huppert.params]);
        let _: Params<2> = params("bingham", &[&self.bingham.params]);
        for case in &self.table.cases {
            assert!(case.dim == 2 || case.dim == 3, "benches/sph.json, table: dim 2 or 3");
        }
    }
}

fn column_2d(particles: usize) -> Scene<2> {
    // A column a x 2a: 2 (a / r0)^2 particles.
    let a = 0.5;
    let spacing = a / ((particles as f64 / 2.0).sqrt()).round();
    cases::dam_break::<2>(&[a, 2.0 * a], &[4.0 * a, 3.0 * a], spacing, Fluid::water()).unwrap()
}

fn column_3d(particles: usize) -> Scene<3> {
    // A column a x a x 2a: 2 (a / r0)^3 particles.
    let a = 0.5;
    let spacing = a / ((particles as f64 / 2.0).cbrt()).round();
    cases::dam_break::<3>(&[a, a, 2.0 * a], &[3.0 * a, a, 3.0 * a], spacing, Fluid::water())
        .unwrap()
}

struct Measured {
    particles: usize,
    steps: u64,
    wall: f64,
    shares: Timings,
    memory: usize,
}

fn measure<const D: usize>(scene: Scene<D>, steps: u64, threads: usize) -> Measured {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| {
        let mut simulation = Simulation::new(scene, Params::default()).unwrap();
        // Warm-up: the first steps from rest converge the pressure from zero.
        for _ in 0..3 {
            simulation.step().unwrap();
        }
        let mut shares = Timings::default();
        let clock = Instant::now();
        for _ in 0..steps {
            let info: StepInfo = simulation.step().unwrap();
            shares.add(&info.timings);
        }
        let wall = clock.elapsed().as_secs_f64();
        Measured {
            particles: simulation.fluid_count(),
            steps,
            wall,
            shares,
            memory: simulation.memory_bytes().unwrap(),
        }
    })
}

fn row(label: &str, one: &Measured, two: &Measured) {
    let rate = |m: &Measured| m.particles as f64 * m.steps as f64 / m.wall;
    let s = &two.shares;
    println!(
        "| {label} | {} | {:.3e} | {:.3e} | {:.2} | {:.0} / {:.0} / {:.0} / {:.0} | {:.0} |",
        two.particles,
        rate(one),
        rate(two),
        rate(two) / rate(one),
        100.0 * s.neighbours / s.total,
        100.0 * s.pressure / s.total,
        100.0 * s.viscosity / s.total,
        100.0 * s.other / s.total,
        two.memory as f64 / two.particles as f64,
    );
}

fn throughput_table(table: &Table) {
    println!(
        "| case | fluid particles | particle-steps/s, 1 thread | 2 threads | speed-up | time % neighbours / pressure / viscosity / other (2 threads) | bytes per particle |"
    );
    println!("|---|---|---|---|---|---|---|");
    for case in &table.cases {
        let (n, steps) = (case.particles, case.steps);
        let (one, two) = if case.dim == 2 {
            (measure(column_2d(n), steps, 1), measure(column_2d(n), steps, 2))
        } else {
            (measure(column_3d(n), steps, 1), measure(column_3d(n), steps, 2))
        };
        row(&format!("{}D", case.dim), &one, &two);
    }
}

/// What one run of the reference scene gave.
struct ReferenceRun {
    wall: f64,
    steps: u64,
    front: f64,
    volume_error: f64,
}

/// The reference scene's particles: the cube, 5 cm from the end wall, in the closed box
/// (`scc::sph::scene::cases::reference_dam_break`, which `scc sph dam-break` runs).
fn reference_scene_build(
    spec: &ReferenceScene,
    fluid: Fluid,
    walls: scc::sph::Body<3>,
) -> Scene<3> {
    scc::sph::scene::cases::reference_dam_break(
        spec.spacing,
        spec.layers,
        spec.centred,
        fluid,
        walls,
    )
    .unwrap()
}

fn reference_scene(
    spec: &ReferenceScene,
    simulated: f64,
    label: &str,
    params: Params<3>,
    verbose: bool,
) -> ReferenceRun {
    let walls = scc::sph::Body::fixed("box");
    reference_scene_of(spec, simulated, label, params, Fluid::water(), walls, verbose)
}

/// [`reference_scene`] with another fluid and wall.
fn reference_scene_of(
    spec: &ReferenceScene,
    simulated: f64,
    label: &str,
    params: Params<3>,
    fluid: Fluid,
    walls: scc::sph::Body<3>,
    verbose: bool,
) -> ReferenceRun {
    // DFSPH reference (SPlisHSPlasH, float, AVX2, 2 threads): 87.5 wall s per simulated s,
    // 3.2e5 fluid particle-steps/s, neighbour search 40 %.
    let scene = reference_scene_build(spec, fluid, walls);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(spec.threads).build().unwrap();
    pool.install(|| {
        let setup = Instant::now();
        let mut simulation = Simulation::new(scene, params).unwrap();
        let setup = setup.elapsed().as_secs_f64();
        let clock = Instant::now();
        let mut progress = 0.0;
        simulation
            .advance_to(simulated, |info| {
                if verbose && info.time >= progress + 0.1 {
                    progress = info.time;
                    eprintln!("  t = {:.2} s, step {}, dt {:.2e} s", info.time, info.step, info.dt);
                }
            })
            .unwrap();
        let wall = clock.elapsed().as_secs_f64();
        // The engine's own count of the steps, CG iterations and stage times of this run.
        let work = *simulation.work();
        let (steps, shares) = (work.steps, work.timings);
        let iterations = work.pressure_iterations;
        let viscous_iterations = work.viscous_iterations;
        let n = simulation.fluid_count();
        let rate = n as f64 * steps as f64 / wall;
        let front = simulation.front_position(0).unwrap();
        let volume_error = simulation.volume_error().unwrap();
        if verbose {
            println!(
                "reference scene, {label}: {n} fluid + {} wall particles, setup {setup:.1} s",
                simulation.wall_count()
            );
            println!(
                "  simulated {simulated} s in {steps} steps, wall {wall:.1} s: {rate:.3e} particle-steps/s, mean dt {:.2e} s, {:.0} pressure and {:.1} viscous CG iterations per step",
                simulated / steps as f64,
                iterations as f64 / steps as f64,
                viscous_iterations as f64 / steps as f64
            );
            println!(
                "  shares: neighbours {:.0} %, pressure {:.0} %, viscosity {:.0} %",
                100.0 * shares.neighbours / shares.total,
                100.0 * shares.pressure / shares.total,
                100.0 * shares.viscosity / shares.total
            );
            println!("  wall per simulated second: {:.1} s", wall / simulated);
            println!(
                "  front x = {front:.4} m at t = {simulated} s, volume error {volume_error:.2e}"
            );
        }
        ReferenceRun { wall, steps, front, volume_error }
    })
}

/// Time step (CFL number) and pressure tolerance against the front they give, measured from
/// a run with both refined, over the first `sweep.time` seconds.
fn reference_sweep(spec: &ReferenceScene, sweep: &Sweep) {
    let simulated = sweep.time;
    let run = |params: Params<3>| reference_scene(spec, simulated, "sweep", params, false);
    let fine_params: Params<3> = params("reference-sweep fine", &[&sweep.fine]);
    let fine = run(fine_params);
    // The front's travel, the scale of its error (the cube face started at x = 1.025 m).
    let travel = fine.front - (0.05 + spec.layers as f64 * spec.spacing);
    println!(
        "reference scene to {simulated} s; fine run (CFL {}, tolerance {:.0e}): front {:.4} m, {} steps, wall {:.1} s",
        fine_params.cfl, fine_params.pressure_tolerance, fine.front, fine.steps, fine.wall
    );
    println!(
        "| CFL | pressure tolerance | steps | wall s | ratio to the first | front m | front error / travel | volume error |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let mut first_wall = None;
    for overrides in &sweep.runs {
        let p: Params<3> = params("reference-sweep", &[overrides]);
        let r = run(p);
        let base = *first_wall.get_or_insert(r.wall);
        println!(
            "| {} | {:.0e} | {} | {:.1} | {:.2} | {:.4} | {:+.2} % | {:.1e} |",
            p.cfl,
            p.pressure_tolerance,
            r.steps,
            r.wall,
            r.wall / base,
            r.front,
            100.0 * (r.front - fine.front) / travel,
            r.volume_error
        );
    }
}

fn front_convergence(front: &Front) {
    let a: f64 = 0.1;
    let scale = analytic::surge_time_scale(9.81, a);
    let p: Params<2> = params("front", &[&front.params]);
    println!(
        "| a / r0 | particles | Z(T=2) | Z(T=3) | mean Z over T = 1-5 | increment | observed order | wall s |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    // The front averaged over T = 1-5, sampled every 0.25 as the convergence test does: a
    // single sample jumps by a particle between resolutions.
    let mut means: Vec<f64> = Vec::new();
    for &layers in &front.layers {
        let spacing = a / layers as f64;
        let scene = cases::water_column(a, spacing).unwrap();
        let mut simulation = Simulation::new(scene, p).unwrap();
        let clock = Instant::now();
        let (mut z2, mut z3, mut sum) = (0.0, 0.0, 0.0);
        let samples: Vec<f64> = (4..=20).map(|k| 0.25 * k as f64).collect();
        for &t in &samples {
            simulation.advance_to(t / scale, |_| {}).unwrap();
            let z = simulation.front_position(0).unwrap() / a;
            sum += z;
            if t == 2.0 {
                z2 = z;
            }
            if t == 3.0 {
                z3 = z;
            }
        }
        let mean = sum / samples.len() as f64;
        let increment = means.last().map(|m| mean - m);
        let order = match (means.len() >= 2, increment) {
            (true, Some(now)) => {
                Some(((means[means.len() - 1] - means[means.len() - 2]) / now).log2())
            }
            _ => None,
        };
        means.push(mean);
        let show =
            |v: Option<f64>, digits: usize| v.map_or("-".to_string(), |v| format!("{v:.digits$}"));
        println!(
            "| {layers} | {} | {z2:.3} | {z3:.3} | {mean:.4} | {} | {} | {:.1} |",
            simulation.fluid_count(),
            show(increment, 4),
            show(order, 2),
            clock.elapsed().as_secs_f64()
        );
    }
}

/// The viscous dam break of `tests/sph_dam_break.rs` (Huppert 1982; mu = 50 Pa s, a 0.1 x
/// 0.1 m box) at several spacings: the front against the similarity solution at t = 2, 4, 6,
/// 8 s.
fn huppert_convergence(huppert: &Huppert) {
    let (rho, mu) = (1000.0, 50.0);
    let p: Params<2> = params("huppert", &[&huppert.params]);
    println!(
        "| r0 (mm) | particles | x_N(2 s) | x_N(4 s) | x_N(6 s) | x_N(8 s) | x_N / similarity at 2 / 4 / 6 / 8 s | wall s |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for &mm in &huppert.spacings_mm {
        let fluid =
            Fluid { density: rho, rheology: scc::sph::Rheology::Newtonian { viscosity: mu } };
        let scene = cases::gravity_current(mm * 1e-3, fluid).unwrap();
        let mut simulation = Simulation::new(scene, p).unwrap();
        let clock = Instant::now();
        let (mut fronts, mut ratios) = (Vec::new(), Vec::new());
        for t in [2.0, 4.0, 6.0, 8.0] {
            simulation.advance_to(t, |_| {}).unwrap();
            let front = simulation.front_position(0).unwrap();
            let similarity =
                analytic::huppert_front_2d(rho, 9.81, cases::GRAVITY_CURRENT_AREA, mu, t);
            fronts.push(format!("{front:.4}"));
            ratios.push(format!("{:.3}", front / similarity));
        }
        println!(
            "| {mm} | {} | {} | {} | {:.1} |",
            simulation.fluid_count(),
            fronts.join(" | "),
            ratios.join(" / "),
            clock.elapsed().as_secs_f64()
        );
    }
}

/// Bingham slumps (tau_y 17 Pa, m = 1000 s, the 0.1 x 0.1 m box of `tests/sph_dam_break.rs`)
/// over the plastic viscosity: the front and the heights (top particle + r0/2) over the
/// lubrication profile `sqrt(2 tau_y (x_f - x)/(rho g))`, run straight to each reporting
/// time (docs/SPH.md, Known limitations).
///
/// Two measures of the height at a fraction of the front: the top particle within `band_r0`
/// r0 over the profile at the band's centre (at 0.15 / 0.3 / 0.5 x_f; it reads a falling
/// profile high), and over the profile's highest point in the band, at its upstream edge
/// (at 0.15 ... 0.975 x_f), the test's measure.
fn bingham_slumps(bingham: &Bingham) {
    let (rho, tau) = (1000.0, 17.0);
    let centred = [0.15, 0.3, 0.5];
    let fractions = [0.15, 0.3, 0.5, 0.6, 0.7, 0.8, 0.85, 0.9, 0.925, 0.95, 0.975];
    let list = |v: &[f64]| v.iter().map(|f| format!("{f}")).collect::<Vec<_>>().join(" / ");
    println!(
        "| r0 (mm) | eta (Pa s) | t (s) | front (m) | front 1 s before | over the profile at the \
         centre, {} x_f | over its highest point in the band, {} x_f | wall s |",
        list(&centred),
        list(&fractions)
    );
    println!("|---|---|---|---|---|---|---|---|");
    let lubrication = |front: f64, x: f64| analytic::lubrication_height(tau, rho, 9.81, front, x);
    let params: Params<2> = params("bingham", &[&bingham.params]);
    for &mm in &bingham.spacings_mm {
        let spacing = 1e-3 * mm;
        let band = bingham.band_r0 * spacing;
        for run in &bingham.runs {
            let eta = run.eta;
            let rheology = scc::sph::Rheology::bingham(eta, tau, 1000.0);
            let fluid = Fluid { density: rho, rheology };
            let scene = cases::gravity_current(spacing, fluid).unwrap();
            let mut simulation = Simulation::new(scene, params).unwrap();
            let clock = Instant::now();
            for &end in &run.times {
                simulation.advance_to(end - 1.0, |_| {}).unwrap();
                let earlier = simulation.front_position(0).unwrap();
                simulation.advance_to(end, |_| {}).unwrap();
                let front = simulation.front_position(0).unwrap();
                let top = |x: f64| simulation.surface_height(0, 1, x, band).unwrap_or(0.0);
                // The top particle of a band is the band's highest point: against a falling
                // profile that is the profile at the band's upstream edge, not its centre.
                let centre: Vec<String> = centred
                    .iter()
                    .map(|f| format!("{:.3}", top(f * front) / lubrication(front, f * front)))
                    .collect();
                let edge: Vec<String> = fractions
                    .iter()
                    .map(|f| {
                        let x = f * front;
                        format!("{:.2}", top(x) / lubrication(front, x - band))
                    })
                    .collect();
                if let Some(path) = &bingham.profile {
                    let file = format!("{path}-{}mm-eta{eta}-t{end}.csv", 1e3 * spacing);
                    write_surface(&simulation, spacing, &file);
                    println!("profile written to {file}");
                }
                println!(
                    "| {} | {eta} | {end} | {front:.4} | {earlier:.4} | {} | {} | {:.1} |",
                    1e3 * spacing,
                    centre.join(" / "),
                    edge.join(" / "),
                    clock.elapsed().as_secs_f64()
                );
            }
        }
    }
}

/// The largest speed of a fluid particle with no other fluid particle within the kernel
/// support (alone, in free flight or on a wall) and of one with at least one (m/s). Only the
/// particles faster than half the largest speed are tested, by brute force (a few seconds
/// at most on the reference scene).
fn spray_speeds(simulation: &Simulation<3>) -> (f64, f64) {
    let support = simulation.kernel().support();
    let x = simulation.positions();
    let n = simulation.fluid_count();
    let v = simulation.velocities();
    let max = simulation.max_speed();
    let (mut alone, mut clustered) = (0.0f64, 0.0f64);
    for i in (0..n).filter(|&i| v[i].norm() > 0.5 * max) {
        let has_neighbour = (0..n).any(|j| j != i && (x[j] - x[i]).norm() < support);
        let speed = v[i].norm();
        if has_neighbour {
            clustered = clustered.max(speed);
        } else {
            alone = alone.max(speed);
        }
    }
    (alone, clustered)
}

/// What sets the reference scene's step after t = 0.27 s, the corner jet, against the
/// settings of the free surface and the gradient: each variant run to the last of `times`,
/// with the steps, the largest fluid speed and the front at each.
fn jet_probe(spec: &ReferenceScene, jet: &Jet) {
    let times = &jet.times;
    let list = times.iter().map(|t| t.to_string()).collect::<Vec<_>>().join(" / ");
    println!(
        "| variant | steps at {list} s | largest speed (m/s) (alone / with a fluid neighbour) | front (m) | volume error at {} s |",
        times.last().copied().unwrap_or(0.0)
    );
    println!("|---|---|---|---|---|");
    let pool = rayon::ThreadPoolBuilder::new().num_threads(spec.threads).build().unwrap();
    for variant in &jet.variants {
        let params: Params<3> = params(&variant.name, &[&jet.params, &variant.params]);
        let scene = reference_scene_build(spec, Fluid::water(), scc::sph::Body::fixed("box"));
        let (mut steps, mut speeds, mut fronts) = (Vec::new(), Vec::new(), Vec::new());
        let volume_error = pool.install(|| {
            let mut simulation = Simulation::new(scene, params).unwrap();
            for &t in times {
                simulation.advance_to(t, |_| {}).unwrap();
                steps.push(simulation.steps().to_string());
                let (alone, clustered) = spray_speeds(&simulation);
                speeds.push(format!("{:.1} ({alone:.1} / {clustered:.1})", simulation.max_speed()));
                fronts.push(format!("{:.4}", simulation.front_position(0).unwrap()));
            }
            simulation.volume_error().unwrap()
        });
        println!(
            "| {} {} | {} | {} | {} | {volume_error:.2e} |",
            variant.name,
            shown(&variant.params),
            steps.join(" / "),
            speeds.join(" / "),
            fronts.join(" / ")
        );
    }
}

/// The top of the fluid (top particle + r0/2) in bins one r0 wide, as CSV.
fn write_surface(simulation: &Simulation<2>, spacing: f64, file: &str) {
    let bins = (0.5 / spacing) as usize;
    let mut top = vec![f64::NAN; bins];
    for p in simulation.positions() {
        let b = (p[0] / spacing).floor() as usize;
        if b < bins && (top[b].is_nan() || top[b] < p[1]) {
            top[b] = p[1];
        }
    }
    let rows: Vec<String> = top
        .iter()
        .enumerate()
        .filter(|(_, t)| t.is_finite())
        .map(|(b, t)| {
            format!("{},{},{}", b as f64 * spacing, (b + 1) as f64 * spacing, t + 0.5 * spacing)
        })
        .collect();
    std::fs::write(file, format!("x_low,x_high,top\n{}\n", rows.join("\n"))).unwrap();
}

/// The reference scene once per run of `reference.runs`, each then set beside the baseline.
fn reference_runs(spec: &ReferenceScene, reference: &Reference) {
    let runs: Vec<(&str, ReferenceRun)> = reference
        .runs
        .iter()
        .map(|run| {
            let params: Params<3> = params(&run.label, &[&run.params]);
            (run.label.as_str(), reference_scene(spec, spec.time, &run.label, params, true))
        })
        .collect();
    let Some(baseline) = &reference.baseline else { return };
    let (_, base) = runs.iter().find(|(label, _)| label == baseline).unwrap();
    for (label, run) in runs.iter().filter(|(label, _)| label != baseline) {
        println!(
            "{label}: {:.2}x the wall time of {baseline}, front {:+.1} mm, volume error {:.2e} vs {:.2e}",
            run.wall / base.wall,
            1e3 * (run.front - base.front),
            run.volume_error,
            base.volume_error
        );
    }
}

/// A pair of runs of the reference scene, side by side, `run` reported against `base`.
fn pair(spec: &ReferenceScene, pair: &Pair) {
    let one = |side: &PairRun| {
        let params: Params<3> = params(&side.label, &[&pair.params, &side.params]);
        let fluid = match side.viscosity {
            Some(viscosity) => {
                Fluid { density: 1000.0, rheology: scc::sph::Rheology::Newtonian { viscosity } }
            }
            None => Fluid::water(),
        };
        let mut walls = scc::sph::Body::fixed("box");
        if side.free_slip {
            walls.condition = scc::sph::WallCondition::FreeSlip;
        }
        reference_scene_of(spec, spec.time, &side.label, params, fluid, walls, true)
    };
    let (base, run) = if pair.run_first {
        let run = one(&pair.run);
        (one(&pair.base), run)
    } else {
        let base = one(&pair.base);
        (base, one(&pair.run))
    };
    report_pair(&pair.what, &run, &base, spec.time);
}

/// The reference scene once per variant, in order, each compared with the first through
/// [`report_pair`].
fn rule_variants(spec: &ReferenceScene, variants: &Variants) {
    let mut first: Option<(&str, ReferenceRun)> = None;
    for variant in &variants.variants {
        let params: Params<3> = params(&variant.name, &[&variants.params, &variant.params]);
        let label = format!("{} {}", variant.name, shown(&variant.params));
        let run = reference_scene(spec, spec.time, &label, params, true);
        match &first {
            None => first = Some((&variant.name, run)),
            Some((base_name, base)) => {
                report_pair(&format!("{} against {base_name}", variant.name), &run, base, spec.time)
            }
        }
    }
}

/// One line comparing run `run` with the `base` it was run beside: steps, wall-time ratio,
/// wall seconds per simulated second (against DFSPH's 87.5), fronts and volume errors.
fn report_pair(what: &str, run: &ReferenceRun, base: &ReferenceRun, simulated: f64) {
    println!(
        "{what}: {} against {} steps, {:.2}x the wall time ({:.1} s per simulated s against \
         DFSPH's 87.5), front {:.4} against {:.4} m ({:+.1} mm), volume error {:.2e} vs {:.2e}",
        run.steps,
        base.steps,
        run.wall / base.wall,
        run.wall / simulated,
        run.front,
        base.front,
        1e3 * (run.front - base.front),
        run.volume_error,
        base.volume_error
    );
}

fn main() {
    // cargo passes `--bench` to a bench without the libtest harness.
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    let config = load();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        println!(
            "cargo bench --bench sph -- [no-table] [MODE ...]\n\
             modes (run in this order): {}\n\
             settings: benches/sph.json, with the sections of the file SCC_BENCH_SPH names over \
             it (checked: {} table cases, reference scene to {} s)",
            MODES.join(", "),
            config.table.cases.len(),
            config.reference_scene.time
        );
        return;
    }
    if let Some(unknown) = args.iter().find(|a| *a != "no-table" && !MODES.contains(&a.as_str())) {
        panic!("unknown mode {unknown:?}: `cargo bench --bench sph -- --help` lists them");
    }
    if !args.iter().any(|a| a == "no-table") {
        throughput_table(&config.table);
    }
    let spec = &config.reference_scene;
    for mode in MODES.iter().filter(|m| args.iter().any(|a| a == *m)) {
        match *mode {
            "front" => front_convergence(&config.front),
            "reference" => reference_runs(spec, &config.reference),
            "free-flight" => pair(spec, &config.free_flight),
            "dfsph-rule" => pair(spec, &config.dfsph_rule),
            "rule-variants" => rule_variants(spec, &config.rule_variants),
            "jet" => jet_probe(spec, &config.jet),
            "dfsph-tolerance" => pair(spec, &config.dfsph_tolerance),
            "dfsph-fluid" => pair(spec, &config.dfsph_fluid),
            "bingham" => bingham_slumps(&config.bingham),
            "huppert" => huppert_convergence(&config.huppert),
            "reference-sweep" => reference_sweep(spec, &config.reference_sweep),
            _ => unreachable!(),
        }
    }
}
