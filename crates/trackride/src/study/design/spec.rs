//! The study file (TOML): the vehicle, the parameters, the sampling, the
//! objectives and the constraints, read into a validated [`StudySpec`].
//!
//! Every error names the file, line, column and field as written
//! (`study.toml:14:9: objectives[1].channel: no channel called …`).

use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use super::metric::{Metric, MetricKind, RunKey, SolverKind};
use super::parameters::{Domain, Parameter, ParameterError};
use super::sampling::MAX_POINTS;
use super::source::{self, VehicleSource};
use crate::dof::Dof;
use crate::input::{self, FileCtx, InputError, choice};
use crate::mobility::ride_limit::DEFAULT_DT_S as RIDE_LIMIT_DT_S;
use crate::study::course::{self, LoadedCourse};
use crate::terrain::iso8608::class_gd_n0_m3;
use crate::vehicle::VehicleError;
use crate::{Model, sim, units};

/// Default simulated time of a run metric, s.
pub const DEFAULT_DURATION_S: f64 = 60.0;
/// Default output step of a run metric, s (as `simulate`).
pub const DEFAULT_DT_S: f64 = 1e-3;
/// Default course of a run metric (as `simulate`).
pub const DEFAULT_COURSE: &str = "sine-7m";
/// Default speed of a run metric, km/h (as `simulate`).
pub const DEFAULT_SPEED_KMH: f64 = 15.0;
/// Default bootstrap resamples of the Sobol' indices.
pub const DEFAULT_BOOTSTRAP: usize = 500;
/// Longest run of a study metric, s (a guard against a slipped unit: a study
/// runs it once per variant).
pub const MAX_DURATION_S: f64 = 3600.0;

choice! {
    /// How the points of a study are chosen.
    pub enum Method ("sampling method") {
        /// Every combination of levels.
        Grid = "grid",
        /// Latin hypercube.
        Lhs = "lhs",
        /// Scrambled Sobol' sequence (Saltelli's design: Sobol' indices).
        Sobol = "sobol",
        /// Search: NSGA-II for several objectives, a bounded optimiser for one.
        Optimize = "optimize",
    }
}

choice! {
    /// Whether an objective is to be made small or large.
    pub enum Goal ("goal") {
        /// Smaller is better.
        Minimize = "minimize",
        /// Larger is better.
        Maximize = "maximize",
    }
}

/// The sampling plan, validated.
#[derive(Clone, Debug, PartialEq)]
pub enum Sampling {
    /// Full factorial: levels per parameter.
    Grid {
        /// Levels of each parameter, in the order of the parameters.
        levels: Vec<usize>,
    },
    /// Latin hypercube.
    Lhs {
        /// Points.
        samples: usize,
        /// Seed.
        seed: u64,
    },
    /// Saltelli's design on a scrambled Sobol' sequence.
    Sobol {
        /// Base points N (the study evaluates N (d + 2) variants).
        samples: usize,
        /// Seed of the scrambling and the bootstrap.
        seed: u64,
        /// Bootstrap resamples of the confidence intervals.
        bootstrap: usize,
    },
    /// Search.
    Optimize {
        /// Evaluations allowed.
        budget: usize,
        /// NSGA-II population (`None`: the default for the dimension).
        population: Option<usize>,
        /// Seed.
        seed: u64,
    },
}

impl Sampling {
    /// The method's name as written in a file.
    pub fn method(&self) -> Method {
        match self {
            Sampling::Grid { .. } => Method::Grid,
            Sampling::Lhs { .. } => Method::Lhs,
            Sampling::Sobol { .. } => Method::Sobol,
            Sampling::Optimize { .. } => Method::Optimize,
        }
    }
}

/// An objective or a constraint: a named metric, with a goal (objective)
/// or bounds (constraint).
#[derive(Clone, Debug, PartialEq)]
pub struct Criterion {
    /// Name as written (a column of the results).
    pub name: String,
    /// What is measured.
    pub metric: Metric,
    /// Objectives: minimise or maximise. `None` for a constraint.
    pub goal: Option<Goal>,
    /// Constraints: smallest value allowed.
    pub min: Option<f64>,
    /// Constraints: largest value allowed.
    pub max: Option<f64>,
}

