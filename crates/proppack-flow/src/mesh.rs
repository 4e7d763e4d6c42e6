//! From spheres and planes to lattice nodes: which nodes are fluid (closed
//! pockets left out), where each population comes from, and the wall rule
//! and weight of every link that crosses a solid surface.
//!
//! This is the set-up; it runs once. The kernel ([`crate::kernel`]) only
//! reads the tables built here.

use std::collections::TryReserveError;

use proppack_core::{Real, point};

use crate::d3q19::{C, Q, opposite};
use crate::domain::Domain;
use crate::layout::{BLOCK, slot};
use crate::options::WallTreatment;
use crate::plan::{self, Refusal, filled, push, with_capacity};
use crate::walls::distance::{GRID_REACH, SphereGrid, wall_distance};
use crate::walls::{LinkSet, WallLinks, halfway};

/// The meshed domain: fluid nodes and their connectivity.
#[derive(Debug, Clone)]
pub(crate) struct Mesh {
    /// Number of fluid nodes simulated (those of the pore space that carries flow).
    pub fluid: usize,
    /// Fluid nodes left out: their pore space does not wrap around the flow
    /// axis, so its fluid is at rest in the steady state.
    pub closed: usize,
    /// Dense index `i + n0 (j + n1 k)` of each fluid node.
    pub cell: Vec<u32>,
    /// For each fluid node, the 18 slots of its in-place (AA) streaming
    /// (`pull[18 node + q - 1]`): where `f_q` arrives, which is also where
    /// its own post-collision `f_opposite(q)` leaves to. From the fluid
    /// neighbour `x - c_q`: that node's slot `opposite(q)`; from a wall: the
    /// node's own slot `q` (bounce-back, [`halfway::pull_slot`]). See
    /// [`crate::kernel`].
    pub pull: Vec<u32>,
    /// Links into walls, bounce-back ones included.
    pub wall_links: usize,
    /// The links that are not plain bounce-back, by rule.
    pub walls: WallLinks,
}

impl Mesh {
    /// Length of a population array for this mesh.
    pub(crate) fn population_len(&self) -> usize {
        self.fluid.div_ceil(BLOCK) * Q * BLOCK
    }

    /// Bytes held by the tables.
    pub(crate) fn bytes(&self) -> usize {
        self.pull.len() * 4 + self.cell.len() * 4 + self.walls.bytes()
    }
}

/// Marks the nodes whose centre lies strictly inside a sphere.
pub(crate) fn solid_nodes(domain: &Domain) -> Result<Vec<bool>, TryReserveError> {
    let [n0, n1, n2] = domain.n;
    let dx = domain.dx;
    let mut solid = filled(n0 * n1 * n2, false)?;
    for s in &domain.spheres {
        let (c, r) = (s.c, s.r);
        let range = |axis: usize| {
            let n = domain.n[axis] as isize;
            let (from, to) = s.span(axis);
            let lo = (from / dx - 0.5).ceil().max(0.0) as isize;
            let hi = (to / dx - 0.5).floor().max(-1.0) as isize;
            lo.min(n)..(hi + 1).clamp(0, n)
        };
        let r2 = r * r;
        for k in range(2) {
            let z = (k as Real + 0.5) * dx - c.z;
            for j in range(1) {
                let y = (j as Real + 0.5) * dx - c.y;
                let base = n0 * (j as usize + n1 * k as usize);
                for i in range(0) {
                    let x = (i as Real + 0.5) * dx - c.x;
                    if x * x + y * y + z * z < r2 {
                        solid[base + i as usize] = true;
                    }
                }
            }
        }
    }
    Ok(solid)
}

