"""Orchestration: Case → Result. The one place that knows the order of the steps:

mesh → static T&D without AOT (contact force f_n) → the case's AOT model
(:mod:`aotdrag.aot.models`: per tool L, u_max, U(x), μ̄(x)) → static T&D with μ̄(x), a
coupled model iterated to the mean-field fixed point
(:func:`aotdrag.aot.models.coupling.fixed_point`) → checks of the result.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from . import drillstring
from .aot import models as aot_models
from .aot.models.common import reference_friction as base_friction
from .aot.models.harmonic import HARMONIC_ELEMENTS_PER_WAVELENGTH, HARMONIC_ETA, default_harmonics
from .aot.models.parameters import limit_warning
from .aot.zone import Zone
from .errors import ResultWarning
from .io import jsonable
from .tnd import checks, sheaves, soft, viscous
from .tnd.operations import Operation
from .tnd.result import TndResult

if TYPE_CHECKING:
    from .case import Case
    from .drillstring import Mesh

__all__ = ["HARMONIC_ELEMENTS_PER_WAVELENGTH", "HARMONIC_ETA", "Result", "SweepStart",
           "aot_friction", "base_friction", "default_harmonics", "mesh_of", "run",
           "run_with_friction", "static_tnd", "with_friction_factor"]

_MESH_CACHE: dict = {}
_MESH_CACHE_SIZE = 64


def mesh_of(case, bit_depth: float | None = None, element_length: float | None = None):
    """The mesh of ``case`` at ``bit_depth`` (default: the operation's), cached so that a
    second run of the same case does not mesh again."""
    bit_depth = case.operation.bit_depth if bit_depth is None else float(bit_depth)
    element_length = case.element_length if element_length is None else element_length
    key = (id(case.survey), id(case.wellbore), id(case.string), case.fluid_density,
           round(bit_depth, 9), element_length)
    hit = _MESH_CACHE.get(key)
    if hit is not None and hit[0] is case.survey and hit[1] is case.wellbore \
            and hit[2] is case.string:
        return hit[3]
    mesh = drillstring.build_mesh(case.survey, case.wellbore, case.string, bit_depth,
                                  element_length, case.fluid_density)
    if len(_MESH_CACHE) >= _MESH_CACHE_SIZE:
        _MESH_CACHE.pop(next(iter(_MESH_CACHE)))
    _MESH_CACHE[key] = (case.survey, case.wellbore, case.string, mesh)
    return mesh


def with_friction_factor(mesh, factor: float | None):
    """``mesh`` with every element's friction times ``factor`` (None or 1: ``mesh``
    itself): the mesh of ``case.replace(wellbore=case.wellbore.with_friction(factor))`` at
    the same bit depth, bit for bit (the hole's friction is a per-section look-up, the
    grid does not depend on it), without placing the string again. The buckling loads
    (geometry only) are shared; the friction cache is not."""
    if factor is None or float(factor) == 1.0:
        return mesh
    f = float(factor)
    out = dataclasses.replace(mesh, mu_s=mesh.mu_s * f, mu_d=mesh.mu_d * f)
    out.__dict__["critical_loads"] = mesh.critical_loads
    return out


@dataclass(frozen=True, eq=False)
class SweepStart:
    """What a run hands to a next run nearby (``Result.warm_start``; :func:`run`'s
    ``warm_start``): the AOT model's own warm start (``model``) and, for a coupled model,
    the coupling's contact force relative to the one without AOT (``ratio``, per element
    at the distances ``from_bit`` (m) from the bit, increasing), so the next point's first
    pass starts near its fixed point instead of at f_n without AOT. Where the warm start
    comes from changes where the iterations begin, not the fixed point they settle on."""

    model: object
    from_bit: np.ndarray | None = None
    ratio: np.ndarray | None = None

    def __getattr__(self, name):
        # what the AOT model's own warm start has (``Result.warm_start.U``, ``.u``) reads
        # through, as when Result.warm_start was that start itself
        if name.startswith("__") or name == "model":
            raise AttributeError(name)
        return getattr(self.model, name)

    def contact_force(self, mesh, base_contact_force):
        """The predicted first-pass f_n (N/m per element) on ``mesh``: f_n without AOT times
        the ratio at the same distance from the bit (1 beyond the old string)."""
        if self.ratio is None:
            return base_contact_force
        x = mesh.bit_depth - mesh.md_e
        r = np.interp(x, self.from_bit, self.ratio, left=1.0, right=1.0)
        return base_contact_force * r


def _sweep_start(mesh, model_warm, base_fn, coupled_fn, coupled):
    """:class:`SweepStart` of a finished run (the ratio only for a coupled model with
    finite contact forces)."""
    if not coupled or not (np.isfinite(base_fn).all() and np.isfinite(coupled_fn).all()):
        return SweepStart(model_warm) if model_warm is not None else None
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(base_fn > 0, coupled_fn / np.where(base_fn > 0, base_fn, 1.0), 1.0)
    # a predictor only: bounded, so one odd element cannot throw the first pass far
    ratio = np.clip(ratio, 0.25, 4.0)
    return SweepStart(model_warm, (mesh.bit_depth - mesh.md_e)[::-1].copy(),
                      ratio[::-1].copy())


def static_tnd(case, mesh, op: Operation, mu_axial=None, mu_tangential=None) -> TndResult:
    """Static T&D with the case's string model (soft or stiff), with the mud's viscous drag
    on a trip when the case gives a rheology (:func:`aotdrag.tnd.viscous.mesh_drag`)."""
    drag = viscous.mesh_drag(mesh, op, getattr(case, "mud", None))
    if case.model == "stiff":
        from .tnd import stiff
        return stiff.solve(mesh, op, mu_axial=mu_axial, mu_tangential=mu_tangential,
                           viscous=drag)
    return soft.solve(mesh, op, mu_axial=mu_axial, mu_tangential=mu_tangential, viscous=drag)


@dataclass
class Result:
    """Result of :func:`run`: the T&D without AOT (``base``) and, when the case has an
    active AOT, with μ̄(x) (``with_aot``); ``aot`` one :class:`~aotdrag.aot.zone.Zone` per
    tool; ``warnings`` (:class:`~aotdrag.errors.ResultWarning`) are those of :attr:`tnd`,
    ``base_warnings`` those of ``base`` when it is not :attr:`tnd`; ``warm_start`` what
    this run hands to a next one nearby (``run(..., warm_start=)``): a
    :class:`SweepStart` (the AOT model's last pass and the coupled contact force; None
    without an AOT model run); ``aot_solve`` how the answer with the AOTs was obtained:
    ``solved`` (the case's AOT model at this point, :func:`run`) or ``interpolated`` (a
    sweep's reduced model between solved points, :func:`run_with_friction`);
    ``aot_warnings`` the AOT model's and its coupling's own warnings (part of
    ``warnings``: what a reduced model carries to the points between solves);
    ``aot_domain`` where the model solved the vibration, for the models that choose
    (``hybrid``): ``{"domain": "frequency" | "time", "reasons": [...]}`` (the reasons of
    :func:`aotdrag.aot.models.hybrid.needs_time_domain`), else None."""

    case: Case
    mesh: Mesh
    base: TndResult
    with_aot: TndResult | None = None
    aot: list[Zone] = field(default_factory=list)
    warnings: list[ResultWarning] = field(default_factory=list)
    base_warnings: list[ResultWarning] = field(default_factory=list)
    warm_start: object = field(default=None, repr=False)
    operation: Operation | None = None   # what was run (default: the case's)
    aot_solve: str = "solved"
    aot_warnings: list[ResultWarning] = field(default_factory=list, repr=False)
    aot_domain: dict | None = None

    @property
    def locked_up(self) -> bool:
        """True when the result (with the AOTs, if any) is locked up: the string needs a push
        or has no static solution (``lockup``); never for a solve that did not converge
        (``not_converged``, :attr:`not_converged`)."""
        return any(w.code == "lockup" for w in self.warnings)

    @property
    def not_converged(self) -> bool:
        """True when a solve (the AOT coupling, a frequency-domain or stiff solve) did not
        converge: the numbers are those of the last iterate, not a lock-up."""
        return any(w.code == "not_converged" for w in self.warnings)

    @property
    def tnd(self) -> TndResult:
        return self.with_aot if self.with_aot is not None else self.base

    @property
    def hookload(self) -> float:
        return self.tnd.hookload

    @property
    def aot_domain_text(self) -> str:
        """Where a choosing AOT model (``hybrid``) solved, in words: ``solved in the time
        domain (several tools, static peak)``; empty for the other models."""
        d = self.aot_domain
        if d is None or self.with_aot is None:
            return ""
        if d["domain"] == "frequency":
            return "solved in the frequency domain"
        why = ", ".join(_REASONS.get(r, r.replace("_", " ")) for r in d["reasons"])
        return "solved in the time domain" + (f" ({why})" if why else "")

    @property
    def wob(self) -> float:
        return self.tnd.wob

    @property
    def surface_torque(self) -> float:
        return self.tnd.surface_torque

    def to_dict(self) -> dict:
        """JSON-ready summary and arrays (the output of ``aotdrag run --json``)."""
        out = {"case": self.case.name, "model": self.tnd.model,
               "bit_depth_m": float(self.mesh.bit_depth),
               "operation": self.case.operation.mode, "pumps": _pumps_text(self)}
        out.update(self.tnd.summary())
        out.update(self.tnd.arrays())
        out["aot"] = [a.to_dict() for a in self.aot]
        out["tools"] = drillstring.tool_rows(self.mesh.aots, self.case.string.components)
        out["aot_model"] = self.case.aot_model_settings(   # the kind and its settings
            default_harmonics(self.case.operation), HARMONIC_ETA)
        if self.aot_domain is not None:
            out["aot_model"]["solved_in"] = self.aot_domain["domain"]
            out["aot_model"]["reasons"] = list(self.aot_domain["reasons"])
        if self.case.rig is not None:   # what the rig's weight indicator reads
            out.update(sheaves.summary(self.hookload, self.case.rig, self.case.operation.mode))
        if self.case.mud is not None:   # the mud's flow curve and the trip it drags on
            op = self.operation or self.case.operation
            out["mud"] = {**self.case.mud.to_dict(), "closed_end": op.closed_end,
                          "trip_speed_m_per_s": op.trip_speed}
        out["warnings"] = [w.to_dict() for w in self.warnings]
        if self.with_aot is not None:
            base = self.base.summary()
            if self.case.rig is not None:
                base.update(sheaves.summary(self.base.hookload, self.case.rig,
                                            self.case.operation.mode))
            base.update(self.base.arrays())
            base["warnings"] = [w.to_dict() for w in self.base_warnings]
            out["without_aot"] = base
        return jsonable(out)


def run(case, bit_depth: float | None = None, operation: Operation | None = None,
        warm_start=None, *, mesh=None) -> Result:
    """Run ``case``: T&D without AOT and, if an AOT is active, with the friction of the
    case's ``aot_model`` (:mod:`aotdrag.aot.models`; the paper's: per AOT L, u_max
    (Eq. 9-11) → U(x) (Eq. 6) → μ̄(x) (Eq. 5) → T&D with μ̄(x)).

    Parameters
    ----------
    case : Case
        A validated case (:func:`aotdrag.load_case`).
    bit_depth : float, optional
        Bit depth, m; overrides the case's operation.
    operation : Operation, optional
        Replaces the case's operation.
    warm_start : optional
        ``Result.warm_start`` (a :class:`SweepStart`) of a run of the same case nearby
        (another depth, WOB, friction): starts the AOT model's solve there (a coupled model
        then skips its predictor pass, and its first pass starts from the contact force
        the neighbour's coupling settled on).
    mesh : Mesh, optional
        The case's mesh at the operation's bit depth, when the caller has it (the sweep
        path: one mesh per depth, :func:`with_friction_factor` per friction factor).

    Returns
    -------
    Result
        ``.hookload`` (N), ``.wob`` (N), ``.surface_torque`` (N m) with the AOTs, ``.base``
        and ``.with_aot`` T&D results, ``.aot`` per-tool :class:`~aotdrag.aot.zone.Zone`,
        ``.warm_start``, ``.to_dict()`` (what ``aotdrag run --json`` prints). The mesh is
        cached: a second run of the same case does not mesh again.

    Examples
    --------
    >>> from importlib.resources import files
    >>> import aotdrag
    >>> case = aotdrag.load_case(files("aotdrag") / "examples" / "j-well.yaml")
    >>> res = aotdrag.run(case)
    >>> res.hookload > 0, res.case.operation.mode
    (True, 'trip_out')
    >>> res.to_dict()["hookload_N"] == res.hookload
    True
    """
    op = operation or case.operation
    if bit_depth is not None:
        op = dataclasses.replace(op, bit_depth=float(bit_depth))
    if mesh is None:
        mesh = mesh_of(case, op.bit_depth)
    elif abs(float(mesh.bit_depth) - float(op.bit_depth)) > 1e-9:
        raise ValueError(f"mesh at {mesh.bit_depth} m for an operation at {op.bit_depth} m")
    limits = getattr(case, "limits", None)
    # what the loader did that the user may not expect (survey tie-in, default rpm, ...)
    loader_w = list(getattr(case, "warnings", ()))
    base, solve_w = _solve_checked(case, mesh, op)
    base_w = loader_w + solve_w
    active = [a for a in mesh.aots if a.active and a.force > 0 and op.pumps_on]
    if not active:
        zones = [Zone.inactive(a, _why_inactive(a, op)) for a in mesh.aots]
        return Result(case, mesh, base, None, zones,
                      base_w + checks.check(base, mesh, op.mode, limits), operation=op)
    # λ_F needs the contact force without AOT: where that solve has no solution (a stiff
    # string locked up without the tool), the soft string's contact force stands in.
    f_n_source = base if np.isfinite(base.contact_force).all() else soft.solve(mesh, op)
    is_coupled = case.aot_model in aot_models.COUPLED_MODELS
    model_warm = warm_start.model if isinstance(warm_start, SweepStart) else warm_start
    f_n = f_n_source.contact_force
    if is_coupled and isinstance(warm_start, SweepStart):
        f_n = warm_start.contact_force(mesh, f_n)
    coupled = _coupled_aot(case, mesh, op, f_n, active, base.hookload, model_warm)
    aot, (with_aot, note) = coupled.friction, (coupled.tnd, list(coupled.note))
    aot_w = []
    if case.aot_model in aot_models.COUPLED_MODELS:
        if not coupled.settled:
            settings = aot_models.CouplingSettings.from_options(case.aot_options)
            aot_w.append(limit_warning("coupling_not_settled", model=case.aot_model,
                                       passes=settings.iterations, tol=settings.tol))
        aot_w += aot.warnings
    with_aot.extra["U"] = aot.displacement
    zones = list(aot.zones) + [Zone.inactive(a, _why_inactive(a, op)) for a in mesh.aots
                               if a not in active]
    return Result(case, mesh, base, with_aot, zones,
                  loader_w + note + aot_w + checks.check(with_aot, mesh, op.mode, limits),
                  base_w + checks.check(base, mesh, op.mode, limits),
                  _sweep_start(mesh, coupled.warm_start, f_n_source.contact_force,
                               with_aot.contact_force, is_coupled),
                  operation=op, aot_warnings=aot_w, aot_domain=_domain(aot.diagnostics))


#: The hybrid's reasons to solve in time, as the outputs word them.
_REASONS = {"static_peak": "Eq. 1's static peak", "several_tools": "several tools",
            "at_rest": "string at rest", "bit_resonance": "near-bit quarter-wave resonance",
            "fallback": "frequency-domain solve collapsed",
            "not_converged": "frequency-domain solve did not converge"}


def _domain(diagnostics) -> dict | None:
    """``Result.aot_domain`` from an AOT model's diagnostics: only a model that chooses
    between the frequency and the time domain (``hybrid``) reports ``time_domain``."""
    if "time_domain" not in diagnostics:
        return None
    timed = bool(diagnostics["time_domain"])
    return {"domain": "time" if timed else "frequency",
            "reasons": tuple(diagnostics.get("reasons", ())) if timed else ()}


def run_with_friction(case, operation: Operation, mesh, mu_axial, mu_tangential, *,
                      zones=(), aot_warnings=(), displacement=None,
                      aot_solve: str = "interpolated") -> Result:
    """The :class:`Result` of ``operation`` on ``mesh`` (at its bit depth) with the AOTs'
    friction given instead of solved: ``mu_axial``, ``mu_tangential`` per element. The T&D
    without AOT, the T&D with those coefficients and the checks of both, as :func:`run`
    ends; ``zones``, ``aot_warnings`` and ``displacement`` (U per element, m) are put on
    the result as the AOT model's would be. A sweep's reduced model between solved bit
    depths (:mod:`aotdrag.sweep_reduced`) predicts the coefficients and carries the
    zones and warnings of the solves it predicts from."""
    loader_w = list(getattr(case, "warnings", ()))
    limits = getattr(case, "limits", None)
    base, solve_w = _solve_checked(case, mesh, operation)
    with_aot, note = _solve_checked(case, mesh, operation, mu_axial=mu_axial,
                                    mu_tangential=mu_tangential)
    if displacement is not None:
        with_aot.extra["U"] = displacement
    aot_w = list(aot_warnings)
    return Result(case, mesh, base, with_aot, list(zones),
                  loader_w + note + aot_w + checks.check(with_aot, mesh, operation.mode,
                                                         limits),
                  loader_w + solve_w + checks.check(base, mesh, operation.mode, limits),
                  None, operation=operation, aot_solve=str(aot_solve), aot_warnings=aot_w)


def _why_inactive(tool, op) -> str | None:
    return ("inactive in the case" if not tool.active else "no force" if not tool.force > 0
            else "pumps off" if not op.pumps_on else None)


def _pumps_text(result) -> str:
    """``on`` / ``off``: the pumps of the operation the result was run at."""
    op = result.operation or result.case.operation
    return "on" if op.pumps_on else "off"


def _coupled_aot(case, mesh, op, contact_force, tools, base_hookload, warm_start):
    """The case's AOT model and the T&D with its friction: one pass, or the mean-field
    fixed point for a coupled model (:func:`aotdrag.aot.models.fixed_point`); the T&D's
    solve warnings are the ``note`` of each pass."""
    coupled = case.aot_model in aot_models.COUPLED_MODELS
    settings = aot_models.CouplingSettings.from_options(case.aot_options) if coupled \
        else aot_models.CouplingSettings(iterations=0)
    model = aot_models.get(case.aot_model)

    def step(f_n, warm):
        return model.friction(aot_models.context(case.aot_model, mesh, op, f_n, tools,
                                                 case.aot_options, warm))

    def solve(out):
        return _solve_checked(case, mesh, op, mu_axial=out.mu_axial,
                              mu_tangential=out.mu_tangential)

    return aot_models.fixed_point(step, solve, contact_force, base_hookload, settings,
                                  warm_start)


def _solve_checked(case, mesh, op, mu_axial=None, mu_tangential=None):
    """:func:`static_tnd`, and a warning instead of an exception when the stiff string has
    no solution (lock-up or no convergence): the result then has NaN profiles."""
    from .tnd import stiff
    try:
        return static_tnd(case, mesh, op, mu_axial, mu_tangential), []
    except stiff.ConvergenceError as exc:
        return _unsolved(mesh, op, case.model), [checks.not_solved(exc, case.model)]


def _unsolved(mesh, op, model_name) -> TndResult:
    """A :class:`TndResult` of NaN profiles for a solve without a solution."""
    nan_n, nan_e = np.full(mesh.n + 1, np.nan), np.full(mesh.n, np.nan)
    f_s, f_h = mesh.critical_loads
    return TndResult(md=mesh.md, tension=nan_n, torque=nan_n.copy(), contact_force=nan_e,
                     mu_axial=nan_e.copy(), mu_tangential=nan_e.copy(), f_sinusoidal=f_s,
                     f_helical=f_h, buckling=np.zeros(mesh.n, int), h=mesh.h,
                     model=model_name, block_weight=op.block_weight)


def aot_friction(mesh, op, base: TndResult, tools, model="averaged", options=None,
                 contact_force=None):
    """One pass of the AOT model ``model`` (a name of :data:`aotdrag.aot.MODELS`) with the
    tools ``tools`` (AotSpec list), no coupling: λ_F and U(x) from ``contact_force`` (N/m
    per element; default ``base.contact_force``, the T&D without AOT), ``options`` the
    case's ``aot_options``.

    Returns (mu_axial, mu_tangential, list of :class:`~aotdrag.aot.zone.Zone`, U per
    element (m)).
    """
    fn = base.contact_force if contact_force is None else contact_force
    out = aot_models.get(model).friction(
        aot_models.context(model, mesh, op, fn, tools, options))
    return out.mu_axial, out.mu_tangential, list(out.zones), out.displacement
