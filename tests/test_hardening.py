"""Hardening (issue 14): bad input of every kind is a clean exit 2 naming the field and the
line, surprising-but-valid input is a warning, and outputs are all-or-nothing.

Each bad input is applied to several bundled and generated cases (a family, not one
example): the error must name the same field and the line where the mutation sits.
"""

from __future__ import annotations

import math
import os
import random
import re
import stat
import sys
from importlib.resources import files
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import aotdrag
from aotdrag import io, model
from aotdrag.case import load_case
from aotdrag.cli import app
from aotdrag.errors import InputError

sys.path.insert(0, str(Path(__file__).parent))
import test_fuzz as fuzz

runner = CliRunner()
EXAMPLES = Path(str(files("aotdrag") / "examples"))


def _family():
    """Bundled j-well plus generated cases (YAML text), each with an AOT."""
    rnd = random.Random(14)
    texts = [(EXAMPLES / "j-well.yaml").read_text()]
    while len(texts) < 4:
        p = fuzz.draw_params(rnd)
        if p["aot"] and p["mode"] != "rotate_off_bottom":
            texts.append(fuzz.case_yaml(p))
    return texts


FAMILY = _family()


def _line(text, needle):
    return next(k + 1 for k, line in enumerate(text.splitlines()) if needle in line)


