"""``aotdrag batch`` (issue 24): one table of run + broomstick + limits per case file, equal
to the commands run one by one; resumable (a part is reused when the file's hash matches,
redone when the file changes); interrupted, the table is left as it was; on a Dask
LocalCluster the same table."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner
from well_family import family

import aotdrag
from aotdrag.analysis import batch as B
from aotdrag.analysis.broomstick import WITH_SLIDE, broomstick

STEP = 400.0


@pytest.fixture(scope="module")
def cases(tmp_path_factory):
    """Two cheap family wells with the paper's model (no iteration: cheap and exact)."""
    d = tmp_path_factory.mktemp("cases")
    paths = []
    for k, (_, text) in enumerate(family(2)):
        p = d / f"well{k}.yaml"
        p.write_text(text.replace("operation:", "aot_model: averaged\noperation:", 1))
        paths.append(p)
    return paths


def test_batch_table_is_the_commands_one_by_one(cases, tmp_path):
    table = B.run_batch(cases, tmp_path / "out", workers=1, depth_step=STEP)
    assert list(table.columns) == B.COLUMNS
    back = pd.read_parquet(tmp_path / "out" / "batch.parquet")
    pd.testing.assert_frame_equal(back, table, check_dtype=False)
    csv = pd.read_csv(tmp_path / "out" / "batch.csv")
    assert len(csv) == len(table)
    for p in cases:
        c = aotdrag.load_case(p)
        mine = table[table["case_file"] == str(p)]
        run = mine[mine["kind"] == "run"].iloc[0]
        r = aotdrag.run(c)
        assert run["hookload_N"] == pytest.approx(r.hookload, rel=1e-12)
        assert run["hookload_without_aot_N"] == pytest.approx(r.base.hookload, rel=1e-12)
        assert run["pumps"] == "on" and bool(run["aot"])
        b = mine[mine["kind"] == "broomstick"]
        bha = sum(x.length or 0.0 for x in c.string.components)
        depths = np.arange(bha + STEP, c.operation.bit_depth + 1e-9, STEP)
        ref = broomstick(c, depths, WITH_SLIDE, aot=True, workers=1)
        assert len(b) == len(ref)
        np.testing.assert_allclose(np.sort(b["hookload_N"].to_numpy(float)),
                                   np.sort(ref["hookload_N"].to_numpy(float)), rtol=1e-12)
        # each AOT row says how its AOT answer was had, as the broomstick's own CSV does
        assert run["aot_solve"] == "solved"
        key = ["bit_depth_m", "mode", "friction_factor", "aot"]
        both = b.merge(ref, on=key, suffixes=("", "_ref"))
        assert len(both) == len(ref)
        assert (both["aot_solve"].fillna("") == both["aot_solve_ref"].fillna("")).all()
        assert set(both.loc[both["aot"].astype(bool), "aot_solve"]) <= {"solved",
                                                                        "interpolated"}
        assert (both.loc[~both["aot"].astype(bool), "aot_solve"].fillna("") == "").all()
        lim = mine[mine["kind"] == "limits"].iloc[0]
        assert lim["max_wob_N"] > lim["max_wob_without_aot_N"] > 0


def test_batch_resumes_and_redoes_an_edited_case(cases, tmp_path, monkeypatch):
    out = tmp_path / "out"
    first = B.run_batch(cases, out, workers=1, depth_step=STEP)
    parts = sorted((out / B.PARTS).glob("*.parquet"))
    assert len(parts) == 2

    def boom(*a, **k):
        raise AssertionError("a case with its part present was run again")
    monkeypatch.setattr(B, "case_rows", boom)
    again = B.run_batch(cases, out, workers=1, depth_step=STEP)
    pd.testing.assert_frame_equal(first, again)
    monkeypatch.undo()
    # an edited case (another friction) has another hash: it runs again, the other not
    edited = tmp_path / "edited.yaml"
    edited.write_text(cases[0].read_text().replace("friction: 0.", "friction: 0.0", 1))
    ran = []
    real = B.case_rows

    def counting(path, *a, **k):
        ran.append(Path(path).name)
        return real(path, *a, **k)
    monkeypatch.setattr(B, "case_rows", counting)
    B.run_batch([edited, cases[1]], out, workers=1, depth_step=STEP)
    assert ran == ["edited.yaml"]


def test_interrupted_batch_leaves_the_table_and_keeps_finished_parts(cases, tmp_path):
    out = tmp_path / "out"
    B.run_batch(cases[:1], out, workers=1, depth_step=STEP)
    before = (out / "batch.parquet").read_bytes()
    calls = []

    def interrupt(done, total):
        calls.append(done)
        if done >= 2:          # the second case finished: Ctrl-C
            raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        B.run_batch(cases, out, workers=1, depth_step=STEP, progress=interrupt)
    assert (out / "batch.parquet").read_bytes() == before        # the table as it was
    assert not list(out.glob(".tmp-*")) and not list((out / B.PARTS).glob(".tmp-*"))
    assert len(list((out / B.PARTS).glob("*.parquet"))) == 2     # both parts kept


def test_batch_on_a_dask_local_cluster_is_the_same_table(cases, tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    local = B.run_batch(cases, tmp_path / "local", workers=1, depth_step=STEP)
    # in-process workers: the dask path (scatter, submit, as_completed) without paying
    # for two interpreters (benchmarks/bench_sweep.py batch times real processes)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        remote = B.run_batch(cases, tmp_path / "dask", scheduler=client, depth_step=STEP)
    pd.testing.assert_frame_equal(local, remote)


def test_cli_batch_reports_a_bad_case_and_exits_2(cases, tmp_path):
    from aotdrag.cli import app
    bad = tmp_path / "bad.yaml"
    bad.write_text(cases[0].read_text().replace("mode: slide", "mode: flying"))
    res = CliRunner().invoke(app, ["batch", str(cases[0]), str(bad), "--out",
                                   str(tmp_path / "o"), "--step", "400 m", "--workers", "1"])
    assert res.exit_code == 2, res.output
    assert "bad.yaml" in res.output and "mode" in res.output
    t = pd.read_parquet(tmp_path / "o" / "batch.parquet")
    assert set(t["kind"]) == {"run", "broomstick", "limits", "error"}


def test_batch_takes_bundled_examples_by_name_like_every_command(tmp_path):
    """`aotdrag batch j-well` resolves the name as `run j-well` does; an unknown name is a
    clean exit 2 naming CASE, and no output folder is left behind."""
    from importlib.resources import files

    from typer.testing import CliRunner

    from aotdrag.cli import app
    from aotdrag.cli._common import case_file
    assert case_file("j-well").resolve() == \
        Path(str(files("aotdrag") / "examples" / "j-well.yaml")).resolve()
    bad = CliRunner().invoke(app, ["batch", "no-such-example", "--out", str(tmp_path / "b")])
    assert bad.exit_code == 2 and "CASE" in bad.output
    assert "Traceback" not in bad.output
    assert not (tmp_path / "b").exists()
