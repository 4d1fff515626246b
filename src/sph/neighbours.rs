//! Neighbour search on a uniform cell grid (thesis §3.7.6).
//!
//! Cells are at least one kernel support wide, so the neighbours of a particle lie in the
//! `3^D` cells around its own. Particles are binned by a counting sort of their linear cell
//! index (two passes, O(N), no hashing); [`CellGrid::cell_order`] is the permutation the
//! simulation uses every few dozen steps to reorder its particle arrays by cell, so that
//! particles close in space are close in memory. Periodic axes wrap both the cell indices and
//! the distance vectors (minimum image).
//!
//! [`NeighbourList`] stores, for each fluid particle, its fluid neighbours first and its wall
//! neighbours after (so the linear solvers can loop over fluid pairs without branching), with
//! the pair geometry computed once per step: `r_ij = x_i - x_j`, `F_ij = W'/r` and the
//! Shao-Lo Laplacian weight. The list is built in fixed-size chunks of particles in parallel,
//! each writing into its own region of the arrays, so it is identical for any thread count.
//! Within a chunk, consecutive particles of one cell share one gathered candidate set
//! ([`Candidates`]).

use super::Vector;
use super::kernel::Wendland;
use crate::{Error, Result};
use rayon::prelude::*;

/// The topology of the domain: periodic axes, and up to two mirror planes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Periodicity<const D: usize> {
    /// Per axis, `Some((lower, length))` when the axis is periodic.
    pub axes: [Option<(f64, f64)>; D],
    /// Symmetry planes that bound the fluid from above on their axes.
    pub mirrors: Mirrors,
}

/// A symmetry plane `x[axis] = plane` with the fluid on its lower side. Every fluid particle
/// within a kernel support of it has a mirror image: a neighbour at the reflected position
/// with the reflected velocity and the same pressure and viscosity. This is the exact
/// discrete reflection of a flow that is symmetric about the plane, so a half-width run
/// sees the same neighbourhoods as the full width (a wall of free-slip dummy particles would
/// not: their lattice, their missing viscous coupling and their pressure mirror differ from
/// the fluid they stand for).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mirror {
    /// Normal axis of the plane.
    pub axis: usize,
    /// Its coordinate, m.
    pub plane: f64,
}

impl Mirror {
    /// The reflection of `x` in the plane.
    #[inline]
    pub fn reflect<const D: usize>(&self, x: &Vector<D>) -> Vector<D> {
        let mut y = *x;
        y[self.axis] = 2.0 * self.plane - x[self.axis];
        y
    }

    /// The reflection of a vector (velocity, offset direction): the normal component flips.
    #[inline]
    pub fn reflect_vector<const D: usize>(&self, v: &Vector<D>) -> Vector<D> {
        let mut w = *v;
        w[self.axis] = -v[self.axis];
        w
    }
}

/// Up to two mirror planes on different axes: a half domain (one) or a quarter domain (two,
/// as the slump cone's two vertical symmetry planes). Planes on different axes are
/// orthogonal, so their reflections commute and a particle near both has three images: one
/// in each plane and one in both (the corner's). An image is named by a bit mask, bit `b` set
/// for a reflection in plane `b`; 0 is the particle itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mirrors {
    planes: [Option<Mirror>; 2],
    /// Per image and axis: the coordinate of the plane the axis is reflected in, if any.
    reflected: [[Option<f64>; MAX_AXES]; 4],
    /// Per image and axis: -1 where the image reverses the component, else 1.
    sign: [[f64; MAX_AXES]; 4],
}

/// Axes a mirror plane may be normal to (the engine runs in 2D and 3D).
const MAX_AXES: usize = 3;

impl Default for Mirrors {
    fn default() -> Self {
        Mirrors { planes: [None; 2], reflected: [[None; MAX_AXES]; 4], sign: [[1.0; MAX_AXES]; 4] }
    }
}

impl Mirrors {
    /// One plane, on an axis below 3 ([`Mirrors::add`] checks that; here an axis beyond
    /// the tables is an index out of bounds).
    pub fn one(mirror: Mirror) -> Self {
        let mut mirrors = Mirrors::default();
        mirrors.planes[0] = Some(mirror);
        mirrors.tabulate();
        mirrors
    }

    /// The per-image tables of [`Mirrors::reflect`] and [`Mirrors::reflect_vector`]. An
    /// image reflects each axis at most once: the planes lie on different axes.
    fn tabulate(&mut self) {
        for image in 0..4u8 {
            for (b, plane) in self.planes.iter().enumerate() {
                if let Some(m) = plane
                    && image & (1 << b) != 0
                {
                    self.reflected[image as usize][m.axis] = Some(m.plane);
                    self.sign[image as usize][m.axis] = -1.0;
                }
            }
        }
    }

    /// Adds a plane; refused for a third plane or a second one on the same axis.
    pub fn add(&mut self, mirror: Mirror) -> Result<()> {
        if mirror.axis >= MAX_AXES {
            return Err(Error::InvalidArgument(format!(
                "a mirror plane on axis {} (at most {MAX_AXES} axes)",
                mirror.axis
            )));
        }
        if self.planes().any(|m| m.axis == mirror.axis) {
            return Err(Error::InvalidArgument(format!(
                "axis {} already has a mirror plane",
                mirror.axis
            )));
        }
        match self.planes.iter_mut().find(|p| p.is_none()) {
            Some(slot) => {
                *slot = Some(mirror);
                self.tabulate();
                Ok(())
            }
            None => Err(Error::InvalidArgument("at most two mirror planes".into())),
        }
    }

