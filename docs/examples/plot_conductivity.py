"""
Conductivity against closure stress
===================================

A lab cell (API RP 19D) loads 2 lb/ft2 of proppant between two rock faces
and measures the conductivity k w as it closes them. Here the same with a
20/40 lightweight ceramic between sandstone faces: the width is solved for
the loading, :func:`proppack.conductivity_curve` presses the pack with
LAMMPS (Hertz-Mindlin contacts; the ``dem`` extra) stage by stage and runs
the flow solver at each stage, at a coarse 6 nodes per diameter (8-12 for
results) on a small 3 x 3 mm face. The model is elastic: an upper bound of
a lab cell's curve, whose loss comes mostly from crushing, fines and time
at temperature, which are not modelled.
"""

import proppack

pack = proppack.simulate(height=3.0, length=3.0, grade="20/40", seed=1,
                         concentration=2.0, material="lightweight_ceramic")
print(f"width {pack.box[0]:.3f} mm for {pack.concentration('lb/ft2'):.2f} lb/ft2")

curve = proppack.conductivity_curve(pack, [2000, 4000, 6000, 8000], proppant="lightweight_ceramic",
                                    rock="sandstone", flow=dict(resolution=6), progress=False)
for row in curve.rows:
    print(f"{row['stress']:7,.0f} psi: width {row['width']:.3f} mm, porosity {row['porosity']:.3f}, "
          f"{row['conductivity_md_ft']:7,.0f} mD.ft")

# %%
# Against the vendor's sheet for CARBOLITE 20/40 at 2 lb/ft2 (mD.ft), as in
# the tutorial:

sheet = {2000: 10700, 4000: 8900, 6000: 6000, 8000: 3700}
figure = curve.plot(reference=sheet, reference_label="CARBOLITE 20/40, 2 lb/ft2 (vendor sheet)")
