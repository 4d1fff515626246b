//! Walls and moving rigid bodies as dummy particles (thesis §3.7.7, §7.3).
//!
//! The thesis places four layers of dummy particles outside the walls and imposes (1) p = 0 on
//! the free surface, (2) no penetration through the walls, (3) a Neumann condition on the
//! pressure. Here each wall particle belongs to a [`Body`] with a prescribed [`Motion`]
//! (fixed, or e.g. the L-box gate rising) and a [`WallCondition`] for the tangential stress.
//!
//! Pressure: a wall particle `w` seen from fluid particle `i` carries the Adami et al. (2012)
//! extrapolation `p_w = p_f + rho (g - a_w) . (x_w - x_f)`, evaluated pairwise with `f = i`
//! ([`mirror_pressure`]). In the pressure Poisson equation this is the Neumann condition
//! `dp/dn = rho (g - a_w) . n` of an incompressible fluid at rest relative to the wall, and it
//! keeps the matrix symmetric positive definite; no penetration comes from the wall velocity
//! in the divergence source. [`adami_wall_pressures`] gives the kernel-averaged form of the
//! same extrapolation for output (forces on the gate, plots).
//!
//! Velocity: no-slip uses the Morris et al. (1997) ghost velocity, the fluid velocity
//! extrapolated linearly through zero relative velocity at the wall surface:
//! `v_i - v_w = beta (v_i - v_wall)`, `beta = 1 + d_w / max(d_i, r0/2)`, with `d_w`, `d_i` the
//! distances of the wall and fluid particle from the surface. Free slip drops the wall's
//! viscous coupling. Navier slip, the wall shear stress `tau_w = k (v - v_wall)_t` (k in
//! Pa s/m), is the same ghost extrapolation of the tangential velocity, through zero at the
//! slip length `b = mu / k` behind the surface: `beta = (d_i + d_w) / (d_i + b)`, so that
//! the viscous stress `mu v_t / (d_i + b)` of the linear near-wall profile equals `k u_s` at
//! the surface (b -> 0: no-slip; b -> infinity: free slip). The slip-Poiseuille test checks
//! it against the exact profile, where the force balance fixes the slip velocity. (An
//! earlier form spread `k v` over the wall layer with a smoothed surface delta: it read the
//! velocity ~h inside the fluid, so the slip was 10-20 % off at 20 layers and converged
//! only at first order; before a missing factor 2 was found it was also half as strong.)

use super::Vector;
use std::fmt;
use std::sync::Arc;

/// Tangential condition at a wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WallCondition {
    /// Zero velocity relative to the wall (default).
    NoSlip,
    /// No shear stress.
    FreeSlip,
    /// Wall shear stress `tau_s + k * slip velocity` while the wall slips, and no slip while
    /// the stress stays below `tau_s` (see [`navier_effective_coefficient`]).
    NavierSlip {
        /// Friction coefficient k (Pa s/m).
        coefficient: f64,
        /// Slip yield stress tau_s (Pa): the static part; 0 gives the pure Navier law.
        yield_stress: f64,
    },
}

impl WallCondition {
    /// The Navier law without a static part.
    pub fn navier(coefficient: f64) -> Self {
        WallCondition::NavierSlip { coefficient, yield_stress: 0.0 }
    }
}

/// Slip speed (m/s) below which the slip yield stress is regularised: the analogue of the
/// Papanastasiou exponent for the wall. A stuck wall creeps at most at this speed (the held
/// stress is below `tau_s`, so `u_s = tau / k_eff < SLIP_REGULARISATION_SPEED`).
pub const SLIP_REGULARISATION_SPEED: f64 = 1e-4;

