"""mrfault: real-time observer-based fault detection for MR dampers in base isolation.

An implementation of Y. Vidal, L. Acho, F. Pozo, *Fault Detection for Magnetorheological
Dampers in Base-Isolation Systems*, NOLCOS 2010: a seismic-force observer (eqs 9-11)
drives a healthy model of the Bouc-Wen isolator (eqs 13-15); the residual
``r = K (w_hat' - w_h')`` (eq 16) is near zero while the damper is healthy and tracks the
size of a stiffness (eq 7) or damping (eq 8) fault.

Quick start::

    import mrfault as mf

    gm = mf.records.el_centro()
    fault = mf.Fault.stiffness(delta_a=-0.2, start=10.0, end=20.0)
    sim = mf.simulate(gm, fault=fault)                   # the plant, eqs (1)-(8)
    res = mf.detect(sim.t, sim.x, sim.v, sim.phi)        # offline, eqs (9)-(16)
    sim, res = mf.simulate_detect(gm, fault=fault)       # the same, in one pass

    det = mf.Detector(dt=1e-3)                           # streaming, fixed lag
    rs = det.update_many(sim.x, sim.v, sim.phi)          # rs[i] = r[i - det.lag]

    noise = mf.SensorNoise(x=1e-4, v=1e-3, phi=1e3, seed=0)
    x, v, phi = noise.apply(sim)                         # measured: noise, bias, ADC

    df = mf.evaluate(["el_centro_1940_180"], seeds=3)    # a scenario grid (pandas)
    mf.evaluate_summary(df).detection                    # detection probability, delay
    mf.evaluate_roc(["el_centro_1940_180"], thresholds=[0.01, 0.025])   # vs false alarms

All arrays are 1-D float64 NumPy arrays in SI units. Errors derive from
:class:`MrFaultError`. Files are read and written by :mod:`mrfault.io`, records by
:mod:`mrfault.records`.
"""

from . import bearings, io, records, thresholds
from ._core import (
    Alarm,
    Detection,
    Detector,
    DetectorGains,
    Fault,
    GroundMotion,
    Identification,
    IsolatorParams,
    Monitor,
    MRDamper,
    SensorNoise,
    Simulation,
    Step,
    Superstructure,
    __version__,
    detect_many,
    predict_force,
    simulate,
    simulate_detect,
    simulate_many,
)
from ._errors import InputError, MrFaultError, ParameterError, SimulationDiverged
from ._verdict import Verdict
from .calibration import identify
from .evaluation import evaluate, evaluate_summary
from .roc import evaluate_roc, roc_table
from .sensors import detect

__all__ = [
    "Alarm",
    "Detection",
    "Detector",
    "DetectorGains",
    "Fault",
    "GroundMotion",
    "InputError",
    "IsolatorParams",
    "Monitor",
    "MRDamper",
    "MrFaultError",
    "ParameterError",
    "SensorNoise",
    "Simulation",
    "Superstructure",
    "SimulationDiverged",
    "Step",
    "__version__",
    "detect",
    "Verdict",
    "detect_many",
    "evaluate",
    "evaluate_roc",
    "evaluate_summary",
    "bearings",
    "io",
    "records",
    "roc_table",
    "thresholds",
    "Identification",
    "identify",
    "predict_force",
    "simulate",
    "simulate_detect",
    "simulate_many",
]


#: The deprecated names and what replaces them: the stand-alone least squares on a residual
#: of your own, superseded by the decision stage that :func:`detect` and :class:`Monitor`
#: run (smoothed, sized from the measured state, with a sequential test and alarm events).
_DEPRECATED = {
    "estimate_faults": "mrfault.detect (its result's stiffness, damping, verdict, events)",
    "FaultEstimator": "mrfault.Monitor (each step's stiffness, damping, verdict, alarm)",
    "FaultEstimates": "mrfault.Detection (what mrfault.detect returns)",
}


def __getattr__(name: str) -> object:
    # PEP 562: the deprecated names still work, with a warning dated at the caller's line
    # (stacklevel 2: the frame that wrote ``mf.estimate_faults`` or imported it).
    if name in _DEPRECATED:
        import warnings

        from . import _core

        warnings.warn(
            f"mrfault.{name} is deprecated and will be removed; use {_DEPRECATED[name]}",
            DeprecationWarning,
            stacklevel=2,
        )
        return getattr(_core, name)
    raise AttributeError(f"module 'mrfault' has no attribute {name!r}")


def __dir__() -> list[str]:
    # Only the public API: not the private modules (_core, _errors, _verdict) nor the
    # import machinery's names; the dunders of every module stay reachable as attributes.
    return sorted(__all__)
