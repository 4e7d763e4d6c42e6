//! The hot loop: one fused stream + collide step over the fluid nodes, in
//! place (the AA pattern), and the reductions of the mean flow. The
//! collision itself is [`crate::collision`]; the wall rules' corrections
//! are [`crate::walls`], called around it for each tile of nodes.
//!
//! Streaming is in place, in one population array (the AA pattern of
//! Bailey, Myre, Walsh, Lilja & Saar 2009, "Accelerating lattice Boltzmann
//! fluid flow simulations using graphics processors", ICPP): an *even* step
//! reads a node's own slots `q`, collides and writes `f_q` back into its own
//! slot `opposite(q)`; an *odd* step reads `f_q` from the slot the even step
//! of the neighbour `x - c_q` wrote it to (`pull[q]`), collides and writes
//! `f_q` to `pull[opposite(q)]`, where the next even step of `x + c_q`
//! reads it. Each node reads and writes the same slots in a step, so no two
//! nodes touch one slot and no copy is needed. Across a wall the slot is the
//! node's own, which is bounce-back ([`crate::walls::halfway`]); interpolated
//! walls then correct that value ([`crate::walls::StepWalls::before`]), with
//! the values they need that the node does not read in the step saved per
//! link after its collision ([`crate::walls::StepWalls::after`]).
//!
//! Every node's update depends only on the previous step, and reductions
//! add per-block sums in block order, so results are bitwise identical for
//! any number of threads. The slots are atomics only so that threads may
//! share the array without `unsafe`; relaxed loads and stores are plain
//! moves, and the steps are ordered by rayon's joins.

use std::collections::TryReserveError;
use std::sync::atomic::{AtomicU32, AtomicU64};

use proppack_core::Real;
use rayon::prelude::*;

use crate::collision::{Collision, Rates, collide, post_velocity};
use crate::d3q19::{Q, opposite};
use crate::layout::{BLOCK, Slot, TILE, Tile, load, store, zeros};
use crate::mesh::Mesh;
use crate::options::Storage;
use crate::plan::with_capacity;
use crate::walls::{StepWalls, WallState};

/// The state of a run: one population array and what the wall links keep
/// between steps.
pub(crate) struct Populations {
    /// `[block][q][lane]`, the bits of `h`.
    pop: Store,
    /// The wall links' saved values.
    walls: WallState,
    /// Steps done; even: the next step is an even one.
    steps: usize,
    /// Mass the interpolated walls added in the last step (see [`Populations::step`]).
    leak: Real,
}

impl Populations {
    /// The fluid at rest, or the error of an allocation that failed.
    pub(crate) fn new(mesh: &Mesh, storage: Storage) -> Result<Populations, TryReserveError> {
        let len = mesh.population_len();
        let pop = match storage {
            Storage::F32 => Store::F32(zeros(len)?),
            Storage::F64 => Store::F64(zeros(len)?),
        };
        Ok(Populations { pop, walls: WallState::new(&mesh.walls)?, steps: 0, leak: 0.0 })
    }

    /// Bytes held.
    pub(crate) fn bytes(&self) -> usize {
        let populations = match &self.pop {
            Store::F32(pop) => pop.len() * std::mem::size_of::<AtomicU32>(),
            Store::F64(pop) => pop.len() * std::mem::size_of::<AtomicU64>(),
        };
        populations + self.walls.slots() * std::mem::size_of::<AtomicU64>()
    }

    /// One time step (stream, rebuild the wall populations, collide).
    ///
    /// Interpolated walls do not conserve mass: the populations they
    /// rebuild differ from the bounce-back ones they replace by a little,
    /// and the net of it over all links is not zero. Left alone the mean
    /// density drifts at a steady rate, and with it the velocity of a given
    /// force (`u = j / rho`), so k creeps and a tight tolerance is never
    /// met. Each step therefore puts back, spread evenly over the rest
    /// populations of every fluid node, the mass the walls added or removed
    /// in the step before (a uniform change
    /// of density, which drives no flow), so the total mass stays within one
    /// step's leak of the initial one. The leak is summed per block in block
    /// order: bitwise the same for any number of threads. The refill is one
    /// for the whole mesh, which holds only pore space that carries flow
    /// (closed pockets are left out when meshing, with their own leaks);
    /// where two such regions have no link between them, only the sum of
    /// their masses is held.
    pub(crate) fn step(&mut self, mesh: &Mesh, k: &Collision) {
        let rates = Rates::new(k);
        let parity = self.steps % 2;
        let walls = self.walls.step(parity);
        let refill = if mesh.fluid == 0 { 0.0 } else { -self.leak / mesh.fluid as Real };
        let even = self.steps % 2 == 0;
        let leaks = match &mut self.pop {
            Store::F32(pop) => sweep(pop, even, mesh, &rates, &walls, refill),
            Store::F64(pop) => sweep(pop, even, mesh, &rates, &walls, refill),
        };
        self.leak = leaks.iter().sum();
        self.steps += 1;
    }

