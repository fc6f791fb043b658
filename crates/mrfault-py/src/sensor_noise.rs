//! `SensorNoise`: the sensors between a `Simulation` and the detector, an immutable value
//! class over the core's `SensorNoiseSettings`. Every call starts the noise streams from
//! the seed, so a call is a pure function of its arguments.

use mrfault_core::sensors::accelerometer_noise::{
    add_accelerometer_noise, ACCEL_BASE, ACCEL_FLOOR_1, ACCEL_GROUND,
};
use mrfault_core::{ChannelNoise, Error, SensorNoise, SensorNoiseSettings};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::PyOverflowError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple, PyType};

use crate::arrays::{samples, to_numpy};
use crate::errors::{parameter_error_exact, real_arg, to_py_err, type_error, type_name, OrRaise};
use crate::params::{apply, as_dict, number, require_all, unknown_key};
use crate::repr;
use crate::simulate::PySimulation;

real_arg!(x_arg, "x");
real_arg!(v_arg, "v");
real_arg!(phi_arg, "phi");
real_arg!(x_bias_arg, "x_bias");
real_arg!(v_bias_arg, "v_bias");
real_arg!(phi_bias_arg, "phi_bias");
real_arg!(x_step_arg, "x_step");
real_arg!(v_step_arg, "v_step");
real_arg!(phi_step_arg, "phi_step");
real_arg!(a_arg, "a");

/// The constructor's keyword names, in signature order.
const NAMES: [&str; 11] = [
    "x", "v", "phi", "seed", "x_bias", "v_bias", "phi_bias", "x_step", "v_step", "phi_step", "a",
];

/// What a seed must be, in the words of its `ParameterError`.
const SEED_BOUND: &str = "an integer in [0, 2**64 - 1]";

/// The `seed` argument: any Python integer (anything with `__index__`) in
/// `[0, 2**64 - 1]`. Out of that range a `ParameterError` naming `seed` (not the
/// `OverflowError` of a plain `u64` argument); not an integer, a `TypeError` naming it.
fn seed_arg(obj: &Bound<'_, PyAny>) -> PyResult<u64> {
    let py = obj.py();
    match obj.extract::<u64>() {
        Ok(seed) => Ok(seed),
        Err(e) if e.is_instance_of::<PyOverflowError>(py) => {
            // Beyond f64 too (|seed| > 1.8e308): reported as infinite, with its sign.
            let fallback = if obj.lt(0).unwrap_or(false) {
                f64::NEG_INFINITY
            } else {
                f64::INFINITY
            };
            let written = obj.str().map_or_else(|_| "?".to_owned(), |s| s.to_string());
            let value = obj.extract::<f64>().unwrap_or(fallback);
            Err(parameter_error_exact(
                py, "seed", &written, value, SEED_BOUND,
            ))
        }
        Err(cause) => {
            let err = type_error("seed", "an int", &type_name(obj));
            err.set_cause(py, Some(cause));
            Err(err)
        }
    }
}

/// The `every` argument of `measure`: an integer >= 1; one too large for an `i64` is
/// taken as "one sample" like any other beyond the record's length.
fn every_arg(obj: &Bound<'_, PyAny>) -> PyResult<usize> {
    let py = obj.py();
    let n = match obj.extract::<i64>() {
        Ok(n) => n,
        Err(e) if e.is_instance_of::<PyOverflowError>(py) => {
            if obj.lt(0).unwrap_or(false) {
                i64::MIN
            } else {
                i64::MAX
            }
        }
        Err(cause) => {
            let err = type_error("every", "an int", &type_name(obj));
            err.set_cause(py, Some(cause));
            return Err(err);
        }
    };
    usize::try_from(n).ok().filter(|&n| n >= 1).ok_or_else(|| {
        to_py_err(
            py,
            Error::Parameter {
                name: "every",
                value: obj.extract::<f64>().unwrap_or(n as f64),
                bound: "an integer >= 1".into(),
            },
        )
    })
}

/// A new float64 array.
type Array = Py<PyArray1<f64>>;
/// The measured `(x, v, phi)`.
type Signals = (Array, Array, Array);
/// The measured `(t, x, v, phi)`.
type TimedSignals = (Array, Array, Array, Array);

