"""``mrfault monitor`` with every sensor set (issue 22): the header names the channels,
the configuration may state the set and the floors' masses; a lab-set and a building
(floors) stream through stdin give the events a Monitor of that set gives on the same
samples; an accelerometer stream's trend keeps its accelerations; a SIGKILL and a replay
of a lab-set stream give the uninterrupted events; a header that names no set, or not the
configured one, is refused with the sets listed.
"""

from __future__ import annotations

import io
import logging
import signal
import sqlite3
import subprocess
import threading
import time
from pathlib import Path

import mrfault as mf
import numpy as np
import pytest
from mrfault.service import MonitorConfig, MonitorRunner, Store
from mrfault.service.config import ConfigError, load_toml
from mrfault.service.sources import StdinSource
from service_support import (
    DT,
    FAULT,
    T0,
    events_table,
    open_event_in,
    run_to_end,
    service_command,
)
from synthetic import el_centro_like

#: Lines per write and pause when a test paces the stream (as tests/test_service.py).
CHUNK, PAUSE = 250, 0.01
#: Sensor noise (seeded) of the issue's targets: LVDT 0.1 mm, load cell 1 kN,
#: accelerometers 0.01 m/s^2 rms.
NOISE = {"x": 1e-4, "phi": 1e3, "a": 1e-2}


@pytest.fixture(scope="module")
def building() -> dict[str, np.ndarray]:
    """A seeded El Centro-like quake on the five-storey building with a stiffness fault
    of the paper's size on [4, 9) s: every channel, at 1 kHz, time stamps from T0."""
    storeys = mf.Superstructure.uniform()
    sim = mf.simulate(
        el_centro_like(seed=31, duration=14.0),
        fault=mf.Fault.stiffness(*FAULT),
        superstructure=storeys,
    )
    noise = mf.SensorNoise(**NOISE, seed=9)
    x, _, phi = noise.apply(sim)
    g, b, f = noise.accelerations(sim)
    return {
        "t": T0 + np.arange(len(x)) * DT, "x": x, "phi": phi, "a_base": b, "a_ground": g,
        "a_floors": f, "masses": np.asarray(storeys.detector_masses()),
    }


def _lines(header: list[str], columns: list[np.ndarray]) -> list[str]:
    table = np.column_stack(columns)
    return [",".join(header)] + [",".join(repr(float(v)) for v in row) for row in table]


def _expected(channels: tuple[str, ...], data: dict, masses=None) -> list[tuple]:
    """The events table a Monitor of `channels` gives on the whole record, in the
    stream's clock (the service's own rows: monitor, sensor, kind, start, raised, end)."""
    mon = mf.Monitor(dt=DT, channels=channels, masses=masses)
    res = mon.update_many(**{c: data[c] for c in channels})
    out = []
    for e in res.events:
        d = e.to_dict()
        end = None if d["end"] is None else T0 + d["end"]
        out.append(("default", None, d["kind"], T0 + d["start"], T0 + d["raised"], end))
    return out


def _lab_lines(building: dict) -> list[str]:
    # Any column order, a `seq` clock would do too; here `phi` first.
    return _lines(["phi", "t", "x"], [building["phi"], building["t"], building["x"]])


def test_a_lab_stream_gives_the_monitors_events(tmp_path: Path, building: dict) -> None:
    db = tmp_path / "m.sqlite"
    done = run_to_end(db, _lab_lines(building))
    assert b"the lab sensor set" in done.stderr, done.stderr.decode()
    got = [row[:6] for row in events_table(db)]
    expected = _expected(("x", "phi"), building)
    assert any(e[2] == "stiffness" for e in expected), expected
    # The times go through the service's grid (index * dt + T0): equal to within the
    # rounding of one addition, 1e-9 s at T0 = 1000 s.
    assert [r[:3] for r in got] == [e[:3] for e in expected]
    assert np.allclose(
        [r[3:5] for r in got], [e[3:5] for e in expected], rtol=0, atol=1e-9
    )


def test_a_building_stream_with_floors_gives_the_monitors_events(
    tmp_path: Path, building: dict
) -> None:
    db = tmp_path / "m.sqlite"
    header = ["t", "x", "a_base", "a_ground", *(f"a_floor{i + 1}" for i in range(5))]
    columns = [building[c] for c in ("t", "x", "a_base", "a_ground")]
    columns += list(building["a_floors"].T)
    masses = ",".join(repr(float(m)) for m in building["masses"])
    run_to_end(db, _lines(header, columns), "--channels", "x,a_base,a_ground", "--masses", masses)
    got = [row[:6] for row in events_table(db)]
    expected = _expected(
        ("x", "a_base", "a_ground", "a_floors"), building, masses=building["masses"]
    )
    assert any(e[2] == "stiffness" for e in expected), expected
    assert [r[:3] for r in got] == [e[:3] for e in expected]
    assert np.allclose([r[3:5] for r in got], [e[3:5] for e in expected], rtol=0, atol=1e-9)


