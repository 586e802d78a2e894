"""Rig data as rigs write them: bit depth rebuilt from block, slips and hole depth on
generated logs with a known bit depth; time stamps (formats, minute stamps, a
daylight-saving step, gaps); rig headers and mnemonics; the same log through every file
format; surveys and BHA sheets; bad input naming the file, the mnemonic and the line."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from aotdrag.analysis.fieldsynth import rig_kinematics
from aotdrag.errors import InputError
from aotdrag.fielddata import classify, read, read_bha, read_survey, rebuild
from aotdrag.fielddata.bitdepth import slips_from_hookload

FT = 0.3048
KLBF = 4448.2216152605


@pytest.fixture(scope="module")
def trip():
    """30 stands out and back in from 3,000 m, then 2 stands drilled (10 s samples)."""
    return rig_kinematics([("trip_out", 30), ("trip_in", 30), ("drill", 2)], 3000.0, 3000.0)


def _noisy_block(kin, sigma=0.01, seed=1):
    rng = np.random.default_rng(seed)
    return kin["block_position_m"].to_numpy() + sigma * rng.standard_normal(len(kin))


# --- bit depth ----------------------------------------------------------------------------

def test_generated_bit_depth_follows_the_kinematics(trip):
    """The generator's own truth: in slips the bit stays while the block moves; out of
    slips the bit moves by minus the block's travel; on bottom bit = hole."""
    d_bit = np.diff(trip["bit_depth_m"])
    d_blk = np.diff(trip["block_position_m"])
    slips = trip["in_slips"].to_numpy()
    both = slips[1:] & slips[:-1]
    free = ~slips[1:] & ~slips[:-1]
    assert np.abs(d_blk[both]).sum() > 60 * 28.0     # the block travels every stand in slips
    assert np.allclose(d_bit[both], 0.0)
    assert np.allclose(d_bit[free], -d_blk[free])
    on = trip["on_bottom"].to_numpy()
    assert np.allclose(trip["bit_depth_m"][on], trip["hole_depth_m"][on])


@pytest.mark.parametrize("flag", [True, False])
def test_bit_depth_rebuilt_within_a_decimetre_over_a_whole_trip(trip, flag):
    """60 stands of 28.5 m tripped with 1 cm block noise: the rebuilt bit depth stays
    within 0.1 m of the truth everywhere, anchored by an On Bottom flag or by the hole
    depth growing."""
    r = rebuild(trip["time_s"], _noisy_block(trip), trip["hole_depth_m"],
                trip["in_slips"].to_numpy(), trip["on_bottom"].to_numpy() if flag else None)
    err = r.bit_depth - trip["bit_depth_m"].to_numpy()
    assert np.isfinite(err).all()
    assert np.abs(err).max() < 0.1
    # The trip covers 855 m of travel: the error is not a fraction of it.
    assert trip["bit_depth_m"].max() - trip["bit_depth_m"].min() > 800
    assert r.warnings[0]["code"] == "bit_depth_rebuilt"


def test_without_slips_column_the_hookload_tells_the_slips(trip):
    # String weight 1 kN/m below the block, 150 kN block: in slips the hook sees the block.
    bw = 150e3
    hl = np.where(trip["in_slips"], bw, bw + 1e3 * trip["bit_depth_m"])
    in_slips, limit = slips_from_hookload(hl, bw)
    assert bw < limit < bw + 1e3 * 2000
    assert (in_slips == trip["in_slips"].to_numpy()).all()
    r = rebuild(trip["time_s"], _noisy_block(trip), trip["hole_depth_m"], in_slips)
    assert np.abs(r.bit_depth - trip["bit_depth_m"]).max() < 0.1


