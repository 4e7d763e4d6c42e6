"""``proppack.size_classes``: what a grade or a size distribution resolves into."""

from __future__ import annotations

from typing import Any, Mapping, Optional, Tuple, Union

from . import _proppack
from ._records import SizeClasses

__all__ = ["GRADES", "size_classes"]

#: The common proppant grades; any other ``"A/B"`` pair of ASTM E11 mesh
#: numbers works too.
GRADES: Tuple[str, ...] = _proppack.GRADES


def size_classes(
    diameter: Optional[float] = None,
    *,
    grade: Optional[str] = None,
    sizes: Union[float, Mapping[str, Any], None] = None,
    unit: str = "mm",
) -> SizeClasses:
    """The size classes that :func:`proppack.simulate` packs for the same sizes.

    Give at most one of ``diameter``, ``grade`` and ``sizes``, in the order
    and with the names of :func:`proppack.simulate` (none: the default
    diameter 0.6).

    Parameters
    ----------
    diameter : float, optional
        One diameter.
    grade : str, optional
        A sieve grade such as ``"20/40"`` (see :data:`GRADES`).
    sizes : float or dict, optional
        One diameter, or a dict of discrete sizes, a sieve analysis or a
        log-normal distribution (see :func:`proppack.simulate`).
    unit : str, optional
        The scene's unit (as for :func:`proppack.simulate`): grades and sieve
        openings (defined in mm) are converted into it; default ``"mm"``.

    Returns
    -------
    SizeClasses
        Attributes (and keys) ``diameters`` (``(k,)`` float64, largest first), ``number_fractions``
        and ``mass_fractions`` (each ``(k,)`` float64 summing to 1), and
        ``sauter_diameter`` (``d32 = sum n d^3 / sum n d^2``, the diameter of
        Kozeny-Carman).

    Raises
    ------
    InvalidInputError
        An unknown grade, a bad distribution, or more than one size argument.

    Examples
    --------
    >>> import proppack
    >>> classes = proppack.size_classes(grade="20/40")
    >>> classes["diameters"].round(3).tolist()
    [0.777, 0.653, 0.548, 0.461]
    >>> classes["mass_fractions"].round(12).tolist()  # equal mass between consecutive sieves
    [0.25, 0.25, 0.25, 0.25]
    """
    return SizeClasses(_proppack.size_classes(diameter=diameter, grade=grade, sizes=sizes, unit=unit))
