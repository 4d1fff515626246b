//! Saving and restoring the dynamic state of a [`Simulation`], and changing what a master may
//! change mid-run (the rheology, a body's motion). The scene (geometry, walls) is not saved:
//! the owner rebuilds the same scene from its configuration and restores the particles into it.

use super::Simulation;
use crate::persist::{Reader, Writer};
use crate::sph::boundary::Motion;
use crate::sph::rheology::Rheology;
use crate::sph::{StepInfo, Vector};
use crate::{Error, Result};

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
    /// Appends the dynamic state (time, step count, every particle array, the last step's
    /// report except its wall-clock timings) to `w`.
    pub fn save_state(&self, w: &mut Writer) {
        w.u32(STATE_TAG);
        w.u32(D as u32);
        w.f64(self.time);
        w.u64(self.steps);
        w.f64(self.initial_volume);
        write_vectors(w, &self.positions);
        write_vectors(w, &self.velocities);
        w.f64s(&self.pressure);
        write_vectors(w, &self.pressure_gradient);
        w.f64s(&self.viscosity);
        w.u64(self.surface.len() as u64);
        for &s in &self.surface {
            w.u8(s as u8);
        }
        w.u64(self.ids.len() as u64);
        for &id in &self.ids {
            w.u32(id);
        }
        let l = &self.last;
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

    /// Restores a state saved by [`Simulation::save_state`] from a simulation of the same
    /// scene. Counts are checked against this scene (the fluid may have lost particles that
    /// splashed out, `Params::escape`); on error nothing is changed.
    pub fn restore_state(&mut self, r: &mut Reader) -> Result<()> {
        if r.u32()? != STATE_TAG || r.u32()? != D as u32 {
            return Err(Error::InvalidArgument("not an SPH state of this dimension".into()));
        }
        let time = r.f64()?;
        let steps = r.u64()?;
        let initial_volume = r.f64()?;
        let walls = self.positions.len() - self.fluid_count;
        let positions =
            read_vectors_within::<D>(r, walls + 1..=walls + self.scene.fluid_count(), "particles")?;
        let n = positions.len() - walls;
        let velocities = read_vectors::<D>(r, n, "fluid velocities")?;
        let pressure = r.f64s(n)?;
        let pressure_gradient = read_vectors::<D>(r, n, "pressure gradients")?;
        let viscosity = r.f64s(n)?;
        if pressure.len() != n || viscosity.len() != n {
            return Err(Error::InvalidArgument("state arrays do not match the scene".into()));
        }
        let count = r.u64()? as usize;
        if count != n {
            return Err(Error::InvalidArgument(
                "state surface flags do not match the scene".into(),
            ));
        }
        let surface = (0..count).map(|_| r.u8().map(|b| b != 0)).collect::<Result<Vec<_>>>()?;
        let count = r.u64()? as usize;
        if count != n {
            return Err(Error::InvalidArgument("state ids do not match the scene".into()));
        }
        let ids = (0..count).map(|_| r.u32()).collect::<Result<Vec<_>>>()?;
        let mut last = StepInfo { step: r.u64()?, ..StepInfo::default() };
        last.time = r.f64()?;
        last.dt = r.f64()?;
        last.max_speed = r.f64()?;
        last.volume_error = r.f64()?;
        last.surface_particles = r.u64()? as usize;
        for report in [&mut last.viscosity, &mut last.pressure] {
            report.iterations = r.u64()? as usize;
            report.relative_residual = r.f64()?;
            report.converged = r.u8()? != 0;
        }
        if !(time.is_finite()
            && positions.iter().chain(&velocities).all(|x| x.iter().all(|v| v.is_finite())))
        {
            return Err(Error::InvalidArgument("state holds non-finite values".into()));
        }
        self.time = time;
        self.steps = steps;
        self.initial_volume = initial_volume;
        self.positions = positions;
        self.velocities = velocities;
        self.pressure = pressure;
        self.pressure_gradient = pressure_gradient;
        self.viscosity = viscosity;
        self.surface = surface;
        self.ids = ids;
        self.last = last;
        if n != self.fluid_count {
            self.set_fluid_count(n)?;
        }
        Ok(())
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

/// Transitional: the dynamic state as the bytes of [`Simulation::save_state`], until the
/// particle arrays serialise themselves.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SphState<const D: usize>(Vec<u8>);

impl<const D: usize> Simulation<D> {
    /// The dynamic state.
    pub fn state(&self) -> SphState<D> {
        let mut w = Writer::default();
        self.save_state(&mut w);
        SphState(w.0)
    }

    /// Restores [`Simulation::state`].
    pub fn restore(&mut self, state: SphState<D>) -> Result<()> {
        let mut r = Reader::new(&state.0);
        self.restore_state(&mut r)?;
        if !r.is_done() {
            return Err(Error::InvalidArgument("SPH state has trailing bytes".into()));
        }
        Ok(())
    }
}
