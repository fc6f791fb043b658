"""``Monitor.set_thresholds``: thresholds changed in place keep the state and an open
alarm (an operator reloading them during an aftershock), are the same as building the
monitor with them, go into checkpoints and pickles, and a bad one is refused by name."""

from __future__ import annotations

import pickle
import re

import mrfault as mf
import numpy as np
import pytest
from synthetic import el_centro_like

#: Thresholds the monitor is built with and those reloaded: both well below the paper's
#: fault of dA = -0.2, so its alarm stays raised across the change.
BUILT = (0.025, 0.025)
RELOADED = (0.03, 0.035)


@pytest.fixture(scope="module")
def sim() -> mf.Simulation:
    fault = mf.Fault.stiffness(-0.2, 4.0, 9.0)
    return mf.simulate(el_centro_like(seed=22, duration=12.0), fault=fault)


def steps(mon: mf.Monitor, sim: mf.Simulation, part: slice) -> np.ndarray:
    res = mon.update_many(sim.x[part], sim.v[part], sim.phi[part])
    return np.column_stack([res.t, res.residual, res.stiffness, res.damping, res.verdict])


def test_an_open_alarm_survives_the_change_and_pickles_keep_it(sim: mf.Simulation) -> None:
    mon = mf.Monitor(threshold=BUILT)
    k = 0
    while not (mon.events and mon.events[-1].end is None):
        mon.update(sim.x[k], sim.v[k], sim.phi[k])
        k += 1
    open_alarm, seen = mon.events[-1], mon.samples_seen
    mon.set_thresholds({"stiffness": RELOADED[0], "damping": RELOADED[1]})
    assert mon.thresholds == RELOADED
    assert mon.samples_seen == seen and mon.events == [open_alarm]
    copy = pickle.loads(pickle.dumps(mon))
    assert copy.thresholds == RELOADED and copy.events == [open_alarm]
    rest = slice(k, None)
    np.testing.assert_array_equal(steps(mon, sim, rest), steps(copy, sim, rest))
    (event,) = mon.events  # one event across the change: not closed, not reopened by it
    assert (event.start, event.raised, event.kind) == (
        open_alarm.start,
        open_alarm.raised,
        open_alarm.kind,
    )
    assert event.end is not None and copy.events == mon.events


@pytest.mark.parametrize("channels", [None, ("x", "phi")], ids=["paper", "lvdt-load-cell"])
def test_set_before_any_sample_equals_building_with_them(
    sim: mf.Simulation, channels: tuple[str, ...] | None
) -> None:
    if channels is None:
        built, changed = mf.Monitor(threshold=RELOADED), mf.Monitor(threshold=BUILT)
        a, b = steps(built, sim, slice(None)), None
        changed.set_thresholds(RELOADED)
        b = steps(changed, sim, slice(None))
    else:
        built = mf.Monitor(threshold=RELOADED, channels=channels)
        changed = mf.Monitor(threshold=BUILT, channels=channels)
        changed.set_thresholds(RELOADED)
        a = np.array([_row(built.update(x=x, phi=p)) for x, p in zip(sim.x, sim.phi)])
        b = np.array([_row(changed.update(x=x, phi=p)) for x, p in zip(sim.x, sim.phi)])
    np.testing.assert_array_equal(a, b)
    assert built.events == changed.events and changed.thresholds == RELOADED


def _row(step: mf.Step | None) -> list[float]:
    if step is None:
        return [np.nan] * 4
    return [step.t, step.residual, step.stiffness, step.damping]


def test_with_a_damper_too() -> None:
    mon = mf.Monitor(damper=mf.MRDamper(), threshold=BUILT)
    mon.set_thresholds(RELOADED)
    assert mon.thresholds == RELOADED
    assert mf.Monitor.from_bytes(mon.to_bytes()).thresholds == RELOADED


@pytest.mark.parametrize(
    ("bad", "name"),
    [
        (0.0, "threshold (stiffness)"),
        ((0.03, -1.0), "threshold (damping)"),
        ({"stiffness": float("nan"), "damping": 0.03}, "threshold (stiffness)"),
        ((0.03, float("inf")), "threshold (damping)"),
    ],
)
def test_a_bad_threshold_is_refused_by_name_and_changes_nothing(bad: object, name: str) -> None:
    mon = mf.Monitor(threshold=BUILT)
    with pytest.raises(mf.ParameterError, match=rf"`{re.escape(name)}`.*finite and > 0"):
        mon.set_thresholds(bad)
    assert mon.thresholds == BUILT


def test_the_wrong_kind_of_threshold_or_stage() -> None:
    with pytest.raises(TypeError, match="threshold"):
        mf.Monitor().set_thresholds("0.03")
    with pytest.raises(mf.ParameterError, match="likelihood ratio"):
        mf.Monitor(stage="glr").set_thresholds(0.03)
