"""What operators ask of the service: the alarm hook (a command given each event change
as JSON), thresholds reloaded from their file without a restart, several monitors from
one TOML file, and the post-earthquake report."""

from __future__ import annotations

import io
import json
import os
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from mrfault.service import MonitorConfig, MonitorRunner, Store, load_toml
from mrfault.service.config import ConfigError
from mrfault.service.hooks import Hook
from mrfault.service.sources import StdinSource
from service_support import DecidedEventsOnly, events_table, lines_of, quake_channels


@pytest.fixture(scope="module")
def rows() -> np.ndarray:
    return quake_channels((22,))


def feed(runner: MonitorRunner, rows: np.ndarray) -> None:
    data = ("\n".join(lines_of(rows)) + "\n").encode()
    runner.run(StdinSource(io.BytesIO(data)), threading.Event())


def test_the_hook_gets_each_event_change_as_json(tmp_path: Path, rows: np.ndarray) -> None:
    out = tmp_path / "hook.jsonl"
    script = tmp_path / "hook.py"
    script.write_text(f"import sys\nopen({str(out)!r}, 'a').write(sys.stdin.read() + '\\n')\n")
    hook = Hook(f"{sys.executable} {script}")
    runner = MonitorRunner(MonitorConfig(), Store(tmp_path / "m.sqlite"), hook)
    feed(runner, rows)
    hook.close()
    calls = [json.loads(line) for line in out.read_text().splitlines()]
    assert [c["change"] for c in calls] == ["open", "close"], calls
    (row,) = events_table(tmp_path / "m.sqlite")
    assert calls[-1]["end"] == row[5] and calls[-1]["kind"] == "stiffness"
    assert hook.counts == {"ok": 2}


def test_the_hook_can_post_to_a_url(tmp_path: Path, rows: np.ndarray) -> None:
    from http.server import BaseHTTPRequestHandler, HTTPServer

    received: list[dict[str, object]] = []

    class Receiver(BaseHTTPRequestHandler):
        def do_POST(self) -> None:  # noqa: N802
            received.append(json.loads(self.rfile.read(int(self.headers["Content-Length"]))))
            self.send_response(204)
            self.end_headers()

        def log_message(self, *args: object) -> None:
            pass

    server = HTTPServer(("127.0.0.1", 0), Receiver)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    hook = Hook(f"http://127.0.0.1:{server.server_address[1]}/alarm")
    runner = MonitorRunner(MonitorConfig(), Store(tmp_path / "m.sqlite"), hook)
    feed(runner, rows)
    hook.close()
    server.shutdown()
    assert [r["change"] for r in received] == ["open", "close"]
    assert received[0]["monitor"] == "default" and received[0]["kind"] == "stiffness"


def test_thresholds_are_reloaded_from_their_file(tmp_path: Path, rows: np.ndarray) -> None:
    thresholds = tmp_path / "thresholds.json"
    thresholds.write_text(json.dumps({"stiffness": 0.5, "damping": 0.5}))
    runner = MonitorRunner(MonitorConfig(thresholds=str(thresholds)), Store(tmp_path / "m.sqlite"))
    assert runner.monitor.thresholds == (0.5, 0.5)
    assert not runner.reload_thresholds()  # unchanged
    time.sleep(0.01)
    thresholds.write_text(json.dumps({"thresholds": {"stiffness": 0.03, "damping": 0.04}}))
    os.utime(thresholds, ns=(time.time_ns(), time.time_ns() + 1_000_000))
    assert runner.reload_thresholds()
    assert runner.monitor.thresholds == (0.03, 0.04)
    thresholds.write_text("not json")
    os.utime(thresholds, ns=(time.time_ns(), time.time_ns() + 2_000_000))
    assert not runner.reload_thresholds()  # refused, logged, counted; the old ones stay
    assert runner.counts["thresholds refused"] == 1 and runner.monitor.thresholds == (0.03, 0.04)


def test_several_monitors_from_one_toml_file(tmp_path: Path) -> None:
    (tmp_path / "north.json").write_text(json.dumps({"stiffness": 0.03, "damping": 0.03}))
    config = tmp_path / "service.toml"
    config.write_text(
        f"""
db = "{tmp_path / "all.sqlite"}"
http = "127.0.0.1:0"

[[monitor]]
name = "north"
input = "tcp://127.0.0.1:5001"
thresholds = "{tmp_path / "north.json"}"
design_displacement = 0.3
moat_gap = 0.45

[[monitor]]
name = "south"
input = "-"
dt = 5e-3
"""
    )
    cfg = load_toml(str(config))
    cfg.check()
    assert [m.name for m in cfg.monitors] == ["north", "south"]
    assert cfg.monitors[1].dt == 5e-3 and cfg.monitors[0].moat_gap == 0.45
    config.write_text('[[monitor]]\nname = "x"\nspeed = 3\n')
    with pytest.raises(ConfigError, match="unknown keys"):
        load_toml(str(config))


