//! One scenario's decisions reduced, sample by sample, to the metrics of an evaluation
//! (the rules of `mrfault.evaluate`, python/mrfault/evaluation.py, which this reproduces
//! bit for bit):
//!
//! - false alarms: alarm events raised before the fault's onset `t0` (by
//!   [`AlarmEvent::raised`], not by the onset the decision stage dates them to: an alarm
//!   raised after `t0` is the detection) and alarm samples before `t0`; all of them in a
//!   healthy run;
//! - `residual_rms_ratio`: the rms of the smoothed residual on `[t0, t0 + duration)` over
//!   its rms on `[t_first + warmup, t0)` (NaN when the latter is 0 or empty);
//! - kind right: the first alarm sample in `[t0, t0 + window]` names the fault's kind;
//!   event kind right: so does the first event raised in that window (of its final
//!   kind, after any revision);
//! - detected: the first sample of the right kind in that window starts a run of it at
//!   least `sustained` long; the delay is from `t0` to that sample;
//! - `delta_a_error`: the median of the finite estimates of the fault's kind on
//!   `(t0 + 2, t0 + duration)`, minus `dA`.
//!
//! The means and the median are NumPy's (pairwise summation, the mean of the two middle
//! values), so that the kernel's rows equal those scored in Python from `mf.detect`.

use crate::decision::alarm::AlarmEvent;
use crate::decision::verdict::Verdict;
use crate::model::fault::FaultKind;

/// Alarm events reserved per lane up front (as `detect` reserves them).
pub(crate) const EVENTS_RESERVED: usize = 16;

/// How a scenario is scored: its fault window and the evaluation's rules.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scoring {
    /// The fault's onset `t0` [s] (also the healthy run's, for its windows).
    pub onset: f64,
    /// Length of the fault window [s].
    pub duration: f64,
    /// An alarm counts if it starts within this long after the onset [s].
    pub window: f64,
    /// ... and lasts at least this long [s].
    pub sustained: f64,
    /// The decision stage's warm-up [s]: the residual's rms "before" starts after it.
    pub warmup: f64,
    /// The fault's kind (`None`: a healthy run).
    pub kind: Option<FaultKind>,
    /// The fault's size `dA` (0 when healthy).
    pub delta_a: f64,
}

/// The metrics of one scenario (the columns of `mrfault.evaluate` after its labels).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ScenarioMetrics {
    /// Measured length [s]: the last sample's time less the first's.
    pub seconds: f64,
    /// Detected (an alarm of the right kind, prompt and sustained).
    pub detected: bool,
    /// Onset to the first sample of that alarm [s] (NaN if not detected).
    pub delay: f64,
    /// The first alarm sample in the window names the kind (`None` when healthy).
    pub kind_right: Option<bool>,
    /// The first event raised in the window has the kind (`None` when healthy).
    pub event_kind_right: Option<bool>,
    /// Alarm events raised before the onset (all of them when healthy).
    pub false_alarm_events: u64,
    /// Alarm samples before the onset (all of them when healthy).
    pub false_alarm_samples: u64,
    /// Median estimate of the kind minus `dA` (NaN when healthy or never estimated).
    pub delta_a_error: f64,
    /// Smoothed residual rms during the fault window over before it.
    pub residual_rms_ratio: f64,
    /// Whether the scenario ran on the scalar path (a lane that diverged or did not fit).
    pub scalar: bool,
}

/// The running reduction of one scenario; its buffers are reused from scenario to
/// scenario.
#[derive(Debug, Default)]
pub struct MetricsAccumulator {
    scoring: Option<Scoring>,
    /// The scoring's window bounds, summed once in [`MetricsAccumulator::start`] rather
    /// than at every sample (the same sums, so the same bits).
    bounds: WindowBounds,
    code: Option<Verdict>,
    first_time: f64,
    last_time: f64,
    second_time: f64,
    samples: u64,
    false_alarm_samples: u64,
    first_alarm: Option<Verdict>,
    right_start: Option<f64>,
    right_run: u64,
    right_open: bool,
    during: Vec<f64>,
    quiet: Vec<f64>,
    tail: Vec<f64>,
}

/// A scenario's window bounds [s], from its [`Scoring`] (and its first sample's time).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct WindowBounds {
    /// The onset `t0`.
    onset: f64,
    /// `t0 + duration`: the fault window's end (excluded).
    end: f64,
    /// `t0 + window`: the last time an alarm counts as prompt.
    prompt_end: f64,
    /// `t0 + 2`: the estimates' median starts after it.
    tail_start: f64,
    /// `t_first + warmup`: the quiet window's start (set at the first sample).
    quiet_start: f64,
}

