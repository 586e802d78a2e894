"""AOT models against the coupled axial dynamics on rotating-drilling wells (issue 11).

Run:  NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 PYTHONPATH=src .venv/bin/python \\
          benchmarks/bench_rotating.py [--cache FILE] [--n N] [--seed S] [--case-study RPM]

Every well of ``tests/well_family.py:rotating_family`` (the family's generator, rotate on
bottom at 40-160 rpm): hookload gain of each AOT model (averaged = the paper's Eq. 5-11 with
the period average of the friction vector; harmonic = frequency-domain U(x), the default
three harmonics; harmonic_h1 = one harmonic) against the coupled rotating dynamics
(``analysis.validation.compare_depth``, mean-field fixed point: the reference), at the case's
own mesh; ``--case-study RPM`` adds the paper's case study drilled rotating at RPM (its WOB
and ROP; a few minutes: 5.5 km of 1 m elements). The reference and the models are the functions of ``bench_harmonic.py``.
References are cached per well in ``--cache`` (JSON, default out/harmonic-rotating.json,
keyed by the case text): a second run only computes what is missing. With rotation the gain
is small (the rotation already removes most of the axial drag), so the errors are printed
both in % of the gain and in N. The times: the models' model.run (one run, cold caches of
the case) and the reference's compare_depth (all its runs), as cached.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np

import aotdrag

ROOT = Path(__file__).resolve().parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT.parent / "tests"))
import bench_harmonic
from bench_harmonic import CASE
from well_family import rotating_family

#: the AOT models compared: column name -> (aot_model kind, options)
MODELS = {"averaged": ("averaged", {}),
          "harmonic": ("harmonic", {}),                       # the default: H = 3
          "harmonic_h1": ("harmonic", {"harmonics": 1})}


def case_study(rpm: float) -> tuple[str, str]:
    """The paper's case study drilled rotating on bottom at ``rpm`` (its WOB and ROP)."""
    text = CASE.read_text().replace("  mode: slide\n",
                                    f"  mode: drill_rotating\n  rpm: {rpm:g}\n", 1)
    return f"case study {rpm:g} rpm", text


def run_family(cache_path: Path, n=6, seed=21, case_rpm=()):
    """References cached per well (keyed by the case text); the models re-run every time."""
    bench_harmonic.MODELS = MODELS          # models() reads the module's table of models
    wells = [*rotating_family(n, seed), *(case_study(r) for r in case_rpm)]
    return bench_harmonic.cached_rows(
        wells, cache_path, lambda _name, text: aotdrag.load_case(text, base_dir=CASE.parent))


def table(rows):
    """The gains (N) and each model's error in % of the dynamic gain and in N, then the
    distribution (``bench_harmonic.table``'s summary, in % and N)."""
    cols = list(MODELS)
    print("| well | no-AOT hookload [kN] | dynamic gain [N] | dynamic time [s] | "
          + " | ".join(f"{c} [%] / [N]" for c in cols) + " |")
    print("|---|---:|---:|---:|" + "---:|" * len(cols))
    pct = {c: [] for c in cols}
    absn = {c: [] for c in cols}
    for name, r in rows.items():
        g = r["gain_dynamic_N"]
        cells = []
        for c in cols:
            d = r[f"gain_{c}_N"] - g
            pct[c].append(100 * d / g)
            absn[c].append(d)
            cells.append(f"{100 * d / g:+.1f} / {d:+.1f}")
        print(f"| {name} | {r['hookload_static_N'] / 1e3:.1f} | {g:.1f} | "
              f"{r['time_dynamic_s']:.0f} | " + " | ".join(cells) + " |")
    print()
    print("| model | wells | mean [%] | median abs [%] | max abs [%] | within 5 % "
          "| max abs [N] | max abs / no-AOT hookload | median time [ms] "
          "| median dynamic / model time |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    h0 = np.array([r["hookload_static_N"] for r in rows.values()])
    t_dyn = np.array([r["time_dynamic_s"] for r in rows.values()])
    for c in cols:
        e, d = np.array(pct[c]), np.array(absn[c])
        t = np.array([r[f"time_{c}_s"] for r in rows.values()])
        print(f"| {c} | {e.size} | {e.mean():+.1f} | {np.median(np.abs(e)):.1f} | "
              f"{np.abs(e).max():.1f} | {int(np.sum(np.abs(e) <= 5))}/{e.size} | "
              f"{np.abs(d).max():.1f} | {np.max(np.abs(d) / h0):.1e} | "
              f"{1e3 * np.median(t):.0f} | {np.median(t_dyn / t):.0f} |")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cache", default=str(ROOT.parent / "out" / "harmonic-rotating.json"))
    ap.add_argument("--seed", type=int, default=21)
    ap.add_argument("--n", type=int, default=6)
    ap.add_argument("--case-study", type=float, nargs="*", default=[], metavar="RPM")
    args = ap.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f}")
    table(run_family(Path(args.cache), args.n, args.seed, args.case_study))


if __name__ == "__main__":
    main()
