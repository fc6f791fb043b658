//! `simulate`: the plant (1)-(8) under a ground motion, and its result `Simulation`;
//! `simulate_detect`: the same run fused with the offline detector.

use mrfault_core::offline::simulate_building::{simulate_building, BuildingSimulation};
use mrfault_core::IsolatorParams;
use mrfault_core::{
    simulate as core_simulate, simulate_controlled, simulate_detect_with, simulate_into_columns,
    ControlLaw, ControlledSimulation, Error, Monitor, Simulation, SimulationColumns,
};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;

use crate::arrays::samples;
use crate::arrays::to_numpy;
use crate::damper::PyMRDamper;
use crate::decision_options::with_decision_options;
use crate::detect::PyDetection;
use crate::errors::{parameter_error, real_arg, to_py_err, OrRaise};
use crate::fault::PyFault;
use crate::ground_motion::PyGroundMotion;
use crate::out_arrays::{out_error, with_writable};
use crate::params::{gains_or_default, params_or_default, PyDetectorGains, PyIsolatorParams};
use crate::repr;
use crate::superstructure::PySuperstructure;

/// `(a_ground, a_base, a_floors)` of a building run.
type Accelerations = (Py<PyArray1<f64>>, Py<PyArray1<f64>>, Py<PyArray2<f64>>);

/// The plant's signals on the integration grid ``t[k] = k dt``, as returned by
/// :func:`simulate`. All arrays have the same length, ``len(sim)``.
///
/// Attributes
/// ----------
/// t : numpy.ndarray
///     Time [s].
/// x : numpy.ndarray
///     Displacement [m].
/// v : numpy.ndarray
///     Velocity [m/s].
/// w : numpy.ndarray
///     Bouc-Wen variable [-], eq (3).
/// phi : numpy.ndarray
///     Restoring force ``Phi`` [N], eq (2).
/// f : numpy.ndarray
///     Seismic force ``f = -m a_g`` [N], eq (1).
/// delta_a : numpy.ndarray
///     Fault size ``dA(t)`` [-], eqs (7)-(8); zero without a fault.
/// voltage, u, damper_force : numpy.ndarray or None
///     With a damper: the commanded voltage [V], the effective voltage at the damper [V]
///     and its controllable force [N]; None otherwise.
/// a_ground, a_base : numpy.ndarray
///     The ground's and the isolated base slab's absolute accelerations [m/s^2]: what
///     accelerometers record (without a superstructure ``a_base = -(c v + Phi) / m``,
///     eq 1; ``a_ground = -f / m``).
/// a_floors : numpy.ndarray or None
///     With a :class:`Superstructure`: the floors' absolute accelerations [m/s^2], shape
///     ``(len(t), storeys)``, storey 1 first; None otherwise.
#[pyclass(module = "mrfault._core", name = "Simulation", frozen)]
pub struct PySimulation {
    /// Time [s].
    #[pyo3(get)]
    t: Py<PyArray1<f64>>,
    /// Displacement ``x`` [m].
    #[pyo3(get)]
    x: Py<PyArray1<f64>>,
    /// Velocity ``v`` [m/s].
    #[pyo3(get)]
    v: Py<PyArray1<f64>>,
    /// Bouc-Wen variable ``w`` [-], eq (3).
    #[pyo3(get)]
    w: Py<PyArray1<f64>>,
    /// Restoring force ``Phi`` [N], eq (2).
    #[pyo3(get)]
    phi: Py<PyArray1<f64>>,
    /// Seismic force ``f = -m a_g`` [N], eq (1).
    #[pyo3(get)]
    f: Py<PyArray1<f64>>,
    /// Fault size ``dA(t)`` [-], eqs (7)-(8).
    #[pyo3(get)]
    delta_a: Py<PyArray1<f64>>,
    /// Commanded voltage ``V`` [V] (after saturation); None without a damper.
    #[pyo3(get)]
    voltage: Option<Py<PyArray1<f64>>>,
    /// Effective voltage ``u`` at the damper [V]; None without a damper.
    #[pyo3(get)]
    u: Option<Py<PyArray1<f64>>>,
    /// The damper's controllable force ``u (alpha_b w + c0_b v)`` [N]; None without a
    /// damper.
    #[pyo3(get)]
    damper_force: Option<Py<PyArray1<f64>>>,
    /// `(a_ground, a_base, a_floors)` of a building run; None: derived from eq (1).
    accelerations: Option<Accelerations>,
    /// `(m, c)` of the run, for the derived accelerations.
    mass_damping: (f64, f64),
    len: usize,
}

