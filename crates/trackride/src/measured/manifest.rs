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
use crate::model::{Model, Output, outputs};
use crate::sim::{self, ChannelKind, NonlinearOptions, RunSettings, SimError, Solver, Tolerances};
use crate::terrain::Course;
use crate::units::kmh_to_mps;
use crate::vehicle::{BMP2_FILE_NAME, BMP2_TOML, CheckedVehicle, Vehicle};

pub use super::limits::{MAX_DURATION_S, MAX_TIME_S};
use super::record::{self, ReadSpec, Record, Timing, num};
use super::unit::{Unit, quantity_name};

/// File name of the manifest inside a measurement-set folder.
pub const MANIFEST_FILE: &str = "manifest.toml";

/// Default simulation output step, s (1 kHz, as `trackride simulate`).
pub const DEFAULT_DT_S: f64 = 1e-3;

/// Default largest lag searched by cross-correlation, s.
pub const DEFAULT_MAX_LAG_S: f64 = 5.0;

/// Largest lag bound `alignment.max_lag_s`, s.
pub const MAX_LAG_BOUND_S: f64 = 600.0;

/// Lowest band-pass corner accepted, Hz (a 100 s period: below it a
/// high-pass of a ride record removes nothing but drift).
pub const MIN_BAND_LOW_HZ: f64 = 0.01;

/// Largest calibration load, N, and strain, µm/m, of `strain_calibration`.
pub const MAX_CALIBRATION: (f64, f64) = (1e9, 1e5);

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
    method: Spanned<RawMethod>,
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

/// Where a field or column is written, so that an error found after the
/// manifest was read (by [`super::compare()`]) can name it.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldRef {
    /// The file: the manifest, or a record's CSV file.
    pub file: String,
    /// Field path (`alignment.max_lag_s`) or CSV column (``column `time_s` ``).
    pub path: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
}

impl FieldRef {
    /// The place of `span` of the file read by `ctx`.
    fn at(ctx: &FileCtx<'_>, file: &str, path: &str, span: std::ops::Range<usize>) -> Self {
        let (line, column) = ctx.line_col(span.start);
        Self {
            file: file.to_string(),
            path: path.to_string(),
            line,
            column,
        }
    }

    /// A field that is not written (its default applies): line 1 of the manifest.
    fn unset(file: &str, path: &str) -> Self {
        Self {
            file: file.to_string(),
            path: path.to_string(),
            line: 1,
            column: 1,
        }
    }

    /// An [`InputError::Invalid`] here.
    pub fn error(&self, reason: impl Into<String>) -> InputError {
        InputError::Invalid {
            file: self.file.clone(),
            path: self.path.clone(),
            line: self.line,
            column: self.column,
            reason: reason.into(),
        }
    }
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
    /// The physical checks' warnings about the vehicle (attitude, travel).
    pub vehicle_warnings: Vec<String>,
    /// The manifest field that sets the lag or its search
    /// (`alignment.max_lag_s`, `alignment.offset_s`, `alignment.method`), to
    /// name in an alignment error of [`super::compare()`].
    pub lag_field: FieldRef,
    /// Where `conditions.speed_kmh` is written.
    pub speed_field: FieldRef,
}

impl MeasurementSet {
    /// Largest |lag| the alignment may give, s: `max_lag_s`, or |offset|.
    pub fn lag_bound_s(&self) -> f64 {
        match &self.alignment {
            Alignment::CrossCorrelation { max_lag_s, .. } => *max_lag_s,
            Alignment::Offset { lag_s } => lag_s.abs(),
        }
    }

    /// Simulated time, s: `duration_s`, or else the latest record end
    /// `t_end` (record time) + [`Self::lag_bound_s`] + 1 s, which covers every
    /// record at any lag the alignment may give (record time = simulated
    /// time + lag). [`load`] keeps it within [`MAX_DURATION_S`].
    pub fn simulated_duration_s(&self) -> f64 {
        self.duration_s.unwrap_or_else(|| {
            let mut end: f64 = 0.0;
            for r in &self.records {
                end = end.max(r.time_s[r.time_s.len() - 1]);
            }
            end + self.lag_bound_s() + 1.0
        })
    }
}

