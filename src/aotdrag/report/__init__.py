"""The well-plan report of a :class:`~aotdrag.analysis.plan.Plan`: one self-contained HTML
file and the same content as a paginated PDF.

:func:`write_report` lays out what :func:`aotdrag.analysis.plan.build` computed (it runs
no model) into ``out_dir``:

- ``report.html``: a table of contents; limits and warnings first; the inputs; the case's
  operation and every other one at the same bit depth; the broomstick; the AOT (its zone
  and the model choice in a sentence); field data and calibration when given; the
  paper's case-study figures for the case study; the dynamic comparison when asked; the
  glossary (λ, λ_F, "wave", ∞ ...) and the versions. Figures are embedded PNG;
- ``report.pdf``: the same document printed by WeasyPrint (A4, real tables, page numbers,
  the contents with page numbers). Without WeasyPrint (or its system libraries) the PDF is
  skipped and the report says so — never a crash;
- every figure as PNG and SVG, every table as CSV.

Nothing half-written: everything goes to a temporary folder inside ``out_dir`` first and
is moved into place when complete, ``report.html`` last.
"""

from __future__ import annotations

import base64
import datetime as _dt
import html
import io
import os
import shutil
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from ..analysis.plan import is_case_study
from ..io import dumps as _dumps
from . import tables as T
from .render import CSS, pdf_engine, write_pdf
from .rig import as_text, sheaves_block, sheaves_frame, tools_frame, tortuosity_text
from .tables import aot_table, results_table

__all__ = ["Report", "aot_table", "is_case_study", "results_table", "warnings_of",
           "write_report"]


def warnings_of(res, constants=None) -> list[str]:
    """The warnings the report gives for one :class:`~aotdrag.model.Result` (the model's
    own, then what the AOT data show), as plain sentences; runs no model."""
    from .. import aot as aot_mod
    from ..analysis import plan as plan_mod
    constants = constants or aot_mod.resolve_constants(
        (res.case.aot_options or {}).get("constants"))
    p = plan_mod.Plan(res.case, res, {res.case.operation.mode: res}, None, None, constants)
    found = plan_mod.model_warnings(res) + plan_mod.derived_warnings(p)
    return [w["message"] for w in plan_mod.dedupe(found)]


@dataclass
class Report:
    """What :func:`write_report` wrote: the HTML and PDF paths (``pdf`` None when skipped),
    the figure and table names, the section titles and notes (e.g. why no PDF)."""

    html: Path
    pdf: Path | None
    figures: list = field(default_factory=list)
    tables: list = field(default_factory=list)
    sections: list = field(default_factory=list)
    notes: list = field(default_factory=list)


class _Doc:
    """Blocks of the report collected in order, files written into ``tmp``."""

    def __init__(self, tmp: Path):
        self.tmp = tmp
        self.parts: list[str] = []
        self.toc: list[tuple[int, str, str]] = []
        self.figures: list[str] = []
        self.tables: list[str] = []

    def h(self, text, anchor, level=2):
        self.toc.append((level, anchor, text))
        self.parts.append(f'<h{level} id="{html.escape(anchor)}">{html.escape(text)}'
                          f"</h{level}>")

    def p(self, text, cls=None):
        c = f' class="{cls}"' if cls else ""
        self.parts.append(f"<p{c}>{html.escape(text)}</p>")

    def table(self, frame: pd.DataFrame, name: str, caption: str, csv_frame=None,
              wide=False, text=False):
        (csv_frame if csv_frame is not None else frame).to_csv(self.tmp / f"{name}.csv",
                                                               index=False)
        body = T._table_html(frame, caption)
        cls = " ".join(c for c, on in (("wide", wide), ("text", text)) if on)
        if cls:
            body = body.replace("<table", f'<table class="{cls}"', 1)
        self.parts.append(body)
        self.tables.append(name)

    def figure(self, fig, name: str, caption: str):
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=150, bbox_inches="tight")
        png = buf.getvalue()
        (self.tmp / f"{name}.png").write_bytes(png)
        fig.savefig(self.tmp / f"{name}.svg", format="svg", bbox_inches="tight")
        b64 = base64.b64encode(png).decode("ascii")
        self.parts.append(
            f'<figure id="fig-{html.escape(name)}"><img alt="{html.escape(caption)}" '
            f'src="data:image/png;base64,{b64}"><figcaption>{html.escape(caption)}'
            "</figcaption></figure>")
        self.figures.append(name)


