"""The hybrid model's convergence on the families and its sweeps (issue 20, fourth round).

Run:  NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 PYTHONPATH=src .venv/bin/python \\
          benchmarks/bench_hybrid_sweep.py wells [--only static_peak,at_rest] [--skip NAME]

``wells``: every well of ``tests/well_family_wide.py`` (all six families) on which the
hybrid solves in time, one ``model.run`` each after one untimed run of a cheap well (the
kernels compiled): gain (kN), wall time (s), windows of the last pass, whether that pass
stopped periodic or stationary (``hybrid_solve``), the warnings; against the coupled
dynamics' gain of the same well as recorded in docs/aot-models.md (the "dynamic gain [kN]"
column of the second round's tables: the reference is deterministic and costs up to
14 min a well, so it is read, not re-run). ``--only`` keeps the wells with one of those
tags. Run it with ``PYTHONPATH`` at another checkout's ``src`` for a before/after.

``--variants periodic,default`` (the default) runs each well with the dynamics' own
driver (``driver: periodic``, the third round's on these wells) and with the default
driver, interleaved per well, so that the machine's load hits both alike. The sweeps'
timings (``aotdrag broomstick`` / ``aotdrag limits`` on the two laterals) are CLI runs,
benchmarks/README.md, "The hybrid in sweeps".
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import aotdrag
from aotdrag import model

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from well_family_wide import (
    holdout_family,
    multitool_family,
    multitool_holdout,
    nearbit_family,
    nearbit_holdout,
    wide_family,
)

FAMILIES = (wide_family, holdout_family, multitool_family, multitool_holdout, nearbit_family,
            nearbit_holdout)


def dynamic_gains(doc=ROOT / "docs" / "aot-models.md") -> dict:
    """Well name -> the coupled dynamics' gain (kN) of docs/aot-models.md's second-round
    tables (column "dynamic gain [kN]")."""
    out, col = {}, None
    for line in doc.read_text().splitlines():
        if line.startswith("| well |"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            col = cells.index("dynamic gain [kN]") if "dynamic gain [kN]" in cells else None
        elif col is not None and line.startswith("| ") and not line.startswith("|---"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            try:
                out.setdefault(cells[0], float(cells[col]))
            except (ValueError, IndexError):
                pass
        elif not line.startswith("|"):
            col = None
    return out


def load(text):
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
        f.write(text)
    try:
        return aotdrag.load_case(f.name)
    finally:
        os.unlink(f.name)


def hybrid_row(case, options=None) -> dict:
    c = dataclasses.replace(case, aot_model="hybrid", aot_options=dict(options or {}))
    t = time.perf_counter()
    res = model.run(c)
    dt = time.perf_counter() - t
    ws = getattr(res.warm_start, "model", None)
    return {"gain": (res.with_aot.hookload - res.base.hookload) / 1e3, "time": dt,
            "time_domain": getattr(ws, "u", None) is not None,
            "warnings": sorted({w.code for w in res.warnings
                                if w.code in ("not_converged", "aot_model_limit")}),
            "messages": [w.message for w in res.warnings if w.code == "not_converged"]}


#: ``--variants``: name -> aot_options of the hybrid (``periodic``: the dynamics' driver
#: with no block stop, the third round's driver on these wells)
VARIANTS = {"default": {}, "periodic": {"driver": "periodic"}}


def wells_main(args):
    ref = dynamic_gains()
    only = set(args.only.split(",")) if args.only else None
    names = args.variants.split(",")
    rows = {n: [] for n in names}
    first = True
    print("| well | dynamic gain [kN] | " + " | ".join(
        f"{n} gain [kN] | {n} [%] | {n} time [s] | {n} warns" for n in names) + " |")
    print("|---|---:|" + "---:|---:|---:|---|" * len(names))
    for fam in FAMILIES:
        for name, text, tags in fam():
            short = name.split(" ")[0]
            if short in args.skip:
                continue
            if only and not any(tags.get(k) for k in only):
                continue
            case = load(text)
            if first:                # compile the kernels once, untimed
                hybrid_row(case)
                first = False
            g = ref.get(name)
            cells, msgs = [], []
            for n in names:          # interleaved: the machine's load hits all alike
                r = hybrid_row(case, VARIANTS[n])
                if not r["time_domain"]:
                    break
                err = 100 * (r["gain"] - g) / g if g else float("nan")
                rows[n].append((short, r, g, err))
                cells.append(f"{r['gain']:.2f} | {err:+.2f} | {r['time']:.2f} | "
                             f"{' '.join(r['warnings']) or '-'}")
                msgs += [f"{n}: {m}" for m in r["messages"]]
            else:
                print(f"| {short} | {g} | " + " | ".join(cells) + " |", flush=True)
                for m in msgs:
                    print(f"|   {m}")
    for n in names:
        times = [r["time"] for _, r, _, _ in rows[n]]
        errs = [abs(e) for *_, e in rows[n] if not math.isnan(e)]
        print(f"{n}: wells {len(times)}, median time {statistics.median(times):.2f} s, total "
              f"{sum(times):.1f} s, max |err| {max(errs):.2f} %, within 5 % "
              f"{sum(e <= 5 for e in errs)}/{len(errs)}, not_converged "
              f"{sum('not_converged' in r['warnings'] for _, r, _, _ in rows[n])}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="what", required=True)
    w = sub.add_parser("wells")
    w.add_argument("--only", default="")
    w.add_argument("--skip", nargs="*", default=["holdout-11"])
    w.add_argument("--variants", default="periodic,default")
    args = ap.parse_args(argv)
    if args.what == "wells":
        wells_main(args)


if __name__ == "__main__":
    main()
