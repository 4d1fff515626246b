//! `scc lbox ...`: the L-box simulation of thesis Chapter 7 (lbox.md), its validation against
//! the laboratory and the aggregate distribution.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use clap::{Args, Subcommand, ValueEnum};
use serde::Serialize;

use scc::apparatus::batch::run_concurrently;
use scc::apparatus::table::{self, CsvNames};
use scc::apparatus::{Apparatus, Dimension};
use scc::lbox::config::{LboxConfig, LboxObservation, StepRule};
use scc::lbox::gate::LiftProfile;
use scc::lbox::geometry::{BarLayout, LboxGeometry};
use scc::lbox::mixes::{CMix, YieldSource, c_mix, c_mixes};
use scc::lbox::plots::{ProfileMarks, profile_svg, validation_svg};
use scc::lbox::validation::{self, AggregateClassReport, MixRun};
use scc::lbox::vtk;
use scc::lbox::{Lbox, LboxApparatus};

use crate::output::{CliResult, print_json};
use crate::quantities::*;

#[derive(Clone, Copy, ValueEnum)]
pub enum Source {
    /// Both from the mix's slump test: tau_y from the spread, eta from t500 (scc rheology fit).
    Fit,
    /// tau_y from the slump-flow spread (Roussel & Coussot 2005), eta of Table 7.1.
    Slump,
    /// Both from Table 7.1 of the thesis (inverse SPH fit; Eq. 4.7).
    Table,
}