/// Marks as solid the fluid nodes of every connected pore space that does
/// not wrap around the periodic flow `axis` (closed pockets, and pore
/// spaces that wrap only across the flow); returns how many.
///
/// In the steady state such fluid is at rest: the body force is the
/// gradient of a potential that is single-valued on a pore space that does
/// not wrap around the flow, and a pressure balances it. So leaving those
/// nodes out changes no flux, and it keeps their mass apart from the mass
/// refill of the flowing space ([`crate::kernel`]). A flood fill over the
/// D3Q19 links that counts how often a path wraps around: a pore space that
/// meets itself with another count carries flow.
fn close_stagnant(domain: &Domain, solid: &mut [bool], axis: usize) -> Result<usize, TryReserveError> {
    const UNSEEN: i32 = i32::MIN;
    let mut wraps = filled(solid.len(), UNSEEN)?;
    let mut members = Vec::new();
    let mut stack = Vec::new();
    let mut closed = 0;
    for seed in 0..solid.len() {
        if solid[seed] || wraps[seed] != UNSEEN {
            continue;
        }
        wraps[seed] = 0;
        push(&mut stack, seed)?;
        members.clear();
        let mut flows = false;
        while let Some(node) = stack.pop() {
            push(&mut members, node as u32)?;
            let at = domain.node_at(node);
            for c in &C[1..] {
                let Some((next, wrapped)) = domain.neighbour(at, *c, axis) else { continue };
                if solid[next] {
                    continue;
                }
                let count = wraps[node] + wrapped;
                if wraps[next] == UNSEEN {
                    wraps[next] = count;
                    push(&mut stack, next)?;
                } else if wraps[next] != count {
                    flows = true;
                }
            }
        }
        if !flows {
            closed += members.len();
            for &node in &members {
                solid[node as usize] = true;
            }
        }
    }
    Ok(closed)
}

