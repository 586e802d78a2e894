"""The import layers of DESIGN.md, checked on the source with ``ast``.

physics (friction, aot, survey, wellbore, drillstring, tnd, dynamics, study, fielddata)
→ case → model → analysis → plots → report → cli / app. A module never imports one of a
higher layer (function-level imports included: they are cycles in waiting); typer lives
only in ``cli/``, streamlit only in ``app/``; no import cycles; no module over ~700 lines;
no ``_private`` name (or module) of one package imported or used from another.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "aotdrag"
MAX_LINES = 700

#: Violations being removed by work in progress; each entry must still be a violation
#: (a stale one fails), so the list can only shrink.
KNOWN_UPWARD: set = set()
KNOWN_LONG: set = set()

#: Layer of each top-level module / package of aotdrag (higher may import lower).
LAYERS = {
    "errors": 0, "units": 0, "io": 0, "data": 0,
    "friction": 1, "aot": 1, "survey": 1, "wellbore": 1, "drillstring": 1, "tnd": 1,
    "dynamics": 1, "study": 1, "fielddata": 1, "catalog": 1,
    "case": 2, "guards": 2, "case_trajectory": 2, "case_mud": 2, "case_limits": 2,
    "model": 3, "budget": 3, "sweep": 3, "sweep_reduced": 3,
    "analysis": 4,
    "plots": 5,
    "report": 6,
    "cli": 7, "app": 7,
}


def _modules():
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC).with_suffix("")
        parts = list(rel.parts)
        is_pkg = parts[-1] == "__init__"
        if is_pkg:
            parts = parts[:-1]
        yield path, ["aotdrag", *parts], is_pkg


def _imports(path, name, is_pkg):
    """Absolute names of the aotdrag modules (and outside packages) ``path`` imports."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = name if is_pkg else name[:-1]
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[:len(package) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            if mod == "aotdrag" or (node.level and not node.module):
                # `from . import aot`: the names are submodules (or root attributes).
                found += [f"{mod}.{a.name}" for a in node.names]
            else:
                found.append(mod)
    return found


def _layer(module: str):
    parts = module.split(".")
    if parts[0] != "aotdrag":
        return None
    if len(parts) == 1:
        return 0
    return LAYERS.get(parts[1])


def _graph():
    graph = {}
    for path, name, is_pkg in _modules():
        mod = ".".join(name)
        if mod == "aotdrag":
            continue  # the root's lazy __getattr__ entry points (load_case, run)
        graph[mod] = (path, _imports(path, name, is_pkg))
    return graph


def test_every_top_level_module_has_a_layer():
    missing = sorted({".".join(n[:2]) for _, n, _ in _modules()
                      if len(n) > 1 and n[1] not in LAYERS})
    assert not missing, f"add these to LAYERS: {missing}"


def test_no_module_imports_a_higher_layer():
    bad = []
    for mod, (_, imports) in _graph().items():
        own = _layer(mod)
        for imp in imports:
            other = _layer(imp)
            if other is not None and other > own:
                bad.append((mod, imp))
    new = sorted(set(bad) - KNOWN_UPWARD)
    assert not new, "\n".join(f"{m} imports {i} (a higher layer)" for m, i in new)
    stale = KNOWN_UPWARD - set(bad)
    assert not stale, f"fixed: remove from KNOWN_UPWARD: {sorted(stale)}"


@pytest.mark.parametrize("package, home", [("typer", "cli"), ("streamlit", "app")])
def test_framework_lives_in_its_package(package, home):
    bad = [mod for mod, (_, imports) in _graph().items()
           if mod.split(".")[1] != home
           and any(i == package or i.startswith(package + ".") for i in imports)]
    assert not bad, f"{package} imported outside {home}/: {bad}"


def test_no_import_cycles():
    graph = {m: [i for i in imps if i in _graph_names] for m, (_, imps) in _graph().items()}
    # a package import (aotdrag.tnd) does not run its siblings: edges go to modules only
    state, stack, cycles = {}, [], []

    def visit(m):
        state[m] = 1
        stack.append(m)
        for n in graph.get(m, ()):
            if state.get(n) == 1:
                cycles.append(stack[stack.index(n):] + [n])
            elif n not in state:
                visit(n)
        stack.pop()
        state[m] = 2

    for m in graph:
        if m not in state:
            visit(m)
    assert not cycles, "\n".join(" → ".join(c) for c in cycles)


_graph_names = {".".join(n) for _, n, _ in _modules()} - {"aotdrag"}


def _package(name: list) -> str:
    """The top-level package (or root module) of aotdrag a module belongs to."""
    return name[1] if len(name) > 1 else ""


def _private(parts) -> list:
    return [p for p in parts if p.startswith("_") and not p.startswith("__")]


def _private_uses(path, name, is_pkg):
    """``(used, line)`` of every ``_private`` name of another aotdrag package that
    ``path`` imports (``from ..model import _x``, ``from ..cli._common import y``) or
    reads off a module it imported (``plan_mod._x``)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = name if is_pkg else name[:-1]
    own = _package(name)
    bound, found = {}, []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[:len(package) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            parts = mod.split(".")
            if parts[0] != "aotdrag":
                continue
            for a in node.names:
                full = f"{mod}.{a.name}"
                if full in _graph_names:
                    bound[a.asname or a.name] = full
                if _package(parts) != own and _private(parts[1:] + [a.name]):
                    found.append((full, node.lineno))
        elif isinstance(node, ast.Import):
            for a in node.names:
                parts = a.name.split(".")
                if a.name in _graph_names:
                    bound[a.asname or a.name] = a.name
                    if _package(parts) != own and _private(parts[1:]):
                        found.append((a.name, node.lineno))
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) \
                and node.value.id in bound and _private([node.attr]):
            target = bound[node.value.id]
            if _package(target.split(".")) != own:
                found.append((f"{target}.{node.attr}", node.lineno))
    return found


def test_no_private_name_crosses_a_package():
    bad = [f"{'.'.join(name)}:{line} uses {used}" for path, name, is_pkg in _modules()
           for used, line in _private_uses(path, name, is_pkg)]
    assert not bad, "make these public or keep them home:\n" + "\n".join(bad)


def test_no_module_is_over_700_lines():
    long = {str(p.relative_to(SRC)): n for p, _, _ in _modules()
            if (n := len(p.read_text(encoding="utf-8").splitlines())) > MAX_LINES}
    new = {k: v for k, v in long.items() if k not in KNOWN_LONG}
    assert not new, f"split these (lines): {new}"
    stale = KNOWN_LONG - set(long)
    assert not stale, f"split: remove from KNOWN_LONG: {sorted(stale)}"


def test_the_checker_sees_a_violation(tmp_path):
    """The checker itself: an upward and a relative import are resolved as such; a
    private name of another package is seen, one of its own package is not."""
    f = tmp_path / "x.py"
    f.write_text("from ..model import run\nfrom . import buckling\nimport typer\n")
    imps = _imports(f, ["aotdrag", "tnd", "x"], False)
    assert imps == ["aotdrag.model", "aotdrag.tnd.buckling", "typer"]
    assert _layer(imps[0]) > _layer("aotdrag.tnd.x")
    g = tmp_path / "y.py"
    g.write_text("from ..model import _jsonable\nfrom ..cli._common import load\n"
                 "from .march import _own\nfrom ..analysis import plan as p\n"
                 "p._dedupe([])\n")
    used = [u for u, _ in _private_uses(g, ["aotdrag", "tnd", "y"], False)]
    assert used == ["aotdrag.model._jsonable", "aotdrag.cli._common.load",
                    "aotdrag.analysis.plan._dedupe"]
