"""The harmonic model's per-pass work outside its Newton solve (issue 24's speed): the a
priori rotation average against the adaptive rule and adaptive quadrature, Eq. 11 compiled
against its formulas, axial_grid's one-walk integrals against np.interp, and the model's
zones and gains against the same model with the adaptive rotation average and no reuse of
zones, on generated wells sliding, rotating and at rest."""

import dataclasses
import importlib

import numpy as np
import pytest
from well_family import CHEAP, family

import aotdrag
from aotdrag import model
from aotdrag.aot.constants import resolve_constants
from aotdrag.aot.models import common, harmonic
from aotdrag.dynamics.string import _cell_integrals
from aotdrag.friction import coefficient

#: the module (``aotdrag.aot.influence`` is also the function of that name)
influence = importlib.import_module("aotdrag.aot.influence")


def _elements(rng, n, amp_decades=(-6, 1.5)):
    """Random elements: amplitudes from far below to far above the surface speed, a tenth
    exactly 0; mu_s = mu_d on half of them; V0 from 5 mm/s to 5 cm/s, a few 0 (infinite)."""
    amp = 10.0 ** rng.uniform(*amp_decades, n)
    amp[rng.random(n) < 0.1] = 0.0
    v_rot = 10.0 ** rng.uniform(-3, 0.3, n)
    mu_d = rng.uniform(0.1, 0.4, n)
    mu_s = np.where(rng.random(n) < 0.5, mu_d, mu_d * rng.uniform(1.0, 1.6, n))
    v0 = np.where(rng.random(n) < 0.05, 0.0, rng.uniform(0.005, 0.05, n))
    return amp, v_rot, mu_s, mu_d, v0


def _adaptive(v_ax, amp, v_rot, mu_s, mu_d, v0):
    """The adaptive rule (16, 32, ... points until two agree to 1e-13 of mu)."""
    args = [np.ascontiguousarray(a, dtype=float) for a in
            np.broadcast_arrays(amp, v_rot, mu_s, mu_d, v0)]
    return common._rotation_average(float(v_ax), *args, common._SINE_TABLE,
                                    common._SINE_COUNT)


