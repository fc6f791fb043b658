"""Files and channels mapped onto a sensor set: what :func:`mrfault.detect` takes.

An instrumented building delivers one file per channel (the CESMD's V2 files), a
laboratory one per transducer. :func:`read_channels` says which channel is which sensor
(the ground, the base, storey k, the displacement across the isolation plane, the load
cell), reads each one in SI, and puts them on one time grid: the same sampling interval
and the same instants. It refuses, with a message that says why, what it cannot do
without changing the data: different rates (unless asked to resample), channels sampled
at different instants, channels of which some have a start time and some do not.
"""

from __future__ import annotations

import math as _math
import os as _os
from collections.abc import Mapping as _Mapping
from collections.abc import Sequence as _Sequence
from typing import Any as _Any
from typing import Optional as _Optional
from typing import Union as _Union

import numpy as _np

from .._errors import InputError
from ._channel import Channel
from ._cosmos import read_cosmos
from ._seismo import SEISMO_FORMATS, read_seismo

__all__ = ["ROLES", "Channels", "read_channels", "read_channel"]

#: The sensors a channel can be, and the quantity each one measures.
ROLES = {
    "x": "displacement",
    "v": "velocity",
    "phi": "force",
    "a_base": "acceleration",
    "a_ground": "acceleration",
    "a_floors": "acceleration",
}

#: COSMOS V2 file extensions (CESMD: ``.v2``, single-channel ``.V2c``).
COSMOS_EXTENSIONS = (".v2", ".v2c")

#: How far two sampling intervals may differ and still be one rate (relative): the
#: formats print dt to 6 or more digits.
RATE_RTOL = 1e-6

#: How far from a whole number of samples one channel's start may sit from another's
#: (fraction of dt) to count as sampled at the same instants: the tolerance of the time
#: column of a measurement file (``mrfault.io.TIME_RTOL``, explained there).
OFFSET_RTOL = 1e-2

Source = _Union[str, "_os.PathLike[str]", Channel]


class Channels(dict):
    """The channels of :func:`read_channels`: a dict ``{"t": ..., "x": ..., ...}`` that
    :func:`mrfault.detect` takes as keywords (``mf.detect(**channels)``), with where they
    came from.

    Attributes
    ----------
    start : float or None
        UTC time of ``t = 0`` (seconds since 1970), when the files give start times.
    dt : float
        The common sampling interval [s].
    sources : dict of str to str
        The file of each channel (``a_floors`` as ``a_floors[k]``).
    resampled : tuple of str
        The channels that were interpolated onto the common grid (empty unless asked).
    """

    start: _Optional[float]
    dt: float
    sources: dict
    resampled: tuple


def _is_path(obj: _Any) -> bool:
    return isinstance(obj, (str, _os.PathLike))


def read_channel(
    source: Source, quantity: str, *, units: _Union[str, float, None] = None, **options: _Any
) -> Channel:
    """Read one file as a channel of `quantity`, its format chosen by the extension.

    COSMOS V2 (``.v2``, ``.v2c``) by :func:`mrfault.io.read_cosmos`; K-NET, MiniSEED and
    SAC by :func:`mrfault.io.read_seismo`. A :class:`Channel` is returned as it is after
    checking its quantity.

    Parameters
    ----------
    source : str, os.PathLike or Channel
        The file, or a channel already read.
    quantity : str
        What it must measure (``'acceleration'``, ``'velocity'``, ``'displacement'``,
        ``'force'``).
    units : str or float, optional
        For formats without a unit (MiniSEED, SAC): see :func:`mrfault.io.read_seismo`.
    **options
        Passed to the reader (``format=``, ``trace=``, ``demean=``, ``dt=``).

    Returns
    -------
    Channel

    Raises
    ------
    InputError
        If the file's quantity is another, or the reader refuses it.
    """
    if isinstance(source, Channel):
        channel = source
    elif _is_path(source):
        label = _os.fspath(source)
        ext = _os.path.splitext(label)[1].lower()
        fmt = options.get("format")
        if (fmt or "").upper() == "COSMOS" or (fmt is None and ext in COSMOS_EXTENSIONS):
            options.pop("format", None)
            if units is not None:
                raise InputError(
                    f"{label}: units= is not for COSMOS files (their data line gives it)",
                    "units",
                    "not for COSMOS",
                )
            if quantity not in ("acceleration", "velocity", "displacement"):
                raise InputError(
                    f"{label}: COSMOS V2 files hold accelerations, velocities or "
                    f"displacements, not {quantity}",
                    label,
                    f"no {quantity} in COSMOS",
                )
            channel = read_cosmos(label, quantity, **options)
        elif fmt is not None or any(ext in exts for exts in SEISMO_FORMATS.values()):
            channel = read_seismo(label, quantity=quantity, units=units, **options)
        else:
            raise InputError(
                f"{label}: unknown file type {ext!r}: COSMOS V2 "
                f"({', '.join(COSMOS_EXTENSIONS)}), K-NET, MiniSEED or SAC "
                f"({', '.join(e for v in SEISMO_FORMATS.values() for e in v)}); or pass format=",
                label,
                "unknown file type",
            )
    else:
        raise TypeError(
            f"a channel's source must be a path or an mrfault.io.Channel, got "
            f"{type(source).__name__}"
        )
    if channel.quantity is not None and channel.quantity != quantity:
        raise InputError(
            f"{channel.source or channel.name}: holds {channel.quantity}, but its sensor "
            f"needs {quantity}",
            channel.source or channel.name,
            f"{channel.quantity} is not {quantity}",
        )
    return channel


