"""trackride from Python: the BMP-II's modes, a run over an ISO 8608 class D
road, its ISO 2631 comfort, a small design study and a figure.

    python examples/python/quickstart.py [FIGURE.png]

The figure goes to the path given, or to a temporary folder (never into the
repository). Runs headless (matplotlib's Agg backend).
"""

import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import trackride  # noqa: E402


def main(figure_path: str) -> None:
    bmp2 = trackride.Vehicle.bmp2()
    print(f"{bmp2.name}: {len(bmp2.dofs)} DOF, {bmp2.total_mass_kg:.0f} kg")

    modes = bmp2.modal()
    for f, name in list(zip(modes.frequencies_hz, modes.names))[:4]:
        print(f"  mode {name:<22} {f:6.3f} Hz")

    run = trackride.simulate(bmp2, trackride.Course.embedded("iso-d"), speed_kmh=30, duration_s=60)
    seat = run.channels["accel_seat"]
    # ISO 2631 comfort over the analysis window (the vehicle on the course).
    i0, i1 = (int(round(t * run.sample_rate_hz)) for t in run.window_s)
    c = trackride.comfort(seat[i0:i1], run.sample_rate_hz, weighting="wk")
    print(f"iso-d at 30 km/h: seat a_w = {c['a_w']:.3f} m/s² ({', '.join(c['comfort']['classes'])})")

    spec = {
        "name": "quickstart dampers",
        "parameters": [
            {"path": "suspensions.front_damped.damper.compression_n_s_per_m", "range": [2000, 9000]},
        ],
        "sampling": {"method": "lhs", "samples": 8, "seed": 1},
        "objectives": [
            {"name": "seat_aw", "metric": "iso2631_aw", "course": "iso-d", "speed_kmh": 30, "duration_s": 20},
        ],
    }
    df = trackride.study(spec)
    best = df.attrs["results"]["best"][0]
    print(f"study: {len(df)} variants, best seat_aw {best['value']:.3f} m/s² (variant {best['id']})")

    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6))
    ax1.plot(run.time_s, seat, lw=0.5)
    ax1.set(xlabel="time [s]", ylabel="seat acceleration [m/s²]", title="BMP-II over iso-d at 30 km/h")
    col = "suspensions.front_damped.damper.compression_n_s_per_m"
    ax2.plot(df[col], df["seat_aw"], "o")
    ax2.set(xlabel="front damper [N·s/m]", ylabel="seat a_w [m/s²]")
    fig.tight_layout()
    fig.savefig(figure_path, dpi=100)
    print(f"wrote {figure_path}")


if __name__ == "__main__":
    if len(sys.argv) > 1:
        path = sys.argv[1]
    else:
        path = os.path.join(tempfile.mkdtemp(prefix="trackride-quickstart-"), "quickstart.png")
    main(path)
