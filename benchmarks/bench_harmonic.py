"""Frequency-domain AOT model (issue 11): accuracy over a well family and speed.

Run:  NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 PYTHONPATH=src .venv/bin/python \\
          benchmarks/bench_harmonic.py [--family] [--speed] [--cache FILE]

--family: every well of ``tests/well_family.py`` plus the case study: hookload gain of each
  AOT model (averaged = the paper's Eq. 5-11; harmonic = the default, three harmonics with
  AFT friction; harmonic_h1 = the describing function with the calibrated gain 1.1;
  df_4_over_pi = the same with the harmonic-balance gain 4/pi)
  against the coupled dynamics (``analysis.validation.compare_depth``, mean-field fixed point,
  the reference), at the case's own mesh. Results are cached per well in ``--cache``
  (JSON, default out/harmonic-family.json): a second run only computes what is missing.
--speed: (a) harmonic_straight (H = 1 and H = 3) vs simulate_straight on the same straight
  string; (b) the AOT models (model.run: averaged, harmonic H = 1, and the multi-harmonic
  candidates of SPEED_SETTINGS) vs ``aotdrag dynamic`` (compare_depth, coupled) on the case
  study at equal mesh. Ratios measured side by side in one run.
"""

from __future__ import annotations

import argparse
import dataclasses
import hashlib
import json
import math
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np

import aotdrag
from aotdrag import model
from aotdrag.analysis.validation import compare_depth

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from well_family import family

CASE = Path(aotdrag.__file__).parent / "examples" / "case-study.yaml"


def _with_model(case, kind, **opts):
    return dataclasses.replace(case, aot_model=kind,
                               aot_options={**(case.aot_options or {}), **opts})


def _timed(fn, repeats=1):
    best, out = math.inf, None
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return out, best


def reference(case) -> dict:
    """The coupled dynamics (mean-field fixed point, at most 3 extra runs): the reference."""
    cmp, t_dyn = _timed(lambda: compare_depth(case, coupled_iterations=3))
    return {"hookload_static_N": cmp.row["hookload_static_N"],
            "gain_dynamic_N": cmp.row["gain_dynamic_coupled_N"], "time_dynamic_s": t_dyn,
            "L_dynamic_m": cmp.row["L_dynamic_m"], "u_max_dynamic_m": cmp.row["u_max_dynamic_m"],
            "converged": bool(cmp.row["converged"])}


#: the AOT models compared: column name -> (aot_model kind, options)
MODELS = {"averaged": ("averaged", {}),
          "harmonic": ("harmonic", {}),                       # the default: H = 3
          "harmonic_h1": ("harmonic", {"harmonics": 1}),      # describing function, gain 1.1
          "df_4_over_pi": ("harmonic", {"harmonics": 1, "gain": 4 / math.pi})}


def models(case) -> dict:
    """Gain (N), time (s) and tool amplitude (m) of each AOT model on ``case``."""
    row = {}
    for name, (kind, opts) in MODELS.items():
        c = _with_model(case, kind, **opts)
        res, t = _timed(lambda c=c: model.run(c), 1)
        row[f"gain_{name}_N"] = res.with_aot.hookload - res.base.hookload
        row[f"time_{name}_s"] = t
        row[f"u_max_{name}_m"] = res.aot[0].u_max_m
    return row


def cached_rows(wells, cache_path: Path, load) -> dict:
    """For each (name, yaml_text) of ``wells``: the reference, cached in ``cache_path``
    per well (keyed by the case text, written atomically after each new one, so an
    interrupted run keeps what it finished), and the models, re-run every time (seconds),
    so a change of a model needs no new dynamics. ``load(name, text)`` builds the case."""
    cache = json.loads(cache_path.read_text()) if cache_path.exists() else {}
    out = {}
    for name, text in wells:
        key = hashlib.sha1(text.encode()).hexdigest()[:12]
        case = load(name, text)
        t0 = time.perf_counter()
        ref = cache.get(name, {})
        if ref.get("text_key") != key:
            ref = {**reference(case), "text_key": key}
            cache[name] = ref
            cache_path.parent.mkdir(parents=True, exist_ok=True)
            tmp = cache_path.with_suffix(".tmp")
            tmp.write_text(json.dumps(cache, indent=1, default=float))
            tmp.replace(cache_path)
        out[name] = {**ref, **models(case)}
        print(f"{name}: {time.perf_counter() - t0:.1f} s", flush=True)
    return out


def run_family(cache_path: Path, n=22, seed=11):
    """The slide family (and, for the default seed, the case study): :func:`cached_rows`."""
    wells = [*family(n, seed)] + ([("case study", CASE.read_text())] if seed == 11 else [])
    return cached_rows(wells, cache_path, lambda name, text: aotdrag.load_case(
        CASE if name == "case study" else text))


