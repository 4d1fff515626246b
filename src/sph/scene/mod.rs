//! Scene construction: fluid blocks, walls from axis-aligned boxes, containers, cylinders and
//! moving plates, on the particle lattice of spacing r0.
//!
//! Fluid particles sit at the centres of lattice cells, `min + (k + 1/2) r0`; wall particles
//! continue the same lattice behind each wall surface, so the first wall layer is r0/2 behind
//! the surface and the first fluid layer r0/2 in front of it (thesis §7.3: four layers of
//! dummy particles; `layers` is a parameter, at least `ceil(2h / r0)` are needed for a
//! complete support). Each wall particle stores the unit normal from the wall into the fluid
//! and its depth behind the surface, found from the nearest point of the primitive's surface;
//! both feed the no-slip ghost velocity. Fluid particles closer than 0.75 r0 to a wall particle
//! (inside a bar, under a plate) are removed when the simulation is built.
//!
//! Coordinates: x along, y across (3D), the last axis up; gravity points down the last axis.

pub mod cases;

use super::Vector;
use super::boundary::Body;
use super::neighbours::Periodicity;
use super::rheology::Rheology;
use crate::error::check;
use crate::{Error, Result};

/// The fluid's material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fluid {
    /// Density rho (kg/m^3).
    pub density: f64,
    /// Constitutive law.
    pub rheology: Rheology,
}

impl Fluid {
    /// Water at 20 C (rho 1000, mu 1e-3 Pa s).
    pub fn water() -> Self {
        Fluid { density: 1000.0, rheology: Rheology::Newtonian { viscosity: 1e-3 } }
    }
}

/// One wall particle before the simulation starts.
#[derive(Debug, Clone, Copy)]
pub struct WallParticle<const D: usize> {
    /// Position at t = 0.
    pub position: Vector<D>,
    /// Index of its body.
    pub body: u16,
    /// Unit normal from the wall into the fluid.
    pub normal: Vector<D>,
    /// Distance behind the wall surface (m).
    pub depth: f64,
}

/// A scene under construction.
#[derive(Debug, Clone)]
pub struct Scene<const D: usize> {
    /// Particle spacing r0 (m).
    pub spacing: f64,
    /// Fluid material.
    pub fluid: Fluid,
    pub(crate) fluid_positions: Vec<Vector<D>>,
    pub(crate) fluid_velocities: Vec<Vector<D>>,
    pub(crate) walls: Vec<WallParticle<D>>,
    pub(crate) bodies: Vec<Body<D>>,
    pub(crate) domain: Option<(Vector<D>, Vector<D>)>,
    pub(crate) periodicity: Periodicity<D>,
}

/// Index of a body in its scene.
pub type BodyId = usize;

fn lattice_range(low: f64, high: f64, spacing: f64) -> impl Iterator<Item = f64> {
    let n = ((high - low) / spacing + 1e-9).floor().max(0.0) as usize;
    (0..n).map(move |k| low + (k as f64 + 0.5) * spacing)
}

fn lattice_points<const D: usize>(
    min: &Vector<D>,
    max: &Vector<D>,
    spacing: f64,
) -> Vec<Vector<D>> {
    let axes: Vec<Vec<f64>> =
        (0..D).map(|d| lattice_range(min[d], max[d], spacing).collect()).collect();
    let mut points = Vec::new();
    let mut index = [0usize; D];
    if axes.iter().any(|a| a.is_empty()) {
        return points;
    }
    loop {
        let mut x = Vector::<D>::zeros();
        for d in 0..D {
            x[d] = axes[d][index[d]];
        }
        points.push(x);
        let mut d = 0;
        loop {
            if d == D {
                return points;
            }
            index[d] += 1;
            if index[d] < axes[d].len() {
                break;
            }
            index[d] = 0;
            d += 1;
        }
    }
}

impl<const D: usize> Scene<D> {
    /// An empty scene with particle spacing `spacing` (m).
    pub fn new(spacing: f64, fluid: Fluid) -> Result<Self> {
        if D != 2 && D != 3 {
            return Err(Error::InvalidArgument(format!("dimension {D}: only 2 and 3 exist")));
        }
        check::positive("particle spacing", spacing)?;
        check::positive("density", fluid.density)?;
        fluid.rheology.validate()?;
        Ok(Scene {
            spacing,
            fluid,
            fluid_positions: Vec::new(),
            fluid_velocities: Vec::new(),
            walls: Vec::new(),
            bodies: Vec::new(),
            domain: None,
            periodicity: Periodicity::default(),
        })
    }

