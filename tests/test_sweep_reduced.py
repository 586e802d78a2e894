"""The reduced sweep (issue 24, ``aotdrag.sweep_reduced``): on generated wells it agrees
with the exact sweep (every point solved) within its tolerance at every point with the
same flags; a tighter tolerance gives a smaller error from more solves; a sharp change of
the AOT's effect is resolved by solves on both sides; the answers do not depend on the
order of the points or on the number of processes; each row says how it was obtained."""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd
import pytest

import aotdrag
from aotdrag.errors import InputError
from aotdrag.sweep import SweepPoint, sweep
from aotdrag.sweep_reduced import REDUCTION, Reduction, curves

MODES = ("slide", "rotate_off_bottom", "trip_in", "trip_out")


def well_text(kop=300.0, build=3.0, inc=88.0, lateral=600.0, tools=((120.0, 15.0),),
              mu_open=0.3, shoe=None, aot_model="averaged", element=5.0,
              frequency=16.0) -> str:
    """A short build-and-lateral (or tangent, ``inc`` < 80) well, ``tools`` (height above
    the bit m, force klbf) agitators, the pumps on in every mode; coarse elements."""
    total = kop + inc / build * 30.0 + lateral
    shoe = kop + 0.5 * inc / build * 30.0 if shoe is None else shoe
    parts, below = [], 30.3
    for up, force in sorted(tools):
        parts.append(f"  - {{name: DP {up:.0f}, length: {up - below:.1f} m, od: 4 in, "
                     "id: 3 in, tool_joint_od: 5 in, linear_mass: 30.26 kg/m}\n"
                     f"  - {{name: agitator {up:.0f}, length: 3 m, od: 4.875 in, id: 2 in, "
                     f"linear_mass: 78.62 kg/m, aot: {{force: {force} klbf, frequency: "
                     f"{frequency} Hz}}}}\n")
        below = up + 3.0
    return f"""name: reduced-sweep well
trajectory:
  generator: {{kind: build_lateral, kop: {kop} m, build_rate: {build} deg/30m,
              lateral_inclination: {inc} deg, total_md: {total:.0f} m, step: 30 m}}
wellbore:
  - {{kind: cased, bottom: {shoe:.0f} m, inner_diameter: 6.875 in, friction: 0.2}}
  - {{kind: open, bottom: {total + 50:.0f} m, diameter: 6.75 in, friction: {mu_open}}}
fluid: {{density: 1.2 sg}}
string:
  - {{name: bit, length: 0.3 m, od: 6.75 in, id: 0 in, linear_mass: 100 kg/m}}
  - {{name: BHA, length: 30 m, od: 4.75 in, id: 2.75 in, linear_mass: 59.66 kg/m}}
{''.join(parts)}  - {{name: DP, length: to surface, od: 4 in, id: 3 in, tool_joint_od: 5 in,
     linear_mass: 30.26 kg/m}}
operation: {{mode: slide, bit_depth: {total - 5:.0f} m, wob: 8 klbf, rop: 30 ft/h,
             pumps: true}}
model: {{string: soft, element_length: {element} m}}
aot_model: {aot_model}
"""


def points(case, depths, modes=MODES, factors=(None, 1.2)):
    """Broomstick-like points: every mode and factor at every depth (pumps as the case)."""
    out = []
    for ff in factors:
        for d in depths:
            for m in modes:
                op = dataclasses.replace(case.operation, mode=m, bit_depth=float(d),
                                         wob=case.operation.wob if m == "slide" else 0.0,
                                         rop=case.operation.rop if m == "slide" else 0.0,
                                         rpm=60.0 if m == "rotate_off_bottom" else 0.0)
                out.append(SweepPoint(op, ff))
    return out


def depths_of(case, step=30.0):
    td = case.operation.bit_depth
    return np.arange(0.35 * td, td + 1e-9, step)


def errors(reduced, exact, reduction=REDUCTION):
    """Per point: the largest of the hookload, WOB and torque differences over the
    tolerance at the exact point."""
    out = []
    for r, x in zip(reduced, exact):
        f = reduction.force(x["hookload_N"] - x["hookload_without_aot_N"])
        t = reduction.torque(x["surface_torque_N_m"] - x["surface_torque_without_aot_N_m"])
        e = max(abs(r["hookload_N"] - x["hookload_N"]) / f,
                abs(r["wob_N"] - x["wob_N"]) / f,
                abs(r["surface_torque_N_m"] - x["surface_torque_N_m"]) / t)
        out.append(0.0 if np.isnan(e) and np.isnan(r["hookload_N"]) == np.isnan(
            x["hookload_N"]) else e)
    return np.array(out)


FAMILY = {
    "lateral, one tool": {},
    "tangent, one tool": {"inc": 60.0, "build": 4.0, "lateral": 700.0, "mu_open": 0.35},
    "long build, two tools": {"kop": 200.0, "build": 2.0, "lateral": 400.0,
                              "tools": ((90.0, 12.0), (450.0, 18.0))},
    "low friction, far tool": {"mu_open": 0.18, "tools": ((400.0, 20.0),)},
    # a weak, slow tool in rough hole: Eq. 11's zone depends on the contact force, so the
    # AOT's friction change moves with the depth (the others: a zone of the whole string)
    "quasi-static zone": {"tools": ((120.0, 4.0),), "frequency": 8.0, "mu_open": 0.4,
                          "build": 5.0, "lateral": 300.0},
}


