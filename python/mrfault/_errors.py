"""Exception classes of mrfault.

They are defined in Python rather than in the compiled module because each one derives from
two bases (``MrFaultError`` and a built-in exception), which is plain class syntax here. The
compiled module ``mrfault._core`` imports this module once, re-exports the classes, and
raises them with the messages of the Rust core, which name the argument and the bound it
broke, and with the core error's fields as attributes (``.name``, ``.value``, ``.bound``,
``.problem``, ``.time``), so that code can react to an error without parsing its message.
Every class also has ``.scenario``: the index of the failing scenario when raised by
``simulate_many`` or ``detect_many``, else None.
"""

from __future__ import annotations

import math as _math
from typing import Optional as _Optional

__all__ = ["InputError", "MrFaultError", "ParameterError", "SimulationDiverged"]


class MrFaultError(Exception):
    """Base class of every error that mrfault raises on purpose.

    Catch this to handle any failure of the library; catch the built-in base of a subclass
    (``ValueError``, ``RuntimeError``) to treat it like the corresponding NumPy/SciPy error.

    Attributes
    ----------
    scenario : int or None
        Index of the failing scenario in ``simulate_many`` / ``detect_many`` (whose message
        then starts with ``"scenario <i>: "``); None for a single call.
    """

    scenario: _Optional[int] = None


class ParameterError(MrFaultError, ValueError):
    """A model parameter, design gain, fault description or step outside its range.

    Raised, e.g., for ``IsolatorParams(alpha0=1.5)`` (eq (2) needs ``0 < alpha0 < 1``),
    ``beta0 + lam <= 0`` (Bouc-Wen eq (3) would be unbounded), ``DetectorGains(k1=0)``
    (Theorem 1 needs ``k1, k2 > 0``), ``dt <= 0``, or a fault given both as a step and as a
    profile. The message names the parameter and the bound it broke.

    Parameters
    ----------
    message : str
        The whole message.
    name : str, optional
        The parameter, as named in the API (``"alpha0"``, ``"dt"``, ``"threads"``).
    value : float, optional
        The value it was given (NaN if unknown).
    bound : str, optional
        The bound it broke, in words (``"finite and > 0"``, ``"in (0, 1)"``).

    Attributes
    ----------
    name : str or None
    value : float
    bound : str or None
        As the parameters; None (NaN for ``value``) when the error was raised with a
        message alone.
    """

    name: _Optional[str]
    value: float
    bound: _Optional[str]

    def __init__(
        self,
        message: str,
        name: _Optional[str] = None,
        value: float = _math.nan,
        bound: _Optional[str] = None,
    ) -> None:
        super().__init__(message)
        self.name = name
        self.value = float(value)
        self.bound = bound


class InputError(MrFaultError, ValueError):
    """An input array or sample that cannot be used.

    Raised for NaN or infinite values where they are not allowed, arrays of mismatched
    length, empty arrays, arrays that are not 1-D, and time columns that are not a uniform
    increasing grid, and for malformed record or measurement files (then the message reads
    ``"<file>:<line>: <what is wrong>"``). The message names the argument and, where it
    helps, the index.

    Parameters
    ----------
    message : str
        The whole message.
    name : str, optional
        The argument (``"t"``, ``"accel"``, ``"checkpoint"``) or, for a file, its path.
    problem : str, optional
        What is wrong with it.

    Attributes
    ----------
    name : str or None
    problem : str or None
        As the parameters; None when the error was raised with a message alone.
    """

    name: _Optional[str]
    problem: _Optional[str]

    def __init__(
        self, message: str, name: _Optional[str] = None, problem: _Optional[str] = None
    ) -> None:
        super().__init__(message)
        self.name = name
        self.problem = problem


class SimulationDiverged(MrFaultError, RuntimeError):
    """A state left its physical bounds during integration.

    Raised by :func:`mrfault.simulate` when the plant becomes unstable (e.g. a large
    negative damping fault, eq (8), cancels the viscous damping ``c``) and by the detector
    when its observer or healthy model leaves its bounds. No NaN or infinite array is ever
    returned instead.

    Parameters
    ----------
    message : str
        What left which bound.
    time : float, optional
        Time [s] at which the state was first found out of bounds (NaN if unknown).

    Attributes
    ----------
    time : float
        Time [s] at which the state was first found out of bounds.
    """

    time: float

    def __init__(self, message: str, time: float = _math.nan) -> None:
        super().__init__(message)
        self.time = float(time)
