"""Tests of ``mf.evaluate`` and ``mf.evaluate_summary``: the scenario grid and its metrics.

The grid is small: two seeded El Centro-like records (tests/synthetic.py) cut to 14 s,
a stiffness and a damping fault of the paper's size (|dA| = 0.2) on [5, 11) s, healthy
runs, docs/thresholds.md's sensor noise with one seed, at 1 kHz. It runs in this process,
in a ``ProcessPoolExecutor(2)`` and on a real ``dask.distributed.LocalCluster`` of two worker
processes, and the rows must be the same bits.
"""

from __future__ import annotations

import math
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

mf = pytest.importorskip("mrfault")
pd = pytest.importorskip("pandas", reason="mf.evaluate needs the extra mrfault[evaluate]")
from synthetic import el_centro_like  # noqa: E402

#: Two records of 14 s (seeded: the same samples every run).
RECORDS = [el_centro_like(seed=seed, duration=14.0) for seed in (1940, 1941)]
#: The record names as evaluate's `record` column shows them.
LABELS = ["synthetic_1940", "synthetic_1941"]
#: The paper's fault sizes (Section 4): far above the default threshold 0.025.
FAULTS = [("stiffness", -0.2), ("damping", 0.2)]
#: Fault window [s]: after the decision stage's 0.5 s warm-up and some quiet seconds.
ONSET, DURATION = 5.0, 6.0
GRID = dict(faults=FAULTS, seeds=1, onset=ONSET, duration=DURATION)

#: Delay bound of "detected promptly" for |dA| = 0.2: docs/thresholds.md's table measures
#: 0.25-0.29 s for such faults on real records (noisy, 1 kHz); the scoring itself allows up
#: to its window of 3 s. 1 s keeps a factor 3 of room for the synthetic records.
PROMPT_DELAY = 1.0
#: Size-error bound for |dA| = 0.2: docs/thresholds.md measures a median error of at most
#: 0.0003 on real records; the synthetic records' smaller motions leave larger errors, 0.02
#: is 10 % of dA.
SIZE_ERROR = 0.02
#: A fault of 0.2 raises the smoothed residual far above its healthy level (the demo shows
#: ratios of 5-50, tests/test_cli.py DETECTION_RATIO); 3 is a floor with room.
RMS_RATIO = 3.0


def _named(gm: mf.GroundMotion, name: str) -> mf.GroundMotion:
    return mf.GroundMotion(np.asarray(gm.accel), gm.dt, name)


NAMED = [_named(gm, name) for gm, name in zip(RECORDS, LABELS)]


@pytest.fixture(scope="module")
def local() -> pd.DataFrame:
    return mf.evaluate(NAMED, **GRID)


def test_one_row_per_scenario_with_every_column(local: pd.DataFrame) -> None:
    # 2 records x (healthy + 2 faults) x 1 noise x 1 seed x 1 rate x 1 plant
    assert len(local) == 2 * 3
    assert list(local.columns) == list(mf.evaluation.COLUMNS)
    assert list(local["record"]) == [LABELS[0]] * 3 + [LABELS[1]] * 3
    assert list(local["kind"]) == ["healthy", "stiffness", "damping"] * 2
    assert (local["onset"] == ONSET).all()
    assert (local["rate"] == 1000).all()


def test_the_paper_faults_are_detected_promptly_with_the_right_kind(local: pd.DataFrame) -> None:
    faulty = local[local["kind"] != "healthy"]
    assert faulty["detected"].all(), faulty
    assert (faulty["delay"] <= PROMPT_DELAY).all(), faulty["delay"]
    assert faulty["event_kind_right"].all()
    assert (faulty["delta_a_error"].abs() <= SIZE_ERROR).all(), faulty["delta_a_error"]
    assert (faulty["residual_rms_ratio"] >= RMS_RATIO).all(), faulty["residual_rms_ratio"]
    assert (faulty["false_alarm_events"] == 0).all()


def test_healthy_runs_raise_no_alarm(local: pd.DataFrame) -> None:
    healthy = local[local["kind"] == "healthy"]
    assert (healthy["false_alarm_events"] == 0).all()
    assert (healthy["false_alarm_samples"] == 0).all()
    assert not healthy["detected"].any()
    assert healthy["delay"].isna().all()


def test_the_same_arguments_give_the_same_rows_and_seeds_differ(local: pd.DataFrame) -> None:
    pd.testing.assert_frame_equal(mf.evaluate(NAMED, **GRID), local)
    other = mf.evaluate(NAMED, **{**GRID, "base_seed": 1})
    assert not (other["noise_seed"].to_numpy() == local["noise_seed"].to_numpy()).any()
    # common random numbers: a record's fault runs share its healthy run's noise
    for label in LABELS:
        assert local.loc[local["record"] == label, "noise_seed"].nunique() == 1


