//! The geometry: from a [`Packing`] to the box the lattice covers, which
//! axes are periodic, where the sample window lies, the node spacing, and
//! the spheres with their periodic and mirror images.
//!
//! - An axis that is periodic in the pack stays periodic.
//! - The flow axis, when the pack is walled along it, and the deposition
//!   axis z, which ends at the floor and at the open top of the pack, are
//!   cut to a window (by default the bulk: `margin` Sauter diameters from
//!   each end) and mirrored: the window and its mirror image form one
//!   periodic length. Mirroring keeps the pore space continuous across the
//!   seam, and the open space above the pack never enters.
//! - With [`Sample::Buffers`] the flow axis's window is instead framed by a
//!   layer of free fluid `buffer` diameters long before and after it, and
//!   that whole length is periodic; spheres are cut at the window's faces.
//! - Every other axis ends at no-slip walls: the fracture faces `x = 0` and
//!   `x = w` always, the side walls `y = 0` and `y = H` of a walled pack.
//!
//! The box is a [`Domain`]: node counts and spacing, which axes wrap, where
//! the walls are, and the spheres as explicit copies (images included),
//! each clipped to the part of a mirrored window it belongs to.

use proppack_core::analysis::{Region, sauter_mean_diameter, top_of_pack};
use proppack_core::{Error, Packing, Point, Real};

use crate::options::{FlowOptions, Sample};
use crate::walls;

/// The geometry to mesh: a box `extent` long along each axis (from `faces`
/// along walled axes, from 0 along periodic ones), spheres in it
/// (periodic images included, as explicit copies), node spacing and counts.
#[derive(Debug, Clone)]
pub(crate) struct Domain {
    /// Nodes along each axis; node `(i, j, k)` sits at `((i + 1/2) dx, ...)`.
    pub n: [usize; 3],
    /// Node spacing.
    pub dx: Real,
    /// Axes that wrap around; along the others the box ends at no-slip walls
    /// `faces` and `faces + extent`.
    pub periodic: [bool; 3],
    /// Sides of the box (`n dx` along periodic axes).
    pub extent: [Real; 3],
    /// Along walled axes, where the walls are: `faces` and `faces + extent`
    /// (0 and `extent` unless the nodes are centred between them).
    pub faces: [Real; 3],
    /// The spheres, in the domain's coordinates.
    pub spheres: Vec<Sphere>,
}

/// A sphere of the domain, solid only inside its clip box: the part of a
/// mirrored window it belongs to (so that a sphere cut by a mirror plane is
/// met by its own image there, and nothing else).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Sphere {
    /// Centre.
    pub c: Point,
    /// Radius.
    pub r: Real,
    /// Low corner of the clip box (`-inf` where unclipped).
    pub lo: [Real; 3],
    /// High corner of the clip box (`+inf` where unclipped).
    pub hi: [Real; 3],
}

impl Sphere {
    /// An unclipped sphere.
    pub(crate) fn new(c: Point, r: Real) -> Sphere {
        Sphere { c, r, lo: [Real::NEG_INFINITY; 3], hi: [Real::INFINITY; 3] }
    }

    /// The sphere moved by `shift` along `axis`, clip box and all.
    pub(crate) fn shifted(mut self, axis: usize, shift: Real) -> Sphere {
        self.c[axis] += shift;
        self.lo[axis] += shift;
        self.hi[axis] += shift;
        self
    }

    /// The part of the sphere's box inside its clip box along `axis`.
    pub(crate) fn span(&self, axis: usize) -> (Real, Real) {
        ((self.c[axis] - self.r).max(self.lo[axis]), (self.c[axis] + self.r).min(self.hi[axis]))
    }

    /// Whether `p` lies in the clip box.
    pub(crate) fn clips(&self, p: Point) -> bool {
        (0..3).all(|a| p[a] >= self.lo[a] && p[a] <= self.hi[a])
    }
}

impl Domain {
    /// The node at integer offset `d` from node `at`, wrapped along periodic
    /// axes, as a dense index, with the number of times it wrapped around
    /// `axis` (-1, 0 or 1); `None` outside the box.
    #[inline]
    pub(crate) fn neighbour(&self, at: [usize; 3], d: [i32; 3], axis: usize) -> Option<(usize, i32)> {
        let mut out = [0usize; 3];
        let mut wrapped = 0;
        for a in 0..3 {
            let n = self.n[a] as i64;
            let mut x = at[a] as i64 + i64::from(d[a]);
            // Links are one node long: at most one period away.
            let turn = i32::from(x >= n) - i32::from(x < 0);
            if turn != 0 {
                if !self.periodic[a] {
                    return None;
                }
                x -= i64::from(turn) * n;
            }
            if a == axis {
                wrapped = turn;
            }
            out[a] = x as usize;
        }
        Some((out[0] + self.n[0] * (out[1] + self.n[1] * out[2]), wrapped))
    }

