"""Typer command function ``aotdrag dynamic``: the axial dynamics of a case against the
case's AOT model (each row of the output names its model).

Bad input raises :class:`aotdrag.errors.InputError`, which the CLI prints and turns into
exit code 2. A plain function with plain defaults, so it can also be called from Python.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import numpy as np
import typer

from ..errors import InputError
from ._common import Force, Mode, Set, Wob, load, output_dir, overrides
from ._progress import Reporter

__all__ = ["dynamic"]


class _Runs:
    """The windows of up to ``runs`` dynamic runs (the first and the mean-field coupled
    ones) as one count for a :class:`~aotdrag.cli._progress.Reporter`: each run reports
    ``(done, total)``; a run has started when ``done`` falls back; runs not started yet
    are expected to take as many windows as the current one."""

    def __init__(self, reporter, runs):
        self.reporter, self.runs = reporter, max(int(runs), 1)
        self.finished, self.k, self.last = 0, 0, 0

    def __call__(self, done, total):
        if done < self.last:
            self.finished += self.last
            self.k += 1
        self.last = done
        ahead = max(self.runs - self.k - 1, 0)
        self.reporter.update(self.finished + done, None if total is None
                             else self.finished + total + ahead * total)


def dynamic_json(case, cmp) -> dict:
    """The ``aotdrag dynamic --json`` object (contract in DESIGN.md): ``hookload_N`` with
    ``without_aot``, ``model`` (the case's AOT model), ``dynamic`` (coupled time domain,
    mean-field fixed point) and ``dynamic_frozen`` (static + mean tension change, f_n of the
    static T&D); ``time_s`` of the model and of the dynamics; per tool ``model`` and
    ``dynamic`` ``{md_m, length_m, u_max_m}``."""
    from ..io import jsonable
    row, dyn = cmp.row, cmp.dynamic
    coupled = cmp.dynamic_coupled is not None and row.coupled_iterations > 0
    active = [a for a in cmp.averaged.aot if a.active]
    tools = []
    for k, t in enumerate(dyn.tools):
        a = next((m for m in active if m.md_m == t.md_m), active[k] if k < len(active) else None)
        tools.append({"name": t.name,
                      "model": {"md_m": a.md_m if a else t.md_m,
                                "length_m": a.length_m if a else None,
                                "u_max_m": a.u_max_m if a else None},
                      "dynamic": {"md_m": t.md_m, "length_m": t.length_m, "u_max_m": t.u_max_m,
                                  "at_boundary": list(t.at_boundary)}})
    return jsonable({
        "case": case.name, "bit_depth_m": cmp.bit_depth, "aot_model": case.aot_model,
        "hookload_N": {"without_aot": row.hookload_static_N,
                       "model": row.hookload_averaged_N,
                       "dynamic": row.hookload_dynamic_coupled_N if coupled
                       else row.hookload_dynamic_tnd_N,
                       "dynamic_frozen": row.hookload_dynamic_N},
        "time_s": {"model": row.time_averaged_s,
                   "dynamic": row.time_dynamic_coupled_s if coupled
                   else row.time_dynamic_s},
        "coupled_iterations": row.coupled_iterations, "converged": bool(dyn.converged),
        "damping": dyn.damping, "tools": tools})


def dynamic(
    case: Annotated[str, typer.Argument(help="Case file (YAML) or bundled example name.")],
    straight: Annotated[bool, typer.Option(
        "--straight", help="Check Eq. 11 per AOT on the equivalent straight string "
        "(uniform load, ROP 0) instead of running the case's string.")] = False,
    out: Annotated[Path | None, typer.Option(
        "--out", help="Write the envelope and tension plots (PNG + SVG) and a CSV here.")]
    = None,
    bit_depth: Annotated[str | None, typer.Option(
        "--bit-depth", help="Bit depth (default: the case's), e.g. '5500 m'.")] = None,
    element_length: Annotated[str | None, typer.Option(
        "--element-length", help="Dynamic grid element, e.g. '2 m' (default: the case "
        "mesh's median element, at most 1/40 wavelength).")] = None,
    coupled: Annotated[int, typer.Option(
        "--coupled", help="Extra dynamic runs of the mean-field coupling (f_n from the "
        "T&D with the dynamic friction); 0 = none.")] = 2,
    max_periods: Annotated[int, typer.Option(
        "--max-periods", help="Cap on the excitation windows run.")] = 5000,
    units: Annotated[str, typer.Option("--units", help="si | field")] = "si",
    wob: Wob = None,
    mode: Mode = None,
    set_: Set = None,
    json_: Annotated[bool, typer.Option(
        "--json", help="Print one JSON object (hookloads without AOT, with the case's AOT "
        "model and with the coupled dynamics; times; per tool L and u_max).")] = False,
    force: Force = False,
):
    """Axial dynamics (Eq. 3) of the case's string: numerical vs analytic L and u_max per
    AOT and the time-averaged hookload change vs the case's AOT model. A run whose memory
    or time estimate is beyond the machine is refused before it starts (``--force``)."""
    staged = output_dir(out, "dynamic")   # checked before any work
    with staged:
        return _dynamic(case, straight, staged.path, overrides(bit_depth, wob, mode, set_),
                        element_length, coupled, max_periods, units, json_, force)


def _dynamic(case, straight, out, changes, element_length, coupled, max_periods, units,
             json_=False, force=False):
    from rich.table import Table

    from .. import model, plots
    from ..analysis.validation import compare_depth, dynamics_solver, straight_equivalent
    from ..units import from_si, to_si

    if units not in ("si", "field"):
        raise InputError(f"unknown unit system {units!r}; use si or field", "--units")
    if coupled < 0:
        raise InputError(f"must be >= 0, got {coupled}", "--coupled")
    if max_periods < 1:
        raise InputError(f"must be >= 1, got {max_periods}", "--max-periods")
    c = load(case, changes, force=force)
    depth = None  # --bit-depth is an override of the case: validated with it
    el = to_si(element_length, "length", "--element-length") if element_length else None
    if el is not None and not el > 0:
        raise InputError("must be > 0", "--element-length")
    if not c.has_active_aot:
        raise InputError("the case has no active AOT with a force > 0 (add an 'aot:' block "
                         "to a string component)", "string")
    from .. import budget
    from .run import model_label
    budget.check(budget.dynamic_estimate(c, el, 0 if straight else coupled, max_periods),
                 force, field="--element-length" if el else "model.element_length")
    from ..aot.models.harmonic import HARMONIC_ETA
    label = model_label(c.aot_model_settings(model.default_harmonics(c.operation),
                                             HARMONIC_ETA))
    kind = c.aot_model
    from ._common import err
    from ._common import out as console

    def fmt(v, kind):
        if v is None or not np.isfinite(v):
            return "whole string" if kind == "length" and v is not None else "—"
        x, lab = from_si(v, kind, units)
        return f"{float(x):,.2f} {lab}"

    def mm(v):
        return "—" if v is None or not np.isfinite(v) else f"{v * 1e3:.3f} mm"

    if straight:
        res = model.run(c, bit_depth=depth)
        t = Table(title=f"{c.name}: Eq. 11 vs dynamics on the equivalent straight string "
                        f"(ROP 0)")
        for col in ("tool", "λ", "λ_F", "regime", "L Eq. 11", "L dynamic", "ΔL",
                    "u_max Eq. 11", "u_max dynamic", "Δu", "periods"):
            t.add_column(col, justify="right")
        runs = []
        for a in res.aot:
            if not a.active or not a.length_m:
                continue
            with Reporter(f"straight string, {a.name}", "windows", err) as rep:
                r = straight_equivalent(a, res.mesh, solver=dynamics_solver(max_periods),
                                        progress=rep.update)
            runs.append((a, r))
            t.add_row(a.name, fmt(a.wave_length_m, "length"),
                      fmt(a.force_length_m, "length"), str(a.regime),
                      fmt(a.length_m, "length"), fmt(r.influence_length, "length"),
                      f"{100 * (r.influence_length / a.length_m - 1):+.1f} %",
                      mm(a.u_max_m), mm(r.u_max),
                      f"{100 * (r.u_max / a.u_max_m - 1):+.1f} %", str(r.periods))
        console.print(t)
        if out is not None and runs:
            fig = plots.envelope_straight(runs, units)
            files = plots.save(fig, Path(out) / "envelope_straight")
            console.print("written: " + ", ".join(f.name for f in files))
        return runs

    with Reporter(f"axial dynamics ({1 + coupled} run{'s' if coupled else ''} at most)",
                  "windows", err) as rep:
        cmp = compare_depth(c, depth, el, progress=_Runs(rep, 1 + coupled),
                            coupled_iterations=coupled,
                            solver=dynamics_solver(max_periods))
    dyn, avg, row = cmp.dynamic, cmp.averaged, cmp.row
    analytic = {a.md_m: a for a in avg.aot if a.active}
    if json_:
        import json
        import sys
        sys.stdout.write(json.dumps(dynamic_json(c, cmp), allow_nan=False) + "\n")
        return cmp
    t = Table(title=f"{c.name}: {c.operation.mode} at bit depth "
                    f"{fmt(cmp.bit_depth, 'length')}, dynamic grid {len(dyn.h)} elements")
    for col in ("tool", "MD", f"L {kind}", "L dynamic", "zone reaches", f"u_max {kind}",
                "u_max dynamic"):
        t.add_column(col, justify="right")
    for tool in dyn.tools:
        a = analytic.get(tool.md_m) or next(iter(analytic.values()), None)
        ends = [n for n, hit in zip(("top", "bit"), tool.at_boundary) if hit]
        t.add_row(tool.name, fmt(tool.md_m, "length"), fmt(a.length_m if a else None, "length"),
                  fmt(tool.length_m, "length"), ", ".join(ends) or "—",
                  mm(a.u_max_m if a else None), mm(tool.u_max_m))
    console.print(t)
    h = Table(title="time-averaged hookload (N: positive up)")
    h.add_column("")
    h.add_column("hookload", justify="right")
    h.add_column("change", justify="right")
    h.add_column(f"vs {kind}", justify="right")
    h0 = row.hookload_static_N
    for k, (name, v) in enumerate((
            ("no AOT (static T&D)", row.hookload_static_N),
            (label.replace(kind, f"{kind} model", 1), row.hookload_averaged_N),
            ("dynamic: static + mean change, f_n frozen", row.hookload_dynamic_N),
            ("dynamic mean friction → T&D", row.hookload_dynamic_tnd_N),
            ("dynamic, f_n coupled", row.hookload_dynamic_coupled_N))):
        gain = v - h0
        rel = "" if k < 2 else (
            f"{100 * (row.gain_averaged_N - gain) / gain:+.1f} %" if gain else "—")
        h.add_row(name, fmt(v, "force"), "" if k == 0 else fmt(gain, "force"), rel)
    console.print(h)
    console.print(f"WOB: static {fmt(row.wob_static_N, 'force')}, {kind} "
                  f"{fmt(row.wob_averaged_N, 'force')}, dynamic "
                  f"{fmt(row.wob_dynamic_N, 'force')} (bit {dyn.bottom})", highlight=False)
    console.print(f"{dyn.periods} windows of {dyn.window * 1e3:.2f} ms "
                  f"({'periodic' if dyn.converged else 'NOT periodic'}, change "
                  f"{dyn.envelope_change:.1e}); dynamic {row.time_dynamic_s:.2f} s vs "
                  f"{kind} model {row.time_averaged_s * 1e3:.1f} ms "
                  f"({row.time_ratio:.0f}×)", highlight=False)
    if out is not None:
        from ..io import write_frame
        out = Path(out)
        files = plots.save(plots.dynamic_envelope(cmp, units), out / "envelope")
        files += plots.save(plots.dynamic_tension(cmp, units), out / "tension")
        write_frame(out / "dynamic.csv", dyn.to_frame())
        files.append(out / "dynamic.csv")
        console.print("written: " + ", ".join(f.name for f in files))
    return cmp
