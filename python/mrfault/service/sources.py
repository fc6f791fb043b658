"""Where samples come from: standard input (default), a TCP stream
(``tcp://HOST:PORT``, the service connects and reconnects), or an MQTT topic
(``mqtt://HOST:PORT/TOPIC``, through a broker such as Debian's ``mosquitto``).

Every source hands the runner :class:`Batch` es of text lines, each line with where it
came from (for the log of bad input) and the batch with its arrival time (for the latency
from arrival to decision). A reader thread fills a queue, so that the runner can notice a
quiet source (no batch within a timeout) and keep its heartbeat. Lines are those of
:mod:`.samples`: a header naming the channels, then values; a TCP connection or an MQTT
message starts with its header (an MQTT message is a block of samples).
"""

from __future__ import annotations

import logging
import queue
import socket
import sys
import threading
import time
from collections import Counter
from dataclasses import dataclass
from typing import IO, Any
from urllib.parse import urlparse

__all__ = ["Batch", "Source", "make_source"]

log = logging.getLogger("mrfault.service")

#: Bytes read at once from a stream: a block of a few hundred samples.
READ_SIZE = 1 << 16
#: Waits [s] between reconnection attempts of a TCP source, growing to the last.
RECONNECT_DELAYS = (0.2, 0.5, 1.0, 2.0, 5.0)


@dataclass
class Batch:
    """Lines that arrived together: ``(text, where)`` pairs and the arrival time
    (``time.perf_counter()``)."""

    lines: list[tuple[str, str]]
    arrived: float


class Source:
    """A queue of batches filled by a reader thread; ``None`` in the queue is the end."""

    #: Whether the source ends (stdin at EOF); TCP and MQTT sources reconnect instead.
    finite = False

    def __init__(self, name: str) -> None:
        self.name = name
        self.events: Counter[str] = Counter()  # disconnections, reconnections
        self._queue: queue.Queue[Batch | None] = queue.Queue(maxsize=256)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._guarded, name=f"source {name}", daemon=True)

    def start(self) -> None:
        """Start reading."""
        self._thread.start()

    def stop(self) -> None:
        """Stop reading (the thread ends at its next read)."""
        self._stop.set()

    def join(self, timeout: float) -> None:
        """Wait up to `timeout` seconds for the reader to end (an MQTT source disconnects,
        so that the broker keeps what comes next for its persistent session)."""
        if self._thread.is_alive() and self._thread is not threading.current_thread():
            self._thread.join(timeout)

    def drain(self) -> list[Batch]:
        """The batches still queued (read before the reader stopped, not yet decided)."""
        out = []
        while True:
            try:
                item = self._queue.get_nowait()
            except queue.Empty:
                return out
            if item is not None:
                out.append(item)

    def get(self, timeout: float) -> Batch | None | bool:
        """The next batch, ``None`` at the end of a finite source, ``False`` if nothing
        arrived within `timeout` seconds."""
        try:
            return self._queue.get(timeout=timeout)
        except queue.Empty:
            return False

    def _put(self, batch: Batch | None) -> None:
        self._queue.put(batch)

    def _guarded(self) -> None:
        try:
            self._run()
        except Exception:  # a reader thread must say why it stopped
            log.exception("%s: the reader stopped", self.name)
            self.events["reader failed"] += 1
        finally:
            if self.finite:
                self._put(None)

    def _run(self) -> None:
        raise NotImplementedError

    def _read_stream(self, stream: Any, label: str) -> None:
        """Read `stream` (``read1``/``recv``-like `stream` callable returning bytes) to its
        end, in batches of whole lines; a partial last line waits for the rest. Where it
        got to (lines, bytes) is kept in ``self.position`` for the log of a disconnection."""
        line_no, offset, rest = 0, 0, b""
        self.position = (0, 0)
        while not self._stop.is_set():
            chunk = stream(READ_SIZE)
            if not chunk:
                break
            arrived = time.perf_counter()
            data = rest + chunk
            cut = data.rfind(b"\n") + 1
            rest = data[cut:]
            lines = []
            for raw in data[:cut].split(b"\n")[:-1]:
                line_no += 1
                lines.append(
                    (raw.decode("utf-8", "replace"), f"{label}line {line_no} (byte {offset})")
                )
                offset += len(raw) + 1
            self.position = (line_no, offset)
            if lines:
                self._put(Batch(lines, arrived))
        if rest.strip():
            line_no += 1
            self._put(
                Batch(
                    [(rest.decode("utf-8", "replace"), f"{label}line {line_no} (byte {offset})")],
                    time.perf_counter(),
                )
            )


class StdinSource(Source):
    """Lines from standard input (or any binary stream); ends at its end."""

    finite = True

    def __init__(self, stream: IO[bytes] | None = None) -> None:
        super().__init__("stdin")
        self._stream = stream if stream is not None else sys.stdin.buffer

    def _run(self) -> None:
        read = getattr(self._stream, "read1", self._stream.read)
        self._read_stream(read, "")


