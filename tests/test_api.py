"""The public Python interface end to end: defaults, value semantics,
shapes and grids, the streaming detector's lag, its agreement with the offline one, and the
release of the GIL."""

from __future__ import annotations

import copy
import doctest
import inspect
import math
import pickle
import re
import sys
import threading
import time
from typing import Callable

import mrfault as mf
import numpy as np
import numpy.typing as npt
import pytest
from fields import DETECTION_FIELDS, SIMULATION_FIELDS
from mrfault import _core
from synthetic import el_centro_like

#: The paper's nominal plant (Section 4) and design gains.
PAPER_PARAMS = {
    "m": 156e3,
    "c": 2e4,
    "kappa": 6e6,
    "alpha0": 0.6,
    "D": 0.6,
    "A": 1.0,
    "beta0": 0.1,
    "lam": 0.5,
    "n": 3.0,
}
PAPER_GAINS = {"k1": 400.0, "k2": 400.0, "K": 45.0}

#: rho = 2 - sqrt(3): a cubic spline's per-knot decay of influence (see the core's spline.rs).
RHO = 2.0 - math.sqrt(3.0)
#: Rounding floor of the streaming/offline comparison, in ulps of the spline's inputs: both
#: evaluate w_hat' from differences of w_hat divided by dt, by different sums of O(lag)
#: terms, so they also differ by a few ulps of max|w_hat| / dt (measured: ~1e-13 of
#: K max|w_hat'| whatever the lag, 20x below this).
ROUNDOFF_ULPS = 64

PROTOCOLS = range(2, pickle.HIGHEST_PROTOCOL + 1)


@pytest.fixture(scope="module")
def record() -> mf.GroundMotion:
    return el_centro_like()


@pytest.fixture(scope="module")
def sim(record: mf.GroundMotion) -> mf.Simulation:
    fault = mf.Fault.stiffness(delta_a=-0.2, start=10.0, end=20.0)
    return mf.simulate(record, fault=fault)


@pytest.fixture(scope="module")
def res(sim: mf.Simulation) -> mf.Detection:
    return mf.detect(sim.t, sim.x, sim.v, sim.phi)


# --------------------------------------------------------------------------------------
# Defaults, value semantics
# --------------------------------------------------------------------------------------


def test_defaults_are_the_papers_values() -> None:
    p = mf.IsolatorParams()
    assert {name: getattr(p, name) for name in PAPER_PARAMS} == PAPER_PARAMS
    g = mf.DetectorGains()
    assert {name: getattr(g, name) for name in PAPER_GAINS} == PAPER_GAINS
    det = mf.Detector()
    assert (det.lag, det.dt, det.samples_seen) == (mf.Detector.DEFAULT_LAG, 1e-3, 0)
    assert det.lag == 20
    assert det.params == p and det.gains == g
    # Signatures show the same defaults as help() does.
    sig = inspect.signature(mf.IsolatorParams)
    assert {k: v.default for k, v in sig.parameters.items()} == PAPER_PARAMS
    sig = inspect.signature(mf.DetectorGains)
    assert {k: v.default for k, v in sig.parameters.items()} == PAPER_GAINS


def test_bouc_wen_bounds_of_the_paper() -> None:
    # docs/method.md section 1: w0 = 1.1856, w1 = 1.3572.
    p = mf.IsolatorParams()
    assert p.w0 == pytest.approx(1.1856, abs=5e-5)
    assert p.w1 == pytest.approx(1.3572, abs=5e-5)
    assert mf.IsolatorParams(beta0=0.5, lam=0.1).w1 is None


@pytest.mark.parametrize("cls", [mf.IsolatorParams, mf.DetectorGains, mf.Detector])
def test_constructors_are_keyword_only(cls: type) -> None:
    with pytest.raises(TypeError):
        cls(1.0)


