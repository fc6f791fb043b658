"""What both baselines share: the paper's defaults, the time grid, the fault profile.

These follow the conventions of the Rust core (``crates/mrfault-core``) so that the
baselines solve exactly the problem ``mrfault.simulate`` + ``mrfault.detect`` solve:

- grid ``t_k = k dt``, ``k = 0 .. floor(duration/dt (1 + 1e-12))`` (the factor keeps
  53.71 s / 1 ms at 53 710 steps although the quotient rounds just below it);
- step ``k`` runs from ``k dt`` to ``(k + 1) dt`` (its end is reused as the start of step
  ``k + 1``), with its midpoint at ``(k + 1/2) dt``;
- ``a_g`` linearly interpolated from the record at ``position = t * (1 / rec_dt)``; the
  last sample up to 1e-6 samples past it, zero after that (and before 0);
- step fault ``dA(t) = delta_a`` on ``[start, end)``.
"""

from __future__ import annotations

import math

import numpy as np

#: Keys of the isolator's parameters and of the detector's gains, as the keyword arguments
#: of ``mrfault.IsolatorParams`` and ``mrfault.DetectorGains``.
PARAM_KEYS = ("m", "c", "kappa", "alpha0", "D", "A", "beta0", "lam", "n")
GAIN_KEYS = ("k1", "k2", "K")


def _paper_defaults() -> tuple[dict, dict]:
    """The paper's isolator (Section 4) and gains, read from mrfault, where they are
    defined once (``IsolatorParams::default()`` and ``DetectorGains::default()`` of the
    Rust core): the baselines compute the same problem as mrfault by construction."""
    import mrfault as mf

    params, gains = mf.IsolatorParams(), mf.DetectorGains()
    return (
        {k: float(getattr(params, k)) for k in PARAM_KEYS},
        {k: float(getattr(gains, k)) for k in GAIN_KEYS},
    )


#: The paper's isolator, SI units, and its detector design values (from mrfault).
PAPER_PARAMS, PAPER_GAINS = _paper_defaults()
FAULT_KINDS = ("stiffness", "damping")

# Relative slack on duration/dt before flooring, as in the Rust core's simulate().
_GRID_SLACK = 1e-12


def full_params(params: dict | None) -> dict:
    """``params`` completed with the paper's values for missing keys, as floats."""
    out = dict(PAPER_PARAMS)
    out.update(params or {})
    return {k: float(out[k]) for k in PARAM_KEYS}


def full_gains(gains: dict | None) -> dict:
    """``gains`` completed with the paper's values for missing keys, as floats."""
    out = dict(PAPER_GAINS)
    out.update(gains or {})
    return {k: float(out[k]) for k in GAIN_KEYS}


def check_fault(fault: dict | None) -> dict | None:
    """Validate a fault dict ``{"kind"?, "delta_a", "start", "end"}``; kind defaults to
    ``"stiffness"``. Returns a normalised copy, or None for no fault."""
    if fault is None:
        return None
    kind = fault.get("kind", "stiffness")
    if kind not in FAULT_KINDS:
        raise ValueError(f"fault kind must be one of {FAULT_KINDS}, got {kind!r}")
    out = {
        "kind": kind,
        "delta_a": float(fault["delta_a"]),
        "start": float(fault["start"]),
        "end": float(fault["end"]),
    }
    if not out["end"] > out["start"]:
        raise ValueError(f"fault end must be > start = {out['start']}, got {out['end']}")
    return out


def grid_steps(duration: float, dt: float) -> int:
    """Number of steps on ``[0, duration]``: floor(duration/dt (1 + 1e-12))."""
    if not dt > 0:
        raise ValueError(f"dt must be > 0, got {dt}")
    if not duration >= 0:
        raise ValueError(f"duration must be >= 0, got {duration}")
    return math.floor(duration / dt * (1.0 + _GRID_SLACK))


def record_duration(accel: np.ndarray, rec_dt: float) -> float:
    """(len(accel) - 1) rec_dt."""
    return (accel.size - 1) * rec_dt


def check_record(accel, rec_dt: float) -> np.ndarray:
    """The record as a contiguous 1-D float64 array with >= 2 finite samples."""
    accel = np.ascontiguousarray(accel, dtype=np.float64)
    if accel.ndim != 1 or accel.size < 2:
        raise ValueError("accel must be 1-D with at least 2 samples")
    if not np.all(np.isfinite(accel)):
        raise ValueError("accel must be finite")
    if not (math.isfinite(rec_dt) and rec_dt > 0):
        raise ValueError(f"rec_dt must be a finite number > 0, got {rec_dt}")
    return accel


def stage_times(steps: int, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """``(nodes, mids)``: ``nodes[k] = k dt`` (the end of step k - 1 and the start of step
    k), ``mids[k] = (k + 1/2) dt``."""
    k = np.arange(steps + 1, dtype=np.float64)
    return k * dt, (k[:-1] + 0.5) * dt


#: As the core: a time up to this many samples past the last one is still the last sample.
END_SLACK = 1e-6


def ground_at(accel: np.ndarray, rec_dt: float, times: np.ndarray) -> np.ndarray:
    """``a_g(times)``, linear in the record, ``accel[-1]`` at its last instant and zero
    after it or before 0 (vectorised; the same arithmetic as the Rust core)."""
    pos = np.asarray(times, dtype=np.float64) * (1.0 / rec_dt)
    last = accel.size - 1
    out = np.zeros_like(pos)
    k = np.floor(np.where(pos >= 0.0, pos, 0.0)).astype(np.int64)
    inside = (pos >= 0.0) & (k < last)
    ki = k[inside]
    frac = pos[inside] - ki
    out[inside] = accel[ki] + frac * (accel[ki + 1] - accel[ki])
    out[(pos >= last) & (pos <= last + END_SLACK)] = accel[last]
    return out


def fault_at(fault: dict | None, times: np.ndarray) -> np.ndarray:
    """``dA(times)``: ``delta_a`` on ``[start, end)``, zero elsewhere and with no fault."""
    times = np.asarray(times, dtype=np.float64)
    if fault is None:
        return np.zeros_like(times)
    active = (times >= fault["start"]) & (times < fault["end"])
    return np.where(active, fault["delta_a"], 0.0)


def fault_coefficients(fault: dict | None) -> tuple[float, float]:
    """``(on_v, on_accel)``: 1/0 weights of ``dA v / D`` (stiffness) and ``dA v' / D``
    (damping) in ``w'``, eqs (7)-(8)."""
    if fault is None:
        return 0.0, 0.0
    return (1.0, 0.0) if fault["kind"] == "stiffness" else (0.0, 1.0)


def integer_exponent(n: float) -> int:
    """``n - 1`` as an int if it is a whole number in 0..64 (the powi path), else -1."""
    nm1 = n - 1.0
    if nm1 == math.floor(nm1) and 0.0 <= nm1 <= 64.0:
        return int(nm1)
    return -1
