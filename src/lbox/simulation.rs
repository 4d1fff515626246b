//! An L-box run: the SPH scene of [`super::scene`] stepped in time, measured as lbox.md
//! defines after every sampling interval, and stopped once the flow has come to rest.

use crate::lbox::aggregates::{AggregateClass, thesis_classes};
use crate::lbox::config::{LboxConfig, LboxObservation};
use crate::lbox::gate::GateMotion;
use crate::lbox::measure::{self, AggregateSample, ArrivalTimes, FluidSample, MeasureSettings};
use crate::lbox::scene;
use crate::lbox::stop::StopDetector;
use crate::lbox::tracking::{self, Aggregate, MortarSample};
use crate::persist::{Reader, Writer};
use crate::sph::neighbours::CellGrid;
use crate::sph::{Escape, Params, Simulation, Vector};
use crate::{Error, Result};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Simulated time between two measurements, s: t200/t400 are interpolated between them.
pub const SAMPLE_INTERVAL: f64 = 0.005;

#[derive(Clone)]
enum Engine {
    Two(Box<Simulation<2>>),
    Three(Box<Simulation<3>>),
}

/// One L-box simulation.
#[derive(Clone)]
pub struct Lbox {
    config: LboxConfig,
    half_width: bool,
    engine: Engine,
    settings: MeasureSettings,
    arrivals: ArrivalTimes,
    stop: StopDetector,
    observation: LboxObservation,
    time: f64,
    gate: GateMotion,
    stones: Option<Stones>,
    control: RunControl,
}

/// Limits a host puts on each call of [`Lbox::advance`]: a flag it may raise from another
/// thread, and budgets of wall time and steps. A call that hits one is refused with
/// [`Error::Cancelled`] and leaves the run as it was before the call, like any refused call;
/// advance in shorter calls to keep the progress of a long run.
#[derive(Debug, Clone, Default)]
pub struct RunControl {
    /// Raised by the host to cancel the call running now (or, if none is, the next one). It
    /// is lowered again when a call returns cancelled.
    pub cancel: Option<Arc<AtomicBool>>,
    /// Most wall-clock time one call may take.
    pub max_wall_time: Option<Duration>,
    /// Most solver steps one call may take.
    pub max_steps: Option<u64>,
    /// Asked at every measurement (each [`SAMPLE_INTERVAL`] of simulated time) whether the
    /// host wants the call to return early (FMI 3's intermediate update); true stops it.
    pub poll: Option<EarlyReturnPoll>,
}

/// A host's early-return request, asked with the simulated time reached.
#[derive(Clone)]
pub struct EarlyReturnPoll(pub Arc<dyn Fn(f64) -> bool + Send + Sync>);

impl std::fmt::Debug for EarlyReturnPoll {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("EarlyReturnPoll")
    }
}

impl RunControl {
    /// Whether a call that started at `start` and has taken `steps` steps may take another;
    /// the reason it may not otherwise.
    fn check(&self, start: Instant, steps: u64) -> Result<()> {
        if let Some(flag) = &self.cancel
            && flag.swap(false, Ordering::AcqRel)
        {
            return Err(Error::Cancelled("cancelled by the host".into()));
        }
        if let Some(max) = self.max_steps
            && steps >= max
        {
            return Err(Error::Cancelled(format!("the step budget of {max} steps ran out")));
        }
        if let Some(max) = self.max_wall_time
            && start.elapsed() >= max
        {
            return Err(Error::Cancelled(format!(
                "the wall-time budget of {:.3} s ran out",
                max.as_secs_f64()
            )));
        }
        Ok(())
    }
}

/// The coarse aggregates of a run with `aggregates` on.
#[derive(Clone)]
struct Stones {
    classes: Vec<AggregateClass>,
    mortar_density: f64,
    aggregates: Vec<Aggregate>,
}

/// Version of [`Lbox::save`]'s byte layout.
const LBOX_STATE_VERSION: u32 = 4;

