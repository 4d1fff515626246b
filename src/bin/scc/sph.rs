//! `scc sph`: the engine on its own verification and benchmark scenes. `scc sph dam-break`
//! runs SPlisHSPlasH's dam break (the scene of its peer build) so that our side of the
//! side-by-side benchmark (`tools/dfsph_side_by_side.py`, docs/BENCHMARKS.md) is one command.

use std::time::Instant;

use clap::{Args, Subcommand};
use serde::Serialize;

use crate::output::{CliResult, print_json};
use crate::quantities;
use scc::sph::scene::cases;
use scc::sph::{Body, Fluid, Params, Rheology, Simulation, WallCondition, Work};

#[derive(Subcommand)]
pub enum SphCommand {
    /// SPlisHSPlasH's dam break (a 1 m water cube in a closed 4 x 1.5 x 3 m box, 59,319
    /// particles at 25 mm), with the reference's step rule and support by default.
    DamBreak(DamBreakArgs),
}

#[derive(Args)]
pub struct DamBreakArgs {
    /// Particle spacing (the reference's particle diameter), e.g. 25mm.
    #[arg(long, default_value = "25mm", value_parser = quantities::spacing)]
    spacing: f64,
    /// Simulated time, e.g. 1s.
    #[arg(long, default_value = "1s", value_parser = quantities::time_positive)]
    end_time: f64,
    /// The cube on the floor against the side wall y = 0, instead of centred across the
    /// width 5 cm above the floor as the reference's scene file places it.
    #[arg(long)]
    against_side_wall: bool,
    /// The fluid's dynamic viscosity, e.g. 10 (Pa s; density 1000 kg/m^3). Default: water's
    /// 1e-3. The reference's scene file sets a kinematic viscosity of 0.01 m^2/s, 10 Pa s.
    #[arg(long, default_value_t = 1e-3)]
    viscosity: f64,
    /// Free-slip walls, as the reference's scene file has them (its boundary viscosity is
    /// 0), instead of no-slip.
    #[arg(long)]
    free_slip: bool,
    /// Kernel support as h / r0 (1.0: DFSPH's support of 2 r0; the engine's default is 1.3).
    #[arg(long, default_value_t = 1.0)]
    smoothing_ratio: f64,
    /// CFL number (0.4: DFSPH's `0.4 d / v_max`; the engine's default is 0.25).
    #[arg(long, default_value_t = 0.4)]
    cfl: f64,
    /// Largest step, e.g. 5ms (the reference scene's `cflMaxTimeStepSize`).
    #[arg(long, default_value = "5ms", value_parser = quantities::time_positive)]
    max_dt: f64,
    /// Relative residual of the pressure solve (1e-4 leaves the front of this water flow
    /// unchanged to 0.1 mm; the engine's default of 1e-6 is for slow viscous flows).
    #[arg(long, default_value_t = 1e-4)]
    pressure_tolerance: f64,
    /// Worker threads (default: rayon's, one per core).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    threads: Option<u64>,
    /// Print the time and step count every 0.1 s of simulated time on stderr.
    #[arg(long)]
    progress: bool,
    /// Sample the fluid's speeds every INTERVAL of simulated time, e.g. 50ms: the fastest
    /// particle, where it is, and the 99.9th and 99th percentiles (`speeds` in the JSON).
    /// The step sequence is the unsampled run's: each sample is taken after the first step
    /// that reaches its time, not by shortening a step to land on it.
    #[arg(long, value_parser = quantities::time_positive)]
    speeds: Option<f64>,
    /// Engine parameters over the flags above, as a JSON object of `scc::sph::Params`
    /// fields, e.g. '{"shifting_coefficient": 0}' (an unknown field is an error); the
    /// parameters run are reported as `params`.
    #[arg(long, value_name = "JSON")]
    params: Option<String>,
}

