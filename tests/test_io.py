"""Tests of mrfault.io: measurement and record files, units in headers, the time grid.

The unit factors below are this test's own copy (from the SI definitions), not
``mrfault.io.UNITS``, so that a wrong factor in the library fails here.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

mf = pytest.importorskip("mrfault")
io = mf.io

G = 9.80665  # standard gravity, exact by definition (CGPM 1901)

#: Two roundings separate a value written in another unit from its SI value: the file's
#: decimal (repr of value/factor, exact to half an ulp) and the multiplication by the
#: factor on reading (half an ulp); a factor such as 1e-3 is itself rounded (half an ulp).
ROUNDING_RTOL = 4 * np.finfo(np.float64).eps

#: Per column of a measurement file: unit -> factor to SI.
MEASUREMENT_UNITS = {
    "t": {"s": 1.0, "ms": 1e-3},
    "x": {"m": 1.0, "cm": 1e-2, "mm": 1e-3},
    "v": {"m/s": 1.0, "cm/s": 1e-2, "mm/s": 1e-3},
    "phi": {"N": 1.0, "kN": 1e3},
}
#: The acceleration column of a record file: unit -> factor to SI.
RECORD_UNITS = {"g": G, "m/s^2": 1.0, "cm/s^2": 1e-2}

SEED = 2010
DT = 1e-3  # s, the paper's sampling step


def signals(n: int = 400, seed: int = SEED) -> dict[str, np.ndarray]:
    """Seeded SI signals on the grid k DT, of magnitudes like the paper's experiment."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) * DT
    return {
        "t": t,
        "x": 0.05 * np.sin(2 * np.pi * 0.7 * t + rng.uniform(0, 6)),
        "v": 0.2 * np.cos(2 * np.pi * 0.7 * t + rng.uniform(0, 6)),
        "phi": 2e5 * np.sin(2 * np.pi * 0.7 * t + rng.uniform(0, 6)),
    }


def write_measurements(path: Path, data: dict[str, np.ndarray], units: dict[str, str]) -> Path:
    """A CSV with a header ``name [unit]`` (no brackets for an empty unit), values divided
    by the unit's factor."""
    names = list(data)
    header = ",".join(f"{n} [{units[n]}]" if units.get(n) else n for n in names)
    columns = [data[n] / (MEASUREMENT_UNITS[n][units[n]] if units.get(n) else 1.0) for n in names]
    rows = [",".join(map(repr, row)) for row in np.column_stack(columns).tolist()]
    path.write_text(header + "\n" + "\n".join(rows) + "\n")
    return path


def line_of(text: str, fragment: str) -> int:
    """The 1-based line of ``text`` that starts with ``fragment``."""
    for number, line in enumerate(text.splitlines(), start=1):
        if line.startswith(fragment):
            return number
    raise AssertionError(fragment)


# --------------------------------------------------------------------------------------
# Units in the header
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "column, unit",
    [(column, unit) for column, units in MEASUREMENT_UNITS.items() for unit in units],
)
def test_every_measurement_unit_is_converted_to_si(tmp_path, column, unit):
    data = signals()
    path = write_measurements(tmp_path / "m.csv", data, {column: unit})
    read = io.read_measurements(path)
    for name in ("t", "x", "v", "phi"):
        np.testing.assert_allclose(read[name], data[name], rtol=ROUNDING_RTOL, atol=0)


def test_all_units_at_once_and_brackets_of_either_kind(tmp_path):
    data = signals()
    units = {"t": "ms", "x": "mm", "v": "cm/s", "phi": "kN"}
    path = write_measurements(tmp_path / "m.csv", data, units)
    text = path.read_text().replace("x [mm]", "X (mm)", 1)  # case and round brackets
    path.write_text(text)
    read = io.read_measurements(path)
    for name in data:
        np.testing.assert_allclose(read[name], data[name], rtol=ROUNDING_RTOL, atol=0)


