//! The wall rules: how a population that streams into a wall comes back.
//!
//! One rule a file, as waLBerla's `lbm/boundary` and lbmpy's `boundaries`
//! keep theirs:
//!
//! - [`halfway`]: bounce-back. The streaming does it by itself (the pull
//!   table sends a population into a wall back to its own node), and every
//!   wall sits halfway along the links that cross it: a staircase on the
//!   voxel image, first order in the wall position. It is also what every
//!   other rule corrects, and what they fall back to.
//! - [`interpolated`]: the central linear interpolation (CLI) of Ginzburg &
//!   d'Humieres (2003, Phys. Rev. E 68, 066614) with the exact wall
//!   distance of each link cut by a sphere; second order.
//! - [`plane`]: links into a plane wall (fracture faces, side walls) beyond
//!   halfway (`q > 1/2`), by a rule over the same two nodes that is exact
//!   for parabolic profiles, with the nodes centred between the planes so
//!   that it applies and is stable.
//!
//! [`distance`] finds where a link meets a wall (the `q` both interpolated
//! rules take). Each rule has two halves: the set-up, once, when the mesh
//! is built ([`LinkSet::cut`] sorts a cut link into a rule and stores its
//! weight in the [`WallLinks`] tables), and the correction of every step,
//! around the collision of a tile of nodes ([`StepWalls::before`] rebuilds
//! the populations from the wall, [`StepWalls::after`] saves what the next
//! step needs), which the kernel calls without knowing the rules.

use std::collections::TryReserveError;
use std::ops::Range;
use std::sync::atomic::AtomicU64;

use proppack_core::Real;

use crate::layout::{TILE, Tile, store, zeros};
use crate::options::WallTreatment;
use crate::plan::{filled, push};

pub(crate) mod distance;
pub(crate) mod halfway;
pub(crate) mod interpolated;
pub(crate) mod plane;

/// A link from a fluid node into a wall whose population is not plain
/// bounce-back (that one the streaming does by itself): the population
/// `f_j` that comes back from the wall at node `x` is rebuilt by the
/// central linear interpolation ([`interpolated::central_weight`]) from
/// post-collision values of the previous step, `A + kappa (B - C)`: `A =
/// f_i(x)` (`i` opposite to `j`, the population that went towards the
/// wall: plain bounce-back), `B = f_i(x - c_i)` (the same population at the
/// fluid node behind, which streams into `x` as its `f_i`) and `C =
/// f_j(x)`.
///
/// Links into a plane wall (the fracture faces, side walls) at `q > 1/2`
/// are rebuilt by [`plane::plane_weights`] instead, which also needs `D =
/// f_j(x - c_i)`: the node behind hands it over after each step
/// ([`Export`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Link {
    /// The fluid node.
    pub node: u32,
    /// The direction `j` of the population to rebuild.
    pub dir: u8,
    /// `kappa = (1 - 2q) / (1 + 2q)`.
    pub kappa: Real,
}

/// A population a node hands over after each step to the plane link whose
/// node behind it is: its post-collision `f_dir`, the link's `D`
/// ([`plane::plane_weights`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Export {
    /// The node behind the link.
    pub node: u32,
    /// The direction of the population (the link's `j`).
    pub dir: u8,
    /// The link, an index into [`WallLinks::plane_links`].
    pub link: u32,
}

/// The links that are not plain bounce-back, by rule, each list sorted by
/// node and indexed by tile.
#[derive(Debug, Clone, Default)]
pub(crate) struct WallLinks {
    /// The links rebuilt by the central rule.
    pub links: Vec<Link>,
    /// `links[link_start[t]..link_start[t + 1]]` belong to the nodes of tile
    /// `t` (nodes `TILE t..TILE (t + 1)`).
    pub link_start: Vec<u32>,
    /// The links into plane walls rebuilt by [`plane::plane_weights`].
    pub plane_links: Vec<Link>,
    /// `plane_links[plane_start[t]..plane_start[t + 1]]` belong to tile `t`.
    pub plane_start: Vec<u32>,
    /// What each plane link needs from its node behind, sorted by that node.
    pub exports: Vec<Export>,
    /// `exports[export_start[t]..export_start[t + 1]]` come from tile `t`.
    pub export_start: Vec<u32>,
}

