//! The SPH engine of an apparatus in whichever dimension its configuration asks for: the one
//! place where a 2D and a 3D [`Simulation`] are told apart, so an apparatus is written once
//! and runs in both.

use super::Dimension;
use crate::Result;
use crate::sph::rheology::Rheology;
use crate::sph::simulation::SphState;
use crate::sph::{Motion, Params, Scene, Simulation, StepInfo, Vector};
use serde::{Deserialize, Serialize};

/// A simulation in 2D or 3D.
#[derive(Clone)]
pub enum Engine {
    /// The vertical mid-plane slice.
    Two(Box<Simulation<2>>),
    /// The full apparatus.
    Three(Box<Simulation<3>>),
}

/// The dynamic state of an [`Engine`] (the particles; the scene is rebuilt from the
/// configuration).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum EngineState {
    /// Of a 2D engine.
    Two(SphState<2>),
    /// Of a 3D engine.
    Three(SphState<3>),
}

/// Runs `$body` with `$s` bound to the simulation of either dimension.
macro_rules! on_engine {
    ($engine:expr, $s:ident => $body:expr) => {
        match $engine {
            Engine::Two($s) => $body,
            Engine::Three($s) => $body,
        }
    };
}

/// What builds an apparatus's scene in either dimension.
pub trait SceneSource {
    /// The scene and solver parameters in `D` dimensions.
    fn scene<const D: usize>(&self) -> Result<(Scene<D>, Params<D>)>;
}

/// A prescribed motion of a moving part (gate, cone), in either dimension.
pub trait MotionSource {
    /// The motion in `D` dimensions.
    fn motion<const D: usize>(&self) -> Motion<D>;
}

/// A D-dimensional vector in the apparatus's 3D coordinates: the 2D slice keeps x and z,
/// with y = 0.
pub fn to_3d<const D: usize>(v: &Vector<D>) -> [f64; 3] {
    if D == 3 { [v[0], v[1], v[2]] } else { [v[0], 0.0, v[D - 1]] }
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

fn particle_volume<const D: usize>(sim: &Simulation<D>) -> f64 {
    sim.scene().spacing.powi(D as i32)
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

impl Engine {
    /// The engine of `source`'s scene in `dimension`.
    pub fn build(dimension: Dimension, source: &impl SceneSource) -> Result<Self> {
        Ok(match dimension {
            Dimension::Two => {
                let (scene, params) = source.scene::<2>()?;
                Engine::Two(Box::new(Simulation::new(scene, params)?))
            }
            Dimension::Three => {
                let (scene, params) = source.scene::<3>()?;
                Engine::Three(Box::new(Simulation::new(scene, params)?))
            }
        })
    }

    /// The dimension it runs in.
    pub fn dimension(&self) -> Dimension {
        match self {
            Engine::Two(_) => Dimension::Two,
            Engine::Three(_) => Dimension::Three,
        }
    }

    /// The 3D simulation, if it is one (what tracks the coarse aggregates).
    pub fn as_3d(&self) -> Option<&Simulation<3>> {
        match self {
            Engine::Three(s) => Some(s),
            Engine::Two(_) => None,
        }
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        on_engine!(self, s => s.time())
    }

    /// Fluid particles simulated now.
    pub fn fluid_count(&self) -> usize {
        on_engine!(self, s => s.fluid_count())
    }

    /// Fluid particles of the scene at the start (before any splashed out).
    pub fn initial_fluid_count(&self) -> usize {
        on_engine!(self, s => s.scene().fluid_count())
    }

    /// Fluid particles removed because they splashed out over a wall top.
    pub fn escaped(&self) -> usize {
        on_engine!(self, s => s.escaped())
    }

    /// Volume of one particle, m^3 (m^2 in 2D): `r0^D`.
    pub fn particle_volume(&self) -> f64 {
        on_engine!(self, s => particle_volume(s))
    }

    /// Fluid positions in 3D coordinates (engine order, which changes between steps).
    pub fn positions_3d(&self) -> Vec<[f64; 3]> {
        on_engine!(self, s => s.positions().iter().map(to_3d).collect())
    }

    /// The fluid particles now, in 3D coordinates (engine order).
    pub fn particles(&self) -> Vec<ParticleState> {
        on_engine!(self, s => particle_states(s))
    }

    /// Kinetic energy of the simulated fluid, J (J/m in 2D).
    pub fn kinetic_energy(&self) -> f64 {
        on_engine!(self, s => s.kinetic_energy())
    }

    /// The engine's work so far (steps, CG iterations, stage times).
    pub fn work(&self) -> crate::sph::Work {
        on_engine!(self, s => *s.work())
    }

    /// Relative change of fluid volume since the start, as the last step measured it
    /// ([`Simulation::last_volume_error`]: one step behind, at no cost).
    pub fn last_volume_error(&self) -> f64 {
        on_engine!(self, s => s.last_volume_error())
    }

    /// Steps to `end` while `keep_going` says so ([`Simulation::advance_while`]).
    pub fn advance_while(
        &mut self,
        end: f64,
        keep_going: impl FnMut(&StepInfo) -> bool,
    ) -> Result<bool> {
        on_engine!(self, s => s.advance_while(end, keep_going))
    }

    /// Replaces the fluid's rheology from the next step on.
    pub fn set_rheology(&mut self, rheology: Rheology) -> Result<()> {
        on_engine!(self, s => s.set_rheology(rheology))
    }

    /// Replaces the prescribed motion of body `body` from the next step on.
    pub fn set_body_motion(&mut self, body: usize, source: &impl MotionSource) -> Result<()> {
        match self {
            Engine::Two(s) => s.set_body_motion(body, source.motion::<2>()),
            Engine::Three(s) => s.set_body_motion(body, source.motion::<3>()),
        }
    }

    /// The dynamic state, for a saved run.
    pub fn state(&self) -> EngineState {
        match self {
            Engine::Two(s) => EngineState::Two(s.state()),
            Engine::Three(s) => EngineState::Three(s.state()),
        }
    }

    /// Puts back a state of [`Engine::state`] from an engine of the same scene; on error
    /// nothing is changed.
    pub fn restore(&mut self, state: EngineState) -> Result<()> {
        match (self, state) {
            (Engine::Two(s), EngineState::Two(state)) => s.restore(state),
            (Engine::Three(s), EngineState::Three(state)) => s.restore(state),
            (engine, _) => Err(crate::Error::InvalidArgument(format!(
                "the state is of another dimension than this {} run",
                engine.dimension()
            ))),
        }
    }
}
