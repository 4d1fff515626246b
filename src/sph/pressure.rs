//! The pressure Poisson equation of the projection step (thesis §3.8.2, Eqs. 3.21-3.24).
//!
//! Eq. 3.23, `lap p = (rho / dt) div v*`, is discretised with the Laplacian of Cummins & Rudman
//! and Shao & Lo (2003), `(lap p)_i = sum_j V_j 2 (p_i - p_j) r_ij . grad W_ij / (r_ij^2 + 0.01 h^2)`,
//! which needs only first kernel derivatives and gives a symmetric positive definite matrix.
//! The divergence `div v*_i = sum_j V_j (v*_j - v*_i) . grad W_ij` uses the plain kernel
//! gradient, not the corrected one of Eq. 3.27 (see `divergence_and_first_moment`). Because an approximate projection never removes the
//! divergence exactly, particle volumes drift; the source is blended with a density-invariance
//! term (Asai et al. 2012), `+ gamma rho (theta0 - theta_i) / (theta0 dt t_r)` (`theta` the
//! kernel number density), which feeds the accumulated compression or expansion back into the
//! pressure. The step uses Asai et al.'s `t_r = dt` (`PressureProblem::relaxation_time`), so the
//! velocity correction grows like `1/dt`; since a larger velocity shrinks the CFL step, a
//! compressed pair of particles can run away (measured: the slow Bingham slump blew up within
//! a few steps). A `t_r = max(dt, c_f sqrt(h / |g|))`, the step of a fluid at rest, would bound
//! the correction per unit time; it is not what the step passes (changing it changes every
//! result). In the free-surface region only compression is fed back: there the number
//! density is low because the support is truncated, not because the fluid expanded, and
//! correcting it would glue the surface layer to the bulk.
//!
//! The Shao-Lo Laplacian is exact for linear fields only where the support is complete. One
//! or two layers below the free surface it is not, and a hydrostatic column then gets a
//! pressure that bends away from `rho g depth` (the surface layer is pushed up). We therefore
//! solve with the first-order consistent Laplacian
//! `(lap p)_i = sum_j a_ij (p_j - p_i - (x_j - x_i) . G_i)` (Schwaiger 2008; Fatehi & Manzari
//! 2011), whose extra term vanishes for a complete support, with the gradient `G_i` taken as
//! the hydrostatic `rho g` (a deferred correction that keeps the matrix symmetric). Using the
//! previous step's gradient instead was measured to feed back on itself in slow viscous flows
//! (a Bingham slump failed at t = 0.85 s instead of 2.0 s).
//!
//! Free-surface particles are Dirichlet rows (p = 0, §7.3 condition 1). Walls enter through the
//! pairwise Adami mirror (see `boundary`): the term `p_i - p_w = -rho (g - a_w) . (x_w - x_i)` is
//! known and moves to the right-hand side (the Neumann condition, §7.3 condition 3), and the
//! wall velocity `v_wall + (g - a_w) dt` in the divergence enforces no penetration
//! (condition 2); only its normal component enters. A fluid without any free surface (the periodic channel) has a pure Neumann
//! problem: its right-hand side is projected onto zero mean and the pressure is returned with
//! zero mean. The system is solved by CG warm-started from the previous step's pressure,
//! preconditioned by Jacobi plus, on a deep fluid, the coarse level of [`super::coarse`].

use super::boundary::{Walls, mirror_pressure};
use super::coarse::CoarseLevel;
use super::linear_solver::{
    Rows, SolveReport, conjugate_gradient, sum_over, two_level_conjugate_gradient,
};
use super::neighbours::NeighbourList;
use super::{Matrix, Vector};
use rayon::prelude::*;

