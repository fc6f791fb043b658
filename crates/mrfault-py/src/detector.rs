//! `Detector`: the streaming detector for data-acquisition loops.

use mrfault_core::{Detector, Error, DEFAULT_LAG, MAX_LAG, MIN_LAG};
use numpy::PyArray1;
use pyo3::exceptions::PyOverflowError;
use pyo3::prelude::*;
use pyo3::types::{PyAny, PyBytes, PyDict, PyTuple};

use crate::arrays::{samples, to_numpy};
use crate::errors::{to_py_err, OrRaise};
use crate::params::{gains_or_default, params_or_default, PyDetectorGains, PyIsolatorParams};
use crate::repr;

// The signature below spells the default lag out so that it shows in `help()`.
const _: () = assert!(DEFAULT_LAG == 20);

/// The `lag` argument: any Python integer (anything with `__index__`). One that does not
/// fit in an `i64` is out of range like any other, a `ParameterError` naming `lag`, rather
/// than the `OverflowError` of a plain `i64` argument.
struct LagArg(i64);

impl<'a, 'py> FromPyObject<'a, 'py> for LagArg {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        match obj.extract::<i64>() {
            Ok(lag) => Ok(Self(lag)),
            Err(e) if e.is_instance_of::<PyOverflowError>(obj.py()) => {
                // Beyond f64 too (|lag| > 1.8e308): reported as infinite, with its sign.
                let fallback = if obj.lt(0).unwrap_or(false) {
                    f64::NEG_INFINITY
                } else {
                    f64::INFINITY
                };
                let value = obj.extract::<f64>().unwrap_or(fallback);
                Err(lag_error(obj.py(), value))
            }
            Err(e) => Err(e),
        }
    }
}

/// `ParameterError` for a lag out of `[MIN_LAG, MAX_LAG]`.
fn lag_error(py: Python<'_>, value: f64) -> PyErr {
    to_py_err(
        py,
        Error::Parameter {
            name: "lag",
            value,
            bound: format!("an integer in [{MIN_LAG}, {MAX_LAG}]"),
        },
    )
}

/// Blocks at least this long are processed with the GIL released; for shorter ones the
/// release and re-acquisition would cost more than it frees.
const DETACH_MIN_SAMPLES: usize = 1024;

/// Streaming fault detector: one sample in, the residual of the sample `lag` steps back
/// out, with no allocation per sample.
///
/// It runs the same observer (9)-(11), healthy model (13)-(15) and residual (16) as
/// :func:`detect`, sample by sample::
///
///     (16)  r[k - lag] = K (w_hat'[k - lag] - w_h'[k - lag])
///
/// ``w_hat'`` at sample ``i`` needs the spline through samples after ``i``: it comes from
/// the cubic spline's differentiator truncated to ``lag`` samples on each side, whose
/// influence decays as ``rho**m``, ``rho = 2 - sqrt(3)``. Once aligned (``rs[i]`` with
/// ``res.residual[i - lag]``) the streaming residual agrees with :func:`detect`'s to
/// ``O(rho**lag)`` relative to ``K max|w_hat'|`` (rho**20 = 4e-12 for the default lag).
///
/// Parameters
/// ----------
/// params : IsolatorParams, optional
///     The model of the structure; the paper's values if omitted.
/// gains : DetectorGains, optional
///     ``k1, k2, K``; the paper's values if omitted.
/// dt : float, default 1e-3
///     Sampling step [s], > 0.
/// lag : int, default 20
///     Samples between an input and its residual, in ``[MIN_LAG, MAX_LAG]`` (3 to 50).
///
/// Attributes
/// ----------
/// lag : int
///     Samples between an input and its residual.
/// dt : float
///     Sampling step [s].
/// samples_seen : int
///     Samples taken in since construction or the last :meth:`reset`.
/// params : IsolatorParams
///     The model of the structure.
/// gains : DetectorGains
///     The design gains.
///
/// Raises
/// ------
/// ParameterError
///     If `params`, `gains`, `dt` or `lag` are out of range.
///
/// See Also
/// --------
/// detect : the offline detector over a whole record.
///
/// Examples
/// --------
/// >>> import mrfault as mf
/// >>> det = mf.Detector(dt=1e-3)
/// >>> [det.update(0.0, 0.0, 0.0) for _ in range(det.lag)].count(None)
/// 20
/// >>> det.update(0.0, 0.0, 0.0)
/// 0.0
#[pyclass(module = "mrfault._core", name = "Detector")]
pub struct PyDetector {
    inner: Detector,
}

#[pymethods]
impl PyDetector {
    /// Default lag [samples]: 20 ms at 1 kHz, truncation ``rho**20 ~ 4e-12``.
    #[classattr]
    const DEFAULT_LAG: usize = DEFAULT_LAG;
    /// Smallest lag [samples]: the warm-up spline needs four knots.
    #[classattr]
    const MIN_LAG: usize = MIN_LAG;
    /// Largest lag [samples].
    #[classattr]
    const MAX_LAG: usize = MAX_LAG;

