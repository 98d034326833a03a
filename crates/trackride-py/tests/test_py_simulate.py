"""`simulate` equals the command's channels.csv for the same run, and hands
back writable numpy arrays of the right shape and dtype."""

import math
import threading

import numpy as np
import pytest

import trackride

DEG_PER_RAD = math.degrees(1.0)


def read_channels_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    names = [h.rsplit(" [", 1)[0] for h in header]
    units = [h.rsplit(" [", 1)[1].rstrip("]") for h in header]
    return names, units, data


@pytest.mark.parametrize("solver", ["linear", "nonlinear"])
def test_simulate_equals_cli_channels_csv(cli, tmp_path, solver):
    out = tmp_path / "run"
    cli("simulate", "--course", "iso-d", "--speed-kmh", 30, "--duration-s", 4, "--dt-s", 0.002, "--solver", solver, "--out", out)
    names, units, data = read_channels_csv(out / "channels.csv")
    run = trackride.simulate(
        trackride.Vehicle.bmp2(), "iso-d", speed_kmh=30, duration_s=4, dt_s=0.002, solver=solver
    )
    assert names[0] == "time" and names[1:] == list(run.channels)
    np.testing.assert_array_equal(run.time_s, data[:, 0])
    for k, name in enumerate(names[1:], start=1):
        x = run.channels[name]
        if run.units[name] == "rad/s":
            assert units[k] == "deg/s"
            np.testing.assert_allclose(x * DEG_PER_RAD, data[:, k], rtol=1e-15, atol=0)
        else:
            assert units[k] == run.units[name]
            np.testing.assert_array_equal(x, data[:, k], err_msg=name)


def test_arrays_are_writable_float64_of_the_run_length():
    run = trackride.simulate(trackride.Vehicle.bmp2(), "sine-7m", duration_s=2.0, dt_s=0.001, channels=["accel_seat", "pitch_rate"])
    n = 2001
    assert run.time_s.shape == (n,) and run.time_s.dtype == np.float64
    assert list(run.channels) == ["accel_seat", "pitch_rate"]
    for a in run.channels.values():
        assert isinstance(a, np.ndarray) and a.shape == (n,) and a.dtype == np.float64
        assert a.flags.writeable and a.flags.c_contiguous
    a = run.channels["accel_seat"]
    before = run.metrics["accel_seat"]["rms"]
    a[0] = 42.0
    assert run.channels["accel_seat"][0] == 42.0  # the same array, no copy
    assert run.metrics["accel_seat"]["unit"] == "m/s^2"
    assert run.metrics["accel_seat"]["rms"] == before  # taken during the run
    np.testing.assert_allclose(run.sample_rate_hz, 1000.0)


def test_a_dropped_runs_memory_serves_the_next_run_without_leaking_into_it():
    v = trackride.Vehicle.bmp2()
    first = trackride.simulate(v, "apg-bumps", duration_s=6.0)
    want = {n: a.copy() for n, a in first.channels.items()}
    for a in first.channels.values():
        a[:] = np.nan  # the buffer the next run may reuse
    del first, a
    again = trackride.simulate(v, "apg-bumps", duration_s=6.0)
    for n, a in again.channels.items():
        np.testing.assert_array_equal(a, want[n], err_msg=n)
    kept = trackride.simulate(v, "apg-bumps", duration_s=6.0)  # `again` is alive: fresh memory
    assert not np.shares_memory(kept.channels["accel_seat"], again.channels["accel_seat"])
    np.testing.assert_array_equal(kept.channels["accel_seat"], want["accel_seat"])