/// Kind of the model channel called `name` for `vehicle`, if the simulation
/// produces it as a signal a record can be compared with: a linear output of
/// the one output definition, [`crate::model::outputs::all`] (the channels of
/// [`crate::sim::Response`]: `accel_hull_cg`, `accel_hull_L1`, `accel_seat`,
/// `pitch_rate`, `susp_force_L4`, …). The 0/1 indicators (`lift_off_L1`)
/// measure no quantity and give `None`, as an unknown name does.
pub fn model_channel_kind(vehicle: &Vehicle, name: &str) -> Option<ChannelKind> {
    outputs::all(vehicle, &Model::from_vehicle(vehicle))
        .into_iter()
        .find(|o| o.name == name)
        .filter(Output::is_linear)
        .map(|o| o.kind)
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
    let (max_load, max_strain) = MAX_CALIBRATION;
    if load > max_load || strain > max_strain {
        return Err(ctx.err(
            path,
            s.span(),
            format!(
                "`{text}`: the load must be ≤ {max_load:e} N and the strain ≤ {max_strain:e} µm/m"
            ),
        ));
    }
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
/// CSV check of [`record::read`] (plausible values, no constant record, time
/// within ±[`MAX_TIME_S`], uniform steps, …); `alignment.max_lag_s` shorter
/// than one step `dt_s` (no lag to search), a band-pass corner below
/// [`MIN_BAND_LOW_HZ`], a calibration beyond [`MAX_CALIBRATION`], a record
/// longer than [`MAX_DURATION_S`] (naming its time column or
/// `sample_rate_hz`); and the run the set implies (see `check_run`): records
/// that fall before the run at every lag searched, an implied duration
/// beyond [`MAX_DURATION_S`] (naming the record's time column,
/// `sample_rate_hz` or `start_time_s`, or the lag field, whichever makes it
/// long), and a step or duration the simulation refuses
/// ([`crate::sim::check_settings`]: naming `simulation.dt_s` or
/// `simulation.duration_s`).
pub fn load(dir: &Path) -> Result<MeasurementSet, InputError> {
    let path = dir.join(MANIFEST_FILE);
    let file = path.display().to_string();
    let text = read_text(&path, FileKind::Toml)?;
    let ctx = FileCtx::new(&file, &text);
    let raw: RawManifest = ctx.parse_toml()?;
    let c = &raw.conditions;

    let (checked, vehicle_label, vehicle_text) = tested_vehicle(&ctx, dir, c)?;
    let vehicle = checked.vehicle;
    let vehicle_warnings = checked.warnings.iter().map(ToString::to_string).collect();
    let course = tested_course(&ctx, dir, c)?;
    let speed_kmh = ctx
        .positive("conditions.speed_kmh", &c.speed_kmh, 200.0, "km/h")?
        .value;
    let strain_calibration = c
        .strain_calibration
        .as_ref()
        .map(|s| parse_calibration(&ctx, s))
        .transpose()?;
    let sim = simulation_settings(&ctx, &file, raw.simulation.as_ref())?;
    let conditioning = conditioning(&ctx, raw.conditioning.as_ref(), 1.0 / sim.dt_s)?;

    let mut records: Vec<Record> = Vec::with_capacity(raw.channels.len());
    // Where each record's times come from, to name it when they are wrong.
    let mut time_fields: Vec<FieldRef> = Vec::with_capacity(raw.channels.len());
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
        let (kind, unit) = channel_kind_and_unit(&ctx, i, ch, &vehicle, strain_calibration)?;
        let timing = channel_timing(&ctx, i, ch)?;
        let spec = ReadSpec {
            name,
            location: ch.location.get_ref(),
            kind,
            unit,
            column: ch.column.get_ref(),
            timing: &timing,
            calibration: strain_calibration,
            allow_nonuniform: conditioning.resample_nonuniform,
        };
        let (rec, time_field) = read_channel(&ctx, &file, dir, i, ch, &spec)?;
        records.push(rec);
        time_fields.push(time_field);
    }
    let (alignment, lag_field) =
        alignment(&ctx, &file, raw.alignment.as_ref(), &records, sim.dt_s)?;

    let speed_field = FieldRef::at(&ctx, &file, "conditions.speed_kmh", c.speed_kmh.span());
    let set = MeasurementSet {
        manifest_file: file.clone(),
        description: raw.description.unwrap_or_default(),
        synthetic: raw.synthetic,
        vehicle,
        vehicle_label,
        vehicle_text,
        vehicle_warnings,
        course,
        speed_kmh,
        strain_calibration,
        dt_s: sim.dt_s,
        duration_s: sim.duration_s,
        solver: sim.solver,
        alignment,
        conditioning,
        records,
        lag_field,
        speed_field,
    };
    check_run(
        &set,
        &time_fields,
        sim.duration_field.as_ref(),
        sim.dt_field.as_ref(),
    )?;
    Ok(set)
}

