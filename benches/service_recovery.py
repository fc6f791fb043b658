"""The 20-case recovery run of ``mrfault monitor`` (issue 22's target): 20 runs on the
two-quake stream of tests/service_support.py, each SIGKILLed at a random point (seeded)
while an alarm is open or after one closed, then restarted on the stream replayed from
its start; each ``events`` table must equal the uninterrupted run's.

    python benches/service_recovery.py [--cases 20] [--seed 22]

Prints one line per case (the kill point, the sample the restart resumed after) and the
count equal. The pytest suite (tests/test_service.py) runs three such kills.
"""

from __future__ import annotations

import argparse
import re
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from service_support import (  # noqa: E402
    events_table,
    lines_of,
    quake_channels,
    run_to_end,
    service_command,
)

#: Lines per write and pause: 25 times real time (the tests' pace).
CHUNK, PAUSE = 250, 0.01


def one_case(db: Path, lines: list[str], kill_after_chunks: int) -> tuple[str, int]:
    """Kill after `kill_after_chunks` chunks; restart on the replay. Returns the alarm
    state at the kill (from the database) and the sample resumed after."""
    proc = subprocess.Popen(service_command(db), stdin=subprocess.PIPE, stderr=subprocess.DEVNULL)
    assert proc.stdin is not None
    for i in range(kill_after_chunks):
        proc.stdin.write(("\n".join(lines[i * CHUNK : (i + 1) * CHUNK]) + "\n").encode())
        proc.stdin.flush()
        time.sleep(PAUSE)
    proc.send_signal(signal.SIGKILL)
    proc.wait(30)
    try:
        rows = events_table(db)
    except Exception:
        rows = []
    state = "alarm open" if any(r[5] is None for r in rows) else f"{len(rows)} closed"
    done = run_to_end(db, lines)
    match = re.search(rb"resuming after sample (\d+)", done.stderr)
    return state, int(match.group(1)) if match else 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=20)
    parser.add_argument("--seed", type=int, default=22)
    args = parser.parse_args()
    lines = lines_of(quake_channels())
    chunks = len(lines) // CHUNK
    rng = np.random.default_rng(args.seed)
    with tempfile.TemporaryDirectory() as tmp:
        whole = Path(tmp) / "whole.sqlite"
        run_to_end(whole, lines)
        expected = events_table(whole)
        print(f"uninterrupted: {len(expected)} events: {[(r[2], r[4], r[5]) for r in expected]}")
        equal = 0
        states = []
        for case in range(args.cases):
            kill = int(rng.integers(4, chunks - 2))
            db = Path(tmp) / f"case{case}.sqlite"
            state, resumed = one_case(db, lines, kill)
            same = events_table(db) == expected
            equal += same
            states.append(state)
            print(
                f"case {case + 1:2d}: SIGKILL after {kill * CHUNK:6d} samples ({state}), "
                f"resumed after sample {resumed:6d}: events {'equal' if same else 'DIFFER'}"
            )
    opened = sum(s == "alarm open" for s in states)
    print(f"recovery: {equal}/{args.cases} events tables equal ({opened} kills with an alarm open)")
    return 0 if equal == args.cases else 1


if __name__ == "__main__":
    sys.exit(main())
