"""The subcommands of ``mrfault``: ``demo``, ``simulate``, ``identify``, ``detect``, ``evaluate``.

Each takes the parsed arguments and returns the exit code, or raises (``CliError`` or a
library error), which :func:`mrfault.cli.main` turns into one ``mrfault: error:`` line.
Files are read and written by :mod:`mrfault.io`.
"""

from __future__ import annotations

import argparse
import inspect as _inspect
import math as _math
import os as _os
import sys as _sys
from pathlib import Path as _Path
from types import SimpleNamespace as _SimpleNamespace
from typing import Any as _Any

from .common import (
    DEFAULT_DELTA_A,
    DEFAULT_DT,
    DEFAULT_THRESHOLD,
    DEMO_DPI,
    DEMO_FIGURES,
    DETECT_COLUMNS,
    ESTIMATE_SETTLE,
    EXIT_ERROR,
    EXIT_OK,
    FAULT_END,
    FAULT_START,
    SIMULATE_COLUMNS,
    CliError,
    note,
)
from .parser import DECISION_FLAGS, GAIN_FLAGS, PARAM_FLAGS
from .report import (
    FigureRow,
    estimate_summary,
    event_lines,
    identify_summary,
    print_demo_report,
    window_stats,
    write_events,
)

__all__ = [
    "COMMANDS",
    "demo",
    "demo_fault_window",
    "detect",
    "evaluate",
    "identify",
    "monitor",
    "simulate",
]

#: Least time the demo keeps after its fault window [s]: two of the estimator's memories,
#: so that the "after" row shows the residual falling back. A record too short for the
#: paper's window [10, 20) s plus this gets the window scaled to its duration.
DEMO_AFTER = ESTIMATE_SETTLE

#: Shortest duration the demo accepts [s]: the paper's window scaled to half its size
#: still leaves 3 s (three memories) of settled estimates in it.
DEMO_MIN_DURATION = 0.5 * (FAULT_END + DEMO_AFTER)


def _mf() -> _Any:
    import mrfault

    return mrfault


def _params(args: argparse.Namespace, base: _Any = None) -> _Any:
    """IsolatorParams from ``base`` (default: the library's, the paper's) and the flags
    given."""
    kwargs: dict[str, _Any] = {}
    for name, *_ in PARAM_FLAGS:
        value = getattr(args, f"param_{name}")
        if value is not None:
            # The Bouc-Wen exponent is integral in practice; pass an int when it is one so
            # the binding accepts it whether it takes an integer or a float.
            if name == "n" and float(value).is_integer():
                value = int(value)
            kwargs[name] = value
    if base is None:
        return _mf().IsolatorParams(**kwargs)
    return base.replace(**kwargs)


def _gains(args: argparse.Namespace, base: _Any = None) -> _Any:
    """DetectorGains from ``base`` (default: the library's, the paper's) and the flags
    given."""
    kwargs = {
        name: getattr(args, f"gain_{name}")
        for name, *_ in GAIN_FLAGS
        if getattr(args, f"gain_{name}") is not None
    }
    if base is None:
        return _mf().DetectorGains(**kwargs)
    return base.replace(**kwargs)


def _from_json(cls: _Any, path: str, flag: str, *, strict: bool) -> _Any:
    """``cls.from_json(path)``, a missing or unreadable file reported with its flag."""
    try:
        return cls.from_json(path, strict=strict)
    except OSError as exc:
        reason = exc.strerror or _one_line(exc)
        raise CliError(f"{flag}: cannot read {path!r}: {reason}") from None
    except ValueError as exc:  # json.JSONDecodeError; ParameterError names the file itself
        if isinstance(exc, _mf().MrFaultError):
            raise CliError(f"{flag}: {_one_line(exc)}") from None
        raise CliError(f"{flag}: {path}: not valid JSON ({_one_line(exc)})") from None


def _make_fault(kind: str, delta_a: float, start: float, end: float) -> _Any:
    fault = _mf().Fault
    if kind == "coil":
        return fault.coil(start=start, end=end)
    make = fault.stiffness if kind == "stiffness" else fault.damping
    return make(delta_a=delta_a, start=start, end=end)


