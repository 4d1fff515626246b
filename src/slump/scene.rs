//! The slump-flow test as an SPH scene: the steel plate, the Abrams cone that rises off the
//! concrete, and the J-ring's rods (EN 12350-8, -12; geometry in [`super::geometry`]).
//!
//! **Lattice.** Fluid and walls share one cubic lattice of spacing r0 with its nodes at
//! `(k + 1/2) r0` from the plate and from the two vertical planes through the cone's axis,
//! so that a particle's mirror images are lattice nodes too. The fluid is every node inside
//! the cone, the cone wall every node within a wall depth outside it: the nearest fluid and
//! wall particles are a lattice spacing apart however the slanted wall cuts the lattice, and
//! each wall particle carries its true distance to the cone surface and the surface's normal
//! (the Adami mirror and the wall law use those, not the staircase). The spacing is snapped
//! ([`effective_spacing`]) so that the nodes inside the cone hold its volume, within 0.3 %
//! at the spacings of the fit.
//!
//! **Symmetry.** The cone is axisymmetric and the ring's 16 rods are symmetric about both
//! measuring directions ([`super::geometry::rod_centres`]), so the quarter `x, y < 0` with
//! mirror planes `x = 0` and `y = 0` ([`crate::sph::neighbours::Mirrors`]) computes the flow of
//! the whole plate exactly, as long as the flow stays symmetric: on the whole plate the same
//! run can break the symmetry through round-off and the particle disorder that grows from it.
//! Walls that cross a plane (plate, cone) run on across it by a wall depth, and every rod near
//! a plane is built whole, for the images to see. The 2D analogue is the vertical slice
//! through the axis with the plane `x = 0` (a plane flow: it is not the test, whose spreading
//! is radial).
//!
//! **Walls.** The plate, the cone and the rods carry the L-box's steel wall law (Navier slip
//! `tau_s + k u_s` with c_f = 0.55 N s/m, `lbox::scene`). The cone rises at constant speed by
//! its height in `cone_lift_time` ([`crate::lbox::gate::GateMotion`], the L-box gate's lift).

use crate::Result;
use crate::apparatus::Dimension;
use crate::lbox::gate::{GateMotion, LiftProfile};
use crate::lbox::scene::{gate_motion, navier_coefficient, point};
use crate::slump::config::SlumpConfig;
use crate::slump::geometry::*;
use crate::sph::boundary::{Body, Motion, WallCondition};
use crate::sph::rheology::Rheology;
use crate::sph::scene::cases::WALL_LAYERS;
use crate::sph::scene::{Fluid, Scene};
use crate::sph::{Escape, Params, Vector};

/// Index of the cone body in every slump scene.
pub const CONE_BODY: usize = 1;

/// Lattice coordinate of node `k`, m.
fn node(k: i64, r0: f64) -> f64 {
    (k as f64 + 0.5) * r0
}

/// Node index ranges `[lo, hi)` covering `[-extent, extent]` on a horizontal axis: only the
/// negative side (and `beyond` nodes past the plane) on a symmetric domain.
fn horizontal_range(extent: f64, r0: f64, symmetric: bool, beyond: i64) -> (i64, i64) {
    let n = (extent / r0).ceil() as i64;
    if symmetric { (-n, beyond) } else { (-n, n) }
}

/// Visits the nodes of the box `x, y in [lo, hi)`, `z in [z_lo, z_hi)` (2D: no y).
fn for_nodes<const D: usize>(
    (lo, hi): (i64, i64),
    (z_lo, z_hi): (i64, i64),
    r0: f64,
    mut visit: impl FnMut(Vector<D>),
) {
    let ys: Vec<i64> = if D == 3 { (lo..hi).collect() } else { vec![0] };
    for k in z_lo..z_hi {
        for &j in &ys {
            for i in lo..hi {
                let y = if D == 3 { node(j, r0) } else { 0.0 };
                visit(point::<D>(node(i, r0), y, node(k, r0)));
            }
        }
    }
}

/// Horizontal distance from the axis of a point of the apparatus (2D: |x|).
fn radius<const D: usize>(x: &Vector<D>) -> f64 {
    if D == 3 { x[0].hypot(x[1]) } else { x[0].abs() }
}

