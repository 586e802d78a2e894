"""Shared pieces of the frequency-domain solvers (:mod:`aotdrag.dynamics.harmonic` and
:mod:`aotdrag.dynamics.harmonic_aft`): the lumped axial problem, the banded Newton matrix,
damped Newton and continuation in the force."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .harmonic_kernels import block_thomas, blocks_band, gbsv, norm2
from .harmonic_linalg import block_residual_ok, block_thomas_apply, block_thomas_factor

#: Relative sharpness of the regularised sign in the AFT evaluation (eps = ETA * A_i).
ETA = 0.1
#: Residual tolerance of a converged solve, relative to the tool force: ||r||_2 (N, all
#: nodes and harmonics) <= R_TOL F_e.
R_TOL = 1e-6
#: Start each backtracking line search at twice the previous step (else at 1).
ADAPTIVE_STEP = True
#: After a line search that backtracked, start the next one at the step it took (not at
#: twice that step, just refused), with the Jacobian at that trial.
BACKTRACK_MEMORY = True
#: Chord steps: after a full Newton step that cut ||r|| to at most this fraction, the next
#: step reuses the factorised Newton matrix (its trials need the residual only, the AFT
#: without the slope harmonics); a step that contracts less rebuilds it. 0: plain Newton.
CHORD_CONTRACTION = 0.5


@dataclass(frozen=True)
class HarmonicBar:
    """The axial problem per node (n+1 nodes, surface -> bit) and element (n).

    ke : EA/h per element (N/m).  m : lumped mass per node (kg).  p_s, p_d, p_ref : node
    friction capacities (N): lumped mu_s f_n h, mu_d f_n h and the static reference
    mu_ref f_n h (signed).  v0 : V_g^0 per node (m/s).  free : 1.0 / 0.0 per node.
    rop : steady slip velocity V (m/s, + downhole).  s : node positions from node 0 (m).
    """

    ke: np.ndarray
    m: np.ndarray
    p_s: np.ndarray
    p_d: np.ndarray
    p_ref: np.ndarray
    v0: np.ndarray
    free: np.ndarray
    rop: float
    s: np.ndarray
    v_rot: np.ndarray | None = None
    #: linear viscous damping per node (N s/m; zero at held nodes) and the top node's
    #: spring to ground (N/m, the hook; its mass is in m[0]): docs/dynamics-string.md
    c: np.ndarray | None = None
    k_top: float = 0.0

    @cached_property
    def rotating(self) -> bool:
        """The pipe rotates (surface speed v_rot > 0 somewhere)."""
        return self.v_rot is not None and bool(np.any(self.v_rot > 0))

    @property
    def n_nodes(self) -> int:
        return self.m.shape[0]

    @cached_property
    def coulomb(self) -> bool:
        """mu_s = mu_d everywhere (the describing function has a closed form)."""
        return bool(np.allclose(self.p_s, self.p_d, rtol=1e-12, atol=0.0))


def _banded(bar: HarmonicBar, blocks: np.ndarray, diag_k: np.ndarray, B: int):
    """Banded matrix (scipy layout, l = u = B) of  K (x) I_B  + blockdiag(blocks) with the
    per-node diagonal ``diag_k`` (n+1, B) added to the blocks (mass terms). Fixed nodes get
    identity rows and columns."""
    nn = bar.n_nodes
    size = nn * B
    ab = np.zeros((2 * B + 1, size))
    ke = bar.ke
    kdiag = np.zeros(nn)
    kdiag[:-1] += ke
    kdiag[1:] += ke
    fixed = bar.free == 0
    for p in range(B):
        for q in range(B):
            vals = blocks[:, p, q].copy()
            if p == q:
                vals += kdiag + diag_k[:, p]
            vals[fixed] = 1.0 if p == q else 0.0
            # row i*B+p, col i*B+q -> ab[B + p - q, i*B + q]
            ab[B + p - q, q::B] = vals
    off = -ke.copy()
    # row (i, p), col (i+1, p): ab[B - B, (i+1)B + p];  row (i+1, p), col (i, p): ab[2B, iB+p]
    up = off * bar.free[:-1] * bar.free[1:]
    for p in range(B):
        ab[0, B + p::B] = up
        ab[2 * B, p:size - B:B] = up
    return ab


class _System:
    """Newton matrix in LAPACK band storage (l = u = B, with the B fill-in rows), solved by
    the compiled ``dgbsv`` of :func:`~aotdrag.dynamics.harmonic_kernels.gbsv` (LAPACK's own
    costs 4x more at these bandwidths, ``scipy.linalg.solve_banded`` 3x more again), or,
    with ``node_blocks`` (B unknowns per node, scalar coupling between nodes), by the block
    Thomas solve of :func:`~aotdrag.dynamics.harmonic_kernels.block_thomas` with ``gbsv``
    as the fallback. ``work`` is the Fortran-ordered (3B+1, N) array of
    :mod:`.harmonic_kernels`; the older path builds it from the (2B+1, N) ``_banded``
    layout."""

    def __init__(self, bar: HarmonicBar | None, blocks=None, diag_k=None, B: int = 1,
                 work=None, node_blocks=False, tridiagonal=None):
        self.tridiagonal = tridiagonal          # (D, c) of aft_blocks, or None
        if work is None and tridiagonal is None:
            ab = _banded(bar, blocks, diag_k, B)
            work = np.zeros((3 * B + 1, ab.shape[1]), order="F")   # fill-in rows zero
            work[B:] = ab
        self._work, self.B, self.blocks = work, B, node_blocks

    @property
    def work(self):
        if self._work is None:          # from the blocks, for the pivoting fallback
            self._work = blocks_band(*self.tridiagonal)
        return self._work

    @property
    def ab(self):
        return self.work[self.B:]

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        B = self.B
        rhs = np.ascontiguousarray(rhs, dtype=float)
        if self.tridiagonal is not None:
            # block LU once (kept for the chord steps of _newton), then O(n B^2) a solve
            if not hasattr(self, "_factors"):
                D, c = self.tridiagonal
                sinv, ok = block_thomas_factor(D, c)
                self._factors = sinv if ok else None
            if self._factors is not None:
                x = block_thomas_apply(self._factors, self.tridiagonal[1], rhs)
                if block_residual_ok(*self.tridiagonal, x, rhs):
                    return x
            self._work = None           # gbsv factorises in place: a fresh band each time
            work = self.work
        else:
            if self.blocks:
                x, ok = block_thomas(self.work, B, rhs)
                if ok:
                    return x
            work = self.work.copy(order="F")      # kept for a next solve (chord steps)
        x, info = gbsv(work, B, B, rhs)          # LU in place
        if info != 0:
            raise np.linalg.LinAlgError(f"singular Newton matrix (dgbsv info {info})")
        return x


def _apply_k(bar: HarmonicBar, U: np.ndarray) -> np.ndarray:
    """(K U) per node for U of shape (n+1, ...)."""
    d = np.diff(U, axis=0) * bar.ke.reshape((-1,) + (1,) * (U.ndim - 1))
    out = np.zeros_like(U)
    out[:-1] -= d
    out[1:] += d
    return out


@dataclass
class _Solve:
    U: np.ndarray            # (n+1, H) complex amplitudes
    iterations: int
    converged: bool
    residual: float
    continuation_steps: int
    #: period-mean relative friction per node (N) of the law solved, at U (the k = 0
    #: harmonic of the last evaluation; None where the solver did not keep it)
    mean: np.ndarray | None = None
    #: block factorisations of the Newton matrix (the compiled Newton counts them; None
    #: where the solver did not)
    factorisations: int | None = None


def _newton(evaluate, x0, scale, tol, max_iter, r_tol=np.inf):
    """Damped Newton with backtracking on ||r||: ``evaluate(x, want_jac) -> (r, J)`` (J a
    :class:`_System`, or None when not asked for).

    Converged when the full step is below ``tol * scale`` *and* the residual norm below
    ``r_tol`` (N): a small step alone is not enough, since a stiff friction Jacobian (a
    sharp regularised sign at a vanishing amplitude) makes steps small far from a solution.
    The Jacobian is only built at accepted points (backtracking trials need the residual).
    Returns (x, iterations, converged, ||r||).
    """
    x = x0.copy()
    r, J = evaluate(x, True)
    nr = norm2(r)
    full = True
    first = 1.0
    chord = False
    for it in range(1, max_iter + 1):
        try:
            dx = J.solve(-r)
        except (np.linalg.LinAlgError, ValueError):
            return x, it, False, nr
        if not np.all(np.isfinite(dx)):
            return x, it, False, nr
        step = first
        while True:
            xt = x + step * dx
            # the Jacobian with the trial only where a full step is likely to be taken
            # (and not while chord steps reuse the one factorised)
            rt, Jt = evaluate(xt, full and step == first and not chord)
            nt = norm2(rt)
            if nt < (1.0 - 1e-4 * step) * nr or step < 1.0 / 64:
                break
            step *= 0.5
        # a full step that contracted well: the next one keeps this Newton matrix
        chord = step == 1.0 and nt <= CHORD_CONTRACTION * nr
        x, r, nr = xt, rt, nt
        taken_first = step == first     # the first trial taken: likely again next time
        full = taken_first
        if ADAPTIVE_STEP:
            # the next line search starts at twice the step just taken when its first
            # trial was taken (a damped Newton that needed 1/16 would waste the 1, 1/2 and
            # 1/4 trials again), at the step just taken when it had to backtrack (the
            # larger one was just refused; its Jacobian is then built with the trial)
            first = min(1.0, 2.0 * step) if (taken_first or not BACKTRACK_MEMORY) else step
            full = full or BACKTRACK_MEMORY
        if np.max(np.abs(dx)) <= tol * scale and nr <= r_tol:
            return x, it, True, nr
        if Jt is not None:
            J = Jt
        elif not chord:
            J = evaluate(x, True)[1]
    return x, max_iter, False, nr


def _with_continuation(solve_at, x0, min_step=1.0 / 64):
    """Solve at load factor 1, ramping the force up when Newton does not converge."""
    x, ok = solve_at(1.0, x0)
    if ok:
        return x, 0
    steps, alpha, da, xa = 0, 0.0, 0.25, x0
    while alpha < 1.0:
        target = min(1.0, alpha + da)
        xt, ok = solve_at(target, xa)
        steps += 1
        if ok:
            alpha, xa = target, xt
            da = min(2 * da, 1.0)
        else:
            da *= 0.5
            if da < min_step:
                return xt, steps
    return xa, steps