def _toc_html(toc) -> str:
    items = []
    for level, anchor, text in toc:
        cls = "sub" if level > 2 else "top"
        items.append(f'<li class="{cls}"><a href="#{html.escape(anchor)}">'
                     f"{html.escape(text)}</a></li>")
    return '<nav class="toc"><h2>Contents</h2><ul>' + "".join(items) + "</ul></nav>"


def _summary(plan) -> str:
    res, case = plan.result, plan.case
    t = res.tnd
    q = T._q
    s = (f"{case.operation.mode.replace('_', ' ')} at a bit depth of "
         f"{q(res.mesh.bit_depth, 'length', 'si')} ({q(res.mesh.bit_depth, 'length', 'field')})"
         f": hookload {q(t.hookload, 'force', 'si')} ({q(t.hookload, 'force', 'field')}), WOB "
         f"{q(t.wob, 'force', 'si')}, surface torque {q(t.surface_torque, 'torque', 'si')}")
    if res.with_aot is not None:
        gain = res.with_aot.hookload - res.base.hookload
        s += (f"; the AOT changes the hookload by {q(gain, 'force', 'si')} "
              f"({q(gain, 'force', 'field')}) from {q(res.base.hookload, 'force', 'si')} "
              "without it")
    return s + "."


def _warnings_section(d: _Doc, plan):
    d.h("Limits and warnings", "warnings")
    if plan.warnings:
        d.parts.append('<div class="warn"><ul>' + "".join(
            f"<li><b>{html.escape(w['code'].replace('_', ' '))}</b>"
            + ("" if w["md_m"] is None else f" at {w['md_m']:,.0f} m MD")
            + f": {html.escape(w['message'])}</li>" for w in plan.warnings) + "</ul></div>")
    else:
        d.p("No warning: no lock-up, no buckling, the AOT works within the range of its model.")
    d.table(T.warnings_table(plan.warnings), "warnings", "Warnings (the same as a table)",
            csv_frame=pd.DataFrame(plan.warnings, columns=["code", "md_m", "message"]), text=True)
    lim = plan.limits
    if lim is not None:
        d.h("Operating limits", "limits", 3)
        _limits_block(d, lim)
    for note in plan.notes:
        d.p(note, cls="meta")


def _limits_block(d: _Doc, lim):
    """The operating limits of :func:`aotdrag.analysis.limits.limits`: the largest WOB with
    and without the AOT, what limits it and where, and the weight transfer."""
    from .. import plots
    rows = []
    for name, w in (("with the AOT", lim.with_aot), ("without the AOT", lim.without_aot)):
        if name == "with the AOT" and not lim.has_aot:
            continue
        rows.append({"string": name, "largest WOB (SI)": T._q(w.wob_N, "force", "si"),
                     "largest WOB (field)": T._q(w.wob_N, "force", "field"),
                     "limited by": (w.limited_by or "—").replace("_", " "),
                     "where (MD)": T._q(w.md_m, "length", "si"), "what it means": w.message})
    d.p(f"The largest WOB that can be put on the bit {lim.mode.replace('_', ' ')} at a bit "
        f"depth of {lim.bit_depth_m:,.0f} m (criterion: {lim.criterion.replace('_', ' ')}).")
    d.table(pd.DataFrame(rows), "limits", "Operating limits", text=True,
            csv_frame=pd.DataFrame([lim.with_aot.to_dict(), lim.without_aot.to_dict()]))
    d.figure(plots.weight_transfer(lim), "weight_transfer",
             "Weight transfer: surface hookload against WOB with and without the AOT")
    lim.weight_transfer.to_frame().to_csv(d.tmp / "weight_transfer.csv", index=False)


