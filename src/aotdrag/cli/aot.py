"""``aotdrag aot`` (per-tool influence zone) and ``aotdrag optimize`` (where the AOT goes)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import numpy as np
import typer
from rich.progress import BarColumn, Progress, TextColumn
from rich.table import Table

from ..errors import InputError
from ._common import (
    BitDepth,
    Mode,
    Set,
    Units,
    Wob,
    check_units,
    err,
    fmt,
    load,
    out,
    output_dir,
    overrides,
    quantities,
    quantity,
)
from .run import CaseArg


def aot(case: CaseArg,
        out_dir: Annotated[Path | None, typer.Option("--out",
                                                     help="Write the AOT figures here.")] = None,
        units: Units = "si", bit_depth: BitDepth = None, wob: Wob = None, mode: Mode = None,
        set_: Set = None):
    """Per AOT: λ, λ_F, regime, L, u_max, peak velocity ω u_max, zone MDs; with --out the
    μ̄(x)/U(x) and with/without plots and the comparison of AOT models."""
    units = check_units(units)
    staged = output_dir(out_dir, "aot")   # checked before any work
    with staged:
        _aot(case, overrides(bit_depth, wob, mode, set_), staged.path, units)
    if out_dir is not None:
        out.print(f"figures written to {out_dir}/")


def _aot(case, changes, out_dir, units):
    from .. import model, plots
    c = load(case, changes)
    res = model.run(c)
    if not res.aot:
        raise InputError("the case has no AOT (add an 'aot:' block to a string component)",
                         "string")
    t = Table(title=f"{c.name}: AOTs ({c.aot_model} model) at bit depth "
                    f"{fmt(res.mesh.bit_depth, 'length', units)}")
    for col in ("tool", "MD", "F_e", "f", "λ", "λ_F", "regime", "L", "u_max", "ω u_max",
                "zone"):
        t.add_column(col, justify="right")

    def length(v):
        return "—" if v is None else ("whole string" if not np.isfinite(v)
                                      else fmt(v, "length", units))
    for a in res.aot:
        if not a.active:
            t.add_row(a.name, fmt(a.md_m, "length", units), *["inactive"] + [""] * 9)
            continue
        t.add_row(a.name, fmt(a.md_m, "length", units),
                  fmt(a.force_N or 0.0, "force", units), f"{a.frequency_Hz or 0:g} Hz",
                  length(a.wave_length_m),
                  "∞" if a.force_length_m is not None and not np.isfinite(a.force_length_m)
                  else length(a.force_length_m),
                  str(a.regime), length(a.length_m),
                  "—" if a.u_max_m is None else f"{a.u_max_m * 1e3:.3f} mm",
                  "—" if a.peak_velocity_m_per_s is None
                  else f"{a.peak_velocity_m_per_s:.3f} m/s",
                  f"{fmt(a.zone_top_m, 'length', units)} – "
                  f"{fmt(a.zone_bottom_m, 'length', units)}")
    out.print(t)
    if res.with_aot is not None:
        out.print(f"hookload {fmt(res.base.hookload, 'force', units)} → "
                  f"{fmt(res.with_aot.hookload, 'force', units)}, WOB "
                  f"{fmt(res.base.wob, 'force', units)} → {fmt(res.with_aot.wob, 'force', units)}",
                  markup=False)
    if out_dir is not None and res.with_aot is not None:
        plots.save(plots.aot_friction(res, units), Path(out_dir) / "aot_friction")
        compare = {kind: model.run(c.replace(aot_model=kind))
                   for kind in ("harmonic", "averaged", "wicks", "newman")}
        plots.save(plots.aot_models(compare, units, title=f"{c.name}: AOT models"),
                   Path(out_dir) / "aot_models")


def optimize(
    case: CaseArg,
    objective: Annotated[str, typer.Option(
        "--objective", help="wob | buckled_length | hookload | max_wob.")] = "wob",
    start: Annotated[str | None, typer.Option(
        "--from", help="Nearest AOT distance from the bit.")] = None,
    stop: Annotated[str | None, typer.Option(
        "--to", help="Farthest AOT distance from the bit.")] = None,
    step: Annotated[str | None, typer.Option(
        "--step", help="Grid step (default: 41 points).")] = None,
    hookload: Annotated[str | None, typer.Option(
        "--hookload", help="Target hookload for --objective wob (default: the case's).")] = None,
    forces: Annotated[str | None, typer.Option(
        "--forces", help="Force amplitudes, e.g. '10,15,20 klbf'.")] = None,
    frequencies: Annotated[str | None, typer.Option(
        "--frequencies", help="Frequencies, e.g. '10,15 Hz'.")] = None,
    two: Annotated[bool, typer.Option(
        "--two-tools", help="Place a second identical tool (same grid).")] = False,
    open_hole: Annotated[bool, typer.Option(
        "--open-hole", help="Keep the tool out of casing (below the last shoe).")] = False,
    out_of_bha: Annotated[bool, typer.Option(
        "--out-of-bha", help="Keep the tool above the BHA (below the first jointed pipe).")]
        = False,
    min_inclination: Annotated[str | None, typer.Option(
        "--min-inclination", help="Only where the hole is at least this inclined, "
                                  "e.g. '30 deg'.")] = None,
    out_dir: Annotated[Path | None, typer.Option(
        "--out", help="Write optimize.csv and the figure.")] = None,
    units: Units = "si",
    bit_depth: BitDepth = None, wob: Wob = None, mode: Mode = None, set_: Set = None,
):
    """Best AOT distance from the bit (grid search): maximise WOB at a hookload, minimise
    buckled length or maximise hookload; optionally over force / frequency and two tools."""
    units = check_units(units)
    staged = output_dir(out_dir, "optimize")   # checked before any work
    with staged:
        res = _optimize(case, overrides(bit_depth, wob, mode, set_), objective, start, stop,
                        step, hookload, forces, frequencies, two,
                        (open_hole, out_of_bha, min_inclination))
        if staged.path is not None:
            from .. import plots
            from ..io import write_frame
            write_frame(staged.path / "optimize.csv", res.frame)
            plots.save(plots.optimize(res, units), staged.path / "optimize")
    kind = "length" if objective == "buckled_length" else "force"
    best = res.best
    where = fmt(best["position_m"], "length", units)
    if two:
        where += f" and {fmt(best['position2_m'], 'length', units)}"
    out.print(f"best {objective}: {fmt(best['objective'], kind, units)} with the AOT at {where} "
              f"from the bit (F = {fmt(best['force_N'], 'force', units)}, "
              f"f = {best['frequency_Hz']:g} Hz); as given {fmt(res.as_given, kind, units)}, "
              "without AOT " + ("unreachable" if not np.isfinite(res.baseline)
                                else fmt(res.baseline, kind, units)), markup=False)
    out.print(f"why: {res.why}", markup=False)
    if out_dir is not None:
        out.print(f"{len(res.frame)} points → {out_dir}/optimize.csv, optimize.png/svg")


def _optimize(case, changes, objective, start, stop, step, hookload, forces, frequencies,
              two, constraints):
    from ..analysis import optimize as opt
    c = load(case, changes)
    lay = opt.layout(c)
    lo, hi = opt.position_range(c, lay=lay)
    a = quantity(start, "length", "--from") if start else lo
    b = quantity(stop, "length", "--to") if stop else hi
    if not b > a:
        raise InputError("need --from < --to", "--to")
    if a < lo - 1e-6 or b > hi + 1e-6:   # below the pipe under the tool, or above the table
        which, v = ("--from", a) if a < lo - 1e-6 else ("--to", b)
        raise InputError(f"{v:.2f} m from the bit is outside the positions the tool can take "
                         f"in this string: {lo:.2f} to {hi:.2f} m", which)
    if step:
        st = quantity(step, "length", "--step")
        if not st > 0:
            raise InputError("--step must be positive", "--step")
        grid = np.arange(a, b + 1e-9, st)
    else:
        grid = np.linspace(a, b, 41)
    target = quantity(hookload, "force", "--hookload") if hookload else None
    fs = quantities(forces, "force", "--forces")
    fq = quantities(frequencies, "frequency", "--frequencies")
    with Progress(TextColumn("{task.description}"), BarColumn(),
                  TextColumn("{task.completed}/{task.total}"), console=err) as p:
        task = p.add_task("optimize", total=None)
        res = opt.optimize_position(c, grid, objective=objective, hookload=target,
                                    forces=fs, frequencies=fq,
                                    positions2=grid if two else None,
                                    constraints=opt.Constraints(
                                        open_hole=constraints[0], out_of_bha=constraints[1],
                                        min_inclination=quantity(constraints[2], "angle",
                                                                 "--min-inclination")),
                                    progress=lambda k, n: p.update(task, completed=k,
                                                                    total=n))
    return res