/// Effective Navier coefficient (Pa s/m) of the Bingham slip law `tau_w = tau_s + k u_s`
/// (the wall law of a paste lubrication layer measured by tribometers, Kaplan 2000, Feys et
/// al. 2014) at slip speed `u_s`, regularised like Eq. 3.5:
/// `k_eff = k + tau_s (1 - exp(-u_s / u_0)) / u_s`. For `u_s >> u_0` the stress is
/// `tau_s + k u_s`; as `u_s -> 0`, `k_eff -> k + tau_s / u_0`, the slip length `mu / k_eff`
/// shrinks to nothing and the wall holds like a no-slip wall. Without the static part a plug,
/// whose viscosity is huge, slides on the wall at the stress `k u_s` however high its yield
/// stress, and never comes to rest.
#[inline]
pub fn navier_effective_coefficient(coefficient: f64, yield_stress: f64, slip_speed: f64) -> f64 {
    if yield_stress <= 0.0 {
        return coefficient;
    }
    let u0 = SLIP_REGULARISATION_SPEED;
    let x = slip_speed / u0;
    let static_part = if x < 1e-8 { 1.0 / u0 } else { -(-x).exp_m1() / slip_speed };
    coefficient + yield_stress * static_part
}

/// A displacement (m) and velocity (m/s) as functions of time (s).
pub type MotionFn<const D: usize> = Arc<dyn Fn(f64) -> Vector<D> + Send + Sync>;

/// Prescribed rigid translation of a body.
#[derive(Clone)]
pub enum Motion<const D: usize> {
    /// At rest.
    Fixed,
    /// `x(t) = x0 + displacement(t)`, velocity `velocity(t)`; the two must agree.
    Prescribed {
        /// Displacement from the initial position.
        displacement: MotionFn<D>,
        /// Its time derivative.
        velocity: MotionFn<D>,
    },
}

impl<const D: usize> fmt::Debug for Motion<D> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Motion::Fixed => write!(f, "Fixed"),
            Motion::Prescribed { .. } => write!(f, "Prescribed"),
        }
    }
}

impl<const D: usize> Motion<D> {
    /// Constant `velocity` between `start` and `end` (s), at rest before and after: the linear
    /// gate lift of the L-box.
    pub fn ramp(velocity: Vector<D>, start: f64, end: f64) -> Self {
        let (s, e) = (start, end.max(start));
        Motion::Prescribed {
            displacement: Arc::new(move |t: f64| velocity * (t.clamp(s, e) - s)),
            velocity: Arc::new(
                move |t: f64| {
                    if t >= s && t < e { velocity } else { Vector::<D>::zeros() }
                },
            ),
        }
    }

    /// Travel `distance` (a vector, m) between `start` and `end` (s) with the smooth profile
    /// `(1 - cos(pi s)) / 2`, `s` the fraction of the time elapsed: velocity and displacement
    /// are continuous, so the wall never accelerates impulsively (an impulsive start or stop
    /// of a wall moving into the fluid asks the pressure for an impulse of order
    /// `rho dv r0 / dt`, which the linear [`Motion::ramp`] does at both ends).
    pub fn smooth_ramp(distance: Vector<D>, start: f64, end: f64) -> Self {
        let duration = (end - start).max(1e-12);
        let fraction = move |t: f64| ((t - start) / duration).clamp(0.0, 1.0);
        Motion::Prescribed {
            displacement: Arc::new(move |t: f64| {
                distance * (0.5 * (1.0 - (std::f64::consts::PI * fraction(t)).cos()))
            }),
            velocity: Arc::new(move |t: f64| {
                if t <= start || t >= end {
                    Vector::<D>::zeros()
                } else {
                    distance
                        * (0.5 * std::f64::consts::PI / duration
                            * (std::f64::consts::PI * fraction(t)).sin())
                }
            }),
        }
    }

    /// Whether the body ever moves.
    pub fn is_fixed(&self) -> bool {
        matches!(self, Motion::Fixed)
    }