def _inputs_section(d: _Doc, plan):
    from .. import plots
    case = plan.case
    d.h("Inputs", "inputs")
    d.table(T.survey_summary(case), "inputs_survey", "Survey summary")
    d.p(tortuosity_text(case, "si"))
    marks = {f"{a.name} (AOT)": a.md_m for a in plan.result.aot if a.active}
    marks["bit"] = plan.result.mesh.bit_depth
    d.figure(plots.trajectory(case.survey, "si", title=f"{case.name}: trajectory",
                              marks=marks), "trajectory",
             "Trajectory: vertical section and plan view, with the bit and the AOT")
    d.table(T.wellbore_table(case), "inputs_wellbore", "Wellbore, from the surface down",
            csv_frame=T.wellbore_table(case, raw=True))
    d.table(T.string_table(case, "si"), "inputs_string_si",
            "Drill string, bit first (SI units)", csv_frame=T.string_table(case, "si", raw=True),
            wide=True)
    d.table(T.string_table(case, "field"), "inputs_string_field",
            "Drill string, bit first (field units)",
            csv_frame=T.string_table(case, "field", raw=True), wide=True)
    d.table(T.fluid_table(case), "inputs_fluid", "Fluid")
    d.table(T.operation_table(case), "inputs_operation", "Operation")
    d.table(T.model_table(case), "inputs_model", "Model")
    d.h("Rig: sheaves", "inputs-rig", 3)
    sheaves_block(d, case, sheaves_frame(case, plan.operations), "si", "sheaves")


def _results_section(d: _Doc, plan):
    from .. import plots
    res, case = plan.result, plan.case
    mode = case.operation.mode
    d.h("Results", "results")
    d.h(f"The case's operation: {plots.mode_label(mode)}", "results-case", 3)
    rt = T.results_table(res)
    d.table(rt[[c for c in rt.columns if "raw" not in c]], "results",
            f"{mode.replace('_', ' ')} at bit depth {res.mesh.bit_depth:,.1f} m "
            f"({res.tnd.model} string)", csv_frame=rt, wide=True)
    named = {"without AOT": res.base}
    if res.with_aot is not None:
        named["with AOT"] = res.with_aot
    d.figure(plots.profiles(named, "si", mode=mode,
                            title=f"{case.name}: {plots.mode_label(mode)} at bit depth "
                                  f"{res.mesh.bit_depth:,.0f} m"),
             "profiles", "Tension, torque (when rotating) and contact force along the string")
    res.tnd.to_frame().to_csv(d.tmp / "profile.csv", index=False)
    if res.with_aot is not None:
        res.base.to_frame().to_csv(d.tmp / "profile_without_aot.csv", index=False)
    _point_loads(d, res)
    d.h("Every operation at this bit depth", "operations", 3)
    d.p("Each operation with the case's string, hole and bit depth: tripping without WOB, "
        "rotating at the case's speed (60 rpm if none is given), sliding and drilling at the "
        "case's WOB and ROP.")
    d.table(T.operations_table(plan.operations), "operations", "Every operation", wide=True)
    d.figure(plots.operations(plan.operations, "si", highlight=mode,
                              title=f"{case.name}: every operation at bit depth "
                                    f"{res.mesh.bit_depth:,.0f} m"),
             "operations", "Tension and torque along the string for every operation")


