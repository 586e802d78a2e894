"""The largest WOB, weight transfer and reach: bracketed on the model itself, agreeing with
``aotdrag run`` at the limit, at the closed forms of straight holes, ordered with and
without the AOT, on families of generated laterals."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from test_limits_wells import family, lateral, lateral_text
from test_warnings import G, straight_case
from typer.testing import CliRunner

import aotdrag
from aotdrag.analysis import limits as L
from aotdrag.cli import app
from aotdrag.tnd import checks


def broken(res, criterion, floor=0.0):
    """The criterion read off an ``aotdrag.run`` result, independently of the margins."""
    codes = {w.code for w in res.warnings}
    hook = res.hookload <= floor
    if criterion == "helical":
        return "helical_buckling" in codes or hook
    if criterion == "sinusoidal":
        return bool(codes & {"helical_buckling", "sinusoidal_buckling"}) or hook
    return hook


# --- the root finder ------------------------------------------------------------------------

@pytest.mark.parametrize("fn,root", [
    (lambda x: x ** 3 - 2.0, 2 ** (1 / 3)), (lambda x: math.exp(x) - 3.0, math.log(3.0)),
    (lambda x: 1.0 if x >= 0.7371 else -1.0, 0.7371),          # a jump
    (lambda x: math.inf if x >= 1.25 else x - 5.0, 1.25)])     # lock-up: no solution
def test_first_break_brackets_smooth_roots_and_jumps(fn, root):
    lo, hi, m_lo, m_hi, n = L.first_break(fn, 0.0, 2.0, 1e-8)
    assert lo <= root <= hi and hi - lo <= 1e-8
    assert m_lo < 0 <= m_hi
    assert n <= 60      # bisection alone would need 28 for the jumps


# --- closed forms -----------------------------------------------------------------------------

@pytest.mark.parametrize("inc,mu,length", [(30.0, 0.3, 2000.0), (60.0, 0.25, 3000.0),
                                           (80.0, 0.15, 4000.0)])
def test_hookload_limit_at_the_straight_hole_closed_form(inc, mu, length):
    """Straight inclined hole, sliding: f_n = w sin i everywhere, so the hookload is
    w L (cos i − μ sin i) − WOB and reaches 0 at WOB = w L (cos i − μ sin i)."""
    mass = 32.6
    c = straight_case(inc, length, 5.0, 4.276, mass, 8.5, 0.0, "slide", mu)
    i = math.radians(inc)
    closed = mass * G * length * (math.cos(i) - mu * math.sin(i))
    lim = L.max_wob(c, "hookload", tol=10.0)
    assert lim.limited_by == "hookload"
    lo, hi = lim.bracket_N
    assert lo <= closed + 1e-6 * closed and closed <= hi + 1e-6 * closed
    assert hi - lo <= 10.0 and lim.wob_N == hi
    assert aotdrag.run(c.replace(operation={"wob": hi})).hookload <= 0
    assert aotdrag.run(c.replace(operation={"wob": lo})).hookload > 0


@pytest.mark.parametrize("inc", [45.0, 70.0])
def test_helical_limit_at_chen_in_a_frictionless_hole(inc):
    """No friction, straight hole: the compression is largest at the bit and equals the
    WOB less the weight of half an element above the bit (the check uses the element's
    mean tension), so the largest WOB is Chen's F_h = 2√2 √(EI w sin i / r) plus
    w cos i h/2 (tol 50 N)."""
    inch = 0.0254
    od, id_, mass, hole_in = 5.0, 4.276, 32.6, 8.5
    ei = 210e9 * math.pi / 64 * ((od * inch) ** 4 - (id_ * inch) ** 4)
    r = 0.5 * (hole_in - od) * inch
    f_h = 2 * math.sqrt(2) * math.sqrt(ei * mass * G * math.sin(math.radians(inc)) / r)
    c = straight_case(inc, 3000.0, od, id_, mass, hole_in, 0.0, "slide", 0.0)
    lim = L.max_wob(c, "helical", tol=50.0)
    assert lim.limited_by == "helical"
    expect = f_h + mass * G * math.cos(math.radians(inc)) * 1.0     # h = 2 m
    assert lim.bracket_N[0] <= expect <= lim.bracket_N[1] + 1e-6
    assert lim.md_m == pytest.approx(2999.0)      # the bit element


# --- on the model, families ---------------------------------------------------------------

@pytest.mark.parametrize("kw", family(5))
@pytest.mark.parametrize("criterion", ["helical", "hookload"])
def test_max_wob_agrees_with_run_and_aot_raises_it(kw, criterion):
    """On generated laterals with and without the agitator: at the limit ``aotdrag.run``
    shows the criterion met, one tolerance below not; the AOT never lowers the limit."""
    c = lateral(**kw)
    got = {}
    for name, cc in (("with", c), ("without", c.without_aots())):
        lim = L.max_wob(cc, criterion, tol=200.0)
        assert lim.wob_N is not None
        at = aotdrag.run(cc.replace(operation={"wob": lim.wob_N}))
        assert broken(at, criterion)
        if lim.bracket_N is not None:
            lo, hi = lim.bracket_N
            assert hi - lo <= 200.0 and hi == lim.wob_N
            assert not broken(aotdrag.run(cc.replace(operation={"wob": lo})), criterion)
        else:
            assert lim.wob_N == 0.0       # met already without WOB
        got[name] = lim.wob_N
    assert got["with"] >= got["without"] - 200.0


def test_max_wob_with_the_default_aot_model():
    """The root finder driving the default (frequency-domain) AOT model: at the limit
    ``aotdrag.run`` shows the hookload criterion met, one tolerance below not, and the AOT
    raises the limit."""
    c = lateral(total_md=4500.0, hole="6.125", aot_from_bit=600.0, element=2.0,
                aot_model="harmonic")
    assert c.aot_model == "harmonic"
    tol = 2e3
    lim = L.max_wob(c, "hookload", tol=tol)
    without = L.max_wob(c.without_aots(), "hookload", tol=tol)
    assert lim.limited_by == "hookload" and lim.wob_N > without.wob_N + 2 * tol
    lo, hi = lim.bracket_N
    assert aotdrag.run(c.replace(operation={"wob": hi})).hookload <= 0
    assert aotdrag.run(c.replace(operation={"wob": lo})).hookload > 0


@pytest.mark.parametrize("kw", family(4))
def test_weight_transfer_is_monotone_and_aot_holds_more_weight(kw):
    """Slide: the hookload falls as WOB rises, by at least the WOB added (the weight-transfer
    efficiency −dW/dH is at most 1: in a build the compression presses the pipe on the
    low side and friction takes its share), and with the agitator on the string hangs
    heavier on the hook at every WOB (less friction to push through)."""
    c = lateral(**kw)
    wt = L.weight_transfer(c, np.linspace(0.0, 200e3, 9))
    for h in (wt.hookload_N, wt.hookload_without_aot_N):
        dh = np.diff(h)
        assert np.all(dh < 0)
        efficiency = -np.diff(wt.wob_N) / dh
        assert np.all((efficiency > 0) & (efficiency <= 1 + 1e-9))
    assert np.all(wt.hookload_N > wt.hookload_without_aot_N)
    rows = wt.to_dict()
    assert set(rows[0]) == {"wob_N", "hookload_N", "hookload_without_aot_N", "model_run"}


def test_reach_is_where_the_limit_profile_crosses_the_wob():
    """The reach at a WOB (hookload criterion) is the depth where the largest WOB against
    bit depth falls to that WOB: at the reach run delivers it with a hookload ≥ 0, a
    metre deeper not; with the AOT the reach is deeper."""
    c = lateral(total_md=6500.0, kop=1500.0, hole="8.5")
    wob = 90e3
    r = L.reach(c, wob, "hookload")
    assert r.depth_without_aot_m is not None and not r.at_td_without_aot
    assert r.at_td or r.depth_m > r.depth_without_aot_m
    base = c.without_aots().replace(operation={"wob": wob})
    assert aotdrag.run(base, bit_depth=r.depth_without_aot_m).hookload > 0
    assert aotdrag.run(base, bit_depth=r.depth_without_aot_m + r.tolerance_m).hookload <= 0
    prof = L.limit_profile(c, [r.depth_without_aot_m - 300, r.depth_without_aot_m + 150],
                           "hookload")
    assert prof.max_wob_without_aot_N[0] > wob > prof.max_wob_without_aot_N[1]
    assert np.all(prof.max_wob_N >= prof.max_wob_without_aot_N)


def test_lockup_criterion_is_the_slack_off_end():
    """Soft string (no buckling friction): more slack-off always gives more WOB, so the
    lock-up criterion is met where the hookload is gone, next to the hookload limit."""
    c = lateral(total_md=4500.0, hole="6.125", aot_active=False)
    a = L.max_wob(c, "lockup", tol=100.0)
    b = L.max_wob(c, "hookload", tol=100.0)
    assert abs(a.wob_N - b.wob_N) <= 1.5e3


def test_cli_limits_json_contract(tmp_path):
    p = tmp_path / "lat.yaml"
    p.write_text(lateral_text(total_md=4500.0, hole="6.125",
                              limits="limits: {criterion: hookload}"))
    r = CliRunner().invoke(app, ["limits", str(p), "--json", "--out", str(tmp_path / "o"),
                                 "--depths", "3000,4500 m"])
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)
    assert d["criterion"] == "hookload" and d["md_m"] == 0.0
    assert d["max_wob_N"] > d["max_wob_without_aot_N"] > 0
    wt = d["weight_transfer"]
    assert wt[0]["wob_N"] == 0 and wt[-1]["wob_N"] == pytest.approx(d["max_wob_N"])
    for row in wt:
        assert set(row) >= {"wob_N", "hookload_N", "hookload_without_aot_N"}
    assert (tmp_path / "o" / "weight_transfer.png").is_file()
    assert (tmp_path / "o" / "limit_vs_depth.csv").is_file()
    # the same WOB through `aotdrag run`
    c = aotdrag.load_case(p)
    at = aotdrag.run(c.replace(operation={"wob": d["max_wob_N"]}))
    assert at.hookload <= 0 < aotdrag.run(c.replace(operation={
        "wob": d["max_wob_N"] - d["tolerance_N"]})).hookload
    bad = CliRunner().invoke(app, ["limits", str(p), "--criterion", "wobble"])
    assert bad.exit_code == 2 and "criterion" in bad.output
    bad = CliRunner().invoke(app, ["limits", str(p), "--mode", "trip_in"])
    assert bad.exit_code == 2


def test_criteria_registry_matches_the_contract():
    assert checks.CRITERIA == ("helical", "sinusoidal", "lockup", "hookload")


@pytest.mark.parametrize("kw", family(3))
def test_rotary_drilling_transfers_more_weight_than_sliding(kw):
    """Rotating, the friction force splits along the slip velocity and its axial part is
    small (ROP ≪ ω r), so the same slack-off puts more weight on the bit: the hookload
    limit rotating exceeds the one sliding, and agrees with ``aotdrag run`` there."""
    c = lateral(**kw, aot_active=False)
    slide = L.max_wob(L.drilling_case(c, "slide"), "hookload")
    rot_case = L.drilling_case(c, "drill_rotating")
    rot = L.max_wob(rot_case, "hookload")
    assert rot.wob_N > slide.wob_N
    assert aotdrag.run(rot_case.replace(operation={"wob": rot.wob_N})).hookload <= 0
    assert aotdrag.run(rot_case.replace(operation={"wob": rot.bracket_N[0]})).hookload > 0
