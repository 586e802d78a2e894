"""Drill-string components as on a BHA sheet (bit first), AOTs, and meshing.

Derived properties per component: steel area, EA, EI, buoyed weight in the case fluid and
contact diameter (tool-joint OD where given). The mesh places the string at a bit depth in
the survey and hole: element boundaries fall on component boundaries, on the survey stations
where the curvature changes and at the centre of each blade (bit, stabiliser: the node that
carries its wall contact); arrays run from the surface (index 0) to the bit (index -1), see
``docs/internals.md``.
"""

from __future__ import annotations

import dataclasses
import math
import weakref
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from . import survey as _survey
from .errors import InputError
from .units import G
from .wellbore import Wellbore

STEEL = {"youngs_modulus": 210e9, "density": 7850.0}  # Pa, kg/m3


@dataclass(frozen=True)
class AotTool:
    """An axial oscillation tool carried by a component: force amplitude F_e (N) and
    excitation frequency (Hz, ω_e = 2π f)."""

    force: float
    frequency: float
    active: bool = True
    #: From the tool sheet, when the case gives one (SI; None otherwise): flow rate (m³/s),
    #: pressure drop (Pa), pump-open area (m²), shock-tool stiffness (N/m, recorded only).
    flow_rate: float | None = None
    pressure_drop: float | None = None
    pump_open_area: float | None = None
    shock_tool_stiffness: float | None = None

    def __post_init__(self):
        if not (self.force >= 0 and math.isfinite(self.force)):
            raise InputError(f"AOT force must be >= 0, got {self.force}", "aot.force")
        if not (self.frequency > 0 and math.isfinite(self.frequency)):
            raise InputError(f"AOT frequency must be > 0, got {self.frequency}", "aot.frequency")

    @property
    def omega(self) -> float:
        return 2 * math.pi * self.frequency


@dataclass(frozen=True)
class Component:
    """One row of a BHA sheet. Lengths and diameters in m, ``linear_mass`` in kg/m
    (including tool joints), moduli in Pa, density in kg/m3. ``length=None`` means
    "to surface" (fills the string up to MD 0)."""

    name: str
    length: float | None
    od: float
    id: float
    linear_mass: float
    tool_joint_od: float | None = None
    youngs_modulus: float = STEEL["youngs_modulus"]
    density: float = STEEL["density"]
    aot: AotTool | None = None

    def __post_init__(self):
        if self.length is not None and not self.length > 0:
            raise InputError(f"length must be positive, got {self.length}", "length")
        if not self.od > 0:
            raise InputError("od must be positive", "od")
        if not 0 <= self.id < self.od:
            raise InputError(f"id ({self.id} m) must be below od ({self.od} m)", "id")
        if self.tool_joint_od is not None and self.tool_joint_od < self.od:
            raise InputError("tool_joint_od is smaller than od", "tool_joint_od")
        if not self.linear_mass > 0:
            raise InputError("linear_mass must be positive", "linear_mass")

    @property
    def area(self) -> float:
        """Steel cross-section π/4 (OD² − ID²), m²."""
        return math.pi / 4 * (self.od ** 2 - self.id ** 2)

    @property
    def second_moment(self) -> float:
        """Area moment of inertia π/64 (OD⁴ − ID⁴), m⁴ (body; tool joints neglected)."""
        return math.pi / 64 * (self.od ** 4 - self.id ** 4)

    @property
    def contact_od(self) -> float:
        return self.tool_joint_od if self.tool_joint_od is not None else self.od


def buoyed_weight(linear_mass, fluid_density, steel_density=STEEL["density"]):
    """Buoyed weight per length w = m g (1 − ρ_f/ρ_s), N/m (buoyancy factor method,
    Archimedes on the closed-end steel volume m/ρ_s; same fluid inside and outside).

    linear_mass in kg/m, densities in kg/m3."""
    return np.asarray(linear_mass) * G * (1.0 - np.asarray(fluid_density) / steel_density)


