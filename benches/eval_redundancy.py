"""Sensor faults with redundancy: ``python benches/eval_redundancy.py``.

The table of docs/sensors.md, "Sensor faults, with redundancy". Each scenario: a record
simulated at 1 kHz (the paper's single mass), measured by ``mf.SensorNoise(x=1e-4,
phi=1e3, a=1e-2, seed=...)`` (LVDT 0.1 mm, load cell 1 kN, accelerometers 0.01 m/s^2
rms, each its own stream, as ``benches/eval_sensors.py``), decimated to the rate and
detected by ``mf.detect(t, x=, phi=, a_base=, a_ground=)`` (the redundant set). The
change starts at the Arias-quarter onset (``mf.evaluation.arias_quarter``):

- a gain of +-2 % of the load cell (``phi``) or of the base accelerometer (``a_base``)
  from the onset to the record's end: right if the sensor alarms raised after the onset
  name that channel and none was raised before; "isolator" if any isolator alarm rose;
- stiffness -0.05/-0.1/-0.2 and damping +0.05/+0.1/+0.2 for 10 s: scored by
  ``mf.evaluation``'s own rule (the right verdict held 0.5 s within 3 s of the onset),
  and whether a sensor alarm rose;
- healthy: sensor and isolator alarm events over the healthy hours;
- a gain of +-2 % of the LVDT (``x``): what the set makes of it (no test compares ``x``
  with the integrated accelerations: measured, not named).

``--quick``: two records, one seed, 1 kHz. ``--healthy-only --seeds 16``: the false
alarms over 1.2 healthy hours per rate.
"""

from __future__ import annotations

import argparse
import sys
from concurrent.futures import ProcessPoolExecutor

import mrfault as mf
import numpy as np
from mrfault import evaluation as ev
from mrfault.cli.commands import EVALUATE_RECORDS

FAULTS = (("stiffness", -0.05), ("stiffness", -0.1), ("stiffness", -0.2),
          ("damping", 0.05), ("damping", 0.1), ("damping", 0.2))
GAINS = (("phi", 0.02), ("phi", -0.02), ("a_base", 0.02), ("a_base", -0.02),
         ("x", 0.02), ("x", -0.02))
NOISE = {"x": 1e-4, "phi": 1e3, "a": 1e-2}
DURATION = 10.0  # isolator fault window [s]
WINDOW, SUSTAINED, WARMUP = 3.0, 0.5, 0.5  # mf.evaluate's scoring


def measured(sim, seed: int, every: int) -> dict:
    noise = mf.SensorNoise(**NOISE, seed=seed)
    x, _v, phi = noise.apply(sim)
    a_ground, a_base, _ = noise.accelerations(sim)
    out = {"t": np.asarray(sim.t), "x": x, "phi": phi, "a_base": a_base, "a_ground": a_ground}
    return {k: np.ascontiguousarray(v[::every]) for k, v in out.items()}


#: The decision stage (``--stage``), set in each worker by ``_use_stage``.
STAGE = "sequential"


def _use_stage(stage: str) -> None:
    global STAGE
    STAGE = stage


def detect(m: dict):
    return mf.detect(m["t"], x=m["x"], phi=m["phi"], a_base=m["a_base"],
                     a_ground=m["a_ground"], stage=STAGE)


def split(events):
    sensor = [e for e in events if e.kind == mf.Verdict.SENSOR]
    return sensor, [e for e in events if e.kind != mf.Verdict.SENSOR]


