"""Evaluation at scale: a grid of simulated scenarios, each reduced to its metrics.

:func:`evaluate` runs records x fault kinds and sizes x noise settings x seeds x sampling
rates x plant mismatches through :func:`mrfault.simulate` (1 kHz), a seeded
:class:`mrfault.SensorNoise` and :func:`mrfault.detect`, and returns one row per scenario
as a pandas DataFrame; :func:`evaluate_summary` aggregates it (detection probability,
delay, false alarms per hour, smallest reliably detected size).

The module is imported as ``mrfault.evaluation``; the two functions are re-exported as
``mf.evaluate`` and ``mf.evaluate_summary`` (a module named ``evaluate`` would be shadowed
by its own function in the package namespace).

Scoring (the rules of ``benches/eval_noise.py``):

- onset ``t0``: when a quarter of the record's Arias intensity (the cumulative sum of the
  squared ground acceleration) has arrived, or a fixed time; the fault acts on
  ``[t0, t0 + duration)``;
- detected: the first sample within ``window`` s after the onset whose verdict names the
  fault's kind begins a run of that verdict at least ``sustained`` s long (only that first
  run is tried); delay: from the onset to when a streaming :class:`mrfault.Monitor`
  returns that sample, its time plus the monitor's lag (``lag`` samples, 20 unless given
  in the decision options), NaN if undetected;
- kind_right: the first alarm sample after the onset (within ``window``) names the fault's
  kind; event_kind_right: the first alarm event *raised* in that window has its kind (its
  final kind, after any revision);
- false alarms: alarm events raised before the onset of a fault run (by the time the
  alarm was raised, ``Alarm.raised``: the decision stage dates an event's ``start`` back
  to when its evidence began, which for a detection can be before the onset) and alarm
  samples before the onset; all of them in a healthy run;
- delta_a_error: median estimate of the fault's kind from 2 s after the onset to the end
  of the fault window, minus dA (NaN for a healthy run);
- residual_rms_ratio: rms of the smoothed residual during the fault window over its rms
  from the end of the warm-up to the onset (for a healthy run, the same windows).

Scenarios at the simulation's rate run through the core's fused sweep kernel (one call per
record and chunk: eight scenarios in SIMD lanes, scored in Rust by the same rules, the same
bits), with either decision stage (``stage="sequential"`` or ``stage="glr"``, as
:func:`mrfault.detect` takes it); other rates through the functions named above.

Scenarios are shipped to an executor in chunks of plain data (a record's samples, the
parameters, numbers and dicts) to top-level functions, so any
:class:`concurrent.futures.Executor` works, process pools and ``dask.distributed``
included, and gives the rows of the local run bit for bit.
"""

from __future__ import annotations

import inspect
import math
import numbers
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ._core import Fault, GroundMotion, IsolatorParams, SensorNoise, _sweep, detect, simulate
from ._errors import InputError, ParameterError

__all__ = ["EvaluationSummary", "evaluate", "evaluate_summary"]

#: The simulation step: every scenario is simulated at 1 kHz and decimated to its rate.
SIMULATION_RATE = 1000

#: Fault kinds a scenario can have (besides a healthy run).
KINDS = ("stiffness", "damping")

#: The default faults: the sizes of ``benches/eval_noise.py``.
DEFAULT_FAULTS: tuple[tuple[str, float], ...] = tuple(
    [("stiffness", d) for d in (-0.02, -0.05, -0.1, -0.2)]
    + [("damping", d) for d in (0.02, 0.05, 0.1, 0.2)]
)

#: The default sensors: 0.1 mm, 1 mm/s and 1 kN rms white noise (docs/thresholds.md).
DEFAULT_NOISE: dict[str, float] = {"x": 1e-4, "v": 1e-3, "phi": 1e3}

#: A delay at most this long counts as prompt (the summary's "within 0.5 s").
PROMPT = 0.5

#: A kind is reliably detected at a size found in at least this fraction of runs.
RELIABLE = 0.9

#: The columns of :func:`evaluate`'s DataFrame, in order.
COLUMNS = (
    "record",
    "kind",
    "delta_a",
    "onset",
    "seed",
    "noise",
    "noise_seed",
    "rate",
    "mismatch",
    "seconds",
    "detected",
    "delay",
    "kind_right",
    "event_kind_right",
    "false_alarm_events",
    "false_alarm_samples",
    "delta_a_error",
    "residual_rms_ratio",
    "sensor_alarm_events",
    "sensor",
)

_VERDICT_CODE = {"stiffness": 1, "damping": 2}  # mf.Verdict.STIFFNESS, DAMPING
_SENSOR_CODE = 6  # mf.Verdict.SENSOR: a sensor's fault, scored apart from the isolator's

