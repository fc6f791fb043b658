"""Property tests (hypothesis) of the Python API: whatever goes in, what comes out is a
valid object, finite arrays, or one of the documented exceptions; never another exception,
a Rust panic (``pyo3_runtime.PanicException``, a BaseException that fails the test) or a
crash.

Every property is seeded (``derandomize=True``) and runs ``MRFAULT_HYPOTHESIS_EXAMPLES``
examples (default 200, so that CI stays fast); a long campaign sets it higher, e.g.::

    MRFAULT_HYPOTHESIS_EXAMPLES=30000 python -m pytest tests/test_properties.py \\
        --hypothesis-show-statistics
"""

# The properties pass mistyped arguments on purpose.
# mypy: disable-error-code="arg-type"

from __future__ import annotations

import math
import os
import struct
import tempfile
from pathlib import Path
from typing import Any

import hypothesis.extra.numpy as hnp
import mrfault as mf
import numpy as np
import pytest
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st

#: Examples per property.
EXAMPLES = int(os.environ.get("MRFAULT_HYPOTHESIS_EXAMPLES", "200"))
SETTINGS = settings(
    derandomize=True,
    max_examples=EXAMPLES,
    deadline=None,  # timings vary on shared CI machines
    database=None,  # derandomized: nothing to replay, and no .hypothesis/ in the tree
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)

#: What a call may raise for a bad argument (ParameterError and InputError are
#: ValueErrors, but a bare ValueError is not allowed).
DOCUMENTED = (mf.ParameterError, mf.InputError, mf.SimulationDiverged, TypeError)

PARAMS = mf.IsolatorParams()
DEFAULT_PARAMS = {
    name: getattr(PARAMS, name) for name in mf.IsolatorParams.__getnewargs_ex__(PARAMS)[1]
}
GAINS = {"k1": 400.0, "k2": 400.0, "K": 45.0}

#: Values at the edges of every range and of f64.
EDGES = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    1.0 - 2.0**-53,
    1.0 + 2.0**-52,
    5e-324,
    1e-308,
    1e308,
    -1e308,
    math.inf,
    -math.inf,
    math.nan,
]
any_float = st.one_of(
    st.sampled_from(EDGES),
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(-10.0, 10.0),
    st.integers(-(10**6), 10**6),
)


def same_float(a: float, b: float) -> bool:
    """Equal to the bit (NaN equal to NaN, -0.0 different from 0.0)."""
    return struct.pack("<d", a) == struct.pack("<d", b)


def is_real(v: Any) -> bool:
    return math.isfinite(v)


# --------------------------------------------------------------------------------------
# Parameters: constructed exactly when inside their ranges (docs/method.md section 1)
# --------------------------------------------------------------------------------------

#: Each parameter: a strategy that straddles its bounds, and its own range.
PARAM_RANGES: dict[str, tuple[Any, Any]] = {
    "m": (st.floats(-1.0, 1e6), lambda v: v > 0),
    "c": (st.floats(-1.0, 1e5), lambda v: v >= 0),
    "kappa": (st.floats(-1.0, 1e7), lambda v: v > 0),
    "alpha0": (st.floats(-0.5, 1.5), lambda v: 0 < v < 1),
    "D": (st.floats(-0.1, 2.0), lambda v: v > 0),
    "A": (st.floats(-0.5, 2.0), lambda v: v > 0),
    "beta0": (st.floats(-2.0, 2.0), lambda v: True),
    "lam": (st.floats(-2.0, 2.0), lambda v: True),
    "n": (st.floats(0.0, 5.0), lambda v: v >= 1),
}


