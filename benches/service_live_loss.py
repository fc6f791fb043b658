"""What a crash loses with a source that cannot replay (issue 22): a live TCP DAQ sending
1 kHz samples in real time (blocks of 10 ms, the two-quake stream of
tests/service_support.py tiled with its clock running on) to ``mrfault monitor --input
tcp://...`` at its production settings (checkpoint every 5 s); the service is SIGKILLed
at seeded random times and restarted at once by this script (as systemd's
``Restart=always`` would, without its ``RestartSec``). The DAQ does not replay: a new
connection gets its samples from now on.

Per case it prints, in samples:

- since the checkpoint: the samples sent before the kill that the checkpoint the
  restart resumed from does not hold (received and decided but not yet checkpointed,
  queued in the service, or in the socket's buffers);
- while down: the samples the DAQ sent between the kill and the new connection (the
  restart's own start-up, Python and numpy imports included);
- bridged: the gap the restarted service logged and bridged with dropouts (their sum:
  the samples a restart loses).

    python benches/service_live_loss.py [--cases 8] [--seed 22]
"""

from __future__ import annotations

import argparse
import platform
import re
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from service_support import DT, quake_channels  # noqa: E402

#: Samples per write: 10 ms at 1 kHz, a DAQ's block.
BLOCK = 10
#: The production checkpoint interval [s] (``--checkpoint-every``'s default).
CHECKPOINT_EVERY = 5.0


def cpu() -> str:
    for line in Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return platform.processor() or "unknown CPU"


class LiveDaq:
    """A TCP server sending samples in real time to whoever is connected; while nobody
    is, the samples of that time are gone (a live source)."""

    def __init__(self, base: np.ndarray) -> None:
        self.t0 = float(base[0, 0])
        self.base = base.tolist()  # plain floats, whose repr is the shortest round trip
        self.server = socket.create_server(("127.0.0.1", 0))
        self.port = self.server.getsockname()[1]
        self.start = time.perf_counter()
        self.connections: list[int] = []  # the first sample index sent on each
        self.stop = threading.Event()
        threading.Thread(target=self._serve, daemon=True).start()

    def now(self) -> int:
        """The index of the sample the DAQ is at."""
        return int((time.perf_counter() - self.start) / DT)

    def _serve(self) -> None:
        while not self.stop.is_set():
            try:
                conn, _ = self.server.accept()
            except OSError:
                return
            k = self.now()
            self.connections.append(k)
            with conn:
                try:
                    conn.sendall(b"t,x,v,phi\n")
                    while not self.stop.is_set():
                        n = len(self.base)
                        text = "".join(
                            f"{self.t0 + j * DT!r},{self.base[j % n][1]!r},"
                            f"{self.base[j % n][2]!r},{self.base[j % n][3]!r}\n"
                            for j in range(k, k + BLOCK)
                        )
                        conn.sendall(text.encode())
                        k += BLOCK
                        pause = self.start + k * DT - time.perf_counter()
                        if pause > 0:
                            time.sleep(pause)
                except OSError:
                    continue  # the service died: wait for the next connection


def start(db: Path, port: int) -> subprocess.Popen[bytes]:
    return subprocess.Popen(
        [
            sys.executable,
            "-m",
            "mrfault.cli",
            "monitor",
            "--db",
            str(db),
            "--input",
            f"tcp://127.0.0.1:{port}",
            "--checkpoint-every",
            str(CHECKPOINT_EVERY),
        ],
        stderr=subprocess.PIPE,
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=8)
    parser.add_argument("--seed", type=int, default=22)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    daq = LiveDaq(quake_channels())
    print(
        f"live TCP source at 1 kHz, checkpoint every {CHECKPOINT_EVERY:g} s, SIGKILL and an "
        f"immediate restart; CPU {cpu()}"
    )
    losses = []
    with tempfile.TemporaryDirectory() as tmp:
        db = Path(tmp) / "m.sqlite"
        proc = start(db, daq.port)
        for case in range(args.cases):
            time.sleep(float(rng.uniform(6.0, 12.0)))  # a kill anywhere in 1-2 intervals
            killed_at = daq.now()
            proc.send_signal(signal.SIGKILL)
            proc.wait(30)
            connections = len(daq.connections)
            proc = start(db, daq.port)
            while len(daq.connections) == connections:
                time.sleep(0.01)
            reconnected_at = daq.connections[-1]
            time.sleep(2.0)  # it has resumed and bridged the gap
            proc.send_signal(signal.SIGTERM)
            _, err = proc.communicate(timeout=60)
            log = err.decode()
            resumed = re.search(r"resuming after sample (\d+)", log)
            gap = re.search(r"a gap of (\d+) samples before", log)
            if resumed is None or gap is None:
                print(f"case {case + 1}: no resume or gap in the log:\n{log}")
                return 1
            # The service's sample n is the DAQ's sample connections[0] + n - 1 (its first
            # connection's first sample, then every sample, bridged ones included).
            since_checkpoint = killed_at - daq.connections[0] - int(resumed.group(1))
            down = reconnected_at - killed_at
            bridged = int(gap.group(1))
            losses.append((since_checkpoint, down, bridged))
            print(
                f"case {case + 1}: since the checkpoint {since_checkpoint:5d}, while down "
                f"{down:5d}, bridged {bridged:5d} samples"
                + ("" if bridged == since_checkpoint + down else "  (sum differs)")
            )
            proc = start(db, daq.port)  # on again for the next case
        proc.send_signal(signal.SIGTERM)
        proc.wait(60)
    daq.stop.set()
    since, down, bridged = (np.array(c) for c in zip(*losses))
    print(
        f"lost per restart [samples at 1 kHz]: max {bridged.max()}, median "
        f"{int(np.median(bridged))} (since the checkpoint: max {since.max()}; while down: "
        f"max {down.max()}, median {int(np.median(down))})"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
