"""The frequency-domain AOT model (``aot_model: harmonic``, the default): U(x) of the
string's axial response by harmonic balance (:mod:`aotdrag.dynamics.harmonic`), no fitted
constants; μ̄ per element from the solver's own period mean of Eq. 1 (several harmonics)
or Eq. 5 at the element's velocity amplitude (one harmonic; several tools: RMS rule); with
rotation the period average of the friction vector. Coupled: its U(x) depends on the
contact force of the T&D it feeds (:func:`aotdrag.aot.models.coupling.fixed_point`).

Its chosen numbers (gain, harmonics, eta, grid) are data with their provenance
(``aotdrag/data/aot_model_parameters.json``, :mod:`.parameters`).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, replace
from types import MappingProxyType

import numpy as np
from numba import njit

from ...dynamics.harmonic_base import R_TOL
from ...friction import averaged
from ..constants import resolve_constants
from ..elements import moving_fraction
from ..influence import influence_on_string
from ..zone import Zone
from .common import averaged_with_rotation, reference_friction, wave_section
from .parameters import limit_warning, parameter
from .protocol import AotContext, AotFriction, AotModel

__all__ = ["DF_REFINEMENT", "HARMONIC_ELEMENTS_PER_WAVELENGTH", "HARMONIC_ETA", "HARMONIC_GAIN",
           "HARMONIC_HARMONICS", "MODEL", "HarmonicSettings", "HarmonicWarmStart",
           "default_harmonics", "friction", "harmonic_grid", "harmonic_response"]

#: First-harmonic friction gain of the describing function (``harmonics: 1``).
HARMONIC_GAIN = parameter("harmonic", "gain")
#: Harmonics while the string slides or rotates.
HARMONIC_HARMONICS = parameter("harmonic", "harmonics")
#: Sign regularisation of the AFT.
HARMONIC_ETA = parameter("harmonic", "eta")
#: Elements per wavelength 2 pi c / (H omega) of the highest harmonic on the frequency
#: domain's own grid (independent of the T&D mesh, so the answer does not move with it).
HARMONIC_ELEMENTS_PER_WAVELENGTH = parameter("harmonic", "elements_per_wavelength")
#: The describing function's grid is this many times finer than one harmonic's.
DF_REFINEMENT = parameter("harmonic", "describing_function_refinement")
#: eta of the first (cold) coupling pass, times the case's.
_PREDICTOR_ETA = parameter("harmonic", "predictor_eta_factor")
#: Step tolerance of the AFT Newton (relative to the largest amplitude), beside its
#: residual tolerance R_TOL F_e (1e-6 of the tool force, unchanged). The solver's own
#: 1e-6 made a warm-started pass take one or two Newton steps more after the residual was
#: already below R_TOL F_e (on the issue-24 lateral a WOB step's pass: 4 steps instead of
#: 2); the family's gains move by < 1e-5 relative (benchmarks/README.md, issue 24).
NEWTON_STEP_TOL = 1e-4
#: Tolerance of the predictor pass, both its Newton step (relative to the amplitude) and
#: its residual (times F_e), for NEWTON_STEP_TOL and R_TOL = 1e-6 of the passes that give
#: the answer: it only starts the next pass (at the case's eta, from the contact force it
#: produced), whose own tolerances set the answer.
PREDICTOR_TOL = parameter("harmonic", "predictor_tol")


@dataclass(frozen=True)
class HarmonicSettings:
    """harmonics : H (None: :func:`default_harmonics`). eta : sign regularisation (None:
    :data:`HARMONIC_ETA`). gain : the describing function's friction gain (None:
    :data:`HARMONIC_GAIN`). constants : Eq. 11's, for the regime and lambda_F reported.
    damping : :class:`aotdrag.dynamics.damping.Damping` (the case's ``damping:``) or None."""

    harmonics: int | None = None
    eta: float | None = None
    gain: float | None = None
    constants: object = None
    damping: object = None


@dataclass(frozen=True, eq=False)
class HarmonicWarmStart:
    """The complex amplitudes ``U`` (one (nodes, H) array per tool) on the frequency
    domain's grid ``md`` (m) with the tools at ``tool_md`` (m): the start of the next
    solve, moved onto its grid where that differs (a continuation in depth)."""

    md: np.ndarray
    tool_md: tuple
    U: list


def default_harmonics(op) -> int:
    """Harmonics of the ``harmonic`` model when the case does not set them:
    :data:`HARMONIC_HARMONICS` while the string slides or rotates; one (the describing
    function) when it neither slides nor rotates, where the multi-harmonic AFT does not
    converge (stick: every node's slip reverses about zero and the regularised sign has
    no scale but eta times the amplitude itself)."""
    return HARMONIC_HARMONICS if (op.axial_speed != 0 or op.rotary_speed > 0) else 1


def harmonic_grid(mesh, contact_force, mu_reference, tools, harmonics, v_rot=None):
    """The frequency domain's axial grid (:func:`aotdrag.dynamics.string.axial_grid`):
    near-uniform elements of 1/:data:`HARMONIC_ELEMENTS_PER_WAVELENGTH` of the shortest
    wavelength 2 pi c/(H omega) (m) of the highest harmonic (for one harmonic the
    describing function's refinement of the fundamental's), a node at each tool, and per
    element the mass, compliance, friction capacity and surface speed of rotation ``v_rot``
    (m/s per mesh element, or None) of the mesh over the same span, as the time domain
    regrids them."""
    from ...dynamics.string import axial_grid
    c = float(np.min(np.sqrt(np.asarray(mesh.ea, float) / np.asarray(mesh.mass, float))))
    omega = max(a.omega for a in tools)
    # the describing function converges at first order only (the kink of its damping at
    # A = V), so it gets a finer grid than the harmonic balance
    per = HARMONIC_ELEMENTS_PER_WAVELENGTH * (DF_REFINEMENT if int(harmonics) == 1
                                              else int(harmonics))
    h = 2 * np.pi * c / omega / per
    return axial_grid(mesh.md, mesh.h, mesh.ea, mesh.mass, contact_force, mesh.mu_s,
                      mesh.mu_d, mesh.v0, mu_reference, [a.md for a in tools], h,
                      v_rot=v_rot)


def _moved(warm: HarmonicWarmStart | None, grid, tools, harmonics):
    """The warm start's amplitudes on ``grid``: as they are on the same grid and tools;
    else each tool's interpolated in the distance from its tool (None when the tools
    differ in number)."""
    if warm is None or len(warm.U) != len(tools):
        return None
    md = np.asarray(grid.md, float)
    if warm.md.shape == md.shape and np.array_equal(warm.md, md) \
            and warm.tool_md == tuple(a.md for a in tools) \
            and all(u.shape[1] == harmonics for u in warm.U):
        return warm.U
    out = []
    for u, old_tool, a in zip(warm.U, warm.tool_md, tools):
        new = np.zeros((md.size, int(harmonics)), complex)
        x_old, x_new = warm.md - old_tool, md - a.md
        for k in range(min(u.shape[1], int(harmonics))):
            new[:, k] = (np.interp(x_new, x_old, u[:, k].real, left=0.0, right=0.0)
                         + 1j * np.interp(x_new, x_old, u[:, k].imag, left=0.0, right=0.0))
        out.append(new)
    return out


def harmonic_response(mesh, op, contact_force, tools, harmonics=HARMONIC_HARMONICS,
                      mu_reference=None, U0=None, gain=HARMONIC_GAIN, eta=None,
                      damping=None, predictor=False):
    """Frequency-domain axial response of the case's string to ``tools`` (AotSpec list):
    :func:`aotdrag.dynamics.harmonic.solve_tools` on :func:`harmonic_grid` (the mesh's EA,
    mass, the given contact force f_n (N/m), Eq. 1 friction; top held, bit free, as
    ``aotdrag dynamic``), slip = the operation's axial speed, rotation as the surface
    speed. ``U0``: a :class:`HarmonicWarmStart`, or None. ``damping``: a
    :class:`~aotdrag.dynamics.damping.Damping` or None, as the dynamics take it
    (:func:`aotdrag.dynamics.damping.grid_damping`). ``predictor``: solve to
    :data:`PREDICTOR_TOL` only (a coupling's predictor pass). Returns (HarmonicResult on
    the grid, the grid)."""
    from ...dynamics import harmonic
    mu_ref = reference_friction(mesh, op)[0] if mu_reference is None else mu_reference
    active = [a for a in tools if a.force > 0]
    grid = harmonic_grid(mesh, contact_force, mu_ref, active, harmonics,
                         v_rot=op.rotary_speed * 0.5 * mesh.contact_od
                         if op.rotary_speed > 0 else None)
    v_rot = grid.v_rot
    from ...dynamics.damping import grid_damping
    extra = grid_damping(damping, mesh, grid.md, min(a.omega for a in active),
                         getattr(op, "block_weight", 0.0) or 0.0) if active else None
    dkw = {}
    if extra is not None:
        grid = replace(grid, contact_force=np.maximum(grid.contact_force, extra.f_min))
        dkw = {"damping": extra.c, **({} if extra.top is None else
                                      {"top": "hook", "hook": extra.top})}
    eta = HARMONIC_ETA if eta is None else float(eta)
    # U(x) from kinetic Coulomb friction (mu_d): the tool's velocity amplitude is tens of
    # V0 over its zone, so Eq. 1's static peak acts only at the instants of reversal, and
    # the AFT with mu_s > mu_d does not converge robustly (docs/aot-models.md); the period
    # mean below is that of the full Eq. 1 along this slip
    bar = harmonic.bar_from_elements(grid.h, grid.ea, grid.mass, grid.contact_force,
                                     grid.mu_d, grid.mu_d, grid.v0, op.axial_speed,
                                     mu_ref=grid.mu_ref, v_rot=v_rot, **dkw)
    res = harmonic.solve_tools(bar, grid.tool_nodes, [a.force for a in active],
                               [a.omega for a in active], harmonics,
                               U0=_moved(U0, grid, active, harmonics), gain=gain, eta=eta,
                               step_tol=PREDICTOR_TOL if predictor else NEWTON_STEP_TOL,
                               res_tol=PREDICTOR_TOL if predictor else R_TOL)
    if len(active) == 1 and res.harmonics > 1 and np.any(grid.mu_s != grid.mu_d):
        from ...dynamics.harmonic_aft import mean_friction
        from ...dynamics.lumping import lump
        full = harmonic.bar_from_elements(grid.h, grid.ea, grid.mass, grid.contact_force,
                                          grid.mu_s, grid.mu_d, grid.v0, op.axial_speed,
                                          mu_ref=grid.mu_ref, v_rot=v_rot, **dkw)
        trib = lump(grid.h)
        res.mean_friction = mean_friction(full, res.U[0], active[0].omega, eta) / trib
    return res, grid


def _pass_eta(settings: HarmonicSettings, warm) -> float:
    """eta of this pass: a cold solve (no warm start) at :data:`_PREDICTOR_ETA` times the
    case's eta (fewer AFT samples), a predictor; a warm-started one at the case's own, so
    the coupled answer is the case's eta (continuation in eta riding on passes the coupling
    needs anyway; docs/aot-models.md, 'Speed')."""
    eta = float(settings.eta or HARMONIC_ETA)
    return eta if warm is not None else _PREDICTOR_ETA * eta


def _predictor(settings: HarmonicSettings, warm) -> bool:
    """This pass is the coupling's predictor (solved at another eta than the answer's)."""
    return _pass_eta(settings, warm) != float(settings.eta or HARMONIC_ETA)


def _interp_rows(x, xp, rows):
    """np.interp(x, xp, row) for each of ``rows`` (finite values): one compiled walk
    (:func:`_interp_walk`) where x is increasing, np.interp per row otherwise."""
    x, xp = np.asarray(x, float), np.asarray(xp, float)
    fp = np.ascontiguousarray(np.stack([np.asarray(r, float) for r in rows]))
    if x.size > 1 and not np.all(x[1:] >= x[:-1]):
        return np.stack([np.interp(x, xp, r) for r in fp])
    return _interp_walk(x, xp, fp)


@njit(cache=True, error_model="numpy")
def _interp_walk(x, xp, fp):
    """np.interp at increasing ``x`` over ``xp`` of every row of ``fp``, its arithmetic
    (fp[j] where x is on xp[j], the end values beyond the ends, else the slope
    (fp[j+1] - fp[j])/(xp[j+1] - xp[j]) times x - xp[j] plus fp[j]), so its numbers to
    the bit."""
    rows, n = fp.shape
    out = np.empty((rows, x.size))
    slope = np.empty((rows, max(n - 1, 0)))
    for r in range(rows):
        for k in range(n - 1):
            slope[r, k] = (fp[r, k + 1] - fp[r, k]) / (xp[k + 1] - xp[k])
    j = 0
    for i in range(x.size):
        xi = x[i]
        while j < n - 1 and xp[j + 1] <= xi:
            j += 1
        if xi <= xp[0]:
            for r in range(rows):
                out[r, i] = fp[r, 0]
        elif j >= n - 1 or xp[j] == xi:
            for r in range(rows):
                out[r, i] = fp[r, j]
        else:
            t = xi - xp[j]
            for r in range(rows):
                out[r, i] = slope[r, j] * t + fp[r, j]
    return out


#: The zone numbers of the last few passes (:func:`_string_influence`).
_INFLUENCE_CACHE: deque = deque(maxlen=8)
#: A pass's contact force within this of a kept one's (max norm, relative to the kept
#: one's largest) reuses its zone. Rotating off bottom the passes' contact forces differ
#: by rounding only (4.6e-17 on the issue-24 lateral: the axial friction is zero but for
#: the AFT's rounding); the zone's L is Brent's to 1e-12 relative.
INFLUENCE_REUSE_TOL = 1e-14


def _same(kept, a) -> bool:
    return kept.shape == np.shape(a) and np.array_equal(kept, a)


def _close(kept, a) -> bool:
    a = np.asarray(a, float)
    return kept.shape == a.shape and bool(
        np.max(np.abs(a - kept), initial=0.0)
        <= INFLUENCE_REUSE_TOL * np.max(np.abs(kept), initial=0.0))


def _string_influence(md, fn, mu, tool, youngs, density, area, constants):
    """Eq. 11's zone of ``tool`` on the string for the Zone report
    (:func:`aotdrag.aot.influence.influence_on_string`), the same object again for the
    same mesh, friction and tool and a contact force within :data:`INFLUENCE_REUSE_TOL`:
    a coupling's second pass rotating off bottom (the tension does not change) and a
    sweep's repeated points."""
    key = (float(tool.md), float(tool.force), float(tool.omega), youngs, density, area,
           resolve_constants(constants))
    for k, md0, fn0, mu0, out in list(_INFLUENCE_CACHE):
        if k == key and _same(md0, md) and _same(mu0, mu) and _close(fn0, fn):
            return out
    out = influence_on_string(md, fn, mu, tool.md, tool.force, tool.omega, youngs, density,
                              area, constants=constants)
    _INFLUENCE_CACHE.append((key, np.array(md, float), np.array(fn, float),
                             np.array(mu, float), out))
    return out


def friction(ctx: AotContext) -> AotFriction:
    """U(x) from the frequency domain, μ̄ per element (module docstring)."""
    mesh, op, s = ctx.mesh, ctx.operation, ctx.settings
    fn = ctx.contact_force
    mu_ax0, mu_t0 = ctx.mu_axial, ctx.mu_tangential
    res, grid = harmonic_response(
        mesh, op, fn, ctx.tools, int(s.harmonics or default_harmonics(op)), mu_ax0,
        U0=ctx.warm_start, gain=HARMONIC_GAIN if s.gain is None else float(s.gain),
        eta=_pass_eta(s, ctx.warm_start), damping=s.damping,
        predictor=_predictor(s, ctx.warm_start))
    md_e = mesh.md_e
    rows = [res.velocity_amplitude, res.envelope]
    if res.harmonics > 1:
        # several harmonics: the slip is no sinusoid, so Eq. 5 at its peak velocity is not
        # its mean; take the solver's own period mean of Eq. 1 along the synthesised slip,
        # per node over the node's lumped normal force, as the dynamics' coupling does
        from ...dynamics.lumping import coefficient_change
        rows.append(coefficient_change(grid.h, grid.contact_force, res.mean_friction))
    on_mesh = _interp_rows(md_e, grid.md, rows)
    vel_e, env_e = on_mesh[0], on_mesh[1]
    if res.harmonics > 1:
        change = on_mesh[2]
        mu_ax, mu_t = np.where(fn > 0, mu_ax0 - change, mu_ax0), mu_t0
        if op.rotary_speed > 0:        # the torque: the rotating average at that amplitude
            mu_t = averaged_with_rotation(op.axial_speed, vel_e,
                                          op.rotary_speed * 0.5 * mesh.contact_od,
                                          mesh.mu_s, mesh.mu_d, mesh.v0)[1]
    elif op.rotary_speed > 0:
        v_rot = op.rotary_speed * 0.5 * mesh.contact_od
        mu_ax, mu_t = averaged_with_rotation(op.axial_speed, vel_e, v_rot, mesh.mu_s,
                                             mesh.mu_d, mesh.v0)
    else:
        mu_ax = np.asarray(averaged(op.axial_speed, vel_e, mesh.mu_s, mesh.mu_d, mesh.v0),
                           float)
        if op.axial_speed == 0:
            # at rest: impending slip (mu_s) where the string does not move, weighted by
            # the length of each element beyond the edge (continuous as the edge moves)
            vel_n = np.interp(mesh.md, grid.md, res.velocity_amplitude)
            frac = moving_fraction(vel_n, 1e-3 * max(float(vel_n.max()), 1e-300))
            mu_ax = frac * mu_ax + (1.0 - frac) * mu_ax0
        mu_t = mu_t0
    active = [a for a in ctx.tools if a.force > 0]
    zones = []
    for a, t in zip(active, res.tools):
        youngs, density, area = wave_section(mesh, a.md, a.omega)
        inf = _string_influence(mesh.md, np.asarray(fn, float), mesh.mu_s, a, youngs,
                                density, area, s.constants)
        zones.append(Zone(
            a.name, a.md, model=ctx.kind, force_N=a.force, frequency_Hz=a.frequency,
            length_m=float(t.length_m), u_max_m=float(t.u_max_m), regime=str(inf.regime),
            wave_length_m=float(inf.wave_length), force_length_m=float(inf.force_length),
            mean_load_N_per_m=float(inf.mean_load),
            peak_velocity_m_per_s=float(res.velocity_amplitude[t.node]),
            zone_top_m=float(a.md - t.left_m), zone_bottom_m=float(a.md + t.right_m),
            whole_string=bool(t.at_boundary[0] and t.at_boundary[1])))
    diagnostics = {"converged": bool(res.converged), "fallbacks": tuple(res.fallbacks),
                   "static_peak": bool(np.any(grid.mu_s > grid.mu_d) and op.axial_speed != 0),
                   "tools": len(res.tools), "harmonics": int(res.harmonics),
                   "iterations": int(res.iterations), "grid_nodes": int(grid.md.size),
                   # a cold pass solves at a coarser eta (_pass_eta): a predictor only
                   "predictor": _predictor(s, ctx.warm_start)}
    warnings = []
    if not diagnostics["converged"]:
        warnings.append(limit_warning("solve_not_converged", model=ctx.kind))
    if diagnostics["static_peak"]:
        warnings.append(limit_warning("static_peak", model=ctx.kind))
    if diagnostics["tools"] > 1:
        warnings.append(limit_warning("several_tools", model=ctx.kind, tools=len(ctx.tools)))
    if op.axial_speed == 0 and not op.rotary_speed > 0:      # the describing function
        warnings.append(limit_warning("at_rest", model=ctx.kind))
    if diagnostics["fallbacks"]:
        warnings.append(limit_warning("fallback", model=ctx.kind,
                                      n=len(diagnostics["fallbacks"])))
    warm = HarmonicWarmStart(np.asarray(grid.md, float), tuple(a.md for a in active),
                             res.U)
    return AotFriction(mu_ax, mu_t, tuple(zones), env_e, tuple(warnings),
                       MappingProxyType(diagnostics), warm)


MODEL = AotModel("harmonic", friction, HarmonicSettings, coupled=True,
                 doc="U(x) of the string's axial response in the frequency domain")
