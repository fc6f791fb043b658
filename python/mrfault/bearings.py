"""Isolator parameters of real bearing types, in the model's Bouc-Wen terms.

The paper's isolator (``IsolatorParams()``, ``D = 0.6`` m) barely yields under the bundled
records. Lead-rubber bearings yield at 1-2 cm; :func:`lead_rubber_bearing` states one by the
quantities a bearing's data sheet gives.
"""

from __future__ import annotations

import math

from ._core import IsolatorParams
from ._errors import ParameterError

__all__ = ["lead_rubber_bearing"]

#: Standard gravity [m/s^2] (CGPM 1901), for ``Qd = (Qd/W) m g``.
STANDARD_GRAVITY = 9.80665


def _positive(name: str, value: float) -> float:
    value = float(value)
    if not math.isfinite(value) or value <= 0.0:
        raise ParameterError(f"{name} must be finite and > 0, got {value!r}")
    return value


def lead_rubber_bearing(
    n: float = 2.0,
    *,
    yield_displacement: float = 0.015,
    qd_over_w: float = 0.11,
    post_yield_period: float = 2.5,
    m: float | None = None,
) -> IsolatorParams:
    """A lead-rubber bearing that yields, in the paper's Bouc-Wen parameters.

    With ``A = 1`` and ``beta0 = lam = 1/2`` the bound of ``w`` is ``w0 = 1`` for every
    ``n``, so the bearing's data-sheet quantities fix the model:

    - post-yield stiffness ``kd = alpha0 kappa = m (2 pi / Td)^2``;
    - characteristic strength ``Qd = (1 - alpha0) kappa D w0 = (Qd/W) m g``;
    - yield displacement ``D w0 / A = D``, so ``(1 - alpha0) kappa = Qd / D``.

    ``kappa`` is then the pre-yield stiffness and ``alpha0 = kd / kappa``; ``n`` sets only
    how sharp the knee is (2 the design's, 3 or 10 for real bearings' sharper knees).

    Parameters
    ----------
    n : float, default 2.0
        The Bouc-Wen exponent (> 0).
    yield_displacement : float, default 0.015
        The yield displacement ``D`` [m] (> 0).
    qd_over_w : float, default 0.11
        The characteristic strength over the supported weight (> 0).
    post_yield_period : float, default 2.5
        The isolated period on the post-yield stiffness ``Td`` [s] (> 0).
    m : float, optional
        The isolated mass [kg]; the paper's ``IsolatorParams().m`` by default.

    Returns
    -------
    IsolatorParams
        The bearing's parameters (the paper's ``c`` and mass).

    Raises
    ------
    ParameterError
        If an argument is not finite or not positive (the message names it), or if the
        parameters are refused by :class:`IsolatorParams`.

    Examples
    --------
    >>> import mrfault as mf
    >>> bearing = mf.bearings.lead_rubber_bearing(n=3.0)
    >>> round(bearing.alpha0, 3)
    0.081
    """
    n = _positive("n", n)
    d = _positive("yield_displacement", yield_displacement)
    ratio = _positive("qd_over_w", qd_over_w)
    period = _positive("post_yield_period", post_yield_period)
    mass = IsolatorParams().m if m is None else _positive("m", m)
    kd = mass * (2.0 * math.pi / period) ** 2
    kh = ratio * mass * STANDARD_GRAVITY / d
    return IsolatorParams(
        m=mass, kappa=kd + kh, alpha0=kd / (kd + kh), D=d, A=1.0, beta0=0.5, lam=0.5, n=n
    )
