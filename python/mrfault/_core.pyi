"""Type stubs of the compiled module ``mrfault._core`` (PyO3 bindings of mrfault-core)."""

import os
from collections.abc import Iterable, Mapping, Sequence
from typing import Literal, final, overload

import numpy as np
import numpy.typing as npt
from typing_extensions import TypeAlias

from mrfault._errors import InputError as InputError
from mrfault._errors import MrFaultError as MrFaultError
from mrfault._errors import ParameterError as ParameterError
from mrfault._errors import SimulationDiverged as SimulationDiverged
from mrfault._verdict import Verdict

__all__ = [
    "Alarm",
    "Detection",
    "Detector",
    "DetectorGains",
    "Fault",
    "FaultEstimates",
    "FaultEstimator",
    "GroundMotion",
    "Identification",
    "InputError",
    "IsolatorParams",
    "Monitor",
    "MRDamper",
    "MrFaultError",
    "ParameterError",
    "SensorNoise",
    "Simulation",
    "SimulationDiverged",
    "Step",
    "Superstructure",
    "ACCELEROMETER_MIN_VELOCITY",
    "ACCELEROMETER_STREAMING_MIN_VELOCITY",
    "ACCELEROMETER_THRESHOLD",
    "LAB_MIN_VELOCITY",
    "__version__",
    "_merge_sensor_alarms",
    "_observer_inputs",
    "_redundant_inputs",
    "_sweep",
    "_sweep_levels",
    "detect",
    "detect_many",
    "estimate_faults",
    "identify",
    "predict_force",
    "simulate",
    "simulate_detect",
    "simulate_many",
]

__version__: str
#: The accelerometers-only set's default alarm threshold on |dA| (both kinds).
ACCELEROMETER_THRESHOLD: float
#: The accelerometers-only set's default min_velocity [m/s], offline.
ACCELEROMETER_MIN_VELOCITY: float
#: The accelerometers-only set's default min_velocity [m/s], streaming (the Monitor's).
ACCELEROMETER_STREAMING_MIN_VELOCITY: float
#: The lab set's (x, phi) default min_velocity [m/s].
LAB_MIN_VELOCITY: float

_FloatArray: TypeAlias = npt.NDArray[np.float64]
_BoolArray: TypeAlias = npt.NDArray[np.bool_]
#: A decision threshold on |dA|: both kinds, (stiffness, damping), or a mapping of the two.
_Threshold: TypeAlias = float | tuple[float, float] | Mapping[str, float]

# The defaults (``...``) are the paper's, defined once in the Rust core
# (IsolatorParams::default(), DetectorGains::default()).
@final
class IsolatorParams:
    """Physical parameters of the base-isolated structure, paper eqs (1)-(3).

    ::

        (1)  m x'' + c x' + Phi = f(t),         f = -m a_g
        (2)  Phi = alpha0 kappa x + (1 - alpha0) D kappa w
        (3)  w'  = (A v - beta0 |v| |w|^(n-1) w - lam v |w|^n) / D

    Parameters
    ----------
    m : float, default 156e3
        Isolated mass [kg], > 0.
    c : float, default 2e4
        Viscous damping [N s/m], >= 0.
    kappa : float, default 6e6
        Pre-yield stiffness [N/m], > 0.
    alpha0 : float, default 0.6
        Post- to pre-yield stiffness ratio [-], in (0, 1).
    D : float, default 0.6
        Yield displacement [m], > 0.
    A : float, default 1.0
        Bouc-Wen amplitude [-], > 0.
    beta0 : float, default 0.1
        Bouc-Wen shape parameter [-]; ``beta0 + lam > 0``.
    lam : float, default 0.5
        Bouc-Wen shape parameter lambda [-]; ``beta0 + lam > 0``.
    n : float, default 3.0
        Bouc-Wen exponent [-], >= 1.

    Raises
    ------
    ParameterError
        If a value is not finite or outside its range, including the bounded class of the
        Bouc-Wen model (Ikhouane, Manosa & Rodellar 2007): ``A > 0`` and
        ``beta0 + lam > 0``.

    See Also
    --------
    DetectorGains : the detector's design gains.

    Notes
    -----
    The defaults are the paper's nominal values (Section 4). Instances are immutable,
    compare and hash by value, and pickle.

    Examples
    --------
    >>> import mrfault as mf
    >>> mf.IsolatorParams().kappa
    6000000.0
    >>> mf.IsolatorParams(alpha0=0.5) == mf.IsolatorParams(alpha0=0.5)
    True
    """
    def __new__(
        cls,
        *,
        m: float = ...,
        c: float = ...,
        kappa: float = ...,
        alpha0: float = ...,
        D: float = ...,
        A: float = ...,
        beta0: float = ...,
        lam: float = ...,
        n: float = ...,
    ) -> IsolatorParams: ...
    @property
    def m(self) -> float:
        """Isolated mass ``m`` [kg]."""
    @property
    def c(self) -> float:
        """Viscous damping ``c`` [N s/m]."""
    @property
    def kappa(self) -> float:
        """Pre-yield stiffness ``kappa`` [N/m]."""
    @property
    def alpha0(self) -> float:
        """Post- to pre-yield stiffness ratio ``alpha0`` [-]."""
    @property
    def D(self) -> float:
        """Yield displacement ``D`` [m]."""
    @property
    def A(self) -> float:
        """Bouc-Wen amplitude ``A`` [-]."""
    @property
    def beta0(self) -> float:
        """Bouc-Wen shape parameter ``beta0`` [-]."""
    @property
    def lam(self) -> float:
        """Bouc-Wen shape parameter ``lam`` (lambda) [-]."""
    @property
    def n(self) -> float:
        """Bouc-Wen exponent ``n`` [-]."""
    @property
    def w0(self) -> float:
        """``w0 = (A / (beta0 + lam))**(1/n)``: the bound that ``|w|`` of eq (3) approaches at
        large amplitude (1.1856 for the paper's values).
        """
    @property
    def w1(self) -> float | None:
        """``w1 = (A / (lam - beta0))**(1/n)`` if ``beta0 < lam``, else None: eq (3) keeps
        ``w`` bounded only while ``|w(0)| <= w1`` (1.3572 for the paper's values).
        """
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...
    def replace(self, **changes: float) -> IsolatorParams:
        """A copy with some parameters changed, e.g. ``p.replace(kappa=6.5e6)``
        (eqs (1)-(3)).

        Parameters
        ----------
        **changes : float
            New values, by the constructor's keyword names
            (``m, c, kappa, alpha0, D, A, beta0, lam, n``).

        Returns
        -------
        IsolatorParams
            A new instance; this one is unchanged (instances are immutable).

        Raises
        ------
        TypeError
            For a keyword that is not a parameter (naming it) or a value that is not a
            number.
        ParameterError
            If a value is out of range, as for the constructor.
        """
    def to_dict(self) -> dict[str, float]:
        """The parameters as a dict ``{name: value}``, in the constructor's order; the
        inverse of :meth:`from_dict`, and ``IsolatorParams(**x.to_dict()) == x``.

        Returns
        -------
        dict[str, float]
            ``m, c, kappa, alpha0, D, A, beta0, lam, n`` of eqs (1)-(3).
        """
    @classmethod
    def from_dict(cls, d: Mapping[str, float], *, strict: bool = False) -> IsolatorParams:
        """Parameters from a mapping ``{name: value}`` such as :meth:`to_dict` returns or
        a JSON object holds (eqs (1)-(3)).

        Parameters
        ----------
        d : Mapping[str, float]
            Values by the constructor's keyword names. A missing name takes its default
            (the paper's value), exactly as with the constructor, unless `strict`.
        strict : bool, default False
            Require every parameter to be present.

        Returns
        -------
        IsolatorParams

        Raises
        ------
        ParameterError
            For a name that is not a parameter (naming it), a missing name when `strict`,
            or a value out of range.
        TypeError
            If `d` is not a mapping or a value is not a number.
        """
    @overload
    def to_json(self, path: None = None) -> str: ...
    @overload
    def to_json(self, path: str | os.PathLike[str]) -> None:
        """Write the parameters as a JSON object ``{name: value}`` (that of
        :meth:`to_dict`), for :meth:`from_json` and ``mrfault detect --params``
        (eqs (1)-(3)).

        Parameters
        ----------
        path : str or os.PathLike, optional
            File to write (UTF-8, overwritten). If omitted, the JSON text is returned
            instead.

        Returns
        -------
        str or None
            The JSON text if `path` is omitted, else None.
        """
    @classmethod
    def from_json(cls, path: str | os.PathLike[str], *, strict: bool = False) -> IsolatorParams:
        """Parameters from a JSON file holding one object ``{name: value}``, as written by
        :meth:`to_json` (eqs (1)-(3)); read with :meth:`from_dict` (missing names
        take their defaults unless `strict`).

        Parameters
        ----------
        path : str or os.PathLike
            The file (UTF-8).
        strict : bool, default False
            Require every parameter to be present.

        Returns
        -------
        IsolatorParams

        Raises
        ------
        OSError
            If the file cannot be read.
        ValueError
            If it is not valid JSON (``json.JSONDecodeError``) or not UTF-8
            (``UnicodeDecodeError``); the message names the file.
        TypeError
            If `path` is not a str or os.PathLike, or a value is not a number.
        ParameterError
            If it does not hold an object, names an unknown parameter or a value is out of
            range; the message names the file.
        """
    def __hash__(self) -> int: ...
    def __getnewargs_ex__(self) -> tuple[tuple[()], dict[str, float]]: ...

@final
class DetectorGains:
    """Design gains of the detector: observer gains ``k1``, ``k2`` (eqs (9)-(10)) and the
    residual weight ``K`` (eq (16)).

    ::

        (9)   y_hat' = k1 (v - y_hat) + (f_hat - Phi - c v) / m
        (10)  z'     = -k2 z - y_hat + (k2 c - k2^2 m) v - k2 x + k2 Phi
        (16)  r      = K (w_hat' - w_h')

    Parameters
    ----------
    k1 : float, default 400.0
        Velocity-error gain [1/s], > 0.
    k2 : float, default 400.0
        Disturbance-error gain [1/s], > 0.
    K : float, default 45.0
        Residual weight [-], > 0 (the residual is then in 1/s).

    Raises
    ------
    ParameterError
        If a gain is not finite and positive (Theorem 1 needs ``k1, k2 > 0``).

    Notes
    -----
    The defaults are the paper's design values. With the fixed-step RK4 of the detector,
    ``k1 dt`` and ``k2 dt`` must stay well below RK4's stability limit (about 2.8).
    Instances are immutable, compare and hash by value, and pickle.

    Examples
    --------
    >>> import mrfault as mf
    >>> mf.DetectorGains(K=10.0)
    DetectorGains(k1=400.0, k2=400.0, K=10.0)
    """
    def __new__(cls, *, k1: float = ..., k2: float = ..., K: float = ...) -> DetectorGains: ...
    @property
    def k1(self) -> float:
        """Velocity-error gain ``k1`` [1/s] of eq (9)."""
    @property
    def k2(self) -> float:
        """Disturbance-error gain ``k2`` [1/s] of eq (10)."""
    @property
    def K(self) -> float:
        """Residual weight ``K`` [-] of eq (16)."""
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...
    def replace(self, **changes: float) -> DetectorGains:
        """A copy with some gains changed, e.g. ``g.replace(K=10.0)``
        (eqs (9), (10), (16)).

        Parameters
        ----------
        **changes : float
            New values, by the constructor's keyword names
            (``k1, k2, K``).

        Returns
        -------
        DetectorGains
            A new instance; this one is unchanged (instances are immutable).

        Raises
        ------
        TypeError
            For a keyword that is not a gain (naming it) or a value that is not a
            number.
        ParameterError
            If a value is out of range, as for the constructor.
        """
    def to_dict(self) -> dict[str, float]:
        """The gains as a dict ``{name: value}``, in the constructor's order; the
        inverse of :meth:`from_dict`, and ``DetectorGains(**x.to_dict()) == x``.

        Returns
        -------
        dict[str, float]
            ``k1, k2, K`` of eqs (9), (10), (16).
        """
    @classmethod
    def from_dict(cls, d: Mapping[str, float], *, strict: bool = False) -> DetectorGains:
        """Gains from a mapping ``{name: value}`` such as :meth:`to_dict` returns or
        a JSON object holds (eqs (9), (10), (16)).

        Parameters
        ----------
        d : Mapping[str, float]
            Values by the constructor's keyword names. A missing name takes its default
            (the paper's value), exactly as with the constructor, unless `strict`.
        strict : bool, default False
            Require every gain to be present.

        Returns
        -------
        DetectorGains

        Raises
        ------
        ParameterError
            For a name that is not a gain (naming it), a missing name when `strict`,
            or a value out of range.
        TypeError
            If `d` is not a mapping or a value is not a number.
        """
    @overload
    def to_json(self, path: None = None) -> str: ...
    @overload
    def to_json(self, path: str | os.PathLike[str]) -> None:
        """Write the gains as a JSON object ``{name: value}`` (that of
        :meth:`to_dict`), for :meth:`from_json` and ``mrfault detect --gains``
        (eqs (9), (10), (16)).

        Parameters
        ----------
        path : str or os.PathLike, optional
            File to write (UTF-8, overwritten). If omitted, the JSON text is returned
            instead.

        Returns
        -------
        str or None
            The JSON text if `path` is omitted, else None.
        """
    @classmethod
    def from_json(cls, path: str | os.PathLike[str], *, strict: bool = False) -> DetectorGains:
        """Gains from a JSON file holding one object ``{name: value}``, as written by
        :meth:`to_json` (eqs (9), (10), (16)); read with :meth:`from_dict` (missing names
        take their defaults unless `strict`).

        Parameters
        ----------
        path : str or os.PathLike
            The file (UTF-8).
        strict : bool, default False
            Require every gain to be present.

        Returns
        -------
        DetectorGains

        Raises
        ------
        OSError
            If the file cannot be read.
        ValueError
            If it is not valid JSON (``json.JSONDecodeError``) or not UTF-8
            (``UnicodeDecodeError``); the message names the file.
        TypeError
            If `path` is not a str or os.PathLike, or a value is not a number.
        ParameterError
            If it does not hold an object, names an unknown gain or a value is out of
            range; the message names the file.
        """
    def __hash__(self) -> int: ...
    def __getnewargs_ex__(self) -> tuple[tuple[()], dict[str, float]]: ...

