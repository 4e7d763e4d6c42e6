"""Paths, pinned requirements, the cases' constants and the solver settings every LBM run shares."""

from __future__ import annotations

import os
from pathlib import Path

BENCHES = Path(__file__).resolve().parent.parent
REPO = BENCHES.parent
# The entry script: the workers run it in their venvs (`--lbmpy-worker`, `--pnm-worker`).
SCRIPT = BENCHES / "flow_compare.py"
VENVS = Path(os.environ.get("PROPPACK_BENCH_VENVS") or REPO / "target" / "bench-venvs")
# Pinned to the versions that install on Python 3.11 (measured with these).
LBMPY_REQUIREMENTS = ["lbmpy==2.0", "pystencils==2.0", "sympy==1.14.0", "numpy>=1.24,<3"]
PNM_REQUIREMENTS = ["porespy==3.2.0", "openpnm==3.6.4"]

# Case (a): Zick & Homsy (1982), Table 2, simple cubic array.
SC_SOLID_FRACTION = 0.216
SC_DRAG_K = 7.442
# Case (b): the random pack.
RANDOM_PACK = dict(width=6.0, height=6.0, length=10.0, diameter=1.0, seed=1)
RANDOM_AXIS = 2  # z, the deposition axis: the window is mirrored

# The solver settings every LBM run shares: proppack's defaults for the tolerance and max_steps
# (flow_compare.main() sets them here from proppack.FLOW_DEFAULTS, so that lbmpy converges by
# proppack's own rule), and tau = 1 for both tools (proppack's default chooses tau from the
# geometry; here both run the same collision).
TAU = 1.0
TOLERANCE = 1e-5
CHECK_EVERY = 50  # steps between two measurements of the mean flow
CALM_CHECKS = 3  # converged after this many measurements in a row below the tolerance
MAX_STEPS = 200_000
TARGET_VELOCITY = 1e-5  # superficial velocity (lattice units) the force aims at
ACCURACY_GOAL = 0.01  # "time to 1 %"
SPEED_GOAL = 10.0  # proppack's time to 1 % at least 10x shorter than lbmpy's


# The same-voxel check (lbmpy against proppack's halfway walls): both runs converge to this
# tolerance, and must then agree to SAME_VOXEL_LIMIT (measured: 2e-9 on the smoke random pack).
CHECK_TOLERANCE = 1e-10
SAME_VOXEL_LIMIT = 1e-7


def zick_homsy_k() -> float:
    """k/d^2 of the simple cubic array at c = 0.216 from the published drag."""
    return 1.0 / (18.0 * SC_SOLID_FRACTION * SC_DRAG_K)
