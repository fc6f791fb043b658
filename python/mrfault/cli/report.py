"""What the commands print and write besides their signals: the demo's table (the
residual's statistics per window and the estimates), the summary of ``mrfault identify``,
and the alarm events of ``mrfault detect``."""

from __future__ import annotations

import math as _math
from typing import Any as _Any
from typing import NamedTuple as _NamedTuple

import numpy as _np

from .common import ESTIMATE_SETTLE, EVENT_COLUMNS, PROG

__all__ = [
    "FigureRow",
    "estimate_summary",
    "event_lines",
    "event_rows",
    "fmt",
    "identify_summary",
    "print_demo_report",
    "window_stats",
    "write_events",
]


class FigureRow(_NamedTuple):
    """One figure of the demo: its label, fault and the numbers the table prints."""

    label: str
    kind: str
    delta_a: float
    stats: list[tuple[str, str, float, float]]
    force_ratio: float
    estimate: tuple[float, float, str]


def window_stats(t: _Any, r: _Any, start: float, end: float) -> list[tuple[str, str, float, float]]:
    """(name, interval, rms, max|r|) of ``r`` before, during and after ``[start, end)``.

    An empty window gives NaN (printed as ``-``).
    """
    t = _np.asarray(t, dtype=float)
    r = _np.asarray(r, dtype=float)
    t_last = float(t[-1]) if t.size else 0.0
    masks = (
        ("before", f"[0, {start:g})", t < start),
        ("during", f"[{start:g}, {end:g})", (t >= start) & (t < end)),
        ("after", f"[{end:g}, {t_last:g}]", t >= end),
    )
    out = []
    for name, interval, mask in masks:
        seg = r[mask]
        if seg.size:
            rms = float(_np.sqrt(_np.mean(seg**2)))
            out.append((name, interval, rms, float(_np.max(_np.abs(seg)))))
        else:
            out.append((name, interval, _math.nan, _math.nan))
    return out


def fmt(x: float, spec: str = ".3e") -> str:
    """``x`` formatted, or ``-`` when it is not finite (an empty window, no estimate)."""
    return "-" if not _math.isfinite(x) else format(x, spec)


def estimate_summary(
    mf: _Any, sim: _Any, res: _Any, start: float, end: float
) -> tuple[float, float, str]:
    """Median estimated stiffness and damping dA, and the most common verdict, over the
    fault window ``[start, end)`` once the estimator has settled (``ESTIMATE_SETTLE``).

    NaN and ``"-"`` when no sample of that part of the window has an estimate.
    """
    est = res  # the detection carries the estimates, made with its own dt
    t = _np.asarray(sim.t)
    late = (t >= start + ESTIMATE_SETTLE) & (t < end)
    if not _np.any(late):
        return _math.nan, _math.nan, "-"
    codes, counts = _np.unique(est.verdict[late], return_counts=True)
    verdict = mf.Verdict(int(codes[_np.argmax(counts)])).name.lower()
    return _median(est.stiffness[late]), _median(est.damping[late]), verdict


def _median(values: _Any) -> float:
    """The median of the finite values; NaN (without numpy's warning) if there are none."""
    values = _np.asarray(values, dtype=float)
    finite = values[_np.isfinite(values)]
    return float(_np.median(finite)) if finite.size else _math.nan