@final
class GroundMotion:
    """A ground-acceleration record ``a_g`` sampled at a uniform step.

    The record drives the plant through the seismic force of eq (1), ``f(t) = -m a_g(t)``;
    :func:`simulate` interpolates ``a_g`` linearly between samples and takes it as zero
    after the record ends.

    Parameters
    ----------
    accel : array_like
        Ground acceleration [m/s^2], 1-D, finite, non-empty; ``accel[k]`` is at
        ``t = k dt``.
    dt : float
        Sampling step [s], > 0.
    name : str, default ""
        A label for plots and tables.

    Attributes
    ----------
    accel : numpy.ndarray
        The samples [m/s^2] (a read-only array).
    dt : float
        The sampling step [s].
    name : str
        The label.
    t : numpy.ndarray
        The sample times ``k dt`` [s] (a read-only array).
    duration : float
        Time of the last sample, ``(len - 1) dt`` [s].

    Raises
    ------
    InputError
        If `accel` is empty, not 1-D, or holds NaN or infinity.
    ParameterError
        If `dt` is not finite and positive.
    TypeError
        If `accel` is not numeric.

    See Also
    --------
    mrfault.records.el_centro : the record of the paper's experiment.
    mrfault.records.read_at2 : a PEER NGA ``.AT2`` file.

    Examples
    --------
    >>> import mrfault as mf
    >>> gm = mf.GroundMotion([0.0, 1.0, -1.0, 0.0], dt=0.01, name="pulse")
    >>> len(gm), gm.duration
    (4, 0.03)
    """
    def __new__(cls, accel: npt.ArrayLike, dt: float, name: str = "") -> GroundMotion: ...
    @property
    def accel(self) -> _FloatArray:
        """Ground acceleration [m/s^2] (read-only)."""
    @property
    def dt(self) -> float:
        """Sampling step [s]."""
    @property
    def name(self) -> str:
        """A label for plots and tables."""
    @property
    def t(self) -> _FloatArray:
        """Sample times ``t[k] = k dt`` [s] (a new read-only array)."""
    @property
    def duration(self) -> float:
        """Time of the last sample, ``(len - 1) dt`` [s]."""
    def __len__(self) -> int: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...
    __hash__: None  # type: ignore[assignment]
    def __getnewargs__(self) -> tuple[_FloatArray, float, str]: ...

@final
class Fault:
    """A fault of the MR damper: a time profile ``dA(t)`` entering the Bouc-Wen rate, eq (3),
    as ``w' = ... + Delta(t)`` with

    ::

        (7)  stiffness fault   Delta = dA(t) v  / D     (A -> A + dA, e.g. fluid leakage)
        (8)  damping fault     Delta = dA(t) v' / D     (adds (1 - alpha0) kappa dA v to Phi)

    Build one with :meth:`Fault.stiffness` or :meth:`Fault.damping`, either as a step
    (``delta_a``, ``start``, ``end``) or as a piecewise-linear ``profile=(t, delta_a)``.

    Attributes
    ----------
    kind : str
        ``"stiffness"`` or ``"damping"``.

    Notes
    -----
    Instances are immutable, compare by value, and pickle.

    Examples
    --------
    >>> import mrfault as mf
    >>> fault = mf.Fault.stiffness(delta_a=-0.2, start=10.0, end=20.0)
    >>> fault.delta_a_at(15.0), fault.delta_a_at(20.0)
    (-0.2, 0.0)
    """
    @staticmethod
    def stiffness(
        delta_a: float | None = None,
        start: float | None = None,
        end: float | None = None,
        *,
        profile: Sequence[npt.ArrayLike] | None = None,
    ) -> Fault:
        """A stiffness fault, eq (7): ``Delta = dA(t) v / D``, i.e. ``A -> A + dA(t)``.

        Give either the step ``delta_a, start[, end]`` or ``profile=(t, delta_a)``.

        Parameters
        ----------
        delta_a : float, optional
            Step size ``dA`` [-]; ``A + delta_a`` must stay > 0 for :func:`simulate`.
        start : float, optional
            Onset [s] of the step; required with `delta_a`.
        end : float, optional
            End [s] of the step, exclusive, > `start`. Omitted or None: the fault
            persists to the end of the record (``end = inf``).
        profile : tuple of (array_like, array_like), optional
            Knot times ``t`` [s] (finite, strictly increasing) and the fault size
            ``delta_a`` [-] at them; ``dA`` is interpolated linearly and held constant
            beyond both ends, as ``numpy.interp`` does.

        Returns
        -------
        Fault

        Raises
        ------
        ParameterError
            If both or neither of the step and the profile are given, `start` is missing,
            a value is not finite, or ``end <= start``.
        InputError
            If the profile's arrays are empty, differ in length, hold NaN or infinity, or
            its times are not strictly increasing.

        Examples
        --------
        >>> import mrfault as mf
        >>> mf.Fault.stiffness(delta_a=-0.2, start=10.0, end=20.0)
        Fault.stiffness(delta_a=-0.2, start=10.0, end=20.0)
        >>> ramp = mf.Fault.stiffness(profile=([10.0, 20.0], [0.0, -0.3]))
        >>> ramp.delta_a_at(15.0)
        -0.15
        """
    @staticmethod
    def damping(
        delta_a: float | None = None,
        start: float | None = None,
        end: float | None = None,
        *,
        profile: Sequence[npt.ArrayLike] | None = None,
    ) -> Fault:
        """A damping fault, eq (8): ``Delta = dA(t) v' / D``, with ``v'`` the plant's own
        acceleration; integrated, it adds the viscous force ``(1 - alpha0) kappa dA v`` to
        ``Phi``.

        Give either the step ``delta_a, start[, end]`` or ``profile=(t, delta_a)``.

        Parameters
        ----------
        delta_a : float, optional
            Step size ``dA`` [-]. With the paper's values ``dA < -0.008`` outweighs the
            damping ``c`` and a strong record can make the plant diverge.
        start : float, optional
            Onset [s] of the step; required with `delta_a`.
        end : float, optional
            End [s] of the step, exclusive, > `start`. Omitted or None: the fault
            persists to the end of the record (``end = inf``).
        profile : tuple of (array_like, array_like), optional
            Knot times ``t`` [s] (finite, strictly increasing) and the fault size
            ``delta_a`` [-] at them, interpolated linearly and held beyond both ends.

        Returns
        -------
        Fault

        Raises
        ------
        ParameterError
            If both or neither of the step and the profile are given, `start` is missing,
            a value is not finite, or ``end <= start``.
        InputError
            If the profile's arrays are empty, differ in length, hold NaN or infinity, or
            its times are not strictly increasing.

        Examples
        --------
        >>> import mrfault as mf
        >>> mf.Fault.damping(delta_a=0.2, start=10.0, end=20.0).kind
        'damping'
        """
    @staticmethod
    def coil(start: float | None = None, end: float | None = None) -> Fault:
        """A coil or current-driver failure of the MR damper: from `start` the damper's
        effective voltage decays to 0 V (through the driver's lag) whatever is commanded.
        Acts only on a plant with a damper (``simulate(..., damper=...)``).

        Parameters
        ----------
        start : float
            Onset [s].
        end : float, optional
            End [s], exclusive, > `start`; omitted or None: to the end of the record.

        Returns
        -------
        Fault

        Raises
        ------
        ParameterError
            If `start` is missing or not finite, or ``end <= start``.

        Examples
        --------
        >>> import mrfault as mf
        >>> mf.Fault.coil(start=10.0).kind
        'coil'
        """
    @staticmethod
    def stuck_voltage(
        level: float, start: float | None = None, end: float | None = None
    ) -> Fault:
        """The MR damper's driver input stuck at `level` [V] from `start`, whatever is
        commanded (saturated to ``[0, V_max]``). Acts only on a plant with a damper.

        Parameters
        ----------
        level : float
            The stuck voltage [V], >= 0.
        start : float
            Onset [s].
        end : float, optional
            End [s], exclusive, > `start`; omitted or None: to the end of the record.

        Returns
        -------
        Fault

        Raises
        ------
        ParameterError
            If `level` is negative or not finite, `start` is missing or not finite, or
            ``end <= start``.

        Examples
        --------
        >>> import mrfault as mf
        >>> mf.Fault.stuck_voltage(1.5, start=10.0).delta_a_at(12.0)
        1.5
        """
    @property
    def kind(self) -> Literal["stiffness", "damping", "coil", "stuck_voltage"]:
        """Which term the fault perturbs: ``"stiffness"`` (7), ``"damping"`` (8), or the
        damper's voltage, ``"coil"`` or ``"stuck_voltage"``.
        """
    @overload
    def delta_a_at(self, t: float) -> float: ...
    @overload
    def delta_a_at(self, t: npt.ArrayLike) -> _FloatArray:
        """The fault size ``dA(t)`` [-] of eqs (7)-(8) at time(s) `t` [s].

        Parameters
        ----------
        t : float or array_like
            A time, or a 1-D array of times [s].

        Returns
        -------
        float or numpy.ndarray
            ``dA`` at `t`: a float for a scalar `t`, else an array of the same length.
            A step is ``delta_a`` on ``[start, end)`` and 0 elsewhere; a profile is
            interpolated linearly and held beyond its ends (also at ``t = +-inf``).

        Raises
        ------
        InputError
            If a time is NaN, or `t` is an array that is not 1-D.
        TypeError
            If `t` is not numeric.
        """
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...
    __hash__: None  # type: ignore[assignment]
    def __reduce__(self) -> tuple[object, tuple[object, ...]]: ...

@final
class Simulation:
    """The plant's signals on the integration grid ``t[k] = k dt``, as returned by
    :func:`simulate`. All arrays have the same length, ``len(sim)``.

    Attributes
    ----------
    t : numpy.ndarray
        Time [s].
    x : numpy.ndarray
        Displacement [m].
    v : numpy.ndarray
        Velocity [m/s].
    w : numpy.ndarray
        Bouc-Wen variable [-], eq (3).
    phi : numpy.ndarray
        Restoring force ``Phi`` [N], eq (2).
    f : numpy.ndarray
        Seismic force ``f = -m a_g`` [N], eq (1).
    delta_a : numpy.ndarray
        Fault size ``dA(t)`` [-], eqs (7)-(8); zero without a fault.
    voltage, u, damper_force : numpy.ndarray or None
        With a damper: the commanded voltage [V], the effective voltage at the damper [V]
        and its controllable force [N]; None otherwise.
    a_ground, a_base : numpy.ndarray
        The ground's and the isolated base slab's absolute accelerations [m/s^2]: what
        accelerometers record (without a superstructure ``a_base = -(c v + Phi) / m``,
        eq 1; ``a_ground = -f / m``).
    a_floors : numpy.ndarray or None
        With a :class:`Superstructure`: the floors' absolute accelerations [m/s^2], shape
        ``(len(t), storeys)``, storey 1 first; None otherwise.
    """
    @property
    def t(self) -> _FloatArray:
        """Time [s]."""
    @property
    def x(self) -> _FloatArray:
        """Displacement ``x`` [m]."""
    @property
    def v(self) -> _FloatArray:
        """Velocity ``v`` [m/s]."""
    @property
    def w(self) -> _FloatArray:
        """Bouc-Wen variable ``w`` [-], eq (3)."""
    @property
    def phi(self) -> _FloatArray:
        """Restoring force ``Phi`` [N], eq (2)."""
    @property
    def f(self) -> _FloatArray:
        """Seismic force ``f = -m a_g`` [N], eq (1)."""
    @property
    def delta_a(self) -> _FloatArray:
        """Fault size ``dA(t)`` [-], eqs (7)-(8)."""
    @property
    def voltage(self) -> _FloatArray | None:
        """Commanded voltage ``V`` [V] (after saturation); None without a damper."""
    @property
    def u(self) -> _FloatArray | None:
        """Effective voltage ``u`` at the damper [V]; None without a damper."""
    @property
    def damper_force(self) -> _FloatArray | None:
        """The damper's controllable force ``u (alpha_b w + c0_b v)`` [N]; None without a
        damper.
        """
    @property
    def a_ground(self) -> _FloatArray:
        """Absolute ground acceleration [m/s^2]."""
    @property
    def a_base(self) -> _FloatArray:
        """Absolute acceleration of the isolated base slab [m/s^2]."""
    @property
    def a_floors(self) -> _FloatArray | None:
        """Absolute floor accelerations [m/s^2], ``(len(t), storeys)``; None without a
        superstructure.
        """
    def __len__(self) -> int: ...

@final
class Superstructure:
    """The storeys above the isolated base slab: a shear building of masses on storey springs
    and stiffness-proportional dashpots.

    The isolated total stays ``params.m``: the base slab's mass is ``params.m`` minus the
    storeys' (:func:`simulate` refuses storeys weighing ``params.m`` or more). Damping is
    ``c_i = (2 zeta / omega_1) k_i``: `damping_ratio` at the fixed-base fundamental mode,
    the higher modes more damped.

    Parameters
    ----------
    masses : array_like
        Storey masses [kg], storey 1 (above the slab) first; 1 to 16 storeys.
    stiffness : array_like
        Storey stiffnesses [N/m], as many; ``stiffness[0]`` joins the slab to storey 1.
    damping_ratio : float, default 0.05
        Damping ratio of the fixed-base fundamental mode, in ``[0, 1)``.

    Raises
    ------
    InputError
        If `masses` or `stiffness` is empty, longer than 16, of different lengths, or has
        a value that is not finite and > 0.
    ParameterError
        If `damping_ratio` is out of range.

    Examples
    --------
    >>> import mrfault as mf
    >>> s = mf.Superstructure.uniform()          # the default test building
    >>> s.storeys, round(s.fixed_base_periods[0], 6)
    (5, 0.5)
    """
    def __new__(
        cls, *, masses: npt.ArrayLike, stiffness: npt.ArrayLike, damping_ratio: float = 0.05
    ) -> Superstructure: ...
    @staticmethod
    def uniform(
        *,
        storeys: int = 5,
        period: float = 0.5,
        damping_ratio: float = 0.05,
        params: IsolatorParams | None = None,
    ) -> Superstructure:
        """A uniform building: `storeys` equal storeys on equal springs, the slab and each
        storey ``params.m / (storeys + 1)``, the springs giving the fixed-base fundamental
        `period`. The defaults are the test building of docs/sensors.md.

        Parameters
        ----------
        storeys : int, default 5
            Storeys above the slab, 1 to 16.
        period : float, default 0.5
            Fixed-base fundamental period [s].
        damping_ratio : float, default 0.05
            Damping ratio of that mode.
        params : IsolatorParams, optional
            Whose ``m`` is the isolated total (the paper's if omitted).

        Returns
        -------
        Superstructure

        Raises
        ------
        InputError
            If `storeys` is 0 or more than 16.
        ParameterError
            If `period` or `damping_ratio` is out of range.
        """
    @property
    def masses(self) -> list[float]:
        """Storey masses [kg]."""
    @property
    def stiffness(self) -> list[float]:
        """Storey stiffnesses [N/m]."""
    @property
    def damping_ratio(self) -> float:
        """Damping ratio of the fixed-base fundamental mode."""
    @property
    def damping(self) -> list[float]:
        """Storey dashpots ``c_i`` [N s/m]."""
    @property
    def storeys(self) -> int:
        """Storeys above the slab."""
    @property
    def fixed_base_periods(self) -> list[float]:
        """Fixed-base natural periods [s], longest first."""
    def detector_masses(self, params: IsolatorParams | None = None) -> list[float]:
        """``masses`` for :func:`detect` with floor accelerations: ``[base slab, storey 1,
        ...]``, the slab ``params.m`` minus the storeys.

        Parameters
        ----------
        params : IsolatorParams, optional
            Whose ``m`` is the isolated total (the paper's if omitted).

        Returns
        -------
        list of float
        """
    def __getnewargs_ex__(self) -> tuple[tuple[()], dict[str, object]]: ...

