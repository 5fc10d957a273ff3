"""The kernel is the bottom layer: it imports nothing of webline above it (no sweep, no
Python-level model module), and its own modules import each other without a circle.

Read from the source (every ``import`` statement, also those inside functions), so a
lazy import counts too."""

from __future__ import annotations

import ast
from pathlib import Path

KERNEL = Path(__file__).resolve().parents[1] / "src" / "webline" / "kernel"


def kernel_imports() -> dict[str, set[str]]:
    """Module (``webline.kernel.x``) -> the webline modules it imports."""
    graph = {}
    for path in KERNEL.rglob("*.py"):
        parts = path.relative_to(KERNEL.parent.parent).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
        targets = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
                targets |= {module} | {f"{module}.{a.name}" for a in node.names}
            elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("webline"):
                targets |= {node.module} | {f"{node.module}.{a.name}" for a in node.names}
            elif isinstance(node, ast.Import):
                targets |= {a.name for a in node.names if a.name.startswith("webline")}
        graph[name] = targets
    return graph


def test_the_kernel_imports_nothing_above_it():
    # webline.kinds: the element declarations the layout is derived from, the one layer below
    # the kernel (its own imports are checked in tests/test_kinds.py); "webline": the package
    # that holds it (lazy names only)
    outside = {name: sorted(t for t in targets if not t.startswith(("webline.kernel", "webline.kinds"))
                            and t != "webline")
               for name, targets in kernel_imports().items()}
    assert not any(outside.values()), {k: v for k, v in outside.items() if v}


def test_the_kernel_modules_import_each_other_without_a_circle():
    graph = kernel_imports()
    modules = set(graph)
    edges = {m: {t for t in graph[m] if t in modules and t != m} for m in modules}
    state = {}

    def visit(m, path):
        state[m] = "open"
        for t in edges[m]:
            assert state.get(t) != "open", " -> ".join(path + [m, t])
            if t not in state:
                visit(t, path + [m])
        state[m] = "done"

    for m in sorted(modules):
        if m not in state:
            visit(m, [])