    /// Whether there is no plane.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.planes[0].is_none()
    }

    /// The planes.
    pub fn planes(&self) -> impl Iterator<Item = Mirror> + '_ {
        self.planes.iter().flatten().copied()
    }

    /// The planes an image is reflected in.
    #[inline]
    fn of_image(&self, image: u8) -> impl Iterator<Item = Mirror> + '_ {
        self.planes
            .iter()
            .enumerate()
            .filter(move |(b, _)| image & (1 << b) != 0)
            .filter_map(|(_, m)| *m)
    }

    /// The axes whose component an image's vectors have reversed.
    pub fn flipped_axes(&self, image: u8) -> impl Iterator<Item = usize> + '_ {
        self.of_image(image).map(|m| m.axis)
    }

    /// Image `image` of the point `x`: `2 plane - x` on each reflected axis, as
    /// [`Mirror::reflect`] gives it.
    ///
    /// From the per-image table with constant component indices: reflecting through
    /// [`Mirror::reflect`] wrote one component of a vector on the stack and read the vector
    /// back whole, a store-forwarding stall on every image pair (a sixth of the viscous CG
    /// product of the half-width L-box). The same arithmetic, so the same bits.
    #[inline]
    pub fn reflect<const D: usize>(&self, image: u8, x: &Vector<D>) -> Vector<D> {
        let reflected = &self.reflected[image as usize];
        Vector::<D>::from_fn(|d, _| match reflected[d] {
            Some(plane) => 2.0 * plane - x[d],
            None => x[d],
        })
    }

    /// Image `image` of the vector `v` (velocity): the flipped axes' components reversed
    /// (a product with +-1, exact).
    #[inline]
    pub fn reflect_vector<const D: usize>(&self, image: u8, v: &Vector<D>) -> Vector<D> {
        let sign = &self.sign[image as usize];
        Vector::<D>::from_fn(|d, _| v[d] * sign[d])
    }

    /// The images of a particle at `x` that can lie within `support` of it: those whose
    /// every plane is closer than `support`.
    #[inline]
    pub fn images_near<const D: usize>(
        &self,
        x: &Vector<D>,
        support: f64,
    ) -> impl Iterator<Item = u8> + '_ {
        let near = self.planes.iter().enumerate().fold(0u8, |mask, (b, m)| match m {
            Some(m) if m.plane - x[m.axis] < support => mask | (1 << b),
            _ => mask,
        });
        (1u8..4).filter(move |image| image & near == *image)
    }
}

impl<const D: usize> Default for Periodicity<D> {
    fn default() -> Self {
        Periodicity { axes: [None; D], mirrors: Mirrors::default() }
    }
}

impl<const D: usize> Periodicity<D> {
    /// `x_i - x_j` by the minimum-image convention on periodic axes.
    #[inline]
    pub fn difference(&self, a: &Vector<D>, b: &Vector<D>) -> Vector<D> {
        let mut d = a - b;
        for (axis, p) in self.axes.iter().enumerate() {
            if let Some((_, length)) = p {
                d[axis] -= length * (d[axis] / length).round();
            }
        }
        d
    }

    /// Maps a position back into the periodic box.
    #[inline]
    pub fn wrap(&self, x: &mut Vector<D>) {
        for (axis, p) in self.axes.iter().enumerate() {
            if let Some((lower, length)) = *p {
                x[axis] = lower + (x[axis] - lower).rem_euclid(length);
            }
        }
    }

    /// Brings a particle that crossed a mirror plane back to its image (position and
    /// velocity), as the symmetric flow's partner would cross in the other direction.
    #[inline]
    pub fn reflect_back(&self, x: &mut Vector<D>, v: &mut Vector<D>) {
        for m in self.mirrors.planes() {
            if x[m.axis] > m.plane {
                *x = m.reflect(x);
                *v = m.reflect_vector(v);
            }
        }
    }

    /// Whether any axis is periodic.
    pub fn any(&self) -> bool {
        self.axes.iter().any(|a| a.is_some())
    }
}

/// `v.floor() as isize`, for every `v` (NaN and the saturated ends included), without the
/// call to libm's `floor` that the baseline x86-64 target makes of `f64::floor` (no SSE4.1
/// `roundsd`): the truncation toward zero, one less where it rounded a negative value up.
#[inline]
fn floor_to_isize(v: f64) -> isize {
    let t = v as isize;
    t.saturating_sub(isize::from((t as f64) > v))
}

/// Particles `range` of a position array binned into cubic cells.
#[derive(Debug, Clone)]
pub struct CellGrid<const D: usize> {
    origin: [f64; D],
    cell: [f64; D],
    dims: [usize; D],
    periodic: [bool; D],
    /// `start[c]..start[c + 1]` indexes `sorted` for the particles of cell `c`.
    start: Vec<u32>,
    /// Global particle indices, sorted by cell.
    sorted: Vec<u32>,
}

/// Most cells a grid may have; a particle flung far away is an error, not an allocation.
const MAX_CELLS: usize = 200_000_000;

impl<const D: usize> CellGrid<D> {
    /// Bins `positions[range]` into cells of width >= `support`.
    pub fn build(
        positions: &[Vector<D>],
        range: std::ops::Range<usize>,
        support: f64,
        periodicity: &Periodicity<D>,
    ) -> Result<Self> {
        Self::build_aligned(positions, range, support, periodicity, None)
    }

    /// [`CellGrid::build`] with the cell boundaries of the non-periodic axes on the lattice
    /// `anchor + k support` (e.g. another grid's [`CellGrid::origin`]) instead of at the
    /// particles' lower bound.
    ///
    /// Why: the search reuses one particle's gathered candidates for the next one in the
    /// same cell, once per grid. A fluid grid whose origin follows the fluid's lower bound
    /// cuts the cells differently from the wall grid and from one step to the next, so a
    /// run of particles that share a fluid cell straddles wall cells, and the run breaks
    /// as soon as the fluid moves; measured on the 59k reference scene, 1.6 queries per
    /// gathered set. On one lattice, the cell of a particle is the same in every grid and
    /// stays put until the particle crosses a boundary.
    pub fn build_aligned(
        positions: &[Vector<D>],
        range: std::ops::Range<usize>,
        support: f64,
        periodicity: &Periodicity<D>,
        anchor: Option<&[f64; D]>,
    ) -> Result<Self> {
        let slice = &positions[range.clone()];
        let mut lower = [f64::INFINITY; D];
        let mut upper = [f64::NEG_INFINITY; D];
        for x in slice {
            for d in 0..D {
                lower[d] = lower[d].min(x[d]);
                upper[d] = upper[d].max(x[d]);
            }
        }
        let mut origin = [0.0; D];
        let mut cell = [support; D];
        let mut dims = [1usize; D];
        let mut periodic = [false; D];
        for d in 0..D {
            if let Some((low, length)) = periodicity.axes[d] {
                let n = (length / support).floor() as usize;
                if n < 3 {
                    return Err(Error::InvalidArgument(format!(
                        "periodic length {length} m along axis {d} must be at least three kernel \
                         supports ({} m)",
                        3.0 * support
                    )));
                }
                origin[d] = low;
                dims[d] = n;
                cell[d] = length / n as f64;
                periodic[d] = true;
            } else if slice.is_empty() {
                origin[d] = 0.0;
            } else {
                origin[d] = match anchor {
                    Some(a) => {
                        let o = a[d] + ((lower[d] - a[d]) / support).floor() * support;
                        // Round-off may put the boundary just above the lowest particle.
                        if o > lower[d] { o - support } else { o }
                    }
                    None => lower[d] - 1e-9 * support,
                };
                dims[d] = (((upper[d] - origin[d]) / support).floor() as usize + 1).max(1);
            }
        }
        let total: usize = dims.iter().product();
        if total > MAX_CELLS || dims.contains(&0) {
            return Err(Error::OutOfRange(format!(
                "the particles span {total} grid cells: the state is invalid (a particle left \
                 the domain?)"
            )));
        }
        let mut grid = CellGrid {
            origin,
            cell,
            dims,
            periodic,
            start: vec![0; total + 1],
            sorted: vec![0; slice.len()],
        };
        let cell_ids: Vec<u32> =
            slice.par_iter().map(|x| grid.linear(&grid.cell_of(x)) as u32).collect();
        for &c in &cell_ids {
            grid.start[c as usize + 1] += 1;
        }
        for c in 0..total {
            grid.start[c + 1] += grid.start[c];
        }
        let mut fill = grid.start.clone();
        for (k, &c) in cell_ids.iter().enumerate() {
            let slot = &mut fill[c as usize];
            grid.sorted[*slot as usize] = (range.start + k) as u32;
            *slot += 1;
        }
        Ok(grid)
    }

