"""Text samples as a data-acquisition program sends them: a header line naming the
channels, then one line of comma-separated values per sample.

The header names a clock column, ``t`` (time stamp [s]) or ``seq`` (sample number, time
``seq * dt``), and the measured channels, ``x``, ``v``, ``phi`` (in any order; the paper's
set). Every bad line is counted by its reason and logged with where it came from (line
number, or byte offset for a stream), never raised: a monitor that runs for years must
not stop for one garbled line. A line whose time is not after the last sample taken in is
a replay (skipped and counted) or, past the point the service resumed after, time going
backwards (logged and counted).
"""

from __future__ import annotations

import logging
import math
from collections import Counter
from dataclasses import dataclass, field

__all__ = ["CHANNELS", "CLOCKS", "BadLine", "LineParser", "Row"]

#: The measured channels a line must carry (the paper's sensor set).
CHANNELS = ("x", "v", "phi")
#: The clock columns, one of which a header must name.
CLOCKS = ("t", "seq")

#: Bad lines of one reason logged one by one, then one in this many.
LOG_FIRST, LOG_EVERY = 20, 1000

log = logging.getLogger("mrfault.service")


@dataclass(frozen=True)
class Row:
    """One parsed sample: its time [s] and channel values, and where it came from."""

    t: float
    x: float
    v: float
    phi: float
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
    """

    dt: float
    source: str
    columns: dict[str, int] | None = None
    clock: str = "t"
    bad: Counter[str] = field(default_factory=Counter)

    def header(self, line: str, where: str) -> bool:
        """Take `line` as the header; returns whether it is a valid one (else counted)."""
        names = [c.strip().split(" ")[0].lower() for c in line.split(",")]
        clock = next((c for c in CLOCKS if c in names), None)
        missing = [c for c in CHANNELS if c not in names]
        if clock is None or missing or len(set(names)) != len(names):
            what = f"no clock column ({'/'.join(CLOCKS)})" if clock is None else ""
            if missing:
                what = f"missing channels {missing}"
            if len(set(names)) != len(names):
                what = "duplicate columns"
            self.reject("bad header", where, line, what)
            return False
        self.columns = {n: i for i, n in enumerate(names)}
        self.clock = clock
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
            x = float(fields[cols["x"]])
            v = float(fields[cols["v"]])
            phi = float(fields[cols["phi"]])
        except ValueError:
            return self.reject("non-numeric value", where, line)
        if not math.isfinite(clock):
            return self.reject("non-finite time", where, line)
        t = clock * self.dt if self.clock == "seq" else clock
        # A non-finite channel value is a sensor dropout: the Monitor bridges it.
        return Row(t, x, v, phi, where)


#: Column names a header may start with (a value line never does).
_NAMES = frozenset((*CLOCKS, *CHANNELS))


def _is_header(first: str) -> bool:
    return first.strip().split(" ")[0].lower() in _NAMES
