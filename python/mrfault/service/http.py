"""The service's HTTP side, on the standard library's threaded HTTP server (no framework
to install; TLS from the ``ssl`` module): the dashboard and its data, health, metrics.

``GET /``
    The live dashboard (:mod:`.dashboard`).
``GET /healthz``
    JSON: ``"ok"`` (every monitor has fresh data), each monitor's state (``healthy``,
    ``alarm``, ``no data``), the sample it resumed after, its counters. Status 503 while
    a monitor has no data.
``GET /metrics``
    Prometheus text: samples, dropped samples, bad lines by reason, the p99 latency from
    arrival to decision, open alarms, the age of the last sample.
``GET /api/events``
    JSON list of the ``events`` rows, newest first (``?monitor=NAME``, ``?limit=N``).
``GET /api/state``, ``GET /api/stream``
    The monitors' status and recent trend rows, once or as server-sent events (every
    0.25 s, so an alarm shows within a second of its decision). The stream sends each
    trend row once, and the events and the reports (the newest 200 and 20) only when they
    changed: the page keeps a bounded window of them, whatever the run's length.
``GET /reports/NAME``
    A post-earthquake report or its figure.

Bound to localhost by default; any other address needs a token (checked at start-up),
given as ``Authorization: Bearer TOKEN`` or ``?token=TOKEN``.
"""

from __future__ import annotations

import hmac
import json
import logging
import math
import ssl
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import TYPE_CHECKING, Any
from urllib.parse import parse_qs, urlparse

from .config import ServiceConfig, http_address
from .dashboard import PAGE
from .store import RECENT_REPORTS

if TYPE_CHECKING:
    from .runner import MonitorRunner
    from .store import Store

__all__ = ["serve"]

log = logging.getLogger("mrfault.service")

#: Seconds between server-sent updates of the dashboard.
STREAM_EVERY = 0.25
#: Events on the dashboard's timeline at most (the newest).
RECENT_EVENTS = 200


def _json(value: Any) -> bytes:
    def clean(v: Any) -> Any:
        if isinstance(v, float) and not math.isfinite(v):
            return None
        if isinstance(v, dict):
            return {k: clean(x) for k, x in v.items()}
        if isinstance(v, (list, tuple)):
            return [clean(x) for x in v]
        return v

    return json.dumps(clean(value), allow_nan=False).encode()


def _metrics(runners: list[MonitorRunner]) -> str:
    lines = []

    def metric(name: str, kind: str, text: str, values: list[tuple[str, Any]]) -> None:
        lines.append(f"# HELP mrfault_{name} {text}")
        lines.append(f"# TYPE mrfault_{name} {kind}")
        for labels, value in values:
            lines.append(f"mrfault_{name}{{{labels}}} {'NaN' if value is None else value}")

    statuses = [(r, r.status()) for r in runners]
    label = lambda r: f'monitor="{r.name}"'  # noqa: E731
    metric(
        "samples_total",
        "counter",
        "Samples taken in.",
        [(label(r), s["samples"]) for r, s in statuses],
    )
    metric(
        "dropped_samples_total",
        "counter",
        "Samples that arrived non-finite or were missing (gaps).",
        [(label(r), s["dropped"]) for r, s in statuses],
    )
    metric(
        "gap_samples_total",
        "counter",
        "Samples missing from the stream, bridged as dropouts.",
        [(label(r), s["gap_samples"]) for r, s in statuses],
    )
    metric(
        "replayed_samples_skipped_total",
        "counter",
        "Replayed samples the checkpoint already held.",
        [(label(r), s["replayed_skipped"]) for r, s in statuses],
    )
    bad = []
    for r, s in statuses:
        for reason, n in s["bad_by_reason"].items():
            bad.append((f'{label(r)},reason="{reason}"', n))
    metric(
        "bad_lines_total",
        "counter",
        "Input lines refused, by reason.",
        bad or [(label(runners[0]) + ',reason="none"', 0)],
    )
    metric(
        "decision_latency_p99_seconds",
        "gauge",
        "99th percentile from a sample's arrival to its decision being published.",
        [(label(r), s["latency_p99"]) for r, s in statuses],
    )
    metric(
        "open_alarms",
        "gauge",
        "Alarm events open now.",
        [(label(r), int(s["alarm"] is not None)) for r, s in statuses],
    )
    metric(
        "outages_total",
        "counter",
        "Gaps longer than max_gap: the Monitor restarted after each.",
        [(label(r), s["outages"]) for r, s in statuses],
    )
    metric(
        "last_sample_age_seconds",
        "gauge",
        "Seconds since the last sample arrived.",
        [(label(r), s["last_sample_age"]) for r, s in statuses],
    )
    return "\n".join(lines) + "\n"


