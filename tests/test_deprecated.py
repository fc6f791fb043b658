"""The deprecated names: ``mf.estimate_faults``, ``mf.FaultEstimator`` (and its result
``mf.FaultEstimates``) still work, warn at the caller's line, and keep their typed errors.

They are the stand-alone least squares on a residual of your own; :func:`mrfault.detect`
and :class:`mrfault.Monitor` run the decision stage that supersedes them (smoothed,
sized from the measured state, with a sequential test and alarm events). On data with a
derived velocity the old estimator gave stiffness verdicts on half the healthy samples.
This file is the only place that uses them.
"""

from __future__ import annotations

import subprocess
import sys

import mrfault as mf
import mrfault._core as core
import numpy as np
import pytest

ZEROS = np.zeros(10)
DEPRECATED = ("estimate_faults", "FaultEstimator", "FaultEstimates")


@pytest.mark.parametrize("name", DEPRECATED)
def test_access_warns_at_the_callers_line(name: str) -> None:
    with pytest.warns(DeprecationWarning, match=f"mrfault.{name} is deprecated") as caught:
        obj = getattr(mf, name)
    assert obj is getattr(core, name)  # the same object as before, nothing rewrapped
    (warning,) = caught.list
    assert warning.filename == __file__  # stacklevel: the caller, not mrfault/__init__.py
    assert "use mrfault." in str(warning.message)


def test_from_import_warns_too() -> None:
    with pytest.warns(DeprecationWarning, match="estimate_faults"):
        from mrfault import estimate_faults  # noqa: F401


def test_deprecated_names_are_not_public() -> None:
    for name in DEPRECATED:
        assert name not in mf.__all__
        assert name not in dir(mf)
    # Importing the package (and using its public names) warns about nothing.
    done = subprocess.run([sys.executable, "-W", "error::DeprecationWarning", "-c",
                           "import mrfault as mf; mf.detect; mf.Monitor; dir(mf)"],
                          capture_output=True, text=True, timeout=120, check=False)
    assert done.returncode == 0, done.stderr
    with pytest.raises(AttributeError, match="no attribute 'estimate_fault'"):
        mf.estimate_fault  # noqa: B018 - a misspelling is still an AttributeError


@pytest.mark.filterwarnings("ignore::DeprecationWarning")
def test_they_still_work_and_keep_their_typed_errors() -> None:
    gm = mf.GroundMotion(np.sin(np.linspace(0.0, 20.0, 2001)), dt=0.005)
    sim = mf.simulate(gm, fault=mf.Fault.stiffness(-0.2, 4.0, 8.0))
    res = mf.detect(sim.t, sim.x, sim.v, sim.phi)
    offline = mf.estimate_faults(res.residual, sim.v, res.y_hat_dot, dt=1e-3)
    est = mf.FaultEstimator(dt=1e-3)
    for k in range(200):
        stiffness, _, verdict = est.update(res.residual[k], sim.v[k], res.y_hat_dot[k])
        assert verdict == offline.verdict[k]
        assert stiffness == offline.stiffness[k] or (np.isnan(stiffness)
                                                     and np.isnan(offline.stiffness[k]))
    assert isinstance(offline, mf.FaultEstimates)
    with pytest.raises(mf.ParameterError, match="`dt` = 0"):
        mf.FaultEstimator(dt=0.0)
    with pytest.raises(mf.ParameterError, match="`memory`"):
        mf.FaultEstimator(dt=1e-3, memory=0.0)
    with pytest.raises(mf.ParameterError, match="`threshold` = NaN"):
        mf.estimate_faults(ZEROS, ZEROS, ZEROS, threshold=np.nan, dt=1e-3)
    with pytest.raises(mf.InputError, match="`v` is invalid: has length 4"):
        mf.estimate_faults(ZEROS, ZEROS[:4], ZEROS, dt=1e-3)
    with pytest.raises(mf.InputError, match="`residual` is invalid: is NaN"):
        mf.FaultEstimator(dt=1e-3).update(np.nan, 0.0, 0.0)
    with pytest.raises(TypeError, match="'memory'"):
        mf.FaultEstimator(dt=1e-3, memory="1")
