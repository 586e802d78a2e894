"""The one sweep path (issue 24): a point's answer does not depend on the order of the sweep
(forward, reversed, shuffled, single points), processes give the answers of this process,
Ctrl-C leaves no worker behind; pumps on / off by mode; lock-up and non-convergence are
labelled apart."""

from __future__ import annotations

import dataclasses
import multiprocessing as mp

import numpy as np
import pandas as pd
import pytest
from well_family import CHEAP, family

import aotdrag
from aotdrag import model
from aotdrag.aot.models.coupling import COUPLED_TOL
from aotdrag.errors import InputError
from aotdrag.sweep import Continuation, SweepPoint, neighbour_order, point_summary, sweep
from aotdrag.tnd import checks


@pytest.fixture(scope="module")
def cheap():
    """The first cheap family well (short lateral, one agitator, the default AOT model)."""
    return aotdrag.load_case(family(CHEAP[0] + 1)[CHEAP[0]][1])


def _points(case, n_depths=4):
    td = case.operation.bit_depth
    pts = []
    for ff in (None, 1.2):
        for d in np.linspace(0.7 * td, td, n_depths):
            for mode in ("slide", "rotate_off_bottom"):
                op = dataclasses.replace(case.operation, mode=mode, bit_depth=float(d),
                                         wob=case.operation.wob if mode == "slide" else 0.0,
                                         rpm=0.0 if mode == "slide" else 60.0)
                pts.append(SweepPoint(op, ff))
    return pts


def test_answer_does_not_depend_on_the_order_of_the_sweep(cheap):
    """Forward, reversed and shuffled sweeps, and every point run alone (cold, as one
    ``aotdrag.run``), agree within the coupling's tolerance on the hookload gain."""
    pts = _points(cheap)
    fwd = sweep(cheap, pts, workers=1)
    rev = sweep(cheap, pts[::-1], workers=1)[::-1]
    perm = np.random.default_rng(3).permutation(len(pts))
    shuf = sweep(cheap, [pts[k] for k in perm], workers=1)
    back = [None] * len(pts)
    for j, k in enumerate(perm):
        back[k] = shuf[j]
    for k, p in enumerate(pts):
        c = cheap if p.friction_factor is None else cheap.replace(
            wellbore=cheap.wellbore.with_friction(p.friction_factor))
        single = model.run(c, operation=p.operation)
        gain = abs(single.hookload - single.base.hookload)
        tol = 2 * COUPLED_TOL * max(gain, 1.0) + 1e-6 * abs(single.hookload)
        for other in (fwd[k], rev[k], back[k]):
            assert other["hookload_N"] == pytest.approx(single.hookload, abs=tol)
            assert other["wob_N"] == pytest.approx(single.wob, abs=tol)
            assert other["bit_depth_m"] == p.operation.bit_depth
            assert other["mode"] == p.operation.mode
            assert other["friction_factor"] == p.factor


def test_neighbour_order_sorts_depth_then_mode_then_factor(cheap):
    """Depth first (one mesh per depth for all its modes and factors), then mode and
    friction factor."""
    pts = _points(cheap)
    order = neighbour_order(pts[::-1])
    keys = [(pts[::-1][k].operation.bit_depth, pts[::-1][k].operation.mode,
             pts[::-1][k].factor) for k in order]
    assert keys == sorted(keys)
    assert sorted(order) == list(range(len(pts)))


def test_continuation_reuses_the_case_per_factor_and_the_mesh(cheap):
    cont = Continuation(cheap)
    assert cont.case_at(1.2) is cont.case_at(1.2)
    assert cont.case_at(None) is cont.case_at(1.0) is cheap
    d = 0.9 * cheap.operation.bit_depth
    a = cont.run(bit_depth=d)
    b = cont.run(dataclasses.replace(cheap.operation, bit_depth=d, wob=0.5 *
                                     cheap.operation.wob))
    assert a.mesh is b.mesh          # one mesh per bit depth
    assert cont.runs == 2
    cont.STARTS = 2                  # the warm starts kept are bounded (the latest)
    cont.run(dataclasses.replace(cheap.operation, bit_depth=d + 10.0))
    kept = cont._starts[(1.0, cheap.operation.mode, cheap.operation.pumps_on)]
    assert [round(e[0] - d, 6) for e in kept] == [0.0, 10.0]


