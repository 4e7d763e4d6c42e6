"""``Study``: the rows of a study, read back or just computed, with its table, summary and chart."""

from __future__ import annotations

import math
import os
from typing import Any, Dict, List, Optional, Sequence, Tuple

from .. import _proppack
from .._results import Result
from .plan import INPUTS, PathLike, tasks_of
from .statistics import mean_std_ci, seeds_needed
from .stores import read_study

__all__ = ["SUMMARY_METRICS", "Study"]

#: Metrics that :meth:`Study.summary` averages (those present in the study).
SUMMARY_METRICS: Tuple[str, ...] = (
    "spheres",
    "porosity_box",
    "porosity_pack",
    "porosity_bulk",
    "coordination_mean",
    "coordination_bulk",
    "k_kc_darcy",
    "conductivity_kc_md_ft",
    "width_compacted",
    "strain",
    "embedment",
    "k_lbm_darcy",
    "conductivity_md_ft",
    "seconds",
)


class Study(Result):
    """The rows of a study, with its summary and its chart.

    Attributes
    ----------
    rows : list of dict
        One dict per computed realisation, in the study's order (``task``).
    meta : dict
        The study's definition: ``swept`` (keyword -> values), ``fixed``,
        ``seeds``, ``compaction`` (the ``proppant`` and ``rock`` materials,
        with ``stress``), ``flow``, ``analysis``, ``columns``, ``proppack``
        (version).
    out : str or None
        The file the rows are in.
    missing : list of int
        Tasks with no row because their worker died or the executor broke:
        run the same call again to compute them.

    Examples
    --------
    >>> import proppack
    >>> from concurrent.futures import ThreadPoolExecutor
    >>> with ThreadPoolExecutor(2) as pool:
    ...     study = proppack.sweep(width=[3.0, 4.0], height=3.0, length=3.0, diameter=0.6,
    ...                            seeds=3, executor=pool)
    >>> study
    Study(rows=6/6, failed=0, swept=['width'], seeds=3, out=None)
    >>> study.complete, study.swept, study.missing, [row["width"] for row in study.rows]
    (True, ['width'], [], [3.0, 3.0, 3.0, 4.0, 4.0, 4.0])
    """

    __slots__ = ("_rows", "_meta", "_out", "_missing")

    def __init__(self, rows: List[Dict[str, Any]], meta: Dict[str, Any], out: Optional[str], missing: List[int]):
        self._rows = sorted(rows, key=lambda r: r["task"])
        self._meta = meta
        self._out = out
        self._missing = sorted(missing)

    @property
    def rows(self) -> List[Dict[str, Any]]:
        """One dict per computed realisation, in task order."""
        return self._rows

    @property
    def meta(self) -> Dict[str, Any]:
        """The study's definition (see the class's attributes)."""
        return self._meta

    @property
    def out(self) -> Optional[str]:
        """The file the rows are in, or ``None``."""
        return self._out

    @property
    def missing(self) -> List[int]:
        """Tasks with no row (their worker died or the executor broke)."""
        return self._missing

    @property
    def _columns(self) -> List[str]:  # type: ignore[override]
        return [name for name, _ in self._meta["columns"]]

    def to_dict(self) -> Dict[str, List[Any]]:
        """The rows as a dict of columns (lists), in task order.

        Returns
        -------
        dict of str to list
            One list per column of the study (``meta["columns"]``), one entry per row.

        Examples
        --------
        >>> import proppack
        >>> from concurrent.futures import ThreadPoolExecutor
        >>> with ThreadPoolExecutor(2) as pool:
        ...     study = proppack.sweep(width=[3.0, 4.0], height=3.0, length=3.0, diameter=0.6,
        ...                            seeds=2, executor=pool)
        >>> study.to_dict()["width"]
        [3.0, 3.0, 4.0, 4.0]
        """
        return {name: [row.get(name) for row in self._rows] for name in self._columns}

    @classmethod
    def read(cls, out: PathLike) -> "Study":
        """The study stored in ``out`` (``.csv`` or ``.parquet``, with its ``.meta.json``).

        Parameters
        ----------
        out : str or os.PathLike
            The ``out`` of a :func:`proppack.sweep`; its definition is read
            from ``out + ".meta.json"``.

        Returns
        -------
        Study
            The rows stored so far (a CSV's torn last line left out), the
            definition, and as ``missing`` the tasks without a row.

        Raises
        ------
        FileError
            The metadata or the rows cannot be read (also an ``OSError``).
        FormatError
            The metadata is not a study's, or the rows do not match it.
        ImportError
            A ``.parquet`` study without pyarrow.

        Examples
        --------
        >>> import os, tempfile, proppack
        >>> from concurrent.futures import ThreadPoolExecutor
        >>> out = os.path.join(tempfile.mkdtemp(), "study.csv")
        >>> with ThreadPoolExecutor(2) as pool:
        ...     study = proppack.sweep(width=[3.0, 4.0], height=3.0, length=3.0, diameter=0.6,
        ...                            seeds=3, executor=pool, out=out)
        >>> again = proppack.Study.read(out)
        >>> again.complete, again.rows == study.rows, again.out == out
        (True, True, True)
        """
        out = os.fspath(out)
        meta, rows = read_study(out)
        done = {r["task"] for r in rows}
        missing = [t["task"] for t in tasks_of(meta) if t["task"] not in done]
        return cls(rows, meta, out, missing)

    @property
    def complete(self) -> bool:
        """Whether every realisation of the study has a row."""
        return not self.missing

    @property
    def failed(self) -> List[Dict[str, Any]]:
        """The rows whose realisation raised (``error`` set)."""
        return [r for r in self.rows if r.get("error")]

    @property
    def swept(self) -> List[str]:
        """The swept keywords (not the seed), in the study's order."""
        return list(self.meta["swept"])

    def to_frame(self) -> Any:
        """The rows as a pandas DataFrame (needs pandas), one per realisation, in task order.

        Indexed by ``task``; the columns are those of the rows, each of its
        kind (float64, int64, bool; nullable where a row has none).

        Returns
        -------
        pandas.DataFrame
            One row per realisation, indexed by ``task``.

        Raises
        ------
        ImportError
            pandas is not installed.

        Examples
        --------
        >>> import proppack
        >>> from concurrent.futures import ThreadPoolExecutor
        >>> with ThreadPoolExecutor(2) as pool:
        ...     study = proppack.sweep(width=[3.0, 4.0], height=3.0, length=3.0, diameter=0.6,
        ...                            seeds=3, executor=pool)
        >>> table = study.to_frame()
        >>> table.index.name, len(table), table["porosity_bulk"].dtype.name
        ('task', 6, 'float64')
        """
        pd = _pandas()
        frame = pd.DataFrame.from_records(self.rows, columns=self._columns)
        for name, kind in self.meta["columns"]:
            if kind == "float":
                frame[name] = frame[name].astype("float64")
            elif kind in ("int", "bool") and frame[name].isna().any():
                frame[name] = frame[name].astype("Int64" if kind == "int" else "boolean")
            elif kind in ("int", "bool"):
                frame[name] = frame[name].astype("int64" if kind == "int" else "bool")
        return frame.set_index("task")

    def summary_rows(self, by: Optional[Sequence[str]] = None) -> List[Dict[str, Any]]:
        """The summary as plain dicts (no pandas; the intervals need scipy): see :meth:`summary`.

        Parameters
        ----------
        by : list of str, optional
            The columns to group by (default the swept keywords).

        Returns
        -------
        list of dict
            One dict per group, in the order of the groups' first rows: the
            values of ``by`` and the columns of :meth:`summary`.

        Raises
        ------
        ImportError
            scipy is not installed and a group has two rows or more.

        Examples
        --------
        >>> import proppack
        >>> from concurrent.futures import ThreadPoolExecutor
        >>> with ThreadPoolExecutor(2) as pool:
        ...     study = proppack.sweep(width=[3.0, 4.0], height=3.0, length=3.0, diameter=0.6,
        ...                            seeds=3, executor=pool)
        >>> groups = study.summary_rows()
        >>> [(group["width"], group["n"], group["failed"]) for group in groups]
        [(3.0, 3, 0), (4.0, 3, 0)]
        >>> 0 < groups[1]["porosity_bulk_mean"] < 1, groups[1]["porosity_bulk_ci95"] >= 0
        (True, True)
        """
        by = self.swept if by is None else list(by)
        names = [name for name, _ in self.meta["columns"]]
        metrics = [m for m in SUMMARY_METRICS if m in names]
        groups: Dict[Tuple[Any, ...], List[Dict[str, Any]]] = {}
        for row in self.rows:
            groups.setdefault(tuple(row[b] for b in by), []).append(row)
        result = []
        for key, rows in groups.items():
            good = [r for r in rows if not r.get("error")]
            entry: Dict[str, Any] = dict(zip(by, key))
            entry["n"] = len(good)
            entry["failed"] = len(rows) - len(good)
            if "flow_converged" in names:
                entry["flow_unconverged"] = sum(1 for r in good if r["flow_converged"] is False)
            for metric in metrics:
                values = [float(r[metric]) for r in good if r[metric] is not None]
                mean, std, ci = mean_std_ci(values)
                entry[f"{metric}_mean"] = mean
                entry[f"{metric}_std"] = std
                entry[f"{metric}_ci95"] = ci
            result.append(entry)
        return result

    def summary(self, by: Optional[Sequence[str]] = None) -> Any:
        """Per group of realisations: ``n``, ``failed`` and each metric's mean, std and 95 % CI.

        Parameters
        ----------
        by : list of str, optional
            The columns to group by (default the swept keywords: one group
            per combination, over the seeds).

        Returns
        -------
        pandas.DataFrame
            Indexed by ``by``; columns ``n`` (realisations without error),
            ``failed``, ``flow_unconverged`` (with ``flow``: rows whose
            solver stopped before converging, counted in ``n``), and ``{metric}_mean``, ``{metric}_std`` (sample
            standard deviation) and ``{metric}_ci95`` (the half-width of the
            95 % confidence interval of the mean, Student's t with ``n - 1``
            degrees of freedom, from ``scipy.stats``) for every metric of
            :data:`SUMMARY_METRICS` in the study. Failed rows count in
            ``failed`` only.

        Raises
        ------
        ImportError
            pandas or scipy is not installed (``pip install 'proppack[study]'``).

        Examples
        --------
        >>> import proppack
        >>> from concurrent.futures import ThreadPoolExecutor
        >>> with ThreadPoolExecutor(2) as pool:
        ...     study = proppack.sweep(width=[3.0, 4.0], height=3.0, length=3.0, diameter=0.6,
        ...                            seeds=3, executor=pool)
        >>> summary = study.summary()
        >>> summary.index.tolist(), summary["n"].tolist()
        ([3.0, 4.0], [3, 3])
        >>> bool(summary["porosity_bulk_mean"].between(0, 1).all()), bool((summary["porosity_bulk_ci95"] >= 0).all())
        (True, True)
        >>> len(study.summary(by=[]))  # one group: every row
        1
        """
        pd = _pandas()
        by = self.swept if by is None else list(by)
        frame = pd.DataFrame(self.summary_rows(by))
        return frame.set_index(by) if by else frame

    def seeds_needed(
        self, metric: str = "porosity_bulk", relative: float = 0.01, by: Optional[Sequence[str]] = None
    ) -> Any:
        """How many seeds each group needs for a 95 % CI of ``+- relative`` of the mean of ``metric``.

        From the group's sample standard deviation ``s`` and mean ``m``: the
        smallest ``n`` with ``t(0.975, n - 1) s / sqrt(n) <= relative |m|``.
        Returns a pandas Series (None where a group has fewer than 2 rows).

        Parameters
        ----------
        metric : str, optional
            A metric of :data:`SUMMARY_METRICS` in the study (default
            ``"porosity_bulk"``).
        relative : float, optional
            The half-width of the interval wanted, as a fraction of the
            mean (default 0.01: 1 %).
        by : list of str, optional
            The columns to group by (default the swept keywords).

        Returns
        -------
        pandas.Series
            ``seeds_needed`` (nullable Int64) per group, indexed by ``by``;
            missing (``<NA>``) where the mean or the deviation is undefined
            or the mean is 0.

        Raises
        ------
        InvalidInputError
            ``metric`` is not a metric of this study.
        ImportError
            pandas or scipy is not installed.

        Examples
        --------
        >>> import proppack
        >>> from concurrent.futures import ThreadPoolExecutor
        >>> with ThreadPoolExecutor(2) as pool:
        ...     study = proppack.sweep(width=[3.0, 4.0], height=3.0, length=3.0, diameter=0.6,
        ...                            seeds=3, executor=pool)
        >>> needed = study.seeds_needed("porosity_bulk", relative=0.05)
        >>> needed.name, list(needed.index.names), len(needed), bool((needed >= 2).all())
        ('seeds_needed', ['width'], 2, True)
        """
        pd = _pandas()
        by = self.swept if by is None else list(by)
        entries = self.summary_rows(by)
        if entries and f"{metric}_mean" not in entries[0]:
            raise _proppack.InvalidInputError(f"seeds_needed: {metric!r} is not a metric of this study")
        needed = [seeds_needed(e[f"{metric}_mean"], e[f"{metric}_std"], relative) for e in entries]
        values = pd.array(needed, dtype="Int64")
        if not by:
            return pd.Series(values, name="seeds_needed")
        index = pd.MultiIndex.from_tuples([tuple(e[b] for b in by) for e in entries], names=by)
        return pd.Series(values, index=index, name="seeds_needed")

    def plot(
        self,
        metric: str = "conductivity_md_ft",
        x: str = "width",
        hue: Optional[str] = None,
        *,
        ax: Any = None,
        path: Optional[PathLike] = None,
    ) -> Any:
        """The chart: the mean of ``metric`` against ``x``, one line per ``hue``, 95 % CI error bars.

        Parameters
        ----------
        metric : str, optional
            A metric column (default ``"conductivity_md_ft"``, the LBM
            conductivity; ``"conductivity_kc_md_ft"`` is the Kozeny-Carman one).
        x : str, optional
            A swept keyword for the horizontal axis (default ``"width"``).
        hue : str, optional
            A swept keyword, one line per value (e.g. ``"grade"``); default
            one line per combination of the other swept keywords.
        ax : matplotlib.axes.Axes, optional
            Draw there; default a new figure (made without pyplot).
        path : str or os.PathLike, optional
            Save the figure there.

        Returns
        -------
        matplotlib.figure.Figure
            The figure (``ax.figure`` when ``ax`` is given), made without
            pyplot, so no window opens.

        Raises
        ------
        InvalidInputError
            ``x`` or ``hue`` is not a swept keyword, the study sweeps other
            keywords too with ``hue`` given, or ``metric`` is not a metric of
            the study.
        ImportError
            matplotlib or scipy is not installed.

        Examples
        --------
        >>> import proppack
        >>> from concurrent.futures import ThreadPoolExecutor
        >>> with ThreadPoolExecutor(2) as pool:
        ...     study = proppack.sweep(width=[3.0, 4.0], height=3.0, length=3.0, diameter=0.6,
        ...                            seeds=3, executor=pool)
        >>> figure = study.plot("porosity_bulk")
        >>> figure.axes[0].get_xlabel(), figure.axes[0].get_ylabel()
        ('width [mm]', 'bulk porosity')
        """
        try:
            from matplotlib.figure import Figure
        except ImportError as err:
            raise ImportError(
                "Study.plot needs matplotlib: pip install matplotlib (or pip install 'proppack[plot]')"
            ) from err
        swept = self.swept
        if x not in swept:
            raise _proppack.InvalidInputError(f"plot: x {x!r} is not a swept keyword of this study ({swept})")
        lines = [name for name in swept if name != x] if hue is None else [hue]
        rest = [name for name in swept if name not in (x, *lines)]
        if hue is not None and hue not in swept:
            raise _proppack.InvalidInputError(f"plot: hue {hue!r} is not a swept keyword of this study ({swept})")
        if rest:
            raise _proppack.InvalidInputError(
                f"plot: the study also sweeps {', '.join(rest)}: give hue=None or plot Study(...).summary() yourself"
            )
        entries = self.summary_rows([*lines, x])
        if entries and f"{metric}_mean" not in entries[0]:
            raise _proppack.InvalidInputError(f"plot: {metric!r} is not a metric of this study")
        if ax is None:
            figure = Figure(figsize=(6.4, 4.4), layout="constrained")
            ax = figure.subplots()
        else:
            figure = ax.figure
        series: Dict[Tuple[Any, ...], List[Dict[str, Any]]] = {}
        for entry in entries:
            series.setdefault(tuple(entry[n] for n in lines), []).append(entry)
        for key, points in series.items():
            points.sort(key=lambda e: e[x])
            label = ", ".join(f"{v}" if n in ("grade",) else f"{n} {v}" for n, v in zip(lines, key)) or None
            ax.errorbar(
                [e[x] for e in points],
                [e[f"{metric}_mean"] for e in points],
                yerr=[0.0 if math.isnan(e[f"{metric}_ci95"]) else e[f"{metric}_ci95"] for e in points],
                marker="o",
                capsize=3,
                label=label,
            )
        unit = self.meta["analysis"]["unit"]
        if x == "stress":
            ax.set_xlabel(f"closure stress [{self.meta['fixed']['stress_unit']}]")
        else:
            ax.set_xlabel(f"{x} [{unit}]" if INPUTS.get(x) is float else x)
        ax.set_ylabel(_METRIC_LABELS.get(metric, metric))
        ax.grid(True, color="0.9")
        if lines:
            ax.legend(title=", ".join(lines) if lines else None)
        ax.set_title(f"mean over seeds, 95 % CI ({len(self.meta['seeds'])} seeds)")
        if path is not None:
            figure.savefig(os.fspath(path), dpi=100)
        return figure

    def _summary(self) -> List[str]:
        total = len(self.rows) + len(self.missing)
        return [
            f"rows={len(self.rows)}/{total}",
            f"failed={len(self.failed)}",
            f"swept={self.swept}",
            f"seeds={len(self.meta['seeds'])}",
            f"out={self.out!r}",
        ]


_METRIC_LABELS = {
    "conductivity_md_ft": "conductivity (LBM) [mD ft]",
    "conductivity_kc_md_ft": "conductivity (Kozeny-Carman) [mD ft]",
    "k_lbm_darcy": "permeability (LBM) [D]",
    "k_kc_darcy": "permeability (Kozeny-Carman) [D]",
    "porosity_bulk": "bulk porosity",
    "porosity_box": "porosity of the box",
    "porosity_pack": "porosity of the pack",
    "width_compacted": "width under stress",
    "seconds": "seconds per realisation",
}


def _pandas() -> Any:
    try:
        import pandas
    except ImportError as err:
        raise ImportError(
            "Study tables need pandas: pip install pandas (or pip install 'proppack[study]'); "
            "Study.rows and Study.summary_rows() (with scipy) work without it"
        ) from err
    return pandas
