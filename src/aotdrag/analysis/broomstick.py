"""Hookload and surface torque against bit depth: the "broomstick" chart."""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd

from .. import drillstring
from ..errors import InputError
from ..model import static_tnd, with_friction_factor
from ..tnd import stiff

BROOMSTICK_MODES = ("trip_in", "trip_out", "rotate_off_bottom")
#: With the slide curve (on bottom at the case's WOB and ROP).
WITH_SLIDE = BROOMSTICK_MODES + ("slide",)
COLUMNS = ["bit_depth_m", "mode", "friction_factor", "aot", "pumps", "hookload_N",
           "surface_torque_N_m", "wob_N", "lockup", "not_converged", "warnings", "aot_solve"]
#: The default ``aot_sweep`` of a broomstick: the reduced sweep (docs/sweep.md: within its
#: tolerance of the exact one at every point of the issue-24 lateral, a fraction of the
#: solves).
AOT_SWEEP = "reduced"


def broomstick(case, depths, modes=BROOMSTICK_MODES, friction_factors=(None,), progress=None,
               aot=False, slide_wob=None, workers=None, scheduler=None, aot_sweep=AOT_SWEEP,
               reduction=None):
    """Hookload and surface torque versus bit depth ("broomstick" chart).

    For each friction factor (a multiplier of every section's friction; None = as given)
    and mode, the string is placed at each bit depth (``depths``, m) off bottom, or on
    bottom for ``slide`` (in ``modes``; at ``slide_wob`` N, default the case's WOB, and
    the case's ROP). With ``aot`` and an active AOT in the case, every mode is also run
    with the AOTs on where the pumps run (rows with ``aot`` True, through the one sweep
    path :func:`aotdrag.sweep.sweep`: continuation from the neighbour, every core or the
    Dask cluster ``scheduler``, ``workers`` processes). ``pumps`` is that mode's
    (:attr:`~aotdrag.tnd.operations.Operation.pumps_on`: off on trips unless the case says
    so): with the pumps off an AOT does nothing, so a trip has no AOT rows by default.
    ``aot_sweep``: ``reduced`` (default) solves the AOT model along each curve where the
    error estimate of :mod:`aotdrag.sweep_reduced` asks for it and predicts the depths
    between within ``reduction`` (a :class:`~aotdrag.sweep_reduced.Reduction`, default
    its :data:`~aotdrag.sweep_reduced.REDUCTION`); ``exact`` solves every AOT row.
    ``aot_solve`` says of each AOT row which it was (``solved``, ``interpolated``; empty
    on the rows without the AOTs).

    ``lockup`` marks the points where the string locks up: the rig would have to push
    (top tension < 0: the hookload shown is what the model says, not what happens) or the
    stiff string has no solution (hookload NaN). ``not_converged`` marks a solve that did
    not settle (the numbers are its last iterate): never a lock-up. ``warnings``: the codes
    of the point's warnings joined by ``;`` (the off-bottom rows without AOT: ``lockup``
    only; the buckling checks are not run there).

    Each depth has the mesh :func:`aotdrag.run` builds (nodes at the survey stations and
    casing shoes), so a row without AOT is :func:`aotdrag.run`'s hookload, torque and WOB
    at that depth and mode (no buckling check: a broomstick needs hookload and torque).

    Returns a pandas DataFrame with columns bit_depth_m, mode, friction_factor, aot,
    pumps, hookload_N, surface_torque_N_m, wob_N (NaN where the stiff string locks up),
    lockup, not_converged, warnings, aot_solve. ``progress(k, total)`` is called as points
    finish.
    """
    depths = np.asarray(depths, dtype=float)
    points = _aot_points(case, depths, modes, friction_factors, slide_wob) \
        if aot and case.has_active_aot else []
    n_base = len(depths) * len(friction_factors)
    total = n_base + len(points)

    def base_progress(k, _):
        if progress is not None:
            progress(k, total)
    frame = _without_aot(case, depths, modes, friction_factors, base_progress, slide_wob)
    if not points:
        return frame

    def aot_progress(k, _):
        if progress is not None:
            progress(n_base + k, total)
    return pd.concat([frame, _with_aot(case, points, aot_progress, workers, scheduler,
                                       aot_sweep, reduction)], ignore_index=True)


