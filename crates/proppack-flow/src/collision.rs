//! The collision: D3Q19 two-relaxation-time (TRT) relaxation with Guo
//! forcing, on a tile of nodes at once.
//!
//! Populations are stored as deviations `h = f - w` from the rest
//! equilibrium, which keeps the small Stokes-flow velocities well resolved.
//! Collision, for each pair of opposite velocities `(i, o)` with symmetric
//! and antisymmetric parts `h+ = (h_i + h_o)/2`, `h- = (h_i - h_o)/2`
//! (Ginzburg, Verhaeghe & d'Humieres 2008, Commun. Comput. Phys. 3, 427):
//!
//! `h+' = h+ - w+ (h+ - e+) + (1 - w+/2) s+`, `h-' = h- - w- (h- - e-) + (1 - w-/2) s-`
//!
//! with the equilibrium parts `e` at `u = (sum c h + F/2) / rho` and the
//! Guo, Zheng & Shi (2002, Phys. Rev. E 65, 046308) force term
//! `s = w (3 (c - u).F + 9 (c.u)(c.F))` split the same way.

use proppack_core::Real;

use crate::d3q19::{C, Q, W};
use crate::layout::{TILE, Tile};

/// The relaxation rates and the body force of a run.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Collision {
    /// Rate of the symmetric moments, `1 / tau`.
    pub omega_plus: Real,
    /// Rate of the antisymmetric moments, from the magic parameter.
    pub omega_minus: Real,
    /// Body force per unit volume (lattice units).
    pub force: [Real; 3],
}

impl Collision {
    /// TRT rates for relaxation time `tau` at the magic parameter
    /// `Lambda = (1/w+ - 1/2)(1/w- - 1/2) = 3/16`, with the body force `force`.
    pub(crate) fn trt(tau: Real, force: [Real; 3]) -> Collision {
        let lambda = 3.0 / 16.0;
        Collision { omega_plus: 1.0 / tau, omega_minus: 1.0 / (0.5 + lambda / (tau - 0.5)), force }
    }
}

const CF: [[Real; 3]; Q] = {
    let mut out = [[0.0; 3]; Q];
    let mut i = 0;
    while i < Q {
        out[i] = [C[i][0] as Real, C[i][1] as Real, C[i][2] as Real];
        i += 1;
    }
    out
};

/// Per-run constants of the collision, derived once from [`Collision`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rates {
    /// `w+ = 1 / tau`: rate of the symmetric moments.
    wp: Real,
    /// `w-`: rate of the antisymmetric moments (from the magic parameter).
    wm: Real,
    /// `g+ = 1 - w+ / 2`: weight of the symmetric force term.
    gp: Real,
    /// `F / 2`, added to the momentum for the equilibrium velocity.
    half_force: [Real; 3],
    /// The body force `F`.
    force: [Real; 3],
    /// `(1 - w+) / 2`: weight of `h_i + h_o` in the new symmetric part.
    keep_plus: Real,
    /// `(1 - w-) / 2`: weight of `h_i - h_o` in the new antisymmetric part.
    keep_minus: Real,
    /// `9 g+ w c_i.F` of each pair `p` (`i = 2 p + 1`): the force term linear in `c.u`.
    linear_force: [Real; 9],
    /// `3 g- w c_i.F` of each pair: its antisymmetric force term, constant.
    odd_force: [Real; 9],
    /// The relaxation time, for the plane walls' rule
    /// ([`crate::walls::plane::plane_weights`]).
    pub tau: Real,
}

impl Rates {
    /// The constants of `k`.
    pub(crate) fn new(k: &Collision) -> Rates {
        let (wp, wm, f) = (k.omega_plus, k.omega_minus, k.force);
        let (gp, gm) = (1.0 - 0.5 * wp, 1.0 - 0.5 * wm);
        let cf: [Real; 9] = std::array::from_fn(|p| {
            let c = CF[2 * p + 1];
            c[0] * f[0] + c[1] * f[1] + c[2] * f[2]
        });
        Rates {
            wp,
            wm,
            gp,
            half_force: f.map(|f| 0.5 * f),
            force: f,
            keep_plus: 0.5 * (1.0 - wp),
            keep_minus: 0.5 * (1.0 - wm),
            linear_force: std::array::from_fn(|p| 9.0 * gp * W[2 * p + 1] * cf[p]),
            odd_force: std::array::from_fn(|p| 3.0 * gm * W[2 * p + 1] * cf[p]),
            tau: 1.0 / wp,
        }
    }
}

/// One quantity on every lane of a tile.
type Lanes = [Real; TILE];

/// `c_i . u` of the first velocity `i = 2 p + 1` of pair `p`: the axes of
/// its non-zero components and whether the second one is negative (faces
/// have one component: `first == second`).
const PAIR_AXES: [(usize, usize, bool); 9] = [
    (0, 0, false),
    (1, 1, false),
    (2, 2, false),
    (0, 1, false),
    (0, 1, true),
    (0, 2, false),
    (0, 2, true),
    (1, 2, false),
    (1, 2, true),
];

const _: () = {
    // PAIR_AXES spells out C.
    let mut p = 0;
    while p < 9 {
        let (a, b, minus) = PAIR_AXES[p];
        let c = C[2 * p + 1];
        let mut axis = 0;
        while axis < 3 {
            let expected = if axis == a || axis == b { if axis == b && a != b && minus { -1 } else { 1 } } else { 0 };
            assert!(c[axis] == expected && C[2 * p + 2][axis] == -expected);
            axis += 1;
        }
        p += 1;
    }
};