#: detect's warm-up [s] when not given: the residual rms "before" starts after it.
_DEFAULT_WARMUP = float(inspect.signature(detect).parameters["warmup"].default)

#: detect's lag [samples] when not given: a streaming Monitor returns each sample's
#: decision this many samples after it, so the delay counts it.
_DEFAULT_LAG = int(inspect.signature(detect).parameters["lag"].default)


def _require_pandas() -> Any:
    try:
        import pandas
    except ImportError as exc:  # pragma: no cover - exercised without the extra
        raise ImportError(
            "mrfault.evaluate returns a pandas DataFrame: install the extra with "
            'pip install "mrfault[evaluate]"'
        ) from exc
    return pandas


def arias_quarter(accel: np.ndarray, dt: float) -> float:
    """The time at which a quarter of the Arias intensity of ``accel`` has arrived [s]."""
    arias = np.cumsum(np.asarray(accel, dtype=float) ** 2)
    if arias[-1] <= 0.0:
        return 0.0
    return float(np.searchsorted(arias, 0.25 * arias[-1]) * dt)


# ---- arguments ---------------------------------------------------------------------------


def _check_positive(name: str, value: Any, *, integer: bool = False, zero: bool = False) -> Any:
    kind = numbers.Integral if integer else numbers.Real
    ok = isinstance(value, kind) and not isinstance(value, bool)
    if ok:
        ok = math.isfinite(float(value)) and (value >= 0 if zero else value > 0)
    if not ok:
        bound = ("an integer " if integer else "finite and ") + (">= 0" if zero else "> 0")
        raise ParameterError(
            f"`{name}` = {value!r} is out of range: must be {bound}",
            name,
            float(value) if isinstance(value, numbers.Real) else math.nan,
            bound,
        )
    return value


def _records(records: Any, record_seconds: float | None) -> list[tuple[str, GroundMotion]]:
    if isinstance(records, (str, GroundMotion)):
        records = [records]
    try:
        items = list(records)
    except TypeError:
        raise InputError(
            f"`records` must be a list of record names or GroundMotion, got {records!r}",
            "records",
            "not a list of record names or GroundMotion",
        ) from None
    if not items:
        raise InputError("`records` is empty: give at least one record", "records", "empty")
    out: list[tuple[str, GroundMotion]] = []
    for i, item in enumerate(items):
        if isinstance(item, str):
            from . import records as _bundled

            try:
                gm = _bundled.load(item)
            except InputError as error:
                # Name the list entry, not `load`'s own argument.
                raise InputError(f"`records[{i}]`: {error.problem}", f"records[{i}]",
                                 error.problem) from None
            label = item
        elif isinstance(item, GroundMotion):
            gm = item
            label = item.name or f"record_{i}"
        elif (
            isinstance(item, tuple)
            and len(item) == 2
            and isinstance(item[0], str)
            and isinstance(item[1], GroundMotion)
        ):
            label, gm = item
        else:
            raise InputError(
                f"`records[{i}]` = {item!r} is neither a record name, a GroundMotion nor a "
                "(label, GroundMotion) pair",
                f"records[{i}]",
                "not a record name, GroundMotion or (label, GroundMotion)",
            )
        if record_seconds is not None and gm.duration > record_seconds:
            keep = int(round(record_seconds / gm.dt)) + 1
            gm = GroundMotion(np.asarray(gm.accel)[:keep], gm.dt, gm.name)
        out.append((label, gm))
    labels = [label for label, _ in out]
    if len(set(labels)) != len(labels):
        raise InputError(
            f"`records` names a record twice: {labels}; label them with (label, GroundMotion)"
            " pairs",
            "records",
            "duplicate record names",
        )
    return out


def _faults(faults: Any) -> list[tuple[str, float]]:
    try:
        items = list(faults)
    except TypeError:
        raise InputError(
            f"`faults` must be a list of (kind, delta_a) pairs, got {faults!r}",
            "faults",
            "not a list of (kind, delta_a) pairs",
        ) from None
    out = []
    for i, item in enumerate(items):
        if not (isinstance(item, (tuple, list)) and len(item) == 2):
            raise InputError(
                f"`faults[{i}]` = {item!r} is not a (kind, delta_a) pair",
                f"faults[{i}]",
                "not a (kind, delta_a) pair",
            )
        kind, delta_a = item
        if kind not in KINDS:
            raise InputError(
                f"`faults[{i}]` has kind {kind!r}: must be 'stiffness' or 'damping'",
                f"faults[{i}]",
                "unknown fault kind",
            )
        if not (
            isinstance(delta_a, numbers.Real)
            and not isinstance(delta_a, bool)
            and math.isfinite(delta_a)
            and delta_a != 0.0
        ):
            raise ParameterError(
                f"`faults[{i}]` delta_a = {delta_a!r} is out of range: must be finite and "
                "nonzero",
                f"faults[{i}]",
                float(delta_a) if isinstance(delta_a, numbers.Real) else math.nan,
                "finite and nonzero",
            )
        out.append((str(kind), float(delta_a)))
    return out


