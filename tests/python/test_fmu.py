"""`trackride export fmu` checked by FMPy.

fmpy.validation.validate_fmu finds no problem in the FMU; fmpy.simulate_fmu runs it
over the `sine-7m` road as `trackride simulate` reads it (`trackride export
road-input`), the road rate over each communication step being the
first-order hold `(r[k+1] - r[k]) / dt`, and reproduces simulate's channels:
to 1e-6 relative with the linear solver, within the nonlinear solver's
accuracy with the nonlinear one. Constant forces in the suspension units
move the static deflections by force / wheel rate, and one force on one
unit gives the static equilibrium that the exported matrices (numpy.linalg)
predict for every output.
"""

import json
import pathlib
import shutil
import subprocess
import sys

import fmpy
import numpy as np
from fmpy.validation import validate_fmu
import pytest

SPEED_KMH = 15
DURATION_S = 8
DT_S = 1e-3


@pytest.fixture(scope="module")
def files(tmp_path_factory, run):
    """FMUs (linear, nonlinear, every linear channel), the road input, and
    the simulate runs over the same road."""
    d = tmp_path_factory.mktemp("fmu")
    run("export", "fmu", "--out", d / "bmp2.fmu")
    run("export", "fmu", "--solver", "nonlinear", "--out", d / "bmp2-nl.fmu")
    road = ("--course", "sine-7m", "--speed-kmh", SPEED_KMH, "--duration-s", DURATION_S, "--dt-s", DT_S)
    run("export", "road-input", *road, "--out", d / "u.npz")
    run("simulate", *road, "--out", d / "sim")
    run("simulate", *road, "--solver", "nonlinear", "--out", d / "sim-nl")
    run("export", "state-space", "--outputs", "all", "--out", d / "ss.npz")
    linear = [str(n) for n in np.load(d / "ss.npz")["output_names"] if not str(n).startswith("road_")]
    run("export", "fmu", "--outputs", ",".join(linear), "--out", d / "all.fmu")
    (d / "matrices.json").write_text(run("matrices", "--json").stdout)
    return d


def _channels(path):
    """simulate's channels.csv in SI units (its angular rates are in deg/s)."""
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    out = {}
    for i, h in enumerate(header):
        name, unit = h.split(" [")
        out[name] = np.deg2rad(data[:, i]) if unit.rstrip("]") == "deg/s" else data[:, i]
    return out


def _road_signals(path):
    """FMPy's input table: at each sample the road height and the rate to
    the next sample (held over the step: the first-order hold)."""
    with np.load(path) as z:
        t, u, names = z["t"].ravel(), z["u"], [str(n) for n in z["input_names"]]
    heights = [i for i, n in enumerate(names) if not n.startswith("road_vel_")]
    dtype = [("time", np.float64)]
    dtype += [(names[i], np.float64) for i in heights]
    dtype += [("road_vel_" + names[i][len("road_"):], np.float64) for i in heights]
    dtype += [("force_" + names[i][len("road_"):], np.float64) for i in heights]
    table = np.zeros(len(t), dtype=dtype)
    table["time"] = t
    for i in heights:
        r = u[:, i]
        rate = np.empty_like(r)
        rate[:-1] = np.diff(r) / np.diff(t)
        rate[-1] = rate[-2]
        table[names[i]] = r
        table["road_vel_" + names[i][len("road_"):]] = rate
    return table


def _outputs(path):
    md = fmpy.read_model_description(str(path))
    return [v.name for v in md.modelVariables if v.causality == "output"]


def _simulate(path, stop_s, interval_s, **kw):
    return fmpy.simulate_fmu(
        str(path),
        fmi_type="CoSimulation",
        start_time=0.0,
        stop_time=stop_s,
        output_interval=interval_s,
        output=_outputs(path),
        **kw,
    )


def test_fmpy_validates_the_fmus(files):
    for name in ("bmp2.fmu", "bmp2-nl.fmu", "all.fmu"):
        assert validate_fmu(str(files / name)) == [], name


def test_the_model_description_names_inputs_outputs_and_parameters(files):
    md = fmpy.read_model_description(str(files / "bmp2.fmu"))
    assert md.fmiVersion == "3.0" and md.coSimulation is not None
    by_name = {v.name: v for v in md.modelVariables}
    stations = [n[len("force_"):] for n in by_name if n.startswith("force_")]
    assert len(stations) == 12
    for st in stations:
        assert by_name[f"road_{st}"].causality == "input" and by_name[f"road_{st}"].unit == "m"
        assert by_name[f"road_vel_{st}"].unit == "m/s"
        assert by_name[f"force_{st}"].unit == "N"
        assert by_name[f"susp_defl_{st}"].causality == "output"
    assert by_name["accel_seat"].unit == "m/s^2"
    assert by_name["pitch_rate"].unit == "rad/s"
    assert by_name["vehicle_hash"].start == json.loads(
        (files / "sim" / "summary.json").read_text()
    )["vehicle"]["fnv1a64"]
    assert float(by_name["speed_kmh"].start) == 15.0
    assert {u.name for u in md.unitDefinitions} >= {"m", "m/s", "N", "m/s^2", "rad/s"}


