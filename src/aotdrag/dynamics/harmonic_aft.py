"""H-harmonic balance with alternating frequency-time (AFT) friction, the second solver of
:mod:`aotdrag.dynamics.harmonic` (see its docstring for the model and the notation).

The velocity of each node is synthesised on N_t samples per period, the regularised Eq. 1
friction evaluated there and its harmonics taken back, node by node in the compiled kernel
:func:`~aotdrag.dynamics.harmonic_kernels.aft_eval` (direct DFT of only the harmonics
needed; a node whose slip cannot reverse on a coarser subset of the grid, exact to
rounding); :func:`_aft_reference` is the numpy FFT version it is tested against. The
friction Jacobian is the Toeplitz-plus-Hankel matrix of the harmonics of dP/dw, so each
Newton step solves one block-tridiagonal system (2H unknowns per node, block Thomas).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from .harmonic_base import (
    ETA,
    R_TOL,
    HarmonicBar,
    _apply_k,
    _newton,
    _Solve,
    _System,
    _with_continuation,
)
from .harmonic_kernels import aft_blocks, aft_eval, dft_tables, norm2

__all__ = ["exact_mean_friction", "harmonic_balance", "mean_friction", "regularisation",
           "samples", "time_history"]


# --------------------------------------------------------------------------------------
# H harmonics, alternating frequency-time friction
# --------------------------------------------------------------------------------------

#: Put the slope of eps = eta A(U) into the Newton matrix (exact Newton). Off: eps is held
#: in the Jacobian (quasi-Newton), which converges where the exact one stalls on a bar at
#: rest (the regularised law is then homogeneous of degree 0 in U) and costs no more
#: iterations on sliding strings (43-47 either way on the case study).
EXACT_JACOBIAN = False

#: Run the damped Newton compiled whole (:func:`~aotdrag.dynamics.harmonic_newton.
#: aft_newton`, the same algorithm as :func:`~aotdrag.dynamics.harmonic_base._newton` on
#: the same compiled AFT); off: the Python loop around :func:`_aft` (kept for the exact
#: Jacobian and as the reference it is tested against).
COMPILED_NEWTON = True


#: AFT samples per period times eta: one sample per regularisation width (the sign's
#: transition spans about eta of the phase). Two per width (4 pi) moved no gain of the 57
#: family wells by more than 0.06 % at twice the cost (benchmarks/README.md, "One
#: solve"); half a sample per width 0.35 % on the 23 slide wells.
SAMPLES_TIMES_ETA = 2.0 * math.pi


def samples(H: int, eta: float) -> int:
    """AFT samples per period N_t for H harmonics at regularisation ``eta``: a power of
    two, at least 8 H + 8 and :data:`SAMPLES_TIMES_ETA` / eta."""
    need = max(8 * H + 8, math.ceil(SAMPLES_TIMES_ETA / eta))
    return 1 << math.ceil(math.log2(need))


def _friction_law(w, p_s, p_d, inv_v0, eps):
    """Regularised Eq. 1 force P(w) (N) and dP/dw at slip velocities w (nodes x samples)."""
    root = np.sqrt(w * w + eps * eps)
    sgn = w / root
    if p_s is p_d:
        pk, dpk = p_d, 0.0
    else:
        ex = np.exp(-np.abs(w) * inv_v0)
        pk = p_d + (p_s - p_d) * ex
        dpk = -(p_s - p_d) * inv_v0 * ex
    P = pk * sgn
    dP = pk * eps * eps / (root ** 3) + dpk * np.abs(w) / root
    return P, dP


def _aft_reference(bar: HarmonicBar, U: np.ndarray, omega: float, nt: int, eps: np.ndarray,
                   want_jac: bool):
    """numpy reference of :func:`_aft` (full inverse and forward FFTs on the (nodes x
    samples) array; kept to pin the compiled kernel). Friction harmonics F_k (k = 0..H; F_0 the mean) of f = -[P(V + u') - P_ref] and, if
    asked, the harmonics G_m (m = 0..2H) of g = -dP/dw, per node. Also the velocity
    amplitude (max - min)/2 and displacement envelope per node."""
    nn, H = U.shape
    k = np.arange(1, H + 1)
    Z = 1j * omega * k * U                               # velocity harmonics
    spec = np.zeros((nn, nt // 2 + 1), complex)
    spec[:, 1:H + 1] = Z * (nt / 2)
    w = bar.rop + np.fft.irfft(spec, n=nt, axis=1)
    p_d = bar.p_d[:, None]
    p_s = p_d if bar.coulomb else bar.p_s[:, None]
    P, dP = _friction_law(w, p_s, p_d, 1.0 / bar.v0[:, None], eps[:, None])
    f = -(P - bar.p_ref[:, None]) * bar.free[:, None]
    Fh = np.fft.rfft(f, axis=1) / nt
    F = Fh[:, :H + 1].copy()
    F[:, 1:] *= 2.0
    G = None
    if want_jac:
        G = np.fft.rfft(-dP * bar.free[:, None], axis=1)[:, :2 * H + 1] / nt
    return F, G, w


def _aft(bar: HarmonicBar, U: np.ndarray, omega: float, nt: int, eps: np.ndarray,
         want_jac: bool, tables=None, want_slope=True):
    """Friction harmonics F_k (k = 0..H) of f = -[P(V + u') - P_ref] per node and, if asked,
    the harmonics G_m (m = 0..2H) of g = -dP/dw and E_k = dF_k/d eps (k = 0..H, E_0 = 0):
    the compiled kernel :func:`~aotdrag.dynamics.harmonic_kernels.aft_eval`."""
    H = U.shape[1]
    ct, st = dft_tables(nt, 2 * H) if tables is None else tables
    p_s = bar.p_d if bar.coulomb else bar.p_s
    F, G, E = aft_eval(np.ascontiguousarray(U.real), np.ascontiguousarray(U.imag),
                       float(omega), float(bar.rop), p_s, bar.p_d, 1.0 / bar.v0, bar.p_ref,
                       bar.free, np.ascontiguousarray(eps, dtype=float), ct, st,
                       not bar.coulomb, bool(want_jac), bool(want_jac and want_slope))
    return F, (G if want_jac else None), (E if want_jac else None)


def _eps_and_slope(bar: HarmonicBar, U: np.ndarray, omega: float, eta: float):
    """:func:`regularisation` and its derivative d eps_i / d(Re U_ik, Im U_ik) (nn, 2H):
    eta omega^2 k^2 (Re, Im) U_ik / A_i where eps_i = eta A_i, else 0 (floor, rotation)."""
    kk = np.arange(1, U.shape[1] + 1)
    amp = omega * np.sqrt(np.sum((kk * np.abs(U)) ** 2, axis=1))
    floor = 1e-9 * max(float(np.max(amp)), 1e-300)
    eps = np.maximum(eta * amp, floor)
    live = eta * amp > floor
    if bar.rotating:
        live &= ~(bar.v_rot > 0)
        eps = np.where(bar.v_rot > 0, bar.v_rot, eps)
    c = np.where(live, eta * omega * omega / np.where(live, amp, 1.0), 0.0)[:, None] * kk ** 2
    return eps, np.concatenate([c * U.real, c * U.imag], axis=1)


def regularisation(bar: HarmonicBar, U: np.ndarray, omega: float, eta: float = ETA):
    """Width eps_i (m/s) of the regularised sign w / sqrt(w^2 + eps_i^2) at each node:
    ``eta`` times the node's RMS-equivalent velocity amplitude omega sqrt(sum (k |U_k|)^2)
    (floored at 1e-9 of the largest); with rotation the surface speed v_rot, which
    regularises the law physically."""
    kk = np.arange(1, U.shape[1] + 1)
    amp = omega * np.sqrt(np.sum((kk * np.abs(U)) ** 2, axis=1))
    floor = 1e-9 * max(float(np.max(amp)), 1e-300)
    eps = np.maximum(eta * amp, floor)
    if bar.rotating:
        eps = np.where(bar.v_rot > 0, bar.v_rot, eps)
    return eps


def mean_friction(bar: HarmonicBar, U: np.ndarray, omega: float, eta: float = ETA):
    """Period-mean relative friction per node (N) of the law the AFT solve used (the
    regularised Eq. 1 with :func:`regularisation`): the k = 0 harmonic of the same
    evaluation. The mean must come from the law that shaped the solution: the unregularised
    sign along a solution of the regularised law (:func:`exact_mean_friction`) counts its
    near-stick creep at full capacity, and then does not converge as H grows (on a sliding
    4 km bar, H = 3, 5, 7, 13 gave 0.93, 0.93, 0.90, 0.88 of the time domain's gain; with
    this mean 0.99, 1.03, 1.05, 1.06 at eta = 0.1, 0.96, 1.00, 1.02, 1.03 at eta = 0.03)."""
    H = U.shape[1]
    return _aft(bar, U, omega, samples(H, eta), regularisation(bar, U, omega, eta),
                False)[0][:, 0].real


def harmonic_balance(bar: HarmonicBar, node: int, force: float, omega: float, harmonics=5,
                     *, eta=ETA, tol=1e-6, max_iter=40, U0=None, res_tol=R_TOL) -> _Solve:
    """H-harmonic balance with AFT friction for one tool at ``node`` (module docstring).

    Unknowns per node (Re U_1..U_H, Im U_1..U_H); ``U0`` (n+1, <=H complex) starts Newton
    (:func:`aotdrag.dynamics.harmonic.describing_function` gives one). Converged when the
    Newton step is below ``tol`` of the amplitude scale and ||r|| below ``res_tol`` F_e
    (default R_TOL; a predictor may ask less). Returns complex U (n+1, H).
    """
    H = int(harmonics)
    if H < 1:
        raise InputError("harmonics must be >= 1", "harmonics")
    nn = bar.n_nodes
    B = 2 * H
    kk = np.arange(1, H + 1)
    mdiag = -(omega * kk[None, :]) ** 2 * bar.m[:, None]            # (nn, H)
    mdiag[0] += bar.k_top                   # the hook: dynamic stiffness k - M (k omega)^2
    # linear viscous damping -c u': harmonics -i k omega c U_k, slope -c (into G_0)
    cvis = None if bar.c is None else bar.c * bar.free
    diag = np.ascontiguousarray(np.concatenate([mdiag, mdiag], axis=1))
    fixed = bar.free == 0
    if U0 is None:
        raise InputError("harmonic_balance needs a start (U0), e.g. the describing function",
                         "U0")
    Ustart = np.zeros((nn, H), complex)
    Ustart[:, :min(H, U0.shape[1])] = U0[:, :H]
    u_ref = max(float(np.max(np.abs(Ustart))), 1e-12)
    r_tol = float(res_tol) * abs(float(force))

    def unpack(x):
        X = x.reshape(nn, B)
        return X[:, :H] + 1j * X[:, H:]

    nt = samples(H, eta)
    tables = dft_tables(nt, 2 * H)
    no_slope = np.zeros((nn, B))
    last = {}

    def evaluate(x, alpha, want_jac):
        U = unpack(x)
        # eps from the iterate itself; its slope enters the Jacobian (exact Newton)
        if EXACT_JACOBIAN:
            eps, deps = _eps_and_slope(bar, U, omega, eta)
        else:
            eps, deps = regularisation(bar, U, omega, eta), no_slope
        F, G, E = _aft(bar, U, omega, nt, eps, want_jac, tables, EXACT_JACOBIAN)
        if cvis is not None:
            F[:, 1:] -= 1j * omega * kk[None, :] * cvis[:, None] * U
            if want_jac:
                G[:, 0] -= cvis
        R = _apply_k(bar, U) + mdiag * U - F[:, 1:]
        R[node, 0] += -1j * (-alpha * force)            # F_e sin = Re(-i F_e e^{iwt})
        R[fixed] = U[fixed]
        r = np.concatenate([R.real, R.imag], axis=1).ravel()
        # the residual and the mean friction at the last point, so the solution's are not
        # evaluated again (the same numbers)
        last.update(x=x, alpha=alpha, r=r, mean=F[:, 0].real)
        if not want_jac:
            return r, None
        return r, _System(None, B=B, tridiagonal=aft_blocks(bar.ke, bar.free, diag, G, E,
                                                             deps, float(omega)))

    x0 = np.concatenate([Ustart.real, Ustart.imag], axis=1).ravel()
    info = {"it": 0, "factorisations": 0, "evaluations": 0}


    compiled = COMPILED_NEWTON and not EXACT_JACOBIAN
    if compiled:
        from . import harmonic_base as hb
        from .harmonic_newton import aft_newton
        zeros = np.zeros(nn)
        args = (float(omega), float(eta), float(bar.rop),
              np.ascontiguousarray(bar.p_d if bar.coulomb else bar.p_s, dtype=float),
              np.ascontiguousarray(bar.p_d, dtype=float), 1.0 / bar.v0,
              np.ascontiguousarray(bar.p_ref, dtype=float),
              np.ascontiguousarray(bar.free, dtype=float),
              np.ascontiguousarray(bar.ke, dtype=float), np.ascontiguousarray(mdiag), diag,
              zeros if cvis is None else np.ascontiguousarray(cvis, dtype=float),
              zeros if bar.v_rot is None else np.ascontiguousarray(bar.v_rot, dtype=float),
              not bar.coulomb, tables[0], tables[1])

    def solve_at(alpha, xs):
        if compiled:
            x, it, ok, _, r, mean, n_f, n_e = aft_newton(
                xs, float(alpha), float(force), int(node), *args, float(u_ref), float(tol),
                int(max_iter), float(r_tol * max(alpha, 1e-3)),
                float(hb.CHORD_CONTRACTION), bool(hb.ADAPTIVE_STEP),
                bool(hb.BACKTRACK_MEMORY))
            last.update(x=x, alpha=alpha, r=r, mean=mean)
            info["it"] += it
            info["ok"] = ok
            info["factorisations"] += n_f
            info["evaluations"] += n_e
            return x, ok
        x, it, ok, _ = _newton(lambda z, j: evaluate(z, alpha, j), xs, u_ref, tol, max_iter,
                               r_tol * max(alpha, 1e-3))
        info["it"] += it
        info["ok"] = ok
        return x, ok
    x, steps = _with_continuation(solve_at, x0)
    if not (last.get("alpha") == 1.0 and last["x"] is not None
            and np.array_equal(last["x"], x)):
        evaluate(x, 1.0, False)
    r = last["r"]
    nr = norm2(r)
    return _Solve(unpack(x), info["it"], bool(np.isfinite(r).all()) and nr <= r_tol, nr,
                  steps, mean=last["mean"].copy(),
                  factorisations=info["factorisations"] if compiled else None)


def time_history(U, omega, nt):
    nn, H = U.shape
    spec = np.zeros((nn, nt // 2 + 1), complex)
    spec[:, 1:H + 1] = U * (nt / 2)
    u = np.fft.irfft(spec, n=nt, axis=1)
    spec[:, 1:H + 1] = 1j * omega * np.arange(1, H + 1) * U * (nt / 2)
    v = np.fft.irfft(spec, n=nt, axis=1)
    return u, v


def exact_mean_friction(bar: HarmonicBar, U: np.ndarray, omega: float, nt: int = 512):
    """Period-mean relative friction per node (N) of the *unregularised* Eq. 1 along the
    synthesised multi-harmonic slip V + u'(t): sign changes located between samples by
    linear interpolation, so a node whose slip does not reverse has exactly no change."""
    _, v = time_history(U, omega, nt)
    w = bar.rop + v
    wn = np.roll(w, -1, axis=1)
    # fraction of each sample interval with positive slip (linear between samples)
    with np.errstate(divide="ignore", invalid="ignore"):
        cross = np.where((w > 0) != (wn > 0), w / (w - wn), 0.0)
    pos = np.where((w > 0) & (wn > 0), 1.0,
                   np.where((w <= 0) & (wn <= 0), 0.0, np.where(w > 0, cross, 1.0 - cross)))
    mean_sign = 2.0 * pos.mean(axis=1) - 1.0
    if bar.coulomb:
        mean_p = bar.p_d * mean_sign
    else:
        ex = np.exp(-np.abs(w) / bar.v0[:, None])
        mean_p = bar.p_d * mean_sign + ((bar.p_s - bar.p_d)[:, None] * np.sign(w)
                                        * ex).mean(axis=1)
    return -(mean_p - bar.p_ref) * bar.free


