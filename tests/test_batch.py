"""The batch calls ``simulate_many`` and ``detect_many``: the same results as one call per
scenario, bit for bit and in order, whatever the thread count; errors that name the failing
scenario; the GIL released; no Python objects per sample; and the streaming detector's
size."""

from __future__ import annotations

import gc
import inspect
import re
import sys
import threading
import time
import tracemalloc
from typing import Callable

import mrfault as mf
import numpy as np
import pytest
from fields import DETECTION_FIELDS as DET_FIELDS
from fields import SIMULATION_FIELDS as SIM_FIELDS
from synthetic import el_centro_like

#: The streaming detector's budget (performance issue, item 4).
DETECTOR_BYTES_MAX = 4096
#: Python-side allocations of one `simulate_many` call over 20 scenarios [bytes]: the list,
#: 20 Simulation objects and 140 NumPy array headers with their buffer owners (measured
#: ~28 KiB, the same for 2 s and 20 s records). The samples themselves are 2.2 MB and
#: 22 MB: a per-sample Python object, or a copy made by NumPy, would show far above this.
TRACED_BYTES_MAX = 64 << 10


@pytest.fixture(scope="module")
def record() -> mf.GroundMotion:
    return el_centro_like(duration=12.0)


@pytest.fixture(scope="module")
def other_record() -> mf.GroundMotion:
    return el_centro_like(seed=1979, duration=8.0, dt=0.01)


def mixed_scenarios(record: mf.GroundMotion, other: mf.GroundMotion) -> dict:
    """Six scenarios over two records, three plants and every kind of fault."""
    soft = mf.IsolatorParams(kappa=4e6, alpha0=0.5)
    light = mf.IsolatorParams(m=120e3, c=1.5e4)
    paper = mf.IsolatorParams()
    return {
        "ground_motions": [record, other, record, other, record, record],
        "params": [paper, soft, light, paper, soft, light],
        "faults": [
            None,
            mf.Fault.stiffness(delta_a=-0.2, start=2.0, end=5.0),
            mf.Fault.damping(delta_a=0.2, start=1.0, end=4.0),
            mf.Fault.stiffness(profile=([0.0, 3.0, 6.0], [0.0, -0.3, 0.0])),
            mf.Fault.damping(delta_a=0.1, start=3.0),  # to the end
            None,
        ],
    }


def assert_same(a: object, b: object, fields: tuple[str, ...]) -> None:
    for name in fields:
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype and x.shape == y.shape, name
        # Bit for bit: compare the bytes, so that -0.0 != 0.0 and NaN == NaN would show.
        assert x.tobytes() == y.tobytes(), name


# --------------------------------------------------------------------------------------
# The same results as one call per scenario
# --------------------------------------------------------------------------------------


def test_simulate_many_is_simulate_per_scenario(record, other_record) -> None:
    sc = mixed_scenarios(record, other_record)
    sims = mf.simulate_many(sc["ground_motions"], params=sc["params"], faults=sc["faults"])
    assert isinstance(sims, list) and len(sims) == len(sc["faults"])
    for gm, p, f, sim in zip(sc["ground_motions"], sc["params"], sc["faults"], sims):
        assert_same(sim, mf.simulate(gm, params=p, fault=f), SIM_FIELDS)


def test_simulate_many_shares_single_arguments(record) -> None:
    p = mf.IsolatorParams(alpha0=0.5)
    f = mf.Fault.stiffness(delta_a=-0.2, start=1.0, end=2.0)
    sims = mf.simulate_many([record] * 3, params=p, faults=f, dt=2e-3, duration=4.0)
    single = mf.simulate(record, params=p, fault=f, dt=2e-3, duration=4.0)
    for sim in sims:
        assert_same(sim, single, SIM_FIELDS)
    healthy = mf.simulate_many([record], duration=4.0)
    assert_same(healthy[0], mf.simulate(record, duration=4.0), SIM_FIELDS)