    /// The lower corner of cell 0 (m).
    pub fn origin(&self) -> &[f64; D] {
        &self.origin
    }

    #[inline]
    fn cell_of(&self, x: &Vector<D>) -> [isize; D] {
        let mut c = [0isize; D];
        for d in 0..D {
            let k = floor_to_isize((x[d] - self.origin[d]) / self.cell[d]);
            c[d] = if self.periodic[d] { k.rem_euclid(self.dims[d] as isize) } else { k };
        }
        c
    }

    #[inline]
    fn linear(&self, c: &[isize; D]) -> usize {
        let mut index = 0usize;
        for d in (0..D).rev() {
            index = index * self.dims[d] + c[d].clamp(0, self.dims[d] as isize - 1) as usize;
        }
        index
    }

    /// Calls `visit(j)` for every particle of this grid in the `3^D` cells around `x`.
    ///
    /// Cells are numbered x fastest, so the three cells of a row along x hold consecutive
    /// particles: a row is one slice, `3^(D-1)` slices in all instead of `3^D` (the same
    /// particles in the same order). A periodic x axis wraps the row, and is visited cell
    /// by cell.
    #[inline]
    pub fn for_each_candidate(&self, x: &Vector<D>, mut visit: impl FnMut(usize)) {
        self.for_each_candidate_run(x, |run| {
            for &j in run {
                visit(j as usize);
            }
        });
    }

    /// [`CellGrid::for_each_candidate`] a slice of indices at a time, in the same order: one
    /// slice per x-row of cells (per cell along a periodic x axis).
    #[inline]
    fn for_each_candidate_run(&self, x: &Vector<D>, mut visit: impl FnMut(&[u32])) {
        if self.sorted.is_empty() {
            return;
        }
        if self.periodic[0] {
            return self.for_each_cell_slice(x, visit);
        }
        let centre = self.cell_of(x);
        let low = (centre[0] - 1).max(0);
        let high = (centre[0] + 1).min(self.dims[0] as isize - 1);
        if low > high {
            return;
        }
        self.for_each_cell_around(&centre, 1, |mut cell| {
            cell[0] = low;
            let first = self.linear(&cell);
            let last = first + (high - low) as usize;
            visit(&self.sorted[self.start[first] as usize..self.start[last + 1] as usize]);
        });
    }

    /// The candidates one slice per cell: the search along a periodic x axis, and the
    /// order the row slices must reproduce (test).
    fn for_each_cell_slice(&self, x: &Vector<D>, mut visit: impl FnMut(&[u32])) {
        let centre = self.cell_of(x);
        self.for_each_cell_around(&centre, 0, |cell| {
            let c = self.linear(&cell);
            visit(&self.sorted[self.start[c] as usize..self.start[c + 1] as usize]);
        });
    }

    /// Calls `visit(cell)` for the cells of the grid at offsets {-1, 0, 1} from `centre` along
    /// the axes `first_axis..D` (the axes below keep `centre`'s coordinate), periodic axes
    /// wrapped, cells outside a non-periodic axis skipped; the lowest axis varies fastest,
    /// matching the memory order.
    #[inline]
    fn for_each_cell_around(
        &self,
        centre: &[isize; D],
        first_axis: usize,
        mut visit: impl FnMut([isize; D]),
    ) {
        let mut offset = [0isize; D];
        for o in offset.iter_mut().skip(first_axis) {
            *o = -1;
        }
        loop {
            let mut cell = *centre;
            let mut inside = true;
            for d in first_axis..D {
                let k = centre[d] + offset[d];
                if self.periodic[d] {
                    cell[d] = k.rem_euclid(self.dims[d] as isize);
                } else if k < 0 || k >= self.dims[d] as isize {
                    inside = false;
                } else {
                    cell[d] = k;
                }
            }
            if inside {
                visit(cell);
            }
            let mut d = first_axis;
            loop {
                if d == D {
                    return;
                }
                offset[d] += 1;
                if offset[d] <= 1 {
                    break;
                }
                offset[d] = -1;
                d += 1;
            }
        }
    }

    /// Global indices of the grid's particles in cell order: the reordering permutation.
    pub fn cell_order(&self) -> &[u32] {
        &self.sorted
    }

    /// Bytes held by the grid.
    pub fn memory_bytes(&self) -> usize {
        4 * (self.start.len() + self.sorted.len())
    }
}

