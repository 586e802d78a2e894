"""Figures for well plans: trajectory, profiles along the string, broomstick chart, the AOT's
zone, AOT placement, the paper's case-study figures, the dynamic comparison and the AOT
models' errors against the dynamics over the measured wells (:mod:`.accuracy`).

Every function takes results (SI) and a unit system (``"si"``, ``"field"``; the case-study
figures also ``"paper"``: m and klbf) and returns a :class:`matplotlib.figure.Figure`
built without pyplot, so importing this module selects no backend; :func:`save` writes PNG
and SVG atomically. One style throughout:

- a colour per operation (:data:`OPERATION_COLOURS`);
- a line style per friction factor (:func:`friction_styles`: the case's own solid);
- with the AOT a strong, thick line; without it the same colour, light and thin
  (:func:`aot_style`), so the two read apart at a glance;
- limits in grey / black (dashed, dotted), field points as black-edged markers;
- legends outside the data (right of or below the axes), and a title that says what is
  shown and whether the AOT is on.
"""

from __future__ import annotations

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ..units import from_si
from . import style
from .accuracy import model_accuracy
from .field import MODE_COLORS, STATE_COLORS, field_broomstick, field_log, field_residuals
from .limits import limit_lines, limit_vs_depth, refresh_legend, weight_transfer
from .paper import (
    dynamic_envelope,
    dynamic_tension,
    envelope_straight,
    fig11,
    fig12b,
    fig13,
)
from .style import (
    BUCKLING_STYLES,
    FIELD_STYLE,
    LIMIT_STYLE,
    OPERATION_COLOURS,
    _label,
    _q,
    aot_style,
    friction_styles,
    mode_label,
    operation_colour,
    save,
    tint,
)

# --- geometry --------------------------------------------------------------------------------

def trajectory(survey, units="si", title=None, marks=None):
    """Vertical section (along the azimuth of the well's end) and plan view; ``marks``:
    ``{label: md_m}`` drawn as points on both (e.g. the AOT, the bit)."""
    n, e, tvd = survey.north, survey.east, survey.tvd
    az = np.arctan2(e[-1], n[-1]) if np.hypot(e[-1], n[-1]) > 0 else 0.0
    vs = n * np.cos(az) + e * np.sin(az)
    lab = _label("length", units)
    fig, ((a1, a2),) = style.new_figure((11, 4.6), ncols=2)
    a1.plot(_q(vs, "length", units), _q(tvd, "length", units), "k-", lw=1.5)
    a1.invert_yaxis()
    a1.set_xlabel(f"vertical section [{lab}]")
    a1.set_ylabel(f"TVD [{lab}]")
    a1.set_title("Vertical section")
    a2.plot(_q(e, "length", units), _q(n, "length", units), "k-", lw=1.5)
    a2.set_xlabel(f"East [{lab}]")
    a2.set_ylabel(f"North [{lab}]")
    a2.set_title("Plan view")
    a2.set_aspect("equal", adjustable="datalim")
    handles = []
    if marks:
        from ..survey import interpolate
        for k, (name, md) in enumerate(marks.items()):
            pos, _ = interpolate(survey, np.array([float(md)]))
            pn, pe, pt = pos[0]
            c = f"C{k}"
            a1.plot(_q(pn * np.cos(az) + pe * np.sin(az), "length", units),
                    _q(pt, "length", units), "o", c=c)
            a2.plot(_q(pe, "length", units), _q(pn, "length", units), "o", c=c)
            handles.append(Line2D([], [], ls="", marker="o", c=c, label=name))
    for a in (a1, a2):
        style.grid(a)
    if handles:
        style.legend_outside(fig, handles)
    fig.suptitle(title or "Trajectory")
    return fig


# --- along the string ----------------------------------------------------------------------

def _torque_shown(results) -> bool:
    return any(float(np.max(np.abs(r.torque))) > 1e-6 for r in results.values())


