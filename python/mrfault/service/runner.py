"""The loop of one monitor: batches of lines in, the Monitor's decisions, the database
and the hooks out; and the service that runs every monitor of a configuration with its
HTTP side.

**Time.** Each sample's time stamp (or sequence number) places it on the monitor's grid,
``index = round((t - t0) / dt)`` with ``t0`` the first sample's time. A missing index is a
gap, filled with dropouts (the Monitor bridges them and flags the residual invalid) up to
``max_gap`` seconds. A sample whose index is not after the last one taken in is skipped:
a replay (counted) when it is not after the checkpoint the service resumed from, else
time going backwards (logged, counted).

**Outages.** A gap longer than ``max_gap`` is an outage: what the detector holds (its
observer, healthy model and filters) describes the building as it was before it, so
bridging it would only feed the decision stage stale states. The samples before it are
decided (the Monitor is pushed on by ``lag`` dropouts), an alarm still open is closed at
the first sample the monitor did not see (the outage's start; the hook is told), the
Monitor restarts (``reset(keep_baseline=True)``: its thresholds and a learned baseline
stay) and its clock restarts at the first sample after the outage, so that events keep
the stream's own time. The outage is logged, counted, written to the ``gaps`` table and
shown in ``/healthz``, ``/metrics`` and on the dashboard; the events before it are in the
database.

**Restart.** The Monitor's checkpoint is written every ``checkpoint_every`` seconds with
the time of the last sample it holds; a restart on the same database resumes from it and
says which sample it resumes after (log, ``/healthz``); samples up to it are skipped, so a
replay of the stream from its start, or from any point before it, is idempotent: the
``events`` table ends as after an uninterrupted run.
"""

from __future__ import annotations

import logging
import math
import os
import signal
import threading
import time
from collections import Counter, deque
from pathlib import Path
from typing import Any

import numpy as np

from .config import MonitorConfig, ServiceConfig, read_thresholds
from .hooks import Hook
from .samples import CHANNELS, FLOOR, BadLine, LineParser, Row
from .sensor_sets import configured, new_monitor
from .sources import Batch, Source, make_source
from .store import Checkpoint, Store

__all__ = ["MonitorRunner", "run_service"]

log = logging.getLogger("mrfault.service")

#: Lines taken from the queue into one block at most: large enough to amortise the
#: per-block costs (one transaction, one ``update_many``), small enough to keep latency.
MAX_BLOCK_LINES = 8192
#: Seconds between heartbeats (and checks of the thresholds file).
HEARTBEAT_EVERY = 5.0
#: Trend rows kept in memory for the dashboard's live traces (60 s at 10 Hz).
RECENT_ROWS = 600
#: Blocks whose arrival-to-decision latency is kept for the p99.
LATENCY_BLOCKS = 4096


def _runs(values: list[Any]) -> list[Any]:
    """`values` (arrays of rows from the fast path, single rows from the line-by-line
    one) as a list of arrays and lists of rows, in order."""
    out: list[Any] = []
    single: list[Any] = []
    for v in values:
        if isinstance(v, np.ndarray):
            if single:
                out.append(single)
                single = []
            out.append(v)
        else:
            single.append(v)
    if single:
        out.append(single)
    return out


def _finite_or_none(value: float | None) -> float | None:
    return None if value is None or not math.isfinite(value) else float(value)


#: The measured channels the trend keeps (``x, v, phi`` then, at the row's end, the
#: accelerations; the floors are not kept), None where the monitor's set has none.
TREND_CHANNELS = ("x", "v", "phi", "a_base", "a_ground")


def _by_keyword(channels: tuple[str, ...], block: np.ndarray) -> dict[str, np.ndarray]:
    """``Monitor.update_many``'s keywords for a block whose columns are `channels` (the
    floors, ``a_floor1 ..``, as one 2-D ``a_floors``)."""
    floors = [i for i, c in enumerate(channels) if c.startswith(FLOOR)]
    out = {c: block[:, i] for i, c in enumerate(channels) if i not in floors}
    if floors:
        out["a_floors"] = block[:, floors]
    return out


