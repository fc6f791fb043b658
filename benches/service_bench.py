"""Figures of ``mrfault monitor`` (issue 22's targets), printed:

``throughput``
    Samples per second sustained through stdin (the real command, a pipe), TCP and MQTT
    (a real ``mosquitto``; messages of 1000 samples), with events and the trend persisted.
    Target >= 50 000 samples/s.
``latency``
    p99 from a sample's arrival to the service having decided it (the decision published
    to the dashboard and the hooks, the block committed), at a DAQ's pace: blocks of 10
    samples every 10 ms at 1 kHz. Target: <= the detector's lag (20 ms at 1 kHz) + 20 ms,
    i.e. the service's own share <= 20 ms.
``memory``
    Resident size at 1 h and at 24 h of a 200 Hz replay with about 50 earthquakes (each
    with a fault, so alarms open and close), run as fast as it goes.

    python benches/service_bench.py throughput|latency|memory [--hours 24]

Absolute times are of this machine: the CPU is printed.
"""

from __future__ import annotations

import argparse
import io
import json
import os
import socket
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import mrfault as mf  # noqa: E402
from mrfault.service import MonitorConfig, MonitorRunner, Store  # noqa: E402
from mrfault.service.sources import Batch, MqttSource, Source, TcpSource  # noqa: E402
from service_support import lines_of, quake_channels  # noqa: E402
from synthetic import el_centro_like  # noqa: E402

#: Samples per throughput run: 10 passes over the two-quake stream (280 000 samples).
PASSES = 10


def cpu() -> str:
    for line in Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return "unknown CPU"


def rss_mb() -> float:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def long_stream(passes: int) -> np.ndarray:
    """`passes` copies of the two-quake stream back to back, the clock running on."""
    base = quake_channels()
    n = len(base)
    out = np.tile(base, (passes, 1))
    out[:, 0] = base[0, 0] + np.arange(n * passes) * 1e-3
    return out


def wait_samples(runner: MonitorRunner, n: int, timeout: float = 600) -> None:
    deadline = time.monotonic() + timeout
    while runner.status()["samples"] < n:
        if time.monotonic() > deadline:
            raise TimeoutError(f"{runner.status()['samples']} of {n} samples")
        time.sleep(0.005)


def throughput() -> None:
    rows = long_stream(PASSES)
    n = len(rows)
    data = ("\n".join(lines_of(rows)) + "\n").encode()
    print(f"throughput: {n} samples ({len(data) / 1e6:.1f} MB of text), CPU {cpu()}")
    with tempfile.TemporaryDirectory() as tmp:
        # stdin: the real command through a pipe, less its start-up (an empty stream).
        command = [sys.executable, "-m", "mrfault.cli", "monitor", "--log-level", "ERROR"]
        start = time.perf_counter()
        subprocess.run([*command, "--db", f"{tmp}/empty.sqlite"], input=b"t,x,v,phi\n", check=True)
        startup = time.perf_counter() - start
        start = time.perf_counter()
        subprocess.run([*command, "--db", f"{tmp}/stdin.sqlite"], input=data, check=True)
        wall = time.perf_counter() - start - startup
        print(
            f"  stdin: {n / wall:10.0f} samples/s ({wall:.2f} s after {startup:.2f} s of start-up)"
        )
        # TCP: a server sends the whole stream; the service connects.
        server = socket.create_server(("127.0.0.1", 0))
        port = server.getsockname()[1]
        runner = MonitorRunner(MonitorConfig(name="tcp"), Store(f"{tmp}/tcp.sqlite"))
        stop = threading.Event()
        thread = threading.Thread(target=runner.run, args=(TcpSource("127.0.0.1", port), stop))
        thread.start()
        conn, _ = server.accept()
        start = time.perf_counter()
        conn.sendall(data)
        wait_samples(runner, n)
        wall = time.perf_counter() - start
        conn.close()
        stop.set()
        thread.join()
        server.close()
        print(f"  TCP:   {n / wall:10.0f} samples/s ({wall:.2f} s)")
        mqtt_throughput(tmp, rows)


