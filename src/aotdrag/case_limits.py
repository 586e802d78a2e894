"""The case file's ``limits:`` block (what the string and the rig can take), its schema
and its conversion to :class:`aotdrag.tnd.checks.Limits` (kept out of :mod:`aotdrag.case`,
which holds the rest of the schema)."""

from __future__ import annotations

from typing import Literal

from .case_trajectory import Q
from .case_trajectory import Strict as _Strict
from .errors import InputError
from .io import dotted as _dotted
from .io import line_of as _line_of

__all__ = ["LimitsIn", "limits_of"]


class LimitsIn(_Strict):
    """``limits:`` what the string and the rig can take; every key optional. A quantity, or
    per component ``{<component name>: quantity, default: quantity}``."""

    makeup_torque: Q | dict[str, Q] | None = None
    yield_strength: Q | dict[str, Q] | None = None
    grade: str | dict[str, str] | None = None        # API 5DP: E-75 X-95 G-105 S-135 ...
    design_factor: float = 1.0
    overpull_margin: Q = 0.0
    rig_capacity: Q | None = None
    min_hookload: Q = 0.0
    criterion: Literal["helical", "sinusoidal", "lockup", "hookload"] = "helical"


def limits_of(raw: LimitsIn | None, q, names, source, doc):
    """The case's ``limits:`` block in SI (:class:`~aotdrag.tnd.checks.Limits`), None if
    absent. ``q(value, kind, *path)`` converts one quantity; ``names``: component names."""
    if raw is None:
        return None
    from .tnd import checks

    def per_component(value, kind, key, convert=None):
        if value is None:
            return None, ()
        convert = convert or (lambda v, *path: q(v, kind, *path))
        if not isinstance(value, dict):
            return convert(value, "limits", key), ()
        pairs = []
        for name, v in value.items():
            if name != "default" and name not in names:
                raise InputError(f"no string component named {name!r} (components: "
                                 f"{', '.join(names)})", f"limits.{key}.{name}", source,
                                 _line_of(doc, ("limits", key, name)))
            pairs.append((name, convert(v, "limits", key, name)))
        d = dict(pairs)
        return d.pop("default", None), tuple(d.items())

    def grade(value, *path):
        g = str(value).strip().upper().replace(" ", "-")
        if g not in checks.GRADES:
            raise InputError(f"unknown grade {value!r}; use one of {', '.join(checks.GRADES)}",
                             _dotted(path), source, _line_of(doc, path))
        return checks.GRADES[g]

    mu, mu_by = per_component(raw.makeup_torque, "torque", "makeup_torque")
    if raw.yield_strength is not None and raw.grade is not None:
        raise InputError("give yield_strength or grade, not both", "limits.grade", source,
                         _line_of(doc, ("limits", "grade")))
    if raw.grade is not None:
        y, y_by = per_component(raw.grade, None, "grade", grade)
    else:
        y, y_by = per_component(raw.yield_strength, "modulus", "yield_strength")
    try:
        return checks.Limits(
            makeup_torque=mu, makeup_torque_by_component=mu_by, yield_strength=y,
            yield_by_component=y_by, design_factor=float(raw.design_factor),
            overpull_margin=q(raw.overpull_margin, "force", "limits", "overpull_margin"),
            rig_capacity=None if raw.rig_capacity is None else q(
                raw.rig_capacity, "force", "limits", "rig_capacity"),
            min_hookload=q(raw.min_hookload, "force", "limits", "min_hookload"),
            criterion=raw.criterion)
    except InputError as exc:
        key = (exc.field or "limits").split(".")[1:2]
        raise InputError(exc.message, exc.field, source,
                         _line_of(doc, ("limits", *key))) from None
