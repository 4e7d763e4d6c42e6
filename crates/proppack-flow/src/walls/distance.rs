//! Where a link meets a wall: the exact fraction `q` of a cut link at
//! which it first crosses a sphere's surface (the union of the spheres,
//! periodic and mirror images included, each within its clip box) or a
//! wall plane, computed from the spheres, never from voxels. The
//! interpolated rules ([`super::interpolated`], [`super::plane`]) take
//! their weights from it; halfway bounce-back needs none.

use std::collections::TryReserveError;

use proppack_core::{Point, Real};

use crate::domain::{Domain, Sphere};
use crate::plan::{filled, push, with_capacity};

/// The longest link the sphere grid serves, in node spacings.
pub(crate) const GRID_REACH: Real = 2.0;

/// Bytes per cell of a [`SphereGrid`] before its lists (a list's header and
/// its start).
pub(crate) const BYTES_PER_GRID_CELL: usize = std::mem::size_of::<Vec<u32>>() + 4;

/// The cell side of the [`SphereGrid`] of `domain` for links of length up to `reach`,
/// and the cells along each axis.
fn grid_shape(domain: &Domain, reach: Real) -> (Real, [usize; 3]) {
    let r_max = domain.spheres.iter().map(|s| s.r).fold(0.0, Real::max);
    // Cells of a radius: about six spheres to try per link in a dense
    // pack (cells of a diameter and more listed about twenty).
    let cell = r_max.max(2.0 * reach);
    (cell, domain.extent.map(|e| ((e / cell).ceil() as usize).max(1)))
}

/// Cells of the sphere grid that [`crate::mesh::mesh`] builds for `domain`.
pub(crate) fn grid_cells(domain: &Domain) -> usize {
    let (_, dims) = grid_shape(domain, GRID_REACH * domain.dx);
    dims.iter().try_fold(1usize, |acc, &n| acc.checked_mul(n)).unwrap_or(usize::MAX)
}

/// A uniform grid of sphere indices, each sphere listed in every cell its
/// box (grown by `reach`) touches, to find the spheres a short link can hit.
pub(crate) struct SphereGrid {
    cell: Real,
    dims: [usize; 3],
    start: Vec<u32>,
    items: Vec<u32>,
}

impl SphereGrid {
    /// The grid of `domain`'s spheres for links of length up to `reach`.
    pub(crate) fn new(domain: &Domain, reach: Real) -> Result<SphereGrid, TryReserveError> {
        let (cell, dims) = grid_shape(domain, reach);
        let range = |s: &Sphere, axis: usize| {
            let (from, to) = s.span(axis);
            let lo = ((from - reach) / cell).floor().max(0.0) as usize;
            let hi = (((to + reach) / cell).floor().max(0.0) as usize).min(dims[axis] - 1);
            lo.min(dims[axis] - 1)..=hi
        };
        let mut lists: Vec<Vec<u32>> = filled(dims[0] * dims[1] * dims[2], Vec::new())?;
        for (index, s) in domain.spheres.iter().enumerate() {
            for k in range(s, 2) {
                for j in range(s, 1) {
                    for i in range(s, 0) {
                        push(&mut lists[i + dims[0] * (j + dims[1] * k)], index as u32)?;
                    }
                }
            }
        }
        let mut start = with_capacity(lists.len() + 1)?;
        let mut items = with_capacity(lists.iter().map(Vec::len).sum())?;
        start.push(0);
        for list in lists {
            items.extend(list);
            start.push(items.len() as u32);
        }
        Ok(SphereGrid { cell, dims, start, items })
    }

    fn near(&self, p: Point) -> &[u32] {
        let index = |axis: usize| ((p[axis] / self.cell).floor().max(0.0) as usize).min(self.dims[axis] - 1);
        let c = index(0) + self.dims[0] * (index(1) + self.dims[1] * index(2));
        &self.items[self.start[c] as usize..self.start[c + 1] as usize]
    }
}

