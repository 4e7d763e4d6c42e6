"""The two cases: (a) the simple cubic array against Zick & Homsy, (b) a random proppack pack."""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any, Dict, List, Optional

import numpy as np

from flow_tools.config import RANDOM_AXIS, RANDOM_PACK, SC_SOLID_FRACTION, zick_homsy_k
from flow_tools.lattice import axis_kinds, cell_window, lattice_volume, node_image, sc_grid, window_hi
from flow_tools.lbmpy_runner import lbmpy_job, lbmpy_row
from flow_tools.pnm_runner import pnm_job
from flow_tools.proppack_runner import run_proppack
from flow_tools.same_voxel import attach_twins, same_voxel_checks
from flow_tools.venvs import run_worker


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