    /// Displacement at time `t`.
    pub fn displacement(&self, t: f64) -> Vector<D> {
        match self {
            Motion::Fixed => Vector::<D>::zeros(),
            Motion::Prescribed { displacement, .. } => displacement(t),
        }
    }

    /// Velocity at time `t`.
    pub fn velocity(&self, t: f64) -> Vector<D> {
        match self {
            Motion::Fixed => Vector::<D>::zeros(),
            Motion::Prescribed { velocity, .. } => velocity(t),
        }
    }
}

/// A rigid boundary made of wall particles.
#[derive(Debug, Clone)]
pub struct Body<const D: usize> {
    /// Name, for messages.
    pub name: String,
    /// Prescribed motion.
    pub motion: Motion<D>,
    /// Tangential condition.
    pub condition: WallCondition,
}

impl<const D: usize> Body<D> {
    /// A fixed no-slip wall.
    pub fn fixed(name: &str) -> Self {
        Body { name: name.to_string(), motion: Motion::Fixed, condition: WallCondition::NoSlip }
    }
}

/// Adami extrapolation seen pairwise from fluid particle `i`:
/// `p_w = p_i + rho (g - a_w) . (x_w - x_i)` (Pa).
#[inline]
pub fn mirror_pressure<const D: usize>(
    fluid_pressure: f64,
    density: f64,
    gravity_minus_acceleration: &Vector<D>,
    wall_minus_fluid: &Vector<D>,
) -> f64 {
    fluid_pressure + density * gravity_minus_acceleration.dot(wall_minus_fluid)
}

/// Morris ghost-velocity factor `beta = 1 + d_w / max(d_i, r0/2)`.
#[inline]
pub fn no_slip_factor(wall_depth: f64, fluid_distance: f64, spacing: f64) -> f64 {
    1.0 + wall_depth / fluid_distance.max(0.5 * spacing)
}

/// Ghost factor of Navier slip with slip length `b = mu / k`:
/// `beta = (d_i' + d_w) / (d_i' + b)`, `d_i' = max(d_i, r0/2)`; `b = 0` gives
/// [`no_slip_factor`].
#[inline]
pub fn navier_slip_factor(
    wall_depth: f64,
    fluid_distance: f64,
    spacing: f64,
    slip_length: f64,
) -> f64 {
    let d = fluid_distance.max(0.5 * spacing);
    (d + wall_depth) / (d + slip_length)
}

/// Ghost factor of the Bingham slip law `tau_w = tau_s + k u_s` seen by a fluid particle at
/// distance `d_i` from the wall that moves at `speed` tangentially relative to it.
///
/// The wall slip speed comes from the stress balance of the linear near-wall profile that
/// the ghost extrapolation assumes, `mu (u_i - u_s) / d_i = tau_s + k u_s`:
/// `u_s = (mu u_i - d_i tau_s) / (mu + d_i k)`, and 0 (stuck) where that is negative, i.e.
/// where the stress `mu u_i / d_i` the wall would have to hold at no slip is below `tau_s`.
/// Reading the slip from `u_i` directly instead would overestimate it by the shear across
/// `d_i` (10 % in the slip-Poiseuille test). `tau_s = 0` is [`navier_slip_factor`] with
/// `b = mu / k`.
#[inline]
pub fn bingham_slip_factor(
    wall_depth: f64,
    fluid_distance: f64,
    spacing: f64,
    (viscosity, speed): (f64, f64),
    coefficient: f64,
    yield_stress: f64,
) -> f64 {
    let k = if yield_stress > 0.0 {
        let d = fluid_distance.max(0.5 * spacing);
        let slip = if viscosity.is_finite() {
            ((viscosity * speed - d * yield_stress) / (viscosity + d * coefficient)).max(0.0)
        } else {
            speed
        };
        navier_effective_coefficient(coefficient, yield_stress, slip)
    } else {
        coefficient
    };
    navier_slip_factor(wall_depth, fluid_distance, spacing, viscosity / k)
}

