"""Plot of k(w) and the conductivity k w of narrow fractures.

Reads the CSV block printed by the flow validation example and writes a PNG:

    cargo run --release -p proppack-flow --example flow_validation -- fractures 6 > fractures.txt
    python benches/plot_fractures.py fractures.txt benches/results/fractures.png

Needs matplotlib (``pip install matplotlib``).
"""

from __future__ import annotations

import sys
from collections import defaultdict


def read_rows(path: str) -> dict[float, list[tuple[float, float, float]]]:
    """(w, porosity, k) rows after the ``csv`` line, by resolution."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    start = lines.index("csv") + 2  # skip the "csv" marker and the header
    rows: dict[float, list[tuple[float, float, float]]] = defaultdict(list)
    for line in lines[start:]:
        if line.strip():
            w, res, porosity, k, _steps, _seconds = (float(v) for v in line.split(","))
            rows[res].append((w, porosity, k))
    return rows


def main(source: str, target: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = read_rows(source)
    fig, (left, right) = plt.subplots(1, 2, figsize=(9, 3.6), dpi=120)
    for res, points in sorted(rows.items()):
        points.sort()
        w = [p[0] for p in points]
        k = [p[2] for p in points]
        label = f"{res:g} nodes per d"
        left.plot(w, k, "o-", label=label)
        right.plot(w, [a * b for a, b in zip(w, k)], "o-", label=label)
    left.set(xlabel="fracture width w / d", ylabel="k / d$^2$", title="permeability along z")
    right.set(xlabel="fracture width w / d", ylabel="k w / d$^3$", title="conductivity k w")
    for ax in (left, right):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(target)
    print(f"wrote {target}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