impl Criterion {
    /// How far `value` lies outside the constraint's bounds, relative to the
    /// bound (`(min − v)/|min|` or `(v − max)/|max|`, absolute when the bound
    /// is 0); 0 when inside or for an objective; infinite for a non-finite
    /// value.
    pub fn violation(&self, value: f64) -> f64 {
        if self.goal.is_some() {
            return 0.0;
        }
        if !value.is_finite() {
            return f64::INFINITY;
        }
        let rel = |excess: f64, bound: f64| {
            if bound == 0.0 {
                excess
            } else {
                excess / bound.abs()
            }
        };
        let mut v = 0.0;
        if let Some(lo) = self.min
            && value < lo
        {
            v += rel(lo - value, lo);
        }
        if let Some(hi) = self.max
            && value > hi
        {
            v += rel(value - hi, hi);
        }
        v
    }

    /// The value minimised for this objective: `value`, or `−value` to
    /// maximise.
    pub fn minimised(&self, value: f64) -> f64 {
        match self.goal {
            Some(Goal::Maximize) => -value,
            Some(Goal::Minimize) | None => value,
        }
    }
}

/// The files a study names, already loaded: the vehicle and the courses
/// of its run metrics by name as written (see [`StudySpec::from_toml_with`]).
#[derive(Clone, Debug, Default)]
pub struct Preloaded {
    /// The vehicle, instead of the one the `vehicle` key names.
    pub vehicle: Option<VehicleSource>,
    /// Courses by name as written, in the order the criteria name them.
    pub courses: Vec<(String, LoadedCourse)>,
}

/// A validated study.
#[derive(Clone, Debug)]
pub struct StudySpec {
    /// Name.
    pub name: String,
    /// The study file as named.
    pub file: String,
    /// The study file's text (hashed with the vehicle's to recognise a resumed study).
    pub text: String,
    /// The vehicle.
    pub vehicle: VehicleSource,
    /// Parameters, in file order.
    pub parameters: Vec<Parameter>,
    /// Sampling.
    pub sampling: Sampling,
    /// Objectives, in file order.
    pub objectives: Vec<Criterion>,
    /// Constraints, in file order.
    pub constraints: Vec<Criterion>,
    /// The courses the run metrics drive, by name as written.
    pub courses: Vec<(String, LoadedCourse)>,
}

impl StudySpec {
    /// Objectives, then constraints: the order of every value vector of the
    /// study.
    pub fn criteria(&self) -> impl Iterator<Item = &Criterion> {
        self.objectives.iter().chain(&self.constraints)
    }

    /// Variants the plan evaluates (for `optimize`, the budget).
    pub fn variant_count(&self) -> usize {
        let d = self.parameters.len();
        match &self.sampling {
            Sampling::Grid { levels } => levels.iter().product(),
            Sampling::Lhs { samples, .. } => *samples,
            Sampling::Sobol { samples, .. } => samples * (d + 2),
            Sampling::Optimize { budget, .. } => *budget,
        }
    }

    /// Read a study file.
    ///
    /// # Errors
    /// [`InputError`] when the file cannot be read, or a field is wrong (file,
    /// line, column and field in the message), or the vehicle it names is
    /// not valid.
    pub fn from_file(path: &Path) -> Result<Self, InputError> {
        let text = input::read_text(path, input::FileKind::Toml)?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Self::from_toml_str(&text, &path.display().to_string(), dir)
    }

    /// Read study text `text` named `file`; a vehicle file, course file or
    /// manifest it names is relative to `base_dir`.
    ///
    /// # Errors
    /// As [`StudySpec::from_file`].
    pub fn from_toml_str(text: &str, file: &str, base_dir: &Path) -> Result<Self, InputError> {
        Self::from_toml_with(text, file, base_dir, &Preloaded::default())
    }

