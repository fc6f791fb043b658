"""Checkpoints of the streaming Detector: ``to_bytes``/``from_bytes`` and pickling.

A stream split at any sample, checkpointed, and resumed in a new interpreter gives
residuals bit-identical to the unsplit stream (also inside the warm-up lag and inside a
dropout gap); corrupted, truncated, foreign or other-version bytes raise ``InputError``
naming ``checkpoint`` and never load.

The byte layout (crates/mrfault-core/src/checkpoint/, version 8; a detector's payload is
the same in versions 6 and 7, which are read too): magic ``MRFAULT\\0``,
format version u32, kind u32 (1 detector, 2 monitor, 3 monitor with a damper), payload
length u32, payload (bincode of the serde state: parameters, gains, dt, lag, the
pipeline's states, the input rings, the counters), FNV-1a 64-bit checksum u64 of
everything before it; all little-endian.
"""

# mypy: disable-error-code="arg-type"

from __future__ import annotations

import json
import pickle
import struct
import subprocess
import sys
import textwrap
from pathlib import Path
from typing import Any

import mrfault as mf
import numpy as np
import pytest
from synthetic import el_centro_like

LAG = 20
#: The seeded stream: 3 s of an El Centro-like record at 1 kHz with a stiffness fault.
DURATION = 3.0
N = round(DURATION / 1e-3) + 1
#: Split points: the very start, inside the warm-up lag, at and around its end, well past
#: it, and just before the last sample.
SPLITS = [0, 1, LAG - 1, LAG, LAG + 1, 2 * LAG, 1234, N - 1]

#: A dropout gap longer than the lag (part of it reaches the observer held) and a short
#: one (bridged by interpolation), in different channels.
LONG_GAP = (1000, 1030)
SHORT_GAP = (1500, 1505)
#: Checkpoints inside the gaps, at their first sample and at their last.
GAP_SPLITS = [1000, 1010, 1029, 1502]

# Byte offsets of version 8 (see the module docstring and checkpoint/mod.rs).
VERSION_AT = 8
KIND_AT = 12
PAYLOAD_AT = 20
ALPHA0_AT = PAYLOAD_AT + 3 * 8  # params m, c, kappa, alpha0, ...
LAG_AT = PAYLOAD_AT + 13 * 8  # after 9 params, 3 gains and dt: lag u64
STATE_AT = LAG_AT + 8  # the pipeline's 5 states, then w_limit
#: The input window: raw ring (u64 length, 52 samples of x, v, phi, u), w_hat ring (u64
#: length, 101 values), then received u64, last_valid Option<u64>, dropped u64, ...
RAW_RING, W_RING = 52, 101
RECEIVED_AT = STATE_AT + 6 * 8 + 8 + RAW_RING * 4 * 8 + 8 + W_RING * 8


def dropped_offset(data: bytes) -> int:
    """Offset of the `dropped` counter, behind `last_valid` (1-byte tag, 8 more if Some)."""
    tag_at = RECEIVED_AT + 8
    return tag_at + (9 if data[tag_at] == 1 else 1)

#: The resuming process: load the checkpoint (bytes or pickle), stream the rest, save.
CHILD = textwrap.dedent(
    """
    import json, pickle, sys
    import numpy as np
    import mrfault as mf

    mode, checkpoint, rest, out = sys.argv[1:]
    with open(checkpoint, "rb") as f:
        data = f.read()
    det = mf.Detector.from_bytes(data) if mode == "bytes" else pickle.loads(data)
    assert type(det) is mf.Detector
    seen_before = det.samples_seen
    arrays = np.load(rest)
    rs, valid = det.update_many(arrays["x"], arrays["v"], arrays["phi"], return_valid=True)
    np.save(out + ".rs.npy", rs)
    np.save(out + ".valid.npy", valid)
    print(json.dumps({
        "seen_before": seen_before,
        "seen": det.samples_seen,
        "dropped": det.dropped_samples,
        "lag": det.lag,
    }))
    """
)


def fnv1a(data: bytes) -> int:
    """FNV-1a, 64 bit, as checkpoint.rs computes it."""
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def resealed(data: bytes | bytearray) -> bytes:
    """`data` with its checksum recomputed, so that only the content checks can object."""
    body = bytes(data[:-8])
    return body + struct.pack("<Q", fnv1a(body))


def patched(data: bytes, offset: int, fmt: str, value: Any) -> bytes:
    """`data` with `value` packed as `fmt` at `offset` (from the end if negative), resealed."""
    out = bytearray(data)
    struct.pack_into(fmt, out, offset % len(out), value)
    return resealed(out)


def bits(a: np.ndarray) -> np.ndarray:
    """The float64 samples as their bit patterns (NaNs compare equal, -0.0 != 0.0)."""
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


