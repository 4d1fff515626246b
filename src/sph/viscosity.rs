//! The viscous predictor, integrated implicitly (thesis §3.8.1, Eq. 3.19 with Eq. 3.29).
//!
//! Eq. 3.19 advances `v* = v_n + dt (g + div(tau) / rho)` explicitly, which is stable only for
//! `dt < alpha_2 rho r0^2 / mu` (Eq. 3.26). The Papanastasiou viscosity of a Bingham plug is
//! `eta + m tau_y` (1e5-1e8 Pa s for SCC), so we solve instead
//! `(I - dt/rho L_mu) v* = v_n + dt g` with the viscous operator of Morris et al. (1997),
//! `(L_mu v)_i = -sum_j a_ij mu_ij (v_i - v_j)`, `a_ij` the Shao-Lo weight of `neighbours` and
//! `mu_ij = 2 mu_i mu_j / (mu_i + mu_j)`. It discretises `div(mu grad v)`, which equals the
//! divergence of the deviatoric stress `div(2 mu D)` for incompressible flow with uniform `mu`
//! and for unidirectional shear (channel flows, the test cases); the harmonic mean is the
//! series-resistance average that carries the stress continuously across a plug boundary,
//! where `mu` jumps by orders of magnitude. The matrix is symmetric positive definite for any
//! `mu > 0`, so CG converges and the step is unconditionally stable.
//!
//! The effective viscosity is lagged (Picard): `mu_i = mu(gamma_dot_i)` from the strain rate of
//! `v_n`, `gamma_dot = sqrt(2 D:D)`, `D = (grad v + grad v^T) / 2` with the Bonet-Lok corrected
//! gradient. Walls act through ghost velocities (`boundary`).

use super::boundary::{SlipFactors, WallCondition, Walls, no_slip_factor};
use super::linear_solver::{SolveReport, conjugate_gradient};
use super::neighbours::{NeighbourList, split_lengths};
use super::rheology::Rheology;
use super::{Matrix, Vector};
use rayon::prelude::*;

/// Velocity a wall particle presents to fluid particle `i` in the strain rate at time n; the
/// wall is given by its inward normal and its depth behind the surface, its body by its
/// velocity and wall law.
#[inline]
fn ghost_velocity<const D: usize>(
    vi: &Vector<D>,
    offset: &Vector<D>,
    (normal, depth): (&Vector<D>, f64),
    (wall_velocity, condition): (&Vector<D>, WallCondition),
    spacing: f64,
    viscosity: f64,
    factors: &mut SlipFactors,
) -> Vector<D> {
    match condition {
        WallCondition::NoSlip => {
            let beta = no_slip_factor(depth, offset.dot(normal) - depth, spacing);
            vi - (vi - wall_velocity) * beta
        }
        WallCondition::FreeSlip => *vi,
        WallCondition::NavierSlip { coefficient, yield_stress } => {
            let distance = offset.dot(normal) - depth;
            let slip = vi - wall_velocity;
            let tangential = slip - normal * normal.dot(&slip);
            let beta = factors.factor(
                depth,
                distance,
                spacing,
                (viscosity, tangential.norm()),
                coefficient,
                yield_stress,
            );
            vi - tangential * beta
        }
    }
}

/// Strain-rate magnitude `sqrt(2 D:D)` (1/s) of every fluid particle.
pub fn shear_rates<const D: usize>(
    list: &NeighbourList<D>,
    correction: &[Matrix<D>],
    velocity: &[Vector<D>],
    walls: &Walls<'_, D>,
    volume: f64,
    spacing: f64,
    previous_viscosity: &[f64],
) -> Vec<f64> {
    (0..list.len())
        .into_par_iter()
        .map(|i| {
            let vi = velocity[i];
            let mut grad = Matrix::<D>::zeros();
            let mut factors = SlipFactors::default();
            for k in list.direct_pairs(i) {
                let vj = velocity[list.index[k] as usize];
                grad += (vj - vi) * (list.offset[k] * f64::from(list.gradient[k])).transpose();
            }
            for k in list.image_pairs(i) {
                let vj = list.seen_velocity(k, &velocity[list.index[k] as usize]);
                grad += (vj - vi) * (list.offset[k] * f64::from(list.gradient[k])).transpose();
            }
            for k in list.wall_pairs(i) {
                let (w, body) = walls.of(list.index[k] as usize);
                let ghost = ghost_velocity(
                    &vi,
                    &list.offset[k],
                    (&walls.normal[w], walls.depth[w]),
                    (&body.velocity_now, body.condition),
                    spacing,
                    previous_viscosity.get(i).copied().unwrap_or(f64::INFINITY),
                    &mut factors,
                );
                grad += (ghost - vi) * (list.offset[k] * f64::from(list.gradient[k])).transpose();
            }
            let grad = grad * correction[i].transpose() * volume;
            let strain = (grad + grad.transpose()) * 0.5;
            (2.0 * strain.norm_squared()).sqrt()
        })
        .collect()
}

