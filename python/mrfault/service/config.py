"""The service's configuration: from the command line (one monitor) or a TOML file
(several: the isolator groups of one building, or several buildings), checked whole
before anything is read.

A TOML file::

    db = "monitor.sqlite"          # shared by every monitor (rows carry its name)
    http = "127.0.0.1:8050"        # optional; anything but localhost needs token
    token = "..."                  # optional
    hook = "notify-send-alarm"     # optional: command or http(s) URL, every monitor

    [[monitor]]
    name = "north-group"
    input = "tcp://daq-north:5000" # "-" (stdin), tcp://HOST:PORT, mqtt://HOST:PORT/TOPIC
    dt = 1e-3
    params = "north.json"          # IsolatorParams.to_json, optional
    thresholds = "north-thresholds.json"   # {"stiffness": .., "damping": ..}, reloaded
    design_displacement = 0.30     # [m], for the post-earthquake report
    moat_gap = 0.45                # [m]
    channels = "x,a_base,a_ground" # optional: the sensor set (else the first header's)
    masses = [2.0e5, 1.0e5, 1.0e5] # [kg] base slab, storey 1, ...: with a_floor1.. columns

(``tomllib`` on Python 3.11+, the ``tomli`` package before: ``mrfault[service]``.)
"""

from __future__ import annotations

import ipaddress
import json
import math
import ssl
import sys
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

__all__ = ["ConfigError", "MonitorConfig", "ServiceConfig", "load_toml"]


class ConfigError(ValueError):
    """A configuration the service refuses to start with (named, with the reason)."""


@dataclass
class MonitorConfig:
    """One monitor: its name, source, sampling step, model and report figures.

    Parameters
    ----------
    name : str
        Its name in the database, the metrics and the dashboard.
    input : str
        ``"-"`` (stdin), ``tcp://HOST:PORT`` or ``mqtt://HOST[:PORT]/TOPIC``.
    dt : float
        Sampling step [s].
    params : str or None
        An ``IsolatorParams`` JSON file (``mrfault identify``'s output).
    thresholds : str or None
        A JSON file ``{"stiffness": h_k, "damping": h_c}`` (``mf.thresholds.calibrate``'s
        ``thresholds``), read again whenever it changes.
    lag : int
        The detector's lag [samples].
    trend_rate : float
        Rows per second of the decimated trend [Hz].
    checkpoint_every : float
        Seconds between checkpoints (wall clock).
    quiet_after : float
        Seconds without a sample before the state says "no data".
    max_gap : float
        Longest gap [s] bridged with dropouts; a longer one is an outage: the samples
        before it decided, an open alarm closed at its start, the Monitor restarted.
    design_displacement, moat_gap : float or None
        For the post-earthquake report [m].
    report_trigger : float
        Peak |v| [m/s] that makes a stretch of shaking an earthquake worth a report.
    channels : str or None
        The sensor set, its channels comma-separated as a header names them without the
        clock (``"x,phi"``, ``"x,a_base,a_ground"``, ...; docs/sensors.md); a header
        naming another set is then refused. None: the first header's set (the paper's
        until one arrives).
    masses : list of float or None
        ``[base slab, storey 1, ...]`` [kg], summing to the model's ``m``: the building
        and accelerometer sets' floors, whose headers then name ``a_floor1`` up to
        ``a_floorN`` with ``N = len(masses) - 1``.
    """

    name: str = "default"
    input: str = "-"
    dt: float = 1e-3
    params: str | None = None
    thresholds: str | None = None
    lag: int = 20
    trend_rate: float = 10.0
    checkpoint_every: float = 5.0
    quiet_after: float = 5.0
    max_gap: float = 60.0
    design_displacement: float | None = None
    moat_gap: float | None = None
    report_trigger: float = 0.05
    channels: str | None = None
    masses: list[float] | None = None

    def check(self) -> None:
        """Refuse a bad setting, naming it (``ConfigError``)."""
        where = f"monitor {self.name!r}"
        if not self.name or not all(c.isalnum() or c in "-_." for c in self.name):
            raise ConfigError(f"{where}: `name` must be letters, digits, '-', '_' or '.'")
        positive = (
            "dt",
            "trend_rate",
            "checkpoint_every",
            "quiet_after",
            "max_gap",
            "report_trigger",
        )
        for key in positive:
            value = getattr(self, key)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ConfigError(f"{where}: `{key}` = {value!r}, must be a finite number > 0")
        if self.trend_rate > 0.5 / self.dt:
            raise ConfigError(
                f"{where}: `trend_rate` = {self.trend_rate} Hz exceeds the sampling rate's half"
            )
        for key in ("design_displacement", "moat_gap"):
            value = getattr(self, key)
            if value is not None and not (math.isfinite(value) and value > 0):
                raise ConfigError(f"{where}: `{key}` = {value!r}, must be > 0 [m]")
        for key in ("params", "thresholds"):
            path = getattr(self, key)
            if path is not None and not Path(path).is_file():
                raise ConfigError(f"{where}: `{key}` file {path!r} does not exist")
        if self.thresholds is not None:
            read_thresholds(self.thresholds)
        if self.masses is not None and not (
            isinstance(self.masses, list)
            and len(self.masses) >= 2
            and all(isinstance(m, (int, float)) and math.isfinite(m) and m > 0 for m in self.masses)
        ):
            raise ConfigError(
                f"{where}: `masses` = {self.masses!r}, must be a list of at least 2 finite "
                "masses > 0 [kg] (base slab, storey 1, ...)"
            )
        if self.channels is not None:
            # The stated set built once now, so that a bad one stops the start.
            from .sensor_sets import configured, new_monitor

            try:
                stated = configured(self)
                if stated is not None:
                    new_monitor(self, *stated)
            except ValueError as exc:
                raise ConfigError(f"{where}: {exc}") from None
        from .sources import make_source

        try:
            make_source(self.input)
        except ValueError as exc:
            raise ConfigError(f"{where}: {exc}") from None
        if self.input.startswith("mqtt://"):
            try:
                import paho.mqtt.client  # noqa: F401
            except ImportError:
                raise ConfigError(
                    f'{where}: an MQTT input needs paho-mqtt: pip install "mrfault[service]"'
                ) from None


