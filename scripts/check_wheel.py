"""Checks that a built mrfault wheel is one PyPI accepts and every supported system can use.

    python scripts/check_wheel.py dist/mrfault-*.whl

Fails unless
- the file name's tags are abi3 for CPython 3.9+ and manylinux_2_17 (manylinux2014) or older,
- ``auditwheel show`` finds the shared library consistent with such a tag (no symbol from a
  newer glibc, no library outside the manylinux policy), and
- the extension inside is the stable-ABI one (``_core.abi3.so``).

Needs ``auditwheel`` and ``packaging`` (scripts/release-requirements.txt).
"""

from __future__ import annotations

import re
import subprocess
import sys
import zipfile
from pathlib import Path

from packaging.utils import parse_wheel_filename

#: The newest glibc a wheel may require: manylinux2014 is manylinux_2_17.
MAX_GLIBC_MINOR = 17
#: Legacy aliases of the manylinux_2_x tags.
LEGACY = {"manylinux1": 5, "manylinux2010": 12, "manylinux2014": 17}


def glibc_minor(platform: str) -> int | None:
    """17 for ``manylinux_2_17_x86_64`` or ``manylinux2014_x86_64``; None if not manylinux."""
    m = re.fullmatch(r"manylinux_2_(\d+)_\w+", platform)
    if m:
        return int(m.group(1))
    m = re.fullmatch(r"(manylinux1|manylinux2010|manylinux2014)_\w+", platform)
    return LEGACY[m.group(1)] if m else None


def check(wheel: Path) -> list[str]:
    problems = []
    name, version, _build, tags = parse_wheel_filename(wheel.name)
    print(f"check_wheel: {wheel.name}: {name} {version}, tags {sorted(map(str, tags))}")
    for tag in tags:
        if (tag.interpreter, tag.abi) != ("cp39", "abi3"):
            problems.append(f"tag {tag}: want cp39-abi3 (one wheel for CPython 3.9+)")
        minor = glibc_minor(tag.platform)
        if minor is None or minor > MAX_GLIBC_MINOR:
            problems.append(f"tag {tag}: platform must be manylinux_2_17 (manylinux2014) or older")

    shown = subprocess.run(
        [sys.executable, "-m", "auditwheel", "show", str(wheel)],
        capture_output=True,
        text=True,
    )
    print(shown.stdout.strip())
    if shown.returncode != 0:
        problems.append(f"auditwheel show failed ({shown.returncode}): {shown.stderr.strip()}")
    text = " ".join(shown.stdout.split())
    m = re.search(r'consistent with the following platform tag: "([^"]+)"', text)
    if m is None:
        problems.append("auditwheel show named no platform tag")
    else:
        minor = glibc_minor(m.group(1))
        if minor is None or minor > MAX_GLIBC_MINOR:
            problems.append(
                f"auditwheel: the library is only consistent with {m.group(1)}, "
                f"not manylinux_2_{MAX_GLIBC_MINOR} or older"
            )

    with zipfile.ZipFile(wheel) as zf:
        libs = [n for n in zf.namelist() if n.endswith((".so", ".pyd"))]
    if libs != ["mrfault/_core.abi3.so"]:
        problems.append(f"extension modules {libs}: want exactly mrfault/_core.abi3.so")
    return problems


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print("usage: python scripts/check_wheel.py WHEEL", file=sys.stderr)
        return 2
    problems = check(Path(argv[0]))
    for p in problems:
        print(f"check_wheel: FAIL: {p}", file=sys.stderr)
    if not problems:
        print("check_wheel: OK: abi3, manylinux_2_17 compatible")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
