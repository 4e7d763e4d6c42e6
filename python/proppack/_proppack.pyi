"""Typed stub of the Rust extension ``proppack._proppack``.

Users call the pure-Python API in :mod:`proppack`; these functions take and
return plain values and numpy arrays. A *state* dict has the keys ``box``
(tuple of 3 floats), ``centers`` ((n, 3) float64), ``radii`` ((n,) float64),
``rules`` ((n,) uint8), ``supports`` ((n, 3) int64), ``top`` (str),
``unit`` (a unit symbol), ``periodic`` (str, the periodic axes) and
``summary`` (dict, with ``classes``: a list of dicts per size class).
Functions taking a pack take anything with a Packing's attributes and
rebuild the core pack from its arrays.
"""

import os
from typing import (
    Any,
    Callable,
    Dict,
    List,
    Mapping,
    Optional,
    Protocol,
    Sequence,
    SupportsFloat,
    SupportsIndex,
    Tuple,
    Union,
)

import numpy as np
import numpy.typing as npt

__version__: str

RULE_NAMES: Tuple[str, ...]
WALL_NAMES: Tuple[str, ...]
BOTTOM_NAMES: Tuple[str, ...]
TOP_NAMES: Tuple[str, ...]
PERIODIC_NAMES: Tuple[str, ...]
TOP_ALIASES: Dict[str, str]
BOTTOM_ALIASES: Dict[str, str]
BASIS_NAMES: Tuple[str, ...]
VIOLATION_NAMES: Tuple[str, ...]
PROGRESS_INTERVAL: int
DEFAULT_PARTICLE_LIMIT: int
GRADES: Tuple[str, ...]
MAX_CLASSES: int
DEFAULT_LOGNORMAL_CLASSES: int
DEFAULT_BULK_MARGIN_DIAMETERS: float
UNIT_NAMES: Tuple[str, ...]
VTK_ENCODING_NAMES: Tuple[str, ...]
AXIS_NAMES: Tuple[str, ...]
BOUNDARY_NAMES: Tuple[str, ...]
SAMPLE_NAMES: Tuple[str, ...]
STORAGE_NAMES: Tuple[str, ...]
DEFAULT_VTK_ENCODING: str
UNIT_SYMBOLS: Dict[str, str]
CONCENTRATION_UNIT_NAMES: Tuple[str, ...]
STRESS_UNIT_NAMES: Tuple[str, ...]
MATERIAL_NAMES: Tuple[str, ...]
WATER_DENSITY: float

class ProppackError(Exception):
    """Base class of every error raised by proppack (raised as is for internal errors)."""

class InvalidInputError(ProppackError, ValueError):
    """A parameter, an array or a file's contents is invalid."""

class FormatError(InvalidInputError):
    """A pack file is malformed; the message is ``path:line: what is wrong``."""

class FileError(ProppackError, OSError):
    """A file cannot be opened, read or written."""

class CheckError(ProppackError):
    """A pack breaks an invariant of the checker."""

class OutOfMemoryError(ProppackError, MemoryError):
    """A flow lattice needs more memory than is available (also a ``MemoryError``)."""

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
    @property
    def unit(self) -> str: ...

_Real = Union[SupportsFloat, SupportsIndex]
_Int = SupportsIndex
_Path = Union[str, "os.PathLike[str]"]
_Sizes = Union[_Real, Mapping[str, Any], None]
_Region = Union[Sequence[Sequence[_Real]], npt.ArrayLike]

def simulate(
    *,
    width: _Real,
    height: _Real,
    length: _Real,
    diameter: Optional[_Real],
    grade: Optional[str],
    sizes: _Sizes,
    seed: _Int,
    max_particles: Optional[_Int],
    bottom: Union[str, npt.ArrayLike],
    top: str,
    particle_limit: _Int,
    unit: str,
    periodic: str,
    progress: Optional[Callable[[int, int], Any]],
    concentration: Optional[_Real] = None,
    concentration_unit: Optional[str] = None,
    specific_gravity: Optional[_Real] = None,
    density: Optional[_Real] = None,
) -> Dict[str, Any]:
    """Build a packing (at the width that carries ``concentration``, when given); returns its state dict."""

def from_arrays(
    centers: npt.ArrayLike, radii: npt.ArrayLike, box: Sequence[_Real], unit: str, *, periodic: Optional[str] = None
) -> Dict[str, Any]:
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

def lattice(
    form: str,
    *,
    box: Optional[Sequence[_Real]] = None,
    diameter: Optional[_Real] = None,
    solid_fraction: Optional[_Real] = None,
    cells: Optional[Sequence[_Int]] = None,
    unit: Optional[str] = None,
) -> Dict[str, Any]:
    """The state dict of a regular arrangement (a periodic unit cell, or in a walled box)."""