def table(rows):
    cols = list(MODELS)
    print("| well | no-AOT hookload [kN] | dynamic gain [kN] | "
          + " | ".join(f"{c} [%]" for c in cols) + " |")
    print("|---|---:|---:|" + "---:|" * len(cols))
    errs = {c: [] for c in cols}
    for name, r in rows.items():
        g = r["gain_dynamic_N"]
        cells = []
        for c in cols:
            e = 100 * (r[f"gain_{c}_N"] - g) / g
            errs[c].append(e)
            cells.append(f"{e:+.1f}")
        print(f"| {name} | {r['hookload_static_N'] / 1e3:.1f} | {g / 1e3:.1f} | "
              + " | ".join(cells) + " |")
    print()
    print("| model | wells | mean [%] | median abs [%] | 90th pct abs [%] | max abs [%] "
          "| within 5 % |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for c, e in errs.items():
        e = np.array(e)
        print(f"| {c} | {e.size} | {e.mean():+.1f} | {np.median(np.abs(e)):.1f} | "
              f"{np.percentile(np.abs(e), 90):.1f} | {np.abs(e).max():.1f} | "
              f"{int(np.sum(np.abs(e) <= 5))}/{e.size} |")


#: multi-harmonic settings timed by --speed (H, eta): the candidates for the default model
SPEED_SETTINGS = ((3, 0.1), (3, 0.05), (5, 0.1))


def speed():
    """Ratios side by side in one run: (a) the straight string in the frequency domain
    (describing function, and H = 3 harmonic balance) against the time domain; (b) the AOT
    models (model.run) against ``aotdrag dynamic`` (coupled) on the case study."""
    from aotdrag.dynamics import harmonic_straight, simulate_straight
    for el in (5.0, 2.0):
        kw = {"length": 4000.0, "od": 0.127, "id": 0.1086, "inclination": 90.0,
              "mu_s": 0.3, "mu_d": 0.3, "force": 50e3, "omega": 100.0, "rop": 0.005,
              "element_length": el}
        simulate_straight(**kw)
        harmonic_straight(**kw)
        harmonic_straight(**kw, harmonics=3)
        td, t_td = _timed(lambda kw=kw: simulate_straight(**kw), 3)
        hb, t_hb = _timed(lambda kw=kw: harmonic_straight(**kw), 5)
        h3, t_h3 = _timed(lambda kw=kw: harmonic_straight(**kw, harmonics=3), 3)
        print(f"straight string 4 km, {len(td.x) - 1} elements of {el:g} m: time domain "
              f"{t_td * 1e3:.1f} ms (gain {td.mean_tension_change[0] / 1e3:.1f} kN); "
              f"describing function {t_hb * 1e3:.2f} ms (gain {hb.hookload_change / 1e3:.1f} "
              f"kN): ratio {t_td / t_hb:.1f}x; H = 3, eta = 0.1: {t_h3 * 1e3:.1f} ms (gain "
              f"{h3.hookload_change / 1e3:.1f} kN, {h3.iterations} Newton steps): ratio "
              f"{t_td / t_h3:.1f}x", flush=True)
    case = aotdrag.load_case(CASE)
    model.run(case)
    cmp, t_dyn = _timed(lambda: compare_depth(case, coupled_iterations=3), 1)
    print(f"case study: aotdrag dynamic (coupled, {cmp.row['coupled_iterations']} extra runs) "
          f"{t_dyn:.2f} s, gain {cmp.row['gain_dynamic_coupled_N'] / 1e3:.1f} kN", flush=True)
    runs = [("averaged", {}), ("harmonic", {}), ("harmonic", {"harmonics": 1})]
    runs += [("harmonic", {"harmonics": H, "eta": eta}) for H, eta in SPEED_SETTINGS]
    for kind, opts in runs:
        c = _with_model(case, kind, **opts)
        model.run(c)
        res, t = _timed(lambda c=c: model.run(c), 3)
        label = kind + ("".join(f" {k}={v}" for k, v in opts.items()) or (
            " (the default model)" if kind == "harmonic" else " (the paper's)"))
        print(f"  {label}: {t * 1e3:.1f} ms, gain "
              f"{(res.with_aot.hookload - res.base.hookload) / 1e3:.2f} kN: ratio "
              f"{t_dyn / t:.0f}x", flush=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--family", action="store_true")
    ap.add_argument("--speed", action="store_true")
    ap.add_argument("--cache", default=None, help="default out/harmonic-family[-SEED].json")
    ap.add_argument("--seed", type=int, default=11, help="family seed (11: the table in "
                    "docs/aot-models.md; another seed: a hold-out family)")
    ap.add_argument("--n", type=int, default=22, help="wells in the family")
    args = ap.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f}")
    if args.family:
        cache = args.cache or str(ROOT / "out" / ("harmonic-family.json" if args.seed == 11
                                                   else f"harmonic-family-{args.seed}.json"))
        table(run_family(Path(cache), args.n, args.seed))
    if args.speed:
        speed()


if __name__ == "__main__":
    main()
