"""``proppack.analyze`` and ``proppack.plot_profiles``: everything about a pack in one dict, and its picture."""

from __future__ import annotations

import json
import os
from typing import Any, Dict, List, Mapping, Optional, Union

import numpy as np

from . import _proppack
from ._packing import Packing
from ._records import Record
from ._results import quantity

__all__ = ["Report", "analyze", "plot_profiles"]

# The serialised names of the core's length units, and their symbols (the core's table).
_UNIT_SYMBOLS: Dict[str, str] = dict(_proppack.UNIT_SYMBOLS)


class Report(Record):
    """What :func:`analyze` finds: the core's report, read as attributes or keys.

    Every section is an attribute and a key (``report.porosity.bulk`` is
    ``report["porosity"]["bulk"]``); sections are records too, profiles and
    the coordination histogram numpy arrays, undefined numbers ``None``.
    :meth:`to_dict` gives plain dicts, :meth:`to_json` the core's JSON (as
    ``proppack analyze --json`` prints it), and the ``repr`` the key numbers
    with their units, each permeability estimate labelled by its model
    (``kozeny_carman``, and ``lbm`` when :func:`analyze` ran the flow solver).
    """

    __slots__ = ()

    def _summary(self) -> List[str]:
        if "porosity" not in self._data or "count" not in self._data:
            return super()._summary()
        unit = _UNIT_SYMBOLS.get(str(self._data.get("length_unit")), "")
        porosity = self._data["porosity"]
        k = (self._data.get("permeability") or {}).get("bulk") or {}
        d = self._data.get("diameters") or {}
        lbm = (self._data.get("permeability") or {}).get("lbm")
        # Each estimate is labelled by its model, k and k w of one model together.
        estimates = [("kozeny_carman", k)] + ([] if lbm is None else [("lbm", lbm)])
        return [
            f"n={self._data['count']}",
            f"porosity={quantity(porosity.get('whole_box'), '.4f')} (bulk {quantity(porosity.get('bulk'), '.4f')})",
            f"d32={quantity(d.get('sauter'), '.4g', unit)}",
            *(
                f"{name}=(k={quantity(e.get('darcy'), '.4g', 'D')}, "
                f"k w={quantity(e.get('conductivity_md_ft'), '.4g', 'mD.ft')})"
                for name, e in estimates
            ),
        ]


def analyze(
    pack: Packing,
    *,
    unit: Optional[str] = None,
    bulk_margin: float = _proppack.DEFAULT_BULK_MARGIN_DIAMETERS,
    profile_bin: Optional[float] = None,
    coordination_tolerance: Optional[float] = None,
    flow: Optional[Mapping[str, Any]] = None,
) -> Report:
    """Porosities, profiles, contacts, permeability and conductivity of a pack.

    The :class:`Report` is the core's report, with the same keys (and
    attributes) as ``proppack analyze --json`` prints; numbers are floats and ints, undefined ones ``None``,
    and the profiles and the coordination histogram numpy arrays. Every step
    is exact and ``O(n)``; the GIL is released while it runs.

    Parameters
    ----------
    pack : Packing
        Any pack (simulated, read from a file or built from arrays).
    unit : str, optional
        The unit of the report's lengths; default the pack's own
        (:attr:`Packing.unit`). Another unit converts the pack first, so the
        permeability (m^2, darcy) and the conductivity never depend on it.
    bulk_margin : float, optional
        The bulk region lies this many Sauter mean diameters from every side
        wall, the floor and the top of the pack (default 2).
    profile_bin : float, optional
        Bin width of the profiles, in the report's unit (default a twentieth
        of the Sauter mean diameter).
    coordination_tolerance : float, optional
        Surfaces closer than this fraction of the largest diameter touch,
        for the coordination numbers (default 1e-6, as ``pack.contacts()``;
        not the checker's ``contact_tolerance`` of ``pack.inspect()``, 1e-9,
        which decides what may hold a sphere).
    flow : dict, optional
        Also compute the lattice-Boltzmann permeability of the pore space:
        the keywords of :func:`proppack.permeability` (``{}`` for its
        defaults, ``dict(axis="z", resolution=8)``, ...). The result goes to
        ``permeability.lbm`` beside the Kozeny-Carman estimates.

    Returns
    -------
    Report
        - ``count``, ``fracture`` (``width``, ``height``, ``length``),
          ``length_unit`` (``"millimetre"``, ...), ``top_of_pack``;
        - ``diameters``: ``min``, ``max``, ``mean``, ``sauter`` (``None`` for
          an empty pack);
        - ``porosity``: ``whole_box``, ``pack`` (floor to the top of the
          pack), ``bulk``, their regions (``{"lo": [x, y, z], "hi": [...]}``)
          and ``bulk_margin_diameters``;
        - ``profiles``: ``x``, ``y``, ``z``, each with ``axis``,
          ``bin_width`` and arrays ``edges`` (``k + 1``), ``centers`` and
          ``porosity`` (``k``);
        - ``contacts``: ``tolerance``, ``sphere_contacts``,
          ``wall_contacts``, ``histogram`` (int64 array: spheres with each
          coordination number), ``mean_coordination``,
          ``bulk_mean_coordination``, ``isolated``;
        - ``permeability``: ``pack`` and ``bulk``, each ``None`` or a dict of
          the Kozeny-Carman ``k = d32^2 eps^3 / (180 (1 - eps)^2)`` from that
          porosity: ``porosity``, ``diameter_m``, ``width_m``, ``m2``,
          ``darcy``, ``millidarcy``, ``conductivity_md_ft`` and
          ``conductivity_d_cm`` (``k`` times the fracture width); with
          ``flow``, ``lbm``: the :class:`FlowResult` of
          :func:`proppack.permeability` as a dict (``darcy``,
          ``conductivity_md_ft``, ``converged``, ...).

    Raises
    ------
    InvalidInputError
        A negative margin, bin width or tolerance, or an unknown unit.

    Examples
    --------
    >>> import proppack
    >>> pack = proppack.simulate(4.0, 4.0, 4.0, 0.6, seed=1)
    >>> report = proppack.analyze(pack)
    >>> 0 < report.porosity.bulk < report["porosity"]["whole_box"] < 1
    True
    >>> report.permeability.bulk.darcy > 0
    True
    >>> report  # doctest: +ELLIPSIS
    Report(n=..., porosity=0.4... (bulk 0.3...), d32=0.6 mm, kozeny_carman=(k=... D, k w=... mD.ft))
    """
    report: Dict[str, Any] = json.loads(
        _proppack.analyze(
            pack, unit=unit, bulk_margin=bulk_margin, profile_bin=profile_bin, coordination_tolerance=coordination_tolerance
        )
    )
    for profile in report["profiles"].values():
        for key in ("edges", "centers", "porosity"):
            profile[key] = np.asarray(profile[key], dtype=np.float64)
    contacts = report["contacts"]
    contacts["histogram"] = np.asarray(contacts["histogram"], dtype=np.int64)
    if flow is not None:
        from ._flow import permeability

        report["permeability"]["lbm"] = permeability(pack, **dict(flow)).to_dict()
    return Report(report)