def violations_of_params(kwargs: dict[str, Any]) -> set[str]:
    """Names (as in the messages) of the bounds that `kwargs` break."""
    p = {**DEFAULT_PARAMS, **kwargs}
    bad = {f"`{k}`" for k, (_, ok) in PARAM_RANGES.items() if not (is_real(p[k]) and ok(p[k]))}
    # The Bouc-Wen bounded class (Ikhouane, Manosa & Rodellar 2007), in f64 as the core
    # computes it.
    if is_real(p["beta0"]) and is_real(p["lam"]) and not float(p["beta0"]) + float(p["lam"]) > 0:
        bad.add("`beta0 + lam`")
    # The products the equations use must not overflow f64 (checked once the ranges hold).
    if not bad - {"`beta0 + lam`"}:
        m, c, kappa, alpha0, d, a = (float(p[k]) for k in ("m", "c", "kappa", "alpha0", "D", "A"))
        products = {
            "`alpha0 kappa`": alpha0 * kappa,
            "`(1 - alpha0) D kappa`": (1.0 - alpha0) * d * kappa,
            "`A / D`": a / d,
            "`c / m`": c / m,
        }
        bad |= {name for name, value in products.items() if not math.isfinite(value)}
    return bad


@st.composite
def param_kwargs(draw: st.DrawFn) -> dict[str, Any]:
    names = draw(st.lists(st.sampled_from(list(PARAM_RANGES)), unique=True, max_size=9))
    return {n: draw(st.one_of(PARAM_RANGES[n][0], any_float)) for n in names}


@SETTINGS
@given(param_kwargs())
def test_isolator_params_are_built_exactly_when_in_range(kwargs: dict[str, Any]) -> None:
    bad = violations_of_params(kwargs)
    try:
        p = mf.IsolatorParams(**kwargs)
    except mf.ParameterError as e:
        assert bad, f"refused valid {kwargs}: {e}"
        assert any(name in str(e) for name in bad), (str(e), bad)
        return
    assert not bad, f"accepted {kwargs}, which breaks {bad}"
    for name, value in kwargs.items():
        assert same_float(getattr(p, name), float(value))
    assert p == mf.IsolatorParams(**kwargs) and hash(p) == hash(mf.IsolatorParams(**kwargs))
    # w0 = (A / (beta0 + lam))**(1/n) may under- or overflow at the edges of f64.
    assert p.w0 >= 0.0


@st.composite
def gain_kwargs(draw: st.DrawFn) -> dict[str, Any]:
    names = draw(st.lists(st.sampled_from(list(GAINS)), unique=True, max_size=3))
    return {n: draw(st.one_of(st.floats(-10.0, 1e4), any_float)) for n in names}


@SETTINGS
@given(gain_kwargs())
def test_detector_gains_are_built_exactly_when_in_range(kwargs: dict[str, Any]) -> None:
    # Theorem 1 needs k1, k2 > 0; the residual weight K > 0.
    g = {**GAINS, **kwargs}
    bad = {f"`{k}`" for k, v in g.items() if not (is_real(v) and v > 0)}
    try:
        gains = mf.DetectorGains(**kwargs)
    except mf.ParameterError as e:
        assert bad and any(name in str(e) for name in bad), (str(e), bad)
        return
    assert not bad, f"accepted {kwargs}"
    for name, value in kwargs.items():
        assert same_float(getattr(gains, name), float(value))


lags = st.one_of(
    st.integers(-5, 60),
    st.sampled_from([2**63 - 1, 2**63, -(2**63) - 1, 2**70, -(10**400), 10**400, True, False]),
    st.builds(np.int64, st.integers(-100, 100)),
)


@SETTINGS
@given(dt=st.one_of(st.floats(-1e-3, 0.1), any_float), lag=lags)
def test_a_detector_is_built_exactly_when_dt_and_lag_are_in_range(dt: Any, lag: Any) -> None:
    bad = set()
    # dt > 0, and at most 64 RK4 sub-steps of k h <= 0.5 for the paper's gains (k = 400).
    if not (is_real(dt) and 0 < dt <= 64 * 0.5 / 400.0):
        bad.add("`dt`")
    if not mf.Detector.MIN_LAG <= int(lag) <= mf.Detector.MAX_LAG:
        bad.add("`lag`")
    try:
        det = mf.Detector(dt=dt, lag=lag)
    except mf.ParameterError as e:
        assert bad and any(name in str(e) for name in bad), (str(e), bad)
        return
    assert not bad, (dt, lag)
    assert (det.lag, det.dt) == (int(lag), float(dt))


# --------------------------------------------------------------------------------------
# Arrays: anything array-like into every function that takes arrays
# --------------------------------------------------------------------------------------

