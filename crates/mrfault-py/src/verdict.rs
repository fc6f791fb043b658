//! `mf.Verdict` members and `Alarm` events on the Python side.

use mrfault_core::sensors::redundant::SensorAlarm;
use mrfault_core::{AlarmEvent, Verdict};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyDict;

use crate::errors::parameter_error;

/// The Python module that defines the `Verdict` enum.
const VERDICT_MODULE: &str = "mrfault._verdict";

/// The eight members of `mf.Verdict`, in code order `-1` to `6`, looked up once: a DAQ
/// loop gets its verdict without an enum lookup per sample.
static MEMBERS: PyOnceLock<[Py<PyAny>; 8]> = PyOnceLock::new();

/// The `mf.Verdict` member of a core verdict.
pub(crate) fn verdict_object(py: Python<'_>, verdict: Verdict) -> PyResult<Py<PyAny>> {
    let members = MEMBERS.get_or_try_init(py, || -> PyResult<[Py<PyAny>; 8]> {
        let class = py.import(VERDICT_MODULE)?.getattr("Verdict")?;
        let member = |code: i8| class.call1((code,)).map(Bound::unbind);
        Ok([
            member(-1)?,
            member(0)?,
            member(1)?,
            member(2)?,
            member(3)?,
            member(4)?,
            member(5)?,
            member(6)?,
        ])
    })?;
    Ok(members[(verdict.code() + 1) as usize].clone_ref(py))
}

/// One alarm: a fault of one kind from its onset to its clearing.
///
/// Attributes
/// ----------
/// kind : Verdict
///     ``Verdict.STIFFNESS``, ``Verdict.DAMPING``, ``Verdict.COIL``,
///     ``Verdict.STUCK_VOLTAGE``, or ``Verdict.FAULT`` (a change whose kind the
///     ``stage="glr"`` decision has not named yet).
/// start : float
///     The fault's onset [s] as the decision stage estimates it: the first sample with
///     this verdict less the time its evidence took to accumulate, so earlier than
///     ``raised``, sometimes by seconds.
/// raised : float
///     Time [s] of the first sample with this verdict: when the alarm was raised. Score
///     an alarm against a known onset by this, not by ``start``.
/// end : float or None
///     Time [s] of the first sample without it; None while the alarm is open.
/// delta_a : float
///     Estimated fault size ``dA`` of this kind at the event's last alarm sample; for a
///     ``SENSOR`` alarm the named sensor's relative gain change (0.02: reads 2 % high).
/// ci : tuple of float
///     ``delta_a -+ 1.96`` standard errors of the least-squares estimate (computed as if
///     the residual's misfit were white, so narrower than the truth).
/// sensor : str or None
///     The channel a ``SENSOR`` alarm names (``"phi"``: the load cell, ``"a_base"``: the
///     base accelerometer, or with floors the acceleration path); None for the
///     isolator's alarms.
///
/// Alarms pickle, and compare equal when every field is (a NaN size equals a NaN size:
/// two copies of one event are equal). ``Alarm(kind, start, raised, end, delta_a, ci,
/// sensor=None)`` builds one from its fields (for a restored list, or a test).
#[pyclass(module = "mrfault._core", name = "Alarm", frozen)]
pub struct PyAlarm {
    event: AlarmEvent,
    kind: Py<PyAny>,
    sensor: Option<&'static str>,
}

impl PyAlarm {
    pub(crate) fn new(py: Python<'_>, e: &AlarmEvent) -> PyResult<Self> {
        Ok(Self {
            event: *e,
            kind: verdict_object(py, e.kind)?,
            sensor: None,
        })
    }

    /// The Python object of a sensor alarm.
    pub(crate) fn of_sensor(py: Python<'_>, a: &SensorAlarm) -> PyResult<Self> {
        Ok(Self {
            sensor: Some(a.channel.name()),
            ..Self::new(py, &a.event)?
        })
    }

    /// When it was raised (for merging lists in time order).
    pub(crate) fn raised_at(&self) -> f64 {
        self.event.raised
    }
}

/// Python objects of a list of events.
pub(crate) fn alarm_list<'a>(
    py: Python<'_>,
    events: impl IntoIterator<Item = &'a AlarmEvent>,
) -> PyResult<Vec<PyAlarm>> {
    events.into_iter().map(|e| PyAlarm::new(py, e)).collect()
}

/// An alarm's constructor arguments: kind code, start, raised, end, size, interval, sensor.
type AlarmFields = (
    i8,
    f64,
    f64,
    Option<f64>,
    f64,
    (f64, f64),
    Option<&'static str>,
);

/// The channels a sensor alarm can name.
const SENSOR_NAMES: [&str; 2] = ["phi", "a_base"];

/// Equal, or both NaN: the same event's undetermined size.
fn same(a: f64, b: f64) -> bool {
    a == b || (a.is_nan() && b.is_nan())
}

