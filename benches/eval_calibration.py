"""Does ``mf.thresholds.calibrate`` keep its promise on records it has not seen? A table,
printed (not a timed test; run ``python benches/eval_calibration.py [--quick]``).

For each bundled horizontal record in turn as the commissioning record (noisy sensors,
one seed, at the monitoring rate), thresholds are calibrated for a stated false-alarm
rate; then ``mf.evaluate`` runs healthy noisy runs of the *other* records (3 seeds) and
faults of -0.05 / +0.05 with those thresholds. The table gives the false alarms per hour
measured against the rate asked for, and what the thresholds cost in detection. The
calibration errs on the quiet side by design (an alarm needs more than one crossing),
so the measured rate should be at most the target.
"""

from __future__ import annotations

import argparse
import time

import mrfault as mf
import numpy as np
from mrfault.cli.commands import EVALUATE_RECORDS

NOISE = {"x": 1e-4, "v": 1e-3, "phi": 1e3}
FAULTS = [("stiffness", -0.02), ("stiffness", -0.05), ("damping", 0.02), ("damping", 0.05)]
TARGETS = (1.0, 10.0, 100.0)  # false alarms per hour asked for
COMMISSIONING_SEED = 21  # the commissioning measurement's noise, apart from evaluate's


def commissioning(name: str, rate: int) -> tuple:
    """A healthy noisy measurement of ``name`` at ``rate`` Hz."""
    sim = mf.simulate(mf.records.load(name), dt=1e-3)
    noise = mf.SensorNoise(x=NOISE["x"], v=NOISE["v"], phi=NOISE["phi"], seed=COMMISSIONING_SEED)
    return noise.measure(sim, every=1000 // rate)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="two records, one rate")
    args = parser.parse_args()
    records = list(EVALUATE_RECORDS[:3:2] if args.quick else EVALUATE_RECORDS)
    rates = (1000,) if args.quick else (1000, 200)
    seeds = 1 if args.quick else 3
    started = time.perf_counter()
    print("| rate | target [1/h] | thresholds s / d (range over records) | false alarms "
          "| healthy hours | measured [1/h] | |dA| 0.02 / 0.05 detected (both kinds) "
          "| within 0.5 s |")
    print("|---|---|---|---|---|---|---|---|")
    for rate in rates:
        measurements = {name: commissioning(name, rate) for name in records}
        for target in TARGETS:
            events = hours = 0.0
            found, prompt, h_s, h_d = {}, {}, [], []
            for name in records:
                cal = mf.thresholds.calibrate(*measurements[name], false_alarms_per_hour=target)
                h = cal.thresholds
                h_s.append(h["stiffness"])
                h_d.append(h["damping"])
                others = [r for r in records if r != name]
                df = mf.evaluate(
                    others, faults=FAULTS, noise=[NOISE],
                    seeds=seeds, rates=(rate,), threshold=(h["stiffness"], h["damping"]),
                )
                healthy = df[df["kind"] == "healthy"]
                events += healthy["false_alarm_events"].sum()
                hours += healthy["seconds"].sum() / 3600.0
                for size, rows in df[df["kind"] != "healthy"].groupby(df["delta_a"].abs()):
                    found.setdefault(size, []).extend(rows["detected"])
                    prompt.setdefault(size, []).extend(rows["detected"] & (rows["delay"] <= 0.5))
            print(
                f"| {rate} Hz | {target:g} | {min(h_s):.4f}-{max(h_s):.4f} / "
                f"{min(h_d):.4f}-{max(h_d):.4f} | {int(events)} | {hours:.2f} "
                f"| {events / hours:.2f} | "
                + " / ".join(f"{np.mean(found[k]):.2f}" for k in sorted(found))
                + " | "
                + " / ".join(f"{np.mean(prompt[k]):.2f}" for k in sorted(prompt))
                + " |"
            )
    print(f"\n{time.perf_counter() - started:.0f} s")


if __name__ == "__main__":
    main()