#: Sample values: ordinary, edges, and any float at all.
sample_values = st.one_of(st.floats(-10.0, 10.0), st.sampled_from(EDGES), st.floats(allow_nan=True))
finite_values = st.one_of(st.floats(-10.0, 10.0), st.floats(-1e308, 1e308))
NUMERIC_DTYPES = [np.float64, np.float32, np.float16, np.int64, np.int8, np.uint64, np.bool_]


@st.composite
def array_likes(draw: st.DrawFn, length: int | None = None, values: Any = sample_values) -> Any:
    """Something a user might pass as a 1-D array: mostly right, sometimes very wrong."""
    n = draw(st.integers(0, 40)) if length is None else length
    kind = draw(
        st.sampled_from(
            ["float64"] * 6
            + ["numeric", "list", "list-int", "strided", "big-endian", "object", "2-D"]
            + ["0-d", "complex", "str", "bytes", "ragged", "none", "datetime", "mixed-list"]
        )
    )
    floats = draw(st.lists(values, min_size=n, max_size=n))
    if kind == "float64":
        return np.array(floats, dtype=np.float64)
    if kind == "numeric":
        dtype = draw(st.sampled_from(NUMERIC_DTYPES))
        return draw(hnp.arrays(dtype, n))
    if kind == "list":
        return floats
    if kind == "list-int":
        return draw(st.lists(st.integers(-(2**70), 2**70), min_size=n, max_size=n))
    if kind == "strided":
        return np.repeat(np.array(floats, dtype=np.float64), 2)[::2]
    if kind == "big-endian":
        return np.array(floats, dtype=">f8")
    if kind == "object":
        return np.array(floats + [None] * draw(st.integers(0, 1)), dtype=object)
    if kind == "2-D":
        rows = draw(st.integers(0, 3))
        return np.zeros((rows, n))
    if kind == "0-d":
        return np.float64(floats[0] if floats else 0.0)
    if kind == "complex":
        return np.array(floats, dtype=complex)
    if kind == "str":
        return [str(f) for f in floats] or ["x"]
    if kind == "bytes":
        return b"\x00" * n
    if kind == "ragged":
        return [[0.0], [0.0, 1.0]] + floats
    if kind == "none":
        return None
    if kind == "datetime":
        return np.zeros(n, dtype="M8[s]")
    return [*floats, "1.0"]  # mixed-list


def as_samples(obj: Any) -> np.ndarray | type[BaseException]:
    """What the bindings make of `obj`: its float64 samples, or the exception class that a
    function taking it as a 1-D array must raise (TypeError: not numeric; InputError: not
    1-D)."""
    if obj is None:
        return TypeError
    try:
        array = np.asarray(obj)
    except (ValueError, TypeError):
        return TypeError
    if array.dtype.kind not in "biufO":
        return TypeError
    if array.ndim != 1:
        return mf.InputError
    try:
        return array.astype(np.float64)
    except (ValueError, TypeError, OverflowError):
        return TypeError


def converted(obj: Any) -> np.ndarray:
    """The float64 samples of `obj`, which the bindings have accepted."""
    samples = as_samples(obj)
    assert isinstance(samples, np.ndarray), (obj, samples)
    return samples


@SETTINGS
@given(accel=array_likes(), dt=st.one_of(st.just(0.01), any_float))
def test_ground_motion_takes_what_numpy_takes(accel: Any, dt: Any) -> None:
    expected = as_samples(accel)
    try:
        gm = mf.GroundMotion(accel, dt)
    except DOCUMENTED as e:
        event(f"outcome: {type(e).__name__}")
        if isinstance(expected, type):
            assert isinstance(e, expected), (type(e), expected, e)
        else:
            allowed: dict[type[BaseException], str] = {}
            if not (is_real(dt) and dt > 0):
                allowed[mf.ParameterError] = "`dt`"
            if expected.size == 0 or not np.all(np.isfinite(expected)):
                allowed[mf.InputError] = "`accel`"
            assert type(e) in allowed and allowed[type(e)] in str(e), (e, allowed)
        return
    event("outcome: built")
    assert not isinstance(expected, type), (accel, expected)
    assert expected.size > 0 and np.all(np.isfinite(expected)) and dt > 0
    np.testing.assert_array_equal(gm.accel, expected)
    assert gm.accel.dtype == np.float64 and gm.accel.ndim == 1


