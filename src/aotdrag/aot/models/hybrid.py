"""The hybrid AOT model (``aot_model: hybrid``): the frequency domain where it is verified,
a reduced time-domain solve where it signals it is not.

The ``harmonic`` model (:mod:`.harmonic`) solves U(x) by harmonic balance with kinetic
Coulomb friction and combines several tools by an RMS rule. It says when a case is outside
what it was verified on (its model-limit checks, ``AotFriction.diagnostics``): Eq. 1's
static peak on a sliding string (``static_peak``: the velocity weakening dmu/dv < 0 near
V_g0 feeds the waves in the far tail, which no Coulomb U(x) carries), several tools
(``tools`` > 1: tools at different frequencies beat, and the slips add in time, not by a
rule), a multi-harmonic solve that collapsed (``fallbacks``) or did not converge, and the
string at rest (no slip, no rotation: the describing function's zone is 36 % long, see
``docs/aot-models.md``, "The single harmonic in the quasi-static limit"). One more check
is this model's own: the string below the lowest tool near its quarter-wave resonance
with the free bit (``bit_resonance``, :func:`bit_resonance_ratio`), where the harmonic
model was measured at the edge of 5 % (near-bit tools on 3D wells, docs/aot-models.md,
"Third round"), and with the case's tool-joint contact a tool where that contact is the
only load (``joint_contact``: a tool in the vertical, measured 7.3 % short).

There, and only there (``time_domain: auto``), this model integrates Eq. 3 with the exact
Eq. 1 friction (the explicit central-difference kernel with node-local stick/slip
projection of :mod:`aotdrag.dynamics.periodic`, the physics of ``aotdrag dynamic``) on a
grid coarser than the reference's (:data:`HYBRID_ELEMENTS_PER_WAVELENGTH` elements per
shortest excitation wavelength against the reference's 40 or the case's mesh), over the
tools' common period (by the reduced driver of :mod:`.hybrid_solve`: the slow mean
motion projected out at the start, a stop on the window-mean friction the T&D reads; with
velocity weakening by the dynamics' own driver), started from rest or from the harmonic
solution synthesised at t = 0
(u = Re sum_k U_k, u' = Re sum_k i k omega U_k, summed over the tools; the harmonic
balance and the kernel share the excitation F_e sin(omega t)), and on the coupling's later
passes from the previous pass's periodic state. The coefficient change per element is the
window mean of the relative friction over the node's lumped normal force (the rule the
dynamics' coupling uses, :func:`aotdrag.dynamics.lumping.coefficient_change`), and the
zones (L, u_max) are read from the envelope as the dynamics reads them. The model is
coupled to the T&D as ``harmonic`` is (:func:`.coupling.fixed_point`).

``time_domain: always`` forces the time-domain solve, ``never`` returns the harmonic
model's answer (with its warnings).

The case's damping beyond friction (``damping:``, :mod:`aotdrag.dynamics.damping`) is read
by both branches as the coupled dynamics read it: the harmonic solve gets it as the
``harmonic`` model does, the time-domain solve maps it onto its own reduced grid
(:func:`time_domain_bar`: the mud's viscous damping per element, the tool joints' minimum
normal load, the hook's spring-mass top), for the reduced driver and the dynamics' driver
alike (docs/aot-models.md, "Damping in the hybrid's time domain (issue 20)").
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from ...errors import InputError
from . import harmonic
from .parameters import limit_warning, parameter
from .protocol import AotContext, AotFriction, AotModel

__all__ = [
    "CASE_OPTIONS",
    "HYBRID_ELEMENTS_PER_WAVELENGTH",
    "HYBRID_TOL",
    "MODEL",
    "RESONANCE_BAND",
    "HybridSettings",
    "HybridWarmStart",
    "a_priori_reasons",
    "bit_resonance_ratio",
    "common_period",
    "friction",
    "hybrid_straight",
    "needs_time_domain",
    "time_domain_bar",
    "time_domain_grid",
]

#: The keys of a case's ``aot_model:`` mapping (``aotdrag.case``) that set
#: :class:`HybridSettings` (docs/case-file.md).
CASE_OPTIONS = ("time_domain", "start", "elements_per_wavelength", "tol", "max_windows")
#: Elements per shortest excitation wavelength of the reduced time-domain grid.
HYBRID_ELEMENTS_PER_WAVELENGTH = parameter("hybrid", "elements_per_wavelength")
#: Periodic-regime tolerance of the reduced time-domain solve (relative envelope change
#: per window, as the dynamics' test).
HYBRID_TOL = parameter("hybrid", "tol")
#: Most windows of one reduced time-domain solve.
HYBRID_MAX_WINDOWS = int(parameter("hybrid", "max_windows"))
#: Windows whose end state the reduced driver projects onto the mean balance
#: (:mod:`.hybrid_solve`), and the first of them on a first pass (on a warm pass: 2).
HYBRID_PROJECTION_WINDOWS = int(parameter("hybrid", "projection_windows"))
HYBRID_PROJECTION_START = int(parameter("hybrid", "projection_start"))
HYBRID_PROJECTION_WARM = int(parameter("hybrid", "projection_windows_warm"))
#: The band of the lowest tool's quarter-wave ratio (:func:`bit_resonance_ratio`) where
#: the harmonic model is outside what it was verified on (``bit_resonance``).
RESONANCE_BAND = (parameter("hybrid", "resonance_low"), parameter("hybrid", "resonance_high"))


@dataclass(frozen=True)
class HybridSettings:
    """harmonics, eta, gain, constants : those of the ``harmonic`` model it starts from
    (:class:`.harmonic.HarmonicSettings`). time_domain : ``"auto"`` (the time-domain solve
    where :func:`needs_time_domain` says so), ``"always"`` or ``"never"``. start : the
    first time-domain pass starts from ``"rest"`` (the static state, as the dynamics; the
    harmonic solve is then skipped where the reasons are known beforehand,
    :func:`a_priori_reasons`) or from the ``"harmonic"`` solution at t = 0.
    elements_per_wavelength : of the reduced grid (None:
    :data:`HYBRID_ELEMENTS_PER_WAVELENGTH`). tol : periodic-regime tolerance (None:
    :data:`HYBRID_TOL`). max_windows : (None: :data:`HYBRID_MAX_WINDOWS`).
    driver : ``"reduced"`` (:func:`.hybrid_solve.run_reduced`; the dynamics' driver
    where Eq. 1 weakens with velocity) or ``"periodic"`` (always the dynamics' driver,
    :func:`aotdrag.dynamics.periodic.run_periodic`). damping :
    :class:`aotdrag.dynamics.damping.Damping` (the case's ``damping:``) or None: read by
    both the harmonic solve and the time-domain one, as the coupled dynamics read it."""

    harmonics: int | None = None
    eta: float | None = None
    gain: float | None = None
    constants: object = None
    time_domain: str = "auto"
    start: str = "rest"
    elements_per_wavelength: float | None = None
    tol: float | None = None
    max_windows: int | None = None
    driver: str = "reduced"
    damping: object = None


@dataclass(frozen=True, eq=False)
class HybridWarmStart:
    """``harmonic``: the harmonic model's warm start; ``md`` (m), ``u`` (m), ``v`` (m/s):
    the last time-domain state (nodes of its grid), or None; ``reasons``: why that pass
    solved in time (the next pass on the same mesh reports them)."""

    harmonic: object = None
    md: np.ndarray | None = None
    u: np.ndarray | None = None
    v: np.ndarray | None = None
    zones: tuple = ()
    mu_tangential: np.ndarray | None = None
    reasons: tuple = ()


def bit_resonance_ratio(mesh, tools) -> float:
    """The lowest tool's quarter-wave ratio 4 f tau (-): tau = int dx / c (s) the axial
    wave's travel time from the tool to the bit over the mesh elements below it (c =
    sqrt(EA / rho A) per element), f its frequency (Hz). 1 is the quarter-wave resonance
    of the string below the tool with a free bit (f = 1 / (4 tau)); 0 with no tool."""
    tools = [a for a in tools if a.force > 0]
    if not tools:
        return 0.0
    a = max(tools, key=lambda t: t.md)
    md = np.asarray(mesh.md, float)
    h = np.asarray(mesh.h, float)
    c = np.sqrt(np.asarray(mesh.ea, float) / np.asarray(mesh.mass, float))
    # the part of each element below the tool
    below = np.clip(md[1:] - np.maximum(md[:-1], a.md), 0.0, h)
    return float(4.0 * a.frequency * np.sum(below / c))


def _resonance(ctx: AotContext) -> list[str]:
    """``["bit_resonance"]`` when the string below the lowest tool is near its quarter-wave
    resonance with the free bit (:func:`bit_resonance_ratio` in :data:`RESONANCE_BAND`),
    else ``[]``."""
    r = bit_resonance_ratio(ctx.mesh, ctx.tools)
    return ["bit_resonance"] if RESONANCE_BAND[0] <= r <= RESONANCE_BAND[1] else []


def _own_reasons(ctx: AotContext) -> list[str]:
    """This model's own reasons, beside the harmonic model's signals: ``bit_resonance``
    and ``joint_contact``."""
    return _resonance(ctx) + _joint_contact(ctx)


def _joint_contact(ctx: AotContext) -> list[str]:
    """``["joint_contact"]`` when the case's damping has tool-joint contact and a tool sits
    where that contact is the string's only load (the T&D's contact force below the
    joints' minimum normal load, a tool in the vertical), else ``[]``. There the harmonic
    model was measured 7.3 % short of the coupled dynamics (the issue's lateral with the
    tool at 138 m MD, docs/aot-models.md, "Damping in the hybrid's time domain")."""
    d = getattr(ctx.settings, "damping", None)
    if d is None or not d.joint_force > 0:
        return []
    f_min = d.joint_force / d.joint_spacing
    fn = np.asarray(ctx.contact_force, float)
    md_e = np.asarray(ctx.mesh.md_e, float)
    at = [fn[min(int(np.searchsorted(md_e, a.md)), fn.size - 1)] for a in ctx.tools
          if a.force > 0]
    return ["joint_contact"] if any(f < f_min for f in at) else []


def needs_time_domain(diagnostics, op) -> list[str]:
    """Why the harmonic solution (its ``diagnostics``) is outside its verified range in
    operation ``op``: a list of reasons (empty: the harmonic answer stands)."""
    why = []
    if diagnostics.get("static_peak"):
        why.append("static_peak")
    if diagnostics.get("tools", 1) > 1:
        why.append("several_tools")
    # rotating, one harmonic and three agree (tests/test_aot_models.py, within 3 %): the
    # describing function the harmonic model falls back to stands (the broomstick:
    # the time domain there gave the same torque and hookload at 3x the time)
    if diagnostics.get("fallbacks") and not op.rotary_speed > 0:
        why.append("fallback")
    if not diagnostics.get("converged", True):
        why.append("not_converged")
    if op.axial_speed == 0 and not op.rotary_speed > 0:
        why.append("at_rest")
    return why


def a_priori_reasons(ctx: AotContext) -> list[str]:
    """The reasons of :func:`needs_time_domain` known before any solve: Eq. 1's static
    peak on a sliding string, several tools, the string at rest; and the string below the
    lowest tool near its quarter-wave resonance with the free bit (``bit_resonance``,
    :func:`bit_resonance_ratio` in :data:`RESONANCE_BAND`: a near-bit tool at a frequency
    close to c / (4 d), where the harmonic model was measured at the edge of 5 %); and a
    tool where the case's tool-joint contact is the only load (``joint_contact``)."""
    op, mesh = ctx.operation, ctx.mesh
    loaded = np.asarray(ctx.contact_force) > 0
    why = []
    if op.axial_speed != 0 and np.any((np.asarray(mesh.mu_s) > np.asarray(mesh.mu_d))
                                      & loaded):
        why.append("static_peak")
    if sum(1 for a in ctx.tools if a.force > 0) > 1:
        why.append("several_tools")
    if op.axial_speed == 0 and not op.rotary_speed > 0:
        why.append("at_rest")
    return why + _own_reasons(ctx)


