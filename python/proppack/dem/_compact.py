"""``proppack.compact``: press a pack between its fracture faces with LAMMPS."""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
import tempfile
import time
from typing import Any, Callable, Dict, Generator, Iterator, List, Sequence, Tuple, Union

import numpy as np

from .. import _proppack
from .._materials import Material, resolve_material
from .._packing import Packing
from .._progress import resolve_stage_progress
from .._results import Result
from . import _model
from ._engine import QUIET, new_lammps
from ._model import Equilibrium
from ._run import Run, read_pairs

__all__ = ["CompactionResult", "compact", "compact_stages"]

@dataclasses.dataclass(frozen=True, repr=False)
class CompactionResult(Result):
    """A pack at rest between its fracture faces under a closure stress.

    Attributes
    ----------
    pack : Packing
        The compacted pack, in the input pack's unit: the box is the new gap
        between the faces (x), grains overlap where they touch, and grains
        at a face cross its plane by their approach (the rock's share of it
        is the embedment). ``pack.compaction`` records the stress.
    width : float
        The gap between the faces, in the pack's unit.
    strain : float
        ``1 - width / initial width``.
    stress : float
        The stress the faces carry at the end, measured (the mean of the two
        faces), in ``stress_unit``.
    target : float
        The stress asked for, in ``stress_unit``.
    stress_unit : str
        The unit of ``stress`` and ``target``.
    embedment : tuple of float
        Mean depth to which the grains touching each face (x = 0, x = width)
        sink into the rock, in the pack's unit: the rock's share of each
        grain-face approach, ``delta (1 - nu_r^2) / E_r / ((1 - nu_g^2) / E_g
        + (1 - nu_r^2) / E_r)``.
    contacts : dict of numpy arrays
        Grain-grain contacts at the end, sorted: ``pairs`` ``(m, 2)`` indices (lower first),
        ``normal`` and ``tangential`` force magnitudes in N ``(m,)``, and
        ``overlap`` in the pack's unit ``(m,)``.
    steps : int
        Time steps run.
    converged : bool
        Whether :class:`Equilibrium` was reached within its step limit.
    hertz_valid : bool
        Whether every contact's overlap is within
        ``HERTZ_VALID_OVERLAP`` (2 %) of the smaller grain's diameter;
        beyond it Hertz's small-strain theory does not hold.
    max_overlap : float
        The deepest contact overlap over the smaller diameter.
    seconds : float
        Wall-clock time.
    """

    pack: Packing
    width: float
    strain: float
    stress: float
    target: float
    stress_unit: str
    embedment: Tuple[float, float]
    contacts: Dict[str, np.ndarray]
    steps: int
    converged: bool
    hertz_valid: bool
    max_overlap: float
    seconds: float

    def to_dict(self) -> Dict[str, Any]:
        """The scalar fields as a plain dict (the pack and the contact arrays left out).

        Returns
        -------
        dict
            ``width``, ``unit`` (the pack's), ``strain``, ``stress``,
            ``target``, ``stress_unit``, ``embedment``, ``contacts`` (the
            number of grain-grain contacts), ``steps``, ``converged``,
            ``hertz_valid``, ``max_overlap`` and ``seconds``.

        Examples
        --------
        >>> import proppack
        >>> pack = proppack.lattice("sc", box=(3.0, 1.2, 1.2), diameter=0.6)
        >>> result = proppack.compact(pack, 4000, proppant="lightweight_ceramic", rock="sandstone", progress=False)
        >>> fields = result.to_dict()
        >>> fields["unit"], fields["stress_unit"], fields["contacts"] == len(result.contacts["pairs"])
        ('mm', 'psi', True)
        """
        return {
            "width": self.width,
            "unit": self.pack.unit,
            "strain": self.strain,
            "stress": self.stress,
            "target": self.target,
            "stress_unit": self.stress_unit,
            "embedment": self.embedment,
            "contacts": int(self.contacts["pairs"].shape[0]),
            "steps": self.steps,
            "converged": self.converged,
            "hertz_valid": self.hertz_valid,
            "max_overlap": self.max_overlap,
            "seconds": self.seconds,
        }

    def _summary(self) -> List[str]:
        unit = self.pack.unit
        parts = [
            f"stress={self.stress:.6g} {self.stress_unit} (target {self.target:g})",
            f"width={self.width:.6g} {unit}",
            f"strain={self.strain:.4%}",
            f"embedment=({self.embedment[0]:.3g}, {self.embedment[1]:.3g}) {unit}",
            f"steps={self.steps}",
        ]
        if not self.converged:
            parts.append("NOT CONVERGED")
        if not self.hertz_valid:
            parts.append(
                f"BEYOND HERTZ VALIDITY (overlap {self.max_overlap:.3f} d > {_model.HERTZ_VALID_OVERLAP} d)"
            )
        return parts