    /// As [`StudySpec::from_toml_str`], with the vehicle and the courses in
    /// `preloaded` taken as they are instead of read from files (a study
    /// evaluated where its files are not: [`super::batch::PortableStudy`]).
    ///
    /// # Errors
    /// As [`StudySpec::from_file`].
    pub fn from_toml_with(
        text: &str,
        file: &str,
        base_dir: &Path,
        preloaded: &Preloaded,
    ) -> Result<Self, InputError> {
        let ctx = FileCtx::new(file, text);
        let raw: RawStudy = ctx.parse_toml()?;
        let name = raw.name.get_ref().trim().to_string();
        if name.is_empty() {
            return Err(ctx.err("name", raw.name.span(), "must not be empty"));
        }
        let vehicle = match (&preloaded.vehicle, &raw.vehicle) {
            (Some(v), _) => v.clone(),
            (None, None) => source::load("bmp2", base_dir)?,
            (None, Some(v)) => source::load(v.get_ref(), base_dir).map_err(|e| match e {
                // A missing file is the study file's error, at its field.
                VehicleError::Io { message, .. } => ctx.err(
                    "vehicle",
                    v.span(),
                    format!(
                        "cannot read vehicle file {}: {message} (give `bmp2` or a vehicle file relative to the study file)",
                        base_dir.join(v.get_ref()).display()
                    ),
                ),
                other => other,
            })?,
        };
        let parameters = read_parameters(&ctx, &raw, &vehicle)?;
        let sampling = read_sampling(&ctx, &raw, &parameters)?;
        let v = vehicle.document.vehicle()?;
        let model = Model::from_vehicle(&v);
        let mut reader = CriterionReader {
            ctx: &ctx,
            channels: sim::available_channels(&v)
                .into_iter()
                .map(|c| c.0)
                .collect(),
            station_names: model.station_names.clone(),
            has_travel: v.stations.iter().any(|s| s.travel.is_some()),
            base_dir,
            courses: preloaded.courses.clone(),
            names: Vec::new(),
        };
        let objectives = raw
            .objectives
            .iter()
            .enumerate()
            .map(|(i, c)| reader.read(&format!("objectives[{i}]"), c, true))
            .collect::<Result<Vec<_>, _>>()?;
        let constraints = raw
            .constraints
            .iter()
            .enumerate()
            .map(|(i, c)| reader.read(&format!("constraints[{i}]"), c, false))
            .collect::<Result<Vec<_>, _>>()?;
        if objectives.is_empty() {
            return Err(ctx.err(
                "objectives",
                0..0,
                "a study needs at least one [[objectives]] table",
            ));
        }
        if sampling.method() == Method::Optimize && objectives.len() > 3 {
            // NSGA-II's crowding degrades past three objectives; say so
            // rather than return a poor front.
            return Err(ctx
                .err(
                    "objectives",
                    0..0,
                    format!(
                        "`optimize` handles one to three objectives; this study has {} (sample with `lhs` or `sobol` instead)",
                        objectives.len()
                    ),
                ));
        }
        if let Sampling::Optimize {
            budget, population, ..
        } = &sampling
        {
            let s = raw.sampling.get_ref();
            let at = s
                .population
                .as_ref()
                .map_or(raw.sampling.span(), Spanned::span);
            let batch = if objectives.len() > 1 {
                let p = population.unwrap_or_else(|| (4 * parameters.len()).max(40));
                if p % 2 == 1 {
                    return Err(ctx.err(
                        "sampling.population",
                        at,
                        format!(
                            "NSGA-II needs an even population (offspring come in pairs), got {p}"
                        ),
                    ));
                }
                p
            } else {
                population.unwrap_or(4 + (3.0 * (parameters.len() as f64).ln()).floor() as usize)
            };
            if *budget < batch {
                return Err(ctx.err(
                    "sampling.budget",
                    s.budget.as_ref().map_or(raw.sampling.span(), Spanned::span),
                    format!(
                        "a budget of {budget} evaluations is less than one generation of {batch} (set a larger budget or a smaller sampling.population)"
                    ),
                ));
            }
        }
        let courses = reader.courses;
        let spec = Self {
            name,
            file: file.to_string(),
            text: text.to_string(),
            vehicle,
            parameters,
            sampling,
            objectives,
            constraints,
            courses,
        };
        let n = spec.variant_count();
        if n > MAX_POINTS {
            return Err(ctx.err(
                "sampling",
                raw.sampling.span(),
                format!("the plan has {n} variants, more than the limit of {MAX_POINTS}"),
            ));
        }
        Ok(spec)
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStudy {
    name: Spanned<String>,
    #[serde(default)]
    vehicle: Option<Spanned<String>>,
    #[serde(default)]
    parameters: Vec<Spanned<RawParameter>>,
    sampling: Spanned<RawSampling>,
    #[serde(default)]
    objectives: Vec<Spanned<RawCriterion>>,
    #[serde(default)]
    constraints: Vec<Spanned<RawCriterion>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawParameter {
    path: Spanned<String>,
    #[serde(default)]
    range: Option<Spanned<Vec<f64>>>,
    #[serde(default)]
    values: Option<Spanned<Vec<f64>>>,
    #[serde(default)]
    scale: Option<Spanned<Vec<f64>>>,
    #[serde(default)]
    levels: Option<Spanned<i64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSampling {
    method: Spanned<Method>,
    #[serde(default)]
    samples: Option<Spanned<i64>>,
    #[serde(default)]
    seed: Option<Spanned<i64>>,
    #[serde(default)]
    levels: Option<Spanned<i64>>,
    #[serde(default)]
    budget: Option<Spanned<i64>>,
    #[serde(default)]
    population: Option<Spanned<i64>>,
    #[serde(default)]
    bootstrap: Option<Spanned<i64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCriterion {
    name: Spanned<String>,
    metric: Spanned<MetricKind>,
    #[serde(default)]
    goal: Option<Spanned<Goal>>,
    #[serde(default)]
    min: Option<Spanned<f64>>,
    #[serde(default)]
    max: Option<Spanned<f64>>,
    #[serde(default)]
    channel: Option<Spanned<String>>,
    #[serde(default)]
    input: Option<Spanned<String>>,
    #[serde(default)]
    mode: Option<Spanned<String>>,
    #[serde(default)]
    station: Option<Spanned<String>>,
    #[serde(default)]
    class: Option<Spanned<String>>,
    #[serde(default)]
    course: Option<Spanned<String>>,
    #[serde(default)]
    speed_kmh: Option<Spanned<f64>>,
    #[serde(default)]
    duration_s: Option<Spanned<f64>>,
    #[serde(default)]
    dt_s: Option<Spanned<f64>>,
    #[serde(default)]
    solver: Option<Spanned<SolverKind>>,
}

/// A count field: a whole number from `lo` to `hi`.
fn count(
    ctx: &FileCtx<'_>,
    path: &str,
    v: &Spanned<i64>,
    lo: i64,
    hi: usize,
) -> Result<usize, InputError> {
    let n = *v.get_ref();
    if n < lo || n as u64 > hi as u64 {
        return Err(ctx.err(
            path,
            v.span(),
            format!("must be a whole number from {lo} to {hi}, got {n}"),
        ));
    }
    Ok(n as usize)
}

fn read_parameters(
    ctx: &FileCtx<'_>,
    raw: &RawStudy,
    vehicle: &VehicleSource,
) -> Result<Vec<Parameter>, InputError> {
    if raw.parameters.is_empty() {
        return Err(ctx.err(
            "parameters",
            0..0,
            "a study needs at least one [[parameters]] table",
        ));
    }
    let mut out: Vec<Parameter> = Vec::new();
    for (i, sp) in raw.parameters.iter().enumerate() {
        let p = sp.get_ref();
        let at = |field: &str| format!("parameters[{i}].{field}");
        let given: Vec<(&str, &Spanned<Vec<f64>>)> = [
            ("range", &p.range),
            ("values", &p.values),
            ("scale", &p.scale),
        ]
        .into_iter()
        .filter_map(|(k, v)| v.as_ref().map(|v| (k, v)))
        .collect();
        let (kind, list) = match given.as_slice() {
            [one] => *one,
            [] => {
                return Err(ctx.err(
                    &format!("parameters[{i}]"),
                    sp.span(),
                    "give one of `range = [lo, hi]`, `values = [...]` or `scale = [lo, hi]`",
                ));
            }
            [_, second, ..] => {
                return Err(ctx.err(
                    &at(second.0),
                    second.1.span(),
                    "give only one of `range`, `values` and `scale`",
                ));
            }
        };
        let pair = |what: &str| -> Result<(f64, f64), InputError> {
            match list.get_ref().as_slice() {
                &[lo, hi] => Ok((lo, hi)),
                other => Err(ctx.err(
                    &at(kind),
                    list.span(),
                    format!("{what} must be two numbers [lo, hi], got {}", other.len()),
                )),
            }
        };
        let domain = match kind {
            "range" => {
                let (lo, hi) = pair("a range")?;
                Domain::Range { lo, hi }
            }
            "scale" => {
                let (lo, hi) = pair("a scale")?;
                if lo <= 0.0 {
                    return Err(ctx.err(
                        &at(kind),
                        list.span(),
                        format!("scale factors must be positive, got {lo}"),
                    ));
                }
                Domain::Scale { lo, hi }
            }
            _ => Domain::Values(list.get_ref().clone()),
        };
        let param =
            Parameter::resolve(&vehicle.document, p.path.get_ref(), domain).map_err(|e| {
                let (field, span) = match &e {
                    ParameterError::Path(_) | ParameterError::ComparisonOnly { .. } => {
                        (at("path"), p.path.span())
                    }
                    ParameterError::Domain(_) => (at(kind), list.span()),
                };
                ctx.err(&field, span, e.to_string())
            })?;
        // Two parameters that set one field would fight: the later wins
        // silently. Refuse.
        for (j, q) in out.iter().enumerate() {
            if let Some((f, _)) = param
                .fields
                .iter()
                .find(|(f, _)| q.fields.iter().any(|(g, _)| g == f))
            {
                return Err(ctx.err(
                    &at("path"),
                    p.path.span(),
                    format!("sets `{f}`, which parameters[{j}] (`{}`) sets too", q.path),
                ));
            }
        }
        if let Some(l) = &p.levels
            && matches!(param.domain, Domain::Values(_))
        {
            return Err(ctx.err(
                &at("levels"),
                l.span(),
                "a list of values sets its own levels (one per value)",
            ));
        }
        out.push(param);
    }
    Ok(out)
}

fn read_sampling(
    ctx: &FileCtx<'_>,
    raw: &RawStudy,
    parameters: &[Parameter],
) -> Result<Sampling, InputError> {
    let s = raw.sampling.get_ref();
    let method = *s.method.get_ref();
    let allowed: &[&str] = match method {
        Method::Grid => &["levels"],
        Method::Lhs => &["samples", "seed"],
        Method::Sobol => &["samples", "seed", "bootstrap"],
        Method::Optimize => &["budget", "population", "seed"],
    };
    for (key, span) in [
        ("samples", s.samples.as_ref().map(Spanned::span)),
        ("seed", s.seed.as_ref().map(Spanned::span)),
        ("levels", s.levels.as_ref().map(Spanned::span)),
        ("budget", s.budget.as_ref().map(Spanned::span)),
        ("population", s.population.as_ref().map(Spanned::span)),
        ("bootstrap", s.bootstrap.as_ref().map(Spanned::span)),
    ] {
        if let Some(span) = span
            && !allowed.contains(&key)
        {
            return Err(ctx.err(
                &format!("sampling.{key}"),
                span,
                format!(
                    "has no meaning for method `{}` (it takes {})",
                    method.as_str(),
                    allowed
                        .iter()
                        .map(|k| format!("`{k}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        }
    }
    let required = |v: Option<Spanned<i64>>, key: &str| {
        v.ok_or_else(|| {
            ctx.err(
                "sampling",
                raw.sampling.span(),
                format!("method `{}` needs `{key}`", method.as_str()),
            )
        })
    };
    let seed = match &s.seed {
        None => 1,
        Some(v) if *v.get_ref() >= 0 => *v.get_ref() as u64,
        Some(v) => {
            return Err(ctx.err("sampling.seed", v.span(), "must not be negative"));
        }
    };
    Ok(match method {
        Method::Grid => {
            let default = s
                .levels
                .as_ref()
                .map(|l| count(ctx, "sampling.levels", l, 1, MAX_POINTS))
                .transpose()?;
            let mut levels = Vec::new();
            for (i, p) in parameters.iter().enumerate() {
                let own = raw.parameters[i]
                    .get_ref()
                    .levels
                    .as_ref()
                    .map(|l| count(ctx, &format!("parameters[{i}].levels"), l, 1, MAX_POINTS))
                    .transpose()?;
                let n = match (p.levels(), own, default) {
                    (Some(n), _, _) => n,
                    (None, Some(n), _) | (None, None, Some(n)) => n,
                    (None, None, None) => {
                        return Err(ctx
                            .err(
                                "sampling",
                                raw.sampling.span(),
                                format!(
                                    "method `grid` needs `levels` (here, or in parameters[{i}] for `{}`)",
                                    p.path
                                ),
                            ));
                    }
                };
                levels.push(n);
            }
            if levels
                .iter()
                .try_fold(1usize, |a, &n| a.checked_mul(n))
                .is_none_or(|n| n > MAX_POINTS)
            {
                return Err(ctx.err(
                    "sampling.levels",
                    raw.sampling.span(),
                    format!(
                        "the grid {} has more than {MAX_POINTS} variants",
                        levels
                            .iter()
                            .map(usize::to_string)
                            .collect::<Vec<_>>()
                            .join(" × ")
                    ),
                ));
            }
            Sampling::Grid { levels }
        }
        Method::Lhs => Sampling::Lhs {
            samples: count(
                ctx,
                "sampling.samples",
                &required(s.samples.clone(), "samples")?,
                1,
                MAX_POINTS,
            )?,
            seed,
        },
        Method::Sobol => Sampling::Sobol {
            samples: count(
                ctx,
                "sampling.samples",
                &required(s.samples.clone(), "samples")?,
                4,
                MAX_POINTS / (parameters.len() + 2),
            )?,
            seed,
            bootstrap: s
                .bootstrap
                .as_ref()
                .map(|b| count(ctx, "sampling.bootstrap", b, 0, 100_000))
                .transpose()?
                .unwrap_or(DEFAULT_BOOTSTRAP),
        },
        Method::Optimize => Sampling::Optimize {
            budget: count(
                ctx,
                "sampling.budget",
                &required(s.budget.clone(), "budget")?,
                1,
                MAX_POINTS,
            )?,
            population: s
                .population
                .as_ref()
                .map(|p| count(ctx, "sampling.population", p, 4, 100_000))
                .transpose()?,
            seed,
        },
    })
}

/// Reads objectives and constraints against the baseline vehicle.
struct CriterionReader<'a> {
    ctx: &'a FileCtx<'a>,
    channels: Vec<String>,
    station_names: Vec<String>,
    has_travel: bool,
    base_dir: &'a Path,
    courses: Vec<(String, LoadedCourse)>,
    names: Vec<String>,
}

impl CriterionReader<'_> {
    fn read(
        &mut self,
        at: &str,
        sc: &Spanned<RawCriterion>,
        objective: bool,
    ) -> Result<Criterion, InputError> {
        let ctx = self.ctx;
        let c = sc.get_ref();
        let field = |f: &str| format!("{at}.{f}");
        let name = c.name.get_ref().trim().to_string();
        if name.is_empty() || name.contains([',', '"', '\n']) {
            return Err(ctx
                .err(
                    &field("name"),
                    c.name.span(),
                    "must be a non-empty name without commas, quotes or line breaks (it heads a CSV column)",
                ));
        }
        if self.names.contains(&name) {
            return Err(ctx.err(
                &field("name"),
                c.name.span(),
                format!("`{name}` names another objective or constraint already"),
            ));
        }
        self.names.push(name.clone());
        let kind = *c.metric.get_ref();
        // Goal for objectives, bounds for constraints.
        let (goal, min, max) = if objective {
            for (k, v) in [("min", &c.min), ("max", &c.max)] {
                if let Some(v) = v {
                    return Err(ctx.err(
                        &field(k),
                        v.span(),
                        "an objective has a goal, not bounds (bounds belong to [[constraints]])",
                    ));
                }
            }
            (
                Some(c.goal.as_ref().map_or(Goal::Minimize, |g| *g.get_ref())),
                None,
                None,
            )
        } else {
            if let Some(g) = &c.goal {
                return Err(ctx.err(
                    &field("goal"),
                    g.span(),
                    "a constraint has bounds (`min`, `max`), not a goal",
                ));
            }
            let bound = |v: &Option<Spanned<f64>>, k: &str| -> Result<Option<f64>, InputError> {
                match v {
                    Some(x) if !x.get_ref().is_finite() => {
                        Err(ctx.err(&field(k), x.span(), "must be a finite number"))
                    }
                    Some(x) => Ok(Some(*x.get_ref())),
                    None => Ok(None),
                }
            };
            let (lo, hi) = (bound(&c.min, "min")?, bound(&c.max, "max")?);
            if lo.is_none() && hi.is_none() {
                return Err(ctx.err(at, sc.span(), "a constraint needs `min`, `max` or both"));
            }
            if let (Some(l), Some(h)) = (lo, hi)
                && l > h
            {
                return Err(ctx.err(
                    &field("max"),
                    c.max.as_ref().expect("given").span(),
                    format!("max {h} is below min {l}"),
                ));
            }
            (None, lo, hi)
        };
        let metric = self.metric(at, c, kind)?;
        Ok(Criterion {
            name,
            metric,
            goal,
            min,
            max,
        })
    }

    /// The metric, with every field it takes checked and every field it
    /// does not take refused.
    fn metric(
        &mut self,
        at: &str,
        c: &RawCriterion,
        kind: MetricKind,
    ) -> Result<Metric, InputError> {
        let ctx = self.ctx;
        let field = |f: &str| format!("{at}.{f}");
        let takes = kind.fields();
        for (k, span) in [
            ("channel", c.channel.as_ref().map(Spanned::span)),
            ("input", c.input.as_ref().map(Spanned::span)),
            ("mode", c.mode.as_ref().map(Spanned::span)),
            ("station", c.station.as_ref().map(Spanned::span)),
            ("class", c.class.as_ref().map(Spanned::span)),
            ("course", c.course.as_ref().map(Spanned::span)),
            ("speed_kmh", c.speed_kmh.as_ref().map(Spanned::span)),
            ("duration_s", c.duration_s.as_ref().map(Spanned::span)),
            ("dt_s", c.dt_s.as_ref().map(Spanned::span)),
            ("solver", c.solver.as_ref().map(Spanned::span)),
        ] {
            if let Some(span) = span
                && !takes.contains(&k)
            {
                let list = if takes.is_empty() {
                    "no other field".to_string()
                } else {
                    takes
                        .iter()
                        .map(|k| format!("`{k}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                return Err(ctx.err(
                    &field(k),
                    span,
                    format!(
                        "has no meaning for metric `{}` (it takes {list})",
                        kind.as_str()
                    ),
                ));
            }
        }
        let run = match kind {
            MetricKind::ModeFrequency
            | MetricKind::ModeDamping
            | MetricKind::StaticWheelLoad
            | MetricKind::StaticDeflection
            | MetricKind::RideLimitSpeed => None,
            _ => Some(self.run_key(at, c)?),
        };
        let channel = |s: &Option<Spanned<String>>, key: &str, default: Option<&str>| {
            let Some(s) = s else {
                return default.map(str::to_string).ok_or_else(|| {
                    ctx.err(
                        at,
                        0..0,
                        format!("metric `{}` needs `{key}`", kind.as_str()),
                    )
                });
            };
            let name = s.get_ref().trim();
            if self.channels.iter().any(|c| c == name) {
                Ok(name.to_string())
            } else {
                Err(ctx.err(
                    &field(key),
                    s.span(),
                    format!(
                        "no channel called `{name}` (`trackride channels` lists them){}",
                        suggestion(name, &self.channels)
                    ),
                ))
            }
        };
        let station = |s: &Option<Spanned<String>>| -> Result<Option<usize>, InputError> {
            let Some(s) = s else { return Ok(None) };
            let name = s.get_ref().trim();
            self.station_names
                .iter()
                .position(|n| n == name)
                .map(Some)
                .ok_or_else(|| {
                    ctx.err(
                        &field("station"),
                        s.span(),
                        format!(
                            "no station `{name}`; the stations are {}",
                            self.station_names.join(", ")
                        ),
                    )
                })
        };
        let mode = || -> Result<Dof, InputError> {
            let Some(m) = &c.mode else {
                return Err(ctx.err(
                    at,
                    0..0,
                    format!(
                        "metric `{}` needs `mode` (e.g. \"hull pitch\")",
                        kind.as_str()
                    ),
                ));
            };
            Dof::parse(m.get_ref(), &self.station_names).ok_or_else(|| {
                let names: Vec<String> = (0..Dof::count(self.station_names.len()))
                    .map(|i| Dof::from_index(i).motion_name(&self.station_names))
                    .collect();
                ctx.err(
                    &field("mode"),
                    m.span(),
                    format!(
                        "no mode `{}`: a mode is named by the motion it is dominated by: {}",
                        m.get_ref(),
                        names.join(", ")
                    ),
                )
            })
        };
        Ok(match kind {
            MetricKind::ModeFrequency => Metric::ModeFrequency { dof: mode()? },
            MetricKind::ModeDamping => Metric::ModeDamping { dof: mode()? },
            MetricKind::StaticWheelLoad => Metric::StaticWheelLoad {
                station: station(&c.station)?,
            },
            MetricKind::StaticDeflection => Metric::StaticDeflection {
                station: station(&c.station)?,
            },
            MetricKind::RideLimitSpeed => {
                let Some(cl) = &c.class else {
                    return Err(ctx.err(
                        at,
                        0..0,
                        "metric `ride_limit_speed_kmh` needs `class` (an ISO 8608 class, A to H)",
                    ));
                };
                let letter = cl.get_ref().trim().to_ascii_uppercase();
                let mut chars = letter.chars();
                let class = match (chars.next(), chars.next()) {
                    (Some(ch), None) if class_gd_n0_m3(ch).is_some() => ch,
                    _ => {
                        return Err(ctx.err(
                            &field("class"),
                            cl.span(),
                            format!("`{}` is not an ISO 8608 class (A to H)", cl.get_ref()),
                        ));
                    }
                };
                let solver = c
                    .solver
                    .as_ref()
                    .map_or(SolverKind::Linear, |s| *s.get_ref());
                let dt_s = self.step(&field("dt_s"), c.dt_s.as_ref(), RIDE_LIMIT_DT_S)?;
                Metric::RideLimitSpeed {
                    class,
                    solver,
                    dt_s,
                }
            }
            _ => {
                let run = run.expect("a run metric has its run");
                match kind {
                    MetricKind::Rms
                    | MetricKind::PeakToPeak
                    | MetricKind::MaxAbs
                    | MetricKind::CrestFactor => Metric::Channel {
                        kind,
                        channel: channel(&c.channel, "channel", None)?,
                        run,
                    },
                    MetricKind::Iso2631Aw
                    | MetricKind::Iso2631Vdv
                    | MetricKind::Iso2631Mtvv
                    | MetricKind::AbsorbedPower => Metric::Comfort {
                        kind,
                        channel: channel(&c.channel, "channel", Some("accel_seat"))?,
                        run,
                    },
                    MetricKind::Transmissibility => Metric::Transmissibility {
                        output: channel(&c.channel, "channel", Some("accel_seat"))?,
                        input: channel(&c.input, "input", None)?,
                        run,
                    },
                    MetricKind::LiftOffShare => Metric::LiftOffShare { run },
                    MetricKind::BumpStopTime | MetricKind::TravelUsed => {
                        if !self.has_travel {
                            return Err(ctx
                                .err(
                                    &field("metric"),
                                    c.metric.span(),
                                    "no station of the vehicle has a `travel` table (bump and rebound stops), so there is no travel to measure",
                                ));
                        }
                        if kind == MetricKind::BumpStopTime {
                            Metric::BumpStopTime { run }
                        } else {
                            Metric::TravelUsed {
                                station: station(&c.station)?,
                                run,
                            }
                        }
                    }
                    _ => unreachable!("non-run metrics handled above"),
                }
            }
        })
    }

    /// A positive step no coarser than a tenth of a second.
    fn step(&self, path: &str, v: Option<&Spanned<f64>>, default: f64) -> Result<f64, InputError> {
        let Some(v) = v else { return Ok(default) };
        let x = *v.get_ref();
        if !(x.is_finite() && x > 0.0 && x <= 0.1) {
            return Err(self.ctx.err(
                path,
                v.span(),
                format!("must be a positive step of at most 0.1 s, got {x}"),
            ));
        }
        Ok(x)
    }

    /// The run a run metric needs: course (loaded once per name), speed,
    /// duration, step and solver.
    fn run_key(&mut self, at: &str, c: &RawCriterion) -> Result<RunKey, InputError> {
        let ctx = self.ctx;
        let field = |f: &str| format!("{at}.{f}");
        let course_name = c.course.as_ref().map_or(DEFAULT_COURSE.to_string(), |s| {
            s.get_ref().trim().to_string()
        });
        if !self.courses.iter().any(|(n, _)| *n == course_name) {
            // An embedded name wins; a file is relative to the study file.
            let found = course::load_course(&course_name).or_else(|e| {
                let rel = self.base_dir.join(&course_name);
                if rel.exists() {
                    course::load_course(&rel.display().to_string())
                } else {
                    Err(e)
                }
            });
            let loaded = found.map_err(|e| {
                let span = c.course.as_ref().map_or(0..0, Spanned::span);
                ctx.err(&field("course"), span, e.to_string())
            })?;
            self.courses.push((course_name.clone(), loaded));
        }
        let positive = |v: Option<&Spanned<f64>>, key: &str, default: f64, hi: f64, unit: &str| {
            let Some(v) = v else { return Ok(default) };
            let x = *v.get_ref();
            if x.is_finite() && x > 0.0 && x <= hi {
                Ok(x)
            } else {
                Err(ctx.err(
                    &field(key),
                    v.span(),
                    format!("must be positive and at most {hi} {unit}, got {x}"),
                ))
            }
        };
        let speed_kmh = positive(
            c.speed_kmh.as_ref(),
            "speed_kmh",
            DEFAULT_SPEED_KMH,
            200.0,
            "km/h",
        )?;
        let duration_s = positive(
            c.duration_s.as_ref(),
            "duration_s",
            DEFAULT_DURATION_S,
            MAX_DURATION_S,
            "s",
        )?;
        let dt_s = self.step(&field("dt_s"), c.dt_s.as_ref(), DEFAULT_DT_S)?;
        if dt_s > duration_s {
            return Err(ctx.err(
                &field("dt_s"),
                c.dt_s.as_ref().map_or(0..0, Spanned::span),
                format!("the step {dt_s} s is longer than the run ({duration_s} s)"),
            ));
        }
        if duration_s / dt_s > 1e7 {
            return Err(ctx
                .err(
                    &field("duration_s"),
                    c.duration_s.as_ref().map_or(0..0, Spanned::span),
                    format!(
                        "{duration_s} s at dt = {dt_s} s is {:.0} samples per variant, more than 10 million",
                        duration_s / dt_s
                    ),
                ));
        }
        Ok(RunKey {
            course: course_name,
            speed_mps: units::kmh_to_mps(speed_kmh),
            duration_s,
            dt_s,
            solver: c
                .solver
                .as_ref()
                .map_or(SolverKind::Linear, |s| *s.get_ref()),
        })
    }
}

/// ` (did you mean `x`?)` for the closest known name within a few edits.
fn suggestion(name: &str, known: &[String]) -> String {
    let best = known
        .iter()
        .map(|k| (edit_distance(name, k), k))
        .min_by_key(|(d, _)| *d);
    match best {
        Some((d, k)) if d <= 3 && d < name.len() => format!("; did you mean `{k}`?"),
        _ => String::new(),
    }
}

/// Levenshtein distance between two short names.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}
