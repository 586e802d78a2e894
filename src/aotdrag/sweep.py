"""The one sweep path: many operations of one case (bit depths, modes, friction factors,
WOBs), run with continuation, on every core or on a Dask cluster.

Every analysis that runs the model over many points (broomstick, limits, the optimiser,
the Fig. 13 sweep, calibration, the app's bit-depth slider, ``aotdrag batch``) goes
through :class:`Continuation` (in order, in this process) or :func:`sweep` (a list of
points, in parallel).

Continuation: the points are put in neighbour order (bit depth, mode, friction factor,
WOB, rpm) whatever order they are given in, and each point is started from the nearest
point already solved (same mode and friction factor, nearest bit depth; else the same
mode at another factor): the AOT model's warm start and the contact force its coupling
settled on (``model.run(..., warm_start=)``, :class:`aotdrag.model.SweepStart`). The
mesh of a bit depth is built once and reused for every mode and friction factor
(:func:`aotdrag.model.with_friction_factor`), the per-factor case once. A warm start
changes where the iterations begin, not where they end: a point's answer does not depend
on the order of the sweep beyond the solver tolerance (``tests/test_sweep.py``: forward,
reversed, shuffled and single points).

Reduced (``aot_sweep="reduced"``, :mod:`aotdrag.sweep_reduced`, ``docs/sweep.md``): along
each curve (the points that differ in bit depth only) the AOT model is solved where an
a-posteriori error estimate asks for it and the depths between get the T&D with the AOTs'
friction change interpolated; each answer says which (``aot_solve``). A curve is never
split over processes, and each continues from its own solves only.

Parallel: the points in neighbour order are cut into contiguous chunks (so continuation
still works inside a chunk), run in ``spawn`` processes (one per core by default) with
numba and BLAS pinned to one thread each (nothing oversubscribes), or on a Dask cluster
(``scheduler``: the address of a ``dask.distributed`` scheduler, or a ``Client``). Ctrl-C
cancels the chunks not started and terminates the worker processes this module started.
"""

from __future__ import annotations

import contextlib
import contextvars
import dataclasses
import inspect
import math
import os
import uuid
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from . import model
from .errors import InputError
from .sweep_reduced import AOT_SWEEPS, REDUCTION, curves, reduced_sweep
from .tnd.operations import Operation

__all__ = ["AOT_SWEEPS", "PINNED_THREADS", "Continuation", "SweepPoint", "counting",
           "default_workers", "map_tasks", "neighbour_order", "point_summary", "sweep"]

#: Called (no arguments) after every point a :class:`Continuation` runs in this context:
#: how a command shows the progress of an analysis that does not know its count ahead
#: (a root finder) without threading a callback through it.
_ON_RUN: contextvars.ContextVar = contextvars.ContextVar("aotdrag_sweep_on_run", default=None)


@contextlib.contextmanager
def counting(callback: Callable[[], None]):
    """Within the block, ``callback()`` after every model run of the sweep path in this
    thread (e.g. a progress reporter's tick)."""
    token = _ON_RUN.set(callback)
    try:
        yield
    finally:
        _ON_RUN.reset(token)

#: Environment of a worker process: one thread each for numba, OpenMP and the BLAS
#: libraries, so that N processes on N cores do not start N x N threads.
PINNED_THREADS = {"NUMBA_NUM_THREADS": "1", "OMP_NUM_THREADS": "1",
                  "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
                  "VECLIB_MAXIMUM_THREADS": "1", "NUMEXPR_NUM_THREADS": "1"}
#: Codes of a warm-started point on which :class:`Continuation` runs the point again cold
#: (and keeps the cold answer, a single run's): the solve did not converge, or a model fell
#: back to a cruder one.
RETRY_COLD = frozenset({"not_converged", "aot_model_fallback"})
#: Warm starts a curve of the reduced sweep keeps: all its solves (a refinement's depth
#: starts from the nearest solve above it, however old).
REDUCED_STARTS = 100_000
#: Bytes of meshes the reduced sweep keeps (its rounds come back to every depth: the
#: first solves, the surpluses, the refinements, the points between, each round in depth
#: order; 1.6 MB a mesh of 6,600 elements, so a 6.5 km curve at 1 m elements, 206 depths,
#: is meshed once instead of 2.5 times: benchmarks/README.md, "Meshes kept").
REDUCED_MESH_BYTES = 512 * 2**20
#: Tasks per worker of a reduced sweep at most (one curve a task).
REDUCED_TASKS_PER_WORKER = 8
#: Chunks per worker: more chunks balance the load and refresh the progress more often;
#: fewer keep more neighbours together for continuation.
CHUNKS_PER_WORKER = 2
#: A sweep with fewer points per worker than this runs in this process: spawning a
#: process and importing aotdrag there (about a second) costs more than it saves.
MIN_POINTS_PER_WORKER = 8


