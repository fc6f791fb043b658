"""The GLR stage's false-alarm rate in the tail, measured at lowered thresholds and
extrapolated to the default (not a timed test; ``python benches/glr_tail.py``, from
``benches/``; ``--seeds`` healthy seeds per record).

Healthy noisy runs (the records of benches/eval_decision.py with the vertical components,
noise of 0.1 mm / 1 mm/s / 1 kN, start-up included) are decided with
``false_alarm_interval`` lowered so that the thresholds ``h2`` (eq G2 of
docs/decision-stages.md) lie between about 18 and 40, where false alarms are frequent
enough to count. Without a change the statistic is chi-square(2) per window, so its
exceedance rate falls as ``exp(-h / 2)``; a rate of alarms (clusters of exceedances) of an
extreme-value form ``rate(h) = C exp(-h / (2 kappa))`` is fitted by Poisson maximum
likelihood (``kappa = 1`` is the chi-square law; a larger ``kappa`` a heavier tail), and
extrapolated to the default threshold for the mean time between false alarms there. The
Bonferroni bound (G2) promises at most ``1 / false_alarm_interval``.
"""

from __future__ import annotations

import argparse
import math
import time

import mrfault as mf
import numpy as np
from eval_decision import RECORDS, VERTICAL, measured
from mrfault.evaluation import arias_quarter  # noqa: F401  (the protocol's module)

#: Lowered settings [s]: h2 = 2 ln(n_tests tau) from 16 to 38 at 1 kHz (half decades in the tail).
INTERVALS = (2.0, 10.0, 1e2, 3e2, 1e3, 3e3, 1e4, 1e5)
DEFAULT_INTERVAL = 3.15e7
#: The GLR's windows [s] and the spacing of their tests (``WINDOW_SECONDS`` and
#: ``ONSET_SPACING`` of decision/glr.rs).
WINDOW_SECONDS = (0.05, 0.1, 0.2, 0.4)
ONSET_SPACING = 0.02


def tests_per_second(dt: float) -> float:
    """The tests (G1) the stage makes per second: window ``w`` every ``step_w`` rows."""
    rows = [max(4, round(w / dt)) for w in WINDOW_SECONDS]
    return sum(1.0 / (max(1, math.floor(n * ONSET_SPACING)) * dt) for n in rows)


def h2(tau: float, dt: float) -> float:
    """Eq (G2): Bonferroni over the tests actually made."""
    return 2.0 * math.log(tests_per_second(dt) * tau)


#: Half the chi-square(1) 95 % point: the profile likelihood's drop at a 95 % interval.
PROFILE_DROP = 0.5 * 3.841


def fit_tail(hs, counts, seconds):
    """Poisson maximum likelihood of ``log rate = a - b h``: for each slope ``b`` the
    level ``a`` is closed-form; ``b`` on a fine grid (a profile likelihood). Returns
    ``a``, ``b`` and the ``(a, b)`` pairs of the slopes in the 95 % interval."""
    hs, counts = np.asarray(hs, float), np.asarray(counts, float)
    profile = []
    for b in np.linspace(0.01, 1.0, 9901):
        a = math.log(max(counts.sum(), 1e-300) / (seconds * np.exp(-b * hs).sum()))
        mu = seconds * np.exp(a - b * hs)
        profile.append((float(np.sum(counts * np.log(mu) - mu)), a, b))
    best = max(profile)
    interval = [(a, b) for loglik, a, b in profile if loglik >= best[0] - PROFILE_DROP]
    return best[1], best[2], interval


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    args = parser.parse_args()
    started = time.perf_counter()
    sims = [(name, mf.simulate(mf.records.load(name), dt=1e-3)) for name in RECORDS + VERTICAL]
    for every in (1, 5):
        dt = 1e-3 * every
        counts, seconds = [], 0.0
        runs = [measured(sim, every, seed, name) for name, sim in sims
                for seed in range(1, 1 + args.seeds)]
        seconds = sum(float(r[0][-1] - r[0][0]) for r in runs)
        for tau in INTERVALS:
            counts.append(sum(len(mf.detect(*r, stage="glr", false_alarm_interval=tau).events)
                              for r in runs))
        hs = [h2(tau, dt) for tau in INTERVALS]
        # The fit on the points that are in the tail: tau >= 100 s, at most one alarm in
        # 100 s, where alarms (each at least the 0.4 s window long) no longer overlap.
        tail = [i for i, tau in enumerate(INTERVALS) if tau >= 100.0]
        a, b, interval = fit_tail([hs[i] for i in tail], [counts[i] for i in tail], seconds)
        kappa = 1.0 / (2.0 * b)
        h_default = h2(DEFAULT_INTERVAL, dt)
        rate = math.exp(a - b * h_default)
        # The chi-square(2) slope b = 1/2 imposed, its level fitted (Poisson: counts over
        # exp(-h/2)): the extrapolation the theory of eq (G1) allows.
        tail_counts = sum(counts[i] for i in tail)
        level = math.log(max(tail_counts, 1e-300)
                         / (seconds * sum(math.exp(-0.5 * hs[i]) for i in tail)))
        theory_rate = math.exp(level - 0.5 * h_default)
        print(f"## {1000 // every} Hz: {seconds / 3600:.2f} h of healthy shaking per setting\n")
        print("| false_alarm_interval [s] | h2 | false alarms | measured mean time between "
              "[s] | Bonferroni bound [s] | fitted tail [s] |")
        print("|---|---|---|---|---|---|")
        for tau, h, c in zip(INTERVALS, hs, counts):
            measured_mtbfa = f"{seconds / c:.0f}" if c else f">= {seconds:.0f}"
            print(f"| {tau:g} | {h:.1f} | {c} | {measured_mtbfa} | {tau:g} "
                  f"| {1.0 / math.exp(a - b * h):.3g} |")
        print(f"\ntail: rate(h) = exp({a:.2f} - h / {1.0 / b:.2f}) per s, kappa = {kappa:.2f} "
              f"(chi-square: 1); at the default (tau = {DEFAULT_INTERVAL:g} s, "
              f"h2 = {h_default:.1f}): mean time between false alarms {1.0 / rate:.3g} s "
              f"= {1.0 / rate / 3600:.3g} h")
        # The mean time at the default over the slopes of the 95 % interval.
        spread = [1.0 / math.exp(ai - bi * h_default) for ai, bi in interval]
        print(f"95 % interval of the slope: {interval[0][1]:.3f}-{interval[-1][1]:.3f}; "
              f"of the mean time between false alarms at the default: "
              f"{min(spread) / 3.15e7:.3g}-{max(spread) / 3.15e7:.3g} years")
        print(f"with the chi-square slope 1/2 and the level fitted to the same counts: "
              f"rate(h) = exp({level:.2f} - h / 2); at the default {1.0 / theory_rate:.3g} s "
              f"= {1.0 / theory_rate / 3.15e7:.3g} years (Bonferroni bound: "
              f"{DEFAULT_INTERVAL / 3.15e7:.3g})\n")
    print(f"({time.perf_counter() - started:.0f} s)")


if __name__ == "__main__":
    main()
