"""AOT models against the coupled axial dynamics on generated wells (issue 11).

The whole family (23 wells) runs in ``benchmarks/bench_harmonic.py --family``; here the two
cheap wells of ``tests/well_family.py`` (short strings), the case-file selection of the
frequency-domain model and the ``aotdrag dynamic --json`` contract."""

import dataclasses
import json

import pytest
from typer.testing import CliRunner
from well_family import CHEAP, family

import aotdrag
from aotdrag import model
from aotdrag.analysis.validation import compare_depth


@pytest.fixture(scope="module")
def cheap_wells():
    wells = family()    # the frequency-domain model itself (the default hybrid starts from it)
    return [aotdrag.load_case(wells[k][1]).replace(aot_model="harmonic") for k in CHEAP]


@pytest.fixture(scope="module")
def references(cheap_wells):
    return [compare_depth(c, coupled_iterations=3) for c in cheap_wells]


def test_harmonic_model_within_5_percent_of_the_coupled_dynamics(cheap_wells, references):
    for case, ref in zip(cheap_wells, references):
        g_dyn = ref.row["gain_dynamic_coupled_N"]
        assert g_dyn > 10e3                           # a real gain, not noise
        c = dataclasses.replace(case, aot_model="harmonic")
        res = model.run(c)
        gain = res.with_aot.hookload - res.base.hookload
        assert gain == pytest.approx(g_dyn, rel=0.05), case.name
        # the tool amplitude is that of the dynamics to the DF's own accuracy (the dynamic
        # run here is the first, f_n-frozen one; the model's is the coupled one)
        assert res.aot[0].u_max_m == pytest.approx(ref.dynamic.tools[0].u_max_m, rel=0.2)
        # three harmonics, no calibrated gain: the mean friction is the solver's own period
        # mean (Eq. 5 at the peak of a non-sinusoidal slip would overstate the reduction)
        c3 = dataclasses.replace(case, aot_model="harmonic",
                                 aot_options={**case.aot_options, "harmonics": 3})
        res3 = model.run(c3)
        assert res3.with_aot.hookload - res3.base.hookload == pytest.approx(g_dyn, rel=0.05)


def test_harmonic_selected_in_a_case_file(cheap_wells):
    text = family()[CHEAP[0]][1] + "aot_model: {kind: harmonic}\n"
    case = aotdrag.load_case(text)
    assert case.aot_model == "harmonic"
    res = aotdrag.run(case)
    out = res.to_dict()
    assert out["aot"][0]["model"] == "harmonic"
    assert out["aot"][0]["u_max_m"] > 0 and out["aot"][0]["length_m"] > 0
    assert out["hookload_N"] > out["without_aot"]["hookload_N"]   # the AOT frees the string
    # the mean-field iteration converged: one more pass changes the hookload by < 0.1 %
    again = model.run(dataclasses.replace(case, aot_options={**case.aot_options,
                                                             "coupled_iterations": 6}))
    gain = res.hookload - res.base.hookload
    assert abs(again.hookload - res.hookload) < 2e-3 * gain
    assert "not_converged" not in [w.code for w in res.warnings]
    # one pass cannot settle the coupling: the result says so instead of staying silent
    once = model.run(dataclasses.replace(case, aot_options={**case.aot_options,
                                                            "coupled_iterations": 1}))
    assert "not_converged" in [w.code for w in once.warnings]


def test_dynamic_json_contract(tmp_path):
    from aotdrag.cli import app
    path = tmp_path / "well.yaml"
    path.write_text(family()[CHEAP[1]][1])
    r = CliRunner().invoke(app, ["dynamic", str(path), "--json", "--coupled", "1"])
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)
    hl = d["hookload_N"]
    assert set(hl) == {"without_aot", "model", "dynamic", "dynamic_frozen"}
    assert hl["dynamic"] > hl["without_aot"] and hl["model"] > hl["without_aot"]
    assert set(d["time_s"]) == {"model", "dynamic"} and d["time_s"]["dynamic"] > 0
    tool = d["tools"][0]
    for side in ("model", "dynamic"):
        assert {"md_m", "length_m", "u_max_m"} <= set(tool[side])


