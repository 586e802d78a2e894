"""The app's bit depth on the sweep path: a case changed only in its bit depth is run
warm-started from the nearest depth visited, each depth's result kept; the metrics are
those of ``aotdrag.run`` at that depth within the solver's tolerance."""

from __future__ import annotations

import pytest

pytest.importorskip("streamlit")

from streamlit.testing.v1 import AppTest
from test_limits_wells import lateral_text

from aotdrag import load_case, model
from aotdrag.app import TOKEN_ENV, depths, tables

TIMEOUT = 120


@pytest.fixture(autouse=True)
def _workdir(tmp_path, monkeypatch):
    monkeypatch.setenv("AOTDRAG_APP_DIR", str(tmp_path))
    monkeypatch.delenv(TOKEN_ENV, raising=False)


TEXT = lateral_text(total_md=3000.0, kop=600.0, hole="6.125", aot_from_bit=300.0,
                    element=5.0, aot_model="harmonic")


def test_depth_sweep_warm_starts_keeps_and_agrees_with_single_runs():
    case = load_case(TEXT)
    sweep = depths.DepthSweep(case)
    seen = []
    for d in (2800.0, 2900.0, 2800.0):
        c = case.replace(operation={"bit_depth": d})
        r = sweep.result(c)
        seen.append(r)
        ref = model.run(c)
        assert r.case.operation.bit_depth == d and r.mesh.bit_depth == d
        # the coupling's tolerance: 1e-3 of the gain
        assert r.hookload == pytest.approx(ref.hookload, abs=2e-3 * abs(
            ref.hookload - ref.base.hookload) + 1.0)
    assert seen[2] is seen[0]             # kept per depth, not run again
    assert sweep.cont.runs == 2 and sweep.cont.warm
    # the key: the same for two bit depths, another for another case
    doc = tables.parse(TEXT)
    other = dict(doc, operation=dict(doc["operation"], bit_depth="2500 m"))
    assert depths.depth_free_key(doc) == depths.depth_free_key(other)
    assert depths.depth_free_key(doc) != depths.depth_free_key(dict(doc, name="x"))


def test_results_page_slider_moves_the_bit_depth_through_the_sweep():
    def script():
        from aotdrag.app import page_results, ui
        ui.init_state()
        page_results.results()
    at = AppTest.from_function(script, default_timeout=TIMEOUT)
    at.session_state["doc_text"], at.session_state["files"] = TEXT, {}
    at.run()
    assert not at.exception
    slider = at.slider[0]
    assert slider.label == "Bit at MD [m]" and slider.value == pytest.approx(3000.0)
    slider.set_value(2700.0).run()
    assert not at.exception
    assert at.slider[0].value == pytest.approx(2700.0)
    ref = model.run(load_case(TEXT).replace(operation={"bit_depth": 2700.0}))
    shown = {m.label: float(m.value.split()[0].replace(",", "")) for m in at.metric
             if m.value.split()[0].replace(",", "").replace(".", "").isdigit()}
    assert shown["Hookload"] == pytest.approx(ref.hookload / 1e3, abs=0.01 + 2e-6 * abs(
        ref.hookload - ref.base.hookload))
