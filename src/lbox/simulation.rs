//! The L-box as an [`Apparatus`]: the SPH scene of [`super::scene`], the gate that lifts, the
//! coarse aggregates carried by the mortar, the measurements lbox.md defines and the rest rule
//! of [`super::stop`]. [`Lbox`] is its [`Run`].

use crate::apparatus::engine::{MotionSource, SceneSource};
use crate::apparatus::{Apparatus, Engine, Output, OutputArray, Run, Setting};
use crate::lbox::aggregates::{AggregateClass, thesis_classes};
use crate::lbox::config::{LboxConfig, LboxObservation};
use crate::lbox::gate::GateMotion;
use crate::lbox::measure::{self, AggregateSample, ArrivalTimes, FluidSample, MeasureSettings};
use crate::lbox::scene;
use crate::lbox::stop::StopDetector;
use crate::lbox::tracking::{self, Aggregate, MortarSample};
use crate::sph::neighbours::CellGrid;
use crate::sph::{Escape, Motion, Params, Scene, Simulation, Vector};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

pub use crate::apparatus::{EarlyReturnPoll, ParticleState, RunControl};

/// Simulated time between two measurements, s: t200/t400 are interpolated between them.
pub const SAMPLE_INTERVAL: f64 = 0.005;

/// One L-box simulation.
pub type Lbox = Run<LboxApparatus>;

/// The L-box apparatus of one run: configuration, gate, measurement state, aggregates.
#[derive(Clone)]
pub struct LboxApparatus {
    config: LboxConfig,
    half_width: bool,
    settings: MeasureSettings,
    arrivals: ArrivalTimes,
    stop: StopDetector,
    gate: GateMotion,
    stones: Option<Stones>,
}

/// The coarse aggregates of a run with `aggregates` on.
#[derive(Clone)]
struct Stones {
    classes: Vec<AggregateClass>,
    mortar_density: f64,
    aggregates: Vec<Aggregate>,
}

/// What a saved L-box run keeps beyond its configuration and particles.
#[derive(Serialize, Deserialize)]
pub struct LboxDynamic {
    /// The gate's current lift segment: lift time, start time, start height (s, s, m).
    pub gate: [f64; 3],
    /// The front's arrival times so far.
    pub arrivals: ArrivalTimes,
    /// The rest detector.
    pub stop: StopDetector,
    /// Centre of each aggregate, m (empty when they are off).
    pub aggregates: Vec<[f64; 3]>,
}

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

/// The fluid as the measurements see it.
fn samples(engine: &Engine) -> Vec<FluidSample> {
    let volume = engine.particle_volume();
    engine.positions_3d().into_iter().map(|position| FluidSample { position, volume }).collect()
}

/// Width of the pressure solve's coarse aggregates in an L-box, in particle spacings, and the
/// fewest aggregates for which the coarse level is built. The engine's defaults (4 r0, 100)
/// leave the half-width 3D L-box and the 2D slice on Jacobi, whose iterations grow with the
/// depth of the filled hopper. Since the two-level solve makes no more passes an iteration
/// than Jacobi (`linear_solver::two_level_conjugate_gradient`), aggregates of 3 r0 cut the
/// pressure iterations a step from 43 to 23 (3D, 16.7 mm), 58 to 23 (3D, 12.5 mm), 47 to 18
/// (2D, 12.5 mm) and 70 to 19 (2D, 8.33 mm), with t200 and t400 to 6-9 digits
/// (docs/BENCHMARKS.md, "The fused two-level iteration"). Below 16 aggregates (the coarsest
/// spacings) Jacobi alone is cheaper than the level's set-up.
const COARSE_CELLS: f64 = 3.0;
const COARSE_MIN_AGGREGATES: usize = 16;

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
        cfl: config.step.cfl,
        max_dt: config.step.max_dt,
        pressure_coarse_cells: COARSE_CELLS,
        pressure_coarse_min_aggregates: COARSE_MIN_AGGREGATES,
        ..Params::default()
    }
}

/// The scene of a configuration on the chosen domain.
struct LboxScene<'a> {
    config: &'a LboxConfig,
    half_width: bool,
}

impl SceneSource for LboxScene<'_> {
    fn scene<const D: usize>(&self) -> Result<(Scene<D>, Params<D>)> {
        Ok((scene::build::<D>(self.config, self.half_width)?, params(self.config)))
    }
}

