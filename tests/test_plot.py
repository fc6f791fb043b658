"""Tests of the figures (``mrfault.plot``): layout, labels, units, shading, saving."""

from __future__ import annotations

import sys

import numpy as np
import pytest

pytest.importorskip("mrfault._core", reason="the compiled extension is not built")
matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")  # tests never open windows
plt = pytest.importorskip("matplotlib.pyplot")
mf = pytest.importorskip("mrfault")
plot = pytest.importorskip("mrfault.plot")

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
#: Short run: 8 s of a seeded synthetic record with a stiffness fault on [3, 5) s.
DURATION, RECORD_DT, SEED = 8.0, 0.01, 1940
FAULT_START, FAULT_END, FAULT_DA = 3.0, 5.0, -0.2


@pytest.fixture(scope="module")
def run():
    rng = np.random.default_rng(SEED)
    t = np.arange(round(DURATION / RECORD_DT)) * RECORD_DT
    freq = rng.uniform(0.3, 3.0, 12)
    phase = rng.uniform(0.0, 2.0 * np.pi, 12)
    accel = 3.0 * np.sin(2.0 * np.pi * freq[:, None] * t + phase[:, None]).mean(axis=0)
    gm = mf.GroundMotion(accel * np.minimum(t, 1.0), RECORD_DT, name="synthetic")
    fault = mf.Fault.stiffness(delta_a=FAULT_DA, start=FAULT_START, end=FAULT_END)
    sim = mf.simulate(gm, fault=fault, dt=1e-3)
    res = mf.detect(sim.t, sim.x, sim.v, sim.phi)
    return sim, res


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def _spans(ax):
    """(x0, x1) in data coordinates of the shaded vertical spans of ``ax``."""
    spans = []
    for patch in ax.patches:
        box = patch.get_extents()  # display coordinates, whatever the patch class
        (x0, _), (x1, _) = ax.transData.inverted().transform([(box.x0, 0.0), (box.x1, 0.0)])
        spans.append((float(x0), float(x1)))
    return spans


def test_paper_figure_layout_labels_and_units(run):
    sim, res = run
    fig = plot.paper_figure(sim, res, title="Figure 3 test")
    axes = fig.get_axes()
    assert len(axes) == 6
    grid = np.array(axes).reshape(3, 2)
    expected_units = [["[kN]", "[kN]"], ["[-]", "[-]"], ["[1/s]", "[-]"]]
    for i in range(3):
        for j in range(2):
            ax = grid[i, j]
            assert expected_units[i][j] in ax.get_ylabel(), (i, j, ax.get_ylabel())
            assert ax.get_legend() is not None
            assert grid[0, 0].get_shared_x_axes().joined(grid[0, 0], ax)
    for ax in grid[-1]:
        assert ax.get_xlabel() == "time [s]"
    assert fig._suptitle is not None and fig._suptitle.get_text() == "Figure 3 test"

    # f and f_hat are drawn in kN, against the plant's time
    lines = grid[0, 0].get_lines()
    np.testing.assert_allclose(lines[0].get_xdata(), sim.t)
    np.testing.assert_allclose(lines[0].get_ydata(), np.asarray(sim.f) / 1e3)
    np.testing.assert_allclose(lines[1].get_ydata(), np.asarray(res.f_hat) / 1e3)
    # the residual panel shows res.residual
    np.testing.assert_allclose(grid[2, 0].get_lines()[0].get_ydata(), res.residual)

    # the fault window is shaded in every panel
    for ax in axes:
        spans = _spans(ax)
        assert len(spans) == 1
        assert spans[0][0] == pytest.approx(FAULT_START, abs=2e-3)
        assert spans[0][1] == pytest.approx(FAULT_END, abs=2e-3)


def test_paper_figure_without_fault_has_no_shading(run):
    sim, res = run

    class Healthy:  # the same run with the fault profile zeroed
        t, w, f = sim.t, sim.w, sim.f
        delta_a = np.zeros_like(np.asarray(sim.delta_a))

    fig = plot.paper_figure(Healthy, res)
    assert all(not _spans(ax) for ax in fig.get_axes())
    assert fig._suptitle is None


def test_residual_figure(run):
    _, res = run
    fig = plot.residual_figure(res, title="detect", windows=[(FAULT_START, FAULT_END)])
    axes = fig.get_axes()
    assert len(axes) == 2
    assert "[1/s]" in axes[0].get_ylabel()
    assert "[-]" in axes[1].get_ylabel()
    assert axes[1].get_xlabel() == "time [s]"
    assert len(axes[1].get_lines()) == 2  # w_hat and w_h
    for ax in axes:
        assert ax.get_legend() is not None
        assert len(_spans(ax)) == 1


def test_save_figure(run, tmp_path):
    sim, res = run
    png = tmp_path / "fig.png"
    plot.save_figure(plot.paper_figure(sim, res), png, dpi=60)
    assert png.read_bytes()[:8] == PNG_MAGIC
    assert plt.get_fignums() == []  # saved figures are released
    bare = tmp_path / "noext"
    plot.save_figure(plot.residual_figure(res), bare, dpi=60)
    assert bare.read_bytes()[:8] == PNG_MAGIC  # written under the name given


@pytest.mark.parametrize(
    "delta_a, expected",
    [
        ([0, 0, 0, 0, 0], []),
        ([0, 1, 1, 0, 0], [(1.0, 3.0)]),
        ([1, 1, 0, 0, 1], [(0.0, 2.0), (4.0, 4.0)]),
        ([0, -1, 0, 2, 2], [(1.0, 2.0), (3.0, 4.0)]),
    ],
)
def test_fault_windows(delta_a, expected):
    t = np.arange(5.0)
    assert plot.fault_windows(t, np.asarray(delta_a, dtype=float)) == expected


def test_missing_matplotlib_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib -> ImportError
    with pytest.raises(ImportError, match=r'pip install "mrfault\[plot\]"'):
        plot.require_matplotlib()


def test_alarm_figure_shades_the_alarms_by_kind(run):
    sim, res = run
    fig = plot.alarm_figure(res, threshold=(0.025, 0.03), sim=sim, title="alarms")
    ax_r, ax_a = fig.get_axes()
    assert "[1/s]" in ax_r.get_ylabel() and "dA" in ax_a.get_ylabel()
    assert ax_a.get_xlabel() == "time [s]"
    # the smoothed residual; stiffness, damping, true dA, and 4 threshold lines
    assert len(ax_r.get_lines()) == 1
    assert len(ax_a.get_lines()) == 3 + 4
    dotted = [line for line in ax_a.get_lines() if line.get_linestyle() == ":"]
    assert len(dotted) == 4
    levels = sorted({round(abs(line.get_ydata()[0]), 6) for line in dotted})
    assert levels == [0.025, 0.03]
    # one shaded run per alarm run of the verdicts, each inside the record
    alarmed = np.asarray(res.verdict) >= 1
    runs = int(np.count_nonzero(np.diff(np.concatenate(([0], alarmed.astype(int)))) == 1))
    assert runs >= 1  # the fault of the fixture raises one
    for ax in (ax_r, ax_a):
        assert len(_spans(ax)) == runs
    assert "stiffness alarm" in [t.get_text() for t in ax_a.get_legend().get_texts()]