@final
class MRDamper:
    """The semi-active MR damper of the isolation system: the paper's Bouc-Wen element with
    the voltage-dependent force coefficients of Spencer, Dyke, Sain & Carlson (1997) and
    their current driver's lag (docs/mr_damper.md).

    ::

        (D1)  Phi = alpha0 kappa x + (alpha_a + alpha_b u) w + c0_b u v
        (D4)  u' = -eta (u - V),        V commanded, saturated to [0, v_max]

    with ``alpha_a = (1 - alpha0) D kappa`` and the structure's ``c`` the 0 V values (the
    paper's passive isolator), ``u`` the effective voltage.

    Parameters
    ----------
    params : IsolatorParams, optional
        The isolator the damper is scaled to (the paper's if omitted): the defaults of
        `alpha_b` and `c0_b` are Spencer's prototype scaled to it.
    alpha_b : float, optional
        Hysteretic force coefficient per volt [N/V], >= 0; default ``alpha_a / v_max``
        (6.4e5 N/V for the paper's isolator).
    c0_b : float, optional
        Viscous coefficient per volt [N s/(m V)], >= 0; default Spencer's ``c0_b``
        scaled (5.9e5 N s/(m V) for the paper's isolator).
    eta : float, default 190.0
        The current driver's rate [1/s], > 0 (Spencer et al. 1997).
    v_max : float, default 2.25
        Largest commanded voltage [V], >= 0 (Dyke et al. 1996).

    Raises
    ------
    ParameterError
        If a value is not finite or out of its range.

    Examples
    --------
    >>> import mrfault as mf
    >>> d = mf.MRDamper()
    >>> d.v_max, d.eta
    (2.25, 190.0)
    >>> round(d.alpha_b)
    640000
    """
    def __new__(
        cls,
        *,
        params: IsolatorParams | None = None,
        alpha_b: float | None = None,
        c0_b: float | None = None,
        eta: float = 190.0,
        v_max: float = 2.25,
    ) -> MRDamper: ...
    @property
    def alpha_b(self) -> float:
        """Hysteretic force coefficient per volt ``alpha_b`` [N/V]."""
    @property
    def c0_b(self) -> float:
        """Viscous coefficient per volt ``c0_b`` [N s/(m V)]."""
    @property
    def eta(self) -> float:
        """The current driver's rate ``eta`` [1/s]."""
    @property
    def v_max(self) -> float:
        """Largest commanded voltage [V]."""
    @property
    def params(self) -> IsolatorParams:
        """The isolator it is part of."""
    def respond(
        self, t: npt.ArrayLike, x: npt.ArrayLike, v: npt.ArrayLike, voltage: npt.ArrayLike
    ) -> tuple[_FloatArray, _FloatArray, _FloatArray]:
        """The force (D1) under a prescribed motion, e.g. a sinusoidal force-velocity test.

        Parameters
        ----------
        t : array_like
            Uniform times [s] from 0.
        x, v : array_like
            Displacement [m] and velocity [m/s] at `t` (``v`` linear between samples
            drives ``w``, eq 3, from 0).
        voltage : array_like
            Commanded voltage at `t` [V] (saturated, held over each interval, through the
            driver's lag from 0 V).

        Returns
        -------
        tuple of numpy.ndarray
            ``(force, u, w)``: ``Phi`` [N], the effective voltage [V] and ``w`` [-].

        Raises
        ------
        InputError
            If the arrays differ in length, hold NaN or infinity, or `t` is not uniform.
        """
    def held_command(
        self, voltage: npt.ArrayLike, every: int, dt: float = 1e-3
    ) -> _FloatArray:
        """The command to log when the controller runs `every` times faster than the
        monitor samples.

        Logging every `every`-th command of a faster controller makes the detector rebuild
        a wrong effective voltage at each switch, which it reads as a bearing fault (13
        false alarms per hour for a 1 kHz controller logged at 200 Hz). This gives, for
        each logged interval, the single command that, held over it, takes the driver
        (D4) where the controller's own commands take it: ``(u[k+1] - d u[k]) / (1 - d)``
        with ``d = exp(-eta every dt)``, a weighted mean of the commands inside. Pass it as
        ``u=`` to :func:`detect` or :class:`Monitor` with the samples logged at
        ``every * dt``.

        Parameters
        ----------
        voltage : array_like
            The controller's commanded voltages [V], one per `dt` (saturated to
            ``[0, v_max]``, as the driver does).
        every : int
            Controller steps per logged sample, >= 1.
        dt : float, default 1e-3
            The controller's step [s], > 0.

        Returns
        -------
        numpy.ndarray
            One command per logged sample (``ceil(len(voltage) / every)``); a last,
            incomplete interval repeats the one before.

        Raises
        ------
        ParameterError
            If `every` < 1 or `dt` is not finite and > 0.
        InputError
            If `voltage` is empty or holds NaN or infinity.
        """
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...
    __hash__: None  # type: ignore[assignment]

@final
class SensorNoise:
    """Sensors that measure the displacement, velocity and restoring force of a
    :class:`Simulation` as real ones would: white Gaussian noise, a constant bias and the
    rounding of an ADC, per channel, from a seed.

    Each channel (``x`` [m], ``v`` [m/s], ``phi`` [N]) measures sample ``k`` of its signal
    ``s`` as

    ::

        s_meas[k] = step * round((s[k] + sigma * n[k] + bias) / step)

    evaluated in that order, where ``n[k]`` is the ``k``-th standard normal of the
    channel's own stream and ``round`` goes to the nearest integer, ties to even (as
    ``numpy.round``); a zero ``step`` means no rounding. The measured signals feed
    :func:`detect` or a :class:`Monitor` as the plant's ``x, v, Phi`` of eqs (9)-(16) would.

    Parameters
    ----------
    x : float, default 0.0
        Standard deviation of the displacement noise [m], >= 0 (0.1 mm, ``1e-4``, for a
        good LVDT).
    v : float, default 0.0
        Standard deviation of the velocity noise [m/s], >= 0 (``1e-3`` for a velocity
        transducer).
    phi : float, default 0.0
        Standard deviation of the force noise [N], >= 0 (``1e3`` for a load cell at 0.1 %
        of a 1 MN range).
    seed : int, default 0
        Seed of the three noise streams, an integer in ``[0, 2**64 - 1]``.
    x_bias, v_bias, phi_bias : float, default 0.0
        Constant offset of each channel [its unit], finite.
    x_step, v_step, phi_step : float, default 0.0
        Resolution of each channel's ADC [its unit], >= 0: the measured value is the
        nearest multiple of it; 0 for none.
    a : float, default 0.0
        Standard deviation of every accelerometer's white noise [m/s^2], >= 0, each
        accelerometer its own stream (:meth:`accelerations`).

    Raises
    ------
    ParameterError
        If a standard deviation or step is negative or not finite, a bias is not finite,
        or `seed` is outside ``[0, 2**64 - 1]``; the message names the argument.
    TypeError
        If a value is not a real number (`seed`: not an int), naming the argument.

    See Also
    --------
    simulate : the plant whose signals these sensors measure.

    Notes
    -----
    **Streams.** The seed feeds a SplitMix64 sequence whose first four words are the
    xoshiro256++ state of the ``x`` channel, the next four that of ``v`` and the next four
    that of ``phi``; normals come from Marsaglia's polar method. Each channel consumes its
    own stream only, so the noise on ``x`` is the same whatever ``v`` and ``phi`` are set
    to. The numbers are bit-identical on every run and platform (integer arithmetic and
    correctly rounded floating-point operations only; the logarithm is computed from them
    too, not taken from the C library).

    **Each call starts from the seed**: :meth:`apply` twice on the same signals gives the
    same measurements. For independent realisations use different seeds.

    **Pass-through.** A channel with zero noise, bias and step returns its input bit for
    bit; NaN samples (dropouts) stay NaN whatever the settings.

    Instances are immutable, compare and hash by value, and pickle.

    Examples
    --------
    >>> import numpy as np, mrfault as mf
    >>> noise = mf.SensorNoise(x=1e-4, v=1e-3, phi=1e3, seed=0, phi_step=100.0)
    >>> zeros = np.zeros(100_000)
    >>> x, v, phi = noise.apply_arrays(zeros, zeros, zeros)
    >>> round(float(x.std()) / 1e-4, 2), bool(np.all(phi % 100.0 == 0.0))
    (1.0, True)
    """
    def __new__(
        cls,
        *,
        x: float = 0.0,
        v: float = 0.0,
        phi: float = 0.0,
        seed: int = 0,
        x_bias: float = 0.0,
        v_bias: float = 0.0,
        phi_bias: float = 0.0,
        x_step: float = 0.0,
        v_step: float = 0.0,
        phi_step: float = 0.0,
        a: float = 0.0,
    ) -> SensorNoise: ...
    @property
    def a(self) -> float:
        """Standard deviation of every accelerometer's noise [m/s^2]."""
    def accelerations(
        self, sim: Simulation
    ) -> tuple[_FloatArray, _FloatArray, _FloatArray | None]:
        """The accelerations of a simulation as its accelerometers measure them: white
        noise of standard deviation `a` on each, each accelerometer its own stream of the
        seed (after those of ``x``, ``v``, ``phi``: the ground's, the base slab's, then
        floor 1's, 2's, ...), so that they are independent of each other and of the other
        channels. Each call starts from the seed.

        Parameters
        ----------
        sim : Simulation
            From :func:`simulate` (with a :class:`Superstructure` for floors).

        Returns
        -------
        tuple
            ``(a_ground, a_base, a_floors)``, new float64 arrays; `a_floors` of shape
            ``(len(sim), storeys)`` or None without a superstructure.

        Raises
        ------
        TypeError
            If `sim` is not a :class:`Simulation`.
        """
    def apply_accelerometer(self, values: npt.ArrayLike, index: int) -> _FloatArray:
        """One accelerometer's record measured: white noise of standard deviation `a` from
        the stream of accelerometer `index` (0 the ground, 1 the base slab, ``1 + i`` floor
        ``i``), as :meth:`accelerations` draws it.

        Parameters
        ----------
        values : array_like
            The accelerometer's true signal [m/s^2], 1-D.
        index : int
            The accelerometer.

        Returns
        -------
        numpy.ndarray

        Raises
        ------
        InputError
            If `values` is not 1-D.
        """
    @property
    def x(self) -> float:
        """Standard deviation of the displacement noise [m]."""
    @property
    def v(self) -> float:
        """Standard deviation of the velocity noise [m/s]."""
    @property
    def phi(self) -> float:
        """Standard deviation of the force noise [N]."""
    @property
    def seed(self) -> int:
        """Seed of the three noise streams."""
    @property
    def x_bias(self) -> float:
        """Constant offset of the displacement [m]."""
    @property
    def v_bias(self) -> float:
        """Constant offset of the velocity [m/s]."""
    @property
    def phi_bias(self) -> float:
        """Constant offset of the force [N]."""
    @property
    def x_step(self) -> float:
        """Resolution of the displacement [m] (0: not quantised)."""
    @property
    def v_step(self) -> float:
        """Resolution of the velocity [m/s] (0: not quantised)."""
    @property
    def phi_step(self) -> float:
        """Resolution of the force [N] (0: not quantised)."""
    def apply(self, sim: Simulation) -> tuple[_FloatArray, _FloatArray, _FloatArray]:
        """The simulation's ``x, v, phi`` as these sensors measure them, at every sample.

        Parameters
        ----------
        sim : Simulation
            The plant's signals, from :func:`simulate`.

        Returns
        -------
        tuple of numpy.ndarray
            ``(x, v, phi)``, new float64 arrays of ``len(sim)`` samples (``sim.t`` is
            their time). The streams start from the seed at every call.

        Raises
        ------
        TypeError
            If `sim` is not a :class:`Simulation`.

        See Also
        --------
        measure : the same, decimated, with the time stamps.
        """
    def apply_arrays(
        self, x: npt.ArrayLike, v: npt.ArrayLike, phi: npt.ArrayLike
    ) -> tuple[_FloatArray, _FloatArray, _FloatArray]:
        """Measured signals of any record of ``x, v, phi``, as :meth:`apply` gives for a
        :class:`Simulation`.

        Parameters
        ----------
        x : array_like
            Displacement [m], 1-D.
        v : array_like
            Velocity [m/s], 1-D, as long as `x`.
        phi : array_like
            Restoring force [N], 1-D, as long as `x`.

        Returns
        -------
        tuple of numpy.ndarray
            ``(x, v, phi)`` measured, new float64 arrays. Non-finite samples stay
            non-finite.

        Raises
        ------
        InputError
            If an array is not 1-D, or `v` or `phi` differs in length from `x` (naming it).
        TypeError
            If an array is not numeric, naming it.
        """
    def measure(
        self, sim: Simulation, *, every: int = 1
    ) -> tuple[_FloatArray, _FloatArray, _FloatArray, _FloatArray]:
        """The simulation as sensors sampling every `every`-th step measure it, with the
        time stamps: ``every=5`` turns a 1 kHz simulation into 200 Hz measurements,
        ``every=10`` into 100 Hz.

        The record is decimated, then measured: sample ``i`` is ``sim``'s sample
        ``i * every`` with the ``i``-th noise of the streams, so
        ``noise.measure(sim, every=5)[1:]`` equals
        ``noise.apply_arrays(sim.x[::5], sim.v[::5], sim.phi[::5])``, and ``every=1``
        gives ``(sim.t, *noise.apply(sim))``. There is no anti-alias filter: a sensor
        takes the instantaneous value.

        Parameters
        ----------
        sim : Simulation
            The plant's signals, from :func:`simulate`.
        every : int, default 1
            Decimation factor, >= 1: keep samples ``0, every, 2 every, ...``.

        Returns
        -------
        tuple of numpy.ndarray
            ``(t, x, v, phi)``, new float64 arrays of ``ceil(len(sim) / every)`` samples;
            ``t`` is ``sim.t[::every]``.

        Raises
        ------
        ParameterError
            If `every` is below 1.
        TypeError
            If `sim` is not a :class:`Simulation` or `every` not an int.
        """
    def to_dict(self) -> dict[str, float]:
        """The settings as a dict ``{name: value}`` in the constructor's order (``seed`` an
        int, the rest floats); the inverse of :meth:`from_dict`, and
        ``SensorNoise(**n.to_dict()) == n``.

        Returns
        -------
        dict[str, float]
            ``x, v, phi, seed, x_bias, v_bias, phi_bias, x_step, v_step, phi_step``.
        """
    @classmethod
    def from_dict(cls, d: Mapping[str, float], *, strict: bool = False) -> SensorNoise:
        """Settings from a mapping ``{name: value}`` such as :meth:`to_dict` returns or a
        JSON object holds.

        Parameters
        ----------
        d : Mapping[str, float]
            Values by the constructor's keyword names. A missing name takes its default
            (no noise, no bias, no quantisation, seed 0), unless `strict`.
        strict : bool, default False
            Require every name to be present.

        Returns
        -------
        SensorNoise

        Raises
        ------
        ParameterError
            For a name that is not a setting (naming it), a missing name when `strict`, or
            a value out of range.
        TypeError
            If `d` is not a mapping, a value is not a number, or the seed not an int.
        """
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...
    def __getnewargs_ex__(self) -> tuple[tuple[()], dict[str, float]]: ...

