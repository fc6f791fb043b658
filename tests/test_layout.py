"""The core's source tree says its architecture: folders by stage, no import circle.

docs/architecture.md ("Where the code lives") lists the folders in dependency order; this
test keeps the tree honest. It reads `crate::` paths in `crates/mrfault-core/src` (unit-test
modules and comments excluded) and resolves each to the file it names.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parent.parent / "crates" / "mrfault-core" / "src"

# The issue that set the layout allows at most this many files directly in src/.
MAX_TOP_LEVEL_FILES = 12

# Folder order of docs/architecture.md: a folder may import only from folders before it
# and from the top-level files (error, sample, rk4, stages, checkpoint).
FOLDER_ORDER = ["model", "detector", "decision", "offline", "sensors", "identify", "sweep"]

if not SRC.is_dir():  # an installed wheel without the sources
    pytest.skip("the Rust sources are not beside this test", allow_module_level=True)


def _module_files() -> dict[str, Path]:
    modules = {}
    for path in SRC.rglob("*.rs"):
        rel = path.relative_to(SRC).with_suffix("")
        parts = [p for p in rel.parts if p != "mod"]
        modules["::".join(parts)] = path
    return modules


def _code_without_tests_and_comments(path: Path) -> str:
    text = path.read_text()
    cut = text.find("#[cfg(test)]")
    if cut >= 0:
        text = text[:cut]
    return "\n".join(line for line in text.splitlines() if not line.lstrip().startswith("//"))


def _import_graph() -> dict[str, set[str]]:
    modules = _module_files()
    graph: dict[str, set[str]] = {m: set() for m in modules}
    for module, path in modules.items():
        code = _code_without_tests_and_comments(path)
        for target in re.findall(r"crate::((?:[a-z_0-9]+::)*[a-z_0-9]+)", code):
            parts = target.split("::")
            for k in range(len(parts), 0, -1):
                candidate = "::".join(parts[:k])
                if candidate in modules:
                    if candidate not in (module, "lib"):
                        graph[module].add(candidate)
                    break
    return graph


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one node (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_few_files_directly_in_src():
    top = sorted(p.name for p in SRC.glob("*.rs"))
    assert len(top) <= MAX_TOP_LEVEL_FILES, top


def test_no_import_circle_between_files():
    assert _cycles(_import_graph()) == []


def test_folders_import_only_from_folders_before_them():
    graph = _import_graph()
    backwards = []
    for module, targets in graph.items():
        here = module.split("::")[0]
        if here not in FOLDER_ORDER:
            continue
        for target in targets:
            there = target.split("::")[0]
            if there in FOLDER_ORDER and FOLDER_ORDER.index(there) > FOLDER_ORDER.index(here):
                backwards.append(f"{module} -> {target}")
    assert backwards == [], backwards


def test_the_graph_sees_real_imports():
    # Guards the two tests above against a parser that finds nothing: the streaming
    # detector does import the differentiator.
    assert "detector::spline" in _import_graph()["detector::streaming"]
