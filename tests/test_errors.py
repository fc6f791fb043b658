"""Bad inputs -> the right exception class with a message that names what broke.

Every row is (call, exception class, fragment of the message). No input may crash the
interpreter or surface a Rust panic (``pyo3_runtime.PanicException``, a BaseException).
"""

# The TypeError rows pass mistyped arguments on purpose (the stubs rightly reject them).
# mypy: disable-error-code="arg-type,call-arg"

from __future__ import annotations

import math
import pickle
import subprocess
import sys
import textwrap
from typing import Any, Callable

import mrfault as mf
import numpy as np
import pytest
from synthetic import el_centro_like

NAN, INF = math.nan, math.inf
GM = mf.GroundMotion([0.0, 1.0, -1.0, 0.5], dt=0.01)
T = np.arange(10) * 1e-3
ZEROS = np.zeros(10)


def detect(**overrides: Any) -> Callable[[], object]:
    """A detect call on 10 valid samples with some arguments replaced."""
    args: dict[str, Any] = {"t": T, "x": ZEROS, "v": ZEROS, "phi": ZEROS}
    kwargs = {k: overrides.pop(k) for k in ("params", "gains") if k in overrides}
    args.update(overrides)
    return lambda: mf.detect(args["t"], args["x"], args["v"], args["phi"], **kwargs)


def update_many(x: Any, v: Any, phi: Any) -> Callable[[], object]:
    return lambda: mf.Detector().update_many(x, v, phi)


def case(call: Callable[[], object], error: type[BaseException], fragment: str) -> Any:
    return pytest.param(call, error, fragment, id=f"{error.__name__}: {fragment}")


PARAMETER_ERRORS = [
    case(lambda: mf.IsolatorParams(m=0.0), mf.ParameterError, "`m` = 0"),
    case(lambda: mf.IsolatorParams(m=NAN), mf.ParameterError, "`m` = NaN"),
    case(lambda: mf.IsolatorParams(c=-1.0), mf.ParameterError, "`c`"),
    case(lambda: mf.IsolatorParams(kappa=INF), mf.ParameterError, "`kappa`"),
    case(lambda: mf.IsolatorParams(alpha0=1.0), mf.ParameterError, "`alpha0` = 1 is invalid"),
    case(lambda: mf.IsolatorParams(alpha0=0.0), mf.ParameterError, "in (0, 1)"),
    case(lambda: mf.IsolatorParams(D=-0.1), mf.ParameterError, "`D`"),
    case(lambda: mf.IsolatorParams(A=0.0), mf.ParameterError, "`A`"),
    case(lambda: mf.IsolatorParams(n=0.5), mf.ParameterError, "`n` = 0.5"),
    case(lambda: mf.IsolatorParams(lam=-0.2), mf.ParameterError, "`beta0 + lam`"),
    case(lambda: mf.IsolatorParams(beta0=-INF), mf.ParameterError, "`beta0`"),
    case(lambda: mf.DetectorGains(k1=0.0), mf.ParameterError, "`k1`"),
    case(lambda: mf.DetectorGains(k2=-400.0), mf.ParameterError, "`k2`"),
    case(lambda: mf.DetectorGains(K=NAN), mf.ParameterError, "`K`"),
    case(lambda: mf.GroundMotion([0.0], dt=0.0), mf.ParameterError, "`dt`"),
    case(lambda: mf.simulate(GM, dt=-1e-3), mf.ParameterError, "`dt`"),
    case(lambda: mf.simulate(GM, duration=-1.0), mf.ParameterError, "`duration`"),
    case(lambda: mf.simulate(GM, duration=INF), mf.ParameterError, "`duration`"),
    case(
        lambda: mf.simulate(GM, fault=mf.Fault.stiffness(delta_a=-1.0, start=0.0)),
        mf.ParameterError,
        "A + dA > 0",
    ),
    case(lambda: mf.Fault.stiffness(delta_a=0.1, start=5.0, end=5.0), mf.ParameterError, "`end`"),
    case(lambda: mf.Fault.damping(delta_a=NAN, start=0.0), mf.ParameterError, "`delta_a`"),
    case(lambda: mf.Fault.damping(delta_a=0.1, start=INF), mf.ParameterError, "`start`"),
    case(lambda: mf.Fault.stiffness(delta_a=0.1), mf.ParameterError, "`start` is missing"),
    case(lambda: mf.Fault.stiffness(start=1.0), mf.ParameterError, "`delta_a` is missing"),
    case(lambda: mf.Fault.damping(), mf.ParameterError, "`delta_a` is missing"),
    case(
        lambda: mf.Fault.stiffness(delta_a=0.1, start=0.0, profile=([0.0], [0.1])),
        mf.ParameterError,
        "not both",
    ),
    case(lambda: mf.Fault.damping(end=3.0, profile=([0.0], [0.1])), mf.ParameterError, "not both"),
    case(lambda: mf.Detector(dt=0.0), mf.ParameterError, "`dt`"),
    case(lambda: mf.Detector(lag=2), mf.ParameterError, "`lag` = 2"),
    case(lambda: mf.Detector(lag=51), mf.ParameterError, "[3, 50]"),
    case(lambda: mf.Detector(lag=-1), mf.ParameterError, "`lag` = -1"),
    case(lambda: mf.Detector(gains=mf.DetectorGains(), dt=NAN), mf.ParameterError, "`dt`"),
]