@pytest.mark.parametrize("v_ax", [0.0, 0.003, -0.05, 0.4])
def test_a_priori_rotation_average_equals_the_adaptive_rule(v_ax):
    """Within 1e-12 of mu of the adaptive rule on 20,000 random elements (A/v_rot from
    1e-6 to 3e4, A = 0, mu_s = mu_d, V0 = 0); A = 0 is the law at V itself."""
    amp, v_rot, mu_s, mu_d, v0 = _elements(np.random.default_rng(24), 20000)
    ax, tg = common.averaged_with_rotation(v_ax, amp, v_rot, mu_s, mu_d, v0)
    ax0, tg0 = _adaptive(v_ax, amp, v_rot, mu_s, mu_d, v0)
    np.testing.assert_allclose(ax, ax0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(tg, tg0, rtol=0, atol=1e-12)
    zero = amp == 0
    sp = np.hypot(v_ax, v_rot[zero])
    mu = coefficient(sp, mu_s[zero], mu_d[zero], v0[zero])
    np.testing.assert_allclose(tg[zero], mu * v_rot[zero] / sp, rtol=1e-15, atol=0)
    np.testing.assert_allclose(ax[zero], mu * v_ax / sp, rtol=1e-15, atol=1e-300)


def test_rotation_average_bound_holds_against_a_much_finer_rule():
    """The rule the a priori bound picks is within ROTATION_BOUND (|mu_d| + |mu_s - mu_d|)
    of a 4,096-point rule (exact to rounding where the bound asks for at most 256) on
    random elements where the bound decides (A > 0, not beyond the largest rule)."""
    rng = np.random.default_rng(7)
    amp, v_rot, mu_s, mu_d, v0 = _elements(rng, 3000, (-4, 0.3))
    fine = common._quadrature_sines(4096)[None, :]
    count = np.array([fine.shape[1]], np.int64)
    for v_ax in (0.0, 0.01, -0.2):
        q = np.array([common._points_needed(v_ax, a, r, common.ROTATION_BOUND, 256.0)
                      if a > 0 else 0.0 for a, r in zip(amp, v_rot)])
        decided = (amp > 0) & (q <= 256)
        assert decided.sum() > 2000
        ax, tg = common.averaged_with_rotation(v_ax, amp, v_rot, mu_s, mu_d, v0)
        ax1, tg1 = common._rotation_average(v_ax, amp, v_rot, mu_s, mu_d, v0, fine, count)
        scale = np.abs(mu_d) + np.abs(mu_s - mu_d)
        # 1e-15: the rounding of a sum of up to 2,048 terms of the finer rule
        assert np.all(np.abs(ax - ax1)[decided] <= common.ROTATION_BOUND * scale[decided]
                      + 1e-15)
        assert np.all(np.abs(tg - tg1)[decided] <= common.ROTATION_BOUND * scale[decided]
                      + 1e-15)


def test_a_priori_rotation_average_against_adaptive_quadrature():
    """Against scipy.integrate.quad of Eq. 1's friction vector over one period, with the
    amplitude far above the surface speed (A/v_rot = 8: the adaptive rule, beyond 256
    points of the bound), above it (A/v_rot = 5), near it and far below it."""
    from scipy.integrate import quad
    cases = [(0.0, 0.8, 0.1, 0.3, 0.2, 0.01), (0.001, 0.5, 0.1, 0.3, 0.2, 0.01),
             (0.004, 0.3, 0.4, 0.35, 0.25, 0.02),
             (-0.3, 1e-4, 0.6, 0.25, 0.25, 0.01), (0.02, 0.05, 0.5, 0.3, 0.2, 0.0)]
    for v_ax, amp, v_rot, mu_s, mu_d, v0 in cases:
        ax, tg = common.averaged_with_rotation(v_ax, np.array([amp]), v_rot, mu_s, mu_d, v0)

        def comp(th, which, v_ax=v_ax, amp=amp, v_rot=v_rot, mu_s=mu_s, mu_d=mu_d, v0=v0):
            va = v_ax + amp * np.sin(th)
            sp = np.hypot(va, v_rot)
            return coefficient(sp, mu_s, mu_d, v0) * (va if which == 0 else v_rot) / sp
        for which, got in ((0, ax[0]), (1, tg[0])):
            ref = quad(comp, 0.0, 2 * np.pi, args=(which,), limit=400, epsabs=1e-13,
                       epsrel=1e-13)[0] / (2 * np.pi)
            assert got == pytest.approx(ref, abs=1e-11)


def test_compiled_eq11_is_its_three_branches():
    """eq11 (compiled, one point at a time) against Eq. 9-11 written out with numpy, on
    generated lambda_F/lambda across the regime limits, at them exactly, lambda_F = inf
    and NaN; the regime masks agree with the branches."""
    c = resolve_constants(None)
    rng = np.random.default_rng(3)
    lam = rng.uniform(10.0, 100.0, 4000)
    lam_f = lam * 10.0 ** rng.uniform(-2, 2, lam.size)
    lam_f[:3] = c.alpha * lam[:3]
    lam_f[3:6] = c.beta * lam[3:6]
    lam_f[6:9] = np.inf
    lam_f[9] = np.nan
    length, u_norm = influence.eq11(lam, lam_f, c.alpha, c.beta, c.a, c.b)
    quasi, wave = lam_f <= c.alpha * lam, (lam_f > c.alpha * lam) & (lam_f >= c.beta * lam)
    with np.errstate(invalid="ignore"):
        root = np.sqrt(np.maximum(1.0 - (lam / lam_f) ** 2, 0.0))
    ref_l = np.where(quasi, lam_f, np.where(wave, 2.0 * lam_f * root,
                                            lam + c.a * (lam_f - lam)))
    ref_u = np.where(quasi, lam_f / 8.0, np.where(wave, 0.5 * lam * root,
                                                  lam / 8.0 + c.b * (lam_f - lam)))
    np.testing.assert_array_equal(length, ref_l)
    np.testing.assert_array_equal(u_norm, ref_u)
    q, w = influence.regime_masks(lam, lam_f, c.alpha, c.beta)
    np.testing.assert_array_equal(q, quasi)
    np.testing.assert_array_equal(w, wave)
    one = influence.eq11(lam[20], lam_f[20], c.alpha, c.beta, c.a, c.b)
    assert np.ndim(one[0]) == 0 and float(one[0]) == length[20]


def test_cell_integrals_are_cumsum_and_interp_to_the_bit():
    """axial_grid's one walk gives np.diff(np.interp(s_new, s_old, cumsum)) exactly, with
    new nodes on old nodes, at both ends, between and beyond the ends; the integrals add up
    to the total."""
    rng = np.random.default_rng(11)
    h = rng.uniform(0.05, 3.0, 500)
    s_old = np.concatenate([[0.0], np.cumsum(h)])
    s_new = np.unique(np.concatenate([[0.0, s_old[-1]], s_old[rng.integers(0, 500, 40)],
                                      rng.uniform(0.0, s_old[-1], 200)]))
    values = rng.normal(size=(5, h.size))
    beyond = np.concatenate([[-2.0, -1.0], s_new, [s_old[-1] + 1.0]])
    for nodes in (s_new, beyond):
        got = _cell_integrals(np.ascontiguousarray(values.T), h, s_old, nodes)
        for row, g in zip(values, got):
            cum = np.concatenate([[0.0], np.cumsum(row * h)])
            np.testing.assert_array_equal(g, np.diff(np.interp(nodes, s_old, cum)))
            assert g.sum() == pytest.approx(np.sum(row * h), rel=1e-12, abs=1e-12)


def _adaptive_with_rotation(v_ax, amp, v_rot, mu_s, mu_d, v0):
    shape = np.shape(amp)
    ax, tg = _adaptive(v_ax, np.ravel(amp), np.ravel(np.broadcast_to(v_rot, shape)),
                       np.ravel(mu_s), np.ravel(mu_d), np.ravel(v0))
    return ax.reshape(shape), tg.reshape(shape)


def _fresh_influence(md, fn, mu, tool, youngs, density, area, constants):
    return influence.influence_on_string(md, fn, mu, tool.md, tool.force, tool.omega, youngs,
                                         density, area, constants=constants)


@pytest.mark.parametrize("mode", ["slide", "rotate_off_bottom", "at_rest"])
def test_zones_and_gains_equal_the_adaptive_rule_without_reuse(mode, monkeypatch):
    """On the cheap family wells, sliding, rotating off bottom and at rest: hookload, WOB,
    torque and every number of the zones equal (1e-12 relative) those of the same model
    with the adaptive rotation average and each pass's zone computed afresh."""
    def runs(case, op):
        harmonic._INFLUENCE_CACHE.clear()
        return model.run(case, operation=op)

    for k in CHEAP:
        case = aotdrag.load_case(family()[k][1]).replace(aot_model="harmonic")
        if mode == "slide":
            op = case.operation
        elif mode == "at_rest":
            op = dataclasses.replace(case.operation, rop=0.0)
        else:
            op = dataclasses.replace(case.operation, mode=mode, wob=0.0, rop=0.0,
                                     bit_torque=0.0)
        new = runs(case, op)
        with monkeypatch.context() as m:
            m.setattr(harmonic, "averaged_with_rotation", _adaptive_with_rotation)
            m.setattr(harmonic, "_string_influence", _fresh_influence)
            old = runs(case, op)
        a, b = new.with_aot, old.with_aot
        for f in ("hookload", "wob", "surface_torque"):
            assert getattr(a, f) == pytest.approx(getattr(b, f), rel=1e-12, abs=1e-9), f
        assert new.aot and len(new.aot) == len(old.aot)
        for za, zb in zip(new.aot, old.aot):
            da, db = za.to_dict(), zb.to_dict()
            assert da.keys() == db.keys()
            for key in da:
                if isinstance(db[key], float):
                    assert da[key] == pytest.approx(db[key], rel=1e-12, abs=1e-15), key
                else:
                    assert da[key] == db[key], key


def test_a_zone_is_reused_only_for_the_same_contact_force():
    """The harmonic model's zone for the same inputs (the contact force to rounding) is the
    same object and equals a fresh one to 1e-13; a changed contact force (one element,
    then all, each beyond INFLUENCE_REUSE_TOL) or tool force gives the fresh answer of
    influence_on_string."""
    case = aotdrag.load_case(family()[CHEAP[0]][1])
    r = model.run(case)
    mesh, fn = r.mesh, np.array(r.base.contact_force, float)
    tool = next(a for a in mesh.aots if a.active)
    harmonic._INFLUENCE_CACHE.clear()
    section = common.wave_section(mesh, tool.md, tool.omega)
    first = harmonic._string_influence(mesh.md, fn, mesh.mu_s, tool, *section, None)
    assert first == _fresh_influence(mesh.md, fn, mesh.mu_s, tool, *section, None)
    rounded = fn * (1.0 + 4e-16 * np.random.default_rng(0).standard_normal(fn.size))
    assert harmonic._string_influence(mesh.md, rounded, mesh.mu_s, tool, *section,
                                      None) is first
    again = _fresh_influence(mesh.md, rounded, mesh.mu_s, tool, *section, None)
    for key, value in dataclasses.asdict(first).items():
        other = dataclasses.asdict(again)[key]
        if isinstance(value, float):
            assert value == pytest.approx(other, rel=1e-13), key
        else:
            assert value == other, key
    k = int(np.argmin(np.abs(mesh.md_e - tool.md)))
    for changed in (np.where(np.arange(fn.size) == k, 3.0 * fn, fn), 100.0 * fn,
                    fn + 1e-12 * fn.max()):
        zone = harmonic._string_influence(mesh.md, changed, mesh.mu_s, tool, *section, None)
        assert zone is not first
        assert zone == _fresh_influence(mesh.md, changed, mesh.mu_s, tool, *section, None)
    stronger = dataclasses.replace(tool, force=2 * tool.force)
    zone = harmonic._string_influence(mesh.md, fn, mesh.mu_s, stronger, *section, None)
    assert zone == _fresh_influence(mesh.md, fn, mesh.mu_s, stronger, *section, None)
    assert zone.u_max != first.u_max


def test_interp_rows_is_np_interp_to_the_bit():
    """The harmonic model's one walk for several profiles on the mesh equals np.interp per
    profile, with mesh points before, on and beyond the grid's nodes (and unsorted points
    by np.interp itself)."""
    rng = np.random.default_rng(2)
    xp = np.cumsum(rng.uniform(0.1, 5.0, 300))
    x = np.sort(np.concatenate([rng.uniform(xp[0] - 10, xp[-1] + 10, 2000), xp[::7],
                                [xp[0], xp[-1]]]))
    rows = [rng.normal(size=xp.size) for _ in range(3)]
    for pts in (x, x[::-1]):
        got = harmonic._interp_rows(pts, xp, rows)
        for g, r in zip(got, rows):
            np.testing.assert_array_equal(g, np.interp(pts, xp, r))
