"""``aotdrag run``: hookload, WOB and surface torque of a case, with and without its AOTs."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer
from rich.table import Table

from ._common import (
    BitDepth,
    Force,
    Mode,
    Set,
    Units,
    Wob,
    check_units,
    fmt,
    load,
    out,
    output_dir,
    overrides,
)

CaseArg = Annotated[str, typer.Argument(help="Case file (YAML) or bundled example name.")]


def run(case: CaseArg,
        json_: Annotated[bool, typer.Option("--json",
                                            help="Print the result as one JSON object.")] = False,
        out_dir: Annotated[Path | None, typer.Option(
            "--out", help="Write figures, CSV, JSON here.")] = None,
        units: Units = "si", bit_depth: BitDepth = None, wob: Wob = None, mode: Mode = None,
        set_: Set = None, force: Force = False):
    """Run a case: hookload, WOB, surface torque (with and without AOT), profiles, and the
    AOT model used. A case whose run would need more memory or time than the machine has
    is refused before it starts, with the estimate (``--force`` runs it anyway)."""
    from .. import model
    from ..io import dumps
    units = check_units(units)
    with output_dir(out_dir, "run") as staged:   # --out checked before any work
        c = load(case, overrides(bit_depth, wob, mode, set_), force=force)
        res = model.run(c)
        d = res.to_dict()
        if staged.path is not None:
            write_outputs(res, staged.path, units)
    # Printed once the outputs are in place: a failed --out leaves no JSON behind.
    if json_:
        sys.stdout.write(dumps(d) + "\n")
    else:
        print_summary(res, units)
        print_warnings(res)
        if out_dir is not None:
            out.print(f"outputs written to {out_dir}/")


def print_summary(res, units):
    t = Table(title=f"{res.case.name} — {res.case.operation.mode} at bit depth "
                    f"{fmt(res.mesh.bit_depth, 'length', units)} ({res.tnd.model} string, "
                    f"pumps {res.to_dict()['pumps']})")
    t.add_column("")
    cols = [("without AOT", res.base)] + ([("with AOT", res.with_aot)] if res.with_aot else [])
    for name, _ in cols:
        t.add_column(name, justify="right")
    if res.with_aot:
        t.add_column("change", justify="right")
    rows = [("hookload", "hookload", "force"), ("WOB", "wob", "force"),
            ("surface torque", "surface_torque", "torque"),
            ("compressed length", "compressed_length", "length"),
            ("buckled length", "buckled_length", "length")]
    for label, attr, kind in rows:
        vals = [getattr(r, attr) for _, r in cols]
        cells = [fmt(v, kind, units) for v in vals]
        if res.with_aot:
            cells.append(fmt(vals[1] - vals[0], kind, units))
        t.add_row(label, *cells)
    out.print(t)
    if (drag := res.tnd.viscous) is not None:   # the mud's drag on the trip (tnd.viscous)
        out.print(f"mud drag on the trip: {fmt(drag.total, 'force', units)} along the string, "
                  f"{'surge' if drag.surge_pressure > 0 else 'swab'} pressure at the bit "
                  f"{fmt(abs(drag.surge_pressure), 'pressure', units)}", markup=False)
    if res.with_aot is not None or res.case.has_active_aot:   # pumps off: said below
        where = f"; {res.aot_domain_text}" if res.aot_domain_text else ""
        out.print(f"AOT model: {model_label(res.to_dict()['aot_model'])}{where}",
                  markup=False)
    for a in res.aot:
        if not a.active and a.inactive_reason:
            out.print(f"AOT {a.name}: does nothing ({a.inactive_reason})", markup=False)
        if a.active and a.length_m:
            out.print(f"AOT {a.name} at MD {fmt(a.md_m, 'length', units)}: "
                      f"F = {fmt(a.force_N or 0.0, 'force', units)} at {a.frequency_Hz or 0:g} "
                      f"Hz, L = {fmt(a.length_m, 'length', units)}, "
                      f"u_max = {a.u_max_m * 1e3:.2f} mm, regime {a.regime}", markup=False)


def model_label(settings: dict) -> str:
    """One line for an ``aot_model`` entry of ``run --json``: ``harmonic (3 harmonics,
    eta 0.05)``, ``averaged (Eq. 5-11; linear profile, balance cut, shipped constants)``."""
    kind = settings.get("kind")
    if kind == "hybrid":
        return (f"hybrid (frequency domain, {settings.get('harmonics')} harmonic"
                f"{'s' if settings.get('harmonics') != 1 else ''}, eta {settings.get('eta')}; "
                "in time outside its range)")
    if kind == "harmonic":
        return (f"harmonic (frequency domain, {settings.get('harmonics')} harmonic"
                f"{'s' if settings.get('harmonics') != 1 else ''}, eta {settings.get('eta')})")
    if kind in ("averaged", "wicks"):
        eq = "Eq. 5-11" if kind == "averaged" else "Wicks"
        return (f"{kind} ({eq}; {settings.get('profile')} profile, {settings.get('cut')} cut, "
                f"{settings.get('constants')} constants)")
    if kind == "uniform":
        return f"uniform (friction x {settings.get('factor')})"
    return str(kind)


#: Colour of each warning code: lock-up and broken limits red, buckling yellow.
WARNING_STYLE = {"lockup": "bold red", "not_converged": "bold red", "torque_limit": "red",
                 "tension_limit": "red", "hookload_limit": "red",
                 "helical_buckling": "yellow", "sinusoidal_buckling": "yellow",
                 "aot_model_fallback": "yellow", "aot_model_limit": "yellow"}


def print_warnings(res, console=None):
    """The warnings of a :class:`~aotdrag.model.Result`, coloured by severity (with the
    AOTs, then the ones without them that differ); nothing when there are none."""
    console = console or out
    groups = [("", res.warnings)]
    if res.with_aot is not None:
        mine = {w.code for w in res.warnings}
        groups.append(("without AOT: ", [w for w in res.base_warnings
                                         if w.code not in mine or w.code == "lockup"]))
    for prefix, warnings in groups:
        for w in warnings:
            console.print(f"warning [{w.code}] {prefix}", style=WARNING_STYLE.get(w.code, "red"),
                          end="", markup=False, highlight=False)
            console.print(w.message, markup=False, highlight=False)


def write_outputs(res, out_dir: Path, units="si"):
    """JSON, CSV, figures and ``results.xlsx`` (:mod:`aotdrag.report.workbook`) of a
    :class:`~aotdrag.model.Result` into ``out_dir``.

    ``units="field"``: ``result.json``, the CSVs and the workbook in field units, the unit in every name
    (``hookload_klbf``, ``md [ft]``), with ``"units": "field"`` in the JSON; ``"si"``: the
    names of the JSON contract (``hookload_N``, ``md_m``). ``--json`` on stdout is always SI.
    """
    from .. import plots
    from ..io import write_frame, write_json
    from ..units import frame_in_units, keys_in_units
    out_dir = Path(out_dir)
    d = keys_in_units(res.to_dict(), units)
    write_json(out_dir / "result.json", {"units": units, **d})
    write_frame(out_dir / "profile.csv", frame_in_units(res.tnd.to_frame(), units))
    if res.with_aot is not None:
        write_frame(out_dir / "profile_without_aot.csv",
                    frame_in_units(res.base.to_frame(), units))
    mode = res.case.operation.mode
    aot_md = {f"{a.name} (AOT)": a.md_m for a in res.aot if a.active}
    plots.save(plots.trajectory(res.case.survey, units, marks={**aot_md,
                                                               "bit": res.mesh.bit_depth},
                                title=f"{res.case.name}: trajectory"),
               out_dir / "trajectory")
    named = {"without AOT": res.base}
    if res.with_aot is not None:
        named["with AOT"] = res.with_aot
    plots.save(plots.limit_lines(plots.profiles(
        named, units, mode=mode, title=f"{res.case.name}: {plots.mode_label(mode)} at bit "
                                       f"depth {fmt(res.mesh.bit_depth, 'length', units)}"),
        res, units), out_dir / "profiles")
    if res.with_aot is not None:
        plots.save(plots.aot_friction(res, units), out_dir / "aot_friction")
    from ..io import write_workbook
    from ..report.workbook import result_sheets
    write_workbook(out_dir / "results.xlsx", result_sheets(res, units))
