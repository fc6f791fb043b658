"""Independent pure NumPy/SciPy reference implementation of the method, for checking mrfault.

Written from ``docs/method.md`` alone (Vidal, Acho & Pozo, NOLCOS 2010), not from
the Rust code, and deliberately plain: fixed-step classical RK4 in a Python loop over Python
floats, every line commented with its equation. Speed is not a goal (an El Centro run at
dt = 1e-3, 53 710 steps, takes a few seconds).

- :func:`simulate_ref`: the base-isolated plant, eqs (1)-(8), driven by a ground
  acceleration record, with an optional stiffness or damping fault.
- :func:`detect_ref`: the seismic disturbance observer, eqs (9)-(11), the healthy model,
  eqs (13)-(15), and the residual, eq (16), on sampled measurements ``(t, x, v, phi)``.

Parameters are plain dicts: :data:`PAPER_PARAMS` (keys m, c, kappa, alpha0, D, A, beta0,
lam, n) and :data:`PAPER_GAINS` (keys k1, k2, K).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.interpolate import CubicSpline

#: The paper's isolator (Section 4), SI units.
PAPER_PARAMS = {
    "m": 156e3,  # isolated mass [kg]
    "c": 2e4,  # viscous damping [N s/m]
    "kappa": 6e6,  # stiffness [N/m]
    "alpha0": 0.6,  # ratio of post- to pre-yield stiffness [-]
    "D": 0.6,  # yield displacement [m]
    "A": 1.0,  # Bouc-Wen A [-]
    "beta0": 0.1,  # Bouc-Wen beta [-]
    "lam": 0.5,  # Bouc-Wen lambda [-]
    "n": 3.0,  # Bouc-Wen exponent [-]
}

#: The paper's detector design values.
PAPER_GAINS = {"k1": 400.0, "k2": 400.0, "K": 45.0}

#: Fault kinds of eqs (7)-(8).
FAULT_KINDS = ("stiffness", "damping")

# Grid sizes within this many steps of an integer are taken as that integer, so that
# duration = 53.71 s, dt = 1e-3 gives 53 710 steps although 53.71/1e-3 rounds below it.
_GRID_SNAP = 1e-9


class ReferenceDiverged(RuntimeError):
    """The reference plant's state became non-finite (e.g. an unstable damping fault)."""

    def __init__(self, t: float, what: str):
        super().__init__(f"reference simulation diverged at t = {t:.6g} s: {what}")
        self.t = t


def _grid_steps(duration: float, dt: float) -> int:
    """floor(duration/dt), snapping values within _GRID_SNAP of an integer."""
    ratio = duration / dt
    nearest = round(ratio)
    return nearest if abs(ratio - nearest) < _GRID_SNAP else math.floor(ratio)


def fault_profile(fault: dict | None, t: np.ndarray, from_left: bool = False) -> np.ndarray:
    """dA(t): ``fault["delta_a"]`` on ``[start, end)``, zero elsewhere (and with no fault);
    with ``from_left``, the limit from the left, ``delta_a`` on ``(start, end]``."""
    t = np.asarray(t, dtype=float)
    if fault is None:
        return np.zeros_like(t)
    if fault["kind"] not in FAULT_KINDS:
        raise ValueError(f"fault kind must be one of {FAULT_KINDS}, got {fault['kind']!r}")
    if from_left:
        active = (t > fault["start"]) & (t <= fault["end"])
    else:
        active = (t >= fault["start"]) & (t < fault["end"])
    return np.where(active, float(fault["delta_a"]), 0.0)


def bouc_wen_rate(v: float, w: float, A: float, beta0: float, lam: float, n: float, D: float):
    """Healthy Bouc-Wen rate, eq (3) with Delta = 0 (also eq 15 with v -> y_h):
    w' = (A v - beta0 |v| |w|^(n-1) w - lam v |w|^n) / D."""
    aw = abs(w)
    return (A * v - beta0 * abs(v) * aw ** (n - 1.0) * w - lam * v * aw**n) / D


