"""Damping beyond friction (issue 20): the mud's viscous shear, tool-joint contact and the
hook's compliance, in the time domain (the reference) and the frequency domain.

Closed forms: a uniform bar with uniform viscous damping c, held or on a spring-mass top,
a harmonic force F sin(omega t) at its free end; with kappa^2 = (rho A omega^2 -
i omega c)/EA the amplitude is U(x) = A cos(kappa x) + B sin(kappa x) with
EA U'(0) = (k - M omega^2) U(0) (held top: U(0) = 0) and EA U'(L) = F.
"""

import math

import numpy as np
import pytest

from aotdrag.dynamics import damping as dmp
from aotdrag.dynamics.harmonic import bar_from_elements, solve_tools
from aotdrag.dynamics.periodic import Bar, BarSolver, Drive, PeriodicOptions, simulate_bar
from aotdrag.errors import InputError

EA, RHO_A = 210e9 * 3.5e-3, 7850 * 3.5e-3      # a 5 in drill pipe body
C_WAVE = math.sqrt(EA / RHO_A)


def damped_bar(x, length, omega, force, c, hook=None):
    """|U(x)| of the module docstring's closed form (hook = (k, M) or None: held)."""
    kappa = np.sqrt((RHO_A * omega ** 2 - 1j * omega * c) / EA + 0j)
    if hook is None:
        a, b = 0.0, 1.0
    else:
        k, m = hook
        a, b = 1.0, (k - m * omega ** 2) / (EA * kappa)
    d_end = EA * kappa * (-a * np.sin(kappa * length) + b * np.cos(kappa * length))
    scale = force / d_end
    return np.abs(scale * (a * np.cos(kappa * x) + b * np.sin(kappa * x)))


def _time_domain(length, n, omega, force, c, hook=None, f_n=0.0, mu=0.0, dt=None,
                 periods=None):
    h = np.full(n, length / n)
    top = "fixed" if hook is None else "hook"
    solver = BarSolver(dt=dt, periodic=PeriodicOptions(tol=1e-5, max_periods=400,
                                                       fixed_periods=periods))
    return simulate_bar(Bar(h, EA, RHO_A, f_n, mu, mu, None, top, "free", c, hook),
                        Drive(n, force, omega), solver)


def _frequency_domain(length, n, omega, force, c, hook=None, f_n=0.0, mu=0.0,
                      harmonics=1):
    h = np.full(n, length / n)
    top = "fixed" if hook is None else "hook"
    bar = bar_from_elements(h, EA, RHO_A, f_n, mu, mu, top=top, damping=c, hook=hook)
    return solve_tools(bar, n, force, omega, harmonics)


# ---------------------------------------------------------------------------------------
# Physics of the terms
# ---------------------------------------------------------------------------------------

def test_wall_impedance_limits():
    mu, rho, omega = 0.02, 1200.0, 2 * math.pi * 15
    delta = float(dmp.stokes_layer(mu, rho, omega))
    # a wide gap: the Stokes layer, mu/delta, for a wall or a free plane alike
    for wall in ("fixed", "free"):
        z = complex(dmp.wall_impedance(mu, rho, omega, 100 * delta, wall))
        assert z.real == pytest.approx(mu / delta, rel=1e-9)
        assert z.imag == pytest.approx(mu / delta, rel=1e-9)   # added mass rho delta / 2
    # a thin slot: laminar Couette mu/g; a thin free layer moves with the wall (no damping)
    g = 1e-3 * delta
    assert complex(dmp.wall_impedance(mu, rho, omega, g, "fixed")).real == \
        pytest.approx(mu / g, rel=1e-6)
    assert complex(dmp.wall_impedance(mu, rho, omega, g, "free")).real < 1e-6 * mu / delta


