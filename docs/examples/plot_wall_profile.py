"""
The wall effect: porosity across the fracture
=============================================

Grains against a flat wall are ordered into layers, and the pore space is
larger there than in the bulk. :meth:`proppack.Packing.profile` gives the
exact porosity of thin slabs across the width (sphere-slab intersection
volumes, no sampling), over the whole box; :meth:`proppack.Packing.porosity`
is their mean and :meth:`proppack.Packing.bulk_porosity` the porosity 2 d
away from every wall, floor and top (the profile's slabs also cross the side
walls and the loose top of the pack, so they lie above it). Here one size,
d = 0.6 mm, in a fracture 8 d wide: the first layer of grains against each
face leaves a porosity close to 1 at the face, and the oscillations fade
over a few diameters.
"""

import matplotlib.pyplot as plt

import proppack

d = 0.6
pack = proppack.simulate(width=8 * d, height=6.0, length=6.0, diameter=d, seed=1)
centres, porosity = pack.profile("x", bin_width=d / 40)
whole, bulk = pack.porosity(), pack.bulk_porosity()
print(f"whole box {whole:.4f}, bulk {bulk:.4f}")

fig, ax = plt.subplots(figsize=(7, 3.5), layout="constrained")
ax.plot(centres / d, porosity, lw=1.2, label="slab porosity")
ax.axhline(whole, color="tab:gray", ls=":", label=f"whole box {whole:.3f}")
ax.axhline(bulk, color="tab:orange", ls="--", label=f"bulk {bulk:.3f}")
ax.set_xlim(0.0, pack.box[0] / d)
ax.set_ylim(0.0, 1.0)
ax.set_xlabel("x / d (across the width, fracture faces at both ends)")
ax.set_ylabel("porosity")
ax.legend(loc="lower center", ncol=3)
ax.grid(True, color="0.9")
plt.show()

# %%
# The same profiles along all three axes, drawn by proppack itself (this is
# what ``proppack analyze --plot`` draws):

figure = proppack.plot_profiles(pack)
