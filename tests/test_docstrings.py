"""Every public name has a numpydoc docstring, and the reference can show it.

Walks the public API (``mrfault.__all__`` and the ``__all__`` of the public modules), in
the manner of python-control's ``docstrings_test.py``: every public class, function and
method needs a docstring; every parameter of its signature must be listed under
``Parameters`` (or ``Other Parameters``); a function or method that returns something
needs a ``Returns`` section, and nothing is documented that is not a parameter (the site's
build leaves that check to this test); a property needs a docstring of its own or an entry under its
class's ``Attributes``. The compiled classes are checked through their run-time
docstrings (the ``///`` comments of ``crates/mrfault-py/src``), and the type stubs must
carry the same text (``scripts/stub_docstrings.py``), since the documentation site reads
the stubs.
"""

from __future__ import annotations

import ast
import enum
import importlib
import inspect
import re
import sys
import types
from pathlib import Path
from typing import Any

import pytest

mf = pytest.importorskip("mrfault")

ROOT = Path(__file__).resolve().parent.parent
STUBS = ROOT / "python" / "mrfault" / "_core.pyi"

#: The public modules whose ``__all__`` is the documented API.
MODULES = [
    "mrfault",
    "mrfault.records",
    "mrfault.bearings",
    "mrfault.io",
    "mrfault.plot",
    "mrfault.cli",
    "mrfault.evaluation",
    "mrfault.roc",
    "mrfault.thresholds",
    "mrfault.calibration",
]

#: A numpydoc section header: a title line, then a line of dashes as long.
_SECTION = re.compile(r"^([A-Z][A-Za-z ]+)\n-+$", re.MULTILINE)


def sections(doc: str) -> dict[str, str]:
    """The numpydoc sections of ``doc`` by title (the summary under ``""``)."""
    doc = inspect.cleandoc(doc)
    found = list(_SECTION.finditer(doc))
    out = {"": doc[: found[0].start()] if found else doc}
    for here, after in zip(found, found[1:] + [None]):
        out[here.group(1)] = doc[here.end(): after.start() if after else len(doc)]
    return out


def documented_names(section: str) -> set[str]:
    """The names an ``name : type`` list documents (``x, v, phi : ...`` is three)."""
    names = set()
    for line in section.splitlines():
        if not line.strip() or line.startswith((" ", "\t")):
            continue
        head = line.split(" : ")[0]
        for name in head.split(","):
            names.add(name.strip().lstrip("*"))
    return names


def _stub_returns() -> dict[str, str]:
    """``{"Class.method" or "function": return annotation}`` of the stubs, for compiled
    callables whose run-time signature carries no annotation."""
    returns: dict[str, str] = {}

    def visit(nodes: list[ast.stmt], prefix: str) -> None:
        for node in nodes:
            if isinstance(node, ast.ClassDef):
                visit(node.body, f"{prefix}{node.name}.")
            elif isinstance(node, ast.FunctionDef) and node.returns is not None:
                returns[prefix + node.name] = ast.unparse(node.returns)

    visit(ast.parse(STUBS.read_text(encoding="utf-8")).body, "")
    return returns


STUB_RETURNS = _stub_returns()


def _signature(obj: Any) -> inspect.Signature | None:
    try:
        return inspect.signature(obj)
    except (TypeError, ValueError):
        return None


def _parameters(sig: inspect.Signature, bound: bool) -> list[str]:
    names = [p.name for p in sig.parameters.values()]
    if bound and names and names[0] in ("self", "cls"):
        names = names[1:]
    return [n for n in names if n not in ("self", "cls")]


def _returns_something(obj: Any, qualname: str, compiled: bool) -> bool:
    if compiled:
        annotation = STUB_RETURNS.get(qualname)
    else:
        sig = _signature(obj)
        annotation = None
        if sig is not None and sig.return_annotation is not inspect.Signature.empty:
            annotation = sig.return_annotation
            if not isinstance(annotation, str):
                annotation = getattr(annotation, "__name__", repr(annotation))
    return annotation not in (None, "None", "NoReturn")


def problems_of_callable(obj: Any, qualname: str, compiled: bool, *, bound: bool,
                         needs_returns: bool = True) -> list[str]:
    doc = getattr(obj, "__doc__", None)
    if not doc or not doc.strip():
        return [f"{qualname}: no docstring"]
    found = sections(doc)
    problems = []
    sig = _signature(obj)
    if sig is not None:
        listed = documented_names(found.get("Parameters", "")) | documented_names(
            found.get("Other Parameters", "")
        )
        params = _parameters(sig, bound)
        for name in params:
            if name not in listed:
                problems.append(f"{qualname}: parameter `{name}` is not documented")
        for name in sorted(listed - set(params)):
            problems.append(f"{qualname}: documents `{name}`, which is not a parameter")
    if needs_returns and _returns_something(obj, qualname, compiled):
        if "Returns" not in found and "Yields" not in found:
            problems.append(f"{qualname}: no Returns section")
    return problems


def _is_property(raw: Any) -> bool:
    return isinstance(raw, property) or type(raw).__name__ == "getset_descriptor"


