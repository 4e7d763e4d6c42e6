"""lbmpy: the worker that runs in its venv, the slit check, its jobs and its report rows."""

from __future__ import annotations

import json
import math
import time
from pathlib import Path
from typing import Any, Dict, List, Tuple

import numpy as np

from flow_tools import config
from flow_tools.config import CALM_CHECKS, CHECK_EVERY, CHECK_TOLERANCE, TARGET_VELOCITY, TAU
from flow_tools.lattice import kozeny_carman_force, lbmpy_domain


def lbmpy_worker(spec_path: str) -> None:
    """Runs inside the lbmpy venv: each job is a fully periodic domain with NoSlip cells, driven by a body force."""
    import lbmpy
    import pystencils
    from lbmpy import ForceModel, LatticeBoltzmannStep, LBMConfig, LBStencil, Method, Stencil
    from lbmpy.boundaries import NoSlip
    from lbmpy.relaxationrates import relaxation_rate_from_magic_number
    from pystencils import CreateKernelConfig, Target

    spec = json.loads(Path(spec_path).read_text())
    out = []
    for job in spec["jobs"]:
        solid = np.load(job["image"])
        shape = solid.shape
        axis, g, tau = job["axis"], job["force"], job["tau"]
        omega = 1.0 / tau
        force = [0.0, 0.0, 0.0]
        force[axis] = g
        t0 = time.perf_counter()
        config = LBMConfig(
            stencil=LBStencil(Stencil.D3Q19),
            method=Method.TRT,
            # [even (viscosity), odd]: the odd rate from the magic parameter Lambda = 3/16
            relaxation_rates=[omega, relaxation_rate_from_magic_number(omega, 3.0 / 16.0)],
            force_model=ForceModel.GUO,
            force=tuple(force),
            # proppack's kernel is compressible: u = (sum c f + F/2) / rho, rho in the equilibrium
            compressible=True,
        )
        kernel_config = CreateKernelConfig(target=Target.CPU)
        kernel_config.cpu.openmp.enable = True  # threads: OMP_NUM_THREADS
        step = LatticeBoltzmannStep(
            domain_size=shape, periodicity=(True, True, True), lbm_config=config, config=kernel_config
        )

        def mask(x: np.ndarray, y: np.ndarray, z: np.ndarray) -> np.ndarray:
            # x, y, z are cell midpoints (i + 1/2), ghost layers included: wrap them (periodic).
            idx = [np.floor(v).astype(int) % n for v, n in zip((x, y, z), shape)]
            return solid[idx[0], idx[1], idx[2]]

        step.boundary_handling.set_boundary(NoSlip(), mask_callback=mask)
        setup = time.perf_counter() - t0
        fluid = ~solid
        nu = (tau - 0.5) / 3.0

        def flow() -> float:
            # The getter runs on the stored (post-collision) populations, whose momentum is
            # rho u + F/2, and returns (that + F/2) / rho: the velocity is its value minus
            # F / rho (the slit check shows this is exact).
            u = step.velocity[:, :, :, axis].data
            rho = step.density[:, :, :].data
            return float((u - g / rho)[fluid].sum())

        def two_step_flow() -> float:
            # The mean of two consecutive steps: a fluid node whose every link with a component
            # along the flow ends in a wall keeps an undamped period-2 oscillation of its flow
            # component (bounce-back reverses it each step, the force adds F), whose mean is zero.
            step.run(job["every"] - 1)
            first = flow()
            step.run(1)
            return 0.5 * (first + flow())

        # Converged at `tolerance` (the row, timed as proppack is) and, when asked, at the
        # tighter `check_tolerance` of the same-voxel check, in the same run.
        wanted = [key for key in ("tolerance", "check_tolerance") if job.get(key)]
        calm = dict.fromkeys(wanted, 0)
        found: Dict[str, Tuple[float, int, float]] = {}
        t1 = time.perf_counter()
        previous, steps = 0.0, 0
        last = (0.0, 0, 0.0)  # (summed flow, steps, loop seconds) of the last look
        while steps < job["max_steps"] and len(found) < len(wanted):
            total = two_step_flow()
            steps += job["every"]
            last = (total, steps, time.perf_counter() - t1)
            if not math.isfinite(total):
                break
            residual = 1.0 if total == 0.0 else abs((total - previous) / total)
            previous = total
            for key in wanted:
                if key not in found:
                    calm[key] = calm[key] + 1 if residual < job[key] else 0
                    if calm[key] >= job["calm"]:
                        found[key] = last
        total, steps, loop = found.get("tolerance", last)
        k = nu * total / job["volume"] / g
        check = {}
        if "check_tolerance" in wanted:
            check_total, check_steps, _ = found.get("check_tolerance", last)
            check = {
                "k_check_lattice": nu * check_total / job["volume"] / g,
                "converged_check": "check_tolerance" in found,
                "steps_check": check_steps,
            }
        out.append(
            {
                "name": job["name"],
                "k_lattice": k,
                "converged": "tolerance" in found,
                "steps": steps,
                "setup_s": setup,
                "loop_s": loop,
                "wall_s": setup + loop,
                "cells": int(solid.size),
                "fluid_cells": int(fluid.sum()),
                "mlups_all_cells": solid.size * steps / max(loop, 1e-9) / 1e6,
                "lbmpy": lbmpy.__version__,
                "pystencils": pystencils.__version__,
                **check,
            }
        )
        print(f"  lbmpy {job['name']}: k {k:.6e} (lattice), {steps} steps, {setup:.1f} + {loop:.1f} s", flush=True)
    Path(spec_path.replace(".json", "-out.json")).write_text(json.dumps(out))


