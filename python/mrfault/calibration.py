"""Commissioning calibration: :func:`identify` on any sensor set, and from files.

:func:`identify` (``mrfault.identify``) takes the channels :func:`mrfault.detect` takes:
the paper's ``x, v, phi``; a laboratory's ``x, phi`` (``v`` derived from ``x``); a
building's ``x, a_base, a_ground`` (``Phi = -m a_base - c v``, the paper's eq (1) for the
single isolated mass; with ``a_floors`` and ``masses``, the base shear
``Phi = -sum(m_i a_i) - c v``). Where ``Phi`` comes from accelerations it can fit the mass
instead of ``kappa`` (``fit_mass=True``): from such a record only their ratio is
identifiable (eq 2 scales with ``kappa``, ``m a_base`` with ``m``).

A healthy measurement CSV in, an isolator JSON out:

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

from ._core import Identification, IsolatorParams
from ._core import identify as _identify_xvphi
from ._errors import InputError

__all__ = [
    "COLUMNS",
    "DEFAULT_FIXED",
    "DERIVATIVE_WINDOW",
    "MASS_RTOL",
    "calibrate",
    "calibrate_csv",
    "identify",
    "summary",
]

PathLike = Union[str, "os.PathLike[str]"]

#: The default ``fixed`` of :func:`mrfault.identify`: None, the record chooses the free
#: parameters from how far it excites the hysteresis (``Identification.choice``).
DEFAULT_FIXED = None

#: Width [s] of the centred least-squares slope that derives ``v`` from ``x`` offline (a
#: laboratory's LVDT without a velocity sensor): 20 ms, a 25th of the shortest period that
#: matters to an isolator (0.5 s), so its bias on a 2 Hz sine is ``(2 pi f)^2 w^2 / 24``
#: or 0.03 %; the LVDT's white noise of rms ``s`` becomes ``s sqrt(12 / (N^3 dt^2))`` (N
#: samples in the window), 3.5 mm/s at 1 kHz for 0.1 mm.
DERIVATIVE_WINDOW = 0.02

#: Mass fitting stops when an iteration changes the mass by less than this (relative);
#: each iteration refits, and ``c v`` (1 % of Phi) makes the fixed point inexact, so a few
#: iterations suffice.
MASS_RTOL = 1e-9

#: Most iterations of the mass fit.
MASS_ITERATIONS = 20


def _derived_velocity(t: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``v`` from ``x`` by the centred least-squares slope over :data:`DERIVATIVE_WINDOW`
    (zero phase, offline), one-sided at the ends."""
    dt = float(t[1] - t[0])
    half = max(2, int(round(DERIVATIVE_WINDOW / dt / 2)))
    k = np.arange(-half, half + 1, dtype=float)
    kernel = k / (dt * np.sum(k * k))
    padded = np.concatenate([np.full(half, x[0]), x, np.full(half, x[-1])])
    v = np.convolve(padded, kernel[::-1], mode="valid")
    v[:half] = np.gradient(x, dt)[:half]
    v[-half:] = np.gradient(x, dt)[-half:]
    return v


def _base_shear(
    p: IsolatorParams,
    v: np.ndarray,
    a_base: np.ndarray,
    a_floors: Optional[np.ndarray],
    masses: Optional[Sequence[float]],
    m: float,
) -> np.ndarray:
    """``Phi = -m a_base - c v``, or ``-sum(m_i a_i) - c v`` with the storeys."""
    if a_floors is None:
        if masses is not None:
            raise InputError(
                "masses is given without a_floors: the storeys' masses need their "
                "accelerations",
                "masses",
                "without a_floors",
            )
        return -m * a_base - p.c * v
    floors = np.asarray(a_floors, dtype=float)
    if floors.ndim == 1:
        floors = floors[:, None]
    if masses is None:
        raise InputError(
            "a_floors needs masses = [base slab, storey 1, ...] summing to params.m",
            "masses",
            "missing",
        )
    ms = np.asarray(masses, dtype=float)
    if ms.shape != (floors.shape[1] + 1,) or not np.all(ms > 0) or not np.all(np.isfinite(ms)):
        raise InputError(
            f"masses must be {floors.shape[1] + 1} positive numbers (base slab and one per "
            f"column of a_floors), got {ms.tolist()}",
            "masses",
            "wrong length or not > 0",
        )
    ms = ms * (m / ms.sum())  # fitting the mass scales every storey alike
    return -(ms[0] * a_base + floors @ ms[1:]) - p.c * v


