"""A family of generated AOT wells (issue 11): the test bed of the AOT models' hookload gain.

Every well is a build-and-lateral (or tangent) slide-drilling case with one agitator: hole and
pipe sizes from three rigs, laterals 0.8-3.5 km (kick-off 0.8-2.5 km; locked-up draws replaced), the tool 30-1,000 m above the bit, forces
10-30 klbf, 12-22 Hz, ROP 10-80 ft/h, WOB 3-20 klbf, open-hole friction 0.15-0.35. Drawn
from a seeded generator, so the family is the same on every machine. ``family()`` returns
``[(name, yaml_text)]``; ``aotdrag.load_case`` reads the text. The benchmark
``benchmarks/bench_harmonic.py --family`` runs all of them against the coupled dynamics; the
tests take a cheap subset (:data:`CHEAP`).
"""

from __future__ import annotations

import functools

import numpy as np

#: hole (in), casing ID (in), pipe OD / ID / tool-joint OD (in), pipe mass (kg/m),
#: BHA collar OD / ID (in) and mass (kg/m), tool OD / ID (in) and mass (kg/m)
RIGS = {
    "8.5in": {"hole": 8.5, "casing_id": 8.835, "od": 5.0, "id": 4.276, "tj": 6.625, "mass": 35.0,
                  "dc_od": 6.5, "dc_id": 2.8125, "dc_mass": 137.0, "aot_od": 6.75, "aot_id": 2.5,
                  "aot_mass": 160.0},
    "6.75in": {"hole": 6.75, "casing_id": 6.875, "od": 4.0, "id": 3.0, "tj": 5.0, "mass": 30.26,
                   "dc_od": 4.75, "dc_id": 2.75, "dc_mass": 59.66, "aot_od": 4.875, "aot_id": 2.0,
                   "aot_mass": 78.62},
    "6.125in": {"hole": 6.125, "casing_id": 6.276, "od": 3.5, "id": 2.602, "tj": 4.75, "mass": 23.0,
                    "dc_od": 4.75, "dc_id": 2.25, "dc_mass": 65.0, "aot_od": 4.75, "aot_id": 2.0,
                    "aot_mass": 75.0},
}

#: indices of cheap wells (short strings) for the test suite
CHEAP = (0, 1)


def _well(k: int, rng) -> tuple[str, str]:
    rig_name = list(RIGS)[k % 3]
    r = RIGS[rig_name]
    kop = float(rng.uniform(800, 2500))
    tangent = k % 5 == 4
    inc = float(rng.uniform(55, 70)) if tangent else float(rng.uniform(86, 92))
    build = float(rng.uniform(2.0, 4.0))                 # deg / 30 m
    build_md = inc / build * 30.0
    lateral = float(rng.uniform(800, 3500)) if k not in CHEAP else float(rng.uniform(400, 700))
    if k in CHEAP:
        kop = float(rng.uniform(200, 400))
    total = kop + build_md + lateral
    casing = kop + 0.8 * build_md
    bit_depth = total - 5.0
    aot_up = float(rng.uniform(30, 1000)) if k not in CHEAP else float(rng.uniform(30, 300))
    aot_up = min(aot_up, 0.6 * bit_depth)
    force = float(rng.uniform(10, 30))
    freq = float(rng.uniform(12, 22))
    rop = float(rng.uniform(10, 80))
    wob = float(rng.uniform(3, 20))
    mu_open = float(rng.uniform(0.15, 0.35))
    mu_cased = float(rng.uniform(0.10, 0.25))
    bha = 30.0
    dp_below = max(aot_up - bha - 3.0, 1.0)
    name = f"family-{k:02d} {rig_name} {'tangent' if tangent else 'lateral'}"
    text = f"""name: {name}
trajectory:
  generator: {{kind: build_lateral, kop: {kop:.0f} m, build_rate: {build:.2f} deg/30m,
              lateral_inclination: {inc:.1f} deg, total_md: {total:.0f} m, step: 30 m}}
wellbore:
  - {{kind: cased, bottom: {casing:.0f} m, inner_diameter: {r['casing_id']} in, friction: {mu_cased:.3f}}}
  - {{kind: open, bottom: {total + 50:.0f} m, diameter: {r['hole']} in, friction: {mu_open:.3f}}}
fluid: {{density: 1.2 sg}}
string:
  - {{name: bit, length: 0.3 m, od: {r['hole']} in, id: 0 in, linear_mass: 100 kg/m}}
  - {{name: BHA, length: {bha} m, od: {r['dc_od']} in, id: {r['dc_id']} in, linear_mass: {r['dc_mass']} kg/m}}
  - {{name: DP below AOT, length: {dp_below:.1f} m, od: {r['od']} in, id: {r['id']} in,
     tool_joint_od: {r['tj']} in, linear_mass: {r['mass']} kg/m}}
  - {{name: AOT, length: 3.0 m, od: {r['aot_od']} in, id: {r['aot_id']} in, linear_mass: {r['aot_mass']} kg/m,
     aot: {{force: {force:.1f} klbf, frequency: {freq:.1f} Hz}}}}
  - {{name: DP, length: to surface, od: {r['od']} in, id: {r['id']} in, tool_joint_od: {r['tj']} in,
     linear_mass: {r['mass']} kg/m}}
operation: {{mode: slide, bit_depth: {bit_depth:.0f} m, wob: {wob:.1f} klbf, rop: {rop:.0f} ft/h}}
model: {{string: soft, element_length: 2 m}}
"""
    return name, text