INPUT_ERRORS = [
    case(lambda: mf.GroundMotion([], dt=0.01), mf.InputError, "`accel` is invalid: is empty"),
    case(lambda: mf.GroundMotion([0.0, NAN], dt=0.01), mf.InputError, "element 1 is NaN"),
    case(lambda: mf.GroundMotion([0.0, -INF], dt=0.01), mf.InputError, "element 1 is -inf"),
    case(
        lambda: mf.GroundMotion(np.zeros((2, 2)), dt=0.01),
        mf.InputError,
        "`accel` is invalid: must be a 1-D array, got shape (2, 2)",
    ),
    case(lambda: mf.GroundMotion(1.0, dt=0.01), mf.InputError, "got shape ()"),
    case(detect(x=np.zeros(9)), mf.InputError, "`x` is invalid: has length 9, must match t (10)"),
    case(detect(phi=np.zeros(11)), mf.InputError, "`phi`"),
    case(detect(v=np.zeros((10, 1))), mf.InputError, "`v` is invalid: must be a 1-D array"),
    case(detect(phi=np.r_[ZEROS[:9], NAN]), mf.InputError, "`phi` is invalid: element 9"),
    case(detect(t=T[::-1]), mf.InputError, "must be increasing"),
    case(detect(t=np.r_[T[:5], T[5:] + 1e-4]), mf.InputError, "uniformly spaced"),
    case(detect(t=np.r_[T[:9], INF]), mf.InputError, "`t`"),
    case(
        lambda: mf.detect(T[:3], ZEROS[:3], ZEROS[:3], ZEROS[:3]),
        mf.InputError,
        "at least 4",
    ),
    case(lambda: mf.detect([], [], [], []), mf.InputError, "`t`"),
    case(update_many(ZEROS, ZEROS[:5], ZEROS), mf.InputError, "`v` is invalid: has length 5"),
    case(update_many(ZEROS, ZEROS, np.zeros((2, 5))), mf.InputError, "`phi`"),
    case(
        lambda: mf.Fault.stiffness(profile=([0.0, 0.0], [0.0, 1.0])),
        mf.InputError,
        "strictly increasing",
    ),
    case(lambda: mf.Fault.stiffness(profile=([0.0], [0.0, 1.0])), mf.InputError, "length"),
    case(lambda: mf.Fault.damping(profile=([], [])), mf.InputError, "empty"),
    case(lambda: mf.Fault.damping(profile=([0.0, NAN], [0.0, 1.0])), mf.InputError, "profile t"),
    case(lambda: mf.Detector.from_bytes(b"not a checkpoint"), mf.InputError, "`checkpoint`"),
]