def profiles(results: dict, units="si", title=None, buckling_limits=True, mode=None):
    """Tension, torque and contact force along MD for named TndResults (``{"without AOT":
    r0, "with AOT": r1}``; a name containing "without" is drawn light), with the buckling
    limits of the first. The torque panel is left out when no result carries torque
    (sliding, tripping). ``mode``: the operation, for its colour."""
    show_torque = _torque_shown(results)
    ncols = 3 if show_torque else 2
    fig, (axes,) = style.new_figure((13 if show_torque else 10, 6.2), ncols=ncols, sharey=True)
    ax_t, ax_fn = axes[0], axes[-1]
    ax_m = axes[1] if show_torque else None
    colour = operation_colour(mode)
    first = next(iter(results.values()))
    handles = []
    compared = len(results) > 1
    for name, r in results.items():
        st = aot_style(colour, not compared or "without" not in name.lower())
        md = _q(r.md, "length", units)
        (h,) = ax_t.plot(_q(r.tension, "force", units), md, label=name, **st)
        handles.append(h)
        if ax_m is not None:
            ax_m.plot(_q(r.torque, "torque", units), md, **st)
        ax_fn.plot(_q(r.contact_force, "linear_weight", units), _q(r.md_e, "length", units),
                   **{**st, "lw": st["lw"] * 0.5})
    if buckling_limits:
        mde = _q(first.md_e, "length", units)
        for kind, attr in (("sinusoidal", "f_sinusoidal"), ("helical", "f_helical")):
            (h,) = ax_t.plot(-_q(getattr(first, attr), "force", units), mde,
                             label=f"{kind} buckling limit (compression)",
                             **BUCKLING_STYLES[kind])
            handles.append(h)
        lo = min(float(np.min(r.tension)) for r in results.values())
        ax_t.set_xlim(left=_q(min(lo * 1.3, -0.05 * abs(first.tension[0])), "force", units))
    ax_t.axvline(0, c="k", lw=0.5)
    ax_t.invert_yaxis()
    ax_t.set_ylabel(f"MD [{_label('length', units)}]")
    ax_t.set_xlabel(f"effective tension [{_label('force', units)}]")
    if ax_m is not None:
        ax_m.set_xlabel(f"torque [{_label('torque', units)}]")
    ax_fn.set_xlabel(f"contact force [{_label('linear_weight', units)}]")
    for a in axes:
        style.grid(a)
    style.legend_outside(fig, handles)
    what = "tension, torque and contact force" if show_torque else \
        "tension and contact force (no torque: the string does not rotate)"
    fig.suptitle(title or f"Along the string: {what}")
    return fig


