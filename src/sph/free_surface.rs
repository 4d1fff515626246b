//! Free-surface detection for the Dirichlet condition p = 0 (thesis §7.3, condition 1).
//!
//! A particle is on the free surface when the divergence of position
//! `sum_j V_j (x_j - x_i) . grad W_ij`, which equals the dimension D inside the fluid and
//! drops to about D/2 on a flat surface, falls below a threshold (Lee et al. 2008: 1.5 in 2D,
//! 2.4 in 3D). Wall particles count as neighbours, so the fluid in contact with a wall is not
//! taken for a surface. The "surface region" adds the fluid neighbours of surface particles;
//! shifting removes the normal component there and the volume measure treats it as nominal.

use super::neighbours::NeighbourList;
use rayon::prelude::*;

/// Lee et al.'s threshold for dimension `D`.
pub fn default_threshold(dimension: usize) -> f64 {
    if dimension == 2 { 1.5 } else { 2.4 }
}

/// Surface flags and surface-region flags of the fluid particles.
pub fn classify<const D: usize>(
    list: &NeighbourList<D>,
    position_divergence: &[f64],
    threshold: f64,
) -> (Vec<bool>, Vec<bool>) {
    let surface: Vec<bool> = position_divergence.par_iter().map(|&d| d < threshold).collect();
    with_region(list, surface)
}

/// As [`classify`], but a particle whose kernel number density reaches `reference` (that of a
/// complete neighbourhood at rest) is never a surface particle, whatever its divergence of
/// position. Particles crowded together, in a thin film on a wall or at a plate's edge, have a
/// low divergence of position (a close neighbour adds little to `r . grad W`) but an excess
/// number density; taken for surface they would get p = 0, so nothing would push them apart,
/// and they kept clustering until the film collapsed onto the wall (measured in the 2D L-box:
/// 860 pairs closer than r0/2 at t = 0.9 s) and launched particles out of the fluid.
pub fn classify_with_density<const D: usize>(
    list: &NeighbourList<D>,
    position_divergence: &[f64],
    threshold: f64,
    number_density: &[f64],
    reference: f64,
) -> (Vec<bool>, Vec<bool>) {
    let surface: Vec<bool> = position_divergence
        .par_iter()
        .zip(number_density)
        .map(|(&d, &theta)| d < threshold && theta < reference)
        .collect();
    with_region(list, surface)
}

fn with_region<const D: usize>(
    list: &NeighbourList<D>,
    surface: Vec<bool>,
) -> (Vec<bool>, Vec<bool>) {
    let region: Vec<bool> = (0..list.len())
        .into_par_iter()
        .map(|i| surface[i] || list.fluid_pairs(i).any(|k| surface[list.index[k] as usize]))
        .collect();
    (surface, region)
}

#[cfg(test)]
mod tests {
    use super::super::Vector;
    use super::super::correction;
    use super::super::kernel::Wendland;
    use super::super::neighbours::{CellGrid, NeighbourList, Periodicity};
    use super::*;

    #[test]
    fn only_the_top_layer_of_a_block_is_surface() {
        // 30 x 12 block, periodic in x, walls below: the top row and only it is surface.
        let r0 = 1.0;
        let mut positions = Vec::new();
        for j in 0..12 {
            for i in 0..30 {
                positions.push(Vector::<2>::new((i as f64 + 0.5) * r0, (j as f64 + 0.5) * r0));
            }
        }
        let fluid = positions.len();
        for j in 1..4 {
            for i in 0..30 {
                positions.push(Vector::<2>::new((i as f64 + 0.5) * r0, (0.5 - j as f64) * r0));
            }
        }
        let kernel = Wendland::<2>::new(1.5 * r0);
        let p = Periodicity { axes: [Some((0.0, 30.0)), None], mirrors: Default::default() };
        let fg = CellGrid::build(&positions, 0..fluid, kernel.support(), &p).unwrap();
        let wg = CellGrid::build(&positions, fluid..positions.len(), kernel.support(), &p).unwrap();
        let list = NeighbourList::build(&positions, fluid, &[&fg, &wg], &kernel, 1.0, &p);
        let g = correction::compute(&list, 1.0, kernel.value(0.0), kernel.value(r0), 0.1);
        let (surface, region) = classify(&list, &g.position_divergence, default_threshold(2));
        for i in 0..fluid {
            assert_eq!(
                surface[i],
                i / 30 == 11,
                "row {} divr {}",
                i / 30,
                g.position_divergence[i]
            );
            if i / 30 < 9 {
                assert!(!region[i]);
            }
        }
        // A flat surface has a truncated number density, so the density condition keeps it;
        // a top-row particle as crowded as the bulk is not surface.
        let reference = kernel.lattice_number_density(r0);
        let (same, _) = classify_with_density(
            &list,
            &g.position_divergence,
            default_threshold(2),
            &g.number_density,
            reference,
        );
        assert_eq!(same, surface);
        let crowded = 11 * 30 + 7;
        assert!(g.number_density[crowded] < 0.8 * reference, "{}", g.number_density[crowded]);
        let mut density = g.number_density.clone();
        density[crowded] = reference;
        let (flags, _) = classify_with_density(
            &list,
            &g.position_divergence,
            default_threshold(2),
            &density,
            reference,
        );
        assert!(!flags[crowded] && flags[crowded + 1]);
    }
}