def test_detect_many_is_detect_per_scenario(record, other_record) -> None:
    sc = mixed_scenarios(record, other_record)
    sims = mf.simulate_many(sc["ground_motions"], params=sc["params"], faults=sc["faults"])
    gains = [mf.DetectorGains(k1=300.0 + 20.0 * i, K=10.0 + i) for i in range(len(sims))]
    # Items may be Simulations or (t, x, v, phi) tuples, mixed.
    items = [s if i % 2 else (s.t, s.x, s.v, s.phi) for i, s in enumerate(sims)]
    dets = mf.detect_many(items, params=sc["params"], gains=gains)
    assert isinstance(dets, list) and len(dets) == len(sims)
    for s, p, g, det in zip(sims, sc["params"], gains, dets):
        assert_same(det, mf.detect(s.t, s.x, s.v, s.phi, params=p, gains=g), DET_FIELDS)
    # One params/gains for all, and the defaults.
    one = mf.detect_many(sims[:2], params=sc["params"][0], gains=gains[0])
    for s, det in zip(sims[:2], one):
        ref = mf.detect(s.t, s.x, s.v, s.phi, params=sc["params"][0], gains=gains[0])
        assert_same(det, ref, DET_FIELDS)
    s = sims[0]
    assert_same(mf.detect_many([s])[0], mf.detect(s.t, s.x, s.v, s.phi), DET_FIELDS)


def test_tuples_take_any_array_like(record) -> None:
    sim = mf.simulate(record, duration=1.0)
    as_lists = (sim.t.tolist(), sim.x.tolist(), sim.v.tolist(), sim.phi.tolist())
    strided = tuple(np.repeat(a, 2)[::2] for a in (sim.t, sim.x, sim.v, sim.phi))
    a, b, c = mf.detect_many([sim, as_lists, list(strided)])
    assert_same(a, b, DET_FIELDS)
    assert_same(a, c, DET_FIELDS)


@pytest.mark.parametrize("threads", [1, 2, 3])
def test_results_do_not_depend_on_the_thread_count(record, other_record, threads) -> None:
    sc = mixed_scenarios(record, other_record)
    default = mf.simulate_many(sc["ground_motions"], params=sc["params"], faults=sc["faults"])
    sims = mf.simulate_many(
        sc["ground_motions"], params=sc["params"], faults=sc["faults"], threads=threads
    )
    for a, b in zip(default, sims):
        assert_same(a, b, SIM_FIELDS)
    dets_default = mf.detect_many(sims, params=sc["params"])
    dets = mf.detect_many(sims, params=sc["params"], threads=threads)
    for a, b in zip(dets_default, dets):
        assert_same(a, b, DET_FIELDS)


def test_empty_batches() -> None:
    assert mf.simulate_many([]) == []
    assert mf.detect_many([]) == []
    assert mf.simulate_many(iter(()), threads=1) == []


# --------------------------------------------------------------------------------------
# Errors
# --------------------------------------------------------------------------------------


def test_a_diverging_scenario_is_named_by_its_index(record) -> None:
    # A large negative damping fault cancels the viscous damping: the plant diverges.
    bad = mf.Fault.damping(delta_a=-50.0, start=0.5, end=4.0)
    with pytest.raises(mf.SimulationDiverged) as single:
        mf.simulate(record, fault=bad)
    faults = [None, None, None, bad, None, bad]
    with pytest.raises(mf.SimulationDiverged) as batch:
        mf.simulate_many([record] * len(faults), faults=faults, threads=2)
    # The first failing scenario, its message and time kept, its class and bases too.
    assert str(batch.value) == f"scenario 3: {single.value}"
    assert batch.value.time == single.value.time
    assert isinstance(batch.value, RuntimeError)


