"""A seeded synthetic ground motion shaped like El Centro 1940 (NS), for tests that must not
depend on the optional record package.

White noise is coloured with a Kanai-Tajimi spectrum (firm soil: ``omega_g = 5 pi`` rad/s,
``zeta_g = 0.6``, with a Clough-Penzien high-pass at 0.3 Hz that keeps the displacement
free of drift), shaped by a Jennings-Housner-Hudson envelope (quadratic rise to 2 s, strong
phase to 8 s, exponential decay), and scaled to El Centro's peak ground acceleration,
0.348 g.
"""

from __future__ import annotations

import mrfault as mf
import numpy as np

#: El Centro 1940 NS peak ground acceleration [m/s^2] (0.348 g).
EL_CENTRO_PGA = 0.348 * 9.80665


def el_centro_like(
    seed: int = 1940, duration: float = 30.0, dt: float = 0.02, pga: float = EL_CENTRO_PGA
) -> mf.GroundMotion:
    """A reproducible El Centro-like record: same seed, same samples."""
    rng = np.random.default_rng(seed)
    n = round(duration / dt) + 1
    t = np.arange(n) * dt
    spectrum = np.fft.rfft(rng.standard_normal(n))
    omega = 2.0 * np.pi * np.fft.rfftfreq(n, dt)
    wg, zg = 5.0 * np.pi, 0.6  # Kanai-Tajimi ground filter
    wf, zf = 2.0 * np.pi * 0.3, 0.9  # Clough-Penzien high-pass
    kanai_tajimi = (wg**2 + 2j * zg * wg * omega) / (wg**2 - omega**2 + 2j * zg * wg * omega)
    high_pass = omega**2 / (wf**2 - omega**2 + 2j * zf * wf * omega)
    accel = np.fft.irfft(spectrum * kanai_tajimi * high_pass, n)
    envelope = np.where(t < 2.0, (t / 2.0) ** 2, np.where(t < 8.0, 1.0, np.exp(-0.3 * (t - 8.0))))
    accel *= envelope
    accel *= pga / np.max(np.abs(accel))
    return mf.GroundMotion(accel, dt, name=f"El Centro-like (seed {seed})")
