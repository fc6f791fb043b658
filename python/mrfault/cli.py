"""The ``mrfault`` command line: ``demo``, ``simulate`` and ``detect``.

Entry point ``mrfault = "mrfault.cli:main"``; also runnable as ``python -m mrfault.cli``.

CSV files written here are comma-separated with one header row ``name [unit]`` and numbers
in Python's shortest round-trip form (``repr``), so reading them back gives the same float64
bits. Units are SI; ``[-]`` marks a dimensionless quantity. ``simulate`` writes

    t [s],x [m],v [m/s],w [-],phi [N],f [N],delta_a [-]

and ``detect`` writes

    t [s],residual [1/s],f_hat [N],y_hat [m/s],y_hat_dot [m/s^2],x_h [m],y_h [m/s],
    w_h [-],w_hat [-],w_hat_dot [1/s],w_h_dot [1/s]

(one line in the file). The residual ``r = K (d/dt w_hat - w_h')`` is in 1/s because ``w`` is
dimensionless and the paper's gain ``K`` is a pure number.

``detect`` reads any comma-separated file whose header names the columns ``t``, ``x``, ``v``
and ``phi`` (in any order, among others). A header cell is matched by its leading name, case
insensitively, so ``phi [N]`` or ``Phi (N)`` name ``phi``; units are not converted and must be
SI. Lines starting with ``#`` are skipped. The output of ``simulate`` is such a file.

Every failure (a missing or malformed file, a parameter the library rejects, a diverging
simulation, ...) prints one line ``mrfault: error: ...`` on stderr and returns exit code 2.
Set ``MRFAULT_DEBUG=1`` to get the Python traceback instead.
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import re
import sys
from collections.abc import Callable, Iterator, Sequence
from contextlib import nullcontext
from pathlib import Path
from typing import Any

PROG = "mrfault"

EXIT_OK = 0
EXIT_ERROR = 2

#: Columns written by ``mrfault simulate``: (attribute of Simulation, unit).
SIMULATE_COLUMNS: tuple[tuple[str, str], ...] = (
    ("t", "s"),
    ("x", "m"),
    ("v", "m/s"),
    ("w", "-"),
    ("phi", "N"),
    ("f", "N"),
    ("delta_a", "-"),
)

#: Columns written by ``mrfault detect``: (attribute of Detection, unit).
DETECT_COLUMNS: tuple[tuple[str, str], ...] = (
    ("t", "s"),
    ("residual", "1/s"),
    ("f_hat", "N"),
    ("y_hat", "m/s"),
    ("y_hat_dot", "m/s^2"),
    ("x_h", "m"),
    ("y_h", "m/s"),
    ("w_h", "-"),
    ("w_hat", "-"),
    ("w_hat_dot", "1/s"),
    ("w_h_dot", "1/s"),
)

#: Columns ``mrfault detect`` needs in its input.
MEASURED_COLUMNS: tuple[str, ...] = ("t", "x", "v", "phi")

#: The paper's fault window (Section 4, Figures 3 and 4) [s], used by the demo and as the
#: default of ``simulate --start/--end``.
FAULT_START = 10.0
FAULT_END = 20.0

#: Default fault size per kind. Stiffness: the paper's dA = -0.2. Damping: positive, because
#: a damping fault adds (1 - alpha0) kappa dA v to the restoring force, so with the paper's
#: numbers dA ~ -0.008 already cancels the viscous damping c and dA = -0.2 diverges.
DEFAULT_DELTA_A = {"stiffness": -0.2, "damping": 0.2}

#: Integration step of the demo and default of ``simulate --dt`` [s] (the paper's).
DEFAULT_DT = 1e-3

#: Resolution of the demo's PNGs [dots per inch].
DEMO_DPI = 120

DEMO_FIGURES = (
    # (file name, label, fault kind)
    ("figure3_stiffness_fault.png", "Figure 3", "stiffness"),
    ("figure4_damping_fault.png", "Figure 4", "damping"),
)

# Isolator parameters: (name, extra flag names, unit, paper value, meaning).
_PARAM_FLAGS = (
    ("m", (), "kg", "156e3", "mass of the isolated building"),
    ("c", (), "N s/m", "2e4", "viscous damping"),
    ("kappa", (), "N/m", "6e6", "isolator stiffness"),
    ("alpha0", (), "-", "0.6", "ratio of post- to pre-yield stiffness"),
    ("D", (), "m", "0.6", "yield displacement"),
    ("A", (), "-", "1", "Bouc-Wen A"),
    ("beta0", (), "-", "0.1", "Bouc-Wen beta0"),
    ("lam", ("--lambda",), "-", "0.5", "Bouc-Wen lambda"),
    ("n", (), "-", "3", "Bouc-Wen exponent"),
)

# Detector gains: (name, unit, paper value, meaning).
_GAIN_FLAGS = (
    ("k1", "1/s", "400", "observer gain on v - y_hat (Theorem 1)"),
    ("k2", "1/s", "400", "observer gain of the force estimate (Theorem 1)"),
    ("K", "-", "45", "residual gain (eq. 16)"),
)


class CliError(Exception):
    """A failure reported as one ``mrfault: error: ...`` line with exit code 2."""


# --------------------------------------------------------------------------- parser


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
    for name, extra, unit, paper, meaning in _PARAM_FLAGS:
        group.add_argument(
            f"--{name}",
            *extra,
            dest=f"param_{name}",
            type=float,
            metavar="X",
            help=f"{meaning} [{unit}] (paper: {paper})",
        )


def _add_gain_flags(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("detector gains", "override the paper's design values")
    for name, unit, paper, meaning in _GAIN_FLAGS:
        group.add_argument(
            f"--{name}",
            dest=f"gain_{name}",
            type=float,
            metavar="X",
            help=f"{meaning} [{unit}] (paper: {paper})",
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
            "  mrfault bench --quick\n"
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
    demo.set_defaults(func=_cmd_demo)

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
    sim.set_defaults(func=_cmd_simulate)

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
            "header cell is matched by its leading name, so units in brackets are allowed\n"
            "(they are not converted: use SI). Lines starting with '#' are skipped; the\n"
            "time must be uniform. The CSV written by 'mrfault simulate' is accepted as is\n"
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
    det.set_defaults(func=_cmd_detect)

    # ---- bench
    bench = sub.add_parser(
        "bench",
        help="time mrfault against NumPy/SciPy and numba baselines, print one table",
        description=(
            "Run the performance comparisons of mrfault.benchmarks.runner (needs the extra\n"
            "'bench': pip install \"mrfault[bench]\"). Options after 'bench' go to the\n"
            "runner: --quick, --repeats N, --scipy-repeats N, --scenarios N, --strict."
        ),
        formatter_class=raw,
        add_help=False,
    )
    bench.add_argument("runner_args", nargs=argparse.REMAINDER, help=argparse.SUPPRESS)
    bench.set_defaults(func=_cmd_bench)
    return parser


# --------------------------------------------------------------------------- helpers


def _numpy() -> Any:
    import numpy

    return numpy


def _params(args: argparse.Namespace) -> Any:
    """IsolatorParams from the paper's defaults and the flags given."""
    import mrfault as mf

    kwargs: dict[str, Any] = {}
    for name, *_ in _PARAM_FLAGS:
        value = getattr(args, f"param_{name}")
        if value is not None:
            # The Bouc-Wen exponent is integral in practice; pass an int when it is one so
            # the binding accepts it whether it takes an integer or a float.
            if name == "n" and float(value).is_integer():
                value = int(value)
            kwargs[name] = value
    return mf.IsolatorParams(**kwargs)


