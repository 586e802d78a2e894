"""The hybrid model's time-domain solve with the case's damping beyond friction (issue 20):
the mud's viscous shear, tool-joint contact and the hook's spring-mass top enter its
reduced grid as they enter the coupled dynamics (:func:`aotdrag.dynamics.string.simulate`).

Against the coupled dynamics with the same damping (cheap 2.7 km well of
tests/test_hybrid.py, the tool in the vertical 150 m below the rotary table, where the
gain rests on waves reflected at the top), against a closed form (a frictionless uniform
vertical string, viscous damping, a spring-mass top), by the energy balance of the reduced
driver, and bit for bit against today's answer without damping. Measured in
docs/aot-models.md, "Damping in the hybrid's time domain (issue 20)".
"""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np
import pytest
from test_hybrid import _context, _well

import aotdrag
from aotdrag import model
from aotdrag.analysis.validation import compare_depth
from aotdrag.aot import models as aot_models
from aotdrag.aot.models import hybrid
from aotdrag.dynamics import damping as dmp

#: the tool 2,550 m above the bit of the 2.7 km well: MD 150 m, in the vertical
VERTICAL = {"tools": ((2550, 8, 20),)}
#: each part alone and all three; the mud at 50 cP (1 cP moves this well by 1.5 % only)
PARTS = {"mud": {"mud": True, "viscosity": 0.05},
         "joints": {"joint_force": dmp.RECOMMENDED_JOINT_FORCE},
         "hook": {"hook": True},
         "all": {"mud": True, "viscosity": 0.05,
                 "joint_force": dmp.RECOMMENDED_JOINT_FORCE, "hook": True}}


def _damping(case, part):
    return None if part == "off" else dmp.Damping(
        fluid_density=case.fluid_density, rheology=case.mud, **PARTS[part])


def _with(case, kind, damping, **options):
    return dataclasses.replace(case, aot_model=kind, aot_options={
        **options, **({} if damping is None else {"damping": damping})})


def _gain(case):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        r = model.run(case)
    return r.with_aot.hookload - r.base.hookload, r


@pytest.fixture(scope="module")
def vertical():
    """Per setting: (hybrid's coupled gain, the coupled dynamics' gain), N."""
    case = _well(**VERTICAL)
    out = {}
    for part in ("off", *PARTS):
        d = _damping(case, part)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            ref = compare_depth(_with(case, "averaged", d), coupled_iterations=3)
        out[part] = (_gain(_with(case, "hybrid", d, time_domain="always"))[0],
                     ref.row["gain_dynamic_coupled_N"])
    return out


@pytest.mark.parametrize("part", ["off", *PARTS])
def test_each_part_agrees_with_the_coupled_dynamics(vertical, part):
    """The hybrid's time-domain gain within 3 % of the coupled dynamics with the same
    damping (measured +1.1 to +1.9 %), and it moves with each part as the dynamics do
    (the shift from friction only within 1 point; the dynamics move by -3.4 % with the
    joints, -9.4 % with 50 cP mud, -10.7 % with the hook, -15.4 % with all three:
    a hybrid that dropped the damping would be off by as much)."""
    g, ref = vertical[part]
    assert abs(g / ref - 1) < 0.03
    if part == "off":
        return
    g0, ref0 = vertical["off"]
    shift_h, shift_d = g / g0 - 1, ref / ref0 - 1
    assert abs(shift_d) > (0.02 if part == "joints" else 0.05)
    assert abs(shift_h - shift_d) < 0.01


def test_both_drivers_and_the_frequency_domain_read_the_damping():
    """The dynamics' own driver (``driver: periodic``) and the reduced one give the same
    damped gain; ``time_domain: never`` (and ``auto`` here, no limit signalled without
    tool-joint contact) is the harmonic model with the same damping, exactly, which
    differs from the undamped one."""
    case = _well(**VERTICAL)
    d = _damping(case, "all")
    g_r, _ = _gain(_with(case, "hybrid", d, time_domain="always"))
    g_p, _ = _gain(_with(case, "hybrid", d, time_domain="always", driver="periodic"))
    assert abs(g_p / g_r - 1) < 0.005
    d = dataclasses.replace(d, joint_force=0.0)
    g_h, _ = _gain(_with(case, "harmonic", d))
    g_h0, _ = _gain(_with(case, "harmonic", None))
    assert abs(g_h / g_h0 - 1) > 0.1
    for mode in ("never", "auto"):
        g, _ = _gain(_with(case, "hybrid", d, time_domain=mode))
        assert g == pytest.approx(g_h, rel=1e-12)
        out = hybrid.friction(_context(case, {"time_domain": mode, "damping": d}))
        assert out.diagnostics["time_domain"] is False


