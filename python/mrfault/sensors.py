"""Sensor sets for :func:`mrfault.detect`: the channels a structure has, by keyword.

The front ends live in the core (``crates/mrfault-core/src/sensors/``); this module picks
the set from the keywords given and hands the observer's ``x, v, phi`` to the paper's
detector. docs/sensors.md says which set to use for what and what each costs.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _core
from ._errors import InputError

_CHANNELS = ("a_base", "a_ground", "a_floors", "masses", "lookahead")


def detect(
    t: Any,
    x: Any = None,
    v: Any = None,
    phi: Any = None,
    u: Any = None,
    *,
    a_base: Any = None,
    a_ground: Any = None,
    a_floors: Any = None,
    masses: Any = None,
    lookahead: int | None = None,
    baseline: str = "offline",
    **options: Any,
) -> _core.Detection:
    """Run the fault detector offline over a whole record, from any sensor set.

    The positional call ``detect(t, x, v, phi)`` is the paper's set and runs exactly as
    :func:`mrfault._core.detect` (bit for bit). By keyword, the other sets:

    - ``detect(t, x=x, phi=phi)``: lab (LVDT and load cell), ``v`` the least-squares
      slope of ``x`` over a centred window of ``2 lookahead + 1`` samples;
    - ``detect(t, x=x, a_base=ab, a_ground=ag)``: building, ``Phi = -m a_base - c v``,
      ``v`` from ``x`` fused with ``a_base - a_ground`` (complementary filter);
    - ``detect(t, x=x, a_base=ab, a_floors=af, a_ground=ag, masses=ms)``: a building
      with floors, ``Phi = -sum(m_i a_i) - c v``;
    - ``detect(t, a_base=ab, a_ground=ag)`` (and floors): accelerometers only, ``x`` and
      ``v`` integrated from the relative acceleration.

    Parameters
    ----------
    t : array_like
        Sample times [s], 1-D, uniform.
    x, v, phi : array_like, optional
        Displacement [m], velocity [m/s], restoring force [N], each of the length of `t`.
    u : array_like, optional
        Control input (paper's set only).
    a_base, a_ground : array_like, optional
        Absolute accelerations of the base slab and of the ground [m/s^2].
    a_floors : array_like, optional
        Absolute floor accelerations [m/s^2], shape ``(len(t), storeys)``, storey 1 first.
    masses : array_like, optional
        With `a_floors`: ``[base slab, storey 1, ...]`` [kg], summing to ``params.m``
        within a relative 1e-6 (:meth:`Superstructure.detector_masses`).
    lookahead : int, optional
        The lab set's half-window [samples]; default 20 ms, at most `lag`.
    baseline : {"offline", "streaming"}, default "offline"
        The accelerometer set's drift control: baseline correction over the whole record
        (``"offline"``), or the causal high-pass filters of the streaming
        :class:`Monitor` (``"streaming"``).
    **options
        Every keyword of :func:`mrfault._core.detect` (``params``, ``lag``, ``threshold``,
        ...).

    Returns
    -------
    Detection
        As :func:`mrfault._core.detect`, for the observer's ``x, v, phi``; its
        ``sensor_set`` attribute is not set (the Detection class is the core's).

    Raises
    ------
    InputError
        For a combination of channels that is no set (naming what was given), a channel
        of the wrong length or `a_floors` of the wrong shape, or `masses` that do not
        match the floors or do not sum to ``params.m``.
    ParameterError
        For `lookahead` beyond `lag`, an unknown `baseline`, and as
        :func:`mrfault._core.detect`.
    """
    given = {"a_base": a_base, "a_ground": a_ground, "a_floors": a_floors, "masses": masses}
    if all(value is None for value in given.values()) and lookahead is None:
        if x is not None and v is not None and phi is not None:
            return _core.detect(t, x, v, phi, u, **options)
    if u is not None:
        raise InputError(
            "input `u` is invalid: a control input goes with the paper's set (x, v, phi)",
            "u",
            "a control input goes with the paper's set (x, v, phi)",
        )
    if baseline not in ("offline", "streaming"):
        raise _core_parameter_error("baseline", f"{baseline!r} is not 'offline' or 'streaming'")
    t_arr = np.asarray(t, dtype=float)
    if t_arr.ndim != 1 or t_arr.size < 2:
        raise InputError(
            "input `t` is invalid: must be 1-D with at least 2 samples", "t", "1-D, >= 2 samples"
        )
    dt = float(options["dt"]) if options.get("dt") is not None else float(
        (t_arr[-1] - t_arr[0]) / (t_arr.size - 1)
    )
    floors = 0
    floor_values = None
    if a_floors is not None:
        af = np.asarray(a_floors, dtype=float)
        if af.ndim != 2 or af.shape[0] != t_arr.size:
            raise InputError(
                f"input `a_floors` is invalid: has shape {af.shape}, must be "
                f"(len(t), storeys) = ({t_arr.size}, storeys)",
                "a_floors",
                f"shape {af.shape}, must be ({t_arr.size}, storeys)",
            )
        floors = af.shape[1]
        floor_values = np.ascontiguousarray(af).ravel()
    x_in, v_in, phi_in, _set = _core._observer_inputs(
        t_arr.size,
        dt=dt,
        params=options.get("params"),
        lag=options.get("lag", 20),
        x=x,
        v=v,
        phi=phi,
        a_base=a_base,
        a_ground=a_ground,
        a_floors=floor_values,
        floors=floors,
        masses=masses,
        lookahead=lookahead,
        offline=baseline == "offline",
    )
    return _core.detect(t_arr, x_in, v_in, phi_in, **options)


def _core_parameter_error(name: str, bound: str) -> Exception:
    from ._errors import ParameterError

    return ParameterError(f"parameter `{name}`: {bound}", name, float("nan"), bound)
