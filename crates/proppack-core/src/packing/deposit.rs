//! The upper layers (paper sections 3.2 (2), 3.5, 3.6): every next sphere
//! goes to the lowest valid candidate.
//!
//! Candidates touch their generators exactly (algorithm.md's table):
//!
//! | rule | touches | solver |
//! | --- | --- | --- |
//! | [`Rule::ThreeSpheres`] | three spheres (eq. 20), upper root | [`three_spheres`] |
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
//! neighbours (spheres a new sphere could touch together with `s`, at most a
//! few dozen). Those neighbours are also the only spheres that can overlap
//! such a candidate, so validation at creation reads the same short list, and
//! only spheres placed later are checked when the candidate is popped.

use super::candidates::{Candidate, Queue};
use super::Engine;
use crate::geometry::support::{held_by_three, held_by_two};
use crate::geometry::tangency::{sphere_two_planes, three_spheres, two_spheres_plane};
use crate::math::{Point, X, Y};
use crate::pack::{Rule, StopReason, Support, Supports};

impl Engine<'_> {
    /// Places spheres at the lowest valid candidate until none fits.
    pub(super) fn deposit(&mut self) {
        let mut queue = Queue::default();
        for s in 0..self.len() {
            self.upper_candidates(s, &mut queue);
        }
        while self.stop.is_none() {
            let Some(c) = queue.pop() else {
                self.stop = Some(StopReason::Full);
                break;
            };
            if !self.clear_since(c.center, self.radius, c.stamp) {
                continue;
            }
            self.place(c.center, self.radius, c.rule, c.supports);
            if self.stop.is_none() {
                self.upper_candidates(self.len() - 1, &mut queue);
            }
        }
    }

    /// Queues every valid resting position that touches sphere `s` and only
    /// older spheres and walls.
    fn upper_candidates(&mut self, s: usize, queue: &mut Queue) {
        let r = self.radius;
        let (ps, rs) = (self.centers[s], self.radii[s]);
        let rho_s = rs + r;
        self.gather(s as u32, ps, rs, r);
        let stamp = self.len() as u32;
        let own = Support::Sphere(s);
        let mut push = |engine: &Self, center: Point, rule: Rule, supports: &[Support]| {
            if center.z <= engine.top + crate::geometry::PLACEMENT_TOLERANCE
                && engine.inside_sideways(center, r)
                && engine.clear_of_neighbours(center, r)
            {
                let supports = Supports::new(supports);
                queue.push(Candidate { center, priority: center.z, stamp, supports, rule });
            }
        };
        let neighbours = &self.neighbours;
        // Three spheres: s and two older neighbours that are close enough to
        // be touched together.
        for (i, a) in neighbours.iter().enumerate() {
            if a.id as usize >= s {
                continue;
            }
            let rho_a = a.radius + r;
            for b in &neighbours[i + 1..] {
                if b.id as usize >= s {
                    continue;
                }
                let rho_b = b.radius + r;
                let reach = rho_a + rho_b;
                if (b.center - a.center).length_squared() > reach * reach {
                    continue;
                }
                let Some([_, c]) = three_spheres([ps, a.center, b.center], [rho_s, rho_a, rho_b]) else {
                    continue;
                };
                let held = held_by_three((c - ps) / rho_s, (c - a.center) / rho_a, (c - b.center) / rho_b);
                if held {
                    push(self, c, Rule::ThreeSpheres, &[own, Support::Sphere(a.id as usize), Support::Sphere(b.id as usize)]);
                }
            }
        }
        // Side walls: only those that s can reach.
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
                let Some([_, c]) = two_spheres_plane(ps, rho_s, a.center, rho_a, plane.axis, plane.value) else {
                    continue;
                };
                if held_by_three(n_s(c), (c - a.center) / rho_a, plane.normal) {
                    push(self, c, Rule::TwoSpheresWall, &[own, Support::Sphere(a.id as usize), wall]);
                }
            }
            // Leaning on the wall, directly above s across the wall (eq. 16).
            let across = if plane.axis == X { Y } else { X };
            if let Some([_, c]) = sphere_two_planes(ps, rho_s, plane.axis, plane.value, across, ps[across]) {
                if held_by_two(n_s(c), plane.normal) {
                    push(self, c, Rule::SphereWall, &[own, wall]);
                }
            }
            // In a vertical edge of the box: this x-wall and a y-wall.
            if plane.axis == X {
                for other in walls.iter().filter(|p| p.axis == Y) {
                    if let Some([_, c]) = sphere_two_planes(ps, rho_s, plane.axis, plane.value, Y, other.value) {
                        if held_by_three(n_s(c), plane.normal, other.normal) {
                            push(self, c, Rule::SphereTwoWalls, &[own, wall, Support::Wall(other.wall)]);
                        }
                    }
                }
            }
        }
    }
}