def test_viscous_damping_per_length_and_power_law():
    mu, rho, omega = 0.02, 1200.0, 2 * math.pi * 15
    c = float(dmp.viscous_damping(0.127, 0.108, 0.2159, mu, rho, omega))
    # both walls far wider than delta (0.6 mm): pi (OD + ID) sqrt(rho mu omega / 2)
    assert c == pytest.approx(math.pi * (0.127 + 0.108) * math.sqrt(rho * mu * omega / 2),
                              rel=1e-6)
    # a power-law mud: the apparent viscosity at its own wall shear rate v_ref / delta
    from aotdrag.tnd.viscous import Rheology
    r = Rheology("power_law", n=0.6, k=0.5)
    mu_a = dmp.mud_viscosity(r, 1e-3, rho, omega)
    rate = dmp.REFERENCE_VELOCITY / float(dmp.stokes_layer(mu_a, rho, omega))
    assert mu_a == pytest.approx(0.5 * rate ** (0.6 - 1.0), rel=1e-9)


def test_hook_stiffness_series():
    k_line = dmp.line_stiffness(10, 0.035, 30.0)
    assert k_line == pytest.approx(10 * 1e11 * 0.4 * 0.035 ** 2 / 30.0)
    k = dmp.hook_stiffness(10, 0.035, 30.0, 5e7)
    assert 1 / k == pytest.approx(1 / k_line + 1 / 5e7)
    assert dmp.Damping(hook=True).top_spring(300e3)[1] == pytest.approx(300e3 / 9.80665)
    with pytest.raises(InputError, match="viscosity"):
        dmp.Damping(viscosity=0.0)


# ---------------------------------------------------------------------------------------
# Closed forms, both domains
# ---------------------------------------------------------------------------------------

LENGTH, N, OMEGA, FORCE, C = 300.0, 150, 2 * math.pi * 10, 10e3, 400.0


@pytest.mark.parametrize("hook", [None, (2e7, 3000.0)], ids=["held", "spring-mass"])
def test_damped_bar_closed_form_frequency_domain(hook):
    res = _frequency_domain(LENGTH, N, OMEGA, FORCE, C, hook)
    exact = damped_bar(res.s, LENGTH, OMEGA, FORCE, C, hook)
    assert np.max(np.abs(res.envelope - exact)) < 2e-3 * exact.max()


@pytest.mark.parametrize("hook", [None, (2e7, 3000.0)], ids=["held", "spring-mass"])
def test_damped_bar_closed_form_time_domain(hook):
    res = _time_domain(LENGTH, N, OMEGA, FORCE, C, hook)
    assert res.converged
    exact = damped_bar(res.s, LENGTH, OMEGA, FORCE, C, hook)
    assert np.max(np.abs(res.envelope - exact)) < 5e-3 * exact.max()
    # no friction: the tool's work is the viscous dissipation
    assert res.excitation_work == pytest.approx(-res.viscous_work, rel=1e-3)


def test_top_spring_mass_dynamic_stiffness():
    """A spring-mass top of dynamic stiffness k - M omega^2 = 0 (tuned) leaves the top
    free; one of infinite stiffness holds it: both against the closed form."""
    m = 2000.0
    tuned = (m * OMEGA ** 2, m)
    res = _frequency_domain(LENGTH, N, OMEGA, FORCE, C, tuned)
    free = damped_bar(res.s, LENGTH, OMEGA, FORCE, C, (0.0, 0.0))
    assert np.max(np.abs(res.envelope - free)) < 2e-3 * free.max()
    stiff = _frequency_domain(LENGTH, N, OMEGA, FORCE, C, (1e13, 0.0))
    held = damped_bar(stiff.s, LENGTH, OMEGA, FORCE, C)
    assert np.max(np.abs(stiff.envelope - held)) < 2e-3 * held.max()


# ---------------------------------------------------------------------------------------
# With friction: energy balance, convergence, the two domains
# ---------------------------------------------------------------------------------------

F_N, MU = 150.0, 0.3


