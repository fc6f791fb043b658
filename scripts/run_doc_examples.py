"""Run every Python example of the documentation: the ```python blocks of README.md and
docs/*.md.

The blocks of one file run in order in one namespace (a later block may use what an
earlier one defined), in a temporary working directory, with matplotlib's Agg backend. A
block that cannot run here (it needs a cluster, or the user's own data) is marked by an
HTML comment on the line before its fence, which the rendered page does not show:

    <!-- skip: needs a Dask cluster -->
    ```python
    ...

    python scripts/run_doc_examples.py                 # README.md and docs/*.md
    python scripts/run_doc_examples.py docs/which-one.md
    python scripts/run_doc_examples.py --list          # the blocks, run or skipped

Exits 1 at the first failing block, printing its file and line; CI runs it
(``.ci/run``). The examples use the bundled records (``mrfault[records]``) and take
seconds.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import tempfile
import time
import traceback
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

#: An opening fence of a Python block (``` or ~~~, info string python or py).
_OPEN = re.compile(r"^(?P<indent> {0,3})(?P<fence>`{3,}|~{3,})\s*(python|py)\b.*$")
#: The marker of a block that is not run, and why.
_SKIP = re.compile(r"^\s*<!--\s*skip:\s*(?P<why>.*?)\s*-->\s*$")


@dataclass(frozen=True)
class Block:
    """One ```python block: where it is, its code, and why it is skipped (or None)."""

    path: Path
    line: int  # 1-based line of the first line of code
    code: str
    skip: str | None


def blocks(path: Path) -> list[Block]:
    """The Python blocks of the markdown file ``path``, in order."""
    lines = path.read_text(encoding="utf-8").splitlines()
    found = []
    i = 0
    while i < len(lines):
        opened = _OPEN.match(lines[i])
        if not opened:
            i += 1
            continue
        fence = opened.group("fence")
        previous = next((lines[k] for k in range(i - 1, -1, -1) if lines[k].strip()), "")
        marker = _SKIP.match(previous)
        start = i + 1
        end = start
        while end < len(lines) and not lines[end].strip().startswith(fence):
            end += 1
        if end == len(lines):
            raise SystemExit(f"{path}:{i + 1}: a ```python block that is never closed")
        found.append(Block(path, start + 1, "\n".join(lines[start:end]) + "\n",
                           marker.group("why") if marker else None))
        i = end + 1
    return found


def default_files() -> list[Path]:
    return [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def run_file(path: Path, verbose: bool = True) -> bool:
    """Run the blocks of ``path`` in one namespace; False at the first failure."""
    namespace: dict[str, object] = {"__name__": "__doc_example__"}
    label = os.path.relpath(path, ROOT)
    for block in blocks(path):
        where = f"{label}:{block.line}"
        if block.skip is not None:
            if verbose:
                print(f"skip  {where}  ({block.skip})")
            continue
        started = time.perf_counter()
        try:
            exec(compile(block.code, where, "exec"), namespace)  # noqa: S102 - our own docs
        except BaseException:  # noqa: BLE001 - report any failure with its place
            print(f"FAIL  {where}", file=sys.stderr)
            traceback.print_exc()
            return False
        if verbose:
            print(f"ok    {where}  ({time.perf_counter() - started:.2f} s)")
    return True


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("files", nargs="*", type=Path, help="markdown files (default: all)")
    parser.add_argument("--list", action="store_true", help="list the blocks, run nothing")
    args = parser.parse_args(argv)
    files = [f.resolve() for f in args.files] or default_files()
    if args.list:
        for path in files:
            for block in blocks(path):
                state = "skip" if block.skip is not None else "run "
                print(f"{state}  {os.path.relpath(path, ROOT)}:{block.line}")
        return 0
    os.environ.setdefault("MPLBACKEND", "Agg")
    started = time.perf_counter()
    count = 0
    with tempfile.TemporaryDirectory(prefix="mrfault-doc-examples-") as work:
        here = os.getcwd()
        os.chdir(work)  # files the examples write land here, not in the repository
        try:
            for path in files:
                if not run_file(path):
                    return 1
                count += sum(block.skip is None for block in blocks(path))
        finally:
            os.chdir(here)
    print(f"doc examples: {count} blocks ran in {time.perf_counter() - started:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