@final
class Detection:
    """Every signal of the offline detector at every sample, as returned by :func:`detect`.
    All arrays have the length of the input, ``len(res)``.

    Attributes
    ----------
    t : numpy.ndarray
        Time [s] (a copy of the input).
    f_hat : numpy.ndarray
        Seismic force estimate ``f_hat = z + x + k2 m v`` [N], eq (11).
    y_hat : numpy.ndarray
        Filtered velocity [m/s], state of eq (9).
    y_hat_dot : numpy.ndarray
        Acceleration estimate ``y_hat'`` [m/s^2], eq (9).
    x_h, y_h, w_h : numpy.ndarray
        Healthy-model displacement [m], velocity [m/s] and Bouc-Wen variable [-],
        eqs (13)-(15).
    w_hat : numpy.ndarray
        ``w_hat = (Phi - alpha0 kappa x) / ((1 - alpha0) D kappa)`` [-], eq (2) inverted.
    w_hat_dot : numpy.ndarray
        ``d/dt w_hat`` [1/s] from the not-a-knot cubic spline through all samples.
    w_h_dot : numpy.ndarray
        Healthy-model rate ``w_h'`` [1/s], eq (15).
    residual : numpy.ndarray
        ``r = K (w_hat' - w_h')`` [1/s], eq (16).
    u, u_hat, u_expected : numpy.ndarray or None
        With a damper: the effective voltage the detector assumed, the voltage the damper
        acted with as its voltage test estimates it, and the one it should have acted
        with under the same weights [V]; None otherwise.
    smoothed_residual : numpy.ndarray
        The decision stage's regressed signal after its smoothing [1/s]: the equation
        error ``K (w_hat' - h(v, w_hat)/D)`` (or ``r``) through the low-pass, near zero when
        healthy and readable with noisy sensors (NaN where a dropout was bridged).
    valid : numpy.ndarray of bool
        Whether the residual's differentiator window was free of dropouts.
    stiffness, damping : numpy.ndarray
        Estimated fault sizes ``dA`` [-] of the decision stage (NaN while undetermined).
    verdict : numpy.ndarray of int8
        Verdict codes (``mf.Verdict(res.verdict[i])``): -1 undetermined, 0 healthy,
        1 stiffness, 2 damping (with a damper also 3 coil, 4 stuck voltage; with
        ``stage="glr"`` 5 fault; with the redundant set 6 sensor).
    alarm : numpy.ndarray of bool
        Whether the verdict names a fault.
    events : list of Alarm
        The alarm events (the last may still be open, ``end`` None).
    dropped : int
        Samples that were dropouts (non-finite), bridged as in the streaming Monitor.
    """
    @property
    def t(self) -> _FloatArray:
        """Time [s]."""
    @property
    def f_hat(self) -> _FloatArray:
        """Seismic force estimate ``f_hat`` [N], eq (11)."""
    @property
    def y_hat(self) -> _FloatArray:
        """Filtered velocity ``y_hat`` [m/s], eq (9)."""
    @property
    def y_hat_dot(self) -> _FloatArray:
        """Acceleration estimate ``y_hat'`` [m/s^2], eq (9)."""
    @property
    def x_h(self) -> _FloatArray:
        """Healthy-model displacement ``x_h`` [m], eq (13)."""
    @property
    def y_h(self) -> _FloatArray:
        """Healthy-model velocity ``y_h`` [m/s], eq (14)."""
    @property
    def w_h(self) -> _FloatArray:
        """Healthy-model Bouc-Wen variable ``w_h`` [-], eq (15)."""
    @property
    def w_hat(self) -> _FloatArray:
        """``w_hat = (Phi - alpha0 kappa x) / ((1 - alpha0) D kappa)`` [-], eq (2) inverted."""
    @property
    def w_hat_dot(self) -> _FloatArray:
        """Spline derivative of ``w_hat`` [1/s], used in eq (16)."""
    @property
    def w_h_dot(self) -> _FloatArray:
        """Healthy-model rate ``w_h'`` [1/s], eq (15)."""
    @property
    def residual(self) -> _FloatArray:
        """Residual ``r = K (w_hat' - w_h')`` [1/s], eq (16)."""
    @property
    def smoothed_residual(self) -> _FloatArray:
        """The decision stage's smoothed regressed signal [1/s] (NaN where not taken in)."""
    @property
    def valid(self) -> npt.NDArray[np.bool_]:
        """Whether the residual's differentiator window was free of dropouts."""
    @property
    def stiffness(self) -> _FloatArray:
        """Estimated stiffness fault size ``dA`` [-] (NaN while undetermined)."""
    @property
    def damping(self) -> _FloatArray:
        """Estimated damping fault size ``dA`` [-] (NaN while undetermined)."""
    @property
    def verdict(self) -> npt.NDArray[np.int8]:
        """Verdict codes, see :class:`mrfault.Verdict`."""
    @property
    def alarm(self) -> npt.NDArray[np.bool_]:
        """Whether the verdict names a fault."""
    @property
    def events(self) -> list[Alarm]:
        """The alarm events."""
    @property
    def dropped(self) -> int:
        """Samples that were dropouts (non-finite), bridged as in the streaming Monitor."""
    @property
    def u(self) -> _FloatArray | None:
        """With a damper: the effective voltage the detector assumed [V]; None otherwise."""
    @property
    def u_hat(self) -> _FloatArray | None:
        """With a damper: the voltage test's estimate of the voltage the damper acted with
        [V] (NaN while undetermined); None otherwise.
        """
    @property
    def u_expected(self) -> _FloatArray | None:
        """With a damper: the voltage it should have acted with, under the voltage test's
        weights [V]; None otherwise.
        """
    def __len__(self) -> int: ...

@final
class Alarm:
    """One alarm: a fault of one kind from its onset to its clearing.

    Attributes
    ----------
    kind : Verdict
        ``Verdict.STIFFNESS``, ``Verdict.DAMPING``, ``Verdict.COIL``,
        ``Verdict.STUCK_VOLTAGE``, or ``Verdict.FAULT`` (a change whose kind the
        ``stage="glr"`` decision has not named yet).
    start : float
        The fault's onset [s] as the decision stage estimates it: the first sample with
        this verdict less the time its evidence took to accumulate, so earlier than
        ``raised``, sometimes by seconds.
    raised : float
        Time [s] of the first sample with this verdict: when the alarm was raised. Score
        an alarm against a known onset by this, not by ``start``.
    end : float or None
        Time [s] of the first sample without it; None while the alarm is open.
    delta_a : float
        Estimated fault size ``dA`` of this kind at the event's last alarm sample; for a
        ``SENSOR`` alarm the named sensor's relative gain change (0.02: reads 2 % high).
    ci : tuple of float
        ``delta_a -+ 1.96`` standard errors of the least-squares estimate (computed as if
        the residual's misfit were white, so narrower than the truth).
    sensor : str or None
        The channel a ``SENSOR`` alarm names (``"phi"``: the load cell, ``"a_base"``: the
        base accelerometer, or with floors the acceleration path); None for the
        isolator's alarms.

    Alarms pickle, and compare equal when every field is (a NaN size equals a NaN size:
    two copies of one event are equal). ``Alarm(kind, start, raised, end, delta_a, ci,
    sensor=None)`` builds one from its fields (for a restored list, or a test).
    """
    def __new__(
        cls,
        kind: int,
        start: float,
        raised: float,
        end: float | None,
        delta_a: float,
        ci: tuple[float, float],
        sensor: str | None = None,
    ) -> Alarm: ...
    def to_dict(self) -> dict[str, str | float | None]:
        """The event as a plain dict, the columns of the service's ``events`` table:
        ``kind`` (lower-case name, ``"stiffness"``, ...), ``start``, ``raised``, ``end``
        (None while open), ``delta_a``, ``ci_low``, ``ci_high``, ``sensor`` (the channel
        of a ``SENSOR`` alarm, else None).

        Returns
        -------
        dict
            The fields by name.
        """
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...
    __hash__: None  # type: ignore[assignment]
    def __reduce__(self) -> tuple[object, tuple[object, ...]]: ...
    @property
    def kind(self) -> Verdict:
        """The fault's kind."""
    @property
    def start(self) -> float:
        """Onset [s]."""
    @property
    def raised(self) -> float:
        """When the alarm was raised [s]."""
    @property
    def end(self) -> float | None:
        """When it cleared [s], None while open."""
    @property
    def delta_a(self) -> float:
        """Estimated fault size."""
    @property
    def ci(self) -> tuple[float, float]:
        """The size's 95 % interval."""
    @property
    def sensor(self) -> str | None:
        """The channel a ``SENSOR`` alarm names, None for the isolator's alarms."""

@final
class Step:
    """What the :class:`Monitor` decided about one sample (``Monitor.update``).

    Attributes
    ----------
    t : float
        Time [s] of the sample described, ``index * dt`` from the first sample.
    index : int
        Its index (0 for the first sample given to the monitor).
    residual : float
        ``r = K (w_hat' - w_h')`` [1/s], eq (16).
    smoothed_residual : float
        The decision stage's regressed signal after its low-pass [1/s], as
        ``Detection.smoothed_residual`` (NaN where the sample was not taken in).
    valid : bool
        Whether the residual's differentiator window was free of dropouts.
    stiffness, damping : float
        Estimated fault sizes ``dA`` [-] (NaN while undetermined).
    verdict : Verdict
        The verdict.
    alarm : bool
        Whether the verdict names a fault.
    u, u_hat, u_expected : float or None
        With a damper: the effective voltage the detector assumed, the voltage the damper
        acts with as the voltage test estimates it (NaN while undetermined), and the one it
        should act with [V], as ``Detection.u``, ``u_hat``, ``u_expected``; None without.
    """
    @property
    def t(self) -> float: ...
    @property
    def index(self) -> int: ...
    @property
    def residual(self) -> float: ...
    @property
    def smoothed_residual(self) -> float: ...
    @property
    def valid(self) -> bool: ...
    @property
    def stiffness(self) -> float: ...
    @property
    def damping(self) -> float: ...
    @property
    def verdict(self) -> Verdict: ...
    @property
    def alarm(self) -> bool: ...
    @property
    def u(self) -> float | None: ...
    @property
    def u_hat(self) -> float | None: ...
    @property
    def u_expected(self) -> float | None: ...

