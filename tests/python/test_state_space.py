"""`trackride export state-space` checked by scipy and numpy.

scipy.io.loadmat and numpy.load read the .mat and .npz files; the system
they hold, driven over the `sine-7m` road exactly as `trackride simulate`
reads it (`trackride export road-input`), reproduces simulate's channels:
scipy.signal.lsim of the continuous system and dlsim of the discrete one.
scipy.signal.cont2discrete(method='foh') of the continuous system gives the
exported discretisation.
"""

import json
import pathlib

import numpy as np
import pytest
import scipy.io
import scipy.signal

SPEED_KMH = 30
DURATION_S = 8
DT_S = 1e-3


def _names(x):
    """A list of strings from loadmat's cell array or numpy's `<U` array."""
    return [str(np.asarray(v).squeeze()) for v in np.asarray(x).ravel()]


@pytest.fixture(scope="module")
def files(tmp_path_factory, run):
    """Every channel's state space as .mat, .npz and .json with --dt-s; the
    road input as .npz and .csv; a simulate run over the same road."""
    d = tmp_path_factory.mktemp("ss")
    for ext in ("mat", "npz", "json"):
        run("export", "state-space", "--outputs", "all", "--dt-s", DT_S, "--out", d / f"ss.{ext}")
    road = ("--course", "sine-7m", "--speed-kmh", SPEED_KMH, "--duration-s", DURATION_S, "--dt-s", DT_S)
    for ext in ("npz", "csv"):
        run("export", "road-input", *road, "--out", d / f"u.{ext}")
    run("simulate", *road, "--out", d / "sim")
    return d


@pytest.fixture(scope="module")
def mat(files):
    return scipy.io.loadmat(files / "ss.mat")


@pytest.fixture(scope="module")
def npz(files):
    with np.load(files / "ss.npz") as z:
        return {k: z[k] for k in z.files}


@pytest.fixture(scope="module")
def channels(files):
    path = files / "sim" / "channels.csv"
    with open(path) as f:
        header = f.readline().strip().split(",")
    names = [h.split(" [")[0] for h in header]
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    return {n: data[:, i] for i, n in enumerate(names)}


@pytest.fixture(scope="module")
def road(files):
    with np.load(files / "u.npz") as z:
        return z["t"].ravel(), z["u"], _names(z["input_names"])


def test_mat_and_npz_hold_the_same_system(mat, npz, files):
    for key in ("A", "B", "C", "D", "y0", "Ad", "Bd", "Cd", "Dd", "Gamma2", "dt"):
        a, b = np.atleast_2d(mat[key]), np.atleast_2d(npz[key])
        assert a.shape == b.shape, key
        assert np.array_equal(a, b), key
    for key in ("state_names", "input_names", "output_names", "output_units", "state_units"):
        assert _names(mat[key]) == _names(npz[key]), key
    for key in ("vehicle_name", "vehicle_fnv1a64", "tool", "form"):
        assert str(mat[key][0]) == str(npz[key]), key
    doc = json.loads((files / "ss.json").read_text())
    assert np.array_equal(np.array(doc["A"]), npz["A"])
    assert np.array_equal(np.array(doc["discrete"]["Bd"]), npz["Bd"])
    assert [o["name"] for o in doc["outputs"]] == _names(npz["output_names"])
    assert doc["vehicle"]["fnv1a64"] == str(npz["vehicle_fnv1a64"])
    n, m = npz["A"].shape[0], npz["B"].shape[1]
    assert npz["B"].shape == (n, m) and npz["C"].shape == (len(doc["outputs"]), n)
    assert len(_names(npz["state_names"])) == n and len(_names(npz["input_names"])) == m
    assert float(npz["dt"].squeeze()) == DT_S
    assert "BMP" in str(npz["vehicle_name"])
    assert len(str(npz["vehicle_fnv1a64"])) == 16


