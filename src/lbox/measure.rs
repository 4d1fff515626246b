//! The measurements of the L-box test, taken from particle positions as a technician would
//! take them (lbox.md "Outputs and how they are measured").
//!
//! The fluid is given as samples: centre position and volume (in a 2D mid-plane slice the
//! "volume" is the particle's area and `cross_width` is 1). Depths are volume-based — the
//! concrete volume in a window divided by the window's footprint — which equals the mean depth
//! across the width that several ruler readings average to, and is insensitive to the
//! particle-scale roughness of the free surface. A particle counts in a window with the
//! fraction of its cell (side = `spacing`) that lies inside the window, so the depth varies
//! smoothly as particles cross window edges.

use crate::lbox::geometry::LboxGeometry;

/// A fluid particle as the measurements see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FluidSample {
    /// Centre, m (x along the channel from the gate, y across, z up).
    pub position: [f64; 3],
    /// Volume, m^3 (area, m^2, in a 2D slice).
    pub volume: f64,
}

/// A coarse aggregate as the measurements see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AggregateSample {
    /// Centre, m.
    pub position: [f64; 3],
    /// Diameter, m.
    pub diameter: f64,
    /// Index of its size class (0 = largest, as in `aggregates::thesis_classes`).
    pub class: usize,
}

/// How the measurements are taken; defaults follow lbox.md.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasureSettings {
    /// Initial particle spacing r0, m: the size of a particle's cell.
    pub spacing: f64,
    /// Width the volumes are spread over: the channel width in 3D, 1 in a 2D slice.
    pub cross_width: f64,
    /// Length of the window next to the end wall over which H2 is averaged, m.
    pub h2_window: f64,
    /// Bin length for the flow front, in spacings: the body must be contiguous at this scale.
    pub front_bin_spacings: f64,
    /// Particles a front bin needs to count as concrete (a lone splash does not).
    pub front_min_particles: usize,
    /// y of the longitudinal sections A-A and B-B (Fig. 7.9b), m.
    pub sections_y: [f64; 2],
}

impl MeasureSettings {
    /// Settings for a 3D run of the given geometry and spacing.
    pub fn new_3d(geometry: &LboxGeometry, spacing: f64) -> Self {
        MeasureSettings {
            spacing,
            cross_width: geometry.width,
            h2_window: 0.03_f64.max(2.0 * spacing),
            front_bin_spacings: 2.0,
            front_min_particles: 3,
            sections_y: [0.050, 0.150],
        }
    }

    /// Settings for a 2D mid-plane slice (volumes are areas per unit width).
    pub fn new_2d(geometry: &LboxGeometry, spacing: f64) -> Self {
        MeasureSettings {
            cross_width: 1.0,
            front_min_particles: 2,
            ..Self::new_3d(geometry, spacing)
        }
    }
}

/// Fraction of the interval `[centre - half, centre + half]` inside `[lo, hi]`.
fn overlap_fraction(centre: f64, half: f64, lo: f64, hi: f64) -> f64 {
    let a = (centre - half).max(lo);
    let b = (centre + half).min(hi);
    ((b - a) / (2.0 * half)).clamp(0.0, 1.0)
}

/// Mean concrete depth over `x in [x_lo, x_hi]` across the full width: volume / footprint.
pub fn mean_depth(fluid: &[FluidSample], settings: &MeasureSettings, x_lo: f64, x_hi: f64) -> f64 {
    let half = 0.5 * settings.spacing;
    let volume: f64 =
        fluid.iter().map(|p| p.volume * overlap_fraction(p.position[0], half, x_lo, x_hi)).sum();
    volume / ((x_hi - x_lo) * settings.cross_width)
}

/// H1: mean depth at the gate end, over the hopper footprint x in [-hopper_length, 0].
pub fn h1(fluid: &[FluidSample], geometry: &LboxGeometry, settings: &MeasureSettings) -> f64 {
    mean_depth(fluid, settings, -geometry.hopper_length, 0.0)
}

/// H2: mean depth next to the end wall, over x in [L - h2_window, L].
pub fn h2(fluid: &[FluidSample], geometry: &LboxGeometry, settings: &MeasureSettings) -> f64 {
    let end = geometry.channel_length;
    mean_depth(fluid, settings, end - settings.h2_window, end)
}

/// The free-surface profile: mean depth across the width against x, in windows of length
/// `bin` from the hopper's back wall to the end wall (x in [-hopper_length, channel_length]).
/// Each entry is (window centre, mean depth), m; the depth is [`mean_depth`] of the window, so
/// the profile's integral times the width is the concrete volume.
pub fn surface_profile(
    fluid: &[FluidSample],
    geometry: &LboxGeometry,
    settings: &MeasureSettings,
    bin: f64,
) -> Vec<(f64, f64)> {
    let start = -geometry.hopper_length;
    let length = geometry.hopper_length + geometry.channel_length;
    if bin.is_nan() || bin <= 0.0 || !length.is_finite() {
        return Vec::new();
    }
    let n = (length / bin).round().max(1.0) as usize;
    let width = length / n as f64;
    (0..n)
        .map(|k| {
            let lo = start + k as f64 * width;
            (lo + 0.5 * width, mean_depth(fluid, settings, lo, lo + width))
        })
        .collect()
}

