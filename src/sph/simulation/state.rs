//! Saving and restoring the dynamic state of a [`Simulation`] ([`SphState`]), and changing
//! what a master may change mid-run (the rheology, a body's motion). The scene (geometry,
//! walls) is not saved: the owner rebuilds the same scene from its configuration and restores
//! the particles into it.

use super::Simulation;
use crate::sph::boundary::Motion;
use crate::sph::particles::FluidParticles;
use crate::sph::rheology::Rheology;
use crate::sph::{StepInfo, Timings, Vector};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// The dynamic state of a [`Simulation`]: what changes as it runs, and nothing its scene and
/// parameters determine. Restored with [`Simulation::restore`] into a simulation of the same
/// scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SphState<const D: usize> {
    /// Simulated time (s).
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// Fluid volume at t = 0 (the reference of the volume error).
    pub initial_volume: f64,
    /// Fluid positions, then wall positions (m), in the simulation's (cell-sorted) order.
    pub positions: Vec<Vector<D>>,
    /// Fluid velocities (m/s).
    pub velocities: Vec<Vector<D>>,
    /// Fluid pressures of the last step (Pa), the next solve's warm start.
    pub pressures: Vec<f64>,
    /// Effective viscosities of the last step (Pa s), the next step's Picard iterate.
    pub viscosities: Vec<f64>,
    /// Free-surface flags of the last step.
    pub free_surface: Vec<bool>,
    /// Original (scene) index of each fluid particle.
    pub ids: Vec<u32>,
    /// The last step's report, without its wall-clock timings.
    pub last_step: StepInfo,
}

impl<const D: usize> Simulation<D> {
    /// The dynamic state: time, step count, every particle array, the last step's report
    /// except its wall-clock timings.
    pub fn state(&self) -> SphState<D> {
        let fluid = &self.particles.fluid;
        SphState {
            time: self.time,
            steps: self.steps,
            initial_volume: self.initial_volume,
            positions: self.particles.positions.clone(),
            velocities: fluid.velocities.clone(),
            pressures: fluid.pressure.clone(),
            viscosities: fluid.viscosity.clone(),
            free_surface: fluid.surface.clone(),
            ids: fluid.ids.clone(),
            last_step: StepInfo { timings: Timings::default(), ..self.last },
        }
    }

    /// Restores a state taken by [`Simulation::state`] from a simulation of the same scene.
    /// Counts are checked against this scene (the fluid may have lost particles that splashed
    /// out, `Params::escape`), and times, positions and velocities must be finite; on error
    /// nothing is changed.
    pub fn restore(&mut self, state: SphState<D>) -> Result<()> {
        let n = self.check_state(&state)?;
        let fluid = FluidParticles {
            velocities: state.velocities,
            pressure: state.pressures,
            viscosity: state.viscosities,
            surface: state.free_surface,
            ids: state.ids,
        };
        let particles = self.particles.with_fluid(state.positions, fluid);
        // The fixed walls' global indices move with the fluid count.
        let fixed_grid = if n != self.particles.fluid_count() {
            Some(self.fixed_wall_grid(&particles)?)
        } else {
            None
        };
        self.time = state.time;
        self.steps = state.steps;
        self.initial_volume = state.initial_volume;
        self.particles = particles;
        if let Some(grid) = fixed_grid {
            self.fixed_grid = grid;
        }
        self.last = StepInfo { timings: Timings::default(), ..state.last_step };
        Ok(())
    }

