"""The cross-tool report: the main table, the speed targets and compare.md / compare.json."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Dict, List, Optional

import numpy as np

from compare_tools.config import CONTACT_TOLERANCES, CORE_MARGIN_D, DEM, VOXEL_MM


def _fmt(x: Any, spec: str = ".3g") -> str:
    if x is None:
        return "n/a"
    if isinstance(x, float):
        return format(x, spec)
    return str(x)


COLUMNS = (
    ("scene", "scene"),
    ("tool", "tool"),
    ("wall", "wall time, s: median (k runs)"),
    ("cpu", "CPU time, s: median"),
    ("n", "spheres placed"),
    ("rate", "spheres/s (wall)"),
    ("ratio", "wall time / proppack's (per sphere)"),
    ("cpu_ratio", "CPU time / proppack's (per sphere)"),
    ("phi", "bulk solid fraction"),
    ("overlap", "max overlap (d)"),
    ("unsupported", "unsupported (checker)"),
)


def _load_text(v: Any) -> str:
    if isinstance(v, dict):
        waited = f", after waiting {v['waited_s']:.0f} s" if v.get("waited_s") else ""
        return f"{v['load_at_start']}{waited}{'' if v.get('quiet', True) else ' (still busy)'}"
    return str(v)


def table(rows: List[Dict[str, Any]]) -> str:
    lines = ["| " + " | ".join(title for _, title in COLUMNS) + " |", "|" + " --- |" * len(COLUMNS)]
    for r in rows:
        lines.append("| " + " | ".join(r[key] for key, _ in COLUMNS) + " |")
    return "\n".join(lines)


def ratio(t: float, n: int, pp: Optional[Dict[str, Any]], key: str = "median_wall_s") -> str:
    """Time ratio to proppack's median, and the ratio of the per-sphere costs when the counts differ."""
    if not pp or not pp.get(key):
        return "n/a"
    base = pp[key]
    text = f"{t / base:,.0f}x"
    if n != pp["spheres"] and n > 0:
        text += f" ({(t / n) / (base / pp['spheres']):,.0f}x)"
    return text


def _timing_cells(res: Dict[str, Any], pp: Optional[Dict[str, Any]], digits: int, prefix: str = "") -> Dict[str, str]:
    t, c, n = res["median_wall_s"], res.get("median_cpu_s"), res["spheres"]
    return {
        "wall": f"{prefix}{t:.{digits}f} ({res['runs']})",
        "cpu": f"{prefix}{c:.{digits}f}" if c is not None else "n/a",
        "n": str(n),
        "rate": f"{n / t:,.0f}" if n / t >= 100 else f"{n / t:,.1f}",
        "ratio": "1" if res is pp else prefix + ratio(t, n, pp),
        "cpu_ratio": "1" if res is pp else (prefix + ratio(c, n, pp, "median_cpu_s") if c is not None else "n/a"),
    }


def build_rows(results: Dict[str, Any]) -> List[Dict[str, str]]:
    rows = []
    for scene in results["scenes"]:
        name = scene["name"]
        pp = scene.get("proppack")
        if pp:
            ck = pp["checker"]["default"]
            rows.append(
                {
                    "scene": name,
                    "tool": f"proppack {pp['version']}",
                    **_timing_cells(pp, pp, 4),
                    "phi": _fmt(pp["bulk_solid_fraction"], ".4f"),
                    "overlap": f"{ck['max_overlap']:.1e}",
                    "unsupported": f"{ck['suspended']}",
                }
            )
        for ps_res in scene.get("porespy", []):
            vf = ps_res.get("voxel_solid_fraction_core")
            rows.append(
                {
                    "scene": name,
                    "tool": f"{ps_res['tool']} {ps_res['version']}",
                    **_timing_cells(ps_res, pp, 2),
                    "phi": f"voxels: {_fmt(vf, '.4f')}",
                    "overlap": "n/a (image)",
                    "unsupported": "n/a (image)",
                }
            )
        dem = scene.get("liggghts")
        if dem:
            ck = dem["checker"][f"{CONTACT_TOLERANCES[0]:g}"]
            ck2 = dem["checker"][f"{CONTACT_TOLERANCES[1]:g}"]
            settle = "" if dem["settled"] else " (NOT settled)"
            other_box = list(dem["box_mm"]) != list(scene["box_mm"])
            rows.append(
                {
                    "scene": name,
                    "tool": f"LIGGGHTS 3.8 DEM{settle}"
                    + (f" (box {' x '.join(f'{v:g}' for v in dem['box_mm'])})" if other_box else ""),
                    **_timing_cells(dem, pp, 1),
                    "phi": _fmt(dem["bulk_solid_fraction"], ".4f"),
                    "overlap": f"{ck['max_overlap']:.1e}",
                    "unsupported": f"{ck['suspended']} (tol 1e-3 d), {ck2['suspended']} (1e-2 d)",
                }
            )
        est = scene.get("liggghts_estimate")
        if est:
            rows.append(
                {
                    "scene": name,
                    "tool": "LIGGGHTS 3.8 DEM, estimated from the run above",
                    **_timing_cells(dict(est, runs="estimate"), pp, 0, prefix="~"),
                    "phi": "n/a",
                    "overlap": "n/a",
                    "unsupported": "n/a",
                }
            )
    return rows


