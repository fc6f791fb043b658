"""CSMIP/COSMOS V2 files: the processed channels of the CESMD, one channel per file.

Written from the COSMOS Strong Motion Data Format (COSMOS Strong Motion Programs Board,
version 1.20, 2001), whose V2 files hold the processed ("corrected") acceleration, and
usually after it the velocity and displacement integrated from it. A file is a sequence
of blocks, each introduced by a line that says how long it is:

1. the **text header**: its first line names the data type (``Corrected acceleration``)
   and how many text lines it has (``... with 13 text lines``); the other lines describe
   the event, the station and the processing for people;
2. the **integer header**: ``100 Integer-header values follow on 10 lines, Format=
   (10I8)``, then those lines; ``-999`` (or the value of ``Ih(2)``) marks an unknown;
3. the **real header**: ``100 Real-header values follow on 17 lines, Format= (6F13.6)``,
   then those lines (null value ``-999.0``);
4. **comments**: ``1 Comment line(s) follow, each starting with a "|":``;
5. per quantity, a **data section**: ``4000 acceleration pts, approx 20 secs,
   units=cm/sec2 (04), Format=(8F10.5)``, its values in that Fortran format (fixed-width
   fields, so a negative value may touch the one before), and ``End-of-data for ...``.

What is read from the headers: the sampling interval ``Rh(62)``, in **milliseconds**
(checked against the series length ``Rh(63)``, ``npts * dt`` in seconds, and the data
line's "approx ... secs"), the start time from ``Ih(40)`` (year), ``Ih(42)`` (month),
``Ih(43)`` (day), ``Ih(44)`` (hour), ``Ih(45)`` (minute) and ``Rh(30)`` (seconds, UTC),
and the station and channel from the text header's fifth line. The data line's
``units=`` text gives the unit, converted to SI.

Those positions were checked against the format's published description (the COSMOS
tables of the integer and real headers, also served by the CESMD as COSMOS_Tables.pdf):
in the real header's record parameters, ``Rh(30)`` is the record start time's seconds
(UTC) and ``Rh(34)`` the original (raw) sampling interval in seconds; in its time-history
parameters, ``Rh(62)`` is the sampling interval in milliseconds and ``Rh(63)`` the length
of the series, defined as the number of points times the interval, in seconds. The
USGS's gmprocess implements the table the same way in its COSMOS reader (which divides
``Rh(62)`` by 1000) and its writer (which stores the interval times 1000 there, the
length in ``Rh(63)`` and the seconds in ``Rh(30)``). An earlier version of this
reader took ``Rh(62)`` as seconds, which would have read a CESMD file at 1000 times its
sampling interval (refused by the "approx secs" check, not misread).
"""

from __future__ import annotations

import calendar as _calendar
import math as _math
import os as _os
import re as _re
from typing import Optional as _Optional

import numpy as _np

from .._errors import InputError
from ._channel import Channel

__all__ = ["read_cosmos", "COSMOS_UNITS"]

#: The units of a V2 data section (its ``units=`` text, lower case, spaces removed) and the
#: factor to SI. The processed files of the CESMD give cm/sec2, cm/sec and cm; g for
#: acceleration occurs in other networks' files.
COSMOS_UNITS = {
    "acceleration": {
        "cm/sec2": 1e-2,
        "cm/sec/sec": 1e-2,
        "cm/s2": 1e-2,
        "cm/s/s": 1e-2,
        "gal": 1e-2,
        "m/sec2": 1.0,
        "m/s2": 1.0,
        "g": 9.80665,
    },
    "velocity": {"cm/sec": 1e-2, "cm/s": 1e-2, "m/sec": 1.0, "m/s": 1.0},
    "displacement": {"cm": 1e-2, "m": 1.0, "mm": 1e-3},
}

#: How far the data line's "approx N secs" may differ from ``npts * Rh(62)`` [s]: the
#: format rounds the duration to whole seconds.
APPROX_DURATION_SLACK = 1.0

#: Indices (1-based, as the format numbers them) of the header values read: ``Rh(62)``
#: the sampling interval [ms], ``Rh(63)`` the series length ``npts * dt`` [s], ``Rh(30)``
#: the start time's seconds.
RH_DT, RH_LENGTH, RH_SECOND = 62, 63, 30

#: ``Rh(62)`` is in milliseconds: the factor to seconds.
RH_DT_TO_SECONDS = 1e-3
IH_YEAR, IH_MONTH, IH_DAY, IH_HOUR, IH_MINUTE = 40, 42, 43, 44, 45

