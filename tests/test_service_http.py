"""The service's HTTP side, as a real process: ``/healthz`` and ``/metrics`` while it
runs, ``/api/events``, the token off localhost, and the live dashboard in a real browser
(Debian's ``chromium`` driven by Selenium through the system ``chromedriver``): the test
feeds a fault, waits until the page shows the alarm (within 1 s of the service deciding
it) and saves a screenshot, docs/dashboard-alarm.png.
"""

from __future__ import annotations

import json
import socket
import subprocess
import threading
import time
import urllib.error
import urllib.request
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from service_support import lines_of, quake_channels, require_module, require_tool, service_command

#: The alarm must be on the page within this long of the service having decided it
#: (issue 22's target: the dashboard shows it within 1 s).
SHOWN_WITHIN = 1.0
#: Lines per write and pause: 100 samples every 20 ms, 5 times real time at 1 kHz, so the
#: 4 s before the first fault's alarm take about a second.
CHUNK, PAUSE = 100, 0.02
SCREENSHOT = Path(__file__).resolve().parents[1] / "docs" / "dashboard-alarm.png"


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def get(url: str, token: str | None = None) -> tuple[int, bytes]:
    request = urllib.request.Request(url)
    if token:
        request.add_header("Authorization", f"Bearer {token}")
    try:
        with urllib.request.urlopen(request, timeout=5) as reply:
            return reply.status, reply.read()
    except urllib.error.HTTPError as exc:
        return exc.code, exc.read()


def wait_for(predicate: Any, timeout: float, what: str) -> None:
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
    """The service with its HTTP side, fed by a thread at a DAQ's pace."""

    def __init__(self, tmp: Path, lines: list[str], *extra: str) -> None:
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.proc = subprocess.Popen(
            service_command(tmp / "m.sqlite", "--http", f"127.0.0.1:{self.port}", *extra),
            stdin=subprocess.PIPE,
            stderr=subprocess.PIPE,
        )
        self.lines = lines
        self.fed = 0
        self.go = threading.Event()
        self.go.set()
        self.thread = threading.Thread(target=self._feed, daemon=True)

    def _feed(self) -> None:
        assert self.proc.stdin is not None
        for i in range(0, len(self.lines), CHUNK):
            self.go.wait()
            self.proc.stdin.write(("\n".join(self.lines[i : i + CHUNK]) + "\n").encode())
            self.proc.stdin.flush()
            self.fed = i + CHUNK
            time.sleep(PAUSE)

    def health(self) -> dict[str, Any]:
        status, body = get(self.url + "/healthz")
        return json.loads(body)

    def close(self) -> bytes:
        self.go.set()
        if not self.thread.is_alive() and self.fed == 0:
            self.thread.start()
        self.thread.join(60)
        assert self.proc.stdin is not None
        self.proc.stdin.close()
        self.proc.wait(60)
        assert self.proc.stderr is not None
        return self.proc.stderr.read()


@pytest.fixture(scope="module")
def lines() -> list[str]:
    # The first quake only (its fault on [4, 9) s), and 4 s of it more after.
    rows = quake_channels((22,))
    return lines_of(rows)


def test_healthz_metrics_events_and_the_dashboard_in_chromium(
    tmp_path: Path, lines: list[str]
) -> None:
    require_module("selenium")
    chromium = require_tool("chromium")
    driver_path = require_tool("chromedriver")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service as DriverService
    from selenium.webdriver.common.by import By

    service = Service(tmp_path, lines, "--quiet-after", "2")
    options = webdriver.ChromeOptions()
    options.binary_location = chromium
    for flag in (
        "--headless=new",
        "--no-sandbox",
        "--disable-dev-shm-usage",
        "--window-size=1400,900",
    ):
        options.add_argument(flag)
    browser = webdriver.Chrome(service=DriverService(driver_path), options=options)
    try:
        wait_for(lambda: get(service.url + "/healthz")[0] in (200, 503), 30, "the HTTP side")
        assert service.health()["monitors"][0]["state"] == "no data"  # nothing sent yet
        browser.get(service.url + "/")
        service.thread.start()
        badge = lambda: browser.find_element(By.CSS_SELECTOR, ".badge").text  # noqa: E731
        wait_for(lambda: badge() == "healthy", 30, "the page to show healthy")
        health = service.health()
        assert health["ok"] and health["monitors"][0]["state"] == "healthy"
        # Race the page against the service: when does each first say "alarm"?
        decided = shown = None
        deadline = time.monotonic() + 60
        while (decided is None or shown is None) and time.monotonic() < deadline:
            now = time.monotonic()
            if decided is None and service.health()["monitors"][0]["state"] == "alarm":
                decided = now
            if shown is None and badge().startswith("ALARM"):
                shown = now
            time.sleep(0.02)
        assert decided is not None and shown is not None, "no alarm within 60 s"
        assert shown - decided <= SHOWN_WITHIN, (
            f"the page showed the alarm {shown - decided:.2f} s late"
        )
        assert "stiffness" in badge()
        service.go.clear()  # hold the stream: the alarm stays open for the screenshot
        time.sleep(1.5)  # let the traces fill in behind the badge
        SCREENSHOT.parent.mkdir(exist_ok=True)
        browser.save_screenshot(str(SCREENSHOT))
        assert SCREENSHOT.stat().st_size > 10_000
        # The operator's endpoints, during the alarm.
        status, text = get(service.url + "/metrics")
        assert status == 200
        metrics = text.decode()
        for name in (
            "samples_total",
            "dropped_samples_total",
            "decision_latency_p99_seconds",
            "open_alarms",
        ):
            assert f"mrfault_{name}" in metrics, name
        assert 'mrfault_open_alarms{monitor="default"} 1' in metrics
        status, body = get(service.url + "/api/events")
        events = json.loads(body)
        assert status == 200 and events[0]["kind"] == "stiffness" and events[0]["end"] is None
        # A quiet source: "no data" on the page and in /healthz (503).
        wait_for(lambda: badge() == "NO DATA", 10, "the page to show no data")
        assert get(service.url + "/healthz")[0] == 503
    finally:
        browser.quit()
        service.close()


def test_a_token_guards_the_http_side(tmp_path: Path) -> None:
    service = Service(tmp_path, ["t,x,v,phi"], "--token", "s3cret")
    try:
        wait_for(lambda: get(service.url + "/healthz", "s3cret")[0] in (200, 503), 30, "HTTP")
        assert get(service.url + "/healthz")[0] == 401
        assert get(service.url + "/api/events", "wrong")[0] == 401
        assert get(service.url + "/api/events?token=s3cret")[0] == 200
    finally:
        service.close()


def test_the_healthz_says_which_sample_it_resumed_after(tmp_path: Path, lines: list[str]) -> None:
    db = tmp_path / "m.sqlite"
    head = lines[:2001]
    subprocess.run(
        service_command(db),
        input=("\n".join(head) + "\n").encode(),
        check=True,
        capture_output=True,
        timeout=60,
    )
    service = Service(tmp_path, lines[:2501])
    try:
        wait_for(lambda: get(service.url + "/healthz")[0] in (200, 503), 30, "HTTP")
        resumed = service.health()["monitors"][0]["resumed_after"]
        assert resumed["samples"] == 2000
        assert resumed["t"] == pytest.approx(float(head[-1].split(",")[0]), abs=0)
    finally:
        service.close()
    assert np.isfinite(resumed["t"])
