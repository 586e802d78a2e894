"""Compiled kernels of the frequency-domain solvers (:mod:`aotdrag.dynamics.harmonic_aft`,
:mod:`aotdrag.dynamics.harmonic`): the per-node alternating frequency-time (AFT) evaluation
of the regularised Eq. 1 friction and the assembly of the banded Newton matrix (the block
and band solves are in :mod:`.harmonic_linalg`, re-exported here).

The AFT kernel does per node what the numpy reference (``harmonic_aft._aft_reference``:
irfft, law, rfft) does on the whole (nodes x samples) array, without the full transforms:
the H velocity harmonics are synthesised on the N_t samples from cos/sin tables and only
the harmonics the solver needs are projected back (a direct DFT): k = 0..H of the friction
force, m = 0..2H of its slope dP/dw (Toeplitz-Hankel Jacobian) and k = 1..H of its
derivative in the regularisation width eps (the exact Jacobian of eps = eta A(U)).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numba import njit

from .harmonic_linalg import aft_blocks, block_thomas, block_thomas_blocks, blocks_band, gbsv

__all__ = ["aft_band", "aft_blocks", "aft_eval", "aft_eval_kept", "block_thomas", "block_thomas_blocks",
           "blocks_band", "df_eval", "dft_tables", "gbsv", "mean_static", "norm2",
           "slope_harmonics"]


@lru_cache(maxsize=32)
def dft_tables(nt: int, kmax: int):
    """cos(k theta_j), sin(k theta_j) for k = 0..kmax on the grids theta_j = 2 pi j / n of
    n = nt, nt/2, ... down to 16 samples: (levels, kmax+1, nt) each, level l holding the
    n = nt / 2^l grid in its first n columns (a row per harmonic, contiguous, so that the
    compiled loops vectorise). Cached (every pass of every solve uses the same few), so
    read-only."""
    levels = max(1, int(np.log2(nt // 16)) + 1) if nt >= 16 else 1
    ct = np.zeros((levels, kmax + 1, nt))
    st = np.zeros((levels, kmax + 1, nt))
    for lev in range(levels):
        n = nt >> lev
        arg = np.outer(np.arange(kmax + 1), 2.0 * np.pi * np.arange(n) / n)
        ct[lev, :, :n] = np.cos(arg)
        st[lev, :, :n] = np.sin(arg)
    ct.flags.writeable = False
    st.flags.writeable = False
    return ct, st


#: Exponent of the aliasing bound of a reduced grid: exp(-ALIAS) = 4e-18.
ALIAS = 40.0


@njit(cache=True, error_model="numpy")
def _coarse_samples(a, b, i, omega, v_abs, nt, nt_min, zabs, eps):
    """Samples per period needed at node i. The regularised law w / sqrt(w^2 + eps^2) is
    singular only at w = +-i eps, |w| (Eq. 1's exponential) where Re w = 0. For complex
    theta = t + iy the slip w = V + sum Re(Z_k e^(ik theta)) has
    |Re w - V| <= sum |Z_k| cosh(k y) < sum |Z_k| e^(k y) and |Im w| <= sum |Z_k| sinh(k y).
    So the law is analytic for |Im theta| < y where sum |Z_k| e^(k y) < |V| (the slip does
    not reverse) or, for the regularised sign alone (``eps`` > 0, no exponential: with
    rotation eps is the surface speed), where sum |Z_k| sinh(k y) < eps. A harmonic's
    coefficients then fall as exp(-k y) and an n-sample grid aliases them by
    ~exp(-(n - 2H) y / 2). The smallest power-of-two subset of the nt grid with
    (n - 2H) y / 2 >= ALIAS at y = the strip; nt where neither bound holds."""
    H = a.shape[1]
    if v_abs <= 0.0 and eps <= 0.0:
        return nt
    for k in range(H):
        zabs[k] = omega * (k + 1) * np.sqrt(a[i, k] * a[i, k] + b[i, k] * b[i, k])
    n = nt_min
    while n < nt:
        y = 2.0 * ALIAS / (n - 2 * H)
        if y < 30.0:
            g = 0.0
            gi = 0.0
            for k in range(H):
                g += zabs[k] * np.exp((k + 1) * y)
                gi += zabs[k] * np.sinh((k + 1) * y)
            if g < 0.999 * v_abs or gi < 0.999 * eps:
                return n
        n *= 2
    return nt


@njit(cache=True, error_model="numpy")
def aft_eval(a, b, omega, rop, p_s, p_d, inv_v0, p_ref, free, eps, ct, st, stribeck,
             want_jac, want_slope):
    """:func:`aft_eval_kept` without keeping the slope's samples (its parameters and
    returns)."""
    return aft_eval_kept(a, b, omega, rop, p_s, p_d, inv_v0, p_ref, free, eps, ct, st,
                         stribeck, want_jac, want_slope, True, np.empty((0, 0)),
                         np.zeros(0, np.int64))


@njit(cache=True, error_model="numpy", fastmath={"reassoc", "contract"})
def slope_harmonics(gs, n_kept, ct, st, H):
    """The harmonics G_m (m = 0..2H) of g = -dP/dw per node from the samples
    :func:`aft_eval_kept` kept (``gs``, ``n_kept`` samples a node, 0 where the node was
    skipped): the same sums as :func:`aft_eval` takes, once the Newton matrix is wanted
    at that point."""
    nn = n_kept.shape[0]
    nt = ct.shape[2]
    G = np.zeros((nn, 2 * H + 1), np.complex128)
    for i in range(nn):
        n_s = n_kept[i]
        if n_s == 0:
            continue
        lev = 0
        while (nt >> lev) > n_s:
            lev += 1
        inv = 1.0 / n_s
        for m in range(2 * H + 1):
            G[i, m] = _harmonic(gs[i], ct[lev, m], st[lev, m], n_s, inv)
    return G


@njit(cache=True, error_model="numpy", fastmath={"reassoc", "contract"})
def aft_eval_kept(a, b, omega, rop, p_s, p_d, inv_v0, p_ref, free, eps, ct, st, stribeck,
                  want_jac, want_slope, project, gs, n_kept):
    """Friction harmonics of f = -[P(V + u') - P_ref] per node (Eq. 2, Eq. 1 regularised).

    Parameters
    ----------
    a, b : (nn, H) real and imaginary parts of the displacement harmonics U_k (m).
    omega : rad/s.  rop : slip V (m/s).  p_s, p_d, inv_v0, p_ref, free, eps : per node
        (N, N, s/m, N, 1/0, m/s).  ct, st : :func:`dft_tables` with kmax >= 2H.
    stribeck : use Eq. 1's exponential (mu_s != mu_d).  want_jac : also G; want_slope:
        also E (zeros otherwise).

    Returns
    -------
    F : (nn, H+1) complex, F_k (F_0 the mean, F_k = 2/N_t sum f e^(-ik theta)).
    G : (nn, 2H+1) complex harmonics (1/N_t sum) of g = -dP/dw (zeros unless want_jac).
    E : (nn, H+1) complex, d F_k / d eps (zeros unless want_jac).

    With ``project`` False (and ``want_jac``) the slope's samples are kept in ``gs``
    (nn, nt) and their number per node in ``n_kept`` (nn) instead of projected (G zeros):
    :func:`slope_harmonics` projects them when a Newton matrix is wanted there (a
    backtracking trial that is refused then costs no slope harmonics).
    """
    nn, H = a.shape
    nt = ct.shape[2]
    F = np.zeros((nn, H + 1), np.complex128)
    G = np.zeros((nn, 2 * H + 1 if want_jac else 1), np.complex128)
    E = np.zeros((nn, H + 1 if want_slope else 1), np.complex128)
    w = np.empty(nt)
    f = np.empty(nt)
    g = np.empty(nt)
    e = np.empty(nt)
    zabs = np.empty(H)
    v_abs = abs(rop)
    nt_min = 16
    while nt_min < 4 * H + 2 and nt_min < nt:
        nt_min *= 2
    nt_min = max(nt_min, nt >> (ct.shape[0] - 1))
    for i in range(nn):
        if free[i] == 0.0:
            continue                   # held node: no relative friction
        if p_d[i] == 0.0 and p_s[i] == 0.0:
            # no contact force (a vertical): the friction is the constant reference, so
            # only its mean is nonzero (what the samples give, without the rounding)
            F[i, 0] = p_ref[i]
            continue
        # samples: a node whose slip cannot reverse has a law analytic in a strip of
        # complex time; a subset of the grid then gives the harmonics to rounding
        n_s = _coarse_samples(a, b, i, omega, v_abs, nt, nt_min, zabs,
                              0.0 if stribeck else eps[i])
        lev = 0
        while (nt >> lev) > n_s:
            lev += 1
        inv = 1.0 / n_s
        for jj in range(n_s):
            w[jj] = rop
        for k in range(H):
            wk = omega * (k + 1)
            ca = -wk * a[i, k]
            cb = -wk * b[i, k]
            cr = ct[lev, k + 1]
            sn = st[lev, k + 1]
            for j in range(n_s):       # Re(i wk U e^(ik theta))
                w[j] += ca * sn[j] + cb * cr[j]
        ep = eps[i]
        ep2 = ep * ep
        pd = p_d[i]
        dps = p_s[i] - pd
        iv = inv_v0[i]
        pr = p_ref[i]
        if stribeck:
            for j in range(n_s):
                wj = w[j]
                ir = 1.0 / np.sqrt(wj * wj + ep2)
                aw = abs(wj)
                ex = np.exp(-aw * iv)
                pk = pd + dps * ex
                f[j] = pr - pk * wj * ir
                if want_jac:
                    ir3 = ir * ir * ir
                    g[j] = -(pk * ep2 * ir3 - dps * iv * ex * aw * ir)
                    e[j] = pk * wj * ep * ir3
        elif want_jac:
            for j in range(n_s):
                wj = w[j]
                ir = 1.0 / np.sqrt(wj * wj + ep2)
                ir3 = ir * ir * ir
                f[j] = pr - pd * wj * ir
                g[j] = -pd * ep2 * ir3
                e[j] = pd * wj * ep * ir3
        else:
            for j in range(n_s):
                wj = w[j]
                f[j] = pr - pd * wj / np.sqrt(wj * wj + ep2)
        s0 = 0.0
        for j in range(n_s):
            s0 += f[j]
        F[i, 0] = s0 * inv
        for k in range(1, H + 1):
            F[i, k] = _harmonic(f, ct[lev, k], st[lev, k], n_s, 2.0 * inv)
        if want_jac and project:
            for m in range(2 * H + 1):
                G[i, m] = _harmonic(g, ct[lev, m], st[lev, m], n_s, inv)
        elif want_jac:
            for j in range(n_s):
                gs[i, j] = g[j]
            n_kept[i] = n_s
        if want_slope:
            for k in range(1, H + 1):
                E[i, k] = _harmonic(e, ct[lev, k], st[lev, k], n_s, 2.0 * inv)
    return F, G, E


@njit(cache=True, inline="always")
def _harmonic(vals, cr, sn, n_s, scale):
    """scale Σ vals (cos − i sin) over the first ``n_s`` samples: one Fourier coefficient
    on the time grid of the level (cr, sn its cosine and sine rows)."""
    sr = 0.0
    si = 0.0
    for jj in range(n_s):
        sr += vals[jj] * cr[jj]
        si += vals[jj] * sn[jj]
    return complex(scale * sr, -scale * si)


@njit(cache=True, error_model="numpy")
def _band_frame(ke, free, mdiag, B):
    """LAPACK ``dgbsv`` storage (kl = ku = B, 3B+1 rows incl. the fill-in) of K (x) I_B with
    the per-node diagonal ``mdiag`` (nn, B): returns (work, kdiag). Held nodes: identity."""
    nn = free.shape[0]
    N = nn * B
    work = np.zeros((N, 3 * B + 1)).T           # Fortran order, as LAPACK wants it
    kdiag = np.zeros(nn)
    for e in range(nn - 1):
        kdiag[e] += ke[e]
        kdiag[e + 1] += ke[e]
    d = 2 * B
    for i in range(nn):
        for p in range(B):
            col = i * B + p
            if free[i] == 0.0:
                work[d, col] = 1.0
            else:
                work[d, col] = kdiag[i] + mdiag[i, p]
    for e in range(nn - 1):
        up = -ke[e] * free[e] * free[e + 1]
        for p in range(B):
            # row (e, p), col (e+1, p) and row (e+1, p), col (e, p)
            work[d - B, (e + 1) * B + p] = up
            work[d + B, e * B + p] = up
    return work


@njit(cache=True, error_model="numpy")
def aft_band(ke, free, mdiag, G, E, deps, omega):
    """Newton matrix of the AFT harmonic balance in ``dgbsv`` storage (kl = ku = 2H).

    Per free node the friction block is -dF/dx with x = (Re U_1..U_H, Im U_1..U_H):
    d F_k / d Re U_l = i l omega (G_(k-l) - G_(k+l)), d F_k / d Im U_l = -l omega
    (G_(k-l) + G_(k+l)) (G_(-m) = conj G_m), plus the rank-one term (dF_k/d eps)(d eps/dx)
    of the amplitude-dependent regularisation (``deps`` (nn, 2H), zero where eps is fixed)
    when E was computed (``aft_eval(..., want_slope=True)``).
    """
    # one assembly (the node blocks), written into the band: checked against finite
    # differences of the residual in tests/test_harmonic_speed.py
    return blocks_band(*aft_blocks(ke, free, mdiag, G, E, deps, omega))


@njit(cache=True, error_model="numpy")
def _df_kappa(r2, omega, p, rop, delta2, gain, kink):
    """Scalar version of :func:`aotdrag.dynamics.harmonic._df_kappa`."""
    x = omega * omega * (r2 + delta2)
    q = x - rop * rop
    e = kink * rop * rop
    root = np.sqrt(q * q + e * e)
    sp = 0.5 * (q + root)
    dsp = 0.5 * (1.0 + q / (root if root > 0 else 1.0))
    c = gain * p * omega
    ssp = np.sqrt(sp)
    kappa = c * ssp / x
    first = 0.5 * dsp / ssp / x if ssp > 0 else 0.0
    return kappa, c * (first - ssp / (x * x)) * omega * omega


@njit(cache=True, error_model="numpy")
def df_eval(x, omega, p, rop, delta2, gain, kink, ke, free, mdiag, node, force, want_jac,
            cw=None):
    """Residual (and, if asked, the ``dgbsv`` Newton matrix, kl = ku = 2) of the describing
    function, unknowns (Re U_i, Im U_i) node-major: (K - omega^2 M) U + i kappa(|U|) U
    + i F at the tool (:func:`aotdrag.dynamics.harmonic.describing_function`). ``cw``:
    omega c_i of a linear viscous damping per node (N/m), added to kappa (None: none)."""
    nn = free.shape[0]
    r = np.empty(2 * nn)
    md2 = np.empty((nn, 2))
    for i in range(nn):
        md2[i, 0] = mdiag[i]
        md2[i, 1] = mdiag[i]
    work = _band_frame(ke, free, md2, 2) if want_jac else np.zeros((1, 1)).T
    for i in range(nn):
        a = x[2 * i]
        b = x[2 * i + 1]
        if free[i] == 0.0:
            r[2 * i] = a
            r[2 * i + 1] = b
            continue
        ka = mdiag[i] * a
        kb = mdiag[i] * b
        if i > 0:
            ka += ke[i - 1] * (a - x[2 * i - 2])
            kb += ke[i - 1] * (b - x[2 * i - 1])
        if i < nn - 1:
            ka += ke[i] * (a - x[2 * i + 2])
            kb += ke[i] * (b - x[2 * i + 3])
        kap, dk = _df_kappa(a * a + b * b, omega, p[i], rop, delta2, gain, kink)
        if cw is not None:
            kap += cw[i]
        r[2 * i] = ka - kap * b
        r[2 * i + 1] = kb + kap * a + (force if i == node else 0.0)
        if want_jac:
            c0 = 2 * i
            # block rows (Re, Im) x cols (Re, Im) at ab[4 + row - col, col]
            work[4, c0] += -dk * 2 * a * b
            work[3, c0 + 1] += -kap - dk * 2 * b * b
            work[5, c0] += kap + dk * 2 * a * a
            work[4, c0 + 1] += dk * 2 * a * b
    return r, work


@njit(cache=True, error_model="numpy")
def df_blocks(x, omega, p, rop, delta2, gain, kink, ke, free, mdiag, cw=None):
    """Newton matrix of the describing function as 2x2 diagonal blocks D (nn, 2, 2) and
    the scalar off-diagonal coupling c (nn-1): row i reads c_(i-1) x_(i-1) + D_i x_i +
    c_i x_(i+1) (the same matrix :func:`df_eval` stores in band form)."""
    nn = free.shape[0]
    D = np.zeros((nn, 2, 2))
    c = np.empty(nn - 1)
    for e in range(nn - 1):
        c[e] = -ke[e] * free[e] * free[e + 1]
    for i in range(nn):
        if free[i] == 0.0:
            D[i, 0, 0] = 1.0
            D[i, 1, 1] = 1.0
            continue
        kd = mdiag[i]
        if i > 0:
            kd += ke[i - 1]
        if i < nn - 1:
            kd += ke[i]
        a = x[2 * i]
        b = x[2 * i + 1]
        kap, dk = _df_kappa(a * a + b * b, omega, p[i], rop, delta2, gain, kink)
        if cw is not None:
            kap += cw[i]
        D[i, 0, 0] = kd - dk * 2 * a * b
        D[i, 0, 1] = -kap - dk * 2 * b * b
        D[i, 1, 0] = kap + dk * 2 * a * a
        D[i, 1, 1] = kd + dk * 2 * a * b
    return D, c


@njit(cache=True, error_model="numpy")
def block_thomas2(D, c, rhs):
    """Solve the block-tridiagonal system of :func:`df_blocks` by block LU without
    pivoting between blocks (2x2 inverses in closed form), O(n). Returns (x, ok): ok is
    False when a pivot block is singular or the residual exceeds 1e-9 of the right-hand
    side (a near-singular Schur complement, e.g. on an undamped stretch): then the caller
    solves with partial pivoting (:func:`gbsv`)."""
    nn = D.shape[0]
    Si = np.empty((nn, 2, 2))
    y = np.empty((nn, 2))
    s00, s01, s10, s11 = D[0, 0, 0], D[0, 0, 1], D[0, 1, 0], D[0, 1, 1]
    y0, y1 = rhs[0], rhs[1]
    for i in range(nn):
        if i > 0:
            cc = c[i - 1]
            p00, p01, p10, p11 = Si[i - 1, 0, 0], Si[i - 1, 0, 1], Si[i - 1, 1, 0], Si[i - 1, 1, 1]
            s00 = D[i, 0, 0] - cc * cc * p00
            s01 = D[i, 0, 1] - cc * cc * p01
            s10 = D[i, 1, 0] - cc * cc * p10
            s11 = D[i, 1, 1] - cc * cc * p11
            ya, yb = y[i - 1, 0], y[i - 1, 1]
            y0 = rhs[2 * i] - cc * (p00 * ya + p01 * yb)
            y1 = rhs[2 * i + 1] - cc * (p10 * ya + p11 * yb)
        det = s00 * s11 - s01 * s10
        if det == 0.0 or not np.isfinite(det):
            return rhs.copy(), False
        idet = 1.0 / det
        Si[i, 0, 0] = s11 * idet
        Si[i, 0, 1] = -s01 * idet
        Si[i, 1, 0] = -s10 * idet
        Si[i, 1, 1] = s00 * idet
        y[i, 0] = y0
        y[i, 1] = y1
    x = np.empty(2 * nn)
    for i in range(nn - 1, -1, -1):
        ya, yb = y[i, 0], y[i, 1]
        if i < nn - 1:
            ya -= c[i] * x[2 * i + 2]
            yb -= c[i] * x[2 * i + 3]
        x[2 * i] = Si[i, 0, 0] * ya + Si[i, 0, 1] * yb
        x[2 * i + 1] = Si[i, 1, 0] * ya + Si[i, 1, 1] * yb
    # residual check
    big = 0.0
    res = 0.0
    for i in range(nn):
        for p in range(2):
            v = D[i, p, 0] * x[2 * i] + D[i, p, 1] * x[2 * i + 1] - rhs[2 * i + p]
            if i > 0:
                v += c[i - 1] * x[2 * i - 2 + p]
            if i < nn - 1:
                v += c[i] * x[2 * i + 2 + p]
            res = max(res, abs(v))
            big = max(big, abs(rhs[2 * i + p]))
    return x, bool(res <= 1e-9 * big)


@njit(cache=True, error_model="numpy")
def _norm(r):
    s = 0.0
    for v in r:
        s += v * v
    return np.sqrt(s)


def norm2(r) -> float:
    """Euclidean norm of the 1-d float array ``r`` in one compiled loop: not BLAS, whose
    threaded dot on a residual of some 10^4 entries spun up its threads on every call
    (15 ms a call on two loaded cores, 2,952 nodes, against microseconds here)."""
    return float(_norm(np.ascontiguousarray(r, dtype=float)))


@njit(cache=True, error_model="numpy")
def df_newton(x0, omega, p, rop, delta2, gain, kink, ke, free, mdiag, node, force, scale,
              tol, max_iter, r_tol, cw=None):
    """:func:`aotdrag.dynamics.harmonic_base._newton` for the describing function, compiled
    whole (the same damped Newton, backtracking and stopping rule; the block Thomas solve
    with the pivoting band LU as fallback). Returns (x, iterations, converged, ||r||)."""
    x = x0.copy()
    r = df_eval(x, omega, p, rop, delta2, gain, kink, ke, free, mdiag, node, force, False,
                cw)[0]
    nr = _norm(r)
    for it in range(1, max_iter + 1):
        D, c = df_blocks(x, omega, p, rop, delta2, gain, kink, ke, free, mdiag, cw)
        dx, ok = block_thomas2(D, c, -r)
        if not ok:
            work = df_eval(x, omega, p, rop, delta2, gain, kink, ke, free, mdiag, node,
                           force, True, cw)[1]
            dx, info = gbsv(work, 2, 2, -r)
            if info != 0:
                return x, it, False, nr
        if not np.all(np.isfinite(dx)):
            return x, it, False, nr
        step = 1.0
        while True:
            xt = x + step * dx
            rt = df_eval(xt, omega, p, rop, delta2, gain, kink, ke, free, mdiag, node, force,
                         False, cw)[0]
            nt = _norm(rt)
            if nt < (1.0 - 1e-4 * step) * nr or step < 1.0 / 64:
                break
            step *= 0.5
        x = xt
        r = rt
        nr = nt
        if np.max(np.abs(dx)) <= tol * scale and nr <= r_tol:
            return x, it, True, nr
    return x, max_iter, False, nr


@njit(cache=True, error_model="numpy")
def amplitudes(a, b, omega, ct, st):
    """Half the peak-to-peak of u = Re sum U_k e^(ik theta) and of its velocity on the
    level-0 grid of :func:`dft_tables` (nt samples), per node: the envelope (m) and the
    velocity amplitude (m/s) that ``harmonic_aft.time_history`` + max/min give."""
    nn, H = a.shape
    nt = ct.shape[2]
    env = np.empty(nn)
    vel = np.empty(nn)
    u = np.empty(nt)
    v = np.empty(nt)
    for i in range(nn):
        for j in range(nt):
            u[j] = 0.0
            v[j] = 0.0
        for k in range(H):
            ak = a[i, k]
            bk = b[i, k]
            wk = omega * (k + 1)
            cr = ct[0, k + 1]
            sn = st[0, k + 1]
            for j in range(nt):
                u[j] += ak * cr[j] - bk * sn[j]
                v[j] -= wk * (ak * sn[j] + bk * cr[j])
        umin = u[0]
        umax = u[0]
        vmin = v[0]
        vmax = v[0]
        for j in range(1, nt):
            umin = min(umin, u[j])
            umax = max(umax, u[j])
            vmin = min(vmin, v[j])
            vmax = max(vmax, v[j])
        env[i] = 0.5 * (umax - umin)
        vel[i] = 0.5 * (vmax - vmin)
    return env, vel


@njit(cache=True, error_model="numpy")
def mean_static(ke, free, k_top, f0):
    """u of K u = f0 (N) with the held nodes' rows the identity and u = 0 there, K the
    bar's stiffness (EA/h per element) plus ``k_top`` on node 0's diagonal: the Thomas
    algorithm (no pivoting: with a node held or the hook's spring K is symmetric positive
    definite), what ``scipy.linalg.solve_banded`` gives on the same band."""
    nn = free.shape[0]
    diag = np.zeros(nn)
    for e in range(nn - 1):
        diag[e] += ke[e]
        diag[e + 1] += ke[e]
    diag[0] += k_top
    off = np.empty(max(nn - 1, 0))
    for e in range(nn - 1):
        off[e] = -ke[e] * free[e] * free[e + 1]
    rhs = np.empty(nn)
    for i in range(nn):
        if free[i] == 0.0:
            diag[i] = 1.0
            rhs[i] = 0.0
        else:
            rhs[i] = f0[i]
    # forward elimination, then back substitution
    cp = np.empty(max(nn - 1, 0))
    dp = np.empty(nn)
    den = diag[0]
    dp[0] = rhs[0] / den
    for i in range(1, nn):
        cp[i - 1] = off[i - 1] / den
        den = diag[i] - off[i - 1] * cp[i - 1]
        dp[i] = (rhs[i] - off[i - 1] * dp[i - 1]) / den
    u = np.empty(nn)
    u[nn - 1] = dp[nn - 1]
    for i in range(nn - 2, -1, -1):
        u[i] = dp[i] - cp[i] * u[i + 1]
    return u