/// Effective viscosities (Pa s) from the shear rates, capped at `max_viscosity`.
pub fn effective_viscosities(
    rheology: &Rheology,
    shear_rates: &[f64],
    max_viscosity: f64,
) -> Vec<f64> {
    shear_rates.par_iter().map(|&g| rheology.effective_viscosity(g).min(max_viscosity)).collect()
}

/// Everything the implicit viscous solve reads.
pub struct ViscousProblem<'a, const D: usize> {
    /// Neighbourhoods.
    pub list: &'a NeighbourList<D>,
    /// Effective viscosity per fluid particle (Pa s).
    pub viscosity: &'a [f64],
    /// Velocities at time n.
    pub velocity: &'a [Vector<D>],
    /// Walls, with velocities at n+1.
    pub walls: Walls<'a, D>,
    /// Explicit acceleration of each fluid particle (m/s^2): gravity, less the lagged
    /// pressure gradient `grad p_n / rho` of the incremental projection.
    pub acceleration: &'a [Vector<D>],
    /// Density (kg/m^3).
    pub density: f64,
    /// Particle volume V0.
    pub volume: f64,
    /// Spacing r0.
    pub spacing: f64,
    /// Time step.
    pub dt: f64,
}

/// Per-pair wall coupling: scalar no-slip weight and Navier friction weight with its normal.
#[inline]
fn wall_weights<const D: usize>(
    problem: &ViscousProblem<'_, D>,
    i: usize,
    k: usize,
    factors: &mut SlipFactors,
) -> (f64, f64) {
    let list = problem.list;
    let (w, body) = problem.walls.of(list.index[k] as usize);
    let normal = &problem.walls.normal[w];
    match body.condition {
        WallCondition::NoSlip => {
            let distance = list.offset[k].dot(normal) - problem.walls.depth[w];
            let beta = no_slip_factor(problem.walls.depth[w], distance, problem.spacing);
            (f64::from(list.laplacian[k]) * problem.viscosity[i] * beta, 0.0)
        }
        WallCondition::FreeSlip => (0.0, 0.0),
        WallCondition::NavierSlip { coefficient, yield_stress } => {
            let distance = list.offset[k].dot(normal) - problem.walls.depth[w];
            // Picard-lagged like the viscosity: the slip speed of v_n against the wall at n+1.
            let slip = problem.velocity[i] - body.velocity_next;
            let slip_speed = (slip - normal * normal.dot(&slip)).norm();
            let beta = factors.factor(
                problem.walls.depth[w],
                distance,
                problem.spacing,
                (problem.viscosity[i], slip_speed),
                coefficient,
                yield_stress,
            );
            (0.0, f64::from(list.laplacian[k]) * problem.viscosity[i] * beta)
        }
    }
}