_TEXT_LINES_RE = _re.compile(r"with\s+(\d+)\s+text\s+lines", _re.IGNORECASE)
_BLOCK_RE = _re.compile(
    r"^\s*(\d+)\s+(Integer|Real)-header\s+values\s+follow\s+on\s+(\d+)\s+lines"
    r"(?:.*?Format\s*=\s*\(([^)]*)\))?",
    _re.IGNORECASE,
)
_COMMENT_RE = _re.compile(r"^\s*(\d+)\s+Comment\s+line", _re.IGNORECASE)
_DATA_RE = _re.compile(
    r"^\s*(\d+)\s+(acceleration|velocity|displacement)\s+pts"
    r"(?:.*?approx\s+([\d.]+)\s*secs?)?"
    r"(?:.*?units\s*=\s*([^,(]*?)\s*(?:\((\d+)\))?\s*,)?"
    r"(?:.*?Format\s*=\s*\(([^)]*)\))?",
    _re.IGNORECASE,
)
_FORTRAN_RE = _re.compile(r"(?:\d+\s*[pP]\s*,?\s*)?(\d*)\s*[IFEGD]\s*(\d+)", _re.IGNORECASE)


def _fail(path: str, line: int, field: str, problem: str) -> InputError:
    return InputError(f"{path}:{line}: {field}: {problem}", path, f"{field}: {problem}")


def _layout(fmt: _Optional[str]) -> _Optional[tuple[int, int]]:
    """``'8F10.5'`` -> ``(8, 10)``: values per line and field width; None if absent."""
    if not fmt:
        return None
    match = _FORTRAN_RE.search(fmt)
    if not match:
        return None
    per_line = int(match.group(1)) if match.group(1) else 1
    return per_line, int(match.group(2))


def _values(
    lines: list[str],
    first: int,
    count: int,
    layout: _Optional[tuple[int, int]],
    path: str,
    field: str,
    integer: bool = False,
) -> tuple[list[float], int]:
    """``count`` numbers from ``lines[first:]`` in fixed-width fields (whitespace-split if
    no format is given); returns them and the index of the line after them."""
    out: list[float] = []
    i = first
    while len(out) < count:
        if i >= len(lines):
            raise _fail(
                path,
                len(lines),
                field,
                f"the file ends after {len(out)} of the {count} values it announced",
            )
        text = lines[i].rstrip("\r\n")
        if layout is None:
            tokens = text.split()
        else:
            width = layout[1]
            tokens = [text[k : k + width] for k in range(0, len(text), width)]
            tokens = [tok for tok in tokens if tok.strip()]
        for tok in tokens:
            try:
                value = float(tok.replace("D", "E").replace("d", "e"))
            except ValueError:
                raise _fail(path, i + 1, field, f"{tok.strip()!r} is not a number") from None
            if integer and value != int(value):
                raise _fail(path, i + 1, field, f"{tok.strip()!r} is not an integer")
            out.append(value)
        i += 1
    if len(out) > count:
        raise _fail(path, i, field, f"holds {len(out)} values, announced {count}")
    return out, i


def _known(value: float) -> bool:
    return _math.isfinite(value) and value != -999.0


