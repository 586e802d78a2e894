"""Compiled window loops of the hybrid model's time-domain drivers (Eq. 3 window by window).

:func:`aotdrag.aot.models.hybrid_solve.run_reduced` and ``run_settled`` advance a problem
(:class:`aotdrag.dynamics.periodic.AxialProblem`) one window (the tools' common period) at
a time with the kernel :func:`aotdrag.dynamics.axial.advance_period`, and test after each
window whether to stop: the envelope's change, the drift of the total window-mean
friction (Eq. 2), the block test of stationarity. Those statistics are a few numpy
reductions on a few hundred nodes, whose Python cost per window was larger than the
kernel's (issue 24; benchmarks/README.md, "The hybrid's time domain: per-window
overhead"). Here the windows and their stop tests run in one compiled loop:
:func:`reduced_windows` and :func:`settled_windows` run windows until a test passes or a
given window is reached, and return at exactly the window where the test first passes,
with that window's statistics in ``stats``.

The answers are those of the Python loops bit for bit: the kernel is the same
(``advance_period`` called from here compiles to the same arithmetic, no fastmath), the
element-wise statistics are the same IEEE operations in the same order, the maxima are
exact, and the sums over nodes follow numpy's pairwise summation (:func:`pairwise_sum`),
so a stop test never flips on a rounding difference. Python's ``max(a, b)`` (``b`` where
``b > a``, else ``a``) and numpy's NaN-propagating ``max`` are kept as they are.

Layout of the per-driver arrays (float64, allocated once per run by the caller):

* ``stats``: the kernel's (umin, umax, usum, vmin, vmax, fsum, wsum, vsum), reset here
  before every window;
* ``prev``: (2, n+1) the previous window's envelope and mean displacement;
* ``blocks``: (2, 4, n+1) the running sums and the last means over a block of windows of
  (envelope, mean u, mean fsum per step, velocity amplitude) and ``block_info`` (4,):
  windows summed, a previous block's means exist (0/1), the last change, the previous
  block's total mean friction (per step, kernel units times mass);
* ``tail`` (4, n+1) and ``tail_info`` (1,): the same sums over the last windows of
  :func:`settled_windows` and their count.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
from numba import njit

from . import axial
from .axial import advance_period

__all__ = ["block_add", "pairwise_sum", "reduced_windows", "settled_windows"]

#: numpy's pairwise summation: blocks of at most this many values, 8 partial sums each.
_PW_BLOCK = 128


@njit(inline="always", error_model="numpy", fastmath=False)
def _leaf(a, lo, n):
    """numpy's sum of a block of at most ``_PW_BLOCK`` values ``a[lo:lo + n]``: eight
    partial sums, combined in pairs, then the rest one by one."""
    if n < 8:
        res = 0.0
        for i in range(lo, lo + n):
            res += a[i]
        return res
    r0, r1, r2, r3 = a[lo], a[lo + 1], a[lo + 2], a[lo + 3]
    r4, r5, r6, r7 = a[lo + 4], a[lo + 5], a[lo + 6], a[lo + 7]
    i = 8
    end = n - n % 8
    while i < end:
        j = lo + i
        r0 += a[j]
        r1 += a[j + 1]
        r2 += a[j + 2]
        r3 += a[j + 3]
        r4 += a[j + 4]
        r5 += a[j + 5]
        r6 += a[j + 6]
        r7 += a[j + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[lo + i]
        i += 1
    return res


@njit(inline="always", error_model="numpy", fastmath=False)
def _half(n):
    """Where numpy splits ``n`` values: half, rounded down to a multiple of 8."""
    n2 = n // 2
    return n2 - n2 % 8


@njit(cache=True, error_model="numpy", fastmath=False)
def _pairwise(a, lo, n):
    """numpy's pairwise sum of ``a[lo:lo + n]`` (numpy/_core/src/umath/loops_utils.h.src:
    blocks of at most 128 values, larger ranges split in two halves whose sums are added),
    the recursion on an explicit stack (a recursive function does not survive numba's
    cache)."""
    if n <= _PW_BLOCK:
        return _leaf(a, lo, n)
    los = np.empty(64, np.int64)
    ns = np.empty(64, np.int64)
    waiting = np.zeros(64, np.int64)       # 1: for the left half's sum, 2: the right's
    left = np.empty(64)
    top = 0
    los[0], ns[0] = lo, n
    while True:
        k = ns[top]
        if k > _PW_BLOCK:                  # descend into the left half
            waiting[top] = 1
            los[top + 1], ns[top + 1] = los[top], _half(k)
            top += 1
            continue
        val = _leaf(a, los[top], k)
        top -= 1
        while top >= 0 and waiting[top] == 2:    # both halves summed: left + right
            val = left[top] + val
            top -= 1
        if top < 0:
            return val
        left[top] = val                    # the left half's sum: now the right half
        waiting[top] = 2
        h = _half(ns[top])
        los[top + 1], ns[top + 1] = los[top] + h, ns[top] - h
        top += 1


@njit(cache=True, error_model="numpy", fastmath=False)
def pairwise_sum(a):
    """The sum of the 1-D float64 array ``a`` as ``np.sum`` computes it (bit for bit)."""
    return _pairwise(a, 0, a.shape[0])


@njit(inline="always", error_model="numpy", fastmath=False)
def _pymax(a, b):
    """Python's ``max(a, b)``, written out: numba's ``max`` need not keep its choice
    between equal values (0.0 and -0.0) or NaN."""
    return b if b > a else a  # noqa: FURB136


@njit(inline="always", error_model="numpy", fastmath=False)
def _npmax(x):
    """``np.max(x)`` (NaN if any value is NaN)."""
    r = x[0]
    for i in range(x.shape[0]):
        xi = x[i]
        if np.isnan(xi):
            return xi
        if xi > r:  # noqa: PLR1730 (numpy's choice, as _pymax)
            r = xi
    return r


@njit(inline="always", error_model="numpy", fastmath=False)
def _max_change(a, b):
    """``np.max(np.abs(a - b))``."""
    r = abs(a[0] - b[0])
    for i in range(a.shape[0]):
        d = abs(a[i] - b[i])
        if np.isnan(d):
            return d
        if d > r:  # noqa: PLR1730 (numpy's choice, as _pymax)
            r = d
    return r


@njit(inline="always", error_model="numpy", fastmath=False)
def _reset(stats):
    """Fresh statistics (:func:`aotdrag.dynamics.periodic.window_statistics`)."""
    umin, umax, usum, vmin, vmax, fsum, wsum, vsum = stats
    for i in range(umin.shape[0]):
        umin[i] = np.inf
        umax[i] = -np.inf
        usum[i] = 0.0
        vmin[i] = np.inf
        vmax[i] = -np.inf
        fsum[i] = 0.0
        wsum[i] = 0.0
        vsum[i] = 0.0


@njit(inline="always", error_model="numpy", fastmath=False)
def _accumulate(acc, count, stats, steps):
    """Add a window's (envelope, mean u, mean fsum, velocity amplitude) to the sums
    ``acc`` (4, n+1), ``count`` windows summed so far (the first one is copied)."""
    umin, umax, usum, vmin, vmax, fsum = stats[0], stats[1], stats[2], stats[3], \
        stats[4], stats[5]
    for i in range(umin.shape[0]):
        r0 = 0.5 * (umax[i] - umin[i])
        r1 = usum[i] / steps
        r2 = fsum[i] / steps
        r3 = 0.5 * (vmax[i] - vmin[i])
        if count == 0:
            acc[0, i], acc[1, i], acc[2, i], acc[3, i] = r0, r1, r2, r3
        else:
            acc[0, i] += r0
            acc[1, i] += r1
            acc[2, i] += r2
            acc[3, i] += r3


@njit(inline="always", error_model="numpy", fastmath=False)
def _block_add(stats, steps, m, size, tol, drift_fraction, blocks, info, scratch):
    """``hybrid_solve._Blocks.add``: True when a block ended and its means passed the
    test against the previous block's (``blocks``, ``info``: module docstring)."""
    if size <= 0:
        return False
    acc, prev = blocks[0], blocks[1]
    n = int(info[0])
    _accumulate(acc, n, stats, steps)
    n += 1
    if n < size:
        info[0] = n
        return False
    info[0] = 0.0
    nn = m.shape[0]
    for k in range(4):
        for i in range(nn):
            acc[k, i] = acc[k, i] / n
    for i in range(nn):
        scratch[i] = acc[2, i] * m[i]
    total = _pairwise(scratch, 0, nn)
    passed = False
    if info[1] > 0.0:
        env_change = _max_change(acc[0], prev[0]) / _pymax(_npmax(acc[0]), 1e-300)
        total_change = abs(total - info[3]) / _pymax(abs(total), 1e-300) / drift_fraction
        info[2] = _pymax(env_change, total_change)
        passed = info[2] <= tol
    for k in range(4):
        for i in range(nn):
            prev[k, i] = acc[k, i]
    info[1] = 1.0
    info[3] = total
    return passed