@dataclass(frozen=True)
class DrillString:
    """Components from the bit up. At most one may have ``length=None`` (to surface)."""

    components: tuple[Component, ...]

    def __post_init__(self):
        if not self.components:
            raise InputError("the string has no components", "string")
        fill = [k for k, c in enumerate(self.components) if c.length is None]
        if len(fill) > 1:
            raise InputError("only one component may be 'to surface'", f"string[{fill[1]}].length")
        if fill and fill[0] != len(self.components) - 1:
            raise InputError("the 'to surface' component must be the top one",
                             f"string[{fill[0]}].length")

    def lengths(self, bit_depth: float) -> np.ndarray:
        """Component lengths (m, bit first) for the bit at ``bit_depth`` (m)."""
        fixed = np.array([c.length or 0.0 for c in self.components])
        if self.components[-1].length is None:
            fixed[-1] = bit_depth - fixed[:-1].sum()
            if fixed[-1] <= 0:
                raise InputError(
                    f"the BHA ({fixed[:-1].sum():.2f} m) is longer than the bit depth "
                    f"{bit_depth:.2f} m", "operation.bit_depth")
        elif fixed.sum() < bit_depth - 1e-6:
            raise InputError(f"the string ({fixed.sum():.2f} m) does not reach the surface from "
                             f"bit depth {bit_depth:.2f} m; give the top component 'to surface'",
                             "string")
        elif fixed.sum() > bit_depth + 1e-6:
            # More pipe than hole: what is above the rotary table is not in the well.
            below = np.cumsum(fixed) - fixed
            fixed = np.clip(bit_depth - below, 0.0, fixed)
        return fixed

    @property
    def aot_indices(self) -> list[int]:
        return [k for k, c in enumerate(self.components) if c.aot is not None]


#: Tool-sheet values of an AOT and their JSON keys in :func:`tool_rows`.
SHEET_KEYS = (("flow_rate", "flow_rate_m3_per_s"), ("pressure_drop", "pressure_drop_Pa"),
              ("pump_open_area", "pump_open_area_m2"),
              ("shock_tool_stiffness", "shock_tool_stiffness_N_per_m"))


def tool_rows(aots, components) -> list[dict]:
    """Per AOT on the mesh (``aots``: :class:`AotSpec`; ``components`` the string's):
    ``{name, md_m, frequency_Hz, force_N, active}`` plus the tool sheet's values when the
    case gave one (the ``tools`` of ``aotdrag run --json``)."""
    out = []
    for a in aots:
        row = {"name": a.name, "md_m": float(a.md), "frequency_Hz": float(a.frequency),
               "force_N": float(a.force), "active": bool(a.active)}
        tool = components[a.component].aot
        row.update({label: float(getattr(tool, key)) for key, label in SHEET_KEYS
                    if getattr(tool, key, None) is not None})
        out.append(row)
    return out


@dataclass(frozen=True)
class AotSpec:
    """An AOT placed on the mesh: at ``node`` (index into node arrays), ``md`` (m)."""

    name: str
    component: int
    node: int
    md: float
    force: float
    frequency: float
    active: bool

    @property
    def omega(self) -> float:
        return 2 * math.pi * self.frequency


@dataclass(frozen=True)
class Mesh:
    """The string placed in the hole at a bit depth; see ``docs/internals.md``."""

    md: np.ndarray
    position: np.ndarray
    tangent: np.ndarray
    h: np.ndarray
    tangent_e: np.ndarray
    curvature_e: np.ndarray
    od: np.ndarray
    id: np.ndarray
    contact_od: np.ndarray
    area: np.ndarray
    youngs: np.ndarray
    density: np.ndarray
    ea: np.ndarray
    ei: np.ndarray
    mass: np.ndarray
    weight: np.ndarray
    hole_d: np.ndarray
    clearance: np.ndarray
    mu_s: np.ndarray
    mu_d: np.ndarray
    v0: np.ndarray
    cased: np.ndarray
    component: np.ndarray
    components: tuple[str, ...]
    aots: tuple[AotSpec, ...]
    fluid_density: float
    bit_depth: float = field(default=0.0)
    #: Per component: the node carrying a blade's wall contact (bit: its face; other blades:
    #: their centre), −1 for components in contact along their length. See
    #: :func:`blade_components`.
    contact_node: np.ndarray | None = None

    @property
    def n(self) -> int:
        return len(self.h)

    @property
    def md_e(self) -> np.ndarray:
        return 0.5 * (self.md[1:] + self.md[:-1])

    @property
    def cos_inc_e(self) -> np.ndarray:
        return self.tangent_e[:, 2]

    @property
    def inclination_e(self) -> np.ndarray:
        return np.arccos(np.clip(self.tangent_e[:, 2], -1.0, 1.0))

    @cached_property
    def contact_radius(self) -> np.ndarray:
        """Torque arm of the wall contact, half the contact OD per element, m."""
        return 0.5 * self.contact_od

    @cached_property
    def friction_cache(self) -> dict:
        """Friction coefficients per slip state, filled by
        :func:`aotdrag.tnd.operations.mesh_friction`."""
        return {}

    @cached_property
    def critical_loads(self) -> tuple[np.ndarray, np.ndarray]:
        """Sinusoidal and helical critical buckling loads per element (N), computed once
        per mesh (they depend on geometry only); see :mod:`aotdrag.tnd.buckling`."""
        from .tnd import buckling
        kb = buckling.build_curvature(self.tangent_e, self.curvature_e)
        return buckling.critical_loads(self.ei, self.weight, self.inclination_e,
                                       self.clearance, kb)


