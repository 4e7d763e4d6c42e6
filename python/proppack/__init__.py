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

Main entries: :func:`simulate`, :class:`Packing` (with
:meth:`Packing.from_arrays` for packs made elsewhere and :meth:`Packing.check`),
and the exceptions :class:`ProppackError`, :class:`InvalidInputError` (also a
``ValueError``) and :class:`CheckError`. ``python -m proppack`` runs a demo.
"""

from ._proppack import CheckError, InvalidInputError, ProppackError, __version__
from ._packing import RULE_NAMES, WALL_NAMES, Packing
from ._simulate import simulate

__all__ = [
    "CheckError",
    "InvalidInputError",
    "Packing",
    "ProppackError",
    "RULE_NAMES",
    "WALL_NAMES",
    "__version__",
    "simulate",
]