/// Everything the pressure solve reads.
pub struct PressureProblem<'a, const D: usize> {
    /// Neighbourhoods of the fluid particles.
    pub list: &'a NeighbourList<D>,
    /// Kernel number density of each fluid particle.
    pub number_density: &'a [f64],
    /// Number density of a complete neighbourhood at rest.
    pub reference_number_density: f64,
    /// Free-surface flags (Dirichlet rows).
    pub surface: &'a [bool],
    /// Free-surface region (surface particles and their neighbours).
    pub surface_region: &'a [bool],
    /// Intermediate velocities v* of the fluid.
    pub velocity: &'a [Vector<D>],
    /// Wall particles.
    pub walls: Walls<'a, D>,
    /// Fluid density rho (kg/m^3).
    pub density: f64,
    /// Particle volume V0 = r0^D.
    pub volume: f64,
    /// Time step (s).
    pub dt: f64,
    /// Density-invariance weight gamma.
    pub density_invariance: f64,
    /// Time scale `t_r` of the density-invariance feedback (s); the step passes `dt`.
    pub relaxation_time: f64,
    /// Gradient `G` of the deferred Laplacian correction, the same at every particle: the
    /// hydrostatic `rho g` (Pa/m).
    pub deferred_gradient: Vector<D>,
    /// What is solved for.
    pub mode: PressureMode,
    /// Positions of the fluid particles (for the coarse level's aggregates).
    pub positions: &'a [Vector<D>],
    /// Width of the coarse level's aggregates (m); `None`: Jacobi only.
    pub coarse_width: Option<f64>,
    /// Fewest aggregates for which the coarse level is built.
    pub coarse_min_aggregates: usize,
}

/// The two Poisson problems of a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PressureMode {
    /// The pressure of the projection: source `rho/dt div v*` (plus the density-invariance
    /// term when `density_invariance > 0`), walls through the hydrostatic Adami mirror, free
    /// surface p = 0, negative pressures clamped.
    Projection,
    /// The density-invariance potential `q` alone: source
    /// `-gamma rho (theta0 - theta)/(theta0 dt t_r)`, homogeneous Neumann walls, `q = 0` on the
    /// free surface, not clamped (an expanded bulk region is pulled together). Its gradient
    /// displaces the particles (`displacement`) without entering their velocity.
    DensityCorrection,
}

/// Divergence of v* at fluid particle `i` (1/s), and the first moment of its Laplacian
/// weights `-sum_k a_k r_k` (over every pair, walls included), in one pass over its pairs.
///
/// The plain kernel gradient: the corrected one couples the tangential velocity of a surge
/// tip into its divergence through B's off-diagonal terms and makes the tip unstable
/// (measured in the dam break). The plain form is exact for uniform flow, which is what
/// matters for the source. The offsets enter as they are, not through a product with an
/// identity B, whose multiplications by 0 the compiler may not drop.
fn divergence_and_first_moment<const D: usize>(
    problem: &PressureProblem<'_, D>,
    i: usize,
) -> (f64, Vector<D>) {
    let list = problem.list;
    let walls = &problem.walls;
    let vi = problem.velocity[i];
    let mut divergence = 0.0;
    let mut first_moment = Vector::<D>::zeros();
    for k in list.direct_pairs(i) {
        let vj = problem.velocity[list.index[k] as usize];
        divergence += (vj - vi).dot(&list.offset[k]) * f64::from(list.gradient[k]);
        first_moment -= list.offset[k] * f64::from(list.laplacian[k]);
    }
    for k in list.image_pairs(i) {
        let vj = list.seen_velocity(k, &problem.velocity[list.index[k] as usize]);
        divergence += (vj - vi).dot(&list.offset[k]) * f64::from(list.gradient[k]);
        first_moment -= list.offset[k] * f64::from(list.laplacian[k]);
    }
    for k in list.wall_pairs(i) {
        let (w, body) = walls.of(list.index[k] as usize);
        let normal = walls.normal[w];
        let wall_velocity = body.velocity_next + body.gravity_minus_acceleration * problem.dt;
        // Only the normal relative velocity compresses the fluid against a wall; the
        // tangential part would leak in through the off-diagonal terms of B at a truncated
        // neighbourhood (the tip of a surge) and feed back on its speed.
        let approach = (wall_velocity - vi).dot(&normal);
        divergence += approach * normal.dot(&list.offset[k]) * f64::from(list.gradient[k]);
        first_moment -= list.offset[k] * f64::from(list.laplacian[k]);
    }
    (divergence * problem.volume, first_moment)
}

/// The Poisson operator by rows: `(A p)_i = s d_i p_i + sum_k a_k (p_i - p_j)` on the active
/// rows, 0 on the Dirichlet ones.
struct PoissonRows<'a, const D: usize> {
    list: &'a NeighbourList<D>,
    active: &'a [bool],
    diagonal: &'a [f64],
    shift: f64,
}

