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
    "__version__",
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

_FloatArray: TypeAlias = npt.NDArray[np.float64]
_BoolArray: TypeAlias = npt.NDArray[np.bool_]
#: A decision threshold on |dA|: both kinds, (stiffness, damping), or a mapping of the two.
_Threshold: TypeAlias = float | tuple[float, float] | Mapping[str, float]

# The defaults (``...``) are the paper's, defined once in the Rust core
# (IsolatorParams::default(), DetectorGains::default()).
@final
class IsolatorParams:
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
    def m(self) -> float: ...
    @property
    def c(self) -> float: ...
    @property
    def kappa(self) -> float: ...
    @property
    def alpha0(self) -> float: ...
    @property
    def D(self) -> float: ...
    @property
    def A(self) -> float: ...
    @property
    def beta0(self) -> float: ...
    @property
    def lam(self) -> float: ...
    @property
    def n(self) -> float: ...
    @property
    def w0(self) -> float: ...
    @property
    def w1(self) -> float | None: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...
    def replace(self, **changes: float) -> IsolatorParams: ...
    def to_dict(self) -> dict[str, float]: ...
    @classmethod
    def from_dict(cls, d: Mapping[str, float], *, strict: bool = False) -> IsolatorParams: ...
    @overload
    def to_json(self, path: None = None) -> str: ...
    @overload
    def to_json(self, path: str | os.PathLike[str]) -> None: ...
    @classmethod
    def from_json(cls, path: str | os.PathLike[str], *, strict: bool = False) -> IsolatorParams: ...
    def __hash__(self) -> int: ...
    def __getnewargs_ex__(self) -> tuple[tuple[()], dict[str, float]]: ...

@final
class DetectorGains:
    def __new__(cls, *, k1: float = ..., k2: float = ..., K: float = ...) -> DetectorGains: ...
    @property
    def k1(self) -> float: ...
    @property
    def k2(self) -> float: ...
    @property
    def K(self) -> float: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...
    def replace(self, **changes: float) -> DetectorGains: ...
    def to_dict(self) -> dict[str, float]: ...
    @classmethod
    def from_dict(cls, d: Mapping[str, float], *, strict: bool = False) -> DetectorGains: ...
    @overload
    def to_json(self, path: None = None) -> str: ...
    @overload
    def to_json(self, path: str | os.PathLike[str]) -> None: ...
    @classmethod
    def from_json(cls, path: str | os.PathLike[str], *, strict: bool = False) -> DetectorGains: ...
    def __hash__(self) -> int: ...
    def __getnewargs_ex__(self) -> tuple[tuple[()], dict[str, float]]: ...

@final
class GroundMotion:
    def __new__(cls, accel: npt.ArrayLike, dt: float, name: str = "") -> GroundMotion: ...
    @property
    def accel(self) -> _FloatArray: ...
    @property
    def dt(self) -> float: ...
    @property
    def name(self) -> str: ...
    @property
    def t(self) -> _FloatArray: ...
    @property
    def duration(self) -> float: ...
    def __len__(self) -> int: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...
    __hash__: None  # type: ignore[assignment]
    def __getnewargs__(self) -> tuple[_FloatArray, float, str]: ...

@final
class Fault:
    @staticmethod
    def stiffness(
        delta_a: float | None = None,
        start: float | None = None,
        end: float | None = None,
        *,
        profile: Sequence[npt.ArrayLike] | None = None,
    ) -> Fault: ...
    @staticmethod
    def damping(
        delta_a: float | None = None,
        start: float | None = None,
        end: float | None = None,
        *,
        profile: Sequence[npt.ArrayLike] | None = None,
    ) -> Fault: ...
    @staticmethod
    def coil(start: float | None = None, end: float | None = None) -> Fault: ...
    @staticmethod
    def stuck_voltage(
        level: float, start: float | None = None, end: float | None = None
    ) -> Fault: ...
    @property
    def kind(self) -> Literal["stiffness", "damping", "coil", "stuck_voltage"]: ...
    @overload
    def delta_a_at(self, t: float) -> float: ...
    @overload
    def delta_a_at(self, t: npt.ArrayLike) -> _FloatArray: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...
    __hash__: None  # type: ignore[assignment]
    def __reduce__(self) -> tuple[object, tuple[object, ...]]: ...

@final
class Simulation:
    @property
    def t(self) -> _FloatArray: ...
    @property
    def x(self) -> _FloatArray: ...
    @property
    def v(self) -> _FloatArray: ...
    @property
    def w(self) -> _FloatArray: ...
    @property
    def phi(self) -> _FloatArray: ...
    @property
    def f(self) -> _FloatArray: ...
    @property
    def delta_a(self) -> _FloatArray: ...
    @property
    def voltage(self) -> _FloatArray | None: ...
    @property
    def u(self) -> _FloatArray | None: ...
    @property
    def damper_force(self) -> _FloatArray | None: ...
    def __len__(self) -> int: ...

