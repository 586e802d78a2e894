"""Steady periodic axial response of a string with AOTs by harmonic balance (frequency domain).

The time-domain model (:mod:`aotdrag.dynamics.axial`, Eq. 3 of the paper) integrates

    m_i u_i'' + (K u)_i = F_e sin(omega t) delta_i,aot + f_a,i(u_i'),
    f_a,i = -[P_i(V + u_i') - P_ref,i]                                        (Eq. 2)

to the periodic regime, with the lumped mass m_i, the element stiffness EA/h and the node
friction capacity P_i(w) = sgn(w) [P_d + (P_s - P_d) exp(-|w|/V0)] (Eq. 1 times the lumped
normal load N_i = sum f_n h / 2), V the steady slip (ROP). Here the periodic solution is
sought directly as u_i(t) = Re sum_k U_ik e^(i k omega t), k = 1..H (harmonic balance, as Shor
et al. 2015 do with one harmonic, but on the real string: the mesh's EA, mass and the contact
force f_n(x) of the static T&D). The same lumping and the same boundary conditions as the
time domain (top fixed or free, bit free or fixed; a fixed node does not move relative to the
static state).

Two solvers, the second started from the first:

* **Describing function** (one harmonic, :func:`describing_function`). For Coulomb friction
  (mu_s = mu_d) and a harmonic slip V + A sin(theta), the first harmonic of the friction force
  is (4/pi) P sqrt(1 - (V/A)^2) (0 for A <= V, no reversal) in phase with the velocity: an
  equivalent viscous damping c_eq = 4 mu f_n sqrt(1 - (V/A)^2) / (pi omega U) per unit
  length. The complex node amplitudes solve (K - omega^2 M + i omega C_eq(|U|)) U = F by
  Newton's method on the banded real system of (Re U, Im U), with the exact Jacobian of the
  amplitude dependence.
* **H harmonics with alternating frequency-time (AFT) friction** (:func:`harmonic_balance`):
  the velocity is synthesised on N_t time samples, the friction evaluated there, and its
  harmonics taken back (a direct DFT of only the k = 0..H and 2H+1 harmonics needed; the
  compiled kernels of :mod:`.harmonic_kernels`, pinned to full FFTs in the tests). The
  friction Jacobian is the Toeplitz-plus-Hankel matrix of the harmonics of dP/dw, so each
  Newton step solves one block-tridiagonal system (2H unknowns per node). The sign of Eq. 1
  is regularised as
  w / sqrt(w^2 + eps_i^2) with eps_i = eta times the node's own velocity amplitude, so that
  every node sees the same relative sharpness (and N_t resolves it); eta -> 0 recovers Coulomb.

Robustness: Newton with a backtracking line search; if it stalls, continuation in the force
(the tool force is ramped up and each step starts from the previous solution). A solve is
converged only when the step is small *and* the residual is below R_TOL = 1e-6 of the tool
force (a small step alone is not enough: the friction Jacobian ~ P/eps is stiff at small
amplitudes, so a stagnating Newton took tiny steps towards a near-zero amplitude and called
it converged). Several harmonics on a bar at rest (V = 0) do not converge yet (the
regularised law is then homogeneous of degree 0 in U and Newton stalls at a residual of a
few per cent of F_e): such solves say so (``converged`` False).

The mean (k = 0) part decouples: the friction depends on the velocity only, so the mean
displacement does not enter it. Its source, the period-mean relative friction, gives the
time-averaged tension change (the static problem K u_bar = f_bar); with one harmonic it is
exactly Eq. 5 at A = omega |U|.

Quasi-static limit (derived here, checked in the tests). Without inertia the describing
function reads EA U'' = i q~ U/|U| with q~ = (4/pi) mu f_n: the friction phasor is at 90 deg
to the displacement phasor, so the phase of U turns along the bar. With EA U'(0+) = i F_e/2
at the tool the compact solution is a logarithmic spiral,
U = (l - x)^2 q~/(3 sqrt(2) EA) e^(i sqrt(2) ln(l - x) + i theta0), whose end l follows from
|U'(0)| = F_e/(2 EA): l = (sqrt(3)/2) F_e/q~. Hence
L_DF = sqrt(3) pi/4 lambda_F = 1.360 lambda_F and u_max,DF = pi/(2 sqrt(2)) F_e lambda_F/(8 EA)
= 1.111 of the exact Eq. 10 (L = lambda_F, u_max = F_e lambda_F/(8 EA)); the profile is
quadratic in both. (A scalar balance F_e = q~ L, which ignores the phase, would give pi/4
for both; the phase rotation is what the single harmonic gets wrong.)

Several AOTs: each tool is solved alone at its own frequency and the velocity amplitudes are
combined as :func:`aotdrag.aot.velocity_amplitude` does (RMS-equivalent single harmonic).
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from .bar import bar_elements, per_element
from .envelope import DEFAULT_THRESHOLD, influence_extent
from .harmonic_aft import harmonic_balance, mean_friction, samples
from .harmonic_base import (
    ETA,
    R_TOL,
    HarmonicBar,
    _Solve,
    _with_continuation,
)
from .harmonic_kernels import amplitudes, df_eval, df_newton, dft_tables, mean_static
from .lumping import lump
from .periodic import straight_string
from .response import AxialResponse

__all__ = ["DF_OPTIONS", "DescribingFunctionOptions", "HarmonicBar", "HarmonicResult",
           "bar_from_elements", "describing_function", "harmonic_straight",
           "quasi_static_describing_function", "solve_tools"]

#: Softening of the no-reversal kink A = V of the describing function, relative to V^2.
KINK = 0.3
#: Step tolerance (relative to the amplitude scale) of the intermediate levels of the
#: describing function's continuation in the |U| regularisation (they only make a start).
LEVEL_TOL = 1e-3
#: First-harmonic gain of Coulomb friction for a harmonic slip (harmonic balance).
DF_GAIN = 4.0 / math.pi
#: Samples per period on which the peaks of the synthesised u(t), u'(t) are read (the
#: envelope and the velocity amplitude; their error is ~(pi H / N)^2 / 2).
ENVELOPE_SAMPLES = 256


@dataclass(frozen=True)
class DescribingFunctionOptions:
    """Solver settings of :func:`describing_function` (Coulomb friction, closed form):
    Newton on continuation levels of the |U| regularisation delta.

    tol : Newton step tolerance of the last level, relative to the amplitude scale.
    max_iter : Newton iterations per level, at most.
    level_tol : step tolerance of the intermediate levels (they only make a start).
    max_levels : regularisation levels per load step, at most.
    level_ratio : each level divides delta by this.
    start : the first delta, times the frictionless amplitude scale F_e lambda/(2 EA).
    end_slip : the last delta while sliding, times V/omega (nodes below A = V carry no
        first-harmonic friction, so a delta far below V/omega changes nothing).
    end_rest : the last delta at rest, times the amplitude scale, and below
        ``rest_own`` times the solution's own amplitude.
    end_cap : the last delta is at most this times the amplitude scale.
    rest_own : see ``end_rest``.
    """

    tol: float = 1e-6
    max_iter: int = 60
    level_tol: float = LEVEL_TOL
    max_levels: int = 40
    level_ratio: float = 30.0
    start: float = 0.1
    end_slip: float = 0.3
    end_rest: float = 1e-5
    end_cap: float = 1e-2
    rest_own: float = 1e-6


#: The describing function's settings by default.
DF_OPTIONS = DescribingFunctionOptions()


# --------------------------------------------------------------------------------------
# Problem: node quantities (same lumping as aotdrag.dynamics.axial.node_friction)
# --------------------------------------------------------------------------------------

def bar_from_elements(h, ea, mass_per_length, f_n, mu_s, mu_d, v0=None, rop=0.0,
                      mu_ref=None, top="fixed", bottom="free", v_rot=None, damping=None,
                      hook=None) -> HarmonicBar:
    """Node quantities of the axial problem from element arrays (surface -> bit).

    Parameters
    ----------
    h : element lengths, m (n).   ea : EA per element, N.   mass_per_length : kg/m.
    f_n : wall contact force per length, N/m (>= 0).   mu_s, mu_d : Eq. 1 coefficients.
    v0 : V_g^0 of Eq. 1, m/s (needed where mu_s != mu_d).   rop : slip velocity V, m/s.
    mu_ref : signed reference coefficient of the static state per element (default
        mu(V) of Eq. 1, as :func:`aotdrag.dynamics.simulate_bar`).
    top, bottom : ``"fixed"`` or ``"free"`` (as the time domain).
    v_rot : surface speed of rotation per element, m/s (default 0). With rotation the axial
        friction is P w / sqrt(w^2 + v_rot^2) (the friction vector opposes the total slip),
        smooth, and solved by the AFT path with that law.
    damping : linear viscous damping per unit length per element, N s/m per m (None:
        none), lumped like the mass; the term i k omega c U_k of the balance.
    hook : ``(k, M)`` with ``top="hook"``: node 0 free on a spring k (N/m) with the
        block's mass M (kg): its dynamic stiffness k - M (k omega)^2 (as the time domain's
        :class:`~aotdrag.dynamics.periodic.Bar`).
    """
    from ..friction import coefficient
    if (top == "hook") != (hook is not None):
        raise InputError("a hook spring (k, M) goes with top='hook'", "top")
    bar = bar_elements(h, ea, mass_per_length, f_n, mu_s, mu_d, v0,
                       "free" if top == "hook" else top, bottom)
    h, ea, rho_a, fn, mus, mud, v0e = bar.h, bar.ea, bar.mass, bar.f_n, bar.mu_s, bar.mu_d, \
        bar.v0
    n, free = bar.n, bar.free
    rop = float(rop)
    if mu_ref is None:
        mu_ref = coefficient(rop, mus, mud, v0e)
    mref = per_element(mu_ref, n, "mu_ref")
    trib = lump(h)
    m = lump(rho_a * h)
    k_top = 0.0
    if hook is not None:
        m[0] += float(hook[1])
        k_top = float(hook[0])
    c = None if damping is None or not np.any(np.asarray(damping, float) > 0) else \
        lump(per_element(damping, n, "damping") * h) * free
    return HarmonicBar(ke=ea / h, m=m, c=c, k_top=k_top, p_s=lump(mus * fn * h) * free,
                       p_d=lump(mud * fn * h) * free, p_ref=lump(mref * fn * h) * free,
                       v0=lump(v0e * h) / trib, free=free, rop=rop,
                       s=np.concatenate([[0.0], np.cumsum(h)]),
                       v_rot=None if v_rot is None else lump(per_element(v_rot, n, "v_rot") * h) / trib)


# --------------------------------------------------------------------------------------
# Banded assembly (unknowns node-major, B real unknowns per node)
# --------------------------------------------------------------------------------------

def _amplitude_scale(bar: HarmonicBar, force: float, omega: float) -> float:
    """F_e lambda / (2 EA): the tool amplitude on a frictionless long bar (m), with the
    median EA and wave speed of the bar."""
    h = np.diff(bar.s)
    ea = float(np.median(bar.ke * h))
    mass = float(np.median(bar.m / lump(h)))
    return abs(float(force)) * math.sqrt(ea / mass) / omega / (2 * ea)


# --------------------------------------------------------------------------------------
# Describing function (one harmonic, Coulomb)
# --------------------------------------------------------------------------------------

def _df_kappa(r2, omega, p, rop, delta2, gain=DF_GAIN):
    """Friction term of the describing function: the first harmonic of the friction force
    is -i kappa(|U|^2) U (kappa = omega c_eq, N/m), with its derivative d kappa / d |U|^2.

    kappa = P g(A) / |U|, g = (4/pi) sqrt(1 - V^2/A^2) for A > V (first harmonic of
    sgn(V + A sin theta)), A = omega |U|; |U|^2 is regularised by delta^2 and the kink at
    A = V softened (softplus of A^2 - V^2 with width KINK V^2)."""
    x = omega * omega * (r2 + delta2)                 # A^2
    q = x - rop * rop
    e = KINK * rop * rop
    root = np.sqrt(q * q + e * e)
    sp = 0.5 * (q + root)                             # softplus(A^2 - V^2)
    dsp = 0.5 * (1.0 + q / np.where(root > 0, root, 1.0))
    c = gain * p * omega
    ssp = np.sqrt(sp)
    kappa = c * ssp / x
    with np.errstate(divide="ignore", invalid="ignore"):
        dk_dx = c * (np.where(ssp > 0, 0.5 * dsp / np.where(ssp > 0, ssp, 1.0), 0.0) / x
                     - ssp / (x * x))
    return kappa, dk_dx * omega * omega


def describing_function(bar: HarmonicBar, node: int, force: float, omega: float, *,
                        tol=None, max_iter=None, U0=None, gain=DF_GAIN,
                        options: DescribingFunctionOptions | None = None) -> _Solve:
    """Single-harmonic balance (describing function) of one tool at ``node``: complex node
    amplitudes U (m) with u = Re(U e^(i omega t)) and F_e sin(omega t) at the tool.

    Coulomb friction (mu_s = mu_d) in closed form (module docstring); with mu_s != mu_d
    or rotation this is :func:`~aotdrag.dynamics.harmonic_aft.harmonic_balance` with one
    harmonic. ``gain``: the first harmonic of the friction force per unit capacity P at full
    reversal (4/pi for harmonic slip; :data:`aotdrag.aot.models.harmonic.HARMONIC_GAIN` is the value
    calibrated on the coupled dynamics, docs/aot-models.md). ``options``: the solver's
    settings (:class:`DescribingFunctionOptions`, default :data:`DF_OPTIONS`); ``tol``
    and ``max_iter`` override its own.
    """
    opts = dataclasses.replace(options or DF_OPTIONS,
                               **{k: v for k, v in (("tol", tol), ("max_iter", max_iter))
                                  if v is not None})
    tol, max_iter = opts.tol, opts.max_iter
    if not bar.coulomb or bar.rotating:
        if U0 is None:      # start from the Coulomb (mu_d) describing function
            coulomb = dataclasses.replace(bar, p_s=bar.p_d, v_rot=None)
            U0 = describing_function(coulomb, node, force, omega, gain=gain, options=opts).U
        return harmonic_balance(bar, node, force, omega, harmonics=1, tol=tol,
                                max_iter=max_iter, U0=U0)
    nn = bar.n_nodes
    p = bar.p_d
    u_ref = _amplitude_scale(bar, force, omega)
    # regularisation of |U| (stuck nodes): continuation from a nearly viscous law
    # (delta = u_ref) down to delta_end; with V > 0 nodes below A = V carry no first-harmonic
    # friction anyway, so delta far below V/omega changes nothing.
    delta_end = opts.end_slip * bar.rop / omega if bar.rop > 0 else opts.end_rest * u_ref
    delta_end = min(delta_end, opts.end_cap * u_ref)
    deltas = list(np.geomspace(opts.start * u_ref, delta_end, max(2, math.ceil(
        math.log10(u_ref / delta_end)) + 1)))
    if U0 is not None:
        deltas = deltas[-1:]          # warm start (e.g. the next mean-field iteration)
    mdiag = -omega * omega * bar.m
    mdiag[0] += bar.k_top                  # the hook: dynamic stiffness k - M omega^2
    cw = None if bar.c is None else omega * bar.c      # viscous damping: i omega c
    r_tol = R_TOL * abs(float(force))
    state = {"delta2": deltas[0] ** 2}

    def evaluate(x, alpha):
        return df_eval(x, float(omega), p, float(bar.rop), state["delta2"], float(gain), KINK,
                       bar.ke, bar.free, mdiag, int(node), float(alpha * force), False,
                       cw)[0]

    def newton(x, alpha, step_tol, res_tol):
        # the damped Newton of harmonic_base._newton, compiled whole
        return df_newton(np.ascontiguousarray(x, dtype=float), float(omega), p,
                         float(bar.rop), state["delta2"], float(gain), KINK, bar.ke,
                         bar.free, mdiag, int(node), float(alpha * force), float(u_ref),
                         float(step_tol), int(max_iter), float(res_tol), cw)

    x0 = np.zeros(2 * nn) if U0 is None else np.column_stack(
        [np.real(U0[:, 0]), np.imag(U0[:, 0])]).ravel()
    info = {}

    def solve_at(alpha, xs):
        x, ok = xs, True
        d = deltas[0]
        for k in range(opts.max_levels):
            state["delta2"] = d * d
            # intermediate levels only make a start: a loose step tolerance; the last
            # level to ``tol`` and to a residual below R_TOL F_e
            last = bar.rop > 0 and (d <= delta_end * (1 + 1e-9) or len(deltas) == 1)
            x, it, ok, nr = newton(x, alpha, tol if last or bar.rop <= 0 else opts.level_tol,
                                   r_tol * alpha if last else np.inf)
            info.update(it=info.get("it", 0) + it, nr=nr)
            # down to delta_end, and (at rest) below 1e-6 of the solution's own amplitude
            u_top = float(np.max(np.hypot(x[0::2], x[1::2])))
            target = delta_end if bar.rop > 0 else min(delta_end, opts.rest_own * u_top)
            if d <= target * (1 + 1e-9) or (k == 0 and len(deltas) == 1 and bar.rop > 0):
                if not last:        # at rest the last level is known only now
                    x, it, ok, nr = newton(x, alpha, tol, r_tol * alpha)
                    info.update(it=info["it"] + it, nr=nr)
                break
            d = max(d / opts.level_ratio, target)
        return x, ok
    x, steps = _with_continuation(solve_at, x0)
    r = evaluate(x, 1.0)
    U = (x[0::2] + 1j * x[1::2]).reshape(nn, 1)
    return _Solve(U, info["it"], steps == 0 or bool(np.linalg.norm(r) < 1e-6 * force),
                  float(np.linalg.norm(r)), steps)


# --------------------------------------------------------------------------------------
# Post-processing, several tools, results
# --------------------------------------------------------------------------------------

@dataclass(kw_only=True)
class HarmonicResult(AxialResponse):
    """Steady periodic response by harmonic balance (:class:`AxialResponse`; several
    tools: RMS combination of the envelopes). ``U``: complex amplitudes (n+1, H) of each
    tool (list); ``tools``: one :class:`~aotdrag.aot.zone.Zone` per tool (read off its
    envelope, with ``node``, ``force_N``, ``frequency_Hz``, Newton ``iterations``, ``converged``); ``harmonics`` H,
    ``iterations`` (Newton steps, all tools), ``wall_time`` (s), ``fallbacks``: nodes of
    the tools whose multi-harmonic solve collapsed and that took the describing function
    instead.
    """

    harmonics: int
    iterations: int
    wall_time: float
    tools: list = field(default_factory=list)
    U: list = field(default_factory=list, repr=False)
    fallbacks: list = field(default_factory=list)

    def _run(self) -> dict:
        return {"harmonics": self.harmonics, "iterations": self.iterations,
                "converged": self.converged, "wall_time_s": self.wall_time}


def _mean_static(bar: HarmonicBar, f0: np.ndarray) -> np.ndarray:
    """Mean displacement: K u_bar = f_bar with the fixed nodes held (0 if nothing holds),
    by the compiled Thomas algorithm (:func:`~aotdrag.dynamics.harmonic_kernels.
    mean_static`)."""
    nn = bar.n_nodes
    if np.all(bar.free == 1) and not bar.k_top > 0:
        return np.zeros(nn)            # a bar free at both ends has no static mean state
    return mean_static(np.ascontiguousarray(bar.ke, dtype=float),
                       np.ascontiguousarray(bar.free, dtype=float), float(bar.k_top),
                       np.ascontiguousarray(f0, dtype=float))


def solve_tools(bar: HarmonicBar, nodes, forces, omegas, harmonics=1, *,
                threshold=DEFAULT_THRESHOLD, eta=ETA, U0=None,
                gain=DF_GAIN, step_tol=None, res_tol=R_TOL) -> HarmonicResult:
    """Frequency-domain response of ``bar`` to one or several tools.

    Each tool k (node, F_e, omega) is solved alone (``harmonics`` = 1: describing function;
    more: AFT harmonic balance started from it); ``U0`` (list, one per tool) warm-starts
    Newton. One tool: the mean friction is that of the unregularised Eq. 1 along the
    synthesised slip (exactly Eq. 5 for one harmonic). Several tools: velocity amplitudes
    combined as sqrt(sum_k A_k^2) per node (the rule of
    :func:`aotdrag.aot.velocity_amplitude`) and the mean friction from Eq. 5 with it.
    ``step_tol``: the AFT Newton's step tolerance (relative to the amplitude scale;
    default :func:`~aotdrag.dynamics.harmonic_aft.harmonic_balance`'s); ``res_tol``: its
    residual tolerance, times F_e (R_TOL; looser only for a predictor).
    """
    t0 = time.perf_counter()
    nodes = [int(k) for k in np.atleast_1d(nodes)]
    forces = np.broadcast_to(np.asarray(forces, float), (len(nodes),))
    omegas = np.broadcast_to(np.asarray(omegas, float), (len(nodes),))
    nn = bar.n_nodes
    for k in nodes:
        if not 0 <= k < nn:
            raise InputError(f"tool node {k} out of range 0..{nn - 1}", "aot_node")
        if bar.free[k] == 0:
            raise InputError("the AOT node cannot be a fixed node", "aot_node")
    if np.any(~(omegas > 0)):
        raise InputError("omega must be > 0", "omega")
    H = int(harmonics)
    if H < 1:
        raise InputError("harmonics must be >= 1", "harmonics")
    env_sq = np.zeros(nn)
    vel_sq = np.zeros(nn)
    f0 = None
    tools, Us, iters, ok_all, fallbacks = [], [], 0, True, []
    eq_sq = np.zeros(nn)
    active = [(j, k, F, w) for j, (k, F, w) in enumerate(zip(nodes, forces, omegas)) if F > 0]
    for j, k, F, w in active:
        start = None if U0 is None else U0[j]
        if H == 1:
            sol = describing_function(bar, k, F, w, U0=start, gain=gain)
        else:
            if start is None:
                first = describing_function(bar, k, F, w, gain=gain)
                iters += first.iterations
                start = first.U
            sol = harmonic_balance(bar, k, F, w, harmonics=H, eta=eta, U0=start,
                                   res_tol=res_tol,
                                   **({} if step_tol is None else {"tol": step_tol}))
        iters += sol.iterations
        # peaks on at least ENVELOPE_SAMPLES, finer than the AFT needs for the harmonics
        nt = max(samples(H, eta), ENVELOPE_SAMPLES)
        if H == 1:                      # one harmonic: amplitudes in closed form
            env = np.abs(sol.U[:, 0])
            vel = w * env
        else:
            # peak-to-peak of the synthesised u(t), u'(t) on the AFT grid (compiled)
            ct, st = dft_tables(nt, H)
            env, vel = amplitudes(np.ascontiguousarray(sol.U.real),
                                  np.ascontiguousarray(sol.U.imag), float(w), ct[:1], st[:1])
            # AFT on a sliding string can settle on a near-zero amplitude and call it
            # converged; the describing function it started from bounds a real response
            # within tens of per cent, so a collapse far below it is not a solution.
            df_amp = float(np.abs(np.asarray(start)[k, 0]))
            if not env[k] >= 0.2 * df_amp:
                # not a solution: fall back to the describing function for this tool (its
                # fundamental, no higher harmonics) and say so
                import warnings
                warnings.warn(f"harmonic balance with H = {H}: the amplitude at the tool "
                              f"collapsed to {env[k]:.3g} m against {df_amp:.3g} m of the "
                              "describing function; the describing function is used",
                              RuntimeWarning, stacklevel=2)
                df = describing_function(bar, k, F, w, gain=gain)
                iters += df.iterations
                U = np.zeros_like(sol.U)
                U[:, 0] = df.U[:, 0]
                sol = dataclasses.replace(sol, U=U, converged=df.converged, mean=None)
                fallbacks.append(k)
                env, vel = amplitudes(np.ascontiguousarray(U.real),
                                      np.ascontiguousarray(U.imag), float(w), ct[:1], st[:1])
        ok_all &= sol.converged
        env_sq += env ** 2
        closed = H == 1 and bar.coulomb and not bar.rotating
        # the law it solved: the mean of the solver's last evaluation where it kept it
        # (that evaluation is at U with the same eta), else evaluated here
        own = None if closed else sol.mean if (H > 1 and sol.mean is not None) else \
            mean_friction(bar, sol.U, w, eta)
        # several tools combine by the RMS rule on the amplitude of the harmonic slip with
        # the same mean friction (for one harmonic the velocity amplitude itself); the peak
        # velocity of a multi-harmonic slip would overstate its reduction
        vel_sq += vel ** 2
        eq_sq += (vel if closed or bar.rotating else _eq5_amplitude(bar, own, vel)) ** 2
        if len(active) == 1:
            f0 = _eq5_node_mean(bar, vel) if closed else own
        tools.append(influence_extent(bar.s, env, k, threshold).of_tool(
            "", bar.s[k], node=k, force_N=float(F), frequency_Hz=float(w) / (2 * math.pi),
            iterations=sol.iterations, converged=bool(sol.converged)))
        Us.append(sol.U)
    env = np.sqrt(env_sq)
    vel = np.sqrt(vel_sq)
    trib = lump(np.diff(bar.s))
    if f0 is None:
        f0 = _eq5_node_mean(bar, np.sqrt(eq_sq)) if tools else np.zeros(nn)
    u_bar = _mean_static(bar, f0)
    mean_t = bar.ke * np.diff(u_bar)
    first = tools[0] if tools else None
    x = bar.s - (bar.s[nodes[0]] if nodes else 0.0)
    return HarmonicResult(
        x=x, s=bar.s, envelope=env, velocity_amplitude=vel, mean_displacement=u_bar,
        mean_friction=f0 / trib, mean_tension_change=mean_t,
        influence_length=first.length_m if first else 0.0,
        u_max=first.u_max_m if first else 0.0, harmonics=H, iterations=iters,
        converged=bool(ok_all), wall_time=time.perf_counter() - t0, threshold=threshold,
        aot_nodes=np.asarray(nodes, np.int64), tools=tools, U=Us, fallbacks=fallbacks)


def _eq5_amplitude(bar: HarmonicBar, f0: np.ndarray, vel: np.ndarray) -> np.ndarray:
    """Velocity amplitude A (m/s) of the harmonic slip V + A sin whose Eq. 5 mean friction
    (Coulomb, mu_d) equals the node's mean relative friction ``f0`` (N): the inverse of
    :func:`_eq5_node_mean`; ``vel`` where the slip does not reverse or V = 0 (no inverse)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        mean_sign = np.where(bar.p_d > 0, (bar.p_ref * bar.free - f0) /
                             np.where(bar.p_d > 0, bar.p_d, 1.0), 1.0)
        ms = np.abs(np.clip(mean_sign, -1.0, 1.0))
        a = abs(bar.rop) / np.sin(0.5 * math.pi * ms)
    ok = (bar.rop != 0) & (bar.p_d > 0) & (bar.free > 0) & (ms < 1.0 - 1e-12) & np.isfinite(a)
    return np.where(ok, a, np.minimum(vel, abs(bar.rop)) if bar.rop != 0 else vel)