def aot_friction(res, units="si", title=None):
    """The AOT's zone: μ and μ̄(x) with the displacement amplitude U(x) (right axis) over the
    zone, tension with and without the AOT over the string, and compressed / buckled
    lengths with and without."""
    base, aot = res.base, res.with_aot
    colour = operation_colour(res.case.operation.mode)
    fig, (axes,) = style.new_figure((14, 6.2), ncols=3, gridspec_kw={"width_ratios": [2, 2, 1.2]})
    md_e = _q(base.md_e, "length", units)
    lab_l = _label("length", units)
    a0 = axes[0]
    h = [a0.plot(md_e, np.abs(base.mu_axial), label="μ without AOT (Eq. 1)",
                 **aot_style("k", False))[0],
         a0.plot(md_e, np.abs(aot.mu_axial), label="μ̄ with AOT (Eq. 5)",
                 **aot_style(colour, True))[0]]
    a0.set_xlabel(f"MD [{lab_l}]")
    a0.set_ylabel("axial friction coefficient [-]")
    a0.set_ylim(bottom=0)
    u = aot.extra.get("U")
    if u is not None and np.any(np.asarray(u) > 0):
        ax2 = a0.twinx()
        h.append(ax2.plot(md_e, np.asarray(u) * 1e3, c="tab:orange", lw=1.2, ls="--",
                          label="U(x), displacement amplitude (Eq. 6) [mm]")[0])
        ax2.set_ylabel("displacement amplitude U [mm]", color="tab:orange")
        ax2.set_ylim(bottom=0)
    zones = [a for a in res.aot if a.active and a.length_m]
    top, bit = float(res.mesh.md[0]), float(res.mesh.md[-1])
    if zones:
        lo = min(a.zone_top_m for a in zones)
        hi = max(a.zone_bottom_m for a in zones)
        pad = max(0.25 * (hi - lo), 50.0)
        a0.set_xlim(_q(max(lo - pad, top), "length", units),
                    _q(min(hi + pad, bit), "length", units))
        for a in zones:
            a0.axvline(_q(a.md_m, "length", units), c="tab:orange", lw=0.8)
        h.append(Line2D([], [], c="tab:orange", lw=0.8, label="AOT position"))
    else:
        a0.set_xlim(_q(top, "length", units), _q(bit, "length", units))
    style.grid(a0)
    a0.set_title("Friction over the AOT's zone", fontsize=10)
    a1 = axes[1]
    for name, r, on in (("tension without AOT", base, False), ("tension with AOT", aot, True)):
        h.append(a1.plot(_q(r.tension, "force", units), _q(r.md, "length", units),
                         label=name, **aot_style(colour, on))[0])
    h.append(a1.plot(-_q(base.f_helical, "force", units), md_e, label="helical buckling limit",
                     **BUCKLING_STYLES["helical"])[0])
    a1.axvline(0, c="k", lw=0.5)
    a1.invert_yaxis()
    a1.set_ylabel(f"MD [{lab_l}]")
    a1.set_xlabel(f"effective tension [{_label('force', units)}]")
    lo_t = min(base.tension.min(), aot.tension.min())
    a1.set_xlim(left=_q(1.3 * min(lo_t, 0) - 1e3, "force", units))
    style.grid(a1)
    a1.set_title("Tension along the string", fontsize=10)
    a2 = axes[2]
    kinds = ["compressed", "sinusoidal\nbuckled", "helical\nbuckled"]
    x = np.arange(3)
    for r, dx, on in ((base, -0.2, False), (aot, 0.2, True)):
        vals = [r.compressed_length, r.sinusoidal_length, r.helical_length]
        a2.bar(x + dx, _q(np.array(vals), "length", units), 0.4,
               color=aot_style(colour, on)["color"])
    a2.set_xticks(x, kinds, fontsize=8)
    a2.set_ylabel(f"length [{lab_l}]")
    a2.grid(alpha=0.3, axis="y")
    a2.set_title("Compressed / buckled lengths", fontsize=10)
    h += [Patch(color=aot_style(colour, False)["color"], label="lengths without AOT"),
          Patch(color=colour, label="lengths with AOT")]
    style.legend_outside(fig, h)
    fig.suptitle(title or f"{res.case.name}: the AOT's effect, {mode_label(res.case.operation.mode)}"
                 f" ({style.aot_text(res.case)})")
    return fig


def aot_models(results: dict, units="si", title=None):
    """Tension along MD for several AOT models (``{"averaged": res, "newman": res, ...}``)
    against the string without AOT."""
    fig, ((ax,),) = style.new_figure((8.5, 6))
    first = next(iter(results.values()))
    colour = operation_colour(first.case.operation.mode)
    ax.plot(_q(first.base.tension, "force", units), _q(first.base.md, "length", units),
            label="no AOT", **aot_style(colour, False))
    styles = ["-", "--", "-.", ":", (0, (5, 1, 1, 1))]
    for k, (name, r) in enumerate(results.items()):
        t = r.tnd
        ax.plot(_q(t.tension, "force", units), _q(t.md, "length", units), label=name,
                color=f"C{k}", lw=1.6, ls=styles[k % len(styles)])
    ax.axvline(0, c="k", lw=0.5)
    ax.invert_yaxis()
    ax.set_xlabel(f"effective tension [{_label('force', units)}]")
    ax.set_ylabel(f"MD [{_label('length', units)}]")
    style.grid(ax)
    style.legend_outside(fig, ax.get_lines(), title="AOT model", where="right")
    fig.suptitle(title or f"Tension along the string, AOT models compared "
                          f"({mode_label(first.case.operation.mode)})")
    return fig


