"""Log-log plot of the packer's cost per sphere against the pack size.

Reads the CSV block printed by the scaling example and writes a PNG:

    cargo run --release -p proppack-core --example scaling > scaling.txt
    python benches/plot_scaling.py scaling.txt benches/results/scaling.png

Needs matplotlib (``pip install matplotlib``).
"""

from __future__ import annotations

import math
import sys


def read_rows(path: str) -> list[tuple[float, float, float]]:
    """The (spheres, seconds, peak bytes) rows after the ``csv`` line."""
    rows = []
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    start = lines.index("csv") + 2  # skip the "csv" marker and the header
    for line in lines[start:]:
        if line.strip():
            n, t, b = (float(v) for v in line.split(","))
            rows.append((n, t, b))
    return rows


def slope(xs: list[float], ys: list[float]) -> float:
    """Least-squares slope of log(y) against log(x)."""
    lx, ly = [math.log(x) for x in xs], [math.log(y) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / sum((a - mx) ** 2 for a in lx)


def main() -> None:
    source, target = sys.argv[1], sys.argv[2]
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = read_rows(source)
    n = [r[0] for r in rows]
    t = [r[1] for r in rows]
    per_sphere_us = [1e6 * r[1] / r[0] for r in rows]
    bytes_per_sphere = [r[2] / r[0] for r in rows]
    k = slope(n, t)
    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.6), constrained_layout=True)
    a.loglog(n, per_sphere_us, "o-", label=f"wall time / N (time ~ N^{k:.3f})")
    a.axhline(4.0, color="grey", ls="--", label="target 250,000 spheres/s")
    a.set_xlabel("spheres N")
    a.set_ylabel("microseconds per sphere")
    a.set_ylim(1, 20)
    a.legend(frameon=False)
    a.set_title("proppack simulate, one core")
    b.loglog(n, bytes_per_sphere, "s-", color="C1", label="peak memory growth / N")
    b.axhline(256, color="grey", ls="--", label="target 256 B")
    b.set_xlabel("spheres N")
    b.set_ylabel("bytes per sphere")
    b.legend(frameon=False)
    fig.savefig(target, dpi=110)
    print(f"wrote {target}: time ~ N^{k:.3f}")


if __name__ == "__main__":
    main()