@final
class MRDamper:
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
    def alpha_b(self) -> float: ...
    @property
    def c0_b(self) -> float: ...
    @property
    def eta(self) -> float: ...
    @property
    def v_max(self) -> float: ...
    @property
    def params(self) -> IsolatorParams: ...
    def respond(
        self, t: npt.ArrayLike, x: npt.ArrayLike, v: npt.ArrayLike, voltage: npt.ArrayLike
    ) -> tuple[_FloatArray, _FloatArray, _FloatArray]: ...
    def held_command(
        self, voltage: npt.ArrayLike, every: int, dt: float = 1e-3
    ) -> _FloatArray: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...
    __hash__: None  # type: ignore[assignment]

@final
class SensorNoise:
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
    ) -> SensorNoise: ...
    @property
    def x(self) -> float: ...
    @property
    def v(self) -> float: ...
    @property
    def phi(self) -> float: ...
    @property
    def seed(self) -> int: ...
    @property
    def x_bias(self) -> float: ...
    @property
    def v_bias(self) -> float: ...
    @property
    def phi_bias(self) -> float: ...
    @property
    def x_step(self) -> float: ...
    @property
    def v_step(self) -> float: ...
    @property
    def phi_step(self) -> float: ...
    def apply(self, sim: Simulation) -> tuple[_FloatArray, _FloatArray, _FloatArray]: ...
    def apply_arrays(
        self, x: npt.ArrayLike, v: npt.ArrayLike, phi: npt.ArrayLike
    ) -> tuple[_FloatArray, _FloatArray, _FloatArray]: ...
    def measure(
        self, sim: Simulation, *, every: int = 1
    ) -> tuple[_FloatArray, _FloatArray, _FloatArray, _FloatArray]: ...
    def to_dict(self) -> dict[str, float]: ...
    @classmethod
    def from_dict(cls, d: Mapping[str, float], *, strict: bool = False) -> SensorNoise: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...
    def __hash__(self) -> int: ...
    def __getnewargs_ex__(self) -> tuple[tuple[()], dict[str, float]]: ...

@final
class Detection:
    @property
    def t(self) -> _FloatArray: ...
    @property
    def f_hat(self) -> _FloatArray: ...
    @property
    def y_hat(self) -> _FloatArray: ...
    @property
    def y_hat_dot(self) -> _FloatArray: ...
    @property
    def x_h(self) -> _FloatArray: ...
    @property
    def y_h(self) -> _FloatArray: ...
    @property
    def w_h(self) -> _FloatArray: ...
    @property
    def w_hat(self) -> _FloatArray: ...
    @property
    def w_hat_dot(self) -> _FloatArray: ...
    @property
    def w_h_dot(self) -> _FloatArray: ...
    @property
    def residual(self) -> _FloatArray: ...
    @property
    def smoothed_residual(self) -> _FloatArray: ...
    @property
    def valid(self) -> npt.NDArray[np.bool_]: ...
    @property
    def stiffness(self) -> _FloatArray: ...
    @property
    def damping(self) -> _FloatArray: ...
    @property
    def verdict(self) -> npt.NDArray[np.int8]: ...
    @property
    def alarm(self) -> npt.NDArray[np.bool_]: ...
    @property
    def events(self) -> list[Alarm]: ...
    @property
    def dropped(self) -> int: ...
    @property
    def u(self) -> _FloatArray | None: ...
    @property
    def u_hat(self) -> _FloatArray | None: ...
    @property
    def u_expected(self) -> _FloatArray | None: ...
    def __len__(self) -> int: ...

@final
class Alarm:
    def __new__(
        cls,
        kind: int,
        start: float,
        raised: float,
        end: float | None,
        delta_a: float,
        ci: tuple[float, float],
    ) -> Alarm: ...
    def to_dict(self) -> dict[str, str | float | None]: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __ne__(self, value: object, /) -> bool: ...
    __hash__: None  # type: ignore[assignment]
    def __reduce__(self) -> tuple[object, tuple[object, ...]]: ...
    @property
    def kind(self) -> Verdict: ...
    @property
    def start(self) -> float: ...
    @property
    def raised(self) -> float: ...
    @property
    def end(self) -> float | None: ...
    @property
    def delta_a(self) -> float: ...
    @property
    def ci(self) -> tuple[float, float]: ...

