"""Commissioning calibration: :func:`identify` on any sensor set, and from files.

:func:`identify` (``mrfault.identify``) takes the channels :func:`mrfault.detect` takes:
the paper's ``x, v, phi``; a laboratory's ``x, phi`` (``v`` derived from ``x``); a
building's ``x, a_base, a_ground`` (``Phi = -m a_base - c v``, the paper's eq (1) for the
single isolated mass; with ``a_floors`` and ``masses``, the base shear
``Phi = -sum(m_i a_i) - c v``); accelerometers only, ``a_base, a_ground``. Every set but
the paper's goes through the core's sensor front end (``crates/mrfault-core/src/sensors/``,
offline), the code :func:`mrfault.detect` runs: calibration sees the ``x, v, Phi`` that
detection sees. Where ``Phi`` comes from accelerations it can fit the mass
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
from ._fit_velocity import displacement_consistent_velocity

__all__ = [
    "COLUMNS",
    "DEFAULT_FIXED",
    "MASS_RTOL",
    "SENSOR_CHANNELS",
    "calibrate",
    "calibrate_csv",
    "identify",
    "summary",
]

PathLike = Union[str, "os.PathLike[str]"]

#: The default ``fixed`` of :func:`mrfault.identify`: None, the record chooses the free
#: parameters from how far it excites the hysteresis (``Identification.choice``).
DEFAULT_FIXED = None

#: Mass fitting stops when an iteration changes the mass by less than this (relative);
#: each iteration refits, and ``c v`` (1 % of Phi) makes the fixed point inexact, so a few
#: iterations suffice.
MASS_RTOL = 1e-9

#: Most iterations of the mass fit.
MASS_ITERATIONS = 20


def _masses_for(
    a_floors: Optional[np.ndarray], masses: Optional[Sequence[float]], m: float
) -> Optional[np.ndarray]:
    """``masses`` rescaled to sum to ``m`` (fitting the mass scales every storey alike),
    after checking that they go with ``a_floors``."""
    if a_floors is None:
        if masses is not None:
            raise InputError(
                "masses is given without a_floors: the storeys' masses need their "
                "accelerations",
                "masses",
                "without a_floors",
            )
        return None
    if masses is None:
        raise InputError(
            "a_floors needs masses = [base slab, storey 1, ...] summing to params.m",
            "masses",
            "missing",
        )
    ms = np.asarray(masses, dtype=float)
    storeys = a_floors.shape[1]
    if ms.shape != (storeys + 1,) or not np.all(ms > 0) or not np.all(np.isfinite(ms)):
        raise InputError(
            f"masses must be {storeys + 1} positive numbers (base slab and one per "
            f"column of a_floors), got {ms.tolist()}",
            "masses",
            "wrong length or not > 0",
        )
    return ms * (m / ms.sum())


def _front_end_inputs(
    t: np.ndarray, design: IsolatorParams, channels: dict, a_floors, masses, m: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(x, v, Phi)`` through the core's sensor front end, offline: the same code
    :func:`mrfault.detect` runs, so that calibration and detection see one ``Phi``."""
    from . import _core

    if t.ndim != 1 or t.size < 5:
        raise InputError(
            f"t must be 1-D with at least 5 samples, got shape {t.shape}", "t", "shape"
        )
    floors = 0 if a_floors is None else a_floors.shape[1]
    flat = None if a_floors is None else np.ascontiguousarray(a_floors).ravel()
    dt = float((t[-1] - t[0]) / (t.size - 1))
    x, v, phi, _set = _core._observer_inputs(
        t.size,
        dt=dt,
        params=design.replace(m=m),
        a_floors=flat,
        floors=floors,
        masses=_masses_for(a_floors, masses, m),
        offline=True,
        **channels,
    )
    fused = "x" in channels and "v" not in channels and "a_base" in channels
    if fused and np.all(np.isfinite(x)) and np.all(np.isfinite(v)):
        # The fused v's integral wanders off x; eq (3) must follow x (_fit_velocity).
        v = displacement_consistent_velocity(x, v, dt)
    return x, v, phi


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
    this function first turns the channels into ``x, v, Phi`` through the core's sensor
    front end, offline, as :func:`mrfault.detect` does (docs/sensors.md), so that the
    calibration and the detector see the same ``v`` and ``Phi``. Where ``v`` is fused from
    ``x`` and accelerations (the building set), the fit drives eq (3) with that ``v``
    whose integral is pulled onto ``x`` below the fusion's 1 Hz crossover: the fused
    ``v``'s low-frequency error would otherwise drift ``w`` against ``x``
    (docs/calibration-and-files.md).

    Parameters
    ----------
    t : array_like
        Sample times [s], uniform.
    x : array_like, optional
        Displacement across the isolation plane [m]; required except for the
        accelerometers-only set (`a_base` and `a_ground`), which integrates it.
    v : array_like, optional
        Velocity [m/s], the paper's set; if omitted, the front end derives it: the lab
        set's least-squares slope of `x` over +-20 ms, the building set's fusion of `x`
        with ``a_base - a_ground``.
    phi : array_like, optional
        Restoring force from a load cell [N]. If omitted, `a_base` is required and
        ``Phi = -m a_base - c v`` (eq 1), or with `a_floors` and `masses` the base shear
        ``Phi = -sum(m_i a_i) - c v``.
    a_base : array_like, optional
        Absolute acceleration of the isolated mass (the base slab) [m/s^2].
    a_ground : array_like, optional
        Ground acceleration [m/s^2]: the building and accelerometer sets need it (their
        ``v`` comes from the relative acceleration ``a_base - a_ground``).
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
        If `x` is missing (and the set is not accelerometers only), neither `phi` nor
        `a_base` is given, both are, the channels are no sensor set (as for
        :func:`mrfault.detect`), `fit_mass` without accelerations, `masses` without
        `a_floors` or of the wrong length, both `params` and `initial`, or the arrays are
        refused by the front end or the fit (lengths, NaN, a non-uniform `t`).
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
    accelerometers_only = x is None and a_base is not None and phi is None
    if x is None and not accelerometers_only:
        raise InputError(
            "x (the displacement across the isolation plane) is required: the isolator's "
            "model, eq (2), is a function of it (without x, give a_base and a_ground: "
            "the accelerometers-only set)",
            "x",
            "missing",
        )
    options = dict(fixed=fixed, prior=prior, max_iterations=max_iterations, tolerance=tolerance)
    if v is not None and phi is not None and a_base is None and not fit_mass:
        # The paper's set: straight to the fit, which checks and names the arrays.
        return _identify_xvphi(t, x, v, phi, initial=design, **options)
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
    t = np.asarray(t, dtype=float)
    floors = None
    if a_floors is not None:
        floors = np.asarray(a_floors, dtype=float)
        if floors.ndim == 1:
            floors = floors[:, None]
    channels = {
        name: value
        for name, value in (("x", x), ("v", v), ("phi", phi), ("a_base", a_base),
                            ("a_ground", a_ground))
        if value is not None
    }
    m = design.m
    for _ in range(MASS_ITERATIONS if fit_mass else 1):
        start = design.replace(m=m)
        x_in, v_in, phi_in = _front_end_inputs(t, design, channels, floors, masses, m)
        ident = _identify_xvphi(t, x_in, v_in, phi_in, initial=start, **options)
        if not fit_mass:
            break
        new_m = m * design.kappa / ident.params.kappa
        done = abs(new_m - m) <= MASS_RTOL * m
        m = new_m
        if done:
            break
    if fit_mass:
        start = design.replace(m=m)
        x_in, v_in, phi_in = _front_end_inputs(t, design, channels, floors, masses, m)
        ident = _identify_xvphi(t, x_in, v_in, phi_in, initial=start, **options)
    return ident

