"""The dashboard through a long replay: does the page stay responsive and current?

Issue 22's target: the page stays responsive through a 1 h replay at 10x speed. This
feeds `mrfault monitor --http` an hour of 1 kHz samples (the two-quake test stream of
tests/service_support.py, tiled with the clock running on, so it has alarms opening and
closing all along) at `--speed` times real time, holds the dashboard open in Debian's
headless chromium (Selenium, the system chromedriver), and once a second measures:

- the page's response: the round trip of a trivial script through the page's main thread
  (a page busy redrawing answers late);
- how current it is: the time of the newest sample the page shows against the newest the
  service holds (/healthz);
- whether each alarm the service raised was shown (the badge) and how late;
- the page's JavaScript heap: every `--heap-every` seconds after a forced garbage
  collection (Chrome DevTools Protocol ``HeapProfiler.collectGarbage``, then
  ``Runtime.getHeapUsage``), with the trend rows and DOM nodes the page holds, so that
  what it keeps is told apart from garbage not yet collected (``performance.memory``
  before the collection, as the first version of this bench read it).

    python benches/dashboard_soak.py                   # 60 min of stream at 10x: 6 min
    python benches/dashboard_soak.py --minutes 10      # a shorter check

After the stream, a control (``--control`` seconds each, 0 to skip): the page left alone
(it still gets its server-sent updates), then probed four times a second as above; the
heap after a forced collection before and after each tells what the page itself keeps
from what the probes (Selenium's calls into the page) leave in it.
"""

from __future__ import annotations

import argparse
import json
import platform
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from service_support import DT, quake_channels, service_command  # noqa: E402

#: Samples per write: 10 ms of stream at 1 kHz and 10x, a DAQ's block.
BLOCK = 100


def cpu() -> str:
    for line in Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return platform.processor() or "unknown CPU"


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def healthz(url: str) -> dict:
    try:
        with urllib.request.urlopen(url + "/healthz", timeout=5) as reply:
            return json.loads(reply.read())
    except urllib.error.HTTPError as exc:  # 503 while no data: the body is the same JSON
        return json.loads(exc.read())


def feed(proc: subprocess.Popen, base: np.ndarray, samples: int, speed: float) -> None:
    """Write `samples` rows of `base` tiled (the clock running on) at `speed` x real time."""
    assert proc.stdin is not None
    proc.stdin.write(b"t,x,v,phi\n")
    t0, n, start = base[0, 0], len(base), time.perf_counter()
    for i in range(0, samples, BLOCK):
        rows = [base[k % n].tolist() for k in range(i, min(i + BLOCK, samples))]
        text = "".join(
            f"{float(t0 + (i + j) * DT)!r},{r[1]!r},{r[2]!r},{r[3]!r}\n"
            for j, r in enumerate(rows)
        )
        proc.stdin.write(text.encode())
        proc.stdin.flush()
        due = start + (i + BLOCK) * DT / speed
        pause = due - time.perf_counter()
        if pause > 0:
            time.sleep(pause)
    proc.stdin.close()