/// `conditions.vehicle`: the embedded BMP-II or a file relative to the
/// manifest, with the physical checks every command applies; also its label
/// and text.
fn tested_vehicle(
    ctx: &FileCtx<'_>,
    dir: &Path,
    c: &RawConditions,
) -> Result<(CheckedVehicle, String, String), InputError> {
    // The physical checks of every command apply to the tested vehicle too.
    Ok(match c.vehicle.get_ref().as_str() {
        "bmp2" => (
            Vehicle::from_toml_str_checked(BMP2_TOML, BMP2_FILE_NAME)?,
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
            (Vehicle::from_toml_str_checked(&vt, &label)?, label, vt)
        }
    })
}

/// `conditions.course`: an embedded course or a file relative to the manifest.
fn tested_course(ctx: &FileCtx<'_>, dir: &Path, c: &RawConditions) -> Result<Course, InputError> {
    Ok(match Course::builtin(c.course.get_ref()) {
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
    })
}

/// The `[simulation]` table read: step, duration, solver, and where step
/// and duration are written.
struct SimulationSettings {
    dt_s: f64,
    duration_s: Option<f64>,
    dt_field: Option<FieldRef>,
    duration_field: Option<FieldRef>,
    solver: Solver,
}

/// `[simulation]`: `dt_s` (default [`DEFAULT_DT_S`]), `duration_s` (at most
/// [`MAX_DURATION_S`]), `solver`.
fn simulation_settings(
    ctx: &FileCtx<'_>,
    file: &str,
    raw: Option<&RawSimulation>,
) -> Result<SimulationSettings, InputError> {
    let (mut dt_s, mut duration_s) = (DEFAULT_DT_S, None);
    let mut dt_field = None;
    let mut duration_field = None;
    let mut solver = Solver::Linear;
    if let Some(s) = raw {
        if s.solver == RawSolver::Nonlinear {
            solver = Solver::Nonlinear {
                method: crate::sim::NonlinearMethod::default(),
                options: NonlinearOptions::ALL,
                tolerances: Tolerances::default(),
            };
        }
        if let Some(d) = &s.dt_s {
            dt_s = ctx.positive("simulation.dt_s", d, 0.1, "s")?.value;
            dt_field = Some(FieldRef::at(ctx, file, "simulation.dt_s", d.span()));
        }
        if let Some(d) = &s.duration_s {
            duration_s = Some(
                ctx.positive("simulation.duration_s", d, MAX_DURATION_S, "s")?
                    .value,
            );
            duration_field = Some(FieldRef::at(ctx, file, "simulation.duration_s", d.span()));
        }
    }
    Ok(SimulationSettings {
        dt_s,
        duration_s,
        dt_field,
        duration_field,
        solver,
    })
}

