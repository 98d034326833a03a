"""Every error class raises InputError (a ValueError) with the message the
command prints: file, line, column and field."""

import pytest

import trackride
from conftest import cli_error


def test_error_classes():
    assert issubclass(trackride.InputError, ValueError)
    assert issubclass(trackride.SimulationError, Exception)
    assert not issubclass(trackride.SimulationError, ValueError)


def test_bad_vehicle_file_as_the_cli_says(cli, tmp_path):
    text = trackride.Vehicle.bmp2().to_toml().replace("[hull]\n", "[hull]\nno_such_key = 1\n", 1)
    f = tmp_path / "bad.toml"
    f.write_text(text)
    want = cli_error(cli("modal", "--vehicle", f, ok=False))
    with pytest.raises(trackride.InputError) as e:
        trackride.Vehicle.from_file(f)
    assert str(e.value) == want
    assert str(f) in want and "no_such_key" in want


def test_bad_value_names_the_field(cli, tmp_path):
    text = trackride.Vehicle.bmp2().to_toml()
    i = text.index("[hull]")
    j = text.index("mass_kg", i)
    k = text.index("\n", j)
    f = tmp_path / "negative.toml"
    f.write_text(text[:j] + "mass_kg = -5.0" + text[k:])
    want = cli_error(cli("modal", "--vehicle", f, ok=False))
    with pytest.raises(trackride.InputError) as e:
        trackride.Vehicle.from_file(f)
    assert str(e.value) == want and "hull.mass_kg" in want


def test_bad_course_file_as_the_cli_says(cli, tmp_path):
    f = tmp_path / "course.toml"
    f.write_text('name = "c"\nlength_m = 100\n[sine]\nwavelength_m = "seven"\namplitude_m = 0.05\n')
    want = cli_error(cli("simulate", "--course", f, "--duration-s", 1, "--out", tmp_path / "o", ok=False))
    with pytest.raises(trackride.InputError) as e:
        trackride.Course.from_file(f)
    assert str(e.value) == want and "sine.wavelength_m" in want


def test_bad_study_file_as_the_cli_says(cli, tmp_path):
    f = tmp_path / "study.toml"
    f.write_text(
        'name = "s"\n[[parameters]]\npath = "hull.mass_kg"\nrange = [1, 2]\n'
        '[sampling]\nmethod = "lhs"\nsamples = 4\n'
        '[[objectives]]\nname = "x"\nmetric = "rms"\nchannel = "no_such_channel"\n'
    )
    want = cli_error(cli("study", f, "--out", tmp_path / "o", ok=False))
    with pytest.raises(trackride.InputError) as e:
        trackride.study(f)
    assert str(e.value) == want and "objectives[0].channel" in want


def test_dict_spec_errors_name_the_dict():
    spec = {
        "name": "s",
        "parameters": [{"path": "hull.mass_kg", "range": [1.0, 2.0]}],
        "sampling": {"method": "lhs", "samples": 0},
        "objectives": [{"name": "x", "metric": "rms", "channel": "accel_seat"}],
    }
    with pytest.raises(trackride.InputError, match=r"^<dict>:\d+:\d+: sampling.samples: "):
        trackride.study(spec)


def test_bad_arguments_are_input_errors():
    v = trackride.Vehicle.bmp2()
    with pytest.raises(trackride.InputError, match="speed_kmh -1"):
        trackride.simulate(v, speed_kmh=-1)
    with pytest.raises(trackride.InputError, match="no channel `nope`"):
        trackride.simulate(v, duration_s=1, channels=["nope"])
    with pytest.raises(trackride.InputError, match="solver"):
        trackride.simulate(v, duration_s=1, solver="euler")
    with pytest.raises(trackride.InputError, match="no embedded course"):
        trackride.Course.embedded("nowhere")
    with pytest.raises(trackride.InputError, match="weighting"):
        trackride.comfort([0.0] * 1000, 100.0, weighting="wx")
