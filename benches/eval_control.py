"""Detection under semi-active control with noisy sensors (issue #12): the table of
docs/mr_damper.md's "Under sensor noise", printed (not a timed test; run
``python benches/eval_control.py``).

Scenarios: the six horizontal PEER records of ``benches/eval_noise.py``, the damper
``mf.MRDamper()`` under the ``"semiactive"`` (Lyapunov) and ``"clipped"`` laws; faults
starting when a quarter of the record's Arias intensity has arrived (eval_noise's onset):
a coil/driver failure and voltages stuck at 0.5 V and 1.5 V (to the record's end),
stiffness -0.1 and -0.05 and damping +0.1 (on a 10 s window); healthy runs of every record
and law with extra noise seeds, so that the false-alarm figure covers more than half an
hour per rate. Gaussian sensor noise of 0.1 mm, 1 mm/s and 1 kN (``mf.SensorNoise``,
seeded) or none.

Rates. At 1 kHz the plant, the controller and the sensors share the step. At 200 Hz and
100 Hz two set-ups are scored: ``ctrl`` -- the controller runs at the sensors' rate
(``mf.simulate(dt=1/rate)``: each command is held over one sensor interval, as the
detector's driver model assumes) -- and ``sub`` -- the controller runs at 1 kHz and the
monitor logs every 5th / 10th sample of ``x, v, Phi`` and of the command (the command
then changes inside the detector's sampling interval); ``sub, held`` -- the same, with the command
logged as the one that, held over each logged interval, has the effect of the controller's
commands inside it (``mf.MRDamper.held_command``).

The controller sees the plant's true state; the noise is added to what the detector reads.

Scoring (eval_noise's rules): detected -- the fault's verdict is raised within 3 s of the
onset and lasts 0.5 s; delay -- onset to its first sample; within 0.5 s -- detected with
delay <= 0.5 s; kind right -- the first alarmed sample after the onset names the fault;
false alarms -- alarm events of healthy runs, and events of fault runs that start before
the onset, per hour of the monitored time they came from.

``--quick``: two records, one law, one seed.
"""

from __future__ import annotations

import argparse
import time

import mrfault as mf
import numpy as np
from eval_noise import NOISE, PROMPT, RECORDS, SUSTAINED, WINDOW_AFTER_ONSET, onset

LAWS = ("semiactive", "clipped")
SEEDS = (1, 2, 3)
#: Extra seeds of the healthy runs: 6 records x 2 laws x ~45 s x 6 seeds ~ 0.9 h per rate.
HEALTHY_SEEDS = (1, 2, 3, 4, 5, 6)
BEARING_SECONDS = 10.0
#: (label, simulation step, every-th sample kept, what is logged as the command).
RATES = (
    ("1 kHz", 1e-3, 1, "command"),
    ("200 Hz ctrl", 5e-3, 1, "command"),
    ("200 Hz sub", 1e-3, 5, "command"),
    ("200 Hz sub, held", 1e-3, 5, "held"),
    ("100 Hz ctrl", 1e-2, 1, "command"),
    ("100 Hz sub", 1e-3, 10, "command"),
    ("100 Hz sub, held", 1e-3, 10, "held"),
)
VOLTAGE_KINDS = {"coil": mf.Verdict.COIL, "stuck_voltage": mf.Verdict.STUCK_VOLTAGE}
BEARING_KINDS = {"stiffness": mf.Verdict.STIFFNESS, "damping": mf.Verdict.DAMPING}
CASES = (
    ("coil", None),
    ("stuck_voltage", 0.5),
    ("stuck_voltage", 1.5),
    ("stiffness", -0.1),
    ("stiffness", -0.05),
    ("damping", 0.1),
)


def make_fault(kind: str, size: float | None, t0: float) -> mf.Fault:
    if kind == "coil":
        return mf.Fault.coil(start=t0)
    if kind == "stuck_voltage":
        return mf.Fault.stuck_voltage(size, start=t0)
    return getattr(mf.Fault, kind)(delta_a=size, start=t0, end=t0 + BEARING_SECONDS)


def measured(sim: mf.Simulation, every: int, seed: int | None, logged: str = "command"):
    """``t, x, v, Phi, V`` as the monitor logs them: every ``every``-th sample, noisy."""
    x, v, phi = (np.asarray(a) for a in (sim.x, sim.v, sim.phi))
    if seed is not None:
        noise = mf.SensorNoise(x=NOISE[0], v=NOISE[1], phi=NOISE[2], seed=seed)
        x, v, phi = noise.apply_arrays(x, v, phi)
    t, volts = np.asarray(sim.t), np.asarray(sim.voltage)
    logged_volts = volts[::every]
    if logged == "held":
        logged_volts = mf.MRDamper().held_command(volts, every, dt=t[1] - t[0])
    return (t[::every], *(a[::every] for a in (x, v, phi)), logged_volts)


