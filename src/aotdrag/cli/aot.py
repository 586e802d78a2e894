"""``aotdrag aot`` (per-tool influence zone) and ``aotdrag optimize`` (where the AOT goes)."""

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
    Mode,
    Set,
    Units,
    Wob,
    aot_values,
    check_units,
    err,
    fmt,
    load,
    out,
    output_dir,
    overrides,
    quantity,
)
from ._progress import Reporter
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
    min_above_bit: Annotated[str, typer.Option(
        "--min-above-bit", help="Nearest the tool may be to the bit (field practice: "
                                "200-1,000 m).")] = "150 m",
    max_above_bit: Annotated[str, typer.Option(
        "--max-above-bit", help="Farthest the tool may be from the bit.")] = "1200 m",
    min_inclination: Annotated[str, typer.Option(
        "--min-inclination", help="Only where the hole is at least this inclined (keeps "
                                  "the tool out of the vertical), e.g. '30 deg'; '0 deg' "
                                  "for anywhere.")] = "30 deg",
    n_positions: Annotated[int, typer.Option(
        "--positions", help="Number of candidate positions.")] = 41,
    step: Annotated[str | None, typer.Option(
        "--step", help="Grid step instead of --positions, e.g. '25 m'.")] = None,
    in_bha: Annotated[bool, typer.Option(
        "--allow-bha", help="Allow the tool inside the BHA (below the first jointed "
                            "pipe).")] = False,
    shock_spacing: Annotated[str, typer.Option(
        "--shock-spacing", help="With a shock tool below the AOT: the AOT's bottom at most "
                                "this far above the shock tool's top.")] = "30 m",
    open_hole: Annotated[bool, typer.Option(
        "--open-hole", help="Keep the tool out of casing (below the last shoe).")] = False,
    screen: Annotated[bool, typer.Option(
        "--screen/--no-screen", help="Pre-screen with the paper's averaged model and re-run "
                                     "with the case's model, best first, until the screen "
                                     "rules out the rest (when the models differ).")]
        = True,
    rerun: Annotated[int, typer.Option(
        "--rerun", help="Candidates re-run with the case's model at a time after the "
                        "screen.")] = 5,
    hookload: Annotated[str | None, typer.Option(
        "--hookload", help="Target hookload for --objective wob (default: the case's).")] = None,
    forces: Annotated[str | None, typer.Option(
        "--forces", help="Force amplitudes, e.g. '10,15,20 klbf'.")] = None,
    frequencies: Annotated[str | None, typer.Option(
        "--frequencies", help="Frequencies, e.g. '10,15 Hz'.")] = None,
    two: Annotated[bool, typer.Option(
        "--two-tools", help="Place a second identical tool (same grid).")] = False,
    start: Annotated[str | None, typer.Option("--from", hidden=True)] = None,
    stop: Annotated[str | None, typer.Option("--to", hidden=True)] = None,
    json_: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
    out_dir: Annotated[Path | None, typer.Option(
        "--out", help="Write optimize.csv, optimize.json and the figure.")] = None,
    units: Units = "si",
    bit_depth: BitDepth = None, wob: Wob = None, mode: Mode = None, set_: Set = None,
):
    """Best AOT distance from the bit on the string as it is (the tool moved, the pipe
    kept): maximise the WOB at a hookload, minimise the buckled length or maximise the
    hookload; candidates that break a constraint or a limit (lock-up, helical buckling,
    the case's limits) are infeasible, with the reasons; the best is run again to check."""
    units = check_units(units)
    staged = output_dir(out_dir, "optimize")   # checked before any work
    with staged:
        res = _optimize(case, overrides(bit_depth, wob, mode, set_), objective,
                        (start or min_above_bit, "--from" if start else "--min-above-bit"),
                        (stop or max_above_bit, "--to" if stop else "--max-above-bit"),
                        min_inclination, n_positions, step, in_bha, shock_spacing, open_hole,
                        screen, rerun, hookload, forces, frequencies, two)
        if staged.path is not None:
            from .. import plots
            from ..io import write_frame, write_json
            write_frame(staged.path / "optimize.csv", res.frame)
            write_json(staged.path / "optimize.json", res.to_dict())
            if res.best is not None:
                plots.save(plots.optimize(res, units), staged.path / "optimize")
    if json_:
        sys.stdout.write(json.dumps(res.to_dict(), allow_nan=False) + "\n")
    else:
        _print_optimum(res, objective, two, units)
        if out_dir is not None:
            out.print(f"{len(res.frame)} candidates → {out_dir}/optimize.csv, optimize.json"
                      + (", optimize.png/svg" if res.best is not None else ""))
    if res.best is None:
        raise typer.Exit(1)


