"""The compiled frequency-domain kernels (dynamics/harmonic_kernels.py) against independent
numpy references: the AFT friction harmonics against full FFTs (np.fft) of the sampled
law, the Newton matrices against finite differences of the residual and against the numpy
band assembly, the band LU against LAPACK; and the solvers' convergence flag against the
residual it claims."""

import itertools
import math
import warnings

import numpy as np
import pytest
from scipy.linalg.lapack import dgbsv

from aotdrag.dynamics import harmonic as hm
from aotdrag.dynamics import harmonic_aft as ha
from aotdrag.dynamics import harmonic_kernels as hk
from aotdrag.dynamics.harmonic_base import R_TOL, _banded

E, RHO = 210e9, 7850.0
OD, ID = 0.127, 0.1086
AREA = math.pi / 4 * (OD ** 2 - ID ** 2)
FN = RHO * 9.80665 * AREA


def _bar(n=60, length=600.0, mu_s=0.3, mu_d=0.3, rop=0.0, v_rot=None):
    rng = np.random.default_rng(n)
    h = np.full(n, length / n)
    fn = FN * rng.uniform(0.5, 1.5, n)                 # a varying contact force
    return hm.bar_from_elements(h, E * AREA, RHO * AREA, fn, mu_s, mu_d, 0.05, rop,
                                v_rot=v_rot)