def mqtt_throughput(tmp: str, rows: np.ndarray) -> None:
    import shutil


    broker_exe = shutil.which("mosquitto") or "/usr/sbin/mosquitto"
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    broker = subprocess.Popen([broker_exe, "-p", str(port)], stderr=subprocess.DEVNULL)
    try:
        time.sleep(0.5)
        block = 5000
        messages = ["\n".join(lines_of(rows[i : i + block])) for i in range(0, len(rows), block)]
        runner = MonitorRunner(MonitorConfig(name="mqtt"), Store(f"{tmp}/mqtt.sqlite"))
        source = MqttSource("127.0.0.1", port, "bench", client_id="bench-service")
        stop = threading.Event()
        thread = threading.Thread(target=runner.run, args=(source, stop))
        thread.start()
        time.sleep(1.0)
        # The DAQ publishes from its own process, as it would (not sharing the GIL).
        Path(f"{tmp}/messages.json").write_text(json.dumps(messages))
        publisher = (
            "import json, sys, paho.mqtt.client as m\n"
            "c = m.Client(m.CallbackAPIVersion.VERSION2, client_id='bench-daq')\n"
            f"c.connect('127.0.0.1', {port}); c.loop_start()\n"
            f"for p in json.load(open({tmp + '/messages.json'!r})):\n"
            "    c.publish('bench', p, qos=1)\n"
            "sys.stdin.read(); c.loop_stop()\n"
        )
        pub = subprocess.Popen([sys.executable, "-c", publisher], stdin=subprocess.PIPE)
        launched = time.perf_counter()
        # Timed from the first decided sample on: the publisher's own start-up (a Python
        # process importing paho and loading its messages) is not the service's cost.
        wait_samples(runner, 1)
        start, first = time.perf_counter(), runner.status()["samples"]
        wait_samples(runner, len(rows))
        end = time.perf_counter()
        wall, whole = end - start, end - launched
        pub.communicate(b"")
        stop.set()
        thread.join()
        print(
            f"  MQTT:  {(len(rows) - first) / wall:10.0f} samples/s ({wall:.2f} s after the "
            f"first {first} samples; {len(rows) / whole:.0f} samples/s counting the "
            f"publisher's start-up), messages of {block} samples, QoS 1"
        )
    finally:
        broker.terminate()
        broker.wait()


class PacedSource(Source):
    """Blocks of `block` lines every `block * dt` seconds, as a DAQ sends them."""

    def __init__(self, lines: list[str], block: int, dt: float) -> None:
        super().__init__("paced")
        self.lines, self.block, self.dt = lines, block, dt
        self.finite = True

    def _run(self) -> None:
        start = time.perf_counter()
        header, body = self.lines[0], self.lines[1:]
        self._put(Batch([(header, "line 1")], time.perf_counter()))
        for k, i in enumerate(range(0, len(body), self.block)):
            due = start + (k + 1) * self.block * self.dt
            time.sleep(max(0.0, due - time.perf_counter()))
            chunk = body[i : i + self.block]
            self._put(
                Batch(
                    [(line, f"line {i + j + 2}") for j, line in enumerate(chunk)],
                    time.perf_counter(),
                )
            )


def latency() -> None:
    rows = quake_channels((22,))[:10_000]  # 10 s at 1 kHz, the fault's alarm inside
    with tempfile.TemporaryDirectory() as tmp:
        runner = MonitorRunner(MonitorConfig(name="latency"), Store(f"{tmp}/l.sqlite"))
        runner.run(PacedSource(lines_of(rows), 10, 1e-3), threading.Event())
        lat = np.array([a for a, _ in runner.latencies])
        lag_ms = runner.monitor.lag * runner.dt * 1e3
        print(
            f"latency at 1 kHz in blocks of 10 ({len(lat)} blocks, CPU {cpu()}): arrival to "
            f"decision p50 {np.percentile(lat, 50) * 1e3:.2f} ms, "
            f"p99 {runner.latency_p99() * 1e3:.2f} ms, "
            f"max {lat.max() * 1e3:.2f} ms; plus the detector's lag {lag_ms:.0f} ms"
        )


