"""The AOT placement optimiser keeps the string.

- ``place_tool`` (string surgery): total length conserved, mass changed only by the
  pipe the tool replaces against the pipe that fills its old place, every other component
  unchanged, round trip back to the original string.
- A case whose optimum is known: a straight horizontal string with uniform contact force,
  at rest (ROP = 0, μ_s = μ_d), where the AOT removes all the friction of its zone (μ̄ = 0,
  Eq. 5) — the objective is the friction removed, largest when the zone fits entirely
  inside the string; with two tools, when the zones do not overlap.
- Generated wells (``tests/well_family.py``, the cheap ones): no candidate changes the
  string's length, the best re-run by ``aotdrag.run`` gives the numbers reported and no
  lock-up or helical buckling, the constraints hold; candidates that break a limit are
  infeasible with the reason.
"""

import functools
import json
import math

import numpy as np
import pandas as pd
import pytest
from well_family import CHEAP, family

import aotdrag
from aotdrag import plots
from aotdrag.analysis import optimize as opt
from aotdrag.drillstring import place_tool, remove_tool, tool_position
from aotdrag.errors import InputError

MU, W = 0.25, 30 * 9.80665          # friction, weight per length (N/m, no buoyancy)
FORCE, FREQ = 20e3, 15.0
LAM = math.sqrt(210e9 / 7850) / (2 * math.pi * FREQ)
ZONE = 2 * math.sqrt((FORCE / (MU * W)) ** 2 - LAM ** 2)   # Eq. 9, wave regime: ≈ 533 m
NONE = opt.Constraints.none()
#: The horizontal string hangs nothing: it needs a push (lock-up) wherever the tool is; its
#: tests study the friction removed alone.
ANY = {"constraints": NONE, "limits": ()}


def _case(tmp_path, length, tool_from_bit=100.0, element=1.0):
    text = f"""
name: straight horizontal
trajectory:
  stations: {{units: [m, deg, deg], rows: [[0, 90, 0], [{length}, 90, 0]]}}
wellbore:
  - {{kind: open, bottom: {length} m, diameter: 0.2159, friction: {MU}}}
fluid: {{density: 0}}
string:
  - {{name: bit sub, length: 1 m, od: 0.127, id: 0.05, linear_mass: 30}}
  - {{name: DP below, length: {tool_from_bit - 2.0} m, od: 0.127, id: 0.1086,
     linear_mass: 30}}
  - {{name: AOT, length: 2 m, od: 0.127, id: 0.1086, linear_mass: 30,
     aot: {{force: {FORCE}, frequency: {FREQ} Hz}}}}
  - {{name: DP, length: to surface, od: 0.127, id: 0.1086, linear_mass: 30}}
operation: {{mode: slide, bit_depth: {length} m, wob: 2 kN, rop: 0}}
model: {{element_length: {element} m}}
# A zone cut by an end removes less friction with cut: truncate, so the optimum (the zone
# entirely inside the string) is known; with the default cut: balance a cut zone grows on
# the other side and the objective is flat wherever the string is long enough.
aot_model: {{kind: averaged, cut: truncate}}
"""
    p = tmp_path / "h.yaml"
    p.write_text(text)
    return aotdrag.load_case(p)


@functools.cache
def _texts(n):
    return tuple(text for _, text in family(n))


def _cheap(n=None):
    return [aotdrag.load_case(text) for text in _texts(len(CHEAP) if n is None else n)]


def _lengths(string, depth):
    return string.lengths(depth)


def _mass(string, depth):
    return float(np.dot(string.lengths(depth), [c.linear_mass for c in string.components]))


# --- place_tool --------------------------------------------------------------------------

def _hwdp_string(top=None):
    """BHA, HWDP, AOT, a fixed DP, a heavier DP to surface or ``top`` m long (no two
    neighbours alike)."""
    from aotdrag.drillstring import AotTool, Component, DrillString
    return DrillString((
        Component("bit", 0.3, 0.2159, 0.0, 100.0),
        Component("collars", 30.0, 0.165, 0.07, 137.0),
        Component("HWDP", 280.0, 0.127, 0.0762, 74.5, tool_joint_od=0.168),
        Component("AOT", 3.41, 0.124, 0.05, 78.6, aot=AotTool(89e3, 15.0)),
        Component("DP", 600.0, 0.127, 0.1086, 35.0, tool_joint_od=0.168),
        Component("DP heavy", top, 0.127, 0.1016, 42.0, tool_joint_od=0.168)))