def assert_finite(*arrays: np.ndarray) -> None:
    for a in arrays:
        assert a.dtype == np.float64 and a.ndim == 1
        assert np.all(np.isfinite(a)), a


@st.composite
def faults(draw: st.DrawFn) -> mf.Fault | None:
    kind = draw(st.sampled_from(["none", "stiffness", "damping"]))
    if kind == "none":
        return None
    build = mf.Fault.stiffness if kind == "stiffness" else mf.Fault.damping
    size = draw(st.one_of(st.floats(-2.0, 2.0), st.sampled_from([-1e3, 1e3, 1e300])))
    if draw(st.booleans()):
        start = draw(st.floats(0.0, 0.5))
        end = draw(st.one_of(st.none(), st.floats(start + 1e-3, 1.0)))
        return build(delta_a=size, start=start, end=end)
    t = sorted(set(draw(st.lists(st.floats(0.0, 1.0), min_size=1, max_size=5))))
    return build(profile=(t, [size * (i % 2) for i in range(len(t))]))


#: Finite records, ordinary or at the edge of f64 (a_g near 1e308 overflows f = -m a_g).
records = st.builds(
    mf.GroundMotion,
    st.lists(st.one_of(st.floats(-20.0, 20.0), finite_values), min_size=1, max_size=50).map(
        np.array
    ),
    st.floats(1e-3, 0.05),
)


def positive(ordinary: tuple[float, float]) -> st.SearchStrategy[float]:
    """Finite floats > 0: mostly in the `ordinary` range, sometimes anywhere up to f64's
    edges."""
    return st.one_of(
        st.floats(*ordinary),
        st.floats(min_value=0.0, exclude_min=True, allow_infinity=False),
    )


#: Valid plants: ordinary and extreme, drawn inside every range (docs/method.md section 1), kept
#: when their products (alpha0 kappa, (1 - alpha0) D kappa, ...) are representable too.
plant_kwargs = st.fixed_dictionaries(
    {
        "m": positive((1e3, 1e6)),
        "c": st.one_of(st.just(0.0), positive((1e2, 1e5))),
        "kappa": positive((1e5, 1e8)),
        "alpha0": st.floats(0.0, 1.0, exclude_min=True, exclude_max=True),
        "D": positive((0.01, 2.0)),
        "A": positive((0.1, 2.0)),
        "beta0": st.floats(-0.4, 2.0),
        "lam": st.floats(0.5, 2.0),  # beta0 + lam > 0
        "n": st.one_of(st.floats(1.0, 5.0), st.floats(min_value=1.0, allow_infinity=False)),
    }
).filter(lambda kw: not violations_of_params(kw))
plant_params = st.one_of(st.just(PARAMS), plant_kwargs.map(lambda kw: mf.IsolatorParams(**kw)))


@SETTINGS
@given(
    gm=records,
    params=plant_params,
    fault=faults(),
    dt=st.sampled_from(["ok"] * 15 + [0.0, -1e-3, math.nan, math.inf, 5e-324]).flatmap(
        lambda d: st.floats(1e-4, 1e-2) if d == "ok" else st.just(d)
    ),
    duration=st.sampled_from(["none"] * 4 + ["ok"] * 8 + [-1.0, math.nan, math.inf]).flatmap(
        lambda d: st.none() if d == "none" else st.floats(0.0, 1.0) if d == "ok" else st.just(d)
    ),
)
def test_simulate_returns_finite_arrays_or_a_documented_error(
    gm: mf.GroundMotion, params: mf.IsolatorParams, fault: Any, dt: float, duration: Any
) -> None:
    try:
        sim = mf.simulate(gm, params=params, fault=fault, dt=dt, duration=duration)
    except (mf.ParameterError, mf.InputError, mf.SimulationDiverged) as e:
        # InputError: a record whose force m a_g overflows f64.
        event(f"outcome: {type(e).__name__}")
        if isinstance(e, mf.SimulationDiverged):
            assert math.isfinite(e.time) and e.time >= 0.0
        return
    span = gm.duration if duration is None else duration
    # floor(duration / dt) + 1 samples, with the core's allowance of 1e-12 for rounding.
    assert len(sim) == math.floor(span / dt * (1 + 1e-12)) + 1
    event("outcome: finite arrays")
    assert_finite(sim.t, sim.x, sim.v, sim.w, sim.phi, sim.f, sim.delta_a)