#: Longest component that touches the wall at one place (a bit, a stabiliser, a short
#: under-reamer): a component no longer than this whose contact OD exceeds that of a
#: neighbour carries its wall contact as one resultant at its centre (the bit: at its face),
#: see ``docs/stiff-string.md``.
BLADE_MAX_LENGTH = 3.0

#: Fewest elements on a blade: the span between a blade's contact and the next support
#: (the bit face and a near-bit stabiliser's centre are ~1 m apart) needs a few nodes.
BLADE_ELEMENTS = 4

#: Around each blade (:data:`BLADE_ZONE` m on both sides; above the bit) elements are at
#: most :data:`BLADE_ZONE_ELEMENT` m: the spans between a blade and the next contact
#: (a near-bit stabiliser ~1 m above the bit face, the tangency point ~10 m above a
#: stabiliser) set the point loads, and a contact between nodes lands on the nearest node.
BLADE_ZONE = 30.0
BLADE_ZONE_ELEMENT = 0.25

#: Survey stations closer than this fraction of the element length to a node already on the
#: grid do not get a node of their own (no slivers of elements).
STATION_SNAP = 0.25


def blade_components(components, lengths) -> np.ndarray:
    """Which components are *blades*: short parts (length ≤ :data:`BLADE_MAX_LENGTH`) that are
    the bottom one (the bit) or whose contact OD is larger than that of a neighbour on the
    string (a full-gauge or under-gauge stabiliser, also next to the bit or to another
    stabiliser; a short sub as large as the collars around it is not). Components of zero
    length (above the surface) are skipped. Returns a bool array per component (bit
    first)."""
    on = [k for k, length in enumerate(lengths) if length > 0]
    out = np.zeros(len(components), bool)
    for j, k in enumerate(on):
        d = components[k].contact_od
        nb = [components[on[i]].contact_od for i in (j - 1, j + 1) if 0 <= i < len(on)]
        out[k] = lengths[k] <= BLADE_MAX_LENGTH + 1e-9 and bool(nb) and \
            (j == 0 or any(d > x + 1e-9 for x in nb))
    return out


