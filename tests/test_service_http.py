"""The service's HTTP side, as a real process: ``/healthz`` and ``/metrics`` while it
runs, ``/api/events``, the token off localhost, and the live dashboard in a real browser
(Debian's ``chromium`` driven by Selenium through the system ``chromedriver``): the test
feeds a fault, waits until the page shows the alarm (within 1 s of the service deciding
it) and saves a screenshot into its temporary directory (the docs' screenshot is made by
scripts/dashboard_screenshot.py); the sensor an event names and an outage are shown.
"""

from __future__ import annotations

import json
import sqlite3
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
from service_support import (
    T0,
    Service,
    badge_text,
    chromium_browser,
    get,
    lines_of,
    quake_channels,
    race_to_the_alarm,
    service_command,
    wait_for,
)

#: The alarm must be on the page within this long of the service having decided it
#: (issue 22's target: the dashboard shows it within 1 s).
SHOWN_WITHIN = 1.0
#: Seconds without samples the test's outage lasts: more than the default ``max_gap``
#: (60 s), so the Monitor restarts.
OUTAGE = 120.0


@pytest.fixture(scope="module")
def lines() -> list[str]:
    # The first quake only (its fault on [4, 9) s), and 4 s of it more after.
    rows = quake_channels((22,))
    return lines_of(rows)


def test_healthz_metrics_events_and_the_dashboard_in_chromium(
    tmp_path: Path, lines: list[str]
) -> None:
    from selenium.webdriver.common.by import By

    browser = chromium_browser()
    service = Service(tmp_path, lines, "--quiet-after", "2")
    try:
        wait_for(lambda: get(service.url + "/healthz")[0] in (200, 503), 30, "the HTTP side")
        assert service.health()["monitors"][0]["state"] == "no data"  # nothing sent yet
        browser.get(service.url + "/")
        service.thread.start()
        wait_for(lambda: badge_text(browser) == "healthy", 30, "the page to show healthy")
        health = service.health()
        assert health["ok"] and health["monitors"][0]["state"] == "healthy"
        # Race the page against the service: when does each first say "alarm"?
        late = race_to_the_alarm(service, browser)
        assert late <= SHOWN_WITHIN, f"the page showed the alarm {late:.2f} s late"
        assert "stiffness" in badge_text(browser)
        service.go.clear()  # hold the stream: the alarm stays open for the screenshot
        time.sleep(1.5)  # let the traces fill in behind the badge
        screenshot = tmp_path / "dashboard-alarm.png"
        browser.save_screenshot(str(screenshot))
        assert screenshot.stat().st_size > 10_000
        # The operator's endpoints, during the alarm.
        status, text = get(service.url + "/metrics")
        assert status == 200
        metrics = text.decode()
        for name in (
            "samples_total",
            "dropped_samples_total",
            "decision_latency_p99_seconds",
            "open_alarms",
            "outages_total",
        ):
            assert f"mrfault_{name}" in metrics, name
        assert 'mrfault_open_alarms{monitor="default"} 1' in metrics
        status, body = get(service.url + "/api/events")
        events = json.loads(body)
        assert status == 200 and events[0]["kind"] == "stiffness" and events[0]["end"] is None
        recent = lambda: browser.find_element(By.CSS_SELECTOR, ".recent").text  # noqa: E731
        wait_for(lambda: "stiffness" in recent() and "open" in recent(), 5, "the event list")
        # An event that names a sensor (as a sensor set's Alarm.sensor does), written as
        # the service writes it: the timeline's list shows the sensor.
        with sqlite3.connect(service.db) as con:
            con.execute(
                "INSERT INTO events VALUES ('default', 'phi', 'sensor', ?, ?, ?, NULL, NULL, NULL)",
                (T0 + 1.0, T0 + 1.1, T0 + 1.5),
            )
        wait_for(lambda: "sensor phi" in recent(), 5, "the sensor on the timeline")
        # A quiet source: "no data" on the page and in /healthz (503).
        wait_for(lambda: badge_text(browser) == "NO DATA", 10, "the page to show no data")
        assert get(service.url + "/healthz")[0] == 503
        # The source comes back after an outage longer than max_gap: the Monitor restarts,
        # and /healthz, /metrics and the page say so.
        header, rows = lines[0], [line.split(",") for line in lines[service.fed :][:2000]]
        later = [",".join([repr(float(r[0]) + OUTAGE), *r[1:]]) for r in rows]
        service.write([header, *later])
        wait_for(lambda: service.health()["monitors"][0]["outages"] == 1, 10, "the outage")
        outage = service.health()["monitors"][0]["last_outage"]
        assert outage["seconds"] == pytest.approx(OUTAGE, abs=1e-6)
        assert (
            'mrfault_outages_total{monitor="default"} 1'
            in get(service.url + "/metrics")[1].decode()
        )
        facts = lambda: browser.find_element(By.CSS_SELECTOR, ".facts").text  # noqa: E731
        wait_for(lambda: "1 outage (last: 120.0 s without data" in facts(), 5, "the outage shown")
        # The alarm open when the data stopped was closed at the outage's start.
        with sqlite3.connect(service.db) as con:
            ends = con.execute(
                'SELECT "end" FROM events WHERE kind = \'stiffness\' AND "end" IS NOT NULL'
            ).fetchall()
        assert [e for (e,) in ends] == [pytest.approx(outage["t_from"], abs=0)]
    finally:
        browser.quit()
        log = service.close().decode()
    assert "an outage of 120.000 s" in log, log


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