/// Mortar velocity and effective viscosity at a point: Shepard-normalised kernel averages over
/// the fluid particles within one support (None where there is no fluid).
fn sample_mortar<'a>(
    sim: &'a Simulation<3>,
    grid: &'a CellGrid<3>,
) -> impl Fn([f64; 3]) -> Option<MortarSample> + 'a {
    move |p: [f64; 3]| {
        let x = Vector::<3>::new(p[0], p[1], p[2]);
        let kernel = sim.kernel();
        let (mut weight, mut u, mut mu) = (0.0, Vector::<3>::zeros(), 0.0);
        grid.for_each_candidate(&x, |j| {
            let r = (sim.positions()[j] - x).norm();
            if r < kernel.support() {
                let w = kernel.value(r);
                weight += w;
                u += sim.velocities()[j] * w;
                mu += sim.viscosities()[j] * w;
            }
        });
        (weight > 0.0).then(|| ([u[0] / weight, u[1] / weight, u[2] / weight], mu / weight))
    }
}
fn samples<const D: usize>(sim: &Simulation<D>) -> Vec<FluidSample> {
    let volume = sim.scene().spacing.powi(D as i32);
    sim.positions()
        .iter()
        .map(|x: &Vector<D>| FluidSample {
            position: if D == 3 { [x[0], x[1], x[2]] } else { [x[0], 0.0, x[D - 1]] },
            volume,
        })
        .collect()
}

/// One fluid particle in the apparatus's 3D coordinates (a 2D slice has y = 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParticleState {
    /// Centre, m.
    pub position: [f64; 3],
    /// Velocity, m/s.
    pub velocity: [f64; 3],
    /// Pressure of the last step, Pa.
    pub pressure: f64,
    /// Effective (regularised Bingham) viscosity of the last step, Pa s.
    pub viscosity: f64,
}

/// A D-dimensional vector in 3D coordinates: the 2D slice keeps x and z, with y = 0.
fn to_3d<const D: usize>(v: &Vector<D>) -> [f64; 3] {
    if D == 3 { [v[0], v[1], v[2]] } else { [v[0], 0.0, v[D - 1]] }
}

fn particle_states<const D: usize>(sim: &Simulation<D>) -> Vec<ParticleState> {
    sim.positions()
        .iter()
        .zip(sim.velocities())
        .zip(sim.pressures().iter().zip(sim.viscosities()))
        .map(|((x, u), (&p, &mu))| ParticleState {
            position: to_3d(x),
            velocity: to_3d(u),
            pressure: p,
            viscosity: mu,
        })
        .collect()
}

/// Solver parameters of an L-box run. Concrete that leaves the box over the top of a wall
/// (a fast surge runs up the 150 mm end wall and can splash over it, as in the lab) is lost
/// from the apparatus and counted ([`Lbox::spilled`]); leaving below the wall tops is still an
/// error, since that particle went through a wall.
fn params<const D: usize>(config: &LboxConfig) -> Params<D> {
    let g = &config.geometry;
    let t = scene::WALL_LAYERS as f64 * scene::effective_spacing(config.spacing);
    Params {
        max_viscosity: 1e9,
        escape: Some(Escape {
            footprint_min: scene::point(-g.hopper_length - t, -t, 0.0),
            footprint_max: scene::point(g.channel_length + t, g.width + t, 0.0),
            wall_top: g.channel_height,
        }),
        ..Params::default()
    }
}

impl Lbox {
    /// Builds the run. A symmetric 3D configuration without aggregates runs on the half width.
    pub fn new(config: LboxConfig) -> Result<Self> {
        Self::with_domain(config, None)
    }

