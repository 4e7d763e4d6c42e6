"""``proppack.permeability``: lattice-Boltzmann permeability of the pore space."""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Any, Callable, List, Optional, Sequence, Tuple, Union

from . import _proppack
from ._packing import Packing
from ._progress import FlowBar, resolve
from ._results import Result

if TYPE_CHECKING:  # pragma: no cover
    import pyvista

__all__ = ["FlowResult", "permeability", "FLOW_DEFAULTS"]

#: The core's defaults of every flow option (``axis``, ``resolution``,
#: ``boundary``, ``tau``, ``tolerance``, ``max_steps``, ``margin``,
#: ``sample``, ``buffer``, ``node_limit``, ``storage``); options left as ``None`` take these.
FLOW_DEFAULTS = dict(_proppack.flow_defaults())

FlowProgressCallback = Callable[[int, int, float, float, Optional[int]], Any]

@dataclasses.dataclass(frozen=True, repr=False)
class FlowResult(Result):
    """A permeability and how it was obtained.

    ``k`` (the pack's length unit squared), ``k_m2``, ``darcy``,
    ``millidarcy`` and, for fracture packs (walls at ``x = 0`` and
    ``x = width``), ``conductivity_md_ft`` and ``conductivity_d_cm`` are
    ``None`` unless the run converged (``converged``; ``status`` says how it
    ended: ``"converged"``, ``"no_path"`` (no fluid path: ``k = 0``),
    ``"step_limit"`` or ``"interrupted"``). ``k_last`` is the last estimate,
    for diagnostics only.
    """

    axis: str
    status: str
    converged: bool
    k: Optional[float]
    k_last: float
    k_m2: Optional[float]
    darcy: Optional[float]
    millidarcy: Optional[float]
    conductivity_md_ft: Optional[float]
    conductivity_d_cm: Optional[float]
    unit: str
    width: Optional[float]
    porosity: float
    node_porosity: float
    resolution: float
    spacing: float
    nodes: Tuple[int, int, int]
    fluid_nodes: int
    """Fluid nodes simulated: the pore space that carries flow along the axis."""
    closed_nodes: int
    """Fluid nodes left out: closed pockets and pore space not connected across the window
    along the axis, at rest in the steady state (counted in ``node_porosity``)."""
    boundary: str
    storage: str
    """The precision the populations were stored in: ``"f32"`` or ``"f64"``."""
    sample: Optional[str]
    """How the window along the flow was made periodic: ``"mirror"`` or
    ``"buffers"``; ``None`` when the pack is periodic along the flow."""
    window: Tuple[Tuple[float, float], ...]
    tau: float
    steps: int
    seconds: float
    mlups: float
    reynolds: float
    mach: float
    bytes: int
    error_estimate: Optional[float]
    """The estimated relative error of ``k`` against the converged value (an
    infinitely fine lattice): an indication, not a bound. ``None`` without a
    positive permeability, and for packs without spheres."""
    error_basis: Optional[str]
    """How ``error_estimate`` was made: ``"convergence_rate"`` (from the
    resolution, ``proppack_flow::CONVERGENCE_RATE_COEFFICIENT / resolution^2``,
    the envelope of the errors measured on dense random packs, plus 3 % for
    halfway walls) or ``"coarser_run"`` (``richardson=True``:
    ``|k - k_extrapolated| / k_extrapolated``)."""
    velocity: Any = None
    """``(nx, ny, nz, 3)`` velocities in units of the superficial velocity
    (zero in the solid), when asked for with ``velocity=True``."""
    velocity_origin: Optional[Tuple[float, float, float]] = None
    velocity_spacing: Optional[float] = None
    k_extrapolated: Optional[float] = None
    """With ``richardson=True``: ``k`` extrapolated from this run and one at 2/3 of the resolution."""
    coarse_resolution: Optional[float] = None
    """With ``richardson=True``: the resolution of the second run."""

    def to_dict(self) -> dict:
        """The scalar fields as a dict (without the velocity field).

        Returns
        -------
        dict
            Every field but ``velocity``, ``velocity_origin`` and
            ``velocity_spacing``, by name (tuples stay tuples); what
            :func:`proppack.analyze` puts in ``permeability.lbm``.

        Examples
        --------
        >>> import proppack
        >>> result = proppack.permeability(proppack.lattice("sc"), resolution=6, progress=False)
        >>> fields = result.to_dict()
        >>> fields["status"], fields["nodes"], "velocity" in fields
        ('converged', (6, 6, 6), False)
        """
        out = dataclasses.asdict(self)
        for name in ("velocity", "velocity_origin", "velocity_spacing"):
            out.pop(name)
        return out

    def to_pyvista(self) -> "pyvista.ImageData":
        """The velocity field as a ``pyvista.ImageData`` (needs ``pip install 'proppack[viz]'``).

        One point per lattice node, at the node (cell centre: ``origin`` is
        ``velocity_origin`` plus half a spacing), spacing
        ``velocity_spacing``, both in the pack's unit (field data
        ``unit``); point arrays ``velocity`` (``(n, 3)``, in units of the
        superficial velocity, zero in the solid) and ``speed``. The same
        field as ``proppack permeability --field flow.vti``.

        Returns
        -------
        pyvista.ImageData
            ``nx * ny * nz`` points, one per node of :attr:`velocity`, with
            point arrays ``velocity`` and ``speed`` and field data ``unit``.

        Raises
        ------
        ValueError
            The run kept no velocity field (``permeability(..., velocity=True)``).
        ImportError
            pyvista is not installed.

        Examples
        --------
        >>> import proppack
        >>> result = proppack.permeability(proppack.lattice("sc"), resolution=6, velocity=True, progress=False)
        >>> result.velocity.shape
        (6, 6, 6, 3)
        >>> grid = result.to_pyvista()  # doctest: +SKIP
        >>> grid.n_points, grid["speed"].shape  # doctest: +SKIP
        (216, (216,))
        """
        from ._viz import velocity_to_pyvista

        return velocity_to_pyvista(self)

    def _summary(self) -> List[str]:
        unit = f"{self.unit}^2"
        if self.converged and self.darcy is not None:
            parts = [f"k={self.k:.4g} {unit} ({self.darcy:.4g} D)"]
            if self.conductivity_md_ft is not None:
                parts.append(f"conductivity={self.conductivity_md_ft:.4g} mD.ft")
            if self.error_basis == "coarser_run":
                parts.append(f"error_estimate={self.error_estimate:.2%} (coarser run, {self.coarse_resolution:.3g})")
            elif self.error_estimate is not None:
                parts.append(f"error_estimate={self.error_estimate:.1%} (convergence rate)")
        else:
            parts = [f"NO PERMEABILITY ({self.status}; last estimate {self.k_last:.4g} {unit})"]
        return [
            f"axis={self.axis}",
            *parts,
            f"porosity={self.porosity:.4f}",
            f"resolution={self.resolution:.3g}",
            self.boundary,
            f"steps={self.steps}",
            f"{self.seconds:.2f} s",
        ]