def _zones(ctx: AotContext, tools):
    """The zones' wave data (regime, lambda, lambda_F) of the tools, without U(x): as the
    harmonic model reports them (L and u_max are set from the envelope afterwards)."""
    from ..influence import influence_on_string
    from ..zone import Zone
    from .common import wave_section
    mesh = ctx.mesh
    out = []
    for a in tools:
        youngs, density, area = wave_section(mesh, a.md, a.omega)
        inf = influence_on_string(mesh.md, ctx.contact_force, mesh.mu_s, a.md, a.force,
                                  a.omega, youngs, density, area,
                                  constants=ctx.settings.constants)
        out.append(Zone(a.name, a.md, model=ctx.kind, force_N=a.force,
                        frequency_Hz=a.frequency, regime=str(inf.regime),
                        wave_length_m=float(inf.wave_length),
                        force_length_m=float(inf.force_length),
                        mean_load_N_per_m=float(inf.mean_load)))
    return out


def time_domain_grid(mesh, contact_force, mu_reference, tools, op, per_wavelength):
    """The reduced grid (:func:`aotdrag.dynamics.string.axial_grid`): elements of
    lambda_min / ``per_wavelength`` (lambda_min = c_min / f_max, m), at most the case's
    median element where that is coarser, a node at each tool."""
    from ...dynamics.string import axial_grid
    c = float(np.min(np.sqrt(np.asarray(mesh.ea, float) / np.asarray(mesh.mass, float))))
    h = c / max(a.frequency for a in tools) / float(per_wavelength)
    v_rot = op.rotary_speed * np.asarray(mesh.contact_radius, float) \
        if op.rotary_speed > 0 else None
    return axial_grid(mesh.md, mesh.h, mesh.ea, mesh.mass, contact_force, mesh.mu_s,
                      mesh.mu_d, mesh.v0, mu_reference, [a.md for a in tools], h,
                      v_rot=v_rot)


