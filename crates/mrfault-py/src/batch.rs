//! `simulate_many` and `detect_many`: many scenarios at once, in parallel on every core.
//!
//! Every input is converted while attached to the interpreter: the frozen `GroundMotion`,
//! `Fault`, `IsolatorParams` and `DetectorGains` are borrowed (their Rust data cannot
//! change), arrays are copied out of NumPy as in [`crate::arrays`]. The core's batch
//! functions then run detached (`py.detach`), on rayon's global pool or on a pool of
//! `threads` threads, and their vectors become NumPy arrays without a copy.

use mrfault_core::{
    detect_many as core_detect_many, simulate_many as core_simulate_many, DetectionCase,
    DetectorGains, Error, IsolatorParams, SimulationCase,
};
use pyo3::exceptions::{PyOverflowError, PyRuntimeError};
use pyo3::prelude::*;
use pyo3::types::{PyAny, PyDict};

use crate::arrays::samples;
use crate::detect::PyDetection;
use crate::errors::{real_arg, to_py_err, type_error, type_name, with_prefix};
use crate::fault::PyFault;
use crate::ground_motion::PyGroundMotion;
use crate::params::{PyDetectorGains, PyIsolatorParams};
use crate::simulate::PySimulation;

/// Most threads `threads=` may ask for: far beyond any core count, but a typo such as
/// `threads=10**6` is refused instead of spawning a million threads.
const MAX_THREADS: usize = 1024;

real_arg!(dt_arg, "dt");
real_arg!(duration_arg, "duration", optional);