/// The fraction `q` in `(0, 1]` of the link from `p` along `v` at which it
/// first meets a sphere or a wall plane (1 when rounding hides the
/// crossing), and whether what it meets first is a plane.
pub(crate) fn wall_distance(domain: &Domain, grid: &SphereGrid, p: Point, v: Point) -> (Real, bool) {
    let mut t = 1.0;
    let mut plane_hit = false;
    for axis in 0..3 {
        if domain.periodic[axis] || v[axis] == 0.0 {
            continue;
        }
        let plane = domain.faces[axis] + if v[axis] > 0.0 { domain.extent[axis] } else { 0.0 };
        // A link that leaves the box meets its face, even where rounding
        // puts the crossing a hair beyond the link's end.
        let hit = (plane - p[axis]) / v[axis];
        if hit >= 0.0 && hit < t + 1e-9 {
            t = hit.min(1.0);
            plane_hit = true;
        }
    }
    let a = v.length_squared();
    for &s in grid.near(p) {
        let sphere = &domain.spheres[s as usize];
        let d = p - sphere.c;
        let b = v.dot(d);
        let cc = d.length_squared() - sphere.r * sphere.r;
        // Moving towards the centre from outside the sphere.
        if b >= 0.0 || cc < 0.0 {
            continue;
        }
        let disc = b * b - a * cc;
        if disc < 0.0 {
            continue;
        }
        // The nearer root of a t^2 + 2 b t + cc = 0, in the form without
        // cancellation (b < 0). A ray from the fluid meets the solid first
        // on a sphere's surface inside its clip box (across a mirror plane
        // the solid goes on in the sphere's image, which the ray then meets
        // before the plane).
        let hit = cc / (-b + disc.sqrt());
        if hit < t && sphere.clips(p + v * hit) {
            t = hit;
            plane_hit = false;
        }
    }
    (t.max(0.0), plane_hit)
}

#[cfg(test)]
mod tests {
    use proppack_core::point;

    use super::*;
    use crate::d3q19::{C, opposite};
    use crate::mesh::{mesh, solid_nodes};
    use crate::options::WallTreatment;

    /// The first crossing in `[0, 1]` of the link from `p` along `v` (from
    /// outside) with the surface of `s`: the smaller root of `|p + t v -
    /// c|^2 = r^2` by the textbook formula.
    fn entry(p: Point, v: Point, s: &Sphere) -> Option<Real> {
        let d = p - s.c;
        let (a, b, c) = (v.dot(v), 2.0 * v.dot(d), d.dot(d) - s.r * s.r);
        let disc = b * b - 4.0 * a * c;
        let t = (-b - disc.sqrt()) / (2.0 * a);
        (disc >= 0.0 && (0.0..=1.0).contains(&t)).then_some(t)
    }

    /// Where node `at` of `domain` lies (cell centres).
    fn position(domain: &Domain, at: [usize; 3]) -> Point {
        at.map(|i| (i as Real + 0.5) * domain.dx).into()
    }

    /// Every link into the solid of every fluid node of `domain`: the
    /// node's position and the link as a vector, in node order.
    fn cut_links(domain: &Domain) -> Vec<(Point, Point)> {
        let in_union = |x: Point| domain.spheres.iter().any(|s| (x - s.c).length_squared() < s.r * s.r);
        let solid = solid_nodes(domain).unwrap();
        let mut links = Vec::new();
        for dense in (0..solid.len()).filter(|&d| !solid[d]) {
            let p = position(domain, domain.node_at(dense));
            for c in &C[1..] {
                let v = point(Real::from(c[0]), Real::from(c[1]), Real::from(c[2])) * domain.dx;
                if in_union(p + v) {
                    links.push((p, v));
                }
            }
        }
        links
    }

    #[test]
    fn links_between_two_spheres_at_small_gaps_end_at_the_exact_crossing() {
        // Pairs of spheres (d = 1) at gaps of 0, 0.01, 0.05 and 0.1 d, their
        // line of centres off the lattice axes, at 12 nodes per d: every cut
        // link of every fluid node, those in the neck between them included,
        // ends where the textbook root puts it.
        let (r, dx) = (0.5, 1.0 / 12.0);
        let axis = point(0.8, 0.48, 0.36).normalize();
        for gap in [0.0, 0.01, 0.05, 0.1] {
            let a = point(0.97, 1.01, 1.03);
            let b = a + axis * (2.0 * r + gap);
            let domain = Domain {
                n: [36, 30, 30],
                dx,
                periodic: [true; 3],
                extent: [3.0, 2.5, 2.5],
                faces: [0.0; 3],
                spheres: vec![Sphere::new(a, r), Sphere::new(b, r)],
            };
            let grid = SphereGrid::new(&domain, GRID_REACH * dx).unwrap();
            let mid = (a + b) * 0.5;
            let links = cut_links(&domain);
            let (cut, mut in_neck) = (links.len(), 0);
            for (p, v) in links {
                let t = domain.spheres.iter().filter_map(|s| entry(p, v, s)).reduce(Real::min).unwrap();
                let (q, plane) = wall_distance(&domain, &grid, p, v);
                assert!(!plane && (q - t).abs() < 1e-12, "gap {gap}: node {p}, link {v}: q {q}, exact {t}");
                // A node within a diameter's fifth of the contact point,
                // between the two spheres.
                in_neck += usize::from((p - mid).length() < 0.2);
            }
            assert!(cut > 0 && in_neck > 0, "gap {gap}: {cut} cut links, {in_neck} in the neck");
        }
    }

