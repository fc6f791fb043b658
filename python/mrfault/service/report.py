"""The post-earthquake report: when a stretch of shaking (peak |v| above the monitor's
``report_trigger``) has been followed by 10 s of calm, a Markdown file with the peak and
residual displacement against the design displacement and the moat gap of the
configuration, the alarms raised, and a figure (hand-written SVG of the displacement
trend); listed in the ``reports`` table and linked from the dashboard.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from .runner import MonitorRunner

__all__ = ["QuakeReporter"]

#: Seconds of calm (|v| below the trigger) that end an earthquake.
CALM = 10.0
#: The figure's size [px].
WIDTH, HEIGHT = 720, 240


class QuakeReporter:
    """Watches the decided samples of one monitor for earthquakes and reports each."""

    def __init__(self, runner: MonitorRunner, directory: Path) -> None:
        self.runner = runner
        self.directory = directory
        self.start: float | None = None
        self.last_strong = -math.inf
        self.peak = 0.0

    def observe(self, t: np.ndarray, inputs: np.ndarray, rows: np.ndarray) -> None:
        """Take in decided times `t` and their inputs' rows in `inputs`."""
        ok = (rows >= 0) & (rows < len(inputs))
        if not ok.any():
            return
        t, xv = t[ok], inputs[rows[ok]]
        strong = np.abs(xv[:, 1]) > self.runner.cfg.report_trigger
        if strong.any():
            if self.start is None:
                self.start = float(t[np.argmax(strong)])
                self.peak = 0.0
            self.last_strong = float(t[strong][-1])
        if self.start is not None:
            x = xv[:, 0]
            finite = x[np.isfinite(x)]
            if finite.size:
                self.peak = max(self.peak, float(np.max(np.abs(finite))))
            if t[-1] - self.last_strong >= CALM:
                self.write(float(t[-1]))

    def flush(self) -> None:
        """Report a quake still running when the service stops."""
        if self.start is not None and self.runner.last_t is not None:
            self.write(self.runner.last_t)

    def write(self, end: float) -> Path:
        """Write the report of the quake from ``self.start`` to `end`."""
        assert self.start is not None
        r, start = self.runner, self.start
        self.start = None
        rows = r.store.trend(r.name, start - 5.0, end)
        t = np.array([row[1] for row in rows], dtype=float)
        x = np.array([np.nan if row[2] is None else row[2] for row in rows], dtype=float)
        residual = float(x[np.isfinite(x)][-1]) if np.isfinite(x).any() else math.nan
        events = [
            e for e in r.store.events(r.name) if e["raised"] >= start - 5.0 and e["raised"] <= end
        ]
        self.directory.mkdir(parents=True, exist_ok=True)
        stem = f"{r.name}-quake-{start:.3f}"
        svg = self.directory / f"{stem}.svg"
        svg.write_text(_figure(t, x, r.cfg.design_displacement, r.cfg.moat_gap))
        md = self.directory / f"{stem}.md"
        design, moat = r.cfg.design_displacement, r.cfg.moat_gap

        def against(value: float, limit: float | None) -> str:
            return "not configured" if limit is None else f"{value / limit:.0%} of {limit:.3f} m"

        lines = [
            f"# Earthquake report: monitor `{r.name}`",
            "",
            f"Shaking from t = {start:.3f} s to {end:.3f} s (|v| above {r.cfg.report_trigger} m/s, "
            f"then {CALM:.0f} s of calm).",
            "",
            "| quantity | value | design displacement | moat gap |",
            "|---|---|---|---|",
            f"| peak displacement | {self.peak:.4f} m | {against(self.peak, design)} | "
            f"{against(self.peak, moat)} |",
            f"| residual displacement | {residual:.4f} m | {against(abs(residual), design)} | "
            f"{against(abs(residual), moat)} |",
            "",
            f"## Alarms ({len(events)})",
            "",
        ]
        if events:
            lines += [
                "| kind | start [s] | raised [s] | end [s] | dA | 95 % interval |",
                "|---|---|---|---|---|---|",
            ]
            for e in sorted(events, key=lambda e: e["raised"]):
                end_text = "open" if e["end"] is None else f"{e['end']:.3f}"
                lines.append(
                    f"| {e['kind']} | {e['start']:.3f} | {e['raised']:.3f} | {end_text} | "
                    f"{_num(e['delta_a'])} | [{_num(e['ci_low'])}, {_num(e['ci_high'])}] |"
                )
        else:
            lines.append("None.")
        lines += ["", f"![displacement]({svg.name})", ""]
        md.write_text("\n".join(lines))
        r.store.add_report(r.name, start, end, str(md))
        return md


def _num(value: Any) -> str:
    return "-" if value is None else f"{value:.4f}"


def _y(value: float, span: float) -> float:
    """The figure's row of displacement `value` [m] on a half-height of `span`."""
    return HEIGHT / 2 - value / span * (HEIGHT / 2 - 10)


def _figure(t: np.ndarray, x: np.ndarray, design: float | None, moat: float | None) -> str:
    """The displacement trend with the design displacement and the moat gap, as SVG."""
    ok = np.isfinite(x)
    limits = [v for v in (design, moat) if v is not None]
    span = max([float(np.max(np.abs(x[ok]))) if ok.any() else 1e-3, *limits]) * 1.1
    t_lo, t_hi = (float(t[0]), float(t[-1])) if len(t) > 1 else (0.0, 1.0)

    def px(tt: float, xx: float) -> str:
        across = 40 + (tt - t_lo) / max(t_hi - t_lo, 1e-9) * (WIDTH - 50)
        return f"{across:.1f},{_y(xx, span):.1f}"

    path = " ".join(px(a, b) for a, b in zip(t[ok], x[ok]))
    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" '
        'font-family="sans-serif" font-size="11">',
        f'<rect width="{WIDTH}" height="{HEIGHT}" fill="white"/>',
        f'<polyline fill="none" stroke="#1f77b4" stroke-width="1.2" points="{path}"/>',
        f'<text x="4" y="14">x [m], t {t_lo:.1f}-{t_hi:.1f} s</text>',
    ]
    for value, colour, label in ((design, "#ff7f0e", "design"), (moat, "#d62728", "moat gap")):
        if value is not None:
            for sign in (1, -1):
                y = _y(sign * value, span)
                parts.append(
                    f'<line x1="40" x2="{WIDTH - 10}" y1="{y:.1f}" y2="{y:.1f}" '
                    f'stroke="{colour}" stroke-dasharray="4 3"/>'
                )
            parts.append(
                f'<text x="{WIDTH - 80}" y="{_y(value, span) - 3:.1f}" '
                f'fill="{colour}">{label}</text>'
            )
    parts.append("</svg>")
    return "\n".join(parts)
