"""Quantities with units at the edges (pint); SI inside.

Case files, CSV headers and CLI options may give any quantity as a number (taken as SI)
or as a string with its unit: ``"4 in"``, ``"30.26 kg/m"``, ``"19.5 lb/ft"``, ``"20 klbf"``,
``"15 Hz"``, ``"20 ft/h"``, ``"1.2 sg"``, ``"10.4 ppg"``, ``"8 deg/30m"``, and as engineers
write them: ``"295'"``, ``"6.5\""``, ``"5' 6\""``, ``"6 3/4 in"``, ``"6-3/4 in"``,
``"15,000 lbf"``, ``"15 000 lbf"``, ``"0,3"``, ``"15 klbs"``, ``"20 kft-lbf"``.
:func:`to_si` turns them into a float in SI base units of the expected dimension
(angles in radians, densities in kg/m3, rotary speed in rad/s). A string with two numbers
side by side, a list, or a comma that could be either separator (``"1,234"``) is refused,
never multiplied (``docs/case-file.md``, "Quantities").
"""

from __future__ import annotations

import math
import re
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

from .errors import InputError

if TYPE_CHECKING:
    import pint

G = 9.80665  # standard gravity, m/s2
WATER_DENSITY = 1000.0  # kg/m3 per specific-gravity unit (1 sg = 8.345 ppg), as most T&D software

# Exact oilfield unit factors (SI value of one unit), written once for tables and figures.
FOOT = 0.3048                     # m
INCH = 0.0254                     # m
POUND = 0.45359237                # kg
LBF = POUND * G                   # N
KLBF = 1000.0 * LBF               # N (4,448.2216152605)
FT_LBF = FOOT * LBF               # N m
LB_PER_FT = POUND / FOOT          # kg/m
LBF_PER_FT = LBF / FOOT           # N/m
PPG = POUND / 3.785411784e-3      # kg/m3 per lb/US gal
FT_PER_H = FOOT / 3600.0          # m/s
FT_PER_MIN = FOOT / 60.0          # m/s


@lru_cache(maxsize=1)
def registry() -> pint.UnitRegistry:
    # pint is imported here, at the first quantity read: a sweep's worker processes (and
    # anything that only computes in SI) never load it
    import pint
    ureg = pint.UnitRegistry(autoconvert_offset_to_baseunit=True)
    # Oilfield units pint does not know. sg: specific gravity relative to water;
    # ppg: pounds per US gallon (mud weight).
    ureg.define(f"sg = {WATER_DENSITY} * kilogram / meter**3 = SG")
    ureg.define("ppg = pound / gallon")
    ureg.define("klbf = 1000 * force_pound")
    ureg.define("kdaN = 10000 * newton")
    ureg.define("daN = 10 * newton")
    ureg.define("kft = 1000 * foot")
    ureg.define("ftlbf = foot * force_pound")
    ureg.define("kftlbf = 1000 * foot * force_pound")
    ureg.define("lbm = pound")
    ureg.define("gpm = gallon / minute")
    ureg.define("ppf = pound / foot")
    ureg.define("@alias revolution = rev")
    ureg.define("hundred_square_feet = 100 * foot ** 2")
    return ureg


# Expected dimensionality of each kind of quantity, as pint dimensionality strings.
KINDS = {
    "length": "[length]",
    "linear_mass": "[mass] / [length]",
    "linear_weight": "[mass] / [time] ** 2",   # N/m
    "force": "[length] * [mass] / [time] ** 2",
    "torque": "[length] ** 2 * [mass] / [time] ** 2",
    "frequency": "1 / [time]",       # cycles per second (Hz); "rpm", "rad/s" accepted
    "rotary_speed": "1 / [time]",    # rad/s; "rpm", "Hz" accepted
    "velocity": "[length] / [time]",
    "density": "[mass] / [length] ** 3",
    "angle": "",
    "curvature": "1 / [length]",   # angle per length, e.g. deg/30m, in rad/m
    "modulus": "[mass] / [length] / [time] ** 2",
    "pressure": "[mass] / [length] / [time] ** 2",
    "viscosity": "[mass] / [length] / [time]",   # Pa s; "20 cP"
    "area": "[length] ** 2",
    "flow_rate": "[length] ** 3 / [time]",
    "frequency_per_flow": "1 / [length] ** 3",   # an AOT's sheet: Hz per m3/s, "Hz/gpm"
    "dimensionless": "",
}

