"""The UKF peers of ``benches/eval_peers.py`` (``benches/mrbench/ukf_peer.py``).

The peers track the Bouc-Wen amplitude A; a stiffness fault of mrfault turns A into
A + dA (docs/method.md §2, eq (7)). On noise-free data from mrfault's own plant (a separate
implementation: the Rust RK4 at 1 kHz) with a known stiffness step, each filter must stay at
the nominal A before the step and settle on A + dA after it. A peer that put the fault
elsewhere in the law, scaled ``w`` or ``w_hat`` wrongly (kappa 5 % off moves dA_hat by
0.12), dropped a term of the plant or fed the wrong stage inputs fails one of the two.
(The shaking here stays near the linear range, ``|w| < 0.15``, where the Bouc-Wen shape
parameters barely matter: a 10 % error in ``lam`` goes unseen.)
The decision rule is checked against hand-made estimates whose verdicts follow from the
rule's definition. filterpy is slow (hundreds of µs per sample), so the record is 4.5 s
at 200 Hz: 900 samples per filter.

The peers live in the repository's ``benches/`` folder, put on ``sys.path`` here.
"""

from __future__ import annotations

import importlib
import sys
from pathlib import Path

import mrfault as mf
import numpy as np
import pytest
from synthetic import el_centro_like

pytest.importorskip("filterpy")

BENCHES = Path(__file__).resolve().parents[1] / "benches"
if str(BENCHES) not in sys.path:
    sys.path.insert(0, str(BENCHES))
peer = importlib.import_module("mrbench.ukf_peer")

SEED = 11
DURATION = 4.5  # s of the synthetic record (its shaking builds up over the first 2 s)
ONSET = 2.5  # s: the building has moved enough (determined) from 1.3 s
DELTA_A = -0.1
EVERY = 5  # 200 Hz from the 1 kHz simulation
SETTLE = 0.5  # s after the onset before the estimate is judged

# The (x, v, w, A) filter has the plant's own model and the true ground acceleration: its
# only error is one RK4 step of 5 ms against the plant's five of 1 ms (measured 2e-7 in
# |dA_hat - dA|). 1e-3 is 4 % of mrfault's threshold and 1 % of the fault.
PLANT_TOL = 1e-3
# The (w, A) filter takes the measured velocity as linear between samples, which the
# plant's is not; at 200 Hz that costs up to 1.6e-3 of |dA_hat| before the onset and
# 4e-4 after it (measured). 5e-3 is a fifth of the threshold.
BOUC_WEN_TOL = 5e-3


@pytest.fixture(scope="module")
def stiffness_step():
    gm = el_centro_like(seed=SEED, duration=DURATION)
    fault = mf.Fault.stiffness(delta_a=DELTA_A, start=ONSET, end=DURATION + 1.0)
    sim = mf.simulate(gm, fault=fault, dt=1e-3)
    t, x, v, phi = (np.asarray(a)[::EVERY] for a in (sim.t, sim.x, sim.v, sim.phi))
    return gm, t, x, v, phi


def _check_tracks(t, v, estimate, tol):
    moving = peer.determined(t, v)
    before = moving & (t < ONSET)
    after = t >= ONSET + SETTLE
    assert before.sum() > 100, "the record must be determined for a while before the onset"
    assert np.all(np.isfinite(estimate))
    assert np.max(np.abs(estimate[before])) < tol, "healthy: stays at the nominal A"
    assert np.max(np.abs(estimate[after] - DELTA_A)) < tol, "faulty: settles on A + dA"


def test_plant_ukf_follows_a_stiffness_step(stiffness_step):
    gm, t, x, v, phi = stiffness_step
    ukf = peer.PlantUKF(dt=float(t[1] - t[0]))
    estimate = ukf.run(t, x, v, phi, np.asarray(gm.accel), gm.dt)
    _check_tracks(t, v, estimate, PLANT_TOL)


def test_bouc_wen_ukf_follows_a_stiffness_step(stiffness_step):
    _, t, x, v, phi = stiffness_step
    estimate = peer.BoucWenUKF(dt=float(t[1] - t[0])).run(t, x, v, phi)
    _check_tracks(t, v, estimate, BOUC_WEN_TOL)


def test_decide_applies_debounce_and_warm_up():
    dt = 1e-3
    t = np.arange(4000) * dt
    v = np.where(t < 1.0, 0.0, 0.1)  # at rest for 1 s: no verdict until 1.5 s
    estimate = np.zeros_like(t)
    spans = {"at rest": (0.2, 0.6), "warming up": (1.0, 1.4), "blip": (2.0, 2.05),
             "fault": (3.0, 3.3)}
    for first, stop in spans.values():
        estimate[(t >= first - dt / 2) & (t < stop - dt / 2)] = -0.05
    res = peer.decide(t, estimate, v)
    # Only the fault lasts past the 0.1 s debounce after the warm-up.
    assert len(res.events) == 1
    event = res.events[0]
    assert event.start == pytest.approx(3.0)
    assert event.end == pytest.approx(3.3)
    assert event.delta_a == pytest.approx(-0.05)
    on = np.flatnonzero(res.verdict)
    # Raised at the debounce's last sample (0.1 s of exceedance), cleared at the end.
    assert t[on[0]] == pytest.approx(3.0 + peer.DEFAULT_CONFIRM - dt)
    assert t[on[-1]] == pytest.approx(3.3 - dt)
    assert np.all(res.verdict[on] == int(mf.Verdict.STIFFNESS))
    assert np.all(np.isnan(res.damping))