def serve(cfg: ServiceConfig, runners: list[MonitorRunner], store: Store) -> ThreadingHTTPServer:
    """Start the HTTP side on its own thread; returns the server (``shutdown()`` it)."""
    host, port = http_address(cfg.http or "127.0.0.1:8050")
    by_name = {r.name: r for r in runners}
    reports_dir = {Path(r.report.directory).resolve() for r in runners if r.report is not None}

    class Handler(BaseHTTPRequestHandler):
        server_version = "mrfault"

        def log_message(self, format: str, *args: Any) -> None:  # noqa: A002
            log.debug("http: " + format, *args)

        def _send(self, status: int, body: bytes, kind: str) -> None:
            self.send_response(status)
            self.send_header("Content-Type", kind)
            self.send_header("Content-Length", str(len(body)))
            self.send_header("Cache-Control", "no-store")
            self.end_headers()
            self.wfile.write(body)

        def _authorised(self, query: dict[str, list[str]]) -> bool:
            if not cfg.token:
                return True
            given = self.headers.get("Authorization", "").removeprefix("Bearer ").strip()
            given = given or query.get("token", [""])[0]
            return hmac.compare_digest(given.encode(), cfg.token.encode())

        def _state(self) -> dict[str, Any]:
            return {"time": time.time(), "monitors": [r.status() for r in runners]}

        def do_GET(self) -> None:  # noqa: N802
            url = urlparse(self.path)
            query = parse_qs(url.query)
            if not self._authorised(query):
                self._send(401, b'{"error": "token required"}', "application/json")
                return
            path = url.path
            if path == "/":
                self._send(200, PAGE.encode(), "text/html; charset=utf-8")
            elif path == "/healthz":
                state = self._state()
                ok = all(m["state"] != "no data" for m in state["monitors"])
                self._send(200 if ok else 503, _json({"ok": ok, **state}), "application/json")
            elif path == "/metrics":
                self._send(200, _metrics(runners).encode(), "text/plain; version=0.0.4")
            elif path == "/api/events":
                monitor = query.get("monitor", [None])[0]
                limit = int(query.get("limit", ["1000"])[0])
                self._send(200, _json(store.events(monitor, limit)), "application/json")
            elif path == "/api/state":
                self._send(200, _json(self._live({}, {})), "application/json")
            elif path == "/api/reports":
                self._send(200, _json(store.reports()), "application/json")
            elif path.startswith("/reports/"):
                self._report(path.removeprefix("/reports/"))
            elif path == "/api/stream":
                self._stream()
            else:
                self._send(404, b'{"error": "not found"}', "application/json")

        def _live(self, since: dict[str, float], sent: dict[str, Any]) -> dict[str, Any]:
            """The state, the trend rows after `since` (per monitor, moved on), and the
            events and reports unless they equal what `sent` holds (then None)."""
            state = self._state()
            traces = {}
            for name, r in by_name.items():
                with r.lock:
                    rows = list(r.recent)
                t_from = since.get(name, -math.inf)
                traces[name] = [row for row in rows if row[0] > t_from]
                if traces[name]:
                    since[name] = traces[name][-1][0]
            state["traces"] = traces
            for key, value in (
                ("events", store.events(limit=RECENT_EVENTS)),
                ("reports", [Path(p["path"]).name for p in store.reports(limit=RECENT_REPORTS)]),
            ):
                state[key] = None if sent.get(key) == value else value
                sent[key] = value
            return state

        def _stream(self) -> None:
            self.send_response(200)
            self.send_header("Content-Type", "text/event-stream")
            self.send_header("Cache-Control", "no-store")
            self.end_headers()
            since: dict[str, float] = {}
            sent: dict[str, Any] = {}
            try:
                while True:
                    self.wfile.write(b"data: " + _json(self._live(since, sent)) + b"\n\n")
                    self.wfile.flush()
                    time.sleep(STREAM_EVERY)
            except (BrokenPipeError, ConnectionResetError, ssl.SSLError, OSError):
                return

        def _report(self, name: str) -> None:
            for directory in reports_dir:
                path = (directory / name).resolve()
                if path.parent == directory and path.is_file():
                    kind = (
                        "image/svg+xml" if path.suffix == ".svg" else "text/markdown; charset=utf-8"
                    )
                    self._send(200, path.read_bytes(), kind)
                    return
            self._send(404, b'{"error": "no such report"}', "application/json")

    server = ThreadingHTTPServer((host, port), Handler)
    server.daemon_threads = True
    if cfg.tls_cert is not None:
        context = ssl.SSLContext(ssl.PROTOCOL_TLS_SERVER)
        context.load_cert_chain(cfg.tls_cert, cfg.tls_key)
        server.socket = context.wrap_socket(server.socket, server_side=True)
    thread = threading.Thread(target=server.serve_forever, name="http", daemon=True)
    thread.start()
    scheme = "https" if cfg.tls_cert else "http"
    log.info("dashboard at %s://%s:%d/", scheme, host, server.server_address[1])
    return server
