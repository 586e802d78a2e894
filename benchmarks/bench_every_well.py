"""The AOT models against the coupled dynamics on every generated family (issue 20).

Run:  NUMBA_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 PYTHONPATH=src .venv/bin/python \\
          benchmarks/bench_every_well.py [--family NAME|both|new|slide|all] [--limit N]
          [--no-case-study] [--cache FILE] [--table-only] [--skip PREFIX ...]
          [--models hybrid] [--refresh-models MODEL ...] [--csv FILE]

The wells: the first round's slide family of ``tests/well_family.py`` (``slide``: the 22
seeded wells, ``family-NN``; ``slide-holdout``: its hold-out ``seed 12, n 10``, renamed
``slide-holdout-NN``), every family of ``tests/well_family_wide.py`` (``wide``,
``holdout``, ``multitool``, ``multitool-holdout``, ``nearbit``, ``nearbit-holdout``) and the
bundled case study. Per well, the reference: ``analysis.validation.compare_depth`` (the
coupled axial dynamics, mean-field fixed point with at most 3 extra runs) with the case's
model set to ``harmonic``, and the friction budget (the gain of the T&D with mu_axial = 0).
Per well and model: the hookload gain, its error against the coupled dynamics (% of the
dynamic gain), the wall time (``harmonic``: the model run inside compare_depth; ``averaged``:
one warm ``model.run``; the extra models of ``--models``, e.g. ``hybrid``: one
``model.run`` after one untimed time-domain run on the cheapest well, so the compiled
kernels are loaded), the warning codes ``aot_model_limit``, ``not_converged``,
``aot_model_fallback``, and the dynamics' own convergence.

The cache (``--cache``, JSON, default ``benchmarks/.cache/every-well.json``, written
atomically after each well and model) keeps per well the reference apart from the model
rows (``{"text_key", "tags", "reference", "models": {name: row}}``; keyed by the case
text), so an interrupted run resumes where it stopped and ``--refresh-models M ...``
measures the models M again without re-running the dynamics. ``--limit N`` stops after N
new wells; ``--table-only`` runs no new dynamics. ``--csv FILE`` writes one row per well
and model (:data:`aotdrag.aot.models.accuracy.COLUMNS`, with a provenance header: commit,
date, command, families, models, what was left out): the file shipped as
``src/aotdrag/data/aot_model_accuracy.csv``. The tables per well and per category (a
well counts in every category it carries) are printed at the end. One process, nothing in
parallel.
"""

from __future__ import annotations

import argparse
import dataclasses
import datetime
import hashlib
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np
import pandas as pd

import aotdrag
from aotdrag import model
from aotdrag.analysis.validation import compare_depth
from aotdrag.aot.models import accuracy

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from well_family import family as _slide_wells
from well_family_wide import (
    holdout_family,
    multitool_family,
    multitool_holdout,
    nearbit_family,
    nearbit_holdout,
    wide_family,
)


def _slide(n, seed, prefix=None):
    """The first round's slide wells ``[(name, text, tags)]`` (one tool, Coulomb, slide
    drilling; tags as :mod:`well_family_wide`'s, the tool's height from the case)."""
    out = []
    for name, text in _slide_wells(n, seed):
        c = accuracy.case_categories(aotdrag.load_case(text))
        out.append((name.replace("family-", f"{prefix}-", 1) if prefix else name, text,
                    {"shape": name.split()[-1], "hole": name.split()[1],
                     "n_tools": c["tools"], "static_peak": c["static_peak"],
                     "mu_s_minus_mu_d": 0.0, "mode": "slide", "at_rest": c["at_rest"],
                     "near_bit": c["near_bit"], "far_tool": c["lowest_tool_m"] >= 900.0,
                     "lowest_tool_m": round(c["lowest_tool_m"], 1)}))
    return out


def slide_family():
    """The 22 wells of ``tests/well_family.py`` (seed 11): docs/aot-models.md's first table."""
    return _slide(22, 11)


def slide_holdout():
    """Its hold-out (``--seed 12 --n 10`` of ``bench_harmonic.py``), ``slide-holdout-NN``."""
    return _slide(10, 12, "slide-holdout")