def test_an_accelerometer_stream_keeps_its_accelerations_in_the_trend(
    tmp_path: Path, building: dict
) -> None:
    db = tmp_path / "m.sqlite"
    lines = _lines(["t", "a_base", "a_ground"], [building[c] for c in ("t", "a_base", "a_ground")])
    runner = MonitorRunner(MonitorConfig(), Store(db))
    runner.run(StdinSource(io.BytesIO(("\n".join(lines) + "\n").encode())), threading.Event())
    status = runner.status()
    assert status["sensor_set"] == "accelerometers"
    assert status["channels"] == ["a_base", "a_ground"]
    assert status["samples"] == len(building["t"]) and status["bad_lines"] == 0
    with sqlite3.connect(db) as con:
        x, v, phi, a_base, a_ground = con.execute(
            "SELECT count(x), count(v), count(phi), count(a_base), count(a_ground) FROM trend"
        ).fetchone()
    assert (x, v, phi) == (0, 0, 0) and a_base == a_ground > 100
    got = [row[:3] for row in events_table(db)]
    assert got == [e[:3] for e in _expected(("a_base", "a_ground"), building)]


def test_a_sigkill_and_a_replay_of_a_lab_stream_give_the_uninterrupted_events(
    tmp_path: Path, building: dict
) -> None:
    lines = _lab_lines(building)
    whole = tmp_path / "whole.sqlite"
    run_to_end(whole, lines)
    uninterrupted = events_table(whole)
    assert uninterrupted, "the lab stream raises no alarm"
    db = tmp_path / "m.sqlite"
    proc = subprocess.Popen(service_command(db), stdin=subprocess.PIPE, stderr=subprocess.PIPE)
    assert proc.stdin is not None
    for i in range(0, len(lines), CHUNK):
        proc.stdin.write(("\n".join(lines[i : i + CHUNK]) + "\n").encode())
        proc.stdin.flush()
        time.sleep(PAUSE)
        if open_event_in(db):
            break
    else:
        pytest.fail("the stream ended before an alarm opened")
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    done = run_to_end(db, lines)
    assert b"resuming after sample" in done.stderr, done.stderr.decode()
    assert events_table(db) == uninterrupted


@pytest.mark.parametrize(
    ("header", "channels", "says"),
    [
        ("t,x,v", None, "is no sensor set; the sets are"),
        ("t,x,a_ground", None, "(x, a_base, a_ground[, a_floors]) [building]"),
        ("t,x,v,phi", "x,phi", "names the paper set, this monitor runs the lab set"),
        ("t,x,a_base,a_ground,a_floor1", None, "1 floor columns"),
        ("t,x,phi,a_floor2", None, "unknown columns ['a_floor2']"),
    ],
)
def test_a_header_of_no_set_or_not_the_configured_one_is_refused(
    tmp_path: Path, caplog: pytest.LogCaptureFixture, header: str, channels: str | None, says: str
) -> None:
    runner = MonitorRunner(MonitorConfig(channels=channels), Store(tmp_path / "m.sqlite"))
    stream = f"{header}\n{T0!r},0.0,0.0,0.0\n".encode()
    with caplog.at_level(logging.WARNING, logger="mrfault.service"):
        runner.run(StdinSource(io.BytesIO(stream)), threading.Event())
    # The header, then the value line read with no header in force (taken as one).
    assert runner.parser.bad["bad header"] == 2
    assert says in caplog.text, caplog.text
    assert runner.status()["samples"] == 0


def test_the_toml_states_the_set_and_refuses_a_bad_one(tmp_path: Path, building: dict) -> None:
    masses = ", ".join(repr(float(m)) for m in building["masses"])
    good = tmp_path / "good.toml"
    good.write_text(
        f'db = "{tmp_path / "m.sqlite"}"\n[[monitor]]\nchannels = "x,a_base,a_ground"\n'
        f"masses = [{masses}]\n"
    )
    cfg = load_toml(str(good))
    cfg.check()
    assert cfg.monitors[0].masses == list(building["masses"])
    bad = tmp_path / "bad.toml"
    bad.write_text('[[monitor]]\nchannels = "x,v"\n')
    with pytest.raises(ConfigError, match="is no sensor set"):
        load_toml(str(bad)).check()
    floors = tmp_path / "floors.toml"
    floors.write_text('[[monitor]]\nchannels = "x,phi"\nmasses = [1e5, 56e3]\n')
    with pytest.raises(ConfigError, match="masses"):
        load_toml(str(floors)).check()
