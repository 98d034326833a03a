//! `trackride study STUDY.toml`: a design study of many variants of one
//! vehicle, written as it runs (`variants.csv`), resumable, and summarised
//! at the end (`pareto.csv`, `sensitivity.csv`, `summary.json`,
//! `study.html`, `best.toml`).

mod journal;
mod page;
mod progress;

use std::collections::BTreeMap;
use std::io::Write;
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::Instant;

use anyhow::{Context, Result, anyhow};
use clap::Args;
use serde::{Deserialize, Serialize};
use trackride::Vehicle;
use trackride::study::design::evaluate::Evaluator;
use trackride::study::design::execute::{self, Execution, Variant};
use trackride::study::design::parameters::Domain;
use trackride::study::design::results::{self, Sensitivity, StudyResults};
use trackride::study::design::spec::StudySpec;

use super::{fnv1a_hex, print_json};
use crate::output::OutputDir;
use crate::usage::UsageError;

/// Arguments of `trackride study`.
#[derive(Args, Clone, Debug)]
pub struct StudyArgs {
    /// The study file (TOML): vehicle, parameters, sampling, objectives, constraints.
    pub file: PathBuf,
    /// Output folder.
    #[arg(long, default_value = "study", value_name = "DIR")]
    pub out: PathBuf,
    /// Print the summary as JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// Continue an interrupted study in --out: the variants it finished are
    /// kept, the others evaluated.
    #[arg(long)]
    pub resume: bool,
    /// Worker threads (default: one per core).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=1024))]
    pub jobs: Option<u16>,
    /// Write into an existing folder trackride did not create (its files are kept).
    #[arg(long)]
    pub force: bool,
    /// Format of the result tables: csv, or parquet (variants.parquet,
    /// pareto.parquet and sensitivity.parquet beside the CSV files;
    /// variants.csv stays, as the journal --resume reads).
    #[arg(long, value_enum, default_value_t = crate::columnar::Format::Csv)]
    pub format: crate::columnar::Format,
}

/// The record that ties an output folder to the study that wrote it.
const IDENTITY: &str = "resume.json";

/// What `--resume` checks: the same study file and vehicle.
#[derive(Debug, PartialEq, Serialize, Deserialize)]
struct Identity {
    study_file: String,
    study_fnv1a64: String,
    vehicle: String,
    vehicle_fnv1a64: String,
}

/// The study's summary: `summary.json`, and what `--json` prints.
#[derive(Serialize)]
struct Summary<'a> {
    name: &'a str,
    file: &'a str,
    vehicle: &'a str,
    /// Variants of the plan (the budget, for `optimize`).
    variants: usize,
    /// Variants with a result (this run and earlier ones).
    evaluated: usize,
    /// Variants evaluated by this run.
    evaluated_now: usize,
    /// Variants that failed (their error is in `variants.csv`).
    failed: usize,
    /// Variants that meet every constraint.
    feasible: usize,
    /// Simulated runs per variant.
    runs_per_variant: usize,
    method: &'static str,
    parameters: Vec<ParameterJson>,
    criteria: Vec<CriterionJson>,
    /// The vehicle file's own values, or why it has none.
    baseline: BaselineJson,
    pareto: &'a [usize],
    best: BTreeMap<String, BestJson>,
    recommended: Option<usize>,
    sensitivity: &'a [Sensitivity],
    notes: &'a [String],
    elapsed_s: f64,
}

#[derive(Serialize)]
struct ParameterJson {
    column: String,
    path: String,
    fields: Vec<String>,
    kind: &'static str,
    /// `[lo, hi]` of a range or scale; the list of values.
    domain: Vec<f64>,
    baseline: f64,
}

#[derive(Serialize)]
struct CriterionJson {
    name: String,
    role: &'static str,
    metric: &'static str,
    unit: Option<&'static str>,
    goal: Option<&'static str>,
    min: Option<f64>,
    max: Option<f64>,
}

#[derive(Serialize)]
struct BaselineJson {
    values: Option<BTreeMap<String, f64>>,
    error: Option<String>,
    feasible: bool,
}

#[derive(Serialize)]
struct BestJson {
    id: usize,
    value: f64,
    parameters: BTreeMap<String, f64>,
}