#: the families by name (``--family``); ``both`` = wide + holdout (the wide round), ``new``
#: = the second round's (multi-tool and near-bit 3D, drawn by friction budget), ``slide`` =
#: the first round's slide family and its hold-out, ``all`` = every one
FAMILIES = {"wide": wide_family, "holdout": holdout_family, "multitool": multitool_family,
            "multitool-holdout": multitool_holdout, "nearbit": nearbit_family,
            "nearbit-holdout": nearbit_holdout, "slide": slide_family,
            "slide-holdout": slide_holdout}
GROUPS = {"both": ("wide", "holdout"),
          "new": ("multitool", "nearbit", "multitool-holdout", "nearbit-holdout"),
          "slide": ("slide", "slide-holdout"),
          "all": tuple(FAMILIES)}

CASE = Path(aotdrag.__file__).parent / "examples" / "case-study.yaml"
DEFAULT_CACHE = ROOT / "benchmarks" / ".cache" / "every-well.json"
FLAGS = ("aot_model_limit", "not_converged", "aot_model_fallback")
#: why a well is usually left out (``--skip``), said in the CSV's provenance
SKIP_REASONS = {"holdout-11": "three tools with a static peak; its coupled dynamics ran "
                              "> 12 min on the loaded machine and was stopped"}

#: extra models measured per well (``--models``): name -> (aot_model, aot_options)
EXTRA_MODELS = {"hybrid": ("hybrid", {})}
#: every model a row can hold: the two always measured, then the extras
MODELS = {"harmonic": ("harmonic", {}), "averaged": ("averaged", {}), **EXTRA_MODELS}


def _codes(result) -> list[str]:
    return sorted({w.code for w in result.warnings if w.code in FLAGS})


def _now() -> str:
    return datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%dT%H:%MZ")


def measure(case) -> tuple[dict, dict]:
    """One well's reference: the coupled dynamics (compare_depth with the ``harmonic``
    model), gains N, times s; and the ``harmonic`` model's row from the same call."""
    c = dataclasses.replace(case, aot_model="harmonic", aot_options={})
    cmp = compare_depth(c, coupled_iterations=3)
    r = cmp.row
    h = cmp.averaged                      # compare_depth's "averaged" is the case's model
    ref = {"hookload_static_N": r["hookload_static_N"],
           "gain_dynamic_N": r["gain_dynamic_coupled_N"],
           "time_dynamic_s": r["time_dynamic_coupled_s"],
           "dynamic_converged": bool(r["converged"]),
           "coupled_iterations": int(r["coupled_iterations"]),
           "L_dynamic_m": r["L_dynamic_m"], "u_max_dynamic_m": r["u_max_dynamic_m"],
           "measured": _now()}
    harm = {"gain_N": h.with_aot.hookload - h.base.hookload, "time_s": r["time_averaged_s"],
            "warnings": _codes(h), "u_max_m": h.aot[0].u_max_m if h.aot else math.nan,
            "measured": _now()}
    return ref, harm


def measure_model(case, kind, options, warm=False) -> dict:
    """One model on ``case`` (one timed ``model.run``; ``warm``: after an untimed one): gain
    N, wall time s, warnings, whether it solved in time, and its first zone."""
    c = dataclasses.replace(case, aot_model=kind, aot_options=options)
    if warm:
        model.run(c)
    t = time.perf_counter()
    res = model.run(c)
    dt = time.perf_counter() - t
    z = res.aot[0] if res.aot else None
    return {"gain_N": res.with_aot.hookload - res.base.hookload, "time_s": dt,
            "warnings": _codes(res),
            # the hybrid's warm start holds a time-domain state where it solved in time
            "time_domain": getattr(res.warm_start, "u", None) is not None,
            "u_max_m": z.u_max_m if z else math.nan,
            "L_m": z.length_m if z else math.nan, "measured": _now()}


