//! A two-level preconditioner for the pressure Poisson equation: Jacobi on the particles
//! plus an exact solve on aggregates of particles (additive, `M^-1 = D^-1 + P A_c^-1 P^T`).
//!
//! Jacobi-preconditioned CG needs O(N^(1/D)) iterations, because a Jacobi sweep only
//! smooths the error locally: the smooth, long-wavelength part of the pressure (the
//! hydrostatic field of a deep column) takes as many iterations as the column is particles
//! deep. The coarse level removes exactly that part. Particles are grouped into aggregates
//! by a grid of cells `coarse_cells x r0` wide; `P` is the piecewise-constant prolongation
//! (one per aggregate member) and `A_c = P^T A P` the Galerkin coarse operator, a sparse
//! symmetric matrix with one row per aggregate, factored by faer's sparse Cholesky
//! (sequentially, so the result does not depend on the thread count). Both terms are
//! symmetric positive (semi-)definite, so `M` is SPD and plain CG applies. Dirichlet
//! (free-surface) particles belong to no aggregate: their pressure is fixed, and the
//! coarse rows of aggregates next to them carry it through `A`'s couplings.

use super::Vector;
use super::linear_solver::{CoarseSpace, NO_AGGREGATE};
use super::neighbours::NeighbourList;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{SymbolicCholesky, factorize_symbolic_cholesky};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};
use rayon::prelude::*;

/// The factored coarse level of one pressure solve.
pub struct CoarseLevel {
    /// Aggregate of each particle (`u32::MAX`: none, a Dirichlet or isolated particle).
    aggregate: Vec<u32>,
    /// Members of aggregate `c`: `members[member_start[c]..member_start[c + 1]]`.
    member_start: Vec<usize>,
    members: Vec<u32>,
    symbolic: SymbolicCholesky<usize>,
    factor: Vec<f64>,
}

const NONE: u32 = NO_AGGREGATE;

/// Members below which the restriction runs on the calling thread: a parallel pass over a
/// few thousand loads costs more than the loads.
const SEQUENTIAL_MEMBERS: usize = 16_384;