def test_the_summary_tables(local: pd.DataFrame) -> None:
    summary = mf.evaluate_summary(local)
    detection = summary.detection
    assert list(detection["kind"]) == ["damping", "stiffness"]
    assert (detection["detection_probability"] == 1.0).all()
    assert (detection["runs"] == 2).all()
    alarms = summary.false_alarms
    assert alarms["false_alarms_per_hour"].iloc[0] == 0.0
    # two healthy runs of 14 s (the measured record is t[-1] - t[0] = 14 s long)
    assert math.isclose(alarms["healthy_hours"].iloc[0], 2 * 14.0 / 3600.0, rel_tol=1e-9)
    assert set(summary.smallest_reliable["smallest_abs_delta_a"]) == {0.2}
    text = summary.to_markdown()
    assert "| damping | 0.2 |" in text and "false_alarms_per_hour" in text


def test_a_longer_grid_counts_every_axis() -> None:
    frame = mf.evaluate(
        NAMED[:1],
        faults=[("stiffness", -0.2)],
        healthy=False,
        noise=[None, {"x": 1e-4}],
        seeds=[3, 4],
        rates=(1000, 200),
        onset=ONSET,
        duration=DURATION,
        mismatch=[None, mf.IsolatorParams()],
    )
    assert len(frame) == 1 * 1 * 2 * 2 * 2 * 2
    assert set(frame["rate"]) == {1000, 200}
    assert set(frame["mismatch"]) == {0, 1}
    assert set(frame["seed"]) == {3, 4}
    # a "mismatch" equal to the model is no mismatch: the same rows
    same = frame[frame["mismatch"] == 0].drop(columns=["mismatch", "noise_seed"])
    twin = frame[frame["mismatch"] == 1].drop(columns=["mismatch", "noise_seed"])
    noiseless = (same["noise"] == 0).to_numpy()
    pd.testing.assert_frame_equal(
        same[noiseless].reset_index(drop=True), twin[noiseless].reset_index(drop=True)
    )


def test_an_arias_onset_is_inside_the_record() -> None:
    frame = mf.evaluate(NAMED[:1], faults=[], duration=DURATION)
    t0 = frame["onset"].iloc[0]
    assert 0.0 < t0 < 14.0
    accel = np.asarray(NAMED[0].accel)
    arias = np.cumsum(accel**2)
    assert arias[round(t0 / NAMED[0].dt)] >= 0.25 * arias[-1]


def test_a_process_pool_gives_the_same_rows(local: pd.DataFrame) -> None:
    with ProcessPoolExecutor(2) as pool:
        remote = mf.evaluate(NAMED, executor=pool, **GRID)
    pd.testing.assert_frame_equal(remote, local)


def test_a_dask_cluster_gives_the_same_rows(local: pd.DataFrame) -> None:
    distributed = pytest.importorskip(
        "distributed", reason="dask.distributed is not installed (extra mrfault[distributed])"
    )
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        remote = mf.evaluate(NAMED, executor=client.get_executor(), **GRID)
    pd.testing.assert_frame_equal(remote, local)


@pytest.mark.parametrize(
    "kwargs, error, name",
    [
        ({"records": []}, mf.InputError, "records"),
        ({"records": [1.5]}, mf.InputError, "records[0]"),
        ({"faults": [("shear", 0.1)]}, mf.InputError, "faults[0]"),
        ({"faults": [("stiffness", math.nan)]}, mf.ParameterError, "faults[0]"),
        ({"seeds": 0}, mf.ParameterError, "seeds"),
        ({"rates": (300,)}, mf.ParameterError, "rates"),
        ({"duration": -1.0}, mf.ParameterError, "duration"),
        ({"onset": "peak"}, mf.InputError, "onset"),
        ({"onset": 99.0}, mf.ParameterError, "onset"),
        ({"noise": [3]}, mf.InputError, "noise[0]"),
        ({"mismatch": ["stiff"]}, mf.InputError, "mismatch[0]"),
        ({"executor": object()}, mf.InputError, "executor"),
        ({"chunk_size": 0}, mf.ParameterError, "chunk_size"),
        ({"threshold": -1.0}, mf.ParameterError, "threshold"),
    ],
)
def test_bad_arguments_are_named(kwargs: dict, error: type, name: str) -> None:
    arguments = {"records": NAMED[:1], **GRID, **kwargs}
    with pytest.raises(error) as caught:
        mf.evaluate(**arguments)
    assert caught.value.name == name
    assert f"`{name.split('[')[0]}" in str(caught.value)


def test_a_progress_bar_does_not_change_the_rows(local: pd.DataFrame) -> None:
    pd.testing.assert_frame_equal(mf.evaluate(NAMED, progress=True, **GRID), local)


def test_without_pandas_the_error_says_which_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(__import__("sys").modules, "pandas", None)  # import pandas fails
    with pytest.raises(ImportError, match=r"mrfault\[evaluate\]"):
        mf.evaluate(NAMED[:1], **GRID)


def test_a_diverging_scenario_in_a_worker_raises_its_own_error() -> None:
    # dA = -0.2 of damping cancels the viscous damping and the plant diverges
    # (tests/test_errors.py, test_a_negative_damping_fault_diverges).
    strong = mf.GroundMotion(3.0 * np.asarray(NAMED[0].accel), NAMED[0].dt, "strong")
    with ProcessPoolExecutor(1) as pool, pytest.raises(mf.SimulationDiverged):
        mf.evaluate([strong], **{**GRID, "faults": [("damping", -0.2)]}, executor=pool)