impl WallLinks {
    /// Bytes held by the tables.
    pub(crate) fn bytes(&self) -> usize {
        (self.links.len() + self.plane_links.len()) * std::mem::size_of::<Link>()
            + self.exports.len() * std::mem::size_of::<Export>()
            + (self.link_start.len() + self.plane_start.len() + self.export_start.len()) * 4
    }
}

/// The wall links of a mesh while it is built, in node order.
#[derive(Debug, Default)]
pub(crate) struct LinkSet {
    links: Vec<Link>,
    plane_links: Vec<Link>,
    exports: Vec<Export>,
}

impl LinkSet {
    /// Sorts the link of fluid node `node` that streams `f_j` back from a
    /// wall (`dir = j`) into its rule, from the wall's fraction `q` along the
    /// link, whether the wall is a plane, and the fluid node behind `node`
    /// (`None`: a wall or the box's end). Links that stay plain bounce-back
    /// ([`interpolated::central_weight`]) are not stored.
    ///
    /// # Errors
    /// When a table cannot grow.
    pub(crate) fn cut(
        &mut self,
        node: u32,
        dir: u8,
        q: Real,
        plane: bool,
        behind: Option<u32>,
    ) -> Result<(), TryReserveError> {
        let Some(kappa) = interpolated::central_weight(q, behind.is_some()) else { return Ok(()) };
        let link = Link { node, dir, kappa };
        match behind {
            Some(behind) if plane && q > 0.5 => {
                push(&mut self.exports, Export { node: behind, dir, link: self.plane_links.len() as u32 })?;
                push(&mut self.plane_links, link)
            }
            _ => push(&mut self.links, link),
        }
    }

    /// The tables for a mesh of `fluid` nodes.
    ///
    /// # Errors
    /// When a table cannot be allocated.
    pub(crate) fn finish(self, fluid: usize) -> Result<WallLinks, TryReserveError> {
        let LinkSet { links, plane_links, mut exports } = self;
        let tiles = fluid.div_ceil(TILE);
        // Unstable sorting allocates nothing, and the keys are distinct (one
        // export per link), so the order is the stable one.
        exports.sort_unstable_by_key(|e| (e.node, e.link));
        let link_start = tile_starts(links.iter().map(|l| l.node), tiles)?;
        let plane_start = tile_starts(plane_links.iter().map(|l| l.node), tiles)?;
        let export_start = tile_starts(exports.iter().map(|e| e.node), tiles)?;
        Ok(WallLinks { links, link_start, plane_links, plane_start, exports, export_start })
    }
}

/// Where the items of each tile start in a list sorted by node, given the
/// node of each item (and the end, after the last tile).
fn tile_starts(nodes: impl Iterator<Item = u32>, tiles: usize) -> Result<Vec<u32>, TryReserveError> {
    let mut start = filled(tiles + 1, 0u32)?;
    for node in nodes {
        start[node as usize / TILE + 1] += 1;
    }
    for t in 0..tiles {
        start[t + 1] += start[t];
    }
    Ok(start)
}

/// The nodes across a gap of `gap` spacings between two no-slip walls, and
/// the distance of the first node from the first wall (in spacings), as
/// each treatment places them: [`halfway::wall_nodes`],
/// [`plane::centred_nodes`].
pub(crate) fn wall_nodes(gap: Real, walls: WallTreatment) -> (usize, Real) {
    match walls {
        WallTreatment::Halfway => halfway::wall_nodes(gap),
        WallTreatment::Interpolated => plane::centred_nodes(gap),
    }
}

/// What the wall links keep between steps: per link, the value of the step
/// before that the node does not read in its own step.
pub(crate) struct WallState {
    /// Per [`Link`]: its node's post-collision `f_j` of the last step.
    saved: Vec<AtomicU64>,
    /// The same for the plane links.
    plane_saved: Vec<AtomicU64>,
    /// Per plane link, what its node behind handed over ([`Export`]), by
    /// the parity of the step that wrote it: a step reads the values of the
    /// step before while it writes its own, so no slot is read and written
    /// in one step.
    handed: [Vec<AtomicU64>; 2],
}

