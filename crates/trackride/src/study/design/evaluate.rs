//! One variant of a study: the vehicle with the variant's parameter values,
//! and the value of every objective and constraint on it.
//!
//! The analyses a variant needs are done once each: the modal analysis for
//! every modal metric, the static solution for every static metric, and one
//! simulation per distinct run ([`RunKey`]: course, speed, duration, step
//! and solver) recording only the channels that run's metrics read.

use crate::comfort::{self, Weighting, WeightingFilter};
use crate::dof::Dof;
use crate::metrics::Window;
use crate::mobility::{self, LimitSpeed, RoughnessLevel};
use crate::modal;
use std::sync::Arc;

use crate::sim::{
    NonlinearOptions, Response, RoadInput, RoadSamples, Simulator, Solver, Tolerances,
};
use crate::statics;
use crate::study::ride_limit::curve_settings;
use crate::terrain::Course;
use crate::transmissibility;
use crate::vehicle::{PathError, VehicleDocument};
use crate::{Model, Vehicle, dsp, units};

use super::metric::{Metric, MetricKind, RunKey, SolverKind};
use super::parameters;
use super::spec::StudySpec;

/// Why a variant has no values: the message recorded in its row.
pub type VariantError = String;

/// The engine solver of a run metric: the nonlinear one with every
/// nonlinearity and the default tolerances (as `simulate --solver nonlinear`).
pub fn solver(kind: SolverKind) -> Solver {
    match kind {
        SolverKind::Linear => Solver::Linear,
        SolverKind::Nonlinear => Solver::Nonlinear {
            method: crate::sim::NonlinearMethod::default(),
            options: NonlinearOptions::ALL,
            tolerances: Tolerances::default(),
        },
    }
}

/// A distinct run of the study and what it records.
#[derive(Debug)]
struct RunGroup<'s> {
    key: &'s RunKey,
    course: &'s Course,
    channels: Vec<String>,
    /// The Wk filter at the run's sample rate, when a comfort metric needs it.
    wk: Option<WeightingFilter>,
    /// The road input under the vehicle file's stations, tabulated on the
    /// run's grid (read by every variant whose stations stand where the
    /// file's do), when it fits [`MAX_ROAD_TABLE_BYTES`].
    road: Option<Arc<RoadSamples>>,
}

/// Largest road table kept for a run of a study, bytes.
pub const MAX_ROAD_TABLE_BYTES: usize = 64 << 20;

/// Evaluates variants of one study.
#[derive(Debug)]
pub struct Evaluator<'s> {
    spec: &'s StudySpec,
    groups: Vec<RunGroup<'s>>,
    /// Per criterion (objectives then constraints), its run group.
    group_of: Vec<Option<usize>>,
}

impl<'s> Evaluator<'s> {
    /// Prepare the evaluation of `spec`'s criteria: group the run metrics
    /// by run and list each run's channels.
    ///
    /// # Errors
    /// A message when the Wk filter cannot be designed at a run's sample rate.
    pub fn new(spec: &'s StudySpec) -> Result<Self, VariantError> {
        let v = spec.vehicle.document.vehicle().map_err(|e| e.to_string())?;
        let names: Vec<String> = Model::from_vehicle(&v).station_names;
        let mut groups: Vec<RunGroup<'s>> = Vec::new();
        let mut group_of = Vec::new();
        for c in spec.criteria() {
            let Some(key) = c.metric.run() else {
                group_of.push(None);
                continue;
            };
            let g = match groups.iter().position(|g| g.key == key) {
                Some(g) => g,
                None => {
                    let course = &spec
                        .courses
                        .iter()
                        .find(|(n, _)| *n == key.course)
                        .expect("the spec loads every course it names")
                        .1
                        .course;
                    let n = (key.duration_s / key.dt_s).round() as usize + 1;
                    let road = (n * v.stations.len() * 16 <= MAX_ROAD_TABLE_BYTES).then(|| {
                        Arc::new(RoadInput::new(&v, course, key.speed_mps).tabulate(key.dt_s, n))
                    });
                    groups.push(RunGroup {
                        key,
                        course,
                        channels: Vec::new(),
                        wk: None,
                        road,
                    });
                    groups.len() - 1
                }
            };
            let group = &mut groups[g];
            let mut need = |name: String| {
                if !group.channels.contains(&name) {
                    group.channels.push(name);
                }
            };
            match &c.metric {
                Metric::Channel { channel, .. } | Metric::Comfort { channel, .. } => {
                    need(channel.clone());
                }
                Metric::Transmissibility { output, input, .. } => {
                    need(output.clone());
                    need(input.clone());
                }
                Metric::LiftOffShare { .. } => {
                    names.iter().for_each(|n| need(format!("lift_off_{n}")))
                }
                Metric::BumpStopTime { .. } | Metric::TravelUsed { station: None, .. } => v
                    .stations
                    .iter()
                    .filter(|s| s.travel.is_some())
                    .for_each(|s| need(format!("susp_defl_{}", s.name))),
                Metric::TravelUsed {
                    station: Some(k), ..
                } => need(format!("susp_defl_{}", names[*k])),
                _ => {}
            }
            if matches!(
                c.metric.kind(),
                MetricKind::Iso2631Aw | MetricKind::Iso2631Vdv | MetricKind::Iso2631Mtvv
            ) && group.wk.is_none()
            {
                group.wk = Some(
                    WeightingFilter::new(Weighting::Wk, 1.0 / key.dt_s)
                        .map_err(|e| format!("{}: {e}", c.name))?,
                );
            }
            group_of.push(Some(g));
        }
        Ok(Self {
            spec,
            groups,
            group_of,
        })
    }

