"""Alarm thresholds calibrated on a healthy record for a stated false-alarm rate.

The decision stage raises an alarm of a kind when that kind's fault-size estimate
``theta`` has stayed above its threshold ``h`` long enough (a bounded CUSUM, see
docs/method.md). On a healthy structure ``theta`` is a smooth, zero-centred fluctuation
(model error and sensor noise through the smoothed least squares), and an alarm needs it
to *cross* ``h`` first. For a stationary Gaussian process of mean ``mu``, standard
deviation ``s`` and mean-crossing rate ``nu0``, Rice's formula gives the rate at which
``|theta|`` crosses ``h`` upwards:

    nu(h) = nu0 [exp(-(h - mu)^2 / (2 s^2)) + exp(-(h + mu)^2 / (2 s^2))]

:func:`calibrate` measures ``mu``, ``s`` and ``nu0`` of each kind's estimate on a healthy
(commissioning) record and solves ``nu(h) = false_alarms_per_hour / 3600``. An alarm
needs more than a crossing (the sequential test's confirmation, and an onset-anchored fit
above the threshold by three of its standard errors), so the rate of alarms is lower
still: the threshold errs on the quiet side. Tails heavier than Gaussian
(a record with one odd stretch) break that promise; the calibration record should be
long and representative, and ``min_threshold`` keeps a noise-free record from giving a
threshold below what model error on other records reaches.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ._core import Detection, detect
from ._errors import InputError, ParameterError

__all__ = ["ThresholdCalibration", "calibrate", "default_min_threshold"]

#: Seconds of determined healthy estimates below which no rate can be calibrated: the
#: estimate's memory (0.3 s) times ~30 independent stretches.
MIN_CALIBRATION_SECONDS = 10.0

#: Default floor of a calibrated threshold at 1 kHz and above: healthy, noise-free runs of
#: the default stage on the bundled PEER records reach |dA| of about 0.005
#: (docs/method.md); twice that. With noisy sensors it held at 1 kHz too: no false alarm
#: in 1 h of healthy noisy runs at 0.01 (benches/eval_calibration.py).
DEFAULT_MIN_THRESHOLD = 0.01


def default_min_threshold(dt: float) -> float:
    """The floor :func:`calibrate` uses for samples ``dt`` seconds apart when not told:
    ``0.01 * max(1, sqrt(dt / 1 ms))`` (0.022 at 200 Hz, 0.032 at 100 Hz).

    Why it grows: an estimate's noise is the smoothed equation error's over the samples
    of one memory, and fewer samples per memory leave it larger as ``sqrt(dt)``. Rice's
    formula on one healthy record misses this where the record is strongly shaken (its
    estimates are quieter than a weaker record's): measured at 200 Hz on 1 h of healthy
    noisy runs, thresholds of 0.01, 0.015 and 0.02 gave 7, 2 and 0 false alarms, and
    thresholds calibrated for 1 per hour with the 1 kHz floor gave 3.6 per hour.

    Parameters
    ----------
    dt : float
        The sampling step [s].

    Returns
    -------
    float
        The least threshold on ``|dA|``.

    Raises
    ------
    ParameterError
        If ``dt`` is not a finite number > 0.
    """
    if not (isinstance(dt, (int, float)) and math.isfinite(dt) and dt > 0):
        raise ParameterError(
            f"`dt` = {dt!r} is out of range: must be finite and > 0 [s]",
            "dt",
            _as_value(dt),
            "finite and > 0 [s]",
        )
    return DEFAULT_MIN_THRESHOLD * max(1.0, math.sqrt(dt / 1e-3))

KINDS = ("stiffness", "damping")


@dataclass(frozen=True)
class KindStatistics:
    """What the healthy record showed of one kind's estimate."""

    mean: float
    std: float
    crossing_rate: float  # mean up-crossings per second


@dataclass(frozen=True)
class ThresholdCalibration:
    """Thresholds for a false-alarm rate, from a healthy record (see :func:`calibrate`).

    Pass ``threshold=cal.thresholds`` to :func:`mrfault.detect` or :class:`mrfault.Monitor`
    together with the same decision options (``cal.options``).

    Attributes
    ----------
    thresholds : Mapping[str, float]
        ``{"stiffness": ..., "damping": ...}``: the alarm thresholds on ``|dA|``, each > 0.
    false_alarms_per_hour : float
        The rate they were solved for (an upper bound: an alarm needs more than a
        crossing).
    statistics : Mapping[str, KindStatistics]
        Per kind, the healthy estimate's mean, standard deviation and up-crossing rate.
    duration : float
        Seconds of determined estimates the calibration used.
    options : Mapping[str, Any]
        The decision options the estimates were computed with.

    Raises
    ------
    ParameterError
        If a threshold is missing or not > 0, or a kind has no statistics.
    """

    thresholds: Mapping[str, float]
    false_alarms_per_hour: float
    statistics: Mapping[str, KindStatistics]
    duration: float  # seconds of determined estimates used
    options: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for kind in KINDS:
            value = self.thresholds.get(kind) if isinstance(self.thresholds, Mapping) else None
            if not (isinstance(value, (int, float)) and value > 0):
                raise ParameterError(
                    f"`thresholds[{kind!r}]` = {value!r} is out of range: must be > 0",
                    f"thresholds[{kind!r}]",
                    _as_value(value),
                    "> 0",
                )
        for kind in KINDS:
            if kind not in self.statistics:
                raise ParameterError(
                    f"`statistics` has no entry for {kind!r}", "statistics", float("nan"), kind
                )

    def predicted_rate(self, kind: str, threshold: float) -> float:
        """Rice's up-crossing rate [per hour] of ``|theta|`` of ``kind`` above ``threshold``.

        Parameters
        ----------
        kind : {"stiffness", "damping"}
            Which estimate.
        threshold : float
            The level on ``|dA|``, >= 0.

        Returns
        -------
        float
            Up-crossings per hour predicted from the record's statistics.

        Raises
        ------
        ParameterError
            If ``kind`` is not ``"stiffness"`` or ``"damping"``, or ``threshold`` < 0.
        """
        if kind not in KINDS:
            raise ParameterError(
                f"`kind` = {kind!r} is not one of 'stiffness', 'damping'",
                "kind",
                float("nan"),
                "'stiffness' or 'damping'",
            )
        if not (isinstance(threshold, (int, float)) and threshold >= 0):
            raise ParameterError(
                f"`threshold` = {threshold!r} is out of range: must be >= 0",
                "threshold",
                _as_value(threshold),
                ">= 0",
            )
        return 3600.0 * _crossing_rate(self.statistics[kind], threshold)


def _as_value(value: Any) -> float:
    """The number an error reports as its value (NaN for a non-number)."""
    try:
        return float(value)
    except (TypeError, ValueError):
        return float("nan")


def _crossing_rate(stats: KindStatistics, h: float) -> float:
    s = max(stats.std, 1e-300)
    return stats.crossing_rate * (
        math.exp(-((h - stats.mean) ** 2) / (2 * s * s))
        + math.exp(-((h + stats.mean) ** 2) / (2 * s * s))
    )


def _statistics(theta: np.ndarray, dt: float) -> KindStatistics:
    mean = float(np.mean(theta))
    centred = theta - mean
    crossings = np.count_nonzero((centred[:-1] < 0.0) & (centred[1:] >= 0.0))
    return KindStatistics(
        mean=mean,
        std=float(np.std(theta)),
        crossing_rate=crossings / (len(theta) * dt),
    )


def _solve(stats: KindStatistics, rate_per_second: float) -> float:
    """The ``h`` where the crossing rate falls to ``rate_per_second`` (bisection: it
    decreases monotonically in ``h`` beyond ``|mean|``)."""
    low = abs(stats.mean)
    if _crossing_rate(stats, low) <= rate_per_second:
        return low
    high = low + stats.std
    while _crossing_rate(stats, high) > rate_per_second:
        high += stats.std
    for _ in range(100):
        mid = 0.5 * (low + high)
        if _crossing_rate(stats, mid) > rate_per_second:
            low = mid
        else:
            high = mid
    return high


def calibrate(
    t: Any,
    x: Any,
    v: Any,
    phi: Any,
    u: Any = None,
    *,
    false_alarms_per_hour: float = 0.1,
    min_threshold: float | None = None,
    **options: Any,
) -> ThresholdCalibration:
    """Thresholds for ``false_alarms_per_hour`` from a healthy record ``t, x, v, phi``.

    Parameters
    ----------
    t, x, v, phi, u
        A healthy measurement, as for :func:`mrfault.detect` (a commissioning record, or
        a stretch of monitoring data known to be healthy).
    false_alarms_per_hour : float, default 0.1
        The rate of false alarms to design for, > 0.
    min_threshold : float, optional
        The least threshold returned, >= 0; by default :func:`default_min_threshold` of
        the record's sampling step (0.01 at 1 kHz, 0.022 at 200 Hz).
    **options
        Decision options of :func:`mrfault.detect` (``params``, ``gains``, ``memory``,
        ``smoothing``, ...; not ``threshold``), kept in the result's ``options``.

    Returns
    -------
    ThresholdCalibration
        ``thresholds`` (a mapping ``{"stiffness": h_s, "damping": h_d}``), the healthy
        statistics they came from, and the seconds of record used.

    Raises
    ------
    ParameterError
        If ``false_alarms_per_hour`` is not > 0 or ``min_threshold`` not >= 0, or
        ``options`` holds ``threshold``.
    InputError
        If the record gives fewer than 10 s of determined estimates (too short or too
        quiet to calibrate on), besides what :func:`mrfault.detect` raises.
    """
    if not (isinstance(false_alarms_per_hour, (int, float)) and false_alarms_per_hour > 0):
        raise ParameterError(
            f"`false_alarms_per_hour` = {false_alarms_per_hour!r} is out of range: must be > 0",
            "false_alarms_per_hour",
            _as_value(false_alarms_per_hour),
            "> 0",
        )
    if min_threshold is not None and not (
        isinstance(min_threshold, (int, float)) and min_threshold >= 0
    ):
        raise ParameterError(
            f"`min_threshold` = {min_threshold!r} is out of range: must be >= 0",
            "min_threshold",
            _as_value(min_threshold),
            ">= 0",
        )
    if "threshold" in options:
        raise ParameterError(
            "`threshold` is what calibrate computes: leave it out of the options",
            "threshold",
            float("nan"),
            "not given",
        )
    res: Detection = detect(t, x, v, phi, u, **options)
    dt = float(res.t[1] - res.t[0])
    # Determined estimates after the warm-up: where the verdict is decided.
    decided = np.asarray(res.verdict) >= 0
    seconds = float(np.count_nonzero(decided)) * dt
    if seconds < MIN_CALIBRATION_SECONDS:
        raise InputError(
            f"`t`: the record gives {seconds:.1f} s of determined estimates, calibration "
            f"needs at least {MIN_CALIBRATION_SECONDS:.0f} s (a longer or stronger healthy "
            "record)",
            "t",
            "too short to calibrate on",
        )
    floor = default_min_threshold(dt) if min_threshold is None else float(min_threshold)
    statistics = {}
    thresholds = {}
    rate = false_alarms_per_hour / 3600.0
    for kind in KINDS:
        theta = np.asarray(getattr(res, kind))[decided]
        stats = _statistics(theta, dt)
        statistics[kind] = stats
        thresholds[kind] = max(floor, _solve(stats, rate))
    return ThresholdCalibration(
        thresholds=thresholds,
        false_alarms_per_hour=float(false_alarms_per_hour),
        statistics=statistics,
        duration=seconds,
        options=dict(options),
    )