def string_grid(lengths: np.ndarray, element_length: float, breaks=(), forced=(),
                min_elements=None, zones=()) -> tuple[np.ndarray, np.ndarray]:
    """Node distances from the bit s (m, increasing) and the component of each element.

    Each component is cut at the points of ``forced`` (always nodes: blade centres) and of
    ``breaks`` (survey stations, dropped within :data:`STATION_SNAP` × ``element_length``
    of another node) that fall inside it, and each piece is split into
    ceil(length / element_length) equal elements, and each component into at least
    ``min_elements[k]`` (default 1). Inside the intervals ``zones`` ((lo, hi) pairs) the
    elements are at most :data:`BLADE_ZONE_ELEMENT` long. All positions are distances from
    the bit, m."""
    if not element_length > 0:
        raise InputError("element_length must be positive", "model.element_length")
    forced = np.sort(np.asarray(forced, dtype=float))
    breaks = np.sort(np.asarray(breaks, dtype=float))
    snap = STATION_SNAP * element_length
    zones = [(float(a), float(b)) for a, b in zones]
    breaks = np.sort(np.concatenate([breaks, np.ravel(zones)]))
    fine = min(element_length, BLADE_ZONE_ELEMENT)
    s = [np.zeros(1)]
    comp = []
    start = 0.0
    for k, length in enumerate(lengths):
        if length <= 0:
            continue
        end = start + length
        fixed = sorted([start, end] + [x for x in forced if start + 1e-9 < x < end - 1e-9])
        # a station is a node unless within snap of the nearest node below (a station kept
        # before it, or a fixed cut) or of the next fixed cut above
        kept, i, last = [], 0, -math.inf
        for x in breaks[(breaks > start) & (breaks < end)].tolist():
            while fixed[i] < x:
                i += 1
            if x - max(fixed[i - 1], last) >= snap and fixed[i] - x >= snap:
                kept.append(x)
                last = x
        cuts = np.array(sorted(fixed + kept))
        least = 1 if min_elements is None else int(min_elements[k])
        a, b = cuts[:-1], cuts[1:]
        mid = 0.5 * (a + b)
        el = np.full(a.size, float(element_length))
        for lo, hi in zones:
            el[(lo <= mid) & (mid <= hi)] = fine
        n = np.maximum(np.maximum(np.ceil((b - a) / el - 1e-9),
                                  np.ceil(least * (b - a) / length - 1e-9)), 1).astype(int)
        first = np.cumsum(n) - n
        step = np.arange(1, int(n.sum()) + 1) - np.repeat(first, n)
        s.append(np.repeat(a, n) + np.repeat(b - a, n) * step / np.repeat(n, n))
        comp.append(np.full(int(n.sum()), k))
        start = end
    return np.concatenate(s), np.concatenate(comp)


#: curvature_breaks per survey (a survey is immutable; a sweep meshes it at every depth).
_BREAKS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def curvature_breaks(survey) -> np.ndarray:
    """MDs (m) of the survey stations where the curvature vector of the minimum-curvature
    path changes (the build/turn rate or the plane of the bend): the nodes a mesh needs so
    that no element averages two arcs."""
    try:
        return _BREAKS[survey]
    except (KeyError, TypeError):
        pass
    out = _curvature_breaks(survey)
    out.setflags(write=False)
    try:
        _BREAKS[survey] = out
    except TypeError:        # not weakly referable: not cached
        pass
    return out


def _curvature_breaks(survey) -> np.ndarray:
    md = np.asarray(survey.md, dtype=float)
    if md.size < 3:
        return np.zeros(0)
    t = _survey.interpolate(survey, md, positions=False)[1]
    _, kap = chord_geometry(t, np.diff(md))
    jump = np.linalg.norm(kap[1:] - kap[:-1], axis=1)
    scale = np.maximum(np.linalg.norm(kap[1:], axis=1), np.linalg.norm(kap[:-1], axis=1))
    return md[1:-1][jump > 1e-6 * scale + 1e-9]