def compact(
    pack: Packing,
    stress: float,
    *,
    proppant: Union[Material, str],
    rock: Union[Material, str],
    stress_unit: str = "psi",
    equilibrium: Equilibrium = Equilibrium(),
    progress: Union[bool, Callable[[float, float], Any], None] = None,
    ranks: int = 1,
) -> CompactionResult:
    """Press a pack between its two fracture faces until they carry ``stress``.

    The faces are the planes x = 0 (fixed) and x = width (driven by a servo)
    of rock ``rock``; the grains are of ``proppant``. LAMMPS (the GRANULAR
    package, from the ``lammps`` wheel) integrates Hertz-Mindlin contacts
    with damping until the pack is at rest under the target (see
    :class:`proppack.dem.Equilibrium`). The side walls (y, unless the pack
    is periodic along y), the floor and a lid at the box top are
    frictionless: they confine the grains as a lab cell does and carry no
    load along x. The model is elastic: it gives the upper bound of a
    pack's conductivity at stress, since crushing, fines and time at
    temperature, which make most of the loss in lab cells, are not
    modelled.

    Parameters
    ----------
    pack : Packing
        The pack, with walls at x = 0 and x = width (not periodic along x).
    stress : float
        Closure stress, greater than 0, in ``stress_unit``.
    proppant, rock : Material or str
        The grains' and the faces' materials, or names in
        :data:`proppack.MATERIALS`.
    stress_unit : {"psi", "Pa", "kPa", "MPa"}, optional
        The unit of ``stress`` (psi by default, as in API RP 19D).
    equilibrium : Equilibrium, optional
        When the pack counts as at rest, and the step limit.
    progress : bool or callable, optional
        ``True`` prints the face stress approaching the target on stderr
        (``None``, the default: when stderr is a terminal; ``False``: never);
        a callable is called as ``progress(stress, target)`` (in
        ``stress_unit``) at every check.
    ranks : int, optional
        MPI ranks of LAMMPS (1 by default: in this process). With more, the
        mpich wheel's ``mpiexec`` runs LAMMPS in a child process on that
        many ranks, each with its share of the pack (a domain of the box);
        the result is the same physics, the time is shorter on large packs.

    Returns
    -------
    CompactionResult
        The compacted pack (``result.pack``, with its ``compaction``
        record), the gap between the faces, the strain, the measured stress,
        the embedment, the grain contacts and whether the run converged and
        stayed within Hertz's validity.

    Raises
    ------
    ImportError
        The ``dem`` extra is not installed: ``pip install "proppack[dem]"``.
    InvalidInputError
        A stress that is not a positive number, an unknown unit or
        material, or a pack without fracture faces along x.
    KeyboardInterrupt
        Ctrl-C, seen between checks (LAMMPS is closed first).

    Examples
    --------
    >>> import proppack
    >>> pack = proppack.lattice("sc", box=(3.0, 1.2, 1.2), diameter=0.6)
    >>> result = proppack.compact(pack, 4000, proppant="lightweight_ceramic", rock="sandstone")
    >>> result.converged, result.width < 3.0
    (True, True)
    >>> abs(result.stress / 4000 - 1) < 0.005  # Equilibrium's stress tolerance
    True
    >>> result  # doctest: +ELLIPSIS
    CompactionResult(stress=... psi (target 4000), width=2.9... mm, strain=1.3...%, embedment=(...) mm, steps=...)
    >>> result.pack.compaction["stress_unit"], result.pack.box[1:]
    ('psi', (1.2, 1.2))
    """
    return next(
        iter(
            compact_stages(
                pack,
                [stress],
                proppant=proppant,
                rock=rock,
                stress_unit=stress_unit,
                equilibrium=equilibrium,
                progress=progress,
                ranks=ranks,
            )
        )
    )


