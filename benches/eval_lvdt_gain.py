"""An LVDT's gain against the twice-integrated accelerations: ``python benches/eval_lvdt_gain.py``.

The measurement behind docs/sensors.md's "An LVDT's gain" (issue 20: "measured and
reported"). A gain of the LVDT moves both force paths' agreement with the model alike,
so the force-path test cannot tell it from the isolator; the relative acceleration
``a_base - a_ground`` is the second derivative of the true ``x``. In a band where both
are good, ``x`` and the acceleration integrated twice agree up to the LVDT's gain:

- ``y = H(s) x`` and ``z = H(s) / s^2 (a_base - a_ground)``, ``H`` the second-order
  high-pass ``s^2 / (s^2 + 2 zeta w_c s + w_c^2)`` at ``FC`` (so ``H / s^2`` is a stable
  low-pass: the double integration's drift never builds up), both then through the same
  Butterworth low-pass at ``LOWPASS`` (the LVDT's noise above the isolator's band);
- the gain is the least-squares slope of ``y`` on ``z``, minus one, commissioned on the
  record from 1 s to the Arias-quarter onset and fitted again over ``[onset + 2 s, onset
  + 12 s)``; the change between the two is what a test would compare with its noise.

The scenarios are ``benches/eval_redundancy.py``'s (the six records, 3 seeds, the same
noise streams, 1 kHz and 200 Hz), the LVDT's gain from the onset on.
"""

from __future__ import annotations

import sys

import mrfault as mf
import numpy as np
from mrfault import evaluation as ev
from mrfault.cli.commands import EVALUATE_RECORDS
from scipy import signal

NOISE = {"x": 1e-4, "phi": 1e3, "a": 1e-2}  # as benches/eval_redundancy.py
FC, ZETA = 0.1, 0.7  # the high-pass's corner [Hz] and damping ratio
LOWPASS = 5.0  # the common low-pass [Hz]
GAINS = (0.0, 0.02, -0.02)


def band(x: np.ndarray, a_rel: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """``(y, z)``: ``x`` and the twice-integrated ``a_rel`` in the same band."""
    w = 2.0 * np.pi * FC
    fs = 1.0 / dt
    den = [1.0, 2.0 * ZETA * w, w * w]
    bz, az = signal.bilinear([1.0], den, fs)
    by, ay = signal.bilinear([1.0, 0.0, 0.0], den, fs)
    bl, al = signal.butter(2, LOWPASS, fs=fs)
    z = signal.lfilter(bl, al, signal.lfilter(bz, az, a_rel))
    y = signal.lfilter(bl, al, signal.lfilter(by, ay, x))
    return y, z


def fitted_gain(y: np.ndarray, z: np.ndarray, sel: np.ndarray) -> float:
    return float(np.sum(y[sel] * z[sel]) / np.sum(z[sel] ** 2) - 1.0)


def main() -> int:
    for rate in (1000, 200):
        every = 1000 // rate
        changes: dict[float, list[float]] = {g: [] for g in GAINS}
        for record in EVALUATE_RECORDS:
            gm = mf.records.load(record)
            onset = ev.arias_quarter(np.asarray(gm.accel), gm.dt)
            sim = mf.simulate(gm)
            for seed in range(3):
                noise = mf.SensorNoise(**NOISE, seed=1000 * seed + EVALUATE_RECORDS.index(record))
                x, _v, _phi = noise.apply(sim)
                a_ground, a_base, _ = noise.accelerations(sim)
                t = np.asarray(sim.t)[::every]
                x, a_rel = x[::every], (a_base - a_ground)[::every]
                before = (t > 1.0) & (t < onset)
                after = (t >= onset + 2.0) & (t < onset + 12.0)
                for g in GAINS:
                    xg = x.copy()
                    xg[t >= onset] *= 1.0 + g
                    y, z = band(xg, a_rel, float(t[1] - t[0]))
                    changes[g].append(fitted_gain(y, z, after) - fitted_gain(y, z, before))
        print(f"--- {rate} Hz")
        for g, c in changes.items():
            c = np.asarray(c)
            print(f"LVDT {g:+.0%}: change of the fitted gain median {np.median(c):+.4f}, "
                  f"range [{c.min():+.4f}, {c.max():+.4f}] over {c.size} runs")
    return 0


if __name__ == "__main__":
    sys.exit(main())