    /// Builds the run on the half width (`Some(true)`), the full width (`Some(false)`), or
    /// as [`Lbox::new`] chooses (`None`). The full width of a symmetric scene is the reference
    /// the half-width saving is measured against; the half width is refused where the scene is
    /// not mirror-symmetric (2D, aggregates, an off-centre bar layout).
    pub fn with_domain(config: LboxConfig, half_width: Option<bool>) -> Result<Self> {
        config.validate()?;
        // The particle limit bounds what is asked for; this asks the allocator once for that
        // much before the scene is built, so that a machine without the memory refuses the
        // run with a message instead of aborting the host on a failed allocation.
        let size = config.size_estimate();
        let mut probe: Vec<u8> = Vec::new();
        if probe.try_reserve_exact(size.bytes as usize).is_err() {
            return Err(Error::OutOfRange(format!(
                "about {:.3e} bytes for {:.3e} particles cannot be allocated on this machine",
                size.bytes,
                size.particles()
            )));
        }
        drop(probe);
        let symmetric =
            config.dimension == 3 && !config.aggregates && config.geometry.is_symmetric();
        let half_width = match half_width {
            None => symmetric,
            Some(true) if !symmetric => {
                return Err(Error::InvalidArgument(
                    "the half-width domain needs a mirror-symmetric 3D scene without aggregates"
                        .into(),
                ));
            }
            Some(choice) => choice,
        };
        let geometry = &config.geometry;
        let (engine, mut settings) = if config.dimension == 2 {
            let scene = scene::build::<2>(&config, false)?;
            (
                Engine::Two(Box::new(Simulation::new(scene, params(&config))?)),
                MeasureSettings::new_2d(geometry, scene::effective_spacing(config.spacing)),
            )
        } else {
            let scene = scene::build::<3>(&config, half_width)?;
            (
                Engine::Three(Box::new(Simulation::new(scene, params(&config))?)),
                MeasureSettings::new_3d(geometry, scene::effective_spacing(config.spacing)),
            )
        };
        if half_width {
            settings.cross_width = 0.5 * geometry.width;
        }
        let stones = if config.aggregates {
            let classes = thesis_classes();
            let population = crate::lbox::aggregates::population(
                &classes,
                geometry.fill_volume(),
                config.density,
            )?;
            let aggregates = tracking::place(&classes, &population, geometry, config.seed)?;
            Some(Stones { classes, mortar_density: population.mortar_density, aggregates })
        } else {
            None
        };
        let gate =
            GateMotion::new(config.gate_lift_time, geometry.channel_height, config.gate_profile)?;
        let mut run = Lbox {
            gate,
            config,
            half_width,
            engine,
            settings,
            arrivals: ArrivalTimes::new(&[0.2, 0.4]),
            stop: StopDetector::default(),
            observation: LboxObservation::default(),
            time: 0.0,
            stones,
            control: RunControl::default(),
        };
        run.measure()?;
        Ok(run)
    }

    /// The configuration.
    pub fn config(&self) -> &LboxConfig {
        &self.config
    }

    /// Whether the run uses the half-width domain with a symmetry plane.
    pub fn is_half_width(&self) -> bool {
        self.half_width
    }

    /// Fluid particles simulated.
    pub fn fluid_count(&self) -> usize {
        match &self.engine {
            Engine::Two(s) => s.fluid_count(),
            Engine::Three(s) => s.fluid_count(),
        }
    }

    /// The fluid particles now, in 3D coordinates (engine order, which changes between steps).
    pub fn particles(&self) -> Vec<ParticleState> {
        match &self.engine {
            Engine::Two(s) => particle_states(s),
            Engine::Three(s) => particle_states(s),
        }
    }

    /// The particle spacing actually simulated (the requested one snapped to the lattice), m.
    pub fn spacing(&self) -> f64 {
        self.settings.spacing
    }

    /// The current free-surface profile: mean depth across the (simulated) width against x
    /// in windows of `bin` metres over hopper and channel ([`measure::surface_profile`]).
    pub fn surface_profile(&self, bin: f64) -> Vec<(f64, f64)> {
        let fluid = match &self.engine {
            Engine::Two(s) => samples(s),
            Engine::Three(s) => samples(s),
        };
        measure::surface_profile(&fluid, &self.config.geometry, &self.settings, bin)
    }

    /// The latest measurements.
    pub fn observe(&self) -> &LboxObservation {
        &self.observation
    }

    fn measure(&mut self) -> Result<()> {
        let (fluid, kinetic, volume_error) = match &self.engine {
            Engine::Two(s) => (samples(s), s.kinetic_energy(), s.volume_error()?),
            Engine::Three(s) => (samples(s), s.kinetic_energy(), s.volume_error()?),
        };
        let g = &self.config.geometry;
        // The front is how far the concrete has advanced: once the body has reached a point
        // it has been there, even when the layer behind it thins below what the
        // instantaneous measure counts as concrete (a 2D 25 mm run lost its front to 0 once
        // the concrete had piled up against the end wall).
        let front = measure::flow_front(&fluid, g, &self.settings).max(self.observation.flow_front);
        let h1 = measure::h1(&fluid, g, &self.settings);
        let h2 = measure::h2(&fluid, g, &self.settings);
        self.arrivals.observe(self.time, front);
        let gate_open = self.gate.edge_height(self.time) >= g.channel_height * (1.0 - 1e-9);
        let stopped = self.stop.observe(self.time, [front, h1, h2], gate_open);
        let symmetry = if self.half_width { 2.0 } else { 1.0 };
        let (agg_passed, agg_section) = match &self.stones {
            Some(stones) => {
                let samples: Vec<AggregateSample> =
                    stones.aggregates.iter().map(Aggregate::sample).collect();
                let counts =
                    measure::aggregate_counts(&samples, stones.classes.len(), g, &self.settings);
                (
                    std::array::from_fn(|k| counts.passed.get(k).copied().unwrap_or(0) as u32),
                    std::array::from_fn(|k| counts.section_mean.get(k).copied().unwrap_or(0.0)),
                )
            }
            None => ([0; 4], [0.0; 4]),
        };
        self.observation = LboxObservation {
            time: self.time,
            flow_front: front,
            h1,
            h2,
            h2_h1: if h1 > 0.0 { h2 / h1 } else { 0.0 },
            t200: self.arrivals.times[0],
            t400: self.arrivals.times[1],
            stopped,
            agg_passed,
            agg_section,
            kinetic_energy: symmetry * kinetic,
            volume_error,
        };
        Ok(())
    }