    /// Adds a rigid body (walls, a gate, bars) and returns its id.
    pub fn add_body(&mut self, body: Body<D>) -> Result<BodyId> {
        if self.bodies.len() >= u16::MAX as usize {
            return Err(Error::OutOfRange("too many bodies".into()));
        }
        if let super::boundary::WallCondition::NavierSlip { coefficient, yield_stress } =
            body.condition
        {
            check::non_negative("wall friction coefficient", coefficient)?;
            check::non_negative("wall slip yield stress", yield_stress)?;
        }
        self.bodies.push(body);
        Ok(self.bodies.len() - 1)
    }

    fn body_exists(&self, body: BodyId) -> Result<()> {
        if body < self.bodies.len() {
            Ok(())
        } else {
            Err(Error::InvalidArgument(format!("body {body} does not exist")))
        }
    }

    /// Fills the box `[min, max]` with fluid particles at rest; returns how many.
    pub fn fluid_box(&mut self, min: Vector<D>, max: Vector<D>) -> Result<usize> {
        let points = lattice_points(&min, &max, self.spacing);
        if points.is_empty() {
            return Err(Error::InvalidArgument(
                "the fluid box holds no particle: it is thinner than the spacing".into(),
            ));
        }
        let n = points.len();
        self.fluid_velocities.extend(std::iter::repeat_n(Vector::<D>::zeros(), n));
        self.fluid_positions.extend(points);
        Ok(n)
    }

    /// Adds one fluid particle.
    pub fn fluid_particle(&mut self, position: Vector<D>, velocity: Vector<D>) {
        self.fluid_positions.push(position);
        self.fluid_velocities.push(velocity);
    }

    /// Adds one wall particle of `body` at `position`; `normal` points into the fluid and
    /// `depth` is the particle's distance behind the wetted surface (a shape the boxes and
    /// cylinders do not make: the slump cone).
    pub fn wall_particle(
        &mut self,
        body: BodyId,
        position: Vector<D>,
        normal: Vector<D>,
        depth: f64,
    ) -> Result<()> {
        self.body_exists(body)?;
        check::positive("wall particle depth", depth)?;
        let length = normal.norm();
        if !(length > 0.0 && length.is_finite()) {
            return Err(Error::InvalidArgument("a wall normal must be a non-zero vector".into()));
        }
        self.walls.push(WallParticle {
            position,
            body: body as u16,
            normal: normal / length,
            depth,
        });
        Ok(())
    }

    /// Walls of thickness `layers * r0` around the box `[inner_min, inner_max]`; with
    /// `open_top` the top (last axis) is left open and the side walls end at `inner_max`.
    pub fn container(
        &mut self,
        body: BodyId,
        inner_min: Vector<D>,
        inner_max: Vector<D>,
        layers: usize,
        open_top: bool,
    ) -> Result<usize> {
        self.body_exists(body)?;
        let thickness = layers as f64 * self.spacing;
        let mut outer_min = inner_min;
        let mut outer_max = inner_max;
        for d in 0..D {
            if self.periodicity.axes[d].is_some() {
                continue;
            }
            outer_min[d] -= thickness;
            if !(open_top && d == D - 1) {
                outer_max[d] += thickness;
            }
        }
        let before = self.walls.len();
        for x in lattice_points(&outer_min, &outer_max, self.spacing) {
            let inside = (0..D).all(|d| x[d] > inner_min[d] && x[d] < inner_max[d]);
            if inside {
                continue;
            }
            let mut nearest = x;
            for d in 0..D {
                nearest[d] = x[d].clamp(inner_min[d], inner_max[d]);
            }
            let to_surface = nearest - x;
            let depth = to_surface.norm();
            if depth == 0.0 {
                continue;
            }
            self.walls.push(WallParticle {
                position: x,
                body: body as u16,
                normal: to_surface / depth,
                depth,
            });
        }
        Ok(self.walls.len() - before)
    }

    /// A solid block `[min, max]` of wall particles (a plate, a step). The normal of each
    /// particle points out of the nearest face, or along `normal` when given (a plate wetted
    /// on one side only).
    pub fn wall_box(
        &mut self,
        body: BodyId,
        min: Vector<D>,
        max: Vector<D>,
        normal: Option<Vector<D>>,
    ) -> Result<usize> {
        self.body_exists(body)?;
        let before = self.walls.len();
        for x in lattice_points(&min, &max, self.spacing) {
            let (n, depth) = match normal {
                Some(n) => {
                    let n = n.normalize();
                    // Distance to the face the normal points through.
                    let mut depth = f64::INFINITY;
                    for d in 0..D {
                        if n[d] > 1e-12 {
                            depth = depth.min((max[d] - x[d]) / n[d]);
                        } else if n[d] < -1e-12 {
                            depth = depth.min((min[d] - x[d]) / n[d]);
                        }
                    }
                    (n, depth)
                }
                None => {
                    let mut best = (Vector::<D>::zeros(), f64::INFINITY);
                    for d in 0..D {
                        for (face, sign) in [(min[d], -1.0), (max[d], 1.0)] {
                            let distance = (face - x[d]).abs();
                            if distance < best.1 {
                                let mut n = Vector::<D>::zeros();
                                n[d] = sign;
                                best = (n, distance);
                            }
                        }
                    }
                    best
                }
            };
            self.walls.push(WallParticle { position: x, body: body as u16, normal: n, depth });
        }
        Ok(self.walls.len() - before)
    }

