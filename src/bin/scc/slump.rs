//! `scc slump ...`: the slump-flow and J-ring tests (EN 12350-8, -12) simulated, and
//! `scc rheology fit`: the yield stress and plastic viscosity identified from a slump test.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::time::{Duration, Instant};

use clap::{Args, Subcommand};

use scc::apparatus::table::{self, CsvNames};
use scc::apparatus::{Apparatus, Dimension};
use scc::slump::{SlumpApparatus, SlumpConfig, SlumpFlow, SlumpObservation};

use crate::output::{CliResult, print_json};
use crate::quantities::*;

/// The slump test's settings on the command line.
#[derive(Args, Clone)]
pub struct SlumpArgs {
    /// Bingham yield stress, e.g. 30Pa.
    #[arg(long, value_parser = stress)]
    yield_stress: Option<f64>,
    /// Bingham plastic viscosity, e.g. 40Pa.s.
    #[arg(long, value_parser = viscosity)]
    viscosity: Option<f64>,
    /// Mix density, kg/m^3.
    #[arg(long, value_parser = density)]
    density: Option<f64>,
    /// Time the cone takes to rise by its height, e.g. 2s (0: removed at once).
    #[arg(long, value_parser = time_non_negative)]
    cone_lift_time: Option<f64>,
    /// Particle spacing, e.g. 10mm.
    #[arg(long, value_parser = spacing)]
    spacing: Option<f64>,
    /// The J-ring test (EN 12350-12) instead of the slump flow.
    #[arg(long)]
    j_ring: bool,
    /// 3 (the test) or 2 (a plane slice, for quick checks).
    #[arg(long = "dim", value_parser = dimension, default_value = "3")]
    dimension: Dimension,
    /// Simulate the whole plate instead of the quarter with its two mirror planes.
    #[arg(long)]
    full: bool,
    /// Simulated time after which the run ends even if the flow has not stopped.
    #[arg(long, value_parser = time_positive)]
    end_time: Option<f64>,
    /// Run to --end-time instead of stopping once the flow is at rest.
    #[arg(long)]
    no_stop: bool,
    /// Kinematic wall friction c_f between mix and steel, N s/m (thesis §7.3: 0.55).
    #[arg(long, value_parser = friction)]
    friction: Option<f64>,
    /// Slip yield stress of the mix on steel, Pa [default: the mix's yield stress].
    #[arg(long, value_parser = stress)]
    wall_yield_stress: Option<f64>,
}

impl SlumpArgs {
    fn config(&self) -> SlumpConfig {
        let d = SlumpConfig::default();
        SlumpConfig {
            yield_stress: self.yield_stress.unwrap_or(d.yield_stress),
            plastic_viscosity: self.viscosity.unwrap_or(d.plastic_viscosity),
            density: self.density.unwrap_or(d.density),
            cone_lift_time: self.cone_lift_time.unwrap_or(d.cone_lift_time),
            spacing: self.spacing.unwrap_or(d.spacing),
            j_ring: self.j_ring,
            dimension: self.dimension,
            symmetric: !self.full,
            end_time: self.end_time.unwrap_or(d.end_time),
            stop_when_at_rest: !self.no_stop,
            wall_friction: self.friction.unwrap_or(d.wall_friction),
            wall_slip_yield_stress: self.wall_yield_stress.or(d.wall_slip_yield_stress),
            ..d
        }
    }
}