def test_integer_arguments_are_accepted() -> None:
    assert mf.IsolatorParams(n=2, m=100_000).n == 2.0
    assert mf.DetectorGains(K=10).K == 10.0


@pytest.mark.parametrize(
    "obj",
    [
        mf.IsolatorParams(alpha0=0.55, n=2.0, m=1e-5),
        mf.DetectorGains(k1=100.0, K=1e20),
        mf.Fault.stiffness(delta_a=-0.2, start=10.0, end=20.0),
        mf.Fault.damping(delta_a=0.1, start=2.5),
    ],
    ids=repr,
)
def test_repr_evaluates_back_to_an_equal_object(obj: object) -> None:
    namespace = {name: getattr(mf, name) for name in mf.__all__}
    assert eval(repr(obj), namespace) == obj


def test_reprs_of_the_other_classes(sim: mf.Simulation, res: mf.Detection) -> None:
    gm = mf.GroundMotion([0.0, 1.0, 0.0], dt=0.5, name="tri")
    assert repr(gm) == "GroundMotion(name='tri', len=3, dt=0.5, duration=1.0)"
    assert repr(sim) == "Simulation(len=30001, t=[0.0, 30.0] s)"
    assert repr(res) == "Detection(len=30001)"
    assert repr(mf.Detector(lag=7)) == "Detector(dt=0.001, lag=7, samples_seen=0)"
    profile = mf.Fault.damping(profile=([0.0, 1.0, 3.0], [0.0, 1.0, -1.0]))
    assert repr(profile) == (
        "Fault.damping(profile=<3 knot(s), t in [0.0, 3.0] s, delta_a in [-1.0, 1.0]>)"
    )


def test_equality_and_hash_are_by_value() -> None:
    assert mf.IsolatorParams(c=1e4) == mf.IsolatorParams(c=1e4)
    assert mf.IsolatorParams(c=1e4) != mf.IsolatorParams()
    assert hash(mf.IsolatorParams(c=1e4)) == hash(mf.IsolatorParams(c=1e4))
    assert len({mf.DetectorGains(), mf.DetectorGains(), mf.DetectorGains(K=1.0)}) == 2
    assert mf.IsolatorParams() != mf.DetectorGains()
    assert mf.GroundMotion([1.0, 2.0], 0.1) == mf.GroundMotion(np.array([1, 2]), 0.1)
    assert mf.GroundMotion([1.0, 2.0], 0.1) != mf.GroundMotion([1.0, 2.0], 0.1, name="a")
    step = mf.Fault.stiffness(delta_a=0.1, start=1.0, end=2.0)
    assert step == mf.Fault.stiffness(0.1, 1.0, 2.0)
    assert step != mf.Fault.damping(delta_a=0.1, start=1.0, end=2.0)
    assert step != "not a fault"


@pytest.mark.parametrize("protocol", PROTOCOLS)
@pytest.mark.parametrize(
    "obj",
    [
        mf.IsolatorParams(kappa=5e6, D=0.5),
        mf.DetectorGains(k2=300.0),
        mf.GroundMotion([0.0, 0.5, -0.25], dt=0.02, name="x"),
        mf.Fault.stiffness(delta_a=-0.2, start=10.0, end=20.0),
        mf.Fault.damping(delta_a=0.3, start=1.0),
        mf.Fault.stiffness(profile=([0.0, 5.0, 9.0], [0.0, -0.2, 0.1])),
    ],
    ids=lambda o: type(o).__name__,
)
def test_value_classes_pickle_and_copy(obj: object, protocol: int) -> None:
    assert pickle.loads(pickle.dumps(obj, protocol)) == obj
    assert copy.copy(obj) == obj
    assert copy.deepcopy(obj) == obj