def test_start_override_without_any_anchor():
    """A trip in only (never on bottom): nothing anchors it but --bit-depth-start."""
    kin = rig_kinematics([("trip_in", 10)], 1500.0, 3000.0)
    args = (kin["time_s"], _noisy_block(kin), kin["hole_depth_m"], kin["in_slips"].to_numpy(),
            kin["on_bottom"].to_numpy())
    assert np.isnan(rebuild(*args).bit_depth).all()
    r = rebuild(*args, start=1500.0)
    assert np.abs(r.bit_depth - kin["bit_depth_m"]).max() < 0.1
    assert r.bit_depth[-1] == pytest.approx(1500.0 + 10 * 28.5, abs=0.1)


def test_a_gap_breaks_the_chain(trip):
    """During a gap the block's travel is unknown: after it the bit hangs on the next
    anchor (backwards), never on the stretch before the gap."""
    k = int(np.flatnonzero(trip["state"].to_numpy() == "pick_up")[40])
    kept = np.r_[0:k, k + 30:len(trip)]                # 300 s missing mid-trip
    sub = trip.iloc[kept].reset_index(drop=True)
    args = (sub["time_s"], sub["block_position_m"], sub["hole_depth_m"],
            sub["in_slips"].to_numpy(), sub["on_bottom"].to_numpy())
    r = rebuild(*args, start=3000.0)
    err = r.bit_depth - sub["bit_depth_m"].to_numpy()
    assert np.abs(err).max() < 0.05                    # after the gap: from the drilling
    # The block moved 8 m more during the gap than the chain would know: a chain carried
    # across the gap (as if the samples were adjacent) is off after it.
    carried = rebuild(*args, start=3000.0, gap_s=1e9).bit_depth - sub["bit_depth_m"]
    assert np.abs(carried[k:]).max() > 1.0


# --- time ---------------------------------------------------------------------------------

HEAD = "Hookload (klbs),Bit Depth (ft),Total Depth (ft),RPM\n"


def _log(tmp_path, stamps, name="log.csv", head="Time,", rows=None):
    rows = rows or [f"{200 + k},{5000 + k},{6000},0" for k in range(len(stamps))]
    text = head + HEAD + "".join(f"{s},{r}\n" for s, r in zip(stamps, rows))
    p = tmp_path / name
    p.write_text(text)
    return p


@pytest.mark.parametrize("fmt", ["%Y-%m-%dT%H:%M:%S", "%m/%d/%Y %H:%M:%S", "%d.%m.%Y %H:%M:%S",
                                 "%Y-%m-%d %H:%M:%S", "%m/%d/%Y %I:%M:%S %p"])
def test_date_time_formats(tmp_path, fmt):
    t = pd.Timestamp("2019-11-14 13:59:50") + pd.to_timedelta(np.arange(5) * 10, unit="s")
    d = read(_log(tmp_path, t.strftime(fmt)))
    assert np.allclose(d.columns["time"], np.arange(5) * 10.0)
    assert not d.warnings