/// Sensors that measure the displacement, velocity and restoring force of a
/// :class:`Simulation` as real ones would: white Gaussian noise, a constant bias and the
/// rounding of an ADC, per channel, from a seed.
///
/// Each channel (``x`` [m], ``v`` [m/s], ``phi`` [N]) measures sample ``k`` of its signal
/// ``s`` as
///
/// ::
///
///     s_meas[k] = step * round((s[k] + sigma * n[k] + bias) / step)
///
/// evaluated in that order, where ``n[k]`` is the ``k``-th standard normal of the
/// channel's own stream and ``round`` goes to the nearest integer, ties to even (as
/// ``numpy.round``); a zero ``step`` means no rounding. The measured signals feed
/// :func:`detect` or a :class:`Monitor` as the plant's ``x, v, Phi`` of eqs (9)-(16) would.
///
/// Parameters
/// ----------
/// x : float, default 0.0
///     Standard deviation of the displacement noise [m], >= 0 (0.1 mm, ``1e-4``, for a
///     good LVDT).
/// v : float, default 0.0
///     Standard deviation of the velocity noise [m/s], >= 0 (``1e-3`` for a velocity
///     transducer).
/// phi : float, default 0.0
///     Standard deviation of the force noise [N], >= 0 (``1e3`` for a load cell at 0.1 %
///     of a 1 MN range).
/// seed : int, default 0
///     Seed of the three noise streams, an integer in ``[0, 2**64 - 1]``.
/// x_bias, v_bias, phi_bias : float, default 0.0
///     Constant offset of each channel [its unit], finite.
/// x_step, v_step, phi_step : float, default 0.0
///     Resolution of each channel's ADC [its unit], >= 0: the measured value is the
///     nearest multiple of it; 0 for none.
/// a : float, default 0.0
///     Standard deviation of every accelerometer's white noise [m/s^2], >= 0, each
///     accelerometer its own stream (:meth:`accelerations`).
///
/// Raises
/// ------
/// ParameterError
///     If a standard deviation or step is negative or not finite, a bias is not finite,
///     or `seed` is outside ``[0, 2**64 - 1]``; the message names the argument.
/// TypeError
///     If a value is not a real number (`seed`: not an int), naming the argument.
///
/// See Also
/// --------
/// simulate : the plant whose signals these sensors measure.
///
/// Notes
/// -----
/// **Streams.** The seed feeds a SplitMix64 sequence whose first four words are the
/// xoshiro256++ state of the ``x`` channel, the next four that of ``v`` and the next four
/// that of ``phi``; normals come from Marsaglia's polar method. Each channel consumes its
/// own stream only, so the noise on ``x`` is the same whatever ``v`` and ``phi`` are set
/// to. The numbers are bit-identical on every run and platform (integer arithmetic and
/// correctly rounded floating-point operations only; the logarithm is computed from them
/// too, not taken from the C library).
///
/// **Each call starts from the seed**: :meth:`apply` twice on the same signals gives the
/// same measurements. For independent realisations use different seeds.
///
/// **Pass-through.** A channel with zero noise, bias and step returns its input bit for
/// bit; NaN samples (dropouts) stay NaN whatever the settings.
///
/// Instances are immutable, compare and hash by value, and pickle.
///
/// Examples
/// --------
/// >>> import numpy as np, mrfault as mf
/// >>> noise = mf.SensorNoise(x=1e-4, v=1e-3, phi=1e3, seed=0, phi_step=100.0)
/// >>> zeros = np.zeros(100_000)
/// >>> x, v, phi = noise.apply_arrays(zeros, zeros, zeros)
/// >>> round(float(x.std()) / 1e-4, 2), bool(np.all(phi % 100.0 == 0.0))
/// (1.0, True)
#[pyclass(module = "mrfault._core", name = "SensorNoise", frozen, eq)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PySensorNoise {
    pub(crate) inner: SensorNoiseSettings,
    /// Standard deviation of every accelerometer's noise [m/s^2].
    pub(crate) a: f64,
}

