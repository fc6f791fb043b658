"""Sensor sets (docs/sensors.md): the superstructure against an independent SciPy
solution, accelerometer noise streams, one seeded detection test per set, the base-only
warning's figure, the streaming monitor by channels, and the typed errors."""

from __future__ import annotations

import pickle

import mrfault as mf
import numpy as np
import pytest
from reference import PAPER_PARAMS, bouc_wen_rate
from scipy.integrate import solve_ivp

#: Noise of the issue's targets: LVDT 0.1 mm, velocity 1 mm/s, load cell 1 kN,
#: accelerometers 0.01 m/s^2 rms.
NOISE = {"x": 1e-4, "v": 1e-3, "phi": 1e3, "a": 1e-2}
#: The issue's detection-delay target [s] (1 s for accelerometers only).
DELAY = 0.5
#: The issue's size-error target for the building and lab sets.
SIZE_ERROR = 0.005
#: Fault onset on the synthetic record and its length [s].
ONSET, LENGTH = 6.0, 8.0


def _quake(seed: int = 20, duration: float = 20.0) -> mf.GroundMotion:
    """A seeded filtered-noise record with strong motion throughout (2.5 m/s^2 rms)."""
    rng = np.random.default_rng(seed)
    dt = 0.01
    n = int(duration / dt) + 1
    white = rng.standard_normal(n)
    # Kanai-Tajimi-like colouring: a damped oscillator at 2.5 Hz.
    w0, z = 2 * np.pi * 2.5, 0.6
    a = np.zeros(n)
    y = np.zeros(2)
    for i in range(n):
        acc = -2 * z * w0 * y[1] - w0**2 * y[0] + white[i] / np.sqrt(dt)
        y = y + dt * np.array([y[1], acc])
        a[i] = -2 * z * w0 * y[1] - w0**2 * y[0]
    envelope = np.minimum(1.0, np.arange(n) * dt / 2.0)
    a *= envelope * 2.5 / np.sqrt(np.mean(a**2))
    return mf.GroundMotion(a, dt=dt, name="synthetic")


@pytest.fixture(scope="module")
def quake() -> mf.GroundMotion:
    return _quake()


# ---- the superstructure against SciPy ------------------------------------------------


def _building_rates(params: dict, masses, stiffness, damping, slab, accel, dt_rec):
    """The slab on the isolator and the storeys above it, written from docs/sensors.md's
    equations: y = [x0, v0, w, x1..xN, v1..vN], displacements relative to the ground."""
    n = len(masses)
    m_iso, c, kappa, a0, d = (params[k] for k in ("m", "c", "kappa", "alpha0", "D"))
    t_rec = np.arange(len(accel)) * dt_rec

    def rates(t, y):
        a_g = float(np.interp(t, t_rec, accel, right=0.0))
        x = np.concatenate([[y[0]], y[3:3 + n]])
        v = np.concatenate([[y[1]], y[3 + n:]])
        force = np.asarray(stiffness) * np.diff(x) + np.asarray(damping) * np.diff(v)
        phi = a0 * kappa * y[0] + (1 - a0) * d * kappa * y[2]  # eq (2)
        acc0 = (-slab * a_g - c * y[1] - phi + force[0]) / slab
        above = np.append(force[1:], 0.0)
        acc = (-np.asarray(masses) * a_g - force + above) / np.asarray(masses)
        w_dot = bouc_wen_rate(y[1], y[2], params["A"], params["beta0"], params["lam"],
                              params["n"], d)
        return np.concatenate([[y[1], acc0, w_dot], v[1:], acc])

    return rates


