"""The redundant set (x, phi, a_base, a_ground): Verdict.SENSOR and alarm.sensor.

A seeded El Centro run with the issue's noise (LVDT 0.1 mm, load cell 1 kN,
accelerometers 0.01 m/s^2): a gain change of 2 % of the load cell or the base
accelerometer after commissioning is named that channel, never an isolator fault; an
isolator fault is named isolator; a healthy run is quiet; the streaming Monitor agrees,
and a checkpoint (pickle) taken mid-alarm continues with the same alarms.
"""

from __future__ import annotations

import pickle

import mrfault as mf
import numpy as np
import pytest
from mrfault import evaluation as ev

NOISE = {"x": 1e-4, "phi": 1e3, "a": 1e-2}
#: The change starts 10 s after a quarter of the Arias intensity, as the benches score.
DELAY = 10.0


@pytest.fixture(scope="module")
def quake():
    return mf.records.el_centro()


def _measure(quake, fault=None, gain=None, seed=0, delay=DELAY):
    sim = mf.simulate(quake, fault=fault)
    noise = mf.SensorNoise(**NOISE, seed=seed)
    x, _v, phi = noise.apply(sim)
    a_ground, a_base, _ = noise.accelerations(sim)
    t = np.asarray(sim.t)
    onset = ev.arias_quarter(np.asarray(quake.accel), quake.dt) + delay
    after = t >= onset
    if gain is not None:
        channel, g = gain
        target = {"phi": phi, "a_base": a_base}[channel]
        target[after] *= 1.0 + g
    return t, {"x": x, "phi": phi, "a_base": a_base, "a_ground": a_ground}, onset


def _isolator(events):
    return [e for e in events if e.kind != mf.Verdict.SENSOR]


def _sensor(events):
    return [e for e in events if e.kind == mf.Verdict.SENSOR]


@pytest.mark.parametrize("channel", ["phi", "a_base"])
@pytest.mark.parametrize("g", [0.02, -0.02])
def test_a_gain_change_is_named_its_channel_never_the_isolator(quake, channel, g):
    t, m, onset = _measure(quake, gain=(channel, g), seed=1)
    res = mf.detect(t, **m)
    sensor = _sensor(res.events)
    assert sensor, "no sensor alarm"
    assert all(e.sensor == channel and e.raised >= onset for e in sensor), sensor
    assert not _isolator(res.events), res.events
    assert np.sign(sensor[0].delta_a) == np.sign(g)
    verdict = np.asarray(res.verdict)
    assert (verdict[np.asarray(res.t) > sensor[0].raised + 0.1] == mf.Verdict.SENSOR).any()
    score = ev._score(res, onset, 10.0, None, 0.0, 3.0, 0.5, 0.5)
    assert score["sensor"] == channel and score["false_alarm_events"] == 0


def test_isolator_faults_are_named_isolator_and_healthy_runs_are_quiet(quake):
    t, m, onset = _measure(quake, seed=2)
    res = mf.detect(t, **m)
    assert not res.events
    # Isolator faults from the Arias-quarter onset, as the benches score them: with the
    # lab set's min_velocity (the redundant set's v is the lab's slope of x), a damping
    # +0.1 10 s later on El Centro (0.13 m/s rms) is below what the set resolves.
    _, _, onset = _measure(quake, seed=3, delay=0.0)
    for kind, size, verdict in (("stiffness", -0.1, mf.Verdict.STIFFNESS),
                                ("damping", 0.1, mf.Verdict.DAMPING)):
        fault = getattr(mf.Fault, kind)(delta_a=size, start=onset, end=onset + 10.0)
        t, m, _ = _measure(quake, fault=fault, seed=3, delay=0.0)
        res = mf.detect(t, **m)
        assert not _sensor(res.events), res.events
        assert any(e.kind == verdict and e.raised >= onset for e in res.events), res.events