/// `flags` with the fields of the JSON object `over` replaced: both as JSON objects, the
/// second's fields over the first's, read back as one.
fn override_params(flags: Params<3>, over: &str) -> Result<Params<3>, String> {
    let over: serde_json::Value =
        serde_json::from_str(over).map_err(|e| format!("--params: not JSON: {e}"))?;
    let serde_json::Value::Object(over) = over else {
        return Err("--params: must be a JSON object of parameter fields".into());
    };
    let serde_json::Value::Object(mut fields) =
        serde_json::to_value(flags).map_err(|e| e.to_string())?
    else {
        return Err("the parameters did not serialise as an object".into());
    };
    fields.extend(over);
    // serde_json writes the default, uncapped viscosity as null (in the flags' object and in
    // the report a user may copy from): read it back as that default.
    if fields.get("max_viscosity").is_some_and(serde_json::Value::is_null) {
        fields.remove("max_viscosity");
    }
    let params: Params<3> = serde_json::from_value(serde_json::Value::Object(fields))
        .map_err(|e| format!("--params: {e}"))?;
    params.validate().map_err(|e| format!("--params: {e}"))?;
    Ok(params)
}

pub fn run(command: SphCommand, json: bool) -> CliResult {
    match command {
        SphCommand::DamBreak(args) => dam_break(args, json),
    }
}

#[derive(Serialize)]
struct DamBreakReport {
    fluid_particles: usize,
    wall_particles: usize,
    steps: u64,
    /// Wall-clock seconds of the stepping (the scene set-up excluded, as the reference's).
    wall_s: f64,
    /// Wall-clock seconds of building the scene and the simulation.
    setup_s: f64,
    sim_time: f64,
    wall_per_sim_s: f64,
    particle_steps_per_s: f64,
    /// Surge front: the farthest x of the fluid with a complete enough support, m.
    front: f64,
    /// The x beyond which 0.1 % of the fluid lies, m: the rule the side-by-side benchmark
    /// applies to both codes' particles (`tools/dfsph_side_by_side.py`).
    front_tail: f64,
    volume_error: f64,
    threads: usize,
    viscosity: f64,
    free_slip: bool,
    smoothing_ratio: f64,
    cfl: f64,
    max_dt: f64,
    pressure_tolerance: f64,
    /// Pressure and viscous CG iterations per step.
    pressure_iterations_per_step: f64,
    viscous_iterations_per_step: f64,
    /// Shares of the step's wall time, per cent.
    shares: Shares,
    /// The engine's own arrays (particles, neighbour list, grids), bytes per fluid particle.
    engine_bytes_per_particle: f64,
    /// The whole process's peak resident memory, bytes per fluid particle (Linux; null
    /// elsewhere), comparable to the reference's `peak_rss_mb`.
    peak_rss_bytes_per_particle: Option<f64>,
    engine: Work,
    /// Every engine parameter of the run (`--params` included).
    params: Params<3>,
    /// The speed samples of `--speeds`, in time order (empty without it).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    speeds: Vec<SpeedSample>,
}

/// The fluid's speeds after one step: what sets the CFL step (its fastest particle), and
/// whether that particle is alone or the top of a crowd (the percentiles).
#[derive(Serialize)]
struct SpeedSample {
    /// Simulated time of the step the sample follows, s (at or just past the nominal time).
    time: f64,
    steps: u64,
    /// The size of that step, s, and the speed the CFL condition would take it on,
    /// `cfl r0 / dt`, m/s: the fastest interacting particle's speed where the CFL condition
    /// binds (a free-flying particle's or the force condition's step reads lower).
    dt: f64,
    step_speed: f64,
    /// Largest fluid speed, m/s, and the position of that particle, m.
    max: f64,
    fastest_at: [f64; 3],
    /// Speed exceeded by 0.1 % and by 1 % of the fluid particles, m/s.
    p999: f64,
    p99: f64,
    /// Mean mechanical energy per unit mass, `|v|^2 / 2 + g z` over the fluid particles
    /// (z above the floor), J/kg: with no inflow it can only fall, by dissipation.
    energy: f64,
}

