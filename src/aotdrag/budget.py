"""Memory and time a run will take, estimated before it starts, against the machine.

A case with a tiny element length, or a dynamic grid at a high frequency, can need more
memory than the machine has or hours of work; the CLI refuses such a run up front with
the estimate and how to go ahead anyway (``--force`` on ``run`` and ``dynamic``, or
``AOTDRAG_FORCE=1`` for every command). The estimate counts what drives the cost:

- the T&D mesh: one element per ``element_length`` (and at least one per component);
- the frequency-domain model (``aot_model: harmonic``, and ``hybrid``, the default, which
  starts from it): its own grid of
  1/(20 H) of the wavelength c/f of the highest harmonic (a sixth of that for H = 1), so
  it grows with the frequency (:func:`aotdrag.aot.models.harmonic.harmonic_grid`);
- the time-domain dynamics (``aotdrag dynamic``): nodes x steps per window (the explicit
  step is 0.9 h / c) x windows (at least 4) x runs (1 + the coupled ones);
- the ``hybrid`` model's time-domain solve where it is certain beforehand (several tools,
  Eq. 1's static peak while sliding, the string at rest): the same count on its grid of
  1/40 of the shortest wavelength, two coupled passes.

The per-element and per-node costs are measured on this project's 2-core machine (case
study, ``docs/case-file.md``, "Memory and time"); the estimate is an order of magnitude,
meant to refuse what cannot finish, not to predict a run to the second.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

from .errors import InputError

#: Bytes and seconds per T&D mesh element of one run (with and without the AOTs).
MESH_BYTES = 1000.0
MESH_SECONDS = {"soft": 6e-6, "stiff": 2e-5}
#: Frequency-domain model: bytes per grid node and harmonic; seconds per grid node for
#: H harmonics (the mean-field passes included): 1.1e-5 s (H = 1), 2.7e-4 s (H = 3),
#: 6.1e-4 s (H = 5) measured.
HARMONIC_BYTES_PER_H = 1400.0


def harmonic_seconds(harmonics: int) -> float:
    return max(1.5e-4 * harmonics - 1.4e-4, 1e-5)


#: Time domain: bytes per node, seconds per node-step (NOTES: 1-3 ns), fewest windows.
DYNAMIC_BYTES = 1200.0
DYNAMIC_SECONDS = 2e-9
MIN_WINDOWS = 4
#: Refuse above this share of the machine's memory or this many seconds (at least).
MEMORY_SHARE = 0.5
TIME_BUDGET = 15 * 60.0
FORCE_ENV = "AOTDRAG_FORCE"


@dataclass(frozen=True)
class Estimate:
    """Memory (bytes) and time (s, a lower bound) of a run, and what drives them."""

    memory: float
    seconds: float
    detail: str


def machine_memory() -> float:
    """Physical memory of the machine, bytes (the cgroup limit if smaller)."""
    try:
        total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        total = 8 * 2 ** 30
    for path in ("/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"):
        try:
            with open(path) as fh:
                text = fh.read().strip()
            if text.isdigit():
                total = min(total, int(text))
        except OSError:
            pass
    return float(total)


def _in_hole(case):
    """(component, length in the hole, m) from the bit up, at the case's bit depth."""
    lengths = case.string.lengths(case.operation.bit_depth)
    return [(c, float(x)) for c, x in zip(case.string.components, lengths) if x > 0]


def wave_speeds(case) -> tuple[float, float]:
    """Slowest and fastest axial wave speed sqrt(E A / m) of the string in the hole, m/s."""
    c = [math.sqrt(p.youngs_modulus * p.area / p.linear_mass) for p, _ in _in_hole(case)]
    return min(c), max(c)


def mesh_elements(case, element_length: float | None = None) -> int:
    """Elements of the case's T&D mesh: ceil(length / element_length) per component."""
    h = case.element_length if element_length is None else float(element_length)
    return int(sum(max(1, math.ceil(x / h)) for _, x in _in_hole(case)))


def _tools(case):
    return [c.aot for c, _ in _in_hole(case) if c.aot is not None and c.aot.active
            and c.aot.force > 0]