    /// Fluid particles lost over the top of the walls so far (of the simulated domain), and
    /// the fraction of the concrete they are.
    pub fn spilled(&self) -> (usize, f64) {
        let (count, total) = match &self.engine {
            Engine::Two(s) => (s.escaped(), s.scene().fluid_count()),
            Engine::Three(s) => (s.escaped(), s.scene().fluid_count()),
        };
        (count, count as f64 / total as f64)
    }

    /// When the flow was declared at rest (s), if it has been (`lbox::stop`).
    pub fn rest_time(&self) -> Option<f64> {
        self.stop.stopped_at()
    }

    /// The limits put on each call of [`Lbox::advance`].
    pub fn set_control(&mut self, control: RunControl) {
        self.control = control;
    }

    /// Advances to `t_end` (s), measuring every [`SAMPLE_INTERVAL`] and calling `progress`
    /// with each measurement. Once the flow has stopped (and `stop_when_at_rest` is set) time
    /// advances without stepping the particles: the concrete is at rest.
    ///
    /// A call is all or nothing: one that fails (a blow-up, NotConverged), is cancelled or
    /// runs out of its budget ([`RunControl`], Cancelled) leaves the run exactly as it was
    /// before the call. That costs one copy of the run per call, small against the steps of a
    /// call. `t_end` before the current time is refused; equal to it, nothing happens.
    pub fn advance(&mut self, t_end: f64, progress: impl FnMut(&LboxObservation)) -> Result<()> {
        crate::error::check::finite("t_end", t_end)?;
        if t_end < self.time - 1e-12 {
            return Err(Error::InvalidArgument(format!(
                "t_end {t_end} s is before the current time {} s: a run cannot go backwards",
                self.time
            )));
        }
        if t_end <= self.time + 1e-12 {
            return Ok(());
        }
        let before = self.clone();
        let result = self.advance_uncommitted(t_end, progress);
        if result.is_err() {
            *self = before;
        }
        result
    }

    fn advance_uncommitted(
        &mut self,
        t_end: f64,
        mut progress: impl FnMut(&LboxObservation),
    ) -> Result<()> {
        let start = Instant::now();
        let mut steps = 0u64;
        let mut refusal = None;
        while self.time < t_end - 1e-12 {
            if self.observation.stopped && self.config.stop_when_at_rest {
                self.time = t_end;
                self.observation.time = t_end;
                break;
            }
            let next = (self.time + SAMPLE_INTERVAL).min(t_end);
            self.control.check(start, steps)?;
            let control = &self.control;
            let mut keep_going = |_: &crate::sph::StepInfo| {
                steps += 1;
                refusal = control.check(start, steps).err();
                refusal.is_none()
            };
            let reached = match &mut self.engine {
                Engine::Two(s) => s.advance_while(next, &mut keep_going)?,
                Engine::Three(s) => s.advance_while(next, &mut keep_going)?,
            };
            if let Some(why) = refusal.take() {
                return Err(why);
            }
            debug_assert!(reached, "the engine stops short only when refused");
            let dt = next - self.time;
            self.time = next;
            if let (Some(stones), Engine::Three(sim)) = (&mut self.stones, &self.engine) {
                let support = sim.kernel().support();
                let grid = CellGrid::build(
                    sim.positions(),
                    0..sim.fluid_count(),
                    support,
                    &sim.scene().periodicity,
                )?;
                let gravity = -sim.params().gravity[2];
                let edge = self.gate.edge_height(next);
                tracking::advect(
                    &mut stones.aggregates,
                    &stones.classes,
                    stones.mortar_density,
                    gravity,
                    dt,
                    &self.config.geometry,
                    edge,
                    sample_mortar(sim, &grid),
                );
            }
            self.measure()?;
            progress(&self.observation);
            if let Some(poll) = &self.control.poll
                && self.time < t_end - 1e-12
                && (poll.0)(self.time)
            {
                return Err(Error::Cancelled(format!(
                    "the host asked for an early return at t = {} s",
                    self.time
                )));
            }
        }
        Ok(())
    }