def compact_stages(
    pack: Packing,
    stresses: Sequence[float],
    *,
    proppant: Union[Material, str],
    rock: Union[Material, str],
    stress_unit: str = "psi",
    equilibrium: Equilibrium = Equilibrium(),
    progress: Union[bool, Callable[[float, float], Any], None] = None,
    ranks: int = 1,
) -> Iterator[CompactionResult]:
    """:func:`compact` to each stress in turn, in one LAMMPS run.

    Each stage starts from the pack at rest under the stage before, with its
    contacts' tangential history, as a lab cell is loaded step by step.
    Yields one :class:`CompactionResult` per stage. Bad input raises as
    :func:`compact` does, before LAMMPS starts. ``ranks`` as for
    :func:`compact`.

    Parameters
    ----------
    pack : Packing
        The pack, as for :func:`compact`.
    stresses : sequence of float
        The closure stresses, in ``stress_unit``, in the order of loading
        (at least one).
    proppant, rock : Material or str
        The grains' and the faces' materials, as for :func:`compact`.
    stress_unit, equilibrium, progress, ranks : optional
        As for :func:`compact` (``progress`` per stage).

    Yields
    ------
    CompactionResult
        One per stress, in order; each ``result.pack`` is the pack at rest
        under that stage.

    Raises
    ------
    ImportError
        The ``dem`` extra is not installed.
    InvalidInputError
        No stresses, or anything :func:`compact` refuses.
    KeyboardInterrupt
        Ctrl-C, as for :func:`compact`.

    Examples
    --------
    >>> import proppack
    >>> from proppack.dem import compact_stages
    >>> pack = proppack.lattice("sc", box=(3.0, 1.2, 1.2), diameter=0.6)
    >>> stages = list(compact_stages(pack, [2000, 4000], proppant="lightweight_ceramic", rock="sandstone",
    ...                              progress=False))
    >>> [stage.target for stage in stages], stages[1].width < stages[0].width < 3.0
    ([2000.0, 4000.0], True)
    """
    targets = [float(stress) for stress in stresses]
    if not targets:
        raise _proppack.InvalidInputError("stresses is empty: give at least one closure stress")
    targets_pa = [_proppack.stress_to_si(stress, stress_unit) for stress in targets]
    grain = resolve_material("proppant", proppant)
    face = resolve_material("rock", rock)
    if "x" in pack.periodic:
        raise _proppack.InvalidInputError(
            f"compaction presses the fracture faces x = 0 and x = width; this pack is periodic along "
            f"{pack.periodic!r} and has none along x"
        )
    if pack.n == 0:
        raise _proppack.InvalidInputError("compaction needs at least one grain; the pack is empty")
    if not isinstance(ranks, int) or isinstance(ranks, bool) or ranks < 1:
        raise _proppack.InvalidInputError(f"ranks {ranks!r} is invalid: must be a whole number at least 1")
    with tempfile.TemporaryDirectory(prefix="proppack-dem-") as scratch:
        if ranks == 1:
            stages = _stages_here(pack, grain, face, equilibrium, targets_pa, scratch)
        else:
            stages = _stages_on_ranks(pack, grain, face, equilibrium, targets_pa, scratch, ranks)
        next(stages)  # to the first yield, which takes the progress callback
        for target, target_pa in zip(targets, targets_pa):
            started = time.perf_counter()
            report, close_bar = resolve_stage_progress(progress, "stress", stress_unit, target)
            try:
                final, steps, converged = stages.send(lambda pa: report(_proppack.stress_from_si(pa, stress_unit)))
            finally:
                close_bar()
            yield _result(pack, final, grain, face, target, stress_unit, steps, converged, started)
        stages.close()


#: One stage's outcome: the state at rest (SI units), the steps, whether it converged.
_Stage = Tuple[Dict[str, Any], int, bool]


def _stages_here(
    pack: Packing, grain: Material, face: Material, equilibrium: Equilibrium, targets_pa: List[float], scratch: str
) -> Generator[_Stage, Callable[[float], Any], None]:
    """The stages in this process, on one MPI rank: send a progress callback, get a stage."""
    report = yield  # type: ignore[misc]
    data = os.path.join(scratch, "pack.data")
    pack.write(data, unit="m", density=grain.density)
    lmp = new_lammps(QUIET)
    try:
        run = Run(lmp, pack, data, grain, face, equilibrium)
        for target_pa in targets_pa:
            run.retarget(target_pa)
            steps, converged = run.until_rest(report)
            final = run.state(scratch)
            read_pairs(final)
            report = yield final, steps, converged
    finally:
        lmp.close()