def test_no_unit_means_si_and_values_are_read_exactly(tmp_path):
    data = signals()
    read = io.read_measurements(write_measurements(tmp_path / "m.csv", data, {}))
    for name in data:  # repr round-trips: the same bits
        np.testing.assert_array_equal(read[name], data[name])


@pytest.mark.parametrize(
    "header, unit, quantity",
    [
        ("t [min],x,v,phi", "min", "time"),
        ("t,x [in],v,phi", "in", "length"),
        ("t,x,v [km/h],phi", "km/h", "velocity"),
        ("t,x,v,phi [lbf]", "lbf", "force"),
        ("t,x [N],v,phi", "N", "length"),  # a unit of another quantity
        ("t,x,v [m],phi", "m", "velocity"),
    ],
)
def test_an_unknown_unit_is_refused_naming_it(tmp_path, header, unit, quantity):
    path = tmp_path / "m.csv"
    path.write_text(header + "\n0,0,0,0\n0.001,0,0,0\n")
    with pytest.raises(mf.InputError) as info:
        io.read_measurements(path)
    message = str(info.value)
    assert message.startswith(f"{path}:1: unsupported {quantity} unit {unit!r}")
    assert "use one of" in message


def test_units_of_columns_not_read_are_ignored(tmp_path):
    path = tmp_path / "m.csv"
    path.write_text("t [s],w [furlong],x,v,phi,note [?]\n0,1,0,0,0,a\n0.001,1,0,0,0,b\n")
    read = io.read_measurements(path)
    assert set(read) == {"t", "x", "v", "phi"}


@pytest.mark.parametrize("unit, factor", sorted(RECORD_UNITS.items()))
def test_record_units(tmp_path, unit, factor):
    accel = np.random.default_rng(SEED).normal(0.0, 1.0, 50)
    path = tmp_path / "rec.csv"
    rows = "".join(f"{k * 0.01!r},{a!r}\n" for k, a in enumerate(accel.tolist()))
    path.write_text(f"time [s],acc [{unit}]\n" + rows)
    read, dt, name = io.read_record_csv(path)
    np.testing.assert_allclose(read, accel * factor, rtol=ROUNDING_RTOL, atol=0)
    assert dt == pytest.approx(0.01, rel=1e-12)
    assert name == "rec"
    gm = mf.records.read_csv(path)  # the records module reads through mrfault.io
    np.testing.assert_array_equal(gm.accel, read)


def test_record_time_in_milliseconds(tmp_path):
    path = tmp_path / "rec.csv"
    path.write_text("t [ms],a [g]\n0,0.1\n10,0.2\n20,0.3\n")
    accel, dt, _ = io.read_record_csv(path)
    assert dt == pytest.approx(0.01, rel=1e-12)
    np.testing.assert_allclose(accel, np.array([0.1, 0.2, 0.3]) * G, rtol=ROUNDING_RTOL)


def test_record_unknown_unit(tmp_path):
    path = tmp_path / "rec.csv"
    path.write_text("t,a [ft/s^2]\n0,0\n0.01,0\n")
    with pytest.raises(mf.InputError, match=re.escape(":1: unsupported acceleration unit")):
        io.read_record_csv(path)


# --------------------------------------------------------------------------------------
# The time grid: jitter, float32 rounding, dropped samples
# --------------------------------------------------------------------------------------


def test_jitter_within_the_tolerance_is_accepted_on_the_fitted_grid(tmp_path):
    data = signals(n=2000)
    rng = np.random.default_rng(SEED)
    # Uniform jitter up to half the tolerance: far beyond the core's own 1e-3 dt.
    jitter = rng.uniform(-0.5, 0.5, data["t"].size) * io.TIME_RTOL * DT
    data["t"] = data["t"] + jitter
    assert np.max(np.abs(jitter)) > io.CORE_TIME_RTOL * DT  # the core alone would refuse
    with pytest.raises(mf.InputError, match="uniformly spaced"):
        mf.detect(data["t"], data["x"], data["v"], data["phi"])
    read = io.read_measurements(write_measurements(tmp_path / "m.csv", data, {}))
    n = read["t"].size
    step = (data["t"][-1] - data["t"][0]) / (n - 1)
    np.testing.assert_allclose(read["t"], data["t"][0] + step * np.arange(n), rtol=0, atol=1e-15)
    mf.detect(read["t"], read["x"], read["v"], read["phi"])  # now on a grid the core takes


