"""What the service tests and benchmarks share: a seeded stream of samples as a DAQ
program would send it, the service run as a real process, its ``events`` table, and the
check that a needed system tool is there (a loud failure in CI, where
scripts/install-service-test-deps.sh must have installed it; a skip elsewhere).
"""

from __future__ import annotations

import json
import os
import shutil
import socket
import sqlite3
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request
from pathlib import Path
from typing import Any

import mrfault as mf
import numpy as np
import pytest
from synthetic import el_centro_like

#: Two quakes back to back (seeded El Centro-like records of 14 s at 1 kHz, each with a
#: stiffness fault of the paper's size on [4, 9) s): two alarms, one closed before the
#: other opens. Time stamps start at T0, as a DAQ clock would not start at 0.
QUAKE_DURATION = 14.0
FAULT = (-0.2, 4.0, 9.0)
T0 = 1000.0
DT = 1e-3


def quake_channels(seeds: tuple[int, ...] = (22, 23)) -> np.ndarray:
    """``(n, 4)`` rows ``t, x, v, phi`` of the quakes of `seeds` back to back."""
    fault = mf.Fault.stiffness(*FAULT)
    sims = [
        mf.simulate(el_centro_like(seed=s, duration=QUAKE_DURATION), fault=fault) for s in seeds
    ]
    x, v, phi = (np.concatenate([getattr(s, n) for s in sims]) for n in ("x", "v", "phi"))
    t = T0 + np.arange(len(x)) * DT
    return np.column_stack([t, x, v, phi])


def lines_of(rows: np.ndarray) -> list[str]:
    """The header and one line per row, values in shortest round-trip form."""
    return ["t,x,v,phi"] + [",".join(repr(float(v)) for v in row) for row in rows]


def service_command(db: Path, *extra: str) -> list[str]:
    """``mrfault monitor`` on `db` with a short checkpoint interval (so that a kill finds
    one), as a command line of this interpreter."""
    return [
        sys.executable,
        "-m",
        "mrfault.cli",
        "monitor",
        "--db",
        str(db),
        "--checkpoint-every",
        "0.05",
        *extra,
    ]


def events_table(db: Path) -> list[tuple[object, ...]]:
    """Every row of the ``events`` table, in a fixed order."""
    with sqlite3.connect(db) as con:
        return con.execute(
            'SELECT monitor, sensor, kind, start, raised, "end", delta_a, ci_low, ci_high '
            "FROM events ORDER BY monitor, start"
        ).fetchall()


def open_event_in(db: Path) -> bool:
    """Whether the database holds an open event (read while the service writes)."""
    if not db.exists():
        return False
    try:
        with sqlite3.connect(db, timeout=1.0) as con:
            return bool(
                con.execute('SELECT count(*) FROM events WHERE "end" IS NULL').fetchone()[0]
            )
    except sqlite3.OperationalError:
        return False


def feed(proc: subprocess.Popen[bytes], lines: list[str], chunk: int, pause: float) -> None:
    """Write `lines` to the service's stdin, `chunk` at a time with `pause` seconds
    between chunks (a DAQ faster than real time)."""
    assert proc.stdin is not None
    for i in range(0, len(lines), chunk):
        proc.stdin.write(("\n".join(lines[i : i + chunk]) + "\n").encode())
        proc.stdin.flush()
        time.sleep(pause)


def run_to_end(
    db: Path, lines: list[str], *extra: str, timeout: float = 120.0
) -> subprocess.CompletedProcess[bytes]:
    """The service fed `lines` whole on stdin, to its end."""
    return subprocess.run(
        service_command(db, *extra),
        input=("\n".join(lines) + "\n").encode(),
        capture_output=True,
        timeout=timeout,
        check=True,
    )


def require_tool(name: str) -> str:
    """The path of system tool `name`; a failure in CI (the test command's script
    installs it), a skip on a developer's machine without it."""
    path = shutil.which(name) or (
        f"/usr/sbin/{name}" if Path(f"/usr/sbin/{name}").exists() else None
    )
    if path is None:
        message = f"{name} is not installed: run scripts/install-service-test-deps.sh"
        if os.environ.get("CI") == "true":
            pytest.fail(message)
        pytest.skip(message)
    return path


def require_module(name: str) -> None:
    """Python module `name` (from the ``service`` extra), loudly in CI."""
    try:
        __import__(name)
    except ImportError:
        message = f'{name} is not installed: pip install ".[test]"'
        if os.environ.get("CI") == "true":
            pytest.fail(message)
        pytest.skip(message)


#: Lines per write and pause of :class:`Service`'s feeder: 100 samples every 20 ms, 5
#: times real time at 1 kHz, so the 4 s before the first fault's alarm take about a second.
CHUNK, PAUSE = 100, 0.02


