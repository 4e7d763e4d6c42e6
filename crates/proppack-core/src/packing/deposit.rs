//! The upper layers (paper sections 3.2 (2), 3.5, 3.6): every next sphere
//! goes to the lowest valid candidate.
//!
//! Candidates touch their generators exactly (algorithm.md's table):
//!
//! | rule | touches | solver |
//! | --- | --- | --- |
//! | [`Rule::ThreeSpheres`] | three spheres (eq. 20), upper root | [`three_spheres_upper`] |
//! | [`Rule::TwoSpheresWall`] | two spheres + a side wall (eqs. 17, 21-23) | [`two_spheres_plane`] |
//! | [`Rule::SphereTwoWalls`] | one sphere + two side walls (eqs. 18, 19, 24, 25) | [`sphere_two_planes`] |
//! | [`Rule::SphereWall`] | one sphere + a side wall, above it (eq. 16) | [`sphere_two_planes`] |
//!
//! The paper's "eight cases of crossing the boundary" (section 3.6) are
//! exactly the wall systems: a position that would poke through a wall is
//! instead solved tangent to it, never clamped. A candidate is valid when it
//! lies in the box, overlaps no sphere, and its generators hold its weight
//! ([`crate::geometry::support`]).
//!
//! Cost: a new sphere `s` yields candidates only with pairs of its
//! neighbours (spheres a new sphere could touch together with `s`: about 18
//! in a dense pack). Those neighbours are also the only spheres that can
//! overlap such a candidate, so validation at creation reads the same short
//! list, and only spheres placed later are checked when the candidate is
//! popped. Everything is computed in the frame of `s`.

use super::Engine;
use super::candidates::{Candidate, Queue};
use crate::geometry::PLACEMENT_TOLERANCE;
use crate::geometry::support::{held_by_three, held_by_three_unnormalised, held_by_two};
use crate::geometry::tangency::{sphere_two_planes, three_spheres_upper, two_spheres_plane};
use crate::math::{Point, Vector, X, Y};
use crate::pack::{Rule, StopReason, Support, Supports};

/// Containers smaller than this (cosine of the cap's angular radius: 0.75 is
/// about 41 degrees, a neighbour within 1.5 d for equal spheres) are not
/// tried: small caps rarely hide others, and a margin in angle is worth less
/// overlap on a small cap. Measured fastest among 0.6, 0.75 and 0.9.
const MIN_CONTAINER_COS: f64 = MIN_COS;
const MIN_COS: f64 = 0.6;

/// Margin (on cosines) by which a cap must lie inside another to be dropped.
/// It guarantees every point of the dropped cap's rim lies at least 1e-8 rad
/// inside the container, so that a candidate there overlaps the container by
/// at least about 4e-9 d: well beyond the placement tolerance.
const CONTAINMENT_MARGIN: f64 = 1e-8;

