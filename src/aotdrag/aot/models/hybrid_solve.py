"""The hybrid model's reduced time-domain driver: Eq. 3 window by window, with the slow
mean motion projected out at the start and a stop on what the T&D reads.

The kernel is the coupled dynamics' own (:meth:`aotdrag.dynamics.periodic.AxialProblem.
advance`, explicit central differences with the exact Eq. 1 stick/slip projection); only
the driving of the windows differs from :func:`aotdrag.dynamics.periodic.run_periodic`.

Why: on a long sliding string the periodic regime is reached slowly. The envelope
settles in some hundred windows, but the window-mean displacement u_bar creeps for
several hundred more (multi-04 of the second round: the envelope's change below 1e-3 after
130 windows, the mean's after 565, the total mean friction 9 % short at 130): where the
string vibrates the dither turns Coulomb friction into a viscous drag on the slow motion,
so u_bar relaxes by diffusion over kilometres, and where it only slides the slow motion is
undamped.

What, per window of length T (the tools' common period):

* **Projection of the mean motion** (the first ``projection_windows`` windows after the
  first): in the periodic regime the window mean of Eq. 3 is K u_bar = F (the window
  mean of the excitation is zero over whole periods and the momentum returns), F the
  window-mean relative friction force per node (Eq. 2). The state is moved onto it:
  u += K^-1 F - u_bar, and the window-mean velocity (u(T) - u(0)) / T, the creep, is
  taken out of v. Both corrections vanish on a periodic solution, so the solution sought
  is unchanged; they remove the slow mode's energy in one step instead of its decay.
  With a hook K holds its spring at the top node; a viscous damping's window-mean force
  -C creep vanishes with the creep taken out, so F is the friction alone (measured
  against adding it: docs/aot-models.md, "Damping in the hybrid's time domain").
* **Stop on the mean friction** (what feeds the T&D, through the coefficient change per
  element): after the projection, when the envelope changes by at most ``tol`` of its
  largest value from one window to the next and the total window-mean friction by at most
  ``drift_fraction`` times ``tol`` of itself over ``drift_windows`` windows; the mean displacement itself need not
  settle (it does not enter the T&D).

The last window run is the statistics window (no extra one: every window accumulates the
full statistics, which the friction test needs anyway).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import cho_solve_banded, cholesky_banded

from ...dynamics.periodic import PeriodicOptions, PeriodicResponse, run_periodic, window_statistics
from ...dynamics.windows import block_add, reduced_windows, settled_windows

__all__ = ["STATIONARY_BLOCK", "ReducedOptions", "SettledResponse", "run_reduced", "run_settled",
           "static_mean"]

#: Windows per block of the stationarity test (:class:`_Blocks`).
STATIONARY_BLOCK = 20
#: The block test starts once the per-window change is at most this times tol.
STATIONARY_ONSET = 30.0
#: Windows at the end of a run that reached neither a periodic nor a steady state whose
#: means are its answer (a self-excited stick-slip under Eq. 1's velocity weakening: the
#: last window's gain moved by +-8 % with a 1e-9 m change of bit depth on a j-well variant).
NOT_PERIODIC_TAIL = 200
#: The total friction's change from block to block must be at most this times tol.
STATIONARY_DRIFT_FRACTION = 0.2


@dataclass(kw_only=True)
class SettledResponse(PeriodicResponse):
    """:class:`~aotdrag.dynamics.periodic.PeriodicResponse` of the hybrid's drivers;
    ``stationary``: the run stopped on the block test (:class:`_Blocks`), its statistics
    the means over the last block, not one window's; ``block_means``: True where the
    statistics are the last block's means (stationary), the number of windows averaged
    where the run was neither periodic nor steady (the last ``tail`` windows' means), False
    for one window's."""

    stationary: bool = False
    block_means: bool | int = False


class _Blocks:
    """The stationarity test: the means over consecutive blocks of ``size`` windows of the
    envelope (relative to its largest value) and of the total window-mean friction (what
    the T&D reads, relative to itself) change by at most ``tol`` from one block to the
    next. Where the motion is not periodic but its statistics are steady (a stick-slip
    near the free bit that does not repeat every window: nearbit-03 at rest, an envelope
    that moves by 0.5-1 % from window to window, its 20-window mean by 0.01-0.04 %),
    this stops the run on what the T&D reads, as :func:`run_reduced` does; the mean
    displacement, which the T&D does not read, need not settle (at rest the stuck string
    creeps). Where the motion becomes periodic the per-window test stops it first or
    within a block.

    The state lives in the arrays of the compiled window loops (:mod:`aotdrag.dynamics.
    windows`), which run this test inside their loop: ``blocks`` (2, 4, n+1) the running
    sums and the last block's means, ``info`` (windows summed, a last block exists, the
    last change, the last block's total friction)."""

    def __init__(self, size, tol, nn=None):
        self.size, self.tol = int(size), float(tol)
        self.blocks = self.info = None
        if nn is not None:
            self._allocate(nn)

    def _allocate(self, nn):
        self.blocks, self.info = np.zeros((2, 4, nn)), np.zeros(4)
        self.info[2] = np.inf

    @property
    def prev(self):
        """The last block's means (envelope, mean u, mean fsum per step, velocity
        amplitude) per node; None before a block ended."""
        if self.info is None or not self.info[1]:
            return None
        return tuple(self.blocks[1].copy())

    @property
    def change(self) -> float:
        """The last block-to-block change (inf before two blocks ended)."""
        return float("inf") if self.info is None else float(self.info[2])

    def add(self, st, M, m):
        """Add a window's statistics (``window_statistics`` layout, M steps, node masses
        m); True when a block ended and its means passed the test against the previous
        block's."""
        if self.size <= 0:
            return False
        if self.blocks is None:
            self._allocate(len(m))
        m = np.ascontiguousarray(m, dtype=float)
        return bool(block_add(tuple(np.ascontiguousarray(a, dtype=float) for a in st[:8]),
                              int(M), m,
                              self.size, self.tol, float(STATIONARY_DRIFT_FRACTION),
                              self.blocks, self.info, np.empty(len(m))))


def _response(problem, stats, work, periods, converged, change, u, v, stationary=False,
              block_means=None):
    """The :class:`SettledResponse` of per-node statistics ``stats`` = (envelope, mean u,
    mean fsum per step, velocity amplitude) (m, m, kernel units, m/s)."""
    env, mean_u, fmean, vamp = stats
    m, trib, dt = problem.nodes.m, problem.nodes.trib, problem.dt
    return SettledResponse(
        envelope=env, velocity_amplitude=vamp, mean_displacement=mean_u,
        mean_friction=fmean * m / dt / trib, mean_tension_change=problem.ke * np.diff(mean_u),
        excitation_work=float(work[0]), friction_work=float(work[1]),
        viscous_work=float(work[2]), periods=periods, converged=converged, change=change,
        n_steps=periods * problem.steps, u=u, v=v, stationary=stationary,
        block_means=stationary if block_means is None else block_means)


def _window(st, M):
    umin, umax, usum, vmin, vmax, fsum = st[:6]
    return 0.5 * (umax - umin), usum / M, fsum / M, 0.5 * (vmax - vmin)


def run_settled(problem, tol=1e-3, min_windows=2, max_windows=2000, *, block=STATIONARY_BLOCK,
                u_init=None, v_init=None, tail=None) -> SettledResponse:
    """The dynamics' driver (:func:`aotdrag.dynamics.periodic.run_periodic`: the per-window
    test on the envelope and the mean displacement, then one statistics window; the same
    windows and the same answer where it stops there) with the block test of
    :class:`_Blocks` as a second stop (``block`` windows per block; 0: none). A rotating
    string keeps :func:`~aotdrag.dynamics.periodic.run_periodic` itself (its test of the
    mean friction's residue). Where neither test passes in ``max_windows``, the answer is
    the means over the last ``tail`` windows (None: :data:`NOT_PERIODIC_TAIL`; at most a
    quarter of them), not one window's:
    a steadier sample of a motion that does not repeat."""
    if problem.nodes.rotating or block <= 0:
        import warnings as _w
        with _w.catch_warnings():    # non-convergence is said on the result instead
            _w.simplefilter("ignore", RuntimeWarning)
            r = run_periodic(problem, PeriodicOptions(tol, min_windows, max_windows),
                             u_init=u_init, v_init=v_init, name="hybrid")
        return SettledResponse(**{f: getattr(r, f) for f in r.__dataclass_fields__})
    nn = problem.n + 1
    u, v = _initial(problem, u_init, v_init)
    state = (u, v)
    M = problem.steps
    tail = NOT_PERIODIC_TAIL if tail is None else int(tail)
    tail = max(min(tail, max_windows // 4), 0)
    # the windows and their tests in one compiled loop (dynamics.windows: the Python loop's
    # arithmetic, bit for bit), which stops at the window where a test first passes
    st = window_statistics(nn)
    blocks = _Blocks(block, tol, nn)
    tails, tail_info = np.zeros((4, nn)), np.zeros(1)
    how, p, change, work = settled_windows(
        problem.kernel_arguments(), state, st, problem.nodes.m, float(problem.window),
        float(tol), (int(min_windows), int(max_windows), tail), int(block),
        float(STATIONARY_DRIFT_FRACTION), float(STATIONARY_ONSET), blocks.blocks,
        blocks.info, tails, tail_info)
    if how == 2:
        return _response(problem, blocks.prev, _work(problem, st, work), p, True,
                         blocks.change, u, v, stationary=True)
    converged = how == 1
    n_acc = int(tail_info[0])
    if not converged and n_acc > 0:
        # not periodic, nor steady to tol: the last windows' means are a steadier sample of
        # the motion than its last window (multi-02: the last windows' gains of three
        # passes 1.5 % apart)
        return _response(problem, tuple(a / n_acc for a in tails), _work(problem, st, work),
                         p, False, change, u, v, block_means=n_acc)
    st = window_statistics(nn)     # the statistics window, as the dynamics' driver
    work = problem.advance(True, state, p * problem.window, M, st)
    p += 1
    return _response(problem, _window(st, M), _work(problem, st, work), p, converged, change,
                     u, v)


def _initial(problem, u_init, v_init):
    """The start (u, v) per node: zeros, or the ones given, held at the fixed nodes."""
    nn = problem.n + 1
    free = np.asarray(problem.free, float)
    u = np.zeros(nn) if u_init is None else np.array(u_init, dtype=float) * free
    v = np.zeros(nn) if v_init is None else np.array(v_init, dtype=float) * free
    return u, v


def _work(problem, st, excitation):
    """(excitation, friction, viscous) work of the window of statistics ``st`` (J)."""
    m = problem.nodes.m
    return (float(excitation), float(np.sum(st[6] * m / 2.0)), -float(np.sum(st[7] * m)))


@dataclass(frozen=True)
class ReducedOptions:
    """tol : the envelope's change per window (relative to its largest value) and the
    total mean friction's drift over ``drift_windows`` windows (relative to itself) below
    which the run stops. min_windows, max_windows : bounds on the windows run (the last
    one is the statistics window). projection_windows : windows whose end state is
    projected onto the mean balance K u_bar = F (0: none, the plain dynamics), from
    window ``projection_start`` on (1 the first). drift_windows : the span of the
    friction test, whose drift must be at most ``drift_fraction`` of ``tol`` (below the
    coupling's tolerance on the gain, so that the passes settle)."""

    tol: float = 1e-3
    min_windows: int = 3
    max_windows: int = 2000
    projection_windows: int = 25
    projection_start: int = 6
    drift_windows: int = 10
    drift_fraction: float = 0.2
    block: int = 0


def _stiffness(problem):
    """Cholesky factor (banded, upper) of the stiffness matrix K (N/m) restricted to the
    problem's free nodes (a hook's spring at the top node included), and their indices;
    None where nothing holds the bar (K singular)."""
    free = np.flatnonzero(np.asarray(problem.free) > 0)
    nn = problem.n + 1
    k_top = float(getattr(problem, "k_top", 0.0) or 0.0)
    if (free.size == nn and k_top <= 0) or free.size == 0:
        return None
    ke = np.asarray(problem.ke, float)
    diag = np.zeros(nn)
    diag[0] += k_top
    diag[:-1] += ke
    diag[1:] += ke
    off = np.where(np.diff(free) == 1, -ke[free[:-1]], 0.0)   # neighbours both free
    ab = np.zeros((2, free.size))
    ab[1] = diag[free]
    ab[0, 1:] = off
    return cholesky_banded(ab), free


def static_mean(problem, force, factor=None) -> np.ndarray:
    """The displacement u (m, per node, 0 at fixed nodes) of K u = ``force`` (N per node)
    on the problem's bar: the window-mean balance of Eq. 3 in the periodic regime
    (module docstring). ``factor``: :func:`_stiffness` of the problem, if at hand."""
    factor = _stiffness(problem) if factor is None else factor
    out = np.zeros(problem.n + 1)
    if factor is None:
        return out
    cb, free = factor
    out[free] = cho_solve_banded((cb, False), np.asarray(force, float)[free])
    return out




def run_reduced(problem, options: ReducedOptions = ReducedOptions(), *, u_init=None,
                v_init=None) -> PeriodicResponse:
    """Run ``problem`` (:class:`~aotdrag.dynamics.periodic.AxialProblem`) window by window
    with the mean-motion projection and the friction stop of the module docstring.

    u_init, v_init : initial displacement (m) and half-step velocity (m/s) per node
    (default zeros, the static state). Returns the statistics of the last window run
    (:class:`~aotdrag.dynamics.periodic.PeriodicResponse`; ``converged`` False when
    ``max_windows`` were run without meeting the test, ``change`` the larger of the two
    relative changes of the last window)."""
    nn = problem.n + 1
    free = np.asarray(problem.free, float)
    u, v = _initial(problem, u_init, v_init)
    state = (u, v)
    M, T, dt = problem.steps, float(problem.window), problem.dt
    m = problem.nodes.m
    factor = _stiffness(problem) if options.projection_windows > 0 else None
    last_projection = 0 if factor is None else \
        options.projection_start + options.projection_windows - 1
    first = options.projection_start
    end = first + options.projection_windows
    p_max = max(options.max_windows, 1)
    # the windows and their tests run compiled (dynamics.windows: the Python loop's
    # arithmetic, bit for bit) up to the next projected window, which runs alone and is
    # projected here; each call returns at the window where a test first passes
    kernel = problem.kernel_arguments()
    st = window_statistics(nn)
    prev, totals = np.zeros((2, nn)), np.zeros(p_max)
    blocks = _Blocks(options.block, options.tol, nn)
    drift = (float(options.tol), int(options.drift_windows), float(options.drift_fraction),
             float(STATIONARY_DRIFT_FRACTION))
    tests = (int(max(options.min_windows, last_projection + 2)), int(options.block),
             int(last_projection), int(options.min_windows))
    change = float("nan")
    how, p = 0, 0
    while p < p_max:
        # window p + 1 is projected when first <= p + 1 < end and p + 1 < max_windows
        projecting = factor is not None and first <= p + 1 < end and p + 1 < options.max_windows
        stop = p + 1 if projecting else \
            (min(p_max, first - 1) if factor is not None and p + 1 < first else p_max)
        u_start = u.copy() if projecting else None
        how, p, change, work = reduced_windows(kernel, state, st, m, T, p, stop, change, prev,
                                               totals, drift, tests, blocks.blocks,
                                               blocks.info)
        if how:
            break
        if projecting:
            force = st[5] * m / (dt * M)                # window-mean relative friction, N
            creep = (u - u_start) / T        # the window-mean velocity
            # the mean of u^n, the displacements the forces were computed from
            mean_u = st[2] / M - (u - u_start) / M
            u += (static_mean(problem, force, factor) - mean_u) * free
            v -= creep * free
    stationary = how == 2
    # the statistics of the last window run (kept in st), or the last block's means
    return _response(problem, blocks.prev if stationary else _window(st, M),
                     _work(problem, st, work), p, how > 0,
                     blocks.change if stationary else change, u, v, stationary)
