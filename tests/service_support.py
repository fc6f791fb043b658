"""What the service tests and benchmarks share: a seeded stream of samples as a DAQ
program would send it, the service run as a real process, its ``events`` table, and the
check that a needed system tool is there (a loud failure in CI, where
scripts/install-service-test-deps.sh must have installed it; a skip elsewhere).
"""

from __future__ import annotations

import os
import shutil
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import mrfault as mf
import numpy as np
import pytest
from synthetic import el_centro_like

#: Two quakes back to back (seeded El Centro-like records of 14 s at 1 kHz, each with a
#: stiffness fault of the paper's size on [4, 9) s): two alarms, one closed before the
#: other opens. Time stamps start at T0, as a DAQ clock would not start at 0.
QUAKE_DURATION = 14.0
FAULT = (-0.2, 4.0, 9.0)
T0 = 1000.0
DT = 1e-3


def quake_channels(seeds: tuple[int, ...] = (22, 23)) -> np.ndarray:
    """``(n, 4)`` rows ``t, x, v, phi`` of the quakes of `seeds` back to back."""
    fault = mf.Fault.stiffness(*FAULT)
    sims = [
        mf.simulate(el_centro_like(seed=s, duration=QUAKE_DURATION), fault=fault) for s in seeds
    ]
    x, v, phi = (np.concatenate([getattr(s, n) for s in sims]) for n in ("x", "v", "phi"))
    t = T0 + np.arange(len(x)) * DT
    return np.column_stack([t, x, v, phi])


def lines_of(rows: np.ndarray) -> list[str]:
    """The header and one line per row, values in shortest round-trip form."""
    return ["t,x,v,phi"] + [",".join(repr(float(v)) for v in row) for row in rows]


def service_command(db: Path, *extra: str) -> list[str]:
    """``mrfault monitor`` on `db` with a short checkpoint interval (so that a kill finds
    one), as a command line of this interpreter."""
    return [
        sys.executable,
        "-m",
        "mrfault.cli",
        "monitor",
        "--db",
        str(db),
        "--checkpoint-every",
        "0.05",
        *extra,
    ]


def events_table(db: Path) -> list[tuple[object, ...]]:
    """Every row of the ``events`` table, in a fixed order."""
    with sqlite3.connect(db) as con:
        return con.execute(
            'SELECT monitor, sensor, kind, start, raised, "end", delta_a, ci_low, ci_high '
            "FROM events ORDER BY monitor, start"
        ).fetchall()


def open_event_in(db: Path) -> bool:
    """Whether the database holds an open event (read while the service writes)."""
    if not db.exists():
        return False
    try:
        with sqlite3.connect(db, timeout=1.0) as con:
            return bool(
                con.execute('SELECT count(*) FROM events WHERE "end" IS NULL').fetchone()[0]
            )
    except sqlite3.OperationalError:
        return False


def feed(proc: subprocess.Popen[bytes], lines: list[str], chunk: int, pause: float) -> None:
    """Write `lines` to the service's stdin, `chunk` at a time with `pause` seconds
    between chunks (a DAQ faster than real time)."""
    assert proc.stdin is not None
    for i in range(0, len(lines), chunk):
        proc.stdin.write(("\n".join(lines[i : i + chunk]) + "\n").encode())
        proc.stdin.flush()
        time.sleep(pause)


def run_to_end(
    db: Path, lines: list[str], *extra: str, timeout: float = 120.0
) -> subprocess.CompletedProcess[bytes]:
    """The service fed `lines` whole on stdin, to its end."""
    return subprocess.run(
        service_command(db, *extra),
        input=("\n".join(lines) + "\n").encode(),
        capture_output=True,
        timeout=timeout,
        check=True,
    )


def require_tool(name: str) -> str:
    """The path of system tool `name`; a failure in CI (the test command's script
    installs it), a skip on a developer's machine without it."""
    path = shutil.which(name) or (
        f"/usr/sbin/{name}" if Path(f"/usr/sbin/{name}").exists() else None
    )
    if path is None:
        message = f"{name} is not installed: run scripts/install-service-test-deps.sh"
        if os.environ.get("CI") == "true":
            pytest.fail(message)
        pytest.skip(message)
    return path


def require_module(name: str) -> None:
    """Python module `name` (from the ``service`` extra), loudly in CI."""
    try:
        __import__(name)
    except ImportError:
        message = f'{name} is not installed: pip install ".[test]"'
        if os.environ.get("CI") == "true":
            pytest.fail(message)
        pytest.skip(message)