#[pymethods]
impl PySensorNoise {
    // One keyword per channel and quantity, so more than clippy's seven.
    #[allow(clippy::too_many_arguments)]
    #[new]
    #[pyo3(
        signature = (
            *,
            x = 0.0,
            v = 0.0,
            phi = 0.0,
            seed = 0,
            x_bias = 0.0,
            v_bias = 0.0,
            phi_bias = 0.0,
            x_step = 0.0,
            v_step = 0.0,
            phi_step = 0.0,
            a = 0.0,
        ),
        text_signature = "(*, x=0.0, v=0.0, phi=0.0, seed=0, x_bias=0.0, v_bias=0.0, \
                          phi_bias=0.0, x_step=0.0, v_step=0.0, phi_step=0.0, a=0.0)"
    )]
    fn new(
        py: Python<'_>,
        #[pyo3(from_py_with = x_arg)] x: f64,
        #[pyo3(from_py_with = v_arg)] v: f64,
        #[pyo3(from_py_with = phi_arg)] phi: f64,
        #[pyo3(from_py_with = seed_arg)] seed: u64,
        #[pyo3(from_py_with = x_bias_arg)] x_bias: f64,
        #[pyo3(from_py_with = v_bias_arg)] v_bias: f64,
        #[pyo3(from_py_with = phi_bias_arg)] phi_bias: f64,
        #[pyo3(from_py_with = x_step_arg)] x_step: f64,
        #[pyo3(from_py_with = v_step_arg)] v_step: f64,
        #[pyo3(from_py_with = phi_step_arg)] phi_step: f64,
        #[pyo3(from_py_with = a_arg)] a: f64,
    ) -> PyResult<Self> {
        let channel = |sigma, bias, step| ChannelNoise { sigma, bias, step };
        let inner = SensorNoiseSettings {
            x: channel(x, x_bias, x_step),
            v: channel(v, v_bias, v_step),
            phi: channel(phi, phi_bias, phi_step),
            seed,
        };
        inner.validate().or_raise(py)?;
        check_accelerometer(py, a)?;
        Ok(Self { inner, a })
    }

    /// Standard deviation of every accelerometer's noise [m/s^2].
    #[getter]
    fn a(&self) -> f64 {
        self.a
    }

    /// The accelerations of a simulation as its accelerometers measure them: white
    /// noise of standard deviation `a` on each, each accelerometer its own stream of the
    /// seed (after those of ``x``, ``v``, ``phi``: the ground's, the base slab's, then
    /// floor 1's, 2's, ...), so that they are independent of each other and of the other
    /// channels. Each call starts from the seed.
    ///
    /// Parameters
    /// ----------
    /// sim : Simulation
    ///     From :func:`simulate` (with a :class:`Superstructure` for floors).
    ///
    /// Returns
    /// -------
    /// tuple
    ///     ``(a_ground, a_base, a_floors)``, new float64 arrays; `a_floors` of shape
    ///     ``(len(sim), storeys)`` or None without a superstructure.
    ///
    /// Raises
    /// ------
    /// TypeError
    ///     If `sim` is not a :class:`Simulation`.
    fn accelerations<'py>(
        &self,
        py: Python<'py>,
        sim: &Bound<'py, PySimulation>,
    ) -> PyResult<MeasuredAccelerations<'py>> {
        let seed = self.inner.seed;
        let noisy = |values: &Bound<'py, PyArray1<f64>>,
                     index: usize|
         -> PyResult<Bound<'py, PyArray1<f64>>> {
            let mut v = values.to_vec()?;
            add_accelerometer_noise(&mut v, self.a, seed, index).or_raise(py)?;
            Ok(PyArray1::from_vec(py, v))
        };
        let ground = noisy(&sim.get().a_ground_array(py)?, ACCEL_GROUND)?;
        let base = noisy(&sim.get().a_base_array(py)?, ACCEL_BASE)?;
        let floors = match sim.get().a_floors_array(py) {
            None => None,
            Some(f) => {
                let mut values = f.to_owned_array();
                for (i, mut column) in values.columns_mut().into_iter().enumerate() {
                    let mut v = column.to_vec();
                    add_accelerometer_noise(&mut v, self.a, seed, ACCEL_FLOOR_1 + i)
                        .or_raise(py)?;
                    for (slot, x) in column.iter_mut().zip(v) {
                        *slot = x;
                    }
                }
                Some(PyArray2::from_owned_array(py, values))
            }
        };
        Ok((ground, base, floors))
    }

    /// One accelerometer's record measured: white noise of standard deviation `a` from
    /// the stream of accelerometer `index` (0 the ground, 1 the base slab, ``1 + i`` floor
    /// ``i``), as :meth:`accelerations` draws it.
    ///
    /// Parameters
    /// ----------
    /// values : array_like
    ///     The accelerometer's true signal [m/s^2], 1-D.
    /// index : int
    ///     The accelerometer.
    ///
    /// Returns
    /// -------
    /// numpy.ndarray
    ///
    /// Raises
    /// ------
    /// InputError
    ///     If `values` is not 1-D.
    fn apply_accelerometer<'py>(
        &self,
        py: Python<'py>,
        values: &Bound<'py, PyAny>,
        index: usize,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut v = samples(values, "values")?;
        add_accelerometer_noise(&mut v, self.a, self.inner.seed, index).or_raise(py)?;
        Ok(PyArray1::from_vec(py, v))
    }

    /// Standard deviation of the displacement noise [m].
    #[getter]
    fn x(&self) -> f64 {
        self.inner.x.sigma
    }

    /// Standard deviation of the velocity noise [m/s].
    #[getter]
    fn v(&self) -> f64 {
        self.inner.v.sigma
    }

    /// Standard deviation of the force noise [N].
    #[getter]
    fn phi(&self) -> f64 {
        self.inner.phi.sigma
    }

    /// Seed of the three noise streams.
    #[getter]
    fn seed(&self) -> u64 {
        self.inner.seed
    }

    /// Constant offset of the displacement [m].
    #[getter]
    fn x_bias(&self) -> f64 {
        self.inner.x.bias
    }

    /// Constant offset of the velocity [m/s].
    #[getter]
    fn v_bias(&self) -> f64 {
        self.inner.v.bias
    }

    /// Constant offset of the force [N].
    #[getter]
    fn phi_bias(&self) -> f64 {
        self.inner.phi.bias
    }

    /// Resolution of the displacement [m] (0: not quantised).
    #[getter]
    fn x_step(&self) -> f64 {
        self.inner.x.step
    }

    /// Resolution of the velocity [m/s] (0: not quantised).
    #[getter]
    fn v_step(&self) -> f64 {
        self.inner.v.step
    }

    /// Resolution of the force [N] (0: not quantised).
    #[getter]
    fn phi_step(&self) -> f64 {
        self.inner.phi.step
    }

    /// The simulation's ``x, v, phi`` as these sensors measure them, at every sample.
    ///
    /// Parameters
    /// ----------
    /// sim : Simulation
    ///     The plant's signals, from :func:`simulate`.
    ///
    /// Returns
    /// -------
    /// tuple of numpy.ndarray
    ///     ``(x, v, phi)``, new float64 arrays of ``len(sim)`` samples (``sim.t`` is
    ///     their time). The streams start from the seed at every call.
    ///
    /// Raises
    /// ------
    /// TypeError
    ///     If `sim` is not a :class:`Simulation`.
    ///
    /// See Also
    /// --------
    /// measure : the same, decimated, with the time stamps.
    fn apply(&self, py: Python<'_>, sim: &Bound<'_, PySimulation>) -> PyResult<Signals> {
        let [_, x, v, phi] = sim.get().measurements();
        self.apply_copies(
            py,
            samples(x.bind(py), "x")?,
            samples(v.bind(py), "v")?,
            samples(phi.bind(py), "phi")?,
        )
    }

    /// Measured signals of any record of ``x, v, phi``, as :meth:`apply` gives for a
    /// :class:`Simulation`.
    ///
    /// Parameters
    /// ----------
    /// x : array_like
    ///     Displacement [m], 1-D.
    /// v : array_like
    ///     Velocity [m/s], 1-D, as long as `x`.
    /// phi : array_like
    ///     Restoring force [N], 1-D, as long as `x`.
    ///
    /// Returns
    /// -------
    /// tuple of numpy.ndarray
    ///     ``(x, v, phi)`` measured, new float64 arrays. Non-finite samples stay
    ///     non-finite.
    ///
    /// Raises
    /// ------
    /// InputError
    ///     If an array is not 1-D, or `v` or `phi` differs in length from `x` (naming it).
    /// TypeError
    ///     If an array is not numeric, naming it.
    fn apply_arrays(
        &self,
        py: Python<'_>,
        x: &Bound<'_, PyAny>,
        v: &Bound<'_, PyAny>,
        phi: &Bound<'_, PyAny>,
    ) -> PyResult<Signals> {
        self.apply_copies(py, samples(x, "x")?, samples(v, "v")?, samples(phi, "phi")?)
    }

    /// The simulation as sensors sampling every `every`-th step measure it, with the
    /// time stamps: ``every=5`` turns a 1 kHz simulation into 200 Hz measurements,
    /// ``every=10`` into 100 Hz.
    ///
    /// The record is decimated, then measured: sample ``i`` is ``sim``'s sample
    /// ``i * every`` with the ``i``-th noise of the streams, so
    /// ``noise.measure(sim, every=5)[1:]`` equals
    /// ``noise.apply_arrays(sim.x[::5], sim.v[::5], sim.phi[::5])``, and ``every=1``
    /// gives ``(sim.t, *noise.apply(sim))``. There is no anti-alias filter: a sensor
    /// takes the instantaneous value.
    ///
    /// Parameters
    /// ----------
    /// sim : Simulation
    ///     The plant's signals, from :func:`simulate`.
    /// every : int, default 1
    ///     Decimation factor, >= 1: keep samples ``0, every, 2 every, ...``.
    ///
    /// Returns
    /// -------
    /// tuple of numpy.ndarray
    ///     ``(t, x, v, phi)``, new float64 arrays of ``ceil(len(sim) / every)`` samples;
    ///     ``t`` is ``sim.t[::every]``.
    ///
    /// Raises
    /// ------
    /// ParameterError
    ///     If `every` is below 1.
    /// TypeError
    ///     If `sim` is not a :class:`Simulation` or `every` not an int.
    #[pyo3(signature = (sim, *, every = 1))]
    fn measure(
        &self,
        py: Python<'_>,
        sim: &Bound<'_, PySimulation>,
        #[pyo3(from_py_with = every_arg)] every: usize,
    ) -> PyResult<TimedSignals> {
        let [t, x, v, phi] = sim.get().measurements();
        let (t, x, v, phi) = (
            samples(t.bind(py), "t")?,
            samples(x.bind(py), "x")?,
            samples(v.bind(py), "v")?,
            samples(phi.bind(py), "phi")?,
        );
        let settings = self.inner;
        let m = py
            .detach(|| SensorNoise::new(&settings)?.measure_signals(&t, &x, &v, &phi, every))
            .or_raise(py)?;
        Ok((
            to_numpy(py, m.t),
            to_numpy(py, m.x),
            to_numpy(py, m.v),
            to_numpy(py, m.phi),
        ))
    }

    /// The settings as a dict ``{name: value}`` in the constructor's order (``seed`` an
    /// int, the rest floats); the inverse of :meth:`from_dict`, and
    /// ``SensorNoise(**n.to_dict()) == n``.
    ///
    /// Returns
    /// -------
    /// dict[str, float]
    ///     ``x, v, phi, seed, x_bias, v_bias, phi_bias, x_step, v_step, phi_step``.
    // Python's names; a #[pymethods] receiver is `&self` even for a Copy type.
    #[allow(clippy::wrong_self_convention)]
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for name in NAMES {
            match self.float_field(name) {
                Some(value) => dict.set_item(name, value)?,
                None => dict.set_item(name, self.inner.seed)?,
            }
        }
        Ok(dict)
    }

    /// Settings from a mapping ``{name: value}`` such as :meth:`to_dict` returns or a
    /// JSON object holds.
    ///
    /// Parameters
    /// ----------
    /// d : Mapping[str, float]
    ///     Values by the constructor's keyword names. A missing name takes its default
    ///     (no noise, no bias, no quantisation, seed 0), unless `strict`.
    /// strict : bool, default False
    ///     Require every name to be present.
    ///
    /// Returns
    /// -------
    /// SensorNoise
    ///
    /// Raises
    /// ------
    /// ParameterError
    ///     For a name that is not a setting (naming it), a missing name when `strict`, or
    ///     a value out of range.
    /// TypeError
    ///     If `d` is not a mapping, a value is not a number, or the seed not an int.
    #[classmethod]
    #[pyo3(signature = (d, *, strict = false))]
    fn from_dict(
        _cls: &Bound<'_, PyType>,
        py: Python<'_>,
        d: &Bound<'_, PyAny>,
        strict: bool,
    ) -> PyResult<Self> {
        let mut inner = SensorNoiseSettings::default();
        let mut a = 0.0;
        let mut seen = Vec::new();
        apply(&as_dict(d, "d")?, |name, value| {
            let known = NAMES
                .iter()
                .find(|n| **n == name)
                .ok_or_else(|| unknown_key(py, "SensorNoise", name, &NAMES))?;
            if *known == "seed" {
                inner.seed = seed_arg(value)?;
            } else if *known == "a" {
                a = number(known, value)?;
            } else if let Some(slot) = float_slot(&mut inner, known) {
                *slot = number(known, value)?;
            }
            seen.push(*known);
            Ok(())
        })?;
        if strict {
            require_all(py, "SensorNoise", &NAMES, &seen)?;
        }
        inner.validate().or_raise(py)?;
        check_accelerometer(py, a)?;
        Ok(Self { inner, a })
    }

    /// ``SensorNoise(x=..., v=..., phi=..., seed=...)``, with the biases and steps that
    /// are not zero; it evaluates back to an equal object.
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let mut parts = Vec::with_capacity(NAMES.len());
        for name in NAMES {
            match self.float_field(name) {
                Some(value) if (name.contains('_') || name == "a") && value == 0.0 => {}
                Some(value) => parts.push(format!("{name}={}", repr::float(py, value)?)),
                None => parts.push(format!("seed={}", self.inner.seed)),
            }
        }
        Ok(format!("SensorNoise({})", parts.join(", ")))
    }

    fn __hash__(&self, py: Python<'_>) -> PyResult<isize> {
        PyTuple::new(py, self.to_dict(py)?.values())?.hash()
    }

    /// Keyword arguments for pickle and copy: the constructor is keyword-only.
    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyDict>)> {
        Ok((PyTuple::empty(py), self.to_dict(py)?))
    }
}