/// The Bingham slip factors of one fluid particle's wall pairs, remembered by their inputs.
///
/// [`bingham_slip_factor`] costs two divisions and an `exp_m1`, and a particle near a wall
/// has 10-30 wall pairs, but few distinct factors: the particles of one layer of a flat wall
/// lie at one distance from it to the bit (`offset . n` with an axis normal is one coordinate
/// difference), with one depth, normal and body. Each distinct set of inputs is computed once;
/// a factor is reused only when every input is bitwise the same, so the results are those of
/// calling the function every time.
#[derive(Debug, Default)]
pub struct SlipFactors {
    entries: [([u64; 6], f64); SLIP_ENTRIES],
    len: usize,
    next: usize,
}

/// Distinct factors remembered per particle: the layers of one wall, or of the two walls of
/// an edge, and the last one of a curved wall (each of whose particles has its own normal).
const SLIP_ENTRIES: usize = 4;

impl SlipFactors {
    /// [`bingham_slip_factor`] of these inputs (`spacing` is the same for every call on one
    /// memo: one scene).
    #[inline]
    pub fn factor(
        &mut self,
        wall_depth: f64,
        fluid_distance: f64,
        spacing: f64,
        (viscosity, speed): (f64, f64),
        coefficient: f64,
        yield_stress: f64,
    ) -> f64 {
        let key = [wall_depth, fluid_distance, viscosity, speed, coefficient, yield_stress]
            .map(f64::to_bits);
        // Compared word by word with one branch per entry: `==` on `[u64; 6]` is a call
        // to libc's `bcmp`, which measured 4.8 % of the L-box case on one thread.
        let same = |k: &[u64; 6]| k.iter().zip(&key).fold(0, |acc, (a, b)| acc | (a ^ b)) == 0;
        if let Some((_, beta)) = self.entries[..self.len].iter().find(|(k, _)| same(k)) {
            return *beta;
        }
        let beta = bingham_slip_factor(
            wall_depth,
            fluid_distance,
            spacing,
            (viscosity, speed),
            coefficient,
            yield_stress,
        );
        self.entries[self.next] = (key, beta);
        self.next = (self.next + 1) % SLIP_ENTRIES;
        self.len = (self.len + 1).min(SLIP_ENTRIES);
        beta
    }
}

