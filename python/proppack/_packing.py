"""The :class:`Packing` result type: numpy arrays and a summary."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any, ClassVar, Dict, List, Optional, Tuple, Union

import numpy as np

from . import _proppack
from ._measures import PackMeasures
from ._records import CheckReport

if TYPE_CHECKING:  # pragma: no cover
    import pyvista

__all__ = ["Packing", "RULE_NAMES", "WALL_NAMES"]

#: Name of each placement rule, indexed by the codes of :attr:`Packing.rules`.
RULE_NAMES: Tuple[str, ...] = _proppack.RULE_NAMES

#: Name of each box face that can hold a sphere; :attr:`Packing.supports`
#: codes face ``k`` as ``-2 - k``.
WALL_NAMES: Tuple[str, ...] = _proppack.WALL_NAMES

_ARRAYS = ("centers", "radii", "rules", "supports")
_STATE_VERSION = 1


class Packing(PackMeasures):
    """A packing of spheres in the box ``[0, W] x [0, H] x [0, L]``.

    Build one with :func:`proppack.simulate`, :func:`proppack.read` or
    :meth:`Packing.from_arrays`; write it with :meth:`write`, analyse it
    with :meth:`porosity`, :meth:`bulk_porosity`, :meth:`profile`,
    :meth:`contacts`, :meth:`voxelize` and :func:`proppack.analyze`.
    The arrays are parallel (sphere ``i`` has ``centers[i]``, ``radii[i]``,
    ``rules[i]`` and ``supports[i]``) and read-only, so that they always agree
    with the summary; copy them (``pack.centers.copy()``) to edit, and build a
    new pack with :meth:`from_arrays` to check the result.

    Packings pickle (arrays and summary only), so they can be sent to other
    processes or saved.

    Attributes
    ----------
    centers : numpy.ndarray
        ``(n, 3)`` float64 sphere centres ``(x, y, z)``: x across the fracture
        width, y along its height, z along its length (the deposition
        direction, from the floor ``z = 0``).
    radii : numpy.ndarray
        ``(n,)`` float64 sphere radii.
    rules : numpy.ndarray
        ``(n,)`` uint8 code of the rule that placed each sphere; names in
        :attr:`rule_names` (``proppack.RULE_NAMES``), e.g. ``"corner"``,
        ``"three_spheres"``, ``"imported"`` for packs built from arrays.
    supports : numpy.ndarray
        ``(n, 3)`` int64: what each sphere rests on. A code ``j >= 0`` is
        sphere ``j``, ``-1`` is no support (unused slot), and ``-2 - k`` is
        the box face ``wall_names[k]`` (``-2`` the floor, ``-3`` x_min,
        ``-4`` x_max, ``-5`` y_min, ``-6`` y_max). All ``-1`` for imported
        packs.
    box : tuple of float
        The box sizes ``(width, height, length)``.
    unit : str
        The unit of every length (box, centres, radii): ``"mm"`` (default),
        ``"m"``, ``"cm"``, ``"um"``, ``"in"`` or ``"ft"``. Analysis and the
        file writers use it; every file format records it.
    top : str
        ``"contained"`` (spheres lie wholly below the top face) or
        ``"center_inside"`` (only their centres do).
    periodic : str
        The axes that wrap around, as letters: ``""`` (walls on every face,
        the default of :func:`proppack.simulate`), ``"y"`` (a slice simulated
        with ``periodic="y"``) or ``"xyz"`` (a unit cell of
        :func:`proppack.lattice`). Along a periodic axis the checker and the
        analysis count the images of the spheres across the faces.
    summary : dict
        ``count``, ``bottom_count``, ``solid_fraction``, ``elapsed_seconds``,
        ``seed``, ``seed_dependent``, ``stop`` (``"full"``, ``"max_particles"``
        or ``"imported"``), and ``classes``: one dict per size class, largest
        first, with ``diameter``, ``requested_number_fraction``,
        ``requested_mass_fraction``, ``count``, ``number_fraction`` and
        ``mass_fraction`` (achieved); empty for imported packs.

    Examples
    --------
    >>> import pickle, proppack
    >>> pack = proppack.simulate(width=3.0, height=3.0, length=3.0, diameter=0.6, seed=1)
    >>> pack  # doctest: +ELLIPSIS
    Packing(n=..., box=(3, 3, 3) mm, solid_fraction=0.4..., seed=1, stop='full')
    >>> len(pack) == pack.n == pack.centers.shape[0], pack.box, pack.unit
    (True, (3.0, 3.0, 3.0), 'mm')
    >>> pack.centers.flags.writeable
    False
    >>> pickle.loads(pickle.dumps(pack)).centers.tolist() == pack.centers.tolist()
    True
    """

    __slots__ = ("_box", "_centers", "_radii", "_rules", "_supports", "_top", "_unit", "_periodic", "_summary", "_density", "_loading", "_compaction")

    #: Name of each placement rule, indexed by the codes of :attr:`rules`.
    rule_names: ClassVar[Tuple[str, ...]] = RULE_NAMES
    #: Name of each box face, indexed by ``-2 - code`` of :attr:`supports`.
    wall_names: ClassVar[Tuple[str, ...]] = WALL_NAMES

    _box: Tuple[float, float, float]
    _centers: np.ndarray
    _radii: np.ndarray
    _rules: np.ndarray
    _supports: np.ndarray
    _top: str
    _unit: str
    _periodic: str
    _summary: Dict[str, Any]
    _density: Optional[float]
    _loading: Optional[Dict[str, Any]]
    _compaction: Optional[Dict[str, Any]]

    def __init__(self) -> None:
        raise TypeError("build a Packing with proppack.simulate(...) or Packing.from_arrays(centers, radii, box)")

    @classmethod
    def _from_state(cls, state: Dict[str, Any]) -> "Packing":
        pack = object.__new__(cls)
        pack.__setstate__(state)
        return pack

    @classmethod
    def from_arrays(cls, centers: Any, radii: Any, box: Any, *, unit: str = "mm", periodic: str = "") -> "Packing":
        """A pack of spheres made elsewhere, to check or analyse.

        Parameters
        ----------
        centers : array_like
            ``(n, 3)`` sphere centres (converted to float64 and copied).
        radii : array_like
            ``(n,)`` sphere radii.
        box : sequence of 3 floats
            ``(width, height, length)`` of the box ``[0, W] x [0, H] x [0, L]``.
        unit : str, optional
            The unit of the lengths: ``"mm"`` (default), ``"m"``, ``"cm"``,
            ``"um"``, ``"in"`` or ``"ft"``.
        periodic : str
            The axes that wrap around, as letters (``"xyz"``, ``"xy"``, ...);
            default ``""``: walls on every face.

        Returns
        -------
        Packing
            Every sphere has the rule ``"imported"`` and no recorded supports;
            :meth:`check` finds the supports from the contacts itself.

        Raises
        ------
        InvalidInputError
            Arrays of the wrong shape or length, a non-finite centre, a radius
            that is not a positive finite number, or an invalid box.

        Examples
        --------
        >>> import proppack
        >>> pack = proppack.Packing.from_arrays([[0.5, 0.5, 0.5]], [0.5], (1.0, 1.0, 1.0))
        >>> pack.n
        1
        >>> pack.check()
        """
        return cls._from_state(_proppack.from_arrays(centers, radii, box, unit, periodic=periodic))

    # Pickling: the state is plain arrays and values, versioned so that later
    # releases can read packs pickled by this one.
    def __getstate__(self) -> Dict[str, Any]:
        return {
            "version": _STATE_VERSION,
            "box": self._box,
            "centers": self._centers,
            "radii": self._radii,
            "rules": self._rules,
            "supports": self._supports,
            "top": self._top,
            "unit": self._unit,
            "periodic": self._periodic,
            "summary": self.summary,
            "density": self._density,
            "loading": self.loading,
            "compaction": self.compaction,
        }

    def __setstate__(self, state: Dict[str, Any]) -> None:
        version = state.get("version", _STATE_VERSION)
        if version > _STATE_VERSION:
            raise _proppack.InvalidInputError(
                f"pickled Packing has state version {version}, newer than this proppack understands ({_STATE_VERSION})"
            )
        arrays = {}
        for name, dtype in zip(_ARRAYS, (np.float64, np.float64, np.uint8, np.int64)):
            # No copy: the arrays come fresh from Rust or from unpickling (or
            # are the read-only arrays of another pack, for copy.copy).
            array = np.asarray(state[name], dtype=dtype)
            array.flags.writeable = False
            arrays[name] = array
        self._centers = arrays["centers"]
        self._radii = arrays["radii"]
        self._rules = arrays["rules"]
        self._supports = arrays["supports"]
        self._box = tuple(float(side) for side in state["box"])  # type: ignore[assignment]
        self._top = str(state["top"])
        # Packs pickled before packs carried their unit are in millimetres.
        self._unit = str(state.get("unit", "mm"))
        # Packs pickled before periodic packs existed have walls on every face.
        self._periodic = str(state.get("periodic", ""))
        self._summary = dict(state["summary"])
        # Packs pickled before size classes existed have none recorded.
        self._summary.setdefault("classes", [])
        # Packs pickled before loadings existed record no grain density.
        density = state.get("density")
        self._density = None if density is None else float(density)
        loading = state.get("loading")
        self._loading = None if loading is None else dict(loading)
        compaction = state.get("compaction")
        self._compaction = None if compaction is None else dict(compaction)

    @property
    def centers(self) -> np.ndarray:
        """``(n, 3)`` float64 sphere centres (read-only)."""
        return self._centers

    @property
    def radii(self) -> np.ndarray:
        """``(n,)`` float64 sphere radii (read-only)."""
        return self._radii

    @property
    def rules(self) -> np.ndarray:
        """``(n,)`` uint8 placement rule codes; names in :attr:`rule_names`."""
        return self._rules

    @property
    def supports(self) -> np.ndarray:
        """``(n, 3)`` int64 support codes: sphere ``j >= 0``, ``-1`` none, ``-2 - k`` face ``wall_names[k]``."""
        return self._supports

    @property
    def box(self) -> Tuple[float, float, float]:
        """The box sizes ``(width, height, length)``."""
        return self._box

    @property
    def unit(self) -> str:
        """The unit of every length of the pack: ``"mm"``, ``"m"``, ``"cm"``, ``"um"``, ``"in"`` or ``"ft"``."""
        return self._unit

    @property
    def top(self) -> str:
        """``"contained"`` or ``"center_inside"``: how far the top spheres may reach."""
        return self._top

    @property
    def periodic(self) -> str:
        """The periodic axes as letters: ``""`` (none, walls on every face), ``"y"`` (a slice
        simulated with ``periodic="y"``) or ``"xyz"`` (a lattice unit cell)."""
        return self._periodic

    @property
    def summary(self) -> Dict[str, Any]:
        """Summary numbers (a copy): count, bottom_count, solid_fraction, elapsed_seconds, seed, seed_dependent, stop, classes.

        Examples
        --------
        >>> import proppack
        >>> pack = proppack.simulate(width=3.0, height=3.0, length=3.0, diameter=0.6, seed=1)
        >>> summary = pack.summary
        >>> summary["count"] == pack.n, summary["stop"], summary["seed"]
        (True, 'full', 1)
        >>> [c["diameter"] for c in summary["classes"]]
        [0.6]
        """
        summary = dict(self._summary)
        summary["classes"] = [dict(c) for c in summary["classes"]]
        return summary

    @property
    def n(self) -> int:
        """Number of spheres."""
        return int(self._radii.shape[0])

    def __len__(self) -> int:
        return self.n

    @property
    def solid_fraction(self) -> float:
        """Total sphere volume divided by the box volume."""
        # + 0.0 turns the -0.0 of an empty pack into 0.0.
        return float(self._summary["solid_fraction"]) + 0.0

    @property
    def seed(self) -> int:
        """The seed the pack was built with (0 for imported packs)."""
        return int(self._summary["seed"])

    @property
    def bottom_count(self) -> int:
        """Number of spheres in the bottom layer (0 for imported packs)."""
        return int(self._summary["bottom_count"])

    @property
    def seed_dependent(self) -> bool:
        """Whether another seed would give another pack (``False`` when the bottom edges have no slack)."""
        return bool(self._summary["seed_dependent"])

    @property
    def elapsed_seconds(self) -> float:
        """Wall-clock time of the simulation in seconds (0 for imported packs)."""
        return float(self._summary["elapsed_seconds"])

    @property
    def classes(self) -> List[Dict[str, Any]]:
        """Requested and achieved fractions per size class, largest first (a copy; empty for imported packs)."""
        return [dict(c) for c in self._summary["classes"]]

    @property
    def stop(self) -> str:
        """Why the simulation stopped: ``"full"``, ``"max_particles"`` or ``"imported"``."""
        return str(self._summary["stop"])

    def rule_counts(self) -> Dict[str, int]:
        """Number of spheres placed by each rule, by rule name (zeros included).

        Returns
        -------
        dict of str to int
            One entry per name of :attr:`rule_names`, in that order; the
            counts add up to :attr:`n`.

        Examples
        --------
        >>> import proppack
        >>> pack = proppack.simulate(width=3.0, height=3.0, length=3.0, diameter=0.6, seed=1)
        >>> counts = pack.rule_counts()
        >>> list(counts) == list(proppack.RULE_NAMES), sum(counts.values()) == pack.n
        (True, True)
        >>> proppack.Packing.from_arrays([[0.5, 0.5, 0.5]], [0.5], (1.0, 1.0, 1.0)).rule_counts()["imported"]
        1
        """
        counts = np.bincount(self._rules, minlength=len(RULE_NAMES))
        return {name: int(count) for name, count in zip(RULE_NAMES, counts)}

    def check(self) -> None:
        """Check the invariants: no overlap, inside the box, every sphere held.

        A sphere is held when non-negative frictionless contact forces from its
        contacts (spheres, side walls, floor) can carry its weight; for packs
        built by proppack the recorded supports are checked too.

        Nothing is returned when every invariant holds; :meth:`inspect`
        measures them without raising.

        Raises
        ------
        CheckError
            With the checker's summary and the worst violation.

        Examples
        --------
        >>> import proppack
        >>> proppack.simulate(width=3.0, height=3.0, length=3.0, diameter=0.6, seed=1).check()
        >>> bad = proppack.Packing.from_arrays([[0.5, 0.5, 0.5], [0.9, 0.5, 0.5]], [0.5, 0.5], (2.0, 1.0, 1.0))
        >>> bad.check()
        Traceback (most recent call last):
        ...
        proppack.CheckError: invalid pack of 2 spheres: 1 overlapping pairs; worst: spheres 0 and 1 overlap by 6.000e-1 d
        """
        _proppack.check(self)

    def inspect(
        self,
        *,
        overlap_tolerance: Optional[float] = None,
        contact_tolerance: Optional[float] = None,
        max_listed: Optional[int] = None,
    ) -> CheckReport:
        """Measure every invariant without raising.

        Parameters
        ----------
        overlap_tolerance : float, optional
            Largest accepted overlap (and distance outside the box), as a
            fraction of the largest diameter (default 1e-9 scale; see the core).
        contact_tolerance : float, optional
            Surfaces closer than this fraction of the largest diameter touch.
        max_listed : int, optional
            List at most this many violations (default 20; all are counted).

        Returns
        -------
        CheckReport
            Attributes (and keys) ``valid``, ``spheres``, counts ``overlaps``, ``outside``,
            ``suspended``, ``bad_supports``, ``not_finite``; worst amounts
            ``max_overlap``, ``max_outside``, ``max_support_residual`` (fractions
            of the largest diameter); and ``violations``, a list of dicts with
            ``sphere``, ``kind``, ``amount``, ``message`` (and ``other`` for an
            overlap, ``face`` for a sphere outside the box; ``kind`` one of
            ``proppack._proppack.VIOLATION_NAMES``), worst first.

        Raises
        ------
        InvalidInputError
            A tolerance that is not a number from 0 to 1, or a negative
            ``max_listed``.

        Examples
        --------
        >>> import proppack
        >>> bad = proppack.Packing.from_arrays([[0.5, 0.5, 0.5], [0.9, 0.5, 0.5]], [0.5, 0.5], (2.0, 1.0, 1.0))
        >>> report = bad.inspect()
        >>> report.valid, report.overlaps, report.max_overlap
        (False, 1, 0.6)
        >>> report.violations[0]["message"]
        'spheres 0 and 1 overlap by 6.000e-1 d'
        """
        report = _proppack.inspect(
            self, overlap_tolerance=overlap_tolerance, contact_tolerance=contact_tolerance, max_listed=max_listed
        )
        return CheckReport(report)

    # -- files ---------------------------------------------------------------

    def write(
        self,
        path: Union[str, "os.PathLike[str]"],
        *,
        unit: Optional[str] = None,
        file_unit: Optional[str] = None,
        density: Optional[float] = None,
        encoding: Optional[str] = None,
    ) -> None:
        """Write the pack to a file whose extension picks the format.

        ============  =====================================  ==================================
        extension     format                                 for
        ============  =====================================  ==================================
        ``.csv``      header ``x,y,z,r,rule`` first, all     pandas, numpy, ParaView,
                      numbers (rule codes); unit, box,       spreadsheets (as they are)
                      periodic axes, rule names in
                      ``<file>.json``
        ``.vtp``      VTK XML PolyData, point data           ParaView (Glyph filter: Sphere,
                      ``radius`` and ``rule``, box in        scale by ``radius``, factor 2),
                      FieldData; binary (zlib) by default    pyvista, VTK
        ``.data``     LAMMPS/LIGGGHTS data file,             ``read_data`` of a DEM run
        ``.lmp``      atom_style sphere, in SI by default
        ``.xyz``      extended XYZ with ``Lattice=``         OVITO, ASE
        ============  =====================================  ==================================

        Numbers are written in their shortest round-trip form, so
        :func:`proppack.read` gives back the same centres, radii, rules, box
        and unit, bit for bit; every format records the unit. A CSV file
        records it, with the box and the periodic axes, in the JSON sidecar
        ``<path>.json`` (``pack.csv.json``: ``{"format": "proppack-csv",
        "version": 1, "unit": "mm", "box": [...], "periodic": [...],
        "spheres": n}``), written with it and overwritten with it. Supports
        are not stored.

        Parameters
        ----------
        path : str or os.PathLike
            The file; overwritten if it exists.
        unit : str, optional
            Write the lengths in this unit instead of the pack's own
            (:attr:`unit`): the pack is converted (between metric units by an
            exact shift of the decimal point), and the file records the unit.
        file_unit : str, optional
            LAMMPS data files only: the unit of the file's lengths, ``"m"``
            (default, LAMMPS ``units si``), ``"cm"`` or ``"um"``. The
            conversion shifts the decimal point, so it is exact.
        density : float, optional
            LAMMPS data files only: the grain density written for every atom,
            in the file's unit system (default 2650 kg/m^3, quartz sand).
        encoding : str, optional
            VTP files only: how the arrays are stored, one of
            ``proppack._proppack.VTK_ENCODING_NAMES``: ``"zlib"`` (default:
            appended fp64 in zlib blocks, the smallest), ``"binary"``
            (uncompressed, the fastest), ``"base64"`` (binary inside valid
            XML) or ``"ascii"`` (shortest round-trip decimals). Every one
            reads back bit for bit, and VTK and ParaView open every one.

        Raises
        ------
        InvalidInputError
            An unknown extension, or a LAMMPS option for another format.
        FileError
            The file cannot be written (also an ``OSError``).

        Examples
        --------
        >>> import os, tempfile, proppack
        >>> pack = proppack.Packing.from_arrays([[0.5, 0.5, 0.5]], [0.5], (1.0, 1.0, 1.0))
        >>> path = os.path.join(tempfile.mkdtemp(), "pack.vtp")
        >>> pack.write(path)
        >>> proppack.read(path).centers.tolist()
        [[0.5, 0.5, 0.5]]
        """
        _proppack.write(self, path, unit=unit, file_unit=file_unit, density=density, encoding=encoding)

    # -- pyvista -------------------------------------------------------------

    def to_pyvista(self) -> "pyvista.PolyData":
        """The spheres as a ``pyvista.PolyData`` (needs ``pip install 'proppack[viz]'``).

        One point (and vertex cell) per sphere at its centre, with point
        arrays ``radius``, ``rule`` (codes; names in field data
        ``rule_names``), ``size_class`` (the index into :attr:`classes` of
        each sphere's class, ``-1`` for packs without classes) and
        ``height`` (z); field data ``box`` and ``unit``. Lengths are in the
        pack's unit. ``data.glyph(geom=pyvista.Sphere(radius=1), scale="radius",
        orient=False)`` turns it into spheres; :meth:`plot` does that.

        Returns
        -------
        pyvista.PolyData
            :attr:`n` points, with the point arrays and field data above.

        Raises
        ------
        ImportError
            pyvista is not installed.

        Examples
        --------
        >>> import proppack
        >>> pack = proppack.Packing.from_arrays([[0.5, 0.5, 0.5]], [0.5], (1.0, 1.0, 1.0))
        >>> data = pack.to_pyvista()  # doctest: +SKIP
        >>> data.n_points, data["radius"].tolist()  # doctest: +SKIP
        (1, [0.5])
        """
        from ._viz import pack_to_pyvista

        return pack_to_pyvista(self)

    def plot(
        self,
        color_by: str = "height",
        *,
        screenshot: Union[str, "os.PathLike[str]", None] = None,
        off_screen: Optional[bool] = None,
        window_size: Tuple[int, int] = (800, 600),
        sphere_resolution: int = 20,
        show_box: bool = True,
        cmap: Optional[str] = None,
        show: bool = True,
    ) -> Any:
        """Draw the spheres with pyvista (needs ``pip install 'proppack[viz]'``).

        Sphere glyphs of the true radii in an isometric view, with the box
        outline and a colour bar.

        Parameters
        ----------
        color_by : str
            ``"height"`` (z, default), ``"class"`` (size class), ``"rule"``
            (placement rule) or ``"radius"``.
        screenshot : str or os.PathLike, optional
            Save the picture there (PNG); renders off screen unless
            ``off_screen=False``.
        off_screen : bool, optional
            Render without a window (default: only with a screenshot). Off
            screen needs an EGL or OSMesa library (Debian ``libegl1
            libegl-mesa0``), or an X server such as Xvfb.
        window_size : (int, int)
            Picture size in pixels.
        sphere_resolution : int
            Facets of each sphere around and along (default 20).
        show_box : bool
            Draw the box outline.
        cmap : str, optional
            A matplotlib colour map (default ``"viridis"``, ``"tab10"`` for
            classes and rules).
        show : bool
            ``False``: return the ``pyvista.Plotter`` unshown, to add to it.

        Returns
        -------
        numpy.ndarray or pyvista.Plotter
            The picture as an ``(height, width, 3)`` uint8 array; the
            plotter with ``show=False``.

        Raises
        ------
        ValueError
            An unknown ``color_by``, or ``"class"`` for a pack without classes.
        ImportError
            pyvista is not installed.

        Examples
        --------
        >>> import os, tempfile, proppack
        >>> pack = proppack.simulate(width=3.0, height=3.0, length=3.0, diameter=0.6, seed=1)
        >>> path = os.path.join(tempfile.mkdtemp(), "pack.png")
        >>> image = pack.plot("rule", screenshot=path, window_size=(400, 300))  # doctest: +SKIP
        >>> image.shape  # doctest: +SKIP
        (300, 400, 3)
        """
        from ._viz import plot_pack

        return plot_pack(
            self,
            color_by,
            screenshot=screenshot,
            off_screen=off_screen,
            window_size=window_size,
            sphere_resolution=sphere_resolution,
            show_box=show_box,
            cmap=cmap,
            show=show,
        )

    @property
    def grain_density(self) -> Optional[float]:
        """The grain density in kg/m³ the pack was built with (``None`` when none was given)."""
        return self._density

    @property
    def loading(self) -> Optional[Dict[str, Any]]:
        """How a pack built to a concentration came out, else ``None``.

        A dict: ``concentration`` (what the pack carries) and ``target``, both
        in ``unit``, and ``trials`` (the packs built to find the width).
        """
        return None if self._loading is None else dict(self._loading)

    @property
    def compaction(self) -> Optional[Dict[str, Any]]:
        """For a pack compacted by :func:`proppack.compact`, the stress it is at, else ``None``.

        A dict: ``stress`` (measured on the faces) and ``target`` in
        ``stress_unit``, the ``proppant`` and ``rock`` materials' values, and
        ``converged``. A compacted pack's grains overlap where they touch and
        cross the face planes where they press into the rock, so
        :meth:`check` (no overlap, contained, supported) does not apply to it.
        """
        return None if self._compaction is None else dict(self._compaction)

    def __repr__(self) -> str:
        w, h, l = self._box
        periodic = f", periodic={self._periodic!r}" if self._periodic else ""
        c = self._compaction
        compacted = f", compacted at {c['stress']:.6g} {c['stress_unit']}" if c is not None else ""
        return (
            f"Packing(n={self.n}, box=({w:g}, {h:g}, {l:g}) {self._unit}, solid_fraction={self.solid_fraction:.4f}, "
            f"seed={self.seed}, stop={self.stop!r}{periodic}{compacted})"
        )