@pytest.mark.parametrize(
    "obj, attribute",
    [
        (mf.IsolatorParams(), "m"),
        (mf.DetectorGains(), "K"),
        (mf.GroundMotion([0.0, 1.0], 0.1), "dt"),
        (mf.Fault.stiffness(delta_a=0.1, start=0.0), "kind"),
        (mf.Detector(), "lag"),
    ],
)
def test_attributes_are_read_only(obj: object, attribute: str) -> None:
    with pytest.raises(AttributeError):
        setattr(obj, attribute, 1.0)


# --------------------------------------------------------------------------------------
# GroundMotion and Fault
# --------------------------------------------------------------------------------------


def test_ground_motion_attributes() -> None:
    gm = mf.GroundMotion([0.0, 1.0, -1.0, 0.5], dt=0.25, name="four")
    assert (gm.name, gm.dt, len(gm), gm.duration) == ("four", 0.25, 4, 0.75)
    np.testing.assert_array_equal(gm.accel, [0.0, 1.0, -1.0, 0.5])
    np.testing.assert_array_equal(gm.t, [0.0, 0.25, 0.5, 0.75])
    assert gm.accel.dtype == np.float64 and gm.t.dtype == np.float64
    assert mf.GroundMotion([1.0], 0.1).name == ""
    # The record is immutable: its array cannot be written through.
    with pytest.raises(ValueError, match="read-only"):
        gm.accel[0] = 5.0


@pytest.mark.parametrize(
    "accel",
    [
        [0.0, 1.0, 2.0, 3.0],
        (0, 1, 2, 3),
        np.arange(4),
        np.arange(4, dtype=np.float32),
        np.arange(8.0)[::2] / 2.0,  # strided view
        np.arange(4.0).astype(">f8"),  # big-endian
        np.array([0, 1, 2, 3], dtype=object),
    ],
    ids=["list", "tuple", "int64", "float32", "strided", "big-endian", "object"],
)
def test_arrays_convert_like_numpy_asarray(accel: npt.ArrayLike) -> None:
    gm = mf.GroundMotion(accel, dt=1.0)
    np.testing.assert_array_equal(gm.accel, np.asarray(accel, dtype=float))


def test_step_fault_is_half_open_and_end_defaults_to_infinity() -> None:
    f = mf.Fault.stiffness(delta_a=-0.2, start=10.0, end=20.0)
    assert f.kind == "stiffness"
    assert [f.delta_a_at(t) for t in (9.999, 10.0, 19.999, 20.0)] == [0.0, -0.2, -0.2, 0.0]
    assert isinstance(f.delta_a_at(10.0), float)
    permanent = mf.Fault.damping(delta_a=0.1, start=1.0)
    assert permanent.kind == "damping"
    assert permanent.delta_a_at(1e9) == 0.1
    assert permanent == mf.Fault.damping(delta_a=0.1, start=1.0, end=math.inf)


def test_delta_a_at_is_vectorised() -> None:
    f = mf.Fault.stiffness(delta_a=-0.2, start=1.0, end=2.0)
    t = np.linspace(0.0, 3.0, 13)
    out = f.delta_a_at(t)
    assert isinstance(out, np.ndarray) and out.shape == t.shape
    np.testing.assert_array_equal(out, np.where((t >= 1.0) & (t < 2.0), -0.2, 0.0))
    np.testing.assert_array_equal(f.delta_a_at([1.5]), [-0.2])
    assert f.delta_a_at(np.float32(1.5)) == -0.2
    assert f.delta_a_at(np.array(1.5)) == -0.2  # 0-d arrays count as scalars


def test_profile_fault_interpolates_like_numpy_interp() -> None:
    knots_t, knots_da = [0.0, 1.0, 3.0], [0.0, 1.0, -1.0]
    f = mf.Fault.stiffness(profile=(knots_t, knots_da))
    t = np.linspace(-1.0, 5.0, 61)
    np.testing.assert_allclose(f.delta_a_at(t), np.interp(t, knots_t, knots_da), rtol=0, atol=1e-15)
    # Any sequence of two arrays is a pair.
    assert mf.Fault.stiffness(profile=[np.array(knots_t), knots_da]) == f