# Default unit of a bare number in a string such as "5" for each kind: SI.
_SI_UNIT = {
    "length": "m", "linear_mass": "kg/m", "linear_weight": "N/m", "force": "N",
    "torque": "N*m", "frequency": "Hz", "rotary_speed": "rad/s", "velocity": "m/s", "density": "kg/m**3",
    "angle": "rad", "curvature": "rad/m", "modulus": "Pa", "pressure": "Pa", "area": "m**2",
    "viscosity": "Pa*s", "flow_rate": "m**3/s", "frequency_per_flow": "Hz/(m**3/s)", "dimensionless": "",
}

# --- reading a quantity as engineers write it ----------------------------------------------
#
# A quantity string is ONE number and its unit. The number is read here, not by pint: pint
# multiplies juxtaposed numbers ("15 000 lbf" is 15 x 000 = 0 lbf, "0.3,0.2" is 0.06), so
# every string with two numbers side by side is refused, never multiplied. The unit is
# read by pint, and may hold no number but an exponent (in**2, min^-1), a leading "1/"
# (1/min) or the length of a curvature (deg/30m, deg/100ft).

class _Unreadable(ValueError):
    """Why a quantity string cannot be read (the message, without the field)."""


# Unicode an engineer's keyboard or a spreadsheet gives: no-break and thin spaces (thousands
# separators), prime marks and curly quotes (feet, inches), minus signs, product dots.
_TRANSLATE = str.maketrans({
    **dict.fromkeys("\u00a0\u2007\u2009\u202f\u2002\u2003\u2004\u2005\u2006\u2008\u205f"
                    "\u3000", " "),
    "\u2032": "'", "\u2019": "'", "\u2018": "'", "\u00b4": "'",     # ′ ’ ‘ ´ : feet
    "\u2033": '"', "\u201d": '"', "\u201c": '"',                    # ″ ” “ : inches
    "\u2212": "-", "\u2013": "-", "\u2010": "-", "\u2011": "-",     # − – ‐ ‑ : minus
    "\u00b7": "*", "\u22c5": "*", "\u2219": "*",                    # · ⋅ ∙ : product
    "\u00ba": "°", "\u02da": "°",                                   # º ˚ typed for degree
})

_SIGN = re.compile(r"\s*([-+]?)\s*")
# 6 3/4 and 6-3/4 (BHA sheets), or 3/4
_MIXED = re.compile(r"(\d+)(?: +|-)(\d+)/(\d+)(?![\d.,/])")
_FRACTION = re.compile(r"(\d+)/(\d+)(?![\d.,/])")
# digits with single separators (space, comma, point) between them; read by _run_value
_RUN = re.compile(r"\d+(?:[ ,.]\d+)*\.?|\.\d+")
_EXPONENT = re.compile(r"[eE][-+]?\d+")
_FEET = ("ft", "feet", "foot")
_INCHES = ("in", "inch", "inches", '"')
# "8 deg/30m", "3 deg/100ft", "3°/100'": the length of a curvature, glued or not
_PER_LENGTH = re.compile(r"/\s*\(?\s*(\d+(?:\.\d*)?)\s*([A-Za-z]+|')\s*\)?\s*$")
_EXPONENT_IN_UNIT = re.compile(r"(\*\*|\^)\s*\(?\s*[-+]?\d+(?:\.\d+)?\s*\)?")
_PER_UNIT = re.compile(r"^1\s*/")
# a mud's yield point and gel strengths: lbf/100ft2, lbf/100 ft^2, lbf/(100 ft**2)
_PER_100FT2 = re.compile(r"/\s*\(?\s*100\s*\*?\s*(?:ft|feet)\s*(?:\*\*\s*2|\^\s*2|2|²)\s*\)?")
# Units too ambiguous to guess: short or metric ton.
_AMBIGUOUS_UNITS = {"ton": "short ton (2000 lb) or metric tonne? write 't' (tonne) or "
                           "'2000 lb'", "tons": "short ton (2000 lb) or metric tonne? write "
                                                "'t' (tonne) or '2000 lb'"}


