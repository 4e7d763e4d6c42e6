"""The one shape every result type shares: :class:`Result`."""

from __future__ import annotations

from typing import Any, Dict, List, Mapping, Optional, Sequence

import numpy as np

__all__ = ["Result"]


class Result:
    """What every proppack result has in common.

    - **Frozen attributes**, typed (dataclasses with ``frozen=True``, or
      records of the core's dicts): a result is a value, not a workspace.
    - :meth:`to_dict` gives the result's fields as plain Python values.
    - :attr:`rows` and :meth:`to_frame` give it as a table: one flat dict per
      row (nested keys joined with ``"."``, arrays and lists left out), and
      the pandas DataFrame of those rows. Tabular results (a curve, a study,
      size classes) have one row per stage, realisation or class; the others
      one row, so that a list of them concatenates into one table
      (``pandas.concat([r.to_frame() for r in results])``).
    - ``repr`` says what the object is, with its units, each estimate
      labelled by its model, and flags in capitals where a number is not to
      be trusted (``NOT CONVERGED``).

    Examples
    --------
    >>> import proppack
    >>> result = proppack.permeability(proppack.lattice("sc"), resolution=6, progress=False)
    >>> isinstance(result, proppack.Result)
    True
    >>> row = result.rows[0]
    >>> row["status"], row["axis"]
    ('converged', 'z')
    >>> result.to_frame().shape[0]  # with pandas installed
    1
    """

    __slots__ = ()

    #: The columns of :meth:`to_frame`, in order (``None``: those of the rows).
    _columns: Optional[Sequence[str]] = None

    def to_dict(self) -> Dict[str, Any]:
        """The result's fields as plain Python values (a copy).

        Returns
        -------
        dict
            Field names to values; what each type keeps is in its own
            documentation.

        Examples
        --------
        >>> import proppack
        >>> fields = proppack.permeability(proppack.lattice("sc"), resolution=6, progress=False).to_dict()
        >>> type(fields).__name__, fields["boundary"], fields["nodes"]
        ('dict', 'interpolated', (6, 6, 6))
        """
        raise NotImplementedError

    @property
    def rows(self) -> List[Dict[str, Any]]:
        """The result as table rows: flat dicts of scalars (one row unless the result is a table)."""
        return [flat_row(self.to_dict())]

    def to_frame(self) -> Any:
        """The :attr:`rows` as a pandas DataFrame (needs pandas).

        Returns
        -------
        pandas.DataFrame
            One row per entry of :attr:`rows`.

        Raises
        ------
        ImportError
            pandas is not installed (``pip install 'proppack[study]'``).

        Examples
        --------
        >>> import proppack
        >>> classes = proppack.size_classes(grade="20/40")
        >>> frame = classes.to_frame()  # one row per size class
        >>> list(frame.columns), len(frame) == len(classes.diameters)
        (['diameter', 'number_fraction', 'mass_fraction'], True)
        """
        try:
            import pandas
        except ImportError as err:
            raise ImportError(
                f"{type(self).__name__}.to_frame needs pandas: pip install pandas "
                "(or pip install 'proppack[study]'); .rows and .to_dict() work without it"
            ) from err
        columns = None if self._columns is None else list(self._columns)
        return pandas.DataFrame(self.rows, columns=columns)

    def _summary(self) -> List[str]:
        """The ``name=value unit`` parts of the repr."""
        raise NotImplementedError

    def __repr__(self) -> str:
        return f"{type(self).__name__}({', '.join(self._summary())})"


def flat_row(fields: Mapping[str, Any], prefix: str = "") -> Dict[str, Any]:
    """``fields`` with nested mappings flattened to ``"outer.inner"`` keys, arrays and lists left out."""
    row: Dict[str, Any] = {}
    for key, value in fields.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            row.update(flat_row(value, f"{name}."))
        elif not isinstance(value, (np.ndarray, list)):
            row[name] = value
    return row


def quantity(value: Optional[float], spec: str, unit: str = "") -> str:
    """``value`` formatted with ``spec`` and its unit, or ``n/a`` when it is undefined."""
    if value is None:
        return "n/a"
    return f"{format(value, spec)} {unit}".rstrip()