def _write(tmp_path, text, name="case.yaml"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def _mutate_first_component(text, old, new):
    """Replace ``old`` by ``new`` in the first string component's line (the bit)."""
    lines = text.splitlines()
    k = next(i for i, line in enumerate(lines) if line.lstrip().startswith("- {name:")
             and i > _line(text, "string:") - 1)
    assert old in lines[k], (old, lines[k])
    lines[k] = lines[k].replace(old, new, 1)
    return "\n".join(lines) + "\n", k + 1


def _set_in_operation(text, extra):
    """Add ``extra`` (e.g. ``"rpm: 0"``) to the operation block, as its own line."""
    lines = text.splitlines()
    k = _line(text, "operation:") - 1
    if "{" in lines[k]:
        lines[k] = lines[k].replace("}", f", {extra}}}")
        return "\n".join(lines) + "\n", k + 1
    lines.insert(k + 1, f"  {extra}")
    return "\n".join(lines) + "\n", k + 2


def _expect(tmp_path, text, field, line, words=(), extra_args=()):
    p = _write(tmp_path, text)
    with pytest.raises(InputError) as exc:
        load_case(p)
    e = exc.value
    assert e.field == field, str(e)
    assert e.line == line, (str(e), line)
    for w in words:
        assert w in e.message, e.message
    out = tmp_path / "out"
    r = runner.invoke(app, ["run", str(p), "--json", "--out", str(out), *extra_args])
    assert r.exit_code == 2, r.output
    assert "Traceback" not in r.output and r.stdout == ""
    assert f"case.yaml:{line}" in r.stderr.replace("\n", "") and field in r.stderr
    assert not out.exists()
    return e


def _set_value(text, key, value):
    """Set ``key`` of the first string component (the bit) to ``value``; its line."""
    lines = text.splitlines()
    k = next(i for i, line in enumerate(lines) if line.lstrip().startswith("- {name:")
             and i > _line(text, "string:") - 1)
    new, n = re.subn(rf"(?<=[{{ ]){key}: [^,}}]+", f"{key}: {value}", lines[k], count=1)
    assert n == 1, (key, lines[k])
    lines[k] = new
    return "\n".join(lines) + "\n", k + 1


@pytest.mark.parametrize("text", FAMILY)
@pytest.mark.parametrize("key,value,words", [
    ("od", "true", ["got true"]),                   # a boolean is not a number
    ("linear_mass", "yes", ["got true"]),           # YAML 1.1: yes is a boolean
    ("length", "m", ["no number"]),                 # a bare unit is not 1 m
    ("length", "null", ["got null"]),
    ("od", "[8.5, in]", ["got a list"]),
    ("od", "8.5 inchez", ["cannot read"]),
    ("od", "8.5 kg", ["is expected"]),
])
def test_non_numbers_are_named_with_their_line(tmp_path, text, key, value, words):
    t, line = _set_value(text, key, value)
    _expect(tmp_path, t, f"string[0].{key}", line, words)


@pytest.mark.parametrize("text", FAMILY)
def test_od_larger_than_the_hole_names_the_component_line(tmp_path, text):
    t, line = _set_value(text, "od", "20 in")
    e = _expect(tmp_path, t, "string[0].od", line, ["does not fit", "20.000 in"])
    assert "hole" in e.message


@pytest.mark.parametrize("text", FAMILY)
def test_duplicate_key_is_an_error_not_last_wins(tmp_path, text):
    t, line = _mutate_first_component(text, "name: ", "od: 1 in, name: ")
    _expect(tmp_path, t, "string[0].od", line, ["duplicate key 'od'"])


@pytest.mark.parametrize("text", FAMILY)
def test_misspelt_key_and_choice_suggest_the_right_one(tmp_path, text):
    t, line = _mutate_first_component(text, "name: ", "lenght: 1 m, name: ")
    e = _expect(tmp_path, t, "string[0].lenght", line, ["unknown key"])
    assert "did you mean 'length'" in e.message
    mode = next(m for m in ("trip_out", "trip_in", "slide") if f"mode: {m}" in text)
    t = text.replace(f"mode: {mode}", f"mode: {mode[:-1]}")
    e = _expect(tmp_path, t, "operation.mode", _line(text, f"mode: {mode}"))
    assert f"did you mean '{mode}'" in e.message


@pytest.mark.parametrize("text", FAMILY)
def test_bit_depth_and_string_length_errors_have_lines(tmp_path, text):
    line = _line(text, "bit_depth:")
    for bad, words in (("0 m", ["positive"]), ("-10 m", ["positive"]),
                       ("5 m", ["longer than the bit depth"])):
        t = re.sub(r"bit_depth: [^,}\n]+", f"bit_depth: {bad}", text, count=1)
        _expect(tmp_path, t, "operation.bit_depth", line, words)
    # no 'to surface' component and too little pipe: the top component's line
    t = text.replace("length: to surface", "length: 10 m")
    top = _line(text, "length: to surface")
    _expect(tmp_path, t, f"string[{t.count('- {name:') - 1}].length", top,
            ["does not reach the surface"])


@pytest.mark.parametrize("text", FAMILY[1:])
def test_aot_below_the_bit_is_an_error(tmp_path, text):
    t, line = _mutate_first_component(
        text, "linear_mass: 60 kg/m}", "linear_mass: 60 kg/m, aot: {force: 10 klbf, "
        "frequency: 15 Hz}}")
    _expect(tmp_path, t, "string[0].aot", line, ["cannot be below"])


@pytest.mark.parametrize("mode", ["rotate_off_bottom", "drill_rotating"])
def test_rpm_zero_in_a_rotating_mode_is_an_error_and_no_rpm_a_warning(tmp_path, mode):
    for text in FAMILY:
        cur = next(m for m in ("trip_out", "trip_in", "slide") if f"mode: {m}" in text)
        t = text.replace(f"mode: {cur}", f"mode: {mode}")
        t0, line = _set_in_operation(t, "rpm: 0")
        _expect(tmp_path, t0, "operation.rpm", line, ["does not rotate"])
        case = load_case(t)   # no rpm: the default, said
        assert case.operation.rpm == 60.0
        assert [w["code"] for w in case.warnings] == ["default_rpm"]


def test_quoted_numbers_mean_the_same_as_numbers(tmp_path):
    text = FAMILY[0]
    cur = "mode: trip_out"
    t = text.replace(cur, "mode: drill_rotating")
    for key, value in (("rpm", "80"), ("wob", "50000"), ("rop", "0.005")):
        a = load_case(_set_in_operation(t, f"{key}: {value}")[0])
        b = load_case(_set_in_operation(t, f"{key}: '{value}'")[0])
        assert getattr(a.operation, key) == getattr(b.operation, key) == float(value)
    # a bare number for rpm is rev/min; with a unit it is converted
    c = load_case(_set_in_operation(t, "rpm: 1 Hz")[0])
    assert c.operation.rpm == pytest.approx(60.0)


@pytest.mark.parametrize("text", FAMILY)
def test_yaml_bombs_are_refused(tmp_path, text):
    laughs = "".join(f"l{k}: &l{k} [" + ",".join([f"*l{k - 1}"] * 9) + "]\n"
                     for k in range(1, 9))
    bomb = text + "notes:\n  l0: &l0 [x, x, x, x, x, x, x, x, x]\n" + "".join(
        "  " + line + "\n" for line in laughs.splitlines())
    with pytest.raises(InputError, match="expands to more than"):
        load_case(bomb)
    with pytest.raises(InputError, match="recursive YAML alias"):
        load_case(text + "notes: &n [*n]\n")
    with pytest.raises(InputError, match="more than 100 YAML aliases"):
        load_case(text + "notes:\n  a: &a 1\n  b: [" + ", ".join(["*a"] * 101) + "]\n")
    big = text + "notes: '" + "x" * (io.MAX_CASE_BYTES + 1) + "'\n"
    with pytest.raises(InputError, match="limit"):
        load_case(big)
    p = _write(tmp_path, big)
    with pytest.raises(InputError, match="limit"):
        load_case(p)
    # a few aliases are fine
    ok = load_case(text + "notes: {a: &a [1, 2], b: *a}\n")
    assert ok.name


@pytest.mark.parametrize("encoding,words", [("latin-1", "not UTF-8"), ("utf-16", "UTF-16"),
                                            (None, "not UTF-8")])
def test_non_utf8_case_and_survey_files(tmp_path, encoding, words):
    text = FAMILY[0].replace("name: Textbook", "name: Tést")
    p = tmp_path / "case.yaml"
    survey = tmp_path / "s.csv"
    if encoding is None:   # binary
        data = bytes(range(256)) * 4
        p.write_bytes(data)
        survey.write_bytes(data)
    else:
        p.write_bytes(text.encode(encoding))
        survey.write_bytes("md [m],inc [°],azi [°]\n0,0,0\n1000,10,0\n".encode(encoding))
    for args in (["run", str(p)], ["survey", str(survey), "--out", str(tmp_path / "o")]):
        r = runner.invoke(app, args)
        assert r.exit_code == 2, r.output
        assert words in r.stderr and "Traceback" not in r.output
        assert ":1" in r.stderr or ":2" in r.stderr or ":" in r.stderr


def test_empty_and_short_survey_csv_name_a_line(tmp_path):
    for body, line, words in (("", 1, "empty"), ("# only a comment\n", 1, "empty"),
                              ("md,inc,azi\n", 1, "at least 2"),
                              ("md,inc,azi\n0,0,0\n", 2, "at least 2")):
        f = tmp_path / "s.csv"
        f.write_text(body)
        r = runner.invoke(app, ["survey", str(f), "--out", str(tmp_path / "o")])
        assert r.exit_code == 2 and words in r.stderr and f"s.csv:{line}" in r.stderr
        assert not (tmp_path / "o").exists()


def test_messages_are_never_markup(tmp_path):
    text = FAMILY[0].replace("name: Textbook J-well, 5 in drill pipe",
                             "name: '[/b] [bold]J[/bold] [ft]'")
    p = _write(tmp_path, text)
    r = runner.invoke(app, ["run", str(p)])
    assert r.exit_code == 0, r.output
    assert "[/b] [bold]J[/bold] [ft]" in r.stdout
    bad = _write(tmp_path, FAMILY[0].replace("od: 8.5 in", "od: '[/b] 8.5 in'", 1))
    r = runner.invoke(app, ["run", str(bad)])
    assert r.exit_code == 2 and "'[/b] 8.5 in'" in r.stderr and "Traceback" not in r.output
    csv = tmp_path / "s.csv"
    csv.write_text("md ,inc \n0,0\n1000,10\n")
    r = runner.invoke(app, ["survey", str(csv), "--out", str(tmp_path / "o")])
    assert r.exit_code == 2 and "['md', 'inc']" in r.stderr
    case = _write(tmp_path, FAMILY[0].replace(
        "  generator: {kind: build_lateral, kop: 500 m, build_rate: 3 deg/30m,\n"
        "              lateral_inclination: 90 deg, total_md: 2900 m, step: 30 m}",
        "  stations: {rows: [[0, 0, 0], [1000, 10]]}"))
    r = runner.invoke(app, ["run", str(case)])
    assert r.exit_code == 2 and "[1000, 10]" in r.stderr


# --- warnings: valid but surprising ------------------------------------------------------

def test_survey_below_md0_is_tied_to_a_vertical_surface_station(tmp_path):
    for inc_deg, md0 in ((30.0, 800.0), (5.0, 120.0), (60.0, 1500.0)):
        rows = f"[[{md0}, {inc_deg}, 45], [{md0 + 500}, {inc_deg}, 45], [3000, {inc_deg}, 45]]"
        text = FAMILY[0].replace(
            "  generator: {kind: build_lateral, kop: 500 m, build_rate: 3 deg/30m,\n"
            "              lateral_inclination: 90 deg, total_md: 2900 m, step: 30 m}",
            f"  stations: {{rows: {rows}}}")
        case = load_case(text)
        assert [w["code"] for w in case.warnings] == ["survey_tie_in"]
        theta = math.radians(inc_deg)
        # a circular arc from vertical: TVD = R sin(theta), R = md0 / theta
        assert case.survey.tvd[1] == pytest.approx(md0 / theta * math.sin(theta), rel=1e-12)
        assert case.survey.inc[0] == 0.0
        r = runner.invoke(app, ["run", str(_write(tmp_path, text))])
        assert r.exit_code == 0 and "tied to a vertical station" in r.stderr


def test_bit_beyond_the_last_station_and_aot_above_the_table_are_warned(tmp_path):
    text = FAMILY[0].replace("total_md: 2900 m", "total_md: 2500 m")
    case = load_case(text)
    w = {x["code"]: x for x in case.warnings}
    assert "beyond_survey" in w and w["beyond_survey"]["md_m"] == pytest.approx(2500.0)
    # An AOT 500 m up in a string of fixed lengths, with the bit at 300 m: above the table.
    fixed = FAMILY[0].replace(
        "  - {name: 5 in DP, length: to surface,",
        "  - {name: DP1, length: 400 m, od: 5 in, id: 4.276 in, linear_mass: 32 kg/m}\n"
        "  - {name: AOT, length: 3.4 m, od: 6.5 in, id: 2 in, linear_mass: 80 kg/m,\n"
        "     aot: {force: 20 klbf, frequency: 15 Hz}}\n"
        "  - {name: 5 in DP, length: 3000 m,")
    for depth, part in (("300 m", "is above"), ("632 m", "partly above")):
        c = load_case(fixed, overrides={"operation.bit_depth": depth})
        msgs = [x["message"] for x in c.warnings if x["code"] == "aot_above_surface"]
        assert len(msgs) == 1 and part in msgs[0]
        model.run(c)   # and it still runs
    c = load_case(fixed, overrides={"operation.bit_depth": "2000 m"})
    assert not [x for x in c.warnings if x["code"] == "aot_above_surface"]


# --- overrides -------------------------------------------------------------------------------

@pytest.mark.parametrize("text", FAMILY)
def test_overrides_equal_editing_the_file(tmp_path, text):
    p = _write(tmp_path, text)
    case = load_case(p)
    depth = round(0.8 * case.operation.bit_depth, 1)
    edited = load_case(p, overrides={"operation.bit_depth": f"{depth} m",
                                     "operation.mode": "trip_in"})
    r = runner.invoke(app, ["run", str(p), "--json", "--bit-depth", f"{depth} m",
                            "--mode", "trip_in"])
    assert r.exit_code == 0, r.output
    import json
    d = json.loads(r.stdout)
    assert d["operation"] == "trip_in" and d["bit_depth_m"] == pytest.approx(depth)
    assert d["hookload_N"] == pytest.approx(model.run(edited).hookload, rel=1e-12)
    # --set reaches any key; --wob in a slide
    r = runner.invoke(app, ["run", str(p), "--json", "--mode", "slide", "--wob", "10 klbf",
                            "--set", "model.element_length=5m", "--set",
                            "fluid.density=1.3 sg"])
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)
    slide = load_case(p, overrides=[("operation.mode", "slide"), ("operation.wob", "10 klbf"),
                                    ("model.element_length", "5m"), ("fluid.density", "1.3 sg")])
    assert slide.fluid_density == pytest.approx(1300.0) and slide.element_length == 5.0
    assert slide.operation.wob == pytest.approx(10e3 * 4.4482216152605)
    assert d["hookload_N"] == pytest.approx(model.run(slide).hookload, rel=1e-12)
    assert d["wob_N"] == pytest.approx(model.run(slide).wob, rel=1e-12)