def _two_numbers(text: str) -> _Unreadable:
    return _Unreadable(f"{text!r} has two numbers side by side: give one number with its "
                       "unit (thousands as 15000, 15,000 or 15 000)")


def _run_value(run: str, text: str) -> float:
    """The value of a run of digits and separators: thousands separated by spaces
    (``15 000``) or commas (``15,000``, ``1,234,567.5``), a decimal point, or a decimal
    comma (``0,3``; ``12,25``; ``0,125``). One comma before three digits other than
    ``000`` (``1,234``, ``1,500``: 1234 or 1.234?) is refused, and so is a list."""
    if " " in run:
        head, *groups = run.split(" ")
        last = re.fullmatch(r"(\d{3})(?:[.,](\d+))?", groups[-1])
        if not (re.fullmatch(r"[1-9]\d{0,2}", head) and last
                and all(re.fullmatch(r"\d{3}", g) for g in groups[:-1])):
            raise _two_numbers(text)
        whole = head + "".join(groups[:-1]) + last.group(1)
        return float(whole + ("." + last.group(2) if last.group(2) else ""))
    if "," in run:
        if re.fullmatch(r"\d{1,3}(?:,\d{3})+(?:\.\d+)?", run):
            head, *groups = run.split(".")[0].split(",")
            if head == "0" and len(groups) == 1 and "." not in run:
                return float(f"0.{groups[0]}")          # 0,125: a decimal comma
            if len(groups) > 1 or "." in run or groups[0] == "000":
                return float(run.replace(",", ""))     # 15,000 1,234,567 1,234.5
            raise _Unreadable(
                f"{text!r} is ambiguous: {run.replace(',', '')} (a thousands separator) or "
                f"{run.replace(',', '.')} (a decimal comma)? write one of them")
        if re.fullmatch(r"\d+,\d+", run):
            return float(run.replace(",", "."))        # 0,3  12,25: a decimal comma
        raise _Unreadable(f"{text!r} is a list of numbers (or separators that cannot be "
                          "read) where one number is expected: give one number")
    if run.count(".") > 1:
        raise _Unreadable(f"{text!r}: more than one decimal point in {run!r}")
    return float(run)


def _number(text: str, pos: int = 0) -> tuple[float, int]:
    """The unsigned number at ``text[pos:]`` and where it ends; _Unreadable if none."""
    for pattern in (_MIXED, _FRACTION):
        m = pattern.match(text, pos)
        if m:
            whole, num, den = (0, *m.groups()) if pattern is _FRACTION else m.groups()
            if int(den) == 0:
                raise _Unreadable(f"{text!r}: a fraction over zero")
            return int(whole) + int(num) / int(den), m.end()
    m = _RUN.match(text, pos)
    if not m:
        raise _Unreadable("no number")
    run, end = m.group(), m.end()
    if " " in run and text[end:].lstrip().startswith("/"):   # "60 1/min": 60 per minute
        run = run[:run.rindex(" ")]
        end = pos + len(run)
    value = _run_value(run, text)
    e = _EXPONENT.match(text, end)
    if e:
        if not re.fullmatch(r"\d*\.?\d*", run):
            raise _Unreadable(f"{text!r}: an exponent after a number with separators")
        value, end = float(run + e.group()), e.end()
    return value, end


