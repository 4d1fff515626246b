//! Particle shifting (Lind et al. 2012, with the velocity-scaled diffusion coefficient of
//! Skillen et al. 2013).
//!
//! Projection methods move particles along streamlines, which cluster and open voids until
//! the kernel sums degrade. Shifting moves each particle down the gradient of the particle
//! concentration, `dr_i = -A h |v_i| dt grad C_i`, a diffusion of the particle positions whose
//! coefficient scales with the distance travelled in the step (so a fluid at rest is never
//! shifted). In the free-surface region the component along the surface normal
//! `n = -grad C / |grad C|` is removed, otherwise shifting would pull the surface particles
//! inward and shrink the volume. The shift is capped at `max_fraction * r0`.

use super::Vector;
use rayon::prelude::*;

/// Shift displacements of the fluid particles.
#[allow(clippy::too_many_arguments)]
pub fn displacements<const D: usize>(
    concentration_gradient: &[Vector<D>],
    velocity: &[Vector<D>],
    surface_region: &[bool],
    coefficient: f64,
    smoothing_length: f64,
    dt: f64,
    spacing: f64,
    max_fraction: f64,
) -> Vec<Vector<D>> {
    let cap = max_fraction * spacing;
    concentration_gradient
        .par_iter()
        .zip(velocity)
        .zip(surface_region)
        .map(|((gradient, v), &near_surface)| {
            let mut shift = -gradient * (coefficient * smoothing_length * v.norm() * dt);
            if near_surface {
                let norm = gradient.norm();
                if norm > 0.0 {
                    let n = gradient / norm;
                    shift -= n * n.dot(&shift);
                }
            }
            let length = shift.norm();
            if length > cap { shift * (cap / length) } else { shift }
        })
        .collect()
}

/// Closest approach of two fluid particles, in units of r0, that [`separate_close_pairs`]
/// allows. A regular lattice has its nearest neighbours at r0.
pub const MIN_PAIR_DISTANCE: f64 = 0.5;

