"""Peer detectors: unscented Kalman filters (filterpy) that track the Bouc-Wen amplitude A.

The usual way to detect a stiffness fault of a hysteretic isolator is joint state and
parameter estimation: put the parameter that the fault changes into the state as a random
walk and let a nonlinear Kalman filter follow it. A stiffness fault of mrfault (docs/method.md
§2, eq (7)) turns ``A`` into ``A + dA`` in the Bouc-Wen law, so tracking ``A`` is exactly
tracking that fault; a damping fault (eq (8), ``dA v' / D`` added to ``w'``) is outside the
filter's model, and it can only read it as some change of ``A``.

Two peers, both built on ``filterpy.kalman.UnscentedKalmanFilter`` with
``MerweScaledSigmaPoints``:

- :class:`PlantUKF`: state ``(x, v, w, A)``, given the *true* ground acceleration ``a_g``
  (as such detectors usually are), process model the plant (docs/method.md eqs (4)-(6))::

      x' = v
      v' = -a_g - (c/m) v - (alpha0 kappa/m) x - ((1 - alpha0) D kappa/m) w
      w' = (A v - beta0 |v| |w|^(n-1) w - lam v |w|^n) / D
      A' = white noise (random walk)

  integrated by one RK4 step per sample with ``a_g`` linear between the record's samples
  (as mrfault's plant sees it); measurements ``x``, ``v`` and
  ``Phi = alpha0 kappa x + (1 - alpha0) D kappa w`` (eq (2)), each with its sensor noise.
- :class:`BoucWenUKF`: state ``(w, A)`` on the Bouc-Wen law (3) alone, driven by the
  *measured* velocity (linear between samples), measuring
  ``w_hat = (Phi - alpha0 kappa x) / ((1 - alpha0) D kappa)`` (eq (16)): no ground
  acceleration, no observer.

Either returns the estimate ``dA_hat = A_hat - A`` per sample; :func:`decide` turns it into
a verdict with mrfault's default threshold (0.025) and its ``confirm`` debounce, and
:class:`PeerDetection` packages both with the attributes that ``mrfault.evaluation`` scores
(``t``, ``verdict``, ``alarm``, ``events``, ``stiffness``, ``damping``,
``smoothed_residual``), so that the peers' rows follow the evaluation's rules exactly.

filterpy is in the ``bench`` extra; it is imported when a filter is built.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import require
from ._common import full_params

__all__ = [
    "DEFAULT_THRESHOLD",
    "BoucWenUKF",
    "PeerAlarm",
    "PeerDetection",
    "PlantUKF",
    "decide",
    "determined",
]

#: mrfault's default threshold on |dA| (``crates/mrfault-core/src/sequential.rs``: half the
#: smallest fault size of interest, 0.05).
DEFAULT_THRESHOLD = 0.025
#: The peers' debounce [s]: an exceedance must last this long before the peer raises an
#: alarm (mrfault's CUSUM ceiling was 0.1 s when docs/evaluating.md's peer figures were taken;
#: it is 0.05 s now, a change that can only make the peers faster, not mrfault slower).
DEFAULT_CONFIRM = 0.1
#: mrfault's default warm-up [s] (``detect(warmup=0.5)``): no verdict until the building
#: has moved (rms velocity over ``DEFAULT_MEMORY`` at least ``DEFAULT_MIN_VELOCITY``) for
#: this long, mrfault's rule (``detect(memory=0.3, min_velocity=0.01)``).
DEFAULT_WARMUP = 0.5
DEFAULT_MEMORY = 0.3
DEFAULT_MIN_VELOCITY = 0.01

#: Random-walk intensity of A [1/sqrt(s)]: the standard deviation A may drift in one
#: second. Tuned on El Centro 180, Loma Prieta Corralitos 000 and San Fernando Pacoima 164
#: with the evaluation's noise at 1 kHz (stiffness -0.05 at the Arias-quarter onset): 0.03
#: and 0.1 both raise the first alarm 0.11-0.18 s after the onset (0.1 s of it the
#: debounce), but 0.1 lets the healthy |dA_hat| reach 0.03-0.06 in the 2 s before the
#: onset, 0.03 only 0.014-0.033.
DEFAULT_Q_A = 0.03
#: Prior standard deviation of A at the first sample (the nominal A is believed to 5 %).
PRIOR_SD_A = 0.05
#: Floors of the measurement standard deviations, for noise-free data (a Kalman filter
#: needs R > 0): far below the evaluation's 0.1 mm, 1 mm/s and 1 kN.
FLOOR_SD = {"x": 1e-7, "v": 1e-6, "phi": 1.0}
#: Process noise of the plant states per second (model error of one RK4 step per sample
#: against the plant's 1 kHz simulation), standard deviations [m, m/s, -] per sqrt(s).
PLANT_Q = {"x": 1e-5, "v": 1e-3, "w": 1e-4}

# Sigma points: alpha = 1, beta = 2, kappa = 0 keeps every weight non-negative (the
# central covariance weight is 2), so the predicted covariance stays positive definite
# with states whose scales differ by 1e8.
_ALPHA, _BETA, _KAPPA = 1.0, 2.0, 0.0


def _sd(noise: dict | None, key: str) -> float:
    value = float((noise or {}).get(key, 0.0))
    return max(value, FLOOR_SD[key])


class PlantUKF:
    """UKF on ``(x, v, w, A)`` given the true ground acceleration (module docstring).

    Parameters
    ----------
    params : dict, optional
        The isolator's parameters (keys of ``mrfault.IsolatorParams``); default the paper's.
    dt : float
        Sampling interval of the measurements [s].
    noise : dict, optional
        Sensor noise standard deviations ``{"x": m, "v": m/s, "phi": N}`` (the evaluation's
        ``DEFAULT_NOISE`` form); missing or zero entries get the floors ``FLOOR_SD``.
    q_a : float, optional
        Random-walk intensity of ``A`` [1/sqrt(s)].
    """

    def __init__(
        self,
        params: dict | None = None,
        *,
        dt: float,
        noise: dict | None = None,
        q_a: float = DEFAULT_Q_A,
    ) -> None:
        kalman = require("filterpy.kalman", "the UKF peer")
        p = full_params(params)
        self.p, self.dt = p, float(dt)
        self._k_el = p["alpha0"] * p["kappa"]
        self._k_hy = (1.0 - p["alpha0"]) * p["D"] * p["kappa"]
        self._bw = (p["beta0"], p["lam"], p["n"] - 1.0, p["n"], 1.0 / p["D"])
        self._mech = (p["c"] / p["m"], self._k_el / p["m"], self._k_hy / p["m"])
        points = kalman.MerweScaledSigmaPoints(4, alpha=_ALPHA, beta=_BETA, kappa=_KAPPA)
        ukf = kalman.UnscentedKalmanFilter(
            dim_x=4, dim_z=3, dt=self.dt, hx=self._hx, fx=self._fx, points=points
        )
        sx, sv, sphi = _sd(noise, "x"), _sd(noise, "v"), _sd(noise, "phi")
        ukf.R = np.diag([sx**2, sv**2, sphi**2])
        ukf.Q = np.diag([PLANT_Q["x"] ** 2, PLANT_Q["v"] ** 2, PLANT_Q["w"] ** 2, q_a**2])
        ukf.Q *= self.dt
        self._prior_sd = (sx, sv, math.hypot(sphi, self._k_el * sx) / self._k_hy)
        self.ukf = ukf

    def _fx(self, s: np.ndarray, dt: float, ag0: float, agm: float, ag1: float) -> np.ndarray:
        """One RK4 step of eqs (4)-(6) with A held; ``ag0, agm, ag1`` at the step's start,
        midpoint and end. Scalar Python on locals: filterpy calls it once per sigma point."""
        x, v, w, a = float(s[0]), float(s[1]), float(s[2]), float(s[3])
        beta0, lam, n1, n, inv_d = self._bw
        c_m, kel_m, khy_m = self._mech
        h, half = dt, 0.5 * dt
        # Stage 1.
        aw = abs(w)
        dw1 = (a * v - beta0 * abs(v) * aw**n1 * w - lam * v * aw**n) * inv_d
        dv1 = -ag0 - c_m * v - kel_m * x - khy_m * w
        dx1 = v
        # Stage 2.
        x2, v2, w2 = x + half * dx1, v + half * dv1, w + half * dw1
        aw = abs(w2)
        dw2 = (a * v2 - beta0 * abs(v2) * aw**n1 * w2 - lam * v2 * aw**n) * inv_d
        dv2 = -agm - c_m * v2 - kel_m * x2 - khy_m * w2
        dx2 = v2
        # Stage 3.
        x3, v3, w3 = x + half * dx2, v + half * dv2, w + half * dw2
        aw = abs(w3)
        dw3 = (a * v3 - beta0 * abs(v3) * aw**n1 * w3 - lam * v3 * aw**n) * inv_d
        dv3 = -agm - c_m * v3 - kel_m * x3 - khy_m * w3
        dx3 = v3
        # Stage 4.
        x4, v4, w4 = x + h * dx3, v + h * dv3, w + h * dw3
        aw = abs(w4)
        dw4 = (a * v4 - beta0 * abs(v4) * aw**n1 * w4 - lam * v4 * aw**n) * inv_d
        dv4 = -ag1 - c_m * v4 - kel_m * x4 - khy_m * w4
        dx4 = v4
        sixth = h / 6.0
        return np.array(
            [
                x + sixth * (dx1 + 2.0 * dx2 + 2.0 * dx3 + dx4),
                v + sixth * (dv1 + 2.0 * dv2 + 2.0 * dv3 + dv4),
                w + sixth * (dw1 + 2.0 * dw2 + 2.0 * dw3 + dw4),
                a,
            ]
        )

    def _hx(self, s: np.ndarray) -> np.ndarray:
        return np.array([s[0], s[1], self._k_el * s[0] + self._k_hy * s[2]])

    def run(
        self,
        t: np.ndarray,
        x: np.ndarray,
        v: np.ndarray,
        phi: np.ndarray,
        accel: np.ndarray,
        rec_dt: float,
    ) -> np.ndarray:
        """Filter the measurements; returns ``dA_hat = A_hat - A`` at every sample.

        ``accel`` [m/s^2] is the true ground acceleration sampled every ``rec_dt`` s,
        interpolated linearly at each step's start, midpoint and end (zero outside it).
        """
        t = np.asarray(t, dtype=float)
        rec_t = np.arange(len(accel)) * rec_dt
        stages = np.interp(
            np.concatenate([t, t + 0.5 * self.dt]), rec_t, accel, left=0.0, right=0.0
        )
        ag, agm = stages[: len(t)], stages[len(t) :]
        ukf = self.ukf
        w0 = (phi[0] - self._k_el * x[0]) / self._k_hy
        ukf.x = np.array([x[0], v[0], w0, self.p["A"]])
        ukf.P = np.diag([s**2 for s in self._prior_sd] + [PRIOR_SD_A**2])
        out = np.empty(len(t))
        out[0] = 0.0
        z = np.empty(3)
        for k in range(1, len(t)):
            ukf.predict(ag0=ag[k - 1], agm=agm[k - 1], ag1=ag[k])
            z[0], z[1], z[2] = x[k], v[k], phi[k]
            ukf.update(z)
            out[k] = ukf.x[3] - self.p["A"]
        return out


class BoucWenUKF:
    """UKF on ``(w, A)``: the Bouc-Wen law driven by the measured velocity, measuring
    ``w_hat`` (module docstring). No ground acceleration, no observer.

    Parameters are those of :class:`PlantUKF`. The velocity noise enters through the
    input: a step integrates ``A v / D`` over ``dt``, so white velocity noise of standard
    deviation ``sigma_v`` adds ``(A dt sigma_v / D)^2`` to the variance of ``w`` per step.
    """

    def __init__(
        self,
        params: dict | None = None,
        *,
        dt: float,
        noise: dict | None = None,
        q_a: float = DEFAULT_Q_A,
    ) -> None:
        kalman = require("filterpy.kalman", "the UKF peer")
        p = full_params(params)
        self.p, self.dt = p, float(dt)
        self._k_el = p["alpha0"] * p["kappa"]
        self._k_hy = (1.0 - p["alpha0"]) * p["D"] * p["kappa"]
        self._bw = (p["beta0"], p["lam"], p["n"] - 1.0, p["n"], 1.0 / p["D"])
        points = kalman.MerweScaledSigmaPoints(2, alpha=_ALPHA, beta=_BETA, kappa=_KAPPA)
        ukf = kalman.UnscentedKalmanFilter(
            dim_x=2, dim_z=1, dt=self.dt, hx=self._hx, fx=self._fx, points=points
        )
        sx, sv, sphi = _sd(noise, "x"), _sd(noise, "v"), _sd(noise, "phi")
        self._sd_w = math.hypot(sphi, self._k_el * sx) / self._k_hy
        ukf.R = np.array([[self._sd_w**2]])
        sd_input = p["A"] * self.dt * sv / p["D"]
        ukf.Q = np.diag([sd_input**2 + PLANT_Q["w"] ** 2 * self.dt, q_a**2 * self.dt])
        self.ukf = ukf

    def _fx(self, s: np.ndarray, dt: float, v0: float, v1: float) -> np.ndarray:
        """One RK4 step of eq (3) with A held, the velocity linear from v0 to v1."""
        w, a = float(s[0]), float(s[1])
        beta0, lam, n1, n, inv_d = self._bw
        vm = 0.5 * (v0 + v1)
        half = 0.5 * dt
        aw = abs(w)
        k1 = (a * v0 - beta0 * abs(v0) * aw**n1 * w - lam * v0 * aw**n) * inv_d
        w2 = w + half * k1
        aw = abs(w2)
        k2 = (a * vm - beta0 * abs(vm) * aw**n1 * w2 - lam * vm * aw**n) * inv_d
        w3 = w + half * k2
        aw = abs(w3)
        k3 = (a * vm - beta0 * abs(vm) * aw**n1 * w3 - lam * vm * aw**n) * inv_d
        w4 = w + dt * k3
        aw = abs(w4)
        k4 = (a * v1 - beta0 * abs(v1) * aw**n1 * w4 - lam * v1 * aw**n) * inv_d
        return np.array([w + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4), a])

    @staticmethod
    def _hx(s: np.ndarray) -> np.ndarray:
        return s[:1]

    def run(self, t: np.ndarray, x: np.ndarray, v: np.ndarray, phi: np.ndarray) -> np.ndarray:
        """Filter the measurements; returns ``dA_hat = A_hat - A`` at every sample."""
        w_hat = np.asarray(phi, dtype=float) - self._k_el * np.asarray(x, dtype=float)
        w_hat /= self._k_hy
        v = np.asarray(v, dtype=float)
        ukf = self.ukf
        ukf.x = np.array([w_hat[0], self.p["A"]])
        ukf.P = np.diag([self._sd_w**2, PRIOR_SD_A**2])
        out = np.empty(len(w_hat))
        out[0] = 0.0
        z = np.empty(1)
        for k in range(1, len(w_hat)):
            ukf.predict(v0=v[k - 1], v1=v[k])
            z[0] = w_hat[k]
            ukf.update(z)
            out[k] = ukf.x[1] - self.p["A"]
        return out


@dataclass(frozen=True)
class PeerAlarm:
    """One alarm of a peer: the kind is always 1 (``mf.Verdict.STIFFNESS``), the only one
    a filter tracking A can name; ``start`` is its first exceedance [s], ``end`` the first
    sample back under the threshold (None if it lasts to the end), ``raised`` when the
    debounce raised it [s] (as ``mf.Alarm.raised``, which ``mrfault.evaluation`` scores
    false alarms by)."""

    start: float
    end: float | None
    delta_a: float
    raised: float
    kind: int = 1


@dataclass(frozen=True)
class PeerDetection:
    """A peer's per-sample output, with the attributes ``mrfault.evaluation`` scores."""

    t: np.ndarray
    stiffness: np.ndarray
    verdict: np.ndarray
    events: list = field(default_factory=list)

    @property
    def alarm(self) -> np.ndarray:
        return self.verdict > 0

    @property
    def damping(self) -> np.ndarray:
        """The peers estimate no damping size: NaN throughout."""
        return np.full(len(self.t), np.nan)

    @property
    def smoothed_residual(self) -> np.ndarray:
        """The peers' residual is their size estimate."""
        return self.stiffness


