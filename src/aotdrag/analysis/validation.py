"""The averaged AOT model (paper, Eq. 5-11, :func:`aotdrag.run`) against the axial dynamics
(Eq. 3, :func:`aotdrag.dynamics.simulate`) on a case: hookload, WOB, tension profiles,
run times.

This module orchestrates (it calls :mod:`aotdrag.model`), so it sits beside ``model.py``
and outside the physics packages: the physics import graph stays one-directional.

Three hookload gains are compared (gain = hookload with AOT minus without, N):

* ``averaged``: :func:`aotdrag.run` as the user gets it (the T&D re-run with mu_bar(x);
  the contact force of that T&D responds to the new tension).
* ``dynamic``: the static no-AOT hookload plus the time-averaged tension change at the top
  of the dynamic run, with f_n frozen at its no-AOT value (Eq. 2).  The fair partner of
  this number is ``averaged_first_order`` = sum (mu_0 - mu_bar) f_n,0 h, the same
  frozen-f_n integral for the averaged mu_bar.
* ``dynamic_tnd``: the T&D re-run with the time-averaged friction coefficient measured in
  the dynamic run (mu_effective): the fair partner of ``averaged``.
* ``dynamic_coupled``: the mean-field fixed point: the dynamics re-run with the contact
  force of that T&D, and so on (2 iterations suffice on the case study).

Rotating operations (``drill_rotating``, ``rotate_off_bottom``) are compared the same way:
the dynamics rotate (the contact always slides, friction vector against the total slip) and
the coupling replaces the axial coefficient only; the T&D keeps the static tangential one,
so the torque of the dynamic rows is the static torque.

See ``docs/dynamics-string.md`` for the case-study numbers and their explanation.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import partial

import numpy as np

from ..aot.models.coupling import COUPLED_ITERATIONS, COUPLED_TOL, CouplingSettings, fixed_point
from ..errors import InputError

__all__ = ["DepthComparison", "DepthRow", "averaged_rule", "averaged_vs_dynamic", "compare_depth",
           "tension_profiles"]


@dataclass(frozen=True)
class DepthRow(Mapping):
    """One bit depth of :func:`averaged_vs_dynamic` (N, m, s; the columns are described
    there), typed; ``variants`` holds the what-if columns ``gain_<name>_N`` ... A read-only
    mapping of its :meth:`to_dict` too (``row["gain_dynamic_N"]``), so a table takes it as a
    row."""

    bit_depth_m: float
    hookload_static_N: float
    hookload_averaged_N: float
    hookload_dynamic_N: float
    hookload_dynamic_tnd_N: float
    gain_averaged_N: float
    gain_dynamic_N: float
    gain_averaged_first_order_N: float
    gain_dynamic_tnd_N: float
    diff_N: float
    diff_pct: float
    diff_first_order_pct: float
    diff_tnd_N: float
    diff_tnd_pct: float
    hookload_dynamic_coupled_N: float
    gain_dynamic_coupled_N: float
    diff_coupled_pct: float
    coupled_iterations: int
    wob_static_N: float
    wob_averaged_N: float
    wob_dynamic_N: float
    L_analytic_m: float
    L_dynamic_m: float
    u_max_analytic_m: float
    u_max_dynamic_m: float
    zone_at_boundary: str
    periods: int
    converged: bool
    n_elements_dynamic: int
    time_averaged_s: float
    time_dynamic_s: float
    time_ratio: float
    time_dynamic_coupled_s: float
    variants: Mapping = field(default_factory=dict)

    def to_dict(self) -> dict:
        out = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)
               if f.name != "variants"}
        out.update(self.variants)
        return out

    def __getitem__(self, key):
        return self.to_dict()[key]

    def __iter__(self):
        return iter(self.to_dict())

    def __len__(self) -> int:
        return len(self.to_dict())


@dataclass
class DepthComparison:
    """Everything compared at one bit depth: the averaged :class:`~aotdrag.model.Result`,
    the :class:`~aotdrag.dynamics.string.StringDynamics` run, the T&D re-run with the
    dynamic mu_effective (``dynamic_tnd``), the row of :func:`averaged_vs_dynamic` (with
    the wall times, s), the what-if ``variants`` ``{name: (TndResult, [(L, u_max)])}`` and
    the T&D of the coupled fixed point (``dynamic_coupled``, None without coupling)."""

    case: object
    bit_depth: float
    averaged: object
    dynamic: object
    dynamic_tnd: object
    row: DepthRow
    variants: dict = field(default_factory=dict)
    dynamic_coupled: object = None


def _operation(case, bit_depth):
    op = case.operation
    if bit_depth is not None:
        op = dataclasses.replace(op, bit_depth=float(bit_depth))
    return op


def _timed_run(case, bit_depth, repeats=3):
    """model.run timed on a warm cache (mesh built and kernels loaded): best of repeats."""
    from .. import model
    res = model.run(case, bit_depth=bit_depth)
    best = math.inf
    for _ in range(repeats):
        t = time.perf_counter()
        model.run(case, bit_depth=bit_depth)
        best = min(best, time.perf_counter() - t)
    return res, best


def _pipe_section(mesh, node, omega):
    """Axial section the tool's waves travel in: harmonic-mean EA and mean mass per
    length over one wavelength 2 pi sqrt(EA/m)/omega centred on the tool (m), as
    (E, rho, A) with E/rho = EA/m and E A = EA."""
    md = mesh.md[node]
    c = float(np.median(np.sqrt(mesh.ea / mesh.mass)))
    half = math.pi * c / omega
    sel = (mesh.md_e > md - half) & (mesh.md_e < md + half)
    if not np.any(sel):
        sel = np.ones(mesh.n, bool)
    h = mesh.h[sel]
    ea = h.sum() / np.sum(h / mesh.ea[sel])
    mass = np.sum(mesh.mass[sel] * h) / h.sum()
    area = np.sum(mesh.area[sel] * h) / h.sum()
    return ea / area, mass / area, area


def averaged_rule(case, bit_depth=None, cut="balance", power=1.0, section="wave",
                  constants=None):
    """Hookload of the averaged model with a modified rule (a what-if; model.py unchanged).

    Re-implements :func:`aotdrag.model.aot_friction` for non-rotating operations with
    three knobs: ``cut`` ("truncate" | "balance", :func:`aotdrag.aot.influence_on_string`),
    ``power`` p of the amplitude profile U = u_max (1 - 2|x|/L)^p (p = 1 is Eq. 6) and
    ``section``: "wave" (:func:`aotdrag.aot.models.common.wave_section`, as the paper's
    model), "tool" (E, rho, A
    of the tool's element) or "pipe" (the drill pipe the waves travel in:
    :func:`_pipe_section`).  With the defaults it is ``aotdrag.run``.  Returns (TndResult
    with AOT, list of (L, u_max) per tool).
    """
    from .. import aot, friction, model
    from ..aot.models.common import wave_section
    op = _operation(case, bit_depth)
    if op.rotary_speed > 0:
        raise InputError("averaged_rule covers non-rotating operations only", "operation.mode")
    mesh = model.mesh_of(case, op.bit_depth)
    base = model.static_tnd(case, mesh, op)
    mu0, _ = model.base_friction(mesh, op)
    md_e = mesh.md_e
    amp_sq = np.zeros_like(md_e)
    zones, tool_zones = [], []
    for a in [t for t in mesh.aots if t.active and t.force > 0]:
        e = int(np.clip(np.searchsorted(mesh.md, a.md, side="right") - 1, 0, mesh.n - 1))
        if section == "wave":
            E, rho, A = wave_section(mesh, a.md, a.omega)
        elif section == "tool":
            E, rho, A = mesh.youngs[e], mesh.density[e], mesh.area[e]
        elif section == "pipe":
            E, rho, A = _pipe_section(mesh, a.node, a.omega)
        else:
            raise InputError(f"section must be 'wave', 'tool' or 'pipe', got {section!r}",
                             "section")
        inf = aot.influence_on_string(mesh.md, base.contact_force, mesh.mu_s, a.md, a.force,
                                      a.omega, E, rho, A, constants=constants, cut=cut)
        xi = np.abs(md_e - a.md) * 2.0 / inf.length if np.isfinite(inf.length) else \
            np.zeros_like(md_e)
        shape = np.clip(1.0 - xi, 0.0, 1.0) ** float(power)
        amp_sq += (a.omega * inf.u_max * shape) ** 2
        zones.append((float(inf.length), float(inf.u_max)))
        tool_zones.append(aot.ToolZone(a.md, float(inf.length), float(inf.u_max), a.omega))
    if float(power) == 1.0:          # Eq. 6: the element integral, as model.run
        mu = aot.mu_bar_elements(mesh.md, op.axial_speed, mesh.mu_s, mesh.mu_d, mesh.v0,
                                 tool_zones, "linear", outside=mu0)
    else:                            # another profile: Eq. 5 at the element mid-points
        amp = np.sqrt(amp_sq)
        mu = np.asarray(friction.averaged(op.axial_speed, amp, mesh.mu_s, mesh.mu_d,
                                          mesh.v0), dtype=float)
        if op.axial_speed == 0:
            mu = np.where(amp > 0, mu, mu0)
    return model.static_tnd(case, mesh, op, mu_axial=mu), zones


def dynamics_solver(max_periods: int | None = None):
    """The :class:`~aotdrag.dynamics.BarSolver` of a case's string
    (:data:`~aotdrag.dynamics.string.STRING_SOLVER`) with at most ``max_periods`` windows
    (None: its own), for :func:`compare_depth` from a command's or a page's setting."""
    from ..dynamics.string import STRING_SOLVER
    if max_periods is None:
        return STRING_SOLVER
    return dataclasses.replace(STRING_SOLVER, periodic=dataclasses.replace(
        STRING_SOLVER.periodic, max_periods=int(max_periods)))


def _dynamics_pass(mesh, op, mu_reference, simulate_kw, contact_force, _warm_start):
    """One pass of the coupling: the axial dynamics at ``contact_force`` (N/m);
    ``simulate_kw``: element_length, solver, progress of :func:`aotdrag.dynamics.simulate`."""
    from ..dynamics.string import simulate
    return simulate(mesh, contact_force, op, mu_reference=mu_reference, **simulate_kw)


def _tnd_with_dynamics(case, mesh, op, mu_reference, dyn):
    """The T&D with the dynamics' time-averaged axial coefficient (and no note)."""
    from .. import model
    return model.static_tnd(case, mesh, op,
                            mu_axial=mu_reference - dyn.mu_effective_at(mesh.md_e)), None


