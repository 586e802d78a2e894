"""Damping beyond friction (issue 20): how the AOT gain, the model-vs-dynamics agreement and
the optimum tool position move with the mud's viscous damping, tool-joint contact in the
vertical and the hook's compliance.

Cases: the 6.5 km lateral of ``tests/test_limits_wells.py::lateral_text`` (8 1/2 in hole,
the default AOT model) with the agitator at 138 m MD (in the vertical) and 300 m above the
bit; the family of ``tests/well_family.py``; a few wells of ``tests/well_family_wide.py``.
Settings: ``off`` (friction only, today's model), each term alone (``mud``: 1 cP water-like
without rheology, as the cases have none; ``joints``: 200 N per joint; ``hook``: (D2)
stiffness, 25 t block) and ``all`` (``damping: recommended``). Per case and setting:
:func:`aotdrag.analysis.validation.compare_depth` (the case's AOT model and the coupled
dynamics, no extra coupling pass): gain of the model and of the dynamics, the dynamic zone
and whether it reaches the string's ends. ``--optimize``: :func:`optimize_position`
(objective ``hookload``, the optimiser as is) on the 6.5 km lateral at WOB 5 klbf, off and
all, with its default constraints (150-1,200 m above the bit, inclination >= 30 deg) and
with none, no limit making a candidate infeasible (the objective alone): the best
position and the warning.

    .venv/bin/python benchmarks/bench_damping.py --family 22 --wide 4 --optimize \
        --out /tmp/bench_damping.json

``--hybrid`` adds the ``hybrid`` model's coupled gain on the same case and damping, with
``time_domain: auto`` and ``always`` (and the time-domain pass's work per window);
``--coupled N`` runs the dynamics' coupling N more passes (``gain_dynamic_coupled_N``, the
reference the hybrid is measured against); ``--multi 0,4`` adds wells of the multi-tool
family of ``tests/well_family_wide.py``:

    .venv/bin/python benchmarks/bench_damping.py --family 0 --hybrid --coupled 3
    .venv/bin/python benchmarks/bench_damping.py --no-lateral --family 0 --wide 12 \
        --wide-only 2,3,5,10,11 --multi 0,4 --family-settings off,all --hybrid --coupled 3

Results are appended to ``--out`` as they come (JSON lines), so an interrupted run keeps
what it measured. Numbers in docs/aot-models.md ("Damping beyond friction") and
benchmarks/README.md.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import aotdrag
from aotdrag.dynamics.damping import RECOMMENDED_JOINT_FORCE, Damping

SETTINGS = ("off", "mud", "joints", "hook", "all")


def damping_of(setting, case):
    base = {"rheology": case.mud, "fluid_density": case.fluid_density}
    return {"off": None,
            "mud": Damping(mud=True, **base),
            "joints": Damping(joint_force=RECOMMENDED_JOINT_FORCE, **base),
            "hook": Damping(hook=True, **base),
            "all": Damping(mud=True, joint_force=RECOMMENDED_JOINT_FORCE, hook=True,
                           **base)}[setting]


def with_damping(case, damping):
    opts = {k: v for k, v in (case.aot_options or {}).items() if k != "damping"}
    if damping is not None:
        opts["damping"] = damping
    return case.replace(aot_options=opts)


def cases(n_family, n_wide, multi=()):
    from test_limits_wells import lateral_text
    out = [("lateral-6.5km tool 138 m MD (vertical)",
            lateral_text(aot_model="harmonic", aot_from_bit=6500.0 - 138.0, wob_klbf=5.0)),
           ("lateral-6.5km tool 300 m above bit",
            lateral_text(aot_model="harmonic", wob_klbf=5.0))]
    if n_family:
        from well_family import family
        out += family()[:n_family]
    if n_wide:
        from well_family_wide import wide_family
        out += [(n, t) for n, t, _ in wide_family()[:n_wide]]
    if multi:
        from well_family_wide import multitool_family
        fam = multitool_family(max(multi) + 1)
        out += [(fam[k][0], fam[k][1]) for k in multi]
    return out


def compare(case, coupled=0, hybrid=False):
    from aotdrag.analysis.validation import compare_depth
    t0 = time.perf_counter()
    cmp = compare_depth(case, coupled_iterations=coupled)
    row, dyn = cmp.row, cmp.dynamic
    out = {"tool_work_J": dyn.excitation_work, "friction_work_J": dyn.friction_work,
           "viscous_work_J": dyn.viscous_work, "gain_model_N": row.gain_averaged_N,
           "gain_dynamic_N": row.gain_dynamic_N,
           "gain_dynamic_tnd_N": row.gain_dynamic_tnd_N, "diff_pct": row.diff_pct,
           "gain_dynamic_coupled_N": row.gain_dynamic_coupled_N,
           "coupled_iterations": int(row.coupled_iterations),
           "L_model_m": row.L_analytic_m, "L_dynamic_m": row.L_dynamic_m,
           "zone_at_boundary": row.zone_at_boundary, "converged": bool(row.converged),
           "periods": int(row.periods), "seconds": time.perf_counter() - t0}
    if hybrid:
        out |= hybrid_columns(case)
    return out


def hybrid_columns(case):
    """The ``hybrid`` model on the same case and damping: its coupled gain with
    ``time_domain: auto`` (and whether that solved in time, and why, from one pass at the
    T&D's contact force) and with ``time_domain: always``, and the time-domain pass's work
    per window (tool, friction, viscous)."""
    import warnings

    from aotdrag import model
    from aotdrag.aot import models as aot_models
    from aotdrag.aot.models import hybrid
    out = {}
    for mode in ("auto", "always"):
        c = case.replace(aot_model="hybrid",
                         aot_options={**(case.aot_options or {}), "time_domain": mode})
        t0 = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            r = model.run(c)
            mesh, op = r.mesh, c.operation
            ctx = aot_models.context("hybrid", mesh, op, r.base.contact_force,
                                     [a for a in mesh.aots if a.active], c.aot_options)
            d = hybrid.friction(ctx).diagnostics
        key = "hybrid" if mode == "auto" else "hybrid_td"
        out |= {f"gain_{key}_N": r.with_aot.hookload - r.base.hookload,
                f"{key}_time_domain": bool(d["time_domain"]),
                f"{key}_reasons": list(d.get("reasons", ())),
                f"{key}_seconds": time.perf_counter() - t0}
        if d["time_domain"]:
            out[f"{key}_work_J"] = list(d["td_work_J"])
            out[f"{key}_top"] = d["td_top"]
    return out


def optimum(case, free, positions=None):
    from aotdrag.analysis.optimize import optimize_position
    from aotdrag.analysis.placement import Constraints
    t0 = time.perf_counter()
    cons = Constraints(min_above_bit=None, max_above_bit=None, min_inclination=None) \
        if free else None
    opt = optimize_position(case, positions=positions, objective="hookload", constraints=cons,
                            limits=())
    b = opt.best or {}
    return {"constraints": "none" if free else "default", "best_position_m":
            b.get("position_m"), "best_md_m": b.get("md_m"),
            "best_hookload_N": b.get("hookload_N"), "as_given_N": opt.as_given,
            "without_aot_N": opt.baseline, "warnings": [w["code"] for w in opt.warnings],
            "why": opt.why, "seconds": time.perf_counter() - t0}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--family", type=int, default=4)
    ap.add_argument("--wide", type=int, default=0)
    ap.add_argument("--settings", default=",".join(SETTINGS))
    ap.add_argument("--family-settings", default="off,all",
                    help="settings run on the family wells (the lateral gets --settings)")
    ap.add_argument("--optimize", action="store_true")
    ap.add_argument("--no-lateral", action="store_true", help="skip the two lateral cases")
    ap.add_argument("--out", default="/tmp/bench_damping.jsonl")
    ap.add_argument("--hybrid", action="store_true",
                    help="add the hybrid model's columns (time_domain auto and always)")
    ap.add_argument("--coupled", type=int, default=0,
                    help="extra coupling passes of the dynamics (gain_dynamic_coupled_N)")
    ap.add_argument("--wide-only", default=None,
                    help="comma-separated indices of the wide family to run (with --wide)")
    ap.add_argument("--multi", default="",
                    help="comma-separated indices of tests/well_family_wide.py's multi-tool "
                         "family to run after the others")
    a = ap.parse_args(argv)
    multi = tuple(int(i) for i in a.multi.split(",") if i.strip())
    out = Path(a.out)
    only = None if a.wide_only is None else {int(i) for i in a.wide_only.split(",")}
    for k, (name, text) in enumerate(cases(a.family, a.wide, multi)):
        if a.no_lateral and k < 2:
            continue
        if only is not None and 2 + a.family <= k < 2 + a.family + a.wide \
                and k - 2 - a.family not in only:
            continue
        case = aotdrag.load_case(text)
        settings = a.settings if k < 2 else a.family_settings
        for s in settings.split(","):
            rec = {"case": name, "setting": s, "model": case.aot_model,
                   **compare(with_damping(case, damping_of(s, case)), a.coupled, a.hybrid)}
            print(json.dumps(rec), flush=True)
            with out.open("a") as f:
                f.write(json.dumps(rec) + "\n")
    if a.optimize:
        from test_limits_wells import lateral_text
        case = aotdrag.load_case(lateral_text(aot_model="harmonic", wob_klbf=5.0))
        for free in (False, True):
            for s in ("off", "all"):
                rec = {"optimize": "6.5 km lateral, objective hookload", "setting": s,
                       **optimum(with_damping(case, damping_of(s, case)), free)}
                print(json.dumps(rec), flush=True)
                with out.open("a") as f:
                    f.write(json.dumps(rec) + "\n")
        # the placement (138 m MD, in the vertical) as the only candidate
        for s in ("off", "all"):
            rec = {"optimize": "6.5 km lateral, the tool at 138 m MD only", "setting": s,
                   **optimum(with_damping(case, damping_of(s, case)), True, [6362.0])}
            print(json.dumps(rec), flush=True)
            with out.open("a") as f:
                f.write(json.dumps(rec) + "\n")


def summary(path):
    """Per case and setting: the model's gain, the dynamics' (the T&D with their
    mu_effective, as the model's T&D, and their direct mean hookload change), the shift
    from ``off`` and the model-dynamics gap."""
    rows = [json.loads(x) for x in Path(path).read_text().splitlines() if x.strip()]
    by = {}
    for r in rows:
        if "case" in r:
            by.setdefault(r["case"], {})[r["setting"]] = r
    for name, d in by.items():
        off = d.get("off")
        for s, r in d.items():
            def shift(key, r=r, off=off):
                return 100 * (r[key] / off[key] - 1) if off and off[key] else math.nan
            gap = 100 * (r["gain_model_N"] / r["gain_dynamic_tnd_N"] - 1)
            print(f"{name[:40]:40s} {s:6s} model {r['gain_model_N'] / 1e3:7.1f} kN "
                  f"({shift('gain_model_N'):+5.1f} %)  dyn {r['gain_dynamic_tnd_N'] / 1e3:7.1f}"
                  f" kN ({shift('gain_dynamic_tnd_N'):+5.1f} %)  direct "
                  f"{r['gain_dynamic_N'] / 1e3:7.1f} kN ({shift('gain_dynamic_N'):+5.1f} %)  "
                  f"gap {gap:+5.1f} %  L {r['L_dynamic_m']:5.0f} m {r['zone_at_boundary']}")
    hybrid_summary(by)
    for r in rows:
        if "optimize" in r:
            print(r)


def hybrid_summary(by):
    """Rows run with ``--hybrid --coupled N``: the gains (kN) of the coupled dynamics,
    the harmonic model (the case's), the hybrid (auto; ``*`` when it solved in time) and
    the hybrid's time domain (always), each with its gap to the dynamics with the same
    damping, and the time-domain pass's energy residual (tool + friction + viscous work,
    % of the tool's)."""
    for name, d in by.items():
        for s, r in d.items():
            if "gain_hybrid_td_N" not in r or not r.get("coupled_iterations"):
                continue
            ref = r["gain_dynamic_coupled_N"]

            def cell(key, r=r, ref=ref):
                return f"{r[key] / 1e3:7.1f} ({100 * (r[key] / ref - 1):+5.1f} %)"
            w = r.get("hybrid_td_work_J") or [math.nan] * 3
            print(f"{name[:40]:40s} {s:6s} dyn {ref / 1e3:7.1f}  harmonic "
                  f"{cell('gain_model_N')}  hybrid{'*' if r['hybrid_time_domain'] else ' '} "
                  f"{cell('gain_hybrid_N')}  td {cell('gain_hybrid_td_N')}  "
                  f"residual {100 * sum(w) / w[0]:+.2f} %  top {r.get('hybrid_td_top')}")


if __name__ == "__main__":
    if len(sys.argv) > 2 and sys.argv[1] == "--summary":
        summary(sys.argv[2])
    else:
        main()
