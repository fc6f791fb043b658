"""Reading and writing the text files mrfault works with: measurements and records.

Two kinds of comma-separated (or, for records, any-separated) text files:

- **measurement files**, :func:`read_measurements`: a header row naming the columns ``t``,
  ``x``, ``v`` and ``phi`` (in any order, among others) and one row per sample; what
  ``mrfault detect`` reads and ``mrfault simulate`` writes (:func:`write_csv`);
- **record files**, :func:`read_record_csv`: two columns, time and ground acceleration,
  with an optional header; what :func:`mrfault.records.read_csv` reads.

Units in the header
    A header cell is a name and, optionally, a unit in brackets: ``t [s]``, ``x (mm)``,
    ``phi [kN]``. The name is matched case-insensitively by its leading word, so
    ``Phi (N)`` names ``phi``. The values are converted to SI by the factor of the unit
    (:data:`UNITS`: ``s, ms`` for time; ``m, cm, mm`` for displacement; ``m/s, cm/s, mm/s``
    for velocity; ``N, kN`` for force; ``m/s^2, cm/s^2, g`` for acceleration; ``-`` for a
    dimensionless column). A cell without a unit is SI. A unit that is not listed for the
    column's quantity is refused with an :class:`mrfault.InputError` naming it.

The time column
    Samples must be uniformly spaced, as the detector's spline assumes. Real time stamps
    carry jitter, and float32 columns carry rounding of up to ``t * 2**-24``, so a stamp may
    stray from the fitted grid ``t0 + k dt`` by up to :data:`TIME_RTOL` of ``dt``. Beyond
    that the file is refused with the line of the first bad sample: at a dropped or repeated
    sample, the line after the gap. Within the tolerance, stamps that also pass the core's
    own check (1e-3 dt) are returned as read; others are replaced by the fitted grid.

Instrumented-building and laboratory files
    :func:`read_cosmos` (CSMIP/COSMOS V2, the CESMD's processed channels, one per file),
    :func:`read_seismo` (K-NET/KiK-net ASCII, MiniSEED, SAC, through ObsPy: the extra
    ``seismo``) each return a :class:`Channel` in SI; :func:`read_channels` maps files to
    a sensor set (``x``, ``a_base``, ``a_ground``, ``a_floors``, ...) on one time grid,
    which ``mrfault.detect(**channels)`` takes (docs/calibration-and-files.md).

Every problem with a file raises :class:`mrfault.InputError` whose message reads
``"<file>:<line>: <what is wrong>"`` and whose ``.name`` is the file.
"""

from __future__ import annotations

import csv as _csv
import math as _math
import os as _os
import re as _re
import sys as _sys
from collections.abc import Iterable as _Iterable
from collections.abc import Sequence as _Sequence
from typing import Any as _Any
from typing import Union as _Union

import numpy as _np

from .._errors import InputError

__all__ = [
    "Channel",
    "Channels",
    "read_channel",
    "read_channels",
    "read_cosmos",
    "read_seismo",
    "CORE_TIME_RTOL",
    "G_STANDARD",
    "MEASURED_COLUMNS",
    "SENSOR_COLUMNS",
    "TIME_RTOL",
    "UNITS",
    "read_measurements",
    "read_record_csv",
    "uniform_grid",
    "unit_factor",
    "write_csv",
]

PathLike = _Union[str, "_os.PathLike[str]"]

#: Standard acceleration of gravity [m/s^2] (CGPM 1901, exact by definition); PEER records
#: and ``[g]`` columns are in units of this g.
G_STANDARD = 9.80665

#: Allowed deviation of a time stamp from the fitted uniform grid ``t0 + k dt``, as a
#: fraction of dt. Where it comes from: the detector differentiates ``w_hat`` through a
#: spline on the assumed grid, so a stamp off by ``delta`` is read as a jump of about
#: ``(delta/dt) |w_hat'|`` in the slope, i.e. ``(delta/dt) K |w_hat'|`` in the residual; at
#: 1 % of dt that is 1/20 of the signature of the paper's fault (``|dA| = 0.2``,
#: ``r ~ K |dA| |w_hat'|``). It accepts float32 time columns (rounding ``t * 2**-24``) up
#: to ``t = 0.01 * 2**24 dt`` (168 s at 1 kHz, 28 min at 100 Hz) and any sampling jitter
#: below 1 % of the period, and still catches a dropped, repeated or shifted sample, which
#: moves stamps by a whole step.
TIME_RTOL = 1e-2