/// The nodes inside the cone at spacing `r0`.
fn cone_fill<const D: usize>(r0: f64, symmetric: bool) -> Vec<Vector<D>> {
    let range = horizontal_range(CONE_BASE_RADIUS, r0, symmetric, 0);
    let top = (CONE_HEIGHT / r0 - 0.5).ceil() as i64;
    let mut points = Vec::new();
    for_nodes::<D>(range, (0, top), r0, |x| {
        if x[D - 1] < CONE_HEIGHT && distance_to_cone(radius(&x), x[D - 1]) < 0.0 {
            points.push(x);
        }
    });
    points
}

/// The volume (area in 2D) of the cone in the simulated domain, m^D.
pub fn domain_volume(dimension: Dimension, symmetric: bool) -> f64 {
    match (dimension, symmetric) {
        (Dimension::Three, true) => 0.25 * cone_volume(),
        (Dimension::Three, false) => cone_volume(),
        (Dimension::Two, true) => 0.5 * cone_section_area(),
        (Dimension::Two, false) => cone_section_area(),
    }
}

/// The spacing actually used: of the spacings within 4 % of the requested one, the one whose
/// nodes inside the cone hold the cone's volume best (the cone's slanted wall cuts the
/// lattice unevenly, so the fill of an unsnapped spacing is off by up to a few per cent).
pub fn effective_spacing(config: &SlumpConfig) -> f64 {
    let target = domain_volume(config.dimension, config.symmetric);
    let fill_error = |r0: f64| -> f64 {
        let count = match config.dimension {
            Dimension::Three => cone_fill::<3>(r0, config.symmetric).len(),
            Dimension::Two => cone_fill::<2>(r0, config.symmetric).len(),
        };
        (count as f64 * r0.powi(config.dimension.count() as i32) - target).abs()
    };
    let mut best = (config.spacing, fill_error(config.spacing));
    for k in -40..=40 {
        let r0 = config.spacing * (1.0 + 0.001 * k as f64);
        let error = fill_error(r0);
        if error < best.1 - 1e-15 * target {
            best = (r0, error);
        }
    }
    best.0
}

/// The cone's rise: its height in `lift_time` at constant speed.
pub fn cone_motion(lift_time: f64) -> Result<GateMotion> {
    GateMotion::new(lift_time, CONE_HEIGHT, LiftProfile::Linear)
}

