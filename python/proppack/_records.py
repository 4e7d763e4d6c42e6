"""Small typed results: the core's dicts read as attributes or keys, and named pairs of arrays."""

from __future__ import annotations

import json
from typing import Any, Dict, Iterator, List, Mapping, NamedTuple

import numpy as np

from ._results import Result, flat_row, quantity

__all__ = ["CheckReport", "Contacts", "Profile", "Record", "SizeClasses"]


class Record(Result, Mapping[str, Any]):
    """A result of the core read as attributes or keys (``r.x`` is ``r["x"]``), read-only.

    Nested dicts are records too; :meth:`to_dict` gives plain dicts (a copy),
    :meth:`to_json` JSON (arrays as lists), :meth:`~Result.to_frame` a
    one-row table of its scalars (a :class:`Result`).
    """

    __slots__ = ("_data",)

    def __init__(self, data: Dict[str, Any]) -> None:
        object.__setattr__(self, "_data", data)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"a {type(self).__name__} is read-only: it cannot set {name!r}")

    def __getitem__(self, key: str) -> Any:
        value = self._data[key]
        return Record(value) if isinstance(value, dict) else value

    def __iter__(self) -> Iterator[str]:
        return iter(self._data)

    def __len__(self) -> int:
        return len(self._data)

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        try:
            return self[name]
        except KeyError:
            kind = type(self).__name__
            raise AttributeError(f"the {kind} has no {name!r}; it has {', '.join(self._data)}") from None

    def __dir__(self) -> Any:
        return sorted(set(super().__dir__()) | set(self._data))

    def to_dict(self) -> Dict[str, Any]:
        """Nested plain dicts and lists (arrays stay numpy arrays; a copy).

        Returns
        -------
        dict
            The record's keys, nested records as plain dicts, arrays copied;
            changing it leaves the record as it was.

        Examples
        --------
        >>> import proppack
        >>> classes = proppack.size_classes(0.6)
        >>> plain = classes.to_dict()
        >>> type(plain).__name__, plain["diameters"].tolist(), plain["sauter_diameter"]
        ('dict', [0.6], 0.6)
        >>> report = proppack.analyze(proppack.simulate(width=3.0, height=3.0, length=3.0, diameter=0.6, seed=1))
        >>> type(report.to_dict()["porosity"]).__name__
        'dict'
        """

        def plain(value: Any) -> Any:
            if isinstance(value, dict):
                return {k: plain(v) for k, v in value.items()}
            if isinstance(value, list):
                return [plain(v) for v in value]
            return value.copy() if isinstance(value, np.ndarray) else value

        return plain(self._data)

    def to_json(self) -> str:
        """JSON, arrays as lists, undefined numbers ``null``.

        Returns
        -------
        str
            The record as an indented JSON object (for a :class:`Report`,
            what ``proppack analyze --json`` prints).

        Examples
        --------
        >>> import json, proppack
        >>> json.loads(proppack.size_classes(0.6).to_json())
        {'sauter_diameter': 0.6, 'diameters': [0.6], 'number_fractions': [1.0], 'mass_fractions': [1.0]}
        """
        return json.dumps(self._data, default=lambda v: v.tolist(), indent=2)

    def _summary(self) -> List[str]:
        return [f"{key}={value!r}" for key, value in flat_row(self._data).items()]


class CheckReport(Record):
    """The checker's report (:meth:`Packing.inspect`): counts, worst amounts and the listed violations."""

    __slots__ = ()

    def _summary(self) -> List[str]:
        d = self._data
        counts = ("spheres", "overlaps", "outside", "suspended", "bad_supports", "not_finite")
        return [
            f"valid={d['valid']}",
            *(f"{name}={d[name]}" for name in counts),
            f"max_overlap={quantity(d['max_overlap'], '.3g', 'd')}",
        ]


class SizeClasses(Record):
    """The size classes of :func:`proppack.size_classes`: diameters (largest first) and their fractions."""

    __slots__ = ()

    _columns = ("diameter", "number_fraction", "mass_fraction")

    @property
    def rows(self) -> List[Dict[str, Any]]:
        """One row per class, largest first: ``diameter``, ``number_fraction``, ``mass_fraction``."""
        d = self._data
        return [
            {"diameter": float(x), "number_fraction": float(n), "mass_fraction": float(m)}
            for x, n, m in zip(d["diameters"], d["number_fractions"], d["mass_fractions"])
        ]

    def _summary(self) -> List[str]:
        d = self._data
        diameters = ", ".join(f"{x:.4g}" for x in d["diameters"])
        return [f"diameters=[{diameters}]", f"sauter_diameter={d['sauter_diameter']:.4g}"]


class Profile(NamedTuple):
    """A porosity profile (:meth:`Packing.profile`): bin centres and exact slab porosities."""

    centers: np.ndarray
    porosity: np.ndarray


class Contacts(NamedTuple):
    """Sphere-sphere contacts (:meth:`Packing.contacts`): coordination ``(n,)`` and pairs ``(m, 2)``."""

    coordination: np.ndarray
    pairs: np.ndarray
