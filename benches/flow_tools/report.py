"""The flow report: time to 1 %, the tables per case, the set-up, flow_compare.md / flow_compare.json."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Dict, List, Optional

from flow_tools.config import ACCURACY_GOAL, CHECK_TOLERANCE, SAME_VOXEL_LIMIT, SC_SOLID_FRACTION, SPEED_GOAL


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
