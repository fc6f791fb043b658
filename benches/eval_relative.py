"""The relative mode across records (issue 21 item 2): a GLR monitor with
``baseline="learned"`` learns on one healthy record, is carried by checkpoint
(``Monitor.to_bytes`` / ``from_bytes``, then ``reset(keep_baseline=True)``) to the next
records, and is scored there. Not a timed test; ``python benches/eval_relative.py`` from
the repository (``--seeds``, ``--rates``).

Protocol: the six horizontal records of the README's tables, noise 0.1 mm / 1 mm/s /
1 kN, seeds 1-3, 1 kHz and 200 Hz (the 1 kHz simulation decimated). Seed ``s`` learns on
record ``s - 1`` of the six and is carried to the other five. The model is the paper's
isolator, or the yielding lead-rubber bearing (``mf.bearings.lead_rubber_bearing``, the
preset the calibration tests use for "hysteresis shape off the design"), and is off the
plant by one error at a time:

- ``kappa +-3 %``: the model's ``kappa`` 3 % above or below the plant's;
- ``load cell +-2 %``: the measured ``phi`` is ``(1 +- 0.02) Phi``;
- ``shape``: the lead-rubber plant's exponent ``n = 3`` against the model's 2;

and the lead-rubber bearing's errors once more with the model first calibrated by
``mf.identify`` on the learning record (its default, the record choosing the free
parameters), then the baseline learned on the same record.

On each later record: the healthy run's false alarms (any isolator event), and a fault of
``|dA| = 0.05`` (stiffness -0.05, damping +0.05) from a quarter of the record's Arias
intensity for 10 s, found when the first alarm after the onset is returned (its time plus
the monitor's lag, as the issue counts delay) within 0.5 s and no alarm came before the
onset (counted apart: a false alarm, and one that may be open when the fault starts).
Then how much shaking each record needs before its baseline is learned (seconds of
record, fraction of its Arias intensity, rms velocity until then). ``--sets``: the GLR on
the lab, building and redundant sensor sets instead, each baseline, at 1 kHz.
"""

from __future__ import annotations

import argparse
import time

import mrfault as mf
import numpy as np
from mrfault.cli.commands import EVALUATE_RECORDS
from mrfault.evaluation import arias_quarter

#: The issue's sensor noise: 0.1 mm, 1 mm/s, 1 kN.
NOISE = (1e-4, 1e-3, 1e3)
#: The monitor's lag [samples] (the default): 20 ms at 1 kHz, 100 ms at 200 Hz.
LAG = 20
#: A change must be returned within this [s] (the issue's 0.5 s).
WITHIN = 0.5
#: The fault's size and length [s].
SIZE, LENGTH = 0.05, 10.0
#: Decimation of the 1 kHz simulation per rate [Hz].
EVERY = {1000: 1, 200: 5}


def plants():
    """(name, plant params, model params, load cell gain, calibrated first)."""
    paper = mf.IsolatorParams()
    lrb = mf.bearings.lead_rubber_bearing(2.0)
    out = []
    for label, p in (("paper", paper), ("lead-rubber", lrb)):
        for sign in (+1, -1):
            model = p.replace(kappa=p.kappa * (1.0 + sign * 0.03))
            out.append((f"{label}, kappa {sign * 3:+d} %", p, model, 1.0))
        for sign in (+1, -1):
            out.append((f"{label}, load cell {sign * 2:+d} %", p, p, 1.0 + sign * 0.02))
    out.append(("lead-rubber, shape n=3 vs 2", mf.bearings.lead_rubber_bearing(3.0), lrb, 1.0))
    # The lead-rubber bearing's errors again, after `mf.identify` on the learning record.
    calibrated = [(f"{n}, identify first", p, m, g) for n, p, m, g in out if "lead" in n]
    return [c + (False,) for c in out] + [c + (True,) for c in calibrated]


_SIMS: dict = {}


def simulation(plant, record, fault_kind):
    key = (repr(plant), record, fault_kind)
    if key not in _SIMS:
        gm = mf.records.load(record)
        fault = None
        if fault_kind is not None:
            t0 = arias_quarter(np.asarray(gm.accel), gm.dt)
            size = -SIZE if fault_kind == "stiffness" else SIZE
            fault = getattr(mf.Fault, fault_kind)(delta_a=size, start=t0, end=t0 + LENGTH)
        _SIMS[key] = mf.simulate(gm, params=plant, fault=fault, dt=1e-3)
    return _SIMS[key]


