//! The measurements of the slump-flow and J-ring tests, taken from particle positions as a
//! technician takes them (EN 12350-8, -12; thesis Eqs. 2.1-2.3).
//!
//! - **Spread diameters** along two perpendicular lines through the centre (x and y): on each
//!   half-line, the particles within a band of the line are binned by distance from the axis,
//!   and the front is the farthest particle of the run of occupied bins that starts at the
//!   centre, plus half a spacing (a particle's cell). A lone splash beyond an empty bin is not
//!   concrete a tape would reach. The spread SF (SF_J) is the mean of the two diameters.
//! - **Heights** (the blocking step's readings) are volume-based, as for the L-box: the
//!   concrete volume within a vertical column of radius `2 r0` around the point, divided by the
//!   column's area; the mirror images of the quarter domain count as the particles they stand
//!   for, so a column on a mirror plane sees its whole area.
//! - **Blocking step** PJ (Eq. 2.3): the thesis defines it from Delta h, the distances from the
//!   ring's top down to the concrete, as `mean(Delta h_x1, x2, y1, y2) - Delta h_0`; with
//!   `Delta h = h_ring - h` this is `h_0 - mean(h_x1, h_x2, h_y1, h_y2)`, the centre's height
//!   above the mean height just outside the ring.

use crate::slump::geometry::OUTER_READING_RADIUS;

/// How the measurements read the particles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reading {
    /// Particle spacing r0, m.
    pub spacing: f64,
    /// Volume of one particle, m^3 (area, m^2, in 2D).
    pub particle_volume: f64,
    /// 3D (a 2D slice has y = 0 and measures along x only).
    pub three_d: bool,
    /// The quarter (half in 2D) with mirror planes x = 0 and y = 0.
    pub symmetric: bool,
}

impl Reading {
    /// The images of a particle the readings count: itself, and on a symmetric domain its
    /// reflections in the planes.
    fn images(&self, p: &[f64; 3]) -> impl Iterator<Item = [f64; 3]> + '_ {
        let [x, y, z] = *p;
        let all = [[x, y, z], [-x, y, z], [x, -y, z], [-x, -y, z]];
        let count = match (self.symmetric, self.three_d) {
            (false, _) => 1,
            (true, false) => 2,
            (true, true) => 4,
        };
        all.into_iter().take(count)
    }

    /// Distance from the centre to the front along the half-line from the axis in the
    /// horizontal direction `direction` (unit, (x, y)), m; 0 when no concrete is on it.
    pub fn front(&self, positions: &[[f64; 3]], direction: [f64; 2]) -> f64 {
        let r0 = self.spacing;
        let band = 2.0 * r0;
        let bin = 2.0 * r0;
        let mut occupied: Vec<f64> = Vec::new();
        for p in positions {
            for q in self.images(p) {
                let along = q[0] * direction[0] + q[1] * direction[1];
                let across = if self.three_d {
                    (q[0] * direction[1] - q[1] * direction[0]).abs()
                } else {
                    0.0
                };
                if along < 0.0 || across > band {
                    continue;
                }
                let k = (along / bin) as usize;
                if occupied.len() <= k {
                    occupied.resize(k + 1, -1.0);
                }
                occupied[k] = occupied[k].max(along);
            }
        }
        let run = occupied.iter().take_while(|&&d| d >= 0.0).count();
        if run == 0 { 0.0 } else { occupied[run - 1] + 0.5 * r0 }
    }

    /// The diameters along x and y, m: each the sum of its two half-lines' fronts.
    pub fn diameters(&self, positions: &[[f64; 3]]) -> (f64, f64) {
        let d = |a: [f64; 2]| self.front(positions, a) + self.front(positions, [-a[0], -a[1]]);
        let dx = d([1.0, 0.0]);
        let dy = if self.three_d { d([0.0, 1.0]) } else { dx };
        (dx, dy)
    }

    /// Mean height of the concrete over the column of radius `2 r0` around the point
    /// `(x, y)` of the plate, m.
    pub fn height_at(&self, positions: &[[f64; 3]], x: f64, y: f64) -> f64 {
        let a = 2.0 * self.spacing;
        let mut count = 0usize;
        for p in positions {
            for q in self.images(p) {
                let inside = if self.three_d {
                    (q[0] - x).hypot(q[1] - y) < a
                } else {
                    (q[0] - x).abs() < a
                };
                count += inside as usize;
            }
        }
        let area = if self.three_d { std::f64::consts::PI * a * a } else { 2.0 * a };
        count as f64 * self.particle_volume / area
    }

    /// The J-ring's blocking step PJ (Eq. 2.3), m, and the height at the centre, m.
    pub fn blocking_step(&self, positions: &[[f64; 3]]) -> (f64, f64) {
        let h0 = self.height_at(positions, 0.0, 0.0);
        let r = OUTER_READING_RADIUS;
        let outside = [(r, 0.0), (-r, 0.0), (0.0, r), (0.0, -r)]
            .iter()
            .map(|&(x, y)| self.height_at(positions, x, y))
            .sum::<f64>()
            / 4.0;
        (h0 - outside, h0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A uniform disc of concrete of radius `radius` and thickness `h`, on the quarter
    /// lattice.
    fn disc(radius: f64, h: f64, r0: f64) -> Vec<[f64; 3]> {
        let n = (radius / r0).ceil() as i64;
        let layers = (h / r0).round() as i64;
        let mut out = Vec::new();
        for k in 0..layers {
            for j in -n..0 {
                for i in -n..0 {
                    let (x, y) = ((i as f64 + 0.5) * r0, (j as f64 + 0.5) * r0);
                    if x.hypot(y) < radius {
                        out.push([x, y, (k as f64 + 0.5) * r0]);
                    }
                }
            }
        }
        out
    }

    #[test]
    fn a_disc_reads_its_diameter_and_thickness_and_no_blocking_step() {
        let r0 = 0.01;
        let reading =
            Reading { spacing: r0, particle_volume: r0.powi(3), three_d: true, symmetric: true };
        let mut concrete = disc(0.3, 0.02, r0);
        let (dx, dy) = reading.diameters(&concrete);
        // The front is the outermost node plus half a cell: within half a spacing of 0.6 m.
        assert!((dx - 0.6).abs() <= r0 && (dy - 0.6).abs() <= r0, "{dx} {dy}");
        let (pj, h0) = reading.blocking_step(&concrete);
        assert!((h0 - 0.02).abs() < 0.002, "centre height {h0}");
        assert!(pj.abs() < 0.002, "a flat disc has no step: {pj}");
        // A splash beyond an empty bin does not move the front.
        concrete.push([-0.5, -0.005, 0.005]);
        assert_eq!(reading.diameters(&concrete).0, dx);
    }
}