def chord_geometry(tangent: np.ndarray, h: np.ndarray):
    """Unit chord direction and curvature vector (rad/m) of each minimum-curvature arc
    between consecutive node tangents: |κ| = dogleg / h, pointing along t_b − t_a."""
    ta, tb = tangent[:-1], tangent[1:]
    chord = ta + tb
    chord /= np.linalg.norm(chord, axis=1, keepdims=True)
    cosd = np.clip(np.einsum("ij,ij->i", ta, tb), -1.0, 1.0)
    dogleg = np.arccos(cosd)
    diff = tb - ta
    norm = np.linalg.norm(diff, axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        direction = np.where(norm[:, None] > 1e-15, diff / norm[:, None], 0.0)
    return chord, direction * (dogleg / h)[:, None]


def build_mesh(survey, wellbore: Wellbore, string: DrillString, bit_depth: float,
               element_length: float = 1.0, fluid_density: float = 1000.0) -> Mesh:
    """Place ``string`` with the bit at ``bit_depth`` (m) in ``survey`` / ``wellbore``
    and discretise it: nodes on component boundaries, on the survey stations where the
    curvature changes (:func:`curvature_breaks`), on the hole's section boundaries and at
    blade centres
    (:func:`blade_components`); ``element_length`` (m) is the longest element."""
    if not bit_depth > 0:
        raise InputError("bit_depth must be positive", "operation.bit_depth")
    if bit_depth > wellbore.depth + 1e-6:
        raise InputError(f"bit depth {bit_depth:.2f} m is below the bottom of the hole "
                         f"({wellbore.depth:.2f} m)", "operation.bit_depth")
    lengths = string.lengths(bit_depth)
    blades = blade_components(string.components, lengths)
    tops = np.cumsum(lengths)
    centres = (tops - 0.5 * lengths)[blades]
    centres = centres[centres > 0.5 * lengths[0] + 1e-9] if blades[0] else centres
    # nodes at the curvature breaks and at the section boundaries (casing shoes), where the
    # friction and the hole size jump: an element straddling either converges first order
    stations = bit_depth - np.concatenate([curvature_breaks(survey), wellbore.bottoms[:-1]])
    zones = [(max(c - BLADE_ZONE, 0.0), c + BLADE_ZONE)
             for c in np.append(centres, 0.0 if blades[0] else [])]
    s, comp = string_grid(lengths, element_length, stations[stations > 0], centres,
                          np.where(blades, BLADE_ELEMENTS, 1), zones)
    # Surface to bit.
    md = (bit_depth - s)[::-1].copy()
    md[0] = 0.0 if abs(md[0]) < 1e-9 else md[0]
    comp = comp[::-1].copy()
    position, tangent = _survey.interpolate(survey, md)
    h = np.diff(md)
    tangent_e, curvature_e = chord_geometry(tangent, h)

    comps = string.components
    def col(name):
        return np.array([getattr(c, name) for c in comps], dtype=float)[comp]
    od, idd, contact = col("od"), col("id"), col("contact_od")
    area, youngs, rho = col("area"), col("youngs_modulus"), col("density")
    mass = col("linear_mass")
    hole = wellbore.properties(0.5 * (md[1:] + md[:-1]))
    clearance = 0.5 * (hole["diameter"] - contact)
    bad = np.nonzero(clearance < -1e-9)[0]
    if bad.size:
        e = bad[0]
        raise InputError(
            f"{comps[comp[e]].name} (contact OD {contact[e] / 0.0254:.3f} in) does not fit in the "
            f"hole (diameter {hole['diameter'][e] / 0.0254:.3f} in) at MD {md[e]:.1f} m",
            f"string[{comp[e]}]")
    clearance = np.maximum(clearance, 0.0)  # a full-gauge bit or stabiliser touches the wall

    # The node that carries each blade's wall contact: its centre, the bit's face.
    contact_node = np.full(len(comps), -1)
    n_el = len(comp)
    for k in np.nonzero(blades)[0]:
        elems = np.nonzero(comp == k)[0]
        if elems.size == 0:
            continue
        if elems[-1] == n_el - 1 and k == 0:
            contact_node[k] = n_el
        else:
            mid = 0.5 * (md[elems[0]] + md[elems[-1] + 1])
            contact_node[k] = int(np.argmin(np.abs(md - mid)))

    aots = []
    for k in string.aot_indices:
        c = comps[k]
        elems = np.nonzero(comp == k)[0]
        if elems.size == 0:
            continue  # above the surface at this depth
        # Excitation node: the middle of the tool.
        mid_md = 0.5 * (md[elems[0]] + md[elems[-1] + 1])
        node = int(np.argmin(np.abs(md - mid_md)))
        aots.append(AotSpec(c.name, k, node, float(md[node]), c.aot.force, c.aot.frequency,
                            c.aot.active))
    return Mesh(
        md=md, position=position, tangent=tangent, h=h, tangent_e=tangent_e,
        curvature_e=curvature_e, od=od, id=idd, contact_od=contact, area=area, youngs=youngs,
        density=rho, ea=youngs * area, ei=youngs * np.pi / 64 * (od ** 4 - idd ** 4), mass=mass,
        weight=buoyed_weight(mass, fluid_density, rho), hole_d=hole["diameter"],
        clearance=clearance, mu_s=hole["mu_s"], mu_d=hole["mu_d"], v0=hole["v0"],
        cased=hole["cased"], component=comp, components=tuple(c.name for c in comps),
        aots=tuple(aots), fluid_density=float(fluid_density), bit_depth=float(bit_depth),
        contact_node=contact_node)


# --- moving a tool along the string (the AOT placement optimiser's candidates) ------------

#: Pieces shorter than this (m) are rounding, not pipe: dropped, the tool snapped onto the end.
PLACE_TOL = 1e-9


def _with(c: Component, **changes) -> Component:
    return dataclasses.replace(c, **changes)


def _pieces_of_one(a: Component, b: Component) -> bool:
    """Whether ``a`` and ``b`` are two pieces of one component (all but the length equal)."""
    return _with(a, length=None) == _with(b, length=None)


def _extended(c: Component, extra: float) -> Component:
    return c if c.length is None else _with(c, length=c.length + extra)


def remove_tool(string: DrillString, index: int) -> DrillString:
    """``string`` without component ``index`` (a tool), its length given back to pipe.

    The tool's place is filled by the longer of its two neighbours (the pipe rather than a
    sub or a shock tool next to it; a "to surface" component counts as the longest, the
    one below wins a tie), lengthened by the tool's length; when the neighbours are pieces
    of one component (:func:`insert_tool` split it) they are joined again. Every other
    component is unchanged, and the total length is kept."""
    comps = list(string.components)
    if not 0 <= index < len(comps):
        raise InputError(f"no component {index} in a string of {len(comps)}", "string")
    tool = comps[index]
    if tool.length is None:
        raise InputError(f"{tool.name} is the 'to surface' component, not a tool", "string")
    if len(comps) == 1:
        raise InputError("the string is only the tool", "string")
    below = comps[index - 1] if index > 0 else None
    above = comps[index + 1] if index + 1 < len(comps) else None
    if below is not None and above is not None and _pieces_of_one(below, above):
        length = None if above.length is None else below.length + tool.length + above.length
        joined = _with(below, length=length)
        return DrillString(tuple(comps[:index - 1] + [joined] + comps[index + 2:]))
    def reach(c):
        return -math.inf if c is None else (math.inf if c.length is None else c.length)
    if reach(below) >= reach(above):
        return DrillString(tuple(comps[:index - 1] + [_extended(below, tool.length)]
                                 + comps[index + 1:]))
    return DrillString(tuple(comps[:index] + [_extended(above, tool.length)]
                             + comps[index + 2:]))


def insert_at(comps, tool: Component, bottom: float, bit_depth: float | None = None,
              solid=lambda c: c.aot is not None) -> list:
    """``comps`` (bit first) with ``tool`` inside the component that holds it, its bottom
    ``bottom`` (m) above the bit: the one placing rule of the string.

    That component is split in two pieces that keep its properties and the tool's length
    replaces the same length of it, so the total length is kept and the mass changes by
    L_tool (m_tool − m_pipe) (linear masses in kg/m). The tool must fit inside one
    component that is not ``solid`` (an AOT, by default) and, with ``bit_depth`` (m), below
    the surface. Pieces shorter than :data:`PLACE_TOL` are dropped.

    Raises
    ------
    InputError : field ``distance_above_bit``, naming the tool and its span.
    """
    if tool.length is None:
        raise InputError("a tool needs a length, not 'to surface'", "string")
    lo, hi = float(bottom), float(bottom) + tool.length
    span = f"{tool.name} ({lo:.2f} to {hi:.2f} m above the bit)"
    if not math.isfinite(lo) or lo < -PLACE_TOL:
        raise InputError(f"{span} reaches below the bit", "distance_above_bit")
    if bit_depth is not None and hi > bit_depth + PLACE_TOL:
        raise InputError(f"{span} reaches above the surface (bit depth {bit_depth:.2f} m)",
                         "distance_above_bit")
    starts, top = [], 0.0
    for c in comps:
        starts.append(top)
        top += math.inf if c.length is None else c.length
    if lo >= top - PLACE_TOL:
        raise InputError(f"{span} is above the top of the string ({top:.2f} m)",
                         "distance_above_bit")
    j = max(k for k, x in enumerate(starts) if x <= lo + PLACE_TOL)
    k = next(k for k in range(j, len(comps)) if k + 1 == len(comps)
             or hi <= starts[k + 1] + PLACE_TOL)
    for c in comps[j:k + 1]:
        if solid(c):
            kind = "AOT" if c.aot is not None else "tool"
            raise InputError(f"{span} overlaps the {kind} {c.name}", "distance_above_bit")
    if k > j:
        raise InputError(f"{span} straddles {comps[j].name} and {comps[j + 1].name}: it "
                         f"crosses the top of {comps[j].name} ({starts[j + 1]:.2f} m above the "
                         "bit); it must sit inside one component", "distance_above_bit")
    c, low = comps[j], max(lo - starts[j], 0.0)
    new = [_with(c, length=low)] if low > PLACE_TOL else []
    new.append(tool)
    if c.length is None:
        new.append(c)
    elif (high := c.length - tool.length - low) > PLACE_TOL:
        new.append(_with(c, length=high))
    return list(comps[:j]) + new + list(comps[j + 1:])


def insert_tool(string: DrillString, tool: Component, distance_above_bit: float,
                bit_depth: float | None = None) -> DrillString:
    """``string`` with ``tool`` inserted so that its middle (the excitation point of an AOT)
    is ``distance_above_bit`` (m) from the bit (:func:`insert_at`)."""
    if tool.length is None:
        raise InputError("a tool needs a length", "string")
    return DrillString(tuple(insert_at(string.components, tool, float(distance_above_bit)
                                       - 0.5 * tool.length, bit_depth)))


def place(components, placed, bit_depth: float) -> list:
    """The case's string with tools given by position placed inside the pipe they fall in.

    ``components`` : the case's components, bit first; ``placed`` : ``[(index, key, value)]``
    for those given by position, ``key`` ``above_bit`` (m from the bit to the tool's bottom)
    or ``md`` (m, the tool's bottom at ``bit_depth``). Each placed tool is taken out of the
    sequence and put in by :func:`insert_at` (in the order given; a tool placed before is
    not split by the next).

    Raises
    ------
    InputError : field ``string[index].at.<key>`` (or ``string[index].length`` for a tool
        without a length), the message :func:`insert_at`'s.
    """
    moved = {k for k, _, _ in placed}
    seq = [c for k, c in enumerate(components) if k not in moved]
    tools = set()
    for k, key, value in placed:
        tool = components[k]
        if tool.length is None:
            raise InputError("a placed tool needs its length, not 'to surface'",
                             f"string[{k}].length")
        try:
            seq = insert_at(seq, tool, value if key == "above_bit" else bit_depth - value,
                            bit_depth, lambda c: c.aot is not None or id(c) in tools)
        except InputError as exc:
            raise InputError(exc.message, f"string[{k}].at.{key}") from None
        tools.add(id(tool))
    return seq


def place_tool(string: DrillString, tool_index: int, distance_above_bit: float,
               bit_depth: float | None = None, tool: Component | None = None) -> DrillString:
    """``string`` with its tool ``tool_index`` moved so that the tool's middle is
    ``distance_above_bit`` (m) from the bit, the rest of the string kept as it is.

    The rule (:func:`remove_tool` then :func:`insert_tool`): the tool's old place is
    filled with its longer neighbour, the pipe next to it, lengthened by the tool's length
    (two pieces of one pipe are joined again); at the new place the component there is
    split in two pieces that keep its properties, and the tool's length replaces the same
    length of it. So the total length is kept exactly, the order and properties of every
    other component are unchanged, and the mass changes by L_tool (m_filler − m_replaced),
    linear masses in kg/m: zero when both are the same pipe; against the string without
    the tool, the tool-vs-pipe difference L_tool (m_tool − m_replaced). Placing the tool
    back where it was gives the original string (when the new place is inside a component,
    not at one of its ends). ``tool`` (optional): the component to insert instead (the
    tool with another force or frequency)."""
    removed = remove_tool(string, tool_index)
    return insert_tool(removed, tool or string.components[tool_index], distance_above_bit,
                       bit_depth)


def tool_position(string: DrillString, index: int) -> float:
    """Distance (m) from the bit to the middle of component ``index``."""
    comps = string.components
    if comps[index].length is None:
        raise InputError(f"{comps[index].name} has no length ('to surface')", "string")
    return float(sum(c.length for c in comps[:index]) + 0.5 * comps[index].length)