def free_port() -> int:
    """A TCP port free on localhost now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def get(url: str, token: str | None = None, context: Any = None) -> tuple[int, bytes]:
    """``GET url``: the status and the body (also of an error status)."""
    request = urllib.request.Request(url)
    if token:
        request.add_header("Authorization", f"Bearer {token}")
    try:
        with urllib.request.urlopen(request, timeout=5, context=context) as reply:
            return reply.status, reply.read()
    except urllib.error.HTTPError as exc:
        return exc.code, exc.read()


def wait_for(predicate: Any, timeout: float, what: str) -> None:
    """Poll `predicate` until true (an OSError or ValueError counts as not yet)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            if predicate():
                return
        except (OSError, ValueError):
            pass
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {what}")


class Service:
    """``mrfault monitor --http`` on `tmp`/m.sqlite, fed `lines` by a thread at a DAQ's
    pace once ``thread`` is started (``go`` pauses and resumes it)."""

    def __init__(self, tmp: Path, lines: list[str], *extra: str) -> None:
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.db = tmp / "m.sqlite"
        self.proc = subprocess.Popen(
            service_command(self.db, "--http", f"127.0.0.1:{self.port}", *extra),
            stdin=subprocess.PIPE,
            stderr=subprocess.PIPE,
        )
        self.lines = lines
        self.fed = 0
        self.go = threading.Event()
        self.go.set()
        self.thread = threading.Thread(target=self._feed, daemon=True)

    def _feed(self) -> None:
        for i in range(0, len(self.lines), CHUNK):
            self.go.wait()
            self.write(self.lines[i : i + CHUNK])
            self.fed = i + CHUNK
            time.sleep(PAUSE)

    def write(self, lines: list[str]) -> None:
        """Send `lines` now."""
        assert self.proc.stdin is not None
        self.proc.stdin.write(("\n".join(lines) + "\n").encode())
        self.proc.stdin.flush()

    def health(self) -> dict[str, Any]:
        _, body = get(self.url + "/healthz")
        return json.loads(body)

    def close(self) -> bytes:
        """Feed the rest, end stdin, wait; returns the service's log."""
        self.go.set()
        if not self.thread.is_alive() and self.fed == 0:
            self.thread.start()
        self.thread.join(60)
        assert self.proc.stdin is not None
        self.proc.stdin.close()
        self.proc.wait(60)
        assert self.proc.stderr is not None
        return self.proc.stderr.read()


def chromium_browser(size: tuple[int, int] = (1400, 900)) -> Any:
    """Headless Debian chromium driven by Selenium through the system chromedriver
    (required: a failure in CI, a skip elsewhere)."""
    require_module("selenium")
    chromium = require_tool("chromium")
    driver_path = require_tool("chromedriver")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service as DriverService

    options = webdriver.ChromeOptions()
    options.binary_location = chromium
    for flag in (
        "--headless=new",
        "--no-sandbox",
        "--disable-dev-shm-usage",
        f"--window-size={size[0]},{size[1]}",
    ):
        options.add_argument(flag)
    return webdriver.Chrome(service=DriverService(driver_path), options=options)


def badge_text(browser: Any) -> str:
    """The text of the dashboard's first state badge ("" until the page has drawn its
    first monitor: the badges are made on the stream's first message)."""
    from selenium.webdriver.common.by import By

    badges = browser.find_elements(By.CSS_SELECTOR, ".badge")
    return str(badges[0].text) if badges else ""


def race_to_the_alarm(service: Service, browser: Any, timeout: float = 60.0) -> float:
    """Start feeding `service` and return how long after the service's ``/healthz`` said
    "alarm" the page's badge did (seconds; both polled every 20 ms)."""
    decided = shown = None
    deadline = time.monotonic() + timeout
    while (decided is None or shown is None) and time.monotonic() < deadline:
        now = time.monotonic()
        if decided is None and service.health()["monitors"][0]["state"] == "alarm":
            decided = now
        if shown is None and badge_text(browser).startswith("ALARM"):
            shown = now
        time.sleep(0.02)
    assert decided is not None and shown is not None, f"no alarm within {timeout} s"
    return shown - decided


class DecidedEventsOnly:
    """A stand-in for a Monitor's block result that decided no sample and reports only
    the events that changed (tests that drive ``MonitorRunner._decide`` with a stand-in
    Monitor)."""

    t = smoothed_residual = stiffness = damping = verdict = np.empty(0)

    def __init__(self, events: list[object]) -> None:
        self.events = events

    def __len__(self) -> int:
        return 0