def test_the_first_sample_is_checked_too() -> None:
    # m a_g = 1.9e308, beyond f64's largest (1.8e308): f would be [-inf].
    with pytest.raises(mf.InputError, match="`accel`"):
        mf.simulate(mf.GroundMotion([1.2e303], dt=0.01), params=PARAMS)
    # (1 - alpha0) D kappa overflows, so Phi = inf * w would be NaN at w = 0.
    with pytest.raises(mf.ParameterError, match="D kappa"):
        mf.IsolatorParams(kappa=8.3e239, alpha0=0.25, D=2.9e68)


#: Measured signals of a healthy plant, reused by the detector properties (a real stream
#: exercises the observer; random arrays then corrupt it).
BASE = mf.simulate(mf.GroundMotion(np.sin(np.linspace(0.0, 30.0, 101)) * 3.0, dt=0.01))


@st.composite
def spoiled(draw: st.DrawFn, signal: np.ndarray) -> Any:
    """`signal` (a slice of a real stream) as it is, with some samples replaced by any
    value, or replaced altogether by something array-like."""
    n = signal.size
    how = draw(st.sampled_from(["as is"] * 4 + ["values"] * 2 + ["replaced"]))
    if how == "as is":
        return signal
    if how == "values":
        out = signal.copy()
        for i in draw(st.lists(st.integers(0, n - 1), max_size=5)) if n else []:
            out[i] = draw(sample_values)
        return out
    return draw(array_likes(length=draw(st.sampled_from([n, n, max(n - 1, 0), n + 1, 0]))))


@st.composite
def detect_inputs(draw: st.DrawFn) -> tuple[Any, Any, Any, Any, Any]:
    n = draw(st.integers(0, 60))
    start = draw(st.integers(0, len(BASE) - 61))
    real = [a[start : start + n].copy() for a in (BASE.t, BASE.x, BASE.v, BASE.phi)]
    arrays = [draw(spoiled(a)) for a in real]
    dt = draw(st.one_of(st.none(), st.just(1e-3), st.floats(9.98e-4, 1.002e-3), any_float))
    return (*arrays, dt)


#: The paper's gains, and gains far beyond RK4's stability limit at dt = 1e-3.
SOME_GAINS = st.sampled_from([None] * 3 + [mf.DetectorGains(k1=1e4)])


@SETTINGS
@given(detect_inputs(), SOME_GAINS)
def test_detect_returns_finite_arrays_or_a_documented_error(
    inputs: tuple[Any, Any, Any, Any, Any], gains: Any
) -> None:
    t, x, v, phi, dt = inputs
    try:
        res = mf.detect(t, x, v, phi, gains=gains, dt=dt)
    except DOCUMENTED as e:
        event(f"outcome: {type(e).__name__}")
        if isinstance(e, mf.SimulationDiverged):
            assert math.isfinite(e.time)
        return
    event("outcome: finite arrays")
    samples = [converted(a) for a in (t, x, v, phi)]
    assert len(res) == len(samples[0]) >= 4
    assert_finite(
        res.t, res.f_hat, res.y_hat, res.y_hat_dot, res.x_h, res.y_h, res.w_h,
        res.w_hat, res.w_hat_dot, res.w_h_dot, res.residual,
    )  # fmt: skip
    if dt is not None:
        assert abs((samples[0][-1] - samples[0][0]) / (len(res) - 1) - dt) <= 1e-3 * dt


def expected_dropped(
    x: np.ndarray, v: np.ndarray, phi: np.ndarray, p: mf.IsolatorParams
) -> np.ndarray:
    """Which samples the detector must drop: any value non-finite, or finite values so
    large that w_hat of eq (2) overflows. The core evaluates w_hat as
    ``(phi - (alpha0 kappa) x) * (1 / ((1 - alpha0) D kappa))``; the same order here."""
    with np.errstate(over="ignore", invalid="ignore"):
        elastic = p.alpha0 * p.kappa
        inv_hysteretic = 1.0 / ((1.0 - p.alpha0) * p.D * p.kappa)
        w_hat = (phi - elastic * x) * inv_hysteretic
    return ~(np.isfinite(x) & np.isfinite(v) & np.isfinite(w_hat))


