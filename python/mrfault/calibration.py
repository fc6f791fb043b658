"""Commissioning calibration from files: a healthy measurement CSV in, an isolator JSON out.

The command line calls :func:`calibrate_csv` for ``mrfault identify healthy.csv -o
isolator.json``; ``mrfault detect data.csv --params isolator.json`` then reads the file with
:meth:`mrfault.IsolatorParams.from_json`. The JSON file holds one object ``{name: value}``
with every parameter of :class:`mrfault.IsolatorParams` (``to_json``'s format), so it can
be edited by hand and read back strictly.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any, Callable, Optional, Union

import numpy as np

from ._core import Identification, IsolatorParams, identify

__all__ = ["COLUMNS", "DEFAULT_FIXED", "calibrate", "calibrate_csv", "summary"]

PathLike = Union[str, "os.PathLike[str]"]

#: The parameters :func:`mrfault.identify` keeps at their design values by default.
DEFAULT_FIXED = ("m", "c", "D", "A", "n")

#: The columns a measurement file must hold, in SI units: t [s], x [m], v [m/s], phi [N].
COLUMNS = ("t", "x", "v", "phi")


def calibrate(
    columns: Mapping[str, Any],
    output: Optional[PathLike] = None,
    *,
    initial: Optional[IsolatorParams] = None,
    fixed: Sequence[str] = DEFAULT_FIXED,
    prior: Optional[float] = 0.2,
) -> Identification:
    """Identify the isolator from measured columns and optionally write the parameters.

    Parameters
    ----------
    columns : Mapping[str, array_like]
        ``t`` [s], ``x`` [m], ``v`` [m/s] and ``phi`` [N] of a healthy record (other keys
        are ignored).
    output : str or os.PathLike, optional
        JSON file for the identified parameters (:meth:`IsolatorParams.to_json`).
    initial : IsolatorParams, optional
        Design values: the starting point and the values of the fixed parameters.
    fixed : sequence of str
        Parameters kept at their design values (see :func:`mrfault.identify`).
    prior : float or None
        Relative width of the prior around the design values (see :func:`mrfault.identify`).

    Returns
    -------
    Identification
        The fit; its ``warnings`` were also emitted as ``UserWarning``.
    """
    missing = [name for name in COLUMNS if name not in columns]
    if missing:
        raise KeyError(f"missing column(s) {', '.join(missing)}; need {', '.join(COLUMNS)}")
    t, x, v, phi = (np.asarray(columns[name], dtype=float) for name in COLUMNS)
    ident = identify(t, x, v, phi, params=initial, fixed=fixed, prior=prior)
    if output is not None:
        ident.params.to_json(output)
    return ident


def calibrate_csv(
    source: PathLike,
    output: Optional[PathLike] = None,
    *,
    initial: Optional[IsolatorParams] = None,
    fixed: Sequence[str] = DEFAULT_FIXED,
    prior: Optional[float] = 0.2,
    read: Optional[Callable[[PathLike], Mapping[str, Any]]] = None,
) -> Identification:
    """Read a healthy measurement CSV, identify the isolator and write its parameters.

    Parameters
    ----------
    source : str or os.PathLike
        The CSV file (``'-'``: standard input) with a header naming ``t, x, v, phi``.
    output : str or os.PathLike, optional
        JSON file for the identified parameters.
    initial, fixed, prior
        As for :func:`calibrate`.
    read : callable, optional
        The reader, ``read(source) -> {name: array}``; by default
        :func:`mrfault.io.read_measurements`, which converts the units given in the header
        (``x [mm]``, ``phi [kN]``, ...) to SI and checks that the time is uniform.

    Returns
    -------
    Identification
    """
    if read is None:
        from .io import read_measurements

        read = read_measurements
    return calibrate(read(source), output, initial=initial, fixed=fixed, prior=prior)


def summary(ident: Identification) -> str:
    """A few lines describing a fit, for the command line to print.

    Parameters
    ----------
    ident : Identification
        What :func:`mrfault.identify` returned.

    Returns
    -------
    str
        The fitted parameters with their standard errors, the force error and the
        warnings, one per line.
    """
    lines = [
        f"identified {', '.join(ident.free)} in {ident.iterations} iterations: "
        f"rms force error {ident.rms_force_error:.4g} N "
        f"({100 * ident.relative_force_error:.3g} % of max|Phi|)",
    ]
    for name in ident.free:
        value = getattr(ident.params, name)
        lines.append(f"  {name:7s} = {value:.6g} +- {ident.stderr[name]:.2g}")
    lines.extend(f"warning: {w}" for w in ident.warnings)
    return "\n".join(lines)