def _same(a, b):
    """The same components in order, lengths to 1 nm (a sum and a difference may round)."""
    assert len(a.components) == len(b.components)
    for x, y in zip(a.components, b.components, strict=True):
        assert {**x.__dict__, "length": 0} == {**y.__dict__, "length": 0}
        assert (x.length is None) == (y.length is None)
        if x.length is not None:
            assert x.length == pytest.approx(y.length, abs=1e-9)


@pytest.mark.parametrize("top", [None, 2586.29])
def test_place_tool_keeps_length_order_and_properties_and_round_trips(top):
    depth = 3500.0
    s = _hwdp_string(top)
    t = s.aot_indices[0]
    tool = s.components[t]
    p0 = tool_position(s, t)
    total = _lengths(s, depth).sum()
    assert total == pytest.approx(depth, abs=1e-9)
    # inside the HWDP, the fixed DP, the DP to surface, next to the collars
    for p in (35.0, 120.0, p0 + 0.5, 900.0, 1700.0, 2500.0, depth - 10.0):
        moved = place_tool(s, t, p, bit_depth=depth)
        comps = moved.components
        k = moved.aot_indices[0]
        assert comps[k] == tool and tool_position(moved, k) == pytest.approx(p, abs=1e-9)
        # total length: exactly (to 1 nm), also of a string without a "to surface" pipe
        assert _lengths(moved, depth).sum() == pytest.approx(total, abs=1e-9)
        if top is not None:
            assert sum(c.length for c in comps) == pytest.approx(depth, abs=1e-9)
        # the components without the tool, pieces of one component joined, are the
        # original ones in order; only the replaced and the filling pipe change length
        names = [c.name for c in comps if c is not tool]
        assert list(dict.fromkeys(names)) == [c.name for c in s.components if c is not tool]
        for c in comps:
            orig = next(o for o in s.components if o.name == c.name)
            assert {**c.__dict__, "length": 0} == {**orig.__dict__, "length": 0}
        # mass: the pipe that fills the old place (the longer neighbour, the fixed DP)
        # against the pipe the tool replaces at the new place
        start = np.concatenate([[0.0], np.cumsum(_lengths(remove_tool(s, t), depth))])
        j = int(np.searchsorted(start, p, side="right")) - 1
        replaced = remove_tool(s, t).components[j]
        filler = s.components[t + 1]
        assert _mass(moved, depth) - _mass(s, depth) == pytest.approx(
            tool.length * (filler.linear_mass - replaced.linear_mass), abs=1e-6)
        # round trip: placed back, the original string
        _same(place_tool(moved, k, p0, bit_depth=depth), s)
    _same(place_tool(s, t, p0, bit_depth=depth), s)
    with pytest.raises(InputError, match="straddles"):
        place_tool(s, t, 30.3 + 280.0 + 600.0 + 3.41, bit_depth=depth)
    with pytest.raises(InputError, match="below the bit"):
        place_tool(s, t, 1.0, bit_depth=depth)
    with pytest.raises(InputError, match="surface"):
        place_tool(s, t, depth - 1.0, bit_depth=depth)


def test_the_issue_well_keeps_its_hwdp():
    """The old optimiser lengthened the pipe below the tool (3,176 m of drill pipe became
    HWDP): every candidate now keeps the HWDP and the drill pipe to within the tool's
    length, and the case's weight to within L_tool × the heaviest pipe difference."""
    s = _hwdp_string()
    case = _cheap(1)[0].replace(string=s, aot_model="averaged", aot_options={})
    depth = case.operation.bit_depth
    o = opt.optimize_position(case, objective="hookload", n=6, constraints=opt.Constraints(
        min_above_bit=50.0, max_above_bit=depth - 100.0, min_inclination=None))
    tool = s.components[s.aot_indices[0]]
    for p in o.frame["position_m"]:
        placed = opt.place(case, [p])
        for name in ("HWDP", "DP", "DP heavy"):
            got = sum(x for c, x in zip(placed.string.components,
                                        _lengths(placed.string, depth), strict=True)
                      if c.name == name)
            want = sum(x for c, x in zip(s.components, _lengths(s, depth), strict=True)
                       if c.name == name)
            assert abs(got - want) <= tool.length + 1e-9, name
        assert _lengths(placed.string, depth).sum() == pytest.approx(depth, abs=1e-9)
    assert o.check["matches"] and o.frame["position_m"].max() > 900.0