def _eq5_node_mean(bar: HarmonicBar, vel: np.ndarray) -> np.ndarray:
    """Mean relative friction per node (N) for a harmonic slip V + A sin with A = ``vel``
    (Eq. 5 with mu_s = mu_d: P (2/pi) arcsin(V/A)), minus the reference."""
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(vel > 0, np.clip(bar.rop / np.where(vel > 0, vel, 1.0), -1.0, 1.0),
                     np.sign(bar.rop))
    mean_sign = np.where(vel > 0, 2 / math.pi * np.arcsin(s), s)
    return -(bar.p_d * mean_sign - bar.p_ref) * bar.free


def quasi_static_describing_function(force, load, ea):
    """Closed-form describing-function zone of a point force on a long uniform bar in the
    quasi-static limit (omega -> 0), uniform friction load q = mu f_n (N/m), EA (N).

    The logarithmic-spiral solution of the module docstring: L = sqrt(3) pi/4 lambda_F and
    u_max = pi/(2 sqrt(2)) F_e lambda_F/(8 EA), lambda_F = F_e/q, against the exact L =
    lambda_F and u_max = F_e lambda_F/(8 EA) of Eq. 10.

    Returns (L, u_max) in m.
    """
    lam_f = float(force) / float(load)
    return (math.sqrt(3) * math.pi / 4 * lam_f,
            math.pi / (2 * math.sqrt(2)) * float(force) * lam_f / (8 * float(ea)))