@dataclass(frozen=True)
class SweepPoint:
    """One point of a sweep: an operation of the case and a friction factor (a multiplier
    of every section's friction; None: as given). ``label`` is carried to the summary."""

    operation: Operation
    friction_factor: float | None = None
    label: object = None

    @property
    def factor(self) -> float:
        return 1.0 if self.friction_factor is None else float(self.friction_factor)


def neighbour_order(points: Sequence[SweepPoint]) -> list[int]:
    """Indices of ``points`` in neighbour order: by bit depth, mode, friction factor, WOB,
    rpm (each depth's mesh is built once for all its points, and each point finds its
    neighbour at the depth before in the same mode and factor)."""
    def key(k):
        p = points[k]
        op = p.operation
        return (op.bit_depth, op.mode, bool(op.pumps_on), p.factor, op.wob, op.rpm,
                op.rop, k)
    return sorted(range(len(points)), key=key)


def _run_parameters() -> frozenset:
    try:
        return frozenset(inspect.signature(model.run).parameters)
    except (TypeError, ValueError):
        return frozenset()


_RUN_PARAMETERS = _run_parameters()


def _takes_warm_start() -> bool:
    return "warm_start" in _RUN_PARAMETERS


class Continuation:
    """Run points of one case in any order, each warm-started from the nearest point solved
    before it (same mode and friction factor, nearest bit depth and WOB; else the same mode
    at another factor), with the per-factor case and per-depth mesh built once.

    ``run(operation, friction_factor=None)`` returns the :class:`aotdrag.model.Result`.
    ``warm=False`` switches the warm starts off (each point cold, as a single run).
    ``starts``: warm starts kept per mode and factor (default :attr:`STARTS`).
    ``meshes``: another Continuation of the same case whose per-factor cases and per-depth
    meshes this one shares (its warm starts stay its own: the reduced sweep's curves,
    :mod:`aotdrag.sweep_reduced`, each continue on their own and build each mesh once).
    """

    #: Bit depths whose mesh is kept (the sweep moves in depth: the last few suffice).
    MESHES = 4
    #: ... and at most this many bytes of them (0: no bound but :attr:`MESHES`).
    MESH_BYTES = 0
    #: Warm starts kept per mode and friction factor (the latest: in neighbour order the
    #: nearest; a root finder's bracket stays within them).
    STARTS = 16

    def __init__(self, case, warm: bool = True, meshes: Continuation | None = None,
                 starts: int | None = None):
        self.case = case
        if starts is not None:          # warm starts kept per mode and factor
            self.STARTS = int(starts)
        if meshes is not None:          # the cache is the other's: so is its size
            self.MESHES, self.MESH_BYTES = meshes.MESHES, meshes.MESH_BYTES
        self.warm = bool(warm) and _takes_warm_start()
        self._cases: dict = {} if meshes is None else meshes._cases
        self._starts: dict = {}    # (factor, mode) -> [(bit_depth, wob, warm_start)]
        self._meshes: dict = {} if meshes is None else meshes._meshes   # depth -> {ff: mesh}
        self._mesh_bytes: dict = {} if meshes is None else meshes._mesh_bytes   # depth -> B
        self.runs = 0

    def mesh_at(self, bit_depth: float, friction_factor=None):
        """The case's mesh at ``bit_depth`` with every section's friction times
        ``friction_factor``: placed once per depth, scaled per factor
        (:func:`aotdrag.model.with_friction_factor`, the same mesh bit for bit)."""
        key = round(float(bit_depth), 9)
        ff = None if friction_factor is None or float(friction_factor) == 1.0 else \
            float(friction_factor)
        per = self._meshes.get(key)
        if per is None:
            mesh = model.mesh_of(self.case, float(bit_depth))
            size = _nbytes(mesh)
            while self._meshes and (len(self._meshes) >= self.MESHES or (
                    self.MESH_BYTES and sum(self._mesh_bytes.values()) + size
                    > self.MESH_BYTES)):
                old = next(iter(self._meshes))
                self._meshes.pop(old)
                self._mesh_bytes.pop(old, None)
            per = self._meshes[key] = {None: mesh}
            self._mesh_bytes[key] = size
        m = per.get(ff)
        if m is None:
            m = per[ff] = model.with_friction_factor(per[None], ff)
        return m

    def case_at(self, friction_factor=None):
        """The case with every section's friction times ``friction_factor`` (one object per
        factor, so the mesh cache of :func:`aotdrag.model.mesh_of` hits across points)."""
        ff = None if friction_factor is None or float(friction_factor) == 1.0 else \
            float(friction_factor)
        c = self._cases.get(ff)
        if c is None:
            c = self.case if ff is None else self.case.replace(
                wellbore=self.case.wellbore.with_friction(ff))
            self._cases[ff] = c
        return c

    def _nearest(self, factor, op):
        def pick(entries):
            if not entries:
                return None
            # from above when there is a start above: moved up (the string shortened) the
            # frequency-domain solve is slow or does not converge where the start from
            # above is quick (issue-24 lateral, slide: from 30-60 m below 0.9-2.2 s a point,
            # from 60-240 m above 0.13-0.29 s; 4 of 4 non-convergences seen were starts
            # from below)
            return min(entries, key=lambda e: (e[0] > op.bit_depth + 1e-9,
                                               abs(e[0] - op.bit_depth),
                                               abs(e[1] - op.wob)))[2]
        start = pick(self._starts.get((factor, op.mode, op.pumps_on)))
        if start is None:
            others = [e for (f, m, p), v in self._starts.items()
                      if m == op.mode and p == op.pumps_on for e in v]
            start = pick(others)
        return start

    def run(self, operation: Operation | None = None, friction_factor=None, *,
            bit_depth: float | None = None, case=None):
        """:func:`aotdrag.model.run` of ``operation`` (default: the case's, at
        ``bit_depth`` if given) at ``friction_factor``, warm-started from the nearest point
        solved before. ``case``: a variant of the case for this point (another AOT force,
        as Fig. 13's sweep; same string and hole), warm-started all the same."""
        base = self.case_at(friction_factor) if case is None else case
        op = base.operation if operation is None else operation
        if bit_depth is not None:
            op = dataclasses.replace(op, bit_depth=float(bit_depth))
        factor = 1.0 if friction_factor is None else float(friction_factor)
        kw = {}
        if self.warm:
            start = self._nearest(factor, op)
            if start is not None:
                kw["warm_start"] = start
        if case is None and "mesh" in _RUN_PARAMETERS:
            kw["mesh"] = self.mesh_at(op.bit_depth, friction_factor)
        res = model.run(base, operation=op, **kw)
        if "warm_start" in kw and any(w.code in RETRY_COLD for w in res.warnings):
            # a start from a neighbour can lead the frequency-domain solve astray where the
            # cold start does not (issue-24 lateral: a slide point warm-started from 120 m
            # deeper did not converge, cold it did): the single run's answer stands
            res = model.run(base, operation=op,
                            **{k: v for k, v in kw.items() if k != "warm_start"})
        self.runs += 1
        hook = _ON_RUN.get()
        if hook is not None:
            hook()
        ws = getattr(res, "warm_start", None)
        if self.warm and ws is not None:
            kept = self._starts.setdefault((factor, op.mode, op.pumps_on), [])
            kept.append((float(op.bit_depth), float(op.wob), ws))
            if len(kept) > self.STARTS:     # each holds arrays of the mesh's size
                del kept[0]
        return res