def test_superstructure_matches_an_independent_scipy_solution(quake):
    storeys = mf.Superstructure.uniform()
    p = mf.IsolatorParams()
    assert p.m == PAPER_PARAMS["m"] and p.n == PAPER_PARAMS["n"]
    duration = 4.0
    sim = mf.simulate(quake, superstructure=storeys, duration=duration)
    slab = p.m - sum(storeys.masses)
    rates = _building_rates(PAPER_PARAMS, storeys.masses, storeys.stiffness, storeys.damping,
                            slab, np.asarray(quake.accel), quake.dt)
    t = np.asarray(sim.t)
    # Record breakpoints every 10 ms: a tight tolerance and a step bound that sees them.
    ref = solve_ivp(rates, (0, duration), np.zeros(13), t_eval=t, method="DOP853",
                    rtol=1e-10, atol=1e-12, max_step=quake.dt)
    assert ref.success
    x_ref = ref.y[0]
    a_g = np.interp(t, np.arange(len(quake.accel)) * quake.dt, np.asarray(quake.accel))
    d_ref = np.array([rates(ti, yi) for ti, yi in zip(t, ref.y.T)])
    a_base_ref = d_ref[:, 1] + a_g
    a_floors_ref = d_ref[:, 8:] + a_g[:, None]
    # RK4 at 1 ms against a 1e-10 solution: the difference is RK4's error plus the
    # record's kinks, measured 1e-6 of the peaks; 1e-4 leaves room and still fails any
    # wrong coupling term (which moves the floors by tens of %).
    tol = 1e-4
    assert np.max(np.abs(sim.x - x_ref)) < tol * np.max(np.abs(x_ref))
    assert np.max(np.abs(sim.a_base - a_base_ref)) < tol * np.max(np.abs(a_base_ref))
    assert np.max(np.abs(sim.a_floors - a_floors_ref)) < tol * np.max(np.abs(a_floors_ref))
    assert sim.a_floors.shape == (len(t), 5)


def test_default_building_has_the_stated_period_and_mass():
    s = mf.Superstructure.uniform()
    assert s.storeys == 5
    assert s.fixed_base_periods[0] == pytest.approx(0.5, rel=1e-12)
    masses = s.detector_masses()
    assert sum(masses) == pytest.approx(mf.IsolatorParams().m, rel=1e-12)
    assert len(masses) == 6
    assert pickle.loads(pickle.dumps(s)) == s


def test_a_stiff_superstructure_is_the_rigid_plant(quake):
    # Storeys 100 times stiffer (fixed-base period 50 ms): the building moves nearly as
    # one mass, the paper's plant; what is left scales as (omega_iso / omega_1)^2, a few
    # 1e-3 here (measured 7.5e-3 of the peaks, both), and the 5-storey default building
    # differs by tens of %.
    p = mf.IsolatorParams()
    soft = mf.Superstructure.uniform()
    stiff = mf.Superstructure(masses=soft.masses, stiffness=np.array(soft.stiffness) * 100,
                              damping_ratio=0.05)
    rigid = mf.simulate(quake, duration=6.0)
    tall = mf.simulate(quake, superstructure=stiff, duration=6.0)
    peak = np.max(np.abs(rigid.x))
    assert np.max(np.abs(tall.x - rigid.x)) < 1e-2 * peak
    assert np.max(np.abs(tall.a_base - rigid.a_base)) < 5e-2 * np.max(np.abs(rigid.a_base))
    # Without a superstructure a_base is eq (1)'s.
    assert np.allclose(rigid.a_base, -(p.c * rigid.v + rigid.phi) / p.m, rtol=0, atol=1e-12)
    assert rigid.a_floors is None


def test_base_only_force_is_wrong_on_a_flexible_building(quake):
    # The warning of docs/sensors.md: -m a_base - c v misses the storeys' inertia.
    p = mf.IsolatorParams()
    sim = mf.simulate(quake, superstructure=mf.Superstructure.uniform())
    err = -p.m * sim.a_base - p.c * sim.v - sim.phi
    ratio = np.sqrt(np.mean(err**2)) / np.sqrt(np.mean(sim.phi**2))
    # 0.17-0.19 on the PEER records (benches/eval_sensors.py); 0.1 is the floor below
    # which the docs' warning would be overstated.
    assert ratio > 0.1
    ms = mf.Superstructure.uniform().detector_masses()
    full = -(ms[0] * sim.a_base + sim.a_floors @ np.asarray(ms[1:])) - p.c * sim.v
    assert np.max(np.abs(full - sim.phi)) < 1e-9 * np.max(np.abs(sim.phi))


# ---- accelerometer noise -------------------------------------------------------------


def test_every_accelerometer_has_its_own_stream(quake):
    sim = mf.simulate(quake, superstructure=mf.Superstructure.uniform(), duration=10.0)
    a = mf.SensorNoise(a=1e-2, seed=4)
    g, b, f = a.accelerations(sim)
    noises = [g - sim.a_ground, b - sim.a_base] + [f[:, i] - sim.a_floors[:, i] for i in range(5)]
    for n in noises:
        assert np.std(n) == pytest.approx(1e-2, rel=0.05)  # 1e4 samples: 1.4 % of sigma
    corr = np.corrcoef(np.array(noises))
    assert np.max(np.abs(corr - np.eye(len(noises)))) < 0.05
    # The other channels' settings change nothing of the accelerometers' noise.
    g2, b2, f2 = mf.SensorNoise(x=1e-3, phi=5.0, a=1e-2, seed=4).accelerations(sim)
    assert np.array_equal(g, g2) and np.array_equal(f, f2)
    assert np.array_equal(a.apply_accelerometer(sim.a_base, 1), b)
    assert mf.SensorNoise(a=1e-2).to_dict()["a"] == 1e-2
    with pytest.raises(mf.ParameterError, match="`a`"):
        mf.SensorNoise(a=-1.0)


