"""trackride: ride dynamics of tracked vehicles with torsion-bar suspension.

The engine is Rust; this package is a thin layer over it. Arrays come back
as numpy arrays that own the engine's memory (no copy), long calls release
the GIL (threads run in parallel), and objects are immutable.

>>> import trackride
>>> v = trackride.Vehicle.bmp2()
>>> modes = v.modal()
>>> run = trackride.simulate(v, trackride.Course.embedded("iso-d"), speed_kmh=30)
>>> run.channels["accel_seat"].shape
(60001,)

Errors: ``InputError`` (a ``ValueError``) with the message the ``trackride``
command prints for the same input (``file:line:column: field: reason``);
``SimulationError`` for failures that are not the input's.
"""

from __future__ import annotations

import math
import os
import pathlib
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _trackride
from ._trackride import Course, DampedModes, InputError, Modes, SimulationError, Vehicle

__version__ = _trackride.__version__

__all__ = [
    "Course",
    "DampedModes",
    "InputError",
    "Modes",
    "Run",
    "SimulationError",
    "Vehicle",
    "calibrate",
    "comfort",
    "compare",
    "frf",
    "ride_limit",
    "simulate",
    "study",
]

_EMBEDDED_COURSES = ("sine-7m", "apg-bumps", "iso-d")

PathLike = Union[str, "os.PathLike[str]"]


def _course(course: Union[Course, PathLike]) -> Course:
    """A Course, an embedded name or a course file path."""
    if isinstance(course, Course):
        return course
    if isinstance(course, str) and course in _EMBEDDED_COURSES:
        return Course.embedded(course)
    if isinstance(course, (str, os.PathLike)):
        return Course.from_file(os.fspath(course))
    raise TypeError(f"course must be a trackride.Course, an embedded name or a file path, not {type(course).__name__}")


def _vehicle(vehicle: Union[Vehicle, PathLike, None]) -> Vehicle:
    if vehicle is None:
        return Vehicle.bmp2()
    if isinstance(vehicle, Vehicle):
        return vehicle
    if vehicle == "bmp2":
        return Vehicle.bmp2()
    return Vehicle.from_file(os.fspath(vehicle))


class Run:
    """One simulated run.

    Attributes:
        time_s: sample times, s (numpy).
        channels: channel name -> samples (numpy, SI units, owned: no copy;
            the rows of one ``(channels, samples)`` array).
        units: channel name -> SI unit (``m/s^2``, ``rad/s``, ``m``, ``N``).
        descriptions: channel name -> description.
        metrics: channel name -> statistics over the analysis window
            (``n``, ``mean``, ``rms``, ``std_dev``, ``min``, ``max``,
            ``peak_to_peak``, ``max_abs``, ``crest_factor`` in the
            channel's SI unit, and ``unit``), taken as the run went; empty
            when the window holds fewer than 2 samples.
        window_s: the analysis window ``(start, end)``, s, or None.
        warnings: what the engine noted (the run left the course, ...).
        solver: the solver and its statistics.
    """

    __slots__ = (
        "time_s",
        "channels",
        "units",
        "descriptions",
        "metrics",
        "window_s",
        "warnings",
        "solver",
        "course_entry_time_s",
        "course_exit_time_s",
    )

    def __init__(self, raw: Dict[str, Any]):
        self.time_s: np.ndarray = raw["time_s"]
        self.channels: Dict[str, np.ndarray] = {}
        self.units: Dict[str, str] = {}
        self.descriptions: Dict[str, str] = {}
        for name, unit, description, data in raw["channels"]:
            self.channels[name] = data
            self.units[name] = unit
            self.descriptions[name] = description
        self.metrics: Dict[str, Dict[str, Any]] = {}
        for name, stats in zip(self.channels, raw["metrics"]):
            stats["unit"] = self.units[name]
            self.metrics[name] = stats
        self.window_s: Optional[Tuple[float, float]] = raw["window_s"]
        self.warnings: List[str] = list(raw["warnings"])
        self.solver: Dict[str, Any] = raw["solver"]
        self.course_entry_time_s: float = raw["course_entry_time_s"]
        self.course_exit_time_s: float = raw["course_exit_time_s"]

    @property
    def sample_rate_hz(self) -> float:
        """Output sample rate, Hz."""
        return 1.0 / (self.time_s[1] - self.time_s[0])

    def to_pandas(self):
        """The channels as a pandas DataFrame indexed by ``time [s]``
        (columns ``name [unit]``). Needs pandas."""
        import pandas as pd

        cols = {f"{n} [{self.units[n]}]": a for n, a in self.channels.items()}
        return pd.DataFrame(cols, index=pd.Index(self.time_s, name="time [s]"))

    def __repr__(self) -> str:
        return f"<trackride.Run: {len(self.channels)} channels, {len(self.time_s)} samples>"


