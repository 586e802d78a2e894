"""Axial dynamics on a case mesh (aotdrag.dynamics.simulate) and its comparison with the
averaged AOT model (aotdrag.analysis.validation)."""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
import typer
from typer.testing import CliRunner

import aotdrag
from aotdrag import model
from aotdrag.analysis.validation import averaged_vs_dynamic, compare_depth, tension_profiles
from aotdrag.cli.dynamic import dynamic
from aotdrag.drillstring import AotSpec
from aotdrag.dynamics import BarSolver, simulate, simulate_straight
from aotdrag.dynamics.string import axial_grid
from aotdrag.errors import InputError
from aotdrag.tnd.operations import Operation

EXAMPLES = Path(aotdrag.__file__).parent / "examples"
OD, ID, E, RHO, G = 0.12, 0.08, 210e9, 7850.0, 9.80665
AREA = math.pi / 4 * (OD ** 2 - ID ** 2)
F, OMEGA, MU, LENGTH = 10e3, 400.0, 0.3, 600.0   # wave regime: lambda_F / lambda = 5.3


def _straight_yaml(force=F, frequency=OMEGA / (2 * math.pi), extra_tool=None):
    """The straight string of simulate_straight as a case: horizontal, steel mass rho A
    (no tool joints), no fluid (f_n = rho g A), AOT (2 m) at mid-length; optionally a
    second AOT (force, frequency) 100 m above it."""
    m = RHO * AREA
    aot2 = ""
    if extra_tool is not None:
        f2, fr2 = extra_tool
        aot2 = (f"  - {{name: AOT2, length: 2 m, od: {OD}, id: {ID}, linear_mass: {m!r}, "
                f"aot: {{force: {f2}, frequency: {fr2!r} Hz}}}}\n"
                f"  - {{name: DP2, length: 98 m, od: {OD}, id: {ID}, linear_mass: {m!r}}}\n")
    return f"""
name: straight horizontal
trajectory:
  stations: {{units: [m, deg, deg], rows: [[0, 90, 0], [{LENGTH}, 90, 0]]}}
wellbore:
  - {{kind: open, bottom: {LENGTH} m, diameter: 0.16, friction: {MU}}}
fluid: {{density: 0}}
string:
  - {{name: DP1, length: {LENGTH / 2 - 1} m, od: {OD}, id: {ID}, linear_mass: {m!r}}}
  - {{name: AOT, length: 2 m, od: {OD}, id: {ID}, linear_mass: {m!r},
     aot: {{force: {force}, frequency: {frequency!r} Hz}}}}
  - {{name: DP1b, length: 98 m, od: {OD}, id: {ID}, linear_mass: {m!r}}}
{aot2}  - {{name: DP, length: to surface, od: {OD}, id: {ID}, linear_mass: {m!r}}}
operation: {{mode: slide, bit_depth: {LENGTH} m, wob: 0, rop: 0}}
model: {{element_length: 1 m}}
"""


def _straight_case(**kw):
    return aotdrag.load_case(_straight_yaml(**kw))


@pytest.fixture(scope="module")
def straight():
    case = _straight_case()
    mesh = model.mesh_of(case)
    base = model.static_tnd(case, mesh, case.operation)
    return case, mesh, base


@pytest.fixture(scope="module")
def case_study():
    return aotdrag.load_case(EXAMPLES / "case-study.yaml")


# ---- same physics as simulate_straight -------------------------------------------------