def test_a_depth_mesh_scaled_per_factor_is_the_mesh_of_the_scaled_hole(cheap):
    """One mesh per depth for every friction factor: with_friction_factor gives, array for
    array and bit for bit, the mesh of the case with the scaled wellbore; the broomstick's
    rows without AOT are model.run's at each factor."""
    from aotdrag.analysis.broomstick import broomstick
    from aotdrag.drillstring import build_mesh
    d = round(0.77 * cheap.operation.bit_depth, 3)     # a depth no other test meshes
    cont = Continuation(cheap)
    for ff in (0.8, 1.2):
        want = build_mesh(cheap.survey, cheap.wellbore.with_friction(ff), cheap.string, d,
                          cheap.element_length, cheap.fluid_density)
        got = cont.mesh_at(d, ff)
        assert got is cont.mesh_at(d, ff) and cont.mesh_at(d) is cont.mesh_at(d, 1.0)
        for f in dataclasses.fields(want):
            a, b = getattr(want, f.name), getattr(got, f.name)
            if isinstance(a, np.ndarray):
                assert np.array_equal(a, b), f.name
            else:
                assert a == b, f.name
        np.testing.assert_array_equal(got.critical_loads[1], want.critical_loads[1])
    frame = broomstick(cheap, [d], ("trip_out", "slide"), friction_factors=(None, 1.2))
    for row in frame.itertuples():
        c = cheap if row.friction_factor == 1.0 else cheap.replace(
            wellbore=cheap.wellbore.with_friction(row.friction_factor))
        op = dataclasses.replace(c.operation, mode=row.mode, bit_depth=d,
                                 wob=c.operation.wob if row.mode == "slide" else 0.0,
                                 rop=c.operation.rop if row.mode == "slide" else 0.0,
                                 bit_torque=0.0, rpm=0.0)
        assert row.hookload_N == model.run(c, operation=op).base.hookload


def test_warm_start_carries_the_coupled_contact_force_and_lands_on_the_same_point(cheap):
    """The next point's first pass starts from the neighbour's coupled contact force
    (SweepStart): its answer equals the cold run's within the coupling tolerance, with no
    more passes; a run warm-started from itself needs no more than two passes."""
    cheap = cheap.replace(aot_model="harmonic")    # the harmonic model's own warm start
    td = cheap.operation.bit_depth
    op1 = dataclasses.replace(cheap.operation, bit_depth=0.9 * td)
    op2 = dataclasses.replace(cheap.operation, bit_depth=0.9 * td + 30.0)
    first = model.run(cheap, operation=op1)
    ws = first.warm_start
    assert isinstance(ws, model.SweepStart) and ws.ratio is not None
    assert ws.U is ws.model.U       # the AOT model's own start reads through
    # the predictor on its own mesh is the coupled contact force itself
    pred = ws.contact_force(first.mesh, first.base.contact_force)
    np.testing.assert_allclose(pred, np.clip(first.with_aot.contact_force,
                                             0.25 * first.base.contact_force,
                                             4.0 * first.base.contact_force), rtol=1e-9,
                               atol=1e-9)
    cold = model.run(cheap, operation=op2)
    warm = model.run(cheap, operation=op2, warm_start=ws)
    gain = abs(cold.hookload - cold.base.hookload)
    assert warm.hookload == pytest.approx(cold.hookload, abs=2 * COUPLED_TOL * gain + 1.0)
    again = model.run(cheap, operation=op1, warm_start=ws)
    assert again.hookload == pytest.approx(first.hookload, abs=2 * COUPLED_TOL * gain + 1.0)


def test_a_pass_that_returns_its_own_contact_force_is_the_fixed_point():
    """fixed_point stops when the T&D gives back the f_n the pass was computed from (not
    after a predictor pass); otherwise it iterates as before."""
    from types import SimpleNamespace

    from aotdrag.aot.models.coupling import CouplingSettings, fixed_point
    fn = np.array([1.0, 2.0, 3.0])
    calls = []

    def step(f, warm, predictor=False):
        calls.append(f.copy())
        return SimpleNamespace(warm_start=None, diagnostics={"predictor": predictor})

    def solve_same(out):
        return SimpleNamespace(contact_force=calls[-1].copy(), hookload=10.0), None
    res = fixed_point(step, solve_same, fn, 0.0, CouplingSettings(iterations=3))
    assert res.settled and len(calls) == 1
    calls.clear()
    res = fixed_point(lambda f, w: step(f, w, predictor=len(calls) == 0), solve_same, fn,
                      0.0, CouplingSettings(iterations=3))
    assert res.settled and len(calls) == 2          # the predictor pass is not an answer
    calls.clear()

    def solve_moving(out):
        return SimpleNamespace(contact_force=calls[-1] * 1.1,
                               hookload=10.0 + len(calls)), None
    res = fixed_point(step, solve_moving, fn, 0.0, CouplingSettings(iterations=3))
    assert not res.settled and len(calls) == 4


