"""``mrfault monitor``, the always-on service, as a real process: a SIGKILL in the middle
of an alarm and a restart on the stream replayed from its start leave the ``events``
table equal to an uninterrupted run's; bad input is counted and logged, never fatal; a
bad configuration is refused before anything is read; the service says which sample it
resumes after.

The 20-kill recovery run is a benchmark (benches/service_recovery.py); here a few kills.
"""

from __future__ import annotations

import io
import signal
import sqlite3
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from mrfault.service import MonitorConfig, MonitorRunner, ServiceConfig, Store
from mrfault.service.config import ConfigError
from mrfault.service.sources import StdinSource
from service_support import (
    T0,
    events_table,
    lines_of,
    open_event_in,
    quake_channels,
    run_to_end,
    service_command,
)

#: Lines per write and the pause between writes when a test paces the stream: 250
#: samples every 10 ms, 25 times real time at 1 kHz, so a 28 s stream takes about 1 s
#: and a kill can land inside a 5 s alarm.
CHUNK, PAUSE = 250, 0.01


@pytest.fixture(scope="module")
def rows() -> np.ndarray:
    return quake_channels()


@pytest.fixture(scope="module")
def lines(rows: np.ndarray) -> list[str]:
    return lines_of(rows)


@pytest.fixture(scope="module")
def uninterrupted(
    tmp_path_factory: pytest.TempPathFactory, lines: list[str]
) -> list[tuple[object, ...]]:
    db = tmp_path_factory.mktemp("whole") / "monitor.sqlite"
    run_to_end(db, lines)
    table = events_table(db)
    assert len(table) >= 2 and all(row[5] is not None for row in table), table
    return table


def killed_then_replayed(db: Path, lines: list[str], when: str, extra_chunks: int) -> bytes:
    """Feed the service at pace until `when` (``"open"``: an alarm is open in the
    database; ``"closed"``: the first alarm has closed), `extra_chunks` more chunks, then
    SIGKILL it; restart on the whole stream replayed; returns the restart's log."""
    proc = subprocess.Popen(service_command(db), stdin=subprocess.PIPE, stderr=subprocess.PIPE)
    assert proc.stdin is not None
    seen = False
    fed = 0
    for i in range(0, len(lines), CHUNK):
        proc.stdin.write(("\n".join(lines[i : i + CHUNK]) + "\n").encode())
        proc.stdin.flush()
        time.sleep(PAUSE)
        fed += 1
        if not seen:
            if when == "open":
                seen = open_event_in(db)
            else:
                seen = len([r for r in _rows(db) if r[5] is not None]) >= 1
            continue
        extra_chunks -= 1
        if extra_chunks < 0:
            break
    assert seen, f"the stream ended before the kill point ({when})"
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    done = run_to_end(db, lines)
    return done.stderr


def _rows(db: Path) -> list[tuple[object, ...]]:
    try:
        return events_table(db)
    except sqlite3.OperationalError:
        return []


@pytest.mark.parametrize(
    ("when", "extra_chunks"),
    [("open", 0), ("open", 6), ("closed", 3)],
    ids=["alarm-just-open", "alarm-open-1.5s", "first-alarm-closed"],
)
def test_a_sigkill_and_a_replay_give_the_uninterrupted_events(
    tmp_path: Path,
    lines: list[str],
    uninterrupted: list[tuple[object, ...]],
    when: str,
    extra_chunks: int,
) -> None:
    db = tmp_path / "monitor.sqlite"
    log = killed_then_replayed(db, lines, when, extra_chunks).decode()
    assert "resuming after sample" in log, log
    assert events_table(db) == uninterrupted


def test_the_restart_says_where_it_resumes_and_skips_what_it_holds(
    tmp_path: Path, lines: list[str], rows: np.ndarray
) -> None:
    db = tmp_path / "monitor.sqlite"
    half = len(rows) // 2
    run_to_end(db, lines[: half + 1])  # header + half the samples
    store = Store(db)
    cp = store.checkpoint("default")
    assert cp is not None and cp.samples == half and cp.last_t == rows[half - 1, 0]
    runner = MonitorRunner(MonitorConfig(), store)
    assert runner.status()["resumed_after"] == {"t": cp.last_t, "samples": half}
    source = StdinSource(io.BytesIO(("\n".join(lines) + "\n").encode()))
    runner.run(source, threading.Event())
    status = runner.status()
    assert status["replayed_skipped"] == half
    assert status["samples"] == len(rows)
    assert status["bad_lines"] == 0