impl CoarseLevel {
    /// Builds `A_c` for the operator `(A p)_i = shift d_i p_i + sum_k a_k (p_i - p_j(k))`
    /// over the fluid pairs of the active rows (the pressure operator), and factors it.
    /// Returns `None` when there are fewer than `min_aggregates` aggregates (too little depth
    /// for the coarse solve to pay, see [`crate::sph::Params::pressure_coarse_min_aggregates`])
    /// or the factorisation fails; the caller then falls back to Jacobi.
    // Longer than 120 lines: aggregation, Galerkin rows and factorisation are one sequence,
    // each part read once by the next; kept together so the numbering the rows rely on is
    // visible where it is made.
    pub fn build<const D: usize>(
        list: &NeighbourList<D>,
        positions: &[Vector<D>],
        active: &[bool],
        diagonal: &[f64],
        shift: f64,
        width: f64,
        min_aggregates: usize,
    ) -> Option<Self> {
        let n = list.len();
        // Aggregates: the occupied cells of a grid over the active particles, numbered in
        // the order of their linear cell index (deterministic).
        let mut lower = [f64::INFINITY; D];
        let mut upper = [f64::NEG_INFINITY; D];
        for i in (0..n).filter(|&i| active[i]) {
            for d in 0..D {
                lower[d] = lower[d].min(positions[i][d]);
                upper[d] = upper[d].max(positions[i][d]);
            }
        }
        if !lower[0].is_finite() {
            return None;
        }
        let mut dims = [1usize; D];
        for d in 0..D {
            dims[d] = ((upper[d] - lower[d]) / width).floor() as usize + 1;
        }
        let cells: usize = dims.iter().product();
        if cells > 50_000_000 {
            return None;
        }
        let cell_of = |x: &Vector<D>| {
            let mut index = 0usize;
            for d in (0..D).rev() {
                let k = (((x[d] - lower[d]) / width).floor() as usize).min(dims[d] - 1);
                index = index * dims[d] + k;
            }
            index
        };
        let mut number = vec![NONE; cells];
        let cell_ids: Vec<usize> =
            (0..n).map(|i| if active[i] { cell_of(&positions[i]) } else { usize::MAX }).collect();
        for &c in cell_ids.iter().filter(|&&c| c != usize::MAX) {
            number[c] = 0;
        }
        let mut m = 0u32;
        for slot in number.iter_mut().filter(|s| **s == 0) {
            *slot = m;
            m += 1;
        }
        let m = m as usize;
        if m < min_aggregates.max(2) {
            return None;
        }
        let aggregate: Vec<u32> =
            cell_ids.iter().map(|&c| if c == usize::MAX { NONE } else { number[c] }).collect();
        let mut member_start = vec![0usize; m + 1];
        for &a in aggregate.iter().filter(|&&a| a != NONE) {
            member_start[a as usize + 1] += 1;
        }
        for c in 0..m {
            member_start[c + 1] += member_start[c];
        }
        let mut fill = member_start.clone();
        let mut members = vec![0u32; member_start[m]];
        for (i, &a) in aggregate.iter().enumerate().filter(|(_, a)| **a != NONE) {
            members[fill[a as usize]] = i as u32;
            fill[a as usize] += 1;
        }
        // Galerkin rows: sum over the members of their operator rows, with the columns
        // lumped by aggregate. Each row couples to a few neighbouring aggregates only.
        // A pair inside the aggregate adds +a and -a to the diagonal and is skipped; most
        // pairs are such pairs (64 members of ~33 neighbours in 3D), and the search of
        // the row for the others starts at the entry the previous pair hit, since
        // consecutive neighbours mostly share an aggregate.
        let rows: Vec<Vec<(u32, f64)>> = (0..m)
            .into_par_iter()
            .map_init(
                || vec![NONE; m],
                |slot, c| {
                    let own = c as u32;
                    let mut diagonal_sum = 0.0;
                    let mut row: Vec<(u32, f64)> = Vec::new();
                    for &i in &members[member_start[c]..member_start[c + 1]] {
                        let i = i as usize;
                        diagonal_sum += shift * diagonal[i];
                        for k in list.fluid_pairs(i) {
                            let j = list.index[k] as usize;
                            let other = aggregate[j];
                            if other == own {
                                continue;
                            }
                            let a = f64::from(list.laplacian[k]);
                            diagonal_sum += a;
                            if other == NONE {
                                continue;
                            }
                            let at = &mut slot[other as usize];
                            if *at == NONE {
                                *at = row.len() as u32;
                                row.push((other, 0.0));
                            }
                            row[*at as usize].1 -= a;
                        }
                    }
                    for e in &row {
                        slot[e.0 as usize] = NONE;
                    }
                    row.push((own, diagonal_sum));
                    row.sort_by_key(|e| e.0);
                    row
                },
            )
            .collect();
        let mut col_ptr = Vec::with_capacity(m + 1);
        let mut row_idx = Vec::new();
        let mut values = Vec::new();
        col_ptr.push(0usize);
        for row in &rows {
            for &(d, v) in row {
                row_idx.push(d as usize);
                values.push(v);
            }
            col_ptr.push(row_idx.len());
        }
        // The rows are the columns: A_c is symmetric (A is, and P^T A P keeps it).
        let pattern = SymbolicSparseColMatRef::new_checked(m, m, &col_ptr, None, &row_idx);
        let matrix = SparseColMatRef::new(pattern, &values);
        let symbolic = factorize_symbolic_cholesky(
            pattern,
            Side::Lower,
            Default::default(),
            Default::default(),
        )
        .ok()?;
        let mut factor = vec![0.0; symbolic.len_val()];
        let mut scratch = MemBuffer::new(
            symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()),
        );
        symbolic
            .factorize_numeric_llt::<f64>(
                &mut factor,
                matrix,
                Side::Lower,
                Default::default(),
                Par::Seq,
                MemStack::new(&mut scratch),
                Default::default(),
            )
            .ok()?;
        Some(CoarseLevel { aggregate, member_start, members, symbolic, factor })
    }

    /// Number of aggregates.
    pub fn len(&self) -> usize {
        self.member_start.len() - 1
    }

    /// Whether there are no aggregates.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// `z = D^-1 r + P A_c^-1 P^T r` (`inverse_diagonal` 0 on Dirichlet rows).
    pub fn precondition(&self, inverse_diagonal: &[f64], r: &[f64], z: &mut [f64]) {
        let mut coarse = vec![0.0; self.len()];
        self.restrict(r, &mut coarse);
        self.solve_in_place(&mut coarse);
        z.par_iter_mut().enumerate().for_each(|(i, zi)| {
            let a = self.aggregate[i];
            *zi = if a == NONE { 0.0 } else { inverse_diagonal[i] * r[i] + coarse[a as usize] };
        });
    }
}

