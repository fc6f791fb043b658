//! Checkpoints of a streaming [`Detector`]: a versioned, checksummed byte format, so that a
//! monitoring process can restart and go on exactly where it stopped.
//!
//! Layout (little-endian): magic `b"MRFAULT\0"`, format version `u32`, payload length
//! `u32`, payload, FNV-1a 64-bit checksum `u64` of everything before it. The payload holds
//! the parameters, gains, `dt` and `lag` (from which every derived constant is rebuilt) and
//! the evolving state. Loading checks magic, version, length, checksum, and re-validates
//! everything, so a corrupted, truncated or foreign checkpoint is an error, never garbage.

use crate::detector::{Detector, DetectorState, RAW_RING, W_RING};
use crate::error::{Error, Result};
use crate::observer::Measurement;
use crate::params::{DetectorGains, IsolatorParams};
use crate::pipeline::{PipelineSnapshot, SampleSignals};

const MAGIC: &[u8; 8] = b"MRFAULT\0";
/// Bumped whenever the payload changes; older versions are refused, not guessed at.
pub const CHECKPOINT_VERSION: u32 = 1;
const HEADER_LEN: usize = 8 + 4 + 4;
/// 9 parameters, 3 gains, dt, 5 states, 1 + RAW_RING measurements of 3, w_limit, the
/// divergence time, W_RING values of w_hat, 8 signals and 7 counters.
const PAYLOAD_LEN: usize = 8 * (9 + 3 + 1 + 5 + 3 * (1 + RAW_RING) + 2 + W_RING + 8 + 7);
/// An absent index (no valid sample yet, no dropout yet).
const NONE: u64 = u64::MAX;
const CHECKSUM_LEN: usize = 8;

/// FNV-1a, 64 bit: small, dependency-free, and catches any corrupted byte.
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        hash ^= u64::from(b);
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    hash
}

fn corrupt(problem: impl Into<String>) -> Error {
    Error::Input {
        name: "checkpoint",
        problem: problem.into(),
    }
}

/// Reads fixed-size little-endian fields off a payload.
struct Reader<'a> {
    bytes: &'a [u8],
}

impl Reader<'_> {
    fn take<const N: usize>(&mut self) -> Result<[u8; N]> {
        if self.bytes.len() < N {
            return Err(corrupt("payload ends early"));
        }
        let (head, rest) = self.bytes.split_at(N);
        self.bytes = rest;
        Ok(head.try_into().expect("split_at(N) gives N bytes"))
    }
    fn f64(&mut self) -> Result<f64> {
        Ok(f64::from_le_bytes(self.take()?))
    }
    fn u64(&mut self) -> Result<u64> {
        Ok(u64::from_le_bytes(self.take()?))
    }
    fn measurement(&mut self) -> Result<Measurement> {
        Ok(Measurement {
            x: self.f64()?,
            v: self.f64()?,
            phi: self.f64()?,
        })
    }
}

impl Detector {
    /// The detector's complete state as bytes (see the module docs for the format).
    pub fn to_bytes(&self) -> Vec<u8> {
        let s = self.state();
        let mut payload = Vec::with_capacity(PAYLOAD_LEN);
        let mut put = |v: f64| payload.extend_from_slice(&v.to_le_bytes());
        let p = &s.params;
        for v in [p.m, p.c, p.kappa, p.alpha0, p.d, p.a, p.beta0, p.lam, p.n] {
            put(v);
        }
        for v in [s.gains.k1, s.gains.k2, s.gains.k_residual, s.dt] {
            put(v);
        }
        for v in s.pipeline.state {
            put(v);
        }
        for y in std::iter::once(&s.pipeline.previous).chain(&s.raw) {
            for v in [y.x, y.v, y.phi] {
                put(v);
            }
        }
        put(s.pipeline.w_limit);
        put(s.diverged_at.unwrap_or(f64::NAN));
        for v in s.w_hat {
            put(v);
        }
        let g = &s.signals;
        for v in [
            g.f_hat,
            g.y_hat,
            g.y_hat_dot,
            g.x_h,
            g.y_h,
            g.w_h,
            g.w_hat,
            g.w_h_dot,
        ] {
            put(v);
        }
        let index = |i: Option<u64>| i.unwrap_or(NONE);
        let counters = [
            s.lag as u64,
            s.pipeline.samples,
            s.received,
            index(s.last_valid),
            s.dropped,
            index(s.last_dropout),
            u64::from(s.last_output_valid),
        ];
        for v in counters {
            payload.extend_from_slice(&v.to_le_bytes());
        }
        debug_assert_eq!(payload.len(), PAYLOAD_LEN);

        let mut bytes = Vec::with_capacity(HEADER_LEN + PAYLOAD_LEN + CHECKSUM_LEN);
        bytes.extend_from_slice(MAGIC);
        bytes.extend_from_slice(&CHECKPOINT_VERSION.to_le_bytes());
        bytes.extend_from_slice(&(PAYLOAD_LEN as u32).to_le_bytes());
        bytes.extend_from_slice(&payload);
        let checksum = fnv1a(&bytes);
        bytes.extend_from_slice(&checksum.to_le_bytes());
        bytes
    }

