"""The model runs of a search (the limits' root finders, the optimiser's candidates, the
reach's depths): :func:`aotdrag.model.run` through the one sweep path, memoised, with the
cheap model that predicts between runs (the frozen-friction T&D), and a
:class:`~aotdrag.sweep.Continuation` whose neighbours the caller chooses."""

from __future__ import annotations

import dataclasses

import numpy as np

from ..sweep import Continuation
from ..tnd import checks


class Frozen:
    """The T&D at one WOB with the friction of a model run nearby held fixed (what a
    result offers a margin: ``tnd`` and ``warnings``)."""

    __slots__ = ("tnd", "warnings")

    def __init__(self, tnd, warnings):
        self.tnd, self.warnings = tnd, warnings


class Search:
    """The model runs of one search at one bit depth: :func:`aotdrag.model.run` through one
    :class:`~aotdrag.sweep.Continuation` (each WOB warm-started from the nearest one
    solved), memoised per WOB (a bracket revisits its ends), and the cheap model that
    predicts between them: the static T&D at another WOB with a run's friction μ̄(x)
    frozen (:meth:`frozen`, one soft- or stiff-string solve, no AOT model)."""

    def __init__(self, case, bit_depth=None, cont=None):
        self.case = case
        self.cont = Continuation(case) if cont is None else cont
        self.op0 = case.operation if bit_depth is None else dataclasses.replace(
            case.operation, bit_depth=float(bit_depth))
        self.cache: dict = {}
        self.margins: dict = {}     # WOB -> margin, in the order evaluated

    def op(self, wob):
        return dataclasses.replace(self.op0, wob=max(float(wob), 0.0))

    def __call__(self, wob):
        key = round(float(wob), 6)
        if key not in self.cache:
            own = self.cont.case is self.case
            self.cache[key] = self.cont.run(self.op(wob), case=None if own else self.case)
        return self.cache[key]

    def friction(self, wob, near, other=None):
        """μ_axial, μ_tangential per element at ``wob``: the model run ``near``'s (a Result
        at this depth), or, with a second run ``other``, linear in WOB through both (and
        beyond them: a secant, clipped at 0); None without an AOT result."""
        a = near.with_aot
        if a is None:
            return None
        if other is None or other.with_aot is None or other.wob == near.wob:
            return a.mu_axial, a.mu_tangential
        b = other.with_aot
        f = (float(wob) - near.wob) / (other.wob - near.wob)
        return (np.maximum(a.mu_axial + f * (b.mu_axial - a.mu_axial), 0.0),
                np.maximum(a.mu_tangential + f * (b.mu_tangential - a.mu_tangential), 0.0))

    def frozen(self, wob, near, other=None) -> Frozen | None:
        """The static T&D at ``wob`` with the friction of :meth:`friction` (no AOT model
        run), on ``near``'s mesh; None when it has no solution."""
        from ..model import static_tnd
        from ..tnd.stiff import ConvergenceError
        op = self.op(wob)
        mu = self.friction(wob, near, other)
        try:
            tnd = static_tnd(self.case, near.mesh, op) if mu is None else static_tnd(
                self.case, near.mesh, op, *mu)
        except ConvergenceError:
            return None
        return Frozen(tnd, checks.check(tnd, near.mesh, op.mode, self.case.limits))

    def not_converged(self) -> list[float]:
        return sorted(w for w, r in self.cache.items() if r.not_converged)


class Nearby(Continuation):
    """The sweep path's :class:`~aotdrag.sweep.Continuation` with neighbours of the
    caller's choosing: a run is warm-started from the nearest point solved in ``at`` (set
    before each run, scaled by ``scale``: the optimiser's tool position, force and
    frequency; the reach's bit depth), then in WOB (the AOT model's warm start follows a
    moved tool, :mod:`aotdrag.aot.models.harmonic`), if within ``reach`` (scaled; default
    0: the same point only, e.g. a candidate's WOB iterations), else cold."""

    #: Starts kept (each holds arrays of the mesh's size).
    KEPT = 64

    def __init__(self, case, scale=(100.0,), reach=0.0, warm_wob=0.1):
        super().__init__(case)
        self.reach, self.warm_wob = float(reach), float(warm_wob)
        self.at: tuple | None = None
        self.scale = tuple(float(x) for x in scale)
        self.solved: list = []     # (at, wob, warm start)

    def _distance(self, at):
        return sum(abs(x - y) / s for x, y, s in zip(at, self.at, self.scale))

    def _nearest(self, factor, op):
        if self.at is None or not self.solved:
            return super()._nearest(factor, op)
        best = min(self.solved, key=lambda e: (self._distance(e[0]), abs(e[1] - op.wob)))
        d = self._distance(best[0])
        # another point's start only within ``reach`` (default 0: none) and at a WOB
        # within ``warm_wob`` of it: a start from the optimiser's next candidate at the
        # same WOB cost the AOT model 240 Newton steps where a cold run took about 30,
        # one from a reach scan depth 900 m away more than a cold run (benchmarks/README)
        near = d == 0 or (d <= self.reach + 1e-9
                          and abs(best[1] - op.wob) <= self.warm_wob * max(op.wob, 1e3))
        return best[2] if near else None

    def nearest_wob(self, default):
        """The WOB of the nearest candidate solved (a first guess), else ``default``."""
        if self.at is None or not self.solved:
            return default
        near = min(self._distance(e[0]) for e in self.solved)
        return [e[1] for e in self.solved if self._distance(e[0]) == near][-1]

    def run(self, operation=None, friction_factor=None, *, bit_depth=None, case=None):
        res = super().run(operation, friction_factor, bit_depth=bit_depth, case=case)
        ws = getattr(res, "warm_start", None)
        if self.warm and ws is not None and self.at is not None:
            op = res.operation or res.case.operation
            self.solved.append((self.at, float(op.wob), ws))
            if len(self.solved) > self.KEPT:
                del self.solved[0]
        return res
