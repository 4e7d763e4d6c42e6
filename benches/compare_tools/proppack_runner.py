"""proppack's timed runs (through its Python package) on a scene."""

from __future__ import annotations

import statistics
import time
from typing import Any, Dict

from compare_tools.config import CONTACT_TOLERANCES, DIAMETER_MM
from compare_tools.measure import bulk_solid_fraction


def _proppack_kwargs(scene: Dict[str, Any]) -> Dict[str, Any]:
    width, height, length = scene["box_mm"]
    return dict(width=width, height=height, length=length, diameter=DIAMETER_MM, seed=1, max_particles=scene["count"])


def time_proppack(res: Dict[str, Any], scene: Dict[str, Any], runs: int) -> Any:
    """One batch of timed runs, added to ``res``; the medians are over every batch of the scene.

    Batches run before and after each other tool, so that proppack's median spans the same
    stretch of time (and of load from other jobs on the machine) as the runs it is compared with.
    """
    import proppack

    kwargs = _proppack_kwargs(scene)
    pack = None
    for _ in range(runs):
        c0, t0 = time.process_time(), time.perf_counter()
        pack = proppack.simulate(**kwargs)
        res["wall_s"].append(time.perf_counter() - t0)
        res["cpu_s"].append(time.process_time() - c0)
        res["core_s"].append(float(pack.summary["elapsed_seconds"]))
    res["batches"] = res.get("batches", 0) + 1
    res["runs"] = len(res["wall_s"])
    res["median_wall_s"] = statistics.median(res["wall_s"])
    res["median_cpu_s"] = statistics.median(res["cpu_s"])
    res["median_core_s"] = statistics.median(res["core_s"])
    return pack


def run_proppack(scene: Dict[str, Any], runs: int) -> Dict[str, Any]:
    import proppack

    kwargs = _proppack_kwargs(scene)
    proppack.simulate(**kwargs)  # warm-up (page faults, allocator)
    res: Dict[str, Any] = {"tool": "proppack", "version": proppack.__version__, "wall_s": [], "cpu_s": [], "core_s": []}
    pack = time_proppack(res, scene, runs)
    rep = pack.inspect(max_listed=0)
    res.update(
        {
            "spheres": pack.n,
            "stop": pack.stop,
            "box_solid_fraction": pack.solid_fraction,
            "checker": {"default": {k: v for k, v in rep.items() if k != "violations"}},
            "call": f"proppack.simulate({', '.join(f'{k}={v!r}' for k, v in kwargs.items())})",
        }
    )
    for tol in CONTACT_TOLERANCES:
        r2 = pack.inspect(contact_tolerance=tol, max_listed=0)
        res["checker"][f"{tol:g}"] = {k: v for k, v in r2.items() if k != "violations"}
    res.update(bulk_solid_fraction(pack.box, pack.centers, pack.radii))
    return res