def _load_record(spec: str, fmt: str | None = None) -> _Any:
    """A GroundMotion from a file (AT2/CSV) or a record name of ``mrfault.records``."""
    from mrfault import records

    path = _Path(spec)
    if fmt is None:
        fmt = {".at2": "at2", ".csv": "csv"}.get(path.suffix.lower())
    if path.is_file():
        if fmt is None:
            raise CliError(
                f"cannot tell the format of {spec!r} from its suffix; use --format at2|csv"
            )
        reader = records.read_at2 if fmt == "at2" else records.read_csv
        return reader(str(path))
    if path.exists():
        raise CliError(f"{spec!r} is not a file")
    if fmt is not None or "/" in spec or _os.sep in spec:
        raise CliError(f"cannot read record {spec!r}: no such file")
    try:
        names = [str(name) for name in records.available()]
    except ImportError as exc:  # the bundled records need the extra "records"
        raise CliError(
            f"{spec!r} is not a file, and no bundled record is installed: {exc}"
        ) from None
    try:  # records.load also knows the names of earlier versions
        return records.load(spec)
    except (LookupError, ValueError):
        pass
    known = ", ".join(names) if names else "none"
    raise CliError(f"{spec!r} is neither a file nor a known record (known records: {known})")


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__


def demo_fault_window(duration: float) -> tuple[float, float]:
    """The demo's fault window ``[start, end)`` [s] for a simulation of ``duration`` s.

    The paper's ``[10, 20)`` when the record lasts at least ``DEMO_AFTER`` beyond it;
    else that window scaled by ``duration / (20 + DEMO_AFTER)``, so that it keeps its
    place relative to the record (e.g. ``[9.09, 18.18)`` on a 20 s record). A duration
    shorter than ``DEMO_MIN_DURATION`` raises :class:`CliError`.
    """
    if duration >= FAULT_END + DEMO_AFTER:
        return FAULT_START, FAULT_END
    if not duration >= DEMO_MIN_DURATION:
        raise CliError(
            f"the demo needs at least {DEMO_MIN_DURATION:g} s of record (the paper's fault "
            f"window [{FAULT_START:g}, {FAULT_END:g}) s, scaled to fit), got {duration:g} s"
        )
    scale = duration / (FAULT_END + DEMO_AFTER)
    return round(FAULT_START * scale, 2), round(FAULT_END * scale, 2)


#: The demo's sensors with ``--noise`` (rms, SI): LVDT 0.1 mm, velocity 1 mm/s, load cell 1 kN.
DEMO_NOISE = {"x": 1e-4, "v": 1e-3, "phi": 1e3}


def demo(args: argparse.Namespace) -> int:
    """``mrfault demo``: the paper's Figures 3 and 4 as PNGs, and a summary table."""
    import numpy as np

    from mrfault import plot, records

    mf = _mf()
    gm = records.el_centro() if args.record is None else _load_record(args.record)
    plot.require_matplotlib()  # fail before the work if the extra is missing
    duration = gm.duration if args.duration is None else min(args.duration, gm.duration)
    start, end = demo_fault_window(duration)
    scaled = ""
    if (start, end) != (FAULT_START, FAULT_END):
        scaled = (
            f"(the record lasts {duration:g} s: the paper's window [{FAULT_START:g}, "
            f"{FAULT_END:g}) s is scaled to [{start:g}, {end:g}) s to fit in it)"
        )
    out = _Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    params = mf.IsolatorParams()
    gains = mf.DetectorGains()
    name = getattr(gm, "name", "") or "record"

    rows = []
    written = []
    # Realistic sensors (an LVDT, a velocity transducer, a load cell), when asked for.
    noise = mf.SensorNoise(**DEMO_NOISE, seed=0) if args.noise else None
    control = getattr(args, "control", None)
    damper = mf.MRDamper(params=params) if control else None
    figures = list(DEMO_FIGURES)
    if control:
        figures = [(f"{control}_{f}", label, kind) for f, label, kind in figures]
        figures.append((f"{control}_coil_fault.png", "Coil failure", "coil"))
    for filename, label, kind in figures:
        delta_a = DEFAULT_DELTA_A.get(kind, 0.0)
        fault = _make_fault(kind, delta_a, start, end)
        plant = {"damper": damper, "control": control} if control else {}
        sim = mf.simulate(
            gm, params=params, fault=fault, dt=DEFAULT_DT, duration=args.duration, **plant
        )
        x, v, phi = (sim.x, sim.v, sim.phi) if noise is None else noise.apply(sim)
        voltage = {"u": sim.voltage, "damper": damper} if control else {}
        res = mf.detect(sim.t, x, v, phi, params=params, gains=gains, **voltage)
        f = np.asarray(sim.f, dtype=float)
        if control:  # the observer estimates the excitation net of the damper's force
            f = f - np.asarray(sim.damper_force, dtype=float)
        f_max = float(np.max(np.abs(f)))
        f_err = float(np.max(np.abs(f - np.asarray(res.f_hat, dtype=float))))
        force_ratio = f_err / f_max if f_max > 0 else _math.nan
        rows.append(
            FigureRow(
                label,
                kind,
                delta_a,
                window_stats(res.t, res.residual, start, end),
                force_ratio,
                estimate_summary(mf, sim, res, start, end),
            )
        )
        title = (
            f"{label} (reproduced): {kind} fault dA = {delta_a:+g} on "
            f"[{start:g}, {end:g}) s, {name}"
        )
        if kind == "coil":
            title = f"{label} at {start:g} s, {name}"
        if control:
            title += f" - MR damper, {control} control"
        if noise is not None:
            title += " - noisy sensors"
        path = out / filename
        plot.save_figure(plot.paper_figure(sim, res, title=title), path, dpi=DEMO_DPI)
        written.append(path)
        if noise is not None:
            path = out / f"alarms_{kind}_fault.png"
            figure = plot.alarm_figure(res, sim=sim, title=title)
            plot.save_figure(figure, path, dpi=DEMO_DPI)
            written.append(path)

    if noise is not None:
        sensors = ", ".join(f"{k} {v:g}" for k, v in DEMO_NOISE.items())
        scaled = (scaled + "\n" if scaled else "") + f"sensor noise (rms, SI): {sensors}"
    print_demo_report(name, DEFAULT_DT, start, end, rows, note=scaled)
    print()
    for path in written:
        print(f"wrote {path}")
    return EXIT_OK


