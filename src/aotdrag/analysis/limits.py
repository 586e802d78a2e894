"""Drilling limits found on the model itself: weight transfer, the largest WOB, the reach.

Every limit is the first WOB (or bit depth) at which a criterion breaks, bracketed by a
root finder on :func:`aotdrag.model.run` (not read off a grid), to a stated tolerance: the
answer is the upper end ``hi`` of a bracket [lo, hi] with hi − lo ≤ tol, the criterion not
met at ``lo`` and met at ``hi`` — so ``aotdrag run`` at that WOB shows it.

Criteria (:data:`aotdrag.tnd.checks.CRITERIA`):

- ``helical`` (default) / ``sinusoidal``: the compression reaches the helical /
  sinusoidal critical load anywhere (:func:`aotdrag.tnd.checks.buckling_margin`);
- ``hookload``: the surface hookload falls to ``min_hookload`` (default 0);
- ``lockup``: more slack-off no longer gives more WOB: the weight-transfer efficiency
  dW / d(slack-off) = −dW/dH falls below ``efficiency`` (default 0.05), the rig would have
  to push (top tension < 0) or the solve has no solution (stiff-string lock-up).

The surface cannot push: a WOB at which the hookload is below ``min_hookload`` cannot be
delivered whatever the criterion, so the hookload criterion always applies too;
``limited_by`` says which one set the limit.

The runs (the speed with the default AOT model): every run goes through the one sweep path
(:class:`~aotdrag.sweep.Continuation`: each WOB warm-started from the nearest solved); the
root finder places each next run where the frozen-friction T&D (the static T&D with μ̄(x)
of the latest runs held, a few ms) predicts the break, so a limit takes 3-5 runs; the
weight-transfer curve runs the model at a few WOBs and takes the frozen-friction T&D
between them, checked to its tolerance (:func:`weight_transfer`). Measurements in
``benchmarks/README.md`` (``bench_limits.py``).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ..errors import InputError
from ..io import jsonable
from ..tnd import checks
from .search import Nearby as _Nearby
from .search import Search as _Search

#: Default tolerances: WOB (N) and bit depth (m).
WOB_TOL = 100.0
DEPTH_TOL = 1.0
#: Bit depths (m) a warm start may come from in the reach's search: the scan's depths
#: are hundreds of metres apart, and a start from one of them cost the default AOT model
#: more than a cold run (benchmarks/README.md).
WARM_DEPTH = 100.0
#: A weight-transfer check passes within this fraction of the tolerance.
WT_ACCEPT = 0.25
#: Weight-transfer efficiency −dW/dH below which the ``lockup`` criterion is met.
EFFICIENCY = 0.05
#: Largest WOB searched (N): beyond it nothing is "found".
WOB_CEILING = 1e7
LIMIT_MODES = ("slide", "drill_rotating")


# --- the bracketing root finder -----------------------------------------------------------

def _aim(r, lo, hi, tol):
    """Where to evaluate next when a cheap model predicts the root at ``r`` in (lo, hi):
    one tolerance from an end less than a tolerance from ``r`` (the bracket closes there
    if the prediction holds), else half a tolerance past ``r`` (so that the next
    prediction, from the other side, closes it)."""
    step = tol * (1.0 - 1e-6)      # a hair inside: hi − lo ≤ tol despite rounding
    if hi - r < tol and hi - r <= r - lo:
        return hi - step
    if r - lo < tol:
        return lo + step
    if hi - r < tol:
        return hi - step
    return r + 0.5 * tol


def first_break(margin, lo, hi, tol, m_lo=None, m_hi=None, max_iter=200, predict=None):
    """Bracket the first x in [lo, hi] where ``margin(x)`` ≥ 0 (margin(lo) < 0 ≤
    margin(hi)), to hi − lo ≤ ``tol``.

    False position with the Illinois modification (superlinear on smooth margins), a
    bisection step whenever the bracket has not halved in two steps or a margin is
    infinite, so a jump (an Eq. 11 regime change, a lock-up) is still bracketed.
    ``predict(lo, hi)``: optional, a cheap model's root in (lo, hi) (or None), used instead
    of the false-position step while the bracket keeps halving (:func:`_aim` places the
    evaluation): with a good prediction the bracket closes in two evaluations.
    Returns (lo, hi, margin(lo), margin(hi), evaluations)."""
    n = 0
    if m_lo is None:
        m_lo, n = margin(lo), n + 1
    if m_hi is None:
        m_hi, n = margin(hi), n + 1
    if not (m_lo < 0 <= m_hi):
        raise ValueError("first_break needs margin(lo) < 0 <= margin(hi)")
    w_lo, w_hi = m_lo, m_hi          # Illinois weights (a twice-kept end is halved)
    kept = None
    widths = [hi - lo, hi - lo]
    while hi - lo > tol and n < max_iter:
        halved = widths[-1] <= 0.5 * widths[-3] if len(widths) >= 3 else True
        x = None
        if predict is not None and halved:
            r = predict(lo, hi)
            if r is not None and lo < r < hi:
                x = _aim(r, lo, hi, tol)
        if x is not None:
            pass
        elif math.isfinite(w_lo) and math.isfinite(w_hi) and w_hi > w_lo and halved:
            x = (lo * w_hi - hi * w_lo) / (w_hi - w_lo)
            # at least tol/2 inside the ends, so that the bracket can close on either side
            x = min(max(x, lo + 0.5 * tol), hi - 0.5 * tol)
        else:
            x = 0.5 * (lo + hi)
        m, n = margin(x), n + 1
        if m >= 0:
            hi, m_hi, w_hi = x, m, m
            if kept == "lo":
                w_lo *= 0.5
            kept = "lo"
        else:
            lo, m_lo, w_lo = x, m, m
            if kept == "hi":
                w_hi *= 0.5
            kept = "hi"
        widths.append(hi - lo)
    return lo, hi, m_lo, m_hi, n


# --- typed results -------------------------------------------------------------------------

@dataclass
class WobLimit:
    """The largest WOB of one string (with or without the AOTs).

    ``wob_N`` is the smallest WOB at which ``limited_by`` breaks (None: not up to
    ``ceiling_N``); ``bracket_N`` = (lo, hi), hi = ``wob_N``, hi − lo ≤ ``tolerance_N``;
    ``md_m`` where it breaks; ``result`` the :class:`~aotdrag.model.Result` at ``wob_N``;
    ``runs`` the model runs of the search. The flags are kept apart: ``lockup`` (the
    string at ``wob_N`` is locked up: needs a push, or no static solution) and
    ``not_converged`` (a solve at ``wob_N`` or at the bracket's lower end did not
    converge: the numbers are the last iterate's, not a lock-up), with
    ``not_converged_wob_N`` every WOB of the search whose run did not converge."""

    criterion: str
    limited_by: str | None
    wob_N: float | None
    md_m: float | None
    bracket_N: tuple[float, float] | None
    tolerance_N: float
    runs: int
    aot: bool
    message: str
    result: object = field(default=None, repr=False)
    lockup: bool = False
    not_converged: bool = False
    not_converged_wob_N: list = field(default_factory=list)

    def to_dict(self) -> dict:
        d = {k: v for k, v in dataclasses.asdict(self).items() if k != "result"}
        d["bracket_N"] = None if self.bracket_N is None else list(self.bracket_N)
        return d


@dataclass
class WeightTransfer:
    """Surface hookload against WOB (N), with the AOTs and without them. ``model_run``:
    where the hookload with the AOTs is a model run (True) or the frozen-friction T&D
    between model runs (False; within ``tolerance_N`` of a model run, see
    :func:`weight_transfer`); the hookload without the AOTs is exact everywhere."""

    wob_N: np.ndarray
    hookload_N: np.ndarray
    hookload_without_aot_N: np.ndarray
    model_run: np.ndarray | None = None
    tolerance_N: float | None = None

    def _runs(self):
        return np.ones(len(self.wob_N), bool) if self.model_run is None else self.model_run

    def to_frame(self) -> pd.DataFrame:
        return pd.DataFrame({"wob_N": self.wob_N, "hookload_N": self.hookload_N,
                             "hookload_without_aot_N": self.hookload_without_aot_N,
                             "model_run": self._runs()})

    def to_dict(self) -> list[dict]:
        return [{"wob_N": float(w), "hookload_N": float(h), "hookload_without_aot_N": float(b),
                 "model_run": bool(r)}
                for w, h, b, r in zip(self.wob_N, self.hookload_N, self.hookload_without_aot_N,
                                      self._runs())]


@dataclass
class Reach:
    """Deepest bit depth (m) at which ``wob_N`` can be delivered (criterion not met),
    with the AOTs and without; None if not even at the shallowest depth; the hole's depth
    when it is delivered at TD (``at_td``)."""

    wob_N: float
    criterion: str
    depth_m: float | None
    depth_without_aot_m: float | None
    at_td: bool
    at_td_without_aot: bool
    tolerance_m: float
    hole_depth_m: float

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


@dataclass
class LimitProfile:
    """The largest WOB (N) against bit depth (m), with and without the AOTs (NaN where
    none is found)."""

    bit_depth_m: np.ndarray
    max_wob_N: np.ndarray
    max_wob_without_aot_N: np.ndarray
    criterion: str

    def to_frame(self) -> pd.DataFrame:
        return pd.DataFrame({"bit_depth_m": self.bit_depth_m, "max_wob_N": self.max_wob_N,
                             "max_wob_without_aot_N": self.max_wob_without_aot_N})

    def to_dict(self) -> list[dict]:
        return self.to_frame().to_dict(orient="records")


@dataclass
class LimitsResult:
    """What ``aotdrag limits`` reports (see :func:`limits`)."""

    case_name: str
    mode: str
    bit_depth_m: float
    criterion: str
    with_aot: WobLimit
    without_aot: WobLimit
    weight_transfer: WeightTransfer
    reach: Reach | None = None
    profile: LimitProfile | None = None
    has_aot: bool = True

    def to_dict(self) -> dict:
        """The JSON of ``aotdrag limits --json`` (contract in DESIGN.md)."""
        out = {"case": self.case_name, "mode": self.mode, "bit_depth_m": self.bit_depth_m,
               "criterion": self.criterion,
               "max_wob_N": self.with_aot.wob_N, "max_wob_without_aot_N": self.without_aot.wob_N,
               "md_m": self.with_aot.md_m, "md_without_aot_m": self.without_aot.md_m,
               "limited_by": self.with_aot.limited_by,
               "limited_by_without_aot": self.without_aot.limited_by,
               "tolerance_N": self.with_aot.tolerance_N, "has_aot": self.has_aot,
               "weight_transfer": self.weight_transfer.to_dict(),
               "weight_transfer_tolerance_N": self.weight_transfer.tolerance_N,
               "with_aot": self.with_aot.to_dict(), "without_aot": self.without_aot.to_dict(),
               "reach": None if self.reach is None else self.reach.to_dict(),
               "profile": None if self.profile is None else self.profile.to_dict()}
        return jsonable(out)


# --- the limits ----------------------------------------------------------------------------

def drilling_case(case, mode=None):
    """``case`` in an on-bottom ``mode`` (default: the case's own if on bottom, else slide);
    slide has no rotation."""
    mode = mode or (case.operation.mode if case.operation.on_bottom else "slide")
    if mode not in LIMIT_MODES:
        raise InputError(f"limits are for drilling: mode must be one of "
                         f"{', '.join(LIMIT_MODES)}, got {mode!r}", "--mode")
    return case.replace(operation={"mode": mode,
                                   "rpm": 0.0 if mode == "slide" else case.operation.rpm})


def _settings(case, criterion, min_hookload):
    lim = case.limits or checks.Limits()
    criterion = criterion or lim.criterion
    if criterion not in checks.CRITERIA:
        raise InputError(f"unknown criterion {criterion!r}; use one of "
                         f"{', '.join(checks.CRITERIA)}", "--criterion")
    return criterion, float(lim.min_hookload if min_hookload is None else min_hookload)


def _runner(case, bit_depth=None, cont=None):
    """model.run at a WOB through the one sweep path, memoised (a :class:`_Search`)."""
    return _Search(case, bit_depth, cont)


def _margin_fn(run, criterion, min_hookload, efficiency, tol):
    """margin(wob) ≥ 0 where the criterion (or the hookload floor) breaks, N, and the MD /
    the criterion responsible at a WOB. ``run(wob)``: a result (``tnd``, ``warnings``)."""
    def parts(w):
        r = run(w)
        if r is None:               # no solution of the frozen-friction T&D: as a lock-up
            return math.inf, None, math.inf
        t = r.tnd
        hook = checks.hookload_margin(t, min_hookload)
        if criterion in ("helical", "sinusoidal"):
            m, md = checks.buckling_margin(t, criterion)
        elif criterion == "hookload":
            m, md = hook, 0.0
        else:  # lockup
            lock = [x for x in r.warnings if x.code == "lockup"]
            if lock or not np.isfinite(t.tension).all():
                m, md = math.inf, lock[0].md_m if lock else None
            else:
                # weight-transfer efficiency dW / d(slack-off) over one step up
                step = max(tol, 1e3)
                up = run(w + step)
                slack = t.hookload - (math.nan if up is None else up.tnd.hookload)
                eff = step / slack if slack > 0 else math.inf
                m, md = (efficiency - eff) * 1e6, 0.0   # scaled to N per unit efficiency
        return m, md, hook

    def margin(w):
        m, _, hook = parts(w)
        return max(m, hook)
    return margin, parts


def _predictor(search, criterion, min_hookload, efficiency, tol):
    """``predict(lo, hi)``: the root in (lo, hi) of the margin of the frozen-friction T&D
    with μ̄(x) through the two latest model runs (a secant in WOB; the latest run's alone
    at first), shifted to equal the latest run's margin there; None when it does not
    change sign in (lo, hi)."""
    def predict(lo, hi):
        if not search.margins:
            return None
        keys = list(search.margins)
        w_near = keys[-1]
        near = search(w_near)
        other = search(keys[-2]) if len(keys) > 1 else None
        cache = {}

        def frozen(w):
            key = round(float(w), 6)
            if key not in cache:
                cache[key] = search.frozen(w, near, other)
            return cache[key]
        cheap, _ = _margin_fn(frozen, criterion, min_hookload, efficiency, tol)
        shift = search.margins[w_near] - cheap(w_near)
        if not math.isfinite(shift):
            shift = 0.0

        def s(w):
            return cheap(w) + shift
        s_lo, s_hi = s(lo), s(hi)
        if not (s_lo < 0 <= s_hi):
            return None
        return first_break(s, lo, hi, 0.05 * tol, s_lo, s_hi)[1]
    return predict


def max_wob(case, criterion=None, min_hookload=None, tol=WOB_TOL, efficiency=EFFICIENCY,
            bit_depth=None, ceiling=WOB_CEILING, search=None, seed=None) -> WobLimit:
    """The largest WOB (N) of ``case`` as given (an on-bottom operation): the smallest WOB
    at which ``criterion`` (default the case's ``limits.criterion``, else ``helical``) or
    the hookload floor ``min_hookload`` (N, default the case's, else 0) breaks, bracketed to
    ``tol`` (N) by :func:`first_break` on :func:`aotdrag.model.run`.

    The runs: WOB 0 first (met there: the limit is 0); then each next WOB where the
    frozen-friction T&D of the latest run (its μ̄(x) held, :class:`_Search`) predicts the
    break, half a tolerance past it, so that a good prediction closes the bracket in two
    more runs; where the prediction fails, false position and bisection
    (:func:`first_break`), and doubling from ``seed`` (N, e.g. the limit without the AOTs)
    or the case's WOB while no run breaks. Every decision is on model runs; the
    prediction only places them. ``search``: a :class:`_Search` to share (its runs)."""
    if not case.operation.on_bottom:
        raise InputError("the largest WOB needs an on-bottom operation (slide or "
                         "drill_rotating)", "operation.mode")
    criterion, min_hookload = _settings(case, criterion, min_hookload)
    run = _Search(case, bit_depth) if search is None else search
    full, parts = _margin_fn(run, criterion, min_hookload, efficiency, tol)
    predict = _predictor(run, criterion, min_hookload, efficiency, tol)
    has_aot = case.has_active_aot

    def margin(w):
        m = full(w)
        run.margins[round(float(w), 6)] = m
        return m

    def done(lo, hi, n_msg):
        nc = run.not_converged()
        if hi is None:
            return WobLimit(criterion, None, None, None, None, tol, len(run.cache), has_aot,
                            n_msg, not_converged=bool(nc), not_converged_wob_N=nc)
        m, md, _ = parts(hi)
        by = criterion if m >= 0 else "hookload"
        if by == "hookload":
            md = 0.0
        res = run(hi)
        where = "" if md is None else f" at MD {md:,.0f} m"
        text = (f"{by} limit at WOB {hi / 1e3:,.2f} kN{where} (bracket {lo / 1e3:,.2f}–"
                f"{hi / 1e3:,.2f} kN, tolerance {tol / 1e3:g} kN)") if lo is not None else \
            f"{by} limit met already at WOB 0{where}"
        ends = [res] + ([] if lo is None else [run(lo)])
        unconverged = any(r.not_converged for r in ends)
        if unconverged:
            text += "; a solve at the bracket did not converge (not a lock-up)"
        return WobLimit(criterion, by, float(hi), md, None if lo is None else (float(lo),
                                                                              float(hi)),
                        tol, len(run.cache), has_aot, text, res, bool(res.locked_up),
                        unconverged, nc)

    m0 = margin(0.0)
    if m0 >= 0:
        return done(None, 0.0, "")
    lo, m_lo = 0.0, m0
    step = max(2.0 * case.operation.wob, 50e3) if seed is None or not seed > 0 else \
        float(seed)
    while True:
        r = predict(lo, ceiling)
        hi = _aim(r, lo, ceiling, tol) if r is not None else (
            step if lo == 0.0 else 2.0 * lo)
        hi = min(max(hi, lo + tol), ceiling)
        m_hi = margin(hi)
        if m_hi >= 0:
            break
        if hi >= ceiling:
            return done(None, None, f"{criterion} not met up to WOB {ceiling / 1e3:,.0f} kN")
        lo, m_lo = hi, m_hi
    lo, hi, _, _, _ = first_break(margin, lo, hi, tol, m_lo, m_hi, predict=predict)
    return done(lo, hi, "")


def weight_transfer(case, wobs, bit_depth=None, tol=WOB_TOL, search=None) -> WeightTransfer:
    """Surface hookload (N) at each WOB of ``wobs`` (N, increasing), with the case's AOTs
    and without.

    Without the AOTs every value is the T&D at that WOB. With them: a model run
    (:func:`aotdrag.model.run`, through the sweep path) at the first and the last WOB;
    between two model runs, the static T&D with their friction μ̄(x) interpolated
    linearly in WOB (the frozen-friction T&D, :class:`_Search`). Each interval between
    runs is checked by a run at its middle WOB: where the interpolated hookload is more
    than :data:`WT_ACCEPT` ``tol`` (N) from the run, both halves are refined the same way,
    down to a run at every WOB. ``model_run`` says which values are runs. ``search``: a
    :class:`~aotdrag.analysis.search.Search`
    at the same depth to share runs with (a limit's search: its runs are nodes too)."""
    wobs = np.asarray(wobs, dtype=float)
    s = _Search(case, bit_depth) if search is None else search
    n = len(wobs)
    if n == 0:
        return WeightTransfer(wobs, wobs.copy(), wobs.copy(), np.zeros(0, bool), tol)
    is_run = np.zeros(n, bool)
    hook = np.full(n, np.nan)
    base = np.full(n, np.nan)

    def full(j):
        r = s(wobs[j])
        is_run[j] = True
        hook[j], base[j] = r.hookload, r.base.hookload
        return r

    ends = [full(0), full(n - 1)]
    if n <= 2 or any(r.with_aot is None for r in ends):
        for j in range(n):     # no AOT model (none active, pumps off): every run is cheap
            if not is_run[j]:
                full(j)
        return WeightTransfer(wobs, hook, base, is_run, tol)
    lo_w, hi_w = float(wobs.min()), float(wobs.max())

    def reduced(w):
        """The frozen-friction T&D at ``w`` between the nearest runs (any of the search's
        at this depth with an AOT result) below and above it."""
        nodes = sorted((k, r) for k, r in s.cache.items()
                       if r.with_aot is not None and lo_w - 1e-6 <= k <= hi_w + 1e-6)
        below = [x for x in nodes if x[0] <= w]
        above = [x for x in nodes if x[0] >= w]
        (wa, ra), (wb, rb) = below[-1], above[0]
        f = 0.0 if wb == wa else (w - wa) / (wb - wa)
        ta, tb = ra.with_aot, rb.with_aot
        mu_ax = (1 - f) * ta.mu_axial + f * tb.mu_axial
        mu_t = (1 - f) * ta.mu_tangential + f * tb.mu_tangential
        from ..model import static_tnd
        from ..tnd.stiff import ConvergenceError
        op = s.op(w)
        try:
            h = static_tnd(case, ra.mesh, op, mu_ax, mu_t).hookload
            b = static_tnd(case, ra.mesh, op).hookload
        except ConvergenceError:
            return math.nan, math.nan
        return h, b

    stack = [(0, n - 1)]
    while stack:
        i, k = stack.pop()
        if k - i < 2:
            continue
        j = (i + k) // 2
        guess = reduced(wobs[j])[0]
        full(j)
        # a check passes within a quarter of the tolerance, so that the values between
        # the finer runs, not checked, are within the tolerance where the curve is
        # smooth (halving an interval quarters a linear interpolant's error)
        if not abs(guess - hook[j]) <= WT_ACCEPT * tol:
            stack += [(i, j), (j, k)]
    for j in range(n):
        if not is_run[j]:
            hook[j], base[j] = reduced(wobs[j])
            if not np.isfinite(hook[j]):
                full(j)
    return WeightTransfer(wobs, hook, base, is_run, tol)


def _delivers(case, wob, criterion, min_hookload, efficiency, tol, cont=None):
    """margin(bit depth) ≥ 0 where ``wob`` cannot be delivered at that bit depth (each depth
    through one shared Continuation: warm-started from the nearest depth solved within
    :data:`WARM_DEPTH`, else cold)."""
    cont = _Nearby(case, (1.0,), WARM_DEPTH) if cont is None else cont

    def margin(depth):
        cont.at = (float(depth),)
        m, _ = _margin_fn(_Search(case, depth, cont), criterion, min_hookload, efficiency,
                          tol)
        return m(wob)
    return margin


def reach(case, wob=None, criterion=None, min_hookload=None, tol=DEPTH_TOL,
          efficiency=EFFICIENCY, n_scan=8) -> Reach:
    """The deepest bit depth (m) at which ``wob`` (N, default the case's) can be
    delivered without the criterion breaking, with the AOTs and without. The hole is
    scanned at ``n_scan`` depths from the shallowest the BHA allows to TD, from TD up until
    one delivers; the deepest scanned depth that delivers is bracketed against the next one (which does not) to
    ``tol`` (m). Between scan depths the limit is taken as monotone. All the depths of one
    string run through one Continuation (each warm-started from the nearest depth within
    :data:`WARM_DEPTH`)."""
    criterion, min_hookload = _settings(case, criterion, min_hookload)
    wob = float(case.operation.wob if wob is None else wob)
    td = float(case.wellbore.depth)
    fixed = float(sum(c.length or 0.0 for c in case.string.components))
    top = min(td, max(fixed + 10.0, 0.1 * td))
    depths = np.linspace(top, td, n_scan)
    found = []
    for c in (case, case.without_aots()):
        margin = _delivers(c, wob, criterion, min_hookload, efficiency, WOB_TOL)
        # from TD up to the deepest scanned depth that delivers (the same depth as a scan
        # of all of them finds; the ones above it are not needed)
        ms = {}
        for k in range(len(depths) - 1, -1, -1):
            ms[k] = margin(float(depths[k]))
            if ms[k] < 0:
                break
        ok = [k for k, m in ms.items() if m < 0]
        if not ok:
            found.append((None, False))
        elif ok[-1] == len(depths) - 1:
            found.append((td, True))
        else:
            k = ok[-1]   # the deepest scanned depth that delivers; the next one does not
            lo, _, _, _, _ = first_break(margin, float(depths[k]), float(depths[k + 1]), tol,
                                         ms[k], ms[k + 1])
            found.append((lo, False))
    return Reach(wob, criterion, found[0][0], found[1][0], found[0][1], found[1][1], tol, td)


def limit_profile(case, depths, criterion=None, min_hookload=None, tol=WOB_TOL,
                  efficiency=EFFICIENCY) -> LimitProfile:
    """The largest WOB (N) at each bit depth of ``depths`` (m), with and without AOTs (one
    Continuation per string over all the depths, warm from depths within
    :data:`WARM_DEPTH`)."""
    depths = np.asarray(depths, dtype=float)
    crit, _ = _settings(case, criterion, min_hookload)
    strings = (case, case.without_aots())
    conts = [_Nearby(c, (1.0,), WARM_DEPTH) for c in strings]
    rows = []
    for d in depths:
        pair = []
        for c, cont in zip(strings, conts):
            cont.at = (float(d),)
            lim = max_wob(c, criterion, min_hookload, tol, efficiency, bit_depth=float(d),
                          search=_Search(c, float(d), cont))
            pair.append(math.nan if lim.wob_N is None else lim.wob_N)
        rows.append(pair)
    arr = np.array(rows, dtype=float).reshape(-1, 2)
    return LimitProfile(depths, arr[:, 0], arr[:, 1], crit)


def curve_tolerance(tol: float, limit: WobLimit) -> float:
    """Hookload tolerance (N) of the weight-transfer curve: the reduced sweep's
    (:data:`aotdrag.sweep_reduced.REDUCTION`: 0.5 % of the AOTs' hookload gain at the
    limit, at least 1 kN, below what a weight indicator resolves: the curve is read off a
    plot, as a broomstick is), and at least the root finder's ``tol``."""
    from ..sweep_reduced import REDUCTION
    r = limit.result
    gain = 0.0 if r is None or r.with_aot is None else float(r.hookload - r.base.hookload)
    return max(float(tol), REDUCTION.force(gain))


def limits(case, mode=None, criterion=None, min_hookload=None, tol=WOB_TOL, n_transfer=21,
           reach_wob=None, profile_depths=None, efficiency=EFFICIENCY,
           curve_tol=None) -> LimitsResult:
    """Everything ``aotdrag limits`` reports for ``case`` in drilling ``mode`` (default the
    case's, or slide): the largest WOB with and without the AOTs (to ``tol``, N), the
    weight-transfer curve from 0 to the larger of the two limits (``n_transfer`` points;
    :func:`weight_transfer`, to ``curve_tol`` in hookload, default
    :func:`curve_tolerance`), optionally the reach at ``reach_wob`` (N) and the limit
    against bit depth at ``profile_depths`` (m).

    The string without the AOTs goes first (no AOT model: cheap), and its limit seeds the
    search with them; the search with the AOTs and the weight-transfer curve share one
    Continuation and their runs (WOB 0 and the limit are runs of both)."""
    c = drilling_case(case, mode)
    crit, _ = _settings(c, criterion, min_hookload)
    without = max_wob(c.without_aots(), crit, min_hookload, tol, efficiency) \
        if c.has_active_aot else None
    search = _Search(c)
    with_aot = max_wob(c, crit, min_hookload, tol, efficiency, search=search,
                       seed=None if without is None else without.wob_N)
    without = with_aot if without is None else without
    top = max(x.wob_N or 0.0 for x in (with_aot, without))
    if top <= 0:
        top = max(c.operation.wob, 10e3)
    ctol = curve_tolerance(tol, with_aot) if curve_tol is None else float(curve_tol)
    transfer = weight_transfer(c, np.linspace(0.0, top, n_transfer), tol=ctol, search=search)
    rch = None if reach_wob is None else reach(c, reach_wob, crit, min_hookload,
                                               efficiency=efficiency)
    prof = None if profile_depths is None else limit_profile(c, profile_depths, crit,
                                                             min_hookload, tol, efficiency)
    return LimitsResult(c.name, c.operation.mode, float(c.operation.bit_depth), crit, with_aot,
                        without, transfer, rch, prof, c.has_active_aot)
