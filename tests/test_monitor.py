"""The Monitor: samples in, decisions out. One update, a block, and the offline detect agree
once aligned (estimates, verdicts, events, validity), dropouts included; checkpoints
resume bit-identically; a zero control input changes nothing; the estimator takes its dt
from the detector."""

from __future__ import annotations

import pickle

import mrfault as mf
import numpy as np
import pytest
from synthetic import el_centro_like

#: The stream: 18 s of an El Centro-like record at 1 kHz, stiffness fault dA = -0.2 on
#: [5, 13) s (the paper's size; well above the default threshold 0.1).
FAULT = (-0.2, 5.0, 13.0)
#: Settling time of the estimate after an onset: two of its 1 s memories.
SETTLE = 2.0
#: Median estimate error once settled: the paper-size fault is sized within 0.02 on El
#: Centro (docs/method.md, section 7); the same bound here.
SIZE_TOLERANCE = 0.02
#: The streaming differentiator differs from the whole-record spline by O(rho^20) of the
#: slopes; measured about 1e-11 on such records (crates/mrfault-core/tests), 1e-9 leaves
#: a factor of 100 for the rounding of other records.
RESIDUAL_TOLERANCE = 1e-9
#: The estimates inherit that difference, divided by the regressors' energy: 1e-9 too.
ESTIMATE_TOLERANCE = 1e-9


@pytest.fixture(scope="module")
def sim() -> mf.Simulation:
    gm = el_centro_like(seed=2010, duration=18.0)
    return mf.simulate(gm, fault=mf.Fault.stiffness(*FAULT))


def gappy(x: np.ndarray) -> np.ndarray:
    """`x` with a 60-sample burst of dropouts (longer than the lag) and two single ones."""
    x = x.copy()
    x[3000:3060] = np.nan
    x[[7000, 9001]] = np.nan
    return x


def assert_agree(block: mf.Detection, offline: mf.Detection, lag: int) -> None:
    n = len(block)
    assert n == len(offline) - lag
    np.testing.assert_array_equal(block.valid, offline.valid[:n])
    np.testing.assert_array_equal(block.f_hat, offline.f_hat[:n])  # the same pipeline
    ok = block.valid
    assert np.max(np.abs(block.residual - offline.residual[:n])[ok]) <= RESIDUAL_TOLERANCE
    for name in ("stiffness", "damping"):
        a, b = getattr(block, name), getattr(offline, name)[:n]
        np.testing.assert_array_equal(np.isnan(a), np.isnan(b))
        finite = ~np.isnan(a)
        assert np.max(np.abs(a - b)[finite]) <= ESTIMATE_TOLERANCE, name
    np.testing.assert_array_equal(block.verdict, offline.verdict[:n])
    np.testing.assert_array_equal(block.alarm, offline.alarm[:n])


@pytest.mark.parametrize("dropouts", [False, True], ids=["clean", "dropouts"])
def test_update_update_many_and_detect_agree(sim: mf.Simulation, dropouts: bool) -> None:
    x = gappy(sim.x) if dropouts else sim.x
    offline = mf.detect(sim.t, x, sim.v, sim.phi)
    assert offline.dropped == (62 if dropouts else 0)
    mon = mf.Monitor()
    block = mon.update_many(x, sim.v, sim.phi)
    assert_agree(block, offline, mon.lag)
    # One sample at a time gives the same as the block, bit for bit.
    single = mf.Monitor()
    steps = [single.update(a, b, c) for a, b, c in zip(x, sim.v, sim.phi)]
    assert all(s is None for s in steps[: single.lag])
    decided = steps[single.lag :]
    assert [s.index for s in decided] == list(range(len(decided)))
    np.testing.assert_array_equal([s.residual for s in decided], block.residual)
    np.testing.assert_array_equal([s.valid for s in decided], block.valid)
    np.testing.assert_array_equal(
        [s.smoothed_residual for s in decided], block.smoothed_residual
    )
    assert np.isfinite(block.smoothed_residual).any()
    np.testing.assert_array_equal([int(s.verdict) for s in decided], block.verdict)
    assert all(isinstance(s.verdict, mf.Verdict) for s in decided)
    # Events: the same list from both monitors and the offline run (onsets match; the
    # streaming clock is index * dt, the offline one t[i], equal on this grid).
    for events in (mon.events, single.events, offline.events):
        assert [e.kind for e in events] == [e.kind for e in offline.events]
        np.testing.assert_allclose([e.start for e in events], [e.start for e in offline.events])


#: The columns ``update_many(signals=False)`` keeps, and the signals it leaves empty.
DECISION_COLUMNS = ("t", "residual", "smoothed_residual", "valid", "stiffness", "damping",
                    "verdict", "alarm")
SIGNAL_COLUMNS = ("f_hat", "y_hat", "y_hat_dot", "x_h", "y_h", "w_h", "w_hat", "w_hat_dot",
                  "w_h_dot")