/// Kernel-averaged Adami pressure of wall particles:
/// `p_w = (sum_f p_f W_wf + rho (g - a_w) . sum_f (x_w - x_f) W_wf) / sum_f W_wf`, or 0
/// for a wall particle with no fluid within the kernel support.
/// `fluid` lists `(p_f, x_w - x_f, W_wf)` for each wall particle.
pub fn adami_wall_pressures<const D: usize>(
    fluid: &[Vec<(f64, Vector<D>, f64)>],
    density: f64,
    gravity_minus_acceleration: &[Vector<D>],
) -> Vec<f64> {
    fluid
        .iter()
        .zip(gravity_minus_acceleration)
        .map(|(pairs, g)| {
            let weight: f64 = pairs.iter().map(|p| p.2).sum();
            if weight <= 0.0 {
                return 0.0;
            }
            let sum: f64 = pairs.iter().map(|(p, r, w)| (p + density * g.dot(r)) * w).sum();
            sum / weight
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mirror_pressure_is_hydrostatic() {
        // A wall particle 0.1 m below a fluid particle at rest carries rho g 0.1 more.
        let g = Vector::<2>::new(0.0, -9.81);
        let p = mirror_pressure(500.0, 1000.0, &g, &Vector::<2>::new(0.0, -0.1));
        assert!((p - (500.0 + 981.0)).abs() < 1e-9);
        // A wall accelerating downward at g feels no hydrostatic pressure (free fall).
        let zero = mirror_pressure(0.0, 1000.0, &(g - g), &Vector::<2>::new(0.0, -0.1));
        assert_eq!(zero, 0.0);
    }

    #[test]
    fn adami_average_reproduces_a_linear_pressure_field() {
        let g = Vector::<2>::new(0.0, -9.81);
        let rho = 1000.0;
        let wall = Vector::<2>::new(0.0, -0.005);
        let fluid: Vec<(f64, Vector<2>, f64)> = (0..5)
            .map(|k| {
                let x = Vector::<2>::new(0.01 * (k as f64 - 2.0), 0.005 + 0.01 * (k % 2) as f64);
                let depth = 0.2 - x[1];
                (rho * 9.81 * depth, wall - x, 1.0 + k as f64)
            })
            .collect();
        let p = adami_wall_pressures(&[fluid], rho, &[g]);
        assert!((p[0] - rho * 9.81 * (0.2 - wall[1])).abs() < 1e-9);
    }

    #[test]
    fn ramp_motion_is_consistent() {
        let m = Motion::<2>::ramp(Vector::<2>::new(0.0, 0.3), 0.0, 0.5);
        assert!((m.displacement(0.25)[1] - 0.075).abs() < 1e-12);
        assert!((m.displacement(2.0)[1] - 0.15).abs() < 1e-12);
        assert_eq!(m.velocity(0.6)[1], 0.0);
        assert_eq!(m.velocity(0.1)[1], 0.3);
        assert!(!m.is_fixed());
    }

    #[test]
    fn smooth_ramp_velocity_is_the_derivative_of_its_displacement() {
        let m = Motion::<2>::smooth_ramp(Vector::<2>::new(0.0, 0.15), 0.1, 0.6);
        for t in [0.0, 0.2, 0.35, 0.5, 0.7] {
            let d = 1e-6;
            let numeric = (m.displacement(t + d) - m.displacement(t - d)) / (2.0 * d);
            assert!((numeric - m.velocity(t)).norm() < 1e-6, "t = {t}");
        }
        assert!((m.displacement(1.0)[1] - 0.15).abs() < 1e-12);
    }

    #[test]
    fn the_slip_yield_stress_holds_a_slow_wall_and_adds_tau_s_to_a_fast_one() {
        let (k, tau_s) = (1.0e4, 500.0);
        assert_eq!(navier_effective_coefficient(k, 0.0, 0.3), k);
        // Stuck: the regularised limit, continuous with the tiny-speed values.
        let stuck = navier_effective_coefficient(k, tau_s, 0.0);
        assert!((stuck - (k + tau_s / SLIP_REGULARISATION_SPEED)).abs() < 1e-9 * stuck);
        let tiny = navier_effective_coefficient(k, tau_s, 1e-14);
        assert!((tiny - stuck).abs() < 1e-6 * stuck);
        // Sliding fast: the stress is tau_s + k u_s.
        let u = 0.5;
        let stress = navier_effective_coefficient(k, tau_s, u) * u;
        assert!((stress - (tau_s + k * u)).abs() < 1e-9 * stress);
        // The stress grows monotonically with the slip speed.
        let mut last = 0.0;
        for i in 1..200 {
            let u = 1e-6 * 1.1f64.powi(i);
            let s = navier_effective_coefficient(k, tau_s, u) * u;
            assert!(s > last);
            last = s;
        }
    }

    #[test]
    fn navier_slip_factor_spans_no_slip_to_free_slip() {
        let no_slip = no_slip_factor(1.5, 0.5, 1.0);
        assert!((navier_slip_factor(1.5, 0.5, 1.0, 0.0) - no_slip).abs() < 1e-12);
        assert!(navier_slip_factor(1.5, 0.5, 1.0, 1e12) < 1e-11);
    }

    #[test]
    fn no_slip_factor_extrapolates_linear_shear() {
        // u = y above a wall at y = 0: fluid at 0.5 r0 (u = 0.5), ghost at -1.5 r0 (u = -1.5):
        // u_i - u_w = 2 = beta u_i with beta = 4.
        assert!((no_slip_factor(1.5, 0.5, 1.0) - 4.0).abs() < 1e-12);
    }
}

/// The state of a body during one step.
#[derive(Debug, Clone, Copy)]
pub struct BodyState<const D: usize> {
    /// Velocity at the start of the step.
    pub velocity_now: Vector<D>,
    /// Velocity at the end of the step.
    pub velocity_next: Vector<D>,
    /// `g - a_w` for the pressure extrapolation.
    pub gravity_minus_acceleration: Vector<D>,
    /// Tangential condition.
    pub condition: WallCondition,
}

/// Wall particles as the solvers see them (wall `w` is global particle `first + w`).
#[derive(Debug, Clone, Copy)]
pub struct Walls<'a, const D: usize> {
    /// Global index of the first wall particle (the fluid count).
    pub first: usize,
    /// Body of each wall particle.
    pub body: &'a [u16],
    /// Unit normal from the wall into the fluid.
    pub normal: &'a [Vector<D>],
    /// Distance behind the wall surface (m).
    pub depth: &'a [f64],
    /// Per-body state.
    pub bodies: &'a [BodyState<D>],
}

impl<const D: usize> Walls<'_, D> {
    /// Local wall index and body state of global particle `j`.
    #[inline]
    pub fn of(&self, j: usize) -> (usize, &BodyState<D>) {
        let w = j - self.first;
        (w, &self.bodies[self.body[w] as usize])
    }
}

