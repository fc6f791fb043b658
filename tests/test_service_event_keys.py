"""The ``events`` table's key: a sensor alarm and an isolator alarm of one monitor that
start at the same instant are two rows, both open at once, each closed by its own change;
and a database written with the first layout's key ``(monitor, start)`` is rebuilt on
opening without losing a row."""

from __future__ import annotations

import sqlite3
from pathlib import Path
from types import SimpleNamespace

import numpy as np
from mrfault.service import MonitorConfig, MonitorRunner, Store
from mrfault.service.store import EVENT_COLUMNS
from service_support import DecidedEventsOnly, events_table

NAN = float("nan")


def _row(sensor: str | None, kind: str, end: float | None) -> dict[str, object]:
    return {"monitor": "m", "sensor": sensor, "kind": kind, "start": 5.0, "raised": 5.2,
            "end": end, "delta_a": -0.05, "ci_low": NAN, "ci_high": NAN}  # fmt: skip


def test_a_sensor_and_an_isolator_alarm_of_one_start_are_two_rows(tmp_path: Path) -> None:
    db = tmp_path / "m.sqlite"
    store = Store(db)
    store.write_block("m", [_row(None, "stiffness", None), _row("phi", "sensor", None)], [])
    # A later block closes the sensor alarm only; the isolator's stays open.
    store.write_block("m", [_row("phi", "sensor", 9.0)], [])
    rows = {row[1]: row for row in events_table(db)}
    assert set(rows) == {None, "phi"}
    assert rows[None][2] == "stiffness" and rows[None][5] is None
    assert rows["phi"][2] == "sensor" and rows["phi"][5] == 9.0
    assert store.known_events("m") == {
        (None, 5.0): ("stiffness", None),
        ("phi", 5.0): ("sensor", 9.0),
    }


def _alarm(kind: str, sensor: str | None, end: float | None) -> object:
    fields = {"kind": kind, "start": 1.0, "raised": 1.5, "end": end,
              "delta_a": -0.05, "ci_low": NAN, "ci_high": NAN}  # fmt: skip
    return SimpleNamespace(**fields, sensor=sensor, to_dict=lambda: fields)


def test_the_runner_keeps_both_open_and_closes_each(tmp_path: Path) -> None:
    """A stand-in Monitor reports an isolator and a sensor alarm of one start (a real pair
    with the same start to the sample needs a fault of the isolator and of a sensor at one
    instant), then the sensor's closing, then the isolator's."""

    class Both:
        lag, samples_seen, thresholds = 0, 0, (0.025, 0.025)
        dropped_samples = discarded_events = 0

        def __init__(self) -> None:
            self.blocks = [
                [_alarm("stiffness", None, None), _alarm("sensor", "phi", None)],
                [_alarm("sensor", "phi", 3.0), _alarm("stiffness", None, None)],
                [_alarm("stiffness", None, 4.0)],
            ]

        def update_many(self, x: np.ndarray, v: np.ndarray, phi: np.ndarray) -> object:
            return DecidedEventsOnly(self.blocks.pop(0))

        def to_bytes(self) -> bytes:
            return b""

    class Recorder:
        def __init__(self) -> None:
            self.calls: list[tuple[str, object]] = []

        def fire(self, row: dict[str, object], change: str) -> None:
            self.calls.append((change, row["sensor"]))

    hook = Recorder()
    db = tmp_path / "m.sqlite"
    runner = MonitorRunner(MonitorConfig(), Store(db), hook)  # type: ignore[arg-type]
    runner.monitor = Both()
    runner.t0 = 100.0
    seen = []
    for _ in range(3):
        runner._values = [(0.0, 0.0, 0.0)]
        runner._decide(runner._values, 0)
        seen.append(sorted(str(s) for s in runner.open_events))
    assert seen == [["None", "phi"], ["None"], []]
    assert hook.calls == [("open", None), ("open", "phi"), ("close", "phi"), ("close", None)]
    rows = {row[1]: row for row in events_table(db)}
    assert rows[None][3:6] == (101.0, 101.5, 104.0)
    assert rows["phi"][3:6] == (101.0, 101.5, 103.0)


def test_a_database_of_the_first_key_is_rebuilt_without_losing_a_row(tmp_path: Path) -> None:
    db = tmp_path / "old.sqlite"
    with sqlite3.connect(db) as con:  # the layout before the sensor column existed
        con.execute(
            "CREATE TABLE events (monitor TEXT NOT NULL, kind TEXT NOT NULL, start REAL NOT "
            'NULL, raised REAL NOT NULL, "end" REAL, delta_a REAL, ci_low REAL, ci_high REAL, '
            "PRIMARY KEY (monitor, start))"
        )
        old = [("m", "stiffness", 1.0, 1.2, 2.0, -0.1, -0.11, -0.09),
               ("m", "damping", 3.0, 3.3, None, 0.05, 0.04, 0.06)]  # fmt: skip
        con.executemany("INSERT INTO events VALUES (?, ?, ?, ?, ?, ?, ?, ?)", old)
    store = Store(db)
    with sqlite3.connect(db) as con:
        pk = [row[1] for row in con.execute("PRAGMA table_info(events)") if row[5]]
        tables = {row[0] for row in con.execute("SELECT name FROM sqlite_master")}
    assert pk == [] and "events_key" in tables and "events_keyed_by_start" not in tables
    kept = [dict(zip(EVENT_COLUMNS, row)) for row in events_table(db)]
    assert [(e["kind"], e["start"], e["end"], e["sensor"]) for e in kept] == [
        ("stiffness", 1.0, 2.0, None),
        ("damping", 3.0, None, None),
    ]
    # The rebuilt table takes a sensor alarm of the same start as a row of its own.
    store.write_block("m", [{**kept[0], "sensor": "a_base", "kind": "sensor"}], [])
    assert len(events_table(db)) == 3
    Store(db)  # opening again changes nothing
    assert len(events_table(db)) == 3
