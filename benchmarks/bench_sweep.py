"""The AOT model across the engineer's sweep (issue 24): a broomstick with the agitator
(the reduced sweep, the default, and every point solved) against the same broomstick
without it, ``run`` with the default model against the paper's,
``limits`` with the default model, and ``aotdrag batch`` on 1 and 2 Dask workers.

The broomstick is that of the issue: a 6.5 km lateral in 8 1/2 in hole with an agitator
300 m above the bit (``tests/test_limits_wells.py::lateral_text``, the default AOT model),
bit depths every 30 m from the BHA to TD, friction factors 0.8 / 1 / 1.2, four modes (trip
in, trip out, rotate off bottom, slide). ``--depths N`` takes N of them (evenly spaced) for
a quicker run. The script runs with whichever aotdrag its interpreter imports, so the same
file times today's ``main`` (``/work/main/.venv/bin/python benchmarks/bench_sweep.py``)
and this branch side by side; ``--json`` prints the numbers for a table.

    .venv/bin/python benchmarks/bench_sweep.py broomstick [--depths N] [--workers N]
    .venv/bin/python benchmarks/bench_sweep.py run          # family wells, default vs averaged
    .venv/bin/python benchmarks/bench_sweep.py limits [--cases N]
    .venv/bin/python benchmarks/bench_sweep.py batch        # 1 vs 2 LocalCluster workers
    .venv/bin/python benchmarks/bench_sweep.py settle       # coupling settles on family sweeps
"""

from __future__ import annotations

import argparse
import inspect
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import aotdrag
from aotdrag.analysis.broomstick import WITH_SLIDE, broomstick

#: The AOT model of the benchmarks' cases (``--model``; the package default since
#: 2026-12-20 is ``hybrid``, which is the harmonic model on these one-tool Coulomb wells).
MODEL = "hybrid"


def lateral_case(active=True, **kw):
    from test_limits_wells import lateral_text
    return aotdrag.load_case(lateral_text(aot_model=MODEL, aot_active=active, **kw))


def _kw(**kw):
    """Only the keyword arguments the installed broomstick takes (today's main has no
    ``workers``)."""
    params = inspect.signature(broomstick).parameters
    return {k: v for k, v in kw.items() if k in params}


def bench_broomstick(n_depths=None, workers=None, factors=(0.8, 1.0, 1.2), exact=True):
    """The issue's broomstick without the agitator, with it by the reduced sweep (the
    default) and, with ``exact``, with every AOT point solved; side by side in one run.
    The reduced sweep's error against the exact one at every AOT point, absolute and in
    units of its tolerance (``aotdrag.sweep_reduced.REDUCTION``)."""
    depths = np.arange(332.0, 6500.0 + 1e-9, 30.0)   # the CLI's: BHA + one step to TD
    if n_depths:
        depths = depths[np.linspace(0, len(depths) - 1, n_depths).round().astype(int)]
    out = {"depths": len(depths), "factors": len(factors), "modes": len(WITH_SLIDE)}
    runs = [("without", False, "reduced"), ("with", True, "reduced")]
    if exact:
        runs.append(("with_exact", True, "exact"))
    frames = {}
    for label, active, how in runs:
        c = lateral_case(active=active)
        broomstick(c, depths[-2:], WITH_SLIDE, friction_factors=factors[:1], aot=True,
                   **_kw(workers=1, aot_sweep="exact"))          # compile the kernels first
        t = time.perf_counter()
        f = broomstick(c, depths, WITH_SLIDE, friction_factors=factors, aot=True,
                       **_kw(workers=workers, aot_sweep=how))
        out[f"{label}_s"] = time.perf_counter() - t
        frames[label] = f
        if active:
            a = f[f["aot"]]
            out[f"{label}_aot_points"] = len(a)
            out[f"{label}_lockup_points"] = int(a["lockup"].sum())
            if "not_converged" in a.columns:
                out[f"{label}_not_converged_points"] = int(a["not_converged"].sum())
            if "aot_solve" in a.columns:
                out[f"{label}_solved_points"] = int((a["aot_solve"] == "solved").sum())
    out["ratio"] = out["with_s"] / out["without_s"]
    if exact:
        out["ratio_exact"] = out["with_exact_s"] / out["without_s"]
        out.update(_reduced_error(frames["with"], frames["with_exact"]))
    return out


def _reduced_error(reduced, exact):
    """Largest differences of the reduced broomstick's AOT rows from the exact one's
    (hookload, WOB in N; torque in N m; each also over its tolerance) and how many rows'
    flags and codes differ."""
    from aotdrag.sweep_reduced import REDUCTION as R
    key = ["bit_depth_m", "mode", "friction_factor"]
    a = reduced[reduced["aot"]].set_index(key).sort_index()
    b = exact[exact["aot"]].set_index(key).sort_index()
    base = exact[~exact["aot"]].set_index(key).sort_index().reindex(b.index)
    gain_f = (b["hookload_N"] - base["hookload_N"]).to_numpy(float)
    gain_t = (b["surface_torque_N_m"] - base["surface_torque_N_m"]).to_numpy(float)
    tol_f = np.array([R.force(g) for g in gain_f])
    tol_t = np.array([R.torque(g) for g in gain_t])
    out = {}
    for col, tol in (("hookload_N", tol_f), ("wob_N", tol_f), ("surface_torque_N_m", tol_t)):
        err = np.abs(a[col].to_numpy(float) - b[col].to_numpy(float))
        err = np.where(np.isnan(err), 0.0, err)
        out[f"max_error_{col}"] = float(err.max())
        out[f"max_error_over_tol_{col}"] = float(np.max(err / tol))
    out["flag_rows_differing"] = int(((a["lockup"] != b["lockup"])
                                      | (a["not_converged"] != b["not_converged"])).sum())
    out["code_rows_differing"] = int((a["warnings"] != b["warnings"]).sum())
    return out