class MonitorRunner:
    """One monitor's state: the Monitor, its clock, counters and recent trend.

    Parameters
    ----------
    cfg : MonitorConfig
        The monitor's configuration (checked).
    store : Store
        The database.
    hook : Hook or None
        The alarm hook.
    reports : Path or None
        Directory for post-earthquake reports.
    """

    def __init__(
        self,
        cfg: MonitorConfig,
        store: Store,
        hook: Hook | None = None,
        reports: Path | None = None,
    ) -> None:
        import mrfault as mf

        self.mf = mf
        self.cfg = cfg
        self.name = cfg.name
        self.store = store
        self.hook = hook
        self.dt = cfg.dt
        self.decimation = max(1, round(1.0 / (cfg.trend_rate * cfg.dt)))
        self.thresholds = read_thresholds(cfg.thresholds) if cfg.thresholds else None
        self._thresholds_stamp = self._stamp()
        self.parser = LineParser(cfg.dt, cfg.name, accept=self._accept)
        # Held while the Monitor is in use: update_many runs without the GIL, and a
        # status read from the HTTP thread must wait for it.
        self.lock = threading.RLock()
        self.counts: Counter[str] = Counter()
        self.recent: deque[tuple[float, ...]] = deque(maxlen=RECENT_ROWS)
        self.latencies: deque[tuple[float, int]] = deque(maxlen=LATENCY_BLOCKS)
        # The open alarms by the sensor they name (None: the isolator's): a sensor alarm
        # and an isolator alarm may be open at once.
        self.open_events: dict[str | None, dict[str, Any]] = {}
        self.last_arrival: float | None = None  # wall clock
        self.last_t: float | None = None
        self.passed_resume = False
        # Samples the Monitor took in before its last restart at an outage (its own count
        # restarts there): the service's count is this plus ``_taken``.
        self.samples_before = 0
        self.dropped_before = 0
        self._block_start = 0
        self._values: list[Any] = []
        self._last_checkpoint = time.monotonic()
        self._last_heartbeat = 0.0
        self._tail = np.empty((0, len(CHANNELS)))
        self._placed = 0
        # Samples given to the Monitor since its last restart: its `samples_seen` plus
        # those its sensor front end still holds (the lab set's look-ahead).
        self._taken = 0
        # The header's set last taken (a header repeated needs no new check).
        self._accepted: tuple[tuple[str, ...], int] | None = None
        self.report = None
        if reports is not None:
            from .report import QuakeReporter

            self.report = QuakeReporter(self, reports)
        checkpoint = store.checkpoint(cfg.name)
        if checkpoint is None:
            self.monitor = self._new_monitor()
            self.t0: float | None = None
            self.resumed_after: dict[str, Any] | None = None
            log.info("%s: no checkpoint in %s, starting fresh", self.name, store.path)
        else:
            self.monitor = mf.Monitor.from_bytes(checkpoint.state)
            if abs(self.monitor.dt - cfg.dt) > 1e-12 * cfg.dt:
                raise ValueError(
                    f"monitor {self.name!r}: the checkpoint in {store.path} has dt = "
                    f"{self.monitor.dt}, the configuration {cfg.dt}: use another --db"
                )
            self.t0 = checkpoint.t0
            self.last_t = checkpoint.last_t
            self._taken = round((checkpoint.last_t - checkpoint.t0) / cfg.dt) + 1
            self.samples_before = checkpoint.samples - self._taken
            self.resumed_after = {"t": checkpoint.last_t, "samples": checkpoint.samples}
            if self.thresholds is not None and self.monitor.thresholds != (
                self.thresholds["stiffness"],
                self.thresholds["damping"],
            ):
                # The file changed while the service was down: it is what the operator wants.
                log.info(
                    "%s: thresholds from %s, not the checkpoint's %s: %s",
                    self.name,
                    cfg.thresholds,
                    self.monitor.thresholds,
                    self.thresholds,
                )
                self.monitor.set_thresholds(self.thresholds)
            for event in self.monitor.events:
                if event.end is None:
                    row = self._row(event)
                    self.open_events[row["sensor"]] = row
            log.info(
                "%s: resuming after sample %d (t = %r s) from the checkpoint in %s",
                self.name,
                checkpoint.samples,
                checkpoint.last_t,
                store.path,
            )
        self.known = store.known_events(cfg.name)
        self.gaps = store.gaps(cfg.name)

    # -- the Monitor ------------------------------------------------------------------

    def _new_monitor(self) -> Any:
        """The configuration's set, or the paper's until a header names one."""
        stated = configured(self.cfg)
        if stated is None:
            return new_monitor(self.cfg, thresholds=self.thresholds)
        return new_monitor(self.cfg, *stated, thresholds=self.thresholds)

    def _accept(self, measured: tuple[str, ...], floors: int) -> str | None:
        """Whether this monitor takes the set a header names (None), else why not. A
        fresh monitor whose configuration states no set takes the first header's."""
        if (measured, floors) == self._accepted:
            return None  # the header of every MQTT message, every TCP reconnection
        channels = (*measured, *(f"{FLOOR}{i + 1}" for i in range(floors)))
        try:
            # An empty block: the Monitor's own check of the channels (and the floors'
            # count), which takes nothing in.
            empty = np.empty((0, len(channels)))
            self.monitor.update_many(signals=False, **_by_keyword(channels, empty))
        except self.mf.InputError as exc:
            refused = str(exc)
        else:
            self._accepted = (measured, floors)
            return None
        try:
            probe = new_monitor(self.cfg, measured, floors, self.thresholds)
        except ValueError as exc:
            return str(exc)  # no set: the message lists them
        fresh = self.t0 is None and self.resumed_after is None and self._taken == 0
        if fresh and self.cfg.channels is None:
            log.info("%s: the %s sensor set (%s)", self.name, probe.sensor_set, measured)
            self.monitor = probe
            self._tail = np.empty((0, len(channels)))
            self._accepted = (measured, floors)
            return None
        return (
            f"the header names the {probe.sensor_set} set, this monitor runs the "
            f"{self.monitor.sensor_set} set (its checkpoint or `channels`): {refused}"
        )

    def _stamp(self) -> float | None:
        try:
            return os.stat(self.cfg.thresholds).st_mtime_ns if self.cfg.thresholds else None
        except OSError:
            return None

    def reload_thresholds(self) -> bool:
        """Read the thresholds file again if it changed and set them in the Monitor in
        place (``Monitor.set_thresholds``): its state, its clock and an open alarm go on,
        nothing warms up again. Returns whether it did."""
        stamp = self._stamp()
        if stamp is None or stamp == self._thresholds_stamp:
            return False
        self._thresholds_stamp = stamp
        try:
            new = read_thresholds(self.cfg.thresholds)  # type: ignore[arg-type]
        except ValueError as exc:
            log.warning("%s: thresholds not reloaded: %s", self.name, exc)
            self.counts["thresholds refused"] += 1
            return False
        with self.lock:
            try:
                self.monitor.set_thresholds(new)
            except self.mf.ParameterError as exc:
                log.warning("%s: thresholds not reloaded: %s", self.name, exc)
                self.counts["thresholds refused"] += 1
                return False
            self.thresholds = new
        self.counts["thresholds reloaded"] += 1
        log.info("%s: thresholds reloaded from %s: %s", self.name, self.cfg.thresholds, new)
        return True

    # -- blocks -----------------------------------------------------------------------

    def process(self, batches: list[Batch]) -> None:
        """Take in the lines of `batches`: parse, place on the grid, decide, persist."""
        with self.lock:
            # The block's values so far, from the Monitor's sample `_block_start` on (an
            # outage decides them and starts a new block).
            self._block_start = self._taken
            self._values = []
            self._placed = 0
            for batch in batches:
                if self._fast(batch):
                    continue
                for text, where in batch.lines:
                    row = self.parser.parse(text, where)
                    if row is None or isinstance(row, BadLine):
                        continue
                    self._place(row)
            self.last_arrival = time.time()
            if self._values:
                self._decide(self._values, self._block_start)
        done = time.perf_counter()
        for batch in batches:
            self.latencies.append((done - batch.arrived, len(batch.lines)))

    def _fast(self, batch: Batch) -> bool:
        """The common case at full speed: a batch of well-formed value lines that follow
        the last sample without a gap, parsed and placed by numpy at once. Returns False
        (nothing taken) for anything else, which the line-by-line path then handles."""
        columns = self.parser.columns
        if columns is None or self.t0 is None:
            return False
        try:
            flat = np.array(",".join([text for text, _ in batch.lines]).split(","), dtype=float)
        except ValueError:
            return False
        n, width = len(batch.lines), len(columns)
        if flat.size != n * width:
            return False
        table = flat.reshape(n, width)
        clock = table[:, columns[self.parser.clock]]
        if self.parser.clock == "seq":
            clock = clock * self.dt
        next_index = self._block_start + self._placed
        k = np.rint((clock - self.t0) / self.dt)
        if not (k[0] == next_index and np.all(np.diff(k) == 1)):
            return False
        self._values.append(table[:, [columns[c] for c in self.parser.channels]])
        self._placed += n
        self.last_t = float(clock[-1])
        self.passed_resume = True
        return True

    def _place(self, row: Row) -> None:
        if self.t0 is None:
            self.t0 = row.t
        values = self._values
        next_index = self._block_start + self._placed
        k = round((row.t - self.t0) / self.dt)
        if k < next_index:
            if (
                not self.passed_resume
                and self.resumed_after is not None
                and row.t <= self.resumed_after["t"] + 0.5 * self.dt
            ):
                self.counts["replayed samples skipped"] += 1
            else:
                self.parser.reject(
                    "time going backwards", row.where, f"t = {row.t!r}", f"last t = {self.last_t!r}"
                )
            return
        self.passed_resume = True
        gap = k - next_index
        if gap > round(self.cfg.max_gap / self.dt):
            self._outage(row, gap)
            values = self._values
        elif gap:
            values.extend([(math.nan,) * len(row.values)] * gap)
            self._placed += gap
            self.counts["gap samples"] += gap
            log.info(
                "%s: a gap of %d samples before t = %r s, bridged as dropouts",
                self.name,
                gap,
                row.t,
            )
        values.append(row.values)
        self._placed += 1
        self.last_t = row.t

    def _outage(self, row: Row, gap: int) -> None:
        """A gap of `gap` samples before `row`, longer than ``max_gap``: decide what came
        before, close an open alarm at the outage's start, restart the Monitor and its
        clock at `row` (see the module docs)."""
        assert self.t0 is not None
        lag = int(self.monitor.lag)
        # `lag` dropouts push the samples before the outage through to their decisions.
        self._values.extend([(math.nan,) * len(self.parser.channels)] * lag)
        self._placed += lag
        self.counts["gap samples"] += lag
        self._decide(self._values, self._block_start)
        seen = self._block_start + self._placed - lag  # real and bridged samples before it
        t_from = self.t0 + seen * self.dt  # the first sample the monitor did not see
        for open_event in self.open_events.values():
            closed = {**open_event, "end": t_from}
            key = (closed["sensor"], closed["start"])
            known = self.known.get(key)
            if known is None or known[1] is None:  # not closed already (by a run replayed)
                self.known[key] = (closed["kind"], t_from)
                self.store.write_block(self.name, [closed], [])
                if self.hook is not None:
                    self.hook.fire(closed, "close")
                log.warning(
                    "%s: alarm close (at the outage's start, t = %r s): %s",
                    self.name,
                    t_from,
                    closed,
                )
        self.open_events.clear()
        if self.report is not None:
            self.report.flush()
        self.samples_before += self._taken
        self.dropped_before += int(self.monitor.dropped_samples)
        self.monitor.reset(keep_baseline=True)
        self._taken = 0
        self._tail = np.empty((0, len(self.parser.channels)))
        self.t0 = row.t
        self._block_start, self._values, self._placed = 0, [], 0
        missing = gap
        self.store.add_gap(self.name, t_from, row.t, missing)  # once, replayed or not
        self.gaps = self.store.gaps(self.name)
        log.warning(
            "%s: an outage of %.3f s (no sample from t = %r s to t = %r s, %d samples, more "
            "than max_gap = %g s): the samples before it decided, the Monitor restarted "
            "at t = %r s (it warms up again)",
            self.name,
            row.t - t_from,
            t_from,
            row.t,
            missing,
            self.cfg.max_gap,
            row.t,
        )

    def _decide(self, values: list[tuple[float, ...]], first_index: int) -> None:
        channels = self.parser.channels
        width = len(channels)
        block = np.concatenate(
            [np.asarray(v, dtype=float).reshape(-1, width) for v in _runs(values)]
        )
        if channels == CHANNELS:
            # The paper's set, the common path: positional, as fast as before.
            res = self.monitor.update_many(block[:, 0], block[:, 1], block[:, 2])
        else:
            res = self.monitor.update_many(**_by_keyword(channels, block))
        self._taken += len(block)
        assert self.t0 is not None
        t0 = self.t0
        # The inputs of the decided samples: the tail of earlier blocks, then this one
        # (none after a restart, whose first header set the width).
        if self._tail.shape[1] != width:
            self._tail = np.empty((0, width))
        inputs = np.concatenate([self._tail, block])
        inputs_start = first_index - len(self._tail)
        self._tail = inputs[-self.monitor.lag :] if self.monitor.lag else inputs[:0]
        trend: list[tuple[Any, ...]] = []
        # Where each trend channel is in a row of `inputs` (None: the set has none).
        at = [channels.index(c) if c in channels else None for c in TREND_CHANNELS]
        nan_row = (math.nan,) * len(at)
        if len(res):
            index = np.rint(res.t / self.dt).astype(np.int64)
            # The trend's grid is the stream clock's (multiples of the trend interval), so
            # it keeps its phase across a restart at an outage, whose clock starts anew.
            stream_index = np.rint((t0 + res.t) / self.dt).astype(np.int64)
            keep = np.nonzero(stream_index % self.decimation == 0)[0]
            for i in keep:
                j = index[i] - inputs_start
                got = inputs[j] if 0 <= j < len(inputs) else None
                x, v, phi, a_base, a_ground = (
                    nan_row if got is None else [math.nan if k is None else got[k] for k in at]
                )
                row = (
                    self.name,
                    t0 + float(res.t[i]),
                    _finite_or_none(x),
                    _finite_or_none(v),
                    _finite_or_none(phi),
                    _finite_or_none(res.smoothed_residual[i]),
                    _finite_or_none(res.stiffness[i]),
                    _finite_or_none(res.damping[i]),
                    int(res.verdict[i]),
                    _finite_or_none(a_base),
                    _finite_or_none(a_ground),
                )
                trend.append(row)
                self.recent.append(row[1:])
            if self.report is not None and channels == CHANNELS:
                # The report reads x and the measured v (the paper's set; see its docs).
                self.report.observe(t0 + res.t, inputs, index - inputs_start)
        changes = []
        rows = []
        for event in res.events:
            row = self._row(event)
            key = (row["sensor"], row["start"])
            known = self.known.get(key)
            if known is not None and known[1] is not None:
                continue  # closed already (a replay): never reopened
            if known is None:
                changes.append((row, "open"))
                if row["end"] is not None:
                    changes.append((row, "close"))
            elif known[0] != row["kind"]:
                changes.append((row, "revise"))
            if known is not None and row["end"] is not None:
                changes.append((row, "close"))
            self.known[key] = (row["kind"], row["end"])
            rows.append(row)
            if row["end"] is None:
                self.open_events[row["sensor"]] = row
            elif self.open_events.get(row["sensor"], {}).get("start") == row["start"]:
                del self.open_events[row["sensor"]]
        self.counts["samples"] += len(block)
        checkpoint = None
        now = time.monotonic()
        if now - self._last_checkpoint >= self.cfg.checkpoint_every:
            checkpoint = self.checkpoint()
            self._last_checkpoint = now
        self.store.write_block(self.name, rows, trend, checkpoint)
        if self.hook is not None:
            for row, change in changes:
                self.hook.fire(row, change)
        for row, change in changes:
            log.warning("%s: alarm %s: %s", self.name, change, row)

    def _row(self, event: Any) -> dict[str, Any]:
        """An ``events`` row of a Monitor's ``Alarm``, in the stream's clock."""
        d = event.to_dict()
        t0 = self.t0 or 0.0
        return {
            "monitor": self.name,
            # The sensor a sensor fault names (`Alarm.sensor`), None for the others.
            "sensor": getattr(event, "sensor", None),
            "kind": d["kind"],
            "start": t0 + d["start"],
            "raised": t0 + d["raised"],
            "end": None if d["end"] is None else t0 + d["end"],
            "delta_a": _finite_or_none(d["delta_a"]),
            "ci_low": _finite_or_none(d["ci_low"]),
            "ci_high": _finite_or_none(d["ci_high"]),
        }

    def checkpoint(self) -> Checkpoint | None:
        """The Monitor's checkpoint now (None before the first sample): ``t0`` is the
        time of its first sample since its last restart, ``samples`` the service's count."""
        n = self._taken
        if self.t0 is None or self.monitor.samples_seen == 0:
            return None
        return Checkpoint(
            self.t0, self.t0 + (n - 1) * self.dt, self.samples_before + n, self.monitor.to_bytes()
        )

    # -- housekeeping -----------------------------------------------------------------

    def tick(self) -> None:
        """Heartbeat and thresholds check, when due."""
        now = time.monotonic()
        if now - self._last_heartbeat < HEARTBEAT_EVERY:
            return
        self._last_heartbeat = now
        self.reload_thresholds()
        s = self.status()
        self.store.heartbeat(
            self.name, s["samples"], s["last_t"], s["state"], s["bad_lines"], s["dropped"]
        )

    def finish(self) -> None:
        """At the end: the last checkpoint and the report of a quake still running."""
        with self.lock:
            checkpoint = self.checkpoint()
            if self.report is not None:
                self.report.flush()
            self.store.write_block(self.name, [], [], checkpoint)
        if checkpoint is not None:
            log.info(
                "%s: checkpoint after sample %d (t = %r s)",
                self.name,
                checkpoint.samples,
                checkpoint.last_t,
            )

    @property
    def open_event(self) -> dict[str, Any] | None:
        """The open alarm to show first: the isolator's if one is open, else the latest
        raised sensor alarm, None when no alarm is open."""
        if None in self.open_events:
            return self.open_events[None]
        if not self.open_events:
            return None
        return max(self.open_events.values(), key=lambda row: row["raised"])

    def state(self) -> str:
        """``"no data"``, ``"alarm"``, ``"warming up"`` or ``"healthy"``."""
        if self.last_arrival is None or time.time() - self.last_arrival > self.cfg.quiet_after:
            return "no data"
        if self.open_events:
            return "alarm"
        return "healthy"

    def latency_p99(self) -> float | None:
        """The 99th percentile [s] of arrival-to-decision latency over recent samples."""
        if not self.latencies:
            return None
        lat = np.array([a for a, _ in self.latencies])
        weights = np.array([n for _, n in self.latencies], dtype=float)
        order = np.argsort(lat)
        cumulative = np.cumsum(weights[order])
        return float(lat[order][np.searchsorted(cumulative, 0.99 * cumulative[-1])])

    def status(self) -> dict[str, Any]:
        """What ``/healthz`` and the dashboard say about this monitor."""
        with self.lock:
            return self._status()

    def _status(self) -> dict[str, Any]:
        age = None if self.last_arrival is None else time.time() - self.last_arrival
        bad = dict(self.parser.bad)
        return {
            "name": self.name,
            "state": self.state(),
            "alarm": self.open_event,
            "alarms": list(self.open_events.values()),
            "samples": self.samples_before + self._taken,
            "sensor_set": self.monitor.sensor_set,
            "channels": list(self.parser.channels),
            "last_t": self.last_t,
            "last_sample_age": age,
            "resumed_after": self.resumed_after,
            "dropped": self.dropped_before + int(self.monitor.dropped_samples),
            "outages": self.gaps["count"],
            "last_outage": self.gaps["last"],
            "gap_samples": self.counts["gap samples"],
            "replayed_skipped": self.counts["replayed samples skipped"],
            "bad_lines": sum(bad.values()),
            "bad_by_reason": bad,
            "latency_p99": self.latency_p99(),
            "thresholds": dict(zip(("stiffness", "damping"), self.monitor.thresholds)),
            "discarded_events": int(self.monitor.discarded_events),
        }

    def run(self, source: Source, stop: threading.Event) -> None:
        """Read `source` until it ends or `stop` is set."""
        source.start()
        try:
            while not stop.is_set():
                item = source.get(timeout=0.25)
                if item is None:
                    log.info("%s: end of input", self.name)
                    break
                if item is False:
                    self.tick()
                    continue
                batches, lines, ended = [item], len(item.lines), False
                while lines < MAX_BLOCK_LINES:
                    more = source.get(timeout=0)
                    if more is False:
                        break
                    if more is None:
                        ended = True
                        break
                    batches.append(more)
                    lines += len(more.lines)
                self.process(batches)
                self.tick()
                if ended:
                    log.info("%s: end of input", self.name)
                    break
        finally:
            source.stop()
            # A network source may have taken (and acknowledged) more before it stopped:
            # decide it too, so that nothing received is lost.
            source.join(5.0)
            left = source.drain()
            if left:
                self.process(left)
            self.finish()
        for reason, n in sorted(source.events.items()):
            log.info("%s: source %s: %d", self.name, reason, n)