/// Run `trackride study`.
///
/// # Errors
/// A [`UsageError`] or input error (exit 2) for a bad study file, a bad
/// `--out`, or a `--resume` that does not match; an I/O error when a file
/// cannot be written.
pub fn run(args: &StudyArgs) -> Result<()> {
    let t0 = Instant::now();
    let spec = StudySpec::from_file(&args.file)?;
    let checked = Vehicle::from_toml_str_checked(&spec.vehicle.text, &spec.vehicle.label)?;
    for w in &checked.warnings {
        eprintln!("warning: {w}");
    }
    let evaluator = Evaluator::new(&spec).map_err(|e| anyhow!(e))?;
    let identity = Identity {
        study_file: args.file.display().to_string(),
        study_fnv1a64: fnv1a_hex(spec.text.as_bytes()),
        vehicle: spec.vehicle.label.clone(),
        vehicle_fnv1a64: fnv1a_hex(spec.vehicle.text.as_bytes()),
    };
    let mut out = OutputDir::prepare(&args.out, args.force)?;
    let done = previous_variants(&mut out, &spec, &identity, args)?;
    let n_done = done.len();
    // The journal restarts clean: the header and the rows kept, in id order.
    let mut kept: Vec<&Variant> = done.values().collect();
    kept.sort_by_key(|v| v.id);
    let mut start = journal::header_line(&spec);
    for v in &kept {
        start.extend(journal::row(&spec, v, None));
    }
    out.write_all(&[
        (
            IDENTITY,
            serde_json::to_string_pretty(&identity)?.as_bytes(),
        ),
        (journal::FILE, &start),
    ])?;
    let (file, _) = out.open_journal(journal::FILE, true)?;
    let journal_path = out.path().join(journal::FILE);
    let writer = Mutex::new(file);
    let write_error: Mutex<Option<std::io::Error>> = Mutex::new(None);
    let total = spec.variant_count();
    let progress = progress::Progress::new(total, n_done.min(total), false);
    let on_variant = |v: &Variant| {
        let line = journal::row(&spec, v, None);
        let mut f = writer.lock().unwrap_or_else(|e| e.into_inner());
        if let Err(e) = f.write_all(&line).and_then(|()| f.flush()) {
            write_error
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .get_or_insert(e);
        }
        progress.inc();
    };
    let jobs = args.jobs.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        usize::from,
    );
    let exec = Execution {
        jobs,
        done,
        on_variant: &on_variant,
    };
    let variants = execute::run(&spec, &evaluator, &exec);
    progress.finish();
    if let Some(e) = write_error.into_inner().unwrap_or_else(|e| e.into_inner()) {
        return Err(e).with_context(|| format!("{}: cannot append", journal_path.display()));
    }
    let variants = variants?;
    let baseline = evaluator.evaluate_vehicle(&checked.vehicle);
    let res = results::analyse(&spec, &variants);
    let channels = trackride::sim::available_channels(&checked.vehicle);
    let summary = summarise(
        &spec, &channels, &variants, &res, &baseline, n_done, &evaluator, t0,
    );
    let mut files = files(&spec, &variants, &res, &baseline, &summary, &evaluator)?;
    if args.format == crate::columnar::Format::Parquet {
        files.extend(parquet_tables(&files, &identity)?);
    }
    let refs: Vec<(&str, &[u8])> = files.iter().map(|(n, b)| (n.as_str(), &b[..])).collect();
    out.write_all(&refs)?;
    for note in out.finish()? {
        eprintln!("warning: {note}");
    }
    if args.json {
        print_json(&summary)?;
    } else {
        print_text(&spec, &summary, &res, out.path());
    }
    // A study none of whose variants has values answers nothing: its files
    // say why, and the exit code says it failed.
    if let Some(first) = variants.iter().find_map(|v| v.outcome.as_ref().err())
        && variants.iter().all(|v| v.outcome.is_err())
    {
        return Err(UsageError(format!(
            "every one of the {} variants failed (each error is in {}); the first: {first}",
            variants.len(),
            journal_path.display()
        ))
        .into());
    }
    Ok(())
}

