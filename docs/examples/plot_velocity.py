"""
The velocity field of the pore space
====================================

:func:`proppack.permeability` solves a Stokes flow along z through the pore
space by the lattice-Boltzmann method, on the exact geometry of the spheres,
and with ``velocity=True`` keeps the velocity of every lattice node (in
units of the superficial velocity, zero in the solid). Here a small pack of
one size at 10 nodes per diameter (12, the default, or more for results):
the speed on a cross-section of the flow, and on a section along it. The
grains are the black discs; most of the flow goes through a few wide pores.
"""

import matplotlib.pyplot as plt
import numpy as np

import proppack

pack = proppack.simulate(width=3.0, height=3.0, length=5.0, diameter=0.6, seed=1)
flow = proppack.permeability(pack, axis="z", resolution=10, velocity=True, progress=False)
print(flow)

speed = np.linalg.norm(flow.velocity, axis=-1)  # (nx, ny, nz)
nx, ny, nz = speed.shape
dx = flow.velocity_spacing
x0, y0, z0 = flow.velocity_origin
print(f"{nx} x {ny} x {nz} nodes, spacing {dx:.3g} {pack.unit}, k = {flow.darcy:.0f} D")

# %%
# The lattice holds the sample window along z (the bulk of the pack, 2
# diameters from the floor and from the top) and its mirror image; the
# sections below are cut in the window. The colour scale ends at the 99th
# percentile of the speed, so that the slower pores show too.

k = nz // 4  # the middle of the window
j = ny // 2
fig, (across, along) = plt.subplots(1, 2, figsize=(9, 4.2), layout="constrained")
image = across.imshow(
    speed[:, :, k].T,
    origin="lower",
    extent=(x0, x0 + nx * dx, y0, y0 + ny * dx),
    cmap="magma",
    vmin=0.0,
    vmax=np.percentile(speed, 99),
)
across.set_title(f"across the flow, z = {z0 + (k + 0.5) * dx:.2f} {pack.unit}")
across.set_xlabel(f"x [{pack.unit}]")
across.set_ylabel(f"y [{pack.unit}]")
along.imshow(
    speed[:, j, : nz // 2].T,
    origin="lower",
    extent=(x0, x0 + nx * dx, z0, z0 + (nz // 2) * dx),
    cmap="magma",
    vmin=image.norm.vmin,
    vmax=image.norm.vmax,
)
along.set_title(f"along the flow, y = {y0 + (j + 0.5) * dx:.2f} {pack.unit}")
along.set_xlabel(f"x [{pack.unit}]")
along.set_ylabel(f"z [{pack.unit}]")
fig.colorbar(image, ax=along, label="|u| / superficial velocity")
plt.show()
