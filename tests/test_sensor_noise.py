"""The sensor model ``mf.SensorNoise``, checked with NumPy: the measured noise has the stated
standard deviation and is white, the channels are independent, bias and quantisation are
exact, decimation keeps every k-th sample, a seed reproduces the same bits, and the class
behaves as a value (equality, hash, repr, dict, pickle).

Statistical bounds are 5 standard errors of each estimator for N samples (a correct
generator breaks one with probability 6e-7; the runs are seeded, so the outcome is the same
on every run): the mean ``sigma / sqrt(N)``, the standard deviation ``sigma / sqrt(2 N)``,
a correlation ``1 / sqrt(N)``. The distribution is compared with the normal one by the
Kolmogorov-Smirnov distance, bounded by the Dvoretzky-Kiefer-Wolfowitz inequality
``P(D > eps) <= 2 exp(-2 N eps^2)`` at the same 6e-7.
"""

from __future__ import annotations

import copy
import math
import pickle

import mrfault as mf
import numpy as np
import pytest
from scipy.special import ndtr
from synthetic import el_centro_like

N = 1_000_000
Z = 5.0
#: P(|standard normal| > 5): the false-failure probability of each bound.
ALPHA = math.erfc(Z / math.sqrt(2.0))
#: The issue's realistic sensors: 0.1 mm LVDT, 1 mm/s velocity transducer, 1 kN load cell.
SIGMAS = {"x": 1e-4, "v": 1e-3, "phi": 1e3}
#: The first three normals of the x, v and phi streams of seed 2010, as pinned in
#: crates/mrfault-core/tests/sensor_noise.rs: the Python layer gives the core's bits.
PINNED = {
    "x": [-1.1516543510329358, -1.3981422915177855, 0.7338782026435142],
    "v": [0.3393675694003633, -1.3815008612420867, 1.5885664734845093],
    "phi": [-0.1331264696676564, 0.446558827907559, 0.8585873575664904],
}


@pytest.fixture(scope="module")
def sim() -> mf.Simulation:
    fault = mf.Fault.stiffness(delta_a=-0.2, start=4.0, end=8.0)
    return mf.simulate(el_centro_like(duration=12.0), fault=fault)


@pytest.fixture(scope="module")
def noise() -> dict[str, np.ndarray]:
    """N samples of each channel's noise alone (a zero signal)."""
    zeros = np.zeros(N)
    measured = mf.SensorNoise(**SIGMAS, seed=3).apply_arrays(zeros, zeros, zeros)
    return dict(zip(SIGMAS, measured))


def _bits(a: np.ndarray) -> bytes:
    return np.ascontiguousarray(a, dtype=np.float64).tobytes()


def _autocorrelation(a: np.ndarray, lag: int = 1) -> float:
    return float(np.corrcoef(a[:-lag], a[lag:])[0, 1])


# -- The noise: Gaussian, white, of the stated sigma, independent across channels ------------


@pytest.mark.parametrize("channel", SIGMAS)
def test_the_noise_has_the_stated_sigma_and_is_white(
    noise: dict[str, np.ndarray], channel: str
) -> None:
    a, sigma = noise[channel], SIGMAS[channel]
    assert abs(np.mean(a)) < Z * sigma / math.sqrt(N)
    assert abs(np.std(a) / sigma - 1.0) < Z / math.sqrt(2 * N)
    for lag in (1, 2, 5):
        assert abs(_autocorrelation(a, lag)) < Z / math.sqrt(N), lag


@pytest.mark.parametrize("channel", SIGMAS)
def test_the_noise_is_normally_distributed(noise: dict[str, np.ndarray], channel: str) -> None:
    z = np.sort(noise[channel] / SIGMAS[channel])
    ecdf = np.arange(1, N + 1) / N
    cdf = ndtr(z)
    distance = max(np.max(ecdf - cdf), np.max(cdf - (ecdf - 1.0 / N)))
    assert distance < math.sqrt(math.log(2.0 / ALPHA) / (2 * N))  # 2.8e-3 for N = 1e6


def test_the_channels_are_independent(noise: dict[str, np.ndarray]) -> None:
    names = list(SIGMAS)
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            r = np.corrcoef(noise[a], noise[b])[0, 1]
            assert abs(r) < Z / math.sqrt(N), (a, b, r)


