"""The hybrid AOT model (aot/models/hybrid.py) against the coupled dynamics on cheap wells:
where the harmonic model signals its limits (several tools, the string at rest) it solves
in time on the frequency domain's reduced grid and agrees with ``aotdrag dynamic``; the
reduced grid converges; the automatic choice happens where it should and nowhere else.

The wells are short (2.7 km, a 1.5 km lateral, 4 m mesh) with weak tools (8-10 klbf), so
the vibration does not free the whole string (gains of 20-110 kN against friction budgets
several times larger). Measured tolerances (docs/aot-models.md, "Second round"): two tools
+0.44 % (the harmonic model +45 %), at rest -0.43 % (harmonic -19 %).
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest

import aotdrag
from aotdrag import model
from aotdrag.analysis.validation import compare_depth
from aotdrag.aot import models as aot_models
from aotdrag.aot.models import hybrid


def _well(friction="0.3", tools=((50, 8, 20),), rop=30, kop=300, lateral=1500,
          aot_model="hybrid"):
    """A build-and-lateral 6 3/4 in well, tools (m above the bit, klbf, Hz), slide."""
    return aotdrag.load_case(_text(friction, tools, rop, kop, lateral, aot_model))


def _text(friction="0.3", tools=((50, 8, 20),), rop=30, kop=300, lateral=1500,
          aot_model="hybrid"):
    """The YAML of :func:`_well`."""
    comps = ["  - {name: bit, length: 0.3 m, od: 6.75 in, id: 0 in, linear_mass: 100 kg/m}",
             ("  - {name: BHA, length: 20 m, od: 4.75 in, id: 2.75 in, "
              "linear_mass: 59.66 kg/m}")]
    dp = "od: 4.0 in, id: 3.0 in, tool_joint_od: 5.0 in, linear_mass: 30.26 kg/m"
    top = 20.3
    for i, (d, f, fr) in enumerate(tools):
        comps.append(f"  - {{name: DP {i}, length: {d - 1.5 - top:.1f} m, {dp}}}")
        comps.append(f"  - {{name: AOT {i + 1}, length: 3.0 m, od: 4.875 in, id: 2.0 in, "
                     f"linear_mass: 78.62 kg/m, aot: {{force: {f} klbf, frequency: {fr} Hz}}}}")
        top = d + 1.5
    comps.append(f"  - {{name: DP, length: to surface, {dp}}}")
    total = kop + 900 + lateral
    return (
        "name: cheap\ntrajectory:\n  generator: {kind: build_lateral, "
        f"kop: {kop} m, build_rate: 3 deg/30m, lateral_inclination: 90 deg, "
        f"total_md: {total} m, step: 30 m}}\nwellbore:\n"
        f"  - {{kind: cased, bottom: {kop + 600} m, inner_diameter: 6.875 in, friction: 0.2}}\n"
        f"  - {{kind: open, bottom: {total + 50} m, diameter: 6.75 in, friction: {friction}}}\n"
        "fluid: {density: 1.2 sg}\nstring:\n" + "\n".join(comps) + "\n"
        f"operation: {{mode: slide, bit_depth: {total - 5} m, wob: 5 klbf, rop: {rop} ft/h}}\n"
        f"model: {{string: soft, element_length: 4 m}}\naot_model: {aot_model}\n")


TWO_TOOLS = {"tools": ((50, 8, 16), (600, 8, 20))}
AT_REST = {"rop": 0}
#: one tool 150 m above the bit (quarter-wave ratio 2.4: no check fires); the default
#: well's tool, 50 m above the bit at 20 Hz, has 0.81 (``bit_resonance``)
AWAY = {"tools": ((150, 8, 20),)}


def _gain(case, kind="hybrid", **options):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        r = model.run(dataclasses.replace(case, aot_model=kind, aot_options=options))
    return r.with_aot.hookload - r.base.hookload, r


@pytest.fixture(scope="module")
def two_tools():
    case = _well(**TWO_TOOLS)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        ref = compare_depth(dataclasses.replace(case, aot_model="averaged"),
                            coupled_iterations=3).row["gain_dynamic_coupled_N"]
    return case, ref


def test_two_tools_agree_with_the_coupled_dynamics(two_tools):
    """Two tools at 16 and 20 Hz beat over a 0.25 s window: the RMS rule of the harmonic
    model is far off (+45 % measured), the hybrid's time-domain solve is not (+0.44 %)."""
    case, ref = two_tools
    g, res = _gain(case)
    assert res.warm_start.u is not None                 # it solved in time
    assert abs(g / ref - 1) < 0.02
    assert not any(w.code == "aot_model_limit" for w in res.warnings)
    g_h, _ = _gain(case, "harmonic")
    assert abs(g_h / ref - 1) > 0.2                     # what the switch is for