def test_joint_contact_at_a_tool_routes_to_the_time_domain():
    """With tool-joint contact on, a tool where the T&D has no contact (the vertical) is
    outside the harmonic model's verified range (``joint_contact``; measured 7.3 % short on
    the issue's lateral): ``auto`` solves in time there and gives ``always``'s answer;
    without joints, or with the tool in the lateral, it does not."""
    vertical, lateral = _well(**VERTICAL), _well(tools=((150, 8, 20),))
    joints = _damping(vertical, "joints")
    assert "joint_contact" in hybrid.a_priori_reasons(_context(vertical, {"damping": joints}))
    for case, d in ((vertical, _damping(vertical, "hook")), (lateral, joints)):
        assert "joint_contact" not in hybrid.a_priori_reasons(_context(case, {"damping": d}))
    g_auto, _ = _gain(_with(vertical, "hybrid", joints))
    g_td, _ = _gain(_with(vertical, "hybrid", joints, time_domain="always"))
    g_h, _ = _gain(_with(vertical, "harmonic", joints))
    assert g_auto == pytest.approx(g_td, rel=1e-12)
    assert g_auto != pytest.approx(g_h, rel=1e-3)


def test_damping_off_is_todays_hybrid(monkeypatch):
    """Without damping (no block, ``off``, or a block with nothing on) the time-domain
    solve is today's bit for bit: a held top, no viscous term, the T&D's contact force
    (today's construction of the bar substituted for :func:`hybrid.time_domain_bar`)."""
    from aotdrag.dynamics.periodic import Bar
    ctx = _context(_well(**VERTICAL), {"time_domain": "always"})
    out = hybrid.friction(ctx)
    assert out.diagnostics["td_top"] == "fixed"
    assert out.diagnostics["td_work_J"][2] == 0.0
    for off in (dmp.Damping(), dmp.Damping(joint_force=0.0, hook=False)):
        other = hybrid.friction(dataclasses.replace(
            ctx, settings=dataclasses.replace(ctx.settings, damping=off)))
        np.testing.assert_array_equal(other.mu_axial, out.mu_axial)
        np.testing.assert_array_equal(other.warm_start.u, out.warm_start.u)

    def today(mesh, op, grid, damping, omega):
        return grid, Bar(grid.h, grid.ea, grid.mass, grid.contact_force, grid.mu_s,
                         grid.mu_d, grid.v0, "fixed", "free")
    hooked = dataclasses.replace(ctx, settings=dataclasses.replace(
        ctx.settings, damping=_damping(_well(**VERTICAL), "hook")))
    damped = hybrid.friction(hooked)
    assert not np.array_equal(damped.mu_axial, out.mu_axial)
    monkeypatch.setattr(hybrid, "time_domain_bar", today)
    then = hybrid.friction(ctx)
    np.testing.assert_array_equal(then.mu_axial, out.mu_axial)
    np.testing.assert_array_equal(then.warm_start.u, out.warm_start.u)
    # today's bar drops the hook: the damped solve falls back onto the undamped answer
    np.testing.assert_array_equal(hybrid.friction(hooked).mu_axial, out.mu_axial)


@pytest.mark.parametrize("part", ["mud", "joints", "hook", "all"])
def test_energy_balance_of_the_damped_time_domain(part):
    """Per window of the reduced driver: the tools' work = friction + viscous
    dissipation (within 1 % at the hybrid's tolerance; the hook's spring stores and
    returns); the viscous work is < 0 with the mud and exactly 0 without."""
    case = _well(**VERTICAL)
    ctx = _context(case, {"time_domain": "always", "damping": _damping(case, part)})
    out = hybrid.friction(ctx)
    tool, fric, visc = out.diagnostics["td_work_J"]
    assert out.diagnostics["periodic"]
    assert tool > 0 and fric < 0
    assert abs(tool + fric + visc) < 1e-2 * tool
    assert (visc < 0) if PARTS[part].get("mud") else (visc == 0.0)
    assert out.diagnostics["td_top"] == ("hook" if PARTS[part].get("hook") else "fixed")