@pytest.mark.parametrize("dropouts", [False, True], ids=["clean", "dropouts"])
def test_the_decisions_only_block_decides_the_same(sim: mf.Simulation, dropouts: bool) -> None:
    # The lighter block result of a DAQ loop: the same decisions and events, bit for bit,
    # block after block (odd block lengths, so that blocks end inside the warm-up, inside
    # the dropout burst and inside the alarm), with the signals' arrays left empty.
    x = gappy(sim.x) if dropouts else sim.x
    full, light = mf.Monitor(), mf.Monitor()
    for start in range(0, len(x), 977):
        block = slice(start, start + 977)
        a = full.update_many(x[block], sim.v[block], sim.phi[block])
        b = light.update_many(x[block], sim.v[block], sim.phi[block], signals=False)
        assert len(b) == len(a) == len(b.t)
        for name in DECISION_COLUMNS:
            np.testing.assert_array_equal(getattr(b, name), getattr(a, name), err_msg=name)
        for name in SIGNAL_COLUMNS:
            assert getattr(a, name).shape == (len(a),)
            assert getattr(b, name).shape == (0,), name
        assert b.events == a.events and b.dropped == a.dropped
    assert full.events == light.events and len(light.events) >= 1
    assert light.to_bytes() == full.to_bytes()  # the same state after the blocks


def test_the_fault_is_one_alarm_of_the_right_kind_and_size(sim: mf.Simulation) -> None:
    res = mf.detect(sim.t, sim.x, sim.v, sim.phi)
    delta_a, start, end = FAULT
    faults = [e for e in res.events if e.kind == mf.Verdict.STIFFNESS]
    assert len(faults) == 1, res.events
    (event,) = faults
    # Onset and clearing within two of the estimator's memories (1 s each: the least
    # squares forget exponentially, and the weights follow the shaking) of the fault's;
    # the event's size is the estimate at its last alarm sample, which is falling back
    # towards zero as the memory forgets the fault.
    assert start <= event.start <= start + SETTLE
    assert event.end is not None and end <= event.end <= end + SETTLE
    assert event.ci[0] <= event.delta_a <= event.ci[1]
    during = (sim.t >= start + SETTLE) & (sim.t < end)
    assert np.median(res.stiffness[during]) == pytest.approx(delta_a, abs=SIZE_TOLERANCE)
    assert not res.alarm[sim.t < start].any()


def test_a_zero_control_input_changes_nothing(sim: mf.Simulation) -> None:
    without = mf.detect(sim.t, sim.x, sim.v, sim.phi)
    with_u = mf.detect(sim.t, sim.x, sim.v, sim.phi, u=np.zeros_like(sim.t))
    np.testing.assert_array_equal(without.residual, with_u.residual)
    blocks = [
        mf.Monitor().update_many(sim.x, sim.v, sim.phi, u=u) for u in (None, np.zeros_like(sim.t))
    ]
    np.testing.assert_array_equal(blocks[0].residual, blocks[1].residual)
    np.testing.assert_array_equal(blocks[0].stiffness, blocks[1].stiffness)


@pytest.mark.parametrize("split", [0, 5, 20, 21, 6500, 9000])
def test_a_checkpointed_monitor_resumes_bit_identically(sim: mf.Simulation, split: int) -> None:
    x = gappy(sim.x)
    whole = mf.Monitor().update_many(x, sim.v, sim.phi)
    first = mf.Monitor()
    a = first.update_many(x[:split], sim.v[:split], sim.phi[:split])
    for resumed in (mf.Monitor.from_bytes(first.to_bytes()), pickle.loads(pickle.dumps(first))):
        b = resumed.update_many(x[split:], sim.v[split:], sim.phi[split:])
        for name in ("residual", "stiffness", "damping", "verdict", "valid"):
            joined = np.concatenate([getattr(a, name), getattr(b, name)])
            np.testing.assert_array_equal(joined, getattr(whole, name), err_msg=name)
        assert resumed.samples_seen == len(sim.t)


def test_the_estimator_takes_its_dt_from_the_detector(sim: mf.Simulation) -> None:
    # The same record decimated to 200 Hz: detect's estimates are the independent
    # reference's of tests/test_sequential.py built for dt = 5 ms (its filter and
    # forgetting factor); built for 1 ms (a five-fold shorter memory, a filter tuned to
    # another rate) it differs. The monitor's agree with detect's.
    from test_sequential import reference_estimates

    every = 5
    t, x, v, phi = (a[::every] for a in (sim.t, sim.x, sim.v, sim.phi))
    res = mf.detect(t, x, v, phi)
    right = reference_estimates(res, v, dt=5e-3)
    np.testing.assert_allclose(res.stiffness, right[0], rtol=0, atol=1e-9, equal_nan=True)
    wrong = reference_estimates(res, v, dt=1e-3)
    assert np.nanmax(np.abs(res.stiffness - wrong[0])) > 1e-3
    block = mf.Monitor(dt=5e-3).update_many(x, v, phi)
    n = len(block)
    np.testing.assert_allclose(block.stiffness, res.stiffness[:n], atol=1e-9, equal_nan=True)


def test_reset_forgets_samples_and_events(sim: mf.Simulation) -> None:
    mon = mf.Monitor()
    first = mon.update_many(sim.x, sim.v, sim.phi)
    assert mon.events
    mon.reset()
    assert mon.samples_seen == 0 and mon.events == []
    again = mon.update_many(sim.x, sim.v, sim.phi)
    np.testing.assert_array_equal(first.residual, again.residual)


def test_repr_and_attributes() -> None:
    mon = mf.Monitor(dt=5e-3, lag=10, threshold=0.05)
    assert (mon.dt, mon.lag) == (5e-3, 10)
    assert "Monitor(dt=0.005, lag=10" in repr(mon)
    assert mon.update(0.0, 0.0, 0.0) is None
    assert isinstance(mon.params, mf.IsolatorParams) and isinstance(mon.gains, mf.DetectorGains)