def _point_loads(d: _Doc, res):
    """Side forces of full-gauge or contacting components (stiff string), with their
    build/drop (high side) and walk (right side) parts, when the model gives them."""
    loads = getattr(res.tnd, "point_loads", None)
    if not loads:
        return
    dicts = [p.to_dict() if hasattr(p, "to_dict") else dict(p) for p in loads]
    rows = [{"component": p["name"], "MD [m]": T._f(p["md_m"], 1),
             "side force [kN]": T._f(p["force_N"] / 1e3),
             "high side: build + / drop − [kN]": T._f(p["high_side_N"] / 1e3),
             "right side: walk right + / left − [kN]": T._f(p["right_side_N"] / 1e3)}
            for p in dicts]
    d.p("Wall forces on the bit and the BHA (stiff string). The high-side part pushes the "
        "bit to build (positive) or drop (negative), the right-side part to walk right "
        "(positive) or left.")
    d.table(pd.DataFrame(rows), "point_loads",
            "Side forces on the bit and the BHA: build/drop and walk parts",
            csv_frame=pd.DataFrame(dicts))


def _broomstick_section(d: _Doc, plan):
    from .. import plots
    if plan.broomstick is None:
        return
    d.h("Broomstick", "broomstick")
    d.p("Hookload and surface torque as the bit goes down, for tripping in and out and for "
        "rotating off bottom; each friction factor multiplies the friction of every hole "
        "section. Where tripping-in hookload falls to zero the string locks up.")
    field = plan.field_data if plan.field_data is not None and {
        "bit_depth_m", "hookload_N", "mode"} <= set(getattr(plan.field_data, "columns", [])) \
        else None
    rig = getattr(plan.case.limits, "rig_capacity", None) if plan.case.limits else None
    if field is not None:
        field = field.assign(surface_torque_N_m=field.get("torque_Nm"))
    d.figure(plots.broomstick(plan.broomstick, "si", title=plan.case.name, field=field,
                              limits={"hookload_N": rig},
                              aot=plots.broomstick_aot_text(plan.case, plan.broomstick)),
             "broomstick", "Broomstick: hookload and surface torque versus bit depth")
    d.table(T.broomstick_excerpt(plan.broomstick), "broomstick_excerpt",
            "Broomstick at selected bit depths", csv_frame=plan.broomstick, wide=True)
    flagged = T.broomstick_flags(plan.broomstick)
    if flagged:
        d.p(flagged)
    if plan.aot_sweep is not None and len(plan.aot_sweep):
        d.figure(plots.broomstick(plan.aot_sweep, "si", title=f"{plan.case.name}, sliding",
                                  aot=plots.broomstick_aot_text(plan.case, plan.aot_sweep)),
                 "slide_aot", "Sliding hookload versus bit depth with and without the AOT")
        plan.aot_sweep.to_csv(d.tmp / "slide_aot.csv", index=False)


def _aot_sentence(plan) -> str:
    case, res = plan.case, plan.result
    kinds = {"averaged": "the paper's averaged-friction model (Eq. 5-11): the AOT's "
                         "vibration lowers the friction where the pipe vibrates, by the "
                         "period average of the friction law",
             "wicks": "the Wicks et al. zone length L = 2 λ_F with the paper's averaging",
             "newman": "Newman's rule: no friction over the zone whose friction equals the "
                       "AOT's force",
             "uniform": "a uniform friction reduction over the whole string",
             "harmonic": "the frequency-domain solution of the axial vibration (no fitted "
                         "constants)",
             "hybrid": "the frequency-domain solution of the axial vibration (no fitted "
                       "constants), solved in time instead where the frequency domain is "
                       "outside its verified range (several tools, Eq. 1's static peak, "
                       "the string at rest, a near-bit quarter-wave resonance)"}
    s = [f"The AOT model is {kinds.get(case.aot_model, case.aot_model)}."]
    if res.aot_domain_text:
        s.append(f"Here it {res.aot_domain_text}.")
    for a in res.aot:
        if not a.active:
            s.append(f"{a.name} at {a.md_m:,.0f} m is switched off.")
        elif a.whole_string:
            s.append(f"{a.name} at {a.md_m:,.0f} m: the friction cannot stop the vibration, so "
                     "the whole string vibrates (zone length ∞) and friction is lowered "
                     "everywhere.")
        elif a.length_m:
            s.append(f"{a.name} at {a.md_m:,.0f} m MD ({res.mesh.bit_depth - a.md_m:,.0f} m "
                     f"above the bit) vibrates {a.length_m:,.0f} m of string, from "
                     f"{a.zone_top_m:,.0f} m to {a.zone_bottom_m:,.0f} m MD, in the "
                     f"{a.regime} regime; friction is lowered only there.")
    return " ".join(s)


