//! Alarm events: the runs of samples whose verdict names a fault, with their kind, onset,
//! the time the alarm was raised, clearing time and estimated size. The rule is the decision stage's verdict as it is
//! (no debounce of its own); an event ends where the verdict stops naming a fault or names
//! another kind with another onset. A kind revised while the alarm is open (same onset)
//! stays one event, of the latest kind.

use serde::{Deserialize, Serialize};

use crate::decision::verdict::Verdict;
use crate::stages::Decision;

/// Two-sided 95 % quantile of the normal distribution, for the size's interval.
const Z_95: f64 = 1.959_963_984_540_054;

/// One alarm: a fault of one kind, from its onset to its clearing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AlarmEvent {
    /// The fault's kind ([`Verdict::Stiffness`] or [`Verdict::Damping`]).
    pub kind: Verdict,
    /// Onset [s]: the decision stage's estimate of when the fault began, the first sample
    /// with this verdict less its [`Decision::since`] (when its evidence began to
    /// accumulate). Earlier than [`Self::raised`], sometimes by seconds.
    pub start: f64,
    /// Time [s] of the first sample with this verdict: when the alarm was raised, what an
    /// operator sees. Scoring an alarm as early or late against a known onset must use
    /// this, not `start`.
    pub raised: f64,
    /// Time [s] of the first sample without it; `None` while the alarm is open.
    pub end: Option<f64>,
    /// The estimated size `dA` of this kind at the event's last alarm sample: the decision
    /// stage's estimate over the event ([`Decision::event_size`]) where it has one, else
    /// the kind's estimate at that sample.
    pub delta_a: f64,
    /// `delta_a -+ 1.96` standard errors.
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
            // The same alarm with its kind revised (a sequential test names the kind from
            // the evidence since the onset, which grows): one event, of the new kind.
            if kind.is_fault() && same_onset(time - decision.since, event.start) {
                self.open = Some(Self::sized(AlarmEvent { kind, ..*event }, decision));
                return change;
            }
            change.closed = Some(AlarmEvent {
                end: Some(time),
                ..*event
            });
            self.open = None;
        }
        if kind.is_fault() {
            // The decision stage's onset estimate, when it has one (a sequential test's
            // evidence starts accumulating before its alarm).
            let since = if decision.since.is_finite() {
                decision.since.max(0.0)
            } else {
                0.0
            };
            let event = AlarmEvent {
                kind,
                start: time - since,
                raised: time,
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
        let (delta_a, stderr) = if decision.event_size[0].is_finite() {
            (decision.event_size[0], decision.event_size[1])
        } else {
            match event.kind {
                Verdict::Damping => (decision.damping, decision.stderr[1]),
                _ => (decision.stiffness, decision.stderr[0]),
            }
        };
        AlarmEvent {
            delta_a,
            ci: (delta_a - Z_95 * stderr, delta_a + Z_95 * stderr),
            ..event
        }
    }
}

/// Onsets this close [s] are one alarm's: far below any sampling step, far above the
/// rounding of a time accumulated step by step.
const ONSET_TOLERANCE: f64 = 1e-6;

fn same_onset(a: f64, b: f64) -> bool {
    (a - b).abs() <= ONSET_TOLERANCE
}

/// Adds `event` to a list of events in time order: it replaces the last one if it is the
/// same event (same onset: seen again later, or with its kind revised), and is appended
/// otherwise.
pub fn record_event(events: &mut Vec<AlarmEvent>, event: AlarmEvent) {
    if !record_event_in(events.last_mut(), event) {
        events.push(event);
    }
}

/// Replaces `last` by `event` if they are the same event (same onset); returns whether
/// it did, so that the caller appends `event` otherwise.
#[inline]
pub(crate) fn record_event_in(last: Option<&mut AlarmEvent>, event: AlarmEvent) -> bool {
    match last {
        Some(last) if same_onset(last.start, event.start) => {
            *last = event;
            true
        }
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decision(verdict: Verdict, since: f64) -> Decision {
        Decision {
            verdict,
            since,
            stiffness: -0.1,
            stderr: [0.01, 0.01],
            ..Decision::UNDETERMINED
        }
    }

    #[test]
    fn an_event_is_dated_back_but_raised_at_its_first_alarm_sample() {
        // Evidence accumulating for 2.5 s before the first stiffness sample at 12 s: the
        // event starts at 9.5 s and was raised at 12 s, also after its kind is revised.
        let mut tracker = AlarmTracker::default();
        assert!(
            !tracker
                .update(11.999, &decision(Verdict::Healthy, 0.0))
                .opened
        );
        assert!(
            tracker
                .update(12.0, &decision(Verdict::Stiffness, 2.5))
                .opened
        );
        let open = *tracker.open().unwrap();
        assert_eq!((open.start, open.raised), (9.5, 12.0));
        tracker.update(12.001, &decision(Verdict::Damping, 2.501));
        let revised = *tracker.open().unwrap();
        assert_eq!(revised.kind, Verdict::Damping);
        assert_eq!((revised.start, revised.raised), (9.5, 12.0));
        let closed = tracker
            .update(13.0, &decision(Verdict::Healthy, 0.0))
            .closed;
        assert_eq!(closed.map(|e| (e.raised, e.end)), Some((12.0, Some(13.0))));
    }
}