def slit_job(workdir: Path, gap: int = 8) -> Dict[str, Any]:
    """An empty slit of ``gap`` nodes between two halfway walls, flow along z.

    Exact for halfway bounce-back with TRT at Lambda = 3/16: the nodal velocities are the parabola,
    so the node-averaged k is gap^2/12 + 1/24 (the midpoint rule of the continuous gap^2/12)."""
    solid = np.zeros((gap + 1, 2, 2), dtype=bool)
    solid[gap] = True
    path = workdir / "slit.npy"
    np.save(path, solid)
    nu = (TAU - 0.5) / 3.0
    g = TARGET_VELOCITY * nu / (gap * gap / 12.0)
    return {
        "name": f"slit-{gap}",
        "image": str(path),
        "axis": 2,
        "force": g,
        "tau": TAU,
        "tolerance": CHECK_TOLERANCE,
        "every": CHECK_EVERY,
        "calm": CALM_CHECKS,
        "max_steps": 20_000,
        "volume": float(gap * 2 * 2),
        "exact": gap * gap / 12.0 + 1.0 / 24.0,
    }


def lbmpy_job(name: str, solid: np.ndarray, kinds: List[str], axis: int, volume: float, d_nodes: float, workdir: Path):
    domain = lbmpy_domain(solid, kinds)
    path = workdir / f"lbmpy-{name}.npy"
    np.save(path, domain)
    return {
        "name": name,
        "image": str(path),
        "axis": axis,
        "force": kozeny_carman_force(solid, d_nodes),
        "tau": TAU,
        "tolerance": config.TOLERANCE,  # set by main() from proppack.FLOW_DEFAULTS
        "every": CHECK_EVERY,
        "calm": CALM_CHECKS,
        "max_steps": config.MAX_STEPS,
        "volume": volume,
    }


def lbmpy_row(job: Dict[str, Any], res: Dict[str, Any], threads: int) -> Dict[str, Any]:
    """The report row of one lbmpy run (k/d^2 from the lattice k and the nodes per d)."""
    row = {
        "tool": "lbmpy",
        "boundary": "halfway (NoSlip)",
        "requested_resolution": job["requested_resolution"],
        "resolution": job["resolution"],
        "nodes": job["nodes"],
        "k_d2": res["k_lattice"] / job["resolution"] ** 2,
        **{k: res[k] for k in ("converged", "steps", "setup_s", "loop_s", "wall_s", "mlups_all_cells")},
        "threads": threads,
    }
    if "k_check_lattice" in res:
        if not res["converged_check"]:
            raise RuntimeError(f"lbmpy {job['name']}: not converged to {CHECK_TOLERANCE:g} ({res['steps_check']} steps)")
        row["k_check_d2"] = res["k_check_lattice"] / job["resolution"] ** 2
        row["steps_check"] = res["steps_check"]
    return row