def matplotlib_figure(who: str) -> Any:
    """matplotlib's ``Figure`` class (figures without pyplot, so no window opens), or an
    ImportError naming ``who`` and the install command."""
    try:
        from matplotlib.figure import Figure
    except ImportError as err:
        raise ImportError(
            f"{who} needs matplotlib, which is not installed: pip install matplotlib (or pip install 'proppack[plot]')"
        ) from err
    return Figure


def plot_profiles(
    pack_or_report: Union[Packing, Mapping[str, Any]],
    path: Union[str, "os.PathLike[str]", None] = None,
) -> Any:
    """Plot the porosity profiles along x, y and z (needs matplotlib).

    One panel per axis, the exact slab porosity against the position, with
    the bulk porosity dashed and the whole-pack porosity dotted: the wall
    effect shows as the oscillations near ``x = 0`` and ``x = width``.

    Parameters
    ----------
    pack_or_report : Packing or dict
        A pack (analysed with the defaults of :func:`analyze`) or a report
        from :func:`analyze`.
    path : str or os.PathLike, optional
        Save the figure there (PNG, or any format matplotlib knows by the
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
    >>> import os, tempfile, proppack
    >>> pack = proppack.simulate(width=3.0, height=3.0, length=3.0, diameter=0.6, seed=1)
    >>> figure = proppack.plot_profiles(pack)
    >>> [ax.get_ylabel() for ax in figure.axes]
    ['porosity', 'porosity', 'porosity']
    >>> figure = proppack.plot_profiles(proppack.analyze(pack, profile_bin=0.1))  # from a report

    Saving (about a second to render, so not run here):

    >>> path = os.path.join(tempfile.mkdtemp(), "profiles.png")
    >>> figure = proppack.plot_profiles(pack, path)  # doctest: +SKIP
    """
    Figure = matplotlib_figure("proppack.plot_profiles")
    report = analyze(pack_or_report) if isinstance(pack_or_report, Packing) else pack_or_report
    unit = _UNIT_SYMBOLS.get(str(report.get("length_unit", "")), "")
    porosity = report["porosity"]
    figure = Figure(figsize=(8.0, 8.5), layout="constrained")
    axes = figure.subplots(3, 1)
    names = {"x": "x (across the width)", "y": "y (along the height)", "z": "z (deposition direction)"}
    for ax, axis in zip(axes, _proppack.AXIS_NAMES):
        profile = report["profiles"][axis]
        ax.plot(profile["centers"], profile["porosity"], color="tab:blue", lw=1.2, label="slab porosity")
        if porosity.get("bulk") is not None:
            ax.axhline(porosity["bulk"], color="tab:orange", ls="--", lw=1.2, label=f"bulk {porosity['bulk']:.4f}")
        if porosity.get("pack") is not None:
            ax.axhline(porosity["pack"], color="tab:gray", ls=":", lw=1.2, label=f"whole pack {porosity['pack']:.4f}")
        ax.set_xlim(float(profile["edges"][0]), float(profile["edges"][-1]))
        ax.set_ylim(0.0, 1.0)
        ax.set_xlabel(f"{names[axis]} [{unit}]" if unit else names[axis])
        ax.set_ylabel("porosity")
        ax.grid(True, color="0.9")
    axes[0].legend(loc="upper center", ncol=3, fontsize="small")
    figure.suptitle(f"Porosity profiles of {report['count']:,} spheres")
    if path is not None:
        figure.savefig(os.fspath(path), dpi=100)
    return figure