impl MetricsAccumulator {
    /// Starts a scenario scored by `scoring`, keeping the buffers' memory.
    pub fn start(&mut self, scoring: &Scoring) {
        self.scoring = Some(*scoring);
        let t0 = scoring.onset;
        self.bounds = WindowBounds {
            onset: t0,
            end: t0 + scoring.duration,
            prompt_end: t0 + scoring.window,
            tail_start: t0 + 2.0,
            quiet_start: f64::NAN,
        };
        self.code = scoring.kind.map(|k| match k {
            FaultKind::Stiffness => Verdict::Stiffness,
            FaultKind::Damping => Verdict::Damping,
            FaultKind::Coil => Verdict::Coil,
            FaultKind::StuckVoltage => Verdict::StuckVoltage,
        });
        self.samples = 0;
        self.false_alarm_samples = 0;
        self.first_alarm = None;
        self.right_start = None;
        self.right_run = 0;
        self.right_open = false;
        self.during.clear();
        self.quiet.clear();
        self.tail.clear();
    }

    /// Room for `samples` in each window's buffer, so that a scenario that long never
    /// grows them sample by sample.
    pub fn reserve(&mut self, samples: usize) {
        for buffer in [&mut self.during, &mut self.quiet, &mut self.tail] {
            buffer.reserve(samples.saturating_sub(buffer.len()));
        }
    }

    /// Takes in the decision at one sample, in time order.
    #[inline(always)]
    pub fn push(&mut self, time: f64, verdict: Verdict, estimates: [f64; 2], smoothed: f64) {
        let warmup = self.scoring.as_ref().expect("start() before push()").warmup;
        match self.samples {
            0 => {
                self.first_time = time;
                self.bounds.quiet_start = time + warmup;
            }
            1 => self.second_time = time,
            _ => {}
        }
        self.samples += 1;
        self.last_time = time;
        let b = self.bounds;
        let before = time < b.onset;
        // Counted without a branch: a fault verdict is rare, and its test unpredictable.
        self.false_alarm_samples += u64::from(verdict.is_fault() & (self.code.is_none() | before));
        if smoothed.is_finite() {
            let square = smoothed * smoothed;
            if time >= b.onset && time < b.end {
                self.during.push(square);
            }
            if time >= b.quiet_start && before {
                self.quiet.push(square);
            }
        }
        let Some(code) = self.code else {
            return;
        };
        if self.right_open {
            if verdict == code {
                self.right_run += 1;
            } else {
                self.right_open = false;
            }
        }
        if time >= b.onset && time <= b.prompt_end {
            if self.first_alarm.is_none() && verdict.code() >= 1 {
                self.first_alarm = Some(verdict);
            }
            if self.right_start.is_none() && verdict == code {
                self.right_start = Some(time);
                self.right_run = 1;
                self.right_open = true;
            }
        }
        if time > b.tail_start && time < b.end {
            let estimate = match code {
                Verdict::Damping => estimates[1],
                _ => estimates[0],
            };
            if estimate.is_finite() {
                self.tail.push(estimate);
            }
        }
    }

    /// The metrics, given the scenario's alarm events (the last one may be open).
    pub fn finish(&mut self, events: &[AlarmEvent]) -> ScenarioMetrics {
        let s = self.scoring.take().expect("start() before finish()");
        let t0 = s.onset;
        let rms_during = rms(&self.during);
        let rms_before = rms(&self.quiet);
        let mut out = ScenarioMetrics {
            seconds: self.last_time - self.first_time,
            delay: f64::NAN,
            delta_a_error: f64::NAN,
            residual_rms_ratio: if rms_before > 0.0 {
                rms_during / rms_before
            } else {
                f64::NAN
            },
            ..ScenarioMetrics::default()
        };
        let Some(code) = self.code else {
            out.false_alarm_events = events.len() as u64;
            out.false_alarm_samples = self.false_alarm_samples;
            return out;
        };
        // By the time an alarm was raised: an event raised after the onset is the
        // detection, however far back the decision stage dates its evidence.
        out.false_alarm_events = events.iter().filter(|e| e.raised < t0).count() as u64;
        out.false_alarm_samples = self.false_alarm_samples;
        out.kind_right = Some(self.first_alarm == Some(code));
        let first_event = events
            .iter()
            .find(|e| t0 <= e.raised && e.raised <= t0 + s.window);
        out.event_kind_right = Some(first_event.is_some_and(|e| e.kind == code));
        let dt = self.second_time - self.first_time;
        if let Some(start) = self.right_start {
            if self.right_run as f64 * dt >= s.sustained {
                out.detected = true;
                out.delay = start - t0;
            }
        }
        out.delta_a_error = median(&mut self.tail).map_or(f64::NAN, |m| m - s.delta_a);
        out
    }
}

