"""Parametric study: Table 1 grid, resumable store, fit of Eq. 11 constants, constants file."""

from __future__ import annotations

import itertools
import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from aotdrag import aot
from aotdrag.errors import InputError
from aotdrag.study import fit as sfit
from aotdrag.study import grid as sgrid
from aotdrag.study import run as srun
from aotdrag.study import store as sstore

SRC = Path(__file__).resolve().parents[1] / "src"

NUMERICAL = ["L_numerical", "u_max_numerical", "periods", "n_steps", "elements",
             "converged", "envelope_change", "boundary"]


def _cases(rows, name="tiny"):
    """A small grid of straight-string cases (Table 1 section and steel)."""
    base = {"od": 0.12, "id": 0.08, "v0": 0.01}
    return sgrid.from_records([{**base, **r} for r in rows], name)


# --------------------------------------------------------------------------------------
# grid
# --------------------------------------------------------------------------------------

def test_table1_has_the_papers_combinations():
    g = sgrid.table1()
    # 7 configurations x 10 forces x 5 mu_s x 9 inclinations = 3150 combinations; the
    # 90 with mu_s = 0.2 are the same case in "base" and "mud-eq-mus" (mu_d = 0.2 = mu_s).
    assert len(g) == 3060 and g["case_id"].is_unique
    member = g["configs"].str.split(";").explode()
    assert member.value_counts().to_dict() == {k: 450 for k in sgrid.TABLE1_CONFIGS}
    assert sorted(g["force"].unique()) == [1000.0 * k for k in range(1, 11)]
    assert np.allclose(sorted(g["mu_s"].unique()), [0.2, 0.25, 0.3, 0.35, 0.4], atol=1e-12)
    assert sorted(g["inclination"].unique()) == [10.0 * k for k in range(1, 10)]
    assert set(g["od"]) == {0.12} and set(g["id"]) == {0.08}
    assert set(g["hole_diameter"]) == {0.16} and set(g["rop"]) == {0.0}
    assert (g["mu_d"] <= g["mu_s"] + 1e-12).all()
    # each configuration: (length, mu_d, E, omega) as read from Table 1
    expect = {"base": (200, 0.2, 210e9, 100), "omega-x2": (200, 0.2, 210e9, 200),
              "omega-x4": (200, 0.2, 210e9, 400), "E-x2": (200, 0.2, 420e9, 100),
              "E-half": (200, 0.2, 105e9, 100), "length-500": (500, 0.2, 210e9, 100)}
    for key, (length, mu_d, e, omega) in expect.items():
        sub = g[g["configs"].str.contains(key, regex=False)]
        assert set(sub["length"]) == {length} and set(sub["mu_d"]) == {mu_d}
        assert set(sub["youngs_modulus"]) == {e} and set(sub["omega"]) == {omega}
    eq = g[g["configs"].str.contains("mud-eq-mus", regex=False)]
    assert (eq["mu_d"] == eq["mu_s"]).all() and set(eq["omega"]) == {100}


def test_case_id_is_a_stable_hash_of_the_physics():
    g = sgrid.table1()
    first = g.iloc[0]
    assert first["config"] == "base" and first["force"] == 1000 and first["inclination"] == 10
    # pinned: a changed hash would orphan every stored result
    assert first["case_id"] == "53b3383f3fd24e9e"
    same = _cases([{k: first[k] for k in sgrid.PARAMETERS}], name="other")
    assert same["case_id"].iloc[0] == first["case_id"]
    moved = _cases([{**{k: first[k] for k in sgrid.PARAMETERS}, "force": 1000.5}])
    assert moved["case_id"].iloc[0] != first["case_id"]