    /// The total mass over the fluid nodes, as a deviation from rest (the
    /// sum of every population).
    #[cfg(test)]
    pub(crate) fn mass(&self, mesh: &Mesh) -> Real {
        (0..mesh.fluid).map(|node| self.node(mesh, node).iter().sum::<Real>()).sum()
    }

    /// The post-collision populations of `node` after the last step.
    #[inline]
    pub(crate) fn node(&self, mesh: &Mesh, node: usize) -> [Real; Q] {
        match &self.pop {
            Store::F32(pop) => node_of(pop, self.steps, mesh, node),
            Store::F64(pop) => node_of(pop, self.steps, mesh, node),
        }
    }
}

/// The population array, in the precision of [`Storage`].
enum Store {
    F32(Vec<AtomicU32>),
    F64(Vec<AtomicU64>),
}

/// One step over every block (even: each block in its own slots; odd:
/// gathering from and scattering to the neighbours); the mass each block's
/// wall links added, in block order.
fn sweep<S: Slot>(pop: &mut [S], even: bool, mesh: &Mesh, rates: &Rates, walls: &StepWalls, refill: Real) -> Vec<Real> {
    if even {
        pop.par_chunks_mut(Q * BLOCK)
            .enumerate()
            .map(|(block, chunk)| {
                let chunk: &mut [S; Q * BLOCK] = chunk.try_into().expect("whole blocks");
                even_block(mesh, rates, walls, refill, block, chunk)
            })
            .collect()
    } else {
        let pop = &*pop;
        (0..mesh.fluid.div_ceil(BLOCK))
            .into_par_iter()
            .map(|block| odd_block(mesh, rates, walls, refill, block, pop))
            .collect()
    }
}

/// The post-collision populations of `node` after `steps` steps.
#[inline]
fn node_of<S: Slot>(pop: &[S], steps: usize, mesh: &Mesh, node: usize) -> [Real; Q] {
    let own = (node / BLOCK) * Q * BLOCK + node % BLOCK;
    if steps % 2 == 1 {
        // After an even step: in the node's own slots, swapped.
        std::array::from_fn(|q| load(&pop[own + opposite(q) * BLOCK]))
    } else {
        // After an odd step (or none): where the node sent them.
        let pull = &mesh.pull[18 * node..18 * node + 18];
        std::array::from_fn(|q| if q == 0 { load(&pop[own]) } else { load(&pop[pull[opposite(q) - 1] as usize]) })
    }
}

/// Adds `refill` to the rest population of every lane of a tile (see
/// [`Populations::step`]); the padding lanes are never stored.
#[inline]
fn refill_tile(h: &mut Tile, refill: Real) {
    if refill != 0.0 {
        for x in &mut h[0] {
            *x += refill;
        }
    }
}

/// An even step of one block: everything in the block's own slots. Returns
/// the mass its wall links added.
fn even_block<S: Slot>(
    mesh: &Mesh,
    rates: &Rates,
    walls: &StepWalls,
    refill: Real,
    block: usize,
    chunk: &mut [S; Q * BLOCK],
) -> Real {
    let first = block * BLOCK;
    let mut leak = 0.0;
    let count = BLOCK.min(mesh.fluid - first);
    for start in (0..count).step_by(TILE) {
        let mut h: Tile = [[0.0; TILE]; Q];
        for q in 0..Q {
            for l in 0..TILE {
                h[q][l] = chunk[q * BLOCK + start + l].get_mut();
            }
        }
        leak += walls.before(&mut h, &mesh.walls, rates.tau, first + start);
        refill_tile(&mut h, refill);
        collide(&mut h, rates);
        walls.after(&h, &mesh.walls, first + start);
        let lanes = TILE.min(count - start);
        for q in 0..Q {
            let o = opposite(q);
            if lanes == TILE {
                for l in 0..TILE {
                    chunk[o * BLOCK + start + l].set_mut(h[q][l]);
                }
            } else {
                // The padding after the last node stays at rest.
                for l in 0..lanes {
                    chunk[o * BLOCK + start + l].set_mut(h[q][l]);
                }
            }
        }
    }
    leak
}