@final
class Monitor:
    """The fault monitor for data-acquisition loops: samples in, decisions out.

    The paper's detector (observer, healthy model, cubic-spline residual, eqs 9-16) feeds
    a least-squares fault estimator built from the detector's own ``dt``, ``K`` and ``D``
    (so the two cannot disagree), whose verdicts form alarm events. The decision about
    sample ``k`` comes ``lag`` samples later. A non-finite sample is a dropout: held, then
    bridged by interpolation, its residuals flagged invalid and left out of the estimate.
    Nothing is allocated per sample in the core.

    Parameters
    ----------
    params : IsolatorParams, optional
        The model of the structure; the paper's values if omitted.
    gains : DetectorGains, optional
        ``k1, k2, K``; the paper's values if omitted.
    dt : float, default 1e-3
        Sampling step [s].
    lag : int, default 20
        Samples between an input and its decision, in ``[3, 50]``.
    memory : float, default 0.3
        Forgetting time constant [s] of the fault-size least squares.
    threshold : float or (float, float) or mapping, optional
        Alarm threshold on ``|dA|``: one number for both kinds, a pair
        ``(stiffness, damping)``, or a mapping with those keys (``calibrate``'s
        ``thresholds``). Default 0.025; 0.05 for the accelerometers-only `channels`
        (their integrated ``x`` carries millimetres of slow error, docs/sensors.md).
    min_velocity : float, optional
        Least rms velocity [m/s] over the memory for any estimate. Default 0.01; 0.03
        for the lab `channels` (``x, phi``: ``v`` derived), 0.05 for accelerometers
        only.
    smoothing : float, default 3.0
        Cut-off [Hz] of the low-pass applied alike to the regressed signal and its
        regressors (below the Nyquist rate ``1/(2 dt)``).
    warmup : float, default 0.5
        Seconds of determined estimates before the first verdict.
    confirm : float, default 0.05
        The sequential test's ceiling in seconds: a size at 1.5 times the threshold
        fills it in this long, a size back at zero empties it in twice as long.
    regression : {"equation-error", "paper"}, default "equation-error"
        What the sizes are regressed from: the hysteresis law on the measured ``w_hat``,
        or the paper's residual (eq 16).
    acceleration : {"velocity", "observer"}, default "velocity"
        The damping regressor's ``v'``: the derivative of the smoothed measured velocity,
        or the observer's ``y_hat'`` (eq 9), smoothed.
    stage : {"sequential", "glr"}, default "sequential"
        The decision stage: the smoothed equation error with its sequential test, or the
        window-limited GLR on the integrated equation, which needs no derivative, raises
        ``Verdict.FAULT`` first and names the kind when the data separate the two
        (docs/decision-stages.md). The GLR reads `min_velocity` and `warmup` and
        ignores the sequential test's other options; it takes no `damper`.
    false_alarm_interval : float, default 3.15e7
        ``stage="glr"``: the mean time [s] between false alarms its thresholds guarantee
        at least (one year by default), > 1.
    baseline : {"model", "learned"}, default "model"
        ``stage="glr"``: test against the model, or first learn the building's own
        healthy sizes from the shaking seen (verdict undetermined until learned) and
        test for a change of more than 0.01 from them.
    damper : MRDamper, optional
        The isolator's semi-active damper (its `params` must be the monitor's): each
        sample then comes with its commanded voltage, ``update(x, v, phi, u=V)``, the
        detector runs on the equivalent passive force, and the voltage test's coil
        (``Verdict.COIL``) and stuck-voltage (``Verdict.STUCK_VOLTAGE``) verdicts are merged
        with the bearing's on the same sample (docs/mr_damper.md, "Streaming").
    max_events : int, default 1024
        Closed alarm events kept, the most recent; older ones are let go and counted
        (``discarded_events``), so that a monitor running for years holds bounded memory.
        At most 2**20. Checkpoints and pickles carry the events kept and the open one.

    channels : sequence of str, optional
        The sensors each sample comes with (docs/sensors.md): ``("x", "v", "phi")`` (the
        paper's set, the default), ``("x", "phi")`` (lab: ``v`` derived over a centred
        window, which delays the decisions by ``lookahead`` more samples),
        ``("x", "a_base", "a_ground")`` (building: ``Phi = -m a_base - c v``),
        ``("a_base", "a_ground")`` (accelerometers only); add ``"a_floors"`` with
        `masses` for a building's floors. :meth:`update` then takes them by keyword.
    masses : sequence of float, optional
        With ``"a_floors"``: ``[base slab, storey 1, ...]`` [kg], summing to ``params.m``
        within a relative 1e-6.
    lookahead : int, optional
        The lab set's derivative half-window in samples (default 20 ms, at most `lag`).

    Raises
    ------
    ParameterError
        For an option out of its bounds (named, with the bound).
    InputError
        For `channels` that are no sensor set, or `masses` that do not fit them.

    Examples
    --------
    >>> import mrfault as mf
    >>> mon = mf.Monitor(dt=1e-3)
    >>> mon.update(0.0, 0.0, 0.0) is None   # warming up for `lag` samples
    True
    """
    def __new__(
        cls,
        *,
        params: IsolatorParams | None = None,
        gains: DetectorGains | None = None,
        dt: float = 1e-3,
        lag: int = 20,
        memory: float = 0.3,
        threshold: _Threshold | None = None,
        min_velocity: float | None = None,
        smoothing: float = 3.0,
        warmup: float = 0.5,
        confirm: float = 0.05,
        regression: Literal["equation-error", "paper"] | None = None,
        acceleration: Literal["velocity", "observer"] | None = None,
        stage: Literal["sequential", "glr"] | None = None,
        false_alarm_interval: float = 3.15e7,
        baseline: Literal["model", "learned"] | None = None,
        damper: MRDamper | None = None,
        max_events: int = 1024,
        channels: Sequence[str] | None = None,
        masses: Sequence[float] | None = None,
        lookahead: int | None = None,
    ) -> Monitor: ...
    @property
    def sensor_set(self) -> str:
        """The sensor set: ``"paper"``, ``"lab"``, ``"building"`` or ``"accelerometers"``."""
    @property
    def lag(self) -> int:
        """Samples between an input and its decision (the detector's lag plus the sensor
        front end's look-ahead).
        """
    @property
    def dt(self) -> float:
        """The sampling step [s]."""
    @property
    def substeps(self) -> int:
        """RK4 steps the observer and healthy model take per sampling interval:
        ``ceil(max(k1, k2) dt / 0.5)``, 1 for the paper's gains at 1 kHz, 8 at 100 Hz.
        """
    @property
    def samples_seen(self) -> int:
        """Samples taken in since construction or the last reset."""
    @property
    def dropped_samples(self) -> int:
        """Samples that arrived with a non-finite value (dropouts)."""
    @property
    def params(self) -> IsolatorParams:
        """The model of the structure it was built with."""
    @property
    def gains(self) -> DetectorGains:
        """The gains it was built with."""
    @property
    def damper(self) -> MRDamper | None:
        """The damper it was built with, or None for a passive isolator."""
    @property
    def events(self) -> list[Alarm]:
        """The alarm events, oldest first: the most recent ``max_events`` closed ones, then
        the open one if any (a new list of :class:`Alarm`).
        """
    @property
    def thresholds(self) -> tuple[float, float] | None:
        """The alarm thresholds on ``|dA|`` it decides with, ``(stiffness, damping)``; None
        with ``stage="glr"``, whose threshold is on a likelihood ratio, not on a size.
        """
    def set_thresholds(self, threshold: _Threshold) -> None:
        """Change the alarm thresholds in place, from the next sample on: the detector, the
        decision stage's state and an open alarm go on (nothing warms up again); a
        checkpoint taken afterwards holds the new thresholds.

        Parameters
        ----------
        threshold : float or (float, float) or mapping
            As the constructor's `threshold`: one number for both kinds, a pair
            ``(stiffness, damping)``, or a mapping with those keys (a calibration's
            ``thresholds``).

        Raises
        ------
        ParameterError
            For a threshold that is not finite and > 0 (named; the thresholds are then
            unchanged), or with ``stage="glr"``, whose threshold is on a likelihood ratio.
        TypeError
            For a `threshold` of none of those forms.
        """
    @property
    def max_events(self) -> int:
        """How many closed events it keeps at most."""
    @property
    def discarded_events(self) -> int:
        """How many closed events were let go to keep ``max_events``."""
    @property
    def learned_baseline(self) -> tuple[float, float, float] | None:
        """``stage="glr", baseline="learned"``: the learned healthy sizes and when they were
        learned, ``(stiffness, damping, t)`` (``t`` in seconds of the record they were
        learned on, 0 when carried over by ``reset(keep_baseline=True)``), or None while
        learning and for the other stages.
        """
    def update(
        self,
        x: float | None = None,
        v: float | None = None,
        phi: float | None = None,
        u: float | None = None,
        *,
        a_base: float | None = None,
        a_ground: float | None = None,
        a_floors: Sequence[float] | None = None,
    ) -> Step | None:
        """Take in one sample and decide about the sample ``lag`` steps back.

        Parameters
        ----------
        x : float
            Displacement [m]; a non-finite value is a dropout (bridged, flagged ``valid``).
        v : float
            Velocity [m/s].
        phi : float
            Restoring force ``Phi`` [N].
        u : float, optional
            Control input: with a damper its commanded voltage [V] (required); else the
            passive isolator's, 0 if omitted.
        a_base, a_ground : float, optional
            Absolute accelerations of the base slab and the ground [m/s^2], for a monitor
            whose `channels` take them (by keyword: ``update(x=..., a_base=...,
            a_ground=...)``). A channel the monitor's set does not take, or one it takes
            and is not given, is an InputError naming it.
        a_floors : sequence of float, optional
            The floors' absolute accelerations [m/s^2], storey 1 first, for a monitor with
            ``"a_floors"`` in its `channels`.

        Returns
        -------
        Step or None
            The decision about the sample ``lag`` steps back (residual, fault sizes,
            verdict, alarm), or None for the first ``lag`` samples.

        Raises
        ------
        ParameterError
            If the monitor has a damper and `u` is omitted.
        InputError
            If the monitor has a damper and `u` is not finite (nothing is taken in).
        SimulationDiverged
            If the detector's states leave their bounds (every later call repeats it until
            :meth:`reset`).
        """
    def update_many(
        self,
        x: npt.ArrayLike | None = None,
        v: npt.ArrayLike | None = None,
        phi: npt.ArrayLike | None = None,
        u: npt.ArrayLike | None = None,
        *,
        a_base: npt.ArrayLike | None = None,
        a_ground: npt.ArrayLike | None = None,
        a_floors: npt.ArrayLike | None = None,
        signals: bool = True,
    ) -> Detection:
        """Take in a block of samples, as many calls of :meth:`update` would, bit for bit.

        Parameters
        ----------
        x, v, phi : array_like, optional
            Displacements [m], velocities [m/s] and restoring forces [N], 1-D, of one
            length; non-finite values are dropouts. The paper's set takes all three
            (positionally or by keyword); another sensor set the ones its `channels` name,
            by keyword (the redundant set ``x, phi, a_base, a_ground``: its sensor alarms
            come among the events, each with its ``sensor``, in the order of
            :attr:`events`).
        u : array_like, optional
            With a damper the commanded voltages [V] (required); else the control input,
            zero if omitted; the redundant set takes none (a ParameterError).
        a_base, a_ground : array_like, optional
            Absolute accelerations of the base slab and the ground [m/s^2], 1-D, for a
            monitor whose `channels` take them (``update_many(x=..., a_base=...,
            a_ground=...)``).
        a_floors : array_like, optional
            The floors' absolute accelerations [m/s^2], 2-D, samples x floors (storey 1
            first), for a monitor with ``"a_floors"`` in its `channels`.
        signals : bool, default True
            Whether the result carries the observer's and healthy model's signals
            (``f_hat``, ``y_hat``, ``y_hat_dot``, ``x_h``, ``y_h``, ``w_h``, ``w_hat``,
            ``w_hat_dot``, ``w_h_dot``). False leaves those arrays empty and keeps what a
            data-acquisition loop acts on (``t``, ``residual``, ``smoothed_residual``,
            ``valid``, ``stiffness``, ``damping``, ``verdict``, ``alarm``, the events and,
            with a damper, the voltages): the same decisions, bit for bit, with a fifth of
            the memory traffic per sample (BENCHMARKS.md, "Monitor.update_many").

        Returns
        -------
        Detection
            The samples decided now (``lag`` fewer than given on a fresh monitor;
            ``res.t`` are their times from the first sample), with the estimates, verdicts
            and the events that changed in the block; with a damper also ``u``, ``u_hat``
            and ``u_expected``. ``len(res)`` counts the samples decided, also when
            ``signals=False`` leaves the signals' arrays empty.

        Raises
        ------
        InputError
            If the arrays are not 1-D (``a_floors`` not samples x floors) or differ in
            length, or for a channel the monitor's set does not take or one it takes and
            is not given (named; nothing is taken in).
        ParameterError
            If the monitor has a damper and `u` is omitted, or `u` is given to the
            redundant set.
        SimulationDiverged
            If the detector's states leave their bounds.
        TypeError
            If an array is not numeric.
        """
    def reset(self, keep_baseline: bool = False) -> None:
        """Back to the freshly constructed state (events forgotten too).

        Parameters
        ----------
        keep_baseline : bool, default False
            With ``stage="glr", baseline="learned"``: keep the learned baseline, so that
            the next record (the next earthquake) is tested against it from its first
            rows on (the monitor may have been restored from a checkpoint of the earlier
            one). Ignored by the other stages.
        """
    def to_bytes(self) -> bytes:
        """The monitor's complete state as bytes (a versioned, checksummed checkpoint), with
        the closed events kept and the open one (and, with ``stage="glr"``, its learned
        baseline).

        Returns
        -------
        bytes
            A checkpoint; :meth:`from_bytes` restores a monitor that continues
            bit-identically (pickle uses the same bytes).
        """
    @staticmethod
    def from_bytes(data: bytes) -> Monitor:
        """A monitor restored from :meth:`to_bytes` (with its damper, if it had one, and its
        events). A checkpoint of the previous format version (6) is migrated: its state and
        open event are kept (it held no closed events).

        Parameters
        ----------
        data : bytes
            A checkpoint written by :meth:`to_bytes`.

        Returns
        -------
        Monitor
            A monitor that continues bit-identically.

        Raises
        ------
        InputError
            For a foreign, truncated, corrupted or older-version byte string.
        ParameterError
            If the stored settings are invalid.
        """
    def __reduce__(self) -> tuple[object, tuple[bytes]]: ...