def split_quantity(text: str) -> tuple[float, str]:
    """``text`` as ``(number, unit text)``: one number as engineers write it, and the rest.

    The number may have thousands separators (``15,000``, ``15 000``, also with no-break
    or thin spaces), a decimal comma (``0,3``), a mixed fraction (``6 3/4``, ``6-3/4``),
    an exponent (``1e6``); feet and inch marks make the unit (``295'``, ``6.5"``,
    ``5' 6"`` and ``5 ft 6 in`` are 5.5 ft, ``6 3/4"``). The unit text is returned with
    inch and foot marks spelt out; it holds no number but an exponent, a leading ``1/``
    or the length of a curvature (``deg/30m``).

    Raises
    ------
    _Unreadable (a ValueError) : no number, two numbers side by side, a list, an ambiguous
        comma (``1,234``), or a number inside the unit.
    """
    text = text.translate(_TRANSLATE).strip()
    m = _SIGN.match(text)
    sign = -1.0 if m.group(1) == "-" else 1.0
    value, end = _number(text, m.end())
    rest = text[end:].strip()
    # feet and inches: 5', 5' 6", 5'6, 5 ft 6 in, 5'-6 1/2", 6.5"
    feet = re.match(r"('|(?:ft|feet|foot)\b)\s*-?\s*(?=\d|\.\d)", rest)
    if rest == "'" or feet:
        inches = 0.0
        if feet:
            if re.match(r"\d{3}", rest[feet.end():]):
                raise _Unreadable(f"{text!r}: feet and inches, or an apostrophe as a "
                                  "thousands separator? write 15000 or 5' 6\"")
            inches, k = _number(rest, feet.end())
            tail = rest[k:].strip().rstrip(".")
            if tail not in _INCHES and not (tail == "" and feet.group(1) == "'"):
                raise _Unreadable(f"{text!r}: feet and inches are written 5' 6\" or "
                                  "5 ft 6 in")
            if not inches < 12:
                raise _Unreadable(f"{text!r}: {inches:g} inches is not less than a foot "
                                  "(a thousands separator is written 15,000 or 15 000)")
        return sign * (value + inches / 12.0), "ft"
    if rest == '"':
        return sign * value, "in"
    if rest[:1].isdigit() and not _PER_UNIT.match(rest):
        raise _two_numbers(text)
    if rest[:1] in (",", ";"):
        raise _Unreadable(f"{text!r} is a list of numbers where one number is expected: "
                          "give one number")
    return sign * value, rest


def _unit_expression(unit: str, text: str) -> str:
    """The pint expression of a unit as written (``ft-lbf`` → ``ft*lbf``, ``in.`` → ``in``,
    ``°/30m`` → ``deg/(30*m)``); _Unreadable if it holds a number or an operator of
    arithmetic (``m + ft``)."""
    unit = _PER_100FT2.sub("/hundred_square_feet", unit.replace("°", " deg ")).strip()
    per = _PER_LENGTH.search(unit)
    body = unit[:per.start()] if per else unit
    body = re.sub(r"(?<=[A-Za-z])\.(?=\s*$)", "", body.strip())       # in. ft.
    body = re.sub(r"(?<=[A-Za-z])\s*[-.]\s*(?=[A-Za-z])", "*", body)   # ft-lbf, ft.lbf, N.m
    body = re.sub(r"\b(m|cm|mm|km|in|ft)([23])\b", r"\1**\2", body)    # kg/m3, in2
    check = _PER_UNIT.sub("", _EXPONENT_IN_UNIT.sub("", body))
    if re.search(r"\d", check):
        raise _Unreadable(f"{text!r} has a number inside its unit ({unit!r}): give one "
                          "number followed by its unit")
    if re.search(r"[+\-,;=<>!%&|~'\"`\[\]{}]", check):
        raise _Unreadable(f"{text!r}: {unit!r} is not a unit")
    for word in re.findall(r"[A-Za-z_]+", check):
        if word in _AMBIGUOUS_UNITS:
            raise _Unreadable(f"{text!r}: {word!r} is ambiguous ({_AMBIGUOUS_UNITS[word]})")
    if per:
        length = "ft" if per.group(2) == "'" else per.group(2)
        body = f"({body or '1'}) / ({per.group(1)} * {length})"
    return body


# --- strict input types (case files: pydantic before-validators) --------------------------

def bare_number(value) -> float | None:
    """``value`` as a float if it is a number or a string holding only a number, written
    as :func:`split_quantity` reads it (``5``, ``"5"``, ``" 5.0 "``, ``"15 000"``,
    ``"0,3"``), else None. Booleans are not numbers."""
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, float, np.integer, np.floating)):
        return float(value)
    if isinstance(value, str):
        try:
            x, unit = split_quantity(value)
        except _Unreadable:
            return None
        return x if unit == "" else None
    return None


def shown(value) -> str:
    return {True: "true", False: "false", None: "null"}.get(value, repr(value)) \
        if isinstance(value, (bool, type(None))) else repr(value)