def measured(sim, every, gain, seed, salt):
    rng = np.random.default_rng([seed, salt])
    t, x, v, phi = (np.asarray(a)[::every] for a in (sim.t, sim.x, sim.v, sim.phi))
    n = len(t)
    return (t, x + NOISE[0] * rng.standard_normal(n), v + NOISE[1] * rng.standard_normal(n),
            gain * phi + NOISE[2] * rng.standard_normal(n))


def isolator_alarms(res):
    v = np.asarray(res.verdict)
    return (v >= 1) & (v != int(mf.Verdict.SENSOR))


def run_condition(name, plant, model, gain, calibrate, rate, seeds):
    every, dt = EVERY[rate], 1e-3 * EVERY[rate]
    healthy_runs = false_alarms = found = faults = early = 0
    unlearned = 0
    delays = []
    for seed in seeds:
        learn_on = EVALUATE_RECORDS[(seed - 1) % len(EVALUATE_RECORDS)]
        t, x, v, phi = measured(simulation(plant, learn_on, None), every, gain, seed, 0)
        params = mf.identify(t, x, v, phi, params=model).params if calibrate else model
        mon = mf.Monitor(params=params, dt=dt, lag=LAG, stage="glr", baseline="learned")
        mon.update_many(x, v, phi, signals=False)
        if mon.learned_baseline is None:
            unlearned += 1
            continue
        carried = mon.to_bytes()
        for r, record in enumerate(EVALUATE_RECORDS):
            if record == learn_on:
                continue
            for k, kind in enumerate((None, "stiffness", "damping")):
                sim = simulation(plant, record, kind)
                t, x, v, phi = measured(sim, every, gain, seed, 1 + 3 * r + k)
                m = mf.Monitor.from_bytes(carried)
                m.reset(keep_baseline=True)
                res = m.update_many(x, v, phi, signals=False)
                tt, alarm = np.asarray(res.t), isolator_alarms(res)
                if kind is None:
                    healthy_runs += 1
                    false_alarms += len(res.events)
                    continue
                gm = mf.records.load(record)
                onset = arias_quarter(np.asarray(gm.accel), gm.dt)
                faults += 1
                before = bool((alarm & (tt < onset)).any())
                early += int(before)
                after = alarm & (tt >= onset)
                # Found: a first alarm after the onset, none before it (an alarm already
                # open at the onset finds nothing).
                if after.any() and not before:
                    delay = tt[np.argmax(after)] - onset + LAG * dt
                    delays.append(delay)
                    found += int(delay <= WITHIN)
    return {
        "condition": name, "rate": rate, "healthy_runs": healthy_runs,
        "false_alarms": false_alarms, "faults": faults, "found": found, "early": early,
        "median_delay": float(np.median(delays)) if delays else float("nan"),
        "unlearned": unlearned,
    }


def learning_shaking(rate, seeds):
    """Per record: when its healthy run's baseline is learned (paper isolator, no model
    error), as seconds, fraction of the record's Arias intensity, rms velocity until then."""
    every, dt = EVERY[rate], 1e-3 * EVERY[rate]
    rows = []
    plant = mf.IsolatorParams()
    for r, record in enumerate(EVALUATE_RECORDS):
        gm = mf.records.load(record)
        a = np.asarray(gm.accel)
        arias = np.cumsum(a * a) * gm.dt
        sim = simulation(plant, record, None)
        ts = []
        for seed in seeds:
            t, x, v, phi = measured(sim, every, 1.0, seed, 100 + r)
            mon = mf.Monitor(dt=dt, lag=LAG, stage="glr", baseline="learned")
            mon.update_many(x, v, phi, signals=False)
            ts.append(np.nan if mon.learned_baseline is None else mon.learned_baseline[2])
        t_learned = float(np.nanmedian(ts)) if np.isfinite(ts).any() else float("nan")
        if np.isfinite(t_learned):
            i = min(int(t_learned / gm.dt), len(arias) - 1)
            fraction = arias[i] / arias[-1]
            st, sv = np.asarray(sim.t), np.asarray(sim.v)
            rms_v = float(np.sqrt(np.mean(sv[st <= t_learned] ** 2)))
        else:
            fraction = rms_v = float("nan")
        rows.append((record, t_learned, fraction, rms_v, sum(np.isnan(ts))))
    return rows


