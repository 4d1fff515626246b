//! The slump-flow and J-ring apparatus (EN 12350-8 and EN 12350-12; thesis §2.10.1.1,
//! §2.10.2.1, Figs. 2.4 and 2.6).
//!
//! The Abrams cone is the frustum of EN 12350-2: 200 mm base diameter, 100 mm top, 300 mm
//! high, 5.50 l ([`crate::mix::slump::ABRAMS_CONE_VOLUME`]). It stands on a flat steel plate
//! at least 900 mm square, marked with a 500 mm circle for t500. The J-ring is 16 steel rods,
//! 16 mm in diameter and 100 mm high, on a 300 mm circle (centres), which leaves 42.9 mm
//! between neighbouring rods (the thesis's 42 +- 1 mm).

use std::f64::consts::PI;

/// Radius of the cone's base, m.
pub const CONE_BASE_RADIUS: f64 = 0.100;
/// Radius of the cone's top, m.
pub const CONE_TOP_RADIUS: f64 = 0.050;
/// Height of the cone, m.
pub const CONE_HEIGHT: f64 = 0.300;
/// Half the side of the simulated plate, m: 1 m square, a little larger than the standard's
/// 900 mm minimum, so that the largest spreads (800 mm) stay on it.
pub const PLATE_HALF_SIZE: f64 = 0.500;
/// Diameter of the t500 mark, m.
pub const T500_DIAMETER: f64 = 0.500;
/// J-ring: rods, their diameter, height and the radius of the circle through their centres.
pub const ROD_COUNT: usize = 16;
/// Rod diameter, m.
pub const ROD_DIAMETER: f64 = 0.016;
/// Rod height, m.
pub const ROD_HEIGHT: f64 = 0.100;
/// Radius of the circle of rod centres, m.
pub const RING_RADIUS: f64 = 0.150;
/// Radius at which the blocking step's four outer heights are read ("just outside the
/// ring", EN 12350-12): 17 mm beyond the rods' outer faces.
pub const OUTER_READING_RADIUS: f64 = 0.175;

/// Inner radius of the cone at height `z` above the plate, m.
pub fn cone_radius(z: f64) -> f64 {
    CONE_BASE_RADIUS + (CONE_TOP_RADIUS - CONE_BASE_RADIUS) * z / CONE_HEIGHT
}

/// The cone's volume, m^3 (the frustum, 5.50 l).
pub fn cone_volume() -> f64 {
    let (a, b) = (CONE_BASE_RADIUS, CONE_TOP_RADIUS);
    PI * CONE_HEIGHT / 3.0 * (a * a + a * b + b * b)
}

/// Area of the cone's vertical mid-plane section (the 2D slice's "volume"), m^2.
pub fn cone_section_area() -> f64 {
    (CONE_BASE_RADIUS + CONE_TOP_RADIUS) * CONE_HEIGHT
}

/// `(cos, sin)` of the angle between the cone wall's outward normal and the horizontal: the
/// wall `r = cone_radius(z)` has the normal `(1, -dr/dz)` in the (r, z) plane.
pub fn cone_normal() -> (f64, f64) {
    let slope = (CONE_BASE_RADIUS - CONE_TOP_RADIUS) / CONE_HEIGHT;
    let norm = (1.0 + slope * slope).sqrt();
    (1.0 / norm, slope / norm)
}

/// Signed distance from a point at radius `r`, height `z` to the cone wall, m: negative
/// inside, positive outside (within the cone's height).
pub fn distance_to_cone(r: f64, z: f64) -> f64 {
    (r - cone_radius(z)) * cone_normal().0
}

/// Centres of the J-ring's rods in the plate's plane, m. They stand at the angles
/// `(k + 1/2) 22.5 deg`, so that the two measuring directions (the x and y axes) run through
/// gaps, and the layout is mirror-symmetric about both axes (the quarter domain's planes).
pub fn rod_centres() -> Vec<[f64; 2]> {
    (0..ROD_COUNT)
        .map(|k| {
            let angle = 2.0 * PI * (k as f64 + 0.5) / ROD_COUNT as f64;
            [RING_RADIUS * angle.cos(), RING_RADIUS * angle.sin()]
        })
        .collect()
}

/// Clear gap between neighbouring rods, m (straight line between their surfaces).
pub fn ring_gap() -> f64 {
    2.0 * RING_RADIUS * (PI / ROD_COUNT as f64).sin() - ROD_DIAMETER
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cone_is_the_abrams_cone_and_the_ring_leaves_its_gap() {
        assert!((cone_volume() - crate::mix::slump::ABRAMS_CONE_VOLUME).abs() < 1e-15);
        assert!((cone_volume() - 5.498e-3).abs() < 1e-6, "{}", cone_volume());
        assert!((cone_radius(0.15) - 0.075).abs() < 1e-15);
        // 42 +- 1 mm between rods (thesis §2.10.2.1).
        assert!((ring_gap() - 0.042).abs() < 1e-3, "{}", ring_gap());
        // The normal is a unit vector, and a point on the wall is at distance 0.
        let (c, s) = cone_normal();
        assert!((c * c + s * s - 1.0).abs() < 1e-15);
        assert!(distance_to_cone(cone_radius(0.2), 0.2).abs() < 1e-15);
        // Symmetric about both axes: every rod has its mirror images in the layout.
        let rods = rod_centres();
        for r in &rods {
            for image in [[-r[0], r[1]], [r[0], -r[1]]] {
                assert!(rods.iter().any(|q| (q[0] - image[0]).hypot(q[1] - image[1]) < 1e-12));
            }
        }
    }
}
