//! The metrics a study's objectives and constraints measure: the menu of
//! [`MetricKind`], and [`Metric`], a metric with its subject (mode, station,
//! channel) and, for the metrics of a simulated run, the run ([`RunKey`]).
//!
//! Run metrics are taken over the run's metrics window
//! ([`crate::metrics::Window::default_for`]: from the front wheel reaching
//! the course to the end of the run or the rear wheel leaving it), as
//! `trackride simulate` reports them.

use serde::Serialize;

use crate::dof::Dof;
use crate::input::choice;

choice! {
    /// The metric menu (names as written in a study file).
    pub enum MetricKind ("metric") {
        /// Undamped natural frequency of a named mode, Hz.
        ModeFrequency = "mode_frequency_hz",
        /// Damping ratio of a named mode (damped eigenvalue), 1.
        ModeDamping = "mode_damping_ratio",
        /// Static wheel load of a station (the largest when none is named), N.
        StaticWheelLoad = "static_wheel_load_n",
        /// Static suspension deflection of a station (the largest when none
        /// is named), m.
        StaticDeflection = "static_deflection_m",
        /// RMS of a channel over the window, channel unit.
        Rms = "rms",
        /// Peak-to-peak of a channel over the window, channel unit.
        PeakToPeak = "peak_to_peak",
        /// Largest |x| of a channel over the window, channel unit.
        MaxAbs = "max_abs",
        /// Crest factor max |x| / RMS over the window, 1.
        CrestFactor = "crest_factor",
        /// ISO 2631-1 frequency-weighted RMS a_w (Wk), m/s².
        Iso2631Aw = "iso2631_aw",
        /// ISO 2631-1 vibration dose value (Wk), m/s^1.75.
        Iso2631Vdv = "iso2631_vdv",
        /// ISO 2631-1 maximum transient vibration value (Wk, 1 s), m/s².
        Iso2631Mtvv = "iso2631_mtvv",
        /// Absorbed power (Pradko–Lee, TACOM), W.
        AbsorbedPower = "absorbed_power_w",
        /// The paper's peak-to-peak transmissibility output / input, 1.
        Transmissibility = "transmissibility",
        /// Share of the window in which at least one wheel has left the
        /// ground, 0–1.
        LiftOffShare = "lift_off_share",
        /// Time in the window in which at least one suspension is past its
        /// bump stop, s.
        BumpStopTime = "bump_stop_time_s",
        /// Largest share of the stop travel used, over the window: `max(δ /
        /// bump, −δ / rebound)` of a station (the largest over the stations
        /// with stops when none is named), 1 (above 1: a stop was hit).
        TravelUsed = "travel_used",
        /// Ride-limiting speed (6 W absorbed power) on an ISO 8608 class,
        /// km/h.
        RideLimitSpeed = "ride_limit_speed_kmh",
    }
}

choice! {
    /// The solver of a run metric (serialised as its name).
    pub enum SolverKind ("solver") {
        /// Exact discretisation of the linear model.
        Linear = "linear",
        /// Adaptive Dormand–Prince with asymmetric dampers, lift-off and bump stops.
        Nonlinear = "nonlinear",
    }
}

/// Fields of a run metric besides its own.
const RUN_FIELDS: [&str; 5] = ["course", "speed_kmh", "duration_s", "dt_s", "solver"];

impl MetricKind {
    /// The fields of an objective or constraint table this metric takes
    /// (besides `name`, `metric`, `goal`, `min` and `max`).
    pub fn fields(self) -> Vec<&'static str> {
        let own: &[&str] = match self {
            MetricKind::ModeFrequency | MetricKind::ModeDamping => return vec!["mode"],
            MetricKind::StaticWheelLoad | MetricKind::StaticDeflection => return vec!["station"],
            MetricKind::RideLimitSpeed => return vec!["class", "solver", "dt_s"],
            MetricKind::Rms
            | MetricKind::PeakToPeak
            | MetricKind::MaxAbs
            | MetricKind::CrestFactor
            | MetricKind::Iso2631Aw
            | MetricKind::Iso2631Vdv
            | MetricKind::Iso2631Mtvv
            | MetricKind::AbsorbedPower => &["channel"],
            MetricKind::Transmissibility => &["channel", "input"],
            MetricKind::LiftOffShare | MetricKind::BumpStopTime => &[],
            MetricKind::TravelUsed => &["station"],
        };
        own.iter().chain(&RUN_FIELDS).copied().collect()
    }

    /// The unit of the metric's value; `None` for a channel statistic,
    /// whose unit is its channel's.
    pub fn unit(self) -> Option<&'static str> {
        Some(match self {
            MetricKind::ModeFrequency => "Hz",
            MetricKind::ModeDamping
            | MetricKind::CrestFactor
            | MetricKind::Transmissibility
            | MetricKind::LiftOffShare
            | MetricKind::TravelUsed => "1",
            MetricKind::StaticWheelLoad => "N",
            MetricKind::StaticDeflection => "m",
            MetricKind::Iso2631Aw | MetricKind::Iso2631Mtvv => "m/s^2",
            MetricKind::Iso2631Vdv => "m/s^1.75",
            MetricKind::AbsorbedPower => "W",
            MetricKind::BumpStopTime => "s",
            MetricKind::RideLimitSpeed => "km/h",
            MetricKind::Rms | MetricKind::PeakToPeak | MetricKind::MaxAbs => return None,
        })
    }
}