def _stages_on_ranks(
    pack: Packing,
    grain: Material,
    face: Material,
    equilibrium: Equilibrium,
    targets_pa: List[float],
    scratch: str,
    ranks: int,
) -> Generator[_Stage, Callable[[float], Any], None]:
    """The stages on ``ranks`` MPI ranks: the mpich wheel's ``mpiexec`` runs
    :mod:`proppack.dem._worker`, which reports each check's stress and each
    stage's state on its standard output and in ``scratch``."""
    from . import _worker

    report = yield  # type: ignore[misc]
    spec = _worker.write_spec(pack, grain, face, equilibrium, targets_pa, scratch)
    command = [_worker.mpiexec(), "-n", str(ranks), sys.executable, "-m", "proppack.dem._worker", spec]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert process.stdout is not None
        for line in process.stdout:
            kind, _, value = line.partition(" ")
            if kind == _worker.PROGRESS:
                report(float(value))
            elif kind == _worker.STAGE:
                final, steps, converged = _worker.read_stage(scratch, int(value))
                report = yield final, steps, converged
        if process.wait() != 0:
            detail = process.stderr.read() if process.stderr is not None else ""
            raise RuntimeError(f"LAMMPS on {ranks} MPI ranks failed (exit {process.returncode}): {detail[-2000:]}")
    finally:
        if process.poll() is None:
            process.terminate()
            process.wait()


def _result(
    pack: Packing,
    final: Dict[str, Any],
    grain: Material,
    face: Material,
    target: float,
    stress_unit: str,
    steps: int,
    converged: bool,
    started: float,
) -> CompactionResult:
    unit = pack.unit

    def back(values: Any) -> np.ndarray:
        array = np.asarray(values, dtype=np.float64)
        return _proppack.convert_lengths(array.ravel(), "m", unit).reshape(array.shape)

    x, radius, width = final["x"], final["radius"], final["width"]
    # Embedment: the rock's share of each grain-face approach.
    c_grain = (1 - grain.poisson_ratio**2) / grain.youngs_modulus
    c_rock = (1 - face.poisson_ratio**2) / face.youngs_modulus
    share = c_rock / (c_grain + c_rock)
    depth_lo = (radius - x[:, 0])[final["touch_lo"]]
    depth_hi = (radius - (width - x[:, 0]))[final["touch_hi"]]
    embedment = tuple(
        float(back([share * np.mean(np.clip(d, 0, None))])[0]) if d.size else 0.0 for d in (depth_lo, depth_hi)
    )
    pairs = final["pairs"]
    # Each pair once, lower index first, sorted: the same order on any number of ranks.
    keep = np.flatnonzero(pairs[:, 0] != pairs[:, 1])
    pairs = np.sort(pairs[keep], axis=1)
    order = np.lexsort((pairs[:, 1], pairs[:, 0]))
    pairs, keep = pairs[order], keep[order]
    r_i, r_j = radius[pairs[:, 0]], radius[pairs[:, 1]]
    overlap_m = np.clip(r_i + r_j - final["dist"][keep], 0, None)
    smaller = 2 * np.minimum(r_i, r_j)
    wall_overlap = np.concatenate([depth_lo / (2 * radius[final["touch_lo"]]), depth_hi / (2 * radius[final["touch_hi"]])])
    ratios = np.concatenate([overlap_m / smaller, wall_overlap]) if overlap_m.size or wall_overlap.size else np.zeros(1)
    max_overlap = float(np.max(ratios)) if ratios.size else 0.0
    box = back([width, *[float(s) for s in _proppack.convert_lengths(np.asarray(pack.box[1:]), unit, "m")]])
    centers = back(x)
    radii = back(radius)
    state = dict(_proppack.from_arrays(centers, radii, tuple(float(s) for s in box), unit, periodic=pack.periodic))
    state["density"] = grain.density
    state["loading"] = pack.loading
    stress_value = _proppack.stress_from_si(final["stress"], stress_unit)
    state["compaction"] = {
        "stress": stress_value,
        "stress_unit": stress_unit,
        "target": target,
        "proppant": grain.to_dict(),
        "rock": face.to_dict(),
        "converged": converged,
    }
    compacted = Packing._from_state(state)
    width_unit = float(box[0])
    return CompactionResult(
        pack=compacted,
        width=width_unit,
        strain=1.0 - width_unit / pack.box[0],
        stress=stress_value,
        target=target,
        stress_unit=stress_unit,
        embedment=embedment,  # type: ignore[arg-type]
        contacts={
            "pairs": pairs,
            "normal": final["normal"][keep],
            "tangential": final["tangential"][keep],
            "overlap": back(overlap_m),
        },
        steps=steps,
        converged=converged,
        hertz_valid=max_overlap <= _model.HERTZ_VALID_OVERLAP,
        max_overlap=max_overlap,
        seconds=time.perf_counter() - started,
    )
