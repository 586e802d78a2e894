"""Case files (YAML): schema, validation and conversion to SI.

Every quantity is a number in SI or a string with its unit; a boolean, ``null`` or a unit
without a number is not a quantity, and a quoted number means the same as the number.
Errors name the field (dotted path) and the line of the YAML file (or the ``--set``
override it came from), and suggest the nearest key for a misspelt one. Behaviour that
is not an error but may surprise (a survey tied to the surface, a bit below the last
station, an AOT above the rotary table, a default rotary speed) is reported in
:attr:`Case.warnings`. See ``docs/case-file.md`` and the bundled examples.
"""

from __future__ import annotations

import dataclasses
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any, Literal, get_args

import numpy as np
from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, ValidationError, model_validator

from . import guards
from .aot import MODELS as AOT_MODELS
from .aot.models.hybrid import CASE_OPTIONS as HYBRID_OPTIONS
from .case_limits import LimitsIn
from .case_limits import limits_of as _limits
from .case_mud import DampingIn, FluidIn, damping_of, rheology_of
from .case_trajectory import Q, TrajectoryIn, survey_of, tortuosity_of
from .case_trajectory import Strict as _Strict
from .catalog import CLASSES
from .catalog.instring import component, pipe_limits
from .drillstring import DrillString, place
from .errors import InputError, ResultWarning
from .io import dotted as _dotted
from .io import line_of as _line_of
from .io import load_yaml, path_of, plain, read_text, set_path, suggest
from .tnd.operations import DEFAULT_RPM, MODES, ROTATING_MODES, Operation
from .tnd.sheaves import DEFAULT_EFFICIENCY, SENSORS, Rig
from .tnd.viscous import Rheology
from .units import bare_number, bool_input, number_input, to_si
from .wellbore import DEFAULT_V0, Section, Wellbore

Num = Annotated[float, BeforeValidator(number_input)]
Bool = Annotated[bool, BeforeValidator(bool_input)]


def _on_off(value):
    """``pumps: on | off`` (YAML 1.1 already reads a bare on / off as true / false)."""
    if isinstance(value, str) and value.strip().lower() in ("on", "off"):
        return value.strip().lower() == "on"
    if value is None or isinstance(value, bool):
        return value
    raise ValueError(f"expected on or off, got {value!r}")


class FrictionIn(_Strict):
    static: Q
    dynamic: Q
    v0: Q = DEFAULT_V0


class SectionIn(_Strict):
    kind: Literal["cased", "open"]
    bottom: Q
    inner_diameter: Q | None = None
    diameter: Q | None = None
    friction: Q | FrictionIn

    @model_validator(mode="after")
    def _diameter(self):
        if self.kind == "cased" and self.inner_diameter is None and self.diameter is None:
            raise ValueError("a cased section needs inner_diameter")
        if self.kind == "open" and self.diameter is None:
            raise ValueError("an open-hole section needs diameter")
        return self


class TableIn(_Strict):
    flow: list[Q]
    value: list[Q]
    units: list[str] | None = None


class AotIn(_Strict):
    """``force`` and ``frequency``, or the tool sheet (catalog.toolsheet.aot_values)."""
    force: Q | None = None
    frequency: Q | TableIn | None = None
    active: Bool = True
    flow_rate: Q | None = None
    frequency_per_flow: Q | None = None
    pressure_drop: Q | TableIn | None = None
    pump_open_area: Q | None = None
    shock_tool_stiffness: Q | None = None


class AtIn(_Strict):
    above_bit: Q | None = None   # bit to the tool's bottom
    md: Q | None = None          # the tool's bottom, at the case's bit depth