    /// Changes the inputs of a running simulation (the FMU's inputs): a new gate-lift time
    /// continues the lift from the gate's current height; a new rheology applies from the next
    /// step. A flow declared at rest is watched again, since it may start to move.
    pub fn set_inputs(
        &mut self,
        gate_lift_time: f64,
        yield_stress: f64,
        plastic_viscosity: f64,
    ) -> Result<()> {
        let candidate =
            LboxConfig { gate_lift_time, yield_stress, plastic_viscosity, ..self.config.clone() };
        candidate.validate()?;
        let rheology = crate::sph::rheology::Rheology::bingham(
            plastic_viscosity,
            yield_stress,
            self.config.regularisation,
        );
        let gate = if gate_lift_time != self.config.gate_lift_time {
            self.gate.retimed(self.time, gate_lift_time)?
        } else {
            self.gate
        };
        match &mut self.engine {
            Engine::Two(s) => {
                s.set_rheology(rheology)?;
                s.set_body_motion(scene::GATE_BODY, scene::gate_motion::<2>(gate))?;
            }
            Engine::Three(s) => {
                s.set_rheology(rheology)?;
                s.set_body_motion(scene::GATE_BODY, scene::gate_motion::<3>(gate))?;
            }
        }
        if (yield_stress, plastic_viscosity)
            != (self.config.yield_stress, self.config.plastic_viscosity)
        {
            self.stop.rearm();
            self.observation.stopped = false;
        }
        self.gate = gate;
        self.config = candidate;
        Ok(())
    }

    /// The whole run as self-contained bytes (configuration, gate, particles, measurements,
    /// aggregates), restorable by [`Lbox::load`] in another process.
    pub fn save(&self) -> Vec<u8> {
        let mut w = Writer::default();
        w.u32(LBOX_STATE_VERSION);
        let config = crate::lbox::persist::config_to_bytes(&self.config);
        w.u64(config.len() as u64);
        w.0.extend_from_slice(&config);
        w.f64(self.time);
        for v in [self.gate.lift_time, self.gate.start_time, self.gate.start_height] {
            w.f64(v);
        }
        self.arrivals.save(&mut w);
        self.stop.save(&mut w);
        let o = &self.observation;
        for v in [
            o.time,
            o.flow_front,
            o.h1,
            o.h2,
            o.h2_h1,
            o.t200,
            o.t400,
            o.kinetic_energy,
            o.volume_error,
        ] {
            w.f64(v);
        }
        w.u8(o.stopped as u8);
        for k in 0..4 {
            w.u32(o.agg_passed[k]);
            w.f64(o.agg_section[k]);
        }
        match &self.engine {
            Engine::Two(s) => s.save_state(&mut w),
            Engine::Three(s) => s.save_state(&mut w),
        }
        let stones = self.aggregates();
        w.u64(stones.len() as u64);
        for a in stones {
            for v in a.position {
                w.f64(v);
            }
        }
        w.0
    }

    /// A run restored from [`Lbox::save`] bytes: the scene is rebuilt from the saved
    /// configuration and the particles, gate and measurements are put back.
    pub fn load(bytes: &[u8]) -> Result<Self> {
        let mut r = Reader::new(bytes);
        if r.u32()? != LBOX_STATE_VERSION {
            return Err(Error::InvalidArgument("unknown L-box state version".into()));
        }
        let len = r.u64()? as usize;
        let config = crate::lbox::persist::config_from_bytes(r.take(len)?)?;
        let mut run = Lbox::new(config)?;
        run.time = r.f64()?;
        let (lift_time, start_time, start_height) = (r.f64()?, r.f64()?, r.f64()?);
        run.gate = GateMotion { lift_time, start_time, start_height, ..run.gate };
        run.arrivals = ArrivalTimes::restore(&mut r)?;
        run.stop = StopDetector::restore(&mut r)?;
        let mut f = [0.0; 9];
        for v in f.iter_mut() {
            *v = r.f64()?;
        }
        let stopped = r.u8()? != 0;
        let mut agg_passed = [0; 4];
        let mut agg_section = [0.0; 4];
        for k in 0..4 {
            agg_passed[k] = r.u32()?;
            agg_section[k] = r.f64()?;
        }
        run.observation = LboxObservation {
            time: f[0],
            flow_front: f[1],
            h1: f[2],
            h2: f[3],
            h2_h1: f[4],
            t200: f[5],
            t400: f[6],
            stopped,
            agg_passed,
            agg_section,
            kinetic_energy: f[7],
            volume_error: f[8],
        };
        let gate = run.gate;
        match &mut run.engine {
            Engine::Two(s) => {
                s.restore_state(&mut r)?;
                s.set_body_motion(scene::GATE_BODY, scene::gate_motion::<2>(gate))?;
            }
            Engine::Three(s) => {
                s.restore_state(&mut r)?;
                s.set_body_motion(scene::GATE_BODY, scene::gate_motion::<3>(gate))?;
            }
        }
        let n = r.u64()? as usize;
        let expected = run.aggregates().len();
        if n != expected {
            return Err(Error::InvalidArgument(format!(
                "state holds {n} aggregates, the run {expected}"
            )));
        }
        if let Some(stones) = run.stones.as_mut() {
            for a in stones.aggregates.iter_mut() {
                for v in a.position.iter_mut() {
                    *v = r.f64()?;
                }
            }
        }
        if !r.is_done() {
            return Err(Error::InvalidArgument("L-box state has trailing bytes".into()));
        }
        run.check_restored()?;
        Ok(run)
    }

