"""A seeded stochastic ground motion: Clough-Penzien filtered white noise under a
Saragoni-Hart envelope (``mrfault.records.stochastic``).

The model, term by term:

- **the stationary part** ``y(t)``: white noise through the Kanai-Tajimi filter (Kanai
  1957, Tajimi 1960: the absolute acceleration of a soil layer of frequency ``omega_g``
  and damping ``zeta_g`` on white-noise bedrock),

      H_KT(omega) = (omega_g^2 + 2 i zeta_g omega_g omega)
                    / (omega_g^2 - omega^2 + 2 i zeta_g omega_g omega),          (KT)

  then Clough and Penzien's (1975) second filter, a high-pass of corner ``omega_f`` and
  damping ``zeta_f`` that removes the low frequencies the Kanai-Tajimi spectrum keeps
  (its ground displacement would have infinite variance):

      H_CP(omega) = -omega^2 / (omega_f^2 - omega^2 + 2 i zeta_f omega_f omega).    (CP)

  ``y`` is scaled to unit variance, so its one-sided power spectral density is
  ``|H_KT H_CP|^2`` divided by its integral over ``[0, f_Nyquist]``;
- **the envelope** ``e(t)``: Saragoni and Hart's (1974) gamma-shaped window in Boore's
  (2003, eq 9 there) parameters, which give it a peak of 1 at ``t = eps t_eta`` and the
  value ``eta`` at ``t_eta``:

      e(t) = a (t / t_eta)^b exp(-c t / t_eta),
      b = -eps ln(eta) / (1 + eps (ln(eps) - 1)),  c = b / eps,  a = (e / eps)^b;   (SH)

- **the record** ``a_g(t) = s e(t) y(t)``, the scale ``s`` chosen so that the expected
  Arias intensity ``pi / (2 g) E[int a_g^2 dt] = pi / (2 g) s^2 int e^2 dt`` is the one
  asked for. One realisation's intensity scatters around it, as real records of one
  magnitude and distance do.

The filter is applied in the frequency domain, exactly on the FFT's grid, over a padded
length so that the circular wrap is further apart than the filter's memory (see
:data:`PAD_TIME_CONSTANTS`).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Optional

import numpy as np

from ._errors import InputError, ParameterError

if TYPE_CHECKING:
    from ._core import GroundMotion

#: Standard acceleration of gravity [m/s^2], the ``g`` of the Arias intensity.
G_STANDARD = 9.80665

#: Boore's (2003) Saragoni-Hart window: the envelope's peak at this fraction of
#: ``t_eta`` (the duration), and its value ``eta`` there.
ENVELOPE_PEAK_FRACTION = 0.2
ENVELOPE_END_VALUE = 0.05

#: The white noise is filtered over a length padded by this many of the filters' slowest
#: time constants ``1 / (zeta omega)``: the stationary part's correlation has decayed by
#: ``exp(-20)`` (2e-9) before the FFT's circular wrap brings the record's end round to
#: its start.
PAD_TIME_CONSTANTS = 20.0


def _positive(name: str, value: float, unit: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise InputError(f"`{name}` must be a number [{unit}], got {value!r}", name,
                         "not a number")
    value = float(value)
    if not (math.isfinite(value) and value > 0.0):
        raise ParameterError(
            f"`{name}` = {value!r} is out of range: must be finite and > 0 [{unit}]",
            name, value, "finite and > 0",
        )
    return value


def saragoni_hart_envelope(t: np.ndarray, peak_time: float, duration: float) -> np.ndarray:
    """Eq (SH): 1 at `peak_time`, ``ENVELOPE_END_VALUE`` at `duration` (``t_eta``)."""
    eps = peak_time / duration
    b = -eps * math.log(ENVELOPE_END_VALUE) / (1.0 + eps * (math.log(eps) - 1.0))
    c = b / eps
    a = (math.e / eps) ** b
    u = np.asarray(t, dtype=float) / duration
    return a * np.power(u, b) * np.exp(-c * u)


def clough_penzien_gain(
    omega: np.ndarray, omega_g: float, zeta_g: float, omega_f: float, zeta_f: float
) -> np.ndarray:
    """``H_KT(omega) H_CP(omega)`` of eqs (KT) and (CP), complex."""
    omega = np.asarray(omega, dtype=float)
    kt = (omega_g**2 + 2j * zeta_g * omega_g * omega) / (
        omega_g**2 - omega**2 + 2j * zeta_g * omega_g * omega
    )
    cp = -(omega**2) / (omega_f**2 - omega**2 + 2j * zeta_f * omega_f * omega)
    return kt * cp


def stochastic(
    seed: int,
    *,
    arias_intensity: float = 1.5,
    duration: float = 30.0,
    peak_time: Optional[float] = None,
    frequency: float = 2.5,
    damping: float = 0.6,
    corner_frequency: float = 0.25,
    corner_damping: float = 0.6,
    dt: float = 0.01,
) -> GroundMotion:
    """A synthetic ground motion from a seeded stochastic model (Clough-Penzien filtered
    white noise under a Saragoni-Hart envelope).

    The stationary part is white noise through the Kanai-Tajimi soil filter of
    `frequency` and `damping` and Clough and Penzien's high-pass of `corner_frequency`
    and `corner_damping`; it is modulated by Saragoni and Hart's envelope, which rises to
    1 at `peak_time` and has fallen to 0.05 at `duration`, and scaled so that the
    expected Arias intensity is `arias_intensity` (docs/evaluating.md has the equations).
    The defaults are Kanai and Tajimi's firm ground (2.5 Hz, 0.6) and an intensity like
    El Centro 1940's (1.56 m/s for its 180 component).

    Parameters
    ----------
    seed : int
        The seed of the white noise (>= 0); the same seed gives the same record, bit for
        bit, on every platform (NumPy's PCG64).
    arias_intensity : float, default 1.5
        The expected Arias intensity ``pi / (2 g) int a^2 dt`` [m/s] (> 0).
    duration : float, default 30.0
        The record's length [s], where the envelope has fallen to 0.05 (> 0).
    peak_time : float, optional
        When the envelope peaks [s], in ``(0, duration)``; ``0.2 duration`` (Boore 2003)
        if omitted.
    frequency : float, default 2.5
        The soil's predominant frequency ``omega_g / (2 pi)`` [Hz] (> 0).
    damping : float, default 0.6
        The soil's damping ratio ``zeta_g`` (> 0).
    corner_frequency : float, default 0.25
        The high-pass corner ``omega_f / (2 pi)`` [Hz] (> 0, below `frequency`).
    corner_damping : float, default 0.6
        The high-pass's damping ratio ``zeta_f`` (> 0).
    dt : float, default 0.01
        The sampling step [s] (> 0, at most a fifth of ``1 / frequency``: the soil's peak
        well below the Nyquist frequency).

    Returns
    -------
    GroundMotion
        The record, in m/s^2, named after the model and the seed.

    Raises
    ------
    ParameterError
        If a value is not finite or out of its range (the message names it and the
        bound), e.g. ``peak_time >= duration`` or ``corner_frequency >= frequency``.
    InputError
        If `seed` is not a non-negative integer or a value is not a number.

    Examples
    --------
    >>> import mrfault as mf
    >>> gm = mf.records.stochastic(seed=1, arias_intensity=1.0, duration=20.0)
    >>> round(gm.dt, 3), len(gm.accel)
    (0.01, 2001)
    """
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InputError(f"`seed` must be an integer >= 0, got {seed!r}", "seed",
                         "not an integer >= 0")
    arias = _positive("arias_intensity", arias_intensity, "m/s")
    length = _positive("duration", duration, "s")
    peak = ENVELOPE_PEAK_FRACTION * length if peak_time is None else _positive(
        "peak_time", peak_time, "s")
    if peak >= length:
        raise ParameterError(
            f"`peak_time` = {peak!r} is out of range: must be < duration = {length!r} [s]",
            "peak_time", peak, "< duration",
        )
    f_g = _positive("frequency", frequency, "Hz")
    zeta_g = _positive("damping", damping, "-")
    f_f = _positive("corner_frequency", corner_frequency, "Hz")
    zeta_f = _positive("corner_damping", corner_damping, "-")
    step = _positive("dt", dt, "s")
    if f_f >= f_g:
        raise ParameterError(
            f"`corner_frequency` = {f_f!r} is out of range: must be < frequency = {f_g!r} "
            "[Hz] (the high-pass removes what lies below the soil's peak)",
            "corner_frequency", f_f, "< frequency",
        )
    if step > 0.2 / f_g:
        raise ParameterError(
            f"`dt` = {step!r} is out of range: must be <= 0.2 / frequency = {0.2 / f_g!r} "
            "[s] (five samples per period of the soil's peak)",
            "dt", step, "<= 0.2 / frequency",
        )
    n = int(round(length / step)) + 1
    omega_g, omega_f = 2.0 * math.pi * f_g, 2.0 * math.pi * f_f
    slowest = 1.0 / min(zeta_g * omega_g, zeta_f * omega_f)
    padded = n + int(math.ceil(PAD_TIME_CONSTANTS * slowest / step))
    size = 1 << (padded - 1).bit_length()
    white = np.random.default_rng(seed).standard_normal(size)
    omega = 2.0 * math.pi * np.fft.rfftfreq(size, step)
    gain = clough_penzien_gain(omega, omega_g, zeta_g, omega_f, zeta_f)
    # Unit variance: Parseval over the two-sided grid (the rfft's inner bins twice).
    power = np.abs(gain) ** 2
    two_sided = power[0] + power[-1] + 2.0 * power[1:-1].sum()
    y = np.fft.irfft(gain * np.fft.rfft(white), size)[:n] / math.sqrt(two_sided / size)
    t = np.arange(n) * step
    envelope = saragoni_hart_envelope(t, peak, length)
    scale = math.sqrt(arias * 2.0 * G_STANDARD / (math.pi * float(np.sum(envelope**2)) * step))
    from ._core import GroundMotion

    return GroundMotion(scale * envelope * y, step,
                        name=f"stochastic Clough-Penzien, seed {seed}")
