//! The bottom layer (paper sections 3.1, 3.2 (1) and 3.4).
//!
//! 1. Four corner spheres, in the order (0, 0), (W, 0), (0, H), (W, H); a
//!    corner that would overlap an earlier one is left out, so a side of one
//!    diameter up to just under two holds a single sphere across it.
//! 2. Each edge between two corners gets as many spheres as fit (for one
//!    size, `n = floor(side / d)` counting the corners); the slack left over
//!    is shared out among the gaps with Monte Carlo weights, cumulatively
//!    (`gap_k = slack xi_k / sum xi`, each centre its touching distance plus
//!    its gap after the previous one), so the last sphere touches the far
//!    corner. Each edge draws its own weights, in the paper's order: y = 0,
//!    x = 0, y = height, x = width. An edge with one corner missing is a
//!    touching row from the corner that is there.
//! 3. Inward filling: candidates on the floor touching two floor spheres
//!    (eq. 13), or one floor sphere and a side wall, or two side walls (a
//!    corner still free), are tried nearest to a side wall first (eqs. 15,
//!    27), until no sphere fits on the floor.
//!
//! With several sizes, every sphere's class is drawn first (corners, each
//! next edge sphere, each fill sphere); an edge ends at the first drawn
//! sphere that does not fit, and the fill draws among the classes that
//! still fit somewhere on the floor.
//!
//! Periodic along y ([`crate::Scene::periodic`]) the rule keeps the walls
//! that exist, the two fracture faces:
//!
//! 1. No corners. Each face's edge (x = 0, then x = w) is a ring around the
//!    periodic height: its first sphere at y = r (where the walled box has
//!    its corner), then as many spheres as fit before the ring closes on
//!    that first one across the boundary. The slack is shared out as above
//!    among all the gaps of the ring, the wrap-around gap (between the last
//!    sphere and the first) included, so no gap is special.
//! 2. Inward filling as above, nearest to a fracture face (`min(x, w - x)`),
//!    with the images of the spheres across the boundary. In place of the
//!    four corners, each face offers the point at y = r: a strip of floor
//!    whose face line no sphere reaches has no vertex, and that point lets
//!    the fill start there.

use std::ops::ControlFlow;

use rand::RngExt;

use super::Engine;
use super::candidates::{Candidate, Queue};
use super::grid::{Entry, Grid};
use crate::error::Error;
use crate::geometry::tangency::{sphere_two_planes, two_spheres_plane};
use crate::geometry::{PLACEMENT_TOLERANCE, Wall};
use crate::math::{Point, Real, X, Y, Z, point};
use crate::pack::{Rule, Support, Supports};
use crate::scene::BottomLayer;

/// Slack below this (in diameters) is treated as none: the edge spheres then
/// touch, whatever the seed. Box sizes within it of an exact multiple of d
/// count as the multiple.
const NO_SLACK: Real = 1e-10;

/// Number of spheres of diameter `d` that fit along `side`.
fn fit_count(side: Real, d: Real) -> usize {
    ((side / d + NO_SLACK).floor() as usize).max(1)
}

/// Distance along an edge between the centres of two touching spheres of
/// radii `a` and `b` that both rest on the floor and touch the same side
/// wall: their centres also differ by `a - b` across the wall and in height,
/// so `(a + b)^2 = gap^2 + 2 (a - b)^2`. For size ratios beyond 3 + 2 sqrt 2
/// the small one tucks under the large one and the distance is 0.
fn edge_spacing(a: Real, b: Real) -> Real {
    ((a + b) * (a + b) - 2.0 * (a - b) * (a - b)).max(0.0).sqrt()
}

fn floor_support() -> Supports {
    Supports::new(&[Support::Wall(Wall::Floor)])
}