impl PySimulation {
    /// The Python object of a core result; the arrays take ownership of its vectors.
    pub(crate) fn new(py: Python<'_>, sim: Simulation, params: &IsolatorParams) -> Self {
        let len = sim.t.len();
        Self {
            t: to_numpy(py, sim.t),
            x: to_numpy(py, sim.x),
            v: to_numpy(py, sim.v),
            w: to_numpy(py, sim.w),
            phi: to_numpy(py, sim.phi),
            f: to_numpy(py, sim.f),
            delta_a: to_numpy(py, sim.delta_a),
            voltage: None,
            u: None,
            damper_force: None,
            accelerations: None,
            mass_damping: (params.m, params.c),
            len,
        }
    }

    /// The Python object of a building run.
    pub(crate) fn building(
        py: Python<'_>,
        run: BuildingSimulation,
        params: &IsolatorParams,
    ) -> PyResult<Self> {
        let storeys = run.storeys;
        let rows = run.a_base.len();
        let floors = numpy::ndarray::Array2::from_shape_vec((rows, storeys), run.a_floors)
            .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
        Ok(Self {
            accelerations: Some((
                to_numpy(py, run.a_ground),
                to_numpy(py, run.a_base),
                PyArray2::from_owned_array(py, floors).unbind(),
            )),
            ..Self::new(py, run.sim, params)
        })
    }

    /// The Python object of a controlled run.
    pub(crate) fn controlled(
        py: Python<'_>,
        run: ControlledSimulation,
        params: &IsolatorParams,
    ) -> Self {
        Self {
            voltage: Some(to_numpy(py, run.voltage)),
            u: Some(to_numpy(py, run.u)),
            damper_force: Some(to_numpy(py, run.damper_force)),
            ..Self::new(py, run.sim, params)
        }
    }

    /// Writes a passive run into this result's own arrays (`out=`), attached to the
    /// interpreter so that no other thread can touch them meanwhile.
    fn overwrite(
        &self,
        py: Python<'_>,
        ground: &mrfault_core::GroundMotion,
        params: &mrfault_core::IsolatorParams,
        fault: Option<&mrfault_core::Fault>,
        dt: f64,
        duration: Option<f64>,
    ) -> PyResult<()> {
        if self.voltage.is_some() {
            return Err(out_error(
                py,
                "is the Simulation of a run with a damper; a passive run needs one of a \
                 passive run"
                    .into(),
            ));
        }
        let columns = [
            ("t", &self.t),
            ("x", &self.x),
            ("v", &self.v),
            ("w", &self.w),
            ("phi", &self.phi),
            ("f", &self.f),
            ("delta_a", &self.delta_a),
        ];
        with_writable(py, columns, |[t, x, v, w, phi, f, delta_a]| {
            let columns = SimulationColumns {
                t,
                x,
                v,
                w,
                phi,
                f,
                delta_a,
            };
            simulate_into_columns(ground, params, fault, dt, duration, columns).or_raise(py)
        })
    }

    /// The measured signals ``t, x, v, phi``, the inputs of the detector.
    pub(crate) fn measurements(&self) -> [&Py<PyArray1<f64>>; 4] {
        [&self.t, &self.x, &self.v, &self.phi]
    }
}

impl PySimulation {
    /// The ground's acceleration (derived as ``-f / m`` without a superstructure).
    pub(crate) fn a_ground_array<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        if let Some((a, _, _)) = &self.accelerations {
            return Ok(a.bind(py).clone());
        }
        let f = self.f.bind(py).try_readonly()?;
        let m = self.mass_damping.0;
        Ok(PyArray1::from_iter(
            py,
            f.as_slice()?.iter().map(|f| -f / m),
        ))
    }

    /// The base slab's acceleration.
    pub(crate) fn a_base_array<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        if let Some((_, a, _)) = &self.accelerations {
            return Ok(a.bind(py).clone());
        }
        let (v, phi) = (
            self.v.bind(py).try_readonly()?,
            self.phi.bind(py).try_readonly()?,
        );
        let (m, c) = self.mass_damping;
        let values = v
            .as_slice()?
            .iter()
            .zip(phi.as_slice()?)
            .map(|(v, p)| -(c * v + p) / m);
        Ok(PyArray1::from_iter(py, values))
    }

    /// The floors' accelerations, None without a superstructure.
    pub(crate) fn a_floors_array<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.accelerations
            .as_ref()
            .map(|(_, _, a)| a.bind(py).clone())
    }
}