class ComponentIn(_Strict):
    model_config = ConfigDict(extra="forbid", populate_by_name=True)  # class or pipe_class
    name: str
    length: Q
    od: Q | None = None
    id: Q | None = None
    tool_joint_od: Q | None = None
    linear_mass: Q | None = None
    nominal_weight: Q | None = None
    youngs_modulus: Q | None = None
    density: Q | None = None
    aot: AotIn | None = None
    pipe: str | None = None   # a catalogue name (aotdrag pipes); explicit fields override
    pipe_class: Literal[tuple(CLASSES)] | None = Field(None, alias="class")
    at: AtIn | None = None    # placed inside the pipe it falls in (drillstring.place)

    @model_validator(mode="after")
    def _mass(self):
        if self.pipe is not None:
            if self.nominal_weight is not None:
                raise ValueError("nominal_weight is in the pipe's name: give linear_mass to "
                                 "override the catalogue's adjusted weight")
        elif self.pipe_class is not None:
            raise ValueError("class is the class of a catalogue pipe: give pipe")
        elif self.od is None:
            raise ValueError("give od, or pipe (a catalogue name, see aotdrag pipes)")
        elif (self.linear_mass is None) == (self.nominal_weight is None):
            raise ValueError("give exactly one of linear_mass or nominal_weight")
        if self.at is not None and (self.at.above_bit is None) == (self.at.md is None):
            raise ValueError("at: give exactly one of above_bit or md")
        return self


class OperationIn(_Strict):
    mode: Literal[MODES]
    bit_depth: Q
    wob: Q = 0.0
    rop: Q = 0.0
    rpm: Q | None = None   # None: 0, or DEFAULT_RPM (with a warning) in a rotating mode
    trip_speed: Q | None = None
    bit_torque: Q = 0.0
    block_weight: Q = 0.0
    pumps: Annotated[bool | None, BeforeValidator(_on_off)] = None   # None: by mode
    closed_end: Bool = False   # a float (or plugged bit): all displaced mud up the annulus


class ModelIn(_Strict):
    string: Literal["soft", "stiff"] = "soft"
    element_length: Q = 1.0


class AotModelIn(_Strict):
    kind: Literal[AOT_MODELS] = "hybrid"
    factor: Num | None = None   # uniform: friction multiplier
    profile: Literal["linear", "convex"] = "linear"   # U(x): Eq. 6, or the dynamics' shape
    cut: Literal["balance", "truncate"] = "balance"   # zone cut by the bit or the surface
    constants: str | dict | None = None   # Eq. 11 alpha, beta, a, b: file or mapping
    harmonics: Annotated[int, Field(ge=1, le=15)] | None = None   # harmonic: H (default model's)
    eta: Annotated[float, Field(gt=0, le=0.5)] | None = None   # harmonic: sign regularisation
    time_domain: Literal["auto", "always", "never"] | None = None   # hybrid: HYBRID_OPTIONS
    start: Literal["rest", "harmonic"] | None = None
    elements_per_wavelength: Annotated[float, Field(ge=10, le=400)] | None = None
    tol: Annotated[float, Field(gt=0, lt=1)] | None = None
    max_windows: Annotated[int, Field(ge=3, le=100000)] | None = None


class BroomstickIn(_Strict):
    start: Q | None = None
    stop: Q | None = None
    step: Q = 30.0
    friction_factors: list[Num] | None = None


class RigIn(_Strict):
    """``rig:`` the hoisting system, for the hookload the rig measures (tnd.sheaves)."""
    lines: Annotated[int, Field(ge=1)]
    sheave_efficiency: Annotated[float, Field(gt=0, le=1)] = DEFAULT_EFFICIENCY
    hookload_sensor: Literal[SENSORS] = "deadline"


class CaseIn(_Strict):
    name: str
    description: str | None = None
    trajectory: TrajectoryIn
    wellbore: list[SectionIn]
    fluid: FluidIn | None = None
    mud: FluidIn | None = None   # the same block, the name drillers use
    string: list[ComponentIn]
    operation: OperationIn
    model: ModelIn = ModelIn()
    aot_model: Literal[AOT_MODELS] | AotModelIn = "hybrid"
    broomstick: BroomstickIn | None = None
    limits: LimitsIn | None = None
    rig: RigIn | None = None
    damping: DampingIn | Literal["recommended", "off", "on"] | bool | None = None
    notes: Any = None

    @model_validator(mode="after")
    def _one_fluid(self):
        if (self.fluid is None) == (self.mud is None):
            raise ValueError("give exactly one of fluid or mud (density, optional rheology)")
        return self


