"""PoreSpy's pseudo_gravity_packing: its venv, its jobs, and the worker that runs in that venv."""

from __future__ import annotations

import json
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any, Dict, List, Optional

import numpy as np

from compare_tools.config import PORESPY_REQUIREMENT, PORESPY_TOLERANCES, SCRIPT, VOXEL_MM, voxel_shape
from compare_tools.machine import single_thread_env
from compare_tools.measure import check_spheres, core_region


def ensure_porespy_venv(venv: Path, install: bool) -> Optional[Path]:
    """The venv's python with porespy importable, installing it when allowed; None when unavailable."""
    py = venv / "bin" / "python"
    if py.exists() and subprocess.run([str(py), "-c", "import porespy"], capture_output=True).returncode == 0:
        return py
    if not install:
        return None
    print(f"  installing {PORESPY_REQUIREMENT} into {venv} (a few minutes)", flush=True)
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    subprocess.run([str(py), "-m", "pip", "install", "-q", "--upgrade", "pip"], check=True)
    subprocess.run([str(py), "-m", "pip", "install", "-q", PORESPY_REQUIREMENT], check=True)
    return py


def porespy_jobs(scene: Dict[str, Any], smoke: bool, runs: int) -> List[Dict[str, Any]]:
    shape = voxel_shape(scene["box_mm"])
    maxiter = scene["count"] if scene["count"] is not None else 10**8
    # PoreSpy 3.2 adds 1 to r when smooth=True (its default; smooth=False returns an
    # empty image in 3.2.0), so r=4 draws balls of radius 5 voxels: centres >= 10
    # voxels = 0.6 mm apart at 0.06 mm voxels, the scene's diameter.
    jobs = [{"label": "PoreSpy r=4 (5 voxels per radius)", "shape": shape, "r": 4, "maxiter": maxiter, "runs": runs}]
    if scene["name"] in ("2400", "smoke-60"):
        # r=5, the value often quoted for this scene: balls of radius 6 voxels (d = 0.72 mm).
        jobs.append(
            {
                "label": "PoreSpy r=5 (6 voxels per radius, d = 0.72 mm)",
                "shape": shape,
                "r": 5,
                "maxiter": maxiter,
                "runs": runs,
            }
        )
    return jobs


def run_porespy(py: Path, scene: Dict[str, Any], jobs: List[Dict[str, Any]], workdir: Path) -> List[Dict[str, Any]]:
    spec = workdir / f"porespy-{scene['name']}.json"
    spec.write_text(
        json.dumps({"jobs": jobs, "seed": 1, "voxel_mm": VOXEL_MM, "workdir": str(workdir), "scene": scene["name"]})
    )
    proc = subprocess.run(
        [str(py), str(SCRIPT), "--porespy-worker", str(spec)],
        env=single_thread_env(),
        capture_output=True,
        text=True,
    )
    if proc.returncode != 0:
        raise RuntimeError(f"PoreSpy worker failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}")
    results = json.loads((workdir / f"porespy-{scene['name']}-out.json").read_text())
    for res in results:
        centers = np.load(res.pop("centers_file"))
        radii = np.full(len(centers), res["radius_mm"])
        box = tuple(res["box_mm"])
        # Lattice contacts: gaps of a fraction of a voxel (1e-2 d) or one voxel (1e-1 d).
        res["recovered"] = check_spheres(box, centers, radii, PORESPY_TOLERANCES) if len(centers) else None
    return results


def porespy_worker(spec_path: str) -> None:
    """Runs inside the PoreSpy venv: time pseudo_gravity_packing, count its spheres, recover their centres."""
    import porespy as ps
    import scipy
    from porespy.tools import get_edt
    from porespy.tools._sphere_insertions import _make_ball

    spec = json.loads(Path(spec_path).read_text())
    ps.settings.ncores = 1  # its distance transforms would use every core otherwise
    h = spec["voxel_mm"]
    edt = get_edt()
    out = []
    for job in spec["jobs"]:
        r_eff = job["r"] + 1  # smooth=True
        # The first call compiles numba code: time it apart, then the measured runs.
        t0 = time.perf_counter()
        ps.generators.pseudo_gravity_packing(shape=[4 * r_eff + 3] * 3, r=job["r"], axis=2, maxiter=4, seed=0)
        warmup = time.perf_counter() - t0
        times, cpus = [], []
        im = None
        for _ in range(job["runs"]):
            c0, t0 = time.process_time(), time.perf_counter()
            im = ps.generators.pseudo_gravity_packing(
                shape=job["shape"], r=job["r"], axis=2, maxiter=job["maxiter"], seed=spec["seed"]
            )
            times.append(time.perf_counter() - t0)
            cpus.append(time.process_time() - c0)
        solid = np.asarray(im) > 0
        ball = int(_make_ball(r_eff, True).sum())
        nsolid = int(solid.sum())
        # Balls are disjoint (centres >= 2 r_eff apart) and contained, so the count is exact.
        count, rem = divmod(nsolid, ball)
        # Centres: the only solid voxels whose distance to the pore space is r_eff.
        dist = edt(solid)
        idx = np.argwhere(dist >= r_eff - 1e-9)
        # A contained ball of radius r_eff voxels around voxel i reaches voxels i +- (r_eff - 1):
        # as a sphere of radius r_eff h its centre is (i + 1) h in a box (n + 1) h wide.
        centers = (idx + 1.0) * h
        box = [(n + 1) * h for n in job["shape"]]
        cfile = Path(spec["workdir"]) / f"porespy-{spec['scene']}-r{job['r']}-centers.npy"
        np.save(cfile, centers)
        res = {
            "tool": job["label"],
            "version": ps.__version__,
            "scipy": scipy.__version__,
            "numpy": np.__version__,
            "shape_voxels": job["shape"],
            "r_argument": job["r"],
            "radius_voxels": r_eff,
            "radius_mm": r_eff * h,
            "ball_voxels": ball,
            "box_mm": box,
            "maxiter": job["maxiter"],
            "runs": job["runs"],
            "wall_s": times,
            "median_wall_s": statistics.median(times),
            "cpu_s": cpus,
            "median_cpu_s": statistics.median(cpus),
            "numba_warmup_s": warmup,
            "spheres": count,
            "count_remainder_voxels": rem,
            "recovered_centres": len(centers),
            "centers_file": str(cfile),
            "voxel_solid_fraction_image": float(solid.mean()),
            "call": (
                f"porespy.generators.pseudo_gravity_packing(shape={job['shape']}, r={job['r']}, axis=2, "
                f"maxiter={job['maxiter']}, seed={spec['seed']})"
            ),
        }
        if len(centers):
            lo, hi = core_region(tuple(box), centers, np.full(len(centers), r_eff * h))
            pos = [(np.arange(n) + 1.0) * h for n in job["shape"]]
            sel = [np.nonzero((p >= a) & (p <= b))[0] for p, a, b in zip(pos, lo, hi)]
            if all(len(s) for s in sel):
                core = solid[np.ix_(*sel)]
                res["voxel_solid_fraction_core"] = float(core.mean())
        out.append(res)
        print(f"  {job['label']}: {count} spheres, median {res['median_wall_s']:.2f} s", flush=True)
    Path(spec_path.replace(".json", "-out.json")).write_text(json.dumps(out))