def time_domain_bar(mesh, op, grid, damping, omega):
    """(grid, :class:`~aotdrag.dynamics.periodic.Bar`) of the time-domain solve on the
    reduced ``grid``, with the case's ``damping``
    (:class:`~aotdrag.dynamics.damping.Damping` or None) as the coupled dynamics take it
    (:func:`aotdrag.dynamics.string.simulate`):
    :func:`~aotdrag.dynamics.damping.grid_damping` on this grid at the lowest tool
    frequency ``min(omega)`` (rad/s), the mud's viscous damping (D1) per element, the
    tool joints' minimum normal load (the grid's contact force raised to it, which the
    coefficient change is then measured over, as the dynamics measure it), and the hook's
    spring-mass top (D2; top ``"hook"``, else held). Without damping the grid is returned
    as it is."""
    from ...dynamics.damping import on_grid
    from ...dynamics.periodic import Bar
    grid, c_visc, hook = on_grid(damping, mesh, grid, float(np.min(omega)),
                                 getattr(op, "block_weight", 0.0) or 0.0)
    return grid, Bar(grid.h, grid.ea, grid.mass, grid.contact_force, grid.mu_s, grid.mu_d,
                     grid.v0, "fixed" if hook is None else "hook", "free", c_visc, hook)


def _start(warm: HybridWarmStart | None, harmonic_warm, tools, md):
    """Initial (u, v^-1/2) on nodes ``md``: the previous time-domain state where there is
    one (interpolated onto this grid), else the harmonic solution at t = 0."""
    if warm is not None and warm.u is not None:
        if warm.md.shape == md.shape and np.array_equal(warm.md, md):
            return warm.u, warm.v
        # a neighbour's (another bit depth): the tools sit at the same distance from the bit
        x, xw = md[-1] - md[::-1], warm.md[-1] - warm.md[::-1]
        return (np.interp(x, xw, warm.u[::-1])[::-1], np.interp(x, xw, warm.v[::-1])[::-1])
    u, v = np.zeros(md.size), np.zeros(md.size)
    if harmonic_warm is None:
        return u, v
    for U, a in zip(harmonic_warm.U, tools):
        du, dv = _synthesised(U, a.omega)
        u += np.interp(md, harmonic_warm.md, du)
        v += np.interp(md, harmonic_warm.md, dv)
    return u, v