def test_the_road_input_is_the_road_simulate_reads(road, channels, files):
    t, u, names = road
    assert np.array_equal(t, channels["time"])
    m = len(names) // 2
    for i, name in enumerate(names[:m]):
        assert name.startswith("road_") and np.array_equal(u[:, i], channels[name]), name
    assert all(n.startswith("road_vel_") for n in names[m:])
    csv = np.loadtxt(files / "u.csv", delimiter=",", skiprows=1)
    assert np.array_equal(csv[:, 0], t) and np.array_equal(csv[:, 1:], u)


def _worst(y, names, channels):
    """Largest error of each output against simulate's channel, relative to
    the channel's largest magnitude; the worst of them."""
    worst = (0.0, "")
    for k, name in enumerate(names):
        ref = channels[name]
        err = np.max(np.abs(y[:, k] - ref)) / max(np.max(np.abs(ref)), 1e-300)
        worst = max(worst, (err, name))
    return worst


def test_lsim_reproduces_simulate(mat, road, channels):
    t, u, names = road
    assert names == _names(mat["input_names"])
    sys = scipy.signal.StateSpace(mat["A"], mat["B"], mat["C"], mat["D"])
    # At rest at t = 0 (x = 0), the road linear between samples.
    _, y, _ = scipy.signal.lsim(sys, U=u, T=t, X0=np.zeros(mat["A"].shape[0]), interp=True)
    y = y + mat["y0"].ravel()
    outputs = _names(mat["output_names"])
    assert len(outputs) > 50
    err, name = _worst(y, outputs, channels)
    assert err < 1e-6, f"{name}: {err:e}"


def test_dlsim_of_the_discretisation_reproduces_simulate(npz, road, channels):
    t, u, _ = road
    dt = float(npz["dt"].squeeze())
    # ξ₀ = x₀ − Γ₂ u₀ with x₀ = 0.
    xi0 = -npz["Gamma2"] @ u[0]
    _, y, _ = scipy.signal.dlsim((npz["Ad"], npz["Bd"], npz["Cd"], npz["Dd"], dt), u, t=t, x0=xi0)
    y = y + npz["y0"].ravel()
    err, name = _worst(y, _names(npz["output_names"]), channels)
    assert err < 1e-6, f"{name}: {err:e}"


def test_cont2discrete_foh_agrees_with_dt(npz):
    ad, bd, cd, dd, _ = scipy.signal.cont2discrete(
        (npz["A"], npz["B"], npz["C"], npz["D"]), float(npz["dt"].squeeze()), method="foh"
    )
    for key, want in (("Ad", ad), ("Bd", bd), ("Cd", cd), ("Dd", dd)):
        got = npz[key]
        scale = max(np.max(np.abs(want)), 1e-300)
        assert np.max(np.abs(got - want)) <= 1e-9 * scale, key


def test_bad_options_exit_2_naming_them(trackride_bin, tmp_path):
    import subprocess

    def fails(*args):
        done = subprocess.run([str(trackride_bin), *map(str, args)], capture_output=True, text=True)
        assert done.returncode == 2, (args, done.stderr)
        return done.stderr

    out = tmp_path / "s.mat"
    assert "--outputs lift_off_L1" in fails("export", "state-space", "--out", out, "--outputs", "lift_off_L1")
    assert "--outputs nope" in fails("export", "state-space", "--out", out, "--outputs", "accel_seat,nope")
    assert "--dt-s" in fails("export", "state-space", "--out", out, "--dt-s", "0")
    assert "--format" in fails("export", "state-space", "--out", out, "--format", "xlsx")
    assert "--out" in fails("export", "state-space", "--out", tmp_path / "s.txt")
    foreign = tmp_path / "foreign.mat"
    foreign.write_bytes(b"not trackride's")
    assert "--out" in fails("export", "state-space", "--out", foreign)
    assert foreign.read_bytes() == b"not trackride's"
    assert not out.exists()