impl From<Source> for YieldSource {
    fn from(s: Source) -> Self {
        match s {
            Source::Fit => YieldSource::Fit,
            Source::Slump => YieldSource::Slump,
            Source::Table => YieldSource::Table,
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
pub enum Sources {
    Fit,
    Slump,
    Table,
    /// slump and table.
    Both,
    /// fit, slump and table.
    All,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum CsvNamesArg {
    /// The FMU's names (time, flow_front, H1, ...).
    Current,
    /// The names before the output table (time_s, flow_front_m, h1_m, ...).
    Legacy,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum Profile {
    /// Constant lift speed.
    Linear,
    /// Smoothstep: zero speed at both ends.
    Smooth,
}

/// Resolution, gate and stopping options shared by the subcommands.
#[derive(Args, Clone)]
pub struct SceneArgs {
    /// Time for the gate to rise fully, e.g. 0.5s or 500ms (0: instantaneous).
    #[arg(long, value_parser = time_non_negative)]
    gate_lift_time: Option<f64>,
    /// Shape of the lift.
    #[arg(long, value_enum, default_value = "linear")]
    gate_profile: Profile,
    /// 2 (vertical mid-plane slice, no bars) or 3.
    #[arg(long = "dim", value_parser = dimension, default_value = "3")]
    dimension: Dimension,
    /// Simulated time after which the run ends even if the flow has not stopped.
    #[arg(long, value_parser = time_positive)]
    end_time: Option<f64>,
    /// Run to --end-time instead of stopping once the flow is at rest.
    #[arg(long)]
    no_stop: bool,
    /// Kinematic wall friction c_f between mix and steel, N s/m (thesis §7.3: 0.55).
    #[arg(long, value_parser = friction)]
    friction: Option<f64>,
    /// Slip yield stress of the mix on steel, Pa: the walls hold below it [default: the
    /// mix's yield stress; 0 gives the pure Navier law of the thesis].
    #[arg(long, value_parser = stress)]
    wall_yield_stress: Option<f64>,
    /// Papanastasiou regularisation exponent m of Eq. 3.5, s.
    #[arg(long, value_parser = regularisation)]
    regularisation: Option<f64>,
    /// CFL number of the step rule, dt <= cfl r0 / v_max (0.01-1) [default: 0.25, the
    /// engine's and the validation tables'; converged at 12.5 mm, not at 16.7 mm, so a
    /// smaller one checks a run against its step: docs/BENCHMARKS.md, "The L-box's step"].
    #[arg(long, value_parser = cfl)]
    cfl: Option<f64>,
    /// Largest step, e.g. 2.5ms (at most 100ms) [default: 10ms; the steps are also cut at
    /// every 5 ms sample].
    #[arg(long, value_parser = time_positive)]
    max_dt: Option<f64>,
    /// Seed of the random aggregate placement.
    #[arg(long)]
    seed: Option<u64>,
    /// Show the progress line on stderr even when it is not a terminal.
    #[arg(long)]
    progress: bool,
    /// Most particles (fluid and walls) a run may make; a finer spacing is refused with the
    /// estimate of particles and memory before anything is allocated [default: 2000000,
    /// about 9 GB in 3D].
    #[arg(long)]
    max_particles: Option<usize>,
}

impl SceneArgs {
    fn config(&self, spacing: Option<f64>, bars: Option<BarLayout>) -> Result<LboxConfig, String> {
        let d = LboxConfig::default();
        let geometry = match (self.dimension, bars) {
            (Dimension::Two, Some(b)) if b != BarLayout::None => {
                return Err("--bars: the 2D slice (--dim 2) has no bars; use --bars 0".into());
            }
            (Dimension::Two, _) => LboxGeometry::with_bars(BarLayout::None),
            (_, Some(b)) => LboxGeometry::with_bars(b),
            (_, None) => d.geometry.clone(),
        };
        Ok(LboxConfig {
            geometry,
            gate_lift_time: self.gate_lift_time.unwrap_or(d.gate_lift_time),
            gate_profile: match self.gate_profile {
                Profile::Linear => LiftProfile::Linear,
                Profile::Smooth => LiftProfile::Smooth,
            },
            dimension: self.dimension,
            end_time: self.end_time.unwrap_or(d.end_time),
            stop_when_at_rest: !self.no_stop,
            wall_friction: self.friction.unwrap_or(d.wall_friction),
            wall_slip_yield_stress: self.wall_yield_stress,
            regularisation: self.regularisation.unwrap_or(d.regularisation),
            seed: self.seed.unwrap_or(d.seed),
            spacing: spacing.unwrap_or(d.spacing),
            max_particles: self.max_particles.unwrap_or(d.max_particles),
            step: StepRule {
                cfl: self.cfl.unwrap_or(d.step.cfl),
                max_dt: self.max_dt.unwrap_or(d.step.max_dt),
            },
            ..d
        })
    }
}

#[derive(Subcommand)]
pub enum LboxCommand {
    /// Simulate one L-box test: a named C mix (--mix 60C) or an explicit rheology.
    ///
    /// Without --mix the rheology is the library default (mix 60C's slump fit: eta 34.0 Pa s,
    /// tau_y 32.4 Pa, 2310 kg/m^3), changed by --viscosity, --yield-stress, --density. The
    /// final t200, t400, H1, H2, H2/H1 are printed beside the measured (Table 5.4) and the
    /// thesis's simulated (Table 7.4) values of a named mix.
    #[command(allow_negative_numbers = true)]
    Run(RunArgs),
    /// Run the C mixes and compare t200, t400, H2/H1 with the laboratory and the thesis.
    Validate(ValidateArgs),
    /// Run a mix with coarse aggregates and compare section counts with Tables 7.2, 7.5, 7.6.
    Aggregates(AggregateArgs),
}

#[derive(Args)]
pub struct RunArgs {
    /// A C mix of the thesis (30C, 40C, 50C, 60C, 70C, 80C).
    #[arg(long)]
    mix: Option<String>,
    /// Where a named mix's rheology comes from (fit: both from its slump test, the default,
    /// which predicts the L-box best; docs/VALIDATION.md).
    #[arg(long, value_enum, default_value = "fit")]
    yield_source: Source,
    /// Plastic viscosity eta, Pa s (overrides the mix's).
    #[arg(long, value_parser = viscosity)]
    viscosity: Option<f64>,
    /// Yield stress tau_y, e.g. 30Pa (overrides the mix's).
    #[arg(long, value_parser = stress)]
    yield_stress: Option<f64>,
    /// Density, kg/m^3 (overrides the mix's).
    #[arg(long, value_parser = density)]
    density: Option<f64>,
    /// Bars behind the gate: 0, 2 or 3 (default 2 in 3D, 0 in 2D).
    #[arg(long, value_parser = bars)]
    bars: Option<BarLayout>,
    /// Initial particle spacing, e.g. 10mm (snapped to 50 mm / n).
    #[arg(long, value_parser = spacing)]
    spacing: Option<f64>,
    /// Track the coarse aggregates >= 8 mm (3D, full width).
    #[arg(long)]
    aggregates: bool,
    /// Simulate the full width even where the layout is symmetric (by default a symmetric
    /// 3D run simulates half of it with a mirror plane: half the particles, the same flow).
    #[arg(long)]
    full_width: bool,
    #[command(flatten)]
    scene: SceneArgs,
    /// Write the time series of every measurement (one row per 5 ms sample) as CSV, one
    /// column per output, named as the FMU names it.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Column names of --csv: the FMU's (current) or those before 0.2 (legacy: time_s,
    /// flow_front_m, ...; deprecated, removed in the next release).
    #[arg(long, value_enum, default_value = "current")]
    csv_names: CsvNamesArg,
    /// Write the final free-surface profile as SVG.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Write VTK particle files (and a .pvd collection for ParaView) into this directory.
    #[arg(long)]
    vtk: Option<PathBuf>,
    /// Simulated time between two VTK files.
    #[arg(long, value_parser = time_positive, default_value = "50ms")]
    vtk_interval: f64,
}

#[derive(Args)]
pub struct ValidateArgs {
    /// Which rheology to validate with.
    #[arg(long, value_enum, default_value = "fit")]
    yield_source: Sources,
    /// Initial particle spacing.
    #[arg(long, value_parser = spacing, default_value = "12.5mm")]
    spacing: f64,
    /// Mixes to run, comma separated (default all six).
    #[arg(long, value_delimiter = ',')]
    mixes: Vec<String>,
    /// Runs side by side, one thread each (default: one per core). 1 runs them one after
    /// the other on every core, with a progress line.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    jobs: Option<u64>,
    #[command(flatten)]
    scene: SceneArgs,
    /// Write the table as markdown (for docs/VALIDATION.md).
    #[arg(long)]
    markdown: Option<PathBuf>,
    /// Write the table as CSV.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Write the simulated-against-measured chart as SVG.
    #[arg(long)]
    svg: Option<PathBuf>,
}

#[derive(Args)]
pub struct AggregateArgs {
    /// The mix (Tables 7.2 and 7.5 have 40C and 60C).
    #[arg(long, default_value = "40C")]
    mix: String,
    /// Where the rheology comes from (fit: both from the mix's slump test).
    #[arg(long, value_enum, default_value = "fit")]
    yield_source: Source,
    /// Bars behind the gate: 0, 2 or 3.
    #[arg(long, value_parser = bars, default_value = "2")]
    bars: BarLayout,
    /// Initial particle spacing.
    #[arg(long, value_parser = spacing, default_value = "12.5mm")]
    spacing: f64,
    #[command(flatten)]
    scene: SceneArgs,
}

/// Names the CLI flag behind a configuration field in a library message.
fn name_flag(message: String) -> String {
    const FLAGS: &[(&str, &str)] = &[
        ("particle_spacing", "--spacing"),
        ("gate_lift_time", "--gate-lift-time"),
        ("wall_slip_yield_stress", "--wall-yield-stress"),
        ("yield_stress", "--yield-stress"),
        ("plastic_viscosity", "--viscosity"),
        ("regularisation", "--regularisation"),
        ("wall_friction", "--friction"),
        ("end_time", "--end-time"),
        ("aggregates", "--aggregates"),
        ("dimension", "--dim"),
        ("density", "--density"),
        ("max_particles", "--max-particles"),
    ];
    match FLAGS.iter().find(|(field, _)| message.contains(field)) {
        Some((_, flag)) => format!("{flag}: {message}"),
        None => message,
    }
}

fn new_lbox(config: LboxConfig) -> Result<Lbox, String> {
    Lbox::new(config).map_err(|e| name_flag(e.to_string()))
}

fn find_mix(name: &str) -> Result<CMix, String> {
    c_mix(name).map_err(|e| format!("--mix {name}: {}", e.message()))
}

/// A `\r` status line on stderr, redrawn at most ten times a second.
struct ProgressLine {
    enabled: bool,
    start: Instant,
    last: Option<Instant>,
    label: String,
}

impl ProgressLine {
    fn new(forced: bool, label: String) -> Self {
        let enabled = forced || std::io::stderr().is_terminal();
        ProgressLine { enabled, start: Instant::now(), last: None, label }
    }

    fn show(&mut self, o: &LboxObservation, end_time: f64) {
        if !self.enabled || self.last.is_some_and(|t| t.elapsed() < Duration::from_millis(100)) {
            return;
        }
        self.last = Some(Instant::now());
        let width = 24;
        let filled = ((o.flow_front / 0.6).clamp(0.0, 1.0) * width as f64).round() as usize;
        eprint!(
            "\r{} t = {:6.3} / {:.1} s  front [{}{}] {:5.1} mm  H2/H1 {:.3}  wall {:6.1} s ",
            self.label,
            o.time,
            end_time,
            "#".repeat(filled),
            " ".repeat(width - filled),
            o.flow_front * 1e3,
            o.h2_h1,
            self.start.elapsed().as_secs_f64()
        );
        let _ = std::io::stderr().flush();
    }

    fn finish(&mut self) {
        if self.enabled && self.last.is_some() {
            eprintln!();
        }
    }
}

fn write_file(path: &Path, text: &str, flag: &str) -> CliResult {
    std::fs::write(path, text).map_err(|e| format!("{flag} {}: {e}", path.display()))?;
    eprintln!("wrote {}", path.display());
    Ok(())
}

/// The time series as CSV: the columns of the L-box's output table, in its order.
fn observations_csv(series: &[LboxObservation], names: CsvNamesArg) -> String {
    let outputs = LboxApparatus::outputs();
    let names = match names {
        CsvNamesArg::Current => CsvNames::Current,
        CsvNamesArg::Legacy => CsvNames::Legacy,
    };
    let mut text = table::csv_header(outputs, names) + "\n";
    for o in series {
        text.push_str(&table::csv_row(outputs, o));
        text.push('\n');
    }
    text
}

/// The observation as JSON, keyed by the output table's names. The keys it had before the
/// table (`h1`, `stopped`, `agg_passed: [..]`, ...) stay beside them for one release
/// (deprecated, docs/CHANGELOG.md).
fn observation_json(o: &LboxObservation) -> serde_json::Value {
    let mut map = match serde_json::to_value(o) {
        Ok(serde_json::Value::Object(legacy)) => legacy,
        _ => serde_json::Map::new(),
    };
    map.extend(table::json_object(LboxApparatus::outputs(), o));
    serde_json::Value::Object(map)
}

#[derive(Serialize)]
struct RunReport {
    mix: Option<String>,
    yield_source: Option<YieldSource>,
    yield_stress: f64,
    plastic_viscosity: f64,
    density: f64,
    gate_lift_time: f64,
    bars: usize,
    dimension: u32,
    spacing: f64,
    particles: usize,
    half_width: bool,
    /// The step rule (CFL number, largest step in s).
    step: StepRule,
    wall_time: f64,
    /// The engine's steps, CG iterations and stage times.
    engine: scc::sph::Work,
    /// When rest was declared (s); `None` while the flow moves.
    rest_time: Option<f64>,
    /// Particles that splashed out over the walls, and their fraction of the concrete.
    spilled_particles: usize,
    spilled_fraction: f64,
    #[serde(skip)]
    observation: LboxObservation,
    result: serde_json::Value,
    measured: Option<Measured>,
    thesis_sph: Option<ThesisSph>,
    aggregates: Option<Vec<AggregateClassReport>>,
    settlement: Option<Vec<f64>>,
}

#[derive(Serialize)]
struct Measured {
    t200: f64,
    t400: f64,
    h2_h1: f64,
}

#[derive(Serialize)]
struct ThesisSph {
    t200: f64,
    t400: f64,
}

fn seconds(t: f64) -> String {
    if t >= 0.0 { format!("{t:.3} s") } else { "not reached".into() }
}

/// The final free-surface profile with H1, H2 and its window marked (and the measured H2/H1
/// of a named mix), as SVG.
fn write_profile_svg(lbox: &Lbox, mix: Option<&CMix>, path: &Path) -> CliResult {
    let o = lbox.observe();
    let g = &lbox.config().geometry;
    let marks = ProfileMarks {
        h1: o.h1,
        h2: o.h2,
        h2_window: lbox.h2_window(),
        channel_length: g.channel_length,
        hopper_length: g.hopper_length,
        h2_h1_measured: mix.map(|m| m.h2_h1_measured),
    };
    let title = format!(
        "{}: free surface at t = {:.2} s (tau_y {:.0} Pa, eta {:.1} Pa s)",
        mix.map_or("L-box", |m| m.name.as_str()),
        o.time,
        lbox.config().yield_stress,
        lbox.config().plastic_viscosity
    );
    // Windows of two spacings: one particle cell per window would show the lattice, not the surface.
    let profile = lbox.surface_profile((2.0 * lbox.spacing()).max(0.02));
    write_file(path, &profile_svg(&title, &profile, &marks)?, "--svg")?;
    Ok(())
}

fn run_one(args: RunArgs, json: bool) -> CliResult {
    let mix = args.mix.as_deref().map(find_mix).transpose()?;
    let mut config = args.scene.config(args.spacing, args.bars)?;
    config.aggregates = args.aggregates;
    if let Some(m) = &mix {
        config = validation::mix_config(m, args.yield_source.into(), &config)
            .map_err(|e| format!("--mix {}: {}", m.name, e.message()))?;
    }
    if let Some(v) = args.viscosity {
        config.plastic_viscosity = v;
    }
    if let Some(t) = args.yield_stress {
        config.yield_stress = t;
    }
    if let Some(r) = args.density {
        config.density = r;
    }
    let end_time = config.end_time;
    let stop = config.stop_when_at_rest;
    let mut lbox = Lbox::with_domain(config, args.full_width.then_some(false))
        .map_err(|e| name_flag(e.to_string()))?;
    if let Some(dir) = &args.vtk {
        std::fs::create_dir_all(dir).map_err(|e| format!("--vtk {}: {e}", dir.display()))?;
    }
    let label = mix.as_ref().map_or("L-box".to_string(), |m| m.name.clone());
    let mut progress = ProgressLine::new(args.scene.progress, label);
    let mut series = vec![lbox.observe().clone()];
    let mut snapshots: Vec<(f64, String)> = Vec::new();
    let mirror = lbox.is_half_width().then_some(lbox.config().geometry.width);
    let write_vtk = |lbox: &Lbox, snapshots: &mut Vec<(f64, String)>| -> CliResult {
        if let Some(dir) = &args.vtk {
            let name = format!("lbox_{:04}.vtk", snapshots.len());
            let t = lbox.observe().time;
            let path = dir.join(&name);
            std::fs::write(&path, vtk::polydata(&lbox.particles(), t, mirror))
                .map_err(|e| format!("--vtk {}: {e}", path.display()))?;
            snapshots.push((t, name));
        }
        Ok(())
    };
    let start = Instant::now();
    write_vtk(&lbox, &mut snapshots)?;
    let chunk = if args.vtk.is_some() { args.vtk_interval } else { end_time };
    let mut k = 0u64;
    loop {
        k += 1;
        let next = (k as f64 * chunk).min(end_time);
        lbox.advance(next, |o| {
            series.push(o.clone());
            progress.show(o, end_time);
        })?;
        write_vtk(&lbox, &mut snapshots)?;
        if next >= end_time || (stop && lbox.observe().stopped) {
            break;
        }
    }
    // A run declared at rest ends at end_time, as `Lbox::run` does.
    lbox.advance(end_time, |_| {})?;
    let wall_time = start.elapsed().as_secs_f64();
    progress.finish();
    if let Some(dir) = &args.vtk {
        write_file(&dir.join("lbox.pvd"), &vtk::collection(&snapshots), "--vtk")?;
    }
    if let Some(path) = &args.csv {
        write_file(path, &observations_csv(&series, args.csv_names), "--csv")?;
    }
    let o = lbox.observe().clone();
    if let Some(path) = &args.svg {
        write_profile_svg(&lbox, mix.as_ref(), path)?;
    }
    let aggregates = if args.aggregates {
        mix.as_ref().and_then(|m| validation::aggregate_report(&lbox, &m.name).ok())
    } else {
        None
    };
    let c = lbox.config();
    let report = RunReport {
        mix: mix.as_ref().map(|m| m.name.clone()),
        yield_source: mix.as_ref().map(|_| args.yield_source.into()),
        yield_stress: c.yield_stress,
        plastic_viscosity: c.plastic_viscosity,
        density: c.density,
        gate_lift_time: c.gate_lift_time,
        bars: c.geometry.bars.count(),
        dimension: c.dimension.count(),
        spacing: lbox.spacing(),
        particles: lbox.fluid_count(),
        half_width: lbox.is_half_width(),
        step: lbox.config().step,
        wall_time,
        engine: lbox.engine().work(),
        rest_time: lbox.rest_time(),
        spilled_particles: lbox.spilled().0,
        spilled_fraction: lbox.spilled().1,
        measured: mix.as_ref().map(|m| Measured {
            t200: m.t200_measured,
            t400: m.t400_measured,
            h2_h1: m.h2_h1_measured,
        }),
        thesis_sph: mix
            .as_ref()
            .map(|m| ThesisSph { t200: m.t200_thesis_sph, t400: m.t400_thesis_sph }),
        settlement: lbox.aggregate_settlement(),
        aggregates,
        result: observation_json(&o),
        observation: o,
    };
    if json {
        return print_json(&report);
    }
    print_run(&report);
    Ok(())
}

fn print_run(r: &RunReport) {
    let o = &r.observation;
    println!(
        "L-box {}: tau_y {:.1} Pa{}, eta {:.2} Pa s, rho {:.0} kg/m^3, gate {:.2} s, {} bars, {}D",
        r.mix.as_deref().unwrap_or("(explicit rheology)"),
        r.yield_stress,
        r.yield_source.map_or(String::new(), |s| format!(" ({})", s.name())),
        r.plastic_viscosity,
        r.density,
        r.gate_lift_time,
        r.bars,
        r.dimension
    );
    println!(
        "  {} particles at {:.2} mm{}, CFL {}, steps of at most {} ms, wall time {:.1} s",
        r.particles,
        r.spacing * 1e3,
        if r.half_width { ", half width (symmetry plane)" } else { "" },
        r.step.cfl,
        r.step.max_dt * 1e3,
        r.wall_time
    );
    println!("{:<14} {:>13} {:>13} {:>13}", "", "simulated", "measured", "thesis SPH");
    let m = r.measured.as_ref();
    let t = r.thesis_sph.as_ref();
    let row = |label: &str, simulated: String, measured: Option<String>, thesis: Option<String>| {
        let or_dash = |v: Option<String>| v.unwrap_or_else(|| "-".into());
        println!("{label:<14} {simulated:>13} {:>13} {:>13}", or_dash(measured), or_dash(thesis));
    };
    row("t200", seconds(o.t200), m.map(|m| seconds(m.t200)), t.map(|t| seconds(t.t200)));
    row("t400", seconds(o.t400), m.map(|m| seconds(m.t400)), t.map(|t| seconds(t.t400)));
    row("H2/H1", format!("{:.3}", o.h2_h1), m.map(|m| format!("{:.3}", m.h2_h1)), None);
    println!("{:<14} {:>10.1} mm", "H1", o.h1 * 1e3);
    println!("{:<14} {:>10.1} mm", "H2", o.h2 * 1e3);
    println!("{:<14} {:>10.1} mm", "flow front", o.flow_front * 1e3);
    println!(
        "{:<14} {:>13}",
        "flow",
        match (o.stopped, r.rest_time) {
            (true, Some(t)) => format!("at rest at {t:.2} s"),
            (true, None) => "at rest".to_string(),
            (false, _) => format!("moving at {:.2} s", o.time),
        }
    );
    println!("{:<14} {:>+12.3} %", "volume error", 100.0 * o.volume_error);
    if r.spilled_particles > 0 {
        println!(
            "{:<14} {:>12.3} % ({} particles splashed out over the walls)",
            "spilled",
            100.0 * r.spilled_fraction,
            r.spilled_particles
        );
    }
    if r.settlement.is_some() {
        println!("aggregates passed the bars (>=20, 16-20, 12-16, 8-12 mm): {:?}", o.agg_passed);
        println!(
            "mean section count A-A/B-B: [{}]",
            o.agg_section.iter().map(|v| format!("{v:.1}")).collect::<Vec<_>>().join(", ")
        );
    }
    if let Some(rows) = &r.aggregates {
        print_aggregate_rows(rows);
    }
}

fn print_aggregate_rows(rows: &[AggregateClassReport]) {
    println!(
        "{:<8} {:>5} {:>6} | {:>6} {:>6} {:>6} | {:>5} {:>5} {:>5} | {:>6} | {:>7} {:>7}",
        "class",
        "d mm",
        "stones",
        "sim",
        "T7.2",
        "T7.5",
        "r sim",
        "r 7.2",
        "r 7.5",
        "passed",
        "z0 mm",
        "z1 mm"
    );
    for a in rows {
        println!(
            "{:<8} {:>5.0} {:>6} | {:>6.1} {:>6.1} {:>6.1} | {:>5.2} {:>5.2} {:>5.2} | {:>6} | {:>7.1} {:>7.1}",
            a.class,
            a.diameter * 1e3,
            a.count,
            a.section_simulated,
            a.section_measured,
            a.section_thesis,
            a.ratio_simulated,
            a.ratio_measured,
            a.ratio_thesis,
            a.passed,
            a.mean_height_before * 1e3,
            a.mean_height_after * 1e3
        );
    }
    println!(
        "  section counts: mean of A-A and B-B (sim), Table 7.2 (measured), Table 7.5 (thesis \
         SPH); r: ratio to the largest class (Table 7.6); z0/z1: mean centre height at \
         placement / at the end"
    );
}

#[derive(Serialize)]
struct ValidationReport {
    runs: Vec<MixRun>,
    summaries: Vec<validation::ValidationSummary>,
    /// Runs that ended with an error, as "mix (source): message".
    failed: Vec<String>,
}

fn validate(args: ValidateArgs, json: bool) -> CliResult {
    let mixes: Vec<CMix> = if args.mixes.is_empty() {
        c_mixes()
    } else {
        args.mixes
            .iter()
            .map(|n| find_mix(n).map_err(|e| e.replacen("--mix", "--mixes", 1)))
            .collect::<Result<_, _>>()?
    };
    let sources: Vec<YieldSource> = match args.yield_source {
        Sources::Fit => vec![YieldSource::Fit],
        Sources::Slump => vec![YieldSource::Slump],
        Sources::Table => vec![YieldSource::Table],
        Sources::Both => vec![YieldSource::Slump, YieldSource::Table],
        Sources::All => vec![YieldSource::Fit, YieldSource::Slump, YieldSource::Table],
    };
    let base = args.scene.config(Some(args.spacing), None)?;
    new_lbox(base.clone())?; // refuses a bad resolution before the first long run
    let cases: Vec<(YieldSource, &CMix)> =
        sources.iter().flat_map(|s| mixes.iter().map(move |m| (*s, m))).collect();
    let jobs = args.jobs.map(|j| j as usize).unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, |n| n.get()).min(cases.len())
    });
    let label = |mix: &CMix, source: YieldSource| format!("{} ({})", mix.name, source.name());
    let report = |run: &MixRun| {
        if !json {
            eprintln!(
                "{} ({}): t200 {}, t400 {}, H2/H1 {:.3}, {:.0} s",
                run.mix,
                run.source.name(),
                seconds(run.simulated.t200),
                seconds(run.simulated.t400),
                run.simulated.h2_h1,
                run.wall_time
            );
        }
    };
    // A run that fails (a splash over a wall, an unstable state) is reported and the others
    // still run: one bad mix must not throw away an hour of table.
    let outcomes: Vec<Result<MixRun, String>> = if jobs <= 1 {
        cases
            .iter()
            .map(|(source, mix)| {
                let mut progress = ProgressLine::new(args.scene.progress, label(mix, *source));
                let run =
                    validation::run_mix(mix, *source, &base, |o| progress.show(o, base.end_time));
                progress.finish();
                let run = run.map_err(|e| format!("{}: {e}", label(mix, *source)));
                if let Ok(run) = &run {
                    report(run);
                }
                run
            })
            .collect()
    } else {
        // Side by side, one thread each: a validation scene fills one core, not two.
        if args.scene.progress {
            eprintln!("{} runs, {jobs} at a time; each is reported when it ends", cases.len());
        }
        run_concurrently(
            &cases,
            jobs,
            |_, (source, mix)| {
                validation::run_mix(mix, *source, &base, |_| {})
                    .map_err(|e| format!("{}: {e}", label(mix, *source)))
            },
            |_, run| {
                if let Ok(run) = run {
                    report(run);
                }
            },
        )
    };
    let mut runs = Vec::new();
    let mut failed = Vec::new();
    for outcome in outcomes {
        match outcome {
            Ok(run) => runs.push(run),
            Err(message) => {
                eprintln!("error: {message}");
                failed.push(message);
            }
        }
    }
    let mut table = validation::markdown_table(&runs);
    for f in &failed {
        table.push_str(&format!("\nFailed: {f}\n"));
    }
    if let Some(path) = &args.markdown {
        write_file(path, &table, "--markdown")?;
    }
    if let Some(path) = &args.csv {
        write_file(path, &validation::csv_table(&runs), "--csv")?;
    }
    if let Some(path) = &args.svg {
        write_file(path, &validation_svg(&runs)?, "--svg")?;
    }
    let summaries = sources.iter().filter_map(|s| validation::summarise(&runs, *s)).collect();
    let outcome: CliResult = if failed.is_empty() {
        Ok(())
    } else {
        Err(format!("{} of {} runs failed (see above); the table has the others", failed.len(), {
            failed.len() + runs.len()
        })
        .into())
    };
    if json {
        print_json(&ValidationReport { runs, summaries, failed })?;
        return outcome;
    }
    println!(
        "L-box validation: gate lift {:.2} s ({:?}), {}D, spacing {:.2} mm; measured = Table 5.4, \
         thesis = Table 7.4 (its SPH)",
        base.gate_lift_time,
        base.gate_profile,
        base.dimension,
        runs.first().map_or(args.spacing, |r| r.spacing) * 1e3
    );
    print!("{table}");
    outcome
}

#[derive(Serialize)]
struct AggregateReport {
    mix: String,
    yield_stress: f64,
    particles: usize,
    spacing: f64,
    wall_time: f64,
    result: serde_json::Value,
    classes: Vec<AggregateClassReport>,
}

fn aggregates(args: AggregateArgs, json: bool) -> CliResult {
    let mix = find_mix(&args.mix)?;
    validation::table_section_counts(&mix.name)
        .map_err(|e| format!("--mix {}: {}", mix.name, e.message()))?;
    let mut config = args.scene.config(Some(args.spacing), Some(args.bars))?;
    if config.dimension != Dimension::Three {
        return Err("--dim: the aggregate sections need the 3D model (--dim 3)".into());
    }
    config.aggregates = true;
    let config = validation::mix_config(&mix, args.yield_source.into(), &config)?;
    let end_time = config.end_time;
    let mut lbox = new_lbox(config)?;
    let mut progress = ProgressLine::new(args.scene.progress, format!("{} aggregates", mix.name));
    let start = Instant::now();
    lbox.run(|o| progress.show(o, end_time))?;
    let wall_time = start.elapsed().as_secs_f64();
    progress.finish();
    let report = AggregateReport {
        mix: mix.name.clone(),
        yield_stress: lbox.config().yield_stress,
        particles: lbox.fluid_count(),
        spacing: lbox.spacing(),
        wall_time,
        result: observation_json(lbox.observe()),
        classes: validation::aggregate_report(&lbox, &mix.name)?,
    };
    if json {
        return print_json(&report);
    }
    let o = lbox.observe();
    println!(
        "L-box {} with aggregates: tau_y {:.1} Pa, {} particles at {:.2} mm (full width), {} \
         stones, wall time {:.1} s",
        report.mix,
        report.yield_stress,
        report.particles,
        report.spacing * 1e3,
        lbox.aggregates().len(),
        report.wall_time
    );
    println!(
        "  t200 {}, t400 {}, H2/H1 {:.3}, {} at {:.2} s",
        seconds(o.t200),
        seconds(o.t400),
        o.h2_h1,
        if o.stopped { "at rest" } else { "still moving" },
        o.time
    );
    print_aggregate_rows(&report.classes);
    Ok(())
}

pub fn run(cmd: LboxCommand, json: bool) -> CliResult {
    match cmd {
        LboxCommand::Run(args) => run_one(args, json),
        LboxCommand::Validate(args) => validate(args, json),
        LboxCommand::Aggregates(args) => aggregates(args, json),
    }
}
