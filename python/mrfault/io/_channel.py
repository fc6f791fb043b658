"""One recorded channel, as the readers of instrumented-building files return it."""

from __future__ import annotations

import os as _os
from dataclasses import dataclass as _dataclass
from typing import Optional as _Optional

import numpy as _np

__all__ = ["Channel", "QUANTITIES"]

#: The physical quantities a channel can carry, in SI: m/s^2, m/s, m and N.
QUANTITIES = ("acceleration", "velocity", "displacement", "force")


@_dataclass(frozen=True)
class Channel:
    """One uniformly sampled channel of a recording, converted to SI.

    Parameters
    ----------
    data : numpy.ndarray
        The samples, in SI units of `quantity` (m/s^2, m/s, m or N); counts when
        `quantity` is None (a format that does not say what it measured).
    dt : float
        Sampling interval [s], > 0.
    quantity : str or None
        One of :data:`QUANTITIES`, or None when the file does not say.
    start : float or None
        Time of the first sample, seconds since 1970-01-01 UTC, when the file gives it.
    name : str
        Station and channel as the file names them (for messages and plots).
    source : str
        The file it was read from.
    """

    data: _np.ndarray
    dt: float
    quantity: _Optional[str]
    start: _Optional[float] = None
    name: str = ""
    source: str = ""

    @property
    def duration(self) -> float:
        """``len(data) * dt`` [s]."""
        return len(self.data) * self.dt

    def __repr__(self) -> str:
        where = _os.path.basename(self.source) if self.source else "?"
        return (
            f"Channel({self.name or where!r}, {self.quantity or 'counts'}, "
            f"{len(self.data)} samples at dt={self.dt:g} s, start={self.start})"
        )