def simulate(args: argparse.Namespace) -> int:
    """``mrfault simulate``: the plant under a record and a fault, as CSV."""
    mf = _mf()
    from mrfault import io

    if args.fault == "none":
        given = [
            flag
            for flag, value in (
                ("--delta-a", args.delta_a),
                ("--start", args.start),
                ("--end", args.end),
            )
            if value is not None
        ]
        if given:
            raise CliError(f"{', '.join(given)} given without --fault stiffness|damping")
        fault = None
    else:
        delta_a = DEFAULT_DELTA_A[args.fault] if args.delta_a is None else args.delta_a
        start = FAULT_START if args.start is None else args.start
        end = FAULT_END if args.end is None else args.end
        fault = _make_fault(args.fault, delta_a, start, end)
    params = _params(args)
    gm = _load_record(args.record, args.format)
    try:
        sim = mf.simulate(gm, params=params, fault=fault, dt=args.dt, duration=args.duration)
    except mf.SimulationDiverged as exc:
        hint = ""
        if args.fault == "damping" and delta_a < 0:
            hint = (
                "; a negative damping fault cancels the viscous damping c "
                "(try a positive --delta-a)"
            )
        raise CliError(f"{_one_line(exc)}{hint}") from None
    rows = io.write_csv(args.output, SIMULATE_COLUMNS, sim)
    if args.output != "-":
        note(f"wrote {args.output} ({rows} rows)")
    return EXIT_OK


def _masses(text: str | None) -> list[float] | None:
    """``--masses 26e3,26e3,...`` -> the list, or a CliError naming the bad entry."""
    if text is None:
        return None
    try:
        return [float(item) for item in text.split(",") if item.strip()]
    except ValueError:
        raise CliError(f"--masses must be comma-separated numbers [kg], got {text!r}") from None


def identify(args: argparse.Namespace) -> int:
    """``mrfault identify``: calibrate the isolator on a healthy CSV, write its JSON."""
    import warnings

    mf = _mf()
    from mrfault import calibration

    base = None
    if args.initial is not None:
        base = _from_json(mf.IsolatorParams, args.initial, "--initial", strict=False)
    initial = _params(args, base)
    if args.fixed.strip().lower() == "auto":
        fixed = None
    else:
        fixed = tuple(name.strip() for name in args.fixed.split(",") if name.strip())
    prior = None if args.no_prior else args.prior
    with warnings.catch_warnings():
        # The fit's warnings are also in ident.warnings, which the summary prints.
        warnings.simplefilter("ignore", UserWarning)
        ident = calibration.calibrate_csv(
            args.measured, None, initial=initial, fixed=fixed, prior=prior,
            masses=_masses(args.masses), fit_mass=args.fit_mass,
        )
    label = "<stdin>" if args.measured == "-" else args.measured
    write = ident.reliable or args.accept_unreliable
    summary_out = _sys.stderr if args.output == "-" else _sys.stdout
    if write:
        if args.output == "-":
            print(ident.params.to_json())
        else:
            ident.params.to_json(args.output)
    print(identify_summary(ident, label, args.output if write else None), file=summary_out)
    if not write:
        note(
            f"error: the fit is unreliable ({len(ident.warnings)} warning(s), first: "
            f"{ident.warnings[0]}); no parameters written: a detector calibrated on it "
            "may miss or missize faults. Calibrate on a stronger record, fit fewer "
            "parameters (--fixed), or pass --accept-unreliable to write them anyway"
        )
        return EXIT_ERROR
    return EXIT_OK