def test_override_errors_name_the_option(tmp_path):
    p = _write(tmp_path, FAMILY[0])
    for args, words in ((["--bit-depth", "9000 m"], ["--bit-depth 9000 m", "below the bottom"]),
                        (["--wob", "true"], ["--wob true", "got true"]),
                        (["--mode", "trip_ot"], ["--mode trip_ot", "did you mean 'trip_out'"]),
                        (["--set", "operation.wobb=3klbf"], ["did you mean 'wob'"]),
                        (["--set", "string[9].od=3in"], ["no item 9"]),
                        (["--set", "noequals"], ["KEY=VALUE"])):
        r = runner.invoke(app, ["run", str(p), *args])
        assert r.exit_code == 2, (args, r.output)
        for w in words:
            assert w in r.stderr, (args, r.stderr)


# --- output folders ----------------------------------------------------------------------

def test_out_under_a_file_fails_before_any_work(tmp_path, monkeypatch):
    p = _write(tmp_path, FAMILY[0])
    blocker = tmp_path / "file"
    blocker.write_text("x")
    calls = []
    monkeypatch.setattr(model, "run", lambda *a, **k: calls.append(1))
    for out in (blocker, blocker / "sub"):
        for cmd in (["run", str(p), "--json"], ["broomstick", str(p)], ["aot", str(p)],
                    ["report", str(p)], ["survey", str(tmp_path / "none.csv")],
                    ["limits", str(p)],
                    ["optimize", str(p)], ["dynamic", str(p)]):
            r = runner.invoke(app, [*cmd, "--out", str(out)])
            assert r.exit_code == 2 and "--out" in r.stderr and r.stdout == "", (cmd, r.output)
    r = runner.invoke(app, ["example", "j-well", "--to", str(blocker / "x")])
    assert r.exit_code == 2 and "--to" in r.stderr
    assert not calls and blocker.read_text() == "x"


