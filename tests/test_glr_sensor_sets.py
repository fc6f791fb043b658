"""``stage="glr"`` on every sensor set (issue 21 item 2): the lab, building,
accelerometer and redundant sets through the same front ends as the sequential stage.

A seeded El Centro run with the issue's noise (LVDT 0.1 mm, velocity 1 mm/s, load cell
1 kN, accelerometers 0.01 m/s^2): the streaming Monitor decides as ``detect`` does, a
checkpoint (pickle) taken mid-record continues bit for bit, the learned baseline is
carried by ``reset(keep_baseline=True)``, a stiffness fault of -0.1 is found, and with the
redundant set a load cell's gain change is named the load cell.
"""

from __future__ import annotations

import pickle

import mrfault as mf
import numpy as np
import pytest
from mrfault import evaluation as ev

NOISE = {"x": 1e-4, "v": 1e-3, "phi": 1e3, "a": 1e-2}
#: The fault starts this long [s] after a quarter of the Arias intensity: after the
#: learned baseline is learned (about 2.1 s of El Centro, checked below).
DELAY = 5.0
#: A change must be returned within issue 21's 0.5 s.
WITHIN = 0.5
#: The monitor's lag [samples] at 1 kHz, counted into the delay as the issue asks.
LAG = 20

SETS = {
    "lab": ("x", "phi"),
    "building": ("x", "a_base", "a_ground"),
    "redundant": ("x", "phi", "a_base", "a_ground"),
}


@pytest.fixture(scope="module")
def quake():
    return mf.records.el_centro()


def _measure(quake, fault=None, gain=None, seed=3):
    sim = mf.simulate(quake, fault=fault)
    noise = mf.SensorNoise(**NOISE, seed=seed)
    x, v, phi = noise.apply(sim)
    a_ground, a_base, _ = noise.accelerations(sim)
    t = np.asarray(sim.t)
    onset = ev.arias_quarter(np.asarray(quake.accel), quake.dt) + DELAY
    if gain is not None:
        phi[t >= onset] *= 1.0 + gain
    return t, {"x": x, "v": v, "phi": phi, "a_base": a_base, "a_ground": a_ground}, onset


def _fault(quake):
    onset = ev.arias_quarter(np.asarray(quake.accel), quake.dt) + DELAY
    return mf.Fault.stiffness(delta_a=-0.1, start=onset, end=onset + 10.0)


@pytest.mark.parametrize("name", sorted(SETS))
def test_the_glr_on_a_sensor_set_streams_as_offline_and_checkpoints(quake, name):
    t, m, onset = _measure(quake, fault=_fault(quake))
    ch = {c: m[c] for c in SETS[name]}
    offline = mf.detect(t, **ch, stage="glr", baseline="learned")
    mon = mf.Monitor(stage="glr", baseline="learned", channels=SETS[name])
    assert mon.sensor_set == name
    half = len(t) // 2
    first = mon.update_many(**{c: a[:half] for c, a in ch.items()})
    copy = pickle.loads(pickle.dumps(mon))
    rest = mon.update_many(**{c: a[half:] for c, a in ch.items()})
    again = copy.update_many(**{c: a[half:] for c, a in ch.items()})
    for column in ("verdict", "stiffness", "damping"):
        assert np.array_equal(getattr(rest, column), getattr(again, column), equal_nan=True)
    verdict = np.concatenate([first.verdict, rest.verdict])
    assert np.array_equal(verdict, np.asarray(offline.verdict)[: len(verdict)])
    assert [e.kind for e in mon.events] == [e.kind for e in offline.events]
    stiffness, _, learned_at = mon.learned_baseline
    assert learned_at < onset and abs(stiffness) < 0.01
    # The fault is found, returned within 0.5 s (the lag counted), and nothing before it.
    tt, v = np.asarray(offline.t), np.asarray(offline.verdict)
    isolator = (v >= 1) & (v != int(mf.Verdict.SENSOR))
    assert not (isolator & (tt < onset)).any()
    first_alarm = tt[np.argmax(isolator & (tt >= onset))]
    assert first_alarm - onset + LAG * 1e-3 <= WITHIN
    # Carried to the next record: the baseline stays, the samples start again.
    copy.reset(keep_baseline=True)
    assert copy.learned_baseline[:2] == mon.learned_baseline[:2]
    assert copy.samples_seen == 0


def test_the_glr_takes_the_accelerometers_only_set_and_checkpoints(quake):
    # Accelerometers only stream with a drifting integrated x (docs/sensors.md): only that
    # the stage runs on them and checkpoints (kind 7) is checked here.
    t, m, _ = _measure(quake)
    mon = mf.Monitor(stage="glr", channels=("a_base", "a_ground"))
    n = len(t) // 2
    mon.update_many(a_base=m["a_base"][:n], a_ground=m["a_ground"][:n])
    copy = mf.Monitor.from_bytes(mon.to_bytes())
    assert copy.sensor_set == "accelerometers" and copy.thresholds is None
    a = mon.update_many(a_base=m["a_base"][n:], a_ground=m["a_ground"][n:])
    b = copy.update_many(a_base=m["a_base"][n:], a_ground=m["a_ground"][n:])
    assert np.array_equal(a.verdict, b.verdict)


@pytest.mark.parametrize("gain", [0.02, -0.02])
def test_a_load_cell_gain_is_named_not_absorbed_by_the_learned_baseline(quake, gain):
    t, m, onset = _measure(quake, gain=gain, seed=4)
    ch = {c: m[c] for c in SETS["redundant"]}
    res = mf.detect(t, **ch, stage="glr", baseline="learned")
    sensor = [e for e in res.events if e.kind == mf.Verdict.SENSOR]
    assert sensor and all(e.sensor == "phi" and e.raised >= onset for e in sensor), sensor
    # No isolator alarm rises after the load cell is named (the GLR may raise one in the
    # few milliseconds before it: docs/decision-stages.md, "Known defects").
    isolator = [e for e in res.events if e.kind != mf.Verdict.SENSOR]
    assert all(e.raised < sensor[0].raised for e in isolator), res.events


def test_the_monitor_refuses_what_the_redundant_set_does_not_take():
    with pytest.raises(mf.ParameterError, match="lookahead"):
        mf.Monitor(stage="glr", channels=SETS["redundant"], lookahead=5)
    with pytest.raises(mf.ParameterError, match="threshold"):
        mf.Monitor(stage="glr", channels=SETS["redundant"]).set_thresholds(0.03)