@final
class Detector:
    """Streaming fault detector: one sample in, the residual of the sample `lag` steps back
    out, with no allocation per sample.

    It runs the same observer (9)-(11), healthy model (13)-(15) and residual (16) as
    :func:`detect`, sample by sample::

        (16)  r[k - lag] = K (w_hat'[k - lag] - w_h'[k - lag])

    ``w_hat'`` at sample ``i`` needs the spline through samples after ``i``: it comes from
    the cubic spline's differentiator truncated to ``lag`` samples on each side, whose
    influence decays as ``rho**m``, ``rho = 2 - sqrt(3)``. Once aligned (``rs[i]`` with
    ``res.residual[i - lag]``) the streaming residual agrees with :func:`detect`'s to
    ``O(rho**lag)`` relative to ``K max|w_hat'|`` (rho**20 = 4e-12 for the default lag).

    Parameters
    ----------
    params : IsolatorParams, optional
        The model of the structure; the paper's values if omitted.
    gains : DetectorGains, optional
        ``k1, k2, K``; the paper's values if omitted.
    dt : float, default 1e-3
        Sampling step [s], > 0.
    lag : int, default 20
        Samples between an input and its residual, in ``[MIN_LAG, MAX_LAG]`` (3 to 50).

    Attributes
    ----------
    lag : int
        Samples between an input and its residual.
    dt : float
        Sampling step [s].
    samples_seen : int
        Samples taken in since construction or the last :meth:`reset`.
    params : IsolatorParams
        The model of the structure.
    gains : DetectorGains
        The design gains.

    Raises
    ------
    ParameterError
        If `params`, `gains`, `dt` or `lag` are out of range.

    See Also
    --------
    detect : the offline detector over a whole record.

    Examples
    --------
    >>> import mrfault as mf
    >>> det = mf.Detector(dt=1e-3)
    >>> [det.update(0.0, 0.0, 0.0) for _ in range(det.lag)].count(None)
    20
    >>> det.update(0.0, 0.0, 0.0)
    0.0
    """
    DEFAULT_LAG: int
    MIN_LAG: int
    MAX_LAG: int
    def __new__(
        cls,
        *,
        params: IsolatorParams | None = None,
        gains: DetectorGains | None = None,
        dt: float = 1e-3,
        lag: int = 20,
    ) -> Detector: ...
    @property
    def lag(self) -> int:
        """Samples between an input and its residual."""
    @property
    def dt(self) -> float:
        """Sampling step [s]."""
    @property
    def substeps(self) -> int:
        """RK4 steps the observer and healthy model take per sampling interval:
        ``ceil(max(k1, k2) dt / 0.5)``, 1 for the paper's gains at 1 kHz, 8 at 100 Hz.
        """
    @property
    def samples_seen(self) -> int:
        """Samples taken in since construction or the last :meth:`reset`."""
    @property
    def params(self) -> IsolatorParams:
        """The model of the structure."""
    @property
    def gains(self) -> DetectorGains:
        """The design gains."""
    @property
    def dropped_samples(self) -> int:
        """Samples reconstructed (interpolated or held) because a value was NaN or infinite."""
    @property
    def last_output_valid(self) -> bool:
        """Whether the last residual returned came from a spline window free of dropouts
        (False before the first residual).
        """
    @property
    def last_input(self) -> tuple[float, float, float]:
        """The sample ``(x, v, phi)`` of the last residual, as the pipeline took it in (after
        dropout repair); ``(0.0, 0.0, 0.0)`` before the first residual. With
        :attr:`last_signals`, what a :class:`FaultEstimator` needs.
        """
    @property
    def last_signals(self) -> dict[str, float]:
        """The observer's and healthy model's signals at the sample of the last residual, a
        dict with keys ``f_hat`` [N] (eq 11), ``y_hat`` [m/s], ``y_hat_dot`` [m/s^2] (eq 9),
        ``x_h`` [m], ``y_h`` [m/s], ``w_h`` [-] (eqs 13-15), ``w_hat`` [-] (eq 2) and
        ``w_h_dot`` [1/s] (eq 15); all zero before the first residual.
        """
    def update(self, x: float, v: float, phi: float) -> float | None:
        """Take in one sample; return the residual (16) of the sample `lag` steps back.

        Parameters
        ----------
        x : float
            Displacement [m].
        v : float
            Velocity [m/s].
        phi : float
            Restoring force ``Phi`` [N].

        Returns
        -------
        float or None
            ``r`` of sample ``samples_seen - 1 - lag``, or None while fewer than ``lag + 1``
            samples have been seen.

        Notes
        -----
        A sample with a NaN or infinite value is a sensor dropout, counted in
        :attr:`dropped_samples`. The detector runs `lag` samples behind its input, so a gap
        shorter than `lag` is bridged by linear interpolation once the next valid sample
        arrives (the part of a longer gap that reaches the observer first is held).
        Residuals whose spline window contains a reconstructed sample are flagged by
        :attr:`last_output_valid`.

        Raises
        ------
        SimulationDiverged
            If the detector's states leave their bounds; raised again by every later call
            until :meth:`reset`.
        """
    @overload
    def update_many(
        self,
        x: npt.ArrayLike,
        v: npt.ArrayLike,
        phi: npt.ArrayLike,
        *,
        return_valid: Literal[False] = False,
    ) -> _FloatArray: ...
    @overload
    def update_many(
        self,
        x: npt.ArrayLike,
        v: npt.ArrayLike,
        phi: npt.ArrayLike,
        *,
        return_valid: Literal[True],
    ) -> tuple[_FloatArray, _BoolArray]: ...
    @overload
    def update_many(
        self,
        x: npt.ArrayLike,
        v: npt.ArrayLike,
        phi: npt.ArrayLike,
        *,
        return_valid: bool,
    ) -> _FloatArray | tuple[_FloatArray, _BoolArray]:
        """Take in a block of samples; return the residual (16) for each.

        Parameters
        ----------
        x, v, phi : array_like
            Displacement [m], velocity [m/s] and restoring force [N], 1-D, of one length.
            NaN or infinite values are dropouts, bridged as in :meth:`update`.
        return_valid : bool, default False
            Also return, for each output, whether it is a residual whose spline window was
            free of dropouts (False while warming up).

        Returns
        -------
        rs : numpy.ndarray
            ``rs[i]`` is the residual of the input ``lag`` samples before input ``i``
            (counting across calls); NaN while warming up, i.e. for the first `lag` samples
            after construction or :meth:`reset`.
        valid : numpy.ndarray of bool
            Only if `return_valid`: the :attr:`last_output_valid` flag of each output.

        Raises
        ------
        InputError
            If the arrays differ in length or are not 1-D.
        SimulationDiverged
            If the detector's states leave their bounds (the samples before have been taken
            in).
        TypeError
            If an array is not numeric.

        Notes
        -----
        Blocks of 1024 samples or more are processed with the GIL released.
        """
    def reset(self) -> None:
        """Forget every sample: back to the freshly constructed state."""
    def to_bytes(self) -> bytes:
        """The detector's complete state as a versioned, checksummed byte string.

        Returns
        -------
        bytes
            A checkpoint; :meth:`from_bytes` restores a detector that continues
            bit-identically. Pickling a detector uses the same bytes.
        """
    @staticmethod
    def from_bytes(data: bytes) -> Detector:
        """A detector restored from :meth:`to_bytes`.

        Parameters
        ----------
        data : bytes
            A checkpoint.

        Returns
        -------
        Detector

        Raises
        ------
        InputError
            If `data` is not a checkpoint of this format version, or is truncated or
            corrupted.
        ParameterError
            If the stored parameters are invalid.
        """
    def __reduce__(self) -> tuple[object, tuple[bytes]]: ...
    def __sizeof__(self) -> int: ...

def simulate(
    ground_motion: GroundMotion,
    *,
    params: IsolatorParams | None = None,
    fault: Fault | None = None,
    dt: float = 1e-3,
    duration: float | None = None,
    damper: MRDamper | None = None,
    control: Literal["passive-off", "passive-on", "semiactive", "clipped"]
    | npt.ArrayLike
    | None = None,
    out: Simulation | None = None,
    superstructure: Superstructure | None = None,
) -> Simulation:
    """Simulate the base-isolated structure under a ground motion, paper eqs (1)-(8).

    ::

        (1)  m x'' + c x' + Phi = f(t),         f = -m a_g(t)
        (2)  Phi = alpha0 kappa x + (1 - alpha0) D kappa w
        (3)  w'  = (A v - beta0 |v| |w|^(n-1) w - lam v |w|^n) / D + Delta(t)
        (7)  Delta = dA(t) v / D                (stiffness fault)
        (8)  Delta = dA(t) v' / D               (damping fault)

    The plant starts from rest and is integrated with fixed-step RK4 on the grid
    ``t[k] = k dt``; ``a_g`` is interpolated linearly from the record at every RK4 stage and
    is zero after the record ends. The GIL is released while integrating.

    Parameters
    ----------
    ground_motion : GroundMotion
        The record ``a_g`` [m/s^2].
    params : IsolatorParams, optional
        The plant; the paper's values if omitted.
    fault : Fault, optional
        The fault ``Delta(t)``; healthy (``Delta = 0``) if omitted.
    dt : float, default 1e-3
        Integration step [s], > 0.
    duration : float, optional
        Simulated time [s], >= 0; the record's duration if omitted. Beyond the record the
        ground is at rest.
    damper : MRDamper, optional
        A semi-active MR damper in the isolator, (D1)-(D4) of docs/mr_damper.md; its
        voltage follows `control`.
    control : str or array_like, optional
        With a damper: ``"passive-off"`` (0 V, the default), ``"passive-on"`` (``v_max``),
        ``"semiactive"`` (Lyapunov control, Jansen & Dyke 2000), ``"clipped"`` (Dyke et al.
        1996's clipping of a desired viscous force of damping ratio 0.3), or one commanded
        voltage per output sample [V]; each saturated to ``[0, v_max]``.
    out : Simulation, optional
        An earlier result of a passive run (no damper) with as many samples as this run
        has, whose arrays are written over in place and which is returned, as NumPy's
        ``out=``: a repeated run then allocates nothing and writes into memory that is
        already mapped. The values are those of a fresh call, bit for bit. The GIL is held
        while writing into it; after an error its contents are unspecified.
    superstructure : Superstructure, optional
        Storeys above the isolated base slab (docs/sensors.md): the slab's mass is
        ``params.m`` minus theirs, and the result's ``a_floors`` holds their absolute
        accelerations. Not with `out`, `damper` or `control`.

    Returns
    -------
    Simulation
        ``t, x, v, w, phi, f, delta_a`` on the grid, ``floor(duration / dt) + 1`` samples
        (`out` itself if given).

    Raises
    ------
    ParameterError
        If `dt` or `duration` is out of range, or a stiffness fault makes ``A + dA <= 0``.
    InputError
        If `out` is not a Simulation, is one of a run with a damper (or `damper` is
        given), its length differs from this run's, or an array of it is not writeable.
    SimulationDiverged
        If a state becomes non-finite or ``|w|`` leaves ten times its Bouc-Wen bound (e.g.
        a large negative damping fault); ``.time`` is when it happened.

    Examples
    --------
    >>> import numpy as np, mrfault as mf
    >>> gm = mf.GroundMotion(np.sin(np.linspace(0.0, 20.0, 501)), dt=0.01)
    >>> sim = mf.simulate(gm, fault=mf.Fault.stiffness(delta_a=-0.2, start=1.0, end=3.0))
    >>> len(sim), float(sim.t[-1])
    (5001, 5.0)
    """
def _merge_sensor_alarms(
    res: Detection, sensor_open: Sequence[bool], alarms: Sequence[Alarm]
) -> Detection:
    """The redundant set's sensor alarms merged into a detection of its trusted path
    (internal: :func:`mrfault.detect`): each sample's verdict by the core's rule (the
    isolator's fault if named, else ``SENSOR`` while a sensor alarm is open at it), its
    ``alarm`` with it, and the sensor alarms among the events in the order they were
    raised. Writes into `res`'s own arrays and list and returns it.
    """
def _redundant_inputs(
    n: int,
    *,
    dt: float,
    params: IsolatorParams | None = None,
    lag: int = 20,
    x: npt.ArrayLike,
    phi: npt.ArrayLike,
    a_base: npt.ArrayLike,
    a_ground: npt.ArrayLike,
    a_floors: npt.ArrayLike | None = None,
    floors: int = 0,
    masses: npt.ArrayLike | None = None,
    false_alarm_interval: float = 3.15e7,
) -> tuple[_FloatArray, _FloatArray, _FloatArray, npt.NDArray[np.bool_], list[Alarm]]:
    """The redundant set's detector inputs over a record (internal: :func:`mrfault.detect`
    given ``x, phi, a_base, a_ground``): ``x``, ``v`` (the least-squares slope of ``x``),
    the trusted path's ``phi``, whether a sensor alarm was open at each sample, and the
    sensor alarms.
    """
def _observer_inputs(
    n: int,
    *,
    dt: float,
    params: IsolatorParams | None = None,
    lag: int = 20,
    x: npt.ArrayLike | None = None,
    v: npt.ArrayLike | None = None,
    phi: npt.ArrayLike | None = None,
    a_base: npt.ArrayLike | None = None,
    a_ground: npt.ArrayLike | None = None,
    a_floors: npt.ArrayLike | None = None,
    floors: int = 0,
    masses: npt.ArrayLike | None = None,
    lookahead: int | None = None,
    offline: bool = True,
) -> tuple[_FloatArray, _FloatArray, _FloatArray, str]:
    """The observer's inputs ``(x, v, phi)`` from the channels given by keyword (internal:
    :func:`mrfault.detect` calls it for any set but the paper's).
    """
def detect(
    t: npt.ArrayLike,
    x: npt.ArrayLike,
    v: npt.ArrayLike,
    phi: npt.ArrayLike,
    u: npt.ArrayLike | None = None,
    *,
    params: IsolatorParams | None = None,
    gains: DetectorGains | None = None,
    dt: float | None = None,
    lag: int = 20,
    memory: float = 0.3,
    threshold: _Threshold | None = None,
    min_velocity: float = 0.01,
    smoothing: float = 3.0,
    warmup: float = 0.5,
    confirm: float = 0.05,
    regression: Literal["equation-error", "paper"] | None = None,
    acceleration: Literal["velocity", "observer"] | None = None,
    stage: Literal["sequential", "glr"] | None = None,
    false_alarm_interval: float = 3.15e7,
    baseline: Literal["model", "learned"] | None = None,
    damper: MRDamper | None = None,
    out: Detection | None = None,
) -> Detection:
    """Run the paper's fault detector offline over sampled measurements ``x, v, Phi``.

    ::

        (9)      y_hat' = k1 (v - y_hat) + (f_hat - Phi - c v) / m
        (10)     z'     = -k2 z - y_hat + (k2 c - k2^2 m) v - k2 x + k2 Phi
        (11)     f_hat  = z + x + k2 m v
        (13-15)  x_h' = y_h
                 y_h' = f_hat/m - (c/m) y_h - (alpha0 kappa/m) x_h
                        - ((1-alpha0) D kappa/m) w_h + u
                 w_h' = (A y_h - beta0 |y_h| |w_h|^(n-1) w_h - lam y_h |w_h|^n) / D
                 u    = -(Phi - alpha0 kappa x)/m + ((1-alpha0) D kappa/m) w_h
        (16)     r    = K (w_hat' - w_h'),
                 w_hat = (Phi - alpha0 kappa x) / ((1 - alpha0) D kappa)

    The observer and healthy model are integrated with fixed-step RK4, taking
    ``ceil(max(k1, k2) dt / 0.5)`` sub-steps per sampling interval (one at 1 kHz with the
    paper's gains, 4 at 200 Hz, 8 at 100 Hz: ``Detector.substeps``) so that ``k dt`` stays
    inside RK4's stability region, with the measurements interpolated linearly between
    samples; ``w_hat'`` comes from the not-a-knot
    cubic spline through all samples. The residual then feeds the same decision stage as
    :class:`Monitor` (least-squares fault sizes, verdicts, alarm events), so the offline and
    streaming results agree once aligned. A non-finite sample is a dropout, bridged exactly
    as in the Monitor (held, then interpolated within ``lag`` samples) and flagged in
    ``res.valid``. The GIL is released while computing.

    Parameters
    ----------
    t : array_like
        Sample times [s]: 1-D, finite, uniform and increasing (within 1e-3 of the step);
        the detector's step is taken from it.
    x, v, phi : array_like
        Measured displacement [m], velocity [m/s] and restoring force ``Phi`` [N], 1-D, of
        the length of `t` (at least 4 samples, for the spline); non-finite values are
        dropouts.
    u : array_like, optional
        Control input of each sample (a semi-active damper's commanded voltage); zeros if
        omitted (a passive isolator, for which it changes nothing).
    params : IsolatorParams, optional
        The model of the structure; the paper's values if omitted.
    gains : DetectorGains, optional
        ``k1, k2, K``; the paper's values if omitted.
    dt : float, optional
        The sampling step [s] the data are known to have, > 0. If given, the step of `t`
        must agree with it to within 1e-3 of `dt` (a guard against a mislabelled time
        column or a resampled record).
    lag : int, default 20
        The differentiator's lag [samples], in ``[3, 50]``: how far dropouts are bridged,
        as in a :class:`Monitor` of that lag.
    memory : float, default 0.3
        Forgetting time constant [s] of the fault-size least squares.
    threshold : float or (float, float) or mapping, default 0.025
        Alarm threshold on ``|dA|``: one number for both kinds, a pair
        ``(stiffness, damping)``, or a mapping with those keys (``calibrate``'s
        ``thresholds``).
    min_velocity : float, default 0.01
        Least rms velocity [m/s] over the memory for any estimate.
    smoothing : float, default 3.0
        Cut-off [Hz] of the low-pass applied alike to the regressed signal and its
        regressors (below the Nyquist rate ``1/(2 dt)``).
    warmup : float, default 0.5
        Seconds of determined estimates before the first verdict.
    confirm : float, default 0.05
        The sequential test's ceiling in seconds: a size at 1.5 times the threshold
        fills it in this long, a size back at zero empties it in twice as long.
    regression : {"equation-error", "paper"}, default "equation-error"
        What the sizes are regressed from: the hysteresis law on the measured ``w_hat``,
        or the paper's residual (eq 16).
    acceleration : {"velocity", "observer"}, default "velocity"
        The damping regressor's ``v'``: the derivative of the smoothed measured velocity,
        or the observer's ``y_hat'`` (eq 9), smoothed.
    stage : {"sequential", "glr"}, default "sequential"
        The decision stage: the smoothed equation error with its sequential test, or the
        window-limited GLR on the integrated equation, which needs no derivative, raises
        ``Verdict.FAULT`` first and names the kind when the data separate the two
        (docs/decision-stages.md). The GLR reads `min_velocity` and `warmup` and ignores
        the sequential test's other options; it takes no `damper`.
    false_alarm_interval : float, default 3.15e7
        ``stage="glr"``: the mean time [s] between false alarms its thresholds guarantee
        at least (one year by default), > 1.
    baseline : {"model", "learned"}, default "model"
        ``stage="glr"``: test against the model, or first learn the building's own
        healthy sizes from the shaking seen (verdict undetermined until learned) and test
        for a change of more than 0.01 from them.
    damper : MRDamper, optional
        The isolator's semi-active damper: `u` is then the commanded voltage [V] (required,
        e.g. ``sim.voltage``); the detector rebuilds the effective voltage through the
        driver's lag, runs on the equivalent passive force, and its voltage test names
        coil (``Verdict.COIL``) and stuck-voltage (``Verdict.STUCK_VOLTAGE``) faults
        (docs/mr_damper.md). Its `params` must be the detector's.
    out : Detection, optional
        An earlier result without a damper, of the length of `t`, whose arrays are written
        over in place (its events list refilled) and which is returned, as NumPy's
        ``out=``: a repeated call then allocates nothing for its columns and writes into
        memory that is already mapped. The values are those of a fresh call, bit for bit.
        No input may share memory with it. The GIL is held while writing into it; after an
        error its contents are unspecified.

    Returns
    -------
    Detection
        Every signal of the detector, ``res.residual`` being ``r`` of eq (16), and the
        decisions: ``res.stiffness``, ``res.damping``, ``res.verdict``, ``res.alarm``,
        ``res.events`` (`out` itself if given).

    Raises
    ------
    InputError
        If an array is not 1-D, differs in length from `t`, has fewer than 4 samples, holds
        no valid sample at all, or `t` is not a uniform increasing grid, or its step
        disagrees with `dt`; or if `out` is not a Detection, is one made with a damper (or
        `damper` is given), differs in length from `t`, has an array that is not
        writeable, or shares memory with an input.
    ParameterError
        If `params`, `gains`, `lag` or the estimator's settings are out of range, or `dt`
        is not finite and positive; if `stage` or `baseline` is not one of its names,
        ``baseline="learned"`` is given without ``stage="glr"``, or ``stage="glr"`` with a
        `damper`.
    SimulationDiverged
        If the observer or healthy model leaves its bounds (gains too large for the step).
    TypeError
        If an array is not numeric.

    See Also
    --------
    Monitor : the same stages, sample by sample with a fixed lag.

    Examples
    --------
    >>> import numpy as np, mrfault as mf
    >>> gm = mf.GroundMotion(np.sin(np.linspace(0.0, 20.0, 501)), dt=0.01)
    >>> sim = mf.simulate(gm)
    >>> res = mf.detect(sim.t, sim.x, sim.v, sim.phi)
    >>> res.residual.shape == sim.t.shape
    True
    """
