"""``mf.records.stochastic``: the ensemble against the model's own formulas.

The model (``python/mrfault/_stochastic.py``, docs/evaluating.md): ``a(t) = s e(t) y(t)``,
``y`` unit-variance white noise through the Kanai-Tajimi and Clough-Penzien filters,
``e`` Saragoni and Hart's envelope in Boore's (2003) parameters, ``s`` set by the expected
Arias intensity. The formulas are written out again here, from the papers, so that a
mistake in the module cannot agree with itself. Each statistical check's tolerance is a
number of standard errors of the ensemble's own scatter (:data:`SIGMAS`), all seeded.
"""

from __future__ import annotations

import math

import mrfault as mf
import numpy as np
import pytest

G = 9.80665
#: The ensemble: realisations, and the first seed.
REALISATIONS, SEED0 = 200, 1000
#: The model of the checks (a peak away from the default's 0.2 of the duration, so that
#: the argument is seen to act).
MODEL = dict(
    arias_intensity=2.0, duration=30.0, peak_time=9.0, frequency=2.0, damping=0.5,
    corner_frequency=0.3, corner_damping=0.7, dt=0.01,
)
#: Tolerance of every statistical check, in standard errors: about 40 bands or windows are
#: checked per test, and a two-sided 5-sigma excursion has a probability of 6e-7 each.
SIGMAS = 5.0


def _envelope(t: np.ndarray, peak: float, t_eta: float, eta: float = 0.05) -> np.ndarray:
    """Saragoni-Hart, Boore (2003) eq 9: peak 1 at eps t_eta, eta at t_eta."""
    eps = peak / t_eta
    b = -eps * math.log(eta) / (1.0 + eps * (math.log(eps) - 1.0))
    return (math.e / eps) ** b * (t / t_eta) ** b * np.exp(-(b / eps) * t / t_eta)


def _clough_penzien_power(f: np.ndarray) -> np.ndarray:
    """|H_KT H_CP|^2 (Clough & Penzien 1975) at frequencies f [Hz]."""
    w = 2 * np.pi * f
    wg, zg = 2 * np.pi * MODEL["frequency"], MODEL["damping"]
    wf, zf = 2 * np.pi * MODEL["corner_frequency"], MODEL["corner_damping"]
    kt = (wg**4 + 4 * zg**2 * wg**2 * w**2) / ((wg**2 - w**2) ** 2 + 4 * zg**2 * wg**2 * w**2)
    cp = w**4 / ((wf**2 - w**2) ** 2 + 4 * zf**2 * wf**2 * w**2)
    return kt * cp


@pytest.fixture(scope="module")
def ensemble() -> np.ndarray:
    return np.array([
        np.asarray(mf.records.stochastic(SEED0 + k, **MODEL).accel) for k in range(REALISATIONS)
    ])


def _times() -> np.ndarray:
    return np.arange(int(round(MODEL["duration"] / MODEL["dt"])) + 1) * MODEL["dt"]


def _scale(t: np.ndarray) -> float:
    e = _envelope(t, MODEL["peak_time"], MODEL["duration"])
    return math.sqrt(MODEL["arias_intensity"] * 2 * G / (math.pi * np.sum(e**2) * MODEL["dt"]))


def test_the_seed_reproduces_the_record() -> None:
    a = mf.records.stochastic(7, **MODEL)
    b = mf.records.stochastic(7, **MODEL)
    c = mf.records.stochastic(8, **MODEL)
    assert np.array_equal(np.asarray(a.accel), np.asarray(b.accel))
    assert not np.allclose(np.asarray(a.accel), np.asarray(c.accel))
    assert a.dt == MODEL["dt"] and len(a.accel) == len(_times())


def test_the_mean_arias_intensity_is_the_one_asked_for(ensemble: np.ndarray) -> None:
    arias = math.pi / (2 * G) * np.sum(ensemble**2, axis=1) * MODEL["dt"]
    error = abs(arias.mean() - MODEL["arias_intensity"])
    se = arias.std(ddof=1) / math.sqrt(REALISATIONS)
    print(f"Arias: mean {arias.mean():.4f} m/s (+- {se:.4f}), spread {arias.min():.3f} to "
          f"{arias.max():.3f}")
    assert error <= SIGMAS * se