    /// Checks `state` against this simulation's scene; returns its fluid count.
    fn check_state(&self, state: &SphState<D>) -> Result<usize> {
        let walls = self.particles.positions.len() - self.particles.fluid_count();
        let scene_fluid = self.scene.fluid_count();
        let total = state.positions.len();
        if !(walls + 1..=walls + scene_fluid).contains(&total) {
            return Err(Error::InvalidArgument(format!(
                "state holds {total} particles, the scene {} to {}",
                walls + 1,
                walls + scene_fluid
            )));
        }
        let n = total - walls;
        for (what, len) in [
            ("fluid velocities", state.velocities.len()),
            ("pressures", state.pressures.len()),
            ("viscosities", state.viscosities.len()),
            ("free-surface flags", state.free_surface.len()),
            ("ids", state.ids.len()),
        ] {
            if len != n {
                return Err(Error::InvalidArgument(format!(
                    "state holds {len} {what} for {n} fluid particles"
                )));
            }
        }
        if let Some(id) = state.ids.iter().find(|&&id| id as usize >= scene_fluid) {
            return Err(Error::InvalidArgument(format!(
                "state holds fluid particle {id}, the scene {scene_fluid}"
            )));
        }
        let finite = |x: &Vector<D>| x.iter().all(|v| v.is_finite());
        if !(state.time.is_finite()
            && state.initial_volume.is_finite()
            && state.positions.iter().chain(&state.velocities).all(finite))
        {
            return Err(Error::InvalidArgument("state holds non-finite values".into()));
        }
        Ok(n)
    }

    /// Replaces the fluid's rheology from the next step on (an FMU input changed).
    pub fn set_rheology(&mut self, rheology: Rheology) -> Result<()> {
        rheology.validate()?;
        self.scene.fluid.rheology = rheology;
        Ok(())
    }

    /// Replaces the prescribed motion of body `body` from the next step on. The new motion
    /// should continue the old one at the current time (no jump in position).
    pub fn set_body_motion(&mut self, body: usize, motion: Motion<D>) -> Result<()> {
        let count = self.scene.bodies.len();
        let b = self.scene.bodies.get_mut(body).ok_or_else(|| {
            Error::InvalidArgument(format!("body {body} does not exist ({count} bodies)"))
        })?;
        if b.motion.is_fixed() != motion.is_fixed() {
            return Err(Error::InvalidArgument(
                "a body cannot switch between fixed and moving: the wall arrays are sorted by it"
                    .into(),
            ));
        }
        b.motion = motion;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use crate::sph::scene::{Fluid, cases};
    use crate::sph::{Params, Simulation};

    fn tank() -> Simulation<2> {
        let scene = cases::hydrostatic_tank::<2>(0.1, 0.06, 0.01, Fluid::water()).unwrap();
        Simulation::new(scene, Params::default()).unwrap()
    }

    #[test]
    fn a_restored_state_continues_bit_for_bit() {
        let mut run = tank();
        run.advance_to(0.02, |_| {}).unwrap();
        let state = run.state();
        // Through serde and back: the state is plain data.
        let json = serde_json::to_string(&state).unwrap();
        let parsed: super::SphState<2> = serde_json::from_str(&json).unwrap();
        assert_eq!(parsed.ids, state.ids);
        let mut copy = tank();
        copy.restore(state.clone()).unwrap();
        assert_eq!(copy.state(), state);
        run.advance_to(0.03, |_| {}).unwrap();
        copy.advance_to(0.03, |_| {}).unwrap();
        assert_eq!(run.positions(), copy.positions());
        assert_eq!(run.pressures(), copy.pressures());
    }

    #[test]
    fn a_bad_state_is_refused_and_changes_nothing() {
        let mut run = tank();
        run.advance_to(0.01, |_| {}).unwrap();
        let before = run.state();
        let mut bad = before.clone();
        bad.velocities.pop();
        assert!(run.restore(bad).is_err());
        let mut bad = before.clone();
        bad.positions[0][0] = f64::NAN;
        assert!(run.restore(bad).is_err());
        let mut bad = before.clone();
        bad.positions.truncate(before.positions.len() - before.ids.len());
        assert!(run.restore(bad).is_err());
        let mut bad = before.clone();
        bad.ids[0] = u32::MAX;
        assert!(run.restore(bad).is_err());
        assert_eq!(run.state(), before);
    }
}
