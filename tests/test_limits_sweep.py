"""The limits search on the sweep path with the default AOT model: the frozen-friction
prediction only places the runs, so the answers are those of a cold reference (each WOB
its own ``aotdrag.run``) within the tolerance; fewer runs than false position alone; the
weight-transfer curve within its tolerance of a run at every WOB; lock-up and
non-convergence kept apart."""

from __future__ import annotations

import numpy as np
import pytest
from test_limits_wells import lateral

import aotdrag
from aotdrag.analysis import limits as L


@pytest.fixture(scope="module")
def cheap():
    """A short 6 1/8 in lateral with the default (frequency-domain) AOT model."""
    c = lateral(total_md=4500.0, hole="6.125", aot_from_bit=600.0, element=2.0,
                aot_model="harmonic")
    assert c.aot_model == "harmonic" and c.has_active_aot
    return c


def cold_hookload(case, wob):
    return aotdrag.run(case.replace(operation={"wob": float(wob)})).hookload


@pytest.mark.parametrize("criterion,tol", [("hookload", 500.0), ("helical", 500.0)])
def test_max_wob_brackets_the_cold_reference_in_fewer_runs(cheap, criterion, tol):
    """At the bracket's ends, cold single runs (no continuation, no prediction) see the
    criterion not met at ``lo`` and met at ``hi``, hi − lo ≤ tol; the search took fewer
    runs than the same bracket by false position alone (the prediction places runs, it
    never decides)."""
    lim = L.max_wob(cheap, criterion, tol=tol)
    lo, hi = lim.bracket_N
    assert 0 < hi - lo <= tol + 1e-6 and hi == lim.wob_N
    plain = L._Search(cheap.replace(aot_options={"coupled_iterations": 3}))
    margin, _ = L._margin_fn(plain, criterion, 0.0, L.EFFICIENCY, tol)
    # the cold reference: a fresh case object, so no mesh or warm start is shared
    ref_case = aotdrag.load_case(cheap.source) if cheap.source else cheap.replace()
    ref = L._Search(ref_case)
    ref.cont.warm = False
    m_ref, _ = L._margin_fn(ref, criterion, 0.0, L.EFFICIENCY, tol)
    assert m_ref(lo) < 0 <= m_ref(hi)
    # false position alone from WOB 0 and the first WOB past the limit
    m0 = margin(0.0)
    far = 2.0 * hi
    _, hi2, _, _, n = L.first_break(margin, 0.0, far, tol, m0, margin(far))
    assert abs(hi2 - hi) <= tol + 1e-6
    assert lim.runs < n + 2


def test_weight_transfer_is_within_its_tolerance_of_a_run_at_every_wob(cheap):
    """The curve's values between model runs (the frozen-friction T&D, interpolated) are
    within the tolerance of a cold run at the same WOB; the values without the AOT are
    exact; the model ran at fewer WOBs than the curve has."""
    wobs = np.linspace(0.0, 200e3, 9)
    tol = 100.0
    wt = L.weight_transfer(cheap, wobs, tol=tol)
    assert wt.model_run[0] and wt.model_run[-1] and wt.model_run.sum() < len(wobs)
    for w, h, b, run in zip(wt.wob_N, wt.hookload_N, wt.hookload_without_aot_N,
                            wt.model_run):
        r = aotdrag.run(cheap.replace(operation={"wob": float(w)}))
        # a run's warm start moves its answer within the coupling's tolerance only
        assert abs(h - r.hookload) <= (2e-3 * abs(r.hookload - r.base.hookload) + 1.0
                                       if run else tol)
        assert b == pytest.approx(r.base.hookload, rel=1e-12, abs=1e-6)


@pytest.mark.parametrize("well", ["cheap", "family-00"])
def test_limits_curve_is_within_the_reduced_sweeps_tolerance_of_cold_runs(cheap, well):
    """``limits``' curve is held to the reduced broomstick's tolerance (0.5 % of the AOT's
    gain at the limit, at least 1 kN, at least ``tol``): each value that is not a model run
    is within it of a cold run at its WOB. On family-00, whose curve has a kink (sinusoidal
    buckling sets in below the limit), the root finder's 100 N took more runs."""
    from well_family import family
    case = cheap if well == "cheap" else L.drilling_case(aotdrag.load_case(family(1)[0][1]))
    crit = "hookload" if well == "cheap" else "helical"
    res = L.limits(case, criterion=crit, n_transfer=9 if well == "cheap" else 21)
    wt, lim = res.weight_transfer, res.with_aot
    gain = lim.result.hookload - lim.result.base.hookload
    assert gain > 0
    assert wt.tolerance_N == pytest.approx(max(100.0, 1e3, 5e-3 * gain))
    assert res.to_dict()["weight_transfer_tolerance_N"] == wt.tolerance_N
    assert wt.model_run[0] and wt.model_run[-1] and not wt.model_run.all()
    for w, h, run in zip(wt.wob_N, wt.hookload_N, wt.model_run):
        if not run:
            assert abs(h - cold_hookload(case, w)) <= wt.tolerance_N
    if well != "cheap":
        strict = L.limits(case, criterion=crit, curve_tol=100.0)
        assert strict.weight_transfer.tolerance_N == 100.0
        assert strict.weight_transfer.model_run.sum() > wt.model_run.sum()


def test_limits_share_the_runs_of_the_search_and_the_curve(cheap):
    """``limits``: the curve starts at WOB 0 and ends at the larger limit, both runs of the
    search (shared, not run twice); the AOT raises the hookload limit."""
    res = L.limits(cheap, criterion="hookload", tol=500.0, n_transfer=9)
    wt = res.weight_transfer
    assert wt.wob_N[0] == 0.0 and wt.wob_N[-1] == res.with_aot.wob_N
    assert res.with_aot.wob_N > res.without_aot.wob_N
    assert wt.hookload_N[-1] == res.with_aot.result.hookload


def test_lockup_and_not_converged_are_kept_apart(cheap):
    """A coupling held to one pass does not settle at the cold first run (WOB 0): the limit
    lists that WOB as not converged, yet its lock-up flag is the string's at the limit
    (the hookload limit: the rig would have to push), read from the lock-up warning only."""
    c = cheap.replace(aot_options={"coupled_iterations": 1})
    lim = L.max_wob(c, "hookload", tol=500.0)
    runs = [L._Search(c)(w) for w in lim.not_converged_wob_N]
    assert lim.not_converged_wob_N and all(r.not_converged for r in runs)
    assert all(not r.locked_up for r in runs)          # not converged is not lock-up
    assert lim.lockup == lim.result.locked_up
    assert lim.lockup == any(w.code == "lockup" for w in lim.result.warnings)
    d = lim.to_dict()
    assert {"lockup", "not_converged", "not_converged_wob_N"} <= set(d)


def test_aim_closes_a_bracket_in_two_evaluations_on_a_good_prediction():
    """With a prediction at the root, the bracket closes in two evaluations whatever its
    width; with a useless one (always the left end) it still brackets the root."""
    root = 0.37
    fn = (lambda x: x - root)
    lo, hi, _, _, n = L.first_break(fn, 0.0, 10.0, 1e-3, predict=lambda a, b: root)
    assert lo <= root <= hi and hi - lo <= 1e-3 and n == 2 + 2
    lo, hi, _, _, n = L.first_break(fn, 0.0, 10.0, 1e-3, predict=lambda a, b: a + 1e-9)
    assert lo <= root <= hi and hi - lo <= 1e-3