def operations(results: dict, units="si", title=None, highlight=None):
    """Tension and torque along the string for every operation (``{mode: Result}``): a
    colour per operation; with the AOT strong, without it light; ``highlight`` (a mode,
    e.g. the case's) drawn on top."""
    fig, ((a_t, a_m),) = style.new_figure((12.5, 6.4), ncols=2, sharey=True)
    handles = []
    any_aot = False
    order = sorted(results, key=lambda m: m == highlight)   # the highlighted one last
    for mode in order:
        res = results[mode]
        c = operation_colour(mode)
        runs = [(res.base, True)] if res.with_aot is None else [(res.base, False),
                                                                 (res.with_aot, True)]
        for t, on in runs:
            md = _q(t.md, "length", units)
            a_t.plot(_q(t.tension, "force", units), md, **aot_style(c, on))
            if np.max(np.abs(t.torque)) > 1e-6:
                a_m.plot(_q(t.torque, "torque", units), md, **aot_style(c, on))
        any_aot |= res.with_aot is not None
    handles = [Line2D([], [], color=operation_colour(m), lw=2, label=mode_label(m))
               for m in results]
    if any_aot:
        handles += [Line2D([], [], label="with AOT", **aot_style("k", True)),
                    Line2D([], [], label="without AOT", **aot_style("k", False))]
    a_t.axvline(0, c="k", lw=0.5)
    a_t.invert_yaxis()
    a_t.set_ylabel(f"MD [{_label('length', units)}]")
    a_t.set_xlabel(f"effective tension [{_label('force', units)}]")
    a_m.set_xlabel(f"torque [{_label('torque', units)}]")
    a_t.set_title("Tension", fontsize=10)
    a_m.set_title("Torque (rotating operations only)", fontsize=10)
    for a in (a_t, a_m):
        style.grid(a)
    style.legend_outside(fig, handles)
    fig.suptitle(title or "Every operation: tension and torque along the string")
    return fig


def broomstick_aot_text(case, frame=None) -> str:
    """What a broomstick of ``case`` (``frame``: its rows, with an ``aot`` column) shows of
    its AOT, for the title."""
    if not case.has_active_aot:
        return style.aot_text(case)
    if frame is not None and "aot" in frame.columns and frame["aot"].any():
        return f"with (strong) and without the AOT (light); {style.aot_text(case)}"
    return "without the AOT"


# --- against bit depth ---------------------------------------------------------------------

