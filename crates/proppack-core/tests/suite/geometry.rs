//! Tangency solvers and the support test: property tests with exact
//! constructions (pick the answer, build the question from it).

use proppack_core::geometry::support::{held_by_three, is_held};
use proppack_core::geometry::tangency::{
    residual, sphere_two_planes, three_spheres, three_spheres_upper, two_spheres_plane,
};
use proppack_core::math::{Point, Real, Vector, point};
use proptest::prelude::*;

/// A unit vector from two angles.
fn direction(theta: Real, phi: Real) -> Vector {
    Vector::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos())
}

/// Residual bound of the issue: 1e-12 of the largest diameter (d_max = 1
/// here), plus the rounding of the coordinates themselves: a centre 1e4 d
/// from the origin is only resolved to 1.8e-12 d by f64, whatever the solver
/// does. The solvers work in a local frame, so nothing worse than that
/// rounding is added far from the origin.
fn bound(c: Point) -> Real {
    1e-12 + 8.0 * c.abs().max_element() * Real::EPSILON
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Three generators at distances rho_i from a known centre c (on
    /// directions not too close to each other): the solver recovers a root
    /// with every tangency equation satisfied to 1e-12 d, far from the
    /// origin too (the local frame keeps the digits).
    #[test]
    fn three_spheres_residual(
        offset in prop::array::uniform3(-1e4f64..1e4).prop_union(prop::array::uniform3(-10.0f64..10.0)),
        angles in prop::array::uniform6(0.0f64..std::f64::consts::TAU),
        radii in prop::array::uniform4(0.05f64..0.5),
    ) {
        let c = Point::from_array(offset);
        let r = radii[3];
        let rho = [radii[0] + r, radii[1] + r, radii[2] + r];
        let dirs = [direction(angles[0], angles[1]), direction(angles[2], angles[3]), direction(angles[4], angles[5])];
        let p = [c - dirs[0] * rho[0], c - dirs[1] * rho[1], c - dirs[2] * rho[2]];
        let a = p[1] - p[0];
        let b = p[2] - p[0];
        // Skip nearly collinear generators (tested separately).
        prop_assume!(a.cross(b).length() > 1e-3 * a.length() * b.length());
        let roots = three_spheres(p, rho).expect("a solution exists");
        let spheres = [(p[0], rho[0]), (p[1], rho[1]), (p[2], rho[2])];
        for root in roots {
            prop_assert!(residual(root, &spheres) <= bound(c), "residual {}", residual(root, &spheres));
        }
        prop_assert!(roots[0].z <= roots[1].z);
        // One of the roots is the constructed centre.
        let err = roots.iter().map(|&x| (x - c).length()).fold(Real::INFINITY, Real::min);
        prop_assert!(err < 1e-6, "constructed centre missed by {err}");
        // The hot-loop solver gives the upper root, in the frame of p[0].
        let power = |v: Vector, rho_v: Real| 0.5 * (v.dot(v) + rho[0] * rho[0] - rho_v * rho_v);
        let fast = three_spheres_upper(rho[0], a, a.dot(a), power(a, rho[1]), b, b.dot(b), power(b, rho[2])).unwrap();
        prop_assert!(residual(p[0] + fast, &spheres) <= bound(c));
        prop_assert!(((p[0] + fast) - roots[1]).length() <= 1e-11 + bound(c));
    }

    /// Two spheres and a plane (a side wall or the floor).
    #[test]
    fn two_spheres_plane_residual(
        offset in prop::array::uniform3(-1e4f64..1e4),
        angles in prop::array::uniform4(0.0f64..std::f64::consts::TAU),
        rho in prop::array::uniform2(0.1f64..1.0),
        axis in 0usize..3,
    ) {
        let c = Point::from_array(offset);
        let (d1, d2) = (direction(angles[0], angles[1]), direction(angles[2], angles[3]));
        let (p1, p2) = (c - d1 * rho[0], c - d2 * rho[1]);
        prop_assume!((p2 - p1).length() > 1e-3 && (d1 - d2).length() > 1e-3);
        let roots = two_spheres_plane(p1, rho[0], p2, rho[1], axis, c[axis]).expect("a solution exists");
        for root in roots {
            prop_assert_eq!(root[axis], c[axis]);
            prop_assert!(residual(root, &[(p1, rho[0]), (p2, rho[1])]) <= bound(c), "{}", residual(root, &[(p1, rho[0]), (p2, rho[1])]));
        }
    }

    /// One sphere and two planes.
    #[test]
    fn sphere_two_planes_residual(
        offset in prop::array::uniform3(-1e4f64..1e4),
        angles in prop::array::uniform2(0.0f64..std::f64::consts::TAU),
        rho in 0.1f64..1.0,
        axes in (0usize..3, 1usize..3),
    ) {
        let c = Point::from_array(offset);
        let p = c - direction(angles[0], angles[1]) * rho;
        let (a, b) = (axes.0, (axes.0 + axes.1) % 3);
        let roots = sphere_two_planes(p, rho, a, c[a], b, c[b]).expect("a solution exists");
        for root in roots {
            prop_assert!(residual(root, &[(p, rho)]) <= bound(c));
        }
    }
}

#[test]
fn nearly_collinear_generators_have_no_tangent_sphere() {
    // Three generators one diameter apart, 0 to 1e-9 d off a line: exactly
    // collinear ones are refused by the collinearity guard (no division by
    // |a x b| = 0); the others have a huge circumcircle, so no sphere touches
    // all three. The answer is None, never NaN.
    for off in [0.0, 1e-9, 1e-12, 1e-15] {
        let p = [point(0.0, 0.0, 0.0), point(1.0, off, 0.0), point(2.0, 0.0, off)];
        assert!(three_spheres(p, [1.0; 3]).is_none(), "off {off}");
        let (a, b) = (p[1] - p[0], p[2] - p[0]);
        assert!(three_spheres_upper(1.0, a, a.dot(a), 0.5 * a.dot(a), b, b.dot(b), 0.5 * b.dot(b)).is_none());
    }
    // Coincident generators.
    assert!(three_spheres([Point::ZERO; 3], [1.0; 3]).is_none());
    assert!(two_spheres_plane(Point::ZERO, 1.0, Point::ZERO, 1.0, 0, 0.5).is_none());
}

#[test]
fn thin_but_solvable_triples_are_solved_in_the_limit() {
    // Three generators on a circle of radius 0.9 d, a tiny arc apart: the
    // triangle is nearly degenerate (its height is ~ 0.9 delta^2), yet a
    // tangent sphere exists (at height sqrt(1 - 0.81) above the circle).
    // The conditioning of the triangle worsens as 1/delta^2; measured, the
    // local-frame solve keeps the residual at the rounding level down to
    // delta = 1e-7, and the test holds it to 1e-12 d there.
    for delta in [1e-2f64, 1e-3, 1e-4, 1e-5, 1e-7] {
        let p = [0.0, delta, 2.0 * delta].map(|t: f64| point(0.9 * t.cos(), 0.9 * t.sin(), 0.0));
        let [lo, hi] = three_spheres(p, [1.0; 3]).expect("solvable");
        let bound = 1e-12;
        for root in [lo, hi] {
            let r = residual(root, &p.map(|q| (q, 1.0)));
            assert!(r <= bound, "delta {delta}: residual {r} > {bound}");
        }
        // The root itself moves with the rounding of the ill-conditioned
        // foot (error ~ eps / delta^2), while the equations stay satisfied.
        let height_error = (hi.z - 0.19f64.sqrt()).abs();
        assert!(height_error < (10.0 * Real::EPSILON / (delta * delta)).max(1e-12), "delta {delta}: height {}", hi.z);
    }
}

#[test]
fn fourth_sphere_on_the_circumscribed_circle() {
    // Four spheres of a square pocket: every triple gives the same point,
    // exactly on the circle through all four centres.
    let h = 0.5f64.sqrt();
    let p = [point(0.0, 0.0, 0.0), point(1.0, 0.0, 0.0), point(0.0, 1.0, 0.0), point(1.0, 1.0, 0.0)];
    let expected = point(0.5, 0.5, h);
    for (i, j, k) in [(0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3)] {
        let [_, top] = three_spheres([p[i], p[j], p[k]], [1.0; 3]).unwrap();
        assert!((top - expected).length() < 1e-15);
        let normals = [(top - p[i]), (top - p[j]), (top - p[k])];
        assert!(held_by_three(normals[0], normals[1], normals[2]), "triple {i}{j}{k} holds it (one force is 0)");
    }
    let all: Vec<Vector> = p.iter().map(|&q| expected - q).collect();
    assert!(is_held(&all));
}

#[test]
fn suspended_configurations_are_not_held() {
    // A sphere touching only spheres above it, and one balanced far outside its supports.
    assert!(!is_held(&[Vector::new(0.0, 0.0, -1.0)]));
    assert!(!is_held(&[Vector::new(0.6, 0.0, 0.8), Vector::new(0.8, 0.0, 0.6)]));
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let tilted = [Vector::new(0.6, 0.0, 0.8), Vector::new(0.5, 0.5, s), Vector::new(0.5, -0.5, s)];
    assert!(!is_held(&tilted), "all supports on one side: it rolls off");
}