def run_estimate(case) -> Estimate:
    """One ``aotdrag run`` of ``case``: the T&D mesh and, with the ``harmonic`` AOT model,
    the frequency-domain grid."""
    from .aot.models import harmonic as hm
    n = mesh_elements(case)
    memory = n * MESH_BYTES
    seconds = n * MESH_SECONDS.get(case.model, MESH_SECONDS["stiff"])
    detail = f"{n:,} T&D elements"
    tools = _tools(case)
    if tools and case.aot_model in ("harmonic", "hybrid"):
        harmonics = int(case.aot_options.get("harmonics")
                        or hm.default_harmonics(case.operation))
        per = hm.HARMONIC_ELEMENTS_PER_WAVELENGTH * (hm.DF_REFINEMENT if harmonics == 1
                                                     else harmonics)
        f = max(t.frequency for t in tools)
        nodes = case.operation.bit_depth / (wave_speeds(case)[0] / f / per)
        memory += nodes * HARMONIC_BYTES_PER_H * harmonics
        seconds += nodes * harmonic_seconds(harmonics)
        detail += (f", a frequency-domain grid of {nodes:,.0f} nodes ({harmonics} harmonics "
                   f"at {f:g} Hz)")
    if tools and case.aot_model == "hybrid" and _time_domain_certain(case, tools):
        from .aot.models.hybrid import HYBRID_ELEMENTS_PER_WAVELENGTH
        c_min, c_max = wave_speeds(case)
        h = c_min / max(t.frequency for t in tools) / HYBRID_ELEMENTS_PER_WAVELENGTH
        td = case.operation.bit_depth / h
        steps = c_max / (min(t.frequency for t in tools) * 0.9 * h)
        memory = max(memory, td * DYNAMIC_BYTES)
        seconds += td * steps * MIN_WINDOWS * 2 * DYNAMIC_SECONDS
        detail += f", a time-domain grid of {td:,.0f} nodes x {steps:,.0f} steps per window"
    return Estimate(memory, seconds, detail)


def _time_domain_certain(case, tools) -> bool:
    """The hybrid model solves in time whatever the harmonic solve gives: several tools,
    the string at rest, or Eq. 1's static peak on a sliding string
    (:func:`aotdrag.aot.models.hybrid.a_priori_reasons`, read off the case)."""
    op = case.operation
    if len(tools) > 1 or (op.axial_speed == 0 and not op.rotary_speed > 0):
        return True
    return op.axial_speed != 0 and any(
        s.mu_s > s.mu_d for s in case.wellbore.sections)


def dynamic_estimate(case, element_length: float | None = None, coupled: int = 2,
                     max_periods: int = 5000) -> Estimate:
    """``aotdrag dynamic`` of ``case``: a run, then 1 + ``coupled`` time-domain runs on a
    grid of ``element_length`` (default as :func:`aotdrag.dynamics.string.simulate`: the
    median mesh element, at most 1/40 of the wavelength)."""
    from .dynamics.string import ELEMENTS_PER_WAVELENGTH
    base = run_estimate(case)
    tools = _tools(case)
    if not tools:
        return base
    c_min, c_max = wave_speeds(case)
    f = max(t.frequency for t in tools)
    h = element_length
    if h is None:
        h = min(case.element_length, c_min / f / ELEMENTS_PER_WAVELENGTH)
    nodes = case.operation.bit_depth / h
    steps = c_max / (f * 0.9 * h)
    runs = 1 + max(int(coupled), 0)
    windows = min(MIN_WINDOWS, max_periods + 1)
    seconds = base.seconds + nodes * steps * windows * runs * DYNAMIC_SECONDS
    memory = max(base.memory, nodes * DYNAMIC_BYTES)
    return Estimate(memory, seconds, (
        f"{base.detail}; a dynamic grid of {nodes:,.0f} elements x {steps:,.0f} steps per "
        f"window x at least {windows} windows x {runs} run{'s' if runs > 1 else ''}"))


def _size(b: float) -> str:
    return f"{b / 2 ** 30:,.1f} GB" if b >= 2 ** 30 else f"{b / 2 ** 20:,.0f} MB"


def _duration(s: float) -> str:
    return f"{s / 3600:,.1f} h" if s >= 3600 else (f"{s / 60:,.0f} min" if s >= 60
                                                    else f"{s:.0f} s")


def forced(force: bool = False) -> bool:
    return bool(force) or os.environ.get(FORCE_ENV, "").strip().lower() in (
        "1", "true", "yes", "on")


def check(estimate: Estimate, force: bool = False, how: str = "--force",
          field: str = "model.element_length") -> Estimate:
    """``estimate`` if it fits the machine (memory below :data:`MEMORY_SHARE` of it, time
    below :data:`TIME_BUDGET`) or ``force`` / ``AOTDRAG_FORCE=1`` says go ahead; else an
    InputError with the estimate and how to go ahead."""
    if forced(force):
        return estimate
    total = machine_memory()
    over = []
    if estimate.memory > MEMORY_SHARE * total:
        over.append(f"about {_size(estimate.memory)} of memory (the machine has "
                    f"{_size(total)})")
    if estimate.seconds > TIME_BUDGET:
        over.append(f"at least {_duration(estimate.seconds)}")
    if not over:
        return estimate
    raise InputError(
        f"this run would take {' and '.join(over)}: {estimate.detail}. Coarsen the element "
        f"length or check the frequency; to go ahead anyway, add {how} (or set "
        f"{FORCE_ENV}=1)", field)


__all__ = ["Estimate", "check", "dynamic_estimate", "machine_memory", "mesh_elements",
           "run_estimate"]
