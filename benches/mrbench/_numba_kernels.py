"""The numba kernels of :mod:`.baseline_numba` (imported only when that baseline runs).

Written as a careful numba user would: ``@njit`` loops over preallocated float64 arrays,
scalar locals for the states, constants folded once (``A/D``, ``1/m`` ...), ``|w|^(n-1)``
by repeated multiplication when ``n`` is an integer (``n = 3``: one multiply) instead of
``pow``, and ``error_model="numpy"`` so divisions carry no zero checks. No ``fastmath``:
the Rust core is strict IEEE too, and reassociation would blur the comparison.

Not ``cache=True``: numba's on-disk cache is keyed by file, but pickles the module's name,
so one file imported under two names (e.g. as ``mrbench._numba_kernels`` and from another
checkout) poisons it. Compiling takes about 3 s per process, outside any timing.
"""

from __future__ import annotations

import numba
import numpy as np

_JIT = {"nogil": True, "error_model": "numpy"}


@numba.njit(inline="always", **_JIT)
def _abs_pow(aw, nm1_int, nm1):
    """|w|^(n-1): multiplications for an integer exponent, ``**`` otherwise."""
    if nm1_int == 2:
        return aw * aw
    if nm1_int >= 0:
        p = 1.0
        for _ in range(nm1_int):
            p *= aw
        return p
    return aw**nm1


@numba.njit(inline="always", **_JIT)
def _bouc_wen(v, w, a_d, b_d, l_d, nm1_int, nm1):
    """Eq (3) with Delta = 0: (A v - beta0 |v| |w|^(n-1) w - lam v |w|^n) / D."""
    aw = abs(w)
    p = _abs_pow(aw, nm1_int, nm1)  # |w|^(n-1); |w|^n = p |w|
    return a_d * v - p * (b_d * abs(v) * w + l_d * v * aw)


@numba.njit(inline="always", **_JIT)
def _accel_at(accel, rec_dt, t):
    """a_g(t): linear in the record, the last sample up to 1e-6 samples past it, zero
    after that and before 0 (as the core)."""
    pos = t * (1.0 / rec_dt)
    if not pos >= 0.0:
        return 0.0
    k = int(pos)  # floor, as pos >= 0
    last = accel.size - 1
    if k >= last:
        return accel[last] if pos <= last + 1e-6 else 0.0
    return accel[k] + (pos - k) * (accel[k + 1] - accel[k])


@numba.njit(**_JIT)
def fill_inputs(
    accel, rec_dt, m, fault_da, fault_start, fault_end, dt, f_node, f_mid, da_node, da_mid, da_end
):
    """Pre-interpolate the force f = -m a_g and the fault dA at the RK4 stage times:
    ``*_node[k]`` at k dt, ``*_mid[k]`` at (k + 1/2) dt, and ``da_end[k]``, the fault's
    limit from the left at (k + 1) dt, for the end stage of step k (as the Rust core)."""
    f_node[0] = -m * _accel_at(accel, rec_dt, 0.0)
    da_node[0] = fault_da if (fault_start <= 0.0 < fault_end) else 0.0
    for k in range(f_mid.size):
        tm = (k + 0.5) * dt
        te = (k + 1) * dt
        f_mid[k] = -m * _accel_at(accel, rec_dt, tm)
        da_mid[k] = fault_da if (tm >= fault_start and tm < fault_end) else 0.0
        f_node[k + 1] = -m * _accel_at(accel, rec_dt, te)
        da_node[k + 1] = fault_da if (te >= fault_start and te < fault_end) else 0.0
        da_end[k] = fault_da if (te > fault_start and te <= fault_end) else 0.0


@numba.njit(inline="always", **_JIT)
def _plant_rhs(x, v, w, f, da, consts):
    """[x', v', w'], eqs (4)-(8); ``consts`` as built in :func:`simulate` (a tuple keeps
    the call sites short; numba unpacks it at compile time)."""
    c, inv_m, inv_d, k_lin, k_hys, on_v, on_acc, a_d, b_d, l_d, nm1_int, nm1 = consts
    phi = k_lin * x + k_hys * w  # eq (2)
    acc = (f - c * v - phi) * inv_m  # eq (1): m x'' + c x' + Phi = f
    fault = (on_v * da * v + on_acc * da * acc) * inv_d  # eqs (7)-(8)
    return v, acc, _bouc_wen(v, w, a_d, b_d, l_d, nm1_int, nm1) + fault