@pytest.mark.parametrize(
    "fmu, sim, tolerance",
    [
        # The exact discretisation of both: equal to rounding.
        ("bmp2.fmu", "sim", 1e-6),
        # The adaptive solver restarted every step on a first-order-hold
        # road, against one run on the exact road, both at rtol 1e-6.
        ("bmp2-nl.fmu", "sim-nl", 1e-4),
    ],
)
def test_a_run_over_the_sine_road_reproduces_simulate(files, fmu, sim, tolerance):
    result = _simulate(files / fmu, DURATION_S, DT_S, input=_road_signals(files / "u.npz"))
    want = _channels(files / sim / "channels.csv")
    assert len(result) == len(want["time"])
    assert np.allclose(result["time"], want["time"], rtol=0, atol=1e-9)
    for name in _outputs(files / fmu):
        got, ref = result[name], want[name]
        scale = np.max(np.abs(ref))
        assert scale > 0, name
        err = np.max(np.abs(got - ref)) / scale
        assert err < tolerance, f"{name}: {err:.2e} of its peak"


def _wheel_rate(K, a, dofs, station):
    """The wheel rate of a station's suspension unit, N/m, from the stiffness
    matrix: the unit is the only element coupling hull bounce and that
    wheel, so K[bounce, wheel] = k a_bounce a_wheel (a its coupling vector)."""
    h, w = dofs.index("hull_bounce"), dofs.index(f"wheel_{station}")
    return K[h, w] / (a[h] * a[w])


def _couplings(ss, n, station):
    """The coupling vector a of a unit (its deflection is −a·q), from the
    exported state space's output row."""
    names = [str(x) for x in ss["output_names"]]
    return -ss["C"][names.index(f"susp_defl_{station}"), :n]


def test_forces_proportional_to_the_wheel_rates_shift_each_deflection_by_force_over_rate(files):
    # f = k Δ in every unit: the hull rises by Δ on unchanged wheel loads,
    # so each unit extends by exactly f / k (deflections are compression
    # positive). Linear steps of 0.5 s are exact; 200 s lets it settle.
    ss = np.load(files / "ss.npz")
    m = json.loads((files / "matrices.json").read_text())
    dofs, K = m["dofs"], np.array(m["K"])
    delta = 0.02
    rates = {st: _wheel_rate(K, _couplings(ss, len(dofs), st), dofs, st) for st in m["stations"]}
    assert all(1e4 < k < 1e7 for k in rates.values()), rates
    forces = {st: k * delta for st, k in rates.items()}
    result = _simulate(files / "bmp2.fmu", 200.0, 0.5, start_values={f"force_{st}": f for st, f in forces.items()})
    for st, f in forces.items():
        assert result[f"susp_defl_{st}"][-1] == pytest.approx(-f / rates[st], rel=1e-6), st


def test_one_force_gives_the_static_equilibrium_the_matrices_predict(files):
    # K Δq = a f (a the unit's coupling vector, from the state space's
    # deflection row: δ = −a·q); every displacement, deflection and force
    # output at rest as C Δq + y0 (+ f where it sums the loaded unit's
    # force), every acceleration zero. The hull's suspension forces sum to
    # the same as without the force (hull_force_dyn = 0).
    ss = np.load(files / "ss.npz")
    names = [str(n) for n in ss["output_names"]]
    m = json.loads((files / "matrices.json").read_text())
    n = len(m["dofs"])
    K = np.array(m["K"])
    st, f = m["stations"][2], 5000.0
    a = _couplings(ss, n, st)
    dq = np.linalg.solve(K, a * f)
    result = _simulate(files / "all.fmu", 200.0, 0.5, start_values={f"force_{st}": f})
    y0 = ss["y0"].ravel()
    checked = 0
    for i, name in enumerate(names):
        if name.startswith("road_") or name not in result.dtype.names:
            continue
        got = result[name][-1]
        if name.startswith("accel_"):
            assert abs(got) < 1e-9, name
        elif not name.endswith("_rate"):
            # The outputs that sum the loaded unit's force carry f too.
            carries_f = name in (f"susp_force_{st}", "hull_force_total", "hull_force_dyn")
            want = ss["C"][i, :n] @ dq + y0[i] + (f if carries_f else 0.0)
            assert got == pytest.approx(want, rel=1e-7, abs=1e-9), name
        checked += 1
    assert checked > 40


def test_the_readme_example_runs(files, tmp_path):
    marker = "<!-- fmu-example: tests/python/test_fmu.py runs this block -->\n```python\n"
    readme = (pathlib.Path(__file__).resolve().parents[2] / "README.md").read_text()
    block = readme.split(marker, 1)[1].split("```", 1)[0]
    shutil.copy(files / "bmp2.fmu", tmp_path / "bmp2.fmu")
    done = subprocess.run([sys.executable, "-c", block], cwd=tmp_path, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    shown = readme.split("It prints `", 1)[1].split("`", 1)[0]
    assert done.stdout.strip() == shown
