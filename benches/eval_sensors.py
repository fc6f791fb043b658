"""Detection from the sensors buildings and laboratories have: ``python benches/eval_sensors.py``.

The table of docs/sensors.md. Each scenario: a record simulated at 1 kHz (the paper's
single mass, or the default 5-storey building ``mf.Superstructure.uniform()`` on the same
isolator, total mass the paper's ``m``), a fault for 10 s from the Arias-quarter onset
(or none), measured by ``mf.SensorNoise(x=1e-4, v=1e-3, phi=1e3, a=1e-2, seed=...)`` (LVDT
0.1 mm, velocity 1 mm/s, load cell 1 kN, every accelerometer 0.01 m/s^2 rms, each its own
stream), decimated to the rate, detected by ``mf.detect`` from one sensor set, and scored
by ``mf.evaluation``'s own scoring (``_score``: detection = the right verdict held 0.5 s
within 3 s of the onset; the delay is to its first sample).

Sets: ``paper`` (x, v, phi), ``lab`` (x, phi), ``building`` (x, a_base, a_ground, rigid
plant), ``building5`` (x, a_base, a_floors, a_ground, masses; 5-storey plant),
``building5_base`` (x, a_base, a_ground on the 5-storey plant: the base-only shortcut),
``accel_offline`` / ``accel_streaming`` (a_base, a_ground; rigid plant; whole-record
baseline correction / causal high-pass).

Prints, per set and rate: faults found within 0.5 s (1 s for the accelerometer sets) of
dA >= 0.05 (0.1 for the accelerometer sets, the issue's targets) of both kinds, false
alarm events and healthy hours, and the median absolute size error; and the base-only
force error ``rms(-m a_base - c v - Phi) / rms(Phi)`` on the 5-storey building.
``--quick``: two records, one seed, 1 kHz. ``--records stochastic --count 6``: six
synthetic records of ``mf.records.stochastic`` instead of the PEER records
(``benches/mrbench/protocols.py``), the held-out check of the derived sets' decision
defaults, which were chosen on the PEER records.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import sys
from concurrent.futures import ProcessPoolExecutor

import mrfault as mf
import numpy as np
from mrfault import evaluation as ev

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mrbench import protocols  # noqa: E402

FAULTS = (
    ("stiffness", -0.05),
    ("stiffness", -0.1),
    ("stiffness", -0.2),
    ("damping", 0.05),
    ("damping", 0.1),
    ("damping", 0.2),
)
SETS = (
    "paper",
    "lab",
    "building",
    "building5",
    "building5_base",
    "accel_offline",
    "accel_streaming",
)
DURATION = 10.0  # fault window [s]
WINDOW = 3.0  # mf.evaluate's detection window [s]
SUSTAINED = 0.5  # mf.evaluate's sustained-verdict rule [s]
WARMUP = 0.5  # the decision stage's default warm-up [s]
NOISE = {"x": 1e-4, "v": 1e-3, "phi": 1e3, "a": 1e-2}
#: Detection-delay targets of the issue's table [s].
TARGET_DELAY = {"accel_offline": 1.0, "accel_streaming": 1.0}
DEFAULT_DELAY = 0.5
#: Smallest |dA| of the issue's detection target per set: 0.1 for the accelerometer
#: sets (their threshold is 0.05), 0.05 for the others.
TARGET_MIN_SIZE = {"accel_offline": 0.1, "accel_streaming": 0.1}
DEFAULT_MIN_SIZE = 0.05


def detect_set(name: str, t, meas: dict, masses) -> object:
    """One sensor set's detection on measured channels ``meas``."""
    if name == "paper":
        return mf.detect(t, meas["x"], meas["v"], meas["phi"])
    if name == "lab":
        return mf.detect(t, x=meas["x"], phi=meas["phi"])
    if name in ("building", "building5_base"):
        return mf.detect(t, x=meas["x"], a_base=meas["a_base"], a_ground=meas["a_ground"])
    if name == "building5":
        return mf.detect(
            t, x=meas["x"], a_base=meas["a_base"], a_floors=meas["a_floors"],
            a_ground=meas["a_ground"], masses=masses,
        )
    if name == "accel_offline":
        return mf.detect(t, a_base=meas["a_base"], a_ground=meas["a_ground"])
    if name == "accel_streaming":
        return mf.detect(
            t, a_base=meas["a_base"], a_ground=meas["a_ground"], drift="streaming"
        )
    raise ValueError(name)


def measured(sim, seed: int, every: int) -> dict:
    """Every channel of ``sim`` measured with the scenario's noise, decimated."""
    noise = mf.SensorNoise(**NOISE, seed=seed)
    x, v, phi = noise.apply(sim)
    a_ground, a_base, a_floors = noise.accelerations(sim)
    out = {"t": np.asarray(sim.t), "x": x, "v": v, "phi": phi, "a_base": a_base,
           "a_ground": a_ground, "a_floors": a_floors}
    return {k: (None if val is None else np.ascontiguousarray(val[::every]))
            for k, val in out.items()}


