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

__all__ = [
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
    "MrFaultError",
    "ParameterError",
    "Simulation",
    "SimulationDiverged",
    "__version__",
    "detect",
    "detect_many",
    "estimate_faults",
    "identify",
    "predict_force",
    "simulate",
    "simulate_many",
]

__version__: str

_FloatArray: TypeAlias = npt.NDArray[np.float64]
_BoolArray: TypeAlias = npt.NDArray[np.bool_]

@final
class IsolatorParams:
    def __new__(
        cls,
        *,
        m: float = 156e3,
        c: float = 2e4,
        kappa: float = 6e6,
        alpha0: float = 0.6,
        D: float = 0.6,
        A: float = 1.0,
        beta0: float = 0.1,
        lam: float = 0.5,
        n: float = 3.0,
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
    def __new__(cls, *, k1: float = 400.0, k2: float = 400.0, K: float = 45.0) -> DetectorGains: ...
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
    @property
    def kind(self) -> Literal["stiffness", "damping"]: ...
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
    def __len__(self) -> int: ...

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
    def __len__(self) -> int: ...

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
) -> Simulation: ...
def detect(
    t: npt.ArrayLike,
    x: npt.ArrayLike,
    v: npt.ArrayLike,
    phi: npt.ArrayLike,
    *,
    params: IsolatorParams | None = None,
    gains: DetectorGains | None = None,
    dt: float | None = None,
) -> Detection: ...
def simulate_many(
    ground_motions: Iterable[GroundMotion],
    *,
    params: IsolatorParams | Iterable[IsolatorParams] | None = None,
    faults: Fault | Iterable[Fault | None] | None = None,
    dt: float = 1e-3,
    duration: float | None = None,
    threads: int | None = None,
) -> list[Simulation]: ...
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
        dt: float = 1e-3,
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
    dt: float = 1e-3,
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