@st.composite
def blocks(draw: st.DrawFn) -> tuple[Any, Any, Any]:
    """One block of a stream for update_many, from the real stream, spoiled or not."""
    n = draw(st.integers(0, 120))
    start = draw(st.integers(0, len(BASE) - 121))
    x, v, phi = (draw(spoiled(a[start : start + n])) for a in (BASE.x, BASE.v, BASE.phi))
    return x, v, phi


@SETTINGS
@given(st.lists(blocks(), min_size=1, max_size=4), st.integers(3, 50), SOME_GAINS)
def test_update_many_returns_residuals_or_a_documented_error(
    blocks: list[tuple[Any, Any, Any]], lag: int, gains: Any
) -> None:
    det = mf.Detector(lag=lag, gains=gains)
    taken = [np.empty(0)] * 3
    for x, v, phi in blocks:
        before = det.samples_seen
        try:
            rs, valid = det.update_many(x, v, phi, return_valid=True)
        except DOCUMENTED as e:
            event(f"block: {type(e).__name__}")
            if isinstance(e, mf.SimulationDiverged):
                assert math.isfinite(e.time)
                # Taken in up to and including the failing sample.
                seen = det.samples_seen - before
                samples = [converted(a)[:seen] for a in (x, v, phi)]
                taken = [np.concatenate([t, s]) for t, s in zip(taken, samples)]
                break
            assert det.samples_seen == before  # a refused block takes nothing in
            continue
        event("block: residuals")
        samples = [converted(a) for a in (x, v, phi)]
        taken = [np.concatenate([t, s]) for t, s in zip(taken, samples)]
        assert rs.shape == valid.shape == samples[0].shape
        # The documented warm-up NaN prefix (outputs i < lag on a fresh detector), then
        # finite residuals.
        index = before + np.arange(rs.size)
        assert np.all(np.isnan(rs[index < lag])) and np.all(np.isfinite(rs[index >= lag]))
        assert not valid[index < lag].any()
    assert det.samples_seen == taken[0].size
    assert det.dropped_samples == int(expected_dropped(taken[0], taken[1], taken[2], PARAMS).sum())


@st.composite
def streams_with_bursts(draw: st.DrawFn) -> tuple[list[np.ndarray], np.ndarray, int]:
    """A real stream with bursts of NaN, inf or overflowing values in random channels."""
    n = draw(st.integers(1, 400))
    start = draw(st.integers(0, len(BASE) - 401))
    signals = [a[start : start + n].copy() for a in (BASE.x, BASE.v, BASE.phi)]
    for _ in range(draw(st.integers(0, 5))):
        lo = draw(st.integers(0, n - 1))
        hi = draw(st.integers(lo + 1, min(n, lo + 80)))
        channel = draw(st.integers(0, 2))
        # Non-finite values, or (in x) finite ones beyond 5e301, at which alpha0 kappa x
        # and so w_hat overflow: dropouts all. (A huge finite v or phi is a sample, one
        # that makes the detector diverge: see the update_many property.)
        dropouts = [math.nan, math.inf, -math.inf] + ([1e307, -1e303] if channel == 0 else [])
        bad = draw(st.sampled_from(dropouts))
        signals[channel][lo:hi] = bad
    dropped = expected_dropped(signals[0], signals[1], signals[2], PARAMS)
    return signals, dropped, draw(st.integers(3, 50))