impl CoarseSpace for CoarseLevel {
    fn aggregates(&self) -> &[u32] {
        &self.aggregate
    }

    fn aggregate_count(&self) -> usize {
        self.len()
    }

    fn restrict(&self, r: &[f64], coarse: &mut [f64]) {
        let sum = |c: usize| -> f64 {
            self.members[self.member_start[c]..self.member_start[c + 1]]
                .iter()
                .map(|&i| r[i as usize])
                .sum()
        };
        if self.members.len() < SEQUENTIAL_MEMBERS {
            coarse.iter_mut().enumerate().for_each(|(c, v)| *v = sum(c));
        } else {
            coarse.par_iter_mut().enumerate().for_each(|(c, v)| *v = sum(c));
        }
    }

    fn solve_in_place(&self, coarse: &mut [f64]) {
        let m = coarse.len();
        let llt = faer::sparse::linalg::cholesky::LltRef::<'_, usize, f64>::new(
            &self.symbolic,
            &self.factor,
        );
        let mut scratch = MemBuffer::new(self.symbolic.solve_in_place_scratch::<f64>(1, Par::Seq));
        llt.solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(coarse, m, 1),
            Par::Seq,
            MemStack::new(&mut scratch),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sph::linear_solver::{
        conjugate_gradient, preconditioned_conjugate_gradient, two_level_conjugate_gradient,
    };
    use crate::sph::neighbours::fluid_only_list;

    /// A 2D lattice column, 24 x 48 particles, its top row Dirichlet: the pressure operator's
    /// structure (Shao-Lo weights of the neighbour list, shift 1e-6).
    fn column() -> (Vec<Vector<2>>, NeighbourList<2>, Vec<bool>, Vec<f64>) {
        let r0 = 0.01;
        let positions: Vec<Vector<2>> = (0..48)
            .flat_map(|j| (0..24).map(move |i| Vector::<2>::new(i as f64 * r0, j as f64 * r0)))
            .collect();
        let n = positions.len();
        let list = fluid_only_list(&positions, 1.5 * r0, r0 * r0);
        let active: Vec<bool> = positions.iter().map(|x| x[1] < 47.0 * r0 - 1e-9).collect();
        let diagonal: Vec<f64> = (0..n)
            .map(|i| list.fluid_pairs(i).map(|k| f64::from(list.laplacian[k])).sum())
            .collect();
        (positions, list, active, diagonal)
    }

    #[test]
    fn the_two_level_solve_matches_jacobi_in_a_fraction_of_the_iterations() {
        let (positions, list, active, diagonal) = column();
        let n = positions.len();
        let shift = 1e-6;
        let (apply, inverse) = operator(&list, &active, &diagonal, shift);
        // A hydrostatic-like source: the smooth field Jacobi is slowest on.
        let b: Vec<f64> = (0..n).map(|i| if active[i] { 1.0 } else { 0.0 }).collect();
        let mut jacobi = vec![0.0; n];
        let plain = conjugate_gradient(&apply, &inverse, &b, &mut jacobi, 1e-10, 5000);
        let level = CoarseLevel::build(&list, &positions, &active, &diagonal, shift, 0.04, 2)
            .expect("a coarse level");
        assert_eq!(level.len(), 6 * 12);
        let mut two_level = vec![0.0; n];
        let coarse = preconditioned_conjugate_gradient(
            &apply,
            |r, z| level.precondition(&inverse, r, z),
            &b,
            &mut two_level,
            1e-10,
            5000,
        );
        assert!(plain.converged && coarse.converged, "{plain:?} {coarse:?}");
        let scale = jacobi.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (a, c) in jacobi.iter().zip(&two_level) {
            assert!((a - c).abs() < 1e-7 * scale, "{a} vs {c}");
        }
        println!("iterations: Jacobi {}, two-level {}", plain.iterations, coarse.iterations);
        // Measured: 95 against 43 (the 59k-particle reference scene: 86 against 26).
        assert!(2 * coarse.iterations < plain.iterations, "{plain:?} {coarse:?}");
        // Dirichlet rows keep their value.
        for i in (0..n).filter(|&i| !active[i]) {
            assert_eq!(two_level[i], 0.0);
        }
    }

