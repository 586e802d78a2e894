"""mu_bar per element with the AOT's zone cut inside an element (issue 11, task B).

Evaluated at element mid-points (model.py's rule until now) an element that a zone end cuts
is wholly in or out of the zone: at rest (mu_bar = 0 inside, the impending mu_s outside) the
hookload jumps by mu_s f_n h when a mid-point crosses the zone end. The element integral
(:func:`aotdrag.aot.mu_bar_elements`) is checked against ``scipy.integrate.quad``, for
continuity of the hookload in the bit depth and in the tool position on generated wells
(several AOT positions, at rest and sliding), and for mesh convergence.
"""

import dataclasses
import math
import re

import numpy as np
import pytest
from scipy.integrate import quad
from well_family import family

import aotdrag
from aotdrag import aot, friction, model

# --- the integral itself ----------------------------------------------------------------------

def _zones(rng, lo, hi, k):
    out = []
    for _ in range(k):
        md = rng.uniform(lo + 5, hi - 5)
        length = math.inf if rng.random() < 0.15 else rng.uniform(3, 0.8 * (hi - lo))
        out.append(aot.ToolZone(md, length, rng.uniform(5e-4, 4e-3),
                                2 * math.pi * rng.uniform(12, 22)))
    return out


@pytest.mark.parametrize("seed", range(6))
def test_element_mean_is_the_integral_of_eq5_along_the_element(seed):
    rng = np.random.default_rng(seed)
    md = np.cumsum(np.concatenate([[1000.0], rng.uniform(0.3, 4.0, 60)]))
    n = md.size - 1
    mu_s, mu_d = rng.uniform(0.2, 0.4, n), rng.uniform(0.15, 0.2, n)
    v0 = np.full(n, rng.choice([0.005, 0.02]))
    zones = _zones(rng, md[0], md[-1], 1 + seed % 2)
    shape = "convex" if seed % 3 == 2 else "linear"
    mu0 = friction.coefficient(1.0, mu_s, mu_d, v0)          # the impending law (at rest)
    for v in (0.0, 0.002, 1.0):
        outside = mu0 if v == 0 else None
        got = aot.mu_bar_elements(md, v, mu_s, mu_d, v0, zones, shape, outside, points=12)
        breaks = aot.zone_breakpoints(zones, v, shape)
        for e in range(n):
            def f(x, e=e, v=v):
                a = float(aot.velocity_amplitude(np.array([x]), zones, shape)[0])
                if a == 0:
                    return float(mu0[e]) if v == 0 else float(
                        friction.coefficient(v, mu_s[e], mu_d[e], v0[e]))
                return float(friction.averaged(v, a, mu_s[e], mu_d[e], v0[e]))
            pts = [b for b in breaks if md[e] < b < md[e + 1]]
            ref = quad(f, md[e], md[e + 1], points=pts or None, limit=200,
                       epsabs=1e-13)[0] / (md[e + 1] - md[e])
            # Eq. 5 has a square-root onset where the slip starts to reverse (omega U = V):
            # graded there for one tool; for two, the onset of their RMS amplitude is not
            # a break point and Gauss-Legendre converges algebraically there (1e-5)
            rel = 1e-4 if len(zones) > 1 and 0 < v < 1 else 1e-8
            assert got[e] == pytest.approx(ref, rel=rel, abs=1e-12), (v, e)
        # one point per piece is the mid-point rule wherever no break point cuts the element
        one = aot.mu_bar_elements(md, v, mu_s, mu_d, v0, zones, shape, outside, points=1)
        mid = np.asarray(aot.mu_bar_profile(md[:-1] + 0.5 * np.diff(md), v, mu_s, mu_d, v0,
                                            zones, shape), float)
        if v == 0:
            amp = aot.velocity_amplitude(md[:-1] + 0.5 * np.diff(md), zones, shape)
            mid = np.where(np.asarray(amp) > 0, mid, mu0)
        uncut = np.array([not np.any((breaks > md[e]) & (breaks < md[e + 1]))
                          for e in range(n)])
        np.testing.assert_allclose(one[uncut], mid[uncut], rtol=1e-12, atol=1e-15)


def test_zone_end_inside_an_element_is_the_length_weighted_mean():
    """At rest a zone end at a fraction t of an element: (1 - t) mu_s exactly."""
    md = np.array([0.0, 10.0, 20.0, 30.0])
    for t in (0.0, 1e-9, 0.3, 0.5, 0.999):
        zone = aot.ToolZone(5.0, 2 * (5.0 + 10.0 + 10.0 * t), 2e-3, 100.0)   # ends at 20 + 10 t
        got = aot.mu_bar_elements(md, 0.0, 0.3, 0.2, 0.01, [zone], outside=0.3)
        assert got[:2] == pytest.approx([0.0, 0.0], abs=1e-15)
        assert got[2] == pytest.approx(0.3 * (1 - t), rel=1e-12, abs=1e-15)


# --- the T&D: continuity and convergence --------------------------------------------------------

def _inputs(case, bit_depth=None):
    res = model.run(case, bit_depth=bit_depth)
    mesh = res.mesh
    op = dataclasses.replace(case.operation, bit_depth=float(mesh.bit_depth))
    zones = [aot.ToolZone(a.md_m, a.length_m, a.u_max_m, 2 * math.pi * a.frequency_Hz)
             for a in res.aot if a.active]
    return res, mesh, op, zones, model.base_friction(mesh, op)[0]


