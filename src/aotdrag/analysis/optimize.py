"""Where to put the AOT: a search over its distance from the bit (and optionally its force,
frequency and a second tool), on the string as it is.

The paper's conclusion suggests its averaged model is cheap enough "to optimize the
characteristics of the AOT and its position in the drill string"; this module does that
on a grid of candidate positions, each one :func:`aotdrag.model.run` (or, for the WOB
objective, a root find over a few runs).

A candidate keeps the string (:func:`aotdrag.drillstring.place_tool`): the tool is taken
out where it is (its place filled with the pipe next to it) and inserted at the candidate
position, splitting the component there; the pipe above and below keeps its properties, the
tool's length replaces the same length of pipe, so the total length is kept and the weight
changes only by the tool-vs-pipe difference. A position is the distance from the bit to the
tool's middle (its excitation point), m; one that would put the tool across a component
boundary is moved up to just above that boundary.

A candidate is *infeasible* when it breaks a practical constraint (:class:`Constraints`:
distance from the bit, inclination, the BHA, a shock tool, casing) or, once run, a limit:
lock-up, no converged solution, helical buckling (sinusoidal too when the case's
``limits.criterion`` is ``sinusoidal``), and the case's torque, tension and hookload limits
(:mod:`aotdrag.tnd.checks`). Every candidate carries the reasons.

Objectives (``objective``):

- ``"wob"``: the WOB delivered at a given hookload (slide). For each placement the WOB w
  at which the hookload with the AOT equals the target H is found by root finding
  (:func:`scipy.optimize.brentq` on hookload(w) − H, hookload decreasing in w); default H
  is the hookload of the case as given (with its AOT where it is). Maximised.
- ``"buckled_length"``: sinusoidal + helical buckled length at the case's WOB; minimised
  (ties broken by the larger hookload).
- ``"hookload"``: hookload at the case's WOB; maximised.
- ``"max_wob"``: the largest WOB of :func:`aotdrag.analysis.limits.max_wob` (the case's
  ``limits.criterion``, default helical buckling); maximised; feasibility is checked at
  the last WOB below the limit.

The AOT model is the case's. When it is not the paper's averaged model (Eq. 5-11, a few ms
a run against ~0.1 s for the default harmonic model) and ``screen`` is on, every candidate is
first run with the averaged model (its WOB root to :data:`SCREEN_XTOL`), and candidates are
re-run with the case's model, best first, ``rerun`` at a time, until the screen rules out
every other one: none could beat the best re-run, or pass the limits, by the largest
difference seen between the two models on the candidates re-run (the search then finds the
optimum an exhaustive search with the case's model finds, ``tests/test_optimize.py``). All
runs with the case's model go through one :class:`~aotdrag.sweep.Continuation` (a
candidate's WOB iterations warm-started from its own last; the WOB at the target hookload
by Newton on model runs with the frozen-friction T&D between them). Finally the best case is
built and run once more, cold (:attr:`Optimum.check`): its hookload and WOB are what the
optimiser reports, and ``matches`` says they agree with the search's within
:func:`check_tolerance` (twice the coupling's tolerance of the gain).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from .. import model
from ..aot.models.coupling import COUPLED_TOL
from ..drillstring import remove_tool, tool_position
from ..errors import InputError
from .limits import WOB_TOL
from .placement import (  # noqa: F401  (the optimiser's public names)
    SHOCK_SPACING,
    SURFACE_CLEARANCE,
    Constraints,
    aot_index,
    bha_length,
    candidate_positions,
    excluded_by,
    fit_position,
    free_range,
    inclination,
    limit_codes,
    limit_reasons,
    place,
    shock_tool,
)
from .search import Nearby as _Nearby
from .search import Search as _Search

OBJECTIVES = {"wob": "max", "buckled_length": "min", "hookload": "max", "max_wob": "max"}
OBJ_SIGN = {"max": 1.0, "min": -1.0}
#: AOT model of the pre-screen: the paper's (Eq. 5-11).
SCREEN_MODEL = "averaged"
#: Candidates re-run with the case's AOT model after the screen, at a time.
RERUN = 5
#: WOB tolerance (N) of the screen's roots: the screen only ranks, and what it misses
#: by is in the corrections measured on the candidates re-run (:func:`_undecided`).
SCREEN_XTOL = 2e3


def explain(frame, best, objective, sense, constraints=None, range_m=None) -> str:
    """Why the optimum of ``frame`` (one force / frequency: the best's) is where it is: at a
    bound of the allowed positions (and which constraint set it), on a plateau, or
    inside with the objective falling on both sides."""
    f = frame[(frame["force_N"] == best["force_N"])
              & (frame["frequency_Hz"] == best["frequency_Hz"])]
    ok = f[f["feasible"]].sort_values("position_m")
    pos, val = ok["position_m"].to_numpy(), ok["objective"].to_numpy()
    p = float(best["position_m"])
    name = {"wob": "WOB at the target hookload", "max_wob": "largest WOB",
            "hookload": "hookload", "buckled_length": "buckled length"}[objective]
    unit = "m" if objective == "buckled_length" else "N"
    spread = float(np.nanmax(val) - np.nanmin(val)) if len(val) else 0.0
    scale = max(abs(float(best["objective"])), 1e-9)
    if len(val) < 2:
        return f"only one allowed position ({p:.0f} m from the bit)"
    if spread <= 0.005 * scale:
        return (f"the {name} is flat within {spread:,.0f} {unit} over the allowed positions "
                f"({pos[0]:.0f}–{pos[-1]:.0f} m from the bit): the tool's zone covers the "
                "part of the string that matters wherever it is; the position hardly matters")
    excl = f[~f["feasible"].astype(bool)]

    def bound(side):
        neighbours = excl[(excl["position_m"] < p) if side == "low" else
                          (excl["position_m"] > p)]
        if len(neighbours):
            near = neighbours.loc[(neighbours["position_m"] - p).abs().idxmin()]
            if isinstance(near.get("excluded_by"), str):
                return f"the constraint '{near['excluded_by']}'"
            if isinstance(near.get("reasons"), str) and near["reasons"]:
                return f"a limit ('{near['reasons'].split(': ')[0]}')"
        return "the end of the range"
    better = "higher" if sense == "max" else "lower"
    zone = ""
    if np.isfinite(best.get("zone_top_m", np.nan)):
        zone = (f"; the tool's zone then spans MD {best['zone_top_m']:.0f}–"
                f"{best['zone_bottom_m']:.0f} m")
    if p <= pos[0] + 1e-6:
        return (f"at the lowest allowed position ({p:.0f} m from the bit, set by "
                f"{bound('low')}): the {name} is {better} the nearer the tool is to the bit"
                f"{zone}")
    if p >= pos[-1] - 1e-6:
        return (f"at the highest allowed position ({p:.0f} m from the bit, set by "
                f"{bound('high')}): the {name} is {better} the farther the tool is from the "
                f"bit{zone}")
    near = pos[np.abs(val - float(best["objective"])) <= 0.005 * scale]
    if len(near) > 1:
        return (f"on a plateau: the {name} is within 0.5 % of its best "
                f"({float(best['objective']):,.0f} {unit}) from {near.min():.0f} to "
                f"{near.max():.0f} m from the bit, against {val[0]:,.0f} at {pos[0]:.0f} m "
                f"and {val[-1]:,.0f} at {pos[-1]:.0f} m{zone}; any position on the plateau "
                "does as well")
    return (f"inside the allowed range ({pos[0]:.0f}–{pos[-1]:.0f} m from the bit): the "
            f"{name} is {float(best['objective']):,.0f} {unit} at {p:.0f} m against "
            f"{val[0]:,.0f} at {pos[0]:.0f} m and {val[-1]:,.0f} at {pos[-1]:.0f} m{zone}")


# --- objectives ----------------------------------------------------------------------------


# --- objectives ----------------------------------------------------------------------------

#: Most steps of the frozen-friction Newton of :func:`wob_at_hookload` before it falls
#: back to bracketing.
NEWTON_STEPS = 6


def _frozen_root(search, near, other, target, lo, hi, xtol):
    """The WOB in [lo, hi] at which the frozen-friction T&D (μ̄ through the runs ``near``
    and ``other``, :meth:`aotdrag.analysis.limits._Search.frozen`) has hookload ``target``
    (N); None when it does not cross it there."""
    from scipy.optimize import brentq
    cache = {}

    def f(w):
        key = float(w)
        if key not in cache:
            fr = search.frozen(w, near, other)
            hook = math.nan if fr is None else fr.tnd.hookload
            cache[key] = hook - target if math.isfinite(hook) else -abs(target) - 1e6
        return cache[key]
    w0 = float((near.operation or near.case.operation).wob)
    f0 = f(w0)
    shift = (near.hookload - target) - f0 if math.isfinite(near.hookload) else 0.0

    def g(w):
        return f(w) + shift
    g0 = f0 + shift
    if g0 == 0:
        return w0
    # hookload falls about 1 N per N of WOB: step by the miss, doubling until it crosses
    a, ga, step = w0, g0, max(abs(g0), 10.0 * xtol)
    for _ in range(40):
        b = min(max(a + (step if ga > 0 else -step), lo), hi)
        gb = g(b)
        if (gb <= 0 < ga) or (ga <= 0 < gb):
            x, y = (a, b) if a < b else (b, a)
            return float(brentq(g, x, y, xtol=0.05 * xtol, rtol=1e-12))
        if b in (lo, hi):
            return None
        a, ga, step = b, gb, 2.0 * step
    return None


def wob_at_hookload(case, target, wob_max=None, xtol=WOB_TOL, bit_depth=None, cont=None,
                    guess=None, search=None):
    """WOB (N) at which ``case`` (slide) has hookload ``target`` (N); hookload falls as WOB
    grows. Returns (wob, result at that WOB, number of runs); wob is NaN if even WOB = 0
    gives a hookload below the target, or if ``wob_max`` (default: the buoyed weight of the
    string, 10⁷ N at most) does not bring it down to the target.

    Newton on model runs with the frozen-friction T&D as the model between them: from
    ``guess`` (default the case's WOB), each next WOB is where the T&D with μ̄(x) of the
    latest runs (a secant in WOB) has the target hookload; the WOB is accepted when that
    step is at most ``xtol``/2 (N). Where it fails (no solution, no crossing), bracketing
    and :func:`scipy.optimize.brentq` on hookload(WOB) − target to ``xtol``. The runs go
    through ``cont`` (a :class:`~aotdrag.sweep.Continuation`, warm-started) when given
    (or the runs of ``search``, a :class:`~aotdrag.analysis.limits._Search` of ``case``)."""
    from scipy.optimize import brentq

    s = _Search(case, bit_depth, cont) if search is None else search

    def run(w):
        return s(float(w))

    def h(w):
        hook = run(w).hookload
        # no solution (a locked-up stiff string): as if the hookload had fallen far below
        return hook - target if math.isfinite(hook) else -abs(target) - 1e6

    w0 = float(case.operation.wob)
    if wob_max is None:
        mesh = run(w0 if guess is None else guess).mesh
        wob_max = min(1e7, float(np.sum(mesh.weight * mesh.h)) + abs(target) + 1e5)
    w, prev = float(w0 if guess is None else min(max(guess, 0.0), wob_max)), None
    for _ in range(NEWTON_STEPS):
        r = run(w)
        if not math.isfinite(r.hookload):
            break
        if r.hookload == target:
            return w, r, len(s.cache)
        p = _frozen_root(s, r, prev, target, 0.0, wob_max, xtol)
        if p is None:
            break
        if abs(p - w) <= 0.5 * xtol:
            return w, r, len(s.cache)
        prev, w = r, p
    h0 = h(w0)
    if h0 == 0.0:
        return w0, run(w0), len(s.cache)
    # Hookload changes by about −1 N per N of WOB on a straight string, less with
    # curvature (capstan): a first step of twice the miss brackets the root in most cases.
    if h0 > 0:
        lo, hlo = w0, h0
        hi = w0 + max(2.0 * h0, 1e3)
        while True:
            hi = min(hi, wob_max)
            hhi = h(hi)
            if hhi <= 0:
                break
            if hi >= wob_max:
                return math.nan, run(hi), len(s.cache)
            lo, hlo = hi, hhi
            hi = lo + 2.0 * (hi - w0)
    else:
        hi, hhi = w0, h0
        lo = max(0.0, w0 + 2.0 * h0)
        while True:
            hlo = h(lo)
            if hlo >= 0:
                break
            if lo == 0.0:
                return math.nan, run(0.0), len(s.cache)
            hi, hhi = lo, hlo
            lo = max(0.0, lo - 2.0 * (w0 - lo))
    if hlo == 0:
        return lo, run(lo), len(s.cache)
    if hhi == 0:
        return hi, run(hi), len(s.cache)
    w = brentq(h, lo, hi, xtol=xtol, rtol=1e-10)
    return float(w), run(w), len(s.cache)


def screen_case(case):
    """``case`` with the pre-screen's AOT model (:data:`SCREEN_MODEL`), keeping the options
    it reads (Eq. 11 constants, zone cut, U(x) profile)."""
    keep = {k: v for k, v in (case.aot_options or {}).items()
            if k in ("constants", "cut", "profile")}
    return case.replace(aot_model=SCREEN_MODEL, aot_options=keep)


def criterion_of(case) -> str:
    lim = getattr(case, "limits", None)
    return lim.criterion if lim is not None else "helical"


def _evaluate(case, objective, target, bit_depth, codes=None, cont=None, guess=None,
              xtol=WOB_TOL):
    """(objective value, result, runs, reasons it is infeasible) for one placed case; the
    result is the one feasibility is judged on (for ``max_wob``: the last WOB below the
    limit). The runs go through ``cont`` (warm-started) when given; ``guess``: a first
    WOB for the ``wob`` objective's root (a neighbour's)."""
    criterion = criterion_of(case)
    if objective == "wob":
        w, res, n = wob_at_hookload(case, target, bit_depth=bit_depth, cont=cont, guess=guess,
                                    xtol=xtol)
        if not math.isfinite(w):
            miss = f"the target hookload {target / 1e3:,.1f} kN is not reached at any WOB"
            return w, res, n, [miss]
        return w, res, n, limit_reasons(res, criterion, codes)
    search = _Search(case, bit_depth, cont)
    if objective == "max_wob":
        from .limits import max_wob
        lim = max_wob(case, bit_depth=bit_depth, search=search)
        if lim.wob_N is None or lim.bracket_N is None:
            res = lim.result or search(case.operation.wob)
            return math.nan, res, len(search.cache), [f"max_wob: {lim.message}"]
        res = search(lim.bracket_N[0])
        return lim.wob_N, res, len(search.cache), limit_reasons(res, criterion, codes)
    res = search(case.operation.wob)
    value = res.hookload if objective == "hookload" else res.tnd.buckled_length
    return value, res, 1, limit_reasons(res, criterion, codes)


def check_tolerance(gain: float) -> float:
    """How far (N) a cold re-run's hookload may be from the search's warm-started one:
    twice the coupling's tolerance (:data:`~aotdrag.aot.models.coupling.COUPLED_TOL` of the
    gain, the hookload with minus without the AOT; each run is within one of the fixed
    point), at least 1 N."""
    return max(2.0 * COUPLED_TOL * abs(gain), 1.0)


@dataclass
class Optimum:
    """Result of :func:`optimize_position`: the candidates (``frame``), the ``best`` row (a
    dict; None when no candidate is feasible), the ``objective`` and its ``sense`` ("max" /
    "min"), the value without any AOT (``baseline``) and of the case as given
    (``as_given``); ``best_case`` (the case with the tool at the best position, at the WOB
    of the best row), ``check`` (that case run again: its hookload and WOB), ``screen``
    (the pre-screen, or None), the ``constraints`` in force and the limits the case as
    given breaks (``as_given_reasons``). Drawn by
    :func:`aotdrag.plots.optimize`."""

    frame: pd.DataFrame
    best: dict | None
    objective: str
    sense: str
    baseline: float
    as_given: float
    target_hookload: float | None = None
    runs: int = 0
    extra: dict = field(default_factory=dict)
    why: str = ""
    aot_model: str = ""
    screen: dict | None = None
    constraints: dict = field(default_factory=dict)
    check: dict | None = None
    best_case: object = field(default=None, repr=False)
    as_given_reasons: list = field(default_factory=list)
    #: ``{code, md_m, message}`` of the optimum (``undamped_wave_travel``, issue 20)
    warnings: list = field(default_factory=list)

    def to_dict(self) -> dict:
        """JSON-ready: constraints in force, AOT model and screen, candidates, best, check."""
        from ..io import jsonable
        cols = [c for c in CANDIDATE_COLUMNS if c in self.frame.columns]
        cands = []
        for row in self.frame[cols].to_dict("records"):
            row["reasons"] = [r for r in (row.get("reasons") or "").split(" | ") if r]
            cands.append(row)
        best = None if self.best is None else {k: self.best.get(k) for k in cols
                                               if k != "reasons"}
        return jsonable({
            "objective": self.objective, "sense": self.sense, "aot_model": self.aot_model,
            "screen": self.screen, "constraints": self.constraints,
            "target_hookload_N": self.target_hookload, "as_given": self.as_given,
            "as_given_reasons": self.as_given_reasons,
            "without_aot": self.baseline, "best": best, "check": self.check,
            "why": self.why, "runs": self.runs, "warnings": self.warnings,
            "candidates": cands})


#: Candidate columns of the JSON output (and the first ones of ``Optimum.frame``).
CANDIDATE_COLUMNS = ("position_m", "position2_m", "md_m", "inclination_deg", "force_N",
                     "frequency_Hz", "objective", "gain", "hookload_N", "wob_N",
                     "buckled_length_m", "helical_length_m", "model", "feasible",
                     "excluded_by", "reasons")


def position_range(case, bit_depth=None, tool=None):
    """The distances (m) the tool's middle can take in the string (:func:`free_range`)."""
    return free_range(case, tool, bit_depth)