def _aot_section(d: _Doc, plan):
    from .. import plots
    res = plan.result
    if not res.aot:
        return
    d.h("The AOT", "aot")
    d.p(_aot_sentence(plan))
    tools = tools_frame(res)
    d.table(as_text(tools, "si"), "tools", "Tools: position, frequency and force (from the tool "
            "sheet where given), pumps", csv_frame=tools, wide=True)
    d.table(T.aot_table(res), "aot", f"AOTs ({plan.case.aot_model} model); λ, λ_F, regime "
            "and ∞ are explained in the glossary", csv_frame=pd.DataFrame(
                [a.to_dict() for a in res.aot]), wide=True)
    if res.with_aot is not None:
        d.figure(plots.aot_friction(res, "si"), "aot_friction",
                 "Friction μ̄(x) and vibration amplitude U(x) over the AOT's zone, tension and "
                 "compressed / buckled lengths with and without the AOT")


def _field_section(d: _Doc, plan):
    from .. import plots
    if plan.field_data is None and plan.calibration is None:
        return
    d.h("Field data", "field")
    if plan.field_states is not None:
        d.figure(plots.field_log(plan.field_states), "field_log",
                 "The field log by rig state and its representative points")
    if plan.field_data is not None:
        pts = plan.field_data
        cols = [c for c in ("bit_depth_m", "mode", "hookload_N", "torque_Nm", "wob_N",
                            "state") if c in pts.columns]
        shown = pts[cols].head(30).copy()
        for c in cols:
            if c.endswith(("_N", "_Nm")):
                shown[c] = (shown[c] / 1e3).map(T._f)
            elif c.endswith("_m"):
                shown[c] = shown[c].map(lambda v: T._f(v, 1))
        shown = shown.rename(columns=lambda c: c.replace("_Nm", " [kN·m]").replace(
            "_N", " [kN]").replace("_m", " [m]").replace("_", " "))
        d.table(shown, "field_points", f"Field points ({len(pts)}; the first 30)",
                csv_frame=pts)
    cal = plan.calibration
    if cal is None:
        return
    d.p(f"Friction calibrated to {cal.n_points} points ({cal.n_rejected} rejected as "
        f"outliers): RMS hookload residual {T._q(cal.rms_residual_N, 'force', 'si')}.")
    d.table(pd.DataFrame([{"kind": s.kind, "top [m]": T._f(s.top_m, 0),
                           "bottom [m]": T._f(s.bottom_m, 0),
                           "friction": T._f(s.friction, 3),
                           "95 % interval": "—" if not s.ci95 else
                           f"{T._f(s.ci95[0], 3)} – {T._f(s.ci95[1], 3)}",
                           "identified": "yes" if s.identified else "no"}
                          for s in cal.sections]),
            "calibration", "Calibrated friction per hole section",
            csv_frame=pd.DataFrame([s.to_dict() for s in cal.sections]))
    d.figure(plots.field_broomstick(cal), "field_broomstick",
             "Field points against the case as given and as calibrated")
    d.figure(plots.field_residuals(cal), "field_residuals",
             "Residuals of the calibrated model against bit depth")


