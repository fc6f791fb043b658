"""Baseline (b): the problem as a careful numba user would write it.

Fixed-step classical RK4 in ``@numba.njit`` loops (:mod:`._numba_kernels`), over arrays
allocated once per call; the ground motion and the fault profile are interpolated onto the
RK4 stage times once, before the time loop; ``|w|^(n-1)`` is multiplied out when ``n`` is
an integer; ``d/dt w_hat`` comes from an O(N) tridiagonal solve for the slopes of the
not-a-knot cubic spline. The semantics are those of the Rust core (see
:mod:`._common`), so the residual agrees with ``mrfault.detect`` to rounding
(measured: bit-identical to one build of the core, within 2e-12 of max |r| of another).

numba is imported on the first call (``pip install "mrfault[bench]"``), which also
compiles the kernels (about 3 s; not cached on disk, see :mod:`._numba_kernels`). Call
:func:`warm_up` before timing.
"""

from __future__ import annotations

import numpy as np

from . import require
from ._common import (
    check_fault,
    check_record,
    fault_coefficients,
    full_gains,
    full_params,
    grid_steps,
    integer_exponent,
    record_duration,
)

__all__ = ["detect", "simulate", "simulate_and_detect", "warm_up"]

_kernels = None


def _k():
    """The compiled kernels module (imports numba on first use)."""
    global _kernels
    if _kernels is None:
        require("numba", "the numba baseline")
        from . import _numba_kernels

        _kernels = _numba_kernels
    return _kernels


def simulate(
    accel, rec_dt: float, params: dict | None = None, fault: dict | None = None, dt: float = 1e-3
) -> dict:
    """Plant (1)-(8) from rest by RK4 on ``t_k = k dt`` up to the record's duration.

    Returns a dict of arrays t, x, v, w, phi, f (= -m a_g), delta_a (dA).
    Raises RuntimeError if the state becomes non-finite.
    """
    k = _k()
    accel = check_record(accel, rec_dt)
    p = full_params(params)
    fault = check_fault(fault)
    steps = grid_steps(record_duration(accel, rec_dt), dt)
    size = steps + 1
    f_node, f_mid = np.empty(size), np.empty(steps)
    da_node, da_mid, da_end = np.empty(size), np.empty(steps), np.empty(steps)
    if fault is None:
        fd, fs, fe = 0.0, 0.0, -1.0
    else:
        fd, fs, fe = fault["delta_a"], fault["start"], fault["end"]
    k.fill_inputs(
        accel, float(rec_dt), p["m"], fd, fs, fe, float(dt), f_node, f_mid, da_node, da_mid, da_end
    )
    on_v, on_acc = fault_coefficients(fault)
    x, v, w, phi = (np.empty(size) for _ in range(4))
    bad = k.simulate(
        f_node,
        f_mid,
        da_node,
        da_mid,
        da_end,
        float(dt),
        p["m"],
        p["c"],
        p["kappa"],
        p["alpha0"],
        p["D"],
        p["A"],
        p["beta0"],
        p["lam"],
        p["n"],
        integer_exponent(p["n"]),
        on_v,
        on_acc,
        x,
        v,
        w,
        phi,
    )
    if bad >= 0:
        raise RuntimeError(f"numba baseline: plant diverged at t = {bad * dt:.6g} s")
    t = np.arange(size, dtype=np.float64) * dt
    return {"t": t, "x": x, "v": v, "w": w, "phi": phi, "f": f_node, "delta_a": da_node}


def detect(t, x, v, phi, params: dict | None = None, gains: dict | None = None) -> dict:
    """Observer (9)-(11), healthy model (13)-(15) and residual (16) on uniform samples.

    Returns a dict of arrays t, f_hat, y_hat, y_hat_dot, x_h, y_h, w_h, w_hat, w_hat_dot,
    w_h_dot, residual. Raises RuntimeError if a state becomes non-finite.
    """
    k = _k()
    t, x, v, phi = (np.ascontiguousarray(a, dtype=np.float64) for a in (t, x, v, phi))
    if not (t.ndim == x.ndim == v.ndim == phi.ndim == 1):
        raise ValueError("t, x, v, phi must be 1-D")
    if not (t.size == x.size == v.size == phi.size) or t.size < 4:
        raise ValueError("t, x, v, phi must have the same length >= 4")
    p, g = full_params(params), full_gains(gains)
    h = (t[-1] - t[0]) / (t.size - 1)  # the uniform step, as the Rust core takes it
    size = t.size
    out = {
        name: np.empty(size)
        for name in (
            "f_hat",
            "y_hat",
            "y_hat_dot",
            "x_h",
            "y_h",
            "w_h",
            "w_hat",
            "w_hat_dot",
            "w_h_dot",
            "residual",
        )
    }
    bad = k.detect(
        x,
        v,
        phi,
        float(h),
        p["m"],
        p["c"],
        p["kappa"],
        p["alpha0"],
        p["D"],
        p["A"],
        p["beta0"],
        p["lam"],
        p["n"],
        integer_exponent(p["n"]),
        g["k1"],
        g["k2"],
        g["K"],
        out["f_hat"],
        out["y_hat"],
        out["y_hat_dot"],
        out["x_h"],
        out["y_h"],
        out["w_h"],
        out["w_hat"],
        out["w_hat_dot"],
        out["w_h_dot"],
        out["residual"],
    )
    if bad >= 0:
        raise RuntimeError(f"numba baseline: detector diverged at t = {t[bad]:.6g} s")
    out["t"] = t
    return out


def simulate_and_detect(
    accel,
    rec_dt: float,
    params: dict | None = None,
    fault: dict | None = None,
    dt: float = 1e-3,
    gains: dict | None = None,
) -> dict:
    """Simulate the plant on the record, then run the detector on its t, x, v, phi.

    Parameters
    ----------
    accel : array_like
        Ground acceleration [m/s^2] sampled every ``rec_dt`` s.
    rec_dt : float
        Record step [s].
    params : dict, optional
        Keys m, c, kappa, alpha0, D, A, beta0, lam, n (missing ones: the paper's values).
    fault : dict, optional
        ``{"kind": "stiffness"|"damping" (default stiffness), "delta_a", "start", "end"}``.
    dt : float
        Integration step, also the detector's sampling step [s].
    gains : dict, optional
        Keys k1, k2, K (default the paper's).

    Returns
    -------
    dict
        The plant's t, x, v, w, phi, f, delta_a and the detector's f_hat, y_hat,
        y_hat_dot, x_h, y_h, w_h, w_hat, w_hat_dot, w_h_dot, residual.
    """
    sim = simulate(accel, rec_dt, params, fault, dt)
    det = detect(sim["t"], sim["x"], sim["v"], sim["phi"], params, gains)
    sim.update(det)
    return sim


def warm_up() -> None:
    """Compile (or load from cache) the kernels on a tiny problem, outside any timing."""
    accel = np.sin(np.arange(20) * 0.3)
    simulate_and_detect(accel, 0.01, fault={"delta_a": -0.2, "start": 0.05, "end": 0.1})