def _time_domain(ctx: AotContext, s: HybridSettings, tools, harmonic_warm, warm):
    """The reduced time-domain solve: (coefficient change per mesh element, per-node
    response, grid, problem)."""
    from ...dynamics.envelope import DEFAULT_THRESHOLD, influence_extent
    from ...dynamics.lumping import coefficient_change
    from ...dynamics.periodic import AxialProblem, Drive
    from ...dynamics.string import MAX_WINDOW_PERIODS
    from .hybrid_solve import STATIONARY_BLOCK, ReducedOptions, run_reduced, run_settled
    mesh, op = ctx.mesh, ctx.operation
    per = HYBRID_ELEMENTS_PER_WAVELENGTH if s.elements_per_wavelength is None \
        else float(s.elements_per_wavelength)
    grid = time_domain_grid(mesh, ctx.contact_force, ctx.mu_axial, tools, op, per)
    omega = np.array([a.omega for a in tools], float)
    single = bool(np.all(omega == omega[0]))
    window = 2 * math.pi / omega[0] if single else common_period([a.frequency for a in tools])
    if window > MAX_WINDOW_PERIODS * 2 * math.pi / omega.min():
        raise InputError(f"the tools' frequencies {[a.frequency for a in tools]} Hz have no "
                         f"common period within {MAX_WINDOW_PERIODS} periods; round them",
                         "tools")
    grid, bar = time_domain_bar(mesh, op, grid, s.damping, omega)
    problem = AxialProblem.build(
        bar, Drive(grid.tool_nodes, [a.force for a in tools], omega, float(op.axial_speed),
                   grid.v_rot), mu_reference=grid.mu_ref, window=window, tool_field="tools")
    at_rest = op.axial_speed == 0 and not op.rotary_speed > 0
    if at_rest:    # each pass from rest, as the dynamics: the stuck tension is the path's
        warm = None
    u0, v0 = _start(warm, harmonic_warm, tools, np.asarray(grid.md, float))
    tol = HYBRID_TOL if s.tol is None else float(s.tol)
    windows = HYBRID_MAX_WINDOWS if s.max_windows is None else int(s.max_windows)
    # the reduced driver's projection assumes one periodic state reached from any start:
    # not so where velocity weakening (Eq. 1 with mu_s > mu_d on a loaded node) feeds the
    # slow motion, nor at rest, where the stuck string beyond the zone holds whatever
    # tension the path left (the projection frees it: 42 against 16 kN on the cheap well of
    # tests/test_hybrid.py). There the dynamics' own driver
    weakening = bool(np.any((grid.mu_s > grid.mu_d) & (grid.contact_force > 0)))
    if s.driver == "periodic" or weakening or at_rest:
        r = run_settled(problem, tol, 2, windows, u_init=u0, v_init=v0,
                        block=0 if s.driver == "periodic" else STATIONARY_BLOCK)
    else:
        warm_pass = warm is not None and warm.u is not None
        r = run_reduced(problem, ReducedOptions(
            tol, 3, windows, HYBRID_PROJECTION_WARM if warm_pass else HYBRID_PROJECTION_WINDOWS,
            2 if warm_pass else HYBRID_PROJECTION_START), u_init=u0, v_init=v0)
    ratio = coefficient_change(grid.h, grid.contact_force, r.mean_friction)
    change_e = np.where(grid.contact_force > 0, 0.5 * (ratio[1:] + ratio[:-1]), 0.0)
    change = np.interp(mesh.md_e, grid.md_e, change_e)
    s_pos = grid.md - grid.md[0]
    zones = [influence_extent(s_pos, r.envelope, int(node), DEFAULT_THRESHOLD)
             for node in problem.tool_nodes]
    return change, r, grid, problem, zones