#: The core's own tolerance on a time grid (``TIME_GRID_TOLERANCE`` in
#: ``crates/mrfault-core/src/detect.rs``): ``mrfault.detect`` refuses stamps further than
#: this fraction of dt from the grid. Stamps within it are passed on as read.
CORE_TIME_RTOL = 1e-3

#: Columns a measurement file must have (``mrfault detect``'s input).
MEASURED_COLUMNS: tuple[str, ...] = ("t", "x", "v", "phi")

#: Units accepted in a header, per quantity: unit (as written, lower case, spaces removed)
#: -> factor to SI.
UNITS: dict[str, dict[str, float]] = {
    "time": {"s": 1.0, "sec": 1.0, "ms": 1e-3},
    "length": {"m": 1.0, "cm": 1e-2, "mm": 1e-3},
    "velocity": {"m/s": 1.0, "cm/s": 1e-2, "mm/s": 1e-3},
    "force": {"n": 1.0, "kn": 1e3},
    "acceleration": {
        "m/s^2": 1.0,
        "m/s2": 1.0,
        "m/s**2": 1.0,
        "ms^-2": 1.0,
        "ms-2": 1.0,
        "m/s/s": 1.0,
        "m/sec2": 1.0,
        "m/sec^2": 1.0,
        "cm/s^2": 1e-2,
        "cm/s2": 1e-2,
        "cm/s/s": 1e-2,
        "gal": 1e-2,
        "g": G_STANDARD,
    },
    "dimensionless": {"-": 1.0, "1": 1.0},
}

#: The quantity of each column mrfault reads by name.
_QUANTITY = {
    "t": "time",
    "x": "length",
    "v": "velocity",
    "phi": "force",
    "a_base": "acceleration",
    "a_ground": "acceleration",
    "delta_a": "dimensionless",
}

#: The columns of any sensor set (docs/sensors.md) a measurement file may hold besides
#: ``t``; floors as ``a_floor_1``, ``a_floor_2``, ... (storey 1 first), returned stacked
#: as ``a_floors`` of shape ``(n, storeys)``.
SENSOR_COLUMNS: tuple[str, ...] = ("x", "v", "phi", "a_base", "a_ground", "a_floors")

_FLOOR_RE = _re.compile(r"a_floor_([1-9][0-9]*)")

#: Per quantity, how its units are spelled in messages (the keys of UNITS, as written).
_SPELLED = {
    "time": "s, ms",
    "length": "m, cm, mm",
    "velocity": "m/s, cm/s, mm/s",
    "force": "N, kN",
    "acceleration": "m/s^2, cm/s^2, g",
    "dimensionless": "-",
}

# "phi [kN]", "Phi (N)", "t[s]", "note": the leading name and the text in the last brackets.
_NAME_RE = _re.compile(r"\s*([A-Za-z_][A-Za-z0-9_]*)")
_UNIT_RE = _re.compile(r"[\(\[]\s*([^\)\]]*?)\s*[\)\]]")


