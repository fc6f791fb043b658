"""Makes the docs' screenshot of the dashboard, docs/dashboard-alarm.png: the service fed
the first test quake (a stiffness fault of the paper's size on [4, 9) s) at 5 times real
time, the dashboard in Debian's headless chromium, the stream held once the page shows
the alarm, the page saved after the traces have filled in.

    python scripts/dashboard_screenshot.py                 # docs/dashboard-alarm.png
    python scripts/dashboard_screenshot.py --out /tmp/x.png

(The tests write their screenshot into their temporary directory, never into docs/.)
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from service_support import (  # noqa: E402
    Service,
    badge_text,
    chromium_browser,
    get,
    lines_of,
    quake_channels,
    race_to_the_alarm,
    wait_for,
)

#: Seconds the stream is held after the alarm shows, so that the traces fill in.
SETTLE = 1.5


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "dashboard-alarm.png")
    args = parser.parse_args()
    lines = lines_of(quake_channels((22,)))
    with tempfile.TemporaryDirectory() as tmp:
        browser = chromium_browser()
        service = Service(Path(tmp), lines)
        try:
            wait_for(lambda: get(service.url + "/healthz")[0] in (200, 503), 30, "the HTTP side")
            browser.get(service.url + "/")
            service.thread.start()
            late = race_to_the_alarm(service, browser)
            service.go.clear()  # hold the stream: the alarm stays open
            time.sleep(SETTLE)
            args.out.parent.mkdir(parents=True, exist_ok=True)
            browser.save_screenshot(str(args.out))
            print(f"{args.out}: {badge_text(browser)!r}, shown {late:.2f} s after the decision")
        finally:
            browser.quit()
            service.close()


if __name__ == "__main__":
    main()