def test_straight_case_mesh_matches_simulate_straight(straight):
    case, mesh, base = straight
    assert base.contact_force == pytest.approx(RHO * G * AREA, rel=1e-12)
    ref = simulate_straight(LENGTH, OD, ID, 90.0, MU, MU, F, OMEGA, element_length=2.0)
    # Same reference friction as simulate_straight (mu(ROP = 0) = 0): identical problem on
    # an identical grid, so identical numbers up to round-off.
    same = simulate(mesh, base, case.operation, element_length=2.0, mu_reference=0.0)
    assert same.md[same.tools[0].node] == pytest.approx(LENGTH / 2)
    assert np.max(np.abs(same.envelope - ref.envelope)) <= 1e-9 * ref.u_max
    assert same.influence_length == pytest.approx(ref.influence_length, rel=1e-9)
    # Default: the static T&D's reference (impending slip at mu_s at rest).  It shifts the
    # mean (the friction inside the zone is removed: the hookload rises by about
    # mu f_n L) but not the vibration: L and u_max within a few %.
    dyn = simulate(mesh, base, case.operation, element_length=2.0)
    assert dyn.converged
    assert dyn.influence_length == pytest.approx(ref.influence_length, rel=0.03)
    assert dyn.u_max == pytest.approx(ref.u_max, rel=0.03)
    assert dyn.hookload_change == pytest.approx(MU * RHO * G * AREA * dyn.influence_length,
                                                rel=0.03)
    assert dyn.wob_change == 0.0


def test_grid_keeps_mass_compliance_and_friction(case_study):
    r = model.run(case_study)
    m = r.mesh
    g = axial_grid(m.md, m.h, m.ea, m.mass, r.base.contact_force, m.mu_s, m.mu_d, m.v0,
                   r.base.mu_axial, [a.md for a in m.aots], 7.0)
    assert g.h.min() > 0.3 and g.h.max() <= 7.0 + 1e-9     # 0.15 m bit lumped away
    assert np.sum(g.mass * g.h) == pytest.approx(np.sum(m.mass * m.h), rel=1e-12)
    assert np.sum(g.h / g.ea) == pytest.approx(np.sum(m.h / m.ea), rel=1e-12)
    fn = r.base.contact_force
    assert np.sum(g.mu_d * g.contact_force * g.h) == pytest.approx(
        np.sum(m.mu_d * fn * m.h), rel=1e-12)
    assert g.md[g.tool_nodes[0]] == pytest.approx(m.aots[0].md, abs=1e-9)


# ---- the averaged model against the dynamics on the case study -------------------------

def test_case_study_hookload_gain_dynamic_vs_averaged(case_study):
    """Bit at 5,000 m (coarse 8 m dynamic grid).  Tolerance 3 %: the averaged zone
    (2,622 m to the bit) and the dynamic friction-reduction zone both cover the whole
    lateral below the build section, so both remove nearly all of its friction; what is
    left differs by the partial reduction at the zone edges (~1 % of the gain) and by the
    coarse grid (8 m vs 1 m: 0.8 %)."""
    c = compare_depth(case_study, 5000.0, element_length=8.0, coupled_iterations=0)
    row = c.row
    assert c.dynamic.converged
    assert row["gain_averaged_N"] > 0.5 * c.averaged.aot[0].force_N
    assert row["gain_dynamic_N"] == pytest.approx(row["gain_averaged_N"], rel=0.03)
    assert row["gain_dynamic_tnd_N"] == pytest.approx(row["gain_averaged_N"], rel=0.03)
    # free bit = imposed WOB: the WOB is unchanged, the hookload takes the whole gain
    assert row["wob_dynamic_N"] == row["wob_static_N"] == pytest.approx(15e3 * 4.4482216,
                                                                         rel=1e-6)
    # mean equilibrium of the free nodes: sum of the mean relative friction = top change
    d = c.dynamic
    trib = np.zeros_like(d.md)
    trib[:-1] += d.h / 2
    trib[1:] += d.h / 2
    assert np.sum(d.mean_friction * trib) == pytest.approx(d.hookload_change, rel=1e-2)
    prof = tension_profiles(c)
    assert prof["tension_dynamic_N"].iloc[0] == pytest.approx(row["hookload_dynamic_N"])
    assert prof["tension_dynamic_N"].iloc[-1] == pytest.approx(-row["wob_static_N"])


