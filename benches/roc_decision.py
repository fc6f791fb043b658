"""Delay against the mean time between false alarms for both decision stages: the curve of
docs/decision_roc.png (not a timed test; ``python benches/roc_decision.py``, ``--quick``).

Each point is one setting: the GLR's ``false_alarm_interval`` (its threshold, eq G2 of
docs/decision-stages.md) or the sequential test's ``threshold``. The mean time between
false alarms is the healthy noisy shaking (the records of benches/eval_decision.py with
the vertical components, start-up included) divided by its false alarm events, or, where
there are none, shown as at least that time (an open marker); the delay is the median
over the |dA| = 0.05 faults of both kinds to the alarm a streaming Monitor returns (lag
included), as benches/eval_decision.py counts it. The GLR's own bound (G2) is drawn too.
"""

from __future__ import annotations

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import mrfault as mf  # noqa: E402
import numpy as np  # noqa: E402
from eval_decision import RECORDS, VERTICAL, measured, score  # noqa: E402
from mrfault.evaluation import arias_quarter  # noqa: E402

GLR_INTERVALS = (2.0, 10.0, 1e2, 1e3, 1e5, 3.15e7)
SEQUENTIAL_THRESHOLDS = (0.008, 0.01, 0.015, 0.02, 0.025, 0.035)


def point(options, sims, rates, healthy_seeds, seeds):
    delays, false, hours = [], 0, 0.0
    for (name, kind, delta_a, t0), sim in sims.items():
        for every in rates:
            for seed in (healthy_seeds if kind is None else seeds):
                data = measured(sim, every, seed, name)
                res = mf.detect(*data, **options)
                row = score(res, t0, kind, delta_a, options["lag"])
                if kind is None:
                    false += row["false"]
                    hours += (data[0][-1] - data[0][0]) / 3600
                else:
                    delays.append(row["delay"])
    return float(np.nanmedian(delays)), false, hours


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--out", default="docs/decision_roc.png")
    args = parser.parse_args()
    records = RECORDS[:3] if args.quick else RECORDS
    seeds = (1,) if args.quick else (1, 2, 3)
    healthy_seeds = tuple(range(1, 3 if args.quick else 11))
    sims = {}
    for name in records + VERTICAL:
        gm = mf.records.load(name)
        t0 = arias_quarter(np.asarray(gm.accel), gm.dt)
        sims[(name, None, 0.0, t0)] = mf.simulate(gm, dt=1e-3)
        if name in records:
            for kind, size in (("stiffness", -0.05), ("damping", 0.05)):
                fault = getattr(mf.Fault, kind)(delta_a=size, start=t0, end=t0 + 10.0)
                sims[(name, kind, size, t0)] = mf.simulate(gm, fault=fault, dt=1e-3)
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    for ax, every in zip(axes, (1, 5)):
        dt = 1e-3 * every
        print(f"## {1000 // every} Hz\n\n| stage | setting | median delay [s] | false alarms "
              "| healthy hours | mean time between false alarms [h] |\n|---|---|---|---|---|---|")
        for label, key, values, marker in (
            ("glr", "false_alarm_interval", GLR_INTERVALS, "o"),
            ("sequential", "threshold", SEQUENTIAL_THRESHOLDS, "s"),
        ):
            xs, ys, open_ = [], [], []
            for value in values:
                options = {"stage": label, key: value, "lag": 20}
                delay, false, hours = point(options, sims, (every,), healthy_seeds, seeds)
                mtbfa = hours / false if false else hours
                print(f"| {label} | {key}={value:g} | {delay:.3f} | {false} | {hours:.2f} "
                      f"| {'>= ' if not false else ''}{mtbfa:.3g} |")
                xs.append(mtbfa * 3600)
                ys.append(delay)
                open_.append(false == 0)
            xs, ys, open_ = map(np.asarray, (xs, ys, open_))
            line, = ax.plot(xs, ys, "-", label=f"{label} (measured)")
            ax.plot(xs[~open_], ys[~open_], marker, color=line.get_color())
            ax.plot(xs[open_], ys[open_], marker, color=line.get_color(), fillstyle="none")
            if label == "glr":
                ax.plot(GLR_INTERVALS, ys, ":", color=line.get_color(),
                        label="glr: its bound (G2), setting as MTBFA")
        ax.set_xscale("log")
        ax.set_xlabel("mean time between false alarms [s] (open: none seen, at least)")
        ax.set_title(f"{1000 // every} Hz, |dA| = 0.05, noise 0.1 mm / 1 mm/s / 1 kN")
        ax.grid(True, which="both", alpha=0.3)
        print(f"\n(dt = {dt})\n")
    axes[0].set_ylabel("median delay to the returned alarm [s]")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
