"""The compiled Newton of the AFT harmonic balance (dynamics/harmonic_newton.py) against the
Python loop it replaces, the slope samples it keeps against the kernel's own projection,
and the block LU's condensed frictionless stretch against the closed-form dynamic
stiffness of a lumped bar and against dense inverses."""

import math

import numpy as np
import pytest

from aotdrag.dynamics import harmonic as hm
from aotdrag.dynamics import harmonic_aft as ha
from aotdrag.dynamics import harmonic_kernels as hk
from aotdrag.dynamics import harmonic_linalg as hl

E, RHO = 210e9, 7850.0
OD, ID = 0.127, 0.1086
AREA = math.pi / 4 * (OD ** 2 - ID ** 2)
FN = RHO * 9.80665 * AREA


def _well_bar(n=160, length=1600.0, vertical=0.4, mu_s=0.3, rop=0.004, **kw):
    """A bar whose top ``vertical`` share has no contact force (a vertical from the
    surface, linear there), then a varying contact force down to the free bit."""
    rng = np.random.default_rng(n)
    h = np.full(n, length / n)
    fn = FN * rng.uniform(0.5, 1.5, n)
    fn[: int(vertical * n)] = 0.0
    return hm.bar_from_elements(h, E * AREA, RHO * AREA, fn, mu_s, 0.3, 0.05, rop, **kw)


VARIANTS = {"coulomb": {}, "stribeck": {"mu_s": 0.4},
            "damped": {"damping": 2.0}, "rotating": {"v_rot": 0.4},
            "hook": {"top": "hook", "hook": (5e6, 2e4)}}


@pytest.mark.parametrize("variant", list(VARIANTS))
def test_compiled_newton_is_the_python_loop(monkeypatch, variant):
    """The compiled Newton takes the Python loop's steps: the same iterations and the same
    amplitudes and mean friction to 1e-10, on a bar with a long frictionless vertical,
    Coulomb and Stribeck friction, viscous damping, rotation and a hook spring."""
    bar = _well_bar(**VARIANTS[variant])
    node, force, omega = 120, 30e3, 100.0
    start = hm.describing_function(bar, node, force, omega).U
    out = {}
    for compiled in (False, True):
        monkeypatch.setattr(ha, "COMPILED_NEWTON", compiled)
        out[compiled] = ha.harmonic_balance(bar, node, force, omega, harmonics=3,
                                            eta=0.05, U0=start)
    py, cc = out[False], out[True]
    assert py.converged and cc.converged
    assert cc.iterations == py.iterations
    scale = float(np.max(np.abs(py.U)))
    np.testing.assert_allclose(cc.U, py.U, rtol=0, atol=1e-10 * scale)
    np.testing.assert_allclose(cc.mean, py.mean, rtol=0, atol=1e-10 * float(np.max(bar.p_d)))
    assert cc.factorisations >= 1


@pytest.mark.parametrize("stribeck", [False, True])
def test_kept_slope_samples_project_to_the_kernels_slope_harmonics(stribeck):
    """The slope samples the residual keeps, projected later, give the G_m (m = 0..2H) the
    AFT kernel projects at once, to rounding; nodes without contact keep none (G = 0)."""
    bar = _well_bar(mu_s=0.4 if stribeck else 0.3)
    H, omega = 3, 100.0
    nn = bar.n_nodes
    rng = np.random.default_rng(3)
    decay = np.exp(-np.abs(np.arange(nn) - 120) / 30.0)[:, None]
    U = 1e-3 * decay * (rng.normal(size=(nn, H)) + 1j * rng.normal(size=(nn, H)))
    U[bar.free == 0] = 0.0
    eps = ha.regularisation(bar, U, omega, 0.05)
    ct, st = hk.dft_tables(ha.samples(H, 0.05), 2 * H)
    args = (np.ascontiguousarray(U.real), np.ascontiguousarray(U.imag), omega, bar.rop,
            bar.p_s if stribeck else bar.p_d, bar.p_d, 1.0 / bar.v0, bar.p_ref, bar.free,
            eps, ct, st, stribeck)
    F, G, _ = hk.aft_eval(*args, True, False)
    gs = np.empty((nn, ct.shape[2]))
    kept = np.zeros(nn, np.int64)
    F2, G2, _ = hk.aft_eval_kept(*args, True, False, False, gs, kept)
    assert np.all(G2 == 0)
    np.testing.assert_array_equal(F2, F)
    G3 = hk.slope_harmonics(gs, kept, ct, st, H)
    np.testing.assert_allclose(G3, G, rtol=0, atol=1e-12 * float(np.max(np.abs(G))))
    assert np.all(kept[bar.p_d == 0] == 0) and np.all(kept[bar.p_d > 0] > 0)