def test_the_reduced_grid_converges(two_tools):
    """The gain at 20, 40 and 80 elements per wavelength: the change halves at least with
    each refinement and the default (40) is within 0.5 % of the finest (measured +1.84 /
    +0.44 / +0.13 % of the dynamics)."""
    case, _ = two_tools
    g = [_gain(case, elements_per_wavelength=n)[0] for n in (20, 40, 80)]
    assert abs(g[2] - g[1]) < 0.5 * abs(g[1] - g[0])
    assert abs(g[1] / g[2] - 1) < 0.005


def test_at_rest_zone_and_gain_are_the_time_domains():
    """At rest (ROP 0) the describing function's zone is far off (147 m against the
    dynamics' 2.69 km on this well); the hybrid's one pass at the T&D's contact force
    gives the time domain's L and u_max on its reduced grid (within 2 % of ``aotdrag
    dynamic``'s at the case's mesh), and the coupled gain within 2 % (-0.43 % measured)."""
    from aotdrag.dynamics.string import simulate
    case = _well(**AT_REST)
    mesh = model.mesh_of(case)
    op = case.operation
    base = model.static_tnd(case, mesh, op)
    tools = [a for a in mesh.aots if a.active]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        out = hybrid.friction(aot_models.context("hybrid", mesh, op, base.contact_force,
                                                 tools))
        dyn = simulate(mesh, base, op)
        ref = compare_depth(dataclasses.replace(case, aot_model="averaged"),
                            coupled_iterations=3).row["gain_dynamic_coupled_N"]
    assert out.diagnostics["time_domain"] and "at_rest" in out.diagnostics["reasons"]
    z, t = out.zones[0], dyn.tools[0]
    assert abs(z.length_m / t.length_m - 1) < 0.02
    assert abs(z.u_max_m / t.u_max_m - 1) < 0.02
    g, _ = _gain(case)
    assert abs(g / ref - 1) < 0.02


@pytest.mark.parametrize("kw, expect", [
    (AWAY, ()),                                                      # Coulomb, one tool
    ({}, ("bit_resonance",)),
    (TWO_TOOLS, ("several_tools",)),
    (AT_REST, ("at_rest", "bit_resonance")),
    ({"friction": "{static: 0.33, dynamic: 0.28, v0: 0.03 m/s}", **AWAY}, ("static_peak",)),
    ({"tools": ((30, 8, 10),)}, ()),                                 # ratio 0.16
])
def test_the_automatic_choice(kw, expect):
    """The time domain where the harmonic model signals a limit, and only there; elsewhere
    the hybrid is the harmonic model exactly (same coefficients)."""
    ctx = _context(_well(**kw))
    assert tuple(hybrid.a_priori_reasons(ctx)) == expect
    if expect:
        return                              # the time-domain runs are the tests above
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        out = hybrid.friction(ctx)
        h = aot_models.get("harmonic").friction(
            dataclasses.replace(ctx, settings=aot_models.get("harmonic").settings()))
    assert out.diagnostics["time_domain"] is False and not out.diagnostics["reasons"]
    np.testing.assert_array_equal(out.mu_axial, h.mu_axial)