#[pymethods]
impl PyAlarm {
    #[new]
    #[pyo3(signature = (kind, start, raised, end, delta_a, ci, sensor=None))]
    #[allow(clippy::too_many_arguments)] // the event's fields
    fn py_new(
        py: Python<'_>,
        kind: i8,
        start: f64,
        raised: f64,
        end: Option<f64>,
        delta_a: f64,
        ci: (f64, f64),
        sensor: Option<String>,
    ) -> PyResult<Self> {
        let Some(kind) = Verdict::from_code(kind).filter(|k| k.is_alarm()) else {
            return Err(parameter_error(
                py,
                format!("`kind` = {kind}: must be a Verdict naming a fault (1 to 6)"),
            ));
        };
        let sensor = match (kind, sensor.as_deref()) {
            (Verdict::Sensor, Some(name)) => match SENSOR_NAMES.iter().find(|n| **n == name) {
                Some(n) => Some(*n),
                None => {
                    return Err(parameter_error(
                        py,
                        format!("`sensor` = {name:?}: must be one of {SENSOR_NAMES:?}"),
                    ))
                }
            },
            (Verdict::Sensor, None) => {
                return Err(parameter_error(
                    py,
                    "`sensor`: a SENSOR alarm names its channel".into(),
                ))
            }
            (_, Some(name)) => {
                return Err(parameter_error(
                    py,
                    format!("`sensor` = {name:?}: only a SENSOR alarm names a sensor"),
                ))
            }
            (_, None) => None,
        };
        for (name, value) in [("start", start), ("raised", raised)] {
            if !value.is_finite() {
                return Err(parameter_error(
                    py,
                    format!("`{name}` = {value}: must be finite"),
                ));
            }
        }
        if let Some(e) = end.filter(|e| !(e.is_finite() && *e >= raised)) {
            return Err(parameter_error(
                py,
                format!("`end` = {e}: must be finite and at least `raised` ({raised})"),
            ));
        }
        Ok(PyAlarm {
            sensor,
            ..PyAlarm::new(
                py,
                &AlarmEvent {
                    kind,
                    start,
                    raised,
                    end,
                    delta_a,
                    ci,
                },
            )?
        })
    }

    /// The channel a ``SENSOR`` alarm names, None for the isolator's alarms.
    #[getter]
    fn sensor(&self) -> Option<&'static str> {
        self.sensor
    }

    /// The fault's kind.
    #[getter]
    fn kind(&self, py: Python<'_>) -> Py<PyAny> {
        self.kind.clone_ref(py)
    }

    /// Onset [s].
    #[getter]
    fn start(&self) -> f64 {
        self.event.start
    }

    /// When the alarm was raised [s].
    #[getter]
    fn raised(&self) -> f64 {
        self.event.raised
    }

    /// When it cleared [s], None while open.
    #[getter]
    fn end(&self) -> Option<f64> {
        self.event.end
    }

    /// Estimated fault size.
    #[getter]
    fn delta_a(&self) -> f64 {
        self.event.delta_a
    }

    /// The size's 95 % interval.
    #[getter]
    fn ci(&self) -> (f64, f64) {
        self.event.ci
    }

    /// The event as a plain dict, the columns of the service's ``events`` table:
    /// ``kind`` (lower-case name, ``"stiffness"``, ...), ``start``, ``raised``, ``end``
    /// (None while open), ``delta_a``, ``ci_low``, ``ci_high``, ``sensor`` (the channel
    /// of a ``SENSOR`` alarm, else None).
    ///
    /// Returns
    /// -------
    /// dict
    ///     The fields by name.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let e = &self.event;
        let d = PyDict::new(py);
        d.set_item("kind", e.kind.name())?;
        d.set_item("start", e.start)?;
        d.set_item("raised", e.raised)?;
        d.set_item("end", e.end)?;
        d.set_item("delta_a", e.delta_a)?;
        d.set_item("ci_low", e.ci.0)?;
        d.set_item("ci_high", e.ci.1)?;
        d.set_item("sensor", self.sensor)?;
        Ok(d)
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        let Ok(other) = other.cast::<PyAlarm>() else {
            return false;
        };
        let (a, b) = (&self.event, &other.get().event);
        self.sensor == other.get().sensor
            && a.kind == b.kind
            && same(a.start, b.start)
            && same(a.raised, b.raised)
            && a.end.is_some() == b.end.is_some()
            && same(a.end.unwrap_or(0.0), b.end.unwrap_or(0.0))
            && same(a.delta_a, b.delta_a)
            && same(a.ci.0, b.ci.0)
            && same(a.ci.1, b.ci.1)
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, AlarmFields)> {
        let e = slf.get().event;
        Ok((
            slf.get_type().into_any(),
            (
                e.kind.code(),
                e.start,
                e.raised,
                e.end,
                e.delta_a,
                e.ci,
                slf.get().sensor,
            ),
        ))
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let kind = self.kind.bind(py).str()?;
        let e = &self.event;
        let end = e.end.map_or("None".to_string(), |e| format!("{e}"));
        let sensor = self
            .sensor
            .map_or(String::new(), |s| format!(", sensor={s:?}"));
        Ok(format!(
            "Alarm(kind={kind}, start={}, raised={}, end={end}, delta_a={:.4}, ci=({:.4}, {:.4}){sensor})",
            e.start, e.raised, e.delta_a, e.ci.0, e.ci.1
        ))
    }
}