def quantity_input(value):
    """A quantity as written: a number or a string; never a boolean, null or container."""
    if isinstance(value, bool) or value is None or not isinstance(value, (int, float, str)):
        kind = {dict: "a mapping", list: "a list"}.get(type(value), shown(value))
        raise ValueError(f"expected a number or a number with its unit, got {kind}")
    return value


def number_input(value):
    """A plain number (a quoted number too, as :func:`bare_number` reads it); never a
    boolean."""
    x = bare_number(value)
    if x is None:
        raise ValueError(f"expected a number, got {shown(value)}")
    return x


def bool_input(value):
    if not isinstance(value, bool):
        # pydantic reports a ValueError as a validation error, not a TypeError
        raise ValueError(f"expected true or false, got {shown(value)}")  # noqa: TRY004
    return value


def quantity(value, kind: str, field: str | None = None) -> float:
    """Alias of :func:`to_si`."""
    return to_si(value, kind, field)


# A weight written as a mass (oilfield "klbs", "ft-lb", "lb/ft" of weight; "t" on a metric
# rig): the kind's dimension over standard gravity.
_WEIGHT_AS_MASS = {"force": "[mass]", "torque": "[mass] * [length]",
                   "linear_weight": "[mass] / [length]"}


# Powers of the radian a kind's unit may carry (an angle; per length; per time).
_ANGLE_POWERS = {"angle": (1,), "curvature": (0, 1), "frequency": (0, 1),
                 "rotary_speed": (0, 1)}


def _pint_quantity(value: str, kind: str, field):
    import pint
    ureg = registry()
    try:
        number, unit = split_quantity(value)
        if not unit:
            return ureg.Quantity(number, _SI_UNIT[kind])
        expr = _unit_expression(unit, value)
    except _Unreadable as exc:
        msg = str(exc)
        if msg == "no number":
            msg = f"expected a {kind.replace('_', ' ')} (a number with its unit), got " \
                  f"{value!r}: no number"
        raise InputError(msg, field) from None
    try:
        q = ureg.parse_expression(expr)
    except (pint.errors.UndefinedUnitError, pint.errors.DefinitionSyntaxError,
            pint.errors.DimensionalityError, AttributeError, TypeError, ValueError,
            SyntaxError, AssertionError, ZeroDivisionError, KeyError) as exc:
        raise InputError(f"cannot read {value!r} as a {kind.replace('_', ' ')}: {exc}",
                         field) from None
    if not isinstance(q, pint.Quantity):
        q = ureg.Quantity(q, "dimensionless")
    q = number * q
    # pint takes the radian as no dimension: "5 m rad" would be 5 m, "3 deg deg" an angle
    power = dict(ureg.get_root_units(q.units)[1]._units).get("radian", 0)
    if power not in _ANGLE_POWERS.get(kind, (0,)):
        raise InputError(f"{value!r} has units of {q.units:~} but a "
                         f"{kind.replace('_', ' ')} is expected", field)
    if kind in _WEIGHT_AS_MASS and q.check(_WEIGHT_AS_MASS[kind]):
        q = q * ureg.Quantity(G, "m/s**2")
    if kind == "linear_mass" and q.check("[mass] / [time] ** 2"):
        q = q / ureg.Quantity(G, "m/s**2")  # "lbf/ft" given for nominal weight
    return q


