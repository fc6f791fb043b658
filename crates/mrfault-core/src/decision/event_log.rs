//! The closed alarm events a monitor keeps: the most recent `capacity` of them, in time
//! order, and a count of the older ones it let go, so that a monitor running for years
//! holds bounded memory and still says how many alarms it raised.
//!
//! The ring is allocated once, at construction; recording an event never allocates.

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use crate::decision::alarm::{record_event_in, AlarmEvent};
use crate::error::{Error, Result};

/// Closed events a monitor keeps unless told otherwise (64 kB: years of alarms at a
/// building's rate of a few a year, hours of them in a laboratory).
pub const DEFAULT_EVENT_CAPACITY: usize = 1024;

/// The most events a monitor may be asked to keep (64 MB of them).
pub const MAX_EVENT_CAPACITY: usize = 1 << 20;

/// The most recent closed [`AlarmEvent`]s, bounded.
#[derive(Debug, PartialEq)]
pub struct EventLog {
    events: VecDeque<AlarmEvent>,
    capacity: usize,
    let_go: u64,
}

/// An [`EventLog`] as a checkpoint stores it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EventLogSnapshot {
    /// How many closed events the log keeps.
    pub capacity: u64,
    /// How many older ones it let go.
    pub let_go: u64,
    /// The events kept, oldest first.
    pub events: Vec<AlarmEvent>,
}

impl Default for EventLog {
    fn default() -> Self {
        Self::with_capacity_unchecked(DEFAULT_EVENT_CAPACITY)
    }
}

impl Clone for EventLog {
    // A derived clone would allocate only the events held, and the copy would then
    // allocate while it records: keep the whole ring.
    fn clone(&self) -> Self {
        let mut copy = Self::with_capacity_unchecked(self.capacity);
        copy.events.extend(self.events.iter().copied());
        copy.let_go = self.let_go;
        copy
    }
}

impl EventLog {
    /// A log keeping the most recent `capacity` closed events (`0`: only counts them).
    ///
    /// Errors: `Parameter` naming `max_events` above [`MAX_EVENT_CAPACITY`].
    pub fn new(capacity: usize) -> Result<Self> {
        if capacity > MAX_EVENT_CAPACITY {
            return Err(Error::Parameter {
                name: "max_events",
                value: capacity as f64,
                bound: format!("at most {MAX_EVENT_CAPACITY}"),
            });
        }
        Ok(Self::with_capacity_unchecked(capacity))
    }

    fn with_capacity_unchecked(capacity: usize) -> Self {
        Self {
            events: VecDeque::with_capacity(capacity),
            capacity,
            let_go: 0,
        }
    }

    /// Adds a closed event: it replaces the last one if it is the same event (same
    /// onset), else it is appended, and the oldest is let go when the log is full.
    #[inline]
    pub fn record(&mut self, event: AlarmEvent) {
        if self.capacity == 0 {
            self.let_go += 1;
            return;
        }
        let full = self.events.len() == self.capacity;
        if record_event_in(self.events.back_mut(), event) {
            return;
        }
        if full {
            self.events.pop_front();
            self.let_go += 1;
        }
        self.events.push_back(event);
    }

    /// The events kept, oldest first.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = &AlarmEvent> + '_ {
        self.events.iter()
    }

    /// How many events are kept.
    pub fn len(&self) -> usize {
        self.events.len()
    }

    /// Whether none is kept.
    pub fn is_empty(&self) -> bool {
        self.events.is_empty()
    }

    /// How many closed events the log keeps at most.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// How many closed events were let go to keep the log within its capacity.
    pub fn let_go(&self) -> u64 {
        self.let_go
    }

    /// Forgets every event and the count.
    pub fn clear(&mut self) {
        self.events.clear();
        self.let_go = 0;
    }

    /// The log as a checkpoint stores it.
    pub fn snapshot(&self) -> EventLogSnapshot {
        EventLogSnapshot {
            capacity: self.capacity as u64,
            let_go: self.let_go,
            events: self.events.iter().copied().collect(),
        }
    }

    /// The log a checkpoint describes, checked: a capacity within bounds, no more events
    /// than it, closed ones in time order. Errors name the problem, for the checkpoint's
    /// own error.
    pub fn restore(snapshot: &EventLogSnapshot) -> std::result::Result<Self, String> {
        let capacity = usize::try_from(snapshot.capacity)
            .ok()
            .filter(|&c| c <= MAX_EVENT_CAPACITY)
            .ok_or_else(|| format!("holds an event capacity of {}", snapshot.capacity))?;
        if snapshot.events.len() > capacity {
            return Err(format!(
                "holds {} events for a capacity of {capacity}",
                snapshot.events.len()
            ));
        }
        let mut previous = f64::NEG_INFINITY;
        for e in &snapshot.events {
            let Some(end) = e.end else {
                return Err("holds an open event among the closed ones".into());
            };
            if !(e.start.is_finite() && e.raised.is_finite() && end.is_finite())
                || e.raised < previous
            {
                return Err("holds closed events out of time order".into());
            }
            previous = e.raised;
        }
        let mut log = Self::with_capacity_unchecked(capacity);
        log.events.extend(snapshot.events.iter().copied());
        log.let_go = snapshot.let_go;
        Ok(log)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::decision::verdict::Verdict;

    fn event(start: f64) -> AlarmEvent {
        AlarmEvent {
            kind: Verdict::Stiffness,
            start,
            raised: start + 0.5,
            end: Some(start + 1.0),
            delta_a: -0.2,
            ci: (-0.21, -0.19),
        }
    }

    #[test]
    fn the_most_recent_are_kept_and_the_rest_counted() {
        let mut log = EventLog::new(3).unwrap();
        for k in 0..10 {
            log.record(event(f64::from(k) * 10.0));
        }
        let starts: Vec<f64> = log.iter().map(|e| e.start).collect();
        assert_eq!(starts, [70.0, 80.0, 90.0]);
        assert_eq!(log.let_go(), 7);
        let restored = EventLog::restore(&log.snapshot()).unwrap();
        assert_eq!(restored, log);
        assert_eq!(restored.clone(), log);
    }

    #[test]
    fn the_same_event_seen_again_replaces_the_last() {
        let mut log = EventLog::new(2).unwrap();
        log.record(event(1.0));
        log.record(AlarmEvent {
            kind: Verdict::Damping,
            ..event(1.0)
        });
        assert_eq!(log.len(), 1);
        assert_eq!(log.iter().next().unwrap().kind, Verdict::Damping);
    }

    #[test]
    fn a_zero_capacity_only_counts_and_a_huge_one_is_refused() {
        let mut log = EventLog::new(0).unwrap();
        log.record(event(1.0));
        assert_eq!((log.len(), log.let_go()), (0, 1));
        let err = EventLog::new(MAX_EVENT_CAPACITY + 1)
            .unwrap_err()
            .to_string();
        assert!(err.contains("max_events"), "{err}");
    }
}
