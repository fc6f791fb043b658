"""Sensor sets for :func:`mrfault.detect`: the channels a structure has, by keyword.

The front ends live in the core (``crates/mrfault-core/src/sensors/``); this module picks
the set from the keywords given and hands the observer's ``x, v, phi`` to the paper's
detector. docs/sensors.md says which set to use for what and what each costs.
"""

from __future__ import annotations

import inspect
from typing import Any

import numpy as np

from . import _core
from ._errors import InputError, ParameterError

#: ``_core.detect``'s keyword options (params, gains, dt, lag, the decision stage's, damper,
#: out) with their defaults: forwarded as they are, so that a new option of the compiled
#: function needs nothing here.
_CORE_PARAMETERS = inspect.signature(_core.detect).parameters
_CORE_OPTIONS = {name: p for name, p in _CORE_PARAMETERS.items() if p.kind is p.KEYWORD_ONLY}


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
    drift: str = "offline",
    **options: Any,
) -> _core.Detection:
    unknown = sorted(set(options) - set(_CORE_OPTIONS))
    if unknown:
        raise TypeError(f"detect() got an unexpected keyword argument {unknown[0]!r}")
    option = {name: p.default for name, p in _CORE_OPTIONS.items()} | options
    params, dt, lag, damper = (option[k] for k in ("params", "dt", "lag", "damper"))
    given = {"a_base": a_base, "a_ground": a_ground, "a_floors": a_floors, "masses": masses}
    if all(value is None for value in given.values()) and lookahead is None:
        if x is not None and v is not None and phi is not None:
            return _core.detect(t, x, v, phi, u, **options)
    if u is not None or damper is not None:
        name = "u" if u is not None else "damper"
        problem = "a control input and a damper go with the paper's set (x, v, phi)"
        raise InputError(f"input `{name}` is invalid: {problem}", name, problem)
    if drift not in ("offline", "streaming"):
        raise ParameterError(
            f"parameter `drift` = {drift!r} is invalid: 'offline' or 'streaming'",
            "drift", float("nan"), "'offline' or 'streaming'",
        )
    t_arr = np.asarray(t, dtype=float)
    if t_arr.ndim != 1 or t_arr.size < 2:
        problem = f"has shape {t_arr.shape}, must be 1-D with at least 2 samples"
        raise InputError(f"input `t` is invalid: {problem}", "t", problem)
    step = float(dt) if dt is not None else float((t_arr[-1] - t_arr[0]) / (t_arr.size - 1))
    floors = 0
    floor_values = None
    if a_floors is not None:
        af = np.asarray(a_floors, dtype=float)
        if af.ndim != 2 or af.shape[0] != t_arr.size:
            problem = f"has shape {af.shape}, must be (len(t), storeys) = ({t_arr.size}, storeys)"
            raise InputError(f"input `a_floors` is invalid: {problem}", "a_floors", problem)
        floors = af.shape[1]
        floor_values = np.ascontiguousarray(af).ravel()
    if v is None and all(c is not None for c in (x, phi, a_base, a_ground)):
        # The redundant set: the load cell and the accelerations both give the force.
        if lookahead is not None:
            problem = "the redundant set looks no sample ahead"
            raise InputError(f"input `lookahead` is invalid: {problem}", "lookahead", problem)
        x_in, v_in, phi_in, sensor_open, held, alarms = _core._redundant_inputs(
            t_arr.size, dt=step, params=params, lag=lag, x=x, phi=phi, a_base=a_base,
            a_ground=a_ground, a_floors=floor_values, floors=floors, masses=masses,
            false_alarm_interval=option["false_alarm_interval"],
        )
        _set_defaults(options, "redundant", True)
        if options.get("out") is not None:
            problem = "is not supported with the redundant set (its verdict merges sensor alarms)"
            raise InputError(f"input `out` is invalid: {problem}", "out", problem)
        options.pop("out", None)
        # While the force paths are in dispute the isolator's verdict waits (held).
        res = _core._detect_held(t_arr, x_in, v_in, phi_in, held, **options)
        return _core._merge_sensor_alarms(res, sensor_open, alarms)
    x_in, v_in, phi_in, _set = _core._observer_inputs(
        t_arr.size, dt=step, params=params, lag=lag, x=x, v=v, phi=phi, a_base=a_base,
        a_ground=a_ground, a_floors=floor_values, floors=floors, masses=masses,
        lookahead=lookahead, offline=drift == "offline",
    )
    _set_defaults(options, _set, drift == "offline")
    return _core.detect(t_arr, x_in, v_in, phi_in, **options)