def test_out_unwritable_is_a_clean_error(tmp_path, monkeypatch):
    p = _write(tmp_path, FAMILY[0])

    def refuse(*a, **k):
        raise PermissionError(13, "Permission denied")
    monkeypatch.setattr(io.tempfile, "mkdtemp", refuse)
    r = runner.invoke(app, ["run", str(p), "--json", "--out", str(tmp_path / "o")])
    assert r.exit_code == 2 and "Permission denied" in r.stderr and r.stdout == ""


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_out_read_only_folder(tmp_path):
    p = _write(tmp_path, FAMILY[0])
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        r = runner.invoke(app, ["run", str(p), "--out", str(ro / "o")])
        assert r.exit_code == 2 and "permission denied" in r.stderr.lower()
    finally:
        ro.chmod(0o755)


def test_a_failure_mid_write_leaves_the_folder_as_it_was(tmp_path, monkeypatch):
    from aotdrag import plots
    p = _write(tmp_path, FAMILY[0])
    out = tmp_path / "o"
    r = runner.invoke(app, ["run", str(p), "--out", str(out)])
    assert r.exit_code == 0
    before = {f.name: f.read_bytes() for f in out.iterdir()}
    real = plots.save
    n = []

    def breaks(fig, stem, *a, **k):
        n.append(stem)
        if len(n) == 2:
            raise OSError(28, "No space left on device")
        return real(fig, stem, *a, **k)
    monkeypatch.setattr(plots, "save", breaks)
    with pytest.raises(OSError):
        runner.invoke(app, ["run", str(p), "--set", "fluid.density=1.5 sg", "--out",
                            str(out)], catch_exceptions=False)
    assert {f.name: f.read_bytes() for f in out.iterdir()} == before
    assert not [f for f in tmp_path.iterdir() if f.name.startswith(".aotdrag-tmp")]
    new = tmp_path / "fresh"
    n.clear()
    with pytest.raises(OSError):
        runner.invoke(app, ["run", str(p), "--out", str(new)], catch_exceptions=False)
    assert not new.exists()


