"""The MPI side of ``compact(..., ranks=N)``: ``mpiexec -n N python -m proppack.dem._worker SPEC``.

Every rank runs the same staged compaction (:class:`proppack.dem._run.Run`,
whose measurements are global sums); rank 0 prints ``progress <stress in Pa>``
at each check and ``stage <i>`` when stage ``i`` is at rest, after writing its
state into the scratch folder, which the parent process reads.
"""

from __future__ import annotations

import dataclasses
import json
import os
import shutil
import sys
from typing import Any, Dict, List, Tuple

import numpy as np

from .._io import read
from .._materials import Material
from .._packing import Packing
from ._engine import INSTALL_HINT, QUIET, new_lammps
from ._model import Equilibrium

PROGRESS = "progress"
STAGE = "stage"

_ARRAYS = ("x", "radius", "touch_lo", "touch_hi", "pairs", "dist", "normal", "tangential")


def mpiexec() -> str:
    """The mpich wheel's ``mpiexec`` (beside this Python), else one on the PATH."""
    here = os.path.join(os.path.dirname(sys.executable), "mpiexec")
    found = here if os.path.exists(here) else shutil.which("mpiexec")
    if found is None:
        raise ImportError(f"ranks > 1 needs the mpich wheel's mpiexec; {INSTALL_HINT}")
    return found


def write_spec(
    pack: Packing, grain: Material, face: Material, equilibrium: Equilibrium, targets_pa: List[float], scratch: str
) -> str:
    """The pack (a VTP file: unit, box and periodic axes with it) and the run's settings, as a JSON file."""
    pack.write(os.path.join(scratch, "input.vtp"))
    spec = {
        "scratch": scratch,
        "grain": grain.to_dict(),
        "face": face.to_dict(),
        "equilibrium": dataclasses.asdict(equilibrium),
        "targets": targets_pa,
    }
    path = os.path.join(scratch, "spec.json")
    with open(path, "w") as f:
        json.dump(spec, f)
    return path


def read_stage(scratch: str, index: int) -> Tuple[Dict[str, Any], int, bool]:
    """Stage ``index`` as rank 0 wrote it."""
    with np.load(os.path.join(scratch, f"stage{index}.npz")) as arrays:
        final: Dict[str, Any] = {name: arrays[name] for name in _ARRAYS}
    with open(os.path.join(scratch, f"stage{index}.json")) as f:
        scalars = json.load(f)
    final.update(width=scalars["width"], stress=scalars["stress"])
    return final, int(scalars["steps"]), bool(scalars["converged"])


def main(spec_path: str) -> int:
    """Run every stage on this rank; rank 0 reports."""
    from ._run import Run, read_pairs

    with open(spec_path) as f:
        spec = json.load(f)
    scratch = spec["scratch"]
    pack = read(os.path.join(scratch, "input.vtp"))
    grain, face = Material(**spec["grain"]), Material(**spec["face"])
    lmp = new_lammps(QUIET)
    rank = int(lmp.extract_setting("world_rank"))
    data = os.path.join(scratch, "pack.data")
    # LAMMPS's read_data reads the file on rank 0 only, and broadcasts it.
    if rank == 0:
        pack.write(data, unit="m", density=grain.density)
    try:
        run = Run(lmp, pack, data, grain, face, Equilibrium(**spec["equilibrium"]))

        def report(pascals: float) -> None:
            if rank == 0:
                print(f"{PROGRESS} {pascals!r}", flush=True)

        for index, target in enumerate(spec["targets"]):
            run.retarget(target)
            steps, converged = run.until_rest(report)
            final = run.state(scratch)
            if rank == 0:
                read_pairs(final)
                np.savez(os.path.join(scratch, f"stage{index}.npz"), **{n: final[n] for n in _ARRAYS})
                scalars = {"width": final["width"], "stress": final["stress"], "steps": steps, "converged": converged}
                with open(os.path.join(scratch, f"stage{index}.json"), "w") as f:
                    json.dump(scalars, f)
                print(f"{STAGE} {index}", flush=True)
            # Collective: no rank goes on (or exits, which ends the job)
            # before rank 0 has written the stage.
            lmp.command("run 0 post no")
    finally:
        lmp.close()
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main(sys.argv[1]))
