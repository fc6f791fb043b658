//! `FaultEstimator` and `estimate_faults`: the residual turned into fault sizes and a
//! verdict (beyond the paper; the least squares live in `mrfault_core::decision::estimator`).

use mrfault_core::{
    estimate_faults as core_estimate, EstimatorSettings, FaultEstimate, FaultEstimator,
};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyAny;

use crate::arrays::{samples, to_numpy};
use crate::errors::OrRaise;
use crate::params::{gains_or_default, params_or_default, PyDetectorGains, PyIsolatorParams};

fn settings(memory: f64, threshold: f64, min_velocity: f64) -> EstimatorSettings {
    EstimatorSettings {
        memory,
        threshold,
        min_velocity,
    }
}

/// Streaming estimator of the fault's kind and size from the residual.
///
/// A stiffness fault adds ``dA v / D`` to ``w'`` (eq 7) and a damping fault ``dA v' / D``
/// (eq 8), so the residual (16) is about ::
///
///     r = theta_s (K v / D) + theta_d (K v' / D)
///
/// with ``theta_s``, ``theta_d`` the two fault sizes. They are estimated by least squares
/// with exponential forgetting (time constant `memory`), ``v'`` being the observer's
/// acceleration estimate ``y_hat'`` (eq 9). The result is a fault size in the units of
/// ``dA``, comparable across earthquakes, and robust to white sensor noise, which the
/// projection on the regressors averages out.
///
/// Parameters
/// ----------
/// params : IsolatorParams, optional
///     The plant (only ``D`` is used). Default: the paper's.
/// gains : DetectorGains, optional
///     The detector's gains (only ``K`` is used). Default: the paper's.
/// dt : float
///     Required: the step [s] of the detector whose residuals are fed (no default, so that
///     it cannot silently disagree with the data; :class:`Monitor` and :func:`detect` carry
///     the estimates with the right step built in).
/// memory : float, default 1.0
///     Forgetting time constant [s].
/// threshold : float, default 0.1
///     ``|dA|`` above which the verdict is a fault.
/// min_velocity : float, default 0.01
///     Least rms velocity [m/s] over the memory for any verdict.
///
/// Raises
/// ------
/// ParameterError
///     For a setting out of its range (``memory``, ``threshold``, ``dt`` > 0,
///     ``min_velocity`` >= 0).
#[pyclass(module = "mrfault._core", name = "FaultEstimator")]
pub struct PyFaultEstimator {
    inner: FaultEstimator,
    settings: EstimatorSettings,
}

#[pymethods]
impl PyFaultEstimator {
    #[new]
    #[pyo3(signature = (*, params=None, gains=None, dt, memory=1.0, threshold=0.1, min_velocity=0.01))]
    fn new(
        py: Python<'_>,
        params: Option<&Bound<'_, PyIsolatorParams>>,
        gains: Option<&Bound<'_, PyDetectorGains>>,
        dt: f64,
        memory: f64,
        threshold: f64,
        min_velocity: f64,
    ) -> PyResult<Self> {
        let (p, g) = (params_or_default(params), gains_or_default(gains));
        let settings = settings(memory, threshold, min_velocity);
        let inner = FaultEstimator::new(&settings, g.k_residual, p.d, dt).or_raise(py)?;
        Ok(Self { inner, settings })
    }

    /// Forgetting time constant [s].
    #[getter]
    fn memory(&self) -> f64 {
        self.settings.memory
    }

    /// Fault size above which the verdict is a fault.
    #[getter]
    fn threshold(&self) -> f64 {
        self.settings.threshold
    }

    /// Least rms velocity [m/s] for a verdict.
    #[getter]
    fn min_velocity(&self) -> f64 {
        self.settings.min_velocity
    }

    /// Take in one residual with its sample's velocity and acceleration estimate.
    ///
    /// Parameters
    /// ----------
    /// r : float
    ///     Residual [1/s] (eq 16) of a sample.
    /// v : float
    ///     That sample's velocity [m/s] (``Detector.last_input[1]``).
    /// accel : float
    ///     That sample's acceleration estimate ``y_hat'`` [m/s^2] (eq 9).
    ///
    /// Returns
    /// -------
    /// (stiffness, damping, verdict) : tuple of float, float, int
    ///     The estimated fault sizes (NaN while undetermined) and the verdict: ``-1`` not
    ///     enough motion yet, ``0`` healthy, ``1`` stiffness fault, ``2`` damping fault
    ///     (see :class:`mrfault.Verdict`).
    ///
    /// Raises
    /// ------
    /// InputError
    ///     If a value is not finite.
    fn update(&mut self, py: Python<'_>, r: f64, v: f64, accel: f64) -> PyResult<(f64, f64, i8)> {
        let e = self.inner.update(r, v, accel).or_raise(py)?;
        Ok((e.stiffness, e.damping, e.verdict.code()))
    }