def detect(args: argparse.Namespace) -> int:
    """``mrfault detect``: the detector on a measurement CSV, as CSV (events, a plot)."""
    mf = _mf()
    from mrfault import io

    if args.events == "-" and args.output == "-":
        raise CliError("--events - needs -o FILE: standard output already holds the signals")
    if args.plot:
        from mrfault import plot

        plot.require_matplotlib()  # fail before the work if the extra is missing
    base_params = base_gains = None
    if args.params is not None:
        # strict: a calibration file must say every parameter, none silently the paper's
        base_params = _from_json(mf.IsolatorParams, args.params, "--params", strict=True)
    if args.gains is not None:
        base_gains = _from_json(mf.DetectorGains, args.gains, "--gains", strict=True)
    params = _params(args, base_params)
    gains = _gains(args, base_gains)
    settings = {
        name: getattr(args, f"decision_{name}")
        for name, *_ in DECISION_FLAGS
        if getattr(args, f"decision_{name}") is not None
    }
    data = io.read_measurements(args.measured)
    res = mf.detect(
        data["t"], data["x"], data["v"], data["phi"], params=params, gains=gains, **settings
    )
    rows = io.write_csv(args.output, DETECT_COLUMNS, res)
    if args.output != "-":
        note(f"wrote {args.output} ({rows} rows)")
    events = list(res.events)
    for line in event_lines(events):
        note(line)
    if args.events is not None:
        count = write_events(args.events, events)
        if args.events != "-":
            note(f"wrote {args.events} ({count} events)")
    if args.plot:
        # The decision stage, as mf.plot.alarm_figure draws it: under sensor noise the
        # raw residual (eq 16) buries the fault, its smoothed form and the sizes do not.
        truth = None
        if "delta_a" in data:  # a simulated file: its true fault size, drawn and shaded
            truth = _SimpleNamespace(t=data["t"], delta_a=data["delta_a"])
        threshold = settings.get("threshold", DEFAULT_THRESHOLD)
        title = f"mrfault detect: {'<stdin>' if args.measured == '-' else args.measured}"
        figure = plot.alarm_figure(res, threshold=threshold, sim=truth, title=title)
        plot.save_figure(figure, args.plot)
        note(f"wrote {args.plot}")
    return EXIT_OK


#: The records of ``mrfault evaluate`` (benches/eval_noise.py uses them too); --quick: the
#: first 3.
EVALUATE_RECORDS = (
    "el_centro_1940_180",
    "el_centro_1940_270",
    "loma_prieta_1989_corralitos_000",
    "loma_prieta_1989_corralitos_090",
    "san_fernando_1971_pacoima_dam_164",
    "san_fernando_1971_pacoima_dam_254",
)

#: Fault sizes of the full grid and of --quick.
EVALUATE_SIZES = {"stiffness": (-0.02, -0.05, -0.1, -0.2), "damping": (0.02, 0.05, 0.1, 0.2)}
EVALUATE_QUICK_SIZES = {"stiffness": (-0.02, -0.05, -0.1), "damping": (0.02, 0.05, 0.1)}


#: The full grid's records, when none are named: every bundled record with a peak
#: ground acceleration of at least this [g] (the vertical components included: weak,
#: noisy shaking is where false alarms come from).
EVALUATE_MIN_PGA = 0.1

#: Thresholds of the operating characteristic (the ROC) besides the grid's own: from
#: where false alarms start at 1 kHz (about 0.002; lower still, both kinds' sizes pass
#: their thresholds together and the isolation rule holds the verdicts back) to twice
#: the default.
EVALUATE_ROC_THRESHOLDS = (0.002, 0.005, 0.01, 0.015, 0.05)

