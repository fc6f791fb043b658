"""``out=`` of ``simulate`` and ``detect``: an earlier result written over in place.

Each test compares against a fresh call (whose bits the Rust tests pin against the
previous version, crates/mrfault-core/tests/bit_identity.rs): the reused result must hold
exactly the same bits in every column, in the same NumPy buffers it had before, and be
the object that is returned.
"""

from __future__ import annotations

from typing import Any

import mrfault as mf
import numpy as np
from fields import DETECTION_FIELDS, SIMULATION_FIELDS
from synthetic import el_centro_like

#: Every column of a Detection beyond the signals of tests/fields.py.
DECISION_FIELDS = ("smoothed_residual", "valid", "stiffness", "damping", "verdict", "alarm")

GM = el_centro_like(duration=8.0)
STIFFNESS = mf.Fault.stiffness(delta_a=-0.2, start=2.0, end=5.0)
DAMPING = mf.Fault.damping(delta_a=0.2, start=3.0)


def _bits(a: np.ndarray) -> bytes:
    """The array's bytes: equality of these is equality bit for bit (NaN included)."""
    return np.ascontiguousarray(a).tobytes()


def _pointers(result: Any, fields: tuple[str, ...]) -> dict[str, int]:
    return {name: getattr(result, name).ctypes.data for name in fields}


def _assert_same_bits(a: Any, b: Any, fields: tuple[str, ...]) -> None:
    for name in fields:
        assert _bits(getattr(a, name)) == _bits(getattr(b, name)), name


def test_simulate_out_rewrites_the_same_buffers_bit_for_bit() -> None:
    prev = mf.simulate(GM, fault=DAMPING)  # other values in every column but t
    arrays = {name: getattr(prev, name) for name in SIMULATION_FIELDS}
    pointers = _pointers(prev, SIMULATION_FIELDS)
    got = mf.simulate(GM, fault=STIFFNESS, out=prev)
    fresh = mf.simulate(GM, fault=STIFFNESS)
    assert got is prev
    _assert_same_bits(got, fresh, SIMULATION_FIELDS)
    assert _pointers(got, SIMULATION_FIELDS) == pointers
    for name, array in arrays.items():
        # The arrays handed out before are the ones written: they see the new run.
        assert getattr(got, name) is array
        assert np.shares_memory(array, getattr(got, name))
        assert _bits(array) == _bits(getattr(fresh, name))


def test_simulate_out_takes_another_grid_of_the_same_length() -> None:
    prev = mf.simulate(GM, dt=1e-3, duration=2.0)
    got = mf.simulate(GM, dt=2e-3, duration=4.0, out=prev)
    fresh = mf.simulate(GM, dt=2e-3, duration=4.0)
    _assert_same_bits(got, fresh, SIMULATION_FIELDS)
    assert repr(got) == repr(fresh)


def test_detect_out_rewrites_the_same_buffers_bit_for_bit() -> None:
    fields = DETECTION_FIELDS + DECISION_FIELDS
    healthy = mf.simulate(GM)
    faulty = mf.simulate(GM, fault=STIFFNESS)
    prev = mf.detect(healthy.t, healthy.x, healthy.v, healthy.phi)
    pointers = _pointers(prev, fields)
    events = prev.events
    got = mf.detect(faulty.t, faulty.x, faulty.v, faulty.phi, out=prev)
    fresh = mf.detect(faulty.t, faulty.x, faulty.v, faulty.phi)
    assert got is prev
    _assert_same_bits(got, fresh, fields)
    assert _pointers(got, fields) == pointers
    assert got.events is events  # the list object is refilled in place
    assert [repr(e) for e in got.events] == [repr(e) for e in fresh.events]
    assert len(fresh.events) > 0  # the stiffness fault is found: the list did change
    assert got.dropped == fresh.dropped == 0


def test_detect_out_with_dropouts_and_options() -> None:
    # The streaming window's repair path, and non-default decision options.
    sim = mf.simulate(GM, fault=DAMPING)
    v = sim.v.copy()
    v[[100, 101, 4000]] = np.nan
    options: dict[str, Any] = {"lag": 12, "memory": 0.5, "regression": "paper"}
    prev = mf.detect(sim.t, sim.x, sim.v, sim.phi)
    got = mf.detect(sim.t, sim.x, v, sim.phi, out=prev, **options)
    fresh = mf.detect(sim.t, sim.x, v, sim.phi, **options)
    _assert_same_bits(got, fresh, DETECTION_FIELDS + DECISION_FIELDS)
    assert got.dropped == fresh.dropped == 3


def test_an_error_leaves_the_result_usable() -> None:
    prev = mf.simulate(GM)
    try:
        mf.simulate(GM, duration=1.0, out=prev)
    except mf.InputError as e:
        assert e.name == "out"
    else:
        raise AssertionError("a length mismatch must raise")
    got = mf.simulate(GM, fault=STIFFNESS, out=prev)
    _assert_same_bits(got, mf.simulate(GM, fault=STIFFNESS), SIMULATION_FIELDS)
