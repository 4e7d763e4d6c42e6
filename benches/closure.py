#!/usr/bin/env python3
"""Conductivity against closure stress for a lightweight ceramic 20/40 at 2 lb/ft2, beside the vendor sheet.

The pack is loaded by areal concentration (the width is solved for), pressed
between sandstone faces in stages of closure stress by LAMMPS
(``proppack.conductivity_curve``), and at each stage the lattice-Boltzmann
solver gives k and the conductivity k w. The reference is the CARBOLITE 20/40
technical data sheet (CARBO Ceramics: 2 lb/ft2, 250 F, 2 % KCl, between Ohio
sandstone): 10,700, 8,900, 6,000 and 3,700 mD.ft at 2,000, 4,000, 6,000 and
8,000 psi. The model is elastic, so it is an upper bound: the sheet's loss
comes mostly from crushing, fines and time at temperature.

Usage::

    python benches/closure.py                       # 10 x 10 mm face, 8 nodes per d -> benches/results/closure/
    python benches/closure.py --face 6 --resolution 6 --out DIR
    python benches/closure.py --d50 0.73              # the sheet's median diameter, log-normal, sigma 1.15

Needs ``pip install ".[dem,plot]"``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time

import proppack

SHEET = {2000.0: 10700.0, 4000.0: 8900.0, 6000.0: 6000.0, 8000.0: 3700.0}
STRESSES = [2000.0, 4000.0, 6000.0, 8000.0, 10000.0]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--face", type=float, default=10.0, help="face height and length, mm")
    parser.add_argument("--resolution", type=float, default=8.0, help="flow nodes per Sauter diameter")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument(
        "--d50", type=float, default=None,
        help="a log-normal size distribution of this median (mm) instead of the ASTM 20/40 grade",
    )
    parser.add_argument("--sigma", type=float, default=1.15, help="its geometric standard deviation")
    parser.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "results", "closure"))
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)

    started = time.perf_counter()
    sizes = dict(grade="20/40") if args.d50 is None else dict(sizes={"d50": args.d50, "sigma": args.sigma})
    pack = proppack.simulate(
        height=args.face, length=args.face, concentration=2.0, material="lightweight_ceramic", seed=args.seed,
        **sizes,
    )
    pack_seconds = time.perf_counter() - started
    unstressed = proppack.permeability(pack, resolution=args.resolution)
    curve = proppack.conductivity_curve(
        pack, STRESSES, proppant="lightweight_ceramic", rock="sandstone", flow=dict(resolution=args.resolution),
        progress=True,
    )
    total = time.perf_counter() - started
    rows = []
    for (compaction, flow), row in zip(curve.stages, curve.rows):
        sheet = SHEET.get(round(compaction.target))
        row.update(
            target=compaction.target, grains=pack.n, compact_seconds=compaction.seconds, compact_steps=compaction.steps,
            flow_seconds=flow.seconds, hertz_valid=compaction.hertz_valid, max_overlap=compaction.max_overlap,
            sheet_md_ft=sheet,
            ratio_to_sheet=(row["conductivity_md_ft"] / sheet) if sheet and row["conductivity_md_ft"] else None,
        )
        rows.append(row)
    result = {
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}",
        "face_mm": args.face, "resolution": args.resolution, "seed": args.seed, "sizes": sizes,
        "grains": pack.n, "width_mm": pack.box[0], "concentration_lb_ft2": pack.concentration(),
        "pack_seconds": pack_seconds,
        "unstressed": {"darcy": unstressed.darcy, "conductivity_md_ft": unstressed.conductivity_md_ft,
                       "porosity": unstressed.porosity, "seconds": unstressed.seconds},
        "stages": rows, "total_seconds": total,
    }
    with open(os.path.join(args.out, "closure.json"), "w") as f:
        json.dump(result, f, indent=2)
    lines = [
        f"{pack.n} grains ({sizes}), width {pack.box[0]:.3f} mm at {pack.concentration():.3f} lb/ft2; "
        f"{args.resolution:g} nodes per d; total {total:.0f} s",
        "",
        "| stress (psi) | width (mm) | strain | porosity | k (D) | conductivity (mD.ft) | sheet (mD.ft) | ratio "
        "| compaction (s, steps) | flow (s) | Hertz valid |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
        f"| 0 | {pack.box[0]:.4f} | 0 | {unstressed.porosity:.4f} | {unstressed.darcy:.0f} | "
        f"{unstressed.conductivity_md_ft:,.0f} | | | | {unstressed.seconds:.0f} | |",
    ]
    for r in rows:
        sheet = f"{r['sheet_md_ft']:,.0f}" if r["sheet_md_ft"] else ""
        ratio = f"{r['ratio_to_sheet']:.2f}" if r["ratio_to_sheet"] else ""
        lines.append(
            f"| {r['stress']:,.0f} | {r['width']:.4f} | {r['strain']:.2%} | {r['porosity']:.4f} | {r['darcy']:.0f} | "
            f"{r['conductivity_md_ft']:,.0f} | {sheet} | {ratio} | {r['compact_seconds']:.0f}, {r['compact_steps']:,} | "
            f"{r['flow_seconds']:.0f} | {'yes' if r['hertz_valid'] else 'no (' + format(r['max_overlap'], '.3f') + ' d)'} |"
        )
    with open(os.path.join(args.out, "closure.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    curve.plot(reference=SHEET, reference_label="CARBOLITE 20/40 data sheet", path=os.path.join(args.out, "closure.png"))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
