"""The argument parser of ``mrfault``: the subcommands ``demo``, ``simulate``, ``detect``.

The help strings quote the paper's parameters and gains as the library defines them
(``mrfault.IsolatorParams()``, ``mrfault.DetectorGains()``), not as numbers of their own.
"""

from __future__ import annotations

import argparse
from collections.abc import Iterable
from typing import Any

from ..io import TIME_RTOL
from .common import DEFAULT_DT, DETECT_COLUMNS, FAULT_END, FAULT_START, PROG, SIMULATE_COLUMNS

__all__ = ["GAIN_FLAGS", "PARAM_FLAGS", "build_parser"]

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


def _add_param_flags(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group(
        "isolator parameters", "override the paper's values (Section 4); SI units"
    )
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


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``mrfault`` (exposed for documentation and tests)."""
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
            "after the fault window, and max|f - f_hat| / max|f|. Needs matplotlib\n"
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

    # ---- detect
    det = sub.add_parser(
        "detect",
        help="run the fault detector on measured t, x, v, phi (CSV) -> residual CSV",
        description=(
            "Run the paper's detector offline (observer, healthy model, residual; eqs 9-16)\n"
            "on measurements and write, as CSV with the header (one line)\n"
            "  " + ",".join(f"{n} [{u}]" for n, u in DETECT_COLUMNS[:7]) + ",\n"
            "  " + ",".join(f"{n} [{u}]" for n, u in DETECT_COLUMNS[7:]) + "\n"
            "the residual r = K (d/dt w_hat - w_h') and the detector's estimates.\n\n"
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
        "--plot",
        metavar="PNG",
        help='also save a figure of r, w_hat and w_h (needs "mrfault[plot]")',
    )
    _add_param_flags(det)
    _add_gain_flags(det)
    det.set_defaults(command_name="detect")

    return parser


def __dir__() -> list[str]:
    return sorted(__all__)