@dataclass(frozen=True)
class Case:
    """A validated case in SI."""

    name: str
    survey: Any
    wellbore: Wellbore
    string: DrillString
    fluid_density: float
    operation: Operation
    model: str = "soft"
    element_length: float = 1.0
    aot_model: str = "hybrid"
    aot_options: dict = field(default_factory=dict)
    broomstick: dict | None = None
    source: str | None = None
    limits: Any = None  # tnd.checks.Limits or None
    rig: Rig | None = None   # the hoisting system: run --json's hookload_measured_N
    mud: Rheology | None = None   # the mud's flow curve: viscous drag on trips
    #: ``trajectory.tortuosity`` in SI, for the outputs that show what was assumed:
    #: ``{kind, amplitude_rad, period_m, top_m, bottom_m (None: the last station), seed}``.
    tortuosity: tuple = ()
    #: What the loader did that the user may not expect: ``{code, md_m, message}`` dicts
    #: (codes ``survey_tie_in``, ``beyond_survey``, ``aot_above_surface``, ``default_rpm``).
    warnings: tuple = ()

    def replace(self, **changes) -> Case:
        """A copy with fields replaced; ``operation=dict(...)`` updates operation fields."""
        op = changes.get("operation")
        if isinstance(op, dict):
            changes["operation"] = dataclasses.replace(self.operation, **op)
        return dataclasses.replace(self, **changes)

    def without_aots(self) -> Case:
        comps = tuple(dataclasses.replace(c, aot=dataclasses.replace(c.aot, active=False))
                      if c.aot is not None else c for c in self.string.components)
        return self.replace(string=DrillString(comps))

    def aot_model_settings(self, harmonics=None, eta=None) -> dict:
        """``{kind, ...}``: the AOT model and the settings it uses (``harmonics``, ``eta``:
        the defaults of the ``harmonic`` model where the case sets none)."""
        o, kind = self.aot_options or {}, self.aot_model
        keys = {"harmonic": ("harmonics", "eta"), "uniform": ("factor",),
                "hybrid": ("harmonics", "eta"),
                "averaged": ("profile", "cut"), "wicks": ("profile", "cut")}.get(kind, ())
        default = {"harmonics": harmonics, "eta": eta}
        out = {"kind": kind, **{k: default.get(k) if o.get(k) is None else o[k] for k in keys}}
        out |= {k: o[k] for k in HYBRID_OPTIONS if kind == "hybrid" and o.get(k) is not None}
        if kind in ("averaged", "wicks"):
            out["constants"] = "shipped" if o.get("constants") is None else "case"
        return out

    @property
    def damping(self):   # ``damping:`` in aot_options: the AOT model and dynamics read one
        return (self.aot_options or {}).get("damping")

    @property
    def has_active_aot(self) -> bool:
        return any(c.aot is not None and c.aot.active and c.aot.force > 0
                   for c in self.string.components)


# --- locating errors ---------------------------------------------------------------------

class _Where:
    """Source and line of a field: the file's line, or the ``--set`` that gave it."""

    def __init__(self, doc, source, overridden):
        self.doc, self.source, self.overridden = doc, source, overridden

    def __call__(self, path):
        path = tuple(path)
        for opath, label in self.overridden.items():
            if path[:len(opath)] == opath:
                return label, None
        return self.source, _line_of(self.doc, path)

    def error(self, message, path, field_name=None) -> InputError:
        src, line = self(path)
        return InputError(message, field_name or _dotted(path), src, line)


# --- did you mean ---------------------------------------------------------------------------

def _submodel(annotation):
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in get_args(annotation):
        m = _submodel(arg)
        if m is not None:
            return m
    return None


def _keys_at(path) -> list[str]:
    """The keys the schema allows in the mapping at ``path`` (list indices skipped)."""
    model = CaseIn
    for key in path:
        if isinstance(key, int):
            continue
        info = model.model_fields.get(key)
        model = _submodel(info.annotation) if info is not None else None
        if model is None:
            return []
    return list(model.model_fields)