def test_bad_input_is_counted_and_logged_and_the_service_goes_on(
    tmp_path: Path, rows: np.ndarray, caplog: pytest.LogCaptureFixture
) -> None:
    good = lines_of(rows[:6000])
    bad = list(good)
    bad.insert(1000, "1,2")  # malformed: 2 fields
    bad.insert(2000, f"{T0 + 1.5},0.1,abc,3")  # non-numeric
    bad.insert(3000, f"{T0 + 0.5},0.0,0.0,0.0")  # time going backwards
    del bad[4000:4010]  # a gap of 10 samples
    runner = MonitorRunner(MonitorConfig(), Store(tmp_path / "m.sqlite"))
    with caplog.at_level("WARNING", logger="mrfault.service"):
        runner.run(StdinSource(io.BytesIO(("\n".join(bad) + "\n").encode())), threading.Event())
    status = runner.status()
    assert status["bad_by_reason"] == {
        "malformed line": 1,
        "non-numeric value": 1,
        "time going backwards": 1,
    }
    assert status["gap_samples"] == 10
    assert status["samples"] == 6000  # the gap's samples are taken in as dropouts
    assert status["dropped"] == 10
    text = caplog.text
    # Each logged with its line and byte offset (the lines before it are all there).
    for line_no, reason in ((1001, "malformed line"), (2001, "non-numeric value"),
                            (3001, "time going backwards")):  # fmt: skip
        offset = sum(len(line) + 1 for line in bad[: line_no - 1])
        assert f"line {line_no} (byte {offset}): {reason}" in text, (reason, text)


def test_a_quiet_source_says_no_data(tmp_path: Path, rows: np.ndarray) -> None:
    runner = MonitorRunner(MonitorConfig(quiet_after=0.2), Store(tmp_path / "m.sqlite"))
    assert runner.state() == "no data"
    runner.run(
        StdinSource(io.BytesIO(("\n".join(lines_of(rows[:500])) + "\n").encode())),
        threading.Event(),
    )
    assert runner.state() == "healthy"
    time.sleep(0.3)
    assert runner.state() == "no data"


@pytest.mark.parametrize(
    ("cfg", "fragment"),
    [
        (ServiceConfig(monitors=[]), "no monitor configured"),
        (ServiceConfig(monitors=[MonitorConfig(dt=0.0)]), "`dt` = 0.0"),
        (ServiceConfig(monitors=[MonitorConfig(input="udp://x:1")]), "--input 'udp://x:1'"),
        (ServiceConfig(monitors=[MonitorConfig(), MonitorConfig()]), "names must differ"),
        (ServiceConfig(http="0.0.0.0:8050", monitors=[MonitorConfig()]), "give a `token`"),
        (ServiceConfig(monitors=[MonitorConfig(thresholds="/nonexistent.json")]), "does not exist"),
    ],
)
def test_a_bad_configuration_is_refused_before_reading(cfg: ServiceConfig, fragment: str) -> None:
    with pytest.raises(ConfigError, match=fragment.replace("(", r"\(").replace("[", r"\[")):
        cfg.check()


def test_the_command_line_refuses_a_bad_configuration(tmp_path: Path) -> None:
    done = subprocess.run(
        service_command(tmp_path / "m.sqlite", "--dt", "-1"),
        input=b"t,x,v,phi\n",
        capture_output=True,
        timeout=60,
    )
    assert done.returncode == 2
    assert b"mrfault: error: monitor:" in done.stderr and b"`dt` = -1.0" in done.stderr
    assert not (tmp_path / "m.sqlite").exists()


#: The outage test's settings: max_gap 1 s, and an outage of 3 s cut out of the first
#: quake's alarm (its fault is on [4, 9) s), 10 samples past t = 6 s so that the sample
#: at 6.000 s (a 10 Hz trend row) is among the last `lag` before it.
MAX_GAP, OUTAGE_FROM, OUTAGE_TO = 1.0, 6010, 9010


def test_an_outage_longer_than_max_gap_restarts_the_monitor_and_loses_nothing(
    tmp_path: Path, rows: np.ndarray, caplog: pytest.LogCaptureFixture
) -> None:
    kept = np.concatenate([rows[:OUTAGE_FROM], rows[OUTAGE_TO:]])
    cfg = MonitorConfig(max_gap=MAX_GAP)
    db = tmp_path / "m.sqlite"
    whole = MonitorRunner(cfg, Store(tmp_path / "whole.sqlite"))
    whole.run(
        StdinSource(io.BytesIO(("\n".join(lines_of(rows)) + "\n").encode())), threading.Event()
    )
    runner = MonitorRunner(cfg, Store(db))
    with caplog.at_level("WARNING", logger="mrfault.service"):
        runner.run(
            StdinSource(io.BytesIO(("\n".join(lines_of(kept)) + "\n").encode())), threading.Event()
        )
    t_from, t_to = rows[OUTAGE_FROM, 0], rows[OUTAGE_TO, 0]
    status = runner.status()
    assert status["outages"] == 1
    assert status["last_outage"] == {
        "t_from": t_from,
        "t_to": t_to,
        "seconds": t_to - t_from,
        "missing": OUTAGE_TO - OUTAGE_FROM,
    }
    lag = runner.monitor.lag
    # Every sample taken in, and the `lag` dropouts that decided the last ones before it.
    assert status["samples"] == len(kept) + lag and status["gap_samples"] == lag
    assert "an outage of 3.000 s" in caplog.text and "alarm close" in caplog.text
    with sqlite3.connect(db) as con:
        assert con.execute("SELECT t_from, t_to, missing FROM gaps").fetchall() == [
            (t_from, t_to, OUTAGE_TO - OUTAGE_FROM)
        ]
        trend = dict(con.execute("SELECT t, x FROM trend").fetchall())
    # The samples before the outage were decided (6.000 s is 10 before its start) ...
    assert trend[rows[6000, 0]] == rows[6000, 1]
    # ... and after it the clock is the stream's own: a trend row's time carries its x,
    # and the 10 Hz rows keep the stream's grid (multiples of 0.1 s), though the Monitor
    # restarted at 9.010 s.
    assert trend[rows[OUTAGE_TO + 2990, 0]] == rows[OUTAGE_TO + 2990, 1]
    assert rows[OUTAGE_TO + 3000, 0] not in trend
    after = [t for t in trend if t > rows[OUTAGE_TO, 0]]
    assert after and all(round(t / 1e-3) % 100 == 0 for t in after)
    # The alarm open when the data stopped is closed at the outage's start; it began as
    # the uninterrupted run's first alarm (the same samples before it).
    events = events_table(db)
    first = events_table(tmp_path / "whole.sqlite")[0]
    assert events[0][3:5] == first[3:5] and events[0][5] == t_from
    assert all(e[5] is not None for e in events)
    assert all(e[3] > t_to for e in events[1:])  # any later alarm is after it
    # A restart replayed from the start over the outage: the same events, one outage.
    again = MonitorRunner(cfg, Store(db))
    again.run(
        StdinSource(io.BytesIO(("\n".join(lines_of(kept)) + "\n").encode())), threading.Event()
    )
    assert events_table(db) == events
    assert again.status()["outages"] == 1 and again.status()["samples"] == len(kept) + lag