impl<const D: usize> PoissonRows<'_, D> {
    /// The weights and neighbours of row `i`, as slices so that only the gather from `p`
    /// is bounds-checked.
    #[inline]
    fn pairs(&self, i: usize) -> (&[f32], &[u32]) {
        let pairs = self.list.fluid_pairs(i);
        (&self.list.laplacian[pairs.clone()], &self.list.index[pairs])
    }

    /// Active row `i` from its sum over the pairs: `s d_i p_i + sum`.
    #[inline]
    fn with_diagonal(&self, i: usize, pi: f64, sum: f64) -> f64 {
        self.shift * self.diagonal[i] * pi + sum
    }
}

/// Adds `a_k (p_i - p_j)` of a row's pairs to `sum`, in order.
#[inline]
fn add_pairs(sum: &mut f64, pi: f64, p: &[f64], (weights, neighbours): (&[f32], &[u32])) {
    for (&a, &j) in weights.iter().zip(neighbours) {
        *sum += f64::from(a) * (pi - p[j as usize]);
    }
}

impl<const D: usize> Rows<f64> for PoissonRows<'_, D> {
    #[inline]
    fn row(&self, i: usize, p: &[f64]) -> f64 {
        if !self.active[i] {
            return 0.0;
        }
        // -0 is the neutral element `Iterator::sum` starts from, exact for every sum.
        let mut sum = -0.0;
        add_pairs(&mut sum, p[i], p, self.pairs(i));
        self.with_diagonal(i, p[i], sum)
    }

    /// Two rows at a time, their pairs interleaved: each row's sum is a chain of dependent
    /// additions, and two chains in flight hide each other's latency. Each row's terms are
    /// added in its own order, so the rows are those of [`PoissonRows::row`] to the bit.
    fn rows(&self, first: usize, p: &[f64], out: &mut [f64]) {
        let last = first + out.len().saturating_sub(1);
        let mut pairs_of_rows = out.chunks_exact_mut(2);
        for (k, o) in (&mut pairs_of_rows).enumerate() {
            let (i, j) = (first + 2 * k, first + 2 * k + 1);
            if !(self.active[i] && self.active[j]) {
                o[0] = self.row(i, p);
                o[1] = self.row(j, p);
                continue;
            }
            let (pi, pj) = (p[i], p[j]);
            let ((wi, ni), (wj, nj)) = (self.pairs(i), self.pairs(j));
            let common = wi.len().min(wj.len());
            let (mut si, mut sj) = (-0.0, -0.0);
            for q in 0..common {
                si += f64::from(wi[q]) * (pi - p[ni[q] as usize]);
                sj += f64::from(wj[q]) * (pj - p[nj[q] as usize]);
            }
            add_pairs(&mut si, pi, p, (&wi[common..], &ni[common..]));
            add_pairs(&mut sj, pj, p, (&wj[common..], &nj[common..]));
            o[0] = self.with_diagonal(i, pi, si);
            o[1] = self.with_diagonal(j, pj, sj);
        }
        if let [o] = pairs_of_rows.into_remainder() {
            *o = self.row(last, p);
        }
    }
}