/// An odd step of one block: gather from and scatter to the neighbours.
/// Returns the mass its wall links added.
fn odd_block<S: Slot>(mesh: &Mesh, rates: &Rates, walls: &StepWalls, refill: Real, block: usize, pop: &[S]) -> Real {
    let first = block * BLOCK;
    let mut leak = 0.0;
    let count = BLOCK.min(mesh.fluid - first);
    let own = block * Q * BLOCK;
    for start in (0..count).step_by(TILE) {
        let lanes = TILE.min(count - start);
        let pull: &[u32] = &mesh.pull[18 * (first + start)..18 * (first + start + lanes)];
        let mut h: Tile = [[0.0; TILE]; Q];
        for l in 0..lanes {
            h[0][l] = load(&pop[own + start + l]);
        }
        for q in 1..Q {
            for l in 0..lanes {
                h[q][l] = load(&pop[pull[18 * l + q - 1] as usize]);
            }
        }
        leak += walls.before(&mut h, &mesh.walls, rates.tau, first + start);
        refill_tile(&mut h, refill);
        collide(&mut h, rates);
        walls.after(&h, &mesh.walls, first + start);
        for l in 0..lanes {
            store(&pop[own + start + l], h[0][l]);
        }
        for q in 1..Q {
            for l in 0..lanes {
                store(&pop[pull[18 * l + opposite(q) - 1] as usize], h[q][l]);
            }
        }
    }
    leak
}

/// Sum over fluid nodes of the velocity along `axis`, and the largest
/// squared speed.
pub(crate) fn flow_sums(mesh: &Mesh, k: &Collision, state: &Populations, axis: usize) -> (Real, Real) {
    let sums: Vec<(Real, Real)> = (0..mesh.fluid.div_ceil(BLOCK))
        .into_par_iter()
        .map(|block| {
            let nodes = block * BLOCK..mesh.fluid.min((block + 1) * BLOCK);
            nodes.fold((0.0, 0.0), |(sum, max2): (Real, Real), node| {
                let u = post_velocity(&state.node(mesh, node), k.force);
                (sum + u[axis], max2.max(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]))
            })
        })
        .collect();
    sums.into_iter().fold((0.0, 0.0), |(s, m), (bs, bm)| (s + bs, m.max(bm)))
}

/// The velocity of every fluid node, in node order, or the error of the
/// allocation that failed.
pub(crate) fn velocities(mesh: &Mesh, k: &Collision, state: &Populations) -> Result<Vec<[Real; 3]>, TryReserveError> {
    let mut out = with_capacity(mesh.fluid)?;
    out.extend((0..mesh.fluid).map(|node| post_velocity(&state.node(mesh, node), k.force)));
    Ok(out)
}

#[cfg(test)]
mod tests {
    use proppack_core::point;

    use super::*;
    use crate::d3q19::W;
    use crate::domain::{Domain, Sphere};
    use crate::layout::slot;
    use crate::mesh::mesh;
    use crate::options::{Storage, WallTreatment};

    /// A periodic cube of 12 nodes with one sphere at its centre (simple
    /// cubic, c = 0.216): plenty of cut links, each with a fluid node behind.
    fn cubic_cell() -> Mesh {
        let n = 12;
        let dx = 1.0 / n as Real;
        let radius = (0.216 * 3.0 / (4.0 * std::f64::consts::PI)).cbrt();
        let domain = Domain {
            n: [n; 3],
            dx,
            periodic: [true; 3],
            extent: [1.0; 3],
            faces: [0.0; 3],
            spheres: vec![Sphere::new(point(0.5, 0.5, 0.5), radius)],
        };
        mesh(&domain, WallTreatment::Interpolated, 2).unwrap()
    }

