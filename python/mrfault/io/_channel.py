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

    def __post_init__(self) -> None:
        from .._errors import InputError, ParameterError

        data = _np.asarray(self.data, dtype=float)
        if data.ndim != 1 or data.size == 0:
            raise InputError(
                f"`data` of a Channel must be a non-empty 1-D array, got shape {data.shape}",
                "data",
                "not a non-empty 1-D array",
            )
        object.__setattr__(self, "data", data)
        if not (isinstance(self.dt, (int, float)) and _np.isfinite(self.dt) and self.dt > 0):
            raise ParameterError(
                f"`dt` = {self.dt!r} is out of range: must be finite and > 0",
                "dt",
                float(self.dt) if isinstance(self.dt, (int, float)) else float("nan"),
                "finite and > 0",
            )
        if self.quantity is not None and self.quantity not in QUANTITIES:
            raise InputError(
                f"`quantity` = {self.quantity!r} is not one of {', '.join(QUANTITIES)} or None",
                "quantity",
                f"unknown quantity {self.quantity!r}",
            )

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
