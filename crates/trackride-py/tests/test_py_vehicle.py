"""Vehicle paths: `with_values` equals an edited vehicle file."""

import re

import numpy as np
import pytest

import trackride


def assert_same_vehicle(a, b):
    ma, mb = a.matrices(), b.matrices()
    for name in ("M", "C", "K", "K_r", "C_r"):
        np.testing.assert_array_equal(ma[name], mb[name], err_msg=name)
    np.testing.assert_array_equal(a.modal().frequencies_hz, b.modal().frequencies_hz)


def edit(text, section, key, value):
    """`text` with `key = …` of `[section]` set to `value` (bare or the value of
    a `{ value, source }` table)."""
    start = text.index(f"[{section}]\n")
    end = text.find("\n[", start + 1)
    end = len(text) if end < 0 else end
    block = text[start:end]
    new, n = re.subn(
        rf"^{re.escape(key)}\s*=\s*(\{{\s*value\s*=\s*)?[-0-9.eE+]+",
        lambda m: f"{key} = {m.group(1) or ''}{value!r}",
        block,
        count=1,
        flags=re.M,
    )
    assert n == 1, (section, key)
    return text[:start] + new + text[end:]


def test_with_values_equals_the_edited_file(tmp_path):
    v = trackride.Vehicle.bmp2()
    text = v.to_toml()
    f = tmp_path / "heavier.toml"
    f.write_text(edit(text, "hull", "mass_kg", 14000.0))
    assert_same_vehicle(v.with_values({"hull.mass_kg": 14000.0}), trackride.Vehicle.from_file(f))


def test_get_reads_globs_and_with_values_sets_them():
    v = trackride.Vehicle.bmp2()
    rates = v.get("suspensions.*.spring.wheel_rate_n_per_m")
    assert len(rates) >= 2 and all(k.startswith("suspensions.") for k in rates)
    w = v.with_values({"suspensions.*.spring.wheel_rate_n_per_m": 123456.0})
    assert set(w.get("suspensions.*.spring.wheel_rate_n_per_m").values()) == {123456.0}
    # The original is unchanged (immutable).
    assert v.get("suspensions.*.spring.wheel_rate_n_per_m") == rates
    # The rewritten text reads back to the same vehicle.
    assert_same_vehicle(w, trackride.Vehicle.from_toml(w.to_toml()))


def test_a_path_that_matches_nothing_is_an_input_error():
    with pytest.raises(trackride.InputError, match="hull.no_such_field"):
        trackride.Vehicle.bmp2().with_values({"hull.no_such_field": 1.0})
    with pytest.raises(ValueError):
        trackride.Vehicle.bmp2().get("")
