"""The AOT models' measured accuracy as data (aotdrag.aot.models.accuracy): the summary per
model and category against a hand count on a tiny synthetic table, the exact round trip of
the file with its provenance header, the categories of a case read from the case itself
(two tools pick "2 tools"), the shipped measurement consistent with its own gains, and a
table without a column named in the error. No model is run."""

import math

import numpy as np
import pandas as pd
import pytest

import aotdrag
from aotdrag.aot.models import accuracy
from aotdrag.errors import InputError
from aotdrag.report import accuracy as report_accuracy

_WELL = """name: two tools
trajectory:
  generator: {{kind: build_lateral, kop: 300 m, build_rate: 3 deg/30m,
              lateral_inclination: 90 deg, total_md: 1500 m, step: 30 m}}
wellbore:
  - {{kind: cased, bottom: 500 m, inner_diameter: 8.835 in, friction: 0.20}}
  - {{kind: open, bottom: 1600 m, diameter: 8.5 in, friction: {open}}}
fluid: {{density: 1.2 sg}}
string:
  - {{name: bit, length: 0.3 m, od: 8.5 in, id: 0 in, linear_mass: 100 kg/m}}
  - {{name: BHA, length: 30 m, od: 6.5 in, id: 2.8125 in, linear_mass: 137 kg/m}}
  - {{name: AOT 1, length: 3 m, od: 6.75 in, id: 2.5 in, linear_mass: 160 kg/m,
     aot: {{force: 20 klbf, frequency: 15 Hz}}}}
  - {{name: DP 1, length: 400 m, od: 5 in, id: 4.276 in, linear_mass: 35 kg/m}}
  - {{name: AOT 2, length: 3 m, od: 6.75 in, id: 2.5 in, linear_mass: 160 kg/m,
     aot: {{force: 20 klbf, frequency: 18 Hz, active: {second}}}}}
  - {{name: DP, length: to surface, od: 5 in, id: 4.276 in, linear_mass: 35 kg/m}}
operation: {op}
"""


def _case(open="0.25", second="true", op="{mode: slide, bit_depth: 1495 m, rop: 20 ft/h}"):
    return aotdrag.load_case(_WELL.format(open=open, second=second, op=op))


def _frame(rows):
    """A synthetic accuracy table: rows ``(well, tools, peak, at_rest, near, mode, model,
    error %)`` on a dynamic gain of 100 kN."""
    out = []
    for well, tools, peak, rest, near, mode, m, e in rows:
        g = 100e3
        out.append({"well": well, "family": "synthetic", "holdout": False, "tools": tools,
                    "static_peak": peak, "at_rest": rest, "near_bit": near,
                    "lowest_tool_m": 50.0 if near else 500.0, "mode": mode, "hole": "8.5in",
                    "hookload_static_N": 300e3, "gain_frictionless_N": 200e3,
                    "gain_dynamic_N": g, "dynamic_converged": True, "time_dynamic_s": 10.0,
                    "model": m, "gain_model_N": g * (1 + e / 100), "error_pct": e,
                    "warnings": "aot_model_limit" if abs(e) > 5 else "",
                    "time_model_s": 0.1})
    return pd.DataFrame(out, columns=list(accuracy.COLUMNS))


ROWS = [("w1", 1, False, False, False, "slide", "harmonic", 1.0),
        ("w1", 1, False, False, False, "slide", "hybrid", -0.5),
        ("w2", 2, True, False, False, "slide", "harmonic", -8.0),
        ("w2", 2, True, False, False, "slide", "hybrid", 2.0),
        ("w3", 2, False, True, True, "slide", "harmonic", 20.0),
        ("w3", 2, False, True, True, "slide", "hybrid", -5.0),
        ("w4", 3, True, False, False, "trip_out", "harmonic", 4.0),
        ("w4", 3, True, False, False, "trip_out", "hybrid", math.nan)]


def _row(summary, model, category):
    r = summary[(summary["model"] == model) & (summary["category"] == category)]
    assert len(r) == 1, (model, category)
    return r.iloc[0]


