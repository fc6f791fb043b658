"""Operating characteristic: detection against false alarms as the threshold moves.

A threshold is a trade: lower, and smaller faults are found sooner, at the cost of more
false alarms on a healthy building. :func:`evaluate_roc` runs the same scenario grid as
:func:`mrfault.evaluate` once per threshold and sets, side by side, each fault size's
detection probability and each setting's false alarms per healthy hour: the receiver
operating characteristic (ROC) of the detector on those records. :func:`roc_table` does
the same from grids already run (one DataFrame of :func:`mrfault.evaluate` per threshold),
so a report can reuse the grid it ran at its own threshold.

Imported as ``mrfault.roc``; re-exported as ``mf.evaluate_roc`` and ``mf.roc_table``.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterable, Mapping
from typing import Any

from ._errors import InputError, ParameterError
from .evaluation import COLUMNS, evaluate, evaluate_summary

__all__ = ["ROC_COLUMNS", "evaluate_roc", "roc_table"]

#: The grid setting a row of the ROC belongs to (as in evaluate_summary's tables).
_SETTING = ["rate", "noise", "mismatch"]

#: Columns of the table, in order.
ROC_COLUMNS = (
    "threshold",
    *_SETTING,
    "kind",
    "delta_a",
    "runs",
    "detection_probability",
    "within_0_5_s",
    "median_delay",
    "healthy_hours",
    "false_alarm_events",
    "false_alarms_per_hour",
    "pre_onset_events",
    "pre_onset_hours",
    "pre_onset_alarms_per_hour",
)


def _thresholds(thresholds: Any) -> list[float]:
    """The thresholds as a sorted list of distinct finite positive floats."""
    if isinstance(thresholds, (str, bytes)) or not isinstance(thresholds, Iterable):
        raise InputError(
            f"`thresholds` must be a list of thresholds on |dA|, got {thresholds!r}",
            "thresholds",
            "not a list",
        )
    values = []
    for value in thresholds:
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise InputError(
                f"`thresholds` has {value!r}: each must be a number", "thresholds",
                "not a number",
            )
        value = float(value)
        if not (math.isfinite(value) and value > 0.0):
            raise ParameterError(
                f"`thresholds` has {value!r}: each must be finite and > 0",
                "thresholds",
                value,
                "finite and > 0",
            )
        values.append(value)
    if not values:
        raise InputError("`thresholds` is empty: give at least one", "thresholds", "empty")
    return sorted(set(values))


def roc_table(frames: Mapping[float, Any]) -> Any:
    """The ROC from grids already run, one per threshold.

    Parameters
    ----------
    frames : dict of float -> pandas.DataFrame
        For each threshold, what :func:`mrfault.evaluate` returned with that
        ``threshold=`` (the same grid each time, healthy runs included).

    Returns
    -------
    pandas.DataFrame
        One row per (threshold, rate, noise, mismatch, kind, delta_a), sorted so, with the
        columns of ``ROC_COLUMNS``: the fault's runs, detection probability, share
        detected within 0.5 s and median delay [s] (as in
        :func:`mrfault.evaluate_summary`), and the setting's healthy hours, false alarm
        events in them and false alarms per hour, and the same before the onsets of its
        fault runs (events raised before them, hours from the start to the onsets, per
        hour). Both hours include the decision stage's warm-up, when no alarm can be
        raised, so that the rates per hour are a little low: by ``warmup / onset`` before
        an onset (19 % for a 0.5 s warm-up and an onset at 2.6 s).

    Raises
    ------
    InputError
        ``frames`` is not such a mapping, or a frame has no healthy run.
    ParameterError
        A threshold is not finite and > 0.
    """
    from .evaluation import _require_pandas

    pandas = _require_pandas()
    if not isinstance(frames, Mapping) or not frames:
        raise InputError(
            "`frames` must be a non-empty dict of threshold -> mrfault.evaluate DataFrame",
            "frames",
            "not a dict of frames",
        )
    _thresholds(list(frames))
    parts = []
    for threshold in sorted(frames):
        frame = frames[threshold]
        if not isinstance(frame, pandas.DataFrame) or not set(COLUMNS) <= set(frame.columns):
            raise InputError(
                f"`frames`[{threshold!r}] must be the DataFrame returned by mrfault.evaluate",
                "frames",
                "not an evaluate DataFrame",
            )
        if not (frame["kind"] == "healthy").any():
            raise InputError(
                f"`frames`[{threshold!r}] has no healthy run: false alarms per hour need "
                "them (evaluate(..., healthy=True))",
                "frames",
                "no healthy run",
            )
        summary = evaluate_summary(frame)
        detection = summary.detection[
            _SETTING + ["kind", "delta_a", "runs", "detection_probability", "within_0_5_s",
                        "median_delay"]
        ]
        alarms = summary.false_alarms[
            _SETTING + ["healthy_hours", "false_alarm_events", "false_alarms_per_hour",
                        "pre_onset_events"]
        ]
        merged = detection.merge(alarms, on=_SETTING, how="left")
        # The fault runs' time before their onsets: false alarms there count too.
        faulty = frame[frame["kind"] != "healthy"]
        before = (faulty.groupby(_SETTING)["onset"].sum() / 3600.0).rename("pre_onset_hours")
        merged = merged.merge(before.reset_index(), on=_SETTING, how="left")
        merged["pre_onset_alarms_per_hour"] = (
            merged["pre_onset_events"] / merged["pre_onset_hours"]
        )
        merged.insert(0, "threshold", float(threshold))
        parts.append(merged)
    table = pandas.concat(parts, ignore_index=True)
    return table[list(ROC_COLUMNS)]


def evaluate_roc(records: Any, thresholds: Iterable[float], **evaluate_options: Any) -> Any:
    """Run :func:`mrfault.evaluate`'s grid once per threshold and return the ROC.

    Parameters
    ----------
    records : list
        As for :func:`mrfault.evaluate`.
    thresholds : list of float
        The setting swept, each finite and > 0; duplicates run once. For the sequential
        stage (the default) thresholds on |dA| (both kinds); with ``stage="glr"`` the
        GLR's ``false_alarm_interval`` [s] (each > 1), the mean time between false alarms
        its thresholds are derived from (docs/decision-stages.md, eq G2).
    **evaluate_options
        Any other argument of :func:`mrfault.evaluate` (``faults``, ``noise``, ``seeds``,
        ``rates``, ``executor``, decision options, ``stage``...), the same for every
        threshold; ``healthy`` must stay True (the false-alarm runs) and the swept
        setting (``threshold``, or ``false_alarm_interval`` with ``stage="glr"``) is this
        function's to set.

    Returns
    -------
    pandas.DataFrame
        :func:`roc_table` of the runs.

    Raises
    ------
    ParameterError, InputError
        A bad threshold, the swept setting or ``healthy=False`` given, or what
        :func:`mrfault.evaluate` raises.
    """
    chosen = _thresholds(thresholds)
    swept = "false_alarm_interval" if evaluate_options.get("stage") == "glr" else "threshold"
    if swept in evaluate_options:
        raise InputError(
            f"`{swept}` is set by `thresholds`: give the list there", swept,
            "set by thresholds",
        )
    if evaluate_options.get("healthy", True) is not True:
        raise InputError(
            "`healthy` must be True: false alarms per hour need the healthy runs",
            "healthy",
            "must be True",
        )
    frames = {h: evaluate(records, **{swept: h}, **evaluate_options) for h in chosen}
    return roc_table(frames)


def __dir__() -> list[str]:
    return sorted(__all__)
