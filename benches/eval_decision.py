"""The decision stages side by side on issue 21's protocol, printed (not a timed test; run
``python benches/eval_decision.py``; ``--quick`` for three records and one seed).

Protocol: the six horizontal PEER records of ``mrfault evaluate``; stiffness faults of
-0.02 to -0.2 and damping faults of +0.02 to +0.2 on a 10 s window from a quarter of the
record's Arias intensity; Gaussian sensor noise of 0.1 mm, 1 mm/s and 1 kN, seeds 1-3;
sampled at 1 kHz and 200 Hz (every 5th sample of a 1 kHz simulation). Healthy runs: the
six records and the vertical components (``--healthy-seeds`` seeds each, so that every
rate sees at least 2 h of noisy shaking, start-up included).

The protocol's two repetitions (``benches/mrbench/protocols.py``):
- ``--records stochastic --count 6``: six synthetic records of ``mf.records.stochastic``
  instead of the PEER records (healthy runs on the same six; no vertical components), e.g.
  ``--healthy-seeds 42`` for 2.1 h per rate;
- ``--isolator yielding``: the lead-rubber bearing ``mf.bearings.lead_rubber_bearing()``
  (yield displacement 1.5 cm, post-yield period 2.5 s, ``Qd/W`` 0.11) as plant and, exact,
  as the detector's model.

Per run, from ``mf.detect`` with ``stage=``:
- delay: from the onset to when a streaming Monitor returns the first alarm (any fault
  verdict, ``FAULT`` included) raised within 3 s of the onset: its first sample's time plus
  the monitor's lag (``lag * dt``);
- kind delay: the same to the first sample naming the fault's kind;
- kind right: the first named kind (stiffness or damping) after the onset is the fault's;
  revised: the named kind changes while that alarm is raised;
- within 0.5 s: the first alarm's delay is at most 0.5 s;
- false alarms: events raised before the onset, and every event of a healthy run;
- noise: seeded per record and seed (``noise_stream``), so no two records share it;
- size error: median estimate of the fault's kind over the onset + 2 s to + 10 s, minus dA.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
import zlib

import mrfault as mf
import numpy as np
from mrfault.evaluation import arias_quarter

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mrbench import protocols  # noqa: E402

VERTICAL = ["el_centro_1940_up", "loma_prieta_1989_corralitos_up",
            "san_fernando_1971_pacoima_dam_up"]
SIZES = {"stiffness": (-0.02, -0.03, -0.05, -0.1, -0.2),
         "damping": (0.02, 0.03, 0.05, 0.1, 0.2)}
NOISE = (1e-4, 1e-3, 1e3)
FAULT_SECONDS = 10.0
WINDOW_AFTER_ONSET = 3.0
PROMPT = 0.5
KINDS = {"stiffness": int(mf.Verdict.STIFFNESS), "damping": int(mf.Verdict.DAMPING)}
NAMED = (int(mf.Verdict.STIFFNESS), int(mf.Verdict.DAMPING))


def noise_stream(seed, record):
    """The sensor noise's generator of one record and seed: independent across records.
    Seeded by the seed alone, every record of a seed drew the same Gaussian stream, and
    the same stretch of load-cell noise sat at sample ``k`` of every record whose
    ``2 len + k`` agreed; over 0.1 s ``x`` and ``v`` are nearly polynomial in time, so the
    GLR's statistic there hardly depends on the record, and one stretch of noise raised
    a false alarm on five healthy records at once (docs/decision-stages.md, "The tail")."""
    return np.random.default_rng([seed, zlib.crc32(record.encode())])


def measured(sim, every, seed, record):
    t, x, v, phi = (np.asarray(a)[::every] for a in (sim.t, sim.x, sim.v, sim.phi))
    rng = noise_stream(seed, record)
    return (t, x + NOISE[0] * rng.standard_normal(len(t)),
            v + NOISE[1] * rng.standard_normal(len(t)),
            phi + NOISE[2] * rng.standard_normal(len(t)))


def score(res, t0, kind, delta_a, lag):
    t = np.asarray(res.t)
    verdict = np.asarray(res.verdict)
    dt = t[1] - t[0]
    late = lag * dt
    out = {"false": sum(1 for e in res.events if kind is None or e.raised < t0)}
    if kind is None:
        return out
    after = (t >= t0) & (t <= t0 + WINDOW_AFTER_ONSET)
    alarmed = after & (verdict >= 1)
    out.update(delay=np.nan, kind_delay=np.nan, kind_right=False, revised=False)
    if not alarmed.any():
        return out
    i = int(np.argmax(alarmed))
    out["delay"] = t[i] - t0 + late
    # The alarm's run: from i while the verdict is a fault.
    stop = np.argmax(verdict[i:] < 1) if (verdict[i:] < 1).any() else len(t) - i
    run = verdict[i:i + stop]
    named = run[np.isin(run, NAMED)]
    if len(named):
        out["kind_right"] = bool(named[0] == KINDS[kind])
        out["revised"] = bool((named != named[0]).any())
    right = after & (verdict == KINDS[kind])
    if right.any():
        out["kind_delay"] = t[int(np.argmax(right))] - t0 + late
    tail = (t > t0 + 2.0) & (t < t0 + FAULT_SECONDS)
    estimate = np.asarray(res.stiffness if kind == "stiffness" else res.damping)[tail]
    out["error"] = float(np.nanmedian(estimate) - delta_a) if np.isfinite(estimate).any() \
        else np.nan
    return out


def run(stages, records, seeds, healthy_seeds, rates, params, vertical=VERTICAL):
    rows = []
    for name in records + [r for r in vertical if r not in records]:
        gm = protocols.load(name)
        t0 = arias_quarter(np.asarray(gm.accel), gm.dt)
        cases = [(None, 0.0)]
        if name in records:
            cases += [(k, d) for k, ds in SIZES.items() for d in ds]
        for kind, delta_a in cases:
            fault = None
            if kind is not None:
                fault = getattr(mf.Fault, kind)(delta_a=delta_a, start=t0,
                                                end=t0 + FAULT_SECONDS)
            sim = mf.simulate(gm, params=params, fault=fault, dt=1e-3)
            for every in rates:
                for seed in (seeds if kind is not None else healthy_seeds):
                    data = measured(sim, every, seed, name)
                    for label, options in stages.items():
                        res = mf.detect(*data, params=params, **options)
                        row = score(res, t0, kind, delta_a, options.get("lag", 20))
                        row.update(stage=label, record=name, kind=kind, delta_a=delta_a,
                                   rate=1000 // every, hours=(data[0][-1] - data[0][0]) / 3600)
                        rows.append(row)
    return rows


def table(rows, stages, rates):
    for rate in rates:
        rate = 1000 // rate
        print(f"## {rate} Hz\n")
        print("| stage | case | median delay [s] | within 0.5 s | median kind delay [s] "
              "| kind right | revised | median size error |")
        print("|---|---|---|---|---|---|---|---|")
        for label in stages:
            for kind, sizes in SIZES.items():
                for delta_a in sizes:
                    sel = [r for r in rows if r["stage"] == label and r["kind"] == kind
                           and r["delta_a"] == delta_a and r["rate"] == rate]
                    delays = np.array([r["delay"] for r in sel])
                    kdel = np.array([r["kind_delay"] for r in sel])
                    prompt = np.mean(np.nan_to_num(delays, nan=np.inf) <= PROMPT)
                    errors = [r["error"] for r in sel if "error" in r]
                    print(f"| {label} | {kind} {delta_a:+.2f} "
                          f"| {np.nanmedian(delays) if np.isfinite(delays).any() else np.nan:.3f} "
                          f"| {prompt:.2f} "
                          f"| {np.nanmedian(kdel) if np.isfinite(kdel).any() else np.nan:.3f} "
                          f"| {np.mean([r['kind_right'] for r in sel]):.2f} "
                          f"| {np.mean([r['revised'] for r in sel]):.2f} "
                          f"| {np.nanmedian(errors) if errors else np.nan:+.4f} |")
            healthy = [r for r in rows if r["stage"] == label and r["kind"] is None
                       and r["rate"] == rate]
            before = [r for r in rows if r["stage"] == label and r["kind"] is not None
                      and r["rate"] == rate]
            print(f"\n{label}: false alarm events in {len(healthy)} healthy runs "
                  f"({sum(r['hours'] for r in healthy):.2f} h): "
                  f"{sum(r['false'] for r in healthy)}; before onset in {len(before)} fault "
                  f"runs: {sum(r['false'] for r in before)}\n")


def summary(rows, stages, rates):
    """One line per stage and rate: the columns of docs/decision-stages.md's table."""
    print("| rate | stage | median delay, stiffness -0.05 / damping +0.05 [s] "
          "| median delay, |dA| >= 0.1, stiffness / damping [s] "
          "| median delay to the right kind, -0.05 / +0.05 [s] | kind right (first named) "
          "| revised | smallest |dA| within 0.5 s in >= 90 % | false alarms "
          "| median size error |")
    print("|---|---|---|---|---|---|---|---|---|---|")

    def med(values):
        values = np.asarray(values, dtype=float)
        return np.nanmedian(values) if np.isfinite(values).any() else np.nan

    for every in rates:
        rate = 1000 // every
        for label in stages:
            sel = [r for r in rows if r["stage"] == label and r["rate"] == rate]
            faulty = [r for r in sel if r["kind"] is not None]

            def case(kind, delta_a, key="delay", sel=faulty):
                return [r.get(key, np.nan) for r in sel
                        if r["kind"] == kind and r["delta_a"] == delta_a]

            big = {k: [med(case(k, d)) for d in ds if abs(d) >= 0.1] for k, ds in SIZES.items()}
            named = [r for r in faulty if np.isfinite(r["delay"])]
            right = sum(r["kind_right"] for r in named)
            revised = sum(r["revised"] for r in named)
            smallest = np.nan
            for size in sorted({abs(d) for ds in SIZES.values() for d in ds}, reverse=True):
                ok = all(
                    np.mean(np.nan_to_num(case(k, d), nan=np.inf) <= PROMPT) >= 0.9
                    for k, ds in SIZES.items() for d in ds if abs(d) == size
                )
                if not ok:
                    break
                smallest = size
            healthy = [r for r in sel if r["kind"] is None]
            false = sum(r["false"] for r in healthy)
            early = sum(r["false"] for r in faulty)
            hours = sum(r["hours"] for r in healthy)
            errors = [abs(med(case(k, d, "error"))) for k, ds in SIZES.items() for d in ds]
            print(f"| {rate} Hz | {label} "
                  f"| {med(case('stiffness', -0.05)):.3f} / {med(case('damping', 0.05)):.3f} "
                  f"| {min(big['stiffness']):.3f}-{max(big['stiffness']):.3f} / "
                  f"{min(big['damping']):.3f}-{max(big['damping']):.3f} "
                  f"| {med(case('stiffness', -0.05, 'kind_delay')):.3f} / "
                  f"{med(case('damping', 0.05, 'kind_delay')):.3f} "
                  f"| {100 * right / max(len(named), 1):.1f} % ({right}/{len(named)}) "
                  f"| {100 * revised / max(len(named), 1):.1f} % "
                  f"| {smallest:.2f} "
                  f"| {false} in {hours:.2f} h; {early} before the onsets "
                  f"| <= {np.nanmax(errors):.4f} |")
    print()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--healthy-seeds", type=int, default=30)
    parser.add_argument("--lag", type=int, default=20, help="the monitor's lag, both stages")
    parser.add_argument("--glr-lag", type=int, default=None,
                        help="another lag for a second GLR column (e.g. 3)")
    parser.add_argument("--records", choices=("peer", "stochastic"), default="peer")
    parser.add_argument("--count", type=int, default=6, help="stochastic records")
    parser.add_argument("--isolator", choices=("paper", "yielding"), default="paper")
    args = parser.parse_args()
    records = protocols.record_names(args.records, args.count)
    records = records[:3] if args.quick else records
    vertical = VERTICAL if args.records == "peer" else []
    params = protocols.isolator(args.isolator)
    seeds = (1,) if args.quick else (1, 2, 3)
    healthy_seeds = tuple(range(1, 1 + (2 if args.quick else args.healthy_seeds)))
    stages = {"sequential": {"stage": "sequential", "lag": args.lag},
              "glr": {"stage": "glr", "lag": args.lag}}
    if args.glr_lag is not None:
        stages[f"glr lag {args.glr_lag}"] = {"stage": "glr", "lag": args.glr_lag}
    rates = (1, 5)
    started = time.perf_counter()
    rows = run(stages, records, seeds, healthy_seeds, rates, params, vertical)
    print(f"records {args.records} ({len(records)}), isolator {args.isolator}: "
          f"{len(rows)} runs in {time.perf_counter() - started:.0f} s\n")
    summary(rows, stages, rates)
    table(rows, stages, rates)


if __name__ == "__main__":
    main()
