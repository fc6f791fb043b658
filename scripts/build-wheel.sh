#!/usr/bin/env bash
# Builds the wheel that PyPI accepts: abi3 (one wheel for CPython 3.9 and later) and
# manylinux2014, i.e. manylinux_2_17 (runs on glibc 2.17 and later), then checks it.
#
#   bash scripts/build-wheel.sh [OUT_DIR]      (default OUT_DIR: dist)
#
# Needs a Rust toolchain (cargo) and Python with pip; the build tools come from PyPI
# (scripts/release-requirements.txt). zig, from the `ziglang` package, compiles and links
# against glibc 2.17 symbols whatever the host's glibc is, so no manylinux container is
# needed; it also compiles the C code of mimalloc (the extension's allocator). A plain
# `pip wheel .` gives a `linux_x86_64` wheel, which PyPI refuses, and `maturin build`
# without zig a wheel tagged for the host's glibc.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-dist}

python -m pip install --quiet --disable-pip-version-check -r scripts/release-requirements.txt
mkdir -p "$out"
rm -f "$out"/mrfault-*.whl
python -m maturin build --release --zig --compatibility manylinux2014 --out "$out"
python scripts/check_wheel.py "$out"/mrfault-*.whl
python -m twine check --strict "$out"/mrfault-*.whl