/// Per-pair geometry of every fluid particle's neighbourhood (compressed rows).
#[derive(Debug, Clone, Default)]
pub struct NeighbourList<const D: usize> {
    /// Pairs of fluid particle `i` are `start[i]..end[i]`.
    pub start: Vec<usize>,
    /// End of fluid particle `i`'s pairs; the parallel search leaves gaps between the
    /// regions of its chunks, so this is not always `start[i + 1]`.
    pub end: Vec<usize>,
    /// Its wall pairs begin at `wall_start[i]` (fluid pairs come first).
    pub wall_start: Vec<usize>,
    /// Its fluid pairs with a mirror image begin at `image_start[i]`: the search lists the
    /// direct neighbours first, then the images, so the loops that see an image reflected
    /// run over the direct pairs without a per-pair test ([`NeighbourList::direct_pairs`],
    /// [`NeighbourList::image_pairs`]) in the same order as over `fluid_pairs`.
    pub image_start: Vec<usize>,
    /// Neighbour index `j` (global particle index).
    pub index: Vec<u32>,
    /// `r_ij = x_i - x_j` (minimum image).
    pub offset: Vec<Vector<D>>,
    /// The kernel the pairs were listed for; `W(r_ij)` is recomputed from `offset`
    /// ([`NeighbourList::kernel_value`]) instead of stored: read once a step, in the kernel
    /// sums, it cost 8 bytes a pair (15 % of the list) for one square root.
    pub smoothing: Option<Wendland<D>>,
    /// `F(r_ij) = W'(r)/r`, so `grad_i W_ij = F r_ij`, stored in f32 (read as f64). Every
    /// sum that uses it reads the same rounded value, so what is exact by construction stays
    /// exact: the corrected gradient of a linear field (its moment matrix is summed from the
    /// same F), the symmetry of the operators (pair `ij` and pair `ji` round alike).
    pub gradient: Vec<f32>,
    /// Shao-Lo Laplacian weight `a_ij = -2 V_j F r^2 / ((r^2 + 0.01 h^2) c) >= 0`, with `c` the
    /// lattice calibration of `Wendland::lattice_laplacian_moment`.
    /// Stored in f32 as `gradient` is: the pressure matrix is then perturbed by 3e-8 relative,
    /// against its solve's tolerance of 1e-6.
    pub laplacian: Vec<f32>,
    /// Which mirror image of fluid particle `index` the pair's neighbour is ([`Mirrors`];
    /// 0: the particle itself). An image's velocity is seen reflected
    /// ([`NeighbourList::seen_velocity`]).
    pub image: Vec<u8>,
    /// The mirror planes of the images.
    pub mirrors: Mirrors,
    /// Per-task buffers of the search, kept with their capacity between rebuilds.
    scratch: Vec<Chunk<D>>,
}

/// What one parallel task of the search keeps between rebuilds.
#[derive(Debug, Clone, Default)]
struct Chunk<const D: usize> {
    /// Per particle: (direct fluid pairs, fluid pairs, all pairs).
    count: Vec<(usize, usize, usize)>,
    /// One per grid: the candidates of the cell the previous particle was in.
    candidates: Vec<Candidates<D>>,
    /// One per mirror image (bit masks 1-3) of the fluid grid: the candidates of the cell
    /// the previous particle's reflection was in.
    image_candidates: [Candidates<D>; 3],
    /// Pairs its region of the list holds.
    capacity: usize,
    /// Pairs it found in the last search.
    found: usize,
}

/// The constants of the per-pair geometry.
struct PairGeometry<'a, const D: usize> {
    kernel: &'a Wendland<D>,
    eps: f64,
    calibration: f64,
    particle_volume: f64,
}

/// One chunk's region of the list's arrays, filled from the front.
struct Region<'a, const D: usize> {
    index: &'a mut [u32],
    offset: &'a mut [Vector<D>],
    image: &'a mut [u8],
    gradient: &'a mut [f32],
    laplacian: &'a mut [f32],
    /// Pairs found so far (may exceed the region, which then only counts).
    used: usize,
}

impl<const D: usize> Region<'_, D> {
    /// Appends the pair `(j, r_ij)` with `|r_ij|^2 = r2` and its kernel terms.
    #[inline]
    fn push(&mut self, pair: &PairGeometry<'_, D>, j: u32, r: Vector<D>, r2: f64, image: u8) {
        let k = self.used;
        self.used += 1;
        if k >= self.index.len() {
            return;
        }
        let distance = r2.sqrt();
        let f = pair.kernel.gradient_factor(distance);
        self.index[k] = j;
        self.offset[k] = r;
        self.image[k] = image;
        self.gradient[k] = f as f32;
        self.laplacian[k] =
            (-2.0 * pair.particle_volume * f * r2 / (r2 + pair.eps) * pair.calibration) as f32;
    }
}

/// The particles of the `3^D` cells around one cell, their coordinates gathered axis by axis.
///
/// Particles are stored in cell order, so consecutive particles mostly share a cell and
/// with it the candidate set: gathered once, it is tested against each of them in a loop
/// over contiguous coordinates that the compiler vectorises, instead of one gather of
/// `x_j` per candidate and particle. The candidates and their order are those of
/// [`CellGrid::for_each_candidate`], and `r^2` is summed in the same order as
/// `Vector::norm_squared`, so the list is identical to the last bit.
#[derive(Debug, Clone, Default)]
struct Candidates<const D: usize> {
    cell: Option<[isize; D]>,
    index: Vec<u32>,
    coordinates: Vec<Vec<f64>>,
    distance2: Vec<f64>,
    /// Positions in `index` of the candidates within the support ([`Candidates::within`]).
    hits: Vec<u32>,
}

impl<const D: usize> Candidates<D> {
    /// Makes this the candidate set of `x`'s cell in `grid`, gathering it only if the cell
    /// changed since the last call.
    fn gather(&mut self, grid: &CellGrid<D>, positions: &[Vector<D>], x: &Vector<D>) {
        let cell = grid.cell_of(x);
        if self.cell == Some(cell) {
            return;
        }
        self.cell = Some(cell);
        self.index.clear();
        self.coordinates.resize_with(D, Vec::new);
        self.coordinates.iter_mut().for_each(Vec::clear);
        // A slice at a time: one capacity check per row instead of D + 1 per candidate
        // (the per-candidate pushes measured 10 % of a step on the reference scene).
        grid.for_each_candidate_run(x, |run| {
            self.index.extend_from_slice(run);
            for (d, c) in self.coordinates.iter_mut().enumerate() {
                c.extend(run.iter().map(|&j| positions[j as usize][d]));
            }
        });
    }

    /// Gathers into `hits[..n]`, returning `n`, the positions in `index` of the candidates
    /// closer than `sqrt(support2)`, other than `skip`, in candidate order (after
    /// [`Candidates::measure`]).
    ///
    /// Compacted without a branch: one candidate in six is a neighbour, in no pattern the
    /// branch predictor can learn, and a test-and-push loop paid a misprediction for most
    /// of the neighbours of a particle. Every candidate's position is written and the end
    /// advances only past the hits.
    fn within(&mut self, support2: f64, skip: u32) -> usize {
        self.hits.resize(self.index.len(), 0);
        let mut n = 0;
        for (c, (&j, &r2)) in self.index.iter().zip(&self.distance2).enumerate() {
            self.hits[n] = c as u32;
            n += usize::from((r2 < support2) & (j != skip));
        }
        n
    }

