//! Kernel sums of a neighbourhood: number density, the divergence of position, the
//! Bonet & Lok (1999) gradient correction (thesis §3.7.5, Eqs. 3.17-3.18) and the
//! concentration gradient used by particle shifting.
//!
//! The corrected gradient is `grad~ W_ij = B_i grad W_ij` with
//! `B_i = (sum_j V_j grad W_ij (x) (x_j - x_i))^-1`, which makes `sum_j V_j (f_j - f_i) grad~ W_ij`
//! exact for every linear `f` (the unit test checks it on a disordered cloud). Where the
//! neighbourhood is so truncated that the matrix is nearly singular (a lone particle, the tip
//! of a jet) `B_i = I`: the plain SPH gradient is inaccurate there but bounded, whereas an
//! inverted near-singular matrix would amplify noise without limit. The fallback is taken when
//! `det(M) < min_determinant` (a full neighbourhood has `det M = 1`; half a support, as at a
//! flat free surface, about 0.5).

use super::neighbours::NeighbourList;
use super::{Matrix, Vector};
use rayon::prelude::*;

/// Per-fluid-particle kernel sums.
#[derive(Debug, Clone, Default)]
pub struct LocalGeometry<const D: usize> {
    /// `sum_j V_j W_ij` over fluid and walls, self included (about 1 inside the fluid).
    pub number_density: Vec<f64>,
    /// The same over fluid neighbours only (for telling a body of fluid from spray).
    pub fluid_number_density: Vec<f64>,
    /// `sum_j V_j (x_j - x_i) . grad W_ij` (= D inside the fluid; Lee et al. 2008).
    pub position_divergence: Vec<f64>,
    /// Bonet-Lok matrix `B_i` (identity where ill-conditioned).
    pub correction: Vec<Matrix<D>>,
    /// `det M_i` of the uncorrected moment matrix (1 for a complete neighbourhood).
    pub determinant: Vec<f64>,
    /// `sum_j V_j (1 + 0.2 (W_ij / W(r0))^4) grad W_ij` (Lind et al. 2012).
    pub concentration_gradient: Vec<Vector<D>>,
}

/// Inverse and determinant of a 2x2 or 3x3 matrix.
pub fn invert<const D: usize>(m: &Matrix<D>) -> (Matrix<D>, f64) {
    let mut inverse = Matrix::<D>::zeros();
    let det = match D {
        2 => {
            let det = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
            inverse[(0, 0)] = m[(1, 1)];
            inverse[(1, 1)] = m[(0, 0)];
            inverse[(0, 1)] = -m[(0, 1)];
            inverse[(1, 0)] = -m[(1, 0)];
            det
        }
        3 => {
            for r in 0..3 {
                for c in 0..3 {
                    // Cofactor of (c, r) for the adjugate.
                    let (r1, r2) = ((c + 1) % 3, (c + 2) % 3);
                    let (c1, c2) = ((r + 1) % 3, (r + 2) % 3);
                    inverse[(r, c)] = m[(r1, c1)] * m[(r2, c2)] - m[(r1, c2)] * m[(r2, c1)];
                }
            }
            m[(0, 0)] * inverse[(0, 0)] + m[(0, 1)] * inverse[(1, 0)] + m[(0, 2)] * inverse[(2, 0)]
        }
        _ => unreachable!("2D and 3D only"),
    };
    (inverse / det, det)
}