/// Pairwise collision safeguard (the collision model of MPS/ISPH codes, e.g. Lee et al. 2011),
/// applied after the corrector: two fluid particles closer than `MIN_PAIR_DISTANCE r0` are
/// moved apart symmetrically along their line of centres to that distance and lose their
/// approaching relative velocity (a perfectly inelastic contact, momentum conserving). The
/// kernel gradient vanishes at zero distance, so neither the pressure nor shifting can part two
/// nearly coincident particles; in a thin Bingham film such pairs accumulate and then release
/// their pressure impulse on a single particle. Pairs come from the step's neighbour list
/// (`offset = x_i - x_j` at the start of the step); each particle takes half of each pair's
/// correction, all pairs at once (Jacobi), so the result does not depend on the order.
/// Returns the number of particles moved.
///
/// `max_displacement` bounds how far any fluid particle moved over the step (`f64::INFINITY`
/// when unknown). A pair can only have come closer than `limit` if it started closer than
/// `limit + 2 max_displacement` (the triangle inequality), so the pairs beyond that, most of a
/// neighbourhood, are passed over on their stored offset without gathering `x_j` and `v_j`.
/// The test is conservative by a margin far above the rounding, so the moves are the same to
/// the bit as with every pair visited (test `the_displacement_bound_changes_no_move`).
pub fn separate_close_pairs<const D: usize>(
    list: &super::neighbours::NeighbourList<D>,
    periodicity: &super::neighbours::Periodicity<D>,
    positions: &mut [Vector<D>],
    velocities: &mut [Vector<D>],
    spacing: f64,
    max_displacement: f64,
) -> usize {
    let limit = MIN_PAIR_DISTANCE * spacing;
    // With a margin over the rounding of `limit^2`: a pair beyond it is beyond `limit`, so
    // the square root and the exact test run only for the few pairs that may be close.
    let limit2 = limit * limit * (1.0 + 1e-9);
    let reach = (limit + 2.0 * max_displacement) * (1.0 + 1e-9) + 1e-9 * spacing;
    let reach2 = reach * reach;
    let corrections: Vec<Option<(Vector<D>, Vector<D>)>> = (0..list.len())
        .into_par_iter()
        .map(|i| {
            let mut dx = Vector::<D>::zeros();
            let mut dv = Vector::<D>::zeros();
            let mut touched = false;
            let mut visit = |k: usize, xj: Vector<D>, vj: Vector<D>| {
                let r = periodicity.difference(&positions[i], &xj);
                if r.norm_squared() >= limit2 {
                    return;
                }
                let distance = r.norm();
                if distance >= limit {
                    return;
                }
                // Coincident particles part along their separation at the start of the step.
                let direction = if distance > 1e-9 * spacing {
                    r / distance
                } else {
                    let old = list.offset[k];
                    let norm = old.norm();
                    if norm > 0.0 { old / norm } else { return }
                };
                dx += direction * (0.5 * (limit - distance));
                let approach = (velocities[i] - vj).dot(&direction);
                if approach < 0.0 {
                    dv -= direction * (0.5 * approach);
                }
                touched = true;
            };
            let within_reach = |k: usize| list.offset[k].norm_squared() < reach2;
            for k in list.direct_pairs(i).filter(|&k| within_reach(k)) {
                let j = list.index[k] as usize;
                visit(k, positions[j], velocities[j]);
            }
            for k in list.image_pairs(i).filter(|&k| within_reach(k)) {
                let j = list.index[k] as usize;
                let xj = periodicity.mirrors.reflect(list.image[k], &positions[j]);
                visit(k, xj, list.seen_velocity(k, &velocities[j]));
            }
            touched.then_some((dx, dv))
        })
        .collect();
    let mut moved = 0;
    for (i, c) in corrections.into_iter().enumerate() {
        if let Some((dx, dv)) = c {
            positions[i] += dx;
            periodicity.wrap(&mut positions[i]);
            velocities[i] += dv;
            periodicity.reflect_back(&mut positions[i], &mut velocities[i]);
            moved += 1;
        }
    }
    moved
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shift_moves_down_the_gradient_and_keeps_the_surface() {
        let g = [Vector::<2>::new(0.0, 2.0), Vector::<2>::new(1.0, 1.0)];
        let v = [Vector::<2>::new(1.0, 0.0); 2];
        let s = displacements(&g, &v, &[false, true], 2.0, 0.01, 0.001, 0.01, 0.2);
        assert!(s[0][1] < 0.0 && s[0][0] == 0.0);
        // Surface particle: normal component (along (1,1)) removed.
        assert!((s[1][0] + s[1][1]).abs() < 1e-15);
        let at_rest =
            displacements(&g, &[Vector::<2>::zeros(); 2], &[false; 2], 2.0, 0.01, 0.1, 0.01, 0.2);
        assert_eq!(at_rest[0], Vector::<2>::zeros());
        let big = displacements(
            &g,
            &[Vector::<2>::new(1e6, 0.0); 2],
            &[false; 2],
            2.0,
            0.01,
            0.1,
            0.01,
            0.2,
        );
        assert!((big[0].norm() - 0.002).abs() < 1e-12);
    }

    #[test]
    fn close_pairs_part_to_half_a_spacing_and_keep_their_momentum() {
        use super::super::kernel::Wendland;
        use super::super::neighbours::{CellGrid, NeighbourList, Periodicity};
        let r0 = 0.01;
        let mut positions = vec![
            Vector::<2>::new(0.0, 0.0),
            Vector::<2>::new(0.1 * r0, 0.0),
            Vector::<2>::new(0.0, 2.0 * r0),
        ];
        let mut velocities = vec![
            Vector::<2>::new(1.0, 0.5),
            Vector::<2>::new(-1.0, 0.0),
            Vector::<2>::new(0.0, -0.3),
        ];
        let momentum: Vector<2> = velocities.iter().sum();
        let kernel = Wendland::<2>::new(1.5 * r0);
        let p = Periodicity { axes: [None, None], mirrors: Default::default() };
        let grid = CellGrid::build(&positions, 0..3, kernel.support(), &p).unwrap();
        let list = NeighbourList::build(&positions, 3, &[&grid], &kernel, r0 * r0, &p);
        let moved =
            separate_close_pairs(&list, &p, &mut positions, &mut velocities, r0, f64::INFINITY);
        assert_eq!(moved, 2);
        assert!(((positions[1] - positions[0]).norm() - MIN_PAIR_DISTANCE * r0).abs() < 1e-15);
        // The approaching x velocities are gone, the rest untouched.
        assert!(velocities[0][0].abs() < 1e-15 && velocities[1][0].abs() < 1e-15);
        assert_eq!(velocities[0][1], 0.5);
        assert_eq!(positions[2], Vector::<2>::new(0.0, 2.0 * r0));
        let after: Vector<2> = velocities.iter().sum();
        assert!((after - momentum).norm() < 1e-15);
    }

    #[test]
    fn the_displacement_bound_changes_no_move() {
        use super::super::neighbours::{Periodicity, fluid_only_list};
        // A jittered lattice, every particle then moved by up to `step` in a pseudo-random
        // direction: many pairs come closer than the limit, most stay far beyond its reach.
        let r0 = 0.01;
        let step = 0.3 * r0;
        let mut seed = 12345u64;
        let mut random = move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut start = Vec::new();
        for a in 0..20 {
            for b in 0..20 {
                let jitter = Vector::<2>::new(random(), random()) * (0.6 * r0);
                start.push(Vector::<2>::new(a as f64 * r0, b as f64 * r0) + jitter);
            }
        }
        let n = start.len();
        let p = Periodicity::default();
        let list = fluid_only_list(&start, 1.5 * r0, r0 * r0);
        let moved: Vec<Vector<2>> = start
            .iter()
            .map(|x| {
                let d = Vector::<2>::new(random(), random());
                x + d * (step * random().abs() * 2.0 / d.norm().max(1e-12))
            })
            .collect();
        let bound = moved.iter().zip(&start).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
        let velocities: Vec<Vector<2>> =
            (0..n).map(|_| Vector::<2>::new(random(), random())).collect();
        let (mut x_all, mut v_all) = (moved.clone(), velocities.clone());
        let all = separate_close_pairs(&list, &p, &mut x_all, &mut v_all, r0, f64::INFINITY);
        let (mut x_bound, mut v_bound) = (moved, velocities);
        let bounded = separate_close_pairs(&list, &p, &mut x_bound, &mut v_bound, r0, bound);
        assert!(all > 20, "the cloud should have close pairs to separate ({all})");
        assert_eq!(all, bounded);
        assert_eq!(x_all, x_bound);
        assert_eq!(v_all, v_bound);
    }
}
