//! `detect`: the offline detector over recorded measurements, and its result `Detection`.

use mrfault_core::{check_step, detect as core_detect, Detection};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyAny;

use crate::arrays::{samples, to_numpy};
use crate::errors::OrRaise;
use crate::params::{gains_or_default, params_or_default, PyDetectorGains, PyIsolatorParams};

/// Every signal of the offline detector at every sample, as returned by :func:`detect`.
/// All arrays have the length of the input, ``len(res)``.
///
/// Attributes
/// ----------
/// t : numpy.ndarray
///     Time [s] (a copy of the input).
/// f_hat : numpy.ndarray
///     Seismic force estimate ``f_hat = z + x + k2 m v`` [N], eq (11).
/// y_hat : numpy.ndarray
///     Filtered velocity [m/s], state of eq (9).
/// y_hat_dot : numpy.ndarray
///     Acceleration estimate ``y_hat'`` [m/s^2], eq (9).
/// x_h, y_h, w_h : numpy.ndarray
///     Healthy-model displacement [m], velocity [m/s] and Bouc-Wen variable [-],
///     eqs (13)-(15).
/// w_hat : numpy.ndarray
///     ``w_hat = (Phi - alpha0 kappa x) / ((1 - alpha0) D kappa)`` [-], eq (2) inverted.
/// w_hat_dot : numpy.ndarray
///     ``d/dt w_hat`` [1/s] from the not-a-knot cubic spline through all samples.
/// w_h_dot : numpy.ndarray
///     Healthy-model rate ``w_h'`` [1/s], eq (15).
/// residual : numpy.ndarray
///     ``r = K (w_hat' - w_h')`` [1/s], eq (16).
#[pyclass(module = "mrfault._core", name = "Detection", frozen)]
pub struct PyDetection {
    /// Time [s].
    #[pyo3(get)]
    t: Py<PyArray1<f64>>,
    /// Seismic force estimate ``f_hat`` [N], eq (11).
    #[pyo3(get)]
    f_hat: Py<PyArray1<f64>>,
    /// Filtered velocity ``y_hat`` [m/s], eq (9).
    #[pyo3(get)]
    y_hat: Py<PyArray1<f64>>,
    /// Acceleration estimate ``y_hat'`` [m/s^2], eq (9).
    #[pyo3(get)]
    y_hat_dot: Py<PyArray1<f64>>,
    /// Healthy-model displacement ``x_h`` [m], eq (13).
    #[pyo3(get)]
    x_h: Py<PyArray1<f64>>,
    /// Healthy-model velocity ``y_h`` [m/s], eq (14).
    #[pyo3(get)]
    y_h: Py<PyArray1<f64>>,
    /// Healthy-model Bouc-Wen variable ``w_h`` [-], eq (15).
    #[pyo3(get)]
    w_h: Py<PyArray1<f64>>,
    /// ``w_hat = (Phi - alpha0 kappa x) / ((1 - alpha0) D kappa)`` [-], eq (2) inverted.
    #[pyo3(get)]
    w_hat: Py<PyArray1<f64>>,
    /// Spline derivative of ``w_hat`` [1/s], used in eq (16).
    #[pyo3(get)]
    w_hat_dot: Py<PyArray1<f64>>,
    /// Healthy-model rate ``w_h'`` [1/s], eq (15).
    #[pyo3(get)]
    w_h_dot: Py<PyArray1<f64>>,
    /// Residual ``r = K (w_hat' - w_h')`` [1/s], eq (16).
    #[pyo3(get)]
    residual: Py<PyArray1<f64>>,
    len: usize,
}

impl PyDetection {
    /// The Python object of a core result; the arrays take ownership of its vectors.
    pub(crate) fn new(py: Python<'_>, d: Detection) -> Self {
        Self {
            len: d.t.len(),
            t: to_numpy(py, d.t),
            f_hat: to_numpy(py, d.f_hat),
            y_hat: to_numpy(py, d.y_hat),
            y_hat_dot: to_numpy(py, d.y_hat_dot),
            x_h: to_numpy(py, d.x_h),
            y_h: to_numpy(py, d.y_h),
            w_h: to_numpy(py, d.w_h),
            w_hat: to_numpy(py, d.w_hat),
            w_hat_dot: to_numpy(py, d.w_hat_dot),
            w_h_dot: to_numpy(py, d.w_h_dot),
            residual: to_numpy(py, d.residual),
        }
    }
}

#[pymethods]
impl PyDetection {
    fn __len__(&self) -> usize {
        self.len
    }