@numba.njit(**_JIT)
def simulate(
    f_node,
    f_mid,
    da_node,
    da_mid,
    da_end,
    dt,
    m,
    c,
    kappa,
    alpha0,
    D,
    A,
    beta0,
    lam,
    n,
    nm1_int,
    on_v,
    on_acc,
    x_out,
    v_out,
    w_out,
    phi_out,
):
    """RK4 on the plant [x, v, w] from rest; returns the first index whose state is not
    finite, or -1."""
    inv_m = 1.0 / m
    inv_d = 1.0 / D
    k_lin = alpha0 * kappa
    k_hys = (1.0 - alpha0) * D * kappa
    a_d, b_d, l_d, nm1 = A / D, beta0 / D, lam / D, n - 1.0
    consts = (c, inv_m, inv_d, k_lin, k_hys, on_v, on_acc, a_d, b_d, l_d, nm1_int, nm1)
    h2, h6 = 0.5 * dt, dt / 6.0
    x = v = w = 0.0
    steps = f_mid.size
    x_out[0], v_out[0], w_out[0], phi_out[0] = 0.0, 0.0, 0.0, 0.0
    for k in range(steps):
        f0, fm, f1 = f_node[k], f_mid[k], f_node[k + 1]
        d0, dm, d1 = da_node[k], da_mid[k], da_end[k]
        ax, av, aw = _plant_rhs(x, v, w, f0, d0, consts)
        bx, bv, bw = _plant_rhs(x + h2 * ax, v + h2 * av, w + h2 * aw, fm, dm, consts)
        cx, cv, cw = _plant_rhs(x + h2 * bx, v + h2 * bv, w + h2 * bw, fm, dm, consts)
        ex, ev, ew = _plant_rhs(x + dt * cx, v + dt * cv, w + dt * cw, f1, d1, consts)
        x = x + (ax + (bx + cx) * 2.0 + ex) * h6
        v = v + (av + (bv + cv) * 2.0 + ev) * h6
        w = w + (aw + (bw + cw) * 2.0 + ew) * h6
        if not (np.isfinite(x) and np.isfinite(v) and np.isfinite(w)):
            return k + 1
        x_out[k + 1], v_out[k + 1], w_out[k + 1] = x, v, w
        phi_out[k + 1] = k_lin * x + k_hys * w  # eq (2)
    return -1


@numba.njit(inline="always", **_JIT)
def _detector_rhs(yh, z, xh, vh, wh, xm, vm, pm, consts):
    """[y_hat', z', x_h', y_h', w_h'], eqs (9)-(15); ``consts`` as built in :func:`detect`."""
    k1, k2, k2_m, v_gain, c, inv_m, k_lin, k_hys, a_d, b_d, l_d, nm1_int, nm1 = consts
    f_hat = z + xm + k2_m * vm  # eq (11): f_hat = z + x + k2 m v
    dyh = k1 * (vm - yh) + (f_hat - pm - c * vm) * inv_m  # eq (9)
    dz = -k2 * z - yh + v_gain * vm - k2 * xm + k2 * pm  # eq (10)
    u = (-(pm - k_lin * xm) + k_hys * wh) * inv_m  # control law u
    dvh = (f_hat - c * vh - k_lin * xh - k_hys * wh) * inv_m + u  # eq (14)
    dwh = _bouc_wen(vh, wh, a_d, b_d, l_d, nm1_int, nm1)  # eq (15), driven by y_h
    return dyh, dz, vh, dvh, dwh  # eq (13): x_h' = y_h


