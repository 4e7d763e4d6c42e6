"""How every tool's spheres are measured: exact sphere-box volumes, the bulk solid fraction, proppack's checker."""

from __future__ import annotations

import math
from typing import Any, Dict, Tuple

import numpy as np

from compare_tools.config import CONTACT_TOLERANCES, CORE_MARGIN_D


# ---------------------------------------------------------------------------
# Exact volume of a sphere inside an axis-aligned box
# ---------------------------------------------------------------------------


def _octant_volume(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Volume of the unit ball inside ``{x > a, y > b, z > c}`` for ``a, b, c >= 0``.

    Closed form: the slice at height z is a disk of radius rho = sqrt(1 - z^2)
    cut by the quadrant {x > a, y > b}, of area
    Q = rho^2/2 (acos(b/rho) - asin(a/rho)) - a sqrt(rho^2-a^2)/2 - b sqrt(rho^2-b^2)/2 + ab,
    integrated from z = c to zm = sqrt(1 - a^2 - b^2); the rho^2 acos/asin term
    is integrated by parts, which leaves arcsine and arctangent terms.
    Checked against nested adaptive quadrature (random boxes, error < 2e-14).
    """
    a, b, c = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (a, b, c)))
    out = np.zeros(a.shape)
    inside = a * a + b * b + c * c < 1.0
    if not inside.any():
        return out
    a, b, c = a[inside], b[inside], c[inside]
    zm = np.sqrt(np.maximum(1.0 - a * a - b * b, 0.0))

    # Antiderivatives in z. `root` is sqrt(1 - k^2 - z^2), passed in because at
    # z = zm it is exactly the other bound, where computing it would give
    # sqrt(roundoff) ~ 1e-8 instead of 0.
    def chord(k: np.ndarray, z: np.ndarray, root: np.ndarray) -> np.ndarray:
        # integral of sqrt(1 - k^2 - z^2) dz
        return 0.5 * (z * root + (1.0 - k * k) * np.arctan2(z, root))

    def j_term(k: np.ndarray, z: np.ndarray, root: np.ndarray) -> np.ndarray:
        # (k/3) integral of (z^2 - 2) / sqrt(s^2 - z^2) dz + (2/3) atan(k z / sqrt(s^2 - z^2)), s^2 = 1 - k^2
        s2 = 1.0 - k * k
        asn = np.arctan2(z, root)  # arcsin(z / s)
        i2 = 0.5 * (s2 * asn - z * root)
        return k / 3.0 * (i2 - 2.0 * asn) + 2.0 / 3.0 * np.arctan2(k * z, root)

    def p(z: np.ndarray) -> np.ndarray:
        return z - z**3 / 3.0  # antiderivative of rho^2 = 1 - z^2

    root_ac = np.sqrt(np.maximum(1.0 - a * a - c * c, 0.0))
    root_bc = np.sqrt(np.maximum(1.0 - b * b - c * c, 0.0))
    t_rect = a * b * (zm - c)
    t_a = -0.5 * a * (chord(a, zm, b) - chord(a, c, root_ac))
    t_b = -0.5 * b * (chord(b, zm, a) - chord(b, c, root_bc))
    rho_c = np.sqrt(1.0 - c * c)
    phi_c = np.arccos(np.clip(b / rho_c, -1.0, 1.0)) - np.arcsin(np.clip(a / rho_c, -1.0, 1.0))
    # phi(zm) = 0, except for a = b = 0 where phi = pi/2 at every height.
    phi_m = np.where((a == 0) & (b == 0), np.pi / 2, 0.0)
    t_arc = 0.5 * (
        p(zm) * phi_m
        - p(c) * phi_c
        + (j_term(a, zm, b) - j_term(a, c, root_ac))
        + (j_term(b, zm, a) - j_term(b, c, root_bc))
    )
    out[inside] = t_rect + t_a + t_b + t_arc
    return out


def _orthant_volume(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Volume of the unit ball inside ``{x > a, y > b, z > c}``, any signs.

    For a negative bound, 1{x > a} = 1 - 1{x > |a|} (the ball is symmetric),
    which expands the orthant into octant volumes of |a|, |b|, |c| with
    zeros for the unbounded axes (a half-space of an axis is 2 octants of it).
    """
    args = [np.asarray(v, dtype=float) for v in (a, b, c)]
    mags = [np.abs(v) for v in args]
    neg = [(v < 0).astype(float) for v in args]
    sign = [np.where(v < 0, -1.0, 1.0) for v in args]
    total = np.zeros(np.broadcast(*args).shape)
    for mask in range(8):
        used = [(mask >> axis) & 1 for axis in range(3)]
        coef = np.ones_like(total)
        parts = []
        for axis in range(3):
            if used[axis]:
                coef = coef * sign[axis]
                parts.append(mags[axis])
            else:
                coef = coef * neg[axis]
                parts.append(np.zeros_like(total))
        if not coef.any():
            continue
        total = total + coef * 2.0 ** (3 - sum(used)) * _octant_volume(*parts)
    return total


def sphere_box_volumes(centers: np.ndarray, radii: np.ndarray, lo: Any, hi: Any) -> np.ndarray:
    """Exact volume of each sphere inside the box ``[lo, hi]`` (inclusion-exclusion over its 8 corners)."""
    centers = np.asarray(centers, dtype=float).reshape(-1, 3)
    radii = np.asarray(radii, dtype=float).reshape(-1)
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    out = np.zeros(len(radii))
    r = radii[:, None]
    full = np.all((centers - r >= lo) & (centers + r <= hi), axis=1)
    out[full] = 4.0 / 3.0 * np.pi * radii[full] ** 3
    cut = np.all((centers + r > lo) & (centers - r < hi), axis=1) & ~full
    if cut.any():
        c, rr = centers[cut], radii[cut]
        bounds = (np.clip((lo - c) / rr[:, None], -1.0, 1.0), np.clip((hi - c) / rr[:, None], -1.0, 1.0))
        v = np.zeros(len(rr))
        for ix in (0, 1):
            for iy in (0, 1):
                for iz in (0, 1):
                    s = -1.0 if (ix + iy + iz) % 2 else 1.0
                    v += s * _orthant_volume(bounds[ix][:, 0], bounds[iy][:, 1], bounds[iz][:, 2])
        out[cut] = v * rr**3
    return out


def core_region(
    box: Tuple[float, float, float], centers: np.ndarray, radii: np.ndarray
) -> Tuple[np.ndarray, np.ndarray]:
    """The bulk region: 2 d from the side walls and the floor, and 2 d below the top of the pack (max z + r)."""
    d = 2.0 * float(np.max(radii))
    m = CORE_MARGIN_D * d
    top = float(np.max(centers[:, 2] + radii))
    return np.array([m, m, m]), np.array([box[0] - m, box[1] - m, top - m])


def bulk_solid_fraction(box: Tuple[float, float, float], centers: np.ndarray, radii: np.ndarray) -> Dict[str, Any]:
    """Exact solid fraction of the core region (the same code for every tool's spheres)."""
    lo, hi = core_region(box, centers, radii)
    if np.any(hi <= lo):
        return {
            "bulk_solid_fraction": None,
            "region_mm": [lo.tolist(), hi.tolist()],
            "note": "pack too thin for a core",
        }
    vol = sphere_box_volumes(centers, radii, lo, hi)
    return {
        "bulk_solid_fraction": float(vol.sum() / np.prod(hi - lo)),
        "region_mm": [lo.tolist(), hi.tolist()],
        "top_of_pack_mm": float(np.max(centers[:, 2] + radii)),
    }


def self_test_volumes() -> None:
    """Cheap exact checks of the volume code (caps, octant, a partition of the ball); raises on failure."""
    one = np.ones(1)
    origin = np.zeros((1, 3))
    big = 10.0
    for h in (0.1, 0.7, 1.0, 1.6):
        cap = math.pi * h * h * (3 - h) / 3
        got = sphere_box_volumes(origin, one, [1 - h, -big, -big], [big, big, big])[0]
        assert abs(got - cap) < 1e-13, (h, got, cap)
    got = sphere_box_volumes(origin, one, [0, 0, 0], [big, big, big])[0]
    assert abs(got - math.pi / 6) < 1e-14
    rng = np.random.default_rng(8)
    cuts = [np.sort(np.r_[-2.0, rng.uniform(-1, 1, 3), 2.0]) for _ in range(3)]
    total = 0.0
    for i in range(4):
        for j in range(4):
            for k in range(4):
                total += sphere_box_volumes(
                    origin, one, [cuts[0][i], cuts[1][j], cuts[2][k]], [cuts[0][i + 1], cuts[1][j + 1], cuts[2][k + 1]]
                )[0]
    assert abs(total - 4 * math.pi / 3) < 1e-12, total


# ---------------------------------------------------------------------------
# Checks shared by every tool that gives coordinates
# ---------------------------------------------------------------------------


def check_spheres(
    box: Tuple[float, float, float],
    centers: np.ndarray,
    radii: np.ndarray,
    tolerances: Tuple[float, ...] = CONTACT_TOLERANCES,
) -> Dict[str, Any]:
    """proppack's checker on another tool's spheres, at each contact tolerance, plus the bulk fraction."""
    import proppack

    pack = proppack.Packing.from_arrays(centers, radii, box)
    out: Dict[str, Any] = {"checker": {}}
    for tol in tolerances:
        rep = pack.inspect(contact_tolerance=tol, max_listed=0)
        out["checker"][f"{tol:g}"] = {k: v for k, v in rep.items() if k != "violations"}
    out.update(bulk_solid_fraction(box, centers, radii))
    return out