def friction(ctx: AotContext) -> AotFriction:
    """The harmonic model's answer, or the reduced time-domain solve where it signals it
    is outside its range (module docstring)."""
    s = ctx.settings
    if s.time_domain not in ("auto", "always", "never"):
        raise InputError(f"time_domain must be auto, always or never, got {s.time_domain!r}",
                         "aot_model.time_domain")
    if s.start not in ("rest", "harmonic"):
        raise InputError(f"start must be rest or harmonic, got {s.start!r}",
                         "aot_model.start")
    _check_settings(s)
    warm = ctx.warm_start if isinstance(ctx.warm_start, HybridWarmStart) else None
    tools = [a for a in ctx.tools if a.force > 0]
    why = a_priori_reasons(ctx)
    # a previous pass's start (this mesh, these tools); a neighbour's (another bit depth,
    # a sweep) only starts the time domain: its zones and torque coefficient are not here's
    warm_td = warm is not None and warm.u is not None and _same_place(warm, ctx, tools)
    if warm_td and warm.reasons:     # the pass that chose the time domain said why
        why = list(warm.reasons)
    # without rotation the harmonic solve gives nothing the time domain needs when that is
    # certain and starts from rest (with rotation it gives the torque's coefficient)
    skip = s.time_domain != "never" and (warm_td or (
        s.start == "rest" and not ctx.operation.rotary_speed > 0
        and (bool(why) or s.time_domain == "always")))
    if skip:
        h = None
        zones0 = warm.zones if warm_td else tuple(_zones(ctx, tools))
        mu_t = warm.mu_tangential if warm_td else ctx.mu_tangential
    else:
        h_ctx = dataclasses.replace(
            ctx, settings=harmonic.HarmonicSettings(s.harmonics, s.eta, s.gain, s.constants,
                                                s.damping),
            warm_start=None if warm is None else warm.harmonic)
        h = _quiet(harmonic.friction, h_ctx)
        why = needs_time_domain(h.diagnostics, ctx.operation) + _own_reasons(ctx)
        if _from_elsewhere(h_ctx.warm_start, tools) and s.time_domain == "auto" and why \
                and set(why) <= {"fallback", "not_converged"}:
            # a start from elsewhere (a sweep's neighbour) can lead the frequency-domain
            # solve astray where a cold one is not (the broomstick, slide at
            # 570-2,490 m: warm H = 3 solves collapsed, cold ones did not, and each such
            # point ran up to 4 x 2,000 windows in time for a gain of 0-67 kN that the
            # cold harmonic solve gives): the cold solve decides, as a single run's (a
            # predictor: the coupling's next pass, from it, is the answer's)
            h = _quiet(harmonic.friction, dataclasses.replace(h_ctx, warm_start=None))
            why = needs_time_domain(h.diagnostics, ctx.operation) + _own_reasons(ctx)
        use = s.time_domain == "always" or (s.time_domain == "auto" and bool(why))
        # a cold predictor pass (another eta than the answer's) that collapsed or did not
        # converge says nothing of the answer's pass: that pass decides (the issue's
        # broomstick: predictor collapses sent whole points to the time domain, 3x the
        # time for answers within 0.2 kN of the harmonic model's)
        if use and s.time_domain == "auto" and h.diagnostics.get("predictor")                 and set(why) <= {"fallback", "not_converged"}:
            use = False
        if not use:
            return dataclasses.replace(h, warm_start=HybridWarmStart(h.warm_start),
                                       diagnostics=MappingProxyType(
                                           {**h.diagnostics, "time_domain": False,
                                            "reasons": tuple(why)}))
        zones0, mu_t = h.zones, h.mu_tangential
    change, r, grid, problem, extents = _time_domain(
        ctx, s, tools, None if h is None or s.start == "rest" else h.warm_start, warm)
    mu_ax = ctx.mu_axial - change
    zones = []
    for z, e, node in zip(zones0, extents, problem.tool_nodes):
        zones.append(dataclasses.replace(
            z, length_m=float(e.length_m), u_max_m=float(e.u_max_m),
            peak_velocity_m_per_s=float(r.velocity_amplitude[node]),
            zone_top_m=float(z.md_m - e.left_m), zone_bottom_m=float(z.md_m + e.right_m),
            whole_string=bool(e.at_boundary[0] and e.at_boundary[1])))
    # the harmonic model's limit, fallback and convergence warnings concern the answer
    # replaced here; the time-domain solve says its own
    warnings = []
    if not r.converged:
        warnings.append(limit_warning("time_domain_not_periodic", model=ctx.kind,
                                      windows=r.periods - (0 if getattr(
                                          r, "block_means", False) else 1), change=r.change,
                                      basis=_basis(r)))
    u_e = 0.5 * (r.envelope[1:] + r.envelope[:-1])
    diagnostics = {**({} if h is None else h.diagnostics), "time_domain": True,
                   "reasons": tuple(why),
                   "windows": int(r.periods), "periodic": bool(r.converged),
                   "stationary": bool(getattr(r, "stationary", False)),
                   "td_nodes": int(grid.md.size), "td_steps": int(r.n_steps),
                   "td_dt": float(problem.dt), "window": float(problem.window),
                   "td_top": problem.top, "td_work_J": (float(r.excitation_work),
                                                       float(r.friction_work),
                                                       float(r.viscous_work))}
    return AotFriction(mu_ax, mu_t, tuple(zones),
                       np.interp(ctx.mesh.md_e, grid.md_e, u_e), tuple(warnings),
                       MappingProxyType(diagnostics),
                       HybridWarmStart(None if h is None else h.warm_start,
                                       np.asarray(grid.md, float), r.u.copy(), r.v.copy(),
                                       tuple(zones0), mu_t, tuple(why)))