def test_rerun_clears_its_own_outputs_and_nothing_else(tmp_path):
    text = FAMILY[1].replace("operation: {", "operation: {pumps: on, ")   # the AOT acts
    with_aot = _write(tmp_path, text, "a.yaml")
    no_aot = _write(tmp_path, load_text_without_aot(text), "b.yaml")
    out = tmp_path / "o"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    (out / "aot_friction.png.bak").write_text("mine too")
    assert runner.invoke(app, ["run", str(with_aot), "--out", str(out)]).exit_code == 0
    assert (out / "aot_friction.png").is_file()
    csv = tmp_path / "s.csv"
    csv.write_text("md,inc,azi\n0,0,0\n1000,10,0\n")
    assert runner.invoke(app, ["survey", str(csv), "--out", str(out)]).exit_code == 0
    r = runner.invoke(app, ["run", str(no_aot), "--out", str(out)])
    assert r.exit_code == 0, r.output
    names = {f.name for f in out.iterdir()}
    assert not {"aot_friction.png", "aot_friction.svg", "profile_without_aot.csv"} & names
    assert {"notes.txt", "aot_friction.png.bak", "result.json", "profile.csv"} <= names
    # the survey command's trajectory.* was rewritten by run: now run's, still there
    assert {"trajectory.png", "trajectory.svg"} <= names
    assert (out / "notes.txt").read_text() == "mine"


def load_text_without_aot(text):
    lines = [line for line in text.splitlines()
             if "name: AOT" not in line]
    return "\n".join(lines) + "\n"


def test_outputs_are_0644_under_umask_022_and_follow_the_umask(tmp_path):
    p = _write(tmp_path, FAMILY[0])
    old = os.umask(0o022)
    try:
        r = runner.invoke(app, ["run", str(p), "--out", str(tmp_path / "o")])
        assert r.exit_code == 0
        modes = {f.name: stat.S_IMODE(f.stat().st_mode) for f in (tmp_path / "o").iterdir()}
        assert set(modes.values()) == {0o644}, modes
        assert stat.S_IMODE((tmp_path / "o").stat().st_mode) == 0o755
        os.umask(0o027)
        f = io.write_text(tmp_path / "x.txt", "x")
        assert stat.S_IMODE(f.stat().st_mode) == 0o640
    finally:
        os.umask(old)


