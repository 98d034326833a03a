//! The paper's two tracks, the runs over each, their excitation frequency,
//! and which response channel stands for each row of the paper's tables.

use serde::{Serialize, Serializer};

use crate::paper;
use crate::terrain::{Course, Surface};
use crate::vehicle::{Side, Vehicle};

use super::run::{Run, RunKind};

/// Which of the paper's tracks a course stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TrackKey {
    /// `sine-7m`: Tables 7, 8 and the sinusoidal rows of 11, 12.
    Sine,
    /// `apg-bumps`: Tables 9, 10 and the APG rows of 11, 12.
    Apg,
}

impl TrackKey {
    /// Both tracks, in the paper's order.
    pub const ALL: [TrackKey; 2] = [TrackKey::Sine, TrackKey::Apg];

    /// Embedded course name.
    pub fn course_name(self) -> &'static str {
        match self {
            TrackKey::Sine => "sine-7m",
            TrackKey::Apg => "apg-bumps",
        }
    }

    /// Short id (`sine`, `apg`).
    pub fn id(self) -> &'static str {
        match self {
            TrackKey::Sine => "sine",
            TrackKey::Apg => "apg",
        }
    }

    /// The paper's name of the track.
    pub fn paper_name(self) -> &'static str {
        match self {
            TrackKey::Sine => "sinusoidal track",
            TrackKey::Apg => "APG track",
        }
    }

    /// The paper's track in its transmissibility tables.
    pub fn paper_track(self) -> paper::Track {
        match self {
            TrackKey::Sine => paper::Track::Sinusoidal,
            TrackKey::Apg => paper::Track::Apg,
        }
    }

    /// The paper's acceleration table (7 or 9) and its number.
    pub fn acceleration_table(self) -> (u8, &'static [paper::AccelerationRow]) {
        match self {
            TrackKey::Sine => (7, &paper::TABLE7_SINE_ACCELERATIONS),
            TrackKey::Apg => (9, &paper::TABLE9_APG_ACCELERATIONS),
        }
    }

    /// The paper's rate table (8 or 10) and its number.
    pub fn rate_table(self) -> (u8, &'static [paper::RateRow]) {
        match self {
            TrackKey::Sine => (8, &paper::TABLE8_SINE_RATES),
            TrackKey::Apg => (10, &paper::TABLE10_APG_RATES),
        }
    }
}

/// How the excitation frequency of a course was found.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ExcitationBasis {
    /// `f = v / λ` of a sine.
    Sine {
        /// Speed, m/s.
        speed_mps: f64,
        /// Wavelength λ, m.
        wavelength_m: f64,
    },
    /// `f = v / s̄` over the mean distance `s̄` between bump starts.
    Bumps {
        /// Mean spacing s̄, m.
        mean_spacing_m: f64,
        /// Number of bumps.
        bumps: usize,
    },
}

/// The excitation frequency of a course at a speed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Excitation {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// How it was found.
    pub basis: ExcitationBasis,
}

impl Excitation {
    /// `v/λ` for a sine, `v` over the mean distance between bump starts for
    /// a bump course of two bumps or more; `None` for a tabulated profile.
    pub fn of(course: &Course, speed_mps: f64) -> Option<Self> {
        match &course.surface {
            Surface::Sine(s) => Some(Self {
                frequency_hz: speed_mps / s.wavelength_m,
                basis: ExcitationBasis::Sine {
                    speed_mps,
                    wavelength_m: s.wavelength_m,
                },
            }),
            Surface::Bumps(list) => {
                let b = list.bumps();
                if b.len() < 2 {
                    return None;
                }
                let span = b[b.len() - 1].position_m - b[0].position_m;
                let mean = span / (b.len() - 1) as f64;
                Some(Self {
                    frequency_hz: speed_mps / mean,
                    basis: ExcitationBasis::Bumps {
                        mean_spacing_m: mean,
                        bumps: b.len(),
                    },
                })
            }
            Surface::Tabulated(_) => None,
        }
    }
}

fn course_name<S: Serializer>(c: &Course, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(&c.name)
}

/// A course and the runs over it.
#[derive(Clone, Debug, Serialize)]
pub struct TrackStudy {
    /// Which paper track.
    pub key: TrackKey,
    /// The course (serialised as its name).
    #[serde(serialize_with = "course_name")]
    pub course: Course,
    /// One run of every [`RunKind`], in the order of [`RunKind::ALL`].
    pub runs: Vec<Run>,
    /// Excitation frequency and how it was found.
    pub excitation: Option<Excitation>,
}

impl TrackStudy {
    /// The run of a kind.
    pub fn run(&self, kind: RunKind) -> &Run {
        self.runs
            .iter()
            .find(|r| r.kind == kind)
            .expect("every kind was run")
    }
}

/// The hull-point channel of the k-th left station (1-based), where the
/// paper's "wheel station k" accelerometer sat.
pub fn station_channel(v: &Vehicle, k: usize) -> Option<String> {
    v.side_stations(Side::Left)
        .nth(k.checked_sub(1)?)
        .map(|s| format!("accel_hull_{}", s.name))
}

/// The channel of a row of Tables 7 and 9.
pub fn location_channel(v: &Vehicle, loc: paper::Location) -> Option<String> {
    match loc {
        paper::Location::WheelStation(k) => station_channel(v, k),
        paper::Location::DriverSeat => Some("accel_seat".into()),
        paper::Location::HullCg => Some("accel_hull_cg".into()),
    }
}
