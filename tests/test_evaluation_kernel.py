"""``mf.evaluate`` through the core's fused sweep kernel against the scalar path.

The kernel (``_core._sweep``) runs plant, sensors, detector and decisions per step for
eight scenarios at a time and scores them in Rust; the scalar path is ``mf.simulate`` ->
``SensorNoise.measure`` -> ``mf.detect`` -> the NumPy scoring of
``mrfault.evaluation._score``. The rows must be the same bits, for a grid with healthy
runs, both fault kinds and several sizes, two seeds, a plant mismatch, two noise settings
(one of them none) and, at 200 Hz, scenarios the kernel leaves to the scalar path.
"""

from __future__ import annotations

import numpy as np
import pytest

mf = pytest.importorskip("mrfault")
pd = pytest.importorskip("pandas", reason="mf.evaluate needs the extra mrfault[evaluate]")
from mrfault import _core, evaluation  # noqa: E402
from synthetic import el_centro_like  # noqa: E402

_GM = el_centro_like(seed=1940, duration=14.0)
RECORD = mf.GroundMotion(np.asarray(_GM.accel), _GM.dt, "synthetic_1940")
GRID = dict(
    faults=[("stiffness", -0.2), ("stiffness", -0.05), ("damping", 0.2), ("damping", 0.05)],
    seeds=2,
    onset=5.0,
    duration=6.0,
    noise=[None, evaluation.DEFAULT_NOISE],
    mismatch=[None, mf.IsolatorParams(c=mf.IsolatorParams().c * 1.1)],
)


def _scalar(monkeypatch: pytest.MonkeyPatch, **kwargs: object) -> pd.DataFrame:
    with monkeypatch.context() as patch:
        patch.setattr(evaluation, "_USE_KERNEL", False)
        return mf.evaluate([RECORD], **kwargs)


def test_the_kernel_rows_equal_the_scalar_path_bit_for_bit(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    fused = mf.evaluate([RECORD], **GRID)
    scalar = _scalar(monkeypatch, **GRID)
    assert len(fused) == 5 * 2 * 2 * 2
    # The grid exercises the metrics: detections, delays, size errors.
    assert fused["detected"].any() and np.isfinite(fused["delta_a_error"]).any()
    pd.testing.assert_frame_equal(fused, scalar, check_exact=True)


def test_other_rates_take_the_scalar_path_with_the_same_rows(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    grid = dict(GRID, seeds=1, mismatch=[None], rates=[1000, 200])
    pd.testing.assert_frame_equal(
        mf.evaluate([RECORD], **grid), _scalar(monkeypatch, **grid), check_exact=True
    )


def test_every_dispatch_level_gives_the_same_metrics() -> None:
    noise = mf.SensorNoise(x=1e-4, v=1e-3, phi=1e3, seed=7)
    scenarios = [
        (None, fault, noise, 5.0, 6.0, 3.0, 0.5)
        for fault in (None, mf.Fault.stiffness(delta_a=-0.2, start=5.0, end=11.0),
                      mf.Fault.damping(delta_a=0.1, start=5.0, end=11.0))
    ]
    levels = _core._sweep_levels()
    assert levels[0] == "baseline"
    results = {level: _core._sweep(RECORD, scenarios, dispatch=level) for level in levels}
    baseline = results["baseline"]
    for level, metrics in results.items():
        assert [repr(m) for m in metrics] == [repr(m) for m in baseline], level


def test_bad_kernel_arguments_are_named() -> None:
    with pytest.raises(TypeError, match="dispatch"):
        _core._sweep(RECORD, [], dispatch="sse9")
    with pytest.raises(mf.ParameterError, match="threads"):
        _core._sweep(RECORD, [], threads=0)


@pytest.mark.parametrize("baseline", ["model", "learned"])
def test_the_glr_stage_through_the_kernel_equals_the_scalar_path(
    monkeypatch: pytest.MonkeyPatch, baseline: str
) -> None:
    # stage="glr": the integral rows in the kernel's lanes, the test per lane; the rows
    # must be the scalar path's (mf.detect(stage="glr") and _score), faulty and healthy.
    grid = dict(GRID, noise=[evaluation.DEFAULT_NOISE], mismatch=[None], stage="glr",
                baseline=baseline)
    fused = mf.evaluate([RECORD], **grid)
    scalar = _scalar(monkeypatch, **grid)
    assert len(fused) == 5 * 2
    assert (fused["kind"] == "healthy").sum() == 2
    # The grid exercises the GLR's metrics: detections with delays, the event's kind.
    assert fused["detected"].any() and np.isfinite(fused["delay"]).any()
    assert fused["event_kind_right"].fillna(False).astype(bool).any()
    pd.testing.assert_frame_equal(fused, scalar, check_exact=True)
    # ... and they are the GLR's, not the sequential stage's.
    sequential = mf.evaluate([RECORD], **dict(grid, stage="sequential", baseline="model"))
    assert not fused["delay"].equals(sequential["delay"])


def test_the_kernel_runs_the_glr_in_lanes_not_on_the_scalar_path() -> None:
    noise = mf.SensorNoise(x=1e-4, v=1e-3, phi=1e3, seed=7)
    scenarios = [
        (None, fault, noise, 5.0, 6.0, 3.0, 0.5)
        for fault in (None, mf.Fault.stiffness(delta_a=-0.05, start=5.0, end=11.0),
                      mf.Fault.damping(delta_a=0.05, start=5.0, end=11.0))
    ]
    for level in _core._sweep_levels():
        metrics = _core._sweep(RECORD, scenarios, stage="glr", dispatch=level)
        assert [m[-1] for m in metrics] == [False] * 3, level  # the path flag
        assert metrics[1][1] and metrics[2][1], metrics  # both faults detected
    with pytest.raises(mf.ParameterError, match="stage"):
        _core._sweep(RECORD, scenarios, stage="cusum")
    with pytest.raises(mf.ParameterError, match="false_alarm_interval"):
        _core._sweep(RECORD, scenarios, stage="glr", false_alarm_interval=0.5)


def test_evaluate_roc_sweeps_the_glr_false_alarm_interval() -> None:
    # With stage="glr" the ROC's thresholds are false_alarm_interval values: each point
    # is evaluate's grid at that interval.
    grid = dict(faults=[("stiffness", -0.05)], seeds=1, onset=5.0, duration=6.0,
                stage="glr")
    roc = mf.evaluate_roc([RECORD], [10.0, 1e5], **grid)
    assert sorted(roc["threshold"].unique()) == [10.0, 1e5]
    for interval in (10.0, 1e5):
        summary = mf.evaluate_summary(
            mf.evaluate([RECORD], false_alarm_interval=interval, **grid)
        )
        row = roc[roc["threshold"] == interval].iloc[0]
        alarms = summary.false_alarms.iloc[0]
        assert row["false_alarm_events"] == alarms["false_alarm_events"]
        assert row["median_delay"] == summary.detection["median_delay"].iloc[0]
    with pytest.raises(mf.InputError, match="false_alarm_interval"):
        mf.evaluate_roc([RECORD], [10.0], false_alarm_interval=100.0, **grid)
