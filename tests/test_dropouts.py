"""Sensor dropouts in the streaming Detector: a non-finite sample is held, then bridged by
linear interpolation once a valid sample arrives, counted (``dropped_samples``), flagged
(``last_output_valid``, ``update_many(..., return_valid=True)``), and forgotten.

The stream is 30 s of the seeded El Centro-like record of tests/synthetic.py at 1 kHz with
a stiffness fault dA = -0.2 from 12 s to 18 s; the healthy residual floor is its rms over
the first 12 s.
"""

from __future__ import annotations

import mrfault as mf
import numpy as np
import pytest
from synthetic import el_centro_like

DT = 1e-3
FAULT = (12.0, 18.0)
#: A 50-sample burst at t = 5 s, in the strong phase of the record (2 s to 8 s).
BURST = (5000, 5050)
#: lag >= the burst: every missing sample is interpolated before the observer takes it in.
BRIDGING_LAG = 50
#: lag < the burst: its first 30 samples reach the observer held.
HOLDING_LAG = 20

#: The windows 1-3 s and 10-24 s after the burst ends (5.05 s), in which the bridged
#: stream's residual is compared with the clean one.
SOON = (BURST[1] * DT + 1.0, BURST[1] * DT + 3.0)
LATER = (BURST[1] * DT + 10.0, BURST[1] * DT + 24.0)

#: Bound on rms(clean - bridged) 1-3 s after the burst, relative to the healthy residual
#: rms. What remains of a bridged burst is the chord's error kicking the healthy model's
#: velocity error, a lightly damped oscillation. Its size depends on how curved the signal
#: is in those 50 ms: the Rust test (crates/mrfault-core/tests/dropouts_and_checkpoints.rs,
#: its own synthetic record, seed 21) measured 12 %; this record measures 33 % (and 5 % to
#: 53 % over seeds 1940, 21, 7, 3, 4, 5 of el_centro_like, whose acceleration-type
#: Kanai-Tajimi spectrum has more high-frequency content). 0.5 leaves 1.5x margin.
BRIDGED_KICK_MAX = 0.5
#: The kick decays as a free oscillation of damping ratio ~0.013 at 4.8 rad/s
#: (e^{-0.064 t}): from the 1-3 s window to the 10-24 s one that is a factor of ~0.38;
#: measured 0.41-0.42 on all six seeds above.
DECAY_MAX = 0.5
#: Holding instead of bridging (lag 20 < the burst) feeds the observer a wrong acceleration
#: for 30 ms: measured 7.6x the bridged kick on this record (3.2x to 10.6x over the seeds).
HELD_OVER_BRIDGED_MIN = 3.0
#: Dropouts at the very start are held backwards from the first valid sample. The record
#: starts from rest (its envelope rises as t^2), so this is nearly exact: measured
#: max|clean - bridged| after 0.2 s of 1.8e-4 of the floor for 50 leading samples.
LEADING_DROPOUT_TOL = 1e-2


@pytest.fixture(scope="module")
def sim() -> mf.Simulation:
    fault = mf.Fault.stiffness(delta_a=-0.2, start=FAULT[0], end=FAULT[1])
    return mf.simulate(el_centro_like(duration=30.0), fault=fault)


def aligned(
    x: np.ndarray, v: np.ndarray, phi: np.ndarray, lag: int
) -> tuple[np.ndarray, np.ndarray, int]:
    """Residual and flag of each sample i (outputs shifted back by the lag), and the count
    of dropped samples."""
    det = mf.Detector(lag=lag, dt=DT)
    rs, valid = det.update_many(x, v, phi, return_valid=True)
    return rs[lag:], valid[lag:], det.dropped_samples


def rms(t: np.ndarray, values: np.ndarray, window: tuple[float, float]) -> float:
    inside = (t[: values.size] >= window[0]) & (t[: values.size] < window[1])
    return float(np.sqrt(np.mean(values[inside] ** 2)))


