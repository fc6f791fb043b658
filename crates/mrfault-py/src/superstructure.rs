//! `Superstructure`: the storeys above the isolated base slab.

use mrfault_core::model::superstructure::Superstructure;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::samples;
use crate::errors::OrRaise;
use crate::params::{params_or_default, PyIsolatorParams};

/// The storeys above the isolated base slab: a shear building of masses on storey springs
/// and stiffness-proportional dashpots.
///
/// The isolated total stays ``params.m``: the base slab's mass is ``params.m`` minus the
/// storeys' (:func:`simulate` refuses storeys weighing ``params.m`` or more). Damping is
/// ``c_i = (2 zeta / omega_1) k_i``: `damping_ratio` at the fixed-base fundamental mode,
/// the higher modes more damped.
///
/// Parameters
/// ----------
/// masses : array_like
///     Storey masses [kg], storey 1 (above the slab) first; 1 to 16 storeys.
/// stiffness : array_like
///     Storey stiffnesses [N/m], as many; ``stiffness[0]`` joins the slab to storey 1.
/// damping_ratio : float, default 0.05
///     Damping ratio of the fixed-base fundamental mode, in ``[0, 1)``.
///
/// Raises
/// ------
/// InputError
///     If `masses` or `stiffness` is empty, longer than 16, of different lengths, or has
///     a value that is not finite and > 0.
/// ParameterError
///     If `damping_ratio` is out of range.
///
/// Examples
/// --------
/// >>> import mrfault as mf
/// >>> s = mf.Superstructure.uniform()          # the default test building
/// >>> s.storeys, round(s.fixed_base_periods[0], 6)
/// (5, 0.5)
#[pyclass(module = "mrfault._core", name = "Superstructure", frozen, eq)]
#[derive(Debug, Clone, PartialEq)]
pub struct PySuperstructure {
    pub(crate) inner: Superstructure,
}

#[pymethods]
impl PySuperstructure {
    #[new]
    #[pyo3(signature = (*, masses, stiffness, damping_ratio = 0.05))]
    fn new(
        py: Python<'_>,
        masses: &Bound<'_, PyAny>,
        stiffness: &Bound<'_, PyAny>,
        damping_ratio: f64,
    ) -> PyResult<Self> {
        let (masses, stiffness) = (samples(masses, "masses")?, samples(stiffness, "stiffness")?);
        Ok(Self {
            inner: Superstructure::new(&masses, &stiffness, damping_ratio).or_raise(py)?,
        })
    }

    /// A uniform building: `storeys` equal storeys on equal springs, the slab and each
    /// storey ``params.m / (storeys + 1)``, the springs giving the fixed-base fundamental
    /// `period`. The defaults are the test building of docs/sensors.md.
    ///
    /// Parameters
    /// ----------
    /// storeys : int, default 5
    ///     Storeys above the slab, 1 to 16.
    /// period : float, default 0.5
    ///     Fixed-base fundamental period [s].
    /// damping_ratio : float, default 0.05
    ///     Damping ratio of that mode.
    /// params : IsolatorParams, optional
    ///     Whose ``m`` is the isolated total (the paper's if omitted).
    ///
    /// Returns
    /// -------
    /// Superstructure
    ///
    /// Raises
    /// ------
    /// InputError
    ///     If `storeys` is 0 or more than 16.
    /// ParameterError
    ///     If `period` or `damping_ratio` is out of range.
    #[staticmethod]
    #[pyo3(signature = (*, storeys = 5, period = 0.5, damping_ratio = 0.05, params = None))]
    fn uniform(
        py: Python<'_>,
        storeys: usize,
        period: f64,
        damping_ratio: f64,
        params: Option<&Bound<'_, PyIsolatorParams>>,
    ) -> PyResult<Self> {
        let m = params_or_default(params).m;
        Ok(Self {
            inner: Superstructure::uniform(m, storeys, period, damping_ratio).or_raise(py)?,
        })
    }

    /// Storey masses [kg].
    #[getter]
    fn masses(&self) -> Vec<f64> {
        self.inner.masses().to_vec()
    }

    /// Storey stiffnesses [N/m].
    #[getter]
    fn stiffness(&self) -> Vec<f64> {
        self.inner.stiffness().to_vec()
    }

    /// Damping ratio of the fixed-base fundamental mode.
    #[getter]
    fn damping_ratio(&self) -> f64 {
        self.inner.damping_ratio()
    }

    /// Storey dashpots ``c_i`` [N s/m].
    #[getter]
    fn damping(&self) -> Vec<f64> {
        self.inner.damping().to_vec()
    }

    /// Storeys above the slab.
    #[getter]
    fn storeys(&self) -> usize {
        self.inner.storeys()
    }

    /// Fixed-base natural periods [s], longest first.
    #[getter]
    fn fixed_base_periods(&self) -> Vec<f64> {
        self.inner.fixed_base_periods()
    }

    /// ``masses`` for :func:`detect` with floor accelerations: ``[base slab, storey 1,
    /// ...]``, the slab ``params.m`` minus the storeys.
    ///
    /// Parameters
    /// ----------
    /// params : IsolatorParams, optional
    ///     Whose ``m`` is the isolated total (the paper's if omitted).
    ///
    /// Returns
    /// -------
    /// list of float
    #[pyo3(signature = (params = None))]
    fn detector_masses(&self, params: Option<&Bound<'_, PyIsolatorParams>>) -> Vec<f64> {
        let m = params_or_default(params).m;
        let mut out = vec![m - self.inner.total_mass()];
        out.extend_from_slice(self.inner.masses());
        out
    }

    fn __getnewargs_ex__<'py>(&self, py: Python<'py>) -> PyResult<((), Bound<'py, PyDict>)> {
        let d = PyDict::new(py);
        d.set_item("masses", self.masses())?;
        d.set_item("stiffness", self.stiffness())?;
        d.set_item("damping_ratio", self.damping_ratio())?;
        Ok(((), d))
    }

    fn __repr__(&self) -> String {
        format!(
            "Superstructure(masses={:?}, stiffness={:?}, damping_ratio={})",
            self.inner.masses(),
            self.inner.stiffness(),
            self.inner.damping_ratio()
        )
    }
}
