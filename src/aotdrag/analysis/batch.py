"""Many case files at once (``aotdrag batch``): per case the run, the broomstick and the
limits, into one long table (Parquet and CSV), resumable after a kill.

Each case is one task (local ``spawn`` processes with numba and BLAS pinned to one thread,
or a Dask cluster: the same machinery as :mod:`aotdrag.sweep`). A case's rows are written
atomically to ``DIR/.batch-parts/<name>-<hash>.parquet`` as soon as it finishes, where the
hash is the SHA-256 of the case file's bytes (and of the survey file it names): a rerun
skips the cases whose part is there with the same hash, so a killed batch resumes where it
stopped and an edited case runs again. The table ``DIR/batch.parquet`` (and
``batch.csv``) is written, atomically, only when every case is done; until then the folder
shows its previous table.

The table has one row per quantity group, ``kind`` saying which: ``run`` (the case as
given: hookload, WOB, surface torque with and without the AOTs, pumps, warning codes),
``broomstick`` (one row per bit depth, mode, friction factor and AOT state, the columns of
:func:`aotdrag.analysis.broomstick.broomstick`), ``limits`` (largest WOB with and without
the AOTs, the criterion and where it breaks), ``error`` (a case that could not be run:
its message; not kept as a part, so a fixed case runs next time).
"""

from __future__ import annotations

import hashlib
import math
from pathlib import Path

import numpy as np
import pandas as pd

from ..errors import InputError
from ..io import atomic_write

__all__ = ["COLUMNS", "PARTS", "case_hash", "case_rows", "run_batch"]

PARTS = ".batch-parts"
COLUMNS = ["case", "case_file", "case_hash", "kind", "bit_depth_m", "mode",
           "friction_factor", "aot", "pumps", "hookload_N", "hookload_without_aot_N",
           "surface_torque_N_m", "wob_N", "lockup", "not_converged", "warnings",
           "aot_solve", "max_wob_N", "max_wob_without_aot_N", "criterion", "limit_md_m", "error"]


def case_hash(path) -> str:
    """SHA-256 (hex) of the case file's bytes and of the survey file it names, if any."""
    from ..io import load_yaml
    path = Path(path)
    data = path.read_bytes()
    h = hashlib.sha256(data)
    try:
        doc = load_yaml(data.decode("utf-8", "replace"), str(path))
        survey = (doc.get("trajectory") or {}).get("file") if isinstance(doc, dict) else None
    except (InputError, ValueError, AttributeError):   # a bad file: its bytes decide
        survey = None
    if isinstance(survey, str):
        p = (path.parent / survey)
        if p.is_file():
            h.update(p.read_bytes())
    return h.hexdigest()


def _part_path(out: Path, path: Path, digest: str) -> Path:
    return out / PARTS / f"{path.stem}-{digest[:16]}.parquet"


def case_rows(path, depth_step: float = 30.0, friction_factors=None) -> pd.DataFrame:
    """The rows of one case file (module docstring): run, broomstick (every ``depth_step``
    m from the BHA to the case's bit depth, its ``broomstick:`` settings otherwise, slide
    included, with the AOTs where the pumps run), limits. Broomstick points run in this
    process (a batch spreads cases, not points)."""
    import aotdrag

    from .broomstick import WITH_SLIDE, broomstick
    from .limits import limits
    path = Path(path)
    digest = case_hash(path)
    case = aotdrag.load_case(path)
    head = {"case": case.name, "case_file": str(path), "case_hash": digest}
    rows = []
    r = aotdrag.run(case)
    op = r.operation or case.operation
    rows.append({**head, "kind": "run", "bit_depth_m": float(op.bit_depth), "mode": op.mode,
                 "friction_factor": 1.0, "aot": r.with_aot is not None,
                 "pumps": "on" if op.pumps_on else "off", "hookload_N": r.hookload,
                 "hookload_without_aot_N": r.base.hookload,
                 "surface_torque_N_m": r.surface_torque, "wob_N": r.wob,
                 "lockup": bool(r.locked_up), "not_converged": bool(r.not_converged),
                 "warnings": ";".join(sorted({w.code for w in r.warnings})),
                 "aot_solve": "solved" if r.with_aot is not None else None})
    b = case.broomstick or {}
    step = float(b.get("step") or depth_step)
    bha = sum(c.length or 0.0 for c in case.string.components)
    lo = max(float(b.get("start") or 0.0), bha + step)
    hi = float(b.get("stop") or case.operation.bit_depth)
    depths = np.arange(lo, hi + 1e-9, step) if hi > lo else np.array([hi])
    factors = friction_factors or b.get("friction_factors") or [None]
    frame = broomstick(case, depths, WITH_SLIDE, friction_factors=factors, aot=True,
                       workers=1)
    frame = frame.assign(kind="broomstick", **head)
    rows += frame.to_dict("records")
    lim = limits(case)
    rows.append({**head, "kind": "limits", "mode": lim.mode, "bit_depth_m": lim.bit_depth_m,
                 "aot": lim.has_aot, "max_wob_N": _num(lim.with_aot.wob_N),
                 "max_wob_without_aot_N": _num(lim.without_aot.wob_N),
                 "criterion": lim.with_aot.limited_by or lim.criterion,
                 "limit_md_m": _num(lim.with_aot.md_m)})
    return _typed(pd.DataFrame(rows))


