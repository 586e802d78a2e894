"""Damping of the axial vibration beyond Coulomb friction: the mud's viscous shear, the
tool joints' contact in the vertical and the hook's compliance (issue 20).

The same three terms enter the time domain (:mod:`aotdrag.dynamics.axial`) and the
frequency domain (:mod:`aotdrag.dynamics.harmonic`); this module derives them, per
element of an axial grid, from a :class:`Damping` (the case's ``damping:`` block, SI).
Derivations and the chosen defaults are in ``docs/dynamics-string.md`` ("Damping beyond
friction").

Mud viscous damping
-------------------
A pipe oscillating axially, u(t) = Re(U e^{i omega t}), shears the mud on its outer wall
(annulus, the hole wall at rest a gap g = (D_hole - OD)/2 away) and on its inner wall (the
mud column, no wall beyond its axis).  Plane oscillatory Couette flow (Stokes' second
problem in a layer; Landau & Lifshitz, Fluid Mechanics, section 24; Schlichting,
Boundary-Layer Theory, ch. 5) gives the wall shear per unit area and unit wall velocity::

    Z(g) = mu k coth(k g)     (a fixed wall at g; annulus)
    Z(g) = mu k tanh(k g)     (a stress-free plane at g; the bore, g = ID/2)
    k = (1 + i)/delta,  delta = sqrt(2 nu / omega)  (Stokes layer thickness)

Its real part is the damping per unit wall area (Pa s/m), its imaginary part an added
mass.  Limits: g >> delta: Re Z = mu/delta = sqrt(rho mu omega / 2) for both walls;
annulus g << delta: mu/g (the laminar Couette slot of Bourgoyne et al. 1986, ch. 4, whose
steady surge/swab is :mod:`aotdrag.tnd.viscous`); bore g << delta: Re Z -> 0 (the mud
column moves with the pipe).  The linear damping per unit length is::

    c = pi OD Re Z_annulus + pi ID Re Z_bore       (N s/m per m)             (D1)

With a Bingham mud the plastic viscosity is mu (the yield stress, a Coulomb-like wall
stress, is left out: it is no linear term); a power-law mud takes its apparent viscosity
K gamma^(n-1) at the wall shear rate gamma = V_ref/delta of a velocity amplitude V_ref
(:data:`REFERENCE_VELOCITY`), solved with delta(mu) by fixed point.  The damping acts on
the relative velocity u' only: the mean drag at the steady slip V is the static T&D's
(surge/swab, :mod:`aotdrag.tnd.viscous`).

Tool-joint contact
------------------
A soft string gives no wall contact where the hole is straight and vertical, but tool
joints touch the casing there (lateral vibration, the hole's small tortuosity).  An
equivalent side force F_tj per joint, spread over the joint spacing s_j, is a minimum
normal load f_n >= F_tj / s_j (N/m) with the hole's Coulomb friction, in the dynamics
only (the static T&D is left as it is).

Hook compliance
---------------
The top is then no held node: the travelling block (mass M_b, from the case's block
weight) hangs on n lines between crown and block, each about L_l long. One rope of
length L = n L_l (+ fast and dead line, neglected) carries the tension; a block motion x
stretches the rope by n x, so the lines' stiffness is n^2 E_r A_r / L = n E_r A_r / L_l,
in series with the derrick's k_d::

    k_hook = 1 / (L_l / (n E_r A_r) + 1 / k_d)                               (D2)

The top node gets the block mass and a spring k_hook to ground; in the frequency domain
the dynamic stiffness k_hook - M_b omega^2 of the top node.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..units import G

__all__ = [
    "DEFAULT_VISCOSITY",
    "UNDAMPED_WAVE_TRAVEL",
    "Damping",
    "GridDamping",
    "grid_damping",
    "hook_stiffness",
    "line_stiffness",
    "mud_viscosity",
    "on_grid",
    "reaches_top",
    "recommended",
    "stokes_layer",
    "viscous_damping",
    "wall_impedance",
    "wave_travel_warning",
]

#: Viscosity (Pa s) of a case whose mud has no rheology: water's 1 cP, the least any
#: water- or oil-based drilling fluid has (so the damping it gives is a lower bound).
DEFAULT_VISCOSITY = 1e-3
#: Velocity amplitude (m/s) at which a power-law mud's apparent viscosity is taken.
REFERENCE_VELOCITY = 0.1
#: Recommended equivalent side force per tool joint in the vertical (N) and joint spacing.
RECOMMENDED_JOINT_FORCE = 200.0
DEFAULT_JOINT_SPACING = 9.144
#: Wire rope: E on the metallic area (Pa), metallic area / d^2, line diameter (m), the
#: length crown -> block (m) and the derrick's stiffness (N/m) when the case gives none.
ROPE_MODULUS = 1.0e11
ROPE_FILL = 0.40
DEFAULT_LINE_DIAMETER = 0.034925      # 1 3/8 in
DEFAULT_LINE_LENGTH = 30.0
DEFAULT_DERRICK_STIFFNESS = 5.0e7
#: Lines strung when the case has no ``rig:``.
DEFAULT_LINES = 10
#: Travelling mass (kg: block, hook, top drive) when the case gives no block weight.
DEFAULT_BLOCK_MASS = 25000.0
#: Warning code of an optimum whose zone rests on wave travel nothing but friction damps.
UNDAMPED_WAVE_TRAVEL = "undamped_wave_travel"


@dataclass(frozen=True)
class Damping:
    """Damping beyond friction, SI (the case's ``damping:`` block; all off by default).

    mud : mud viscous damping (D1) on.   viscosity : Pa s where the mud has no rheology
    (default :data:`DEFAULT_VISCOSITY`).   rheology : the case's
    :class:`~aotdrag.tnd.viscous.Rheology` or None.   fluid_density : kg/m^3.
    joint_force : equivalent side force per tool joint in the vertical, N (0: off).
    joint_spacing : m.   hook : hook compliance on (top = spring + block mass).
    hook_stiffness : N/m (None: (D2) from ``lines``, ``line_diameter``, ``line_length``,
    ``derrick_stiffness``).   block_mass : travelling mass, kg (None: the operation's block
    weight / g, else :data:`DEFAULT_BLOCK_MASS`).
    """

    mud: bool = False
    viscosity: float = DEFAULT_VISCOSITY
    rheology: object = None
    fluid_density: float = 1000.0
    joint_force: float = 0.0
    joint_spacing: float = DEFAULT_JOINT_SPACING
    hook: bool = False
    hook_stiffness: float | None = None
    block_mass: float | None = None
    lines: int = DEFAULT_LINES
    line_diameter: float = DEFAULT_LINE_DIAMETER
    line_length: float = DEFAULT_LINE_LENGTH
    derrick_stiffness: float = DEFAULT_DERRICK_STIFFNESS

    def __post_init__(self):
        for name in ("viscosity", "joint_spacing", "line_diameter", "line_length",
                     "derrick_stiffness"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise InputError(f"{name} must be a finite number > 0, got {v:g}",
                                 f"damping.{name}")
        for name in ("joint_force", "fluid_density"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise InputError(f"{name} must be a finite number >= 0, got {v:g}",
                                 f"damping.{name}")
        for name in ("hook_stiffness", "block_mass"):
            v = getattr(self, name)
            if v is not None and not (math.isfinite(v) and v > 0):
                raise InputError(f"{name} must be a finite number > 0, got {v:g}",
                                 f"damping.{name}")
        if int(self.lines) < 1:
            raise InputError("lines must be >= 1", "damping.lines")

    @property
    def active(self) -> bool:
        return self.mud or self.joint_force > 0 or self.hook

    def top_spring(self, block_weight: float = 0.0):
        """(k_hook N/m, M_b kg) of the top node, or None with the hook held."""
        if not self.hook:
            return None
        k = self.hook_stiffness if self.hook_stiffness is not None else hook_stiffness(
            self.lines, self.line_diameter, self.line_length, self.derrick_stiffness)
        m = self.block_mass if self.block_mass is not None else (
            float(block_weight) / G if block_weight and block_weight > 0
            else DEFAULT_BLOCK_MASS)
        return float(k), float(m)

    def __str__(self) -> str:
        on = [n for n, v in (("mud", self.mud), (f"joints {self.joint_force:g} N",
                                                  self.joint_force > 0), ("hook", self.hook))
              if v]
        return "+".join(on) or "off"

    def describe(self) -> dict:
        return {"mud": self.mud, "viscosity_Pa_s": self.viscosity,
                "rheology": None if self.rheology is None else self.rheology.kind,
                "joint_force_N": self.joint_force, "joint_spacing_m": self.joint_spacing,
                "hook": self.hook, "hook_stiffness_N_per_m": self.hook_stiffness,
                "block_mass_kg": self.block_mass}


def stokes_layer(viscosity, density, omega):
    """Stokes layer thickness delta = sqrt(2 nu / omega) (m); nu = mu / rho."""
    return np.sqrt(2.0 * np.asarray(viscosity, float) / (float(density) * float(omega)))


def wall_impedance(viscosity, density, omega, gap, wall="fixed"):
    """Complex wall shear per unit area and wall velocity Z (Pa s/m) of plane oscillatory
    Couette flow (module docstring): mu k coth(k g) with a fixed wall at ``gap`` (m),
    mu k tanh(k g) with a stress-free plane there (``wall="free"``); k = (1+i)/delta."""
    mu = np.asarray(viscosity, float)
    delta = stokes_layer(mu, density, omega)
    kg = (1 + 1j) * np.asarray(gap, float) / delta
    # coth / tanh of a large argument is 1: clip so that exp does not overflow
    kg = np.where(np.real(kg) > 40.0, 40.0 * (1 + 1j), kg)
    t = np.tanh(kg)
    ratio = 1.0 / t if wall == "fixed" else t
    return mu * (1 + 1j) / delta * ratio


def mud_viscosity(rheology, default, density, omega, v_ref=REFERENCE_VELOCITY) -> float:
    """The linear viscosity (Pa s) of the damping: newtonian mu, bingham PV, power law
    K (v_ref/delta)^(n-1) with delta(mu) solved by fixed point; ``default`` without
    rheology."""
    if rheology is None:
        return float(default)
    if rheology.kind in ("newtonian", "bingham"):
        return float(rheology.viscosity)
    mu = float(rheology.k)
    for _ in range(100):
        rate = v_ref / float(stokes_layer(mu, density, omega))
        new = float(rheology.k) * rate ** (rheology.n - 1.0)
        if abs(new - mu) <= 1e-12 * mu:
            break
        mu = math.sqrt(mu * new)        # geometric relaxation: converges for any n > 0
    return mu


def viscous_damping(od, id, hole_d, viscosity, density, omega):
    """Damping per unit length c (N s/m per m) of (D1): pi OD Re Z(annulus) +
    pi ID Re Z(bore) for pipe OD, ID and hole diameter ``hole_d`` (m)."""
    od, id_ = np.asarray(od, float), np.asarray(id, float)
    gap = np.maximum(0.5 * (np.asarray(hole_d, float) - od), 1e-4)
    outer = np.real(wall_impedance(viscosity, density, omega, gap, "fixed"))
    inner = np.real(wall_impedance(viscosity, density, omega, np.maximum(0.5 * id_, 1e-6),
                                   "free"))
    return math.pi * od * outer + math.pi * id_ * np.where(id_ > 0, inner, 0.0)


def line_stiffness(lines, line_diameter, line_length, modulus=ROPE_MODULUS,
                   fill=ROPE_FILL) -> float:
    """n E_r A_r / L_l (N/m): ``lines`` between crown and block of a rope of diameter
    ``line_diameter`` (m, metallic area ``fill`` d^2), each ``line_length`` (m) long."""
    return int(lines) * modulus * fill * float(line_diameter) ** 2 / float(line_length)


def hook_stiffness(lines, line_diameter, line_length, derrick_stiffness) -> float:
    """(D2): the lines' stiffness in series with the derrick's (N/m)."""
    k_line = line_stiffness(lines, line_diameter, line_length)
    return 1.0 / (1.0 / k_line + 1.0 / float(derrick_stiffness))


@dataclass(frozen=True)
class GridDamping:
    """The damping on an axial grid: ``c`` per element (N s/m per m), the minimum normal
    load per element ``f_min`` (N/m) and the top spring ``(k, M)`` or None."""

    c: np.ndarray
    f_min: np.ndarray
    top: tuple | None


def grid_damping(damping: Damping | None, mesh, grid_md, omega,
                 block_weight=0.0) -> GridDamping | None:
    """:class:`GridDamping` on the grid of node MDs ``grid_md`` (m) for the excitation
    ``omega`` (rad/s; several tools: the lowest, whose thicker Stokes layer damps least).
    The per-element geometry is the mesh element's at each grid element's mid-point. None
    when ``damping`` is None or nothing is on."""
    if damping is None or not damping.active:
        return None
    md = np.asarray(grid_md, float)
    mid = 0.5 * (md[1:] + md[:-1])
    k = np.clip(np.searchsorted(np.asarray(mesh.md, float), mid) - 1, 0, mesh.n - 1)
    c = np.zeros(mid.size)
    if damping.mud:
        mu = mud_viscosity(damping.rheology, damping.viscosity, damping.fluid_density, omega)
        c = viscous_damping(np.asarray(mesh.od, float)[k], np.asarray(mesh.id, float)[k],
                            np.asarray(mesh.hole_d, float)[k], mu,
                            max(damping.fluid_density, 1.0), omega)
    f_min = np.full(mid.size, damping.joint_force / damping.joint_spacing)
    return GridDamping(c, f_min, damping.top_spring(block_weight))


def on_grid(damping: Damping | None, mesh, grid, omega, block_weight=0.0):
    """``(grid, c_visc, hook)``: an axial grid (``md`` m, ``contact_force`` N per node)
    with the damping of :func:`grid_damping` at ``omega`` (rad/s) applied as the time
    domain takes it: the contact force raised to the tool joints' minimum load, the mud's
    viscous damping per element (N s/m per m; None where it is zero everywhere) and the
    hook's spring-mass top (D2; None: none). Without damping the grid as it is, None,
    None."""
    extra = grid_damping(damping, mesh, grid.md, omega, block_weight)
    if extra is None:
        return grid, None, None
    grid = dataclasses.replace(grid, contact_force=np.maximum(grid.contact_force,
                                                              extra.f_min))
    return grid, (extra.c if np.any(extra.c > 0) else None), extra.top


#: Relative change of the gain with :func:`recommended` damping beyond which an optimum
#: whose zone reaches the top is said to rest on undamped wave travel: the models' own
#: accuracy target against the coupled dynamics (issue 20, "within 5 %").
WAVE_TRAVEL_SHIFT = 0.05


def recommended(rheology=None, fluid_density=1000.0, lines=None) -> Damping:
    """``damping: recommended``: the mud's viscous damping (its rheology, else 1 cP),
    :data:`RECOMMENDED_JOINT_FORCE` per tool joint and the hook (D2)."""
    return Damping(mud=True, rheology=rheology, fluid_density=float(fluid_density),
                   joint_force=RECOMMENDED_JOINT_FORCE, hook=True,
                   **({} if lines is None else {"lines": int(lines)}))


def reaches_top(zones, top_md: float, tol: float = 1.0):
    """The first active zone that reaches the top of the string (its top within ``tol`` m
    of ``top_md``, or the whole string), else None."""
    for z in zones:
        top = getattr(z, "zone_top_m", None)
        if getattr(z, "active", True) and (getattr(z, "whole_string", False)
                                           or (top is not None and top <= top_md + tol)):
            return z
    return None


def wave_travel_warning(damping: Damping | None, zones, top_md: float, gain: float,
                        gain_damped):
    """``(code, md, message, shift)`` of :data:`UNDAMPED_WAVE_TRAVEL`, or None.

    Said when (1) a tool's zone reaches the top of the string (:func:`reaches_top`), (2)
    friction is the only damping (``damping`` None, or no ``mud``), and (3) the hookload
    gain ``gain`` (N) moves by more than :data:`WAVE_TRAVEL_SHIFT` once the
    :func:`recommended` damping is on: ``gain_damped()`` returns that gain (N; called only
    when (1) and (2) hold). A zone over the whole string of a sliding lateral is common
    and its gain barely moves with damping (docs/aot-models.md, "Damping beyond
    friction"); a tool in a vertical, whose gain rests on waves reflected at a held hook,
    moves by tens of per cent.
    """
    if damping is not None and damping.mud:
        return None
    z = reaches_top(zones, top_md)
    if z is None:
        return None
    damped = float(gain_damped())
    shift = damped / gain - 1.0 if gain else math.inf
    if not abs(shift) > WAVE_TRAVEL_SHIFT:
        return None
    return (UNDAMPED_WAVE_TRAVEL, float(z.md_m),
            (f"the zone of {z.name or 'the tool'} at MD {z.md_m:,.0f} m reaches the top of "
            f"the string and its hookload gain moves by {100 * shift:+.0f} % (from "
            f"{gain / 1e3:,.1f} to {damped / 1e3:,.1f} kN) with damping: recommended: the "
             "optimum rests on undamped wave travel (friction is the only damping)"), shift)