def test_a_collapsed_or_unconverged_solve_is_said_not_silent(cheap_wells, monkeypatch):
    """A multi-harmonic solve that collapses to a near-zero amplitude is not a solution:
    the tool takes the describing function and the result says so; a solve that does not
    converge puts a not_converged warning on the result."""
    from aotdrag.dynamics import harmonic as hm
    case = cheap_wells[0]
    good = model.run(case)
    assert not {"aot_model_fallback", "not_converged"} & {w.code for w in good.warnings}
    real = hm.harmonic_balance

    def collapsed(*a, **k):
        sol = real(*a, **k)
        return dataclasses.replace(sol, U=1e-3 * sol.U)
    monkeypatch.setattr(hm, "harmonic_balance", collapsed)
    with pytest.warns(RuntimeWarning, match="collapsed"):
        fell = model.run(case)
    assert "aot_model_fallback" in {w.code for w in fell.warnings}
    # the default hybrid decides itself where the harmonic solve collapses (here: in
    # time), so the solver's "the describing function is used" would misstate its answer:
    # not raised, the result says where it solved
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        hyb = model.run(case.replace(aot_model="hybrid"))
    assert hyb.aot_domain == {"domain": "time", "reasons": ("fallback",)}
    h1 = model.run(dataclasses.replace(case, aot_options={**case.aot_options,
                                                           "harmonics": 1}))
    gain = fell.with_aot.hookload - fell.base.hookload
    assert gain == pytest.approx(h1.with_aot.hookload - h1.base.hookload, rel=0.02)

    def unconverged(*a, **k):
        return dataclasses.replace(real(*a, **k), converged=False)
    monkeypatch.setattr(hm, "harmonic_balance", unconverged)
    bad = model.run(case)
    assert "not_converged" in {w.code for w in bad.warnings}
    assert "not_converged" in [w["code"] for w in bad.to_dict()["warnings"]]


def test_rotating_one_and_three_harmonics_agree():
    """With rotation the axial friction is smooth and nearly linear in the vibration
    (w / sqrt(w^2 + v_rot^2)): one and three harmonics give the same gain, a small one (the
    rotation already removes most of the axial drag), on generated rotating wells."""
    from well_family import rotating_family
    for _name, text in rotating_family(2):
        case = aotdrag.load_case(text)
        assert case.operation.rotary_speed > 0
        g = {}
        for h in (1, 3):
            res = model.run(dataclasses.replace(case, aot_options={**case.aot_options,
                                                                    "harmonics": h}))
            g[h] = res.with_aot.hookload - res.base.hookload
            assert not {"not_converged", "aot_model_fallback"} & {w.code for w in res.warnings}
        assert 0 < g[3] < 1e-3 * model.run(case).base.hookload
        assert g[1] == pytest.approx(g[3], rel=0.03)


@pytest.mark.parametrize("k", [2, 7])
def test_default_model_at_rest_is_continuous_in_the_bit_depth(k):
    """At rest the default model (one harmonic there) weights each element by its length
    beyond the zone's edge (aot.moving_fraction): a 1e-6 m change of the bit depth moves
    the hookload by well under a newton (whole elements switching at a threshold moved it
    by tens of N)."""
    case = aotdrag.load_case(family()[k][1]).replace(operation={"rop": 0.0},
                                                      aot_model="harmonic")
    assert model.default_harmonics(case.operation) == 1
    d = case.operation.bit_depth
    for dz in (0.0, 150.0):
        h0, h1 = (model.run(case, bit_depth=d - dz + e).hookload for e in (0.0, 1e-6))
        assert abs(h1 - h0) < 0.05
    res = model.run(case)
    assert res.with_aot.hookload > res.base.hookload      # the AOT frees the string at rest