def unit_factor(quantity: str, unit: str | None, where: str = "", column: str = "") -> float:
    """The factor that converts ``unit`` of ``quantity`` to SI (``unit_factor("length",
    "mm") == 1e-3``); ``None`` or ``""`` (no unit) is SI.

    Parameters
    ----------
    quantity : str
        A key of :data:`UNITS` (``"time"``, ``"length"``, ``"velocity"``, ...).
    unit : str or None
        The unit as written in a header.
    where : str, default ""
        ``"file:line"`` for the message.
    column : str, default ""
        The column's name, for the message.

    Returns
    -------
    float
        The factor to SI.

    Raises
    ------
    InputError
        Naming the unit if it is not one of ``UNITS`` for ``quantity``.
    """
    if unit is None or not unit.strip():
        return 1.0
    table = UNITS[quantity]
    key = unit.replace(" ", "").lower()
    if key in table:
        return table[key]
    prefix = f"{where}: " if where else ""
    of = f" in column {column!r}" if column else ""
    raise InputError(
        f"{prefix}unsupported {quantity} unit {unit!r}{of}; use one of {_SPELLED[quantity]} "
        "(or no unit for SI)",
        where.rsplit(":", 1)[0] if where else None,
        f"unsupported {quantity} unit {unit!r}",
    )


def _split_cell(cell: str) -> tuple[str, str | None]:
    """``'phi [kN]'`` -> ``('phi', 'kN')``; ``'note'`` -> ``('note', None)``."""
    match = _NAME_RE.match(cell)
    name = match.group(1).lower() if match else cell.strip().lower()
    units = _UNIT_RE.findall(cell)
    return name, (units[-1] if units else None)


def _is_number(text: str) -> bool:
    """Whether ``text`` is a number as the readers take it (Fortran ``D`` exponents too)."""
    try:
        _to_float(text)
    except ValueError:
        return False
    return True


def _to_float(token: str) -> float:
    """One float, Fortran style accepted (``.9984852E-03``, ``1.0D-03``)."""
    return float(token.replace("D", "E").replace("d", "e"))


def _fail(label: str, line: int | None, problem: str) -> InputError:
    where = f"{label}:{line}" if line is not None else label
    return InputError(f"{where}: {problem}", label, problem)


# --------------------------------------------------------------------------------------
# Text and lines
# --------------------------------------------------------------------------------------


def _label(source: _Any) -> str:
    return "<stdin>" if source == "-" else _os.fspath(source)


def _read_text(source: _Any) -> str:
    """The text of a file (UTF-8, falling back to Latin-1) or of stdin for ``'-'``."""
    if source == "-":
        return _sys.stdin.read().removeprefix("\ufeff")
    with open(source, "rb") as handle:
        data = handle.read()
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        text = data.decode("latin-1")  # never fails: old 8-bit files
    return text.removeprefix("\ufeff")  # a BOM from spreadsheets


def _content_lines(text: str) -> list[tuple[int, str]]:
    """``(line number, line)`` of the lines that are not blank and not ``#`` comments."""
    return [
        (number, line)
        for number, line in enumerate(text.splitlines(), start=1)
        if line.strip() and not line.lstrip().startswith("#")
    ]


# --------------------------------------------------------------------------------------
# The time grid
# --------------------------------------------------------------------------------------