def test_energy_balance_friction_viscous_hook():
    res = _time_domain(LENGTH, N, OMEGA, FORCE, C, (2e7, 3000.0), F_N, MU)
    assert res.converged
    assert res.friction_work < 0 and res.viscous_work < 0
    # per period: tool = friction + viscous dissipation (the hook spring stores, returns)
    assert res.excitation_work == pytest.approx(-(res.friction_work + res.viscous_work),
                                                rel=2e-3)


def test_convergence_time_step_and_mesh():
    """Halving the step and refining the mesh twice move the envelope by < 0.2 % of its
    peak (the periodic-regime tolerance's order): mesh- and step-converged."""
    hook = (2e7, 3000.0)
    base = _time_domain(LENGTH, 60, OMEGA, FORCE, C, hook, F_N, MU)
    runs = [_time_domain(LENGTH, 60, OMEGA, FORCE, C, hook, F_N, MU, dt=0.5 * base.dt),
            _time_domain(LENGTH, 120, OMEGA, FORCE, C, hook, F_N, MU),
            _time_domain(LENGTH, 240, OMEGA, FORCE, C, hook, F_N, MU)]
    for r in runs:
        assert r.converged
        on_base = np.interp(base.s, r.s, r.envelope)
        assert np.max(np.abs(on_base - base.envelope)) < 2e-3 * base.u_max


def test_damping_moves_both_domains_alike():
    """With friction, the damping's change of the tool amplitude agrees between the
    time domain and the frequency domain (H = 5)."""
    out = {}
    for c in (0.0, 3 * C):
        t = _time_domain(LENGTH, N, OMEGA, FORCE, c or None, None, F_N, MU)
        f = _frequency_domain(LENGTH, N, OMEGA, FORCE, c or None, None, F_N, MU,
                              harmonics=5)
        out[c] = (t.u_max, f.u_max)
    drop_t = out[3 * C][0] / out[0.0][0]
    drop_f = out[3 * C][1] / out[0.0][1]
    assert drop_t < 0.97 and drop_f < 0.97
    assert abs(drop_f / drop_t - 1) < 0.02


def test_no_damping_is_bit_identical():
    a = _time_domain(LENGTH, 60, OMEGA, FORCE, None, None, F_N, MU, periods=20)
    b = _time_domain(LENGTH, 60, OMEGA, FORCE, np.zeros(60), None, F_N, MU, periods=20)
    assert np.array_equal(a.envelope, b.envelope)
    assert a.viscous_work == 0.0


# ---------------------------------------------------------------------------------------
# The case file's damping: block
# ---------------------------------------------------------------------------------------

def _case(block, rig=""):
    from test_limits_wells import lateral_text

    import aotdrag
    return aotdrag.load_case(lateral_text(total_md=2500.0, kop=500.0, aot_model="harmonic")
                             + block + rig)


def test_case_damping_block_and_refusals():
    assert _case("").damping is None
    assert _case("damping: off\n").damping is None
    rec = _case("damping: recommended\n", "rig: {lines: 12}\n").damping
    assert rec.mud and rec.hook and rec.joint_force == dmp.RECOMMENDED_JOINT_FORCE
    assert rec.lines == 12
    d = _case("damping: {mud: true, viscosity: 20 cP, tool_joint_force: 0.5 kN, "
              "hook: true, hook_stiffness: 1e7 N/m}\n").damping
    assert d.viscosity == pytest.approx(0.02) and d.joint_force == pytest.approx(500.0)
    assert d.top_spring(0.0) == (1e7, dmp.DEFAULT_BLOCK_MASS)
    # the AOT model reads the same object as the dynamics
    from aotdrag.aot.models import context
    c = _case("damping: recommended\n")
    from aotdrag import model
    mesh = model.mesh_of(c)
    ctx = context("harmonic", mesh, c.operation, np.zeros(mesh.n), [], c.aot_options)
    assert ctx.settings.damping is c.damping and c.damping.mud
    with pytest.raises(InputError) as e:
        _case("damping: {mud: true, mudd: 1}\n")
    assert "damping.mudd" in str(e.value.field) + e.value.message
    with pytest.raises(InputError) as e:
        _case("damping: {tool_joint_force: -5 N}\n")
    assert e.value.field == "damping.tool_joint_force" and e.value.line is not None