# ---- one seeded detection test per set -----------------------------------------------


def _scenario(quake, kind, size, superstructure=None, seed=0):
    fault = None if kind is None else getattr(mf.Fault, kind)(
        delta_a=size, start=ONSET, end=ONSET + LENGTH)
    sim = mf.simulate(quake, fault=fault, superstructure=superstructure)
    noise = mf.SensorNoise(**NOISE, seed=seed)
    x, v, phi = noise.apply(sim)
    g, b, f = noise.accelerations(sim)
    return sim, {"x": x, "v": v, "phi": phi, "a_ground": g, "a_base": b, "a_floors": f}


def _found(res, kind, delay):
    code = {"stiffness": mf.Verdict.STIFFNESS, "damping": mf.Verdict.DAMPING}[kind]
    t = np.asarray(res.t)
    right = np.flatnonzero((t >= ONSET) & (np.asarray(res.verdict) == int(code)))
    return right.size > 0 and t[right[0]] - ONSET <= delay


def _size(res, kind):
    t = np.asarray(res.t)
    tail = (t > ONSET + 2.0) & (t < ONSET + LENGTH)
    est = np.asarray(res.stiffness if kind == "stiffness" else res.damping)[tail]
    return float(np.median(est[np.isfinite(est)]))


SETS = {
    "lab": (None, lambda t, m, ms: mf.detect(t, x=m["x"], phi=m["phi"]), DELAY, SIZE_ERROR),
    "building": (None, lambda t, m, ms: mf.detect(t, x=m["x"], a_base=m["a_base"],
                                                  a_ground=m["a_ground"]), DELAY, SIZE_ERROR),
    "building5": ("5", lambda t, m, ms: mf.detect(
        t, x=m["x"], a_base=m["a_base"], a_floors=m["a_floors"], a_ground=m["a_ground"],
        masses=ms), DELAY, SIZE_ERROR),
    # Accelerometers only, offline: the 1 s and 0.01.
    "accel_offline": (None, lambda t, m, ms: mf.detect(t, a_base=m["a_base"],
                                                       a_ground=m["a_ground"]), 1.0, 0.01),
}


@pytest.mark.parametrize("name", sorted(SETS))
@pytest.mark.parametrize("kind,size", [("stiffness", -0.1), ("damping", 0.1)])
def test_each_set_finds_and_sizes_a_fault(quake, name, kind, size):
    storeys, run, delay, size_error = SETS[name]
    s = mf.Superstructure.uniform() if storeys else None
    sim, m = _scenario(quake, kind, size, s, seed=11)
    res = run(sim.t, m, s.detector_masses() if s else None)
    assert _found(res, kind, delay), f"{name}: {kind} {size} not found within {delay} s"
    assert abs(_size(res, kind) - size) <= size_error
    if name != "accel_offline":
        # Accelerometers only raise false alarms at a measured rate (docs/sensors.md: the
        # double integration's error at the record's start); the others none.
        assert not [e for e in res.events if e.raised < ONSET], "false alarm before the fault"


@pytest.mark.parametrize("name", sorted(SETS))
def test_each_set_is_quiet_on_a_healthy_record(quake, name):
    storeys, run, _, _ = SETS[name]
    s = mf.Superstructure.uniform() if storeys else None
    sim, m = _scenario(quake, None, 0.0, s, seed=12)
    res = run(sim.t, m, s.detector_masses() if s else None)
    assert len(res.events) == 0


def test_the_paper_set_is_unchanged_by_keyword(quake):
    sim, m = _scenario(quake, "stiffness", -0.1, seed=1)
    a = mf.detect(sim.t, m["x"], m["v"], m["phi"])
    b = mf.detect(sim.t, x=m["x"], v=m["v"], phi=m["phi"])
    assert np.array_equal(a.stiffness, b.stiffness, equal_nan=True)
    assert np.array_equal(a.residual, b.residual)


