"""The web app's case tables and working folder (plain Python, no server).

The tables must carry the case exactly: a case shown as tables in SI or field units and
written back gives the same T&D answer; an edit in a table gives what the same edit in
the YAML gives; and in a vertical well with zero friction the hookload edited through
the tables is the closed-form buoyed weight.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pandas as pd
import pytest

from aotdrag import load_case, model
from aotdrag.app import tables, workspace
from aotdrag.catalog import lookup
from aotdrag.errors import InputError

G = 9.80665


@pytest.fixture(autouse=True)
def workdir(tmp_path, monkeypatch):
    monkeypatch.setenv("AOTDRAG_APP_DIR", str(tmp_path))
    return tmp_path


def _run(doc, files=None):
    return model.run(workspace.load(tables.dump(doc), files or {}))


def _through_tables(doc, system, files=None):
    """The doc shown as every table in ``system`` and written back from those tables."""
    case = workspace.load(tables.dump(doc), files or {})
    out = tables.set_wellbore(doc, tables.wellbore_table(doc, system), system)
    out = tables.set_string(out, tables.string_table(doc, system), system)
    ov = tables.operation_values(doc, system)
    out = tables.set_operation(out, system, **ov)
    out = tables.set_fluid_density(out, tables.fluid_density(doc, system), system)
    s = case.survey
    out = tables.set_survey(out, tables.survey_table(s.md, s.inc, s.azi, system), system)
    return out


def _family():
    """Bundled examples and generated variants: frictions, mud, bit depths, an AOT added
    to the j-well string, a slide with WOB, a rotating run."""
    jw = tables.parse(workspace.example("j-well")[0])
    cs_text, cs_files = workspace.example("case-study")
    out = [("j-well", jw, {}), ("case-study", tables.parse(cs_text), cs_files)]
    rng = np.random.default_rng(15)
    for k in range(4):
        d = copy.deepcopy(jw)
        d["wellbore"][0]["friction"] = round(float(rng.uniform(0.1, 0.3)), 3)
        d["wellbore"][1]["friction"] = {"static": 0.35, "dynamic": round(
            float(rng.uniform(0.15, 0.3)), 3), "v0": "0.02 m/s"}
        d["fluid"]["density"] = f"{rng.uniform(8.5, 12.5):.2f} ppg"
        d["operation"]["bit_depth"] = f"{rng.uniform(1500, 2900):.1f} m"
        if k % 2:
            d["string"].insert(2, {"name": "agitator", "length": "5 m", "od": "6.75 in",
                                   "id": "2.25 in", "linear_mass": "110 kg/m",
                                   "aot": {"force": f"{rng.uniform(10, 25):.1f} klbf",
                                           "frequency": "16 Hz"}})
            d["operation"] = {"mode": "slide", "bit_depth": "2900 m",
                              "wob": f"{rng.uniform(5, 20):.1f} klbf", "rop": "15 m/h"}
            # the tables' round trip, not the AOT model, is under test: a sliding agitator
            # with Eq. 1's static peak is self-excited (not periodic) in the default
            # hybrid's time domain, whose last-window statistics move with round-off
            d["aot_model"] = "harmonic"
        if k == 2:
            d["operation"] = {"mode": "rotate_off_bottom", "bit_depth": "2500 m", "rpm": 80}
        out.append((f"variant{k}", d, {}))
    return out


@pytest.mark.parametrize("system", ["si", "field"])
def test_tables_carry_the_case_exactly(system):
    for name, doc, files in _family():
        ref = _run(doc, files)
        back = _through_tables(doc, system, files)
        got = _run(back, files)
        for attr in ("hookload", "wob", "surface_torque"):
            a, b = getattr(ref, attr), getattr(got, attr)
            assert b == pytest.approx(a, rel=1e-9, abs=1e-6), (name, system, attr)
        assert (ref.with_aot is None) == (got.with_aot is None), name
        np.testing.assert_allclose(got.tnd.tension, ref.tnd.tension, rtol=1e-9, atol=1e-3)


def test_units_switch_shows_the_same_quantities():
    doc = _family()[3][1]  # j-well with an agitator, sliding
    si = tables.string_table(doc, "si")
    fi = tables.string_table(doc, "field")
    np.testing.assert_allclose(fi["od [in]"] * 25.4, si["od [mm]"], rtol=1e-12)
    np.testing.assert_allclose(fi["length [ft]"].astype(float) * 0.3048,
                               si["length [m]"].astype(float), rtol=1e-12)
    np.testing.assert_allclose(fi["AOT force [klbf]"].astype(float) * 4.4482216152605,
                               si["AOT force [kN]"].astype(float), rtol=1e-12)
    np.testing.assert_allclose(fi["linear mass [lb/ft]"] * 1.48816394357,
                               si["linear mass [kg/m]"], rtol=1e-10)


def test_a_friction_edit_in_the_table_is_the_same_edit_in_yaml():
    doc = _family()[0][1]
    for system in ("si", "field"):
        for mu in (0.1, 0.25, 0.4):
            t = tables.wellbore_table(doc, system)
            t.loc[1, ["friction static", "friction dynamic"]] = mu
            edited = tables.set_wellbore(doc, t, system)
            by_hand = copy.deepcopy(doc)
            by_hand["wellbore"][1]["friction"] = mu
            assert _run(edited).hookload == pytest.approx(_run(by_hand).hookload, rel=1e-12)
    # one friction factor edited in one column stays one factor (mu_s = mu_d)
    t = tables.wellbore_table(doc, "si")
    t.loc[1, "friction static"] = 0.15
    assert tables.set_wellbore(doc, t, "si")["wellbore"][1]["friction"] == 0.15
    t.loc[1, "friction dynamic"] = 0.12   # both edited: static and dynamic
    assert tables.set_wellbore(doc, t, "si")["wellbore"][1]["friction"] == {
        "static": 0.15, "dynamic": 0.12}
    # the editor applies its table again on every rerun, to the doc it already changed
    base = tables.wellbore_table(doc, "si")
    t = base.copy()
    t.loc[1, "friction static"] = 0.15
    once = tables.set_wellbore(doc, t, "si", base)
    assert tables.set_wellbore(once, t, "si", base) == once
    assert once["wellbore"][1]["friction"] == 0.15
    # and friction matters in this J-well: tripping out, more friction, more hookload
    loads = [_run(tables.scale_friction(doc, f)).hookload for f in (0.5, 1.0, 1.5)]
    assert loads[0] < loads[1] < loads[2]


@pytest.mark.parametrize("system", ["si", "field"])
def test_vertical_well_without_friction_hangs_its_buoyed_weight(system):
    """Closed form: a vertical string hangs its buoyed weight, sum m g L (1 - rho_f/rho_s),
    whatever the friction; the table edits are made in ``system`` units."""
    rng = np.random.default_rng(3)
    for _ in range(4):
        depth = float(rng.uniform(800, 3000))
        rho_f = float(rng.uniform(1000, 1600))
        comps = [("bit", 0.3, 8.5, 0.0, 100.0), ("DC", float(rng.uniform(50, 150)), 6.5, 2.8,
                                                  float(rng.uniform(120, 150))),
                 ("DP", None, 5.0, 4.276, float(rng.uniform(28, 35)))]
        doc = {"name": "vertical", "trajectory": {"generator": {
            "kind": "vertical", "total_md": f"{depth} m", "step": "30 m"}},
            "wellbore": [{"kind": "open", "bottom": f"{depth} m", "diameter": "8.5 in",
                          "friction": 0.3}],
            "fluid": {"density": f"{rho_f} kg/m^3"},
            "string": [{"name": n, "length": "to surface" if L is None else f"{L} m",
                        "od": f"{od} in", "id": f"{i} in", "linear_mass": f"{m} kg/m"}
                       for n, L, od, i, m in comps],
            "operation": {"mode": "trip_out", "bit_depth": f"{depth} m"}}
        t = tables.wellbore_table(doc, system)
        t.loc[0, ["friction static", "friction dynamic"]] = 0.0
        t.loc[0, t.columns[2]] = t.loc[0, t.columns[2]] * 1.2   # a wider hole: no effect
        res = _run(tables.set_wellbore(doc, t, system))
        top = depth - sum(L for _, L, *_ in comps if L)
        weight = sum(m * (L if L is not None else top) for _, L, _, _, m in comps) * G
        assert res.hookload == pytest.approx(weight * (1 - rho_f / 7850.0), rel=1e-6)
        assert _run(doc).hookload == pytest.approx(res.hookload, rel=1e-9)


def test_string_edits_add_and_remove_an_aot():
    doc = _family()[0][1]
    doc["operation"] = {"mode": "slide", "bit_depth": "2900 m", "wob": "10 klbf"}
    t = tables.string_table(doc, "field")
    row = {c: None for c in t.columns}
    row.update({"name": "AOT", "length [ft]": 15.0, "od [in]": 6.75, "id [in]": 2.25,
                "linear mass [lb/ft]": 75.0, "AOT force [klbf]": 20.0,
                "AOT frequency [Hz]": 15.0, "AOT active": True})
    t = pd.concat([t.iloc[:2], pd.DataFrame([row]), t.iloc[2:]], ignore_index=True)
    with_tool = _run(tables.set_string(doc, t, "field"))
    assert with_tool.with_aot is not None
    assert with_tool.aot[0].force_N == pytest.approx(20 * 4448.2216152605, rel=1e-9)
    # sliding: the AOT lowers friction, the hookload goes up
    assert with_tool.with_aot.hookload > with_tool.base.hookload
    t.loc[2, "AOT active"] = False
    off = _run(tables.set_string(doc, t, "field"))
    assert off.with_aot is None
    assert off.hookload == pytest.approx(with_tool.base.hookload, rel=1e-12)


def test_bad_table_values_name_the_field():
    doc = _family()[0][1]
    t = tables.string_table(doc, "si")
    t.loc[1, "od [mm]"] = -5.0
    with pytest.raises(InputError) as e:
        _run(tables.set_string(doc, t, "si"))
    assert "string[1]" in (e.value.field or "")
    t = tables.wellbore_table(doc, "si")
    t.loc[0, "friction static"] = None
    with pytest.raises(InputError) as e:
        tables.set_wellbore(doc, t, "si")
    assert e.value.field == "wellbore[0].friction"
    with pytest.raises(InputError) as e:
        _run(tables.set_operation(doc, "si", bit_depth=5000.0))
    assert e.value.field == "operation.bit_depth"


# --- working folder and uploads ----------------------------------------------------------

@pytest.mark.parametrize("name", ["/etc/passwd", "../secret.csv", "..\\x.csv", "a/b.csv"])
def test_a_case_cannot_make_the_app_read_a_path(workdir, name):
    doc = tables.parse(workspace.example("case-study")[0])
    doc["trajectory"] = {"file": name}
    with pytest.raises(InputError) as e:
        workspace.load(tables.dump(doc), {})
    assert e.value.field == "trajectory.file"
    doc["trajectory"] = {"stations": {"rows": [[0, 0, 0], [6100, 0, 0]]}}
    doc["aot_model"] = {"kind": "averaged", "constants": "/etc/constants.json"}
    with pytest.raises(InputError) as e:
        workspace.load(tables.dump(doc), {})
    assert e.value.field == "aot_model.constants"


def test_an_uploaded_survey_is_used_whatever_the_case_calls_it(workdir):
    text, files = workspace.example("case-study")
    ref = model.run(load_case(str(workspace._examples_dir() / "case-study.yaml")))
    renamed = {"my survey.csv": next(iter(files.values()))}
    got = model.run(workspace.load(text, renamed))
    assert got.hookload == pytest.approx(ref.hookload, rel=1e-12)
    written = [p for p in workdir.rglob("*") if p.is_file()]
    assert written and all(p.is_relative_to(workdir / ".aotdrag-app") for p in written)
    assert all(oct(p.stat().st_mode)[-3:] == "644" for p in written)


def test_uploads_are_size_limited_and_text(workdir):
    assert workspace.check_upload("a.yaml", b"name: x\n") == b"name: x\n"
    with pytest.raises(InputError, match="limit"):
        workspace.check_upload("big.csv", b"0" * (workspace.MAX_UPLOAD_BYTES + 1))
    with pytest.raises(InputError, match="UTF-8"):
        workspace.check_upload("bin.csv", b"\xff\xfe\x00\x81")


def test_report_is_written_inside_the_working_folder_and_removed(workdir):
    case = workspace.load(workspace.example("j-well")[0], {})
    files = workspace.report_files(case)
    assert files["report.html"].startswith(b"<!DOCTYPE html>")
    assert case.name.encode() in files["report.html"]
    if "report.pdf" in files:
        assert files["report.pdf"].startswith(b"%PDF")
    left = [p for p in workdir.rglob("*") if p.is_file()]
    assert left == [], left
    assert not [p for p in workdir.iterdir() if p.name != ".aotdrag-app"]


def test_quantities_round_trip_through_display_units():
    for system in ("si", "field"):
        for kind, value in (("length", "6 3/4 in"), ("diameter", "8.835 in"),
                            ("linear_mass", "19.5 lb/ft"), ("force", "20 klbf"),
                            ("rop", "20 ft/h"), ("density", "10.4 ppg"),
                            ("frequency", "15 Hz"), ("trip_speed", "60 ft/min")):
            shown = tables.to_display(value, kind, system)
            q = tables.quantity(shown, kind, system)
            si_kind = tables.EDIT_UNITS[system][kind][1]
            from aotdrag.units import to_si
            assert to_si(q, si_kind) == pytest.approx(to_si(value, si_kind), rel=1e-11)
    assert tables.quantity(math.nan, "length", "si") is None


# --- catalogue pipe and tool sheets in the string table ----------------------------------

PSI, IN2, GPM = 6894.757293168361, 0.0254 ** 2, 3.785411784e-3 / 60
SHEET = {"flow_rate": "450 gpm", "frequency_per_flow": "0.04 Hz/gpm",
         "pressure_drop": {"flow": ["300 gpm", "600 gpm"], "value": ["400 psi", "800 psi"]},
         "pump_open_area": "30 in**2"}


def _catalogue_doc():
    doc = _family()[0][1]   # the j-well, cheap to run with 10 m elements
    doc["model"] = {"string": "soft", "element_length": "10 m"}
    doc["aot_model"] = "averaged"
    doc["operation"] = {"mode": "slide", "bit_depth": "2900 m", "wob": "10 klbf"}
    doc["string"][2] = {"name": "HWDP", "length": "140 m", "pipe": "5 in HWDP NC50"}
    doc["string"][3] = {"name": "DP", "length": "to surface",
                        "pipe": "5 in 19.5 lb/ft S-135 NC50", "class": "premium"}
    doc["string"].insert(2, {"name": "agitator", "length": "5 m", "od": "6.75 in",
                             "id": "2.25 in", "linear_mass": "110 kg/m", "aot": dict(SHEET)})
    return doc


@pytest.mark.parametrize("system", ["si", "field"])
def test_string_table_shows_the_catalogue_and_the_tool_sheet(system):
    doc = _catalogue_doc()
    t = tables.string_table(doc, system)
    dp, cat = t.iloc[4], lookup("5 in 19.5 lb/ft S-135 NC50")
    mm = tables.factor("diameter", system)
    assert dp["pipe"] == "5 in 19.5 lb/ft S-135 NC50" and dp["class"] == "premium"
    for col, want in (("od", cat.od), ("id", cat.id), ("tool joint od", cat.tool_joint_od)):
        assert dp[f"{col} [{tables.unit('diameter', system)}]"] * mm == pytest.approx(
            want, rel=1e-12)
    assert dp[f"linear mass [{tables.unit('linear_mass', system)}]"] * tables.factor(
        "linear_mass", system) == pytest.approx(cat.adjusted_weight, rel=1e-12)
    # the tool sheet: 0.04 Hz/gpm x 450 gpm = 18 Hz; the pressure drop's table at 450 gpm:
    # 400 + (800 - 400) (450 - 300) / (600 - 300) = 600 psi
    tool = t.iloc[2]
    assert tool["AOT frequency [Hz]"] == pytest.approx(18.0, rel=1e-12)
    force = tool[f"AOT force [{tables.unit('force', system)}]"] * tables.factor("force", system)
    assert force == pytest.approx(600 * PSI * 30 * IN2, rel=1e-12)
    assert tool[f"AOT flow rate [{tables.unit('flow_rate', system)}]"] * tables.factor(
        "flow_rate", system) == pytest.approx(450 * GPM, rel=1e-12)
    # through the tables unchanged: the same entries (no catalogue value written), same run
    back = tables.set_string(doc, t, system)
    want = copy.deepcopy(doc["string"])
    want[2]["aot"]["active"] = True
    assert back["string"] == want
    assert _run(back).hookload == _run(doc).hookload


def test_string_table_edits_on_catalogue_rows():
    doc = _catalogue_doc()
    base = tables.string_table(doc, "field")
    # another pipe: the new pipe's values, not the old ones shown
    t = base.copy()
    t.loc[4, "pipe"] = "5 in 25.6 lb/ft G-105 NC50"
    new = tables.set_string(doc, t, "field", base)["string"][4]
    assert new == {"name": "DP", "length": "to surface", "pipe": "5 in 25.6 lb/ft G-105 NC50",
                   "class": "premium"}
    # a value typed over the catalogue's overrides it
    t = base.copy()
    t.loc[4, "od [in]"] = 5.5
    assert tables.set_string(doc, t, "field", base)["string"][4]["od"] == "5.5 in"
    # the flow rate drives the sheet: 600 gpm -> 24 Hz, 800 psi x 30 in2
    t = base.copy()
    t.loc[2, "AOT flow rate [gpm]"] = 600.0
    edited = tables.set_string(doc, t, "field", base)
    assert edited["string"][2]["aot"] == {**SHEET, "flow_rate": "600 gpm", "active": True}
    row = tables.string_table(edited, "field").iloc[2]
    assert row["AOT frequency [Hz]"] == pytest.approx(24.0, rel=1e-12)
    assert row["AOT force [klbf]"] * 4448.2216152605 == pytest.approx(800 * PSI * 30 * IN2,
                                                                       rel=1e-12)
    # its force follows from the sheet: editing it names the field
    t = base.copy()
    t.loc[2, "AOT force [klbf]"] = 5.0
    with pytest.raises(InputError) as e:
        tables.set_string(doc, t, "field", base)
    assert e.value.field == "string[2].aot.force"


def _tortuous_doc():
    doc = tables.parse(workspace.example("j-well")[0])
    doc["model"] = {"string": "soft", "element_length": "10 m"}
    doc["trajectory"]["tortuosity"] = [
        {"kind": "sine", "amplitude": "1 deg", "period": "300 ft", "top": "600 m",
         "bottom": "1500 m"},
        {"kind": "random", "amplitude": "0.5 deg", "period": "30 m", "top": "1600 m",
         "seed": 7}]
    return doc


@pytest.mark.parametrize("system", ["si", "field"])
def test_tortuosity_table_carries_the_case_exactly(system):
    doc = _tortuous_doc()
    t = tables.tortuosity_table(doc, system)
    assert list(t.columns) == tables.tortuosity_columns(system)
    assert t["kind"].tolist() == ["sine", "random"] and t["seed"].tolist() == [0, 7]
    ft = 0.3048 if system == "field" else 1.0
    assert t.iloc[0, 2] == pytest.approx(300 * 0.3048 / ft, rel=1e-12)
    assert math.isnan(t.iloc[1, 4])   # no bottom: to the last station
    back = tables.set_tortuosity(doc, t, system, t)
    # shown and written back unchanged, the case file keeps its own text
    assert back["trajectory"]["tortuosity"] == doc["trajectory"]["tortuosity"]
    # an edit in the table is the same edit in the YAML: same well, same hookload
    t2 = t.copy()
    t2.iloc[0, 1] = 2.0
    t2.iloc[1, 5] = 8
    edited = tables.set_tortuosity(doc, t2, system, t)
    same = copy.deepcopy(doc)
    same["trajectory"]["tortuosity"][0]["amplitude"] = "2 deg"
    same["trajectory"]["tortuosity"][1]["seed"] = 8
    a, b = _run(edited), _run(same)
    np.testing.assert_array_equal(a.case.survey.inc, b.case.survey.inc)
    assert a.hookload == b.hookload
    assert a.case.tortuosity[0]["amplitude_rad"] == pytest.approx(math.radians(2), rel=1e-12)
    # the second random seed is another well: the hookload changes
    assert _run(edited).hookload != _run(doc).hookload


def test_tortuosity_rows_removed_and_bad_rows_named():
    doc = _tortuous_doc()
    t = tables.tortuosity_table(doc, "si")
    empty = tables.set_tortuosity(doc, t.iloc[0:0], "si", t)
    assert "tortuosity" not in empty["trajectory"]
    assert _run(empty).hookload == _run(tables.without_tortuosity(doc)).hookload
    bad = t.copy()
    bad.iloc[1, 0] = None
    with pytest.raises(InputError) as e:
        tables.set_tortuosity(doc, bad, "si", t)
    assert e.value.field == "trajectory.tortuosity[1].kind"
    bad = t.copy()
    bad.iloc[0, 2] = float("nan")
    with pytest.raises(InputError) as e:
        tables.set_tortuosity(doc, bad, "si", t)
    assert e.value.field == "trajectory.tortuosity[0].period"


def test_survey_edit_keeps_the_tortuosity_on_the_plan():
    doc = _tortuous_doc()
    plan = workspace.load(tables.dump(tables.without_tortuosity(doc)), {}).survey
    out = tables.set_survey(doc, tables.survey_table(plan.md, plan.inc, plan.azi, "si"), "si")
    assert out["trajectory"]["tortuosity"] == doc["trajectory"]["tortuosity"]
    a, b = _run(out), _run(doc)
    np.testing.assert_allclose(a.case.survey.inc, b.case.survey.inc, rtol=0, atol=1e-12)
    assert a.hookload == pytest.approx(b.hookload, rel=1e-9)


def test_rig_values_set_and_removed():
    from aotdrag.tnd import sheaves
    doc = _tortuous_doc()
    assert tables.rig_values(doc) is None
    on = tables.set_rig(doc, True)
    assert on["rig"] == {"lines": 8, "sheave_efficiency": sheaves.DEFAULT_EFFICIENCY,
                         "hookload_sensor": "deadline"}
    on = tables.set_rig(on, True, lines=12.0, hookload_sensor="fastline")
    assert on["rig"]["lines"] == 12 and isinstance(on["rig"]["lines"], int)
    d = _run(on).to_dict()
    e = sheaves.DEFAULT_EFFICIENCY
    # tripping out, fast line: n F_f = n W (1 - e) / (e (1 - e^n))
    assert d["hookload_measured_N"] == pytest.approx(
        12 * d["hookload_N"] * (1 - e) / (e * (1 - e ** 12)), rel=1e-12)
    assert "rig" not in tables.set_rig(on, False)


def test_rig_report_is_written_inside_the_working_folder_in_the_units_asked(workdir):
    doc = _tortuous_doc()
    doc["broomstick"] = {"start": "1500 m", "stop": "2900 m", "step": "700 m"}
    case = workspace.load(tables.dump(doc), {})
    files = workspace.report_files(case, rig=True, units="field")
    html = files["report.html"].decode("utf-8")
    assert "— for the rig team" in html and "units field" in html
    pick = model.run(case.replace(operation={"mode": "trip_out"})).hookload
    assert f"pick-up (tripping out) {pick / 4448.2216152605:,.1f} klbf" in html
    assert "sine of 1° every 300 ft" in html
    assert [p for p in workdir.rglob("*") if p.is_file()] == []
