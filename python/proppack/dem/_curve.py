"""``proppack.conductivity_curve``: conductivity against closure stress, loaded in stages."""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from .._analysis import matplotlib_figure
from .._flow import FlowResult, permeability
from .._materials import Material
from .._results import Result
from .._packing import Packing
from ._compact import CompactionResult, compact_stages
from ._model import Equilibrium

if TYPE_CHECKING:  # pragma: no cover
    import matplotlib.figure

__all__ = ["COLUMNS", "ConductivityCurve", "conductivity_curve"]

#: The columns of :meth:`ConductivityCurve.to_frame`, in order.
COLUMNS = (
    "stress",
    "width",
    "strain",
    "porosity",
    "embedment",
    "darcy",
    "conductivity_md_ft",
    "converged",
)

#: The closure stresses of an API RP 19D test, in psi: 2,000 to 10,000 in steps of 2,000.
DEFAULT_STRESSES = (2000.0, 4000.0, 6000.0, 8000.0, 10000.0)


@dataclasses.dataclass(frozen=True, repr=False)
class ConductivityCurve(Result):
    """Conductivity of one pack loaded in stages of closure stress.

    Attributes
    ----------
    stages : tuple of (CompactionResult, FlowResult)
        Each stage's compaction and the flow through the pack at rest there.
    stress_unit : str
        The unit of the stresses.
    unit : str
        The pack's length unit (of ``width`` and ``embedment``).
    """

    stages: Tuple[Tuple[CompactionResult, FlowResult], ...]
    stress_unit: str
    unit: str

    _columns = COLUMNS

    @property
    def rows(self) -> List[Dict[str, Any]]:
        """One dict per stage, with the keys :data:`COLUMNS`.

        ``stress`` is measured on the faces, in ``stress_unit``; ``width``
        and ``embedment`` (the mean of the two faces) in the pack's unit;
        ``porosity`` is the flow window's, with the union of the grains as
        the solid (each overlap counted once); ``darcy`` and ``conductivity_md_ft`` are ``None`` where
        the flow did not converge; ``converged`` is that of both runs.

        Returns
        -------
        list of dict
            One dict per stage, in the order of loading.

        Examples
        --------
        >>> import proppack
        >>> pack = proppack.lattice("sc", box=(1.8, 1.2, 3.0), diameter=0.6)
        >>> curve = proppack.conductivity_curve(pack, [2000, 4000], proppant="lightweight_ceramic",
        ...                                     rock="sandstone", flow=dict(resolution=6), progress=False)
        >>> rows = curve.rows
        >>> [row["converged"] for row in rows], rows[1]["width"] < rows[0]["width"] < 1.8
        ([True, True], True)
        """
        rows = []
        for compaction, flow in self.stages:
            rows.append(
                {
                    "stress": compaction.stress,
                    "width": compaction.width,
                    "strain": compaction.strain,
                    "porosity": flow.porosity,
                    "embedment": 0.5 * (compaction.embedment[0] + compaction.embedment[1]),
                    "darcy": flow.darcy,
                    "conductivity_md_ft": flow.conductivity_md_ft,
                    "converged": bool(compaction.converged and flow.converged),
                }
            )
        return rows

    def to_dict(self) -> Dict[str, List[Any]]:
        """The :meth:`rows` as a dict of columns (lists).

        Returns
        -------
        dict of str to list
            One list per name of :data:`COLUMNS`, in that order, one entry
            per stage.

        Examples
        --------
        >>> import proppack
        >>> pack = proppack.lattice("sc", box=(1.8, 1.2, 3.0), diameter=0.6)
        >>> curve = proppack.conductivity_curve(pack, [4000], proppant="lightweight_ceramic", rock="sandstone",
        ...                                     flow=dict(resolution=6), progress=False)
        >>> columns = curve.to_dict()
        >>> list(columns)
        ['stress', 'width', 'strain', 'porosity', 'embedment', 'darcy', 'conductivity_md_ft', 'converged']
        >>> columns["converged"]
        [True]
        """
        rows = self.rows
        return {column: [row[column] for row in rows] for column in COLUMNS}

    def plot(
        self,
        reference: Optional[Mapping[float, float]] = None,
        *,
        reference_label: str = "reference",
        path: Optional[str] = None,
    ) -> "matplotlib.figure.Figure":
        """The API RP 19D-style chart: conductivity (mD.ft, log axis) against closure stress.

        Parameters
        ----------
        reference : mapping of stress to conductivity, optional
            A curve to draw beside this one (a vendor sheet, a lab cell), in
            ``stress_unit`` and mD.ft.
        reference_label : str, optional
            Its legend entry.
        path : str, optional
            Save the figure there (any format matplotlib knows by the
            extension).

        Returns
        -------
        matplotlib.figure.Figure
            The figure (made without pyplot, so no window opens).

        Raises
        ------
        ImportError
            matplotlib is not installed (``pip install 'proppack[plot]'``).

        Examples
        --------
        >>> import proppack
        >>> pack = proppack.lattice("sc", box=(1.8, 1.2, 3.0), diameter=0.6)
        >>> curve = proppack.conductivity_curve(pack, [4000], proppant="lightweight_ceramic", rock="sandstone",
        ...                                     flow=dict(resolution=6), progress=False)
        >>> figure = curve.plot(reference={2000.0: 4000.0, 4000.0: 3500.0}, reference_label="vendor sheet")
        >>> ax = figure.axes[0]
        >>> ax.get_yscale(), ax.get_xlabel(), len(ax.get_lines())
        ('log', 'closure stress (psi)', 2)
        """
        figure = matplotlib_figure("ConductivityCurve.plot")(figsize=(6.4, 4.8), layout="constrained")
        ax = figure.add_subplot()
        rows = [row for row in self.rows if row["conductivity_md_ft"] is not None]
        ax.plot(
            [row["stress"] for row in rows],
            [row["conductivity_md_ft"] for row in rows],
            "o-",
            label="proppack (elastic DEM + lattice Boltzmann)",
        )
        if reference:
            stresses = sorted(reference)
            ax.plot(stresses, [reference[s] for s in stresses], "s--", label=reference_label)
        ax.set_yscale("log")
        ax.set_xlabel(f"closure stress ({self.stress_unit})")
        ax.set_ylabel("conductivity (mD.ft)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
        if path is not None:
            figure.savefig(path)
        return figure

    def _summary(self) -> List[str]:
        parts = []
        for row in self.rows:
            c = row["conductivity_md_ft"]
            shown = f"{c:,.0f} mD.ft" if c is not None else "NOT CONVERGED"
            parts.append(f"{row['stress']:,.0f} {self.stress_unit}: {shown}")
        return ["; ".join(parts)]


def conductivity_curve(
    pack: Packing,
    stresses: Sequence[float] = DEFAULT_STRESSES,
    stress_unit: str = "psi",
    *,
    proppant: Union[Material, str],
    rock: Union[Material, str],
    flow: Optional[Mapping[str, Any]] = None,
    equilibrium: Equilibrium = Equilibrium(),
    progress: Union[bool, Callable[[float, float], Any], None] = None,
) -> ConductivityCurve:
    """Conductivity against closure stress: load in stages, flow at each.

    The pack is pressed to each stress in turn (:func:`proppack.compact`),
    each stage from the previous one in the same LAMMPS run, as a lab cell
    is loaded; at each, :func:`proppack.permeability` gives ``k`` and the
    conductivity ``k w`` of the pack at rest there. The model is elastic,
    so the curve is an upper bound of a lab cell's: crushing, fines and
    time at temperature are not modelled.

    Parameters
    ----------
    pack : Packing
        The pack, with fracture faces at x = 0 and x = width.
    stresses : sequence of float, optional
        The closure stresses, in order of loading (2,000 to 10,000 psi by
        default, as in API RP 19D).
    stress_unit : {"psi", "Pa", "kPa", "MPa"}, optional
        Their unit.
    proppant, rock : Material or str
        As for :func:`proppack.compact`.
    flow : dict, optional
        Keyword arguments of :func:`proppack.permeability` (``axis``,
        ``resolution``, ...); the flow runs along the fracture, z, by default.
    equilibrium : Equilibrium, optional
        When each stage counts as at rest.
    progress : bool or callable, optional
        As for :func:`proppack.compact`, per stage.

    Returns
    -------
    ConductivityCurve
        ``stages``: each stage's :class:`CompactionResult` and
        :class:`~proppack.FlowResult`, in the order of loading; its
        :meth:`~ConductivityCurve.rows`, ``table`` and
        :meth:`~ConductivityCurve.plot` give the curve.

    Raises
    ------
    ImportError
        Without the ``dem`` extra.
    InvalidInputError
        As :func:`proppack.compact`, or a bad flow option.

    Examples
    --------
    >>> import proppack
    >>> pack = proppack.lattice("sc", box=(1.8, 1.2, 3.0), diameter=0.6)
    >>> curve = proppack.conductivity_curve(pack, [2000, 4000], proppant="lightweight_ceramic",
    ...                                     rock="sandstone", flow=dict(resolution=6))
    >>> curve  # doctest: +ELLIPSIS
    ConductivityCurve(... psi: ... mD.ft; ... psi: ... mD.ft)
    >>> compaction, flow = curve.stages[-1]
    >>> compaction.converged, flow.converged, flow.conductivity_md_ft > 0
    (True, True, True)
    """
    flow_options = dict(flow or {})
    stages = []
    for compaction in compact_stages(
        pack,
        stresses,
        proppant=proppant,
        rock=rock,
        stress_unit=stress_unit,
        equilibrium=equilibrium,
        progress=progress,
    ):
        stages.append((compaction, permeability(compaction.pack, **flow_options)))
    return ConductivityCurve(stages=tuple(stages), stress_unit=stress_unit, unit=pack.unit)