/// Solves for the pressure (Pa) in place; `pressure` holds the warm start on entry.
pub fn solve<const D: usize>(
    problem: &PressureProblem<'_, D>,
    pressure: &mut [f64],
    tolerance: f64,
    max_iterations: usize,
) -> SolveReport {
    let list = problem.list;
    let n = list.len();
    let diagonal: Vec<f64> = (0..n)
        .into_par_iter()
        .map(|i| list.fluid_pairs(i).map(|k| f64::from(list.laplacian[k])).sum())
        .collect();
    let active: Vec<bool> = (0..n)
        .into_par_iter()
        .map(|i| !problem.surface[i] && diagonal[i] > 1e-12 * problem.volume.powf(-2.0 / D as f64))
        .collect();
    let mut rhs = right_hand_side(problem, &active);
    let dirichlet = active.iter().filter(|&&a| !a).count();
    let active_count = n - dirichlet;
    if dirichlet == 0 && active_count > 0 {
        let mean = sum_over(n, |i| rhs[i]) / active_count as f64;
        rhs.par_iter_mut().for_each(|b| *b -= mean);
    }
    // A pocket of fluid enclosed by walls without a surface particle has a pure Neumann
    // problem of its own (a singular block, on which CG diverges); the small shift makes every
    // block definite. Its constant pressure offset is invisible to the gradient, because the
    // wall mirror only sees pressure differences.
    let shift = 1e-6;
    let inverse_diagonal: Vec<f64> = (0..n)
        .into_par_iter()
        .map(|i| if active[i] { 1.0 / ((1.0 + shift) * diagonal[i]) } else { 0.0 })
        .collect();
    pressure.par_iter_mut().zip(&active).for_each(|(p, &a)| {
        if !a || !p.is_finite() {
            *p = 0.0;
        }
    });
    let apply = PoissonRows { list, active: &active, diagonal: &diagonal, shift };
    let coarse = problem.coarse_width.and_then(|width| {
        CoarseLevel::build(
            list,
            problem.positions,
            &active,
            &diagonal,
            shift,
            width,
            problem.coarse_min_aggregates,
        )
    });
    let report = match &coarse {
        Some(level) => two_level_conjugate_gradient(
            apply,
            &inverse_diagonal,
            level,
            &rhs,
            pressure,
            tolerance,
            max_iterations,
        ),
        None => {
            conjugate_gradient(apply, &inverse_diagonal, &rhs, pressure, tolerance, max_iterations)
        }
    };
    if dirichlet == 0 && active_count > 0 {
        let mean = sum_over(n, |i| pressure[i]) / active_count as f64;
        pressure.par_iter_mut().for_each(|p| *p -= mean);
    } else if problem.mode == PressureMode::Projection {
        // Negative pressures in a free-surface flow are tensile states the particles cannot
        // sustain (they eject single particles); clamping them is the usual ISPH remedy.
        pressure.par_iter_mut().for_each(|p| *p = p.max(0.0));
    }
    report
}

/// The right-hand side of the Poisson equation at every fluid particle (0 in the Dirichlet
/// rows, `!active`): the projection's source and the known wall and deferred-correction
/// terms, or the density-invariance source alone ([`PressureMode::DensityCorrection`]).
fn right_hand_side<const D: usize>(problem: &PressureProblem<'_, D>, active: &[bool]) -> Vec<f64> {
    let list = problem.list;
    let n = list.len();
    let rho = problem.density;
    let dt = problem.dt;
    (0..n)
        .into_par_iter()
        .map(|i| {
            if !active[i] {
                return 0.0;
            }
            let mut compression = (problem.number_density[i] - problem.reference_number_density)
                / problem.reference_number_density;
            if problem.surface_region[i] {
                compression = compression.max(0.0);
            }
            let invariance =
                problem.density_invariance * rho * compression / (dt * problem.relaxation_time);
            if problem.mode == PressureMode::DensityCorrection {
                return invariance;
            }
            // The divergence is summed here, in the pass over the pairs that forms the row,
            // and only for the rows that are solved.
            let (divergence, first_moment) = divergence_and_first_moment(problem, i);
            let source = rho / dt * divergence - invariance;
            let mut wall_term = 0.0;
            wall_term -= first_moment.dot(&problem.deferred_gradient);
            for k in list.wall_pairs(i) {
                let (_, body) = problem.walls.of(list.index[k] as usize);
                wall_term += f64::from(list.laplacian[k])
                    * (mirror_pressure(
                        0.0,
                        rho,
                        &body.gravity_minus_acceleration,
                        &-list.offset[k],
                    ));
            }
            wall_term - source
        })
        .collect()
}

/// Corrected pressure gradient `grad p_i = sum_j V_j (p_j - p_i) B_i grad W_ij` (Pa/m), walls
/// through the pairwise Adami mirror.
pub fn gradient<const D: usize>(
    list: &NeighbourList<D>,
    correction: &[Matrix<D>],
    pressure: &[f64],
    walls: &Walls<'_, D>,
    density: f64,
    volume: f64,
) -> Vec<Vector<D>> {
    wall_gradient(list, correction, pressure, Some(walls), density, volume)
}