    /// Distinct simulated runs per variant.
    pub fn runs_per_variant(&self) -> usize {
        self.groups.len()
    }

    /// The vehicle document of the variant with parameter coordinates `x`
    /// (values, or factors for a scale; [`parameters::Parameter::coordinate`]),
    /// every set field's provenance `source` when given.
    ///
    /// # Errors
    /// [`PathError`] only for a spec whose parameters were resolved against
    /// another document.
    pub fn document(&self, x: &[f64], source: Option<&str>) -> Result<VehicleDocument, PathError> {
        parameters::apply(
            &self.spec.vehicle.document,
            &self.spec.parameters,
            x,
            source,
        )
    }

    /// The value of every criterion (objectives, then constraints) for the
    /// variant with parameter coordinates `x`.
    ///
    /// # Errors
    /// The message of the first failure: a value the vehicle file refuses,
    /// a vehicle the physical checks refuse (a mechanism, a tipping
    /// vehicle), a failed analysis or run, or a non-finite metric.
    pub fn evaluate(&self, x: &[f64]) -> Result<Vec<f64>, VariantError> {
        let doc = self.document(x, None).map_err(|e| e.to_string())?;
        let checked = Vehicle::from_toml_str_checked(&doc.to_toml(), "the variant's vehicle")
            .map_err(|e| e.to_string())?;
        self.evaluate_vehicle(&checked.vehicle)
    }