def run_service(cfg: ServiceConfig) -> int:
    """Run every monitor of `cfg` (checked first) until its inputs end or SIGTERM/SIGINT;
    returns the exit code."""
    cfg.check()
    store = Store(cfg.db)
    hook = Hook(cfg.hook) if cfg.hook else None
    reports = Path(cfg.reports) if cfg.reports else Path(cfg.db).resolve().parent / "reports"
    runners = [MonitorRunner(m, store, hook, reports) for m in cfg.monitors]
    stop = threading.Event()
    server = None
    if cfg.http is not None:
        from .http import serve

        server = serve(cfg, runners, store)

    def on_signal(signum: int, _frame: Any) -> None:
        log.info("signal %d: stopping after the current block", signum)
        stop.set()

    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, on_signal)
        signal.signal(signal.SIGINT, on_signal)
    threads = []
    for runner, m in zip(runners, cfg.monitors):
        source = make_source(m.input, client_id=f"mrfault-{m.name}")
        thread = threading.Thread(target=runner.run, args=(source, stop), name=f"monitor {m.name}")
        thread.start()
        threads.append(thread)
    for thread in threads:
        while thread.is_alive():
            thread.join(0.5)
    if server is not None:
        server.shutdown()
    if hook is not None:
        hook.close()
    return 0