def test_one_json_sanitiser():
    from aotdrag.study import fit
    obj = {"a": np.float64("inf"), "b": [np.nan, np.int64(3), (1.5, -np.inf)],
           "c": np.array([1.0, np.nan]), 4: np.bool_(True), "d": {"e": float("nan")}}
    out = io.jsonable(obj)
    assert out == {"a": None, "b": [None, 3, [1.5, None]], "c": [1.0, None], "4": True,
                   "d": {"e": None}}
    assert model.jsonable is io.jsonable and fit.jsonable is io.jsonable
    assert io.dumps(obj) == io.dumps(out)
    d = aotdrag.run(load_case(FAMILY[1])).to_dict()
    assert io.jsonable(d) == d   # already clean: nothing left to sanitise


# --- Jensen: vibration can raise the mean friction (docs/aot.md) --------------------------

def test_vibration_raises_mean_friction_without_reversal_when_mu_s_exceeds_mu_d():
    """Without reversal (A <= V) the mean of the convex exp(-|v|/v0) over the vibration
    exceeds its value at the mean speed: mu_bar = mu_d + (mu_s - mu_d) e^{-V/v0} I0(A/v0)
    >= mu(V) (Jensen; I0 >= 1), most at A = V; with reversal the sign part,
    (2/pi) arcsin(V/A), wins and mu_bar drops below mu(V). With mu_s = mu_d it never rises."""
    from scipy.special import i0

    from aotdrag.friction import averaged, coefficient
    rnd = np.random.default_rng(14)
    for _ in range(200):
        mu_d = rnd.uniform(0.05, 0.4)
        mu_s = mu_d * rnd.uniform(1.05, 1.6)
        v0, speed = rnd.uniform(0.002, 0.1), rnd.uniform(0.002, 0.5)
        a = speed * rnd.uniform(0.05, 1.0)
        mu_v = float(coefficient(speed, mu_s, mu_d, v0))
        bar = float(averaged(speed, a, mu_s, mu_d, v0))
        # independent quadrature of Eq. 5 over one period
        theta = np.linspace(0, 2 * np.pi, 20001)[:-1]
        quad = float(np.mean(coefficient(speed + a * np.sin(theta), mu_s, mu_d, v0)))
        closed = mu_d + (mu_s - mu_d) * math.exp(-speed / v0) * i0(a / v0)
        assert bar == pytest.approx(quad, rel=1e-6) and bar == pytest.approx(closed, rel=1e-9)
        assert bar >= mu_v - 1e-15
        assert float(averaged(speed, a, mu_d, mu_d, v0)) == pytest.approx(mu_d, rel=1e-12)
        # reversal: well past A = V the vibration lowers the mean friction
        assert float(averaged(speed, 3 * speed, mu_s, mu_d, v0)) < mu_v
        assert float(averaged(speed, 3 * speed, mu_d, mu_d, v0)) < mu_d


def test_optimize_positions_below_the_bit_or_above_the_table_are_refused(tmp_path):
    for text in FAMILY[1:]:
        p = _write(tmp_path, text)
        for args, opt in ((["--from", "-10 m"], "--from"), (["--to", "99999 m"], "--to")):
            r = runner.invoke(app, ["optimize", str(p), *args])
            assert r.exit_code == 2 and f"'{opt}'" in r.stderr and "outside" in r.stderr


def test_nested_and_generator_keys_are_named_precisely(tmp_path):
    text = FAMILY[0]
    line = _line(text, "friction: 0.30}")
    for new, field, words in (
            ("friction: {static: 0.3}}", "wellbore[1].friction.dynamic", ["missing"]),
            ("friction: {static: 0.3, dynamic: yes}}", "wellbore[1].friction.dynamic",
             ["got true"]),
            ("friction: {static: 0.3, dynamc: 0.2}}", "wellbore[1].friction.dynamc",
             ["did you mean 'dynamic'"]),
            ("friction: true}", "wellbore[1].friction", ["got true"])):
        _expect(tmp_path, text.replace("friction: 0.30}", new), field, line, words)
    _expect(tmp_path, text.replace("kop: 500 m", "kopp: 500 m"),
            "trajectory.generator.kopp", _line(text, "kop: 500 m"), ["did you mean 'kop'"])


# --- issue 23: numbers as engineers write them, physical ranges, the budget ---------------

