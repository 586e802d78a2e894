"""Generated realistic wells for the limits and warnings tests (builders, and a check that
the family is what it says: laterals whose slide WOB is limited by friction).

``lateral(...)`` writes a case: vertical to the kick-off, a build to 90°, a lateral to the
total MD; casing to below the landing point; a BHA with a full-gauge bit, a near-bit
stabiliser (full gauge), a motor, collars or HWDP, an agitator (AOT) some distance from the
bit, drill pipe to surface.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import aotdrag

#: (hole in, casing ID in, DP OD in, DP ID in, tool joint OD in, DP lb/ft, collar OD in)
SIZES = {"8.5": (8.5, 8.835, 5.0, 4.276, 6.625, 21.9, 6.75),
         "6.125": (6.125, 6.276, 4.0, 3.34, 5.25, 15.7, 4.75)}


def lateral_text(total_md=6500.0, kop=1500.0, build=3.0, hole="8.5", mu_open=0.30,
                 mu_cased=0.20, aot_from_bit=300.0, aot_active=True, wob_klbf=20.0,
                 mode="slide", limits="", force_klbf=20.0, freq=16.0, model="soft",
                 element=1.0, name=None, aot_model="averaged"):
    """YAML text of one lateral (see the module docstring); lengths m, build deg/30 m.
    ``aot_model``: the paper's model by default, cheap enough for the root finders and
    sweeps these tests drive over dozens of runs (the default frequency-domain model is
    driven by them in tests/test_limits.py::test_max_wob_with_the_default_aot_model)."""
    h, cas, dp, dpi, tj, ppf, dc = SIZES[hole]
    land = kop + 90.0 / build * 30.0
    shoe = min(land + 100.0, total_md - 200.0)
    below = aot_from_bit - 0.3 - 1.5 - 8.0 - 27.0 - 2.0
    assert below > 0
    rpm = "rpm: 60" if mode == "drill_rotating" else ""
    return f"""
name: {name or f'lateral {total_md:.0f} m, {hole} in hole'}
trajectory:
  generator: {{kind: build_lateral, kop: {kop} m, build_rate: {build} deg/30m,
              lateral_inclination: 90 deg, total_md: {total_md} m, step: 30 m}}
wellbore:
  - {{kind: cased, bottom: {shoe} m, inner_diameter: {cas} in, friction: {mu_cased}}}
  - {{kind: open, bottom: {total_md} m, diameter: {h} in, friction: {mu_open}}}
fluid: {{density: 1.2 sg}}
string:
  - {{name: bit, length: 0.3 m, od: {h} in, id: 0 in, linear_mass: 120 kg/m}}
  - {{name: NB stab, length: 1.5 m, od: {h} in, id: 2.5 in, linear_mass: 150 kg/m}}
  - {{name: motor, length: 8 m, od: {dc} in, id: 2.5 in, linear_mass: 140 kg/m}}
  - {{name: collars, length: 27 m, od: {dc} in, id: 2.5 in, linear_mass: 140 kg/m}}
  - {{name: DP below, length: {below} m, od: {dp} in, id: {dpi} in, tool_joint_od: {tj} in,
     nominal_weight: {ppf} lb/ft}}
  - {{name: agitator, length: 4 m, od: {dc} in, id: 2.25 in, linear_mass: 140 kg/m,
     aot: {{force: {force_klbf} klbf, frequency: {freq} Hz, active: {str(aot_active).lower()}}}}}
  - {{name: DP, length: to surface, od: {dp} in, id: {dpi} in, tool_joint_od: {tj} in,
     nominal_weight: {ppf} lb/ft}}
operation: {{mode: {mode}, bit_depth: {total_md} m, wob: {wob_klbf} klbf, rop: 20 ft/h, {rpm}}}
model: {{string: {model}, element_length: {element} m}}
aot_model: {aot_model}
{limits}
"""


def lateral(**kw):
    return aotdrag.load_case(lateral_text(**kw))


def family(n=None):
    """A family of laterals: lengths, kick-offs, builds, hole sizes, frictions, AOT
    positions (keyword dicts for :func:`lateral`)."""
    out = []
    for total, kop, build, hole, mu, pos in itertools.product(
            (4500.0, 6500.0), (900.0, 1800.0), (2.5, 4.0), ("8.5", "6.125"), (0.25, 0.35),
            (150.0, 600.0)):
        out.append({"total_md": total, "kop": kop, "build": build, "hole": hole,
                    "mu_open": mu, "aot_from_bit": pos})
    rng = np.random.default_rng(13)
    if n is not None and n < len(out):
        out = [out[k] for k in sorted(rng.choice(len(out), n, replace=False))]
    return out


@pytest.mark.parametrize("kw", family(4))
def test_family_is_a_friction_limited_lateral(kw):
    """The generated wells are laterals: the bit is at 90°, the buoyed string weight is
    carried partly by the wall, and the hookload falls as the WOB rises (slack-off)."""
    c = lateral(**kw, aot_active=False)
    r0 = aotdrag.run(c.replace(operation={"wob": 0.0}))
    r1 = aotdrag.run(c.replace(operation={"wob": 50e3}))
    assert np.degrees(r0.mesh.inclination_e[-1]) == pytest.approx(90.0, abs=0.5)
    weight = float(np.sum(r0.mesh.weight * r0.mesh.h))
    assert r0.hookload < 0.9 * weight
    assert r1.hookload < r0.hookload - 30e3   # most of the 50 kN comes off the hook