/// Run many plant simulations, paper eqs (1)-(8), in parallel; one :func:`simulate` each.
///
/// ::
///
///     (1)  m x'' + c x' + Phi = f(t),         f = -m a_g(t)
///     (2)  Phi = alpha0 kappa x + (1 - alpha0) D kappa w
///     (3)  w'  = (A v - beta0 |v| |w|^(n-1) w - lam v |w|^n) / D + Delta(t)
///     (7)  Delta = dA(t) v / D                (stiffness fault)
///     (8)  Delta = dA(t) v' / D               (damping fault)
///
/// Scenario ``i`` is ``simulate(ground_motions[i], params=params[i], fault=faults[i],
/// dt=dt, duration=duration)`` and its result is bit-identical to that call's, whatever the
/// number of threads. The scenarios run on all cores with the GIL released.
///
/// Parameters
/// ----------
/// ground_motions : sequence of GroundMotion
///     One record per scenario (the same object may repeat).
/// params : IsolatorParams or sequence of IsolatorParams, optional
///     One plant for every scenario, or one per scenario; the paper's values if omitted.
/// faults : Fault or sequence of (Fault or None), optional
///     One fault for every scenario, or one per scenario (None: healthy); no fault if
///     omitted.
/// dt : float, default 1e-3
///     Integration step [s], > 0, of every scenario.
/// duration : float, optional
///     Simulated time [s], >= 0, of every scenario; each record's duration if omitted.
/// threads : int, optional
///     Threads to run on, in [1, 1024]; rayon's global pool (all cores, or
///     ``RAYON_NUM_THREADS``) if omitted.
///
/// Returns
/// -------
/// list of Simulation
///     ``result[i]`` is scenario ``i``'s. Its arrays are the core's buffers, handed to
///     NumPy without a copy.
///
/// Raises
/// ------
/// InputError
///     If `params` or `faults` is a sequence whose length differs from that of
///     `ground_motions`.
/// ParameterError
///     If `threads` is out of range, or for a scenario, as :func:`simulate`.
/// SimulationDiverged
///     For a scenario, as :func:`simulate` (``.time`` is kept).
/// TypeError
///     If an argument or an entry of a sequence is not of the type above.
///
/// Notes
/// -----
/// All scenarios run to the end; if some fail, the exception of the first failing one (by
/// index) is raised with ``"scenario <i>: "`` prepended to its message, keeping its class
/// and attributes, and with ``.scenario = i``. All results are held in memory at once:
/// for many long records, call this on chunks of scenarios.
///
/// See Also
/// --------
/// simulate : one scenario.
/// detect_many : the detector over many simulations.
///
/// Examples
/// --------
/// >>> import numpy as np, mrfault as mf
/// >>> gm = mf.GroundMotion(np.sin(np.linspace(0.0, 20.0, 501)), dt=0.01)
/// >>> faults = [None, mf.Fault.stiffness(delta_a=-0.2, start=1.0, end=3.0)]
/// >>> sims = mf.simulate_many([gm, gm], faults=faults)
/// >>> [len(s) for s in sims]
/// [5001, 5001]
/// >>> bool(np.array_equal(sims[1].x, mf.simulate(gm, fault=faults[1]).x))
/// True
#[pyfunction]
#[pyo3(signature = (
    ground_motions, *, params=None, faults=None, dt=1e-3, duration=None, threads=None
))]
pub fn simulate_many<'py>(
    py: Python<'py>,
    ground_motions: &Bound<'py, PyAny>,
    params: Option<&Bound<'py, PyAny>>,
    faults: Option<&Bound<'py, PyAny>>,
    #[pyo3(from_py_with = dt_arg)] dt: f64,
    #[pyo3(from_py_with = duration_arg)] duration: Option<f64>,
    threads: Option<&Bound<'py, PyAny>>,
) -> PyResult<Vec<PySimulation>> {
    let threads = thread_count(threads)?;
    if ground_motions.cast::<PyGroundMotion>().is_ok() {
        return Err(type_error(
            "ground_motions",
            "a sequence of GroundMotion",
            "one GroundMotion (use simulate, or pass [ground_motion])",
        ));
    }
    let grounds = items(
        ground_motions,
        "ground_motions",
        "a sequence of GroundMotion",
    )?
    .into_iter()
    .enumerate()
    .map(|(i, item)| {
        item.cast_into::<PyGroundMotion>().map_err(|e| {
            let got = type_name(&e.into_inner());
            type_error(&format!("ground_motions[{i}]"), "a GroundMotion", &got)
        })
    })
    .collect::<PyResult<Vec<_>>>()?;
    let n = grounds.len();
    let all_params = params_per_scenario(params, n)?;
    let all_faults = per_scenario(
        faults,
        "faults",
        n,
        "Fault or None",
        || None,
        |obj| {
            if obj.is_none() {
                Some(None)
            } else {
                obj.cast::<PyFault>().ok().map(|f| Some(f.clone()))
            }
        },
    )?;
    // Borrowed from the frozen objects, which `grounds` and `all_faults` keep alive.
    let cases: Vec<SimulationCase<'_>> = grounds
        .iter()
        .enumerate()
        .map(|(i, ground)| SimulationCase {
            ground: &ground.get().inner,
            params: all_params.get(i),
            fault: all_faults.get(i).as_ref().map(|f| &f.get().inner),
            dt,
            duration,
        })
        .collect();
    let results = run(py, threads, || core_simulate_many(&cases))?;
    drop(cases);
    first_error(py, &results)?;
    Ok(results
        .into_iter()
        .flatten()
        .enumerate()
        .map(|(i, sim)| PySimulation::new(py, sim, all_params.get(i)))
        .collect())
}

