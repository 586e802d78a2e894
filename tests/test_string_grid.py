"""The mesh's node placement (drillstring.string_grid) on generated strings: equal, node
for node, to the plain rule it implements (each component cut at its forced points and at
the stations not within snap of a node already placed below or of the next forced cut
above; each piece split into equal elements no longer than the element length, finer in
blade zones); every element within its length bound; the nodes strictly increasing."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from aotdrag import drillstring
from aotdrag.drillstring import BLADE_ZONE_ELEMENT, STATION_SNAP, string_grid


def _reference(lengths, element_length, breaks, forced, min_elements, zones):
    forced = np.sort(np.asarray(forced, float))
    breaks = np.sort(np.concatenate([np.asarray(breaks, float), np.ravel(zones)]))
    snap = STATION_SNAP * element_length
    fine = min(element_length, BLADE_ZONE_ELEMENT)
    s, comp, start = [np.zeros(1)], [], 0.0
    for k, length in enumerate(lengths):
        if length <= 0:
            continue
        end = start + length
        cuts = sorted([start, end] + [x for x in forced if start + 1e-9 < x < end - 1e-9])
        for x in breaks[(breaks > start) & (breaks < end)]:
            j = int(np.searchsorted(cuts, x))
            if x - cuts[j - 1] >= snap and cuts[j] - x >= snap:
                cuts.insert(j, float(x))
        for a, b in itertools.pairwise(cuts):
            mid = 0.5 * (a + b)
            el = fine if any(lo <= mid <= hi for lo, hi in zones) else element_length
            n = max(1, math.ceil((b - a) / el - 1e-9),
                    math.ceil(int(min_elements[k]) * (b - a) / length - 1e-9))
            s.append(a + (b - a) * np.arange(1, n + 1) / n)
            comp.append(np.full(n, k))
        start = end
    return np.concatenate(s), np.concatenate(comp)


@pytest.mark.parametrize("seed", range(40))
def test_string_grid_is_the_rule_node_for_node(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 8))
    lengths = np.concatenate([rng.uniform(0.2, 30.0, n - 1), [rng.uniform(50.0, 3000.0)]])
    lengths[:-1][rng.random(n - 1) < 0.1] = 0.0             # a component of no length
    total = float(lengths.sum())
    el = float(rng.choice([0.5, 1.0, 3.0, 10.0, 30.0]))
    breaks = rng.uniform(0.0, total, int(rng.integers(0, 300)))
    breaks = np.concatenate([breaks, breaks[:5] + 1e-3])    # stations closer than the snap
    tops = np.cumsum(lengths)
    forced = (tops - 0.5 * lengths)[rng.random(n) < 0.4]
    zones = [(max(c - 2.0, 0.0), c + 2.0) for c in forced]
    least = rng.integers(1, 4, n)
    got = string_grid(lengths, el, breaks, forced, least, zones)
    want = _reference(lengths, el, breaks, forced, least, zones)
    assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1])
    s = got[0]
    assert np.all(np.diff(s) > 0)
    assert np.all(np.diff(s) <= el * (1 + 1e-9))
    assert s[-1] == pytest.approx(total)


def test_curvature_breaks_are_cached_per_survey_and_read_only():
    from aotdrag.survey import Survey
    md = np.linspace(0.0, 3000.0, 101)
    inc = np.radians(np.clip((md - 500.0) / 30.0 * 3.0, 0.0, 90.0))
    sv = Survey(md, inc, np.zeros_like(md))
    a = drillstring.curvature_breaks(sv)
    assert drillstring.curvature_breaks(sv) is a and not a.flags.writeable
    other = Survey(md, inc, np.zeros_like(md))            # equal, another object
    assert np.array_equal(drillstring.curvature_breaks(other), a)
    assert a.size > 0 and np.all((a > 0) & (a < 3000.0))    # the build's start and end