def harmonic_straight(length, od, id, inclination, mu_s, mu_d, force, omega,
                      youngs_modulus=210e9, density=7850.0, rop=0.0, v0=None,
                      element_length=None, top="fixed", bottom="free", harmonics=1,
                      threshold=DEFAULT_THRESHOLD, eta=ETA) -> HarmonicResult:
    """Frequency-domain counterpart of :func:`aotdrag.dynamics.simulate_straight`: the same
    straight string (AOT at mid-length, f_n = rho g A sin i, inclination in DEGREES, the
    same default element length and boundary conditions), solved by harmonic balance with
    ``harmonics`` harmonics (1 = describing function).

    Parameters
    ----------
    length, od, id, inclination, mu_s, mu_d, force, omega, youngs_modulus, density, rop, v0,
    element_length, top, bottom : as :func:`aotdrag.dynamics.simulate_straight`.
    harmonics : int
        Number of odd harmonics (1 = describing function; more is not robust on sliding
        strings yet, see docs/aot-models.md).
    threshold : float
        Envelope fraction that ends the zone, as the time domain.
    eta : float
        Regularisation of the friction phasor.

    Returns
    -------
    HarmonicResult with ``x``, ``envelope``, ``influence_length``, ``u_max``,
    ``wave_length``, ``force_length``.

    Examples
    --------
    The string of :func:`simulate_straight`'s example, about 30 times faster; the single
    harmonic leaves the zone some 10-15 % short of the time domain there:

    >>> import math
    >>> from aotdrag.dynamics import harmonic_straight
    >>> h = harmonic_straight(600.0, 0.127, 0.108, 90.0, 0.3, 0.3, 20e3, 2 * math.pi * 15,
    ...                       element_length=2.0)
    >>> 380.0 < h.influence_length < 473.0
    True
    """
    s = straight_string(length, od, id, inclination, mu_d, force, omega, youngs_modulus,
                        density, element_length)
    bar = bar_from_elements(s.h, s.ea, s.rho_a, s.f_n, mu_s, mu_d, v0, rop, top=top,
                            bottom=bottom)
    res = solve_tools(bar, len(s.h) // 2, force, omega, harmonics, threshold=threshold,
                      eta=eta)
    res.wave_length = s.wave_length
    res.force_length = s.force_length
    return res