/// Run the paper's fault detector offline over many records in parallel; one
/// :func:`detect` each.
///
/// ::
///
///     (9)      y_hat' = k1 (v - y_hat) + (f_hat - Phi - c v) / m
///     (10)     z'     = -k2 z - y_hat + (k2 c - k2^2 m) v - k2 x + k2 Phi
///     (11)     f_hat  = z + x + k2 m v
///     (13-15)  the healthy model driven by f_hat
///     (16)     r = K (w_hat' - w_h')
///
/// Scenario ``i`` is ``detect(t, x, v, phi, params=params[i], gains=gains[i])`` on the
/// ``i``-th item, and its result is bit-identical to that call's, whatever the number of
/// threads. The scenarios run on all cores with the GIL released.
///
/// Parameters
/// ----------
/// simulations_or_tuples : sequence of (Simulation or tuple of array_like)
///     Per scenario either a :class:`Simulation` (its ``t, x, v, phi`` are used) or a
///     tuple ``(t, x, v, phi)`` of 1-D arrays as :func:`detect` takes them.
/// params : IsolatorParams or sequence of IsolatorParams, optional
///     One model for every scenario, or one per scenario; the paper's values if omitted.
/// gains : DetectorGains or sequence of DetectorGains, optional
///     One set of gains for every scenario, or one per scenario; the paper's if omitted.
/// threads : int, optional
///     Threads to run on, in [1, 1024]; rayon's global pool (all cores, or
///     ``RAYON_NUM_THREADS``) if omitted.
///
/// Returns
/// -------
/// list of Detection
///     ``result[i]`` is scenario ``i``'s. Its arrays are the core's buffers, handed to
///     NumPy without a copy.
///
/// Raises
/// ------
/// InputError
///     If `params` or `gains` is a sequence whose length differs from that of
///     `simulations_or_tuples`, or for a scenario, as :func:`detect`.
/// ParameterError
///     If `threads` is out of range, or for a scenario, as :func:`detect`.
/// SimulationDiverged
///     For a scenario, as :func:`detect` (``.time`` is kept).
/// TypeError
///     If an argument or an entry of a sequence is not of the type above.
///
/// Notes
/// -----
/// The measurements are copied out of NumPy while the GIL is held (as :func:`detect`
/// does), so that no Python thread can change them while the core reads them. If some
/// scenarios fail, the exception of the first failing one (by index) is raised with
/// ``"scenario <i>: "`` prepended to its message, keeping its class and attributes, and
/// with ``.scenario = i``.
///
/// See Also
/// --------
/// detect : one scenario.
/// simulate_many : the plant for many scenarios.
///
/// Examples
/// --------
/// >>> import numpy as np, mrfault as mf
/// >>> gm = mf.GroundMotion(np.sin(np.linspace(0.0, 20.0, 501)), dt=0.01)
/// >>> sims = mf.simulate_many([gm, gm], faults=[None, mf.Fault.damping(0.2, 1.0, 3.0)])
/// >>> dets = mf.detect_many(sims)
/// >>> s = sims[1]
/// >>> bool(np.array_equal(dets[1].residual, mf.detect(s.t, s.x, s.v, s.phi).residual))
/// True
#[pyfunction]
#[pyo3(signature = (simulations_or_tuples, *, params=None, gains=None, threads=None))]
pub fn detect_many<'py>(
    py: Python<'py>,
    simulations_or_tuples: &Bound<'py, PyAny>,
    params: Option<&Bound<'py, PyAny>>,
    gains: Option<&Bound<'py, PyAny>>,
    threads: Option<&Bound<'py, PyAny>>,
) -> PyResult<Vec<PyDetection>> {
    const NAME: &str = "simulations_or_tuples";
    const EXPECTED: &str = "a Simulation or a (t, x, v, phi) tuple of arrays";
    let threads = thread_count(threads)?;
    if simulations_or_tuples.cast::<PySimulation>().is_ok() {
        return Err(type_error(
            NAME,
            "a sequence of Simulation or of (t, x, v, phi) tuples",
            "one Simulation (use detect, or pass [simulation])",
        ));
    }
    let measured = items(simulations_or_tuples, NAME, "a sequence")?
        .iter()
        .enumerate()
        .map(|(i, item)| measurements(item, i, EXPECTED))
        .collect::<PyResult<Vec<_>>>()?;
    let n = measured.len();
    let all_params = params_per_scenario(params, n)?;
    let all_gains = per_scenario(
        gains,
        "gains",
        n,
        "DetectorGains",
        DetectorGains::default,
        |obj| obj.cast::<PyDetectorGains>().ok().map(|g| g.get().inner),
    )?;
    let cases: Vec<DetectionCase<'_>> = measured
        .iter()
        .enumerate()
        .map(|(i, [t, x, v, phi])| DetectionCase {
            t,
            x,
            v,
            phi,
            params: all_params.get(i),
            gains: all_gains.get(i),
        })
        .collect();
    let results = run(py, threads, || core_detect_many(&cases))?;
    drop(cases);
    drop(measured); // the copies of the inputs, before the outputs become Python objects
    first_error(py, &results)?;
    results
        .into_iter()
        .flatten()
        .map(|detection| PyDetection::new(py, detection))
        .collect()
}

