"""som's modules talk through public names, and their imports run one way (no circles)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SOM = Path(__file__).resolve().parents[2] / "som"
SOURCES = sorted(SOM.rglob("*.py"))


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(SOM.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {_module_name(p): p for p in SOURCES}


def _private_accesses(tree: ast.AST) -> list[str]:
    """``obj._name`` where ``obj`` is not ``self`` or ``cls`` (dunders are fine)."""
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Attribute):
            continue
        name = node.attr
        if not name.startswith("_") or (name.startswith("__") and name.endswith("__")):
            continue
        if isinstance(node.value, ast.Name) and node.value.id in ("self", "cls"):
            continue
        found.append(f"line {node.lineno}: {ast.unparse(node)}")
    return found


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: str(p.relative_to(SOM)))
def test_no_private_state_of_another_object(path: Path) -> None:
    assert _private_accesses(ast.parse(path.read_text())) == []


def test_the_check_sees_private_access() -> None:
    code = "def f(m):\n    m._schedule(3)\n    self._own()\n    return m.__class__, m.weights_\n"
    assert _private_accesses(ast.parse(code)) == ["line 2: m._schedule"]


def _imports(path: Path) -> set[str]:
    """The som modules that ``path`` imports, at the top or inside functions."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name.split(".")[0] == "som")
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            if node.module.split(".")[0] != "som":
                continue
            for alias in node.names:
                sub = f"{node.module}.{alias.name}"
                out.add(sub if sub in MODULES else node.module)
    out.discard(_module_name(path))
    return out


def _cycle(graph: dict[str, set[str]]) -> list[str]:
    """One import circle of ``graph``, or [] (depth-first search)."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node: str) -> list[str]:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == 1:
                return stack[stack.index(nxt):] + [nxt]
            if nxt not in state and (found := visit(nxt)):
                return found
        state[node] = 2
        stack.pop()
        return []

    for node in sorted(graph):
        if node not in state and (found := visit(node)):
            return found
    return []


def test_no_import_circle_between_som_modules() -> None:
    graph = {name: _imports(path) for name, path in MODULES.items()}
    # A module that imports the package itself would close a circle through __init__.
    assert [m for m, deps in graph.items() if m != "som" and "som" in deps] == []
    assert _cycle(graph) == []


def test_the_circle_finder_finds_circles() -> None:
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) == []


def test_io_depends_on_the_classes_not_the_reverse() -> None:
    assert {"som.map", "som.hebbian"} <= _imports(MODULES["som.io"])
    for name in ("som.map", "som.hebbian", "som._format"):
        assert "som.io" not in _imports(MODULES[name]), name