@pytest.mark.parametrize("text", FAMILY)
def test_feet_inches_and_thousands_in_a_case_mean_the_clean_spelling(text):
    """``295'`` and ``6.5"`` in a case file are feet and inches (they were read as metres),
    ``15 000 lbf`` is 15000 lbf (it was 0): the answers equal the clean spelling's."""
    k = text.index("- {name:", text.index("string:")) + 1
    k = text.index("- {name:", k)     # the second component: collars or stabiliser
    line_end = text.index("\n", k)
    row = text[k:line_end]
    od = re.search(r"od: ([\d.]+) in", row).group(1)
    length = re.search(r"length: ([\d.]+) m", row).group(1)
    feet = float(length) / 0.3048
    marked = row.replace(f"od: {od} in", f'od: {od}"').replace(
        f"length: {length} m", f"length: {feet:.6f}'")
    clean = row.replace(f"length: {length} m", f"length: {feet:.6f} ft")
    a = load_case(text[:k] + marked + text[line_end:])
    b = load_case(text[:k] + clean + text[line_end:])
    assert a.string.components[1].od == b.string.components[1].od == float(od) * 0.0254
    assert a.string.components[1].length == pytest.approx(b.string.components[1].length,
                                                          rel=1e-15)
    for spelled in ("15 000 lbf", "15,000 lbf", "15\u2009000 lbf"):
        c = load_case(text, overrides={"operation.wob": spelled,
                                       "operation.mode": "slide"})
        assert c.operation.wob == pytest.approx(15000 * 4.4482216152605, rel=1e-12)
    assert model.run(a).hookload == pytest.approx(model.run(b).hookload, rel=1e-12)


def test_set_list_and_decimal_comma_name_the_field(tmp_path):
    p = _write(tmp_path, FAMILY[0])
    r = runner.invoke(app, ["run", str(p), "--json", "--set", "wellbore[1].friction=0.3,0.2"])
    assert r.exit_code == 2 and r.stdout == "" and "Traceback" not in r.output
    assert "wellbore[1].friction" in r.stderr and "list" in r.stderr
    comma = runner.invoke(app, ["run", str(p), "--json", "--set",
                                "wellbore[1].friction=0,25"])
    point = runner.invoke(app, ["run", str(p), "--json", "--set",
                                "wellbore[1].friction=0.25"])
    assert comma.exit_code == point.exit_code == 0
    assert comma.stdout == point.stdout
    r = runner.invoke(app, ["run", str(p), "--set", "wellbore[1].friction=1,234"])
    assert r.exit_code == 2 and "ambiguous" in r.stderr


def _with_aot(text, force="20 klbf", frequency="15 Hz"):
    """FAMILY[0] (j-well, no AOT) with an AOT above the collars; its line."""
    k = text.index("- {name: HWDP")
    tool = (f"- {{name: AOT, length: 3.4 m, od: 5 in, id: 2 in, linear_mass: 80 kg/m, "
            f"aot: {{force: {force}, frequency: {frequency}}}}}\n  ")
    return text[:k] + tool + text[k:], text[:k].count("\n") + 1


@pytest.mark.parametrize("value,severity,words", [
    ("1e6 Hz", "error", ["outside 0.1-1000 Hz"]), ("2 kHz", "error", ["3-50 Hz"]),
    ("0.05 Hz", "error", ["rpm"]), ("15 rpm", "warning", ["0.25 Hz"]),
    ("300 Hz", "warning", ["1-100 Hz"]), ("15 Hz", None, []),
])
def test_aot_frequency_range(tmp_path, value, severity, words):
    t, line = _with_aot(FAMILY[0], frequency=value)
    if severity == "error":
        _expect(tmp_path, t, "string[2].aot.frequency", line, words)
        return
    codes = [w["code"] for w in load_case(t).warnings]
    assert codes == (["aot_frequency"] if severity else [])
    if severity:
        w = next(w for w in load_case(t).warnings if w["code"] == "aot_frequency")
        assert all(x in w["message"] for x in words)


def test_aot_force_range(tmp_path):
    t, line = _with_aot(FAMILY[0], force="2000 klbf")
    _expect(tmp_path, t, "string[2].aot.force", line, ["5 MN"])
    t, _ = _with_aot(FAMILY[0], force="200 lbf")
    assert [w["code"] for w in load_case(t).warnings] == ["aot_force"]


def test_element_length_range(tmp_path):
    text = FAMILY[0]
    line = _line(text, "element_length")
    for bad, words in (("0.5 mm", ["below 1 mm"]), ("5 km", ["longer than the string"])):
        _expect(tmp_path, text.replace("element_length: 1 m", f"element_length: {bad}"),
                "model.element_length", line, words)
    for ok, n in (("5 cm", "58,000 elements"), ("500 m", "about 6 elements")):
        w = load_case(text.replace("element_length: 1 m", f"element_length: {ok}")).warnings
        assert [x["code"] for x in w] == ["element_length"] and n in w[0]["message"]


