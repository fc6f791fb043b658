//! `GroundMotion`: a uniformly sampled ground-acceleration record.

use mrfault_core::GroundMotion;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyAny;

use crate::arrays::{samples, to_readonly_numpy};
use crate::errors::{real_arg, type_error, type_name, OrRaise};
use crate::repr;

real_arg!(dt_arg, "dt");

/// `name=`: a `str`, or a `TypeError` naming it.
fn name_arg(obj: &Bound<'_, PyAny>) -> PyResult<String> {
    obj.extract::<String>()
        .map_err(|_| type_error("name", "a str", &type_name(obj)))
}

/// A ground-acceleration record ``a_g`` sampled at a uniform step.
///
/// The record drives the plant through the seismic force of eq (1), ``f(t) = -m a_g(t)``;
/// :func:`simulate` interpolates ``a_g`` linearly between samples and takes it as zero
/// after the record ends.
///
/// Parameters
/// ----------
/// accel : array_like
///     Ground acceleration [m/s^2], 1-D, finite, non-empty; ``accel[k]`` is at
///     ``t = k dt``.
/// dt : float
///     Sampling step [s], > 0.
/// name : str, default ""
///     A label for plots and tables.
///
/// Attributes
/// ----------
/// accel : numpy.ndarray
///     The samples [m/s^2] (a read-only array).
/// dt : float
///     The sampling step [s].
/// name : str
///     The label.
/// t : numpy.ndarray
///     The sample times ``k dt`` [s] (a read-only array).
/// duration : float
///     Time of the last sample, ``(len - 1) dt`` [s].
///
/// Raises
/// ------
/// InputError
///     If `accel` is empty, not 1-D, or holds NaN or infinity.
/// ParameterError
///     If `dt` is not finite and positive.
/// TypeError
///     If `accel` is not numeric.
///
/// See Also
/// --------
/// mrfault.records.el_centro : the record of the paper's experiment.
/// mrfault.records.read_at2 : a PEER NGA ``.AT2`` file.
///
/// Examples
/// --------
/// >>> import mrfault as mf
/// >>> gm = mf.GroundMotion([0.0, 1.0, -1.0, 0.0], dt=0.01, name="pulse")
/// >>> len(gm), gm.duration
/// (4, 0.03)
#[pyclass(module = "mrfault._core", name = "GroundMotion", frozen)]
pub struct PyGroundMotion {
    pub(crate) inner: GroundMotion,
    /// The samples as a read-only NumPy array, made once.
    accel: Py<PyArray1<f64>>,
}

#[pymethods]
impl PyGroundMotion {
    #[new]
    #[pyo3(signature = (accel, dt, name = String::new()), text_signature = "(accel, dt, name='')")]
    fn new(
        py: Python<'_>,
        accel: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = dt_arg)] dt: f64,
        #[pyo3(from_py_with = name_arg)] name: String,
    ) -> PyResult<Self> {
        let inner = GroundMotion::new(samples(accel, "accel")?, dt, name).or_raise(py)?;
        let accel = to_readonly_numpy(py, inner.accel())?;
        Ok(Self { inner, accel })
    }

    /// Ground acceleration [m/s^2] (read-only).
    #[getter]
    fn accel(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.accel.clone_ref(py)
    }

    /// Sampling step [s].
    #[getter]
    fn dt(&self) -> f64 {
        self.inner.dt()
    }

    /// A label for plots and tables.
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// Sample times ``t[k] = k dt`` [s] (a new read-only array).
    #[getter]
    fn t(&self, py: Python<'_>) -> PyResult<Py<PyArray1<f64>>> {
        let dt = self.inner.dt();
        let times: Vec<f64> = (0..self.inner.accel().len())
            .map(|k| k as f64 * dt)
            .collect();
        to_readonly_numpy(py, &times)
    }

    /// Time of the last sample, ``(len - 1) dt`` [s].
    #[getter]
    fn duration(&self) -> f64 {
        self.inner.duration()
    }

    fn __len__(&self) -> usize {
        self.inner.accel().len()
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "GroundMotion(name={}, len={}, dt={}, duration={})",
            repr::string(py, self.inner.name())?,
            self.inner.accel().len(),
            repr::float(py, self.inner.dt())?,
            repr::float(py, self.inner.duration())?,
        ))
    }

    /// Equal records: same samples, step and name (NotImplemented for other types).
    fn __eq__(&self, other: &Bound<'_, Self>) -> bool {
        other.get().inner == self.inner
    }

    /// Positional arguments for pickle and copy.
    fn __getnewargs__(&self, py: Python<'_>) -> (Py<PyArray1<f64>>, f64, String) {
        (
            self.accel.clone_ref(py),
            self.inner.dt(),
            self.inner.name().to_owned(),
        )
    }
}