def identify(
    t: Any,
    x: Any = None,
    v: Any = None,
    phi: Any = None,
    *,
    params: Optional[IsolatorParams] = None,
    initial: Optional[IsolatorParams] = None,
    a_base: Any = None,
    a_ground: Any = None,
    a_floors: Any = None,
    masses: Optional[Sequence[float]] = None,
    fit_mass: bool = False,
    fixed: Optional[Sequence[str]] = DEFAULT_FIXED,
    prior: Optional[float] = 0.2,
    max_iterations: int = 100,
    tolerance: float = 1e-10,
) -> Identification:
    """Fit the isolator's parameters to a healthy record of the sensors you have.

    The fit itself is that of :func:`mrfault._core.identify` (eqs (2)-(3), Levenberg-
    Marquardt on the force error, ``fixed=None``: the record chooses the free parameters);
    this function first turns the channels into ``x, v, Phi``.

    Parameters
    ----------
    t : array_like
        Sample times [s], uniform.
    x : array_like
        Displacement across the isolation plane [m] (required).
    v : array_like, optional
        Velocity [m/s]; if omitted, derived from `x` offline by a centred slope over
        :data:`DERIVATIVE_WINDOW` (zero phase).
    phi : array_like, optional
        Restoring force from a load cell [N]. If omitted, `a_base` is required and
        ``Phi = -m a_base - c v`` (eq 1), or with `a_floors` and `masses` the base shear
        ``Phi = -sum(m_i a_i) - c v``.
    a_base : array_like, optional
        Absolute acceleration of the isolated mass (the base slab) [m/s^2].
    a_ground : array_like, optional
        Ground acceleration [m/s^2]: accepted for the building sets; the calibration does
        not need it (eq 2 involves the isolator's own motion only).
    a_floors : array_like, optional
        ``(n, storeys)`` absolute accelerations of the storeys above the base [m/s^2].
    masses : sequence of float, optional
        ``[base slab, storey 1, ...]`` [kg]; their sum is rescaled to ``params.m`` (or the
        fitted mass), their proportions kept.
    fit_mass : bool, default False
        With `phi` from accelerations: hold ``kappa`` at its design value and fit the mass
        ``m`` instead (such a record fixes only their ratio). By iteration: each refit
        gives ``kappa_fit``, and ``m <- m kappa_design / kappa_fit`` until the change is
        below :data:`MASS_RTOL`. The result's ``params.m`` is the fitted mass.
    params : IsolatorParams, optional
        The design values (starting point and the fixed parameters); the paper's if
        omitted.
    initial : IsolatorParams, optional
        The former name of `params`, still accepted; give one of the two.
    fixed, prior, max_iterations, tolerance
        As for :func:`mrfault._core.identify` (``fixed=None``: the record chooses).

    Returns
    -------
    Identification
        With ``.params`` for :func:`mrfault.detect`, ``.choice`` (why these parameters),
        ``.reliable`` and ``.warnings``.

    Raises
    ------
    InputError
        If `x` is missing, neither `phi` nor `a_base` is given, both are, `fit_mass`
        without accelerations, `masses` without `a_floors` or of the wrong length, both
        `params` and `initial`, or the arrays are refused by the fit (lengths, NaN, a
        non-uniform `t`).
    ParameterError
        For out-of-range parameters or settings (see :func:`mrfault._core.identify`).

    Warns
    -----
    UserWarning
        For each of the fit's warnings.
    """
    if params is not None and initial is not None:
        problem = "given together with `params`, whose former name it is: give one"
        raise InputError(f"`initial` is invalid: {problem}", "initial", problem)
    design = params if params is not None else initial
    if design is None:
        design = IsolatorParams()
    if x is None:
        raise InputError(
            "x (the displacement across the isolation plane) is required: the isolator's "
            "model, eq (2), is a function of it",
            "x",
            "missing",
        )
    options = dict(fixed=fixed, prior=prior, max_iterations=max_iterations, tolerance=tolerance)
    if v is not None and phi is not None and a_base is None and not fit_mass:
        # The paper's set: straight to the fit, which checks and names the arrays.
        return _identify_xvphi(t, x, v, phi, initial=design, **options)
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if v is None:
        if t.ndim != 1 or x.shape != t.shape or len(t) < 5:
            raise InputError(
                f"x must be 1-D of the length of t (at least 5 samples) to derive v, got "
                f"shapes {x.shape} and {t.shape}",
                "x",
                "shape",
            )
        v = _derived_velocity(t, x)
    v = np.asarray(v, dtype=float)
    from_accelerations = phi is None
    if phi is not None and a_base is not None:
        raise InputError(
            "give phi (a load cell) or a_base (accelerations), not both: the calibration "
            "fits one force path",
            "a_base",
            "both phi and a_base",
        )
    if from_accelerations and a_base is None:
        raise InputError(
            "no force: give phi (a load cell) or a_base (and a_floors, masses) for "
            "Phi = -m a_base - c v",
            "phi",
            "missing",
        )
    if fit_mass and not from_accelerations:
        raise InputError(
            "fit_mass needs Phi from accelerations (a_base); with a load cell the mass does "
            "not enter eqs (2)-(3)",
            "fit_mass",
            "without a_base",
        )
    if not from_accelerations:
        return _identify_xvphi(t, x, v, np.asarray(phi, dtype=float), initial=design, **options)
    a_base = np.asarray(a_base, dtype=float)
    m = design.m
    for _ in range(MASS_ITERATIONS if fit_mass else 1):
        start = design.replace(m=m)
        phi_m = _base_shear(start, v, a_base, a_floors, masses, m)
        ident = _identify_xvphi(t, x, v, phi_m, initial=start, **options)
        if not fit_mass:
            break
        new_m = m * design.kappa / ident.params.kappa
        done = abs(new_m - m) <= MASS_RTOL * m
        m = new_m
        if done:
            break
    if fit_mass:
        start = design.replace(m=m)
        phi_m = _base_shear(start, v, a_base, a_floors, masses, m)
        ident = _identify_xvphi(t, x, v, phi_m, initial=start, **options)
    return ident

#: The columns a measurement file must hold, in SI units: t [s], x [m], v [m/s], phi [N].
COLUMNS = ("t", "x", "v", "phi")


def calibrate(
    columns: Mapping[str, Any],
    output: Optional[PathLike] = None,
    *,
    initial: Optional[IsolatorParams] = None,
    fixed: Optional[Sequence[str]] = DEFAULT_FIXED,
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
    fixed : sequence of str or None
        Parameters kept at their design values, or None (the default): the record
        chooses (see :func:`mrfault.identify`).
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
    ident = _identify_xvphi(t, x, v, phi, params=initial, fixed=fixed, prior=prior)
    if output is not None:
        ident.params.to_json(output)
    return ident


def calibrate_csv(
    source: PathLike,
    output: Optional[PathLike] = None,
    *,
    initial: Optional[IsolatorParams] = None,
    fixed: Optional[Sequence[str]] = DEFAULT_FIXED,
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
