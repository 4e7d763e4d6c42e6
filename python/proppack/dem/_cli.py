"""``proppack compact`` and ``proppack conductivity``: closure stress from the command line.

The Rust command line hands these two subcommands to this module (``python
-m proppack compact ...``), since LAMMPS is driven from Python. Exit status:
0 success, 2 bad input or a run that did not reach rest, 130 Ctrl-C.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import List, Optional

from .. import _proppack
from .._io import read
from .._materials import MATERIALS
from ._compact import compact
from ._curve import DEFAULT_STRESSES, conductivity_curve

__all__ = ["main"]

EXIT_ERROR = 2
EXIT_INTERRUPTED = 130


def _common(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("pack", help="the pack file (.csv, .vtp, .data, .xyz), with fracture faces along x")
    parser.add_argument(
        "--stress-unit", default="psi", help=f"unit of the stresses: {', '.join(_proppack.STRESS_UNIT_NAMES)}"
    )
    parser.add_argument(
        "--proppant", required=True, help=f"the grains' material: {', '.join(MATERIALS)}"
    )
    parser.add_argument("--rock", required=True, help="the faces' material (a name as for --proppant)")
    parser.add_argument("--unit", default=None, help="the pack file's length unit, for files that record none")
    parser.add_argument("--json", action="store_true", help="print the result as JSON on stdout")
    parser.add_argument("-q", "--quiet", action="store_true", help="no progress line")


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="proppack", description="Closure stress on a pack, by LAMMPS.")
    commands = parser.add_subparsers(dest="command", required=True)
    one = commands.add_parser("compact", help="press a pack between its fracture faces to a closure stress")
    _common(one)
    one.add_argument("--stress", type=float, required=True, help="the closure stress")
    one.add_argument("-o", "--out", default=None, help="write the compacted pack there (format by extension)")
    curve = commands.add_parser("conductivity", help="conductivity against closure stress, loaded in stages")
    _common(curve)
    curve.add_argument(
        "--stresses",
        default=",".join(f"{s:g}" for s in DEFAULT_STRESSES),
        help="the stresses in loading order, comma-separated",
    )
    curve.add_argument("--resolution", type=float, default=None, help="flow nodes per Sauter diameter")
    curve.add_argument("--axis", default=None, help="flow axis (z along the fracture by default)")
    curve.add_argument("-o", "--out", default=None, help="write the table there: .csv or .json")
    curve.add_argument("--plot", default=None, help="draw the API RP 19D-style chart there (PNG, SVG, PDF)")
    return parser


def main(argv: Optional[List[str]] = None) -> int:
    """Run ``compact`` or ``conductivity``; returns the exit status."""
    args = _parser().parse_args(argv)
    try:
        pack = read(args.pack, unit=args.unit)
        progress = not args.quiet and sys.stderr.isatty()
        if args.command == "compact":
            result = compact(
                pack, args.stress, proppant=args.proppant, rock=args.rock, stress_unit=args.stress_unit,
                progress=progress,
            )
            if args.out:
                result.pack.write(args.out)
            summary = dict(result.to_dict(), output=args.out)
            print(json.dumps(summary, indent=2) if args.json else repr(result))
            return 0 if result.converged else EXIT_ERROR
        stresses = [float(s) for s in args.stresses.split(",") if s.strip()]
        flow = {key: value for key, value in (("resolution", args.resolution), ("axis", args.axis)) if value is not None}
        curve = conductivity_curve(
            pack, stresses, args.stress_unit, proppant=args.proppant, rock=args.rock, flow=flow, progress=progress
        )
        table = curve.to_dict()
        if args.out:
            _write_table(args.out, table)
        if args.plot:
            curve.plot(path=args.plot)
        print(json.dumps(curve.rows, indent=2) if args.json else repr(curve))
        return 0 if all(table["converged"]) else EXIT_ERROR
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except (_proppack.ProppackError, ImportError, ValueError, OSError) as error:
        print(f"error: {error}", file=sys.stderr)
        return EXIT_ERROR


def _write_table(path: str, table: dict) -> None:
    """The table as CSV (a header line, then one row per stage) or JSON (columns)."""
    if path.endswith(".json"):
        with open(path, "w") as f:
            json.dump(table, f, indent=2)
        return
    if not path.endswith(".csv"):
        raise _proppack.InvalidInputError(f"out {path!r} is invalid: must end in .csv or .json")
    columns = list(table)
    with open(path, "w") as f:
        f.write(",".join(columns) + "\n")
        for i in range(len(table[columns[0]])):
            f.write(",".join("" if table[c][i] is None else repr(table[c][i]) for c in columns) + "\n")


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
