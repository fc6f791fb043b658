"""The benchmark baselines (``benches/mrbench``) against the independent reference.

``baseline_numba`` and ``baseline_scipy`` must solve the same problem as
``tests/reference.py`` (and so as the Rust core), else ``python benches/run.py`` would
compare speeds of different computations. Checked on a 15 s seeded synthetic record with a
stiffness and a damping fault; skipped without numba or scipy (``mrfault[bench]``).

The baselines are not installed with mrfault: they are imported from the repository's
``benches/`` folder, put on ``sys.path`` here.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest
from reference import PAPER_GAINS, PAPER_PARAMS, detect_ref, simulate_ref

BENCHES = Path(__file__).resolve().parents[1] / "benches"
if str(BENCHES) not in sys.path:
    sys.path.insert(0, str(BENCHES))

bench = importlib.import_module("mrbench")
_pkg = bench.__name__
runner = importlib.import_module(f"{_pkg}.runner")
common = importlib.import_module(f"{_pkg}._common")


# Record: 15 s at 100 Hz (as El Centro), seeded sum of sinusoids 0.3-5 Hz under a
# build-up/decay envelope, scaled to a peak of 3 m/s^2 (El Centro's is 2.76 m/s^2).
REC_DT = 0.01
DURATION = 15.0
SEED = 2010
PGA = 3.0
FAULTS = {
    "stiffness": {"kind": "stiffness", "delta_a": -0.2, "start": 5.0, "end": 10.0},
    "damping": {"kind": "damping", "delta_a": 0.2, "start": 5.0, "end": 10.0},
}

#: numba vs reference, relative to the state's / residual's peak. Same RK4, same spline,
#: different order of floating-point operations (the reference writes eq (3) as printed,
#: the baseline folds constants as the Rust core does): rounding differences of ~1e-16
#: in the states, amplified by the spline derivative (~1/dt) and K = 45 in the residual,
#: and by the cancellation in f_hat = z + x + k2 m v (|z| ~ 60 |f_hat|); measured ~1e-14
#: (states), 5e-13 (f_hat) and ~1e-11 (residual).
NUMBA_STATE_RTOL = 1e-11
NUMBA_RESIDUAL_RTOL = 1e-8
#: SciPy vs reference: only to the ODE tolerance, and loosely at the fault's jumps, which
#: RK4 and RK45 discretise differently (explained in benches/mrbench/runner.py): beyond
#: EDGE_WINDOW of the jumps, overall, and in RMS.
SCIPY_RESIDUAL_RTOL = runner.SCIPY_RESIDUAL_RTOL
SCIPY_RESIDUAL_RTOL_SMOOTH = runner.SCIPY_RESIDUAL_RTOL_SMOOTH
SCIPY_RESIDUAL_RMS_RTOL = runner.SCIPY_RESIDUAL_RMS_RTOL
#: RK45 at rtol 1e-6 on the states: global errors of a few 1e-4 of the peak, compounding
#: over the record (measured 2e-4 on 53 s of El Centro, up to 4e-4 here).
SCIPY_STATE_RTOL = 2e-3


def synthetic_record() -> np.ndarray:
    rng = np.random.default_rng(SEED)
    t = np.arange(round(DURATION / REC_DT) + 1) * REC_DT
    freqs = rng.uniform(0.3, 5.0, 30)
    phases = rng.uniform(0.0, 2.0 * np.pi, 30)
    amps = rng.uniform(0.5, 1.0, 30)
    a = (amps[:, None] * np.sin(2 * np.pi * freqs[:, None] * t + phases[:, None])).sum(0)
    a *= (t / 2.0) ** 2 * np.exp(-t / 4.0)
    return a * (PGA / np.max(np.abs(a)))


@pytest.fixture(scope="module")
def record():
    return synthetic_record()


@pytest.fixture(scope="module", params=sorted(FAULTS))
def case(request, record):
    fault = FAULTS[request.param]
    sim = simulate_ref(record, REC_DT, PAPER_PARAMS, fault, dt=1e-3)
    det = detect_ref(sim["t"], sim["x"], sim["v"], sim["phi"], PAPER_PARAMS, PAPER_GAINS)
    return fault, {**sim, **det}


def _rel(a, b) -> float:
    return float(np.max(np.abs(np.asarray(a) - b)) / np.max(np.abs(b)))


def test_numba_matches_reference(record, case):
    pytest.importorskip("numba")
    baseline = importlib.import_module(f"{_pkg}.baseline_numba")
    fault, ref = case
    out = baseline.simulate_and_detect(record, REC_DT, PAPER_PARAMS, fault, dt=1e-3)
    np.testing.assert_array_equal(out["t"], ref["t"])
    np.testing.assert_array_equal(out["delta_a"], ref["delta_a"])
    for key in ("x", "v", "w", "phi", "f", "f_hat", "y_hat", "x_h", "y_h", "w_h", "w_hat"):
        assert _rel(out[key], ref[key]) <= NUMBA_STATE_RTOL, key
    for key in ("w_hat_dot", "w_h_dot", "residual"):
        assert _rel(out[key], ref[key]) <= NUMBA_RESIDUAL_RTOL, key


def test_scipy_matches_reference(record, case):
    pytest.importorskip("scipy")
    baseline = importlib.import_module(f"{_pkg}.baseline_scipy")
    fault, ref = case
    out = baseline.simulate_and_detect(record, REC_DT, PAPER_PARAMS, fault, dt=1e-3)
    np.testing.assert_array_equal(out["t"], ref["t"])
    for key in ("x", "v", "w", "x_h", "y_h", "w_h"):
        assert _rel(out[key], ref[key]) <= SCIPY_STATE_RTOL, key
    agree = runner.residual_agreement(
        ref["t"],
        ref["residual"],
        out["residual"],
        (fault["start"], fault["end"]),
        runner.EDGE_WINDOW,
    )
    assert agree["max_rel"] <= SCIPY_RESIDUAL_RTOL, agree
    assert agree["smooth_rel"] <= SCIPY_RESIDUAL_RTOL_SMOOTH, agree
    assert agree["rms_rel"] <= SCIPY_RESIDUAL_RMS_RTOL, agree


def test_residual_sees_the_fault(record, case):
    """The comparison is not vacuous: the residual is much larger during the fault."""
    fault, ref = case
    t, r = ref["t"], np.abs(ref["residual"])
    during = (t >= fault["start"]) & (t < fault["end"])
    before = t < fault["start"] - 0.5
    assert r[during].max() > 5 * r[before].max()


def test_numba_spline_is_scipys_not_a_knot():
    """The O(N) slope solve equals CubicSpline's not-a-knot derivative at the knots."""
    pytest.importorskip("numba")
    interpolate = pytest.importorskip("scipy.interpolate")
    baseline = importlib.import_module(f"{_pkg}.baseline_numba")
    rng = np.random.default_rng(SEED)
    n, h = 50, 1e-3
    t = np.arange(n) * h
    x = rng.normal(0.0, 1e-3, n)
    phi = rng.normal(0.0, 1e5, n)
    out = baseline.detect(t, x, np.zeros(n), phi, PAPER_PARAMS)
    expected = interpolate.CubicSpline(t, out["w_hat"])(t, 1)
    np.testing.assert_allclose(
        out["w_hat_dot"], expected, rtol=0, atol=1e-10 * np.max(np.abs(expected))
    )