    /// A solid cylinder of radius `radius` with axis along the last coordinate through
    /// `centre` (first two coordinates), from `bottom` to `top` (3D); in 2D a disc of that
    /// radius. Particles lie on `layers` rings inside the surface, r0 apart.
    pub fn cylinder(
        &mut self,
        body: BodyId,
        centre: [f64; 2],
        radius: f64,
        bottom: f64,
        top: f64,
        layers: usize,
    ) -> Result<usize> {
        self.body_exists(body)?;
        check::positive("cylinder radius", radius)?;
        let before = self.walls.len();
        let heights: Vec<f64> =
            if D == 3 { lattice_range(bottom, top, self.spacing).collect() } else { vec![0.0] };
        for layer in 0..layers {
            let ring = radius - (layer as f64 + 0.5) * self.spacing;
            if ring <= 0.25 * self.spacing {
                // The axis itself closes a thin bar.
                for &z in &heights {
                    let mut x = Vector::<D>::zeros();
                    x[0] = centre[0];
                    x[1] = centre[1];
                    if D == 3 {
                        x[2] = z;
                    }
                    self.walls.push(WallParticle {
                        position: x,
                        body: body as u16,
                        normal: {
                            let mut n = Vector::<D>::zeros();
                            n[0] = 1.0;
                            n
                        },
                        depth: radius,
                    });
                }
                break;
            }
            let count =
                ((2.0 * std::f64::consts::PI * ring / self.spacing).round() as usize).max(3);
            for a in 0..count {
                let angle = 2.0 * std::f64::consts::PI * (a as f64 + 0.5 * (layer % 2) as f64)
                    / count as f64;
                let (s, c) = angle.sin_cos();
                for &z in &heights {
                    let mut x = Vector::<D>::zeros();
                    let mut n = Vector::<D>::zeros();
                    x[0] = centre[0] + ring * c;
                    x[1] = centre[1] + ring * s;
                    n[0] = c;
                    n[1] = s;
                    if D == 3 {
                        x[2] = z;
                    }
                    self.walls.push(WallParticle {
                        position: x,
                        body: body as u16,
                        normal: n,
                        depth: radius - ring,
                    });
                }
            }
        }
        Ok(self.walls.len() - before)
    }

    /// The region particles must stay in; leaving it is a hard error. Default: the bounding
    /// box of the scene grown by half its size on every side (and up by its full height).
    pub fn set_domain(&mut self, min: Vector<D>, max: Vector<D>) {
        self.domain = Some((min, max));
    }

    /// Makes axis `axis` periodic over `[lower, lower + length)`. Call before adding walls.
    pub fn set_periodic(&mut self, axis: usize, lower: f64, length: f64) -> Result<()> {
        if axis >= D {
            return Err(Error::InvalidArgument(format!("axis {axis} >= dimension {D}")));
        }
        check::positive("periodic length", length)?;
        self.periodicity.axes[axis] = Some((lower, length));
        Ok(())
    }

    /// Makes the plane `x[axis] = plane` a symmetry plane with the fluid below it
    /// ([`crate::sph::neighbours::Mirror`]); a second call on another axis makes a quarter
    /// domain ([`crate::sph::neighbours::Mirrors`]). Walls that cross the plane must be built on both
    /// sides of it, as the full domain has them: their far side is what the images see.
    pub fn set_mirror(&mut self, axis: usize, plane: f64) -> Result<()> {
        if axis >= D {
            return Err(Error::InvalidArgument(format!("axis {axis} >= dimension {D}")));
        }
        check::finite("mirror plane", plane)?;
        if self.periodicity.axes[axis].is_some() {
            return Err(Error::InvalidArgument(format!(
                "axis {axis} is periodic and cannot also have a mirror plane"
            )));
        }
        if let Some(x) = self.fluid_positions.iter().find(|x| x[axis] > plane) {
            return Err(Error::InvalidArgument(format!(
                "fluid at {:?} lies beyond the mirror plane x[{axis}] = {plane}",
                x.as_slice()
            )));
        }
        self.periodicity.mirrors.add(crate::sph::neighbours::Mirror { axis, plane })
    }

    /// Number of fluid particles so far.
    pub fn fluid_count(&self) -> usize {
        self.fluid_positions.len()
    }

    /// Number of wall particles so far.
    pub fn wall_count(&self) -> usize {
        self.walls.len()
    }

    /// The bodies.
    pub fn bodies(&self) -> &[Body<D>] {
        &self.bodies
    }
}
