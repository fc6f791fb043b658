"""Why the GLR raises false alarms on a yielding bearing: the noise of ``Y`` is not white
there (``python benches/glr_yielding_noise.py``; docs/decision-stages.md).

``Y = w_hat - int h(v, w_hat) dt`` (the GLR's eq (I1), trapezoid rule). The load cell's
noise enters ``w_hat`` and, through ``h``, the integral: a random walk of
``dt dh/dw sigma_w`` per step, with ``dh/dw`` proportional to ``1 / D``. The stage's
``sigma^2`` (half the mean squared increment of ``Y``) sees only the white part. This
fits the noise part of ``Y`` (load cell 1 kN alone, seeded; noise-free ``x`` and ``v``)
on ``[1, x/D, v/D]`` over 0.4 s windows and prints ``S_N = explained / sigma^2``, which is
chi-square with 2 degrees of freedom (mean 2) when the noise is white, for the paper's
isolator and the lead-rubber bearing.
"""

from __future__ import annotations

import mrfault as mf
import numpy as np

RECORD = "loma_prieta_1989_corralitos_000"
#: The load cell's noise [N] and the window [s] (the GLR's longest).
SIGMA_PHI, WINDOW = 1e3, 0.4
#: The GLR's threshold at 1 kHz, h2 of its eq (G2) (docs/decision-stages.md).
H2 = 51.1


def y_of(p: mf.IsolatorParams, x, v, phi, dt: float) -> np.ndarray:
    w = (phi - p.alpha0 * p.kappa * x) / ((1 - p.alpha0) * p.kappa * p.D)
    h = (p.A * v - p.beta0 * np.abs(v) * np.abs(w) ** (p.n - 1) * w
         - p.lam * v * np.abs(w) ** p.n) / p.D
    return w - np.concatenate([[0.0], np.cumsum(0.5 * (h[1:] + h[:-1]) * dt)])


def main() -> None:
    for label, p in (("paper", mf.IsolatorParams()),
                     ("lead-rubber", mf.bearings.lead_rubber_bearing())):
        sim = mf.simulate(mf.records.load(RECORD), params=p, dt=1e-3)
        t, x, v, phi = (np.asarray(a) for a in (sim.t, sim.x, sim.v, sim.phi))
        dt = float(t[1] - t[0])
        noisy = phi + SIGMA_PHI * np.random.default_rng(1).standard_normal(len(t))
        noise = y_of(p, x, v, noisy, dt) - y_of(p, x, v, phi, dt)
        sigma2 = 0.5 * np.mean(np.diff(noise) ** 2)
        n = int(round(WINDOW / dt))
        stats = []
        for i in range(2000, len(t) - n, n):
            part = slice(i, i + n)
            design = np.column_stack([np.ones(n), x[part] / p.D, v[part] / p.D])
            coef, *_ = np.linalg.lstsq(design, noise[part], rcond=None)
            stats.append(np.sum((design @ coef - noise[part].mean()) ** 2) / sigma2)
        stats = np.array(stats)
        print(f"{label:12s} sigma_Y {np.sqrt(sigma2):.2e}  S_N over {len(stats)} windows: "
              f"mean {stats.mean():.2f} (white: 2), largest {stats.max():.1f} "
              f"(threshold h2 = {H2})")


if __name__ == "__main__":
    main()