/// Closest approach of a fluid particle to a wall surface, in units of r0. A fluid particle
/// at rest sits r0/2 from the surface.
pub const MIN_WALL_DISTANCE: f64 = 0.3;

/// Safeguard against wall penetration, applied after the corrector: a fluid particle whose
/// new position lies closer than `MIN_WALL_DISTANCE r0` to the surface of a neighbouring wall
/// particle it stands in front of (within 0.75 r0 of its normal line) is put back at that distance and loses its velocity component into the wall
/// (an inelastic contact). The pressure solve keeps bulk particles off the walls; this
/// catches the free-surface particles (p = 0, so no pressure can stop them) of a splash or a
/// jet hitting a wall, which would otherwise fly through it.
/// Returns the number of particles corrected.
#[allow(clippy::too_many_arguments)]
pub fn prevent_penetration<const D: usize>(
    list: &super::neighbours::NeighbourList<D>,
    old_positions: &[Vector<D>],
    new_positions: &mut [Vector<D>],
    velocities: &mut [Vector<D>],
    walls: &Walls<'_, D>,
    wall_positions: &[Vector<D>],
    dt: f64,
    spacing: f64,
) -> usize {
    use rayon::prelude::*;
    let limit = MIN_WALL_DISTANCE * spacing;
    new_positions
        .par_iter_mut()
        .zip(velocities.par_iter_mut())
        .enumerate()
        .map(|(i, (x, v))| {
            let mut touched = 0;
            for k in list.wall_pairs(i) {
                let (w, body) = walls.of(list.index[k] as usize);
                let normal = walls.normal[w];
                // Wall particle position at the end of the step (minimum image via the pair).
                let wall_now = old_positions[i] - list.offset[k];
                let wall_next = wall_now + body.velocity_next * dt;
                let _ = wall_positions;
                let relative = *x - wall_next;
                let along = relative.dot(&normal);
                // Only the wall particle the fluid particle stands in front of defines the
                // surface: the plane of a plate's side face does not extend below the plate.
                let beside = (relative - normal * along).norm();
                let distance = along - walls.depth[w];
                if distance < limit && beside < 0.75 * spacing {
                    *x += normal * (limit - distance);
                    let approach = (*v - body.velocity_next).dot(&normal);
                    if approach < 0.0 {
                        *v -= normal * approach;
                    }
                    touched = 1;
                }
            }
            touched
        })
        .sum()
}