    fn __repr__(&self) -> String {
        format!("Detection(len={})", self.len)
    }
}

/// Run the paper's fault detector offline over sampled measurements ``x, v, Phi``.
///
/// ::
///
///     (9)      y_hat' = k1 (v - y_hat) + (f_hat - Phi - c v) / m
///     (10)     z'     = -k2 z - y_hat + (k2 c - k2^2 m) v - k2 x + k2 Phi
///     (11)     f_hat  = z + x + k2 m v
///     (13-15)  x_h' = y_h
///              y_h' = f_hat/m - (c/m) y_h - (alpha0 kappa/m) x_h
///                     - ((1-alpha0) D kappa/m) w_h + u
///              w_h' = (A y_h - beta0 |y_h| |w_h|^(n-1) w_h - lam y_h |w_h|^n) / D
///              u    = -(Phi - alpha0 kappa x)/m + ((1-alpha0) D kappa/m) w_h
///     (16)     r    = K (w_hat' - w_h'),
///              w_hat = (Phi - alpha0 kappa x) / ((1 - alpha0) D kappa)
///
/// The observer and healthy model are integrated with one RK4 step per sampling interval,
/// the measurements interpolated linearly in between; ``w_hat'`` comes from the not-a-knot
/// cubic spline through all samples. The GIL is released while computing.
///
/// Parameters
/// ----------
/// t : array_like
///     Sample times [s]: 1-D, finite, uniform and increasing (within 1e-3 of the step).
/// x, v, phi : array_like
///     Measured displacement [m], velocity [m/s] and restoring force ``Phi`` [N], 1-D,
///     finite, of the length of `t` (at least 4 samples, for the spline).
/// params : IsolatorParams, optional
///     The model of the structure; the paper's values if omitted.
/// gains : DetectorGains, optional
///     ``k1, k2, K``; the paper's values if omitted.
/// dt : float, optional
///     The sampling step [s] the data are known to have, > 0. If given, the step of `t`
///     must agree with it to within 1e-3 of `dt` (a guard against a mislabelled time
///     column or a resampled record); if omitted, the step is taken from `t`.
///
/// Returns
/// -------
/// Detection
///     Every signal of the detector; ``res.residual`` is the residual ``r`` of eq (16).
///
/// Raises
/// ------
/// InputError
///     If an array is not 1-D, holds NaN or infinity, differs in length from `t`, has fewer
///     than 4 samples, or `t` is not a uniform increasing grid, or its step disagrees
///     with `dt`.
/// ParameterError
///     If `params` or `gains` are out of range, or `dt` is not finite and positive.
/// SimulationDiverged
///     If the observer or healthy model leaves its bounds (gains too large for the step).
/// TypeError
///     If an array is not numeric.
///
/// See Also
/// --------
/// Detector : the same detector, sample by sample with a fixed lag.
///
/// Examples
/// --------
/// >>> import numpy as np, mrfault as mf
/// >>> gm = mf.GroundMotion(np.sin(np.linspace(0.0, 20.0, 501)), dt=0.01)
/// >>> sim = mf.simulate(gm)
/// >>> res = mf.detect(sim.t, sim.x, sim.v, sim.phi)
/// >>> res.residual.shape == sim.t.shape
/// True
#[pyfunction]
#[pyo3(signature = (t, x, v, phi, *, params=None, gains=None, dt=None))]
#[allow(clippy::too_many_arguments)] // the four signals and three keyword options
pub fn detect(
    py: Python<'_>,
    t: &Bound<'_, PyAny>,
    x: &Bound<'_, PyAny>,
    v: &Bound<'_, PyAny>,
    phi: &Bound<'_, PyAny>,
    params: Option<&Bound<'_, PyIsolatorParams>>,
    gains: Option<&Bound<'_, PyDetectorGains>>,
    dt: Option<f64>,
) -> PyResult<PyDetection> {
    let params = params_or_default(params);
    let gains = gains_or_default(gains);
    let (t, x, v, phi) = (
        samples(t, "t")?,
        samples(x, "x")?,
        samples(v, "v")?,
        samples(phi, "phi")?,
    );
    let detection = py
        .detach(|| {
            if let Some(dt) = dt {
                // The stated step against t's own, to `TIME_GRID_TOLERANCE` of dt.
                check_step(&t, dt)?;
            }
            core_detect(&t, &x, &v, &phi, &params, &gains)
        })
        .or_raise(py)?;
    Ok(PyDetection::new(py, detection))
}
