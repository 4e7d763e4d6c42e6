"""LIGGGHTS pour and settle: installing it, its input variables, its runs and its log."""

from __future__ import annotations

import os
import shutil
import statistics
import subprocess
import time
from pathlib import Path
from typing import Any, Dict, Optional, Tuple

import numpy as np

from compare_tools.config import DEM, DIAMETER_MM, LIGGGHTS_TEMPLATE
from compare_tools.machine import _child_cpu_s, single_thread_env
from compare_tools.measure import check_spheres


def ensure_liggghts(install: bool) -> Optional[str]:
    exe = shutil.which("liggghts")
    if exe or not install:
        return exe
    if shutil.which("apt-get") and os.geteuid() == 0:
        print("  installing liggghts with apt-get", flush=True)
        env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
        subprocess.run(["apt-get", "update", "-qq"], check=True, env=env)
        subprocess.run(["apt-get", "install", "-y", "-qq", "liggghts"], check=True, env=env)
    return shutil.which("liggghts")


def liggghts_version(exe: str) -> str:
    proc = subprocess.run([exe, "-h"], capture_output=True, text=True)
    for line in proc.stdout.splitlines():
        if "LIGGGHTS" in line:
            return line.strip()
    return "unknown"


def dem_box(scene: Dict[str, Any]) -> Tuple[float, float, float]:
    return tuple(scene.get("dem_box_mm", scene["box_mm"]))  # type: ignore[return-value]


def liggghts_vars(scene: Dict[str, Any], n: int, dumpfile: Path, max_steps: int) -> Dict[str, Any]:
    w, h, length = (s * 1e-3 for s in dem_box(scene))
    pad = 1e-4
    chunk = DEM["check_every_steps"]
    seeds = DEM["seeds"]
    return {
        "W": w,
        "H": h,
        "L": length,
        "pad": pad,
        "Wp": w + pad,
        "Hp": h + pad,
        "Lp": length + pad,
        "r": DIAMETER_MM * 0.5e-3,
        "rho": DEM["density_kg_m3"],
        "E": DEM["youngs_modulus_pa"],
        "nu": DEM["poisson_ratio"],
        "e": DEM["restitution"],
        "mu": DEM["friction"],
        "dt": DEM["timestep_s"],
        "skin": DEM["skin_m"],
        "N": n,
        "zins": min(DEM["insert_from_z_mm"], 0.3 * dem_box(scene)[2]) * 1e-3,
        "seed1": seeds[0],
        "seed2": seeds[1],
        "seed3": seeds[2],
        "chunk": chunk,
        "maxchunks": max(1, max_steps // chunk),
        "kethresh": DEM["kinetic_energy_threshold_j"],
        "dumpfile": str(dumpfile),
    }


def run_liggghts(exe: str, scene: Dict[str, Any], n: int, runs: int, workdir: Path, max_steps: int) -> Dict[str, Any]:
    walls, cpus = [], []
    info: Dict[str, Any] = {}
    for k in range(runs):
        rundir = workdir / f"liggghts-{scene['name']}-{k}"
        rundir.mkdir(parents=True, exist_ok=True)
        dump = rundir / "final.dump"
        variables = liggghts_vars(scene, n, dump, max_steps)
        variables["dumpfile"] = dump.name  # the run's folder is its working directory
        template = os.path.relpath(LIGGGHTS_TEMPLATE, rundir)
        cmd = [
            exe,
            "-in",
            template,
            "-echo",
            "none",
            "-log",
            "log.liggghts",
            # -screen none crashes LIGGGHTS 3.8 in insert/pack (it prints to a null screen)
            "-screen",
            "screen.txt",
        ]
        for key, val in variables.items():
            cmd += ["-var", key, str(val)]
        cpu0 = _child_cpu_s()
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, cwd=rundir, env=single_thread_env(), capture_output=True, text=True)
        walls.append(time.perf_counter() - t0)
        cpus.append(_child_cpu_s() - cpu0)
        if proc.returncode != 0 or not dump.exists():
            tail = (
                (rundir / "screen.txt").read_text(errors="replace")[-3000:] if (rundir / "screen.txt").exists() else ""
            )
            raise RuntimeError(f"LIGGGHTS failed ({proc.returncode}): {proc.stderr[-2000:]}\n{tail}")
        info = parse_liggghts_log(rundir / "log.liggghts")
        info["command"] = (
            "OMP_NUM_THREADS=1 "
            + " ".join(cmd).replace(template, "benches/liggghts/pour_settle.in")
            + "  (in a fresh folder)"
        )
    data = np.loadtxt(dump, skiprows=9, ndmin=2)
    data = data[np.argsort(data[:, 0])]
    centers = data[:, 1:4] * 1e3
    radii = data[:, 4] * 1e3
    res: Dict[str, Any] = {
        "tool": "LIGGGHTS DEM pour + settle",
        "runs": runs,
        "wall_s": walls,
        "cpu_s": cpus,
        "median_wall_s": statistics.median(walls),
        "median_cpu_s": statistics.median(cpus),
        "spheres": int(len(radii)),
        "requested": n,
        "dem_parameters": dict(DEM, seeds=list(DEM["seeds"])),
        **info,
    }
    res["settled"] = info.get("final_ke_j") is not None and info["final_ke_j"] < DEM["kinetic_energy_threshold_j"]
    res["simulated_time_s"] = info.get("final_step", 0) * DEM["timestep_s"]
    res["box_mm"] = list(dem_box(scene))
    res.update(check_spheres(dem_box(scene), centers, radii))
    return res


def parse_liggghts_log(log: Path) -> Dict[str, Any]:
    text = log.read_text(errors="replace")
    info: Dict[str, Any] = {}
    loop_s = 0.0
    for line in text.splitlines():
        if line.startswith("PROPPACK_END"):
            parts = line.split()
            info["final_step"] = int(parts[2])
            info["final_ke_j"] = float(parts[4])
        elif line.startswith("Loop time of"):
            loop_s += float(line.split()[3])
        parts = line.split()
        # thermo: step atoms tke rke rayleigh_fraction hertz_fraction cpu
        if len(parts) == 7 and parts[0].isdigit():
            try:
                info["rayleigh_fraction"] = float(parts[4])
                info["hertz_fraction"] = float(parts[5])
            except ValueError:
                pass
    info["loop_time_s"] = loop_s
    return info