# --------------------------------------------------------------------------------------
# simulate and detect
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "dt, duration, expected_len",
    [
        (1e-3, None, 30_001),
        (2e-3, None, 15_001),
        (1e-3, 5.0, 5_001),
        (0.3, 1.0, 4),
        (1e-3, 0.0, 1),
        (1e-3, 40.0, 40_001),
    ],
)
def test_simulate_lengths_and_time_grid(
    record: mf.GroundMotion, dt: float, duration: float | None, expected_len: int
) -> None:
    sim = mf.simulate(record, dt=dt, duration=duration)
    assert len(sim) == expected_len
    for name in SIMULATION_FIELDS:
        column = getattr(sim, name)
        assert isinstance(column, np.ndarray) and column.dtype == np.float64, name
        assert column.shape == (expected_len,), name
        assert np.all(np.isfinite(column)), name
    np.testing.assert_array_equal(sim.t, np.arange(expected_len) * dt)
    assert sim.x[0] == sim.v[0] == sim.w[0] == 0.0  # from rest
    np.testing.assert_array_equal(sim.delta_a, 0.0)


def test_simulate_signals(record: mf.GroundMotion, sim: mf.Simulation) -> None:
    p = mf.IsolatorParams()
    # f = -m a_g with a_g interpolated linearly from the record, zero after it ends.
    # (The core computes the interpolation weight as t/dt - k, NumPy as a ratio of
    # differences: they differ by rounding, ~1e-11 of the peak force.)
    a_g = np.interp(sim.t, record.t, record.accel, right=0.0)
    peak = np.max(np.abs(sim.f))
    np.testing.assert_allclose(sim.f[:-1], -p.m * a_g[:-1], rtol=0, atol=1e-9 * peak)
    # Eq (2).
    phi = p.alpha0 * p.kappa * sim.x + (1 - p.alpha0) * p.D * p.kappa * sim.w
    np.testing.assert_allclose(sim.phi, phi, rtol=1e-12, atol=1e-6)
    fault = mf.Fault.stiffness(delta_a=-0.2, start=10.0, end=20.0)
    np.testing.assert_array_equal(sim.delta_a, fault.delta_a_at(sim.t))
    # params= is used.
    stiff = mf.simulate(record, params=mf.IsolatorParams(kappa=1.2e7), duration=10.0)
    assert not np.array_equal(stiff.x, sim.x[: len(stiff)])


def test_the_records_last_sample_is_kept(record: mf.GroundMotion) -> None:
    sim = mf.simulate(record)
    assert sim.t[-1] == pytest.approx(record.duration)
    assert sim.f[-1] == pytest.approx(-mf.IsolatorParams().m * record.accel[-1])


def test_detect_shapes(sim: mf.Simulation, res: mf.Detection) -> None:
    assert len(res) == len(sim)
    for name in DETECTION_FIELDS:
        column = getattr(res, name)
        assert isinstance(column, np.ndarray) and column.dtype == np.float64, name
        assert column.shape == sim.t.shape, name
        assert np.all(np.isfinite(column)), name
    np.testing.assert_array_equal(res.t, sim.t)
    gains = mf.DetectorGains()
    np.testing.assert_allclose(
        res.residual, gains.K * (res.w_hat_dot - res.w_h_dot), rtol=0, atol=1e-12
    )  # eq (16)


def test_detect_accepts_lists_and_uses_its_arguments(sim: mf.Simulation) -> None:
    n = 200
    columns = [sim.t[:n], sim.x[:n], sim.v[:n], sim.phi[:n]]
    from_arrays = mf.detect(*columns)
    from_lists = mf.detect(*[c.tolist() for c in columns])
    np.testing.assert_array_equal(from_arrays.residual, from_lists.residual)
    other = mf.detect(*columns, gains=mf.DetectorGains(K=1.0))
    np.testing.assert_allclose(other.residual * 45.0, from_arrays.residual, rtol=1e-12)