    /// The node `(i, j, k)` of a dense index.
    #[inline]
    pub(crate) fn node_at(&self, dense: usize) -> [usize; 3] {
        let [n0, n1, _] = self.n;
        [dense % n0, (dense / n0) % n1, dense / (n0 * n1)]
    }
}

/// What the lattice does along one axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Bound {
    /// The pack's own period.
    Periodic,
    /// The window `[lo, hi]` of the pack, mirrored about `hi`.
    Mirror(Real, Real),
    /// The window `[lo, hi]` of the pack with free fluid `buffer` long
    /// before and after it, the whole periodic.
    Buffered { lo: Real, hi: Real, buffer: Real },
    /// No-slip walls at `0` and the box side.
    Walls,
}

/// The lattice box of a pack and what it samples.
#[derive(Debug, Clone)]
pub(crate) struct Setup {
    /// The meshed box.
    pub domain: Domain,
    /// Low corner of the domain in the pack's coordinates.
    pub origin: [Real; 3],
    /// The part of the pack the domain samples (the windows, unmirrored).
    pub region: Region,
    /// The Sauter mean diameter (0 for a pack without spheres).
    pub diameter: Real,
    /// The length that `resolution` counts nodes across: the Sauter mean
    /// diameter, or without spheres the narrowest walled gap (else the
    /// smallest side).
    pub scale: Real,
    /// With [`Sample::Buffers`]: the node layers of the window along the
    /// flow axis (the buffers are the layers before and after it).
    pub window_layers: Option<std::ops::Range<usize>>,
}

