"""Persistence in SQLite (the standard library's ``sqlite3``, one file, WAL journal).

Tables:

``events``
    One row per alarm event: ``monitor``, ``sensor`` (NULL for the paper's sensor set),
    ``kind``, ``start``, ``raised``, ``end`` (NULL while open), ``delta_a``, ``ci_low``,
    ``ci_high``; times in the stream's own clock [s]. ``sensor`` is the channel a sensor
    alarm names (``Alarm.sensor``), NULL for an isolator alarm. Keyed by ``(monitor,
    sensor, start)`` (a unique index, NULL-safe through ``coalesce``): a replay writes the
    same rows again, a closed row is never reopened, and a sensor alarm and an isolator
    alarm that start at one instant are two rows. A database of an earlier layout is
    brought up to this one on opening (the ``sensor`` column added, the key widened by a
    rebuild of the table in one transaction).
``trend``
    The decimated trend (10 Hz by default): ``t``, the channels ``x, v, phi``, the
    ``smoothed_residual``, the estimates ``stiffness, damping``, the ``verdict`` code,
    and the accelerations ``a_base, a_ground``; a channel the monitor's sensor set does
    not measure is NULL (a database of the paper's set only gains the last two on
    opening).
``heartbeats``
    Every few seconds: wall time, samples taken in, last time stamp, state, counters.
``checkpoints``
    The Monitor's checkpoint (``Monitor.to_bytes``) with the first sample's time ``t0``,
    the last sample's ``last_t`` and the count of samples it holds: what a restart
    resumes from.
``reports``
    The post-earthquake reports written, with their file.
``gaps``
    The outages: gaps in the stream longer than the monitor's ``max_gap``, from the first
    sample missing (``t_from``) to the first after (``t_to``), with the count of samples
    missing. Keyed by ``(monitor, t_from)``, so a replay does not count one twice.

A block of samples is written in one transaction (its events, trend rows and, when due,
the checkpoint), so a crash leaves the database at a block's end.
"""

from __future__ import annotations

import math
import sqlite3
import threading
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

__all__ = ["Checkpoint", "EVENT_COLUMNS", "Store"]

#: The columns of ``events``, in order.
EVENT_COLUMNS = (
    "monitor",
    "sensor",
    "kind",
    "start",
    "raised",
    "end",
    "delta_a",
    "ci_low",
    "ci_high",
)
#: The columns of ``trend``, in order.
TREND_COLUMNS = (
    "monitor",
    "t",
    "x",
    "v",
    "phi",
    "smoothed_residual",
    "stiffness",
    "damping",
    "verdict",
    "a_base",
    "a_ground",
)

#: One trend row, every column.
_INSERT_TREND = f"INSERT OR REPLACE INTO trend VALUES ({', '.join('?' * len(TREND_COLUMNS))})"

EVENTS_SCHEMA = """
CREATE TABLE IF NOT EXISTS events (
    monitor TEXT NOT NULL, sensor TEXT, kind TEXT NOT NULL,
    start REAL NOT NULL, raised REAL NOT NULL, "end" REAL,
    delta_a REAL, ci_low REAL, ci_high REAL
);
CREATE UNIQUE INDEX IF NOT EXISTS events_key ON events (monitor, coalesce(sensor, ''), start);
"""

SCHEMA = """
CREATE TABLE IF NOT EXISTS trend (
    monitor TEXT NOT NULL, t REAL NOT NULL, x REAL, v REAL, phi REAL,
    smoothed_residual REAL, stiffness REAL, damping REAL, verdict INTEGER,
    a_base REAL, a_ground REAL,
    PRIMARY KEY (monitor, t)
) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS heartbeats (
    monitor TEXT NOT NULL, wall REAL NOT NULL, samples INTEGER, last_t REAL,
    state TEXT, bad_lines INTEGER, dropped INTEGER
);
CREATE TABLE IF NOT EXISTS checkpoints (
    monitor TEXT PRIMARY KEY, t0 REAL NOT NULL, last_t REAL NOT NULL,
    samples INTEGER NOT NULL, state BLOB NOT NULL, wall REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS reports (
    monitor TEXT NOT NULL, t_start REAL, t_end REAL, path TEXT NOT NULL, wall REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS gaps (
    monitor TEXT NOT NULL, t_from REAL NOT NULL, t_to REAL NOT NULL, missing INTEGER NOT NULL,
    wall REAL NOT NULL, PRIMARY KEY (monitor, t_from)
);
"""

