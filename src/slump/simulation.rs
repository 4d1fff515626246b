//! The slump-flow and J-ring tests as an [`Apparatus`]: the scene of [`super::scene`], the
//! cone that rises, the readings of [`super::measure`] and the L-box's rest rule
//! (`lbox::stop`) on the two diameters and the centre height. [`SlumpFlow`] is its [`Run`].

use crate::apparatus::engine::SceneSource;
use crate::apparatus::{Apparatus, Dimension, Engine, Output, Run, Setting};
use crate::lbox::gate::GateMotion;
use crate::lbox::measure::ArrivalTimes;
use crate::lbox::stop::StopDetector;
use crate::slump::config::{SlumpConfig, SlumpObservation};
use crate::slump::geometry::{CONE_HEIGHT, T500_DIAMETER};
use crate::slump::measure::Reading;
use crate::slump::scene;
use crate::sph::{Params, Scene};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// Simulated time between two measurements, s.
const SAMPLE_INTERVAL: f64 = 0.01;

/// One slump-flow (or J-ring) simulation.
pub type SlumpFlow = Run<SlumpApparatus>;

/// The slump-flow apparatus of one run.
#[derive(Clone)]
pub struct SlumpApparatus {
    config: SlumpConfig,
    reading: Reading,
    cone: GateMotion,
    arrivals: ArrivalTimes,
    stop: StopDetector,
}

/// What a saved slump run keeps beyond its configuration and particles.
#[derive(Serialize, Deserialize)]
pub struct SlumpDynamic {
    /// The cone's current lift segment: lift time, start time, start height (s, s, m).
    pub cone: [f64; 3],
    /// The t500 watch.
    pub arrivals: ArrivalTimes,
    /// The rest detector.
    pub stop: StopDetector,
}

struct SlumpScene<'a> {
    config: &'a SlumpConfig,
    spacing: f64,
}

impl SceneSource for SlumpScene<'_> {
    fn scene<const D: usize>(&self) -> Result<(Scene<D>, Params<D>)> {
        scene::build::<D>(self.config, self.spacing)
    }
}

/// How many times the simulated part the whole sample is.
fn symmetry_factor(config: &SlumpConfig) -> f64 {
    match (config.symmetric, config.dimension) {
        (false, _) => 1.0,
        (true, Dimension::Two) => 2.0,
        (true, Dimension::Three) => 4.0,
    }
}

impl SlumpApparatus {
    /// The spacing actually simulated, m.
    pub fn spacing(&self) -> f64 {
        self.reading.spacing
    }
}

impl Apparatus for SlumpApparatus {
    const NAME: &'static str = "slump-flow";
    const SAMPLE_INTERVAL: f64 = SAMPLE_INTERVAL;
    type Config = SlumpConfig;
    type Observation = SlumpObservation;
    type Dynamic = SlumpDynamic;