/// Meshes the domain for flow along `axis`: fluid nodes, pull table and
/// wall links. Pore spaces that carry no flow along the axis are left out
/// ([`Mesh::closed`]).
///
/// Node ids follow the dense order (x fastest), so that the pull sources of
/// one direction move through memory together.
///
/// Every table is allocated fallibly, and the box and its fluid nodes are
/// checked against the indices' limits ([`plan::check_indices`]) before the
/// tables they index are built.
///
/// # Errors
/// [`Refusal::Memory`] when a table cannot be allocated,
/// [`Refusal::Limit`] with [`proppack_core::Error::LatticeIndexLimit`] above the
/// limits.
pub(crate) fn mesh(domain: &Domain, walls: WallTreatment, axis: usize) -> Result<Mesh, Refusal> {
    let nodes = domain.n.iter().try_fold(1usize, |acc, &n| acc.checked_mul(n)).unwrap_or(usize::MAX);
    plan::check_indices(nodes, 0)?;
    let mut solid = solid_nodes(domain)?;
    let closed = close_stagnant(domain, &mut solid, axis)?;
    let fluid = solid.iter().filter(|s| !**s).count();
    plan::check_indices(nodes, fluid)?;
    let mut id = filled(solid.len(), u32::MAX)?;
    let mut cell = with_capacity(fluid)?;
    for (dense, &s) in solid.iter().enumerate() {
        if !s {
            id[dense] = cell.len() as u32;
            cell.push(dense as u32);
        }
    }
    let grid = SphereGrid::new(domain, GRID_REACH * domain.dx)?;
    let dx = domain.dx;
    let neighbour = |at: [usize; 3], d: [i32; 3]| domain.neighbour(at, d, axis).map(|(dense, _)| dense);
    let fluid_id = |dense: Option<usize>| dense.map(|d| id[d]).filter(|&i| i != u32::MAX);
    let mut pull = filled(18 * fluid, 0u32)?;
    let mut links = LinkSet::default();
    let mut wall_links = 0;
    for (node, &dense) in cell.iter().enumerate() {
        let at = domain.node_at(dense as usize);
        for j in 1..Q {
            let from = C[j].map(|c| -c);
            if let Some(source) = fluid_id(neighbour(at, from)) {
                pull[18 * node + j - 1] = slot(source as usize, opposite(j)) as u32;
                continue;
            }
            // The link from this node along c_i (i opposite to j) ends in a wall.
            wall_links += 1;
            pull[18 * node + j - 1] = halfway::pull_slot(node, j);
            if walls == WallTreatment::Interpolated {
                let i = opposite(j);
                let p = point((at[0] as Real + 0.5) * dx, (at[1] as Real + 0.5) * dx, (at[2] as Real + 0.5) * dx);
                let v = point(Real::from(C[i][0]), Real::from(C[i][1]), Real::from(C[i][2])) * dx;
                let (q, plane) = wall_distance(domain, &grid, p, v);
                let behind = fluid_id(neighbour(at, C[j]));
                links.cut(node as u32, j as u8, q, plane, behind)?;
            }
        }
    }
    let tables = links.finish(fluid)?;
    Ok(Mesh { fluid, closed, cell, pull, wall_links, walls: tables })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::Sphere;

    /// Spheres of radius 0.75 at the centres of unit cells, periodic along y
    /// and z: the pore space left between a sphere and its images is a set
    /// of closed pockets around the cells' corners (0.866 from a centre,
    /// while the edges' midpoints are 0.707 from one).
    fn spheres_over_cells(length_x: Real) -> Domain {
        let n = 12;
        let mut spheres = Vec::new();
        for dy in [-1.0, 0.0, 1.0] {
            for dz in [-1.0, 0.0, 1.0] {
                spheres.push(Sphere::new(point(0.5, 0.5 + dy, 0.5 + dz), 0.75));
            }
        }
        Domain {
            n: [(length_x * n as Real).round() as usize, n, n],
            dx: 1.0 / n as Real,
            periodic: [false, true, true],
            extent: [length_x, 1.0, 1.0],
            faces: [0.0; 3],
            spheres,
        }
    }

    #[test]
    fn closed_pockets_are_left_out_and_the_flowing_space_kept() {
        // Walls at x = 0 and 2: the corner pockets on the face x = 0 (which
        // reach x = 0.25) are closed, and the open slit 1.25 < x < 2, with
        // the pockets that open into it, carries the flow along z.
        let domain = spheres_over_cells(2.0);
        let solid = solid_nodes(&domain).unwrap();
        let fluid = solid.iter().filter(|s| !**s).count();
        let near_face = solid
            .iter()
            .enumerate()
            .filter(|&(dense, s)| !*s && (domain.node_at(dense)[0] as Real + 0.5) * domain.dx < 0.25)
            .count();
        assert!(near_face > 0, "the geometry has pockets on the face x = 0");
        let m = mesh(&domain, WallTreatment::Interpolated, 2).unwrap();
        assert_eq!(m.closed, near_face);
        assert_eq!(m.fluid + m.closed, fluid);
        assert!(m.cell.iter().all(|&dense| (domain.node_at(dense as usize)[0] as Real + 0.5) * domain.dx > 0.25));
        // Along y the same slit flows, and along x (walled) nothing does.
        assert_eq!(mesh(&domain, WallTreatment::Halfway, 1).unwrap().closed, near_face);
        let across = mesh(&domain, WallTreatment::Halfway, 0).unwrap();
        assert_eq!((across.fluid, across.closed), (0, fluid));
    }

    #[test]
    fn a_periodic_side_one_node_long_carries_flow() {
        // Each node is its own neighbour along y and z, one period away.
        let domain = Domain {
            n: [4, 1, 1],
            dx: 0.25,
            periodic: [false, true, true],
            extent: [1.0, 0.25, 0.25],
            faces: [0.0; 3],
            spheres: vec![],
        };
        for axis in [1, 2] {
            let m = mesh(&domain, WallTreatment::Halfway, axis).unwrap();
            assert_eq!((m.fluid, m.closed), (4, 0));
        }
    }

    #[test]
    fn a_pore_space_of_closed_pockets_only_meshes_to_no_fluid() {
        // One cell long, walls on both x faces: pockets at every corner.
        let domain = spheres_over_cells(1.0);
        let fluid = solid_nodes(&domain).unwrap().iter().filter(|s| !**s).count();
        assert!(fluid > 0);
        let m = mesh(&domain, WallTreatment::Interpolated, 2).unwrap();
        assert_eq!((m.fluid, m.closed, m.walls.links.len(), m.pull.len()), (0, fluid, 0, 0));
    }
}