def _amplitudes(bar, H, scale, seed=0):
    """Harmonics decaying along the bar from mid-length (so that some nodes reverse their
    slip and some do not, and the kernel's reduced grids are exercised)."""
    rng = np.random.default_rng(seed)
    nn = bar.n_nodes
    decay = np.exp(-np.abs(np.arange(nn) - nn // 2) / (nn / 8))[:, None]
    k = np.arange(1, H + 1)[None, :]
    U = scale * decay * (rng.normal(size=(nn, H)) + 1j * rng.normal(size=(nn, H))) / k ** 2
    U[bar.free == 0] = 0.0
    return U


CASES = {"coulomb sliding": {"rop": 0.005}, "coulomb at rest": {},
         "stribeck sliding": {"mu_s": 0.4, "rop": 0.002},
         "stribeck at rest": {"mu_s": 0.4},
         "rotating": {"rop": 0.003, "v_rot": 0.4},
         "rotating at rest": {"v_rot": 0.4}}


@pytest.mark.parametrize("case", list(CASES))
@pytest.mark.parametrize("H, eta", [(1, 0.1), (3, 0.05), (5, 0.1)])
def test_aft_kernel_equals_the_fft_reference(case, H, eta):
    """Friction harmonics F_k and slope harmonics G_m of the direct-DFT kernel (with its
    reduced grids where the slip cannot reverse) equal those of full inverse/forward FFTs
    of the same sampled law, to rounding."""
    bar = _bar(**CASES[case])
    omega = 90.0
    for scale in (1e-5, 1e-4, 1e-3):          # tool slip 0.1x .. 10x the ROP
        U = _amplitudes(bar, H, scale)
        eps = ha.regularisation(bar, U, omega, eta)
        nt = ha.samples(H, eta)
        F0, G0, _ = ha._aft_reference(bar, U, omega, nt, eps, True)
        F1, G1, _ = ha._aft(bar, U, omega, nt, eps, True)
        p = float(np.max(bar.p_s))
        np.testing.assert_allclose(F1, F0, rtol=0, atol=1e-12 * p)
        np.testing.assert_allclose(G1, G0, rtol=0, atol=1e-12 * float(np.max(np.abs(G0))))
        # the residual-only call gives the same F
        F2, _, _ = ha._aft(bar, U, omega, nt, eps, False)
        np.testing.assert_allclose(F2, F1, rtol=0, atol=1e-13 * p)


def test_reduced_grids_are_used_and_exact():
    """On a sliding bar whose slip reverses only near the tool, most nodes take a grid of
    16-32 samples instead of 256, and the harmonics still match the full FFT."""
    bar = _bar(n=200, rop=0.005)
    H, eta, omega = 3, 0.05, 90.0
    U = _amplitudes(bar, H, 1e-4) * 0.05 ** np.arange(H)      # a nearly harmonic far field
    nt = 256                   # a full grid of 256 (the sample rule's at eta = 0.025)
    zabs = np.empty(H)
    ns = [hk._coarse_samples(np.ascontiguousarray(U.real), np.ascontiguousarray(U.imag), i,
                             omega, bar.rop, nt, 16, zabs, 0.0) for i in range(bar.n_nodes)]
    ns = np.array(ns)
    assert np.sum(ns < nt) > bar.n_nodes // 2
    assert np.sum(ns == nt) > 10                       # the reversing zone keeps them all
    eps = ha.regularisation(bar, U, omega, eta)
    F0, _, _ = ha._aft_reference(bar, U, omega, nt, eps, False)
    F1, _, _ = ha._aft(bar, U, omega, nt, eps, False)
    np.testing.assert_allclose(F1, F0, rtol=0, atol=1e-13 * float(np.max(bar.p_d)))


def test_reduced_grids_with_rotation_at_rest_are_used_and_exact():
    """Rotating off bottom (no axial slip, so every node's slip reverses): the surface speed
    regularises the law (eps = v_rot), the strip |Im w| < eps gives most nodes a reduced
    grid, and the harmonics (and slope harmonics) still match the full FFT to rounding."""
    bar = _bar(n=200, v_rot=0.4)
    H, eta, omega = 3, 0.05, 90.0
    U = _amplitudes(bar, H, 2e-3)
    nt = 256                   # a full grid of 256 (the sample rule's at eta = 0.025)
    eps = ha.regularisation(bar, U, omega, eta)
    zabs = np.empty(H)
    ns = np.array([hk._coarse_samples(np.ascontiguousarray(U.real),
                                      np.ascontiguousarray(U.imag), i, omega, 0.0, nt, 16,
                                      zabs, eps[i]) for i in range(bar.n_nodes)])
    assert np.sum(ns < nt) > bar.n_nodes // 2
    assert np.sum(ns == nt) > 0                        # the largest amplitudes keep them all
    F0, G0, _ = ha._aft_reference(bar, U, omega, nt, eps, True)
    F1, G1, _ = ha._aft(bar, U, omega, nt, eps, True)
    np.testing.assert_allclose(F1, F0, rtol=0, atol=1e-13 * float(np.max(bar.p_d)))
    np.testing.assert_allclose(G1, G0, rtol=0, atol=1e-12 * float(np.max(np.abs(G0))))


def test_eps_slope_harmonics_are_the_derivative():
    """E_k = dF_k/d eps (the exact-Newton term) against a central difference in eps."""
    bar = _bar(mu_s=0.4, rop=0.002)
    H, eta, omega = 3, 0.1, 90.0
    U = _amplitudes(bar, H, 1e-4)
    eps = ha.regularisation(bar, U, omega, eta)
    nt = ha.samples(H, eta)
    _, _, E1 = ha._aft(bar, U, omega, nt, eps, True, None, True)
    d = 1e-6 * eps
    Fp = ha._aft(bar, U, omega, nt, eps + d, False)[0]
    Fm = ha._aft(bar, U, omega, nt, eps - d, False)[0]
    fd = (Fp - Fm) / (2 * d[:, None])
    np.testing.assert_allclose(E1[:, 1:], fd[:, 1:], rtol=0,
                               atol=1e-6 * float(np.max(np.abs(E1))))


def _residual(bar, U, omega, eta, node, force):
    """The AFT residual of harmonic_balance written out in numpy (FFT reference)."""
    H = U.shape[1]
    k = np.arange(1, H + 1)
    eps = ha.regularisation(bar, U, omega, eta)
    F, _, _ = ha._aft_reference(bar, U, omega, ha.samples(H, eta), eps, False)
    d = np.diff(U, axis=0) * bar.ke[:, None]
    KU = np.zeros_like(U)
    KU[:-1] -= d
    KU[1:] += d
    R = KU - (omega * k) ** 2 * bar.m[:, None] * U - F[:, 1:]
    R[node, 0] += 1j * force
    R[bar.free == 0] = U[bar.free == 0]
    return np.concatenate([R.real, R.imag], axis=1).ravel()


def test_aft_newton_matrix_against_finite_differences_and_numpy_assembly():
    """The compiled band matrix with the eps slope is the Jacobian of the full residual
    (central differences); without it, it equals the numpy assembly of the quasi-Newton
    matrix (Toeplitz-Hankel blocks of G, harmonic_base._banded)."""
    bar = _bar(n=24, length=240.0, rop=0.004)
    H, eta, omega, node, force = 2, 0.2, 90.0, 12, 5e3
    B, nn = 2 * H, bar.n_nodes
    U = _amplitudes(bar, H, 2e-4)
    kk = np.arange(1, H + 1)
    mdiag = -(omega * kk[None, :]) ** 2 * bar.m[:, None]
    diag = np.ascontiguousarray(np.concatenate([mdiag, mdiag], axis=1))
    eps, deps = ha._eps_and_slope(bar, U, omega, eta)
    _, G, Ek = ha._aft(bar, U, omega, ha.samples(H, eta), eps, True, None, True)
    work = hk.aft_band(bar.ke, bar.free, diag, G, Ek, deps, omega)
    A = np.zeros((nn * B, nn * B))
    for j in range(nn * B):
        for i in range(max(0, j - B), min(nn * B, j + B + 1)):
            A[i, j] = work[2 * B + i - j, j]
    x = np.concatenate([U.real, U.imag], axis=1).ravel()
    h = 1e-9 * np.max(np.abs(x))
    J = np.empty_like(A)
    for j in range(x.size):
        e = np.zeros_like(x)
        e[j] = h
        up = (x + e).reshape(nn, B)
        dn = (x - e).reshape(nn, B)
        J[:, j] = (_residual(bar, up[:, :H] + 1j * up[:, H:], omega, eta, node, force)
                   - _residual(bar, dn[:, :H] + 1j * dn[:, H:], omega, eta, node, force)) / (2 * h)
    held = np.repeat(bar.free == 0, B)       # held nodes: identity rows, no coupling
    np.testing.assert_allclose(A[:, ~held], J[:, ~held], rtol=0,
                               atol=2e-5 * np.max(np.abs(A)))
    # quasi-Newton matrix: the numpy assembly of the original solver
    G_only = hk.aft_band(bar.ke, bar.free, diag, G, np.zeros((nn, 1), complex), deps, omega)
    K_, L_ = np.meshgrid(kk, kk, indexing="ij")
    dkl, skl = K_ - L_, K_ + L_
    Gm = np.where(dkl[None] >= 0, G[:, np.abs(dkl)], np.conj(G[:, np.abs(dkl)]))
    Gp = G[:, skl]
    lw = omega * L_[None]
    dFa, dFb = 1j * lw * (Gm - Gp), -lw * (Gm + Gp)
    blocks = np.empty((nn, B, B))
    blocks[:, :H, :H], blocks[:, :H, H:] = -dFa.real, -dFb.real
    blocks[:, H:, :H], blocks[:, H:, H:] = -dFa.imag, -dFb.imag
    np.testing.assert_allclose(G_only[B:], _banded(bar, blocks, diag, B), rtol=1e-13,
                               atol=1e-9)


@pytest.mark.parametrize("exact", [False, True])
def test_node_blocks_are_the_band_matrix_and_solve_as_the_band_lu(exact):
    """The Newton matrix as node blocks (aft_blocks, what the solver factors) is the band
    matrix of aft_band entry for entry (with and without the eps slope), and their block
    solve equals the pivoting band LU of that matrix."""
    bar = _bar(n=80, length=800.0, rop=0.004)
    H, eta, omega = 3, 0.05, 90.0
    B, nn = 2 * H, bar.n_nodes
    U = _amplitudes(bar, H, 2e-4)
    kk = np.arange(1, H + 1)
    mdiag = -(omega * kk[None, :]) ** 2 * bar.m[:, None]
    diag = np.ascontiguousarray(np.concatenate([mdiag, mdiag], axis=1))
    eps, deps = ha._eps_and_slope(bar, U, omega, eta)
    _, G, Ek = ha._aft(bar, U, omega, ha.samples(H, eta), eps, True, None, exact)
    band = hk.aft_band(bar.ke, bar.free, diag, G, Ek, deps, omega)
    D, c = hk.aft_blocks(bar.ke, bar.free, diag, G, Ek, deps, omega)
    np.testing.assert_array_equal(hk.blocks_band(D, c)[B:], band[B:])
    rhs = np.random.default_rng(1).normal(size=nn * B)
    x1, ok = hk.block_thomas_blocks(D, c, rhs)
    x2, info = hk.gbsv(band.copy(), B, B, rhs)
    assert ok and info == 0
    np.testing.assert_allclose(x1, x2, rtol=0, atol=1e-9 * np.max(np.abs(x2)))


@pytest.mark.parametrize("n, B", [(7, 1), (50, 2), (400, 6), (300, 10)])
def test_band_lu_equals_lapack(n, B):
    """gbsv (compiled dgbtf2/dgbtrs) against LAPACK's dgbsv: the same pivots, the same
    solution; a singular matrix is reported, not solved."""
    rng = np.random.default_rng(n + B)
    work = np.zeros((3 * B + 1, n), order="F")
    work[B:] = rng.normal(size=(2 * B + 1, n))
    b = rng.normal(size=n)
    x1, info1 = hk.gbsv(work.copy(order="F"), B, B, b)
    _, _, x2, info2 = dgbsv(B, B, work.copy(order="F"), b)
    assert info1 == info2 == 0
    np.testing.assert_allclose(x1, x2, rtol=1e-9, atol=1e-9 * np.max(np.abs(x2)))
    work[2 * B, n // 2] = 0.0                        # zero a column: singular
    work[2 * B + 1:, n // 2] = 0.0
    work[:2 * B, n // 2] = 0.0
    _, info = hk.gbsv(work.copy(order="F"), B, B, b)
    assert info == n // 2 + 1


def test_describing_function_blocks_are_its_jacobian():
    """The describing function's 2x2 blocks (block Thomas) are the finite-difference
    Jacobian of its residual, and the block Thomas solve equals the pivoting band LU."""
    bar = _bar(n=40, length=400.0, rop=0.003)
    omega, node, force = 90.0, 20, 8e3
    mdiag = -omega * omega * bar.m
    rng = np.random.default_rng(4)
    x = 1e-4 * rng.normal(size=2 * bar.n_nodes)
    x[:2] = 0.0
    args = (omega, bar.p_d, bar.rop, 1e-14, hm.DF_GAIN, hm.KINK, bar.ke, bar.free, mdiag)
    D, c = hk.df_blocks(x, *args)
    r, work = hk.df_eval(x, *args, node, force, True)
    h = 1e-10
    for j in range(6, 12):
        e = np.zeros_like(x)
        e[j] = h
        col = (hk.df_eval(x + e, *args, node, force, False)[0]
               - hk.df_eval(x - e, *args, node, force, False)[0]) / (2 * h)
        i = j // 2
        np.testing.assert_allclose(D[i, :, j % 2], col[2 * i:2 * i + 2], rtol=1e-5)
        assert col[2 * i - 2 + j % 2] == pytest.approx(c[i - 1], rel=1e-6)
    xt, ok = hk.block_thomas2(D, c, -r)
    xb, info = hk.gbsv(work, 2, 2, -r)
    assert ok and info == 0
    np.testing.assert_allclose(xt, xb, rtol=1e-9, atol=1e-12 * np.max(np.abs(xb)))


def test_harmonic_balance_with_the_fft_reference_gives_the_same_solution(monkeypatch):
    """End to end on a sliding bar: the solver run on the numpy FFT reference of the AFT
    evaluation converges to the same amplitudes as on the compiled kernel."""
    bar = _bar(n=120, length=1200.0, rop=0.005)
    node, force, omega = 60, 20e3, 90.0
    df = hm.describing_function(bar, node, force, omega)
    fast = ha.harmonic_balance(bar, node, force, omega, harmonics=3, eta=0.1, U0=df.U)
    monkeypatch.setattr(ha, "COMPILED_NEWTON", False)    # the Python loop calls _aft

    def reference(bar, U, omega, nt, eps, want_jac, tables=None, want_slope=True):
        F, G, _ = ha._aft_reference(bar, U, omega, nt, eps, want_jac)
        return F, G, np.zeros((U.shape[0], 1), complex)
    monkeypatch.setattr(ha, "_aft", reference)
    slow = ha.harmonic_balance(bar, node, force, omega, harmonics=3, eta=0.1, U0=df.U)
    assert fast.converged and slow.converged
    np.testing.assert_allclose(fast.U, slow.U, rtol=0, atol=1e-7 * np.max(np.abs(slow.U)))


@pytest.mark.parametrize("kw", [{"rop": 0.005}, {"rop": 0.0}, {"mu_s": 0.4, "rop": 0.0},
                                {"mu_s": 0.4, "rop": 0.002}])
def test_converged_means_a_small_residual(kw):
    """A solve reported converged satisfies its equations to R_TOL of the tool force and
    keeps an amplitude comparable with the describing function; a stagnating one (several
    harmonics on a bar at rest) says converged = False instead of returning a near-zero
    amplitude as a solution."""
    bar = _bar(n=50, length=500.0, **kw)
    node, force, omega = 25, 6e3, 100.0
    df = hm.describing_function(bar, node, force, omega)
    if df.converged:                       # the start, closed form or H = 1 AFT
        assert df.residual <= R_TOL * force
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)      # a collapse says so
        res = hm.solve_tools(bar, node, force, omega, 3, eta=0.1)
    for sol_U, tool in zip(res.U, res.tools):
        if tool.node in res.fallbacks:
            # collapsed: the tool took the describing function (its fundamental only)
            np.testing.assert_allclose(sol_U[:, 0], df.U[:, 0], rtol=1e-9, atol=1e-15)
            assert np.all(sol_U[:, 1:] == 0)
            continue
        r = _residual(bar, sol_U, omega, 0.1, node, force)
        if tool.converged:
            assert np.linalg.norm(r) <= 2 * R_TOL * force
            if df.converged:
                assert np.abs(sol_U[node, 0]) > 0.2 * np.abs(df.U[node, 0])
        else:
            assert not res.converged


@pytest.mark.parametrize("H", [1, 3])
def test_block_thomas_equals_the_pivoting_band_lu(H):
    """The block Thomas solve of the AFT Newton matrix (a sliding bar, wave and friction
    terms) gives the band LU's solution; a zero pivot block is refused, not solved."""
    bar = _bar(n=150, length=1500.0, rop=0.004)
    omega, B = 90.0, 2 * H
    kk = np.arange(1, H + 1)
    mdiag = -(omega * kk[None, :]) ** 2 * bar.m[:, None]
    diag = np.ascontiguousarray(np.concatenate([mdiag, mdiag], axis=1))
    U = _amplitudes(bar, H, 2e-4)
    eps = ha.regularisation(bar, U, omega, 0.1)
    _, G, _ = ha._aft(bar, U, omega, ha.samples(H, 0.1), eps, True)
    work = hk.aft_band(bar.ke, bar.free, diag, G, np.zeros((bar.n_nodes, 1), complex),
                       np.zeros((bar.n_nodes, B)), omega)
    b = np.random.default_rng(H).normal(size=work.shape[1])
    xt, ok = hk.block_thomas(work, B, b)
    xb, info = hk.gbsv(work.copy(order="F"), B, B, b)
    assert ok and info == 0
    np.testing.assert_allclose(xt, xb, rtol=0, atol=1e-9 * np.max(np.abs(xb)))
    work[:, 40 * B:41 * B] = 0.0                # node 40's columns: a singular matrix
    assert not hk.block_thomas(work.copy(order="F"), B, b)[1]
    assert hk.gbsv(work.copy(order="F"), B, B, b)[1] != 0


@pytest.mark.parametrize("H, nt", [(2, 64), (3, 128), (5, 256)])
def test_compiled_amplitudes_equal_the_fft_time_history(H, nt):
    """Envelope and velocity amplitude (half peak-to-peak on the sample grid) of the
    compiled synthesis equal those of the irfft time history."""
    rng = np.random.default_rng(H)
    U = rng.normal(size=(40, H)) + 1j * rng.normal(size=(40, H))
    u, v = ha.time_history(U, 90.0, nt)
    ct, st = hk.dft_tables(nt, H)
    env, vel = hk.amplitudes(np.ascontiguousarray(U.real), np.ascontiguousarray(U.imag),
                             90.0, ct[:1], st[:1])
    np.testing.assert_allclose(env, 0.5 * (u.max(axis=1) - u.min(axis=1)), rtol=1e-13)
    np.testing.assert_allclose(vel, 0.5 * (v.max(axis=1) - v.min(axis=1)), rtol=1e-13)


# --------------------------------------------------------------------------------------
# One solve made cheaper (issue 24): the answer moves only within the solver's tolerance
# --------------------------------------------------------------------------------------

def _sliding_bar(n=200, length=2000.0, rop=0.005):
    h = np.full(n, length / n)
    return hm.bar_from_elements(h, E * AREA, RHO * AREA, FN, 0.3, 0.3, None, rop)


def test_gain_converges_in_the_aft_sample_count(monkeypatch):
    """H = 3, eta = 0.05 on a sliding bar: the mean tension change at N_t = 64 .. 512
    samples per period converges on N_t = 1,024 (the sampled law aliases less as N_t
    grows), and the shipped rule (one sample per regularisation width, 128) is within
    1e-6 of it."""
    bar = _sliding_bar()
    gains = {}
    for c in (math.pi, 2 * math.pi, 4 * math.pi, 8 * math.pi, 16 * math.pi):
        monkeypatch.setattr(ha, "SAMPLES_TIMES_ETA", c)
        res = hm.solve_tools(bar, 100, 50e3, 100.0, 3, eta=0.05)
        assert res.converged
        gains[ha.samples(3, 0.05)] = res.hookload_change
    assert sorted(gains) == [64, 128, 256, 512, 1024]
    ref = gains[1024]
    err = [abs(gains[n] - ref) / abs(ref) for n in (64, 128, 256, 512)]
    assert all(b < a for a, b in itertools.pairwise(err))     # converging
    assert err[0] > 1e-7                                      # the coarse grid does alias
    monkeypatch.undo()
    assert ha.samples(3, 0.05) == 128
    assert err[1] < 1e-6


def test_nodes_without_contact_force_are_skipped_exactly():
    """Nodes with no contact force (a vertical stretch) carry only the reference friction:
    the kernel skips them, and its harmonics still equal the full-FFT reference."""
    import dataclasses
    base = _bar(n=120, length=1200.0, rop=0.004)
    zero = np.zeros(base.n_nodes, bool)
    zero[10:50] = True
    bar = dataclasses.replace(base, p_s=np.where(zero, 0.0, base.p_s),
                              p_d=np.where(zero, 0.0, base.p_d),
                              p_ref=np.where(zero, 0.0, base.p_ref))
    H, eta, omega = 3, 0.05, 90.0
    U = _amplitudes(bar, H, 2e-4)
    eps = ha.regularisation(bar, U, omega, eta)
    nt = ha.samples(H, eta)
    F0, G0, _ = ha._aft_reference(bar, U, omega, nt, eps, True)
    F1, G1, _ = ha._aft(bar, U, omega, nt, eps, True)
    np.testing.assert_allclose(F1, F0, rtol=0, atol=1e-13 * float(np.max(bar.p_d)))
    np.testing.assert_allclose(G1, G0, rtol=0, atol=1e-12 * float(np.max(np.abs(G0))))
    assert np.all(F1[zero, 1:] == 0) and np.all(G1[zero] == 0)


def test_aft_in_the_viscous_limit_is_the_linear_bar():
    """Closed form: rotating fast (v_rot >> u') with no axial slip, P w / sqrt(w^2 + v_rot^2)
    is the viscous force (P / v_rot) w, so the three-harmonic balance at the shipped sample
    count must give the linear bar (K - omega^2 M + i omega C) U_1 = -i F_e e_tool, with no
    higher harmonics (to O((u'/v_rot)^2))."""
    n, length, v_rot = 100, 1000.0, 20.0
    h = np.full(n, length / n)
    bar = hm.bar_from_elements(h, E * AREA, RHO * AREA, FN, 0.3, 0.3, None, 0.0,
                               v_rot=np.full(n, v_rot))
    omega, force, node = 60.0, 2e3, 50
    start = hm.describing_function(bar, node, force, omega).U
    sol = ha.harmonic_balance(bar, node, force, omega, harmonics=3, eta=0.05, U0=start)
    assert sol.converged
    nn = bar.n_nodes
    K = np.zeros((nn, nn))
    for e, k in enumerate(bar.ke):
        K[e:e + 2, e:e + 2] += k * np.array([[1.0, -1.0], [-1.0, 1.0]])
    A = K - omega ** 2 * np.diag(bar.m) + 1j * omega * np.diag(bar.p_d / v_rot)
    rhs = np.zeros(nn, complex)
    rhs[node] = -1j * force
    A[0, :], A[0, 0], rhs[0] = 0.0, 1.0, 0.0                 # the top is held
    lin = np.linalg.solve(A, rhs)
    vel = omega * float(np.max(np.abs(lin)))
    assert vel < 0.05 * v_rot                                  # the linear limit holds
    np.testing.assert_allclose(sol.U[:, 0], lin, rtol=0, atol=1e-3 * np.max(np.abs(lin)))
    assert np.max(np.abs(sol.U[:, 1:])) < 1e-3 * np.max(np.abs(lin))


@pytest.mark.parametrize("compiled", [False, True])
def test_chord_steps_reach_the_newton_solution(monkeypatch, compiled):
    """Reusing the factorised Newton matrix after a well-contracting step (chord steps)
    reaches the plain Newton solution within the solver's tolerance, with fewer
    factorisations (the Python loop and the compiled one)."""
    from aotdrag.dynamics import harmonic_base as hb
    monkeypatch.setattr(ha, "COMPILED_NEWTON", compiled)
    bar = _sliding_bar(n=300, length=3000.0, rop=0.004)
    start = hm.describing_function(bar, 150, 40e3, 100.0).U
    count = {"n": 0}
    factor = hb.block_thomas_factor

    def counted(D, c):
        count["n"] += 1
        return factor(D, c)
    monkeypatch.setattr(hb, "block_thomas_factor", counted)
    out = {}
    for rho in (0.0, hb.CHORD_CONTRACTION):
        monkeypatch.setattr(hb, "CHORD_CONTRACTION", rho)
        count["n"] = 0
        sol = ha.harmonic_balance(bar, 150, 40e3, 100.0, harmonics=3, eta=0.05, U0=start)
        assert sol.converged
        out[rho] = (sol, sol.factorisations if compiled else count["n"])
    (newton, n_newton), (chord, n_chord) = out[0.0], out[hb.CHORD_CONTRACTION]
    assert hb.CHORD_CONTRACTION > 0 and n_chord < n_newton
    scale = float(np.max(np.abs(newton.U)))
    np.testing.assert_allclose(chord.U, newton.U, rtol=0, atol=1e-4 * scale)
    np.testing.assert_allclose(chord.mean, newton.mean, rtol=0,
                               atol=1e-4 * float(np.max(bar.p_d)))


def test_predictor_tolerance_leaves_the_coupled_gain(monkeypatch):
    """The coupling's predictor pass solved to its loose tolerance instead of the answer's
    (step 1e-4, residual 1e-6 F_e): the coupled hookload of a family well moves by less
    than the coupling's own tolerance."""
    from well_family import _well

    import aotdrag
    from aotdrag import model
    from aotdrag.aot.models import harmonic as hmodel
    from aotdrag.aot.models.coupling import COUPLED_TOL
    _name, text = _well(0, np.random.default_rng(11))           # family-00, short
    case = aotdrag.load_case(text)
    loose = model.run(case)
    assert hmodel.PREDICTOR_TOL > 1e-3
    monkeypatch.setattr(hmodel, "PREDICTOR_TOL", 1e-6)
    tight = model.run(case)
    gain = tight.hookload - tight.base.hookload
    assert gain > 10e3
    assert abs(loose.hookload - tight.hookload) <= COUPLED_TOL * gain


def test_newton_matrix_solves_again_with_its_factors():
    """A Newton matrix solved twice (the chord steps reuse it) gives the dense solve both
    times, on the block path (factors kept) and on the pivoting band path (LU in place on
    a copy)."""
    from aotdrag.dynamics.harmonic_base import _System
    bar = _bar(n=30, length=300.0, rop=0.004)
    B, nn = 4, bar.n_nodes
    rng = np.random.default_rng(3)
    blocks = rng.normal(size=(nn, B, B)) * 1e5
    diag = rng.normal(size=(nn, B)) * 1e3
    ab = _banded(bar, blocks, diag, B)
    dense = np.zeros((nn * B, nn * B))
    for j in range(nn * B):
        for i in range(max(0, j - B), min(nn * B, j + B + 1)):
            dense[i, j] = ab[B + i - j, j]
    D = np.stack([dense[i * B:(i + 1) * B, i * B:(i + 1) * B] for i in range(nn)])
    c = np.array([dense[i * B, (i + 1) * B] for i in range(nn - 1)])
    for system in (_System(bar, blocks, diag, B), _System(None, B=B, tridiagonal=(D, c))):
        for _ in range(2):
            rhs = rng.normal(size=nn * B)
            np.testing.assert_allclose(system.solve(rhs), np.linalg.solve(dense, rhs),
                                       rtol=1e-8, atol=1e-12)