def test_user_grid_files_and_bad_columns(tmp_path):
    y = tmp_path / "g.yaml"
    y.write_text(textwrap.dedent("""\
        name: mine
        fixed: {length: 200 m, od: 12 cm, id: 8 cm, mu_s: 0.3, mu_d: 0.3, omega: 100}
        vary: {force: [1 kN, 2 kN], inclination: [30, 90 deg]}
        """))
    g = sgrid.from_file(y)
    assert len(g) == 4 and set(g["grid"]) == {"mine"}
    assert set(g["force"]) == {1000.0, 2000.0} and set(g["inclination"]) == {30.0, 90.0}
    assert np.isclose(g["od"].iloc[0], 0.12) and g["youngs_modulus"].iloc[0] == 210e9

    bad = tmp_path / "bad.csv"
    bad.write_text("length,od,id,inclination,mu_s,mu_d,force,omega,colour\n"
                   "200,0.12,0.08,30,0.3,0.3,1000,100,red\n")
    with pytest.raises(InputError, match="colour") as err:
        sgrid.from_file(bad)
    assert err.value.line == 2 and err.value.field == "colour"
    bad.write_text("length,od,id,inclination,mu_s,mu_d,force\n200,0.12,0.08,30,0.3,0.3,1e3\n")
    with pytest.raises(InputError, match="omega"):
        sgrid.from_file(bad)
    bad.write_text("length,od,id,inclination,mu_s,mu_d,force,omega\n"
                   "200,0.12,0.08,30,0.3,0.3,1e3,100\n200,0.12,0.08,30,0.3,0.4,1e3,100\n")
    with pytest.raises(InputError) as err:
        sgrid.from_file(bad)
    assert err.value.field == "mu_d" and err.value.line == 3
    (tmp_path / "g.txt").write_text("length\n200\n")
    with pytest.raises(InputError, match="format"):
        sgrid.from_file(tmp_path / "g.txt")


# --------------------------------------------------------------------------------------
# runs and store
# --------------------------------------------------------------------------------------

def test_study_physics_and_second_run_computes_nothing(tmp_path):
    g = _cases([
        # quasi-static: lambda_F = 6.9 m << lambda = 51.7 m  ->  L ~ lambda_F (Eq. 10)
        {"length": 200, "inclination": 90, "mu_s": 0.3, "mu_d": 0.3, "force": 1000,
         "omega": 100},
        # wave: lambda_F = 51.7 m, lambda = 12.9 m  ->  L ~ 2 sqrt(lF^2 - l^2) = 100 m (Eq. 9)
        {"length": 200, "inclination": 90, "mu_s": 0.4, "mu_d": 0.4, "force": 10000,
         "omega": 400},
        # lambda_F = 595 m > string: the zone reaches the ends -> boundary, discarded
        {"length": 200, "inclination": 10, "mu_s": 0.2, "mu_d": 0.2, "force": 10000,
         "omega": 100},
    ])
    store = tmp_path / "store"
    first = srun.run_study(g, store, scheduler=None, progress=False)
    assert (first.n_computed, first.n_done_before, first.n_remaining) == (3, 0, 0)
    res = srun.load_store(store).set_index("case_id").loc[g["case_id"]]
    q, w, b = (res.iloc[k] for k in range(3))
    assert q["regime"] == "quasi-static" and not q["boundary"]
    assert q["L_numerical"] == pytest.approx(q["force_length"], rel=0.1)
    assert q["L_eq10"] == pytest.approx(q["force_length"])
    assert q["contact_force"] == pytest.approx(7850 * 9.80665 * np.pi / 4 * (0.12**2 - 0.08**2))
    assert w["regime"] == "wave" and not w["boundary"]
    assert w["L_numerical"] == pytest.approx(w["L_eq9"], rel=0.1)
    assert b["boundary"] and b["L_numerical"] == pytest.approx(200, rel=0.01)
    assert (res["error"] == "").all() and (res["run_time"] > 0).all()

    parts = sorted(p.name for p in store.glob("part-*.parquet"))
    again = srun.run_study(g, store, scheduler=None, progress=False)
    assert (again.n_computed, again.n_done_before, again.parts) == (0, 3, 0)
    assert sorted(p.name for p in store.glob("part-*.parquet")) == parts


def _lock_contender(store, ready, hold, log):
    """Child process: once every contender is there (``ready``, a shared barrier: a start
    instant fixed before the forks passed before the last fork on a loaded machine, and
    each process then took the free store in turn) try to take the store; the winner logs
    its holding interval, a loser the holder named in its error."""
    import time as _time

    from aotdrag.study.store import store_lock
    ready.wait(60)
    try:
        with store_lock(store):
            t0 = _time.time()
            _time.sleep(hold)
            t1 = _time.time()
        line = f"held {os.getpid()} {t0!r} {t1!r}"
    except InputError as exc:
        line = f"busy {os.getpid()} {exc}"
    with open(log, "a") as fh:
        fh.write(line + "\n")