def test_a_database_without_the_sensor_column_is_migrated(tmp_path: Path) -> None:
    db = tmp_path / "old.sqlite"
    with sqlite3.connect(db) as con:  # the first service's layout
        con.execute(
            "CREATE TABLE events (monitor TEXT NOT NULL, kind TEXT NOT NULL, start REAL NOT NULL, "
            'raised REAL NOT NULL, "end" REAL, delta_a REAL, ci_low REAL, ci_high REAL, '
            "PRIMARY KEY (monitor, start))"
        )
        con.execute(
            "INSERT INTO events VALUES ('default', 'stiffness', 1.0, 1.5, 2.0, -0.2, -0.3, -0.1)"
        )
    store = Store(db)
    (old,) = store.events()
    assert old["sensor"] is None and old["kind"] == "stiffness" and old["end"] == 2.0
    runner = MonitorRunner(MonitorConfig(), store)
    runner.t0 = 100.0

    class SensorAlarm:  # an Alarm of a sensor set (Alarm.sensor, issue 19)
        sensor = "phi"

        def to_dict(self) -> dict[str, object]:
            nan = float("nan")
            return {"kind": "sensor", "start": 1.0, "raised": 1.1, "end": None,
                    "delta_a": nan, "ci_low": nan, "ci_high": nan}  # fmt: skip

    row = runner._row(SensorAlarm())
    assert row["sensor"] == "phi" and row["start"] == 101.0 and row["delta_a"] is None
    store.write_block("default", [row], [])
    assert [(e["sensor"], e["kind"]) for e in store.events()] == [
        ("phi", "sensor"),
        (None, "stiffness"),
    ]
    assert Store(db).events()[0]["sensor"] == "phi"  # opened again: nothing to migrate


def test_a_crash_after_an_outage_replayed_does_not_close_its_alarm_twice(
    tmp_path: Path, rows: np.ndarray
) -> None:
    kept = np.concatenate([rows[:OUTAGE_FROM], rows[OUTAGE_TO:]])
    cfg = MonitorConfig(max_gap=MAX_GAP)
    db = tmp_path / "m.sqlite"

    def run(part: np.ndarray, hook: object = None) -> MonitorRunner:
        runner = MonitorRunner(cfg, Store(db), hook)  # type: ignore[arg-type]
        data = ("\n".join(lines_of(part)) + "\n").encode()
        runner.run(StdinSource(io.BytesIO(data)), threading.Event())
        return runner

    assert run(kept[:5000]).open_event is not None  # a checkpoint with the alarm open
    with sqlite3.connect(db) as con:
        before = con.execute("SELECT * FROM checkpoints").fetchall()
    run(kept)  # through the outage: the alarm closed at its start, a later checkpoint
    events = events_table(db)
    # A crash after the outage, before any checkpoint after it: the older one is the last.
    with sqlite3.connect(db) as con:
        con.execute("DELETE FROM checkpoints")
        con.executemany("INSERT INTO checkpoints VALUES (?, ?, ?, ?, ?, ?)", before)

    class Recorder:
        calls: list[tuple[float, str]] = []

        def fire(self, row: dict[str, object], change: str) -> None:
            self.calls.append((row["start"], change))  # type: ignore[arg-type]

    hook = Recorder()
    again = run(kept, hook)
    assert events_table(db) == events and again.status()["outages"] == 1
    first_start = events[0][3]
    assert all(start != first_start for start, _ in hook.calls), hook.calls