def _gains(args: argparse.Namespace) -> Any:
    """DetectorGains from the paper's defaults and the flags given."""
    import mrfault as mf

    kwargs = {
        name: getattr(args, f"gain_{name}")
        for name, *_ in _GAIN_FLAGS
        if getattr(args, f"gain_{name}") is not None
    }
    return mf.DetectorGains(**kwargs)


def _make_fault(kind: str, delta_a: float, start: float, end: float) -> Any:
    import mrfault as mf

    make = mf.Fault.stiffness if kind == "stiffness" else mf.Fault.damping
    return make(delta_a=delta_a, start=start, end=end)


def _load_record(spec: str, fmt: str | None = None) -> Any:
    """A GroundMotion from a file (AT2/CSV) or a record name of ``mrfault.records``."""
    from mrfault import records

    path = Path(spec)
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
    if fmt is not None or "/" in spec or os.sep in spec:
        raise CliError(f"cannot read record {spec!r}: no such file")
    try:
        names = [str(name) for name in records.available()]
    except ImportError as exc:  # the bundled records need the extra "records"
        raise CliError(
            f"{spec!r} is not a file, and no bundled record is installed: {exc}"
        ) from None
    if spec in names:
        return records.load(spec)
    try:  # records.load may know aliases (other spellings) of its names
        return records.load(spec)
    except (LookupError, ValueError):
        pass
    known = ", ".join(names) if names else "none"
    raise CliError(f"{spec!r} is neither a file nor a known record (known records: {known})")


