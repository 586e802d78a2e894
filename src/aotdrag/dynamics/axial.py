"""Axial finite-element model of a string with an AOT (paper, Eq. 3 and Eq. 7).

Model
-----
A 1-D bar of linear elements (element e joins nodes e and e+1; arrays ordered from the
surface, node 0, to the bit, node n — docs/internals.md).  With u the axial displacement
relative to the static position (positive along increasing MD, i.e. downhole)::

    [M] u'' + [K] u = f_a + F_e                                            (Eq. 3)

* [M] lumped: m_i = sum over the elements at node i of (mass per length) h / 2.
* [K] assembled from element stiffnesses EA/h.
* F_e: F_e sin(omega t) at the AOT node(s), 0 elsewhere.
* f_a: relative friction per node (Eq. 2), with the normal load per length f_n constant
  (given per element) and lumped on the tributary length:
  ``f_a,i = -[mu(ROP + u'_i) - mu(ROP)] N_i``, ``N_i = sum f_n,e h_e / 2``; friction
  coefficients are lumped the same way (``mu_s N_i = sum mu_s,e f_n,e h_e / 2``).

Boundary conditions: top (node 0) ``"fixed"`` (held by the hook, u = 0) or ``"free"``;
bottom (node n) ``"free"`` (bit off bottom) or ``"fixed"`` (bit on bottom).  Relative to
the static state a fixed node moves with the static motion (ROP).

Time integration
----------------
Explicit central differences with lumped mass, compiled with numba::

    v* = v^{n-1/2} + dt/m_i (F_e,i(t^n) - (K u^n)_i + mu(ROP) N_i)      (predict)
    V* = ROP + v*                                                       (slip velocity)
    V^{n+1/2} = project(V*)                                              (friction)
    u^{n+1} = u^n + dt v^{n+1/2}

The friction is an exact node-local Coulomb stick/slip projection (backward-Euler on the
friction impulse, no regularisation): with the impulse bound ``b_s = dt mu_s N_i / m_i``,
``|V*| <= b_s`` -> stick (``V = 0``); otherwise slide with the kinetic impulse
``b_k = dt mu_k(|V*|) N_i / m_i`` opposing slip, ``V = V* - sgn(V*) b_k``.  For
mu_s = mu_d this is ``V = V* - clip(V*, -b_s, b_s)``; for mu_s != mu_d the Eq. 1 kinetic
coefficient ``mu_d + (mu_s - mu_d) exp(-|V*|/V0)`` is evaluated at the predicted velocity.
The projection never reverses the slip and only removes kinetic energy, so the explicit
step is limited by the wave (CFL) condition alone: ``dt = safety * min_e h_e / c_e``
(``c_e = sqrt(EA/(rho A))``), rounded down so that a period holds an integer number of
steps.

Optional regularisation ``v_reg`` (m/s): the friction force ``-mu_k N V/(|V| + v_reg)``
solved implicitly node by node (closed-form root of a quadratic: no libm call), which
tends to the projection as ``v_reg -> 0``.

Rotation
--------
With the pipe rotating at surface speed ``v_rot`` (rotary speed x contact radius, lumped
per node like v0), the contact always slides: the friction vector ``-mu(s) N (w, v_rot)/s``
opposes the total slip, ``w = V + u'`` the axial slip, ``s = sqrt(w^2 + v_rot^2)`` its
magnitude and ``mu(s)`` Eq. 1 (no stick).  The axial friction ``-mu(s) N w / s`` is smooth
and is solved implicitly per node like the regularised modes (backward Euler on the
friction impulse): with ``beta(s) = dt mu(s) N_i / m_i`` the speed ``a = |V|`` solves::

    g(a) = a + beta(s(a)) a / s(a) = |V*|,     V = sgn(V*) a                   (rotating)

``g(0) = 0`` and ``g(|V*|) >= |V*|``, so a root lies in ``[0, |V*|]``; it is unique
because ``g`` increases (for mu_s = mu_d it is concave; with Eq. 1 it increases while
``dt (mu_s - mu_d) N_i / (m_i V0) < 1``, about 1e-3 at the CFL step of a drill string).
It is found by Newton from the lower bound ``max(|V*| - b_s, |V*| / (1 + b_s / v_rot))``
(Newton from below on a concave function approaches the root monotonically: one or two
steps), safeguarded by bisection on the bracket (Eq. 1, where ``g`` need not be concave).  The impulse never reverses the slip and only removes
energy, so the CFL step stays the only limit.  A node with ``v_rot = 0`` falls back to
the Coulomb projection.  The reference coefficient of a rotating string is the axial part
of the static split, ``mu(s_0) V / s_0`` (:func:`aotdrag.tnd.operations.friction_split`).

This module is the compiled kernel (:func:`advance_period`) and the lumping of the node
quantities it needs (:func:`node_friction`).  The problem set-up and the periodic driver
shared by the straight bar and the case mesh are in :mod:`aotdrag.dynamics.periodic`.

Viscous damping and the hook
----------------------------
A linear damping force -c_i u'_i per node (the mud's shear, :mod:`aotdrag.dynamics.damping`)
is integrated by the trapezoidal rule on the half-step velocities,
``m (v^{n+1/2} - v^{n-1/2}) = dt (F - Ku - c (v^{n-1/2} + v^{n+1/2})/2) + friction``:
with ``a = c dt / (2 m)`` the predictor is ``v* = [(1 - a) v^{n-1/2} + dt/m (F - Ku) +
dvs] / (1 + a)`` and the friction projection uses the bounds divided by ``1 + a``, which
is the exact implicit solution of the combined law (the slip ``w`` solves ``w + b/(1+a)
sgn w = V*``).  Unconditionally stable, so the CFL step is unchanged; its dissipation per
step is exactly ``c dt ((v^{n-1/2} + v^{n+1/2})/2)^2``.  The hook is a spring ``k_top``
from node 0 to ground (``Np[0] = k_top u_0``) with the block's mass lumped on node 0.

Energy: per period, the excitation work ``sum F_e(t^n) dt (v^{n-1/2}+v^{n+1/2})/2`` and
the relative-friction and viscous work (same quadrature) balance the change of the discrete
energy (incl. the hook spring's) exactly; in the periodic regime the excitation work
equals the friction plus the viscous dissipation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from ..errors import InputError
from .lumping import lump

__all__ = ["NodeFriction", "advance_period", "node_friction"]

#: Kernel modes: exact projection (mu_s = mu_d), with Eq. 1, regularised, both; rotating
#: (always sliding, implicit), rotating with Eq. 1.
_MODE_EXACT, _MODE_STRIBECK, _MODE_REG, _MODE_REG_STRIBECK = 0, 1, 2, 3
_MODE_ROT, _MODE_ROT_STRIBECK = 4, 5
#: Newton iterations at most per node and step of the rotating modes (2-4 are typical;
#: the bisection safeguard halves the bracket at worst).
_ROT_ITER = 60


# --------------------------------------------------------------------------------------
# Compiled kernel
# --------------------------------------------------------------------------------------

@njit(inline="always", error_model="numpy", fastmath=False)
def _rotating(Vs, bs, bd, bx, iv0, vr, stribeck):
    """Axial slip velocity after the implicit friction impulse of a rotating pipe: the
    root a of ``a + beta(s) a / s = |V*|`` with ``s = sqrt(a^2 + vr^2)`` (module docstring),
    signed like V*."""
    c = abs(Vs)
    if vr <= 0.0:       # no rotation at this node: the Coulomb projection (mode 0 / 1)
        kd = bd + bx * np.exp(-c * iv0) if stribeck else bd
        sl = Vs - min(max(Vs, -kd), kd)
        return sl if c > bs else 0.0
    if c == 0.0 or bs == 0.0:
        return Vs
    lo, hi = 0.0, c
    x = max(c - bs, c * (vr / (vr + bs)))     # g(x) <= c: a lower bound of the root
    # Newton's next error is (g''/2g') step^2 <= 1.5 (beta/s^2) step^2 for a constant beta:
    # below 3e-16 |V*| after a step <= 1e-8 |V*| when beta < v_rot; else converge the step
    small = 1e-8 if (not stribeck and bs < vr) else 1e-14
    for _ in range(_ROT_ITER):
        si = 1.0 / np.sqrt(x * x + vr * vr)
        if stribeck:
            ex = np.exp(-iv0 / si)
            beta = bd + bx * ex
            dbeta = -bx * iv0 * ex * x * si
        else:
            beta = bd
            dbeta = 0.0
        r = x + beta * x * si - c
        if r > 0.0:
            hi = x
        elif r < 0.0:
            lo = x
        else:
            break
        dg = 1.0 + dbeta * x * si + beta * vr * vr * si * si * si
        xn = x - r / dg if dg > 0.0 else 0.5 * (lo + hi)
        if not (lo <= xn <= hi):
            xn = 0.5 * (lo + hi)
        if abs(xn - x) <= small * c:
            x = xn
            break
        x = xn
    return x if Vs >= 0.0 else -x


@njit(inline="always", error_model="numpy", fastmath=False)
def _project(Vs, bs, bd, bx, iv0, vreg, vr, mode):
    """Slip velocity after the friction impulse (see module docstring)."""
    if mode == 4:
        return _rotating(Vs, bs, bd, bx, iv0, vr, False)
    if mode == 5:
        return _rotating(Vs, bs, bd, bx, iv0, vr, True)
    if mode == 0:
        return Vs - min(max(Vs, -bs), bs)
    a = abs(Vs)
    if mode == 1:
        kd = bd + bx * np.exp(-a * iv0)
        sl = Vs - min(max(Vs, -kd), kd)
        return sl if a > bs else 0.0
    if mode == 2:
        beta = bd
    else:
        beta = bd + bx * np.exp(-a * iv0)
    # |V| + beta |V| / (|V| + vreg) = |V*|   (implicit, regularised)
    bq = vreg + beta - a
    disc = np.sqrt(bq * bq + 4.0 * a * vreg)
    an = 2.0 * a * vreg / (bq + disc) if bq > 0.0 else 0.5 * (disc - bq)
    return an if Vs >= 0.0 else -an


@njit(inline="always", error_model="numpy", fastmath=False)
def _nodes(mode, full, nn, u, v, Np, fext, cf, free, dvs, bs, bd, bx, iv0, vr, vreg, rop,
           dt, umin, umax, usum, vmin, vmax, fsum, wsum, dmp, vsum):
    # dmp is empty without viscous damping: the undamped loop reads no extra array
    damped = dmp.shape[0] == nn
    for i in range(nn):
        vo = v[i]
        Vs = rop + (vo * dmp[i] if damped else vo) + cf[i] * (Np[i + 1] - Np[i] + fext[i]) \
            + dvs[i]
        Vn = _project(Vs, bs[i], bd[i], bx[i], iv0[i], vreg, vr[i], mode)
        vn = (Vn - rop) * free[i]
        v[i] = vn
        un = u[i] + dt * vn
        u[i] = un
        umin[i] = min(umin[i], un)
        umax[i] = max(umax[i], un)
        usum[i] += un
        if full:
            vmin[i] = min(vmin[i], vn)
            vmax[i] = max(vmax[i], vn)
            # impulses per mass of the undamped update: (1 + a) times the scaled ones
            sc = 2.0 / (1.0 + dmp[i]) if damped else 1.0
            df = (Vn - Vs + dvs[i]) * free[i] * sc
            fsum[i] += df
            wsum[i] += df * (vo + vn)
            if damped:
                vsum[i] += (sc - 1.0) * (vo + vn) * (vo + vn) * 0.5


@njit(cache=True, error_model="numpy", fastmath=False)
def advance_period(mode, full, state, nodes, ke, tools, rop, vreg, t0, dt, nsteps, stats,
                   ktop=0.0):
    """Advance the bar ``nsteps`` central-difference steps from time ``t0`` (in place).

    Parameters (arrays per node have n+1 entries, per element n)
    ----------
    mode : 0 exact Coulomb projection (mu_s = mu_d), 1 projection with Eq. 1 (mu_s !=
        mu_d), 2 / 3 regularised (``vreg``) without / with Eq. 1, 4 / 5 rotating (surface
        speed ``vr``, always sliding) without / with Eq. 1.
    full : also accumulate vmin, vmax, fsum, wsum (the statistics period).
    state : ``(u, v)``: displacement (m) and half-step velocity (m/s) per node, updated.
    nodes : ``(cf, free, dvs, bs, bd, bx, iv0, vr, dmp)`` per node (:class:`NodeFriction`):
        cf = dt/m_i, free (1.0 or 0.0), dvs = dt mu_ref N_i/m_i, bs = dt mu_s N_i/m_i,
        bd = dt mu_d N_i/m_i, bx = dt (mu_s - mu_d) N_i/m_i, iv0 = 1/V0, vr = surface
        speed of rotation (m/s; read by modes 4, 5 only), dmp = (1 - a_i)/(1 + a_i) with
        a_i = c_i dt / (2 m_i) of the node's viscous damping c_i (N s/m; an empty array:
        none); cf, dvs, bs, bd, bx are then divided by 1 + a_i (module docstring, "Viscous
        damping and the hook").
    ke : EA/h per element, N/m.
    tools : ``(aot_nodes, force, omega, phase)``: tool j adds force[j] sin(omega[j] t +
        phase[j]) at node aot_nodes[j] (tools may share a node and differ in frequency).
    rop : steady slip velocity, m/s.   vreg : regularisation speed, m/s (modes 2, 3).
    t0, dt, nsteps : start time (s), time step (s), number of steps.
    stats : ``(umin, umax, usum, vmin, vmax, fsum, wsum, vsum)`` per node, updated
        (min/max/sums over the steps; vsum: the viscous dissipation per node mass, J/kg).
    ktop : stiffness of a spring from the top node to ground (the hook), N/m (0: none).

    Returns
    -------
    The excitation work over the steps, J.
    """
    u, v = state
    cf, free, dvs, bs, bd, bx, iv0, vr, dmp = nodes
    aot_nodes, aot_force, aot_omega, aot_phase = tools
    umin, umax, usum, vmin, vmax, fsum, wsum, vsum = stats
    nn = u.shape[0]
    ne = ke.shape[0]
    Np = np.zeros(ne + 2)
    fext = np.zeros(nn)
    na = aot_nodes.shape[0]
    fj = np.zeros(na)
    work = 0.0
    for step in range(nsteps):
        t = t0 + step * dt
        Np[0] = ktop * u[0]             # the hook's spring on the top node (0: none)
        for e in range(ne):
            Np[e + 1] = ke[e] * (u[e + 1] - u[e])
        for j in range(na):
            fext[aot_nodes[j]] = 0.0
        vold = 0.0
        for j in range(na):
            fj[j] = aot_force[j] * np.sin(aot_omega[j] * t + aot_phase[j])
            fext[aot_nodes[j]] += fj[j]
            vold += fj[j] * v[aot_nodes[j]]
        # literal (mode, full) per branch: numba compiles one specialised loop each
        if mode == 0:
            if full:
                _nodes(0, True, nn, u, v, Np, fext, cf, free, dvs, bs, bd, bx,
                       iv0, vr, vreg, rop, dt, umin, umax, usum, vmin, vmax, fsum,
                       wsum, dmp, vsum)
            else:
                _nodes(0, False, nn, u, v, Np, fext, cf, free, dvs, bs, bd, bx,
                       iv0, vr, vreg, rop, dt, umin, umax, usum, vmin, vmax, fsum,
                       wsum, dmp, vsum)
        elif mode == 1:
            if full:
                _nodes(1, True, nn, u, v, Np, fext, cf, free, dvs, bs, bd, bx,
                       iv0, vr, vreg, rop, dt, umin, umax, usum, vmin, vmax, fsum,
                       wsum, dmp, vsum)
            else:
                _nodes(1, False, nn, u, v, Np, fext, cf, free, dvs, bs, bd, bx,
                       iv0, vr, vreg, rop, dt, umin, umax, usum, vmin, vmax, fsum,
                       wsum, dmp, vsum)
        elif mode == 2:
            if full:
                _nodes(2, True, nn, u, v, Np, fext, cf, free, dvs, bs, bd, bx,
                       iv0, vr, vreg, rop, dt, umin, umax, usum, vmin, vmax, fsum,
                       wsum, dmp, vsum)
            else:
                _nodes(2, False, nn, u, v, Np, fext, cf, free, dvs, bs, bd, bx,
                       iv0, vr, vreg, rop, dt, umin, umax, usum, vmin, vmax, fsum,
                       wsum, dmp, vsum)
        elif mode == 3:
            if full:
                _nodes(3, True, nn, u, v, Np, fext, cf, free, dvs, bs, bd, bx,
                       iv0, vr, vreg, rop, dt, umin, umax, usum, vmin, vmax, fsum,
                       wsum, dmp, vsum)
            else:
                _nodes(3, False, nn, u, v, Np, fext, cf, free, dvs, bs, bd, bx,
                       iv0, vr, vreg, rop, dt, umin, umax, usum, vmin, vmax, fsum,
                       wsum, dmp, vsum)
        elif mode == 4:
            if full:
                _nodes(4, True, nn, u, v, Np, fext, cf, free, dvs, bs, bd, bx,
                       iv0, vr, vreg, rop, dt, umin, umax, usum, vmin, vmax, fsum,
                       wsum, dmp, vsum)
            else:
                _nodes(4, False, nn, u, v, Np, fext, cf, free, dvs, bs, bd, bx,
                       iv0, vr, vreg, rop, dt, umin, umax, usum, vmin, vmax, fsum,
                       wsum, dmp, vsum)
        else:
            if full:
                _nodes(5, True, nn, u, v, Np, fext, cf, free, dvs, bs, bd, bx,
                       iv0, vr, vreg, rop, dt, umin, umax, usum, vmin, vmax, fsum,
                       wsum, dmp, vsum)
            else:
                _nodes(5, False, nn, u, v, Np, fext, cf, free, dvs, bs, bd, bx,
                       iv0, vr, vreg, rop, dt, umin, umax, usum, vmin, vmax, fsum,
                       wsum, dmp, vsum)
        vnew = 0.0
        for j in range(na):
            vnew += fj[j] * v[aot_nodes[j]]
        work += 0.5 * dt * (vold + vnew)
    return work


# --------------------------------------------------------------------------------------
# Node quantities
# --------------------------------------------------------------------------------------

@dataclass(frozen=True)
class NodeFriction:
    """Per-node inputs of :func:`advance_period` for time step ``dt`` (see its docstring):
    m (kg) and tributary length trib (m) of each node, cf = dt/m, the friction impulse
    bounds bs, bd, bx, dvs (zero at fixed nodes), iv0 = 1/V0, free (1.0 free, 0.0 fixed),
    the kernel ``mode`` with its regularisation speed ``vreg`` and the surface speed of
    rotation ``vr`` per node (m/s; zeros without rotation)."""

    m: np.ndarray
    trib: np.ndarray
    cf: np.ndarray
    bs: np.ndarray
    bd: np.ndarray
    bx: np.ndarray
    dvs: np.ndarray
    iv0: np.ndarray
    free: np.ndarray
    mode: int
    vreg: float
    vr: np.ndarray | None = None
    dmp: np.ndarray | None = None

    @property
    def rotating(self) -> bool:
        return self.mode in (_MODE_ROT, _MODE_ROT_STRIBECK)

    @property
    def kernel(self) -> tuple:
        """The ``nodes`` tuple of :func:`advance_period`."""
        vr = np.zeros_like(self.cf) if self.vr is None else self.vr
        dmp = np.zeros(0) if self.dmp is None else self.dmp     # empty: undamped loop
        return (self.cf, self.free, self.dvs, self.bs, self.bd, self.bx, self.iv0, vr, dmp)

    @property
    def damped(self) -> np.ndarray:
        """1 + a per node (a = c dt / 2m of the viscous damping; ones without)."""
        return np.ones_like(self.cf) if self.dmp is None else 2.0 / (1.0 + self.dmp)


def node_friction(dt, h, mass_per_length, f_n, mu_s, mu_d, mu_ref, v0, free, stribeck,
                  v_reg=None, v_rot=None, damping=None, top_mass=0.0) -> NodeFriction:
    """Lumped (half of each element to each end node) mass and Eq. 2 friction bounds per
    node for the explicit step ``dt`` (s). Element arrays (n): h (m), mass_per_length
    (kg/m), f_n (N/m), mu_s, mu_d, mu_ref = mu(ROP) (-), v0 (m/s); ``free`` per node
    (1 free, 0 fixed). ``stribeck``: mu_s != mu_d somewhere; ``v_reg`` (m/s) selects the
    regularised kernel instead of the exact Coulomb projection; ``v_rot`` (m/s, per
    element, >= 0) the rotating kernel, with the surface speed lumped per node by length
    like v0 (``sum v_rot h / 2`` over the tributary length).  ``damping``: viscous damping
    per unit length per element (N s/m per m; lumped ``sum c h / 2``), None for none;
    ``top_mass``: a mass (kg) added to node 0 (the travelling block)."""
    m = lump(mass_per_length * h)
    m[0] += float(top_mass)
    trib = lump(h)
    dmp = None
    scale = 1.0
    if damping is not None:
        a = 0.5 * dt * lump(np.asarray(damping, dtype=float) * h) / m * free
        dmp = (1.0 - a) / (1.0 + a)
        scale = 1.0 / (1.0 + a)
    cf = dt / m * scale
    bs = cf * lump(mu_s * f_n * h) * free
    bd = cf * lump(mu_d * f_n * h) * free
    dvs = cf * lump(mu_ref * f_n * h) * free
    iv0 = 1.0 / (lump(v0 * h) / trib)
    if v_rot is not None:
        if v_reg is not None:
            raise InputError("v_reg has no use when the pipe rotates (rotation makes the "
                             "friction smooth)", "v_reg")
        vr = lump(np.asarray(v_rot, dtype=float) * h) / trib
        mode = _MODE_ROT_STRIBECK if stribeck else _MODE_ROT
        return NodeFriction(m, trib, cf, bs, bd, bs - bd, dvs, iv0, free, mode, 0.0, vr, dmp)
    if v_reg is None:
        mode, vreg = (_MODE_STRIBECK if stribeck else _MODE_EXACT), 0.0
    else:
        vreg = float(v_reg)
        if not vreg > 0:
            raise InputError("v_reg must be > 0 (or None)", "v_reg")
        mode = _MODE_REG_STRIBECK if stribeck else _MODE_REG
    return NodeFriction(m, trib, cf, bs, bd, bs - bd, dvs, iv0, free, mode, vreg, None, dmp)