    /// Forget everything taken in.
    fn reset(&mut self) {
        self.inner.reset();
    }

    fn __repr__(&self) -> String {
        format!(
            "FaultEstimator(memory={}, threshold={}, min_velocity={})",
            self.settings.memory, self.settings.threshold, self.settings.min_velocity
        )
    }
}

/// Fault sizes and verdicts at every sample, as returned by :func:`estimate_faults`.
///
/// Attributes
/// ----------
/// stiffness, damping : numpy.ndarray
///     Estimated stiffness and damping fault sizes ``dA`` [-] (NaN while undetermined).
/// verdict : numpy.ndarray of int8
///     ``-1`` undetermined, ``0`` healthy, ``1`` stiffness fault, ``2`` damping fault.
#[pyclass(module = "mrfault._core", name = "FaultEstimates", frozen)]
pub struct PyFaultEstimates {
    /// Estimated stiffness fault size [-].
    #[pyo3(get)]
    stiffness: Py<PyArray1<f64>>,
    /// Estimated damping fault size [-].
    #[pyo3(get)]
    damping: Py<PyArray1<f64>>,
    /// Verdict per sample (-1, 0, 1, 2).
    #[pyo3(get)]
    verdict: Py<PyArray1<i8>>,
    len: usize,
}

#[pymethods]
impl PyFaultEstimates {
    fn __len__(&self) -> usize {
        self.len
    }

    fn __repr__(&self) -> String {
        format!("FaultEstimates(len={})", self.len)
    }
}

/// Estimate the fault's kind and size at every sample from an offline detection.
///
/// Runs :class:`FaultEstimator` over whole arrays: least squares with forgetting of
/// ``r = theta_s (K v / D) + theta_d (K v' / D)``.
///
/// Parameters
/// ----------
/// residual : array_like
///     Residual [1/s] (``Detection.residual``), 1-D.
/// v : array_like
///     Measured velocity [m/s], same length.
/// accel : array_like
///     Acceleration estimate [m/s^2] (``Detection.y_hat_dot``), same length.
/// params, gains, dt, memory, threshold, min_velocity
///     As for :class:`FaultEstimator`.
///
/// Returns
/// -------
/// FaultEstimates
///     ``stiffness``, ``damping`` and ``verdict`` arrays of the input's length.
///
/// Raises
/// ------
/// InputError
///     For arrays of different lengths or non-finite values (naming the index).
/// ParameterError
///     For a setting out of its range.
#[pyfunction]
#[pyo3(signature = (residual, v, accel, *, params=None, gains=None, dt, memory=1.0, threshold=0.1, min_velocity=0.01))]
#[allow(clippy::too_many_arguments)] // the keyword arguments of a Python function
pub fn estimate_faults(
    py: Python<'_>,
    residual: &Bound<'_, PyAny>,
    v: &Bound<'_, PyAny>,
    accel: &Bound<'_, PyAny>,
    params: Option<&Bound<'_, PyIsolatorParams>>,
    gains: Option<&Bound<'_, PyDetectorGains>>,
    dt: f64,
    memory: f64,
    threshold: f64,
    min_velocity: f64,
) -> PyResult<PyFaultEstimates> {
    let (r, v, a) = (
        samples(residual, "residual")?,
        samples(v, "v")?,
        samples(accel, "accel")?,
    );
    let (p, g) = (params_or_default(params), gains_or_default(gains));
    let settings = settings(memory, threshold, min_velocity);
    let estimates: Vec<FaultEstimate> = py
        .detach(|| core_estimate(&settings, g.k_residual, p.d, dt, &r, &v, &a))
        .or_raise(py)?;
    let len = estimates.len();
    let column = |f: fn(&FaultEstimate) -> f64| estimates.iter().map(f).collect::<Vec<f64>>();
    Ok(PyFaultEstimates {
        stiffness: to_numpy(py, column(|e| e.stiffness)),
        damping: to_numpy(py, column(|e| e.damping)),
        verdict: estimates
            .iter()
            .map(|e| e.verdict.code())
            .collect::<Vec<i8>>()
            .into_pyarray(py)
            .unbind(),
        len,
    })
}