def lattice_forms() -> List[Dict[str, Any]]:
    """Every lattice form: ``name``, ``case``, ``porosity``, ``solid_fraction``, ``coordination``, ``angle``, ``aliases``."""

def defaults() -> Dict[str, Any]:
    """The core's default scene and options, by ``simulate`` argument name."""

def size_classes(
    *, diameter: Optional[_Real] = None, grade: Optional[str] = None, sizes: _Sizes = None, unit: Optional[str] = None
) -> Dict[str, Any]:
    """``diameters``, ``number_fractions``, ``mass_fractions`` (float64 arrays) and ``sauter_diameter``."""

def write(
    pack: _PackLike,
    path: _Path,
    *,
    unit: Optional[str] = None,
    file_unit: Optional[str] = None,
    density: Optional[_Real] = None,
    encoding: Optional[str] = None,
) -> None:
    """Write a pack to a file, in the format of its extension (``encoding``: VTP files only)."""

def size_class_of_spheres(radii: Any, diameters: Sequence[_Real]) -> Optional[np.ndarray]:
    """The index of each sphere's size class in ``diameters`` (int64), ``None`` without classes."""

def read(
    path: _Path,
    box: Optional[Sequence[_Real]] = None,
    *,
    unit: Optional[str] = None,
    file_unit: Optional[str] = None,
) -> Tuple[Dict[str, Any], list[str]]:
    """The state dict of the pack in a file, and the reader's warnings."""

def porosity(pack: _PackLike, region: Optional[_Region] = None) -> float:
    """Exact porosity of the box or of a region ``((x0, y0, z0), (x1, y1, z1))``."""

def bulk_porosity(pack: _PackLike, margin: _Real) -> float:
    """Exact porosity of the bulk region, ``margin`` Sauter diameters from walls, floor and top."""

def profile(
    pack: _PackLike, axis: Union[str, int], bin_width: Optional[_Real] = None
) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Bin centres and exact porosities along ``axis``."""

def contacts(
    pack: _PackLike, tolerance: Optional[_Real] = None
) -> Tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    """Coordination numbers ``(n,)`` and contact pairs ``(m, 2)``."""

def voxelize(
    pack: _PackLike, voxel_size: Optional[_Real], voxels_per_diameter: _Real, phase: str
) -> npt.NDArray[np.bool_]:
    """The ``(nx, ny, nz)`` boolean image, True = the phase (``"solid"`` or ``"pore"``)."""

def analyze(
    pack: _PackLike,
    *,
    unit: Optional[str],
    bulk_margin: _Real,
    profile_bin: Optional[_Real],
    coordination_tolerance: Optional[_Real],
) -> str:
    """The core's report as JSON."""

def permeability(
    pack: _PackLike,
    *,
    axis: str,
    resolution: Optional[_Real],
    boundary: Optional[str],
    tau: Optional[_Real],
    tolerance: Optional[_Real],
    max_steps: Optional[int],
    margin: Optional[_Real],
    window: Optional[Sequence[_Real]],
    sample: Optional[str],
    buffer: Optional[_Real],
    node_limit: Optional[int],
    storage: Optional[str],
    threads: Optional[int],
    velocity: bool,
    richardson: bool,
    progress: Optional[Callable[[int, int, float, float, Optional[int]], Any]],
) -> Dict[str, Any]:
    """The flow solver's result as a dict (``proppack.FlowResult``'s fields; ``velocity`` a numpy array when asked)."""

def flow_defaults() -> Dict[str, Any]:
    """The core's defaults of the flow options, by keyword."""

def areal_concentration(pack: Any, density: _Real, unit: str, margin: _Real) -> float:
    """The pack's areal concentration in ``unit`` for grains of ``density`` kg/m3."""

def concentration_to_si(value: _Real, unit: str) -> float:
    """A concentration in ``unit``, in kg/m2."""

def stress_to_si(value: _Real, unit: str) -> float:
    """A stress in ``unit``, in Pa."""

def stress_from_si(pascals: _Real, unit: str) -> float:
    """A stress in Pa, in ``unit``."""

def check_material(
    youngs_modulus: _Real, poisson_ratio: _Real, friction: _Real, density: _Real, restitution: _Real
) -> None:
    """Check a material's values by the core's rules (raises InvalidInputError)."""

def convert_lengths(values: npt.ArrayLike, from_: str, to: str) -> npt.NDArray[Any]:
    """Lengths in unit ``from`` in unit ``to`` (the core's conversion rule; a flat float64 array)."""

def material_presets() -> Dict[str, Dict[str, float]]:
    """The core's named materials, ``{name: {field: value}}``."""

def cli_main(args: List[str]) -> int:
    """Run the ``proppack`` command line (program name first); returns the exit status."""

def _panic_for_tests() -> None:
    """Panic inside Rust (raises ProppackError); for tests."""
