//! Saving and restoring the dynamic state of a [`Simulation`] ([`SphState`]), and changing
//! what a master may change mid-run (the rheology, a body's motion). The scene (geometry,
//! walls) is not saved: the owner rebuilds the same scene from its configuration and restores
//! the particles into it.

use super::Simulation;
use crate::persist::{Reader, Writer};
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

// transitional: removed when the L-box state moves to serde. The byte layout of the L-box
// state (`Lbox::save`) is kept: the fields of `SphState` in the order the `Writer` wrote them
// before, with the constant hydrostatic gradient where the per-particle pressure gradient was.

const STATE_TAG: u32 = 0x5350_4831; // "SPH1"

fn write_vectors<const D: usize>(w: &mut Writer, v: &[Vector<D>]) {
    w.u64(v.len() as u64);
    for x in v {
        for d in 0..D {
            w.f64(x[d]);
        }
    }
}

fn read_vectors<const D: usize>(
    r: &mut Reader,
    expected: usize,
    what: &str,
) -> Result<Vec<Vector<D>>> {
    read_vectors_within(r, expected..=expected, what)
}

fn read_vectors_within<const D: usize>(
    r: &mut Reader,
    allowed: std::ops::RangeInclusive<usize>,
    what: &str,
) -> Result<Vec<Vector<D>>> {
    let n = r.u64()? as usize;
    if !allowed.contains(&n) {
        return Err(Error::InvalidArgument(format!(
            "state holds {n} {what}, the scene {} to {}",
            allowed.start(),
            allowed.end()
        )));
    }
    (0..n)
        .map(|_| {
            let mut x = Vector::<D>::zeros();
            for d in 0..D {
                x[d] = r.f64()?;
            }
            Ok(x)
        })
        .collect()
}

impl<const D: usize> Simulation<D> {
    /// Appends [`Simulation::state`] to `w` (transitional: removed when the L-box state moves
    /// to serde).
    pub fn save_state(&self, w: &mut Writer) {
        let s = self.state();
        w.u32(STATE_TAG);
        w.u32(D as u32);
        w.f64(s.time);
        w.u64(s.steps);
        w.f64(s.initial_volume);
        write_vectors(w, &s.positions);
        write_vectors(w, &s.velocities);
        w.f64s(&s.pressures);
        write_vectors(w, &vec![self.hydrostatic_gradient(); s.velocities.len()]);
        w.f64s(&s.viscosities);
        w.u64(s.free_surface.len() as u64);
        for &flag in &s.free_surface {
            w.u8(flag as u8);
        }
        w.u64(s.ids.len() as u64);
        for &id in &s.ids {
            w.u32(id);
        }
        let l = &s.last_step;
        w.u64(l.step);
        for v in [l.time, l.dt, l.max_speed, l.volume_error] {
            w.f64(v);
        }
        w.u64(l.surface_particles as u64);
        for report in [l.viscosity, l.pressure] {
            w.u64(report.iterations as u64);
            w.f64(report.relative_residual);
            w.u8(report.converged as u8);
        }
    }

    /// Restores a state written by [`Simulation::save_state`] through
    /// [`Simulation::restore`] (transitional: removed when the L-box state moves to serde).
    pub fn restore_state(&mut self, r: &mut Reader) -> Result<()> {
        if r.u32()? != STATE_TAG || r.u32()? != D as u32 {
            return Err(Error::InvalidArgument("not an SPH state of this dimension".into()));
        }
        let time = r.f64()?;
        let steps = r.u64()?;
        let initial_volume = r.f64()?;
        let walls = self.particles.positions.len() - self.particles.fluid_count();
        let positions =
            read_vectors_within::<D>(r, walls + 1..=walls + self.scene.fluid_count(), "particles")?;
        let n = positions.len() - walls;
        let velocities = read_vectors::<D>(r, n, "fluid velocities")?;
        let pressures = r.f64s(n)?;
        // The pressure gradient the layout still holds is the constant `rho g`.
        read_vectors::<D>(r, n, "pressure gradients")?;
        let viscosities = r.f64s(n)?;
        let count = r.u64()? as usize;
        if count != n {
            return Err(Error::InvalidArgument(
                "state surface flags do not match the scene".into(),
            ));
        }
        let free_surface =
            (0..count).map(|_| r.u8().map(|b| b != 0)).collect::<Result<Vec<_>>>()?;
        let count = r.u64()? as usize;
        if count != n {
            return Err(Error::InvalidArgument("state ids do not match the scene".into()));
        }
        let ids = (0..count).map(|_| r.u32()).collect::<Result<Vec<_>>>()?;
        let mut last_step = StepInfo { step: r.u64()?, ..StepInfo::default() };
        last_step.time = r.f64()?;
        last_step.dt = r.f64()?;
        last_step.max_speed = r.f64()?;
        last_step.volume_error = r.f64()?;
        last_step.surface_particles = r.u64()? as usize;
        for report in [&mut last_step.viscosity, &mut last_step.pressure] {
            report.iterations = r.u64()? as usize;
            report.relative_residual = r.f64()?;
            report.converged = r.u8()? != 0;
        }
        self.restore(SphState {
            time,
            steps,
            initial_volume,
            positions,
            velocities,
            pressures,
            viscosities,
            free_surface,
            ids,
            last_step,
        })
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