/// NumPy's `sqrt(mean(values))` of squares already taken (NaN for none).
fn rms(squares: &[f64]) -> f64 {
    if squares.is_empty() {
        return f64::NAN;
    }
    (pairwise_sum(squares) / squares.len() as f64).sqrt()
}

/// NumPy's pairwise summation of a contiguous `float64` array: below 8 values a plain
/// loop, up to 128 eight interleaved partial sums combined as a tree, beyond that the two
/// halves (the first a multiple of 8 long) summed recursively.
fn pairwise_sum(a: &[f64]) -> f64 {
    const BLOCK: usize = 128;
    let n = a.len();
    if n < 8 {
        let mut sum = -0.0;
        for &x in a {
            sum += x;
        }
        sum
    } else if n <= BLOCK {
        let mut r = [0.0; 8];
        r.copy_from_slice(&a[..8]);
        let whole = n - n % 8;
        let mut i = 8;
        while i < whole {
            for j in 0..8 {
                r[j] += a[i + j];
            }
            i += 8;
        }
        let mut sum = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
        for &x in &a[whole..] {
            sum += x;
        }
        sum
    } else {
        let mut half = n / 2;
        half -= half % 8;
        pairwise_sum(&a[..half]) + pairwise_sum(&a[half..])
    }
}

/// NumPy's median: the middle value, or the mean of the two middle values (`None` for
/// none). Reorders `values`.
fn median(values: &mut [f64]) -> Option<f64> {
    let n = values.len();
    if n == 0 {
        return None;
    }
    let (_, &mut upper, _) = values.select_nth_unstable_by(n / 2, f64::total_cmp);
    if n % 2 == 1 {
        return Some(upper);
    }
    let lower = values[..n / 2]
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    Some((lower + upper) / 2.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pre_onset_false_alarms_and_event_kinds_go_by_when_an_alarm_was_raised() {
        // Onset 10 s, window 3 s. A damping alarm raised at 4 s is a false alarm; the
        // stiffness alarm raised at 11 s is the detection, although the decision stage dates
        // it back to 8 s, before the onset: neither a false alarm nor outside the window.
        let scoring = Scoring {
            onset: 10.0,
            duration: 10.0,
            window: 3.0,
            sustained: 0.5,
            warmup: 0.5,
            kind: Some(FaultKind::Stiffness),
            delta_a: -0.1,
        };
        let event = |kind, start, raised, end| AlarmEvent {
            kind,
            start,
            raised,
            end,
            delta_a: -0.1,
            ci: (-0.11, -0.09),
        };
        let events = [
            event(Verdict::Damping, 3.5, 4.0, Some(4.5)),
            event(Verdict::Stiffness, 8.0, 11.0, None),
        ];
        let mut acc = MetricsAccumulator::default();
        acc.start(&scoring);
        for k in 0..=200 {
            let time = k as f64 * 0.1;
            let verdict = if (4.0..4.5).contains(&time) {
                Verdict::Damping
            } else if time >= 11.0 {
                Verdict::Stiffness
            } else {
                Verdict::Healthy
            };
            acc.push(time, verdict, [-0.1, 0.0], 0.0);
        }
        let m = acc.finish(&events);
        assert_eq!(m.false_alarm_events, 1);
        assert_eq!(m.event_kind_right, Some(true));
        assert!(m.detected);
        // Dated by `start`, the detection would have counted as a second false alarm and
        // the window would have held no event.
        let by_start = events.iter().filter(|e| e.start < scoring.onset).count();
        assert_eq!(by_start, 2);
    }

    #[test]
    fn pairwise_sum_is_exact_on_integers_and_median_takes_the_middle() {
        // Integers below 2^53 add exactly in any order: the tree must cover every value.
        for n in [0usize, 1, 7, 8, 9, 127, 128, 129, 1000, 4097] {
            let a: Vec<f64> = (0..n).map(|i| i as f64).collect();
            let expected = (n * n.saturating_sub(1) / 2) as f64;
            assert_eq!(pairwise_sum(&a), if n == 0 { -0.0 } else { expected });
        }
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&mut [4.0, 1.0, 3.0, 2.0]), Some(2.5));
        assert_eq!(median(&mut []), None);
    }
}
