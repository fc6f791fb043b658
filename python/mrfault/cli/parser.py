"""The argument parser of ``mrfault``: the subcommands ``demo``, ``simulate``, ``identify``
and ``detect``.

The help strings quote the paper's parameters and gains as the library defines them
(``mrfault.IsolatorParams()``, ``mrfault.DetectorGains()``), not as numbers of their own.
"""

from __future__ import annotations

import argparse
from collections.abc import Iterable
from typing import Any

from ..io import TIME_RTOL
from .common import (
    DEFAULT_DT,
    DETECT_COLUMNS,
    EVENT_COLUMNS,
    FAULT_END,
    FAULT_START,
    PROG,
    SIMULATE_COLUMNS,
)

__all__ = ["DECISION_FLAGS", "GAIN_FLAGS", "IDENTIFY_FIXED", "PARAM_FLAGS", "build_parser"]

#: Isolator parameters: (name, extra flag names, unit, meaning); ``--NAME`` sets
#: ``IsolatorParams(NAME=...)``.
PARAM_FLAGS = (
    ("m", (), "kg", "mass of the isolated building"),
    ("c", (), "N s/m", "viscous damping"),
    ("kappa", (), "N/m", "isolator stiffness"),
    ("alpha0", (), "-", "ratio of post- to pre-yield stiffness"),
    ("D", (), "m", "yield displacement"),
    ("A", (), "-", "Bouc-Wen A"),
    ("beta0", (), "-", "Bouc-Wen beta0"),
    ("lam", ("--lambda",), "-", "Bouc-Wen lambda"),
    ("n", (), "-", "Bouc-Wen exponent"),
)

#: Detector gains: (name, unit, meaning); ``--NAME`` sets ``DetectorGains(NAME=...)``.
GAIN_FLAGS = (
    ("k1", "1/s", "observer gain on v - y_hat (Theorem 1)"),
    ("k2", "1/s", "observer gain of the force estimate (Theorem 1)"),
    ("K", "-", "residual gain (eq. 16)"),
)


#: Settings of the decision stage of ``mrfault detect``: (keyword of mrfault.detect, flag,
#: type, unit, meaning); the defaults are the library's (read from its signature).
DECISION_FLAGS = (
    ("lag", "--lag", int, "samples", "differentiator lag, how far dropouts are bridged"),
    ("memory", "--memory", float, "s", "fault-size least squares' forgetting time constant"),
    ("threshold", "--threshold", float, "-", "alarm threshold on |dA|, both kinds"),
    ("min_velocity", "--min-velocity", float, "m/s", "least rms velocity for any estimate"),
    ("smoothing", "--smoothing", float, "Hz", "low-pass cut-off of the regression"),
    ("warmup", "--warmup", float, "s", "determined estimates before the first verdict"),
    ("confirm", "--confirm", float, "s", "sequential test's ceiling (alarm/clear time)"),
)

#: Defaults that the signature of mrfault.detect leaves as None, as the help shows them.
DEFAULT_TEXT = {"threshold": "0.025"}

#: ``mrfault identify --fixed``'s default: the record chooses the free parameters (as
#: mrfault.identify does with ``fixed=None``).
IDENTIFY_FIXED = "auto"


def _mf() -> Any:
    import mrfault

    return mrfault


def _paper_values(defaults: Any, names: Iterable[str]) -> dict[str, str]:
    """``{name: "156000", ...}``: the library's default of each name, for the help."""
    return {name: format(getattr(defaults, name), "g") for name in names}


def _version() -> str:
    try:
        from importlib.metadata import PackageNotFoundError, version
    except ImportError:  # pragma: no cover - Python < 3.8
        return "unknown"
    try:
        return version("mrfault")
    except PackageNotFoundError:
        return "unknown"


def _add_param_flags(
    parser: argparse.ArgumentParser,
    title: str = "isolator parameters",
    description: str = "override the paper's values (Section 4); SI units",
) -> None:
    group = parser.add_argument_group(title, description)
    paper = _paper_values(_mf().IsolatorParams(), (name for name, *_ in PARAM_FLAGS))
    for name, extra, unit, meaning in PARAM_FLAGS:
        group.add_argument(
            f"--{name}",
            *extra,
            dest=f"param_{name}",
            type=float,
            metavar="X",
            help=f"{meaning} [{unit}] (paper: {paper[name]})",
        )