@numba.njit(**_JIT)
def detect(
    x,
    v,
    phi,
    h,
    m,
    c,
    kappa,
    alpha0,
    D,
    A,
    beta0,
    lam,
    n,
    nm1_int,
    k1,
    k2,
    K,
    f_hat,
    y_hat,
    y_hat_dot,
    x_h,
    y_h,
    w_h,
    w_hat,
    w_hat_dot,
    w_h_dot,
    residual,
):
    """Observer (9)-(11) + healthy model (13)-(15), one RK4 step per sample interval with
    linearly interpolated inputs; the not-a-knot spline slopes of w_hat (O(N) Thomas
    solve; ``residual`` is its scratch until the end); residual (16). Returns the first
    index whose state is not finite, or -1."""
    inv_m = 1.0 / m
    k_lin = alpha0 * kappa
    k_hys = (1.0 - alpha0) * D * kappa
    a_d, b_d, l_d, nm1 = A / D, beta0 / D, lam / D, n - 1.0
    k2_m = k2 * m
    v_gain = k2 * c - k2 * k2 * m
    consts = (k1, k2, k2_m, v_gain, c, inv_m, k_lin, k_hys, a_d, b_d, l_d, nm1_int, nm1)
    h2, h6 = 0.5 * h, h / 6.0
    size = x.size

    # Initial conditions at sample 0: y_hat = v0, f_hat(0) = phi0 + c v0, healthy model on
    # the measured state.
    x0, v0, p0 = x[0], v[0], phi[0]
    yh = v0
    z = (p0 + c * v0) - x0 - k2_m * v0
    xh = x0
    vh = v0
    wh = (p0 - k_lin * x0) / k_hys
    for i in range(size):
        xi, vi, pi = x[i], v[i], phi[i]
        if i > 0:
            xa, va, pa = x[i - 1], v[i - 1], phi[i - 1]
            xm, vm, pm = 0.5 * (xa + xi), 0.5 * (va + vi), 0.5 * (pa + pi)  # midpoint input
            a0, a1, a2, a3, a4 = _detector_rhs(yh, z, xh, vh, wh, xa, va, pa, consts)
            b0, b1, b2, b3, b4 = _detector_rhs(
                yh + h2 * a0, z + h2 * a1, xh + h2 * a2, vh + h2 * a3, wh + h2 * a4, xm, vm, pm,
                consts,
            )  # fmt: skip
            c0, c1, c2, c3, c4 = _detector_rhs(
                yh + h2 * b0, z + h2 * b1, xh + h2 * b2, vh + h2 * b3, wh + h2 * b4, xm, vm, pm,
                consts,
            )  # fmt: skip
            e0, e1, e2, e3, e4 = _detector_rhs(
                yh + h * c0, z + h * c1, xh + h * c2, vh + h * c3, wh + h * c4, xi, vi, pi,
                consts,
            )  # fmt: skip
            yh = yh + (a0 + (b0 + c0) * 2.0 + e0) * h6
            z = z + (a1 + (b1 + c1) * 2.0 + e1) * h6
            xh = xh + (a2 + (b2 + c2) * 2.0 + e2) * h6
            vh = vh + (a3 + (b3 + c3) * 2.0 + e3) * h6
            wh = wh + (a4 + (b4 + c4) * 2.0 + e4) * h6
            if not (
                np.isfinite(yh)
                and np.isfinite(z)
                and np.isfinite(xh)
                and np.isfinite(vh)
                and np.isfinite(wh)
            ):
                return i
        fh = z + xi + k2_m * vi  # eq (11)
        f_hat[i] = fh
        y_hat[i] = yh
        y_hat_dot[i] = k1 * (vi - yh) + (fh - pi - c * vi) * inv_m  # eq (9)
        x_h[i] = xh
        y_h[i] = vh
        w_h[i] = wh
        w_hat[i] = (pi - k_lin * xi) / k_hys  # eq (2) inverted
        w_h_dot[i] = _bouc_wen(vh, wh, a_d, b_d, l_d, nm1_int, nm1)  # eq (15)

    # Not-a-knot spline slopes s of w_hat (uniform step h), Thomas algorithm:
    #   row 0:        s0 + 2 s1              = (-5 y0 + 4 y1 + y2) / (2h)
    #   rows 1..N-2:  s_{i-1} + 4 s_i + s_{i+1} = 3 (y_{i+1} - y_{i-1}) / h
    #   row N-1:      2 s_{N-2} + s_{N-1}    = (5 y_{N-1} - 4 y_{N-2} - y_{N-3}) / (2h)
    # residual[] holds the eliminated super-diagonal, w_hat_dot[] the eliminated rhs.
    y = w_hat
    s = w_hat_dot
    cp = residual
    inv_h = 1.0 / h
    cp[0] = 2.0
    s[0] = (-5.0 * y[0] + 4.0 * y[1] + y[2]) * 0.5 * inv_h
    for i in range(1, size - 1):
        pivot = 4.0 - cp[i - 1]
        cp[i] = 1.0 / pivot
        s[i] = (3.0 * (y[i + 1] - y[i - 1]) * inv_h - s[i - 1]) / pivot
    last = size - 1
    rhs = (5.0 * y[last] - 4.0 * y[last - 1] - y[last - 2]) * 0.5 * inv_h
    pivot = 1.0 - 2.0 * cp[last - 1]
    s[last] = (rhs - 2.0 * s[last - 1]) / pivot
    for i in range(last - 1, -1, -1):
        s[i] -= cp[i] * s[i + 1]
    for i in range(size):
        residual[i] = K * (s[i] - w_h_dot[i])  # eq (16)
    return -1