def test_optimiser_flag_rule():
    from aotdrag.aot.zone import Zone
    top = Zone("agitator", 138.0, zone_top_m=0.0, zone_bottom_m=6500.0, whole_string=True)
    low = Zone("agitator", 6200.0, zone_top_m=5400.0, zone_bottom_m=6500.0)
    calls = []

    def damped(value):
        return lambda: calls.append(value) or value

    w = dmp.wave_travel_warning(None, [top], 0.0, 30e3, damped(38e3))
    assert w[0] == dmp.UNDAMPED_WAVE_TRAVEL and w[3] == pytest.approx(38 / 30 - 1)
    # a gain that barely moves with damping (a sliding lateral's whole-string zone)
    assert dmp.wave_travel_warning(None, [top], 0.0, 100e3, damped(98e3)) is None
    assert dmp.wave_travel_warning(dmp.Damping(hook=True), [top], 0.0, 30e3,
                                   damped(20e3)) is not None
    # damped already, or the zone stays below the top: no rerun, no warning
    n = len(calls)
    assert dmp.wave_travel_warning(dmp.Damping(mud=True), [top], 0.0, 30e3, damped(1)) is None
    assert dmp.wave_travel_warning(None, [low], 0.0, 30e3, damped(1)) is None
    assert len(calls) == n


def test_optimiser_reports_the_flag():
    from aotdrag.analysis.optimize import optimize_position
    from aotdrag.analysis.placement import Constraints
    c = _case("")
    o = optimize_position(c, positions=[300.0], objective="hookload", screen=False,
                          constraints=Constraints(min_above_bit=None, max_above_bit=None,
                                                  min_inclination=None), limits=())
    assert "warnings" in o.to_dict()
    res = aotdrag_run(o.best_case)
    z = dmp.reaches_top(res.aot, float(res.mesh.md[0]))
    d = aotdrag_run(o.best_case.replace(aot_options={
        **o.best_case.aot_options, "damping": dmp.recommended(c.mud, c.fluid_density)}))
    shift = (d.hookload - d.base.hookload) / (res.hookload - res.base.hookload) - 1
    flagged = [w for w in o.warnings if w["code"] == dmp.UNDAMPED_WAVE_TRAVEL]
    assert bool(flagged) == (z is not None and abs(shift) > dmp.WAVE_TRAVEL_SHIFT)


def aotdrag_run(case):
    from aotdrag import model
    return model.run(case)


def test_case_damping_reaches_model_and_dynamics_alike():
    """``damping: recommended`` on a short lateral: ``aotdrag dynamic``'s comparison runs
    the dynamics with it (viscous work, the hook on top) and the harmonic model's gain
    stays within 5 % of the dynamics' (the T&D with their mu_effective)."""
    from aotdrag.analysis.validation import compare_depth
    c = _case("damping: recommended\n")
    cmp = compare_depth(c, coupled_iterations=0)
    dyn, row = cmp.dynamic, cmp.row
    assert dyn.top == "hook" and dyn.hook[1] == dmp.DEFAULT_BLOCK_MASS
    assert dyn.damping["mud"] and dyn.damping["joint_force_N"] == dmp.RECOMMENDED_JOINT_FORCE
    from aotdrag.cli.dynamic import dynamic_json
    assert dynamic_json(c, cmp)["damping"] == dyn.damping
    assert dyn.viscous_work < 0
    assert dyn.excitation_work == pytest.approx(-(dyn.friction_work + dyn.viscous_work),
                                                rel=1e-2)
    assert abs(row.gain_averaged_N / row.gain_dynamic_tnd_N - 1) < 0.05
