"""``mrfault monitor``: the always-on service around :class:`mrfault.Monitor`.

One idea per module: :mod:`.samples` (lines to samples, bad input counted),
:mod:`.sources` (stdin, TCP, MQTT), :mod:`.store` (SQLite: events, trend, heartbeats,
checkpoints), :mod:`.hooks` (the alarm hook), :mod:`.config` (command line and TOML,
checked before anything is read), :mod:`.report` (the post-earthquake report),
:mod:`.http` and :mod:`.dashboard` (health, metrics, the live page), :mod:`.runner` (the
loop of each monitor and the service). See docs/running-for-years.md.
"""

from __future__ import annotations

from .config import ConfigError, MonitorConfig, ServiceConfig, load_toml
from .runner import MonitorRunner, run_service
from .store import EVENT_COLUMNS, Store

__all__ = [
    "EVENT_COLUMNS",
    "ConfigError",
    "MonitorConfig",
    "MonitorRunner",
    "ServiceConfig",
    "Store",
    "load_toml",
    "run_service",
]