    #[test]
    fn links_into_two_overlapping_spheres_stop_at_the_first_crossing_of_their_union() {
        // Two spheres of radius 0.5 whose centres are 0.8 r apart, off the
        // nodes, in a periodic box with no images near them. A fluid node
        // sees the union: its links end on whichever surface they cross
        // first. Two kinds of link catch a rule that looks at one sphere
        // only: those whose entry into the sphere with the nearer centre
        // lies inside the other one (the wall is the other's surface), and
        // those that enter both, the second inside the first (the lens).
        let r = 0.5;
        let a = point(0.93, 1.02, 0.97);
        let b = a + point(0.8, 0.6, 0.0) * (0.8 * r);
        let dx = 0.1;
        let domain = Domain {
            n: [24, 20, 20],
            dx,
            periodic: [true; 3],
            extent: [2.4, 2.0, 2.0],
            faces: [0.0; 3],
            spheres: vec![Sphere::new(a, r), Sphere::new(b, r)],
        };
        let inside = |x: Point, s: &Sphere| (x - s.c).length_squared() < s.r * s.r;
        let in_union = |x: Point| domain.spheres.iter().any(|s| inside(x, s));
        // Solid: exactly the nodes inside either sphere, the lens's among them.
        let solid = solid_nodes(&domain).unwrap();
        let mut in_lens = 0;
        for (dense, &s) in solid.iter().enumerate() {
            let x = position(&domain, domain.node_at(dense));
            assert_eq!(s, in_union(x), "node {:?}", domain.node_at(dense));
            in_lens += usize::from(domain.spheres.iter().all(|s| inside(x, s)));
        }
        assert!(in_lens > 0);
        let exact = |p: Point, v: Point| {
            let [ta, tb] = [0, 1].map(|s| entry(p, v, &domain.spheres[s]));
            let t = ta.into_iter().chain(tb).reduce(Real::min).expect("a link into the solid meets a surface");
            (t, ta, tb)
        };
        let grid = SphereGrid::new(&domain, GRID_REACH * dx).unwrap();
        let links = cut_links(&domain);
        let (cut, mut hidden, mut through_lens) = (links.len(), 0, 0);
        for (p, v) in links {
            let (t, ta, tb) = exact(p, v);
            let (q, plane) = wall_distance(&domain, &grid, p, v);
            assert!(!plane);
            assert!((q - t).abs() < 1e-12, "node {p}, link {v}: q = {q}, first crossing at {t}");
            let (near, far) = if (p - a).length() < (p - b).length() { (ta, 1) } else { (tb, 0) };
            if let Some(tn) = near
                && inside(p + v * tn, &domain.spheres[far])
            {
                hidden += 1;
                assert!(q < tn - 1e-3, "node {p}, link {v}: the nearer sphere's entry is not the wall");
            }
            if let (Some(ta), Some(tb)) = (ta, tb) {
                let (first, second, later) = if ta < tb { (0, 1, tb) } else { (1, 0, ta) };
                if inside(p + v * later, &domain.spheres[first]) {
                    through_lens += 1;
                    let s = &domain.spheres[second];
                    assert!((p + v * later - s.c).length() - s.r < 1e-12);
                }
            }
        }
        assert!(hidden > 0 && through_lens > 0, "{cut} cut links: {hidden} hidden, {through_lens} through the lens");
        // The mesh stores each of them with the weight of that distance.
        let m = mesh(&domain, WallTreatment::Interpolated, 2).unwrap();
        assert_eq!(m.wall_links, cut);
        assert!(m.walls.links.len() > cut / 2, "{} of {cut} links interpolated", m.walls.links.len());
        for l in &m.walls.links {
            let p = position(&domain, domain.node_at(m.cell[l.node as usize] as usize));
            let c = C[opposite(usize::from(l.dir))];
            let (q, ..) = exact(p, point(Real::from(c[0]), Real::from(c[1]), Real::from(c[2])) * dx);
            assert!((l.kappa - (1.0 - 2.0 * q) / (1.0 + 2.0 * q)).abs() < 1e-12);
        }
    }
}