/// `[conditioning]`: mean removal (default on), the band-pass corners
/// (below 0.45 × the simulation rate `fs_hz`), resampling of non-uniform records.
fn conditioning(
    ctx: &FileCtx<'_>,
    raw: Option<&RawConditioning>,
    fs_hz: f64,
) -> Result<Conditioning, InputError> {
    Ok(match raw {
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
                    if v.len() != 2 || !(v[0] >= MIN_BAND_LOW_HZ && v[0] < v[1] && v[1] <= top) {
                        return Err(ctx.err(
                            "conditioning.band_pass_hz",
                            b.span(),
                            format!("expected [LOW_HZ, HIGH_HZ] with 0 < low < high ≤ {top} Hz (0.45 × the {fs_hz} Hz simulation rate, set by simulation.dt_s) and low ≥ {MIN_BAND_LOW_HZ} Hz, got {v:?}"),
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
    })
}

/// The quantity of a channel's `location` and its `unit`, which must agree
/// (and a strain channel needs the calibration).
fn channel_kind_and_unit(
    ctx: &FileCtx<'_>,
    i: usize,
    ch: &RawChannel,
    vehicle: &Vehicle,
    strain_calibration: Option<StrainCalibration>,
) -> Result<(ChannelKind, Unit), InputError> {
    let p = |f: &str| format!("channels[{i}].{f}");
    let location = ch.location.get_ref();
    let Some(kind) = model_channel_kind(vehicle, location) else {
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
    if unit.kind() != kind {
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
    Ok((kind, unit))
}

/// A channel's clock: its time column, or `sample_rate_hz` with an optional
/// `start_time_s`.
fn channel_timing(ctx: &FileCtx<'_>, i: usize, ch: &RawChannel) -> Result<Timing, InputError> {
    let p = |f: &str| format!("channels[{i}].{f}");
    Ok(match (&ch.time_column, &ch.sample_rate_hz) {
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
    })
}

/// Reads a channel's CSV file and finds where its times come from (to name
/// it when they are wrong): the rate (or start time) field, or the time column.
fn read_channel(
    ctx: &FileCtx<'_>,
    file: &str,
    dir: &Path,
    i: usize,
    ch: &RawChannel,
    spec: &ReadSpec<'_>,
) -> Result<(Record, FieldRef), InputError> {
    let p = |f: &str| format!("channels[{i}].{f}");
    let csv_path = dir.join(ch.file.get_ref());
    let csv_label = csv_path.display().to_string();
    let csv_text = read_text(&csv_path, FileKind::Csv)
        .map_err(|e| ctx.err(&p("file"), ch.file.span(), e.to_string()))?;
    let rec = record::read(&csv_text, &csv_label, spec)?;
    let time_field = match (spec.timing, &ch.sample_rate_hz) {
        (Timing::Rate { fs_hz, start_s }, Some(fs)) => {
            let span_s = (rec.values.len() - 1) as f64 / fs_hz;
            if span_s > MAX_DURATION_S {
                return Err(ctx.err(
                    &p("sample_rate_hz"),
                    fs.span(),
                    format!(
                        "{} samples at {} Hz span {} s, longer than the {MAX_DURATION_S} s a comparison may simulate: is the rate in Hz?",
                        rec.values.len(),
                        num(*fs_hz),
                        num(span_s)
                    ),
                ));
            }
            match &ch.start_time_s {
                Some(st) if start_s.abs() > span_s => {
                    FieldRef::at(ctx, file, &p("start_time_s"), st.span())
                }
                _ => FieldRef::at(ctx, file, &p("sample_rate_hz"), fs.span()),
            }
        }
        _ => FieldRef {
            file: rec.file.clone(),
            path: format!(
                "column `{}`",
                ch.time_column
                    .as_ref()
                    .map_or("time", |t| t.get_ref().as_str())
            ),
            line: rec.last_line,
            column: 1,
        },
    };
    Ok((rec, time_field))
}

/// `[alignment]` (default: cross-correlation on the first channel, lag bound
/// [`DEFAULT_MAX_LAG_S`]) and the field that sets the lag.
fn alignment(
    ctx: &FileCtx<'_>,
    file: &str,
    raw: Option<&RawAlignment>,
    records: &[Record],
    dt_s: f64,
) -> Result<(Alignment, FieldRef), InputError> {
    let mut lag_field = FieldRef::unset(file, "alignment.max_lag_s");
    let alignment = match raw {
        None => Alignment::CrossCorrelation {
            channel: records[0].name.clone(),
            max_lag_s: DEFAULT_MAX_LAG_S,
            subsample: true,
        },
        Some(a) => match a.method.get_ref() {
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
                    Some(m) => {
                        let v = ctx
                            .positive("alignment.max_lag_s", m, MAX_LAG_BOUND_S, "s")?
                            .value;
                        if v < dt_s {
                            return Err(ctx.err(
                                "alignment.max_lag_s",
                                m.span(),
                                format!(
                                    "{v} s is shorter than one step of the common rate (simulation.dt_s = {dt_s} s): the search would hold no lag; give at least {dt_s} s, or method = \"none\" for lag 0"
                                ),
                            ));
                        }
                        lag_field = FieldRef::at(ctx, file, "alignment.max_lag_s", m.span());
                        v
                    }
                    None => {
                        lag_field = FieldRef::at(ctx, file, "alignment.method", a.method.span());
                        DEFAULT_MAX_LAG_S
                    }
                };
                Alignment::CrossCorrelation {
                    channel,
                    max_lag_s,
                    subsample: a.subsample,
                }
            }
            RawMethod::Offset => {
                let Some(o) = &a.offset_s else {
                    return Err(ctx.err(
                        "alignment.method",
                        a.method.span(),
                        "method = \"offset\" needs offset_s",
                    ));
                };
                lag_field = FieldRef::at(ctx, file, "alignment.offset_s", o.span());
                Alignment::Offset {
                    lag_s: ctx
                        .within("alignment.offset_s", o, -MAX_TIME_S, MAX_TIME_S, "s")?
                        .value,
                }
            }
            RawMethod::None => {
                lag_field = FieldRef::at(ctx, file, "alignment.method", a.method.span());
                Alignment::Offset { lag_s: 0.0 }
            }
        },
    };

    Ok((alignment, lag_field))
}

/// The run the comparison needs: the records must be able to reach the
/// simulation at some lag the alignment allows, the implied duration must
/// stay within [`MAX_DURATION_S`], and step and duration must pass the
/// simulation's own checks ([`crate::sim::check_settings`]: sample limit,
/// step against the highest mode). Each error names the field that makes
/// the run so: a record's time column or rate, the lag field, or
/// `simulation.dt_s` / `simulation.duration_s`.
fn check_run(
    set: &MeasurementSet,
    time_fields: &[FieldRef],
    duration_field: Option<&FieldRef>,
    dt_field: Option<&FieldRef>,
) -> Result<(), InputError> {
    // The record that ends last, in record time.
    let mut last = 0;
    for (i, r) in set.records.iter().enumerate() {
        if r.time_s[r.time_s.len() - 1]
            > set.records[last].time_s[set.records[last].time_s.len() - 1]
        {
            last = i;
        }
    }
    let r = &set.records[last];
    let t_end = r.time_s[r.time_s.len() - 1];
    let lag_bound = set.lag_bound_s();
    // With cross-correlation, the simulated time of the record's end at the
    // most favourable lag (simulated time = record time − lag) must not be
    // before the run starts. (A given offset that misses the run is the
    // comparison's alignment error, which names the offset.)
    if let Alignment::CrossCorrelation { max_lag_s, .. } = &set.alignment {
        if t_end + max_lag_s < 0.0 {
            return Err(time_fields[last].error(format!(
                "channel `{}` ends at record time {} s, and every channel ends no later: at lags within ±{max_lag_s} s ({}) they all fall before the simulation starts at 0 s (record time = simulated time + lag); check the record's times or the alignment",
                r.name,
                num(t_end),
                set.lag_field.path
            )));
        }
    }
    let duration_s = set.simulated_duration_s();
    if set.duration_s.is_none() && duration_s > MAX_DURATION_S {
        let at = if t_end >= lag_bound {
            &time_fields[last]
        } else {
            &set.lag_field
        };
        let hint = if at.path.starts_with("column") {
            "is the time column in seconds?".to_string()
        } else {
            format!("is {} right?", at.path)
        };
        return Err(at.error(format!(
            "the simulation would have to last {} s (channel `{}` ends at record time {} s, plus lags up to {} s, plus 1 s), longer than the {MAX_DURATION_S} s allowed (the bound of simulation.duration_s): {hint}",
            num(duration_s),
            r.name,
            num(t_end),
            num(lag_bound)
        )));
    }
    if let (Some(d), Some(at)) = (set.duration_s, duration_field) {
        if d < set.dt_s {
            return Err(at.error(format!(
                "{d} s is shorter than one step (simulation.dt_s = {} s)",
                set.dt_s
            )));
        }
    }
    // Each record on the common grid (`span/Δt + 1` samples) within the
    // simulation's sample limit.
    for (r, at) in set.records.iter().zip(time_fields) {
        let span_s = r.time_s[r.time_s.len() - 1] - r.time_s[0];
        let n = (span_s / set.dt_s).floor() + 1.0;
        if n > sim::MAX_SAMPLES as f64 {
            let dt_at = dt_field.unwrap_or(at);
            return Err(dt_at.error(format!(
                "channel `{}` spans {span_s} s: at dt = {} s that is {n} samples, more than the limit of {}",
                r.name,
                set.dt_s,
                sim::MAX_SAMPLES
            )));
        }
    }
    let settings = RunSettings {
        speed_mps: kmh_to_mps(set.speed_kmh),
        duration_s,
        dt_s: set.dt_s,
        solver: set.solver,
    };
    let model = Model::from_vehicle(&set.vehicle);
    sim::check_settings(&model, &settings).map_err(|e| {
        let at = match &e {
            SimError::BadSetting {
                name: "duration_s", ..
            } => duration_field.unwrap_or(&time_fields[last]).clone(),
            SimError::BadSetting { .. } | SimError::StepTooCoarse { .. } => dt_field
                .cloned()
                .unwrap_or_else(|| FieldRef::unset(&set.manifest_file, "simulation.dt_s")),
            _ => FieldRef::unset(&set.manifest_file, "conditions.vehicle"),
        };
        let default = if dt_field.is_none() && at.path == "simulation.dt_s" {
            format!(" (not set: the default {DEFAULT_DT_S} s)")
        } else {
            String::new()
        };
        at.error(format!(
            "the simulation of {duration_s} s at dt = {} s{default} is refused: {e}",
            set.dt_s
        ))
    })
}