def test_on_a_simulation_the_error_is_the_white_noise(sim: mf.Simulation) -> None:
    # The measured minus the true signal is white with the stated sigma, although the
    # signal itself is strongly correlated from sample to sample.
    measured = mf.SensorNoise(**SIGMAS, seed=11).apply(sim)
    n = len(sim)
    for (channel, sigma), true, m in zip(SIGMAS.items(), (sim.x, sim.v, sim.phi), measured):
        error = m - true
        assert abs(np.std(error) / sigma - 1.0) < Z / math.sqrt(2 * n), channel
        assert abs(_autocorrelation(error)) < Z / math.sqrt(n), channel
        assert _autocorrelation(true) > 0.99  # the signal is not white
        assert m.dtype == np.float64 and m.shape == true.shape and m.flags.writeable


# -- Bias, quantisation, pass-through ----------------------------------------------------------


def test_the_bias_is_added_after_the_noise(sim: mf.Simulation) -> None:
    biases = {"x_bias": 2e-3, "v_bias": -0.01, "phi_bias": 5e3}
    plain = mf.SensorNoise(**SIGMAS, seed=4).apply(sim)
    biased = mf.SensorNoise(**SIGMAS, seed=4, **biases).apply(sim)
    for p, b, bias in zip(plain, biased, biases.values()):
        assert np.array_equal(b, p + bias)  # exactly: the same streams, then + bias
    # And on average the error is the bias.
    for (channel, sigma), true, b, bias in zip(
        SIGMAS.items(), (sim.x, sim.v, sim.phi), biased, biases.values()
    ):
        assert abs(np.mean(b - true) - bias) < Z * sigma / math.sqrt(len(sim)), channel


def test_quantisation_rounds_to_the_nearest_multiple_of_the_step(sim: mf.Simulation) -> None:
    steps = {"x_step": 1e-5, "v_step": 1e-4, "phi_step": 100.0}
    raw = mf.SensorNoise(**SIGMAS, seed=8).apply(sim)
    quantised = mf.SensorNoise(**SIGMAS, seed=8, **steps).apply(sim)
    for r, q, step in zip(raw, quantised, steps.values()):
        # numpy.round rounds half to even, as the sensor model does.
        assert np.array_equal(q, np.round(r / step) * step)
        assert np.all(np.abs(q - r) <= 0.5 * step * (1 + 1e-12))
        assert len(np.unique(q)) > 50  # the signal spans many levels


def test_quantisation_alone_leaves_an_error_within_half_a_step(sim: mf.Simulation) -> None:
    # No noise: the ADC's error alone, bounded by step/2, and about uniform (std step /
    # sqrt(12); 20 % allows for the error's correlation from sample to sample on a smooth
    # signal, which shrinks the effective number of samples).
    step = 1e-4
    x, _, _ = mf.SensorNoise(x_step=step).apply(sim)
    error = x - sim.x
    assert np.max(np.abs(error)) <= 0.5 * step * (1 + 1e-12)
    assert abs(np.std(error) / (step / math.sqrt(12.0)) - 1.0) < 0.2


def test_a_noiseless_channel_passes_through_bit_for_bit(sim: mf.Simulation) -> None:
    phi = sim.phi.copy()
    phi[[3, 4, 5, 6]] = [-0.0, np.nan, np.inf, 5e-324]
    x, v, measured_phi = mf.SensorNoise(x=1e-4, v=1e-3).apply_arrays(sim.x, sim.v, phi)
    assert _bits(measured_phi) == _bits(phi)
    assert not np.array_equal(x, sim.x) and not np.array_equal(v, sim.v)
    # The default sensors measure perfectly.
    assert all(
        _bits(m) == _bits(s) for m, s in zip(mf.SensorNoise().apply(sim), (sim.x, sim.v, sim.phi))
    )


def test_dropouts_stay_dropouts(sim: mf.Simulation) -> None:
    x = sim.x.copy()
    x[[10, 20]] = np.nan
    measured, _, _ = mf.SensorNoise(x=1e-4, x_bias=1e-3, x_step=1e-5).apply_arrays(
        x, sim.v, sim.phi
    )
    assert np.array_equal(np.isnan(measured), np.isnan(x))