def test_case_study_6000m_zone_cut_by_the_bit(case_study):
    """Bit at 6,000 m: a zone truncated at the bit (630 m below the tool) stops at 3,620 m,
    but the wave reflected by the free bit carries the vibration up to the build section.
    cut="truncate" under-predicts the gain of the coupled dynamics by > 15 % (22.7 % on the
    1 m grid); the default cut="balance" (the zone grows upward until its friction balances
    the tool) is within 5 % (0.3 % on the 1 m grid). The tolerance 5 % covers the 8 m grid
    of this test and the unsettled last 2e-4 per period of the dynamics."""
    c = compare_depth(case_study, 6000.0, element_length=8.0,
                      variants={"truncate": {"cut": "truncate"}})
    row = c.row
    assert row["coupled_iterations"] >= 1
    assert row["diff_truncate_coupled_pct"] < -15.0
    assert abs(row["diff_coupled_pct"]) < 5.0
    # the averaged_rule re-implementation with the default options is model.run itself
    from aotdrag.analysis.validation import averaged_rule
    tnd, _ = averaged_rule(case_study, 6000.0)
    assert tnd.hookload == pytest.approx(row["hookload_averaged_N"], rel=1e-12)


def test_averaged_vs_dynamic_frame(straight):
    case, _, _ = straight
    seen = []
    df = averaged_vs_dynamic(case, [LENGTH], element_length=4.0, coupled_iterations=0,
                             progress=lambda k, n: seen.append((k, n)))
    assert seen == [(1, 1)]
    for col in ("hookload_static_N", "hookload_averaged_N", "hookload_dynamic_N",
                "diff_N", "diff_pct", "wob_dynamic_N", "L_dynamic_m", "u_max_dynamic_m",
                "time_averaged_s", "time_dynamic_s", "time_ratio"):
        assert col in df.columns
    # times are reported, not asserted (speed lives in benchmarks/)
    assert df["time_ratio"].iloc[0] == pytest.approx(
        df["time_dynamic_s"].iloc[0] / df["time_averaged_s"].iloc[0])


# ---- zero force, several tools, boundary conditions ------------------------------------

def test_zero_force_aot_gives_exactly_zero_change(straight):
    case, mesh, base = straight
    tool = mesh.aots[0]
    zero = dataclasses.replace(tool, force=0.0)
    d = simulate(mesh, base, case.operation, tools=[zero], element_length=4.0)
    assert d.hookload_change == 0.0 and d.wob_change == 0.0
    assert np.all(d.mean_tension_change == 0.0) and np.all(d.envelope == 0.0)
    assert d.tools == [] and d.periods == 0
    # the same through the case: a zero-force AOT, T&D untouched
    case0 = _straight_case(force=0.0)
    m0 = model.mesh_of(case0)
    d0 = simulate(m0, model.static_tnd(case0, m0, case0.operation), case0.operation)
    assert d0.hookload_change == 0.0
    # a zero-force tool next to an excited one changes nothing at all
    one = simulate(mesh, base, case.operation, element_length=4.0)
    ghost = AotSpec("ghost", tool.component, tool.node + 100, float(mesh.md[tool.node + 100]),
                    0.0, 15.0, True)
    two = simulate(mesh, base, case.operation, tools=[tool, ghost], element_length=4.0)
    assert np.array_equal(one.envelope, two.envelope)
    assert two.hookload_change == one.hookload_change


def test_several_frequencies_kernel_matches_single(straight):
    case, mesh, base = straight
    tool = mesh.aots[0]
    half = dataclasses.replace(tool, force=tool.force / 2)
    ref = simulate(mesh, base, case.operation, tools=[half, half], element_length=4.0)
    # a phase of 2 pi on one tool forces the general kernel; same physics
    gen = simulate(mesh, base, case.operation, tools=[half, half], element_length=4.0,
                   phases=[0.0, 2 * math.pi])
    assert np.max(np.abs(gen.envelope - ref.envelope)) <= 1e-6 * ref.u_max
    assert gen.hookload_change == pytest.approx(ref.hookload_change, rel=1e-6)
    # a uniform phase is a time shift only: the single-frequency kernel, same regime
    shifted = simulate(mesh, base, case.operation, tools=[tool], element_length=4.0,
                       phases=[1.0])
    assert shifted.u_max == pytest.approx(ref.u_max, rel=0.02)