def test_a_report_after_the_earthquake(tmp_path: Path, rows: np.ndarray) -> None:
    cfg = MonitorConfig(design_displacement=0.3, moat_gap=0.45)
    store = Store(tmp_path / "m.sqlite")
    runner = MonitorRunner(cfg, store, reports=tmp_path / "reports")
    feed(runner, rows)
    (report,) = store.reports()
    text = Path(report["path"]).read_text()
    peak = float(np.max(np.abs(rows[:, 1])))
    assert f"| peak displacement | {peak:.4f} m | {peak / 0.3:.0%} of 0.300 m" in text
    assert "| stiffness |" in text and "![displacement]" in text
    assert (tmp_path / "reports" / Path(report["path"]).name.replace(".md", ".svg")).is_file()


@pytest.mark.parametrize(
    ("reloaded", "same_table"),
    [((0.025, 0.025), True), ((0.03, 0.035), False)],
    ids=["same-values", "new-values"],
)
def test_a_reload_during_an_alarm_keeps_it_open_and_the_state(
    tmp_path: Path, rows: np.ndarray, reloaded: tuple[float, float], same_table: bool
) -> None:
    thresholds = tmp_path / "thresholds.json"
    thresholds.write_text(json.dumps({"stiffness": 0.025, "damping": 0.025}))
    cfg = MonitorConfig(thresholds=str(thresholds))
    reference = tmp_path / "reference.sqlite"
    feed(MonitorRunner(cfg, Store(reference)), rows)
    (event,) = events_table(reference)
    # Half a second into the alarm (its `raised`, in the stream's clock T0 + index * dt).
    split = round((event[4] - rows[0, 0]) / 1e-3) + 500
    db = tmp_path / "m.sqlite"
    runner = MonitorRunner(cfg, Store(db))
    feed(runner, rows[:split])
    assert runner.state() == "alarm"
    open_before, samples = runner.open_event, runner.status()["samples"]
    thresholds.write_text(json.dumps({"stiffness": reloaded[0], "damping": reloaded[1]}))
    os.utime(thresholds, ns=(time.time_ns(), time.time_ns() + 1_000_000))
    assert runner.reload_thresholds()
    assert runner.monitor.thresholds == reloaded
    # Nothing rebuilt: the same open alarm, the same clock, no warm-up.
    assert runner.open_event == open_before and runner.state() == "alarm"
    assert runner.status()["samples"] == samples
    feed(runner, rows[split:])
    (after,) = events_table(db)  # one event across the reload, not one cut in two
    assert after[3:5] == event[3:5] and after[5] is not None  # its start and raised
    if same_table:  # the same thresholds: exactly the uninterrupted run
        assert events_table(db) == events_table(reference)
    # A restart after the file changed again takes the file's, not the checkpoint's.
    thresholds.write_text(json.dumps({"stiffness": 0.04, "damping": 0.045}))
    restarted = MonitorRunner(cfg, Store(db))
    assert restarted.resumed_after is not None and restarted.monitor.thresholds == (0.04, 0.045)


