"""The AOT-model protocol (issue 25): the registry, one context in and one result out per
model, the one coupling loop and its warm start, the one zone and warning types."""

import dataclasses
import string

import numpy as np
import pytest
from well_family import CHEAP, family

import aotdrag
from aotdrag import aot, model
from aotdrag.aot import models
from aotdrag.aot.models import parameters
from aotdrag.errors import InputError, ResultWarning
from aotdrag.tnd import checks


@pytest.fixture(scope="module")
def cheap_case():
    return aotdrag.load_case(family()[CHEAP[0]][1])


def test_the_registry_is_what_the_case_schema_offers():
    from aotdrag.case import AotModelIn
    assert aot.MODELS == tuple(models.REGISTRY) == \
        ("averaged", "wicks", "newman", "uniform", "harmonic", "hybrid")
    assert set(AotModelIn.model_fields["kind"].annotation.__args__) == set(aot.MODELS)
    assert aot.COUPLED_MODELS == ("harmonic", "hybrid")
    with pytest.raises(InputError, match="unknown aot_model"):
        models.get("paper")


@pytest.mark.parametrize("kind", aot.MODELS)
def test_every_model_takes_a_context_and_returns_one_zone_per_tool(cheap_case, kind):
    case = dataclasses.replace(cheap_case, aot_model=kind,
                               aot_options={**cheap_case.aot_options, "factor": 0.6})
    mesh = model.mesh_of(case)
    op = case.operation
    base = model.static_tnd(case, mesh, op)
    tools = [a for a in mesh.aots if a.active and a.force > 0]
    ctx = models.context(kind, mesh, op, base.contact_force, tools, case.aot_options)
    assert isinstance(ctx.settings, models.get(kind).settings)
    out = models.get(kind).friction(ctx)
    assert len(out.zones) == len(tools) and all(isinstance(z, aot.Zone) for z in out.zones)
    assert out.mu_axial.shape == out.mu_tangential.shape == out.displacement.shape \
        == (mesh.n,)
    # an AOT frees the string: no axial coefficient above the hole's law
    assert np.all(np.abs(out.mu_axial) <= np.abs(ctx.mu_axial) + 1e-12)
    assert np.abs(out.mu_axial).sum() < np.abs(ctx.mu_axial).sum()
    # the zone is the JSON entry of run --json, key for key
    res = model.run(case)
    from aotdrag.io import jsonable
    assert res.to_dict()["aot"][0] == jsonable(res.aot[0].to_dict())
    assert set(res.aot[0].to_dict()) >= {"md_m", "length_m", "u_max_m", "regime"}


def test_the_coupling_loop_settles_on_a_contraction():
    """A scalar contraction x -> a x + b stands for the model and the T&D: the loop stops
    when a pass moves the 'hookload' by at most tol of the gain, not before; one pass
    cannot settle; a non-finite contact force stops it."""
    @dataclasses.dataclass
    class Tnd:
        contact_force: np.ndarray
        hookload: float

    @dataclasses.dataclass
    class Out:
        x: float
        warm_start: int

    def step(fn, warm):
        return Out(float(fn[0]), (warm or 0) + 1)

    def solve(out):
        x = 0.5 * out.x + 1.0                     # fixed point 2, gain 2 from 0
        return Tnd(np.array([x]), x), out.warm_start

    s = models.CouplingSettings(iterations=50, tol=1e-3)
    got = models.fixed_point(step, solve, np.array([0.0]), 0.0, s)
    assert got.settled and abs(got.tnd.hookload - 2.0) < 4e-3
    k = len(got.passes) - 1                       # passes after the first
    assert 0.5 ** k * 2 <= 1e-3 * 2 * 2           # the last move was within tol
    assert got.note == got.warm_start == len(got.passes)   # each pass warm-starts the next
    once = models.fixed_point(step, solve, np.array([0.0]), 0.0,
                              models.CouplingSettings(iterations=1, tol=1e-3))
    assert not once.settled and len(once.passes) == 2
    nan = models.fixed_point(step, lambda o: (Tnd(np.array([np.nan]), 1.0), None),
                             np.array([0.0]), 0.0, s)
    assert not nan.settled and len(nan.passes) == 1


def test_a_warm_start_reaches_the_same_fixed_point(cheap_case):
    """The harmonic model's warm start from a nearby depth (another grid: moved onto it)
    lands on the same coupled hookload as a cold run, to the coupling's tolerance."""
    case = dataclasses.replace(cheap_case, aot_model="harmonic")
    d = case.operation.bit_depth
    near = model.run(case, bit_depth=d - 20.0)
    assert near.warm_start is not None
    cold = model.run(case)
    warm = model.run(case, warm_start=near.warm_start)
    gain = cold.hookload - cold.base.hookload
    assert gain > 1e3
    assert abs(warm.hookload - cold.hookload) <= 5e-3 * gain
    assert "not_converged" not in {w.code for w in warm.warnings}
    # the paper's model has nothing to carry
    assert model.run(dataclasses.replace(case, aot_model="averaged")).warm_start is None


def test_one_warning_type_for_loader_model_and_checks(cheap_case):
    assert checks.ResultWarning is ResultWarning
    w = ResultWarning("lockup", 12.0, "stuck", -3.0, 0.0)
    assert w.to_dict() == {"code": "lockup", "md_m": 12.0, "message": "stuck",
                           "value": -3.0, "limit": 0.0}
    assert w["code"] == "lockup" and w["md_m"] == 12.0
    with pytest.raises(KeyError):
        w["parameter"]
    text = family()[CHEAP[0]][1].replace("rpm: 0", "").replace("mode: slide",
                                                                "mode: drill_rotating")
    case = aotdrag.load_case(text)
    assert case.warnings and all(isinstance(x, ResultWarning) for x in case.warnings)
    res = model.run(case)
    assert all(isinstance(x, ResultWarning) for x in res.warnings)
    assert res.to_dict()["warnings"][0] == case.warnings[0].to_dict()


def test_the_limit_table_fills_every_text():
    """Every entry of data/aot_model_limits.json names a result code and fills its text
    from the placeholders the model passes (no stray brace, no missing key)."""
    table = {k: v for k, v in parameters._read("aot_model_limits.json").items()
             if isinstance(v, dict)}
    assert set(table) == {"coupling_not_settled", "solve_not_converged", "static_peak",
                          "several_tools", "fallback", "time_domain_not_periodic", "at_rest"}
    values = {"model": "harmonic", "passes": 3, "tol": 1e-3, "tools": 2, "n": 1,
              "windows": 2000, "change": 0.01, "basis": "its last window"}
    for key, entry in table.items():
        assert entry["code"] in checks.CODES
        names = {f[1] for f in string.Formatter().parse(entry["text"]) if f[1]}
        assert names <= set(values), key
        w = parameters.limit_warning(key, **values)
        assert "{" not in w.message and w.code == entry["code"]


def test_chosen_numbers_carry_their_provenance():
    for group, entries in parameters.parameters().items():
        for name, p in entries.items():
            assert p.chosen and p.on, (group, name)
    from aotdrag.aot.models.harmonic import HARMONIC_GAIN, HARMONIC_HARMONICS
    assert HARMONIC_GAIN == parameters.parameter("harmonic", "gain")
    assert models.CouplingSettings().iterations == parameters.parameter("coupling",
                                                                        "iterations")
    assert isinstance(HARMONIC_HARMONICS, int)
