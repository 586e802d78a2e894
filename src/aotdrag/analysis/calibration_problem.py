"""The friction calibration as a least-squares problem: frozen points, the standardised
residuals and their Jacobian as pure functions of θ, and the fit (robust pass, rejection,
final pass) that returns new values instead of changing any.

The model of one point (the speed): each point's mesh is built once. Inside the fit only
the compiled soft-string march runs (:func:`aotdrag.tnd.soft.march`), with the AOT
friction ratio μ̄/μ₀ per element and, for the stiff string, the difference stiff − soft
frozen at the last estimate (a :class:`Linearisation`). After each fit the full model
(the case's AOT model, soft or stiff) is rerun at the estimate (:meth:`Problem.relinearised`,
a new problem) and the fit repeated until θ moves less than ``tol``.

What the point's model is compared with: with a ``rig:`` block, the hookload the rig's
weight indicator reads (:func:`aotdrag.tnd.sheaves.measured_hookload`, linear in the hook
load, so one factor per point); with a mud rheology, the mud's drag on a trip
(:func:`aotdrag.tnd.viscous.mesh_drag`, at the point's trip speed: the log's, else the
case's) as an axial load in the march. Neither depends on the friction: both are frozen
in the :class:`Point`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..model import static_tnd
from ..sweep import Continuation
from ..tnd import sheaves, soft, viscous
from ..tnd.operations import Operation, friction_split
from ..tnd.stiff import ConvergenceError

#: The full model's AOT runs go through one :class:`PointContinuation` (each point
#: warm-started from the nearest bit depth solved, in the same mode); False: each cold.
CONTINUATION = True

#: Forward-difference step of the Jacobian (in μ: the model is smooth, the truncation
#: error is ~1e-4 relative).
JACOBIAN_STEP = 1e-5


@dataclass(frozen=True)
class Point:
    """One calibration point: its operation, its mesh's arrays and the friction split at
    μ_d = 1 (Eq. 1 is homogeneous of degree 1 in (μ_s, μ_d) at a fixed ratio)."""

    row: int
    op: Operation
    mesh: object
    group: np.ndarray        # friction group per element
    ratio: np.ndarray        # mu_s / mu_d of the case per element
    aot_on: bool
    rotating: bool
    unit_ax: np.ndarray
    unit_t: np.ndarray
    rc: np.ndarray           # contact radius per element (m)
    sheave: float = 1.0      # measured / hook load of the rig's sensor in this mode
    drag: np.ndarray | None = None   # the mud's axial load per element on a trip (N/m)

    @classmethod
    def of(cls, row, op, mesh, group, ratio, aot_on, rotating, case=None) -> Point:
        """The point; with ``case`` also its sheave factor (``case.rig``) and the mud's
        drag (``case.mud``)."""
        rc = 0.5 * mesh.contact_od
        unit_ax, unit_t = friction_split(op, rc, ratio, 1.0, mesh.v0)
        rig, mud = getattr(case, "rig", None), getattr(case, "mud", None)
        sheave = 1.0 if rig is None else float(sheaves.measured_hookload(
            1.0, rig, sheaves.DIRECTION_OF_MODE[op.mode]))
        drag = viscous.mesh_drag(mesh, op, mud)
        return cls(row, op, mesh, group, ratio, aot_on, rotating, unit_ax, unit_t, rc,
                   sheave, None if drag is None else drag.force)


@dataclass(frozen=True)
class Linearisation:
    """What the fast model of a point takes from the full model at the last estimate:
    AOT ratios μ̄/μ₀ per element, hookload and torque corrections (full − fast), and why
    the full model failed there (None: it did not)."""

    r_ax: np.ndarray | None = None
    r_t: np.ndarray | None = None
    corr_h: float = 0.0
    corr_t: float = 0.0
    failed: str | None = None


@dataclass(frozen=True)
class Layout:
    """The parameter vector θ = (slide μ_d per group, [rotating μ_d per group], [η])."""

    n_groups: int
    rotating: bool
    efficiency: bool

    def split(self, theta):
        g = self.n_groups
        slide = theta[:g]
        rot = theta[g:2 * g] if self.rotating else slide
        eta = theta[-1] if self.efficiency else 1.0
        return slide, rot, eta

    def mu(self, p: Point, theta):
        slide, rot, eta = self.split(theta)
        mu_d = (rot if p.rotating else slide)[p.group]
        return mu_d * p.unit_ax, mu_d * p.unit_t, mu_d, eta


def fast(layout: Layout, p: Point, lin: Linearisation, theta) -> tuple[float, float]:
    """The hookload the rig reads (N; :func:`fast_hook` times the point's sheave factor)
    and the surface torque (N m) of a point."""
    hook, torque = fast_hook(layout, p, lin, theta)
    return hook * p.sheave, torque


def fast_hook(layout: Layout, p: Point, lin: Linearisation, theta) -> tuple[float, float]:
    """Hook load (N) and surface torque (N m) of a point by the soft march with the
    frozen linearisation."""
    mu_ax, mu_t, _, eta = layout.mu(p, theta)
    if lin.r_ax is not None:
        mu_ax = mu_ax * (1.0 + eta * (lin.r_ax - 1.0))
        mu_t = mu_t * (1.0 + eta * (lin.r_t - 1.0))
    m = p.mesh
    tension, torque, _ = soft.march(m.h, m.tangent_e, m.curvature_e, m.weight, mu_ax, mu_t,
                                    p.rc, p.op.bit_tension, p.op.bit_torque_applied, p.drag)
    return tension[0] + p.op.block_weight + lin.corr_h, torque[0] + lin.corr_t


class PointContinuation(Continuation):
    """The sweep path's :class:`~aotdrag.sweep.Continuation` over calibration points: the
    mesh of a run is the point's own with the friction of the estimate θ (``mesh``, set
    before each run), not the case's; each point is warm-started from the nearest bit
    depth solved in its mode (at this θ or an earlier one: θ moves little between the
    outer iterations)."""

    def __init__(self, case, warm=True):
        super().__init__(case, warm=warm)
        self.mesh = None

    def mesh_at(self, bit_depth, friction_factor=None):
        return self.mesh


def linearise(case, layout: Layout, p: Point, lin: Linearisation, theta,
              cont: PointContinuation | None = None) -> Linearisation:
    """The full model (the case's AOT model through :func:`aotdrag.model.run`, coupled as
    ``aotdrag run`` is; soft or stiff) of one point at θ; the AOT runs through ``cont``
    when given."""
    stiff = case.model == "stiff"
    if not p.aot_on and not stiff:
        return lin
    mu_ax0, mu_t0, mu_d, eta = layout.mu(p, theta)
    mesh = dataclasses.replace(p.mesh, mu_s=mu_d * p.ratio, mu_d=mu_d)
    r_ax, r_t = lin.r_ax, lin.r_t
    try:
        full = None
        if p.aot_on:
            cont = PointContinuation(case, warm=False) if cont is None else cont
            cont.mesh = mesh
            # the point says the AOT runs (the data's flag, or the mode's pumps)
            res = cont.run(dataclasses.replace(p.op, pumps=True))
            cont.mesh = None
            if res.with_aot is None or not np.isfinite(res.with_aot.tension).all():
                why = next((w.message for w in res.warnings if w.code in (
                    "not_converged", "lockup")), "no solution")
                return dataclasses.replace(lin, failed=f"model: {why}")
            with np.errstate(invalid="ignore", divide="ignore"):
                r_ax = np.where(mu_ax0 != 0, res.with_aot.mu_axial / mu_ax0, 1.0)
                r_t = np.where(mu_t0 != 0, res.with_aot.mu_tangential / mu_t0, 1.0)
            if stiff:
                full = static_tnd(case, mesh, p.op, mu_ax0 * (1 + eta * (r_ax - 1)),
                                  mu_t0 * (1 + eta * (r_t - 1)))
        elif stiff:
            full = static_tnd(case, mesh, p.op, mu_ax0, mu_t0)
    except ConvergenceError as exc:   # locked up or no stiff solution at θ
        return dataclasses.replace(lin, failed=f"model: {exc.message}")
    if not stiff:
        return Linearisation(r_ax, r_t, lin.corr_h, lin.corr_t, None)
    h_fast, t_fast = fast_hook(layout, p, Linearisation(r_ax, r_t), theta)
    return Linearisation(r_ax, r_t, full.hookload - h_fast, full.surface_torque - t_fast, None)


@dataclass(frozen=True)
class Problem:
    """Measured hookloads (and torques) of the points against the model at θ.

    ``free`` marks the parameters the data identify (the others stay at ``theta0``);
    ``depends[j]`` the points free parameter j moves (the Jacobian is sparse by blocks);
    ``use_t`` the points whose torque is a friction measurement.
    """

    case: object
    layout: Layout
    points: tuple[Point, ...]
    lins: tuple[Linearisation, ...]
    theta0: np.ndarray
    free: np.ndarray
    upper: np.ndarray
    meas_h: np.ndarray
    meas_t: np.ndarray
    use_t: np.ndarray
    depends: tuple[np.ndarray, ...]
    #: the :class:`PointContinuation` of the full model's AOT runs (kept across the
    #: relinearisations; None: made at the first)
    sweep: object = dataclasses.field(default=None, compare=False, repr=False)

    @property
    def needs_relinearising(self) -> bool:
        return self.case.model == "stiff" or any(p.aot_on for p in self.points)

    @property
    def ok(self) -> np.ndarray:
        return np.array([lin.failed is None for lin in self.lins])

    def theta(self, x) -> np.ndarray:
        th = self.theta0.copy()
        th[self.free] = x
        return th

    def predict(self, theta, idx=None) -> np.ndarray:
        """(hookload, torque) of the points ``idx`` (all: None) at the full θ."""
        idx = range(len(self.points)) if idx is None else idx
        out = np.array([fast(self.layout, self.points[i], self.lins[i], theta) for i in idx])
        return out.reshape(-1, 2)

    def standardised(self, pred, idx, sigma) -> np.ndarray:
        parts = [(self.meas_h[idx] - pred[:, 0]) / sigma[0]]
        if sigma[1] is not None:
            parts.append(((self.meas_t[idx] - pred[:, 1]) / sigma[1])[self.use_t[idx]])
        return np.concatenate(parts)

    def residuals(self, x, idx, sigma) -> np.ndarray:
        """Standardised residuals (measured − model) / σ of the points ``idx`` at the free
        parameters ``x``: hookloads, then the torques of ``use_t``."""
        return self.standardised(self.predict(self.theta(x), idx), idx, sigma)

    def jacobian(self, x, idx, sigma, base=None) -> np.ndarray:
        """Forward differences of :meth:`residuals`, recomputing only the points a
        parameter moves (``base``: the prediction at ``x``, if known)."""
        base = self.predict(self.theta(x), idx) if base is None else base
        r0 = self.standardised(base, idx, sigma)
        out = np.zeros((r0.size, len(x)))
        for j in range(len(x)):
            rows = np.flatnonzero(self.depends[j][idx])
            if rows.size == 0:
                continue
            xp = x.copy()
            xp[j] += JACOBIAN_STEP
            pp = base.copy()
            pp[rows] = self.predict(self.theta(xp), idx[rows])
            out[:, j] = (self.standardised(pp, idx, sigma) - r0) / JACOBIAN_STEP
        return out

    def relinearised(self, theta) -> tuple[Problem, float]:
        """The problem with the full model rerun at θ, and the largest change of a
        hookload correction (N)."""
        cont = self.sweep if self.sweep is not None else PointContinuation(
            self.case, warm=CONTINUATION)
        # in neighbour order (bit depth, then mode), each AOT run warm-started from the
        # nearest depth solved
        order = sorted(range(len(self.points)), key=lambda k: (
            self.points[k].op.bit_depth, self.points[k].op.mode, k))
        lins = list(self.lins)
        for k in order:
            lins[k] = linearise(self.case, self.layout, self.points[k], self.lins[k], theta,
                                cont)
        lins = tuple(lins)
        worst = max((abs(new.corr_h - old.corr_h) for new, old in zip(lins, self.lins)
                     if new.failed is None), default=0.0) if self.case.model == "stiff" else 0.0
        return dataclasses.replace(self, lins=lins, sweep=cont), worst


@dataclass(frozen=True)
class Fit:
    """A converged fit: the free parameters, the problem as last linearised, the outer
    iterations and the model evaluations it took."""

    x: np.ndarray
    problem: Problem
    outer: int
    evaluations: int


class _Objective:
    """Residuals and Jacobian of one least-squares pass, with the prediction at the last
    ``x`` kept: least_squares asks for the residuals and then the Jacobian at the same
    point (a quarter of the model evaluations)."""

    def __init__(self, problem: Problem, idx, sigma):
        self.problem, self.idx, self.sigma = problem, idx, sigma
        self._key, self._pred = None, None

    def _predict(self, x):
        key = x.tobytes()
        if key != self._key:
            self._key, self._pred = key, self.problem.predict(self.problem.theta(x), self.idx)
        return self._pred

    def residuals(self, x):
        return self.problem.standardised(self._predict(x), self.idx, self.sigma)

    def jacobian(self, x):
        return self.problem.jacobian(x, self.idx, self.sigma, self._predict(x))


def fit(problem: Problem, idx, loss: str, x, sigma, outer_max: int, tol: float) -> Fit:
    """Least squares on the points ``idx`` from ``x``, relinearising the full model after
    each pass until θ moves less than ``tol`` and the corrections less than 0.1 σ."""
    from scipy.optimize import least_squares

    outer = evaluations = 0
    lower = np.zeros(int(problem.free.sum()))
    for outer in range(1, outer_max + 1):
        obj = _Objective(problem, idx, sigma)
        res = least_squares(obj.residuals, x, jac=obj.jacobian, loss=loss, f_scale=1.0, bounds=(lower, problem.upper[problem.free]),
                            x_scale=0.1, method="trf", xtol=1e-7, ftol=1e-7)
        evaluations += res.nfev + res.njev * (1 + len(x))
        moved = float(np.max(np.abs(res.x - x)))
        x = res.x
        if not problem.needs_relinearising:
            break
        problem, changed = problem.relinearised(problem.theta(x))
        if moved < tol and changed < 0.1 * sigma[0]:
            break
    return Fit(x, problem, outer, evaluations)


def covariance(problem: Problem, x, idx, sigma):
    """Covariance of the free parameters s² (JᵀJ)⁻¹ (s² = χ²/(n − p)), the degrees of
    freedom and whether JᵀJ is rank-deficient."""
    r0 = problem.residuals(x, idx, sigma)
    jac = problem.jacobian(x, idx, sigma)
    n_par = len(x)
    dof = r0.size - n_par
    s2 = float(r0 @ r0) / dof if dof > 0 else np.inf
    jtj = jac.T @ jac
    cov = s2 * np.linalg.pinv(jtj) if np.isfinite(s2) else np.full_like(jtj, np.inf)
    return cov, dof, bool(np.linalg.matrix_rank(jtj) < n_par)