# --- a case with a known optimum ---------------------------------------------------------

def test_place_keeps_total_length_and_position(tmp_path):
    case = _case(tmp_path, 900.0)
    lo, hi = opt.free_range(case)
    assert lo == pytest.approx(1.0) and hi == pytest.approx(900.0 - 1.0 - 1.0)
    for p in (2.0, 350.0, hi):
        r = aotdrag.run(opt.place(case, [p]))
        assert r.mesh.md[-1] == 900.0 and r.mesh.md[0] == 0.0
        assert r.aot[0].md_m == pytest.approx(900.0 - p, abs=1e-9)
    r = aotdrag.run(opt.place(case, [300.0, 700.0]))
    assert [a.md_m for a in r.aot] == pytest.approx([600.0, 200.0])
    with pytest.raises(InputError, match="overlaps the AOT"):
        opt.place(case, [300.0, 301.0])
    # a position across the bit sub's top moves up to just above it
    assert opt.fit_position(remove_tool(case.string, 2), 1.5, 2.0) == pytest.approx(2.0)


def test_one_tool_optimum_zone_inside_string(tmp_path):
    length, step = 900.0, 20.0
    case = _case(tmp_path, length)
    _, hi = opt.free_range(case)
    positions = np.arange(2.0, hi + 1e-9, step)
    calls = []
    o = opt.optimize_position(case, positions, objective="hookload", **ANY,
                              progress=lambda k, n: calls.append((k, n)))
    assert calls[-1] == (len(positions), len(positions)) and o.screen is None
    best = o.best["position_m"]
    assert ZONE / 2 - step <= best <= length - ZONE / 2 + step
    # the friction removed is the whole zone's (whole 1 m elements inside it)
    gain = o.best["objective"] - o.baseline
    assert gain == pytest.approx(MU * W * ZONE, abs=2 * MU * W)
    assert o.best["aot_length_m"] == pytest.approx(ZONE, rel=1e-9)
    f = o.frame.set_index("position_m")
    assert f.loc[positions[0], "objective"] < o.best["objective"] - 0.3 * gain
    assert f.loc[positions[-1], "objective"] < o.best["objective"] - 0.3 * gain
    # the WOB objective (root finding for the WOB at the case's hookload) agrees:
    # on a straight horizontal string WOB = −H − μ w L_string + friction removed.
    ow = opt.optimize_position(case, positions[::3], objective="wob", **ANY)
    assert ZONE / 2 - 3 * step <= ow.best["position_m"] <= length - ZONE / 2 + 3 * step
    assert ow.best["hookload_N"] == pytest.approx(ow.target_hookload, abs=5.0)
    assert ow.best["objective"] - ow.as_given == pytest.approx(
        o.best["objective"] - o.as_given, abs=3 * MU * W + 5.0)
    # the best case, run again, gives what the optimiser reported
    again = aotdrag.run(ow.best_case)
    assert (again.hookload, again.wob) == (ow.best["hookload_N"], ow.best["wob_N"])
    assert ow.check["matches"]
    assert plots.optimize(o).axes[0].lines


def test_two_tools_optimum_separates_zones(tmp_path):
    length, step = 1300.0, 50.0
    case = _case(tmp_path, length, element=2.0)
    grid = np.arange(2.0, length - 2.0, step)
    o = opt.optimize_position(case, grid, objective="hookload", positions2=grid, **ANY)
    p1, p2 = o.best["position_m"], o.best["position2_m"]
    assert p2 - p1 >= ZONE - step                       # zones do not overlap
    assert p1 >= ZONE / 2 - step and p2 <= length - ZONE / 2 + step   # both inside
    gain = o.best["objective"] - o.baseline
    assert gain == pytest.approx(2 * MU * W * ZONE, abs=4 * 2 * MU * W)
    f = o.frame[o.frame["feasible"]]
    close = f[(f["position2_m"] - f["position_m"]) < ZONE / 2]
    assert (close["objective"] < o.best["objective"] - 0.2 * gain).all()
    plots.optimize(o)