def sensor_sets(seeds):
    """The GLR on the derived and redundant sensor sets (``x, phi``; ``x, a_base,
    a_ground``; ``x, phi, a_base, a_ground``; accelerometers 0.01 m/s^2), each baseline,
    each record learning from itself (offline ``detect``): healthy runs with an isolator
    alarm, and stiffness -0.05 from 5 s after the Arias quarter (once the baseline is
    learned) found within 0.5 s with nothing before it."""
    sets = {"lab": ("x", "phi"), "building": ("x", "a_base", "a_ground"),
            "redundant": ("x", "phi", "a_base", "a_ground")}
    counts = {}
    for r, record in enumerate(EVALUATE_RECORDS):
        gm = mf.records.load(record)
        onset = arias_quarter(np.asarray(gm.accel), gm.dt) + 5.0
        for kind in (None, "stiffness"):
            fault = None if kind is None else mf.Fault.stiffness(
                delta_a=-SIZE, start=onset, end=onset + LENGTH)
            sim = mf.simulate(gm, fault=fault)
            for seed in seeds:
                noise = mf.SensorNoise(x=NOISE[0], v=NOISE[1], phi=NOISE[2], a=1e-2,
                                       seed=10 * r + seed)
                x, v, phi = noise.apply(sim)
                a_ground, a_base, _ = noise.accelerations(sim)
                channels = {"x": x, "phi": phi, "a_base": a_base, "a_ground": a_ground}
                for name, names in sets.items():
                    for baseline in ("model", "learned"):
                        res = mf.detect(sim.t, **{c: channels[c] for c in names},
                                        stage="glr", baseline=baseline)
                        tt, alarm = np.asarray(res.t), isolator_alarms(res)
                        c = counts.setdefault((name, baseline), [0, 0, 0, 0])
                        if kind is None:
                            c[0] += int(alarm.any())
                            c[1] += 1
                            continue
                        after = alarm & (tt >= onset)
                        clean = not (alarm & (tt < onset)).any()
                        c[2] += int(clean and after.any()
                                    and tt[np.argmax(after)] - onset + LAG * 1e-3 <= WITHIN)
                        c[3] += 1
    print("| set | baseline | healthy runs with an alarm | stiffness -0.05 found within 0.5 s |")
    print("|---|---|---|---|")
    for (name, baseline), c in counts.items():
        print(f"| {name} | {baseline} | {c[0]} / {c[1]} | {c[2]} / {c[3]} |", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--rates", type=int, nargs="+", default=[1000, 200])
    parser.add_argument("--sets", action="store_true",
                        help="only the sensor sets' table (1 kHz, paper isolator)")
    args = parser.parse_args()
    seeds = range(1, args.seeds + 1)
    start = time.time()
    if args.sets:
        sensor_sets(seeds)
        print(f"\n{time.time() - start:.0f} s")
        return
    print("| condition | rate | false alarm events / healthy runs | found within 0.5 s | "
          "median delay [s] | fault runs with an alarm before the onset | not learned |")
    print("|---|---|---|---|---|---|---|")
    for rate in args.rates:
        for name, plant, model, gain, calibrate in plants():
            s = run_condition(name, plant, model, gain, calibrate, rate, seeds)
            print(f"| {s['condition']} | {rate} Hz | {s['false_alarms']} / {s['healthy_runs']}"
                  f" | {s['found']} / {s['faults']} | {s['median_delay']:.3f} | "
                  f"{s['early']} | {s['unlearned']} |", flush=True)
    print()
    print("| record | rate | learned at [s] | Arias fraction | rms v until then [m/s] |"
          " runs not learned |")
    print("|---|---|---|---|---|---|")
    for rate in args.rates:
        for record, t_l, fraction, rms_v, missing in learning_shaking(rate, seeds):
            print(f"| {record} | {rate} Hz | {t_l:.2f} | {fraction:.3f} | {rms_v:.3f} | "
                  f"{missing} |", flush=True)
    print(f"\n{time.time() - start:.0f} s")


if __name__ == "__main__":
    main()