/// One value for every scenario, or one per scenario.
enum PerScenario<T> {
    All(T),
    Each(Vec<T>),
}

impl<T> PerScenario<T> {
    /// The value of scenario `i`.
    fn get(&self, i: usize) -> &T {
        match self {
            Self::All(value) => value,
            Self::Each(values) => &values[i],
        }
    }
}

/// `params=` of either batch call: one `IsolatorParams` for all `n` scenarios or one each.
fn params_per_scenario(
    params: Option<&Bound<'_, PyAny>>,
    n: usize,
) -> PyResult<PerScenario<IsolatorParams>> {
    per_scenario(
        params,
        "params",
        n,
        "IsolatorParams",
        IsolatorParams::default,
        |obj| obj.cast::<PyIsolatorParams>().ok().map(|p| p.get().inner),
    )
}

/// An argument given as one value for all `n` scenarios or as a sequence of `n`: `arg`
/// omitted is `default()` for all; `one` recognises a single value (`what` names it).
fn per_scenario<'py, T>(
    arg: Option<&Bound<'py, PyAny>>,
    name: &'static str,
    n: usize,
    what: &str,
    default: impl FnOnce() -> T,
    one: impl Fn(&Bound<'py, PyAny>) -> Option<T>,
) -> PyResult<PerScenario<T>> {
    let Some(arg) = arg else {
        return Ok(PerScenario::All(default()));
    };
    if let Some(value) = one(arg) {
        return Ok(PerScenario::All(value));
    }
    let entries = items(arg, name, &format!("one {what} or a sequence of them"))?;
    if entries.len() != n {
        return Err(to_py_err(
            arg.py(),
            Error::Input {
                name,
                problem: format!(
                    "has length {} for {n} scenarios: pass one {what} for all scenarios \
                     or a sequence of {n}, one per scenario",
                    entries.len()
                ),
            },
        ));
    }
    entries
        .iter()
        .enumerate()
        .map(|(i, entry)| {
            one(entry).ok_or_else(|| {
                let expected = format!("of type {what}");
                type_error(&format!("{name}[{i}]"), &expected, &type_name(entry))
            })
        })
        .collect::<PyResult<Vec<_>>>()
        .map(PerScenario::Each)
}

/// The items of the iterable `obj`, the argument called `name`.
fn items<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
    expected: &str,
) -> PyResult<Vec<Bound<'py, PyAny>>> {
    let iter = obj
        .try_iter()
        .map_err(|_| type_error(name, expected, &type_name(obj)))?;
    iter.collect()
}

/// The copied `t, x, v, phi` of item `i` of `detect_many`'s sequence.
fn measurements(item: &Bound<'_, PyAny>, i: usize, expected: &str) -> PyResult<[Vec<f64>; 4]> {
    let py = item.py();
    let tag = |err| in_scenario(py, i, err);
    if let Ok(sim) = item.cast::<PySimulation>() {
        let [t, x, v, phi] = sim.get().measurements();
        return Ok([
            samples(t.bind(py), "t").map_err(tag)?,
            samples(x.bind(py), "x").map_err(tag)?,
            samples(v.bind(py), "v").map_err(tag)?,
            samples(phi.bind(py), "phi").map_err(tag)?,
        ]);
    }
    let name = format!("simulations_or_tuples[{i}]");
    let wrong = || type_error(&name, expected, &type_name(item));
    if item.cast::<pyo3::types::PyString>().is_ok() {
        return Err(wrong());
    }
    let signals = items(item, &name, expected)?;
    let [t, x, v, phi] = signals.as_slice() else {
        return Err(type_error(
            &name,
            expected,
            &format!("{} of {} items", type_name(item), signals.len()),
        ));
    };
    Ok([
        samples(t, "t").map_err(tag)?,
        samples(x, "x").map_err(tag)?,
        samples(v, "v").map_err(tag)?,
        samples(phi, "phi").map_err(tag)?,
    ])
}

