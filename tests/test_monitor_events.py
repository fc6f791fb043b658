"""No alarm event is ever lost: a Monitor's events survive ``to_bytes``/``from_bytes`` and
pickle (the closed ones kept and the open one), the list is bounded by ``max_events``
with a count of those let go, ``mf.Alarm`` pickles, compares equal by value and has
``to_dict``, and a checkpoint of the previous format version (6) is migrated."""

from __future__ import annotations

import math
import pickle
import struct

import mrfault as mf
import numpy as np
import pytest
from synthetic import el_centro_like

#: Two quakes back to back (two seeded El Centro-like records of 14 s at 1 kHz), each
#: with a stiffness fault of the paper's size on [4, 9) s: one event closes before the
#: other opens.
FAULT = (-0.2, 4.0, 9.0)
DURATION = 14.0
#: Byte offsets of the checkpoint envelope (crates/mrfault-core/src/checkpoint/mod.rs).
VERSION_AT, LENGTH_AT, PAYLOAD_AT = 8, 16, 20
#: A version-7 monitor payload ends with its event log: capacity u64, let-go count u64,
#: the closed events' count u64 and the events; version 6 ended before it.
EMPTY_LOG = 3 * 8


def fnv1a(data: bytes) -> int:
    """FNV-1a, 64 bit, as the checkpoint computes it."""
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


class Stream:
    """The channels of the two quakes, joined."""

    def __init__(self, sims: list[mf.Simulation]) -> None:
        self.x, self.v, self.phi = (
            np.concatenate([getattr(s, n) for s in sims]) for n in "x v phi".split()
        )
        self.t = np.arange(len(self.x)) * 1e-3


@pytest.fixture(scope="module")
def sim() -> Stream:
    fault = mf.Fault.stiffness(*FAULT)
    return Stream(
        [mf.simulate(el_centro_like(seed=s, duration=DURATION), fault=fault) for s in (22, 23)]
    )


def run_until_second_alarm(sim: Stream, **options: object) -> tuple[mf.Monitor, int]:
    """A monitor fed until one event has closed and another is open, and the sample it
    stopped at."""
    mon = mf.Monitor(**options)
    for k in range(len(sim.t)):
        mon.update(sim.x[k], sim.v[k], sim.phi[k])
        events = mon.events
        if len(events) >= 2 and events[-1].end is None:
            return mon, k + 1
    raise AssertionError(f"no second open alarm: {mon.events}")


def test_events_survive_checkpoints_and_pickles(sim: Stream) -> None:
    mon, k = run_until_second_alarm(sim)
    events = mon.events
    assert events[0].end is not None and events[-1].end is None
    for restored in (mf.Monitor.from_bytes(mon.to_bytes()), pickle.loads(pickle.dumps(mon))):
        assert restored.events == events
        # And they go on the same: the open event closes in both at the same sample.
        a = restored.update_many(sim.x[k:], sim.v[k:], sim.phi[k:])
        b = pickle.loads(pickle.dumps(mon)).update_many(sim.x[k:], sim.v[k:], sim.phi[k:])
        np.testing.assert_array_equal(a.verdict, b.verdict)
        assert restored.events[-1].end is not None


def test_the_list_is_bounded_and_counts_what_it_let_go(sim: Stream) -> None:
    whole = mf.Monitor()
    whole.update_many(sim.x, sim.v, sim.phi)
    closed = [e for e in whole.events if e.end is not None]
    assert len(closed) >= 2, whole.events
    one = mf.Monitor(max_events=1)
    one.update_many(sim.x, sim.v, sim.phi)
    kept = [e for e in one.events if e.end is not None]
    assert kept == closed[-1:]
    assert one.discarded_events == len(closed) - 1
    assert whole.discarded_events == 0 and whole.max_events == 1024
    restored = mf.Monitor.from_bytes(one.to_bytes())
    assert (restored.max_events, restored.discarded_events) == (1, len(closed) - 1)
    with pytest.raises(mf.ParameterError, match="max_events"):
        mf.Monitor(max_events=2**20 + 1)


def test_an_alarm_pickles_compares_by_value_and_has_a_dict(sim: Stream) -> None:
    mon, _ = run_until_second_alarm(sim)
    first = mon.events[0]
    assert first == mon.events[0]  # two Python objects of one event
    assert first != mon.events[1]
    for protocol in range(2, pickle.HIGHEST_PROTOCOL + 1):
        assert pickle.loads(pickle.dumps(first, protocol=protocol)) == first
    d = first.to_dict()
    assert d == {
        "kind": "stiffness",
        "start": first.start,
        "raised": first.raised,
        "end": first.end,
        "delta_a": first.delta_a,
        "ci_low": first.ci[0],
        "ci_high": first.ci[1],
        "sensor": None,  # an isolator's alarm names no sensor
    }
    # A NaN size equals a NaN size (an event whose size was never determined).
    nan = mf.Alarm(mf.Verdict.DAMPING, 1.0, 1.5, None, math.nan, (math.nan, math.nan))
    assert nan == pickle.loads(pickle.dumps(nan))
    assert nan != mf.Alarm(mf.Verdict.DAMPING, 1.0, 1.5, 2.0, math.nan, (math.nan, math.nan))
    assert nan.to_dict()["end"] is None
    with pytest.raises(mf.ParameterError, match="kind"):
        mf.Alarm(mf.Verdict.HEALTHY, 1.0, 1.5, None, 0.0, (0.0, 0.0))


def version_6(checkpoint: bytes) -> bytes:
    """The version-6 checkpoint of a monitor without closed events: version 7's bytes
    without the (empty) event log at the payload's end, under version 6's header."""
    (length,) = struct.unpack_from("<I", checkpoint, LENGTH_AT)
    payload = checkpoint[PAYLOAD_AT : PAYLOAD_AT + length]
    capacity, let_go, count = struct.unpack_from("<QQQ", payload, length - EMPTY_LOG)
    assert (let_go, count) == (0, 0), "only a monitor without closed events has a v6 form"
    body = (
        b"MRFAULT\0" + struct.pack("<III", 6, 2, length - EMPTY_LOG) + payload[: length - EMPTY_LOG]
    )
    return body + struct.pack("<Q", fnv1a(body))


def test_a_version_6_checkpoint_is_migrated_with_its_open_alarm(sim: Stream) -> None:
    mon = mf.Monitor()
    k = 0
    while not mon.events:
        mon.update(sim.x[k], sim.v[k], sim.phi[k])
        k += 1
    assert mon.events[0].end is None
    migrated = mf.Monitor.from_bytes(version_6(mon.to_bytes()))
    assert migrated.events == mon.events
    assert migrated.to_bytes() == mon.to_bytes()
    rest = (sim.x[k:], sim.v[k:], sim.phi[k:])
    np.testing.assert_array_equal(
        migrated.update_many(*rest).verdict, mon.update_many(*rest).verdict
    )
