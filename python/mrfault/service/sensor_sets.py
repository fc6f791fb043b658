"""Which sensor set a monitor of the service runs with, and its Monitor.

A monitor's set is its configuration's ``channels`` (with ``masses`` for the floors), or,
when the configuration names none, the set of the first header it reads: the paper's
``x, v, phi`` until then. Whether a combination of channels is a set, and which, is the
core's table (``SensorSet::takes``): the Monitor's constructor says so, and its error
lists every set with its channels.
"""

from __future__ import annotations

from typing import Any

from .config import MonitorConfig
from .samples import CHANNELS, MEASURED

__all__ = ["configured", "monitor_channels", "new_monitor"]


def configured(cfg: MonitorConfig) -> tuple[tuple[str, ...], int] | None:
    """The measured channels (in :data:`~.samples.MEASURED` order) and floor count the
    configuration states, or None if it states no set (``channels`` omitted)."""
    if cfg.channels is None:
        return None
    names = {c.strip() for c in cfg.channels.split(",") if c.strip()}
    unknown = sorted(names - set(MEASURED))
    if unknown:
        raise ValueError(
            f"`channels` = {cfg.channels!r}: unknown channels {unknown} (the channels are "
            f"{', '.join(MEASURED)}; floors come with `masses`)"
        )
    return tuple(c for c in MEASURED if c in names), floors_of(cfg)


def floors_of(cfg: MonitorConfig) -> int:
    """The floors the configuration's ``masses`` give (0 without)."""
    return 0 if cfg.masses is None else len(cfg.masses) - 1


def monitor_channels(measured: tuple[str, ...], floors: int) -> tuple[str, ...]:
    """The Monitor's ``channels`` for a header's measured channels and floors."""
    return (*measured, "a_floors") if floors else measured


def new_monitor(
    cfg: MonitorConfig,
    measured: tuple[str, ...] = CHANNELS,
    floors: int = 0,
    thresholds: dict[str, float] | None = None,
) -> Any:
    """A fresh Monitor of `cfg` for the set of `measured` with `floors` floors.

    Raises
    ------
    ValueError
        If the channels are no sensor set (the message lists the sets and their
        channels), or floors are named and `cfg` gives no ``masses`` for them (or other
        counts).
    """
    import mrfault as mf

    params = None
    if cfg.params is not None:
        params = mf.IsolatorParams.from_json(cfg.params, strict=True)
    options: dict[str, Any] = {}
    if measured != CHANNELS or floors:
        if floors != floors_of(cfg):
            raise ValueError(
                f"{floors} floor columns (a_floor1 ..), the configuration's `masses` give "
                f"{floors_of(cfg)} floors"
            )
        options = {"channels": monitor_channels(measured, floors)}
        if floors:
            options["masses"] = cfg.masses
    elif cfg.masses is not None:
        raise ValueError("`masses` go with a set that has floors (building, accelerometers)")
    try:
        return mf.Monitor(params=params, dt=cfg.dt, lag=cfg.lag, threshold=thresholds, **options)
    except mf.InputError as exc:
        if exc.name == "channels":
            given = ", ".join(monitor_channels(measured, floors))
            floors_note = " (the `masses` add the floors, a_floors)" if floors else ""
            raise ValueError(f"channels {given}{floors_note}: {exc.problem}") from None
        raise