    #[new]
    #[pyo3(
        signature = (*, params=None, gains=None, dt=1e-3, lag=LagArg(20)),
        text_signature = "(*, params=None, gains=None, dt=1e-3, lag=20)"
    )]
    fn new(
        py: Python<'_>,
        params: Option<&Bound<'_, PyIsolatorParams>>,
        gains: Option<&Bound<'_, PyDetectorGains>>,
        dt: f64,
        lag: LagArg,
    ) -> PyResult<Self> {
        let params = params_or_default(params);
        let gains = gains_or_default(gains);
        let lag = usize::try_from(lag.0).map_err(|_| lag_error(py, lag.0 as f64))?;
        let inner = Detector::new(&params, &gains, dt, lag).or_raise(py)?;
        Ok(Self { inner })
    }

    /// Samples between an input and its residual.
    #[getter]
    fn lag(&self) -> usize {
        self.inner.lag()
    }

    /// Sampling step [s].
    #[getter]
    fn dt(&self) -> f64 {
        self.inner.dt()
    }

    /// RK4 steps the observer and healthy model take per sampling interval:
    /// ``ceil(max(k1, k2) dt / 0.5)``, 1 for the paper's gains at 1 kHz, 8 at 100 Hz.
    #[getter]
    fn substeps(&self) -> u32 {
        self.inner.substeps()
    }

    /// Samples taken in since construction or the last :meth:`reset`.
    #[getter]
    fn samples_seen(&self) -> u64 {
        self.inner.samples_seen()
    }

    /// The model of the structure.
    #[getter]
    fn params(&self) -> PyIsolatorParams {
        PyIsolatorParams {
            inner: *self.inner.params(),
        }
    }

    /// The design gains.
    #[getter]
    fn gains(&self) -> PyDetectorGains {
        PyDetectorGains {
            inner: *self.inner.gains(),
        }
    }

    /// Samples reconstructed (interpolated or held) because a value was NaN or infinite.
    #[getter]
    fn dropped_samples(&self) -> u64 {
        self.inner.dropped_samples()
    }

    /// Whether the last residual returned came from a spline window free of dropouts
    /// (False before the first residual).
    #[getter]
    fn last_output_valid(&self) -> bool {
        self.inner.last_output_valid()
    }

    /// The sample ``(x, v, phi)`` of the last residual, as the pipeline took it in (after
    /// dropout repair); ``(0.0, 0.0, 0.0)`` before the first residual. With
    /// :attr:`last_signals`, what a :class:`FaultEstimator` needs.
    #[getter]
    fn last_input(&self) -> (f64, f64, f64) {
        let y = self.inner.last_input();
        (y.x, y.v, y.phi)
    }

    /// The observer's and healthy model's signals at the sample of the last residual, a
    /// dict with keys ``f_hat`` [N] (eq 11), ``y_hat`` [m/s], ``y_hat_dot`` [m/s^2] (eq 9),
    /// ``x_h`` [m], ``y_h`` [m/s], ``w_h`` [-] (eqs 13-15), ``w_hat`` [-] (eq 2) and
    /// ``w_h_dot`` [1/s] (eq 15); all zero before the first residual.
    #[getter]
    fn last_signals<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.inner.last_signals();
        let d = PyDict::new(py);
        for (key, value) in [
            ("f_hat", s.f_hat),
            ("y_hat", s.y_hat),
            ("y_hat_dot", s.y_hat_dot),
            ("x_h", s.x_h),
            ("y_h", s.y_h),
            ("w_h", s.w_h),
            ("w_hat", s.w_hat),
            ("w_h_dot", s.w_h_dot),
        ] {
            d.set_item(key, value)?;
        }
        Ok(d)
    }

    /// Take in one sample; return the residual (16) of the sample `lag` steps back.
    ///
    /// Parameters
    /// ----------
    /// x : float
    ///     Displacement [m].
    /// v : float
    ///     Velocity [m/s].
    /// phi : float
    ///     Restoring force ``Phi`` [N].
    ///
    /// Returns
    /// -------
    /// float or None
    ///     ``r`` of sample ``samples_seen - 1 - lag``, or None while fewer than ``lag + 1``
    ///     samples have been seen.
    ///
    /// Notes
    /// -----
    /// A sample with a NaN or infinite value is a sensor dropout, counted in
    /// :attr:`dropped_samples`. The detector runs `lag` samples behind its input, so a gap
    /// shorter than `lag` is bridged by linear interpolation once the next valid sample
    /// arrives (the part of a longer gap that reaches the observer first is held).
    /// Residuals whose spline window contains a reconstructed sample are flagged by
    /// :attr:`last_output_valid`.
    ///
    /// Raises
    /// ------
    /// SimulationDiverged
    ///     If the detector's states leave their bounds; raised again by every later call
    ///     until :meth:`reset`.
    fn update(&mut self, py: Python<'_>, x: f64, v: f64, phi: f64) -> PyResult<Option<f64>> {
        self.inner.step(x, v, phi).or_raise(py)
    }

    /// Take in a block of samples; return the residual (16) for each.
    ///
    /// Parameters
    /// ----------
    /// x, v, phi : array_like
    ///     Displacement [m], velocity [m/s] and restoring force [N], 1-D, of one length.
    ///     NaN or infinite values are dropouts, bridged as in :meth:`update`.
    /// return_valid : bool, default False
    ///     Also return, for each output, whether it is a residual whose spline window was
    ///     free of dropouts (False while warming up).
    ///
    /// Returns
    /// -------
    /// rs : numpy.ndarray
    ///     ``rs[i]`` is the residual of the input ``lag`` samples before input ``i``
    ///     (counting across calls); NaN while warming up, i.e. for the first `lag` samples
    ///     after construction or :meth:`reset`.
    /// valid : numpy.ndarray of bool
    ///     Only if `return_valid`: the :attr:`last_output_valid` flag of each output.
    ///
    /// Raises
    /// ------
    /// InputError
    ///     If the arrays differ in length or are not 1-D.
    /// SimulationDiverged
    ///     If the detector's states leave their bounds (the samples before have been taken
    ///     in).
    /// TypeError
    ///     If an array is not numeric.
    ///
    /// Notes
    /// -----
    /// Blocks of 1024 samples or more are processed with the GIL released.
    #[pyo3(signature = (x, v, phi, *, return_valid=false))]
    fn update_many(
        &mut self,
        py: Python<'_>,
        x: &Bound<'_, PyAny>,
        v: &Bound<'_, PyAny>,
        phi: &Bound<'_, PyAny>,
        return_valid: bool,
    ) -> PyResult<Py<PyAny>> {
        let (x, v, phi) = (samples(x, "x")?, samples(v, "v")?, samples(phi, "phi")?);
        let mut out = vec![f64::NAN; x.len()];
        let mut valid = vec![false; if return_valid { x.len() } else { 0 }];
        let detector = &mut self.inner;
        let mut run = || {
            let valid = return_valid.then_some(valid.as_mut_slice());
            detector.step_many(&x, &v, &phi, &mut out, valid)
        };
        let result = if x.len() >= DETACH_MIN_SAMPLES {
            py.detach(run)
        } else {
            run()
        };
        result.or_raise(py)?;
        let out = to_numpy(py, out).into_any();
        if return_valid {
            let valid = PyArray1::from_vec(py, valid).into_any().unbind();
            Ok(PyTuple::new(py, [out, valid])?.into_any().unbind())
        } else {
            Ok(out)
        }
    }

    /// Forget every sample: back to the freshly constructed state.
    fn reset(&mut self) {
        self.inner.reset();
    }

    /// The detector's complete state as a versioned, checksummed byte string.
    ///
    /// Returns
    /// -------
    /// bytes
    ///     A checkpoint; :meth:`from_bytes` restores a detector that continues
    ///     bit-identically. Pickling a detector uses the same bytes.
    fn to_bytes<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        PyBytes::new(py, &self.inner.to_bytes())
    }

    /// A detector restored from :meth:`to_bytes`.
    ///
    /// Parameters
    /// ----------
    /// data : bytes
    ///     A checkpoint.
    ///
    /// Returns
    /// -------
    /// Detector
    ///
    /// Raises
    /// ------
    /// InputError
    ///     If `data` is not a checkpoint of this format version, or is truncated or
    ///     corrupted.
    /// ParameterError
    ///     If the stored parameters are invalid.
    #[staticmethod]
    fn from_bytes(py: Python<'_>, data: &[u8]) -> PyResult<Self> {
        let inner = Detector::from_bytes(data).or_raise(py)?;
        Ok(Self { inner })
    }

    /// Pickle support through the checkpoint bytes.
    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyBytes>,))> {
        let bytes = slf.borrow().to_bytes(slf.py());
        Ok((slf.get_type().getattr("from_bytes")?, (bytes,)))
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "Detector(dt={}, lag={}, samples_seen={})",
            repr::float(py, self.inner.dt())?,
            self.inner.lag(),
            self.inner.samples_seen()
        ))
    }

    /// Bytes of the whole object: the core ``Detector`` (``size_of``, 3848 bytes, all
    /// inline: it owns no heap memory) plus the Python object header and PyO3's borrow
    /// flag, i.e. ``type(det).__basicsize__``. ``sys.getsizeof`` adds the 16-byte header
    /// of the garbage collector.
    fn __sizeof__(slf: &Bound<'_, Self>) -> PyResult<usize> {
        let basic: usize = slf.get_type().getattr("__basicsize__")?.extract()?;
        // The object embeds the core detector, so it can be no smaller.
        Ok(basic.max(std::mem::size_of::<Detector>()))
    }
}
