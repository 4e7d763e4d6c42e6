//! Halfway bounce-back: a population that streams into a wall comes back to
//! its own node, reversed, one step later.
//!
//! In the AA pattern this needs no work at run time: the pull table of a
//! cut link names the node's own slot ([`pull_slot`]), so the population
//! the node sends towards the wall is the one it reads back (see
//! `crate::kernel`). The wall then sits halfway along every link that
//! crosses it, wherever the surface really is: on spheres a staircase of
//! the voxel image (a node is solid when its centre lies inside a sphere),
//! first order in the wall position. With TRT at the magic parameter the
//! halfway position is exact for plane walls at every viscosity (Ginzburg,
//! Verhaeghe & d'Humieres 2008, Commun. Comput. Phys. 3, 427), so plates
//! halfway between nodes give plane Poiseuille flow exactly.
//!
//! Every cut link starts as bounce-back; the interpolated rules
//! ([`super::interpolated`], [`super::plane`]) correct the value it brings
//! back, and give way to it where they cannot apply.

use proppack_core::Real;

use crate::layout::slot;

/// The pull-table entry of the link of `node` whose `f_j` (`j = dir`)
/// comes back from a wall: the node's own slot `j`, where its own `f_i`
/// (`i` opposite) leaves to.
#[inline]
pub(crate) fn pull_slot(node: usize, dir: usize) -> u32 {
    slot(node, dir) as u32
}

/// The nodes across a gap of `gap` spacings between two halfway walls, and
/// the distance of the first node from the first wall (in spacings): each
/// wall half a spacing beyond the last node, so the nodes start half a
/// spacing from the first wall and their number is the gap rounded to
/// whole nodes (at least one).
pub(crate) fn wall_nodes(gap: Real) -> (usize, Real) {
    (((gap - 0.5).ceil() as usize).max(1), 0.5)
}