def compare_depth(case, bit_depth=None, element_length=None, variants=None, progress=None,
                  coupled_iterations=COUPLED_ITERATIONS, coupled_tol=COUPLED_TOL,
                  solver=None) -> DepthComparison:
    """Averaged model and dynamics at one bit depth (default: the case's).

    ``variants``: optional ``{name: dict(cut=..., power=..., section=...)}`` of
    :func:`averaged_rule` what-ifs whose gains are added to the row.
    ``coupled_iterations``: at most this many extra dynamic runs of the mean-field
    coupling (0: none): the dynamics are re-run with the contact force of the T&D with the
    dynamic mu_effective, until the hookload changes by less than ``coupled_tol`` of the
    gain (the one coupling loop, :func:`aotdrag.aot.models.coupling.fixed_point`, as
    :func:`aotdrag.run` couples its AOT model).  ``solver``: the
    :class:`~aotdrag.dynamics.BarSolver` of :func:`aotdrag.dynamics.simulate` (default its
    :data:`~aotdrag.dynamics.string.STRING_SOLVER`).
    """
    from .. import model
    if not case.has_active_aot:
        raise InputError("the case has no active AOT with a force > 0", "string")
    op = _operation(case, bit_depth)
    avg, t_avg = _timed_run(case, op.bit_depth)
    if avg.with_aot is None:
        raise InputError("no active AOT on the string at this bit depth", "string")
    mesh = avg.mesh
    t0 = time.perf_counter()
    base = model.static_tnd(case, mesh, op)
    t_base = time.perf_counter() - t0
    # mean-field coupling: f_n responds to the time-averaged tension (the averaged model's
    # T&D does this for mu_bar); the reference coefficient stays the hole's law at the slip
    fixed = fixed_point(
        partial(_dynamics_pass, mesh, op, base.mu_axial,
                {"element_length": element_length, "progress": progress,
                 "solver": solver or dynamics_solver(), "damping": case.damping}),
        partial(_tnd_with_dynamics, case, mesh, op, base.mu_axial), base.contact_force,
        base.hookload, CouplingSettings(int(coupled_iterations), coupled_tol))
    dyn, dyn_tnd = fixed.passes[0], fixed.solved[0]
    t_dyn = t_base + dyn.wall_time
    coupled, n_coupled = fixed.tnd, len(fixed.passes) - 1
    t_coupled = t_dyn + sum(d.wall_time for d in fixed.passes[1:])

    h0 = base.hookload
    gain_avg = avg.with_aot.hookload - h0
    gain_dyn = dyn.hookload_change
    gain_dyn_tnd = dyn_tnd.hookload - h0
    gain_cpl = coupled.hookload - h0
    first = float(np.sum((base.mu_axial - avg.with_aot.mu_axial) * base.contact_force
                         * mesh.h))
    active = [a for a in avg.aot if a.active]
    t1 = dyn.tools[0] if dyn.tools else None

    def pct(a, b):
        return 100.0 * (a - b) / b if b != 0 else math.nan

    row = {
        "bit_depth_m": float(op.bit_depth),
        "hookload_static_N": h0,
        "hookload_averaged_N": avg.with_aot.hookload,
        "hookload_dynamic_N": h0 + gain_dyn,
        "hookload_dynamic_tnd_N": dyn_tnd.hookload,
        "gain_averaged_N": gain_avg,
        "gain_dynamic_N": gain_dyn,
        "gain_averaged_first_order_N": first,
        "gain_dynamic_tnd_N": gain_dyn_tnd,
        "diff_N": gain_avg - gain_dyn,
        "diff_pct": pct(gain_avg, gain_dyn),
        "diff_first_order_pct": pct(first, gain_dyn),
        "diff_tnd_N": gain_avg - gain_dyn_tnd,
        "diff_tnd_pct": pct(gain_avg, gain_dyn_tnd),
        "hookload_dynamic_coupled_N": coupled.hookload,
        "gain_dynamic_coupled_N": gain_cpl,
        "diff_coupled_pct": pct(gain_avg, gain_cpl),
        "coupled_iterations": n_coupled,
        "wob_static_N": base.wob,
        "wob_averaged_N": avg.with_aot.wob,
        "wob_dynamic_N": base.wob + dyn.wob_change,
        "L_analytic_m": active[0].length_m if active else math.nan,
        "L_dynamic_m": t1.length_m if t1 else math.nan,
        "u_max_analytic_m": active[0].u_max_m if active else math.nan,
        "u_max_dynamic_m": t1.u_max_m if t1 else math.nan,
        "zone_at_boundary": str(t1.at_boundary) if t1 else "",
        "periods": dyn.periods,
        "converged": dyn.converged,
        "n_elements_dynamic": len(dyn.h),
        "time_averaged_s": t_avg,
        "time_dynamic_s": t_dyn,
        "time_ratio": t_dyn / t_avg if t_avg > 0 else math.inf,
        "time_dynamic_coupled_s": t_coupled,
    }
    results, extra = {}, {}
    for name, opts in (variants or {}).items():
        tnd, zones = averaged_rule(case, op.bit_depth, **opts)
        g = tnd.hookload - h0
        g1 = float(np.sum((base.mu_axial - tnd.mu_axial) * base.contact_force * mesh.h))
        extra[f"gain_{name}_N"] = g
        extra[f"gain_{name}_first_order_N"] = g1
        extra[f"diff_{name}_first_order_pct"] = pct(g1, gain_dyn)
        extra[f"diff_{name}_tnd_pct"] = pct(g, gain_dyn_tnd)
        extra[f"diff_{name}_coupled_pct"] = pct(g, gain_cpl)
        results[name] = (tnd, zones)
    return DepthComparison(case, float(op.bit_depth), avg, dyn, dyn_tnd,
                           DepthRow(**row, variants=extra), results, coupled)