def _context(case, options=None):
    mesh = model.mesh_of(case)
    op = case.operation
    base = model.static_tnd(case, mesh, op)
    return aot_models.context("hybrid", mesh, op, base.contact_force,
                              [a for a in mesh.aots if a.active], options)


def test_the_bit_resonance_check_routes_the_near_bit_tool_to_the_time_domain():
    """A tool 50 m above the free bit at 20 Hz: the string below it near its quarter-wave
    resonance (4 f tau = 0.81). The harmonic model is +6.6 % of the coupled dynamics there
    (measured), the hybrid's time-domain solve -1.4 %: the check is what routes it."""
    case = _well()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        ref = compare_depth(dataclasses.replace(case, aot_model="averaged"),
                            coupled_iterations=3).row["gain_dynamic_coupled_N"]
    g, res = _gain(case)
    g_h, _ = _gain(case, "harmonic")
    assert res.warm_start.u is not None                 # it solved in time
    assert abs(g / ref - 1) < 0.03
    assert abs(g_h / ref - 1) > abs(g / ref - 1) + 0.03


def test_the_bit_resonance_ratio_is_the_quarter_wave_travel_time():
    """4 f tau scales with the frequency, grows with the tool's distance from the bit, and
    is 4 f sum(h / c) over the mesh below the tool (an independent sum over elements)."""
    from aotdrag.aot.models.hybrid import bit_resonance_ratio
    mesh = model.mesh_of(_well())
    tool = [a for a in mesh.aots if a.active]
    r = bit_resonance_ratio(mesh, tool)
    doubled = [dataclasses.replace(tool[0], frequency=2 * tool[0].frequency)]
    assert bit_resonance_ratio(mesh, doubled) == pytest.approx(2 * r, rel=1e-12)
    c = np.sqrt(np.asarray(mesh.ea) / np.asarray(mesh.mass))
    below = np.asarray(mesh.md[:-1]) >= tool[0].md - 1e-9
    expect = 4 * tool[0].frequency * np.sum(np.asarray(mesh.h)[below] / c[below])
    assert r == pytest.approx(expect, rel=0.05)          # the tool's element split apart
    far = model.mesh_of(_well(**AWAY))
    assert bit_resonance_ratio(far, [a for a in far.aots if a.active]) > 2 * r


def test_the_reduced_driver_reaches_the_dynamics_drivers_periodic_answer(two_tools):
    """The reduced driver (mean motion projected out, stop on the mean friction) and the
    dynamics' own driver (run to the periodic envelope) on the same grid give the same
    coupled gain, and from rest or from the harmonic solution at t = 0 (measured 0.02 %
    apart on the resonant well), in fewer windows."""
    case, _ = two_tools
    g, _ = _gain(case)
    g_p, _ = _gain(case, driver="periodic")
    g_s, _ = _gain(case, start="harmonic")
    assert abs(g / g_p - 1) < 0.005
    assert abs(g_s / g - 1) < 0.005
    ctx = _context(case)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        reduced = hybrid.friction(ctx).diagnostics["windows"]
        plain = hybrid.friction(dataclasses.replace(ctx, settings=hybrid.HybridSettings(
            driver="periodic"))).diagnostics["windows"]
    assert reduced < plain