def simulate(
    vehicle: Vehicle,
    course: Union[Course, PathLike] = "sine-7m",
    speed_kmh: float = 15.0,
    duration_s: float = 60.0,
    dt_s: float = 0.001,
    solver: str = "linear",
    channels: Optional[Sequence[str]] = None,
) -> Run:
    """Run ``vehicle`` over ``course`` (a Course, an embedded name or a course
    file) at ``speed_kmh`` for ``duration_s`` with output step ``dt_s``;
    ``solver`` is ``"linear"`` (exact discretisation), ``"nonlinear"``
    (asymmetric dampers, lift-off, bump stops; each linear regime stepped
    exactly) or ``"dopri5"`` (the same model by adaptive Dormand–Prince, the
    reference method); ``channels`` records only
    the named channels (``Vehicle.channels()`` lists them)."""
    raw = _trackride._simulate(
        vehicle,
        _course(course),
        float(speed_kmh),
        float(duration_s),
        float(dt_s),
        solver,
        None if channels is None else list(channels),
    )
    return Run(raw)


def comfort(signal: Any, sample_rate_hz: float, weighting: str = "wk") -> Dict[str, Any]:
    """ISO 2631-1 evaluation of an acceleration signal (m/s²): the weighted
    RMS ``a_w``, crest factor, VDV, MTVV and the comfort reaction.
    ``weighting`` is ``wk`` (vertical), ``wd`` (horizontal) or ``wf``
    (motion sickness)."""
    x = np.ascontiguousarray(signal, dtype=np.float64)
    return _trackride._comfort(x, float(sample_rate_hz), weighting)


def frf(
    vehicle: Vehicle,
    outputs: Union[str, Sequence[str]] = ("accel_seat",),
    input: str = "road",
    speed_kmh: float = 15.0,
    tracks: str = "in-phase",
    f_min_hz: float = 0.1,
    f_max_hz: float = 30.0,
    points: int = 300,
) -> Dict[str, Any]:
    """Frequency responses of the linear model, as ``trackride frf``:
    ``frequency_hz`` (log-spaced) and ``responses`` (output channel -> complex
    numpy array, SI output unit per metre of road). ``input="road"`` drives
    every station with its wheelbase delay at ``speed_kmh`` (``tracks``
    ``in-phase`` or ``anti-phase``); a station name drives that station
    alone."""
    names = [outputs] if isinstance(outputs, str) else list(outputs)
    return _trackride._frf(
        vehicle, names, input, float(speed_kmh), tracks, float(f_min_hz), float(f_max_hz), int(points)
    )


def ride_limit(vehicle: Optional[Vehicle] = None, solver: str = "linear", absorbed_power_w: float = 6.0) -> Dict[str, Any]:
    """The ride-limiting speed over ISO 8608 roads of classes A–H: the
    highest speed at which the driver absorbs at most ``absorbed_power_w``
    (the 6 W criterion by default), per class."""
    return _trackride._ride_limit(_vehicle(vehicle), solver, float(absorbed_power_w))