class TcpSource(Source):
    """Lines from a TCP server the service connects to; a dropped connection is logged,
    counted and re-established (each connection starts with its header line)."""

    def __init__(self, host: str, port: int) -> None:
        super().__init__(f"tcp://{host}:{port}")
        self.host, self.port = host, port

    def _run(self) -> None:
        attempt, connection = 0, 0
        while not self._stop.is_set():
            try:
                sock = socket.create_connection((self.host, self.port), timeout=5.0)
            except OSError as exc:
                delay = RECONNECT_DELAYS[min(attempt, len(RECONNECT_DELAYS) - 1)]
                if attempt == 0:
                    log.warning("%s: cannot connect (%s); retrying", self.name, exc)
                self.events["connect failed"] += 1
                attempt += 1
                self._stop.wait(delay)
                continue
            attempt = 0
            connection += 1
            if connection > 1:
                self.events["reconnected"] += 1
            log.info("%s: connected (connection %d)", self.name, connection)
            sock.settimeout(None)
            with sock:
                try:
                    self._read_stream(sock.recv, f"connection {connection} ")
                except OSError as exc:
                    log.warning("%s: connection %d failed: %s", self.name, connection, exc)
            if not self._stop.is_set():
                lines, offset = self.position
                log.warning(
                    "%s: disconnected (connection %d, after line %d, byte %d); reconnecting",
                    self.name,
                    connection,
                    lines,
                    offset,
                )
                self.events["disconnected"] += 1


class MqttSource(Source):
    """Messages of an MQTT topic, each a block of lines (its header first), through a
    broker; a persistent session (``clean_session=False``, QoS 1) so that the broker keeps
    what arrives while the service restarts. Needs ``paho-mqtt`` (``mrfault[service]``)."""

    def __init__(self, host: str, port: int, topic: str, client_id: str) -> None:
        super().__init__(f"mqtt://{host}:{port}/{topic}")
        self.host, self.port, self.topic, self.client_id = host, port, topic, client_id
        self._messages = 0
        self._client: Any = None

    def _run(self) -> None:
        try:
            import paho.mqtt.client as mqtt
        except ImportError as exc:  # checked at start-up too
            raise RuntimeError(
                'an MQTT source needs paho-mqtt: pip install "mrfault[service]"'
            ) from exc

        client = mqtt.Client(
            mqtt.CallbackAPIVersion.VERSION2, client_id=self.client_id, clean_session=False
        )
        self._client = client

        def on_connect(c: Any, _u: Any, _f: Any, reason: Any, _p: Any) -> None:
            log.info("%s: connected (%s)", self.name, reason)
            c.subscribe(self.topic, qos=1)

        def on_disconnect(_c: Any, _u: Any, _f: Any, reason: Any, _p: Any) -> None:
            if not self._stop.is_set():
                log.warning("%s: disconnected (%s); paho reconnects", self.name, reason)
                self.events["disconnected"] += 1

        def on_message(_c: Any, _u: Any, message: Any) -> None:
            self._messages += 1
            arrived = time.perf_counter()
            text = message.payload.decode("utf-8", "replace")
            label = f"message {self._messages} line "
            lines = [(line, f"{label}{i + 1}") for i, line in enumerate(text.split("\n"))]
            self._put(Batch(lines, arrived))

        client.on_connect = on_connect
        client.on_disconnect = on_disconnect
        client.on_message = on_message
        client.reconnect_delay_set(min_delay=1, max_delay=5)
        while not self._stop.is_set():
            try:
                client.connect(self.host, self.port, keepalive=30)
                break
            except OSError as exc:
                log.warning("%s: cannot connect (%s); retrying", self.name, exc)
                self.events["connect failed"] += 1
                self._stop.wait(1.0)
        client.loop_start()
        self._stop.wait()
        # Disconnect while the network loop still runs, so that the broker knows at once
        # and queues what comes next for the persistent session.
        client.disconnect()
        client.loop_stop()


def make_source(spec: str, client_id: str = "mrfault") -> Source:
    """The source named by `spec`: ``-`` (stdin), ``tcp://HOST:PORT`` or
    ``mqtt://HOST[:PORT]/TOPIC``.

    Raises
    ------
    ValueError
        For any other form (at start-up, before anything is read).
    """
    if spec in ("-", "stdin"):
        return StdinSource()
    url = urlparse(spec)
    if url.scheme == "tcp" and url.hostname and url.port:
        return TcpSource(url.hostname, url.port)
    if url.scheme == "mqtt" and url.hostname and url.path.strip("/"):
        return MqttSource(url.hostname, url.port or 1883, url.path.lstrip("/"), client_id)
    raise ValueError(
        f"--input {spec!r}: must be '-' (stdin), tcp://HOST:PORT or mqtt://HOST[:PORT]/TOPIC"
    )
