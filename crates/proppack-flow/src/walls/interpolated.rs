//! The central linear interpolation (CLI) of Ginzburg & d'Humieres (2003,
//! Phys. Rev. E 68, 066614) for links cut by a sphere: the population that
//! comes back from the wall is rebuilt from the exact wall distance `q` of
//! its link ([`super::distance`]) and three post-collision values of the
//! step before, second order in the wall position.
//!
//! Set-up: [`central_weight`] gives a cut link its weight, or leaves it to
//! bounce-back ([`super::halfway`]) where the rule cannot apply. Each step:
//! [`rebuild`], before the collision, corrects the bounce-back value the
//! streaming brought (the node's own `f_i`, `A`) with `B`, the value that
//! streamed in from the node behind, and `C`, the node's own `f_j` of the
//! step before (saved after each collision, `super::StepWalls::after`).

use std::sync::atomic::AtomicU64;

use proppack_core::Real;

use super::Link;
use crate::d3q19::OPPOSITE;
use crate::layout::{Tile, load};

/// Smallest wall fraction `q` of a link for the central linear
/// interpolation (`kappa` = 0.923); closer walls bounce back. Large enough
/// to stop the growing mode of walls almost on a node, small enough to keep
/// k of the periodic arrays within 0.6 % of the central rule's
/// (BENCHMARKS.md, "Wall rules").
pub(crate) const MIN_CENTRAL_Q: Real = 0.02;

/// The weight `kappa` that rebuilds the population coming back from a wall
/// at fraction `q` of the link (`None`: plain bounce-back), by the central
/// linear interpolation (CLI) of Ginzburg & d'Humieres (2003, Phys. Rev. E
/// 68, 066614; in TRT form, Ginzburg, Verhaeghe & d'Humieres 2008, Commun.
/// Comput. Phys. 3, 427):
///
/// `f_back(x, t+1) = f_own(x) + kappa (f_own(x - c) - f_back(x))`, `kappa = (1 - 2q) / (1 + 2q)`,
///
/// post-collision values, `own` the node's population towards the wall,
/// `back` its population away from it, `x - c` the fluid node behind. With
/// TRT at a fixed magic parameter its result does not depend on tau, and
/// it is more accurate than the linear and quadratic rules of Bouzidi,
/// Firdaouss & Lallemand (2001) on sphere arrays (BENCHMARKS.md, "Wall
/// rules").
///
/// Without a fluid node behind (a gap one node wide) the link bounces back:
/// the linear rule of Bouzidi et al. that needs no node behind (`q >= 1/2`)
/// makes k depend on tau and can grow a mode on nodes with many wall links
/// (docs/flow.md).
///
/// Below [`MIN_CENTRAL_Q`] the central rule gives way to bounce-back too:
/// as `q -> 0` its weights tend to `1, 1, -1`, and where several such links
/// meet (a node almost on the wall in a narrow crevice) they can amplify a
/// mode until the run blows up (docs/flow.md).
pub(crate) fn central_weight(q: Real, behind_is_fluid: bool) -> Option<Real> {
    let kappa = (1.0 - 2.0 * q) / (1.0 + 2.0 * q);
    (behind_is_fluid && q >= MIN_CENTRAL_Q && kappa != 0.0).then_some(kappa)
}

/// Rebuilds the wall populations of a tile (before the collision) from the
/// streamed values and the saved ones (see [`Link`]), and returns the mass
/// this added to the tile: the rebuilt values less the bounce-back ones.
#[inline]
pub(crate) fn rebuild(h: &mut Tile, first: usize, links: &[Link], saved: &[AtomicU64]) -> Real {
    let mut added = 0.0;
    for (link, saved) in links.iter().zip(saved) {
        let (l, j) = (link.node as usize - first, usize::from(link.dir));
        let (a, b, c) = (h[j][l], h[OPPOSITE[j]][l], load(saved));
        let k = link.kappa;
        h[j][l] = a + k * b - k * c;
        added += h[j][l] - a;
    }
    added
}