def to_si(value, kind: str, field: str | None = None) -> float:
    """Convert ``value`` to a float in SI for a quantity of ``kind``.

    Parameters
    ----------
    value : number (already SI; for ``angle``, radians) or string: one number and its unit,
        as :func:`split_quantity` reads it (``"15,000 lbf"``, ``"6 3/4 in"``, ``"295'"``,
        ``"0,3"``).
    kind : one of :data:`KINDS`.
    field : name used in the error message.

    A quoted number means the same as the number (``"5"`` is 5 in SI); a boolean, a
    unit without a number (``"m"``), two numbers side by side or a list (``"0.3,0.2"``),
    or anything but a number or a string is an error. A force, torque or linear weight
    may be written as the mass it weighs (``15 klbs``, ``20 kft-lb``, ``1 t``: times
    standard gravity), a linear mass as a weight per length (``19.5 lbf/ft``). A bare
    number for an angle is radians: one beyond a full turn (``45``) is refused.

    Raises
    ------
    InputError : unknown unit, wrong dimension, NaN or not a number.
    """
    if kind not in KINDS:
        raise ValueError(f"unknown quantity kind {kind!r}")
    what = kind.replace("_", " ")
    if isinstance(value, bool) or value is None:
        shown = {True: "true", False: "false", None: "null"}[value]
        raise InputError(f"expected a {what} (a number or a number with its unit), got "
                         f"{shown}", field)
    if isinstance(value, (int, float, np.integer, np.floating)):
        out = float(value)
        if kind == "angle" and math.isfinite(out) and abs(out) > 2 * math.pi + 1e-9:
            raise InputError(f"{value!r} rad is more than a full turn: a bare number is "
                             f"radians; write '{value} deg'", field)
    elif isinstance(value, str):
        import pint
        q = _pint_quantity(value, kind, field)
        if kind in ("frequency", "rotary_speed"):
            try:
                per_s = float(q.to("1/s").magnitude)
            except pint.errors.DimensionalityError:
                raise InputError(f"{value!r} has units of {q.units:~} but a {what} is "
                                 "expected", field) from None
            # pint counts an angle unit (rpm, rad/s, deg/s) as radians, 2 pi per turn
            angular = "radian" in str(registry().get_root_units(q.units)[1])
            hz = per_s / (2 * math.pi) if angular else per_s
            out = hz if kind == "frequency" else 2 * math.pi * hz
        else:
            try:
                out = float(q.to("radian" if kind == "angle" else _SI_UNIT[kind]).magnitude)
            except pint.errors.DimensionalityError:
                raise InputError(f"{value!r} has units of {q.units:~} but a {what} is "
                                 "expected", field) from None
    else:
        raise InputError(f"expected a number or a string with a unit, got {value!r}", field)
    if not math.isfinite(out):
        raise InputError(f"{value!r} is not a finite number", field)
    return out


def consistency_to_si(value, n: float, field: str | None = None) -> float:
    """A power-law consistency index K in Pa sⁿ: a number (SI) or a string whose unit is a
    stress times a time to the power ``n`` (``"0.8 Pa*s^0.7"``,
    ``"3.2 lbf*s^0.7/(100*ft**2)"``); ``n`` the flow behaviour index."""
    if isinstance(value, str) and split_quantity(value)[1]:
        import pint
        q0 = _pint_quantity(value, "dimensionless", field)
        try:
            out = float((q0 / registry().second ** float(n)).to("Pa").magnitude)
        except pint.errors.DimensionalityError:
            raise InputError(f"{value!r} has units of {q0.units:~}, but a "
                             f"consistency index (Pa*s^n, n = {n:g}) is expected",
                             field) from None
        if not math.isfinite(out):
            raise InputError(f"{value!r} is not a finite number", field)
        return out
    return to_si(value, "dimensionless", field)


def unit_factor(unit: str, kind: str, field: str | None = None) -> float:
    """SI value of one ``unit`` of ``kind`` (e.g. ``unit_factor("ft", "length") == 0.3048``)."""
    return to_si(f"1 {unit}", kind, field)


# Output unit systems for tables and plots: kind -> (unit label, SI value of one unit).
UNIT_SYSTEMS = {
    "si": {
        "length": ("m", 1.0), "force": ("kN", 1e3), "torque": ("kN·m", 1e3),
        "linear_weight": ("N/m", 1.0), "diameter": ("mm", 1e-3), "velocity": ("m/h", 1 / 3600),
        "curvature": ("°/30m", math.radians(1) / 30), "angle": ("°", math.radians(1)),
        "linear_mass": ("kg/m", 1.0), "mass": ("kg", 1.0), "density": ("kg/m³", 1.0),
        "trip_speed": ("m/s", 1.0), "displacement": ("mm", 1e-3), "pressure": ("kPa", 1e3),
    },
    "field": {
        "length": ("ft", FOOT), "force": ("klbf", KLBF),
        "torque": ("kft·lbf", 1000.0 * FT_LBF), "linear_weight": ("lbf/ft", LBF_PER_FT),
        "diameter": ("in", INCH), "velocity": ("ft/h", FT_PER_H),
        "curvature": ("°/100ft", math.radians(1) / (100 * FOOT)),
        "angle": ("°", math.radians(1)),
        "linear_mass": ("lb/ft", LB_PER_FT), "mass": ("lb", POUND), "density": ("ppg", PPG),
        "trip_speed": ("ft/min", FT_PER_MIN), "displacement": ("in", INCH),
        "pressure": ("psi", LBF / INCH ** 2),
    },
}
# The axes of the paper's figures: metres, but forces in klbf and ROP in ft/h.
UNIT_SYSTEMS["paper"] = {**UNIT_SYSTEMS["si"], "force": ("klbf", KLBF),
                         "velocity": ("ft/h", FT_PER_H)}