def read_thresholds(path: str) -> dict[str, float]:
    """The thresholds of a JSON file, checked (``ConfigError``)."""
    try:
        data = json.loads(Path(path).read_text())
        if "thresholds" in data:  # a whole calibration's JSON
            data = data["thresholds"]
        out = {k: float(data[k]) for k in ("stiffness", "damping")}
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise ConfigError(
            f"`thresholds` file {path!r}: must be JSON with numbers 'stiffness' and "
            f"'damping' ({exc})"
        ) from None
    if not all(math.isfinite(v) and v > 0 for v in out.values()):
        raise ConfigError(f"`thresholds` file {path!r}: thresholds must be finite and > 0: {out}")
    return out


@dataclass
class ServiceConfig:
    """The whole service: its database, HTTP side, hook and monitors."""

    db: str = "monitor.sqlite"
    http: str | None = None
    token: str | None = None
    tls_cert: str | None = None
    tls_key: str | None = None
    hook: str | None = None
    reports: str | None = None
    monitors: list[MonitorConfig] = field(default_factory=list)

    def check(self) -> None:
        """Refuse a bad configuration before anything is read (``ConfigError``)."""
        if not self.monitors:
            raise ConfigError("no monitor configured")
        names = [m.name for m in self.monitors]
        if len(set(names)) != len(names):
            raise ConfigError(f"monitor names must differ: {names}")
        if sum(m.input in ("-", "stdin") for m in self.monitors) > 1:
            raise ConfigError("only one monitor can read stdin")
        for m in self.monitors:
            m.check()
        if not Path(self.db).resolve().parent.is_dir():
            raise ConfigError(f"`db` {self.db!r}: its directory does not exist")
        if self.http is not None:
            host, _ = http_address(self.http)
            if not is_loopback(host) and not self.token:
                raise ConfigError(
                    f"`http` {self.http!r} is reachable from other machines: give a `token`"
                )
        if (self.tls_cert is None) != (self.tls_key is None):
            raise ConfigError("TLS needs both `tls_cert` and `tls_key`")
        if self.tls_cert is not None and self.tls_key is not None:
            for key in ("tls_cert", "tls_key"):
                if not Path(getattr(self, key)).is_file():
                    raise ConfigError(f"`{key}` file {getattr(self, key)!r} does not exist")
            try:  # loaded once here, so that a bad pair is refused before anything runs
                ssl.SSLContext(ssl.PROTOCOL_TLS_SERVER).load_cert_chain(self.tls_cert, self.tls_key)
            except (ssl.SSLError, OSError) as exc:
                raise ConfigError(
                    f"`tls_cert` {self.tls_cert!r} and `tls_key` {self.tls_key!r}: not a "
                    f"certificate and its key in PEM ({exc})"
                ) from None


def http_address(spec: str) -> tuple[str, int]:
    """``HOST:PORT`` (or ``PORT``, on localhost) as a pair (``ConfigError``)."""
    host, _, port = spec.rpartition(":")
    try:
        number = int(port)
    except ValueError:
        raise ConfigError(f"`http` {spec!r}: must be HOST:PORT") from None
    if not 0 <= number < 65536:
        raise ConfigError(f"`http` {spec!r}: port out of range")
    return (host or "127.0.0.1"), number


def is_loopback(host: str) -> bool:
    """Whether `host` is this machine only."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def load_toml(path: str) -> ServiceConfig:
    """The configuration of a TOML file (see the module docs), not yet checked.

    Raises
    ------
    ConfigError
        For unreadable TOML or an unknown key.
    """
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover - the tomli fallback of Python 3.9 and 3.10
        try:
            import tomli as tomllib
        except ImportError:
            raise ConfigError(
                "a TOML configuration needs tomli before Python 3.11: "
                'pip install "mrfault[service]"'
            ) from None
    try:
        data: dict[str, Any] = tomllib.loads(Path(path).read_text())
    except (OSError, ValueError) as exc:
        raise ConfigError(f"configuration {path!r}: {exc}") from None
    monitors = data.pop("monitor", [])
    service_keys = {f.name for f in fields(ServiceConfig)} - {"monitors"}
    monitor_keys = {f.name for f in fields(MonitorConfig)}
    unknown = set(data) - service_keys
    if unknown:
        raise ConfigError(f"configuration {path!r}: unknown keys {sorted(unknown)}")
    out = ServiceConfig(**data)
    for i, m in enumerate(monitors):
        unknown = set(m) - monitor_keys
        if unknown:
            raise ConfigError(
                f"configuration {path!r}: monitor {i + 1}: unknown keys {sorted(unknown)}"
            )
        out.monitors.append(MonitorConfig(**m))
    return out