def _basis(r) -> str:
    """What a not-periodic time-domain answer is the statistics of (the warning's text)."""
    n = getattr(r, "block_means", False)
    if n is True:
        return "its last 20-window means"
    return f"the means of its last {int(n)} windows" if n else "its last window"


def _quiet(fn, *args):
    """``fn(*args)`` without the frequency-domain solver's RuntimeWarnings (a collapse, a
    fallback to the describing function): the hybrid reads them from the diagnostics and
    decides itself (the time domain, a cold retry), so the solver's own words ("the
    describing function is used") would misstate the answer; the result says where it
    solved (``Result.aot_domain``)."""
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        return fn(*args)


def _from_elsewhere(warm, tools) -> bool:
    """``warm`` (a harmonic warm start, or None) was solved with the tools elsewhere in MD:
    a neighbour's in a sweep (another bit depth), not this point's previous pass."""
    md = getattr(warm, "tool_md", None)
    return md is not None and (len(md) != len(tools) or any(
        abs(m - a.md) > 1e-6 for m, a in zip(md, tools)))


def _same_place(warm: HybridWarmStart, ctx: AotContext, tools) -> bool:
    """``warm`` was solved on this mesh with these tools (a coupling pass, not a
    neighbour at another bit depth)."""
    return warm.mu_tangential is not None \
        and np.shape(warm.mu_tangential) == np.shape(ctx.mu_tangential) \
        and len(warm.zones) == len(tools) \
        and all(abs(z.md_m - a.md) < 1e-6 for z, a in zip(warm.zones, tools))


