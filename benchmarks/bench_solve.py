"""One default-model (``--model``, default ``hybrid``; the columns say "harmonic", the
model of the first measurements) solve against the paper's model, today's ``main`` and
the coupled dynamics, per family well (issue 24's per-run targets).

Run:  PYTHONPATH=src .venv/bin/python benchmarks/bench_solve.py [--families slide,wide]
          [--main-python /work/main/.venv/bin/python] [--repeat 3] [--dynamic]
          [--clock wall|cpu] [--out FILE]

Per well of ``tests/well_family.py`` (``slide``: the 22 slide wells and the case study)
and ``tests/well_family_wide.py`` (``wide``, ``holdout``, ``nearbit``, ``multitool``):
the best of ``--repeat`` warm ``model.run`` of the default model and of ``averaged`` in
this process, and the same in a worker process started with ``--main-python`` (today's
``main``, its own installed ``aotdrag``), well by well in turn, so the ratios are side by
side in one run. With ``--dynamic``, ``analysis.validation.compare_depth`` (the coupled
axial dynamics, at most 3 extra runs: what ``aotdrag dynamic`` computes) timed once per
well. Printed: a row per well (times in ms, ratios), the gain's relative change against
``main`` and the summary (median and max of each ratio, the max gain change). NUMBA and
BLAS threads are pinned to one in both processes. Ratios only: the machine is shared.
``--clock cpu`` times the process's CPU (``time.process_time``; one thread each) instead of
the wall clock: on a loaded machine the wall clock of a 30 ms run moves by 2x with the
other sessions' load, its CPU time by a few per cent.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import subprocess
import sys
import time
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np

import aotdrag
from aotdrag import model

ROOT = Path(__file__).resolve().parents[1]
CASE = "case-study.yaml"


def _load(text):
    from importlib.resources import files
    if text.startswith("PATH:"):
        return aotdrag.load_case(files("aotdrag") / "examples" / text[5:])
    return aotdrag.load_case(text)


CLOCK = {"wall": time.perf_counter, "cpu": time.process_time}
#: The AOT model timed (``--model``; the package default since 2026-12-20 is ``hybrid``).
MODEL = ["hybrid"]


def _best(case, repeat, clock="wall"):
    model.run(case)                                   # compile, mesh cache
    best, res = np.inf, None
    now = CLOCK[clock]
    for _ in range(repeat):
        t = now()
        res = model.run(case)
        best = min(best, now() - t)
    return best, res


def measure(text, repeat, clock="wall") -> dict:
    """Warm ``model.run`` of the default model and of ``averaged``: best times (s), gain
    (N), the frequency domain's grid nodes and coupling passes."""
    case = _load(text)
    c = dataclasses.replace(case, aot_model=MODEL[0], aot_options={})
    t_h, r = _best(c, repeat, clock)
    t_a, _ = _best(dataclasses.replace(case, aot_model="averaged", aot_options={}), repeat,
                   clock)
    return {"harmonic_s": t_h, "averaged_s": t_a,
            "gain_N": r.with_aot.hookload - r.base.hookload}


def dynamic_time(text) -> float:
    """Wall time (s) of the coupled dynamics (compare_depth, 3 extra runs at most)."""
    from aotdrag.analysis.validation import compare_depth
    case = dataclasses.replace(_load(text), aot_model=MODEL[0], aot_options={})
    t = time.perf_counter()
    compare_depth(case, coupled_iterations=3)
    return time.perf_counter() - t


def worker(repeat, clock="wall"):
    """Measure the wells read from stdin (one JSON string a line), print one JSON a line."""
    import warnings
    warnings.simplefilter("ignore")
    for line in sys.stdin:
        print(json.dumps(measure(json.loads(line), repeat, clock)), flush=True)


