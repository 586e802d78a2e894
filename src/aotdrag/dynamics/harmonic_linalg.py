"""Linear algebra of the frequency-domain Newton solves (:mod:`aotdrag.dynamics.harmonic_aft`,
:mod:`aotdrag.dynamics.harmonic`): the Newton matrix of the AFT harmonic balance as node
blocks, its block Thomas solve, and the pivoting band LU (LAPACK's ``dgbsv`` algorithm in
plain loops) that is the fallback of the block solves.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["aft_blocks", "block_residual_ok", "block_thomas", "block_thomas_apply",
           "block_thomas_blocks", "block_thomas_factor", "blocks_band", "factor_into",
           "fill_blocks", "gbsv"]


@njit(cache=True, error_model="numpy")
def aft_blocks(ke, free, mdiag, G, E, deps, omega):
    """The Newton matrix of :func:`~aotdrag.dynamics.harmonic_kernels.aft_band` as B x B diagonal blocks D (nn, B, B) and the
    scalar coupling c (nn-1) between neighbouring nodes (row i reads c_(i-1) x_(i-1) +
    D_i x_i + c_i x_(i+1), c_e = -EA/h of element e between free nodes): the same
    numbers, without the band storage (the block solve reads the blocks; the band is built
    only for the pivoting fallback, :func:`blocks_band`)."""
    nn = free.shape[0]
    B = G.shape[1] - 1
    D = np.empty((nn, B, B))
    c = np.empty(max(nn - 1, 0))
    fill_blocks(D, c, ke, free, mdiag, G, E, deps, omega)
    return D, c


@njit(cache=True, error_model="numpy")
def fill_blocks(D, c, ke, free, mdiag, G, E, deps, omega):
    """:func:`aft_blocks` into the given D (nn, B, B) and c (nn-1): a Newton loop reuses
    them (fresh arrays of this size cost page faults on every step)."""
    nn = free.shape[0]
    H = (G.shape[1] - 1) // 2
    B = 2 * H
    slope = E.shape[1] == H + 1
    D[:] = 0.0
    kdiag = np.zeros(nn)
    for e in range(nn - 1):
        kdiag[e] += ke[e]
        kdiag[e + 1] += ke[e]
        c[e] = -ke[e] * free[e] * free[e + 1]
    for i in range(nn):
        if free[i] == 0.0:
            for p in range(B):
                D[i, p, p] = 1.0
            continue
        for p in range(B):
            D[i, p, p] = kdiag[i] + mdiag[i, p]
        for k in range(1, H + 1):
            for l in range(1, H + 1):
                m = k - l
                gm = G[i, m] if m >= 0 else np.conj(G[i, -m])
                gp = G[i, k + l]
                lw = l * omega
                dfa = 1j * lw * (gm - gp)
                dfb = -lw * (gm + gp)
                ra = k - 1
                ri = H + k - 1
                ca = l - 1
                cb = H + l - 1
                D[i, ra, ca] -= dfa.real
                D[i, ra, cb] -= dfb.real
                D[i, ri, ca] -= dfa.imag
                D[i, ri, cb] -= dfb.imag
                if slope:
                    ek = E[i, k]
                    D[i, ra, ca] -= ek.real * deps[i, ca]
                    D[i, ra, cb] -= ek.real * deps[i, cb]
                    D[i, ri, ca] -= ek.imag * deps[i, ca]
                    D[i, ri, cb] -= ek.imag * deps[i, cb]


@njit(cache=True, error_model="numpy")
def blocks_band(D, c):
    """``dgbsv`` storage (kl = ku = B, with the fill-in rows) of the block-tridiagonal
    matrix of :func:`aft_blocks`."""
    nn, B = D.shape[0], D.shape[1]
    N = nn * B
    work = np.zeros((N, 3 * B + 1)).T
    d = 2 * B
    for i in range(nn):
        base = i * B
        for p in range(B):
            for q in range(B):
                work[d + p - q, base + q] = D[i, p, q]
    for e in range(nn - 1):
        for p in range(B):
            work[d - B, (e + 1) * B + p] = c[e]
            work[d + B, e * B + p] = c[e]
    return work


@njit(cache=True, error_model="numpy")
def block_thomas_factor(D, c):
    """Block LU over the nodes of the matrix of :func:`aft_blocks` (partial pivoting
    inside each block's inverse, none between blocks), O(n B^3): the inverses of the
    Schur complements S_i = D_i - c_(i-1)^2 S_(i-1)^-1 (nn, B, B), and False when one is
    singular. :func:`block_thomas_apply` solves with them, once or for several right-hand
    sides (a chord Newton reuses one factorisation)."""
    Sinv = np.empty(D.shape)
    return Sinv, factor_into(D, c, Sinv)


@njit(cache=True, error_model="numpy")
def factor_into(D, c, Sinv):
    """:func:`block_thomas_factor` into the given Sinv (nn, B, B); True when no Schur
    complement is singular."""
    nn, B = D.shape[0], D.shape[1]
    M = np.empty((B, B))
    # the leading run of nodes without friction (a vertical from the surface: blocks
    # diagonal in the harmonics) condenses to diagonal Schur complements, 1/(D_pp -
    # c^2 S_pp^-1) each: what the dense inverse gives there, without its O(B^3)
    diagonal = True
    for i in range(nn):
        if diagonal:
            for p in range(B):
                for q in range(B):
                    if p != q and D[i, p, q] != 0.0:
                        diagonal = False
        if diagonal:
            c2 = c[i - 1] * c[i - 1] if i > 0 else 0.0
            for p in range(B):
                m = D[i, p, p] - c2 * Sinv[i - 1, p, p] if i > 0 else D[i, p, p]
                if m == 0.0 or not np.isfinite(m):
                    return False
                for q in range(B):
                    Sinv[i, p, q] = 0.0
                Sinv[i, p, p] = 1.0 / m
            continue
        for p in range(B):
            for q in range(B):
                M[p, q] = D[i, p, q]
        if i > 0:
            c2 = c[i - 1] * c[i - 1]
            for p in range(B):
                for q in range(B):
                    M[p, q] -= c2 * Sinv[i - 1, p, q]
        if not _invert(M, Sinv[i]):
            return False
    return True


@njit(cache=True, error_model="numpy")
def block_thomas_apply(Sinv, c, rhs):
    """Forward and back substitution with the factors of :func:`block_thomas_factor`,
    O(n B^2)."""
    nn, B = Sinv.shape[0], Sinv.shape[1]
    N = nn * B
    y = np.empty((nn, B))
    for i in range(nn):
        base = i * B
        for p in range(B):
            y[i, p] = rhs[base + p]
        if i > 0:
            cc = c[i - 1]
            for p in range(B):
                acc = 0.0
                for q in range(B):
                    acc += Sinv[i - 1, p, q] * y[i - 1, q]
                y[i, p] -= cc * acc
    x = np.empty(N)
    t = np.empty(B)
    for i in range(nn - 1, -1, -1):
        base = i * B
        for p in range(B):
            t[p] = y[i, p]
        if i < nn - 1:
            cc = c[i]
            for p in range(B):
                t[p] -= cc * x[base + B + p]
        for p in range(B):
            acc = 0.0
            for q in range(B):
                acc += Sinv[i, p, q] * t[q]
            x[base + p] = acc
    return x


@njit(cache=True, error_model="numpy")
def block_residual_ok(D, c, x, rhs):
    """The solve of the block-tridiagonal system (D, c) is accurate: max |A x - rhs| <=
    1e-9 max |rhs| (a near-singular Schur complement shows here)."""
    nn, B = D.shape[0], D.shape[1]
    res = 0.0
    big = 0.0
    for j in range(nn * B):
        big = max(big, abs(rhs[j]))
    for i in range(nn):
        base = i * B
        for p in range(B):
            v = -rhs[base + p]
            for q in range(B):
                v += D[i, p, q] * x[base + q]
            if i > 0:
                v += c[i - 1] * x[base - B + p]
            if i < nn - 1:
                v += c[i] * x[base + B + p]
            res = max(res, abs(v))
    return bool(np.isfinite(res) and res <= 1e-9 * big)


@njit(cache=True, error_model="numpy")
def block_thomas_blocks(D, c, rhs):
    """:func:`block_thomas` on the blocks of :func:`aft_blocks`: block LU over the nodes
    (:func:`block_thomas_factor`, :func:`block_thomas_apply`), O(n B^3).
    Returns (x, ok); ok is False when a Schur complement is singular or the residual
    exceeds 1e-9 of the right-hand side (then solve with :func:`gbsv` on
    :func:`blocks_band`)."""
    Sinv, ok = block_thomas_factor(D, c)
    if not ok:
        return rhs.copy(), False
    x = block_thomas_apply(Sinv, c, rhs)
    return x, block_residual_ok(D, c, x, rhs)


@njit(cache=True, error_model="numpy")
def gbsv(work, kl, ku, rhs):
    """Solve the banded system in ``dgbsv`` storage (``work`` (2kl+ku+1, N), Fortran order,
    A[i, j] at work[kl + ku + i - j, j]; overwritten by its LU factors) for ``rhs``.

    LAPACK's dgbtf2/dgbtrs algorithm (partial pivoting by rows, the same pivot choice) in
    plain loops: at these bandwidths (2..10) LAPACK's per-column BLAS calls cost more than
    the arithmetic. Returns (x, info), info = j+1 if the pivot of column j is zero."""
    n = work.shape[1]
    kv = kl + ku
    ipiv = np.empty(n, np.int64)
    info = 0
    ju = 0
    for j in range(n):
        km = min(kl, n - 1 - j)
        jp = 0
        big = abs(work[kv, j])
        for p in range(1, km + 1):
            v = abs(work[kv + p, j])
            if v > big:
                big = v
                jp = p
        ipiv[j] = j + jp
        if work[kv + jp, j] == 0.0:
            if info == 0:
                info = j + 1
            continue
        ju = max(ju, min(j + ku + jp, n - 1))
        if jp != 0:
            for c in range(j, ju + 1):
                t = work[kv + j - c, c]
                work[kv + j - c, c] = work[kv + j + jp - c, c]
                work[kv + j + jp - c, c] = t
        if km > 0:
            rp = 1.0 / work[kv, j]
            for p in range(1, km + 1):
                work[kv + p, j] *= rp
            for c in range(j + 1, ju + 1):
                ajc = work[kv + j - c, c]
                if ajc != 0.0:
                    for p in range(1, km + 1):
                        work[kv + j + p - c, c] -= work[kv + p, j] * ajc
    x = rhs.copy()
    if info != 0:
        return x, info
    for j in range(n - 1):
        km = min(kl, n - 1 - j)
        piv = ipiv[j]
        if piv != j:
            t = x[piv]
            x[piv] = x[j]
            x[j] = t
        xj = x[j]
        for p in range(1, km + 1):
            x[j + p] -= work[kv + p, j] * xj
    for j in range(n - 1, -1, -1):
        xj = x[j] / work[kv, j]
        x[j] = xj
        for i in range(max(0, j - kv), j):
            x[i] -= work[kv + i - j, j] * xj
    return x, info


@njit(cache=True, error_model="numpy")
def _invert(M, out):
    """out = inverse of the small dense M (Gauss-Jordan, partial pivoting; M destroyed).
    False if a pivot vanishes."""
    n = M.shape[0]
    for p in range(n):
        for q in range(n):
            out[p, q] = 1.0 if p == q else 0.0
    for col in range(n):
        piv = col
        big = abs(M[col, col])
        for r in range(col + 1, n):
            if abs(M[r, col]) > big:
                big = abs(M[r, col])
                piv = r
        if big == 0.0 or not np.isfinite(big):
            return False
        if piv != col:
            for q in range(n):
                t = M[col, q]
                M[col, q] = M[piv, q]
                M[piv, q] = t
                t = out[col, q]
                out[col, q] = out[piv, q]
                out[piv, q] = t
        ip = 1.0 / M[col, col]
        for q in range(n):
            M[col, q] *= ip
            out[col, q] *= ip
        for r in range(n):
            if r != col:
                f = M[r, col]
                if f != 0.0:
                    for q in range(n):
                        M[r, q] -= f * M[col, q]
                        out[r, q] -= f * out[col, q]
    return True


@njit(cache=True, error_model="numpy")
def block_thomas(work, B, rhs):
    """Solve the Newton system held in ``dgbsv`` storage (kl = ku = B, :func:`~aotdrag.dynamics.harmonic_kernels.aft_band`)
    by block LU over the nodes: B x B diagonal blocks, off-diagonal blocks c I (the
    stiffness coupling), no pivoting between blocks (partial pivoting inside each block's
    inverse). O(n B^3) and no per-column overhead. Returns (x, ok); ok is False when a
    Schur complement is singular or the residual exceeds 1e-9 of the right-hand side
    (then solve with :func:`gbsv`)."""
    N = work.shape[1]
    nn = N // B
    d = 2 * B
    D = np.empty((nn, B, B))
    c = np.empty(max(nn - 1, 0))
    for i in range(nn):
        base = i * B
        for p in range(B):
            for q in range(B):
                D[i, p, q] = work[d + p - q, base + q]
        if i < nn - 1:
            c[i] = work[d - B, base + B]      # coupling of node i to node i+1
    x, ok = block_thomas_blocks(D, c, rhs)
    if not ok:
        return x, False
    # the residual on the whole band: off-diagonal blocks that are not c I show here
    res = 0.0
    big = 0.0
    for j in range(N):
        big = max(big, abs(rhs[j]))
    for i in range(N):
        v = -rhs[i]
        for j in range(max(0, i - B), min(N, i + B + 1)):
            v += work[d + i - j, j] * x[j]
        res = max(res, abs(v))
    return x, bool(np.isfinite(res) and res <= 1e-9 * big)
