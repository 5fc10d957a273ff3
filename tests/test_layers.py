"""Layers that point one way (issue 11): webline's import graph has no circle, the kernel
imports nothing above it, and every module stays readable in one sitting.

The graph is read from the source, not from ``sys.modules``: every ``import`` and
``from ... import`` of every module, at module level and inside functions (a lazy import
is still a dependency), relative imports resolved against the importing module's package.
An import of a package counts as an import of its ``__init__``; ``from package import
name`` counts as an import of the submodule when ``name`` is one, else of the package.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "webline"

#: The longest a module may be without a stated reason (issue 11: "readable in one sitting").
MAX_LINES = 500

#: Modules allowed to be longer, each with its reason. Owned by other work in progress
#: (issue 11's kinds, equations and api parts), which splits or shortens them on its branch.
LONG_MODULES = {
    "webline.files.load": "the loader; its element part is derived from the kind declarations (issue 11, 'kinds')",
}


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def modules() -> dict[str, Path]:
    return {module_name(path): path for path in sorted(PACKAGE.rglob("*.py"))}


def import_graph() -> dict[str, set[str]]:
    """Each webline module -> the webline modules it imports (anywhere in its body)."""
    known = modules()
    graph: dict[str, set[str]] = {name: set() for name in known}
    for name, path in known.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")
                    base = base[: len(base) - (node.level - 1)]
                    source = ".".join(base + ([node.module] if node.module else []))
                else:
                    source = node.module or ""
                targets = [f"{source}.{alias.name}" if f"{source}.{alias.name}" in known else source
                           for alias in node.names]
            for target in targets:
                while target and target not in known:  # 'webline.units.to_si' -> 'webline.units'
                    target = target.rpartition(".")[0]
                if target and target != name:
                    graph[name].add(target)
    return graph


def import_cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    components: list[list[str]] = []

    def visit(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for successor in sorted(graph[node]):
            if successor not in index:
                visit(successor)
                low[node] = min(low[node], low[successor])
            elif successor in on_stack:
                low[node] = min(low[node], index[successor])
        if low[node] == index[node]:
            component = []
            while True:
                member = stack.pop()
                on_stack.discard(member)
                component.append(member)
                if member == node:
                    break
            if len(component) > 1:
                components.append(sorted(component))

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return components


def _is_kernel(name: str) -> bool:
    return name == "webline.kernel" or name.startswith("webline.kernel.")


# -- the graph reader itself, on a made-up package ------------------------------------------

def test_the_reader_finds_relative_lazy_and_submodule_imports(tmp_path, monkeypatch):
    """Three modules in a circle, one link of it a relative import inside a function: the
    reader must see the circle (else 'no circle' below would pass vacuously)."""
    root = tmp_path / "webline"
    (root / "sub").mkdir(parents=True)
    (root / "__init__.py").write_text("")
    (root / "sub" / "__init__.py").write_text("")
    (root / "a.py").write_text("from .sub import b\n")
    (root / "sub" / "b.py").write_text("def f():\n    from ..c import thing\n")
    (root / "c.py").write_text("import webline.a\n")
    (root / "d.py").write_text("from . import a\n")
    monkeypatch.setattr(__import__(__name__), "PACKAGE", root)
    graph = import_graph()
    assert graph["webline.a"] == {"webline.sub.b"}
    assert graph["webline.sub.b"] == {"webline.c"}
    assert graph["webline.d"] == {"webline.a"}
    assert import_cycles(graph) == [["webline.a", "webline.c", "webline.sub.b"]]


# -- webline's own graph -----------------------------------------------------------------------

def _kernel_cycles() -> list[list[str]]:
    return [c for c in import_cycles(import_graph()) if any(_is_kernel(m) for m in c)]


def test_no_import_circle_outside_the_kernel():
    """A circle means neither module can be read (or changed) without the other."""
    cycles = [c for c in import_cycles(import_graph()) if not any(_is_kernel(m) for m in c)]
    assert cycles == []


def test_no_import_circle_through_the_kernel():
    assert _kernel_cycles() == []


def test_the_kernel_imports_nothing_above_it():
    """kernel/ is the bottom layer but for the element declarations it derives its columns
    from (webline.kinds, which imports only the standard library, numpy and webline.errors:
    tests/test_kinds.py): the compiled equations and drivers, no sweep, no Python-level model."""
    below = ("webline", "webline.errors")  # the package itself (lazy names only) and its error types
    outside = {(name, target) for name, targets in import_graph().items() if _is_kernel(name)
               for target in targets if not _is_kernel(target) and target not in below
               and not (target == "webline.kinds" or target.startswith("webline.kinds."))}
    assert outside == set()


def test_modules_are_readable_in_one_sitting():
    lengths = {name: len(path.read_text(encoding="utf-8").splitlines()) for name, path in modules().items()}
    too_long = {name: n for name, n in lengths.items() if n > MAX_LINES and name not in LONG_MODULES}
    assert too_long == {}


def test_every_stated_exception_is_still_needed():
    """A module that has been shortened leaves the list (so the list cannot go stale)."""
    lengths = {name: len(path.read_text(encoding="utf-8").splitlines()) for name, path in modules().items()}
    assert {name for name in LONG_MODULES if lengths.get(name, 0) <= MAX_LINES} == set()
