"""``aotdrag broomstick``: hookload and surface torque against bit depth."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import numpy as np
import typer

from ..errors import InputError
from ._common import (
    Set,
    Units,
    check_units,
    err,
    load,
    out,
    output_dir,
    overrides,
    quantity,
)
from ._progress import Reporter
from .run import CaseArg


def broomstick(
    case: CaseArg,
    start: Annotated[str | None, typer.Option("--from", help="First bit depth.")] = None,
    stop: Annotated[str | None, typer.Option("--to", help="Last bit depth.")] = None,
    step: Annotated[str, typer.Option("--step", help="Bit-depth step.")] = "30 m",
    ff: Annotated[str | None, typer.Option(
        "--ff", help="Friction factors, e.g. 0.8,1,1.2 (x case).")] = None,
    slide: Annotated[bool, typer.Option(
        "--slide/--no-slide", help="Add the slide curve at the case's WOB.")] = True,
    aot: Annotated[bool, typer.Option(
        "--aot/--no-aot", help="Also run every mode with the case's AOTs on.")] = True,
    out_dir: Annotated[Path, typer.Option(
        "--out", help="Folder for broomstick.csv and its figures (default out/); the files "
                      "of a previous broomstick there are replaced.")] = Path("out"),
    workers: Annotated[int | None, typer.Option(
        "--workers", help="Processes for the AOT points (default: every core).")] = None,
    scheduler: Annotated[str | None, typer.Option(
        "--scheduler", help="Dask scheduler address: run the AOT points there.")] = None,
    aot_sweep: Annotated[str, typer.Option(
        "--aot-sweep", help="reduced: solve the AOT model where an error estimate asks and "
                            "interpolate between (column aot_solve; docs/sweep.md); exact: "
                            "solve every AOT point.")] = "reduced",
    units: Units = "si",
    set_: Set = None,
):
    """Hookload and surface torque vs bit depth: trip in, trip out, rotating off bottom."""
    from .. import plots
    from ..io import write_frame, write_workbook
    from ..report.workbook import broomstick_sheets
    units = check_units(units)
    staged = output_dir(out_dir, "broomstick")   # checked before any work
    with staged:
        frame, c, n, factors = _sweep(case, start, stop, step, ff, set_, slide, aot,
                                      workers, scheduler, aot_sweep)
        write_frame(staged.path / "broomstick.csv", frame)
        write_workbook(staged.path / "broomstick.xlsx", broomstick_sheets(frame, units))
        plots.save(plots.broomstick(frame, units, title=c.name,
                                    aot=plots.broomstick_aot_text(c, frame)),
                   staged.path / "broomstick")
    out.print(f"{n} depths → {out_dir}/broomstick.csv, broomstick.xlsx, broomstick.png/svg")
    for line, style in flag_lines(frame, n, len(factors) > 1):
        out.print(line, style=style, markup=False, highlight=False)


#: Most bit depths one sweep runs (a field-scale well at 1 m steps is ~10,000).
MAX_DEPTHS = 20_000


def _depth_list(depths, most=6) -> str:
    ds = sorted(float(d) for d in depths)
    shown = ", ".join(f"{d:,.0f}" for d in ds[:most])
    return shown + (f" … (+{len(ds) - most})" if len(ds) > most else "") + " m"


def flag_lines(frame, n, several_factors):
    """(text, style) per curve with flagged points (:func:`~aotdrag.analysis.broomstick.flags`):
    lock-up and no convergence counted apart, each with its depths."""
    from ..analysis.broomstick import flags
    what = {"lockup": ("locked up", "bold red"), "not_converged": ("did not converge",
                                                                    "yellow")}
    lines = []
    for f in flags(frame):
        text, style = what[f["flag"]]
        lines.append((f"warning [{f['flag']}] {f['mode'].replace('_', ' ')}"
                      + (f", FF×{f['friction_factor']:g}" if several_factors else "")
                      + (", with AOT" if f["aot"] else "")
                      + f": {text} at {f['count']} of {n} depths: "
                      + _depth_list(f["depths_m"]), style))
    return lines


def _sweep(case, start, stop, step, ff, set_, slide=True, aot=True, workers=None,
           scheduler=None, aot_sweep="reduced"):
    from ..analysis.broomstick import BROOMSTICK_MODES, WITH_SLIDE
    from ..analysis.broomstick import broomstick as sweep
    from ..sweep_reduced import AOT_SWEEPS
    if aot_sweep not in AOT_SWEEPS:
        raise InputError(f"--aot-sweep must be one of {', '.join(AOT_SWEEPS)}, got "
                         f"{aot_sweep!r}", "--aot-sweep")
    c = load(case, overrides(sets=set_))
    b = c.broomstick or {}
    lo = quantity(start, "length", "--from") if start is not None else (
        b.get("start") or c.string.components[0].length or 100.0)
    hi = quantity(stop, "length", "--to") if stop is not None else (
        b.get("stop") or c.operation.bit_depth)
    st = quantity(step, "length", "--step")
    if not st > 0 or not hi > lo:
        raise InputError("need --from < --to and a positive --step",
                         "--step" if hi > lo else "--to")
    if lo < 0:
        raise InputError(f"a bit depth cannot be negative: {start!r}", "--from")
    if (hi - lo) / st > MAX_DEPTHS:   # 1e-9 m would allocate terabytes before any output
        raise InputError(f"{(hi - lo) / st:.3g} depths from --from to --to at this --step; "
                         f"at most {MAX_DEPTHS:,}", "--step")
    bha = sum(x.length or 0.0 for x in c.string.components)
    asked = start if start is not None else b.get("start")
    moved = None
    if lo <= bha:   # the model needs pipe above the BHA: the first depth is a step deeper
        moved, lo = lo, bha + st
    depths = np.arange(lo, hi + 1e-9, st)
    if not depths.size:
        raise InputError(f"the sweep would start at {lo:,.2f} m, one step below the BHA "
                         f"({bha:,.2f} m), past its last depth {hi:,.2f} m",
                         "--to" if stop is not None else "broomstick.stop")
    factors = friction_factors(ff, c) if ff is not None else (
        b.get("friction_factors") or [None])
    if moved is not None and asked is not None:
        where = "--from" if start is not None else "broomstick.start"
        start_warning = (f"{where} {moved:,.2f} m is inside the BHA ({bha:,.2f} m long): the "
                         f"sweep starts at {lo:,.2f} m, one --step deeper")
        err.print(f"warning [{START_IN_BHA}] {start_warning}", markup=False, highlight=False)
    else:
        start_warning = None
    with Reporter("broomstick", "points") as rep:
        frame = sweep(c, depths, WITH_SLIDE if slide else BROOMSTICK_MODES,
                      friction_factors=factors, aot=aot, progress=rep.update,
                      workers=workers, scheduler=scheduler, aot_sweep=aot_sweep)
    if start_warning is not None:   # on the rows of the first depth, in the CSV
        first = np.isclose(frame["bit_depth_m"].to_numpy(float), depths[0])
        frame.loc[first, "warnings"] = [f"{w};{START_IN_BHA}" if isinstance(w, str) and w
                                        else START_IN_BHA for w in frame.loc[first, "warnings"]]
    return frame, c, len(depths), factors


#: Warning code: the asked first bit depth was inside the BHA and moved below it.
START_IN_BHA = "start_in_bha"


def friction_factors(text: str, case) -> list[float]:
    """``--ff`` ('0.8,1,1.2') → factors, each finite, >= 0 and keeping every section's
    friction in the range the case accepts; an :class:`InputError` naming ``--ff``."""
    try:
        factors = [float(x) for x in text.split(",")]
    except ValueError:
        raise InputError(f"not a list of numbers: {text!r}", "--ff") from None
    for x in factors:
        if not (np.isfinite(x) and x >= 0):
            raise InputError(f"a friction factor must be a finite number >= 0, got {x:g}",
                             "--ff")
        try:
            case.wellbore.with_friction(x)
        except InputError as exc:   # e.g. friction 0.3 x 10 beyond [0, 2]
            raise InputError(f"factor {x:g}: {exc.message}", "--ff") from None
    return factors