impl MotionSource for GateMotion {
    fn motion<const D: usize>(&self) -> Motion<D> {
        scene::gate_motion::<D>(*self)
    }
}

impl LboxApparatus {
    /// The apparatus on the half width (`Some(true)`), the full width (`Some(false)`), or as
    /// [`Lbox::new`] chooses (`None`: the half width of a symmetric 3D scene without
    /// aggregates). The half width is refused where the scene is not mirror-symmetric (2D,
    /// aggregates, an off-centre bar layout).
    pub fn build_on(config: LboxConfig, half_width: Option<bool>) -> Result<(Self, Engine)> {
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
        let three_d = config.dimension == crate::apparatus::Dimension::Three;
        let symmetric = three_d && !config.aggregates && config.geometry.is_symmetric();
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
        let engine = Engine::build(config.dimension, &LboxScene { config: &config, half_width })?;
        let geometry = &config.geometry;
        let spacing = scene::effective_spacing(config.spacing);
        let mut settings = if three_d {
            MeasureSettings::new_3d(geometry, spacing)
        } else {
            MeasureSettings::new_2d(geometry, spacing)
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
        let apparatus = LboxApparatus {
            gate,
            config,
            half_width,
            settings,
            arrivals: ArrivalTimes::new(&[0.2, 0.4]),
            stop: StopDetector::default(),
            stones,
        };
        Ok((apparatus, engine))
    }

    fn aggregates(&self) -> &[Aggregate] {
        self.stones.as_ref().map_or(&[], |s| &s.aggregates)
    }
}

impl Apparatus for LboxApparatus {
    const NAME: &'static str = "lbox";
    const SAMPLE_INTERVAL: f64 = SAMPLE_INTERVAL;
    type Config = LboxConfig;
    type Observation = LboxObservation;
    type Dynamic = LboxDynamic;

    fn settings() -> &'static [Setting<LboxConfig>] {
        super::tables::SETTINGS
    }