def test_the_mean_square_follows_the_envelope(ensemble: np.ndarray) -> None:
    # E[a^2(t)] = s^2 e(t)^2, in 1 s windows, where the envelope is above a tenth.
    t = _times()
    expected_ms = (_scale(t) * _envelope(t, MODEL["peak_time"], MODEL["duration"])) ** 2
    window = int(round(1.0 / MODEL["dt"]))
    starts = range(0, len(t) - window, window)
    best, best_start = -1.0, 0.0
    for i in starts:
        part = slice(i, i + window)
        per_run = np.mean(ensemble[:, part] ** 2, axis=1)
        mean, se = per_run.mean(), per_run.std(ddof=1) / math.sqrt(REALISATIONS)
        if mean > best:
            best, best_start = mean, t[i]
        if np.sqrt(expected_ms[part].mean()) / _scale(t) > 0.1:
            assert abs(mean - expected_ms[part].mean()) <= SIGMAS * se, t[i]
    # The ensemble's loudest second lies around the envelope's peak (e^2 falls by 16 %
    # 2 s either side of it, 5 standard errors of one window's mean square).
    print(f"loudest second starts at {best_start:.1f} s; the envelope peaks at "
          f"{MODEL['peak_time']} s")
    assert abs(best_start + 0.5 - MODEL["peak_time"]) <= 2.5


def test_the_spectrum_is_the_filters(ensemble: np.ndarray) -> None:
    # y = a / (s e) where the envelope is above a half: stationary, unit variance, of
    # one-sided PSD |H|^2 / int_0^fN |H|^2 df.
    t, dt = _times(), MODEL["dt"]
    e = _envelope(t, MODEL["peak_time"], MODEL["duration"])
    keep = e >= 0.5
    y = ensemble[:, keep] / (_scale(t) * e[keep])
    variance = np.var(y, axis=1)
    se_var = variance.std(ddof=1) / math.sqrt(REALISATIONS)
    assert abs(variance.mean() - 1.0) <= SIGMAS * se_var
    taper = np.hanning(y.shape[1])
    spectra = 2 * dt * np.abs(np.fft.rfft(y * taper, axis=1)) ** 2 / np.sum(taper**2)
    f = np.fft.rfftfreq(y.shape[1], dt)
    fine = np.linspace(0.0, 0.5 / dt, 200001)
    power = _clough_penzien_power(fine)
    area = float(np.sum(0.5 * (power[1:] + power[:-1])) * (fine[1] - fine[0]))  # trapezoid
    model = _clough_penzien_power(f) / area
    # Bands of 0.2 Hz from 0.2 Hz (below, the high-pass leaves too little power for the
    # taper's leakage to be negligible) to 2 Hz, around the high-pass's corner, then of
    # 0.5 Hz to 20 Hz (ten times the soil's peak).
    edges = np.concatenate([np.arange(0.2, 2.0, 0.2), np.arange(2.0, 20.01, 0.5)])
    checked = 0
    for lo, hi in zip(edges[:-1], edges[1:]):
        band = (f >= lo) & (f < hi)
        per_run = spectra[:, band].mean(axis=1) / model[band].mean()
        mean, se = per_run.mean(), per_run.std(ddof=1) / math.sqrt(REALISATIONS)
        assert abs(mean - 1.0) <= SIGMAS * se, (lo, mean, se)
        checked += 1
    assert checked == len(edges) - 1 == 45


@pytest.mark.parametrize(
    "change, name, error",
    [
        ({"arias_intensity": 0.0}, "arias_intensity", mf.ParameterError),
        ({"arias_intensity": float("nan")}, "arias_intensity", mf.ParameterError),
        ({"duration": float("inf")}, "duration", mf.ParameterError),
        ({"peak_time": 30.0}, "peak_time", mf.ParameterError),
        ({"peak_time": -1.0}, "peak_time", mf.ParameterError),
        ({"frequency": -2.0}, "frequency", mf.ParameterError),
        ({"damping": 0.0}, "damping", mf.ParameterError),
        ({"corner_frequency": 2.0}, "corner_frequency", mf.ParameterError),
        ({"corner_damping": -0.1}, "corner_damping", mf.ParameterError),
        ({"dt": 0.2}, "dt", mf.ParameterError),
        ({"dt": "0.01"}, "dt", mf.InputError),
    ],
)
def test_bad_values_are_named(change: dict, name: str, error: type) -> None:
    with pytest.raises(error) as info:
        mf.records.stochastic(1, **{**MODEL, **change})
    assert info.value.name == name and name in str(info.value)


@pytest.mark.parametrize("seed", [-1, 1.5, True, "1"])
def test_bad_seeds_are_refused(seed) -> None:
    with pytest.raises(mf.InputError) as info:
        mf.records.stochastic(seed)
    assert info.value.name == "seed"
