//! The L-box as an SPH scene (lbox.md "Geometry"; thesis §7.3, Fig. 7.1).
//!
//! Walls are blocks of dummy particles, `WALL_LAYERS` deep, behind each inner face: floor,
//! hopper back wall, end wall, side walls (hopper part up to the hopper height, channel part
//! up to the channel height), bars as cylinders. In 2D the vertical mid-plane slice keeps x
//! and z and has no bars.
//!
//! **The gate.** A fixed hopper front wall above the opening plus a gate plate sliding up past
//! it would put two layers of wall particles in the same place as the gate rises. The gate is
//! therefore one full-height plate in the plane x = 0 that rises by the lift: below its lower
//! edge the opening is free, above it the plate is the hopper's front wall. It is free-slip,
//! because a plate sliding in its slot does not drag the concrete upwards; the fixed steel it
//! stands in for would add friction on the hopper's front face only.
//!
//! **Wall friction.** §7.3 applies a kinematic friction coefficient c_f = 0.55 N s/m between
//! the mix and every steel surface, a force `-c_f v` on each particle at the wall. Here it
//! enters as a Navier-slip wall shear stress `k v_slip` with `k = c_f / A_p`, `A_p` the wall
//! contact area of one of the thesis's particles, `(V_p)^(2/3)` with `V_p = 12.9 l / 59568`
//! (§7.4.2): 0.55 N s/m -> k = 1.52e4 Pa s/m. Keeping `A_p` at the thesis's resolution makes
//! the friction a property of the steel, not of our particle size. With `k` far above
//! `eta / depth` (~ 100 Pa s/m) this is close to no-slip where the concrete shears (slip
//! length `eta / k` = 0.6 mm at 9 Pa s); c_f = 0 gives free slip.
//!
//! **Slip yield stress.** The thesis's law has no static part: a plug, whose effective
//! viscosity is huge, slides on the steel at the stress `k v` however high its yield stress,
//! so a stiff mix never came to rest (measured: 2D, 25 mm, tau_y = 20 kPa, still moving at
//! cm/s after 4 s). The walls therefore carry the Bingham slip law of a paste interface,
//! `tau_w = tau_s + k u_s` while sliding and no slip while the wall stress is below `tau_s`
//! (`sph::boundary::bingham_slip_factor`). By default `tau_s` is the mix's own yield stress,
//! the upper bound: the interface cannot be stronger than the mix, and a concrete that
//! shears at the wall yields there anyway. `LboxConfig::wall_slip_yield_stress` (CLI
//! `--wall-yield-stress`) sets another value; 0 is the thesis's law.
//!
//! **Symmetry.** Every standard layout is mirror-symmetric about y = W/2. With `half_width` the
//! fluid is y in [0, W/2], half the particles, and the plane y = W/2 is a mirror
//! (`sph::neighbours::Mirror`): each particle near it sees the images of its neighbours, so
//! the half box computes the full box's symmetric flow. The floor, gate, hopper back wall
//! and end wall run on across the plane by a wall depth, as they do in the full box, for the
//! images to see. (A first version closed the half box with a free-slip wall of dummy
//! particles; it changed t400 by 11 % and H2/H1 by 0.12 at 16.7 mm, docs/CHANGELOG.md.)

use crate::Result;
use crate::lbox::config::LboxConfig;
use crate::lbox::gate::GateMotion;
use crate::sph::Vector;
use crate::sph::boundary::{Body, Motion, WallCondition};
use crate::sph::rheology::Rheology;
use crate::sph::scene::{Fluid, Scene};
use std::sync::Arc;

/// Depth of the walls in particle layers: the engine's full kernel support.
pub use crate::sph::scene::cases::WALL_LAYERS;

/// Volume per particle of the thesis's 3D model: 12.9 litres in 59,568 particles (§7.4.2).
pub const THESIS_PARTICLE_VOLUME: f64 = 12.9e-3 / 59568.0;

/// Navier-slip coefficient k (Pa s/m) of a per-particle friction coefficient c_f (N s/m).
pub fn navier_coefficient(wall_friction: f64) -> f64 {
    wall_friction / THESIS_PARTICLE_VOLUME.powf(2.0 / 3.0)
}

/// Lattice unit of the standard apparatus, m: hopper length 100, half width 100, channel
/// height 150 and fill height 600 mm are all multiples of 50 mm.
pub const LATTICE_UNIT: f64 = 0.05;

/// The particle spacing actually used: the requested one snapped to the nearest
/// `LATTICE_UNIT / n`, so that the particle lattice fills the hopper, the half width and the
/// channel height exactly (10, 8.33, 6.25, 5 mm, ...). Otherwise a fill would be short by up to
/// one layer per side (at 15 mm, 19 % of the hopper volume).
pub fn effective_spacing(requested: f64) -> f64 {
    LATTICE_UNIT / (LATTICE_UNIT / requested).round().max(1.0)
}

/// Index of the gate body in every L-box scene.
pub const GATE_BODY: usize = 1;

/// A point given as (x, y, z); the 2D slice drops y.
pub(crate) fn point<const D: usize>(x: f64, y: f64, z: f64) -> Vector<D> {
    let mut v = Vector::<D>::zeros();
    v[0] = x;
    if D == 3 {
        v[1] = y;
    }
    v[D - 1] = z;
    v
}

/// The gate's lift as the prescribed motion of its body.
pub fn gate_motion<const D: usize>(gate: GateMotion) -> Motion<D> {
    Motion::Prescribed {
        displacement: Arc::new(move |t: f64| point::<D>(0.0, 0.0, gate.edge_height(t))),
        velocity: Arc::new(move |t: f64| point::<D>(0.0, 0.0, gate.speed(t))),
    }
}

