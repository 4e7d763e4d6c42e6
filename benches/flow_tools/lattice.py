"""The lattice nodes proppack uses, as a voxel image, and the windows and grids of the cases."""

from __future__ import annotations

from typing import Any, List, Sequence, Tuple

import numpy as np

from flow_tools.config import SC_SOLID_FRACTION, TARGET_VELOCITY, TAU


def node_coordinates(axis_kind: str, n: int, dx: float, window: Tuple[float, float]) -> np.ndarray:
    """Coordinates (in the pack) of the nodes along axis ``a`` that are tested against the spheres.

    Periodic and walled axes: ``(i + 1/2) dx`` (along walled axes, the
    lattice of halfway bounce-back, which lbmpy runs; interpolated walls
    centre the nodes between the faces instead); a mirrored axis: the first
    half ``lo + (i + 1/2) dx`` (the second half is its mirror image).
    """
    if axis_kind == "mirror":
        return window[0] + (np.arange(n // 2) + 0.5) * dx
    return (np.arange(n) + 0.5) * dx


def axis_kinds(pack: Any, flow_axis: int) -> List[str]:
    """What proppack's flow solver does along each axis (docs/flow.md, "Domains")."""
    kinds = []
    for a, letter in enumerate("xyz"):
        if letter in pack.periodic:
            kinds.append("periodic")
        elif a == flow_axis or a == 2:
            kinds.append("mirror")
        else:
            kinds.append("walls")
    return kinds


def node_image(pack: Any, flow_axis: int, nodes: Sequence[int], dx: float, window: Sequence[Sequence[float]]) -> np.ndarray:
    """Solid nodes (``True``) of proppack's lattice: a node is solid when its centre lies strictly inside a sphere.

    Rebuilt from the spheres with the rules of proppack's flow set-up (nodes at
    cell centres, periodic images along periodic axes, a mirrored window);
    the caller checks the count against the solver's ``fluid_nodes``.
    """
    kinds = axis_kinds(pack, flow_axis)
    coords = [node_coordinates(kinds[a], nodes[a], dx, tuple(window[a])) for a in range(3)]
    solid = np.zeros([len(c) for c in coords], dtype=bool)
    shifts = [(-1, 0, 1) if kinds[a] == "periodic" else (0,) for a in range(3)]
    box = pack.box
    for c, r in zip(pack.centers, pack.radii):
        for sx in shifts[0]:
            for sy in shifts[1]:
                for sz in shifts[2]:
                    cc = c + np.array([sx, sy, sz]) * np.array(box)
                    sl = []
                    for a in range(3):
                        lo, hi = np.searchsorted(coords[a], [cc[a] - r, cc[a] + r])
                        sl.append(slice(lo, hi))
                    if any(s.stop <= s.start for s in sl):
                        continue
                    x, y, z = (coords[a][sl[a]] - cc[a] for a in range(3))
                    inside = x[:, None, None] ** 2 + y[None, :, None] ** 2 + z[None, None, :] ** 2 < r * r
                    solid[sl[0], sl[1], sl[2]] |= inside
    for a in range(3):
        if kinds[a] == "mirror":
            solid = np.concatenate([solid, np.flip(solid, axis=a)], axis=a)
    return solid


def lattice_volume(pack: Any, flow_axis: int, nodes: Sequence[int], dx: float) -> float:
    """proppack's superficial-velocity volume in nodes: the box side over dx along walls, the node count otherwise."""
    kinds = axis_kinds(pack, flow_axis)
    return float(np.prod([pack.box[a] / dx if kinds[a] == "walls" else nodes[a] for a in range(3)]))


def lbmpy_domain(solid: np.ndarray, kinds: List[str]) -> np.ndarray:
    """The fully periodic lbmpy domain: one solid layer after each walled axis, whose periodic
    wrap puts halfway walls at both faces, as proppack's halfway walls."""
    for a, kind in enumerate(kinds):
        if kind == "walls":
            pad = [(0, 0)] * 3
            pad[a] = (0, 1)
            solid = np.pad(solid, pad, constant_values=True)
    return solid


def kozeny_carman_force(solid: np.ndarray, d_nodes: float) -> float:
    """Body force (lattice units) that gives a superficial velocity of about 1e-5 (proppack's rule)."""
    eps = 1.0 - float(solid.mean())
    nu = (TAU - 0.5) / 3.0
    k_guess = max(d_nodes * d_nodes * eps**3 / (180.0 * (1.0 - eps) ** 2), 1e-3)
    return TARGET_VELOCITY * nu / k_guess


def sc_grid(resolution: float) -> Tuple[int, float, float]:
    """proppack's lattice for the SC cell at ``resolution`` nodes per d: nodes per side, spacing, nodes per d."""
    import proppack

    cell = proppack.lattice("cubic", solid_fraction=SC_SOLID_FRACTION)
    d = 2.0 * float(cell.radii[0])
    side = cell.box[0]
    n = max(1, round(side / (d / resolution)))
    return n, side / n, d / (side / n)


def cell_window(pack: Any) -> List[List[float]]:
    return [[0.0, s] for s in pack.box]


def window_hi(pack: Any, a: int, d: float) -> float:
    """The high end of the bulk window along a mirrored axis: 2 d below the top of the pack (z) or the box end."""
    if a == 2:
        top = float(np.max(pack.centers[:, 2] + pack.radii))
        return min(top, pack.box[2]) - 2.0 * d
    return pack.box[a] - 2.0 * d