    fn outputs() -> &'static [Output<LboxObservation>] {
        super::tables::OUTPUTS
    }

    fn output_arrays() -> &'static [OutputArray] {
        super::tables::ARRAYS
    }

    fn validate(config: &LboxConfig) -> Result<()> {
        config.validate()
    }

    fn end_time(config: &LboxConfig) -> f64 {
        config.end_time
    }

    fn build(config: LboxConfig) -> Result<(Self, Engine)> {
        Self::build_on(config, None)
    }

    fn config(&self) -> &LboxConfig {
        &self.config
    }

    fn unstarted(time: f64) -> LboxObservation {
        LboxObservation { t200: -1.0, t400: -1.0, time, ..Default::default() }
    }

    fn between_samples(&mut self, engine: &Engine, time: f64, dt: f64) -> Result<()> {
        let (Some(stones), Some(sim)) = (&mut self.stones, engine.as_3d()) else {
            return Ok(());
        };
        let support = sim.kernel().support();
        let grid = CellGrid::build(
            sim.positions(),
            0..sim.fluid_count(),
            support,
            &sim.scene().periodicity,
        )?;
        let gravity = -sim.params().gravity[2];
        let edge = self.gate.edge_height(time);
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
        Ok(())
    }

    fn measure(
        &mut self,
        engine: &Engine,
        time: f64,
        previous: &LboxObservation,
    ) -> Result<LboxObservation> {
        let (fluid, kinetic, volume_error) =
            (samples(engine), engine.kinetic_energy(), engine.last_volume_error());
        let g = &self.config.geometry;
        // The front is how far the concrete has advanced: once the body has reached a point
        // it has been there, even when the layer behind it thins below what the
        // instantaneous measure counts as concrete (a 2D 25 mm run lost its front to 0 once
        // the concrete had piled up against the end wall).
        let front = measure::flow_front(&fluid, g, &self.settings).max(previous.flow_front);
        let h1 = measure::h1(&fluid, g, &self.settings);
        let h2 = measure::h2(&fluid, g, &self.settings);
        self.arrivals.observe(time, front);
        let gate_open = self.gate.edge_height(time) >= g.channel_height * (1.0 - 1e-9);
        let stopped = self.stop.observe(time, [front, h1, h2], gate_open);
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
        Ok(LboxObservation {
            time,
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
            gate_open_fraction: (self.gate.edge_height(time) / g.channel_height).clamp(0.0, 1.0),
        })
    }

    fn at_rest(&self, observation: &LboxObservation) -> bool {
        observation.stopped && self.config.stop_when_at_rest
    }

    fn hold(observation: &mut LboxObservation, time: f64) {
        observation.time = time;
    }

    /// A new gate-lift time continues the lift from the gate's current height; a new
    /// rheology applies from the next step. A flow declared at rest is watched again, since
    /// it may start to move.
    fn apply_inputs(
        &mut self,
        engine: &mut Engine,
        config: LboxConfig,
        time: f64,
        observation: &mut LboxObservation,
    ) -> Result<()> {
        let fixed = LboxConfig {
            gate_lift_time: self.config.gate_lift_time,
            yield_stress: self.config.yield_stress,
            plastic_viscosity: self.config.plastic_viscosity,
            ..config.clone()
        };
        if fixed != self.config {
            return Err(Error::InvalidArgument(
                "only the inputs (gate_lift_time, yield_stress, plastic_viscosity) may change \
                 during a run"
                    .into(),
            ));
        }
        let rheology = crate::sph::rheology::Rheology::bingham(
            config.plastic_viscosity,
            config.yield_stress,
            config.regularisation,
        );
        let gate = if config.gate_lift_time != self.config.gate_lift_time {
            self.gate.retimed(time, config.gate_lift_time)?
        } else {
            self.gate
        };
        engine.set_rheology(rheology)?;
        engine.set_body_motion(scene::GATE_BODY, &gate)?;
        if (config.yield_stress, config.plastic_viscosity)
            != (self.config.yield_stress, self.config.plastic_viscosity)
        {
            self.stop.rearm();
            observation.stopped = false;
        }
        self.gate = gate;
        self.config = config;
        Ok(())
    }

    fn dynamic(&self) -> LboxDynamic {
        let g = &self.gate;
        LboxDynamic {
            gate: [g.lift_time, g.start_time, g.start_height],
            arrivals: self.arrivals.clone(),
            stop: self.stop.clone(),
            aggregates: self.aggregates().iter().map(|a| a.position).collect(),
        }
    }

    fn restore(&mut self, dynamic: LboxDynamic, engine: &mut Engine) -> Result<()> {
        let [lift_time, start_time, start_height] = dynamic.gate;
        self.gate = GateMotion { lift_time, start_time, start_height, ..self.gate };
        engine.set_body_motion(scene::GATE_BODY, &self.gate)?;
        if dynamic.arrivals.times.len() != dynamic.arrivals.distances.len()
            || dynamic.arrivals.distances != self.arrivals.distances
        {
            return Err(Error::InvalidArgument(
                "L-box state: arrival state is inconsistent".into(),
            ));
        }
        self.arrivals = dynamic.arrivals;
        self.stop = dynamic.stop;
        let expected = self.aggregates().len();
        if dynamic.aggregates.len() != expected {
            return Err(Error::InvalidArgument(format!(
                "state holds {} aggregates, the run {expected}",
                dynamic.aggregates.len()
            )));
        }
        if let Some(stones) = self.stones.as_mut() {
            for (a, p) in stones.aggregates.iter_mut().zip(dynamic.aggregates) {
                a.position = p;
            }
        }
        Ok(())
    }

    /// Bytes that decode but are corrupt must not step on from a state that was never
    /// simulated.
    fn check_restored(&self, engine: &Engine, t: f64, o: &LboxObservation) -> Result<()> {
        let bad = |what: String| Err(Error::InvalidArgument(format!("L-box state: {what}")));
        if !(t.is_finite() && t >= 0.0) {
            return bad(format!("time {t} s is not a time of a run"));
        }
        let engine_time = engine.time();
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
        if !self.stop.is_valid() {
            return bad(format!("rest detector {:?} is not one of a run", self.stop));
        }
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
}

/// What only the L-box offers beyond a generic run.
impl Run<LboxApparatus> {
    /// Builds the run on the half width (`Some(true)`), the full width (`Some(false)`), or
    /// as [`Lbox::new`] chooses (`None`); see [`LboxApparatus::build_on`]. The full width of
    /// a symmetric scene is the reference the half-width saving is measured against.
    pub fn with_domain(config: LboxConfig, half_width: Option<bool>) -> Result<Self> {
        let (apparatus, engine) = LboxApparatus::build_on(config, half_width)?;
        Run::from_parts(apparatus, engine)
    }