def test_two_monitors_in_one_service_from_toml_one_on_a_sequence_clock(
    tmp_path: Path, rows: np.ndarray
) -> None:
    """Two isolator groups of one building, each from its own TCP DAQ: one with time
    stamps, one with sample numbers (``seq``, time ``seq * dt``); the service runs both,
    each event row carries its monitor's name, each writes heartbeats."""
    import signal
    import socket
    import sqlite3
    import subprocess

    from service_support import T0, service_command

    reference = tmp_path / "reference.sqlite"
    feed(MonitorRunner(MonitorConfig(), Store(reference)), rows)
    expected = events_table(reference)
    servers = {name: socket.create_server(("127.0.0.1", 0)) for name in ("north", "south")}
    seq = np.rint((rows[:, 0]) / 1e-3).astype(np.int64)  # T0 / dt + k
    texts = {
        "north": "\n".join(lines_of(rows)) + "\n",
        "south": "seq,x,v,phi\n"
        + "".join(f"{n},{r[1]!r},{r[2]!r},{r[3]!r}\n" for n, r in zip(seq, rows.tolist())),
    }
    config = tmp_path / "service.toml"
    config.write_text(
        "".join(
            f'[[monitor]]\nname = "{name}"\ninput = "tcp://127.0.0.1:{s.getsockname()[1]}"\n'
            for name, s in servers.items()
        )
    )
    db = tmp_path / "building.sqlite"
    command = [c for c in service_command(db) if c not in ("--checkpoint-every", "0.05")]
    proc = subprocess.Popen([*command, "--config", str(config)], stderr=subprocess.PIPE)

    def serve(name: str) -> None:
        conn, _ = servers[name].accept()
        with conn:
            conn.sendall(texts[name].encode())
            time.sleep(30)  # held open: a live DAQ does not hang up

    threads = [threading.Thread(target=serve, args=(n,), daemon=True) for n in servers]
    for thread in threads:
        thread.start()
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            time.sleep(0.2)
            try:  # both monitors' last trend rows (10 Hz, decided `lag` samples late)
                with sqlite3.connect(db, timeout=1) as con:
                    names = con.execute(
                        "SELECT DISTINCT monitor FROM trend WHERE t >= ?", (rows[-200, 0],)
                    ).fetchall()
            except sqlite3.OperationalError:
                continue
            if sorted(names) == [("north",), ("south",)]:
                break
        else:
            raise AssertionError("the service did not take in both streams")
    finally:
        proc.send_signal(signal.SIGTERM)  # a clean stop: last checkpoints
        proc.wait(60)
        for s in servers.values():
            s.close()
    assert proc.returncode == 0, proc.stderr.read() if proc.stderr else b""
    table = events_table(db)
    north = [r[1:] for r in table if r[0] == "north"]
    south = [r[1:] for r in table if r[0] == "south"]
    assert north == [r[1:] for r in expected]
    # The sample-number clock places each sample at seq * dt: the same events, their
    # times within a rounding of T0 + k dt.
    assert [r[1] for r in south] == [r[2] for r in expected]
    np.testing.assert_allclose(
        [r[2:4] for r in south], [r[3:5] for r in expected], rtol=0, atol=1e-9 * T0
    )
    with sqlite3.connect(db) as con:
        beats = con.execute("SELECT DISTINCT monitor FROM heartbeats").fetchall()
        checkpoints = dict(con.execute("SELECT monitor, samples FROM checkpoints").fetchall())
    assert sorted(beats) == [("north",), ("south",)]
    assert checkpoints == {"north": len(rows), "south": len(rows)}


def test_the_hook_is_told_of_a_revision_of_the_kind(tmp_path: Path) -> None:
    """An open alarm whose kind the decision stage revises (stiffness, then damping as
    evidence accrues) is one row, revised in place, and the hook gets open, revise,
    close. The Monitor is a stand-in here that reports those event changes: a real
    revision needs a fault of both kinds at once."""

    class Revising:
        lag, samples_seen, thresholds = 0, 0, (0.025, 0.025)
        dropped_samples = discarded_events = 0

        def __init__(self) -> None:
            self.events = [
                [_alarm("stiffness", None)],
                [_alarm("damping", None)],
                [_alarm("damping", 3.0)],
            ]

        def update_many(self, x: np.ndarray, v: np.ndarray, phi: np.ndarray) -> object:
            self.samples_seen += len(x)
            return DecidedEventsOnly(self.events.pop(0))

        def to_bytes(self) -> bytes:
            return b""

    class Recorder:
        calls: list[tuple[str, str]] = []

        def fire(self, row: dict[str, object], change: str) -> None:
            self.calls.append((change, str(row["kind"])))

    hook = Recorder()
    db = tmp_path / "m.sqlite"
    runner = MonitorRunner(MonitorConfig(), Store(db), hook)  # type: ignore[arg-type]
    runner.monitor = Revising()
    runner.t0 = 100.0
    for _ in range(3):
        runner._values = [(0.0, 0.0, 0.0)]
        runner._decide(runner._values, 0)
    assert hook.calls == [("open", "stiffness"), ("revise", "damping"), ("close", "damping")]
    (row,) = events_table(db)
    assert row[2:6] == ("damping", 101.0, 101.5, 103.0)


def _alarm(kind: str, end: float | None) -> object:
    from types import SimpleNamespace

    nan = float("nan")
    fields = {"kind": kind, "start": 1.0, "raised": 1.5, "end": end,
              "delta_a": -0.2, "ci_low": nan, "ci_high": nan}  # fmt: skip
    return SimpleNamespace(**fields, to_dict=lambda: fields)