    /// Refuses a restored run whose fields no run could have reached: bytes that decode but
    /// are corrupt must not step on from a state that was never simulated.
    fn check_restored(&self) -> Result<()> {
        let bad = |what: String| Err(Error::InvalidArgument(format!("L-box state: {what}")));
        let t = self.time;
        if !(t.is_finite() && t >= 0.0) {
            return bad(format!("time {t} s is not a time of a run"));
        }
        let engine_time = match &self.engine {
            Engine::Two(s) => s.time(),
            Engine::Three(s) => s.time(),
        };
        if (engine_time - t).abs().is_nan() || (engine_time - t).abs() > 1e-6 {
            return bad(format!("the particles are at t = {engine_time} s, the run at {t} s"));
        }
        let g = &self.gate;
        if !(g.lift_time.is_finite()
            && g.lift_time >= 0.0
            && g.start_time.is_finite()
            && (0.0..=t + 1e-12).contains(&g.start_time)
            && (0.0..=g.opening_height).contains(&g.start_height))
        {
            return bad(format!("gate {g:?} is not a gate of this run"));
        }
        let o = &self.observation;
        let lengths = [o.flow_front, o.h1, o.h2, o.h2_h1, o.kinetic_energy];
        if !(lengths.iter().all(|v| v.is_finite() && *v >= 0.0)
            && o.volume_error.is_finite()
            && o.agg_section.iter().all(|v| v.is_finite() && *v >= 0.0)
            && (o.time - t).abs() <= 1e-9 * (1.0 + t))
        {
            return bad("measurements are not finite, or not those of the run's time".into());
        }
        for arrival in [o.t200, o.t400] {
            if !(arrival == -1.0 || (0.0..=t + 1e-9).contains(&arrival)) {
                return bad(format!("arrival time {arrival} s is neither -1 nor within the run"));
            }
        }
        let geometry = &self.config.geometry;
        // A stone's centre stays within the box; the margin allows for a contact overlap.
        let m = 0.05;
        let inside = |p: &[f64; 3]| {
            p.iter().all(|v| v.is_finite())
                && (-geometry.hopper_length - m..=geometry.channel_length + m).contains(&p[0])
                && (-m..=geometry.width + m).contains(&p[1])
                && (-m..=geometry.hopper_height + m).contains(&p[2])
        };
        if let Some(a) = self.aggregates().iter().find(|a| !inside(&a.position)) {
            return bad(format!("aggregate at {:?} m is outside the box", a.position));
        }
        Ok(())
    }

    /// Mean height change of each aggregate class since placement, m (settlement report).
    pub fn aggregate_settlement(&self) -> Option<Vec<f64>> {
        self.stones.as_ref().map(|s| tracking::mean_height_change(&s.aggregates, s.classes.len()))
    }

    /// The aggregates (empty when they are off).
    pub fn aggregates(&self) -> &[Aggregate] {
        self.stones.as_ref().map_or(&[], |s| &s.aggregates)
    }

    /// Runs until the flow stops or `end_time` passes.
    pub fn run(&mut self, progress: impl FnMut(&LboxObservation)) -> Result<()> {
        let end = self.config.end_time;
        self.advance(end, progress)
    }
}