def _leading_name(cell: str) -> str:
    """``'phi [N]'`` -> ``'phi'``; the name a header cell starts with, lower case."""
    match = re.match(r"\s*([A-Za-z_][A-Za-z0-9_]*)", cell)
    return match.group(1).lower() if match else cell.strip().lower()


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _rows(reader: Iterator[list[str]]) -> Iterator[list[str]]:
    """CSV rows without blank lines and ``#`` comments."""
    for row in reader:
        if not row or all(not cell.strip() for cell in row):
            continue
        if row[0].lstrip().startswith("#"):
            continue
        yield row


def _open_input(source: str) -> Any:
    """Context manager of the text stream ``source`` (``'-'``: stdin, left open)."""
    if source == "-":
        return nullcontext(sys.stdin)
    return open(source, newline="", encoding="utf-8-sig")  # a BOM from spreadsheets is dropped


def read_measured(source: str, optional: Sequence[str] = ("delta_a",)) -> dict[str, Any]:
    """Read the columns ``t, x, v, phi`` (and any of ``optional``) of a measurement CSV.

    ``source`` is a path or ``'-'`` for standard input. Returns a dict of float64 arrays keyed
    by column name. Raises :class:`CliError` naming the file (and line) on a malformed file,
    ``OSError`` when it cannot be opened.
    """
    np = _numpy()
    label = "<stdin>" if source == "-" else source
    try:
        with _open_input(source) as handle:
            reader = csv.reader(handle)
            index, n_fields = _parse_header(label, reader)
            values: dict[str, list[float]] = {name: [] for name in index}
            for row in _rows(reader):
                if len(row) != n_fields:
                    raise CliError(
                        f"{label}, line {reader.line_num}: {len(row)} fields, but "
                        f"the header has {n_fields}"
                    )
                for name, i in index.items():
                    try:
                        value = float(row[i])
                    except ValueError:
                        raise CliError(
                            f"{label}, line {reader.line_num}, column {name!r}: "
                            f"not a number: {row[i].strip()!r}"
                        ) from None
                    if not math.isfinite(value):
                        raise CliError(
                            f"{label}, line {reader.line_num}, column {name!r}: "
                            f"not a finite number: {row[i].strip()!r}"
                        )
                    values[name].append(value)
    except csv.Error as exc:
        raise CliError(f"{label}: not a valid CSV file ({exc})") from None
    except UnicodeDecodeError:
        raise CliError(f"{label}: not a text CSV file (not UTF-8)") from None
    if not values["t"]:
        raise CliError(f"{label}: no data rows after the header")
    return {name: np.asarray(col, dtype=float) for name, col in values.items()}


def _parse_header(
    label: str, reader: Any, optional: Sequence[str] = ("delta_a",)
) -> tuple[dict[str, int], int]:
    """Column index of each wanted name in the header row, and the number of fields."""
    try:
        header = next(_rows(reader))
    except StopIteration:
        raise CliError(
            f"{label}: empty file, expected a header row naming {', '.join(MEASURED_COLUMNS)}"
        ) from None
    if all(_is_number(cell) for cell in header):
        raise CliError(
            f"{label}, line {reader.line_num}: no header row; the first line must "
            f"name the columns {', '.join(MEASURED_COLUMNS)}"
        )
    wanted = tuple(MEASURED_COLUMNS) + tuple(optional)
    index: dict[str, int] = {}
    for i, cell in enumerate(header):
        name = _leading_name(cell)
        if name in wanted:
            if name in index:
                raise CliError(f"{label}: column {name!r} appears twice in the header")
            index[name] = i
    missing = [name for name in MEASURED_COLUMNS if name not in index]
    if missing:
        found = ", ".join(repr(c.strip()) for c in header)
        raise CliError(
            f"{label}: missing column(s) {', '.join(missing)}; the header must "
            f"name {', '.join(MEASURED_COLUMNS)} (found: {found})"
        )
    return index, len(header)


def write_csv(dest: str, columns: Sequence[tuple[str, str]], obj: Any) -> int:
    """Write ``obj``'s attributes ``columns`` as CSV to ``dest`` (``'-'``: stdout).

    The header is ``name [unit],...``; numbers use ``repr`` (shortest round-trip). Returns
    the number of data rows.
    """
    np = _numpy()
    header = ",".join(f"{name} [{unit}]" for name, unit in columns)
    table = np.column_stack(
        [np.asarray(getattr(obj, name), dtype=float) for name, _ in columns]
    ).tolist()
    lines = [header] + [",".join(map(repr, row)) for row in table]
    text = "\n".join(lines) + "\n"
    if dest == "-":
        sys.stdout.write(text)
        sys.stdout.flush()
    else:
        with open(dest, "w", encoding="utf-8", newline="") as fh:
            fh.write(text)
        _note(f"wrote {dest} ({len(table)} rows)")
    return len(table)