    /// The pressure operator of [`column`] and its Jacobi inverse.
    fn operator(
        list: &NeighbourList<2>,
        active: &[bool],
        diagonal: &[f64],
        shift: f64,
    ) -> (impl Fn(usize, &[f64]) -> f64 + Sync, Vec<f64>) {
        let apply = move |i: usize, p: &[f64]| {
            if active[i] {
                shift * diagonal[i] * p[i]
                    + list
                        .fluid_pairs(i)
                        .map(|k| f64::from(list.laplacian[k]) * (p[i] - p[list.index[k] as usize]))
                        .sum::<f64>()
            } else {
                0.0
            }
        };
        let inverse = (0..active.len())
            .map(|i| if active[i] { 1.0 / ((1.0 + shift) * diagonal[i]) } else { 0.0 })
            .collect();
        (apply, inverse)
    }

    #[test]
    fn the_fused_two_level_solve_is_the_general_one_rearranged() {
        // The fused iteration forms r.z from r^2/d and the coarse vectors instead of a stored
        // z: the same CG in exact arithmetic, so the same iterations and the same solution
        // to the tolerance's precision, from a warm start as from zero.
        let (positions, list, active, diagonal) = column();
        let n = positions.len();
        let shift = 1e-6;
        let (apply, inverse) = operator(&list, &active, &diagonal, shift);
        let b: Vec<f64> = (0..n)
            .map(|i| if active[i] { 1.0 + 0.3 * (i as f64 * 0.7).sin() } else { 0.0 })
            .collect();
        let level = CoarseLevel::build(&list, &positions, &active, &diagonal, shift, 0.04, 2)
            .expect("a coarse level");
        for start in [0.0, 0.01] {
            let mut general = vec![start; n];
            let mut fused = vec![start; n];
            for i in (0..n).filter(|&i| !active[i]) {
                (general[i], fused[i]) = (0.0, 0.0);
            }
            let g = preconditioned_conjugate_gradient(
                &apply,
                |r, z| level.precondition(&inverse, r, z),
                &b,
                &mut general,
                1e-10,
                5000,
            );
            let f =
                two_level_conjugate_gradient(&apply, &inverse, &level, &b, &mut fused, 1e-10, 5000);
            assert!(g.converged && f.converged, "{g:?} {f:?}");
            assert!(f.iterations.abs_diff(g.iterations) <= 1, "{g:?} {f:?}");
            assert_eq!(f.coarse_unknowns, level.len());
            let scale = general.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (a, c) in general.iter().zip(&fused) {
                assert!((a - c).abs() < 1e-8 * scale, "{a} vs {c}");
            }
        }
    }

    #[test]
    fn the_fused_two_level_solve_does_not_depend_on_the_thread_count() {
        let (positions, list, active, diagonal) = column();
        let n = positions.len();
        let (apply, inverse) = operator(&list, &active, &diagonal, 1e-6);
        let b: Vec<f64> = (0..n).map(|i| if active[i] { (i as f64).cos() } else { 0.0 }).collect();
        let level = CoarseLevel::build(&list, &positions, &active, &diagonal, 1e-6, 0.04, 2)
            .expect("a coarse level");
        let solve = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let mut x = vec![0.0; n];
            let report = pool.install(|| {
                two_level_conjugate_gradient(&apply, &inverse, &level, &b, &mut x, 1e-10, 5000)
            });
            (report.iterations, x.iter().map(|v| v.to_bits()).collect::<Vec<_>>())
        };
        assert_eq!(solve(1), solve(2));
    }

    #[test]
    fn nothing_to_coarsen_gives_no_level() {
        let (positions, list, _, diagonal) = column();
        let none = vec![false; positions.len()];
        assert!(CoarseLevel::build(&list, &positions, &none, &diagonal, 1e-6, 0.04, 2).is_none());
        // 72 aggregates: below a minimum of 73 the level is not built.
        let active = vec![true; positions.len()];
        assert!(
            CoarseLevel::build(&list, &positions, &active, &diagonal, 1e-6, 0.04, 72).is_some()
        );
        assert!(
            CoarseLevel::build(&list, &positions, &active, &diagonal, 1e-6, 0.04, 73).is_none()
        );
    }
}