#: ``mrfault evaluate --stage glr``'s operating characteristic: the GLR's
#: false_alarm_interval [s] swept (eq G2 of docs/decision-stages.md), from where false
#: alarms show in an hour of shaking to well beyond it.
EVALUATE_ROC_INTERVALS = (10.0, 100.0, 1000.0, 1e5)



def _roc_faults(sizes: dict[str, tuple[float, ...]]) -> list[tuple[str, float]]:
    """The ROC's faults: the two smallest sizes of each kind, where the threshold matters."""
    return [(kind, d) for kind, values in sizes.items() for d in sorted(values, key=abs)[:2]]


def evaluate(args: argparse.Namespace) -> int:
    """``mrfault evaluate``: a scenario grid, its summary as markdown, the rows as CSV,
    the operating characteristic over thresholds, and figures."""
    import time

    from mrfault.evaluation import DEFAULT_NOISE

    from .evaluate_report import THRESHOLD_LABEL, labelled_summary, write_report

    mf = _mf()
    if args.processes < 1:
        raise CliError(f"--processes must be >= 1, got {args.processes}")
    if args.records:
        specs = list(args.records)
    elif args.quick:
        specs = list(EVALUATE_RECORDS[:3])
    else:
        specs = mf.records.select(EVALUATE_MIN_PGA if args.min_pga is None else args.min_pga)
        if not specs:
            raise CliError(f"no bundled record has a PGA of at least {args.min_pga} g")
    records = [
        spec if not _Path(spec).exists() and "/" not in spec else (spec, _load_record(spec))
        for spec in specs
    ]
    sizes = EVALUATE_QUICK_SIZES if args.quick else EVALUATE_SIZES
    faults = [(kind, d) for kind, values in sizes.items() for d in values]
    settings = {
        name: getattr(args, f"decision_{name}")
        for name, *_ in DECISION_FLAGS
        if getattr(args, f"decision_{name}") is not None
    }
    if args.stage is not None:
        settings["stage"] = args.stage
    glr = args.stage == "glr"
    # What the operating characteristic sweeps: the threshold on |dA|, or the GLR's
    # false-alarm interval (its default, mrfault.detect's).
    interval = _inspect.signature(mf.detect).parameters["false_alarm_interval"].default
    swept, swept_default, swept_grid = (
        ("false_alarm_interval", float(interval), EVALUATE_ROC_INTERVALS)
        if glr
        else ("threshold", DEFAULT_THRESHOLD, EVALUATE_ROC_THRESHOLDS)
    )
    roc_thresholds = (
        [] if args.no_roc else sorted(set(args.roc_thresholds or swept_grid))
    )
    if any(not (_math.isfinite(h) and h > 0) for h in roc_thresholds):
        raise CliError("--roc-thresholds must be finite and > 0")
    out = _Path(args.out)
    seeds = 1 if args.quick else 3
    roc_faults = _roc_faults(sizes)
    started = time.perf_counter()
    pool = None
    if args.processes > 1:
        from concurrent.futures import ProcessPoolExecutor

        pool = ProcessPoolExecutor(args.processes)

    # With workers, one chunk per record (its healthy run and every fault): the kernel
    # fills its eight lanes with the record's scenarios. Chunks of one simulation each
    # (evaluate's default) leave most lanes empty and ran slower on 2 processes than
    # the whole grid in this one.
    def chunk(fault_list: list[tuple[str, float]]) -> int:
        return len(fault_list) + 1

    try:
        frame = mf.evaluate(
            records, faults=faults, seeds=seeds, executor=pool, chunk_size=chunk(faults), **settings
        )
        grid_seconds = time.perf_counter() - started
        roc = None
        if roc_thresholds:
            own = settings.get(swept)
            options = {k: v for k, v in settings.items() if k != swept}
            frames = {}
            for h in roc_thresholds:
                if own is not None and h == own:
                    continue
                frames[h] = mf.evaluate(
                    records,
                    faults=roc_faults,
                    seeds=seeds,
                    executor=pool,
                    chunk_size=chunk(roc_faults),
                    **{swept: h},
                    **options,
                )
            # The grid itself is the ROC's point at its own threshold (the default if
            # none was given): its rows of the ROC's faults, no second run.
            own_h = own if own is not None else swept_default
            frames[own_h] = frame[_healthy_or(frame, roc_faults)]
            roc = mf.roc_table(frames)
    finally:
        if pool is not None:
            pool.shutdown()
    seconds = time.perf_counter() - started
    summary = mf.evaluate_summary(frame)
    out.mkdir(parents=True, exist_ok=True)  # only now: a bad option leaves no directory
    frame.to_csv(out / "scenarios.csv", index=False)
    note(f"wrote {out / 'scenarios.csv'} ({len(frame)} scenarios in {grid_seconds:.1f} s)")
    if roc is not None:
        roc.to_csv(out / "roc.csv", index=False)
        note(f"wrote {out / 'roc.csv'}")
    heading = "# mrfault evaluate" + (" --quick" if args.quick else "")
    grid = (
        f"{len(frame)} scenarios: {len(specs)} records ({', '.join(specs)}), "
        f"faults {', '.join(f'{k} {d:+g}' for k, d in faults)} for 10 s from a quarter "
        f"of the Arias intensity, healthy runs, sensor noise 0.1 mm, 1 mm/s, 1 kN rms, "
        f"{seeds} seed(s), 1 kHz; decision options {settings or 'the defaults'}; "
        f"{grid_seconds:.1f} s on {args.processes} process(es); with the operating "
        f"characteristic, {seconds:.1f} s in all."
    )
    swept_text = "s of false_alarm_interval (the GLR's)" if glr else "on |dA| (both kinds)"
    roc_grid = (
        f"The same records, seeds and noise, healthy runs and faults "
        f"{', '.join(f'{k} {d:+g}' for k, d in roc_faults)}, at thresholds "
        f"{', '.join(f'{h:g}' for h in sorted(roc['threshold'].unique()))} {swept_text}; "
        f"other decision options as above."
        if roc is not None
        else ""
    )
    noise = [DEFAULT_NOISE]  # the grid's one setting (evaluate's default)
    swept_label = "false_alarm_interval [s]" if glr else THRESHOLD_LABEL
    for path in write_report(out, heading, grid, frame, summary, roc, roc_grid, noise,
                             swept_label):
        note(f"wrote {path}")
    print(labelled_summary(summary, noise).to_markdown())
    return EXIT_OK