def _add_gain_flags(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("detector gains", "override the paper's design values")
    paper = _paper_values(_mf().DetectorGains(), (name for name, *_ in GAIN_FLAGS))
    for name, unit, meaning in GAIN_FLAGS:
        group.add_argument(
            f"--{name}",
            dest=f"gain_{name}",
            type=float,
            metavar="X",
            help=f"{meaning} [{unit}] (paper: {paper[name]})",
        )


def _add_decision_flags(parser: argparse.ArgumentParser) -> None:
    import inspect

    group = parser.add_argument_group(
        "decision stage", "fault sizes, verdicts and alarms (beyond the paper)"
    )
    defaults = inspect.signature(_mf().detect).parameters
    for name, flag, kind, unit, meaning in DECISION_FLAGS:
        default = defaults[name].default
        shown = DEFAULT_TEXT[name] if default is None else f"{default:g}"
        group.add_argument(
            flag,
            dest=f"decision_{name}",
            type=kind,
            metavar="N" if kind is int else "X",
            help=f"{meaning} [{unit}] (default: {shown})",
        )


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``mrfault`` (exposed for documentation and tests).

    Returns
    -------
    argparse.ArgumentParser
        The parser with its subcommands ``demo``, ``simulate``, ``identify``, ``detect``
        and ``evaluate``.
    """
    raw = argparse.RawDescriptionHelpFormatter
    parser = argparse.ArgumentParser(
        prog=PROG,
        description=(
            "Observer-based fault detection for MR dampers in base-isolated buildings\n"
            "(Vidal, Acho & Pozo, NOLCOS 2010)."
        ),
        epilog=(
            "examples:\n"
            "  mrfault demo --out figs\n"
            "  mrfault simulate el_centro_1940_180 --fault stiffness -o sim.csv\n"
            "  mrfault detect sim.csv -o residual.csv --plot residual.png\n"
            "  mrfault identify healthy.csv -o isolator.json\n"
            "  mrfault detect data.csv --params isolator.json -o out.csv --events alarms.csv\n"
            "  mrfault simulate RSN6_IMPVALL.I_I-ELC180-hor1.AT2 --duration 30 \\\n"
            "      | mrfault detect -\n\n"
            "Errors print one line 'mrfault: error: ...' and exit with status 2\n"
            "(set MRFAULT_DEBUG=1 for a traceback). Run 'mrfault COMMAND --help' for more."
        ),
        formatter_class=raw,
        allow_abbrev=False,
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {_version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", title="commands")

    # ---- demo
    demo = sub.add_parser(
        "demo",
        help="reproduce the paper's Figures 3 and 4 as PNGs and print a summary",
        description=(
            "Reproduce the paper's Figures 3 and 4 (Section 4): El Centro, the paper's\n"
            "parameters and gains, dt = 1e-3 s, and\n"
            "  Figure 3: stiffness fault dA = -0.2 on [10, 20) s;\n"
            "  Figure 4: damping fault dA = +0.2 on [10, 20) s. (The sign differs from\n"
            "    Figure 3 on purpose: a damping fault adds (1-alpha0) kappa dA v to the\n"
            "    restoring force, so dA < -0.008 cancels the viscous damping c and a\n"
            "    negative dA of 0.2 makes the plant diverge.)\n"
            "Writes figure3_stiffness_fault.png and figure4_damping_fault.png into DIR\n"
            "and prints, per figure, the residual's rms and max|r| before, during and\n"
            "after the fault window, and max|f - f_hat| / max|f|. With --noise the\n"
            "detector sees noisy measurements and the alarms are drawn too. Needs matplotlib\n"
            '(pip install "mrfault[plot]").'
        ),
        formatter_class=raw,
        allow_abbrev=False,
    )
    demo.add_argument(
        "--out",
        metavar="DIR",
        default="mrfault-demo",
        help="directory for the PNGs, created if missing (default: %(default)s)",
    )
    demo.add_argument(
        "--record",
        metavar="NAME",
        help="ground motion instead of El Centro (el_centro_1940_180): the name of a "
        "bundled record (mrfault.records.available(); needs mrfault[records]) or an "
        ".AT2/.csv file",
    )
    demo.add_argument(
        "--duration",
        metavar="T",
        type=float,
        help="simulate only the first T seconds [s] (default: whole record)",
    )
    demo.add_argument(
        "--noise",
        action="store_true",
        help="measure with realistic sensors (white noise of 0.1 mm, 1 mm/s, 1 kN rms, "
        "seed 0) and write the decision stage's figures alarms_<kind>_fault.png too",
    )
    demo.add_argument(
        "--control",
        choices=("passive-off", "passive-on", "semiactive", "clipped"),
        help="put the semi-active MR damper (mrfault.MRDamper()) in the isolator under "
        "this control law; the figures get the law's name as a prefix, and a third one "
        "shows a coil failure at the fault's onset",
    )
    demo.set_defaults(command_name="demo")

    # ---- simulate
    sim = sub.add_parser(
        "simulate",
        help="simulate the isolated building under a record and a fault -> CSV",
        description=(
            "Simulate the passive base-isolated structure (eqs 1-8) under a ground motion,\n"
            "optionally with a fault dA on [START, END), and write the plant signals as CSV\n"
            "with the header\n"
            "  " + ",".join(f"{n} [{u}]" for n, u in SIMULATE_COLUMNS) + "\n"
            "(SI units, [-] = dimensionless, full float64 precision). The seismic force is\n"
            "f = -m a_g; a_g is interpolated linearly onto the integration grid."
        ),
        formatter_class=raw,
        allow_abbrev=False,
    )
    sim.add_argument(
        "record",
        metavar="RECORD",
        help="ground motion: a PEER NGA .AT2 file (units of g), a two-column time, "
        "acceleration .csv file (mrfault.records.read_csv), or the name of a bundled "
        "record, e.g. el_centro_1940_180 (the list: mrfault.records.available(); needs "
        'pip install "mrfault[records]")',
    )
    sim.add_argument(
        "--format",
        choices=("at2", "csv"),
        help="format of RECORD (default: from its suffix, .at2 or .csv)",
    )
    sim.add_argument(
        "--fault",
        choices=("stiffness", "damping", "none"),
        default="none",
        help="kind of fault: stiffness (A -> A + dA, eq. 7), damping (eq. 8) or "
        "none (default: %(default)s)",
    )
    sim.add_argument(
        "--delta-a",
        metavar="X",
        type=float,
        help="fault size dA [-] (default: -0.2 for stiffness, +0.2 for damping; "
        "a negative damping fault below about -0.008 removes the damping "
        "and may diverge)",
    )
    sim.add_argument(
        "--start", metavar="S", type=float, help=f"fault start [s] (default: {FAULT_START:g})"
    )
    sim.add_argument(
        "--end", metavar="E", type=float, help=f"fault end [s], exclusive (default: {FAULT_END:g})"
    )
    sim.add_argument(
        "--dt",
        metavar="DT",
        type=float,
        default=DEFAULT_DT,
        help="integration step [s] (default: %(default)g)",
    )
    sim.add_argument(
        "--duration", metavar="T", type=float, help="simulated time [s] (default: the whole record)"
    )
    sim.add_argument(
        "-o",
        "--output",
        metavar="OUT.csv",
        default="-",
        help="output CSV file (default: standard output)",
    )
    _add_param_flags(sim)
    sim.set_defaults(command_name="simulate")

    # ---- identify
    ident = sub.add_parser(
        "identify",
        help="calibrate the isolator on a healthy measurement CSV -> parameters JSON",
        description=(
            "Commissioning calibration (mrfault.identify): fit the Bouc-Wen parameters of\n"
            "eqs (2)-(3) to a record of the healthy isolator, by Levenberg-Marquardt on the\n"
            "force error, and write them as a JSON object {name: value} holding every\n"
            "parameter (IsolatorParams.to_json), for 'mrfault detect --params'.\n\n"
            "HEALTHY.csv: a header naming t and the columns of one sensor set, as\n"
            "mf.identify takes them (docs/sensors.md): t, x, v, phi (the paper's);\n"
            "t, x, phi (a laboratory: v derived from x); t, x, a_base, a_ground (a\n"
            "building; floors as a_floor_1, a_floor_2, ... with --masses); t, a_base,\n"
            "a_ground (accelerometers only). Units in the header are converted to SI\n"
            "(x [mm], phi [kN], a_base [g], ...); uniform time; at least 16 samples.\n"
            "Every set but the paper's goes through the detector's own front end. The design\n"
            "values are the starting point and the values of the fixed parameters: the\n"
            "paper's, or --initial FILE, then any parameter flag on top of them.\n\n"
            "Prints the fitted parameters with their standard errors, the rms force\n"
            "error (also relative to max|Phi|) and every warning of the fit (weak\n"
            "excitation, ill-conditioning, poorly determined parameters, no convergence)\n"
            "on standard output, or on standard error when the JSON goes to standard\n"
            "output.\n\n"
            "By default the record chooses what to fit (--fixed auto): kappa alone where\n"
            "max|w|/w0 < 0.25 (the hysteresis is barely excited), kappa, alpha0, beta0\n"
            "and lam up to 0.9, and n too where the isolator yields; the richest subset\n"
            "whose fit has no warning. A fit with warnings is unreliable: it exits with\n"
            "2, says why, and writes no parameters, unless --accept-unreliable."
        ),
        formatter_class=raw,
        allow_abbrev=False,
    )
    ident.add_argument(
        "measured",
        metavar="HEALTHY.csv",
        help="CSV with t and one sensor set's columns of the healthy isolator ('-' for "
        "standard input)",
    )
    ident.add_argument(
        "--masses",
        metavar="M0,M1,...",
        help="with floor columns a_floor_k: [base slab, storey 1, ...] masses [kg]",
    )
    ident.add_argument(
        "--fit-mass",
        action="store_true",
        help="with accelerations: fit the mass m, kappa held at its design value",
    )
    ident.add_argument(
        "-o",
        "--output",
        metavar="OUT.json",
        default="-",
        help="output JSON file of the identified parameters (default: standard output)",
    )
    ident.add_argument(
        "--initial",
        metavar="DESIGN.json",
        help="design values as a parameters JSON file (default: the paper's); missing "
        "names take the paper's values",
    )
    ident.add_argument(
        "--fixed",
        metavar="NAMES",
        default=IDENTIFY_FIXED,
        help="'auto' (the record chooses, see above), or comma-separated parameters kept "
        "at their design values; m and c must be among them, and two of D, A, beta0, lam, "
        "kappa/alpha0 (the Bouc-Wen scaling) (default: %(default)s)",
    )
    ident.add_argument(
        "--prior",
        metavar="X",
        type=float,
        default=0.2,
        help="relative width of the prior around the design values (default: %(default)g)",
    )
    ident.add_argument(
        "--no-prior",
        action="store_true",
        help="plain least squares, without the prior",
    )
    ident.add_argument(
        "--accept-unreliable",
        action="store_true",
        help="write the parameters and exit with 0 even if the fit has warnings",
    )
    ident.add_argument(
        "--strict",
        action="store_true",
        help="(the default now) an unreliable fit exits with status 2",
    )
    _add_param_flags(
        ident,
        "design values",
        "override the design values (starting point and fixed parameters); SI units",
    )
    ident.set_defaults(command_name="identify")

    # ---- detect
    det = sub.add_parser(
        "detect",
        help="run the fault detector on measured t, x, v, phi (CSV) -> residual CSV",
        description=(
            "Run the paper's detector offline (observer, healthy model, residual; eqs 9-16)\n"
            "on measurements and write, as CSV with the header (one line)\n"
            "  " + ",".join(f"{n} [{u}]" for n, u in DETECT_COLUMNS[:7]) + ",\n"
            "  " + ",".join(f"{n} [{u}]" for n, u in DETECT_COLUMNS[7:11]) + ",\n"
            "  " + ",".join(f"{n} [{u}]" for n, u in DETECT_COLUMNS[11:]) + "\n"
            "the residual r = K (d/dt w_hat - w_h'), the detector's estimates and the\n"
            "decision stage: the estimated stiffness and damping fault sizes dA (nan while\n"
            "undetermined), the verdict code (-1 undetermined, 0 healthy, 1 stiffness,\n"
            "2 damping; mrfault.Verdict), alarm (1 while the verdict names a fault) and\n"
            "valid (0 where the residual's window touched a dropout).\n\n"
            "Alarm events (onset to clearing) are listed on standard error, and with\n"
            "--events written as CSV with the header\n"
            "  " + ",".join(f"{n} [{u}]" if u else n for n, u in EVENT_COLUMNS) + "\n"
            "one row per event: kind (stiffness or damping), start and end [s] (end empty\n"
            "while the alarm is open at the end of the record), the estimated dA and its\n"
            "95 % interval.\n\n"
            "The model: the paper's parameters, or --params FILE (a JSON object holding\n"
            "every parameter, as 'mrfault identify' writes), then any parameter flag on\n"
            "top; the gains likewise (--gains FILE, then gain flags).\n\n"
            "MEASURED.csv: comma-separated, with a header row naming the columns t [s],\n"
            "x [m], v [m/s] and phi [N] (restoring force), in any order, among others; a\n"
            "header cell is matched by its leading name; a unit in brackets is converted\n"
            "to SI: t [s|ms], x [m|cm|mm], v [m/s|cm/s|mm/s], phi [N|kN] (no unit: SI;\n"
            "another unit is refused). Lines starting with '#' are skipped; the time must\n"
            f"be uniform to {TIME_RTOL:g} of the step (mrfault.io). The CSV written by\n"
            "'mrfault simulate' is accepted as is\n"
            "(only t, x, v, phi are used; a delta_a column, if present, is shaded in the\n"
            "plot). '-' reads standard input."
        ),
        formatter_class=raw,
        allow_abbrev=False,
    )
    det.add_argument(
        "measured",
        metavar="MEASURED.csv",
        help="CSV with columns t, x, v, phi ('-' for standard input)",
    )
    det.add_argument(
        "-o",
        "--output",
        metavar="OUT.csv",
        default="-",
        help="output CSV file (default: standard output)",
    )
    det.add_argument(
        "--events",
        metavar="EVENTS.csv",
        help="also write the alarm events as CSV ('-' for standard output, if -o is a file)",
    )
    det.add_argument(
        "--plot",
        metavar="PNG",
        help='also save a figure of r, w_hat and w_h (needs "mrfault[plot]")',
    )
    det.add_argument(
        "--params",
        metavar="ISOLATOR.json",
        help="isolator parameters from a JSON file holding all of them, as written by "
        "'mrfault identify' (default: the paper's)",
    )
    det.add_argument(
        "--gains",
        metavar="GAINS.json",
        help="detector gains from a JSON file holding k1, k2 and K "
        "(DetectorGains.to_json; default: the paper's)",
    )
    _add_param_flags(det, description="override the paper's values or those of --params; SI units")
    _add_gain_flags(det)
    _add_decision_flags(det)
    det.set_defaults(command_name="detect")

    # ---- evaluate
    ev = sub.add_parser(
        "evaluate",
        help="run a grid of simulated faults and healthy runs; write a report",
        description=(
            "Run mrfault.evaluate on the bundled PEER records (needs mrfault[records] and\n"
            "mrfault[evaluate]): stiffness faults -0.02 to -0.2 and damping faults +0.02 to\n"
            "+0.2 for 10 s from a quarter of the Arias intensity, healthy runs, sensor noise\n"
            "of 0.1 mm, 1 mm/s, 1 kN (3 seeds), 1 kHz, on every bundled record of at least\n"
            "0.1 g. --quick: 3 records, 1 seed, 3 sizes per kind. Then the operating\n"
            "characteristic: healthy runs and the two smallest sizes per kind at each of\n"
            "--roc-thresholds. Writes DIR/report.md (the summary tables), DIR/scenarios.csv\n"
            "(one row per scenario), DIR/roc.csv and, with matplotlib, DIR/detection_curve.png,\n"
            "DIR/delay_curve.png and DIR/roc.png."
        ),
        formatter_class=raw,
        allow_abbrev=False,
    )
    ev.add_argument("--quick", action="store_true", help="the small grid (seconds)")
    ev.add_argument(
        "--out",
        metavar="DIR",
        default="mrfault-evaluate",
        help="directory for the report, created if missing (default: %(default)s)",
    )
    ev.add_argument(
        "--records",
        metavar="NAME",
        nargs="+",
        help="bundled record names or .AT2/.csv files instead of the default set",
    )
    ev.add_argument(
        "--min-pga",
        metavar="G",
        type=float,
        help="without --records or --quick: every bundled record with a peak ground "
        "acceleration of at least G [g] (default: 0.1)",
    )
    ev.add_argument(
        "--roc-thresholds",
        metavar="H",
        type=float,
        nargs="+",
        help="thresholds on |dA| of the operating characteristic (default: 0.002 0.005 "
        "0.01 0.015 0.05, and the grid's own)",
    )
    ev.add_argument(
        "--no-roc",
        action="store_true",
        help="skip the operating characteristic (the grid re-run at each threshold)",
    )
    ev.add_argument(
        "--processes",
        metavar="N",
        type=int,
        default=1,
        help="worker processes (a ProcessPoolExecutor; default: %(default)s, in this process)",
    )
    ev.add_argument(
        "--stage",
        choices=("sequential", "glr"),
        default=None,
        help="the decision stage measured (default: mrfault.detect's, sequential); with "
        "glr the operating characteristic sweeps its false_alarm_interval [s] (--roc-"
        "thresholds then lists intervals; default: 10 100 1000 1e5 and the grid's own)",
    )
    _add_decision_flags(ev)
    ev.set_defaults(command_name="evaluate")

    _add_monitor(sub, raw)
    return parser


def _add_monitor(sub: Any, raw: Any) -> None:
    """The ``monitor`` subcommand: the always-on service (mrfault.service)."""
    mon = sub.add_parser(
        "monitor",
        help="run the always-on monitor service: samples in, alarms, SQLite, dashboard",
        description=(
            "Run the fault monitor as a service. Reads samples one line each, from stdin\n"
            "by default: a header line naming the channels (t,x,v,phi or seq,x,v,phi),\n"
            "then values; --input names a TCP stream or an MQTT topic instead. Alarm\n"
            "events, a 10 Hz trend, heartbeats and the monitor's checkpoint go into the\n"
            "SQLite file --db. Restarted on the same --db it resumes from its checkpoint\n"
            "and skips samples whose t is not after the last one it holds, so replaying a\n"
            "stream from its start is safe. --http serves /healthz, /metrics, /api/events\n"
            "and a live dashboard at /. --config runs several monitors from a TOML file\n"
            "(docs/running-for-years.md)."
        ),
        formatter_class=raw,
        allow_abbrev=False,
    )
    mon.add_argument("--config", metavar="TOML", help="several monitors from a TOML file")
    mon.add_argument("--db", metavar="FILE", help="SQLite database (default: monitor.sqlite)")
    mon.add_argument("--name", default="default", help="the monitor's name (default: %(default)s)")
    mon.add_argument(
        "--input",
        metavar="SOURCE",
        default="-",
        help="'-' (stdin, default), tcp://HOST:PORT or mqtt://HOST[:PORT]/TOPIC",
    )
    mon.add_argument(
        "--dt", type=float, default=DEFAULT_DT, help="sampling step [s] (default: %(default)s)"
    )
    mon.add_argument(
        "--lag", type=int, default=20, help="detector lag [samples] (default: %(default)s)"
    )
    mon.add_argument("--params", metavar="FILE", help="IsolatorParams JSON (mrfault identify)")
    mon.add_argument(
        "--channels",
        metavar="LIST",
        help="the sensor set, e.g. x,phi or x,a_base,a_ground (default: the header's)",
    )
    mon.add_argument(
        "--masses",
        metavar="KG,KG,...",
        type=lambda s: [float(m) for m in s.split(",")],
        help="base slab, storey 1, ... [kg], for a_floor1.. columns (building, accelerometers)",
    )
    mon.add_argument(
        "--thresholds",
        metavar="FILE",
        help='JSON {"stiffness": h, "damping": h} (mf.thresholds.calibrate), reloaded on change',
    )
    mon.add_argument(
        "--http", metavar="HOST:PORT", help="serve the dashboard and API (e.g. 127.0.0.1:8050)"
    )
    mon.add_argument("--token", help="token required by the HTTP side (needed off localhost)")
    mon.add_argument("--tls-cert", metavar="FILE", help="TLS certificate (PEM) for the HTTP side")
    mon.add_argument("--tls-key", metavar="FILE", help="TLS private key (PEM)")
    mon.add_argument(
        "--hook", metavar="CMD|URL", help="run CMD or POST to URL with each event change as JSON"
    )
    mon.add_argument(
        "--reports", metavar="DIR", help="post-earthquake reports (default: DB's folder/reports)"
    )
    mon.add_argument(
        "--checkpoint-every",
        type=float,
        default=5.0,
        metavar="S",
        help="seconds between checkpoints (default: %(default)s)",
    )
    mon.add_argument(
        "--quiet-after",
        type=float,
        default=5.0,
        metavar="S",
        help="seconds without data before 'no data' (default: %(default)s)",
    )
    mon.add_argument(
        "--max-gap",
        type=float,
        default=60.0,
        metavar="S",
        help="longest gap bridged with dropouts; a longer one is an outage and restarts "
        "the Monitor (default: %(default)s)",
    )
    mon.add_argument(
        "--trend-rate",
        type=float,
        default=10.0,
        metavar="HZ",
        help="rows per second of the trend (default: %(default)s)",
    )
    mon.add_argument(
        "--design-displacement",
        type=float,
        metavar="M",
        help="design displacement [m], for the report",
    )
    mon.add_argument("--moat-gap", type=float, metavar="M", help="moat gap [m], for the report")
    mon.add_argument("--log-level", default="INFO", choices=("DEBUG", "INFO", "WARNING", "ERROR"))
    mon.set_defaults(command_name="monitor")


def __dir__() -> list[str]:
    return sorted(__all__)