/// Flow front x_f: how far the body of concrete has advanced from the gate, m.
///
/// The channel is cut into bins of `front_bin_spacings * spacing`; starting at the gate, bins
/// holding at least `front_min_particles` particles are followed while contiguous, and the
/// front is the leading cell edge (centre + spacing/2) of the furthest particle in the last
/// such bin. A particle splashed ahead of the body, or a thin trickle of fewer particles than
/// a bin needs, does not move the front. Returns 0 while no concrete has passed the gate.
pub fn flow_front(
    fluid: &[FluidSample],
    geometry: &LboxGeometry,
    settings: &MeasureSettings,
) -> f64 {
    let bin = settings.front_bin_spacings * settings.spacing;
    let n_bins = (geometry.channel_length / bin).ceil() as usize + 1;
    let mut counts = vec![0usize; n_bins];
    let mut furthest = vec![f64::NEG_INFINITY; n_bins];
    for p in fluid {
        let x = p.position[0];
        if !(0.0..=geometry.channel_length + bin).contains(&x) {
            continue;
        }
        let k = ((x / bin) as usize).min(n_bins - 1);
        counts[k] += 1;
        furthest[k] = furthest[k].max(x);
    }
    let mut front = 0.0;
    for k in 0..n_bins {
        if counts[k] < settings.front_min_particles {
            break;
        }
        front = furthest[k] + 0.5 * settings.spacing;
    }
    front.min(geometry.channel_length)
}

/// Records the first times the front reaches given distances, interpolating linearly between
/// observations (t200, t400 of lbox.md; -1 until reached).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ArrivalTimes {
    /// Distances from the gate, m.
    pub distances: Vec<f64>,
    /// First arrival time for each distance, s; -1 until reached.
    pub times: Vec<f64>,
    last: Option<(f64, f64)>,
}

impl ArrivalTimes {
    /// Watches the front for the given distances (e.g. `[0.2, 0.4]`).
    pub fn new(distances: &[f64]) -> Self {
        ArrivalTimes {
            distances: distances.to_vec(),
            times: vec![-1.0; distances.len()],
            last: None,
        }
    }

    /// Feeds the front position `front` at time `t` (times must not decrease).
    pub fn observe(&mut self, t: f64, front: f64) {
        for (d, time) in self.distances.iter().zip(self.times.iter_mut()) {
            if *time >= 0.0 || front < *d {
                continue;
            }
            *time = match self.last {
                Some((t0, x0)) if x0 < *d && front > x0 => t0 + (d - x0) / (front - x0) * (t - t0),
                _ => t,
            };
        }
        self.last = Some((t, front));
    }
}

/// Aggregate counts per class in the two longitudinal sections and downstream of the bars.
#[derive(Debug, Clone, PartialEq)]
pub struct AggregateCounts {
    /// Mean over sections A-A and B-B of the aggregates each plane cuts, per class.
    pub section_mean: Vec<f64>,
    /// Count per section [A-A, B-B] and class.
    pub per_section: [Vec<usize>; 2],
    /// Aggregates whose centre is downstream of the bars (of the gate when there are none).
    pub passed: Vec<usize>,
}