/// `threads=`: None for rayon's global pool, else an integer in `[1, MAX_THREADS]` (one
/// too large for an `i64` is out of range like any other, not an `OverflowError`).
fn thread_count(threads: Option<&Bound<'_, PyAny>>) -> PyResult<Option<usize>> {
    let Some(threads) = threads else {
        return Ok(None);
    };
    let py = threads.py();
    let n = match threads.extract::<i64>() {
        Ok(n) => n,
        Err(e) if e.is_instance_of::<PyOverflowError>(py) => i64::MAX,
        Err(e) => return Err(e),
    };
    match usize::try_from(n) {
        Ok(n) if (1..=MAX_THREADS).contains(&n) => Ok(Some(n)),
        _ => Err(to_py_err(
            py,
            Error::Parameter {
                name: "threads",
                value: threads.extract::<f64>().unwrap_or(n as f64),
                bound: format!("an integer in [1, {MAX_THREADS}], or None for all cores"),
            },
        )),
    }
}

/// `job` detached from the interpreter, on rayon's global pool or on a new pool of
/// `threads` threads (its `install` makes the core's `par_iter` use it).
fn run<R: Send>(
    py: Python<'_>,
    threads: Option<usize>,
    job: impl FnOnce() -> R + Send,
) -> PyResult<R> {
    py.detach(|| match threads {
        None => Ok(job()),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map(|pool| pool.install(job))
            .map_err(|e| (n, e.to_string())),
    })
    .map_err(|(n, e)| PyRuntimeError::new_err(format!("could not start {n} threads: {e}")))
}

/// The exception of the first failing scenario, if any.
fn first_error<T>(py: Python<'_>, results: &[mrfault_core::Result<T>]) -> PyResult<()> {
    match results
        .iter()
        .enumerate()
        .find_map(|(i, r)| r.as_ref().err().map(|e| (i, e)))
    {
        None => Ok(()),
        Some((i, err)) => {
            let raised = with_prefix(py, err.clone(), &scenario_prefix(i));
            Err(tag_scenario(py, i, raised))
        }
    }
}

/// What the message of scenario `index`'s exception starts with.
fn scenario_prefix(index: usize) -> String {
    format!("scenario {index}: ")
}

/// `err` with its attribute `scenario` set to `index` (left as it is should the exception
/// not take attributes).
fn tag_scenario(py: Python<'_>, index: usize, err: PyErr) -> PyErr {
    let _ = err.value(py).setattr("scenario", index);
    err
}

/// `err` (raised by the bindings while reading scenario `index`'s inputs) with the
/// scenario's prefix on its message, of the same class and with the same attributes and
/// cause, and with `.scenario = index`; `err` itself, tagged, should the class not take a
/// message as its one argument.
fn in_scenario(py: Python<'_>, index: usize, err: PyErr) -> PyErr {
    let original = err.value(py);
    let rebuilt = || -> PyResult<PyErr> {
        let message = format!("{}{original}", scenario_prefix(index));
        let new = err.get_type(py).call1((message,))?;
        if let (Ok(from), Ok(to)) = (
            original.getattr("__dict__")?.cast_into::<PyDict>(),
            new.getattr("__dict__")?.cast_into::<PyDict>(),
        ) {
            to.update(from.as_mapping())?;
        }
        let new = PyErr::from_value(new);
        new.set_cause(py, err.cause(py));
        Ok(new)
    };
    let err = rebuilt().unwrap_or(err);
    tag_scenario(py, index, err)
}
