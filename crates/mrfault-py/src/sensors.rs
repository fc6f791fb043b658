//! The sensor front ends for the bindings: channels by keyword to the observer's
//! `x, v, Phi` (offline), and the channel checks the streaming `Monitor` shares.

use mrfault_core::sensors::front_end::{Channel, Channels, SensorSet};
use mrfault_core::sensors::offline::{observer_inputs, ChannelColumns};
use mrfault_core::sensors::sets::SensorFrontEnd;
use mrfault_core::{Error, IsolatorParams};
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::arrays::{samples, to_numpy};
use crate::errors::{real, to_py_err, OrRaise};
use crate::params::{params_or_default, PyIsolatorParams};
use crate::verdict::PyAlarm;
use mrfault_core::sensors::redundant::{held_decisions, redundant_inputs, RedundantFrontEnd};

/// The set named by which channels are given, and whether floors are.
pub(crate) fn set_of(
    py: Python<'_>,
    given: &[(&'static str, bool)],
) -> PyResult<(SensorSet, bool)> {
    SensorSet::from_channels(given.iter().filter(|(_, g)| *g).map(|(n, _)| *n)).or_raise(py)
}

/// A front end of the set `channels` names.
#[allow(clippy::too_many_arguments)] // the front end's construction arguments
pub(crate) fn front_end(
    py: Python<'_>,
    set: SensorSet,
    dt: f64,
    params: &IsolatorParams,
    lag: usize,
    floors: usize,
    masses: Option<&[f64]>,
    lookahead: Option<usize>,
) -> PyResult<SensorFrontEnd> {
    SensorFrontEnd::new(set, dt, params, lag, floors, masses, lookahead).or_raise(py)
}

/// One sample's channels for `front`, refusing a missing channel or one the set does not
/// take (naming it). `values` are `x, v, phi, a_base, a_ground`, as in [`Channel::ALL`];
/// `a_floors` any sequence of floats, read straight into the fixed array of [`Channels`]
/// (no allocation per sample).
pub(crate) fn channels_of(
    py: Python<'_>,
    front: &SensorFrontEnd,
    values: [Option<f64>; 5],
    a_floors: Option<&Bound<'_, PyAny>>,
) -> PyResult<Channels> {
    set_channels_of(py, front.set(), front.floors(), values, a_floors)
}

/// [`channels_of`] for the set `set` with `floors` floors.
pub(crate) fn set_channels_of(
    py: Python<'_>,
    set: SensorSet,
    floors: usize,
    values: [Option<f64>; 5],
    a_floors: Option<&Bound<'_, PyAny>>,
) -> PyResult<Channels> {
    let mut out = [f64::NAN; 5];
    for ((slot, channel), value) in out.iter_mut().zip(Channel::ALL).zip(values) {
        let name = channel.name();
        match (set.takes(channel), value) {
            (true, Some(v)) => *slot = v,
            (true, None) => {
                return Err(input(
                    py,
                    name,
                    format!("is missing: the {} set takes it", set.name()),
                ))
            }
            (false, Some(_)) => {
                return Err(input(
                    py,
                    name,
                    format!("is not a channel of this monitor's {} set", set.name()),
                ))
            }
            (false, None) => {}
        }
    }
    let mut ch = Channels {
        x: out[0],
        v: out[1],
        phi: out[2],
        a_base: out[3],
        a_ground: out[4],
        ..Channels::default()
    };
    match (floors, a_floors) {
        (0, None) => {}
        (0, Some(_)) => return Err(input(py, "a_floors", "this monitor has no floors".into())),
        (_, None) => {
            return Err(input(
                py,
                "a_floors",
                format!("is missing: {floors} floors"),
            ))
        }
        (n, Some(f)) => {
            let given = f.len()?;
            if given != n {
                return Err(input(
                    py,
                    "a_floors",
                    format!("has {given} values, this monitor has {n} floors"),
                ));
            }
            for (slot, value) in ch.a_floors[..n].iter_mut().zip(f.try_iter()?) {
                *slot = real(&value?, "a_floors")?;
            }
        }
    }
    Ok(ch)
}

fn input(py: Python<'_>, name: &'static str, problem: String) -> PyErr {
    to_py_err(py, Error::Input { name, problem })
}

/// `(x, v, phi, set name)`.
type ObserverInputs = (
    Py<PyArray1<f64>>,
    Py<PyArray1<f64>>,
    Py<PyArray1<f64>>,
    &'static str,
);

/// The observer's inputs ``(x, v, phi)`` from the channels given by keyword (internal:
/// :func:`mrfault.detect` calls it for any set but the paper's).
#[pyfunction]
#[pyo3(signature = (n, *, dt, params=None, lag=20, x=None, v=None, phi=None, a_base=None, a_ground=None, a_floors=None, floors=0, masses=None, lookahead=None, offline=true))]
#[allow(clippy::too_many_arguments)]
pub fn _observer_inputs(
    py: Python<'_>,
    n: usize,
    dt: f64,
    params: Option<&Bound<'_, PyIsolatorParams>>,
    lag: usize,
    x: Option<&Bound<'_, PyAny>>,
    v: Option<&Bound<'_, PyAny>>,
    phi: Option<&Bound<'_, PyAny>>,
    a_base: Option<&Bound<'_, PyAny>>,
    a_ground: Option<&Bound<'_, PyAny>>,
    a_floors: Option<&Bound<'_, PyAny>>,
    floors: usize,
    masses: Option<&Bound<'_, PyAny>>,
    lookahead: Option<usize>,
    offline: bool,
) -> PyResult<ObserverInputs> {
    let params = params_or_default(params);
    let column = |c: Option<&Bound<'_, PyAny>>, name| c.map(|c| samples(c, name)).transpose();
    let (x, v, phi) = (column(x, "x")?, column(v, "v")?, column(phi, "phi")?);
    let (a_base, a_ground) = (column(a_base, "a_base")?, column(a_ground, "a_ground")?);
    let a_floors = column(a_floors, "a_floors")?;
    let masses = column(masses, "masses")?;
    let (set, _) = set_of(
        py,
        &[
            ("x", x.is_some()),
            ("v", v.is_some()),
            ("phi", phi.is_some()),
            ("a_base", a_base.is_some()),
            ("a_ground", a_ground.is_some()),
            ("a_floors", a_floors.is_some()),
        ],
    )?;
    let mut front = front_end(
        py,
        set,
        dt,
        &params,
        lag,
        floors,
        masses.as_deref(),
        lookahead,
    )?;
    let columns = ChannelColumns {
        x: x.as_deref(),
        v: v.as_deref(),
        phi: phi.as_deref(),
        a_base: a_base.as_deref(),
        a_ground: a_ground.as_deref(),
        a_floors: a_floors.as_deref(),
    };
    let [x, v, phi] = py
        .detach(|| observer_inputs(&mut front, &columns, n, dt, offline))
        .or_raise(py)?;
    Ok((
        to_numpy(py, x),
        to_numpy(py, v),
        to_numpy(py, phi),
        set.name(),
    ))
}

/// A sensor set's own decision defaults ``(threshold, min_velocity)`` (internal:
/// :func:`mrfault.detect`; ``Monitor`` reads the same rule), each None where the
/// decision stage keeps its own; `offline` for a whole record, else streaming.
#[pyfunction]
#[pyo3(signature = (set, *, offline))]
pub fn _decision_defaults(
    py: Python<'_>,
    set: &str,
    offline: bool,
) -> PyResult<(Option<f64>, Option<f64>)> {
    let d = SensorSet::from_name(set)
        .or_raise(py)?
        .decision_defaults(offline);
    Ok((d.threshold, d.min_velocity))
}

/// `(x, v, phi, sensor_open, alarms)` of the redundant set.
type RedundantColumns = (
    Py<PyArray1<f64>>,
    Py<PyArray1<f64>>,
    Py<PyArray1<f64>>,
    Py<PyArray1<bool>>,
    Py<PyArray1<bool>>,
    Vec<PyAlarm>,
);

/// The redundant set's detector inputs over a record (internal: :func:`mrfault.detect`
/// given ``x, phi, a_base, a_ground``): ``x``, ``v`` (the least-squares slope of ``x``),
/// the trusted path's ``phi``, whether a sensor alarm was open at each sample, where the
/// decision stage of lag `lag` holds (the force paths in dispute when the sample is
/// decided), and the sensor alarms.
#[pyfunction]
#[pyo3(signature = (n, *, dt, params=None, lag=20, x, phi, a_base, a_ground, a_floors=None, floors=0, masses=None, false_alarm_interval=3.15e7))]
#[allow(clippy::too_many_arguments)]
pub fn _redundant_inputs(
    py: Python<'_>,
    n: usize,
    dt: f64,
    params: Option<&Bound<'_, PyIsolatorParams>>,
    lag: usize,
    x: &Bound<'_, PyAny>,
    phi: &Bound<'_, PyAny>,
    a_base: &Bound<'_, PyAny>,
    a_ground: &Bound<'_, PyAny>,
    a_floors: Option<&Bound<'_, PyAny>>,
    floors: usize,
    masses: Option<&Bound<'_, PyAny>>,
    false_alarm_interval: f64,
) -> PyResult<RedundantColumns> {
    let params = params_or_default(params);
    let (x, phi) = (samples(x, "x")?, samples(phi, "phi")?);
    let (a_base, a_ground) = (samples(a_base, "a_base")?, samples(a_ground, "a_ground")?);
    let a_floors = a_floors.map(|c| samples(c, "a_floors")).transpose()?;
    let masses = masses.map(|c| samples(c, "masses")).transpose()?;
    if masses.is_some() != (floors > 0) || masses.as_ref().is_some_and(|m| m.len() != floors + 1) {
        return Err(input(
            py,
            "masses",
            format!(
                "{} for {floors} floor(s): floor accelerations need masses = [base slab, \
                 storey 1, ...], one more than the floors",
                masses
                    .as_ref()
                    .map_or("none given".to_string(), |m| format!("{} given", m.len()))
            ),
        ));
    }
    let mut front =
        RedundantFrontEnd::new(dt, &params, lag, masses.as_deref(), false_alarm_interval)
            .or_raise(py)?;
    let columns = ChannelColumns {
        x: Some(&x),
        phi: Some(&phi),
        a_base: Some(&a_base),
        a_ground: Some(&a_ground),
        a_floors: a_floors.as_deref(),
        ..ChannelColumns::default()
    };
    let out = py
        .detach(|| redundant_inputs(&mut front, &columns, n))
        .or_raise(py)?;
    let alarms = out
        .alarms
        .iter()
        .map(|a| PyAlarm::of_sensor(py, a))
        .collect::<PyResult<Vec<_>>>()?;
    let [x, v, phi] = out.observer;
    Ok((
        to_numpy(py, x),
        to_numpy(py, v),
        to_numpy(py, phi),
        PyArray1::from_vec(py, out.sensor_open).unbind(),
        PyArray1::from_vec(py, held_decisions(&out.disputed, lag)).unbind(),
        alarms,
    ))
}
