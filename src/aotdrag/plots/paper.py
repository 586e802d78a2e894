"""The paper's case-study figures (Figs. 11, 12(b), 13) and the averaged-vs-dynamic
comparison, in the style of :mod:`aotdrag.plots` (reachable as ``plots.fig11`` ...).
"""

from __future__ import annotations

import numpy as np

from ..units import from_si
from . import style
from .style import _label, _q

# --- the paper's case study ------------------------------------------------------------------

def _switch(ax, switch_depth, units):
    sw = float(_q(switch_depth, "length", units))
    lo, hi = ax.get_xlim()
    if lo < sw < hi:
        ax.axvline(sw, c="k", ls="--", lw=0.8)
        ax.annotate("BHA #1 | BHA #2", (sw, 0.97), xycoords=("data", "axes fraction"),
                    ha="center", va="top", fontsize=8,
                    bbox={"fc": "w", "ec": "none", "alpha": 0.6, "pad": 1})


def fig11(f11, units="paper", title=None):
    """Fig. 11 (:func:`aotdrag.analysis.casestudy.fig11`): surface tension vs bit depth,
    sliding, with the AOT of BHA #2 off (light) and on (strong)."""
    fr = f11.frame
    fig, ((ax,),) = style.new_figure((10, 5))
    c = style.operation_colour("slide")
    x = _q(fr["bit_depth_m"], "length", units)
    ax.plot(x, _q(fr["hookload_no_aot_N"], "force", units), label="Sim. no AOT",
            **style.aot_style(c, False))
    ax.plot(x, _q(fr["hookload_aot_N"], "force", units), label="Sim. AOT", **style.aot_style(c, True))
    ax.set_xlim(float(np.min(x)), float(np.max(x)))
    _switch(ax, f11.switch_depth, units)
    ax.set_xlabel(f"bit depth (MD) [{_label('length', units)}]")
    ax.set_ylabel(f"surface tension (hookload) [{_label('force', units)}]")
    style.grid(ax)
    style.legend_outside(fig, ax.get_lines())
    fig.suptitle(title or "Fig. 11: surface tension vs bit depth, slide drilling, "
                          "AOT of BHA #2 off and on")
    return fig


def fig12b(f12, units="paper", title=None):
    """Fig. 12(b): the hookload band over friction factors, AOT off (light) and on."""
    fr = f12.frame
    fig, ((ax,),) = style.new_figure((10, 5))
    c = style.operation_colour("slide")
    wide = fr.pivot_table(index="bit_depth_m", columns="friction_factor",
                          values=["hookload_no_aot_N", "hookload_aot_N"])
    x = _q(wide.index.to_numpy(), "length", units)
    ffs = f12.friction_factors
    shown = (min(ffs), min(ffs, key=lambda f: abs(f - 1)), max(ffs))
    styles = style.friction_styles(shown)     # the band's edges and the middle, three styles
    handles = []
    for col, on, name in (("hookload_no_aot_N", False, "Sim. no AOT"),
                          ("hookload_aot_N", True, "Sim. AOT")):
        vals = _q(wide[col].to_numpy(), "force", units)
        st = style.aot_style(c, on)
        handles.append(ax.fill_between(x, vals.min(axis=1), vals.max(axis=1),
                                       color=st["color"], alpha=0.25, lw=0,
                                       label=f"{name}, friction × {min(ffs):g}–{max(ffs):g}"))
        cols = list(wide[col].columns)
        for ff in cols:
            if float(ff) in styles:
                h = ax.plot(x, vals[:, cols.index(ff)], ls=styles[float(ff)],
                            label=f"{name}, friction × {ff:g}",
                            **{**st, "lw": st["lw"] * 0.7})[0]
                handles.append(h)
    ax.set_xlim(float(np.min(x)), float(np.max(x)))
    _switch(ax, f12.switch_depth, units)
    ax.set_xlabel(f"bit depth (MD) [{_label('length', units)}]")
    ax.set_ylabel(f"surface tension (hookload) [{_label('force', units)}]")
    style.grid(ax)
    style.legend_outside(fig, handles)
    fig.suptitle(title or "Fig. 12(b): hookload band over friction factors, sliding, "
                          "AOT off and on")
    return fig