def test_static_peak_is_flagged_as_outside_what_was_verified(cheap_wells):
    """With Eq. 1's static peak (mu_s > mu_d) the frequency-domain model solves U(x) with
    mu_d, which the family showed can be 10-44 % short where the vibration reaches the
    whole string: the result says so; with Coulomb friction it does not."""
    import re
    _name, text = family()[CHEAP[0]]
    peak = re.sub(r"(kind: open, bottom: [0-9]+ m, diameter: [0-9.]+ in, friction: )([0-9.]+)",
                  lambda m: f"{m.group(1)}{{static: {float(m.group(2)) + 0.08:.3f}, "
                  f"dynamic: {m.group(2)}, v0: 0.02 m/s}}", text)
    assert peak != text
    res = model.run(aotdrag.load_case(peak).replace(aot_model="harmonic"))
    assert "aot_model_limit" in {w.code for w in res.warnings}
    assert "aot_model_limit" not in {w.code for w in model.run(cheap_wells[0]).warnings}
    assert res.with_aot.hookload > res.base.hookload


def test_several_tools_are_flagged_as_outside_what_was_verified(cheap_wells):
    """Two tools: the RMS combination of their slips was not within 5 % on every two-tool
    well (docs/aot-models.md); the result says so, one tool does not."""
    case = aotdrag.load_case(family()[9][1]).replace(aot_model="harmonic")
    tool = next(c for c in case.string.components if c.aot is not None)
    assert "aot_model_limit" not in {w.code for w in model.run(case).warnings}
    text = family()[9][1].replace(
        "  - {name: DP, length: to surface,",
        "  - {name: DP mid, length: 1200 m, od: 4.0 in, id: 3.0 in, linear_mass: 30.26 kg/m}\n"
        "  - {name: AOT2, length: 3.0 m, od: 4.875 in, id: 2.0 in, linear_mass: 78 kg/m,\n"
        "     aot: {force: 15 klbf, frequency: 20.0 Hz}}\n"
        "  - {name: DP, length: to surface,")
    two = model.run(aotdrag.load_case(text.replace(f"frequency: {tool.aot.frequency:.1f} Hz",
                                                   "frequency: 16.0 Hz")).replace(
        aot_model="harmonic"))
    assert len([a for a in two.aot if a.active]) == 2
    assert "aot_model_limit" in {w.code for w in two.warnings}


def test_the_default_is_the_hybrid_frequency_domain_where_it_holds_time_domain_elsewhere():
    """The case default is ``hybrid``: on a one-tool Coulomb slide it is the harmonic
    model's answer to the last digit and says it solved in the frequency domain; with a
    second tool it solves in time, says why (``run --json``'s ``aot_model``), carries no
    model-limit warning, and its gain differs from the harmonic model's RMS rule."""
    text = family()[9][1]
    one = aotdrag.load_case(text)
    assert one.aot_model == "hybrid"
    res, ref = model.run(one), model.run(one.replace(aot_model="harmonic"))
    assert res.hookload == ref.hookload and res.wob == ref.wob
    assert res.to_dict()["aot_model"]["solved_in"] == "frequency"
    two_text = text.replace(
        "  - {name: DP, length: to surface,",
        "  - {name: DP mid, length: 1200 m, od: 4.0 in, id: 3.0 in, linear_mass: 30.26 kg/m}\n"
        "  - {name: AOT2, length: 3.0 m, od: 4.875 in, id: 2.0 in, linear_mass: 78 kg/m,\n"
        "     aot: {force: 15 klbf, frequency: 20.0 Hz}}\n"
        "  - {name: DP, length: to surface,")
    two = aotdrag.load_case(two_text)
    res2, ref2 = model.run(two), model.run(two.replace(aot_model="harmonic"))
    d = res2.to_dict()["aot_model"]
    assert d["solved_in"] == "time" and d["reasons"] == ["several_tools"]
    assert "aot_model_limit" not in {w.code for w in res2.warnings}
    assert "aot_model_limit" in {w.code for w in ref2.warnings}
    assert res2.with_aot.hookload != ref2.with_aot.hookload
    assert res2.with_aot.hookload > res2.base.hookload
    assert "time domain (several tools)" in res2.aot_domain_text