def _print_optimum(res, objective, two, units):
    kind = "length" if objective == "buckled_length" else "force"
    k = res.constraints
    said = [f"{fmt(k['min_above_bit_m'], 'length', units)} to "
            f"{fmt(k['max_above_bit_m'], 'length', units)} above the bit"
            if k["min_above_bit_m"] is not None and k["max_above_bit_m"] is not None
            else "any distance from the bit"]
    if k["min_inclination_deg"]:
        said.append(f"hole inclination at least {k['min_inclination_deg']:.0f}°")
    if k["out_of_bha"]:
        said.append(f"above the BHA ({fmt(k['bha_length_m'], 'length', units)})")
    if k["shock_tool"]:
        st = k["shock_tool"]
        said.append(f"within {fmt(st['spacing_m'], 'length', units)} above the shock tool "
                    f"{st['name']!r}")
    if k["open_hole"]:
        said.append("in open hole")
    out.print("constraints: " + "; ".join(said) + "; infeasible: lock-up, no solution, "
              "helical buckling and the case's limits", markup=False)
    out.print(f"AOT model: {res.aot_model}"
              + (f" ({res.screen['text']})" if res.screen else ""), markup=False)
    t = Table(title=f"AOT placement: {objective}")
    cols = ("from bit",) + (("tool 2",) if two else ()) + (
        "MD", "inc", "objective", "gain", "model", "feasible", "why not")
    for col in cols:
        t.add_column(col, justify="left" if col == "why not" else "right")
    for r in res.frame.to_dict("records"):
        val = r["objective"]
        ok = np.isfinite(val) if isinstance(val, float) else False
        t.add_row(fmt(r["position_m"], "length", units),
                  *((fmt(r["position2_m"], "length", units),) if two else ()),
                  fmt(r["md_m"], "length", units),
                  f"{r['inclination_deg']:.0f}°", fmt(val, kind, units) if ok else "—",
                  fmt(r["gain"], kind, units) if ok else "—",
                  r["model"] if isinstance(r.get("model"), str) else "—",
                  "yes" if r["feasible"] else "no",
                  "; ".join(x.split(": ")[0] if x.startswith(("helical", "lockup", "not_conv",
                                                                 "sinusoidal", "torque",
                                                                 "tension", "hookload_"))
                            else x for x in (r["reasons"] or "").split(" | ") if x))
    out.print(t)
    if res.as_given_reasons:
        out.print("the case as given is infeasible too: " + "; ".join(
            x.split(": ")[0] for x in res.as_given_reasons), markup=False)
    best = res.best
    if best is None:
        out.print("no feasible candidate: every position breaks a constraint or a limit "
                  "(see 'why not')", markup=False)
        return
    where = fmt(best["position_m"], "length", units)
    if two:
        where += f" and {fmt(best['position2_m'], 'length', units)}"
    out.print(f"best {objective}: {fmt(best['objective'], kind, units)} with the AOT at {where} "
              f"from the bit (MD {fmt(best['md_m'], 'length', units)}, F = "
              f"{fmt(best['force_N'], 'force', units)}, f = {best['frequency_Hz']:g} Hz); as "
              f"given {fmt(res.as_given, kind, units)}, without AOT "
              + (fmt(res.baseline, kind, units) if np.isfinite(res.baseline) else
                 "unreachable" if objective == "wob" else "none (the limit holds at WOB 0)"),
              markup=False)
    c = res.check
    out.print("check: aotdrag run on the best case"
              + (" (at the last WOB below the limit)" if objective == "max_wob" else "")
              + f" gives hookload {fmt(c['hookload_N'], 'force', units)}, WOB "
              f"{fmt(c['wob_N'], 'force', units)}"
              + (", as found" if c["matches"] else " (differs from the search!)"),
              markup=False)
    out.print(f"why: {res.why}", markup=False)
    for w in res.warnings:
        out.print(f"warning [{w['code']}]: {w['message']}", markup=False)


def _optimize(case, changes, objective, lo, hi, min_inclination, n_positions, step, in_bha,
              shock_spacing, open_hole, screen, rerun, hookload, forces, frequencies, two):
    from ..analysis import optimize as opt
    c = load(case, changes)
    k = opt.aot_index(c)
    free_lo, free_hi = opt.free_range(c, k)
    a = quantity(lo[0], "length", lo[1])
    b = quantity(hi[0], "length", hi[1])
    for v, name in ((a, lo[1]), (b, hi[1])):
        if not free_lo - 1e-6 <= v <= free_hi + 1e-6 and name in ("--from", "--to"):
            raise InputError(f"{v:.2f} m from the bit is outside the positions the tool can "
                             f"take in this string: {free_lo:.2f} to {free_hi:.2f} m", name)
        if v < 0:
            raise InputError(f"must be >= 0, got {v:.2f} m", name)
    if not b > a:
        raise InputError(f"must be above {lo[1]} ({a:.1f} m), got {b:.1f} m", hi[1])
    if n_positions < 1:
        raise InputError(f"must be >= 1, got {n_positions}", "--positions")
    if rerun < 1:
        raise InputError(f"must be >= 1, got {rerun}", "--rerun")
    inc = quantity(min_inclination, "angle", "--min-inclination")
    spacing = quantity(shock_spacing, "length", "--shock-spacing")
    if not 0 <= inc <= np.pi:
        raise InputError(f"must be 0-180 deg, got {min_inclination!r}", "--min-inclination")
    if not spacing >= 0:
        raise InputError(f"must be a length >= 0, got {shock_spacing!r}", "--shock-spacing")
    k_ = opt.Constraints(min_above_bit=a, max_above_bit=b,
                         min_inclination=inc if inc > 0 else None, out_of_bha=not in_bha,
                         shock_spacing=spacing, open_hole=open_hole)
    grid = None
    if step:
        st = quantity(step, "length", "--step")
        if not st > 0:
            raise InputError("must be positive", "--step")
        grid = np.arange(max(a, free_lo), min(b, free_hi) + 1e-9, st)
        if not grid.size:
            raise InputError(f"no position between {a:.1f} and {b:.1f} m fits the string",
                             "--step")
    target = quantity(hookload, "force", "--hookload") if hookload else None
    if target is not None and not target > 0:   # a hook cannot push the string down
        raise InputError(f"a hookload must be > 0, got {hookload!r}", "--hookload")
    fs = aot_values(forces, "force", "--forces")
    fq = aot_values(frequencies, "frequency", "--frequencies")
    if grid is None:
        grid = opt.candidate_positions(c, n_positions, k_, k)
    with Reporter("optimize", "candidates", err) as rep:
        return opt.optimize_position(c, grid, objective=objective, hookload=target,
                                     forces=fs, frequencies=fq,
                                     positions2=grid if two else None, constraints=k_,
                                     screen=screen, rerun=rerun, progress=rep.update)