def test_detect_checks_a_stated_dt_and_otherwise_ignores_it(sim: mf.Simulation) -> None:
    columns = [sim.t[:200], sim.x[:200], sim.v[:200], sim.phi[:200]]
    plain = mf.detect(*columns)
    # The step of t is what the detector uses; a stated dt within TIME_GRID_TOLERANCE
    # (1e-3 of dt) of it only confirms it.
    for dt in [1e-3, 1e-3 * (1 + 0.9e-3), 1e-3 * (1 - 0.9e-3)]:
        stated = mf.detect(*columns, dt=dt)
        np.testing.assert_array_equal(stated.residual, plain.residual)
    with pytest.raises(mf.InputError, match="`dt` is invalid: = 0.01 s disagrees"):
        mf.detect(*columns, dt=1e-2)  # e.g. a 100 Hz label on 1 kHz data
    assert inspect.signature(mf.detect).parameters["dt"].default is None


def test_residual_flags_the_fault(res: mf.Detection) -> None:
    # docs/method.md section 6: small without the fault, large during it.
    during = np.abs(res.residual[(res.t >= 10.5) & (res.t < 20.0)]).max()
    before = np.abs(res.residual[res.t < 10.0]).max()
    assert during > 5 * before


# --------------------------------------------------------------------------------------
# The streaming Detector
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("lag", [3, 20, 50])
def test_update_returns_none_while_warming_up(sim: mf.Simulation, lag: int) -> None:
    det = mf.Detector(lag=lag)
    outputs = [det.update(sim.x[k], sim.v[k], sim.phi[k]) for k in range(3 * lag)]
    assert outputs[:lag] == [None] * lag
    assert all(isinstance(r, float) for r in outputs[lag:])
    assert det.samples_seen == 3 * lag
    det.reset()
    assert det.samples_seen == 0
    assert det.update(sim.x[0], sim.v[0], sim.phi[0]) is None


def test_update_many_nan_prefix_only_on_a_fresh_detector(sim: mf.Simulation) -> None:
    det = mf.Detector()
    first = det.update_many(sim.x[:100], sim.v[:100], sim.phi[:100])
    assert first.shape == (100,) and first.dtype == np.float64
    assert np.all(np.isnan(first[: det.lag])) and np.all(np.isfinite(first[det.lag :]))
    second = det.update_many(sim.x[100:200], sim.v[100:200], sim.phi[100:200])
    assert np.all(np.isfinite(second))
    det.reset()
    again = det.update_many(sim.x[:100], sim.v[:100], sim.phi[:100])
    np.testing.assert_array_equal(again, first)
    assert det.update_many([], [], []).shape == (0,)


def test_update_many_can_return_validity(sim: mf.Simulation) -> None:
    det = mf.Detector()
    rs, valid = det.update_many(sim.x[:100], sim.v[:100], sim.phi[:100], return_valid=True)
    assert valid.dtype == np.bool_ and valid.shape == rs.shape
    np.testing.assert_array_equal(valid, ~np.isnan(rs))


def streamed(sim: mf.Simulation, lag: int, block: int | None) -> np.ndarray:
    """Streaming residuals of the whole simulation, fed in blocks (None: sample by sample
    through update)."""
    det = mf.Detector(lag=lag)
    n = len(sim)
    if block is None:
        out = [det.update(sim.x[k], sim.v[k], sim.phi[k]) for k in range(n)]
        return np.array([np.nan if r is None else r for r in out])
    parts = [
        det.update_many(sim.x[i : i + block], sim.v[i : i + block], sim.phi[i : i + block])
        for i in range(0, n, block)
    ]
    return np.concatenate(parts)