/// The simulated run a run metric is taken from. Metrics with equal keys
/// share one run per variant.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunKey {
    /// The course, as named in the study file.
    pub course: String,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Output step, s.
    pub dt_s: f64,
    /// Solver.
    #[serde(serialize_with = "solver_name")]
    pub solver: SolverKind,
}

fn solver_name<S: serde::Serializer>(k: &SolverKind, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(k.as_str())
}

/// A metric with its subject.
#[derive(Clone, Debug, PartialEq)]
pub enum Metric {
    /// Undamped frequency of the mode in which `dof` holds the largest
    /// kinetic-energy share, Hz.
    ModeFrequency {
        /// The motion that names the mode.
        dof: Dof,
    },
    /// Damping ratio of the oscillatory damped mode in which `dof` holds the
    /// largest energy share.
    ModeDamping {
        /// The motion that names the mode.
        dof: Dof,
    },
    /// Static wheel load, N.
    StaticWheelLoad {
        /// Station index (paper order); `None`: the largest.
        station: Option<usize>,
    },
    /// Static suspension deflection, m.
    StaticDeflection {
        /// Station index; `None`: the largest.
        station: Option<usize>,
    },
    /// A statistic of a channel (RMS, peak-to-peak, max |x|, crest factor).
    Channel {
        /// Which statistic.
        kind: MetricKind,
        /// Channel name.
        channel: String,
        /// The run.
        run: RunKey,
    },
    /// ISO 2631-1 a_w, VDV, MTVV (Wk) or the absorbed power of a channel.
    Comfort {
        /// Which.
        kind: MetricKind,
        /// Channel name (an acceleration, m/s²).
        channel: String,
        /// The run.
        run: RunKey,
    },
    /// Peak-to-peak ratio `output / input`.
    Transmissibility {
        /// Output channel.
        output: String,
        /// Input channel.
        input: String,
        /// The run.
        run: RunKey,
    },
    /// Share of the window with a wheel off the ground.
    LiftOffShare {
        /// The run.
        run: RunKey,
    },
    /// Time past a bump stop, s.
    BumpStopTime {
        /// The run.
        run: RunKey,
    },
    /// Share of the stop travel used.
    TravelUsed {
        /// Station; `None`: the largest over the stations with stops.
        station: Option<usize>,
        /// The run.
        run: RunKey,
    },
    /// Ride-limiting speed on an ISO 8608 class, km/h (the search range's
    /// end when the limit lies outside it).
    RideLimitSpeed {
        /// The class letter.
        class: char,
        /// Solver of the absorbed-power runs.
        solver: SolverKind,
        /// Output step of those runs, s.
        dt_s: f64,
    },
}

impl Metric {
    /// The metric's kind.
    pub fn kind(&self) -> MetricKind {
        match self {
            Metric::ModeFrequency { .. } => MetricKind::ModeFrequency,
            Metric::ModeDamping { .. } => MetricKind::ModeDamping,
            Metric::StaticWheelLoad { .. } => MetricKind::StaticWheelLoad,
            Metric::StaticDeflection { .. } => MetricKind::StaticDeflection,
            Metric::Channel { kind, .. } | Metric::Comfort { kind, .. } => *kind,
            Metric::Transmissibility { .. } => MetricKind::Transmissibility,
            Metric::LiftOffShare { .. } => MetricKind::LiftOffShare,
            Metric::BumpStopTime { .. } => MetricKind::BumpStopTime,
            Metric::TravelUsed { .. } => MetricKind::TravelUsed,
            Metric::RideLimitSpeed { .. } => MetricKind::RideLimitSpeed,
        }
    }

    /// The run the metric is taken from, if it is a run metric.
    pub fn run(&self) -> Option<&RunKey> {
        match self {
            Metric::Channel { run, .. }
            | Metric::Comfort { run, .. }
            | Metric::Transmissibility { run, .. }
            | Metric::LiftOffShare { run }
            | Metric::BumpStopTime { run }
            | Metric::TravelUsed { run, .. } => Some(run),
            _ => None,
        }
    }

    /// Whether the metric needs the modal analysis.
    pub fn is_modal(&self) -> bool {
        matches!(
            self,
            Metric::ModeFrequency { .. } | Metric::ModeDamping { .. }
        )
    }
}
