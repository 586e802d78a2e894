"""The damped Newton of the H-harmonic AFT balance (:func:`aotdrag.dynamics.harmonic_aft.
harmonic_balance`) compiled whole: the residual (regularisation width, AFT friction, K U,
mass, viscous damping, the tool's force, held nodes), the Newton matrix's node blocks, their
block LU with the pivoting band LU as fallback, the backtracking line search and the chord
steps of :func:`aotdrag.dynamics.harmonic_base._newton`, the same algorithm step for step.

A sliding well's solve is some 10-20 Newton steps of 10^3 nodes; in Python each step's
numpy glue (unpacking, the regularisation, K U, concatenations, the step's bookkeeping)
cost about as much as its compiled kernels (docs/aot-models.md, "One solve, fifth
attempt"). Only the quasi-Newton matrix (the regularisation width held, ``EXACT_JACOBIAN``
off) is compiled here; the exact one stays on the Python path.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .harmonic_kernels import _norm, aft_eval_kept, slope_harmonics
from .harmonic_linalg import (
    block_residual_ok,
    block_thomas_apply,
    blocks_band,
    factor_into,
    fill_blocks,
    gbsv,
)

__all__ = ["aft_jacobian", "aft_newton", "aft_residual"]


@njit(cache=True, error_model="numpy")
def aft_residual(x, alpha, force, node, omega, eta, rop, p_s, p_d, inv_v0, p_ref, free, ke,
                 mdiag, cvis, v_rot, stribeck, ct, st, gs, n_kept):
    """Residual of the harmonic balance at the unknowns ``x`` ((Re U_1..U_H, Im U_1..U_H)
    per node) and load factor ``alpha``, as ``harmonic_aft.harmonic_balance``'s
    ``evaluate``: r_i = (K U)_i - M (k omega)^2 U_ik - F_ik(U) + i k omega c_i U_ik
    - i alpha F_e delta_(i,node) delta_(k,1) (Eq. 2 per harmonic, held nodes r_i = U_i),
    with the AFT friction F of the regularised Eq. 1 at eps_i = eta A_i (the surface speed
    where ``v_rot`` > 0).

    Returns (r, mean, gs, n_kept): the residual (N), the period-mean relative friction per
    node (N, F_0) and the samples of the friction's slope the AFT kept
    (:func:`~aotdrag.dynamics.harmonic_kernels.aft_eval_kept`), from which
    :func:`aft_jacobian` builds the Newton matrix at this point if it is wanted."""
    nn = free.shape[0]
    H = mdiag.shape[1]
    B = 2 * H
    a = np.empty((nn, H))
    b = np.empty((nn, H))
    amp = np.empty(nn)
    big = 0.0
    for i in range(nn):
        s = 0.0
        for k in range(H):
            ar = x[i * B + k]
            ai = x[i * B + H + k]
            a[i, k] = ar
            b[i, k] = ai
            s += (k + 1) * (k + 1) * (ar * ar + ai * ai)
        amp[i] = omega * np.sqrt(s)
        big = max(big, amp[i])
    floor = 1e-9 * max(big, 1e-300)
    eps = np.empty(nn)
    for i in range(nn):
        eps[i] = v_rot[i] if v_rot[i] > 0.0 else max(eta * amp[i], floor)
    n_kept[:] = 0
    F, _, _ = aft_eval_kept(a, b, omega, rop, p_s, p_d, inv_v0, p_ref, free, eps, ct, st,
                            stribeck, True, False, False, gs, n_kept)
    r = np.empty(nn * B)
    mean = np.empty(nn)
    for i in range(nn):
        mean[i] = F[i, 0].real
        for k in range(H):
            if free[i] == 0.0:
                r[i * B + k] = a[i, k]
                r[i * B + H + k] = b[i, k]
                continue
            wk = omega * (k + 1)
            # K U: the elements either side, as harmonic_base._apply_k
            kr = 0.0
            ki = 0.0
            if i > 0:
                kr += ke[i - 1] * (a[i, k] - a[i - 1, k])
                ki += ke[i - 1] * (b[i, k] - b[i - 1, k])
            if i < nn - 1:
                kr -= ke[i] * (a[i + 1, k] - a[i, k])
                ki -= ke[i] * (b[i + 1, k] - b[i, k])
            # friction harmonic minus the viscous force -i wk c U
            fr = F[i, k + 1].real + wk * cvis[i] * b[i, k]
            fi = F[i, k + 1].imag - wk * cvis[i] * a[i, k]
            rr = kr + mdiag[i, k] * a[i, k] - fr
            ri = ki + mdiag[i, k] * b[i, k] - fi
            if i == node and k == 0:
                ri += alpha * force            # F_e sin = Re(-i F_e e^(i omega t))
            r[i * B + k] = rr
            r[i * B + H + k] = ri
    return r, mean, gs, n_kept


@njit(cache=True, error_model="numpy")
def aft_jacobian(gs, n_kept, ke, free, diag, cvis, omega, ct, st, D, c):
    """The quasi-Newton matrix (regularisation width held) at the point whose slope
    samples :func:`aft_residual` kept, into D (nn, B, B) and c (nn-1): the node blocks
    and coupling of :func:`~aotdrag.dynamics.harmonic_linalg.aft_blocks` with the viscous
    damping's slope -c in G_0."""
    nn = free.shape[0]
    B = diag.shape[1]
    G = slope_harmonics(gs, n_kept, ct, st, B // 2)
    for i in range(nn):
        G[i, 0] -= cvis[i]
    fill_blocks(D, c, ke, free, diag, G, np.zeros((nn, 1), np.complex128),
                np.zeros((nn, B)), omega)


@njit(cache=True, error_model="numpy")
def _solve(D, c, Sinv, factored, fok, rhs):
    """x of the block-tridiagonal system (D, c): block LU into ``Sinv`` (factorised on the
    first call, kept), else the pivoting band LU (as ``harmonic_base._System.solve``).
    Returns (x, info, factored, fok, factorisations)."""
    n_f = 0
    if not factored:
        fok = factor_into(D, c, Sinv)
        factored = True
        n_f = 1
    if fok:
        x = block_thomas_apply(Sinv, c, rhs)
        if block_residual_ok(D, c, x, rhs):
            return x, 0, factored, fok, n_f
    x, info = gbsv(blocks_band(D, c), D.shape[1], D.shape[1], rhs)
    return x, info, factored, fok, n_f


@njit(cache=True, error_model="numpy")
def aft_newton(x0, alpha, force, node, omega, eta, rop, p_s, p_d, inv_v0, p_ref, free, ke,
               mdiag, diag, cvis, v_rot, stribeck, ct, st, scale, tol, max_iter, r_tol,
               chord_contraction, adaptive, memory):
    """:func:`aotdrag.dynamics.harmonic_base._newton` on :func:`aft_residual`, compiled:
    damped Newton with backtracking on ||r||, the Newton matrix built only at accepted
    points or at a first trial likely taken, chord steps after a full step that cut ||r||
    to ``chord_contraction``, the adaptive first trial (``adaptive``, ``memory``: the
    module's ADAPTIVE_STEP, BACKTRACK_MEMORY). Converged when max |dx| <= tol scale and
    ||r|| <= r_tol.

    Returns (x, iterations, converged, ||r||, r, mean at x, factorisations, evaluations).
    """
    nn, B = diag.shape
    x = x0.copy()
    # work arrays reused by every step: two sets of slope samples (the point's, a
    # trial's) and two Newton matrices (the one factorised, a trial's), one factorisation
    gs, gst = np.empty((nn, ct.shape[2])), np.empty((nn, ct.shape[2]))
    nk, nkt = np.zeros(nn, np.int64), np.zeros(nn, np.int64)
    D, Dt = np.empty((nn, B, B)), np.empty((nn, B, B))
    c, cn = np.empty(max(nn - 1, 0)), np.empty(max(nn - 1, 0))
    Sinv = np.empty((nn, B, B))
    r, mean, _, _ = aft_residual(x, alpha, force, node, omega, eta, rop, p_s, p_d, inv_v0,
                                 p_ref, free, ke, mdiag, cvis, v_rot, stribeck, ct, st, gs,
                                 nk)
    aft_jacobian(gs, nk, ke, free, diag, cvis, omega, ct, st, D, c)
    n_eval = 1
    n_fac = 0
    nr = _norm(r)
    factored = False
    fok = False
    full = True
    first = 1.0
    chord = False
    for it in range(1, max_iter + 1):
        dx, info, factored, fok, nf = _solve(D, c, Sinv, factored, fok, -r)
        n_fac += nf
        if info != 0 or not np.all(np.isfinite(dx)):
            return x, it, False, nr, r, mean, n_fac, n_eval
        step = first
        jt = False
        while True:
            xt = x + step * dx
            # harmonic_base._newton builds the Newton matrix with this trial
            jt = full and step == first and not chord
            rt, mt, _, _ = aft_residual(xt, alpha, force, node, omega, eta, rop, p_s, p_d,
                                        inv_v0, p_ref, free, ke, mdiag, cvis, v_rot,
                                        stribeck, ct, st, gst, nkt)
            n_eval += 1
            nt = _norm(rt)
            if nt < (1.0 - 1e-4 * step) * nr or step < 1.0 / 64:
                break
            step *= 0.5
        chord = step == 1.0 and nt <= chord_contraction * nr
        x, r, nr, mean = xt, rt, nt, mt
        gs, gst = gst, gs
        nk, nkt = nkt, nk
        taken_first = step == first
        full = taken_first
        if adaptive:
            first = min(1.0, 2.0 * step) if (taken_first or not memory) else step
            full = full or memory
        if np.max(np.abs(dx)) <= tol * scale and nr <= r_tol:
            return x, it, True, nr, r, mean, n_fac, n_eval
        if jt or not chord:
            # the matrix at the accepted point, from the samples its residual kept (the
            # Python loop evaluates the AFT again there when the trial had not built it)
            aft_jacobian(gs, nk, ke, free, diag, cvis, omega, ct, st, Dt, cn)
            D, Dt = Dt, D
            c, cn = cn, c
            factored = False
    return x, max_iter, False, nr, r, mean, n_fac, n_eval
