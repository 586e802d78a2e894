"""Axial FE dynamics (Eq. 3) on the mesh of a real case: :func:`simulate`.

The dynamic path of the design: ``Mesh + f_n(x) + AOTs -> axial FE time integration ->
displacement envelope -> numerical L, u_max, time-averaged tension``.  It does for the
mesh of any case what :func:`aotdrag.dynamics.simulate_straight` does for the straight
string of the paper's Table 1, with the same physics and the same integrator
(:mod:`aotdrag.dynamics.axial`: explicit central differences, lumped mass, exact
node-local Coulomb stick/slip projection) and the same periodic driver
(:mod:`aotdrag.dynamics.periodic`: one :class:`~aotdrag.dynamics.periodic.AxialProblem`
built from the re-discretised grid).  Choices, all documented in
``docs/dynamics-string.md``:

Inputs taken from the case
--------------------------
* ``f_n(x)``: the wall contact force per length of the static T&D *without* AOT
  (``TndResult.contact_force``), held constant in time (paper, Eq. 2).
* friction per element from the mesh: ``mu_s, mu_d, v0`` (Eq. 1).
* the reference friction of the static state, ``mu_ref`` per element: the signed axial
  coefficient the static T&D used (``TndResult.mu_axial``; ``mu(ROP)`` for slide and
  drilling, ``+-mu_s`` impending slip at rest).  The relative friction is
  ``f_a = -[mu(V + u') - mu_ref] f_n`` with the slip velocity ``V`` = the operation's axial
  speed (ROP for slide / drilling, +-trip speed for trips).  For ``mu_ref = mu(V)`` this
  is exactly Eq. 2 as in :func:`~aotdrag.dynamics.simulate_bar`.
* mass per length: ``mesh.mass`` (linear mass incl. tool joints, kg/m).  No fluid added
  mass by default: for axial motion the mud inside and around the pipe is not carried
  along (only pressure on shoulders and shear couple it); ``added_mass="internal"`` adds the
  internal mud column ``rho_f pi ID^2/4`` as an upper bound.
* axial stiffness: ``mesh.ea`` (E times the steel body area).
* rotation (``drill_rotating``, ``rotate_off_bottom``): the surface speed
  ``v_rot = rotary speed x contact radius`` per element.  The contact then always slides
  and the axial friction is ``-mu(s) f_n w / s`` with ``w = V + u'`` and ``s = sqrt(w^2 +
  v_rot^2)`` (the friction vector opposes the total slip; the rotating kernel of
  :mod:`aotdrag.dynamics.axial`), and the reference coefficient is the axial part of the
  static split, ``mu(s_0) V / s_0`` (``TndResult.mu_axial``).  The torque is not modelled
  dynamically (the rotation is imposed and steady).

Re-discretisation
-----------------
The explicit step is set by the shortest element (CFL), and a case mesh has short BHA
pieces (a 0.15 m bit, a 0.82 m shoe).  The string is therefore re-discretised into
near-uniform elements of about ``element_length`` (default: the median element of the
mesh, at most 1/40 of the shortest excitation wavelength), with a node exactly at every
tool.  Per new element the integrals over the old elements are kept exactly: mass
``int m ds``, compliance ``int ds/EA`` (springs in series), normal load ``int f_n ds`` and
friction capacity ``int mu f_n ds`` (mu_s, mu_d, mu_ref and v0 load-weighted).

Boundary conditions
-------------------
Top (node 0): ``"fixed"`` (held by the hook) by default, or ``"free"``; with the case's
``damping: {hook: true}`` a spring-mass (``"hook"``: the drilling line and derrick with the
block's mass, :mod:`aotdrag.dynamics.damping`, which also gives the mud's viscous damping
and the tool joints' contact).  Bit: free by
default for *every* operation.  The static T&D of an on-bottom operation imposes the WOB
(the bit tension is -WOB whatever the friction) and lets the hookload change; in the
relative problem (displacement relative to the static state) an imposed constant bit force
is a free end.  Then the mean WOB change is zero by construction and the whole mean
friction reduction appears as a rise of the mean hookload, like in the averaged T&D.
``bottom="fixed"`` holds the bit node (it then moves with the static motion, ROP) and the
mean bit reaction changes instead; ``wob_change`` reports it.

Several AOTs
------------
Each active tool excites its node with its own ``F_e sin(omega_k t + phi_k)`` (phases 0 by
default); the kernel takes one (force, frequency, phase) per tool. With different frequencies it runs over the
common period of the tools (frequency ratios rounded to rationals with denominators up to
1000; at most 200 periods of the fastest tool), which is the window of the
periodic-regime test and of the statistics.

Periodic regime
---------------
:func:`aotdrag.dynamics.periodic.run_periodic`, as for :func:`~aotdrag.dynamics.simulate_bar`:
one window at a time, until the per-node envelope and mean displacement change by at most
``tol`` times the largest envelope from one window to the next (after ``min_periods``);
one more window gives the statistics.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import time
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
from numba import njit

from ..errors import InputError
from .envelope import influence_extent
from .lumping import coefficient_change
from .periodic import (
    AxialProblem,
    Bar,
    BarSolver,
    Drive,
    PeriodicOptions,
    RunState,
    run_periodic,
)

__all__ = ["STRING_SOLVER", "AxialGrid", "StringDynamics", "axial_grid", "simulate"]

#: Elements per shortest excitation wavelength for the default element length.
ELEMENTS_PER_WAVELENGTH = 40
#: Largest common window, in periods of the fastest tool (several frequencies).
MAX_WINDOW_PERIODS = 200
#: The solver of a case's string by default: a longer transient than a bar's (a real
#: string's reflections settle more slowly), otherwise :class:`BarSolver`'s defaults.
STRING_SOLVER = BarSolver(periodic=PeriodicOptions(max_periods=5000))


# --------------------------------------------------------------------------------------
# Re-discretisation of a case mesh
# --------------------------------------------------------------------------------------

@dataclass(frozen=True)
class AxialGrid:
    """The string re-discretised for the explicit axial dynamics (surface -> bit).

    md : node MDs, m (n+1).   h : element lengths, m (n).   Per element: ea (N, from the
    series compliance), mass (kg/m), contact_force f_n (N/m), mu_s, mu_d, v0 (m/s),
    mu_ref (signed reference coefficient of the static state), all integral-preserving
    averages of the mesh elements they cover.  tool_nodes : node index of each tool.
    v_rot : surface speed of rotation per element (m/s, load-weighted like v0), or None.
    """

    md: np.ndarray
    h: np.ndarray
    ea: np.ndarray
    mass: np.ndarray
    contact_force: np.ndarray
    mu_s: np.ndarray
    mu_d: np.ndarray
    v0: np.ndarray
    mu_ref: np.ndarray
    tool_nodes: np.ndarray
    v_rot: np.ndarray | None = None

    @property
    def md_e(self) -> np.ndarray:
        return 0.5 * (self.md[1:] + self.md[:-1])


@njit(cache=True, error_model="numpy")
def _cell_integrals(values, h, s_old, s_new):
    """Integral over each new element [s_new[i], s_new[i+1]] of each column of ``values``
    (old elements x quantities; per old element of length ``h``, nodes ``s_old``; both
    grids increasing): the cumulative sum of values times h read at the new nodes by
    linear interpolation and differenced, with the arithmetic of np.cumsum and np.interp
    (a sequential sum; slope times x - xp[j] plus fp[j], a node's value where x is on it
    or beyond an end), so the numbers of ``np.diff(np.interp(s_new, s_old, cumsum))`` to
    the bit, in one walk along both grids for every quantity."""
    n, rows = values.shape
    m = s_new.size
    out = np.empty((rows, max(m - 1, 0)))
    prev = np.zeros(rows)          # the cumulative sums at s_old[e]
    nxt = np.empty(rows)           # ... at s_old[e + 1]
    last = np.zeros(rows)          # the values at the previous new node
    i = 0
    while i < m and s_new[i] <= s_old[0]:       # before the first old node: fp[0] = 0
        if i > 0:
            for r in range(rows):
                out[r, i - 1] = 0.0
        i += 1
    for e in range(n):
        for r in range(rows):
            nxt[r] = prev[r] + values[e, r] * h[e]
        x0, x1 = s_old[e], s_old[e + 1]
        while i < m and s_new[i] < x1:
            x = s_new[i]
            for r in range(rows):
                v = prev[r] if x == x0 else (nxt[r] - prev[r]) / (x1 - x0) * (x - x0) + prev[r]
                if i > 0:
                    out[r, i - 1] = v - last[r]
                last[r] = v
            i += 1
        for r in range(rows):
            prev[r] = nxt[r]
    while i < m:                                # at or beyond the last old node: fp[-1]
        for r in range(rows):
            if i > 0:
                out[r, i - 1] = prev[r] - last[r]
            last[r] = prev[r]
        i += 1
    return out


def _segment_nodes(a, b, target):
    k = max(1, math.ceil((b - a) / target - 1e-9))
    return a + (b - a) * np.arange(1, k + 1) / k


def axial_grid(md, h, ea, mass, contact_force, mu_s, mu_d, v0, mu_ref, tool_mds,
               element_length, v_rot=None) -> AxialGrid:
    """Near-uniform elements of about ``element_length`` (m) with a node at each tool MD.

    Inputs per old element (surface -> bit): h (m), ea (N), mass (kg/m), contact_force
    (N/m), mu_s, mu_d, v0 (m/s), mu_ref; md : old node MDs (m); tool_mds : MDs of the
    tools (m).  Each interval between consecutive breakpoints (top, tools, bit) is split
    into ceil(length/element_length) equal elements.  Per new element, with integrals over
    the old elements it covers: mass = int m ds / h, EA = h / int ds/EA, f_n = int f_n ds / h,
    mu = int mu f_n ds / int f_n ds (length-weighted where f_n = 0), likewise mu_ref, v0 and
    the optional surface speed of rotation v_rot (m/s). So the total mass, the static
    compliance and the friction capacity (mu f_n) of every new element equal those of the
    old string over the same span.
    """
    md = np.asarray(md, dtype=float)
    s_old = md - md[0]
    total = float(s_old[-1])
    if not element_length > 0:
        raise InputError(f"element_length must be > 0, got {element_length}", "element_length")
    tools = sorted({float(np.clip(t - md[0], 0.0, total)) for t in tool_mds})
    breaks = [0.0] + [t for t in tools if 0.0 < t < total] + [total]
    s_new = [np.zeros(1)]
    for a, b in itertools.pairwise(breaks):
        if b > a:
            s_new.append(_segment_nodes(a, b, float(element_length)))
    s_new = np.concatenate(s_new)
    s_new[-1] = total
    h_new = np.diff(s_new)
    h = np.asarray(h, dtype=float)
    fn = np.asarray(contact_force, dtype=float)
    # every integral in one compiled walk (the same numbers as a cumulative sum and
    # np.interp per quantity, 13 of them)
    weighted_names = ["mu_s", "mu_d", "v0", "mu_ref"] + ([] if v_rot is None else ["v_rot"])
    given = {"mu_s": mu_s, "mu_d": mu_d, "v0": v0, "mu_ref": mu_ref, "v_rot": v_rot}
    rows = [fn, np.asarray(mass, float), 1.0 / np.asarray(ea, float)]
    for name in weighted_names:
        values = np.broadcast_to(np.asarray(given[name], float), fn.shape)
        rows += [values * fn, values]
    integrals = _cell_integrals(np.stack(rows, axis=1), h, s_old, s_new)
    load = integrals[0]

    def weighted(k):
        by_load, by_length = integrals[3 + 2 * k], integrals[4 + 2 * k]
        return np.where(load > 0, by_load / np.where(load > 0, load, 1.0), by_length / h_new)

    mass_new = integrals[1] / h_new
    ea_new = h_new / integrals[2]
    mus, mud = weighted(0), weighted(1)
    mud = np.minimum(mud, mus)
    v0_new = weighted(2)
    tool_nodes = np.array([int(np.argmin(np.abs(s_new - float(np.clip(t - md[0], 0.0, total)))))
                           for t in tool_mds], dtype=np.int64)
    return AxialGrid(md=md[0] + s_new, h=h_new, ea=ea_new, mass=mass_new,
                     contact_force=load / h_new, mu_s=mus, mu_d=mud, v0=v0_new,
                     mu_ref=weighted(3), tool_nodes=tool_nodes,
                     v_rot=None if v_rot is None else weighted(4))


# --------------------------------------------------------------------------------------
# Result
# --------------------------------------------------------------------------------------

@dataclass
class StringDynamics(RunState):
    """Periodic response of the axial FE model on a case's string (last window).

    On the dynamic grid (:class:`AxialGrid`, surface -> bit): ``md`` (node MDs, m),
    ``md_e``, ``h``; ``s`` = md - md[0]; ``x`` = md - MD of the first tool.
    Per node: ``envelope`` ((max - min)/2 of u over the window, m), ``velocity_amplitude``
    ((max - min)/2 of u', m/s), ``mean_displacement`` (m), ``mean_friction`` (window mean
    of the relative friction f_a per tributary length, N/m, positive downhole).
    Per element: ``mean_friction_e`` (N/m, mean of the end nodes: sum f h = sum over nodes),
    ``mean_tension_change`` (EA x mean strain, N, + tension), ``contact_force`` (f_n, N/m),
    ``mu_reference`` (static coefficient, signed) and ``mu_effective`` = mu_ref -
    mean_friction_e / f_n, the time-averaged axial coefficient the dynamics produced
    (compare with mu_bar of Eq. 5; mu_ref where f_n = 0).
    ``hookload_change`` (N): mean tension change of the top element (time-averaged
    hookload minus the static one); ``wob_change`` (N): 0 with a free bit (imposed WOB),
    minus the mean tension change of the bit element with a fixed bit.
    ``tools``: one :class:`~aotdrag.aot.zone.Zone` per excited tool, read off the envelope
    (Fig. 5 definition: ``length_m`` = ``left_m`` + ``right_m``, ``u_max_m`` the envelope
    at the tool, ``at_boundary``, ``threshold``) with the tool (``name``, ``md_m``,
    ``node``, ``force_N``, ``frequency_Hz``, ``phase_rad``); ``influence_length``,
    ``u_max``: those of the first.  Run data: periods (windows run incl. the statistics window),
    converged, envelope_change (last relative change), dt (s), steps_per_window,
    window (s), n_steps, wall_time (s), excitation_work / friction_work / viscous_work (J,
    last window), element_length (target, m), top (``"hook"`` with the hook's compliance),
    bottom, axial_speed (m/s), added_mass; ``hook`` ((k N/m, M kg) or None) and ``damping``
    (the :class:`~aotdrag.dynamics.damping.Damping` described, or None).
    """

    md: np.ndarray
    h: np.ndarray
    envelope: np.ndarray
    velocity_amplitude: np.ndarray
    mean_displacement: np.ndarray
    mean_friction: np.ndarray
    mean_friction_e: np.ndarray
    mean_tension_change: np.ndarray
    contact_force: np.ndarray
    mu_reference: np.ndarray
    mu_effective: np.ndarray
    hookload_change: float
    wob_change: float
    tools: list
    periods: int
    converged: bool
    envelope_change: float
    dt: float
    steps_per_window: int
    window: float
    n_steps: int
    wall_time: float
    excitation_work: float
    friction_work: float
    element_length: float
    top: str
    bottom: str
    axial_speed: float
    added_mass: str
    threshold: float
    viscous_work: float = 0.0
    hook: tuple | None = None
    damping: dict | None = None

    @property
    def md_e(self) -> np.ndarray:
        return 0.5 * (self.md[1:] + self.md[:-1])

    @property
    def s(self) -> np.ndarray:
        return self.md - self.md[0]

    @property
    def x(self) -> np.ndarray:
        return self.md - (self.tools[0].md_m if self.tools else self.md[0])

    @property
    def tool_nodes(self) -> np.ndarray:
        return np.array([t.node for t in self.tools], dtype=np.int64)

    @property
    def influence_length(self) -> float:
        return self.tools[0].length_m if self.tools else 0.0

    @property
    def u_max(self) -> float:
        return self.tools[0].u_max_m if self.tools else 0.0

    @property
    def mean_tension_change_nodes(self) -> np.ndarray:
        """Mean tension change at the nodes (N): the element values, with the bit node
        taking the bit reaction (0 with a free bit)."""
        last = 0.0 if self.bottom == "free" else self.mean_tension_change[-1]
        return np.append(self.mean_tension_change, last)

    def mu_effective_at(self, md_e) -> np.ndarray:
        """Time-averaged axial friction coefficient at element mid-points ``md_e`` (m):
        the reduction ``mu_ref - mu_eff`` interpolated linearly from the dynamic grid
        (add it to a mesh's own reference coefficient)."""
        return np.interp(np.asarray(md_e, float), self.md_e,
                         self.mu_reference - self.mu_effective)

    def to_frame(self):
        import pandas as pd
        return pd.DataFrame({"md_m": self.md, "envelope_m": self.envelope,
                             "velocity_amplitude_m_per_s": self.velocity_amplitude,
                             "mean_displacement_m": self.mean_displacement,
                             "mean_friction_N_per_m": self.mean_friction,
                             "mean_tension_change_N": self.mean_tension_change_nodes})

    def to_dict(self) -> dict:
        return {"hookload_change_N": self.hookload_change, "wob_change_N": self.wob_change,
                "tools": [t.to_dict() for t in self.tools], "periods": self.periods,
                "converged": self.converged, "envelope_change": self.envelope_change,
                "dt_s": self.dt, "steps_per_window": self.steps_per_window,
                "window_s": self.window, "n_steps": self.n_steps,
                "wall_time_s": self.wall_time, "element_length_m": self.element_length,
                "viscous_work_J": self.viscous_work, "damping": self.damping,
                "n_elements": len(self.h), "top": self.top, "bottom": self.bottom,
                "axial_speed_m_per_s": self.axial_speed, "added_mass": self.added_mass,
                "md_m": self.md.tolist(), "envelope_m": self.envelope.tolist(),
                "velocity_amplitude_m_per_s": self.velocity_amplitude.tolist(),
                "mean_tension_change_N": self.mean_tension_change_nodes.tolist(),
                "mu_effective": self.mu_effective.tolist()}


# --------------------------------------------------------------------------------------
# Driver
# --------------------------------------------------------------------------------------

def _common_window(freqs):
    """Common period (s) of the frequencies (Hz): with f_k / f_min rounded to rationals
    p_k/q_k (denominators up to 1000), the shortest T with T f_k integer for every k."""
    f_min = float(min(freqs))
    ratios = [Fraction(float(f) / f_min).limit_denominator(1000) for f in freqs]
    q = 1
    for r in ratios:
        q = q * r.denominator // math.gcd(q, r.denominator)
    cycles = [int(r * q) for r in ratios]          # cycles of each tool in q / f_min
    g = 0
    for c in cycles:
        g = math.gcd(g, c)
    return (q / g) / f_min


def default_element_length(mesh, frequencies) -> float:
    """Median element of the mesh, at most 1/40 of the shortest excitation wavelength
    2 pi sqrt(EA/m)/omega (m)."""
    c = np.sqrt(np.asarray(mesh.ea, float) / np.asarray(mesh.mass, float))
    wl = float(np.min(c)) / max(frequencies) if frequencies else math.inf
    return float(min(np.median(mesh.h), wl / ELEMENTS_PER_WAVELENGTH))


def simulate(mesh, contact_force, op, tools=None, top="fixed", bottom=None,
             element_length=None, *, added_mass="none", mu_reference=None, phases=None,
             solver: BarSolver = STRING_SOLVER, progress=None,
             damping=None) -> StringDynamics:
    """Axial FE dynamics of a case's string with its AOTs, to the periodic regime (Eq. 3).

    Parameters
    ----------
    mesh : :class:`aotdrag.drillstring.Mesh` (arrays surface -> bit).
    contact_force : wall contact force per length of the static T&D without AOT, N/m, one
        per mesh element; or the :class:`~aotdrag.tnd.result.TndResult` itself (then its
        ``mu_axial`` is also the reference coefficient).
    op : :class:`aotdrag.tnd.operations.Operation`; its axial speed (ROP, trip speed) is
        the steady slip velocity; a rotating operation (``drill_rotating``,
        ``rotate_off_bottom``) adds the surface speed rotary speed x contact radius per
        element (the contact always slides; see the module docstring).
    tools : AotSpec list (default: the mesh's active tools with F_e > 0).  A tool with zero
        force is not excited; with no excited tool the result is the static state exactly
        (zero envelope, zero mean tension change; no time integration).
    top : ``"fixed"`` (hook, default) or ``"free"``.
    bottom : ``"free"`` (default for every operation: imposed WOB or off bottom) or
        ``"fixed"`` (bit held, the mean bit reaction changes).  See the module docstring.
    element_length : target element length of the dynamic grid, m (default
        :func:`default_element_length`).
    added_mass : ``"none"`` (default) or ``"internal"`` (mud inside the pipe moves with it).
    mu_reference : signed reference coefficient per mesh element (default: from
        ``contact_force`` if a TndResult, else the hole's law at the operation's slip:
        :func:`aotdrag.tnd.operations.friction_split`).
    phases : phase (rad) of each tool's excitation (default 0).
    solver : :class:`~aotdrag.dynamics.BarSolver` as for
        :func:`aotdrag.dynamics.simulate_bar` (one "period" is one common window; its
        ``dt`` and ``keep_state`` are not used; default :data:`STRING_SOLVER`).
    progress : optional ``progress(done, total)`` after each window: windows run and the
        expected total (:func:`aotdrag.dynamics.periodic.expected_windows`).
    damping : :class:`aotdrag.dynamics.damping.Damping` (the case's ``damping:`` block) or
        None (friction only): mud viscous damping, tool-joint contact (a minimum f_n) and
        the hook (top on a spring with the block's mass: ``top`` becomes ``"hook"``), at
        the lowest tool frequency (:func:`~aotdrag.dynamics.damping.grid_damping`).

    Returns
    -------
    :class:`StringDynamics`
    """
    t_start = time.perf_counter()
    from ..tnd.operations import friction_split

    n_mesh = mesh.n
    if hasattr(contact_force, "contact_force"):
        if mu_reference is None:
            mu_reference = contact_force.mu_axial
        contact_force = contact_force.contact_force
    fn = np.asarray(contact_force, dtype=float)
    if fn.shape != (n_mesh,):
        raise InputError(f"contact_force needs one value per mesh element ({n_mesh}), got "
                         f"shape {fn.shape}", "contact_force")
    if not np.all(np.isfinite(fn)) or np.any(fn < 0):
        raise InputError("contact_force must be finite and >= 0 (N/m)", "contact_force")
    rotating = op.rotary_speed > 0
    threshold = solver.threshold
    if rotating and solver.v_reg is not None:
        raise InputError("v_reg has no use when the pipe rotates (rotation makes the "
                         "friction smooth)", "v_reg")
    if mu_reference is None:
        mu_reference = friction_split(op, 0.5 * mesh.contact_od, mesh.mu_s, mesh.mu_d,
                                      mesh.v0)[0]
    mu_ref = np.broadcast_to(np.asarray(mu_reference, dtype=float), (n_mesh,))
    if top not in ("fixed", "free"):
        raise InputError(f"top must be 'fixed' or 'free', got {top!r}", "top")
    bottom = "free" if bottom is None else bottom
    if bottom not in ("fixed", "free"):
        raise InputError(f"bottom must be 'fixed' or 'free', got {bottom!r}", "bottom")
    if added_mass not in ("none", "internal"):
        raise InputError(f"added_mass must be 'none' or 'internal', got {added_mass!r}",
                         "added_mass")
    if tools is None:
        tools = [a for a in mesh.aots if a.active]
    tools = list(tools)
    for a in tools:
        if not mesh.md[0] <= a.md <= mesh.md[-1]:
            raise InputError(f"tool {a.name} at MD {a.md} m is not on the string "
                             f"[{mesh.md[0]}, {mesh.md[-1]}] m", "tools")
    if phases is None:
        phases = [0.0] * len(tools)
    phases = [float(p) for p in np.broadcast_to(np.asarray(phases, float), (len(tools),))]
    excited = [(a, p) for a, p in zip(tools, phases) if a.force > 0]
    freqs = [a.frequency for a, _ in excited]
    if element_length is None:
        element_length = default_element_length(mesh, freqs)
    element_length = float(element_length)
    if not (element_length > 0 and math.isfinite(element_length)):
        raise InputError(f"element_length must be a finite number > 0, got {element_length}",
                         "element_length")

    mass = np.asarray(mesh.mass, dtype=float)
    if added_mass == "internal":
        mass = mass + mesh.fluid_density * math.pi / 4 * np.asarray(mesh.id, float) ** 2
    grid = axial_grid(mesh.md, mesh.h, mesh.ea, mass, fn, mesh.mu_s, mesh.mu_d, mesh.v0,
                      mu_ref, [a.md for a, _ in excited], element_length,
                      v_rot=op.rotary_speed * np.asarray(mesh.contact_radius, float)
                      if rotating else None)
    speed = float(op.axial_speed)
    n = len(grid.h)
    c_visc = hook = None
    if excited:
        from .damping import on_grid
        grid, c_visc, spring = on_grid(damping, mesh, grid, min(a.omega for a, _ in excited),
                                       getattr(op, "block_weight", 0.0) or 0.0)
        if spring is not None and top == "fixed":
            top, hook = "hook", spring
    common = {"h": grid.h, "element_length": element_length, "top": top, "bottom": bottom,
                  "axial_speed": speed, "added_mass": added_mass, "threshold": threshold,
                  "contact_force": grid.contact_force, "mu_reference": grid.mu_ref,
                  "mu_effective": grid.mu_ref.copy(), "hook": hook,
                  "damping": None if damping is None else damping.describe()}
    if not excited:
        z = np.zeros(n + 1)
        return StringDynamics(md=grid.md, envelope=z, velocity_amplitude=z.copy(),
                              mean_displacement=z.copy(), mean_friction=z.copy(),
                              mean_friction_e=np.zeros(n), mean_tension_change=np.zeros(n),
                              hookload_change=0.0, wob_change=0.0, tools=[], periods=0,
                              converged=True, envelope_change=0.0, dt=0.0,
                              steps_per_window=0, window=0.0, n_steps=0,
                              wall_time=time.perf_counter() - t_start, excitation_work=0.0,
                              friction_work=0.0, **common)

    force = np.array([a.force for a, _ in excited], dtype=float)
    omega = np.array([a.omega for a, _ in excited], dtype=float)
    single = bool(np.all(omega == omega[0]))
    window = 2 * math.pi / omega[0] if single else _common_window(freqs)
    if not single and window > MAX_WINDOW_PERIODS * 2 * math.pi / omega.min():
        raise InputError(f"the tools' frequencies {freqs} Hz have no common period within "
                         f"{MAX_WINDOW_PERIODS} periods; round them", "tools")
    problem = AxialProblem.build(
        Bar(grid.h, grid.ea, grid.mass, grid.contact_force, grid.mu_s, grid.mu_d, grid.v0,
            top, bottom, c_visc, hook),
        Drive(grid.tool_nodes, force, omega, speed, grid.v_rot, [p for _, p in excited]),
        dataclasses.replace(solver, dt=None), mu_reference=grid.mu_ref, window=window,
        tool_field="tools")
    r = run_periodic(problem, dataclasses.replace(solver.periodic, fixed_periods=None),
                     progress=progress, name="simulate", windows="windows")
    fnn = grid.contact_force
    mean_f = r.mean_friction
    mean_fe = 0.5 * (mean_f[1:] + mean_f[:-1])
    mean_t = r.mean_tension_change
    ratio = coefficient_change(grid.h, fnn, mean_f)
    mu_eff = np.where(fnn > 0, grid.mu_ref - 0.5 * (ratio[1:] + ratio[:-1]), grid.mu_ref)
    env = r.envelope
    nodes = problem.tool_nodes
    s_pos = grid.md - grid.md[0]
    responses = []
    for (a, ph), node in zip(excited, nodes):
        responses.append(influence_extent(s_pos, env, int(node), threshold).of_tool(
            a.name, grid.md[node], node=int(node), force_N=float(a.force),
            frequency_Hz=float(a.frequency), phase_rad=ph))
    common.update(mu_effective=mu_eff)
    return StringDynamics(
        md=grid.md, envelope=env, velocity_amplitude=r.velocity_amplitude,
        mean_displacement=r.mean_displacement, mean_friction=mean_f, mean_friction_e=mean_fe,
        mean_tension_change=mean_t, hookload_change=float(mean_t[0]) if top != "free"
        else 0.0, wob_change=0.0 if bottom == "free" else float(-mean_t[-1]),
        tools=responses, periods=r.periods, converged=r.converged, envelope_change=r.change,
        dt=problem.dt, steps_per_window=problem.steps, window=window, n_steps=r.n_steps,
        wall_time=time.perf_counter() - t_start, excitation_work=r.excitation_work,
        friction_work=r.friction_work, viscous_work=r.viscous_work, snapshots=r.snapshots, snapshot_times=r.snapshot_times,
        **common)