class ReplaySource(Source):
    """A long replay at 200 Hz: quakes with a fault on an ambient background, as fast as
    the service takes them; calls `probe(hours)` at every whole hour of stream time."""

    def __init__(self, hours: float, quakes: int, probe: Any) -> None:
        super().__init__("replay")
        self.finite = True
        self.hours, self.quakes, self.probe = hours, quakes, probe

    def _run(self) -> None:
        dt = 5e-3
        fault = mf.Fault.stiffness(-0.2, 10.0, 25.0)
        quake = mf.simulate(el_centro_like(seed=7, duration=40.0, dt=0.02), dt=dt, fault=fault)
        ambient = mf.simulate(el_centro_like(seed=8, duration=60.0, dt=0.02, pga=0.05), dt=dt)
        texts = {}
        for name, sim in (("quake", quake), ("ambient", ambient)):
            texts[name] = [
                f"{x!r},{v!r},{p!r}"
                for x, v, p in zip(sim.x.tolist(), sim.v.tolist(), sim.phi.tolist())
            ]
        total = int(self.hours * 3600 / dt)
        every = total // max(self.quakes, 1)  # a quake starts every `every` samples
        quake_lines, ambient_lines = texts["quake"], texts["ambient"]
        self._put(Batch([("t,x,v,phi", "line 1")], time.perf_counter()))
        k, next_hour, block = 0, 1, 2000
        while k < total:
            p = k % every
            if p < len(quake_lines):
                segment, offset = quake_lines, p
            else:
                segment, offset = ambient_lines, (p - len(quake_lines)) % len(ambient_lines)
            take = min(block, len(segment) - offset, total - k, every - p)
            lines = [(f"{(k + j) * dt!r},{segment[offset + j]}", "") for j in range(take)]
            self._put(Batch(lines, time.perf_counter()))
            k += take
            if k * dt >= next_hour * 3600:
                self.probe(next_hour)
                next_hour += 1


def memory(hours: float) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        runner = MonitorRunner(
            MonitorConfig(name="replay", dt=5e-3, checkpoint_every=5.0), Store(f"{tmp}/r.sqlite")
        )
        marks: dict[int, tuple[float, float]] = {}
        start = time.perf_counter()

        def probe(hour: int) -> None:
            marks[hour] = (rss_mb(), time.perf_counter() - start)

        print(
            f"memory: {hours:g} h of 200 Hz with {round(50 * hours / 24)} quakes, CPU {cpu()}; "
            f"RSS before {rss_mb():.0f} MB"
        )
        runner.run(ReplaySource(hours, max(1, round(50 * hours / 24)), probe), threading.Event())
        wall = time.perf_counter() - start
        for hour, (rss, at) in sorted(marks.items()):
            if hour in (1, 2, 6, 12, 24) or hour == max(marks):
                print(
                    f"  after {hour:2d} h of stream ({at:6.0f} s of wall time): RSS {rss:6.1f} MB"
                )
        events = runner.store.events("replay", limit=100000)
        samples = runner.status()["samples"]
        size = os.path.getsize(f"{tmp}/r.sqlite") / 1e6
        print(
            f"  {samples} samples in {wall:.0f} s ({samples / wall:.0f}/s), "
            f"{len(events)} alarm events, database {size:.0f} MB (WAL not counted)"
        )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("what", choices=("throughput", "latency", "memory"))
    parser.add_argument("--hours", type=float, default=24.0)
    args = parser.parse_args()
    import logging

    logging.basicConfig(level=logging.ERROR)  # the alarms' log lines are not the figures
    if args.what == "throughput":
        throughput()
    elif args.what == "latency":
        latency()
    else:
        memory(args.hours)
    return 0


if __name__ == "__main__":
    _ = io
    sys.exit(main())