/// The variants an earlier run into `out` finished (with `--resume`), or
/// none; without `--resume`, an unfinished study in `out` is refused so its
/// work is not lost.
fn previous_variants(
    out: &mut OutputDir,
    spec: &StudySpec,
    identity: &Identity,
    args: &StudyArgs,
) -> Result<std::collections::HashMap<usize, Variant>> {
    let dir = out.path().display().to_string();
    let file = out.path().join(journal::FILE).display().to_string();
    if !args.resume {
        if out.is_journal(journal::FILE)
            && let Some(text) = out.read_own(journal::FILE)?
        {
            let rows = text.lines().count().saturating_sub(1);
            if rows > 0 {
                return Err(UsageError(format!(
                    "--out {dir}: holds an unfinished study ({rows} variants in {file}); pass --resume to continue it, or choose another --out"
                ))
                .into());
            }
        }
        return Ok(Default::default());
    }
    let Some(id_text) = out.read_own(IDENTITY)? else {
        return Err(UsageError(format!(
            "--resume: {dir} holds no study of trackride's to continue (no {IDENTITY}); run without --resume to start one"
        ))
        .into());
    };
    let before: Identity = serde_json::from_str(&id_text)
        .map_err(|e| UsageError(format!("--resume: {dir}/{IDENTITY}: cannot read: {e}")))?;
    if before.study_fnv1a64 != identity.study_fnv1a64 {
        return Err(UsageError(format!(
            "--resume: the study in {dir} was run from another study file ({}, or this file changed since); choose another --out to start afresh",
            before.study_file
        ))
        .into());
    }
    if before.vehicle_fnv1a64 != identity.vehicle_fnv1a64 {
        return Err(UsageError(format!(
            "--resume: the vehicle {} changed since the study in {dir} began; choose another --out to start afresh",
            identity.vehicle
        ))
        .into());
    }
    match out.read_own(journal::FILE)? {
        Some(text) => journal::read(spec, &text, &file),
        None => Ok(Default::default()),
    }
}

fn domain_json(d: &Domain) -> (&'static str, Vec<f64>) {
    match d {
        Domain::Range { lo, hi } => ("range", vec![*lo, *hi]),
        Domain::Scale { lo, hi } => ("scale", vec![*lo, *hi]),
        Domain::Values(v) => ("values", v.clone()),
    }
}

/// The SI unit of a channel statistic's channel.
fn channel_unit(
    m: &trackride::study::design::metric::Metric,
    channels: &[(String, String, trackride::sim::ChannelKind)],
) -> Option<&'static str> {
    let trackride::study::design::metric::Metric::Channel { channel, .. } = m else {
        return None;
    };
    channels
        .iter()
        .find(|c| c.0 == *channel)
        .map(|c| c.2.unit())
}

#[allow(clippy::too_many_arguments)]
fn summarise<'a>(
    spec: &'a StudySpec,
    channels: &[(String, String, trackride::sim::ChannelKind)],
    variants: &[Variant],
    res: &'a StudyResults,
    baseline: &Result<Vec<f64>, String>,
    n_done: usize,
    evaluator: &Evaluator<'_>,
    t0: Instant,
) -> Summary<'a> {
    let names: Vec<String> = spec.criteria().map(|c| c.name.clone()).collect();
    Summary {
        name: &spec.name,
        file: &spec.file,
        vehicle: &spec.vehicle.label,
        variants: spec.variant_count(),
        evaluated: variants.iter().filter(|v| v.outcome.is_ok()).count(),
        evaluated_now: variants.len().saturating_sub(n_done),
        failed: variants.iter().filter(|v| v.outcome.is_err()).count(),
        feasible: res.feasible.iter().filter(|f| **f).count(),
        runs_per_variant: evaluator.runs_per_variant(),
        method: spec.sampling.method().as_str(),
        parameters: spec
            .parameters
            .iter()
            .map(|p| {
                let (kind, domain) = domain_json(&p.domain);
                ParameterJson {
                    column: p.column(),
                    path: p.path.clone(),
                    fields: p.fields.iter().map(|f| f.0.clone()).collect(),
                    kind,
                    domain,
                    baseline: p.baseline(),
                }
            })
            .collect(),
        criteria: spec
            .criteria()
            .map(|c| CriterionJson {
                name: c.name.clone(),
                role: if c.goal.is_some() {
                    "objective"
                } else {
                    "constraint"
                },
                metric: c.metric.kind().as_str(),
                unit: c
                    .metric
                    .kind()
                    .unit()
                    .or_else(|| channel_unit(&c.metric, channels)),
                goal: c.goal.map(|g| g.as_str()),
                min: c.min,
                max: c.max,
            })
            .collect(),
        baseline: match baseline {
            Ok(vals) => BaselineJson {
                values: Some(names.iter().cloned().zip(vals.iter().copied()).collect()),
                error: None,
                feasible: spec
                    .criteria()
                    .zip(vals)
                    .all(|(c, &x)| c.violation(x) == 0.0),
            },
            Err(e) => BaselineJson {
                values: None,
                error: Some(e.clone()),
                feasible: false,
            },
        },
        pareto: &res.pareto,
        best: res
            .best
            .iter()
            .map(|b| {
                (
                    b.objective.clone(),
                    BestJson {
                        id: b.id,
                        value: b.value,
                        parameters: b.parameters.iter().cloned().collect(),
                    },
                )
            })
            .collect(),
        recommended: res.recommended,
        sensitivity: &res.sensitivity,
        notes: &res.notes,
        elapsed_s: t0.elapsed().as_secs_f64(),
    }
}

