//! Preconditioned conjugate gradients (Jacobi, or any SPD preconditioner), matrix-free and
//! deterministic.
//!
//! Both implicit systems of a step — the pressure Poisson equation (scalar unknowns) and the
//! implicit viscous update (vector unknowns) — are symmetric positive definite and change
//! every step, so they are solved matrix-free: the operator is a closure over the per-pair
//! weights of the neighbour list, which already is the sparsity pattern. Assembling a faer
//! sparse matrix each step would copy the same numbers into a second structure (index
//! arrays plus values, about twice the bytes per pair) only to multiply with it ~50-200
//! times; the matrix-free product streams 8 bytes per pair instead (a u32 index and an f32 weight), and it parallelises
//! per row with rayon without a transpose.
//!
//! Reductions (dot products) are summed in fixed chunks and then sequentially, so a solve
//! gives bit-identical results for any number of threads.

use rayon::prelude::*;

/// An unknown per particle: a scalar pressure or a velocity vector.
pub trait Unknown: Copy + Send + Sync {
    /// The additive identity.
    fn zero() -> Self;
    /// Euclidean inner product.
    fn dot(&self, other: &Self) -> f64;
    /// `self + a * other`.
    fn add_scaled(self, a: f64, other: Self) -> Self;
    /// Component-wise product (applying a diagonal preconditioner).
    fn component_mul(self, other: Self) -> Self;
}

impl Unknown for f64 {
    fn zero() -> Self {
        0.0
    }
    fn dot(&self, other: &Self) -> f64 {
        self * other
    }
    fn add_scaled(self, a: f64, other: Self) -> Self {
        self + a * other
    }
    fn component_mul(self, other: Self) -> Self {
        self * other
    }
}

impl<const D: usize> Unknown for super::Vector<D> {
    fn zero() -> Self {
        Self::zeros()
    }
    fn dot(&self, other: &Self) -> f64 {
        nalgebra::Matrix::dot(self, other)
    }
    fn add_scaled(self, a: f64, other: Self) -> Self {
        self + other * a
    }
    fn component_mul(self, other: Self) -> Self {
        nalgebra::Matrix::component_mul(&self, &other)
    }
}

/// What a solve achieved.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct SolveReport {
    /// CG iterations taken.
    pub iterations: usize,
    /// Final `||b - A x|| / ||b||` (0 when `b = 0`).
    pub relative_residual: f64,
    /// Whether the tolerance was reached.
    pub converged: bool,
    /// Unknowns of the coarse level of a two-level preconditioner (0: none was used).
    pub coarse_unknowns: usize,
}

impl SolveReport {
    /// The report of a solve that stopped after `iterations` at residual norm `norm_r`.
    fn finished(
        iterations: usize,
        norm_r: f64,
        norm_b: f64,
        tolerance: f64,
        coarse_unknowns: usize,
    ) -> Self {
        let relative_residual = norm_r / norm_b;
        SolveReport {
            iterations,
            relative_residual,
            converged: relative_residual <= tolerance,
            coarse_unknowns,
        }
    }
}

const CHUNK: usize = 2048;

/// Deterministic parallel sum of `f(i)` over `0..n`.
pub fn sum_over(n: usize, f: impl Fn(usize) -> f64 + Sync) -> f64 {
    let partial: Vec<f64> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| (c * CHUNK..((c + 1) * CHUNK).min(n)).map(&f).sum())
        .collect();
    partial.iter().sum()
}

fn dot<T: Unknown>(a: &[T], b: &[T]) -> f64 {
    sum_over(a.len(), |i| a[i].dot(&b[i]))
}

/// A matrix-free operator, by rows: `row(i, p)` is `(A p)_i`. Every `Fn(usize, &[T]) -> T`
/// closure is one.
pub trait Rows<T>: Sync {
    /// `(A p)_i`.
    fn row(&self, i: usize, p: &[T]) -> T;

    /// `out[k] = row(first + k, p)` for a block of consecutive rows, to the bit. An operator
    /// may compute several rows at once here: each row's sum over its pairs is one serial
    /// chain of additions, whose latency the rows of a block can hide from each other.
    fn rows(&self, first: usize, p: &[T], out: &mut [T]) {
        for (k, o) in out.iter_mut().enumerate() {
            *o = self.row(first + k, p);
        }
    }
}

impl<T, F: Fn(usize, &[T]) -> T + Sync> Rows<T> for F {
    #[inline]
    fn row(&self, i: usize, p: &[T]) -> T {
        self(i, p)
    }
}