def test_the_monitor_names_it_too_and_a_checkpoint_mid_alarm_continues(quake):
    t, m, onset = _measure(quake, gain=("phi", 0.02), seed=4)
    dt = float(t[1] - t[0])
    channels = ("x", "phi", "a_base", "a_ground")
    mon = mf.Monitor(dt=dt, channels=channels)
    assert mon.sensor_set == "redundant"
    cut = int((onset + 2.0) / dt)
    for k in range(cut):
        mon.update(**{c: float(m[c][k]) for c in channels})
    open_now = _sensor(mon.events)
    assert open_now and open_now[-1].end is None and open_now[-1].sensor == "phi"
    copy = pickle.loads(pickle.dumps(mon))
    assert copy.events == mon.events
    steps = [mon.update(**{c: float(m[c][k]) for c in channels}) for k in range(cut, cut + 500)]
    again = [copy.update(**{c: float(m[c][k]) for c in channels}) for k in range(cut, cut + 500)]
    assert [s.verdict for s in steps] == [s.verdict for s in again]
    assert steps[-1].verdict == mf.Verdict.SENSOR and steps[-1].alarm
    assert not _isolator(mon.events)
    alarm = open_now[-1]
    assert alarm.to_dict()["sensor"] == "phi"
    assert pickle.loads(pickle.dumps(alarm)) == alarm
    with pytest.raises(mf.InputError, match="`phi`"):
        mon.update(x=0.0, a_base=0.0, a_ground=0.0)


def test_alarm_fields_are_checked():
    a = mf.Alarm(6, 1.0, 1.0, None, 0.02, (0.01, 0.03), sensor="a_base")
    assert a.sensor == "a_base" and a != mf.Alarm(6, 1.0, 1.0, None, 0.02, (0.01, 0.03),
                                                  sensor="phi")
    assert mf.Alarm(1, 1.0, 1.0, None, -0.1, (-0.11, -0.09)).sensor is None
    with pytest.raises(mf.ParameterError, match="sensor"):
        mf.Alarm(6, 1.0, 1.0, None, 0.02, (0.01, 0.03))
    with pytest.raises(mf.ParameterError, match="sensor"):
        mf.Alarm(1, 1.0, 1.0, None, 0.02, (0.01, 0.03), sensor="phi")


def test_the_isolator_verdict_waits_while_the_paths_disagree():
    # benches/eval_redundancy.py's Loma Prieta 000 run of seed 2 at 200 Hz (noise seed
    # 1000 * 2 + the record's index 2): a load cell +2 % from the Arias-quarter onset.
    # The paths disagree within 0.05 s, but the test names the load cell only 2.6 s
    # later (both paths' gains then stray 0.013 from their commissioned ones, the
    # model's own misfit as strong shaking begins); before the isolator's verdict waited
    # for it, a stiffness alarm of +0.05 rose 0.29 s after the change.
    gm = mf.records.load("loma_prieta_1989_corralitos_000")
    sim = mf.simulate(gm)
    noise = mf.SensorNoise(**NOISE, seed=2002)
    x, _v, phi = noise.apply(sim)
    a_ground, a_base, _ = noise.accelerations(sim)
    every = 5
    t = np.ascontiguousarray(np.asarray(sim.t)[::every])
    m = {k: np.ascontiguousarray(c[::every]) for k, c in
         (("x", x), ("phi", phi), ("a_base", a_base), ("a_ground", a_ground))}  # fmt: skip
    onset = ev.arias_quarter(np.asarray(gm.accel), gm.dt)
    m["phi"][t >= onset] *= 1.02
    res = mf.detect(t, **m)
    sensor = _sensor(res.events)
    assert sensor and sensor[0].sensor == "phi" and sensor[0].raised > onset + 2.0, sensor
    assert not _isolator(res.events), res.events
    # The streaming monitor holds the same way.
    mon = mf.Monitor(dt=float(t[1] - t[0]), channels=("x", "phi", "a_base", "a_ground"))
    mon.update_many(**m)
    assert [e.sensor for e in _sensor(mon.events)] == ["phi"]
    assert not _isolator(mon.events), mon.events
