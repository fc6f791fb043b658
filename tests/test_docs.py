"""The README and the documentation site keep their promises.

- README.md stays short (issue 19: at most 250 lines) and its Quickstart keeps the test
  command where ``.ci/run`` finds it (line 2 of the first fenced block after the heading);
- the deprecated Python names appear nowhere but in their deprecation tests;
- ``scripts/run_doc_examples.py`` finds every ```python block and honours the skip marker
  (the examples themselves run in ``.ci/run``, not here: they take seconds, the suite
  already simulates the same records).
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"

#: Issue 19's bound on the README.
README_MAX_LINES = 250
#: The suite, as the README's Quickstart states it and CI runs it.
TEST_COMMAND = (
    'bash scripts/install-service-test-deps.sh && pip install ".[test]" '
    '&& cargo test --workspace && python -m pytest'
)
#: Python uses of the deprecated names (``mf.estimate_faults``, an import, a call).
DEPRECATED_USE = re.compile(
    r"\b(?:mf|mrfault)\.(?:estimate_faults|FaultEstimator|FaultEstimates)\b"
    r"|\bestimate_faults\s*\("
    r"|\bfrom\s+mrfault\s+import\s+.*\b(?:estimate_faults|FaultEstimator|FaultEstimates)\b"
)


def _runner():
    sys.path.insert(0, str(ROOT / "scripts"))
    try:
        import run_doc_examples
    finally:
        sys.path.pop(0)
    return run_doc_examples


def test_readme_is_short() -> None:
    lines = README.read_text(encoding="utf-8").splitlines()
    assert len(lines) <= README_MAX_LINES, len(lines)


def test_ci_finds_the_test_command_in_the_quickstart() -> None:
    # The awk of .ci/run: after "## Quickstart", the lines inside the first fence.
    text = README.read_text(encoding="utf-8").splitlines()
    start = text.index("## Quickstart")
    fences = [i for i in range(start, len(text)) if text[i].startswith("```")]
    block = text[fences[0] + 1: fences[1]]
    assert block[1] == TEST_COMMAND
    assert block[0] == 'pip install ".[records,plot]" && mrfault demo'
    assert "sed -n 2p" in (ROOT / ".ci" / "run").read_text(encoding="utf-8")


def _places() -> list[Path]:
    places = [README, *sorted((ROOT / "docs").rglob("*.md"))]
    places += sorted((ROOT / "benches").rglob("*.py"))
    places += sorted((ROOT / "scripts").rglob("*.py"))
    places += sorted((ROOT / "tests").rglob("*.py"))
    places += sorted((ROOT / "python" / "mrfault").rglob("*.py"))
    allowed = {
        ROOT / "tests" / "test_deprecated.py",  # the deprecation tests
        ROOT / "tests" / "test_docs.py",  # this pattern
        ROOT / "python" / "mrfault" / "__init__.py",  # where they are deprecated
    }
    return [p for p in places if p not in allowed]


def test_deprecated_names_appear_only_in_their_tests() -> None:
    found = []
    for path in _places():
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if DEPRECATED_USE.search(line):
                found.append(f"{path.relative_to(ROOT)}:{number}: {line.strip()}")
    assert not found, "\n".join(found)


def test_the_pattern_sees_a_use() -> None:
    assert DEPRECATED_USE.search("est = mf.estimate_faults(res.residual, v, a, dt=dt)")
    assert DEPRECATED_USE.search("from mrfault import Monitor, FaultEstimator")
    assert not DEPRECATED_USE.search("the core's (Rust) `FaultEstimator`")


def test_the_runner_finds_blocks_and_honours_the_skip_marker(tmp_path: Path) -> None:
    runner = _runner()
    page = tmp_path / "page.md"
    page.write_text(
        "# A page\n\n```python\nx = 1\n```\n\ntext\n\n<!-- skip: needs your data -->\n"
        "```python\nraise SystemExit('must not run')\n```\n\n```bash\nnot python\n```\n\n"
        "```python\nassert x == 1  # the namespace carries over\n```\n",
        encoding="utf-8",
    )
    blocks = runner.blocks(page)
    assert [(b.line, b.skip) for b in blocks] == [(4, None), (11, "needs your data"), (19, None)]
    assert runner.run_file(page, verbose=False)
    page.write_text("```python\nassert False, 'a failing example'\n```\n", encoding="utf-8")
    assert not runner.run_file(page, verbose=False)


@pytest.mark.parametrize("path", [README, *sorted((ROOT / "docs").glob("*.md"))],
                         ids=lambda p: p.name)
def test_every_python_block_parses(path: Path) -> None:
    # A syntax error in an example fails here at once, not only in CI's run of them.
    for block in _runner().blocks(path):
        compile(block.code, f"{path.name}:{block.line}", "exec")