def flags(frame) -> list[dict]:
    """Per curve (mode, friction factor, AOT) with flagged points: ``flag`` (``lockup``: the
    string needs a push or has no static solution; ``not_converged``: a solve did not
    settle, its numbers are the last iterate's), the number of points and their bit depths
    (m, increasing). Lock-up first; the two are never merged."""
    out = []
    for flag in ("lockup", "not_converged"):
        if flag not in frame.columns:
            continue
        hit = frame[frame[flag].astype(bool)]
        for (mode, factor, on), g in hit.groupby(["mode", "friction_factor", "aot"]):
            out.append({"flag": flag, "mode": mode, "friction_factor": float(factor),
                        "aot": bool(on), "count": len(g),
                        "depths_m": sorted(float(d) for d in g["bit_depth_m"])})
    return out


def _on_off(op) -> str:
    return "on" if op.pumps_on else "off"


def _op(case, mode, depth, slide_wob):
    """The operation of one broomstick point: off bottom, or sliding at ``slide_wob``."""
    on = mode == "slide"
    wob = (case.operation.wob if slide_wob is None else float(slide_wob)) if on else 0.0
    return dataclasses.replace(case.operation, mode=mode, bit_depth=float(depth), wob=wob,
                               rop=case.operation.rop if on else 0.0, bit_torque=0.0,
                               rpm=case.operation.rpm if mode == "rotate_off_bottom" else 0.0)


def _aot_points(case, depths, modes, friction_factors, slide_wob):
    """The sweep points of the rows with the AOTs: every depth, factor and mode in which the
    pumps run."""
    from ..sweep import SweepPoint
    return [SweepPoint(op, ff) for ff in friction_factors for d in depths for m in modes
            if (op := _op(case, m, d, slide_wob)).pumps_on]


def _with_aot(case, points, progress, workers, scheduler, aot_sweep, reduction):
    """Rows with the AOTs on: :func:`aotdrag.sweep.sweep` over ``points``."""
    from ..sweep import sweep
    rows = sweep(case, points, workers=workers, scheduler=scheduler, progress=progress,
                 aot_sweep=aot_sweep, reduction=reduction)
    return pd.DataFrame(rows)[COLUMNS]


def _without_aot(case, depths, modes, friction_factors, progress, slide_wob):
    """Rows without the AOTs: :func:`aotdrag.model.static_tnd` on each depth's mesh."""
    depths = np.asarray(depths, dtype=float)
    if depths.size == 0:
        raise InputError("no bit depths to sweep", "broomstick")
    ops = {d: {m: _op(case, m, d, slide_wob) for m in modes} for d in depths}
    cases = [case if ff is None else case.replace(wellbore=case.wellbore.with_friction(ff))
             for ff in friction_factors]
    rows = {}
    total = len(depths) * len(friction_factors)
    done = 0
    # Every depth gets the mesh `run` builds (nodes at survey stations and casing shoes):
    # a grid shared in distance from the bit steps over stations, and the angle between
    # its end tangents is less than the doglegs between them (the survey's tortuosity).
    # It is placed once per depth; each friction factor scales its friction (the same
    # mesh bit for bit as placing the string in the scaled hole).
    for j, d in enumerate(depths):
        mesh0 = drillstring.build_mesh(case.survey, case.wellbore, case.string, float(d),
                                       case.element_length, case.fluid_density)
        for i, (ff, c) in enumerate(zip(friction_factors, cases)):
            mesh = with_friction_factor(mesh0, ff)
            out = rows[(i, j)] = []
            for m in modes:
                op = ops[d][m]
                row = (float(d), m, 1.0 if ff is None else float(ff), False, _on_off(op))
                try:
                    r = static_tnd(c, mesh, op)
                except stiff.LockupError:
                    # Locked up at this depth: no hookload exists; keep the sweep going.
                    out.append(row + (np.nan, np.nan, np.nan, True, False, "lockup", ""))
                    continue
                except stiff.ConvergenceError:
                    # no converged solution: not a lock-up, and said so
                    out.append(row + (np.nan, np.nan, np.nan, False, True, "not_converged",
                                      ""))
                    continue
                lock = bool(r.tension[0] < 0)
                out.append(row + (r.hookload, r.surface_torque, r.wob, lock, False,
                                  "lockup" if lock else "", ""))
            done += 1
            if progress is not None:
                progress(done, total)
    ordered = [row for i in range(len(friction_factors)) for j in range(len(depths))
               for row in rows[(i, j)]]
    return pd.DataFrame(ordered, columns=COLUMNS)