    /// The value of every criterion for `vehicle` (the baseline, or a
    /// variant already built).
    ///
    /// # Errors
    /// As [`Evaluator::evaluate`].
    pub fn evaluate_vehicle(&self, vehicle: &Vehicle) -> Result<Vec<f64>, VariantError> {
        let model = Model::from_vehicle(vehicle);
        let criteria: Vec<_> = self.spec.criteria().collect();
        let undamped = if criteria
            .iter()
            .any(|c| c.metric.kind() == MetricKind::ModeFrequency)
        {
            Some(modal::undamped(&model).map_err(|e| e.to_string())?)
        } else {
            None
        };
        let damped = if criteria
            .iter()
            .any(|c| c.metric.kind() == MetricKind::ModeDamping)
        {
            Some(modal::damped(&model).map_err(|e| e.to_string())?)
        } else {
            None
        };
        let statics = if criteria.iter().any(|c| {
            matches!(
                c.metric,
                Metric::StaticWheelLoad { .. } | Metric::StaticDeflection { .. }
            )
        }) {
            Some(statics::solve(vehicle, &model).map_err(|e| e.to_string())?)
        } else {
            None
        };
        let mut runs: Vec<Option<(Response, (usize, usize))>> = Vec::new();
        for g in &self.groups {
            runs.push(Some(run_group(vehicle, &model, g)?));
        }
        let mut out = Vec::with_capacity(criteria.len());
        for (c, g) in criteria.iter().zip(&self.group_of) {
            let value = match &c.metric {
                Metric::ModeFrequency { dof } => {
                    let modes = undamped.as_ref().expect("computed above");
                    let shares: Vec<&[f64]> = modes.iter().map(|m| &m.energy_shares[..]).collect();
                    let k = mode_of(&shares, *dof)?;
                    modes[k].frequency_hz
                }
                Metric::ModeDamping { dof } => {
                    let modes = damped.as_ref().expect("computed above");
                    let osc: Vec<&modal::DampedMode> =
                        modes.iter().filter(|m| m.oscillatory).collect();
                    let shares: Vec<&[f64]> = osc.iter().map(|m| &m.energy_shares[..]).collect();
                    let k = mode_of(&shares, *dof)?;
                    osc[k].damping_ratio
                }
                Metric::StaticWheelLoad { station } => {
                    let s = &statics.as_ref().expect("computed above").stations;
                    pick(station, s.iter().map(|s| s.wheel_load_n))
                }
                Metric::StaticDeflection { station } => {
                    let s = &statics.as_ref().expect("computed above").stations;
                    pick(station, s.iter().map(|s| s.suspension_deflection_m))
                }
                Metric::RideLimitSpeed {
                    class,
                    solver: kind,
                    dt_s,
                } => ride_limit_kmh(vehicle, &model, *class, *kind, *dt_s)?,
                metric => {
                    let g = g.expect("a run metric has a run group");
                    let (response, window) = runs[g].as_ref().expect("run above");
                    run_metric(
                        vehicle,
                        metric,
                        response,
                        *window,
                        self.groups[g].wk.as_ref(),
                    )?
                }
            };
            if !value.is_finite() {
                return Err(format!("{}: the value is {value}", c.name));
            }
            out.push(value);
        }
        Ok(out)
    }
}

/// The largest value, or station `k`'s.
fn pick(station: &Option<usize>, values: impl Iterator<Item = f64>) -> f64 {
    let v: Vec<f64> = values.collect();
    match station {
        Some(k) => v[*k],
        None => v.into_iter().fold(f64::NEG_INFINITY, f64::max),
    }
}

/// The mode in which `dof` holds the largest energy share.
fn mode_of(shares: &[&[f64]], dof: Dof) -> Result<usize, VariantError> {
    modal::assign_modes_to_dofs(shares, &[dof])[0]
        .ok_or_else(|| "the model has no oscillatory mode to measure".to_string())
}

/// Simulate one run group: the response and the window's sample range.
fn run_group(
    vehicle: &Vehicle,
    model: &Model,
    g: &RunGroup<'_>,
) -> Result<(Response, (usize, usize)), VariantError> {
    let key = g.key;
    let names: Vec<&str> = g.channels.iter().map(String::as_str).collect();
    let sim = Simulator::new(vehicle, model, key.dt_s, solver(key.solver), Some(&names)).map_err(
        |e| {
            format!(
                "{} at {:.3} km/h: {e}",
                key.course,
                units::mps_to_kmh(key.speed_mps)
            )
        },
    )?;
    // The table when this vehicle reads the road where the file's does
    // (the same values as evaluating the course; only faster).
    let direct = RoadInput::new(vehicle, g.course, key.speed_mps);
    let road = match &g.road {
        Some(table) => direct.clone().with_samples(table.clone()).unwrap_or(direct),
        None => direct,
    };
    let response = sim
        .run(&road, key.speed_mps, key.duration_s, &mut |_| {})
        .map_err(|e| {
            format!(
                "{} at {:.3} km/h: {e}",
                key.course,
                units::mps_to_kmh(key.speed_mps)
            )
        })?;
    let window = Window::default_for(&response);
    let (i0, i1) = window.indices(&response.time_s);
    if i1 < i0 + 2 {
        return Err(format!(
            "{}: the metrics window {:.3}–{:.3} s holds no samples (run longer)",
            key.course, window.start_s, window.end_s
        ));
    }
    Ok((response, (i0, i1)))
}