# ---- the streaming monitor by channels -------------------------------------------------


def test_monitor_by_channels_equals_offline_and_checkpoints(quake):
    sim, m = _scenario(quake, "stiffness", -0.1, seed=2)
    offline = mf.detect(sim.t, x=m["x"], a_base=m["a_base"], a_ground=m["a_ground"])
    mon = mf.Monitor(dt=1e-3, channels=("x", "a_base", "a_ground"))
    assert mon.sensor_set == "building" and mon.lag == 20
    verdicts = []
    half = len(sim.t) // 2
    for k in range(len(sim.t)):
        if k == half:
            mon = pickle.loads(pickle.dumps(mon))
            assert mon.sensor_set == "building"
        step = mon.update(x=m["x"][k], a_base=m["a_base"][k], a_ground=m["a_ground"][k])
        if step is not None:
            verdicts.append(int(step.verdict))
    assert verdicts == [int(v) for v in np.asarray(offline.verdict)[: len(verdicts)]]


def test_lab_monitor_decides_lookahead_later():
    mon = mf.Monitor(dt=1e-3, channels=("x", "phi"))
    assert mon.sensor_set == "lab" and mon.lag == 40
    assert all(mon.update(x=0.0, phi=0.0) is None for _ in range(40))
    assert mon.update(x=0.0, phi=0.0) is not None


# ---- typed errors ----------------------------------------------------------------------


def test_channel_errors_are_typed(quake):
    sim, m = _scenario(quake, None, 0.0)
    t = sim.t
    with pytest.raises(mf.InputError, match="no sensor set"):
        mf.detect(t, x=m["x"])
    with pytest.raises(mf.InputError, match="no sensor set"):
        mf.detect(t, x=m["x"], phi=m["phi"], a_base=m["a_base"])
    with pytest.raises(mf.InputError, match="`a_ground`"):
        mf.detect(t, x=m["x"], a_base=m["a_base"], a_ground=m["a_ground"][:-1])
    with pytest.raises(mf.InputError, match="params.m"):
        mf.detect(t, x=m["x"], a_base=m["a_base"], a_ground=m["a_ground"],
                  a_floors=np.zeros((len(t), 1)), masses=[1e5, 1e5])
    with pytest.raises(mf.InputError, match="masses"):
        mf.detect(t, x=m["x"], a_base=m["a_base"], a_ground=m["a_ground"],
                  a_floors=np.zeros((len(t), 2)), masses=[1e5, 56e3])
    with pytest.raises(mf.InputError, match="a_floors"):
        mf.detect(t, x=m["x"], a_base=m["a_base"], a_ground=m["a_ground"],
                  a_floors=np.zeros(len(t)), masses=[1e5, 56e3])
    with pytest.raises(mf.ParameterError, match="lookahead"):
        mf.detect(t, x=m["x"], phi=m["phi"], lookahead=21)
    mon = mf.Monitor(dt=1e-3, channels=("x", "a_base", "a_ground"))
    with pytest.raises(mf.InputError, match="`a_ground`"):
        mon.update(x=0.0, a_base=0.0)
    with pytest.raises(mf.InputError, match="`phi`"):
        mon.update(x=0.0, a_base=0.0, a_ground=0.0, phi=1.0)
    with pytest.raises(mf.InputError, match="channels"):
        mf.Monitor(channels=("x", "q"))
    with pytest.raises(mf.InputError):
        mf.Superstructure(masses=[1.0, 2.0], stiffness=[1.0])
    with pytest.raises(mf.ParameterError, match="superstructure"):
        mf.simulate(quake, superstructure=mf.Superstructure(masses=[2e5], stiffness=[1e7]))


#: The channels each set takes, as docs/sensors.md lists them (the floors aside).
SET_CHANNELS = {
    "paper": ("x", "v", "phi"),
    "lab": ("x", "phi"),
    "building": ("x", "a_base", "a_ground"),
    "accelerometers": ("a_base", "a_ground"),
}
SCALAR_CHANNELS = ("x", "v", "phi", "a_base", "a_ground")


@pytest.mark.parametrize(("name", "given"), [(n, True) for n in sorted(SET_CHANNELS)]
                         + [("paper", False)])