def permeability(
    pack: Packing,
    axis: Union[str, int] = "z",
    resolution: Optional[float] = None,
    boundary: Optional[str] = None,
    *,
    tau: Optional[float] = None,
    tolerance: Optional[float] = None,
    max_steps: Optional[int] = None,
    margin: Optional[float] = None,
    window: Optional[Sequence[float]] = None,
    sample: Optional[str] = None,
    buffer: Optional[float] = None,
    node_limit: Optional[int] = None,
    storage: Optional[str] = None,
    threads: Optional[int] = None,
    velocity: bool = False,
    richardson: bool = False,
    progress: Union[bool, FlowProgressCallback, None] = None,
) -> FlowResult:
    """Permeability of the pack's pore space along ``axis``, by lattice Boltzmann.

    D3Q19 two-relaxation-time Stokes flow driven by a body force, with the
    walls where the geometry puts them (``boundary="interpolated"``: exact
    wall distances on every cut link) or on the voxel image
    (``"halfway"`` bounce-back). Periodic axes of the pack stay periodic;
    along the flow (when the pack is walled there) and along z (floor and
    open top) a bulk window ``margin`` Sauter diameters from the ends is cut
    out and mirrored; other axes end at no-slip walls (the fracture faces).

    The GIL is released during the run; Ctrl-C stops it within a fraction of
    a second and raises ``KeyboardInterrupt``.

    Parameters
    ----------
    pack : Packing
        The pack (simulated, read, built from arrays, a :func:`proppack.lattice`
        or a compacted pack); its unit is the unit of ``k``.
    axis : "x", "y", "z" or 0, 1, 2
        Flow direction.
    resolution : float, optional
        Lattice nodes per Sauter mean diameter (default
        ``FLOW_DEFAULTS["resolution"]``); the spacing is adjusted so that
        periodic sides hold whole numbers of nodes (``result.resolution``).
    boundary : "interpolated" or "halfway", optional
        Where the no-slip surfaces of the solid lie: at the exact wall
        distance on every cut link (``"interpolated"``, the default
        ``FLOW_DEFAULTS["boundary"]``) or halfway between the nodes of the
        voxel image (``"halfway"`` bounce-back).
    tau : float, optional
        Relaxation time. The steady state does not depend on it, the number
        of steps does; by default (``None``) it is chosen from the geometry
        for the fewest steps, from 0.6 (packs sampled over many grains) to
        1.5 (single periodic cells); ``result.tau`` says which was used.
    tolerance, max_steps, margin, node_limit : optional
        Convergence tolerance (relative change of the mean flow over 50
        steps, three times in a row), step cap, bulk margin in diameters,
        and the largest lattice (nodes) accepted; defaults in
        ``FLOW_DEFAULTS``.
    window : (lo, hi), optional
        The sample window along the flow axis instead of the bulk.
    sample : "mirror" or "buffers", optional
        How the window along a walled flow axis is made periodic: the
        window and its mirror image (default), or the window between layers
        of free fluid ``buffer`` Sauter diameters long (``FLOW_DEFAULTS``), ``k``
        then from the window's own superficial velocity and pressure drop
        (docs/flow.md).
    buffer : float, optional
        With ``sample="buffers"``: the length of the layers of free fluid, in
        Sauter diameters (default ``FLOW_DEFAULTS["buffer"]``).
    storage : "f32" or "f64", optional
        The precision of the populations stored between steps (default
        ``FLOW_DEFAULTS["storage"]``, ``"f64"``; ``"f32"`` needs 30 % less
        memory and gives a ``k`` within 1e-5 of ``"f64"``'s, but cannot
        converge below a tolerance of about 1e-8; the arithmetic is fp64
        either way); ``result.storage`` says which was used.
    threads : int, optional
        Worker threads (default: one per core); results do not depend on it.
    velocity : bool
        Keep the velocity field (``result.velocity``).
    richardson : bool
        Also run at 2/3 of the resolution and extrapolate (second order):
        ``result.k_extrapolated`` and ``result.error_estimate``. The
        resolution must then be at least 6.
    progress : bool or callable
        ``True`` draws a bar on stderr (``None``, the default: when stderr is
        a terminal; ``False``: never); a callable gets
        ``(step, max_steps, residual, tolerance, expected_steps)`` every few
        milliseconds (``expected_steps``: the step at which the residual's
        trend reaches the tolerance, ``None`` until it falls steadily); with
        ``richardson=True`` both runs report, one after the other, and
        Ctrl-C stops both.

    Returns
    -------
    FlowResult
        ``k`` in the pack's unit squared, ``k_m2``, ``darcy``,
        ``millidarcy`` and, for packs with fracture faces (walls at ``x = 0``
        and ``x = width``), ``conductivity_md_ft`` and ``conductivity_d_cm``:
        all ``None`` unless ``converged`` (``status`` says how the run
        ended); with the lattice (``nodes``, ``spacing``, ``resolution``,
        ``window``), the porosities, ``tau``, ``steps`` and the timing.

    Raises
    ------
    OutOfMemoryError
        The lattice needs more memory than is available (also a
        ``MemoryError``): refused before it is allocated.
    InvalidInputError
        Bad options, or a lattice above ``node_limit`` or above the
        solver's limit of fluid nodes (its 32-bit indices).
    KeyboardInterrupt
        The run was interrupted (Ctrl-C).

    Examples
    --------
    A periodic unit cell (no fracture faces, so no conductivity):

    >>> import proppack
    >>> result = proppack.permeability(proppack.lattice("sc"), resolution=6, progress=False)
    >>> result.converged, result.status, result.conductivity_md_ft
    (True, 'converged', None)
    >>> result  # doctest: +ELLIPSIS
    FlowResult(axis=z, k=0.0017... mm^2 (18... D), error_estimate=19.4% (convergence rate), porosity=0.4764, resolution=6, interpolated, steps=..., ... s)

    A small fracture pack, along its length:

    >>> pack = proppack.simulate(width=3.0, height=3.0, length=3.0, diameter=0.6, seed=1)
    >>> flow = proppack.permeability(pack, "z", resolution=6, progress=False)
    >>> flow.converged, flow.darcy > 0, flow.conductivity_md_ft > 0
    (True, True, True)
    """
    callback, bar = resolve(progress, FlowBar)
    try:
        raw = _proppack.permeability(
            pack,
            axis=axis,
            resolution=resolution,
            boundary=boundary,
            tau=tau,
            tolerance=tolerance,
            max_steps=max_steps,
            margin=margin,
            window=window,
            sample=sample,
            buffer=buffer,
            node_limit=node_limit,
            storage=storage,
            threads=threads,
            velocity=velocity,
            richardson=richardson,
            progress=callback,
        )
    finally:
        if bar is not None:
            bar.close()
    raw["nodes"] = tuple(raw["nodes"])
    raw["window"] = tuple(tuple(w) for w in raw["window"])
    if raw.get("velocity_origin") is not None:
        raw["velocity_origin"] = tuple(raw["velocity_origin"])
    return FlowResult(**raw)