def _targets(results: Dict[str, Any]) -> List[str]:
    """The speed targets (300x PoreSpy, 1000x DEM) against the measured ratios (wall time; per sphere where the counts differ)."""
    lines = []
    for scene in results["scenes"]:
        pp = scene.get("proppack")
        if not pp:
            continue
        per = pp["median_wall_s"] / pp["spheres"]
        for p in scene.get("porespy", [])[:1]:
            x = (p["median_wall_s"] / p["spheres"]) / per
            lines.append(
                f"- {scene['name']}: proppack vs {p['tool']}: {x:,.0f}x per sphere "
                f"(target >= 300x: {'met' if x >= 300 else 'not met'})"
            )
        dem = scene.get("liggghts")
        if dem:
            x = (dem["median_wall_s"] / dem["spheres"]) / per
            lines.append(
                f"- {scene['name']}: proppack vs the DEM pour + settle: {x:,.0f}x per sphere "
                f"(target >= 1000x: {'met' if x >= 1000 else 'not met'})"
            )
    return (["## Speed targets (wall time, this run)", ""] + lines + [""]) if lines else []


def write_report(results: Dict[str, Any], out: Path, smoke: bool, rewrite_json: bool = True) -> str:
    rows = build_rows(results)
    md = [f"# Cross-tool benchmark{' (smoke mode: tiny scenes, not a measurement)' if smoke else ''}", ""]
    meta = results["meta"]
    md += [
        f"- date: {meta['date']}",
        f"- machine: {meta['machine']['cpu']}, {meta['machine']['logical_cpus']} logical CPUs, "
        f"{meta['machine']['memory']}, {meta['machine']['os']}; one core per tool (OMP/NUMBA threads = 1, no MPI)",
        "- load average (1, 5, 15 min) at the start of each tool's runs"
        + (
            ""
            if smoke
            else " (after waiting for the 1-minute figure to fall to the threshold, at most 20 minutes in all)"
        )
        + ": "
        + "; ".join(f"{k}: {_load_text(v)}" for k, v in meta["load"].items()),
        "- versions: " + ", ".join(v if str(v).startswith(k) else f"{k} {v}" for k, v in meta["versions"].items()),
        f"- command: `{meta['command']}`, with `{meta.get('python_executable', 'python')}`"
        + ("" if rewrite_json else " (this page re-rendered from its compare.json by `--render`: same numbers)"),
        "",
        table(rows),
        "",
    ]
    md += _targets(results) + [
        "## What is measured",
        "",
        "- Scenes: d = 0.6 mm spheres. `2400`: box 5 x 10 x 30 mm (x across the fracture, z the deposition "
        "axis), 2,400 spheres for every tool (proppack `max_particles`, PoreSpy `maxiter`, the DEM's count), "
        "so the pack fills about a third of the height and a pour has room above it. `13k`: box 5 x 20 x 20 mm "
        "filled to the top by proppack and PoreSpy (as many spheres as fit); the DEM pours proppack's count "
        "into the same cross-section 3x as tall (room to pour), and is also estimated from the `2400` run.",
        "- Times: proppack is `proppack.simulate(...)` called from Python after one warm-up call, timed in "
        "batches (21 runs each) before and after each other tool of the scene, its median taken over all "
        "batches so that it spans the same stretch of time as the runs it is compared with (its core's "
        "own `elapsed_seconds` is in compare.json); PoreSpy is the `pseudo_gravity_packing` call after a "
        "numba warm-up call (the compile, about 1.3 s, is in compare.json as `numba_warmup_s`); LIGGGHTS is "
        "the whole process, from reading the input to writing the dump. CPU time: `time.process_time()` "
        "around the call (proppack, PoreSpy) and the child's user + system time (LIGGGHTS); it is less "
        "disturbed than wall time by other jobs on this shared machine. Every tool runs on one core "
        "(OMP_NUM_THREADS = NUMBA_NUM_THREADS = 1, `porespy.settings.ncores = 1`, no MPI). Ratios are "
        "against proppack's median from the same run; in brackets, the ratio of the costs per sphere where "
        "the counts differ.",
        f"- Bulk solid fraction: the exact volume of every sphere inside the core region {CORE_MARGIN_D:g} d "
        f"from the side walls and the floor and {CORE_MARGIN_D:g} d below the top of the pack (max z + r), "
        "divided by the region's volume (closed-form sphere-box intersection, `sphere_box_volumes` in "
        "compare_tools/measure.py, the same code for every tool's spheres). For PoreSpy the main table gives the fraction "
        "of solid voxels in that region of its image.",
        "- Max overlap and unsupported spheres: proppack's checker, "
        "`proppack.Packing.from_arrays(centres, radii, box).inspect(contact_tolerance=...)`. A sphere is "
        "unsupported when non-negative *frictionless* contact forces from its contacts (surfaces closer than "
        "the tolerance, overlaps included) cannot carry its weight. proppack is checked at the default "
        "(exact) tolerance. A settled DEM pack holds some spheres by friction (mu = 0.5) alone, against a "
        "wall or on two neighbours, and these count as unsupported here: the column says how far a DEM "
        "pack is from a frictionless, statically determined one, not that the DEM is wrong.",
        "- Why no per-sphere check applies to PoreSpy: `pseudo_gravity_packing` returns a voxel image, "
        "not spheres. Its balls are voxel sets centred on voxel centres (485 voxels at radius 5 instead of "
        "4/3 pi 5^3 = 524), so two balls touch only to within a voxel (d / 10) and overlap or support cannot "
        "be judged at the checker's precision. For information, the supplementary table recovers the "
        "centres from the image (the solid voxels at distance r from the pore space) and checks them as "
        "spheres of radius r anyway, at contact tolerances of a tenth of a voxel and of one voxel.",
        "- PoreSpy set-up: `axis=2` (PoreSpy sorts candidate voxels by their index along `axis` and fills "
        "from index 0, the inlet being the last layers: gravity towards z = 0, as proppack deposits); "
        f"voxel {VOXEL_MM} mm; the default `smooth=True` makes PoreSpy 3.2 add 1 to `r` (and `smooth=False` "
        "returns an empty image in 3.2.0: the inlet layer is masked out), so `r=4` gives balls of radius "
        "5 voxels with centres at least 10 voxels = 0.6 mm apart, the scene's spheres; `r=5` (the value often "
        "quoted for this scene) gives radius 6 voxels, d = 0.72 mm, and is shown for comparison. Spheres "
        "placed = solid voxels / voxels per ball (exact: the balls are disjoint and inside the image; the "
        "remainder is 0 in compare.json), equal to the number of recovered centres. A ball of radius r "
        "voxels around voxel i reaches voxels i +- (r - 1), so as a sphere its centre is (i + 1) h in a box "
        "(n + 1) h wide (h the voxel): the box the checker gets.",
        f"- DEM set-up (`benches/liggghts/pour_settle.in`): Hertz normal and tangential-history contacts "
        f"(`pair_style gran model hertz tangential history`), the same for the six walls (`wall/gran` planes "
        f"at the box faces); friction {DEM['friction']}, restitution {DEM['restitution']}, Poisson ratio "
        f"{DEM['poisson_ratio']}, density {DEM['density_kg_m3']:g} kg/m^3 (quartz), Young's modulus "
        f"{DEM['youngs_modulus_pa']:g} Pa (softened from quartz's ~7e10 Pa, the usual DEM practice: it "
        f"sets the time step, and the overlaps it allows stay at 1-2e-3 d under a 10-20 mm column); time step "
        f"{DEM['timestep_s']:g} s, under a tenth of the Rayleigh time (about 1.2e-5 s for these spheres; "
        "LIGGGHTS' own `check/timestep/gran` fraction is in the details below). Spheres are inserted at "
        f"rest, at once, at random non-overlapping places in z in [{DEM['insert_from_z_mm']:g} mm, top] "
        "(`fix insert/pack`), and fall under gravity along -z. Stop: translational + rotational kinetic "
        f"energy below {DEM['kinetic_energy_threshold_j']:g} J, tested every "
        f"{DEM['check_every_steps']} steps ({DEM['check_every_steps'] * DEM['timestep_s'] * 1e3:g} ms of "
        f"simulated time), with a cap of {DEM['max_steps']:,} steps. One process, one core, no MPI.",
        "",
    ]
    sup = [
        "| scene | tool | centres recovered | bulk solid fraction of spheres at those centres | voxel solid "
        "fraction (core / whole image) | overlaps | outside box | unsupported, tol 1e-2 d / 1e-1 d (1 voxel) |",
        "|" + " --- |" * 8,
    ]
    for scene in results["scenes"]:
        for p in scene.get("porespy", []):
            rec = p.get("recovered")
            if not rec:
                continue
            c1, c2 = rec["checker"]["0.01"], rec["checker"]["0.1"]
            sup.append(
                f"| {scene['name']} | {p['tool']} | {p['recovered_centres']} of {p['spheres']} | "
                f"{_fmt(rec['bulk_solid_fraction'], '.4f')} | {_fmt(p.get('voxel_solid_fraction_core'), '.4f')}"
                f" / {p['voxel_solid_fraction_image']:.4f} | {c1['overlaps']} | {c1['outside']} | "
                f"{c1['suspended']} / {c2['suspended']} |"
            )
    if len(sup) > 2:
        md += ["## PoreSpy, centres recovered from its image (supplementary)", ""] + sup + [""]
    dems = [(s["name"], s["liggghts"]) for s in results["scenes"] if s.get("liggghts")]
    if dems:
        md += ["## LIGGGHTS run details", ""]
        for name, d in dems:
            c1, c2 = d["checker"]["0.001"], d["checker"]["0.01"]
            md += [
                f"- scene {name}: {d['spheres']} of {d['requested']} spheres inserted; "
                f"{'settled' if d['settled'] else 'NOT settled'} at step {d.get('final_step')} "
                f"({d['simulated_time_s']:.3f} s simulated), kinetic energy {d.get('final_ke_j'):.2e} J "
                f"(threshold {DEM['kinetic_energy_threshold_j']:g} J, tested every {DEM['check_every_steps']} "
                f"steps); wall {', '.join(f'{w:.1f}' for w in d['wall_s'])} s, CPU "
                f"{', '.join(f'{c:.1f}' for c in d['cpu_s'])} s, LIGGGHTS loop time {d['loop_time_s']:.1f} s "
                f"(last run); dt = {DEM['timestep_s']:g} s = {_fmt(d.get('rayleigh_fraction'), '.3f')} of the "
                f"Rayleigh time and {_fmt(d.get('hertz_fraction'), '.3f')} of the Hertz time at 1 m/s "
                f"(LIGGGHTS check/timestep/gran).",
                f"  checker: {c1['overlaps']} overlapping pairs, max overlap {c1['max_overlap']:.2e} d; "
                f"{c1['outside']} spheres past a wall (max {c1['max_outside']:.2e} d); unsupported "
                f"{c1['suspended']} at contact tolerance 1e-3 d, {c2['suspended']} at 1e-2 d; core region "
                f"{np.round(d['region_mm'], 3).tolist()} mm.",
            ]
        md += [""]
    for scene in results["scenes"]:
        e = scene.get("liggghts_estimate")
        if not e:
            continue
        line = f"- scene {scene['name']}, DEM estimate: {e['method']}"
        run = scene.get("liggghts")
        if run:
            line += (
                f" Measured beside it: {run['median_wall_s']:.0f} s for {run.get('final_step')} steps, "
                f"{run['median_wall_s'] / e['median_wall_s']:.2f}x the estimate."
            )
        else:
            line += " The DEM was not run on this scene (`--no-dem-fill-scene`)."
        md += [line, ""]
    md += ["## Commands", ""]
    for scene in results["scenes"]:
        for key in ("proppack",):
            if scene.get(key):
                md.append(f"- {scene['name']}, proppack: `{scene[key]['call']}`")
        for p in scene.get("porespy", []):
            md.append(f"- {scene['name']}, {p['tool']}: `{p['call']}` (voxel {VOXEL_MM} mm)")
        if scene.get("liggghts"):
            md.append(f"- {scene['name']}, LIGGGHTS: `{scene['liggghts']['command']}`")
    md += [""]
    for note in results.get("skipped", []):
        md.append(f"- skipped: {note}")
    text = "\n".join(md) + "\n"
    out.mkdir(parents=True, exist_ok=True)
    (out / "compare.md").write_text(text)
    if rewrite_json:
        (out / "compare.json").write_text(json.dumps(results, indent=1, default=str))
    return table(rows)
