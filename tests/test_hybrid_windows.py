"""The hybrid's time-domain drivers run their windows in compiled loops
(:mod:`aotdrag.dynamics.windows`, issue 24): the same windows, the same stops and the same
answers, bit for bit, as the Python loops they replace, which are kept here verbatim as the
reference (``_python_reduced``, ``_python_settled``, ``_PythonBlocks``).

The problems are the hybrid's own reduced grids of the cheap wells of tests/test_hybrid.py
(two tools sliding, the string at rest, Eq. 1's static peak, the hook and the mud's
damping), from rest and from a perturbed start, with the projection, the block test and a
window cap that cuts the run short.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from test_hybrid import AT_REST, AWAY, TWO_TOOLS, _context, _well

from aotdrag.aot.models import hybrid
from aotdrag.aot.models import hybrid_solve as hs
from aotdrag.dynamics import damping as dmp
from aotdrag.dynamics import windows
from aotdrag.dynamics.periodic import AxialProblem, Drive, window_statistics

STATIC_PEAK = {"friction": "{static: 0.33, dynamic: 0.28, v0: 0.03 m/s}", **AWAY}


# --------------------------------------------------------------------------------------
# The reference: the drivers' Python loops as they were (hybrid_solve before issue 24)
# --------------------------------------------------------------------------------------

class _PythonBlocks:
    def __init__(self, size, tol):
        self.size, self.tol = int(size), float(tol)
        self.prev = None
        self.acc = None
        self.n = 0
        self.change = float("inf")

    def add(self, st, M, m):
        if self.size <= 0:
            return False
        row = hs._window(st, M)
        self.acc = row if self.acc is None else tuple(a + b for a, b in zip(self.acc, row))
        self.n += 1
        if self.n < self.size:
            return False
        mean = tuple(a / self.n for a in self.acc)
        self.acc, self.n = None, 0
        prev, self.prev = self.prev, mean
        if prev is None:
            return False
        total, total_prev = float(np.sum(mean[2] * m)), float(np.sum(prev[2] * m))
        self.change = max(float(np.max(np.abs(mean[0] - prev[0])))
                          / max(float(np.max(mean[0])), 1e-300),
                          abs(total - total_prev) / max(abs(total), 1e-300)
                          / hs.STATIONARY_DRIFT_FRACTION)
        return self.change <= self.tol


def _python_settled(problem, tol=1e-3, min_windows=2, max_windows=2000, *,
                    block=hs.STATIONARY_BLOCK, u_init=None, v_init=None, tail=None):
    nn = problem.n + 1
    free = np.asarray(problem.free, float)
    u = np.zeros(nn) if u_init is None else np.array(u_init, dtype=float) * free
    v = np.zeros(nn) if v_init is None else np.array(v_init, dtype=float) * free
    state = (u, v)
    M, T = problem.steps, problem.window
    blocks = _PythonBlocks(block, tol)
    env_prev = mean_prev = None
    change = float("nan")
    p = 0
    converged = False
    started = False
    best, best_at = float("inf"), 0
    tail = hs.NOT_PERIODIC_TAIL if tail is None else int(tail)
    tail = max(min(tail, max_windows // 4), 0)
    acc, n_acc = None, 0
    changes = []
    while p < max_windows:
        st = window_statistics(nn)
        in_tail = tail > 0 and p >= max_windows - tail
        work = problem.advance(started or in_tail, state, p * T, M, st)
        p += 1
        if in_tail:
            row = hs._window(st, M)
            acc = row if acc is None else tuple(a + b for a, b in zip(acc, row))
            n_acc += 1
        env, mean = 0.5 * (st[1] - st[0]), st[2] / M
        if env_prev is not None:
            scale = max(float(np.max(env)), 1e-300)
            change = max(float(np.max(np.abs(env - env_prev))),
                         float(np.max(np.abs(mean - mean_prev)))) / scale
            changes.append(change)     # (the record of the test, not in the original)
            if p >= min_windows and change <= tol:
                converged = True
                break
        else:
            changes.append(change)
        if started and blocks.add(st, M, problem.nodes.m) and p >= min_windows:
            return hs._response(problem, blocks.prev, hs._work(problem, st, work), p, True,
                                blocks.change, u, v, stationary=True), changes
        if change < best:
            best, best_at = change, p
        started = started or (p - best_at >= block and best <= hs.STATIONARY_ONSET * tol)
        env_prev, mean_prev = env, mean
    if not converged and n_acc > 0:
        return hs._response(problem, tuple(a / n_acc for a in acc),
                            hs._work(problem, st, work), p, False, change, u, v,
                            block_means=n_acc), changes
    st = window_statistics(nn)
    work = problem.advance(True, state, p * T, M, st)
    p += 1
    return hs._response(problem, hs._window(st, M), hs._work(problem, st, work), p, converged,
                        change, u, v), changes


def _python_reduced(problem, options, *, u_init=None, v_init=None):
    nn = problem.n + 1
    free = np.asarray(problem.free, float)
    u = np.zeros(nn) if u_init is None else np.array(u_init, dtype=float) * free
    v = np.zeros(nn) if v_init is None else np.array(v_init, dtype=float) * free
    state = (u, v)
    M, T, dt = problem.steps, problem.window, problem.dt
    m = problem.nodes.m
    factor = hs._stiffness(problem) if options.projection_windows > 0 else None
    env_prev = None
    last_projection = 0 if factor is None else \
        options.projection_start + options.projection_windows - 1
    totals = []
    change = float("nan")
    converged = False
    blocks = _PythonBlocks(options.block, options.tol)
    stationary = False
    p = 0
    while p < max(options.max_windows, 1):
        st = window_statistics(nn)
        u_start = u.copy()
        work = problem.advance(True, state, p * T, M, st)
        p += 1
        env = 0.5 * (st[1] - st[0])
        force = st[5] * m / (dt * M)
        totals.append(float(np.sum(force)))
        projecting = factor is not None and options.projection_start <= p \
            < options.projection_start + options.projection_windows and p < options.max_windows
        if env_prev is not None:
            scale = max(float(np.max(env)), 1e-300)
            change = float(np.max(np.abs(env - env_prev))) / scale
            k = options.drift_windows
            if len(totals) > k:
                drift = abs(totals[-1] - totals[-1 - k]) / max(abs(totals[-1]), 1e-300)
                change = max(change, drift / options.drift_fraction)
            else:
                change = max(change, 2 * options.tol)
            if p >= max(options.min_windows, last_projection + 2) and change <= options.tol:
                converged = True
                break
        if p > last_projection and blocks.add(st, M, m) and p >= options.min_windows:
            converged = stationary = True
            break
        if projecting:
            creep = (u - u_start) / T
            mean_u = st[2] / M - (u - u_start) / M
            u += (hs.static_mean(problem, force, factor) - mean_u) * free
            v -= creep * free
        env_prev = env
    return hs._response(problem, blocks.prev if stationary else hs._window(st, M),
                        hs._work(problem, st, work), p, converged,
                        blocks.change if stationary else change, u, v, stationary)


# --------------------------------------------------------------------------------------
# Problems
# --------------------------------------------------------------------------------------

def _problem(case, options=None):
    """The hybrid's time-domain problem of ``case`` (as ``hybrid._time_domain`` builds it),
    without solving it."""
    ctx = _context(case, options)
    tools = [a for a in ctx.tools if a.force > 0]
    grid = hybrid.time_domain_grid(ctx.mesh, ctx.contact_force, ctx.mu_axial, tools,
                                   ctx.operation, hybrid.HYBRID_ELEMENTS_PER_WAVELENGTH)
    omega = np.array([a.omega for a in tools], float)
    window = 2 * math.pi / omega[0] if np.all(omega == omega[0]) else \
        hybrid.common_period([a.frequency for a in tools])
    grid, bar = hybrid.time_domain_bar(ctx.mesh, ctx.operation, grid, ctx.settings.damping,
                                       omega)
    return AxialProblem.build(
        bar, Drive(grid.tool_nodes, [a.force for a in tools], omega,
                   float(ctx.operation.axial_speed), grid.v_rot),
        mu_reference=grid.mu_ref, window=window, tool_field="tools")


@pytest.fixture(scope="module")
def problems():
    damped = _well(tools=((2550, 8, 20),))
    return {
        "two_tools": _problem(_well(**TWO_TOOLS)),
        "at_rest": _problem(_well(**AT_REST)),
        "static_peak": _problem(_well(**STATIC_PEAK)),
        "damped_hook": _problem(damped, {"damping": dmp.Damping(
            fluid_density=damped.fluid_density, rheology=damped.mud, mud=True,
            viscosity=0.05, joint_force=dmp.RECOMMENDED_JOINT_FORCE, hook=True)}),
    }


def _start(problem, seed):
    """A perturbed start (m, m/s), as a warm pass hands in; None from rest."""
    if seed is None:
        return None, None
    rng = np.random.default_rng(seed)
    n = problem.n + 1
    return 1e-4 * rng.standard_normal(n), 1e-3 * rng.standard_normal(n)


def _assert_same(new, old):
    """Every field of the two responses equal, bit for bit (NaN equal to NaN)."""
    for f in dataclasses.fields(old):
        a, b = getattr(new, f.name), getattr(old, f.name)
        if isinstance(b, np.ndarray):
            np.testing.assert_array_equal(a, b, err_msg=f.name)
        elif isinstance(b, float) and math.isnan(b):
            assert math.isnan(a), f.name
        else:
            assert a == b, (f.name, a, b)


# --------------------------------------------------------------------------------------
# Tests
# --------------------------------------------------------------------------------------

def test_numpys_pairwise_sum_bit_for_bit():
    """The stop tests' sums over nodes are np.sum's, bit for bit, at every length (the
    block of 128 values, its eight partial sums, the split in halves)."""
    rng = np.random.default_rng(7)
    for n in [*range(1, 300), 1000, 1023, 1024, 1025, 4097, 30001]:
        a = rng.standard_normal(n) * 10.0 ** rng.uniform(-6, 6, n)
        assert windows.pairwise_sum(a) == np.sum(a), n


REDUCED = [
    ("two_tools", hs.ReducedOptions(), None),
    ("two_tools", hs.ReducedOptions(projection_windows=4, projection_start=2), 3),
    ("two_tools", hs.ReducedOptions(block=5, tol=1e-4, max_windows=120), None),
    ("static_peak", hs.ReducedOptions(max_windows=40), 1),
    ("damped_hook", hs.ReducedOptions(), None),
    ("at_rest", hs.ReducedOptions(projection_windows=0, max_windows=60), None),
]


@pytest.mark.parametrize("name, options, seed", REDUCED)
def test_run_reduced_is_the_python_loop(problems, name, options, seed):
    """run_reduced's compiled windows: the same windows, stop and answer as its Python
    loop, with and without the projection, the block test and a window cap."""
    problem = problems[name]
    u0, v0 = _start(problem, seed)
    _assert_same(hs.run_reduced(problem, options, u_init=u0, v_init=v0),
                 _python_reduced(problem, options, u_init=u0, v_init=v0))


SETTLED = [
    ("at_rest", {}, None),
    ("static_peak", {"max_windows": 160}, None),   # the tail's means
    ("at_rest", {"block": 4}, None),                # stops on the block test
    ("static_peak", {"max_windows": 300, "block": 4, "tol": 1e-2}, 2),
    ("two_tools", {"block": 4, "tol": 1e-4, "max_windows": 300}, 5),
]


@pytest.mark.parametrize("name, settings, seed", SETTLED)
def test_run_settled_is_the_python_loop(problems, name, settings, seed):
    """run_settled's compiled windows: the same windows, stop (per window, block, none:
    the tail's means) and answer as its Python loop."""
    problem = problems[name]
    u0, v0 = _start(problem, seed)
    new = hs.run_settled(problem, u_init=u0, v_init=v0, **settings)
    old, _ = _python_settled(problem, u_init=u0, v_init=v0, **settings)
    _assert_same(new, old)