def read_cosmos(path, quantity: str = "acceleration", *, dt: _Optional[float] = None) -> Channel:
    """Read one channel of a CSMIP/COSMOS V2 file (the CESMD's processed records).

    Parameters
    ----------
    path : str or os.PathLike
        The V2 file (one channel; its acceleration, velocity and displacement sections).
    quantity : {'acceleration', 'velocity', 'displacement'}
        Which data section to read.
    dt : float, optional
        The sampling interval [s], if the real header lacks it (``Rh(62)`` null); when
        both are given they must agree to 1e-6 of `dt`.

    Returns
    -------
    Channel
        The samples in SI (m/s^2, m/s or m), ``dt``, the start time (UTC, if the integer
        and real headers give it), ``name`` (the text header's station line) and
        ``source``.

    Raises
    ------
    InputError
        Naming the file, the line and the field: a header block that is missing or
        malformed, a value that is not a number, fewer values than announced, a unit not
        in :data:`COSMOS_UNITS`, no section of `quantity`, or a sampling interval that is
        missing, not positive or inconsistent with the duration the data line states.
    OSError
        If the file cannot be read.
    """
    label = _os.fspath(path)
    if quantity not in COSMOS_UNITS:
        raise InputError(
            f"quantity must be one of {', '.join(COSMOS_UNITS)}, got {quantity!r}",
            "quantity",
            f"unknown quantity {quantity!r}",
        )
    with open(path, "rb") as handle:
        raw = handle.read()
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        text = raw.decode("latin-1")
    lines = text.splitlines()
    if not lines:
        raise _fail(label, 1, "text header", "the file is empty")
    match = _TEXT_LINES_RE.search(lines[0])
    if not match:
        raise _fail(
            label,
            1,
            "text header",
            "the first line does not say how many text lines follow ('... with 13 text "
            "lines'): not a COSMOS file",
        )
    n_text = int(match.group(1))
    if n_text < 1 or n_text > len(lines):
        raise _fail(label, 1, "text header", f"announces {n_text} text lines")
    name = lines[4].strip() if n_text >= 5 else ""

    headers: dict[str, list[float]] = {}
    i = n_text
    for kind in ("integer", "real"):
        if i >= len(lines):
            raise _fail(label, i, f"{kind} header", "missing: the file ends")
        block = _BLOCK_RE.match(lines[i])
        if not block or block.group(2).lower() != kind:
            raise _fail(
                label,
                i + 1,
                f"{kind} header",
                f"expected '<n> {kind.capitalize()}-header values follow on <k> lines, "
                f"Format= (...)', got {lines[i].strip()!r}",
            )
        count = int(block.group(1))
        values, i = _values(
            lines,
            i + 1,
            count,
            _layout(block.group(4)),
            label,
            f"{kind} header",
            integer=kind == "integer",
        )
        headers[kind] = values
    ih, rh = headers["integer"], headers["real"]
    if i < len(lines) and (comments := _COMMENT_RE.match(lines[i])):
        i += 1 + int(comments.group(1))

    # The data sections: skip to the one asked for.
    section = None
    while i < len(lines):
        found = _DATA_RE.match(lines[i])
        if found:
            npts = int(found.group(1))
            layout = _layout(found.group(6))
            if found.group(2).lower() == quantity:
                section = (i, found, npts, layout)
                break
            _, i = _values(lines, i + 1, npts, layout, label, f"{found.group(2)} data")
            continue
        i += 1
    if section is None:
        raise _fail(label, len(lines), f"{quantity} data", "no such data section in the file")
    line_no, found, npts, layout = section
    field = f"{quantity} data"
    unit_text = (found.group(4) or "").strip()
    if not unit_text:
        raise _fail(label, line_no + 1, "units", "the data line gives no 'units='")
    key = unit_text.replace(" ", "").lower()
    if key not in COSMOS_UNITS[quantity]:
        raise _fail(
            label,
            line_no + 1,
            "units",
            f"unsupported {quantity} unit {unit_text!r}; known: "
            f"{', '.join(COSMOS_UNITS[quantity])}",
        )
    data, _ = _values(lines, line_no + 1, npts, layout, label, field)

    step = (
        rh[RH_DT - 1] * RH_DT_TO_SECONDS
        if len(rh) >= RH_DT and _known(rh[RH_DT - 1])
        else None
    )
    if dt is not None:
        if not (_math.isfinite(dt) and dt > 0):
            raise InputError(f"dt must be finite and > 0, got {dt!r}", "dt", "not > 0")
        if step is not None and abs(step - dt) > 1e-6 * dt:
            raise _fail(
                label,
                n_text + 1,
                f"real header Rh({RH_DT})",
                f"the sampling interval {step * 1e3:g} ms differs from dt={dt:g} s",
            )
        step = dt
    if step is None:
        raise _fail(
            label,
            n_text + 1,
            f"real header Rh({RH_DT})",
            "the sampling interval is missing (null): pass dt=",
        )
    if not step > 0:
        raise _fail(
            label, n_text + 1, f"real header Rh({RH_DT})", f"sampling interval {step * 1e3:g} ms"
        )
    length = rh[RH_LENGTH - 1] if len(rh) >= RH_LENGTH else -999.0
    if _known(length) and dt is None and abs(length - npts * step) > step:
        raise _fail(
            label,
            n_text + 1,
            f"real header Rh({RH_LENGTH})",
            f"the series length {length:g} s is not {npts} points x Rh({RH_DT}) = "
            f"{step * 1e3:g} ms ({npts * step:g} s)",
        )
    approx = found.group(3)
    if approx is not None and abs(float(approx) - npts * step) > APPROX_DURATION_SLACK + step:
        raise _fail(
            label,
            line_no + 1,
            "approx secs",
            f"{npts} points at {step:g} s last {npts * step:.3f} s, the data line says "
            f"approx {approx} s: the sampling interval Rh({RH_DT}) is wrong",
        )

    start = None
    idx = (IH_YEAR, IH_MONTH, IH_DAY, IH_HOUR, IH_MINUTE)
    if len(ih) >= max(idx) and len(rh) >= RH_SECOND:
        parts = [ih[k - 1] for k in idx]
        second = rh[RH_SECOND - 1]
        if all(_known(p) for p in parts) and _known(second):
            year, month, day, hour, minute = (int(p) for p in parts)
            start = _calendar.timegm((year, month, day, hour, minute, 0)) + second

    values = _np.asarray(data, dtype=float) * COSMOS_UNITS[quantity][key]
    return Channel(values, float(step), quantity, start, name, label)