/// Builds the scene of `config`: walls, gate, bars, and the concrete at rest in the hopper.
/// `half_width` uses the symmetry plane (3D only; ignored in 2D).
pub fn build<const D: usize>(config: &LboxConfig, half_width: bool) -> Result<Scene<D>> {
    config.validate()?;
    let g = &config.geometry;
    let r0 = effective_spacing(config.spacing);
    let t = WALL_LAYERS as f64 * r0;
    let rheology =
        Rheology::bingham(config.plastic_viscosity, config.yield_stress, config.regularisation);
    let mut scene = Scene::<D>::new(r0, Fluid { density: config.density, rheology })?;
    let friction = if config.wall_friction > 0.0 {
        WallCondition::NavierSlip {
            coefficient: navier_coefficient(config.wall_friction),
            yield_stress: config.slip_yield_stress(),
        }
    } else {
        WallCondition::FreeSlip
    };
    let steel =
        |name: &str| Body { name: name.to_string(), motion: Motion::Fixed, condition: friction };
    let walls = scene.add_body(steel("walls"))?;
    let gate = GateMotion::new(config.gate_lift_time, g.channel_height, config.gate_profile)?;
    let gate_body = scene.add_body(Body {
        name: "gate".into(),
        motion: gate_motion::<D>(gate),
        condition: WallCondition::FreeSlip,
    })?;
    debug_assert_eq!(gate_body, GATE_BODY);

    let (lh, l, hh, hc) = (g.hopper_length, g.channel_length, g.hopper_height, g.channel_height);
    let half = half_width && D == 3;
    let w = if half { 0.5 * g.width } else { g.width };
    // Blocks that span the width: in the half box they run on across the plane.
    let across = if half { w + t } else { w };
    let up = Some(point::<D>(0.0, 0.0, 1.0));
    // Floor (under the side walls too), hopper back wall, end wall (between the side walls,
    // so that no two blocks put particles in the same place).
    scene.wall_box(walls, point(-lh - t, -t, -t), point(l + t, w + t, 0.0), up)?;
    scene.wall_box(
        walls,
        point(-lh - t, 0.0, 0.0),
        point(-lh, across, hh),
        Some(point(1.0, 0.0, 0.0)),
    )?;
    scene.wall_box(
        walls,
        point(l, 0.0, 0.0),
        point(l + t, across, hc),
        Some(point(-1.0, 0.0, 0.0)),
    )?;
    if D == 3 {
        // Side walls: the hopper part to the hopper height, the channel part to its height.
        let side = |scene: &mut Scene<D>, body, y0: f64, y1: f64, ny: f64| -> Result<()> {
            let n = Some(point::<D>(0.0, ny, 0.0));
            scene.wall_box(body, point(-lh - t, y0, 0.0), point(t, y1, hh), n)?;
            scene.wall_box(body, point(t, y0, 0.0), point(l + t, y1, hc), n)?;
            Ok(())
        };
        side(&mut scene, walls, -t, 0.0, 1.0)?;
        if !half {
            side(&mut scene, walls, w, w + t, -1.0)?;
        }
        let radius = 0.5 * g.bar_diameter;
        for y in g.bar_centres_y() {
            // In the half box a bar is built if any of it is within a wall depth of the
            // plane: the images see it as the full box's bar on the far side.
            if !half || y - radius < w + t {
                scene.cylinder(walls, [g.bar_x, y], radius, 0.0, hc, WALL_LAYERS)?;
            }
        }
    }
    // The gate: a full-height free-slip plate in x in [0, t] that rises with the lift.
    scene.wall_box(
        gate_body,
        point(0.0, 0.0, 0.0),
        point(t, across, hh),
        Some(point(-1.0, 0.0, 0.0)),
    )?;
    // The concrete at rest in the hopper.
    scene.fluid_box(point(-lh, 0.0, 0.0), point(0.0, w, g.fill_height))?;
    if half {
        scene.set_mirror(1, w)?;
    }
    let margin = 0.25 * l;
    scene.set_domain(
        point(-lh - 2.0 * t, -2.0 * t, -2.0 * t),
        point(l + margin, w + 2.0 * t, hh + hc + margin),
    );
    Ok(scene)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spacing_snaps_to_divisors_of_the_lattice_unit() {
        assert!((effective_spacing(0.01) - 0.01).abs() < 1e-15);
        assert!((effective_spacing(0.015) - 0.05 / 3.0).abs() < 1e-15);
        assert!((effective_spacing(0.006) - 0.00625).abs() < 1e-15);
        let config = LboxConfig { spacing: 0.015, ..Default::default() };
        let s3 = build::<3>(&config, false).unwrap();
        let r0 = effective_spacing(0.015);
        let volume = s3.fluid_count() as f64 * r0.powi(3);
        assert!((volume - config.geometry.fill_volume()).abs() / volume < 1e-9);
    }

    #[test]
    fn thesis_friction_maps_to_a_navier_coefficient() {
        let k = navier_coefficient(0.55);
        assert!((k - 1.52e4).abs() / 1.52e4 < 0.01, "k = {k}");
    }

    #[test]
    fn the_hopper_holds_the_fill_volume_in_2d_and_3d() {
        let config = LboxConfig { spacing: 0.01, ..Default::default() };
        let s3 = build::<3>(&config, false).unwrap();
        let v3 = s3.fluid_count() as f64 * 0.01f64.powi(3);
        assert!((v3 - config.geometry.fill_volume()).abs() < 1e-9, "{v3}");
        let half = build::<3>(&config, true).unwrap();
        assert_eq!(2 * half.fluid_count(), s3.fluid_count());
        let s2 = build::<2>(&config, false).unwrap();
        assert_eq!(s2.fluid_count(), 10 * 60);
    }
}
