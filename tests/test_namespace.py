"""The public namespaces show the public API only, and the API's small promises.

``dir()`` of the package and of its public modules lists exactly their ``__all__``
(no ``annotations`` from ``from __future__ import annotations``, no ``np``, ``os``, ``re``
...), and every name in ``__all__`` exists.
"""

from __future__ import annotations

import importlib
import subprocess
import sys
import types

import pytest

mf = pytest.importorskip("mrfault")

#: The public modules: the package and the modules a user imports from it.
MODULES = [
    "mrfault",
    "mrfault.records",
    "mrfault.io",
    "mrfault.plot",
    "mrfault.cli",
    "mrfault.evaluation",
    "mrfault.roc",
]


@pytest.mark.parametrize("name", MODULES)
def test_dir_shows_only_the_public_names(name: str) -> None:
    module = importlib.import_module(name)
    assert dir(module) == sorted(module.__all__)


@pytest.mark.parametrize("name", MODULES)
def test_every_name_in_all_exists(name: str) -> None:
    module = importlib.import_module(name)
    assert len(set(module.__all__)) == len(module.__all__), "a name listed twice"
    for public in module.__all__:
        assert hasattr(module, public), f"{name}.{public}"


def test_the_leaks_of_the_issue_are_gone() -> None:
    assert "annotations" not in dir(mf)
    for leaked in ("np", "os", "re", "functools", "Path", "annotations", "math"):
        assert leaked not in dir(mf.records), leaked
    # Modules imported by a public module are private names, not public attributes.
    for module in (mf.records, mf.io):
        for attr, value in vars(module).items():
            if isinstance(value, types.ModuleType) and not attr.startswith("_"):
                raise AssertionError(f"{module.__name__}.{attr} is a public module name")


def test_the_public_modules_are_in_all() -> None:
    for module in ("records", "io"):
        assert module in mf.__all__
        assert isinstance(getattr(mf, module), types.ModuleType)


@pytest.mark.parametrize("verdict", list(mf.Verdict), ids=lambda v: v.name)
def test_a_verdict_prints_its_name_on_every_python(verdict: object) -> None:
    # Python 3.11 made str() of an IntEnum member the integer's; Verdict keeps the name.
    assert str(verdict) == f"Verdict.{verdict.name}"
    assert f"{verdict}" == f"Verdict.{verdict.name}"
    assert int(verdict) == verdict.value  # still an int for arrays and comparisons


def test_print_of_a_verdict_in_a_fresh_interpreter() -> None:
    done = subprocess.run(
        [sys.executable, "-c", "import mrfault as mf; print(mf.Verdict(1))"],
        check=False,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout == "Verdict.STIFFNESS\n"