def test_force_grid_and_bad_objective(tmp_path):
    case = _case(tmp_path, 900.0)
    o = opt.optimize_position(case, [450.0], objective="buckled_length",
                              forces=[5e3, 20e3], frequencies=[10.0, 15.0], **ANY)
    assert len(o.frame) == 4 and o.sense == "min"
    with pytest.raises(InputError, match="objective"):
        opt.optimize_position(case, [450.0], objective="speed")
    with pytest.raises(InputError, match="no AOT"):
        opt.optimize_position(case.replace(string=aotdrag.drillstring.DrillString(tuple(
            c.__class__(**{**c.__dict__, "aot": None}) for c in case.string.components))))


def test_constraint_moves_the_optimum_to_its_bound_and_says_so(tmp_path):
    """A minimum distance from the bit above the known optimum puts the best at that
    bound, and the explanation names the constraint; the default constraints are said."""
    length, step = 900.0, 20.0
    case = _case(tmp_path, length)
    positions = np.arange(2.0, length - 2.0, step)
    free = opt.optimize_position(case, positions, objective="hookload", **ANY)
    assert "plateau" in free.why or "inside" in free.why
    bound = length - ZONE / 2 + 3 * step            # above every unconstrained optimum
    k = opt.Constraints(min_above_bit=bound, max_above_bit=None, min_inclination=None)
    o = opt.optimize_position(case, positions, objective="hookload", constraints=k,
                              limits=())
    feasible = o.frame[o.frame["feasible"]]
    assert feasible["position_m"].min() >= bound - 1e-9
    assert o.best["position_m"] == pytest.approx(feasible["position_m"].min())
    assert o.best["objective"] < free.best["objective"]
    assert "lowest allowed" in o.why and f"closer than {bound:.0f} m" in o.why
    assert (o.frame.loc[o.frame["position_m"] < bound, "excluded_by"].str.contains(
        "closer")).all()
    d = opt.Constraints().in_force(case)
    assert (d["min_above_bit_m"], d["max_above_bit_m"]) == (150.0, 1200.0)
    assert d["min_inclination_deg"] == pytest.approx(30.0) and d["out_of_bha"]
    assert {"lockup", "helical_buckling", "not_converged"} <= set(d["limits"])


# --- generated wells ---------------------------------------------------------------------

def test_family_wells_keep_the_string_respect_constraints_and_check_out():
    """On the cheap generated wells (default AOT model: screened with the paper's, the
    best re-run with the case's): no candidate changes the total string length; every
    feasible candidate run again with its model has no lock-up or helical buckling; the
    best is inside the default constraints, and ``aotdrag.run`` on the best case gives
    the hookload and WOB the optimiser reports."""
    for case in _cheap():
        depth = case.operation.bit_depth
        mass = _mass(case.string, depth)
        o = opt.optimize_position(case, objective="hookload", n=7, rerun=2)
        assert o.screen is not None and o.aot_model == case.aot_model == "hybrid"
        assert (o.frame["model"] == "hybrid").sum() >= 2
        bha = opt.bha_length(case)
        for row in o.frame.to_dict("records"):
            placed = opt.place(case, [row["position_m"]])
            # the same length, and the same mass: the pipe below and above the tool is
            # the same pipe, the tool only changes place
            assert _lengths(placed.string, depth).sum() == pytest.approx(depth, abs=1e-9)
            assert _mass(placed.string, depth) == pytest.approx(mass, abs=1e-6)
            r = aotdrag.run(placed if row["model"] == "hybrid" else opt.screen_case(placed))
            assert r.mesh.md[-1] == depth and r.mesh.md[0] == 0.0
            codes = {w.code for w in r.warnings}
            if row["feasible"]:
                assert not codes & {"lockup", "helical_buckling", "not_converged"}
                assert r.hookload == row["hookload_N"]
            elif pd.isna(row["excluded_by"]):
                assert codes & opt.limit_codes()
        best = o.best
        assert best["model"] == "hybrid"
        assert 150.0 <= best["position_m"] <= 1200.0 and best["position_m"] - 1.5 >= bha
        assert best["inclination_deg"] >= 30.0 - 1e-9
        again = aotdrag.run(opt.place(case, [best["position_m"]]))
        assert (again.hookload, again.wob) == (best["hookload_N"], best["wob_N"])
        assert not {w.code for w in again.warnings} & {"lockup", "helical_buckling"}