def test_store_lock_admits_one_process_at_a_time(tmp_path):
    """Issue 14: the former lock file was created before its pid was written, and a
    process that read it empty deleted it as stale (two holders in 2 of 40 trials).  Here
    6 forked processes race for the store at the same instant, 5 rounds: the holding
    intervals never overlap, each round has a holder, and the losers name a holder."""
    import multiprocessing
    ctx = multiprocessing.get_context("fork")
    store = tmp_path / "store"
    store.mkdir()
    log = tmp_path / "log"
    for _ in range(5):
        ready = ctx.Barrier(6)
        procs = [ctx.Process(target=_lock_contender, args=(store, ready, 0.15, log))
                 for _ in range(6)]
        for p in procs:
            p.start()
        for p in procs:
            p.join(20)
            assert p.exitcode == 0
    lines = log.read_text().splitlines()
    assert len(lines) == 30
    held = sorted((float(t0), float(t1), int(pid)) for kind, pid, t0, t1 in
                  (ln.split()[:4] for ln in lines if ln.startswith("held")))
    assert 5 <= len(held) < 30
    for (_, end, _), (begin, _, _) in itertools.pairwise(held):
        assert begin >= end, "two processes held the store at once"
    holders = {pid for _, _, pid in held}
    for ln in lines:
        if ln.startswith("busy"):   # the holder is named once it has written its pid
            assert "in use by process" in ln or "in use by another process" in ln
            if "in use by process" in ln:
                assert int(ln.split("in use by process ")[1].split()[0]) in holders
    # the lock dies with its holder (kill -9): no stale lock, the next process gets it
    child = ctx.Process(target=_hold_and_die, args=(store,))
    child.start()
    child.join(20)
    assert child.exitcode == -signal.SIGKILL
    with sstore.store_lock(store):
        second = sstore.store_lock(store)                   # and it is exclusive
        pytest.raises(InputError, second.__enter__)


def _hold_and_die(store):
    from aotdrag.study.store import store_lock
    with store_lock(store):
        os.kill(os.getpid(), signal.SIGKILL)


def test_study_command_logs_counts_and_eta_when_piped(tmp_path):
    """Issue 16: ``aotdrag study`` piped printed nothing for minutes.  Off a terminal it
    now prints log lines with counts and an ETA (at the start and at the end here)."""
    from typer.testing import CliRunner

    from aotdrag.cli import app
    rows = [{"length": 50, "od": 0.12, "id": 0.08, "mu_s": 0.3, "mu_d": 0.3, "omega": 100,
             "force": f, "inclination": 90} for f in (500, 1000)]
    grid_file = tmp_path / "g.csv"
    pd.DataFrame(rows).to_csv(grid_file, index=False)
    res = CliRunner().invoke(app, ["study", "--grid", str(grid_file), "--scheduler",
                                   "serial", "--store", str(tmp_path / "s")])
    assert res.exit_code == 0, res.output
    assert f"study {grid_file}: 0/2 cases (0.0 %)" in res.output
    assert f"study {grid_file}: 2/2 cases (100.0 %)" in res.output
    assert res.output.count("ETA") >= 2
    assert "2 cases computed" in res.output


_KILLED_STUDY = """
import sys
from aotdrag.study import grid, run
if __name__ == "__main__":        # spawned workers import this file again
    g = grid.from_records({rows!r}, "kill-test")
    run.run_study(g, sys.argv[1], scheduler="local", workers=1, progress=False,
                  chunk_size=1, settings={settings!r})
"""