    /// A duct along z (3 nodes, periodic) between walls on x and on y off
    /// the nodes, centred as the solver centres them: both faces of an axis
    /// at the fraction `q[axis]` of their links (bounce-back at 1/2). Its
    /// edge nodes have links into two faces, and diagonal links that cross
    /// both face planes, rebuilt with the nearer face's `q`.
    fn duct(q: [Real; 2]) -> Mesh {
        let n = [4, 5];
        let gap = |axis: usize| n[axis] as Real - 1.0 + 2.0 * q[axis];
        let domain = Domain {
            n: [n[0], n[1], 3],
            dx: 1.0,
            periodic: [false, false, true],
            extent: [gap(0), gap(1), 3.0],
            faces: [0.5 - q[0], 0.5 - q[1], 0.0],
            spheres: vec![],
        };
        mesh(&domain, WallTreatment::Interpolated, 2).unwrap()
    }

    /// Squared distance of the state from fluid at rest at its mean density:
    /// what is left of every mode but the conserved mass.
    fn departure(mesh: &Mesh, state: &Populations) -> Real {
        let mean = state.mass(mesh) / mesh.fluid as Real;
        (0..mesh.fluid)
            .map(|node| state.node(mesh, node).iter().zip(W).map(|(h, w)| (h - w * mean).powi(2)).sum::<Real>())
            .sum()
    }

    #[test]
    fn plane_walls_in_the_corners_of_a_duct_grow_no_mode() {
        // The stability analysis of the plane rule (benches/plane_wall_rule.py)
        // is of a slit; here the real update of a duct, where two walled faces
        // meet, runs from random populations without force, and no mode but
        // the mass may grow: the departure must fall between the two looks
        // (or be down to round-off). It can fail: with the rule let down
        // below 0.55 the departure grows at tau = 0.51 and 0.52.
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for q in [[0.55, 0.95], [0.95, 0.6], [0.5, 0.85]] {
            let mesh = duct(q);
            assert_eq!(mesh.fluid, 4 * 5 * 3);
            assert!(
                !mesh.walls.plane_links.is_empty() && mesh.walls.links.is_empty(),
                "no link of the duct uses CLI: {q:?}"
            );
            for tau in [0.52, 0.55, 0.8, 2.0] {
                let collision = Collision::trt(tau, [0.0; 3]);
                let mut state = Populations::new(&mesh, Storage::F64).unwrap();
                let Store::F64(pop) = &state.pop else { unreachable!("asked for f64") };
                for node in 0..mesh.fluid {
                    for dir in 0..Q {
                        store(&pop[slot(node, dir)], 1e-6 * rng.random_range(-1.0..1.0));
                    }
                }
                let start = departure(&mesh, &state);
                let mut looks = Vec::new();
                for step in 1..=1600 {
                    state.step(&mesh, &collision);
                    if step % 800 == 0 {
                        looks.push(departure(&mesh, &state));
                    }
                }
                // Falling between the looks, or down to round-off.
                assert!(
                    looks[0] < 1e-2 * start && (looks[1] < looks[0] || looks[1] < 1e-20 * start),
                    "q = {q:?}, tau = {tau}: departure {start:e} at the start, {looks:?} after 800 and 1600 steps"
                );
            }
        }
    }

    #[test]
    fn interpolated_walls_keep_the_mass_constant() {
        let mesh = cubic_cell();
        assert!(mesh.walls.links.len() > 100, "{} links", mesh.walls.links.len());
        let collision = Collision::trt(1.0, [0.0, 0.0, 1e-5]);
        let mut state = Populations::new(&mesh, Storage::F64).unwrap();
        let mut mass = Vec::new();
        for step in 1..=2000 {
            state.step(&mesh, &collision);
            if step % 500 == 0 {
                mass.push(state.mass(&mesh));
            }
        }
        // Within one step's leak of the start, and not drifting: without the
        // refill this cell loses mass at a steady rate, far beyond one step's
        // leak.
        let one_step = state.leak.abs();
        assert!(one_step > 0.0, "the walls of this cell leak");
        for m in &mass {
            assert!(m.abs() <= 2.0 * one_step, "mass {m:e}, one step's leak {one_step:e}");
        }
        let drift = mass[3] - mass[1];
        assert!(drift.abs() < 1e-12, "mass moved by {drift:e} over 1000 steps");
    }
}