TYPE_ERRORS = [
    case(detect(t=["a", "b"]), TypeError, "`t` must be a 1-D array of real numbers"),
    case(detect(x=np.ones(10, dtype=complex)), TypeError, "`x`"),
    case(detect(v=[object()] * 10), TypeError, "`v`"),
    case(detect(phi=None), TypeError, "`phi` must be a 1-D array of real numbers"),
    case(lambda: mf.GroundMotion("abc", dt=0.01), TypeError, "`accel`"),
    case(lambda: mf.GroundMotion(np.array(["2020-01-01"], "M8[D]"), dt=1.0), TypeError, "dtype"),
    case(update_many(ZEROS, ZEROS, "phi"), TypeError, "`phi`"),
    case(lambda: mf.Fault.stiffness(profile=1.0), TypeError, "`profile` must be a pair"),
    case(lambda: mf.Fault.stiffness(profile=([0.0], [0.0], [0.0])), TypeError, "`profile`"),
    case(lambda: mf.Fault.stiffness(profile=(["a"], [0.0])), TypeError, "`profile t`"),
    case(lambda: mf.Fault.stiffness(delta_a="big", start=0.0), TypeError, "'delta_a'"),
    case(lambda: mf.Detector().update("x", 0.0, 0.0), TypeError, "'x'"),
    case(lambda: mf.Detector(lag=2.5), TypeError, "'lag'"),
    case(lambda: mf.simulate([0.0, 1.0]), TypeError, "'ground_motion'"),
    case(lambda: mf.simulate(GM, params=mf.DetectorGains()), TypeError, "'params'"),
    case(lambda: mf.IsolatorParams(mass=1.0), TypeError, "mass"),
]


@pytest.mark.parametrize("call, error, fragment", PARAMETER_ERRORS + INPUT_ERRORS + TYPE_ERRORS)
def test_bad_input_raises(call: Callable[[], object], error: type, fragment: str) -> None:
    with pytest.raises(error) as info:
        call()
    # PyO3 names a mistyped argument in a note ("while processing 'x'").
    message = "\n".join([str(info.value), *getattr(info.value, "__notes__", [])])
    assert fragment in message


def test_the_exception_hierarchy() -> None:
    assert issubclass(mf.ParameterError, mf.MrFaultError)
    assert issubclass(mf.ParameterError, ValueError)
    assert issubclass(mf.InputError, mf.MrFaultError)
    assert issubclass(mf.InputError, ValueError)
    assert issubclass(mf.SimulationDiverged, mf.MrFaultError)
    assert issubclass(mf.SimulationDiverged, RuntimeError)
    assert issubclass(mf.MrFaultError, Exception)
    assert not issubclass(mf.ParameterError, mf.InputError)
    with pytest.raises(ValueError):  # catchable as the built-in base
        mf.IsolatorParams(m=-1.0)


@pytest.fixture(scope="module")
def strong_record() -> mf.GroundMotion:
    return el_centro_like()


def test_a_negative_damping_fault_diverges(strong_record: mf.GroundMotion) -> None:
    # PAPER.md section 2: dA = -0.2 (damping) on El Centro destabilises the plant.
    start, end = 10.0, 20.0
    fault = mf.Fault.damping(delta_a=-0.2, start=start, end=end)
    with pytest.raises(mf.SimulationDiverged) as info:
        mf.simulate(strong_record, fault=fault)
    error = info.value
    assert isinstance(error.time, float)
    assert start < error.time < end
    assert f"t = {error.time} s" in str(error)
    assert "|w|" in str(error)
    # The time survives pickling (e.g. from a worker process).
    clone = pickle.loads(pickle.dumps(error))
    assert (type(clone), clone.time, str(clone)) == (mf.SimulationDiverged, error.time, str(error))


