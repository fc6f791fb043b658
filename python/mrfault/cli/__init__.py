"""The ``mrfault`` command line: ``demo``, ``simulate``, ``identify``, ``detect``, ``evaluate``.

Entry point ``mrfault = "mrfault.cli:main"``; also runnable as ``python -m mrfault.cli``.
One concern per module: :mod:`.parser` (the arguments), :mod:`.commands` (what each
subcommand does), :mod:`.report` (the demo's table, identify's summary, the alarm events),
:mod:`.common` (shared names);
files are read and written by :mod:`mrfault.io`.

CSV files written here are comma-separated with one header row ``name [unit]`` and numbers
in Python's shortest round-trip form (``repr``), so reading them back gives the same float64
bits. Units are SI; ``[-]`` marks a dimensionless quantity. ``simulate`` writes

    t [s],x [m],v [m/s],w [-],phi [N],f [N],delta_a [-]

and ``detect`` writes

    t [s],residual [1/s],f_hat [N],y_hat [m/s],y_hat_dot [m/s^2],x_h [m],y_h [m/s],
    w_h [-],w_hat [-],w_hat_dot [1/s],w_h_dot [1/s],
    stiffness [-],damping [-],verdict [-],alarm [-],valid [-]

(one line in the file). The residual ``r = K (d/dt w_hat - w_h')`` is in 1/s because ``w`` is
dimensionless and the paper's gain ``K`` is a pure number. The last five columns are the
decision stage's (``mrfault.Detection``): the estimated fault sizes dA (``nan`` while
undetermined), the verdict code of :class:`mrfault.Verdict` and the alarm and dropout-free
flags, written as integers. ``detect --events FILE`` writes the alarm events as

    kind,start [s],end [s],delta_a [-],ci_low [-],ci_high [-]

(``end`` empty while an alarm is still open) and lists them on stderr in any case.

``identify`` fits the isolator to a healthy measurement file (:mod:`mrfault.calibration`,
:func:`mrfault.identify`) and writes the parameters as JSON (``IsolatorParams.to_json``);
``detect --params FILE`` reads such a file strictly (every parameter must be in it).

``detect`` reads any comma-separated file whose header names the columns ``t``, ``x``, ``v``
and ``phi`` (in any order, among others), as :func:`mrfault.io.read_measurements` does: a
header cell is matched by its leading name, case insensitively, and a unit in brackets is
converted to SI (``x [mm]``, ``phi [kN]``, ``t [ms]``; no unit means SI, an unknown unit
is refused). Lines starting with ``#`` are skipped. The output of ``simulate`` is such a
file.

``evaluate`` runs :func:`mrfault.evaluate` on a grid of bundled records (every record of
at least 0.1 g; ``--quick``: 3 records, 1 seed, 3 sizes per kind), then
:func:`mrfault.roc_table` over ``--roc-thresholds``, and writes ``DIR/report.md``,
``DIR/scenarios.csv``, ``DIR/roc.csv`` and, with matplotlib, ``DIR/detection_curve.png``,
``DIR/delay_curve.png`` and ``DIR/roc.png``.

Every failure (a missing or malformed file, a parameter the library rejects, a diverging
simulation, ...) prints one line ``mrfault: error: ...`` on stderr and returns exit code 2.
Set ``MRFAULT_DEBUG=1`` to get the Python traceback instead.

The benchmarks are not part of the command line (nor of the package): run
``python benches/run.py`` in the repository.
"""

from __future__ import annotations

import os as _os
import sys as _sys
from collections.abc import Sequence as _Sequence
from typing import Any as _Any

from .common import EXIT_ERROR, EXIT_OK, PROG, CliError
from .parser import build_parser

__all__ = ["CliError", "build_parser", "main"]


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


def _exit_code(code: _Any) -> int:
    if code is None:
        return EXIT_OK
    if isinstance(code, int):
        return code
    return EXIT_ERROR


def main(argv: _Sequence[str] | None = None) -> int:
    """Run the ``mrfault`` command line.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments after the program name; ``sys.argv[1:]`` if omitted.

    Returns
    -------
    int
        The exit code: 0 on success, 2 for an error (reported on one line of standard
        error, never a traceback) or a usage error, 1 when the reader of standard output
        went away (``| head``).
    """
    parser = build_parser()
    argv = list(_sys.argv[1:] if argv is None else argv)
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, usage errors: argparse already printed
        return _exit_code(exc.code)
    name = getattr(args, "command_name", None)
    if name is None:
        parser.print_help(_sys.stderr)
        return EXIT_ERROR
    try:
        from .commands import COMMANDS

        return COMMANDS[name](args)
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        # The reader of our stdout went away (e.g. "| head"): stop quietly.
        try:
            devnull = _os.open(_os.devnull, _os.O_WRONLY)
            _os.dup2(devnull, _sys.stdout.fileno())
        except (OSError, ValueError, AttributeError):
            pass
        return 1
    except Exception as exc:  # every failure becomes one line, never a crash
        if _os.environ.get("MRFAULT_DEBUG"):
            raise
        print(f"{PROG}: error: {_describe(exc)}", file=_sys.stderr)
        return EXIT_ERROR


def __dir__() -> list[str]:
    return sorted(__all__)
