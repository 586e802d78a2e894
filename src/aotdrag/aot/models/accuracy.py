"""How the AOT models did against the coupled axial dynamics, as data (issue 20).

``aotdrag/data/aot_model_accuracy.csv`` holds one row per generated well and AOT model
(``benchmarks/bench_every_well.py --csv``): the hookload gain of the model and of the
coupled time-domain dynamics (Eq. 3 with the mean-field coupling of
``analysis.validation.compare_depth``, the reference), the error in % of the dynamic gain,
the model's warning codes, the times, and the categories of the well that the accuracy
depends on (tools, Eq. 1's static peak, at rest, near-bit, mode). A provenance header of
``# key: value`` lines says the commit, date, command and families it was measured with.

:func:`load` reads it, :func:`summary` counts it per model and category (wells, within 5 %,
median and max of |error|), :func:`case_categories` gives the categories of a case so a
report can show how its model did on cases like it. Pure functions; no model is run.
"""

from __future__ import annotations

import io
import math
from importlib import resources

import numpy as np
import pandas as pd

#: The shipped measurement (``aotdrag/data``).
DATA_FILE = "aot_model_accuracy.csv"

#: Columns of the file, in order (SI: N, s, m; ``error_pct`` = 100 (model − dynamic gain) /
#: dynamic gain; ``warnings``: the model's codes joined by ``;``).
COLUMNS = ("well", "family", "holdout", "tools", "static_peak", "at_rest", "near_bit",
           "lowest_tool_m", "mode", "hole", "hookload_static_N", "gain_frictionless_N",
           "gain_dynamic_N", "dynamic_converged", "time_dynamic_s", "model", "gain_model_N",
           "error_pct", "warnings", "time_model_s")

#: The categories a summary is taken over by default (columns of the file).
CATEGORY_COLUMNS = ("tools", "static_peak", "at_rest", "near_bit", "mode")

#: Within this error (%) of the dynamic gain a model is counted as right.
TOLERANCE_PCT = 5.0

#: A tool lower than this above the bit (m) is "near-bit".
NEAR_BIT_M = 100.0

_BOOL = ("holdout", "static_peak", "at_rest", "near_bit", "dynamic_converged")


def case_categories(case) -> dict:
    """The categories of ``case`` (a :class:`~aotdrag.case.Case`) at its operation's bit
    depth, as the columns of the accuracy file.

    ``tools``: AOTs that run (active, force > 0, pumps on); ``static_peak``: a hole section
    the string is in has mu_s > mu_d (Eq. 1's peak); ``at_rest``: the string neither moves
    axially nor rotates; ``near_bit`` / ``lowest_tool_m``: the lowest running tool's middle
    less than :data:`NEAR_BIT_M` above the bit / its height (m); ``mode``: the operation
    (``ream`` for a trip with rotation); ``hole``: the diameter at the bit (``8.5in``)."""
    op = case.operation
    comps = case.string.components
    lengths = np.asarray(case.string.lengths(op.bit_depth), dtype=float)
    below = np.cumsum(lengths) - lengths
    heights = [float(below[k] + lengths[k] / 2) for k, c in enumerate(comps)
               if c.aot is not None and c.aot.active and c.aot.force > 0 and lengths[k] > 0
               and op.pumps_on]
    peak = any(s.mu_s > s.mu_d for s in case.wellbore.sections if s.top < op.bit_depth)
    mode = "ream" if op.tripping and op.rpm > 0 else op.mode
    hole = float(case.wellbore.properties(np.array([op.bit_depth]))["diameter"][0])
    lowest = min(heights) if heights else math.nan
    return {"tools": len(heights), "static_peak": bool(peak),
            "at_rest": bool(op.axial_speed == 0 and not op.rotary_speed > 0),
            "near_bit": bool(lowest < NEAR_BIT_M), "lowest_tool_m": lowest, "mode": mode,
            "hole": f"{hole / 0.0254:.4g}in"}


def label(column: str, value) -> str:
    """The category's name in tables: ``tools`` 2 → ``2 tools``, ``static_peak`` → ``static
    peak (mu_s > mu_d)`` or ``Coulomb (mu_s = mu_d)``, ``mode`` → ``mode: slide``."""
    if column == "tools":
        return f"{int(value)} tool" + ("" if int(value) == 1 else "s")
    if column == "static_peak":
        return "static peak (mu_s > mu_d)" if value else "Coulomb (mu_s = mu_d)"
    if column == "at_rest":
        return "at rest (no axial motion, no rotation)" if value else "moving or rotating"
    if column == "near_bit":
        return (f"near-bit (lowest tool < {NEAR_BIT_M:g} m above the bit)" if value
                else f"lowest tool >= {NEAR_BIT_M:g} m above the bit")
    if column == "holdout":
        return "hold-out families" if value else "training families"
    return f"{column}: {value}"