def run_record(job: tuple) -> list[dict]:
    """Every scenario of one record, seed and rate (plain data in and out)."""
    record, index, seed, rate, sets, faults = job
    gm = protocols.load(record)
    t0 = ev.arias_quarter(np.asarray(gm.accel), gm.dt)
    storeys = mf.Superstructure.uniform()
    masses = storeys.detector_masses()
    every = 1000 // rate
    rows = []
    for fault in (None, *faults):
        f = None if fault is None else getattr(mf.Fault, fault[0])(
            delta_a=fault[1], start=t0, end=t0 + DURATION)
        rigid = mf.simulate(gm, fault=f)
        building = mf.simulate(gm, fault=f, superstructure=storeys)
        scenario_seed = 1000 * seed + index
        meas = {"rigid": measured(rigid, scenario_seed, every),
                "building": measured(building, scenario_seed, every)}
        for name in sets:
            m = meas["building" if name.startswith("building5") else "rigid"]
            res = detect_set(name, m["t"], m, masses)
            kind, size = (None, 0.0) if fault is None else fault
            score = ev._score(res, t0, DURATION, kind, size, WINDOW, SUSTAINED, WARMUP)
            rows.append({"record": record, "seed": seed, "rate": rate, "set": name,
                         "kind": kind, "delta_a": size,
                         "hours": (float(m["t"][-1]) - WARMUP) / 3600.0, **score})
    return rows


def base_only_error(records) -> list[float]:
    """``rms(-m a_base - c v - Phi) / rms(Phi)`` of the healthy 5-storey building."""
    p = mf.IsolatorParams()
    storeys = mf.Superstructure.uniform()
    out = []
    for record in records:
        sim = mf.simulate(protocols.load(record), superstructure=storeys)
        err = -p.m * np.asarray(sim.a_base) - p.c * np.asarray(sim.v) - np.asarray(sim.phi)
        out.append(float(np.sqrt(np.mean(err**2)) / np.sqrt(np.mean(np.asarray(sim.phi) ** 2))))
    return out


def summarise(rows: list[dict]) -> None:
    print(f"{'set':16} {'rate':>5} {'found':>9} {'<=delay':>8} {'med delay':>9} "
          f"{'false ev':>8} {'healthy h':>9} {'med |err|':>9}")
    for name in SETS:
        for rate in sorted({r["rate"] for r in rows}, reverse=True):
            sel = [r for r in rows if r["set"] == name and r["rate"] == rate]
            if not sel:
                continue
            least = TARGET_MIN_SIZE.get(name, DEFAULT_MIN_SIZE)
            faulty = [r for r in sel if r["kind"] is not None and abs(r["delta_a"]) >= least]
            limit = TARGET_DELAY.get(name, DEFAULT_DELAY)
            found = [r for r in faulty if r["detected"] and r["delay"] <= limit]
            delays = [r["delay"] for r in faulty if r["detected"]]
            healthy = [r for r in sel if r["kind"] is None]
            false_events = sum(r["false_alarm_events"] for r in sel)
            errors = [abs(r["delta_a_error"]) for r in faulty
                      if not math.isnan(r["delta_a_error"])]
            print(
                f"{name:16} {rate:5d} {len(found):4d}/{len(faulty):<4d} "
                f"{100.0 * len(found) / max(len(faulty), 1):7.1f}% "
                f"{statistics.median(delays) if delays else math.nan:9.3f} "
                f"{false_events:8d} {sum(r['hours'] for r in healthy):9.3f} "
                f"{statistics.median(errors) if errors else math.nan:9.4f}"
            )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--sets", default=",".join(SETS))
    parser.add_argument("--healthy-only", action="store_true",
                        help="no faults: false alarms over more healthy hours (use --seeds)")
    parser.add_argument("--records", choices=("peer", "stochastic"), default="peer")
    parser.add_argument("--count", type=int, default=6, help="stochastic records")
    args = parser.parse_args()
    records = protocols.record_names(args.records, args.count)
    records = records[:2] if args.quick else records
    seeds = 1 if args.quick else args.seeds
    rates = (1000,) if args.quick else (1000, 200)
    sets = tuple(args.sets.split(","))
    faults = () if args.healthy_only else FAULTS
    jobs = [(r, i, s, rate, sets, faults) for i, r in enumerate(records)
            for s in range(seeds) for rate in rates]
    rows: list[dict] = []
    with ProcessPoolExecutor(args.workers) as pool:
        for chunk in pool.map(run_record, jobs):
            rows.extend(chunk)
    summarise(rows)
    errors = base_only_error(records)
    print("base-only force error rms(-m a_base - c v - Phi)/rms(Phi), 5-storey building: "
          + ", ".join(f"{e:.3f}" for e in errors)
          + f"; median {statistics.median(errors):.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