def _lumped_blocks(n, length, H, omega):
    """Newton blocks of a frictionless bar, top held, bit free (the lumped masses of
    bar_from_elements, no friction harmonics)."""
    h = np.full(n, length / n)
    bar = hm.bar_from_elements(h, E * AREA, RHO * AREA, np.zeros(n), 0.3, 0.3, 0.05, 0.0)
    kk = np.arange(1, H + 1)
    mdiag = -(omega * kk[None, :]) ** 2 * bar.m[:, None]
    diag = np.ascontiguousarray(np.concatenate([mdiag, mdiag], axis=1))
    nn = bar.n_nodes
    G = np.zeros((nn, 2 * H + 1), complex)
    D, c = hl.aft_blocks(bar.ke, bar.free, diag, G, np.zeros((nn, 1), complex),
                         np.zeros((nn, 2 * H)), omega)
    return bar, D, c


def test_condensed_frictionless_bar_has_the_closed_form_dynamic_stiffness():
    """Without friction the block LU condenses the whole bar to diagonal Schur
    complements; the last is the bit's dynamic stiffness, per harmonic k the closed form
    of the lumped chain held at the top, ke (1 - sin((N-1) theta)/sin(N theta)) - m_N
    (k omega)^2 with 2 - 2 cos theta = m (k omega)^2 / ke, to 1e-9; and it converges to
    the continuum's EA kappa cot(kappa L), kappa = k omega / c, at second order in h."""
    length, H, omega = 1000.0, 3, 2 * math.pi * 3.0
    wave = math.sqrt(E / RHO)
    err = {}
    for n in (200, 400):
        bar, D, c = _lumped_blocks(n, length, H, omega)
        Sinv = np.empty_like(D)
        assert hl.factor_into(D, c, Sinv)
        assert np.count_nonzero(Sinv[-1] - np.diag(np.diag(Sinv[-1]))) == 0
        ke, m_in, m_bit = bar.ke[0], bar.m[1], bar.m[-1]
        for k in range(1, H + 1):
            w = k * omega
            theta = math.acos(1.0 - m_in * w * w / (2.0 * ke))
            closed = ke * (1.0 - math.sin((n - 1) * theta) / math.sin(n * theta)) \
                - m_bit * w * w
            kappa = w / wave
            continuum = E * AREA * kappa / math.tan(kappa * length)
            for p in (k - 1, H + k - 1):           # Re and Im unknowns of harmonic k
                stiff = 1.0 / Sinv[-1, p, p]
                assert stiff == pytest.approx(closed, rel=1e-9)
                err[n, k] = abs(stiff / continuum - 1.0)
    for k in range(1, H + 1):
        assert err[400, k] < 0.3 * err[200, k] and err[400, k] < 1e-2


def test_condensed_leading_stretch_equals_dense_inverses():
    """A frictionless stretch from the top then friction blocks: the condensed Schur
    complements of the stretch and the dense ones below equal an independent numpy
    recursion with np.linalg.inv to 1e-12, and the solve is the dense solve of the whole
    matrix."""
    n, H, omega = 60, 3, 40.0
    bar, D, c = _lumped_blocks(n, 600.0, H, omega)
    B = 2 * H
    rng = np.random.default_rng(5)
    D[30:] += rng.normal(scale=0.05 * bar.ke[0], size=(D.shape[0] - 30, B, B))
    Sinv = np.empty_like(D)
    assert hl.factor_into(D, c, Sinv)
    ref = np.empty_like(D)
    for i in range(D.shape[0]):
        S = D[i] - (c[i - 1] ** 2 * ref[i - 1] if i > 0 else 0.0)
        ref[i] = np.linalg.inv(S)
    np.testing.assert_allclose(Sinv, ref, rtol=0, atol=1e-12 * float(np.max(np.abs(ref))))
    nn = D.shape[0]
    A = np.zeros((nn * B, nn * B))
    for i in range(nn):
        A[i * B:(i + 1) * B, i * B:(i + 1) * B] = D[i]
        if i < nn - 1:
            A[i * B:(i + 1) * B, (i + 1) * B:(i + 2) * B] = c[i] * np.eye(B)
            A[(i + 1) * B:(i + 2) * B, i * B:(i + 1) * B] = c[i] * np.eye(B)
    rhs = rng.normal(size=nn * B)
    x = hl.block_thomas_apply(Sinv, c, rhs)
    np.testing.assert_allclose(x, np.linalg.solve(A, rhs), rtol=1e-9, atol=0)