def test_processes_give_the_answers_of_this_process(tmp_path, monkeypatch):
    """Spawned workers (threads pinned) return what the same points give here, in the order
    given; the paper's model (no iteration) so the two must agree exactly. The parent's main
    script (here one that fails, as a Streamlit page would misbehave) is not run again in
    the workers."""
    import sys
    import types
    case = aotdrag.load_case(family(1)[0][1]).replace(aot_model="averaged")
    pts = _points(case, n_depths=5)
    here = sweep(case, pts, workers=1)
    script = tmp_path / "page.py"
    script.write_text("raise SystemExit('the main script ran again in a worker')\n")
    fake = types.ModuleType("__main__")
    fake.__file__ = str(script)
    monkeypatch.setitem(sys.modules, "__main__", fake)
    there = sweep(case, pts, workers=2)
    assert len(there) == len(pts) >= 16      # enough points to use the processes
    pd.testing.assert_frame_equal(pd.DataFrame(here), pd.DataFrame(there))
    assert not mp.active_children()


def test_ctrl_c_terminates_the_workers():
    """A KeyboardInterrupt in the parent (here raised from the progress callback after the
    first chunk) ends the sweep at once and leaves no worker process running."""
    case = aotdrag.load_case(family(1)[0][1]).replace(aot_model="averaged")
    pts = _points(case, n_depths=5)

    def interrupt(done, total):
        raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        sweep(case, pts, workers=2, progress=interrupt)
    import time
    for _ in range(100):              # terminated: reaped within moments (a loaded machine)
        if not mp.active_children():
            break
        time.sleep(0.1)
    assert not mp.active_children()


# --- pumps ------------------------------------------------------------------------------------

@pytest.mark.parametrize("mode,on", [("trip_in", False), ("trip_out", False),
                                     ("rotate_off_bottom", True), ("drill_rotating", True),
                                     ("slide", True)])
def test_pumps_default_by_mode_and_an_aot_does_nothing_with_them_off(cheap, mode, on):
    op = dataclasses.replace(cheap.operation, mode=mode,
                             rpm=60.0 if mode in ("rotate_off_bottom", "drill_rotating")
                             else 0.0)
    assert op.pumps is None and op.pumps_on is on
    r = model.run(cheap, operation=op)
    assert r.to_dict()["pumps"] == ("on" if on else "off")
    assert (r.with_aot is not None) is on
    if not on:
        assert [a.inactive_reason for a in r.aot] == ["pumps off"]
        assert not any(a.active for a in r.aot)
    forced = model.run(cheap, operation=dataclasses.replace(op, pumps=not on))
    assert (forced.with_aot is not None) is (not on)
    assert forced.base.hookload == pytest.approx(r.base.hookload, rel=1e-12)


def test_pumps_in_the_case_file(cheap):
    text = family(CHEAP[0] + 1)[CHEAP[0]][1]
    for given, want in (("off", False), ("on", True), ('"off"', False), ("true", True)):
        c = aotdrag.load_case(text.replace("operation: {mode: slide,",
                                           f"operation: {{mode: trip_out, pumps: {given},"))
        assert c.operation.pumps is want and c.operation.pumps_on is want
        assert (aotdrag.run(c).with_aot is not None) is want
    with pytest.raises(InputError, match="pumps"):
        aotdrag.load_case(text.replace("operation: {mode: slide,",
                                       "operation: {mode: slide, pumps: sometimes,"))


# --- honest labels ------------------------------------------------------------------------

def test_not_converged_is_never_called_lockup(cheap):
    """A result carrying ``not_converged`` is not locked up; one carrying ``lockup`` is;
    the sweep's summary keeps them apart, with their MDs and the codes."""
    r = model.run(cheap)
    nc = dataclasses.replace(r, warnings=r.warnings + [checks.ResultWarning(
        "not_converged", None, "the coupling did not settle")])
    assert nc.not_converged and not nc.locked_up
    s = point_summary(nc)
    assert s["not_converged"] and not s["lockup"] and "not_converged" in s["warnings"]
    lk = dataclasses.replace(r, warnings=r.warnings + checks.lockup(-1.0, "slide"))
    assert lk.locked_up and not lk.not_converged
    s = point_summary(lk)
    assert s["lockup"] and s["lockup_md_m"] == 0.0 and "lockup" in s["warnings"].split(";")


def test_cli_counts_lockup_and_non_convergence_apart():
    from aotdrag.cli.broomstick import flag_lines
    f = pd.DataFrame({"bit_depth_m": [3000.0, 3030.0, 3060.0, 3090.0],
                      "mode": ["trip_out"] * 4, "friction_factor": [1.0] * 4,
                      "aot": [True] * 4, "lockup": [False, False, True, False],
                      "not_converged": [True, True, False, False]})
    lines = [t for t, _ in flag_lines(f, 4, False)]
    assert lines == [("warning [lockup] trip out, with AOT: locked up at 1 of 4 depths: "
                      "3,060 m"),
                     ("warning [not_converged] trip out, with AOT: did not converge at 2 of "
                      "4 depths: 3,000, 3,030 m")]