    /// A detector restored from [`Detector::to_bytes`]; it continues bit-identically.
    ///
    /// Errors: `Input` naming `checkpoint` for a foreign, truncated, corrupted or
    /// other-version byte string; `Parameter` if the stored parameters are invalid.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self> {
        if bytes.len() < HEADER_LEN + CHECKSUM_LEN || &bytes[..8] != MAGIC {
            return Err(corrupt(
                "is not an mrfault detector checkpoint (bad magic or too short)",
            ));
        }
        let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
        if version != CHECKPOINT_VERSION {
            return Err(corrupt(format!(
                "has format version {version}, this build reads version {CHECKPOINT_VERSION}"
            )));
        }
        let payload_len = u32::from_le_bytes(bytes[12..16].try_into().expect("4 bytes")) as usize;
        if payload_len != PAYLOAD_LEN || bytes.len() != HEADER_LEN + PAYLOAD_LEN + CHECKSUM_LEN {
            return Err(corrupt(format!(
                "is {} bytes long with a payload of {payload_len}, version {CHECKPOINT_VERSION} \
                 has {} with {PAYLOAD_LEN} (truncated or padded)",
                bytes.len(),
                HEADER_LEN + PAYLOAD_LEN + CHECKSUM_LEN
            )));
        }
        let (body, tail) = bytes.split_at(HEADER_LEN + PAYLOAD_LEN);
        let stored = u64::from_le_bytes(tail.try_into().expect("8 bytes"));
        if fnv1a(body) != stored {
            return Err(corrupt("checksum mismatch: the bytes were corrupted"));
        }

        let mut r = Reader {
            bytes: &body[HEADER_LEN..],
        };
        let params = IsolatorParams {
            m: r.f64()?,
            c: r.f64()?,
            kappa: r.f64()?,
            alpha0: r.f64()?,
            d: r.f64()?,
            a: r.f64()?,
            beta0: r.f64()?,
            lam: r.f64()?,
            n: r.f64()?,
        };
        let gains = DetectorGains {
            k1: r.f64()?,
            k2: r.f64()?,
            k_residual: r.f64()?,
        };
        let dt = r.f64()?;
        let mut state = [0.0; 5];
        for v in &mut state {
            *v = r.f64()?;
        }
        let previous = r.measurement()?;
        let mut raw = [Measurement::default(); RAW_RING];
        for y in &mut raw {
            *y = r.measurement()?;
        }
        let w_limit = r.f64()?;
        let diverged_time = r.f64()?;
        let mut w_hat = [0.0; W_RING];
        for v in &mut w_hat {
            *v = r.f64()?;
        }
        let signals = SampleSignals {
            f_hat: r.f64()?,
            y_hat: r.f64()?,
            y_hat_dot: r.f64()?,
            x_h: r.f64()?,
            y_h: r.f64()?,
            w_h: r.f64()?,
            w_hat: r.f64()?,
            w_h_dot: r.f64()?,
        };
        let lag = r.u64()?;
        let consumed = r.u64()?;
        let received = r.u64()?;
        let last_valid = r.u64()?;
        let dropped = r.u64()?;
        let last_dropout = r.u64()?;
        let last_output_valid = r.u64()?;

        // Everything evolving must be finite and the counters consistent; the rest is
        // re-validated by `Detector::new`.
        let raw_values = raw.iter().flat_map(|y| [y.x, y.v, y.phi]);
        let g = &signals;
        let scalars = [
            previous.x,
            previous.v,
            previous.phi,
            w_limit,
            g.f_hat,
            g.y_hat,
            g.y_hat_dot,
            g.x_h,
            g.y_h,
            g.w_h,
            g.w_hat,
            g.w_h_dot,
        ];
        let mut evolving = state
            .iter()
            .chain(&w_hat)
            .chain(&scalars)
            .copied()
            .chain(raw_values);
        if evolving.any(|v| !v.is_finite()) {
            return Err(corrupt("holds a non-finite state value"));
        }
        let index_ok = |i: u64| i == NONE || i < received;
        let consistent = last_output_valid <= 1
            && dropped <= received
            && index_ok(last_valid)
            && index_ok(last_dropout)
            && (consumed == received.saturating_sub(lag)
                // A diverged detector counted the sample its pipeline failed on.
                || (diverged_time.is_finite() && consumed + 1 == received.saturating_sub(lag)));
        if !consistent {
            return Err(corrupt("holds inconsistent counters"));
        }
        let lag = usize::try_from(lag).map_err(|_| corrupt("lag out of range"))?;
        let mut detector = Detector::new(&params, &gains, dt, lag)?;
        let index = |i: u64| (i != NONE).then_some(i);
        detector.restore(DetectorState {
            params,
            gains,
            dt,
            lag,
            pipeline: PipelineSnapshot {
                state,
                previous,
                samples: consumed,
                w_limit,
            },
            raw,
            w_hat,
            received,
            last_valid: index(last_valid),
            dropped,
            last_dropout: index(last_dropout),
            last_output_valid: last_output_valid == 1,
            signals,
            diverged_at: diverged_time.is_finite().then_some(diverged_time),
        });
        Ok(detector)
    }
}