/// Every file of the finished study, by name.
fn files(
    spec: &StudySpec,
    variants: &[Variant],
    res: &StudyResults,
    baseline: &Result<Vec<f64>, String>,
    summary: &Summary<'_>,
    evaluator: &Evaluator<'_>,
) -> Result<Vec<(String, Vec<u8>)>> {
    let mut files = vec![
        (
            journal::FILE.to_string(),
            journal::table(spec, variants, &res.rank),
        ),
        ("pareto.csv".to_string(), {
            let mut t = journal::header_line(spec);
            for (v, r) in variants.iter().zip(&res.rank) {
                if res.pareto.contains(&v.id) {
                    t.extend(journal::row(spec, v, *r));
                }
            }
            t
        }),
        (
            "sensitivity.csv".to_string(),
            sensitivity_csv(&res.sensitivity),
        ),
        (
            "summary.json".to_string(),
            super::pretty_json(summary)?.into_bytes(),
        ),
        (
            "study.html".to_string(),
            page::html(spec, variants, res, baseline).into_bytes(),
        ),
    ];
    if let Some(id) = res.recommended {
        let v = &variants[id - 1];
        let source = format!("study {}, variant {id}", spec.name);
        let doc = evaluator.document(&v.x, Some(&source))?;
        let text = format!(
            "# The recommended variant of trackride study \"{}\" ({}): variant {id}.\n# Each value the study set carries its provenance in `source`.\n{}",
            spec.name,
            spec.file,
            doc.to_toml()
        );
        files.push(("best.toml".to_string(), text.into_bytes()));
    }
    Ok(files)
}

/// The result tables (`variants`, `pareto`, `sensitivity`) of `files` as
/// Parquet ([`crate::columnar::csv_to_parquet`]), with the study's
/// identity in their metadata.
fn parquet_tables(
    files: &[(String, Vec<u8>)],
    identity: &Identity,
) -> Result<Vec<(String, Vec<u8>)>> {
    let settings = serde_json::to_string(identity)?;
    let mut out = Vec::new();
    for (name, bytes) in files {
        if let Some(stem) = name.strip_suffix(".csv") {
            out.push((
                format!("{stem}.parquet"),
                crate::columnar::csv_to_parquet(bytes, &settings)?,
            ));
        }
    }
    Ok(out)
}

