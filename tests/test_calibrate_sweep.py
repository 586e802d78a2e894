"""Calibration with the tool modelled by the default (frequency-domain) AOT model: the
model's AOT runs go through the sweep path (one Continuation, points in bit-depth order,
each warm-started from the nearest depth solved), and the fit is the one of cold runs
point by point within the solver's tolerance; it gives back the friction that generated
the data (``aotdrag.run``, coupled, as the calibration's model)."""

from __future__ import annotations

import functools

import numpy as np
import pandas as pd
import pytest
from test_limits_wells import lateral

from aotdrag import model
from aotdrag.analysis import calibration_problem
from aotdrag.analysis.calibrate import calibrate
from aotdrag.analysis.fieldsynth import synthetic_points

TRUE = [0.18, 0.27]


@pytest.fixture(scope="module")
def data():
    case = lateral(total_md=4500.0, hole="6.125", aot_from_bit=600.0, element=5.0,
                   aot_model="harmonic", mu_cased=0.2, mu_open=0.3)
    depths = np.linspace(3900.0, 4500.0, 4)
    pts = pd.concat([
        synthetic_points(case, depths, modes=("trip_out", "trip_in"), friction=TRUE,
                         noise=0.0),
        synthetic_points(case, depths, modes=("slide",), friction=TRUE, noise=0.0)],
        ignore_index=True)
    return case, pts


def _calibrate(case, pts, continuation, monkeypatch):
    monkeypatch.setattr(calibration_problem, "CONTINUATION", continuation)
    warm = []
    orig = model.run

    @functools.wraps(orig)
    def run(*a, **k):
        warm.append(k.get("warm_start") is not None)
        return orig(*a, **k)
    monkeypatch.setattr(model, "run", run)
    cal = calibrate(case, pts, curves=False)
    monkeypatch.setattr(model, "run", orig)
    return cal, warm


def test_the_aot_runs_are_warm_started_and_the_fit_is_that_of_cold_runs(data, monkeypatch):
    case, pts = data
    assert case.aot_model == "harmonic"
    cal, warm = _calibrate(case, pts, True, monkeypatch)
    cold, cold_warm = _calibrate(case, pts, False, monkeypatch)
    # through the sweep path: after the first point every AOT run starts from a neighbour
    assert sum(warm) >= len(warm) - 1 and not any(cold_warm)
    got = np.array([s.friction for s in cal.sections])
    ref = np.array([s.friction for s in cold.sections])
    assert np.allclose(got, ref, atol=1e-3)
    # and both are the friction that generated the data, the slide points with the AOT on
    assert np.allclose(got, TRUE, atol=2e-3)
    assert cal.residuals["aot_on"].sum() == 4
    # noise-free data: what is left is the coupling's tolerance (1e-3 of the gain)
    assert np.abs(cal.residuals["residual_N"]).max() < 1e3
