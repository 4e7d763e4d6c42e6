//! The bottom layer (paper sections 3.1, 3.2 (1) and 3.4).
//!
//! 1. Four corner spheres.
//! 2. Each edge gets `n = floor(side / d)` spheres, the corners being the
//!    first and last; the slack `side - n d` is shared out among the `n - 1`
//!    gaps with Monte Carlo weights, cumulatively (gap_k = slack xi_k / sum xi,
//!    each centre one diameter plus its gap after the previous one), so the
//!    last sphere touches the far corner. Each edge draws its own weights, in
//!    the paper's order: y = 0, x = 0, y = height, x = width.
//! 3. Inward filling: candidates on the floor touching two floor spheres
//!    (eq. 13), or one floor sphere and a side wall, are tried nearest to a
//!    side wall first (eqs. 15, 27), until no sphere fits on the floor.
//!
//! A side of one diameter up to just under two holds a single sphere across
//! it: the two corners of that side merge into one sphere at the low end.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use super::candidates::{Candidate, Queue};
use super::{Engine, grid::Grid};
use crate::error::Error;
use crate::geometry::PLACEMENT_TOLERANCE;
use crate::geometry::tangency::{sphere_two_planes, two_spheres_plane};
use crate::math::{Point, Real, Z, point};
use crate::pack::{Rule, Support, Supports, Wall};
use crate::scene::BottomLayer;

/// Slack below this (in diameters) is treated as none: the edge spheres then
/// touch, whatever the seed.
const NO_SLACK: Real = 1e-10;

/// Number of spheres of diameter `d` that fit along `side`, allowing for a
/// rounding error in box sizes given as exact multiples of d.
fn fit_count(side: Real, d: Real) -> usize {
    ((side / d + NO_SLACK).floor() as usize).max(1)
}

/// Centres along one edge of length `side`, from `r` to `side - r`, with
/// random slack; and whether the positions depend on the random draws.
fn edge_positions(side: Real, r: Real, rng: &mut ChaCha8Rng) -> (Vec<Real>, bool) {
    let d = 2.0 * r;
    let n = fit_count(side, d);
    if n == 1 {
        return (vec![r], false);
    }
    // Draws in (0, 1], so that the sum of the weights is never 0.
    let weights: Vec<Real> = (0..n - 1).map(|_| 1.0 - rng.random::<Real>()).collect();
    let slack = side - n as Real * d;
    let random = slack > NO_SLACK && n >= 3;
    let total: Real = weights.iter().sum();
    let mut positions = Vec::with_capacity(n);
    let mut x = r;
    positions.push(x);
    for w in &weights[..n - 2] {
        let gap = if slack > NO_SLACK { slack * w / total } else { slack / (n - 1) as Real };
        x += d + gap;
        positions.push(x);
    }
    // The last sphere touches the far corner exactly.
    positions.push(side - r);
    (positions, random)
}