def broomstick(frame, units="si", title=None, field=None, limits=None, aot=None):
    """Hookload and surface torque versus bit depth: a colour per mode, a line style per
    friction factor; with an ``aot`` column (bool) in ``frame`` the runs with the AOT strong,
    without it light.

    ``field``: measured points, a DataFrame with bit_depth_m, mode, hookload_N and
    optionally surface_torque_N_m (drawn as markers in the mode's colour). ``limits``:
    ``{"hookload_N": rig capacity, "surface_torque_N_m": top-drive limit}`` as lines.
    ``aot``: a text for the title (e.g. from the case: "AOT on: 20 klbf at 15 Hz").
    """
    from ..tnd.operations import ROTATING_MODES
    rotating = any(m in ROTATING_MODES for m in frame["mode"].unique())
    if rotating:
        fig, ((a1, a2),) = style.new_figure((12.5, 6.5), ncols=2, sharey=True)
    else:   # no rotating operation: no (empty) torque panel
        fig, ((a1,),) = style.new_figure((8.5, 6.5))
        a2 = None
    factors = sorted(frame["friction_factor"].unique())
    styles = friction_styles(factors)
    has_aot = "aot" in frame.columns and frame["aot"].nunique() > 1
    groups = ["mode", "friction_factor"] + (["aot"] if "aot" in frame.columns else [])
    for key, g in frame.groupby(groups):
        mode, ff = key[0], float(key[1])
        on = bool(key[2]) if len(key) > 2 else True
        g = g.sort_values("bit_depth_m")
        d = _q(g["bit_depth_m"].to_numpy(), "length", units)
        st = aot_style(operation_colour(mode), on or not has_aot)
        st["ls"] = styles[ff]
        a1.plot(_q(g["hookload_N"].to_numpy(), "force", units), d, **st)
        if mode in ROTATING_MODES and "surface_torque_N_m" in g:
            a2.plot(_q(g["surface_torque_N_m"].to_numpy(), "torque", units), d, **st)
    handles = [Line2D([], [], color=operation_colour(m), lw=2, label=mode_label(m))
               for m in frame["mode"].unique()]
    if len(factors) > 1:
        handles += [Line2D([], [], color="k", ls=styles[float(f)], lw=1.3,
                           label=f"friction × {f:g}") for f in factors]
    if has_aot:
        handles += [Line2D([], [], label="with AOT", **aot_style("k", True)),
                    Line2D([], [], label="without AOT", **aot_style("k", False))]
    if field is not None and len(field):
        for mode, g in field.groupby("mode"):
            c = operation_colour(mode)
            d = _q(g["bit_depth_m"].to_numpy(), "length", units)
            a1.scatter(_q(g["hookload_N"].to_numpy(), "force", units), d, color=c,
                       **FIELD_STYLE)
            if "surface_torque_N_m" in g and mode in ROTATING_MODES and a2 is not None:
                tq = g["surface_torque_N_m"].to_numpy(dtype=float)
                ok = np.isfinite(tq)
                a2.scatter(_q(tq[ok], "torque", units), d[ok], color=c, **FIELD_STYLE)
        handles.append(Line2D([], [], ls="", marker="o", mfc="w", mec="k",
                              label="field measurements"))
    if "lockup" in frame.columns and frame["lockup"].astype(bool).any():
        lk = frame[frame["lockup"].astype(bool)]
        a1.plot(_q(np.nan_to_num(lk["hookload_N"].to_numpy(float), nan=0.0), "force", units),
                _q(lk["bit_depth_m"].to_numpy(), "length", units), "x", c="red", ms=6,
                zorder=6)
        handles.append(Line2D([], [], ls="", marker="x", c="red",
                              label="lock-up (the rig would push)"))
    limits = limits or {}
    if limits.get("hookload_N"):
        a1.axvline(_q(limits["hookload_N"], "force", units), **LIMIT_STYLE)
    if limits.get("surface_torque_N_m") and a2 is not None:
        a2.axvline(_q(limits["surface_torque_N_m"], "torque", units), **LIMIT_STYLE)
    if limits.get("hookload_N") or limits.get("surface_torque_N_m"):
        handles.append(Line2D([], [], label="rig / string limit", **LIMIT_STYLE))
    a1.axvline(0, c="k", lw=0.5)
    a1.invert_yaxis()
    a1.set_ylabel(f"bit depth (MD) [{_label('length', units)}]")
    a1.set_xlabel(f"hookload [{_label('force', units)}]")
    a1.set_title("Hookload", fontsize=10)
    style.grid(a1)
    if a2 is not None:
        a2.set_xlabel(f"surface torque [{_label('torque', units)}]")
        a2.set_title("Surface torque (rotating)", fontsize=10)
        style.grid(a2)
    style.legend_outside(fig, handles)
    head = title or "Broomstick chart"
    fig.suptitle(f"{head}: hookload {'and surface torque ' if a2 is not None else ''}"
                 "vs bit depth"
                 + (f"\n{aot}" if aot else ""))
    return fig


#: The broomstick with its lock-up points (the name the limits work gave it).
def broomstick_limits(frame, units="si", title=None):
    return broomstick(frame, units, title)


