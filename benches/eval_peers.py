"""mrfault beside two UKF peers on the same scenarios: ``python benches/eval_peers.py``.

The peers (``benches/mrbench/ukf_peer.py``, filterpy) track the Bouc-Wen amplitude A as a
random-walk state: ``ukf4`` on ``(x, v, w, A)`` given the true ground acceleration,
``ukf2`` on ``(w, A)`` driven by the measured velocity. Their verdict is STIFFNESS while
``|A_hat - A| > 0.025`` (mrfault's default threshold) after the same 0.1 s debounce and
warm-up as mrfault's decision stage; they cannot name a damping fault.

Scenarios and metrics are those of ``mf.evaluate`` (``python/mrfault/evaluation.py``): the
Arias-quarter onset, a 10 s fault window, the evaluation's sensor noise (0.1 mm, 1 mm/s,
1 kN) with its per-scenario seeds, decimation to the rate, and its scoring function, so a
peer's row has the same columns and rules as mrfault's. mrfault's rows come from
``mf.evaluate`` itself; this script re-runs ``mf.detect`` on the very samples it gives the
peers and stops if that does not reproduce them.

Default subset: three records (one per earthquake), stiffness -0.05 / -0.1 / -0.2, damping
+0.05 / +0.2, healthy; 2 seeds; 1 kHz and 200 Hz; the first 15 s of each record (filterpy
costs hundreds of µs per sample). ``--quick``: El Centro, 1 seed, 1 kHz, 10 s.
``--six``: the six records of ``mrfault evaluate`` (issue 21's protocol); ``--rates`` and
``--faults`` (``kind:dA`` pairs) choose a subset.

CPU per sample: medians of ``--repeats`` runs in this process, interleaved, on El Centro's
healthy noisy samples at 1 kHz: the peers on a ``PEER_TIMING_SAMPLES`` slice of strong
motion, ``mf.detect`` and ``Monitor.update_many`` on the whole record; CPU time
(``time.process_time``), since the machine is shared.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import sys
import time
from concurrent.futures import ProcessPoolExecutor

import mrfault as mf
import numpy as np
from mrfault import evaluation as ev
from mrfault.cli.commands import EVALUATE_RECORDS

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mrbench.ukf_peer import BoucWenUKF, PlantUKF, decide  # noqa: E402

RECORDS = (
    "el_centro_1940_180",
    "loma_prieta_1989_corralitos_000",
    "san_fernando_1971_pacoima_dam_164",
)
assert set(RECORDS) <= set(EVALUATE_RECORDS)
FAULTS = (
    ("stiffness", -0.05),
    ("stiffness", -0.1),
    ("stiffness", -0.2),
    ("damping", 0.05),
    ("damping", 0.2),
)
DURATION = 10.0  # fault window [s], mf.evaluate's default
PEER_TIMING_SAMPLES = 1000
# "mrfault glr": the same samples through mf.detect(stage="glr") (docs/decision-stages.md).
DETECTORS = ("mrfault", "mrfault glr", "ukf4", "ukf2")
PEERS = ("ukf4", "ukf2")


def _scenarios(records, r, seeds, rates, record_seconds, faults):
    """mf.evaluate's loops for record ``r`` of ``records``, one noise setting and no
    mismatch: (label, ground motion, onset, kind, dA, seed, noise seed, rate)."""
    label, gm = ev._records(list(records), record_seconds)[r]
    t0 = ev.arias_quarter(np.asarray(gm.accel), gm.dt)
    for kind, delta_a in [(None, 0.0)] + list(faults):
        for seed in range(seeds):
            noise_seed = ev._noise_seed(0, r, seed, 0, 0)
            for rate in rates:
                yield label, gm, t0, kind, delta_a, seed, noise_seed, rate


def _row(label, t0, kind, delta_a, seed, noise_seed, rate, t, scored):
    row = {
        "record": label,
        "kind": "healthy" if kind is None else kind,
        "delta_a": delta_a,
        "onset": t0,
        "seed": seed,
        "noise": 0,
        "noise_seed": noise_seed,
        "rate": rate,
        "mismatch": 0,
        "seconds": float(t[-1] - t[0]),
    }
    row.update(scored)
    return row


def _tail_median(t, estimate, t0):
    """The evaluation's size window (2 s after the onset to the end of the fault)."""
    tail = (t > t0 + 2.0) & (t < t0 + DURATION)
    return float(np.median(estimate[tail])) if tail.any() else math.nan


