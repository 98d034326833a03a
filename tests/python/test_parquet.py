"""trackride's Parquet files (`--format parquet`) read by pyarrow, pandas
and polars without options, against the CSV files of the same run.

The CSV prints every value as the shortest decimal that reads back as the
same float64, so the Parquet columns must equal the CSV's values exactly;
the metrics in summary.json (computed from the run's exact samples) must
follow from the Parquet columns to round-off.
"""

import json

import numpy as np
import pandas as pd
import polars as pl
import pyarrow.parquet as pq
import pytest
from conftest import ROOT

DURATION = "20"


@pytest.fixture(scope="module")
def runs(tmp_path_factory, run):
    """The same run written as CSV and as Parquet: the two folders."""
    base = tmp_path_factory.mktemp("parquet")
    out = {}
    for fmt in ("csv", "parquet"):
        folder = base / fmt
        run("simulate", "--duration-s", DURATION, "--out", folder, "--format", fmt)
        out[fmt] = folder
    return out


def csv_frame(path):
    """A CSV of trackride as a frame whose columns are named without units,
    each value parsed by Python's exact (round-trip) float parser."""
    header = path.read_text().split("\n", 1)[0].split(",")
    values = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return pd.DataFrame(values, columns=[c.split(" [")[0] for c in header])


@pytest.mark.parametrize("stem", ["channels", "psd", "spectrum"])
def test_pyarrow_reads_what_the_csv_holds(runs, stem):
    table = pq.read_table(runs["parquet"] / f"{stem}.parquet")
    csv = csv_frame(runs["csv"] / f"{stem}.csv")
    assert table.column_names == list(csv.columns)
    assert table.num_rows == len(csv)
    for name in table.column_names:
        assert str(table.schema.field(name).type) == "double"
        np.testing.assert_array_equal(table.column(name).to_numpy(), csv[name].to_numpy(), err_msg=name)


def test_the_schema_carries_units_and_settings(runs):
    schema = pq.read_schema(runs["parquet"] / "channels.parquet")
    meta = {k.decode(): v.decode() for k, v in schema.metadata.items()}
    units = json.loads(meta["trackride:units"])
    settings = json.loads(meta["trackride:settings"])
    assert meta["trackride:tool"].startswith("trackride ")
    assert schema.names[0] == "time"
    assert units["time"] == "s"
    assert units["accel_hull_cg"] == "m/s^2"
    assert units["pitch_rate"] == "deg/s"
    # Every column's unit is the CSV header's.
    header = (runs["csv"] / "channels.csv").read_text().split("\n", 1)[0].split(",")
    for h in header:
        name, unit = h[:-1].split(" [")
        assert units[name] == unit, name
    assert settings["duration_s"] == float(DURATION)
    assert settings["dt_s"] == 0.001
    assert settings["samples"] == pq.read_metadata(runs["parquet"] / "channels.parquet").num_rows
    assert settings["solver"] == "linear"
    # Compressed, and in row groups.
    md = pq.read_metadata(runs["parquet"] / "channels.parquet")
    # pyarrow names the raw LZ4 block codec (LZ4_RAW in the format) "LZ4".
    assert md.row_group(0).column(1).compression in ("LZ4", "LZ4_RAW")


def test_pandas_and_polars_read_the_same_values(runs):
    path = runs["parquet"] / "channels.parquet"
    arrow = pq.read_table(path)
    frame = pd.read_parquet(path)
    polars = pl.read_parquet(path)
    assert list(frame.columns) == arrow.column_names == polars.columns
    for name in arrow.column_names:
        np.testing.assert_array_equal(frame[name].to_numpy(), arrow.column(name).to_numpy())
        np.testing.assert_array_equal(polars[name].to_numpy(), arrow.column(name).to_numpy())


def test_the_metrics_follow_from_the_parquet_columns(runs):
    """summary.json's metrics (from the run's exact samples) from the Parquet
    columns over the metrics window."""
    summary = json.loads((runs["parquet"] / "summary.json").read_text())
    assert summary["spectra"]["psd_file"] == "psd.parquet"
    table = pq.read_table(runs["parquet"] / "channels.parquet")
    t = table.column("time").to_numpy()
    w = summary["window"]
    inside = (t >= w["start_s"] - 1e-12) & (t <= w["end_s"] + 1e-12)
    for m in summary["metrics"]:
        x = table.column(m["name"]).to_numpy()[inside]
        scale = max(1.0, np.max(np.abs(x)))
        assert abs(np.sqrt(np.mean(x * x)) - m["rms"]) <= 1e-12 * scale, m["name"]
        assert np.max(x) == m["max"], m["name"]
        assert np.min(x) == m["min"], m["name"]
    # The CSV run's summary is the same.
    csv_summary = json.loads((runs["csv"] / "summary.json").read_text())
    assert csv_summary["metrics"] == summary["metrics"]


def test_a_rerun_replaces_its_own_parquet_files(runs, run):
    folder = runs["parquet"]
    before = (folder / "channels.parquet").stat().st_size
    run("simulate", "--duration-s", "5", "--out", folder, "--format", "parquet")
    assert (folder / "channels.parquet").stat().st_size < before
    # A CSV run into the folder removes the Parquet files it does not write.
    run("simulate", "--duration-s", "5", "--out", folder)
    assert (folder / "channels.csv").is_file()
    assert not (folder / "channels.parquet").exists()


EXAMPLE_STUDY = ROOT / "examples" / "studies" / "front-dampers.toml"


def test_study_tables_as_parquet(tmp_path, run):
    """variants, pareto and sensitivity as Parquet hold what their CSVs hold."""
    text = EXAMPLE_STUDY.read_text().replace("samples = 200", "samples = 4").replace("duration_s = 60", "duration_s = 8")
    study = tmp_path / "study.toml"
    study.write_text(text)
    out = tmp_path / "out"
    run("study", study, "--out", out, "--format", "parquet")
    for stem in ("variants", "pareto", "sensitivity"):
        table = pq.read_table(out / f"{stem}.parquet")
        csv = pd.read_csv(out / f"{stem}.csv", dtype=str, keep_default_na=False)
        assert table.num_rows == len(csv), stem
        assert len(table.column_names) == len(csv.columns), stem
        for name, header in zip(table.column_names, csv.columns):
            assert header.split(" [")[0] == name, stem
            got = table.column(name).to_pylist()
            want = csv[header].tolist()
            if str(table.schema.field(name).type) == "double":
                want = [None if w == "" else float(w) for w in want]
                assert got == want, (stem, name)
            else:
                assert got == [None if w == "" else w for w in want], (stem, name)
        assert "trackride:settings" in {k.decode() for k in table.schema.metadata}