@pytest.mark.parametrize("large", [False, True])
def test_separate_date_and_time_columns_and_epoch_seconds(tmp_path, monkeypatch, large):
    if large:   # the large-file path (stamps parsed in chunks) on a small file
        from aotdrag.fielddata import bigcsv
        monkeypatch.setattr(bigcsv, "FAST_BYTES", 0)
        monkeypatch.setattr(bigcsv, "STAMP_CHUNK", 3)
    t = pd.Timestamp("2019-11-14 23:59:40") + pd.to_timedelta(np.arange(4) * 10, unit="s")
    rows = [f"{s.strftime('%m/%d/%Y')},{s.strftime('%H:%M:%S')}" for s in t]
    d = read(_log(tmp_path, rows, head="Date,Time,"))
    assert np.allclose(d.columns["time"], [0, 10, 20, 30])      # across midnight
    epoch = [f"{v:d}" for v in (t - pd.Timestamp("1970-01-01")) // pd.Timedelta("1s")]
    assert np.allclose(read(_log(tmp_path, epoch, "e.csv")).columns["time"], [0, 10, 20, 30])


def test_minute_stamps_are_spread_at_the_logs_interval(tmp_path):
    """Six 10 s rows per minute stamp: spread by row order, 10 s apart, with a warning."""
    t = pd.Timestamp("2019-11-14 10:00:00") + pd.to_timedelta(np.arange(30) * 10, unit="s")
    d = read(_log(tmp_path, t.floor("min").strftime("%m/%d/%Y %H:%M")))
    assert np.allclose(d.columns["time"], np.arange(30) * 10.0)
    assert [w["code"] for w in d.warnings] == ["time_spread"]
    assert "10 s" in d.warnings[0]["message"]


@pytest.mark.parametrize("shift", [-1, 1])
def test_daylight_saving_step_is_repaired(tmp_path, shift):
    t = pd.Timestamp("2019-11-03 01:50:00") + pd.to_timedelta(np.arange(40) * 10, unit="s")
    t = t.where(np.arange(40) < 20, t + pd.Timedelta(hours=shift))
    d = read(_log(tmp_path, t.floor("min").strftime("%m/%d/%Y %H:%M")))
    assert np.allclose(d.columns["time"], np.arange(40) * 10.0)
    codes = [w["code"] for w in d.warnings]
    assert codes == ["daylight_saving", "time_spread"]
    assert "line 22" in d.warnings[0]["message"]        # header on line 1, row 21 is line 22


def test_time_going_back_is_an_error_naming_the_line(tmp_path):
    stamps = ["2019-11-14 10:00:00", "2019-11-14 10:00:10", "2019-11-14 09:59:00"]
    with pytest.raises(InputError) as e:
        read(_log(tmp_path, stamps))
    assert e.value.line == 4 and e.value.field == "Time" and "goes back" in e.value.message


def test_gaps_are_kept_and_nothing_is_interpolated_across_them(tmp_path):
    t = np.r_[np.arange(0, 200, 10), np.arange(1200, 1400, 10)].astype(float)
    bit = np.r_[np.full(20, 1000.0), np.full(20, 1100.0)]       # moved 100 m during the gap
    rows = [f"{200},{b / FT:.3f},{2000 / FT:.3f},0" for b in bit]
    d = read(_log(tmp_path, [f"{x:g}" for x in t], head="Time [s],", rows=rows))
    assert np.allclose(d.columns["time"], t)
    st = classify(d)
    assert np.abs(st.speed).max() < 1e-9               # no 100 m / 1000 s "trip" invented
    assert set(st.state) == {"static"}


def test_nulls(tmp_path):
    rows = ["200,5000,6000,0", "-999.25,5001,6000,0", "-9999,5002,6000,0", ",5003,6000,0"]
    d = read(_log(tmp_path, ["0", "10", "20", "30"], head="Time [s],", rows=rows))
    assert np.isfinite(d.columns["hookload"][0])
    assert np.isnan(d.columns["hookload"][1:]).all()


# --- headers ------------------------------------------------------------------------------

FORGE = ("Date Time,Hookload (klbs),Block Position (ft),Total Depth (ft),Weight on Bit (klbs),"
         "Top Drive Torque (ft-lbs),RPM (rpm),On Bottom,Slips Set,Drill Mode\n")


def test_forge_headers_rebuild_the_bit_depth(tmp_path):
    """The FORGE 16A(78)-32 columns: no bit depth, so it is rebuilt; every unit read."""
    kin = rig_kinematics([("trip_out", 3)], 10000 * FT, 10000 * FT)
    stamps = (pd.Timestamp("2020-12-01") + pd.to_timedelta(kin["time_s"], unit="s")
              ).dt.strftime("%m/%d/%Y %H:%M:%S")
    lines = [f"{s},{250 + k % 3},{b / FT:.4f},{h / FT:.4f},0,{100 * (k % 7)},0,0,{int(sl)},Trip"
             for k, (s, b, h, sl) in enumerate(zip(stamps, kin["block_position_m"],
                                                    kin["hole_depth_m"], kin["in_slips"]))]
    p = tmp_path / "forge.csv"
    p.write_text(FORGE + "\n".join(lines) + "\n")
    d = read(p, bit_depth_start=10000 * FT)
    assert d.labels["hookload"] == "Hookload" and d.units["torque"] == "ft-lbs"
    assert d.columns["hookload"][0] == pytest.approx(250 * KLBF)
    assert d.columns["torque"][1] == pytest.approx(100 * 1.3558179483314, rel=1e-6)
    assert np.abs(d.columns["bit_depth"] - kin["bit_depth_m"]).max() < 1e-3
    assert d.has("slips") and d.has("on_bottom")
    assert d.warnings[-1]["code"] == "bit_depth_rebuilt"


@pytest.mark.parametrize("names", [
    ("TIME", "BPOS", "DMEA", "HKLD", "SWOB", "TQA", "RPMA", "SLIPS", "ONBTM"),
    ("TIME", "BLKPOS", "TDEP", "HKLA", "WOB", "STOR", "RPM", "Slips Set", "On Bottom"),
])
def test_mnemonics_and_units_on_a_second_row(tmp_path, names):
    units = ("s", "ft", "ft", "klbf", "klbf", "kft.lbf", "rpm", "", "")
    rows = ["0,30,9000,250,0,0,0,0,0", "10,30,9000,250,0,0,0,1,0"]
    p = tmp_path / "m.csv"
    p.write_text(",".join(names) + "\n" + ",".join(units) + "\n" + "\n".join(rows) + "\n")
    d = read(p)
    assert set(d.columns) >= {"time", "block_position", "hole_depth", "hookload", "wob",
                              "torque", "rpm", "slips", "on_bottom", "bit_depth"}
    assert d.columns["hole_depth"][0] == pytest.approx(9000 * FT)
    assert d.columns["hookload"][1] == pytest.approx(250 * KLBF)
    assert list(d.line) == [3, 4]                        # the units row is not data


# --- formats ------------------------------------------------------------------------------

CH = [("TIME", "s"), ("BDEP", "m"), ("DMEA", "m"), ("HKLD", "klbf"), ("RPM", "rpm"),
      ("STOR", "kN.m")]
VALUES = np.array([[0, 1000.0, 1000.5, 180.0, 0, 0], [10, 999.5, 1000.5, 181.5, 0, 0],
                   [20, 999.0, 1000.5, np.nan, 60, 11.25], [30, 998.5, 1000.5, 182.0, 60, 11.5]])


def _witsml(values, bad_row=False):
    rows = []
    for k, r in enumerate(values):
        cells = ["" if not np.isfinite(v) else f"{v:g}" for v in r]
        if bad_row and k == 2:
            cells = cells[:-1]
        rows.append("        <data>" + ",".join(cells) + "</data>")
    infos = "\n".join(f"    <logCurveInfo uid=\"{m}\"><mnemonic>{m}</mnemonic><unit>{u}</unit>"
                      "</logCurveInfo>" for m, u in CH)
    return ("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<logs xmlns=\"http://www.witsml.org/schemas/1series\" version=\"1.4.1.1\">\n"
            "  <log uidWell=\"W1\" uidWellbore=\"B1\" uid=\"L1\">\n"
            "    <nameWell>test</nameWell><name>surface</name><indexType>time</indexType>\n"
            "    <indexCurve>TIME</indexCurve><nullValue>-999.25</nullValue>\n"
            f"{infos}\n    <logData>\n"
            f"      <mnemonicList>{','.join(m for m, _ in CH)}</mnemonicList>\n"
            f"      <unitList>{','.join(u for _, u in CH)}</unitList>\n"
            + "\n".join(rows) + "\n    </logData>\n  </log>\n</logs>\n")


def _write_formats(tmp_path):
    out = {}
    p = tmp_path / "log.csv"
    pd.DataFrame({f"{m} [{u}]": VALUES[:, j] for j, (m, u) in enumerate(CH)}).to_csv(
        p, index=False, na_rep="-999.25")
    out["csv"] = p
    import lasio
    las = lasio.LASFile()
    las.well["NULL"].value = -999.25
    for j, (m, u) in enumerate(CH):
        las.append_curve(m, VALUES[:, j], unit=u)
    p = tmp_path / "log2.las"
    with open(p, "w") as f:
        las.write(f, version=2.0)
    out["las2"] = p
    # LAS 3.0 by hand (lasio writes 1.2 and 2.0 only), comma-delimited as the standard's
    # examples.
    defs = "".join(f"{m:<5}.{u:<6} : {m}\n" for m, u in CH)
    data = "".join(",".join("-999.25" if not np.isfinite(v) else f"{v:g}" for v in r) + "\n"
                   for r in VALUES)
    p = tmp_path / "log3.las"
    p.write_text("~Version\nVERS.   3.0   : CWLS LOG ASCII STANDARD - VERSION 3.0\n"
                 "WRAP.   NO    : ONE LINE PER INDEX STEP\nDLM .   COMMA : DELIMITER\n"
                 "~Well\nNULL.   -999.25 : NULL VALUE\n~Log_Definition\n" + defs
                 + "~Log_Data | Log_Definition\n" + data)
    out["las3"] = p
    p = tmp_path / "log.xml"
    p.write_text(_witsml(VALUES))
    out["witsml"] = p
    from openpyxl import Workbook
    wb = Workbook()
    ws = wb.active
    ws.title = "Drilling log"
    ws.append(["exported by the rig"])                      # a title row before the header
    ws.append([m for m, _ in CH])
    ws.append([u for _, u in CH])
    for r in VALUES:
        ws.append([None if not np.isfinite(v) else float(v) for v in r])
    p = tmp_path / "log.xlsx"
    wb.save(p)
    out["xlsx"] = p
    from dliswriter import DLISFile
    df = DLISFile()
    lf = df.add_logical_file()
    lf.add_origin("AOTDRAG TEST", file_set_number=1)
    chans = [lf.add_channel(m, data=np.nan_to_num(VALUES[:, j], nan=-999.25), units=u)
             for j, (m, u) in enumerate(CH)]
    lf.add_frame("MAIN", channels=tuple(chans), index_type="TIME")
    p = tmp_path / "log.dlis"
    df.write(str(p), output_chunk_size=2**20)   # the default buffer is 4 GiB (10 s)
    out["dlis"] = p
    return out


@pytest.fixture(scope="module")
def formats(tmp_path_factory):
    return _write_formats(tmp_path_factory.mktemp("formats"))


@pytest.mark.parametrize("fmt", ["csv", "las2", "las3", "witsml", "xlsx", "dlis"])
def test_every_format_reads_the_same_log(formats, fmt):
    d = read(formats[fmt])
    ref = read(formats["csv"])
    assert d.kind == "log"
    for name in ("time", "bit_depth", "hole_depth", "hookload", "rpm", "torque"):
        assert np.allclose(d.columns[name], ref.columns[name], equal_nan=True), name
    assert np.isnan(d.columns["hookload"][2])                     # the null
    assert d.columns["torque"][3] == pytest.approx(11.5e3)
    assert d.line is not None and len(d.line) == 4


def test_witsml_and_xlsx_lines_are_the_files(formats):
    d = read(formats["witsml"])
    text = formats["witsml"].read_text().splitlines()
    assert [text[k - 1].strip().startswith("<data>") for k in d.line] == [True] * 4
    assert list(read(formats["xlsx"]).line) == [4, 5, 6, 7]


@pytest.mark.parametrize("fmt, content, field, line, words", [
    ("xml", "bad_row", "data", 17, "5 values for 6"),
    ("xml", ("<logs><log><logData><mnemonicList>A</mnemonicList><unitList>s,m</unitList>"
             "</logData></log></logs>"), "unitList", 1, "2 units for 1"),
    ("xml", "<logs><log>", "data", 1, "well-formed"),
    ("xml", "<!DOCTYPE x [<!ENTITY a 'b'>]><logs/>", "data", None, "refused"),
    ("xlsx", "text_cell", "HKLD", 6, "non-numeric"),
    ("dlis", "not a dlis", "data", None, "DLIS"),
])
def test_bad_files_name_the_file_the_mnemonic_and_the_line(tmp_path, fmt, content, field,
                                                            line, words):
    p = tmp_path / f"bad.{fmt}"
    if content == "bad_row":
        p.write_text(_witsml(VALUES, bad_row=True))
    elif content == "text_cell":
        from openpyxl import Workbook
        wb = Workbook()
        ws = wb.active
        ws.append([f"{m} [{u}]" for m, u in CH])
        for k, r in enumerate(VALUES):
            ws.append([("12o" if (k == 4 - 1 and j == 3) else float(np.nan_to_num(v)))
                       for j, v in enumerate(r)])
        wb.save(p)
        line = 5
    else:
        p.write_text(content)
    with pytest.raises(InputError) as e:
        read(p)
    assert e.value.field == field and e.value.line == line and words in e.value.message
    assert str(p) in str(e.value)


# --- surveys and BHA sheets ---------------------------------------------------------------

def _stations():
    from aotdrag.survey import Survey
    md = np.array([0.0, 300, 600, 900, 1200, 1500])
    inc = np.radians([0.0, 0, 10, 25, 40, 40])
    azi = np.radians([0.0, 0, 45, 50, 52, 52])
    return Survey(md, inc, azi)


@pytest.mark.parametrize("fmt", ["csv", "xlsx", "xml"])
@pytest.mark.parametrize("offset_ft", [0.0, 0.5])
def test_survey_files_and_the_tvd_check(tmp_path, fmt, offset_ft):
    s = _stations()
    tvd = s.tvd / FT + np.where(np.arange(len(s.md)) == 4, offset_ft, 0.0)
    rows = list(zip(s.md / FT, np.degrees(s.inc), np.degrees(s.azi), tvd, s.north / FT,
                    s.east / FT))
    p = tmp_path / f"survey.{fmt}"
    if fmt == "csv":
        p.write_text("MD (ft),Inc (deg),Azi (deg),TVD (ft),N (ft),E (ft)\n"
                     + "".join(",".join(f"{v:.4f}" for v in r) + "\n" for r in rows))
    elif fmt == "xlsx":
        from openpyxl import Workbook
        wb = Workbook()
        ws = wb.active
        ws.title = "Survey"
        ws.append(["Measured Depth", "Inclination", "Azimuth", "TVD", "Northing", "Easting"])
        ws.append(["ft", "deg", "deg", "ft", "ft", "ft"])
        for r in rows:
            ws.append([float(v) for v in r])
        wb.save(p)
    else:
        st = "".join(
            f"<trajectoryStation uid=\"s{k}\">\n<md uom=\"ft\">{r[0]:.4f}</md>"
            f"<tvd uom=\"ft\">{r[3]:.4f}</tvd><incl uom=\"dega\">{r[1]:.4f}</incl>"
            f"<azi uom=\"dega\">{r[2]:.4f}</azi><dispNs uom=\"ft\">{r[4]:.4f}</dispNs>"
            f"<dispEw uom=\"ft\">{r[5]:.4f}</dispEw></trajectoryStation>\n"
            for k, r in enumerate(rows))
        p.write_text("<trajectorys xmlns=\"http://www.witsml.org/schemas/1series\" "
                     "version=\"1.4.1.1\"><trajectory uidWell=\"w\" uidWellbore=\"b\" "
                     f"uid=\"t\">\n{st}</trajectory></trajectorys>\n")
    survey, warnings = read_survey(p)
    assert np.allclose(survey.md, s.md, atol=1e-3)
    assert np.allclose(survey.inc, s.inc, atol=1e-5)
    if offset_ft == 0:
        assert warnings == []
    else:
        assert [w["code"] for w in warnings] == ["survey_check"]
        assert "+0.50 ft" in warnings[0]["message"]


def test_bha_sheet_becomes_the_case_string(tmp_path):
    from openpyxl import Workbook

    from aotdrag import load_case
    from aotdrag.model import run
    wb = Workbook()
    ws = wb.active
    ws.title = "BHA"
    ws.append(["Component", "OD (in)", "ID (in)", "Length (ft)", "Weight (lb/ft)"])
    ws.append(["Drill collars", 6.5, 2.8125, 180.0, 91.4])      # listed top down
    ws.append(["Mud motor", 6.75, 4.5, 30.0, 80.6])
    ws.append(["PDC bit", 8.5, 0.0, 1.0, 100.0])
    p = tmp_path / "bha.xlsx"
    wb.save(p)
    comps = read_bha(p)
    assert [c["name"] for c in comps] == ["PDC bit", "Mud motor", "Drill collars"]
    assert comps[2]["length"].endswith(" ft") and comps[2]["od"] == "6.5 in"
    import yaml
    dp = {"name": "DP", "length": "to surface", "od": "5 in", "id": "4.276 in",
          "linear_mass": "33.6 kg/m"}
    doc = {"name": "bha sheet", "trajectory": {"generator": {"kind": "vertical",
                                                             "total_md": "2000 m"}},
           "wellbore": [{"kind": "open", "bottom": "2000 m", "diameter": "8.5 in",
                         "friction": 0.2}], "fluid": {"density": "1.2 sg"},
           "string": comps + [dp], "operation": {"mode": "trip_out", "bit_depth": "2000 m"}}
    case = load_case(yaml.safe_dump(doc))
    lengths = [c.length for c in case.string.components[:-1]]
    assert lengths == pytest.approx([1 * FT, 30 * FT, 180 * FT])
    # Vertical hole: the hookload is the buoyed weight, whatever the friction.
    assert run(case).hookload > 0


def test_large_file_path_reads_the_same_as_the_text_path(tmp_path, monkeypatch, trip):
    """Large CSVs are parsed by pandas straight from the file (mapped columns only, float
    dtypes); the result, lines and warnings are those of the text path."""
    from aotdrag.analysis.fieldsynth import write_forge_like_csv
    from aotdrag.fielddata import bigcsv, readers
    log = trip.assign(hookload_N=150e3 + 1e3 * trip["bit_depth_m"] * ~trip["in_slips"],
                      torque_Nm=0.0, wob_N=0.0, rpm=0.0)
    path = write_forge_like_csv(log, tmp_path / "f.csv", dst_at=1000, nulls=0.01)
    slow = read(path)
    monkeypatch.setattr(bigcsv, "FAST_BYTES", 0)
    calls = []
    fast_fn = readers._csv_fast
    monkeypatch.setattr(readers, "_csv_fast", lambda *a: calls.append(1) or fast_fn(*a))
    fast = read(path)
    assert calls and set(fast.columns) == set(slow.columns)
    for k in slow.columns:
        assert np.array_equal(fast.columns[k], slow.columns[k], equal_nan=True), k
    assert np.array_equal(fast.line, slow.line)
    assert fast.warnings == slow.warnings
    # A non-numeric cell: the fast path steps aside and the text path names the line.
    text = path.read_text().splitlines()
    text[20] = text[20].replace(",", ",x", 1)
    path.write_text("\n".join(text) + "\n")
    with pytest.raises(InputError) as e:
        read(path)
    assert e.value.line == 21
