"""The noise of the GLR stage's integrated signal ``Y`` on healthy noisy runs, measured
against the white-noise assumption of eq (G1) (not a timed test; ``python
benches/glr_noise.py`` from ``benches/``; ``--seeds`` noise seeds per record).

The rows of eq (I1) (docs/decision-stages.md) are rebuilt here in NumPy from the measured
signals, as ``decision/integral_regression.rs`` builds them: ``w_hat`` from eq (16), ``Y =
w_hat - ∫ h(v, w_hat) dt`` by the trapezoid rule, the instruments the neighbours' means.
The same rows without sensor noise give the noise ``e = Y - Y_clean``. Printed per rate:

- the ratio of ``var(e)`` to ``sigma^2`` (half the mean squared increment of ``Y``, the
  stage's estimate) and ``e``'s autocorrelation at lags 1, 2, 10;
- per window length ``N``: the variance of ``e``'s window sums over ``N var(e)`` (1 for
  white noise); the noise-free rows' statistic (a model error's non-centrality); the
  noisy statistic (G1) with the stage's ``sigma^2``, its mean (2 for chi-square(2)) and
  its exceedances of 6, 10, 14 over ``exp(-h / 2)``;
- the same statistic with one or two noise sources (load cell, LVDT), which says where an
  excess comes from, and a control: white Gaussian noise of the load cell's size added to
  the noise-free ``Y``, regressors noise-free, whose statistic is exactly chi-square(2)
  (its ratios show the runs' own scatter).

Each record and seed draws its own noise (``eval_decision.noise_stream``).
"""

from __future__ import annotations

import argparse
import math

import mrfault as mf
import numpy as np
from eval_decision import NOISE, RECORDS, VERTICAL, noise_stream

WINDOW_SECONDS = (0.05, 0.1, 0.2, 0.4)
LEVELS = (6.0, 10.0, 14.0)
#: Which sources are on: (x, v, phi).
SOURCES = {"all": (1, 1, 1), "load cell": (0, 0, 1), "LVDT": (1, 0, 0),
           "load cell + LVDT": (1, 0, 1), "white control": None}


def rows(t, x, v, phi, p):
    """``(Y, x / D, v / D)`` of eq (I1), instruments the neighbours' means."""
    dt = t[1] - t[0]
    w = (phi - p.alpha0 * p.kappa * x) / ((1 - p.alpha0) * p.D * p.kappa)
    aw = np.abs(w)
    rate = (p.A * v - aw ** (p.n - 1) * (p.beta0 * np.abs(v) * w + p.lam * v * aw)) / p.D
    integral = np.concatenate([[0.0], np.cumsum(0.5 * dt * (rate[1:] + rate[:-1]))])
    y = w - integral
    return (y[1:-1], 0.5 * (x[:-2] + x[2:]) / p.D, 0.5 * (v[:-2] + v[2:]) / p.D)


def statistic(y, s, d, n, sigma2):
    """Eq (G1) of every window of ``n`` rows (NaN where the regressors are collinear)."""
    def window(a):
        c = np.concatenate([[0.0], np.cumsum(a)])
        return c[n:] - c[:-n]
    y = y - y[0]
    sy, ss, sd = window(y), window(s), window(d)
    cys = window(y * s) - sy * ss / n
    cyd = window(y * d) - sy * sd / n
    css = window(s * s) - ss * ss / n
    csd = window(s * d) - ss * sd / n
    cdd = window(d * d) - sd * sd / n
    det = css * cdd - csd * csd
    ts = (cdd * cys - csd * cyd) / np.where(det > 0, det, np.nan)
    td = (css * cyd - csd * cys) / np.where(det > 0, det, np.nan)
    return np.where(det > 1e-9 * css * cdd, (ts * cys + td * cyd) / sigma2, np.nan)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3)
    args = parser.parse_args()
    p = mf.IsolatorParams()
    sims = [(name, mf.simulate(mf.records.load(name), dt=1e-3)) for name in RECORDS + VERTICAL]
    for every in (1, 5):
        lengths = [max(4, round(w / (1e-3 * every))) for w in WINDOW_SECONDS]
        ratio, acf = [], []
        sums = {n: [] for n in lengths}
        clean = {n: [] for n in lengths}
        stats = {src: {n: [] for n in lengths} for src in SOURCES}
        for name, sim in sims:
            t, x, v, phi = (np.asarray(a)[::every] for a in (sim.t, sim.x, sim.v, sim.phi))
            y0, s0, d0 = rows(t, x, v, phi, p)
            for seed in range(1, 1 + args.seeds):
                rng = noise_stream(seed, name)
                noise = [sd * rng.standard_normal(len(t)) for sd in NOISE]
                white = NOISE[2] / ((1 - p.alpha0) * p.D * p.kappa) * rng.standard_normal(len(y0))
                for src, on in SOURCES.items():
                    if on is None:
                        y, s, d = y0 + white, s0, d0
                    else:
                        y, s, d = rows(t, *(a + k * e for a, k, e in zip((x, v, phi), on, noise)),
                                       p)
                    sigma2 = 0.5 * np.mean(np.diff(y) ** 2)
                    for n in lengths:
                        st = statistic(y, s, d, n, sigma2)
                        stats[src][n].append(st[np.isfinite(st)])
                    if src != "all":
                        continue
                    e = y - y0
                    ratio.append(np.var(e) / sigma2)
                    acf.append([np.corrcoef(e[:-lag], e[lag:])[0, 1] for lag in (1, 2, 10)])
                    for n in lengths:
                        window_sums = np.convolve(e - e.mean(), np.ones(n), "valid")
                        sums[n].append(np.var(window_sums) / (n * np.var(e)))
                        if seed == 1:
                            lam = statistic(y0, s0, d0, n, sigma2)
                            clean[n].append(np.nanmax(lam))
        rate = 1000 // every
        print(f"## {rate} Hz, {len(ratio)} healthy runs\n")
        print(f"var(e) / sigma^2: {np.mean(ratio):.3f} ({min(ratio):.3f}-{max(ratio):.3f}); "
              f"autocorrelation of e at lags 1, 2, 10: "
              + ", ".join(f"{a:.3f}" for a in np.mean(acf, axis=0)) + "\n")
        print("| window [rows] | var of window sums / (N var e) | noise-free statistic, max "
              "| sources | mean statistic (chi-square(2): 2) | "
              + " | ".join(f"P(S > {h:g}) / exp(-{h / 2:g})" for h in LEVELS) + " |")
        print("|---|---|---|---|---|" + "---|" * len(LEVELS))
        for n in lengths:
            for src in SOURCES:
                st = np.concatenate(stats[src][n])
                excess = " | ".join(f"{np.mean(st > h) / math.exp(-h / 2):.2f}" for h in LEVELS)
                head = (f"| {n} | {np.mean(sums[n]):.2f} | {max(clean[n]):.2g} "
                        if src == "all" else "| | | ")
                print(f"{head}| {src} | {st.mean():.3f} | {excess} |")
        print()


if __name__ == "__main__":
    main()
