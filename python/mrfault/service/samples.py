"""Text samples as a data-acquisition program sends them: a header line naming the
channels, then one line of comma-separated values per sample.

The header names a clock column, ``t`` (time stamp [s]) or ``seq`` (sample number, time
``seq * dt``), and the measured channels of one sensor set, in any order (docs/sensors.md):
``x, v, phi`` (the paper's), ``x, phi`` (lab), ``x, a_base, a_ground`` (building) or
``a_base, a_ground`` (accelerometers), the last two with the floors' accelerometers
``a_floor1, a_floor2, ...`` (storey 1 first) if the monitor has them. Which combinations
are sets is the core's table (``SensorSet::takes``); the monitor that reads the lines
says whether it takes the set a header names (``LineParser.accept``).

Every bad line is counted by its reason and logged with where it came from (line
number, or byte offset for a stream), never raised: a monitor that runs for years must
not stop for one garbled line. A line whose time is not after the last sample taken in is
a replay (skipped and counted) or, past the point the service resumed after, time going
backwards (logged and counted).
"""

from __future__ import annotations

import logging
import math
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field

__all__ = ["CHANNELS", "CLOCKS", "FLOOR", "MEASURED", "BadLine", "LineParser", "Row"]

#: The paper's sensor set, the default.
CHANNELS = ("x", "v", "phi")
#: Every measured channel but the floors, in the order a row carries them (the keywords
#: of ``Monitor.update``).
MEASURED = ("x", "v", "phi", "a_base", "a_ground")
#: A floor accelerometer's column: ``a_floor1`` for storey 1, and so on.
FLOOR = "a_floor"
#: The clock columns, one of which a header must name.
CLOCKS = ("t", "seq")

#: Bad lines of one reason logged one by one, then one in this many.
LOG_FIRST, LOG_EVERY = 20, 1000

log = logging.getLogger("mrfault.service")


@dataclass(frozen=True)
class Row:
    """One parsed sample: its time [s], the values of the header's channels in the
    parser's ``channels`` order, and where it came from."""

    t: float
    values: tuple[float, ...]
    where: str


@dataclass(frozen=True)
class BadLine:
    """A line that is not a sample: why, and where."""

    reason: str
    where: str
    text: str


@dataclass
class LineParser:
    """Turns lines into :class:`Row` s once a header has named the columns.

    Parameters
    ----------
    dt : float
        Sampling step [s], for ``seq`` clocks.
    source : str
        Name of the source, for the log.
    accept : callable, optional
        ``accept(channels, floors)`` with a header's measured channels (names of
        :data:`MEASURED`, in that order) and its count of floor columns: None if the
        monitor takes that set, else why not (the header is then refused with it). The
        default takes the paper's set only.
    """

    dt: float
    source: str
    accept: Callable[[tuple[str, ...], int], str | None] | None = None
    columns: dict[str, int] | None = None
    clock: str = "t"
    #: The header's measured channels in row order: ``MEASURED`` ones, then the floors.
    channels: tuple[str, ...] = CHANNELS
    bad: Counter[str] = field(default_factory=Counter)

    def header(self, line: str, where: str) -> bool:
        """Take `line` as the header; returns whether it is a valid one (else counted)."""
        names = [c.strip().split(" ")[0].lower() for c in line.split(",")]
        clock = next((c for c in CLOCKS if c in names), None)
        measured = tuple(c for c in MEASURED if c in names)
        floors = _floor_columns(names)
        unknown = [n for n in names if n not in (*CLOCKS, *MEASURED) and n not in floors]
        what = ""
        if clock is None:
            what = f"no clock column ({'/'.join(CLOCKS)})"
        elif len(set(names)) != len(names):
            what = "duplicate columns"
        elif unknown:
            what = f"unknown columns {unknown} (floors are {FLOOR}1, {FLOOR}2, ... in turn)"
        else:
            accept = self.accept or _paper_only
            what = accept(measured, len(floors)) or ""
        if what:
            self.reject("bad header", where, line, what)
            return False
        self.columns = {n: i for i, n in enumerate(names)}
        self.clock = clock
        self.channels = (*measured, *floors)
        return True

    def reject(self, reason: str, where: str, text: str, detail: str = "") -> BadLine:
        """Count and log one bad line."""
        self.bad[reason] += 1
        n = self.bad[reason]
        # Every one is counted; the log gets the first ones and then every 1000th, so
        # that a source sending garbage for hours does not fill the disk.
        if n <= LOG_FIRST or n % LOG_EVERY == 0:
            log.warning(
                "%s %s: %s%s (%d so far): %.80r",
                self.source,
                where,
                reason,
                f" ({detail})" if detail else "",
                n,
                text,
            )
        return BadLine(reason, where, text)

    def parse(self, line: str, where: str) -> Row | BadLine | None:
        """The sample of one line; None for a blank or comment line or a header."""
        line = line.strip()
        if not line or line.startswith("#"):
            return None
        fields = line.split(",")
        if self.columns is None or _is_header(fields[0]):
            # The first line, or a new header (a source that reconnected says it again).
            self.header(line, where)
            return None
        cols = self.columns
        if len(fields) != len(cols):
            return self.reject(
                "malformed line", where, line, f"{len(fields)} fields, the header has {len(cols)}"
            )
        try:
            clock = float(fields[cols[self.clock]])
            values = tuple(float(fields[cols[c]]) for c in self.channels)
        except ValueError:
            return self.reject("non-numeric value", where, line)
        if not math.isfinite(clock):
            return self.reject("non-finite time", where, line)
        t = clock * self.dt if self.clock == "seq" else clock
        # A non-finite channel value is a sensor dropout: the Monitor bridges it.
        return Row(t, values, where)


def _floor_columns(names: list[str]) -> tuple[str, ...]:
    """The header's floor columns, ``a_floor1 .. a_floorN`` in storey order (a name of
    another form, or a storey skipped, is left out and so refused as unknown)."""
    floors = []
    while f"{FLOOR}{len(floors) + 1}" in names:
        floors.append(f"{FLOOR}{len(floors) + 1}")
    return tuple(floors)


def _paper_only(channels: tuple[str, ...], floors: int) -> str | None:
    if channels == CHANNELS and not floors:
        return None
    return f"the monitor takes the paper's set {', '.join(CHANNELS)}"


def _is_header(first: str) -> bool:
    """Whether a line's first field is a column name (a value line's never is)."""
    name = first.strip().split(" ")[0].lower()
    return name in (*CLOCKS, *MEASURED) or name.startswith(FLOOR)
