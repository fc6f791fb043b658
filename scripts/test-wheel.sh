#!/usr/bin/env bash
# Installs a built wheel into a fresh venv with no Rust toolchain on PATH and runs
# scripts/smoke_test.py there: proves the wheel works on its own, as a user gets it.
#
#   bash scripts/test-wheel.sh dist/mrfault-*.whl
#
# Only the wheel and numpy (as a binary wheel from PyPI) are installed; pip is told to
# refuse source builds, so nothing can quietly be compiled.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
if [ $# -ne 1 ] || [ ! -f "$1" ]; then
  echo "usage: bash scripts/test-wheel.sh WHEEL" >&2
  exit 2
fi
wheel=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
python=${PYTHON:-python3}

venv=$(mktemp -d /tmp/mrfault-wheel-venv.XXXXXX)
trap 'rm -rf "$venv"' EXIT
"$python" -m venv "$venv"

# PATH without any directory that holds cargo, rustc or rustup (~/.cargo/bin and the like).
stripped=""
IFS=: read -r -a dirs <<< "$PATH"
for d in "${dirs[@]}"; do
  if [ -z "$d" ] || [ -x "$d/cargo" ] || [ -x "$d/rustc" ] || [ -x "$d/rustup" ]; then
    continue
  fi
  stripped=${stripped:+$stripped:}$d
done
export PATH="$venv/bin:$stripped"
for tool in cargo rustc rustup; do
  if command -v "$tool" > /dev/null; then
    echo "test-wheel: $tool is still on PATH: $(command -v "$tool")" >&2
    exit 1
  fi
done
echo "test-wheel: no cargo, rustc or rustup on PATH"

"$venv/bin/python" -m pip install --quiet --disable-pip-version-check --only-binary :all: \
  "$wheel" numpy
"$venv/bin/python" -m pip list --disable-pip-version-check 2>/dev/null
cd "$venv"   # away from the source tree, so that only the installed package can be imported
"$venv/bin/python" "$repo/scripts/smoke_test.py"
