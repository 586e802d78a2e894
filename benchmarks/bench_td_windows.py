"""The hybrid's time-domain windows: CPU time and windows of its reduced drivers, old
against new in one run (issue 24).

Run:  NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 .venv/bin/python \\
          benchmarks/bench_td_windows.py [--src A/src B/src] [--repeat 3] \\
          [--only static_peak,at_rest] [--skip holdout-11 multi-02]

Each ``--src`` is an aotdrag source tree (default: this checkout's); for every repetition
each tree runs, in its own process (interleaved, so the machine's load hits all alike), one
``model.run`` of the hybrid (default options) on every well of the families of
``tests/well_family_wide.py`` with one of the ``--only`` tags, not skipped, after one untimed
run (kernels compiled or loaded). Printed per tree: CPU seconds (``time.process_time``) of
all the runs, of the drivers (``hybrid_solve.run_reduced`` / ``run_settled``), windows run,
split into the non-rotating problems (the compiled window loops) and the rotating ones
(``run_periodic``, the dynamics' driver, not changed), and the sum of the gains (kN), which
must be the same for every tree; ``best``: the run of least driver CPU time.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _child(args):
    import dataclasses
    import time
    import warnings
    sys.path.insert(0, str(ROOT / "tests"))
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from bench_hybrid_sweep import FAMILIES, load

    from aotdrag import model
    from aotdrag.aot.models import hybrid_solve
    warnings.simplefilter("ignore")
    count = {"windows": 0, "cpu": 0.0, "rot_windows": 0, "rot_cpu": 0.0}

    def wrap(f):
        def run(problem, *a, **k):
            t = time.process_time()
            r = f(problem, *a, **k)
            pre = "rot_" if problem.nodes.rotating else ""   # run_periodic's, unchanged
            count[pre + "cpu"] += time.process_time() - t
            count[pre + "windows"] += r.periods
            return r
        return run
    hybrid_solve.run_reduced = wrap(hybrid_solve.run_reduced)
    hybrid_solve.run_settled = wrap(hybrid_solve.run_settled)
    only = set(args.only.split(",")) if args.only else None
    cases = [load(text) for fam in FAMILIES for name, text, tags in fam()
             if name.split(" ")[0] not in args.skip
             and (not only or any(tags.get(k) for k in only))]
    model.run(dataclasses.replace(cases[0], aot_model="hybrid"))      # untimed
    count.update(windows=0, cpu=0.0, rot_windows=0, rot_cpu=0.0)
    gains = []
    t = time.process_time()
    for c in cases:
        r = model.run(dataclasses.replace(c, aot_model="hybrid", aot_options={}))
        gains.append(r.with_aot.hookload - r.base.hookload)
    cpu = time.process_time() - t
    print(json.dumps({"wells": len(cases), "cpu": cpu, "driver_cpu": count["cpu"],
                      "windows": count["windows"], "rot_cpu": count["rot_cpu"],
                      "rot_windows": count["rot_windows"], "gains": gains}))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--src", nargs="*", default=[str(ROOT / "src")])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--only", default="static_peak,at_rest")
    ap.add_argument("--skip", nargs="*", default=["holdout-11", "multi-02"])
    ap.add_argument("--child", action="store_true")
    args = ap.parse_args(argv)
    if args.child:
        return _child(args)
    best = {}
    for rep in range(args.repeat):
        for src in args.src:
            env = {**os.environ, "PYTHONPATH": src, "NUMBA_NUM_THREADS": "1",
                   "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
            out = subprocess.run([sys.executable, __file__, "--child", "--only", args.only,
                                  "--skip", *args.skip], env=env, check=True,
                                 capture_output=True, text=True).stdout
            r = json.loads(out.strip().splitlines()[-1])
            print(f"{rep} {src}: wells {r['wells']} cpu {r['cpu']:.2f} s, drivers "
                  f"{r['driver_cpu']:.2f} s, windows {r['windows']} (rotating, run_periodic: "
                  f"{r['rot_cpu']:.2f} s, {r['rot_windows']} windows), gain sum "
                  f"{sum(r['gains']) / 1e3:.6f} kN", flush=True)
            if src not in best or r["driver_cpu"] < best[src]["driver_cpu"]:
                best[src] = r
    for src, r in best.items():
        print(f"best {src}: cpu {r['cpu']:.2f} s, drivers {r['driver_cpu']:.2f} s, windows "
              f"{r['windows']}, {r['driver_cpu'] / max(r['windows'], 1) * 1e6:.0f} us a "
              f"window; rotating {r['rot_cpu']:.2f} s, {r['rot_windows']} windows; gains "
              f"{' '.join(f'{g:.6e}' for g in r['gains'])}")


if __name__ == "__main__":
    main()