impl WallState {
    /// Nothing saved yet (the fluid at rest), or the error of an allocation that failed.
    pub(crate) fn new(walls: &WallLinks) -> Result<WallState, TryReserveError> {
        let planes = walls.plane_links.len();
        Ok(WallState {
            saved: zeros(walls.links.len())?,
            plane_saved: zeros(planes)?,
            handed: [zeros(planes)?, zeros(planes)?],
        })
    }

    /// The slots held (fp64 each).
    pub(crate) fn slots(&self) -> usize {
        self.saved.len() + 3 * self.plane_saved.len()
    }

    /// The view of a step of parity `parity` (0: even).
    pub(crate) fn step(&self, parity: usize) -> StepWalls<'_> {
        StepWalls {
            saved: &self.saved,
            plane_saved: &self.plane_saved,
            handed: &self.handed[1 - parity],
            hand: &self.handed[parity],
        }
    }
}

/// What one step's wall corrections read and write.
pub(crate) struct StepWalls<'a> {
    /// Per link: its node's post-collision `f_j` of the step before.
    saved: &'a [AtomicU64],
    /// The same per plane link.
    plane_saved: &'a [AtomicU64],
    /// Per plane link: what its node behind handed over in the step before.
    handed: &'a [AtomicU64],
    /// Where this step's nodes hand their values over.
    hand: &'a [AtomicU64],
}

/// The range of a tile's items in a list indexed by `start` (see [`WallLinks::link_start`]).
#[inline]
fn tile_range(start: &[u32], first: usize) -> Range<usize> {
    let tile = first / TILE;
    start[tile] as usize..start[tile + 1] as usize
}

impl StepWalls<'_> {
    /// Rebuilds the wall populations of the tile of nodes `first..first +
    /// TILE` (before the collision) and returns the mass this added to it.
    #[inline]
    pub(crate) fn before(&self, h: &mut Tile, walls: &WallLinks, tau: Real, first: usize) -> Real {
        let links = tile_range(&walls.link_start, first);
        let planes = tile_range(&walls.plane_start, first);
        let (plane_links, plane_saved) = (&walls.plane_links[planes.clone()], &self.plane_saved[planes.clone()]);
        interpolated::rebuild(h, first, &walls.links[links.clone()], &self.saved[links])
            + plane::rebuild(h, first, plane_links, plane_saved, &self.handed[planes], tau)
    }

    /// Saves what the wall links of a tile need at the next step (after the
    /// collision): their own post-collision `f_j`, and the values the tile's
    /// nodes hand to plane links in front of them.
    #[inline]
    pub(crate) fn after(&self, h: &Tile, walls: &WallLinks, first: usize) {
        let links = tile_range(&walls.link_start, first);
        save(h, first, &walls.links[links.clone()], &self.saved[links]);
        let planes = tile_range(&walls.plane_start, first);
        save(h, first, &walls.plane_links[planes.clone()], &self.plane_saved[planes]);
        plane::hand_over(h, first, &walls.exports[tile_range(&walls.export_start, first)], self.hand);
    }
}

/// Saves what the wall links of a tile need at the next step: their
/// node's post-collision population in the rebuilt direction.
#[inline]
fn save(h: &Tile, first: usize, links: &[Link], saved: &[AtomicU64]) {
    for (link, saved) in links.iter().zip(saved) {
        store(saved, h[usize::from(link.dir)][link.node as usize - first]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nodes_between_walls() {
        // Halfway: the gap rounded to whole nodes, the first half a spacing in.
        assert_eq!(wall_nodes(8.4, WallTreatment::Halfway), (8, 0.5));
        assert_eq!(wall_nodes(8.6, WallTreatment::Halfway), (9, 0.5));
        // Interpolated: centred, both faces at q = (1 + frac) / 2.
        let (n, first) = wall_nodes(8.6, WallTreatment::Interpolated);
        assert_eq!(n, 8);
        assert!((first - 0.8).abs() < 1e-12);
        assert_eq!(wall_nodes(8.0, WallTreatment::Interpolated), (8, 0.5));
        // A whole gap that rounding put a hair below is whole.
        let gap = 0.1 / (0.1 / 11.0);
        assert!(gap < 11.0);
        assert_eq!(wall_nodes(gap, WallTreatment::Interpolated), (11, 0.5));
        // A gap under one spacing still holds a node.
        assert_eq!(wall_nodes(0.6, WallTreatment::Interpolated).0, 1);
    }
}
