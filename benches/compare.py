#!/usr/bin/env python3
"""Cross-tool benchmark: proppack against a voxel packer and a DEM pour.

Runs, on the same scenes and in one process run, so that every ratio is
measured at the same moment on the same machine:

1. proppack (release build, through the Python package);
2. PoreSpy 3.2 ``pseudo_gravity_packing`` (its own venv, installed by this
   script), spheres of 5 voxels per radius, gravity along the deposition axis;
3. LIGGGHTS 3.8 pour and settle (``benches/liggghts/pour_settle.in``; apt
   installs it when it is missing and we are root), stopped when the kinetic
   energy falls below a threshold.

Every tool's spheres are measured by the same code: the bulk solid fraction
from the exact volume of each sphere inside a core region 2 d away from the
walls, the floor and the top of the pack, and proppack's checker (max overlap,
unsupported spheres) on the coordinates.

Usage::

    python benches/compare.py                 # the full benchmark -> benches/results/
    python benches/compare.py --smoke         # tiny scenes, every tool, well under a minute
    python benches/compare.py --out DIR       # write compare.md and compare.json to DIR

Run it with a Python that has proppack installed (``pip install .``). Only the
standard library and numpy are imported here and in ``compare_tools/`` (the
helper package beside it: scenes, volumes, runners, report); PoreSpy runs in a
child process of its own venv (this same file, ``--porespy-worker``).
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import platform
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any, Dict, List, Optional

import numpy as np

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))  # its helper package, compare_tools, lies beside this script

from compare_tools.config import DEFAULT_PORESPY_VENV, DEM, DIAMETER_MM, VOXEL_MM, scenes  # noqa: E402
from compare_tools.liggghts_runner import ensure_liggghts, liggghts_version, run_liggghts  # noqa: E402
from compare_tools.machine import load_average, machine_description, wait_for_quiet  # noqa: E402
from compare_tools.measure import self_test_volumes  # noqa: E402
from compare_tools.porespy_runner import ensure_porespy_venv, porespy_jobs, porespy_worker, run_porespy  # noqa: E402
from compare_tools.proppack_runner import run_proppack, time_proppack  # noqa: E402
from compare_tools.report import write_report  # noqa: E402


def main(argv: Optional[List[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--smoke", action="store_true", help="tiny scenes, no installs, no load wait (CI)")
    ap.add_argument("--out", type=Path, help="results folder (default benches/results; smoke: a temp folder)")
    ap.add_argument(
        "--porespy-venv",
        type=Path,
        default=DEFAULT_PORESPY_VENV,
        help=f"venv for PoreSpy (default {DEFAULT_PORESPY_VENV})",
    )
    ap.add_argument(
        "--only",
        choices=["proppack", "porespy", "liggghts"],
        action="append",
        help="run only these tools (repeatable); proppack always runs, as the reference",
    )
    ap.add_argument("--proppack-runs", type=int, default=21)
    ap.add_argument("--porespy-runs", type=int, default=3, help="PoreSpy runs per scene (smoke: 1)")
    ap.add_argument("--dem-runs", type=int, default=3, help="LIGGGHTS runs at the ~2,400 scene (smoke: 1)")
    ap.add_argument(
        "--dem-fill-scene",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="run the DEM on the full-box scene (13k, about 4 minutes) beside its estimate (default: yes)",
    )
    ap.add_argument("--load-threshold", type=float, default=1.5, help="wait while the 1-min load is above this")
    ap.add_argument("--max-wait", type=float, default=1200.0, help="seconds to wait for a quiet machine")
    ap.add_argument(
        "--render",
        type=Path,
        metavar="JSON",
        help="only rewrite compare.md (in --out, default the JSON's folder) from a saved compare.json",
    )
    ap.add_argument("--porespy-worker", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.porespy_worker:
        porespy_worker(args.porespy_worker)
        return 0

    if args.render:
        saved = json.loads(args.render.read_text())
        print(
            write_report(saved, args.out or args.render.parent, saved["meta"].get("smoke", False), rewrite_json=False)
        )
        return 0
    self_test_volumes()
    try:
        import proppack
    except ImportError:
        print("proppack is not importable: run this with a Python that has it (pip install .)", file=sys.stderr)
        return 2
    smoke = args.smoke
    tools = set(args.only or ["proppack", "porespy", "liggghts"]) | {"proppack"}
    out = args.out or (Path(tempfile.mkdtemp(prefix="proppack-compare-")) if smoke else HERE / "results")
    workdir = Path(tempfile.mkdtemp(prefix="proppack-compare-work-"))
    skipped: List[str] = []
    load: Dict[str, Any] = {}
    versions: Dict[str, str] = {
        "proppack": proppack.__version__,
        "numpy": np.__version__,
        "python": platform.python_version(),
    }

    ps_py = None
    if "porespy" in tools:
        ps_py = ensure_porespy_venv(args.porespy_venv, install=not smoke)
        if ps_py is None:
            skipped.append(
                f"PoreSpy: no venv with porespy at {args.porespy_venv} (smoke mode does not install it; "
                f"run without --smoke, or pass --porespy-venv)"
            )
            print("skipping PoreSpy: " + skipped[-1], flush=True)
        else:
            v = subprocess.run(
                [str(ps_py), "-c", "import porespy, numba; print(porespy.__version__, numba.__version__)"],
                capture_output=True,
                text=True,
            ).stdout.split()
            versions["porespy"], versions["numba (PoreSpy venv)"] = v[0], v[1]
    exe = None
    if "liggghts" in tools:
        exe = ensure_liggghts(install=not smoke)
        if exe is None:
            skipped.append("LIGGGHTS: `liggghts` not on PATH (install with `apt-get install liggghts`)")
            print("skipping LIGGGHTS: " + skipped[-1], flush=True)
        else:
            versions["LIGGGHTS"] = liggghts_version(exe)

    wait_left = [args.max_wait]

    def quiet(label: str) -> None:
        """Record the load before a tool's runs; outside smoke mode first wait for a quiet machine
        (the whole budget before the first tool, at most 5 minutes of what is left before each next one)."""
        if smoke:
            load[label] = load_average()
            return
        limit = wait_left[0] if not load else min(300.0, wait_left[0])
        q = wait_for_quiet(args.load_threshold, limit)
        wait_left[0] = max(0.0, wait_left[0] - q["waited_s"])
        load[label] = q
        print(f"  {label}: load average {q['load_at_start']} (waited {q['waited_s']} s)", flush=True)

    results: Dict[str, Any] = {"scenes": [], "skipped": skipped}
    dem_per_sphere = dem_cpu_per_sphere = None
    for scene in scenes(smoke):
        name = scene["name"]
        print(f"scene {name}: box {scene['box_mm']} mm, d = {DIAMETER_MM} mm", flush=True)
        sres: Dict[str, Any] = {"name": name, "box_mm": scene["box_mm"], "count": scene["count"]}
        quiet(f"{name} proppack")
        pp_runs = args.proppack_runs if not smoke else 3
        sres["proppack"] = run_proppack(scene, pp_runs)
        n = sres["proppack"]["spheres"]
        print(f"  proppack: {n} spheres, median {sres['proppack']['median_wall_s'] * 1e3:.2f} ms", flush=True)
        if ps_py is not None:
            quiet(f"{name} PoreSpy")
            runs = args.porespy_runs
            sres["porespy"] = run_porespy(ps_py, scene, porespy_jobs(scene, smoke, 1 if smoke else runs), workdir)
            time_proppack(sres["proppack"], scene, pp_runs)
        if exe is not None and (scene["dem"] == "run" or args.dem_fill_scene):
            quiet(f"{name} LIGGGHTS")
            max_steps = 100_000 if smoke else DEM["max_steps"]
            runs = 1 if smoke or scene["dem"] != "run" else args.dem_runs
            dem = run_liggghts(exe, scene, n, runs, workdir, max_steps)
            sres["liggghts"] = dem
            time_proppack(sres["proppack"], scene, pp_runs)
            if scene["dem"] == "run":
                dem_per_sphere = dem["median_wall_s"] / max(dem["spheres"], 1)
                dem_cpu_per_sphere = dem["median_cpu_s"] / max(dem["spheres"], 1)
            print(
                f"  LIGGGHTS: {dem['spheres']} spheres, {'settled' if dem['settled'] else 'NOT settled'} "
                f"at step {dem.get('final_step')}, {dem['median_wall_s']:.1f} s",
                flush=True,
            )
        if exe is not None and scene["dem"] == "estimate" and dem_per_sphere is not None and dem_cpu_per_sphere:
            sres["liggghts_estimate"] = {
                "spheres": n,
                "median_wall_s": dem_per_sphere * n,
                "median_cpu_s": dem_cpu_per_sphere * n,
                "method": (
                    f"estimated as the measured wall time per sphere of the DEM run above "
                    f"({dem_per_sphere * 1e3:.2f} ms per sphere) x {n} spheres, i.e. the same number of "
                    "time steps to settle and a cost per step linear in the number of spheres; a taller "
                    "pour needs more steps, so this is a lower bound."
                ),
            }
        results["scenes"].append(sres)

    load["end"] = load_average()
    results["meta"] = {
        "date": _dt.datetime.now().astimezone().isoformat(timespec="seconds"),
        "machine": machine_description(),
        "load": load,
        "versions": versions,
        "command": " ".join(
            [Path(sys.executable).name, "benches/compare.py"] + (argv if argv is not None else sys.argv[1:])
        ),
        "python_executable": sys.executable,
        "dem_parameters": dict(DEM, seeds=list(DEM["seeds"])),
        "voxel_mm": VOXEL_MM,
        "diameter_mm": DIAMETER_MM,
        "smoke": smoke,
    }
    print()
    print(write_report(results, out, smoke))
    print(f"\nwrote {out / 'compare.md'} and {out / 'compare.json'}")
    shutil.rmtree(workdir, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
