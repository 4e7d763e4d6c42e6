//! The D3Q19 velocity set: 19 lattice velocities (rest, 6 faces, 12 edges of
//! the unit cube) and their weights.

use proppack_core::Real;

/// Number of lattice velocities.
pub(crate) const Q: usize = 19;

/// The lattice velocities. Moving velocities come in opposite pairs:
/// `C[2k - 1] = -C[2k]` for `k = 1..=9`.
pub(crate) const C: [[i32; 3]; Q] = [
    [0, 0, 0],
    [1, 0, 0],
    [-1, 0, 0],
    [0, 1, 0],
    [0, -1, 0],
    [0, 0, 1],
    [0, 0, -1],
    [1, 1, 0],
    [-1, -1, 0],
    [1, -1, 0],
    [-1, 1, 0],
    [1, 0, 1],
    [-1, 0, -1],
    [1, 0, -1],
    [-1, 0, 1],
    [0, 1, 1],
    [0, -1, -1],
    [0, 1, -1],
    [0, -1, 1],
];

/// The weights: 1/3 at rest, 1/18 along the faces, 1/36 along the edges.
pub(crate) const W: [Real; Q] = {
    let mut w = [1.0 / 36.0; Q];
    w[0] = 1.0 / 3.0;
    let mut i = 1;
    while i <= 6 {
        w[i] = 1.0 / 18.0;
        i += 1;
    }
    w
};

/// The velocity opposite to velocity `i`.
pub(crate) const fn opposite(i: usize) -> usize {
    if i == 0 {
        0
    } else if i % 2 == 1 {
        i + 1
    } else {
        i - 1
    }
}

/// [`opposite`] as a table, for directions known only at run time (no branches).
pub(crate) const OPPOSITE: [usize; Q] = {
    let mut out = [0; Q];
    let mut q = 0;
    while q < Q {
        out[q] = opposite(q);
        q += 1;
    }
    out
};

/// Squared speed of sound, `c_s^2 = 1/3`.
pub(crate) const CS2: Real = 1.0 / 3.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn isotropy_of_the_velocity_set() {
        // Sum w = 1, sum w c = 0, sum w c_a c_b = cs^2 delta_ab: the moments
        // the equilibrium relies on.
        let total: Real = W.iter().sum();
        assert!((total - 1.0).abs() < 1e-15);
        for a in 0..3 {
            let first: Real = (0..Q).map(|i| W[i] * Real::from(C[i][a])).sum();
            assert_eq!(first, 0.0);
            for b in 0..3 {
                let second: Real = (0..Q).map(|i| W[i] * Real::from(C[i][a] * C[i][b])).sum();
                let expected = if a == b { CS2 } else { 0.0 };
                assert!((second - expected).abs() < 1e-15, "{a} {b}: {second}");
            }
        }
        for i in 0..Q {
            let o = opposite(i);
            assert_eq!(opposite(o), i);
            for a in 0..3 {
                assert_eq!(C[o][a], -C[i][a]);
            }
        }
    }
}
