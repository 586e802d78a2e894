"""The report's section "The AOT models against the coupled dynamics": how each AOT model
did on the measured wells (:mod:`aotdrag.aot.models.accuracy`, the file shipped with the
package) in the categories this case falls in (its number of running tools, Eq. 1's static
peak or not, at rest, near-bit, mode), which model the case uses, and the distribution of
the errors per model. Runs no model."""

from __future__ import annotations

import math

import pandas as pd

from ..aot.models import accuracy
from ..errors import InputError

TITLE = "The AOT models against the coupled dynamics"


def case_summary(case, frame=None) -> tuple[dict, pd.DataFrame]:
    """``(categories, summary)`` of ``case``: its categories
    (:func:`~aotdrag.aot.models.accuracy.case_categories`) and the accuracy summary of the
    measured wells (``frame``; default the shipped file) over ``all`` and each of them."""
    frame = accuracy.load() if frame is None else frame
    cats = accuracy.case_categories(case)
    return cats, accuracy.summary(frame, only=accuracy.labels(cats))


def _pct(v) -> str:
    return "—" if v is None or not math.isfinite(v) else f"{v:.1f}"


def summary_table(summary: pd.DataFrame, own=None) -> pd.DataFrame:
    """The summary as a text table: one row per category, per model "within 5 %" (as
    ``k/n``), the median and the largest |error| (%); the case's own model marked."""
    rows = []
    for cat, g in summary.groupby("category", sort=False):
        row = {"category": cat, "wells": int(g["wells"].max())}
        for r in g.itertuples():
            m = f"{r.model} (this case)" if r.model == own else r.model
            row[f"{m}: within {accuracy.TOLERANCE_PCT:g} %"] = f"{r.within}/{r.wells}"
            row[f"{m}: median |error| [%]"] = _pct(r.median_abs_error_pct)
            row[f"{m}: max |error| [%]"] = _pct(r.max_abs_error_pct)
        rows.append(row)
    return pd.DataFrame(rows)


def verdict(summary: pd.DataFrame, own: str, n_like: int, like_errors) -> str:
    """What the table says of the case's own model, in words."""
    mine = summary[summary["model"] == own]
    if mine.empty:
        measured = ", ".join(dict.fromkeys(summary["model"]))
        return (f"This case uses the {own} model, which was not measured against the "
                f"dynamics; the measured models are {measured}.")
    tol = accuracy.TOLERANCE_PCT
    parts = []
    for r in mine.itertuples():
        if r.category == "all":
            continue
        if r.wells == 0:
            parts.append(f"no measured well is in “{r.category}”")
        else:
            parts.append(f"{r.category}: {r.within}/{r.wells} within {tol:g} % (max "
                         f"{_pct(r.max_abs_error_pct)} %)")
    total = mine[mine["category"] == "all"].iloc[0]
    s = (f"This case uses the {own} model. Over every measured well it was within "
         f"{tol:g} % of the coupled dynamics on {total.within} of {total.wells} (median "
         f"|error| {_pct(total.median_abs_error_pct)} %, max "
         f"{_pct(total.max_abs_error_pct)} %); in the categories of this case: "
         + "; ".join(parts) + ".")
    if n_like:
        e = [abs(x) for x in like_errors if math.isfinite(x)]
        inside = sum(x <= tol for x in e)
        s += (f" {n_like} measured well(s) share every one of these categories; there the "
              f"{own} model was within {tol:g} % on {inside} of {len(e)}"
              + (f" (max {max(e):.1f} %)." if e else "."))
    else:
        s += " No measured well shares every one of these categories."
    return s


def section(d, plan):
    """Write the section into the report ``d`` (the report's document) for ``plan``."""
    from .. import plots
    case = plan.case
    if not case.has_active_aot:
        return
    d.h(TITLE, "aot-accuracy")
    try:
        frame = accuracy.load()
        cats, summ = case_summary(case, frame)
    except (OSError, InputError) as exc:
        d.p(f"The measured accuracy of the AOT models could not be read: {exc}", cls="meta")
        return
    if cats["tools"] == 0:
        d.p("No AOT runs in this operation (pumps off or every tool switched off): the "
            "models are not compared.")
        return
    own = case.aot_model
    like = accuracy.like(frame, cats)
    own_like = frame[like & (frame["model"] == own)]["error_pct"].astype(float)
    d.p("How the AOT models' hookload gain compares with the 1D axial dynamics (Eq. 3) "
        "coupled to the T&D (the mean-field fixed point of `aotdrag dynamic`), measured on "
        f"{frame['well'].nunique()} wells (generated families and the paper's case study); "
        "the error is in % of the dynamics' gain. A well counts in every category it carries; the table keeps the categories "
        "of this case: " + ", ".join(accuracy.labels(cats)[1:]) + ".")
    d.p(verdict(summ, own, int((like & (frame["model"] == own)).sum()), own_like))
    d.table(summary_table(summ, own), "aot_accuracy",
            "AOT models against the coupled dynamics, in this case's categories",
            csv_frame=summ, wide=True)
    d.figure(plots.model_accuracy(frame, own=own, like=like), "aot_accuracy",
             "Error of each AOT model's hookload gain against the coupled dynamics, every "
             f"measured well; the ±{accuracy.TOLERANCE_PCT:g} % band shaded, the axis "
             "logarithmic beyond ±10 %")
    prov = frame.attrs.get("provenance", {})
    d.p(f"Measured by {prov.get('command', 'benchmarks/bench_every_well.py')} at commit "
        f"{prov.get('commit', '?')} ({prov.get('date', '?')}); families: "
        f"{prov.get('families', '?')}; left out: {prov.get('left out', '-')}. Data: "
        "aotdrag/data/aot_model_accuracy.csv (docs/aot-models.md).", cls="meta")