def fig13(f13, units="paper", title=None):
    """Fig. 13: tension along the string per excitation force (colour, light to strong with
    the force; 0 = no AOT) at two ROPs (solid, dashed)."""
    import matplotlib as mpl
    fr = f13.frame
    fig, ((ax,),) = style.new_figure((10, 6))
    cmap = mpl.colormaps["plasma"]
    n = len(f13.forces)
    colours = [cmap(0.05 + 0.8 * k / max(n - 1, 1)) for k in range(n)]
    styles = ["-", "--", ":", "-."]
    vunits = "field" if units == "paper" else units
    for j, rop in enumerate(f13.rops):
        for i, f in enumerate(f13.forces):
            g = fr[(fr["force_N"] == float(f)) & (fr["rop_m_per_s"] == float(rop))]
            fv, flab = from_si(f, "force", units)
            rv, rlab = from_si(rop, "velocity", vunits)
            ax.plot(_q(g["md_m"], "length", units), _q(g["tension_N"], "force", units),
                    ls=styles[j % len(styles)], c=colours[i], lw=1.4 if f > 0 else 1.0,
                    label=f"F = {float(fv):g} {flab}, ROP {float(rv):g} {rlab}")
    ax.axhline(0, c="k", lw=0.5)
    ax.set_xlim(float(_q(fr["md_m"].min(), "length", units)),
                float(_q(fr["md_m"].max(), "length", units)))
    ax.set_xlabel(f"MD [{_label('length', units)}]")
    ax.set_ylabel(f"effective tension [{_label('force', units)}]")
    style.grid(ax)
    style.legend_outside(fig, [h for h in ax.get_lines() if h.get_label().startswith("F =")],
                    ncol=len(f13.rops))   # a column per ROP
    depth = float(_q(f13.bit_depth, "length", units))
    fig.suptitle(title or f"Fig. 13: tension along the string, sliding, bit at {depth:,.0f} "
                          f"{_label('length', units)}, AOT force 0 (no AOT) to "
                          f"{float(from_si(max(f13.forces), 'force', units)[0]):g} "
                          f"{_label('force', units)}")
    return fig


# --- dynamic comparison ----------------------------------------------------------------------

def model_name(case) -> str:
    """The case's AOT model as figures label it: ``averaged model (Eq. 5-11)``,
    ``harmonic model (frequency domain)``, ``wicks model`` ..."""
    kind = getattr(case, "aot_model", "averaged")
    return {"averaged": "averaged model (Eq. 5-11)",
            "harmonic": "harmonic model (frequency domain)",
            "hybrid": "hybrid model (frequency or time domain)"}.get(kind, f"{kind} model")


def dynamic_tension(comparison, units="si", title=None):
    """Tension along the string from :func:`aotdrag.analysis.validation.compare_depth`:
    without AOT (light), the case's AOT model (strong), the dynamics (red)."""
    from ..analysis.validation import tension_profiles
    f = tension_profiles(comparison)
    md = _q(f["md_m"].to_numpy(), "length", units)
    c = style.operation_colour(comparison.case.operation.mode)
    fig, ((ax,),) = style.new_figure((9.5, 6.5))
    for col, label, line in (
            ("tension_static_N", "no AOT", style.aot_style(c, False)),
            ("tension_averaged_N", model_name(comparison.case), style.aot_style(c, True)),
            ("tension_dynamic_N", "static + mean dynamic change (f_n frozen)",
             {"c": "tab:red", "lw": 1.2}),
            ("tension_dynamic_tnd_N", "T&D with the dynamic mean friction",
             {"c": "tab:red", "lw": 1.0, "ls": "--"}),
            ("tension_dynamic_coupled_N", "same, f_n coupled to the mean tension",
             {"c": "k", "lw": 1.0, "ls": ":"})):
        if col == "tension_dynamic_coupled_N" and comparison.dynamic_coupled is None:
            continue
        ax.plot(_q(f[col].to_numpy(), "force", units), md, label=label, **line)
    for a in comparison.dynamic.tools:
        ax.axhline(_q(a.md_m, "length", units), c="tab:orange", lw=0.7, ls=":")
    ax.axvline(0, c="k", lw=0.5)
    ax.invert_yaxis()
    lab_f = _label("force", units)
    ax.set_xlabel(f"effective tension [{lab_f}]")
    ax.set_ylabel(f"MD [{_label('length', units)}]")
    style.grid(ax)
    style.legend_outside(fig, [h for h in ax.get_lines() if not h.get_label().startswith("_")])
    r = comparison.row
    kind = comparison.case.aot_model
    fig.suptitle(title or f"{comparison.case.name}: tension, {kind} model vs axial dynamics,\n"
                 f"bit at {_q(comparison.bit_depth, 'length', units):,.0f} "
                 f"{_label('length', units)}; hookload gain {kind} "
                 f"{_q(r['gain_averaged_N'], 'force', units):,.1f}, dynamic "
                 f"{_q(r['gain_dynamic_N'], 'force', units):,.1f} {lab_f}", fontsize=10)
    return fig