@pytest.mark.parametrize("lag", [3, 10, 20, 50])
def test_streaming_agrees_with_offline_after_alignment(
    sim: mf.Simulation, res: mf.Detection, lag: int
) -> None:
    rs = streamed(sim, lag, len(sim))
    aligned = rs[lag:]  # rs[i] is the residual of sample i - lag
    offline = res.residual[: len(sim) - lag]
    # The streaming differentiator is the spline's, truncated to `lag` knots a side; a
    # knot's influence decays as rho per knot, so the truncation (and the offline spline's
    # own end effects, which decay alike) is O(rho**lag) of K max|w_hat'|: ~4e-12 of it
    # at the default lag of 20 (measured: 2e-13; 1e-3 against rho**3 = 0.02 at lag 3).
    K = mf.DetectorGains().K
    truncation = K * RHO**lag * np.max(np.abs(res.w_hat_dot))
    rounding = K * ROUNDOFF_ULPS * np.finfo(float).eps * np.max(np.abs(res.w_hat)) / 1e-3
    np.testing.assert_allclose(aligned, offline, rtol=0, atol=truncation + rounding)


@pytest.mark.parametrize("block", [1, 7, 1000, None], ids=["1", "7", "1000", "update"])
def test_streaming_is_independent_of_block_size(sim: mf.Simulation, block: int | None) -> None:
    lag = mf.Detector.DEFAULT_LAG
    whole = streamed(sim, lag, len(sim))
    # Same arithmetic in the same order: bit-identical, whatever the blocks.
    np.testing.assert_array_equal(streamed(sim, lag, block), whole)


def test_detector_pickles_and_continues_bit_identically(sim: mf.Simulation) -> None:
    det = mf.Detector()
    half = len(sim) // 2
    det.update_many(sim.x[:half], sim.v[:half], sim.phi[:half])
    clone = pickle.loads(pickle.dumps(det))
    restored = mf.Detector.from_bytes(det.to_bytes())
    assert clone.samples_seen == restored.samples_seen == half
    rest = (sim.x[half:], sim.v[half:], sim.phi[half:])
    expected = det.update_many(*rest)
    np.testing.assert_array_equal(clone.update_many(*rest), expected)
    np.testing.assert_array_equal(restored.update_many(*rest), expected)


def test_dropouts_are_held_and_counted(sim: mf.Simulation) -> None:
    det = mf.Detector()
    x = sim.x[:200].copy()
    x[100] = np.nan
    rs, valid = det.update_many(x, sim.v[:200], sim.phi[:200], return_valid=True)
    assert det.dropped_samples == 1
    assert np.all(np.isfinite(rs[det.lag :]))
    assert not valid[100 + det.lag]


# --------------------------------------------------------------------------------------
# The GIL is released around the core
# --------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def long_sim(record: mf.GroundMotion) -> mf.Simulation:
    # Ten minutes at 1 kHz (the ground at rest after the record): long enough that one
    # core call outlasts many of the interpreter's switch intervals.
    return mf.simulate(record, duration=600.0)


#: Interpreter switch interval during the GIL test [s]. A thread that holds the GIL inside
#: a native call cannot be preempted at all; what another thread gets is at most about one
#: switch interval before and one after the call. A short interval makes that negligible.
SWITCH_INTERVAL = 1e-4


def _concurrent_fraction(call: Callable[[], object]) -> float:
    """Run `call` in a thread while another counts; return the share of the call's time
    during which the counter advanced at its single-threaded rate."""
    counter = [0]
    stop = threading.Event()

    def count() -> None:
        while not stop.is_set():
            counter[0] += 1

    # Calibrate the counting rate alone.
    calibration = threading.Thread(target=count)
    start = time.perf_counter()
    calibration.start()
    time.sleep(0.1)
    stop.set()
    calibration.join()
    rate = counter[0] / (time.perf_counter() - start)

    window: dict[str, float] = {}

    def worker() -> None:
        before, t0 = counter[0], time.perf_counter()
        call()
        window["count"], window["time"] = counter[0] - before, time.perf_counter() - t0

    counter[0] = 0
    stop.clear()
    counting = threading.Thread(target=count)
    counting.start()
    thread = threading.Thread(target=worker)
    thread.start()
    thread.join()
    stop.set()
    counting.join()
    assert window["time"] > 200 * SWITCH_INTERVAL, "call too short to judge"
    return window["count"] / (rate * window["time"])


