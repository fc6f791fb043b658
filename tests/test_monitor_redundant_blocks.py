"""``Monitor.update_many`` of the redundant set (x, phi, a_base, a_ground), and
``mrfault monitor`` running it: fed in blocks of uneven lengths it equals ``update`` per
sample bit for bit, its sensor alarm (a +2 % load-cell gain change after commissioning, as
tests/test_redundancy.py makes one) included, in each block's events as in the monitor's;
the service's ``events`` table names the sensor."""

from __future__ import annotations

from pathlib import Path

import mrfault as mf
import numpy as np
import pytest
from mrfault import evaluation as ev
from service_support import T0, events_table, run_to_end

#: Sensor noise of the issue's targets: LVDT 0.1 mm, load cell 1 kN, accelerometers
#: 0.01 m/s^2 rms (as tests/test_redundancy.py).
NOISE = {"x": 1e-4, "phi": 1e3, "a": 1e-2}
#: The gain change starts this long after a quarter of the Arias intensity [s].
DELAY = 10.0
#: The load cell's gain change (+2 %, the issue's sensor fault).
GAIN = 0.02
#: Block lengths fed in turn: shorter than the front end's look-ahead, odd, one, and
#: above the 1024 samples from which update_many runs without the GIL.
BLOCKS = (7, 13, 1, 300, 1500, 2048, 999)
#: The Step attributes compared with the block result's columns of the same name.
COLUMNS = ("t", "residual", "smoothed_residual", "valid", "stiffness", "damping")
CHANNELS = ("x", "phi", "a_base", "a_ground")


@pytest.fixture(scope="module")
def record() -> dict[str, np.ndarray]:
    """Seeded El Centro channels of the redundant set, the load cell 2 % high from
    `DELAY` s after the quarter Arias intensity on; `t` from 0 at 1 kHz."""
    quake = mf.records.el_centro()
    sim = mf.simulate(quake)
    noise = mf.SensorNoise(**NOISE, seed=4)
    x, _v, phi = noise.apply(sim)
    a_ground, a_base, _ = noise.accelerations(sim)
    t = np.asarray(sim.t)
    onset = ev.arias_quarter(np.asarray(quake.accel), quake.dt) + DELAY
    phi[t >= onset] *= 1.0 + GAIN
    x[20000:20004] = np.nan  # a dropout, bridged alike by both paths
    return {"t": t, "x": x, "phi": phi, "a_base": a_base, "a_ground": a_ground}


def _dt(record) -> float:
    return float(record["t"][1] - record["t"][0])


def _per_sample(record) -> tuple[dict, list]:
    mon = mf.Monitor(dt=_dt(record), channels=CHANNELS)
    got: dict[str, list] = {c: [] for c in (*COLUMNS, "verdict")}
    for k in range(len(record["x"])):
        step = mon.update(**{c: float(record[c][k]) for c in CHANNELS})
        if step is not None:
            for c in COLUMNS:
                got[c].append(getattr(step, c))
            got["verdict"].append(int(step.verdict))
    return {c: np.asarray(v) for c, v in got.items()}, [e.to_dict() for e in mon.events]


def _in_blocks(record) -> tuple[dict, list, list, mf.Monitor]:
    mon = mf.Monitor(dt=_dt(record), channels=CHANNELS)
    n = len(record["x"])
    parts, start, i = [], 0, 0
    while start < n:
        end = min(n, start + BLOCKS[i % len(BLOCKS)])
        parts.append(mon.update_many(**{c: record[c][start:end] for c in CHANNELS}))
        start, i = end, i + 1
    got = {c: np.concatenate([np.asarray(getattr(p, c)) for p in parts]) for c in COLUMNS}
    got["verdict"] = np.concatenate([np.asarray(p.verdict, dtype=int) for p in parts])
    # Each block's events, the last state of each alarm (by its sensor and onset) kept.
    latest: dict[tuple, dict] = {}
    for p in parts:
        for e in p.events:
            d = e.to_dict()
            latest[(d["sensor"], d["start"])] = d
    return got, [e.to_dict() for e in mon.events], list(latest.values()), mon


def test_redundant_blocks_equal_update_per_sample_bit_for_bit(record):
    stepped, stepped_events = _per_sample(record)
    blocked, blocked_events, block_events, mon = _in_blocks(record)
    assert len(stepped["t"]) == len(record["x"]) - mon.lag
    for c in (*COLUMNS, "verdict"):
        assert np.array_equal(stepped[c], blocked[c], equal_nan=True), c
    assert stepped_events == blocked_events
    # The blocks' events, each at its last state, are the monitor's, in its order.
    key = lambda d: (d["raised"], d["sensor"] is not None)  # noqa: E731
    assert sorted(block_events, key=key) == sorted(blocked_events, key=key)
    # The gain change raised a sensor alarm naming the load cell, and SENSOR verdicts.
    sensor = [e for e in blocked_events if e["kind"] == "sensor"]
    assert sensor and all(e["sensor"] == "phi" for e in sensor), blocked_events
    assert (blocked["verdict"] == int(mf.Verdict.SENSOR)).any()


def test_redundant_block_errors_are_typed_and_named(record):
    mon = mf.Monitor(dt=_dt(record), channels=CHANNELS)
    kw = {c: record[c][:100] for c in CHANNELS}
    with pytest.raises(mf.InputError, match="`a_ground`.*missing"):
        mon.update_many(**{c: v for c, v in kw.items() if c != "a_ground"})
    with pytest.raises(mf.InputError, match="`v`.*not a channel"):
        mon.update_many(v=kw["x"], **kw)
    with pytest.raises(mf.InputError, match="`phi`"):
        mon.update_many(**{**kw, "phi": kw["phi"][:99]})
    with pytest.raises(mf.ParameterError, match="`u`"):
        mon.update_many(u=kw["x"], **kw)
    assert mon.samples_seen == 0  # nothing was taken in


def test_mrfault_monitor_runs_the_redundant_set_and_names_the_sensor(
    tmp_path: Path, record: dict
) -> None:
    db = tmp_path / "m.sqlite"
    header = ["t", *CHANNELS]
    table = np.column_stack([T0 + record["t"], *(record[c] for c in CHANNELS)])
    lines = [",".join(header)] + [",".join(repr(float(v)) for v in row) for row in table]
    done = run_to_end(db, lines)
    assert b"the redundant sensor set" in done.stderr, done.stderr.decode()
    rows = events_table(db)
    sensor = [r for r in rows if r[2] == "sensor"]
    assert sensor and all(r[1] == "phi" for r in sensor), rows
    # The same events a Monitor of the set gives on the record (kind, sensor, onset).
    mon = mf.Monitor(dt=_dt(record), channels=CHANNELS)
    mon.update_many(**{c: record[c] for c in CHANNELS})
    expected = sorted((e.sensor, e.kind.name.lower(), T0 + e.start) for e in mon.events)
    got = sorted((r[1], r[2], r[3]) for r in rows)
    assert [g[:2] for g in got] == [e[:2] for e in expected]
    assert np.allclose([g[2] for g in got], [e[2] for e in expected], rtol=0, atol=1e-9)
