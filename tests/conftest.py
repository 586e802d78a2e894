import os
import resource
import time

import pytest

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

# Hypothesis in `make test` is derandomised: the same examples on every run and machine
# (a failure reproduces); `HYPOTHESIS_PROFILE=explore` draws fresh ones.
from hypothesis import settings

settings.register_profile("ci", derandomize=True, deadline=None, print_blob=True)
settings.register_profile("explore", deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


# `make test` runs on every core (pytest-xdist, `-n auto --dist loadgroup`). "Every core" is
# the cores this process may use, as the library's own process pools count them, not
# psutil's physical cores (xdist's default when psutil is there).
@pytest.hookimpl(optionalhook=True)       # a venv without pytest-xdist still runs
def pytest_xdist_auto_num_workers(config):
    if os.environ.get("PYTEST_XDIST_AUTO_NUM_WORKERS"):
        return None          # xdist's own reading of it
    from aotdrag.sweep import default_workers
    return default_workers()


# Under `--dist loadgroup` each file runs on one worker (as `--dist loadfile`): its
# module-scoped fixtures (a bundled case solved, a report built, a command run as a
# subprocess) and lru_caches are built once, not once per worker, and the timing-sensitive
# signal tests of test_interrupts.py run one after another. The tests that start the app's
# server on a port share one group across files: a free port is picked, closed, then bound
# by the server, and a test asserts its port is free again once the server stopped.
SERVERS = "app server on a port"
SERVER_TESTS = ("test_browser.py::", "test_interrupts.py::test_app_stopped_leaves_")


def pytest_collection_modifyitems(config, items):
    for item in items:
        if any(item.iter_markers("xdist_group")):
            continue
        where = f"{item.path.name}::{item.name}"
        group = SERVERS if where.startswith(SERVER_TESTS) else item.path.name
        item.add_marker(pytest.mark.xdist_group(group))


# `pytest --cpu-times PATH`: each test's CPU seconds (this process and the children it
# waited for, such as a CLI run as a subprocess) and wall seconds (setup + call + teardown)
# to PATH as TSV, for the suite's numbers in benchmarks/README.md. CPU time is what a test
# costs; on a machine shared with other work its wall time is mostly waiting.
def pytest_addoption(parser):
    parser.addoption("--cpu-times", metavar="PATH", default=None,
                     help="write each test's CPU and wall seconds to PATH (TSV)")


def _cpu() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


_CPU_START = pytest.StashKey[float]()
_ROWS: dict[str, list[float]] = {}      # nodeid: [cpu s, wall s]
_T0 = time.monotonic()


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item, nextitem):
    item.stash[_CPU_START] = _cpu()
    yield


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    if call.when == "teardown" and item.config.getoption("cpu_times"):
        item.user_properties.append(("cpu_s", _cpu() - item.stash[_CPU_START]))
    yield


def pytest_runtest_logreport(report):
    row = _ROWS.setdefault(report.nodeid, [0.0, 0.0])
    row[1] += report.duration
    row[0] += sum(v for k, v in report.user_properties if k == "cpu_s")


def pytest_sessionfinish(session):
    path = session.config.getoption("cpu_times")
    if not path or hasattr(session.config, "workerinput"):
        return
    with open(path, "w") as f:
        f.write(f"# session wall {time.monotonic() - _T0:.1f} s, {len(_ROWS)} tests, "
                f"sum cpu {sum(r[0] for r in _ROWS.values()):.1f} s, "
                f"sum wall {sum(r[1] for r in _ROWS.values()):.1f} s\ncpu_s\twall_s\ttest\n")
        f.writelines(f"{cpu:.2f}\t{wall:.2f}\t{nodeid}\n" for nodeid, (cpu, wall)
                     in sorted(_ROWS.items(), key=lambda kv: -kv[1][0]))