def wells(which: str, case_study: bool):
    out = []
    for fam in GROUPS.get(which, (which,)):
        out += [(n, t, {**g, "family": fam}) for n, t, g in FAMILIES[fam]()]
    if case_study:
        text = CASE.read_text()
        out.append(("case study", text, {"family": "case study", "shape": "case study",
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


#: keys of a first-format (flat) row that belong to the reference
_REF_KEYS = ("hookload_static_N", "gain_dynamic_N", "time_dynamic_s", "dynamic_converged",
             "coupled_iterations", "L_dynamic_m", "u_max_dynamic_m", "gain_frictionless_N",
             "error")


def _migrated(r: dict) -> dict:
    """A cached row of the first format (one flat dict per well) as reference + models."""
    if "reference" in r:
        return r
    ref = {k: r[k] for k in _REF_KEYS if k in r}
    models = {}
    for m in ("harmonic", "averaged"):
        if f"gain_{m}_N" in r:
            models[m] = {"gain_N": r[f"gain_{m}_N"], "time_s": r[f"time_{m}_s"],
                         "warnings": r[f"warnings_{m}"], "u_max_m": r.get(f"u_max_{m}_m")}
    for m in EXTRA_MODELS:
        if f"gain_{m}_N" in r:
            models[m] = {k[len(m) + 1:]: v for k, v in r.items() if k.startswith(f"{m}_")}
    return {"text_key": r.get("text_key"), "tags": r.get("tags", {}), "reference": ref,
            "models": models}


def _load(cache_path: Path) -> dict:
    if not cache_path.exists():
        return {}
    return {n: _migrated(r) for n, r in json.loads(cache_path.read_text()).items()}


def _save(cache, cache_path):
    cache_path.parent.mkdir(parents=True, exist_ok=True)
    tmp = cache_path.with_suffix(".tmp")
    tmp.write_text(json.dumps(cache, indent=1, default=float))
    tmp.replace(cache_path)


def flat(e: dict) -> dict:
    """A cached well (reference + models) as one flat row, the keys :func:`tables` reads:
    the reference's, ``gain_{m}_N`` per model, ``time_{m}_s`` / ``warnings_{m}`` of the
    two base models, ``{m}_{key}`` of the extra ones."""
    r = {**e["reference"], "tags": e["tags"], "text_key": e.get("text_key")}
    if "error" in r:
        return r
    for m, row in e["models"].items():
        r[f"gain_{m}_N"] = row["gain_N"]
        if m in ("harmonic", "averaged"):
            r[f"time_{m}_s"], r[f"warnings_{m}"] = row["time_s"], row["warnings"]
            r[f"u_max_{m}_m"] = row.get("u_max_m", math.nan)
        else:
            r.update({f"{m}_{k}": v for k, v in row.items()})
    return r


def _models(cache, cache_path, name, text, models, refresh=()):
    """The ``models`` a cached well lacks, and those of ``refresh`` again (saved after
    each); the dynamics are not re-run."""
    e = cache[name]
    if "error" in e["reference"]:
        return
    for m in models:
        if m in e["models"] and m not in refresh:
            continue
        kind, opts = MODELS[m]
        try:
            out = measure_model(aotdrag.load_case(text, base_dir=CASE.parent), kind, opts,
                                warm=m not in EXTRA_MODELS)
        except Exception as exc:  # noqa: BLE001 -- a failure is a result: record it
            out = {"gain_N": math.nan, "time_s": math.nan,
                   "warnings": [f"error: {type(exc).__name__}: {exc}"], "measured": _now()}
        e["models"][m] = out
        _save(cache, cache_path)
        print(f"{name}: {m} {out['time_s']:.1f} s", flush=True)


def _warm_up(cache, items, models):
    """One untimed time-domain run of each extra model on the cached well with the
    cheapest dynamics, so that no well's time holds the compiled kernels' loading."""
    done = [(cache[n]["reference"]["time_dynamic_s"], t) for n, t, _ in items
            if "time_dynamic_s" in cache.get(n, {}).get("reference", {})]
    extra = [m for m in models if m in EXTRA_MODELS]
    if not done or not extra:
        return
    case = aotdrag.load_case(min(done)[1], base_dir=CASE.parent)
    for m in extra:
        kind, opts = EXTRA_MODELS[m]
        measure_model(case, kind, {**opts, "time_domain": "always"})


def run(items, cache_path: Path, limit=None, skip=(), enrich_only=False,
        models=(), refresh=()) -> dict:
    """Measure what the cache lacks (``skip``: name prefixes left out; ``enrich_only``:
    no new dynamics, only the cheaper columns of cached wells: the friction budget and the
    models; ``models``: the extra models of :data:`EXTRA_MODELS`; ``refresh``: models
    measured again on every cached well). Returns the flat rows (:func:`flat`)."""
    cache = _load(cache_path)
    todo = ["harmonic", "averaged", *(m for m in models if m not in ("harmonic", "averaged"))]
    todo += [m for m in refresh if m not in todo]
    _warm_up(cache, items, [*todo])
    refreshed = set()
    new = 0
    for name, text, tags in items:
        if any(name.startswith(p) for p in skip):
            continue
        key = hashlib.sha1(text.encode()).hexdigest()[:12]
        if cache.get(name, {}).get("text_key") == key:
            e = cache[name]
            e["tags"] = tags
            ref = e["reference"]
            if "error" not in ref and "gain_frictionless_N" not in ref:   # cheap: static T&D
                ref["gain_frictionless_N"] = friction_budget(
                    aotdrag.load_case(text, base_dir=CASE.parent))
                _save(cache, cache_path)
            _models(cache, cache_path, name, text, todo,
                    [m for m in refresh if (name, m) not in refreshed])
            refreshed |= {(name, m) for m in refresh}
            continue
        if enrich_only or (limit is not None and new >= limit):
            continue
        t0 = time.perf_counter()
        case = aotdrag.load_case(text, base_dir=CASE.parent)
        models_row = {}
        try:
            ref, models_row["harmonic"] = measure(case)
            ref["gain_frictionless_N"] = friction_budget(case)
        except Exception as exc:  # noqa: BLE001 -- a failure is a result: record it
            ref, models_row = {"error": f"{type(exc).__name__}: {exc}"}, {}
        cache[name] = {"text_key": key, "tags": tags, "reference": ref,
                       "models": models_row}
        _save(cache, cache_path)
        _models(cache, cache_path, name, text, todo)
        new += 1
        print(f"{name}: {time.perf_counter() - t0:.1f} s  load {os.getloadavg()[0]:.1f}",
              flush=True)
    return {n: flat(cache[n]) for n, _, _ in items if n in cache}


def _commit() -> str:
    """The checkout's commit, ``+dirty`` when ``src/`` has uncommitted changes (the
    accuracy file itself left aside: it is what is being written)."""
    def git(*a):
        return subprocess.run(["git", *a], cwd=ROOT, capture_output=True, text=True,
                              check=False).stdout.strip()
    sha = git("rev-parse", "--short=12", "HEAD") or "unknown"
    return sha + ("+dirty" if git("status", "--porcelain", "--", "src",
                                    ":!src/aotdrag/data/" + accuracy.DATA_FILE) else "")


def accuracy_frame(rows: dict, items) -> pd.DataFrame:
    """One row per well and model (:data:`aotdrag.aot.models.accuracy.COLUMNS`): the
    categories from the case itself (:func:`~aotdrag.aot.models.accuracy.case_categories`),
    the family from the tags."""
    texts = {n: t for n, t, _ in items}
    out = []
    for name, r in rows.items():
        if "error" in r:
            continue
        cats = accuracy.case_categories(aotdrag.load_case(texts[name], base_dir=CASE.parent))
        fam = r["tags"]["family"]
        g = r["gain_dynamic_N"]
        for m in MODELS:
            if f"gain_{m}_N" not in r:
                continue
            gm = r[f"gain_{m}_N"]
            warns = r.get(f"warnings_{m}") if m in ("harmonic", "averaged") \
                else r.get(f"{m}_warnings")
            out.append({"well": name, "family": fam, "holdout": "holdout" in fam, **cats,
                        "hookload_static_N": r["hookload_static_N"],
                        "gain_frictionless_N": r.get("gain_frictionless_N", math.nan),
                        "gain_dynamic_N": g, "dynamic_converged": r["dynamic_converged"],
                        "time_dynamic_s": r["time_dynamic_s"], "model": m,
                        "gain_model_N": gm,
                        "error_pct": 100.0 * (gm - g) / g if g else math.nan,
                        "warnings": ";".join(warns or []),
                        "time_model_s": _time(r, m)})
    return pd.DataFrame(out, columns=list(accuracy.COLUMNS))


def write_csv(path, rows, items, args, left_out):
    """The accuracy table of ``rows`` with its provenance header, written atomically."""
    from aotdrag.io import write_text
    frame = accuracy_frame(rows, items)
    stamps = sorted(v for n in rows for v in (rows[n].get("measured"),) if v)
    prov = {"what": "AOT models against the coupled axial dynamics (compare_depth, "
                    "coupled_iterations=3), one row per well and model",
            "commit": _commit(), "date": _now(),
            "command": "benchmarks/bench_every_well.py " + " ".join(sys.argv[1:]),
            "families": ", ".join(GROUPS.get(args.family, (args.family,)))
                        + ("" if args.no_case_study else ", case study"),
            "models": ", ".join(dict.fromkeys(frame["model"])),
            "references measured": f"{stamps[0]} to {stamps[-1]}" if stamps else "-",
            "left out": "; ".join(left_out) or "-",
            "error_pct": "100 (gain_model_N - gain_dynamic_N) / gain_dynamic_N"}
    write_text(path, accuracy.to_text(frame, prov))
    print(f"{path}: {len(frame)} rows", flush=True)


def summary_markdown(frame: pd.DataFrame) -> str:
    """The accuracy table's summary (:func:`aotdrag.aot.models.accuracy.summary`) per
    category (the report's, then family, hold-out and hole) as a markdown table, and the
    distribution of the error per model (mean, quartiles of |error|, 90th percentile)."""
    cols = (*accuracy.CATEGORY_COLUMNS, "holdout", "family", "hole")
    s = accuracy.summary(frame, columns=cols)
    models = list(dict.fromkeys(s["model"]))
    out = ["| category | wells | " + " | ".join(
        f"{m} within 5 % | {m} median / max abs [%]" for m in models) + " |",
        "|---|---:|" + "---:|---:|" * len(models)]
    for cat, g in s.groupby("category", sort=False):
        cells = []
        for m in models:
            r = g[g["model"] == m].iloc[0]
            cells.append(f"{r.within}/{r.wells} | {r.median_abs_error_pct:.1f} / "
                         f"{r.max_abs_error_pct:.1f}")
        out.append(f"| {cat} | {int(g['wells'].max())} | " + " | ".join(cells) + " |")
    out += ["", ("| model | wells | mean [%] | median [%] | 25-75 % of error [%] | "
                 "median abs [%] | 90th pct abs [%] | max abs [%] | within 5 % | warned |"),
            "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for m in models:
        e = frame.loc[frame["model"] == m, "error_pct"].astype(float).dropna().to_numpy()
        a = np.abs(e)
        warned = int(frame.loc[frame["model"] == m, "warnings"].astype(str).str.len().gt(0)
                     .sum())
        out.append(f"| {m} | {e.size} | {e.mean():+.1f} | {np.median(e):+.1f} | "
                   f"{np.percentile(e, 25):+.1f} to {np.percentile(e, 75):+.1f} | "
                   f"{np.median(a):.1f} | {np.percentile(a, 90):.1f} | {a.max():.1f} | "
                   f"{int(np.sum(a <= 5))}/{e.size} | {warned} |")
    return "\n".join(out)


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
    ap.add_argument("--refresh-models", nargs="*", default=(), choices=tuple(MODELS),
                    help="measure these models again on every cached well (no dynamics)")
    ap.add_argument("--csv", default=None, help="write one row per well and model here")
    args = ap.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f}", flush=True)
    items = wells(args.family, not args.no_case_study)
    cache = Path(args.cache)
    rows = run(items, cache, args.limit, args.skip, args.table_only,
               [*args.models, *args.refresh_models], args.refresh_models)
    tables(rows)
    if args.csv:
        left = [f"{n}: skipped (--skip): "
                + next((w for k, w in SKIP_REASONS.items() if n.startswith(k)), "")
                for n, _, _ in items if any(n.startswith(p) for p in args.skip)]
        left += [f"{n}: {rows[n]['error'][:120]}" for n in rows if "error" in rows[n]]
        left += [f"{n}: not measured yet" for n, _, _ in items
                 if n not in rows and not any(n.startswith(p) for p in args.skip)]
        write_csv(args.csv, rows, items, args, left)
        print(summary_markdown(accuracy.load(args.csv)), flush=True)


if __name__ == "__main__":
    main()
