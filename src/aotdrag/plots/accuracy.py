"""The AOT models against the coupled dynamics, as a distribution: one box and one strip of
wells per model (:mod:`aotdrag.aot.models.accuracy`), the ±5 % band drawn; in the style of
:mod:`aotdrag.plots` (the case's own model strong, wells like the case as black-edged
markers)."""

from __future__ import annotations

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from . import style

#: |error| (%) below which the axis is linear (symlog): the ±5 % band stays readable
#: while the paper's model's misses of several hundred % still fit
LINEAR_PCT = 10.0


def model_accuracy(frame, own=None, like=None, tolerance=5.0, title=None):
    """Error of the hookload gain (% of the coupled dynamics' gain) of every well, per
    model: a box (quartiles, whiskers at 1.5 IQR) and the wells as jittered points, the
    ``±tolerance`` band shaded, the axis linear within ±:data:`LINEAR_PCT` % and
    logarithmic beyond.

    ``frame``: the accuracy table (:func:`aotdrag.aot.models.accuracy.load`); ``own``: the
    model of the case (its box drawn strong, its name marked); ``like``: a boolean mask of
    ``frame``'s rows (wells in every category of the case), drawn as black-edged markers.
    """
    models = list(dict.fromkeys(frame["model"]))
    fig, ((ax,),) = style.new_figure((max(6.0, 1.9 * len(models) + 2.5), 5.2))
    ax.axhspan(-tolerance, tolerance, color="0.88", zorder=0)
    ax.axhline(0.0, color="0.5", lw=0.8, zorder=1)
    rng = np.random.default_rng(0)        # the same jitter on every drawing
    err = frame["error_pct"].astype(float).to_numpy()
    like = np.zeros(len(frame), bool) if like is None else np.asarray(like, bool)
    colour = style.operation_colour("slide")
    n_like = 0
    for k, m in enumerate(models):
        sel = (frame["model"] == m).to_numpy() & np.isfinite(err)
        e = err[sel]
        strong = own is None or m == own
        c = colour if strong else style.tint(colour)
        if e.size:
            ax.boxplot([e], positions=[k], widths=0.5, showfliers=False,
                       medianprops={"color": "k", "lw": 1.6 if strong else 1.0},
                       boxprops={"color": c, "lw": 1.6 if strong else 1.0},
                       whiskerprops={"color": c}, capprops={"color": c})
        x = k + rng.uniform(-0.18, 0.18, e.size)
        lk = like[sel]
        ax.scatter(x[~lk], e[~lk], s=14, color=c, alpha=0.8, zorder=3, linewidths=0)
        if lk.any():
            ax.scatter(x[lk], e[lk], color=colour, **{**style.FIELD_STYLE, "s": 30})
            n_like = max(n_like, int(lk.sum()))
        within = int(np.sum(np.abs(e) <= tolerance))
        ax.annotate(f"{within}/{e.size}\nwithin {tolerance:g} %", (k, 1.0),
                    xycoords=("data", "axes fraction"), ha="center", va="bottom",
                    fontsize=8, fontweight="bold" if m == own else "normal")
    ax.set_yscale("symlog", linthresh=LINEAR_PCT)
    lo, hi = ax.get_ylim()
    ticks = [v for v in (-1000, -300, -100, -30, -10, -5, 0, 5, 10, 30, 100, 300, 1000)
             if lo <= v <= hi]
    ax.set_yticks(ticks, [f"{v:+g}" if v else "0" for v in ticks])
    ax.minorticks_off()
    ax.set_xticks(range(len(models)),
                  [f"{m}\n(this case)" if m == own else m for m in models])
    ax.set_xlim(-0.6, len(models) - 0.4)
    ax.set_ylabel("gain error against the coupled dynamics [% of its gain]")
    style.grid(ax)
    handles = [Patch(color="0.88", label=f"within ±{tolerance:g} %"),
               Line2D([], [], ls="", marker="o", ms=4, color=colour,
                      label="one well (jittered sideways)")]
    if n_like:
        handles.append(Line2D([], [], ls="", marker="o", ms=6, color=colour,
                              markeredgecolor="k", label="wells in every category of this case"))
    style.legend_outside(fig, handles)
    fig.suptitle(title or "AOT models against the coupled axial dynamics, every measured well")
    return fig