def test_a_candidate_that_buckles_is_infeasible_and_says_why():
    """At 60 klbf WOB the cheap lateral buckles helically near the bit wherever the tool
    is: every candidate is infeasible with that reason, the case as given too, no best."""
    case = _cheap(1)[0].replace(aot_model="averaged", aot_options={},
                                operation={"wob": 60 * 4448.2216152605})
    o = opt.optimize_position(case, objective="hookload", n=4)
    assert o.best is None and o.why == "no feasible candidate"
    run = o.frame[o.frame["excluded_by"].isna()]
    assert len(run) and run["reasons"].str.contains("helical_buckling").all()
    assert not run["feasible"].any()
    assert any("helical_buckling" in r for r in o.as_given_reasons)
    for row in run.to_dict("records"):
        r = aotdrag.run(opt.place(case, [row["position_m"]]))
        assert "helical_buckling" in {w.code for w in r.warnings}


def test_shock_tool_and_inclination_constraints():
    """A shock tool below the AOT: the AOT stays within the spacing above it, and the
    shock tool is never lengthened (the AOT's old place is filled with the pipe above);
    positions in the vertical are excluded, with every reason listed."""
    from aotdrag.drillstring import Component, DrillString
    case = _cheap(1)[0].replace(aot_model="averaged", aot_options={})
    comps = list(case.string.components)
    t = case.string.aot_indices[0]
    shock = Component("Shock tool", 3.5, 0.165, 0.06, 120.0)
    comps.insert(t, shock)
    case = case.replace(string=DrillString(tuple(comps)))
    top = opt.shock_tool(case)[1]
    k = opt.Constraints(min_above_bit=0.0, max_above_bit=None, shock_spacing=40.0)
    o = opt.optimize_position(case, np.arange(top - 20.0, top + 120.0, 10.0),
                              objective="hookload", constraints=k)
    for row in o.frame.to_dict("records"):
        bottom = row["position_m"] - 1.5
        inside = top - 1e-6 <= bottom <= top + 40.0 + 1e-6
        assert inside == pd.isna(row["excluded_by"]), row
        if not inside:
            assert "shock tool" in row["excluded_by"]
        placed = opt.place(case, [row["position_m"]]) if inside else None
        if placed is not None:
            assert [c.length for c in placed.string.components if c.name == "Shock tool"] \
                == [3.5]
    assert top <= o.best["position_m"] - 1.5 <= top + 40.0
    # the default candidates fall inside that window
    grid = opt.candidate_positions(case, 5, k)
    assert len(grid) == 5 and (grid - 1.5 >= top - 1e-9).all()
    assert (grid - 1.5 <= top + 40.0 + 1e-9).all()
    # near the surface: vertical and too far at once, both said
    depth = case.operation.bit_depth
    why = opt.excluded_by(case, depth - 50.0, opt.Constraints(shock_spacing=None))
    assert any("farther than 1200 m" in w for w in why) and any("below 30°" in w for w in why)


def test_cli_optimize_json_names_constraints_candidates_and_best(tmp_path):
    from typer.testing import CliRunner

    from aotdrag.cli import app
    text = _texts(1)[0]
    p = tmp_path / "w.yaml"
    p.write_text(text + "aot_model: averaged\n")
    r = CliRunner().invoke(app, ["optimize", str(p), "--json", "--objective", "hookload",
                                 "--positions", "5", "--min-above-bit", "200 m",
                                 "--max-above-bit", "600 m", "--min-inclination", "40 deg"])
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)
    k = d["constraints"]
    assert (k["min_above_bit_m"], k["max_above_bit_m"]) == (200.0, 600.0)
    assert k["min_inclination_deg"] == pytest.approx(40.0)
    assert len(d["candidates"]) == 5 and d["aot_model"] == "averaged" and d["screen"] is None
    for c in d["candidates"]:
        assert {"position_m", "gain", "feasible", "reasons"} <= set(c)
        assert 200.0 <= c["position_m"] <= 600.0
    b = d["best"]
    assert b["feasible"] and d["check"]["matches"]
    assert abs(d["check"]["hookload_N"] - b["hookload_N"]) <= d["check"]["tolerance_N"]
    assert b["gain"] == pytest.approx(b["objective"] - d["as_given"])
    bad = CliRunner().invoke(app, ["optimize", str(p), "--min-above-bit", "900 m",
                                   "--max-above-bit", "300 m"])
    assert bad.exit_code == 2 and "--max-above-bit" in bad.stderr
    # no feasible candidate (helically buckled wherever the tool is): exit 1, the reasons
    none = CliRunner().invoke(app, ["optimize", str(p), "--json", "--objective", "hookload",
                                    "--positions", "3", "--wob", "60 klbf"])
    assert none.exit_code == 1
    d = json.loads(none.stdout)
    assert d["best"] is None and d["check"] is None
    run = [c for c in d["candidates"] if c["excluded_by"] is None]
    assert run and all(any(r.startswith("helical_buckling") for r in c["reasons"])
                       for c in run)


