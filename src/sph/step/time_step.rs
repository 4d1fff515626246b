//! The time step of a step: the CFL and body-force limits (`sph::timestep`), landing on a
//! requested end time.

use crate::sph::boundary::BodyState;
use crate::sph::neighbours::NeighbourList;
use crate::sph::{Simulation, Vector, timestep};
use crate::{Error, Result};
use rayon::prelude::*;

/// The step chosen, and what it was chosen from.
pub(super) struct StepSize<const D: usize> {
    /// The step (s).
    pub dt: f64,
    /// Largest fluid speed at the start of the step (m/s).
    pub max_fluid_speed: f64,
    /// The bodies' states over `[t, t + dt]`.
    pub bodies: Vec<BodyState<D>>,
}

impl<const D: usize> Simulation<D> {
    /// The step from the CFL and body-force limits, at most `max_dt` (s); an end time is
    /// reached by splitting the remainder evenly, never with a sliver of a step (the pressure
    /// source scales with 1/dt). A step below `Params::min_dt` is an error.
    pub(super) fn time_step(&self, list: &NeighbourList<D>, max_dt: f64) -> Result<StepSize<D>> {
        let mut speeds = self.step_speeds(list);
        let max_fluid_speed = speeds.interacting.max(speeds.free);
        let max_wall_speed = self
            .scene
            .bodies
            .iter()
            .map(|b| {
                b.motion.velocity(self.time).norm().max(b.motion.velocity(self.time + 1e-9).norm())
            })
            .fold(0.0, f64::max);
        let limits = timestep::Limits {
            cfl: self.params.cfl,
            force_number: self.params.force_number,
            max_dt: self.params.max_dt,
        };
        speeds.interacting = speeds.interacting.max(max_wall_speed);
        let mut dt = timestep::choose(
            &limits,
            self.scene.spacing,
            self.kernel.h,
            self.kernel.support(),
            speeds,
            self.params.gravity.norm(),
        );
        if max_dt < 2.0 * dt {
            dt = max_dt / (max_dt / dt - 1e-9).ceil().max(1.0);
        }
        if dt.is_nan() || dt < self.params.min_dt {
            return Err(Error::NotConverged(format!(
                "time step {dt:e} s fell below the minimum {:e} s at t = {:.6} s (maximum speed \
                 {max_fluid_speed:.3e} m/s): the flow is unstable",
                self.params.min_dt, self.time
            )));
        }
        Ok(StepSize { dt, max_fluid_speed, bodies: self.body_states(dt) })
    }

    /// The fastest interacting and free-flying fluid particles ([`timestep::Speeds`]).
    ///
    /// Free flight: no neighbour within the support. A particle whose only neighbours are
    /// wall particles also flies freely along the walls: the walls' kernel sums do not change
    /// as it slides along every wall surface it sees, so the CFL condition applies to its
    /// speed across them only (the largest `|(v - v_body) . n|` over its wall neighbours), and
    /// its speed to the free-flight distance. On one flat wall that is its speed across it; in
    /// the edge where two walls meet, its speed across either (water skating up the edge has
    /// none). This is the spray that skates up a wall and up the corner's edge after a corner
    /// jet (docs/BENCHMARKS.md); a particle heading into a corner, or past the end of a plate,
    /// approaches the wall particles there and is stepped by the CFL condition.
    fn step_speeds(&self, list: &NeighbourList<D>) -> timestep::Speeds {
        if !self.params.free_flight_step {
            let max = self
                .particles
                .fluid
                .velocities
                .par_iter()
                .map(|v| v.norm())
                .reduce(|| 0.0, f64::max);
            return timestep::Speeds { interacting: max, free: 0.0 };
        }
        // Only a water-like particle qualifies: its viscous number at its own CFL step,
        // `mu dt / (rho r0^2)`, below 1e-3. A viscous or yield-stress particle alone on a
        // floor (the tip of an L-box flow) is braked by the wall, and that braking needs the
        // CFL step: without this restriction the 3D L-box's t400 at 16.7 mm moved by 4 %
        // (docs/BENCHMARKS.md).
        let spacing = self.scene.spacing;
        let rho_r0 = self.scene.fluid.density * spacing;
        let cfl = self.params.cfl;
        let inviscid =
            |i: usize, speed: f64| self.particles.fluid.viscosity[i] * cfl < 1e-3 * rho_r0 * speed;
        let first = self.particles.fluid_count();
        let walls = &self.particles.walls;
        let body_velocity: Vec<Vector<D>> =
            self.scene.bodies.iter().map(|b| b.motion.velocity(self.time)).collect();
        let (interacting, free) = self
            .particles
            .fluid
            .velocities
            .par_iter()
            .enumerate()
            .map(|(i, v)| {
                let speed = v.norm();
                if !list.fluid_pairs(i).is_empty() || !inviscid(i, speed) {
                    return (speed, 0.0);
                }
                let pairs = list.wall_pairs(i);
                if pairs.is_empty() {
                    return (0.0, speed);
                }
                // Its speed across the walls: the largest approach to any wall particle's
                // surface, relative to that particle's body.
                let across = list.index[pairs]
                    .iter()
                    .map(|&j| {
                        let w = j as usize - first;
                        (v - body_velocity[walls.body[w] as usize]).dot(&walls.normal[w]).abs()
                    })
                    .fold(0.0, f64::max);
                (across, speed)
            })
            .reduce(|| (0.0, 0.0), |a, b| (a.0.max(b.0), a.1.max(b.1)));
        timestep::Speeds { interacting, free }
    }
}
