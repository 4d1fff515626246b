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
}

/// One line on stderr, rewritten as the run goes.
struct ProgressLine {
    enabled: bool,
    start: Instant,
    last: Option<Instant>,
}

impl ProgressLine {
    fn new(forced: bool) -> Self {
        ProgressLine { enabled: forced || std::io::stderr().is_terminal(), start: Instant::now(), last: None }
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
    }
}