def test_the_mean_balance_solve_is_k_u_equal_f():
    """static_mean solves the stiffness system of the problem's free nodes: K u = F with
    u = 0 at the fixed top (a dense assembly of K checks it)."""
    from aotdrag.aot.models.hybrid_solve import static_mean
    from aotdrag.dynamics.periodic import AxialProblem, Bar, Drive
    rng = np.random.default_rng(3)
    n = 12
    ea = rng.uniform(1e8, 5e8, n)
    problem = AxialProblem.build(Bar(rng.uniform(2, 6, n), ea, 30.0, 100.0, 0.3, 0.3),
                                 Drive(n // 2, 1e4, 60.0))
    force = rng.normal(0, 1e3, n + 1)
    u = static_mean(problem, force)
    K = np.zeros((n + 1, n + 1))
    for e, k in enumerate(problem.ke):
        K[e:e + 2, e:e + 2] += k * np.array([[1, -1], [-1, 1]])
    assert u[0] == 0.0
    np.testing.assert_allclose((K @ u)[1:], force[1:], rtol=1e-9, atol=1e-9 * abs(force).max())


def test_case_options_round_trip_and_bad_values_name_the_field():
    from aotdrag.aot.models.protocol import settings_from
    from aotdrag.errors import InputError
    text = _text(aot_model="{kind: hybrid, time_domain: always, start: harmonic, "
                 "elements_per_wavelength: 30, tol: 0.002, max_windows: 500}")
    case = aotdrag.load_case(text)
    s = settings_from(hybrid.HybridSettings, case.aot_options)
    assert (s.time_domain, s.start, s.elements_per_wavelength, s.tol, s.max_windows) == \
        ("always", "harmonic", 30, 0.002, 500)
    assert case.aot_model_settings()["elements_per_wavelength"] == 30
    for bad, field in (("time_domain: sometimes", "time_domain"),
                       ("elements_per_wavelength: 5", "elements_per_wavelength"),
                       ("tol: 0", "tol"), ("max_windows: 2.5", "max_windows"),
                       ("start: warm", "start")):
        with pytest.raises(InputError, match=field):
            aotdrag.load_case(_text(aot_model=f"{{kind: hybrid, {bad}}}"))
    for bad, field in (({"elements_per_wavelength": 0}, "elements_per_wavelength"),
                       ({"tol": 2.0}, "tol"), ({"max_windows": 1}, "max_windows"),
                       ({"driver": "fast"}, "driver")):
        with pytest.raises(InputError, match=field):
            hybrid.friction(_context(_well(**AWAY), bad))


def test_never_is_the_harmonic_model_and_bad_settings_name_the_field():
    case = _well(**TWO_TOOLS)
    g_never, r = _gain(case, time_domain="never")
    g_h, _ = _gain(case, "harmonic")
    assert g_never == pytest.approx(g_h, rel=1e-12)
    assert any(w.code == "aot_model_limit" for w in r.warnings)   # its warnings kept
    from aotdrag.errors import InputError
    with pytest.raises(InputError, match="time_domain"):
        _gain(case, time_domain="sometimes")


def test_common_period():
    assert hybrid.common_period([16, 20]) == pytest.approx(0.25)
    assert hybrid.common_period([22, 10, 26]) == pytest.approx(0.5)
    assert hybrid.common_period([14.1, 20.2]) == pytest.approx(10.0)


def _problem(case):
    """The hybrid's time-domain problem of ``case`` (its grid, from rest)."""
    ctx = _context(case)
    tools = [a for a in ctx.tools if a.force > 0]
    return hybrid._time_domain(ctx, ctx.settings, tools, None, None)[3]


def test_the_settled_driver_is_the_dynamics_driver_where_the_motion_is_periodic():
    """Where the per-window test stops it, the hybrid's driver with the block test
    (hybrid_solve.run_settled) gives the dynamics' driver's answer (same
    windows, same statistics window, to rounding); with the block test off always."""
    from aotdrag.aot.models.hybrid_solve import run_settled
    from aotdrag.dynamics.periodic import PeriodicOptions, run_periodic
    problem = _problem(_well(**AT_REST))
    plain = run_periodic(problem, PeriodicOptions(1e-3, 2, 2000), name="hybrid")
    for block in (0, 10**6):
        r = run_settled(problem, 1e-3, 2, 2000, block=block)
        assert r.periods == plain.periods and not r.stationary
        np.testing.assert_allclose(r.mean_friction, plain.mean_friction, rtol=1e-12,
                                   atol=1e-12 * np.max(np.abs(plain.mean_friction)))
        np.testing.assert_array_equal(r.envelope, plain.envelope)


def test_the_block_test_passes_a_steady_ripple_and_not_a_drift():
    """The stationarity test (hybrid_solve._Blocks): an envelope that alternates by 2 %
    from window to window about a fixed mean (not periodic in one window, steady) passes
    after two blocks; one that drifts by 0.1 % per window (a transient) never does, nor
    does a steady envelope whose total friction drifts."""
    from aotdrag.aot.models.hybrid_solve import _Blocks
    n, M, m = 5, 10, np.ones(5)

    def stats(env, fric):
        return (-env * np.ones(n), env * np.ones(n), np.zeros(n), -np.ones(n), np.ones(n),
                fric * M * np.ones(n), np.zeros(n), np.zeros(n))

    def first_pass(envs, frics, size=4):
        b = _Blocks(size, 1e-3)
        return next((k + 1 for k, (e, f) in enumerate(zip(envs, frics))
                     if b.add(stats(e, f), M, m)), None)

    k = np.arange(200)
    assert first_pass(1 + 0.02 * (-1.0) ** k, np.ones(200)) == 8
    assert first_pass(1 + 1e-3 * k, np.ones(200)) is None
    assert first_pass(np.ones(200), 1 + 1e-3 * k) is None


def test_at_rest_every_coupling_pass_starts_from_rest():
    """At rest the stuck string holds the tension its path left, so a pass started from
    another state settles elsewhere: each pass starts from rest, as the dynamics' passes
    do, and a previous state handed in changes nothing (bit for bit)."""
    case = _well(**AT_REST)
    ctx = _context(case)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        cold = hybrid.friction(ctx)
        rng = np.random.default_rng(1)
        ws = cold.warm_start
        other = dataclasses.replace(ws, u=ws.u + 1e-3 * rng.standard_normal(ws.u.size))
        warm = hybrid.friction(dataclasses.replace(ctx, warm_start=other))
    assert cold.diagnostics["time_domain"] and warm.diagnostics["time_domain"]
    np.testing.assert_array_equal(cold.mu_axial, warm.mu_axial)


def test_a_motion_that_does_not_repeat_answers_with_its_last_windows_means():
    """Sliding under Eq. 1's static peak with a weak tool the motion is self-excited: not
    periodic, nor steady to the block test. The answer is then the means of the last
    NOT_PERIODIC_TAIL windows, and says so: bit depths 1e-6 m apart give the same gain
    within 0.5 % (the last window alone moved it by 1.7 %: 69.7-70.9 kN)."""
    from aotdrag.aot.models import hybrid_solve
    case = _well(friction="{static: 0.33, dynamic: 0.28, v0: 0.03 m/s}", **AWAY)
    gains = []
    for eps in (0.0, 1e-6, 2e-6):
        g, r = _gain(case.replace(operation={"bit_depth": case.operation.bit_depth - eps}))
        gains.append(g)
        texts = [w.message for w in r.warnings if w.code == "not_converged"]
        assert any(f"means of its last {hybrid_solve.NOT_PERIODIC_TAIL} windows" in t
                   for t in texts), texts
    assert max(gains) - min(gains) < 5e-3 * np.mean(gains), gains


def test_a_collapsed_harmonic_solve_goes_to_the_time_domain_only_without_rotation():
    """The harmonic model falls back to the describing function where its H = 3 solve
    collapses; rotating, one and three harmonics agree (within 3 %, test_aot_models), so
    only a non-rotating fallback is a reason to solve in time."""
    slide = _well().operation
    rotating = dataclasses.replace(slide, mode="drill_rotating", rpm=60.0)
    assert rotating.rotary_speed > 0
    d = {"fallbacks": (0,), "tools": 1, "converged": True}
    assert hybrid.needs_time_domain(d, slide) == ["fallback"]
    assert hybrid.needs_time_domain(d, rotating) == []
