"""Modes and matrices from Python equal the command's JSON."""

import json

import numpy as np

import trackride


def test_modal_equals_cli_json(cli):
    want = json.loads(cli("modal", "--json").stdout)
    modes = trackride.Vehicle.bmp2().modal()
    und = want["undamped"]
    assert modes.names == [m["name"] for m in und]
    assert modes.dofs == want["dofs"]
    np.testing.assert_allclose(modes.frequencies_hz, [m["frequency_hz"] for m in und], rtol=1e-12)
    np.testing.assert_allclose(modes.shapes, [m["shape"] for m in und], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(modes.energy_shares, [m["energy_shares"] for m in und], rtol=1e-9, atol=1e-12)
    dam = want["damped"]
    d = modes.damped
    assert d.names == [m["name"] for m in dam]
    np.testing.assert_allclose(d.frequencies_hz, [m["frequency_hz"] for m in dam], rtol=1e-12)
    np.testing.assert_allclose(d.damping_ratios, [m["damping_ratio"] for m in dam], rtol=1e-10)
    np.testing.assert_allclose(d.eigenvalues, [complex(*m["eigenvalue"]) for m in dam], rtol=1e-12)


def test_matrices_equal_cli_json_and_are_numpy(cli):
    want = json.loads(cli("matrices", "--json").stdout)
    m = trackride.Vehicle.bmp2().matrices()
    n = len(m["dofs"])
    for name in ("M", "C", "K", "K_r", "C_r"):
        a = m[name]
        assert isinstance(a, np.ndarray) and a.dtype == np.float64 and a.flags.writeable
        assert a.shape == ((n, n) if name in ("M", "C", "K") else (n, len(m["stations"])))
        np.testing.assert_array_equal(a, np.array(want[name]))
    # Symmetric stiffness and damping, positive masses.
    np.testing.assert_allclose(m["K"], m["K"].T, atol=1e-6 * abs(m["K"]).max())
    assert (np.diag(m["M"]) > 0).all()


def test_mode_shapes_solve_the_eigenproblem():
    v = trackride.Vehicle.bmp2()
    m, modes = v.matrices(), v.modal()
    K, M = m["K"], m["M"]
    for f, phi in zip(modes.frequencies_hz, modes.shapes):
        w2 = (2 * np.pi * f) ** 2
        r = K @ phi - w2 * (M @ phi)
        assert np.linalg.norm(r) <= 1e-8 * np.linalg.norm(K @ phi)
    # Mass-normalised: Φ M Φᵀ = I.
    np.testing.assert_allclose(modes.shapes @ M @ modes.shapes.T, np.eye(len(modes.names)), atol=1e-9)


def test_static_wheel_loads_carry_the_weight():
    s = trackride.Vehicle.bmp2().static()
    assert isinstance(s["q"], np.ndarray)
    loads = sum(st["wheel_load_n"] for st in s["stations"])
    np.testing.assert_allclose(loads, s["total_weight_n"], rtol=1e-9)