/// Displacement `-(dt^2 / rho) grad q` of each fluid particle by the density-invariance
/// potential `q` ([`PressureMode::DensityCorrection`]; walls mirror `q` without the
/// hydrostatic term), each capped at `max_length`.
pub fn displacement<const D: usize>(
    list: &NeighbourList<D>,
    correction: &[Matrix<D>],
    potential: &[f64],
    density: f64,
    volume: f64,
    dt: f64,
    max_length: f64,
) -> Vec<Vector<D>> {
    let mut d = wall_gradient(list, correction, potential, None, density, volume);
    d.par_iter_mut().for_each(|g| {
        *g *= -dt * dt / density;
        let length = g.norm();
        if length > max_length {
            *g *= max_length / length;
        }
    });
    d
}

/// The corrected gradient; `walls` `None` mirrors the fluid value onto the walls unchanged.
fn wall_gradient<const D: usize>(
    list: &NeighbourList<D>,
    correction: &[Matrix<D>],
    pressure: &[f64],
    walls: Option<&Walls<'_, D>>,
    density: f64,
    volume: f64,
) -> Vec<Vector<D>> {
    (0..list.len())
        .into_par_iter()
        .map(|i| {
            let pi = pressure[i];
            let mut sum = Vector::<D>::zeros();
            for k in list.fluid_pairs(i) {
                let j = list.index[k] as usize;
                sum += list.offset[k] * ((pressure[j] - pi) * f64::from(list.gradient[k]));
            }
            if let Some(walls) = walls {
                for k in list.wall_pairs(i) {
                    let (_, body) = walls.of(list.index[k] as usize);
                    let difference = mirror_pressure(
                        0.0,
                        density,
                        &body.gravity_minus_acceleration,
                        &-list.offset[k],
                    );
                    sum += list.offset[k] * (difference * f64::from(list.gradient[k]));
                }
            }
            correction[i] * sum * volume
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sph::neighbours::fluid_only_list;

    #[test]
    fn rows_computed_two_at_a_time_are_the_single_rows_to_the_bit() {
        // A jittered lattice, so that neighbouring rows have different pair counts, with a
        // Dirichlet row every seventh particle and a field with a sign change.
        let r0 = 0.01;
        let mut state = 7u64;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let positions: Vec<Vector<2>> = (0..20)
            .flat_map(|j| (0..15).map(move |i| (i, j)))
            .map(|(i, j)| {
                Vector::<2>::new((i as f64 + 0.3 * next()) * r0, (j as f64 + 0.3 * next()) * r0)
            })
            .collect();
        let n = positions.len();
        let list = fluid_only_list(&positions, 1.5 * r0, r0 * r0);
        let counts: Vec<usize> = (0..n).map(|i| list.fluid_pairs(i).len()).collect();
        assert!(counts.windows(2).any(|w| w[0] != w[1]), "rows of unequal length");
        let active: Vec<bool> = (0..n).map(|i| i % 7 != 3).collect();
        let diagonal: Vec<f64> = (0..n)
            .map(|i| list.fluid_pairs(i).map(|k| f64::from(list.laplacian[k])).sum())
            .collect();
        let field: Vec<f64> = positions.iter().map(|x| (x[0] * 40.0).sin() - x[1] * 3.0).collect();
        let rows = PoissonRows { list: &list, active: &active, diagonal: &diagonal, shift: 1e-6 };
        // The operator as written before the block form: an iterator sum per row.
        let reference = |i: usize| {
            if !active[i] {
                return 0.0;
            }
            let pi = field[i];
            let pairs = list.fluid_pairs(i);
            1e-6 * diagonal[i] * pi
                + list.laplacian[pairs.clone()]
                    .iter()
                    .zip(&list.index[pairs])
                    .map(|(&a, &j)| f64::from(a) * (pi - field[j as usize]))
                    .sum::<f64>()
        };
        for first in [0, 1, 2, 5] {
            for len in 1..=9 {
                let mut out = vec![f64::NAN; len];
                rows.rows(first, &field, &mut out);
                for (k, o) in out.iter().enumerate() {
                    let i = first + k;
                    assert_eq!(o.to_bits(), rows.row(i, &field).to_bits(), "row {i}");
                    assert_eq!(o.to_bits(), reference(i).to_bits(), "row {i}");
                }
            }
        }
    }
}