/// Counts aggregates as lbox.md defines: a sphere counts in a section when the plane
/// y = y_s cuts it (|y - y_s| < d/2) and its centre lies over the channel (0 <= x <= L).
pub fn aggregate_counts(
    aggregates: &[AggregateSample],
    n_classes: usize,
    geometry: &LboxGeometry,
    settings: &MeasureSettings,
) -> AggregateCounts {
    let mut per_section = [vec![0usize; n_classes], vec![0usize; n_classes]];
    let mut passed = vec![0usize; n_classes];
    let downstream_of =
        if geometry.bars.count() > 0 { geometry.bar_x + 0.5 * geometry.bar_diameter } else { 0.0 };
    for a in aggregates.iter().filter(|a| a.class < n_classes) {
        let [x, y, _] = a.position;
        if (0.0..=geometry.channel_length).contains(&x) {
            for (s, &ys) in settings.sections_y.iter().enumerate() {
                if (y - ys).abs() < 0.5 * a.diameter {
                    per_section[s][a.class] += 1;
                }
            }
        }
        if x > downstream_of {
            passed[a.class] += 1;
        }
    }
    let section_mean =
        (0..n_classes).map(|k| 0.5 * (per_section[0][k] + per_section[1][k]) as f64).collect();
    AggregateCounts { section_mean, per_section, passed }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A block of particles on a lattice filling x in [x0, x1], z in [0, depth], full width.
    fn block(x0: f64, x1: f64, depth: f64, r0: f64, width: f64) -> Vec<FluidSample> {
        let mut out = Vec::new();
        let (nx, ny, nz) = (
            ((x1 - x0) / r0).round() as usize,
            (width / r0).round() as usize,
            (depth / r0).round() as usize,
        );
        for i in 0..nx {
            for j in 0..ny {
                for k in 0..nz {
                    out.push(FluidSample {
                        position: [
                            x0 + (i as f64 + 0.5) * r0,
                            (j as f64 + 0.5) * r0,
                            (k as f64 + 0.5) * r0,
                        ],
                        volume: r0 * r0 * r0,
                    });
                }
            }
        }
        out
    }

    #[test]
    fn depths_of_a_level_layer_are_exact() {
        let g = LboxGeometry::default();
        let r0 = 0.01;
        let s = MeasureSettings::new_3d(&g, r0);
        let mut fluid = block(-0.1, 0.0, 0.30, r0, g.width);
        fluid.extend(block(0.0, 0.6, 0.08, r0, g.width));
        assert!((h1(&fluid, &g, &s) - 0.30).abs() < 1e-12);
        assert!((h2(&fluid, &g, &s) - 0.08).abs() < 1e-12);
        // A window edge through the middle of particle cells still gives the exact depth.
        assert!((mean_depth(&fluid, &s, 0.1234, 0.2345) - 0.08).abs() < 1e-12);
    }

    #[test]
    fn surface_profile_of_two_level_layers_integrates_to_the_volume() {
        let g = LboxGeometry::default();
        let r0 = 0.01;
        let s = MeasureSettings::new_3d(&g, r0);
        let mut fluid = block(-0.1, 0.0, 0.30, r0, g.width);
        fluid.extend(block(0.0, 0.6, 0.08, r0, g.width));
        let profile = surface_profile(&fluid, &g, &s, 0.025);
        assert_eq!(profile.len(), 28);
        for &(x, depth) in &profile {
            let want = if x < 0.0 { 0.30 } else { 0.08 };
            assert!((depth - want).abs() < 1e-12, "x = {x}: {depth}");
        }
        let volume: f64 = profile.iter().map(|p| p.1 * 0.025 * g.width).sum();
        let exact: f64 = fluid.iter().map(|p| p.volume).sum();
        assert!((volume - exact).abs() < 1e-12 * exact);
        assert!(surface_profile(&fluid, &g, &s, 0.0).is_empty());
    }

    #[test]
    fn a_splashed_particle_does_not_move_the_front() {
        let g = LboxGeometry::default();
        let r0 = 0.01;
        let s = MeasureSettings::new_3d(&g, r0);
        let mut fluid = block(0.0, 0.25, 0.05, r0, g.width);
        assert!((flow_front(&fluid, &g, &s) - 0.25).abs() < 1e-12);
        fluid.push(FluidSample { position: [0.45, 0.1, 0.01], volume: r0.powi(3) });
        assert!((flow_front(&fluid, &g, &s) - 0.25).abs() < 1e-12, "lone splash ignored");
        assert_eq!(flow_front(&block(-0.1, 0.0, 0.5, r0, g.width), &g, &s), 0.0);
    }

    #[test]
    fn arrival_times_interpolate_between_observations() {
        let mut t = ArrivalTimes::new(&[0.2, 0.4]);
        t.observe(0.0, 0.0);
        t.observe(0.5, 0.15);
        assert_eq!(t.times, vec![-1.0, -1.0]);
        t.observe(1.0, 0.25); // crosses 0.2 at 0.5 + 0.05/0.10 * 0.5 = 0.75
        assert!((t.times[0] - 0.75).abs() < 1e-12);
        t.observe(1.2, 0.1); // a retreating measurement does not undo an arrival
        assert!((t.times[0] - 0.75).abs() < 1e-12 && t.times[1] < 0.0);
    }

    #[test]
    fn sections_count_spheres_the_plane_cuts() {
        let g = LboxGeometry::default();
        let s = MeasureSettings::new_3d(&g, 0.01);
        let agg = |x: f64, y: f64, d: f64, class| AggregateSample {
            position: [x, y, 0.05],
            diameter: d,
            class,
        };
        let aggregates = [
            agg(0.3, 0.055, 0.020, 0),  // cut by A-A (|dy| = 5 mm < 10 mm)
            agg(0.3, 0.065, 0.020, 0),  // not cut (15 mm > 10 mm)
            agg(0.3, 0.147, 0.010, 3),  // cut by B-B (|dy| = 3 mm < 5 mm)
            agg(-0.05, 0.05, 0.020, 0), // in the hopper: not over the channel, not passed
            agg(0.02, 0.15, 0.010, 3),  // over the channel but before the bars' downstream face
        ];
        let c = aggregate_counts(&aggregates, 4, &g, &s);
        assert_eq!(c.per_section[0], vec![1, 0, 0, 0]);
        assert_eq!(c.per_section[1], vec![0, 0, 0, 2]);
        assert_eq!(c.section_mean, vec![0.5, 0.0, 0.0, 1.0]);
        assert_eq!(c.passed, vec![2, 0, 0, 1]);
    }
}