def _schema_error(exc: ValidationError, doc, where: _Where) -> InputError:
    # A union reports one error per branch. A mapping given where a quantity or a mapping may go: the mapping branch speaks.
    errors = [e for e in exc.errors() if not (
        e["type"] == "value_error" and "got a mapping" in e["msg"])] or exc.errors()
    # The deepest error; at equal depth a misspelt key, which explains a missing one.
    err = max(errors, key=lambda e: (len(e["loc"]), e["type"] == "extra_forbidden"))
    # Keep the keys that are in the document; drop the schema's union-branch tags.
    loc, node = [], doc
    raw = list(err["loc"])
    for k, key in enumerate(raw):
        last = k == len(raw) - 1
        if (isinstance(node, dict) and key in node) or (
                isinstance(node, list) and isinstance(key, int) and 0 <= key < len(node)):
            loc.append(key)
            node = node[key]
        elif last and err["type"] == "missing" and isinstance(key, str):
            loc.append(key)
    loc = tuple(loc)
    msg = err["msg"].removeprefix("Value error, ")
    if err["type"] == "extra_forbidden":
        msg = "unknown key" + suggest(loc[-1], _keys_at(loc[:-1]))
        if str(loc[-1])[:1].isdigit():   # {wob: 15,000 lbf}: YAML split it at the comma
            msg += (": a comma inside {...} separates entries; quote the value "
                    "('15,000 lbf') or write 15000")
    elif err["type"] == "missing":
        msg = "missing required key"
    elif err["type"] == "literal_error":
        choices = re.findall(r"'([^']*)'", str(err.get("ctx", {}).get("expected", "")))
        msg += suggest(err.get("input"), choices)
    return where.error(msg, loc)


# --- loading --------------------------------------------------------------------------------

def _apply_overrides(doc, overrides) -> dict:
    """Set each ``(dotted key, value)`` of ``overrides`` in ``doc``; value text is read as
    YAML (``10 klbf``, ``stiff``, ``false``, ``[0.8, 1.2]``). Returns {path: label}."""
    out = {}
    for item in (overrides.items() if isinstance(overrides, dict) else overrides):
        key, value = item[0], item[1]
        label = item[2] if len(item) > 2 else f"--set {key}={value}"
        path = path_of(str(key), "--set")
        if isinstance(value, str) and value.strip():
            try:
                value = plain(load_yaml(value, label))
            except InputError:
                pass  # not YAML ("[/b] x"): the text itself
        try:
            set_path(doc, path, value)
        except InputError as exc:
            raise InputError(exc.message, exc.field, label) from None
        out[path] = label
    return out


def load_case(path_or_text, base_dir: str | os.PathLike | None = None,
              overrides=None) -> Case:
    """Load and validate a case from a YAML file path or YAML text.

    Parameters
    ----------
    path_or_text : path of a ``.yaml`` / ``.yml`` file, or YAML text.
    base_dir : folder that relative file names in the case (survey, constants) are
        relative to (default: the case file's folder, else the working folder).
    overrides : ``{dotted key: value}`` or ``[(key, value[, label]), ...]`` applied before
        validation, e.g. ``{"operation.wob": "10 klbf", "string[1].aot.active": "false"}``;
        string values are read as YAML. Errors in them name the override (its ``label``,
        e.g. ``"--wob 10 klbf"``) instead of a line.

    Returns
    -------
    :class:`Case` in SI.

    Raises
    ------
    InputError : naming the field and the line (UTF-8, size, YAML, schema, units,
        geometry).

    Examples
    --------
    >>> import aotdrag
    >>> case = aotdrag.load_case('''
    ... name: straight hole
    ... trajectory: {stations: {units: [m, deg, deg], rows: [[0, 0, 0], [1000, 0, 0]]}}
    ... wellbore: [{kind: open, bottom: 1000 m, diameter: 8.5 in, friction: 0.25}]
    ... fluid: {density: 1.2 sg}
    ... string: [{name: DP, length: to surface, od: 5 in, id: 4.276 in, linear_mass: 29 kg/m}]
    ... operation: {mode: trip_out, bit_depth: 900 m}
    ... ''')
    >>> round(case.operation.bit_depth, 1), round(case.fluid_density, 1)
    (900.0, 1200.0)
    >>> from importlib.resources import files
    >>> j = aotdrag.load_case(files("aotdrag") / "examples" / "j-well.yaml",
    ...                       overrides={"operation.bit_depth": "2000 m"})
    >>> j.operation.bit_depth
    2000.0
    """
    source = None
    text = str(path_or_text)
    if isinstance(path_or_text, os.PathLike) or ("\n" not in text and text.strip().endswith(
            (".yaml", ".yml"))):
        p = Path(path_or_text)
        if not p.is_file():
            raise InputError(f"no such case file: {p}")
        source = str(p)
        text = read_text(p, "case file")
        base_dir = base_dir or p.parent
    doc = load_yaml(text, source)
    if not isinstance(doc, dict):
        raise InputError("a case file must be a YAML mapping (key: value)", source=source,
                         line=1)
    overridden = _apply_overrides(doc, overrides) if overrides else {}
    where = _Where(doc, source, overridden)
    try:
        raw = CaseIn.model_validate(plain(doc))
    except ValidationError as exc:
        raise _schema_error(exc, doc, where) from None
    return _build(raw, doc, where, base_dir)


