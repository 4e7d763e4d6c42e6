"""proppack's permeability runs, as report rows."""

from __future__ import annotations

import time
from typing import Any, Dict

import numpy as np

from flow_tools.config import TAU


def run_proppack(pack: Any, axis: int, resolution: float, boundary: str, threads: int) -> Dict[str, Any]:
    import proppack

    t0 = time.perf_counter()
    res = proppack.permeability(
        pack, axis="xyz"[axis], resolution=resolution, boundary=boundary, tau=TAU, threads=threads
    )
    wall = time.perf_counter() - t0
    d = 2.0 * float(np.max(pack.radii))
    out = {
        "tool": "proppack",
        "boundary": boundary,
        "requested_resolution": resolution,
        "resolution": res.resolution,
        "nodes": list(res.nodes),
        "spacing": res.spacing,
        "window": [list(w) for w in res.window],
        # Every fluid node of the image, those left out as closed pockets included.
        "fluid_nodes": res.fluid_nodes + res.closed_nodes,
        "converged": res.converged,
        "status": res.status,
        "k_d2": (res.k if res.k is not None else res.k_last) / d**2,
        "steps": res.steps,
        "wall_s": wall,
        "core_s": res.seconds,
        "mlups": res.mlups,
        "threads": threads,
        "call": f"proppack.permeability(pack, axis={'xyz'[axis]!r}, resolution={resolution:g}, "
        f"boundary={boundary!r}, threads={threads})",
    }
    print(
        f"  proppack {boundary:12s} res {res.resolution:6.2f}: k/d^2 {out['k_d2']:.5e}, {res.steps} steps, "
        f"{wall:.2f} s",
        flush=True,
    )
    return out