def test_reduced_driver_energy_balance_tight():
    """The reduced driver on the hybrid's own damped problem, run to a tight tolerance:
    tool work = friction + viscous work to 1e-3, and its answer is the dynamics' driver's
    (run_periodic) on the same problem (mean friction within 0.1 % of its total)."""
    from aotdrag.aot.models.hybrid_solve import ReducedOptions, run_reduced
    from aotdrag.dynamics.periodic import AxialProblem, Drive, PeriodicOptions, run_periodic
    case = _well(**VERTICAL)
    ctx = _context(case, {"damping": _damping(case, "all")})
    tools = list(ctx.tools)
    grid = hybrid.time_domain_grid(ctx.mesh, ctx.contact_force, ctx.mu_axial, tools,
                                   ctx.operation, hybrid.HYBRID_ELEMENTS_PER_WAVELENGTH)
    omega = np.array([a.omega for a in tools])
    grid, bar = hybrid.time_domain_bar(ctx.mesh, ctx.operation, grid, ctx.settings.damping,
                                       omega)
    assert bar.top == "hook" and bar.damping is not None
    problem = AxialProblem.build(bar, Drive(grid.tool_nodes, [a.force for a in tools], omega,
                                            float(ctx.operation.axial_speed)),
                                 mu_reference=grid.mu_ref, tool_field="tools")
    assert problem.k_top > 0 and problem.damping is not None
    r = run_reduced(problem, ReducedOptions(tol=1e-5, max_windows=3000))
    assert r.converged
    assert r.viscous_work < 0
    assert abs(r.excitation_work + r.friction_work + r.viscous_work) < \
        1e-3 * r.excitation_work
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        p = run_periodic(problem, PeriodicOptions(tol=1e-5, max_periods=3000))
    total = np.sum(p.mean_friction * problem.nodes.trib)
    assert abs(np.sum(r.mean_friction * problem.nodes.trib) / total - 1) < 1e-3


