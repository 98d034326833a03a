"""Type stubs of the trackride package (see the docstrings in __init__.py)."""

import os
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, "os.PathLike[str]"]
_F64 = npt.NDArray[np.float64]

__version__: str

class InputError(ValueError):
    """A bad input; the message is the one the `trackride` command prints."""

class SimulationError(RuntimeError):
    """A failure inside the engine that is not the input's fault."""

class DampedModes:
    frequencies_hz: _F64
    natural_frequencies_hz: _F64
    damping_ratios: _F64
    oscillatory: List[bool]
    names: List[str]
    eigenvalues: npt.NDArray[np.complex128]

class Modes:
    frequencies_hz: _F64
    names: List[str]
    energy_shares: _F64
    shapes: _F64
    dofs: List[str]
    damped: DampedModes

class Vehicle:
    @staticmethod
    def bmp2() -> "Vehicle": ...
    @staticmethod
    def from_file(path: _Path) -> "Vehicle": ...
    @staticmethod
    def from_toml(text: str, name: str = "<string>") -> "Vehicle": ...
    def to_toml(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def label(self) -> str: ...
    @property
    def dofs(self) -> List[str]: ...
    @property
    def stations(self) -> List[str]: ...
    @property
    def total_mass_kg(self) -> float: ...
    def get(self, path: str) -> Dict[str, float]: ...
    def with_values(self, values: Mapping[str, float]) -> "Vehicle": ...
    def matrices(self) -> Dict[str, Any]: ...
    def static(self) -> Dict[str, Any]: ...
    def modal(self) -> Modes: ...
    def channels(self) -> List[Tuple[str, str, str]]: ...

class Course:
    @staticmethod
    def embedded(name: str) -> "Course": ...
    @staticmethod
    def from_file(path: _Path) -> "Course": ...
    @staticmethod
    def from_toml(text: str, name: str = "<string>", base_dir: Optional[_Path] = None) -> "Course": ...
    @staticmethod
    def sine(
        *,
        wavelength_m: float,
        amplitude_m: float,
        length_m: float,
        right_phase_deg: Optional[float] = None,
        fade_m: Optional[float] = None,
        name: str = "sine",
        run_in_m: Optional[float] = None,
        envelope_length_m: Optional[float] = None,
    ) -> "Course": ...
    @staticmethod
    def bumps(
        bumps: Sequence[Mapping[str, Any]],
        *,
        length_m: float,
        name: str = "bumps",
        run_in_m: Optional[float] = None,
        envelope_length_m: Optional[float] = None,
    ) -> "Course": ...
    @staticmethod
    def iso8608(
        *,
        length_m: float,
        road_class: Optional[str] = None,
        gd_n0_m3: Optional[float] = None,
        seed: Optional[int] = None,
        waviness: Optional[float] = None,
        band_cycles_per_m: Optional[Tuple[float, float]] = None,
        left_right: Optional[str] = None,
        coherence_length_m: Optional[float] = None,
        spacing_m: Optional[float] = None,
        taper_m: Optional[float] = None,
        name: str = "iso8608",
        run_in_m: Optional[float] = None,
        envelope_length_m: Optional[float] = None,
    ) -> "Course": ...
    @staticmethod
    def profile(
        distance_m: npt.ArrayLike,
        left_m: npt.ArrayLike,
        right_m: Optional[npt.ArrayLike] = None,
        *,
        name: str = "profile",
        run_in_m: float = 20.0,
    ) -> "Course": ...
    @property
    def name(self) -> str: ...
    @property
    def label(self) -> str: ...
    @property
    def length_m(self) -> float: ...
    @property
    def run_in_m(self) -> float: ...
    @property
    def kind(self) -> str: ...
    def heights(self, s_m: npt.ArrayLike) -> Tuple[_F64, _F64]: ...

class Run:
    time_s: _F64
    channels: Dict[str, _F64]
    units: Dict[str, str]
    descriptions: Dict[str, str]
    metrics: Dict[str, Dict[str, Any]]
    window_s: Optional[Tuple[float, float]]
    warnings: List[str]
    solver: Dict[str, Any]
    course_entry_time_s: float
    course_exit_time_s: float
    @property
    def sample_rate_hz(self) -> float: ...
    def to_pandas(self) -> Any: ...

def simulate(
    vehicle: Vehicle,
    course: Union[Course, _Path] = "sine-7m",
    speed_kmh: float = 15.0,
    duration_s: float = 60.0,
    dt_s: float = 0.001,
    solver: str = "linear",
    channels: Optional[Sequence[str]] = None,
) -> Run: ...
def comfort(signal: npt.ArrayLike, sample_rate_hz: float, weighting: str = "wk") -> Dict[str, Any]: ...
def frf(
    vehicle: Vehicle,
    outputs: Union[str, Sequence[str]] = ("accel_seat",),
    input: str = "road",
    speed_kmh: float = 15.0,
    tracks: str = "in-phase",
    f_min_hz: float = 0.1,
    f_max_hz: float = 30.0,
    points: int = 300,
) -> Dict[str, Any]: ...
def ride_limit(vehicle: Optional[Vehicle] = None, solver: str = "linear", absorbed_power_w: float = 6.0) -> Dict[str, Any]: ...
def compare(manifest_path: _Path) -> Dict[str, Any]: ...
def calibrate(spec: Union[_Path, Mapping[str, Any]]) -> Dict[str, Any]: ...
def study(
    spec: Union[_Path, Mapping[str, Any]],
    client: Any = None,
    *,
    jobs: Optional[int] = None,
    chunk_size: Optional[int] = None,
    on_chunk: Optional[Callable[[int, int], None]] = None,
) -> Any: ...