    fn settings() -> &'static [Setting<SlumpConfig>] {
        super::tables::SETTINGS
    }

    fn outputs() -> &'static [Output<SlumpObservation>] {
        super::tables::OUTPUTS
    }

    fn validate(config: &SlumpConfig) -> Result<()> {
        config.validate()
    }

    fn end_time(config: &SlumpConfig) -> f64 {
        config.end_time
    }

    fn build(config: SlumpConfig) -> Result<(Self, Engine)> {
        config.validate()?;
        let spacing = scene::effective_spacing(&config);
        let engine = Engine::build(config.dimension, &SlumpScene { config: &config, spacing })?;
        let reading = Reading {
            spacing,
            particle_volume: engine.particle_volume(),
            three_d: config.dimension == Dimension::Three,
            symmetric: config.symmetric,
        };
        let apparatus = SlumpApparatus {
            cone: scene::cone_motion(config.cone_lift_time)?,
            config,
            reading,
            arrivals: ArrivalTimes::new(&[T500_DIAMETER]),
            stop: StopDetector::default(),
        };
        Ok((apparatus, engine))
    }

    fn config(&self) -> &SlumpConfig {
        &self.config
    }

    fn unstarted(time: f64) -> SlumpObservation {
        SlumpObservation { time, t500: -1.0, ..Default::default() }
    }

    fn measure(
        &mut self,
        engine: &Engine,
        time: f64,
        previous: &SlumpObservation,
    ) -> Result<SlumpObservation> {
        let positions = engine.positions_3d();
        let (dx, dy) = self.reading.diameters(&positions);
        // Concrete does not run back: a diameter once reached stays (the tape reads the
        // farthest edge, and a thinning edge at the particle scale must not shrink it).
        let (dx, dy) = (dx.max(previous.diameter_x), dy.max(previous.diameter_y));
        let spread = 0.5 * (dx + dy);
        self.arrivals.observe(time, spread);
        let (step, centre) = self.reading.blocking_step(&positions);
        let lifted = (self.cone.edge_height(time) / CONE_HEIGHT).clamp(0.0, 1.0);
        let stopped = self.stop.observe(time, [dx, dy, centre], lifted >= 1.0 - 1e-9);
        let initial = engine.initial_fluid_count().max(1) as f64;
        Ok(SlumpObservation {
            time,
            spread,
            diameter_x: dx,
            diameter_y: dy,
            t500: self.arrivals.times[0],
            flow_stopped: stopped,
            blocking_step: if self.config.j_ring { step } else { 0.0 },
            centre_height: centre,
            kinetic_energy: symmetry_factor(&self.config) * engine.kinetic_energy(),
            volume_error: engine.last_volume_error(),
            spilled_fraction: engine.escaped() as f64 / initial,
            cone_lift_fraction: lifted,
        })
    }

    fn at_rest(&self, observation: &SlumpObservation) -> bool {
        observation.flow_stopped && self.config.stop_when_at_rest
    }

    fn hold(observation: &mut SlumpObservation, time: f64) {
        observation.time = time;
    }

    /// A new cone lift time continues the lift from the cone's current height; a new
    /// rheology applies from the next step, and a flow declared at rest is watched again.
    fn apply_inputs(
        &mut self,
        engine: &mut Engine,
        config: SlumpConfig,
        time: f64,
        observation: &mut SlumpObservation,
    ) -> Result<()> {
        let fixed = SlumpConfig {
            cone_lift_time: self.config.cone_lift_time,
            yield_stress: self.config.yield_stress,
            plastic_viscosity: self.config.plastic_viscosity,
            ..config.clone()
        };
        if fixed != self.config {
            return Err(Error::InvalidArgument(
                "only the inputs (yield_stress, plastic_viscosity, cone_lift_time) may change \
                 during a run"
                    .into(),
            ));
        }
        let cone = if config.cone_lift_time != self.config.cone_lift_time {
            self.cone.retimed(time, config.cone_lift_time)?
        } else {
            self.cone
        };
        engine.set_rheology(crate::sph::rheology::Rheology::bingham(
            config.plastic_viscosity,
            config.yield_stress,
            config.regularisation,
        ))?;
        engine.set_body_motion(scene::CONE_BODY, &cone)?;
        if (config.yield_stress, config.plastic_viscosity)
            != (self.config.yield_stress, self.config.plastic_viscosity)
        {
            self.stop.rearm();
            observation.flow_stopped = false;
        }
        self.cone = cone;
        self.config = config;
        Ok(())
    }

    fn dynamic(&self) -> SlumpDynamic {
        let c = &self.cone;
        SlumpDynamic {
            cone: [c.lift_time, c.start_time, c.start_height],
            arrivals: self.arrivals.clone(),
            stop: self.stop.clone(),
        }
    }

    fn restore(&mut self, dynamic: SlumpDynamic, engine: &mut Engine) -> Result<()> {
        let [lift_time, start_time, start_height] = dynamic.cone;
        self.cone = GateMotion { lift_time, start_time, start_height, ..self.cone };
        engine.set_body_motion(scene::CONE_BODY, &self.cone)?;
        if dynamic.arrivals.distances != self.arrivals.distances
            || dynamic.arrivals.times.len() != dynamic.arrivals.distances.len()
        {
            return Err(Error::InvalidArgument(
                "slump state: the t500 watch is inconsistent".into(),
            ));
        }
        self.arrivals = dynamic.arrivals;
        self.stop = dynamic.stop;
        Ok(())
    }

    fn check_restored(&self, engine: &Engine, t: f64, o: &SlumpObservation) -> Result<()> {
        let bad = |what: String| Err(Error::InvalidArgument(format!("slump state: {what}")));
        let drift = (engine.time() - t).abs();
        if !(t.is_finite() && t >= 0.0 && drift <= 1e-6) {
            return bad(format!("time {t} s is not the particles' time {} s", engine.time()));
        }
        let c = &self.cone;
        if !(c.lift_time.is_finite()
            && c.lift_time >= 0.0
            && (0.0..=t + 1e-12).contains(&c.start_time)
            && (0.0..=c.opening_height).contains(&c.start_height))
        {
            return bad(format!("cone {c:?} is not a cone of this run"));
        }
        if !self.stop.is_valid() {
            return bad(format!("rest detector {:?} is not one of a run", self.stop));
        }
        let lengths = [o.spread, o.diameter_x, o.diameter_y, o.centre_height, o.kinetic_energy];
        if !(lengths.iter().all(|v| v.is_finite() && *v >= 0.0)
            && o.volume_error.is_finite()
            && o.blocking_step.is_finite()
            && (0.0..=1.0).contains(&o.spilled_fraction)
            && (0.0..=1.0).contains(&o.cone_lift_fraction)
            && (o.time - t).abs() <= 1e-9 * (1.0 + t)
            && (o.t500 == -1.0 || (0.0..=t + 1e-9).contains(&o.t500)))
        {
            return bad("measurements are not finite, or not those of the run's time".into());
        }
        Ok(())
    }
}

/// What only the slump test offers beyond a generic run.
impl Run<SlumpApparatus> {
    /// The particle spacing actually simulated (snapped to fill the cone), m.
    pub fn spacing(&self) -> f64 {
        self.apparatus.spacing()
    }

    /// When the flow was declared at rest (s), if it has been.
    pub fn rest_time(&self) -> Option<f64> {
        self.apparatus.stop.stopped_at()
    }

    /// Changes the inputs of a running simulation (the FMU's inputs). All or nothing.
    pub fn set_inputs(
        &mut self,
        yield_stress: f64,
        plastic_viscosity: f64,
        cone_lift_time: f64,
    ) -> Result<()> {
        let config = SlumpConfig {
            yield_stress,
            plastic_viscosity,
            cone_lift_time,
            ..self.config().clone()
        };
        self.set_config(config)
    }
}
