"""The report of ``mrfault evaluate``: its figures and its markdown.

Three figures, as a reader of a detector's evaluation expects them:

- ``detection_curve.png``: detection probability against |dA| per kind;
- ``delay_curve.png``: the median detection delay against |dA| per kind, with the
  quartiles of the detected runs as bars;
- ``roc.png``: the operating characteristic as the threshold moves: false alarms per
  hour (healthy runs, and the fault runs before their onsets) and the detection
  probability of each fault size, against the threshold.

Each is skipped (the function returns False) without matplotlib.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .common import DEMO_DPI

__all__ = [
    "delay_curve",
    "detection_curve",
    "detection_figure",
    "labelled_summary",
    "noise_label",
    "roc_curve",
    "roc_figure",
    "write_report",
]

#: Figure size [inch] of the three figures.
FIGURE_SIZE = (6.0, 4.0)

#: How far apart coinciding curves are drawn: detection probabilities by this much per
#: line (a twentieth of a tick, well below the 1/runs resolution of a small grid's
#: probabilities), delays' sizes by this fraction of the |dA| span. Without it the
#: stiffness and damping curves of equal values lie on one line and one hides the other.
DODGE_PROBABILITY = 0.015
DODGE_SIZE = 0.01

#: The noise settings' display: (key prefix, unit, factor from SI).
_NOISE_UNITS = (("phi", "kN", 1e-3), ("x", "mm", 1e3), ("v", "mm/s", 1e3))


def _pyplot() -> Any:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    return plt


def noise_label(setting: Any) -> str:
    """A noise setting of :func:`mrfault.evaluate` as a reader wants it:
    ``"x 0.1 mm, v 1 mm/s, phi 1 kN"`` for ``{"x": 1e-4, "v": 1e-3, "phi": 1e3}``,
    ``"none"`` for None or all zeros.

    Parameters
    ----------
    setting : dict, SensorNoise or None
        One entry of ``evaluate``'s ``noise`` list.

    Returns
    -------
    str
        The non-zero settings in display units (rms levels, biases, resolutions).
    """
    if setting is None:
        return "none"
    if hasattr(setting, "to_dict"):
        setting = setting.to_dict()
    parts = []
    for key, value in setting.items():
        if key == "seed" or not value:
            continue
        unit, factor = next(((u, f) for prefix, u, f in _NOISE_UNITS if key.startswith(prefix)),
                            ("", 1.0))
        parts.append(f"{key} {value * factor:g} {unit}".rstrip())
    return ", ".join(parts) if parts else "none"


def labelled_summary(summary: Any, noise: Any) -> Any:
    """``summary`` with its ``noise`` columns (indices into ``evaluate``'s ``noise``
    list) replaced by the settings themselves (:func:`noise_label`).

    Parameters
    ----------
    summary : EvaluationSummary
        What :func:`mrfault.evaluate_summary` returned.
    noise : sequence of dict, SensorNoise or None
        The ``noise`` list the evaluation ran with.

    Returns
    -------
    EvaluationSummary
        The same tables, the noise column readable.
    """
    from mrfault.evaluation import EvaluationSummary

    labels = [noise_label(setting) for setting in noise]

    def labelled(table: Any) -> Any:
        return table.assign(noise=[labels[int(i)] for i in table["noise"]])

    return EvaluationSummary(labelled(summary.detection), labelled(summary.false_alarms),
                             labelled(summary.smallest_reliable))


def _setting(frame: Any, rate: int, noise: int, mismatch: int) -> str:
    """The rate, and the noise setting and plant mismatch (indices into ``evaluate``'s
    lists) only where the frame has several."""
    parts = [f"{rate} Hz"]
    if frame["noise"].nunique() > 1:
        parts.append(f"noise setting {noise}")
    if frame["mismatch"].nunique() > 1:
        parts.append(f"plant mismatch {mismatch}")
    return ", ".join(parts)


def _label(frame: Any, kind: str, rate: int, noise: int, mismatch: int) -> str:
    return f"{kind} ({_setting(frame, rate, noise, mismatch)})"


def _style(kind: str) -> dict[str, str]:
    """Kinds often coincide: distinct markers and a dashed damping line keep both seen."""
    damping = kind == "damping"
    return {"marker": "s" if damping else "o", "linestyle": "--" if damping else "-"}


def _save(plt: Any, fig: Any, path: Path) -> None:
    fig.tight_layout()
    fig.savefig(path, dpi=DEMO_DPI)
    plt.close(fig)


def _dodge(index: int, count: int, step: float) -> float:
    """The offset of line ``index`` of ``count``: centred on zero, ``step`` apart."""
    return (index - (count - 1) / 2.0) * step


def detection_figure(summary: Any) -> Any:
    """Detection probability against |dA| per kind; None without matplotlib.

    Lines of equal values (a stiffness and a damping curve both at 1.0, say) are drawn
    :data:`DODGE_PROBABILITY` apart, with distinct markers, so that neither hides the other.

    Parameters
    ----------
    summary : EvaluationSummary
        What :func:`mrfault.evaluate_summary` returned.

    Returns
    -------
    matplotlib.figure.Figure or None
        The figure, or None without matplotlib.
    """
    plt = _pyplot()
    if plt is None:
        return None
    fig, ax = plt.subplots(figsize=FIGURE_SIZE)
    detection = summary.detection
    groups = list(detection.groupby(["kind", "rate", "noise", "mismatch"]))
    for i, (key, group) in enumerate(groups):
        group = group.assign(size=group["delta_a"].abs()).sort_values("size")
        shift = _dodge(i, len(groups), DODGE_PROBABILITY)
        ax.plot(group["size"], group["detection_probability"] + shift,
                label=_label(detection, *key), **_style(key[0]))
    ax.set_xlabel("|dA| [-]")
    ax.set_ylabel("detection probability")
    if len(groups) > 1:
        ax.set_ylabel(f"detection probability (curves {DODGE_PROBABILITY:g} apart)")
    ax.set_ylim(-0.08, 1.08)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def detection_curve(summary: Any, path: Path) -> bool:
    """Detection probability against |dA| per kind as a PNG; False without matplotlib."""
    fig = detection_figure(summary)
    if fig is None:
        return False
    _save(_pyplot(), fig, path)
    return True


def delay_curve(frame: Any, path: Path) -> bool:
    """Median delay of the detected runs against |dA| per kind, quartiles as bars; False
    without matplotlib or when no run was detected."""
    plt = _pyplot()
    detected = frame[(frame["kind"] != "healthy") & frame["detected"]]
    if plt is None or detected.empty:
        return False
    fig, ax = plt.subplots(figsize=FIGURE_SIZE)
    groups = list(detected.groupby(["kind", "rate", "noise", "mismatch"]))
    span = float(detected["delta_a"].abs().max() - detected["delta_a"].abs().min()) or 1.0
    for i, (key, group) in enumerate(groups):
        delays = group.assign(size=group["delta_a"].abs()).groupby("size")["delay"]
        median = delays.median()
        low = median - delays.quantile(0.25)
        high = delays.quantile(0.75) - median
        # Bars of the two kinds at one size side by side, not on top of each other.
        x = median.index.to_numpy() + _dodge(i, len(groups), DODGE_SIZE * span)
        ax.errorbar(x, median.values, yerr=[low.values, high.values],
                    capsize=3, label=_label(frame, *key), **_style(key[0]))
    # Only sizes with a detected run have a point.
    ax.set_xlabel("|dA| [-] (sizes never detected have no point)")
    ax.set_ylabel("detection delay [s] (median, quartiles)")
    ax.set_ylim(bottom=0.0)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    _save(plt, fig, path)
    return True


#: The x axis of the operating characteristic: what its ``threshold`` column holds.
THRESHOLD_LABEL = "threshold on |dA| [-]"


def roc_figure(roc: Any, swept: str = THRESHOLD_LABEL) -> Any:
    """The operating characteristic against the threshold: false alarms per healthy hour
    above, detection probability of each fault size below.

    The detection lines are drawn :data:`DODGE_PROBABILITY` apart, so that sizes with equal
    probabilities (stiffness -0.02 and damping +0.02, both never detected) stay visible.

    Parameters
    ----------
    roc : pandas.DataFrame
        What :func:`mrfault.roc_table` returned.
    swept : str, optional
        The x axis's label: what the ``threshold`` column holds (the GLR's sweep holds
        its ``false_alarm_interval``).

    Returns
    -------
    matplotlib.figure.Figure or None
        The figure; None without matplotlib or rows.
    """
    plt = _pyplot()
    if plt is None or roc is None or roc.empty:
        return None
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(6.0, 5.5))
    setting = ["rate", "noise", "mismatch"]
    for (rate, noise, mismatch), group in roc.groupby(setting):
        alarms = group.drop_duplicates("threshold").sort_values("threshold")
        where = _setting(roc, rate, noise, mismatch)
        top.plot(alarms["threshold"], alarms["false_alarms_per_hour"], marker="o",
                 label=f"{where}: healthy runs ({alarms['healthy_hours'].iloc[0]:.2f} h)")
        top.plot(alarms["threshold"], alarms["pre_onset_alarms_per_hour"], marker="s",
                 linestyle="--", label=f"{where}: before the onsets "
                 f"({alarms['pre_onset_hours'].iloc[0]:.2f} h)")
    sizes = roc.assign(size=roc["delta_a"].abs())
    lines = list(sizes.groupby(["kind", "size", "rate", "noise", "mismatch"], sort=True))
    for i, ((kind, _, rate, noise, mismatch), group) in enumerate(lines):
        group = group.sort_values("threshold")
        delta_a = group["delta_a"].iloc[0]
        shift = _dodge(i, len(lines), DODGE_PROBABILITY)
        bottom.plot(group["threshold"], group["detection_probability"] + shift, alpha=0.85,
                    label=f"{kind} {delta_a:+g} ({_setting(roc, rate, noise, mismatch)})",
                    **_style(kind))
    top.set_ylabel("false alarms per hour")
    peak = roc[["false_alarms_per_hour", "pre_onset_alarms_per_hour"]].max().max()
    top.set_ylim(bottom=-0.05 * max(1.0, float(peak)))
    top.legend(fontsize=8)
    bottom.set_ylabel("detection probability")
    if len(lines) > 1:
        bottom.set_ylabel(f"detection probability\n(lines {DODGE_PROBABILITY:g} apart)")
    bottom.set_ylim(-0.1, 1.1)
    bottom.set_xscale("log")
    # The thresholds themselves as ticks, written plainly (log ticks would crowd them).
    from matplotlib.ticker import FormatStrFormatter, NullFormatter

    bottom.set_xticks(sorted(roc["threshold"].unique()))
    bottom.xaxis.set_major_formatter(FormatStrFormatter("%g"))
    bottom.xaxis.set_minor_formatter(NullFormatter())
    bottom.set_xlabel(swept)
    bottom.legend(fontsize=8)
    for ax in (top, bottom):
        ax.grid(True, alpha=0.3)
    return fig


def roc_curve(roc: Any, path: Path, swept: str = THRESHOLD_LABEL) -> bool:
    """:func:`roc_figure` as a PNG; False without matplotlib or rows."""
    fig = roc_figure(roc, swept)
    if fig is None:
        return False
    _save(_pyplot(), fig, path)
    return True


def _roc_markdown(roc: Any) -> str:
    from mrfault.evaluation import _markdown

    shown = roc[["threshold", "rate", "kind", "delta_a", "runs", "detection_probability",
                 "within_0_5_s", "median_delay", "healthy_hours", "false_alarm_events",
                 "false_alarms_per_hour", "pre_onset_events", "pre_onset_alarms_per_hour"]]
    return _markdown(shown)


def write_report(out: Path, heading: str, grid: str, frame: Any, summary: Any,
                 roc: Any, roc_grid: str, noise: Any = (None,),
                 swept: str = THRESHOLD_LABEL) -> list[Path]:
    """``out/report.md`` with the tables and the figures drawn; returns the files
    written (the report last). ``noise`` is the evaluation's list of noise settings: the
    tables show them, not their indices; ``swept`` what the ROC's thresholds are."""
    written = []
    lines = [heading, "", grid, "", labelled_summary(summary, noise).to_markdown()]
    figures = [
        ("detection_curve.png", "detection probability against |dA|",
         lambda p: detection_curve(summary, p)),
        ("delay_curve.png", "detection delay against |dA|", lambda p: delay_curve(frame, p)),
    ]
    for name, alt, draw in figures:
        if draw(out / name):
            lines += [f"![{alt}]({name})", ""]
            written.append(out / name)
    if roc is not None:
        lines += ["### Operating characteristic (threshold swept)", "", roc_grid, "",
                  _roc_markdown(roc), ""]
        if roc_curve(roc, out / "roc.png", swept):
            alt = "false alarms and detection probability against the threshold"
            lines += [f"![{alt}](roc.png)", ""]
            written.append(out / "roc.png")
    (out / "report.md").write_text("\n".join(lines), encoding="utf-8")
    written.append(out / "report.md")
    return written
