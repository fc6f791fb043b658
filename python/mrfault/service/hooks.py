"""The alarm hook: a command (the event's JSON on its standard input) or an HTTP POST of
the event's JSON to a URL, on an event's opening, on a revision of its kind, and on its
closing. Hooks run on their own thread, so a slow receiver never holds up the decisions;
a failing one is logged and counted, never fatal.

The JSON: the ``events`` row (``monitor``, ``sensor``, ``kind``, ``start``, ``raised``,
``end``, ``delta_a``, ``ci_low``, ``ci_high``) and ``"change"``: ``"open"``, ``"revise"``
or ``"close"``.
"""

from __future__ import annotations

import json
import logging
import queue
import shlex
import subprocess
import threading
import urllib.request
from collections import Counter
from typing import Any

__all__ = ["Hook"]

log = logging.getLogger("mrfault.service")

#: Seconds a hook may take before it is given up (and counted as failed).
HOOK_TIMEOUT = 10.0


class Hook:
    """Runs `target` for each event change: an ``http://``/``https://`` URL is POSTed to,
    anything else is a command line run with the JSON on stdin."""

    def __init__(self, target: str) -> None:
        self.target = target
        self.is_url = target.startswith(("http://", "https://"))
        self.counts: Counter[str] = Counter()
        self._queue: queue.Queue[dict[str, Any] | None] = queue.Queue()
        self._thread = threading.Thread(target=self._run, name="alarm hook", daemon=True)
        self._thread.start()

    def fire(self, event: dict[str, Any], change: str) -> None:
        """Queue one call."""
        self._queue.put({**event, "change": change})

    def close(self, timeout: float = HOOK_TIMEOUT) -> None:
        """Finish the calls queued, then stop."""
        self._queue.put(None)
        self._thread.join(timeout)

    def _run(self) -> None:
        while (payload := self._queue.get()) is not None:
            body = json.dumps(payload, allow_nan=False, default=str).encode()
            try:
                if self.is_url:
                    request = urllib.request.Request(
                        self.target, data=body, headers={"Content-Type": "application/json"}
                    )
                    with urllib.request.urlopen(request, timeout=HOOK_TIMEOUT) as reply:
                        reply.read()
                else:
                    subprocess.run(
                        shlex.split(self.target), input=body, timeout=HOOK_TIMEOUT, check=True
                    )
                self.counts["ok"] += 1
            except Exception as exc:  # a hook's failure is reported, never fatal
                self.counts["failed"] += 1
                log.warning("alarm hook %s failed: %s", self.target, exc)