@final
class Step:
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
    def __new__(
        cls,
        *,
        params: IsolatorParams | None = None,
        gains: DetectorGains | None = None,
        dt: float = 1e-3,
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
        max_events: int = 1024,
    ) -> Monitor: ...
    @property
    def lag(self) -> int: ...
    @property
    def dt(self) -> float: ...
    @property
    def substeps(self) -> int: ...
    @property
    def samples_seen(self) -> int: ...
    @property
    def dropped_samples(self) -> int: ...
    @property
    def params(self) -> IsolatorParams: ...
    @property
    def gains(self) -> DetectorGains: ...
    @property
    def damper(self) -> MRDamper | None: ...
    @property
    def events(self) -> list[Alarm]: ...
    @property
    def max_events(self) -> int: ...
    @property
    def discarded_events(self) -> int: ...
    @property
    def learned_baseline(self) -> tuple[float, float, float] | None: ...
    def update(self, x: float, v: float, phi: float, u: float | None = None) -> Step | None: ...
    def update_many(
        self,
        x: npt.ArrayLike,
        v: npt.ArrayLike,
        phi: npt.ArrayLike,
        u: npt.ArrayLike | None = None,
    ) -> Detection: ...
    def reset(self, keep_baseline: bool = False) -> None: ...
    def to_bytes(self) -> bytes: ...
    @staticmethod
    def from_bytes(data: bytes) -> Monitor: ...
    def __reduce__(self) -> tuple[object, tuple[bytes]]: ...

@final
class Detector:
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
    def lag(self) -> int: ...
    @property
    def dt(self) -> float: ...
    @property
    def substeps(self) -> int: ...
    @property
    def samples_seen(self) -> int: ...
    @property
    def params(self) -> IsolatorParams: ...
    @property
    def gains(self) -> DetectorGains: ...
    @property
    def dropped_samples(self) -> int: ...
    @property
    def last_output_valid(self) -> bool: ...
    @property
    def last_input(self) -> tuple[float, float, float]: ...
    @property
    def last_signals(self) -> dict[str, float]: ...
    def update(self, x: float, v: float, phi: float) -> float | None: ...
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
    ) -> _FloatArray | tuple[_FloatArray, _BoolArray]: ...
    def reset(self) -> None: ...
    def to_bytes(self) -> bytes: ...
    @staticmethod
    def from_bytes(data: bytes) -> Detector: ...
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
) -> Simulation: ...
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
) -> Detection: ...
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
) -> tuple[Simulation, Detection]: ...
def simulate_many(
    ground_motions: Iterable[GroundMotion],
    *,
    params: IsolatorParams | Iterable[IsolatorParams] | None = None,
    faults: Fault | Iterable[Fault | None] | None = None,
    dt: float = 1e-3,
    duration: float | None = None,
    threads: int | None = None,
) -> list[Simulation]: ...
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
    threads: int | None = None,
    dispatch: Literal["baseline", "avx2", "avx512"] | None = None,
) -> list[
    tuple[float, bool, float, bool | None, bool | None, int, int, float, float, bool]
]: ...
def _sweep_levels() -> list[str]: ...
def detect_many(
    simulations_or_tuples: Iterable[
        Simulation | tuple[npt.ArrayLike, npt.ArrayLike, npt.ArrayLike, npt.ArrayLike]
    ],
    *,
    params: IsolatorParams | Iterable[IsolatorParams] | None = None,
    gains: DetectorGains | Iterable[DetectorGains] | None = None,
    threads: int | None = None,
) -> list[Detection]: ...

@final
class FaultEstimator:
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
    def memory(self) -> float: ...
    @property
    def threshold(self) -> float: ...
    @property
    def min_velocity(self) -> float: ...
    def update(self, r: float, v: float, accel: float) -> tuple[float, float, int]: ...
    def reset(self) -> None: ...

@final
class FaultEstimates:
    @property
    def stiffness(self) -> _FloatArray: ...
    @property
    def damping(self) -> _FloatArray: ...
    @property
    def verdict(self) -> npt.NDArray[np.int8]: ...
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
) -> FaultEstimates: ...

@final
class Identification:
    @property
    def params(self) -> IsolatorParams: ...
    @property
    def free(self) -> tuple[str, ...]: ...
    @property
    def stderr(self) -> dict[str, float]: ...
    @property
    def rms_force_error(self) -> float: ...
    @property
    def relative_force_error(self) -> float: ...
    @property
    def iterations(self) -> int: ...
    @property
    def converged(self) -> bool: ...
    @property
    def condition_number(self) -> float: ...
    @property
    def excitation(self) -> float: ...
    @property
    def warnings(self) -> list[str]: ...

def identify(
    t: npt.ArrayLike,
    x: npt.ArrayLike,
    v: npt.ArrayLike,
    phi: npt.ArrayLike,
    *,
    initial: IsolatorParams | None = None,
    fixed: Sequence[str] = ("m", "c", "D", "A", "n"),
    prior: float | None = 0.2,
    max_iterations: int = 100,
    tolerance: float = 1e-10,
) -> Identification: ...
def predict_force(
    t: npt.ArrayLike,
    x: npt.ArrayLike,
    v: npt.ArrayLike,
    *,
    params: IsolatorParams | None = None,
    phi0: float | None = None,
) -> _FloatArray: ...
