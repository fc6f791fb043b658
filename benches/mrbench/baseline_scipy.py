"""Baseline (a): the problem as a typical NumPy/SciPy user would write it.

- Plant (1)-(8): ``scipy.integrate.solve_ivp`` (RK45, ``rtol = 1e-6``, ``atol`` below)
  with ``t_eval`` on the 1 ms grid; the right-hand side calls ``np.interp`` on the record
  for ``a_g`` (zero after its end) and tests ``start <= t < end`` for the fault.
- Detector (9)-(15): ``solve_ivp`` again (same settings) on ``[y_hat, z, x_h, y_h, w_h]``,
  the measured ``x, v, Phi`` interpolated with ``np.interp`` at every evaluation.
- ``d/dt w_hat``: ``scipy.interpolate.CubicSpline`` (not-a-knot) through ``w_hat``,
  differentiated; residual (16).

Absolute tolerances, per state, each ``rtol`` times a scale well below the state's typical
size on El Centro so that the relative test governs except near zero crossings:
``x`` 1e-9 m (scale 1 mm; peak ~0.1 m), ``v`` 1e-8 m/s (1 cm/s; peak ~0.5 m/s), ``w``
1e-9 (1e-3; bound 1.19); ``y_hat`` 1e-8 m/s, ``z`` 1e-1 N (``z`` is ~k2 m v ~ 1e7 N, of
which ``f_hat = z + x + k2 m v`` keeps ~1e5 N), ``x_h, y_h, w_h`` as ``x, v, w``.

The result agrees with the fixed-step RK4 pipeline (Rust core, numba baseline) only to
the ODE tolerance; see ``SCIPY_RESIDUAL_RTOL`` in :mod:`.runner`.
"""

from __future__ import annotations

import numpy as np

from . import require
from ._common import (
    check_fault,
    check_record,
    full_gains,
    full_params,
    grid_steps,
    record_duration,
)

__all__ = ["ATOL_DETECTOR", "ATOL_PLANT", "RTOL", "detect", "simulate", "simulate_and_detect"]

#: Relative tolerance of both solve_ivp calls.
RTOL = 1e-6
#: Absolute tolerances of the plant's [x, v, w] (see the module notes).
ATOL_PLANT = (1e-9, 1e-8, 1e-9)
#: Absolute tolerances of the detector's [y_hat, z, x_h, y_h, w_h].
ATOL_DETECTOR = (1e-8, 1e-1, 1e-9, 1e-8, 1e-9)


def _scipy():
    integrate = require("scipy.integrate", "the SciPy baseline")
    interpolate = require("scipy.interpolate", "the SciPy baseline")
    return integrate.solve_ivp, interpolate.CubicSpline


def simulate(
    accel, rec_dt: float, params: dict | None = None, fault: dict | None = None, dt: float = 1e-3
) -> dict:
    """Plant (1)-(8) from rest with ``solve_ivp`` (RK45), sampled on ``t_k = k dt``.

    Returns a dict of arrays t, x, v, w, phi, f (= -m a_g), delta_a (dA).
    """
    solve_ivp, _ = _scipy()
    accel = check_record(accel, rec_dt)
    p = full_params(params)
    fault = check_fault(fault)
    m, c, kappa, alpha0 = p["m"], p["c"], p["kappa"], p["alpha0"]
    D, A, beta0, lam, n = p["D"], p["A"], p["beta0"], p["lam"], p["n"]
    rec_t = np.arange(accel.size) * rec_dt
    t = np.arange(grid_steps(record_duration(accel, rec_dt), dt) + 1) * dt
    kind = None if fault is None else fault["kind"]

    def dA(time):
        if fault is not None and fault["start"] <= time < fault["end"]:
            return fault["delta_a"]
        return 0.0

    def rhs(time, y):
        x, v, w = y
        f = -m * np.interp(time, rec_t, accel, right=0.0)  # f = -m a_g
        phi = alpha0 * kappa * x + (1 - alpha0) * D * kappa * w  # eq (2)
        acc = (f - c * v - phi) / m  # eq (1)
        wdot = (A * v - beta0 * abs(v) * abs(w) ** (n - 1) * w - lam * v * abs(w) ** n) / D
        if kind == "stiffness":
            wdot += dA(time) * v / D  # eq (7)
        elif kind == "damping":
            wdot += dA(time) * acc / D  # eq (8)
        return [v, acc, wdot]

    sol = solve_ivp(
        rhs, (0.0, t[-1]), [0.0, 0.0, 0.0], method="RK45", t_eval=t, rtol=RTOL, atol=ATOL_PLANT
    )
    if not sol.success:
        raise RuntimeError(f"SciPy baseline: plant integration failed: {sol.message}")
    x, v, w = sol.y
    phi = alpha0 * kappa * x + (1 - alpha0) * D * kappa * w
    f = -m * np.interp(t, rec_t, accel, right=0.0)
    da = np.array([dA(time) for time in t])
    return {"t": t, "x": x, "v": v, "w": w, "phi": phi, "f": f, "delta_a": da}


