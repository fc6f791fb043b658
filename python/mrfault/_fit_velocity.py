"""The velocity a calibration drives eq (3) with, where ``v`` is fused from ``x`` and accelerations.

Eq (3) is the rate of the Bouc-Wen variable along the displacement ``x`` of eq (2): the
fit integrates ``w`` from the velocity and compares eq (2) with ``x`` and ``Phi``, so the
velocity's integral must stay on the measured ``x``. The building set's ``v`` (the
complementary filter of ``crates/mrfault-core/src/sensors/building.rs``,
``v_hat' = a_rel + l2 (x - x_hat)``, ``x_hat' = v_hat + l1 (x - x_hat)``) does not: its
error from the accelerometers' white noise ``n_a`` is ``n_a (s + l1) / (s^2 + l1 s + l2)``,
which tends to ``(l1 / l2) n_a`` at low frequency. With 0.01 m/s^2 accelerometers at 1 kHz
that floor is about 2e-8 (m/s)^2/Hz, ten times the paper's 1 mm/s velocity sensor, and
flat, so its integral wanders: 0.9 mm over Loma Prieta (Corralitos 090), 6 % of a
lead-rubber bearing's 15 mm yield displacement. The fit then drifted ``w`` against ``x``
and bought it back with a sharper knee (``n`` = 15.3 for a plant of 10).

The filter's own ``x_hat`` is consistent (its error ``n_a / (s^2 + l1 s + l2)`` is bounded),
but offline the whole record is at hand, so the correction is made without a delay: the
displacement the velocity implies, ``x_v = x(0) + int v``, is pulled onto the measured
``x`` below the fusion's crossover, by the zero-phase low-pass ``L`` of their difference:

    v_fit = v + d/dt L(x - x_v)

Above the crossover ``v_fit`` is ``v`` (the integrated acceleration, free of the LVDT's
differentiated noise); below it, ``int v_fit`` is ``x`` (no drift).
"""

from __future__ import annotations

import math

import numpy as np

#: The low-pass's half-power frequency [Hz]: the building front end's crossover
#: (``CROSSOVER_HZ`` in ``sensors/building.rs``), where its trust passes from ``x`` to the
#: accelerations.
CROSSOVER_HZ = 1.0

#: A Gaussian kernel of standard deviation ``sigma`` has the response
#: ``exp(-(2 pi f sigma)^2 / 2)``; half power (1/sqrt(2) in amplitude) at ``f_c`` gives
#: ``sigma = sqrt(ln 2) / (2 pi f_c)``.
SIGMA_S = math.sqrt(math.log(2.0)) / (2.0 * math.pi * CROSSOVER_HZ)

#: The kernel is cut at this many standard deviations (its tail there is 3e-4 of its peak).
KERNEL_HALF_WIDTH_SIGMAS = 4.0


def _zero_phase_low_pass(d: np.ndarray, dt: float) -> np.ndarray:
    """``d`` convolved with the unit-sum Gaussian of :data:`SIGMA_S`, ends held constant."""
    half = max(1, int(math.ceil(KERNEL_HALF_WIDTH_SIGMAS * SIGMA_S / dt)))
    half = min(half, d.size - 1) if d.size > 1 else 0
    if half == 0:
        return d.copy()
    u = np.arange(-half, half + 1) * (dt / SIGMA_S)
    kernel = np.exp(-0.5 * u * u)
    kernel /= kernel.sum()
    padded = np.concatenate([np.full(half, d[0]), d, np.full(half, d[-1])])
    return np.convolve(padded, kernel, mode="valid")


def displacement_consistent_velocity(x: np.ndarray, v: np.ndarray, dt: float) -> np.ndarray:
    """``v`` with its integral pulled onto ``x`` below the crossover (module docs).

    Parameters
    ----------
    x : numpy.ndarray
        The measured displacement [m], finite.
    v : numpy.ndarray
        The fused velocity [m/s], finite, as long as `x`.
    dt : float
        The sampling step [s].

    Returns
    -------
    numpy.ndarray
        The velocity for eq (3) in a fit.
    """
    x = np.asarray(x, dtype=float)
    v = np.asarray(v, dtype=float)
    if x.size < 3:
        return v.copy()
    implied = x[0] + np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1])) * dt])
    return v + np.gradient(_zero_phase_low_pass(x - implied, dt), dt)