@SETTINGS
@given(streams_with_bursts(), st.integers(1, 400))
def test_bursts_are_counted_flagged_and_bridged(
    stream: tuple[list[np.ndarray], np.ndarray, int], block: int
) -> None:
    (x, v, phi), dropped, lag = stream
    det = mf.Detector(lag=lag)
    parts = [
        det.update_many(x[i : i + block], v[i : i + block], phi[i : i + block], return_valid=True)
        for i in range(0, x.size, block)
    ]
    rs = np.concatenate([p[0] for p in parts])
    valid = np.concatenate([p[1] for p in parts])
    assert det.dropped_samples == int(dropped.sum())
    assert np.all(np.isnan(rs[:lag])) and np.all(np.isfinite(rs[lag:]))
    # valid[j]: output j is the residual of sample i = j - lag, flagged iff a dropout lies
    # in its spline window [i - lag, i + lag] = [j - 2 lag, j].
    j = np.arange(rs.size)
    last_dropout = np.maximum.accumulate(np.where(dropped, j, -(10**9)))
    np.testing.assert_array_equal(valid, (j >= lag) & (last_dropout < j - 2 * lag))
    assert det.last_output_valid == (bool(valid[-1]) if rs.size else False)


@SETTINGS
@given(st.floats(allow_nan=True, allow_infinity=True), st.integers(0, 40))
def test_update_never_fails_on_a_number(value: float, warm: int) -> None:
    # Any float is a sample or a dropout; the only error is divergence, which then repeats.
    det = mf.Detector(lag=3)
    for k in range(warm):
        det.update(BASE.x[k], BASE.v[k], BASE.phi[k])
    try:
        for _ in range(10):
            r = det.update(value, value, value)
            assert r is None or math.isfinite(r)
    except mf.SimulationDiverged as e:
        assert math.isfinite(e.time)
        with pytest.raises(mf.SimulationDiverged):
            det.update(0.0, 0.0, 0.0)


@SETTINGS
@given(st.binary(max_size=3000), st.integers(0, 2383), st.integers(1, 255))
def test_from_bytes_loads_checkpoints_only(data: bytes, position: int, mask: int) -> None:
    try:
        mf.Detector.from_bytes(data)
    except mf.InputError as e:
        assert "`checkpoint`" in str(e)
    else:  # a random byte string that is a valid checkpoint: impossible in practice
        raise AssertionError("random bytes loaded")
    good = bytearray(CHECKPOINT)
    assume(position < len(good))
    good[position] ^= mask
    with pytest.raises(mf.InputError, match="`checkpoint`"):
        mf.Detector.from_bytes(bytes(good))


def _checkpoint() -> bytes:
    det = mf.Detector()
    det.update_many(BASE.x[:300], BASE.v[:300], BASE.phi[:300])
    return det.to_bytes()


CHECKPOINT = _checkpoint()


# --------------------------------------------------------------------------------------
# Faults: built or refused, and dA(t) defined at every time but NaN
# --------------------------------------------------------------------------------------

maybe_float = st.one_of(st.none(), st.floats(-2.0, 20.0), any_float)


@st.composite
def fault_arguments(draw: st.DrawFn) -> dict[str, Any]:
    """Keyword arguments of Fault.stiffness/damping: a plausible step, a plausible profile,
    or any combination of anything."""
    form = draw(st.sampled_from(["step", "step", "profile", "anything"]))
    if form == "step":
        start = draw(st.one_of(st.floats(0.0, 20.0), any_float))
        kwargs: dict[str, Any] = {
            "delta_a": draw(st.one_of(st.floats(-1.0, 1.0), any_float)),
            "start": start,
        }
        if draw(st.booleans()):
            kwargs["end"] = draw(st.one_of(st.none(), st.floats(0.0, 40.0), any_float))
        return kwargs
    if form == "profile":
        n = draw(st.integers(1, 6))
        t = draw(st.lists(st.floats(0.0, 10.0), min_size=n, max_size=n, unique=True))
        delta_a = draw(st.lists(st.floats(-1.0, 1.0), min_size=n, max_size=n))
        return {"profile": draw(spoiled_profile(sorted(t), delta_a))}
    kwargs = {}
    for name in ("delta_a", "start", "end"):
        if draw(st.booleans()):
            kwargs[name] = draw(st.one_of(st.none(), any_float))
    if draw(st.booleans()):
        n = draw(st.integers(0, 6))
        kwargs["profile"] = draw(spoiled_profile(draw(array_likes(length=n)), draw(array_likes())))
    return kwargs


