"""The one periodic driver of the axial FE model (Eq. 3), for a straight bar or a case mesh.

:class:`AxialProblem` holds everything the compiled kernel
(:func:`aotdrag.dynamics.axial.advance_period`) needs: element stiffnesses, lumped node
masses and friction bounds (:func:`~aotdrag.dynamics.axial.node_friction`), boundary
conditions, the tools' (force, frequency, phase), the excitation window and the time step.
It is built once, with one set of checks, by :meth:`AxialProblem.build`, from the element
arrays of a bar (:func:`simulate_bar`, :func:`simulate_straight`) or of the
re-discretised mesh of a case (:func:`aotdrag.dynamics.simulate`).

:func:`run_periodic` advances a problem one window at a time to the periodic regime and
returns the statistics of one more window (:class:`PeriodicResponse`):

* the window is one excitation period (or the common period of several tools), holding
  an integer number of steps ``dt = window / ceil(window / (safety min_e h_e/c_e))``
  (CFL of the shortest element, ``c_e = sqrt(EA/(rho A))``);
* after each window the change of the per-node displacement envelope ``(max - min)/2``
  and of the per-node mean displacement is compared with the previous window: the regime
  is periodic when ``max |change| <= tol * max envelope`` (after at least
  ``min_periods``); ``max_periods`` caps the run (``converged`` False, a RuntimeWarning);
* with a rotating pipe the window-mean total relative friction and the window-mean
  tension change of the top element must also change by at most ``tol`` of the former
  over ``rotating_windows`` consecutive windows (floored at ``rotating_floor`` of the
  kinetic capacity; :class:`PeriodicOptions`): there the mean friction is a second-order
  residue of the oscillation (about ``V A / v_rot^2`` of its amplitude), which the
  envelope test does not bound (measured in docs/aot-models.md, 'Rotation');
* one more window with full statistics (optionally cut into ``snapshots`` chunks) gives
  the outputs.

``progress(done, total)`` is called after every window: ``done`` windows run, ``total``
the expected number including the statistics window, extrapolated from the geometric
decay of the change (:func:`expected_windows`; at most ``max_periods + 1``; None while
there is no estimate yet).
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from ..errors import InputError
from ..friction import coefficient
from ..units import G
from .axial import NodeFriction, advance_period, node_friction
from .bar import bar_elements, per_element
from .envelope import DEFAULT_THRESHOLD, influence_extent
from .response import AxialResponse

__all__ = [
    "AxialProblem",
    "AxialResult",
    "Bar",
    "BarSolver",
    "Drive",
    "PeriodicOptions",
    "PeriodicResponse",
    "expected_windows",
    "run_periodic",
    "simulate_bar",
    "simulate_straight",
]

@dataclass(frozen=True)
class PeriodicOptions:
    """Settings of the periodic driver (:func:`run_periodic`).

    tol : periodic-regime tolerance on the per-window change of the envelope and of the
        mean displacement, relative to the largest envelope.
    min_periods, max_periods : bounds on the number of transient windows.
    fixed_periods : run exactly this many windows before the statistics window, without
        the periodic-regime test (e.g. undamped frictionless checks); None: the test.
    snapshots : number of displacement snapshots stored over the statistics window.
    rotating_windows : rotating pipe: the window-mean total friction and top tension change
        must also change by at most tol (relative) over this many consecutive windows ...
    rotating_floor : ... relative to their value, floored at this fraction of the total
        kinetic capacity sum mu_d N_i (so a mean friction of 0, e.g. rotating off bottom,
        is reachable).
    """

    tol: float = 1e-3
    min_periods: int = 3
    max_periods: int = 2000
    fixed_periods: int | None = None
    snapshots: int = 0
    rotating_windows: int = 3
    rotating_floor: float = 1e-6


# --------------------------------------------------------------------------------------
# Settings: the bar, the drive, the solver
# --------------------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class Bar:
    """An axial bar as given, surface -> bit (SI; checked by :meth:`AxialProblem.build`).

    h : element lengths, m (n,).   ea : axial stiffness E A per element, N.
    mass_per_length : rho A per element, kg/m.   f_n : normal contact force per length per
    element, N/m (>= 0).   mu_s, mu_d : static / dynamic friction coefficients of Eq. 1.
    v0 : V_g^0 of Eq. 1, m/s (ignored where mu_s == mu_d; may be None when mu_s == mu_d
    everywhere).   top, bottom : ``"fixed"`` or ``"free"`` for node 0 / node n; top
    ``"hook"``: node 0 free on the spring ``hook``.
    damping : viscous damping per unit length per element, N s/m per m (None: none;
    :mod:`aotdrag.dynamics.damping`).   hook : ``(k, M)``: the top node's spring to ground
    (N/m) and added mass (kg) with ``top="hook"``.
    Every per-element field is a scalar or n values.
    """

    h: object
    ea: object
    mass_per_length: object
    f_n: object
    mu_s: object
    mu_d: object
    v0: object = None
    top: str = "fixed"
    bottom: str = "free"
    damping: object = None
    hook: tuple | None = None


@dataclass(frozen=True, eq=False)
class Drive:
    """What drives the bar: the tools and the steady motion (SI).

    aot_node : node index (or indices) of the excited tool(s).   force : F_e per tool, N
    (scalar or one per tool).   omega : angular frequency per tool, rad/s.   phase : phase
    per tool, rad.   rop : steady slip velocity along +MD (ROP, trip speed), m/s.
    v_rot : surface speed of rotation (rotary speed x contact radius) per element, m/s
    (>= 0; scalar or (n,)); None or all zero = no rotation.  With rotation the contact
    always slides and the axial friction is -mu(s) N w / s (:mod:`aotdrag.dynamics.axial`).
    """

    aot_node: object
    force: object
    omega: object
    rop: float = 0.0
    v_rot: object = None
    phase: object = 0.0


@dataclass(frozen=True)
class BarSolver:
    """How the bar is solved: the time step, the friction law, the periodic driver and the
    reading of the zone.

    v_reg : regularisation speed, m/s; None = exact stick/slip projection.
    safety : fraction of the CFL limit min(h/c) used for the time step.
    dt : optional upper bound of the time step, s.
    periodic : :class:`PeriodicOptions` of :func:`run_periodic`.
    threshold : relative envelope threshold of the influence zone
        (:func:`~aotdrag.dynamics.envelope.influence_extent`).
    keep_state : store the final u, v arrays in the result.
    """

    v_reg: float | None = None
    safety: float = 0.9
    dt: float | None = None
    periodic: PeriodicOptions = PeriodicOptions()
    threshold: float = DEFAULT_THRESHOLD
    keep_state: bool = False

    @classmethod
    def from_keywords(cls, **keywords) -> BarSolver:
        """The solver from flat keywords (a study's settings mapping): its own field names
        and those of :class:`PeriodicOptions`; another name is an
        :class:`~aotdrag.errors.InputError` naming it."""
        own = {f.name for f in dataclasses.fields(cls)} - {"periodic"}
        driver = {f.name for f in dataclasses.fields(PeriodicOptions)}
        unknown = sorted(set(keywords) - own - driver)
        if unknown:
            raise InputError(f"unknown solver setting(s) {', '.join(unknown)}; use "
                             f"{', '.join(sorted(own | driver))}", unknown[0])
        return cls(periodic=PeriodicOptions(**{k: v for k, v in keywords.items()
                                               if k in driver}),
                   **{k: v for k, v in keywords.items() if k in own})


# --------------------------------------------------------------------------------------
# Problem
# --------------------------------------------------------------------------------------

@dataclass(frozen=True)
class AxialProblem:
    """One axial FE problem, ready for :func:`run_periodic` (arrays surface -> bit).

    Per element (n): h (m), ea (N), mass (kg/m), ke = EA/h (N/m), contact_force f_n (N/m),
    mu_reference (the static coefficient the relative friction is measured from).
    Per node (n+1): s (distance from node 0, m), the lumped ``nodes``
    (:class:`~aotdrag.dynamics.axial.NodeFriction`: mass, tributary length, friction
    bounds, free flags, kernel mode).  Per excited tool: tool_nodes, force (N), omega
    (rad/s), phase (rad).  speed: steady slip velocity (ROP, trip speed; m/s); top, bottom:
    ``"fixed"`` or ``"free"`` (top ``"hook"``: free on the spring k_top, N/m, with the
    block's mass in the node's); window (s), dt (s), steps (per window); damping: viscous
    damping per unit length per element (N s/m per m) or None.
    """

    h: np.ndarray
    s: np.ndarray
    ea: np.ndarray
    mass: np.ndarray
    ke: np.ndarray
    contact_force: np.ndarray
    mu_reference: np.ndarray
    nodes: NodeFriction
    tool_nodes: np.ndarray
    force: np.ndarray
    omega: np.ndarray
    phase: np.ndarray
    speed: float
    top: str
    bottom: str
    window: float
    dt: float
    steps: int
    v_rot: np.ndarray | None = None
    damping: np.ndarray | None = None
    k_top: float = 0.0

    @property
    def n(self) -> int:
        """Number of elements."""
        return self.h.shape[0]

    @property
    def free(self) -> np.ndarray:
        return self.nodes.free

    @classmethod
    def build(cls, bar: Bar, drive: Drive, solver: BarSolver = BarSolver(), *,
              mu_reference=None, window=None, tool_field="aot_node"):
        """Check the inputs and set up the problem.

        Parameters
        ----------
        bar : :class:`Bar` (element arrays and end conditions).
        drive : :class:`Drive` (tools, steady slip, rotation).
        solver : :class:`BarSolver` (its ``safety``, ``dt`` and ``v_reg`` are read here).
        mu_reference : reference coefficient per element (default mu(rop) of Eq. 1:
            then the relative friction is exactly Eq. 2; with rotation the axial part of
            the static split mu(s_0) rop / s_0, s_0 = sqrt(rop^2 + v_rot^2), as
            :func:`aotdrag.tnd.operations.friction_split`).
        window : excitation window, s (default one period; required when the tools'
            frequencies differ).
        tool_field : field named by the errors about the tools.
        """
        top, bottom = bar.top, bar.bottom
        tool_nodes, force, omega, phase = drive.aot_node, drive.force, drive.omega, \
            drive.phase
        speed, v_rot = drive.rop, drive.v_rot
        safety, dt, v_reg = solver.safety, solver.dt, solver.v_reg
        c_visc, hook = bar.damping, bar.hook
        if (top == "hook") != (hook is not None):
            raise InputError("a hook spring (k, M) goes with top='hook'", "top")
        bar = bar_elements(bar.h, bar.ea, bar.mass_per_length, bar.f_n, bar.mu_s, bar.mu_d,
                           bar.v0, "free" if top == "hook" else top, bottom)
        h, ea, rho_a, fn, mus, mud = bar.h, bar.ea, bar.mass, bar.f_n, bar.mu_s, bar.mu_d
        n, stribeck, free = bar.n, bar.stribeck, bar.free
        v0e = bar.v0 if stribeck else np.ones(n)
        nodes = np.atleast_1d(np.asarray(tool_nodes, dtype=np.int64))
        force = np.broadcast_to(np.asarray(force, dtype=float), nodes.shape).copy()
        omega = np.broadcast_to(np.asarray(omega, dtype=float), nodes.shape).copy()
        phase = np.broadcast_to(np.asarray(phase, dtype=float), nodes.shape).copy()
        if not np.all(omega > 0):
            raise InputError("omega must be > 0", "omega")
        if np.any(nodes < 0) or np.any(nodes > n):
            raise InputError(f"{tool_field} must be in 0..{n}", tool_field)
        if np.any(free[nodes] == 0):
            raise InputError("an AOT cannot sit on a fixed end node", tool_field)
        speed = float(speed)
        if window is None:
            if np.any(omega != omega[0]):
                raise InputError("tools with different frequencies need a common window",
                                 tool_field)
            window = 2 * math.pi / float(omega[0])
        window = float(window)

        # time step: CFL of the shortest element, integer steps per window
        c = np.sqrt(ea / rho_a)
        dt_max = safety * float(np.min(h / c))
        if dt is not None:
            dt_max = min(dt_max, float(dt))
        steps = math.ceil(window / dt_max - 1e-12)
        dtv = window / steps

        vr = None
        if v_rot is not None:
            vr = per_element(v_rot, n, "v_rot")
            if np.any(vr < 0):
                raise InputError("v_rot must be >= 0 (surface speed of rotation, m/s)",
                                 "v_rot")
            if not np.any(vr > 0):
                vr = None
        if mu_reference is None and vr is None:
            mu_ref = np.asarray(coefficient(speed, mus, mud, v0e), dtype=float) * np.ones(n)
        elif mu_reference is None:
            s0 = np.hypot(speed, vr)
            mag = np.asarray(coefficient(s0, mus, mud, v0e), dtype=float)
            mu_ref = np.where(s0 > 0, mag * speed / np.where(s0 > 0, s0, 1.0), 0.0)
        else:
            mu_ref = per_element(mu_reference, n, "mu_reference")
        if c_visc is not None:
            c_visc = per_element(c_visc, n, "damping")
            if np.any(c_visc < 0):
                raise InputError("damping must be >= 0 (N s/m per m)", "damping")
            if not np.any(c_visc > 0):
                c_visc = None
        k_top, m_top = (0.0, 0.0) if hook is None else (float(hook[0]), float(hook[1]))
        if not (k_top >= 0 and m_top >= 0 and math.isfinite(k_top + m_top)):
            raise InputError("the hook's stiffness and mass must be finite and >= 0", "hook")
        nf = node_friction(dtv, h, rho_a, fn, mus, mud, mu_ref, v0e, free, stribeck, v_reg,
                           vr, c_visc, m_top)
        return cls(h=h, s=np.concatenate([[0.0], np.cumsum(h)]), ea=ea, mass=rho_a,
                   ke=ea / h, contact_force=fn, mu_reference=mu_ref, nodes=nf,
                   tool_nodes=nodes, force=force, omega=omega, phase=phase, speed=speed,
                   top=top, bottom=bottom, window=window, dt=dtv, steps=steps, v_rot=vr,
                   damping=c_visc, k_top=k_top)

    def kernel_arguments(self) -> tuple:
        """What :func:`~aotdrag.dynamics.axial.advance_period` reads of the problem, as
        the compiled window loops of :mod:`aotdrag.dynamics.windows` take it: (mode,
        nodes, ke, tools, rop, vreg, dt, steps, ktop)."""
        nf = self.nodes
        return (int(nf.mode), nf.kernel, self.ke,
                (self.tool_nodes, self.force, self.omega, self.phase), float(self.speed),
                float(nf.vreg), float(self.dt), int(self.steps), float(self.k_top))

    def advance(self, full, state, t0, nsteps, stats) -> float:
        """``nsteps`` kernel steps from time ``t0`` (s) on ``state = (u, v)``, updating
        ``stats``; returns the excitation work (J)."""
        nf = self.nodes
        return advance_period(nf.mode, full, state, nf.kernel, self.ke,
                              (self.tool_nodes, self.force, self.omega, self.phase),
                              self.speed, nf.vreg, t0, self.dt, nsteps, stats, self.k_top)


# --------------------------------------------------------------------------------------
# Driver
# --------------------------------------------------------------------------------------

@dataclass(kw_only=True)
class RunState:
    """What a periodic run keeps of its statistics window when asked (else None):
    ``snapshots`` (k, n+1) of the displacement at ``snapshot_times`` (k,), s, and the final
    state ``u`` (m), ``v`` (m/s) per node."""

    snapshots: np.ndarray | None = field(default=None, repr=False)
    snapshot_times: np.ndarray | None = field(default=None, repr=False)
    u: np.ndarray | None = field(default=None, repr=False)
    v: np.ndarray | None = field(default=None, repr=False)


@dataclass(kw_only=True)
class PeriodicResponse(RunState):
    """Statistics of the last window of :func:`run_periodic`.

    Per node: envelope ((max - min)/2 of u, m), velocity_amplitude ((max - min)/2 of u',
    m/s), mean_displacement (m), mean_friction (window mean of the relative friction f_a
    per tributary length, N/m, positive along +MD).  Per element: mean_tension_change (EA
    times the window-mean strain, N, tension positive).  excitation_work, friction_work:
    work over the last window (J; friction_work < 0 is dissipation); viscous_work: that of
    the viscous damping (J, <= 0).  periods: windows run
    including the statistics window; converged; change (last relative change); n_steps;
    snapshots (k, n+1) and snapshot_times (k,) if asked; u, v: the final state.
    """

    envelope: np.ndarray
    velocity_amplitude: np.ndarray
    mean_displacement: np.ndarray
    mean_friction: np.ndarray
    mean_tension_change: np.ndarray
    excitation_work: float
    friction_work: float
    periods: int
    converged: bool
    change: float
    n_steps: int
    viscous_work: float = 0.0


def expected_windows(changes, tol, min_periods, max_periods) -> int | None:
    """Expected number of windows of a run, including the statistics window, or None
    while there is no estimate.

    ``changes``: the relative change after each window run so far (NaN after the first).
    The change is noisy (stick/slip, reflections), so the estimate follows its running
    minimum, which decays about geometrically: the rate is that of the running minimum
    over the second half of the windows run, extrapolated to ``tol``.  None before three
    such windows or while it does not decay.  At most ``max_periods + 1``.
    """
    p = len(changes)
    c = np.asarray(changes, dtype=float)
    c = np.where(np.isfinite(c) & (c > 0), c, np.inf)
    if p and c[-1] <= tol:
        total = p
    else:
        best = np.minimum.accumulate(c)[p // 2:]
        best = best[np.isfinite(best)]
        if best.size < 3 or not best[-1] < best[0]:
            return None
        rate = (math.log(best[-1]) - math.log(best[0])) / (best.size - 1)
        total = p + math.ceil(math.log(tol / best[-1]) / rate)
    total = min(max(total, min_periods, p), max(max_periods, p))
    return int(total) + 1


def window_statistics(nn):
    """Fresh ``stats`` of :func:`aotdrag.dynamics.axial.advance_period` for ``nn`` nodes
    (the kernel's layout: umin, umax, usum, vmin, vmax, fsum, wsum, vsum)."""
    return (np.full(nn, np.inf), np.full(nn, -np.inf), np.zeros(nn), np.full(nn, np.inf),
            np.full(nn, -np.inf), np.zeros(nn), np.zeros(nn), np.zeros(nn))


def run_periodic(problem: AxialProblem, options: PeriodicOptions = PeriodicOptions(), *,
                 u_init=None, v_init=None, progress=None, name="simulate",
                 windows="periods") -> PeriodicResponse:
    """Run ``problem`` to the periodic regime, then one window of statistics.

    Parameters
    ----------
    problem : :class:`AxialProblem`.
    options : :class:`PeriodicOptions` (tolerance, window bounds, snapshots).
    u_init, v_init : initial displacement (m) and half-step velocity v^{-1/2} (m/s) per
        node; default the static state (zeros).  Fixed nodes are set to 0.
    progress : optional ``progress(done, total)`` after each window (see the module).
    name, windows : the caller's name and its word for a window in the non-convergence
        warning.
    """
    tol, min_periods, max_periods = options.tol, options.min_periods, options.max_periods
    fixed_periods, snapshots = options.fixed_periods, options.snapshots
    nn = problem.n + 1
    free = problem.free
    u = np.zeros(nn) if u_init is None else np.array(u_init, dtype=float)
    v = np.zeros(nn) if v_init is None else np.array(v_init, dtype=float)
    if u.shape != (nn,) or v.shape != (nn,):
        raise InputError(f"u_init and v_init need {nn} node values", "u_init")
    u *= free
    v *= free
    state = (u, v)
    M, T = problem.steps, problem.window

    env_prev = mean_prev = None
    converged = False
    change = float("nan")
    changes = []
    total = None
    p = 0
    n_periods = max_periods if fixed_periods is None else int(fixed_periods)
    rotating = problem.nodes.rotating
    fric_prev, fric_changes = None, []
    fric_floor = options.rotating_floor * float(np.sum(problem.nodes.bd * problem.nodes.m)) \
        / problem.dt
    while p < n_periods:
        st = window_statistics(nn)
        problem.advance(rotating, state, p * T, M, st)
        p += 1
        env = 0.5 * (st[1] - st[0])
        mean = st[2] / M
        if env_prev is not None:
            scale = max(float(np.max(env)), 1e-300)
            change = max(float(np.max(np.abs(env - env_prev))),
                         float(np.max(np.abs(mean - mean_prev)))) / scale
        if rotating:
            # the mean axial friction of a rotating pipe is a small second-order residue of
            # a large oscillation, which the envelope test does not bound: also test the
            # window means of the total relative friction and of the top tension change
            # (the hookload change, frozen f_n; they differ by the momentum change)
            fric = float(np.sum(st[5] * problem.nodes.m)) / (problem.dt * M)
            top = float(problem.ke[0] * (mean[1] - mean[0]))
            if fric_prev is not None:
                fric_changes.append(max(abs(fric - fric_prev[0]), abs(top - fric_prev[1]))
                                    / max(abs(fric), fric_floor))
                change = max(change, max(fric_changes[-options.rotating_windows:]))
                if len(fric_changes) < options.rotating_windows:
                    change = max(change, 2 * tol)    # not tested over enough windows yet
            fric_prev = (fric, top)
        changes.append(change)
        if progress is not None:
            if fixed_periods is not None:
                total = n_periods + 1
            else:   # keep the last estimate while there is no new one
                total = expected_windows(changes, tol, min_periods, max_periods) or total
            progress(p, total)
        if fixed_periods is None and env_prev is not None and p >= min_periods \
                and change <= tol:
            converged = True
            break
        env_prev, mean_prev = env, mean
    if fixed_periods is not None:
        converged = True
    elif not converged:
        warnings.warn(f"{name}: periodic regime not reached in {max_periods} {windows} "
                      f"(last relative change {change:.3g} > tol {tol})", RuntimeWarning,
                      stacklevel=3)

    # statistics window (optionally in chunks for snapshots)
    st = window_statistics(nn)
    t0 = p * T
    work = 0.0
    snaps = snap_t = None
    if snapshots and snapshots > 0:
        k = int(snapshots)
        bounds = np.linspace(0, M, k + 1).round().astype(int)
        snaps = np.empty((k, nn))
        snap_t = np.empty(k)
        for j in range(k):
            work += problem.advance(True, state, t0 + bounds[j] * problem.dt,
                                    int(bounds[j + 1] - bounds[j]), st)
            snaps[j] = u
            snap_t[j] = t0 + bounds[j + 1] * problem.dt
    else:
        work = problem.advance(True, state, t0, M, st)
    p += 1
    if progress is not None:
        progress(p, p)
    umin, umax, usum, vmin, vmax, fsum, wsum, vsum = st
    m, trib = problem.nodes.m, problem.nodes.trib
    mean_u = usum / M
    return PeriodicResponse(
        envelope=0.5 * (umax - umin), velocity_amplitude=0.5 * (vmax - vmin),
        mean_displacement=mean_u, mean_friction=fsum * m / (problem.dt * M) / trib,
        mean_tension_change=problem.ke * np.diff(mean_u), excitation_work=float(work),
        friction_work=float(np.sum(wsum * m / 2.0)),
        viscous_work=-float(np.sum(vsum * m)), periods=p, converged=converged,
        change=change, n_steps=p * M, snapshots=snaps, snapshot_times=snap_t, u=u, v=v)


# --------------------------------------------------------------------------------------
# Straight bar
# --------------------------------------------------------------------------------------

@dataclass(kw_only=True)
class AxialResult(AxialResponse, RunState):
    """Periodic response of the axial FE model (:class:`AxialResponse`; outputs of the
    last period). ``tools``: one :class:`~aotdrag.aot.zone.Zone` per AOT, read off the
    envelope (``name`` empty, ``md_m`` its distance from node 0, ``node``, ``force_N``,
    ``frequency_Hz``). ``periods``: periods run (including the final statistics period);
    ``dt`` (s); ``n_steps`` (total steps); ``steps_per_period``; ``excitation_work`` and
    ``friction_work``: work over the last period (J; friction_work < 0 is dissipation);
    ``envelope_change`` (last relative change); :class:`RunState` when asked for.
    """

    periods: int
    dt: float
    n_steps: int
    steps_per_period: int
    excitation_work: float
    friction_work: float
    tools: list = field(default_factory=list)
    envelope_change: float = float("nan")
    viscous_work: float = 0.0

    def _run(self) -> dict:
        return {"periods": self.periods, "converged": self.converged, "dt": self.dt,
                "n_steps": self.n_steps}


def simulate_bar(bar: Bar, drive: Drive, solver: BarSolver = BarSolver(), *, u_init=None,
                 v_init=None, progress=None) -> AxialResult:
    """Axial FE time integration of a bar with an AOT to the periodic regime (Eq. 3).

    Parameters
    ----------
    bar : :class:`Bar`: element arrays (surface -> bit) and end conditions.
    drive : :class:`Drive`: the AOT node(s), F_e, omega (one frequency), ROP, rotation.
    solver : :class:`BarSolver`: time step, friction law, periodic driver, zone threshold.
    u_init, v_init, progress : see :func:`run_periodic`.

    Returns
    -------
    AxialResult
    """
    omega = float(drive.omega)
    if not omega > 0:
        raise InputError("omega must be > 0", "omega")
    problem = AxialProblem.build(bar, dataclasses.replace(drive, omega=omega), solver)
    r = run_periodic(problem, solver.periodic, u_init=u_init, v_init=v_init,
                     progress=progress, name="simulate_bar")
    aot = problem.tool_nodes
    s_pos = problem.s
    zones = [influence_extent(s_pos, r.envelope, int(a), solver.threshold).of_tool(
                 "", s_pos[a], node=int(a), force_N=float(f),
                 frequency_Hz=float(w) / (2 * math.pi))
             for a, f, w in zip(aot, problem.force, problem.omega)]
    keep = solver.keep_state
    return AxialResult(
        x=s_pos - s_pos[aot[0]], s=s_pos, envelope=r.envelope,
        velocity_amplitude=r.velocity_amplitude, mean_displacement=r.mean_displacement,
        mean_friction=r.mean_friction, mean_tension_change=r.mean_tension_change,
        influence_length=zones[0].length_m, u_max=zones[0].u_max_m, periods=r.periods,
        converged=r.converged, dt=problem.dt, n_steps=r.n_steps,
        steps_per_period=problem.steps, aot_nodes=aot, excitation_work=r.excitation_work,
        friction_work=r.friction_work, viscous_work=r.viscous_work,
        threshold=solver.threshold, tools=zones,
        envelope_change=r.change, snapshots=r.snapshots, snapshot_times=r.snapshot_times,
        u=r.u.copy() if keep else None, v=r.v.copy() if keep else None)


class StraightString(NamedTuple):
    """The uniform bar of the paper's parametric study (SI): element lengths ``h`` (m, an
    even count, so the mid-length tool is a node), ``ea`` (N), ``rho_a`` (kg/m), the normal
    load ``f_n`` (N/m), λ (m) and λ_F = F_e/(μ_d f_n) (m)."""

    h: np.ndarray
    ea: float
    rho_a: float
    f_n: float
    wave_length: float
    force_length: float


def straight_string(length, od, id, inclination, mu_d, force, omega, youngs_modulus=210e9,
                    density=7850.0, element_length=None) -> StraightString:
    """The straight string of :func:`simulate_straight` (and of the frequency-domain
    :func:`aotdrag.dynamics.harmonic_straight`, so both solve the same bar): steel area
    A = π (OD² − ID²)/4, f_n = ρ g A sin i (inclination in DEGREES, no buoyancy, as in the
    paper's Table 1 study), λ = √(E/ρ)/ω_e and λ_F = F_e/(μ_d f_n) (below Eq. 9); default
    element min(length/100, 2π λ/40, λ_F/40)."""
    length, od, id_ = float(length), float(od), float(id)
    if not length > 0:
        raise InputError("length must be > 0", "length")
    if not od > id_ >= 0:
        raise InputError("need od > id >= 0", "od")
    area = math.pi / 4 * (od ** 2 - id_ ** 2)
    E, rho = float(youngs_modulus), float(density)
    fn = rho * G * area * math.sin(math.radians(float(inclination)))
    lam = math.sqrt(E / rho) / float(omega)
    lam_f = float(force) / (float(mu_d) * fn) if fn > 0 and mu_d > 0 else math.inf
    if element_length is None:
        element_length = min(length / 100, 2 * math.pi * lam / 40, lam_f / 40)
    n = max(2, math.ceil(length / float(element_length)))
    n += n % 2
    h = np.full(n, length / n)
    return StraightString(h, E * area, rho * area, fn, lam, lam_f)


def simulate_straight(length, od, id, inclination, mu_s, mu_d, force, omega,
                      youngs_modulus=210e9, density=7850.0, rop=0.0, v0=None,
                      element_length=None, top="fixed", bottom="free",
                      solver: BarSolver = BarSolver(), *, u_init=None, v_init=None,
                      progress=None):
    """Axial FE model of a straight string with the AOT at mid-length (paper, Table 1).

    The normal load per length is the weight component f_n = rho g A sin(i) (A the steel
    area pi (OD^2 - ID^2)/4, g = 9.80665 m/s^2, no buoyancy), as in the paper's
    parametric study.

    Parameters
    ----------
    length : string length, m.   od, id : outer / inner diameter, m.
    inclination : i, DEGREES.   mu_s, mu_d : friction coefficients (Eq. 1).
    force : F_e, N.   omega : omega_e, rad/s.
    youngs_modulus : E, Pa.   density : rho, kg/m^3.   rop : m/s.
    v0 : V_g^0 of Eq. 1, m/s (needed when mu_s != mu_d).
    element_length : target element length, m; default
        min(length/100, 2 pi lambda/40, lambda_F/40) with lambda = sqrt(E/rho)/omega and
        lambda_F = F_e/(mu_d f_n).  The element count is made even so that the AOT is a node.
    top, bottom : boundary conditions (see :class:`Bar`).
    solver : :class:`BarSolver` (v_reg, safety, dt, the periodic driver's tol,
        min_periods, max_periods, snapshots, threshold, ...).
    u_init, v_init, progress : see :func:`run_periodic`.

    Returns
    -------
    AxialResult (with ``wave_length`` lambda and ``force_length`` lambda_F set).

    Examples
    --------
    A 600 m horizontal 5 in string at 20 kN and 15 Hz is in the wave regime
    (λ_F/λ ≈ 4.5); its zone is within a few per cent of Eq. 9, L = 2 √(λ_F² − λ²):

    >>> import math
    >>> from aotdrag.dynamics import simulate_straight
    >>> s = simulate_straight(600.0, 0.127, 0.108, 90.0, 0.3, 0.3, 20e3, 2 * math.pi * 15,
    ...                       element_length=2.0)
    >>> eq9 = 2 * math.sqrt(s.force_length ** 2 - s.wave_length ** 2)
    >>> abs(s.influence_length / eq9 - 1) < 0.05
    True
    """
    s = straight_string(length, od, id, inclination, mu_d, force, omega, youngs_modulus,
                        density, element_length)
    res = simulate_bar(Bar(s.h, s.ea, s.rho_a, s.f_n, mu_s, mu_d, v0, top, bottom),
                       Drive(len(s.h) // 2, force, omega, rop), solver, u_init=u_init,
                       v_init=v_init, progress=progress)
    res.wave_length = s.wave_length
    res.force_length = s.force_length
    return res