def test_unstable_gains_diverge_in_detect_and_the_detector() -> None:
    # RK4 on k1 dt = 100 is far beyond its stability limit: the observer blows up.
    gm = el_centro_like(duration=5.0)
    sim = mf.simulate(gm)
    gains = mf.DetectorGains(k1=1e5, k2=1e5)
    with pytest.raises(mf.SimulationDiverged, match="detector state left its bounds") as info:
        mf.detect(sim.t, sim.x, sim.v, sim.phi, gains=gains)
    assert 0.0 < info.value.time <= sim.t[-1]
    det = mf.Detector(gains=gains)
    with pytest.raises(mf.SimulationDiverged):
        det.update_many(sim.x, sim.v, sim.phi)
    with pytest.raises(mf.SimulationDiverged):  # it stays diverged ...
        det.update(0.0, 0.0, 0.0)
    det.reset()  # ... until reset
    assert det.update(0.0, 0.0, 0.0) is None


def test_errors_can_be_raised_by_python_code() -> None:
    # records.py raises InputError with a message alone.
    assert str(mf.InputError("f.csv:3: bad")) == "f.csv:3: bad"
    assert math.isnan(mf.SimulationDiverged("lost").time)
    assert mf.SimulationDiverged("at 3 s", 3.0).time == 3.0


EXTREMES = [0.0, -0.0, 1e-308, 5e-324, 1e308, -1e308, INF, -INF, NAN, 1.0, -1.0]


@pytest.mark.parametrize("name", ["m", "c", "kappa", "alpha0", "D", "A", "beta0", "lam", "n"])
def test_extreme_parameters_never_panic(name: str) -> None:
    """Every extreme value is either rejected with ParameterError or simulates and detects
    to a result or a documented error: never a panic, never a non-finite array."""
    rng = np.random.default_rng(7)
    gm = mf.GroundMotion(rng.normal(0.0, 3.0, 51), dt=0.02)
    for value in EXTREMES:
        try:
            params = mf.IsolatorParams(**{name: value})
        except mf.ParameterError:
            continue
        try:
            sim = mf.simulate(gm, params=params, duration=0.2)
            res = mf.detect(sim.t, sim.x, sim.v, sim.phi, params=params)
        except mf.MrFaultError:
            continue
        for column in (sim.x, sim.v, sim.w, sim.phi, res.residual, res.f_hat):
            assert np.all(np.isfinite(column)), (name, value)


@pytest.mark.parametrize("value", EXTREMES)
def test_extreme_samples_never_panic(value: float) -> None:
    det = mf.Detector()
    for _ in range(30):
        try:
            det.update(value, value, value)
        except mf.SimulationDiverged:
            break
    try:
        mf.detect(T, np.full(10, value), ZEROS, ZEROS)
    except mf.MrFaultError:
        pass
    try:
        mf.simulate(mf.GroundMotion([value, value], dt=0.01))
    except mf.MrFaultError:
        pass


def _run_isolated(code: str) -> subprocess.CompletedProcess[str]:
    """Run `code` in a fresh interpreter, so that an abort cannot take pytest down."""
    return subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        check=False,
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_an_impossible_simulation_length_is_an_error_not_an_abort() -> None:
    done = _run_isolated(
        """
        import mrfault as mf
        try:
            mf.simulate(mf.GroundMotion([0.0, 1.0], 0.01), duration=1e12)
        except mf.ParameterError:
            print("raised")
        """
    )
    assert done.returncode == 0 and "raised" in done.stdout, done.stderr[-300:]


def test_a_grid_too_fine_to_count_is_an_error() -> None:
    with pytest.raises(mf.ParameterError):
        mf.simulate(GM, dt=1e-300, duration=1.0)