@pytest.mark.parametrize("top", ["fixed", "hook"])
def test_mean_static_state_is_the_force_balance_of_the_held_bar(top):
    """The compiled mean displacement (Thomas) of a bar held at the top (or hung on the
    hook's spring) under node forces f: each element carries the sum of the forces below
    it, so u_i = sum_(e < i) T_e / ke_e (+ the hook's stretch sum f / k), to 1e-12; and it
    equals scipy's banded solve of the same matrix."""
    from scipy.linalg import solve_banded

    n = 80
    rng = np.random.default_rng(9)
    h = rng.uniform(5.0, 15.0, n)
    kw = {"top": "hook", "hook": (4e6, 1e4)} if top == "hook" else {}
    bar = hm.bar_from_elements(h, E * AREA * rng.uniform(0.8, 1.2, n), RHO * AREA,
                               np.zeros(n), 0.3, 0.3, 0.05, 0.0, **kw)
    f = rng.normal(scale=1e3, size=bar.n_nodes) * bar.free
    u = hm._mean_static(bar, f)
    tension = np.cumsum(f[::-1])[::-1][1:]              # element e: the forces below it
    u0 = f.sum() / bar.k_top if top == "hook" else 0.0
    closed = u0 + np.concatenate([[0.0], np.cumsum(tension / bar.ke)])
    np.testing.assert_allclose(u, closed, rtol=0, atol=1e-12 * np.max(np.abs(closed)))
    ab = np.zeros((3, bar.n_nodes))
    ab[1, :-1] += bar.ke
    ab[1, 1:] += bar.ke
    ab[1, 0] += bar.k_top
    ab[1] = np.where(bar.free == 0, 1.0, ab[1])
    up = -bar.ke * bar.free[:-1] * bar.free[1:]
    ab[0, 1:], ab[2, :-1] = up, up
    ref = solve_banded((1, 1), ab, np.where(bar.free == 0, 0.0, f))
    np.testing.assert_allclose(u, ref, rtol=0, atol=1e-12 * np.max(np.abs(ref)))


def test_compiled_solve_falls_back_to_the_pivoting_band_lu():
    """A Newton matrix whose first node block is singular (the block LU, which does not
    pivot between nodes, fails) but which is regular as a whole: the compiled Newton's
    solve falls back to the band LU with pivoting and returns the dense solution."""
    from aotdrag.dynamics.harmonic_newton import _solve

    nn, B = 6, 4
    rng = np.random.default_rng(2)
    D = rng.normal(size=(nn, B, B)) + 4.0 * np.eye(B)
    D[0] = 0.0
    c = np.ones(nn - 1)
    rhs = rng.normal(size=nn * B)
    x, info, factored, ok, n_f = _solve(D, c, np.empty((nn, B, B)), False, False, rhs)
    assert info == 0 and factored and not ok and n_f == 1
    A = np.zeros((nn * B, nn * B))
    for i in range(nn):
        A[i * B:(i + 1) * B, i * B:(i + 1) * B] = D[i]
        if i < nn - 1:
            A[i * B:(i + 1) * B, (i + 1) * B:(i + 2) * B] = np.eye(B)
            A[(i + 1) * B:(i + 2) * B, i * B:(i + 1) * B] = np.eye(B)
    np.testing.assert_allclose(x, np.linalg.solve(A, rhs), rtol=1e-10, atol=1e-12)