/// Builds the scene of `config` at the (snapped) spacing `r0`: plate, cone, rods and the
/// concrete at rest in the cone; and the solver parameters (concrete that runs off the plate
/// is removed and counted).
pub fn build<const D: usize>(config: &SlumpConfig, r0: f64) -> Result<(Scene<D>, Params<D>)> {
    config.validate()?;
    let symmetric = config.symmetric;
    let rheology =
        Rheology::bingham(config.plastic_viscosity, config.yield_stress, config.regularisation);
    let mut scene = Scene::<D>::new(r0, Fluid { density: config.density, rheology })?;
    let steel = if config.wall_friction > 0.0 {
        WallCondition::NavierSlip {
            coefficient: navier_coefficient(config.wall_friction),
            yield_stress: config.slip_yield_stress(),
        }
    } else {
        WallCondition::FreeSlip
    };
    let walls =
        scene.add_body(Body { name: "plate".into(), motion: Motion::Fixed, condition: steel })?;
    let cone = scene.add_body(Body {
        name: "cone".into(),
        motion: gate_motion::<D>(cone_motion(config.cone_lift_time)?),
        condition: steel,
    })?;
    debug_assert_eq!(cone, CONE_BODY);
    let layers = WALL_LAYERS as i64;
    let t = WALL_LAYERS as f64 * r0;
    let up = point::<D>(0.0, 0.0, 1.0);
    // The plate, running on across the mirror planes by a wall depth.
    let n = (PLATE_HALF_SIZE / r0).ceil() as i64;
    let plate = (-n - layers, if symmetric { layers } else { n + layers });
    let mut plate_nodes = Vec::new();
    for_nodes::<D>(plate, (-layers, 0), r0, |x| plate_nodes.push(x));
    for x in plate_nodes {
        scene.wall_particle(walls, x, up, -x[D - 1])?;
    }
    // The cone wall: the nodes within a wall depth outside the surface, to its top.
    let (c, s) = cone_normal();
    let shell = horizontal_range(CONE_BASE_RADIUS + t, r0, symmetric, layers);
    let top = (CONE_HEIGHT / r0 - 0.5).ceil() as i64;
    let mut shell_nodes = Vec::new();
    for_nodes::<D>(shell, (0, top), r0, |x| {
        let depth = distance_to_cone(radius(&x), x[D - 1]);
        if x[D - 1] < CONE_HEIGHT && depth > 0.0 && depth <= t {
            shell_nodes.push((x, depth));
        }
    });
    for (x, depth) in shell_nodes {
        let r = radius(&x);
        // Into the concrete: inwards and down, across the slanted wall.
        let normal = if D == 3 {
            point::<D>(-c * x[0] / r, -c * x[1] / r, -s)
        } else {
            point::<D>(-c * x[0].signum(), 0.0, -s)
        };
        scene.wall_particle(cone, x, normal, depth)?;
    }
    if config.j_ring && D == 3 {
        let r = 0.5 * ROD_DIAMETER;
        for centre in rod_centres() {
            let reach = r + t;
            if !symmetric || (centre[0] - reach < t && centre[1] - reach < t) {
                scene.cylinder(walls, centre, r, 0.0, ROD_HEIGHT, WALL_LAYERS)?;
            }
        }
    }
    for x in cone_fill::<D>(r0, symmetric) {
        scene.fluid_particle(x, Vector::<D>::zeros());
    }
    if symmetric {
        scene.set_mirror(0, 0.0)?;
        if D == 3 {
            scene.set_mirror(1, 0.0)?;
        }
    }
    let far = PLATE_HALF_SIZE + 3.0 * t;
    let near = if symmetric { 3.0 * t } else { far };
    scene.set_domain(point(-far, -far, -3.0 * t), point(near, near, 2.0 * CONE_HEIGHT + 0.2));
    let edge = if symmetric { t } else { PLATE_HALF_SIZE };
    let params = Params {
        max_viscosity: 1e9,
        escape: Some(Escape {
            footprint_min: point(-PLATE_HALF_SIZE, -PLATE_HALF_SIZE, 0.0),
            footprint_max: point(edge, edge, 0.0),
            wall_top: 0.0,
        }),
        ..Params::default()
    };
    Ok((scene, params))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_snapped_fill_holds_the_cone_volume_and_the_quarter_is_a_quarter() {
        for spacing in [0.02, 0.0125, 0.01, 0.00625] {
            let config = SlumpConfig { spacing, ..Default::default() };
            let r0 = effective_spacing(&config);
            assert!((r0 / spacing - 1.0).abs() <= 0.04 + 1e-12);
            let fill = cone_fill::<3>(r0, true).len() as f64 * r0.powi(3);
            let error = (fill / domain_volume(Dimension::Three, true) - 1.0).abs();
            assert!(error < 3e-3, "spacing {spacing}: volume off by {error}");
            let whole = cone_fill::<3>(r0, false).len();
            assert_eq!(whole, 4 * cone_fill::<3>(r0, true).len());
        }
    }

    #[test]
    fn walls_and_fluid_keep_a_lattice_spacing_apart() {
        let config = SlumpConfig { spacing: 0.0125, j_ring: true, ..Default::default() };
        let r0 = effective_spacing(&config);
        let (scene, _) = build::<3>(&config, r0).unwrap();
        let closest = scene
            .fluid_positions
            .iter()
            .flat_map(|x| scene.walls.iter().map(move |w| (w.position - x).norm()))
            .fold(f64::INFINITY, f64::min);
        assert!(closest > 0.99 * r0, "closest wall {closest} at r0 {r0}");
        // Every wall normal is a unit vector and every depth within the wall's thickness.
        let t = WALL_LAYERS as f64 * r0;
        for w in &scene.walls {
            assert!((w.normal.norm() - 1.0).abs() < 1e-12);
            assert!(w.depth > 0.0 && w.depth <= t + 1e-12, "depth {}", w.depth);
        }
    }
}