def simulate_ref(
    accel,
    rec_dt: float,
    params: dict,
    fault: dict | None = None,
    dt: float = 1e-3,
    duration: float | None = None,
) -> dict:
    """Simulate the base-isolated plant, eqs (1)-(8), with classical RK4.

    Parameters
    ----------
    accel : array_like
        Ground acceleration a_g [m/s^2], sampled at ``k * rec_dt``; linearly interpolated
        onto the integration grid and zero after the record ends.
    rec_dt : float
        Record sampling step [s].
    params : dict
        Keys m, c, kappa, alpha0, D, A, beta0, lam, n.
    fault : dict, optional
        ``{"kind": "stiffness"|"damping", "delta_a": float, "start": s, "end": e}``;
        dA(t) = delta_a on [start, end).
    dt : float
        Integration step [s]; grid t_k = k dt, k = 0 .. floor(duration/dt). One RK4 step
        per dt: this is mrfault's scheme wherever it takes one sub-step, i.e. for dt up
        to the record's step (mrfault sub-steps coarser grids, docs/method.md section 1).
    duration : float, optional
        Default: the record's length, (len(accel) - 1) * rec_dt.

    Returns
    -------
    dict
        Arrays on the grid: t, x, v, w, phi, f (= -m a_g), delta_a (dA).

    Raises
    ------
    ReferenceDiverged
        If the state becomes non-finite.
    """
    accel = np.asarray(accel, dtype=float)
    if accel.ndim != 1 or accel.size < 2:
        raise ValueError("accel must be 1-D with at least 2 samples")
    if not rec_dt > 0 or not dt > 0:
        raise ValueError("rec_dt and dt must be > 0")
    if duration is None:
        duration = (accel.size - 1) * rec_dt
    m, c, kappa = params["m"], params["c"], params["kappa"]
    alpha0, D, A = params["alpha0"], params["D"], params["A"]
    beta0, lam, n = params["beta0"], params["lam"], params["n"]
    kind = None if fault is None else fault["kind"]

    steps = _grid_steps(duration, dt)
    k = np.arange(steps + 1)
    t = k * dt  # grid t_k = k dt
    t_mid = (k[:-1] + 0.5) * dt  # RK4 midpoint stage times t_k + dt/2
    rec_t = np.arange(accel.size) * rec_dt

    def ground(times):
        # a_g linearly interpolated from the record; zero after its end (right=0).
        return np.interp(times, rec_t, accel, right=0.0)

    f_grid = -m * ground(t)  # f = -m a_g (project convention)
    f_mid = -m * ground(t_mid)
    da_grid = fault_profile(fault, t)
    da_mid = fault_profile(fault, t_mid)
    # The end stage of step i sees dA's limit from the left at t[i + 1] (docs/method.md
    # section 1): a step fault switching on a grid time then acts on the steps it covers only.
    da_end = fault_profile(fault, t[1:], from_left=True)
    f_grid_l, f_mid_l = f_grid.tolist(), f_mid.tolist()
    da_grid_l, da_mid_l, da_end_l = da_grid.tolist(), da_mid.tolist(), da_end.tolist()

    k_lin = alpha0 * kappa  # alpha0 kappa
    k_hys = (1.0 - alpha0) * D * kappa  # (1 - alpha0) D kappa

    def rhs(x, v, w, f, da):
        phi = k_lin * x + k_hys * w  # eq (2): Phi = alpha0 kappa x + (1-alpha0) D kappa w
        vdot = (f - c * v - phi) / m  # eq (1): m x'' + c x' + Phi = f
        wdot = bouc_wen_rate(v, w, A, beta0, lam, n, D)  # eq (3), healthy part
        if kind == "stiffness":
            wdot += da * v / D  # eq (7): Delta = dA v / D
        elif kind == "damping":
            wdot += da * vdot / D  # eq (8): Delta = dA v' / D
        return v, vdot, wdot  # x' = v

    xs = np.empty(steps + 1)
    vs = np.empty(steps + 1)
    ws = np.empty(steps + 1)
    x = v = w = 0.0  # zero initial state
    xs[0] = vs[0] = ws[0] = 0.0
    h = dt
    try:
        for i in range(steps):
            f0, fm, f1 = f_grid_l[i], f_mid_l[i], f_grid_l[i + 1]
            d0, dm, d1 = da_grid_l[i], da_mid_l[i], da_end_l[i]
            # Classical RK4; stage inputs at t, t + h/2, t + h/2, t + h.
            k1x, k1v, k1w = rhs(x, v, w, f0, d0)
            k2x, k2v, k2w = rhs(x + 0.5 * h * k1x, v + 0.5 * h * k1v, w + 0.5 * h * k1w, fm, dm)
            k3x, k3v, k3w = rhs(x + 0.5 * h * k2x, v + 0.5 * h * k2v, w + 0.5 * h * k2w, fm, dm)
            k4x, k4v, k4w = rhs(x + h * k3x, v + h * k3v, w + h * k3w, f1, d1)
            x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x)
            v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v)
            w += h / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w)
            if not (math.isfinite(x) and math.isfinite(v) and math.isfinite(w)):
                raise ReferenceDiverged(t[i + 1], "state is not finite")
            xs[i + 1], vs[i + 1], ws[i + 1] = x, v, w
    except OverflowError:  # |w| ** n of a huge w
        raise ReferenceDiverged(t[i + 1], "overflow") from None

    phi = k_lin * xs + k_hys * ws  # eq (2)
    return {"t": t, "x": xs, "v": vs, "w": ws, "phi": phi, "f": f_grid, "delta_a": da_grid}


