"""Copy the compiled classes' docstrings into the type stubs ``python/mrfault/_core.pyi``.

The docstrings of ``mrfault._core`` are the ``///`` doc comments of the PyO3 bindings
(``crates/mrfault-py/src``): ``help()`` shows them at run time. The documentation site
reads the package statically (mkdocstrings through griffe), and a compiled module has no
source to read, so the stubs carry the same text. This script writes it there; the doc
comments stay the one source.

    python scripts/stub_docstrings.py           # rewrite the stubs in place
    python scripts/stub_docstrings.py --check   # exit 1 if the stubs are out of date

Run it after changing a doc comment (and rebuilding the extension);
``tests/test_docstrings.py`` fails while the stubs and the module disagree.
"""

from __future__ import annotations

import argparse
import ast
import inspect
import sys
from pathlib import Path

#: The stubs, from the repository root.
STUBS = Path(__file__).resolve().parent.parent / "python" / "mrfault" / "_core.pyi"


def _runtime_doc(module: object, path: tuple[str, ...]) -> str | None:
    """The docstring of ``module.<path>`` written by the bindings, or None (a dunder, an
    inherited docstring such as ``int``'s or ``object.__new__``'s, or none at all)."""
    if path[-1].startswith("__"):
        return None
    owner: object = module
    for name in path[:-1]:
        owner = getattr(owner, name, None)
        if owner is None:
            return None
    name = path[-1]
    if isinstance(owner, type):
        raw = owner.__dict__.get(name)
        if raw is None or isinstance(raw, (int, float, str)):
            return None  # inherited, or a class constant (its type's docstring)
        # A method's docstring is the function's; a property's is its descriptor's own.
        target = getattr(owner, name) if callable(raw) or isinstance(
            raw, (staticmethod, classmethod)) else raw
    else:
        target = getattr(owner, name, None)
        if target is None or isinstance(target, (int, float, str)):
            return None
    doc = getattr(target, "__doc__", None)
    if not doc:
        return None
    inherited = {getattr(t, "__doc__", None) for t in (object, type, staticmethod, classmethod)}
    if doc in inherited:
        return None
    return inspect.cleandoc(doc)


def _literal(doc: str, indent: str) -> str:
    """``doc`` as a triple-quoted literal indented by ``indent`` (raw if it needs be)."""
    if '"""' in doc:
        raise ValueError(f'a docstring holds """: {doc[:60]!r}')
    prefix = "r" if "\\" in doc else ""
    lines = doc.split("\n")
    body = "\n".join((indent + line) if line.strip() else "" for line in lines[1:])
    if len(lines) == 1:
        return f'{indent}{prefix}"""{doc}"""'
    return f'{indent}{prefix}"""{lines[0]}\n{body}\n{indent}"""'


def _edits(tree: ast.Module, module: object) -> list[tuple[int, int, int, int, str]]:
    """The (line, col, end_line, end_col, text) replacements that put each runtime
    docstring into the stub (1-based lines, 0-based columns, as ``ast`` gives them)."""
    edits: list[tuple[int, int, int, int, str]] = []

    def visit(nodes: list[ast.stmt], path: tuple[str, ...], indent: str) -> None:
        # Of overloads, the last definition carries the docstring (the one the site reads
        # as the function); the others keep ``...``.
        final = {n.name: n for n in nodes if isinstance(n, ast.FunctionDef)}
        for node in nodes:
            if not isinstance(node, (ast.ClassDef, ast.FunctionDef)):
                continue
            if isinstance(node, ast.FunctionDef) and final[node.name] is not node:
                continue
            here = path + (node.name,)
            doc = _runtime_doc(module, here)
            body = node.body
            has_doc = (
                isinstance(body[0], ast.Expr)
                and isinstance(body[0].value, ast.Constant)
                and isinstance(body[0].value.value, str)
            )
            inner = indent + "    "
            if isinstance(node, ast.ClassDef):
                if doc is not None:
                    if has_doc:
                        first = body[0]
                        edits.append((first.lineno, 0, first.end_lineno or first.lineno,
                                       first.end_col_offset or 0, _literal(doc, inner)))
                    else:  # before the first member, above its decorators
                        first = body[0]
                        decorators = getattr(first, "decorator_list", [])
                        line = decorators[0].lineno if decorators else first.lineno
                        edits.append((line, 0, line, 0, _literal(doc, inner) + "\n"))
                visit(body, here, inner)
                continue
            if doc is None:
                continue
            # A stub function's body is ``...`` (or the docstring this script wrote): it
            # becomes the docstring alone, on the lines after the signature.
            first, last = body[0], body[-1]
            edits.append((first.lineno, first.col_offset, last.end_lineno or last.lineno,
                          last.end_col_offset or 0, "\n" + _literal(doc, inner)))

    visit(tree.body, (), "")
    return edits


def render(source: str, module: object) -> str:
    """``source`` (the stubs) with every docstring that ``module`` has put in."""
    tree = ast.parse(source)
    lines = source.splitlines(keepends=True)
    starts = [0]
    for line in lines:
        starts.append(starts[-1] + len(line))
    text = source
    for line, col, end_line, end_col, new in sorted(_edits(tree, module), reverse=True):
        start = starts[line - 1] + col
        end = starts[end_line - 1] + end_col
        if new.startswith("\n"):
            # Replacing a body: from right after the signature's colon, or from the start
            # of the body's own line when it already stands on one.
            head = text[starts[line - 1]:start]
            if head.strip():
                while start > 0 and text[start - 1] == " ":
                    start -= 1
            else:
                start = starts[line - 1] - 1
        text = text[:start] + new + text[end:]
    return text


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true",
                        help="exit 1 if the stubs differ from the compiled module's docstrings")
    args = parser.parse_args(argv)
    import mrfault._core as core

    source = STUBS.read_text(encoding="utf-8")
    rendered = render(source, core)
    if args.check:
        if rendered != source:
            print(f"{STUBS}: docstrings out of date; run python scripts/stub_docstrings.py",
                  file=sys.stderr)
            return 1
        return 0
    STUBS.write_text(rendered, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