def test_missing_dependency_names_the_extra():
    with pytest.raises(bench.MissingBenchDependency, match=r'pip install "mrfault\[bench\]"'):
        bench.require("no_such_module_for_mrfault_tests", "the test")
    assert issubclass(bench.MissingBenchDependency, ImportError)


def test_table_rows():
    rows = [
        runner.faster_row("a", 500.0, 400.0),
        runner.at_most_row("b", 80.0, 60.0, "ns"),
        runner.Row("c", "not available"),
    ]
    assert [r.missed for r in rows] == [False, True, False]
    assert rows[0].verdict == "1.25 pass" and rows[1].verdict == "0.75 MISS"
    table = runner.format_table(rows).splitlines()
    assert table[0].split() == ["figure", "measured", "target", "ratio/pass"]
    assert len(table) == 2 + len(rows)


def test_the_baselines_take_the_paper_defaults_from_mrfault():
    # The benches read the defaults from mrfault (defined once, in the core); the tests'
    # reference keeps its own copy on purpose, so this checks the two agree.
    assert common.PAPER_PARAMS == {k: float(v) for k, v in PAPER_PARAMS.items()}
    assert common.PAPER_GAINS == {k: float(v) for k, v in PAPER_GAINS.items()}


def test_the_installed_package_holds_no_benchmarks():
    import mrfault

    package = Path(mrfault.__file__).resolve().parent
    assert not (package / "benchmarks").exists()
    assert importlib.util.find_spec("mrfault.benchmarks") is None