impl Engine<'_> {
    /// Lays the bottom layer; returns whether it depends on the seed.
    pub(super) fn lay_bottom(&mut self, bottom: &BottomLayer, rng: &mut ChaCha8Rng) -> Result<bool, Error> {
        let r = self.radius;
        let seed_dependent = match bottom {
            BottomLayer::MonteCarlo => self.lay_corners_and_edges(rng),
            BottomLayer::Square => {
                let (nx, ny) = (fit_count(self.size[0], 2.0 * r), fit_count(self.size[1], 2.0 * r));
                let layer =
                    (0..ny).flat_map(|j| (0..nx).map(move |i| [r + 2.0 * r * i as Real, r + 2.0 * r * j as Real]));
                self.lay_seed_layer(layer);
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
                self.lay_seed_layer(layer);
                false
            }
            BottomLayer::Custom(centres) => {
                self.lay_custom_layer(centres)?;
                false
            }
        };
        self.fill_floor();
        Ok(seed_dependent)
    }

    /// Corners, then the four edges with Monte Carlo slack.
    fn lay_corners_and_edges(&mut self, rng: &mut ChaCha8Rng) -> bool {
        let r = self.radius;
        let (w, h) = (self.size[0], self.size[1]);
        let (along_y0, random1) = edge_positions(w, r, rng);
        let (along_x0, random2) = edge_positions(h, r, rng);
        let two_rows = along_x0.len() >= 2;
        let two_columns = along_y0.len() >= 2;
        let (along_y1, random3) = if two_rows { edge_positions(w, r, rng) } else { (Vec::new(), false) };
        let (along_x1, random4) = if two_columns { edge_positions(h, r, rng) } else { (Vec::new(), false) };
        let floor = Supports::new(&[Support::Wall(Wall::Floor)]);
        let (x_far, y_far) = (w - r, h - r);
        let mut corners = vec![point(r, r, r)];
        if two_columns {
            corners.push(point(x_far, r, r));
        }
        if two_rows {
            corners.push(point(r, y_far, r));
        }
        if two_columns && two_rows {
            corners.push(point(x_far, y_far, r));
        }
        for c in corners {
            if self.stop.is_some() {
                break;
            }
            self.place(c, r, Rule::Corner, floor);
        }
        let inner = |v: &[Real]| v.len().saturating_sub(2);
        let edges = [
            along_y0.iter().skip(1).take(inner(&along_y0)).map(|&x| point(x, r, r)).collect::<Vec<_>>(),
            along_x0.iter().skip(1).take(inner(&along_x0)).map(|&y| point(r, y, r)).collect(),
            along_y1.iter().skip(1).take(inner(&along_y1)).map(|&x| point(x, y_far, r)).collect(),
            along_x1.iter().skip(1).take(inner(&along_x1)).map(|&y| point(x_far, y, r)).collect(),
        ];
        for c in edges.into_iter().flatten() {
            if self.stop.is_some() {
                break;
            }
            self.place(c, r, Rule::Edge, floor);
        }
        random1 || random2 || random3 || random4
    }

    fn lay_seed_layer(&mut self, layer: impl Iterator<Item = [Real; 2]>) {
        let r = self.radius;
        let floor = Supports::new(&[Support::Wall(Wall::Floor)]);
        for [x, y] in layer {
            if self.stop.is_some() {
                break;
            }
            self.place(point(x, y, r), r, Rule::SeedLayer, floor);
        }
    }

    /// A user-supplied floor layer (in user units; scaled here), checked for
    /// containment and overlaps first.
    fn lay_custom_layer(&mut self, centres: &[[Real; 2]]) -> Result<(), Error> {
        let r = self.radius;
        let unit_side = [self.size[0], self.size[1]];
        let mut scaled = Vec::with_capacity(centres.len());
        let mut check = Grid::new(self.size, 2.0);
        for (index, &[x, y]) in centres.iter().enumerate() {
            let c = point(x / self.unit, y / self.unit, r);
            if !c.is_finite() {
                return Err(Error::InvalidSphere { index, reason: format!("floor centre ({x}, {y}) is not finite") });
            }
            for axis in 0..2 {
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
            let overlap = check.visit(c, 2.0 * r, |e| {
                let limit = 2.0 * r - PLACEMENT_TOLERANCE;
                if (e.center - c).length_squared() < limit * limit {
                    std::ops::ControlFlow::Break(e.id)
                } else {
                    std::ops::ControlFlow::Continue(())
                }
            });
            if let std::ops::ControlFlow::Break(other) = overlap {
                return Err(Error::InvalidSphere {
                    index,
                    reason: format!("floor centre ({x}, {y}) overlaps floor centre {other}"),
                });
            }
            check.insert(super::grid::Entry { center: c, radius: r, id: index as u32 });
            scaled.push([c.x, c.y]);
        }
        self.lay_seed_layer(scaled.into_iter());
        Ok(())
    }

    /// Inward filling of the floor, nearest to a side wall first.
    fn fill_floor(&mut self) {
        let mut queue = Queue::default();
        for s in 0..self.len() {
            self.floor_candidates(s, &mut queue);
        }
        while self.stop.is_none() {
            let Some(c) = queue.pop() else { break };
            if !self.clear_since(c.center, self.radius, c.stamp) {
                continue;
            }
            self.place(c.center, self.radius, c.rule, c.supports);
            if self.stop.is_none() {
                self.floor_candidates(self.len() - 1, &mut queue);
            }
        }
    }

    /// Floor positions touching floor sphere `s` and an older floor sphere or a side wall.
    fn floor_candidates(&mut self, s: usize, queue: &mut Queue) {
        let r = self.radius;
        let (ps, rs) = (self.centers[s], self.radii[s]);
        let rho_s = rs + r;
        self.gather(s as u32, ps, rs, r);
        let stamp = self.len() as u32;
        let walls = self.side_walls(r);
        let mut push = |engine: &Self, c: Point, support: Support| {
            if engine.inside_sideways(c, r) && engine.clear_of_neighbours(c - ps, r) {
                let wall_distance = c.x.min(c.y).min(engine.size[0] - c.x).min(engine.size[1] - c.y);
                let supports = Supports::new(&[Support::Wall(Wall::Floor), Support::Sphere(s), support]);
                queue.push(Candidate { center: c, priority: wall_distance, stamp, supports, rule: Rule::FloorFill });
            }
        };
        for e in &self.neighbours {
            if e.id as usize >= s {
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
    use rand::SeedableRng;

    #[test]
    fn edges_touch_both_corners_and_share_the_slack() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let (xs, random) = edge_positions(10.7, 0.5, &mut rng);
        assert_eq!(xs.len(), 10);
        assert!(random);
        assert_eq!(xs[0], 0.5);
        assert_eq!(xs[9], 10.2);
        for pair in xs.windows(2) {
            assert!(pair[1] - pair[0] >= 1.0 - 1e-12, "gap {pair:?}");
        }
        let total_gap: Real = xs.windows(2).map(|p| p[1] - p[0] - 1.0).sum();
        assert!((total_gap - 0.7).abs() < 1e-12);
    }

    #[test]
    fn exact_multiples_have_no_randomness() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let (xs, random) = edge_positions(5.0, 0.5, &mut rng);
        assert!(!random);
        assert_eq!(xs, vec![0.5, 1.5, 2.5, 3.5, 4.5]);
        let (two, random) = edge_positions(2.5, 0.5, &mut rng);
        assert!(!random, "a single gap takes all the slack whatever the draw");
        assert_eq!(two, vec![0.5, 2.0]);
        assert_eq!(edge_positions(1.9, 0.5, &mut rng).0, vec![0.5]);
    }
}