def test_detect_many_names_the_failing_scenario(record) -> None:
    sims = mf.simulate_many([record] * 3, duration=2.0)
    s = sims[1]
    x = np.full_like(s.x, np.nan)  # all dropouts: one alone would be bridged
    items = [sims[0], (s.t, x, s.v, s.phi), sims[2]]
    with pytest.raises(mf.InputError, match=r"^scenario 1: input `x` is invalid: element 0"):
        mf.detect_many(items)
    with pytest.raises(mf.InputError, match=r"^scenario 2: input `phi` .* length"):
        mf.detect_many([sims[0], sims[1], (s.t, s.x, s.v, s.phi[:-1])])
    with pytest.raises(TypeError, match=r"^scenario 0: `v` must be a 1-D array"):
        mf.detect_many([(s.t, s.x, ["a"] * len(s), s.phi)])
    # A glitch of 10^6 m in scenario 2 only drives its healthy model past the bound.
    glitched = s.x.copy()
    glitched[500] = 1e6
    items = [sims[0], sims[1], (s.t, glitched, s.v, s.phi)]
    with pytest.raises(mf.SimulationDiverged, match=r"^scenario 2: ") as err:
        mf.detect_many(items)
    assert np.isfinite(err.value.time)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"params": [mf.IsolatorParams()] * 3}, "params"),
        ({"faults": [None]}, "faults"),
        ({"faults": []}, "faults"),
    ],
)
def test_a_sequence_of_the_wrong_length_is_an_input_error(record, kwargs, name) -> None:
    with pytest.raises(mf.InputError, match=rf"`{name}` .* length \d+ for 2 scenarios"):
        mf.simulate_many([record, record], **kwargs)


def test_detect_many_sequence_lengths(record) -> None:
    sims = mf.simulate_many([record] * 2, duration=1.0)
    with pytest.raises(mf.InputError, match=r"`gains` .* length 3 for 2 scenarios"):
        mf.detect_many(sims, gains=[mf.DetectorGains()] * 3)
    with pytest.raises(mf.InputError, match=r"`params` .* length 1 for 2 scenarios"):
        mf.detect_many(sims, params=[mf.IsolatorParams()])


@pytest.mark.parametrize("threads", [0, -1, 1025, 10**30])
def test_threads_out_of_range(record, threads) -> None:
    with pytest.raises(mf.ParameterError, match="`threads`"):
        mf.simulate_many([record], threads=threads)
    with pytest.raises(mf.ParameterError, match="`threads`"):
        mf.detect_many([], threads=threads)


@pytest.mark.parametrize(
    ("call", "pattern"),
    [
        (lambda r: mf.simulate_many(r), "`ground_motions` must be a sequence .* one GroundMotion"),
        (lambda r: mf.simulate_many(3), "`ground_motions` must be a sequence"),
        (lambda r: mf.simulate_many([r, 1.0]), r"`ground_motions\[1\]` must be a GroundMotion"),
        (lambda r: mf.simulate_many([r], params=1.0), "`params` must be one IsolatorParams"),
        (lambda r: mf.simulate_many([r], params=[None]), r"`params\[0\]` must be of type"),
        (lambda r: mf.simulate_many([r], faults=["x"]), r"`faults\[0\]` must be of type Fault"),
        (lambda r: mf.simulate_many([r], threads=1.5), "integer"),
        (lambda r: mf.detect_many(mf.simulate(r)), "one Simulation"),
        (lambda r: mf.detect_many([1.0]), r"`simulations_or_tuples\[0\]` must be a Simulation"),
        (lambda r: mf.detect_many([(r.t, r.t)]), "tuple of 2 items"),
        (lambda r: mf.detect_many(["abcd"]), "got str"),
        (lambda r: mf.detect_many([], gains=mf.IsolatorParams()), "`gains` must be one"),
    ],
)
def test_wrong_types_are_type_errors_naming_the_argument(record, call, pattern) -> None:
    with pytest.raises(TypeError, match=pattern):
        call(record)


# --------------------------------------------------------------------------------------
# The GIL is released during the batch
# --------------------------------------------------------------------------------------

#: As in test_api.py: a short switch interval, so that a thread holding the GIL inside a
#: native call leaves the counter at most ~2 intervals of the call.
SWITCH_INTERVAL = 1e-4


