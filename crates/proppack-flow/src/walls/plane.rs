//! Links into a plane wall (the fracture faces, side walls) under
//! interpolated walls: a rule over the link's two nodes that is exact for
//! parabolic profiles, so that plane Poiseuille flow between plates off the
//! nodes comes out exact (docs/flow.md, "Plane walls").
//!
//! Set-up: the nodes are centred between the two walls of an axis
//! ([`centred_nodes`]), which puts both at `q` in `[1/2, 1)`, where the rule
//! is stable; `super::LinkSet::cut` gives a link into a plane at `q > 1/2`
//! this rule, and its node behind an [`super::Export`]. Each step:
//! [`rebuild`] before the collision, from four values of the step before
//! ([`plane_weights`]); [`hand_over`] after it, where the node behind
//! passes on the fourth.

use std::sync::atomic::AtomicU64;

use proppack_core::Real;

use super::{Export, Link};
use crate::d3q19::OPPOSITE;
use crate::layout::{Tile, load, store};

/// The weights of `A, B, C, D` by which a link into a plane wall at `q >=
/// 1/2` is rebuilt: `f_j(x, t+1) = (1 + kappa) A + kappa (1 + kappa) B -
/// kappa (3 + kappa) C + kappa D`, with `A = f_i(x)`, `B = f_i(x - c_i)`,
/// `C = f_j(x)` as in [`super::interpolated::central_weight`] and `D = f_j(x - c_i)`, all
/// post-collision values of the step before, `kappa = (1 - 2q) / (1 + 2q)`.
///
/// The central linear interpolation is exact for linear profiles only, so
/// it misses a plane Poiseuille flow between plates off the nodes. This
/// rule is exact for parabolic ones, at every tau:
/// its weights are the only ones over these four values for which the
/// steady TRT solution of plane Poiseuille flow (exactly quadratic in the
/// nodes' position at Lambda = 3/16) satisfies it when, and only when, the
/// velocity along the link vanishes at the wall (docs/flow.md, "Plane
/// walls"). It is a multi-reflection rule in the sense of Ginzburg &
/// d'Humieres (2003), over the link's two nodes. A linear stability analysis
/// of the slit (the update's spectral radius) finds it stable for `q >=
/// 1/2` and unstable below, which is why the nodes are centred between
/// walled faces ([`centred_nodes`]), and stable at `tau >=`
/// [`PLANE_RULE_MIN_TAU`] only; below it the central weights are returned.
/// On sphere surfaces it is less accurate than the central rule
/// (BENCHMARKS.md, "Wall rules"), so it is used on planes only.
pub(crate) fn plane_weights(kappa: Real, tau: Real) -> [Real; 4] {
    if tau >= PLANE_RULE_MIN_TAU {
        [1.0 + kappa, kappa * (1.0 + kappa), -kappa * (3.0 + kappa), kappa]
    } else {
        [1.0, kappa, -kappa, 0.0]
    }
}

/// Smallest tau for [`plane_weights`]' own rule: the linear stability
/// analysis of a slit finds a growing mode below tau = 0.54 and none from
/// 0.54 up to 3 (`benches/plane_wall_rule.py stability`), and ducts, where
/// two walled faces meet, grow none from 0.55 on but do just below it
/// (`kernel::tests::plane_walls_in_the_corners_of_a_duct_grow_no_mode`).
pub(crate) const PLANE_RULE_MIN_TAU: Real = 0.55;

/// The nodes across a gap of `gap` spacings between two walls that see the
/// true gap, and the distance of the first node from the first wall (in
/// spacings): the nodes are centred in it, `gap` rounded down of them (at
/// least one), so that both walls sit at a fraction `q = (1 + frac(gap)) /
/// 2` in `[1/2, 1)` of their links, where [`plane_weights`] is exact and
/// stable.
pub(crate) fn centred_nodes(gap: Real) -> (usize, Real) {
    // A gap meant to be whole (0.1 / (0.1 / 11) = 10.999999999999998)
    // is whole: its walls sit halfway, not a node's width apart.
    let whole = gap.round();
    let gap = if (gap - whole).abs() <= 1e-9 * whole { whole } else { gap };
    let nodes = (gap.floor() as usize).max(1);
    (nodes, 0.5 * (gap - nodes as Real + 1.0))
}