impl Engine<'_> {
    /// Drops the neighbours that cannot take part in any valid candidate of
    /// the current sphere `s`.
    ///
    /// Every candidate made for `s` lies on the sphere `S` of radius `rho_s`
    /// around it. A neighbour `k` forbids the cap of `S` within `rho_k` of
    /// its centre: axis `u_k` (its direction) and angular radius `theta_k`,
    /// `cos theta_k = power_k / (|rel_k| rho_s)`. A candidate touching
    /// neighbour `a` lies on the rim of `a`'s cap; if that whole cap lies
    /// inside the cap of another neighbour `k` (angle between the axes
    /// `phi <= theta_k - theta_a`, i.e. `u_a . u_k >= cos(theta_k - theta_a)`),
    /// every such candidate overlaps `k`, so `a` generates nothing valid and,
    /// since its cap adds nothing to `k`'s, it is not needed for the overlap
    /// test either. This is exact (it never changes the pack), and in a dense
    /// pack it removes the ~40 % of neighbours buried behind closer ones.
    fn drop_hidden_neighbours(&mut self, rho_s: f64, r: f64) {
        let caps = &mut self.caps;
        caps.clear();
        caps.extend(self.neighbours.iter().map(|n| {
            let len = n.rr.sqrt();
            let rho = n.radius + r;
            let cos = (0.5 * (n.rr + rho_s * rho_s - rho * rho) / (len * rho_s)).clamp(-1.0, 1.0);
            (n.rel / len, cos, (1.0 - cos * cos).sqrt())
        }));
        let containers = &mut self.containers;
        containers.clear();
        containers.extend(caps.iter().copied().filter(|&(_, cos, _)| cos <= MIN_CONTAINER_COS));
        let mut caps = caps.iter();
        self.neighbours.retain(|_| {
            let Some(&(ua, ca, sa)) = caps.next() else { return true };
            !containers.iter().any(|&(uk, ck, sk)| ck < ca && ua.dot(uk) >= ck * ca + sk * sa + CONTAINMENT_MARGIN)
        });
    }

    /// Places spheres at the lowest valid candidate until none fits.
    pub(super) fn deposit(&mut self) {
        self.activate_all();
        let mut queues: Vec<Queue> = self.classes.iter().map(|_| Queue::default()).collect();
        for s in 0..self.len() {
            self.candidates_around(s, &mut queues);
        }
        while self.stop.is_none() {
            let Some(class) = self.draw_class() else {
                self.stop = Some(StopReason::Full);
                break;
            };
            let r = self.classes[class].radius;
            let Some(c) = self.best_valid(&mut queues[class], r) else {
                self.classes[class].active = false;
                continue;
            };
            self.place(c.center, r, c.rule, c.supports);
            if self.stop.is_none() {
                self.candidates_around(self.len() - 1, &mut queues);
            }
        }
    }

    /// Queues, for every active class, the candidates that sphere `s` makes.
    fn candidates_around(&mut self, s: usize, queues: &mut [Queue]) {
        self.gather_for(s);
        for (class, queue) in queues.iter_mut().enumerate() {
            if self.classes[class].active {
                self.upper_candidates(s, class, queue);
            }
        }
    }

    /// Queues every valid resting position of a sphere of `class` that
    /// touches sphere `s` and only older spheres and walls (neighbours from
    /// [`Engine::gather_for`]).
    fn upper_candidates(&mut self, s: usize, class: usize, queue: &mut Queue) {
        let r = self.classes[class].radius;
        let (ps, rs) = (self.centers[s], self.radii[s]);
        let rho_s = rs + r;
        let top = self.top_for(r);
        self.select_neighbours(rs, r);
        self.drop_hidden_neighbours(rho_s, r);
        let stamp = self.len() as u32;
        let own = Support::Sphere(s);
        // `c` is relative to `ps` throughout.
        let mut push = |engine: &Self, c: Vector, rule: Rule, supports: &[Support]| {
            let center = ps + c;
            if center.z <= top + PLACEMENT_TOLERANCE
                && engine.inside_sideways(center, r)
                && engine.clear_of_neighbours(c, r)
            {
                let supports = Supports::new(supports);
                queue.push(Candidate { center, priority: center.z, stamp, supports, rule });
            }
        };
        let neighbours = &self.neighbours;
        let power = |rr: f64, rho: f64| 0.5 * (rr + rho_s * rho_s - rho * rho);
        // Three spheres: s and two older neighbours close enough to be touched together.
        for (i, a) in neighbours.iter().enumerate() {
            if a.id as usize >= s {
                continue;
            }
            let rho_a = a.radius + r;
            let pa = power(a.rr, rho_a);
            for b in &neighbours[i + 1..] {
                if b.id as usize >= s {
                    continue;
                }
                let rho_b = b.radius + r;
                let reach = rho_a + rho_b;
                if (b.rel - a.rel).length_squared() > reach * reach {
                    continue;
                }
                let Some(c) = three_spheres_upper(rho_s, a.rel, a.rr, pa, b.rel, b.rr, power(b.rr, rho_b)) else {
                    continue;
                };
                if held_by_three_unnormalised([c, c - a.rel, c - b.rel], [rho_s, rho_a, rho_b]) {
                    let supports = [own, Support::Sphere(a.id as usize), Support::Sphere(b.id as usize)];
                    push(self, c, Rule::ThreeSpheres, &supports);
                }
            }
        }
        // Side walls: only those that s can reach. The wall solvers take
        // absolute coordinates (the wall positions are absolute).
        let walls = self.side_walls(r);
        for plane in &walls {
            if (ps[plane.axis] - plane.value).abs() > rho_s {
                continue;
            }
            let wall = Support::Wall(plane.wall);
            let n_s = |c: Point| (c - ps) / rho_s;
            // Two spheres and the wall.
            for a in &self.neighbours {
                if a.id as usize >= s {
                    continue;
                }
                let rho_a = a.radius + r;
                let pa = ps + a.rel;
                let Some([_, c]) = two_spheres_plane(ps, rho_s, pa, rho_a, plane.axis, plane.value) else {
                    continue;
                };
                if held_by_three(n_s(c), (c - pa) / rho_a, plane.normal) {
                    push(self, c - ps, Rule::TwoSpheresWall, &[own, Support::Sphere(a.id as usize), wall]);
                }
            }
            // Leaning on the wall, directly above s across the wall (eq. 16).
            let across = if plane.axis == X { Y } else { X };
            if let Some([_, c]) = sphere_two_planes(ps, rho_s, plane.axis, plane.value, across, ps[across]) {
                if held_by_two(n_s(c), plane.normal) {
                    push(self, c - ps, Rule::SphereWall, &[own, wall]);
                }
            }
            // In a vertical edge of the box: this x-wall and a y-wall.
            if plane.axis == X {
                for other in walls.iter().filter(|p| p.axis == Y) {
                    if let Some([_, c]) = sphere_two_planes(ps, rho_s, plane.axis, plane.value, Y, other.value) {
                        if held_by_three(n_s(c), plane.normal, other.normal) {
                            push(self, c - ps, Rule::SphereTwoWalls, &[own, wall, Support::Wall(other.wall)]);
                        }
                    }
                }
            }
        }
    }
}