def test_the_mean_balance_with_the_hook_spring():
    """static_mean (the projection's K u = F) with a hook: the spring k_top on the free
    top node's diagonal (a dense assembly checks it)."""
    from aotdrag.aot.models.hybrid_solve import static_mean
    from aotdrag.dynamics.periodic import AxialProblem, Bar, Drive
    rng = np.random.default_rng(5)
    n = 10
    problem = AxialProblem.build(Bar(rng.uniform(2, 6, n), rng.uniform(1e8, 5e8, n), 30.0,
                                     100.0, 0.3, 0.3, None, "hook", "free", 50.0,
                                     (3e7, 2000.0)), Drive(n // 2, 1e4, 60.0))
    force = rng.normal(0, 1e3, n + 1)
    u = static_mean(problem, force)
    K = np.zeros((n + 1, n + 1))
    for e, k in enumerate(problem.ke):
        K[e:e + 2, e:e + 2] += k * np.array([[1, -1], [-1, 1]])
    K[0, 0] += 3e7
    assert u[0] != 0.0
    np.testing.assert_allclose(K @ u, force, rtol=1e-9, atol=1e-9 * abs(force).max())


# ---------------------------------------------------------------------------------------
# Closed form: a frictionless uniform vertical string
# ---------------------------------------------------------------------------------------

PIPE = "od: 4.0 in, id: 3.0 in, linear_mass: 30.26 kg/m"
VISCOSITY, K_HOOK, BLOCK = 2.0, 1.2e7, 50e3


def _vertical_text(damping):
    return ("name: vertical\ntrajectory:\n  generator: {kind: vertical, total_md: 600 m, "
            "step: 30 m}\nwellbore:\n  - {kind: cased, bottom: 650 m, inner_diameter: 8.5 in, "
            "friction: 0.2}\nfluid: {density: 1.2 sg}\nstring:\n"
            f"  - {{name: bit, length: 0.5 m, {PIPE}}}\n"
            f"  - {{name: DP low, length: 198 m, {PIPE}}}\n"
            f"  - {{name: AOT, length: 3.0 m, {PIPE}, aot: {{force: 8 klbf, frequency: 10 Hz}}}}\n"
            f"  - {{name: DP, length: to surface, {PIPE}}}\n"
            "operation: {mode: slide, bit_depth: 595 m, wob: 0 klbf, rop: 30 ft/h, "
            f"block_weight: {BLOCK / 1e3:g} kN}}\n"
            "model: {string: soft, element_length: 5 m}\n"
            "aot_model: {kind: hybrid, time_domain: always}\n" + damping)


def uniform_bar(x, length, x_tool, omega, force, c, ea, rho_a, top=None):
    """|U(x)| of a uniform bar (EA, rho A, viscous c per length) under F sin(omega t) at
    ``x_tool``, free at ``length``, held at 0 or on a spring-mass top ``(k, M)``:
    U = s (a cos kx + b sin kx) above the tool with EA U'(0) = (k - M omega^2) U(0),
    d cos k(L - x) below it, U continuous and EA [U'] = -F at the tool; kappa^2 =
    (rho A omega^2 - i omega c) / EA."""
    kappa = np.sqrt((rho_a * omega ** 2 - 1j * omega * c) / ea + 0j)
    a, b = (0.0, 1.0) if top is None else (1.0, (top[0] - top[1] * omega ** 2) / (ea * kappa))
    kt, kb = kappa * x_tool, kappa * (length - x_tool)
    lhs = np.array([[a * np.cos(kt) + b * np.sin(kt), -np.cos(kb)],
                    [ea * kappa * (-a * np.sin(kt) + b * np.cos(kt)), -ea * kappa * np.sin(kb)]])
    s, d = np.linalg.solve(lhs, [0.0, force])
    return np.abs(np.where(x <= x_tool, s * (a * np.cos(kappa * x) + b * np.sin(kappa * x)),
                           d * np.cos(kappa * (length - x))))


@pytest.mark.parametrize("hook", [False, True], ids=["held", "spring-mass"])
def test_frictionless_string_closed_form(hook):
    """No wall contact (a vertical soft string), the mud's viscous damping (D1) at 2 Pa s
    and a held top or the hook's spring-mass top (1.2e7 N/m, the 50 kN block): the
    hybrid's U(x) is the closed form's, whose top is the dynamic stiffness
    k - M omega^2 (within 1 % at the tool and 2 % rms; the other top's closed form is
    > 20 % away). The tools' work is all viscous."""
    block = f"damping: {{mud: true, viscosity: {VISCOSITY * 1e3:g} cP" + (
        f", hook: true, hook_stiffness: {K_HOOK:g} N/m}}\n" if hook else "}\n")
    case = aotdrag.load_case(_vertical_text(block))
    mesh, op = model.mesh_of(case), case.operation
    base = model.static_tnd(case, mesh, op)
    assert not np.any(base.contact_force > 0)
    tool = [a for a in mesh.aots if a.active]
    ctx = aot_models.context("hybrid", mesh, op, base.contact_force, tool, case.aot_options)
    out = hybrid.friction(ctx)
    assert out.diagnostics["periodic"]
    a = tool[0]
    c = float(dmp.viscous_damping(4 * 0.0254, 3 * 0.0254, 8.5 * 0.0254, VISCOSITY,
                                  case.fluid_density, a.omega))
    top = (K_HOOK, BLOCK / 9.80665)
    length, x, xt = mesh.md[-1] - mesh.md[0], mesh.md_e - mesh.md[0], a.md - mesh.md[0]

    def exact(t):
        return uniform_bar(x, length, xt, a.omega, a.force, c, mesh.ea[0], mesh.mass[0], t)
    want, other = exact(top if hook else None), exact(None if hook else top)
    at_tool = uniform_bar(np.array([xt]), length, xt, a.omega, a.force, c, mesh.ea[0],
                          mesh.mass[0], top if hook else None)[0]
    assert out.zones[0].u_max_m == pytest.approx(at_tool, rel=0.01)
    rms = math.sqrt(np.mean(want ** 2))
    assert math.sqrt(np.mean((out.displacement - want) ** 2)) < 0.02 * rms
    assert math.sqrt(np.mean((other - want) ** 2)) > 0.2 * rms
    tool_w, fric_w, visc_w = out.diagnostics["td_work_J"]
    assert fric_w == 0.0 and visc_w == pytest.approx(-tool_w, rel=2e-3)


# ---------------------------------------------------------------------------------------
# The optimiser's warning with the hybrid
# ---------------------------------------------------------------------------------------

def test_optimiser_says_undamped_wave_travel_with_the_hybrid():
    """``undamped_wave_travel`` on the tool in the vertical with the hybrid's time-domain
    solve: its zone reaches the top, and ``damping: recommended`` moves its gain by
    more than 5 % (measured -15 %) only because the hybrid reads the damping; with the
    mud on, no warning."""
    from aotdrag.analysis.optimize import optimize_position
    from aotdrag.analysis.placement import Constraints
    case = _with(_well(**VERTICAL), "hybrid", None, time_domain="always")
    free = Constraints(min_above_bit=None, max_above_bit=None, min_inclination=None)

    def search(c):
        return optimize_position(c, positions=[2550.0], objective="hookload", screen=False,
                                 constraints=free, limits=())
    o = search(case)
    res = model.run(o.best_case)
    assert dmp.reaches_top(res.aot, float(res.mesh.md[0])) is not None
    rec = dmp.recommended(case.mud, case.fluid_density)
    d = model.run(o.best_case.replace(aot_options={**o.best_case.aot_options,
                                                   "damping": rec}))
    shift = (d.hookload - d.base.hookload) / (res.hookload - res.base.hookload) - 1
    assert abs(shift) > dmp.WAVE_TRAVEL_SHIFT
    assert [w["code"] for w in o.warnings].count(dmp.UNDAMPED_WAVE_TRAVEL) == 1
    damped = search(case.replace(aot_options={**case.aot_options, "damping": rec}))
    assert dmp.UNDAMPED_WAVE_TRAVEL not in [w["code"] for w in damped.warnings]