def default_positions(case, n=41, constraints=None, bit_depth=None, tool=None):
    """The candidate positions of :func:`candidate_positions` (m from the bit)."""
    return candidate_positions(case, n, constraints, tool, bit_depth)


def _fill(row, value, res, model_name, as_given, sense):
    t = res.tnd
    info = [a for a in res.aot if a.active]
    gain = (value - as_given) if sense == "max" else (as_given - value)
    row.update({"objective": value, "gain": gain if math.isfinite(value) else math.nan,
                "hookload_N": t.hookload, "wob_N": t.wob,
                "buckled_length_m": t.buckled_length, "helical_length_m": t.helical_length,
                "compressed_length_m": t.compressed_length, "model": model_name,
                "aot_length_m": info[0].length_m if info else 0.0,
                "regime": info[0].regime if info else None,
                "zone_top_m": info[0].zone_top_m if info else math.nan,
                "zone_bottom_m": info[0].zone_bottom_m if info else math.nan})
    if len(info) > 1:
        row.update({"zone2_top_m": info[1].zone_top_m, "zone2_bottom_m": info[1].zone_bottom_m})


def optimize_position(case, positions=None, objective="wob", hookload=None, progress=None,
                      forces=None, frequencies=None, positions2=None, bit_depth=None,
                      tool=None, constraints: Constraints | None = None, screen=True,
                      rerun=RERUN, n=41, limits=None):
    """Search of the AOT's distance from the bit (m, to the tool's middle) on the string as
    it is (module docstring).

    ``positions``: candidates (m; default ``n`` of :func:`candidate_positions`; each is
    moved onto a place the tool fits). ``objective``: ``"wob"`` (max WOB at hookload
    ``hookload`` N, default the case's own hookload), ``"buckled_length"`` (min),
    ``"hookload"`` (max) or ``"max_wob"`` (max). ``forces`` (N) and ``frequencies`` (Hz):
    optional grids (default: the tool's own). ``positions2``: grid for a second identical
    tool above the first. ``constraints`` (:class:`Constraints`, default the engineer's
    defaults; :meth:`Constraints.none` for none). ``screen`` / ``rerun``: the pre-screen
    with the paper's model and how many of the best are re-run with the case's.
    ``progress(k, total)`` after each run of a candidate. ``limits``: the warning codes
    that make a candidate infeasible (default :func:`limit_codes` of the case's
    criterion; ``()`` to study the objective alone). With the screen, candidates are
    re-run with the case's model best first, ``rerun`` at a time, until the screen rules
    out every other one (:func:`_undecided`): the optimum is the one an exhaustive search
    with the case's model finds, unless the two models differ on a candidate not re-run
    by more than on every one re-run. All runs with the case's model go through one
    Continuation (each WOB of a candidate warm-started from the candidate's last; another
    candidate's start cost more than a cold one, :class:`.limits._Nearby`); the best is run
    once more cold (``check``: the same hookload
    within :func:`check_tolerance`).

    Returns :class:`Optimum`; ``frame`` has the :data:`CANDIDATE_COLUMNS` and
    compressed_length_m, aot_length_m, regime, zone_top_m, zone_bottom_m,
    screen_objective (with the screen).
    """
    if objective not in OBJECTIVES:
        raise InputError(f"unknown objective {objective!r}; use one of "
                         f"{', '.join(OBJECTIVES)}", "objective")
    sense = OBJECTIVES[objective]
    if case.operation.mode != "slide" and objective == "wob":
        raise InputError("the WOB objective is for slide drilling (operation.mode: slide)",
                         "operation.mode")
    k = aot_index(case, tool)
    constraints = Constraints() if constraints is None else constraints
    limits = limit_codes(criterion_of(case)) if limits is None else set(limits)
    spec = case.string.components[k].aot
    depth = case.operation.bit_depth if bit_depth is None else float(bit_depth)
    if positions is None:
        positions = candidate_positions(case, n, constraints, k, bit_depth)
    else:
        length = case.string.components[k].length
        free = remove_tool(case.string, k)
        positions = np.array(sorted({round(fit_position(free, float(p), length), 9)
                                     for p in np.asarray(positions, dtype=float)}))
    forces = [spec.force] if forces is None else [float(f) for f in forces]
    frequencies = [spec.frequency] if frequencies is None else [float(f) for f in frequencies]
    if any(f < 0 for f in forces) or any(f <= 0 for f in frequencies):
        raise InputError("forces must be >= 0 and frequencies > 0", "forces")
    lo, hi = free_range(case, k, bit_depth)
    runs = 0
    # one Continuation for every run with the case's model: each candidate warm-started
    # from the nearest one solved (position, force, frequency), its WOB root from there
    step = float(np.median(np.diff(positions))) if len(positions) > 1 else 100.0
    cont = _Nearby(case, (max(step, 1e-3),) * (2 if positions2 is not None else 1)
                       + (max(spec.force, 1.0), max(spec.frequency, 1e-3)))
    own = tool_position(case.string, k)
    cont.at = ((own, own + case.string.components[k].length) if positions2 is not None
               else (own,)) + (spec.force, spec.frequency)
    given_search = _Search(case, bit_depth, cont)
    given = given_search(case.operation.wob)
    target = None
    if objective == "wob":
        target = float(given.hookload if hookload is None else hookload)
        as_given, _, n_a = wob_at_hookload(case, target, bit_depth=bit_depth,
                                           search=given_search)
        baseline, _, n_b = wob_at_hookload(case.without_aots(), target, bit_depth=bit_depth)
        runs += n_a + n_b
        given_why = limit_reasons(given, criterion_of(case), limits)
    else:
        as_given, _, n_a, given_why = _evaluate(case, objective, None, bit_depth, limits,
                                                cont=cont)
        baseline, _, n_b, _ = _evaluate(case.without_aots(), objective, None, bit_depth)
        runs += n_a + n_b + 1

    use_screen = bool(screen) and case.aot_model != SCREEN_MODEL and case.has_active_aot
    two = positions2 is not None
    combos = ([(p1, p2) for p1 in positions for p2 in np.asarray(positions2, dtype=float)
               if p2 >= p1 + case.string.components[k].length - 1e-9] if two
              else [(p,) for p in positions])
    grid = list(itertools.product(combos, forces, frequencies))
    rows, placed = [], []
    for pos, force, freq in grid:
        row = {"position_m": pos[0]}
        if two:
            row["position2_m"] = pos[1]
        row.update({"md_m": depth - pos[0],
                    "inclination_deg": math.degrees(inclination(case, depth - pos[0])),
                    "force_N": force, "frequency_Hz": freq})
        why = []
        for j, x in enumerate(pos):
            tag = "" if j == 0 else f"tool {j + 1}: "
            if not lo - 1e-6 <= x <= hi + 1e-6:
                why.append(f"{tag}outside the string ({lo:.1f}–{hi:.1f} m from the bit)")
            why += [tag + r for r in excluded_by(case, x, constraints, bit_depth, k)]
        c = None
        if not why:
            try:
                c = place(case, pos, k, force, freq, bit_depth)
            except InputError as exc:
                why.append(exc.message if hasattr(exc, "message") else str(exc))
        row["excluded_by"] = "; ".join(why) if why else None
        row["objective"], row["reasons"], row["feasible"] = math.nan, " | ".join(why), False
        rows.append(row)
        placed.append(c)
    todo = [i for i, c in enumerate(placed) if c is not None]
    total = len(todo) + (min(rerun, len(todo)) if use_screen else 0)
    done = 0

    def evaluate(i, case_model):
        nonlocal runs, done, total
        full = case_model or not use_screen
        c = placed[i] if full else screen_case(placed[i])
        pos, force, freq = grid[i]
        cont.at = tuple(pos) + (force, freq)
        start = as_given if objective == "wob" and math.isfinite(as_given) else None
        if full and use_screen and math.isfinite(rows[i].get("screen_objective", math.nan)):
            # a re-run starts at the screen's root, moved by the mean difference seen
            seen = [rows[j]["objective"] - rows[j]["screen_objective"] for j in results
                    if math.isfinite(rows[j]["objective"])]
            guess = rows[i]["screen_objective"] + (float(np.mean(seen)) if seen else 0.0)
        else:
            guess = cont.nearest_wob(start) if full else screen_wob[0] or start
        value, res, n_run, why = _evaluate(
            c, objective, target, bit_depth, limits, cont=cont if full else None,
            guess=guess, xtol=WOB_TOL if full else SCREEN_XTOL)
        runs += n_run
        row = rows[i]
        margin = checks_margin(res, criterion_of(case)) if math.isfinite(value) else math.nan
        if not full:
            row["screen_objective"], row["_screen_margin"] = value, margin
            if objective == "wob" and math.isfinite(value):
                screen_wob[0] = value
        _fill(row, value, res, case.aot_model if full else SCREEN_MODEL, as_given, sense)
        row["reasons"] = " | ".join(why)
        row["feasible"] = bool(not why and math.isfinite(value))
        row["_wob"] = float(res.tnd.wob) if math.isfinite(value) else math.nan
        if full:
            row["_margin"] = margin
            results[i] = res
        done += 1
        if progress is not None:
            progress(done, total)

    results: dict = {}
    screen_wob = [None]     # the last screened root: the next candidate's first WOB
    for i in todo:
        evaluate(i, case_model=not use_screen)
    corrections = None
    if use_screen:
        # the screen's feasible candidates by their objective, then the others (a limit
        # the screen's model breaks may hold with the case's): re-run in batches, best
        # first, until the screen rules out every candidate not re-run (_undecided)
        def order(ids):
            return sorted(ids, key=lambda i: (not rows[i]["feasible"],
                                              -OBJ_SIGN[sense] * rows[i]["screen_objective"]
                                              if math.isfinite(rows[i]["screen_objective"])
                                              else math.inf))
        tol_v = WOB_TOL if objective in ("wob", "max_wob") else 0.0
        pending = order(todo)
        while pending:
            batch = pending[:max(int(rerun), 1)]
            if done >= total:
                total += len(batch)
            for i in batch:
                evaluate(i, case_model=True)
            left, corrections = _undecided(rows, todo, results, sense, tol_v)
            pending = order(left)
    final = [i for i in todo if rows[i]["feasible"] and i in results]
    frame = pd.DataFrame(rows)
    for col in CANDIDATE_COLUMNS:
        if col not in frame.columns:
            frame[col] = math.nan
    best, best_case, check, warns = None, None, None, []
    if final:
        pick = (max if sense == "max" else min)(
            final, key=lambda i: (rows[i]["objective"],
                                  rows[i]["hookload_N"] if sense == "min" else 0.0))
        if sense == "min":   # ties broken by the larger hookload
            m = rows[pick]["objective"]
            tied = [i for i in final if rows[i]["objective"] <= m + 1e-9]
            pick = max(tied, key=lambda i: rows[i]["hookload_N"])
        best = frame.iloc[pick].to_dict()
        best_case = placed[pick].replace(operation={"wob": rows[pick]["_wob"]})
        # cold, outside the search's Continuation: the same answer from a single run
        res = model.run(best_case, bit_depth=bit_depth)
        runs += 1
        tol_h = check_tolerance(res.hookload - res.base.hookload)
        check = {"hookload_N": res.hookload, "wob_N": res.wob, "tolerance_N": tol_h,
                 "matches": bool(abs(res.hookload - best["hookload_N"]) <= tol_h
                                 and abs(res.wob - best["wob_N"]) <= tol_h),
                 "warnings": [w.code for w in res.warnings]}
        from ..dynamics import damping as dmp  # issue 20: rests on undamped wave travel?

        def damped_gain(c=best_case):
            d = dmp.recommended(c.mud, c.fluid_density, c.rig and c.rig.lines)
            r = model.run(c.replace(aot_options={**c.aot_options, "damping": d}),
                          bit_depth=bit_depth)
            return r.hookload - r.base.hookload
        wave = dmp.wave_travel_warning(best_case.damping, res.aot, float(res.mesh.md[0]),
                                       res.hookload - res.base.hookload, damped_gain)
        if wave is not None:
            warns.append({"code": wave[0], "md_m": wave[1], "message": wave[2]})
    frame = frame.drop(columns=["_wob"], errors="ignore")
    if best is not None:
        best.pop("_wob", None)
    why = ("no feasible candidate" if best is None else
           explain(frame, best, objective, sense) if not two else "two tools: see the map")
    scr = None
    if use_screen:
        m = len(results)
        scr = {"model": SCREEN_MODEL, "rerun_model": case.aot_model, "rerun": m,
               "corrections": corrections,
               "text": f"all {len(todo)} allowed candidates run with the paper's averaged "
                       f"model (Eq. 5-11) as a pre-screen; {m} re-run with the case's "
                       f"{case.aot_model} model, best first, until no other could beat the "
                       "best re-run or pass the limits by the largest difference seen "
                       "between the two models; the best chosen among those re-run"}
    return Optimum(frame, best, objective, sense, float(baseline), float(as_given), target,
                   runs, {"range_m": (lo, hi), "tool_length_m":
                          case.string.components[k].length}, why, case.aot_model, scr,
                   {**constraints.in_force(case, k), "limits": sorted(limits)}, check,
                   best_case, given_why, warns)