def print_demo_report(
    name: str, dt: float, start: float, end: float, rows: list[FigureRow], note: str = ""
) -> None:
    """The demo's table: per figure, the residual before, during and after the fault, the
    force estimate's error, then the fault estimator's summary."""
    print(
        f"{PROG} demo: {name}, paper parameters and gains, dt = {dt:g} s, "
        f"fault window [{start:g}, {end:g}) s"
    )
    if note:
        print(note)
    print()
    head = (
        f"{'figure / fault':<24} {'window':<22} {'rms r [1/s]':>12} {'max|r| [1/s]':>13} "
        f"{'rms/before':>11}   max|f-f_hat|/max|f|"
    )
    print(head)
    print("-" * len(head))
    for row in rows:
        title = f"{row.label}  {row.kind} {row.delta_a:+g}"
        rms_before = row.stats[0][2]
        for k, (window, interval, rms, rmax) in enumerate(row.stats):
            ratio = rms / rms_before if rms_before > 0 else _math.nan
            line = (
                f"{title if k == 0 else '':<24} {window + ' ' + interval:<22} "
                f"{fmt(rms):>12} {fmt(rmax):>13} {fmt(ratio, '.3g'):>11}   "
                f"{fmt(row.force_ratio) if k == 0 else ''}"
            )
            print(line.rstrip())
    print()
    print(
        "fault estimator (beyond the paper): median estimated dA and the verdict over the "
        f"last {end - start - ESTIMATE_SETTLE:g} s of the fault"
    )
    for row in rows:
        stiffness, damping, verdict = row.estimate
        print(
            f"  {row.label}  {row.kind} {row.delta_a:+g}: stiffness dA {fmt(stiffness, '+.3f')}, "
            f"damping dA {fmt(damping, '+.3f')}, verdict {verdict}"
        )


def identify_summary(ident: _Any, source: str, output: _Any) -> str:
    """What ``mrfault identify`` prints: the fit (:func:`mrfault.calibration.summary`:
    parameters, standard errors, rms and relative force error, warnings), why these
    parameters were fitted, whether it converged, how far the record excited the
    hysteresis, and where the JSON went (``output`` None: nowhere)."""
    from mrfault import calibration

    if output is None:
        where = "nowhere (unreliable fit)"
    else:
        where = "standard output" if output == "-" else output
    status = "converged" if ident.converged else "did NOT converge"
    lines = [
        f"{PROG} identify: {source}",
        calibration.summary(ident),
        f"chosen: {ident.choice}",
        f"fit {status}; excitation max|w|/w0 = {ident.excitation:.3g}, "
        f"condition number {ident.condition_number:.3g}, "
        f"force error {ident.noise_ratio:.3g} times the sensors' noise",
        f"{len(ident.warnings)} warning(s); parameters written to {where}",
    ]
    return "\n".join(lines)


def _kind(alarm: _Any) -> str:
    kind = alarm.kind
    return kind.name.lower() if hasattr(kind, "name") else str(kind)


def event_rows(events: _Any) -> list[list[str]]:
    """The cells of each alarm event, in the order of ``EVENT_COLUMNS``; an open alarm's
    end is empty. Numbers in ``repr`` form (round-trip)."""
    rows = []
    for alarm in events:
        low, high = alarm.ci
        end = "" if alarm.end is None else repr(float(alarm.end))
        rows.append(
            [
                _kind(alarm),
                repr(float(alarm.start)),
                end,
                repr(float(alarm.delta_a)),
                repr(float(low)),
                repr(float(high)),
                repr(float(alarm.raised)),
            ]
        )
    return rows


def write_events(dest: str, events: _Any) -> int:
    """Write the alarm events as CSV (header from ``EVENT_COLUMNS``) to ``dest`` (a path, or
    ``"-"`` for standard output); returns the number of events."""
    import sys

    header = ",".join(f"{n} [{u}]" if u else n for n, u in EVENT_COLUMNS)
    rows = event_rows(events)
    text = "\n".join([header, *(",".join(row) for row in rows)]) + "\n"
    if dest == "-":
        sys.stdout.write(text)
        sys.stdout.flush()
    else:
        with open(dest, "w", encoding="utf-8", newline="") as handle:
            handle.write(text)
    return len(rows)


def event_lines(events: _Any) -> list[str]:
    """A short table of the alarm events for the terminal (``no alarm`` if there is none)."""
    events = list(events)
    if not events:
        return ["no alarm"]
    lines = [f"{len(events)} alarm event(s):"]
    for alarm in events:
        low, high = alarm.ci
        end = "open" if alarm.end is None else f"{alarm.end:.3f} s"
        lines.append(
            f"  {_kind(alarm):<9} from {alarm.start:.3f} s (raised at {alarm.raised:.3f} s) "
            f"to {end}: dA {alarm.delta_a:+.3f} "
            f"(95 % interval {low:+.3f} .. {high:+.3f})"
        )
    return lines


def __dir__() -> list[str]:
    return sorted(__all__)