def _set_defaults(options: dict, set_name: str, offline: bool) -> None:
    """The set's own decision defaults where `options` gives none (the core's rule,
    shared with ``Monitor``: the noise of a derived ``v`` and ``x``)."""
    threshold, min_velocity = _core._decision_defaults(set_name, offline=offline)
    if threshold is not None and options.get("threshold") is None:
        options["threshold"] = threshold
    if min_velocity is not None:
        options.setdefault("min_velocity", min_velocity)


_SENSOR_PARAMETERS = """a_base, a_ground : array_like, optional
    Sensor sets by keyword (docs/sensors.md): absolute accelerations of the base slab
    and of the ground [m/s^2]. ``detect(t, x=x, phi=phi)`` is the lab set (``v`` the
    least-squares slope of ``x`` over ``2 lookahead + 1`` samples);
    ``detect(t, x=x, a_base=ab, a_ground=ag)`` the building set (``Phi = -m a_base - c
    v``, ``v`` from ``x`` fused with ``a_base - a_ground``); ``detect(t, a_base=ab,
    a_ground=ag)`` accelerometers only (``x``, ``v`` integrated). The positional
    ``detect(t, x, v, phi)`` is the paper's set, unchanged bit for bit.
    ``detect(t, x=x, phi=phi, a_base=ab, a_ground=ag)`` is the redundant set: the load
    cell and the accelerations both give the force, and a gain change of either is
    named ``Verdict.SENSOR`` with ``alarm.sensor`` the channel (docs/sensors.md, "Sensor
    faults"). A combination of channels that is no set, or a channel of another length,
    is an InputError.
a_floors : array_like, optional
    Absolute floor accelerations [m/s^2], shape ``(len(t), storeys)``, storey 1 first:
    the base shear ``Phi = -sum(m_i a_i) - c v``.
masses : array_like, optional
    With `a_floors`: ``[base slab, storey 1, ...]`` [kg], summing to ``params.m``
    within a relative 1e-6 (:meth:`Superstructure.detector_masses`).
lookahead : int, optional
    The lab set's half-window [samples]; 20 ms by default, at most `lag`.
drift : {"offline", "streaming"}, default "offline"
    The accelerometer set's drift control: baseline correction over the whole record
    (the least-squares line of ``v``, then the leaky integration of ``x``), or the
    causal high-pass filters of the streaming :class:`Monitor`. Where `threshold` and
    `min_velocity` are not given, the derived sets decide with their own defaults
    (docs/sensors.md says why): accelerometers only 0.05 and 0.04 m/s offline, 0.05
    and 0.05 m/s streaming; the lab set 0.025 and 0.03 m/s; the others the paper's,
    0.025 and 0.01 m/s (``mrfault._core.ACCELEROMETER_THRESHOLD``,
    ``ACCELEROMETER_MIN_VELOCITY``, ``ACCELEROMETER_STREAMING_MIN_VELOCITY``,
    ``LAB_MIN_VELOCITY``).
"""


def _compose_doc() -> str:
    core = _core.detect.__doc__ or ""
    head, sep, tail = core.partition("\nReturns\n-------")
    return head.rstrip("\n") + "\n" + _SENSOR_PARAMETERS + "\n" + sep.lstrip("\n") + tail


def _compose_signature() -> inspect.Signature:
    """The signature ``help(mf.detect)`` shows: the positional channels, every keyword
    option of ``_core.detect`` with its default, then the sensor sets' keywords."""
    own = inspect.signature(detect).parameters
    positional = [p for p in own.values() if p.kind is p.POSITIONAL_OR_KEYWORD]
    sensors = [p for p in own.values() if p.kind is p.KEYWORD_ONLY]
    return inspect.Signature(
        positional + list(_CORE_OPTIONS.values()) + sensors,
        return_annotation=inspect.signature(detect).return_annotation,
    )


detect.__doc__ = _compose_doc()
detect.__signature__ = _compose_signature()  # type: ignore[attr-defined]
