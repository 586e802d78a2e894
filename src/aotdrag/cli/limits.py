"""``aotdrag limits``: the largest WOB, weight transfer and reach, with and without AOTs."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated

import numpy as np
import typer
from rich.table import Table

from ..errors import InputError
from ._common import (
    BitDepth,
    Set,
    Units,
    check_units,
    fmt,
    load,
    out,
    output_dir,
    overrides,
    quantities,
    quantity,
)
from .run import CaseArg


def limits(
    case: CaseArg,
    json_: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
    out_dir: Annotated[Path | None, typer.Option(
        "--out", help="Write limits.json, CSV and figures here.")] = None,
    mode: Annotated[str | None, typer.Option(
        "--mode", help="slide | drill_rotating (default: the case's, else slide).")] = None,
    criterion: Annotated[str | None, typer.Option(
        "--criterion", help="helical | sinusoidal | lockup | hookload "
                            "(default: the case's limits, else helical).")] = None,
    min_hookload: Annotated[str | None, typer.Option(
        "--min-hookload", help="Lowest surface hookload accepted (default 0).")] = None,
    tol: Annotated[str, typer.Option("--tol", help="WOB tolerance of the root finder.")]
        = "100 N",
    reach_wob: Annotated[str | None, typer.Option(
        "--reach-wob", help="Find the deepest bit depth at which this WOB can be delivered "
                            "(default: the case's WOB).")] = None,
    depths: Annotated[str | None, typer.Option(
        "--depths", help="Bit depths for the limit against depth, e.g. '3000,4500,6000 m' "
                         "(default with --out: 6 depths to TD).")] = None,
    units: Units = "si",
    bit_depth: BitDepth = None,
    set_: Set = None,
):
    """The largest WOB (by a root finder on the model), the weight-transfer curve and the
    reach, with and without the AOTs; warnings of the string at the limit."""
    from ..analysis import limits as lim
    units = check_units(units)
    staged = output_dir(out_dir, "limits")   # checked before any work
    with staged:
        for name, v in (("--mode", mode), ("--criterion", criterion), ("--depths", depths)):
            if v is not None and not v.strip():   # "" would silently mean the default
                raise InputError("is empty; leave it out for the default", name)
        c = load(case, overrides(bit_depth=bit_depth, sets=set_))
        tol_n = quantity(tol, "force", "--tol")
        if not tol_n >= 0:   # a negative tolerance was echoed as "tolerance -0.005 kN"
            raise InputError(f"a tolerance cannot be negative: {tol!r}", "--tol")
        floor = quantity(min_hookload, "force", "--min-hookload") if min_hookload is not None else None
        rw = quantity(reach_wob, "force", "--reach-wob") if reach_wob is not None else None
        if rw is not None and not rw >= 0:
            raise InputError(f"a WOB cannot be negative: {reach_wob!r}", "--reach-wob")
        dc = lim.drilling_case(c, mode)
        rw = dc.operation.wob if rw is None else rw
        rw = rw if rw > 0 else None   # no reach question without a WOB
        ds = quantities(depths, "length", "--depths")
        if ds is not None and not all(x > 0 for x in ds):
            raise InputError(f"bit depths must be positive: {depths!r}", "--depths")
        if ds is not None:   # else the case's bit-depth check names operation.bit_depth
            fixed = sum(x.length or 0.0 for x in c.string.components)
            for x in ds:
                if not fixed < x <= c.wellbore.depth:
                    raise InputError(f"bit depth {x:,.2f} m is not between the BHA's length "
                                     f"({fixed:,.2f} m) and the hole's depth "
                                     f"({c.wellbore.depth:,.2f} m)", "--depths")
        if ds is None and out_dir is not None:
            fixed = sum(x.length or 0.0 for x in c.string.components)
            ds = list(np.linspace(max(fixed + 10.0, 0.3 * c.wellbore.depth), c.wellbore.depth, 6))
        res = _with_progress(lambda: lim.limits(c, mode, criterion, floor, tol_n,
                                                reach_wob=rw, profile_depths=ds))
        if staged.path is not None:
            write_outputs(res, staged.path, units)
    d = res.to_dict()
    if json_:
        sys.stdout.write(json.dumps(d, allow_nan=False) + "\n")
    else:
        print_limits(res, units)
        if out_dir is not None:
            out.print(f"outputs written to {out_dir}/")


def _with_progress(work):
    """``work()`` with a count of its model runs (a root finder does not know its total):
    a bar on a terminal, log lines when piped."""
    from ..sweep import counting
    from ._progress import Reporter
    with Reporter("limits", "runs") as rep:
        n = [0]

        def tick():
            n[0] += 1
            rep.update(n[0], None)
        with counting(tick):
            return work()


def print_limits(res, units):
    from .run import print_warnings
    t = Table(title=f"{res.case_name} — largest WOB, {res.mode.replace('_', ' ')} at bit depth "
                    f"{fmt(res.bit_depth_m, 'length', units)} (criterion {res.criterion})")
    t.add_column("")
    cols = [("with AOT", res.with_aot), ("without AOT", res.without_aot)] if res.has_aot \
        else [("", res.without_aot)]
    for name, _ in cols:
        t.add_column(name, justify="right")

    def w(x):
        return "not reached" if x.wob_N is None else fmt(x.wob_N, "force", units)
    t.add_row("largest WOB", *[w(x) for _, x in cols])
    t.add_row("limited by", *[str(x.limited_by) for _, x in cols])
    t.add_row("where (MD)", *["–" if x.md_m is None else fmt(x.md_m, "length", units)
                              for _, x in cols])
    if res.reach is not None:
        r = res.reach
        def depth(v, td):
            return "none" if v is None else fmt(v, "length", units) + (" (TD)" if td else "")
        vals = [depth(r.depth_m, r.at_td), depth(r.depth_without_aot_m, r.at_td_without_aot)]
        t.add_row(f"reach at WOB {fmt(r.wob_N, 'force', units)}",
                  *(vals if res.has_aot else vals[1:]))
    out.print(t)
    out.print(f"root finder: tolerance {fmt(res.with_aot.tolerance_N, 'force', units)}; "
              f"{res.with_aot.message}", markup=False)
    wt = res.weight_transfer
    if res.has_aot and wt.model_run is not None and wt.tolerance_N is not None:
        out.print(f"weight-transfer curve: the AOT model run at {int(wt.model_run.sum())} of "
                  f"{len(wt.wob_N)} WOBs, the others the frozen-friction T&D within "
                  f"{fmt(wt.tolerance_N, 'force', units)} of a run", markup=False)
    at = res.with_aot.result or res.without_aot.result
    if at is not None:
        out.print("at the largest WOB:", markup=False)
        print_warnings(at)


def write_outputs(res, out_dir: Path, units="si"):
    from .. import plots
    from ..io import write_frame, write_json
    out_dir = Path(out_dir)
    write_json(out_dir / "limits.json", res.to_dict())
    write_frame(out_dir / "weight_transfer.csv", res.weight_transfer.to_frame())
    plots.save(plots.weight_transfer(res, units), out_dir / "weight_transfer")
    if res.profile is not None:
        write_frame(out_dir / "limit_vs_depth.csv", res.profile.to_frame())
        plots.save(plots.limit_vs_depth(res, units), out_dir / "limit_vs_depth")