def uniform_grid(
    t: _Any, lines: _Sequence[int] | None = None, label: str = "t", rtol: float = TIME_RTOL
) -> tuple[_np.ndarray, float]:
    """Check that the stamps ``t`` are uniform to ``rtol`` of the step; return ``(t, dt)``.

    ``dt`` is the step of the fitted grid ``t0 + k dt``, ``dt = (t[-1] - t[0]) / (n - 1)``
    (as the core fits it). The returned ``t`` is the input when every stamp is within
    :data:`CORE_TIME_RTOL` of that grid (the core takes it as is), else the grid itself.

    Checks, in order, naming ``lines[k]`` (the file line of sample ``k``; ``k`` itself if
    ``lines`` is None): the time increases; every step is within ``2 rtol dt`` of the median
    step (two stamps each within ``rtol`` of the grid differ by at most that), which finds a
    dropped or repeated sample at the line after it; every stamp is within ``rtol dt`` of
    the fitted grid, which finds a slow drift that no single step shows.

    Parameters
    ----------
    t : array_like
        The time stamps [s].
    lines : sequence of int, optional
        The file line of each stamp, for messages (the sample index if omitted).
    label : str, default "t"
        What the messages name (a file name).
    rtol : float, default TIME_RTOL
        Tolerance, relative to the step.

    Returns
    -------
    (numpy.ndarray, float)
        The stamps (the input, or the fitted grid) and the step ``dt`` [s].

    Raises
    ------
    InputError
        ``"<label>:<line>: ..."`` on the first failure.
    """
    t = _np.asarray(t, dtype=_np.float64)
    n = t.size
    where = (lambda k: int(lines[k])) if lines is not None else (lambda k: int(k))
    hint = "; resample the record onto a uniform time grid (e.g. with numpy.interp)"
    if n < 2:
        raise _fail(label, None, f"need at least 2 samples to know the time step, found {n}")
    steps = _np.diff(t)
    not_increasing = _np.flatnonzero(~(steps > 0.0))
    if not_increasing.size:
        k = int(not_increasing[0]) + 1
        raise _fail(
            label,
            where(k),
            f"time must increase, but t={t[k]:.10g} follows t={t[k - 1]:.10g} "
            f"(line {where(k - 1)})",
        )
    median = float(_np.median(steps))
    bad_step = _np.flatnonzero(_np.abs(steps - median) > 2.0 * rtol * median)
    if bad_step.size:
        k = int(bad_step[0]) + 1
        ratio = steps[k - 1] / median
        what = f"; about {round(ratio) - 1} sample(s) missing before it" if ratio > 1.5 else ""
        raise _fail(
            label,
            where(k),
            f"time is not uniformly sampled: sample {k} (t={t[k]:.10g}) comes "
            f"{steps[k - 1]:.6g} s after t={t[k - 1]:.10g}, but the typical step is "
            f"{median:.6g} s (tolerance {rtol:g} of the step){what}{hint}",
        )
    dt = float((t[-1] - t[0]) / (n - 1))
    off = t - (t[0] + dt * _np.arange(n))
    off_grid = _np.flatnonzero(_np.abs(off) > rtol * dt)
    if off_grid.size:
        k = int(off_grid[0])
        raise _fail(
            label,
            where(k),
            f"time is not uniformly sampled: sample {k} (t={t[k]:.10g}) is {off[k]:.3g} s "
            f"off the grid t0 + k*dt, dt={dt:.6g} s (tolerance {rtol:g} of the step){hint}",
        )
    if _np.max(_np.abs(off)) <= CORE_TIME_RTOL * dt:
        return t, dt
    return t[0] + dt * _np.arange(n), dt


# --------------------------------------------------------------------------------------
# Measurement files
# --------------------------------------------------------------------------------------