impl SpeedSample {
    fn of(simulation: &Simulation<3>) -> SpeedSample {
        let dt = simulation.last_step().dt;
        let step_speed = simulation.params().cfl * simulation.scene().spacing / dt;
        let v = simulation.velocities();
        let mut order: Vec<(f64, usize)> = v.iter().map(|v| v.norm()).zip(0..).collect();
        order.sort_by(|a, b| b.0.total_cmp(&a.0));
        // The k-th fastest with k = n / 1000: the same rule as the 0.1 % front.
        let rank = |fraction: f64| {
            let k = ((order.len() as f64 * fraction) as usize).min(order.len().saturating_sub(1));
            order.get(k).map_or(0.0, |o| o.0)
        };
        let (max, fastest) = order.first().copied().unwrap_or((0.0, 0));
        let x = simulation.positions().get(fastest).copied().unwrap_or_default();
        let g = simulation.params().gravity.norm();
        let energy = v
            .iter()
            .zip(simulation.positions())
            .map(|(v, x)| 0.5 * v.norm_squared() + g * x[2])
            .sum::<f64>()
            / v.len().max(1) as f64;
        SpeedSample {
            time: simulation.time(),
            steps: simulation.steps(),
            dt,
            step_speed,
            max,
            fastest_at: [x[0], x[1], x[2]],
            p999: rank(1e-3),
            p99: rank(1e-2),
            energy,
        }
    }
}

#[derive(Serialize)]
struct Shares {
    neighbours: f64,
    time_step: f64,
    viscosity: f64,
    pressure: f64,
    other: f64,
}

/// Peak resident set size of this process, bytes (`VmHWM` of /proc/self/status).
fn peak_rss() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// The x beyond which 0.1 % of the particles lie (at least one): a front that ignores a few
/// drops of spray and needs nothing but positions, so it applies to any code's output.
fn tail_front(x: impl Iterator<Item = f64>) -> f64 {
    let mut x: Vec<f64> = x.collect();
    x.sort_by(|a, b| b.total_cmp(a));
    let k = (x.len() / 1000).min(x.len().saturating_sub(1));
    x.get(k).copied().unwrap_or(f64::NAN)
}