def test_metrics_are_the_window_statistics_of_the_arrays():
    run = trackride.simulate(trackride.Vehicle.bmp2(), "apg-bumps", duration_s=12.0)
    t0, t1 = run.window_s
    inside = (run.time_s >= t0 - 1e-12) & (run.time_s <= t1 + 1e-12)
    assert set(run.metrics) == set(run.channels)
    for name, x in run.channels.items():
        m = run.metrics[name]
        w = x[inside]
        assert m["unit"] == run.units[name] and m["n"] == w.size
        np.testing.assert_allclose(m["rms"], np.sqrt(np.mean(w * w)), rtol=1e-13, err_msg=name)
        np.testing.assert_allclose(m["mean"], np.mean(w), rtol=1e-12, atol=1e-12 * np.abs(w).max(), err_msg=name)
        np.testing.assert_allclose(m["std_dev"], np.std(w), rtol=1e-9, atol=1e-14 * np.abs(w).max(), err_msg=name)
        assert (m["min"], m["max"]) == (w.min(), w.max())


def test_to_pandas_has_a_column_per_channel():
    pd = pytest.importorskip("pandas")
    run = trackride.simulate(trackride.Vehicle.bmp2(), duration_s=1.0, channels=["accel_seat"])
    df = run.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == ["accel_seat [m/s^2]"]
    assert df.index.name == "time [s]" and len(df) == 1001


def test_threads_give_the_serial_runs():
    v = trackride.Vehicle.bmp2()
    course = trackride.Course.embedded("apg-bumps")
    want = trackride.simulate(v, course, duration_s=3.0, channels=["accel_seat"]).channels["accel_seat"]
    got = [None] * 4

    def work(k):
        got[k] = trackride.simulate(v, course, duration_s=3.0, channels=["accel_seat"]).channels["accel_seat"]

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for g in got:
        np.testing.assert_array_equal(g, want)


def test_course_constructors_match_course_files(tmp_path):
    text = """name = "s"
length_m = 50
[sine]
wavelength_m = 7
amplitude_m = 0.05
"""
    f = tmp_path / "s.toml"
    f.write_text(text)
    a = trackride.Course.from_file(f)
    b = trackride.Course.sine(wavelength_m=7, amplitude_m=0.05, length_m=50, name="s")
    s = np.linspace(0, 60, 601)
    for x, y in zip(a.heights(s), b.heights(s)):
        np.testing.assert_array_equal(x, y)
    # A profile from arrays drives like the same profile's heights.
    d = np.linspace(0.0, 100.0, 2001)
    h = 0.02 * np.sin(2 * np.pi * d / 5.0)
    p = trackride.Course.profile(d, h)
    left, right = p.heights(d)
    np.testing.assert_allclose(left, h, atol=1e-15)
    np.testing.assert_array_equal(left, right)
    assert p.length_m == pytest.approx(100.0)
    iso = trackride.Course.iso8608(length_m=200, road_class="C", seed=3)
    assert iso.kind == "ISO 8608"
    bumps = trackride.Course.bumps(
        [{"shape": "half-sine", "height_m": 0.1, "length_m": 1.0, "position_m": 10.0}], length_m=30
    )
    assert bumps.heights(np.array([10.5]))[0][0] == pytest.approx(0.1)


def test_comfort_of_a_sine_is_its_weighted_rms():
    fs = 500.0
    t = np.arange(0, 20, 1 / fs)
    x = 1.0 * np.sin(2 * np.pi * 6.3 * t)
    c = trackride.comfort(x, fs)
    np.testing.assert_allclose(c["unweighted_rms"], np.sqrt(np.mean(x**2)), rtol=1e-12)
    # Wk is about 1 at 6.3 Hz (ISO 2631-1 Table 3: 1.054).
    assert 0.95 < c["a_w"] / c["unweighted_rms"] < 1.15


def test_frf_of_the_hull_tends_to_the_road_at_low_frequency():
    r = trackride.frf(trackride.Vehicle.bmp2(), ["accel_hull_cg"], speed_kmh=10, f_min_hz=0.01, f_max_hz=20, points=50)
    f = r["frequency_hz"]
    h = r["responses"]["accel_hull_cg"]
    assert h.dtype == np.complex128 and h.shape == f.shape
    # An acceleration per metre of road: |H| / ω² → 1 as ω → 0.
    np.testing.assert_allclose(abs(h[0]) / (2 * np.pi * f[0]) ** 2, 1.0, rtol=1e-3)
