"""What the parts of the command line share: names, columns, the demo's fault, the error."""

from __future__ import annotations

import sys as _sys

__all__ = [
    "DEFAULT_DELTA_A",
    "DEFAULT_DT",
    "DEFAULT_THRESHOLD",
    "DEMO_DPI",
    "DEMO_FIGURES",
    "DETECT_COLUMNS",
    "ESTIMATE_SETTLE",
    "EVENT_COLUMNS",
    "EXIT_ERROR",
    "EXIT_OK",
    "FAULT_END",
    "FAULT_START",
    "MEASURED_COLUMNS",
    "PROG",
    "SIMULATE_COLUMNS",
    "CliError",
    "note",
]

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

#: Columns written by ``mrfault detect``: (attribute of Detection, unit). The first eleven
#: are the paper's signals; the last six the decision stage's: its smoothed residual, the
#: estimated fault sizes
#: dA (NaN while undetermined), the verdict code (mrfault.Verdict: -1 undetermined,
#: 0 healthy, 1 stiffness, 2 damping), the alarm flag and the dropout-free flag (0/1).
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
    ("smoothed_residual", "1/s"),
    ("stiffness", "-"),
    ("damping", "-"),
    ("verdict", "-"),
    ("alarm", "-"),
    ("valid", "-"),
)

#: Columns of the alarm-event file of ``mrfault detect --events``: (name, unit). ``kind`` is
#: the fault's kind (stiffness or damping), ``start`` the onset the decision stage dates
#: the fault to, ``end`` is empty while the alarm is still open at the end of the record,
#: ``delta_a`` the estimated size and ``ci_low``, ``ci_high`` its confidence interval,
#: ``raised`` when the alarm was raised (mrfault.Alarm; last, so that files read by
#: column position before it was added read the same).
EVENT_COLUMNS: tuple[tuple[str, str], ...] = (
    ("kind", ""),
    ("start", "s"),
    ("end", "s"),
    ("delta_a", "-"),
    ("ci_low", "-"),
    ("ci_high", "-"),
    ("raised", "s"),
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

#: The decision stage's default threshold on |dA| (both kinds), the core's
#: ``SequentialSettings::default``; tests/test_roc.py checks that passing it changes nothing.
DEFAULT_THRESHOLD = 0.025

DEMO_FIGURES = (
    # (file name, label, fault kind)
    ("figure3_stiffness_fault.png", "Figure 3", "stiffness"),
    ("figure4_damping_fault.png", "Figure 4", "damping"),
)

#: Seconds into the fault before the estimator's 1 s memory is summarised (two memories).
ESTIMATE_SETTLE = 2.0


class CliError(Exception):
    """A failure reported as one ``mrfault: error: ...`` line with exit code 2."""


def note(message: str) -> None:
    """A progress line on stderr (stdout may be the CSV output)."""
    print(f"{PROG}: {message}", file=_sys.stderr)


def __dir__() -> list[str]:
    return sorted(__all__)