def labels(row, columns=CATEGORY_COLUMNS) -> list[str]:
    """``["all", ...]``: the category names of one row (a mapping with the ``columns``,
    e.g. :func:`case_categories` of a case)."""
    return ["all", *(label(c, row[c]) for c in columns)]


def read(text: str) -> pd.DataFrame:
    """The accuracy table of ``text`` (the CSV with its ``# key: value`` header); the
    header as ``frame.attrs["provenance"]`` (a dict)."""
    lines = text.splitlines()
    k = 0
    provenance = {}
    while k < len(lines) and lines[k].startswith("#"):
        key, sep, value = lines[k][1:].partition(":")
        if sep:
            provenance[key.strip()] = value.strip()
        k += 1
    frame = pd.read_csv(io.StringIO("\n".join(lines[k:])), keep_default_na=False,
                        na_values=[""])
    missing = [c for c in COLUMNS if c not in frame.columns]
    if missing:
        from ...errors import InputError
        raise InputError(f"the accuracy table lacks the columns {', '.join(missing)}",
                         missing[0])
    for c in _BOOL:
        frame[c] = frame[c].map(lambda v: str(v).strip().lower() in ("true", "1"))
    frame["warnings"] = frame["warnings"].fillna("").astype(str)
    frame.attrs["provenance"] = provenance
    return frame


def load(path=None) -> pd.DataFrame:
    """The accuracy table of ``path`` (default: the one shipped, :data:`DATA_FILE`)."""
    if path is None:
        text = resources.files("aotdrag").joinpath("data", DATA_FILE).read_text(
            encoding="utf-8")
    else:
        from ...io import read_text
        text = read_text(path)
    return read(text)


def to_text(frame: pd.DataFrame, provenance: dict) -> str:
    """``frame`` (the :data:`COLUMNS`) as the CSV text :func:`read` reads, the
    ``provenance`` as its header."""
    head = "".join(f"# {k}: {' '.join(str(v).split())}\n" for k, v in provenance.items())
    return head + frame.loc[:, list(COLUMNS)].to_csv(index=False, float_format="%.8g",
                                                     lineterminator="\n")


def errors(frame: pd.DataFrame) -> pd.Series:
    """|error| (%) of each row (NaN where the model or the dynamics failed)."""
    return frame["error_pct"].astype(float).abs()


def summary(frame: pd.DataFrame, columns=CATEGORY_COLUMNS, only=None,
            tolerance=TOLERANCE_PCT) -> pd.DataFrame:
    """Per model and category: ``wells`` (rows with an error), ``within`` (|error| <=
    ``tolerance`` %), ``median_abs_error_pct``, ``max_abs_error_pct`` and ``warned`` (rows
    whose model said a warning). A row counts in ``all`` and in one category of each of
    ``columns``; ``only``: these category names, in their order (e.g. :func:`labels` of a
    case). Otherwise ``all`` first, then each of ``columns``; models in the file's order."""
    models = list(dict.fromkeys(frame["model"]))
    rows = []
    order = ["all"] + [label(c, v) for c in columns
                       for v in sorted(frame[c].dropna().unique(), key=_sort_key)]
    if only is not None:     # in the order given; a category no well is in has 0 wells
        order = list(dict.fromkeys(only))
    for cat in order:
        for m in models:
            sel = frame[frame["model"] == m]
            mask = np.ones(len(sel), bool) if cat == "all" else np.array(
                [cat in labels(r, columns) for r in sel.to_dict("records")], bool)
            e = errors(sel[mask]).to_numpy()
            warned = sel[mask]["warnings"].astype(str).str.len().gt(0)
            e = e[np.isfinite(e)]
            rows.append({"model": m, "category": cat, "wells": int(e.size),
                         "within": int(np.sum(e <= tolerance)),
                         "median_abs_error_pct": float(np.median(e)) if e.size else math.nan,
                         "max_abs_error_pct": float(np.max(e)) if e.size else math.nan,
                         "warned": int(warned.sum())})
    return pd.DataFrame(rows, columns=["model", "category", "wells", "within",
                                       "median_abs_error_pct", "max_abs_error_pct", "warned"])


def like(frame: pd.DataFrame, categories: dict, columns=CATEGORY_COLUMNS) -> pd.Series:
    """Rows of ``frame`` in every category of ``categories`` (:func:`case_categories`)."""
    mask = pd.Series(True, index=frame.index)
    for c in columns:
        mask &= frame[c] == categories[c]
    return mask


def _sort_key(v):
    return (0, float(v), "") if isinstance(v, (int, float, np.integer, np.floating)) \
        else (1, 0.0, str(v))