def read_channels(
    files: _Mapping[str, _Any],
    *,
    units: _Optional[_Mapping[str, _Union[str, float]]] = None,
    resample: _Union[bool, float] = False,
    trim: bool = False,
    options: _Optional[_Mapping[str, _Mapping[str, _Any]]] = None,
) -> Channels:
    """Read the files of a sensor set and put them on one time grid.

    Parameters
    ----------
    files : mapping
        Which file is which sensor: keys among :data:`ROLES` (``x``, the displacement
        across the isolation plane; ``v``; ``phi``, a load cell; ``a_base``, the base
        slab's absolute acceleration; ``a_ground``, the free field or the foundation;
        ``a_floors``, a sequence, storey 1 first), values a path or a :class:`Channel`.
    units : mapping, optional
        Per key, the unit of a format that does not carry one (MiniSEED, SAC): a unit name
        or the factor to SI (``{"a_base": "cm/s^2", "x": 1e-3}``).
    resample : bool or float, default False
        False: every channel must have one sampling interval and sample the same instants,
        else :class:`mrfault.InputError` says which differ and by how much. True:
        interpolate (linearly) onto the grid of the finest channel; a float: onto that
        interval [s]. Only upsampling is done: a grid coarser than a channel would alias
        it, and is refused (decimate with an anti-alias filter first).
    trim : bool, default False
        Without start times, channels of different lengths are refused; True keeps the
        samples they all have (from their common first sample).
    options : mapping, optional
        Per key, options for the reader (``{"a_ground": {"demean": True}}``).

    Returns
    -------
    Channels
        A dict with ``t`` [s] (from 0 at the latest start) and one SI array per key
        (``a_floors`` as an ``(n, storeys)`` array): ``mf.detect(**channels)``. Its
        ``.start``, ``.dt``, ``.sources`` and ``.resampled`` say where it came from.

    Raises
    ------
    InputError
        Naming the file and what is wrong: an unknown key, a file the reader refuses, a
        channel whose quantity is not its sensor's, different rates without `resample`,
        instants that differ by a fraction of a sample without `resample`, start times
        given for some channels only, channels that do not overlap in time, lengths that
        differ without start times and without `trim`.
    """
    units = dict(units or {})
    options = {k: dict(v) for k, v in (options or {}).items()}
    unknown = [k for k in files if k not in ROLES]
    if unknown:
        raise InputError(
            f"unknown sensor(s) {', '.join(map(repr, unknown))}; the sensors are "
            f"{', '.join(ROLES)}",
            "files",
            "unknown sensor",
        )
    for key in list(units) + list(options):
        if key not in files:
            raise InputError(
                f"units/options name {key!r}, which is not among the files", key, "no such file"
            )
    if not files:
        raise InputError("no files given", "files", "empty")
    read: list[tuple[str, Channel]] = []
    for key, source in files.items():
        sources = source if key == "a_floors" else [source]
        if key == "a_floors" and (_is_path(source) or isinstance(source, Channel)):
            raise InputError(
                "a_floors must be a sequence of files, storey 1 first", "a_floors", "not a sequence"
            )
        if key == "a_floors" and not isinstance(source, _Sequence):
            raise InputError(
                "a_floors must be a sequence of files, storey 1 first", "a_floors", "not a sequence"
            )
        for k, item in enumerate(sources):
            name = f"a_floors[{k}]" if key == "a_floors" else key
            channel = read_channel(item, ROLES[key], units=units.get(key), **options.get(key, {}))
            read.append((name, channel))

    label = {name: (ch.source or ch.name or name) for name, ch in read}
    # The sampling intervals.
    steps = {name: ch.dt for name, ch in read}
    finest = min(steps.values())
    differ = {n: s for n, s in steps.items() if abs(s - finest) > RATE_RTOL * finest}
    if resample is False:
        if differ:
            listing = ", ".join(f"{n}: {1 / s:g} Hz ({label[n]})" for n, s in steps.items())
            raise InputError(
                f"the channels are sampled at different rates ({listing}); the detector "
                "needs one rate: pass resample=True to interpolate onto the finest grid "
                "(or resample=<dt>), or resample the files yourself",
                "resample",
                "different rates",
            )
        dt = finest
    else:
        dt = finest if resample is True else float(resample)
        if not (_math.isfinite(dt) and dt > 0):
            raise InputError(
                f"resample must be True or a dt > 0, got {resample!r}", "resample", "not > 0"
            )
        coarse = {n: s for n, s in steps.items() if dt > s * (1 + RATE_RTOL)}
        if coarse:
            n, s = next(iter(coarse.items()))
            raise InputError(
                f"resample={dt:g} s is coarser than {n} ({label[n]}, dt={s:g} s): "
                "interpolating down would alias it; decimate with an anti-alias filter "
                "first, or resample onto a finer grid",
                "resample",
                "coarser than a channel",
            )

    # The start times.
    starts = {name: ch.start for name, ch in read}
    have = [n for n, s in starts.items() if s is not None]
    if have and len(have) != len(read):
        lacking = [n for n in starts if starts[n] is None]
        raise InputError(
            f"{', '.join(f'{n} ({label[n]})' for n in lacking)} give(s) no start time while "
            f"{', '.join(have)} do: the channels cannot be aligned; give every channel a "
            "start (Channel(..., start=)) or none",
            lacking[0],
            "no start time",
        )
    if have:
        t0 = max(starts.values())
        t1 = min(ch.start + (len(ch.data) - 1) * ch.dt for _, ch in read)
    else:
        t0 = 0.0
        lengths = {name: (len(ch.data) - 1) * ch.dt for name, ch in read}
        t1 = min(lengths.values())
        if not trim and max(lengths.values()) - t1 > 1e-9 * max(1.0, t1):
            listing = ", ".join(f"{n}: {len(ch.data)} samples" for n, ch in read)
            raise InputError(
                f"the channels have no start times and different lengths ({listing}): "
                "nothing says how they line up; pass trim=True to keep the samples they "
                "all have from a common first sample",
                "trim",
                "different lengths",
            )
    if not t1 > t0:
        raise InputError(
            "the channels do not overlap in time (the latest starts at "
            f"{t0:.6f}, the earliest ends at {t1:.6f})",
            "files",
            "no overlap",
        )
    # Start times are ~1e9 s: their difference carries rounding of ~1e-7 s.
    n = int(_math.floor((t1 - t0) / dt + OFFSET_RTOL)) + 1
    out = Channels()
    t = _np.arange(n) * dt
    out["t"] = t
    resampled = []
    floors = []
    for name, ch in read:
        start = ch.start if ch.start is not None else 0.0
        offset = (t0 - start) / ch.dt  # samples of this channel before the common start
        whole = round(offset)
        same_rate = abs(ch.dt - dt) <= RATE_RTOL * dt
        if same_rate and abs(offset - whole) <= OFFSET_RTOL:
            values = _np.asarray(ch.data[whole : whole + n], dtype=float)
        elif resample is False:
            raise InputError(
                f"{name} ({label[name]}) samples other instants than the latest-starting "
                f"channel: its first sample is {(offset - whole) * ch.dt:+.6f} s "
                f"({offset - whole:+.3f} samples) off that grid; pass resample=True to "
                "interpolate it onto the common grid",
                name,
                "other instants",
            )
        else:
            # (start - t0) first: both are ~1e9 s, their difference is exact.
            own = (start - t0) + _np.arange(len(ch.data)) * ch.dt
            values = _np.interp(t, own, _np.asarray(ch.data, dtype=float))
            resampled.append(name)
        if name.startswith("a_floors["):
            floors.append(values)
        else:
            out[name] = values
    if floors:
        out["a_floors"] = _np.column_stack(floors)
    out.start = t0 if have else None
    out.dt = dt
    out.sources = dict(label)
    out.resampled = tuple(resampled)
    return out