def _case_study_section(d: _Doc, plan):
    from .. import plots
    from ..analysis import casestudy as cs
    s = plan.case_study
    if s is None:
        return
    d.h("Case study: the paper's Figs. 11–13", "case-study")
    d.p("BHA #1 (Table 2, no AOT) above 4,788 m, BHA #2 (Table 3, AOT 20 klbf at 15 Hz, 632 m "
        "above the bit) below; slide drilling at the case's WOB and ROP. The paper's field "
        "data are not published and are not shown.")
    d.figure(plots.fig11(s.fig11), "fig11", "Fig. 11: surface tension versus bit depth along "
             "the lateral (sliding), with the AOT of BHA #2 off and on")
    d.table(T._fig11_excerpt(s.fig11.frame), "fig11_excerpt", "Fig. 11 at selected bit depths",
            csv_frame=s.fig11.frame)
    d.figure(plots.fig12b(s.fig12b), "fig12b", "Fig. 12(b): hookload band for friction "
             "factors 0.8–1.2, AOT off and on")
    bw = cs.band_width(s.fig12b.frame)
    bw = bw[bw["bit_depth_m"] >= cs.SWITCH_DEPTH]
    s.fig12b.frame.to_csv(d.tmp / "fig12b.csv", index=False)
    d.table(T._band_excerpt(bw), "fig12b_spread", "Fig. 12(b): spread of the hookload over "
            "the friction factors (max − min), below the switch depth", csv_frame=bw)
    d.figure(plots.fig13(s.fig13), "fig13", "Fig. 13: tension along the string for "
             "excitation forces 0–20 klbf at 20 ft/h (solid) and 60 ft/h (dashed)")
    s.fig13.frame.to_csv(d.tmp / "fig13_tension.csv", index=False)
    d.table(cs.buckling_table(s.fig13.table), "fig13_lengths", "Fig. 13: hookload, compressed "
            "and buckled lengths for each force and ROP", csv_frame=s.fig13.table, wide=True)


def _dynamic_section(d: _Doc, plan):
    from .. import plots
    from ..analysis.plan import model_label
    comp = plan.dynamic
    if comp is None:
        return
    own = model_label(plan.case.aot_model, plan.case.aot_options, plan.case.operation)
    d.h(f"Dynamic model vs the {own} model", "dynamic")
    d.p(f"The case's AOT model ({own}: the T&D with its μ̄(x)) against the 1D axial "
        "dynamics (Eq. 3) coupled to the T&D at the case's bit depth "
        "(docs/dynamics-string.md).")
    row = getattr(comp, "row", None)
    row = row.to_dict() if hasattr(row, "to_dict") else row
    if isinstance(row, dict):
        d.table(T._dynamic_rows(row, own), "dynamic_compare",
                f"Dynamic vs {own} (the case's model)", csv_frame=pd.DataFrame([row]))
    models = plan.aot_models
    if models:
        d.p("Every AOT model at the same bit depth against the coupled axial dynamics: the "
            "paper's averaged model (Eq. 5-11) and the frequency-domain (harmonic) model "
            "with one and with three harmonics; the case's own model is marked. Run times "
            "of the models are model.run on a warm mesh; of the dynamics, every dynamic run "
            "of the coupling.")
        d.table(T.models_table(models, "si"), "aot_models",
                "AOT models against the coupled dynamics (SI units)",
                csv_frame=pd.DataFrame(models).assign(
                    warnings=lambda f: f["warnings"].map(";".join)), wide=True)
        d.table(T.models_table(models, "field"), "aot_models_field",
                "AOT models against the coupled dynamics (field units)", wide=True)
    if isinstance(row, dict):
        (d.tmp / "dynamic_compare.json").write_text(_dumps(
            {"case": plan.case.name, "aot_model": own, "bit_depth_m": comp.bit_depth,
             "row": row, "models": models or []}, indent=1), encoding="utf-8")
    try:
        d.figure(plots.dynamic_tension(comp), "dynamic_tension",
                 f"Tension along the string: no AOT, {own} model and dynamics")
        d.figure(plots.dynamic_envelope(comp), "dynamic_envelope",
                 f"Vibration amplitude of the dynamics against U(x) of the {own} model")
    except (AttributeError, KeyError, TypeError) as exc:  # a partial comparison object
        d.p(f"The dynamic figures could not be drawn: {exc}")