def problems_of_class(cls: type, qualname: str) -> list[str]:
    compiled = cls.__module__ == "mrfault._core"
    doc = cls.__doc__
    if not doc or not doc.strip():
        return [f"{qualname}: no docstring"]
    found = sections(doc)
    problems = []
    # The constructor's parameters are documented in the class docstring (numpydoc).
    constructor = None
    if compiled:
        constructor = _signature(cls)
    elif "__init__" in cls.__dict__ or "__new__" in cls.__dict__:
        constructor = _signature(cls)
    if issubclass(cls, enum.Enum):
        constructor = None  # Enum's functional API, not this class's
    if constructor is not None:
        # A dataclass's fields are its constructor's parameters: Attributes list them.
        listed = documented_names(found.get("Parameters", "")) | documented_names(
            found.get("Attributes", "")
        )
        params = _parameters(constructor, bound=False)
        for name in params:
            if name not in listed:
                problems.append(f"{qualname}(): parameter `{name}` is not documented")
        for name in sorted(documented_names(found.get("Parameters", "")) - set(params)):
            problems.append(f"{qualname}(): documents `{name}`, which is not a parameter")
    attributes = documented_names(found.get("Attributes", ""))
    for name, raw in vars(cls).items():
        if name.startswith("_"):
            continue
        if _is_property(raw):
            if not (raw.__doc__ or "").strip() and name not in attributes:
                problems.append(f"{qualname}.{name}: property without a docstring or an "
                                "entry under the class's Attributes")
            continue
        member = getattr(cls, name)
        if callable(member) and not isinstance(member, type):
            bound = not isinstance(raw, staticmethod)
            problems += problems_of_callable(member, f"{qualname}.{name}" if not compiled
                                             else f"{cls.__name__}.{name}", compiled,
                                             bound=bound)
    return problems


def public_objects() -> list[tuple[str, Any]]:
    seen: set[int] = set()
    out = []
    for module_name in MODULES:
        module = importlib.import_module(module_name)
        for name in module.__all__:
            obj = getattr(module, name)
            if isinstance(obj, types.ModuleType) or id(obj) in seen:
                continue
            if not (inspect.isclass(obj) or callable(obj)):
                continue  # constants: documented in their module
            seen.add(id(obj))
            out.append((f"{module_name}.{name}", obj))
    return out


@pytest.mark.parametrize(("qualname", "obj"), public_objects(), ids=lambda v: v
                         if isinstance(v, str) else "")
def test_public_name_has_a_complete_numpydoc_docstring(qualname: str, obj: Any) -> None:
    if inspect.isclass(obj):
        problems = problems_of_class(obj, qualname)
    else:
        compiled = getattr(obj, "__module__", "") == "mrfault._core"
        key = obj.__name__ if compiled else qualname
        problems = problems_of_callable(obj, key, compiled, bound=False)
    assert not problems, "\n".join(problems)


def test_the_walk_finds_the_api() -> None:
    names = {q for q, _ in public_objects()}
    # A few of each kind: compiled class, compiled function, Python function and class.
    for expected in ("mrfault.Monitor", "mrfault.detect", "mrfault.evaluate",
                     "mrfault.thresholds.ThresholdCalibration", "mrfault.plot.alarm_figure"):
        assert expected in names
    assert len(names) > 40


def test_the_checker_catches_an_undocumented_parameter() -> None:
    def half(x: float, y: float) -> float:
        """Half of ``x``.

        Parameters
        ----------
        x : float
            A number.

        Returns
        -------
        float
        """
        return x / 2

    def silent(x: float) -> float:
        """Nothing but a summary."""
        return x

    assert problems_of_callable(half, "half", False, bound=False) == [
        "half: parameter `y` is not documented"
    ]
    assert problems_of_callable(silent, "silent", False, bound=False) == [
        "silent: parameter `x` is not documented",
        "silent: no Returns section",
    ]


def test_the_stubs_carry_the_compiled_docstrings() -> None:
    sys.path.insert(0, str(ROOT / "scripts"))
    try:
        import stub_docstrings
    finally:
        sys.path.pop(0)
    import mrfault._core as core

    source = STUBS.read_text(encoding="utf-8")
    assert stub_docstrings.render(source, core) == source, (
        "the stubs' docstrings differ from the compiled module's: run "
        "python scripts/stub_docstrings.py"
    )


def test_detect_says_it_sub_steps() -> None:
    # It said "one RK4 step per sampling interval" after detect had learnt to sub-step
    # (4 RK4 steps per sample at 200 Hz, 8 at 100 Hz: Detector.substeps).
    doc = " ".join(mf.detect.__doc__.split())
    assert "one RK4 step per sampling interval" not in doc
    assert "sub-steps per sampling interval" in doc and "Detector.substeps" in doc
    assert mf.Detector(dt=1e-2).substeps == 8  # the figure the docstring quotes


def test_substeps_and_samples_seen_have_their_own_docstrings() -> None:
    # The two getters' doc comments had slid onto one (substeps read "Samples taken in").
    assert "RK4" in mf.Detector.substeps.__doc__
    assert "Samples taken in" not in mf.Detector.substeps.__doc__
    assert "Samples taken in" in mf.Detector.samples_seen.__doc__


def test_ground_motion_documents_its_attributes() -> None:
    found = documented_names(sections(mf.GroundMotion.__doc__).get("Attributes", ""))
    assert {"accel", "dt", "name", "t", "duration"} <= found
    for name in ("accel", "dt", "name", "t", "duration"):
        assert getattr(mf.GroundMotion, name).__doc__