#: Reports listed to the dashboard at most (the newest; the table keeps them all).
RECENT_REPORTS = 20


@dataclass(frozen=True)
class Checkpoint:
    """A stored checkpoint: the Monitor's bytes, the first sample's time and the last's,
    and how many samples it holds."""

    t0: float
    last_t: float
    samples: int
    state: bytes


def _real(value: float | None) -> float | None:
    """NULL for NaN (SQLite would store it as NULL anyway; say so)."""
    return None if value is None or math.isnan(value) else value


def _migrate_events(db: sqlite3.Connection) -> None:
    """Bring an ``events`` table of an earlier layout up to this one, in one transaction:
    the first service's had no ``sensor`` column, and the first layouts keyed it by
    ``(monitor, start)`` as the table's primary key, which a sensor alarm and an isolator
    alarm of one instant would share."""
    columns = {row[1]: row[5] for row in db.execute("PRAGMA table_info(events)")}
    if not columns:
        return  # a new file
    db.execute("BEGIN IMMEDIATE")
    try:
        if "sensor" not in columns:
            db.execute("ALTER TABLE events ADD COLUMN sensor TEXT")
        if any(columns.values()):
            # SQLite cannot drop a primary key in place: copy the rows into a new table.
            db.execute("ALTER TABLE events RENAME TO events_keyed_by_start")
            for statement in EVENTS_SCHEMA.split(";"):
                if statement.strip():
                    db.execute(statement)
            names = ", ".join(f'"{c}"' for c in EVENT_COLUMNS)
            db.execute(f"INSERT INTO events ({names}) SELECT {names} FROM events_keyed_by_start")
            db.execute("DROP TABLE events_keyed_by_start")
        db.execute("COMMIT")
    except BaseException:
        db.execute("ROLLBACK")
        raise


def _migrate_trend(db: sqlite3.Connection) -> None:
    """The ``trend`` of the paper's set only had no accelerations."""
    trend = {row[1] for row in db.execute("PRAGMA table_info(trend)")}
    for name in ("a_base", "a_ground"):
        if name not in trend:
            db.execute(f"ALTER TABLE trend ADD COLUMN {name} REAL")


