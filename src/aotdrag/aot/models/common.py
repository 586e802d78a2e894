"""What several AOT models share: the reference coefficients without AOT, the section the
tool's wave travels in, and the period average of the friction vector with rotation."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ...tnd.operations import friction_split

__all__ = ["ROTATION_BOUND", "ROTATION_QUADRATURE", "averaged_with_rotation",
           "reference_friction", "wave_section"]

#: Points of the periodic trapezoid rule for the period average with rotation (spectrally
#: accurate for the smooth integrand obtained when the pipe rotates).
ROTATION_QUADRATURE = 256


def reference_friction(mesh, op):
    """Axial and tangential friction coefficients of the hole's law, no AOT
    (:func:`aotdrag.tnd.operations.friction_split` at the operation's slip)."""
    return friction_split(op, 0.5 * mesh.contact_od, mesh.mu_s, mesh.mu_d, mesh.v0)


def _quadrature_sines(q):
    """sin theta of the periodic midpoint rule of ``q`` points, paired: theta_k and
    pi - theta_k have the same sine, so for q divisible by 4 each sine of the first and
    third quarter counts twice (half the evaluations, the same mean)."""
    theta = 2 * np.pi * (np.arange(q) + 0.5) / q
    quarter = q // 4
    return np.sin(np.concatenate([theta[:quarter], theta[2 * quarter:3 * quarter]])) \
        if q % 4 == 0 else np.sin(theta)


#: The rules tried in turn (16, 32, ... up to :data:`ROTATION_QUADRATURE` points), as rows
#: of one array (zero-padded) and their lengths.
_LEVELS = [q for q in (16, 32, 64, 128) if q < ROTATION_QUADRATURE] + [ROTATION_QUADRATURE]
_SINES = [_quadrature_sines(q) for q in _LEVELS]
_SINE_TABLE = np.zeros((len(_SINES), max(s.size for s in _SINES)))
for _k, _s in enumerate(_SINES):
    _SINE_TABLE[_k, :_s.size] = _s
_SINE_COUNT = np.array([s.size for s in _SINES], np.int64)


#: A priori rules of 4, 8, ... :data:`ROTATION_QUADRATURE` points (every multiple of 4),
#: their paired sines as rows of one array (zero-padded).
_APRIORI = [_quadrature_sines(q) for q in range(4, ROTATION_QUADRATURE + 1, 4)]
_APRIORI_TABLE = np.zeros((len(_APRIORI), max(s.size for s in _APRIORI)))
for _k, _s in enumerate(_APRIORI):
    _APRIORI_TABLE[_k, :_s.size] = _s
#: The a priori rule's error bound, relative to the largest coefficient |mu_d| + |mu_s -
#: mu_d|: a tenth of the adaptive rule's agreement (1e-13 of mu).
ROTATION_BOUND = 1e-14


def averaged_with_rotation(v_ax, amp, v_rot, mu_s, mu_d, v0):
    """Period average of the axial and tangential friction coefficients when the pipe
    rotates (surface speed v_rot > 0, m/s) and vibrates axially (V + A sin θ, m/s): the
    friction vector −μ(|v|) v/|v| of Eq. 1 averaged over θ; reduces to Eq. 5 as
    v_rot → 0. The periodic trapezoid (midpoint) rule, compiled, with per element the
    fewest points (a multiple of 4) whose error bound (:func:`_points_needed`) is below
    :data:`ROTATION_BOUND` of μ; where that would take more than
    :data:`ROTATION_QUADRATURE` points (A far above v_rot) or v_rot = 0, the adaptive rule
    (16, 32, ... points until two in a row agree to 1e-13 of μ, at most
    :data:`ROTATION_QUADRATURE`); A = 0 is the law at V itself."""
    v_rot_a, amp_a, mu_s_a, mu_d_a, v0_a = (np.ascontiguousarray(a, dtype=float) for a in
                                            np.broadcast_arrays(v_rot, amp, mu_s, mu_d, v0))
    shape = amp_a.shape
    ax, tg = _rotation_average_apriori(float(v_ax), amp_a.ravel(), v_rot_a.ravel(),
                                       mu_s_a.ravel(), mu_d_a.ravel(), v0_a.ravel(),
                                       _APRIORI_TABLE, _SINE_TABLE, _SINE_COUNT,
                                       ROTATION_BOUND)
    return ax.reshape(shape), tg.reshape(shape)


#: Fractions z of the strip's half-width (A sinh y' = z v_rot) the bound is taken at: the
#: first is within 1 % of the best of six on the issue-24 lateral's elements (A/v_rot from
#: 1e-3 to 0.8), the second only where the first asks for more than the largest rule.
_STRIP_FRACTIONS = (0.9375, 0.984375)


@njit(cache=True, error_model="numpy")
def _points_at(v_ax, amp, vr, tol, z):
    """The bound of :func:`_points_needed` at one fraction ``z`` of the strip."""
    sh = z * vr / amp
    ch = math.sqrt(1.0 + sh * sh)
    wr = abs(v_ax) + amp * ch
    wmax = math.sqrt(wr * wr + amp * amp * sh * sh)
    m = max(wmax, vr) / ((1.0 - z) * vr)
    # log(sh + ch) = asinh(sh) = y'; 2 m/tol > 1e13, so log1p(2 m/tol) = log(2 m/tol)
    return math.log1p(2.0 * m / tol) / math.log(sh + ch)


@njit(cache=True, error_model="numpy")
def _points_needed(v_ax, amp, vr, tol, qmax):
    """Points q of the periodic midpoint rule for which the mean over θ of
    μ(s) w/s and μ(s) v_rot/s (w = V + A sin θ, s = sqrt(w² + v_rot²), A > 0, v_rot > 0)
    is within ``tol`` (|μ_d| + |μ_s − μ_d|) of the period mean (a real number, not rounded
    to a multiple of 4; the second fraction of :data:`_STRIP_FRACTIONS` only where the
    first gives more than ``qmax``).

    The integrand is analytic in θ = t + iy except where w = ±i v_rot; there
    A |cos t| sinh|y| = v_rot, so it is analytic in the strip |y| < asinh(v_rot/A). On
    |y| <= y' with A sinh y' = z v_rot (z < 1): |Im w| <= z v_rot, so
    |s|² = |w − i v_rot||w + i v_rot| >= (1 − z)² v_rot², Re s >= 0 (w² + v_rot² stays off
    the negative axis, the principal root continues hypot) and |e^(−s/V0)| <= 1, hence
    |μ(s)| <= |μ_d| + |μ_s − μ_d| and the integrands are bounded by that times
    M = max(|w|, v_rot)/((1 − z) v_rot), |w| <= hypot(|V| + A cosh y', A sinh y'). The
    trapezoid rule's error is then at most 2 M/(e^(q y') − 1) (Trefethen & Weideman 2014,
    SIAM Review 56, Thm 3.2)."""
    q = _points_at(v_ax, amp, vr, tol, _STRIP_FRACTIONS[0])
    if q > qmax:
        q = min(q, _points_at(v_ax, amp, vr, tol, _STRIP_FRACTIONS[1]))
    return q


@njit(cache=True, error_model="numpy")
def _rotation_average_apriori(v_ax, amp, v_rot, mu_s, mu_d, v0, table, sines, counts,
                              bound):
    """Kernel of :func:`averaged_with_rotation`: per element the rule of ``table`` (row k:
    4 (k + 1) points, paired) with the fewest points whose bound (:func:`_points_needed`)
    is below ``bound``; the adaptive rule (:func:`_rotation_average` on ``sines``,
    ``counts``) where none is."""
    n = amp.size
    ax, tg = np.empty(n), np.empty(n)
    rules = table.shape[0]
    one = np.empty(1)
    for e in range(n):
        ms, md, g, vr, a = mu_s[e], mu_d[e], v0[e], v_rot[e], amp[e]
        if a == 0.0:
            ax[e], tg[e] = _rule(v_ax, 0.0, vr, ms, md, g, table[0], 1)
            continue
        q = _points_needed(v_ax, a, vr, bound, 4.0 * rules) if vr > 0.0 else np.inf
        k = math.ceil(q / 4.0) - 1 if q < 4.0 * rules else rules
        if k < rules:
            k = max(k, 0)
            ax[e], tg[e] = _rule(v_ax, a, vr, ms, md, g, table[k], 2 * (k + 1), True)
        else:
            one[0] = a
            x, t = _rotation_average(v_ax, one, v_rot[e:e + 1], mu_s[e:e + 1],
                                     mu_d[e:e + 1], v0[e:e + 1], sines, counts)
            ax[e], tg[e] = x[0], t[0]
    return ax, tg


@njit(cache=True, error_model="numpy")
def _rule(v_ax, amp, vr, ms, md, g, sines, q, by_sqrt=False):
    """Mean over the first ``q`` of ``sines`` of μ(|v|) v_ax/|v| and μ(|v|) v_rot/|v|
    (Eq. 1, as :func:`aotdrag.friction.coefficient`: the exponential term off where
    μ_s = μ_d, V0 ≤ 0 read as infinite). ``by_sqrt``: |v| as sqrt(va² + vr²) instead of
    hypot (no overflow below 1e150 m/s; equal to an ulp), the a priori rule's."""
    sa = 0.0
    st = 0.0
    for k in range(q):
        va = v_ax + amp * sines[k]
        sp = math.sqrt(va * va + vr * vr) if by_sqrt else math.hypot(va, vr)
        if sp > 0.0:
            m = md
            if ms != md:
                m = md + (ms - md) * (math.exp(-sp / g) if g > 0.0 else 1.0)
            m /= sp
            sa += m * va
            st += m * vr
    return sa / q, st / q


@njit(cache=True, error_model="numpy")
def _rotation_average(v_ax, amp, v_rot, mu_s, mu_d, v0, sines, counts):
    """Kernel of :func:`averaged_with_rotation`: per element the rules of ``sines`` (rows,
    ``counts`` points each) in turn until two agree to 1e-13 of μ; the last row's value
    otherwise."""
    n, levels = amp.size, counts.size
    ax, tg = np.empty(n), np.empty(n)
    for e in range(n):
        ms, md, g, vr = mu_s[e], mu_d[e], v0[e], v_rot[e]
        tol = 1e-13 * max(abs(ms), abs(md), 1e-300)
        a0, t0 = _rule(v_ax, amp[e], vr, ms, md, g, sines[0], counts[0])
        for lev in range(1, levels):
            a1, t1 = _rule(v_ax, amp[e], vr, ms, md, g, sines[lev], counts[lev])
            done = abs(a1 - a0) <= tol and abs(t1 - t0) <= tol
            a0, t0 = a1, t1
            if done:
                break
        ax[e] = a0
        tg[e] = t0
    return ax, tg


def wave_section(mesh, tool_md, omega):
    """E (Pa), ρ (kg/m3) and A (m2) of the string the AOT's wave travels in: averaged over
    one wave characteristic length λ = c/ω either side of the tool (compliance-weighted for
    EA, mass-weighted for ρ A), so that a short tool body between long drill pipe counts for
    its length only (Eq. 11's section)."""
    c = np.sqrt(mesh.youngs / mesh.density)
    lam = float(np.median(c)) / omega
    lo, hi = tool_md - lam, tool_md + lam
    md = mesh.md
    # the elements that overlap [lo, hi] only (the others add zeros)
    i0 = max(int(np.searchsorted(md, lo, side="right")) - 1, 0)
    i1 = min(max(int(np.searchsorted(md, hi, side="left")), i0 + 1), mesh.n)
    w = slice(i0, i1)
    overlap = np.clip(np.minimum(md[i0 + 1:i1 + 1], hi) - np.maximum(md[i0:i1], lo), 0.0,
                      None)
    total = overlap.sum()
    if total <= 0:
        e = int(np.clip(np.searchsorted(md, tool_md) - 1, 0, mesh.n - 1))
        return float(mesh.youngs[e]), float(mesh.density[e]), float(mesh.area[e])
    ea = total / np.sum(overlap / mesh.ea[w])
    rho_a = np.sum(overlap * mesh.density[w] * mesh.area[w]) / total
    youngs = np.sum(overlap * mesh.youngs[w]) / total
    area = ea / youngs
    return float(youngs), float(rho_a / area), float(area)
