#!/usr/bin/env python3
"""Flow benchmark: proppack's permeability solver against lbmpy and PoreSpy snow2 + OpenPNM.

Runs, on the same voxels and in one process run, so that every ratio is
measured at the same moment on the same machine:

1. proppack (``proppack.permeability``: D3Q19 TRT lattice Boltzmann,
   interpolated walls by default, and halfway bounce-back on the voxels);
2. lbmpy 2.0 (its own venv, installed by this script): D3Q19 TRT with the
   magic parameter 3/16, halfway bounce-back (``NoSlip``) on exactly the
   voxels proppack's halfway run uses, Guo forcing along the flow axis,
   compressible (as proppack's kernel), periodic boundaries, the same tau
   and convergence rule, the flow as the mean of two consecutive steps,
   generated C kernels on the CPU (OpenMP target, ``--threads`` threads);
3. PoreSpy 3.2 ``snow2`` network extraction + OpenPNM 3.6 ``StokesFlow``
   (its own venv) on the pore space of the same voxel images.

Cases: (a) the simple cubic array at solid fraction c = 0.216, against Zick &
Homsy (1982, J. Fluid Mech. 115, 13-26, Table 2: K = 7.442, k/d^2 =
1/(18 c K)); (b) a random proppack pack, 6 x 6 x 10 d, one size, seed 1,
flow along z through the bulk window (mirrored), against the finest run.

Usage::

    python benches/flow_compare.py            # the full benchmark -> benches/results/flow_compare.{md,json}
    python benches/flow_compare.py --smoke    # the lbmpy slit check and tiny cases, every tool
    python benches/flow_compare.py --render benches/results/flow_compare.json

Run it with a Python that has proppack installed (``pip install .``). Only
the standard library, numpy and proppack are imported here; lbmpy and
PoreSpy/OpenPNM run in child processes of their own venvs (this same file,
``--lbmpy-worker`` / ``--pnm-worker``), created under ``target/bench-venvs``
on first use.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
VENVS = Path(os.environ.get("PROPPACK_BENCH_VENVS") or REPO / "target" / "bench-venvs")
# Pinned to the versions that install on Python 3.11 (measured with these).
LBMPY_REQUIREMENTS = ["lbmpy==2.0", "pystencils==2.0", "sympy==1.14.0", "numpy>=1.24,<3"]
PNM_REQUIREMENTS = ["porespy==3.2.0", "openpnm==3.6.4"]

# Case (a): Zick & Homsy (1982), Table 2, simple cubic array.
SC_SOLID_FRACTION = 0.216
SC_DRAG_K = 7.442
# Case (b): the random pack.
RANDOM_PACK = dict(width=6.0, height=6.0, length=10.0, diameter=1.0, seed=1)
RANDOM_AXIS = 2  # z, the deposition axis: the window is mirrored

# The solver settings every LBM run shares: proppack's defaults for the tolerance and max_steps
# (main() reads them from proppack.FLOW_DEFAULTS, so that lbmpy converges by proppack's own rule),
# and tau = 1 for both tools (proppack's default chooses tau from the geometry; here both run the
# same collision).
TAU = 1.0
TOLERANCE = 1e-5
CHECK_EVERY = 50  # steps between two measurements of the mean flow
CALM_CHECKS = 3  # converged after this many measurements in a row below the tolerance
MAX_STEPS = 200_000
TARGET_VELOCITY = 1e-5  # superficial velocity (lattice units) the force aims at
ACCURACY_GOAL = 0.01  # "time to 1 %"
SPEED_GOAL = 10.0  # proppack's time to 1 % at least 10x shorter than lbmpy's


# The same-voxel check (lbmpy against proppack's halfway walls): both runs converge to this
# tolerance, and must then agree to SAME_VOXEL_LIMIT (measured: 2e-9 on the smoke random pack).
CHECK_TOLERANCE = 1e-10
SAME_VOXEL_LIMIT = 1e-7


def halfway_twin(pack: Any, axis: int, resolution: float, threads: int, image: np.ndarray) -> Dict[str, Any]:
    """proppack's halfway walls for the same-voxel check, converged to ``CHECK_TOLERANCE``.

    Checks proppack's lattice against ``image`` (the voxels lbmpy gets) cell by cell: a solid node
    is one whose velocity (``velocity=True``) is exactly zero, and so is a node of a closed pocket,
    which proppack leaves out (their count must be the result's ``closed_nodes``). ``k_d2`` is the mean of ``k`` at the
    converged step and one step later (a second run, which follows the same trajectory bit for bit,
    stopped one step after it), as lbmpy's: a fluid node whose every link with a component along
    the flow ends in a wall keeps an undamped period-2 oscillation of its flow component, whose
    mean is zero.
    ``reported_vs_mean`` is how far proppack's own ``k`` (a single step) lies from that mean.
    """
    import proppack

    common = dict(axis="xyz"[axis], resolution=resolution, boundary="halfway", tau=TAU, threads=threads)
    last = proppack.permeability(pack, tolerance=CHECK_TOLERANCE, velocity=True, **common)
    if not last.converged:
        raise RuntimeError(f"proppack halfway at {resolution:g} nodes per d: {last.status} at {CHECK_TOLERANCE:g}")
    lattice = np.all(np.asarray(last.velocity) == 0.0, axis=-1)
    if lattice.shape != image.shape:
        raise RuntimeError(f"node image {image.shape} and proppack's lattice {lattice.shape} differ in shape")
    # proppack leaves closed pockets out of the run (their fluid is at rest,
    # velocity zero); lbmpy runs them, and they carry no flow there either.
    pockets = lattice & ~image
    solid_only_in_proppack = int(pockets.sum())
    fluid_only_in_proppack = int((~lattice & image).sum())
    if fluid_only_in_proppack or solid_only_in_proppack != last.closed_nodes:
        raise RuntimeError(
            f"node image {image.shape} and proppack's lattice: {fluid_only_in_proppack} cells fluid only in "
            f"proppack, {solid_only_in_proppack} at rest only in proppack against {last.closed_nodes} in closed pockets"
        )
    # A tolerance no sum meets: the run stops at the step cap, one step after `last`.
    after = proppack.permeability(pack, tolerance=1e-300, max_steps=last.steps + 1, **common)
    if after.steps != last.steps + 1:
        raise RuntimeError(f"proppack's second halfway run stopped at step {after.steps}, not {last.steps + 1}")
    d2 = (2.0 * float(np.max(pack.radii))) ** 2
    mean = 0.5 * (last.k_last + after.k_last)
    twin = {
        "tolerance": CHECK_TOLERANCE,
        "steps": last.steps,
        "k_d2": mean / d2,
        "reported_vs_mean": last.k_last / mean - 1.0,
        "cells_compared": int(image.size),
        "closed_nodes": int(last.closed_nodes),
    }
    return twin, pockets


def same_voxel_checks(rows: Dict[str, List[Dict[str, Any]]], label: Any) -> List[str]:
    """lbmpy against proppack's halfway walls on the same lattice, both converged to
    ``CHECK_TOLERANCE``: records ``vs_lbmpy`` on each proppack row that has an lbmpy twin
    and returns one line per pair."""
    lines = []
    for pp in rows["proppack halfway"]:
        twin = pp.get("twin")
        for lb in rows["lbmpy"]:
            if twin and lb["nodes"] == pp["nodes"] and "k_check_d2" in lb:
                diff = lb["k_check_d2"] / twin["k_d2"] - 1.0
                pp["vs_lbmpy"] = diff
                lines.append(
                    f"{label(pp['nodes'])}: lbmpy / proppack halfway - 1 = {diff:+.2e} (both the mean of two "
                    f"consecutive steps, converged to {CHECK_TOLERANCE:g}; the lattices equal cell by cell); "
                    f"proppack's reported k is {twin['reported_vs_mean']:+.2e} off that mean"
                )
    return lines


def attach_twins(
    pack: Any,
    axis: int,
    rows: Dict[str, List[Dict[str, Any]]],
    jobs: List[Dict[str, Any]],
    images: Dict,
    threads: int,
    kinds: List[str],
) -> None:
    """For each proppack halfway row with an lbmpy job on the same lattice: the converged
    twin run (``halfway_twin``) on the row, and the check tolerance on the job. Closed pockets,
    which proppack leaves out, become solid in that job's image, so that both codes run the same
    fluid nodes (a pocket's fluid is at rest, up to a small spurious flow in lbmpy's run: +4.4e-7 of
    k on the smoke pack, with 104 pocket nodes of 688)."""
    for pp in rows["proppack halfway"]:
        for job in jobs:
            if job["nodes"] == pp["nodes"]:
                image = images[tuple(job["nodes"])]
                pp["twin"], pockets = halfway_twin(pack, axis, pp["requested_resolution"], threads, image)
                job["check_tolerance"] = CHECK_TOLERANCE
                if pockets.any():
                    np.save(job["image"], lbmpy_domain(image | pockets, kinds))
                    job["closed_pockets_solid"] = int(pockets.sum())


def zick_homsy_k() -> float:
    """k/d^2 of the simple cubic array at c = 0.216 from the published drag."""
    return 1.0 / (18.0 * SC_SOLID_FRACTION * SC_DRAG_K)


# ---------------------------------------------------------------------------
# Machine, load, venvs
# ---------------------------------------------------------------------------


def load_average() -> List[float]:
    return [round(x, 2) for x in os.getloadavg()]


def machine_description() -> Dict[str, Any]:
    """The machine, as the packing benchmark records it (its `compare.py` lies beside this script)."""
    from compare import machine_description as describe

    return describe()


def thread_env(threads: int) -> Dict[str, str]:
    env = dict(os.environ)
    for var in ("OMP_NUM_THREADS", "NUMBA_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        env[var] = str(threads)
    return env


def ensure_venv(name: str, requirements: List[str], probe: str, install: bool) -> Optional[Path]:
    """The python of ``target/bench-venvs/NAME`` with ``probe`` importable, created when allowed."""
    venv = VENVS / name
    py = venv / "bin" / "python"
    if py.exists() and subprocess.run([str(py), "-c", f"import {probe}"], capture_output=True).returncode == 0:
        return py
    if not install:
        return None
    print(f"  installing {' '.join(requirements)} into {venv}", flush=True)
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    subprocess.run([str(py), "-m", "pip", "install", "-q", *requirements], check=True)
    return py


def venv_versions(py: Path, modules: Sequence[str]) -> Dict[str, str]:
    code = "import importlib; " + "; ".join(f"print(importlib.import_module('{m}').__version__)" for m in modules)
    out = subprocess.run([str(py), "-c", code], capture_output=True, text=True, check=True).stdout.split()
    return dict(zip(modules, out))


def run_worker(py: Path, flag: str, jobs: List[Dict[str, Any]], workdir: Path, tag: str, threads: int) -> List[Any]:
    spec = workdir / f"{tag}.json"
    spec.write_text(json.dumps({"jobs": jobs}))
    proc = subprocess.run(
        [str(py), str(Path(__file__).resolve()), flag, str(spec)], env=thread_env(threads), capture_output=True, text=True
    )
    if proc.returncode != 0:
        raise RuntimeError(f"{flag} failed ({proc.returncode}):\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
    return json.loads((workdir / f"{tag}-out.json").read_text())


# ---------------------------------------------------------------------------
# The lattice nodes proppack uses, as a voxel image
# ---------------------------------------------------------------------------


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


# ---------------------------------------------------------------------------
# proppack
# ---------------------------------------------------------------------------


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


# ---------------------------------------------------------------------------
# lbmpy (child process in its own venv)
# ---------------------------------------------------------------------------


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
        "tolerance": TOLERANCE,
        "every": CHECK_EVERY,
        "calm": CALM_CHECKS,
        "max_steps": MAX_STEPS,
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


# ---------------------------------------------------------------------------
# PoreSpy snow2 + OpenPNM StokesFlow (child process in its own venv)
# ---------------------------------------------------------------------------


def pnm_worker(spec_path: str) -> None:
    """Runs inside the PoreSpy venv: snow2 on the pore space, then Stokes flow between two opposite faces."""
    import openpnm as op
    import porespy as ps

    ps.settings.ncores = 1
    ps.settings.tqdm["disable"] = True
    op.visualization.set_mpl_style = lambda *a, **k: None
    import logging

    logging.getLogger("openpnm").setLevel(logging.ERROR)
    spec = json.loads(Path(spec_path).read_text())
    out = []
    # The first snow2 call compiles numba code: time it apart.
    t0 = time.perf_counter()
    warm = np.ones((12, 12, 12), dtype=bool)
    warm[3:9, 3:9, 3:9] = False
    ps.networks.snow2(warm, voxel_size=1.0)
    warmup = time.perf_counter() - t0
    for job in spec["jobs"]:
        pore = ~np.load(job["image"])
        h, axis = job["voxel"], job["axis"]
        t0 = time.perf_counter()
        snow = ps.networks.snow2(pore, voxel_size=h)
        t1 = time.perf_counter()
        pn = op.io.network_from_porespy(snow.network)
        # Pores outside the largest cluster carry no flow and make the linear system singular.
        disconnected = op.utils.check_network_health(pn)["disconnected_pores"]
        if disconnected:
            op.topotools.trim(network=pn, pores=disconnected)
        # Sizes from the image (the usual choice for extracted networks): inscribed diameters.
        pn["pore.diameter"] = pn["pore.inscribed_diameter"].copy()
        pn["throat.diameter"] = pn["throat.inscribed_diameter"].copy()
        conns = pn["throat.conns"]
        # snow2's boundary pores are thin slabs, narrower than the throats that join them to the
        # image; spheres_and_cylinders needs pores wider than their throats, so each boundary pore
        # takes 1.02x its widest throat (boundary pores stand for the reservoirs).
        boundary = pn["pore.boundary"]
        widest = np.zeros(pn.Np)
        np.maximum.at(widest, conns[:, 0], pn["throat.diameter"])
        np.maximum.at(widest, conns[:, 1], pn["throat.diameter"])
        dp = pn["pore.diameter"]
        dp[boundary] = np.maximum(dp[boundary], 1.02 * widest[boundary])
        # In a dense random pack an extracted pore's inscribed sphere can reach past the centre of a
        # neighbour it joins, which spheres_and_cylinders cannot measure ("The pores overlap too
        # much"): such a pore's radius is narrowed to 0.99 of the distance to its nearest neighbour.
        coords = pn["pore.coords"]
        spacing = np.linalg.norm(coords[conns[:, 0]] - coords[conns[:, 1]], axis=1)
        nearest = np.full(pn.Np, np.inf)
        np.minimum.at(nearest, conns[:, 0], spacing)
        np.minimum.at(nearest, conns[:, 1], spacing)
        pores_narrowed = int((dp > 1.98 * nearest).sum())
        dp = np.minimum(dp, 1.98 * nearest)
        pn["pore.diameter"] = dp
        # Inside the image a throat wider than a pore it joins is narrowed to 0.99 of that pore.
        limit = 0.99 * np.minimum(dp[conns[:, 0]], dp[conns[:, 1]])
        clipped = int((pn["throat.diameter"] > limit).sum())
        pn["throat.diameter"] = np.minimum(pn["throat.diameter"], limit)
        geometry = dict(op.models.collections.geometry.spheres_and_cylinders)
        for key in ("pore.seed", "pore.max_size", "pore.diameter", "throat.max_size", "throat.diameter"):
            geometry.pop(key)
        pn.add_model_collection(geometry)
        pn.regenerate_models()
        fluid = op.phase.Phase(network=pn)
        fluid["pore.viscosity"] = 1.0
        fluid.add_model(
            propname="throat.hydraulic_conductance", model=op.models.physics.hydraulic_conductance.generic_hydraulic
        )
        fluid.regenerate_models()
        face = "xyz"[axis]
        inlet, outlet = pn.pores(f"{face}min"), pn.pores(f"{face}max")
        if len(inlet) == 0 or len(outlet) == 0:
            raise RuntimeError(f"{job['name']}: the extracted network does not span the image along {face}")
        flow = op.algorithms.StokesFlow(network=pn, phase=fluid)
        flow.set_value_BC(pores=inlet, values=1.0)
        flow.set_value_BC(pores=outlet, values=0.0)
        flow.run()
        rate = abs(float(flow.rate(pores=inlet, mode="group")[0]))
        t2 = time.perf_counter()
        shape = pore.shape
        length = shape[axis] * h
        area = float(np.prod([shape[a] * h for a in range(3) if a != axis]))
        k = rate * 1.0 * length / (area * 1.0)  # Darcy: Q mu L / (A dP), mu = dP = 1
        out.append(
            {
                "name": job["name"],
                "k": k,
                "pores": int(pn.Np),
                "throats": int(pn.Nt),
                "boundary_pores": int(boundary.sum()),
                "trimmed_pores": len(disconnected),
                "throats_narrowed": clipped,
                "pores_narrowed": pores_narrowed,
                "snow2_s": t1 - t0,
                "openpnm_s": t2 - t1,
                "wall_s": t2 - t0,
                "numba_warmup_s": warmup,
                "porespy": ps.__version__,
                "openpnm": op.__version__,
            }
        )
        print(f"  PoreSpy+OpenPNM {job['name']}: k {k:.5e}, {pn.Np} pores, {t2 - t0:.1f} s", flush=True)
    Path(spec_path.replace(".json", "-out.json")).write_text(json.dumps(out))


def pnm_job(name: str, solid: np.ndarray, voxel: float, axis: int, workdir: Path) -> Dict[str, Any]:
    path = workdir / f"pnm-{name}.npy"
    np.save(path, solid)
    return {"name": name, "image": str(path), "voxel": voxel, "axis": axis}


# ---------------------------------------------------------------------------
# The cases
# ---------------------------------------------------------------------------


def sc_grid(resolution: float) -> Tuple[int, float, float]:
    """proppack's lattice for the SC cell at ``resolution`` nodes per d: nodes per side, spacing, nodes per d."""
    import proppack

    cell = proppack.lattice("cubic", solid_fraction=SC_SOLID_FRACTION)
    d = 2.0 * float(cell.radii[0])
    side = cell.box[0]
    n = max(1, round(side / (d / resolution)))
    return n, side / n, d / (side / n)


def case_sc(args: argparse.Namespace, tools: Dict[str, Optional[Path]], workdir: Path) -> Dict[str, Any]:
    import proppack

    cell = proppack.lattice("cubic", solid_fraction=SC_SOLID_FRACTION)
    d = 2.0 * float(cell.radii[0])
    print(f"case SC c = {SC_SOLID_FRACTION}: d = {d:.6f} (cell side 1), reference k/d^2 = {zick_homsy_k():.6e}", flush=True)
    rows: Dict[str, List[Dict[str, Any]]] = {"proppack interpolated": [], "proppack halfway": [], "lbmpy": [], "pnm": []}
    checks: List[str] = []
    res_pp = args.sc_res_proppack
    for r in res_pp:
        rows["proppack interpolated"].append(run_proppack(cell, 2, r, "interpolated", args.threads))
    for r in args.sc_res_halfway:
        rows["proppack halfway"].append(run_proppack(cell, 2, r, "halfway", args.threads))
    # lbmpy on proppack's nodes at each resolution.
    kinds = axis_kinds(cell, 2)
    jobs = []
    images = {}
    for r in args.sc_res_lbmpy:
        n, dx, d_nodes = sc_grid(r)
        solid = node_image(cell, 2, (n, n, n), dx, cell_window(cell))
        images[(n, n, n)] = solid
        for run in rows["proppack halfway"] + rows["proppack interpolated"]:
            if run["nodes"] == [n, n, n] and run["fluid_nodes"] != int((~solid).sum()):
                raise RuntimeError(f"node image at {n}^3: {(~solid).sum()} fluid nodes, proppack {run['fluid_nodes']}")
        job = lbmpy_job(f"sc-{n}", solid, kinds, 2, float(solid.size), d_nodes, workdir)
        job.update({"resolution": d_nodes, "requested_resolution": r, "nodes": [n, n, n]})
        jobs.append(job)
    if tools.get("lbmpy") and jobs:
        attach_twins(cell, 2, rows, jobs, images, args.threads, kinds)
        for job, res in zip(jobs, run_worker(tools["lbmpy"], "--lbmpy-worker", jobs, workdir, "lbmpy-sc", args.threads)):
            rows["lbmpy"].append(lbmpy_row(job, res, args.threads))
    # PoreSpy + OpenPNM on 3 x 3 x 3 cells of the same voxels, shifted by half a cell so that the
    # image holds whole pore bodies (the spheres sit on the cell corners); flow along z.
    if tools.get("pnm"):
        pjobs = []
        for r in args.sc_res_pnm:
            n, dx, d_nodes = sc_grid(r)
            solid = node_image(cell, 2, (n, n, n), dx, cell_window(cell))
            tiled = np.tile(np.roll(solid, n // 2, axis=(0, 1, 2)), (args.pnm_cells,) * 3)
            job = pnm_job(f"sc-{n}", tiled, dx, 2, workdir)
            job.update({"resolution": d_nodes, "requested_resolution": r})
            pjobs.append(job)
        for job, res in zip(pjobs, run_worker(tools["pnm"], "--pnm-worker", pjobs, workdir, "pnm-sc", 1)):
            rows["pnm"].append(
                {
                    "tool": "PoreSpy snow2 + OpenPNM",
                    "boundary": f"{args.pnm_cells}^3 cells",
                    "requested_resolution": job["requested_resolution"],
                    "resolution": job["resolution"],
                    "k_d2": res["k"] / d**2,
                    "converged": True,
                    **res,
                }
            )
    # The same voxels and the same algorithm: proppack halfway and lbmpy must agree.
    checks += same_voxel_checks(rows, lambda nodes: f"SC {nodes[0]}^3 nodes")
    ref = zick_homsy_k()
    for runs in rows.values():
        for run in runs:
            run["error"] = run["k_d2"] / ref - 1.0
    return {"name": "sc", "reference_k_d2": ref, "d": d, "rows": rows, "checks": checks}


def cell_window(pack: Any) -> List[List[float]]:
    return [[0.0, s] for s in pack.box]


def case_random(args: argparse.Namespace, tools: Dict[str, Optional[Path]], workdir: Path) -> Dict[str, Any]:
    import proppack

    params = dict(RANDOM_PACK)
    if args.smoke:
        params.update(width=3.0, height=3.0, length=6.0)
    pack = proppack.simulate(**params)
    d = params["diameter"]
    axis = RANDOM_AXIS
    print(f"case random pack {params}: {pack.n} spheres", flush=True)
    rows: Dict[str, List[Dict[str, Any]]] = {"proppack interpolated": [], "proppack halfway": [], "lbmpy": [], "pnm": []}
    checks: List[str] = []
    for r in args.rnd_res_proppack:
        rows["proppack interpolated"].append(run_proppack(pack, axis, r, "interpolated", args.threads))
    for r in args.rnd_res_halfway:
        rows["proppack halfway"].append(run_proppack(pack, axis, r, "halfway", args.threads))
    kinds = axis_kinds(pack, axis)
    images = {}
    for r in sorted(set(args.rnd_res_lbmpy) | set(args.rnd_res_pnm)):
        dx = d / r
        nodes = []
        for a in range(3):
            if kinds[a] == "walls":
                nodes.append(max(1, math.ceil(pack.box[a] / dx - 0.5)))
            else:
                nodes.append(2 * max(1, math.floor((window_hi(pack, a, d) - 2.0 * d) / dx)))
        win = [[0.0, pack.box[a]] if kinds[a] == "walls" else [2.0 * d, 2.0 * d + nodes[a] // 2 * dx] for a in range(3)]
        solid = node_image(pack, axis, nodes, dx, win)
        # The image is halfway bounce-back's lattice; interpolated walls
        # centre their nodes between the walled faces (docs/flow.md, "Plane
        # walls"), so only the halfway runs are checked against it.
        for run in rows["proppack halfway"]:
            if run["nodes"] == nodes:
                if run["fluid_nodes"] != int((~solid).sum()):
                    raise RuntimeError(f"node image {nodes}: {(~solid).sum()} fluid nodes, proppack {run['fluid_nodes']}")
                if any(abs(a - b) > 1e-9 for w, v in zip(run["window"], win) for a, b in zip(w, v)):
                    raise RuntimeError(f"window {win} differs from proppack's {run['window']}")
        images[r] = (solid, nodes, dx, lattice_volume(pack, axis, nodes, dx))
    if tools.get("lbmpy"):
        jobs = []
        for r in args.rnd_res_lbmpy:
            solid, nodes, dx, volume = images[r]
            job = lbmpy_job(f"random-{r:g}", solid, kinds, axis, volume, r, workdir)
            job.update({"resolution": r, "requested_resolution": r, "nodes": nodes})
            jobs.append(job)
        attach_twins(pack, axis, rows, jobs, {tuple(v[1]): v[0] for v in images.values()}, args.threads, kinds)
        for job, res in zip(jobs, run_worker(tools["lbmpy"], "--lbmpy-worker", jobs, workdir, "lbmpy-rnd", args.threads)):
            rows["lbmpy"].append(lbmpy_row(job, res, args.threads))
    if tools.get("pnm"):
        pjobs = []
        for r in args.rnd_res_pnm:
            solid, nodes, dx, volume = images[r]
            job = pnm_job(f"random-{r:g}", solid, dx, axis, workdir)
            job["resolution"] = r
            pjobs.append(job)
        for job, res in zip(pjobs, run_worker(tools["pnm"], "--pnm-worker", pjobs, workdir, "pnm-rnd", 1)):
            rows["pnm"].append(
                {
                    "tool": "PoreSpy snow2 + OpenPNM",
                    "boundary": "mirrored window image",
                    "requested_resolution": job["resolution"],
                    "resolution": job["resolution"],
                    "k_d2": res["k"] / d**2,
                    "converged": True,
                    **res,
                }
            )
    checks += same_voxel_checks(rows, lambda nodes: f"random pack {nodes} nodes")
    finest = max(rows["proppack interpolated"], key=lambda r: r["resolution"]) if rows["proppack interpolated"] else None
    ref = finest["k_d2"] if finest else None
    for runs in rows.values():
        for run in runs:
            run["error"] = run["k_d2"] / ref - 1.0 if ref else None
    return {
        "name": "random",
        "pack": params,
        "spheres": pack.n,
        "reference_k_d2": ref,
        "reference": f"proppack interpolated at {finest['resolution']:g} nodes per d" if finest else None,
        "rows": rows,
        "checks": checks,
    }


def window_hi(pack: Any, a: int, d: float) -> float:
    """The high end of the bulk window along a mirrored axis: 2 d below the top of the pack (z) or the box end."""
    if a == 2:
        top = float(np.max(pack.centers[:, 2] + pack.radii))
        return min(top, pack.box[2]) - 2.0 * d
    return pack.box[a] - 2.0 * d


# ---------------------------------------------------------------------------
# Report
# ---------------------------------------------------------------------------


def time_to_goal(runs: List[Dict[str, Any]], key: str = "wall_s") -> Optional[Dict[str, Any]]:
    """The cheapest run from whose resolution on every finer run of the series stays within 1 %."""
    ok = sorted((r for r in runs if r.get("converged")), key=lambda r: r["resolution"])
    for i, run in enumerate(ok):
        if all(abs(r["error"]) <= ACCURACY_GOAL for r in ok[i:]):
            return run
    return None


def _fmt(x: Any, spec: str) -> str:
    return "n/a" if x is None else format(x, spec)


def write_report(results: Dict[str, Any], out: Path, rewrite_json: bool = True) -> str:
    meta = results["meta"]
    tolerance = meta.get("tolerance", 1e-6)  # runs saved before it was recorded used 1e-6
    md = [f"# Flow benchmark: proppack, lbmpy, PoreSpy snow2 + OpenPNM{' (smoke mode)' if meta['smoke'] else ''}", ""]
    md += [
        f"- date: {meta['date']}",
        f"- machine: {meta['machine']['cpu']}, {meta['machine']['logical_cpus']} logical CPUs, shared with "
        f"other jobs; load average (1, 5, 15 min) at the start {meta['load_start']}, at the end {meta['load_end']}",
        f"- threads: {meta['threads']} for proppack (`threads=`) and for lbmpy (OpenMP target, OMP_NUM_THREADS); "
        "PoreSpy/OpenPNM single-threaded (`ps.settings.ncores = 1`)",
        "- versions: " + ", ".join(f"{k} {v}" for k, v in meta["versions"].items()),
        f"- command: `{meta['command']}`",
        "",
    ]
    lines_summary = []
    for case in results["cases"]:
        ref = case["reference_k_d2"]
        if case["name"] == "sc":
            md += [
                f"## (a) Simple cubic array, c = {SC_SOLID_FRACTION}: Zick & Homsy k/d^2 = {ref:.5e}",
                "",
            ]
        else:
            md += [
                f"## (b) Random pack {case['pack']['width']:g} x {case['pack']['height']:g} x "
                f"{case['pack']['length']:g} d, one size, seed {case['pack']['seed']} ({case['spheres']} spheres), "
                f"flow along z, bulk window mirrored",
                "",
                f"Error against {case['reference']} (k/d^2 = {_fmt(ref, '.5e')}).",
                "",
            ]
        md += [
            "| tool | walls | nodes per d | lattice | k/d^2 | error | converged | steps | wall time, s | "
            "of which set-up (codegen/extraction), s | MLUPS |",
            "|" + " --- |" * 11,
        ]
        for key, runs in case["rows"].items():
            for r in runs:
                lattice = "x".join(str(v) for v in r.get("nodes", [])) or "n/a"
                setup = r.get("setup_s", r.get("snow2_s"))
                mlups = r.get("mlups", r.get("mlups_all_cells"))
                md.append(
                    f"| {r['tool']} | {r['boundary']} | {r['resolution']:.2f} | {lattice} | {r['k_d2']:.5e} | "
                    f"{_fmt(r.get('error') * 100 if r.get('error') is not None else None, '+.2f')} % | "
                    f"{'yes' if r.get('converged') else 'NO'} | {r.get('steps', 'n/a')} | {r['wall_s']:.2f} | "
                    f"{_fmt(setup, '.2f')} | {_fmt(mlups, '.1f')} |"
                )
        md += [""]
        if case["checks"]:
            md += ["Same voxels, same algorithm (halfway bounce-back, TRT 3/16, Guo forcing):", ""]
            md += [f"- {c}" for c in case["checks"]] + [""]
        if case["name"] == "sc":
            pp = time_to_goal(case["rows"]["proppack interpolated"])
            lb = time_to_goal(case["rows"]["lbmpy"])
            finest_lb = max(case["rows"]["lbmpy"], key=lambda r: r["resolution"], default=None)
            md += ["### Time to 1 % (SC c = 0.216)", ""]
            md += [
                "The cheapest run of each series from whose resolution on every finer run stays within 1 % of "
                "Zick & Homsy (the halfway error oscillates with the resolution, so the first run within 1 % "
                "alone would be luck).",
                "",
            ]
            if pp:
                md.append(
                    f"- proppack (interpolated walls): {pp['resolution']:.2f} nodes per d, {pp['error'] * 100:+.2f} %, "
                    f"{pp['wall_s']:.2f} s"
                )
            else:
                md.append("- proppack (interpolated walls): not within 1 % in this series")
            if lb:
                md.append(
                    f"- lbmpy (halfway): {lb['resolution']:.2f} nodes per d, {lb['error'] * 100:+.2f} %, "
                    f"{lb['wall_s']:.2f} s ({lb['setup_s']:.2f} s code generation and set-up + "
                    f"{lb['loop_s']:.2f} s time loop)"
                )
            elif finest_lb:
                md.append(
                    f"- lbmpy (halfway): not within 1 % up to {finest_lb['resolution']:.2f} nodes per d "
                    f"({finest_lb['error'] * 100:+.2f} %, {finest_lb['wall_s']:.2f} s): its time to 1 % is longer "
                    "than that run, which is taken as a lower bound"
                )
            base = lb or finest_lb
            if pp and base:
                ratio = base["wall_s"] / pp["wall_s"]
                ratio_loop = base["loop_s"] / pp["wall_s"]
                bound = "" if lb else "at least "
                verdict = "met" if ratio_loop >= SPEED_GOAL else "NOT met"
                md.append(
                    f"- ratio lbmpy / proppack: {bound}{ratio:.1f}x in wall time, {bound}{ratio_loop:.1f}x counting "
                    f"only lbmpy's time loop (without its code generation). **Goal >= {SPEED_GOAL:g}x: {verdict}** "
                    "(judged on the time loop alone, the stricter figure)."
                )
                lines_summary.append(
                    f"time to 1 %: proppack {pp['wall_s']:.2f} s, lbmpy {bound}{base['wall_s']:.2f} s "
                    f"({bound}{ratio_loop:.1f}x loop only)"
                )
            md += [""]
    md += [
        "## Set-up",
        "",
        "- Every LBM run: D3Q19, TRT with Lambda = 3/16, tau = 1, Guo forcing along the flow axis sized from "
        "Kozeny-Carman for a superficial velocity of about 1e-5 (lattice units), fp64; converged when the "
        f"relative change of the summed flow over 50 steps is below {tolerance:g} three times in a row "
        "(proppack's default); "
        "k = nu <u> / g with <u> the superficial velocity.",
        "- The voxels: proppack's own lattice nodes (a node is solid when its centre is strictly inside a "
        "sphere), rebuilt in this script from the spheres with the solver's rules and checked against the "
        "solver's fluid-node count and window, and, where a same-voxel check runs, cell by cell against "
        "proppack's lattice (its solid nodes: those of zero velocity in `velocity=True`). lbmpy gets them as "
        "a fully periodic domain of NoSlip cells; a walled axis gets one solid layer after its last node, "
        "whose periodic wrap puts a halfway wall at both faces, as proppack's halfway walls.",
        "- lbmpy: `LBMConfig(stencil=D3Q19, method=TRT, relaxation_rates=[1/tau, "
        "relaxation_rate_from_magic_number(1/tau, 3/16)], force_model=GUO, compressible=True)` (proppack's "
        "kernel is compressible), `LatticeBoltzmannStep(periodicity=(True, True, True))` with the CPU target "
        "and OpenMP enabled, `NoSlip()` on the solid cells. Its macroscopic getter runs on the stored "
        "post-collision populations (momentum rho u + F/2) and returns (that + F/2) / rho, so the script "
        "subtracts F / rho from its velocity; the empty slit (8 nodes, halfway walls) then gives the exact "
        "node-averaged k = H^2/12 + 1/24 (the check below). lbmpy's flow is the mean of two consecutive "
        "steps (49 and 50 of every 50): a fluid node whose every link with a component along the flow ends "
        "in a wall keeps an undamped period-2 oscillation of its flow component (bounce-back reverses it, "
        "the force adds F each step) whose mean is zero, and a single step counts it (BENCHMARKS.md, "
        "\"Side by side\"). Time: `wall` = code generation, compilation and boundary set-up + time loop up to "
        f"convergence at {tolerance:g} (the flow is measured every 50 steps, the getters included).",
        f"- Same-voxel check: lbmpy and proppack's halfway walls on the same lattice, both converged to "
        f"{CHECK_TOLERANCE:g} (lbmpy goes on past its timed row in the same run), proppack's k as the mean of the "
        f"converged step and the next (a second run stopped one step later), must agree to {SAME_VOXEL_LIMIT:g}.",
        "- PoreSpy + OpenPNM: `snow2(pore_image, voxel_size=h)` (default boundary_width, boundary pores on "
        "every face), `network_from_porespy`, pore and throat diameters = the inscribed diameters, the "
        "`spheres_and_cylinders` geometry for the conduit lengths and hydraulic size factors (boundary pores "
        "widened to 1.02x their widest throat, pores whose sphere reaches past a neighbour's centre narrowed to 0.99x "
        "the distance to it, inner throats wider than a pore narrowed to 0.99x it, as that "
        "model needs), `StokesFlow` with unit pressures on the min and max faces along the flow axis, "
        "k = Q mu L / (A dP) over the image's length and cross-section. SC: 3 x 3 x 3 cells of the same "
        "voxels, shifted by half a cell so that the image holds whole pore bodies. The numba compile of the "
        "first snow2 call is timed apart (`numba_warmup_s` in the JSON).",
        "",
    ]
    smoke = results.get("slit")
    if smoke:
        md += [
            f"lbmpy slit check: k = {smoke['k']:.12g}, exact {smoke['exact']:.12g}, relative error "
            f"{smoke['error']:.1e}.",
            "",
        ]
    for note in results.get("skipped", []):
        md.append(f"- skipped: {note}")
    text = "\n".join(md) + "\n"
    out.mkdir(parents=True, exist_ok=True)
    (out / "flow_compare.md").write_text(text)
    if rewrite_json:
        (out / "flow_compare.json").write_text(json.dumps(results, indent=1, default=str))
    return "\n".join(lines_summary)


# ---------------------------------------------------------------------------
# Main
# ---------------------------------------------------------------------------


def floats(text: str) -> List[float]:
    return [float(v) for v in text.split(",") if v]


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--smoke", action="store_true", help="the lbmpy slit check and tiny cases (seconds)")
    ap.add_argument("--out", type=Path, help="results folder (default benches/results; smoke: a temp folder)")
    ap.add_argument("--only", choices=["lbmpy", "pnm"], action="append", help="run only these other tools")
    ap.add_argument("--no-install", action="store_true", help="skip a tool whose venv is missing instead of creating it")
    ap.add_argument("--threads", type=int, default=1, help="threads for proppack and lbmpy (default 1)")
    ap.add_argument("--case", choices=["sc", "random"], action="append", help="run only these cases")
    ap.add_argument("--sc-res-proppack", type=floats, default=[8, 12, 16, 24, 32])
    ap.add_argument("--sc-res-halfway", type=floats, default=[8, 12, 16, 24])
    ap.add_argument("--sc-res-lbmpy", type=floats, default=[8, 12, 16, 24, 32, 48])
    ap.add_argument("--sc-res-pnm", type=floats, default=[8, 12, 16, 24])
    ap.add_argument("--pnm-cells", type=int, default=3)
    ap.add_argument("--rnd-res-proppack", type=floats, default=[6, 8, 12])
    ap.add_argument("--rnd-res-halfway", type=floats, default=[6, 8])
    ap.add_argument("--rnd-res-lbmpy", type=floats, default=[6, 8, 12])
    ap.add_argument("--rnd-res-pnm", type=floats, default=[8, 12])
    ap.add_argument("--render", type=Path, metavar="JSON", help="only rewrite flow_compare.md from a saved JSON")
    ap.add_argument("--lbmpy-worker", help=argparse.SUPPRESS)
    ap.add_argument("--pnm-worker", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.lbmpy_worker:
        lbmpy_worker(args.lbmpy_worker)
        return 0
    if args.pnm_worker:
        pnm_worker(args.pnm_worker)
        return 0
    if args.render:
        saved = json.loads(args.render.read_text())
        print(write_report(saved, args.out or args.render.parent, rewrite_json=False))
        return 0
    try:
        import proppack
    except ImportError:
        print("proppack is not importable: run this with a Python that has it (pip install .)", file=sys.stderr)
        return 2
    global TOLERANCE, MAX_STEPS
    TOLERANCE, MAX_STEPS = (proppack.FLOW_DEFAULTS[key] for key in ("tolerance", "max_steps"))
    if args.smoke:
        args.sc_res_proppack, args.sc_res_halfway, args.sc_res_lbmpy, args.sc_res_pnm = [8], [8], [8], [8]
        args.rnd_res_proppack, args.rnd_res_halfway, args.rnd_res_lbmpy, args.rnd_res_pnm = [4], [4], [4], [6]
        args.pnm_cells = 2
    out = args.out or (Path(tempfile.mkdtemp(prefix="proppack-flow-compare-")) if args.smoke else HERE / "results")
    workdir = Path(tempfile.mkdtemp(prefix="proppack-flow-compare-work-"))
    wanted = set(args.only or ["lbmpy", "pnm"])
    load_start = load_average()
    versions = {"proppack": proppack.__version__, "numpy": np.__version__, "python": platform.python_version()}
    tools: Dict[str, Optional[Path]] = {}
    skipped: List[str] = []
    if "lbmpy" in wanted:
        tools["lbmpy"] = ensure_venv("lbmpy", LBMPY_REQUIREMENTS, "lbmpy", not args.no_install)
        if tools["lbmpy"]:
            versions.update(venv_versions(tools["lbmpy"], ["lbmpy", "pystencils", "sympy"]))
        else:
            skipped.append(f"lbmpy: no venv at {VENVS / 'lbmpy'} (--no-install)")
    if "pnm" in wanted:
        tools["pnm"] = ensure_venv("porespy", PNM_REQUIREMENTS, "porespy, openpnm", not args.no_install)
        if tools["pnm"]:
            versions.update(venv_versions(tools["pnm"], ["porespy", "openpnm", "numba"]))
        else:
            skipped.append(f"PoreSpy/OpenPNM: no venv at {VENVS / 'porespy'} (--no-install)")
    results: Dict[str, Any] = {"cases": [], "skipped": skipped}
    if tools.get("lbmpy"):
        job = slit_job(workdir)
        res = run_worker(tools["lbmpy"], "--lbmpy-worker", [job], workdir, "slit", args.threads)[0]
        err = res["k_lattice"] / job["exact"] - 1.0
        results["slit"] = {"k": res["k_lattice"], "exact": job["exact"], "error": err, "steps": res["steps"]}
        print(f"lbmpy slit: k = {res['k_lattice']:.12g}, exact {job['exact']:.12g} ({err:+.1e})", flush=True)
        if abs(err) > 1e-6:
            raise RuntimeError(f"lbmpy's slit is off by {err:+.2e}: its set-up is wrong, nothing else is trusted")
    results["meta"] = {
        "date": _dt.datetime.now().astimezone().isoformat(timespec="seconds"),
        "machine": machine_description(),
        "load_start": load_start,
        "load_end": load_start,
        "threads": args.threads,
        "versions": versions,
        "command": " ".join(["python", "benches/flow_compare.py"] + (argv if argv is not None else sys.argv[1:])),
        "smoke": args.smoke,
        "tolerance": TOLERANCE,
    }
    for name in args.case or ["sc", "random"]:
        case = (case_sc if name == "sc" else case_random)(args, tools, workdir)
        results["cases"].append(case)
        results["meta"]["load_end"] = load_average()
        write_report(results, out)  # after each case, so that a long run keeps what it measured
        for pp in case["rows"]["proppack halfway"]:
            if abs(pp.get("vs_lbmpy", 0.0)) > SAME_VOXEL_LIMIT:
                raise RuntimeError(
                    f"lbmpy and proppack's halfway walls disagree on the same voxels ({name}, {pp['nodes']} nodes): "
                    f"{pp['vs_lbmpy']:+.2e}, limit {SAME_VOXEL_LIMIT:g}"
                )
    print()
    print(write_report(results, out))
    print(f"\nwrote {out / 'flow_compare.md'} and {out / 'flow_compare.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