def test_dogleg_warning_and_impossible_bends(tmp_path):
    text = FAMILY[0]
    line = _line(text, "build_rate")
    hard = re.sub(r"build_rate: [^,}]+", "build_rate: 100 deg/30m", text)
    w = [x for x in load_case(hard).warnings if x["code"] == "dogleg"]
    assert len(w) == 1 and "100.0 deg/30m" in w[0]["message"] and w[0]["md_m"] == 510.0
    # 8 in collars through 100 deg/30m: E (OD/2) kappa = 210e9 * 0.1016 * 0.0582 > 1034 MPa
    collars = hard.replace("od: 6.5 in, id: 2.8125 in", "od: 8 in, id: 2.8125 in")
    _expect(tmp_path, collars, "trajectory.generator.build_rate", line,
            ["drill collars", "beyond the yield"])
    # no well turns in 5 m: the generator refuses, and a bare number is rad/m
    for bad in ("400 deg/30m", "3"):
        _expect(tmp_path, re.sub(r"build_rate: [^,}]+", f"build_rate: {bad}", text),
                "trajectory.generator.build_rate", line, ["no drill string turns"])
    assert not [x for x in load_case(text).warnings if x["code"] == "dogleg"]


def test_budget_refuses_what_cannot_finish_and_force_goes_ahead(tmp_path, monkeypatch):
    from aotdrag import budget
    case = load_case(_with_aot(FAMILY[0])[0])
    # the estimate counts what drives the cost: exact element count, grid ~ frequency
    assert budget.mesh_elements(case, 0.5) == sum(
        math.ceil(x / 0.5) for x in case.string.lengths(case.operation.bit_depth) if x > 0)
    e15 = budget.run_estimate(case)
    import dataclasses
    faster = case.replace(string=dataclasses.replace(case.string, components=tuple(
        c if c.aot is None else dataclasses.replace(c, aot=dataclasses.replace(
            c.aot, frequency=150.0)) for c in case.string.components)))
    e150 = budget.run_estimate(faster)
    n = budget.mesh_elements(case) * budget.MESH_BYTES
    assert (e150.memory - n) == pytest.approx(10 * (e15.memory - n), rel=1e-9)
    d1 = budget.dynamic_estimate(case, 0.001)
    d4 = budget.dynamic_estimate(case, 0.004)
    assert (d1.seconds - e15.seconds) == pytest.approx(16 * (d4.seconds - e15.seconds))
    with pytest.raises(InputError) as exc:
        budget.check(d1, field="--element-length")
    assert "--force" in exc.value.message and "AOTDRAG_FORCE" in exc.value.message
    assert budget.check(d1, force=True) is d1
    monkeypatch.setenv("AOTDRAG_FORCE", "1")
    assert budget.check(d1) is d1
    monkeypatch.delenv("AOTDRAG_FORCE")
    p = _write(tmp_path, _with_aot(FAMILY[0])[0])
    r = runner.invoke(app, ["dynamic", str(p), "--element-length", "1 mm", "--json"])
    assert r.exit_code == 2 and r.stdout == "" and "'--element-length'" in r.stderr
    assert "at least" in r.stderr and "--force" in r.stderr
    # too much memory for the machine: refused before any meshing
    monkeypatch.setattr(budget, "machine_memory", lambda: 1e6)
    r = runner.invoke(app, ["run", str(p), "--json"])
    assert r.exit_code == 2 and "of memory" in r.stderr
    assert runner.invoke(app, ["run", str(p), "--json", "--force"]).exit_code == 0


def test_run_says_its_aot_model(tmp_path):
    p = _write(tmp_path, _with_aot(FAMILY[0])[0])
    for setting, expected in (
            ([], {"kind": "hybrid", "harmonics": 3, "eta": 0.05}),
            (["--set", "aot_model={kind: harmonic, harmonics: 1}"],
             {"kind": "harmonic", "harmonics": 1, "eta": 0.05}),
            (["--set", "aot_model=averaged"], {"kind": "averaged", "profile": "linear",
                                               "cut": "balance", "constants": "shipped"}),
            (["--set", "aot_model={kind: uniform, factor: 0.6}"],
             {"kind": "uniform", "factor": 0.6})):
        r = runner.invoke(app, ["run", str(p), "--json", *setting])
        assert r.exit_code == 0, r.output
        import json
        assert json.loads(r.stdout)["aot_model"] == expected
        human = runner.invoke(app, ["run", str(p), *setting])
        assert f"AOT model: {expected['kind']}" in human.stdout


def test_survey_writes_only_with_out(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    csv = tmp_path / "s.csv"
    csv.write_text("md [m],inc [deg],azi [deg]\n0,0,0\n500,0,0\n1000,30,0\n")
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "trajectory.png").write_bytes(b"mine")
    r = runner.invoke(app, ["survey", str(csv)])
    assert r.exit_code == 0 and "TVD" in r.stdout and "written" not in r.stdout
    assert (tmp_path / "out" / "trajectory.png").read_bytes() == b"mine"
    assert sorted(p.name for p in tmp_path.rglob("*")) == ["out", "s.csv", "trajectory.png"]