def test_report_sentence_counts_lockup_and_non_convergence_apart():
    from aotdrag.report.tables import broomstick_flags
    f = pd.DataFrame({"bit_depth_m": [3000.0, 3030.0, 3060.0], "mode": ["trip_out"] * 3,
                      "friction_factor": [1.0] * 3, "aot": [True] * 3,
                      "lockup": [False, False, True], "not_converged": [True, True, False]})
    text = broomstick_flags(f)
    assert "Trip out, with the AOT: locked up at 1 of 3 depths (3,060 m)." in text
    assert "did not converge (not a lock-up) at 2 of 3 depths (3,000, 3,030 m)." in text
    assert broomstick_flags(f.assign(lockup=False, not_converged=False)) == ""


def test_rotation_average_kernel_is_the_period_mean_of_eq1():
    """The compiled period average of the friction vector with rotation (the hot spot of a
    rotating sweep point) against adaptive quadrature of Eq. 1 over one period."""
    from scipy.integrate import quad

    from aotdrag.aot.models.common import averaged_with_rotation
    from aotdrag.friction import coefficient
    amp = np.array([0.0, 0.05, 0.4, 1.5])
    v_rot = np.array([0.3, 0.2, 0.05, 0.6])
    mu_s, mu_d, v0 = np.array([0.3, 0.35, 0.3, 0.25]), np.array([0.3, 0.25, 0.2, 0.25]), \
        np.array([0.01, 0.02, 0.0, 0.01])
    for v_ax in (0.0, 0.004, -0.3):
        ax, tg = averaged_with_rotation(v_ax, amp, v_rot, mu_s, mu_d, v0)
        for e in range(amp.size):
            def comp(th, which, e=e, v_ax=v_ax):
                va = v_ax + amp[e] * np.sin(th)
                sp = np.hypot(va, v_rot[e])
                m = coefficient(sp, mu_s[e], mu_d[e], v0[e])
                return m * (va if which == 0 else v_rot[e]) / sp
            for which, got in ((0, ax[e]), (1, tg[e])):
                ref = quad(comp, 0.0, 2 * np.pi, args=(which,), limit=200)[0] / (2 * np.pi)
                assert got == pytest.approx(ref, abs=1e-9), (v_ax, e, which)


def test_rotation_average_stops_early_only_where_the_full_rule_agrees():
    """The adaptive rule (16, 32, ... points until two agree) gives the full
    ROTATION_QUADRATURE-point rule to 1e-12 of mu on random elements, from amplitudes far
    below the surface speed (a few points) to far above it (every point)."""
    from aotdrag.aot.models import common
    rng = np.random.default_rng(5)
    n = 4000
    amp = 10.0 ** rng.uniform(-5, 0.5, n)
    v_rot = 10.0 ** rng.uniform(-3, 0, n)
    mu_d = rng.uniform(0.1, 0.4, n)
    mu_s = np.where(rng.random(n) < 0.5, mu_d, mu_d * rng.uniform(1.0, 1.5, n))
    v0 = rng.uniform(0.005, 0.05, n)
    full_sines = common._SINE_TABLE[-1:]
    full_count = common._SINE_COUNT[-1:]
    for v_ax in (0.0, 0.002, -0.05):
        ax, tg = common.averaged_with_rotation(v_ax, amp, v_rot, mu_s, mu_d, v0)
        ax0, tg0 = common._rotation_average(v_ax, amp, v_rot, mu_s, mu_d, v0, full_sines,
                                            full_count)
        np.testing.assert_allclose(ax, ax0, rtol=0, atol=1e-12)
        np.testing.assert_allclose(tg, tg0, rtol=0, atol=1e-12)


def test_counting_sees_every_run_of_the_sweep_path(cheap):
    """The progress hook of the sweep path counts each model run of an analysis (here the
    weight-transfer curve, one run per WOB) and nothing outside its block."""
    from aotdrag.analysis.limits import weight_transfer
    from aotdrag.sweep import counting
    seen = []
    with counting(lambda: seen.append(1)):
        weight_transfer(cheap.replace(aot_model="averaged"), [0.0, 10e3, 20e3])
    weight_transfer(cheap.replace(aot_model="averaged"), [0.0, 10e3])
    assert len(seen) == 3


def test_report_operation_table_says_the_pumps(cheap):
    from aotdrag.report.tables import operation_table
    t = operation_table(cheap).set_index("operation")
    assert t.loc["pumps", "SI"] == "on (by mode)"
    t = operation_table(cheap.replace(operation={"mode": "trip_out", "pumps": False}))
    assert t.set_index("operation").loc["pumps", "SI"] == "off (case)"