def _listed(value: Any, name: str, what: str) -> list[Any]:
    """``value`` as a list, or an ``InputError`` naming ``name`` if it is not a list of
    ``what`` (a string is not a list here)."""
    if isinstance(value, (str, bytes)) or not isinstance(value, Iterable):
        raise InputError(f"`{name}` must be a list of {what}, got {value!r}", name,
                         f"not a list of {what}")
    return list(value)


def _noises(noise: Any) -> list[dict[str, float] | None]:
    if noise is None or isinstance(noise, (Mapping, SensorNoise)):
        noise = [noise]
    out: list[dict[str, float] | None] = []
    for i, item in enumerate(_listed(noise, "noise", "None, SensorNoise or dict")):
        if item is None:
            out.append(None)
            continue
        if isinstance(item, SensorNoise):
            settings = item.to_dict()
        elif isinstance(item, Mapping):
            settings = dict(item)
        else:
            raise InputError(
                f"`noise[{i}]` = {item!r} is not None, a SensorNoise or a dict of its settings",
                f"noise[{i}]",
                "not None, a SensorNoise or a dict",
            )
        settings.pop("seed", None)  # every scenario gets its own seed
        SensorNoise.from_dict(settings)  # the settings are checked here, once
        out.append({k: float(v) for k, v in settings.items()})
    if not out:
        raise InputError("`noise` is empty: give None for noise-free sensors", "noise", "empty")
    return out


def _seeds(seeds: Any) -> list[int]:
    if isinstance(seeds, numbers.Integral) and not isinstance(seeds, bool):
        return list(range(_check_positive("seeds", seeds, integer=True)))
    listed = None  # a number other than a count, a string or a non-iterable: neither
    if not isinstance(seeds, (numbers.Real, str, bytes)) and isinstance(seeds, Iterable):
        listed = list(seeds)
    if listed is None or any(
        not isinstance(s, numbers.Integral) or isinstance(s, bool) for s in listed
    ):
        # A float seed is refused, not truncated: 1.7 and 1 would be the same scenario.
        raise InputError(
            f"`seeds` must be a count or a list of integers, got {seeds!r}",
            "seeds",
            "not a count or a list of integers",
        )
    out = [int(s) for s in listed]
    if not out or any(s < 0 for s in out):
        raise InputError(
            f"`seeds` = {seeds!r} must list non-negative integers", "seeds", "empty or negative"
        )
    return out


def _rates(rates: Any) -> list[int]:
    if isinstance(rates, numbers.Real):
        rates = [rates]
    out = []
    for rate in _listed(rates, "rates", "sampling rates [Hz]"):
        ok = isinstance(rate, numbers.Real) and not isinstance(rate, bool) and rate > 0
        if ok:
            ok = math.isfinite(rate) and float(SIMULATION_RATE / rate).is_integer()
        if not ok:
            raise ParameterError(
                f"`rates` has {rate!r}: each rate must divide {SIMULATION_RATE} Hz "
                "(the simulation's)",
                "rates",
                float(rate) if isinstance(rate, numbers.Real) else math.nan,
                f"divides {SIMULATION_RATE}",
            )
        out.append(int(rate))
    if not out:
        raise InputError("`rates` is empty", "rates", "empty")
    return out


def _mismatches(mismatch: Any) -> list[dict[str, float] | None]:
    if mismatch is None or isinstance(mismatch, IsolatorParams):
        mismatch = [mismatch]
    out: list[dict[str, float] | None] = []
    for i, item in enumerate(_listed(mismatch, "mismatch", "None or IsolatorParams")):
        if item is None:
            out.append(None)
        elif isinstance(item, IsolatorParams):
            out.append(item.to_dict())
        else:
            raise InputError(
                f"`mismatch[{i}]` = {item!r} is neither None nor an IsolatorParams",
                f"mismatch[{i}]",
                "not None or IsolatorParams",
            )
    if not out:
        raise InputError("`mismatch` is empty: give [None] for none", "mismatch", "empty")
    return out


def _noise_seed(base: int, record: int, seed: int, noise: int, mismatch: int) -> int:
    """The seed of one scenario's sensors: scenarios that differ only in their fault or
    rate share it (common random numbers: their difference is the fault's, not the noise's)."""
    sequence = np.random.SeedSequence([base, record, seed, noise, mismatch])
    return int(sequence.generate_state(1, np.uint64)[0] >> np.uint64(1))


