"""``Monitor.update_many`` for every sensor set (issue 22): the channels by keyword, in
blocks of uneven lengths, equal bit for bit to calling ``update`` per sample; the paper's
positional call unchanged; the channel and length errors typed and named."""

from __future__ import annotations

import mrfault as mf
import numpy as np
import pytest

#: Sensor noise of the issue's targets (as tests/test_sensor_sets.py): LVDT 0.1 mm,
#: velocity 1 mm/s, load cell 1 kN, accelerometers 0.01 m/s^2 rms.
NOISE = {"x": 1e-4, "v": 1e-3, "phi": 1e3, "a": 1e-2}
#: Block lengths fed in turn: shorter than the lab set's look-ahead (20), odd, and at
#: least the 1024 samples above which update_many runs without the GIL.
BLOCKS = (7, 13, 1, 300, 1500, 2048, 999)
#: The Step attributes compared with the block result's columns of the same name.
COLUMNS = ("t", "residual", "smoothed_residual", "valid", "stiffness", "damping")


@pytest.fixture(scope="module")
def record() -> dict[str, np.ndarray]:
    """A seeded 8 s building record with a stiffness fault from 3 s, every channel."""
    rng = np.random.default_rng(22)
    dt = 0.01
    a = np.convolve(rng.standard_normal(801), np.ones(15) / 15, mode="same") * 8.0
    quake = mf.GroundMotion(a, dt=dt, name="seeded")
    storeys = mf.Superstructure.uniform()
    sim = mf.simulate(
        quake, superstructure=storeys, fault=mf.Fault.stiffness(delta_a=-0.1, start=3.0)
    )
    noise = mf.SensorNoise(**NOISE, seed=5)
    x, v, phi = noise.apply(sim)
    g, b, f = noise.accelerations(sim)
    x[1000:1004] = np.nan  # a dropout, bridged alike by both paths
    return {
        "x": x, "v": v, "phi": phi, "a_base": b, "a_ground": g, "a_floors": f,
        "masses": np.asarray(storeys.detector_masses()),
    }


#: name -> (Monitor channels, whether the floors' masses are given).
SETS = {
    "lab": (("x", "phi"), False),
    "building": (("x", "a_base", "a_ground"), False),
    "building-floors": (("x", "a_base", "a_ground", "a_floors"), True),
    "accelerometers": (("a_base", "a_ground"), False),
    "accelerometers-floors": (("a_base", "a_ground", "a_floors"), True),
}


def _monitor(name: str, record: dict[str, np.ndarray]) -> mf.Monitor:
    channels, floors = SETS[name]
    masses = record["masses"] if floors else None
    return mf.Monitor(dt=1e-3, channels=channels, masses=masses)


def _per_sample(mon: mf.Monitor, channels, record, u=None) -> tuple[dict, list]:
    got: dict[str, list] = {c: [] for c in (*COLUMNS, "verdict")}
    for k in range(len(record["x"])):
        kw = {c: record[c][k] for c in channels}
        step = mon.update(u=None if u is None else u[k], **kw)
        if step is not None:
            for c in COLUMNS:
                got[c].append(getattr(step, c))
            got["verdict"].append(int(step.verdict))
    return {c: np.asarray(v) for c, v in got.items()}, [e.to_dict() for e in mon.events]


def _in_blocks(mon: mf.Monitor, channels, record, u=None) -> tuple[dict, list]:
    n = len(record["x"])
    parts, start, i = [], 0, 0
    while start < n:
        end = min(n, start + BLOCKS[i % len(BLOCKS)])
        kw = {c: record[c][start:end] for c in channels}
        parts.append(mon.update_many(u=None if u is None else u[start:end], **kw))
        start, i = end, i + 1
    got = {c: np.concatenate([np.asarray(getattr(p, c)) for p in parts]) for c in COLUMNS}
    got["verdict"] = np.concatenate([np.asarray(p.verdict, dtype=int) for p in parts])
    return got, [e.to_dict() for e in mon.events]


@pytest.mark.parametrize("name", sorted(SETS))
def test_update_many_equals_update_per_sample_bit_for_bit(name, record):
    channels, _ = SETS[name]
    stepped, stepped_events = _per_sample(_monitor(name, record), channels, record)
    blocked, blocked_events = _in_blocks(_monitor(name, record), channels, record)
    assert len(stepped["t"]) == len(record["x"]) - _monitor(name, record).lag
    for c in (*COLUMNS, "verdict"):
        assert np.array_equal(stepped[c], blocked[c], equal_nan=True), c
    assert stepped_events == blocked_events
    # The record's fault is found (so that the comparison is of decisions, not of NaN).
    assert any(e["kind"] == "stiffness" for e in blocked_events), name


def test_the_paper_set_block_is_unchanged_by_keyword(record):
    a = mf.Monitor(dt=1e-3).update_many(record["x"], record["v"], record["phi"])
    b = mf.Monitor(dt=1e-3).update_many(x=record["x"], v=record["v"], phi=record["phi"])
    assert np.array_equal(a.residual, b.residual, equal_nan=True)
    assert np.array_equal(a.stiffness, b.stiffness, equal_nan=True)


def test_a_checkpoint_in_the_middle_continues_bit_for_bit(record):
    channels, _ = SETS["building-floors"]
    kw = {c: record[c] for c in channels}
    whole = _monitor("building-floors", record).update_many(**kw)
    first = _monitor("building-floors", record)
    half = len(record["x"]) // 2
    a = first.update_many(**{c: v[:half] for c, v in kw.items()})
    resumed = mf.Monitor.from_bytes(first.to_bytes())
    b = resumed.update_many(**{c: v[half:] for c, v in kw.items()})
    joined = np.concatenate([a.stiffness, b.stiffness])
    assert np.array_equal(joined, whole.stiffness, equal_nan=True)


def test_channel_and_length_errors_are_typed_and_named(record):
    lab = _monitor("lab", record)
    x, phi = record["x"][:100], record["phi"][:100]
    with pytest.raises(mf.InputError, match="`phi`.*missing"):
        lab.update_many(x=x)
    with pytest.raises(mf.InputError, match="`a_base`.*not a channel"):
        lab.update_many(x=x, phi=phi, a_base=x)
    with pytest.raises(mf.InputError, match="`phi`.*has 99 values"):
        lab.update_many(x=x, phi=phi[:99])
    with pytest.raises(mf.InputError, match="`u`.*has 5 values"):
        lab.update_many(x=x, phi=phi, u=np.zeros(5))
    assert lab.samples_seen == 0  # nothing taken in by a refused block
    floors = _monitor("building-floors", record)
    a = {c: record[c][:100] for c in ("x", "a_base", "a_ground")}
    with pytest.raises(mf.InputError, match="`a_floors`.*missing"):
        floors.update_many(**a)
    with pytest.raises(mf.InputError, match="`a_floors`.*samples x 5 floors"):
        floors.update_many(**a, a_floors=record["a_floors"][:100, :4])
    with pytest.raises(mf.InputError, match="`a_floors`.*has 495 values"):
        floors.update_many(**a, a_floors=record["a_floors"][:99])
    with pytest.raises(mf.InputError, match="`a_floors`"):
        _monitor("building", record).update_many(**a, a_floors=record["a_floors"][:100])
    paper = mf.Monitor(dt=1e-3)
    with pytest.raises(mf.InputError, match="`a_base`.*not a channel"):
        paper.update_many(record["x"], record["v"], record["phi"], a_base=record["x"])
    with pytest.raises(mf.InputError, match="`phi`.*missing"):
        paper.update_many(record["x"], record["v"])