def _healthy_or(frame: _Any, faults: list[tuple[str, float]]) -> list[bool]:
    """Which rows of ``frame`` are healthy runs (delta_a 0) or one of ``faults``."""
    wanted = {("healthy", 0.0), *faults}
    return [(kind, d) in wanted for kind, d in zip(frame["kind"], frame["delta_a"])]


def monitor(args: argparse.Namespace) -> int:
    """``mrfault monitor``: the service (mrfault.service), configured from the arguments
    or a TOML file; the configuration is checked whole before anything is read."""
    import logging

    from ..service import ConfigError, MonitorConfig, ServiceConfig, load_toml, run_service

    logging.basicConfig(
        level=getattr(logging, args.log_level),
        format="%(asctime)s %(levelname)s %(name)s: %(message)s",
    )
    try:
        if args.config is not None:
            cfg = load_toml(args.config)
            if args.db is not None:
                cfg.db = args.db
            for key in ("http", "token", "tls_cert", "tls_key", "hook", "reports"):
                if getattr(args, key) is not None:
                    setattr(cfg, key, getattr(args, key))
        else:
            cfg = ServiceConfig(
                db=args.db or "monitor.sqlite",
                http=args.http,
                token=args.token,
                tls_cert=args.tls_cert,
                tls_key=args.tls_key,
                hook=args.hook,
                reports=args.reports,
                monitors=[
                    MonitorConfig(
                        name=args.name,
                        input=args.input,
                        dt=args.dt,
                        lag=args.lag,
                        params=args.params,
                        thresholds=args.thresholds,
                        channels=args.channels,
                        masses=args.masses,
                        checkpoint_every=args.checkpoint_every,
                        quiet_after=args.quiet_after,
                        max_gap=args.max_gap,
                        trend_rate=args.trend_rate,
                        design_displacement=args.design_displacement,
                        moat_gap=args.moat_gap,
                    )
                ],
            )
        return run_service(cfg)
    except ConfigError as exc:
        raise CliError(f"monitor: {exc}") from None


#: The function of each subcommand (the parser sets ``command_name``).
COMMANDS = {
    "demo": demo,
    "simulate": simulate,
    "identify": identify,
    "detect": detect,
    "evaluate": evaluate,
    "monitor": monitor,
}


def __dir__() -> list[str]:
    return sorted(__all__)