def _check_settings(s: HybridSettings) -> None:
    """The time-domain settings' ranges (those of the case schema), each error naming its
    field."""
    if s.driver not in ("reduced", "periodic"):
        raise InputError(f"driver must be reduced or periodic, got {s.driver!r}",
                         "aot_model.driver")
    for name, lo, hi, kind in (("elements_per_wavelength", 10, 400, float),
                               ("tol", 0, 1, float), ("max_windows", 3, 100000, int)):
        value = getattr(s, name)
        if value is None:
            continue
        ok = isinstance(value, (int, float)) and not isinstance(value, bool) \
            and math.isfinite(value) and (kind is float or float(value).is_integer())
        ok = ok and (lo <= value <= hi if name != "tol" else lo < value < hi)
        if not ok:
            bounds = f"in ({lo}, {hi})" if name == "tol" else f"in [{lo}, {hi}]"
            raise InputError(f"{name} must be {'an integer' if kind is int else 'a number'} "
                             f"{bounds}, got {value!r}", f"aot_model.{name}")


def common_period(freqs) -> float:
    """The tools' common period (s): 1 / gcd of the frequencies (Hz), each read as a
    fraction with a denominator of at most 1000 (so 0.1 Hz steps give 10 s)."""
    from fractions import Fraction
    fr = [Fraction(float(f)).limit_denominator(1000) for f in freqs]
    den = math.lcm(*(f.denominator for f in fr))
    return float(Fraction(den, math.gcd(*(int(f * den) for f in fr))))