def test_store_survives_kill_and_resumes_to_the_uninterrupted_result(tmp_path):
    # six 500 m cases with mu_s != mu_d: the stick/slip chatter keeps them from the
    # tolerance, so each runs exactly max_periods periods (~0.2 s): slow enough to kill
    rows = [{"length": 500, "od": 0.12, "id": 0.08, "v0": 0.01, "mu_s": 0.4, "mu_d": 0.2,
             "omega": 100, "force": f, "inclination": i}
            for f in (4000, 5000, 6000) for i in (70, 90)]
    settings = {"max_periods": 400, "tol": 1e-3}
    g = sgrid.from_records(rows, "kill-test")
    store = tmp_path / "killed"
    script = tmp_path / "study.py"
    script.write_text(_KILLED_STUDY.format(rows=rows, settings=settings))
    env = {**os.environ, "PYTHONPATH": f"{SRC}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    proc = subprocess.Popen([sys.executable, str(script), str(store)], env=env,
                            start_new_session=True, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 120
        while len(srun.store_case_ids(store)) < 2:
            assert proc.poll() is None, proc.stderr.read().decode()
            assert time.monotonic() < deadline, "the study did not start"
            time.sleep(0.01)
        os.kill(proc.pid, signal.SIGKILL)          # kill -9 of the study, mid-run
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.stderr.close()
    done = srun.store_case_ids(store)
    assert 2 <= len(done) < len(g), "the kill must land mid-run"
    before = srun.load_store(store)

    resumed = srun.run_study(g, store, scheduler=None, progress=False, settings=settings)
    assert resumed.n_done_before == len(done)
    assert resumed.n_computed == len(g) - len(done)      # nothing recomputed
    final = srun.load_store(store)
    # finished cases are kept as they were (not recomputed, not lost)
    kept = final.set_index("case_id").loc[before["case_id"]]
    assert (kept["worker"].to_numpy() == before["worker"].to_numpy()).all()

    reference = tmp_path / "reference"
    srun.run_study(g, reference, scheduler=None, progress=False, settings=settings)
    ref = srun.load_store(reference)
    assert list(final["case_id"]) == list(ref["case_id"]) == sorted(g["case_id"])
    for col in NUMERICAL:
        np.testing.assert_allclose(final[col].astype(float), ref[col].astype(float),
                                   rtol=1e-12, atol=0, err_msg=col)
    assert not list(store.glob(".*.tmp"))


# --------------------------------------------------------------------------------------
# fit
# --------------------------------------------------------------------------------------

def _synthetic_store(constants, noise=0.0, seed=0):
    """Table 1 cases with 'numerical' results made from Eq. 11 with known constants."""
    g = sgrid.table1()
    g = g[g["configs"].str.contains("base|omega-x4", regex=True)].copy()
    g = pd.concat([g.reset_index(drop=True),
                   srun.analytic_columns(g.reset_index(drop=True))], axis=1)
    inf = aot.influence(g["force"], g["omega"], g["youngs_modulus"], g["density"],
                        g["area"], g["mu_s"], g["contact_force"], constants)
    rng = np.random.default_rng(seed)
    g["L_numerical"] = np.asarray(inf.length) * np.exp(noise * rng.standard_normal(len(g)))
    g["u_max_numerical"] = np.asarray(inf.u_max) * np.exp(noise * rng.standard_normal(len(g)))
    g["boundary"] = g["L_numerical"] >= g["length"]
    g["error"] = ""
    g["envelope_change"] = 0.0
    g["code_version"] = "synthetic"
    return g


def test_continuity_fit_recovers_beta_and_forces_alpha_one():
    true = aot.continuity_constants(1.8)
    res = sfit.fit_study(_synthetic_store(true), series="all")
    c = res["continuity"].constants
    assert c.alpha == 1.0
    assert c.beta == pytest.approx(1.8, rel=1e-3)
    assert (c.a, c.b) == pytest.approx((true.a, true.b), rel=3e-3)
    assert all(abs(v) < 1e-9 for v in res["continuity"].jumps.values())
    m = res["continuity"].metrics.set_index(["quantity", "regime"])
    assert m.loc[("L", "all"), "r2"] > 0.9999 and m.loc[("u_max", "all"), "p95_rel_error"] < 1e-2
    assert set(m.index.get_level_values("regime")) == {*sfit.REGIMES, "all"}


def test_free_fit_recovers_all_four_constants():
    true = aot.Constants(0.7, 2.0, 1.6, 0.3)          # not continuous
    res = sfit.fit_study(_synthetic_store(true, noise=0.01), series="all")
    c = res["free"].constants
    # alpha, beta are only defined to within the spacing of the data ratios
    assert c.alpha == pytest.approx(0.7, rel=0.03) and c.beta == pytest.approx(2.0, rel=0.03)
    assert c.a == pytest.approx(1.6, rel=0.03) and c.b == pytest.approx(0.3, rel=0.03)
    assert res["free"].loss < res["continuity"].loss


def test_written_constants_load_back(tmp_path):
    true = aot.continuity_constants(1.5)
    store = tmp_path / "store"
    store.mkdir()
    sstore.write_part(store, _synthetic_store(true, noise=0.02))
    res = sfit.write_fit(store, tmp_path / "fit", plots=False, series="all")
    path = tmp_path / "fit" / "constants-continuity.json"
    loaded = aot.load_constants(path)
    c = res["continuity"].constants
    assert (loaded.alpha, loaded.beta, loaded.a, loaded.b) == (c.alpha, c.beta, c.a, c.b)
    data = json.loads(path.read_text())
    shipped = json.loads((SRC / "aotdrag" / "data" / "aot_constants.json").read_text())
    assert set(shipped) <= set(data)                    # same format as the shipped file
    assert data["provenance"]["n_cases"] == len(srun.load_store(store))
    assert data["provenance"]["grid"] == "table1" and data["code_version"] == "synthetic"
    free = aot.load_constants(tmp_path / "fit" / "constants-free.json")
    assert free.beta >= free.alpha
    direct = sfit.write_constants(tmp_path / "c.json", true, {"grid": "x", "n_cases": 1})
    assert aot.load_constants(direct).beta == true.beta
    assert json.loads(direct.read_text())["provenance"] == {"grid": "x", "n_cases": 1}


def test_default_fit_is_the_series_of_the_shipped_constants(tmp_path):
    """Issue 16: ``aotdrag fit`` gave other constants than the shipped ones unless
    ``--series equal-mu`` was passed.  The shipped constants are the continuity fit on the
    mu_s = mu_d runs, and that is now the default.  A store whose mu_s = mu_d runs follow
    beta = 1.8 and whose mu_d < mu_s runs follow beta = 1.3: the default recovers 1.8,
    ``all`` lands in between."""
    import importlib
    import inspect

    cli_study = importlib.import_module("aotdrag.cli.study")   # the module, not the command
    equal, other = aot.continuity_constants(1.8), aot.continuity_constants(1.3)
    a, b = _synthetic_store(equal), _synthetic_store(other)
    mixed = pd.concat([a[a["mu_s"] == a["mu_d"]], b[b["mu_s"] != b["mu_d"]].iloc[::4]],
                      ignore_index=True)
    shipped = json.loads((SRC / "aotdrag" / "data" / "aot_constants.json").read_text())
    assert shipped["provenance"]["series"] == sfit.DEFAULT_SERIES == "equal-mu"

    def beta(**kw):
        _, r, l_n, u_n = sfit.ratios(sfit.select(mixed, **kw))
        return sfit.fit_continuity(r, l_n, u_n)[0].beta

    assert beta() == pytest.approx(1.8, rel=1e-3)
    assert 1.3 * 1.02 < beta(series="all") < 1.8 * 0.98
    store = tmp_path / "store"
    store.mkdir()
    sstore.write_part(store, mixed)
    sfit.write_fit(store, tmp_path / "fit", plots=False)          # the default series
    path = tmp_path / "fit" / "constants-continuity.json"
    assert aot.load_constants(path).beta == pytest.approx(1.8, rel=1e-3)
    assert json.loads(path.read_text())["provenance"]["series"] == "equal-mu"
    # and the command's default is the same (its figures take ~10 s: not run here)
    assert inspect.signature(cli_study.fit).parameters["series"].default == "equal-mu"


def test_harmonic_column_counts_the_harmonics_that_reach_5_and_2_percent(monkeypatch):
    """The bookkeeping of the harmonic column (study/harmonic.py) on a stand-in solver
    whose errors are known: L off by +9 %/H, u_max by -0.9 %/H. Then H = 1 misses 5 %, H = 3
    (3 %) reaches 5 % but not 2 %, H = 5 (1.8 %) reaches 2 %; a case whose solve raises
    gets NaN and its message."""
    from types import SimpleNamespace

    import aotdrag.dynamics as dyn
    from aotdrag.study import harmonic as sharm

    def fake(length, od, id, inclination, mu_s, mu_d, force, omega, harmonics=1, **kw):
        if force < 0:
            raise RuntimeError("no convergence")
        L, u = length / 4, force * 1e-8
        return SimpleNamespace(influence_length=L * (1 + 0.09 / harmonics),
                               u_max=u * (1 - 0.009 / harmonics), converged=True)

    monkeypatch.setattr(dyn, "harmonic_straight", fake)
    g = _cases([{"length": 200, "inclination": 90, "mu_s": 0.3, "mu_d": 0.3,
                 "omega": 100, "force": f} for f in (1000.0, 2000.0)])
    g = g.assign(L_numerical=g["length"] / 4, u_max_numerical=g["force"] * 1e-8,
                 regime="wave")
    comp = sharm.compare_harmonic(g, (5, 1, 3))
    assert comp["err_L_1"].to_numpy() == pytest.approx([0.09, 0.09])
    assert comp["err_u_max_3"].to_numpy() == pytest.approx([-0.003, -0.003])
    assert list(comp["harmonics_5pct"]) == [3, 3] and list(comp["harmonics_2pct"]) == [5, 5]
    summary = sharm.summarize_harmonic(comp).set_index(["regime", "harmonics"])
    assert summary.loc[("all", 1), "within_5pct"] == 0.0
    assert summary.loc[("all", 3), "within_5pct"] == 1.0
    assert summary.loc[("all", 3), "within_2pct"] == 0.0
    assert summary.loc[("wave", 5), "within_2pct"] == 1.0
    bad = sharm.compare_harmonic(g.assign(force=-1.0), (1,))
    assert bad["L_harmonic_1"].isna().all() and bad["harmonics_5pct"].isna().all()
    assert bad["error_harmonic_1"].str.contains("no convergence").all()