#[derive(Subcommand)]
pub enum SlumpCommand {
    /// Simulate one slump-flow (or J-ring) test and report SF, t500, the blocking step.
    Run {
        #[command(flatten)]
        args: SlumpArgs,
        /// Write the time series (every 0.01 s) as CSV.
        #[arg(long)]
        csv: Option<PathBuf>,
        /// Show a progress line even when stderr is not a terminal.
        #[arg(long)]
        progress: bool,
    },
    /// Compute the response surface the rheology fit interpolates: the slump simulated on a
    /// grid of yield stress and plastic viscosity (data/computed/slump_surface.csv).
    Surface {
        #[command(flatten)]
        args: SlumpArgs,
        /// Yield stresses of the grid, Pa, comma-separated.
        #[arg(long, value_delimiter = ',', required = true)]
        yield_stresses: Vec<f64>,
        /// Plastic viscosities of the grid, Pa s, comma-separated.
        #[arg(long, value_delimiter = ',', required = true)]
        viscosities: Vec<f64>,
        /// The surface file to write; rows finished so far are kept in FILE.partial, and a
        /// rerun with the same settings resumes from it.
        #[arg(long)]
        out: PathBuf,
        /// Runs side by side [default: the cores of the machine].
        #[arg(long)]
        jobs: Option<usize>,
        /// Run each slump to its full rest for the final spread, not only to t500 (what the
        /// fit uses; several times longer).
        #[arg(long)]
        to_rest: bool,
    },
}

#[derive(Subcommand)]
pub enum RheologyCommand {
    /// Yield stress and plastic viscosity from one slump-flow test: the (tau_y, eta) whose
    /// simulated slump gives the measured spread and t500.
    Fit {
        /// Final spread (mean of two diameters), e.g. 655mm.
        #[arg(long, value_parser = spacing)]
        spread: f64,
        /// Time from the start of the lift to a 500 mm spread, e.g. 1.40s.
        #[arg(long, value_parser = time_positive)]
        t500: f64,
        /// Mix density, kg/m^3.
        #[arg(long, value_parser = density, default_value = "2310")]
        density: f64,
        /// Also simulate the slump with the fitted values (at --verify-spacing) and report
        /// its spread and t500 beside the targets.
        #[arg(long)]
        verify: bool,
        /// Spacing of the --verify simulation.
        #[arg(long, value_parser = spacing, default_value = "10mm")]
        verify_spacing: f64,
        /// Another response surface (a file of `scc slump surface`) instead of the library's.
        #[arg(long)]
        surface: Option<PathBuf>,
    },
}

/// One line on stderr, rewritten as the run goes.
struct ProgressLine {
    enabled: bool,
    start: Instant,
    last: Option<Instant>,
}

impl ProgressLine {
    fn new(forced: bool) -> Self {
        ProgressLine {
            enabled: forced || std::io::stderr().is_terminal(),
            start: Instant::now(),
            last: None,
        }
    }

    fn show(&mut self, o: &SlumpObservation, end_time: f64) {
        if !self.enabled || self.last.is_some_and(|t| t.elapsed() < Duration::from_millis(100)) {
            return;
        }
        self.last = Some(Instant::now());
        eprint!(
            "\rt = {:6.3} / {:.1} s  spread {:5.0} mm  t500 {:>6}  wall {:6.1} s ",
            o.time,
            end_time,
            o.spread * 1e3,
            if o.t500 >= 0.0 { format!("{:.2} s", o.t500) } else { "-".into() },
            self.start.elapsed().as_secs_f64()
        );
        let _ = std::io::stderr().flush();
    }

    fn finish(&self) {
        if self.enabled && self.last.is_some() {
            eprintln!();
        }
    }
}

/// The result of one simulated test, for people and scripts.
#[derive(serde::Serialize)]
struct RunReport {
    config: SlumpConfig,
    spacing_used: f64,
    fluid_particles: usize,
    rest_time: Option<f64>,
    wall_s: f64,
    result: serde_json::Value,
}

