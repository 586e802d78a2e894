"""The reduced sweep (issue 24): along each curve of a sweep (one mode, friction factor,
pumps, WOB, rpm; many bit depths) the coupled AOT model is solved at some bit depths only;
the depths between get a cheap model, and an a-posteriori error estimate decides where
else to solve. ``docs/sweep.md`` has the design, the tolerance's defaults and the
measurements.

The reduced model. The AOTs enter the T&D only through the friction coefficients per
element. At a depth between two solved ones, the AOTs' factor on each coefficient (the
coefficient with the AOTs over the hole's law without them, axial and tangential) is taken
as a function of the distance from the bit (the tools are fixed in the string: the
distance from each tool, up to a constant), interpolated linearly in bit depth between the
two solved depths, times this depth's own reference coefficients; the T&D then runs once
on this depth's own mesh (:func:`aotdrag.model.run_with_friction`). The string's geometry,
weight, contact force, buckling and checks are this depth's, exactly; only the AOTs'
change of friction is predicted.

Error control. A curve is first solved at its two ends and every
:attr:`Reduction.spacing_m` of bit depth. Each solved depth with solved neighbours on both
sides is then predicted from them, as a depth between would be, and the difference from
its solve, in units of the tolerance (:meth:`Reduction.excess`), is its *surplus*: the
error of the reduced model over an interval twice as wide as the ones it serves. An
interval between consecutive solved depths is accepted when the surpluses of both its ends
(where they exist) are within the tolerance; otherwise its middle depth is solved and the
test repeats. An interval is always split, down to adjacent depths, where its two ends
differ in their warning codes (lock-up, buckling, non-convergence, a model's fallback), in
their zones (a tool active or not, a zone reaching both ends of the string, Eq. 11's
regime) or where either end has no finite answer. Finally every depth between is predicted
from its accepted interval: it carries the AOT model's warnings of the nearer end and runs
its own checks; where its codes are not those of its two ends, it is solved instead (and
the intervals are tested again).

The answer is a function of each curve's own points (a curve continues on its own, from
its own solved depths), so it does not depend on the order of the points, on the other
curves, or on how the curves are split over processes.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from . import model
from .aot.models import COUPLED_MODELS
from .errors import InputError

__all__ = ["AOT_SWEEPS", "REDUCTION", "Reduction", "curve_key", "curves", "predict", "reduced_sweep",
           "reflection"]

#: What ``aot_sweep`` may be: every point solved (``exact``), or the reduced sweep.
AOT_SWEEPS = ("exact", "reduced")


@dataclass(frozen=True)
class Reduction:
    """Tolerance and start of the reduced sweep (SI).

    relative : fraction of the AOTs' own effect at a point (its hookload gain, for the
        hookload and WOB; its change of surface torque, for the torque).
    force_N : the hookload / WOB tolerance is at least this, N.
    torque_N_m : the surface torque tolerance is at least this, N m.
    spacing_m : bit-depth spacing of the first solves along a curve, m.
    reflection : a solved depth whose AOT displacement amplitude in the top quarter of the
        string reaches this fraction of its largest is *resonant* where the AOTs act, for a
        coupled model (one that solves the string's axial response): the tools' wave comes
        back from the top of the string, a standing wave whose answer varies on the scale
        of one bit-depth step. Every depth next to a resonant one is solved.
    accept : an interval is accepted when the surpluses of its ends are within this
        fraction of the tolerance (a safety factor on the estimate).

    A predicted point agrees with its full solve within ``max(relative * |gain|, floor)``
    (estimated: the surplus test of the module docstring).
    """

    relative: float = 0.005
    force_N: float = 1000.0
    torque_N_m: float = 100.0
    spacing_m: float = 240.0
    reflection: float = 0.02
    accept: float = 0.5

    def __post_init__(self):
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0) or (
                    f.name == "spacing_m" and not v > 0):
                raise InputError(f"the reduced sweep's {f.name} must be a finite number "
                                 f"{'> 0' if f.name == 'spacing_m' else '>= 0'}, got {v!r}",
                                 f"reduction.{f.name}")

    def force(self, gain: float) -> float:
        """Hookload / WOB tolerance (N) at a point whose AOT gain is ``gain`` (N)."""
        g = abs(gain) if math.isfinite(gain) else 0.0
        return max(self.relative * g, self.force_N, 1e-9)

    def torque(self, gain: float) -> float:
        """Surface torque tolerance (N m) at a point whose AOT change of torque is
        ``gain`` (N m)."""
        g = abs(gain) if math.isfinite(gain) else 0.0
        return max(self.relative * g, self.torque_N_m, 1e-9)

    def excess(self, predicted, solved) -> float:
        """The largest of the hookload, WOB and torque differences between a prediction
        (a :class:`~aotdrag.model.Result`) and a solved point (:class:`_Solved`), each in
        units of its tolerance at the solved point (inf where one is finite and the other
        not)."""
        f = self.force(solved.hookload - solved.hookload0)
        t = self.torque(solved.torque - solved.torque0)
        out = 0.0
        for got, want, tol in ((predicted.hookload, solved.hookload, f),
                               (predicted.wob, solved.wob, f),
                               (predicted.surface_torque, solved.torque, t)):
            got, want = float(got), float(want)
            if math.isfinite(got) and math.isfinite(want):
                out = max(out, abs(got - want) / tol)
            elif math.isfinite(got) or math.isfinite(want):
                return math.inf
        return out


#: The default of every reduced sweep.
REDUCTION = Reduction()


def curve_key(point) -> tuple:
    """The curve a sweep point belongs to: its friction factor and operation without the
    bit depth."""
    return (point.factor, dataclasses.replace(point.operation, bit_depth=0.0))


def curves(points: Sequence) -> list[list[int]]:
    """Indices of ``points`` per curve (:func:`curve_key`), each by bit depth, the curves
    in one order whatever the order of the points."""
    groups: dict = {}
    for k, p in enumerate(points):
        groups.setdefault(curve_key(p), []).append(k)

    def order(key):
        f, op = key
        return (op.mode, bool(op.pumps_on), f, op.wob, op.rpm, op.rop, repr(op))
    return [sorted(groups[key], key=lambda k: (points[k].operation.bit_depth, k))
            for key in sorted(groups, key=order)]


@dataclass(eq=False)
class _Solved:
    """What a full solve hands to the reduced model: the answer's numbers (SI), its codes
    and zones' signature, and the AOTs' factors on the reference coefficients per element
    at the distances ``s`` from the bit (increasing)."""

    depth: float
    hookload: float
    wob: float
    torque: float
    hookload0: float
    torque0: float
    codes: frozenset
    signature: tuple
    usable: bool
    reflection: float = math.nan
    s: np.ndarray | None = None
    factors: tuple = ()            # (qa, za, qt, zt, U)
    aot_warnings: tuple = ()
    zones: tuple = ()


def _factor(mu, ref):
    """The AOTs' factor on the reference coefficient (1 where the reference is 0) and the
    coefficient itself where the reference is 0 (0 elsewhere)."""
    mu, ref = np.asarray(mu, float), np.asarray(ref, float)
    zero = ref == 0
    return (np.where(zero, 1.0, mu / np.where(zero, 1.0, ref)), np.where(zero, mu, 0.0))


def _signature(result) -> tuple:
    return (result.with_aot is not None,) + tuple(
        (z.name, bool(z.active), bool(z.whole_string), z.regime) for z in result.aot)


def _codes(result) -> frozenset:
    return frozenset(w.code for w in result.warnings)


def _record(result) -> _Solved:
    """:class:`_Solved` of a full solve."""
    base, tnd = result.base, result.tnd
    rec = _Solved(float(result.mesh.bit_depth), float(tnd.hookload), float(tnd.wob),
                  float(tnd.surface_torque), float(base.hookload), float(base.surface_torque),
                  _codes(result), _signature(result), False,
                  aot_warnings=tuple(result.aot_warnings), zones=tuple(result.aot))
    w = result.with_aot
    if w is None or not (np.isfinite(w.tension).all() and np.isfinite(w.mu_axial).all()
                         and np.isfinite(w.mu_tangential).all()):
        return rec     # nothing to interpolate: every depth beside it is solved
    mesh, op = result.mesh, result.operation or result.case.operation
    ra, rt = model.base_friction(mesh, op)
    qa, za = _factor(w.mu_axial, ra)
    qt, zt = _factor(w.mu_tangential, rt)
    u = np.asarray(w.extra.get("U", np.zeros(mesh.n)), float)
    # only a model that solves the string's axial response has a wave to reflect; the zone
    # models' profile (Eq. 6 and the like) covering the whole string is no standing wave
    rec.reflection = reflection(mesh, u) if result.case.aot_model in COUPLED_MODELS else 0.0
    rec.s = (mesh.bit_depth - mesh.md_e)[::-1].copy()
    rec.factors = tuple(a[::-1].copy() for a in (qa, za, qt, zt, u))
    rec.usable = True
    return rec


def reflection(mesh, displacement) -> float:
    """The largest displacement amplitude (m, per element) in the top quarter of the string
    over the largest anywhere (0 for a string at rest): how much of the tools' wave reaches
    the top of the string, where it is reflected."""
    u = np.asarray(displacement, float)
    peak = float(np.max(u, initial=0.0))
    if not peak > 0:
        return 0.0
    top = np.asarray(mesh.md_e) <= 0.25 * float(mesh.bit_depth)
    return float(np.max(u[top], initial=0.0)) / peak


#: Zone fields interpolated between the two solved depths (the rest: the nearer one's).
_ZONE_NUMBERS = ("length_m", "u_max_m", "wave_length_m", "force_length_m",
                 "mean_load_N_per_m", "peak_velocity_m_per_s")


def _blend(a, b, w):
    if a is None or b is None:
        return a if w <= 0.5 else b
    return a if a == b else (1.0 - w) * a + w * b


def _zones(lo: _Solved, hi: _Solved, w: float, depth: float) -> list:
    """The zones of a depth between ``lo`` and ``hi`` (same tools, same signature): the
    tools where the string puts them at ``depth``, the numbers interpolated."""
    out = []
    for za, zb in zip(lo.zones, hi.zones):
        near = za if w <= 0.5 else zb
        md = depth - _blend(lo.depth - za.md_m, hi.depth - zb.md_m, w)
        change = {"md_m": float(md)}
        for f in _ZONE_NUMBERS:
            change[f] = _blend(getattr(za, f), getattr(zb, f), w)
        for f in ("zone_top_m", "zone_bottom_m"):
            a, b = getattr(za, f), getattr(zb, f)
            if a is not None and b is not None:
                change[f] = float(md + _blend(a - za.md_m, b - zb.md_m, w))
        out.append(dataclasses.replace(near, **change))
    return out


def predict(case, operation, mesh, lo: _Solved, hi: _Solved):
    """The reduced model at ``operation``'s bit depth, between the solved ``lo`` and ``hi``
    (module docstring): a :class:`~aotdrag.model.Result` marked ``interpolated``."""
    depth = float(operation.bit_depth)
    w = 0.0 if hi.depth == lo.depth else (depth - lo.depth) / (hi.depth - lo.depth)
    s = mesh.bit_depth - mesh.md_e
    blended = [(1.0 - w) * np.interp(s, lo.s, a) + w * np.interp(s, hi.s, b)
               for a, b in zip(lo.factors, hi.factors)]
    qa, za, qt, zt, u = blended
    ra, rt = model.base_friction(mesh, operation)
    ra, rt = np.asarray(ra, float), np.asarray(rt, float)
    mu_ax = np.where(ra == 0, za, ra * qa)
    mu_t = np.where(rt == 0, zt, rt * qt)
    near = lo if w <= 0.5 else hi
    return model.run_with_friction(case, operation, mesh, mu_ax, mu_t,
                                   zones=_zones(lo, hi, w, depth),
                                   aot_warnings=near.aot_warnings, displacement=u)


def _predict_at(curve, p, a, b):
    """:func:`predict` at point ``p`` of ``curve`` between its solved points ``a`` and
    ``b``, on that depth's mesh and friction factor's case."""
    pt = curve.point(p)
    mesh = curve.cont.mesh_at(pt.operation.bit_depth, pt.friction_factor)
    return predict(curve.cont.case_at(pt.friction_factor), pt.operation, mesh,
                   curve.solved[a], curve.solved[b])


class _Curve:
    """One curve's state: its depths, the solves and predictions so far."""

    def __init__(self, points, members, cont, reduction):
        self.points = points
        self.cont = cont
        depths = sorted({float(points[k].operation.bit_depth) for k in members})
        self.depths = depths
        self.members = {d: [k for k in members
                            if float(points[k].operation.bit_depth) == d] for d in depths}
        self.reduction = reduction
        self.solved: dict = {}       # position -> _Solved
        self.surplus: dict = {}      # position -> ((left, right), excess)
        self.predicted: dict = {}    # position -> ((left, right), answers)
        self.answers: dict = {}      # position -> answers of its points

    def point(self, pos):
        return self.points[self.members[self.depths[pos]][0]]

    def first(self) -> set:
        """The first solves: both ends and every ``spacing_m`` of bit depth."""
        n = len(self.depths)
        out, last = {0, n - 1}, self.depths[0]
        for p, d in enumerate(self.depths):
            if d - last >= self.reduction.spacing_m - 1e-9:
                out.add(p)
                last = d
        return out

    def order(self) -> list:
        return sorted(self.solved)

    def stencils(self) -> list:
        """(position, left, right) of each solved depth whose surplus is missing or was
        computed from other neighbours: both neighbours solved, usable and alike."""
        order = self.order()
        out = []
        for j in range(1, len(order) - 1):
            a, p, b = order[j - 1], order[j], order[j + 1]
            if self.surplus.get(p, (None,))[0] == (a, b):
                continue
            if all(self._alike(p, q) for q in (a, b)):
                out.append((p, a, b))
            else:
                self.surplus[p] = ((a, b), None)
        return out

    def _alike(self, p, q) -> bool:
        """Two solved depths an interpolation may join: both usable, not resonant, the same
        codes and zones."""
        x, y = self.solved[p], self.solved[q]
        return (x.usable and y.usable and x.codes == y.codes and x.signature == y.signature
                and not self._resonant(x) and not self._resonant(y))

    def _resonant(self, rec) -> bool:
        """The tools' wave comes back from the top of the string (:func:`reflection`) and
        the AOTs do something there (a gain above 1e-3 of the tolerance: in a vertical
        hole, without contact force, a standing wave changes nothing)."""
        r = self.reduction
        acts = (abs(rec.hookload - rec.hookload0) > 1e-3 * r.force(0.0)
                or abs(rec.torque - rec.torque0) > 1e-3 * r.torque(0.0))
        return bool(rec.reflection >= r.reflection and acts)

    def refine(self) -> set:
        """Middle depths of the intervals the tolerance or the codes do not accept."""
        order = self.order()
        out = set()
        for a, b in itertools.pairwise(order):
            if b - a < 2:
                continue
            x, y = self.solved[a], self.solved[b]
            if not (x.usable and y.usable) or self._resonant(x) or self._resonant(y):
                # every depth between is solved: in one round, in depth order, each
                # continuing from the one before (a bisection would start each from
                # farther away)
                out.update(range(a + 1, b))
                continue
            if not self._alike(a, b):
                out.add((a + b) // 2)      # where the codes change: found by bisection
                continue
            est = [self.surplus[p][1] for p in (a, b)
                   if p in self.surplus and self.surplus[p][0] == self._neighbours(p)
                   and self.surplus[p][1] is not None]
            if not est or max(est) > self.reduction.accept:
                out.add((a + b) // 2)
        return out

    def _neighbours(self, p):
        order = self.order()
        j = order.index(p)
        if j == 0 or j == len(order) - 1:
            return None
        return (order[j - 1], order[j + 1])

    def between(self) -> list:
        """(position, left, right) of each depth not solved whose prediction is missing or
        from another interval."""
        order = self.order()
        out = []
        for a, b in itertools.pairwise(order):
            for p in range(a + 1, b):
                if self.predicted.get(p, (None,))[0] != (a, b):
                    out.append((p, a, b))
        return out

    def settled_points(self) -> int:
        return sum(len(self.members[self.depths[p]])
                   for p in set(self.solved) | set(self.predicted))


def reduced_sweep(case, points: Sequence, continuation: Callable, *,
                  reduction: Reduction = REDUCTION, reduce: Callable | None = None,
                  progress: Callable[[int, int], None] | None = None) -> list:
    """Every point of ``points`` (sweep points: ``operation``, ``friction_factor``,
    ``factor``) on ``case``, solved or predicted by the reduced model (module docstring);
    the answers in the order given: ``reduce(result, point)``, or the
    :class:`~aotdrag.model.Result` itself when ``reduce`` is None (``aot_solve`` says
    which).

    ``continuation(shared)`` gives a new :class:`aotdrag.sweep.Continuation` of ``case``
    that shares the meshes of ``shared`` (None for the first): one per curve, so each
    curve's solves continue from its own. ``progress(done, total)`` in points settled
    (solved, or predicted from an accepted interval).
    """
    pts = list(points)
    total = len(pts)
    shared = continuation(None)
    state = [_Curve(pts, members, continuation(shared), reduction)
             for members in curves(pts)]

    def tick():
        if progress is not None:
            progress(min(sum(c.settled_points() for c in state), total), total)

    def answers(result, pos, c):
        return [result if reduce is None else reduce(result, pts[k])
                for k in c.members[c.depths[pos]]]

    todo = {id(c): c.first() for c in state}
    while True:
        # the full solves asked for, one depth's mesh for every curve there
        jobs = sorted((c.depths[p], j, p) for j, c in enumerate(state)
                      for p in todo.get(id(c), ()) if p not in c.solved)
        for _, j, p in jobs:
            c = state[j]
            pt = c.point(p)
            res = c.cont.run(pt.operation, pt.friction_factor)
            c.solved[p] = _record(res)
            c.answers[p] = answers(res, p, c)
            c.predicted.pop(p, None)
            tick()
        # the surpluses of the solved depths whose neighbours changed
        jobs = sorted((c.depths[p], j, p, a, b) for j, c in enumerate(state)
                      for p, a, b in c.stencils())
        for _, j, p, a, b in jobs:
            c = state[j]
            pred = _predict_at(c, p, a, b)
            c.surplus[p] = ((a, b), reduction.excess(pred, c.solved[p]))
        todo = {id(c): c.refine() for c in state}
        if any(todo.values()):
            continue
        # the depths between, each from its accepted interval
        jobs = sorted((c.depths[p], j, p, a, b) for j, c in enumerate(state)
                      for p, a, b in c.between())
        todo = {}
        for _, j, p, a, b in jobs:
            c = state[j]
            res = _predict_at(c, p, a, b)
            if _codes(res) != c.solved[a].codes:
                todo.setdefault(id(c), set()).add(p)    # its own checks differ: solve it
                continue
            c.predicted[p] = ((a, b), None)
            c.answers[p] = answers(res, p, c)
            tick()
        if not todo:
            break
    out: list = [None] * total
    for c in state:
        for p, d in enumerate(c.depths):
            for k, a in zip(c.members[d], c.answers[p]):
                out[k] = a
    return out