@pytest.fixture(scope="module", params=sorted(FAMILY))
def family_sweep(request):
    case = aotdrag.load_case(well_text(**FAMILY[request.param]))
    pts = points(case, depths_of(case))
    exact = sweep(case, pts, workers=1)
    reduced = sweep(case, pts, workers=1, aot_sweep="reduced")
    return case, pts, exact, reduced


def test_reduced_agrees_with_exact_within_its_tolerance_with_the_same_flags(family_sweep):
    """Every point within the tolerance of the exact sweep; lock-up, non-convergence and
    every warning code the same; a real share of the points interpolated."""
    _, pts, exact, reduced = family_sweep
    err = errors(reduced, exact)
    assert err.max() <= 1.0, (err.max(), pts[int(err.argmax())].operation)
    for r, x in zip(reduced, exact):
        assert (r["lockup"], r["not_converged"], r["warnings"], r["aot"], r["pumps"]) == \
            (x["lockup"], x["not_converged"], x["warnings"], x["aot"], x["pumps"])
    solved = [r["aot_solve"] == "solved" for r in reduced]
    assert {r["aot_solve"] for r in reduced} == {"solved", "interpolated"}
    assert sum(solved) < 0.8 * len(reduced)
    # every curve solved at both ends
    for idx in curves(pts):
        assert reduced[idx[0]]["aot_solve"] == reduced[idx[-1]]["aot_solve"] == "solved"


def test_solved_points_are_the_exact_ones(family_sweep):
    """A point the reduced sweep solved is the exact sweep's point (within the coupling
    tolerance of continuation: here the paper's model, uncoupled, so to rounding)."""
    _, _, exact, reduced = family_sweep
    for r, x in zip(reduced, exact):
        if r["aot_solve"] == "solved":
            assert r["hookload_N"] == pytest.approx(x["hookload_N"], rel=1e-9, abs=1e-6)
            assert r["surface_torque_N_m"] == pytest.approx(x["surface_torque_N_m"],
                                                            rel=1e-9, abs=1e-6)


def test_tighter_tolerance_smaller_error_more_solves():
    """Refinement: at a tenth of the tolerance the largest error (N) is smaller and more
    points are solved; at a large one fewer; the error stays within each tolerance."""
    case = aotdrag.load_case(well_text(**FAMILY["quasi-static zone"]))
    pts = points(case, depths_of(case, 20.0), modes=("slide",), factors=(None,))
    exact = sweep(case, pts, workers=1)
    out = []
    for scale in (10.0, 1.0, 0.1):
        red = Reduction(relative=REDUCTION.relative * scale, force_N=REDUCTION.force_N * scale,
                        torque_N_m=REDUCTION.torque_N_m * scale)
        got = sweep(case, pts, workers=1, aot_sweep="reduced", reduction=red)
        assert errors(got, exact, red).max() <= 1.0
        n = sum(r["aot_solve"] == "solved" for r in got)
        err = max(abs(r["hookload_N"] - x["hookload_N"]) for r, x in zip(got, exact))
        out.append((n, err))
    (n_loose, e_loose), (n_mid, e_mid), (n_tight, e_tight) = out
    assert n_loose < n_mid < n_tight <= len(pts)
    assert e_tight < e_mid < e_loose and e_mid > 0


def test_a_sharp_change_of_the_aot_effect_is_resolved():
    """A weak, slow tool (Eq. 11's zone short and set by the contact force) passing the
    casing shoe of a nearly frictionless casing into rough open hole: the AOT's hookload
    gain drops by more than ten tolerances between two neighbouring depths. The reduced
    sweep solves both depths of that step and stays within its tolerance everywhere (a
    step smoothed over would be far outside it)."""
    text = well_text(kop=300.0, build=5.0, lateral=900.0, tools=((100.0, 4.0),),
                     frequency=8.0, mu_open=0.5, shoe=1000.0)
    case = aotdrag.load_case(text.replace("friction: 0.2}", "friction: 0.05}"))
    td = case.operation.bit_depth
    pts = points(case, np.arange(0.3 * td, td, 20.0), modes=("slide",), factors=(None,))
    exact = sweep(case, pts, workers=1)
    reduced = sweep(case, pts, workers=1, aot_sweep="reduced")
    gain = np.array([x["hookload_N"] - x["hookload_without_aot_N"] for x in exact])
    jump = np.abs(np.diff(gain))
    k = int(jump.argmax())
    assert jump[k] > 10 * REDUCTION.force(gain[k])        # a step indeed
    assert jump[k] > 20 * np.median(jump)
    assert reduced[k]["aot_solve"] == reduced[k + 1]["aot_solve"] == "solved"
    assert errors(reduced, exact).max() <= 1.0
    assert sum(r["aot_solve"] == "interpolated" for r in reduced) > len(pts) / 3