/// A run metric over the window `[i0, i1)`.
fn run_metric(
    vehicle: &Vehicle,
    metric: &Metric,
    r: &Response,
    (i0, i1): (usize, usize),
    wk: Option<&WeightingFilter>,
) -> Result<f64, VariantError> {
    let data = |name: &str| -> Result<&[f64], VariantError> {
        r.channel(name)
            .map(|c| &c.data[..])
            .ok_or_else(|| format!("no channel {name} recorded"))
    };
    let fs_hz = 1.0 / (r.time_s[1] - r.time_s[0]);
    Ok(match metric {
        Metric::Channel { kind, channel, .. } => {
            let s = dsp::stats(&data(channel)?[i0..i1]).map_err(|e| e.to_string())?;
            match kind {
                MetricKind::Rms => s.rms,
                MetricKind::PeakToPeak => s.peak_to_peak,
                MetricKind::MaxAbs => s.max_abs,
                _ => s
                    .crest_factor
                    .ok_or_else(|| format!("{channel} is zero over the window: no crest factor"))?,
            }
        }
        Metric::Comfort { kind, channel, .. } => {
            let x = data(channel)?;
            if *kind == MetricKind::AbsorbedPower {
                comfort::absorbed_power::from_signal(x, fs_hz, i0..i1).map_err(|e| e.to_string())?
            } else {
                let m = comfort::metrics::evaluate(x, wk.expect("designed for the group"), i0..i1)
                    .map_err(|e| e.to_string())?;
                match kind {
                    MetricKind::Iso2631Aw => m.a_w,
                    MetricKind::Iso2631Vdv => m.vdv,
                    _ => m.mtvv,
                }
            }
        }
        Metric::Transmissibility { output, input, .. } => {
            transmissibility::peak_to_peak_ratio(r, output, input, i0, i1)
                .map_err(|e| e.to_string())?
                .ratio
        }
        Metric::LiftOffShare { .. } => {
            let chans: Vec<&[f64]> = r
                .channels
                .iter()
                .filter(|c| c.name.starts_with("lift_off_"))
                .map(|c| &c.data[..])
                .collect();
            let n = (i0..i1)
                .filter(|&k| chans.iter().any(|c| c[k] > 0.5))
                .count();
            n as f64 / (i1 - i0) as f64
        }
        Metric::BumpStopTime { .. } => {
            let limits = stops(vehicle, None);
            let chans: Vec<(&[f64], f64)> = limits
                .iter()
                .map(|(name, bump, _)| Ok((data(&format!("susp_defl_{name}"))?, *bump)))
                .collect::<Result<_, VariantError>>()?;
            let n = (i0..i1)
                .filter(|&k| chans.iter().any(|(d, bump)| d[k] > *bump))
                .count();
            n as f64 / fs_hz
        }
        Metric::TravelUsed { station, .. } => {
            let mut used: f64 = 0.0;
            for (name, bump, rebound) in stops(vehicle, *station) {
                for &d in &data(&format!("susp_defl_{name}"))?[i0..i1] {
                    used = used.max(d / bump).max(-d / rebound);
                }
            }
            used
        }
        _ => unreachable!("not a run metric"),
    })
}

/// `(station name, bump travel, rebound travel)` of the stations with stops
/// (of station `only` when given), m.
fn stops(vehicle: &Vehicle, only: Option<usize>) -> Vec<(&str, f64, f64)> {
    vehicle
        .stations
        .iter()
        .enumerate()
        .filter(|(k, _)| only.is_none_or(|o| o == *k))
        .filter_map(|(_, s)| {
            s.travel
                .as_ref()
                .map(|t| (s.name.as_str(), t.bump_m.value, t.rebound_m.value))
        })
        .collect()
}

/// The ride-limiting speed on ISO 8608 class `class` ([`curve_settings`]
/// with step `dt_s` and the solver), km/h; the end of the search range when
/// the limit lies outside it.
fn ride_limit_kmh(
    vehicle: &Vehicle,
    model: &Model,
    class: char,
    kind: SolverKind,
    dt_s: f64,
) -> Result<f64, VariantError> {
    let mut settings = curve_settings(dt_s);
    settings.solver = solver(kind);
    let level = RoughnessLevel::class(class, &settings.road).map_err(|e| e.to_string())?;
    let r = mobility::ride_limit::ride_limit_speed(vehicle, model, &level, &settings, &|| {})
        .map_err(|e| format!("class {class}: {e}"))?;
    let mps = match r.outcome {
        LimitSpeed::Found { speed_mps, .. }
        | LimitSpeed::BelowRange { speed_mps, .. }
        | LimitSpeed::BeyondRange { speed_mps, .. } => speed_mps,
    };
    Ok(units::mps_to_kmh(mps))
}