def run_record(job: tuple) -> list[dict]:
    record, seed, rate, healthy_only = job
    gm = mf.records.load(record)
    t0 = ev.arias_quarter(np.asarray(gm.accel), gm.dt)
    every = 1000 // rate
    scenario_seed = 1000 * seed + EVALUATE_RECORDS.index(record)
    rows = []
    healthy = mf.simulate(gm)
    base = measured(healthy, scenario_seed, every)
    res = detect(base)
    sensor, isolator = split(res.events)
    rows.append({"case": "healthy", "sensor_events": len(sensor),
                 "isolator_events": len(isolator),
                 "hours": (float(base["t"][-1]) - WARMUP) / 3600.0})
    for channel, gain in () if healthy_only else GAINS:
        m = dict(base)
        after = m["t"] >= t0
        m[channel] = m[channel].copy()
        m[channel][after] *= 1.0 + gain
        sensor, isolator = split(detect(m).events)
        named = [e.sensor for e in sensor if e.raised >= t0]
        right = bool(named) and all(n == channel for n in named) and all(
            e.raised >= t0 for e in sensor)
        delay = min((e.raised - t0 for e in sensor if e.raised >= t0), default=np.nan)
        rows.append({"case": f"gain {channel} {gain:+.0%}", "right": right,
                     "named": ",".join(sorted(set(named))) or "-",
                     "isolator": bool(isolator), "delay": delay})
    for kind, size in () if healthy_only else FAULTS:
        f = getattr(mf.Fault, kind)(delta_a=size, start=t0, end=t0 + DURATION)
        m = measured(mf.simulate(gm, fault=f), scenario_seed, every)
        res = detect(m)
        sensor, _ = split(res.events)
        score = ev._score(res, t0, DURATION, kind, size, WINDOW, SUSTAINED, WARMUP)
        rows.append({"case": f"{kind} {size:+.2f}", "detected": score["detected"],
                     "delay": score["delay"], "sensor": bool(sensor),
                     "error": score["delta_a_error"]})
    for r in rows:
        r.update(record=record, seed=seed, rate=rate)
    return rows


def summarise(rows: list[dict]) -> None:
    for rate in sorted({r["rate"] for r in rows}, reverse=True):
        sel = [r for r in rows if r["rate"] == rate]
        print(f"--- {rate} Hz")
        for case in dict.fromkeys(r["case"] for r in sel):
            c = [r for r in sel if r["case"] == case]
            if case == "healthy":
                print(f"{case:18} sensor events {sum(r['sensor_events'] for r in c)}, "
                      f"isolator events {sum(r['isolator_events'] for r in c)} in "
                      f"{sum(r['hours'] for r in c):.3f} h")
            elif case.startswith("gain"):
                right = sum(r["right"] for r in c)
                iso = sum(r["isolator"] for r in c)
                names = sorted({r["named"] for r in c})
                delays = [r["delay"] for r in c if np.isfinite(r["delay"])]
                med = float(np.median(delays)) if delays else float("nan")
                print(f"{case:18} right channel {right}/{len(c)}, isolator alarm {iso}/{len(c)},"
                      f" named {names}, median delay {med:.3f} s")
            else:
                det = sum(r["detected"] for r in c)
                sens = sum(r["sensor"] for r in c)
                err = [abs(r["error"]) for r in c if np.isfinite(r["error"])]
                print(f"{case:18} named isolator {det}/{len(c)}, sensor alarm {sens}/{len(c)}, "
                      f"median |size error| {float(np.median(err)) if err else float('nan'):.4f}")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--healthy-only", action="store_true",
                        help="no changes: false alarms over more healthy hours (use --seeds)")
    parser.add_argument("--stage", choices=("sequential", "glr"), default="sequential",
                        help="the isolator's decision stage")
    args = parser.parse_args()
    records = EVALUATE_RECORDS[:2] if args.quick else EVALUATE_RECORDS
    seeds = 1 if args.quick else args.seeds
    rates = (1000,) if args.quick else (1000, 200)
    jobs = [(r, s, rate, args.healthy_only) for r in records for s in range(seeds)
            for rate in rates]
    rows: list[dict] = []
    print(f"stage: {args.stage}")
    with ProcessPoolExecutor(args.workers, initializer=_use_stage, initargs=(args.stage,)) as pool:
        for chunk in pool.map(run_record, jobs):
            rows.extend(chunk)
    summarise(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