def read_measurements(
    source: PathLike,
    optional: _Iterable[str] = ("delta_a",),
    required: _Sequence[str] = MEASURED_COLUMNS,
) -> dict[str, _np.ndarray]:
    """Read the columns ``t, x, v, phi`` (and any of ``optional`` present) of a CSV file.

    Parameters
    ----------
    source : str or os.PathLike
        The file, or ``"-"`` for standard input. Comma-separated, a header row first (see
        the module notes for names and units), lines starting with ``#`` skipped.
    optional : iterable of str, default ("delta_a",)
        Further columns to return when the header has them; ``"a_floors"`` takes the
        columns ``a_floor_1, a_floor_2, ...`` (storey 1 first, numbered without a gap)
        and returns them as one ``(n, storeys)`` array.
    required : sequence of str, default ("t", "x", "v", "phi")
        The columns the file must have (:data:`MEASURED_COLUMNS`, the paper's set); a
        calibration on any sensor set asks for ``("t",)`` and takes
        :data:`SENSOR_COLUMNS` as `optional`.

    Returns
    -------
    dict of str to numpy.ndarray
        float64 arrays in SI units, keyed by column name; ``t`` on a uniform grid (see
        :func:`uniform_grid`).

    Raises
    ------
    mrfault.InputError
        For a missing header or column, a duplicate column, an unknown unit, a row with the
        wrong number of fields, a value that is not a finite number, fewer than two rows,
        or a time column that is not uniform: ``"<file>:<line>: ..."``.
    OSError
        If the file cannot be read.
    """
    label = _label(source)
    rows = _content_lines(_read_text(source))
    required = tuple(required)
    optional = tuple(optional)
    wanted = required + tuple(c for c in optional if c not in required)
    floors_wanted = "a_floors" in wanted
    if not rows:
        raise _fail(label, 1, f"empty file, expected a header row naming {', '.join(required)}")
    header_line, header_text = rows[0]
    header = _csv_fields(header_text, label, header_line)
    if all(_is_number(cell) for cell in header):
        raise _fail(
            label,
            header_line,
            f"no header row; the first line must name the columns {', '.join(required)}",
        )
    index: dict[str, int] = {}
    factor: dict[str, float] = {}
    for i, cell in enumerate(header):
        name, unit = _split_cell(cell)
        is_floor = floors_wanted and _FLOOR_RE.fullmatch(name) is not None
        if name not in wanted and not is_floor:
            continue
        if name in index:
            raise _fail(label, header_line, f"column {name!r} appears twice in the header")
        index[name] = i
        quantity = "acceleration" if is_floor else _QUANTITY.get(name, "dimensionless")
        factor[name] = unit_factor(quantity, unit, f"{label}:{header_line}", cell.strip())
    missing = [name for name in required if name not in index]
    if missing:
        found = ", ".join(repr(c.strip()) for c in header)
        raise _fail(
            label,
            header_line,
            f"missing column(s) {', '.join(missing)}; the header must name "
            f"{', '.join(required)} (found: {found})",
        )
    storeys = sorted(int(m.group(1)) for c in index if (m := _FLOOR_RE.fullmatch(c)))
    if storeys != list(range(1, len(storeys) + 1)):
        raise _fail(
            label,
            header_line,
            f"floor columns a_floor_{', a_floor_'.join(map(str, storeys))}: they must be "
            "numbered 1, 2, ... without a gap (storey 1 first)",
        )
    data = rows[1:]
    if not data:
        raise _fail(label, header_line + 1, "no data rows after the header")
    table = _numeric_table(data, len(header), index, label)
    lines = [number for number, _ in data]
    out = {name: table[:, i] * factor[name] for i, name in enumerate(index)}
    out["t"], _ = uniform_grid(out["t"], lines, label)
    if storeys:
        out["a_floors"] = _np.column_stack([out.pop(f"a_floor_{k}") for k in storeys])
    return out


def _csv_fields(text: str, label: str, line: int) -> list[str]:
    try:
        return next(_csv.reader([text]))
    except (_csv.Error, StopIteration) as exc:
        raise _fail(label, line, f"not a valid CSV line ({exc})") from None


def _numeric_table(
    data: list[tuple[int, str]], n_fields: int, index: dict[str, int], label: str
) -> _np.ndarray:
    """The columns ``index`` of the data rows as a float64 array (rows x columns).

    numpy's reader first (one C loop); if it refuses the block or finds a NaN or an
    infinity, the rows are checked one by one to name the first bad line and column.
    """
    columns = list(index.values())
    try:
        table = _np.loadtxt(
            [text for _, text in data],
            delimiter=",",
            usecols=columns,
            dtype=_np.float64,
            ndmin=2,
            comments=None,
        )
        if table.shape == (len(data), len(columns)) and _np.all(_np.isfinite(table)):
            # loadtxt ignores fields it is not asked for: check the row lengths too.
            if all(text.count(",") == n_fields - 1 for _, text in data) or _rows_ok(data, n_fields):
                return table
    except ValueError:
        pass
    return _checked_table(data, n_fields, index, label)


def _rows_ok(data: list[tuple[int, str]], n_fields: int) -> bool:
    """Whether every row has ``n_fields`` fields (quoted fields may hold commas)."""
    return all(len(_csv_fields(text, "", 0)) == n_fields for _, text in data)


