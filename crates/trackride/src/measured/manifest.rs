//! The measurement-set manifest (`manifest.toml`): raw serde schema, then
//! validation into a [`MeasurementSet`] with its vehicle, course and records.
//!
//! Every table denies unknown fields; every error names the file, the field
//! path (or CSV column) and the line.

use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::Spanned;

use crate::input::{FileCtx, FileKind, InputError, Num, read_text};
use crate::loads::StrainCalibration;
use crate::sim::{ChannelKind, NonlinearOptions, Solver, Tolerances};
use crate::terrain::Course;
use crate::vehicle::{BMP2_FILE_NAME, BMP2_TOML, Vehicle};

use super::record::{self, ReadSpec, Record, Timing};
use super::unit::{Unit, quantity_name};

/// File name of the manifest inside a measurement-set folder.
pub const MANIFEST_FILE: &str = "manifest.toml";

/// Default simulation output step, s (1 kHz, as `trackride simulate`).
pub const DEFAULT_DT_S: f64 = 1e-3;

/// Largest |time| accepted for a start time or an offset, s (a day).
pub const MAX_TIME_S: f64 = 86_400.0;

/// Default largest lag searched by cross-correlation, s.
pub const DEFAULT_MAX_LAG_S: f64 = 5.0;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawManifest {
    description: Option<String>,
    #[serde(default)]
    synthetic: bool,
    conditions: RawConditions,
    simulation: Option<RawSimulation>,
    alignment: Option<RawAlignment>,
    conditioning: Option<RawConditioning>,
    channels: Vec<RawChannel>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConditions {
    vehicle: Spanned<String>,
    course: Spanned<String>,
    speed_kmh: Num,
    strain_calibration: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSimulation {
    dt_s: Option<Num>,
    duration_s: Option<Num>,
    #[serde(default)]
    solver: RawSolver,
}

#[derive(Deserialize, Clone, Copy, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
enum RawSolver {
    #[default]
    Linear,
    Nonlinear,
}

#[derive(Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
enum RawMethod {
    Xcorr,
    Offset,
    None,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAlignment {
    method: RawMethod,
    channel: Option<Spanned<String>>,
    max_lag_s: Option<Num>,
    #[serde(default)]
    subsample: bool,
    offset_s: Option<Num>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConditioning {
    remove_mean: Option<bool>,
    band_pass_hz: Option<Spanned<Vec<f64>>>,
    #[serde(default)]
    resample_nonuniform: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawChannel {
    name: Spanned<String>,
    file: Spanned<String>,
    column: Spanned<String>,
    unit: Spanned<String>,
    location: Spanned<String>,
    time_column: Option<Spanned<String>>,
    sample_rate_hz: Option<Num>,
    start_time_s: Option<Num>,
}

/// How the record is put on the simulation's clock.
#[derive(Clone, Debug, PartialEq)]
pub enum Alignment {
    /// Cross-correlation of one measured channel with the simulated channel
    /// at its location, lag searched within `±max_lag_s`.
    CrossCorrelation {
        /// Manifest name of the channel correlated.
        channel: String,
        /// Largest lag searched, s.
        max_lag_s: f64,
        /// Refine the peak by a parabola through it and its neighbours.
        subsample: bool,
    },
    /// A given lag: record time − simulation time of the same event, s.
    Offset {
        /// The lag, s.
        lag_s: f64,
    },
}

/// Conditioning applied to measured and simulated channels alike.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conditioning {
    /// Subtract each channel's mean (offset removal) before filtering and comparing.
    pub remove_mean: bool,
    /// Zero-phase Butterworth band-pass corners `(low, high)`, Hz.
    pub band_pass_hz: Option<(f64, f64)>,
    /// Accept non-uniform time steps and resample them by linear interpolation.
    pub resample_nonuniform: bool,
}

/// A measurement set, read and checked.
#[derive(Clone, Debug)]
pub struct MeasurementSet {
    /// The manifest file, as named in messages.
    pub manifest_file: String,
    /// Free text from the manifest.
    pub description: String,
    /// Labelled synthetic (made from a simulation, not measured).
    pub synthetic: bool,
    /// The vehicle of the test.
    pub vehicle: Vehicle,
    /// Where it came from (`vehicles/bmp2.toml (embedded)` or a path).
    pub vehicle_label: String,
    /// Text of the vehicle file.
    pub vehicle_text: String,
    /// The course driven.
    pub course: Course,
    /// Speed of the test, km/h.
    pub speed_kmh: f64,
    /// Strain calibration, if given.
    pub strain_calibration: Option<StrainCalibration>,
    /// Simulation output step, s; also the common rate `1/dt` of the comparison.
    pub dt_s: f64,
    /// Simulated time, s (`None`: long enough for every record and lag).
    pub duration_s: Option<f64>,
    /// Solver of the simulation: linear (default) or nonlinear with every
    /// nonlinearity (asymmetric dampers, lift-off, bump stops) and the
    /// default tolerances.
    pub solver: Solver,
    /// Alignment method.
    pub alignment: Alignment,
    /// Conditioning.
    pub conditioning: Conditioning,
    /// The channels, in manifest order.
    pub records: Vec<Record>,
}

/// Kind of the model channel called `name` for `vehicle`, if the simulation
/// produces it (the names of [`crate::sim::Response`]: `accel_hull_cg`,
/// `accel_hull_L1`, `accel_seat`, `pitch_rate`, `susp_force_L4`, …).
pub fn model_channel_kind(vehicle: &Vehicle, name: &str) -> Option<ChannelKind> {
    let fixed = [
        ("accel_hull_cg", ChannelKind::Acceleration),
        ("accel_seat", ChannelKind::Acceleration),
        ("accel_seat_floor", ChannelKind::Acceleration),
        ("pitch_rate", ChannelKind::AngularRate),
        ("roll_rate", ChannelKind::AngularRate),
        ("disp_hull_cg", ChannelKind::Displacement),
        ("disp_seat", ChannelKind::Displacement),
        ("disp_seat_floor", ChannelKind::Displacement),
        ("hull_force_total", ChannelKind::Force),
        ("hull_force_dyn", ChannelKind::Force),
    ];
    if let Some(&(_, k)) = fixed.iter().find(|(n, _)| *n == name) {
        return Some(k);
    }
    let per_station = [
        ("accel_hull_", ChannelKind::Acceleration),
        ("accel_wheel_", ChannelKind::Acceleration),
        ("road_", ChannelKind::Displacement),
        ("susp_defl_", ChannelKind::Displacement),
        ("susp_force_", ChannelKind::Force),
        ("contact_force_", ChannelKind::Force),
    ];
    for s in &vehicle.stations {
        for (p, k) in per_station {
            if name.strip_prefix(p) == Some(s.name.as_str()) {
                return Some(k);
            }
        }
    }
    for s in &vehicle.sensors {
        if name.strip_prefix("accel_sensor_") == Some(s.name.as_str()) {
            return Some(ChannelKind::Acceleration);
        }
    }
    None
}

fn parse_calibration(
    ctx: &FileCtx<'_>,
    s: &Spanned<String>,
) -> Result<StrainCalibration, InputError> {
    let path = "conditions.strain_calibration";
    let text = s.get_ref();
    let bad = || {
        ctx.err(
            path,
            s.span(),
            format!(
                "`{text}`: expected \"LOAD_N@STRAIN_UE\" with both positive, e.g. \"14028@48.32\""
            ),
        )
    };
    let (l, e) = text.split_once('@').ok_or_else(bad)?;
    let load: f64 = l.trim().parse().map_err(|_| bad())?;
    let strain: f64 = e.trim().parse().map_err(|_| bad())?;
    StrainCalibration::new(load, strain).map_err(|_| bad())
}

/// Read a measurement set: `dir/manifest.toml` and the CSV files it names
/// (paths relative to `dir`).
///
/// # Errors
/// [`InputError::Io`] for a file that cannot be read; [`InputError::Invalid`]
/// naming the file, the field path or column, and the line for: TOML syntax,
/// unknown or missing fields, a bad vehicle or course, a speed, step, lag or
/// band-pass corner out of range, a location the simulation does not
/// produce, a unit that is not the location's quantity (deg/s on an
/// acceleration), a strain channel without calibration, neither or both of
/// `time_column` and `sample_rate_hz`, duplicate channel names, and every
/// CSV check of [`record::read`].
pub fn load(dir: &Path) -> Result<MeasurementSet, InputError> {
    let path = dir.join(MANIFEST_FILE);
    let file = path.display().to_string();
    let text = read_text(&path, FileKind::Toml)?;
    let ctx = FileCtx::new(&file, &text);
    let raw: RawManifest = ctx.parse_toml()?;
    let c = &raw.conditions;

    let (vehicle, vehicle_label, vehicle_text) = match c.vehicle.get_ref().as_str() {
        "bmp2" => (
            Vehicle::from_toml_str(BMP2_TOML, BMP2_FILE_NAME)?,
            BMP2_FILE_NAME.to_string(),
            BMP2_TOML.to_string(),
        ),
        p => {
            let vp: PathBuf = dir.join(p);
            let vt = read_text(&vp, FileKind::Toml).map_err(|e| {
                ctx.err(
                    "conditions.vehicle",
                    c.vehicle.span(),
                    format!("\"bmp2\" (embedded) or a vehicle file relative to the manifest: {e}"),
                )
            })?;
            let label = vp.display().to_string();
            (Vehicle::from_toml_str(&vt, &label)?, label, vt)
        }
    };
    let course = match Course::builtin(c.course.get_ref()) {
        Some(course) => course,
        None => {
            let cp = dir.join(c.course.get_ref());
            if !cp.is_file() {
                return Err(ctx.err(
                    "conditions.course",
                    c.course.span(),
                    format!(
                        "`{}` is neither an embedded course (sine-7m, apg-bumps, iso-d) nor a course file relative to the manifest",
                        c.course.get_ref()
                    ),
                ));
            }
            Course::from_file(&cp)?
        }
    };
    let speed_kmh = ctx
        .positive("conditions.speed_kmh", &c.speed_kmh, 200.0, "km/h")?
        .value;
    let strain_calibration = c
        .strain_calibration
        .as_ref()
        .map(|s| parse_calibration(&ctx, s))
        .transpose()?;

    let (mut dt_s, mut duration_s) = (DEFAULT_DT_S, None);
    let mut solver = Solver::Linear;
    if let Some(s) = &raw.simulation {
        if s.solver == RawSolver::Nonlinear {
            solver = Solver::Nonlinear {
                options: NonlinearOptions::ALL,
                tolerances: Tolerances::default(),
            };
        }
        if let Some(d) = &s.dt_s {
            dt_s = ctx.positive("simulation.dt_s", d, 0.1, "s")?.value;
        }
        if let Some(d) = &s.duration_s {
            duration_s = Some(ctx.positive("simulation.duration_s", d, 3600.0, "s")?.value);
        }
    }
    let fs_hz = 1.0 / dt_s;

    let conditioning = match &raw.conditioning {
        None => Conditioning {
            remove_mean: true,
            band_pass_hz: None,
            resample_nonuniform: false,
        },
        Some(rc) => {
            let band_pass_hz = match &rc.band_pass_hz {
                None => None,
                Some(b) => {
                    let v = b.get_ref();
                    let top = crate::dsp::filter::MAX_CORNER_FRACTION * fs_hz;
                    if v.len() != 2 || !(v[0] > 0.0 && v[0] < v[1] && v[1] <= top) {
                        return Err(ctx.err(
                            "conditioning.band_pass_hz",
                            b.span(),
                            format!("expected [LOW_HZ, HIGH_HZ] with 0 < low < high ≤ {top} Hz (0.45 × the {fs_hz} Hz simulation rate), got {v:?}"),
                        ));
                    }
                    Some((v[0], v[1]))
                }
            };
            Conditioning {
                remove_mean: rc.remove_mean.unwrap_or(true),
                band_pass_hz,
                resample_nonuniform: rc.resample_nonuniform,
            }
        }
    };

    let mut records: Vec<Record> = Vec::with_capacity(raw.channels.len());
    if raw.channels.is_empty() {
        return Err(ctx.err(
            "channels",
            0..0,
            "at least one [[channels]] entry is needed",
        ));
    }
    for (i, ch) in raw.channels.iter().enumerate() {
        let p = |f: &str| format!("channels[{i}].{f}");
        let name = ch.name.get_ref();
        if records.iter().any(|r| &r.name == name) {
            return Err(ctx.err(
                &p("name"),
                ch.name.span(),
                format!("channel name `{name}` is used twice"),
            ));
        }
        let location = ch.location.get_ref();
        let Some(kind) = model_channel_kind(&vehicle, location) else {
            return Err(ctx.err(
                &p("location"),
                ch.location.span(),
                format!(
                    "`{location}` is not a channel of the simulation of {}; use e.g. accel_hull_cg, accel_hull_{}, accel_seat, pitch_rate, roll_rate, susp_force_{}",
                    vehicle.name,
                    vehicle.stations.first().map_or("L1", |s| s.name.as_str()),
                    vehicle.stations.first().map_or("L1", |s| s.name.as_str()),
                ),
            ));
        };
        let Some(unit) = Unit::parse(ch.unit.get_ref()) else {
            return Err(ctx.err(
                &p("unit"),
                ch.unit.span(),
                format!(
                    "unknown unit `{}`; accepted: {}",
                    ch.unit.get_ref(),
                    super::unit::SPELLINGS.map(|(s, _)| s).join(", ")
                ),
            ));
        };
        if unit.kind() != kind || kind == ChannelKind::State {
            return Err(ctx.err(
                &p("unit"),
                ch.unit.span(),
                format!(
                    "unit `{}` is {}, but location `{location}` is {} (accepted: {})",
                    unit.name(),
                    quantity_name(unit.kind()),
                    quantity_name(kind),
                    Unit::spellings_for(kind).join(", ")
                ),
            ));
        }
        if unit == Unit::Microstrain && strain_calibration.is_none() {
            return Err(ctx.err(
                &p("unit"),
                ch.unit.span(),
                "a strain channel needs conditions.strain_calibration = \"LOAD_N@STRAIN_UE\"",
            ));
        }
        let timing = match (&ch.time_column, &ch.sample_rate_hz) {
            (Some(tc), None) => {
                if ch.start_time_s.is_some() {
                    return Err(ctx.err(
                        &p("start_time_s"),
                        ch.start_time_s.as_ref().map_or(0..0, |s| s.span()),
                        "start_time_s goes with sample_rate_hz; the time column gives the times",
                    ));
                }
                Timing::Column(tc.get_ref().clone())
            }
            (None, Some(fs)) => Timing::Rate {
                fs_hz: ctx.positive(&p("sample_rate_hz"), fs, 1e6, "Hz")?.value,
                start_s: match &ch.start_time_s {
                    Some(s) => {
                        ctx.within(&p("start_time_s"), s, -MAX_TIME_S, MAX_TIME_S, "s")?
                            .value
                    }
                    None => 0.0,
                },
            },
            (Some(tc), Some(_)) => {
                return Err(ctx.err(
                    &p("time_column"),
                    tc.span(),
                    "give time_column or sample_rate_hz, not both",
                ));
            }
            (None, None) => {
                return Err(ctx.err(
                    &p("name"),
                    ch.name.span(),
                    "needs time_column (a column of the file, s) or sample_rate_hz",
                ));
            }
        };
        let csv_path = dir.join(ch.file.get_ref());
        let csv_label = csv_path.display().to_string();
        let csv_text = read_text(&csv_path, FileKind::Csv)
            .map_err(|e| ctx.err(&p("file"), ch.file.span(), e.to_string()))?;
        let rec = record::read(
            &csv_text,
            &csv_label,
            &ReadSpec {
                name,
                location,
                kind,
                unit,
                column: ch.column.get_ref(),
                timing: &timing,
                calibration: strain_calibration,
                allow_nonuniform: conditioning.resample_nonuniform,
            },
        )?;
        records.push(rec);
    }

    let alignment = match &raw.alignment {
        None => Alignment::CrossCorrelation {
            channel: records[0].name.clone(),
            max_lag_s: DEFAULT_MAX_LAG_S,
            subsample: true,
        },
        Some(a) => match a.method {
            RawMethod::Xcorr => {
                let channel = match &a.channel {
                    None => records[0].name.clone(),
                    Some(c) => {
                        if !records.iter().any(|r| &r.name == c.get_ref()) {
                            return Err(ctx.err(
                                "alignment.channel",
                                c.span(),
                                format!("no channel is called `{}`", c.get_ref()),
                            ));
                        }
                        c.get_ref().clone()
                    }
                };
                let max_lag_s = match &a.max_lag_s {
                    Some(m) => ctx.positive("alignment.max_lag_s", m, 600.0, "s")?.value,
                    None => DEFAULT_MAX_LAG_S,
                };
                Alignment::CrossCorrelation {
                    channel,
                    max_lag_s,
                    subsample: a.subsample,
                }
            }
            RawMethod::Offset => {
                let Some(o) = &a.offset_s else {
                    return Err(ctx.err("alignment", 0..0, "method = \"offset\" needs offset_s"));
                };
                Alignment::Offset {
                    lag_s: ctx
                        .within("alignment.offset_s", o, -MAX_TIME_S, MAX_TIME_S, "s")?
                        .value,
                }
            }
            RawMethod::None => Alignment::Offset { lag_s: 0.0 },
        },
    };

    Ok(MeasurementSet {
        manifest_file: file,
        description: raw.description.unwrap_or_default(),
        synthetic: raw.synthetic,
        vehicle,
        vehicle_label,
        vehicle_text,
        course,
        speed_kmh,
        strain_calibration,
        dt_s,
        duration_s,
        solver,
        alignment,
        conditioning,
        records,
    })
}
