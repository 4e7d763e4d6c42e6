"""PoreSpy snow2 + OpenPNM StokesFlow: the worker that runs in their venv, and its jobs."""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any, Dict

import numpy as np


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