def _checked_table(
    data: list[tuple[int, str]], n_fields: int, index: dict[str, int], label: str
) -> _np.ndarray:
    """The slow path of :func:`_numeric_table`: row by row, raising at the first problem."""
    table = _np.empty((len(data), len(index)))
    for r, (number, text) in enumerate(data):
        row = _csv_fields(text, label, number)
        if len(row) != n_fields:
            raise _fail(label, number, f"{len(row)} fields, but the header has {n_fields}")
        for c, (name, i) in enumerate(index.items()):
            cell = row[i].strip()
            try:
                value = float(cell)
            except ValueError:
                raise _fail(label, number, f"column {name!r}: not a number: {cell!r}") from None
            if not _math.isfinite(value):
                raise _fail(label, number, f"column {name!r}: not a finite number: {cell!r}")
            table[r, c] = value
    return table


def write_csv(dest: PathLike, columns: _Sequence[tuple[str, str]], obj: _Any) -> int:
    """Write ``obj``'s attributes ``columns`` (``(name, unit)`` pairs) as CSV to ``dest``.

    ``dest`` is a path or ``"-"`` for standard output. The header is ``name [unit],...``;
    floating-point numbers use ``repr`` (Python's shortest round-trip form), so reading the
    file back gives the same float64 bits; integer and boolean columns (verdict codes,
    flags) are written as integers (``-1``, ``0``, ``1``).

    Parameters
    ----------
    dest : str or os.PathLike
        The file (overwritten), or ``"-"`` for standard output.
    columns : sequence of (str, str)
        ``(attribute name, unit)`` of each column, in order.
    obj : object
        What holds the columns as 1-D arrays (a Simulation, a Detection).

    Returns
    -------
    int
        The number of data rows.

    Raises
    ------
    ValueError
        If the columns differ in length.
    OSError
        If the file cannot be written.
    """
    header = ",".join(f"{name} [{unit}]" for name, unit in columns)
    cells = [_column_text(_np.asarray(getattr(obj, name))) for name, _ in columns]
    lengths = {len(column) for column in cells}
    if len(lengths) > 1:
        raise ValueError(f"columns of unequal length: {sorted(lengths)}")
    rows = [",".join(row) for row in zip(*cells)]
    text = "\n".join([header, *rows]) + "\n"
    if dest == "-":
        _sys.stdout.write(text)
        _sys.stdout.flush()
    else:
        with open(dest, "w", encoding="utf-8", newline="") as handle:
            handle.write(text)
    return len(rows)


def _column_text(values: _np.ndarray) -> list[str]:
    """The cells of one column: integers for bool and integer dtypes, else ``repr`` of the
    float64 value."""
    values = _np.ravel(values) if values.ndim != 1 else values
    if values.dtype.kind in "biu":
        return [str(v) for v in values.astype(_np.int64).tolist()]
    return [repr(v) for v in values.astype(_np.float64).tolist()]


# --------------------------------------------------------------------------------------
# Two-column record files
# --------------------------------------------------------------------------------------


_SPLIT_RE = _re.compile(r"[,;\t ]+")
# "acc g": a bare trailing g (but not "a_g", the usual name of the ground acceleration)
_BARE_G_RE = _re.compile(r"(?:^|\s)g\s*$", _re.IGNORECASE)


def _record_header(line: str, where: str) -> tuple[str, str]:
    """The (time, acceleration) column names of a record's header row."""
    for sep in (",", ";", "\t"):
        if sep in line:
            cells = [cell.strip() for cell in line.split(sep)]
            if len(cells) != 2:
                raise InputError(
                    f"{where}: header must name 2 columns (time, acceleration), "
                    f"got {len(cells)}: {line!r}",
                    where.rsplit(":", 1)[0],
                    "header must name 2 columns",
                )
            return cells[0], cells[1]
    # Space-separated: the time column's name, then everything after it ("acc (g)").
    parts = line.split(None, 1)
    return parts[0], (parts[1] if len(parts) == 2 else "")


def _accel_unit(column: str) -> str | None:
    """The unit of a record's acceleration column: in brackets, or a bare trailing g."""
    units = _UNIT_RE.findall(column)
    if units:
        return units[-1]
    if _BARE_G_RE.search(column):
        return "g"
    return None