def dynamic_envelope(comparison, units="si", title=None):
    """Dynamic displacement envelope against U(x) of Eq. 6, and the time-averaged friction
    coefficient of the dynamics against μ̄(x) of Eq. 5."""
    avg, dyn = comparison.averaged, comparison.dynamic
    c = style.operation_colour(comparison.case.operation.mode)
    fig, ((a0,), (a1,)) = style.new_figure((11, 7.5), nrows=2, sharex=True)
    md = _q(dyn.md, "length", units)
    a0.plot(md, dyn.envelope * 1e3, c="tab:red", lw=0.8, label="dynamic envelope")
    u = avg.with_aot.extra.get("U")
    if u is not None:
        a0.plot(_q(avg.base.md_e, "length", units), np.asarray(u) * 1e3,
                label=f"U(x), {model_name(comparison.case)}", **style.aot_style(c, True))
    for a in dyn.tools:
        a0.axvline(_q(a.md_m, "length", units), c="tab:orange", lw=0.7, ls=":")
    a0.set_ylabel("displacement amplitude [mm]")
    md_e = _q(avg.base.md_e, "length", units)
    a1.plot(md_e, np.abs(avg.base.mu_axial), label="μ without AOT", **style.aot_style("k", False))
    a1.plot(md_e, np.abs(avg.with_aot.mu_axial), label=f"μ̄, {model_name(comparison.case)}",
            **style.aot_style(c, True))
    a1.plot(_q(dyn.md_e, "length", units), dyn.mu_effective, c="tab:red", lw=0.4, alpha=0.6,
            label="time-averaged μ, dynamics")
    if dyn.tools:
        # running mean over half a wavelength (the standing-wave pattern of the local mean)
        speed = float(np.median(np.sqrt(avg.mesh.ea / avg.mesh.mass)))
        half = speed / (2 * dyn.tools[0].frequency_Hz)
        k = max(1, round(half / float(np.median(dyn.h))))
        if 1 < k < len(dyn.h):
            sm = np.convolve(dyn.mu_effective, np.ones(k) / k, mode="same")
            a1.plot(_q(dyn.md_e, "length", units)[k:-k], sm[k:-k], c="darkred", lw=1.3,
                    label="dynamics, running mean over λ/2")
    a1.set_xlabel(f"MD [{_label('length', units)}]")
    a1.set_ylabel("axial friction coefficient [-]")
    a1.set_xlim(float(md[0]), float(md[-1]))
    for a in (a0, a1):
        style.grid(a)
    style.legend_outside(fig, a0.get_lines()[:2] + a1.get_lines())
    fig.suptitle(title or f"{comparison.case.name}: displacement amplitude and friction,\n"
                 f"{comparison.case.aot_model} model vs axial dynamics, bit at "
                 f"{_q(comparison.bit_depth, 'length', units):,.0f} {_label('length', units)}")
    return fig


def envelope_straight(runs, units="si", title=None):
    """Per AOT, the dynamic envelope of its straight equivalent (the paper's parametric
    setting) against U(x) of Eq. 6 with L and u_max of Eq. 11; ``runs`` is a list of
    (ToolResult, straight-string dynamic result)."""
    from ..aot import displacement_profile
    fig, axes = style.new_figure((10, 3.6 * len(runs)), nrows=len(runs))
    for ax, (a, r) in zip(axes[:, 0], runs):
        x = _q(r.x, "length", units)
        ax.plot(x, r.envelope * 1e3, c="tab:red", lw=1, label="dynamic envelope")
        ax.plot(x, np.asarray(displacement_profile(r.x, a.u_max_m, a.length_m)) * 1e3,
                c="tab:blue", lw=1.6, label="U(x), Eq. 6 with L, u_max of Eq. 11")
        ax.set_xlabel(f"x from the tool [{_label('length', units)}]")
        ax.set_ylabel("U [mm]")
        ax.set_xlim(float(x.min()), float(x.max()))
        ax.set_title(f"{a.name}: straight equivalent", fontsize=10)
        style.grid(ax)
    style.legend_outside(fig, axes[0, 0].get_lines())
    fig.suptitle(title or "Displacement envelope of the straight equivalent vs Eq. 6")
    return fig