def test_the_cases_reach_each_way_of_stopping(problems):
    """The cases above stop each way, in both drivers: per window, on the block test, and
    not at all (the window cap; the tail's means), so the equality covers all three."""
    def way(r):
        return "stationary" if r.stationary else "periodic" if r.converged else "cap"

    settled, reduced = set(), set()
    for name, settings, seed in SETTLED:
        u0, v0 = _start(problems[name], seed)
        settled.add(way(_python_settled(problems[name], u_init=u0, v_init=v0,
                                        **settings)[0]))
    for name, options, seed in REDUCED:
        u0, v0 = _start(problems[name], seed)
        reduced.add(way(_python_reduced(problems[name], options, u_init=u0, v_init=v0)))
    assert settled == reduced == {"stationary", "periodic", "cap"}


def test_the_window_loops_key_their_cache_on_the_kernels_source():
    """The compiled loops carry axial.py's digest in their closure, which numba's cache
    keys them on: an edit of the kernel they compile in recompiles them."""
    for f in (windows.reduced_windows, windows.settled_windows):
        cells = [c.cell_contents for c in f.py_func.__closure__]
        assert windows._axial_stamp() in cells and windows._axial_stamp() > 0


def test_a_batch_stops_at_the_first_window_that_passes(problems):
    """The compiled loop returns at the window where the per-window test first passes:
    the Python loop's record of changes first drops below tol there, a cap one window
    short runs that many windows and does not converge, and the windows after the stop are
    not run (the final state is the stop window's, not a later one's)."""
    problem = problems["at_rest"]
    tol = 1e-3
    old, changes = _python_settled(problem, tol, 2, 2000, block=0)
    first = next(k + 1 for k, c in enumerate(changes) if k >= 1 and c <= tol)
    assert old.converged and old.periods == first + 1      # + the statistics window
    new = hs.run_settled(problem, tol, 2, 2000, block=10**6)
    assert new.periods == first + 1
    short = hs.run_settled(problem, tol, 2, first - 1, block=10**6, tail=0)
    assert not short.converged and short.periods == first    # first - 1 + statistics
    # straight on the kernel: a batch allowed to run far beyond the stop returns at it
    kernel, nn = problem.kernel_arguments(), problem.n + 1
    u, v = np.zeros(nn), np.zeros(nn)
    st = window_statistics(nn)
    how, p, change, _ = windows.settled_windows(
        kernel, (u, v), st, problem.nodes.m, float(problem.window), tol, (2, 10**6, 0),
        10**6, 0.2, 30.0, np.zeros((2, 4, nn)), np.zeros(4), np.zeros((4, nn)), np.zeros(1))
    assert (how, p) == (1, first) and change <= tol
    ref_u, ref_v = _state_after(problem, first)
    np.testing.assert_array_equal(u, ref_u)
    np.testing.assert_array_equal(v, ref_v)


def _state_after(problem, windows_run):
    """(u, v) after ``windows_run`` windows from rest, one Python call per window."""
    nn = problem.n + 1
    u, v = np.zeros(nn), np.zeros(nn)
    for p in range(windows_run):
        problem.advance(False, (u, v), p * problem.window, problem.steps,
                        window_statistics(nn))
    return u, v


def test_the_block_state_is_the_python_blocks(problems):
    """``_Blocks`` (the compiled test's state) against the Python one, window by window on
    a run's statistics: the same passes, changes and block means."""
    problem = problems["two_tools"]
    nn, M, m = problem.n + 1, problem.steps, problem.nodes.m
    new, old = hs._Blocks(3, 1e-2), _PythonBlocks(3, 1e-2)
    u, v = np.zeros(nn), np.zeros(nn)
    passes = []
    for p in range(60):
        st = window_statistics(nn)
        problem.advance(True, (u, v), p * problem.window, M, st)
        a, b = new.add(st, M, m), old.add(st, M, m)
        assert a == b and new.change == old.change, p
        passes.append(a)
    for x, y in zip(new.prev, old.prev):
        np.testing.assert_array_equal(x, y)
    assert any(passes) and not all(passes)