def simulate_detect(
    ground_motion: GroundMotion,
    *,
    params: IsolatorParams | None = None,
    gains: DetectorGains | None = None,
    fault: Fault | None = None,
    dt: float = 1e-3,
    duration: float | None = None,
    lag: int = 20,
    memory: float = 0.3,
    threshold: _Threshold | None = None,
    min_velocity: float = 0.01,
    smoothing: float = 3.0,
    warmup: float = 0.5,
    confirm: float = 0.05,
    regression: Literal["equation-error", "paper"] | None = None,
    acceleration: Literal["velocity", "observer"] | None = None,
) -> tuple[Simulation, Detection]:
    """Simulate the structure and run the offline detector on it, one trajectory in one pass.

    The same as ``sim = simulate(ground_motion, ...)`` followed by
    ``res = detect(sim.t, sim.x, sim.v, sim.phi, ...)``, bit for bit and with the same
    errors, without reading the trajectory back from memory: the plant hands each sample
    to the detector's observer and healthy model (eqs 9-15) as soon as it is computed. The
    spline derivative of ``w_hat`` needs every sample, so it, the residual (eq 16) and the
    decisions run after the last step, as in :func:`detect`. The GIL is released while
    computing. A passive isolator only: with an MR damper call :func:`simulate` and
    :func:`detect`.

    Parameters
    ----------
    ground_motion : GroundMotion
        The record ``a_g`` [m/s^2].
    params : IsolatorParams, optional
        The plant, and the detector's model of it; the paper's values if omitted.
    gains : DetectorGains, optional
        ``k1, k2, K``; the paper's values if omitted.
    fault : Fault, optional
        A stiffness or damping fault ``Delta(t)``; healthy if omitted.
    dt : float, default 1e-3
        Integration and sampling step [s], > 0.
    duration : float, optional
        Simulated time [s], >= 0; the record's duration if omitted.
    lag, memory, threshold, min_velocity, smoothing, warmup, confirm, regression, acceleration
        The decision options, as in :func:`detect`.

    Returns
    -------
    (Simulation, Detection)
        What :func:`simulate` and :func:`detect` would have returned.

    Raises
    ------
    ParameterError
        As :func:`simulate` and :func:`detect` (and for a coil or stuck-voltage fault,
        which needs a damper).
    InputError
        If the run has fewer than 4 samples (too short for the spline).
    SimulationDiverged
        If the plant or the detector diverges; the plant's error comes first.

    Examples
    --------
    >>> import numpy as np, mrfault as mf
    >>> gm = mf.GroundMotion(np.sin(np.linspace(0.0, 20.0, 501)), dt=0.01)
    >>> sim, res = mf.simulate_detect(gm, fault=mf.Fault.stiffness(-0.2, 1.0, 3.0))
    >>> len(sim) == len(res)
    True
    """
def simulate_many(
    ground_motions: Iterable[GroundMotion],
    *,
    params: IsolatorParams | Iterable[IsolatorParams] | None = None,
    faults: Fault | Iterable[Fault | None] | None = None,
    dt: float = 1e-3,
    duration: float | None = None,
    threads: int | None = None,
) -> list[Simulation]:
    """Run many plant simulations, paper eqs (1)-(8), in parallel; one :func:`simulate` each.

    ::

        (1)  m x'' + c x' + Phi = f(t),         f = -m a_g(t)
        (2)  Phi = alpha0 kappa x + (1 - alpha0) D kappa w
        (3)  w'  = (A v - beta0 |v| |w|^(n-1) w - lam v |w|^n) / D + Delta(t)
        (7)  Delta = dA(t) v / D                (stiffness fault)
        (8)  Delta = dA(t) v' / D               (damping fault)

    Scenario ``i`` is ``simulate(ground_motions[i], params=params[i], fault=faults[i],
    dt=dt, duration=duration)`` and its result is bit-identical to that call's, whatever the
    number of threads. The scenarios run on all cores with the GIL released.

    Parameters
    ----------
    ground_motions : sequence of GroundMotion
        One record per scenario (the same object may repeat).
    params : IsolatorParams or sequence of IsolatorParams, optional
        One plant for every scenario, or one per scenario; the paper's values if omitted.
    faults : Fault or sequence of (Fault or None), optional
        One fault for every scenario, or one per scenario (None: healthy); no fault if
        omitted.
    dt : float, default 1e-3
        Integration step [s], > 0, of every scenario.
    duration : float, optional
        Simulated time [s], >= 0, of every scenario; each record's duration if omitted.
    threads : int, optional
        Threads to run on, in [1, 1024]; rayon's global pool (all cores, or
        ``RAYON_NUM_THREADS``) if omitted.

    Returns
    -------
    list of Simulation
        ``result[i]`` is scenario ``i``'s. Its arrays are the core's buffers, handed to
        NumPy without a copy.

    Raises
    ------
    InputError
        If `params` or `faults` is a sequence whose length differs from that of
        `ground_motions`.
    ParameterError
        If `threads` is out of range, or for a scenario, as :func:`simulate`.
    SimulationDiverged
        For a scenario, as :func:`simulate` (``.time`` is kept).
    TypeError
        If an argument or an entry of a sequence is not of the type above.

    Notes
    -----
    All scenarios run to the end; if some fail, the exception of the first failing one (by
    index) is raised with ``"scenario <i>: "`` prepended to its message, keeping its class
    and attributes, and with ``.scenario = i``. All results are held in memory at once:
    for many long records, call this on chunks of scenarios.

    See Also
    --------
    simulate : one scenario.
    detect_many : the detector over many simulations.

    Examples
    --------
    >>> import numpy as np, mrfault as mf
    >>> gm = mf.GroundMotion(np.sin(np.linspace(0.0, 20.0, 501)), dt=0.01)
    >>> faults = [None, mf.Fault.stiffness(delta_a=-0.2, start=1.0, end=3.0)]
    >>> sims = mf.simulate_many([gm, gm], faults=faults)
    >>> [len(s) for s in sims]
    [5001, 5001]
    >>> bool(np.array_equal(sims[1].x, mf.simulate(gm, fault=faults[1]).x))
    True
    """
def _sweep(
    ground_motion: GroundMotion,
    scenarios: Sequence[
        tuple[IsolatorParams | None, Fault | None, SensorNoise, float, float, float, float]
    ],
    *,
    params: IsolatorParams | None = None,
    gains: DetectorGains | None = None,
    dt: float = 1e-3,
    lag: int = 20,
    memory: float | None = None,
    threshold: _Threshold | None = None,
    min_velocity: float | None = None,
    smoothing: float | None = None,
    warmup: float | None = None,
    confirm: float | None = None,
    regression: Literal["equation-error", "paper"] | None = None,
    acceleration: Literal["velocity", "observer"] | None = None,
    stage: Literal["sequential", "glr"] | None = None,
    false_alarm_interval: float | None = None,
    baseline: Literal["model", "learned"] | None = None,
    threads: int | None = None,
    dispatch: Literal["baseline", "avx2", "avx512"] | None = None,
) -> list[
    tuple[float, bool, float, bool | None, bool | None, int, int, float, float, bool]
]:
    """Runs scenarios of one record through the fused kernel (simulation at ``dt``, sensors
    on every sample, ``detect``'s stages and options; an option left None takes the
    core's default, as ``detect``'s) and returns each one's metrics as
    ``mrfault.evaluation`` scores them; ``stage``, ``false_alarm_interval`` and ``baseline``
    choose the decision stage as ``detect``'s do (the GLR's rows in lanes, its test per
    lane). Raises the first failing scenario's error, as the scalar path would.
    """
def _sweep_levels() -> list[str]:
    """The kernel's dispatch levels this processor has, baseline first."""
def detect_many(
    simulations_or_tuples: Iterable[
        Simulation | tuple[npt.ArrayLike, npt.ArrayLike, npt.ArrayLike, npt.ArrayLike]
    ],
    *,
    params: IsolatorParams | Iterable[IsolatorParams] | None = None,
    gains: DetectorGains | Iterable[DetectorGains] | None = None,
    threads: int | None = None,
) -> list[Detection]:
    """Run the paper's fault detector offline over many records in parallel; one
    :func:`detect` each.

    ::

        (9)      y_hat' = k1 (v - y_hat) + (f_hat - Phi - c v) / m
        (10)     z'     = -k2 z - y_hat + (k2 c - k2^2 m) v - k2 x + k2 Phi
        (11)     f_hat  = z + x + k2 m v
        (13-15)  the healthy model driven by f_hat
        (16)     r = K (w_hat' - w_h')

    Scenario ``i`` is ``detect(t, x, v, phi, params=params[i], gains=gains[i])`` on the
    ``i``-th item, and its result is bit-identical to that call's, whatever the number of
    threads. The scenarios run on all cores with the GIL released.

    Parameters
    ----------
    simulations_or_tuples : sequence of (Simulation or tuple of array_like)
        Per scenario either a :class:`Simulation` (its ``t, x, v, phi`` are used) or a
        tuple ``(t, x, v, phi)`` of 1-D arrays as :func:`detect` takes them.
    params : IsolatorParams or sequence of IsolatorParams, optional
        One model for every scenario, or one per scenario; the paper's values if omitted.
    gains : DetectorGains or sequence of DetectorGains, optional
        One set of gains for every scenario, or one per scenario; the paper's if omitted.
    threads : int, optional
        Threads to run on, in [1, 1024]; rayon's global pool (all cores, or
        ``RAYON_NUM_THREADS``) if omitted.

    Returns
    -------
    list of Detection
        ``result[i]`` is scenario ``i``'s. Its arrays are the core's buffers, handed to
        NumPy without a copy.

    Raises
    ------
    InputError
        If `params` or `gains` is a sequence whose length differs from that of
        `simulations_or_tuples`, or for a scenario, as :func:`detect`.
    ParameterError
        If `threads` is out of range, or for a scenario, as :func:`detect`.
    SimulationDiverged
        For a scenario, as :func:`detect` (``.time`` is kept).
    TypeError
        If an argument or an entry of a sequence is not of the type above.

    Notes
    -----
    The measurements are copied out of NumPy while the GIL is held (as :func:`detect`
    does), so that no Python thread can change them while the core reads them. If some
    scenarios fail, the exception of the first failing one (by index) is raised with
    ``"scenario <i>: "`` prepended to its message, keeping its class and attributes, and
    with ``.scenario = i``.

    See Also
    --------
    detect : one scenario.
    simulate_many : the plant for many scenarios.

    Examples
    --------
    >>> import numpy as np, mrfault as mf
    >>> gm = mf.GroundMotion(np.sin(np.linspace(0.0, 20.0, 501)), dt=0.01)
    >>> sims = mf.simulate_many([gm, gm], faults=[None, mf.Fault.damping(0.2, 1.0, 3.0)])
    >>> dets = mf.detect_many(sims)
    >>> s = sims[1]
    >>> bool(np.array_equal(dets[1].residual, mf.detect(s.t, s.x, s.v, s.phi).residual))
    True
    """

