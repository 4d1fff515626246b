//! Ready-made scenes of the verification cases: a tank at rest, a periodic channel, a dam
//! break, and the two dam breaks the tests and benchmarks share (Martin & Moyce's water
//! column, the slow gravity current). Lengths in m; the last axis is up; walls are no-slip
//! unless set otherwise.

use super::{Fluid, Scene};
use crate::Result;
use crate::sph::Vector;
use crate::sph::boundary::Body;

/// Wall layers enough for a complete support at `h/r0 <= 1.5`.
pub const WALL_LAYERS: usize = 3;

fn corner<const D: usize>(extent: &[f64]) -> Vector<D> {
    let mut v = Vector::<D>::zeros();
    for d in 0..D {
        v[d] = extent[d.min(extent.len() - 1)];
    }
    v
}

/// A tank `width` wide (each horizontal axis), filled to `depth`, walls up to `1.5 depth`.
pub fn hydrostatic_tank<const D: usize>(
    width: f64,
    depth: f64,
    spacing: f64,
    fluid: Fluid,
) -> Result<Scene<D>> {
    let mut scene = Scene::<D>::new(spacing, fluid)?;
    let walls = scene.add_body(Body::fixed("tank"))?;
    let mut top = Vector::<D>::repeat(width);
    top[D - 1] = depth;
    scene.fluid_box(Vector::<D>::zeros(), top)?;
    top[D - 1] = 1.5 * depth;
    scene.container(walls, Vector::<D>::zeros(), top, WALL_LAYERS, true)?;
    Ok(scene)
}

/// A 2D channel of `height` between no-slip plates, periodic over `length` along x.
pub fn periodic_channel(length: f64, height: f64, spacing: f64, fluid: Fluid) -> Result<Scene<2>> {
    periodic_channel_between(length, height, spacing, fluid, Body::fixed("plates"))
}

/// The periodic channel of [`periodic_channel`] between plates of the given `plates` body
/// (e.g. with a Navier-slip wall condition).
pub fn periodic_channel_between(
    length: f64,
    height: f64,
    spacing: f64,
    fluid: Fluid,
    plates: Body<2>,
) -> Result<Scene<2>> {
    let mut scene = Scene::<2>::new(spacing, fluid)?;
    scene.set_periodic(0, 0.0, length)?;
    let walls = scene.add_body(plates)?;
    scene.fluid_box(Vector::<2>::new(0.0, 0.0), Vector::<2>::new(length, height))?;
    scene.container(
        walls,
        Vector::<2>::new(0.0, 0.0),
        Vector::<2>::new(length, height),
        WALL_LAYERS,
        false,
    )?;
    Ok(scene)
}

/// A fluid column `column` (x, [y,] z extents) against the wall x = 0 of a tank `tank`
/// (open at the top), released at t = 0: the dam break.
pub fn dam_break<const D: usize>(
    column: &[f64],
    tank: &[f64],
    spacing: f64,
    fluid: Fluid,
) -> Result<Scene<D>> {
    let mut scene = Scene::<D>::new(spacing, fluid)?;
    let walls = scene.add_body(Body::fixed("tank"))?;
    scene.fluid_box(Vector::<D>::zeros(), corner::<D>(column))?;
    scene.container(walls, Vector::<D>::zeros(), corner::<D>(tank), WALL_LAYERS, true)?;
    Ok(scene)
}

/// Martin & Moyce's (1952) water column, `a` wide and `2 a` tall, against the wall x = 0 of
/// a tank `8 a` long and `3 a` tall: the surge of the water dam break.
pub fn water_column(a: f64, spacing: f64) -> Result<Scene<2>> {
    dam_break::<2>(&[a, 2.0 * a], &[8.0 * a, 3.0 * a], spacing, Fluid::water())
}

/// Area (m^2) of the column of [`gravity_current`].
pub const GRAVITY_CURRENT_AREA: f64 = 0.01;

/// The slow release of the viscous and yield-stress dam breaks: a 0.1 x 0.1 m column
/// (area [`GRAVITY_CURRENT_AREA`]) against the wall of a tank 1.0 m long and 0.15 m tall,
/// long enough for a current of that area to spread to its lubrication or similarity front
/// (0.40 m for tau_y = 17 Pa at 1000 kg/m^3).
pub fn gravity_current(spacing: f64, fluid: Fluid) -> Result<Scene<2>> {
    dam_break::<2>(&[0.1, 0.1], &[1.0, 0.15], spacing, fluid)
}

/// The tank of [`reference_dam_break`] (x, y, z), m: SPlisHSPlasH's DamBreakModel box.
pub const REFERENCE_TANK: [f64; 3] = [4.0, 1.5, 3.0];

/// The edge of the reference scene's cube at `spacing`: as many whole layers as fit in 1 m
/// less one (39 at 25 mm, 59,319 particles, as SPlisHSPlasH samples its 1 m cube).
pub fn reference_layers(spacing: f64) -> usize {
    ((1.0 / spacing).round() as usize).saturating_sub(1).max(1)
}

/// SPlisHSPlasH's own dam break (its `DamBreakModel.json`, the scene of the peer build that
/// `tools/dfsph_side_by_side.py` runs): a cube of `layers` particles per edge released 5 cm from
/// the end wall x = 0 of a closed 4 x 1.5 x 3 m box, on the floor against the side wall
/// y = 0, or `centred` across the width and 5 cm above the floor as the scene file places
/// it. The box is closed like the reference's: the corner jet throws spray 3 m up.
pub fn reference_dam_break(
    spacing: f64,
    layers: usize,
    centred: bool,
    fluid: Fluid,
    walls: Body<3>,
) -> Result<Scene<3>> {
    let mut scene = Scene::<3>::new(spacing, fluid)?;
    let walls = scene.add_body(walls)?;
    let edge = layers as f64 * spacing;
    let [length, width, height] = REFERENCE_TANK;
    let (y0, z0) = if centred { (0.5 * (width - edge), 0.05) } else { (0.0, 0.0) };
    scene.fluid_box(
        Vector::<3>::new(0.05, y0, z0),
        Vector::<3>::new(0.05 + edge, y0 + edge, z0 + edge),
    )?;
    scene.container(
        walls,
        Vector::<3>::zeros(),
        Vector::<3>::new(length, width, height),
        WALL_LAYERS,
        false,
    )?;
    Ok(scene)
}