def _note(message: str) -> None:
    print(f"{PROG}: {message}", file=sys.stderr)


def _window_stats(t: Any, r: Any, start: float, end: float) -> list[tuple[str, str, float, float]]:
    """(name, interval, rms, max|r|) of ``r`` before, during and after ``[start, end)``.

    An empty window gives NaN.
    """
    np = _numpy()
    t = np.asarray(t, dtype=float)
    r = np.asarray(r, dtype=float)
    t_last = float(t[-1]) if t.size else 0.0
    masks = (
        ("before", f"[0, {start:g})", t < start),
        ("during", f"[{start:g}, {end:g})", (t >= start) & (t < end)),
        ("after", f"[{end:g}, {t_last:g}]", t >= end),
    )
    out = []
    for name, interval, mask in masks:
        seg = r[mask]
        if seg.size:
            out.append(
                (name, interval, float(np.sqrt(np.mean(seg**2))), float(np.max(np.abs(seg))))
            )
        else:
            out.append((name, interval, math.nan, math.nan))
    return out


def _fmt(x: float, spec: str = ".3e") -> str:
    return "-" if not math.isfinite(x) else format(x, spec)


# --------------------------------------------------------------------------- commands


def _cmd_demo(args: argparse.Namespace) -> int:
    import mrfault as mf
    from mrfault import plot, records

    gm = records.el_centro() if args.record is None else _load_record(args.record)
    plot.require_matplotlib()  # fail before the work if the extra is missing
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    params = mf.IsolatorParams()
    gains = mf.DetectorGains()
    name = getattr(gm, "name", "") or "record"
    np = _numpy()

    rows = []
    written = []
    estimates = []
    for filename, label, kind in DEMO_FIGURES:
        delta_a = DEFAULT_DELTA_A[kind]
        fault = _make_fault(kind, delta_a, FAULT_START, FAULT_END)
        sim = mf.simulate(gm, params=params, fault=fault, dt=DEFAULT_DT, duration=args.duration)
        res = mf.detect(sim.t, sim.x, sim.v, sim.phi, params=params, gains=gains)
        f = np.asarray(sim.f, dtype=float)
        f_max = float(np.max(np.abs(f)))
        f_err = float(np.max(np.abs(f - np.asarray(res.f_hat, dtype=float))))
        force_ratio = f_err / f_max if f_max > 0 else math.nan
        stats = _window_stats(res.t, res.residual, FAULT_START, FAULT_END)
        rows.append((f"{label}  {kind} {delta_a:+g}", stats, force_ratio))
        estimates.append((label, kind, delta_a, _estimate_summary(mf, sim, res)))

        title = (
            f"{label} (reproduced): {kind} fault dA = {delta_a:+g} on "
            f"[{FAULT_START:g}, {FAULT_END:g}) s, {name}"
        )
        path = out / filename
        plot.save_figure(plot.paper_figure(sim, res, title=title), path, dpi=DEMO_DPI)
        written.append(path)

    print(
        f"{PROG} demo: {name}, paper parameters and gains, dt = {DEFAULT_DT:g} s, "
        f"fault window [{FAULT_START:g}, {FAULT_END:g}) s"
    )
    print()
    head = (
        f"{'figure / fault':<24} {'window':<18} {'rms r [1/s]':>12} {'max|r| [1/s]':>13} "
        f"{'rms/before':>11}   max|f-f_hat|/max|f|"
    )
    print(head)
    print("-" * len(head))
    for label, stats, force_ratio in rows:
        rms_before = stats[0][2]
        for k, (window, interval, rms, rmax) in enumerate(stats):
            ratio = rms / rms_before if rms_before > 0 else math.nan
            line = (
                f"{label if k == 0 else '':<24} {window + ' ' + interval:<18} "
                f"{_fmt(rms):>12} {_fmt(rmax):>13} {_fmt(ratio, '.3g'):>11}   "
                f"{_fmt(force_ratio) if k == 0 else ''}"
            )
            print(line.rstrip())
    print()
    print(
        "fault estimator (beyond the paper): median estimated dA and the verdict over the "
        f"last {FAULT_END - FAULT_START - ESTIMATE_SETTLE:g} s of the fault"
    )
    for label, kind, delta_a, (stiffness, damping, verdict) in estimates:
        print(
            f"  {label}  {kind} {delta_a:+g}: stiffness dA {stiffness:+.3f}, "
            f"damping dA {damping:+.3f}, verdict {verdict}"
        )
    print()
    for path in written:
        print(f"wrote {path}")
    return EXIT_OK