class Store:
    """The service's database: one connection for the writer, one per reader thread.

    Parameters
    ----------
    path : str or Path
        The SQLite file, created with its tables if missing.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = str(path)
        self._local = threading.local()
        self._write_lock = threading.Lock()
        db = self._connection()
        _migrate_events(db)
        db.executescript(EVENTS_SCHEMA + SCHEMA)
        _migrate_trend(db)
        db.commit()

    def _connection(self) -> sqlite3.Connection:
        db = getattr(self._local, "db", None)
        if db is None:
            db = sqlite3.connect(self.path, timeout=30.0)
            db.execute("PRAGMA journal_mode=WAL")
            # A crash (even of the machine) loses at most the last transactions, never
            # the file's consistency; fsync per block would cap the rate.
            db.execute("PRAGMA synchronous=NORMAL")
            self._local.db = db
        return db

    def checkpoint(self, monitor: str) -> Checkpoint | None:
        """The last checkpoint of `monitor`, if any."""
        row = (
            self._connection()
            .execute(
                "SELECT t0, last_t, samples, state FROM checkpoints WHERE monitor = ?", (monitor,)
            )
            .fetchone()
        )
        return None if row is None else Checkpoint(row[0], row[1], row[2], bytes(row[3]))

    def known_events(
        self, monitor: str
    ) -> dict[tuple[str | None, float], tuple[str, float | None]]:
        """``(sensor, start) -> (kind, end)`` of the events stored for `monitor` (the key
        of the table: ``sensor`` None for an isolator alarm)."""
        rows = self._connection().execute(
            'SELECT sensor, start, kind, "end" FROM events WHERE monitor = ?', (monitor,)
        )
        return {(sensor, start): (kind, end) for sensor, start, kind, end in rows}

    def write_block(
        self,
        monitor: str,
        events: Iterable[dict[str, Any]],
        trend: Sequence[tuple[Any, ...]],
        checkpoint: Checkpoint | None = None,
    ) -> None:
        """One block in one transaction: event rows (upserted), trend rows, and the
        checkpoint if given."""
        with self._write_lock:
            db = self._connection()
            with db:
                for e in events:
                    db.execute(
                        'INSERT INTO events (monitor, sensor, kind, start, raised, "end", '
                        "delta_a, ci_low, ci_high) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?) "
                        "ON CONFLICT (monitor, coalesce(sensor, ''), start) "
                        "DO UPDATE SET kind = excluded.kind, "
                        'raised = excluded.raised, "end" = excluded."end", '
                        "delta_a = excluded.delta_a, ci_low = excluded.ci_low, "
                        "ci_high = excluded.ci_high",
                        (
                            monitor,
                            e.get("sensor"),
                            e["kind"],
                            e["start"],
                            e["raised"],
                            e["end"],
                            _real(e["delta_a"]),
                            _real(e["ci_low"]),
                            _real(e["ci_high"]),
                        ),
                    )
                if trend:
                    db.executemany(_INSERT_TREND, trend)
                if checkpoint is not None:
                    db.execute(
                        "INSERT OR REPLACE INTO checkpoints VALUES (?, ?, ?, ?, ?, ?)",
                        (
                            monitor,
                            checkpoint.t0,
                            checkpoint.last_t,
                            checkpoint.samples,
                            checkpoint.state,
                            time.time(),
                        ),
                    )

    def heartbeat(
        self, monitor: str, samples: int, last_t: float | None, state: str, bad: int, dropped: int
    ) -> None:
        """Write one heartbeat."""
        with self._write_lock:
            db = self._connection()
            with db:
                db.execute(
                    "INSERT INTO heartbeats VALUES (?, ?, ?, ?, ?, ?, ?)",
                    (monitor, time.time(), samples, last_t, state, bad, dropped),
                )

    def add_report(self, monitor: str, t_start: float, t_end: float, path: str) -> None:
        """Record a post-earthquake report."""
        with self._write_lock:
            db = self._connection()
            with db:
                db.execute(
                    "INSERT INTO reports VALUES (?, ?, ?, ?, ?)",
                    (monitor, t_start, t_end, path, time.time()),
                )

    def add_gap(self, monitor: str, t_from: float, t_to: float, missing: int) -> None:
        """Record an outage (once: a replay of it is ignored)."""
        with self._write_lock:
            db = self._connection()
            with db:
                db.execute(
                    "INSERT OR IGNORE INTO gaps VALUES (?, ?, ?, ?, ?)",
                    (monitor, t_from, t_to, missing, time.time()),
                )

    def gaps(self, monitor: str) -> dict[str, Any]:
        """How many outages `monitor` had and the last one (``t_from``, ``t_to``,
        ``seconds``, ``missing``), or None."""
        db = self._connection()
        (count,) = db.execute("SELECT count(*) FROM gaps WHERE monitor = ?", (monitor,)).fetchone()
        row = db.execute(
            "SELECT t_from, t_to, missing FROM gaps WHERE monitor = ? ORDER BY t_from DESC",
            (monitor,),
        ).fetchone()
        last = None
        if row is not None:
            last = {"t_from": row[0], "t_to": row[1], "seconds": row[1] - row[0], "missing": row[2]}
        return {"count": int(count), "last": last}

    def events(self, monitor: str | None = None, limit: int = 1000) -> list[dict[str, Any]]:
        """The stored events, newest first, as dicts of :data:`EVENT_COLUMNS`."""
        sql = (
            'SELECT monitor, sensor, kind, start, raised, "end", delta_a, ci_low, ci_high '
            "FROM events"
        )
        args: tuple[Any, ...] = ()
        if monitor is not None:
            sql += " WHERE monitor = ?"
            args = (monitor,)
        sql += " ORDER BY raised DESC LIMIT ?"
        rows = self._connection().execute(sql, (*args, limit))
        return [dict(zip(EVENT_COLUMNS, row)) for row in rows]

    def trend(self, monitor: str, t_from: float, t_to: float) -> list[tuple[Any, ...]]:
        """Trend rows of `monitor` with ``t_from <= t <= t_to``, in time order."""
        return (
            self._connection()
            .execute(
                "SELECT * FROM trend WHERE monitor = ? AND t BETWEEN ? AND ? ORDER BY t",
                (monitor, t_from, t_to),
            )
            .fetchall()
        )

    def reports(self, monitor: str | None = None, limit: int = -1) -> list[dict[str, Any]]:
        """The reports written, newest first (at most `limit`; all if negative)."""
        sql = "SELECT monitor, t_start, t_end, path, wall FROM reports"
        args: tuple[Any, ...] = ()
        if monitor is not None:
            sql += " WHERE monitor = ?"
            args = (monitor,)
        rows = self._connection().execute(sql + " ORDER BY wall DESC LIMIT ?", (*args, limit))
        return [dict(zip(("monitor", "t_start", "t_end", "path", "wall"), r)) for r in rows]