def optimize(opt, units="si", title=None):
    """AOT placement (:class:`aotdrag.analysis.optimize.Optimum`): objective versus tool
    position, one curve per force / frequency, broken at infeasible positions (marked ×
    on the axis); with two tools a map over both positions."""
    kind = "length" if opt.objective == "buckled_length" else "force"
    lab_l, lab_o = _label("length", units), _label(kind, units)
    name = {"wob": "WOB at the target hookload", "buckled_length": "buckled length",
            "hookload": "hookload", "max_wob": "largest WOB"}[opt.objective]
    fig, ((ax,),) = style.new_figure((9, 5.2))
    best_x = _q(opt.best["position_m"], "length", units)
    handles = []
    if "position2_m" in opt.frame.columns:
        f = opt.frame[opt.frame["feasible"]]
        g = f[(f["force_N"] == opt.best["force_N"])
              & (f["frequency_Hz"] == opt.best["frequency_Hz"])]
        sc = ax.scatter(_q(g["position_m"], "length", units), _q(g["position2_m"], "length",
                                                                  units),
                        c=_q(g["objective"], kind, units), cmap="viridis", marker="s", s=30)
        fig.colorbar(sc, ax=ax, label=f"{name} [{lab_o}]")
        handles.append(ax.plot(best_x, _q(opt.best["position2_m"], "length", units), "r*",
                               ms=14, label="best")[0])
        ax.set_xlabel(f"tool 1 distance from bit [{lab_l}]")
        ax.set_ylabel(f"tool 2 distance from bit [{lab_l}]")
    else:
        for k, ((force, freq), g) in enumerate(opt.frame.groupby(["force_N", "frequency_Hz"])):
            g = g.sort_values("position_m")
            y = np.where(g["feasible"].to_numpy(bool), g["objective"].to_numpy(float), np.nan)
            fv, flab = from_si(force, "force", units)
            handles.append(ax.plot(_q(g["position_m"], "length", units), _q(y, kind, units),
                                   "o-", ms=3, c=f"C{k}",
                                   label=f"F = {float(fv):.3g} {flab}, f = {freq:g} Hz")[0])
        bad = opt.frame[~opt.frame["feasible"].astype(bool)]
        if len(bad):
            ax.plot(_q(bad["position_m"], "length", units), np.zeros(len(bad)), "x", c="0.3",
                    transform=ax.get_xaxis_transform(), clip_on=False)
            handles.append(Line2D([], [], ls="", marker="x", c="0.3",
                                  label="infeasible position (not drawn)"))
        if np.isfinite(opt.baseline):
            handles.append(ax.axhline(_q(opt.baseline, kind, units), c="0.5", ls="--",
                                      label="no AOT"))
        handles.append(ax.plot(best_x, _q(opt.best["objective"], kind, units), "r*", ms=14,
                               label="best")[0])
        ax.set_xlabel(f"AOT distance from bit [{lab_l}]")
        ax.set_ylabel(f"{name} [{lab_o}]")
    style.grid(ax)
    style.legend_outside(fig, handles)
    fig.suptitle(title or f"AOT placement: {'maximise' if opt.sense == 'max' else 'minimise'}"
                          f" the {name}")
    return fig


__all__ = [
    "BUCKLING_STYLES",
    "FIELD_STYLE",
    "LIMIT_STYLE",
    "MODE_COLORS",
    "OPERATION_COLOURS",
    "STATE_COLORS",
    "aot_friction",
    "aot_models",
    "aot_style",
    "broomstick",
    "broomstick_aot_text",
    "dynamic_envelope",
    "dynamic_tension",
    "envelope_straight",
    "field_broomstick",
    "field_log",
    "field_residuals",
    "fig11",
    "fig12b",
    "fig13",
    "friction_styles",
    "limit_lines",
    "limit_vs_depth",
    "mode_label",
    "model_accuracy",
    "operation_colour",
    "operations",
    "optimize",
    "profiles",
    "refresh_legend",
    "save",
    "tint",
    "trajectory",
    "weight_transfer",
]