#[pymethods]
impl PySimulation {
    /// Absolute ground acceleration [m/s^2].
    #[getter]
    fn a_ground<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.a_ground_array(py)
    }

    /// Absolute acceleration of the isolated base slab [m/s^2].
    #[getter]
    fn a_base<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.a_base_array(py)
    }

    /// Absolute floor accelerations [m/s^2], ``(len(t), storeys)``; None without a
    /// superstructure.
    #[getter]
    fn a_floors<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.a_floors_array(py)
    }

    fn __len__(&self) -> usize {
        self.len
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        // Read from `t` (a run written over with `out=` may have another span).
        let t = self.t.bind(py).try_readonly()?;
        let t = t.as_slice().unwrap_or(&[]);
        let (first, last) = (
            t.first().copied().unwrap_or(0.0),
            t.last().copied().unwrap_or(0.0),
        );
        Ok(format!(
            "Simulation(len={}, t=[{}, {}] s)",
            self.len,
            repr::float(py, first)?,
            repr::float(py, last)?
        ))
    }
}

real_arg!(dt_arg, "dt");
real_arg!(duration_arg, "duration", optional);

/// Simulate the base-isolated structure under a ground motion, paper eqs (1)-(8).
///
/// ::
///
///     (1)  m x'' + c x' + Phi = f(t),         f = -m a_g(t)
///     (2)  Phi = alpha0 kappa x + (1 - alpha0) D kappa w
///     (3)  w'  = (A v - beta0 |v| |w|^(n-1) w - lam v |w|^n) / D + Delta(t)
///     (7)  Delta = dA(t) v / D                (stiffness fault)
///     (8)  Delta = dA(t) v' / D               (damping fault)
///
/// The plant starts from rest and is integrated with fixed-step RK4 on the grid
/// ``t[k] = k dt``; ``a_g`` is interpolated linearly from the record at every RK4 stage and
/// is zero after the record ends. The GIL is released while integrating.
///
/// Parameters
/// ----------
/// ground_motion : GroundMotion
///     The record ``a_g`` [m/s^2].
/// params : IsolatorParams, optional
///     The plant; the paper's values if omitted.
/// fault : Fault, optional
///     The fault ``Delta(t)``; healthy (``Delta = 0``) if omitted.
/// dt : float, default 1e-3
///     Integration step [s], > 0.
/// duration : float, optional
///     Simulated time [s], >= 0; the record's duration if omitted. Beyond the record the
///     ground is at rest.
/// damper : MRDamper, optional
///     A semi-active MR damper in the isolator, (D1)-(D4) of docs/mr_damper.md; its
///     voltage follows `control`.
/// control : str or array_like, optional
///     With a damper: ``"passive-off"`` (0 V, the default), ``"passive-on"`` (``v_max``),
///     ``"semiactive"`` (Lyapunov control, Jansen & Dyke 2000), ``"clipped"`` (Dyke et al.
///     1996's clipping of a desired viscous force of damping ratio 0.3), or one commanded
///     voltage per output sample [V]; each saturated to ``[0, v_max]``.
/// out : Simulation, optional
///     An earlier result of a passive run (no damper) with as many samples as this run
///     has, whose arrays are written over in place and which is returned, as NumPy's
///     ``out=``: a repeated run then allocates nothing and writes into memory that is
///     already mapped. The values are those of a fresh call, bit for bit. The GIL is held
///     while writing into it; after an error its contents are unspecified.
/// superstructure : Superstructure, optional
///     Storeys above the isolated base slab (docs/sensors.md): the slab's mass is
///     ``params.m`` minus theirs, and the result's ``a_floors`` holds their absolute
///     accelerations. Not with `out`, `damper` or `control`.
///
/// Returns
/// -------
/// Simulation
///     ``t, x, v, w, phi, f, delta_a`` on the grid, ``floor(duration / dt) + 1`` samples
///     (`out` itself if given).
///
/// Raises
/// ------
/// ParameterError
///     If `dt` or `duration` is out of range, or a stiffness fault makes ``A + dA <= 0``.
/// InputError
///     If `out` is not a Simulation, is one of a run with a damper (or `damper` is
///     given), its length differs from this run's, or an array of it is not writeable.
/// SimulationDiverged
///     If a state becomes non-finite or ``|w|`` leaves ten times its Bouc-Wen bound (e.g.
///     a large negative damping fault); ``.time`` is when it happened.
///
/// Examples
/// --------
/// >>> import numpy as np, mrfault as mf
/// >>> gm = mf.GroundMotion(np.sin(np.linspace(0.0, 20.0, 501)), dt=0.01)
/// >>> sim = mf.simulate(gm, fault=mf.Fault.stiffness(delta_a=-0.2, start=1.0, end=3.0))
/// >>> len(sim), float(sim.t[-1])
/// (5001, 5.0)
#[pyfunction]
#[pyo3(signature = (ground_motion, *, params=None, fault=None, dt=1e-3, duration=None, damper=None, control=None, out=None, superstructure=None))]
#[allow(clippy::too_many_arguments)] // the plant's keyword options
pub fn simulate(
    py: Python<'_>,
    ground_motion: &Bound<'_, PyGroundMotion>,
    params: Option<&Bound<'_, PyIsolatorParams>>,
    fault: Option<&Bound<'_, PyFault>>,
    #[pyo3(from_py_with = dt_arg)] dt: f64,
    #[pyo3(from_py_with = duration_arg)] duration: Option<f64>,
    damper: Option<&Bound<'_, PyMRDamper>>,
    control: Option<&Bound<'_, PyAny>>,
    out: Option<&Bound<'_, PyAny>>,
    superstructure: Option<&Bound<'_, PySuperstructure>>,
) -> PyResult<Py<PySimulation>> {
    if let Some(storeys) = superstructure {
        if out.is_some() || damper.is_some() || control.is_some() {
            return Err(parameter_error(
                py,
                "`superstructure` takes no `out`, `damper` or `control` (a passive run of \
                 a new building)"
                    .into(),
            ));
        }
        let params = params_or_default(params);
        let ground = &ground_motion.get().inner;
        let fault = fault.map(|f| &f.get().inner);
        let storeys = &storeys.get().inner;
        let run = py
            .detach(|| simulate_building(ground, &params, storeys, fault, dt, duration))
            .or_raise(py)?;
        return Py::new(py, PySimulation::building(py, run, &params)?);
    }
    let out = out
        .map(|o| {
            o.cast::<PySimulation>().cloned().map_err(|_| {
                out_error(
                    py,
                    format!(
                        "must be a Simulation returned by an earlier simulate, not {}",
                        type_name(o)
                    ),
                )
            })
        })
        .transpose()?;
    if out.is_some() && damper.is_some() {
        return Err(out_error(
            py,
            "is not supported with a `damper` (a passive run only)".into(),
        ));
    }
    let params = params_or_default(params);
    // Frozen classes: their Rust data is immutable and kept alive by the borrowed
    // references, so the core may read it while detached.
    let ground = &ground_motion.get().inner;
    let fault = fault.map(|f| &f.get().inner);
    let Some(damper) = damper else {
        if control.is_some() {
            return Err(parameter_error(
                py,
                "`control` needs a `damper` (an MRDamper) to act on".into(),
            ));
        }
        if fault.is_some_and(|f| f.is_voltage_fault()) {
            return Err(parameter_error(
                py,
                "`fault`: a coil or stuck-voltage fault needs a `damper`".into(),
            ));
        }
        if let Some(out) = out {
            out.get()
                .overwrite(py, ground, &params, fault, dt, duration)?;
            return Ok(out.unbind());
        }
        let sim = py
            .detach(|| core_simulate(ground, &params, fault, dt, duration))
            .or_raise(py)?;
        return Py::new(py, PySimulation::new(py, sim, &params));
    };
    let law = control_law(control, &params)?;
    let damper = damper.get().inner;
    let run = py
        .detach(|| simulate_controlled(ground, &params, &damper, &law, fault, dt, duration))
        .or_raise(py)?;
    Py::new(py, PySimulation::controlled(py, run, &params))
}

