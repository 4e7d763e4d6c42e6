"""Typed stub of the Rust extension ``proppack._proppack``.

Users call the pure-Python API in :mod:`proppack`; these functions take and
return plain values and numpy arrays. A *state* dict has the keys ``box``
(tuple of 3 floats), ``centers`` ((n, 3) float64), ``radii`` ((n,) float64),
``rules`` ((n,) uint8), ``supports`` ((n, 3) int64), ``top`` (str) and
``summary`` (dict).
"""

from typing import Any, Callable, Dict, Optional, Protocol, Sequence, SupportsFloat, SupportsIndex, Tuple, Union

import numpy.typing as npt

__version__: str

RULE_NAMES: Tuple[str, ...]
WALL_NAMES: Tuple[str, ...]
BOTTOM_NAMES: Tuple[str, ...]
TOP_NAMES: Tuple[str, ...]
PROGRESS_INTERVAL: int
DEFAULT_PARTICLE_LIMIT: int

class ProppackError(Exception):
    """Base class of every error raised by proppack (OS errors, internal errors)."""

class InvalidInputError(ProppackError, ValueError):
    """A parameter, an array or a file's contents is invalid."""

class CheckError(ProppackError):
    """A pack breaks an invariant of the checker."""

class _PackLike(Protocol):
    @property
    def centers(self) -> npt.ArrayLike: ...
    @property
    def radii(self) -> npt.ArrayLike: ...
    @property
    def rules(self) -> npt.ArrayLike: ...
    @property
    def supports(self) -> npt.ArrayLike: ...
    @property
    def box(self) -> Sequence[SupportsFloat]: ...
    @property
    def top(self) -> str: ...

_Real = Union[SupportsFloat, SupportsIndex]
_Int = SupportsIndex

def simulate(
    *,
    width: _Real,
    height: _Real,
    length: _Real,
    diameter: _Real,
    seed: _Int,
    max_particles: Optional[_Int],
    bottom: Union[str, npt.ArrayLike],
    top: str,
    particle_limit: _Int,
    progress: Optional[Callable[[int, int], Any]],
) -> Dict[str, Any]:
    """Build a packing; returns its state dict."""

def from_arrays(centers: npt.ArrayLike, radii: npt.ArrayLike, box: Sequence[_Real]) -> Dict[str, Any]:
    """The state dict of a pack built from arrays, validated by the core."""

def check(pack: _PackLike) -> None:
    """Raise CheckError if the pack breaks an invariant."""

def inspect(
    pack: _PackLike,
    *,
    overlap_tolerance: Optional[_Real] = None,
    contact_tolerance: Optional[_Real] = None,
    max_listed: Optional[_Int] = None,
) -> Dict[str, Any]:
    """The checker's report as a dict."""

def defaults() -> Dict[str, Any]:
    """The core's default scene and options, by ``simulate`` argument name."""

def _panic_for_tests() -> None:
    """Panic inside Rust (raises ProppackError); for tests."""