def read_record_csv(path: PathLike, units: str | None = None) -> tuple[_np.ndarray, float, str]:
    """Read a two-column ``time, acceleration`` text file: ``(accel [m/s^2], dt [s], name)``.

    Columns are separated by commas, semicolons, tabs or spaces; an optional header row
    (the first line that is not blank, not a ``#`` comment and not numeric) names them,
    with units as in the module notes (time ``s`` or ``ms``; acceleration ``m/s^2``,
    ``cm/s^2`` or ``g``; a bare trailing ``g`` as in ``acc g`` also means g; no unit is
    SI). The stamps must increase and be uniform to within :data:`TIME_RTOL` of the step;
    the first is taken as t = 0.

    Parameters
    ----------
    path : str or os.PathLike
        The file (UTF-8).
    units : str, optional
        An acceleration unit (``"m/s^2"``, ``"cm/s^2"``, ``"g"``) that overrides the
        header's.

    Returns
    -------
    (numpy.ndarray, float, str)
        The accelerations [m/s^2], the step [s] and a name (the file's stem).

    Raises
    ------
    InputError
        ``"<file>:<line>: ..."`` for a malformed file, an unknown unit or a non-uniform
        time column.
    OSError
        If the file cannot be read.
    """
    label = _os.fspath(path)
    forced = None if units is None else _forced_accel_unit(units)
    text = _read_text(path)
    lines = _content_lines(text)
    header: tuple[str, str, str] | None = None  # (time column, accel column, "file:line")
    numbers: list[int] = []
    values: list[tuple[float, float]] = []
    for number, raw in lines:
        line = raw.strip()
        tokens = [tok for tok in _SPLIT_RE.split(line) if tok]
        if not values and header is None and not all(_is_number(tok) for tok in tokens):
            where = f"{label}:{number}"
            header = (*_record_header(line, where), where)
            continue
        if len(tokens) != 2:
            raise _fail(
                label,
                number,
                f"expected 2 columns (time, acceleration), got {len(tokens)}: {line!r}",
            )
        try:
            t, a = _to_float(tokens[0]), _to_float(tokens[1])
        except ValueError:
            bad = tokens[0] if not _is_number(tokens[0]) else tokens[1]
            raise _fail(label, number, f"not a number: {bad!r}") from None
        if not (_math.isfinite(t) and _math.isfinite(a)):
            raise _fail(label, number, f"non-finite value in {line!r}")
        numbers.append(number)
        values.append((t, a))
    if len(values) < 2:
        raise _fail(
            label,
            len(text.splitlines()) + 1,
            f"need at least 2 samples to know the time step, found {len(values)}",
        )
    time_factor, accel_factor = 1.0, 1.0
    if header is not None:
        time_name, accel_name, where = header
        time_factor = unit_factor("time", _split_cell(time_name)[1], where, time_name)
        if forced is None:
            accel_factor = unit_factor("acceleration", _accel_unit(accel_name), where, accel_name)
    if forced is not None:
        accel_factor = forced
    table = _np.asarray(values, dtype=_np.float64)
    _, dt = uniform_grid(table[:, 0] * time_factor, numbers, label)
    return table[:, 1] * accel_factor, dt, _stem(path)


def _forced_accel_unit(units: str) -> float:
    """The factor of the ``units=`` argument of :func:`read_record_csv`."""
    key = units.replace(" ", "").lower() if isinstance(units, str) else None
    table = UNITS["acceleration"]
    if key not in table:
        raise InputError(
            f"units must be one of {_SPELLED['acceleration']} or None, got {units!r}",
            "units",
            f"unknown acceleration unit {units!r}",
        )
    return table[key]


def _stem(path: PathLike) -> str:
    name = _os.path.basename(_os.fspath(path))
    stem, _ = _os.path.splitext(name)
    return stem or name


# The readers of instrumented-building files (after the text helpers they do not use).
from ._channel import Channel  # noqa: E402
from ._channels import Channels, read_channel, read_channels  # noqa: E402
from ._cosmos import read_cosmos  # noqa: E402
from ._seismo import read_seismo  # noqa: E402


def __dir__() -> list[str]:
    return sorted(__all__)