def _hookloads(case, bit_depth=None):
    """Hookload with the AOT, (mid-point rule, element integral), from model.run's zones."""
    _res, mesh, op, zones, mu0 = _inputs(case, bit_depth)
    old = np.asarray(aot.mu_bar_profile(mesh.md_e, op.axial_speed, mesh.mu_s, mesh.mu_d,
                                        mesh.v0, zones), float)
    if op.axial_speed == 0:
        old = np.where(np.asarray(aot.velocity_amplitude(mesh.md_e, zones)) > 0, old, mu0)
    new = aot.mu_bar_elements(mesh.md, op.axial_speed, mesh.mu_s, mesh.mu_d, mesh.v0, zones,
                              outside=mu0)
    return np.array([model.static_tnd(case, mesh, op, mu_axial=m).hookload
                     for m in (old, new)])


def _moved(text, dz):
    """The family well with the AOT ``dz`` m further from the bit."""
    m = re.search(r"DP below AOT, length: ([0-9.]+) m", text)
    return text.replace(m.group(0), f"DP below AOT, length: {float(m.group(1)) + dz:.6f} m")


def _largest_jump(f, lo, hi, points=31):
    """Bracket (1e-6 m) of the largest step of f(x)[0] (the mid-point rule) on [lo, hi],
    and f at both ends."""
    xs = np.linspace(lo, hi, points)
    ys = np.array([f(x) for x in xs])
    st = np.diff(ys[:, 0])
    i = int(np.argmax(np.abs(st - np.median(st))))
    a, b, fa, fb = xs[i], xs[i + 1], ys[i], ys[i + 1]
    while b - a > 1e-6:
        m = 0.5 * (a + b)
        fm = f(m)
        if abs(fm[0] - fa[0]) > abs(fb[0] - fm[0]):
            b, fb = m, fm
        else:
            a, fa = m, fm
    return fb - fa


# the paper's model (the default is the frequency-domain one): its zones are Eq. 9-11's
WELLS = [(n, t + "aot_model: averaged\n") for n, t in family()]
SCENARIOS = [(2, 0.0, True), (2, 150.0, True), (3, 0.0, True), (3, 0.0, False)]


@pytest.mark.parametrize(("k", "dz", "at_rest"), SCENARIOS)
def test_hookload_is_continuous_in_the_bit_depth(k, dz, at_rest):
    case = aotdrag.load_case(_moved(WELLS[k][1], dz))
    if at_rest:
        case = case.replace(operation={"rop": 0.0})
    d0 = case.operation.bit_depth - 8.0
    jump_old, jump_new = _largest_jump(lambda d: _hookloads(case, d), d0, d0 + 4.0)
    if at_rest:
        # the defect is there with mid-points: a zone end crossing a mid-point
        assert abs(jump_old) > 5.0
    assert abs(jump_new) < max(1e-3 * abs(jump_old), 2.0), (jump_old, jump_new)


def test_hookload_is_continuous_in_the_tool_position():
    text = WELLS[2][1]            # zone inside the string: both ends move with the tool

    def f(dz):
        return _hookloads(aotdrag.load_case(_moved(text, dz)).replace(operation={"rop": 0.0}))

    jump_old, jump_new = _largest_jump(f, 0.0, 4.0, points=21)
    assert abs(jump_old) > 5.0
    assert abs(jump_new) < max(1e-3 * abs(jump_old), 2.0), (jump_old, jump_new)


def test_mesh_convergence_is_not_worse():
    """Largest |error| of the hookload gain at 5, 2, 1 m against 0.5 m, over sliding and
    at-rest cases of two wells: the element integral's is below the mid-point rule's at
    every length (the bench's numbers: 24 / 0.2 / 7.9 N against 102 / 53 / 33 N)."""
    worst = np.zeros((3, 2))
    for k in (2, 3):
        base = aotdrag.load_case(WELLS[k][1])
        for case in (base, base.replace(operation={"rop": 0.0})):
            def gain(h, case=case):
                c = case.replace(element_length=h)
                return _hookloads(c) - model.run(c).base.hookload
            ref = gain(0.5)[1]
            for i, h in enumerate((5.0, 2.0, 1.0)):
                worst[i] = np.maximum(worst[i], np.abs(gain(h) - ref))
    assert np.all(worst[:, 1] < worst[:, 0]), worst
    assert worst[1, 1] < 2.0          # 2 m, the family's element: well below a newton


def test_model_run_uses_the_element_integral():
    case = aotdrag.load_case(WELLS[2][1]).replace(operation={"rop": 0.0})
    res, mesh, op, zones, mu0 = _inputs(case)
    want = aot.mu_bar_elements(mesh.md, op.axial_speed, mesh.mu_s, mesh.mu_d, mesh.v0, zones,
                               outside=mu0)
    np.testing.assert_allclose(res.with_aot.mu_axial, want, rtol=1e-12, atol=1e-15)


def test_moving_fraction_is_the_length_beyond_the_edge_and_continuous():
    """The fraction of an element where the linear nodal amplitude exceeds the edge: exact
    against a fine sampling on generated profiles, and continuous as the edge moves (the
    frequency-domain model at rest weights Eq. 5 and the impending mu_s by it)."""
    rng = np.random.default_rng(3)
    for _ in range(20):
        a = np.abs(np.cumsum(rng.normal(0, 1, 40)))
        thr = rng.uniform(a.min(), a.max())
        got = aot.moving_fraction(a, thr)
        s = np.linspace(0, 1, 20001)[:, None]
        fine = ((1 - s) * a[None, :-1] + s * a[None, 1:]) > thr
        np.testing.assert_allclose(got, fine.mean(axis=0), atol=1e-4)
        # continuity: a tiny move of the edge moves the fractions by a tiny amount
        d = aot.moving_fraction(a, thr * (1 + 1e-9)) - got
        assert np.abs(d).max() < 1e-6
    assert aot.moving_fraction(np.array([0.0, 1.0, 1.0, 0.0]), 0.5).tolist() == \
        [0.5, 1.0, 0.5]
