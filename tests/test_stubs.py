"""The type stubs of the compiled module match it (``python -m mypy.stubtest``)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("mypy.stubtest")


def test_stubs_match_the_compiled_module(tmp_path: Path) -> None:
    done = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "mrfault._core"],
        check=False,
        cwd=tmp_path,  # mypy's cache goes there, not into the work tree
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stdout + done.stderr


def test_py_typed_marks_the_package() -> None:
    import mrfault

    assert (Path(mrfault.__file__).parent / "py.typed").is_file()