fn run_one(args: &SlumpArgs, csv: Option<PathBuf>, progress: bool, json: bool) -> CliResult {
    let config = args.config();
    let mut run = SlumpFlow::new(config.clone())?;
    let start = Instant::now();
    let mut line = ProgressLine::new(progress);
    let mut series = Vec::new();
    let end = config.end_time;
    let outcome = run.run(|o| {
        line.show(o, end);
        series.push(o.clone());
    });
    line.finish();
    outcome?;
    let wall_s = start.elapsed().as_secs_f64();
    if let Some(path) = csv {
        let outputs = SlumpApparatus::outputs();
        let mut text = table::csv_header(outputs, CsvNames::Current);
        text.push('\n');
        for o in &series {
            text.push_str(&table::csv_row(outputs, o));
            text.push('\n');
        }
        std::fs::write(&path, text).map_err(|e| format!("--csv {}: {e}", path.display()))?;
        eprintln!("wrote {}", path.display());
    }
    let o = run.observe().clone();
    let report = RunReport {
        spacing_used: run.spacing(),
        fluid_particles: run.fluid_count(),
        rest_time: run.rest_time(),
        wall_s,
        result: serde_json::Value::Object(table::json_object(SlumpApparatus::outputs(), &o)),
        config,
    };
    if json {
        return print_json(&report);
    }
    let test = if report.config.j_ring { "J-ring" } else { "slump flow" };
    println!(
        "{test}: tau_y {:.1} Pa, eta {:.1} Pa s, density {:.0} kg/m^3, cone lift {:.2} s",
        report.config.yield_stress,
        report.config.plastic_viscosity,
        report.config.density,
        report.config.cone_lift_time
    );
    println!(
        "  {} fluid particles at {:.2} mm ({}), {:.1} s of wall time",
        report.fluid_particles,
        report.spacing_used * 1e3,
        if report.config.symmetric { "quarter domain" } else { "whole plate" },
        wall_s
    );
    let spread_name = if report.config.j_ring { "SF_J" } else { "SF" };
    println!(
        "  {spread_name} {:.0} mm (diameters {:.0} / {:.0} mm), t500 {}, at rest: {}",
        o.spread * 1e3,
        o.diameter_x * 1e3,
        o.diameter_y * 1e3,
        if o.t500 >= 0.0 { format!("{:.2} s", o.t500) } else { "not reached".into() },
        report.rest_time.map_or("no".to_string(), |t| format!("at {t:.2} s"))
    );
    if report.config.j_ring {
        println!("  blocking step PJ {:.1} mm", o.blocking_step * 1e3);
    }
    println!(
        "  volume error {:.2} %, run off the plate {:.2} %",
        o.volume_error * 100.0,
        o.spilled_fraction * 100.0
    );
    Ok(())
}

pub fn run(cmd: SlumpCommand, json: bool) -> CliResult {
    match cmd {
        SlumpCommand::Run { args, csv, progress } => run_one(&args, csv, progress, json),
        SlumpCommand::Surface { args, yield_stresses, viscosities, out, jobs, to_rest } => {
            surface(&args, &yield_stresses, &viscosities, &out, jobs, !to_rest)
        }
    }
}

const SURFACE_HEADER: &str =
    "yield_stress_pa,plastic_viscosity_pa_s,spread_m,t500_s,rest_time_s,volume_error,wall_s";

/// The settings line of a surface file: what its rows depend on besides (tau_y, eta).
fn surface_settings(c: &SlumpConfig) -> String {
    format!(
        "spacing {} m, cone lift {} s, wall friction {} N.s/m, slip yield stress {}, \
         regularisation {} s, dimension {}, {}, end time {} s, stop at rest {}",
        c.spacing,
        c.cone_lift_time,
        c.wall_friction,
        c.wall_slip_yield_stress.map_or("= tau_y".to_string(), |v| format!("{v} Pa")),
        c.regularisation,
        c.dimension,
        if c.symmetric { "quarter domain" } else { "whole plate" },
        c.end_time,
        c.stop_when_at_rest
    )
}