def checks_margin(res, criterion):
    """The buckling margin (N, ≥ 0: met) of a run's T&D for ``criterion`` (helical, or
    sinusoidal for that criterion)."""
    from ..tnd import checks
    return checks.buckling_margin(res.tnd, "sinusoidal" if criterion == "sinusoidal"
                                  else "helical")[0]


def _undecided(rows, todo, results, sense, tol):
    """The screened candidates the screen cannot rule out: not run with the case's model,
    and either the screen's value, corrected by the largest difference seen between the
    two models on the candidates run with both (plus ``tol``), could beat the best run, or
    the screen's buckling margin, corrected the same way, is not surely past the limit.
    Also (dict) the corrections."""
    d_v = [rows[i]["objective"] - rows[i]["screen_objective"] for i in results
           if math.isfinite(rows[i]["objective"]) and math.isfinite(rows[i]["screen_objective"])]
    d_b = [rows[i]["_margin"] - rows[i]["_screen_margin"] for i in results
           if math.isfinite(rows[i]["_margin"]) and math.isfinite(rows[i]["_screen_margin"])]
    up = (max(d_v) if sense == "max" else -min(d_v)) if d_v else math.inf
    lowest_b = min(d_b) if d_b else -math.inf
    ok = [rows[i]["objective"] for i in results if rows[i]["feasible"]]
    best = (max if sense == "max" else min)(ok) if ok else None
    sign = 1.0 if sense == "max" else -1.0
    out = []
    for i in todo:
        if i in results:
            continue
        v, b = rows[i]["screen_objective"], rows[i]["_screen_margin"]
        if not (math.isfinite(v) and math.isfinite(b)):
            out.append(i)
            continue
        broken = b + lowest_b - tol >= 0
        worse = best is not None and sign * (v - best) + up + tol < 0
        if not (broken or worse):
            out.append(i)
    return out, {"objective_N": up, "margin_N": lowest_b}