def determined(
    t: np.ndarray,
    v: np.ndarray,
    *,
    memory: float = DEFAULT_MEMORY,
    min_velocity: float = DEFAULT_MIN_VELOCITY,
    warmup: float = DEFAULT_WARMUP,
) -> np.ndarray:
    """mrfault's warm-up gate on the measured velocity: a sample may carry a verdict once
    the rms velocity over an exponential memory (``l = exp(-dt / memory)``) has been at
    least ``min_velocity`` for ``warmup`` s in a row (docs/method.md §7, "Sequential test")."""
    v = np.asarray(v, dtype=float)
    dt = float(t[1] - t[0])
    forget = math.exp(-dt / memory)
    out = np.zeros(len(v), dtype=bool)
    need = warmup - 1e-9 * dt
    v2 = weight = run = 0.0
    floor2 = min_velocity * min_velocity
    for k, vk in enumerate(v.tolist()):
        v2 = forget * v2 + vk * vk
        weight = forget * weight + 1.0
        if v2 / weight >= floor2 and v2 > 0.0:
            run += dt
            out[k] = run >= need
        else:
            run = 0.0
    return out


def decide(
    t: np.ndarray,
    delta_a: np.ndarray,
    v: np.ndarray,
    *,
    threshold: float = DEFAULT_THRESHOLD,
    confirm: float = DEFAULT_CONFIRM,
    warmup: float = DEFAULT_WARMUP,
) -> PeerDetection:
    """Verdicts from a size estimate: STIFFNESS (1) once ``|dA_hat| > threshold`` has held
    for ``confirm`` s, until it drops back to the threshold; none where :func:`determined`
    (on the measured velocity ``v``, with ``warmup``) is False.

    Each such alarm is a :class:`PeerAlarm` starting at its first exceedance, with the
    mean estimate over the alarm as its size.
    """
    t = np.asarray(t, dtype=float)
    delta_a = np.asarray(delta_a, dtype=float)
    over = (np.abs(delta_a) > threshold) & determined(t, v, warmup=warmup)
    verdict = np.zeros(len(t), dtype=np.int8)
    events = []
    dt = float(t[1] - t[0])
    need = max(int(round(confirm / dt)), 1)
    edges = np.flatnonzero(np.diff(np.concatenate([[0], over.astype(np.int8), [0]])))
    for first, stop in zip(edges[::2], edges[1::2]):
        if stop - first < need:
            continue
        verdict[first + need - 1 : stop] = 1
        end = float(t[stop]) if stop < len(t) else None
        events.append(PeerAlarm(float(t[first]), end, float(np.mean(delta_a[first:stop])),
                                float(t[first + need - 1])))
    return PeerDetection(t, delta_a, verdict, events)