def _nbytes(mesh) -> int:
    """The bytes of a mesh's arrays (what a mesh cache holds)."""
    return int(sum(v.nbytes for v in vars(mesh).values() if isinstance(v, np.ndarray)))


def point_summary(result, point: SweepPoint | None = None) -> dict:
    """What a sweep keeps of a point (small and picklable, for the parent process): the
    hookload, WOB, surface torque (SI), the pumps, whether the AOTs acted, the warning
    codes, ``lockup`` (the string needs a push or has no static solution) and
    ``not_converged`` kept apart, with the MD of the first of each; ``aot_solve`` how the
    answer with the AOTs was obtained (``solved``, ``interpolated`` by the reduced sweep;
    empty without the AOTs)."""
    def first_md(code):
        for w in result.warnings:
            if w.code == code:
                return math.nan if w.md_m is None else float(w.md_m)
        return math.nan
    op = result.operation or result.case.operation
    codes = sorted({w.code for w in result.warnings})
    out = {"bit_depth_m": float(op.bit_depth), "mode": op.mode,
           "friction_factor": 1.0 if point is None else point.factor,
           "aot": result.with_aot is not None, "pumps": "on" if op.pumps_on else "off",
           "hookload_N": float(result.hookload), "surface_torque_N_m":
           float(result.surface_torque), "wob_N": float(result.wob),
           "hookload_without_aot_N": float(result.base.hookload),
           "surface_torque_without_aot_N_m": float(result.base.surface_torque),
           "lockup": bool(result.locked_up), "lockup_md_m": first_md("lockup"),
           "not_converged": bool(result.not_converged),
           "not_converged_md_m": first_md("not_converged"), "warnings": ";".join(codes),
           "aot_solve": getattr(result, "aot_solve", "solved")
           if result.with_aot is not None else ""}
    if point is not None and point.label is not None:
        out["label"] = point.label
    return out