# -- Decimation ------------------------------------------------------------------------------


@pytest.mark.parametrize("every", [1, 5, 10, 7])
def test_measure_decimates_then_measures(sim: mf.Simulation, every: int) -> None:
    noise = mf.SensorNoise(**SIGMAS, seed=21, phi_step=100.0)
    t, x, v, phi = noise.measure(sim, every=every)
    assert len(t) == math.ceil(len(sim) / every)
    assert np.array_equal(t, sim.t[::every])
    expected = noise.apply_arrays(sim.x[::every], sim.v[::every], sim.phi[::every])
    assert all(np.array_equal(a, b) for a, b in zip((x, v, phi), expected))
    if every == 1:
        assert all(np.array_equal(a, b) for a, b in zip((x, v, phi), noise.apply(sim)))


def test_a_1_khz_simulation_gives_200_and_100_hz_measurements(sim: mf.Simulation) -> None:
    noise = mf.SensorNoise(**SIGMAS, seed=1)
    for every, rate in ((5, 200.0), (10, 100.0)):
        t, x, _, _ = noise.measure(sim, every=every)
        assert np.allclose(np.diff(t), 1.0 / rate, rtol=1e-9, atol=0.0)
        # The noise per measurement is still sigma_x, and white, at the coarser rate.
        error = x - sim.x[::every]
        assert abs(np.std(error) / SIGMAS["x"] - 1.0) < Z / math.sqrt(2 * len(t))
        assert abs(_autocorrelation(error)) < Z / math.sqrt(len(t))
    # The decimated measurements feed the detector at their rate.
    t, x, v, phi = noise.measure(sim, every=5)
    res = mf.detect(t, x, v, phi)
    assert np.all(np.isfinite(res.residual))
    # A factor beyond the record keeps its first sample.
    t, x, _, _ = noise.measure(sim, every=10**30)
    assert (len(t), t[0]) == (1, 0.0)


# -- Reproducibility and independent streams -------------------------------------------------


def test_a_seed_reproduces_the_same_bits() -> None:
    zeros = np.zeros(1000)
    noise = mf.SensorNoise(x=1.0, v=1.0, phi=1.0, seed=2010)
    first = noise.apply_arrays(zeros, zeros, zeros)
    again = mf.SensorNoise(x=1.0, v=1.0, phi=1.0, seed=2010).apply_arrays(zeros, zeros, zeros)
    assert all(_bits(a) == _bits(b) for a, b in zip(first, again))
    assert all(_bits(a) == _bits(b) for a, b in zip(first, noise.apply_arrays(zeros, zeros, zeros)))
    for channel, measured in zip(PINNED, first):
        assert [float(z).hex() for z in measured[:3]] == [z.hex() for z in PINNED[channel]]
    other = mf.SensorNoise(x=1.0, v=1.0, phi=1.0, seed=2011).apply_arrays(zeros, zeros, zeros)
    assert not np.any(other[0] == first[0])


def test_the_whole_seed_range_is_usable() -> None:
    zeros = np.zeros(100)
    seeds = (0, 1, 2**63, 2**64 - 1, np.uint64(2**64 - 1))
    draws = [mf.SensorNoise(x=1.0, seed=s).apply_arrays(zeros, zeros, zeros)[0] for s in seeds]
    assert np.array_equal(draws[3], draws[4])
    assert len({_bits(d) for d in draws}) == 4
    assert mf.SensorNoise(seed=2**64 - 1).seed == 2**64 - 1


def test_each_channel_has_its_own_stream(sim: mf.Simulation) -> None:
    # Changing sigma_v, or giving it a bias or a step, leaves x's and phi's noise alone.
    base = mf.SensorNoise(**SIGMAS, seed=5).apply(sim)
    for changes in ({"v": 0.0}, {"v": 0.5}, {"v_bias": 1.0, "v_step": 1e-3}):
        changed = mf.SensorNoise(**{**SIGMAS, **changes}, seed=5).apply(sim)
        assert _bits(changed[0]) == _bits(base[0]) and _bits(changed[2]) == _bits(base[2])
        assert _bits(changed[1]) != _bits(base[1])