/// What the relaxation of every pair needs, per lane: `u`, and the parts of
/// the new populations that depend on the weight class only (index 0 for
/// the faces, `w = 1/18`, 1 for the edges, `w = 1/36`).
struct Moments {
    u: [Lanes; 3],
    /// `w (w+ drho - 3/2 w+ rho u.u - 3 g+ u.F)`: the part of the new
    /// symmetric population that does not depend on the direction.
    base: [Lanes; 2],
    /// `9/2 w w+ rho`: times `(c.u)^2` in the new symmetric population.
    square: [Lanes; 2],
    /// `3 w w- rho`: times `c.u` in the new antisymmetric population.
    linear: [Lanes; 2],
}

/// TRT relaxation of pair `P`, all lanes, with `h_i + h_o` stored in
/// `h[i]` and `h_i - h_o` in `h[o]` (`i = 2 P + 1`, `o = i + 1`):
///
/// `h_i + h_o = 2 h+`, and the new `h+ = (1 - w+) h+ + w+ e+ + g+ s+`
/// = `keep_plus (h_i + h_o) + base + c.u (square c.u + linear_force)`;
/// the new `h- = keep_minus (h_i - h_o) + linear c.u + odd_force`.
#[inline]
fn relax_pair<const P: usize>(h: &mut Tile, n: &Moments, r: &Rates) {
    let (i, o) = (2 * P + 1, 2 * P + 2);
    let (a, b, minus) = PAIR_AXES[P];
    let class = usize::from(P >= 3);
    let (base, square, linear) = (&n.base[class], &n.square[class], &n.linear[class]);
    let (linear_force, odd_force) = (r.linear_force[P], r.odd_force[P]);
    for l in 0..TILE {
        let cu = if a == b {
            n.u[a][l]
        } else if minus {
            n.u[a][l] - n.u[b][l]
        } else {
            n.u[a][l] + n.u[b][l]
        };
        let plus = r.keep_plus * h[i][l] + base[l] + cu * (square[l] * cu + linear_force);
        let minus = r.keep_minus * h[o][l] + linear[l] * cu + odd_force;
        h[i][l] = plus + minus;
        h[o][l] = plus - minus;
    }
}

/// Lane-wise `a + b`.
#[inline]
fn add(a: &Lanes, b: &Lanes) -> Lanes {
    std::array::from_fn(|l| a[l] + b[l])
}

/// Relaxes the populations of a tile of nodes in place (every lane, the
/// padding too: lanes are independent).
#[inline]
pub(crate) fn collide(h: &mut Tile, r: &Rates) {
    // Sums and differences of the opposite pairs, in place: the moments and
    // the relaxation both work on them.
    for p in 0..9 {
        let (i, o) = (2 * p + 1, 2 * p + 2);
        for l in 0..TILE {
            let (x, y) = (h[i][l], h[o][l]);
            h[i][l] = x + y;
            h[o][l] = x - y;
        }
    }
    let d = |p: usize| &h[2 * p + 2];
    // drho = h_0 + sum of the pair sums; rho u = sum over pairs of c_i (h_i - h_o).
    let mut drho = h[0];
    for p in 0..9 {
        drho = add(&drho, &h[2 * p + 1]);
    }
    let sub = |a: &Lanes, b: &Lanes| -> Lanes { std::array::from_fn(|l| a[l] - b[l]) };
    let m = [
        add(&add(&add(&add(d(0), d(3)), d(4)), d(5)), d(6)),
        add(&add(&sub(&add(d(1), d(3)), d(4)), d(7)), d(8)),
        sub(&add(&sub(&add(d(2), d(5)), d(6)), d(7)), d(8)),
    ];
    let rho: Lanes = drho.map(|d| 1.0 + d);
    let inv: Lanes = rho.map(|r| 1.0 / r);
    let f = r.force;
    let u: [Lanes; 3] = std::array::from_fn(|a| std::array::from_fn(|l| (m[a][l] + r.half_force[a]) * inv[l]));
    let base: Lanes = std::array::from_fn(|l| {
        let uu = u[0][l] * u[0][l] + u[1][l] * u[1][l] + u[2][l] * u[2][l];
        let uf = u[0][l] * f[0] + u[1][l] * f[1] + u[2][l] * f[2];
        r.wp * (drho[l] - 1.5 * rho[l] * uu) - 3.0 * r.gp * uf
    });
    for l in 0..TILE {
        h[0][l] = (1.0 - r.wp) * h[0][l] + W[0] * base[l];
    }
    let classes = |scale: Real, of: &Lanes| -> [Lanes; 2] { [W[1], W[7]].map(|w| of.map(|x| w * scale * x)) };
    let n = Moments {
        base: [W[1], W[7]].map(|w| base.map(|x| w * x)),
        square: classes(4.5 * r.wp, &rho),
        linear: classes(3.0 * r.wm, &rho),
        u,
    };
    relax_pair::<0>(h, &n, r);
    relax_pair::<1>(h, &n, r);
    relax_pair::<2>(h, &n, r);
    relax_pair::<3>(h, &n, r);
    relax_pair::<4>(h, &n, r);
    relax_pair::<5>(h, &n, r);
    relax_pair::<6>(h, &n, r);
    relax_pair::<7>(h, &n, r);
    relax_pair::<8>(h, &n, r);
}

/// The velocity of a node from its post-collision populations: the
/// collision adds the force `F` to the momentum, so `rho u = sum c h - F/2`.
#[inline]
pub(crate) fn post_velocity(h: &[Real; Q], force: [Real; 3]) -> [Real; 3] {
    let mut drho = 0.0;
    let mut m = [0.0; 3];
    for q in 0..Q {
        drho += h[q];
        m[0] += CF[q][0] * h[q];
        m[1] += CF[q][1] * h[q];
        m[2] += CF[q][2] * h[q];
    }
    let rho = 1.0 + drho;
    [0, 1, 2].map(|a| (m[a] - 0.5 * force[a]) / rho)
}
