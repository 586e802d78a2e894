"""``limits`` with the default AOT model: the issue's baseline (e56e44a) against this
checkout, side by side in one run, on the issue's 6.5 km lateral and three family wells.

Each side runs in its own interpreter (the baseline's venv imports the baseline's aotdrag;
this one imports this checkout's): ``limits(case)`` as ``aotdrag limits --json`` computes
it without the reach, and with the reach at the case's WOB (what the CLI adds by default).
The two interpreters alternate, case by case, so that a change of the machine's load
falls on both; wall and CPU time (``time.process_time``) per case, the model runs
counted (``model.run`` calls), and the answers side by side (largest WOB with and
without the AOT). The kernels are compiled and the mesh cached before timing.

    .venv/bin/python benchmarks/bench_limits.py [--base /work/wt/base/.venv/bin/python]
        [--wells lateral,0,2,3] [--no-reach] [--json]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve()
TESTS = HERE.parents[1] / "tests"
BASE = "/work/wt/base/.venv/bin/python"


def load(well):
    """The case of ``well``: ``lateral`` (the issue's, default AOT model) or a family
    well's index (tests/well_family.py)."""
    sys.path.insert(0, str(TESTS))
    import aotdrag
    if well == "lateral":
        from test_limits_wells import lateral_text
        return aotdrag.load_case(lateral_text(aot_model="harmonic"))
    from well_family import family
    return aotdrag.load_case(family(6)[int(well)][1])


def counted(fn):
    """(fn(), wall s, CPU s, model runs)."""
    import functools

    from aotdrag import model
    n = [0]
    orig = model.run

    @functools.wraps(orig)
    def run(*a, **k):
        n[0] += 1
        return orig(*a, **k)
    model.run = run
    try:
        t, c = time.perf_counter(), time.process_time()
        out = fn()
        return out, time.perf_counter() - t, time.process_time() - c, n[0]
    finally:
        model.run = orig


def worker(well, what, reach):
    """One timing in this interpreter: JSON on stdout."""
    from aotdrag import model
    case = load(well)
    model.run(case)                        # kernels compiled, mesh cached
    if what == "limits":
        from aotdrag.analysis import limits as L
        c = L.drilling_case(case)
        rw = c.operation.wob if reach else None
        res, wall, cpu, n = counted(lambda: L.limits(c, reach_wob=rw))
        answer = {"max_wob_N": res.with_aot.wob_N, "max_wob_without_aot_N":
                  res.without_aot.wob_N, "reach_m": None if res.reach is None
                  else res.reach.depth_m,
                  "transfer_N": [float(x) for x in res.weight_transfer.hookload_N]}
    else:
        from aotdrag.analysis.optimize import optimize_position
        res, wall, cpu, n = counted(lambda: optimize_position(case))
        answer = {"best_position_m": None if res.best is None else res.best["position_m"],
                  "best_objective": None if res.best is None else res.best["objective"]}
    print(json.dumps({"wall_s": wall, "cpu_s": cpu, "runs": n, **answer}))


def side_by_side(what, wells, reach=False, base=BASE, rounds=1):
    """Rows per well: baseline and this checkout, alternating interpreters."""
    rows = []
    for well in wells:
        got = {}
        for _ in range(rounds):
            for side, py in (("base", base), ("this", sys.executable)):
                cmd = [py, str(HERE), "--worker", what, well] + (["--reach"] if reach else [])
                out = subprocess.run(cmd, capture_output=True, text=True, check=True)
                d = json.loads(out.stdout.strip().splitlines()[-1])
                best = got.get(side)
                if best is None or d["cpu_s"] < best["cpu_s"]:
                    got[side] = d
        rows.append({"well": well, **{f"{k}_{s}": v for s in got for k, v in got[s].items()
                                      if not isinstance(v, list)},
                     "ratio_wall": got["base"]["wall_s"] / got["this"]["wall_s"],
                     "ratio_cpu": got["base"]["cpu_s"] / got["this"]["cpu_s"],
                     "max_abs_transfer_diff_N": max((abs(a - b) for a, b in zip(
                         got["base"].get("transfer_N", []), got["this"].get("transfer_N",
                                                                             []))),
                         default=None)})
    return rows


def show(rows, title):
    print(title)
    keys = [k for k in rows[0] if k != "well"]
    print("well      " + " ".join(f"{k:>22}" for k in keys))
    for r in rows:
        print(f"{r['well']:<9} " + " ".join(
            f"{r[k]:>22.4g}" if isinstance(r[k], float) else f"{r[k]!s:>22}"
            for k in keys))


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--worker", nargs=2, metavar=("WHAT", "WELL"))
    ap.add_argument("--reach", action="store_true")
    ap.add_argument("--no-reach", action="store_true")
    ap.add_argument("--base", default=BASE)
    ap.add_argument("--wells", default="lateral,0,2,3")
    ap.add_argument("--rounds", type=int, default=1)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    if a.worker:
        worker(a.worker[1], a.worker[0], a.reach)
        return
    wells = a.wells.split(",")
    out = {"limits": side_by_side("limits", wells, False, a.base, a.rounds)}
    if not a.no_reach:
        out["limits_reach"] = side_by_side("limits", wells, True, a.base, a.rounds)
    if a.json:
        print(json.dumps(out, default=float))
        return
    for k, rows in out.items():
        show(rows, k)


if __name__ == "__main__":
    main()