/// The name of an argument's type, for messages.
pub(crate) fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map_or_else(|_| "an object".to_owned(), |n| n.to_string())
}

/// The damping ratio of the clipped law's desired viscous force, on the isolator's
/// small-amplitude stiffness.
const CLIPPED_DAMPING_RATIO: f64 = 0.3;

/// The control law of a `control=` argument.
fn control_law(
    control: Option<&Bound<'_, PyAny>>,
    params: &mrfault_core::IsolatorParams,
) -> PyResult<ControlLaw> {
    let Some(control) = control else {
        return Ok(ControlLaw::PassiveOff);
    };
    if let Ok(name) = control.extract::<String>() {
        return match name.as_str() {
            "passive-off" => Ok(ControlLaw::PassiveOff),
            "passive-on" => Ok(ControlLaw::PassiveOn),
            "semiactive" => Ok(ControlLaw::Lyapunov),
            "clipped" => Ok(ControlLaw::Clipped {
                c_desired: CLIPPED_DAMPING_RATIO
                    * 2.0
                    * (params.small_amplitude_stiffness() * params.m).sqrt(),
            }),
            other => Err(to_py_err(
                control.py(),
                Error::Input {
                    name: "control",
                    problem: format!(
                        "is {other:?}, must be \"passive-off\", \"passive-on\", \"semiactive\", \
                         \"clipped\" or an array of commanded voltages"
                    ),
                },
            )),
        };
    }
    Ok(ControlLaw::Record(samples(control, "control")?))
}

