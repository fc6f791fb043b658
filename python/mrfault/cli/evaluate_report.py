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

__all__ = ["delay_curve", "detection_curve", "roc_curve", "write_report"]

#: Figure size [inch] of the three figures.
FIGURE_SIZE = (6.0, 4.0)


def _pyplot() -> Any:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    return plt


def _setting(frame: Any, rate: int, noise: int, mismatch: int) -> str:
    """The rate, and the noise setting and plant mismatch (indices into ``evaluate``'s
    lists) only where the frame has several: "noise 0" read as no noise."""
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


def detection_curve(summary: Any, path: Path) -> bool:
    """Detection probability against |dA| per kind as a PNG; False without matplotlib."""
    plt = _pyplot()
    if plt is None:
        return False
    fig, ax = plt.subplots(figsize=FIGURE_SIZE)
    detection = summary.detection
    for key, group in detection.groupby(["kind", "rate", "noise", "mismatch"]):
        group = group.assign(size=group["delta_a"].abs()).sort_values("size")
        ax.plot(
            group["size"],
            group["detection_probability"],
            label=_label(detection, *key),
            **_style(key[0]),
        )
    ax.set_xlabel("|dA| [-]")
    ax.set_ylabel("detection probability")
    ax.set_ylim(-0.05, 1.05)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    _save(plt, fig, path)
    return True


def delay_curve(frame: Any, path: Path) -> bool:
    """Median delay of the detected runs against |dA| per kind, quartiles as bars; False
    without matplotlib or when no run was detected."""
    plt = _pyplot()
    detected = frame[(frame["kind"] != "healthy") & frame["detected"]]
    if plt is None or detected.empty:
        return False
    fig, ax = plt.subplots(figsize=FIGURE_SIZE)
    for key, group in detected.groupby(["kind", "rate", "noise", "mismatch"]):
        delays = group.assign(size=group["delta_a"].abs()).groupby("size")["delay"]
        median = delays.median()
        low = median - delays.quantile(0.25)
        high = delays.quantile(0.75) - median
        ax.errorbar(
            median.index,
            median.values,
            yerr=[low.values, high.values],
            capsize=3,
            label=_label(frame, *key),
            **_style(key[0]),
        )
    # Only sizes with a detected run have a point.
    ax.set_xlabel("|dA| [-] (sizes never detected have no point)")
    ax.set_ylabel("detection delay [s] (median, quartiles)")
    ax.set_ylim(bottom=0.0)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    _save(plt, fig, path)
    return True


def roc_curve(roc: Any, path: Path) -> bool:
    """The operating characteristic against the threshold: false alarms per healthy hour
    above, detection probability of each fault size below; False without matplotlib."""
    plt = _pyplot()
    if plt is None or roc is None or roc.empty:
        return False
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(6.0, 5.5))
    setting = ["rate", "noise", "mismatch"]
    for (rate, noise, mismatch), group in roc.groupby(setting):
        alarms = group.drop_duplicates("threshold").sort_values("threshold")
        where = _setting(roc, rate, noise, mismatch)
        top.plot(
            alarms["threshold"],
            alarms["false_alarms_per_hour"],
            marker="o",
            label=f"{where}: healthy runs ({alarms['healthy_hours'].iloc[0]:.2f} h)",
        )
        top.plot(
            alarms["threshold"],
            alarms["pre_onset_alarms_per_hour"],
            marker="s",
            linestyle="--",
            label=f"{where}: before the onsets ({alarms['pre_onset_hours'].iloc[0]:.2f} h)",
        )
    sizes = roc.assign(size=roc["delta_a"].abs())
    lines = sizes.groupby(["kind", "size", "rate", "noise", "mismatch"], sort=True)
    for (kind, _, rate, noise, mismatch), group in lines:
        group = group.sort_values("threshold")
        delta_a = group["delta_a"].iloc[0]
        bottom.plot(
            group["threshold"],
            group["detection_probability"],
            alpha=0.85,
            label=f"{kind} {delta_a:+g} ({_setting(roc, rate, noise, mismatch)})",
            **_style(kind),
        )
    top.set_ylabel("false alarms per hour")
    peak = roc[["false_alarms_per_hour", "pre_onset_alarms_per_hour"]].max().max()
    top.set_ylim(bottom=-0.05 * max(1.0, float(peak)))
    top.legend(fontsize=8)
    bottom.set_ylabel("detection probability")
    bottom.set_ylim(-0.05, 1.05)
    bottom.set_xscale("log")
    # The thresholds themselves as ticks, written plainly (log ticks would crowd them).
    from matplotlib.ticker import FormatStrFormatter, NullFormatter

    bottom.set_xticks(sorted(roc["threshold"].unique()))
    bottom.xaxis.set_major_formatter(FormatStrFormatter("%g"))
    bottom.xaxis.set_minor_formatter(NullFormatter())
    bottom.set_xlabel("threshold on |dA| [-]")
    bottom.legend(fontsize=8)
    for ax in (top, bottom):
        ax.grid(True, alpha=0.3)
    _save(plt, fig, path)
    return True


def _roc_markdown(roc: Any) -> str:
    from mrfault.evaluation import _markdown

    shown = roc[
        [
            "threshold",
            "rate",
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
            "pre_onset_alarms_per_hour",
        ]
    ]
    return _markdown(shown)


def write_report(
    out: Path, heading: str, grid: str, frame: Any, summary: Any, roc: Any, roc_grid: str
) -> list[Path]:
    """``out/report.md`` with the tables and the figures drawn; returns the files
    written (the report last)."""
    written = []
    lines = [heading, "", grid, "", summary.to_markdown()]
    figures = [
        (
            "detection_curve.png",
            "detection probability against |dA|",
            lambda p: detection_curve(summary, p),
        ),
        ("delay_curve.png", "detection delay against |dA|", lambda p: delay_curve(frame, p)),
    ]
    for name, alt, draw in figures:
        if draw(out / name):
            lines += [f"![{alt}]({name})", ""]
            written.append(out / name)
    if roc is not None:
        lines += [
            "### Operating characteristic (threshold swept)",
            "",
            roc_grid,
            "",
            _roc_markdown(roc),
            "",
        ]
        if roc_curve(roc, out / "roc.png"):
            alt = "false alarms and detection probability against the threshold"
            lines += [f"![{alt}](roc.png)", ""]
            written.append(out / "roc.png")
    (out / "report.md").write_text("\n".join(lines), encoding="utf-8")
    written.append(out / "report.md")
    return written