def averaged_vs_dynamic(case, bit_depths=None, element_length=None, progress=None,
                        variants=None, coupled_iterations=COUPLED_ITERATIONS, solver=None):
    """Averaged model vs axial dynamics per bit depth: a pandas DataFrame.

    Parameters
    ----------
    case : :class:`aotdrag.case.Case` with an active AOT (any operation; with rotation the
        dynamics use the rotating kernel, see :func:`aotdrag.dynamics.simulate`).
    bit_depths : bit depths, m (default: the case's).
    element_length : dynamic grid element, m (default: see ``simulate``).
    progress : optional ``progress(k, total)`` called after each depth.
    variants : optional what-if rules (see :func:`compare_depth`).
    solver : as :func:`compare_depth`.

    Columns (N, m, s): bit_depth_m; hookload_static_N (no AOT), hookload_averaged_N
    (model.run), hookload_dynamic_N (static + time-averaged tension change at the top),
    hookload_dynamic_tnd_N (T&D with the dynamic mu_effective); the gains gain_averaged_N,
    gain_dynamic_N, gain_averaged_first_order_N (frozen f_n, the partner of the dynamic
    gain), gain_dynamic_tnd_N (partner of the averaged gain); diff_N = averaged - dynamic,
    diff_pct (% of the dynamic gain), diff_first_order_pct, diff_tnd_N, diff_tnd_pct;
    hookload_dynamic_coupled_N, gain_dynamic_coupled_N, diff_coupled_pct,
    coupled_iterations (mean-field fixed point, ``coupled_iterations`` at most);
    wob_static_N, wob_averaged_N, wob_dynamic_N; L_analytic_m, L_dynamic_m,
    u_max_analytic_m, u_max_dynamic_m, zone_at_boundary (first tool); periods, converged,
    n_elements_dynamic; time_averaged_s (model.run, warm), time_dynamic_s (no-AOT T&D +
    simulate), time_ratio = dynamic / averaged, time_dynamic_coupled_s; per variant
    gain_<name>_N, gain_<name>_first_order_N, diff_<name>_first_order_pct (vs the dynamic
    gain), diff_<name>_tnd_pct, diff_<name>_coupled_pct.
    """
    import pandas as pd
    depths = [None] if bit_depths is None else [float(d) for d in np.atleast_1d(bit_depths)]
    rows = []
    for k, d in enumerate(depths):
        rows.append(compare_depth(case, d, element_length, variants,
                                  coupled_iterations=coupled_iterations,
                                  solver=solver).row.to_dict())
        if progress is not None:
            progress(k + 1, len(depths))
    return pd.DataFrame(rows)