with_decision_options! {
/// Simulate the structure and run the offline detector on it, one trajectory in one pass.
///
/// The same as ``sim = simulate(ground_motion, ...)`` followed by
/// ``res = detect(sim.t, sim.x, sim.v, sim.phi, ...)``, bit for bit and with the same
/// errors, without reading the trajectory back from memory: the plant hands each sample
/// to the detector's observer and healthy model (eqs 9-15) as soon as it is computed. The
/// spline derivative of ``w_hat`` needs every sample, so it, the residual (eq 16) and the
/// decisions run after the last step, as in :func:`detect`. The GIL is released while
/// computing. A passive isolator only: with an MR damper call :func:`simulate` and
/// :func:`detect`.
///
/// Parameters
/// ----------
/// ground_motion : GroundMotion
///     The record ``a_g`` [m/s^2].
/// params : IsolatorParams, optional
///     The plant, and the detector's model of it; the paper's values if omitted.
/// gains : DetectorGains, optional
///     ``k1, k2, K``; the paper's values if omitted.
/// fault : Fault, optional
///     A stiffness or damping fault ``Delta(t)``; healthy if omitted.
/// dt : float, default 1e-3
///     Integration and sampling step [s], > 0.
/// duration : float, optional
///     Simulated time [s], >= 0; the record's duration if omitted.
/// lag, memory, threshold, min_velocity, smoothing, warmup, confirm, regression, acceleration
///     The decision options, as in :func:`detect`.
///
/// Returns
/// -------
/// (Simulation, Detection)
///     What :func:`simulate` and :func:`detect` would have returned.
///
/// Raises
/// ------
/// ParameterError
///     As :func:`simulate` and :func:`detect` (and for a coil or stuck-voltage fault,
///     which needs a damper).
/// InputError
///     If the run has fewer than 4 samples (too short for the spline).
/// SimulationDiverged
///     If the plant or the detector diverges; the plant's error comes first.
///
/// Examples
/// --------
/// >>> import numpy as np, mrfault as mf
/// >>> gm = mf.GroundMotion(np.sin(np.linspace(0.0, 20.0, 501)), dt=0.01)
/// >>> sim, res = mf.simulate_detect(gm, fault=mf.Fault.stiffness(-0.2, 1.0, 3.0))
/// >>> len(sim) == len(res)
/// True
#[pyfunction]
#[allow(clippy::too_many_arguments)] // the plant's and the decision stage's keyword options
signature = (ground_motion, *, params=None, gains=None, fault=None, dt=1e-3, duration=None, lag=20)
    + sequential;
pub fn simulate_detect(
    py: Python<'_>,
    ground_motion: &Bound<'_, PyGroundMotion>,
    params: Option<&Bound<'_, PyIsolatorParams>>,
    gains: Option<&Bound<'_, PyDetectorGains>>,
    fault: Option<&Bound<'_, PyFault>>,
    #[pyo3(from_py_with = dt_arg)] dt: f64,
    #[pyo3(from_py_with = duration_arg)] duration: Option<f64>,
    lag: usize
) + options -> PyResult<(PySimulation, PyDetection)> {
    let params = params_or_default(params);
    let gains = gains_or_default(gains);
    let ground = &ground_motion.get().inner;
    let fault = fault.map(|f| &f.get().inner);
    if fault.is_some_and(|f| f.is_voltage_fault()) {
        return Err(parameter_error(
            py,
            "`fault`: a coil or stuck-voltage fault needs a `damper`; simulate_detect runs \
             a passive isolator only (use simulate and detect with a damper)"
                .into(),
        ));
    }
    let settings = options.settings(py)?;
    let (sim, det) = py
        .detach(|| {
            simulate_detect_with(ground, &params, fault, dt, duration, |step| {
                Monitor::new(&params, &gains, step, lag, &settings)
            })
        })
        .or_raise(py)?;
    Ok((
        PySimulation::new(py, sim, &params),
        PyDetection::new(py, det)?,
    ))
}
}
