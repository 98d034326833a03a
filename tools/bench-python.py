#!/usr/bin/env python3
"""Timings of the trackride Python package for README's performance section.

Run on an otherwise idle machine (the figures are meaningless while other
jobs compile), in the environment tools/test makes, with the release build
of the package (tools/test installs a development build, compiled with the
workspace's test profile, which is not the one to time):

    tools/test --python                      # the environment and its packages
    target/venv/bin/pip install --force-reinstall --no-deps ./crates/trackride-py
    target/venv/bin/python tools/bench-python.py [--repeat 20] [--no-rust] [--variants 1000]

It measures, and prints as one table:

1. the 60 s linear run at 1 kHz over `apg-bumps` at 15 km/h, every channel,
   called from Python (`trackride.simulate`), median of `--repeat` calls;
2. the Rust criterion benchmark of the same run (`linear/apg-bumps/60s@1kHz`,
   `cargo bench -p trackride --bench simulate`), read from criterion's
   estimates (skipped with `--no-rust`), and the overhead of (1) over (2);
3. `scipy.signal.lsim` on the same matrices (M, C, K, K_r, C_r as a
   first-order state-space system) driven by the same road heights and
   rates the run recorded, median of a few calls;
4. the 1,000-variant Latin-hypercube study of
   `examples/studies/front-dampers.toml` (`samples = 1000`) in variants per
   second: serially on 1 and 2 threads (`client=None`), and on a Dask
   `LocalCluster` of 1 and 2 worker processes (one thread each).
"""

import argparse
import json
import math
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import trackride

ROOT = pathlib.Path(__file__).resolve().parents[1]
RUST_GROUP = "linear/apg-bumps/60s@1kHz"


def median_time(f, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def python_run(repeat):
    v = trackride.Vehicle.bmp2()
    course = trackride.Course.embedded("apg-bumps")
    f = lambda: trackride.simulate(v, course, speed_kmh=15, duration_s=60, dt_s=0.001)
    f()  # warm-up
    return median_time(f, repeat)


def rust_bench():
    """Median of the criterion benchmark of the same run, s."""
    subprocess.run(
        [
            "cargo", "bench", "-p", "trackride", "--bench", "simulate", "--",
            f"^{RUST_GROUP}$", "--warm-up-time", "1", "--measurement-time", "4",
        ],
        cwd=ROOT,
        check=True,
        stdout=subprocess.DEVNULL,
    )
    est = ROOT / "target" / "criterion" / "linear" / "apg-bumps_60s@1kHz" / "new" / "estimates.json"
    return json.loads(est.read_text())["median"]["point_estimate"] * 1e-9


def scipy_lsim(repeat):
    from scipy import signal

    v = trackride.Vehicle.bmp2()
    m = v.matrices()
    M, C, K, Kr, Cr = m["M"], m["C"], m["K"], m["K_r"], m["C_r"]
    n, s = K.shape[0], Kr.shape[1]
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    B = np.block([[np.zeros((n, 2 * s))], [Minv @ Kr, Minv @ Cr]])
    sys_ = signal.StateSpace(A, B, np.eye(2 * n), np.zeros((2 * n, 2 * s)))
    run = trackride.simulate(v, "apg-bumps", speed_kmh=15, duration_s=60, dt_s=0.001)
    t = run.time_s
    r = np.column_stack([run.channels[f"road_{st}"] for st in m["stations"]])
    rd = np.gradient(r, t, axis=0)
    u = np.hstack([r, rd])
    f = lambda: signal.lsim(sys_, u, t)
    return median_time(f, max(1, min(repeat, 5)))


def study_spec(samples):
    text = (ROOT / "examples" / "studies" / "front-dampers.toml").read_text()
    text = text.replace("samples = 200", f"samples = {samples}")
    d = pathlib.Path(tempfile.mkdtemp(prefix="trackride-bench-"))
    f = d / "front-dampers.toml"
    f.write_text(text)
    return f


def study_rates(samples):
    from dask.distributed import Client, LocalCluster

    spec = study_spec(samples)
    rows = []
    for jobs in (1, 2):
        t0 = time.perf_counter()
        df = trackride.study(spec, jobs=jobs)
        dt = time.perf_counter() - t0
        rows.append((f"study, {samples} variants, client=None, {jobs} thread(s)", dt, len(df) / dt))
    for workers in (1, 2):
        with LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
            dashboard_address=None, silence_logs=50,
        ) as cluster, Client(cluster) as client:
            client.run(lambda: __import__("trackride"))  # import before timing
            t0 = time.perf_counter()
            df = trackride.study(spec, client=client)
            dt = time.perf_counter() - t0
        rows.append((f"study, {samples} variants, LocalCluster, {workers} worker process(es)", dt, len(df) / dt))
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=20, help="calls per timing (median)")
    ap.add_argument("--no-rust", action="store_true", help="skip the criterion benchmark")
    ap.add_argument("--variants", type=int, default=1000, help="variants of the study timing (0: skip)")
    a = ap.parse_args()

    rows = []
    py = python_run(a.repeat)
    rows.append(("60 s linear run, apg-bumps, every channel: trackride.simulate from Python", py, None))
    if not a.no_rust:
        rust = rust_bench()
        rows.append((f"the same in Rust (criterion `{RUST_GROUP}`)", rust, None))
        rows.append((f"Python over Rust: {100 * (py / rust - 1):+.1f} %", None, None))
    try:
        rows.append(("scipy.signal.lsim on the same matrices and road", scipy_lsim(a.repeat), None))
    except ImportError:
        rows.append(("scipy.signal.lsim: scipy not installed", None, None))
    if a.variants > 0:
        rows.extend(study_rates(a.variants))

    width = max(len(r[0]) for r in rows)
    print(f"{'job':<{width}}  {'time':>10}  {'variants/s':>10}")
    for name, t, rate in rows:
        ts = "" if t is None else (f"{t * 1e3:8.1f} ms" if t < 10 else f"{t:8.2f} s ")
        rs = "" if rate is None else f"{rate:10.1f}"
        print(f"{name:<{width}}  {ts:>10}  {rs:>10}")
    print(f"\n(python {sys.version.split()[0]}, trackride {trackride.__version__}, {os.cpu_count()} cores)")


if __name__ == "__main__":
    main()