def test_float32_time_stamps_are_accepted(tmp_path):
    # 100 s at 1 kHz stored as float32: rounding up to 100 s * 2**-24 = 6e-3 dt, beyond
    # the core's 1e-3 dt and within io.TIME_RTOL (the limit is 0.01 * 2**24 dt = 168 s).
    n = 100_001
    t32 = (np.arange(n) * DT).astype(np.float32).astype(np.float64)
    rounding = np.max(np.abs(t32 - np.arange(n) * DT)) / DT
    assert io.CORE_TIME_RTOL < rounding < io.TIME_RTOL
    path = tmp_path / "f32.csv"
    path.write_text("t,x,v,phi\n" + "".join(f"{t!r},0,0,0\n" for t in t32.tolist()))
    t, dt = io.uniform_grid(io.read_measurements(path)["t"])
    assert dt == pytest.approx(DT, rel=1e-9)
    np.testing.assert_allclose(t, np.arange(n) * dt, rtol=0, atol=1e-12)


def test_stamps_the_core_takes_are_returned_as_read():
    t = np.arange(1000) * DT + 1e-4 * DT  # off by less than the core's tolerance
    out, dt = io.uniform_grid(t)
    assert out is t or np.array_equal(out, t)
    assert dt == pytest.approx(DT, rel=1e-12)