def score(res: mf.Detection, t0: float | None, code: int | None) -> dict:
    """One run's outcome; ``t0 = None`` for a healthy run (every event is false)."""
    t = np.asarray(res.t)
    monitored = t[-1] - t[0]
    if t0 is None:
        return {"false": len(res.events), "hours": monitored / 3600.0}
    verdict = np.asarray(res.verdict)
    dt = t[1] - t[0]
    out = {
        "false": sum(e.start < t0 for e in res.events),
        "hours": (t0 - t[0]) / 3600.0,
    }
    after = (t >= t0) & (t <= t0 + WINDOW_AFTER_ONSET)
    alarmed = after & (verdict >= 1)
    out["kind_right"] = bool(alarmed.any()) and verdict[np.argmax(alarmed)] == code
    right = after & (verdict == code)
    out["detected"], out["delay"] = False, np.nan
    if right.any():
        i = int(np.argmax(right))
        off = verdict[i:] != code
        run = int(np.argmax(off)) if off.any() else len(t) - i
        if run * dt >= SUSTAINED:
            out["detected"], out["delay"] = True, t[i] - t0
    return out


def run(records, laws, seeds, healthy_seeds, rates) -> list[dict]:
    damper = mf.MRDamper()
    rows = []
    for name in records:
        gm = mf.records.load(name)
        t0 = onset(gm)
        for law in laws:
            for label, dt, every, logged in rates:
                cases = [(None, None)] + list(CASES)
                for kind, size in cases:
                    fault = None if kind is None else make_fault(kind, size, t0)
                    sim = mf.simulate(gm, damper=damper, control=law, fault=fault, dt=dt)
                    code = None if kind is None else int({**VOLTAGE_KINDS, **BEARING_KINDS}[kind])
                    run_seeds = healthy_seeds if kind is None else seeds
                    for seed in (None, *run_seeds):
                        t, x, v, phi, volts = measured(sim, every, seed, logged)
                        res = mf.detect(t, x, v, phi, u=volts, damper=damper)
                        row = score(res, None if kind is None else t0, code)
                        row.update(record=name, law=law, rate=label, kind=kind, size=size,
                                   noisy=seed is not None)
                        rows.append(row)
    return rows


def case_label(kind: str, size: float | None) -> str:
    if kind == "coil":
        return "coil"
    if kind == "stuck_voltage":
        return f"stuck {size:.1f} V"
    return f"{kind} {size:+.2f}"


def table(rows: list[dict], rates) -> None:
    def frac(rs, key):
        return np.mean([bool(r[key]) for r in rs]) if rs else np.nan

    def prompt(rs):
        return np.mean([r["detected"] and r["delay"] <= PROMPT for r in rs]) if rs else np.nan

    for label, *_ in rates:
        print(f"## {label}")
        print("| case | detected clean / noisy | within 0.5 s clean / noisy "
              "| median delay noisy [s] | kind right at first alarm clean / noisy |")
        print("|---|---|---|---|---|")
        for kind, size in CASES:
            sel = [r for r in rows if r["rate"] == label and r["kind"] == kind
                   and r["size"] == size]
            clean = [r for r in sel if not r["noisy"]]
            noisy = [r for r in sel if r["noisy"]]
            delays = [r["delay"] for r in noisy if r["detected"]]
            print(
                f"| {case_label(kind, size)} | {frac(clean, 'detected'):.2f} / "
                f"{frac(noisy, 'detected'):.2f} | {prompt(clean):.2f} / {prompt(noisy):.2f} "
                f"| {np.median(delays) if delays else np.nan:.2f} "
                f"| {frac(clean, 'kind_right'):.2f} / {frac(noisy, 'kind_right'):.2f} |"
            )
        for noisy in (False, True):
            healthy = [r for r in rows if r["rate"] == label and r["kind"] is None
                       and r["noisy"] == noisy]
            before = [r for r in rows if r["rate"] == label and r["kind"] is not None
                      and r["noisy"] == noisy]
            fh = sum(r["false"] for r in healthy)
            hh = sum(r["hours"] for r in healthy)
            fb = sum(r["false"] for r in before)
            hb = sum(r["hours"] for r in before)
            print(
                f"\n{'noisy' if noisy else 'clean'}: false alarms {fh} in {len(healthy)} "
                f"healthy runs ({hh:.2f} h, {fh / hh:.1f}/h); {fb} before onset in "
                f"{len(before)} fault runs ({hb:.2f} h, {fb / hb:.1f}/h)"
            )
        print()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--laws", nargs="*", default=list(LAWS))
    parser.add_argument("--rates", nargs="*", default=[r[0] for r in RATES])
    args = parser.parse_args()
    records = RECORDS[::3] if args.quick else RECORDS
    laws = args.laws[:1] if args.quick else args.laws
    seeds = SEEDS[:1] if args.quick else SEEDS
    healthy_seeds = HEALTHY_SEEDS[:1] if args.quick else HEALTHY_SEEDS
    rates = [r for r in RATES if r[0] in args.rates]
    started = time.perf_counter()
    rows = run(records, laws, seeds, healthy_seeds, rates)
    seconds = time.perf_counter() - started
    print(f"{len(rows)} runs over {len(records)} records, laws {', '.join(laws)}, "
          f"in {seconds:.0f} s\n")
    table(rows, rates)


if __name__ == "__main__":
    main()
