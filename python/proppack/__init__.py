"""proppack: exact packings of proppant grains in a hydraulic fracture.

Spheres are deposited one by one into a box-shaped fracture, each at the
lowest position where it rests on three spheres, two spheres and a wall, or
one sphere and two walls (the sequential deposition of *Computer 3D
Simulation of Proppant Particles*). Results are numpy arrays.

>>> import proppack
>>> pack = proppack.simulate(width=5.0, height=20.0, length=20.0, diameter=0.6, seed=1)
>>> pack.centers.shape == (pack.n, 3) and pack.radii.shape == (pack.n,)
True
>>> pack.check()  # raises proppack.CheckError on any violation

Main entries: :func:`simulate` (one diameter, a sieve ``grade`` or a size
distribution; :func:`size_classes` shows what a grade means),
:class:`Packing` (with :meth:`Packing.from_arrays` for packs made elsewhere,
:meth:`Packing.check`, :meth:`Packing.write` and the analysis methods
:meth:`Packing.porosity`, :meth:`Packing.bulk_porosity`,
:meth:`Packing.profile`, :meth:`Packing.contacts`, :meth:`Packing.voxelize`),
:func:`read`, :func:`analyze` (a :class:`Report`) and :func:`plot_profiles`; :func:`lattice`
(the regular arrangements and periodic unit cells, listed in :data:`LATTICES`);
:func:`permeability` (lattice-Boltzmann permeability and conductivity of the
pore space, a :class:`FlowResult`); :func:`sweep` (a study over widths, grades
and seeds on a process pool or Dask, resumable, giving a :class:`Study`); every
result is a :class:`Result` (frozen attributes, ``to_dict()``, ``rows`` and
``to_frame()``, a repr with units); and the exceptions
:class:`ProppackError`, :class:`InvalidInputError` (also a ``ValueError``),
:class:`FormatError` (a malformed file, an ``InvalidInputError``),
:class:`FileError` (also an ``OSError``), :class:`OutOfMemoryError` (a flow
lattice too large for the memory available, also a ``MemoryError``) and
:class:`CheckError`.
``python -m proppack`` runs a demo.
"""

from ._proppack import (
    CheckError,
    FileError,
    FormatError,
    InvalidInputError,
    OutOfMemoryError,
    ProppackError,
    __version__,
)
from ._packing import RULE_NAMES, WALL_NAMES, Packing
from ._analysis import Report, analyze, plot_profiles
from ._flow import FLOW_DEFAULTS, FlowResult, permeability
from ._records import CheckReport, Contacts, Profile, SizeClasses
from ._results import Result
from ._io import read
from ._lattice import LATTICES, LatticeForm, lattice
from ._materials import MATERIALS, Material
from .dem import CompactionResult, ConductivityCurve, compact, conductivity_curve
from ._simulate import simulate
from ._sizes import GRADES, size_classes
from ._sweep import Study, sweep

__all__ = [
    "CheckError",
    "CheckReport",
    "CompactionResult",
    "ConductivityCurve",
    "Contacts",
    "FLOW_DEFAULTS",
    "FlowResult",
    "FileError",
    "FormatError",
    "GRADES",
    "InvalidInputError",
    "LATTICES",
    "LatticeForm",
    "MATERIALS",
    "Material",
    "OutOfMemoryError",
    "Packing",
    "Profile",
    "ProppackError",
    "RULE_NAMES",
    "SizeClasses",
    "Report",
    "Result",
    "Study",
    "WALL_NAMES",
    "__version__",
    "analyze",
    "compact",
    "conductivity_curve",
    "lattice",
    "plot_profiles",
    "permeability",
    "read",
    "simulate",
    "size_classes",
    "sweep",
]