#: The paper's set's columns, in SI units: t [s], x [m], v [m/s], phi [N].
COLUMNS = ("t", "x", "v", "phi")

#: The channels of any sensor set (docs/sensors.md) that :func:`calibrate` takes from a
#: measurement besides ``t``: the set is the combination present, as for
#: :func:`mrfault.detect`.
SENSOR_CHANNELS = ("x", "v", "phi", "a_base", "a_ground", "a_floors")


def calibrate(
    columns: Mapping[str, Any],
    output: Optional[PathLike] = None,
    *,
    initial: Optional[IsolatorParams] = None,
    fixed: Optional[Sequence[str]] = DEFAULT_FIXED,
    prior: Optional[float] = 0.2,
    masses: Optional[Sequence[float]] = None,
    fit_mass: bool = False,
) -> Identification:
    """Identify the isolator from measured columns and optionally write the parameters.

    Parameters
    ----------
    columns : Mapping[str, array_like]
        ``t`` [s] and the channels of one sensor set of a healthy record
        (:data:`SENSOR_CHANNELS`: the paper's ``x, v, phi``; a lab's ``x, phi``; a
        building's ``x, a_base, a_ground`` and ``a_floors``; accelerometers only,
        ``a_base, a_ground``), SI units; other keys are ignored.
    output : str or os.PathLike, optional
        JSON file for the identified parameters (:meth:`IsolatorParams.to_json`).
    initial : IsolatorParams, optional
        Design values: the starting point and the values of the fixed parameters.
    fixed : sequence of str or None
        Parameters kept at their design values, or None (the default): the record
        chooses (see :func:`mrfault.identify`).
    prior : float or None
        Relative width of the prior around the design values (see :func:`mrfault.identify`).
    masses, fit_mass
        With accelerations, as for :func:`identify`.

    Returns
    -------
    Identification
        The fit; its ``warnings`` were also emitted as ``UserWarning``.

    Raises
    ------
    InputError
        If ``t`` is missing or the channels are no sensor set (see :func:`identify`).
    """
    if "t" not in columns:
        raise InputError("missing column t (the sample times)", "t", "missing")
    given = {name: columns[name] for name in SENSOR_CHANNELS if name in columns}
    if set(given) == {"x", "v", "phi"}:
        t, x, v, phi = (np.asarray(columns[name], dtype=float) for name in COLUMNS)
        ident = _identify_xvphi(t, x, v, phi, params=initial, fixed=fixed, prior=prior)
    else:
        ident = identify(
            columns["t"], params=initial, masses=masses, fit_mass=fit_mass, fixed=fixed,
            prior=prior, **given,
        )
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
    masses: Optional[Sequence[float]] = None,
    fit_mass: bool = False,
) -> Identification:
    """Read a healthy measurement CSV, identify the isolator and write its parameters.

    Parameters
    ----------
    source : str or os.PathLike
        The CSV file (``'-'``: standard input) with a header naming ``t`` and the
        columns of one sensor set (``x, v, phi``; ``x, phi``; ``x, a_base, a_ground``
        with ``a_floor_1, a_floor_2, ...``; ``a_base, a_ground``).
    output : str or os.PathLike, optional
        JSON file for the identified parameters.
    initial, fixed, prior
        As for :func:`calibrate`.
    read : callable, optional
        The reader, ``read(source) -> {name: array}``; by default
        :func:`mrfault.io.read_measurements` asked for ``t`` and any sensor set's
        columns, which converts the units given in the header (``x [mm]``, ``phi [kN]``,
        ``a_base [g]``, ...) to SI and checks that the time is uniform.
    masses, fit_mass
        As for :func:`identify` (`masses` goes with floor columns).

    Returns
    -------
    Identification

    Raises
    ------
    InputError
        For a file the reader refuses, or columns that are no sensor set.
    """
    if read is None:
        from .io import SENSOR_COLUMNS, read_measurements

        def read(path: PathLike) -> Mapping[str, Any]:
            return read_measurements(path, optional=SENSOR_COLUMNS, required=("t",))

    return calibrate(
        read(source), output, initial=initial, fixed=fixed, prior=prior, masses=masses,
        fit_mass=fit_mass,
    )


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
