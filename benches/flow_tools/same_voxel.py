"""The same-voxel check: lbmpy against proppack's halfway walls on the same lattice, both converged tightly."""

from __future__ import annotations

from typing import Any, Dict, List

import numpy as np

from flow_tools.config import CHECK_TOLERANCE, TAU
from flow_tools.lattice import lbmpy_domain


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