def test_update_takes_exactly_the_channels_the_set_was_built_from(name, given):
    # The constructor's choice of set and update's per-sample check read one table
    # (SensorSet::takes): every channel of the set is needed, every other one refused,
    # by name, and nothing is taken in by a refused call. The paper's set without
    # `channels` is the monitor's fast path, checked alike.
    taken = SET_CHANNELS[name]
    mon = mf.Monitor(dt=1e-3, channels=taken if given else None)
    assert mon.sensor_set == name
    full = {c: 0.0 for c in taken}
    for missing in taken:
        with pytest.raises(mf.InputError, match=f"`{missing}`.*is missing"):
            mon.update(**{c: 0.0 for c in taken if c != missing})
    for extra in set(SCALAR_CHANNELS) - set(taken):
        with pytest.raises(mf.InputError, match=f"`{extra}`.*not a channel of"):
            mon.update(**full, **{extra: 0.0})
    with pytest.raises(mf.InputError, match="`a_floors`"):
        mon.update(**full, a_floors=[0.0])
    assert mon.samples_seen == 0
    assert mon.update(**full) is None  # taken in: warming up


def test_floor_accelerations_come_as_any_sequence_of_their_count():
    # a_floors is read straight into the front end's fixed array (no list per sample):
    # a list, a tuple and an array give the same decisions; a wrong count, a non-number
    # or a non-sequence is refused by name and nothing is taken in.
    masses = [1e5, 5.6e4]  # base slab + one storey: the paper's m = 1.56e5 kg
    make = lambda: mf.Monitor(dt=1e-3, channels=("x", "a_base", "a_ground", "a_floors"),  # noqa: E731
                              masses=masses)
    rng = np.random.default_rng(7)
    rows = rng.normal(size=(200, 4))
    outputs = []
    for kind in (list, tuple, np.asarray):
        mon = make()
        steps = [mon.update(x=r[0] * 1e-3, a_base=r[1], a_ground=r[2], a_floors=kind([r[3]]))
                 for r in rows]
        outputs.append([(s.residual, s.stiffness) for s in steps if s is not None])
    assert len(outputs[0]) == 200 - 20
    for other in outputs[1:]:
        np.testing.assert_array_equal(np.array(other), np.array(outputs[0]))
    mon = make()
    with pytest.raises(mf.InputError, match="`a_floors`.*has 2 values.*1 floors"):
        mon.update(x=0.0, a_base=0.0, a_ground=0.0, a_floors=[0.0, 0.0])
    with pytest.raises(mf.InputError, match="`a_floors`.*is missing"):
        mon.update(x=0.0, a_base=0.0, a_ground=0.0)
    with pytest.raises(TypeError, match="a_floors"):
        mon.update(x=0.0, a_base=0.0, a_ground=0.0, a_floors=["high"])
    with pytest.raises(TypeError):
        mon.update(x=0.0, a_base=0.0, a_ground=0.0, a_floors=0.5)
    assert mon.samples_seen == 0


def test_detect_forwards_every_option_of_the_compiled_detect(quake):
    # mf.detect declares only the sensor sets' keywords and forwards the others to
    # _core.detect: its signature (help, the docs) still lists every one with the
    # compiled default, a misspelt one is refused by name on either path, and an option
    # reaches the core on the sensor sets' path too.
    import inspect
    import pydoc

    core = inspect.signature(mf._core.detect).parameters
    shown = inspect.signature(mf.detect).parameters
    options = [n for n, p in core.items() if p.kind is p.KEYWORD_ONLY]
    assert {"memory", "stage", "baseline", "damper", "out"} <= set(options)
    for name in options:
        assert shown[name].kind is shown[name].KEYWORD_ONLY
        assert shown[name].default == core[name].default, name
    assert list(shown)[-6:] == ["a_base", "a_ground", "a_floors", "masses", "lookahead",
                                "drift"]
    text = pydoc.render_doc(mf.detect, renderer=pydoc.plaintext)
    assert "memory=0.3" in text and "drift: 'str' = 'offline'" in text
    sim, m = _scenario(quake, None, 0.0)
    for channels in ({"x": m["x"], "v": m["v"], "phi": m["phi"]}, {"x": m["x"], "phi": m["phi"]}):
        with pytest.raises(TypeError, match="memroy"):
            mf.detect(sim.t, memroy=1.0, **channels)
    lab = mf.detect(sim.t, x=m["x"], phi=m["phi"])
    longer = mf.detect(sim.t, x=m["x"], phi=m["phi"], memory=0.6)
    assert not np.array_equal(lab.stiffness, longer.stiffness, equal_nan=True)
