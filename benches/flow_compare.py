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
the standard library, numpy and proppack are imported here and in
``flow_tools/`` (the helper package beside it: lattice, runners, cases,
report); lbmpy and PoreSpy/OpenPNM run in child processes of their own
venvs (this same file, ``--lbmpy-worker`` / ``--pnm-worker``), created under
``target/bench-venvs`` on first use.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import platform
import sys
import tempfile
from pathlib import Path
from typing import Any, Dict, List, Optional

import numpy as np

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))  # its helper package, flow_tools, lies beside this script

from flow_tools import config  # noqa: E402
from flow_tools.cases import case_random, case_sc  # noqa: E402
from flow_tools.config import LBMPY_REQUIREMENTS, PNM_REQUIREMENTS, SAME_VOXEL_LIMIT, VENVS  # noqa: E402
from flow_tools.lbmpy_runner import lbmpy_worker, slit_job  # noqa: E402
from flow_tools.pnm_runner import pnm_worker  # noqa: E402
from flow_tools.report import write_report  # noqa: E402
from flow_tools.venvs import ensure_venv, load_average, machine_description, run_worker, venv_versions  # noqa: E402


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
    # Every lbmpy job reads them from flow_tools.config.
    config.TOLERANCE, config.MAX_STEPS = (proppack.FLOW_DEFAULTS[key] for key in ("tolerance", "max_steps"))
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
        "tolerance": config.TOLERANCE,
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
