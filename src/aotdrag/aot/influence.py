"""Axial oscillation tools: influence length, displacement amplitude and averaged friction.

The paper's model (equation numbers of ``shared/seed``: "Modeling the Effect of Axial
Oscillation Tools in Torque and Drag Computations"):

- wave characteristic length lambda = sqrt(E/rho)/omega_e and force characteristic length
  lambda_F = F_e/(mu f_n) (below Eq. 9);
- influence length L and maximum displacement u_max: Eq. 9 (wave solution), Eq. 10
  (quasi-static), Eq. 11 (piece-wise, constants alpha, beta, a, b);
- linear amplitude profile U(x) (Eq. 6) and the period-averaged friction coefficient
  (Eq. 5, :func:`aotdrag.friction.averaged`) with slip velocity ROP + omega_e U(x) sin(.).

Beyond the paper: a fixed-point L for a non-uniform contact force along a real string
(:func:`influence_on_string`), several tools on one string (:func:`velocity_amplitude`), and
the literature alternatives (:func:`uniform_reduction`, :func:`newman_zone`,
:func:`wicks_length`). Derivations and choices: ``docs/aot.md``.

Conventions: SI; x (or MD) increases downhole; L is the *total* zone length, symmetric about
the tool, U falls to 0 at x = +-L/2; F_e is the force *amplitude*; omega is in rad/s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from scipy.optimize import brentq

from .. import friction
from ..errors import InputError
from .checks import REGIMES, _array, _non_negative, _out, _positive
from .constants import resolve_constants
from .parameters import parameter

# ---------------------------------------------------------------------------------------------
# characteristic lengths and Eq. 9-11
# ---------------------------------------------------------------------------------------------

def wave_length(youngs_modulus, density, omega):
    """Wave characteristic length lambda = c/omega_e = sqrt(E/rho)/omega_e (below Eq. 9), m.

    This is the wavelength of an axial wave divided by 2 pi.

    Parameters
    ----------
    youngs_modulus : E, Pa (> 0).
    density : rho, kg/m3 (> 0).
    omega : excitation angular frequency omega_e, rad/s (>= 0; 0 gives an infinite lambda).
    """
    e = _positive(youngs_modulus, "youngs_modulus")
    rho = _positive(density, "density")
    w = _non_negative(omega, "omega")
    with np.errstate(divide="ignore"):
        return _out(np.sqrt(e / rho) / w)


def force_length(force, mu, contact_force):
    """Force characteristic length lambda_F = F_e/(mu f_n) (below Eq. 9), m.

    Parameters
    ----------
    force : excitation force amplitude F_e, N (>= 0).
    mu : friction coefficient, - (>= 0).
    contact_force : wall contact force per length f_n, N/m (>= 0).

    Returns inf where mu f_n = 0 (and F_e > 0; 0 where F_e = 0).
    """
    f = _non_negative(force, "force")
    load = _non_negative(mu, "mu") * _non_negative(contact_force, "contact_force")
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(f == 0, 0.0, f / load)
    return _out(out)


def influence_wave(lam, lam_f):
    """Wave-propagation solution, Eq. 9: ``(L, u_max EA/F_e)``, both in m.

    L = 2 sqrt(lambda_F^2 - lambda^2) and u_max EA/F_e = lambda/(2 lambda_F) sqrt(lambda_F^2 -
    lambda^2), evaluated as 2 lambda_F r and (lambda/2) r with r = sqrt(1 - (lambda/lambda_F)^2)
    so that lambda_F = inf gives L = inf, u_max EA/F_e = lambda/2 (the frictionless bar).
    Valid for lambda_F >= lambda; NaN below.

    Parameters
    ----------
    lam : wave characteristic length lambda, m. lam_f : force characteristic length, m.
    """
    lam, lam_f = np.broadcast_arrays(np.asarray(lam, float), np.asarray(lam_f, float))
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(np.isinf(lam_f) & np.isfinite(lam), 0.0, lam / lam_f)
        root = np.where(ratio <= 1, np.sqrt(np.maximum(1.0 - ratio * ratio, 0.0)), np.nan)
        length = 2.0 * lam_f * root
        u_norm = 0.5 * lam * root
    return _out(length), _out(u_norm)


def influence_quasi_static(lam_f):
    """Quasi-static solution, Eq. 10: ``(L, u_max EA/F_e) = (lambda_F, lambda_F/8)``, m.

    From the force balance F_e = mu f_n L with inertia neglected (lambda_F << lambda).

    Parameters
    ----------
    lam_f : force characteristic length lambda_F, m.
    """
    lam_f = np.asarray(lam_f, float)
    return _out(lam_f.copy()), _out(lam_f / 8.0)


@njit(cache=True, error_model="numpy")
def _eq11_point(lam, lam_f, alpha, beta, a, b):
    """Eq. 11 at one (lambda, lambda_F), the only place its branches and its regime limits
    are written: ``(L, u EA/F_e, regime)`` with regime 0 quasi-static, 1 transition, 2 wave
    (comparisons with NaN are false: NaN is the transition's, NaN)."""
    if lam_f <= alpha * lam:
        return lam_f, lam_f / 8.0, 0
    if lam_f >= beta * lam:
        ratio = lam / lam_f                  # lambda_F = inf, lambda finite: 0
        d = 1.0 - ratio * ratio
        root = math.sqrt(d) if d > 0.0 else (0.0 if d <= 0.0 else math.nan)
        return 2.0 * lam_f * root, 0.5 * lam * root, 2
    return lam + a * (lam_f - lam), lam / 8.0 + b * (lam_f - lam), 1


@njit(cache=True, error_model="numpy")
def _eq11_loop(lam, lam_f, alpha, beta, a, b):
    """:func:`_eq11_point` over 1-D arrays."""
    n = lam.size
    length, u_norm = np.empty(n), np.empty(n)
    code = np.empty(n, np.int8)
    for i in range(n):
        length[i], u_norm[i], code[i] = _eq11_point(lam[i], lam_f[i], alpha, beta, a, b)
    return length, u_norm, code


def _eq11_arrays(lam, lam_f, alpha, beta, a, b):
    """Eq. 11 on broadcast arrays: ``(L, u EA/F_e, regime code)`` of the input's shape."""
    lam, lam_f = np.broadcast_arrays(np.asarray(lam, float), np.asarray(lam_f, float))
    shape = lam.shape
    length, u_norm, code = _eq11_loop(np.ascontiguousarray(lam).ravel(),
                                      np.ascontiguousarray(lam_f).ravel(), float(alpha),
                                      float(beta), float(a), float(b))
    return length.reshape(shape), u_norm.reshape(shape), code.reshape(shape)


def regime_masks(lam, lam_f, alpha, beta):
    """The regime classifier of Eq. 11 (the only one; :func:`regime`, :func:`eq11` and the
    study's fit use it): boolean arrays ``(quasi, wave)``, quasi-static where
    lambda_F <= alpha lambda, wave where lambda_F >= beta lambda (and not quasi-static),
    transition elsewhere.

    Parameters
    ----------
    lam, lam_f : wave and force characteristic lengths lambda, lambda_F, m (broadcast).
    alpha, beta : regime limits of Eq. 11 (raw numbers: no validation, so a fit may try any).
    """
    code = _eq11_arrays(lam, lam_f, alpha, beta, 0.0, 0.0)[2]
    return code == 0, code == 2


def eq11(lam, lam_f, alpha, beta, a, b):
    """Eq. 11 with raw constants: ``(L, u_max EA/F_e)`` in m (arrays), compiled
    (:func:`_eq11_point`, the only place its branches are written; :func:`influence_piecewise`
    validates the constants first; the study's fit calls this with trial values).

    - lambda_F <= alpha lambda: Eq. 10, L = lambda_F, u EA/F_e = lambda_F/8;
    - lambda_F >= beta lambda: Eq. 9, L = 2 lambda_F r, u EA/F_e = lambda r / 2 with
      r = sqrt(max(1 - (lambda/lambda_F)^2, 0)) (lambda_F = inf: L = inf, u = lambda/2);
    - between: L = lambda + a (lambda_F - lambda), u EA/F_e = lambda/8 + b (lambda_F - lambda).

    With lambda = 1 this is the normalised form (L/lambda, u EA/(F_e lambda)) at
    r = lambda_F/lambda.
    """
    length, u_norm, _ = _eq11_arrays(lam, lam_f, alpha, beta, a, b)
    return length, u_norm


def influence_piecewise(lam, lam_f, constants=None):
    """Piece-wise solution, Eq. 11: ``(L, u_max EA/F_e)``, m (:func:`eq11` with validated
    constants).

    Parameters
    ----------
    lam : wave characteristic length lambda, m (> 0; inf for omega = 0).
    lam_f : force characteristic length lambda_F, m (>= 0; inf without friction).
    constants : :class:`Constants`, mapping, or None for the shipped values.
    """
    c = resolve_constants(constants)
    length, u_norm = eq11(lam, lam_f, c.alpha, c.beta, c.a, c.b)
    return _out(length), _out(u_norm)


def regime(lam, lam_f, constants=None):
    """Regime of Eq. 11: ``"quasi-static"`` (lambda_F <= alpha lambda), ``"wave"``
    (lambda_F >= beta lambda) or ``"transition"``; a str for scalars, an object array else."""
    c = resolve_constants(constants)
    quasi, wave = regime_masks(lam, lam_f, c.alpha, c.beta)
    out = np.where(quasi, REGIMES[0], np.where(wave, REGIMES[2], REGIMES[1])).astype(object)
    return str(out[()]) if out.ndim == 0 else out


@dataclass(frozen=True)
class Influence:
    """AOT influence zone: ``length`` L (m), ``u_max`` (m), ``wave_length`` lambda (m),
    ``force_length`` lambda_F (m), ``regime`` (str, or array of str)."""

    length: object
    u_max: object
    wave_length: object
    force_length: object
    regime: object

    def to_dict(self) -> dict:
        def plain(v):
            v = np.asarray(v)
            if v.ndim == 0:
                item = v.item()
                return None if isinstance(item, float) and not math.isfinite(item) else item
            return [plain(x) for x in v]
        return {"length_m": plain(self.length), "u_max_m": plain(self.u_max),
                "wave_length_m": plain(self.wave_length),
                "force_length_m": plain(self.force_length), "regime": plain(self.regime)}


def influence(force, omega, youngs_modulus, density, area, mu, contact_force, constants=None):
    """Influence length and maximum displacement of an AOT, Eq. 11 (public contract).

    Parameters
    ----------
    force : excitation force amplitude F_e, N (>= 0).
    omega : excitation angular frequency omega_e, rad/s (>= 0).
    youngs_modulus : E of the string around the tool, Pa (> 0).
    density : rho of the string material, kg/m3 (> 0).
    area : steel cross-section A, m2 (> 0).
    mu : friction coefficient mu of lambda_F, - (>= 0).
    contact_force : wall contact force per length f_n, N/m (>= 0), taken uniform.
    constants : alpha, beta, a, b (:class:`Constants` or mapping); None = shipped values.

    Returns
    -------
    :class:`Influence` with L (m), u_max = (F_e/EA) * (u_max EA/F_e of Eq. 11) (m), lambda,
    lambda_F (m) and the regime. Broadcasts over array inputs.

    Raises
    ------
    InputError : a negative force or frequency, non-positive E, rho or A, negative mu or f_n,
        NaN; the error names the field.

    Examples
    --------
    Far below the wave length the zone is quasi-static, L = λ_F = F_e/(μ f_n) and
    u_max = F_e λ_F/(8 EA) (Eq. 10):

    >>> from aotdrag import aot
    >>> inf = aot.influence(5e3, 2 * 3.14159 * 2, 210e9, 7850.0, 3.6e-3, 0.3, 400.0)
    >>> inf.regime, round(float(inf.length), 3), round(float(inf.force_length), 3)
    ('quasi-static', 41.667, 41.667)
    >>> round(float(inf.u_max) / (5e3 * 41.6667 / (8 * 210e9 * 3.6e-3)), 4)
    1.0
    """
    f = _non_negative(force, "force")
    lam = wave_length(youngs_modulus, density, omega)
    lam_f = force_length(f, mu, contact_force)
    ea = _positive(youngs_modulus, "youngs_modulus") * _positive(area, "area")
    c = resolve_constants(constants)
    length, u_norm = influence_piecewise(lam, lam_f, c)
    with np.errstate(invalid="ignore"):
        u_max = np.where(f == 0, 0.0, f / ea * u_norm)
    return Influence(_out(np.asarray(length, float)), _out(u_max), lam, lam_f,
                     regime(lam, lam_f, c))


# ---------------------------------------------------------------------------------------------
# amplitude profile, Eq. 6
# ---------------------------------------------------------------------------------------------

def _linear_profile(x, u_max, length):
    with np.errstate(divide="ignore", invalid="ignore"):
        shape = np.clip(1.0 - 2.0 * np.abs(x) / length, 0.0, 1.0)
    shape = np.where(length > 0, shape, np.where(x == 0, 1.0, 0.0))
    return u_max * shape


#: Exponent p of the convex profile U = u_max (1 − 2|x|/L)^p, a chosen number with its
#: provenance in ``data/aot_model_parameters.json`` (measurements: docs/dynamics.md); the
#: paper's linear profile stays the default.
CONVEX_EXPONENT = parameter("profile", "convex_exponent")


def _convex_profile(x, u_max, length):
    return u_max * (_linear_profile(x, 1.0, length) ** CONVEX_EXPONENT)


PROFILES = {"linear": _linear_profile, "convex": _convex_profile}


def displacement_profile(x, u_max, length, shape="linear"):
    """Displacement amplitude U(x) around an AOT, Eq. 6 (``shape="linear"``), m.

    U(x) = u_max (1 - 2|x|/L) for |x| <= L/2, 0 elsewhere; L = inf gives U = u_max everywhere.
    ``shape="convex"``: U = u_max (1 - 2|x|/L)^p with p = :data:`CONVEX_EXPONENT`, the shape of
    the dynamic envelopes of the Table 1 study (an option, not the paper's).

    Parameters
    ----------
    x : position relative to the tool, m (any sign).
    u_max : amplitude at the tool, m (>= 0).
    length : influence length L, m (>= 0, may be inf).
    shape : profile name, one of :data:`PROFILES`: ``"linear"`` (Eq. 6, the paper's, default)
        or ``"convex"``.
    """
    if shape not in PROFILES:
        raise InputError(f"unknown profile {shape!r}; use one of {', '.join(PROFILES)}",
                         "shape")
    x = _array(x, "x")
    u_max = _non_negative(u_max, "u_max")
    length = _non_negative(length, "length", finite=False)
    return _out(PROFILES[shape](x, u_max, length))


# ---------------------------------------------------------------------------------------------
# non-uniform contact force along a real string
# ---------------------------------------------------------------------------------------------

CUT_RULES = ("balance", "truncate")


@dataclass(frozen=True)
class StringInfluence(Influence):
    """:class:`Influence` of a tool on a real string, plus the zone actually used.

    ``force_length`` is F_e/``mean_load``; ``mean_load`` is the equivalent uniform mu f_n (N/m)
    at the fixed point; ``zone_top``/``zone_bottom`` are the MDs of the zone clipped to the
    string; ``tool_md`` (m) and ``omega`` (rad/s) give its :meth:`tool_zone`, the input of
    :func:`velocity_amplitude`. ``whole_string`` is True when no finite fixed point exists (the
    friction of the whole string cannot confine the vibration: L = inf).
    """

    mean_load: float = 0.0
    zone_top: float = 0.0
    zone_bottom: float = 0.0
    tool_md: float = 0.0
    omega: float = 0.0
    cut: str = "balance"
    whole_string: bool = False

    def tool_zone(self) -> ToolZone:
        """The Eq. 6 profile's inputs of this zone (:class:`ToolZone`)."""
        return ToolZone(self.tool_md, float(self.length), float(self.u_max), self.omega)

    def to_dict(self) -> dict:
        out = super().to_dict()
        out.update({"md_m": self.tool_md, "mean_load_N_per_m": self.mean_load,
                    "zone_top_m": self.zone_top, "zone_bottom_m": self.zone_bottom,
                    "whole_string": self.whole_string})
        return out


def influence_on_string(md, contact_force_e, mu_e, tool_md, force, omega, youngs_modulus,
                        density, area, bit_md=None, top_md=None, constants=None,
                        cut="balance"):
    """Influence zone of an AOT on a string with non-uniform contact force (beyond the paper).

    The paper's Eq. 11 assumes a uniform load mu f_n. Here L is the fixed point

        L = L_11(lambda, F_e / q(L)),   q(L) = equivalent uniform mu f_n of the zone of length L,

    the zone being [tool - L/2, tool + L/2] clipped to [top_md, bit_md]. With Q(L) the friction
    force available in the clipped zone, Q = integral of mu f_n over it:

    - ``cut="balance"`` (default): q = Q/L. Where the zone is cut by the bit or the surface, the
      missing string provides no friction, so the rest of the zone grows until the zone's
      friction balances the tool as in the uncut case (in the quasi-static regime exactly
      Q = F_e). A tool at a free end gets one-sided extent lambda_F = F_e/(mu f_n) in the
      quasi-static limit, which is the force balance of a semi-infinite bar; the zone is
      shorter on the cut side and longer on the other.
    - ``cut="truncate"``: q = Q/(clipped length): the zone keeps the length of the local mean
      load and is simply cut off.

    For uniform mu f_n and an uncut zone both give q = mu f_n, i.e. exactly Eq. 11.

    Solved by scanning g(L) = L - L_11(q(L)) (g < 0 for small L) on a geometric grid (ratio
    2^(1/4), 1e-12 to 1e12 string lengths), then bisection on the first sign change. If g stays
    negative the whole string vibrates: L = inf, q -> 0, u_max = F_e lambda/(2EA).
    u_max is Eq. 11 at the fixed point with the tool's E, rho and A (no extra reflection factor
    at a cut end).

    Parameters
    ----------
    md : node MDs, m (n+1, strictly increasing, surface to bit).
    contact_force_e : wall contact force per length f_n per element, N/m (n, >= 0).
    mu_e : friction coefficient per element, - (n, >= 0).
    tool_md : MD of the AOT, m (top_md <= tool_md <= bit_md).
    force : excitation force amplitude F_e, N (>= 0).
    omega : excitation angular frequency, rad/s (> 0).
    youngs_modulus, density, area : E (Pa), rho (kg/m3) and steel area A (m2) at the tool.
    bit_md, top_md : MDs where the string ends (default: last and first node).
    constants : Eq. 11 constants (None = shipped).
    cut : ``"balance"`` or ``"truncate"``, how a zone cut by an end is handled (above).

    Returns
    -------
    :class:`StringInfluence`.
    """
    if cut not in CUT_RULES:
        raise InputError(f"unknown cut rule {cut!r}; use one of {', '.join(CUT_RULES)}", "cut")
    md = _array(md, "md")
    if md.ndim != 1 or md.size < 2 or np.any(np.diff(md) <= 0) or np.any(np.isinf(md)):
        raise InputError("node MDs must be a finite, strictly increasing 1-D array of at least "
                         "2 values", "md")
    n = md.size - 1
    fn = _non_negative(contact_force_e, "contact_force_e")
    mu = _non_negative(mu_e, "mu_e")
    try:
        load = np.broadcast_to(mu * fn, (n,))
    except ValueError:
        raise InputError(f"need {n} values (one per element) for {md.size} node MDs, got "
                         f"shapes {fn.shape} and {mu.shape}", "contact_force_e") from None
    top = float(md[0]) if top_md is None else float(_array(top_md, "top_md"))
    bit = float(md[-1]) if bit_md is None else float(_array(bit_md, "bit_md"))
    tool = float(_array(tool_md, "tool_md"))
    if not md[0] <= top < bit <= md[-1]:
        raise InputError(f"string ends [{top}, {bit}] m must lie within the node MDs "
                         f"[{md[0]}, {md[-1]}] m", "bit_md" if bit > md[-1] else "top_md")
    if not top <= tool <= bit:
        raise InputError(f"tool MD {tool} m must lie in the string [{top}, {bit}] m", "tool_md")
    f = float(_non_negative(force, "force"))
    w = float(_positive(omega, "omega"))
    lam = float(wave_length(youngs_modulus, density, w))
    ea = float(_positive(youngs_modulus, "youngs_modulus") * _positive(area, "area"))
    c = resolve_constants(constants)

    # Work relative to the tool: x = md - tool, and the friction integral C(x) from the tool,
    # so that Q = C(hi) - C(lo) adds two terms of opposite sign (no cancellation even for a
    # zone much shorter than the tool's MD).
    x = md - tool
    j = int(np.clip(np.searchsorted(x, 0.0, side="right") - 1, 0, n - 1))   # tool element
    h = np.diff(x)
    cum = np.empty(n + 1)
    cum[j] = load[j] * x[j]                      # x[j] <= 0: friction above the tool
    cum[j + 1] = load[j] * x[j + 1]
    cum[j + 2:] = cum[j + 1] + np.cumsum(load[j + 1:] * h[j + 1:])
    cum[:j] = cum[j] - np.cumsum((load[:j] * h[:j])[::-1])[::-1]
    x_top, x_bit = top - tool, bit - tool

    def zone(length):
        return np.maximum(-0.5 * length, x_top), np.minimum(0.5 * length, x_bit)

    def mean_load(length):
        lo, hi = zone(length)
        q_zone = np.interp(hi, x, cum) - np.interp(lo, x, cum)
        with np.errstate(divide="ignore", invalid="ignore"):
            q = q_zone / (length if cut == "balance" else hi - lo)
        return np.where(np.isinf(length), 0.0, np.maximum(q, 0.0))

    def l11(length):
        q = mean_load(length)
        with np.errstate(divide="ignore"):
            lam_f = np.where(q > 0, f / q, np.inf)
        return influence_piecewise(lam, lam_f, c)[0]

    def result(length, whole=False):
        q = float(mean_load(np.asarray(length)))
        lam_f = f / q if q > 0 else math.inf
        big_l, u_norm, code = _eq11_point(lam, lam_f, c.alpha, c.beta, c.a, c.b)
        lo, hi = zone(big_l)
        return StringInfluence(big_l, f / ea * u_norm, lam, lam_f, REGIMES[code], q,
                               tool + float(lo), tool + float(hi), tool, w, cut, whole)

    if f == 0:
        return StringInfluence(0.0, 0.0, lam, 0.0, REGIMES[0], float(load[j]), tool, tool,
                               tool, w, cut, False)
    span = bit - top
    grid = span * 2.0 ** (np.arange(-160, 161) / 4.0)
    g = grid - l11(grid)
    positive = np.flatnonzero(g >= 0)
    if positive.size == 0:
        return result(math.inf, whole=True)
    k = int(positive[0])
    if k == 0:
        return result(grid[0])
    lo_l, hi_l = float(grid[k - 1]), float(grid[k])
    # g is continuous (Eq. 11 with continuous constants of a continuous mean load): Brent's
    # method on the bracket from the scan, to round-off in L (Eq. 11 itself is eq11).
    def g_scalar(length):
        lo, hi = max(-0.5 * length, x_top), min(0.5 * length, x_bit)
        q_zone = float(np.interp(hi, x, cum) - np.interp(lo, x, cum))
        q = max(q_zone / (length if cut == "balance" else hi - lo), 0.0)
        return length - _eq11_point(lam, f / q if q > 0 else math.inf, c.alpha, c.beta,
                                    c.a, c.b)[0]

    hi_l = brentq(g_scalar, lo_l, hi_l, xtol=1e-12 * hi_l, rtol=4 * np.finfo(float).eps,
                  maxiter=200)
    # Final evaluation of Eq. 11 at the converged zone: exactly Eq. 11 for a uniform load.
    return result(hi_l)


# ---------------------------------------------------------------------------------------------
# several tools and the averaged coefficient along the string
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class ToolZone:
    """One AOT's vibration zone: tool ``md`` (m), influence ``length`` L (m), ``u_max`` (m) and
    excitation angular frequency ``omega`` (rad/s)."""

    md: float
    length: float
    u_max: float
    omega: float


def _tool_zones(zones) -> tuple:
    """``zones`` as a tuple of :class:`ToolZone`, the one shape the profile functions take
    (:meth:`StringInfluence.tool_zone` converts a fixed-point zone)."""
    zones = tuple(zones)
    for z in zones:
        if not isinstance(z, ToolZone):
            raise InputError(f"a tool zone must be a ToolZone(md, length, u_max, omega), got "
                             f"{type(z).__name__}", "zones")
    return zones


def velocity_amplitude(md_e, zones, shape="linear"):
    """Amplitude A(x) of the vibration velocity along the string from one or several AOTs, m/s.

    For one tool A = omega U(x - md) (Eq. 5 with the profile of Eq. 6). For several tools the
    slip velocity is ROP + sum_k omega_k U_k sin(omega_k t - phi_k). With equal frequencies
    the sum is one harmonic of amplitude |sum_k A_k e^(i phi_k)|, which depends on the unknown
    relative phases; averaged over independent uniform phases its mean square is sum_k A_k^2.
    We therefore use the RMS-equivalent single harmonic

        A = sqrt(sum_k (omega_k U_k)^2),

    the same rule (equal mean-square velocity) for unequal frequencies, where the sum is not a
    single harmonic. Properties: outside the other zones each tool acts alone (its zone gives
    exactly the single-tool A); where zones overlap A >= max_k A_k, so the friction reduction is
    at least that of the strongest tool alone, never the minimum-mu shortcut.

    Parameters
    ----------
    md_e : MD of each element (mid-point), m.
    zones : iterable of :class:`ToolZone` (:meth:`StringInfluence.tool_zone` converts the
        result of :func:`influence_on_string`).
    shape : amplitude profile (see :func:`displacement_profile`).
    """
    md_e = _array(md_e, "md_e")
    total = np.zeros(md_e.shape)
    for z in _tool_zones(zones):
        amp = _non_negative(z.omega, "omega") * displacement_profile(md_e - z.md, z.u_max,
                                                                     z.length, shape)
        total += amp * amp
    return _out(np.sqrt(total))


def mu_bar_profile(md_e, axial_speed, mu_s_e, mu_d_e, v0_e, zones, shape="linear"):
    """Averaged (signed) friction coefficient per element with AOTs, Eq. 5 with Eq. 6.

    mu_bar(x) = friction.averaged(V, A(x), mu_s, mu_d, v0) with A from
    :func:`velocity_amplitude` (several tools: RMS-equivalent amplitude). Without zones it is
    ``friction.coefficient(V, ...)``.

    Parameters
    ----------
    md_e : element mid-point MDs, m (n).
    axial_speed : steady slip velocity V (ROP or trip speed), m/s, positive downhole; scalar
        or per element.
    mu_s_e, mu_d_e, v0_e : Eq. 1 parameters per element (or scalars).
    zones : the tools' zones (see :func:`velocity_amplitude`).
    shape : amplitude profile.
    """
    amp = velocity_amplitude(md_e, zones, shape)
    return friction.averaged(axial_speed, amp, mu_s_e, mu_d_e, v0_e)