def detect(t, x, v, phi, params: dict | None = None, gains: dict | None = None) -> dict:
    """Observer (9)-(11), healthy model (13)-(15) with ``solve_ivp``; residual (16) from
    the derivative of ``CubicSpline(t, w_hat)``.

    Returns a dict of arrays t, f_hat, y_hat, y_hat_dot, x_h, y_h, w_h, w_hat, w_hat_dot,
    w_h_dot, residual.
    """
    solve_ivp, CubicSpline = _scipy()
    t, x, v, phi = (np.asarray(a, dtype=float) for a in (t, x, v, phi))
    p, g = full_params(params), full_gains(gains)
    m, c, kappa, alpha0 = p["m"], p["c"], p["kappa"], p["alpha0"]
    D, A, beta0, lam, n = p["D"], p["A"], p["beta0"], p["lam"], p["n"]
    k1, k2, K = g["k1"], g["k2"], g["K"]

    def rhs(time, s):
        y_hat, z, x_h, y_h, w_h = s
        xm = np.interp(time, t, x)  # measurements, linear between samples
        vm = np.interp(time, t, v)
        pm = np.interp(time, t, phi)
        f_hat = z + xm + k2 * m * vm  # eq (11)
        dy_hat = k1 * (vm - y_hat) + (f_hat - pm - c * vm) / m  # eq (9)
        dz = -k2 * z - y_hat + (k2 * c - k2**2 * m) * vm - k2 * xm + k2 * pm  # eq (10)
        u = -(pm - alpha0 * kappa * xm) / m + (1 - alpha0) * D * kappa / m * w_h
        dy_h = (
            f_hat / m
            - c / m * y_h
            - alpha0 * kappa / m * x_h
            - (1 - alpha0) * D * kappa / m * w_h
            + u
        )  # eq (14)
        dw_h = (
            A * y_h - beta0 * abs(y_h) * abs(w_h) ** (n - 1) * w_h - lam * y_h * abs(w_h) ** n
        ) / D  # eq (15)
        return [dy_hat, dz, y_h, dy_h, dw_h]  # eq (13): x_h' = y_h

    w_hat = (phi - alpha0 * kappa * x) / ((1 - alpha0) * D * kappa)
    # Initial conditions: y_hat = v0, f_hat(0) = phi0 + c v0, healthy model on the
    # measured state.
    z0 = phi[0] + c * v[0] - x[0] - k2 * m * v[0]
    s0 = [v[0], z0, x[0], v[0], w_hat[0]]
    sol = solve_ivp(rhs, (t[0], t[-1]), s0, method="RK45", t_eval=t, rtol=RTOL, atol=ATOL_DETECTOR)
    if not sol.success:
        raise RuntimeError(f"SciPy baseline: detector integration failed: {sol.message}")
    y_hat, z, x_h, y_h, w_h = sol.y
    f_hat = z + x + k2 * m * v
    y_hat_dot = k1 * (v - y_hat) + (f_hat - phi - c * v) / m
    w_hat_dot = CubicSpline(t, w_hat).derivative()(t)
    w_h_dot = (
        A * y_h - beta0 * np.abs(y_h) * np.abs(w_h) ** (n - 1) * w_h - lam * y_h * np.abs(w_h) ** n
    ) / D
    residual = K * (w_hat_dot - w_h_dot)  # eq (16)
    return {
        "t": t,
        "f_hat": f_hat,
        "y_hat": y_hat,
        "y_hat_dot": y_hat_dot,
        "x_h": x_h,
        "y_h": y_h,
        "w_h": w_h,
        "w_hat": w_hat,
        "w_hat_dot": w_hat_dot,
        "w_h_dot": w_h_dot,
        "residual": residual,
    }


def simulate_and_detect(
    accel,
    rec_dt: float,
    params: dict | None = None,
    fault: dict | None = None,
    dt: float = 1e-3,
    gains: dict | None = None,
) -> dict:
    """Simulate the plant on the record, then run the detector on its t, x, v, phi.

    Same arguments and result keys as :func:`.baseline_numba.simulate_and_detect`.
    """
    sim = simulate(accel, rec_dt, params, fault, dt)
    det = detect(sim["t"], sim["x"], sim["v"], sim["phi"], params, gains)
    sim.update(det)
    return sim