def default_workers() -> int:
    """The cores this process may use."""
    try:
        return max(len(os.sched_getaffinity(0)), 1)
    except AttributeError:     # not Linux
        return max(os.cpu_count() or 1, 1)


def _run_chunk(case, points, reduce, warm=True):
    """Run ``points`` (in neighbour order) with one :class:`Continuation`; ``reduce(result,
    point)`` of each, or the results themselves when ``reduce`` is None."""
    cont = Continuation(case, warm=warm)
    out = []
    for p in points:
        r = cont.run(p.operation, p.friction_factor)
        out.append(r if reduce is None else reduce(r, p))
    return out


def _chunks(order: list[int], n_chunks: int) -> list[list[int]]:
    n_chunks = max(1, min(n_chunks, len(order)))
    size = math.ceil(len(order) / n_chunks)
    return [order[k:k + size] for k in range(0, len(order), size)]


@contextlib.contextmanager
def _pinned_environment():
    """While worker processes are spawned: the environment of :data:`PINNED_THREADS` (a
    spawned child copies the parent's environment; the parent's own libraries read theirs
    at import, long before), and a bare ``__main__``, so that a child does not run the
    parent's main script again (a Streamlit page, a test runner's script: the workers
    need only aotdrag)."""
    import sys
    import types
    saved = {k: os.environ.get(k) for k in PINNED_THREADS}
    os.environ.update(PINNED_THREADS)
    main = sys.modules.get("__main__")
    sys.modules["__main__"] = types.ModuleType("__main__")
    try:
        yield
    finally:
        if main is not None:
            sys.modules["__main__"] = main
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def sweep(case, points: Iterable[SweepPoint], *, workers: int | None = None,
          scheduler=None, progress: Callable[[int, int], None] | None = None,
          reduce: Callable | None = point_summary, warm: bool = True,
          aot_sweep: str = "exact", reduction=None) -> list:
    """Run every point of ``points`` on ``case``; the answers in the order given.

    Parameters
    ----------
    case : Case
    points : iterable of SweepPoint (or Operation: friction as given)
    workers : int, optional
        Processes (default: every core, :func:`default_workers`; 1: this process only).
        Small sweeps (fewer than :data:`MIN_POINTS_PER_WORKER` points per worker) run here.
    scheduler : str or dask.distributed.Client, optional
        Run the chunks on this Dask cluster instead of local processes.
    progress : callable, optional
        ``progress(done, total)`` in points, called as chunks finish (per point in this
        process).
    reduce : callable, optional
        ``reduce(result, point)`` applied where the point ran (default
        :func:`point_summary`, a small dict); None keeps the full
        :class:`~aotdrag.model.Result` (in this process only: it holds the mesh).
    warm : bool
        Continuation (warm starts from the neighbour); False runs every point cold.
    aot_sweep : {"exact", "reduced"}
        ``exact``: the AOT model solved at every point. ``reduced``: along each curve (the
        points that differ in bit depth only) solved where an error estimate asks for it
        and predicted between (:mod:`aotdrag.sweep_reduced`; each answer's ``aot_solve``
        says which); a curve is never split over processes, so the answers do not depend
        on ``workers``.
    reduction : :class:`aotdrag.sweep_reduced.Reduction`, optional
        Tolerance of the reduced sweep (default :data:`~aotdrag.sweep_reduced.REDUCTION`).
    """
    pts = [p if isinstance(p, SweepPoint) else SweepPoint(p) for p in points]
    if not pts:
        return []
    for p in pts:
        if not isinstance(p.operation, Operation):
            raise InputError(f"a sweep point needs an Operation, got {p.operation!r}",
                             "sweep.points")
    if aot_sweep not in AOT_SWEEPS:
        raise InputError(f"aot_sweep must be one of {', '.join(AOT_SWEEPS)}, got "
                         f"{aot_sweep!r}", "aot_sweep")
    order = neighbour_order(pts)
    total = len(pts)
    out: list = [None] * total
    n_work = default_workers() if workers is None else max(int(workers), 1)
    local = scheduler is None and (n_work == 1 or total < MIN_POINTS_PER_WORKER * n_work)
    if aot_sweep == "reduced":
        return _reduced(case, pts, n_work, scheduler, progress, reduce, warm,
                        reduction or REDUCTION, local or reduce is None)
    if local or reduce is None:
        cont = Continuation(case, warm=warm)
        for done, k in enumerate(order, 1):
            r = cont.run(pts[k].operation, pts[k].friction_factor)
            out[k] = r if reduce is None else reduce(r, pts[k])
            if progress is not None:
                progress(done, total)
        return out
    chunks = _chunks(order, _task_count(scheduler, n_work))
    tasks = [(case, [pts[k] for k in idx], reduce, warm) for idx in chunks]
    return _gather(_run_chunk, tasks, chunks, total, n_work, scheduler, progress)


