"""Benchmarks of mrfault against NumPy/SciPy and numba baselines (``python benches/run.py``).

Not part of the installed package: this folder lives in the repository's ``benches/``, so
the wheel ships none of it.

Both baselines solve exactly the problem that ``mrfault.simulate`` + ``mrfault.detect``
solve (plant, observer, healthy model, spline residual on one record), written as users of
those tools would write it:

- :mod:`.baseline_scipy`: "the typical user": ``scipy.integrate.solve_ivp`` (RK45,
  ``rtol=1e-6``) for the plant and for the detector, ``np.interp`` for the inputs,
  ``scipy.interpolate.CubicSpline`` for the derivative of ``w_hat``;
- :mod:`.baseline_numba`: "the careful numba user": fixed-step RK4 in ``@njit`` loops over
  preallocated arrays, the ground motion interpolated once onto the stage times, an
  integer-power fast path for the Bouc-Wen exponent and an O(N) spline solve.

Each exposes ``simulate_and_detect(accel, rec_dt, params, fault, dt=1e-3) -> dict``.
:mod:`.runner` times them beside mrfault and prints one table; ``benches/run.py`` calls
:func:`.runner.main`. :mod:`.ukf_peer` holds two peer *detectors* (filterpy UKFs that track
the Bouc-Wen A), run beside mrfault on the evaluation's scenarios by
``benches/eval_peers.py``.

numba and scipy are the optional extra ``bench`` (``pip install "mrfault[bench]"``); they
are imported only when a baseline runs, so importing this package never needs them. The
paper's default parameters and gains are read from ``mrfault.IsolatorParams()`` and
``mrfault.DetectorGains()`` (see :mod:`._common`), so mrfault must be installed.
"""

from __future__ import annotations

import importlib
from types import ModuleType

__all__ = ["BENCH_EXTRA_HINT", "MissingBenchDependency", "require"]

#: How to install what the baselines need.
BENCH_EXTRA_HINT = 'pip install "mrfault[bench]"'


class MissingBenchDependency(ImportError):
    """An optional package that a benchmark baseline needs (numba, scipy) is missing."""


def require(module: str, purpose: str) -> ModuleType:
    """Import ``module`` or raise :class:`MissingBenchDependency` saying how to install it.

    Parameters
    ----------
    module : str
        Module to import, e.g. ``"numba"`` or ``"scipy.integrate"``.
    purpose : str
        What needs it, for the message (e.g. ``"the numba baseline"``).
    """
    try:
        return importlib.import_module(module)
    except ImportError as err:
        top = module.split(".")[0]
        raise MissingBenchDependency(
            f"{purpose} needs the optional package {top!r}, which could not be imported "
            f"({err}); install the benchmark extra with: {BENCH_EXTRA_HINT}"
        ) from err