    /// `|x - x_j|^2` for every candidate into `distance2`.
    ///
    /// In 2D and 3D one pass over the coordinates, summed as `(d0^2 + d1^2) + d2^2`: the
    /// order of `Vector::norm_squared` (whose leading `0 + d0^2` is exact), so the same bits
    /// as the pass per axis it replaces, which zero-filled `distance2` and then read and
    /// wrote it once per axis (with the fill, 6.9 % of the L-box case's instructions).
    fn measure(&mut self, x: &Vector<D>) {
        self.distance2.clear();
        match self.coordinates.as_slice() {
            [c0, c1, c2] => {
                let (x0, x1, x2) = (x[0], x[1], x[2]);
                self.distance2.extend(c0.iter().zip(c1).zip(c2).map(|((&a, &b), &c)| {
                    let (d0, d1, d2) = (x0 - a, x1 - b, x2 - c);
                    d0 * d0 + d1 * d1 + d2 * d2
                }));
            }
            [c0, c1] => {
                let (x0, x1) = (x[0], x[1]);
                self.distance2.extend(c0.iter().zip(c1).map(|(&a, &b)| {
                    let (d0, d1) = (x0 - a, x1 - b);
                    d0 * d0 + d1 * d1
                }));
            }
            coordinates => {
                self.distance2.resize(self.index.len(), 0.0);
                for (d, c) in coordinates.iter().enumerate() {
                    let xd = x[d];
                    for (r2, &cd) in self.distance2.iter_mut().zip(c) {
                        let delta = xd - cd;
                        *r2 += delta * delta;
                    }
                }
            }
        }
    }
}

/// Particles handled per parallel task when building lists; fixed so results do not
/// depend on the thread count.
const CHUNK: usize = 512;

/// A chunk's region for `found` pairs: 3 % and one pair per particle to spare, so that the
/// slow growth of a neighbourhood from step to step seldom forces a second search.
fn with_margin(found: usize) -> usize {
    found + found / 32 + CHUNK
}

/// Splits `data` into consecutive mutable pieces of the given lengths.
pub(crate) fn split_lengths<'a, T>(mut data: &'a mut [T], lengths: &[usize]) -> Vec<&'a mut [T]> {
    let mut pieces = Vec::with_capacity(lengths.len());
    for &n in lengths {
        let (head, tail) = data.split_at_mut(n);
        pieces.push(head);
        data = tail;
    }
    pieces
}

impl<const D: usize> NeighbourList<D> {
    /// Lists the neighbours of particles `0..fluid_count` among all particles binned in `grids`.
    /// `grids[0]` must hold the fluid, the others walls (any order).
    pub fn build(
        positions: &[Vector<D>],
        fluid_count: usize,
        grids: &[&CellGrid<D>],
        kernel: &Wendland<D>,
        particle_volume: f64,
        periodicity: &Periodicity<D>,
    ) -> Self {
        let mut list = Self::default();
        list.rebuild(positions, fluid_count, grids, kernel, particle_volume, periodicity);
        list
    }

    /// [`NeighbourList::build`] into this list's storage. A list is 37 bytes a pair
    /// (about 70 MB for the 59k-particle reference scene at h/r0 = 1.0); allocating it afresh every step costs
    /// page faults that measured 20 % of the step, so the buffers are kept.
    // Longer than 120 lines: one pass of the hottest loop of a step, whose chunks write into
    // regions borrowed from six arrays of the list at once; cut apart, the regions, the
    // scratch and the grids would all have to cross function boundaries with their borrows.
    pub fn rebuild(
        &mut self,
        positions: &[Vector<D>],
        fluid_count: usize,
        grids: &[&CellGrid<D>],
        kernel: &Wendland<D>,
        particle_volume: f64,
        periodicity: &Periodicity<D>,
    ) {
        let support2 = kernel.support() * kernel.support();
        let eps = 0.01 * kernel.h * kernel.h;
        let calibration =
            1.0 / kernel.lattice_laplacian_moment(particle_volume.powf(1.0 / D as f64));
        let support = kernel.support();
        // Images closer than this to their particle are the particle sitting on the plane.
        let coincident2 = 1e-12 * support2;
        let periodic = periodicity.axes.iter().any(Option::is_some);
        let pair = PairGeometry { kernel, eps, calibration, particle_volume };
        self.scratch.resize_with(fluid_count.div_ceil(CHUNK), Chunk::default);
        // Each chunk writes its pairs straight into its own region of the arrays, sized from
        // the pairs it found last step plus a margin; a chunk that outgrows its region only
        // counts, and then the regions are resized and the search repeated (at the first
        // build, and rarely after). Regions leave gaps between chunks, which no pair range
        // covers: the list is the same, value for value, as a gap-free one.
        loop {
            let capacities: Vec<usize> = self.scratch.iter().map(|c| c.capacity).collect();
            let total: usize = capacities.iter().sum();
            self.index.resize(total, 0);
            self.offset.resize(total, Vector::<D>::zeros());
            self.image.resize(total, 0);
            self.gradient.resize(total, 0.0);
            self.laplacian.resize(total, 0.0);
            let regions: Vec<Region<'_, D>> = split_lengths(&mut self.index, &capacities)
                .into_iter()
                .zip(split_lengths(&mut self.offset, &capacities))
                .zip(split_lengths(&mut self.image, &capacities))
                .zip(split_lengths(&mut self.gradient, &capacities))
                .zip(split_lengths(&mut self.laplacian, &capacities))
                .map(|((((index, offset), image), gradient), laplacian)| Region {
                    index,
                    offset,
                    image,
                    gradient,
                    laplacian,
                    used: 0,
                })
                .collect();
            regions.into_par_iter().zip(self.scratch.par_iter_mut()).enumerate().for_each(
                |(c, (mut region, chunk))| {
                    let range = c * CHUNK..((c + 1) * CHUNK).min(fluid_count);
                    chunk.count.clear();
                    chunk.candidates.resize_with(grids.len(), Candidates::default);
                    chunk.candidates.iter_mut().for_each(|c| c.cell = None);
                    chunk.image_candidates.iter_mut().for_each(|c| c.cell = None);
                    for i in range {
                        let xi = positions[i];
                        let before = region.used;
                        let mut fluid_pairs = 0;
                        let mut direct_pairs = 0;
                        for (g, grid) in grids.iter().enumerate() {
                            if periodic {
                                grid.for_each_candidate(&xi, |j| {
                                    if j == i {
                                        return;
                                    }
                                    let r = periodicity.difference(&xi, &positions[j]);
                                    let r2 = r.norm_squared();
                                    if r2 < support2 {
                                        region.push(&pair, j as u32, r, r2, 0);
                                    }
                                });
                            } else {
                                let candidates = &mut chunk.candidates[g];
                                candidates.gather(grid, positions, &xi);
                                candidates.measure(&xi);
                                // A fluid particle is not its own neighbour; no wall
                                // particle has a fluid index.
                                let skip = if g == 0 { i as u32 } else { u32::MAX };
                                let hits = candidates.within(support2, skip);
                                let Candidates { index, distance2, hits: within, .. } =
                                    &*candidates;
                                for &c in &within[..hits] {
                                    let (j, r2) = (index[c as usize], distance2[c as usize]);
                                    let r = xi - positions[j as usize];
                                    region.push(&pair, j, r, r2, 0);
                                }
                            }
                            if g == 0 {
                                direct_pairs = region.used - before;
                                let mirrors = &periodicity.mirrors;
                                for image in mirrors.images_near(&xi, support) {
                                    // The images of the fluid near the planes: the originals
                                    // around the reflection of x_i (self-image included).
                                    let yi = mirrors.reflect(image, &xi);
                                    let mut visit = |j: u32| {
                                        let r = periodicity.difference(
                                            &xi,
                                            &mirrors.reflect(image, &positions[j as usize]),
                                        );
                                        let r2 = r.norm_squared();
                                        if r2 < support2 && r2 > coincident2 {
                                            region.push(&pair, j, r, r2, image);
                                        }
                                    };
                                    if periodic {
                                        grid.for_each_candidate(&yi, |j| visit(j as u32));
                                    } else {
                                        // The gathered set of the reflected cell, shared by
                                        // the run of particles whose reflections share it,
                                        // prefiltered by the vectorised |y_i - x_j|, equal to
                                        // |x_i - R x_j| up to round-off (hence the margin);
                                        // the pair is then tested and pushed exactly as a
                                        // candidate of the cell-by-cell search, so the list
                                        // is the same to the bit.
                                        let candidates =
                                            &mut chunk.image_candidates[image as usize - 1];
                                        candidates.gather(grid, positions, &yi);
                                        candidates.measure(&yi);
                                        let near2 = support2 * (1.0 + 1e-9);
                                        let hits = candidates.within(near2, u32::MAX);
                                        for &c in &candidates.hits[..hits] {
                                            visit(candidates.index[c as usize]);
                                        }
                                    }
                                }
                                fluid_pairs = region.used - before;
                            }
                        }
                        chunk.count.push((direct_pairs, fluid_pairs, region.used - before));
                    }
                    chunk.found = region.used;
                },
            );
            if self.scratch.iter().all(|c| c.found <= c.capacity) {
                break;
            }
            for chunk in &mut self.scratch {
                chunk.capacity = with_margin(chunk.found);
            }
        }
        self.mirrors = periodicity.mirrors;
        self.smoothing = Some(*kernel);
        self.start.clear();
        self.wall_start.clear();
        self.image_start.clear();
        self.end.clear();
        let mut base = 0;
        for chunk in &mut self.scratch {
            let mut at = base;
            for &(direct_pairs, fluid_pairs, all_pairs) in &chunk.count {
                self.start.push(at);
                self.image_start.push(at + direct_pairs);
                self.wall_start.push(at + fluid_pairs);
                at += all_pairs;
                self.end.push(at);
            }
            base += chunk.capacity;
            // Keep the region unless the pairs fell well below it.
            if with_margin(with_margin(chunk.found)) < chunk.capacity {
                chunk.capacity = with_margin(chunk.found);
            }
        }
    }