def _synthesised(U, omega):
    """(u, u') at t = 0 of u = Re sum_k U_k e^(i k omega t): per node (m, m/s)."""
    k = np.arange(1, U.shape[1] + 1)
    return U.sum(axis=1).real, (1j * omega * k * U).sum(axis=1).real


def hybrid_straight(length, od, id, inclination, mu_s, mu_d, force, omega,
                    youngs_modulus=210e9, density=7850.0, rop=0.0, v0=None,
                    element_length=None, start="rest", coarsen=1.0, **kwargs):
    """The hybrid model on the straight string of the paper's Table 1 (AOT at mid-length,
    f_n = rho g A sin i, inclination in DEGREES), where the frequency domain is outside its
    range at rest (its zone 36 % long in the quasi-static limit, docs/aot-models.md): the
    time domain (:func:`aotdrag.dynamics.simulate_straight`, Eq. 3 with exact Eq. 1) on
    the reference's grid with its elements ``coarsen`` times longer (``element_length``
    None: the reference's default), started from ``"rest"`` or from the describing
    function (``"harmonic"``, :func:`aotdrag.dynamics.harmonic_straight`, H = 1)
    synthesised at t = 0. Other arguments as :func:`~aotdrag.dynamics.simulate_straight`
    (``kwargs``: its solver settings, :meth:`~aotdrag.dynamics.BarSolver.from_keywords`).
    Returns its AxialResult."""
    import warnings as _w

    from ...dynamics import BarSolver, harmonic_straight, simulate_straight
    from ...dynamics.periodic import straight_string
    if start not in ("rest", "harmonic"):
        raise InputError(f"start must be rest or harmonic, got {start!r}", "start")
    if element_length is None:
        element_length = float(coarsen) * float(straight_string(
            length, od, id, inclination, mu_d, force, omega, youngs_modulus, density,
            None).h[0])
    init = {}
    if start == "harmonic":
        with _w.catch_warnings():        # a collapsed start is only a worse start
            _w.simplefilter("ignore", RuntimeWarning)
            h = harmonic_straight(length, od, id, inclination, mu_s, mu_d, force, omega,
                                  youngs_modulus, density, rop, v0, element_length,
                                  harmonics=1)
        init = dict(zip(("u_init", "v_init"), _synthesised(h.U[0], float(omega))))
    return simulate_straight(length, od, id, inclination, mu_s, mu_d, force, omega,
                             youngs_modulus, density, rop, v0, element_length,
                             solver=BarSolver.from_keywords(**kwargs), **init)


MODEL = AotModel("hybrid", friction, HybridSettings, coupled=True,
                 doc="harmonic, and a reduced time-domain solve where it signals its limits")
