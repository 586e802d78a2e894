"""The report's AOT-model table against the coupled dynamics (issue 11): one row per model
(the paper's averaged model, the frequency-domain model with 1 and 3 harmonics, the
case's own), named by model with the case's own marked, each row's numbers those of
model.run for that model (recomputed here), the difference column that of the dynamics'
row, and the same numbers in the report's HTML, CSV and JSON (and PDF when WeasyPrint
works)."""

import functools
import json
import math

import pandas as pd
import pytest
from well_family import CHEAP, family

import aotdrag
from aotdrag import model, report
from aotdrag.analysis import plan as plan_mod
from aotdrag.analysis import validation


def _plan(case):
    return plan_mod.build(case, include_dynamic=True, broomstick=False, limits=False,
                          case_study=False)


@functools.cache
def _well(k):
    case = aotdrag.load_case(family()[k][1])
    return case, _plan(case)


@pytest.fixture(params=CHEAP)
def well(request):
    return _well(request.param)


def _independent(case, kind, harmonics, bit_depth):
    opts = {k: v for k, v in case.aot_options.items() if k != "harmonics"}
    if kind == "harmonic":
        opts["harmonics"] = harmonics
    return model.run(case.replace(aot_model=kind, aot_options=opts), bit_depth=bit_depth)


def test_rows_are_model_run_of_each_model_and_differ_from_the_dynamics_row(well):
    case, plan = well
    rows = plan.aot_models
    names = [r["model"] for r in rows]
    # the three compared models, the case's own (the default, hybrid) and the dynamics
    assert names == ["averaged", "harmonic (H = 1)", "harmonic (H = 3)", "hybrid",
                     "coupled axial dynamics"]
    dyn = rows[-1]
    cmp_row = plan.dynamic.row
    assert cmp_row["coupled_iterations"] > 0
    assert dyn["gain_N"] == cmp_row["gain_dynamic_coupled_N"]
    assert dyn["hookload_N"] == pytest.approx(cmp_row["hookload_dynamic_coupled_N"],
                                              rel=1e-12)
    assert dyn["length_m"] == cmp_row["L_dynamic_m"]
    assert dyn["u_max_m"] == cmp_row["u_max_dynamic_m"]
    for r, h in zip(rows[:-1], (None, 1, 3, None)):
        res = _independent(case, r["kind"], h, plan.dynamic.bit_depth)
        gain = res.with_aot.hookload - res.base.hookload
        tool = next(a for a in res.aot if a.active)
        assert r["gain_N"] == pytest.approx(gain, rel=1e-9, abs=1e-6)
        assert r["hookload_N"] == pytest.approx(res.with_aot.hookload, rel=1e-9)
        assert r["u_max_m"] == pytest.approx(tool.u_max_m, rel=1e-9)
        assert (math.isinf(r["length_m"]) and math.isinf(tool.length_m)) or \
            r["length_m"] == pytest.approx(tool.length_m, rel=1e-9)
        assert r["time_s"] > 0
        # the difference column is the gain minus the dynamics row's gain
        assert r["diff_N"] == pytest.approx(r["gain_N"] - dyn["gain_N"], abs=1e-6)
        assert r["diff_pct"] == pytest.approx(100 * r["diff_N"] / dyn["gain_N"], rel=1e-9)
    # physics: the frequency-domain zone is the dynamics' zone (a finite zone where the
    # dynamics find one) and its gain within 5 % of the coupled dynamics (issue 11)
    for r in rows[1:4]:
        assert abs(r["diff_pct"]) < 5.0, r
        assert r["length_m"] == pytest.approx(dyn["length_m"], rel=0.05)
    # the case's own model (whichever the default is) is the comparison's own run, and the
    # only one marked
    own = plan_mod.model_label(case.aot_model, case.aot_options, case.operation)
    assert [r["model"] for r in rows if r["case_model"]] == [own]
    mine = next(r for r in rows if r["case_model"])
    assert mine["gain_N"] == pytest.approx(cmp_row["gain_averaged_N"], rel=1e-12)


@pytest.mark.parametrize(("kind", "harmonics", "label"),
                         [("averaged", None, "averaged"),
                          ("harmonic", 3, "harmonic (H = 3)")])
def test_case_model_is_marked_not_assumed(kind, harmonics, label):
    """Whichever model the case selects is the marked row and holds the comparison's own
    run; the comparison's "averaged" columns are labelled by the case's model."""
    base = aotdrag.load_case(family()[CHEAP[0]][1])
    opts = {k: v for k, v in base.aot_options.items() if k != "harmonics"}
    if harmonics:
        opts["harmonics"] = harmonics
    case = base.replace(aot_model=kind, aot_options=opts)
    cmp = validation.compare_depth(case)
    rows = plan_mod.compare_models(case, cmp)
    assert [r["model"] for r in rows if r["case_model"]] == [label]
    own = next(r for r in rows if r["case_model"])
    assert own["gain_N"] == pytest.approx(cmp.row["gain_averaged_N"], rel=1e-12)
    frame = report.tables._dynamic_rows(cmp.row, label)
    assert f"hookload gain, {label} model (the case's)" in set(frame["quantity"])
    others = {"averaged", "harmonic (H = 3)"} - {label}
    assert not any(o in q for q in frame["quantity"] for o in others)
    # every other model is still compared, with its own numbers
    for r in rows:
        if r["case_model"] or r["kind"] == "dynamic":
            continue
        h = int(r["model"].split("= ")[1].rstrip(")")) if r["kind"] == "harmonic" else None
        res = _independent(base, r["kind"], h, cmp.bit_depth)
        assert r["gain_N"] == pytest.approx(res.with_aot.hookload - res.base.hookload,
                                            rel=1e-9)


def test_report_outputs_carry_the_table(tmp_path):
    case, plan = _well(CHEAP[0])
    rep = report.write_report(plan, tmp_path, pdf=True)
    html = rep.html.read_text(encoding="utf-8")
    assert "AOT models against the coupled dynamics" in html
    table = html[html.index("AOT models against the coupled dynamics (SI units)"):]
    table = table[:table.index("</table>")]
    for r in plan.aot_models:
        assert r["model"] in table
        assert f"{r['gain_N'] / 1e3:,.2f}" in table
        if r["kind"] != "dynamic":
            assert f"{r['diff_N'] / 1e3:,.2f}" in table and f"{r['diff_pct']:,.1f}" in table
    csv = pd.read_csv(tmp_path / "aot_models.csv")
    assert list(csv["model"]) == [r["model"] for r in plan.aot_models]
    assert csv["gain_N"].tolist() == pytest.approx([r["gain_N"] for r in plan.aot_models])
    js = json.loads((tmp_path / "dynamic_compare.json").read_text())
    assert js["aot_model"] == plan_mod.model_label(case.aot_model, case.aot_options,
                                                   case.operation)
    assert [m["diff_N"] for m in js["models"]] == pytest.approx(
        [r["diff_N"] for r in plan.aot_models])
    assert js["row"]["gain_dynamic_coupled_N"] == pytest.approx(
        plan.dynamic.row["gain_dynamic_coupled_N"])
    if rep.pdf is not None:
        pypdf = pytest.importorskip("pypdf")
        text = " ".join(" ".join(pg.extract_text().split())
                        for pg in pypdf.PdfReader(str(rep.pdf)).pages)
        assert "harmonic (H = 3)" in text and "coupled axial dynamics (reference)" in text
        assert f"{plan.aot_models[1]['gain_N'] / 1e3:,.2f}" in text