/// Solves `(I - dt/rho L_mu) v* = v_n + dt a` for v* (`a` = `acceleration`), returned in `result` (which holds the
/// warm start on entry).
pub fn solve<const D: usize>(
    problem: &ViscousProblem<'_, D>,
    result: &mut [Vector<D>],
    tolerance: f64,
    max_iterations: usize,
) -> SolveReport {
    let list = problem.list;
    let n = list.len();
    let scale = problem.dt / problem.density;
    let mu = problem.viscosity;
    let pair_viscosity = |i: usize, j: usize| 2.0 * mu[i] * mu[j] / (mu[i] + mu[j]);
    // The operator's numbers are fixed for the solve, so they are formed once here and the
    // CG product only streams them: per fluid pair `scale a_ij mu_ij` (a division each,
    // formerly in every iteration), and per particle the wall part folded into one D x D
    // matrix `scale (sum no_slip I + sum friction (I - n n^T))`, which replaces a loop over
    // 20-60 wall pairs with their index lookups and slip laws (an exp each for a slip yield
    // stress). The regrouped sums equal the pairwise ones to round-off.
    let mut first_fluid = Vec::with_capacity(n + 1);
    let mut fluid_pairs = 0;
    for i in 0..n {
        first_fluid.push(fluid_pairs);
        fluid_pairs += list.fluid_pairs(i).len();
    }
    first_fluid.push(fluid_pairs);
    let mut coefficients = vec![0.0; fluid_pairs];
    let mut inverse_diagonal = vec![Vector::<D>::zeros(); n];
    let mut rhs = vec![Vector::<D>::zeros(); n];
    let mut wall_operator = vec![Matrix::<D>::zeros(); n];
    // Per particle, in one pass that writes each array in place: its row of coefficients,
    // the Jacobi preconditioner, the right-hand side with the walls' known velocities, and
    // the wall operator.
    let lengths: Vec<usize> = first_fluid.windows(2).map(|w| w[1] - w[0]).collect();
    split_lengths(&mut coefficients, &lengths)
        .into_par_iter()
        .zip(inverse_diagonal.par_iter_mut())
        .zip(rhs.par_iter_mut())
        .zip(wall_operator.par_iter_mut())
        .enumerate()
        .for_each(|(i, (((row, inverse), rhs), operator))| {
            let mut diagonal = Vector::<D>::repeat(1.0);
            for (k, weight) in list.fluid_pairs(i).zip(row.iter_mut()) {
                *weight = scale
                    * f64::from(list.laplacian[k])
                    * pair_viscosity(i, list.index[k] as usize);
                if list.is_self_image(i, k) {
                    // `v_i - R v_i` has only the components normal to its planes, twice.
                    for axis in list.mirrors.flipped_axes(list.image[k]) {
                        diagonal[axis] += 2.0 * *weight;
                    }
                } else {
                    diagonal += Vector::<D>::repeat(*weight);
                }
            }
            *rhs = problem.velocity[i] + problem.acceleration[i] * problem.dt;
            let mut no_slip_sum = 0.0;
            let mut factors = SlipFactors::default();
            for k in list.wall_pairs(i) {
                // The wall weights depend on v_n only (the slip law is lagged).
                let (no_slip, friction) = wall_weights(problem, i, k, &mut factors);
                let (w, body) = problem.walls.of(list.index[k] as usize);
                let normal = problem.walls.normal[w];
                let wall_velocity = body.velocity_next;
                no_slip_sum += no_slip;
                *rhs += wall_velocity * (scale * no_slip);
                if friction > 0.0 {
                    let tangential = wall_velocity - normal * normal.dot(&wall_velocity);
                    *rhs += tangential * (scale * friction);
                    *operator += (Matrix::<D>::identity() - normal * normal.transpose())
                        * (scale * friction);
                }
            }
            *operator += Matrix::<D>::identity() * (scale * no_slip_sum);
            for d in 0..D {
                diagonal[d] += operator[(d, d)];
            }
            *inverse = diagonal.map(|d| 1.0 / d);
        });
    let apply = |i: usize, v: &[Vector<D>]| {
        let vi = v[i];
        let direct = list.direct_pairs(i);
        let row = &coefficients[first_fluid[i]..first_fluid[i + 1]];
        // The direct pairs first, without a per-pair image test (the hottest loop of the
        // viscous stage, 12-13 passes a step), then the images in the order of the list.
        let (direct_row, image_row) = row.split_at(direct.len());
        let mut sum = vi + wall_operator[i] * vi;
        for (&c, &j) in direct_row.iter().zip(&list.index[direct]) {
            sum += (vi - v[j as usize]) * c;
        }
        for (&c, k) in image_row.iter().zip(list.image_pairs(i)) {
            let vj = list.seen_velocity(k, &v[list.index[k] as usize]);
            sum += (vi - vj) * c;
        }
        sum
    };
    conjugate_gradient(apply, &inverse_diagonal, &rhs, result, tolerance, max_iterations)
}