/// Rows of the operator per parallel task of the product: small enough that a scene of a
/// thousand particles still runs on both threads, fixed so the sums do not depend on the
/// thread count.
const ROWS: usize = 128;

/// `out = A p` by rows, and `p . A p` summed in fixed chunks: the product and the curvature
/// of a CG iteration in one pass (one read of `out` and one parallel region fewer).
fn apply_dot<T: Unknown>(row: &impl Rows<T>, p: &[T], out: &mut [T]) -> f64 {
    let partial: Vec<f64> = out
        .par_chunks_mut(ROWS)
        .enumerate()
        .map(|(c, out)| {
            row.rows(c * ROWS, p, out);
            let mut sum = 0.0;
            for (k, o) in out.iter().enumerate() {
                sum += p[c * ROWS + k].dot(o);
            }
            sum
        })
        .collect();
    partial.iter().sum()
}

/// Solves `A x = b` from the initial guess in `x` (warm start). `row(i, p)` is `(A p)_i`;
/// `inverse_diagonal` is the Jacobi preconditioner (a zero entry freezes that unknown at its
/// initial value, which is how Dirichlet rows are kept out of the iteration).
pub fn conjugate_gradient<T: Unknown>(
    row: impl Rows<T>,
    inverse_diagonal: &[T],
    b: &[T],
    x: &mut [T],
    tolerance: f64,
    max_iterations: usize,
) -> SolveReport {
    solve(row, Preconditioner::Jacobi(inverse_diagonal), b, x, tolerance, max_iterations)
}

/// Solves `A x = b` from the initial guess in `x` with a general symmetric positive definite
/// preconditioner: `precondition(r, z)` writes `z = M^-1 r`. Unknowns with a zero row in
/// `M^-1` keep their initial value, as with [`conjugate_gradient`].
pub fn preconditioned_conjugate_gradient<T: Unknown>(
    row: impl Rows<T>,
    precondition: impl Fn(&[T], &mut [T]),
    b: &[T],
    x: &mut [T],
    tolerance: f64,
    max_iterations: usize,
) -> SolveReport {
    solve(row, Preconditioner::General(&precondition), b, x, tolerance, max_iterations)
}