def w_hat_from(x, phi, params: dict) -> np.ndarray:
    """w_hat = (Phi - alpha0 kappa x) / ((1 - alpha0) D kappa), from eq (2)."""
    p = params
    return (np.asarray(phi) - p["alpha0"] * p["kappa"] * np.asarray(x)) / (
        (1.0 - p["alpha0"]) * p["D"] * p["kappa"]
    )


def detect_ref(t, x, v, phi, params: dict, gains: dict) -> dict:
    """Observer (9)-(11), healthy model (13)-(15) and residual (16) on sampled data.

    One RK4 step per sample interval for the joint state (y_hat, z, x_h, y_h, w_h); the
    measured inputs (x, v, phi) are interpolated linearly between samples, so the midpoint
    stages use the mean of the two samples.

    Initial conditions at sample 0: y_hat = v0; z = phi0 + c v0 - x0 - k2 m v0 (so
    f_hat(0) = phi0 + c v0, the force of zero acceleration);
    x_h = x0; y_h = v0; w_h = w_hat(0).

    Parameters
    ----------
    t, x, v, phi : array_like
        Sample times [s] (increasing), displacement [m], velocity [m/s], restoring
        force [N].
    params : dict
        Keys m, c, kappa, alpha0, D, A, beta0, lam, n.
    gains : dict
        Keys k1, k2, K.

    Returns
    -------
    dict
        Arrays at the samples: t, f_hat, y_hat, y_hat_dot, x_h, y_h, w_h, w_hat, w_hat_dot
        (derivative of the not-a-knot cubic spline through w_hat), w_h_dot (eq 15 at the
        samples), residual = K (w_hat_dot - w_h_dot).
    """
    t, x, v, phi = (np.asarray(a, dtype=float) for a in (t, x, v, phi))
    if not (t.ndim == x.ndim == v.ndim == phi.ndim == 1):
        raise ValueError("t, x, v, phi must be 1-D")
    if not (t.size == x.size == v.size == phi.size) or t.size < 2:
        raise ValueError("t, x, v, phi must have the same length >= 2")
    if np.any(np.diff(t) <= 0):
        raise ValueError("t must increase")
    m, c, kappa = params["m"], params["c"], params["kappa"]
    alpha0, D, A = params["alpha0"], params["D"], params["A"]
    beta0, lam, n = params["beta0"], params["lam"], params["n"]
    k1, k2, K = gains["k1"], gains["k2"], gains["K"]

    k_lin = alpha0 * kappa  # alpha0 kappa
    k_hys = (1.0 - alpha0) * D * kappa  # (1 - alpha0) D kappa

    def rhs(yh, z, xh, vh, wh, xm, vm, pm):
        """Joint right-hand side; xm, vm, pm: measured x, v, Phi at the stage time."""
        f_hat = z + xm + k2 * m * vm  # eq (11): f_hat = z + x + k2 m v
        # eq (9): y_hat' = k1 (v - y_hat) + (f_hat - Phi - c v) / m
        dyh = k1 * (vm - yh) + (f_hat - pm - c * vm) / m
        # eq (10): z' = -k2 z - y_hat + (k2 c - k2^2 m) v - k2 x + k2 Phi
        dz = -k2 * z - yh + (k2 * c - k2 * k2 * m) * vm - k2 * xm + k2 * pm
        # control law: u = -(Phi - alpha0 kappa x)/m + ((1-alpha0) D kappa/m) w_h
        u = -(pm - k_lin * xm) / m + (k_hys / m) * wh
        dxh = vh  # eq (13): x_h' = y_h
        # eq (14): y_h' = f_hat/m - (c/m) y_h - (alpha0 kappa/m) x_h
        #                 - ((1-alpha0) D kappa/m) w_h + u
        dvh = f_hat / m - (c / m) * vh - (k_lin / m) * xh - (k_hys / m) * wh + u
        dwh = bouc_wen_rate(vh, wh, A, beta0, lam, n, D)  # eq (15), driven by y_h
        return dyh, dz, dxh, dvh, dwh

    w_hat = w_hat_from(x, phi, params)
    size = t.size
    out = np.empty((5, size))  # rows: y_hat, z, x_h, y_h, w_h
    state = [
        float(v[0]),
        float(phi[0] + c * v[0] - x[0] - k2 * m * v[0]),
        float(x[0]),
        float(v[0]),
        float(w_hat[0]),
    ]
    out[:, 0] = state
    tl, xl, vl, pl = t.tolist(), x.tolist(), v.tolist(), phi.tolist()
    for i in range(size - 1):
        h = tl[i + 1] - tl[i]
        in0 = (xl[i], vl[i], pl[i])
        in1 = (xl[i + 1], vl[i + 1], pl[i + 1])
        inm = tuple(0.5 * (a + b) for a, b in zip(in0, in1))  # linear interp at t + h/2
        s = state
        ka = rhs(*s, *in0)
        kb = rhs(*(si + 0.5 * h * ki for si, ki in zip(s, ka)), *inm)
        kc = rhs(*(si + 0.5 * h * ki for si, ki in zip(s, kb)), *inm)
        kd = rhs(*(si + h * ki for si, ki in zip(s, kc)), *in1)
        state = [
            si + h / 6.0 * (a + 2.0 * b + 2.0 * cc + d)
            for si, a, b, cc, d in zip(s, ka, kb, kc, kd)
        ]
        out[:, i + 1] = state
    y_hat, z, x_h, y_h, w_h = out

    f_hat = z + x + k2 * m * v  # eq (11)
    y_hat_dot = k1 * (v - y_hat) + (f_hat - phi - c * v) / m  # eq (9)
    w_hat_dot = CubicSpline(t, w_hat)(t, 1)  # d/dt of the spline through w_hat (not-a-knot)
    aw = np.abs(w_h)
    w_h_dot = (A * y_h - beta0 * np.abs(y_h) * aw ** (n - 1.0) * w_h - lam * y_h * aw**n) / D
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