    /// Number of fluid particles listed.
    pub fn len(&self) -> usize {
        self.wall_start.len()
    }

    /// Whether no particle is listed.
    pub fn is_empty(&self) -> bool {
        self.wall_start.is_empty()
    }

    /// Pair range of particle `i`.
    #[inline]
    pub fn pairs(&self, i: usize) -> std::ops::Range<usize> {
        self.start[i]..self.end[i]
    }

    /// Fluid-pair range of particle `i`.
    #[inline]
    pub fn fluid_pairs(&self, i: usize) -> std::ops::Range<usize> {
        self.start[i]..self.wall_start[i]
    }

    /// The fluid pairs of particle `i` whose neighbour is a particle itself, not an image:
    /// the first part of [`NeighbourList::fluid_pairs`].
    #[inline]
    pub fn direct_pairs(&self, i: usize) -> std::ops::Range<usize> {
        self.start[i]..self.image_start[i]
    }

    /// The fluid pairs of particle `i` whose neighbour is a mirror image: the rest of
    /// [`NeighbourList::fluid_pairs`].
    #[inline]
    pub fn image_pairs(&self, i: usize) -> std::ops::Range<usize> {
        self.image_start[i]..self.wall_start[i]
    }

    /// Wall-pair range of particle `i`.
    #[inline]
    pub fn wall_pairs(&self, i: usize) -> std::ops::Range<usize> {
        self.wall_start[i]..self.end[i]
    }

    /// Bytes held by the list.
    pub fn memory_bytes(&self) -> usize {
        let pairs = self.index.len();
        pairs * (4 + 8 * D + 4 * 2 + 1) + 32 * self.start.len()
    }

    /// The velocity that fluid pair `k` presents, given its particle's velocity `v`: `v`
    /// itself, or its reflection for a mirror image.
    #[inline]
    pub fn seen_velocity(&self, k: usize, v: &Vector<D>) -> Vector<D> {
        match self.image[k] {
            0 => *v,
            image => self.mirrors.reflect_vector(image, v),
        }
    }

    /// `W(r_ij)` of pair `k`, from its offset: the value the search computed, to the bit
    /// (the same `sqrt` of the same `r^2`).
    #[inline]
    pub fn kernel_value(&self, k: usize) -> f64 {
        match &self.smoothing {
            Some(w) => w.value(self.offset[k].norm_squared().sqrt()),
            None => 0.0,
        }
    }

    /// Whether fluid pair `k` of particle `i` is `i`'s own mirror image.
    #[inline]
    pub fn is_self_image(&self, i: usize, k: usize) -> bool {
        self.image[k] != 0 && self.index[k] as usize == i
    }
}

