"""K-NET/KiK-net ASCII, MiniSEED and SAC through ObsPy (the optional extra ``seismo``).

ObsPy (``pip install mrfault[seismo]``) parses the formats; this module turns one of its
traces into a :class:`mrfault.io.Channel` in SI units:

- **K-NET/KiK-net ASCII** (NIED): the header's scale factor ``7845(gal)/8223790`` turns
  counts into gal, which ObsPy keeps as ``stats.calib`` in m/s^2 per count; the records
  are accelerations. The logger's 15 s delay and Japan's +9 h are removed from the start
  time by ObsPy. The counts carry an offset: pass ``demean=True`` to remove the mean of
  the record (what NIED advises before any use).
- **MiniSEED** and **SAC** hold numbers without a physical unit (counts, or whatever the
  writer put): give ``units=`` (a unit name, or the factor from the stored numbers to SI)
  and ``quantity=``; without them the reader refuses, rather than guess.
"""

from __future__ import annotations

import math as _math
import os as _os
from typing import Optional as _Optional
from typing import Union as _Union

import numpy as _np

from .._errors import InputError
from ._channel import QUANTITIES, Channel

__all__ = ["SEISMO_FORMATS", "SEISMO_UNITS", "read_seismo"]

#: The formats this module reads, by ObsPy's name, and the file extensions that select
#: them when ``format`` is not given.
SEISMO_FORMATS = {
    "KNET": (".ew", ".ns", ".ud", ".ew1", ".ns1", ".ud1", ".ew2", ".ns2", ".ud2"),
    "MSEED": (".mseed", ".miniseed", ".ms"),
    "SAC": (".sac",),
}

#: Unit names accepted by ``units=`` and their factors to SI, per quantity.
SEISMO_UNITS = {
    "acceleration": {
        "m/s^2": 1.0,
        "m/s2": 1.0,
        "cm/s^2": 1e-2,
        "cm/s2": 1e-2,
        "gal": 1e-2,
        "mm/s^2": 1e-3,
        "g": 9.80665,
    },
    "velocity": {"m/s": 1.0, "cm/s": 1e-2, "mm/s": 1e-3},
    "displacement": {"m": 1.0, "cm": 1e-2, "mm": 1e-3},
    "force": {"n": 1.0, "kn": 1e3},
}


def _obspy():
    try:
        import obspy
    except ImportError:
        raise ImportError(
            "reading K-NET, MiniSEED and SAC files needs ObsPy: pip install 'mrfault[seismo]'"
        ) from None
    return obspy


def _format_of(label: str, format: _Optional[str]) -> str:
    if format is not None:
        key = format.upper()
        if key not in SEISMO_FORMATS:
            raise InputError(
                f"format must be one of {', '.join(SEISMO_FORMATS)}, got {format!r}",
                "format",
                f"unknown format {format!r}",
            )
        return key
    ext = _os.path.splitext(label)[1].lower()
    for name, exts in SEISMO_FORMATS.items():
        if ext in exts:
            return name
    raise InputError(
        f"{label}: cannot tell the format from the extension {ext!r}; pass format= "
        f"(one of {', '.join(SEISMO_FORMATS)})",
        label,
        "unknown extension",
    )


def _factor(label: str, quantity: str, units: _Union[str, float]) -> float:
    if isinstance(units, (int, float)) and not isinstance(units, bool):
        if not (_math.isfinite(units) and units != 0):
            raise InputError(
                f"{label}: units factor must be finite and non-zero, got {units!r}",
                "units",
                "not a finite non-zero factor",
            )
        return float(units)
    table = SEISMO_UNITS[quantity]
    key = str(units).replace(" ", "").lower()
    if key not in {k.lower(): v for k, v in table.items()}:
        raise InputError(
            f"{label}: unsupported {quantity} unit {units!r}; use one of "
            f"{', '.join(table)} or a number (the factor to SI)",
            "units",
            f"unsupported {quantity} unit {units!r}",
        )
    return {k.lower(): v for k, v in table.items()}[key]


