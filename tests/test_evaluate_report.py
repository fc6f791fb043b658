"""The figures and tables of ``mrfault evaluate``'s report tell the fault kinds apart.

On a real grid the stiffness and damping detection curves often have equal values (both
1.0 from |dA| = 0.05, both 0 at 0.02): drawn on top of each other, one hid the other, and
the ROC hid damping +0.02 behind stiffness -0.02. The report's noise column showed the
index of the noise setting (0) instead of the setting.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

pd = pytest.importorskip("pandas")
pytest.importorskip("matplotlib")

from mrfault.cli import evaluate_report  # noqa: E402

SIZES = (0.02, 0.05, 0.1)
#: Equal for both kinds, as measured on the quick grid: never found at 0.02, always above.
PROBABILITIES = (0.0, 1.0, 1.0)


def _detection() -> pd.DataFrame:
    rows = []
    for kind, sign in (("stiffness", -1.0), ("damping", 1.0)):
        for size, p in zip(SIZES, PROBABILITIES):
            rows.append({"rate": 1000, "noise": 0, "mismatch": 0, "kind": kind,
                         "delta_a": sign * size, "runs": 3, "detection_probability": p})
    return pd.DataFrame(rows)


def _roc() -> pd.DataFrame:
    rows = []
    for threshold in (0.005, 0.01, 0.025):
        for kind, delta_a in (("stiffness", -0.02), ("damping", 0.02)):
            rows.append({"threshold": threshold, "rate": 1000, "noise": 0, "mismatch": 0,
                         "kind": kind, "delta_a": delta_a, "detection_probability": 0.0,
                         "false_alarms_per_hour": 0.0, "pre_onset_alarms_per_hour": 0.0,
                         "healthy_hours": 0.04, "pre_onset_hours": 0.01})
    return pd.DataFrame(rows)


def _curves(fig, axes_index: int = 0) -> dict[str, np.ndarray]:
    ax = fig.axes[axes_index]
    return {line.get_label(): np.asarray(line.get_ydata(), dtype=float)
            for line in ax.get_lines() if not line.get_label().startswith("_")}


def test_equal_detection_curves_are_drawn_apart() -> None:
    fig = evaluate_report.detection_figure(SimpleNamespace(detection=_detection()))
    curves = _curves(fig)
    stiffness, damping = curves["stiffness (1000 Hz)"], curves["damping (1000 Hz)"]
    gap = np.abs(stiffness - damping)
    assert np.all(gap > 0.5 * evaluate_report.DODGE_PROBABILITY)
    # ... and by no more than the dodge: the values stay readable.
    assert np.all(gap <= evaluate_report.DODGE_PROBABILITY + 1e-12)
    markers = {line.get_marker() for line in fig.axes[0].get_lines()}
    assert len(markers) == 2


def test_the_roc_shows_damping_plus_0_02() -> None:
    fig = evaluate_report.roc_figure(_roc())
    bottom = _curves(fig, axes_index=1)
    stiffness = bottom["stiffness -0.02 (1000 Hz)"]
    damping = bottom["damping +0.02 (1000 Hz)"]
    assert np.all(np.abs(stiffness - damping) > 0.5 * evaluate_report.DODGE_PROBABILITY)


def test_the_noise_column_shows_the_setting() -> None:
    assert evaluate_report.noise_label({"x": 1e-4, "v": 1e-3, "phi": 1e3}) == (
        "x 0.1 mm, v 1 mm/s, phi 1 kN"
    )
    assert evaluate_report.noise_label(None) == "none"
    assert evaluate_report.noise_label({"x": 0.0}) == "none"
    assert evaluate_report.noise_label({"phi_bias": 500.0}) == "phi_bias 0.5 kN"
    detection = _detection().assign(noise=[0, 1] * 3)
    summary = SimpleNamespace(detection=detection, false_alarms=detection.iloc[:1],
                              smallest_reliable=detection.iloc[:1])
    shown = evaluate_report.labelled_summary(summary, [None, {"x": 1e-4}])
    assert list(shown.detection["noise"]) == ["none", "x 0.1 mm"] * 3
    assert "| x 0.1 mm |" in shown.to_markdown()
