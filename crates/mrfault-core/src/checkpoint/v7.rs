//! Version 7 of the checkpoint format where version 8 changed it, frozen, and its
//! migration: only a GLR monitor's payload (kind 5). Version 7 kept the sliding sums of
//! the GLR's four windows; version 8 keeps the prefix sums of the ring's rows instead
//! (each window a difference of two). A migrated monitor gets its prefix sums recomputed
//! from its ring, as at the stage's own once-per-ring recomputation, so it continues with
//! the same rows and decisions, its window sums equal to version 7's to rounding.
//!
//! These structs are version 7's layout and must not change. The other kinds' payloads
//! are the same in both versions (read as version 8's).

use serde::Deserialize;

use super::{decode, DetectorPayload, GlrMonitorPayload};
use crate::decision::alarm::AlarmTracker;
use crate::decision::event_log::EventLogSnapshot;
use crate::decision::glr::{fill_prefix, GlrSettings, GlrSnapshot, GlrState};
use crate::decision::integral_regression::{IntegralRow, IntegralState};
use crate::decision::window_sums::RowSums;
use crate::error::Result;

/// A GLR stage's evolving state in version 7: the windows' sliding sums where version 8
/// has the prefix sums' `y_ref`.
#[derive(Deserialize)]
#[cfg_attr(test, derive(serde::Serialize))]
struct GlrStateV7 {
    rows: u64,
    // In the layout; not read: the migration recomputes the prefix sums at the last row.
    #[allow(dead_code)]
    rebased: u64,
    sigma2: f64,
    noise_n: f64,
    last_y: f64,
    windows: [RowSums; 4],
    alarm: u8,
    onset: u64,
    anchored: RowSums,
    supported: RowSums,
    fresh_from: u64,
    learning: RowSums,
    baseline: [f64; 2],
    learned: bool,
    learned_at: u64,
}

/// A GLR stage's version-7 snapshot.
#[derive(Deserialize)]
#[cfg_attr(test, derive(serde::Serialize))]
struct GlrSnapshotV7 {
    integral: IntegralState,
    ring: Vec<IntegralRow>,
    state: GlrStateV7,
}

/// A GLR monitor's version-7 payload.
#[derive(Deserialize)]
#[cfg_attr(test, derive(serde::Serialize))]
struct GlrMonitorV7 {
    detector: DetectorPayload,
    settings: GlrSettings,
    decision: GlrSnapshotV7,
    alarms: AlarmTracker,
    events: EventLogSnapshot,
}

impl GlrSnapshotV7 {
    fn migrate(self) -> GlrSnapshot {
        let old = self.state;
        // The windows shared one y_ref; the prefix sums are measured from it, recomputed
        // as at a once-per-ring recomputation at the last row.
        let y_ref = old.windows[0].y_ref;
        let mut prefix = vec![[0.0; 10]; self.ring.len() + 1];
        fill_prefix(&mut prefix, &self.ring, old.rows, y_ref);
        GlrSnapshot {
            integral: self.integral,
            ring: self.ring,
            prefix,
            state: GlrState {
                rows: old.rows,
                rebased: old.rows.saturating_sub(1),
                sigma2: old.sigma2,
                noise_n: old.noise_n,
                last_y: old.last_y,
                y_ref,
                alarm: old.alarm,
                onset: old.onset,
                anchored: old.anchored,
                supported: old.supported,
                fresh_from: old.fresh_from,
                learning: old.learning,
                baseline: old.baseline,
                learned: old.learned,
                learned_at: old.learned_at,
                // Refreshed from the windows at the next row.
                held: [f64::NAN; 4],
                held_moving: false,
                held_valid: false,
            },
        }
    }
}

/// A version-7 GLR monitor's payload, migrated.
pub(super) fn glr_monitor(payload: &[u8]) -> Result<GlrMonitorPayload> {
    let old = decode::<GlrMonitorV7>(payload)?;
    Ok(GlrMonitorPayload {
        detector: old.detector,
        settings: old.settings,
        decision: old.decision.migrate(),
        alarms: old.alarms,
        events: old.events,
    })
}