/// `sensitivity.csv`: one row per criterion and parameter.
fn sensitivity_csv(rows: &[Sensitivity]) -> Vec<u8> {
    let mut w = csv::WriterBuilder::new().from_writer(Vec::new());
    let f = |x: Option<f64>| x.map_or(String::new(), |x| x.to_string());
    w.write_record([
        "objective",
        "parameter",
        "first_order",
        "first_order_lo",
        "first_order_hi",
        "total",
        "total_lo",
        "total_hi",
        "srrc",
        "srrc_r2",
    ])
    .expect("writing to memory");
    for s in rows {
        let ci = s.ci.as_ref();
        w.write_record([
            s.objective.clone(),
            s.parameter.clone(),
            f(s.first_order),
            f(ci.map(|c| c.first_order[0])),
            f(ci.map(|c| c.first_order[1])),
            f(s.total),
            f(ci.map(|c| c.total[0])),
            f(ci.map(|c| c.total[1])),
            f(s.srrc),
            f(s.srrc_r2),
        ])
        .expect("writing to memory");
    }
    w.into_inner().expect("writing to memory")
}

/// `x` with 4 significant digits (exponent form outside 1e-3 … 1e6).
fn sig4(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    if !(1e-3..1e6).contains(&a) {
        return format!("{x:.3e}");
    }
    let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
    let t = format!("{x:.decimals$}");
    if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    }
}

/// A criterion's value with its unit.
fn with_unit(x: f64, unit: Option<&str>) -> String {
    match unit {
        Some("1") | None => sig4(x),
        Some(u) => format!("{} {u}", sig4(x)),
    }
}

fn print_text(spec: &StudySpec, s: &Summary<'_>, res: &StudyResults, dir: &std::path::Path) {
    let units: BTreeMap<&str, Option<&str>> = s
        .criteria
        .iter()
        .map(|c| (c.name.as_str(), c.unit))
        .collect();
    let unit = |name: &str| units.get(name).copied().flatten();
    outln!(
        "study \"{}\": {} of {} parameter(s), {} variants, {} run(s) each",
        s.name,
        s.method,
        spec.parameters.len(),
        s.variants,
        s.runs_per_variant
    );
    outln!(
        "evaluated {} ({} now), failed {}, feasible {}; Pareto set of {} ({:.2} s)",
        s.evaluated,
        s.evaluated_now,
        s.failed,
        s.feasible,
        res.pareto.len(),
        s.elapsed_s
    );
    match (&s.baseline.values, &s.baseline.error) {
        (Some(vals), _) => {
            let parts: Vec<String> = spec
                .criteria()
                .map(|c| format!("{} {}", c.name, with_unit(vals[&c.name], unit(&c.name))))
                .collect();
            outln!(
                "baseline (the vehicle file): {}{}",
                parts.join(", "),
                if s.baseline.feasible {
                    ""
                } else {
                    "; violates a constraint"
                }
            );
        }
        (None, Some(e)) => outln!("baseline (the vehicle file): failed: {e}"),
        _ => {}
    }
    for b in &res.best {
        let params: Vec<String> = b
            .parameters
            .iter()
            .map(|(k, v)| format!("{k} = {}", sig4(*v)))
            .collect();
        outln!(
            "best {}: {}, variant {} ({})",
            b.objective,
            with_unit(b.value, unit(&b.objective)),
            b.id,
            params.join(", ")
        );
    }
    match res.recommended {
        Some(id) => outln!(
            "recommended: variant {id}, as a vehicle file in {}",
            dir.join("best.toml").display()
        ),
        None => outln!("no variant meets every constraint: no best.toml"),
    }
    for c in spec.criteria() {
        let rows: Vec<String> = res
            .sensitivity
            .iter()
            .filter(|r| r.objective == c.name)
            .map(|r| match (r.total, r.srrc) {
                (Some(t), _) => format!("{} S_T {}", r.parameter, sig4(t)),
                (None, Some(k)) => format!("{} {:+.2}", r.parameter, k),
                (None, None) => format!("{} —", r.parameter),
            })
            .collect();
        if !rows.is_empty() {
            let what = if matches!(
                spec.sampling,
                trackride::study::design::spec::Sampling::Sobol { .. }
            ) {
                "Sobol' total"
            } else {
                "SRRC"
            };
            outln!("sensitivity of {} ({what}): {}", c.name, rows.join(", "));
        }
    }
    for n in &res.notes {
        outln!("note: {n}");
    }
    outln!(
        "wrote variants.csv, pareto.csv, sensitivity.csv, summary.json, study.html{} in {}",
        if res.recommended.is_some() {
            ", best.toml"
        } else {
            ""
        },
        dir.display()
    );
}
