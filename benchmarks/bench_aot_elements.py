"""The AOT's mu_bar per element: mid-point (model.py today) against the element integral
(:func:`aotdrag.aot.mu_bar_elements`): mesh convergence of the hookload with the AOT at 5,
2, 1, 0.5 m elements against 0.25 m, and the cost of one evaluation, side by side.

    .venv/bin/python benchmarks/bench_aot_elements.py [--quick]

Both rules use the zones (L, u_max) of ``model.run``; only mu_bar per element differs.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
import time
from importlib.resources import files
from pathlib import Path

import numpy as np

import aotdrag
from aotdrag import aot, model

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from well_family import family  # noqa: E402

LENGTHS = (5.0, 2.0, 1.0, 0.5)
REFERENCE = 0.25


def inputs(case, bit_depth=None):
    res = model.run(case, bit_depth=bit_depth)
    mesh = res.mesh
    op = dataclasses.replace(case.operation, bit_depth=float(mesh.bit_depth))
    zones = [aot.ToolZone(a.md_m, a.length_m, a.u_max_m, 2 * math.pi * a.frequency_Hz)
             for a in res.aot if a.active]
    mu0, _ = model.base_friction(mesh, op)
    return res, mesh, op, zones, mu0


def mu_old(mesh, op, zones, mu0):
    """model._zone_friction's non-rotating branch (mid-points)."""
    mu = np.asarray(aot.mu_bar_profile(mesh.md_e, op.axial_speed, mesh.mu_s, mesh.mu_d,
                                       mesh.v0, zones), float)
    if op.axial_speed == 0:
        mu = np.where(np.asarray(aot.velocity_amplitude(mesh.md_e, zones)) > 0, mu, mu0)
    return mu


def mu_new(mesh, op, zones, mu0, points=None):
    return aot.mu_bar_elements(mesh.md, op.axial_speed, mesh.mu_s, mesh.mu_d, mesh.v0,
                               zones, outside=mu0,
                               points=aot.elements.POINTS if points is None else points)


def mu_new1(mesh, op, zones, mu0):
    return mu_new(mesh, op, zones, mu0, 1)


def mu_new2(mesh, op, zones, mu0):
    return mu_new(mesh, op, zones, mu0, 2)


RULES = (mu_old, mu_new1, mu_new2)


def gains(case, rules=RULES):
    res, mesh, op, zones, mu0 = inputs(case)
    h0 = res.base.hookload
    return [model.static_tnd(case, mesh, op, mu_axial=f(mesh, op, zones, mu0)).hookload - h0
            for f in rules]


def cases():
    out = []
    fam = family()
    for k in (2, 3, 6):
        c = aotdrag.load_case(fam[k][1])
        out += [(fam[k][0], c), (fam[k][0] + ", at rest", c.replace(operation={"rop": 0.0}))]
    cs = aotdrag.load_case(files("aotdrag") / "examples" / "case-study.yaml")
    out += [("case study", cs), ("case study, at rest", cs.replace(operation={"rop": 0.0}))]
    return out


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args(argv)
    print("hookload gain error against the element integral (2 points) at 0.25 m, N: "
          "mid-point (model.py today) | element integral 1 point | 2 points per piece")
    print(f"{'case':36s} {'gain':>8s} " + " ".join(f"{h:>21g} m" for h in LENGTHS))
    worst = np.zeros((len(LENGTHS), len(RULES)))
    for name, case in cases()[: 2 if args.quick else None]:
        ref = gains(case.replace(element_length=REFERENCE))[-1]
        cells = []
        for i, h in enumerate(LENGTHS):
            err = np.array(gains(case.replace(element_length=h))) - ref
            worst[i] = np.maximum(worst[i], np.abs(err))
            cells.append("|".join(f"{e:+7.2f}" for e in err))
        print(f"{name[:36]:36s} {ref:8.0f} " + " ".join(f"{c:>23s}" for c in cells))
    print(f"{'largest |error|':36s} {'':8s} " + " ".join(
        f"{'|'.join(f'{e:7.2f}' for e in w):>23s}" for w in worst))
    # cost of one evaluation, side by side (2 m elements, the case study at rest and moving)
    for name, case in cases()[-2:]:
        res, mesh, op, zones, mu0 = inputs(case.replace(element_length=2.0))
        t = {}
        for f in RULES:
            f(mesh, op, zones, mu0)
            best = math.inf
            for _ in range(5 if args.quick else 20):
                t0 = time.perf_counter()
                f(mesh, op, zones, mu0)
                best = min(best, time.perf_counter() - t0)
            t[f.__name__] = best
        print(f"{name}: {mesh.n} elements, mid-point {1e3 * t['mu_old']:.2f} ms, element "
              f"integral 1 point {1e3 * t['mu_new1']:.2f} ms (ratio "
              f"{t['mu_new1'] / t['mu_old']:.2f}), 2 points {1e3 * t['mu_new2']:.2f} ms "
              f"(ratio {t['mu_new2'] / t['mu_old']:.2f})")


if __name__ == "__main__":
    main()
