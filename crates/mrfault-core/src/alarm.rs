//! Alarm events: the runs of samples whose verdict names a fault, with their kind, onset,
//! clearing time and estimated size. The rule is the decision stage's verdict as it is
//! (no debounce of its own); an event of one kind ends where the verdict stops naming it.

use serde::{Deserialize, Serialize};

use crate::stages::Decision;
use crate::verdict::Verdict;

/// Two-sided 95 % quantile of the normal distribution, for the size's interval.
const Z_95: f64 = 1.959_963_984_540_054;

/// One alarm: a fault of one kind, from its onset to its clearing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AlarmEvent {
    /// The fault's kind ([`Verdict::Stiffness`] or [`Verdict::Damping`]).
    pub kind: Verdict,
    /// Time [s] of the first sample with this verdict.
    pub start: f64,
    /// Time [s] of the first sample without it; `None` while the alarm is open.
    pub end: Option<f64>,
    /// The estimated size `dA` of this kind at the event's last alarm sample.
    pub delta_a: f64,
    /// `delta_a -+ 1.96` standard errors (the estimator's, white-misfit assumption).
    pub ci: (f64, f64),
}

/// What one sample did to the alarm state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AlarmChange {
    /// The event that ended at this sample, if one did.
    pub closed: Option<AlarmEvent>,
    /// Whether an event started at this sample (then [`AlarmTracker::open`] is it).
    pub opened: bool,
}

/// Turns decisions into [`AlarmEvent`]s, sample by sample, without allocating.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct AlarmTracker {
    open: Option<AlarmEvent>,
}

impl AlarmTracker {
    /// The open event, if any.
    pub fn open(&self) -> Option<&AlarmEvent> {
        self.open.as_ref()
    }

    /// Forgets the open event.
    pub fn reset(&mut self) {
        self.open = None;
    }

    /// Takes in the decision at time `time` [s].
    #[inline]
    pub fn update(&mut self, time: f64, decision: &Decision) -> AlarmChange {
        let kind = decision.verdict;
        let mut change = AlarmChange::default();
        if let Some(event) = &self.open {
            if event.kind == kind {
                self.open = Some(Self::sized(*event, decision));
                return change;
            }
            change.closed = Some(AlarmEvent {
                end: Some(time),
                ..*event
            });
            self.open = None;
        }
        if kind.is_fault() {
            let event = AlarmEvent {
                kind,
                start: time,
                end: None,
                delta_a: f64::NAN,
                ci: (f64::NAN, f64::NAN),
            };
            self.open = Some(Self::sized(event, decision));
            change.opened = true;
        }
        change
    }

    /// The event with the size of its kind from `decision`.
    fn sized(event: AlarmEvent, decision: &Decision) -> AlarmEvent {
        let (delta_a, stderr) = match event.kind {
            Verdict::Damping => (decision.damping, decision.stderr[1]),
            _ => (decision.stiffness, decision.stderr[0]),
        };
        AlarmEvent {
            delta_a,
            ci: (delta_a - Z_95 * stderr, delta_a + Z_95 * stderr),
            ..event
        }
    }
}

/// Adds `event` to a list of events in time order: it replaces the last one if it is the
/// same event (same kind and onset) seen again later, and is appended otherwise.
pub fn record_event(events: &mut Vec<AlarmEvent>, event: AlarmEvent) {
    match events.last_mut() {
        Some(last) if last.kind == event.kind && last.start == event.start => *last = event,
        _ => events.push(event),
    }
}