/// Computes the kernel sums for every fluid particle of `list`.
pub fn compute<const D: usize>(
    list: &NeighbourList<D>,
    particle_volume: f64,
    self_kernel: f64,
    kernel_at_spacing: f64,
    min_determinant: f64,
) -> LocalGeometry<D> {
    let n = list.len();
    let mut geometry = LocalGeometry {
        number_density: vec![0.0; n],
        fluid_number_density: vec![0.0; n],
        position_divergence: vec![0.0; n],
        correction: vec![Matrix::<D>::zeros(); n],
        determinant: vec![0.0; n],
        concentration_gradient: vec![Vector::<D>::zeros(); n],
    };
    // Each array written in place by one parallel pass: collecting the rows as tuples and
    // then splitting them was six more passes, serial, over the fluid.
    let out = &mut geometry;
    (
        out.number_density.par_iter_mut(),
        out.fluid_number_density.par_iter_mut(),
        out.position_divergence.par_iter_mut(),
        out.correction.par_iter_mut(),
        out.concentration_gradient.par_iter_mut(),
        out.determinant.par_iter_mut(),
    )
        .into_par_iter()
        .enumerate()
        .for_each(
            |(i, (number, fluid_number, divergence_out, correction, gradient, det_out))| {
                let mut density = self_kernel;
                let mut fluid_density = self_kernel;
                let mut moment = Matrix::<D>::zeros();
                let mut concentration = Vector::<D>::zeros();
                for k in list.pairs(i) {
                    let r = list.offset[k];
                    let f = f64::from(list.gradient[k]);
                    let w = list.kernel_value(k);
                    density += w;
                    if k < list.wall_start[i] {
                        fluid_density += w;
                    }
                    moment -= (r * r.transpose()) * f;
                    let ratio = w / kernel_at_spacing;
                    let ratio2 = ratio * ratio;
                    concentration += r * (f * (1.0 + 0.2 * ratio2 * ratio2));
                }
                moment *= particle_volume;
                let divergence = moment.trace();
                let (inverse, det) = invert(&moment);
                *correction = if det >= min_determinant && inverse.iter().all(|v| v.is_finite()) {
                    inverse
                } else {
                    Matrix::<D>::identity()
                };
                *number = density * particle_volume;
                *fluid_number = fluid_density * particle_volume;
                *divergence_out = divergence;
                *gradient = concentration * particle_volume;
                *det_out = det;
            },
        );
    geometry
}

#[cfg(test)]
mod tests {
    use super::super::kernel::Wendland;
    use super::super::neighbours::{CellGrid, NeighbourList, Periodicity};
    use super::*;

    #[test]
    fn inverse_of_three_by_three() {
        let m = Matrix::<3>::new(2.0, 1.0, 0.0, 1.0, 3.0, 1.0, 0.5, 0.0, 1.0);
        let (inverse, det) = invert(&m);
        assert!((det - m.determinant()).abs() < 1e-12);
        assert!((m * inverse - Matrix::<3>::identity()).norm() < 1e-12);
    }

    #[test]
    fn corrected_gradient_is_exact_for_linear_fields_on_a_disordered_cloud() {
        let r0 = 0.1;
        let mut state = 7u64;
        let mut jitter = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.4 * r0
        };
        let mut positions = Vec::new();
        for i in 0..20 {
            for j in 0..20 {
                positions
                    .push(Vector::<2>::new(i as f64 * r0 + jitter(), j as f64 * r0 + jitter()));
            }
        }
        let kernel = Wendland::<2>::new(1.5 * r0);
        let p = Periodicity::default();
        let grid = CellGrid::build(&positions, 0..400, kernel.support(), &p).unwrap();
        let list = NeighbourList::build(&positions, 400, &[&grid], &kernel, r0 * r0, &p);
        let geometry = compute(&list, r0 * r0, kernel.value(0.0), kernel.value(r0), 0.1);
        let field = |x: &Vector<2>| 3.0 * x[0] - 2.0 * x[1] + 1.0;
        for i in (0..400).filter(|i| (i / 20) % 19 != 0 && (i % 20) % 19 != 0) {
            let mut gradient = Vector::<2>::zeros();
            for k in list.pairs(i) {
                let j = list.index[k] as usize;
                let grad_w =
                    geometry.correction[i] * (list.offset[k] * f64::from(list.gradient[k]));
                gradient += grad_w * (r0 * r0 * (field(&positions[j]) - field(&positions[i])));
            }
            assert!((gradient - Vector::<2>::new(3.0, -2.0)).norm() < 1e-9, "{gradient}");
        }
    }
}