/// Rebuilds the plane-wall populations of a tile (before the collision) by
/// [`plane_weights`] from the streamed values, the saved ones and those
/// handed over by their nodes behind, and returns the mass this added to
/// the tile.
#[inline]
pub(crate) fn rebuild(
    h: &mut Tile,
    first: usize,
    links: &[Link],
    saved: &[AtomicU64],
    handed: &[AtomicU64],
    tau: Real,
) -> Real {
    let mut added = 0.0;
    for ((link, saved), handed) in links.iter().zip(saved).zip(handed) {
        let (l, j) = (link.node as usize - first, usize::from(link.dir));
        let (a, b, c, d) = (h[j][l], h[OPPOSITE[j]][l], load(saved), load(handed));
        let w = plane_weights(link.kappa, tau);
        h[j][l] = w[0] * a + w[1] * b + w[2] * c + w[3] * d;
        added += h[j][l] - a;
    }
    added
}

/// Hands each plane link the post-collision population of its node behind.
#[inline]
pub(crate) fn hand_over(h: &Tile, first: usize, exports: &[Export], hand: &[AtomicU64]) {
    for e in exports {
        store(&hand[e.link as usize], h[usize::from(e.dir)][e.node as usize - first]);
    }
}

#[cfg(test)]
mod tests {
    use proppack_core::point;

    use super::*;
    use crate::d3q19::C;
    use crate::domain::{Domain, Sphere};
    use crate::mesh::mesh;
    use crate::options::WallTreatment;

    #[test]
    fn links_into_the_faces_take_the_plane_rule_and_links_into_spheres_the_central_one() {
        // Walls at x = 0 and 1.5 with the nodes centred between them (a gap
        // of 18.6 spacings: 18 nodes, both faces at q = 0.8), and a sphere
        // in the middle, away from the faces.
        let (nodes, first) = centred_nodes(18.6);
        assert_eq!(nodes, 18);
        assert!((first - 0.8).abs() < 1e-12, "{first}");
        let dx = 1.5 / 18.6;
        let domain = Domain {
            n: [nodes, 12, 12],
            dx,
            periodic: [false, true, true],
            extent: [1.5, 12.0 * dx, 12.0 * dx],
            faces: [-(first - 0.5) * dx, 0.0, 0.0],
            spheres: vec![Sphere::new(point(0.75 - (first - 0.5) * dx, 6.0 * dx, 6.0 * dx), 0.3)],
        };
        let m = mesh(&domain, WallTreatment::Interpolated, 2).unwrap();
        // Five links of each face node cross its face (one along x, four
        // diagonals), all at q = 0.8.
        assert_eq!(m.walls.plane_links.len(), 2 * 5 * 12 * 12);
        let kappa = (1.0 - 1.6) / (1.0 + 1.6);
        assert!(m.walls.plane_links.iter().all(|l| (l.kappa - kappa).abs() < 1e-12));
        assert!(!m.walls.links.is_empty(), "the sphere's links use the central rule");
        assert!(m.walls.links.iter().all(|l| {
            let at = domain.node_at(m.cell[l.node as usize] as usize);
            at[0] > 0 && at[0] < nodes - 1
        }));
        // Each plane link gets exactly one value, from its node behind, in its direction.
        assert_eq!(m.walls.exports.len(), m.walls.plane_links.len());
        let mut seen = vec![false; m.walls.plane_links.len()];
        for e in &m.walls.exports {
            let link = m.walls.plane_links[e.link as usize];
            let at = domain.node_at(m.cell[link.node as usize] as usize);
            let (behind, _) = domain.neighbour(at, C[usize::from(link.dir)], 2).unwrap();
            assert_eq!((m.cell[e.node as usize] as usize, e.dir), (behind, link.dir));
            assert!(!std::mem::replace(&mut seen[e.link as usize], true));
        }
        // Halfway bounce-back has no links to rebuild.
        let halfway = mesh(&domain, WallTreatment::Halfway, 2).unwrap();
        let w = &halfway.walls;
        assert!(w.links.is_empty() && w.plane_links.is_empty() && w.exports.is_empty());
    }
}