def _closing(d: _Doc, plan):
    d.h("Glossary", "glossary")
    d.table(T.glossary_table(), "glossary", "Terms used in this report", text=True)
    d.h("Model and constants", "versions")
    d.table(T.versions_table(plan.constants), "versions", "Versions and Eq. 11 constants")
    if plan.constants.derivation:
        d.parts.append("<details><summary>Derivation of the constants</summary><p>"
                       f"{html.escape(plan.constants.derivation)}</p></details>")


def _staging(out_dir, pdf: bool):
    """``out_dir`` (made), a staging folder inside it, the PDF engine (None when ``pdf``
    is False or none is found) and the notes list, saying why when a PDF was asked for
    and cannot be made."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".tmp-report-", dir=out_dir))
    notes = []
    engine, why = pdf_engine() if pdf else (None, "PDF not asked for")
    if pdf and engine is None:
        notes.append(f"PDF not written: {why}")
    return out_dir, tmp, engine, notes


def _publish(tmp: Path, out_dir: Path, doc: str, engine, stem: str, title: str, notes):
    """Write ``{stem}.html`` (and ``{stem}.pdf`` with ``engine``) into ``tmp``, give every
    file the umask's mode and move them into ``out_dir``, the HTML last (a stale PDF is
    removed). Returns the PDF's path or None; a PDF failure goes to ``notes``."""
    (tmp / f"{stem}.html").write_text(doc, encoding="utf-8")
    pdf_path = None
    if engine is not None:
        err = write_pdf(engine, doc, tmp / f"{stem}.pdf", title=title)
        if err is None:
            pdf_path = out_dir / f"{stem}.pdf"
        else:
            notes.append(f"PDF not written: {err}")
    mask = os.umask(0)
    os.umask(mask)
    for p in tmp.iterdir():
        os.chmod(p, 0o666 & ~mask)
    for name in sorted(p.name for p in tmp.iterdir() if p.name != f"{stem}.html"):
        os.replace(tmp / name, out_dir / name)
    os.replace(tmp / f"{stem}.html", out_dir / f"{stem}.html")
    if pdf_path is None:
        (out_dir / f"{stem}.pdf").unlink(missing_ok=True)  # never a stale PDF
    return pdf_path


def write_report(plan, out_dir, pdf=True) -> Report:
    """Write the report of ``plan`` (:func:`aotdrag.analysis.plan.build`) into ``out_dir``;
    ``pdf=False`` skips the PDF. Returns a :class:`Report`."""
    from .. import __version__
    t0 = time.perf_counter()
    case = plan.case
    out_dir, tmp, engine, notes = _staging(out_dir, pdf)
    try:
        d = _Doc(tmp)
        _warnings_section(d, plan)
        _inputs_section(d, plan)
        _results_section(d, plan)
        _broomstick_section(d, plan)
        _aot_section(d, plan)
        _field_section(d, plan)
        _case_study_section(d, plan)
        _dynamic_section(d, plan)
        _closing(d, plan)
        now = _dt.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")
        head = [f"<h1>{html.escape(case.name)}</h1>",
                (f'<p class="meta">aotdrag {html.escape(__version__)} — generated {now} — '
                f"case {html.escape(Path(case.source).name if case.source else 'in memory')} — "
                 "model time "
                f"{plan.timings.get('total_s', 0):.1f} s</p>"),
                f'<p class="summary">{html.escape(_summary(plan))}</p>']
        description = getattr(case, "description", None)
        if description:
            head.append(f'<p class="meta">{html.escape(str(description))}</p>')
        head += [f'<p class="meta">{html.escape(n)}</p>' for n in notes]
        doc = ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
               f"<title>{html.escape(case.name)} — aotdrag report</title>"
               f"<style>{CSS}</style></head><body>\n" + "\n".join(head) + _toc_html(d.toc)
               + "\n".join(d.parts) + "\n</body></html>\n")
        pdf_path = _publish(tmp, out_dir, doc, engine, "report", case.name, notes)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    plan.timings["report_s"] = time.perf_counter() - t0
    return Report(out_dir / "report.html", pdf_path, d.figures, d.tables,
                  [t for _, _, t in d.toc], notes)