@pytest.fixture(scope="module")
def stream() -> dict[str, np.ndarray]:
    gm = el_centro_like(seed=2010, duration=DURATION)
    fault = mf.Fault.stiffness(delta_a=-0.2, start=1.0, end=2.5)
    sim = mf.simulate(gm, fault=fault)
    assert len(sim) == N
    return {"x": sim.x.copy(), "v": sim.v.copy(), "phi": sim.phi.copy()}


@pytest.fixture(scope="module")
def gappy(stream: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    out = {k: v.copy() for k, v in stream.items()}
    out["x"][slice(*LONG_GAP)] = np.nan
    out["phi"][slice(*SHORT_GAP)] = np.inf
    return out


def unsplit(s: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray, int]:
    det = mf.Detector(lag=LAG)
    rs, valid = det.update_many(s["x"], s["v"], s["phi"], return_valid=True)
    return rs, valid, det.dropped_samples


def resume_elsewhere(
    tmp_path: Path, s: dict[str, np.ndarray], split: int, mode: str
) -> tuple[np.ndarray, np.ndarray, dict[str, int], np.ndarray, np.ndarray]:
    """Stream s[:split] here, checkpoint to a file, resume s[split:] in a new process."""
    det = mf.Detector(lag=LAG)
    head = {k: v[:split] for k, v in s.items()}
    rs_head, valid_head = det.update_many(head["x"], head["v"], head["phi"], return_valid=True)
    checkpoint = tmp_path / f"detector.{mode}"
    checkpoint.write_bytes(det.to_bytes() if mode == "bytes" else pickle.dumps(det))
    rest = tmp_path / "rest.npz"
    np.savez(rest, **{k: v[split:] for k, v in s.items()})
    out = tmp_path / "resumed"
    done = subprocess.run(
        [sys.executable, "-c", CHILD, mode, str(checkpoint), str(rest), str(out)],
        check=False,
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    info = json.loads(done.stdout)
    rs_tail = np.load(f"{out}.rs.npy")
    valid_tail = np.load(f"{out}.valid.npy")
    return rs_head, valid_head, info, rs_tail, valid_tail


@pytest.mark.parametrize(
    "split, mode",
    [(split, "bytes") for split in SPLITS] + [(LAG - 1, "pickle")],
    ids=[f"{split}-bytes" for split in SPLITS] + [f"{LAG - 1}-pickle"],
)
def test_a_stream_resumed_in_a_new_process_is_bit_identical(
    tmp_path: Path, stream: dict[str, np.ndarray], split: int, mode: str
) -> None:
    expected_rs, expected_valid, _ = unsplit(stream)
    rs_head, valid_head, info, rs_tail, valid_tail = resume_elsewhere(tmp_path, stream, split, mode)
    assert info == {"seen_before": split, "seen": N, "dropped": 0, "lag": LAG}
    rs = np.concatenate([rs_head, rs_tail])
    assert np.array_equal(bits(rs), bits(expected_rs))
    assert np.array_equal(np.concatenate([valid_head, valid_tail]), expected_valid)
    # The warm-up NaN prefix and nothing else.
    assert np.all(np.isnan(rs[:LAG])) and np.all(np.isfinite(rs[LAG:]))


@pytest.mark.parametrize("split", GAP_SPLITS)
def test_a_checkpoint_inside_a_dropout_gap_resumes_identically(
    tmp_path: Path, gappy: dict[str, np.ndarray], split: int
) -> None:
    expected_rs, expected_valid, expected_dropped = unsplit(gappy)
    gaps = LONG_GAP[1] - LONG_GAP[0] + SHORT_GAP[1] - SHORT_GAP[0]
    assert expected_dropped == gaps
    rs_head, valid_head, info, rs_tail, valid_tail = resume_elsewhere(
        tmp_path, gappy, split, "bytes"
    )
    assert info["dropped"] == expected_dropped and info["seen"] == N
    rs = np.concatenate([rs_head, rs_tail])
    assert np.array_equal(bits(rs), bits(expected_rs))
    assert np.array_equal(np.concatenate([valid_head, valid_tail]), expected_valid)
    assert np.all(np.isfinite(rs[LAG:]))


# --------------------------------------------------------------------------------------
# Bytes that are not a checkpoint of this version
# --------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def checkpoint(gappy: dict[str, np.ndarray]) -> bytes:
    """A checkpoint with every part of the state in use: past warm-up, after dropouts."""
    det = mf.Detector(lag=LAG)
    det.update_many(gappy["x"][:1234], gappy["v"][:1234], gappy["phi"][:1234])
    assert det.dropped_samples > 0
    return det.to_bytes()


def assert_refused(data: bytes, fragment: str = "") -> None:
    with pytest.raises(mf.InputError) as info:
        mf.Detector.from_bytes(data)
    message = str(info.value)
    assert "input `checkpoint` is invalid" in message
    assert fragment in message


def test_a_checkpoint_round_trips_to_the_same_bytes(checkpoint: bytes) -> None:
    assert mf.Detector.from_bytes(checkpoint).to_bytes() == checkpoint
    assert resealed(checkpoint) == checkpoint  # the test's FNV-1a is the core's
    assert checkpoint[:8] == b"MRFAULT\0"
    assert struct.unpack_from("<II", checkpoint, VERSION_AT) == (8, 1)  # version, detector
    assert struct.unpack_from("<Q", checkpoint, LAG_AT) == (LAG,)


#: Evenly spaced byte positions to corrupt, over the header, payload and checksum.
FLIPS = 64


@pytest.mark.parametrize("mask", [0x01, 0x80, 0xFF], ids=["bit0", "bit7", "byte"])
def test_every_corrupted_byte_is_refused(checkpoint: bytes, mask: int) -> None:
    positions = np.unique(np.linspace(0, len(checkpoint) - 1, FLIPS).round().astype(int))
    assert positions.size == FLIPS
    for position in positions:
        data = bytearray(checkpoint)
        data[position] ^= mask
        assert_refused(bytes(data))


def test_truncated_and_padded_checkpoints_are_refused(checkpoint: bytes) -> None:
    n = len(checkpoint)
    for length in [0, 1, 7, 8, 12, 16, 23, 24, n // 2, n - 9, n - 8, n - 1]:
        assert_refused(checkpoint[:length])
    assert_refused(checkpoint + b"\0", "truncated or padded")
    assert_refused(checkpoint + checkpoint, "truncated or padded")


def test_foreign_bytes_are_refused(checkpoint: bytes) -> None:
    rng = np.random.default_rng(20100901)
    n = len(checkpoint)
    for length in [0, 8, 16, 24, n - 1, n, n + 1, 4 * n]:
        assert_refused(rng.bytes(length))
    # Random content behind a valid header: only the checksum can tell.
    header = checkpoint[:PAYLOAD_AT]
    for _ in range(16):
        assert_refused(header + rng.bytes(n - PAYLOAD_AT), "checksum mismatch")
    others = [
        mf.IsolatorParams(),
        mf.DetectorGains(),
        mf.GroundMotion([0.0, 1.0], dt=0.01),
        mf.Fault.stiffness(delta_a=-0.2, start=1.0),
        np.zeros(n // 8),
        {"magic": b"MRFAULT\0"},
        "MRFAULT",
    ]
    for obj in others:
        for protocol in range(2, pickle.HIGHEST_PROTOCOL + 1):
            assert_refused(pickle.dumps(obj, protocol=protocol))
    assert_refused(checkpoint[::-1])
    assert_refused(b"MRFAULT\0", "bad magic or too short")
    assert_refused(b"MRFAULT\0" + bytes(n - 8))  # zeros: version 0


@pytest.mark.parametrize("version", [0, 1, 2, 3, 4, 5, 9, 2**31, 2**32 - 1])
def test_other_versions_are_refused(checkpoint: bytes, version: int) -> None:
    # Resealed, so that the version check itself must object, not the checksum; version 1
    # is mrfault 0.1's hand-laid-out format, 2 the one before the sequential decision stage,
    # 3 the one before the anchored fit's velocity sum, 4 the one before the controlled
    # monitor (the same detector payload, refused all the same: versions are not guessed at),
    # 5 the one before the alarm events' raised time; 6 is migrated (test below), 7 is read
    # (its GLR monitors migrated: tests/test_glr.py), 9 is a later build's.
    fragment = f"has format version {version}, this build reads versions 6 to 8"
    assert_refused(patched(checkpoint, VERSION_AT, "<I", version), fragment)
    unsealed = bytearray(checkpoint)
    struct.pack_into("<I", unsealed, VERSION_AT, version)
    assert_refused(bytes(unsealed), fragment)


def test_a_version_6_detector_checkpoint_is_read(checkpoint: bytes) -> None:
    # A detector's payload did not change from version 6 to 7: the same bytes under
    # version 6 load to the same detector.
    old = patched(checkpoint, VERSION_AT, "<I", 6)
    assert mf.Detector.from_bytes(old).to_bytes() == checkpoint


def test_a_version_7_detector_checkpoint_is_read(checkpoint: bytes) -> None:
    # Version 8 changed only the GLR monitor's payload: a detector's version-7 bytes load to
    # the same detector.
    old = patched(checkpoint, VERSION_AT, "<I", 7)
    assert mf.Detector.from_bytes(old).to_bytes() == checkpoint


def test_a_well_sealed_checkpoint_is_still_validated(checkpoint: bytes) -> None:
    # A valid checksum over bad content (a bug or a deliberate forgery) loads no garbage.
    with pytest.raises(mf.ParameterError, match="`alpha0` = 1.5"):
        mf.Detector.from_bytes(patched(checkpoint, ALPHA0_AT, "<d", 1.5))
    assert_refused(patched(checkpoint, STATE_AT, "<d", np.nan), "non-finite state")
    assert_refused(patched(checkpoint, STATE_AT + 8, "<d", -np.inf), "non-finite state")
    dropped_at = dropped_offset(checkpoint)
    assert_refused(patched(checkpoint, dropped_at, "<Q", 2**63), "inconsistent counters")
    with pytest.raises(mf.ParameterError, match="`lag` = 2"):
        mf.Detector.from_bytes(patched(checkpoint, LAG_AT, "<Q", 2))
    assert_refused(patched(checkpoint, KIND_AT, "<I", 2), "not a detector one")
    # A bool that is neither 0 nor 1, or an Option tag beyond 1: does not decode.
    assert_refused(patched(checkpoint, RECEIVED_AT + 8, "<B", 7), "does not decode")


@pytest.mark.parametrize(
    "data",
    [
        "MRFAULT",
        None,
        7,
        1.5,
        [1, 2, 3],
        bytearray(b"MRFAULT\0"),
        memoryview(b"MRFAULT\0"),
        np.frombuffer(b"MRFAULT\0", dtype=np.uint8),
    ],
    ids=lambda d: type(d).__name__,
)
def test_from_bytes_wants_bytes(data: object) -> None:
    with pytest.raises(TypeError) as info:
        mf.Detector.from_bytes(data)
    assert "'data'" in "\n".join([str(info.value), *getattr(info.value, "__notes__", [])])


def test_a_diverged_detectors_checkpoint_stays_diverged(stream: dict[str, np.ndarray]) -> None:
    det = mf.Detector()
    glitched = stream["x"].copy()
    glitched[500] = 1e6  # a glitch of 10^6 m: the healthy model runs off its bound
    with pytest.raises(mf.SimulationDiverged) as info:
        det.update_many(glitched, stream["v"], stream["phi"])
    restored = mf.Detector.from_bytes(det.to_bytes())
    with pytest.raises(mf.SimulationDiverged) as again:
        restored.update(0.0, 0.0, 0.0)
    assert again.value.time == info.value.time


#: A GLR monitor's checkpoint in format version 7 (kind 5), written by mrfault at main
#: 06b0ef4 (`mf.Monitor(dt=1e-3, stage="glr", lag=3)`, then `to_bytes()`) after the first
#: 8000 samples of ``glr_v7_inputs()``: mid-fault, stiffness named, its first event closed.
GLR_V7 = Path(__file__).parent / "data" / "glr_monitor_v7.bin"
GLR_V7_SAMPLES = 8000
#: The fault the checkpoint is in, and issue 21's size error target.
GLR_V7_DELTA_A, GLR_SIZE_ERROR = -0.05, 0.003


def glr_v7_inputs():
    """The samples the version-7 GLR checkpoint was written from."""
    sim = mf.simulate(el_centro_like(), fault=mf.Fault.stiffness(delta_a=GLR_V7_DELTA_A, start=6.0))
    return mf.SensorNoise(x=1e-4, v=1e-3, phi=1e3, seed=3).apply(sim)


def test_a_version_7_glr_checkpoint_is_migrated() -> None:
    # Version 8 keeps the GLR's prefix sums instead of its windows' sums (checkpoint/v7.rs):
    # real version-7 bytes load, keep their events, and go on deciding the fault they are in.
    data = GLR_V7.read_bytes()
    assert struct.unpack_from("<II", data, VERSION_AT) == (7, 5)
    mon = mf.Monitor.from_bytes(data)
    events = list(mon.events)
    assert len(events) == 2 and events[0].end is not None and events[1].end is None
    assert all(e.kind == mf.Verdict.STIFFNESS for e in events)
    x, v, phi = (np.asarray(a)[GLR_V7_SAMPLES : GLR_V7_SAMPLES + 4000] for a in glr_v7_inputs())
    res = mon.update_many(x, v, phi)
    assert (np.asarray(res.verdict) == int(mf.Verdict.STIFFNESS)).all()
    assert np.abs(np.asarray(res.stiffness) - GLR_V7_DELTA_A).max() <= GLR_SIZE_ERROR
    # Saved again, it is version 8 and continues bit-identically.
    again = mf.Monitor.from_bytes(mon.to_bytes())
    assert struct.unpack_from("<I", mon.to_bytes(), VERSION_AT) == (8,)
    x, v, phi = (np.asarray(a)[GLR_V7_SAMPLES + 4000 :] for a in glr_v7_inputs())
    assert np.array_equal(
        np.asarray(again.update_many(x, v, phi).stiffness),
        np.asarray(mon.update_many(x, v, phi).stiffness),
        equal_nan=True,
    )