def _build(raw: CaseIn, doc, where: _Where, base_dir) -> Case:
    source = where.source
    warnings = []

    def q(value, kind, *path):
        try:
            return to_si(value, kind, _dotted(path))
        except InputError as exc:
            raise where.error(exc.message, path, exc.field) from None

    def wrap(path, fn, *args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except InputError as exc:
            if exc.source:  # error inside another file (survey CSV): keep its line
                raise
            sub = path_of(exc.field) if exc.field else ()
            if path and sub[:len(path)] != path:
                sub = path + sub
            raise where.error(exc.message, sub or path) from None

    survey = survey_of(raw.trajectory, base_dir, q, wrap, where.error,
                       lambda *w: warnings.append(_warning(*w)))

    # Wellbore
    sections, top = [], 0.0
    for k, s in enumerate(raw.wellbore):
        bottom = q(s.bottom, "length", "wellbore", k, "bottom")
        dia_key = "inner_diameter" if s.inner_diameter is not None else "diameter"
        dia = q(getattr(s, dia_key), "length", "wellbore", k, dia_key)
        if isinstance(s.friction, FrictionIn):
            mu_s = q(s.friction.static, "dimensionless", "wellbore", k, "friction", "static")
            mu_d = q(s.friction.dynamic, "dimensionless", "wellbore", k, "friction", "dynamic")
            v0 = q(s.friction.v0, "velocity", "wellbore", k, "friction", "v0")
        else:
            mu_s = mu_d = q(s.friction, "dimensionless", "wellbore", k, "friction")
            v0 = DEFAULT_V0
        sections.append(wrap(("wellbore", k), Section, s.kind, top, bottom, dia, mu_s, mu_d,
                             v0))
        top = bottom
    wellbore = wrap(("wellbore",), Wellbore, tuple(sections))

    fkey = "fluid" if raw.mud is None else "mud"
    fluid = raw.fluid if raw.mud is None else raw.mud
    fluid_density = q(fluid.density, "density", fkey, "density")
    if not 0 <= fluid_density < 7850:
        raise where.error("fluid density must be in [0, 7850) kg/m3", (fkey, "density"))
    mud = wrap((fkey,), rheology_of, fluid, q, fkey)

    comps, pipes, placed = [], [], []
    for k, c in enumerate(raw.string):
        p = ("string", k)
        if isinstance(c.length, str) and c.length.strip().lower().replace("_", " ") in (
                "to surface", "surface"):
            length = None
        else:
            length = q(c.length, "length", *p, "length")
        comp, cat, at = component(c, p, length, q, wrap,
                                  lambda *w: warnings.append(_warning(*w)))
        comps.append(comp)
        if cat is not None:
            pipes.append((c.name, cat, comp.area))
        if at is not None:
            placed.append((len(comps) - 1, *at))

    operation = _operation(raw.operation, q, wrap, where, warnings)
    comps = wrap(("string",), place, comps, placed, operation.bit_depth)
    string = wrap(("string",), DrillString, tuple(comps))
    tr = raw.trajectory
    gen = tr.generator.model_extra if tr.generator is not None else {}
    _check_geometry(survey, wellbore, string, operation.bit_depth, where, warnings, (
        "trajectory", *(("generator", "build_rate") if "build_rate" in gen else ())))

    am = raw.aot_model
    if isinstance(am, str):
        am = AotModelIn(kind=am)
    element_length = q(raw.model.element_length, "length", "model", "element_length")
    if not element_length > 0:
        raise where.error("element_length must be positive", ("model", "element_length"))
    guards.apply(guards.element_length(element_length, operation.bit_depth, (
        "model", "element_length")), where.error, lambda *w: warnings.append(_warning(*w)))
    broom = None
    if raw.broomstick is not None:
        b = raw.broomstick
        broom = {"start": None if b.start is None else q(b.start, "length", "broomstick",
                                                          "start"),
                 "stop": None if b.stop is None else q(b.stop, "length", "broomstick", "stop"),
                 "step": q(b.step, "length", "broomstick", "step"),
                 "friction_factors": b.friction_factors}
    damping = wrap(("damping",), damping_of, raw.damping, q, mud, fluid_density,
                   raw.rig and raw.rig.lines)
    return Case(name=raw.name, survey=survey, wellbore=wellbore, string=string,
                fluid_density=fluid_density, operation=operation, model=raw.model.string,
                element_length=element_length, aot_model=am.kind,
                aot_options={"factor": am.factor, "profile": am.profile, "cut": am.cut,
                             "constants": _constants(am.constants, base_dir, where),
                             **{k: getattr(am, k) for k in ("harmonics", "eta", *HYBRID_OPTIONS)
                                if getattr(am, k) is not None},
                             **({} if damping is None else {"damping": damping})},
                broomstick=broom, rig=None if raw.rig is None else Rig(**raw.rig.model_dump()),
                mud=mud, source=source, warnings=tuple(warnings),
                tortuosity=tortuosity_of(raw.trajectory, q),
                limits=pipe_limits(_limits(raw.limits, q, [c.name for c in comps], source,
                                           where.doc), pipes))


def _warning(code, md, message) -> ResultWarning:
    return ResultWarning(code, float(md), message)

def _operation(o: OperationIn, q, wrap, where, warnings) -> Operation:
    """The operation in SI. A bare (or quoted) number for ``rpm`` is rev/min; ``rpm: 0``
    in a rotating mode is an error; no ``rpm`` there means 60 rev/min, with a warning."""
    path = ("operation",)
    opk = {"mode": o.mode, "bit_depth": q(o.bit_depth, "length", *path, "bit_depth"),
           "wob": q(o.wob, "force", *path, "wob"), "rop": q(o.rop, "velocity", *path, "rop"),
           "bit_torque": q(o.bit_torque, "torque", *path, "bit_torque"),
           "block_weight": q(o.block_weight, "force", *path, "block_weight"),
           "pumps": o.pumps, "closed_end": o.closed_end}
    if o.rpm is None:
        opk["rpm"] = DEFAULT_RPM if o.mode in ROTATING_MODES else 0.0
        if o.mode in ROTATING_MODES:
            warnings.append(_warning("default_rpm", 0.0, f"{o.mode} without rpm: "
                                     f"{DEFAULT_RPM:g} rev/min assumed"))
    else:
        rpm = bare_number(o.rpm)
        opk["rpm"] = rpm if rpm is not None else q(o.rpm, "frequency", *path, "rpm") * 60.0
        if o.mode in ROTATING_MODES and opk["rpm"] == 0:
            raise where.error(f"rpm 0 in {o.mode}: the string does not rotate; give the rotary "
                              f"speed (no rpm means {DEFAULT_RPM:g} rev/min)", path + ("rpm",))
    if o.trip_speed is not None:
        opk["trip_speed"] = q(o.trip_speed, "velocity", *path, "trip_speed")
    if not opk["bit_depth"] > 0:
        raise where.error(f"bit depth must be positive, got {opk['bit_depth']:g} m",
                          path + ("bit_depth",))
    return wrap(path, Operation, **opk)


def _check_geometry(survey, wellbore, string, bit_depth, where, warnings,
                    trajectory=("trajectory",)):
    """What :func:`~aotdrag.drillstring.build_mesh` would refuse, with lines; and the
    silent cases of it, as warnings; the physical ranges of :mod:`aotdrag.guards`."""
    comps = string.components
    if bit_depth > wellbore.depth + 1e-6:
        raise where.error(f"bit depth {bit_depth:.1f} m is below the bottom of the hole "
                          f"({wellbore.depth:.1f} m): the string is longer than the hole",
                          ("operation", "bit_depth"))
    try:
        lengths = string.lengths(bit_depth)
    except InputError as exc:
        path = ("operation", "bit_depth") if exc.field == "operation.bit_depth" else \
            ("string", len(comps) - 1, "length")
        raise where.error(exc.message, path) from None
    if bit_depth > survey.md[-1] + 1e-6:
        warnings.append(_warning(
            "beyond_survey", survey.md[-1], f"bit depth {bit_depth:.1f} m is beyond the last "
            f"survey station ({survey.md[-1]:.1f} m): the hole is taken straight along its "
            "tangent"))
    sum_below = np.concatenate([[0.0], np.cumsum(lengths)[:-1]])
    bottoms = bit_depth - sum_below
    tops = bottoms - lengths
    warn = lambda *w: warnings.append(_warning(*w))
    guards.apply(guards.doglegs(survey.md, survey.dls, comps, bottoms, trajectory),
                 where.error, warn)
    for k, c in enumerate(comps):
        if c.aot is not None:
            guards.apply(guards.aot_tool(c.aot.force, c.aot.frequency, c.name, bottoms[k] - 0.5
                                         * lengths[k], ("string", k, "aot")), where.error, warn)
        if c.aot is not None and k == 0:
            raise where.error("string[0] is the bit: an AOT cannot be below it (list the "
                              "string from the bit up)", ("string", 0, "aot"))
        if c.aot is not None and c.length is None:
            raise where.error("an AOT cannot be the 'to surface' component",
                              ("string", k, "aot"))
        full = c.length if c.length is not None else lengths[k]
        if c.aot is not None and lengths[k] < full - 1e-9:
            part = "above" if lengths[k] <= 0 else "partly above"
            warnings.append(_warning(
                "aot_above_surface", 0.0, f"AOT {c.name} ({sum_below[k]:.1f} m from the bit) "
                f"is {part} the rotary table at bit depth {bit_depth:.1f} m: "
                + ("it has no effect" if lengths[k] <= 0 else "only its part in the hole "
                   "counts")))
        if lengths[k] <= 0:
            continue
        for j, s in enumerate(wellbore.sections):
            if s.top < bottoms[k] - 1e-9 and s.bottom > tops[k] + 1e-9 \
                    and c.contact_od > s.diameter + 2e-9:
                key = "tool_joint_od" if c.tool_joint_od is not None else "od"
                raise where.error(
                    f"{c.name} (contact OD {c.contact_od / 0.0254:.3f} in) does not fit in the "
                    f"hole (wellbore[{j}], diameter {s.diameter / 0.0254:.3f} in) at MD "
                    f"{max(tops[k], s.top):.1f} m", ("string", k, key))


def _constants(value, base_dir, where):
    """Eq. 11 constants from the case: None (shipped), a mapping, or a JSON file path."""
    if value is None:
        return None
    from . import aot
    try:
        if isinstance(value, dict):
            return aot.Constants.from_mapping(value)
        p = Path(value)
        if not p.is_absolute():
            p = Path(base_dir or ".") / p
        if not p.is_file():
            raise InputError(f"constants file not found: {p}")
        return aot.load_constants(p)
    except InputError as exc:
        raise where.error(exc.message, ("aot_model", "constants")) from None
