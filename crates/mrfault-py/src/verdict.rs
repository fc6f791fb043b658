//! `mf.Verdict` members and `Alarm` events on the Python side.

use mrfault_core::{AlarmEvent, Verdict};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;

/// The Python module that defines the `Verdict` enum.
const VERDICT_MODULE: &str = "mrfault._verdict";

/// The seven members of `mf.Verdict`, in code order `-1` to `5`, looked up once: a DAQ
/// loop gets its verdict without an enum lookup per sample.
static MEMBERS: PyOnceLock<[Py<PyAny>; 7]> = PyOnceLock::new();

/// The `mf.Verdict` member of a core verdict.
pub(crate) fn verdict_object(py: Python<'_>, verdict: Verdict) -> PyResult<Py<PyAny>> {
    let members = MEMBERS.get_or_try_init(py, || -> PyResult<[Py<PyAny>; 7]> {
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
///     Estimated fault size ``dA`` of this kind at the event's last alarm sample.
/// ci : tuple of float
///     ``delta_a -+ 1.96`` standard errors of the least-squares estimate (computed as if
///     the residual's misfit were white, so narrower than the truth).
#[pyclass(module = "mrfault._core", name = "Alarm", frozen)]
pub struct PyAlarm {
    #[pyo3(get)]
    kind: Py<PyAny>,
    #[pyo3(get)]
    start: f64,
    #[pyo3(get)]
    raised: f64,
    #[pyo3(get)]
    end: Option<f64>,
    #[pyo3(get)]
    delta_a: f64,
    #[pyo3(get)]
    ci: (f64, f64),
}

impl PyAlarm {
    pub(crate) fn new(py: Python<'_>, e: &AlarmEvent) -> PyResult<Self> {
        Ok(Self {
            kind: verdict_object(py, e.kind)?,
            start: e.start,
            raised: e.raised,
            end: e.end,
            delta_a: e.delta_a,
            ci: e.ci,
        })
    }
}

/// Python objects of a list of events.
pub(crate) fn alarm_list(py: Python<'_>, events: &[AlarmEvent]) -> PyResult<Vec<PyAlarm>> {
    events.iter().map(|e| PyAlarm::new(py, e)).collect()
}

#[pymethods]
impl PyAlarm {
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let kind = self.kind.bind(py).str()?;
        let end = self.end.map_or("None".to_string(), |e| format!("{e}"));
        Ok(format!(
            "Alarm(kind={kind}, start={}, raised={}, end={end}, delta_a={:.4}, ci=({:.4}, {:.4}))",
            self.start, self.raised, self.delta_a, self.ci.0, self.ci.1
        ))
    }
}