def compare(manifest_path: PathLike) -> Dict[str, Any]:
    """Compare measured records (a manifest.toml, as ``trackride compare``)
    with simulation of the same runs."""
    return _trackride._compare(os.fspath(manifest_path))


def _spec_text(spec: Union[PathLike, Mapping[str, Any]]):
    """(text, name, base_dir) of a study or calibration spec: a path, or a
    dict with the same schema as the TOML files (named ``<dict>``, files
    relative to the working directory)."""
    if isinstance(spec, Mapping):
        return _trackride._dict_to_toml(dict(spec)), "<dict>", os.getcwd()
    path = pathlib.Path(os.fspath(spec))
    return None, str(path), str(path.parent)


def calibrate(spec: Union[PathLike, Mapping[str, Any]]) -> Dict[str, Any]:
    """Fit vehicle parameters to targets (a calibration file or dict, as
    ``trackride calibrate``): the fitted parameters, the targets before and
    after, the fit's statistics, and the fitted vehicle (``fitted_vehicle``,
    a Vehicle, and its file text ``fitted_toml``)."""
    text, name, base = _spec_text(spec)
    if text is None:
        return _trackride._calibrate_file(name)
    return _trackride._calibrate_text(text, name, base)


def _load_study(spec: Union[PathLike, Mapping[str, Any]]) -> "_trackride._Study":
    text, name, base = _spec_text(spec)
    if text is None:
        return _trackride._Study.from_file(name)
    return _trackride._Study.from_toml(text, name, base)


def _frame(s: "_trackride._Study", variants: List[tuple], results: Dict[str, Any]):
    """The variants as a DataFrame: ``id`` (the index), each parameter's
    column, each criterion, ``feasible``, ``pareto_rank`` and ``error``, as
    ``variants.csv``; the findings in ``DataFrame.attrs["results"]``."""
    import pandas as pd

    params = s.parameters
    criteria = s.criteria
    rows = {name: [] for name in params + criteria}
    errors = []
    for _id, x, values, error in variants:
        for name, value in zip(params, x):
            rows[name].append(value)
        for k, name in enumerate(criteria):
            rows[name].append(values[k] if values is not None else math.nan)
        errors.append(error)
    data: Dict[str, Any] = {name: np.asarray(rows[name], dtype=np.float64) for name in params + criteria}
    data["feasible"] = np.asarray(results["feasible"], dtype=bool)
    data["pareto_rank"] = pd.array(results["rank"], dtype="Int64")
    data["error"] = pd.array(errors, dtype="string")
    df = pd.DataFrame(data, index=pd.Index([v[0] for v in variants], name="id"))
    df.attrs["study"] = s.name
    df.attrs["results"] = {k: v for k, v in results.items() if k not in ("feasible", "rank")}
    return df


def study(
    spec: Union[PathLike, Mapping[str, Any]],
    client: Any = None,
    *,
    jobs: Optional[int] = None,
    chunk_size: Optional[int] = None,
    on_chunk: Optional[Callable[[int, int], None]] = None,
):
    """Run a design study (a study file or a dict of the same schema) and
    return its variants as a pandas DataFrame (as ``variants.csv``: the
    parameters, the criteria, ``feasible``, ``pareto_rank``, ``error``; the
    Pareto set, best variants and sensitivity in ``df.attrs["results"]``).

    ``client=None`` runs on this machine's threads (``jobs``, default all
    cores). With a ``dask.distributed.Client`` the variants are evaluated on
    the cluster in chunks of ``chunk_size`` (each chunk one task running the
    engine's study loop), streamed back as they finish (``on_chunk(done,
    total)`` after each); an ``optimize`` study's search hands out one
    generation at a time. Both give the same DataFrame for the same seed.
    """
    s = _load_study(spec)
    if client is None:
        variants = s.run(jobs or (os.cpu_count() or 1))
    else:
        from ._dask import run_on_dask

        variants = run_on_dask(s, client, chunk_size=chunk_size, on_chunk=on_chunk)
    ordered, results = s.results(variants)
    return _frame(s, ordered, results)