def wells(families):
    sys.path.insert(0, str(ROOT / "tests"))
    from well_family import family
    from well_family_wide import holdout_family, multitool_family, nearbit_family, wide_family
    out = []
    for f in families:
        if f == "slide":
            out += [(n, t) for n, t in family()] + [("case study", "PATH:" + CASE)]
        else:
            gen = {"wide": wide_family, "holdout": holdout_family,
                   "nearbit": nearbit_family, "multitool": multitool_family}[f]
            out += [(n, t) for n, t, _ in gen()]
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--families", default="slide,wide,holdout,nearbit,multitool")
    ap.add_argument("--main-python", default="/work/main/.venv/bin/python")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--dynamic", action="store_true")
    ap.add_argument("--clock", choices=sorted(CLOCK), default="wall")
    ap.add_argument("--out")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--model", default="hybrid",
                    help="the AOT model timed (the 'harmonic' columns), default hybrid")
    a = ap.parse_args()
    MODEL[0] = a.model
    if a.worker:
        return worker(a.repeat, a.clock)
    import warnings
    warnings.simplefilter("ignore")
    items = wells(a.families.split(","))
    main_proc = None
    if a.main_python and Path(a.main_python).exists():
        main_proc = subprocess.Popen(
            [a.main_python, __file__, "--worker", "--repeat", str(a.repeat), "--clock",
             a.clock, "--model", a.model],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
            cwd=str(Path(a.main_python).resolve().parents[2]),
            env={k: v for k, v in os.environ.items() if k != "PYTHONPATH"})
    rows = []
    print("| well | harmonic [ms] | main [ms] | averaged [ms] | harmonic/averaged | "
          "main/averaged | speed-up | gain change vs main [%] | dynamic [s] | "
          "dynamic/harmonic |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for k, (name, text) in enumerate(items):
        m = None
        if main_proc is not None and k % 2:           # alternate who goes first
            main_proc.stdin.write(json.dumps(text) + "\n")
            main_proc.stdin.flush()
            m = json.loads(main_proc.stdout.readline())
        b = measure(text, a.repeat, a.clock)
        if main_proc is not None and m is None:
            main_proc.stdin.write(json.dumps(text) + "\n")
            main_proc.stdin.flush()
            m = json.loads(main_proc.stdout.readline())
        row = {"well": name, **b}
        if m is not None:
            row.update(main_s=m["harmonic_s"], main_averaged_s=m["averaged_s"],
                       main_gain_N=m["gain_N"])
        if a.dynamic:
            row["dynamic_s"] = dynamic_time(text)
        rows.append(row)
        rel = (100 * (b["gain_N"] - m["gain_N"]) / m["gain_N"]) if m else np.nan
        # main's own averaged time in its process: its ratio to it, as this branch's
        ma = m["harmonic_s"] / m["averaged_s"] if m else np.nan
        dyn = row.get("dynamic_s", np.nan)
        print(f"| {name[:32]} | {1e3 * b['harmonic_s']:.1f} | "
              f"{1e3 * m['harmonic_s'] if m else np.nan:.1f} | {1e3 * b['averaged_s']:.1f} | "
              f"{b['harmonic_s'] / b['averaged_s']:.1f} | {ma:.1f} | "
              f"{m['harmonic_s'] / b['harmonic_s'] if m else np.nan:.2f} | {rel:+.4f} | "
              f"{dyn:.2f} | {dyn / b['harmonic_s']:.0f} |", flush=True)
    if main_proc is not None:
        main_proc.stdin.close()
        main_proc.wait()
    _summary(rows)
    if a.out:
        Path(a.out).write_text(json.dumps(rows, indent=1))


def _summary(rows):
    def col(f):
        return np.array([f(r) for r in rows], float)
    ratio = col(lambda r: r["harmonic_s"] / r["averaged_s"])
    print(f"\nwells {len(rows)}; harmonic/averaged median {np.median(ratio):.1f}, "
          f"max {np.max(ratio):.1f}, <= 5 on {int(np.sum(ratio <= 5))}")
    if "main_s" in rows[0]:
        mr = col(lambda r: r["main_s"] / r["main_averaged_s"])
        sp = col(lambda r: r["main_s"] / r["harmonic_s"])
        rel = col(lambda r: abs(r["gain_N"] - r["main_gain_N"]) / abs(r["main_gain_N"]))
        print(f"main: harmonic/averaged median {np.median(mr):.1f}, max {np.max(mr):.1f}; "
              f"speed-up over main median {np.median(sp):.2f}, min {np.min(sp):.2f}, "
              f"max {np.max(sp):.2f}; gain change vs main max {100 * np.max(rel):.4f} %")
    if "dynamic_s" in rows[0]:
        dr = col(lambda r: r["dynamic_s"] / r["harmonic_s"])
        print(f"dynamic/harmonic median {np.median(dr):.0f}, min {np.min(dr):.0f}, "
              f">= 300 on {int(np.sum(dr >= 300))} of {len(rows)}")


if __name__ == "__main__":
    main()