def run_record(records, r, seeds, rates, record_seconds, faults=FAULTS):
    """Rows per detector (dicts with ev.COLUMNS, and ``reading``: a peer's median
    ``dA_hat`` over the size window) for every scenario of record ``r``."""
    rows = {name: [] for name in DETECTORS}
    sim, simulated = None, None
    for label, gm, t0, kind, delta_a, seed, noise_seed, rate in _scenarios(
        records, r, seeds, rates, record_seconds, faults
    ):
        if simulated != (kind, delta_a):
            fault = None
            if kind is not None:
                fault = getattr(mf.Fault, kind)(delta_a=delta_a, start=t0, end=t0 + DURATION)
            sim = mf.simulate(gm, fault=fault, dt=1.0 / ev.SIMULATION_RATE)
            simulated = (kind, delta_a)
        sensors = mf.SensorNoise(seed=noise_seed, **ev.DEFAULT_NOISE)
        t, x, v, phi = sensors.measure(sim, every=ev.SIMULATION_RATE // rate)
        dt = float(t[1] - t[0])
        score = (t0, DURATION, kind, delta_a, 3.0, 0.5, ev._DEFAULT_WARMUP)
        results = {
            "mrfault": (mf.detect(t, x, v, phi), None),
            "mrfault glr": (mf.detect(t, x, v, phi, stage="glr"), None),
        }
        est4 = PlantUKF(dt=dt, noise=ev.DEFAULT_NOISE).run(
            t, x, v, phi, np.asarray(gm.accel), gm.dt
        )
        results["ukf4"] = (decide(t, est4, v), est4)
        est2 = BoucWenUKF(dt=dt, noise=ev.DEFAULT_NOISE).run(t, x, v, phi)
        results["ukf2"] = (decide(t, est2, v), est2)
        for name, (res, estimate) in results.items():
            row = _row(label, t0, kind, delta_a, seed, noise_seed, rate, t, ev._score(res, *score))
            if name.startswith("mrfault"):
                # As mf.evaluate counts it: a streaming Monitor returns a sample's decision
                # its lag later. The peers are causal filters: no lag.
                row["delay"] += ev._DEFAULT_LAG / rate
            row["reading"] = math.nan if estimate is None else _tail_median(t, estimate, t0)
            rows[name].append(row)
    return rows


def run_grid(args):
    """Every record's rows, one process per record with ``--workers`` > 1."""
    jobs = [
        (args.records, r, args.seeds, args.rates, args.record_seconds, args.faults)
        for r in range(len(args.records))
    ]
    rows = {name: [] for name in DETECTORS}
    started = time.perf_counter()
    if args.workers > 1:
        with ProcessPoolExecutor(max_workers=args.workers) as pool:
            parts = [pool.submit(run_record, *job) for job in jobs]
            done = [part.result() for part in parts]
    else:
        done = [run_record(*job) for job in jobs]
    for part in done:
        for name in DETECTORS:
            rows[name] += part[name]
    print(f"grid: {time.perf_counter() - started:.0f} s wall", file=sys.stderr)
    return rows


def check_against_evaluate(args, frame) -> None:
    """mf.evaluate on the same subset must give this script's mrfault rows."""
    reference = mf.evaluate(
        list(args.records),
        faults=args.faults,
        seeds=args.seeds,
        rates=tuple(args.rates),
        record_seconds=args.record_seconds,
    )
    columns = [
        "record",
        "kind",
        "delta_a",
        "seed",
        "noise_seed",
        "rate",
        "detected",
        "delay",
        "false_alarm_events",
        "false_alarm_samples",
        "delta_a_error",
    ]
    mine = frame[columns].sort_values(columns[:6]).reset_index(drop=True)
    theirs = reference[columns].sort_values(columns[:6]).reset_index(drop=True)
    if not mine.equals(theirs):
        raise SystemExit(
            "this script's mrfault rows differ from mf.evaluate's: the "
            "scenario definitions have drifted; fix _scenarios"
        )


def cpu_per_sample(args):
    """Median CPU seconds per sample of each detector (module docstring)."""
    gm = mf.records.load(RECORDS[0])
    sim = mf.simulate(gm, dt=1.0 / ev.SIMULATION_RATE)
    t, x, v, phi = mf.SensorNoise(seed=0, **ev.DEFAULT_NOISE).measure(sim)
    dt = float(t[1] - t[0])
    first = int(np.argmax(np.abs(np.asarray(sim.v)))) - PEER_TIMING_SAMPLES // 2
    part = slice(first, first + PEER_TIMING_SAMPLES)
    accel = np.asarray(gm.accel)
    shift = float(t[part][0])
    # The peers start at the slice's first sample: their own clock starts at 0 there.
    tp = t[part] - shift
    rec_shift = int(round(shift / gm.dt))

    def ukf4():
        PlantUKF(dt=dt, noise=ev.DEFAULT_NOISE).run(
            tp, x[part], v[part], phi[part], accel[rec_shift:], gm.dt
        )
        return PEER_TIMING_SAMPLES

    def ukf2():
        BoucWenUKF(dt=dt, noise=ev.DEFAULT_NOISE).run(tp, x[part], v[part], phi[part])
        return PEER_TIMING_SAMPLES

    def detect():
        mf.detect(t, x, v, phi)
        return len(t)

    def monitor():
        mf.Monitor(dt=dt).update_many(x, v, phi)
        return len(t)

    jobs = {
        "mrfault detect": detect,
        "mrfault Monitor.update_many": monitor,
        "ukf4": ukf4,
        "ukf2": ukf2,
    }
    times: dict = {name: [] for name in jobs}
    for _ in range(args.repeats):
        for name, job in jobs.items():
            start = time.process_time()
            samples = job()
            times[name].append((time.process_time() - start) / samples)
    return {name: statistics.median(values) for name, values in times.items()}


def _fmt(value, digits=2, signed=False):
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "-"
    return f"{value:+.{digits}f}" if signed else f"{value:.{digits}f}"


def print_table(summaries, cpu, args) -> None:
    names = " / ".join(DETECTORS)
    print(
        f"Cells: {names}. Noise 0.1 mm, 1 mm/s, 1 kN; {args.seeds} seed(s); records "
        f"{', '.join(args.records)} (first {args.record_seconds:g} s).\n"
    )
    for rate in args.rates:
        print(f"### {rate} Hz\n")
        print(
            "| case | detected | within 0.5 s | median delay [s] | kind right (first alarm "
            "sample / its event) | median dA error |"
        )
        print("|---|---|---|---|---|---|")
        for kind, delta_a in args.faults:
            cells = {k: [] for k in ("p", "w", "d", "k", "e")}
            events_right = []
            for name in DETECTORS:
                table = summaries[name].detection
                row = table[
                    (table["rate"] == rate)
                    & (table["kind"] == kind)
                    & (table["delta_a"] == delta_a)
                ].iloc[0]
                cells["p"].append(_fmt(row["detection_probability"]))
                cells["w"].append(_fmt(row["within_0_5_s"]))
                cells["d"].append(_fmt(row["median_delay"]))
                cells["k"].append(_fmt(row["kind_right"]))
                events_right.append(_fmt(row["event_kind_right"]))
                cells["e"].append(_fmt(row["median_size_error"], 4, signed=True))
            # The GLR's first alarm sample says FAULT (kind not yet named): its event's
            # kind is the one it names.
            cells["k"] = [f"{a} ({b})" for a, b in zip(cells["k"], events_right)]
            print(
                f"| {kind} {delta_a:+.2f} | "
                + " | ".join(" / ".join(c) for c in cells.values())
                + " |"
            )
        events = []
        before = []
        runs = 0
        for name in DETECTORS:
            table = summaries[name].false_alarms
            row = table[table["rate"] == rate].iloc[0]
            events.append(str(int(row["false_alarm_events"])))
            before.append(str(int(row["pre_onset_events"])))
            runs = int(row["healthy_runs"])
        print(
            f"\nFalse alarm events in {runs} healthy runs: {' / '.join(events)}; "
            f"before the onset of the fault runs: {' / '.join(before)}.\n"
        )
    base = cpu["mrfault detect"]
    monitor = cpu["mrfault Monitor.update_many"]
    print(
        "| CPU per sample (median of "
        f"{args.repeats}) | µs | / mrfault detect | / Monitor.update_many |"
    )
    print("|---|---|---|---|")
    for name, seconds in cpu.items():
        print(
            f"| {name} | {seconds * 1e6:.3f} | {seconds / base:.0f}x | {seconds / monitor:.0f}x |"
        )
    print(f"\nLoad average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores (shared).")


def print_readings(frames, args) -> None:
    """What the peers make of a damping fault: their median dA_hat (a stiffness reading)."""
    for rate in args.rates:
        parts = []
        for name in PEERS:
            frame = frames[name]
            for delta_a in sorted({d for k, d in args.faults if k == "damping"}):
                pick = (
                    (frame["rate"] == rate)
                    & (frame["kind"] == "damping")
                    & (frame["delta_a"] == delta_a)
                )
                parts.append(
                    f"{name} reads damping {delta_a:+.2f} as A "
                    f"{frame.loc[pick, 'reading'].median():+.3f}"
                )
        print(f"{rate} Hz: " + "; ".join(parts) + ".")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--quick", action="store_true", help="El Centro, 1 seed, 1 kHz, the first 10 s"
    )
    parser.add_argument("--seeds", type=int, default=2)
    parser.add_argument("--record-seconds", type=float, default=15.0)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument(
        "--workers", type=int, default=1, help="processes for the grid (one record each)"
    )
    parser.add_argument("--six", action="store_true",
                        help="the six records of mrfault evaluate instead of three")
    parser.add_argument("--rates", type=int, nargs="+", default=[1000, 200])
    parser.add_argument("--faults", nargs="+", default=None, metavar="KIND:DA",
                        help="a subset of the faults, e.g. stiffness:-0.05 damping:0.05")
    args = parser.parse_args(argv)
    args.records = tuple(EVALUATE_RECORDS) if args.six else RECORDS
    args.rates = tuple(args.rates)
    args.faults = (
        tuple((k, float(d)) for k, d in (f.split(":") for f in args.faults))
        if args.faults
        else FAULTS
    )
    if args.quick:
        args.records, args.seeds, args.rates = RECORDS[:1], 1, (1000,)
        args.record_seconds = 10.0
        args.repeats = 3
    started = time.perf_counter()
    rows = run_grid(args)
    pandas = ev._require_pandas()
    frames = {
        name: pandas.DataFrame(r, columns=list(ev.COLUMNS) + ["reading"])
        for name, r in rows.items()
    }
    check_against_evaluate(args, frames["mrfault"])
    summaries = {name: mf.evaluate_summary(frame) for name, frame in frames.items()}
    cpu = cpu_per_sample(args)
    print(
        f"{len(rows['mrfault'])} scenarios x {len(DETECTORS)} detectors in "
        f"{time.perf_counter() - started:.0f} s\n"
    )
    print_table(summaries, cpu, args)
    print_readings(frames, args)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