/// Builds the lattice box for `pack` and `options` (validated).
#[allow(clippy::too_many_lines, reason = "the lattice box, axis by axis, reads best as one sequence of steps")]
pub(crate) fn setup(pack: &Packing, options: &FlowOptions) -> Result<Setup, Error> {
    let size = pack.fracture.size();
    let axis = options.axis.index();
    let d = sauter_mean_diameter(&pack.radii).unwrap_or(0.0);
    // Without spheres the length scale is the narrowest walled gap (a slit),
    // or the smallest side.
    let walled = (0..3).filter(|&a| !pack.periodic.is(a) && a != axis && a != 2).map(|a| size[a]);
    let scale = if d > 0.0 {
        d
    } else {
        walled
            .fold(None, |m: Option<Real>, s| Some(m.map_or(s, |m| m.min(s))))
            .unwrap_or_else(|| size.iter().copied().fold(Real::INFINITY, Real::min))
    };
    let top = top_of_pack(pack).map_or(size[2], |t| t.min(size[2]));
    let mut bounds = [Bound::Walls; 3];
    for a in 0..3 {
        let windowed = a == axis || a == 2;
        bounds[a] = if pack.periodic.is(a) {
            Bound::Periodic
        } else if windowed {
            let end = if a == 2 { top } else { size[a] };
            let margin = options.margin * d;
            let (lo, hi) = match options.window {
                Some([lo, hi]) if a == axis => (lo, hi),
                _ => (margin, end - margin),
            };
            if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && hi <= size[a] && hi - lo >= 0.5 * scale) {
                return Err(Error::InvalidParameter {
                    name: "window",
                    value: (hi - lo).into(),
                    rule: "the sample window along an axis must lie in the box and be at least half a diameter long \
                           (a short pack, or a margin too wide for it)",
                });
            }
            if a == axis && options.sample == Sample::Buffers {
                Bound::Buffered { lo, hi, buffer: options.buffer * scale }
            } else {
                Bound::Mirror(lo, hi)
            }
        } else {
            Bound::Walls
        };
    }
    let dx_wanted = scale / options.resolution;
    let dx = spacing(&bounds, size, axis, dx_wanted)?;
    let mut n = [0usize; 3];
    let mut extent = [0.0; 3];
    let mut origin = [0.0; 3];
    let mut faces = [0.0; 3];
    let mut region = Region::new([0.0; 3], size);
    let mut window_layers = None;
    for a in 0..3 {
        match bounds[a] {
            Bound::Periodic => {
                n[a] = (size[a] / dx).round() as usize;
                extent[a] = size[a];
            }
            Bound::Mirror(lo, hi) => {
                let m = ((hi - lo) / dx).floor().max(1.0) as usize;
                bounds[a] = Bound::Mirror(lo, lo + m as Real * dx);
                // Saturating, here and below: a count beyond usize is
                // refused by the lattice's plan.
                n[a] = m.saturating_mul(2);
                extent[a] = 2.0 * m as Real * dx;
                origin[a] = lo;
                region.lo[a] = lo;
                region.hi[a] = lo + m as Real * dx;
            }
            Bound::Buffered { lo, hi, buffer } => {
                let m = ((hi - lo) / dx).floor().max(1.0) as usize;
                let layers = ((buffer / dx).round() as usize).max(1);
                bounds[a] = Bound::Buffered { lo, hi: lo + m as Real * dx, buffer: layers as Real * dx };
                n[a] = m.saturating_add(layers.saturating_mul(2));
                extent[a] = n[a] as Real * dx;
                origin[a] = lo - layers as Real * dx;
                region.lo[a] = lo;
                region.hi[a] = lo + m as Real * dx;
                window_layers = Some(layers..layers.saturating_add(m));
            }
            Bound::Walls => {
                let (nodes, first) = walls::wall_nodes(size[a] / dx, options.walls);
                n[a] = nodes;
                extent[a] = size[a];
                // Domain coordinates put node i at (i + 1/2) dx: move them
                // by the offset of the first node, the faces with them.
                origin[a] = (first - 0.5) * dx;
                faces[a] = -origin[a];
            }
        }
    }
    let periodic = bounds.map(|b| b != Bound::Walls);
    let reach = 2.0 * dx;
    // Spheres in domain coordinates, each clipped to the window it lies in
    // along mirrored axes (its mirror image takes the other half) and along
    // a buffered axis (the buffers are free fluid).
    let mut spheres: Vec<Sphere> = Vec::new();
    for (&c, &r) in pack.centers.iter().zip(&pack.radii) {
        let mut sphere = Sphere::new(c, r);
        for a in 0..3 {
            sphere.c[a] -= origin[a];
            match bounds[a] {
                Bound::Mirror(..) => {
                    sphere.lo[a] = 0.0;
                    sphere.hi[a] = 0.5 * extent[a];
                }
                Bound::Buffered { lo, hi, .. } => {
                    sphere.lo[a] = lo - origin[a];
                    sphere.hi[a] = hi - origin[a];
                }
                Bound::Periodic | Bound::Walls => {}
            }
        }
        if (0..3).all(|a| sphere.span(a).0 < sphere.span(a).1) {
            spheres.push(sphere);
        }
    }
    for a in 0..3 {
        if let Bound::Mirror(..) = bounds[a] {
            let e = extent[a];
            let mirrored: Vec<Sphere> = spheres
                .iter()
                .map(|s| {
                    let mut m = *s;
                    m.c[a] = e - s.c[a];
                    (m.lo[a], m.hi[a]) = (e - s.hi[a], e - s.lo[a]);
                    m
                })
                .collect();
            spheres.extend(mirrored);
        }
    }
    // Periodic images of everything within reach of a periodic face.
    let near = |s: &Sphere, a: usize, e: Real| {
        let (from, to) = s.span(a);
        to > -reach && from < e + reach
    };
    for a in 0..3 {
        if !periodic[a] {
            continue;
        }
        let e = extent[a];
        spheres.retain(|s| near(s, a, e));
        let images: Vec<Sphere> =
            spheres.iter().flat_map(|s| [s.shifted(a, -e), s.shifted(a, e)]).filter(|s| near(s, a, e)).collect();
        spheres.extend(images);
    }
    Ok(Setup {
        domain: Domain { n, dx, periodic, extent, faces, spheres },
        origin,
        region,
        diameter: d,
        scale,
        window_layers,
    })
}

/// The node spacing nearest `wanted` that fits a whole number of nodes into
/// every periodic side.
fn spacing(bounds: &[Bound; 3], size: [Real; 3], axis: usize, wanted: Real) -> Result<Real, Error> {
    let mut order: Vec<usize> = (0..3).filter(|&a| bounds[a] == Bound::Periodic).collect();
    order.sort_by_key(|&a| a != axis);
    let Some(&first) = order.first() else { return Ok(wanted) };
    let dx = size[first] / (size[first] / wanted).round().max(1.0);
    for &a in &order[1..] {
        let nodes = size[a] / dx;
        if (nodes - nodes.round()).abs() > 1e-9 * nodes {
            return Err(Error::InvalidParameter {
                name: "resolution",
                value: (size[first] / dx).into(),
                rule: "gives no spacing that fits a whole number of nodes into every periodic side \
                       (periodic sides must be commensurate: choose cell counts or a resolution that fit)",
            });
        }
    }
    Ok(dx)
}