def percentile(values: list[float], q: float) -> float:
    return float(np.percentile(values, q)) if values else float("nan")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--minutes", type=float, default=60.0, help="stream length [min]")
    parser.add_argument("--speed", type=float, default=10.0, help="times real time")
    parser.add_argument(
        "--heap-every", type=float, default=30.0, help="seconds between heap samples"
    )
    parser.add_argument(
        "--control", type=float, default=90.0, help="seconds of each control phase"
    )
    args = parser.parse_args()

    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service as DriverService
    from selenium.webdriver.common.by import By

    base = quake_channels()
    samples = int(args.minutes * 60 / DT)
    port = free_port()
    url = f"http://127.0.0.1:{port}"
    with tempfile.TemporaryDirectory() as tmp:
        command = service_command(Path(tmp) / "m.sqlite", "--http", f"127.0.0.1:{port}")
        proc = subprocess.Popen(
            [*command, "--log-level", "ERROR"], stdin=subprocess.PIPE, stderr=subprocess.DEVNULL
        )
        options = webdriver.ChromeOptions()
        options.binary_location = shutil.which("chromium") or "/usr/bin/chromium"
        for flag in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage"):
            options.add_argument(flag)
        driver = DriverService(shutil.which("chromedriver") or "/usr/bin/chromedriver")
        browser = webdriver.Chrome(service=driver, options=options)
        try:
            deadline = time.monotonic() + 30
            while True:
                try:
                    healthz(url)
                    break
                except OSError:
                    if time.monotonic() > deadline:
                        raise
                    time.sleep(0.1)
            browser.get(url + "/")
            heap = "return performance.memory ? performance.memory.usedJSHeapSize : -1"
            held = (
                "return [Object.values(traces).reduce((n, r) => n + r.length, 0), "
                "events.length, document.getElementsByTagName('*').length]"
            )

            def heap_sample(wall: float) -> tuple[float, float, float, list[int]]:
                before = browser.execute_script(heap)
                browser.execute_cdp_cmd("HeapProfiler.collectGarbage", {})
                used = browser.execute_cdp_cmd("Runtime.getHeapUsage", {})["usedSize"]
                return wall, before / 1e6, used / 1e6, browser.execute_script(held)

            heap_start = browser.execute_script(heap)
            heaps = [heap_sample(0.0)]
            writer = threading.Thread(target=feed, args=(proc, base, samples, args.speed))
            writer.start()
            print(
                f"dashboard soak: {args.minutes:g} min of 1 kHz stream at {args.speed:g}x "
                f"({samples} samples), CPU {cpu()}"
            )
            round_trips, behind = [], []
            raised = shown = 0
            late: list[float] = []
            service_alarm_at = None
            page_alarm = False
            started = time.monotonic()
            while writer.is_alive():
                tick = time.monotonic()
                t_js = time.perf_counter()
                browser.execute_script("return 1")
                round_trips.append(time.perf_counter() - t_js)
                status = healthz(url)["monitors"][0]
                text = browser.find_element(By.TAG_NAME, "body").text
                match = re.search(r"\(t = ([0-9.]+) s\)", text)
                if match and status["last_t"] is not None:
                    behind.append(status["last_t"] - float(match.group(1)))
                badge = browser.find_element(By.CSS_SELECTOR, ".badge").text
                if status["state"] == "alarm" and service_alarm_at is None:
                    service_alarm_at, raised = tick, raised + 1
                if badge.startswith("ALARM") and not page_alarm:
                    page_alarm, shown = True, shown + 1
                    if service_alarm_at is not None:
                        late.append(max(0.0, time.monotonic() - service_alarm_at))
                if status["state"] != "alarm":
                    service_alarm_at = None
                if not badge.startswith("ALARM"):
                    page_alarm = False
                if time.monotonic() - started >= args.heap_every * len(heaps):
                    heaps.append(heap_sample(time.monotonic() - started))
                time.sleep(max(0.0, 1.0 - (time.monotonic() - tick)))
            heap_end = browser.execute_script(heap)
            heaps.append(heap_sample(time.monotonic() - started))
            control = []
            if args.control > 0:
                control.append(("stream ended", heap_sample(0.0)[2]))
                time.sleep(args.control)
                control.append((f"{args.control:g} s left alone", heap_sample(0.0)[2]))
                probes, t_probe = 0, time.monotonic()
                while time.monotonic() - t_probe < args.control:
                    browser.execute_script("return 1")
                    _ = browser.find_element(By.TAG_NAME, "body").text
                    _ = browser.find_element(By.CSS_SELECTOR, ".badge").text
                    probes += 1
                    time.sleep(0.25)
                control.append((f"{probes} probes", heap_sample(0.0)[2]))
        finally:
            browser.quit()
            proc.wait(120)
    ms = [1e3 * r for r in round_trips]
    print(f"  page round trip [ms]: p50 {percentile(ms, 50):.1f}, p99 {percentile(ms, 99):.1f}, "
          f"max {max(ms):.1f} over {len(ms)} probes")  # fmt: skip
    print(f"  stream time the page lagged the service [s]: p50 {percentile(behind, 50):.2f}, "
          f"p99 {percentile(behind, 99):.2f}, max {max(behind):.2f} (stream time, "
          f"{args.speed:g}x wall)")  # fmt: skip
    print(f"  alarms seen by the 1 s probe: service {raised}, page {shown}; shown after the "
          f"service's state changed [s]: max {max(late) if late else float('nan'):.2f} "
          f"(the probe's 1 s period bounds the resolution)")  # fmt: skip
    print(f"  JS heap before any collection: {heap_start / 1e6:.1f} MB at the start, "
          f"{heap_end / 1e6:.1f} MB at the end")  # fmt: skip
    print("  JS heap [MB] at wall time [s] (stream time = speed x wall): before -> after a "
          "forced GC; trend rows, events, DOM nodes held")  # fmt: skip
    for wall, before, after, (rows, events, nodes) in heaps:
        print(f"    {wall:6.0f} s: {before:5.1f} -> {after:5.2f} MB; {rows} rows, {events} events, "
              f"{nodes} nodes")  # fmt: skip
    if control:
        print("  control, JS heap after a forced GC [MB]: " + ", then ".join(
            f"{after:.3f} ({what})" for what, after in control))  # fmt: skip


if __name__ == "__main__":
    main()