def bench_run(n=6, repeats=5):
    from well_family import family

    from aotdrag import model
    rows = []
    for name, text in family(n):
        c = aotdrag.load_case(text)
        times = {}
        for kind in (MODEL, "averaged"):
            ck = c.replace(aot_model=kind)
            model.run(ck)
            ts = []
            for _ in range(repeats):
                t = time.perf_counter()
                model.run(ck)
                ts.append(time.perf_counter() - t)
            times[kind] = min(ts)
        rows.append({"well": name, "default_ms": 1e3 * times[MODEL],
                     "averaged_ms": 1e3 * times["averaged"],
                     "ratio": times[MODEL] / times["averaged"]})
    return rows


def bench_limits(n_cases=2):
    from test_limits_wells import family as lfamily
    from test_limits_wells import lateral

    from aotdrag.analysis import limits as L
    rows = []
    for kw in lfamily(n_cases):
        c = lateral(**{**kw, "aot_model": MODEL})
        t = time.perf_counter()
        res = L.limits(c)
        rows.append({"case": c.name, "time_s": time.perf_counter() - t,
                     "max_wob_N": res.with_aot.wob_N})
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("what", choices=["broomstick", "run", "limits", "batch", "settle"])
    ap.add_argument("--depths", type=int, default=None)
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--cases", type=int, default=2)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--passes", type=int, default=None)
    ap.add_argument("--lateral", action="store_true")
    ap.add_argument("--no-exact", action="store_true",
                    help="broomstick: skip the exact (every point solved) sweep")
    ap.add_argument("--model", default=MODEL, help="the cases' AOT model (default hybrid)")
    a = ap.parse_args()
    globals()["MODEL"] = a.model
    if a.what == "broomstick":
        res = bench_broomstick(a.depths, a.workers, exact=not a.no_exact)
    elif a.what == "run":
        res = bench_run(a.cases)
    elif a.what == "limits":
        res = bench_limits(a.cases)
    elif a.what == "batch":
        res = bench_batch()
    else:
        res = bench_settle(a.depths or 12, a.passes, a.lateral)
    print(json.dumps(res, indent=None if a.json else 1, default=float))


def bench_batch(n_cases=4):
    """``analysis.batch`` of ``n_cases`` family wells on a LocalCluster of 1 and 2 workers
    (one thread each)."""
    import tempfile

    from dask.distributed import Client, LocalCluster
    from well_family import family

    from aotdrag.analysis.batch import run_batch
    texts = [t for _, t in family(n_cases)]
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        paths = []
        for k, t in enumerate(texts):
            p = Path(tmp) / f"case{k}.yaml"
            p.write_text(t)
            paths.append(p)
        for n in (1, 2):
            with LocalCluster(n_workers=n, threads_per_worker=1, processes=True) as cl, \
                    Client(cl) as client:
                t = time.perf_counter()
                run_batch(paths, Path(tmp) / f"out{n}", scheduler=client, depth_step=300.0)
                out[f"workers_{n}_s"] = time.perf_counter() - t
    out["speed_up"] = out["workers_1_s"] / out["workers_2_s"]
    return out


def bench_settle(n_depths=12, passes=None, lateral=False):
    """How many points of the family's sweeps (slide, rotate off bottom, trips with the
    pumps on) settle: the coupling's ``not_converged`` counted per mode. ``lateral``: the
    issue's 6.5 km lateral instead, every 30 m over the last ``n_depths`` depths."""
    from well_family import family

    from aotdrag import model
    counts = {}
    texts = [t for _, t in family(6)]
    if lateral:
        from test_limits_wells import lateral_text
        texts = [lateral_text(aot_model=MODEL)]
    for text in texts:
        c = aotdrag.load_case(text)
        if hasattr(c.operation, "pumps"):       # today's main runs every mode "pumps on"
            c = c.replace(operation={"pumps": True})
        if passes:
            c = c.replace(aot_options={**(c.aot_options or {}), "coupled_iterations": passes})
        td = c.operation.bit_depth
        for mode in ("slide", "rotate_off_bottom", "trip_in", "trip_out"):
            grid = np.arange(332.0, td + 1e-9, 30.0)[-n_depths:] if lateral else \
                np.linspace(0.5 * td, td, n_depths)
            for d in grid:
                op = c.operation.__class__(**{**c.operation.__dict__, "mode": mode,
                                              "bit_depth": float(d),
                                              "wob": c.operation.wob if mode == "slide"
                                              else 0.0, "rop": c.operation.rop
                                              if mode == "slide" else 0.0,
                                              "rpm": 60.0 if mode == "rotate_off_bottom"
                                              else 0.0})
                r = model.run(c, operation=op)
                k = counts.setdefault(mode, {"points": 0, "not_converged": 0})
                k["points"] += 1
                k["not_converged"] += any(w.code == "not_converged" for w in r.warnings)
    return counts


if __name__ == "__main__":
    main()
