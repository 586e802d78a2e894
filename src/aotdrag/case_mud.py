"""The case file's ``fluid:`` / ``mud:`` block: the mud's density and, optionally, its
rheology for the viscous drag on trips (:mod:`aotdrag.tnd.viscous`), read into SI.
``case.py`` builds the rest of the case.

``mud: {density: 1.2 sg, rheology: bingham, pv: 20 cP, yp: 15 lbf/100ft2}``, or
``rheology: power_law, n: 0.7, k: 0.5 Pa*s^0.7``, or ``rheology: newtonian, viscosity:
1 cP``; ``clinging`` overrides the clinging constant. ``fluid:`` takes the same keys.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BeforeValidator

from .case_trajectory import Q
from .case_trajectory import Strict as _Strict
from .errors import InputError
from .tnd.viscous import RHEOLOGIES, Rheology
from .units import bool_input, consistency_to_si

#: The keys each rheology needs.
NEEDS = {"newtonian": ("viscosity",), "bingham": ("pv", "yp"), "power_law": ("n", "k")}


class FluidIn(_Strict):
    density: Q
    rheology: Literal[RHEOLOGIES] | None = None
    viscosity: Q | None = None
    pv: Q | None = None
    yp: Q | None = None
    n: Q | None = None
    k: Q | None = None
    clinging: Q | None = None


def rheology_of(raw: FluidIn, q, path) -> Rheology | None:
    """The :class:`~aotdrag.tnd.viscous.Rheology` of a ``fluid:`` / ``mud:`` block (None
    without ``rheology``). ``q(value, kind, *path)`` converts to SI naming the field;
    ``path`` the block's key. Raises InputError naming a missing, stray or bad key."""
    given = [k for k in ("viscosity", "pv", "yp", "n", "k") if getattr(raw, k) is not None]
    if raw.rheology is None:
        if given or raw.clinging is not None:
            raise InputError(f"{given[0] if given else 'clinging'} needs a rheology "
                             "(newtonian, bingham or power_law)", f"{path}.rheology")
        return None
    need = NEEDS[raw.rheology]
    for key in need:
        if getattr(raw, key) is None:
            raise InputError(f"a {raw.rheology} mud needs {' and '.join(need)}",
                             f"{path}.{key}")
    for key in given:
        if key not in need:
            raise InputError(f"{key} is not a parameter of a {raw.rheology} mud (it takes "
                             f"{' and '.join(need)})", f"{path}.{key}")
    kw = {}
    if raw.rheology == "newtonian":
        kw["viscosity"] = q(raw.viscosity, "viscosity", path, "viscosity")
    elif raw.rheology == "bingham":
        kw["viscosity"] = q(raw.pv, "viscosity", path, "pv")
        kw["yield_point"] = q(raw.yp, "pressure", path, "yp")
    else:
        kw["n"] = q(raw.n, "dimensionless", path, "n")
        if not kw["n"] > 0:
            raise InputError(f"n must be a finite number > 0, got {kw['n']:g}", f"{path}.n")
        try:
            kw["k"] = consistency_to_si(raw.k, kw["n"], f"{path}.k")
        except InputError as exc:
            raise InputError(exc.message, f"{path}.k") from None
    if raw.clinging is not None:
        kw["clinging"] = q(raw.clinging, "dimensionless", path, "clinging")
    try:
        return Rheology(raw.rheology, **kw)
    except InputError as exc:
        raise InputError(exc.message, (exc.field or "mud").replace("mud", path, 1)) from None


class DampingIn(_Strict):
    """``damping:`` damping beyond friction (docs/case-file.md; all off by default)."""
    mud: Annotated[bool, BeforeValidator(bool_input)] = False
    viscosity: Q | None = None
    tool_joint_force: Q | None = None
    joint_spacing: Q | None = None
    hook: Annotated[bool, BeforeValidator(bool_input)] = False
    hook_stiffness: Q | None = None
    line_diameter: Q | None = None
    line_length: Q | None = None
    derrick_stiffness: Q | None = None


def damping_of(raw, q, rheology, fluid_density, rig_lines):
    """The :class:`~aotdrag.dynamics.damping.Damping` of a ``damping:`` block (a
    :class:`DampingIn`; ``recommended`` / ``on`` / true:
    :func:`~aotdrag.dynamics.damping.recommended`; ``off`` /
    false / None: None). ``q(value,
    kind, *path)`` converts to SI naming the field; ``rig_lines`` from ``rig.lines``."""
    from .dynamics.damping import Damping, recommended
    if raw is None or raw is False or raw == "off":    # YAML reads a bare off as false
        return None
    if raw is True or raw in ("recommended", "on"):
        return recommended(rheology, fluid_density, rig_lines)
    kw = {}
    for key, attr, kind in (("viscosity", "viscosity", "viscosity"),
                            ("tool_joint_force", "joint_force", "force"),
                            ("joint_spacing", "joint_spacing", "length"),
                            ("hook_stiffness", "hook_stiffness", "linear_weight"),
                            ("line_diameter", "line_diameter", "length"),
                            ("line_length", "line_length", "length"),
                            ("derrick_stiffness", "derrick_stiffness", "linear_weight")):
        value = getattr(raw, key)
        if value is not None:
            kw[attr] = q(value, kind, "damping", key)
    if rig_lines is not None:
        kw["lines"] = int(rig_lines)
    try:
        return Damping(mud=raw.mud, hook=raw.hook, rheology=rheology,
                       fluid_density=fluid_density, **kw)
    except InputError as exc:
        key = {"joint_force": "tool_joint_force"}.get(exc.field.split(".")[-1],
                                                      exc.field.split(".")[-1])
        raise InputError(exc.message.replace("joint_force", "tool_joint_force"),
                         f"damping.{key}") from None


__all__ = ["NEEDS", "DampingIn", "FluidIn", "damping_of", "rheology_of"]