@pytest.mark.parametrize("function", ["detect", "simulate"])
def test_the_gil_is_released(
    function: str, long_sim: mf.Simulation, record: mf.GroundMotion
) -> None:
    s = long_sim
    calls: dict[str, Callable[[], object]] = {
        "detect": lambda: mf.detect(s.t, s.x, s.v, s.phi),
        "simulate": lambda: mf.simulate(record, duration=600.0),
    }
    previous = sys.getswitchinterval()
    sys.setswitchinterval(SWITCH_INTERVAL)
    try:
        fraction = _concurrent_fraction(calls[function])
    finally:
        sys.setswitchinterval(previous)
    # Released, the counter runs through the call on the other core (measured: 40-60% of
    # its solo rate on this 2-core machine, the rest lost to the copies made while attached
    # and to contention); held, for about 2 switch intervals, under 0.1% of the call.
    assert fraction > 0.1


# --------------------------------------------------------------------------------------
# Module surface and documentation
# --------------------------------------------------------------------------------------

#: Everything that implements part of the paper: its docstring cites the equations.
MATHS = [
    mf.IsolatorParams,
    mf.DetectorGains,
    mf.GroundMotion,
    mf.Fault,
    mf.Fault.stiffness,
    mf.Fault.damping,
    mf.Fault.delta_a_at,
    mf.Simulation,
    mf.Detection,
    mf.Detector,
    mf.Detector.update,
    mf.Detector.update_many,
    mf.simulate,
    mf.detect,
]
PUBLIC = [
    *MATHS,
    mf.Detector.reset,
    mf.Detector.to_bytes,
    mf.Detector.from_bytes,
    mf.SensorNoise,
    mf.SensorNoise.apply,
    mf.SensorNoise.apply_arrays,
    mf.SensorNoise.measure,
    mf.SensorNoise.from_dict,
]


def test_public_names() -> None:
    for name in mf.__all__:
        assert hasattr(mf, name), name
    assert re.fullmatch(r"\d+\.\d+\.\d+.*", mf.__version__)
    for name in ("MrFaultError", "ParameterError", "InputError", "SimulationDiverged"):
        assert getattr(_core, name) is getattr(mf, name)
    for cls in (mf.IsolatorParams, mf.Simulation, mf.Detector):
        assert cls.__module__ == "mrfault._core"


@pytest.mark.parametrize("obj", PUBLIC, ids=lambda o: o.__qualname__)
def test_docstrings_state_the_maths_and_every_parameter(obj: object) -> None:
    doc = inspect.getdoc(obj) or ""
    if obj in MATHS:
        assert re.search(r"\(\d+\)", doc), "no equation number"
    try:
        parameters = inspect.signature(obj).parameters  # type: ignore[arg-type]
    except ValueError:  # no signature: a result class without a constructor
        return
    names = [p for p in parameters if p not in ("self", "cls")]
    if names:
        assert "Parameters\n----------" in doc
    for name in names:
        assert re.search(rf"^{name}\b.*:|, {name}\b.*:|^{name}, ", doc, re.MULTILINE), name


def test_docstring_examples_run() -> None:
    finder, runner = doctest.DocTestFinder(), doctest.DocTestRunner()
    for obj in PUBLIC:
        for test in finder.find(obj, obj.__qualname__, globs={}):  # type: ignore[attr-defined]
            runner.run(test)
    failed, attempted = runner.summarize(verbose=False)
    assert attempted > 10 and failed == 0