def read_seismo(
    path,
    format: _Optional[str] = None,
    *,
    quantity: _Optional[str] = None,
    units: _Union[str, float, None] = None,
    trace: _Optional[str] = None,
    demean: bool = False,
) -> Channel:
    """Read one channel of a K-NET/KiK-net ASCII, MiniSEED or SAC file through ObsPy.

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    format : {'KNET', 'MSEED', 'SAC'}, optional
        The format; by default from the extension (:data:`SEISMO_FORMATS`).
    quantity : {'acceleration', 'velocity', 'displacement', 'force'}, optional
        What the channel measured. K-NET: acceleration (the default, and the only one).
        MiniSEED and SAC: required.
    units : str or float, optional
        MiniSEED and SAC: the unit of the stored numbers (:data:`SEISMO_UNITS`) or the
        factor that turns them into SI; required. K-NET: not allowed (the file's scale
        factor gives the unit).
    trace : str, optional
        Which trace of a multi-trace MiniSEED file, by its id (``'NET.STA.LOC.CHA'``) or
        channel code; required when the file holds more than one.
    demean : bool, default False
        Subtract the mean of the record (the offset of K-NET's counts).

    Returns
    -------
    Channel
        SI samples, ``dt``, the start time (UTC seconds), the trace id as ``name``.

    Raises
    ------
    InputError
        Naming the file and the field: an unreadable or empty file, several traces and no
        `trace`, a trace with gaps, a missing or unknown `quantity` or `units`.
    ImportError
        If ObsPy is not installed.
    """
    label = _os.fspath(path)
    key = _format_of(label, format)
    obspy = _obspy()
    try:
        stream = obspy.read(label, format=key)
    except Exception as exc:  # ObsPy raises many kinds; name the file and the format
        raise InputError(
            f"{label}: not a readable {key} file ({type(exc).__name__}: {exc})",
            label,
            f"unreadable {key}",
        ) from None
    if trace is not None:
        stream = [tr for tr in stream if trace in (tr.id, tr.stats.channel)]
    if len(stream) == 0:
        raise InputError(
            f"{label}: no trace{'' if trace is None else f' {trace!r}'} in the file",
            label,
            "no trace",
        )
    ids = sorted({tr.id for tr in stream})
    if len(ids) > 1:
        raise InputError(
            f"{label}: holds {len(ids)} traces ({', '.join(ids)}); pick one with trace=",
            label,
            "several traces",
        )
    if len(stream) > 1:
        raise InputError(
            f"{label}: trace {ids[0]} comes in {len(stream)} pieces (gaps or overlaps); "
            "mrfault needs one uniformly sampled piece: merge it (ObsPy's Stream.merge) "
            "and say how the gaps are filled",
            label,
            "gaps",
        )
    tr = stream[0]
    if key == "KNET":
        if units is not None:
            raise InputError(
                f"{label}: units= is not for K-NET files (their scale factor gives gal)",
                "units",
                "not for K-NET",
            )
        if quantity not in (None, "acceleration"):
            raise InputError(
                f"{label}: K-NET/KiK-net files hold accelerations, not {quantity}",
                "quantity",
                "K-NET holds accelerations",
            )
        quantity = "acceleration"
        factor = float(tr.stats.calib)
    else:
        if quantity not in QUANTITIES:
            raise InputError(
                f"{label}: {key} files do not say what they measured: pass quantity= "
                f"(one of {', '.join(QUANTITIES)})",
                "quantity",
                "missing" if quantity is None else f"unknown quantity {quantity!r}",
            )
        if units is None:
            raise InputError(
                f"{label}: {key} files carry no physical unit: pass units= (a unit of "
                f"{quantity}, e.g. {next(iter(SEISMO_UNITS[quantity]))!r}, or the factor "
                "from the stored numbers to SI)",
                "units",
                "missing",
            )
        factor = _factor(label, quantity, units)
    data = _np.asarray(tr.data, dtype=float) * factor
    if data.size == 0:
        raise InputError(f"{label}: trace {tr.id} has no samples", label, "empty trace")
    if not _np.all(_np.isfinite(data)):
        bad = int(_np.argmax(~_np.isfinite(data)))
        raise InputError(
            f"{label}: sample {bad} of trace {tr.id} is not finite", label, "non-finite sample"
        )
    if demean:
        data = data - data.mean()
    dt = float(tr.stats.delta)
    start = float(tr.stats.starttime.timestamp)
    return Channel(data, dt, quantity, start, tr.id, label)