def _concurrent_fraction(call: Callable[[], object]) -> float:
    """Run `call` in a thread while the main thread counts; the counter's progress during
    the call as a fraction of its solo rate."""
    count = 0
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < 0.1:
        count += 1
    rate = count / (time.perf_counter() - t0)

    done = threading.Event()
    window: dict[str, float] = {}

    def worker() -> None:
        t1 = time.perf_counter()
        call()
        window["time"] = time.perf_counter() - t1
        done.set()

    thread = threading.Thread(target=worker)
    count = 0
    thread.start()
    while not done.is_set():
        count += 1
        time.perf_counter()  # the same work per count as in the calibration
    thread.join()
    assert window["time"] > 200 * SWITCH_INTERVAL, "call too short to judge"
    return count / (rate * window["time"])


@pytest.mark.parametrize("function", ["simulate_many", "detect_many"])
def test_the_gil_is_released(record, function) -> None:
    sims = mf.simulate_many([record] * 4, duration=120.0)
    calls: dict[str, Callable[[], object]] = {
        "simulate_many": lambda: mf.simulate_many([record] * 4, duration=120.0, threads=1),
        "detect_many": lambda: mf.detect_many(sims, threads=1),
    }
    previous = sys.getswitchinterval()
    sys.setswitchinterval(SWITCH_INTERVAL)
    try:
        fraction = _concurrent_fraction(calls[function])
    finally:
        sys.setswitchinterval(previous)
    # On one worker thread, the counter has the other core: released, it runs through the
    # call at a good part of its solo rate; held, for about 2 switch intervals only.
    assert fraction > 0.1


# --------------------------------------------------------------------------------------
# Memory (performance issue, item 4)
# --------------------------------------------------------------------------------------


def test_simulate_many_makes_no_python_objects_per_sample(record) -> None:
    """tracemalloc sees only what Python allocates. The output arrays are the core's
    buffers handed to NumPy without a copy (NumPy does not trace memory it did not
    allocate), so what it sees is the wrapper objects: the list, the Simulations and the
    array headers, a bound independent of the record length. A per-sample Python object
    or a copy of the samples into NumPy-owned memory would exceed it at once."""
    faults = [mf.Fault.stiffness(delta_a=-0.01 * i, start=1.0, end=3.0) for i in range(20)]
    peaks = {}
    for duration in (2.0, 20.0):
        mf.simulate_many([record] * 2, faults=faults[:2], duration=duration)  # warm-up
        gc.collect()
        tracemalloc.start()
        try:
            sims = mf.simulate_many([record] * 20, faults=faults, duration=duration)
            peaks[duration] = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
        sample_bytes = sum(getattr(s, name).nbytes for s in sims for name in SIM_FIELDS)
        assert sample_bytes > 30 * TRACED_BYTES_MAX
        assert all(not getattr(s, name).flags.owndata for s in sims for name in SIM_FIELDS)
        del sims
    assert max(peaks.values()) < TRACED_BYTES_MAX, peaks


def test_a_detector_holds_at_most_4_kib() -> None:
    det = mf.Detector()
    size = det.__sizeof__()
    # The whole object: header + borrow flag + the core Detector, which owns no heap.
    assert size == type(det).__basicsize__
    assert size <= DETECTOR_BYTES_MAX
    assert sys.getsizeof(det) <= DETECTOR_BYTES_MAX + 64  # + the GC header
    det.update_many(np.zeros(5000), np.zeros(5000), np.zeros(5000))
    assert det.__sizeof__() == size  # nothing grows with the samples seen


# --------------------------------------------------------------------------------------
# Documentation
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize("function", [mf.simulate_many, mf.detect_many])
def test_docstrings_state_the_maths_and_every_parameter(function) -> None:
    doc = inspect.getdoc(function) or ""
    assert re.search(r"\(\d+\)", doc), "no equation number"
    assert "Parameters\n----------" in doc
    for name in inspect.signature(function).parameters:
        assert re.search(rf"^{name}\b.*:", doc, re.MULTILINE), name


def test_docstring_examples_run() -> None:
    import doctest

    finder, runner = doctest.DocTestFinder(), doctest.DocTestRunner()
    for function in (mf.simulate_many, mf.detect_many):
        for test in finder.find(function, function.__name__, globs={}):
            runner.run(test)
    failed, attempted = runner.summarize(verbose=False)
    assert attempted >= 8 and failed == 0
