"""Ride limit, calibration and measured comparison from Python equal the
command's JSON for the same input."""

import json

import numpy as np
import pytest

import trackride


def test_ride_limit_equals_cli_json(cli):
    want = json.loads(cli("ride-limit", "--json").stdout)
    got = trackride.ride_limit()
    assert [lv["level"]["class"] for lv in got["levels"]] == [lv["class"] for lv in want["levels"]]
    found = 0
    for g, w in zip(got["levels"], want["levels"]):
        (status, outcome), = g["outcome"].items()
        assert w["status"] == {"Found": "found", "BelowRange": "below_range", "BeyondRange": "beyond_range"}[status]
        if status == "Found":
            found += 1
            np.testing.assert_allclose(outcome["speed_mps"] * 3.6, w["speed_kmh"], rtol=1e-12)
    assert found >= 3


def test_calibrate_equals_cli_json(cli, root, tmp_path):
    spec = root / "examples" / "calibrate-table4.toml"
    want = json.loads(cli("calibrate", spec, "--out", tmp_path / "cal", "--json").stdout)
    got = trackride.calibrate(spec)
    assert [p["path"] for p in got["parameters"]] == [p["path"] for p in want["parameters"]]
    np.testing.assert_allclose([p["fitted"] for p in got["parameters"]], [p["fitted"] for p in want["parameters"]], rtol=1e-12)
    np.testing.assert_allclose(got["cost_final"], want["cost_final"], rtol=1e-12)
    # The fitted vehicle is the calibrated.toml the command wrote.
    written = trackride.Vehicle.from_file(tmp_path / "cal" / "calibrated.toml")
    np.testing.assert_array_equal(got["fitted_vehicle"].matrices()["K"], written.matrices()["K"])


def test_compare_gives_the_measured_and_simulated_channels(root):
    c = trackride.compare(root / "examples" / "measured-bmp2-synthetic")
    assert c["channels"]
    for ch in c["channels"]:
        assert ch["measured"].shape == ch["simulated"].shape == c["time_s"].shape
        # The synthetic set is the model's own response plus noise: they agree.
        r = np.corrcoef(ch["measured"], ch["simulated"])[0, 1]
        assert r > 0.5, (ch["name"], r)


def test_missing_manifest_is_an_input_error(tmp_path):
    with pytest.raises(trackride.InputError, match="manifest.toml"):
        trackride.compare(tmp_path)