def test_max_wob_objective_rises_with_the_tool_force():
    """How the AOT's force moves the limit: on a lateral slid to its hookload limit, a
    larger force amplitude (longer zone, Eq. 9-11) gives a larger WOB at every position,
    and each grid value is :func:`limits.max_wob` of the placed case."""
    from test_limits_wells import lateral

    from aotdrag.analysis import limits as L
    c = lateral(total_md=4500.0, hole="6.125", limits="limits: {criterion: hookload}")
    pos = [300.0, 900.0]
    o = opt.optimize_position(c, pos, objective="max_wob", forces=[5e3, 40e3, 90e3])
    assert o.sense == "max" and o.frame["objective"].notna().all()
    for p in pos:
        g = o.frame[o.frame["position_m"] == p].sort_values("force_N")
        assert np.all(np.diff(g["objective"].to_numpy()) > 0)
    assert o.baseline < o.frame["objective"].min()      # any tool beats none
    row = o.frame.iloc[0]
    placed = opt.place(c, [row["position_m"]], force=row["force_N"])
    assert L.max_wob(placed).wob_N == pytest.approx(row["objective"])
    assert isinstance(o.frame, pd.DataFrame)


# --- the sweep path: the optimum of the exhaustive cold search ------------------------------

def _exhaustive(case, target, positions):
    """Every candidate with the case's model, each WOB its own cold ``aotdrag.run``
    (brentq on the hookload to 1 N): the best feasible WOB at ``target`` and where."""
    from scipy.optimize import brentq
    best = (None, -np.inf)
    for p in positions:
        placed = opt.place(case, [p])

        def h(w, placed=placed):
            return aotdrag.run(placed.replace(operation={"wob": float(w)})).hookload - target
        hi = 1e4
        while h(hi) > 0:
            hi *= 2.0
        w = brentq(h, 0.0, hi, xtol=1.0) if h(0.0) > 0 else np.nan
        r = aotdrag.run(placed.replace(operation={"wob": float(w)}))
        if np.isfinite(w) and not opt.limit_reasons(r) and w > best[1]:
            best = (p, w)
    return best


def test_the_optimum_is_the_exhaustive_cold_one_and_the_string_is_kept():
    """On the cheap generated wells (default AOT model): the screened, warm-started search
    finds the WOB of an exhaustive search of every candidate by cold single runs, within
    the tolerance (the WOB's 100 N and the coupling's); the case it was given is unchanged,
    and the cold check of the best agrees within its stated tolerance."""
    for case in _cheap():
        before = (case.string, case.operation)
        o = opt.optimize_position(case, n=7)
        assert o.screen is not None and o.aot_model == "hybrid"
        assert (case.string, case.operation) == before
        target = o.target_hookload
        pos = o.frame["position_m"][o.frame["excluded_by"].isna()].to_numpy()
        p_ref, w_ref = _exhaustive(case, target, pos)
        assert o.best is not None and p_ref is not None
        tol = opt.WOB_TOL + o.check["tolerance_N"]
        assert o.best["objective"] == pytest.approx(w_ref, abs=tol)
        assert o.check["matches"]
        assert abs(o.check["hookload_N"] - o.best["hookload_N"]) <= o.check["tolerance_N"]
        # the best case is the given string with the tool moved: same length and mass
        depth = case.operation.bit_depth
        assert _lengths(o.best_case.string, depth).sum() == pytest.approx(depth, abs=1e-9)
        assert _mass(o.best_case.string, depth) == pytest.approx(_mass(case.string, depth),
                                                                 abs=1e-6)