@final
class FaultEstimator:
    """Streaming estimator of the fault's kind and size from the residual.

    A stiffness fault adds ``dA v / D`` to ``w'`` (eq 7) and a damping fault ``dA v' / D``
    (eq 8), so the residual (16) is about ::

        r = theta_s (K v / D) + theta_d (K v' / D)

    with ``theta_s``, ``theta_d`` the two fault sizes. They are estimated by least squares
    with exponential forgetting (time constant `memory`), ``v'`` being the observer's
    acceleration estimate ``y_hat'`` (eq 9). The result is a fault size in the units of
    ``dA``, comparable across earthquakes, and robust to white sensor noise, which the
    projection on the regressors averages out.

    Parameters
    ----------
    params : IsolatorParams, optional
        The plant (only ``D`` is used). Default: the paper's.
    gains : DetectorGains, optional
        The detector's gains (only ``K`` is used). Default: the paper's.
    dt : float
        Required: the step [s] of the detector whose residuals are fed (no default, so that
        it cannot silently disagree with the data; :class:`Monitor` and :func:`detect` carry
        the estimates with the right step built in).
    memory : float, default 1.0
        Forgetting time constant [s].
    threshold : float, default 0.1
        ``|dA|`` above which the verdict is a fault.
    min_velocity : float, default 0.01
        Least rms velocity [m/s] over the memory for any verdict.

    Raises
    ------
    ParameterError
        For a setting out of its range (``memory``, ``threshold``, ``dt`` > 0,
        ``min_velocity`` >= 0).
    """
    def __new__(
        cls,
        *,
        params: IsolatorParams | None = None,
        gains: DetectorGains | None = None,
        dt: float,
        memory: float = 1.0,
        threshold: float = 0.1,
        min_velocity: float = 0.01,
    ) -> FaultEstimator: ...
    @property
    def memory(self) -> float:
        """Forgetting time constant [s]."""
    @property
    def threshold(self) -> float:
        """Fault size above which the verdict is a fault."""
    @property
    def min_velocity(self) -> float:
        """Least rms velocity [m/s] for a verdict."""
    def update(self, r: float, v: float, accel: float) -> tuple[float, float, int]:
        """Take in one residual with its sample's velocity and acceleration estimate.

        Parameters
        ----------
        r : float
            Residual [1/s] (eq 16) of a sample.
        v : float
            That sample's velocity [m/s] (``Detector.last_input[1]``).
        accel : float
            That sample's acceleration estimate ``y_hat'`` [m/s^2] (eq 9).

        Returns
        -------
        (stiffness, damping, verdict) : tuple of float, float, int
            The estimated fault sizes (NaN while undetermined) and the verdict: ``-1`` not
            enough motion yet, ``0`` healthy, ``1`` stiffness fault, ``2`` damping fault
            (see :class:`mrfault.Verdict`).

        Raises
        ------
        InputError
            If a value is not finite.
        """
    def reset(self) -> None:
        """Forget everything taken in."""

@final
class FaultEstimates:
    """Fault sizes and verdicts at every sample, as returned by :func:`estimate_faults`.

    Attributes
    ----------
    stiffness, damping : numpy.ndarray
        Estimated stiffness and damping fault sizes ``dA`` [-] (NaN while undetermined).
    verdict : numpy.ndarray of int8
        ``-1`` undetermined, ``0`` healthy, ``1`` stiffness fault, ``2`` damping fault.
    """
    @property
    def stiffness(self) -> _FloatArray:
        """Estimated stiffness fault size [-]."""
    @property
    def damping(self) -> _FloatArray:
        """Estimated damping fault size [-]."""
    @property
    def verdict(self) -> npt.NDArray[np.int8]:
        """Verdict per sample (-1, 0, 1, 2)."""
    def __len__(self) -> int: ...

def estimate_faults(
    residual: npt.ArrayLike,
    v: npt.ArrayLike,
    accel: npt.ArrayLike,
    *,
    params: IsolatorParams | None = None,
    gains: DetectorGains | None = None,
    dt: float,
    memory: float = 1.0,
    threshold: float = 0.1,
    min_velocity: float = 0.01,
) -> FaultEstimates:
    """Estimate the fault's kind and size at every sample from an offline detection.

    Runs :class:`FaultEstimator` over whole arrays: least squares with forgetting of
    ``r = theta_s (K v / D) + theta_d (K v' / D)``.

    Parameters
    ----------
    residual : array_like
        Residual [1/s] (``Detection.residual``), 1-D.
    v : array_like
        Measured velocity [m/s], same length.
    accel : array_like
        Acceleration estimate [m/s^2] (``Detection.y_hat_dot``), same length.
    params, gains, dt, memory, threshold, min_velocity
        As for :class:`FaultEstimator`.

    Returns
    -------
    FaultEstimates
        ``stiffness``, ``damping`` and ``verdict`` arrays of the input's length.

    Raises
    ------
    InputError
        For arrays of different lengths or non-finite values (naming the index).
    ParameterError
        For a setting out of its range.
    """

@final
class Identification:
    """The result of :func:`identify`: the isolator's parameters fitted to a healthy record,
    with their uncertainty and the quality of the fit.

    Attributes
    ----------
    params : IsolatorParams
        The identified parameters of eqs (2)-(3) (the fixed ones as given).
    free : tuple[str, ...]
        Names of the fitted parameters.
    stderr : dict[str, float]
        Standard error of each fitted parameter, from the Gauss-Newton covariance
        ``sigma^2 (J^T J)^-1`` at the optimum, ``sigma^2`` the residual variance. The force
        residual is autocorrelated (model error, filtered noise), so these are optimistic:
        read them as lower bounds. ``inf`` when ``J^T J`` is singular.
    rms_force_error : float
        Root mean square of the predicted minus the measured ``Phi`` over the record [N].
    relative_force_error : float
        ``rms_force_error / max|Phi|`` [-].
    iterations : int
        Levenberg-Marquardt iterations taken (one pass over the record each).
    converged : bool
        Whether the fit converged within ``max_iterations``.
    condition_number : float
        Condition number of ``J^T J`` in correlation form: large means the free parameters
        are nearly redundant on this record.
    excitation : float
        ``max|w| / w0``: how far the record drove the hysteresis towards its bound.
    warnings : list[str]
        Why the fit may not be trustworthy (poor excitation, ill-conditioning, poorly
        determined parameters, no convergence); empty when it is. Each one was also
        emitted as a ``UserWarning``.
    noise_ratio : float
        ``rms_force_error`` over the sensors' noise floor, estimated from the second
        differences of ``phi`` and ``x``: about 1 where the model reproduces the force to
        the noise; above 5 the fit warns that the hysteresis's shape differs from the
        model's.
    reliable : bool
        Whether `warnings` is empty: ``mrfault identify`` refuses an unreliable fit unless
        told ``--accept-unreliable``.
    choice : str
        Why the free parameters are these: with the default ``fixed=None``, the
        excitation and the subset it allowed (and any fallback to a smaller one); with an
        explicit `fixed`, ``"fixed by the caller"``.
    """
    @property
    def params(self) -> IsolatorParams:
        """The identified parameters."""
    @property
    def free(self) -> tuple[str, ...]:
        """Names of the fitted parameters."""
    @property
    def stderr(self) -> dict[str, float]:
        """Standard error of each fitted parameter, ``{name: value}``."""
    @property
    def rms_force_error(self) -> float:
        """rms force error [N]."""
    @property
    def relative_force_error(self) -> float:
        """rms force error over max|Phi| [-]."""
    @property
    def iterations(self) -> int:
        """Levenberg-Marquardt iterations."""
    @property
    def converged(self) -> bool:
        """Whether the fit converged."""
    @property
    def condition_number(self) -> float:
        """Condition number of J^T J in correlation form."""
    @property
    def excitation(self) -> float:
        """max|w| / w0 over the record."""
    @property
    def warnings(self) -> list[str]:
        """Why the fit may not be trustworthy; empty when it is."""
    @property
    def noise_ratio(self) -> float:
        """rms force error over the sensors' noise floor."""
    @property
    def reliable(self) -> bool:
        """Whether the fit has no warning."""
    @property
    def choice(self) -> str:
        """Why these parameters are the free ones."""

def identify(
    t: npt.ArrayLike,
    x: npt.ArrayLike,
    v: npt.ArrayLike,
    phi: npt.ArrayLike,
    *,
    params: IsolatorParams | None = None,
    initial: IsolatorParams | None = None,
    fixed: Sequence[str] | None = None,
    prior: float | None = 0.2,
    max_iterations: int = 100,
    tolerance: float = 1e-10,
) -> Identification:
    """Fit the isolator's Bouc-Wen parameters to a healthy record of measured ``x, v, Phi``
    (commissioning calibration).

    ::

        (2)  Phi = alpha0 kappa x + (1 - alpha0) D kappa w
        (3)  w'  = (A v - beta0 |v| |w|^(n-1) w - lam v |w|^n) / D

    ``w`` follows from eq (3) driven by the measured ``v`` (the cubic spline through its
    samples, one RK4 step per sample) from ``w(0)`` given by eq (2) inverted at the first
    sample; the predicted ``Phi`` from eq (2). The free parameters minimise the squared
    force error (with a weak prior, see `prior`) by Levenberg-Marquardt, with the exact
    Jacobian from the sensitivities ``dw/dtheta`` integrated alongside ``w``. The GIL is
    released while fitting.

    Parameters
    ----------
    t : array_like
        Sample times [s]: 1-D, finite, uniform and increasing (at least 16 samples).
    x, v, phi : array_like
        Measured displacement [m], velocity [m/s] and restoring force [N] of a *healthy*
        isolator, 1-D, finite, of the length of `t`.
    params : IsolatorParams, optional
        Starting point, and the values of the fixed parameters (the design values); the
        paper's values if omitted. The same keyword as every other function's.
    initial : IsolatorParams, optional
        The former name of `params`, still accepted; give one of the two.
    fixed : sequence of str, optional
        By default (None) the record chooses: ``max|w| / w0`` at the design values below
        0.25 frees ``kappa`` alone (a weak record cannot split the hysteresis); up to 0.9
        it tries ``kappa, alpha0, beta0, lam``; from 0.9 (the isolator yields) it tries
        ``n`` free too, from several starting values. The richest subset whose fit has no
        warning is returned, else ``kappa`` alone; ``.choice`` says which and why.
        A sequence: the parameters kept at their `params` values, the others fitted
        (``('m', 'c', 'D', 'A', 'n')`` was the default before). ``m`` and ``c`` must be
        fixed (they do not enter eqs (2)-(3)). Bouc-Wen is over-parameterised: scaling
        ``w`` trades ``A``, ``beta0``, ``lam`` and ``(1 - alpha0) kappa``, and ``D`` trades
        with ``A``, ``beta0``, ``lam`` and ``kappa``, so two of them must be fixed (``D``
        and ``A`` in every automatic subset). A set that leaves the redundancy free is
        refused.
    prior : float or None, default 0.2
        Relative width (one sigma) of a Gaussian prior centred on `params`, weighted by
        the residual variance of a plain fit: what the record determines follows the data,
        what it leaves undetermined (on a weak record, ``alpha0`` against ``beta0 + lam``)
        stays near the design instead of drifting along a valley of equal force error.
        Noise-free data make the prior vanish. None: plain least squares.
    max_iterations : int, default 100
        Most Levenberg-Marquardt iterations in all (a kappa-only stage, the plain fit and
        the fit with the prior), >= 1.
    tolerance : float, default 1e-10
        Convergence on the step relative to the parameters' magnitudes, in (0, 1).

    Returns
    -------
    Identification
        ``.params`` (an IsolatorParams for :func:`detect` and :class:`Detector`),
        ``.stderr``, ``.rms_force_error``, ``.relative_force_error``, ``.iterations``,
        ``.warnings``.

    Raises
    ------
    InputError
        If an array is not 1-D, holds NaN or infinity, differs in length from `t`, is too
        short, `t` is not uniform, `phi` is zero throughout, or `fixed` names an unknown
        parameter, frees ``m`` or ``c``, leaves the Bouc-Wen redundancy free or fixes every
        parameter; or if both `params` and `initial` are given.
    ParameterError
        If `params`, `prior`, `max_iterations` or `tolerance` are out of range.
    SimulationDiverged
        If eq (3) overflows at the initial parameters.
    TypeError
        If an array is not numeric, `fixed` is not a sequence of names, or `prior`,
        `max_iterations` or `tolerance` is not a number (the message names it).

    Warns
    -----
    UserWarning
        For each entry of ``.warnings``: a record that barely excites the hysteresis
        (``max|w|`` below a quarter of its bound ``w0``), an ill-conditioned fit, a
        parameter whose relative standard error exceeds 0.1, or no convergence.

    See Also
    --------
    predict_force : the force a parameter set predicts on another record.

    Examples
    --------
    >>> import numpy as np, mrfault as mf
    >>> gm = mf.GroundMotion(3.0 * np.sin(np.linspace(0.0, 40.0, 2001)), dt=0.01)
    >>> truth = mf.IsolatorParams(kappa=6.5e6)
    >>> sim = mf.simulate(gm, params=truth)
    >>> ident = mf.identify(sim.t, sim.x, sim.v, sim.phi)
    >>> round(ident.params.kappa / truth.kappa, 4)
    1.0
    """
def predict_force(
    t: npt.ArrayLike,
    x: npt.ArrayLike,
    v: npt.ArrayLike,
    *,
    params: IsolatorParams | None = None,
    phi0: float | None = None,
) -> _FloatArray:
    """The restoring force a parameter set predicts for measured ``x, v`` (eqs (2)-(3)): to
    check a calibration on a record it was not fitted to.

    ::

        (2)  Phi = alpha0 kappa x + (1 - alpha0) D kappa w
        (3)  w'  = (A v - beta0 |v| |w|^(n-1) w - lam v |w|^n) / D

    ``w`` follows from eq (3) driven by `v` (the cubic spline through its samples, one RK4
    step per sample). The GIL is released while computing.

    Parameters
    ----------
    t : array_like
        Sample times [s]: 1-D, finite, uniform and increasing (at least 2 samples).
    x, v : array_like
        Measured displacement [m] and velocity [m/s], of the length of `t`.
    params : IsolatorParams, optional
        The model; the paper's values if omitted.
    phi0 : float, optional
        The measured force at the first sample [N]: ``w(0)`` is then eq (2) inverted at
        ``x[0]``; if omitted, ``w(0) = 0`` (a record that starts at rest).

    Returns
    -------
    numpy.ndarray
        Predicted ``Phi`` [N] at every sample.

    Raises
    ------
    InputError
        If an array is not 1-D, holds NaN or infinity, differs in length from `t`, or `t`
        is not uniform, or `phi0` and ``x[0]`` give a non-finite ``w(0)`` (eq (2)
        inverted overflows).
    ParameterError
        If `params` are out of range or `phi0` is not finite.
    SimulationDiverged
        If ``w`` overflows.
    TypeError
        If an array is not numeric or `phi0` is not a number.
    """
