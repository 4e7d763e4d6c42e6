"""
A pack, seen through the fracture face
======================================

A 20/40 pack in a 3 mm wide fracture slice, 6 x 6 mm, as the sequential
deposition builds it: every grain rests on grains and walls, none overlaps
another. The picture looks along x, through the face x = 0, and draws every
grain as a disc of its radius, the nearest last, coloured by its height z
(the deposition direction), beside the side view along y.
"""

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import PatchCollection
from matplotlib.patches import Circle, Rectangle

import proppack

pack = proppack.simulate(width=3.0, height=6.0, length=6.0, grade="20/40", seed=1)
pack.check()  # raises proppack.CheckError on any overlap, suspended or outside sphere
print(pack)

# %%
# Draw the discs far to near, so that the nearer grains hide the ones behind.

width, height, length = pack.box
z = pack.centers[:, 2]


def view(ax, across, depth, extent, title):
    order = np.argsort(-pack.centers[:, depth])  # the farthest first
    discs = PatchCollection(
        [Circle((pack.centers[i, across], pack.centers[i, 2]), pack.radii[i]) for i in order],
        cmap="viridis",
        edgecolor="0.15",
        linewidth=0.3,
    )
    discs.set_array(z[order])
    discs.set_clim(0.0, length)
    ax.add_collection(discs)
    ax.add_patch(Rectangle((0.0, 0.0), extent, length, fill=False, edgecolor="k", linewidth=1.0))
    ax.set_xlim(-0.1, extent + 0.1)
    ax.set_ylim(-0.1, length + 0.1)
    ax.set_aspect("equal")
    ax.set_title(title)
    ax.set_xlabel(f"{'xyz'[across]} [{pack.unit}]")
    ax.set_ylabel(f"z [{pack.unit}]")
    return discs


fig, (face, side) = plt.subplots(1, 2, figsize=(8, 5), width_ratios=(height, width), layout="constrained")
discs = view(face, across=1, depth=0, extent=height, title="through the face x = 0")
view(side, across=0, depth=1, extent=width, title="along y")
fig.colorbar(discs, ax=side, label=f"height z [{pack.unit}]")
fig.suptitle(f"{pack.n} grains of 20/40, solid fraction {pack.solid_fraction:.3f}")
plt.show()