fn surface(
    args: &SlumpArgs,
    taus: &[f64],
    etas: &[f64],
    out: &std::path::Path,
    jobs: Option<usize>,
    until_t500: bool,
) -> CliResult {
    let base = args.config();
    if taus.iter().chain(etas).any(|v| !(v.is_finite() && *v > 0.0)) {
        return Err("grid values must be positive (the surface is interpolated in logs)".into());
    }
    let settings = format!(
        "{}, runs {}",
        surface_settings(&base),
        if until_t500 { "to t500 (the spread column is the spread then)" } else { "to rest" }
    );
    let partial = out.with_extension("csv.partial");
    // Rows already computed with these settings.
    let mut rows: Vec<(f64, f64, String)> = Vec::new();
    if let Ok(text) = std::fs::read_to_string(&partial) {
        let mut lines = text.lines();
        if lines.next() == Some(settings.as_str()) {
            for line in lines {
                let mut f = line.split(',');
                if let (Some(Ok(t)), Some(Ok(e))) =
                    (f.next().map(str::parse::<f64>), f.next().map(str::parse::<f64>))
                {
                    rows.push((t, e, line.to_string()));
                }
            }
            eprintln!("resuming: {} rows from {}", rows.len(), partial.display());
        }
    }
    if rows.is_empty() {
        std::fs::write(&partial, format!("{settings}\n"))?;
    }
    let mut configs = Vec::new();
    for &t in taus {
        for &e in etas {
            if !rows.iter().any(|r| r.0 == t && r.1 == e) {
                configs.push(SlumpConfig { yield_stress: t, plastic_viscosity: e, ..base.clone() });
            }
        }
    }
    for c in &configs {
        c.validate()?;
    }
    let total = configs.len();
    let jobs = jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    eprintln!("{total} runs on {jobs} threads ({settings})");
    let start = Instant::now();
    let mut finished = 0usize;
    let mut failure: Option<String> = None;
    let mut file = std::fs::OpenOptions::new().append(true).open(&partial)?;
    run_many(configs, jobs, until_t500, |_, c, result| match result {
        Ok((o, rest, wall)) => {
            let line = format!(
                "{},{},{:.6},{:.6},{},{:.3e},{:.1}",
                c.yield_stress,
                c.plastic_viscosity,
                o.spread,
                o.t500,
                rest.map_or(-1.0, |t| t),
                o.volume_error,
                wall
            );
            let _ = writeln!(file, "{line}");
            let _ = file.flush();
            rows.push((c.yield_stress, c.plastic_viscosity, line));
            finished += 1;
            let elapsed = start.elapsed().as_secs_f64();
            eprintln!(
                "[{finished}/{total}] tau_y {:.1} Pa, eta {:.1} Pa s: spread {:.0} mm, t500 {:.2} s \
                 ({wall:.0} s); {:.0} s left",
                c.yield_stress,
                c.plastic_viscosity,
                o.spread * 1e3,
                o.t500,
                elapsed / finished as f64 * (total - finished) as f64
            );
        }
        Err(e) => {
            failure.get_or_insert(format!(
                "tau_y {} Pa, eta {} Pa s: {}",
                c.yield_stress,
                c.plastic_viscosity,
                e.message()
            ));
        }
    })?;
    if let Some(f) = failure {
        return Err(format!(
            "a run failed ({f}); the finished rows are kept in {}",
            partial.display()
        )
        .into());
    }
    rows.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let command: Vec<String> = std::env::args().skip(1).collect();
    let mut text = format!(
        "# Slump-flow response surface of libscc: the final spread and t500 simulated on a grid \
         of (tau_y, eta).\n# Regenerate with: scc {}\n# density = {}\n# settings: {settings}\n\
         {SURFACE_HEADER}\n",
        command.join(" "),
        base.density
    );
    for r in &rows {
        text.push_str(&r.2);
        text.push('\n');
    }
    std::fs::write(out, text)?;
    std::fs::remove_file(&partial)?;
    eprintln!(
        "wrote {} ({} rows, {:.0} s)",
        out.display(),
        rows.len(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// `scc rheology ...`.
pub fn rheology(cmd: RheologyCommand, json: bool) -> CliResult {
    let RheologyCommand::Fit { spread, t500, density, verify, verify_spacing, surface } = cmd;
    let start = Instant::now();
    let surface = match surface {
        Some(path) => {
            let text = std::fs::read_to_string(&path)
                .map_err(|e| format!("--surface {}: {e}", path.display()))?;
            scc::slump::fit::ResponseSurface::parse(&text)?
        }
        None => scc::slump::fit::ResponseSurface::builtin()?,
    };
    let fit = surface.fit(spread, t500, density)?;
    let fit_wall_s = start.elapsed().as_secs_f64();
    let verified = if verify {
        let config = SlumpConfig {
            yield_stress: fit.yield_stress,
            plastic_viscosity: fit.plastic_viscosity,
            density,
            spacing: verify_spacing,
            ..SlumpConfig::default()
        };
        let start = Instant::now();
        let mut run = SlumpFlow::new(config)?;
        run.run(|_| {})?;
        let o = run.observe();
        Some(serde_json::json!({
            "spacing": run.spacing(),
            "spread": o.spread,
            "t500": o.t500,
            "rest_time": run.rest_time(),
            "wall_s": start.elapsed().as_secs_f64(),
        }))
    } else {
        None
    };
    if json {
        return print_json(&serde_json::json!({
            "target": {"spread": spread, "t500": t500, "density": density},
            "yield_stress": fit.yield_stress,
            "plastic_viscosity": fit.plastic_viscosity,
            "reproduced": {"spread": fit.spread, "t500": fit.t500},
            "wall_s": fit_wall_s,
            "surface": surface.settings,
            "verified": verified,
        }));
    }
    println!(
        "slump test: spread {:.0} mm, t500 {:.2} s, density {:.0} kg/m^3",
        spread * 1e3,
        t500,
        density
    );
    println!(
        "  yield stress {:.1} Pa, plastic viscosity {:.1} Pa s  (fitted in {:.1} ms)",
        fit.yield_stress,
        fit.plastic_viscosity,
        fit_wall_s * 1e3
    );
    println!(
        "  the surface reproduces spread {:.0} mm, t500 {:.2} s ({})",
        fit.spread * 1e3,
        fit.t500,
        surface.settings
    );
    if let Some(v) = verified {
        println!(
            "  direct simulation at {:.2} mm: spread {:.0} mm, t500 {:.2} s ({:.0} s of wall time)",
            v["spacing"].as_f64().unwrap_or(0.0) * 1e3,
            v["spread"].as_f64().unwrap_or(0.0) * 1e3,
            v["t500"].as_f64().unwrap_or(-1.0),
            v["wall_s"].as_f64().unwrap_or(0.0)
        );
    }
    Ok(())
}

/// Runs `configs` on `jobs` threads (each simulation on one core: independent scenes of a few
/// thousand particles scale better side by side than split), calling `done` with each result
/// as it finishes, in completion order.
pub fn run_many(
    configs: Vec<SlumpConfig>,
    jobs: usize,
    until_t500: bool,
    mut done: impl FnMut(usize, &SlumpConfig, scc::Result<(SlumpObservation, Option<f64>, f64)>) + Send,
) -> CliResult {
    let run_one = |_: usize, config: &SlumpConfig| -> scc::Result<_> {
        let start = Instant::now();
        let mut run = SlumpFlow::new(config.clone())?;
        if until_t500 {
            // The fit needs only t500: stop there (or at rest, or at the end).
            let end = config.end_time;
            while run.observe().t500 < 0.0 && run.rest_time().is_none() && run.time() < end - 1e-12
            {
                run.advance((run.time() + 0.1).min(end), |_| {})?;
            }
        } else {
            run.run(|_| {})?;
        }
        Ok((run.observe().clone(), run.rest_time(), start.elapsed().as_secs_f64()))
    };
    // Each result is handed on as it finishes (the surface writes its row at once, so a
    // stopped grid resumes); the ordered list that comes back is not needed.
    scc::apparatus::batch::run_concurrently(&configs, jobs, run_one, |k, result| {
        done(k, &configs[k], result.clone())
    });
    Ok(())
}