def _task_count(scheduler, n_work) -> int:
    """Tasks of a parallel sweep: :data:`CHUNKS_PER_WORKER` per worker (the cluster's, or
    ``n_work`` local processes)."""
    return CHUNKS_PER_WORKER * (_dask_workers(scheduler, n_work) if scheduler is not None
                                else n_work)


def _gather(fn, tasks, index_lists, total, n_work, scheduler, progress):
    """Run ``fn`` over ``tasks`` (:func:`map_tasks`), task c answering the points
    ``index_lists[c]`` in order; the answers in point order, ``progress(done, total)``
    as tasks finish."""
    out: list = [None] * total
    done = 0
    for c, answers in map_tasks(fn, tasks, workers=n_work, scheduler=scheduler):
        for k, a in zip(index_lists[c], answers):
            out[k] = a
        done += len(index_lists[c])
        if progress is not None:
            progress(done, total)
    return out


#: The meshes of the last reduced sweep this process ran a task of: ``(sweep id, the
#: Continuation holding them)``. A worker that runs several tasks of one sweep (curves of
#: the same depths) meshes each depth once, not once per task.
_PROCESS_MESHES: list = [None, None]


def _run_reduced(case, points, reduce, warm=True, reduction=REDUCTION, progress=None,
                 sweep_id=None):
    """The reduced sweep of ``points`` (whole curves) with a Continuation per curve;
    ``sweep_id``: the meshes are shared with this process's other tasks of that sweep."""
    def continuation(shared):
        if shared is None and sweep_id is not None and _PROCESS_MESHES[0] == sweep_id:
            shared = _PROCESS_MESHES[1]
        cont = Continuation(case, warm=warm, meshes=shared, starts=REDUCED_STARTS)
        if shared is None:
            cont.MESHES, cont.MESH_BYTES = 1 << 30, REDUCED_MESH_BYTES
            if sweep_id is not None:
                _PROCESS_MESHES[:] = [sweep_id, cont]
        return cont
    return reduced_sweep(case, points, continuation,
                         reduction=reduction, reduce=reduce, progress=progress)