    /// Whether the run uses the half-width domain with a symmetry plane.
    pub fn is_half_width(&self) -> bool {
        self.apparatus.half_width
    }

    /// The particle spacing actually simulated (the requested one snapped to the lattice), m.
    pub fn spacing(&self) -> f64 {
        self.apparatus.settings.spacing
    }

    /// Length of the window next to the end wall over which H2 is averaged, m.
    pub fn h2_window(&self) -> f64 {
        self.apparatus.settings.h2_window
    }

    /// The current free-surface profile: mean depth across the (simulated) width against x
    /// in windows of `bin` metres over hopper and channel ([`measure::surface_profile`]).
    pub fn surface_profile(&self, bin: f64) -> Vec<(f64, f64)> {
        let a = &self.apparatus;
        measure::surface_profile(&samples(&self.engine), &a.config.geometry, &a.settings, bin)
    }

    /// Fluid particles lost over the top of the walls so far (of the simulated domain), and
    /// the fraction of the concrete they are.
    pub fn spilled(&self) -> (usize, f64) {
        let count = self.engine.escaped();
        (count, count as f64 / self.engine.initial_fluid_count() as f64)
    }

    /// When the flow was declared at rest (s), if it has been (`lbox::stop`).
    pub fn rest_time(&self) -> Option<f64> {
        self.apparatus.stop.stopped_at()
    }

    /// Changes the inputs of a running simulation (the FMU's inputs); see
    /// [`Apparatus::apply_inputs`]. All or nothing.
    pub fn set_inputs(
        &mut self,
        gate_lift_time: f64,
        yield_stress: f64,
        plastic_viscosity: f64,
    ) -> Result<()> {
        let config =
            LboxConfig { gate_lift_time, yield_stress, plastic_viscosity, ..self.config().clone() };
        self.set_config(config)
    }

    /// Mean height change of each aggregate class since placement, m (settlement report).
    pub fn aggregate_settlement(&self) -> Option<Vec<f64>> {
        let stones = self.apparatus.stones.as_ref()?;
        Some(tracking::mean_height_change(&stones.aggregates, stones.classes.len()))
    }

    /// The aggregates (empty when they are off).
    pub fn aggregates(&self) -> &[Aggregate] {
        self.apparatus.aggregates()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The coarse unknowns of each pressure solve over the first 0.05 s.
    fn coarse_unknowns(config: LboxConfig, half_width: Option<bool>) -> Vec<usize> {
        let (_, mut engine) = LboxApparatus::build_on(config, half_width).unwrap();
        let mut coarse = Vec::new();
        engine
            .advance_while(0.05, |info| {
                coarse.push(info.pressure.coarse_unknowns);
                true
            })
            .unwrap();
        assert!(!coarse.is_empty());
        coarse
    }

    #[test]
    fn the_lbox_solves_its_pressure_on_two_levels_where_it_has_the_aggregates() {
        // The co-simulation spacing's half width has about 1,300 particles: with the
        // engine's aggregates (4 r0, at least 100) it would stay on Jacobi.
        let config = LboxConfig { spacing: 0.0167, ..LboxConfig::default() };
        let coarse = coarse_unknowns(config, Some(true));
        assert!(coarse.iter().all(|&m| m >= COARSE_MIN_AGGREGATES), "{coarse:?}");
        let slice = |spacing| LboxConfig {
            spacing,
            dimension: crate::apparatus::Dimension::Two,
            ..LboxConfig::default()
        };
        let coarse = coarse_unknowns(slice(0.0125), None);
        assert!(coarse.iter().all(|&m| m >= COARSE_MIN_AGGREGATES), "{coarse:?}");
        // The 2D slice at 25 mm sits at the threshold: the level is built while there are
        // enough aggregates, and Jacobi runs alone once the surface has taken some away.
        let coarse = coarse_unknowns(slice(0.025), None);
        assert!(coarse.contains(&0), "{coarse:?}");
        assert!(coarse.iter().all(|&m| m == 0 || m >= COARSE_MIN_AGGREGATES), "{coarse:?}");
    }
}