def with_nan(
    sim: mf.Simulation, span: tuple[int, int], channels: str
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """x, v, phi with NaN over samples span[0]:span[1] in the given channels."""
    signals = {"x": sim.x.copy(), "v": sim.v.copy(), "phi": sim.phi.copy()}
    for name in channels.split(","):
        signals[name][slice(*span)] = np.nan
    return signals["x"], signals["v"], signals["phi"]


def expected_flags(n: int, span: tuple[int, int], lag: int) -> np.ndarray:
    """True for sample i unless its spline window [i - lag, i + lag] touches `span`."""
    i = np.arange(n)
    return ~((i + lag >= span[0]) & (i - lag < span[1]))


def test_a_bridged_burst_is_counted_flagged_and_forgotten(sim: mf.Simulation) -> None:
    lag = BRIDGING_LAG
    clean, clean_valid, clean_dropped = aligned(sim.x, sim.v, sim.phi, lag)
    assert clean_dropped == 0 and clean_valid.all()
    dirty, valid, dropped = aligned(*with_nan(sim, BURST, "x"), lag)
    assert dropped == BURST[1] - BURST[0]
    np.testing.assert_array_equal(valid, expected_flags(valid.size, BURST, lag))
    assert np.all(np.isfinite(dirty))
    # Nothing before the first window that sees the burst changes, to the bit.
    before = BURST[0] - lag
    np.testing.assert_array_equal(dirty[:before], clean[:before])

    t = sim.t
    floor = rms(t, clean, (0.0, FAULT[0]))
    soon = rms(t, clean - dirty, SOON)
    later = rms(t, clean - dirty, LATER)
    assert soon < BRIDGED_KICK_MAX * floor, soon / floor
    assert later < DECAY_MAX * soon, later / soon

    # Holding the part of the burst that a shorter lag cannot bridge is far worse.
    held_clean, _, _ = aligned(sim.x, sim.v, sim.phi, HOLDING_LAG)
    held, held_valid, held_dropped = aligned(*with_nan(sim, BURST, "x"), HOLDING_LAG)
    assert held_dropped == dropped
    np.testing.assert_array_equal(held_valid, expected_flags(held_valid.size, BURST, HOLDING_LAG))
    assert rms(t, held_clean - held, SOON) > HELD_OVER_BRIDGED_MIN * soon

    # The fault 7 s after the burst is detected as well as without it (docs/method.md section 6:
    # small without the fault, large during it).
    during = np.abs(dirty[(t[: dirty.size] >= FAULT[0] + 0.5) & (t[: dirty.size] < FAULT[1])])
    quiet = np.abs(dirty[(t[: dirty.size] >= 8.0) & (t[: dirty.size] < FAULT[0])])
    assert during.max() > 5 * quiet.max()


def test_a_dropout_is_a_dropout_whichever_channel_fails(sim: mf.Simulation) -> None:
    # The whole sample is reconstructed, so NaN in x alone, in all three channels, or an
    # infinity in phi alone give the same residuals, bit for bit.
    lag = BRIDGING_LAG
    reference, ref_valid, ref_dropped = aligned(*with_nan(sim, BURST, "x"), lag)
    for channels in ["x,v,phi", "v", "phi"]:
        rs, valid, dropped = aligned(*with_nan(sim, BURST, channels), lag)
        assert dropped == ref_dropped == BURST[1] - BURST[0]
        np.testing.assert_array_equal(rs, reference)
        np.testing.assert_array_equal(valid, ref_valid)
    x, v, phi = sim.x.copy(), sim.v.copy(), sim.phi.copy()
    phi[slice(*BURST)] = np.inf
    x[BURST[0]] = -np.inf
    rs, _, dropped = aligned(x, v, phi, lag)
    assert dropped == BURST[1] - BURST[0]
    np.testing.assert_array_equal(rs, reference)


@pytest.mark.parametrize(
    "count, channels", [(1, "v"), (5, "x"), (50, "x,v,phi")], ids=["1-v", "5-x", "50-all"]
)
def test_dropouts_as_the_very_first_samples(sim: mf.Simulation, count: int, channels: str) -> None:
    lag = BRIDGING_LAG
    clean, _, _ = aligned(sim.x, sim.v, sim.phi, lag)
    rs, valid, dropped = aligned(*with_nan(sim, (0, count), channels), lag)
    assert dropped == count
    assert np.all(np.isfinite(rs))
    np.testing.assert_array_equal(valid, expected_flags(valid.size, (0, count), lag))
    floor = rms(sim.t, clean, (0.0, FAULT[0]))
    after = sim.t[: rs.size] >= 0.2
    assert np.max(np.abs(rs - clean)[after]) < LEADING_DROPOUT_TOL * floor


def test_update_and_update_many_treat_dropouts_alike(sim: mf.Simulation) -> None:
    lag = HOLDING_LAG
    n = 6000
    x, v, phi = (a[:n] for a in with_nan(sim, BURST, "x"))
    det = mf.Detector(lag=lag)
    outputs, flags = [], []
    for k in range(n):
        r = det.update(float(x[k]), float(v[k]), float(phi[k]))
        outputs.append(np.nan if r is None else r)
        flags.append(r is not None and det.last_output_valid)
    batch = mf.Detector(lag=lag)
    rs, valid = batch.update_many(x, v, phi, return_valid=True)
    np.testing.assert_array_equal(np.array(outputs), rs)
    np.testing.assert_array_equal(np.array(flags), valid)
    assert det.dropped_samples == batch.dropped_samples == BURST[1] - BURST[0]
    # reset() forgets the count and the flags.
    det.reset()
    assert (det.dropped_samples, det.last_output_valid, det.samples_seen) == (0, False, 0)


def test_an_endless_dropout_is_held_and_never_crashes() -> None:
    # A dead sensor from the first sample: everything is held (zeros), all flagged, finite.
    det = mf.Detector()
    nan = np.full(500, np.nan)
    rs, valid = det.update_many(nan, nan, nan, return_valid=True)
    assert det.dropped_samples == 500
    assert np.all(np.isnan(rs[: det.lag])) and np.all(np.isfinite(rs[det.lag :]))
    assert not valid.any()
    # ... and it recovers when the sensor comes back.
    zeros = np.zeros(200)
    rs, valid = det.update_many(zeros, zeros, zeros, return_valid=True)
    assert np.all(np.isfinite(rs))
    assert valid[2 * det.lag :].all() and not valid[: 2 * det.lag].any()
