"""``optimize`` with the default AOT model (objective: WOB at the case's hookload, the
default constraints and 41 candidates): the issue's baseline (e56e44a) against this
checkout, side by side in one run, on the issue's 6.5 km lateral and three family wells
(the harness of ``benchmarks/bench_limits.py``: one interpreter per side, alternating;
wall and CPU time, model runs, the optimum each finds).

    .venv/bin/python benchmarks/bench_optimize.py [--base PYTHON] [--wells lateral,0,2,3]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_limits import BASE, show, side_by_side


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--base", default=BASE)
    ap.add_argument("--wells", default="lateral,0,2,3")
    ap.add_argument("--rounds", type=int, default=1)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    rows = side_by_side("optimize", a.wells.split(","), False, a.base, a.rounds)
    if a.json:
        print(json.dumps(rows, default=float))
    else:
        show(rows, "optimize")


if __name__ == "__main__":
    main()