def family(n: int = 22, seed: int = 11, min_hookload: float = 30e3) -> list[tuple[str, str]]:
    """``n`` generated wells ``[(name, yaml_text)]`` (seeded: the same on every machine).

    Candidates whose slide hookload without the AOT is below ``min_hookload`` (N: locked up
    or nearly so, where no hookload gain is defined) are replaced by the next draw. The
    filter solves every draw (about 2 s for the 22), so the list is made once per process."""
    return list(_family(n, seed, min_hookload))


@functools.cache
def _family(n, seed, min_hookload):
    import aotdrag
    from aotdrag import model
    rng = np.random.default_rng(seed)
    out, k = [], 0
    while len(out) < n:
        name, text = _well(k, rng)
        k += 1
        if model.run(aotdrag.load_case(text)).base.hookload >= min_hookload:
            out.append((name, text))
    return tuple(out)


def rotating_family(n: int = 6, seed: int = 21, min_hookload: float = 30e3
                    ) -> list[tuple[str, str]]:
    """``n`` rotating-drilling wells ``[(name, yaml_text)]``: the generator of
    :func:`family` (hole and pipe sizes, laterals, the tool 30-1,000 m above the bit,
    forces, frequencies, WOB, ROP; the first two short, :data:`CHEAP`) with the operation
    ``drill_rotating`` (rotate on bottom) at 40-160 rpm. Seeded; ``family()`` is unchanged
    (its cached references are keyed by its texts). The same hookload filter as
    :func:`family`, on the rotating case (made once per process, as :func:`family`)."""
    return list(_rotating_family(n, seed, min_hookload))


@functools.cache
def _rotating_family(n, seed, min_hookload):
    import aotdrag
    from aotdrag import model
    rng = np.random.default_rng(seed)
    out, k = [], 0
    while len(out) < n:
        name, text = _well(k, rng)
        rpm = float(rng.uniform(40, 160))
        k += 1
        text = text.replace("operation: {mode: slide,",
                            f"operation: {{mode: drill_rotating, rpm: {rpm:.0f},")
        name = name.replace("family-", "rotating-") + f" {rpm:.0f} rpm"
        text = text.replace("name: family-", "name: rotating-", 1)
        if model.run(aotdrag.load_case(text)).base.hookload >= min_hookload:
            out.append((name, text))
    return tuple(out)