impl PySensorNoise {
    /// The float setting called `name` (None for `seed`, the one integer).
    fn float_field(&self, name: &str) -> Option<f64> {
        if name == "a" {
            return Some(self.a);
        }
        let mut copy = self.inner;
        float_slot(&mut copy, name).map(|slot| *slot)
    }

    /// The measured signals of copies of `x`, `v`, `phi`, computed detached.
    fn apply_copies(
        &self,
        py: Python<'_>,
        x: Vec<f64>,
        v: Vec<f64>,
        phi: Vec<f64>,
    ) -> PyResult<Signals> {
        let settings = self.inner;
        let (x, v, phi) = py
            .detach(|| SensorNoise::new(&settings)?.apply(&x, &v, &phi))
            .or_raise(py)?;
        Ok((to_numpy(py, x), to_numpy(py, v), to_numpy(py, phi)))
    }
}

/// `Err(ParameterError)` naming `a` unless it is finite and >= 0.
fn check_accelerometer(py: Python<'_>, a: f64) -> PyResult<()> {
    add_accelerometer_noise(&mut [], a, 0, 0).or_raise(py)
}

/// `(a_ground, a_base, a_floors)` measured.
type MeasuredAccelerations<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Option<Bound<'py, PyArray2<f64>>>,
);

/// The float field of `settings` called `name` in the Python API (None for `seed`).
fn float_slot<'a>(settings: &'a mut SensorNoiseSettings, name: &str) -> Option<&'a mut f64> {
    let (channel, quantity) = match name.split_once('_') {
        Some((channel, quantity)) => (channel, quantity),
        None => (name, "sigma"),
    };
    let channel = match channel {
        "x" => &mut settings.x,
        "v" => &mut settings.v,
        "phi" => &mut settings.phi,
        _ => return None,
    };
    match quantity {
        "sigma" => Some(&mut channel.sigma),
        "bias" => Some(&mut channel.bias),
        "step" => Some(&mut channel.step),
        _ => None,
    }
}