@pytest.fixture(scope="module")
def harmonic_case():
    """The default (frequency-domain, coupled) model on a lateral in rough hole, where the
    tool's wave dies out before the top of the string (else every depth is solved)."""
    return aotdrag.load_case(well_text(aot_model="harmonic", lateral=1000.0, element=10.0,
                                       mu_open=0.45, tools=((150.0, 10.0),),
                                       frequency=22.0))


def test_harmonic_model_reduced_within_tolerance(harmonic_case):
    """The coupled default model: within the tolerance of the exact sweep, same flags."""
    case = harmonic_case
    pts = points(case, depths_of(case, 40.0), modes=("slide", "trip_out"), factors=(None,))
    exact = sweep(case, pts, workers=1)
    reduced = sweep(case, pts, workers=1, aot_sweep="reduced")
    assert errors(reduced, exact).max() <= 1.0
    for r, x in zip(reduced, exact):
        assert (r["lockup"], r["not_converged"], r["warnings"]) == \
            (x["lockup"], x["not_converged"], x["warnings"])
    assert any(r["aot_solve"] == "interpolated" for r in reduced)


def test_order_does_not_change_the_answers():
    """Forward, reversed and shuffled: the same answers (bit for bit) and provenance."""
    case = aotdrag.load_case(well_text(**FAMILY["tangent, one tool"]))
    pts = points(case, depths_of(case, 40.0), modes=("slide", "rotate_off_bottom"))
    fwd = pd.DataFrame(sweep(case, pts, workers=1, aot_sweep="reduced"))
    rev = pd.DataFrame(sweep(case, pts[::-1], workers=1, aot_sweep="reduced")[::-1])
    perm = np.random.default_rng(7).permutation(len(pts))
    shuf = sweep(case, [pts[k] for k in perm], workers=1, aot_sweep="reduced")
    back = [None] * len(pts)
    for j, k in enumerate(perm):
        back[k] = shuf[j]
    pd.testing.assert_frame_equal(fwd, rev.reset_index(drop=True))
    pd.testing.assert_frame_equal(fwd, pd.DataFrame(back))


def test_worker_count_does_not_change_the_answers():
    """One process, two processes: each curve whole in one task, the same answers."""
    case = aotdrag.load_case(well_text(**FAMILY["lateral, one tool"]))
    pts = points(case, depths_of(case, 40.0), modes=("slide", "rotate_off_bottom"))
    one = pd.DataFrame(sweep(case, pts, workers=1, aot_sweep="reduced"))
    two = pd.DataFrame(sweep(case, pts, workers=2, aot_sweep="reduced"))
    assert len(pts) >= 16                    # enough to use the processes
    pd.testing.assert_frame_equal(one, two)


def test_broomstick_provenance_column_and_exact_switch(tmp_path):
    """The broomstick's ``aot_solve``: ``solved`` / ``interpolated`` on AOT rows, empty
    without; in the CSV; ``aot_sweep="exact"`` solves every AOT row; the CLI's
    ``--aot-sweep`` takes the two and refuses others (exit 2)."""
    from typer.testing import CliRunner

    from aotdrag.analysis.broomstick import broomstick
    from aotdrag.cli import app
    text = well_text(**FAMILY["lateral, one tool"])
    case = aotdrag.load_case(text)
    d = depths_of(case, 40.0)
    red = broomstick(case, d, ("slide",), aot=True, workers=1)
    ex = broomstick(case, d, ("slide",), aot=True, workers=1, aot_sweep="exact")
    on = red[red["aot"]]
    assert set(on["aot_solve"]) == {"solved", "interpolated"}
    assert set(red[~red["aot"]]["aot_solve"]) == {""}
    assert set(ex[ex["aot"]]["aot_solve"]) == {"solved"}
    path = tmp_path / "case.yaml"
    path.write_text(text)
    runner = CliRunner()
    for how in ("reduced", "exact"):
        out = tmp_path / how
        res = runner.invoke(app, ["broomstick", str(path), "--from", f"{d[0]} m", "--to",
                                  f"{d[-1]} m", "--step", "40 m", "--workers", "1",
                                  "--aot-sweep", how, "--out", str(out)])
        assert res.exit_code == 0, res.output
        csv = pd.read_csv(out / "broomstick.csv", keep_default_na=False)
        want = {"solved", "interpolated"} if how == "reduced" else {"solved"}
        assert set(csv[csv["aot"].astype(str) == "True"]["aot_solve"]) == want
    res = runner.invoke(app, ["broomstick", str(path), "--aot-sweep", "approximate",
                              "--out", str(tmp_path / "bad")])
    assert res.exit_code == 2 and "aot-sweep" in res.output


def test_reduction_settings_are_checked():
    for bad in ({"relative": -0.1}, {"force_N": float("nan")}, {"spacing_m": 0.0}):
        with pytest.raises(InputError, match=next(iter(bad))):
            Reduction(**bad)
    case = aotdrag.load_case(well_text())
    with pytest.raises(InputError, match="aot_sweep"):
        sweep(case, points(case, [1000.0]), aot_sweep="fast")