def _reduced(case, pts, n_work, scheduler, progress, reduce, warm, reduction, local):
    """:func:`sweep` with ``aot_sweep="reduced"``: here, or whole curves per task (one
    curve a task, up to :data:`REDUCED_TASKS_PER_WORKER` a worker, the largest first)."""
    if local:
        return _run_reduced(case, pts, reduce, warm, reduction, progress)
    groups = sorted(curves(pts), key=lambda g: -len(g))
    # curves differ in cost (every depth of a resonant curve is solved), so small tasks
    # balance the workers; a worker's tasks of one sweep share their meshes (sweep_id)
    workers = _task_count(scheduler, n_work) // CHUNKS_PER_WORKER
    tasks_idx: list[list[int]] = [[] for _ in range(
        min(len(groups), REDUCED_TASKS_PER_WORKER * workers))]
    for g in groups:             # each curve to the task with the fewest points so far
        min(tasks_idx, key=len).extend(g)
    sweep_id = uuid.uuid4().hex
    tasks = [(case, [pts[k] for k in idx], reduce, warm, reduction, None, sweep_id)
             for idx in tasks_idx]
    return _gather(_run_reduced, tasks, tasks_idx, len(pts), n_work, scheduler, progress)


def map_tasks(fn: Callable, tasks: Sequence[tuple], *, workers: int | None = None,
              scheduler=None):
    """``fn(*task)`` for every task, yielding ``(index, answer)`` as each finishes: on a
    Dask cluster (``scheduler``: address or ``Client``), else in ``workers`` spawned local
    processes (default every core) with :data:`PINNED_THREADS`. Ctrl-C (or any exception
    in the consumer) cancels what has not started and ends the processes started here.
    ``fn`` and the tasks must pickle (a module-level function)."""
    if not tasks:
        return
    if scheduler is not None:
        yield from _dask_map(fn, tasks, scheduler)
        return
    n_work = default_workers() if workers is None else max(int(workers), 1)
    yield from _process_map(fn, tasks, n_work)


def _process_map(fn, tasks, n_work):
    """(index, answer) per task as they finish, from spawned local processes."""
    import multiprocessing as mp
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    ctx = mp.get_context("spawn")
    with _pinned_environment():
        pool = ProcessPoolExecutor(max_workers=min(n_work, len(tasks)), mp_context=ctx)
        try:
            # the processes start as the tasks are queued: under the pinned environment
            futures = {pool.submit(fn, *t): k for k, t in enumerate(tasks)}
        except BaseException:
            _terminate(pool)
            raise
    pending = set(futures)
    try:
        while pending:
            finished, pending = wait(pending, timeout=0.5, return_when=FIRST_COMPLETED)
            for f in finished:
                yield futures[f], f.result()
    except BaseException:
        _terminate(pool)
        raise
    pool.shutdown(wait=True)


def _terminate(pool):
    """Cancel what has not started and end the worker processes this pool started (Ctrl-C:
    no orphan keeps computing): terminate, and kill what is still there after 5 s."""
    procs = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    # and any the pool's manager thread started meanwhile
    procs += [p for p in (getattr(pool, "_processes", None) or {}).values() if p not in procs]
    for p in procs:
        if p.is_alive():
            p.terminate()
    for p in procs:
        p.join(timeout=5)
        if p.is_alive():
            p.kill()
            p.join(timeout=5)


def _client(scheduler):
    from dask.distributed import Client
    if isinstance(scheduler, Client):
        return scheduler, False
    return Client(scheduler), True


def _dask_workers(scheduler, default):
    try:
        client, own = _client(scheduler)
    except (OSError, TimeoutError, ValueError) as exc:   # an address that does not answer
        raise InputError(f"cannot reach the Dask scheduler {scheduler!r}: {exc}",
                         "--scheduler") from None
    try:
        n = len(client.scheduler_info().get("workers", {}))
    finally:
        if own:
            client.close()
    return max(n, 1) if n else default


def _dask_map(fn, tasks, scheduler):
    """(index, answer) per task as they finish, from a Dask cluster."""
    from dask.distributed import as_completed
    client, own = _client(scheduler)
    try:
        futures = {}
        for k, t in enumerate(tasks):
            f = client.submit(fn, *t, pure=False)
            futures[f.key] = (f, k)
        try:
            for f in as_completed([f for f, _ in futures.values()]):
                yield futures[f.key][1], f.result()
        except BaseException:
            client.cancel([f for f, _ in futures.values()])
            raise
    finally:
        if own:
            client.close()