def test_two_tools_two_frequencies():
    f1, f2 = OMEGA / (2 * math.pi), 1.25 * OMEGA / (2 * math.pi)
    case = _straight_case(extra_tool=(F, f2))
    mesh = model.mesh_of(case)
    base = model.static_tnd(case, mesh, case.operation)
    d = simulate(mesh, base, case.operation, element_length=2.0)
    assert len(d.tools) == 2
    assert d.window == pytest.approx(4 / f1, rel=1e-9)       # common period of f and 1.25 f
    assert d.converged
    assert all(t.length_m > 0 and t.u_max_m > 0 for t in d.tools)
    assert d.tools[1].u_max_m < d.tools[0].u_max_m                # higher frequency, smaller u
    trib = np.zeros_like(d.md)
    trib[:-1] += d.h / 2
    trib[1:] += d.h / 2
    assert np.sum(d.mean_friction * trib) == pytest.approx(d.hookload_change, rel=1e-2)


def test_fixed_bit_moves_the_gain_to_the_bit(case_study):
    r = model.run(case_study, bit_depth=5000.0)
    op = dataclasses.replace(case_study.operation, bit_depth=5000.0)
    d = simulate(r.mesh, r.base, op, element_length=10.0, bottom="fixed")
    assert d.bottom == "fixed"
    assert d.wob_change == pytest.approx(-d.mean_tension_change[-1])
    trib = np.zeros_like(d.md)
    trib[:-1] += d.h / 2
    trib[1:] += d.h / 2
    # mean equilibrium: top change - bit change = sum of mean relative friction
    total = np.sum(d.mean_friction * trib)
    assert d.hookload_change + d.wob_change == pytest.approx(total, rel=2e-2)


# ---- bad input and the command ---------------------------------------------------------

def test_bad_input(straight):
    case, mesh, base = straight
    op = case.operation
    with pytest.raises(InputError, match="rotates"):   # rotation is smooth: no v_reg
        simulate(mesh, base, Operation("rotate_off_bottom", LENGTH),
                 solver=BarSolver(v_reg=0.01))
    with pytest.raises(InputError, match="contact_force"):
        simulate(mesh, base.contact_force[:-1], op)
    with pytest.raises(InputError, match="contact_force"):
        simulate(mesh, -base.contact_force, op)
    with pytest.raises(InputError, match="bottom"):
        simulate(mesh, base, op, bottom="on bottom")
    with pytest.raises(InputError, match="element_length"):
        simulate(mesh, base, op, element_length=0.0)
    with pytest.raises(InputError, match="added_mass"):
        simulate(mesh, base, op, added_mass="annulus")
    with pytest.raises(InputError, match="no active AOT"):
        compare_depth(case.without_aots())


def _app():
    app = typer.Typer()
    app.command()(dynamic)

    @app.command()
    def other():  # pragma: no cover  (two commands: the name is a sub-command)
        pass
    return app


def test_dynamic_command(tmp_path):
    path = tmp_path / "straight.yaml"
    path.write_text(_straight_yaml())
    res = CliRunner().invoke(_app(), ["dynamic", str(path), "--element-length", "4 m",
                                      "--coupled", "0", "--out", str(tmp_path / "o")])
    assert res.exit_code == 0, res.output
    # the row of the case's AOT model (the default, hybrid) names that model
    assert "L dynamic" in res.output and "hybrid model (frequency domain" in res.output
    assert "averaged model" not in res.output
    # not a terminal: progress as log lines with the window count and an ETA
    assert "axial dynamics (1 run at most): " in res.output and " windows" in res.output
    assert "ETA" in res.output
    for name in ("envelope.png", "envelope.svg", "tension.png", "tension.svg",
                 "dynamic.csv"):
        assert (tmp_path / "o" / name).is_file()
    res = CliRunner().invoke(_app(), ["dynamic", str(path), "--straight"])
    assert res.exit_code == 0, res.output
    assert "Eq. 11" in res.output
    res = CliRunner().invoke(_app(), ["dynamic", "no-such-case"])
    assert isinstance(res.exception, InputError)


def test_case_without_aot_is_refused_by_the_command():
    case = aotdrag.load_case(EXAMPLES / "case-study.yaml")
    assert case.has_active_aot
    with pytest.raises(InputError, match="no active AOT"):
        dynamic(str(EXAMPLES / "case-study-bha1.yaml"))