#: Seconds into the fault before the estimator's 1 s memory is summarised (two memories).
ESTIMATE_SETTLE = 2.0


def _estimate_summary(mf: Any, sim: Any, res: Any) -> tuple[float, float, str]:
    """Median estimated stiffness and damping dA, and the most common verdict, over the
    fault window once the estimator has settled."""
    np = _numpy()
    est = mf.estimate_faults(res.residual, sim.v, res.y_hat_dot)
    t = np.asarray(sim.t)
    late = (t >= FAULT_START + ESTIMATE_SETTLE) & (t < FAULT_END)
    if not np.any(late):
        return math.nan, math.nan, "-"
    codes, counts = np.unique(est.verdict[late], return_counts=True)
    verdict = mf.Verdict(int(codes[np.argmax(counts)])).name.lower()
    return (
        float(np.nanmedian(est.stiffness[late])),
        float(np.nanmedian(est.damping[late])),
        verdict,
    )


def _cmd_simulate(args: argparse.Namespace) -> int:
    import mrfault as mf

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
    write_csv(args.output, SIMULATE_COLUMNS, sim)
    return EXIT_OK


def _cmd_detect(args: argparse.Namespace) -> int:
    import mrfault as mf

    if args.plot:
        from mrfault import plot

        plot.require_matplotlib()  # fail before the work if the extra is missing
    params = _params(args)
    gains = _gains(args)
    data = read_measured(args.measured)
    res = mf.detect(data["t"], data["x"], data["v"], data["phi"], params=params, gains=gains)
    write_csv(args.output, DETECT_COLUMNS, res)
    if args.plot:
        windows = []
        if "delta_a" in data:
            windows = plot.fault_windows(data["t"], data["delta_a"])
        title = f"mrfault detect: {'<stdin>' if args.measured == '-' else args.measured}"
        plot.save_figure(plot.residual_figure(res, title=title, windows=windows), args.plot)
        _note(f"wrote {args.plot}")
    return EXIT_OK


# --------------------------------------------------------------------------- main


def _cmd_bench(args: argparse.Namespace) -> int:
    from .benchmarks import runner

    runner_args = list(args.runner_args)
    if runner_args[:1] == ["--"]:  # put there by main(), see there
        runner_args = runner_args[1:]
    return runner.main(runner_args)


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__


def _describe(exc: BaseException) -> str:
    """One line for an exception escaping a command."""
    if isinstance(exc, OSError) and exc.strerror:
        where = f" {exc.filename!r}" if exc.filename is not None else ""
        return f"cannot access{where}: {exc.strerror}"
    if isinstance(exc, (CliError, ValueError, ImportError, RuntimeError)):
        return _one_line(exc)
    try:
        from mrfault import MrFaultError
    except ImportError:
        MrFaultError = ()  # type: ignore[assignment,misc]
    if MrFaultError and isinstance(exc, MrFaultError):
        return _one_line(exc)
    return f"{type(exc).__name__}: {_one_line(exc)}"


def _exit_code(code: Any) -> int:
    if code is None:
        return EXIT_OK
    if isinstance(code, int):
        return code
    return EXIT_ERROR


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``mrfault`` with ``argv`` (default ``sys.argv[1:]``) and return the exit code."""
    parser = build_parser()
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:1] == ["bench"]:
        # Everything after `bench` is the runner's: without the "--", argparse takes leading
        # options such as `--quick` for options of `mrfault` itself and refuses them.
        argv.insert(1, "--")
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, usage errors: argparse already printed
        return _exit_code(exc.code)
    func: Callable[[argparse.Namespace], int] | None = getattr(args, "func", None)
    if func is None:
        parser.print_help(sys.stderr)
        return EXIT_ERROR
    try:
        return func(args)
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        # The reader of our stdout went away (e.g. "| head"): stop quietly.
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
        except (OSError, ValueError, AttributeError):
            pass
        return 1
    except Exception as exc:  # every failure becomes one line, never a crash
        if os.environ.get("MRFAULT_DEBUG"):
            raise
        print(f"{PROG}: error: {_describe(exc)}", file=sys.stderr)
        return EXIT_ERROR


if __name__ == "__main__":
    sys.exit(main())
