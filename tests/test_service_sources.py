"""The service's network sources, for real: a TCP stream that drops its connection and
comes back (the service reconnects; the samples resume), and an MQTT topic through a real
``mosquitto`` broker started by the test, messages carrying blocks of samples, with a
persistent session that keeps what arrives while the service is down. Either way the
events are those of the same samples read from stdin.
"""

from __future__ import annotations

import io
import socket
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from mrfault.service import MonitorConfig, MonitorRunner, Store
from mrfault.service.sources import MqttSource, StdinSource, TcpSource
from service_support import lines_of, quake_channels, require_module, require_tool

#: Samples per MQTT message (a block, as a DAQ publishes them).
BLOCK = 500


@pytest.fixture(scope="module")
def rows() -> np.ndarray:
    return quake_channels((22,))


@pytest.fixture(scope="module")
def from_stdin(
    tmp_path_factory: pytest.TempPathFactory, rows: np.ndarray
) -> list[tuple[object, ...]]:
    db = tmp_path_factory.mktemp("stdin") / "m.sqlite"
    runner = MonitorRunner(MonitorConfig(), Store(db))
    data = ("\n".join(lines_of(rows)) + "\n").encode()
    runner.run(StdinSource(io.BytesIO(data)), threading.Event())
    events = events_of(db)
    assert events and events[0][2] == "stiffness"
    return events


def events_of(db: Path) -> list[tuple[object, ...]]:
    from service_support import events_table

    return events_table(db)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def until(predicate: object, timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():  # type: ignore[operator]
            return
        time.sleep(0.02)
    raise AssertionError(f"timed out waiting for {what}")


def test_a_tcp_stream_that_drops_and_comes_back(
    tmp_path: Path,
    rows: np.ndarray,
    from_stdin: list[tuple[object, ...]],
    caplog: pytest.LogCaptureFixture,
) -> None:
    server = socket.create_server(("127.0.0.1", 0))
    port = server.getsockname()[1]
    runner = MonitorRunner(
        MonitorConfig(input=f"tcp://127.0.0.1:{port}"), Store(tmp_path / "m.sqlite")
    )
    source = TcpSource("127.0.0.1", port)
    stop = threading.Event()
    thread = threading.Thread(target=runner.run, args=(source, stop))
    caplog.set_level("INFO", logger="mrfault.service")
    thread.start()
    half = len(rows) // 2
    for part in (rows[:half], rows[half:]):
        conn, _ = server.accept()
        with conn:
            # Each connection starts with its header line.
            conn.sendall(("\n".join(lines_of(part)) + "\n").encode())
        # The connection closes here: the service logs it and reconnects.
    until(lambda: runner.status()["samples"] == len(rows), 60, "every sample")
    stop.set()
    thread.join(30)
    server.close()
    assert source.events["disconnected"] >= 1 and source.events["reconnected"] >= 1
    # The disconnection is logged with where the stream had got to.
    first = lines_of(rows[:half])
    where = f"disconnected (connection 1, after line {len(first)}, byte "
    assert where + f"{sum(len(line) + 1 for line in first)})" in caplog.text, caplog.text
    assert runner.status()["bad_lines"] == 0
    assert events_of(tmp_path / "m.sqlite") == from_stdin


def test_mqtt_blocks_through_a_real_mosquitto_with_a_persistent_session(
    tmp_path: Path, rows: np.ndarray, from_stdin: list[tuple[object, ...]]
) -> None:
    require_module("paho.mqtt.client")
    broker_exe = require_tool("mosquitto")
    import paho.mqtt.client as mqtt

    port = free_port()
    broker = subprocess.Popen([broker_exe, "-p", str(port)], stderr=subprocess.PIPE)
    try:
        until(lambda: _listening(port), 10, "mosquitto")
        publisher = mqtt.Client(mqtt.CallbackAPIVersion.VERSION2, client_id="daq")
        publisher.connect("127.0.0.1", port)
        publisher.loop_start()
        db = tmp_path / "m.sqlite"
        cfg = MonitorConfig(input=f"mqtt://127.0.0.1:{port}/building/iso")
        blocks = [rows[i : i + BLOCK] for i in range(0, len(rows), BLOCK)]
        first = len(blocks) // 2

        def start() -> tuple[MonitorRunner, MqttSource, threading.Event, threading.Thread]:
            runner = MonitorRunner(cfg, Store(db))
            source = MqttSource("127.0.0.1", port, "building/iso", client_id="mrfault-test")
            stop = threading.Event()
            thread = threading.Thread(target=runner.run, args=(source, stop))
            thread.start()
            return runner, source, stop, thread

        runner, _, stop, thread = start()
        time.sleep(1.0)  # subscribed (a persistent session from now on)

        def publish(part: list[np.ndarray]) -> None:
            for block in part:
                info = publisher.publish("building/iso", "\n".join(lines_of(block)), qos=1)
                info.wait_for_publish(10)

        publish(blocks[:first])
        n_first = sum(len(b) for b in blocks[:first])
        until(lambda: runner.status()["samples"] == n_first, 60, "the first half")
        stop.set()
        thread.join(30)
        # The service is down: the broker keeps the messages of its persistent session.
        publish(blocks[first:])
        runner, _, stop, thread = start()
        assert runner.status()["resumed_after"]["samples"] == n_first
        until(lambda: runner.status()["samples"] == len(rows), 60, "the queued half")
        stop.set()
        thread.join(30)
        publisher.loop_stop()
        status = runner.status()
        assert (status["bad_lines"], status["gap_samples"]) == (0, 0), status
        assert events_of(db) == from_stdin
    finally:
        broker.terminate()
        broker.wait(10)


def _listening(port: int) -> bool:
    try:
        with socket.create_connection(("127.0.0.1", port), timeout=0.2):
            return True
    except OSError:
        return False