/// The list of a fluid cloud alone, no walls and no periodic axes, with the kernel of
/// smoothing length `h` (the set-up of the operator tests of other modules).
#[cfg(test)]
pub(crate) fn fluid_only_list<const D: usize>(
    positions: &[Vector<D>],
    h: f64,
    particle_volume: f64,
) -> NeighbourList<D> {
    let kernel = Wendland::<D>::new(h);
    let p = Periodicity::default();
    let n = positions.len();
    let grid = CellGrid::build(positions, 0..n, kernel.support(), &p).unwrap();
    NeighbourList::build(positions, n, &[&grid], &kernel, particle_volume, &p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floor_to_isize_is_floor_then_cast() {
        let mut values = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            -1e-300,
            2.999_999_999_999_999_6,
            -2.999_999_999_999_999_6,
            4503599627370495.5,
            -4503599627370495.5,
            9.3e18,
            -9.3e18,
            1e300,
            -1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MIN_POSITIVE,
        ];
        values.extend((-2000..2000).map(|k| k as f64 * 0.0137));
        for v in values {
            assert_eq!(floor_to_isize(v), v.floor() as isize, "{v}");
        }
    }

    fn brute_force(
        positions: &[Vector<2>],
        i: usize,
        radius: f64,
        p: &Periodicity<2>,
    ) -> Vec<usize> {
        let mut v: Vec<usize> = (0..positions.len())
            .filter(|&j| j != i && p.difference(&positions[i], &positions[j]).norm() < radius)
            .collect();
        v.sort();
        v
    }

    fn scattered(n: usize) -> Vec<Vector<2>> {
        // A deterministic pseudo-random cloud (LCG), no external crate needed.
        let mut state = 12345u64;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..n).map(|_| Vector::<2>::new(3.0 * next(), 2.0 * next())).collect()
    }

    #[test]
    fn grid_finds_exactly_the_brute_force_neighbours() {
        let positions = scattered(600);
        let kernel = Wendland::<2>::new(0.1);
        for periodicity in [
            Periodicity::default(),
            Periodicity { axes: [Some((0.0, 3.0)), None], mirrors: Mirrors::default() },
        ] {
            let grid = CellGrid::build(&positions, 0..600, kernel.support(), &periodicity).unwrap();
            let list = NeighbourList::build(&positions, 600, &[&grid], &kernel, 0.01, &periodicity);
            for i in 0..600 {
                let mut found: Vec<usize> = list.pairs(i).map(|k| list.index[k] as usize).collect();
                found.sort();
                assert_eq!(found, brute_force(&positions, i, kernel.support(), &periodicity));
            }
        }
    }

    fn scattered_3d(n: usize, seed: u64) -> Vec<Vector<3>> {
        let mut state = seed;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..n).map(|_| Vector::<3>::new(2.0 * next(), 1.5 * next(), next())).collect()
    }

    #[test]
    fn rows_of_cells_visit_the_same_candidates_in_the_same_order_as_single_cells() {
        // The row-slice search must not change a single bit of any result: same particles,
        // same order, also for queries at the grid's edges and outside it (a fluid particle
        // looking into a wall grid) and with a periodic axis other than x.
        let positions = scattered_3d(800, 7);
        let outside = [
            Vector::<3>::new(-0.35, 0.5, 0.5),
            Vector::<3>::new(2.3, 0.5, 0.5),
            Vector::<3>::new(-0.2, -0.2, -0.2),
            Vector::<3>::new(5.0, 5.0, 5.0),
            Vector::<3>::new(1.0, 1.6, 1.2),
        ];
        let y_periodic =
            Periodicity { axes: [None, Some((0.0, 1.5)), None], mirrors: Mirrors::default() };
        for periodicity in [Periodicity::default(), y_periodic] {
            let grid = CellGrid::build(&positions, 0..800, 0.3, &periodicity).unwrap();
            for x in positions.iter().chain(&outside) {
                let (mut rows, mut cells) = (Vec::new(), Vec::new());
                grid.for_each_candidate(x, |j| rows.push(j));
                grid.for_each_cell_slice(x, |s| cells.extend(s.iter().map(|&j| j as usize)));
                assert_eq!(rows, cells, "query {x:?}");
            }
        }
    }

    #[test]
    fn a_list_rebuilt_into_used_storage_equals_a_fresh_one() {
        let kernel = Wendland::<3>::new(0.12);
        let p = Periodicity::default();
        let mut list = NeighbourList::default();
        // A larger cloud first, so the reused buffers are longer than the second list needs.
        for (n, seed) in [(1500, 3), (700, 11), (3000, 7)] {
            let positions = scattered_3d(n, seed);
            let grid = CellGrid::build(&positions, 0..n, kernel.support(), &p).unwrap();
            list.rebuild(&positions, n, &[&grid], &kernel, 1e-3, &p);
            let fresh = NeighbourList::build(&positions, n, &[&grid], &kernel, 1e-3, &p);
            // The regions (and so the raw arrays' gaps) may differ; every particle's pairs
            // must not, to the last bit.
            let rows = |l: &NeighbourList<3>| {
                (0..n)
                    .map(|i| {
                        let pairs: Vec<_> = l
                            .pairs(i)
                            .map(|k| {
                                (
                                    l.index[k],
                                    l.offset[k].map(f64::to_bits),
                                    l.image[k],
                                    [
                                        l.kernel_value(k),
                                        l.gradient[k].into(),
                                        l.laplacian[k].into(),
                                    ]
                                    .map(f64::to_bits),
                                )
                            })
                            .collect();
                        (l.wall_start[i] - l.start[i], pairs)
                    })
                    .collect::<Vec<_>>()
            };
            assert_eq!(rows(&list), rows(&fresh));
            assert_eq!(list.len(), n);
        }
    }

    #[test]
    fn grids_on_an_anchor_lattice_find_the_same_pairs_with_shared_cell_boundaries() {
        // Fluid and walls binned on the walls' lattice: every boundary of the fluid grid is
        // one of the wall grid's, and the list holds the same pairs (bit for bit, in another
        // order) as with each grid at its own lower bound.
        let positions = scattered_3d(3000, 5);
        let (kernel, p) = (Wendland::<3>::new(0.12), Periodicity::default());
        let s = kernel.support();
        let walls = CellGrid::build(&positions, 2000..3000, s, &p).unwrap();
        let anchored =
            CellGrid::build_aligned(&positions, 0..2000, s, &p, Some(walls.origin())).unwrap();
        let own = CellGrid::build(&positions, 0..2000, s, &p).unwrap();
        for d in 0..3 {
            let cells = (anchored.origin()[d] - walls.origin()[d]) / s;
            assert!((cells - cells.round()).abs() < 1e-9, "axis {d}: {cells} cells apart");
            assert!(anchored.origin()[d] <= own.origin()[d] + 1e-9 * s);
            assert!(own.origin()[d] - anchored.origin()[d] < s);
        }
        let sorted_rows = |fluid: &CellGrid<3>| {
            let list = NeighbourList::build(&positions, 2000, &[fluid, &walls], &kernel, 1e-3, &p);
            (0..2000)
                .map(|i| {
                    let mut row: Vec<_> = list
                        .pairs(i)
                        .map(|k| (list.index[k], list.laplacian[k].to_bits()))
                        .collect();
                    row.sort_unstable();
                    (list.fluid_pairs(i).len(), row)
                })
                .collect::<Vec<_>>()
        };
        assert_eq!(sorted_rows(&anchored), sorted_rows(&own));
    }

    #[test]
    fn wall_pairs_come_after_fluid_pairs() {
        let positions = scattered(300);
        let kernel = Wendland::<2>::new(0.12);
        let p = Periodicity::default();
        let fluid = CellGrid::build(&positions, 0..200, kernel.support(), &p).unwrap();
        let walls = CellGrid::build(&positions, 200..300, kernel.support(), &p).unwrap();
        let list = NeighbourList::build(&positions, 200, &[&fluid, &walls], &kernel, 0.01, &p);
        for i in 0..200 {
            assert!(list.fluid_pairs(i).all(|k| (list.index[k] as usize) < 200));
            assert!(list.wall_pairs(i).all(|k| (list.index[k] as usize) >= 200));
            assert_eq!(list.pairs(i).len(), brute_force(&positions, i, kernel.support(), &p).len());
        }
    }

    #[test]
    fn short_periodic_axis_is_refused() {
        let positions = scattered(10);
        let p = Periodicity { axes: [Some((0.0, 0.5)), None], mirrors: Mirrors::default() };
        assert!(CellGrid::build(&positions, 0..10, 0.2, &p).is_err());
    }

    /// The brute-force neighbours of `positions[i]` among the originals and their images.
    fn brute_force_with_images(
        positions: &[Vector<2>],
        i: usize,
        mirrors: &Mirrors,
        support: f64,
    ) -> Vec<(usize, u8)> {
        let mut expected = Vec::new();
        for (j, x) in positions.iter().enumerate() {
            for image in 0u8..4 {
                if image != 0 && mirrors.flipped_axes(image).count() != image.count_ones() as usize
                {
                    continue; // a plane the mirrors do not have
                }
                let xj = mirrors.reflect(image, x);
                let r = (positions[i] - xj).norm();
                if r < support && (image != 0 || j != i) && r > 1e-6 * support {
                    expected.push((j, image));
                }
            }
        }
        expected.sort();
        expected
    }

    #[test]
    fn the_tabulated_reflections_are_the_planes_applied_one_after_the_other() {
        // `Mirrors::reflect` and `reflect_vector` read per-image tables; they must give the
        // bits of `Mirror::reflect` applied plane by plane, for every image.
        let first = Mirror { axis: 2, plane: 0.3 };
        let second = Mirror { axis: 0, plane: -1.7 };
        let mut mirrors = Mirrors::one(first);
        mirrors.add(second).unwrap();
        assert!(mirrors.add(Mirror { axis: 1, plane: 0.0 }).is_err(), "at most two planes");
        assert!(Mirrors::default().add(Mirror { axis: 3, plane: 0.0 }).is_err());
        let x = Vector::<3>::new(0.123456789, -2.5e-3, 0.299999);
        for image in 0..4u8 {
            let mut y = x;
            let mut w = x;
            for (b, m) in [first, second].iter().enumerate() {
                if image & (1 << b) != 0 {
                    y = m.reflect(&y);
                    w = m.reflect_vector(&w);
                }
            }
            assert_eq!(mirrors.reflect(image, &x).map(f64::to_bits), y.map(f64::to_bits));
            assert_eq!(mirrors.reflect_vector(image, &x).map(f64::to_bits), w.map(f64::to_bits));
        }
    }

    #[test]
    fn mirror_images_are_the_neighbours_of_the_reflected_cloud() {
        // Particles below the plane y = 2 (a half domain), then also left of x = 2.5 (a
        // quarter domain with a corner): the list must hold exactly the brute-force neighbours
        // among the originals and their reflections in each plane and in both.
        let kernel = Wendland::<2>::new(0.1);
        let mut half = Mirrors::default();
        half.add(Mirror { axis: 1, plane: 2.0 }).unwrap();
        let mut quarter = half;
        quarter.add(Mirror { axis: 0, plane: 2.5 }).unwrap();
        assert!(quarter.add(Mirror { axis: 0, plane: 1.0 }).is_err(), "one plane per axis");
        for (mirrors, corner_images) in [(half, false), (quarter, true)] {
            let positions: Vec<Vector<2>> = scattered(3000)
                .into_iter()
                .filter(|x| mirrors.planes().all(|m| x[m.axis] < m.plane - 1e-6))
                .collect();
            let n = positions.len();
            let p = Periodicity { mirrors, ..Default::default() };
            let grid = CellGrid::build(&positions, 0..n, kernel.support(), &p).unwrap();
            let list = NeighbourList::build(&positions, n, &[&grid], &kernel, 0.01, &p);
            let mut seen = [0usize; 4];
            for i in 0..n {
                let mut found: Vec<(usize, u8)> =
                    list.pairs(i).map(|k| (list.index[k] as usize, list.image[k])).collect();
                found.sort();
                let expected = brute_force_with_images(&positions, i, &mirrors, kernel.support());
                assert_eq!(found, expected, "particle {i}");
                for k in list.pairs(i) {
                    let j = list.index[k] as usize;
                    let xj = mirrors.reflect(list.image[k], &positions[j]);
                    assert!((list.offset[k] - (positions[i] - xj)).norm() < 1e-12);
                    seen[list.image[k] as usize] += 1;
                }
                // The fluid pairs are the direct ones, then the images, with nothing between.
                let fluid = list.fluid_pairs(i);
                assert_eq!(list.direct_pairs(i).start, fluid.start);
                assert_eq!(list.direct_pairs(i).end, list.image_pairs(i).start);
                assert_eq!(list.image_pairs(i).end, fluid.end);
                assert!(list.direct_pairs(i).all(|k| list.image[k] == 0));
                assert!(list.image_pairs(i).all(|k| list.image[k] != 0));
            }
            assert!(seen[1] > 50, "the test must exercise images: {seen:?}");
            assert_eq!(seen[3] > 0, corner_images, "corner images: {seen:?}");
            // A reflected velocity flips the normal component of each of its planes only.
            let k = (0..list.len()).flat_map(|i| list.pairs(i)).find(|&k| list.image[k] == 1);
            let v = list.seen_velocity(k.unwrap(), &Vector::<2>::new(1.0, 2.0));
            assert_eq!(v, Vector::<2>::new(1.0, -2.0));
            if corner_images {
                let k = (0..list.len()).flat_map(|i| list.pairs(i)).find(|&k| list.image[k] == 3);
                let v = list.seen_velocity(k.unwrap(), &Vector::<2>::new(1.0, 2.0));
                assert_eq!(v, Vector::<2>::new(-1.0, -2.0));
            }
        }
    }
}
