"""Figures of the paper (Vidal, Acho & Pozo 2010, Section 4, Figures 3 and 4).

matplotlib is an optional dependency (``pip install "mrfault[plot]"``); this module imports it
only when a figure is drawn, so ``import mrfault.plot`` is cheap and works without it.

Functions
---------
paper_figure(sim, res, title=None)
    The six panels of the paper's Figures 3 and 4 for a simulated run: plant truth against
    the detector's estimates.
residual_figure(res, title=None, windows=())
    Residual and ``w_hat`` against ``w_h`` for measured data, where no plant truth exists
    (``mrfault detect --plot``).
alarm_figure(res, threshold=0.025, sim=None, title=None)
    The decision stage at work, readable with noisy sensors: the smoothed residual with the
    alarms shaded, and the fault-size estimates against their thresholds and the true size
    (``mrfault demo --noise``).
save_figure(fig, path, dpi=120)
    Write a figure to a file and release it.

Units on the axes: forces in kN, ``w`` and ``dA`` dimensionless, time in s, and the residual
``r = K (d/dt w_hat - w_h')`` in 1/s (``w`` is dimensionless and the gain ``K`` is a pure
number, as in the paper).
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

__all__ = [
    "alarm_figure",
    "fault_windows",
    "paper_figure",
    "require_matplotlib",
    "residual_figure",
    "save_figure",
]

#: Install hint used in the error raised when matplotlib is missing.
INSTALL_HINT = 'pip install "mrfault[plot]"'

#: Resolution of saved figures [dots per inch].
DEFAULT_DPI = 120

# Colours: plant truth, estimate, error, fault shading.
_TRUE = "tab:blue"
_EST = "tab:orange"
_ERR = "tab:red"
_SHADE = "tab:gray"
_LW = 0.8


def _has_display() -> bool:
    """Whether a GUI backend could open a window (X11/Wayland on Unix; always elsewhere)."""
    if sys.platform.startswith(("win", "darwin")):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def require_matplotlib() -> Any:
    """Import and return ``matplotlib.pyplot``, choosing the Agg backend when headless.

    The backend is left alone when the user chose one (``MPLBACKEND``) or pyplot is already
    imported; otherwise Agg is selected when there is no display.

    Returns
    -------
    module
        ``matplotlib.pyplot``.

    Raises
    ------
    ImportError
        If matplotlib is not installed; the message says how to install it.
    """
    try:
        import matplotlib
    except ImportError as exc:
        raise ImportError(
            f"plotting needs matplotlib, which is not installed: {INSTALL_HINT}"
        ) from exc
    if (
        "matplotlib.pyplot" not in sys.modules
        and not os.environ.get("MPLBACKEND")
        and not _has_display()
    ):
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _arr(obj: Any, name: str) -> np.ndarray:
    return np.asarray(getattr(obj, name), dtype=float)


def _on_grid(t_dst: np.ndarray, t_src: np.ndarray, y_src: np.ndarray) -> np.ndarray:
    """``y_src`` on the grid ``t_dst`` (unchanged when the grids agree)."""
    if t_src.shape == t_dst.shape and np.array_equal(t_src, t_dst):
        return y_src
    return np.interp(t_dst, t_src, y_src)


def fault_windows(t: np.ndarray, delta_a: np.ndarray) -> list[tuple[float, float]]:
    """Time intervals ``[start, end)`` on which the fault profile ``delta_a`` is non-zero.

    ``end`` is the time of the first healthy sample after the interval, or the last time of
    the grid when the fault lasts to the end.

    Parameters
    ----------
    t : numpy.ndarray
        Sample times [s].
    delta_a : numpy.ndarray
        The fault size at each sample (``Simulation.delta_a``).

    Returns
    -------
    list of (float, float)
        The intervals, in time order (empty without a fault).
    """
    t = np.asarray(t, dtype=float)
    active = np.asarray(delta_a, dtype=float) != 0.0
    if t.size == 0 or not active.any():
        return []
    # +1 where a fault run starts, -1 at the first healthy sample after it
    steps = np.diff(np.concatenate(([0], active.astype(np.int8), [0])))
    starts = np.flatnonzero(steps == 1)
    ends = np.flatnonzero(steps == -1)
    return [(float(t[i0]), float(t[min(i1, t.size - 1)])) for i0, i1 in zip(starts, ends)]


def _shade(
    axes: Iterable[Any], windows: Sequence[tuple[float, float]], labelled: Iterable[Any] = ()
) -> None:
    """Shade ``windows`` in every axes; name the shading in the legends of ``labelled``."""
    labelled = list(labelled)
    for ax in axes:
        for k, (t0, t1) in enumerate(windows):
            label = "fault active" if k == 0 and any(ax is a for a in labelled) else None
            ax.axvspan(t0, t1, color=_SHADE, alpha=0.15, lw=0, label=label)


def paper_figure(sim: Any, res: Any, title: str | None = None) -> Any:
    """The paper's Figure 3/4 layout for one simulated run.

    Parameters
    ----------
    sim : Simulation
        Output of :func:`mrfault.simulate` (uses ``t, w, f, delta_a``; with a damper
        also ``damper_force`` and ``u``: the force panel then shows ``f - F_d``, the
        excitation the observer estimates, and a voltage fault's panel the voltages).
    res : Detection
        Output of :func:`mrfault.detect` on ``sim.t, sim.x, sim.v, sim.phi`` (uses
        ``t, f_hat, w_h, residual``). It is expected on the same grid as ``sim``; another
        grid is interpolated linearly onto ``sim.t``.
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        Three rows by two columns sharing the time axis [s]:
        ``f`` and ``f_hat`` [kN] | ``|f - f_hat|`` [kN];
        ``w`` and ``w_h`` [-] | ``|w - w_h|`` [-];
        residual ``r`` [1/s] | fault profile ``dA(t)`` [-].
        Intervals with ``dA != 0`` are shaded in every panel.
    """
    plt = require_matplotlib()
    t = _arr(sim, "t")
    rt = _arr(res, "t")
    f_kn = _arr(sim, "f") / 1e3
    # Under control the observer estimates the excitation net of the damper's
    # controllable force (docs/mr_damper.md): that is what f_hat is compared with.
    controlled = getattr(sim, "damper_force", None) is not None
    if controlled:
        f_kn = f_kn - _arr(sim, "damper_force") / 1e3
    f_hat_kn = _on_grid(t, rt, _arr(res, "f_hat")) / 1e3
    w = _arr(sim, "w")
    w_h = _on_grid(t, rt, _arr(res, "w_h"))
    r = _on_grid(t, rt, _arr(res, "residual"))
    d_a = _arr(sim, "delta_a")

    fig, axes = plt.subplots(3, 2, sharex=True, figsize=(12.0, 8.5), constrained_layout=True)
    (ax_f, ax_fe), (ax_w, ax_we), (ax_r, ax_d) = axes

    f_label = r"$f - F_d$ (plant, net of the damper)" if controlled else "f (plant)"
    ax_f.plot(t, f_kn, color=_TRUE, lw=_LW, label=f_label)
    ax_f.plot(t, f_hat_kn, color=_EST, lw=_LW, ls="--", label=r"$\hat f$ (observer)")
    ax_f.set_ylabel("seismic force [kN]")
    ax_f.set_title(r"seismic force $f$ and its estimate $\hat f$")

    ax_fe.plot(t, np.abs(f_kn - f_hat_kn), color=_ERR, lw=_LW, label=r"$|f - \hat f|$")
    ax_fe.set_ylabel(r"$|f - \hat f|$ [kN]")
    ax_fe.set_title("force estimation error")

    ax_w.plot(t, w, color=_TRUE, lw=_LW, label="w (plant)")
    ax_w.plot(t, w_h, color=_EST, lw=_LW, ls="--", label=r"$w_h$ (healthy model)")
    ax_w.set_ylabel("Bouc-Wen variable [-]")
    ax_w.set_title(r"hysteretic variable $w$ and healthy model $w_h$")

    ax_we.plot(t, np.abs(w - w_h), color=_ERR, lw=_LW, label=r"$|w - w_h|$")
    ax_we.set_ylabel(r"$|w - w_h|$ [-]")
    ax_we.set_title("model mismatch (keeps an offset: hysteresis has memory)")

    ax_r.plot(t, r, color=_ERR, lw=_LW, label="r")
    ax_r.set_ylabel("residual r [1/s]")
    ax_r.set_title(r"residual $r = K\,(\dot{\hat w} - \dot w_h)$")

    u_hat = getattr(res, "u_hat", None)
    if controlled and u_hat is not None and not np.any(d_a):
        # A voltage fault has no dA: the damper's voltages instead.
        ax_d.plot(t, _arr(sim, "u"), color=_TRUE, lw=_LW, label="u (damper)")
        ax_d.plot(
            t,
            _on_grid(t, rt, np.asarray(u_hat)),
            color=_EST,
            lw=_LW,
            ls="--",
            label=r"$\hat u$ (voltage test)",
        )
        ax_d.set_ylabel("voltage [V]")
        ax_d.set_title("effective voltage and its estimate")
    else:
        ax_d.plot(t, d_a, color=_TRUE, lw=1.2, drawstyle="steps-post", label=r"$\Delta A$")
        ax_d.set_ylabel(r"fault $\Delta A(t)$ [-]")
        ax_d.set_title("fault profile")

    _shade(axes.ravel(), fault_windows(t, d_a), labelled=(ax_f, ax_d))
    for ax in axes.ravel():
        ax.grid(True, lw=0.3, alpha=0.5)
        ax.legend(loc="upper right", fontsize="small")
        ax.margins(x=0)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    if title:
        fig.suptitle(_wrapped(title, fig))
    return fig


def _wrapped(title: str, fig: Any) -> str:
    """``title`` broken into lines that fit the figure's width (a long record name ran off
    both edges of a 13-inch figure)."""
    import textwrap

    characters_per_inch = 9  # the default 12 pt title font
    width = max(40, int(fig.get_figwidth() * characters_per_inch))
    return "\n".join(textwrap.wrap(title, width)) if len(title) > width else title


def _finish(fig: Any, axes: Sequence[Any], title: str | None) -> Any:
    """Grid, legend and tight x-limits on every axes, and the title: the stacked figures'
    common last touch."""
    for ax in axes:
        ax.grid(True, lw=0.3, alpha=0.5)
        ax.legend(loc="upper right", fontsize="small")
        ax.margins(x=0)
    if title:
        fig.suptitle(_wrapped(title, fig))
    return fig


def residual_figure(
    res: Any,
    title: str | None = None,
    windows: Sequence[tuple[float, float]] = (),
) -> Any:
    """Residual and healthy-model comparison for measured data (no plant truth).

    Parameters
    ----------
    res : Detection
        Output of :func:`mrfault.detect` (uses ``t, residual, w_hat, w_h``).
    title : str, optional
        Figure title.
    windows : sequence of (start, end), optional
        Time intervals [s] to shade, e.g. a known fault window.

    Returns
    -------
    matplotlib.figure.Figure
        Two rows sharing the time axis [s]: residual ``r`` [1/s]; ``w_hat`` (from the
        measured restoring force, eq. 2) and ``w_h`` (healthy model) [-].
    """
    plt = require_matplotlib()
    t = _arr(res, "t")
    fig, (ax_r, ax_w) = plt.subplots(
        2, 1, sharex=True, figsize=(11.0, 6.0), constrained_layout=True
    )
    ax_r.plot(t, _arr(res, "residual"), color=_ERR, lw=_LW, label="r")
    ax_r.set_ylabel("residual r [1/s]")
    ax_r.set_title(r"residual $r = K\,(\dot{\hat w} - \dot w_h)$")

    ax_w.plot(t, _arr(res, "w_hat"), color=_TRUE, lw=_LW, label=r"$\hat w$ (from measured $\Phi$)")
    ax_w.plot(t, _arr(res, "w_h"), color=_EST, lw=_LW, ls="--", label=r"$w_h$ (healthy model)")
    ax_w.set_ylabel("Bouc-Wen variable [-]")
    ax_w.set_xlabel("time [s]")
    ax_w.set_title(r"$\hat w$ and healthy model $w_h$")

    _shade((ax_r, ax_w), list(windows), labelled=(ax_r,))
    return _finish(fig, (ax_r, ax_w), title)


#: Shading colours of the alarm kinds (verdict codes 1 and 2).
_KIND_COLOUR = {1: "tab:red", 2: "tab:purple"}
_KIND_NAME = {1: "stiffness alarm", 2: "damping alarm"}


def _alarm_runs(t: np.ndarray, verdict: np.ndarray) -> list[tuple[int, float, float]]:
    """Runs of samples with one alarm kind: ``(code, start, end)``."""
    runs = []
    code = np.where(np.asarray(verdict) >= 1, np.asarray(verdict), 0)
    change = np.flatnonzero(np.diff(np.concatenate(([0], code, [0]))) != 0)
    for i0, i1 in zip(change[:-1], change[1:]):
        if code[i0] != 0:
            runs.append((int(code[i0]), float(t[i0]), float(t[min(i1, t.size - 1)])))
    return runs


def alarm_figure(
    res: Any,
    threshold: float | tuple[float, float] = 0.025,
    sim: Any = None,
    title: str | None = None,
) -> Any:
    """The decision stage at work on one record, readable with noisy sensors.

    Parameters
    ----------
    res : Detection
        Output of :func:`mrfault.detect` (uses ``t, smoothed_residual, stiffness,
        damping, verdict``).
    threshold : float or (float, float), default 0.025
        The alarm thresholds on ``|dA|`` the detection used: both kinds, or
        ``(stiffness, damping)``.
    sim : Simulation, optional
        The plant run, for the true fault size ``sim.delta_a`` (and its window, shaded).
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        Two rows sharing the time axis [s]: the decision stage's smoothed residual
        [1/s], alarms shaded by kind; the estimated
        stiffness and damping sizes ``dA`` with ``+-threshold`` and the true ``dA``.
    """
    plt = require_matplotlib()
    t = _arr(res, "t")
    h_s, h_d = (threshold, threshold) if np.isscalar(threshold) else threshold
    fig, (ax_r, ax_a) = plt.subplots(
        2, 1, sharex=True, figsize=(11.0, 6.0), constrained_layout=True
    )
    # The smoothed residual only: with noisy sensors the raw r (eq 16, in the paper's
    # figure) is noise a hundred times larger, which would bury it.
    ax_r.plot(t, _arr(res, "smoothed_residual"), color="black", lw=_LW, label="smoothed residual")
    ax_r.set_ylabel("residual [1/s]")
    ax_r.set_title("the decision stage's smoothed residual, alarms shaded")

    ax_a.plot(t, _arr(res, "stiffness"), color=_KIND_COLOUR[1], lw=_LW, label="stiffness dA")
    ax_a.plot(t, _arr(res, "damping"), color=_KIND_COLOUR[2], lw=_LW, label="damping dA")
    for h, colour in ((h_s, _KIND_COLOUR[1]), (h_d, _KIND_COLOUR[2])):
        for sign in (1.0, -1.0):
            ax_a.axhline(sign * h, color=colour, lw=0.6, ls=":")
    if sim is not None:
        truth = _on_grid(t, _arr(sim, "t"), _arr(sim, "delta_a"))
        ax_a.plot(t, truth, color="black", lw=1.2, ls="--", label="true dA")
    ax_a.set_ylabel("fault size dA [-]")
    ax_a.set_xlabel("time [s]")
    ax_a.set_title("fault-size estimates, thresholds (dotted) and alarms (shaded)")

    seen: set[int] = set()
    for code, t0, t1 in _alarm_runs(t, _arr(res, "verdict")):
        for ax in (ax_r, ax_a):
            label = _KIND_NAME[code] if ax is ax_a and code not in seen else None
            ax.axvspan(t0, t1, color=_KIND_COLOUR[code], alpha=0.15, lw=0, label=label)
        seen.add(code)
    return _finish(fig, (ax_r, ax_a), title)


def save_figure(fig: Any, path: str | os.PathLike, dpi: int = DEFAULT_DPI) -> None:
    """Save ``fig`` to ``path`` and close it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure (closed afterwards, even when saving fails).
    path : str or os.PathLike
        The file; its suffix names the format, PNG without one.
    dpi : int, default 120
        Resolution [dots per inch].

    Raises
    ------
    ImportError
        If matplotlib is not installed.
    OSError
        If the file cannot be written.
    """
    plt = require_matplotlib()
    path = os.fspath(path)
    # Without a suffix matplotlib would append ".png" to the name; write the name as given.
    fmt = None if os.path.splitext(path)[1] else "png"
    try:
        fig.savefig(path, dpi=dpi, format=fmt)
    finally:
        plt.close(fig)


def __dir__() -> list[str]:
    return sorted(__all__)
