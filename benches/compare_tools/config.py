"""Paths, units, tolerances, DEM parameters and the scenes of the cross-tool benchmark."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Dict, List, Tuple

BENCHES = Path(__file__).resolve().parent.parent
REPO = BENCHES.parent
# The entry script: the PoreSpy worker runs it in PoreSpy's venv (`--porespy-worker`).
SCRIPT = BENCHES / "compare.py"
LIGGGHTS_TEMPLATE = BENCHES / "liggghts" / "pour_settle.in"
DEFAULT_PORESPY_VENV = Path(
    os.environ.get("PROPPACK_BENCH_PORESPY_VENV")
    or Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "proppack-bench" / "venv-porespy"
)
PORESPY_REQUIREMENT = "porespy==3.2.*"

# Units: mm for every length shown; LIGGGHTS works in SI (m).
DIAMETER_MM = 0.6
VOXEL_MM = 0.06  # 5 voxels per radius
CORE_MARGIN_D = 2.0  # the bulk region stays this many diameters from walls, floor and pack top
CONTACT_TOLERANCES = (1e-3, 1e-2)  # fractions of d: DEM contacts (overlaps ~1e-4 d) are within these
PORESPY_TOLERANCES = (1e-2, 1e-1)  # voxel-lattice contacts: a tenth of a voxel, one voxel (d = 10 voxels)

# DEM parameters (see pour_settle.in and the report for why).
DEM = {
    "density_kg_m3": 2650.0,  # quartz sand
    "youngs_modulus_pa": 5e7,  # softened (real quartz ~7e10), as is usual for DEM sand
    "poisson_ratio": 0.25,
    "restitution": 0.3,
    "friction": 0.5,
    "timestep_s": 1e-6,
    "kinetic_energy_threshold_j": 1e-10,
    "check_every_steps": 2000,
    "max_steps": 1_000_000,  # 1 s of simulated time
    "skin_m": 0.1 * DIAMETER_MM * 1e-3,
    "insert_from_z_mm": 6.0,  # spheres start at rest, at random in z in [6 mm, top of box]
    "seeds": (15485863, 15485867, 32452843),  # LIGGGHTS wants primes > 10000
}


def scenes(smoke: bool) -> List[Dict[str, Any]]:
    """The benchmark scenes. ``count`` caps proppack and PoreSpy and is the DEM's number of spheres."""
    if smoke:
        return [
            {"name": "smoke-60", "box_mm": (3.0, 3.0, 6.0), "count": 60, "dem": "run"},
            {
                "name": "smoke-fill",
                "box_mm": (3.0, 3.0, 3.0),
                "count": None,
                "dem": "estimate",
                "dem_box_mm": (3.0, 3.0, 9.0),
            },
        ]
    return [
        {"name": "2400", "box_mm": (5.0, 10.0, 30.0), "count": 2400, "dem": "run"},
        # proppack fills this box; a pour needs room above the pack, so the DEM (when run,
        # --dem-fill-scene) gets the same cross-section 3x as tall and proppack's count.
        {"name": "13k", "box_mm": (5.0, 20.0, 20.0), "count": None, "dem": "estimate", "dem_box_mm": (5.0, 20.0, 60.0)},
    ]


def voxel_shape(box_mm: Tuple[float, float, float]) -> List[int]:
    return [int(round(s / VOXEL_MM)) for s in box_mm]