# -- A value class -----------------------------------------------------------------------------

FULL = mf.SensorNoise(
    x=1e-4,
    v=1e-3,
    phi=1e3,
    seed=2**64 - 1,
    x_bias=1e-3,
    v_bias=-2e-3,
    phi_bias=10.0,
    x_step=1e-5,
    v_step=1e-4,
    phi_step=100.0,
)


def test_properties_and_defaults() -> None:
    assert FULL.to_dict() == {
        "x": 1e-4,
        "v": 1e-3,
        "phi": 1e3,
        "seed": 2**64 - 1,
        "x_bias": 1e-3,
        "v_bias": -2e-3,
        "phi_bias": 10.0,
        "x_step": 1e-5,
        "v_step": 1e-4,
        "phi_step": 100.0,
        "a": 0.0,
    }
    assert {name: getattr(FULL, name) for name in FULL.to_dict()} == FULL.to_dict()
    assert isinstance(FULL.seed, int) and isinstance(mf.SensorNoise(x=1).x, float)
    default = mf.SensorNoise()
    assert all(value == 0 for value in default.to_dict().values())
    with pytest.raises(TypeError):
        mf.SensorNoise(1e-4)  # type: ignore[misc]  # keyword-only
    with pytest.raises(AttributeError):
        FULL.x = 1.0  # type: ignore[misc]


def test_repr_evaluates_back_to_an_equal_object() -> None:
    assert repr(mf.SensorNoise(**SIGMAS, seed=0)) == (
        "SensorNoise(x=0.0001, v=0.001, phi=1000.0, seed=0)"
    )
    assert repr(mf.SensorNoise(phi_step=100.0)) == (
        "SensorNoise(x=0.0, v=0.0, phi=0.0, seed=0, phi_step=100.0)"
    )
    for obj in (FULL, mf.SensorNoise(), mf.SensorNoise(v_bias=-1e-300)):
        assert eval(repr(obj), {"SensorNoise": mf.SensorNoise}) == obj


def test_equality_hash_dict_and_pickle() -> None:
    same = mf.SensorNoise.from_dict(FULL.to_dict(), strict=True)
    assert same == FULL and hash(same) == hash(FULL)
    assert mf.SensorNoise(**FULL.to_dict()) == FULL
    assert FULL != mf.SensorNoise.from_dict({**FULL.to_dict(), "seed": 0})
    assert FULL != "noise"
    assert len({FULL, same, mf.SensorNoise()}) == 2
    assert mf.SensorNoise.from_dict({"x": 1e-4}) == mf.SensorNoise(x=1e-4)
    for protocol in range(2, pickle.HIGHEST_PROTOCOL + 1):
        assert pickle.loads(pickle.dumps(FULL, protocol)) == FULL
    assert copy.copy(FULL) == FULL and copy.deepcopy(FULL) == FULL


def test_bad_values_name_the_argument_and_the_bound() -> None:
    for kwargs, name in (
        ({"x": -1e-4}, "x"),
        ({"v": math.nan}, "v"),
        ({"phi": math.inf}, "phi"),
        ({"x_bias": math.inf}, "x_bias"),
        ({"v_step": -1.0}, "v_step"),
        ({"seed": -1}, "seed"),
        ({"seed": 2**64}, "seed"),
    ):
        with pytest.raises(mf.ParameterError) as info:
            mf.SensorNoise(**kwargs)
        assert info.value.name == name
        assert f"parameter `{name}` = " in str(info.value)
    with pytest.raises(mf.ParameterError, match=r"`seed` = 18446744073709551616 is invalid"):
        mf.SensorNoise(seed=2**64)
    with pytest.raises(mf.ParameterError) as info:
        mf.SensorNoise(seed=-1)
    assert (info.value.value, info.value.bound) == (-1.0, "an integer in [0, 2**64 - 1]")
    with pytest.raises(TypeError, match="`seed` must be an int, got float"):
        mf.SensorNoise(seed=1.0)
    with pytest.raises(mf.InputError) as input_info:
        FULL.apply_arrays(np.zeros(4), np.zeros(4), np.zeros(3))
    assert (input_info.value.name, input_info.value.problem) == (
        "phi",
        "has length 3, must match x (4)",
    )