def from_si(value, kind: str, system: str = "si"):
    """Convert SI ``value`` (scalar or array) to the display unit of ``kind`` in ``system``.

    Returns ``(converted, unit_label)``.
    """
    if system not in UNIT_SYSTEMS:
        raise InputError(f"unknown unit system {system!r} (use 'si' or 'field')", "units")
    label, factor = UNIT_SYSTEMS[system][kind]
    return np.asarray(value) / factor, label


# SI key suffixes of the JSON / CSV outputs and the kind of quantity each names; the
# longest suffix wins ("_N_per_m" before "_m").
_KEY_SUFFIXES = (("_N_per_m", "linear_weight"), ("_m_per_s", "trip_speed"),
                 ("_N_m", "torque"), ("_Nm", "torque"), ("_N", "force"), ("_m", "length"))
_LABEL_KEY = {"kft·lbf": "kft_lbf", "lbf/ft": "lbf_per_ft", "ft/min": "ft_per_min",
              "ft": "ft", "klbf": "klbf", "in": "in"}


def _key_kind(key: str):
    if key.startswith("u_max") and key.endswith("_m"):
        return key[:-2], "displacement"
    for suffix, kind in _KEY_SUFFIXES:
        if key.endswith(suffix) and len(key) > len(suffix):
            return key[: -len(suffix)], kind
    return None, None


def keys_in_units(obj, system: str = "field", style: str = "json"):
    """Convert an SI output (a dict as :meth:`aotdrag.model.Result.to_dict` gives, nested
    lists and dicts included) to ``system``: every key with an SI unit suffix (``_m``,
    ``_N``, ``_Nm``, ``_N_per_m``, ``_m_per_s``) gets its value converted and its unit in
    the name (``md_m`` → ``md_ft``; ``style="csv"``: ``md [ft]``). ``system="si"`` returns
    ``obj`` unchanged (its names already carry SI units).

    Examples
    --------
    >>> keys_in_units({"hookload_N": 4448.2216152605, "md_m": [0.3048]})
    {'hookload_klbf': 1.0, 'md_ft': [1.0]}
    """
    if system == "si":
        return obj
    if isinstance(obj, list):
        return [keys_in_units(v, system, style) for v in obj]
    if not isinstance(obj, dict):
        return obj
    out = {}
    for key, value in obj.items():
        stem, kind = _key_kind(str(key))
        if kind is None or isinstance(value, (str, bool)):
            out[key] = keys_in_units(value, system, style)
            continue
        label, factor = UNIT_SYSTEMS[system][kind]
        name = f"{stem} [{label}]" if style == "csv" else f"{stem}_{_LABEL_KEY.get(label, label)}"
        out[name] = _scaled(value, factor)
    return out


def _scaled(value, factor):
    if value is None:
        return None
    if isinstance(value, list):
        return [_scaled(v, factor) for v in value]
    if isinstance(value, np.ndarray):
        return value / factor
    try:
        return float(value) / factor
    except (TypeError, ValueError):
        return value


def frame_in_units(frame, system: str = "field"):
    """A DataFrame with SI-suffixed columns (``md_m``, ``tension_N``) converted to
    ``system``, the unit in every column name (``md [ft]``); unchanged for ``"si"``."""
    if system == "si":
        return frame
    out = frame.copy()
    rename = {}
    for col in frame.columns:
        stem, kind = _key_kind(str(col))
        if kind is None or not np.issubdtype(frame[col].dtype, np.number):
            continue
        label, factor = UNIT_SYSTEMS[system][kind]
        out[col] = frame[col] / factor
        rename[col] = f"{stem} [{label}]"
    return out.rename(columns=rename)