def _num(x) -> float:
    return math.nan if x is None else float(x)


def _typed(frame: pd.DataFrame) -> pd.DataFrame:
    """Every column of :data:`COLUMNS`, with one dtype per column (parts concatenate and
    Parquet stores them alike)."""
    for c in COLUMNS:
        if c not in frame.columns:
            frame[c] = None
    frame = frame[COLUMNS].copy()
    for c in ("bit_depth_m", "friction_factor", "hookload_N", "hookload_without_aot_N",
              "surface_torque_N_m", "wob_N", "max_wob_N", "max_wob_without_aot_N",
              "limit_md_m"):
        frame[c] = pd.to_numeric(frame[c], errors="coerce").astype(float)
    for c in ("aot", "lockup", "not_converged"):
        frame[c] = frame[c].astype("boolean")
    for c in ("case", "case_file", "case_hash", "kind", "mode", "pumps", "warnings",
              "aot_solve", "criterion", "error"):
        frame[c] = frame[c].astype("string")
    return frame


def _task(path, part, depth_step):
    """One case: its rows, written to ``part`` (atomically); an error row otherwise (not
    written). Returns the frame."""
    try:
        frame = case_rows(path, depth_step)
    except (InputError, OSError, ValueError) as exc:
        return _typed(pd.DataFrame([{"case": Path(path).stem, "case_file": str(path),
                                     "kind": "error", "error": str(exc)}]))
    atomic_write(part, lambda tmp: frame.to_parquet(tmp, index=False))
    return frame


def run_batch(paths, out, *, scheduler=None, workers=None, progress=None,
              depth_step: float = 30.0) -> pd.DataFrame:
    """Run every case file of ``paths`` into ``out`` (module docstring) and return the
    table. ``scheduler``: a Dask scheduler address or ``Client``; otherwise ``workers``
    local processes (default every core; 1: this process). ``progress(done, total)`` in
    cases (those found done count at once)."""
    from ..sweep import default_workers
    paths = [Path(p) for p in paths]
    if not paths:
        raise InputError("no case files", "CASE")
    for p in paths:
        if not p.is_file():
            raise InputError(f"no case file {p}", "CASE")
    out = Path(out)
    (out / PARTS).mkdir(parents=True, exist_ok=True)
    todo, frames = [], {}
    for k, p in enumerate(paths):
        part = _part_path(out, p, case_hash(p))
        if part.is_file():
            frames[k] = pd.read_parquet(part)
        else:
            todo.append((k, p, part))
    total = len(paths)
    if progress is not None:
        progress(len(frames), total)
    n_work = default_workers() if workers is None else max(int(workers), 1)
    if scheduler is None and (n_work == 1 or len(todo) <= 1):
        for k, p, part in todo:
            frames[k] = _task(p, part, depth_step)
            if progress is not None:
                progress(len(frames), total)
    else:
        for k, frame in _parallel(todo, depth_step, scheduler, n_work):
            frames[k] = frame
            if progress is not None:
                progress(len(frames), total)
    table = pd.concat([frames[k] for k in sorted(frames)], ignore_index=True)
    table = _typed(table)
    atomic_write(out / "batch.parquet", lambda tmp: table.to_parquet(tmp, index=False))
    atomic_write(out / "batch.csv", lambda tmp: table.to_csv(tmp, index=False))
    return table


def _parallel(todo, depth_step, scheduler, n_work):
    """(index, frame) per case as they finish, on local processes or a Dask cluster
    (:func:`aotdrag.sweep.map_tasks`)."""
    from ..sweep import map_tasks
    tasks = [(str(p), str(part), depth_step) for _, p, part in todo]
    for j, frame in map_tasks(_task, tasks, workers=n_work, scheduler=scheduler):
        yield todo[j][0], frame