/// How `z = M^-1 r` is formed.
enum Preconditioner<'a, T> {
    /// A diagonal, applied inside the fused update pass.
    Jacobi(&'a [T]),
    /// Any SPD operator, applied after the update pass.
    General(&'a dyn Fn(&[T], &mut [T])),
}

/// The CG iteration of both entry points: the same set-up, stopping rule and breakdown
/// checks; only where `z` is formed differs.
fn solve<T: Unknown>(
    row: impl Rows<T>,
    preconditioner: Preconditioner<'_, T>,
    b: &[T],
    x: &mut [T],
    tolerance: f64,
    max_iterations: usize,
) -> SolveReport {
    let n = b.len();
    let norm_b = dot(b, b).sqrt();
    if norm_b == 0.0 || n == 0 {
        x.par_iter_mut().for_each(|v| *v = T::zero());
        return SolveReport::finished(0, 0.0, 1.0, tolerance, 0);
    }
    let mut product = vec![T::zero(); n];
    apply_dot(&row, x, &mut product);
    let mut residual: Vec<T> =
        b.par_iter().zip(&product).map(|(&bi, &ai)| bi.add_scaled(-1.0, ai)).collect();
    let mut z: Vec<T> = match preconditioner {
        Preconditioner::Jacobi(m) => {
            residual.par_iter().zip(m).map(|(&r, &m)| r.component_mul(m)).collect()
        }
        Preconditioner::General(precondition) => {
            let mut z = vec![T::zero(); n];
            precondition(&residual, &mut z);
            z
        }
    };
    let jacobi = match preconditioner {
        Preconditioner::Jacobi(m) => Some(m),
        Preconditioner::General(_) => None,
    };
    let mut direction = z.clone();
    let mut rz = dot(&residual, &z);
    let mut norm_r = dot(&residual, &residual).sqrt();
    let mut iterations = 0;
    while norm_r > tolerance * norm_b && iterations < max_iterations {
        let curvature = apply_dot(&row, &direction, &mut product);
        if curvature.is_nan() || curvature <= 0.0 {
            break;
        }
        let alpha = rz / curvature;
        // One pass for the updates of x and r and the reduction r.r (with Jacobi also z and
        // r.z): the vector operations are memory-bound, and separate passes read the arrays
        // five times. Chunked like `sum_over`, so the sums do not depend on the thread count.
        let updates = x
            .par_chunks_mut(CHUNK)
            .zip(residual.par_chunks_mut(CHUNK))
            .zip(z.par_chunks_mut(CHUNK))
            .zip(direction.par_chunks(CHUNK))
            .zip(product.par_chunks(CHUNK))
            .enumerate();
        let partial: Vec<(f64, f64)> = updates
            .map(|(c, ((((x, r), z), d), q))| {
                let (mut rz, mut rr) = (0.0, 0.0);
                let diagonal = jacobi.map(|m| &m[c * CHUNK..]);
                for k in 0..x.len() {
                    x[k] = x[k].add_scaled(alpha, d[k]);
                    r[k] = r[k].add_scaled(-alpha, q[k]);
                    rr += r[k].dot(&r[k]);
                    if let Some(m) = diagonal {
                        z[k] = r[k].component_mul(m[k]);
                        rz += r[k].dot(&z[k]);
                    }
                }
                (rz, rr)
            })
            .collect();
        let rz_next = match preconditioner {
            Preconditioner::Jacobi(_) => partial.iter().map(|p| p.0).sum(),
            Preconditioner::General(precondition) => {
                precondition(&residual, &mut z);
                dot(&residual, &z)
            }
        };
        let beta = rz_next / rz;
        rz = rz_next;
        direction.par_chunks_mut(CHUNK).zip(z.par_chunks(CHUNK)).for_each(|(d, z)| {
            for (d, &zi) in d.iter_mut().zip(z) {
                *d = zi.add_scaled(beta, *d);
            }
        });
        norm_r = partial.iter().map(|p| p.1).sum::<f64>().sqrt();
        iterations += 1;
        if !norm_r.is_finite() {
            break;
        }
    }
    SolveReport::finished(iterations, norm_r, norm_b, tolerance, 0)
}

/// The coarse level of an additive two-level preconditioner `M^-1 = D^-1 + P A_c^-1 P^T`
/// whose prolongation `P` is piecewise constant: each unknown belongs to one aggregate or to
/// none ([`NO_AGGREGATE`]).
pub trait CoarseSpace: Sync {
    /// The aggregate of every unknown.
    fn aggregates(&self) -> &[u32];
    /// Number of aggregates.
    fn aggregate_count(&self) -> usize;
    /// `coarse = P^T r`: the sum of `r` over the members of each aggregate.
    fn restrict(&self, r: &[f64], coarse: &mut [f64]);
    /// `coarse = A_c^-1 coarse`.
    fn solve_in_place(&self, coarse: &mut [f64]);
}

/// The aggregate of an unknown that belongs to none.
pub const NO_AGGREGATE: u32 = u32::MAX;

/// Solves `A x = b` from the initial guess in `x`, preconditioned by Jacobi plus a coarse
/// correction, `z = D^-1 r + P A_c^-1 P^T r` (`inverse_diagonal` 0 freezes an unknown, as
/// with [`conjugate_gradient`]).
///
/// The same iteration as [`preconditioned_conjugate_gradient`] with that preconditioner,
/// arranged so that an iteration makes as many passes over the unknowns as Jacobi's: `z` is
/// never stored. With `c = A_c^-1 P^T r`, `r . z = sum_i r_i^2 / d_i + c . P^T r`, so the
/// update pass sums the first term, the coarse vectors give the second, and the direction
/// pass forms `z_i = r_i / d_i + c_a(i)` as it writes `p = z + beta p`. On a scene of a
/// thousand particles each parallel pass costs about as much as the work it does, so the
/// general path's three extra passes (restrict, prolong, `r . z`) used to eat what the coarse
/// level saved in iterations (docs/BENCHMARKS.md, "Two-level pressure preconditioner").
pub fn two_level_conjugate_gradient(
    row: impl Rows<f64>,
    inverse_diagonal: &[f64],
    coarse: &impl CoarseSpace,
    b: &[f64],
    x: &mut [f64],
    tolerance: f64,
    max_iterations: usize,
) -> SolveReport {
    let n = b.len();
    let norm_b = dot(b, b).sqrt();
    if norm_b == 0.0 || n == 0 {
        x.par_iter_mut().for_each(|v| *v = 0.0);
        return SolveReport::finished(0, 0.0, 1.0, tolerance, coarse.aggregate_count());
    }
    let aggregates = coarse.aggregates();
    let mut product = vec![0.0; n];
    apply_dot(&row, x, &mut product);
    let mut residual: Vec<f64> = b.par_iter().zip(&product).map(|(&bi, &ai)| bi - ai).collect();
    let mut correction = vec![0.0; coarse.aggregate_count()];
    let mut restricted = vec![0.0; coarse.aggregate_count()];
    // `c = A_c^-1 P^T r` into `correction`, and `c . P^T r`.
    let coarse_solve = |residual: &[f64], restricted: &mut [f64], correction: &mut [f64]| {
        coarse.restrict(residual, restricted);
        correction.copy_from_slice(restricted);
        coarse.solve_in_place(correction);
        correction.iter().zip(&*restricted).map(|(c, r)| c * r).sum::<f64>()
    };
    let mut rz = coarse_solve(&residual, &mut restricted, &mut correction)
        + sum_over(n, |i| residual[i] * residual[i] * inverse_diagonal[i]);
    let prolonged = |i: usize, correction: &[f64]| match aggregates[i] {
        NO_AGGREGATE => 0.0,
        a => correction[a as usize],
    };
    let mut direction: Vec<f64> = (0..n)
        .into_par_iter()
        .map(|i| inverse_diagonal[i] * residual[i] + prolonged(i, &correction))
        .collect();
    let mut norm_r = dot(&residual, &residual).sqrt();
    let mut iterations = 0;
    while norm_r > tolerance * norm_b && iterations < max_iterations {
        let curvature = apply_dot(&row, &direction, &mut product);
        if curvature.is_nan() || curvature <= 0.0 {
            break;
        }
        let alpha = rz / curvature;
        let partial: Vec<(f64, f64)> = x
            .par_chunks_mut(CHUNK)
            .zip(residual.par_chunks_mut(CHUNK))
            .zip(direction.par_chunks(CHUNK))
            .zip(product.par_chunks(CHUNK))
            .enumerate()
            .map(|(c, (((x, r), d), q))| {
                let (mut rz, mut rr) = (0.0, 0.0);
                let m = &inverse_diagonal[c * CHUNK..];
                for k in 0..x.len() {
                    x[k] += alpha * d[k];
                    r[k] -= alpha * q[k];
                    rr += r[k] * r[k];
                    rz += r[k] * r[k] * m[k];
                }
                (rz, rr)
            })
            .collect();
        let rz_next = partial.iter().map(|p| p.0).sum::<f64>()
            + coarse_solve(&residual, &mut restricted, &mut correction);
        let beta = rz_next / rz;
        rz = rz_next;
        let correction = &correction;
        direction.par_chunks_mut(CHUNK).zip(residual.par_chunks(CHUNK)).enumerate().for_each(
            |(c, (d, r))| {
                for (k, (d, &ri)) in d.iter_mut().zip(r).enumerate() {
                    let i = c * CHUNK + k;
                    *d = inverse_diagonal[i] * ri + prolonged(i, correction) + beta * *d;
                }
            },
        );
        norm_r = partial.iter().map(|p| p.1).sum::<f64>().sqrt();
        iterations += 1;
        if !norm_r.is_finite() {
            break;
        }
    }
    SolveReport::finished(iterations, norm_r, norm_b, tolerance, coarse.aggregate_count())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_one_dimensional_poisson_problem() {
        // -u'' = 1 on (0,1), u(0)=u(1)=0, second-order stencil: u_i = x(1-x)/2 exactly.
        let n = 99;
        let h = 1.0 / (n + 1) as f64;
        let apply = |i: usize, p: &[f64]| {
            let left = if i > 0 { p[i - 1] } else { 0.0 };
            let right = if i + 1 < n { p[i + 1] } else { 0.0 };
            (2.0 * p[i] - left - right) / (h * h)
        };
        let inverse = vec![h * h / 2.0; n];
        let b = vec![1.0; n];
        let mut x = vec![0.0; n];
        let report = conjugate_gradient(apply, &inverse, &b, &mut x, 1e-12, 500);
        assert!(report.converged, "{report:?}");
        for (i, &u) in x.iter().enumerate() {
            let xi = (i + 1) as f64 * h;
            assert!((u - xi * (1.0 - xi) / 2.0).abs() < 1e-9);
        }
        // Warm start from the solution: no iteration needed.
        let again = conjugate_gradient(apply, &inverse, &b, &mut x, 1e-9, 500);
        assert_eq!(again.iterations, 0);
    }

    #[test]
    fn chunked_sum_is_independent_of_the_thread_count() {
        let values: Vec<f64> = (0..100_000).map(|i| ((i as f64) * 0.37).sin() * 1e-3).collect();
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let two = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        let a = one.install(|| sum_over(values.len(), |i| values[i]));
        let b = two.install(|| sum_over(values.len(), |i| values[i]));
        assert_eq!(a.to_bits(), b.to_bits());
    }
}
