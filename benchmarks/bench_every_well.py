"""The AOT models against the coupled dynamics on the wide and hold-out families (issue 20).

Run:  NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 PYTHONPATH=src .venv/bin/python \\
          benchmarks/bench_every_well.py [--limit N] [--family wide|holdout|both]
          [--no-case-study] [--cache FILE] [--table-only]

For every well of ``tests/well_family_wide.py`` (:func:`wide_family`, then
:func:`holdout_family`, then the bundled case study): ``analysis.validation.compare_depth``
(the coupled axial dynamics, mean-field fixed point with at most 3 extra runs: the
reference) with the case's model set to the default (``harmonic``, its own defaults), and
``model.run`` of the paper's ``averaged`` model on the same case. Per well and model: the
hookload gain error against the coupled dynamics (% of the dynamic gain), the wall times
(model: the best of compare_depth's three runs for the default, one warm run for
``averaged``; dynamics: all its coupled runs) and their ratio, and whether the model's
result carries ``aot_model_limit`` or ``not_converged`` (and the dynamics' own
convergence). Rows are cached per well in ``--cache`` (JSON, default
``benchmarks/.cache/every-well.json``; keyed by the case text and written atomically after
each well), so an interrupted run resumes where it stopped; ``--limit N`` stops after N
new wells. With ``--models`` the extra models are timed after one untimed
time-domain run (the compiled kernels loaded). The tables per category (a well counts in every category it carries) are
printed at the end. One process, nothing in parallel.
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
from well_family_wide import (
    holdout_family,
    multitool_family,
    multitool_holdout,
    nearbit_family,
    nearbit_holdout,
    wide_family,
)

#: the families by name (``--family``); ``both`` = wide + holdout (the first round),
#: ``new`` = the second round's (multi-tool and near-bit 3D, drawn by friction budget)
FAMILIES = {"wide": wide_family, "holdout": holdout_family, "multitool": multitool_family,
            "multitool-holdout": multitool_holdout, "nearbit": nearbit_family,
            "nearbit-holdout": nearbit_holdout}
GROUPS = {"both": ("wide", "holdout"),
          "new": ("multitool", "nearbit", "multitool-holdout", "nearbit-holdout"),
          "all": tuple(FAMILIES)}

CASE = Path(aotdrag.__file__).parent / "examples" / "case-study.yaml"
DEFAULT_CACHE = ROOT / "benchmarks" / ".cache" / "every-well.json"
FLAGS = ("aot_model_limit", "not_converged", "aot_model_fallback")


def _codes(result) -> list[str]:
    return sorted({w.code for w in result.warnings if w.code in FLAGS})


def measure(case) -> dict:
    """One well: the coupled dynamics with the default model (compare_depth), then the
    averaged model; gains N, times s, warnings."""
    c = dataclasses.replace(case, aot_model="harmonic", aot_options={})
    cmp = compare_depth(c, coupled_iterations=3)
    r = cmp.row
    h = cmp.averaged                      # compare_depth's "averaged" is the case's model
    row = {"hookload_static_N": r["hookload_static_N"],
           "gain_dynamic_N": r["gain_dynamic_coupled_N"],
           "time_dynamic_s": r["time_dynamic_coupled_s"],
           "dynamic_converged": bool(r["converged"]),
           "coupled_iterations": int(r["coupled_iterations"]),
           "L_dynamic_m": r["L_dynamic_m"], "u_max_dynamic_m": r["u_max_dynamic_m"],
           "gain_harmonic_N": h.with_aot.hookload - h.base.hookload,
           "time_harmonic_s": r["time_averaged_s"], "warnings_harmonic": _codes(h),
           "u_max_harmonic_m": h.aot[0].u_max_m if h.aot else math.nan}
    a_case = dataclasses.replace(case, aot_model="averaged", aot_options={})
    model.run(a_case)
    t = time.perf_counter()
    a = model.run(a_case)
    row.update({"gain_averaged_N": a.with_aot.hookload - a.base.hookload,
                "time_averaged_s": time.perf_counter() - t, "warnings_averaged": _codes(a),
                "u_max_averaged_m": a.aot[0].u_max_m if a.aot else math.nan})
    return row


#: extra models measured per well (``--models``): name -> (aot_model, aot_options)
EXTRA_MODELS = {"hybrid": ("hybrid", {})}


def measure_model(case, kind, options) -> dict:
    """One more model on ``case`` (one ``model.run``): gain N, wall time s, warnings,
    whether it solved in time, and its first zone."""
    c = dataclasses.replace(case, aot_model=kind, aot_options=options)
    t = time.perf_counter()
    res = model.run(c)
    dt = time.perf_counter() - t
    z = res.aot[0] if res.aot else None
    return {"gain_N": res.with_aot.hookload - res.base.hookload, "time_s": dt,
            "warnings": _codes(res),
            # the hybrid's warm start holds a time-domain state where it solved in time
            "time_domain": getattr(res.warm_start, "u", None) is not None,
            "u_max_m": z.u_max_m if z else math.nan,
            "L_m": z.length_m if z else math.nan}


def wells(which: str, case_study: bool):
    out = []
    for fam in GROUPS.get(which, (which,)):
        out += [(n, t, {**g, "family": fam}) for n, t, g in FAMILIES[fam]()]
    if case_study:
        text = CASE.read_text()
        out.append(("case study", text, {"family": "wide", "shape": "case study",
                                         "hole": "6.75in", "n_tools": 1,
                                         "static_peak": False, "mu_s_minus_mu_d": 0.0,
                                         "mode": "slide", "at_rest": False,
                                         "near_bit": False, "far_tool": False,
                                         "lowest_tool_m": 630.3}))
    return out


def friction_budget(case) -> float:
    """The gain (N) if the tools removed all axial friction (the T&D with mu_axial = 0): a
    gain near it is saturated, where every model that moves the whole string agrees."""
    res = model.run(dataclasses.replace(case, aot_model="averaged", aot_options={}))
    free = model.static_tnd(case, res.mesh, case.operation,
                            mu_axial=np.zeros_like(res.base.mu_axial))
    return free.hookload - res.base.hookload


def _save(cache, cache_path):
    cache_path.parent.mkdir(parents=True, exist_ok=True)
    tmp = cache_path.with_suffix(".tmp")
    tmp.write_text(json.dumps(cache, indent=1, default=float))
    tmp.replace(cache_path)


def _models(cache, cache_path, name, text, models):
    """The extra ``models`` of a cached row that lacks them (saved after each)."""
    r = cache[name]
    for m in models:
        if "error" not in r and f"gain_{m}_N" not in r:
            kind, opts = EXTRA_MODELS[m]
            try:
                out = measure_model(aotdrag.load_case(text, base_dir=CASE.parent), kind,
                                    opts)
            except Exception as exc:  # noqa: BLE001 -- a failure is a result: record it
                out = {"gain_N": math.nan, "time_s": math.nan,
                       "warnings": [f"error: {type(exc).__name__}: {exc}"]}
            r.update({f"{m}_{k}": v for k, v in out.items()})
            r[f"gain_{m}_N"] = out["gain_N"]
            _save(cache, cache_path)
            print(f"{name}: {m} {out['time_s']:.1f} s", flush=True)


def _warm_up(cache, items, models):
    """One untimed time-domain run of each extra model on the cached well with the
    cheapest dynamics, so that no well's time holds the compiled kernels' loading."""
    done = [(cache[n]["time_dynamic_s"], t) for n, t, _ in items
            if "time_dynamic_s" in cache.get(n, {})]
    if not done or not models:
        return
    case = aotdrag.load_case(min(done)[1], base_dir=CASE.parent)
    for m in models:
        kind, opts = EXTRA_MODELS[m]
        measure_model(case, kind, {**opts, "time_domain": "always"})


def run(items, cache_path: Path, limit=None, skip=(), enrich_only=False,
        models=()) -> dict:
    """Measure what the cache lacks (``skip``: name prefixes left out; ``enrich_only``:
    no new dynamics, only the cheaper columns of cached rows: the friction budget and the
    ``models`` of :data:`EXTRA_MODELS`)."""
    cache = json.loads(cache_path.read_text()) if cache_path.exists() else {}
    _warm_up(cache, items, models)
    new = 0
    for name, text, tags in items:
        if any(name.startswith(p) for p in skip):
            continue
        key = hashlib.sha1(text.encode()).hexdigest()[:12]
        if cache.get(name, {}).get("text_key") == key:
            r = cache[name]
            if "error" not in r and "gain_frictionless_N" not in r:   # cheap: static T&D
                r["gain_frictionless_N"] = friction_budget(
                    aotdrag.load_case(text, base_dir=CASE.parent))
                _save(cache, cache_path)
            _models(cache, cache_path, name, text, models)
            continue
        if enrich_only or (limit is not None and new >= limit):
            continue
        t0 = time.perf_counter()
        case = aotdrag.load_case(text, base_dir=CASE.parent)
        try:
            row = measure(case)
            row["gain_frictionless_N"] = friction_budget(case)
        except Exception as exc:  # noqa: BLE001 -- a failure is a result: record it
            row = {"error": f"{type(exc).__name__}: {exc}"}
        cache[name] = {**row, "tags": tags, "text_key": key}
        _save(cache, cache_path)
        _models(cache, cache_path, name, text, models)
        new += 1
        print(f"{name}: {time.perf_counter() - t0:.1f} s  load {os.getloadavg()[0]:.1f}",
              flush=True)
    return {n: cache[n] for n, _, _ in items if n in cache}


def _err(r, m):
    g = r["gain_dynamic_N"]
    return 100.0 * (r[f"gain_{m}_N"] - g) / g if g else math.nan


#: a dynamic gain within this fraction of the friction budget is "saturated"
SATURATED = 0.95
#: below this dynamic gain (N) a % error says little ("small gain", rotating wells)
SMALL_GAIN = 2e3


def categories(tags, r=None) -> list[str]:
    c = ["all", f"family: {tags['family']}", f"shape: {tags['shape']}", f"hole: {tags['hole']}",
         f"tools: {tags['n_tools']}", f"mode: {tags['mode']}"]
    c.append("static peak (mu_s > mu_d)" if tags["static_peak"] else "Coulomb (mu_s = mu_d)")
    if tags["at_rest"]:
        c.append("at rest (ROP 0, no trip)" if not tags["mode"].startswith("trip")
                 and tags["mode"] != "ream" else "ROP 0 (trip/ream)")
    if tags["near_bit"]:
        c.append("near-bit (< 100 m)")
    if tags["far_tool"]:
        c.append("far (>= 900 m)")
    if tags["mode"] in ("drill_rotating", "ream"):
        c.append("rotating")
    if r is not None:
        g, budget = r["gain_dynamic_N"], r.get("gain_frictionless_N", math.nan)
        if abs(g) < SMALL_GAIN:
            c.append("small gain (< 2 kN)")
        elif budget and g / budget >= SATURATED:    # same sign, |gain| near the budget
            c.append("saturated (gain >= 95 % of friction budget)")
        else:
            c.append("discriminating (gain < 95 % of budget, >= 2 kN)")
    return c


def _time(r, m):
    return r["time_harmonic_s"] if m == "harmonic" else r.get(f"time_{m}_s") \
        if m == "averaged" else r.get(f"{m}_time_s", math.nan)


def _warns(r, m):
    return r.get(f"warnings_{m}") if m in ("harmonic", "averaged") else r.get(f"{m}_warnings")


def tables(rows):
    """Per-well and per-category markdown tables of every model in the rows."""
    extra = [m for m in EXTRA_MODELS if any(f"gain_{m}_N" in r for r in rows.values())]
    models = ["harmonic", "averaged", *extra]
    print("| well | no-AOT hookload [kN] | friction budget [kN] | dynamic gain [kN] | "
          "gain / budget | " + " | ".join(f"{m} [%]" for m in models) + " | t_dyn [s] | "
          + " | ".join(f"t_dyn/t_{m}" for m in ("harmonic", *extra)) + " | harmonic warns | "
          + "".join(f"{m} warns | {m} time domain | " for m in extra) + "dyn conv |")
    print("|---|---:|---:|---:|---:|" + "---:|" * len(models) + "---:|" + "---:|" * (1 + len(extra))
          + "---|" + "---|---|" * len(extra) + "---|")
    for name, r in rows.items():
        if "error" in r:
            print(f"| {name} | error: {r['error'][:80]} |")
            continue
        errs = " | ".join(f"{_err(r, m):+.1f}" if f"gain_{m}_N" in r else "-" for m in models)
        ratios = " | ".join(f"{r['time_dynamic_s'] / _time(r, m):.0f}"
                            if f"gain_{m}_N" in r else "-" for m in ("harmonic", *extra))
        ex = "".join(f"{','.join(_warns(r, m) or []) or '-'} | "
                     f"{'yes' if r.get(f'{m}_time_domain') else 'no'} | " for m in extra)
        print(f"| {name} | {r['hookload_static_N'] / 1e3:.1f} | "
              f"{r.get('gain_frictionless_N', math.nan) / 1e3:.1f} | "
              f"{r['gain_dynamic_N'] / 1e3:.2f} | "
              f"{r['gain_dynamic_N'] / r.get('gain_frictionless_N', math.nan):.2f} | {errs} | "
              f"{r['time_dynamic_s']:.1f} | "
              f"{ratios} | {','.join(r['warnings_harmonic']) or '-'} | {ex}"
              f"{'yes' if r['dynamic_converged'] else 'NO'} |")
    print()
    cats: dict[str, list] = {}
    for name, r in rows.items():
        if "error" not in r:
            for c in categories(r["tags"], r):
                cats.setdefault(c, []).append(r)
    print("| category | wells | " + " | ".join(
        f"{m} within 5 % | {m} max abs [%] | {m} outside 5 % unwarned" for m in models)
        + " | " + " | ".join(f"median t_dyn/t_{m}" for m in models) + " |")
    print("|---|---:|" + "---:|---:|---:|" * len(models) + "---:|" * len(models))
    for c in sorted(cats):
        rs = cats[c]
        cells = []
        for m in models:
            have = [r for r in rs if f"gain_{m}_N" in r]
            e = np.array([_err(r, m) for r in have])
            silent = sum(1 for r, x in zip(have, e) if not abs(x) <= 5 and not _warns(r, m))
            cells.append(f"{int(np.sum(np.abs(e) <= 5))}/{len(have)} | "
                         f"{np.nanmax(np.abs(e)) if e.size else math.nan:.1f} | {silent}")
        times = [np.nanmedian([r["time_dynamic_s"] / _time(r, m) for r in rs
                               if f"gain_{m}_N" in r] or [math.nan]) for m in models]
        print(f"| {c} | {len(rs)} | " + " | ".join(cells) + " | "
              + " | ".join(f"{t:.0f}" for t in times) + " |")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--limit", type=int, default=None, help="stop after N new wells")
    ap.add_argument("--family", choices=(*FAMILIES, *GROUPS), default="both")
    ap.add_argument("--no-case-study", action="store_true")
    ap.add_argument("--cache", default=str(DEFAULT_CACHE))
    ap.add_argument("--table-only", action="store_true",
                    help="no new dynamics: the cached rows (and their cheap columns)")
    ap.add_argument("--skip", nargs="*", default=(), help="name prefixes to leave out")
    ap.add_argument("--models", nargs="*", default=(), choices=tuple(EXTRA_MODELS),
                    help="extra models on the cached rows (after their dynamics)")
    args = ap.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f}", flush=True)
    items = wells(args.family, not args.no_case_study)
    cache = Path(args.cache)
    rows = run(items, cache, args.limit, args.skip, args.table_only, args.models)
    tables(rows)


if __name__ == "__main__":
    main()