@njit(cache=True, error_model="numpy", fastmath=False)
def block_add(stats, steps, m, size, tol, drift_fraction, blocks, info, scratch):
    """One window added to the block test of the window loops (``hybrid_solve._Blocks``):
    True when a block ended and its means passed the test against the previous block's.
    ``scratch``: (n+1,) work space."""
    return _block_add(stats, steps, m, size, tol, drift_fraction, blocks, info, scratch)


def _axial_stamp() -> int:
    """A digest of :mod:`aotdrag.dynamics.axial`'s source (0 where it cannot be read)."""
    try:
        data = Path(axial.__file__).read_bytes()
    except (OSError, TypeError):
        return 0
    return int.from_bytes(hashlib.sha256(data).digest()[:7], "little")


def _window_loops(stamp):
    """The window loops, closures over ``stamp``: numba's cache keys a function on its own
    file and the contents of its closure, so the digest of axial.py there makes a change
    of the kernel they compile in (:func:`~aotdrag.dynamics.axial.advance_period`)
    recompile them, as it recompiles the kernel, instead of loading stale code."""

    @njit(cache=True, error_model="numpy", fastmath=False)
    def reduced_windows(kernel, state, stats, m, window, p, stop, change, prev, totals, drift,
                        tests, blocks, block_info):
        """Windows ``p`` (windows run so far) to ``stop`` (exclusive, 0-based) of
        ``hybrid_solve.run_reduced``, each with full statistics, until a stop test passes.

        kernel : :meth:`aotdrag.dynamics.periodic.AxialProblem.kernel_arguments` (mode, nodes,
            ke, tools, rop, vreg, dt, steps, ktop).
        state : (u, v), updated.   stats : the last window's statistics on return.
        m : node masses (kg).   window : its length (s).   change : the last relative change
            (NaN before the second window).
        prev : (2, n+1), row 0 the previous window's envelope (read from the second window).
        totals : total window-mean relative friction (N) of every window, filled at [p:].
        drift : (tol, drift_windows, drift_fraction, the block test's drift fraction).
        tests : (first window of the per-window test, block size, last projected window,
            min_windows).
        blocks, block_info : the block test's state (module docstring).

        Returns (how: 0 none passed, 1 the per-window test, 2 the block test; windows run;
        the last change; the last window's excitation work, J).
        """
        if stamp < 0:      # never: axial.py's digest, in the cache's key
            return -1, p, change, 0.0
        mode, nodes, ke, tools, rop, vreg, dt, steps, ktop = kernel
        tol, k, fraction, block_fraction = drift
        first_test, size, last_projection, min_windows = tests
        env_prev = prev[0]
        nn = m.shape[0]
        env = np.empty(nn)
        scratch = np.empty(nn)
        full = nn > 0      # True, as a runtime bool: a literal would compile a second kernel
        work = 0.0
        scale_force = dt * steps
        while p < stop:
            _reset(stats)
            work = advance_period(mode, full, state, nodes, ke, tools, rop, vreg, p * window,
                                  dt, steps, stats, ktop)
            p += 1
            umin, umax, fsum = stats[0], stats[1], stats[5]
            for i in range(nn):
                env[i] = 0.5 * (umax[i] - umin[i])
                scratch[i] = fsum[i] * m[i] / scale_force
            totals[p - 1] = _pairwise(scratch, 0, nn)
            if p > 1:
                scale = _pymax(_npmax(env), 1e-300)
                change = _max_change(env, env_prev) / scale
                if p > k:
                    d = abs(totals[p - 1] - totals[p - 1 - k]) \
                        / _pymax(abs(totals[p - 1]), 1e-300)
                    change = _pymax(change, d / fraction)
                else:
                    change = _pymax(change, 2 * tol)
                if p >= first_test and change <= tol:
                    return 1, p, change, work
            if p > last_projection and _block_add(stats, steps, m, size, tol, block_fraction,
                                                  blocks, block_info, scratch) \
                    and p >= min_windows:
                return 2, p, change, work
            for i in range(nn):
                env_prev[i] = env[i]
        return 0, p, change, work


    @njit(cache=True, error_model="numpy", fastmath=False)
    def settled_windows(kernel, state, stats, m, window, tol, windows, block, block_fraction,
                        onset, blocks, block_info, tails, tail_info):
        """The windows of ``hybrid_solve.run_settled`` until a stop test passes or
        max_windows were run.

        kernel, state, stats, m, window : as :func:`reduced_windows`.   tol : the tolerance.
        windows : (min_windows, max_windows, tail: the windows at the end whose means are
            summed in ``tails``, ``tail_info[0]`` of them).   block : windows per block (> 0).
        block_fraction : the block test's drift fraction.   onset : the block test starts
            once the change stalled within this times tol.
        blocks, block_info : the block test's state (module docstring).

        Returns (how: 0 none passed, 1 the per-window test, 2 the block test; windows run;
        the last change; the last window's excitation work, J).
        """
        if stamp < 0:      # never: axial.py's digest, in the cache's key
            return -1, 0, np.nan, 0.0
        mode, nodes, ke, tools, rop, vreg, dt, steps, ktop = kernel
        min_windows, max_windows, tail = windows
        nn = m.shape[0]
        env = np.empty(nn)
        mean = np.empty(nn)
        env_prev = np.empty(nn)
        mean_prev = np.empty(nn)
        scratch = np.empty(nn)
        change = np.nan
        started = False
        best, best_at = np.inf, 0
        work = 0.0
        p = 0
        while p < max_windows:
            _reset(stats)
            in_tail = tail > 0 and p >= max_windows - tail
            full = started or in_tail
            work = advance_period(mode, full, state, nodes, ke, tools, rop, vreg, p * window,
                                  dt, steps, stats, ktop)
            p += 1
            if in_tail:
                _accumulate(tails, int(tail_info[0]), stats, steps)
                tail_info[0] += 1.0
            umin, umax, usum = stats[0], stats[1], stats[2]
            for i in range(nn):
                env[i] = 0.5 * (umax[i] - umin[i])
                mean[i] = usum[i] / steps
            if p > 1:
                scale = _pymax(_npmax(env), 1e-300)
                change = _pymax(_max_change(env, env_prev), _max_change(mean, mean_prev)) / scale
                if p >= min_windows and change <= tol:
                    return 1, p, change, work
            if started and _block_add(stats, steps, m, block, tol, block_fraction, blocks,
                                      block_info, scratch) and p >= min_windows:
                return 2, p, change, work
            # the friction sums cost the kernel about half again: only where the per-window
            # change has stalled (no new low in a block's windows) within ``onset`` of tol
            # (nearbit-03's ripple: 5-10 tol); a run on its way to periodic keeps the
            # dynamics' driver's cost
            if change < best:
                best, best_at = change, p
            started = started or (p - best_at >= block and best <= onset * tol)
            for i in range(nn):
                env_prev[i] = env[i]
                mean_prev[i] = mean[i]
        return 0, p, change, work
    return reduced_windows, settled_windows


reduced_windows, settled_windows = _window_loops(_axial_stamp())