impl Engine<'_> {
    /// Lays the bottom layer; returns whether it depends on the seed.
    pub(super) fn lay_bottom(&mut self, bottom: &BottomLayer) -> Result<bool, Error> {
        // Regular layers are made of the largest class.
        let r = self.classes[0].radius;
        let seed_dependent = match bottom {
            BottomLayer::MonteCarlo if self.periodic.is(Y) => self.lay_face_rings(),
            BottomLayer::MonteCarlo => self.lay_corners_and_edges(),
            BottomLayer::Square => {
                let (nx, ny) = (fit_count(self.size[0], 2.0 * r), fit_count(self.size[1], 2.0 * r));
                let layer =
                    (0..ny).flat_map(|j| (0..nx).map(move |i| [r + 2.0 * r * i as Real, r + 2.0 * r * j as Real]));
                self.lay_seed_layer(layer, r);
                false
            }
            BottomLayer::Hexagonal => {
                let (w, h) = (self.size[0], self.size[1]);
                let row_step = 3f64.sqrt() * r;
                let rows = ((h - 2.0 * r) / row_step + NO_SLACK).floor() as usize + 1;
                let layer = (0..rows).flat_map(move |j| {
                    let shift = if j % 2 == 1 { r } else { 0.0 };
                    let n = if w - shift >= 2.0 * r { fit_count(w - shift, 2.0 * r) } else { 0 };
                    (0..n).map(move |i| [r + shift + 2.0 * r * i as Real, r + row_step * j as Real])
                });
                self.lay_seed_layer(layer, r);
                false
            }
            BottomLayer::Custom(centres) => {
                self.lay_custom_layer(centres, r)?;
                false
            }
        };
        self.fill_floor();
        Ok(seed_dependent)
    }

    /// Whether a sphere `(c, r)` overlaps nothing placed so far.
    fn fits(&self, c: Point, r: Real) -> bool {
        self.clear_since(c, r, 0)
    }

    /// Corners, then the four edges with Monte Carlo slack.
    fn lay_corners_and_edges(&mut self) -> bool {
        let (w, h) = (self.size[0], self.size[1]);
        let mut corners: [Option<usize>; 4] = [None; 4];
        for (k, (far_x, far_y)) in [(false, false), (true, false), (false, true), (true, true)].into_iter().enumerate()
        {
            if self.stop.is_some() {
                break;
            }
            let Some(class) = self.draw_class() else { break };
            let r = self.classes[class].radius;
            let c = point(if far_x { w - r } else { r }, if far_y { h - r } else { r }, r);
            if self.fits(c, r) {
                corners[k] = Some(self.len());
                self.place(c, r, Rule::Corner, floor_support());
            }
        }
        let edges = [(Wall::YMin, X, 0, 1), (Wall::XMin, Y, 0, 2), (Wall::YMax, X, 2, 3), (Wall::XMax, Y, 1, 3)];
        let mut random = false;
        for (wall, along, from, to) in edges {
            random |= self.lay_edge(wall, along, corners[from], corners[to]);
        }
        random
    }

    /// The spheres along the edge of `wall` and the floor, between two
    /// corner spheres; returns whether their positions depend on the seed.
    fn lay_edge(&mut self, wall: Wall, along: usize, start: Option<usize>, end: Option<usize>) -> bool {
        // Anchor at the first corner that is there; run towards the other.
        let (anchor, terminal, dir) = match (start, end) {
            (Some(a), b) => (a, b, 1.0),
            (None, Some(b)) => (b, None, -1.0),
            (None, None) => return false,
        };
        let side = self.size[along];
        let anchor_radius = self.radii[anchor];
        let anchor_at = self.centers[anchor][along];
        // Chain of (radius, touching distance from the previous sphere).
        let mut chain: Vec<(Real, Real)> = Vec::new();
        let (mut last_radius, mut travelled) = (anchor_radius, 0.0);
        loop {
            if self.stop.is_some() || chain.len() + self.len() >= self.max_count {
                break;
            }
            let Some(class) = self.draw_class() else { break };
            let r = self.classes[class].radius;
            let step = edge_spacing(last_radius, r);
            let at = anchor_at + dir * (travelled + step);
            let before_terminal = terminal.is_none_or(|t| {
                travelled + step + edge_spacing(r, self.radii[t])
                    <= (self.centers[t][along] - anchor_at).abs() + NO_SLACK
            });
            let fits = before_terminal && at >= r - NO_SLACK && at <= side - r + NO_SLACK;
            if !fits {
                break;
            }
            chain.push((r, step));
            travelled += step;
            last_radius = r;
        }
        // Share the slack before the terminal corner among all the gaps.
        let mut gaps = vec![0.0; chain.len() + 1];
        let mut random = false;
        if let Some(t) = terminal {
            let total = (self.centers[t][along] - anchor_at).abs();
            let slack = total - travelled - edge_spacing(last_radius, self.radii[t]);
            // Draws in (0, 1], so that the sum of the weights is never 0.
            let weights: Vec<Real> = (0..gaps.len()).map(|_| 1.0 - self.rng.random::<Real>()).collect();
            let sum: Real = weights.iter().sum();
            random = slack > NO_SLACK && gaps.len() >= 2;
            for (gap, w) in gaps.iter_mut().zip(&weights) {
                *gap = if slack > NO_SLACK { slack * w / sum } else { slack / weights.len() as Real };
            }
        }
        let mut at = anchor_at;
        for (&(r, step), gap) in chain.iter().zip(&gaps) {
            at += dir * (step + gap);
            let mut c = point(0.0, 0.0, r);
            c[along] = at;
            c[wall.axis()] = wall.center_coordinate_in(self.size, r);
            // With very unequal sizes the shared slack can push a large sphere
            // into the side wall or a neighbour; such a sphere is left out
            // (the inward fill takes its place).
            let inside = c[along] >= r - NO_SLACK && c[along] <= side - r + NO_SLACK;
            if self.stop.is_none() && inside && self.fits(c, r) {
                self.place(c, r, Rule::Edge, floor_support());
            }
        }
        random
    }

    /// Periodic y: the two face edges as rings; returns whether their
    /// positions depend on the seed.
    fn lay_face_rings(&mut self) -> bool {
        let mut random = false;
        for wall in [Wall::XMin, Wall::XMax] {
            random |= self.lay_ring(wall);
        }
        random
    }

    /// The spheres along the edge of fracture face `wall` and the floor,
    /// once around the periodic height, the slack shared among all the gaps
    /// (the wrap-around one included); returns whether their positions
    /// depend on the seed. A sphere that overlaps an earlier one (the other
    /// face's ring in a fracture under 2 d wide) is left out.
    fn lay_ring(&mut self, wall: Wall) -> bool {
        let side = self.size[Y];
        if self.stop.is_some() {
            return false;
        }
        let Some(class) = self.draw_class() else { return false };
        let first = self.classes[class].radius;
        // Chain of (radius, touching distance from the previous sphere),
        // from the first sphere on.
        let mut chain: Vec<(Real, Real)> = vec![(first, 0.0)];
        let (mut last_radius, mut travelled) = (first, 0.0);
        loop {
            if self.stop.is_some() || chain.len() + self.len() >= self.max_count {
                break;
            }
            let Some(class) = self.draw_class() else { break };
            let r = self.classes[class].radius;
            let step = edge_spacing(last_radius, r);
            // The ring must still close: the first sphere's image lies one height on.
            if travelled + step + edge_spacing(r, first) > side + NO_SLACK {
                break;
            }
            chain.push((r, step));
            travelled += step;
            last_radius = r;
        }
        // `gaps[0]` is the wrap-around gap (after the last sphere, before the
        // first one's image); `gaps[k]` comes before sphere k. A height of at
        // least 2 d leaves room for the first sphere's own image.
        let slack = side - travelled - edge_spacing(last_radius, first);
        let weights: Vec<Real> = (0..chain.len()).map(|_| 1.0 - self.rng.random::<Real>()).collect();
        let sum: Real = weights.iter().sum();
        let gaps: Vec<Real> = weights
            .iter()
            .map(|w| if slack > NO_SLACK { slack * w / sum } else { slack / weights.len() as Real })
            .collect();
        let mut at = first;
        for (k, (&(r, step), gap)) in chain.iter().zip(&gaps).enumerate() {
            if k > 0 {
                at += step + gap;
            }
            let mut c = point(0.0, at, r);
            c[X] = wall.center_coordinate_in(self.size, r);
            let c = self.wrap(c);
            if self.stop.is_none() && self.fits(c, r) {
                self.place(c, r, Rule::Edge, floor_support());
            }
        }
        slack > NO_SLACK && chain.len() >= 2
    }

    fn lay_seed_layer(&mut self, layer: impl Iterator<Item = [Real; 2]>, r: Real) {
        for [x, y] in layer {
            if self.stop.is_some() {
                break;
            }
            self.place(point(x, y, r), r, Rule::SeedLayer, floor_support());
        }
    }

    /// A user-supplied floor layer of the largest spheres (in user units;
    /// scaled here), checked for containment and overlaps first.
    fn lay_custom_layer(&mut self, centres: &[[Real; 2]], r: Real) -> Result<(), Error> {
        let unit_side = [self.size[0], self.size[1]];
        let mut scaled = Vec::with_capacity(centres.len());
        let mut check = Grid::new(self.size, 2.0, self.periodic.is(Y));
        for (index, &[x, y]) in centres.iter().enumerate() {
            let c = point(self.internal(x), self.internal(y), r);
            if !c.is_finite() {
                return Err(Error::InvalidSphere { index, reason: format!("floor centre ({x}, {y}) is not finite") });
            }
            if self.periodic.is(Y) && !(0.0..unit_side[Y]).contains(&c.y) {
                return Err(Error::InvalidSphere {
                    index,
                    reason: format!(
                        "floor centre y = {y} is outside [0, height) = [0, {}) (y is periodic)",
                        unit_side[Y] * self.unit
                    ),
                });
            }
            for axis in (0..2).filter(|&a| !self.periodic.is(a)) {
                if c[axis] < r - PLACEMENT_TOLERANCE || c[axis] > unit_side[axis] - r + PLACEMENT_TOLERANCE {
                    let name = if axis == 0 { "x" } else { "y" };
                    return Err(Error::InvalidSphere {
                        index,
                        reason: format!(
                            "floor centre {name} = {} is outside [d/2, side - d/2] = [{}, {}]",
                            [x, y][axis],
                            r * self.unit,
                            (unit_side[axis] - r) * self.unit
                        ),
                    });
                }
            }
            let overlap = check.visit(c, 2.0 * r, |e, q| {
                let limit = 2.0 * r - PLACEMENT_TOLERANCE;
                if (e.center - q).length_squared() < limit * limit {
                    ControlFlow::Break(e.id)
                } else {
                    ControlFlow::Continue(())
                }
            });
            if let ControlFlow::Break(other) = overlap {
                return Err(Error::InvalidSphere {
                    index,
                    reason: format!("floor centre ({x}, {y}) overlaps floor centre {other}"),
                });
            }
            check.insert(Entry { center: c, radius: r, id: index as u32 });
            scaled.push([c.x, c.y]);
        }
        self.lay_seed_layer(scaled.into_iter(), r);
        Ok(())
    }

    /// Inward filling of the floor, nearest to a side wall first.
    fn fill_floor(&mut self) {
        self.fill(Self::floor_corners, Self::floor_candidates_around);
    }

    /// The four corners of the floor, for every class: with the positions
    /// next to floor spheres and side walls they are every vertex of the
    /// free floor, so an empty queue really means the class fits nowhere on
    /// the floor (a small grain can sit in a corner under a large corner
    /// sphere, or in an empty corner of a user-supplied layer). Along a
    /// periodic y, the point at y = r of each fracture face instead (see
    /// the module docs).
    fn floor_corners(&self, queues: &mut [Queue]) {
        for (class, queue) in queues.iter_mut().enumerate() {
            let r = self.classes[class].radius;
            for x_wall in [Wall::XMin, Wall::XMax] {
                if self.periodic.is(Y) {
                    let center = point(x_wall.center_coordinate_in(self.size, r), r, r);
                    let supports = Supports::new(&[Support::Wall(Wall::Floor), Support::Wall(x_wall)]);
                    queue.push(Candidate { center, priority: r, stamp: 0, supports, rule: Rule::FloorFill });
                    continue;
                }
                for y_wall in [Wall::YMin, Wall::YMax] {
                    let mut center = point(0.0, 0.0, r);
                    center.x = x_wall.center_coordinate_in(self.size, r);
                    center.y = y_wall.center_coordinate_in(self.size, r);
                    let walls = [Support::Wall(Wall::Floor), Support::Wall(x_wall), Support::Wall(y_wall)];
                    let supports = Supports::new(&walls);
                    queue.push(Candidate { center, priority: r, stamp: 0, supports, rule: Rule::Corner });
                }
            }
        }
    }

    /// Queues, for every active class, the floor positions next to floor sphere `s`.
    fn floor_candidates_around(&mut self, s: usize, queues: &mut [Queue]) {
        self.gather_for(s);
        self.mark_active_classes(s);
        for (class, queue) in queues.iter_mut().enumerate() {
            if self.classes[class].active {
                self.floor_candidates(s, class, queue);
            }
        }
    }

    /// Floor positions for a sphere of `class` touching floor sphere `s` and
    /// an older floor sphere or a side wall (neighbours from [`Engine::gather_for`]).
    fn floor_candidates(&self, s: usize, class: usize, queue: &mut Queue) {
        let r = self.classes[class].radius;
        let (ps, rs) = (self.centers[s], self.radii[s]);
        let rho_s = rs + r;
        let bit = 1u16 << class;
        let stamp = self.len() as u32;
        let walls = self.side_walls(r);
        let mut push = |engine: &Self, c: Point, support: Support| {
            if engine.inside_sideways(c, r) && engine.clear_for(class, c - ps) {
                let face_distance = c.x.min(engine.size[0] - c.x);
                let wall_distance = if engine.periodic.is(Y) {
                    face_distance
                } else {
                    face_distance.min(c.y).min(engine.size[1] - c.y)
                };
                let supports = Supports::new(&[Support::Wall(Wall::Floor), Support::Sphere(s), support]);
                let center = engine.wrap(c);
                queue.push(Candidate { center, priority: wall_distance, stamp, supports, rule: Rule::FloorFill });
            }
        };
        for e in &self.gathered {
            // Floor spheres touch the floor: their centre height is their radius.
            if e.mask & bit == 0 || e.id as usize >= s || ps.z + e.rel.z - e.radius > PLACEMENT_TOLERANCE {
                continue;
            }
            if let Some(roots) = two_spheres_plane(ps, rho_s, ps + e.rel, e.radius + r, Z, r) {
                for c in roots {
                    push(self, c, Support::Sphere(e.id as usize));
                }
            }
        }
        for plane in walls {
            if let Some(roots) = sphere_two_planes(ps, rho_s, Z, r, plane.axis, plane.value) {
                for c in roots {
                    push(self, c, Support::Wall(plane.wall));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_counts_allow_rounding_of_exact_multiples() {
        assert_eq!(fit_count(10.7, 1.0), 10);
        assert_eq!(fit_count(3.0 * 0.6, 0.6), 3);
        assert_eq!(fit_count(1.9, 1.0), 1);
        assert_eq!(fit_count(2.0 - 1e-12, 1.0), 2);
    }

    #[test]
    fn edge_spacing_of_equal_and_unequal_spheres() {
        assert_eq!(edge_spacing(0.5, 0.5), 1.0);
        // (a + b)^2 = s^2 + 2 (a - b)^2 for a = 0.5, b = 0.25.
        let s = edge_spacing(0.5, 0.25);
        assert!((s * s + 2.0 * 0.0625 - 0.5625).abs() < 1e-15);
        assert_eq!(edge_spacing(0.5, 0.05), 0.0);
    }
}