# ---- the work: top-level functions of plain data, so that any executor can run them -----


def _score(
    res: Any, t0: float, duration: float, kind: str | None, delta_a: float,
    window: float, sustained: float, warmup: float,
) -> dict[str, Any]:
    t = np.asarray(res.t)
    verdict = np.asarray(res.verdict)
    # SENSOR (a redundant set naming a sensor's gain change) is scored apart: it is
    # neither an isolator detection nor an isolator false alarm.
    sensor = verdict == _SENSOR_CODE
    alarm = np.asarray(res.alarm) & ~sensor
    dt = float(t[1] - t[0])
    sensor_events = [e for e in res.events if int(e.kind) == _SENSOR_CODE]
    events = [e for e in res.events if int(e.kind) != _SENSOR_CODE]
    before = t < t0
    out: dict[str, Any] = {
        "sensor_alarm_events": len(sensor_events),
        "sensor": sensor_events[0].sensor if sensor_events else None,
    }
    if kind is None:
        out["false_alarm_events"] = len(events)
        out["false_alarm_samples"] = int(alarm.sum())
    else:
        # By when each alarm was raised: one raised after the onset is the detection,
        # however far back the decision stage dates its evidence (``start``).
        out["false_alarm_events"] = sum(1 for e in events if e.raised < t0)
        out["false_alarm_samples"] = int(alarm[before].sum())
    during = (t >= t0) & (t < t0 + duration)
    quiet = (t >= t[0] + warmup) & before
    smoothed = np.asarray(res.smoothed_residual)
    rms_during = _rms(smoothed[during])
    rms_before = _rms(smoothed[quiet])
    out["residual_rms_ratio"] = rms_during / rms_before if rms_before > 0 else math.nan
    if kind is None:
        out.update(detected=False, delay=math.nan, kind_right=None, event_kind_right=None)
        out["delta_a_error"] = math.nan
        return out
    code = _VERDICT_CODE[kind]
    after = (t >= t0) & (t <= t0 + window)
    alarmed = np.flatnonzero(after & (verdict >= 1) & ~sensor)
    out["kind_right"] = bool(alarmed.size) and int(verdict[alarmed[0]]) == code
    later = [e for e in events if t0 <= e.raised <= t0 + window]
    out["event_kind_right"] = bool(later) and int(later[0].kind) == code
    right = np.flatnonzero(after & (verdict == code))
    detected, delay = False, math.nan
    if right.size:
        i = int(right[0])
        other = np.flatnonzero(verdict[i:] != code)
        run = int(other[0]) if other.size else len(t) - i
        if run * dt >= sustained:
            detected, delay = True, float(t[i] - t0)
    out["detected"] = detected
    out["delay"] = delay
    tail = (t > t0 + 2.0) & (t < t0 + duration)
    estimate = np.asarray(res.stiffness if kind == "stiffness" else res.damping)[tail]
    finite = estimate[np.isfinite(estimate)]
    out["delta_a_error"] = float(np.median(finite) - delta_a) if finite.size else math.nan
    return out


def _rms(values: np.ndarray) -> float:
    values = values[np.isfinite(values)]
    return float(np.sqrt(np.mean(values**2))) if values.size else math.nan