def test_summary_agrees_with_a_hand_count():
    s = accuracy.summary(_frame(ROWS))
    # harmonic over all: |e| = 1, 8, 20, 4 -> 2 within 5 %, median 6, max 20
    r = _row(s, "harmonic", "all")
    assert (r.wells, r.within, r.median_abs_error_pct, r.max_abs_error_pct, r.warned) == \
        (4, 2, 6.0, 20.0, 2)
    # the hybrid's failed w4 (NaN) is no well: 0.5, 2, 5 -> 3 within (5 counts), max 5
    r = _row(s, "hybrid", "all")
    assert (r.wells, r.within, r.median_abs_error_pct, r.max_abs_error_pct) == (3, 3, 2.0, 5.0)
    r = _row(s, "harmonic", "2 tools")        # w2, w3
    assert (r.wells, r.within, r.median_abs_error_pct, r.max_abs_error_pct) == (2, 0, 14.0, 20.0)
    r = _row(s, "harmonic", "static peak (mu_s > mu_d)")    # w2, w4
    assert (r.wells, r.within, r.max_abs_error_pct) == (2, 1, 8.0)
    r = _row(s, "hybrid", "static peak (mu_s > mu_d)")      # w2 only (w4 failed)
    assert (r.wells, r.within) == (1, 1)
    r = _row(s, "harmonic", "at rest (no axial motion, no rotation)")
    assert (r.wells, r.within, r.max_abs_error_pct) == (1, 0, 20.0)
    r = _row(s, "harmonic", "mode: trip_out")
    assert (r.wells, r.within) == (1, 1)
    # every row counts once per column: the categories of one column add up to "all"
    for col in accuracy.CATEGORY_COLUMNS:
        cats = {accuracy.label(col, v) for v in _frame(ROWS)[col]}
        n = s[(s["model"] == "harmonic") & s["category"].isin(cats)]["wells"].sum()
        assert n == 4, col


def test_summary_only_keeps_the_given_categories_in_order():
    s = accuracy.summary(_frame(ROWS), only=["all", "3 tools", "4 tools"])
    assert list(dict.fromkeys(s["category"])) == ["all", "3 tools", "4 tools"]
    r = _row(s, "harmonic", "4 tools")      # no measured well: said, not dropped
    assert r.wells == 0 and math.isnan(r.max_abs_error_pct)


def test_file_round_trip_with_provenance():
    f = _frame(ROWS)
    prov = {"commit": "abc123", "date": "2026-12-20T05:00Z", "command": "bench --csv x",
            "families": "synthetic"}
    back = accuracy.read(accuracy.to_text(f, prov))
    assert back.attrs["provenance"] == prov
    pd.testing.assert_frame_equal(back, f, check_dtype=False)


def test_missing_column_is_named():
    text = accuracy.to_text(_frame(ROWS), {}).replace("error_pct", "err")
    with pytest.raises(InputError, match="error_pct"):
        accuracy.read(text)


def test_categories_come_from_the_case():
    two = accuracy.case_categories(_case())
    assert two["tools"] == 2 and not two["static_peak"] and not two["at_rest"]
    assert two["near_bit"] and two["lowest_tool_m"] == pytest.approx(0.3 + 30 + 1.5)
    assert two["mode"] == "slide" and two["hole"] == "8.5in"
    assert "2 tools" in accuracy.labels(two) and "1 tool" not in accuracy.labels(two)
    one = accuracy.case_categories(_case(second="false"))    # a tool switched off
    assert one["tools"] == 1 and "1 tool" in accuracy.labels(one)
    peak = accuracy.case_categories(_case(open="{static: 0.3, dynamic: 0.25, v0: 0.01 m/s}"))
    assert peak["static_peak"]
    rest = accuracy.case_categories(_case(op="{mode: slide, bit_depth: 1495 m, rop: 0 ft/h}"))
    assert rest["at_rest"]
    ream = accuracy.case_categories(_case(
        op="{mode: trip_out, bit_depth: 1400 m, rpm: 60, pumps: on}"))
    assert ream["mode"] == "ream" and not ream["at_rest"]
    off = accuracy.case_categories(_case(op="{mode: trip_out, bit_depth: 1400 m}"))
    assert off["tools"] == 0        # a trip's pumps are off: no tool runs


def test_a_two_tool_case_is_summarised_in_its_categories():
    f = _frame(ROWS)
    cats, s = report_accuracy.case_summary(_case(), f)
    assert list(dict.fromkeys(s["category"]))[:2] == ["all", "2 tools"]
    assert "1 tool" not in set(s["category"])
    r = _row(s, "harmonic", "2 tools")
    assert r.wells == int(((f["model"] == "harmonic") & (f["tools"] == 2)).sum())
    like = accuracy.like(f, cats)           # w3: 2 tools, Coulomb, near-bit, but at rest
    assert not like.any()
    table = report_accuracy.summary_table(s, own="hybrid")
    assert table.loc[1, "category"] == "2 tools"
    assert table.loc[1, "hybrid (this case): within 5 %"] == "2/2"


def test_shipped_measurement_is_consistent():
    f = accuracy.load()
    prov = f.attrs["provenance"]
    assert {"commit", "date", "command", "families", "left out"} <= set(prov)
    assert {"harmonic", "averaged", "hybrid"} <= set(f["model"])
    g, gm = f["gain_dynamic_N"].to_numpy(), f["gain_model_N"].to_numpy()
    assert np.allclose(f["error_pct"], 100 * (gm - g) / g, rtol=1e-4, atol=1e-3,
                       equal_nan=True)
    # one reference per well: every model of a well has the same dynamic gain
    assert (f.groupby("well")["gain_dynamic_N"].nunique() == 1).all()
    assert not f.duplicated(["well", "model"]).any()