fn dam_break(args: DamBreakArgs, json: bool) -> CliResult {
    let layers = cases::reference_layers(args.spacing);
    if layers.pow(3) > 5_000_000 {
        return Err(format!(
            "--spacing {} m makes {} particles; at most 5e6",
            args.spacing,
            layers.pow(3)
        )
        .into());
    }
    if !(args.viscosity.is_finite() && args.viscosity > 0.0) {
        return Err(format!("--viscosity {} Pa s: must be positive", args.viscosity).into());
    }
    let mut walls = Body::fixed("box");
    if args.free_slip {
        walls.condition = WallCondition::FreeSlip;
    }
    let mut params = Params::<3> {
        smoothing_ratio: args.smoothing_ratio,
        cfl: args.cfl,
        max_dt: args.max_dt,
        pressure_tolerance: args.pressure_tolerance,
        ..Params::default()
    };
    if let Some(over) = &args.params {
        params = override_params(params, over)?;
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.map_or(0, |t| t as usize))
        .build()?;
    let threads = pool.current_num_threads();
    let report = pool.install(|| -> Result<DamBreakReport, scc::Error> {
        let setup = Instant::now();
        let scene = cases::reference_dam_break(
            args.spacing,
            layers,
            !args.against_side_wall,
            Fluid { density: 1000.0, rheology: Rheology::Newtonian { viscosity: args.viscosity } },
            walls,
        )?;
        let mut simulation = Simulation::new(scene, params)?;
        let setup_s = setup.elapsed().as_secs_f64();
        let clock = Instant::now();
        let mut shown = 0.0;
        let mut speeds = Vec::new();
        // The last multiple of the interval sampled (a step longer than the interval passes
        // several at once).
        let mut sampled = 0.0;
        let mut sampling = std::time::Duration::ZERO;
        loop {
            let next = args.speeds.map_or(f64::INFINITY, |interval| sampled + interval);
            let reached = simulation.advance_while(args.end_time, |info| {
                if args.progress && info.time >= shown + 0.1 - 1e-9 {
                    shown = info.time;
                    eprintln!(
                        "t = {:.2} s, step {}, dt {:.2e} s, {:.1} s wall",
                        info.time,
                        info.step,
                        info.dt,
                        clock.elapsed().as_secs_f64()
                    );
                }
                info.time < next - 1e-9
            })?;
            if let Some(interval) = args.speeds {
                let start = Instant::now();
                speeds.push(SpeedSample::of(&simulation));
                sampling += start.elapsed();
                sampled = (simulation.time() / interval + 1e-9).floor() * interval;
            }
            if reached {
                break;
            }
        }
        // The samples' sorting is the benchmark's, not the run's.
        let wall_s = (clock.elapsed() - sampling).as_secs_f64();
        // Before the front's own neighbour list, which the stepping never holds beside its own.
        let peak = peak_rss();
        let work = *simulation.work();
        let n = simulation.fluid_count();
        let t = &work.timings;
        let share = |x: f64| if t.total > 0.0 { 100.0 * x / t.total } else { 0.0 };
        let steps = work.steps.max(1) as f64;
        Ok(DamBreakReport {
            fluid_particles: n,
            wall_particles: simulation.wall_count(),
            steps: work.steps,
            wall_s,
            setup_s,
            sim_time: simulation.time(),
            wall_per_sim_s: wall_s / simulation.time(),
            particle_steps_per_s: work.particle_steps as f64 / wall_s,
            front: simulation.front_position(0)?,
            front_tail: tail_front(simulation.positions().iter().map(|x| x[0])),
            volume_error: simulation.volume_error()?,
            threads,
            viscosity: args.viscosity,
            free_slip: args.free_slip,
            smoothing_ratio: params.smoothing_ratio,
            cfl: params.cfl,
            max_dt: params.max_dt,
            pressure_tolerance: params.pressure_tolerance,
            pressure_iterations_per_step: work.pressure_iterations as f64 / steps,
            viscous_iterations_per_step: work.viscous_iterations as f64 / steps,
            shares: Shares {
                neighbours: share(t.neighbours),
                time_step: share(t.time_step),
                viscosity: share(t.viscosity),
                pressure: share(t.pressure),
                other: share(t.other),
            },
            engine_bytes_per_particle: simulation.memory_bytes()? as f64 / n as f64,
            peak_rss_bytes_per_particle: peak.map(|b| b / n as f64),
            engine: work,
            params,
            speeds,
        })
    })?;
    if json {
        return print_json(&report);
    }
    if !report.speeds.is_empty() {
        println!(
            "| t (s) | steps | dt (ms) | cfl r0 / dt (m/s) | fastest (m/s) | at x, y, z (m) | \
             99.9th percentile | 99th | energy (J/kg) |"
        );
        println!("|---|---|---|---|---|---|---|---|---|");
        for s in &report.speeds {
            let [x, y, z] = s.fastest_at;
            println!(
                "| {:.3} | {} | {:.3} | {:.2} | {:.2} | {x:.3}, {y:.3}, {z:.3} | {:.2} | {:.2} | \
                 {:.4} |",
                s.time,
                s.steps,
                1e3 * s.dt,
                s.step_speed,
                s.max,
                s.p999,
                s.p99,
                s.energy
            );
        }
    }
    {
        println!(
            "dam break (SPlisHSPlasH's scene): {} fluid + {} wall particles, {} threads",
            report.fluid_particles, report.wall_particles, threads
        );
        println!(
            "  viscosity {} Pa s, {} walls; h/r0 {}, CFL {}, max dt {} s, pressure tolerance {:.0e}",
            args.viscosity,
            if args.free_slip { "free-slip" } else { "no-slip" },
            report.smoothing_ratio,
            report.cfl,
            report.max_dt,
            report.pressure_tolerance
        );
        println!(
            "  {} steps to {:.3} s in {:.1} s wall ({:.1} s per simulated s, {:.3e} particle-steps/s)",
            report.steps,
            report.sim_time,
            report.wall_s,
            report.wall_per_sim_s,
            report.particle_steps_per_s
        );
        println!(
            "  front {:.4} m, volume error {:.2e}; {:.1} pressure CG iterations a step",
            report.front, report.volume_error, report.pressure_iterations_per_step
        );
        let s = &report.shares;
        println!(
            "  shares: neighbours {:.0} %, pressure {:.0} %, viscosity {:.0} %, other {:.0} %",
            s.neighbours,
            s.pressure,
            s.viscosity,
            s.other + s.time_step
        );
        match report.peak_rss_bytes_per_particle {
            Some(b) => println!(
                "  memory: engine {:.0} B per particle, process peak {:.0} B per particle",
                report.engine_bytes_per_particle, b
            ),
            None => {
                println!("  memory: engine {:.0} B per particle", report.engine_bytes_per_particle)
            }
        }
    }
    Ok(())
}