def _run_chunk(job: dict[str, Any]) -> list[dict[str, Any]]:
    """The scenarios of a few simulations of one record: ``job`` is plain data (picklable).

    Scenarios sampled at the simulation's rate run through the core's fused sweep kernel
    (``_core._sweep``: plant, sensors, detector and decisions per step, eight scenarios
    in SIMD lanes, reduced to these metrics without storing a trajectory); its rows equal
    those of :func:`mrfault.simulate` -> ``SensorNoise.measure`` -> :func:`mrfault.detect`
    -> ``_score`` bit for bit (``tests/test_evaluation_kernel.py``). Other rates take that
    path.
    """
    gm = GroundMotion(job["accel"], job["dt"], job["name"])
    model = IsolatorParams.from_dict(job["params"]) if job["params"] is not None else None
    options = job["options"]
    warmup = float(options.get("warmup", _DEFAULT_WARMUP))
    lag = int(options.get("lag", _DEFAULT_LAG))
    kernel = _USE_KERNEL
    rows = []
    fused: list[tuple[dict[str, Any], tuple[Any, ...]]] = []
    for unit in job["units"]:
        plant = (
            IsolatorParams.from_dict(unit["plant"]) if unit["plant"] is not None else model
        )
        kind, delta_a, t0 = unit["kind"], unit["delta_a"], unit["onset"]
        fault = None
        if kind is not None:
            make = getattr(Fault, kind)
            fault = make(delta_a=delta_a, start=t0, end=t0 + job["duration"])
        sim = None
        for run in unit["runs"]:
            settings = dict(run["noise"] or {})
            sensors = SensorNoise(seed=run["noise_seed"], **settings)
            row = {
                "record": job["label"],
                "kind": "healthy" if kind is None else kind,
                "delta_a": delta_a,
                "onset": t0,
                "seed": run["seed"],
                "noise": run["noise_index"],
                "noise_seed": run["noise_seed"],
                "rate": run["rate"],
                "mismatch": unit["mismatch"],
            }
            if kernel and run["rate"] == SIMULATION_RATE:
                scenario = (plant, fault, sensors, t0, job["duration"], job["window"],
                            job["sustained"])
                row["order"] = run["order"]
                fused.append((row, scenario))
                continue
            if sim is None:
                sim = simulate(gm, params=plant, fault=fault, dt=1.0 / SIMULATION_RATE)
            t, x, v, phi = sensors.measure(sim, every=SIMULATION_RATE // run["rate"])
            res = detect(t, x, v, phi, params=model, **options)
            row["seconds"] = float(t[-1] - t[0])
            row.update(
                _score(res, t0, job["duration"], kind, delta_a, job["window"],
                       job["sustained"], warmup)
            )
            row["delay"] += lag / run["rate"]
            row["order"] = run["order"]
            rows.append(row)
    if fused:
        metrics = _sweep(gm, [scenario for _, scenario in fused], params=model,
                         dt=1.0 / SIMULATION_RATE, **options)
        for (row, _), values in zip(fused, metrics):
            row.update(zip(_KERNEL_COLUMNS, values[:-1]))
            # The kernel runs the paper's set, which has no redundancy to name a sensor.
            row.update(sensor_alarm_events=0, sensor=None)
            row["delay"] += lag / SIMULATION_RATE
            rows.append(row)
    return rows


#: Whether scenarios at the simulation's rate take the fused kernel (the tests switch it
#: off to score the same scenarios on the scalar path).
_USE_KERNEL = True

#: The kernel's metrics in the order ``_core._sweep`` returns them (then its path flag).
_KERNEL_COLUMNS = (
    "seconds", "detected", "delay", "kind_right", "event_kind_right", "false_alarm_events",
    "false_alarm_samples", "delta_a_error", "residual_rms_ratio",
)


def _merge_by_record(jobs: list[dict[str, Any]]) -> list[tuple[dict[str, Any], int]]:
    """Consecutive chunks of one record as one job (and how many they were), so that the
    kernel fills its lanes with all of a record's scenarios in one call."""
    merged: list[tuple[dict[str, Any], int]] = []
    for job in jobs:
        if merged and merged[-1][0]["label"] == job["label"]:
            last, count = merged[-1]
            merged[-1] = (dict(last, units=last["units"] + job["units"]), count + 1)
        else:
            merged.append((job, 1))
    return merged


# ---- the public functions -----------------------------------------------------------------


def evaluate(
    records: Any,
    *,
    faults: Iterable[tuple[str, float]] = DEFAULT_FAULTS,
    healthy: bool = True,
    noise: Any = (DEFAULT_NOISE,),
    seeds: int | Sequence[int] = 1,
    rates: Sequence[int] = (SIMULATION_RATE,),
    onset: str | float = "arias-quarter",
    duration: float = 10.0,
    record_seconds: float | None = None,
    params: IsolatorParams | None = None,
    mismatch: Any = (None,),
    base_seed: int = 0,
    window: float = 3.0,
    sustained: float = 0.5,
    executor: Any = None,
    chunk_size: int = 1,
    progress: bool = False,
    **decision_options: Any,
) -> Any:
    """Run a grid of scenarios and return one row of metrics per scenario.

    A scenario is (record, fault kind and size or healthy, onset, noise setting, seed,
    rate, plant mismatch): the record is simulated at 1 kHz by :func:`mrfault.simulate`
    with the fault on ``[onset, onset + duration)``, measured by a
    :class:`mrfault.SensorNoise` with the scenario's seed and decimated to the rate
    (``measure(sim, every=1000 // rate)``), and detected by :func:`mrfault.detect`.

    Parameters
    ----------
    records : list of str, GroundMotion or (str, GroundMotion)
        Bundled record names (:func:`mrfault.records.available`, needs
        ``mrfault[records]``), ground motions (labelled by their ``name``) or
        ``(label, ground_motion)`` pairs; the labels (the ``record`` column) must differ.
    faults : list of (kind, delta_a), optional
        Fault kinds (``"stiffness"`` or ``"damping"``) and sizes dA; default: -0.02 to
        -0.2 stiffness and +0.02 to +0.2 damping (four sizes each).
    healthy : bool, optional
        Also run every record without a fault (default True): the false-alarm runs.
    noise : list of None, SensorNoise or dict, optional
        Sensor settings (:class:`mrfault.SensorNoise` or its ``to_dict()``; the seed is
        replaced per scenario); None means exact measurements. Default: one setting of
        0.1 mm, 1 mm/s, 1 kN rms.
    seeds : int or list of int, optional
        Noise seeds per setting: a count (``0 .. seeds-1``) or the seeds (default 1).
    rates : list of int, optional
        Sampling rates [Hz] of the detector; each must divide 1000 (default ``(1000,)``).
    onset : "arias-quarter" or float, optional
        The fault's start: when a quarter of the record's Arias intensity has arrived
        (default), or a time [s] for every record.
    duration : float, optional
        Length of the fault window [s] (default 10).
    record_seconds : float, optional
        Use only the first seconds of every record (default: all of it).
    params : IsolatorParams, optional
        The detector's model (default: the paper's parameters).
    mismatch : list of None or IsolatorParams, optional
        The plant's parameters per scenario; None means the plant is the model
        (default ``[None]``). The ``mismatch`` column holds the index in this list.
    base_seed : int, optional
        Root of the scenario seeds (default 0): same arguments, same rows.
    window : float, optional
        An alarm counts if it starts within this many seconds of the onset (default 3).
    sustained : float, optional
        ... and lasts at least this long [s] (default 0.5).
    executor : concurrent.futures.Executor, optional
        Where to run the chunks (see ``chunk_size``); e.g. a
        ``ProcessPoolExecutor`` or ``distributed.Client(...).get_executor()``. Default:
        in this process. The rows are identical either way.
    chunk_size : int, optional
        Simulations per chunk (default 1: one chunk per record, plant and fault, with all
        its noise seeds and rates); larger chunks ship the record's samples less often.
    progress : bool, optional
        Show a tqdm progress bar over the chunks (if tqdm is installed).
    **decision_options
        Passed to every :func:`mrfault.detect` call (``threshold``, ``memory``,
        ``confirm``, ..., and the stage: ``stage="glr"`` with its ``false_alarm_interval``
        and ``baseline`` measures the GLR, in the kernel as on the scalar path).

    Returns
    -------
    pandas.DataFrame
        One row per scenario, in grid order, with the columns of ``COLUMNS``: record,
        kind (``"healthy"`` for a healthy run), delta_a (0 when healthy), onset [s], seed,
        noise (index in ``noise``), noise_seed (the seed the sensors used), rate [Hz],
        mismatch (index), seconds (measured length), detected, delay [s], kind_right,
        event_kind_right (None when healthy), false_alarm_events, false_alarm_samples,
        delta_a_error, residual_rms_ratio, sensor_alarm_events and sensor (the
        ``Verdict.SENSOR`` alarms and the channel the first names: scored apart from
        the isolator's, none on the paper's set). See the module's docstring for the
        rules.

    Raises
    ------
    ParameterError
        A size, rate, duration or count out of range (the message names the argument).
    InputError
        A malformed list (``records``, ``faults``, ``noise``, ``seeds``, ``mismatch``,
        ``onset``), besides what simulate and detect raise.
    SimulationDiverged
        A scenario's plant diverged (e.g. a damping fault that cancels the viscous
        damping): the whole call stops, from a worker as from this process.
    ImportError
        pandas is missing (``pip install "mrfault[evaluate]"``).
    """
    pandas = _require_pandas()
    if not isinstance(healthy, bool):
        raise InputError(f"`healthy` must be True or False, got {healthy!r}", "healthy",
                         "not a bool")
    _check_positive("duration", duration)
    _check_positive("window", window)
    _check_positive("sustained", sustained)
    if record_seconds is not None:
        _check_positive("record_seconds", record_seconds)
    _check_positive("base_seed", base_seed, integer=True, zero=True)
    _check_positive("chunk_size", chunk_size, integer=True)
    if isinstance(onset, str):
        if onset != "arias-quarter":
            raise InputError(
                f"`onset` = {onset!r}: must be 'arias-quarter' or a time [s]",
                "onset",
                "unknown onset rule",
            )
    else:
        _check_positive("onset", onset, zero=True)
    if params is not None and not isinstance(params, IsolatorParams):
        raise InputError(f"`params` must be an IsolatorParams, got {params!r}", "params",
                         "not IsolatorParams")
    if executor is not None and not callable(getattr(executor, "submit", None)):
        raise InputError(
            f"`executor` = {executor!r} has no submit(): give a concurrent.futures.Executor",
            "executor",
            "not an Executor",
        )
    chosen = _records(records, record_seconds)
    cases: list[tuple[str | None, float]] = [(None, 0.0)] if healthy else []
    cases += _faults(faults)
    if not cases:
        raise InputError("nothing to run: `faults` is empty and `healthy` is False",
                         "faults", "empty")
    noises = _noises(noise)
    seed_list = _seeds(seeds)
    rate_list = _rates(rates)
    plants = _mismatches(mismatch)
    if "dt" in decision_options:
        raise InputError("`dt` is set by each scenario's rate: give `rates` instead", "dt",
                         "set by rates")
    model = params.to_dict() if params is not None else None
    # The decision options are checked here, once, rather than in every worker.
    known = set(inspect.signature(detect).parameters) - {"t", "x", "v", "phi", "params", "u",
                                                        "damper", "out"}
    for name in decision_options:
        if name not in known:
            raise InputError(
                f"`{name}` is not an option of evaluate or a decision option of "
                f"mrfault.detect ({', '.join(sorted(known))})",
                name,
                "unknown option",
            )
    probe = np.zeros(16)
    detect(np.arange(16) * 1e-3, probe, probe, probe, params=params, **decision_options)

    jobs = []
    order = 0
    warmup = float(decision_options.get("warmup", _DEFAULT_WARMUP))
    for r, (label, gm) in enumerate(chosen):
        if gm.duration <= warmup:
            # No verdict before the warm-up ends: every row would be a silent miss.
            name = "record_seconds" if record_seconds is not None else "records"
            raise ParameterError(
                f"{label} lasts {gm.duration:g} s, no longer than the decision stage's "
                f"warm-up ({warmup:g} s): nothing could be detected",
                name,
                float(gm.duration),
                f"> {warmup:g} s (warmup)",
            )
        if onset == "arias-quarter":
            t0 = arias_quarter(np.asarray(gm.accel), gm.dt)
        else:
            t0 = float(onset)
        if t0 >= gm.duration:
            raise ParameterError(
                f"`onset` = {t0!r} s is after the end of {label} ({gm.duration} s)",
                "onset",
                t0,
                f"< {gm.duration}",
            )
        for m, plant in enumerate(plants):
            units = []
            for kind, delta_a in cases:
                runs = []
                for n, setting in enumerate(noises):
                    for seed in seed_list:
                        noise_seed = _noise_seed(base_seed, r, seed, n, m)
                        for rate in rate_list:
                            runs.append(
                                {"noise": setting, "noise_index": n, "seed": seed,
                                 "noise_seed": noise_seed, "rate": rate, "order": order}
                            )
                            order += 1
                units.append({"kind": kind, "delta_a": delta_a, "onset": t0,
                              "plant": plant, "mismatch": m, "runs": runs})
            for first in range(0, len(units), chunk_size):
                jobs.append(
                    {
                        "accel": np.asarray(gm.accel), "dt": gm.dt, "name": gm.name,
                        "label": label, "params": model, "options": dict(decision_options),
                        "duration": float(duration), "window": float(window),
                        "sustained": float(sustained),
                        "units": units[first : first + chunk_size],
                    }
                )

    bar = _progress(len(jobs)) if progress else None
    rows: list[dict[str, Any]] = []
    if executor is None:
        for job, count in _merge_by_record(jobs):
            rows += _run_chunk(job)
            if bar is not None:
                bar.update(count)
    else:
        futures = [executor.submit(_run_chunk, job) for job in jobs]
        for future in futures:
            rows += future.result()
            if bar is not None:
                bar.update(1)
    if bar is not None:
        bar.close()
    rows.sort(key=lambda row: row["order"])
    for row in rows:
        del row["order"]
    frame = pandas.DataFrame(rows, columns=list(COLUMNS))
    for name in ("detected",):
        frame[name] = frame[name].astype(bool)
    return frame


class _Bar:
    """A stand-in for tqdm when it is not installed: silent."""

    def update(self, n: int) -> None:
        pass

    def close(self) -> None:
        pass


def _progress(total: int) -> Any:
    try:
        from tqdm import tqdm
    except ImportError:
        return _Bar()
    return tqdm(total=total, desc="mrfault.evaluate", unit="chunk")


@dataclass(frozen=True)
class EvaluationSummary:
    """The aggregated tables of an evaluation (see :func:`evaluate_summary`).

    Attributes
    ----------
    detection : pandas.DataFrame
        Per (rate, noise, mismatch, kind, delta_a): runs, detection probability, fraction
        detected within 0.5 s, median delay [s], kind right (first alarm sample and first
        event) and median size error.
    false_alarms : pandas.DataFrame
        Per (rate, noise, mismatch): healthy runs, their hours, false alarm events in them
        and per hour, and events raised before the onset of the fault runs. The hours are
        whole measured lengths, the decision stage's warm-up (0.5 s by default, when no
        alarm can be raised) included: per hour, the rates are a little low (by
        ``warmup / seconds``).
    smallest_reliable : pandas.DataFrame
        Per (rate, noise, mismatch, kind): the smallest |dA| detected in at least 90 % of
        its runs (NaN if none is).
    """

    detection: Any
    false_alarms: Any
    smallest_reliable: Any

    def to_markdown(self) -> str:
        """The three tables as markdown (no extra dependency).

        Returns
        -------
        str
            Three ``###`` sections, each a markdown table.
        """
        parts = [
            "### Detection per kind and size\n\n" + _markdown(self.detection),
            "### False alarms\n\n" + _markdown(self.false_alarms),
            "### Smallest |dA| detected in >= 90 % of runs\n\n"
            + _markdown(self.smallest_reliable),
        ]
        return "\n\n".join(parts) + "\n"


def _cell(value: Any) -> str:
    if isinstance(value, (float, np.floating)):
        return "-" if math.isnan(value) else f"{value:.4g}"
    return str(value)


def _markdown(frame: Any) -> str:
    names = list(frame.columns)
    lines = ["| " + " | ".join(names) + " |", "|" + "---|" * len(names)]
    for row in frame.itertuples(index=False):
        lines.append("| " + " | ".join(_cell(v) for v in row) + " |")
    return "\n".join(lines)


def evaluate_summary(frame: Any) -> EvaluationSummary:
    """Aggregate the rows of :func:`evaluate` into detection and false-alarm tables.

    Parameters
    ----------
    frame : pandas.DataFrame
        What :func:`evaluate` returned (or a selection of its rows).

    Returns
    -------
    EvaluationSummary
        ``.detection``, ``.false_alarms``, ``.smallest_reliable`` and ``.to_markdown()``.

    Raises
    ------
    InputError
        ``frame`` is not a DataFrame with evaluate's columns.
    """
    pandas = _require_pandas()
    if not isinstance(frame, pandas.DataFrame) or not set(COLUMNS) <= set(frame.columns):
        raise InputError(
            "`frame` must be the DataFrame returned by mrfault.evaluate", "frame",
            "not an evaluate DataFrame",
        )
    setting = ["rate", "noise", "mismatch"]
    faulty = frame[frame["kind"] != "healthy"].copy()
    faulty["prompt"] = faulty["detected"] & (faulty["delay"] <= PROMPT)
    detection = (
        faulty.groupby(setting + ["kind", "delta_a"], sort=True)
        .agg(
            runs=("detected", "size"),
            detection_probability=("detected", "mean"),
            within_0_5_s=("prompt", "mean"),
            median_delay=("delay", "median"),
            kind_right=("kind_right", lambda s: float(np.mean(s.astype(bool)))),
            event_kind_right=("event_kind_right", lambda s: float(np.mean(s.astype(bool)))),
            median_size_error=("delta_a_error", "median"),
        )
        .reset_index()
    )
    order = detection.assign(size=detection["delta_a"].abs())
    order = order.sort_values(setting + ["kind", "size"], kind="stable")
    detection = order.drop(columns="size").reset_index(drop=True)
    healthy = frame[frame["kind"] == "healthy"]
    keys = frame[setting].drop_duplicates().sort_values(setting)
    alarm_rows = []
    for key in keys.itertuples(index=False):
        mine = (healthy[setting] == list(key)).all(axis=1)
        theirs = (faulty[setting] == list(key)).all(axis=1)
        hours = float(healthy.loc[mine, "seconds"].sum()) / 3600.0
        events = int(healthy.loc[mine, "false_alarm_events"].sum())
        alarm_rows.append(
            dict(zip(setting, key))
            | {
                "healthy_runs": int(mine.sum()),
                "healthy_hours": hours,
                "false_alarm_events": events,
                "false_alarms_per_hour": events / hours if hours > 0 else math.nan,
                "pre_onset_events": int(faulty.loc[theirs, "false_alarm_events"].sum()),
            }
        )
    false_alarms = pandas.DataFrame(
        alarm_rows,
        columns=setting + ["healthy_runs", "healthy_hours", "false_alarm_events",
                           "false_alarms_per_hour", "pre_onset_events"],
    )
    reliable_rows = []
    for key, group in detection.groupby(setting + ["kind"], sort=True):
        good = group[group["detection_probability"] >= RELIABLE]
        smallest = float(good["delta_a"].abs().min()) if len(good) else math.nan
        row = dict(zip(setting + ["kind"], key))
        row["smallest_abs_delta_a"] = smallest
        reliable_rows.append(row)
    smallest_reliable = pandas.DataFrame(
        reliable_rows, columns=setting + ["kind", "smallest_abs_delta_a"]
    )
    return EvaluationSummary(detection, false_alarms, smallest_reliable)


def __dir__() -> list[str]:
    return sorted(__all__)
