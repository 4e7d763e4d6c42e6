"""The measures of a pack, :class:`Packing`'s analysis methods (porosity, profiles, contacts, voxels, loading)."""

from __future__ import annotations

from typing import Optional, Sequence, Union

import numpy as np

from . import _proppack
from ._records import Contacts, Profile

__all__ = ["PackMeasures"]


class PackMeasures:
    """The analysis methods of :class:`proppack.Packing` (a mixin: ``Packing`` is the only class that uses it)."""

    __slots__ = ()


    def porosity(self, region: Optional[Sequence[Sequence[float]]] = None) -> float:
        """Exact porosity of the box, or of a sub-box.

        The volume of each sphere inside the region is computed analytically
        (sphere-box intersection volumes), so spheres cut by the region's
        faces count exactly; nothing is sampled.

        Parameters
        ----------
        region : ((x0, y0, z0), (x1, y1, z1)), optional
            An axis-aligned box inside the pack's box; ``None`` (default) for
            the whole box.

        Returns
        -------
        float
            Pore volume over region volume, in ``[0, 1]`` for packs without
            overlaps.

        Raises
        ------
        InvalidInputError
            A region that is empty or not inside the box.

        Examples
        --------
        >>> import proppack
        >>> pack = proppack.Packing.from_arrays([[0.5, 0.5, 0.5]], [0.5], (2.0, 1.0, 1.0))
        >>> round(pack.porosity(((0.0, 0.0, 0.0), (1.0, 1.0, 1.0))), 6)  # 1 - pi/6
        0.476401
        >>> pack.porosity(((1.0, 0.0, 0.0), (2.0, 1.0, 1.0)))
        1.0
        """
        return float(_proppack.porosity(self, region))

    def bulk_porosity(self, margin: float = _proppack.DEFAULT_BULK_MARGIN_DIAMETERS) -> float:
        """Exact porosity of the bulk, away from the walls and the top.

        The bulk region is the box shrunk by ``margin`` Sauter mean diameters
        (``d32 = sum d^3 / sum d^2``) from each side wall, from the floor and
        from the top of the pack (the highest sphere top).

        Parameters
        ----------
        margin : float, optional
            The margin in Sauter mean diameters (default 2).

        Returns
        -------
        float
            Pore volume over the bulk region's volume, exact as
            :meth:`porosity`.

        Raises
        ------
        InvalidInputError
            A negative margin, an empty pack, or a margin that leaves no region.

        Examples
        --------
        >>> import proppack
        >>> pack = proppack.lattice("sc", box=(6.0, 6.0, 6.0), diameter=0.6)
        >>> round(pack.bulk_porosity(), 6)  # 1 - pi/6
        0.476401
        >>> pack = proppack.simulate(width=3.0, height=3.0, length=3.0, diameter=0.6, seed=1)
        >>> pack.bulk_porosity() < pack.porosity()  # the loose layers at the walls and the top left out
        True
        """
        return float(_proppack.bulk_porosity(self, margin))

    def concentration(
        self,
        unit: str = "lb/ft2",
        *,
        specific_gravity: Optional[float] = None,
        density: Optional[float] = None,
        margin: float = _proppack.DEFAULT_BULK_MARGIN_DIAMETERS,
    ) -> float:
        """Areal concentration: the mass of grains per unit area of one fracture face.

        Measured in the window that spans the whole width (x, face to face)
        and the bulk of y and z (``margin`` Sauter mean diameters from the
        side walls, the floor and the top of the pack), as ``rho (1 - n) w``
        with ``n`` the exact porosity of that window.

        Parameters
        ----------
        unit : {"lb/ft2", "kg/m2"}, optional
            The unit of the result (lb/ft² by default).
        specific_gravity, density : float, optional
            The grain density, as a specific gravity or in kg/m³ (at most one);
            by default the one the pack was built with
            (:attr:`grain_density`).
        margin : float, optional
            The window's margin along y and z, in Sauter mean diameters.

        Returns
        -------
        float
            The concentration in ``unit``.

        Raises
        ------
        InvalidInputError
            No density given or recorded, both given, an unknown unit, or a
            margin that leaves no window.

        Examples
        --------
        >>> import proppack
        >>> pack = proppack.lattice("sc", box=(6.0, 6.0, 6.0), diameter=0.6)
        >>> round(pack.concentration("kg/m2", specific_gravity=2.65), 4)  # 2650 * pi/6 * 0.006 m
        8.3252
        """
        if specific_gravity is not None and density is not None:
            raise _proppack.InvalidInputError("give at most one of specific_gravity and density")
        if specific_gravity is not None:
            density = float(specific_gravity) * _proppack.WATER_DENSITY
        if density is None:
            density = self._density
        if density is None:
            raise _proppack.InvalidInputError(
                "the pack records no grain density: give specific_gravity= or density= (kg/m3)"
            )
        return float(_proppack.areal_concentration(self, density, unit, margin))

    def profile(self, axis: Union[str, int] = "x", bin_width: Optional[float] = None) -> Profile:
        """Exact porosity profile of the box along one axis.

        Parameters
        ----------
        axis : {"x", "y", "z"} or {0, 1, 2}, optional
            ``"x"`` (0) across the fracture width (the wall effect, default),
            ``"y"`` (1) along its height, ``"z"`` (2) along the deposition
            direction; the numbers are the axes of :meth:`voxelize` images.
        bin_width : float, optional
            Width of the slabs, in the pack's length unit; default a
            twentieth of the Sauter mean diameter. Bins start at 0; all have
            this width but the last, which ends at the box face and may be
            narrower.

        Returns
        -------
        Profile
            A named pair ``(centers, porosity)``: ``(k,)`` float64 bin centres
            and the exact porosity of each slab.
            The width-weighted mean of the porosities is :meth:`porosity`.

        Raises
        ------
        InvalidInputError
            An unknown axis, or a bin width that is not greater than 0.

        Examples
        --------
        >>> import proppack
        >>> pack = proppack.Packing.from_arrays([[0.5, 0.5, 0.5]], [0.5], (2.0, 1.0, 1.0))
        >>> centres, eps = pack.profile("x", bin_width=1.0)
        >>> centres.tolist(), float(eps[1])
        ([0.5, 1.5], 1.0)
        """
        return Profile(*_proppack.profile(self, axis, bin_width))

    def contacts(self, tolerance: Optional[float] = None) -> Contacts:
        """Sphere-sphere contacts and coordination numbers.

        Two spheres touch when the gap between their surfaces is at most
        ``tolerance`` times the largest diameter (overlaps count as contacts).

        Parameters
        ----------
        tolerance : float, optional
            Default 1e-6: finds the contacts of packs written with six or
            more significant digits. Soft-contact DEM packs need more.

        Returns
        -------
        Contacts
            A named pair ``(coordination, pairs)``: ``coordination`` ``(n,)``
            int64, how many spheres each sphere touches (walls not counted);
            ``pairs`` ``(m, 2)`` int64 pairs ``(i, j)``, ``i < j``, sorted. In a
            periodic pack a pair touching through several images appears
            once per image, and ``i == j`` is a sphere touching its own
            image (a cell narrower than two diameters).

        Raises
        ------
        InvalidInputError
            A tolerance that is negative or not finite.

        Examples
        --------
        >>> import proppack
        >>> pack = proppack.Packing.from_arrays([[0.5, 0.5, 0.5], [1.5, 0.5, 0.5]], [0.5, 0.5], (2.0, 1.0, 1.0))
        >>> coordination, pairs = pack.contacts()
        >>> coordination.tolist(), pairs.tolist()
        ([1, 1], [[0, 1]])
        """
        return Contacts(*_proppack.contacts(self, tolerance))

    def voxelize(
        self, voxel_size: Optional[float] = None, voxels_per_diameter: float = 10.0, *, phase: str = "solid"
    ) -> np.ndarray:
        """A boolean voxel image of the pack, ``True`` = solid (or pore space with ``phase="pore"``).

        The box is cut into ``(nx, ny, nz)`` voxels, ``n = max(1,
        round(side / voxel_size))`` per axis, so the image covers the box
        exactly and the voxel side along each axis is
        ``numpy.divide(pack.box, img.shape)`` (the requested size when it
        divides the side). A voxel is solid when its centre lies in a sphere
        (an exact test).

        Axis order: ``img[i, j, k]`` is the voxel at ``x`` index ``i`` (axis 0,
        across the fracture width), ``y`` index ``j`` (axis 1, along the
        height) and ``z`` index ``k`` (axis 2, the deposition direction, from
        the floor). PoreSpy and OpenPNM take ``True`` as the phase of
        interest, the pore space: pass ``phase="pore"`` (or ``~img``), so
        that ``porespy.metrics.porosity(img)`` is ``img.mean()`` and
        ``porespy.networks.snow2(img, voxel_size=h)`` extracts a pore
        network (proppack does not depend on PoreSpy). The default stays
        ``"solid"``, as images have always been, so that ``img.mean()`` is
        the solid fraction and existing code keeps its meaning.

        Parameters
        ----------
        voxel_size : float, optional
            The voxel side in the pack's length unit.
        voxels_per_diameter : float, optional
            Without ``voxel_size``: voxels per Sauter mean diameter
            (default 10).
        phase : {"solid", "pore"}, optional
            Which phase is ``True`` (default ``"solid"``).

        Returns
        -------
        numpy.ndarray
            ``(nx, ny, nz)`` bool, C order, one byte per voxel.

        Raises
        ------
        InvalidInputError
            A voxel size that is not positive, or an image of more than 4e9 voxels.

        Examples
        --------
        >>> import proppack
        >>> pack = proppack.Packing.from_arrays([[0.5, 0.5, 0.5]], [0.5], (1.0, 1.0, 2.0))
        >>> img = pack.voxelize(voxel_size=0.25)
        >>> img.shape, bool(img[1, 1, 1]), bool(img[0, 0, 0])
        ((4, 4, 8), True, False)
        """
        return _proppack.voxelize(self, voxel_size, voxels_per_diameter, phase)