def _file_with_comments(t: np.ndarray) -> str:
    """A measurement file of stamps ``t`` with a comment and blank lines among the rows."""
    rows = [f"{tk!r},0,0,0" for tk in t.tolist()]
    rows.insert(len(rows) // 3, "# operator note")
    rows.insert(2 * len(rows) // 3, "")
    return "# logged by a DAQ\nt,x,v,phi\n" + "\n".join(rows) + "\n"


@pytest.mark.parametrize("dropped", [1, 2, 250, 498])
def test_a_dropped_sample_is_named_at_its_line(tmp_path, dropped):
    t = np.delete(np.arange(500) * DT, dropped)
    text = _file_with_comments(t)
    path = tmp_path / "m.csv"
    path.write_text(text)
    after = float(t[dropped])  # the first sample after the gap is now at index `dropped`
    line = line_of(text, f"{after!r},")
    with pytest.raises(mf.InputError) as info:
        io.read_measurements(path)
    message = str(info.value)
    assert message.startswith(f"{path}:{line}: time is not uniformly sampled: sample {dropped} ")
    assert "about 1 sample(s) missing" in message
    assert "resample" in message


def test_several_dropped_samples_are_counted(tmp_path):
    t = np.delete(np.arange(300) * DT, [100, 101, 102])
    path = tmp_path / "m.csv"
    path.write_text("t,x,v,phi\n" + "".join(f"{tk!r},0,0,0\n" for tk in t.tolist()))
    with pytest.raises(mf.InputError, match=r":102: .*sample 100 .*about 3 sample\(s\) missing"):
        io.read_measurements(path)


def test_a_repeated_sample_is_named_at_its_line(tmp_path):
    t = np.arange(100) * DT
    t = np.insert(t, 41, t[40])
    path = tmp_path / "m.csv"
    path.write_text("t,x,v,phi\n" + "".join(f"{tk!r},0,0,0\n" for tk in t.tolist()))
    with pytest.raises(mf.InputError, match=r"m\.csv:43: time must increase"):
        io.read_measurements(path)


def test_jitter_beyond_the_tolerance_is_refused_at_its_sample(tmp_path):
    t = np.arange(200) * DT
    t[120] += 3 * io.TIME_RTOL * DT  # one late stamp
    path = tmp_path / "m.csv"
    path.write_text("t,x,v,phi\n" + "".join(f"{tk!r},0,0,0\n" for tk in t.tolist()))
    with pytest.raises(mf.InputError) as info:
        io.read_measurements(path)
    assert str(info.value).startswith(f"{path}:122: time is not uniformly sampled: sample 120 ")
    assert f"tolerance {io.TIME_RTOL:g} of the step" in str(info.value)


def test_a_slow_drift_is_refused_off_the_grid():
    steps = DT * (1 + 0.9 * io.TIME_RTOL * np.where(np.arange(100) < 50, 1.0, -1.0))
    t = np.concatenate([[0.0], np.cumsum(steps)])
    with pytest.raises(
        mf.InputError, match=r"t:\d+: time is not uniformly sampled: .*off the grid"
    ):
        io.uniform_grid(t)


# --------------------------------------------------------------------------------------
# Writing, and the reader's other errors
# --------------------------------------------------------------------------------------


def test_write_then_read_round_trips_the_bits(tmp_path):
    sim = mf.simulate(mf.GroundMotion(np.sin(np.arange(300) * 0.05), dt=0.01), duration=2.0)
    columns = (("t", "s"), ("x", "m"), ("v", "m/s"), ("phi", "N"), ("delta_a", "-"))
    path = tmp_path / "sim.csv"
    assert io.write_csv(path, columns, sim) == len(sim)
    read = io.read_measurements(path)
    for name, _ in columns:
        np.testing.assert_array_equal(read[name], getattr(sim, name))


@pytest.mark.parametrize(
    "text, fragment",
    [
        ("", "m.csv:1: empty file"),
        ("t,x,v,phi\n", "m.csv:2: no data rows"),
        ("t,x,v,phi\n0,0,0,0\n0.001,0,0\n", "m.csv:3: 3 fields, but the header has 4"),
        ("t,x,v,phi\n0,0,0,0\n0.001,0,x,0\n", "m.csv:3: column 'v': not a number: 'x'"),
        ("t,x,v,phi\n0,0,0,0\n0.001,0,inf,0\n", "m.csv:3: column 'v': not a finite number"),
        ("t,x,v,phi\n0,0,0,0\n", "need at least 2 samples"),
    ],
)
def test_malformed_measurement_files(tmp_path, text, fragment):
    path = tmp_path / "m.csv"
    path.write_text(text)
    with pytest.raises(mf.InputError, match=re.escape(fragment)):
        io.read_measurements(path)


def test_the_cli_reads_units_too(tmp_path, capsys):
    cli = pytest.importorskip("mrfault.cli")
    data = signals(n=600)
    si = write_measurements(tmp_path / "si.csv", data, {})
    scaled = write_measurements(
        tmp_path / "scaled.csv", data, {"t": "ms", "x": "mm", "v": "mm/s", "phi": "kN"}
    )
    assert cli.main(["detect", str(si), "-o", str(tmp_path / "r1.csv")]) == 0
    assert cli.main(["detect", str(scaled), "-o", str(tmp_path / "r2.csv")]) == 0
    r1 = np.loadtxt(tmp_path / "r1.csv", delimiter=",", skiprows=1)[:, 1]
    r2 = np.loadtxt(tmp_path / "r2.csv", delimiter=",", skiprows=1)[:, 1]
    # The inputs agree to ROUNDING_RTOL; the residual differentiates w_hat (a difference of
    # Phi and alpha0 kappa x) through the spline, which amplifies their rounding by up to
    # ~|Phi| / |Phi - alpha0 kappa x| and ~1/dt relative to the signal: 1e-9 of max|r|.
    np.testing.assert_allclose(r2, r1, rtol=0, atol=1e-9 * np.max(np.abs(r1)))
    capsys.readouterr()


def test_one_reader_in_the_package():
    # The CSV reading, _is_number and the time-grid check live in mrfault.io only.
    package = Path(mf.__file__).resolve().parent
    for path in package.rglob("*.py"):
        if path.name == "__init__.py" and path.parent == package / "io":
            continue
        source = path.read_text(encoding="utf-8")
        for needle in ("def _is_number", "csv.reader", "loadtxt", "np.median(steps"):
            assert needle not in source, (path, needle)
