//! `variants.csv`: one row per variant, appended as each finishes, read
//! back to resume an interrupted study.
//!
//! Columns: `id`, each parameter by its path (a scale parameter as `PATH
//! (scale)`, its factor), each objective and constraint by its name,
//! `feasible`, `pareto_rank` (empty until the study ends) and `error` (the
//! reason a variant has no values). Numbers are written in Rust's shortest
//! round-trip form, so a resumed study reads back exactly what it wrote.

use std::collections::HashMap;

use anyhow::Result;
use trackride::study::design::execute::Variant;
use trackride::study::design::spec::StudySpec;

use crate::usage::UsageError;

/// The journal's file name.
pub const FILE: &str = "variants.csv";

/// The header row's fields.
pub fn header(spec: &StudySpec) -> Vec<String> {
    let mut h = vec!["id".to_string()];
    for p in &spec.parameters {
        h.push(p.column());
    }
    h.extend(spec.criteria().map(|c| c.name.clone()));
    h.extend(["feasible", "pareto_rank", "error"].map(String::from));
    h
}

/// Whether the variant has values and satisfies every constraint.
pub fn feasible(spec: &StudySpec, v: &Variant) -> bool {
    v.outcome.as_ref().is_ok_and(|vals| {
        spec.criteria()
            .zip(vals)
            .all(|(c, &x)| c.violation(x) == 0.0)
    })
}

/// One CSV line (with its line break) for `v`; `rank` fills `pareto_rank`.
pub fn row(spec: &StudySpec, v: &Variant, rank: Option<usize>) -> Vec<u8> {
    let mut fields: Vec<String> = vec![v.id.to_string()];
    fields.extend(v.x.iter().map(|x| x.to_string()));
    let n = spec.criteria().count();
    match &v.outcome {
        Ok(vals) => fields.extend(vals.iter().map(|x| x.to_string())),
        Err(_) => fields.extend(std::iter::repeat_n(String::new(), n)),
    }
    fields.push(feasible(spec, v).to_string());
    fields.push(rank.map_or(String::new(), |r| r.to_string()));
    fields.push(v.outcome.as_ref().err().cloned().unwrap_or_default());
    let mut w = csv::WriterBuilder::new().from_writer(Vec::new());
    w.write_record(&fields).expect("writing to memory");
    w.into_inner().expect("writing to memory")
}

/// The header line.
pub fn header_line(spec: &StudySpec) -> Vec<u8> {
    let mut w = csv::WriterBuilder::new().from_writer(Vec::new());
    w.write_record(header(spec)).expect("writing to memory");
    w.into_inner().expect("writing to memory")
}

/// The whole file: the header and every variant in id order with its rank.
pub fn table(spec: &StudySpec, variants: &[Variant], ranks: &[Option<usize>]) -> Vec<u8> {
    let mut out = header_line(spec);
    for (v, r) in variants.iter().zip(ranks) {
        out.extend(row(spec, v, *r));
    }
    out
}

/// The variants an earlier run of this study finished, from the journal's
/// text `text` (at `file`, for messages). A row cut short by a kill (too
/// few fields, a number that does not parse) is left out: that variant runs
/// again.
///
/// # Errors
/// [`UsageError`] when the header is not this study's (another study, or
/// the study file's parameters or criteria changed).
pub fn read(spec: &StudySpec, text: &str, file: &str) -> Result<HashMap<usize, Variant>> {
    let want = header(spec);
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(text.as_bytes());
    let mut records = r.records();
    let mut done = HashMap::new();
    let Some(first) = records.next() else {
        return Ok(done);
    };
    let got: Vec<String> = first
        .map_err(|e| UsageError(format!("{file}: cannot read its header: {e}")))?
        .iter()
        .map(String::from)
        .collect();
    if got != want {
        return Err(UsageError(format!(
            "--resume: {file} is not a journal of this study: its columns are {}, this study's are {} (the study file's parameters or criteria changed; choose another --out to start afresh)",
            got.join(","),
            want.join(",")
        ))
        .into());
    }
    let np = spec.parameters.len();
    let nc = spec.criteria().count();
    for rec in records {
        let Ok(rec) = rec else { continue };
        if rec.len() != want.len() {
            continue;
        }
        let num = |s: &str| s.parse::<f64>().ok();
        let Ok(id) = rec[0].parse::<usize>() else {
            continue;
        };
        let Some(x) = (1..=np).map(|k| num(&rec[k])).collect::<Option<Vec<f64>>>() else {
            continue;
        };
        let error = &rec[np + nc + 3];
        let outcome = if error.is_empty() {
            let Some(vals) = (np + 1..=np + nc)
                .map(|k| num(&rec[k]))
                .collect::<Option<Vec<f64>>>()
            else {
                continue;
            };
            Ok(vals)
        } else {
            Err(error.to_string())
        };
        done.insert(id, Variant { id, x, outcome });
    }
    Ok(done)
}
