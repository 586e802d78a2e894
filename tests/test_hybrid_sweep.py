"""The hybrid AOT model through the one sweep path (aotdrag.sweep.Continuation): each
time-domain point starts from its neighbour's time-domain state (HybridWarmStart, placed
by the distance from the bit), reads its zones and torque coefficient on its own mesh, and
its answer does not depend on the sweep's order beyond the coupling's tolerance (forward,
reversed, single points), on the cheap wells of tests/test_hybrid.py: two tools sliding
(the reduced driver) and the same string at rest (the dynamics' driver, every pass from
rest). Measured: gains within 1e-5 of each other (docs/aot-models.md, "Fourth round").
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest
from test_hybrid import AT_REST, AWAY, TWO_TOOLS, _well

from aotdrag.sweep import Continuation


def _sweep(case, depths, warm=True):
    cont = Continuation(case, warm=warm)
    out = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        for d in depths:
            out[d] = cont.run(bit_depth=d)
    return out


@pytest.mark.parametrize("kw", [TWO_TOOLS, {**TWO_TOOLS, **AT_REST}],
                         ids=["two tools sliding", "two tools at rest"])
def test_a_points_answer_does_not_depend_on_the_sweep_order(kw):
    case = _well(**kw)
    d0 = case.operation.bit_depth
    depths = [d0, d0 - 40.0, d0 - 80.0]
    forward, backward = _sweep(case, depths), _sweep(case, depths[::-1])
    for d in depths:
        single = _sweep(case, [d], warm=False)[d]
        gain = single.hookload - single.base.hookload
        for r in (forward[d], backward[d]):
            assert r.aot[0].md_m == pytest.approx(single.aot[0].md_m)
            assert r.with_aot.mu_axial.shape == single.with_aot.mu_axial.shape
            assert not any(w.code == "not_converged" for w in r.warnings)
            # the coupling's tolerance (1e-3 of the gain) is the bound
            assert abs(r.hookload - single.hookload) <= 1e-3 * abs(gain)
            assert r.aot[0].zone_top_m == pytest.approx(single.aot[0].zone_top_m, abs=5.0)
    # the warm points solved in time from their neighbour's state
    assert all(getattr(r.warm_start, "u", None) is not None for r in forward.values())


def test_a_neighbours_state_is_placed_by_the_distance_from_the_bit():
    """The start of a point from a neighbour 40 m deeper: its state moved with the bit
    (the tools' motion at the tools), not left at the neighbour's MD."""
    from aotdrag.aot.models.hybrid import HybridWarmStart, _start
    md_w = np.linspace(0.0, 1000.0, 101)
    u_w = np.exp(-((md_w - 950.0) / 20.0) ** 2)      # a bump 50 m above the bit
    warm = HybridWarmStart(None, md_w, u_w, -u_w)
    md = np.linspace(0.0, 960.0, 97)                    # the bit 40 m shallower
    u, v = _start(warm, None, [], md)
    assert md[np.argmax(u)] == pytest.approx(910.0)
    np.testing.assert_allclose(v, -u)


def test_a_warm_start_that_sends_the_harmonic_solve_astray_is_retried_cold(monkeypatch):
    """In a sweep, a neighbour's start can make the H = 3 solve collapse where the cold
    one does not (the issue's broomstick, slide at 570-2,490 m). The point is then solved
    cold in the frequency domain, as a single run is, not in time: here every warm
    harmonic pass from a neighbour is made to report a collapse; the sweep's points equal
    single runs and say they solved in the frequency domain. A pass warm-started from this point's own
    previous pass is not retried: its collapse is the point's."""
    from types import MappingProxyType

    from aotdrag.aot.models import harmonic
    case = _well(**AWAY)          # one tool 150 m above the bit: the frequency domain
    d0 = case.operation.bit_depth
    depths = [d0, d0 - 40.0]
    singles = {d: _sweep(case, [d], warm=False)[d] for d in depths}
    real = harmonic.friction
    warm_calls = []

    def astray(ctx):
        out = real(ctx)
        md = getattr(ctx.warm_start, "tool_md", None)
        if md is None or abs(md[0] - ctx.tools[0].md) < 1e-6:
            return out                    # cold, or this point's own previous pass
        warm_calls.append(ctx.warm_start)
        return dataclasses.replace(out, diagnostics=MappingProxyType(
            {**out.diagnostics, "fallbacks": ("collapsed",)}))
    monkeypatch.setattr(harmonic, "friction", astray)
    swept = _sweep(case, depths)
    assert warm_calls                                   # the sweep did start warm
    for d in depths:
        assert swept[d].aot_domain["domain"] == "frequency"
        gain = singles[d].hookload - singles[d].base.hookload
        assert abs(swept[d].hookload - singles[d].hookload) <= 1e-3 * abs(gain)