@st.composite
def spoiled_profile(draw: st.DrawFn, t: Any, delta_a: Any) -> Any:
    """A `profile=` argument: the pair (t, delta_a) in some container, or not a pair."""
    how = draw(st.sampled_from(["tuple"] * 4 + ["list", "array", "dict", "triple", "scalar"]))
    if how == "array":
        try:
            return np.array([t, delta_a], dtype=np.float64)
        except (ValueError, TypeError):
            return (t, delta_a)
    return {
        "tuple": (t, delta_a),
        "list": [t, delta_a],
        "dict": {"t": t, "delta_a": delta_a},
        "triple": (t, delta_a, t),
        "scalar": 1.0,
    }[how]


@SETTINGS
@given(
    st.sampled_from([mf.Fault.stiffness, mf.Fault.damping]),
    fault_arguments(),
    st.one_of(any_float, array_likes()),
)
def test_faults_are_built_or_refused_and_defined_at_any_time(
    build: Any, kwargs: dict[str, Any], t: Any
) -> None:
    try:
        fault = build(**kwargs)
    except DOCUMENTED as e:
        assert not isinstance(e, mf.SimulationDiverged)
        event(f"build: {type(e).__name__}")
        return
    event("build: Fault")
    assert fault == build(**kwargs)
    try:
        value = fault.delta_a_at(t)
    except (mf.InputError, TypeError) as e:
        event(f"delta_a_at: {type(e).__name__}")
        return
    event("delta_a_at: value")
    assert np.all(np.isfinite(value))
    assert not np.any(np.isnan(np.asarray(t, dtype=np.float64)))


# --------------------------------------------------------------------------------------
# Record files: a mangled file is a GroundMotion or an InputError, nothing else
# --------------------------------------------------------------------------------------

GOOD_AT2 = (
    "PEER NGA STRONG MOTION DATABASE RECORD\n"
    "Test Event, 1/2/2000, Some Station, 90\n"
    "ACCELERATION TIME SERIES IN UNITS OF G\n"
    "NPTS=   7, DT=   .0100 SEC,\n"
    "  .1E-02  .2E-02  -.1E-02  .3E-02  .1E-02\n"
    "  -.2E-02  .1E-02\n"
).encode()
GOOD_CSV = b"time,acc (g)\n0.00,0.1\n0.02,-0.2\n0.04,0.3\n0.06,0.05\n"


@st.composite
def mangled(draw: st.DrawFn, good: bytes) -> bytes:
    """`good` with a few bytes deleted, inserted or replaced, or truncated."""
    data = bytearray(good)
    for _ in range(draw(st.integers(1, 4))):
        how = draw(st.sampled_from(["delete", "insert", "replace", "truncate"]))
        i = draw(st.integers(0, max(len(data) - 1, 0)))
        if how == "delete" and data:
            del data[i]
        elif how == "insert":
            data[i:i] = draw(
                st.sampled_from(
                    [
                        b"9",
                        b".",
                        b"-",
                        b"E",
                        b" ",
                        b"\n",
                        b",",
                        b"nan",
                        b"\x00",
                        b"\xff",
                        b"NPTS=",
                        b"1e999",
                    ]
                )
            )
        elif how == "replace" and data:
            data[i] = draw(st.integers(0, 255))
        else:
            del data[i:]
    return bytes(data)


@SETTINGS
@given(st.one_of(mangled(GOOD_AT2), st.binary(max_size=200)))
def test_a_mangled_at2_file_is_read_or_refused(data: bytes) -> None:
    _read_or_refuse(mf.records.read_at2, "rec.AT2", data)


@SETTINGS
@given(st.one_of(mangled(GOOD_CSV), st.binary(max_size=200)))
def test_a_mangled_csv_file_is_read_or_refused(data: bytes) -> None:
    _read_or_refuse(mf.records.read_csv, "rec.csv", data)


def _read_or_refuse(reader: Any, name: str, data: bytes) -> None:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / name
        path.write_bytes(data)
        try:
            gm = reader(path)
        except mf.InputError as e:
            assert str(e).startswith(str(path)) or "units" in str(e), e
            event("InputError")
            return
    event("GroundMotion")
    assert gm.dt > 0 and math.isfinite(gm.dt)
    assert gm.accel.size >= 1 and np.all(np.isfinite(gm.accel))
