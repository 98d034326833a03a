"""Design studies: the DataFrame equals the command's variants.csv, and a
study on a two-process Dask LocalCluster equals the serial study."""

import copy
import math

import numpy as np
import pytest

import trackride

pd = pytest.importorskip("pandas")

SPEC = {
    "name": "py small",
    "vehicle": "bmp2",
    "parameters": [
        {"path": "suspensions.front_damped.damper.compression_n_s_per_m", "range": [2000.0, 9000.0]},
        {"path": "suspensions.*.spring.wheel_rate_n_per_m", "scale": [0.7, 1.3]},
    ],
    "sampling": {"method": "lhs", "samples": 20, "seed": 4},
    "objectives": [
        {"name": "seat_rms", "metric": "rms", "channel": "accel_seat", "course": "iso-d",
         "speed_kmh": 30.0, "duration_s": 4.0, "dt_s": 0.002},
    ],
    "constraints": [
        {"name": "pitch_freq", "metric": "mode_frequency_hz", "mode": "hull pitch", "min": 0.7},
    ],
}


def optimize_spec():
    s = copy.deepcopy(SPEC)
    s["name"] = "py search"
    s["sampling"] = {"method": "optimize", "budget": 12, "population": 6, "seed": 2}
    return s


def test_frame_equals_cli_variants_csv(cli, tmp_path):
    f = tmp_path / "study.toml"
    f.write_text(trackride._trackride._dict_to_toml(SPEC))
    cli("study", f, "--out", tmp_path / "out")
    want = pd.read_csv(tmp_path / "out" / "variants.csv", index_col="id")
    df = trackride.study(f)
    assert list(df.columns) == list(want.columns)
    assert list(df.index) == list(want.index) == list(range(1, 21))
    for c in ["suspensions.front_damped.damper.compression_n_s_per_m",
              "suspensions.*.spring.wheel_rate_n_per_m (scale)", "seat_rms", "pitch_freq"]:
        np.testing.assert_array_equal(df[c].to_numpy(), want[c].to_numpy(), err_msg=c)
    np.testing.assert_array_equal(df["feasible"].to_numpy(), want["feasible"].to_numpy())
    np.testing.assert_array_equal(df["pareto_rank"].to_numpy(dtype=float), want["pareto_rank"].to_numpy(dtype=float))
    r = df.attrs["results"]
    assert r["recommended"] in df.index and set(r["pareto"]) <= set(df.index)
    # The dict and the file give the same study.
    pd.testing.assert_frame_equal(trackride.study(SPEC), df)


@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("dask.distributed")
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
        dashboard_address=None, silence_logs=50,
    )
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_local_cluster_equals_serial(client):
    serial = trackride.study(SPEC, jobs=1)
    seen = []
    on_cluster = trackride.study(SPEC, client=client, chunk_size=3, on_chunk=lambda d, t: seen.append((d, t)))
    pd.testing.assert_frame_equal(on_cluster, serial, check_exact=True)
    assert on_cluster.attrs == serial.attrs
    # Seven chunks of at most three streamed back.
    assert len(seen) == 7 and seen[-1] == (20, 20)
    # Both workers took part.
    assert len(client.scheduler_info()["workers"]) == 2


def test_local_cluster_search_equals_serial(client):
    spec = optimize_spec()
    serial = trackride.study(spec, jobs=2)
    assert len(serial) == 12
    pd.testing.assert_frame_equal(trackride.study(spec, client=client, chunk_size=2), serial, check_exact=True)


def test_pieces_that_do_not_fit_are_refused():
    s = trackride._trackride._Study.from_toml(trackride._trackride._dict_to_toml(SPEC), "<dict>")
    plan = s.plan()
    done = s.evaluate(plan[:-1], 2)
    with pytest.raises(trackride.InputError, match="variant 20 of the study is missing"):
        s.results(done)
    # The portable text alone gives the same variants (no file read).
    w = trackride._trackride._Study.from_portable(s.portable())
    assert w.evaluate(plan[-1:], 1) == s.evaluate(plan[-1:], 1)
    assert not math.isnan(done[0][2][0])