def tension_profiles(comparison: DepthComparison):
    """Tension along the string (N, per mesh node) for a plot: static without AOT,
    averaged model, static + time-averaged dynamic change (frozen f_n), and the T&D with
    the dynamic mu_effective.  Returns a DataFrame with md_m, tension_static_N,
    tension_averaged_N, tension_dynamic_N, tension_dynamic_tnd_N."""
    import pandas as pd
    avg, dyn = comparison.averaged, comparison.dynamic
    md = avg.base.md
    xs = np.concatenate([[dyn.md[0]], dyn.md_e, [dyn.md[-1]]])
    ys = np.concatenate([[dyn.mean_tension_change[0]], dyn.mean_tension_change,
                         [dyn.mean_tension_change_nodes[-1]]])
    change = np.interp(md, xs, ys)
    cpl = comparison.dynamic_coupled or comparison.dynamic_tnd
    return pd.DataFrame({"md_m": md, "tension_static_N": avg.base.tension,
                         "tension_averaged_N": avg.with_aot.tension,
                         "tension_dynamic_N": avg.base.tension + change,
                         "tension_dynamic_tnd_N": comparison.dynamic_tnd.tension,
                         "tension_dynamic_coupled_N": cpl.tension})


def straight_equivalent(info, mesh, element_length=None, solver=None, progress=None):
    """The paper's parametric-study setting for one AOT of a case: a straight, uniform
    string with the averaged model's own inputs, to check Eq. 11 in isolation.

    Uniform bar with E, rho, A of the tool's element (as :func:`aotdrag.model.aot_friction`
    uses), the equivalent uniform load q = mu f_n of the zone (``info.mean_load_N_per_m``,
    with mu = mu_d at the tool), ROP = 0 (Eq. 9-11 describe a zone of compact support,
    which a sliding string does not have), top fixed, bottom free, the tool in the middle
    of a string 4 L long (at least 40 lambda).  ``info``: the tool's
    :class:`~aotdrag.aot.zone.Zone` of the averaged model; ``solver``: a
    :class:`~aotdrag.dynamics.BarSolver` (default its defaults); ``progress`` as
    :func:`~aotdrag.dynamics.periodic.run_periodic`.  Returns the AxialResult of
    :func:`aotdrag.dynamics.simulate_bar` (``x`` relative to the tool).
    """
    from ..dynamics import Bar, BarSolver, Drive, simulate_bar
    e = int(np.clip(np.searchsorted(mesh.md, info.md_m, side="right") - 1, 0, mesh.n - 1))
    E, rho, A = float(mesh.youngs[e]), float(mesh.density[e]), float(mesh.area[e])
    mu = float(mesh.mu_d[e])
    q = float(info.mean_load_N_per_m)
    if not (mu > 0 and q > 0):
        raise InputError(f"AOT {info.name}: no friction at the tool (mu f_n = 0); the "
                         "straight equivalent has no finite zone", "string")
    omega = 2 * math.pi * float(info.frequency_Hz)
    lam = math.sqrt(E / rho) / omega
    L = float(info.length_m)
    length = max(4 * L, 40 * lam) if math.isfinite(L) else 40 * lam
    if element_length is None:
        element_length = min(2 * math.pi * lam / 40, max(L, lam) / 100)
    n = max(2, math.ceil(length / float(element_length)))
    n += n % 2
    h = np.full(n, length / n)
    return simulate_bar(Bar(h, E * A, rho * A, q / mu, mu, mu, None, "fixed", "free"),
                        Drive(n // 2, info.force_N, omega, rop=0.0), solver or BarSolver(),
                        progress=progress)
